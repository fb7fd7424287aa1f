//! The p-k check of a state-space crossing (`pk_check`) against independent references:
//! a full `pk_flutter` sweep of the same tables (the same equations, so the same point to
//! the iterations' tolerances), the closed-form divergence speed of the typical section,
//! and the statuses of a check that cannot succeed.

use asero_aero::{GustColumn, Samples, TypicalSection};
use asero_flutter::pk::{Exclusion, FlutterError, PkSettings, pk_flutter};
use asero_flutter::{
    CheckNote, Crossing, CrossingKind, Direction, FlutterPoint, LocusSettings, PkCheckSettings, Status, Sweep,
    flutter_search, pk_check,
};
use asero_model::{FieldError, Model};

/// `n + 1` tables from `k = 0` to `k_max`, no gust column.
fn dense(settings: TypicalSection, k_max: f64, n: usize) -> Model {
    TypicalSection {
        gust: GustColumn::None,
        reduced_frequencies: (0..=n).map(|i| k_max * i as f64 / n as f64).collect(),
        ..settings
    }
    .model()
    .expect("valid section")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn onset(points: &[FlutterPoint]) -> &FlutterPoint {
    points.iter().find(|f| f.direction == Direction::Destabilizing).expect("a flutter onset in the range")
}

/// A flutter crossing at `velocity`, `omega` of a speed sweep at `density`.
fn flutter_at(density: f64, velocity: f64, omega: f64) -> Crossing {
    Crossing {
        q: 0.5 * density * velocity * velocity,
        velocity,
        omega,
        kind: CrossingKind::Flutter,
        direction: Direction::Destabilizing,
    }
}

/// Started a few per cent off (as a rational approximation with few lags would be), on
/// either side, at fixed density and at fixed speed, the check finds the p-k sweep's
/// flutter point. Tolerance `1e-9` relative: both solve the same p-k equations on the same
/// spline, `k` converged to `1e-12` and the crossing refined to `1e-12` relative in the
/// parameter; the two differ only in where Brent's method starts (measured: about `1e-13`).
#[test]
fn the_check_finds_the_pk_sweeps_point() {
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 4.0 };
    let f = onset(&pk_flutter(&model, sweep, &PkSettings::default()).unwrap().flutter).clone();
    // Work counters per start (pinned, so that an algorithm change shows up): parameter
    // values solved and eigenvalue problems. At the point itself: the start, one step, and
    // Brent's method on a bracket of one step.
    let work = [(4, 9), (10, 43), (12, 51), (20, 84)];
    for ((dv, dw), (solves, eigen_solves)) in
        [(0.0, 0.0), (-0.03, 0.02), (0.045, -0.03), (0.15, 0.1)].into_iter().zip(work)
    {
        let c = flutter_at(1.0, f.velocity * (1.0 + dv), f.omega * (1.0 + dw));
        let check = pk_check(&model, sweep, c, &PkCheckSettings::default()).unwrap();
        assert_eq!(check.status, Status::Converged, "{check:?}");
        assert_eq!(check.note, None);
        let p = check.point.unwrap();
        assert_eq!((check.diagnostics.solves, check.diagnostics.eigen_solves), (solves, eigen_solves), "offset {dv}");
        for (name, a, b) in
            [("V", p.velocity, f.velocity), ("omega", p.omega, f.omega), ("k", p.k, f.k), ("q", p.q, f.q)]
        {
            assert!(rel(a, b) < 1e-9, "offset {dv}: {name} {a} vs p-k sweep {b}");
        }
        // The differences are of the p-k point from the state-space one.
        assert!((p.velocity_diff_pct - 100.0 * (p.velocity - c.velocity) / c.velocity).abs() < 1e-12);
        assert!((p.omega_diff_pct - 100.0 * (p.omega - c.omega) / c.omega).abs() < 1e-12);
        assert!((p.q_diff_pct - 100.0 * (p.q - c.q) / c.q).abs() < 1e-12);
    }
    // At fixed speed V_f, a crossing in q 6 % high: the same point, the speed unchanged.
    let sweep_q = Sweep::DynamicPressure { velocity: f.velocity, q_min: 0.5 * f.q, q_max: 1.5 * f.q };
    let c = Crossing { q: 1.06 * f.q, velocity: f.velocity, omega: f.omega, ..flutter_at(1.0, 1.0, 1.0) };
    let check = pk_check(&model, sweep_q, c, &PkCheckSettings::default()).unwrap();
    let p = check.point.unwrap();
    assert_eq!(check.status, Status::Converged);
    assert!(rel(p.q, f.q) < 1e-9 && rel(p.omega, f.omega) < 1e-9, "{p:?} vs {f:?}");
    assert_eq!(p.velocity_diff_pct, 0.0);
    assert!(rel(p.density, 1.0) < 1e-9);
}

