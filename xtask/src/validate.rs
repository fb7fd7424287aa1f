//! `cargo xtask validate`: the regression validation. Runs `asero study --json` on every
//! fixture model with the regular and the special constraint sets (`--constraints special`
//! fits both; the study's reductions use the regular fit) and compares every flutter
//! figure (`q`, `omega`, `velocity` of the full model, of both constraint sets and of each
//! reduction) with the golden file `fixtures/expected/<case>.json`, and Table 4's gust
//! response figures (the full and reduced models' values, relative [`TOLERANCE`], and
//! their relative errors, with the absolute floor [`ERROR_FLOOR`]), and every label (a
//! status, a branch's name, a flag, the study's verdict: [`labels`]) exactly. `--bless` rewrites the
//! golden files from the current run and says which changed. Timing (Table 3) is not
//! compared. A golden file is written only by `--bless` from inputs in `fixtures/`.

use anyhow::{Context, Result, bail};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Relative tolerance of a figure: flutter points are refined to 1e-13 and the fits are
/// deterministic, so a run differs from its golden file only by floating-point
/// differences between machines (faer's SIMD paths), far below 1e-7; a change of the
/// numerics (fit, assembly, tracking, reduction) shows up as 1e-4 or more.
pub const TOLERANCE: f64 = 1e-7;

/// The absolute floor of the tolerance of Table 4's relative errors (`error` and
/// `worst_*`, fractions): they are compared to `TOLERANCE · max(|e|, ERROR_FLOOR)`. A
/// reduced model's error is `e = r/f − 1`, a tiny difference of two values (dynamic
/// residualization's go down to 1e-7 and below), whose round-off is absolute, ~1e-13 and not
/// relative to `e`; both values are themselves compared to `TOLERANCE` relative, which
/// bounds any change of `e` to ~`2 TOLERANCE` absolute, so the floor `1` (an absolute
/// tolerance of `TOLERANCE` on the fraction) checks the error as closely as its values
/// allow and no closer.
pub const ERROR_FLOOR: f64 = 1.0;

/// Table 4's keys compared as values (relative [`TOLERANCE`]).
const TABLE4_VALUES: &[&str] = &["full", "reduced"];

/// Table 4's keys compared as relative errors (tolerance with [`ERROR_FLOOR`]).
const TABLE4_ERRORS: &[&str] = &["error", "worst_rms_error", "worst_band_rms_error", "worst_error"];

/// How a figure is compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A flutter figure or a Table 4 value: relative [`TOLERANCE`].
    Value,
    /// A Table 4 relative error: `TOLERANCE · max(|x|, ERROR_FLOOR)`.
    Error,
}

impl Kind {
    /// The largest difference allowed from the golden `x`.
    pub fn tolerance(self, x: f64) -> f64 {
        match self {
            Kind::Value => TOLERANCE * x.abs().max(1e-300),
            Kind::Error => TOLERANCE * x.abs().max(ERROR_FLOOR),
        }
    }
}

/// `(case, model file, extra study arguments)`: every model file in `fixtures/` (a JSON
/// twin of a RON file, checked to be the same model by `asero-cli`'s fixture tests;
/// [`fixture_models_are_covered`]).
/// Flight ranges: HA145B and Goland as in their tests and docs/validation.md; the typical
/// sections over speeds that contain their flutter points; the closed-loop section with the
/// rate-damper gain of asero-flutter's closed-loop test; the fighter wing (the study's
/// default model) with its default flight condition and gains (`asero_wing::Samples`).
const CASES: &[(&str, &str, &[&str])] = &[
    (
        "ha145b",
        "fixtures/ha145b.ron",
        &["--density", "1.1468e-7", "--v-min", "1000", "--v-max", "20000", "--eliminate-up-to", "5"],
    ),
    (
        "goland",
        "fixtures/goland.ron",
        &["--density", "0.002378", "--v-min", "100", "--v-max", "700", "--eliminate-up-to", "4"],
    ),
    (
        "typical-section-3dof",
        "fixtures/typical-section-3dof.ron",
        &["--density", "1.225", "--v-min", "30", "--v-max", "600", "--eliminate-up-to", "1"],
    ),
    (
        "typical-section-2dof",
        "fixtures/typical-section-2dof.ron",
        &["--density", "1.0", "--v-min", "0.5", "--v-max", "4", "--eliminate-up-to", "1"],
    ),
    (
        "typical-section-ase",
        "fixtures/typical-section-ase.ron",
        &["--density", "1.225", "--v-min", "20", "--v-max", "600", "--eliminate-up-to", "1", "--gains", "-0.002,0"],
    ),
    (
        "two-mode-example",
        "fixtures/two-mode-example.ron",
        &["--density", "1.0", "--v-min", "0.1", "--v-max", "10", "--eliminate-up-to", "1"],
    ),
    (
        "fighter-wing",
        "fixtures/fighter-wing.ron",
        &[
            "--density",
            "1.225",
            "--v-min",
            "22.5",
            "--v-max",
            "450",
            "--eliminate-up-to",
            "5",
            "--gains",
            "0,-0.005,0.005,0.0025",
        ],
    ),
];

