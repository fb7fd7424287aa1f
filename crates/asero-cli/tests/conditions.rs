//! `asero flutter` at flight conditions as users give them: altitudes of the standard
//! atmosphere, EAS, lists of densities and Mach sets, and the matched-point analysis.

use std::path::{Path, PathBuf};
use std::process::Command;

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name)
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-{tag}-")).tempdir().unwrap()
}

/// The typical section (SI) with its tables declared at Mach `mach` (and, with `second`,
/// a second set at that Mach, the tables scaled by 1.2), written to `dir`.
fn section_at(dir: &Path, mach: f64, second: Option<f64>, units: bool) -> String {
    let text = std::fs::read_to_string(fixture("typical-section-ase.ron")).unwrap();
    let mut m = asero_model::Model::from_ron_str(&text).unwrap();
    m.aero.mach = mach;
    if let Some(m2) = second {
        let mut s = m.aero.clone();
        s.mach = m2;
        for x in s.tables.iter_mut().flat_map(|t| t.re.iter_mut().chain(t.im.iter_mut())).flatten() {
            *x *= 1.2;
        }
        m.other_mach = vec![s];
    }
    if !units {
        m.units = None;
    }
    let p = dir.join(format!("section-{mach}-{second:?}-{units}.ron"));
    std::fs::write(&p, m.to_string_as(asero_model::Format::Ron)).unwrap();
    p.to_string_lossy().into_owned()
}

fn json(out: &str) -> serde_json::Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

