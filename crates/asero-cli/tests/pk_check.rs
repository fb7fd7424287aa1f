//! The p-k check of `asero flutter` and `asero study`: `pk_check` in `--json` per point,
//! its text line, `--no-pk-check`, the warning of a poor fit, and no check of a closed loop.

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

const SWEEP: [&str; 6] = ["--density", "1", "--v-min", "0.5", "--v-max", "4"];

fn flutter(extra: &[&str]) -> (String, String) {
    let model = fixture("typical-section-2dof.ron");
    asero(&[&["flutter", model.as_str()], &SWEEP[..], extra].concat())
}

/// `x` to six significant digits, as the warnings print it (`sig`: `627.66`, `1.5e6`).
fn asero_cli_sig(x: f64) -> String {
    let text = format!("{x:.5e}");
    let parsed: f64 = text.parse().unwrap();
    format!("{parsed}")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The number after `V = ` in a p-k check line. Printed to six significant digits, it is
/// within half a unit of the sixth digit of the JSON value: at most 5e-6 relative.
fn printed_velocity(line: &str) -> f64 {
    let after = line.split("V = ").nth(1).unwrap_or_else(|| panic!("no V in {line}"));
    after.split_whitespace().next().unwrap().parse().unwrap_or_else(|_| panic!("V is not a number: {line}"))
}

#[test]
fn json_carries_a_pk_check_per_point_and_no_pk_check_removes_it() {
    let (out, err) = flutter(&["--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &v["flutter"][0];
    let c = &f["pk_check"];
    for key in ["q", "velocity", "omega", "k", "q_diff_pct", "velocity_diff_pct", "omega_diff_pct", "status", "note"] {
        assert!(c.get(key).is_some(), "pk_check lacks {key}: {c}");
    }
    assert_eq!(c["status"], "converged");
    assert!(c["note"].is_null());
    // The p-k point of the sample's tables (docs/validation.md: 2.18391 on dense tables;
    // asero-flutter's pk_check test: the check is the p-k sweep's point to 1e-9).
    let (vf, vpk) = (f["velocity"].as_f64().unwrap(), c["velocity"].as_f64().unwrap());
    assert!(rel(vpk, 2.183_94) < 1e-5, "{vpk}");
    // The difference is the p-k point's from the state-space one, in per cent.
    let d = c["velocity_diff_pct"].as_f64().unwrap();
    assert!((d - 100.0 * (vpk - vf) / vf).abs() < 1e-9, "{d}");
    // The default 4-lag fit is within the 0.5 % of the warning here: no warning.
    assert!(d.abs() < 0.5 && !err.contains("warning"), "{err}");
    // Divergence too (the static divergence at √8, which the fit reproduces exactly at k = 0).
    assert_eq!(v["divergence"][0]["pk_check"]["status"], "converged", "{v}");
    // The p-k sweep over the range has the same two crossings, each the check's point: no
    // crossing only the p-k method finds.
    let sweep_check = &v["pk_sweep_check"];
    assert_eq!(sweep_check["status"], "converged", "{sweep_check}");
    assert_eq!(sweep_check["crossings"], 2, "{sweep_check}");
    assert_eq!(sweep_check["unmatched"].as_array().map(Vec::len), Some(0), "{sweep_check}");
    assert!(sweep_check["stopped_at_q"].is_null() && sweep_check["error"].is_null());
    let (off, _) = flutter(&["--json", "--no-pk-check"]);
    assert!(!off.contains("pk_check"), "{off}");
    let off: serde_json::Value = serde_json::from_str(&off).unwrap();
    assert_eq!(off["flutter"][0]["velocity"], f["velocity"]);
    // The text has the line, and not with --no-pk-check.
    let (text, _) = flutter(&[]);
    let line = text.lines().find(|l| l.contains("flutter onset of branch alpha:")).expect("a p-k check line");
    // The text's V is the JSON's p-k speed to its six significant digits.
    assert!(rel(printed_velocity(line), vpk) <= 5e-6 && line.contains("converged"), "{line}");
    assert!(!flutter(&["--no-pk-check"]).0.contains("p-k check"));
    // The p-k and k methods have no check.
    assert!(!flutter(&["--json", "--method", "pk"]).0.contains("pk_check"));
}

#[test]
fn a_poor_fit_is_warned_about_with_its_cause() {
    // One lag at a fixed root γ = 1: the state-space flutter speed is 1.978, the p-k one on
    // the same tables 2.184, 10 % apart.
    let (out, err) = flutter(&["--lags", "1", "--roots", "1", "--fixed-roots", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let d = v["flutter"][0]["pk_check"]["velocity_diff_pct"].as_f64().unwrap();
    assert!(d > 5.0, "{d}");
    let warning = err.lines().find(|l| l.starts_with("warning: p-k check")).expect("a warning");
    assert!(warning.contains("flutter onset of branch alpha") && warning.contains("too few lags"), "{warning}");
    assert!(warning.contains("--lags"), "{warning}");
    // With --omega-max above the table the extrapolated fit's crossing at k = 1.5 is
    // reported as flutter; the tables have no p-k crossing near it, and the cause named is
    // the crossing beyond the tabulated k.
    let (_, err) = flutter(&["--lags", "1", "--roots", "5", "--fixed-roots", "--omega-max", "100"]);
    assert!(
        err.lines().any(|l| l.contains("no p-k crossing") && l.contains("beyond the tabulated k_max = 1")),
        "{err}"
    );
}

#[test]
fn a_closed_loop_is_not_checked() {
    let model = fixture("typical-section-ase.ron");
    let args = ["flutter", &model, "--density", "1.225", "--v-min", "20", "--v-max", "600", "--gains=-0.002,0"];
    let (out, _) = asero(&[&args[..], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = &v["flutter"][0];
    assert!(f.get("pk_check").is_some_and(|c| c.is_null()), "{f}");
    let (text, _) = asero(&args);
    assert!(text.contains("not done (closed loop"), "{text}");
}

#[test]
fn the_study_checks_the_full_models_point() {
    let model = fixture("typical-section-2dof.ron");
    let study = ["study", &model, "--density", "1", "--v-min", "0.5", "--v-max", "4", "--eliminate-up-to", "1"];
    let (out, _) = asero(&[&study[..], &["--repetitions", "1", "--json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["pk_check"];
    assert_eq!(c["status"], "converged", "{v}");
    let (vf, vpk) = (v["full"]["open_loop"]["velocity"].as_f64().unwrap(), c["velocity"].as_f64().unwrap());
    assert!(
        rel(vpk, 2.183_94) < 1e-5 && (c["velocity_diff_pct"].as_f64().unwrap() - 100.0 * (vpk - vf) / vf).abs() < 1e-9
    );
    let (text, _) = asero(&[&study[..], &["--repetitions", "1"]].concat());
    let line = text.lines().find(|l| l.contains("p-k check")).expect("a p-k check line");
    assert!(rel(printed_velocity(line), vpk) <= 5e-6, "{line}");
    let (off, _) = asero(&[&study[..], &["--repetitions", "1", "--json", "--no-pk-check"]].concat());
    assert!(!off.contains("pk_check"));
}

/// The divergence of a free-rolling wing with the seed's regular constraints: the p-k check
/// finds the p-k divergence where one more root reaches `p = 0` (the roll's root is there
/// at every `q`) and warns of the 11.6 % with its cause, the fit's roll damping as `k → 0`.
#[test]
fn a_divergence_beside_a_rigid_body_root_is_checked_and_its_cause_named() {
    let (out, err) = asero(&[
        "flutter",
        &fixture("fighter-wing.ron"),
        "--velocity",
        "300",
        "--q-max",
        "8e5",
        "--constraints",
        "regular",
        "--json",
        "--quiet",
    ]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let [d] = v["divergence"].as_array().unwrap().as_slice() else { panic!("one divergence: {out}") };
    let c = &d["pk_check"];
    assert_eq!((c["status"].as_str(), c["note"].as_str()), (Some("converged"), Some("zero_root_criterion")), "{c}");
    // The check's q against the state-space one, as reported (the state space here is the
    // regular fit's, 10 % low: the p-k equations' own divergence lies above it).
    let (q_pk, q_ss) = (c["q"].as_f64().unwrap(), d["q"].as_f64().unwrap());
    assert!(rel(c["q_diff_pct"].as_f64().unwrap(), 100.0 * (q_pk - q_ss) / q_ss) < 1e-12);
    assert!(q_pk > 1.05 * q_ss, "{q_pk} against {q_ss}");
    let warning = err.lines().find(|l| l.contains("p-k check of the divergence")).expect("a warning");
    assert!(warning.contains("damping of the rigid-body columns as k -> 0"), "{warning}");
}

/// A p-k crossing the state space does not have is reported and warned about: on the
/// fighter wing at 300 m/s to 3e5 Pa, the p-k method on the tabulated Q(ik) has an
/// elastic_2 hump (unstable from about 247,000 to 267,000 Pa) that the 6-lag fit's state
/// space passes at a damping ratio under 0.1 %, stable. The reference is the p-k method
/// itself, run on its own (`--method pk`): the unmatched crossings are its elastic_2
/// crossings, to the refinement's 1e-12 (1e-9 for the JSON round trip and the two runs'
/// own refinements); the state space's root there is the stable, lightly damped one.
#[test]
fn a_pk_crossing_the_state_space_misses_is_reported() {
    let model = fixture("fighter-wing.ron");
    let range = ["--velocity", "300", "--q-max", "3e5", "--json"];
    let (out, err) = asero(&[&["flutter", model.as_str()], &range[..]].concat());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (pk, _) = asero(&[&["flutter", model.as_str(), "--method", "pk"], &range[..]].concat());
    let pk: serde_json::Value = serde_json::from_str(&pk).unwrap();
    let pk_hump: Vec<&serde_json::Value> =
        pk["flutter"].as_array().unwrap().iter().filter(|f| f["branch"] == "elastic_2").collect();
    assert_eq!(pk_hump.len(), 2, "{}", pk["flutter"]);
    // The state space has no elastic_2 crossing here.
    assert!(v["flutter"].as_array().unwrap().iter().all(|f| f["branch"] != "elastic_2"), "{}", v["flutter"]);
    let unmatched = v["pk_sweep_check"]["unmatched"].as_array().unwrap();
    assert_eq!(unmatched.len(), 2, "{unmatched:?}");
    for (u, p) in unmatched.iter().zip(&pk_hump) {
        assert_eq!((&u["branch"], &u["direction"], &u["kind"]), (&p["branch"], &p["direction"], &"flutter".into()));
        let (qu, qp) = (u["q"].as_f64().unwrap(), p["q"].as_f64().unwrap());
        assert!(rel(qu, qp) < 1e-9, "{qu} vs {qp}");
        let [re, im] = [0, 1].map(|i| u["state_space_root"][i].as_f64().unwrap());
        let zeta = -re / re.hypot(im);
        assert!(zeta > 0.0 && zeta < 0.01 && rel(im, u["omega"].as_f64().unwrap()) < 0.01, "{u}");
    }
    let warned = err
        .lines()
        .filter(|l| l.contains("flutter onset of branch elastic_2") && l.contains("the state-space search does not"));
    assert_eq!(warned.count(), 1, "{err}");
    // The text says it too.
    let (text, _) = asero(&["flutter", model.as_str(), "--velocity", "300", "--q-max", "3e5"]);
    assert!(text.contains("p-k crossings over the range that the state space does not have (2 of"), "{text}");
}

/// The study runs the sweep check on its full model's open loop, as `asero flutter` does:
/// the same fighter wing hump at 300 m/s to 3e5 Pa, whose crossings are the p-k method's
/// own (`--method pk` run alone; the p-k method does not depend on the study's fit, so
/// they agree to the refinements' 1e-9), in the JSON, the text (under the full model's
/// line) and a warning; `--no-pk-check` leaves it out.
#[test]
fn the_study_runs_the_sweep_check_on_its_full_model() {
    let model = fixture("fighter-wing.ron");
    let range = ["--velocity", "300", "--q-max", "3e5"];
    let study = [&["study", model.as_str()], &range[..], &["--eliminate-up-to", "1", "--repetitions", "1"]].concat();
    let (out, err) = asero(&[&study[..], &["--json"]].concat());
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (pk, _) = asero(&[&["flutter", model.as_str(), "--method", "pk", "--json"], &range[..]].concat());
    let pk: serde_json::Value = serde_json::from_str(&pk).unwrap();
    let hump: Vec<&serde_json::Value> =
        pk["flutter"].as_array().unwrap().iter().filter(|f| f["branch"] == "elastic_2").collect();
    let unmatched = v["pk_sweep_check"]["unmatched"].as_array().unwrap();
    assert_eq!((unmatched.len(), hump.len()), (2, 2), "{unmatched:?}");
    for (u, p) in unmatched.iter().zip(&hump) {
        assert_eq!((&u["branch"], &u["direction"]), (&p["branch"], &p["direction"]));
        assert!(rel(u["q"].as_f64().unwrap(), p["q"].as_f64().unwrap()) < 1e-9, "{u} vs {p}");
    }
    assert_eq!(err.lines().filter(|l| l.contains("that the state-space search does not")).count(), 2, "{err}");
    let (text, _) = asero(&study);
    let full = text.lines().position(|l| l.starts_with("full model, open loop:")).expect("the full model's line");
    let sweep = text.lines().position(|l| l.starts_with("  p-k crossings over the range")).expect("the sweep check");
    assert!(sweep > full && text.contains("    flutter onset of branch elastic_2: q = 247351 Pa"), "{text}");
    let (off, _) = asero(&[&study[..], &["--json", "--no-pk-check"]].concat());
    assert!(!off.contains("pk_sweep_check"));
}

/// A p-k divergence that the state space's search stepped over is blamed on the search, not
/// on the fit: the 2-DOF section at 100, q to 1e6, has p-k's divergence of h at q = 4
/// inside the state space's forced steps, where its own real root is at about -1e-12 1/s
/// (far within `AT_ZERO`, 1e-6 of the lowest natural frequency that `asero check` gives).
#[test]
fn a_divergence_the_search_stepped_over_says_so() {
    let section = fixture("typical-section-2dof.ron");
    let (out, err) = asero(&["flutter", section.as_str(), "--velocity", "100", "--q-max", "1e6", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let unmatched = v["pk_sweep_check"]["unmatched"].as_array().unwrap();
    let u = unmatched.iter().find(|u| u["kind"] == "divergence" && u["branch"] == "h").expect("p-k's divergence of h");
    let q = u["q"].as_f64().unwrap();
    let forced = v["forced"].as_array().unwrap();
    assert!(
        forced.iter().any(|f| f["from"]["q"].as_f64().unwrap() <= q && q <= f["to"]["q"].as_f64().unwrap()),
        "no forced step around q = {q}: {forced:?}"
    );
    let (check, _) = asero(&["check", section.as_str(), "--json"]);
    let check: serde_json::Value = serde_json::from_str(&check).unwrap();
    let omega_low = check["natural_frequencies"][0]["omega"].as_f64().unwrap();
    let [re, im] = [0, 1].map(|i| u["state_space_root"][i].as_f64().unwrap());
    assert!(re.hypot(im) <= 1e-6 * omega_low, "{u}");
    let line = err.lines().find(|l| l.contains("has a divergence of branch h at q = 4")).expect("its warning");
    assert!(
        line.contains("likely cause: the state space's search stepped over it") && !line.contains("lags"),
        "{line}"
    );
}

/// helper-47's cases of the p-k sweep check, each against the report's own lists:
/// - a point check that finds a crossing of the other direction is flagged, and that p-k
///   crossing is listed as one the state space does not have (the 2-DOF section at 10, q
///   to 1e6: the state space's hump end of h at 657.5, the p-k's onset at 627.7);
/// - a state-space crossing moved above the tabulated k by `--omega-max` still matches its
///   p-k twin (the Goland wing to 2000 ft/s at --omega-max 100: mode_4);
/// - a p-k onset just after the start of a sweep the state space starts unstable at its
///   frequency is no miss (the Goland wing from 448.5 ft/s: mode_2).
#[test]
fn the_sweep_check_judges_direction_beyond_range_and_the_start() {
    let section = fixture("typical-section-2dof.ron");
    let (out, err) = asero(&["flutter", section.as_str(), "--velocity", "10", "--q-max", "1e6", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let end = v["flutter"].as_array().unwrap().iter().find(|f| f["direction"] == "stabilizing").expect("a hump end");
    assert_eq!(end["pk_check"]["note"], "other_direction", "{end}");
    assert_eq!(end["pk_check"]["status"], "flagged", "{end}");
    let unmatched = v["pk_sweep_check"]["unmatched"].as_array().unwrap();
    let q_pk = end["pk_check"]["q"].as_f64().unwrap();
    assert!(
        unmatched.iter().any(|u| u["direction"] == "destabilizing" && rel(u["q"].as_f64().unwrap(), q_pk) < 1e-9),
        "{unmatched:?}"
    );
    assert!(err.contains("the p-k crossing there is of the other direction"), "{err}");
    // ... and that point check's warning is the only one of it: the sweep check lists the
    // crossing, it does not warn of it again (it did, blaming too few lags).
    let printed = format!("q = {}", asero_cli_sig(q_pk));
    assert!(
        !err.lines().any(|l| l.contains("that the state-space search does not") && l.contains(&printed)),
        "{printed}: {err}"
    );
    // A p-k onset at q = 0 (the 2-DOF section at 1e8, q to 1e12: k = ωb/V all but 0) is not
    // compared, as the point checks do not check one (`zero_pressure`).
    let (out, _) = asero(&["flutter", section.as_str(), "--velocity", "1e8", "--q-max", "1e12", "--json", "--quiet"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let unmatched = v["pk_sweep_check"]["unmatched"].as_array().unwrap();
    assert!(unmatched.iter().all(|u| u["q"].as_f64().unwrap() > 0.0), "{unmatched:?}");
    let goland = fixture("goland.ron");
    for range in [
        &["--density", "0.002378", "--v-max", "2000", "--omega-max", "100"][..],
        &["--density", "0.002378", "--v-min", "448.5", "--v-max", "460"],
    ] {
        let (out, _) = asero(&[&["flutter", goland.as_str(), "--json"][..], range].concat());
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        let c = &v["pk_sweep_check"];
        assert!(c["crossings"].as_u64().unwrap() > 0, "{range:?}: {c}");
        assert_eq!(c["unmatched"].as_array().map(Vec::len), Some(0), "{range:?}: {c}");
    }
    // Both cases are what they are said to be: a crossing above the tabulated k, and a root
    // unstable at the start.
    let (out, _) =
        asero(&["flutter", &goland, "--json", "--density", "0.002378", "--v-max", "2000", "--omega-max", "100"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(!v["beyond_range"].as_array().unwrap().is_empty(), "{}", v["beyond_range"]);
    let (out, _) =
        asero(&["flutter", &goland, "--json", "--density", "0.002378", "--v-min", "448.5", "--v-max", "460"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(!v["unstable_at_start"].as_array().unwrap().is_empty(), "{}", v["unstable_at_start"]);
}

/// The fighter wing at a density of 1e-300 (its free roll): the p-k method spun in the
/// lead-in from q = 0 until its budget of eigen-solves stopped it (helper-47: the check said
/// "not done"), because the Newton iteration's pivot search squared the roll row's entries,
/// of the order of q, to 0. Now the check is done, in its two eigen-solves of the in-vacuo
/// roots, and agrees: nothing crosses in vacuo. (The budget's stop and its text are tested in
/// `asero-flutter`'s `pk_solvers.rs` and the `pk_check` unit tests.)
#[test]
fn the_sweep_check_at_a_vanishing_density_is_done() {
    let model = fixture("fighter-wing.ron");
    let (out, err) = asero(&["flutter", model.as_str(), "--density", "1e-300", "--v-max", "1000", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["pk_sweep_check"];
    assert!(c["error"].is_null(), "{c}");
    assert_eq!(c["status"], "converged", "{c}");
    assert_eq!(c["unmatched"].as_array().map(Vec::len), Some(0), "{c}");
    assert!(c["eigen_solves"].as_u64().unwrap() < 100, "{c}");
    assert!(!err.contains("not done"), "{err}");
}
