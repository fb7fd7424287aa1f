//! `asero fit --lags A..B`: one entry per `n_L`, each the same as the single fit
//! `asero fit --lags N` makes and, with a swept range, the same flutter point and p-k check
//! as `asero flutter --lags N` finds; and its bad input. Only identities are asserted: the
//! error need not fall with `n_L` (with fixed roots the roots move as `n_L` changes, and the
//! optimized roots are a local optimum).

use std::path::Path;
use std::process::Command;

fn fixture(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures").join(name).to_string_lossy().into()
}

fn asero(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_asero")).args(args).output().expect("asero runs");
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

/// The `--json` document of a run that must succeed.
fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = asero(args);
    assert!(ok, "asero {args:?} failed: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("asero {args:?}: not JSON: {e}"))
}

/// `a` and `b` agree to `1e-12` relative: the same computation in two processes (the fit
/// and the search are deterministic; the margin only absorbs the JSON round trip, which
/// `float_roundtrip` makes exact anyway).
fn same(a: &serde_json::Value, b: &serde_json::Value, what: &str) {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-12 * x.abs().max(y.abs()), "{what}: {x} vs {y}"),
        _ => assert_eq!(a, b, "{what}"),
    }
}

const TWO_DOF: &str = "typical-section-2dof.ron";
/// The range of the 2-DOF section's flutter test (commands.rs): flutter near V = 2.18.
const SPEED_SWEEP: [&str; 4] = ["--density", "1", "--v-max", "4"];

#[test]
fn each_entry_is_the_single_fit_of_its_lags() {
    let model = fixture(TWO_DOF);
    for mode in [&[][..], &["--fixed-roots"][..], &["--method", "roger"][..]] {
        let mut args = vec!["fit", model.as_str(), "--lags", "1..5", "--json"];
        args.extend_from_slice(mode);
        let sweep = json(&args);
        assert_eq!(sweep["format"], "asero-fit-lag-sweep");
        assert_eq!(sweep["roots"], if mode == ["--fixed-roots"] { "fixed" } else { "gradient" });
        assert!(sweep["sweep"].is_null(), "no sweep options: no flutter searched");
        let fits = sweep["fits"].as_array().unwrap();
        assert_eq!(fits.len(), 5, "{mode:?}: one entry per n_L");
        for (i, f) in fits.iter().enumerate() {
            let n = i + 1;
            assert_eq!(f["lags"], n, "{mode:?}: increasing n_L");
            if mode != ["--method", "roger"] {
                assert_eq!(f["aero_states"], n, "{mode:?}: minimum state: n_L lag states in all");
            }
            assert!(f["flutter"].is_null() && f["divergence"].is_null() && f["search_status"].is_null());
            let lags = n.to_string();
            let mut one = vec!["fit", model.as_str(), "--lags", &lags, "--json"];
            one.extend_from_slice(mode);
            let single = json(&one);
            for key in ["aero_states", "normalized_error", "max_term_error", "status", "limit", "roots"] {
                let (a, b) = (&f[key], &single[key]);
                match (a.as_array(), b.as_array()) {
                    (Some(a), Some(b)) => {
                        assert_eq!(a.len(), b.len(), "{mode:?} n_L = {n}: {key}");
                        a.iter().zip(b).for_each(|(x, y)| same(x, y, &format!("{mode:?} n_L = {n}: {key}")));
                    }
                    _ => same(a, b, &format!("{mode:?} n_L = {n}: {key}")),
                }
            }
        }
    }
}

/// The first destabilizing entry of `points` (a flutter or divergence list of `asero
/// flutter --json`).
fn first_onset(points: &serde_json::Value) -> Option<&serde_json::Value> {
    points.as_array().unwrap().iter().find(|p| p["direction"] == "destabilizing")
}

