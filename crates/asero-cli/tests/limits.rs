//! The CLI's limits (docs/limits.md): inputs read with a size cap and only from regular
//! files, model sizes, lags and repetitions checked before anything is allocated, every
//! numeric flag range-checked as it is parsed, and no output written over an input.
//! Each error names the limit, the field or the range.

use std::path::Path;
use std::process::{Command, Output};

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into()
}

/// A fresh directory for one test, removed with everything in it when the guard drops
/// (`tempfile`: a unique name, so tests of one run never share it).
fn temp_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new().prefix(&format!("asero-cli-limits-{tag}-")).tempdir().unwrap()
}

/// Runs `args`, expects failure with `status` and every needle in stderr, and no panic.
fn fails(args: &[&str], status: i32, needles: &[&str]) {
    let out = asero(args);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(status), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{err}' lacks '{n}'");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn out_equal_to_input_is_refused() {
    let tmp = temp_dir("out");
    let dir = tmp.path();
    let model = dir.join("m.ron");
    std::fs::copy(fixture("typical-section-2dof.ron"), &model).unwrap();
    let original = std::fs::read(&model).unwrap();
    let m = model.to_str().unwrap();
    let symlink = dir.join("link.ron");
    std::os::unix::fs::symlink(&model, &symlink).unwrap();
    let hard = dir.join("hard.ron");
    std::fs::hard_link(&model, &hard).unwrap();
    let dotted = format!("{}/./m.ron", dir.display());
    for out in [m, &dotted, symlink.to_str().unwrap(), hard.to_str().unwrap()] {
        fails(&["fit", m, "--lags", "2", "--out", out], 1, &["refusing to overwrite an input", "m.ron"]);
        fails(&["fit", m, "--lags", "2", "--out", out, "--json"], 1, &["is the input file"]);
    }
    fails(&["flutter", m, "--lags", "2", "--density", "1", "--v-max", "4", "--loci", m], 1, &["is the input file"]);
    // `ss` and `reduce` write JSON: a model file in JSON.
    let json = dir.join("m.json");
    let j = json.to_str().unwrap();
    assert!(asero(&["sample", "typical-section-2dof", "--out", j]).status.success());
    let q = ["--lags", "2", "--q", "1", "--velocity", "2"];
    fails(&[&["ss", j, "--out", j][..], &q].concat(), 1, &["m.json: is the input file"]);
    fails(&[&["reduce", j, "--out", j, "--eliminate", "0", "--method", "static"][..], &q].concat(), 1, &["input file"]);
    // A fit file given with --fit is an input too.
    let fit = dir.join("fit.json");
    let f = fit.to_str().unwrap();
    assert!(asero(&["fit", m, "--lags", "2", "--out", f]).status.success());
    fails(&["ss", m, "--fit", f, "--q", "1", "--velocity", "2", "--out", f], 1, &["fit.json: is the input file"]);
    // A plot file that is a link to the model.
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).unwrap();
    std::os::unix::fs::symlink(&model, plots.join("fit-0-0.svg")).unwrap();
    let p = plots.to_str().unwrap();
    fails(&["fit", m, "--lags", "2", "--plot", p, "--plot-format", "svg"], 1, &["fit-0-0.svg: is the input file"]);
    // The planform of `build`.
    let planform = dir.join("wing.ron");
    std::fs::copy(fixture("planform/fighter-wing.ron"), &planform).unwrap();
    let w = planform.to_str().unwrap();
    fails(&["build", w, "--out", w], 1, &["wing.ron: is the input file"]);
    assert_eq!(std::fs::read(&model).unwrap(), original, "the model was changed");
    // Another path is fine.
    let other = dir.join("fit.ron");
    assert!(asero(&["fit", m, "--lags", "2", "--out", other.to_str().unwrap()]).status.success());
}

