//! `asero response` and `asero ss --gust-input` end to end: the binary's figures equal
//! the library's on the same fit, the files it writes, and its refusals.

use std::path::PathBuf;
use std::process::{Command, Output};

fn asero(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asero")).args(args).current_dir(root()).output().expect("asero runs")
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "asero failed: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

const SECTION: &str = "fixtures/typical-section-ase.ron";
const FLIGHT: [&str; 4] = ["--density", "1.225", "--velocity", "60"];

/// The JSON's RMS figures are those of `asero_response::continuous_turbulence` on the
/// system the library assembles from the same default fit (the CLI adds nothing).
#[test]
fn json_figures_are_the_library_figures() {
    let v = json(&asero(&[&["response", SECTION, "--json", "--gust-gradients", "2,5"][..], &FLIGHT].concat()));
    let model = asero_model::Model::from_ron_str(&std::fs::read_to_string(root().join(SECTION)).unwrap()).unwrap();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = asero_statespace::Assembler::new(&model, &fit.approximation).unwrap();
    let flight = asero_statespace::FlightCondition::from_density(1.225, 60.0).unwrap();
    let t = asero_response::continuous_turbulence(&asm.assemble(flight).unwrap(), &Default::default()).unwrap();
    let outs = v["turbulence"]["Ok"]["outputs"].as_array().expect("turbulence outputs");
    assert_eq!(outs.len(), t.outputs.len());
    for (o, lib) in outs.iter().zip(&t.outputs) {
        assert_eq!(o["name"], lib.name.as_str());
        if let Some(x) = lib.rms.value() {
            assert_eq!(o["rms"]["value"].as_f64().unwrap(), x, "{}", lib.name);
        } else {
            assert_eq!(o["rms"]["kind"], "infinite");
        }
    }
    let d = v["one_minus_cosine"].as_array().unwrap();
    assert_eq!(d.len(), 2);
    assert_eq!(d[1]["gust"]["gradient"].as_f64(), Some(5.0));
    // per unit gust velocity: the gust input is named by the gust, after the controls
    let inputs = v["frequency_response"]["inputs"].as_array().unwrap();
    assert_eq!(inputs.last().unwrap(), "gust");
}

#[test]
fn csv_and_plots_are_written() {
    let tmp = tempfile::Builder::new().prefix("asero-response-").tempdir().unwrap();
    let dir = tmp.path();
    let csv = dir.join("csv");
    let plots = dir.join("plots");
    let out = asero(
        &[
            &["response", SECTION, "--gust-gradients", "3"][..],
            &FLIGHT,
            &["--csv", csv.to_str().unwrap(), "--plot", plots.to_str().unwrap(), "--plot-format", "svg"],
        ]
        .concat(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let fr = std::fs::read_to_string(csv.join("frequency-response.csv")).unwrap();
    assert!(fr.starts_with("omega_rad_s,f_hz,output,input,magnitude,phase_deg,re,im\n"));
    let th = std::fs::read_to_string(csv.join("one-minus-cosine-H1.csv")).unwrap();
    assert!(th.lines().count() > 100, "a time history");
    assert!(std::fs::read_to_string(csv.join("turbulence.csv")).unwrap().contains("inf"));
    assert!(plots.join("bode-gust.svg").exists() && plots.join("bode-flap.svg").exists());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Continuous turbulence") && text.contains("Discrete 1-cos gusts"), "{text}");
}

#[test]
fn bad_input_is_refused_with_the_reason() {
    for (extra, expect) in [
        (&["--gust-gradients=-5"][..], "must be a positive length"),
        (&["--gust-gradients=nan"], "must be a positive length"),
        (&["--gust-velocity", "0"], "non-zero"),
        (&["--dt", "0"], "positive time step"),
        (&["--dt", "1e-300"], "this step gives"),
        // A gust so long that the default step (from the fastest root) needs too many: the
        // message says the step is the default one, and the flags that set it.
        (&["--gust-gradients", "1e6"], "the default step, 40 samples per period of the fastest root"),
        (&["--gust-gradients", "1e6"], "(set by --gust-gradients; --dt and --duration set its record)"),
        (&["--duration", "1e308"], "1e308"),
        (&["--omega-min", "10", "--omega-max", "5"], "below"),
        (&["--gust", "nosuch"], "no such gust"),
        (&["--method", "static"], "--eliminate"),
    ] {
        let out = asero(&[&["response", SECTION][..], &FLIGHT, extra].concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(expect), "{extra:?}: {err}");
    }
    // A coarse step is a warning with a result, not an error.
    let out = asero(&[&["response", SECTION][..], &FLIGHT, &["--dt", "0.05", "--gust-gradients", "5"]].concat());
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("samples per period"));
}

#[test]
fn ss_writes_the_gust_velocity_form() {
    let v = json(&asero(&[&["ss", SECTION, "--gust-input", "velocity"][..], &FLIGHT].concat()));
    assert_eq!(v["gust_input"], "velocity");
    assert_eq!(v["gust_inputs"], serde_json::json!(["gust.w_g", "gust.w_g_dot"]));
    let noise = json(&asero(&[&["ss", SECTION][..], &FLIGHT].concat()));
    assert_eq!(noise["gust_input"], "noise");
    assert_eq!(noise["A"].as_array().unwrap().len(), v["A"].as_array().unwrap().len() + 2, "two Dryden states fewer");
}