/// Every model file at the top of `fixtures/` is a case's model, or the JSON twin of one
/// (same stem) holding the same model. Returns the problems.
pub fn fixture_models_are_covered() -> Result<Vec<String>> {
    let dir = root().join("fixtures");
    let mut problems = Vec::new();
    for entry in std::fs::read_dir(&dir).with_context(|| format!("{}", dir.display()))? {
        let path = entry?.path();
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !(ext == "ron" || ext == "json") || !path.is_file() {
            continue;
        }
        let rel = format!("fixtures/{}", path.file_name().and_then(|n| n.to_str()).unwrap_or(""));
        if CASES.iter().any(|(_, m, _)| *m == rel) {
            continue;
        }
        let twin = rel.trim_end_matches(".json").to_string() + ".ron";
        if ext == "json" && CASES.iter().any(|(_, m, _)| *m == twin) {
            // The twin holds the same model: `asero-cli`'s test
            // `json_twins_hold_the_same_model` checks it (xtask stays free of the numerical
            // crates, so that its own build shares nothing with, and delays nothing of, the
            // workspace's).
            continue;
        }
        problems.push(format!(
            "{rel}: a model file in fixtures/ that no validation case runs (xtask/src/validate.rs CASES)"
        ));
    }
    Ok(problems)
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask sits in the workspace root").to_path_buf()
}

/// The compared figures of a study's JSON: `(path, value, kind)` for every `q`, `omega`,
/// `velocity` outside `timing`, and under `table4` every value ([`TABLE4_VALUES`]) and
/// relative error ([`TABLE4_ERRORS`]). A `null` (an infinite figure, a missing flutter
/// point) is no figure: a number in one file and `null` in the other is reported as
/// missing or new.
pub fn figures(v: &Value) -> Vec<(String, f64, Kind)> {
    let mut out = Vec::new();
    walk(v, "", false, &mut |p, k, x, table4| {
        let kind = match k {
            "q" | "omega" | "velocity" => Some(Kind::Value),
            k if table4 && TABLE4_VALUES.contains(&k) => Some(Kind::Value),
            k if table4 && TABLE4_ERRORS.contains(&k) => Some(Kind::Error),
            _ => None,
        };
        match (x, kind) {
            (Value::Number(n), Some(kind)) => {
                out.push((p.to_string(), n.as_f64().unwrap(), kind));
                true
            }
            _ => false,
        }
    });
    out
}

/// Visits every `(path, key, value)` of a study's JSON outside `timing`, depth first, with
/// whether it lies under the top-level `table4`; a value `take` keeps (returns `true` for)
/// is not descended into.
fn walk(v: &Value, path: &str, table4: bool, take: &mut dyn FnMut(&str, &str, &Value, bool) -> bool) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if k == "timing" {
                    continue;
                }
                let p = format!("{path}.{k}");
                if !take(&p, k, x, table4) {
                    walk(x, &p, table4 || (path.is_empty() && k == "table4"), take);
                }
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                walk(x, &format!("{path}[{i}]"), table4, take);
            }
        }
        _ => {}
    }
}

