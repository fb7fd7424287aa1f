//! `asero reduce` and `asero study` end to end (the binary, on fixtures/ha145b.ron and
//! the embedded default model).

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

fn n_states(v: &serde_json::Value) -> usize {
    v["A"].as_array().map(|rows| rows.len()).unwrap_or_else(|| v["A"]["nrows"].as_u64().unwrap() as usize)
}

#[test]
fn reduce_writes_fewer_states_and_names_the_eliminated_modes() {
    let flight = ["--q", "5", "--velocity", "10000"];
    let full = json(&asero(&[&["ss", "fixtures/ha145b.ron"][..], &flight].concat()));
    for (sel, method) in [
        (["--eliminate", "mode 9,mode 10"], "dynamic"),
        (["--eliminate", "8,9"], "truncation"),
        (["--eliminate-highest", "2"], "static"),
    ] {
        let red =
            json(&asero(&[&["reduce", "fixtures/ha145b.ron"][..], &flight, &sel, &["--method", method]].concat()));
        assert_eq!(n_states(&red), n_states(&full) - 4, "{sel:?} {method}");
        let names: Vec<&str> = red["eliminated"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
        assert_eq!(names, ["mode 9", "mode 10"], "{sel:?} {method}");
    }
    // --out writes the same JSON.
    let tmp = tempfile::Builder::new().prefix("asero-reduce-").tempdir().unwrap();
    let dir = tmp.path();
    let path = dir.join("red.json");
    let out = asero(
        &[
            &["reduce", "fixtures/ha145b.ron"][..],
            &flight,
            &["--eliminate-highest", "3", "--method", "dynamic", "--out", path.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let red: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(n_states(&red), n_states(&full) - 6);
}

#[test]
fn reduce_rejects_bad_selections() {
    let base = ["reduce", "fixtures/ha145b.ron", "--q", "5", "--velocity", "10000", "--method", "static"];
    let out = asero(&[&base[..], &["--eliminate", "no such mode"]].concat());
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("unknown mode 'no such mode'") && err.contains("mode 1"), "{err}");
    let out = asero(&[&base[..], &["--eliminate-highest", "10"]].concat());
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("at least one must be retained"));
}

#[test]
fn study_json_has_the_documented_keys_and_dynamic_beats_truncation() {
    let v = json(&asero(&["study", "--eliminate-up-to", "3", "--json", "--repetitions", "5"]));
    let full = &v["full"]["open_loop"];
    for k in ["q", "omega", "velocity"] {
        assert!(full[k].as_f64().unwrap() > 0.0, "full.open_loop.{k}: {v}");
    }
    let reductions = v["reductions"].as_array().unwrap();
    assert_eq!(reductions.len(), 9);
    let err = |n: u64, method: &str| -> f64 {
        let r = reductions.iter().find(|r| r["eliminated"] == n && r["method"] == method).unwrap();
        for k in ["q", "omega", "velocity", "q_error_pct", "omega_error_pct"] {
            assert!(r["open_loop"][k].is_number(), "{method} {n}: {k} in {r}");
        }
        // The default model comes with its default gains: the closed loop is studied too.
        for k in ["q", "omega", "velocity", "q_error_pct", "omega_error_pct"] {
            assert!(r["closed_loop"][k].is_number(), "{method} {n}: closed_loop.{k} in {r}");
        }
        r["open_loop"]["q_error_pct"].as_f64().unwrap().abs()
    };
    for m in ["truncation", "static", "dynamic"] {
        err(1, m);
        err(2, m);
    }
    assert!(err(3, "dynamic") <= err(3, "truncation"), "{} vs {}", err(3, "dynamic"), err(3, "truncation"));
    let models = v["timing"]["models"].as_array().unwrap();
    assert_eq!(models.len(), 4);
    assert_eq!(models[0]["n_states"].as_u64().unwrap(), models[3]["n_states"].as_u64().unwrap() + 6);
    assert!(v["summary"]["mean_dynamic_over_truncation"].is_number());
    assert!(v["full"]["closed_loop"]["q"].as_f64().unwrap() > 0.0, "default gains: closed loop");
    table4_of_the_default_model(&v);
}

/// Table 4 of the default model (its Dryden gust, its gains): at 0.8 V_f, every N from 1
/// (eliminating no mode is no case) and method in both loops, every case compared with
/// the same full model, and dynamic residualization's 1-cos peaks closer than truncation's.
fn table4_of_the_default_model(v: &serde_json::Value) {
    let t = &v["table4"];
    let vf = v["full"]["open_loop"]["velocity"].as_f64().unwrap();
    assert!((t["flight"]["velocity"].as_f64().unwrap() - 0.8 * vf).abs() < 1e-12 * vf, "{}", t["flight"]);
    assert_eq!(t["turbulence_gusts"], serde_json::json!(["gust"]));
    let b = t["semichord"].as_f64().unwrap();
    for (h, hb) in t["gradients_semichords"].as_array().unwrap().iter().zip(t["gradients"].as_array().unwrap()) {
        assert_eq!(h.as_f64().unwrap() * b, hb.as_f64().unwrap());
    }
    let cases = t["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2 * 3 * 3, "two loops, N = 1..3, three methods");
    let mut full_sigma = std::collections::HashMap::new();
    for c in cases {
        let n = c["eliminated"].as_u64().unwrap();
        assert!((1..=3).contains(&n), "{n}");
        assert!(!c["unstable"].as_bool().unwrap(), "{c}");
        let outputs = c["turbulence"]["outputs"].as_array().unwrap_or_else(|| panic!("{c}"));
        // sensors and the retained modes' displacements: 11 modes less N, plus roll_rate.
        assert_eq!(outputs.len(), 1 + 11 - n as usize, "{}", c["method"]);
        for o in outputs {
            let key = (c["loop"].as_str().unwrap().to_string(), o["name"].as_str().unwrap().to_string());
            let f = o["rms"]["full"].as_f64();
            assert_eq!(*full_sigma.entry(key).or_insert(f), f, "the same full model in every case: {o}");
        }
        assert!(c["one_minus_cosine"]["worst_error"].as_f64().unwrap() > 0.0, "{c}");
    }
    let worst = |loop_: &str, n: u64, m: &str| -> f64 {
        let c = cases.iter().find(|c| c["loop"] == loop_ && c["eliminated"] == n && c["method"] == m).unwrap();
        c["one_minus_cosine"]["worst_error"].as_f64().unwrap()
    };
    for loop_ in ["open", "closed"] {
        for n in 1..=3 {
            assert!(worst(loop_, n, "dynamic") < worst(loop_, n, "truncation"), "{loop_} {n}");
        }
    }
    assert_eq!(t["summary"].as_array().unwrap().len(), 2 * 3, "two loops, three responses");
}

#[test]
fn study_rejects_too_many_eliminated_modes() {
    // The default model (the fighter wing) has 11 modes.
    let out = asero(&["study", "--eliminate-up-to", "11"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("11 modes") && err.contains("at least one must be retained"), "{err}");
}

/// On the Goland wing the five highest modes, with the first held still, diverge statically
/// near q = 341 lbf/ft² (their K̄_ee = K_ee + q Ā0_ee is singular there), inside a sea-level
/// sweep to 1000 ft/s: residualizing them is undefined at that q. The error says so (it
/// blamed rigid-body modes, which the wing has none of, and printed the names as a debug
/// list), names the case, and how to leave it out.
#[test]
fn a_case_whose_residualization_is_undefined_says_why_and_how_to_leave_it_out() {
    let out = asero(&["study", "fixtures/goland.ron", "--density", "0.002377", "--v-max", "1000"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && out.stdout.is_empty(), "{err}");
    let line = err.lines().find(|l| l.starts_with("error: ")).expect("an error line");
    for part in [
        "in the study's case ",
        "(5 eliminated); --eliminate-up-to 4 leaves it out: ",
        "cannot residualize modes 'mode_2', 'mode_3', 'mode_4', 'mode_5', 'mode_6' at q = ",
        "diverge statically",
    ] {
        assert!(line.contains(part), "{part}: {line}");
    }
    assert!(!line.contains("rigid-body") && !line.contains("[\""), "{line}");
    // Without that case the study runs.
    let out = asero(&[
        "study",
        "fixtures/goland.ron",
        "--density",
        "0.002377",
        "--v-max",
        "1000",
        "--eliminate-up-to",
        "4",
        "--repetitions",
        "1",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}