/// The check of a state-space search's flutter point (the 2-DOF sample, eight tables to
/// `k = 1`, the default 4-lag fit) is the p-k sweep's point of the same tables, to the
/// same `1e-9`; and the fit is good there (the differences are small, below 0.5 %).
#[test]
fn the_check_of_a_state_space_point_is_the_pk_point() {
    let model = Samples::typical_section_2dof();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = asero_statespace::Assembler::new(&model, &fit.approximation).unwrap();
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.2, v_max: 2.6 };
    let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    let f = onset(&ss.flutter);
    let check = pk_check(&model, sweep, f.into(), &PkCheckSettings::default()).unwrap();
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let reference = onset(&pk.flutter);
    let p = check.point.unwrap();
    println!("state space {} / {}, check {:?}, {:?}", f.velocity, f.omega, p, check.diagnostics);
    assert_eq!(check.status, Status::Converged);
    assert!(rel(p.velocity, reference.velocity) < 1e-9 && rel(p.omega, reference.omega) < 1e-9);
    assert!(p.velocity_diff_pct.abs() < 0.5 && p.omega_diff_pct.abs() < 0.5, "{p:?}");
}

/// Divergence: the check of a crossing claimed 5 % low finds the closed-form divergence
/// speed `U_D / (b ω_α) = √(μ r² / (2 (½ + a))) = √8` (Hodges & Pierce 2011, sec. 5.2) of
/// the p-k equations at `k = 0`. Tolerance `1e-10`, as for `pk_flutter`'s divergence: the
/// refinement's width plus the spline's value at `k = 0`, which is the table's.
#[test]
fn a_divergence_check_finds_the_closed_form_speed() {
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 3.5 };
    let u_d = 8f64.sqrt();
    for v in [0.95 * u_d, 1.04 * u_d] {
        let c = Crossing {
            q: 0.5 * v * v,
            velocity: v,
            omega: 0.0,
            kind: CrossingKind::Divergence,
            direction: Direction::Destabilizing,
        };
        let check = pk_check(&model, sweep, c, &PkCheckSettings::default()).unwrap();
        println!("divergence from {v}: {check:?}");
        assert_eq!(check.status, Status::Converged, "{check:?}");
        let p = check.point.unwrap();
        assert!(rel(p.velocity, u_d) < 1e-10, "U_D {} vs {u_d}", p.velocity);
        assert_eq!((p.omega, p.omega_diff_pct, p.k), (0.0, 0.0, 0.0));
    }
}

/// A crossing where the tabulated p-k solution has none within ±20 %: no point, the
/// status `not_converged`, and the searched range.
#[test]
fn no_pk_crossing_nearby_is_a_status_not_a_number() {
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 4.0 };
    // V_f = 2.18: at V = 1.2 the section is stable from 0.96 to 1.44.
    let check = pk_check(&model, sweep, flutter_at(1.0, 1.2, 0.6), &PkCheckSettings::default()).unwrap();
    assert_eq!(check.status, Status::NotConverged);
    assert_eq!(check.point, None);
    match check.note {
        Some(CheckNote::NoCrossing { min, max }) => assert!(rel(min, 0.96) < 1e-12 && rel(max, 1.44) < 1e-12),
        other => panic!("{other:?}"),
    }
    // Both sides searched, 20 steps each, after the start.
    assert_eq!(check.diagnostics.solves, 41);
}