/// The keys compared as labels, exactly: what a result *is* rather than its size — a
/// status (`converged`, `at_bound`), a branch's or an output's name, a reduction's method
/// and loop, whether a root is unstable or beyond the table, which figure is infinite, the
/// study's verdict. A change here (a flutter point given to another branch, a fit now at
/// its bound, a reduction no longer beating another) is a regression even when every
/// figure is within [`TOLERANCE`]. The free-text notes (`*_note`, `flight_basis`) are not
/// compared: they describe, and their numbers are figures compared elsewhere or
/// diagnostics (an overflow time).
const LABELS: &[&str] = &[
    "branch",
    "status",
    "band_converged",
    "beyond_table",
    "unstable",
    "kind",
    "method",
    "loop",
    "state",
    "model",
    "name",
    "output",
    "response",
    "discrete_gust",
    "full_infinite",
    "reduced_infinite",
    "rms_infinite",
    "verdict",
];

/// The compared labels of a study's JSON ([`LABELS`]): `(path, value as JSON text)` for
/// every string or boolean under one of those keys, outside `timing`.
pub fn labels(v: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    walk(v, "", false, &mut |p, k, x, _| {
        let label = matches!(x, Value::String(_) | Value::Bool(_)) && LABELS.contains(&k);
        if label {
            out.push((p.to_string(), x.to_string()));
        }
        label
    });
    out
}

/// Differences between a run and its golden file, as messages: every figure
/// ([`figures`]) within its tolerance, every label ([`labels`]) equal.
pub fn compare(run: &Value, golden: &Value) -> Vec<String> {
    let mut problems = compare_figures(run, golden);
    let (a, b) = (labels(run), labels(golden));
    let run: std::collections::HashMap<&str, &str> = a.iter().map(|(p, y)| (p.as_str(), y.as_str())).collect();
    let gold: std::collections::HashSet<&str> = b.iter().map(|(p, _)| p.as_str()).collect();
    for (path, x) in &b {
        match run.get(path.as_str()) {
            None => problems.push(format!("{path}: missing from the run (golden {x})")),
            Some(y) if y != x => problems.push(format!("{path}: {y} vs golden {x}")),
            _ => {}
        }
    }
    for (path, y) in &a {
        if !gold.contains(path.as_str()) {
            problems.push(format!("{path}: new in the run ({y}), not in the golden file"));
        }
    }
    problems
}

/// The figures' part of [`compare`].
fn compare_figures(run: &Value, golden: &Value) -> Vec<String> {
    let (a, b) = (figures(run), figures(golden));
    let run: std::collections::HashMap<&str, f64> = a.iter().map(|(p, y, _)| (p.as_str(), *y)).collect();
    let gold: std::collections::HashSet<&str> = b.iter().map(|(p, _, _)| p.as_str()).collect();
    let mut problems = Vec::new();
    for (path, x, kind) in &b {
        match run.get(path.as_str()) {
            None => problems.push(format!("{path}: missing from the run (golden {x})")),
            Some(y) if (y - x).abs() > kind.tolerance(*x) => problems.push(format!(
                "{path}: {y} vs golden {x} (difference {:.2e}, tolerance {:.2e})",
                (y - x).abs(),
                kind.tolerance(*x)
            )),
            _ => {}
        }
    }
    for (path, y, _) in &a {
        if !gold.contains(path.as_str()) {
            problems.push(format!("{path}: new in the run ({y}), not in the golden file"));
        }
    }
    problems
}

/// Builds the `asero` binary and returns its path. The build selects the workspace's bins
/// and tests, so its features (dev-dependencies included) are those of `cargo test
/// --workspace`: after the tests (as in `cargo xtask ci`) it is the same build and
/// compiles nothing, where `cargo run -p asero-cli` would resolve other features and
/// rebuild the numerical crates and their dependencies once more.
fn asero_binary() -> Result<PathBuf> {
    let out = crate::cargo()
        .current_dir(root())
        .args(["build", "--workspace", "--bins", "--tests", "--locked", "--message-format=json-render-diagnostics"])
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("building asero")?;
    if !out.status.success() {
        bail!("building asero failed");
    }
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(msg) = serde_json::from_str::<Value>(line) else { continue };
        // The binary itself, not the unit-test harness of its `main.rs` (also a `bin`
        // target named `asero`, with `profile.test`).
        let is_asero = msg["reason"] == "compiler-artifact"
            && msg["target"]["name"] == "asero"
            && msg["target"]["kind"].as_array().is_some_and(|k| k.iter().any(|k| k == "bin"))
            && msg["profile"]["test"] == false;
        if let (true, Some(exe)) = (is_asero, msg["executable"].as_str()) {
            return Ok(PathBuf::from(exe));
        }
    }
    bail!("cargo build reported no asero executable")
}

