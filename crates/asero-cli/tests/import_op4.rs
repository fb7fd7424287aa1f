//! `asero import-op4` end to end on the OUTPUT4 files of `fixtures/reference/op4_stacked.py`
//! (several Mach numbers stacked under one name, control and gust columns, written by the
//! script's own writer, not by asero): the model file written holds the tables of the
//! script's JSON; bad files and bad counts are refused with one message naming the file,
//! the matrix and the position, and no model file is left behind.

use asero_model::{Aero, Format, Model};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn reference(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/reference").join(file)
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-op4-{tag}-")).tempdir().unwrap()
}

/// The script's expectations for one of its files.
fn expected(file: &str) -> Value {
    let text = std::fs::read_to_string(reference("op4_stacked.json")).unwrap();
    let all: Value = serde_json::from_str(&text).unwrap();
    all["files"][file].clone()
}

/// The script's `import-op4` arguments for `file`.
fn script_args(e: &Value) -> Vec<String> {
    e["args"].as_array().unwrap().iter().map(|a| a.as_str().unwrap().to_string()).collect()
}

/// `asero import-op4 FILE ARGS --out OUT`.
fn import(file: &Path, args: &[String], out: &Path) -> (bool, String, String) {
    let mut all = vec!["import-op4".to_string(), file.to_string_lossy().into()];
    all.extend(args.iter().cloned());
    all.extend(["--out".to_string(), out.to_string_lossy().into()]);
    asero(&all.iter().map(String::as_str).collect::<Vec<_>>())
}

/// Every entry of `got` within `tol` relative of the script's `want` (`tol` is the file
/// encoding's, from the JSON: 5e-10 for 10 printed digits, 2^-24 for single precision, 0
/// for double; the 1e-15 margin is the decimal parse's rounding of a printed number).
fn assert_rows(got: &[Vec<f64>], want: &Value, tol: f64, what: &str) {
    let want = want.as_array().unwrap();
    assert_eq!(got.len(), want.len(), "{what}: rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        let w = w.as_array().unwrap();
        assert_eq!(g.len(), w.len(), "{what}[{i}]: columns");
        for (j, (x, y)) in g.iter().zip(w).enumerate() {
            let y = y.as_f64().unwrap();
            let bound = if tol == 0.0 { 0.0 } else { (tol + 1e-15) * y.abs() };
            assert!((x - y).abs() <= bound, "{what}[{i}][{j}]: {x} vs {y} (tolerance {tol} relative)");
        }
    }
}

fn check_model(model: &Model, e: &Value) {
    let tol = e["relative_tolerance"].as_f64().unwrap();
    assert_rows(&model.mass, &e["mass"], tol, "mass");
    assert_rows(&model.stiffness, &e["stiffness"], tol, "stiffness");
    match &model.damping {
        Some(d) => assert_rows(d, &e["damping"], tol, "damping"),
        None => assert!(e["damping"].is_null(), "damping missing"),
    }
    for (c, want) in model.controls.iter().zip(e["mass_coupling"].as_array().unwrap()) {
        match &c.mass_coupling {
            Some(col) => assert_rows(std::slice::from_ref(col), &Value::Array(vec![want.clone()]), tol, &c.name),
            None => assert!(want.is_null(), "{}: mass coupling missing", c.name),
        }
    }
    let names =
        |v: &Value| -> Vec<String> { v.as_array().unwrap().iter().map(|s| s.as_str().unwrap().into()).collect() };
    assert_eq!(model.controls.iter().map(|c| c.name.clone()).collect::<Vec<_>>(), names(&e["controls"]));
    assert_eq!(model.gusts.iter().map(|g| g.name.clone()).collect::<Vec<_>>(), names(&e["gusts"]));
    assert_eq!(model.semichord, e["semichord"].as_f64().unwrap());
    let sets: Vec<&Aero> = std::iter::once(&model.aero).chain(&model.other_mach).collect();
    let want_sets = e["mach_sets"].as_array().unwrap();
    assert_eq!(sets.len(), want_sets.len(), "Mach sets");
    for (s, w) in sets.iter().zip(want_sets) {
        assert_eq!(s.mach, w["mach"].as_f64().unwrap());
        let tables = w["tables"].as_array().unwrap();
        assert_eq!(s.tables.len(), tables.len(), "Mach {}: tables", s.mach);
        for (t, wt) in s.tables.iter().zip(tables) {
            assert_eq!(t.k, wt["k"].as_f64().unwrap());
            let what = format!("Mach {} k {}", s.mach, t.k);
            assert_rows(&t.re, &wt["re"], tol, &format!("{what} re"));
            assert_rows(&t.im, &wt["im"], tol, &format!("{what} im"));
        }
    }
}