/// Tables to `k = 0.25` below the flutter point's `k_f = 0.297`: the check finds the
/// crossing with `Q` held at the top of the table, as `pk_flutter` does before excluding
/// it, and flags it with the `k` it asks for (the same as `pk_flutter`'s, to `1e-9`).
#[test]
fn a_crossing_beyond_the_table_is_flagged() {
    let model = dense(Samples::typical_section_2dof_settings(), 0.25, 25);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.5, v_max: 3.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let excluded = pk.excluded.iter().find(|e| matches!(e.reason, Exclusion::BeyondTable { .. })).expect("excluded");
    let check = pk_check(&model, sweep, flutter_at(1.0, 2.18, 0.649), &PkCheckSettings::default()).unwrap();
    assert_eq!(check.status, Status::Flagged);
    let Some(CheckNote::BeyondTable { k_wanted }) = check.note else { panic!("{:?}", check.note) };
    let p = check.point.unwrap();
    // The crossing is pk_flutter's; its k is the root's own `ω b / V` (pk_flutter's
    // `excluded.k` is the first point of its bracket that left the table, not the crossing's).
    assert!(rel(p.velocity, excluded.velocity) < 1e-9 && rel(p.q, excluded.q) < 1e-9, "{p:?} vs {excluded:?}");
    assert!(k_wanted > 0.25 && p.k == k_wanted && rel(k_wanted, p.omega * model.semichord / p.velocity) < 1e-12);
}

/// Bad input is an error naming the field, never a panic.
#[test]
fn bad_input_names_the_field() {
    let model = Samples::typical_section_2dof();
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: 3.0 };
    let err = |c: Crossing, s: &PkCheckSettings| pk_check(&model, sweep, c, s).expect_err("bad input").to_string();
    let ok = PkCheckSettings::default();
    assert!(err(flutter_at(1.0, f64::NAN, 0.6), &ok).contains("crossing.velocity"));
    assert!(err(flutter_at(1.0, -2.0, 0.6), &ok).contains("crossing.velocity"));
    assert!(err(flutter_at(1.0, 2.0, 0.0), &ok).contains("crossing.omega"));
    assert!(err(flutter_at(1.0, 2.0, 0.6), &PkCheckSettings { max_offset: 1.0, ..ok.clone() }).contains("max_offset"));
    assert!(err(flutter_at(1.0, 2.0, 0.6), &PkCheckSettings { step: 0.5, ..ok.clone() }).contains("settings.step"));
    assert!(
        err(flutter_at(1.0, 2.0, 0.6), &PkCheckSettings { step: f64::NAN, ..ok.clone() }).contains("settings.step")
    );
    let q_sweep = Sweep::DynamicPressure { velocity: 2.0, q_min: 0.0, q_max: 3.0 };
    // (q = 0 is a crossing the search can report: a status, tested below; q < 0 is bad.)
    let c = Crossing { q: -1.0, ..flutter_at(1.0, 2.0, 0.6) };
    let e = pk_check(&model, q_sweep, c, &ok).unwrap_err();
    assert!(matches!(&e, FlutterError::Field(FieldError::OutOfRange { field, .. }) if field == "crossing.q"), "{e}");
    let bad_sweep = Sweep::Velocity { density: 0.0, v_min: 1.0, v_max: 3.0 };
    assert!(pk_check(&model, bad_sweep, flutter_at(1.0, 2.0, 0.6), &ok).unwrap_err().to_string().contains("density"));
    // A divergence crossing needs no frequency.
    let d = Crossing { omega: f64::NAN, kind: CrossingKind::Divergence, ..flutter_at(1.0, 2.0, 0.6) };
    assert!(pk_check(&model, sweep, d, &ok).is_ok());
}

