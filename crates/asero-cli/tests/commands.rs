//! The numerical commands end to end: `fit`, `ss`, `roots`, `flutter`, on the shipped
//! fixtures, and their bad-input errors.

use std::path::Path;
use std::process::Command;

/// The `--loci` CSV's header (docs/flutter-format.md, "V-g-f tables").
const VGF_CSV_HEADER: &str = "branch,velocity_model_units,eas_model_units,density_model_units,q_model_units,\
                              re_p_per_s,im_p_rad_s,g,zeta,f_hz,omega_rad_s,k,note\n";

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
    tempfile::Builder::new().prefix(&format!("asero-cli-{tag}-")).tempdir().unwrap()
}

#[test]
fn fit_json_and_fit_file_round_trip_into_ss() {
    let tmp = temp_dir("fit");
    let dir = tmp.path();
    let fit = dir.join("fit.ron");
    let model = fixture("typical-section-ase.ron");
    let (ok, out, err) = asero(&["fit", &model, "--lags", "4", "--out", fit.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["method", "lags", "roots", "aero_states", "status", "iterations", "max_term_error", "normalized_error"]
    {
        assert!(v.get(key).is_some(), "fit --json lacks {key}: {out}");
    }
    assert_eq!(v["aero_states"], 4);
    // The system from the saved fit equals the system from a fresh fit with the same options.
    let sys_file = dir.join("sys.json");
    let (ok, _, err) = asero(&[
        "ss",
        &model,
        "--fit",
        fit.to_str().unwrap(),
        "--q",
        "2000",
        "--velocity",
        "150",
        "--out",
        sys_file.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let (ok, fresh, err) = asero(&["ss", &model, "--lags", "4", "--q", "2000", "--velocity", "150"]);
    assert!(ok, "{err}");
    let saved: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&sys_file).unwrap()).unwrap();
    let fresh: serde_json::Value = serde_json::from_str(&fresh).unwrap();
    assert_eq!(saved["A"], fresh["A"]);
    for key in ["Z", "A", "B", "Bw", "C", "D", "Dw", "partition", "modes", "inputs", "outputs", "flight"] {
        assert!(saved.get(key).is_some(), "ss output lacks {key}");
    }
    let n = saved["A"].as_array().unwrap().len();
    // 2 modes × 2 + 4 lags + 3 actuator states + 2 Dryden states.
    assert_eq!(n, 13);
    assert_eq!(saved["partition"][2]["name"], "x_a");
    assert_eq!(saved["outputs"].as_array().unwrap().len(), 2);
}

#[test]
fn flutter_json_finds_the_reference_point_and_writes_loci() {
    let tmp = temp_dir("flutter");
    let dir = tmp.path();
    let loci = dir.join("loci.csv");
    let (ok, out, err) = asero(&[
        "flutter",
        &fixture("typical-section-2dof.ron"),
        "--lags",
        "6",
        "--density",
        "1",
        "--v-max",
        "4",
        "--json",
        "--loci",
        loci.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &v["flutter"][0];
    for key in ["q", "omega", "velocity", "density", "k", "branch", "direction"] {
        assert!(f.get(key).is_some(), "flutter entry lacks {key}");
    }
    // fixtures/reference/hodges_pierce_flutter.csv: U/(b ω_α) = 2.18391 on exact
    // aerodynamics; the 6-lag fit (normalized error 4e-3) moves it by 2e-4.
    let vf = f["velocity"].as_f64().unwrap();
    assert!((vf / 2.183_914_959 - 1.0).abs() < 2e-3, "{vf}");
    assert!(v["divergence"].as_array().is_some());
    let csv = std::fs::read_to_string(&loci).unwrap();
    assert!(csv.starts_with(VGF_CSV_HEADER), "{}", csv.lines().next().unwrap());
    assert!(csv.lines().count() > 100);
    std::fs::remove_dir_all(dir).unwrap();
    // The frequency-domain methods report their status with the counters behind it, and
    // find the same point on the tabulated data (the Hodges–Pierce reference above; the
    // sample's 2-DOF tables are dense enough for 2e-3).
    for method in ["pk", "k"] {
        let (ok, out, err) = asero(&[
            "flutter",
            &fixture("typical-section-2dof.ron"),
            "--method",
            method,
            "--density",
            "1",
            "--v-max",
            "4",
            "--json",
        ]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert!(v["diagnostics"]["eigen_solves"].as_u64().unwrap() > 0, "{method}: {v}");
        assert!(v["diagnostics"]["ambiguous_steps"].is_u64(), "{method}");
        let vf = v["flutter"][0]["velocity"].as_f64().unwrap();
        assert!((vf / 2.183_914_959 - 1.0).abs() < 2e-3, "{method}: {vf}");
        let (ok, text, _) = asero(&[
            "flutter",
            &fixture("typical-section-2dof.ron"),
            "--method",
            method,
            "--density",
            "1",
            "--v-max",
            "4",
        ]);
        assert!(ok && text.lines().last().unwrap().contains("eigen_solves"), "{method}: {text}");
    }
}

/// A p-k divergence on no tracked branch (the fighter wing's free roll at 30 m/s: the roll
/// branch stays at p = 0) is reported in `divergence`, in `untracked`, in a warning line,
/// and flags the status (docs/flutter-format.md, "Real roots on no p-k branch").
#[test]
fn a_pk_root_on_no_branch_is_reported_and_flags() {
    let args = ["flutter", &fixture("fighter-wing.ron"), "--method", "pk", "--velocity", "30", "--q-max", "8e5"];
    let (ok, out, err) = asero(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "flagged");
    assert_eq!(v["diagnostics"]["untracked_real_roots"], 1);
    let (u, d) = (&v["untracked"][0], &v["divergence"][0]);
    assert_eq!(u["kind"]["divergence"]["direction"], "destabilizing", "{u}");
    // The same point; the divergence is named by its static deformation (mixed: the roll's
    // column replaced by its damping, elastic_3 holds 44 % of its strain energy), the
    // untracked entry by its eigenvector's largest kinetic share, the roll's.
    assert_eq!((&u["q"], &u["branch"]), (&d["q"], &d["tracked_branch"]), "the same point: {u} {d}");
    assert_eq!(d["branch"], "elastic_3", "{d}");
    assert!(d["deformation_share"].as_f64().unwrap() < 0.5, "{d}");
    let (ok, text, _) = asero(&args);
    assert!(ok);
    let warning: Vec<&str> = text.lines().filter(|l| l.starts_with("warning: the divergence onset at q = ")).collect();
    assert_eq!(warning.len(), 1, "{text}");
    assert!(
        warning[0].contains(" Pa, V = 30 m/s is a root no p-k branch follows (its eigenvector mostly roll;"),
        "{}",
        warning[0]
    );
    assert_eq!((&u["re"], &u["within"]), (&serde_json::Value::Null, &serde_json::Value::Null), "refined: {u}");
    // With --json, whose stdout is the JSON alone, the same warning goes to stderr: a
    // script's user sees it too.
    let on_stderr: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: the divergence onset at q = ")).collect();
    assert_eq!(on_stderr, warning, "{err}");
}

/// Every step accepted as ambiguous is listed (JSON `ambiguous`, text `ambiguous step:`)
/// with its branch and the roots on either side. On the Goland wing mode 1's p-k pair ends
/// on the real axis near 558 ft/s: its oscillatory solution (heavily damped, g = -3.3)
/// jumps to a real root. Well damped on both sides, those steps are `damped` and do not
/// flag the status (`damped_ambiguous_steps`).
#[test]
fn ambiguous_steps_are_listed_and_well_damped_ones_do_not_flag() {
    let args = ["flutter", &fixture("goland.ron"), "--method", "pk", "--density", "0.002378", "--v-max", "700"];
    let (ok, out, err) = asero(&[&args[..], &["--json"]].concat());
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let steps = v["diagnostics"]["damped_ambiguous_steps"].as_u64().unwrap() as usize;
    let list = v["ambiguous"].as_array().unwrap();
    assert_eq!((v["status"].as_str(), v["diagnostics"]["ambiguous_steps"].as_u64()), (Some("converged"), Some(0)));
    assert!(steps > 0 && list.len() >= steps, "each ambiguous step marks at least one branch: {steps}, {list:?}");
    assert!(list.iter().all(|a| a["damped"] == true), "{list:?}");
    let a = &list[0];
    assert_eq!(a["branch"], "mode_1");
    let (v0, v1) = (a["velocity_from"].as_f64().unwrap(), a["velocity_to"].as_f64().unwrap());
    assert!(550.0 < v0 && v0 < v1 && v1 < 570.0, "{a}");
    assert!(a["g_from"].as_f64().unwrap() < 0.0 && a["g_to"].is_null(), "a damped pair onto a real root: {a}");
    let (ok, text, _) = asero(&args);
    assert!(ok);
    let lines: Vec<&str> =
        text.lines().filter(|l| l.starts_with("ambiguous step: branch mode_1 between V = ")).collect();
    assert_eq!(lines.len(), list.len(), "{text}");
    // Both the speeds and the pressures carry the model's units (Goland's are ft/s, lbf/ft^2).
    assert!(
        lines[0].contains(" ft/s (q = ")
            && lines[0].contains(" lbf/ft^2), from ")
            && lines[0].ends_with("no crossing there, the status is not flagged by it"),
        "{}",
        lines[0]
    );
    // A converged solution lists none.
    let (ok, out, _) = asero(&[
        "flutter",
        &fixture("typical-section-2dof.ron"),
        "--method",
        "k",
        "--density",
        "1",
        "--v-max",
        "4",
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(ok && v["status"] == "converged" && v["ambiguous"].as_array().unwrap().is_empty(), "{v}");
}

#[test]
fn roots_are_labelled() {
    let (ok, out, err) =
        asero(&["roots", &fixture("typical-section-2dof.ron"), "--lags", "4", "--q", "1", "--velocity", "2"]);
    assert!(ok, "{err}");
    for label in ["h", "alpha", "lag 1", "lag 4"] {
        assert!(out.lines().any(|l| l.starts_with(&format!("{label} "))), "no root labelled {label}:\n{out}");
    }
    // --json: each root's fields are the definitions of docs/flutter-format.md (to round-off).
    let (ok, out, err) =
        asero(&["roots", &fixture("typical-section-2dof.ron"), "--lags", "4", "--q", "1", "--velocity", "2", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let roots = v["roots"].as_array().unwrap();
    assert!(roots.iter().any(|r| r["im"].as_f64().unwrap() != 0.0), "{v}");
    for r in roots {
        let f = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("{k} in {r}"));
        let tol = 1e-14 * f("frequency").max(1.0);
        assert!((f("frequency") - f("re").hypot(f("im"))).abs() <= tol, "{r}");
        assert!((f("omega") - f("im").abs()).abs() <= tol, "{r}");
        assert!((f("hz") * 2.0 * std::f64::consts::PI - f("omega")).abs() <= tol, "{r}");
        assert!((f("damping_ratio") + f("re") / f("frequency")).abs() <= 1e-14, "{r}");
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let model = fixture("typical-section-ase.ron");
    let tmp = temp_dir("bad");
    let dir = tmp.path();
    let other_fit = dir.join("other.ron");
    let other_fit = other_fit.to_str().unwrap();
    let (ok, _, err) = asero(&["fit", &fixture("typical-section-2dof.ron"), "--out", other_fit]);
    assert!(ok, "{err}");
    let not_a_fit = fixture("two-mode-example.ron");
    let goland = fixture("goland.ron");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["ss", &model, "--q", "100", "--velocity", "50", "--gains", "1,2,3"], "gains: 3 values given, expected 2"),
        // A model without controls or sensors has no loop to close.
        (
            vec!["roots", &goland, "--q", "100", "--velocity", "300", "--gains", "1"],
            "gains: 1 values given, but the model has no feedback loop to close (0 control inputs, 0 sensors)",
        ),
        (vec!["ss", &model, "--q", "100", "--velocity", "0"], "velocity = 0"),
        (vec!["ss", &model, "--q", "-1", "--velocity", "10"], "q = -1"),
        // A reversed range names the flags that set its ends (a default's too).
        (
            vec!["flutter", &model, "--velocity", "100", "--q-max", "0"],
            "empty or reversed range 0 .. 0 (--q-min (default 0) is not below --q-max 0)",
        ),
        (
            vec!["flutter", &model, "--density", "1.2", "--v-max", "100", "--v-min", "200"],
            "empty or reversed range 200 .. 100 (--v-min 200 is not below --v-max 100)",
        ),
        (vec!["flutter", &model, "--density", "1.2", "--v-max", "300", "--gains", "NaN,0"], "not finite"),
        (vec!["ss", &model, "--fit", &not_a_fit, "--q", "1", "--velocity", "1"], "two-mode-example.ron"),
        (vec!["ss", &model, "--fit", other_fit, "--q", "1", "--velocity", "1"], "does not match"),
    ];
    for (args, needle) in cases {
        let (ok, _, err) = asero(&args);
        assert!(!ok, "{args:?} succeeded");
        assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
        assert!(!err.contains("panicked"), "{err}");
    }
}

#[test]
fn systems_and_fits_export_to_matlab_numpy_and_csv() {
    let tmp = temp_dir("export");
    let dir = tmp.path();
    let model = fixture("typical-section-ase.ron");
    for (ext, magic) in
        [("mat", &b"MATLAB 5.0 MAT-file"[..]), ("npz", &b"PK\x03\x04"[..]), ("csv", &b"matrix,row,col,value"[..])]
    {
        let sys = dir.join(format!("sys.{ext}"));
        let (ok, _, err) = asero(&["ss", &model, "--q", "100", "--velocity", "50", "--out", sys.to_str().unwrap()]);
        assert!(ok, "{err}");
        let fit = dir.join(format!("fit.{ext}"));
        let (ok, _, err) = asero(&["fit", &model, "--out", fit.to_str().unwrap()]);
        assert!(ok, "{err}");
        for p in [sys, fit] {
            let bytes = std::fs::read(&p).unwrap();
            assert!(bytes.starts_with(magic), "{}: wrong header", p.display());
        }
    }
    let (ok, _, err) = asero(&["fit", &model, "--out", dir.join("fit.txt").to_str().unwrap()]);
    assert!(!ok && err.contains("fit.txt") && err.contains(".ron or .json"), "{err}");
}

/// Without `--constraints` a model with a rigid-body mode gets `A1` of that mode's column
/// matched at the lowest `k` (`ConstraintSet::for_model`), said in the report; `regular`
/// is the seed's set.
#[test]
fn the_default_constraints_of_a_model_with_a_rigid_body_mode_are_named_in_the_fit_report() {
    let tmp = temp_dir("rigid");
    let model = tmp.path().join("roll.ron");
    let tables: Vec<String> = [0.0, 0.1, 0.5]
        .iter()
        .map(|&k: &f64| {
            format!("(k: {k:?}, re: [[0.0, 0.1], [0.0, 0.3]], im: [[{:?}, 0.1], [0.2, {:?}]])", -0.5 * k, -k)
        })
        .collect();
    std::fs::write(
        &model,
        format!(
            "(name: \"roll\", semichord: 1.0, modes: [\"roll\", \"bend\"], mass: [[1.0, 0.0], [0.0, 1.0]], \
             stiffness: [[0.0, 0.0], [0.0, 4.0]], aero: (mach: 0.0, tables: [{}]))",
            tables.join(", ")
        ),
    )
    .unwrap();
    let model = model.to_str().unwrap();
    let (ok, out, err) = asero(&["fit", model, "--lags", "1", "--fixed-roots"]);
    assert!(ok, "{err}");
    let line = out.lines().find(|l| l.starts_with("constraints")).unwrap();
    assert!(line.contains("then A1 of the column roll matched at k = 0.1 (the default for rigid-body modes"), "{line}");
    let (ok, out, err) = asero(&["fit", model, "--lags", "1", "--fixed-roots", "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["constraints"]["custom"]["overrides"][0]["columns"]["modes"], serde_json::json!([0]));
    assert_eq!(v["constraints"]["custom"]["overrides"][0]["a1"]["match_at"], 0.1);
    let (ok, out, err) = asero(&["fit", model, "--lags", "1", "--fixed-roots", "--constraints", "regular"]);
    assert!(ok, "{err}");
    let line = out.lines().find(|l| l.starts_with("constraints")).unwrap();
    assert_eq!(
        line.split_whitespace().skip(1).collect::<Vec<_>>().join(" "),
        "regular (data match at k_max for every term)"
    );
}
