//! What users read (issue #16, item 6): the study header in words with units, numbers
//! rounded to significant digits with an exponent where needed, tables sized to their
//! content, output errors that name the path given, files with a byte-order mark,
//! `sample --list`, `check --json`, and one `... written to PATH` line per file written.

use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-polish-{tag}-")).tempdir().unwrap()
}

/// The 2-DOF section with its modes renamed (`h` → `plunge`, `alpha` → `alpha`), written
/// to `dir`: long names for the table tests.
fn renamed_section(dir: &Path, plunge: &str) -> String {
    let text = std::fs::read_to_string(fixture("typical-section-2dof.ron")).unwrap();
    let renamed = text.replacen("\"h\",", &format!("\"{plunge}\","), 1);
    assert_ne!(renamed, text, "the fixture names its first mode \"h\"");
    let path = dir.join("renamed.ron");
    std::fs::write(&path, renamed).unwrap();
    path.to_string_lossy().into()
}

/// The character offsets at which each header name of `header` ends.
fn header_ends(header: &str, names: &[&str]) -> Vec<usize> {
    names
        .iter()
        .map(|n| {
            let b = header.find(n).unwrap_or_else(|| panic!("no column {n} in {header}"));
            header[..b].chars().count() + n.chars().count()
        })
        .collect()
}

/// Every row's right-aligned cell ends where its header ends: the character before the
/// end is not a space and the one at the end is a space or the end of the line.
fn assert_right_aligned(rows: &[&str], ends: &[usize], text: &str) {
    for row in rows {
        let chars: Vec<char> = row.chars().collect();
        for &e in ends {
            assert!(e <= chars.len() && chars[e - 1] != ' ', "a cell does not end at column {e}:\n{text}");
            assert!(e == chars.len() || chars[e] == ' ', "a cell runs past column {e}:\n{text}");
        }
    }
}

#[test]
fn the_study_header_is_words_with_units_not_debug_text() {
    let model = fixture("typical-section-3dof.ron");
    let (ok, out, err) = asero(&[
        "study",
        &model,
        "--density",
        "1.225",
        "--v-min",
        "30",
        "--v-max",
        "600",
        "--eliminate-up-to",
        "1",
        "--repetitions",
        "1",
        "--no-pk-check",
    ]);
    assert!(ok, "{err}");
    let first = out.lines().next().unwrap();
    assert!(first.ends_with("speed sweep 30 to 600 m/s at density 1.225 kg/m^3"), "{first}");
    // No Rust debug text anywhere (`Velocity { density: …`, `Some(…)`).
    for debug in ["Velocity {", "DynamicPressure {", "Some(", "None"] {
        assert!(!out.contains(debug), "{debug} in\n{out}");
    }
    let full = out.lines().find(|l| l.starts_with("full model, open loop:")).expect("the full model's point");
    assert!(full.contains(" Pa, V_f = ") && full.contains(" m/s, omega_f = ") && full.ends_with(" Hz)"), "{full}");
    let t3 = out.lines().find(|l| l.starts_with("Table 3:")).unwrap();
    assert!(t3.contains(" Pa, V = ") && t3.ends_with(" m/s)"), "{t3}");
}