fn lowest_onset(report: &serde_json::Value) -> f64 {
    report["flutter"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["direction"] == "destabilizing")
        .map(|f| f["velocity"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_matched_point_is_where_a_plain_run_flutters_at_mach_times_a() {
    let tmp = temp_dir("matched");
    let dir = tmp.path();
    let model = section_at(dir, 0.95, None, true);
    let (ok, out, err) = asero(&[
        "flutter",
        &model,
        "--matched-point",
        "--altitude",
        "0:6km:1km",
        "--json",
        "--fit-method",
        "ms",
        "--lags",
        "4",
    ]);
    assert!(ok, "{err}");
    let v = json(&out);
    let r = &v["matched_point"][0];
    assert_eq!(r["status"], "matched", "{out}");
    assert_eq!(r["altitude_unit"], "km");
    let p = &r["points"][0];
    let h_km = p["altitude"].as_f64().unwrap();
    assert!(p["stable_above"].as_bool().unwrap());
    // The second method: a plain speed sweep at that altitude flutters at V = M a(h),
    // with a(h) from asero-atmosphere directly. Tolerance 1e-4 relative: the refinement
    // stops within 0.1 m of altitude (dV_f/dh ~ 0.013 1/s here: 1.3e-3 m/s, 4e-6 of V)
    // and the crossing's own refinement is tighter still.
    let a = asero_atmosphere::standard_atmosphere(asero_atmosphere::Altitude::Geometric(h_km * 1000.0)).unwrap();
    let h = format!("{h_km}km");
    let (ok, out, err) =
        asero(&["flutter", &model, "--altitude", &h, "--v-max", "500", "--json", "--lags", "4", "--no-pk-check"]);
    assert!(ok, "{err}");
    let v = json(&out);
    let c = &v["conditions"][0];
    assert!((c["condition"]["atmosphere"]["density"].as_f64().unwrap() / a.density - 1.0).abs() < 1e-14);
    let vf = lowest_onset(c);
    assert!((vf / (0.95 * a.speed_of_sound) - 1.0).abs() < 1e-4, "V_f = {vf}, M a = {}", 0.95 * a.speed_of_sound);
    assert!((p["velocity"].as_f64().unwrap() / (0.95 * a.speed_of_sound) - 1.0).abs() < 1e-12);
    // EAS = V (ρ/ρ0)^½ with ρ0 = 1.225 kg/m³.
    let eas = p["eas"].as_f64().unwrap();
    assert!((eas / (p["velocity"].as_f64().unwrap() * (a.density / 1.225).sqrt()) - 1.0).abs() < 1e-12);
}

#[test]
fn a_range_without_a_sign_change_says_so() {
    let tmp = temp_dir("matched-none");
    let dir = tmp.path();
    // Mach 0.5: M a is far below the flutter speed at every altitude.
    let model = section_at(dir, 0.5, None, true);
    let (ok, out, err) = asero(&["flutter", &model, "--matched-point", "--altitude", "0:4km:2km", "--lags", "4"]);
    assert!(ok, "{err}");
    assert!(
        err.contains("warning: Mach 0.5: no matched point") && err.contains("exceeds M a at every altitude"),
        "{err}"
    );
    assert!(out.contains("no matched point in the range"), "{out}");
}

#[test]
fn altitudes_eas_and_density_lists_are_conditions() {
    let tmp = temp_dir("conditions");
    let dir = tmp.path();
    let model = section_at(dir, 0.0, None, true);
    let (ok, out, err) = asero(&[
        "flutter",
        &model,
        "--altitude",
        "0,3000,20000ft",
        "--eas",
        "--v-min",
        "100",
        "--v-max",
        "400",
        "--json",
        "--lags",
        "4",
        "--no-pk-check",
    ]);
    assert!(ok, "{err}");
    let v = json(&out);
    let cs = v["conditions"].as_array().unwrap();
    assert_eq!(cs.len(), 3);
    for (c, z) in cs.iter().zip([0.0, 3000.0, 20000.0 * 0.3048]) {
        let a = asero_atmosphere::standard_atmosphere(asero_atmosphere::Altitude::Geometric(z)).unwrap();
        let rho = c["condition"]["atmosphere"]["density"].as_f64().unwrap();
        assert!((rho / a.density - 1.0).abs() < 1e-14, "{z}: {rho}");
        // The EAS range 100..400 as true air speeds: EAS (ρ0/ρ)^½.
        let s = &c["condition"]["sweep"]["velocity"];
        assert!((s["v_max"].as_f64().unwrap() / (400.0 * (1.225 / rho).sqrt()) - 1.0).abs() < 1e-14);
        assert!((s["v_min"].as_f64().unwrap() / (100.0 * (1.225 / rho).sqrt()) - 1.0).abs() < 1e-14);
    }
    // A list of densities: one sweep each; the text ends with the summary table.
    let (ok, out, err) =
        asero(&["flutter", &model, "--density", "1.225,0.9", "--v-max", "400", "--lags", "4", "--no-pk-check"]);
    assert!(ok, "{err}");
    assert_eq!(out.matches("== Mach 0, density").count(), 2, "{out}");
    assert!(out.contains("summary: the lowest flutter onset") && out.contains("Hz"), "{out}");
}

#[test]
fn each_mach_set_of_a_list_is_run() {
    let tmp = temp_dir("mach-list");
    let dir = tmp.path();
    let model = section_at(dir, 0.3, Some(0.6), true);
    let (ok, out, err) = asero(&[
        "flutter",
        &model,
        "--mach",
        "0.3,0.6",
        "--density",
        "1.225",
        "--v-max",
        "500",
        "--json",
        "--lags",
        "4",
        "--no-pk-check",
    ]);
    assert!(ok, "{err}");
    let v = json(&out);
    let cs = v["conditions"].as_array().unwrap();
    assert_eq!(cs.iter().map(|c| c["condition"]["mach"].as_f64().unwrap()).collect::<Vec<_>>(), vec![0.3, 0.6]);
    // The two sets differ (the second's tables are 1.2 times the first's), so do their
    // flutter speeds: each set was fitted and run.
    let (v1, v2) = (lowest_onset(&cs[0]), lowest_onset(&cs[1]));
    assert!(v1.is_finite() && v2.is_finite() && (v1 - v2).abs() > 1.0, "{v1} {v2}");
}

#[test]
fn bad_conditions_are_clear_errors() {
    let tmp = temp_dir("conditions-bad");
    let dir = tmp.path();
    let no_units = section_at(dir, 0.0, None, false);
    let (ok, _, err) = asero(&["flutter", &no_units, "--altitude", "0", "--v-max", "400"]);
    assert!(!ok && err.contains("needs the model's unit system") && err.contains("units: si"), "{err}");
    let (ok, _, err) = asero(&["flutter", &no_units, "--density", "1.2", "--eas", "--v-max", "400"]);
    assert!(!ok && err.contains("--eas needs the model's unit system"), "{err}");
    let model = section_at(dir, 0.0, None, true);
    for bad in ["nan", "90km", "1e308", "0:1e9:1", "5 miles", "10:0:1", ""] {
        let (ok, _, err) = asero(&["flutter", &model, "--altitude", bad, "--v-max", "400"]);
        assert!(!ok && err.contains("altitude"), "{bad}: {err}");
    }
    let (ok, _, err) = asero(&["flutter", &model, "--altitude", "0", "--density", "1.2", "--v-max", "400"]);
    assert!(!ok && err.contains("cannot be used with"), "{err}");
    // `--q-min` belongs to a q sweep: with a speed sweep it was silently ignored.
    for speeds in [&["--density", "1.2", "--v-max", "400"][..], &["--altitude", "0", "--v-max", "400"]] {
        let args = [&["flutter", model.as_str(), "--q-min", "5"][..], speeds].concat();
        let (ok, _, err) = asero(&args);
        assert!(!ok && err.contains("--q-min") && err.contains("cannot be used with"), "{speeds:?}: {err}");
    }
    let (ok, _, err) = asero(&["flutter", &model, "--altitude", "0"]);
    assert!(!ok && err.contains("--v-max"), "{err}");
    let (ok, _, err) = asero(&["flutter", &model, "--matched-point", "--altitude", "5km,1km"]);
    assert!(!ok && err.contains("increasing"), "{err}");
    let (ok, _, err) = asero(&["flutter", &model, "--mach", "0.7", "--density", "1.2", "--v-max", "400"]);
    assert!(!ok && err.contains("no Mach set at Mach 0.7"), "{err}");
}
