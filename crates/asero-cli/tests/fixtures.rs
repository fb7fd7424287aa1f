//! `asero check` on every fixture: the valid ones succeed, each invalid one fails with its
//! own message naming the file and the field.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// Each invalid fixture and the fragments its message must contain.
const INVALID: &[(&str, &[&str])] = &[
    ("mass-not-symmetric.ron", &["mass: not symmetric", "[1][0] = 0.2"]),
    ("mass-not-positive-definite.ron", &["mass: not positive definite"]),
    ("ragged-row.ron", &["stiffness[1]: has 1 entries, expected 2"]),
    ("wrong-row-count.ron", &["stiffness: has 1 rows, expected 2"]),
    ("nan-entry.ron", &["aero.tables[2].re[0][0]: value NaN is not finite"]),
    ("infinite-entry.ron", &["damping[0][0]: value inf is not finite"]),
    ("negative-k.ron", &["aero.tables[0].k: value -0.1 is out of range"]),
    ("unsorted-k.ron", &["aero.tables[2].k: k = 0.1 does not exceed the previous k = 0.2"]),
    ("duplicate-k.ron", &["aero.tables[2].k: k = 0.2 does not exceed", "without duplicates"]),
    ("no-steady-table.ron", &["no table at k = 0", "Eq. (26)"]),
    ("too-few-tables.ron", &["aero.tables: 2 tables, at least 3"]),
    ("sensor-length.ron", &["sensors[1].modal: has 3 entries, expected 2"]),
    ("control-length.ron", &["controls[0].mass_coupling: has 1 entries, expected 2"]),
    ("unknown-field.ron", &["RON error at line 4", "semichrd"]),
    ("malformed.ron", &["RON error at line 5, column 29"]),
    ("duplicate-mode.ron", &["modes: the name 'bend' is used twice"]),
    ("unstable-actuator.ron", &["controls[0].actuator.third_order", "unstable"]),
    ("malformed.json", &["JSON error at line 3"]),
    ("unknown-sensor-kind.json", &["JSON error at line", "angular_rate"]),
];

#[test]
fn every_valid_fixture_checks() {
    let mut n = 0;
    for e in std::fs::read_dir(fixtures()).unwrap() {
        let p = e.unwrap().path();
        let ext = p.extension().and_then(|x| x.to_str()).unwrap_or("");
        if ext == "ron" || ext == "json" {
            let (ok, out, err) = asero(&["check", p.to_str().unwrap()]);
            assert!(ok, "{}: {err}", p.display());
            assert!(out.contains("natural frequencies"), "{out}");
            n += 1;
        }
    }
    assert!(n >= 2, "no fixtures found");
}

#[test]
fn every_invalid_fixture_fails_with_its_own_message() {
    let dir = fixtures().join("invalid");
    let mut listed: Vec<&str> = INVALID.iter().map(|(f, _)| *f).collect();
    listed.sort();
    let mut present: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into()).collect();
    present.sort();
    assert_eq!(listed, present, "fixtures/invalid/ and the table above must list the same files");
    let mut messages = std::collections::HashSet::new();
    for (file, needles) in INVALID {
        let p = dir.join(file);
        let (ok, _, err) = asero(&["check", p.to_str().unwrap()]);
        assert!(!ok, "{file} was accepted");
        assert!(err.starts_with("error: ") && err.contains(file), "{file}: message does not name the file: {err}");
        for n in *needles {
            assert!(err.contains(n), "{file}: '{err}' lacks '{n}'");
        }
        assert!(!err.contains("panicked"), "{err}");
        messages.insert(err);
    }
    assert_eq!(messages.len(), INVALID.len(), "two invalid fixtures share a message");
}

#[test]
fn a_missing_file_and_an_unknown_extension_are_clear_errors() {
    let (ok, _, err) = asero(&["check", "no/such/model.ron"]);
    assert!(!ok && err.contains("no/such/model.ron") && err.contains("cannot read"), "{err}");
    let (ok, _, err) = asero(&["check", "model.yaml"]);
    assert!(!ok && err.contains("model.yaml") && err.contains("expected .ron or .json"), "{err}");
}

/// The sample fixtures are what `asero sample` writes today: regenerate them with
/// `asero sample NAME --out fixtures/NAME.ron` when a sample changes, never by hand.
#[test]
fn sample_fixtures_are_up_to_date() {
    for name in asero_aero::Samples::NAMES {
        let sample = asero_aero::Samples::by_name(name).unwrap();
        let text = std::fs::read_to_string(fixtures().join(format!("{name}.ron"))).unwrap();
        let fixture = asero_model::Model::from_ron_str(&text).unwrap();
        assert_eq!(
            fixture, sample,
            "fixtures/{name}.ron is stale: regenerate it with `asero sample {name} --out fixtures/{name}.ron`"
        );
    }
    let text = std::fs::read_to_string(fixtures().join("typical-section-ase.json")).unwrap();
    assert_eq!(
        asero_model::Model::from_json_str(&text).unwrap(),
        asero_aero::Samples::by_name("typical-section-ase").unwrap()
    );
}

/// Every JSON model at the top of `fixtures/` with a RON file of the same stem holds the
/// same model (`cargo xtask validate` runs the RON one and takes the JSON twin as covered).
#[test]
fn json_twins_hold_the_same_model() {
    let mut twins = 0;
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let json = entry.unwrap().path();
        let ron = json.with_extension("ron");
        if json.extension().is_none_or(|e| e != "json") || !ron.is_file() {
            continue;
        }
        let read = |p: &Path| {
            let format = asero_model::Format::from_path(p).unwrap();
            asero_model::Model::from_str_as(&std::fs::read_to_string(p).unwrap(), format)
                .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        };
        assert_eq!(read(&json), read(&ron), "{} differs from its twin {}", json.display(), ron.display());
        twins += 1;
    }
    // typical-section-ase and two-mode-example have JSON twins today.
    assert!(twins >= 2, "{twins} twins found");
}

#[test]
fn sample_command_lists_writes_and_rejects() {
    let (ok, out, _) = asero(&["sample", "--list"]);
    assert!(ok);
    // Each line is a name and its description; the analytic samples come first.
    let names: Vec<&str> = out.lines().map(|l| l.split_whitespace().next().unwrap()).collect();
    assert_eq!(names[..asero_aero::Samples::NAMES.len()], *asero_aero::Samples::NAMES);
    let (ok, out, _) = asero(&["sample", "typical-section-2dof"]);
    assert!(ok);
    assert_eq!(asero_model::Model::from_ron_str(&out).unwrap(), asero_aero::Samples::typical_section_2dof());
    let (ok, _, err) = asero(&["sample", "no-such-sample"]);
    assert!(!ok && err.contains("unknown sample 'no-such-sample'") && err.contains("goland"), "{err}");
    let tmp = tempfile::Builder::new().prefix("asero-sample-test-").tempdir().unwrap();
    let dir = tmp.path();
    let out_path = dir.join("s.json");
    let (ok, _, err) = asero(&["sample", "goland", "--out", out_path.to_str().unwrap()]);
    assert!(ok, "{err}");
    let back = asero_model::Model::from_json_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();
    assert_eq!(back, asero_aero::Samples::goland_wing());
    let (ok, _, err) = asero(&["sample", "goland", "--out", dir.join("s.txt").to_str().unwrap()]);
    assert!(!ok && err.contains("s.txt"), "{err}");
    assert!(!dir.join("s.txt").exists(), "no output on error");
}