#[test]
fn numbers_are_significant_digits_with_an_exponent_where_needed() {
    let tmp = temp_dir("numbers");
    let dir = tmp.path();
    // A last table at k = 1e99 (the model file allows magnitudes up to 1e100): `{}` would
    // print it as 100 digits.
    let text = std::fs::read_to_string(fixture("typical-section-2dof.ron")).unwrap();
    let far = text.replacen("k: 1.0,", "k: 1e99,", 1);
    assert_ne!(far, text);
    let path = dir.join("far.ron");
    std::fs::write(&path, far).unwrap();
    let (ok, out, err) = asero(&["check", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    let aero = out.lines().find(|l| l.starts_with("aero ")).unwrap();
    assert!(aero.ends_with("k from 0 to 1e99"), "{aero}");
    // q = 1 at V = 3 is a density of 2/9: six significant digits, not 0.2222222222222222.
    let (ok, out, err) =
        asero(&["roots", &fixture("typical-section-2dof.ron"), "--lags", "2", "--q", "1", "--velocity", "3"]);
    assert!(ok, "{err}");
    let first = out.lines().next().unwrap();
    assert_eq!(first, "roots at q = 1 model units, V = 3 model units, density = 0.222222 model units");
    // No number anywhere in the text has more than six significant digits.
    for word in out.split(|c: char| c.is_whitespace() || c == ',') {
        if word.parse::<f64>().is_ok() {
            let mantissa = word.split('e').next().unwrap().trim_start_matches('-');
            let digits = mantissa.replace('.', "").trim_start_matches('0').len();
            assert!(digits <= 6, "{word} in\n{out}");
        }
    }
}

#[test]
fn tables_are_sized_to_long_names() {
    let tmp = temp_dir("tables");
    let dir = tmp.path();
    let long = "first_bending_mode_of_the_outboard_wing_panel";
    let model = renamed_section(dir, long);
    let (ok, out, err) = asero(&["roots", &model, "--lags", "2", "--q", "1", "--velocity", "2"]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let header = lines[1];
    assert!(header.starts_with("branch"), "{out}");
    let ends = header_ends(header, &["Re (1/s)", "Im (rad/s)", "|lambda| (rad/s)", "Hz", "zeta"]);
    assert!(lines[2..].iter().any(|l| l.starts_with(long)), "{out}");
    assert_right_aligned(&lines[2..], &ends, &out);
    // The fit's term-error matrix keeps the whole name (it used to cut it to 12 characters).
    let (ok, out, err) = asero(&["fit", &model, "--lags", "2"]);
    assert!(ok, "{err}");
    let matrix = out.split("term errors").nth(1).expect("the term-error matrix");
    let rows: Vec<&str> = matrix.lines().skip(1).filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(rows.len(), 3, "a header and two modes:\n{matrix}");
    assert!(rows[1].trim_start().starts_with(long), "{matrix}");
    let ends = header_ends(rows[0], &[long, "alpha", "gust"]);
    assert_right_aligned(&rows[1..], &ends, matrix);
}

#[test]
fn an_output_in_a_missing_folder_names_the_path_given() {
    let tmp = temp_dir("nosuchdir");
    let dir = tmp.path();
    let out = dir.join("nosuchdir").join("fit.ron");
    let (ok, stdout, err) =
        asero(&["fit", &fixture("typical-section-2dof.ron"), "--lags", "2", "--out", out.to_str().unwrap()]);
    assert!(!ok, "{stdout}");
    assert!(err.contains(&format!("{}: cannot write", out.display())), "{err}");
    assert!(err.contains("does not exist"), "{err}");
    assert!(!err.contains(".tmp"), "the temporary file is named: {err}");
    // Refused before the work: the plots, written after the fit, are not.
    let plots = dir.join("plots");
    let (ok, _, err) = asero(&[
        "fit",
        &fixture("typical-section-2dof.ron"),
        "--lags",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
    ]);
    assert!(!ok && err.contains("does not exist"), "{err}");
    assert!(!plots.exists(), "the fit ran before the output was refused");
    // A file where the folder should be.
    let file = dir.join("plain-file");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("sys.json");
    let (ok, _, err) = asero(&[
        "ss",
        &fixture("typical-section-2dof.ron"),
        "--lags",
        "2",
        "--q",
        "1",
        "--velocity",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(err.contains(&format!("{}: cannot write", out.display())) && err.contains("is not a folder"), "{err}");
    assert!(!err.contains(".tmp"), "{err}");
}

#[test]
fn files_with_a_byte_order_mark_read_and_utf16_is_named() {
    let tmp = temp_dir("bom");
    let dir = tmp.path();
    let (_, plain, _) = asero(&["check", &fixture("two-mode-example.json")]);
    for name in ["two-mode-example.json", "two-mode-example.ron"] {
        let mut bytes = vec![0xEF, 0xBB, 0xBF];
        bytes.extend(std::fs::read(fixture(name)).unwrap());
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let (ok, out, err) = asero(&["check", path.to_str().unwrap()]);
        assert!(ok, "{name} with a byte-order mark: {err}");
        // The same summary as the file without the mark (the twins hold the same model).
        assert_eq!(out, plain, "{name}");
    }
    // A fit file too (every JSON/RON reader goes through the same one).
    let fit = dir.join("fit.json");
    let model = fixture("typical-section-2dof.ron");
    let (ok, _, err) = asero(&["fit", &model, "--lags", "2", "--out", fit.to_str().unwrap()]);
    assert!(ok, "{err}");
    let mut bytes = vec![0xEF, 0xBB, 0xBF];
    bytes.extend(std::fs::read(&fit).unwrap());
    std::fs::write(&fit, bytes).unwrap();
    let (ok, _, err) = asero(&["roots", &model, "--fit", fit.to_str().unwrap(), "--q", "1", "--velocity", "2"]);
    assert!(ok, "a fit file with a byte-order mark: {err}");
    // UTF-16 (what "Unicode" means in Notepad's menu): refused, saying what it is.
    let text = std::fs::read_to_string(fixture("two-mode-example.json")).unwrap();
    let mut utf16 = vec![0xFF, 0xFE];
    utf16.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    let path = dir.join("utf16.json");
    std::fs::write(&path, utf16).unwrap();
    let (ok, _, err) = asero(&["check", path.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("utf16.json") && err.contains("UTF-16 little-endian") && err.contains("UTF-8"), "{err}");
}

#[test]
fn sample_list_names_and_describes_every_sample() {
    let (ok, out, err) = asero(&["sample", "--list"]);
    assert!(ok, "{err}");
    let names: Vec<&str> = out.lines().map(|l| l.split_whitespace().next().unwrap()).collect();
    let mut expected: Vec<&str> = asero_aero::Samples::NAMES.to_vec();
    expected.extend(["fighter-wing", "ha145b"]);
    assert_eq!(names, expected);
    // Each line has a description, in one column.
    let start = |l: &str| {
        let name_end = l.find(' ').expect("a description after the name");
        name_end + l[name_end..].find(|c| c != ' ').expect("a description")
    };
    let starts: Vec<usize> = out.lines().map(start).collect();
    assert!(starts.iter().all(|&s| s == starts[0]), "{out}");
    // The two new samples: the default model as `asero_wing` builds it (what `asero study`
    // without a model studies; RON round-trips every f64, so equality is exact), and
    // HA145B as imported from Nastran's OUTPUT4 file (fixtures/ha145b.ron).
    let (ok, out, err) = asero(&["sample", "fighter-wing"]);
    assert!(ok, "{err}");
    assert_eq!(asero_model::Model::from_ron_str(&out).unwrap(), asero_wing::Samples::fighter_wing());
    let (ok, out, err) = asero(&["sample", "ha145b"]);
    assert!(ok, "{err}");
    let text = std::fs::read_to_string(fixture("ha145b.ron")).unwrap();
    assert_eq!(asero_model::Model::from_ron_str(&out).unwrap(), asero_model::Model::from_ron_str(&text).unwrap());
}

#[test]
fn check_json_is_the_summary_as_data() {
    let path = fixture("typical-section-ase.ron");
    let (ok, out, err) = asero(&["check", &path, "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let model = asero_model::Model::from_ron_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "asero-check-report");
    assert_eq!(v["valid"], true);
    assert_eq!(v["model"], model.name.as_str());
    assert_eq!(v["units"], "si");
    assert_eq!(v["modes"], serde_json::json!(model.modes));
    assert_eq!(v["controls"].as_array().unwrap().len(), model.n_controls());
    assert_eq!(v["q_columns"], model.n_columns());
    let k: Vec<f64> = v["mach_sets"][0]["k"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(k, model.k_values());
    // The frequencies are those of asero_model, and hz = omega / 2 pi, omega^2 = omega_squared
    // (to round-off: 4 ulp of the square root and the division).
    let reference = asero_model::natural_frequencies(&model);
    let listed = v["natural_frequencies"].as_array().unwrap();
    assert_eq!(listed.len(), reference.len());
    for (f, w) in listed.iter().zip(reference) {
        let (omega, hz, w2) =
            (f["omega"].as_f64().unwrap(), f["hz"].as_f64().unwrap(), f["omega_squared"].as_f64().unwrap());
        assert_eq!(Some(omega), w);
        assert!((hz * 2.0 * std::f64::consts::PI - omega).abs() <= 4.0 * f64::EPSILON * omega, "{f}");
        assert!((omega * omega - w2).abs() <= 4.0 * f64::EPSILON * w2, "{f}");
    }
    // An invalid file: the JSON says so on stdout, the error is on stderr, status 1.
    let bad = fixture("invalid/mass-not-symmetric.ron");
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(["check", &bad, "--json"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["valid"], false);
    let error = v["error"].as_str().unwrap();
    assert!(error.contains("mass-not-symmetric.ron") && error.contains("mass: not symmetric"), "{error}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("mass: not symmetric"));
}

#[test]
fn every_file_written_is_named_once_on_stdout() {
    let tmp = temp_dir("written");
    let dir = tmp.path();
    let model = fixture("typical-section-ase.ron");
    let p = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let flight = ["--q", "2000", "--velocity", "150"];
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec!["sample".into(), "goland".into(), "--out".into(), p("goland.json")],
            format!("model written to {}", p("goland.json")),
        ),
        (
            [vec!["fit".into(), model.clone(), "--lags".into(), "4".into(), "--out".into(), p("fit.ron")]].concat(),
            format!("fit written to {}", p("fit.ron")),
        ),
        (
            [
                vec!["ss".into(), model.clone(), "--lags".into(), "4".into()],
                flight.iter().map(|s| s.to_string()).collect(),
                vec!["--out".into(), p("sys.mat")],
            ]
            .concat(),
            format!("system written to {}", p("sys.mat")),
        ),
        (
            [
                vec!["reduce".into(), model.clone(), "--lags".into(), "4".into()],
                flight.iter().map(|s| s.to_string()).collect(),
                vec![
                    "--eliminate".into(),
                    "1".into(),
                    "--method".into(),
                    "static".into(),
                    "--out".into(),
                    p("red.json"),
                ],
            ]
            .concat(),
            format!("system written to {}", p("red.json")),
        ),
    ];
    for (args, line) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, out, err) = asero(&args);
        assert!(ok, "{args:?}: {err}");
        assert_eq!(out.lines().filter(|l| l.contains("written to")).collect::<Vec<_>>(), [line.as_str()], "{args:?}");
        assert!(out.ends_with(&format!("{line}\n")), "{args:?}: {out}");
        assert!(!err.contains("written"), "{args:?}: {err}");
    }
    // With --json, stdout is the JSON alone (it names the file in `out`).
    let (ok, out, err) = asero(&["fit", &model, "--lags", "4", "--out", &p("fit2.ron"), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["out"], p("fit2.ron"));
}