#[test]
fn device_input_is_refused() {
    let tmp = temp_dir("device");
    let dir = tmp.path();
    let zero = dir.join("zero.ron");
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let z = zero.to_str().unwrap();
    let model = fixture("typical-section-2dof.ron");
    let refused = "inputs are read from regular files only";
    fails(&["check", z], 1, &["zero.ron: is a device (after following links)", refused]);
    fails(&["check", "/dev/null.ron"], 1, &["cannot read"]);
    fails(&["ss", &model, "--fit", z, "--q", "1", "--velocity", "2"], 1, &["zero.ron: is a device"]);
    fails(&["fit", &model, "--constraints", z], 1, &["zero.ron: is a device"]);
    fails(&["build", z, "--out", dir.join("m.ron").to_str().unwrap()], 1, &["zero.ron: is a device"]);
    let op4 = dir.join("zero.op4");
    std::os::unix::fs::symlink("/dev/zero", &op4).unwrap();
    let import = ["--mass", "M", "--stiffness", "K", "--aero", "Q", "--k", "0,1", "--semichord", "1", "--out", "x.ron"];
    fails(&[&["import-op4", op4.to_str().unwrap()][..], &import].concat(), 1, &["zero.op4: is a device"]);
    // A directory, and a FIFO (which would block a plain read for ever).
    let folder = dir.join("folder.ron");
    std::fs::create_dir_all(&folder).unwrap();
    fails(&["check", folder.to_str().unwrap()], 1, &["is a directory", refused]);
    let fifo = dir.join("fifo.ron");
    if Command::new("mkfifo").arg(&fifo).status().is_ok_and(|s| s.success()) {
        fails(&["check", fifo.to_str().unwrap()], 1, &["is a FIFO", refused]);
    }
}

#[test]
fn oversized_input_is_refused_before_reading() {
    let tmp = temp_dir("big");
    let dir = tmp.path();
    let big = dir.join("big.ron");
    // Sparse: 257 MiB of length, no disk blocks.
    std::fs::File::create(&big).unwrap().set_len(257 << 20).unwrap();
    fails(
        &["check", big.to_str().unwrap()],
        1,
        &["big.ron: its size, 269484032 bytes,", "limit of 268435456 bytes (256 MiB)", "MAX_INPUT_BYTES", "limits.rs"],
    );
}

/// The 2-DOF section's model (the sample, as JSON) with `extra_gusts` more gusts (each a
/// column of Q) and, with `n_tables`, that many tables.
fn wide_model(extra_gusts: usize, n_tables: Option<usize>) -> String {
    let tmp = temp_dir("wide-src");
    let dir = tmp.path();
    let json = dir.join("m.json");
    assert!(asero(&["sample", "typical-section-2dof", "--out", json.to_str().unwrap()]).status.success());
    let mut m: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    std::fs::remove_dir_all(dir).unwrap();
    for i in 0..extra_gusts {
        m["gusts"].as_array_mut().unwrap().push(serde_json::json!({ "name": format!("g{i}") }));
    }
    let tables = m["aero"]["tables"].as_array_mut().unwrap();
    for t in tables.iter_mut() {
        for part in ["re", "im"] {
            for row in t[part].as_array_mut().unwrap() {
                let last = row.as_array().unwrap().last().unwrap().clone();
                row.as_array_mut().unwrap().extend(std::iter::repeat_n(last, extra_gusts));
            }
        }
    }
    if let Some(n) = n_tables {
        let template = tables.last().unwrap().clone();
        tables.clear();
        for i in 0..n {
            let mut t = template.clone();
            t["k"] = serde_json::json!(i as f64 * 0.01);
            tables.push(t);
        }
    }
    m.to_string()
}