#[test]
fn flutter_columns_are_the_points_of_asero_flutter() {
    let model = fixture(TWO_DOF);
    for mode in [&[][..], &["--fixed-roots"][..]] {
        let mut args = vec!["fit", model.as_str(), "--lags", "2..4", "--json"];
        args.extend_from_slice(&SPEED_SWEEP);
        args.extend_from_slice(mode);
        let sweep = json(&args);
        assert_eq!(sweep["sweep"]["velocity"]["v_max"], 4.0);
        for f in sweep["fits"].as_array().unwrap() {
            let lags = f["lags"].to_string();
            let mut one = vec!["flutter", model.as_str(), "--lags", &lags, "--json"];
            one.extend_from_slice(&SPEED_SWEEP);
            one.extend_from_slice(mode);
            let reference = json(&one);
            let what = format!("{mode:?} n_L = {lags}");
            same(&f["search_status"], &reference["status"], &what);
            let p = first_onset(&reference["flutter"]).unwrap_or_else(|| panic!("{what}: flutter in the range"));
            let fl = &f["flutter"];
            for key in ["branch", "q", "velocity", "omega", "k"] {
                same(&fl[key], &p[key], &format!("{what}: flutter {key}"));
            }
            for key in ["q_diff_pct", "velocity_diff_pct", "omega_diff_pct"] {
                same(&fl[format!("pk_{key}")], &p["pk_check"][key], &format!("{what}: {key}"));
            }
            same(&fl["pk_status"], &p["pk_check"]["status"], &what);
            same(&fl["pk_note"], &p["pk_check"]["note"], &what);
            match first_onset(&reference["divergence"]) {
                Some(d) => {
                    for key in ["branch", "q", "velocity"] {
                        same(&f["divergence"][key], &d[key], &format!("{what}: divergence {key}"));
                    }
                }
                None => assert!(f["divergence"].is_null(), "{what}"),
            }
        }
    }
}

#[test]
fn the_table_has_flutter_columns_with_a_range() {
    let model = fixture(TWO_DOF);
    let mut args = vec!["fit", model.as_str(), "--lags", "2..4"];
    args.extend_from_slice(&SPEED_SWEEP);
    let (ok, out, err) = asero(&args);
    assert!(ok, "{err}");
    let header = out.lines().find(|l| l.trim_start().starts_with("n_L")).expect("a header");
    for column in ["normalized error", "V_f", "omega_f rad/s", "f_f Hz", "pk dV_f %", "pk domega_f %", "status"] {
        assert!(header.contains(column), "no column {column}: {header}");
    }
    let rows: Vec<&str> =
        out.lines().filter(|l| l.split_whitespace().next().is_some_and(|w| w.parse::<usize>().is_ok())).collect();
    assert_eq!(rows.len(), 3, "{out}");
    // A q sweep names q_f, the swept parameter (the speed is fixed).
    let (ok, out, err) = asero(&["fit", &model, "--lags", "2..3", "--velocity", "2", "--q-max", "4"]);
    assert!(ok, "{err}");
    assert!(out.contains("q_f") && out.contains("pk dq_f %") && !out.contains("V_f"), "{out}");
    // A model with units names them: the header's V_f and the sweep line (Goland: ft/s,
    // slug/ft^3); the 2-DOF section above states none, so no unit is shown.
    let goland = fixture("goland.ron");
    let (ok, out, err) = asero(&["fit", &goland, "--lags", "2..3", "--density", "0.002378", "--v-max", "700"]);
    assert!(ok, "{err}");
    assert!(out.contains(" V_f ft/s ") && out.contains("to 700 ft/s at density 0.002378 slug/ft^3"), "{out}");
}

#[test]
fn bad_lag_ranges_are_clear_errors() {
    let model = fixture(TWO_DOF);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--lags", "3..2"], "the range 3..2 is empty"),
        (vec!["--lags", "0..2"], "at least 1"),
        (vec!["--density", "1", "--v-max", "4"], "--lags A..B"),
        (vec!["--lags", "3", "--velocity", "2", "--q-max", "4"], "--lags A..B"),
        (vec!["--lags", "2..3", "--out", "/tmp/unused-asero-lag-sweep.ron"], "--out takes one"),
        (vec!["--lags", "2..3", "--density", "1", "--v-max", "4", "--v-min", "5"], "empty or reversed"),
        (vec!["--lags", "2..3", "--v-min", "1"], "give either --velocity V --q-max Q"),
        (vec!["--lags", "2..3", "--plot", "/tmp/unused-asero-lag-plot", "--plot-terms", "0,0"], "--plot-terms"),
    ];
    for (extra, needle) in cases {
        let mut args = vec!["fit", model.as_str()];
        args.extend_from_slice(&extra);
        let (ok, out, err) = asero(&args);
        assert!(!ok, "{args:?} succeeded: {out}");
        assert!(err.contains(needle), "{args:?}: '{err}' lacks '{needle}'");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(
        !Path::new("/tmp/unused-asero-lag-sweep.ron").exists() && !Path::new("/tmp/unused-asero-lag-plot").exists()
    );
}