#[test]
fn a_crossing_at_zero_pressure_is_not_checked_and_says_why() {
    // A crossing at q = 0 (a q sweep that starts unstable): no aerodynamics to check, a
    // status with its note, not an error.
    let model = asero_aero::Samples::typical_section_2dof();
    let sweep = Sweep::DynamicPressure { velocity: 2.0, q_min: 0.0, q_max: 4.0 };
    let c = Crossing { q: 0.0, velocity: 2.0, omega: 0.5, ..flutter_at(1.0, 2.0, 0.5) };
    let r = pk_check(&model, sweep, c, &PkCheckSettings::default()).unwrap();
    assert_eq!(r.status, Status::NotConverged);
    assert_eq!(r.note, Some(CheckNote::ZeroPressure));
    assert!(r.point.is_none());
}

/// A root at `p = 0` at every `q` (the fighter wing's free roll: `K − q Q(0)` singular
/// whatever `q`) is no divergence, and the check said so of any: the state-space
/// divergence at 628,995 Pa (the seed's regular constraints) "passed" at +0.000 % while the
/// p-k method's own is at 701,953 Pa. The check now finds where one more p-k root reaches
/// `p = 0` (`CheckNote::ZeroRootCriterion`): the p-k method's divergence (the reference, a
/// second way to the same condition: its real root's sign change, refined); on the Goland
/// wing (no rigid-body mode) a divergence crossing is still checked by the walk.
#[test]
fn a_rigid_body_zero_root_does_not_pass_a_divergence_check() {
    let fighter = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    let sweep = Sweep::DynamicPressure { velocity: 300.0, q_min: 0.0, q_max: 800_000.0 };
    let at = |q: f64| Crossing {
        q,
        velocity: 300.0,
        omega: 0.0,
        kind: CrossingKind::Divergence,
        direction: Direction::Destabilizing,
    };
    let pk = pk_flutter(&fighter, sweep, &PkSettings::default()).unwrap();
    let [d] = pk.divergence.as_slice() else { panic!("{:?}", pk.divergence) };
    for q in [628_995.0, 702_045.0] {
        let c = pk_check(&fighter, sweep, at(q), &PkCheckSettings::default()).unwrap();
        assert_eq!((c.status, c.note), (Status::Converged, Some(CheckNote::ZeroRootCriterion)));
        let p = c.point.expect("a p-k divergence");
        eprintln!("check from {q}: {} Pa; pk_flutter {} Pa", p.q, d.q);
        // Both refined by Brent to refine_tolerance (1e-12 relative) on functions that
        // vanish at the same q: 1e-9.
        assert!((p.q / d.q - 1.0).abs() < 1e-9, "{} against {}", p.q, d.q);
        assert!((p.q_diff_pct - 100.0 * (p.q - q) / q).abs() < 1e-9 && p.omega == 0.0);
    }
    let goland = Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let sweep = Sweep::DynamicPressure { velocity: 500.0, q_min: 0.0, q_max: 1200.0 };
    let pk = pk_flutter(&goland, sweep, &PkSettings::default()).unwrap();
    let [d] = pk.divergence.as_slice() else { panic!("{:?}", pk.divergence) };
    // A state-space point 1 % off: the check finds the p-k divergence (same iterations:
    // to their tolerances, 1e-9 relative).
    let c = pk_check(
        &goland,
        sweep,
        Crossing { q: 1.01 * d.q, velocity: 500.0, omega: 0.0, kind: CrossingKind::Divergence, direction: d.direction },
        &PkCheckSettings::default(),
    )
    .unwrap();
    let p = c.point.expect("a p-k divergence");
    assert!((p.q / d.q - 1.0).abs() < 1e-9, "{} against {}", p.q, d.q);
}