#[test]
fn model_sizes_and_lag_states_are_limited() {
    let tmp = temp_dir("sizes");
    let dir = tmp.path();
    let write = |name: &str, text: String| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let wide = write("wide.json", wide_model(200, None));
    fails(
        &["check", &wide],
        1,
        &["wide.json: 201 control and gust columns is more than the limit of 200 (MAX_COLUMNS"],
    );
    let long = write("long.json", wide_model(0, Some(201)));
    fails(&["check", &long], 1, &["long.json: 201 aerodynamic tables is more than the limit of 200 (MAX_TABLES"]);
    // Roger's lags are per column: 100 lags x 42 columns of Q is over MAX_AERO_STATES,
    // refused before the fit allocates them (the minimum-state fit is not).
    let roger = write("roger.json", wide_model(39, Some(120)));
    fails(
        &["fit", &roger, "--method", "roger", "--lags", "100"],
        1,
        &["100 lags for 42 columns of Q make 4200 aerodynamic states, more than the limit of 4000 (MAX_AERO_STATES"],
    );
    // More --roots than MAX_LAGS.
    let roots: Vec<String> = (1..=101).map(|i| format!("{}", i as f64 * 0.01)).collect();
    let model = fixture("typical-section-2dof.ron");
    fails(&["fit", &model, "--roots", &roots.join(",")], 1, &["101 lag coefficients", "limit of 100 lags (MAX_LAGS"]);
    fails(&["fit", &model, "--lags", "99999999999"], 2, &["limit of 100 (MAX_LAGS"]);
    fails(&["fit", &model, "--lags", "1..99999999999"], 2, &["limit of 100 (MAX_LAGS"]);
}

#[test]
fn repetitions_are_limited() {
    let model = fixture("typical-section-2dof.ron");
    for n in ["99999999999", "0", "-1"] {
        let args = ["study", &model, "--density", "1", "--v-max", "4", &format!("--repetitions={n}")];
        let needle = if n == "-1" { "not a whole number" } else { "outside 1..=10000" };
        fails(&args, 2, &["--repetitions", needle]);
    }
    fails(&["study", &model, "--repetitions", "20000"], 2, &["MAX_REPETITIONS", "limits.rs"]);
}

#[test]
fn omega_max_must_be_positive() {
    let model = fixture("typical-section-2dof.ron");
    for w in ["-5", "0", "NaN", "inf", "1e300"] {
        let args = ["flutter", &model, "--density", "1", "--v-max", "4", &format!("--omega-max={w}")];
        fails(&args, 2, &["--omega-max", "omega_max = ", "(0, 1e8]", "beyond the tabulated k"]);
    }
}

#[test]
fn numeric_flags_state_their_range() {
    let m = fixture("typical-section-2dof.ron");
    let sweep = ["--density", "1", "--v-max", "4"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["ss", &m, "--q", "1", "--velocity", "1e-300"], "velocity = 1e-300 is outside [1e-6, 1e8]"),
        (vec!["ss", &m, "--q", "1e308", "--velocity", "1"], "q = 1e308 is outside [0, 1e12]"),
        (vec!["roots", &m, "--density", "-1", "--velocity", "1"], "density = -1 is outside [0, 1e6]"),
        (vec!["roots", &m, "--q", "1", "--velocity", "1", "--gains", "1e150,0"], "gain = 1e150 is outside [-1e6, 1e6]"),
        (
            vec!["flutter", &m, "--density", "1", "--v-max", "inf"],
            "velocity = inf is not finite; the range is [1e-6, 1e8]",
        ),
        (vec!["flutter", &m, "--density", "1", "--v-max", "4", "--v-min", "0"], "velocity = 0 is outside"),
        (vec!["flutter", &m, "--velocity", "2", "--q-max", "1e13"], "q = 1e13 is outside [0, 1e12]"),
        (vec!["flutter", &m, "--velocity", "2", "--q-max", "4", "--q-min", "-1"], "q = -1 is outside"),
        ([&["flutter", &m, "--gains", "NaN"][..], &sweep].concat(), "gain = NaN is not finite"),
        (vec!["fit", &m, "--roots", "1e300,0.3"], "lag root gamma = 1e300 is outside (0, 1000]"),
        (vec!["fit", &m, "--roots", "0,0.3"], "lag root gamma = 0 is outside (0, 1000]"),
        ([&["flutter", &m, "--roots", "-1,0.3"][..], &sweep].concat(), "lag root gamma = -1 is outside"),
        ([&["study", &m, "--eliminate-up-to", "0"][..], &sweep].concat(), "at least one mode"),
        (
            vec![
                "import-op4",
                "x.op4",
                "--mass",
                "M",
                "--stiffness",
                "K",
                "--aero",
                "Q",
                "--k",
                "0,-1",
                "--semichord",
                "1",
                "--out",
                "y.ron",
            ],
            "k = -1 is outside [0, 1000]",
        ),
        (
            vec![
                "import-op4",
                "x.op4",
                "--mass",
                "M",
                "--stiffness",
                "K",
                "--aero",
                "Q",
                "--k",
                "0,1",
                "--semichord",
                "0",
                "--out",
                "y.ron",
            ],
            "semichord = 0 is outside [1e-6, 1e9]",
        ),
        (
            vec![
                "import-op4",
                "x.op4",
                "--mass",
                "M",
                "--stiffness",
                "K",
                "--aero",
                "Q",
                "--k",
                "0,1",
                "--semichord",
                "1",
                "--mach",
                "NaN",
                "--out",
                "y.ron",
            ],
            "mach = NaN is not finite",
        ),
    ];
    for (args, needle) in cases {
        fails(&args, 2, &[needle]);
    }
    // min < max after parsing: the sweep's own check.
    fails(&["flutter", &m, "--density", "1", "--v-max", "1", "--v-min", "2"], 1, &["empty or reversed"]);
}