#[test]
fn each_stacked_file_imports_to_the_scripts_tables() {
    let tmp = temp_dir("tables");
    let dir = tmp.path();
    for file in ["op4_stacked_records.op4", "op4_stacked_side.op4", "op4_stacked_per_mach.op4"] {
        let e = expected(file);
        for ext in ["ron", "json"] {
            let out = dir.join(format!("{file}.{ext}"));
            let (ok, stdout, stderr) = import(&reference(file), &script_args(&e), &out);
            assert!(ok, "{file}: {stderr}");
            assert_eq!(stderr, "", "{file}: nothing on stderr");
            assert!(stdout.ends_with(&format!("model written to {}\n", out.display())), "{stdout}");
            let text = std::fs::read_to_string(&out).unwrap();
            let model = Model::from_str_as(&text, Format::from_path(&out).unwrap()).unwrap();
            check_model(&model, &e);
            assert!(model.name.starts_with(file), "{}", model.name);
            // One line per Mach set with its k, and one per control and gust.
            for set in e["mach_sets"].as_array().unwrap() {
                let k: Vec<String> =
                    set["tables"].as_array().unwrap().iter().map(|t| t["k"].as_f64().unwrap().to_string()).collect();
                let line = format!("Mach {}: k = {}\n", set["mach"].as_f64().unwrap(), k.join(", "));
                assert!(stdout.contains(&line), "{file}: no '{line}' in\n{stdout}");
            }
            assert!(stdout.contains("control 'aileron': column 4"), "{stdout}");
            assert!(stdout.contains("control 'tab': column 5"), "{stdout}");
            assert!(stdout.contains("gust 'vertical': per unit gust angle"), "{stdout}");
        }
    }
}

#[test]
fn the_report_says_what_was_dropped_and_what_is_missing() {
    let tmp = temp_dir("report");
    let dir = tmp.path();
    let e = expected("op4_stacked_records.op4");
    let (ok, stdout, stderr) = import(&reference("op4_stacked_records.op4"), &script_args(&e), &dir.join("m.ron"));
    assert!(ok, "{stderr}");
    for line in [
        "read QHH: 8 tables of 5 x 5 (columns: 3 modes, 2 controls), 8 matrices of that name, one per table\n",
        "read QHG: 8 gust tables of 5 x 1, 8 matrices of that name, one per table\n",
        "dropped the 2 extra-point rows of QHH (the controls' hinge moments; the model has one equation per mode)\n",
        "MHH, KHH, BHH hold the extra points: mass coupling from MHH's columns, their own rows and columns dropped\n",
        "control 'aileron': column 4, mass coupling, no actuator: locked (delta = 0)",
        "units: si",
    ] {
        assert!(stdout.contains(line), "no '{line}' in\n{stdout}");
    }
    // Without --mach and --units the report says what was assumed.
    let side = expected("op4_stacked_side.op4");
    let args: Vec<String> = script_args(&side);
    let mach = args.iter().position(|a| a == "--mach").unwrap();
    let first_k = args.iter().position(|a| a == "--k").unwrap();
    let mut one_mach: Vec<String> = args[..mach].to_vec();
    one_mach.extend(args[mach + 2..first_k + 2].iter().cloned());
    one_mach.extend(args[first_k + 4..].iter().cloned());
    // One Mach number (the default, 0) with the first k list only: 4 tables asked of the 9
    // in the file, refused.
    let (ok, _, stderr) = import(&reference("op4_stacked_side.op4"), &one_mach, &dir.join("one.ron"));
    assert!(!ok);
    assert!(stderr.contains("but 4 tables were given (4 values of k)"), "{stderr}");
    // An actuator given once is every control's.
    let with_actuator = [args.clone(), vec!["--actuator".into(), "1e6,3e4,300".into()]].concat();
    let (ok, stdout, stderr) = import(&reference("op4_stacked_side.op4"), &with_actuator, &dir.join("a.ron"));
    assert!(ok, "{stderr}");
    assert!(stdout.contains("control 'tab': column 5, no mass coupling, actuator a0 = 1000000, a1 = 30000, a2 = 300"));
    assert!(stdout.contains("units not given (--units)"), "{stdout}");
}

