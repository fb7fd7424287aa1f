//! A sweep that starts unstable is reported by `asero flutter` (every method) in the text,
//! on stderr and in `--json`, and by the study; never "no flutter in range" alone.

use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> (String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into());
    assert!(out.status.success(), "{args:?}: {stderr}");
    (stdout, stderr)
}

/// The 2-DOF section flutters near V = 2.18; a sweep from 3 starts above it.
const ABOVE: [&str; 6] = ["--density", "1", "--v-min", "3", "--v-max", "4"];

#[test]
fn every_flutter_method_reports_a_sweep_that_starts_unstable() {
    let model = fixture("typical-section-2dof.ron");
    for method in ["statespace", "pk", "k"] {
        let args = [&["flutter", model.as_str(), "--method", method, "--no-pk-check"], &ABOVE[..]].concat();
        let (text, err) = asero(&args);
        assert!(text.contains("unstable at the start of the sweep: branch alpha"), "{method}: {text}");
        assert!(!text.contains("no flutter in range"), "{method}: {text}");
        assert!(err.contains("warning: the system is unstable at the start of the sweep"), "{method}: {err}");
        let (json, err) = asero(&[&args[..], &["--json"]].concat());
        assert!(err.contains("warning: the system is unstable"), "{method} --json: {err}");
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let list = v["unstable_at_start"].as_array().expect("unstable_at_start is a list");
        let alpha = list.iter().find(|u| u["branch"] == "alpha").unwrap_or_else(|| panic!("{method}: {v}"));
        for key in ["re", "omega", "hz"] {
            assert!(alpha[key].as_f64().is_some_and(f64::is_finite), "{method}: {key} in {alpha}");
        }
        assert!(alpha["re"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn a_stable_start_reports_nothing_and_the_study_lists_unstable_cases() {
    let model = fixture("typical-section-2dof.ron");
    let (json, err) = asero(&["flutter", &model, "--density", "1", "--v-min", "0.5", "--v-max", "4", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["unstable_at_start"], serde_json::json!([]));
    assert!(!err.contains("unstable"), "{err}");
    let args =
        [&["study", model.as_str(), "--eliminate-up-to", "1", "--repetitions", "1", "--no-pk-check"], &ABOVE[..]];
    let (json, err) = asero(&[&args.concat()[..], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let cases = v["unstable_at_start"].as_array().unwrap();
    assert!(cases.iter().any(|c| c["model"] == "full" && c["loop"] == "open"), "{v}");
    assert!(err.contains("unstable at the start of the sweep"), "{err}");
    let (text, _) = asero(&args.concat());
    assert!(text.contains("unstable at the start of the sweep: full, open loop: alpha"), "{text}");
}