fn study(asero: &Path, model: &str, extra: &[&str]) -> Result<Value> {
    let out = Command::new(asero)
        .current_dir(root())
        .args(["study", model, "--json", "--constraints", "special", "--repetitions", "1"])
        .args(extra)
        .output()
        .context("running asero study")?;
    if !out.status.success() {
        bail!("asero study {model} failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    serde_json::from_slice(&out.stdout).context("asero study --json output")
}

/// Runs the validation; with `bless`, rewrites the golden files.
pub fn run(bless: bool) -> Result<()> {
    let asero = asero_binary()?;
    let mut failed = 0;
    println!("{:<24} {:>8} {:>7} {:>10}  result", "case", "figures", "labels", "worst rel");
    for (case, model, extra) in CASES {
        let result = study(&asero, model, extra)?;
        let path = root().join("fixtures/expected").join(format!("{case}.json"));
        let mut text = serde_json::to_string_pretty(&result)?;
        text.push('\n');
        if bless {
            let changed = std::fs::read_to_string(&path).ok().map(|old| old != text).unwrap_or(true);
            std::fs::write(&path, &text).with_context(|| format!("{}", path.display()))?;
            println!(
                "{case:<24} {:>8} {:>7} {:>10}  {}",
                figures(&result).len(),
                labels(&result).len(),
                "-",
                if changed { "blessed (changed)" } else { "blessed (unchanged)" }
            );
            continue;
        }
        let golden: Value = serde_json::from_str(
            &std::fs::read_to_string(&path)
                .with_context(|| format!("{}: no golden file; run `cargo xtask validate --bless`", path.display()))?,
        )?;
        let problems = compare(&result, &golden);
        // The worst difference as a fraction of its tolerance times TOLERANCE (for a value,
        // its relative difference).
        let gold: std::collections::HashMap<String, (f64, Kind)> =
            figures(&golden).into_iter().map(|(p, x, k)| (p, (x, k))).collect();
        let worst = figures(&result)
            .iter()
            .filter_map(|(p, y, _)| gold.get(p).map(|(x, k)| TOLERANCE * (y - x).abs() / k.tolerance(*x)))
            .fold(0.0, f64::max);
        if problems.is_empty() {
            println!("{case:<24} {:>8} {:>7} {worst:>10.1e}  pass", figures(&result).len(), labels(&result).len());
        } else {
            failed += 1;
            println!("{case:<24} {:>8} {:>7} {worst:>10.1e}  FAIL", figures(&result).len(), labels(&result).len());
            for p in &problems {
                println!("    {p}");
            }
        }
    }
    let uncovered = fixture_models_are_covered()?;
    for p in &uncovered {
        println!("{p}");
    }
    failed += uncovered.len();
    if failed > 0 {
        bail!("{failed} validation case(s) failed (tolerance {TOLERANCE:e} relative)");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_catches_a_changed_figure_and_ignores_timing() {
        let golden = serde_json::json!({"full": {"open_loop": {"q": 1.0, "omega": 2.0, "velocity": 3.0}}, "timing": {"models": [{"seconds_per_root_extraction": 1.0}]}});
        let mut run = golden.clone();
        run["timing"]["models"][0]["seconds_per_root_extraction"] = serde_json::json!(2.0);
        assert!(compare(&run, &golden).is_empty());
        run["full"]["open_loop"]["q"] = serde_json::json!(1.0 + 1e-5);
        assert_eq!(compare(&run, &golden).len(), 1);
        run["full"]["open_loop"]["q"] = Value::Null;
        assert!(compare(&run, &golden)[0].contains("missing"));
    }

    /// Labels are compared exactly (a status, a branch's name, a flag, the verdict); free
    /// text is not.
    #[test]
    fn compare_catches_a_changed_label_and_ignores_notes() {
        let golden = serde_json::json!({
            "fit": {"status": "converged"},
            "unstable_at_start": [{"branch": "mode_2", "beyond_table": false, "omega": 3.0}],
            "table4": {"flight_basis": "0.8 x", "cases": [{"turbulence_note": "none"}]}
        });
        assert!(compare(&golden, &golden).is_empty());
        let mut run = golden.clone();
        run["table4"]["flight_basis"] = serde_json::json!("another text");
        run["table4"]["cases"][0]["turbulence_note"] = serde_json::json!("another note");
        assert!(compare(&run, &golden).is_empty());
        run["fit"]["status"] = serde_json::json!("at_bound");
        let problems = compare(&run, &golden);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(problems[0].contains(".fit.status") && problems[0].contains("at_bound"), "{problems:?}");
        let mut run = golden.clone();
        run["unstable_at_start"][0]["branch"] = serde_json::json!("mode_1");
        run["unstable_at_start"][0]["beyond_table"] = serde_json::json!(true);
        assert_eq!(compare(&run, &golden).len(), 2);
        let mut run = golden.clone();
        run["unstable_at_start"][0].as_object_mut().unwrap().remove("branch");
        assert!(compare(&run, &golden)[0].contains("missing"));
    }

    /// Table 4: values relative, errors with the absolute floor, infinite (`null`) figures
    /// as missing or new; the study's own `full` object is no Table 4 value.
    #[test]
    fn compare_checks_table4_values_and_errors() {
        let golden = serde_json::json!({
            "full": {"open_loop": {"q": 1.0}},
            "table4": {"flight": {"q": 5.0, "velocity": 6.0}, "cases": [{
                "turbulence": {"outputs": [{"rms": {"full": 0.4, "reduced": 0.40000004, "error": 1e-7}}],
                               "worst_rms_error": 1e-7},
                "one_minus_cosine": {"worst_error": 0.25}}]}
        });
        let kinds: Vec<(String, Kind)> = figures(&golden).into_iter().map(|(p, _, k)| (p, k)).collect();
        assert_eq!(kinds.len(), 8, "{kinds:?}");
        assert!(kinds.contains(&(".table4.cases[0].turbulence.outputs[0].rms.error".into(), Kind::Error)));
        assert!(kinds.contains(&(".table4.cases[0].turbulence.outputs[0].rms.full".into(), Kind::Value)));
        assert!(compare(&golden, &golden).is_empty());
        let set = |path: &[&str], v: Value| {
            let mut run = golden.clone();
            let mut x = &mut run;
            for k in path {
                x = if let Ok(i) = k.parse::<usize>() { &mut x[i] } else { &mut x[*k] };
            }
            *x = v;
            compare(&run, &golden)
        };
        let err = ["table4", "cases", "0", "turbulence", "outputs", "0", "rms", "error"];
        // An error of 1e-7 moved by 5e-8 absolute (50 % of itself) is within the floor ...
        assert!(set(&err, serde_json::json!(1.5e-7)).is_empty());
        // ... by 2e-7 it is not.
        assert_eq!(set(&err, serde_json::json!(3e-7)).len(), 1);
        // A large error is compared relatively: 0.25 moved by 1e-6 fails.
        assert_eq!(
            set(&["table4", "cases", "0", "one_minus_cosine", "worst_error"], serde_json::json!(0.250001)).len(),
            1
        );
        // Values relative: 0.4 moved by 1e-9 passes, by 1e-7 fails.
        let full = ["table4", "cases", "0", "turbulence", "outputs", "0", "rms", "full"];
        assert!(set(&full, serde_json::json!(0.4 + 1e-9)).is_empty());
        assert_eq!(set(&full, serde_json::json!(0.4 + 1e-7)).len(), 1);
        // A figure that became infinite (null) is missing.
        assert!(set(&full, Value::Null)[0].contains("missing"));
        // Table 4's flight condition is compared like every flight figure.
        assert_eq!(set(&["table4", "flight", "velocity"], serde_json::json!(6.0 + 1e-5)).len(), 1);
    }
}