/// `asero import-op4` on `file` with `args` fails with status 1, each needle on stderr, the
/// message once, and no model file.
fn refused(file: &Path, args: &[String], needles: &[&str]) -> String {
    // A fresh folder per call (tests run in parallel), never beside the fixtures.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let tmp = temp_dir(&format!("refused-{}", CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed)));
    let dir = tmp.path();
    let out = dir.join("model.ron");
    let (ok, stdout, stderr) = import(file, args, &out);
    assert!(!ok, "accepted: {stdout}");
    assert_eq!(stdout, "", "nothing on stdout when refused");
    for n in needles {
        assert!(stderr.contains(n), "no '{n}' in\n{stderr}");
        assert_eq!(stderr.matches(n).count(), 1, "'{n}' more than once in\n{stderr}");
    }
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(!out.exists(), "{} written", out.display());
    assert_eq!(std::fs::read_dir(dir).unwrap().count(), 0, "a file left in {}", dir.display());
    std::fs::remove_dir_all(dir).unwrap();
    stderr
}

fn with(args: &[String], flag: &str, value: &str) -> Vec<String> {
    let mut a = args.to_vec();
    let i = a.iter().position(|x| x == flag).unwrap();
    a[i + 1] = value.into();
    a
}

#[test]
fn a_validation_message_is_printed_once() {
    let e = expected("op4_stacked_records.op4");
    let file = reference("op4_stacked_records.op4");
    // An actuator the model refuses (a0 = 0): the model's validation, said once (it was
    // said twice: as the import's message and again as its source).
    let args = [script_args(&e), vec!["--actuator".into(), "0,1,1".into()]].concat();
    let stderr = refused(
        &file,
        &args,
        &["the imported model is invalid: ", "controls[0].actuator.third_order.a0: value 0 is out of range"],
    );
    assert!(stderr.starts_with(&format!("error: {}: the imported model is invalid: ", file.display())), "{stderr}");
    // Unsorted k is said in the flag's words, before the file is read (the model's check
    // named aero[0].tables[2].k).
    let args = with(&script_args(&e), "--k", "0.001,0.3,0.1,0.6");
    let (ok, _, stderr) = import(&file, &args, &temp_dir("unsorted").path().join("m.ron"));
    assert!(!ok);
    assert!(
        stderr.contains(
            "'--k <K,K,...>': value 3 (k = 0.1) does not exceed value 2 (k = 0.3): the k of the file's tables"
        ),
        "{stderr}"
    );
}

