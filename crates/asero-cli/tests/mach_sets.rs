//! `--mach` on a model with several Mach sets: the set is picked, a fit file remembers its
//! Mach number and is refused for another set, a Mach number the model lacks is named.

use std::path::Path;
use std::process::Command;

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-{tag}-")).tempdir().unwrap()
}

/// The typical section with a second Mach set (Mach 0.7: the same tables scaled by 1.3, so
/// a fit of the wrong set shows in the numbers), and the Mach 0.7 set alone.
fn models(dir: &Path) -> (String, String) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/typical-section-ase.ron");
    let one = asero_model::Model::from_ron_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut second = one.aero.clone();
    second.mach = 0.7;
    for t in &mut second.tables {
        for x in t.re.iter_mut().chain(t.im.iter_mut()).flatten() {
            *x *= 1.3;
        }
    }
    let two = asero_model::Model { other_mach: vec![second.clone()], ..one.clone() };
    let alone = asero_model::Model { aero: second, ..one };
    let write = |name: &str, m: &asero_model::Model| {
        let p = dir.join(name);
        std::fs::write(&p, m.to_string_as(asero_model::Format::Ron)).unwrap();
        p.to_string_lossy().into_owned()
    };
    (write("two.ron", &two), write("alone.ron", &alone))
}

fn max_term_error(json: &str) -> f64 {
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    v["max_term_error"].as_f64().unwrap()
}

#[test]
fn mach_picks_the_set_and_a_fit_file_remembers_it() {
    let tmp = temp_dir("mach-sets");
    let dir = tmp.path();
    let (two, alone) = models(dir);
    // Without --mach: the first set, with a note naming the sets.
    let (ok, _, err) = asero(&["fit", &two, "--lags", "4", "--json"]);
    assert!(ok, "{err}");
    assert!(err.contains("Mach sets 0, 0.7") && err.contains("--mach"), "{err}");
    // --mach 0.7 fits the second set: the same fit as the model holding that set alone.
    let fit = dir.join("fit07.ron");
    let (ok, picked, err) =
        asero(&["fit", &two, "--mach", "0.7", "--lags", "4", "--json", "--out", fit.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(!err.contains("note:"), "{err}");
    let (ok, reference, err) = asero(&["fit", &alone, "--lags", "4", "--json"]);
    assert!(ok, "{err}");
    assert_eq!(max_term_error(&picked), max_term_error(&reference));
    assert!(std::fs::read_to_string(&fit).unwrap().contains("mach: 0.7"));
    // The Mach 0.7 fit file against the model's first set: refused, naming both.
    let fit = fit.to_str().unwrap();
    let ss = |extra: &[&str]| {
        let mut a = vec!["ss", two.as_str(), "--fit", fit, "--q", "2000", "--velocity", "150"];
        a.extend_from_slice(extra);
        asero(&a)
    };
    let (ok, _, err) = ss(&[]);
    assert!(!ok && err.contains("Mach 0.7") && err.contains("Mach 0"), "{err}");
    let (ok, _, err) = ss(&["--mach", "0.7"]);
    assert!(ok, "{err}");
}

#[test]
fn a_mach_number_the_model_lacks_is_named() {
    let tmp = temp_dir("mach-lacks");
    let dir = tmp.path();
    let (two, _) = models(dir);
    let (ok, _, err) = asero(&["fit", &two, "--mach", "0.9", "--lags", "4"]);
    assert!(!ok && err.contains("no Mach set at Mach 0.9") && err.contains("0, 0.7"), "{err}");
    let (ok, _, err) = asero(&["fit", &two, "--mach", "0,0.7", "--lags", "4"]);
    assert!(!ok && err.contains("one Mach number"), "{err}");
    for bad in ["nan", "-1", "1e308"] {
        let (ok, _, err) = asero(&["fit", &two, "--mach", bad]);
        assert!(!ok && err.contains("--mach"), "{bad}: {err}");
    }
}
