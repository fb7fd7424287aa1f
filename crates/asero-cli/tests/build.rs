//! `asero build PLANFORM --out MODEL`: the file it writes is the library's model, and a
//! bad planform is an error naming the file and the field.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).current_dir(root()).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-build-test-{name}-")).tempdir().unwrap()
}

#[test]
fn build_writes_the_library_model() {
    let tmp = temp_dir("ok");
    let dir = tmp.path();
    for ext in ["ron", "json"] {
        let out = dir.join(format!("fighter.{ext}"));
        let (ok, stdout, err) = asero(&["build", "fixtures/planform/fighter-wing.ron", "--out", out.to_str().unwrap()]);
        assert!(ok, "{err}");
        assert!(stdout.contains("100 boxes; 11 modes, 4 controls, 1 gusts, 1 sensors"), "{stdout}");
        // The file written is named once, last, as every command that writes one does.
        assert!(stdout.ends_with(&format!("\nmodel written to {}\n", out.display())), "{stdout}");
        assert_eq!(stdout.matches("written").count(), 1, "{stdout}");
        let text = std::fs::read_to_string(&out).unwrap();
        let written = asero_model::Model::from_str_as(&text, asero_model::Format::from_path(&out).unwrap()).unwrap();
        // The same code on the same machine: the numbers round-trip exactly (RON and JSON
        // print floats to round-trip).
        assert_eq!(written, asero_wing::Samples::fighter_wing());
    }
}

#[test]
fn a_bad_planform_names_the_file_and_the_field() {
    let tmp = temp_dir("bad");
    let dir = tmp.path();
    let text = std::fs::read_to_string(root().join("fixtures/planform/fighter-wing.ron")).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, text.replacen("hinge: 0.75", "hinge: 1.2", 1)).unwrap();
    let out = dir.join("out.ron");
    let (ok, _, err) = asero(&["build", bad.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.starts_with("error: ") && err.contains("bad.ron") && err.contains("controls[2].hinge (te_inboard)"),
        "{err}"
    );
    assert!(err.contains("outside the surface"), "{err}");
    assert!(!out.exists(), "no output is written on an error");
    let (ok, _, err) = asero(&["build", "no/such/planform.ron", "--out", out.to_str().unwrap()]);
    assert!(!ok && err.contains("no/such/planform.ron: cannot read"), "{err}");
}