#[test]
fn roots_far_from_the_tables_are_warned_about() {
    // k_max = 1 for this model: a root of 50 is above 10 k_max.
    let out = asero(&["fit", &fixture("typical-section-2dof.ron"), "--roots", "50,0.3", "--fixed-roots"]);
    let err = stderr(&out);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("warning: --roots: gamma = 50 lies outside 1e-3 k_max .. 10 k_max = 0.001 .. 10"), "{err}");
    let out = asero(&["fit", &fixture("typical-section-2dof.ron"), "--roots", "0.05,0.3"]);
    assert!(!stderr(&out).contains("--roots"), "{}", stderr(&out));
}

/// An output folder whose name a file already has is refused as the flag is parsed (usage
/// error, status 2), before any work: the study and the response computed for seconds and
/// then failed, printing nothing.
#[test]
fn an_output_folder_that_is_a_file_is_refused_before_the_work() {
    let tmp = temp_dir("folder");
    let file = tmp.path().join("afile");
    std::fs::write(&file, b"x").unwrap();
    let file = file.to_string_lossy().to_string();
    let model = fixture("typical-section-ase.ron");
    fails(&["study", &model, "--plot", &file], 2, &["--plot <DIR>", "exists and is not a folder"]);
    fails(
        &["flutter", &model, "--density", "1", "--v-max", "4", "--plot", &file],
        2,
        &["--plot <DIR>", "not a folder"],
    );
    fails(
        &["response", &model, "--velocity", "2", "--density", "1", "--csv", &file],
        2,
        &["--csv <DIR>", "not a folder"],
    );
    assert_eq!(std::fs::read(&file).unwrap(), b"x", "the file is left alone");
}

/// A model file given as `--fit` says it looks like one (it printed only the parser's
/// complaint about a Rust type's fields); a `--constraints` word that is neither a set nor a
/// file name with an extension gets the flag's own message, not "unknown model file format".
#[test]
fn a_wrong_fit_or_constraints_argument_says_what_was_expected() {
    let model = fixture("two-mode-example.ron");
    fails(
        &["flutter", &model, "--fit", &model, "--density", "1.2", "--v-max", "20"],
        1,
        &["not a fit file (this looks like a model file: --fit takes what `asero fit --out` writes)"],
    );
    let out = asero(&["fit", &model, "--constraints", "weird"]);
    let err = stderr(&out);
    assert!(!out.status.success() && err.contains("--constraints weird: expected regular, special:<modes>"), "{err}");
    assert!(!err.contains("model file format"), "{err}");
}