#[test]
fn bad_files_are_refused_naming_the_file_matrix_and_position() {
    let tmp = temp_dir("bad");
    let dir = tmp.path();
    let e = expected("op4_stacked_records.op4");
    let args = script_args(&e);
    let text = std::fs::read_to_string(reference("op4_stacked_records.op4")).unwrap();

    let empty = dir.join("empty.op4");
    std::fs::write(&empty, "").unwrap();
    refused(&empty, &args, &[&format!("error: {}: ", empty.display()), "empty"]);

    // NaN for MHH(1, 1), on line 3.
    let nan = dir.join("nan.op4");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[2].replace_range(0..16, &format!("{:>16}", "NaN"));
    std::fs::write(&nan, lines.join("\n") + "\n").unwrap();
    refused(&nan, &args, &[&format!("{}: line 3 (matrix MHH): entry (1, 1) is NaN", nan.display())]);

    // 1e309 overflows to infinity (three exponent digits: Fortran drops the E).
    let inf = dir.join("inf.op4");
    lines[2] = text.lines().nth(2).unwrap().to_string();
    lines[2].replace_range(0..16, "  1.00000000+309");
    std::fs::write(&inf, lines.join("\n") + "\n").unwrap();
    refused(
        &inf,
        &args,
        &[&format!("{}: line 3 (matrix MHH): entry (1, 1) is inf, not a finite number", inf.display())],
    );

    // 1e308 is finite but beyond what a model holds (1e100): named by matrix, entry and
    // table. Line 114 is the second column of the 4th QHH (Mach 0.5, k = 0.6): its first
    // field is the imaginary part of row 3.
    let big = dir.join("big.op4");
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(lines[111].starts_with("       2       1      10"), "{}", lines[111]);
    lines[113].replace_range(0..16, "  1.00000000+308");
    std::fs::write(&big, lines.join("\n") + "\n").unwrap();
    refused(
        &big,
        &args,
        &[&format!(
            "error: {}: aero: matrix QHH (4 of 8 of that name), entry (3, 2), is 1e308: beyond 1e100, the largest \
             magnitude a model holds; in the table of Mach 0.5, k = 0.6",
            big.display()
        )],
    );
    // ... and in MHH's coupling column of the tab (row 1, column 5: the first field of line
    // 11, column 5's record).
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(lines[9].starts_with("       5       1       5"), "{}", lines[9]);
    lines[10].replace_range(0..16, "  -1.0000000+300");
    let big_mass = dir.join("big_mass.op4");
    std::fs::write(&big_mass, lines.join("\n") + "\n").unwrap();
    refused(
        &big_mass,
        &args,
        &[&format!("{}: mass: matrix MHH, entry (1, 5), is -1e300: beyond 1e100", big_mass.display())],
    );

    // The file cut in the middle of the last QHG.
    let cut = dir.join("cut.op4");
    let n = text.lines().count();
    std::fs::write(&cut, text.lines().take(n - 3).collect::<Vec<_>>().join("\n") + "\n").unwrap();
    refused(&cut, &args, &[&format!("{}: line", cut.display()), "(matrix QHG)", "ends early"]);

    // A binary file cut inside a record.
    let side = std::fs::read(reference("op4_stacked_side.op4")).unwrap();
    let bin = dir.join("cut_binary.op4");
    std::fs::write(&bin, &side[..side.len() - 30]).unwrap();
    let side_args = script_args(&expected("op4_stacked_side.op4"));
    refused(&bin, &side_args, &[&format!("{}: byte", bin.display()), "(matrix QHHL)", "ends early"]);
}

#[test]
fn counts_that_do_not_match_the_file_are_refused_naming_the_matrices() {
    let e = expected("op4_stacked_records.op4");
    let file = reference("op4_stacked_records.op4");
    let args = script_args(&e);
    let name = file.display().to_string();
    // One Mach number for a file of two: 8 tables asked as 4.
    let one_mach = with(&args, "--mach", "0.5");
    refused(
        &file,
        &one_mach,
        &[&format!("{name}: aero: 8 matrices named QHH (each 5 x 5)"), "8 tables of 5 columns", "4 tables were given"],
    );
    // One matrix for two roles: a slip of the command line, refused before the file is read.
    let mass = args[args.iter().position(|x| x == "--mass").unwrap() + 1].clone();
    let same = with(&args, "--stiffness", &mass);
    refused(&file, &same, &[&format!("--mass and --stiffness both name the matrix {mass}")]);
    // Three Mach numbers for a file of two.
    let three = with(&args, "--mach", "0.5,0.8,0.9");
    refused(&file, &three, &["12 tables were given (Mach 0.5: 4 k, Mach 0.8: 4 k, Mach 0.9: 4 k)"]);
    // One control too few where MHH holds the modes only: tables of the wrong width. (Where
    // MHH holds the extra points, as in this file, one control fewer is one mode more: the
    // sizes cannot tell, and the report's "columns: 4 modes, 1 control" says which.)
    let side = reference("op4_stacked_side.op4");
    let one_control = with(&script_args(&expected("op4_stacked_side.op4")), "--controls", "aileron");
    refused(
        &side,
        &one_control,
        &[&format!("{}: aero: matrix QHHL (3 x 54)", side.display()), "5-column tables (3 modes, 1 control, 1 gust)"],
    );
    // A gust matrix that is not in the file.
    let no_gust = with(&args, "--gust-matrix", "QHGL");
    refused(&file, &no_gust, &["gust: no matrix named 'QHGL' in the file (it has: MHH, KHH, BHH, QHH, QHG"]);
    // A missing structural matrix.
    refused(&file, &with(&args, "--mass", "MAA"), &["mass: no matrix named 'MAA'"]);
    // --k three times for two Mach numbers, and an actuator for two controls given thrice.
    let mut ks = args.clone();
    ks.extend(["--k".into(), "0.001,0.2".into(), "--k".into(), "0.001,0.4".into()]);
    refused(&file, &ks, &["--k is given 3 times for 2 Mach numbers (--mach 0.5,0.8)"]);
    let mut acts = args.clone();
    for _ in 0..3 {
        acts.extend(["--actuator".into(), "1e6,3e4,300".into()]);
    }
    refused(&file, &acts, &["--actuator is given 3 times for 2 controls (aileron, tab)"]);
    // A Mach set with a k missing: the side-by-side file's second k list one short.
    let side = reference("op4_stacked_side.op4");
    let side_args = script_args(&expected("op4_stacked_side.op4"));
    let second_k = side_args.iter().rposition(|a| a == "--k").unwrap();
    let mut short = side_args.clone();
    short[second_k + 1] = "0,0.05,0.2,0.5".into();
    refused(
        &side,
        &short,
        &[
            &format!("{}: aero: matrix QHHL (3 x 54): its 54 columns are 9 tables of 6 columns", side.display()),
            "but 8 tables were given (Mach 0.5: 4 k, Mach 0.9: 4 k)",
        ],
    );
    // The same Mach number twice.
    refused(&file, &with(&args, "--mach", "0.5,0.5"), &["the imported model is invalid: aero[1].mach"]);
}

/// An import beyond the model limits every command applies (here `MAX_MODES` = 1000) is
/// refused with that limit's message, and no model file is written (before, the file was
/// written and every later command refused it). The OUTPUT4 file is sparse (strings), so
/// the test writes a few kilobytes for 1001 modes.
#[test]
fn import_beyond_the_model_limits_writes_nothing() {
    use asero_io::op4::{self, Encoding, Form, Layout, Op4Matrix, Precision, WriteOptions};
    let n = 1001;
    let diag = |scale: f64| -> Vec<f64> {
        let mut v = vec![0.0; n * n];
        for i in 0..n {
            v[i * n + i] = scale * (i + 1) as f64;
        }
        v
    };
    // Three tables side by side (QHHL's layout), one nonzero entry each.
    let mut q = vec![num_complex::Complex64::new(0.0, 0.0); 3 * n * n];
    for t in 0..3 {
        q[t * n * n] = num_complex::Complex64::new(-0.1, 0.2 * t as f64);
    }
    let matrices = vec![
        Op4Matrix::real("MHH", n, n, Form::Square, Precision::Double, diag(1.0)),
        Op4Matrix::real("KHH", n, n, Form::Square, Precision::Double, diag(100.0)),
        Op4Matrix::complex("QHH", n, 3 * n, Form::Rectangular, Precision::Double, q),
    ];
    let options = WriteOptions { layout: Layout::Sparse, ..WriteOptions::new(Encoding::Ascii) };
    let tmp = temp_dir("too-many-modes");
    let dir = tmp.path();
    let file = dir.join("big.op4");
    std::fs::write(&file, op4::write(&matrices, &options).unwrap()).unwrap();
    let out = dir.join("big.ron");
    let (ok, _, err) = asero(&[
        "import-op4",
        file.to_str().unwrap(),
        "--mass",
        "MHH",
        "--stiffness",
        "KHH",
        "--aero",
        "QHH",
        "--k",
        "0,0.1,0.2",
        "--semichord",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!ok, "the import must fail");
    assert!(err.contains("big.op4: 1001 modes is more than the limit of 1000 (MAX_MODES"), "{err}");
    assert!(!out.exists(), "no model file is written");
}
