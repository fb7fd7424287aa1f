//! State-space flutter of the sample problems, against independent references.

use asero_aero::Samples;
use asero_flutter::*;
use asero_rfa::{FitSettings, Roots, fit_model};
use asero_statespace::{Assembler, FlightCondition};
use faer::Mat;

/// The fit these tracker tests were written on (the default before issue #13): 4 lags at
/// ZAERO's roots, the alternation. The tests are about the tracker on that system.
fn earlier_default() -> FitSettings {
    FitSettings {
        roots: Roots::Default { lags: 4 },
        root_optimization: asero_rfa::RootOptimization::Off,
        solver: asero_rfa::Solver::Alternation,
        ..FitSettings::default()
    }
}

/// The Hodges & Pierce 2-DOF section, exact Theodorsen aerodynamics fitted with 6 MS lags.
fn section_2dof() -> (asero_model::Model, Assembler, f64) {
    let model = Samples::typical_section_2dof();
    let settings = FitSettings { roots: Roots::Default { lags: 6 }, ..FitSettings::default() };
    let fit = fit_model(&model, &settings).unwrap();
    let err = fit.report.errors.normalized_error;
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    (model, asm, err)
}

/// The reference V-g flutter point of the sample on exact Theodorsen aerodynamics,
/// from `fixtures/reference/hodges_pierce_flutter.csv` (an independent Python solution).
fn reference_2dof() -> (f64, f64, f64) {
    let text = include_str!("../../../fixtures/reference/hodges_pierce_flutter.csv");
    let line =
        text.lines().find(|l| !l.starts_with('#') && l.chars().next().is_some_and(|c| c.is_ascii_digit())).unwrap();
    let v: Vec<f64> = line.split(',').map(|x| x.trim().parse().unwrap()).collect();
    (v[0], v[1], v[2])
}

#[test]
fn two_dof_section_flutters_where_the_exact_aerodynamics_say() {
    let (_, asm, fit_error) = section_2dof();
    let (u_ref, omega_ref, _k_ref) = reference_2dof();
    // b = 1, ω_α = 1, reference density 1: U/(b ω_α) is the speed itself.
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 };
    let result = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    assert_eq!(result.flutter.len(), 1, "{:#?}", result.flutter);
    let f = &result.flutter[0];
    eprintln!(
        "fit error {fit_error:.2e}; flutter V = {} (ref {u_ref}), omega = {} (ref {omega_ref}); {:?}",
        f.velocity, f.omega, result.status
    );
    // The state-space model differs from the exact one only by the fit: a normalized
    // fit error e moves the flutter speed by about e times the sensitivity of the
    // flutter determinant (order one here), so 10 e bounds it (and 1e-3 at least).
    let tol = (10.0 * fit_error).max(1e-3);
    assert!((f.velocity / u_ref - 1.0).abs() < tol, "V_f = {} vs {u_ref}", f.velocity);
    assert!((f.omega / omega_ref - 1.0).abs() < tol, "omega_f = {} vs {omega_ref}", f.omega);
    assert_eq!(f.direction, Direction::Destabilizing);
    assert!((f.k - f.omega * 1.0 / f.velocity).abs() < 1e-14);
    assert!((f.density - 1.0).abs() < 1e-12 && (f.q - 0.5 * f.velocity * f.velocity).abs() < 1e-12 * f.q);
}

/// Identity 7: at the reported `q_f` the tracked root has zero real part (to 1e-10 of its
/// modulus), and the point is refined to 1e-10 relative in the parameter.
#[test]
fn refined_flutter_point_is_on_the_imaginary_axis() {
    // On the fit these identities were written for (with the optimized 6-lag fit the
    // velocity sweep below finds its crossing at V = 2.125, not at V = 2: a tracker
    // question left for issue #14).
    let model = Samples::typical_section_2dof();
    let fit = fit_model(&model, &FitSettings { roots: Roots::Default { lags: 6 }, ..earlier_default() }).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let v = 2.0;
    let result =
        flutter_search(&asm, Sweep::DynamicPressure { velocity: v, q_min: 0.0, q_max: 8.0 }, &LocusSettings::default())
            .unwrap();
    assert_eq!(result.diagnostics.unconverged_refinements, 0);
    let f = &result.flutter[0];
    let sys = asm.assemble(FlightCondition::new(f.q, v).unwrap()).unwrap();
    let roots = eigen::system_roots(&sys.Z, &sys.A, eigen::Vectors::None).expect("finite system");
    let root = roots.values.iter().min_by(|a, b| (a.im - f.omega).abs().total_cmp(&(b.im - f.omega).abs())).unwrap();
    assert!(root.re.abs() < 1e-10 * root.norm(), "Re = {:e}, |λ| = {}", root.re, root.norm());
    // The same crossing from a velocity sweep at the flutter density agrees to 1e-10.
    let rho = f.density;
    let by_v =
        flutter_search(&asm, Sweep::Velocity { density: rho, v_min: 1.0, v_max: 3.0 }, &LocusSettings::default())
            .unwrap();
    // (The same crossing: the one nearest V; the fit may add others.)
    let g = by_v.flutter.iter().min_by(|a, b| (a.velocity - v).abs().total_cmp(&(b.velocity - v).abs())).unwrap();
    assert!((g.velocity / v - 1.0).abs() < 1e-10, "{} vs {v}", g.velocity);
}

#[test]
fn branches_are_labelled_by_their_origin() {
    let (model, asm, _) = section_2dof();
    let result = flutter_search(
        &asm,
        Sweep::DynamicPressure { velocity: 2.0, q_min: 0.0, q_max: 1.0 },
        &LocusSettings::default(),
    )
    .unwrap();
    let labels: Vec<&str> = result.locus.branches.iter().map(|b| b.label.as_str()).collect();
    for m in &model.modes {
        assert!(labels.contains(&m.as_str()) && labels.contains(&format!("{m} (conjugate)").as_str()), "{labels:?}");
    }
    for i in 1..=6 {
        assert!(labels.contains(&format!("lag {i}").as_str()), "{labels:?}");
    }
    // At q = 0 the lag roots are V/b R exactly.
    let lag1 = result.locus.branches.iter().find(|b| b.label == "lag 1").unwrap();
    assert!(lag1.roots[0].re < 0.0 && lag1.roots[0].im == 0.0);
}

#[test]
fn zero_gain_changes_nothing_and_a_stabilizing_gain_raises_the_flutter_pressure() {
    let model = Samples::typical_section_ase();
    let fit = fit_model(&model, &earlier_default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let sweep = Sweep::Velocity { density: 1.225, v_min: 20.0, v_max: 600.0 };
    let settings = LocusSettings::default();
    let open = flutter_search(&asm, sweep, &settings).unwrap();
    assert!(!open.flutter.is_empty(), "open loop must flutter in range");
    let zero = ClosedLoop { open: &asm, gains: Mat::zeros(1, 2) };
    let closed_zero = flutter_search(&zero, sweep, &settings).unwrap();
    assert_eq!(closed_zero.flutter, open.flutter, "G = 0 closed loop is the open loop");
    // Flap command from pitch rate (sensor 0), δ_cmd = −0.002 α̇: a rate damper on the
    // flap. It keeps every root stable at the start of the sweep and moves the flutter
    // point of the same branch up (slightly: one trailing-edge flap with a rate gyro has
    // little authority on this section; gains of −0.005 and beyond destabilize the pitch
    // branch at low speed, which this test would catch as a root unstable at the start).
    let cl = ClosedLoop { open: &asm, gains: Mat::from_fn(1, 2, |_, j| if j == 0 { -0.002 } else { 0.0 }) };
    let r = flutter_search(&cl, sweep, &settings).unwrap();
    assert!(r.locus.branches.iter().all(|b| b.roots[0].re < 0.0), "closed loop unstable at the start of the sweep");
    let (fo, fc) = (&open.flutter[0], &r.flutter[0]);
    assert_eq!(fc.branch, fo.branch);
    // The refinement is to 1e-13; a 0.1% rise is a real effect of the gain.
    assert!(fc.q > 1.001 * fo.q, "closed-loop q_f {} does not exceed open-loop {}", fc.q, fo.q);
}

#[test]
fn bad_ranges_are_clear_errors() {
    let (_, asm, _) = section_2dof();
    let s = LocusSettings::default();
    for (sweep, needle) in [
        (Sweep::DynamicPressure { velocity: 2.0, q_min: 1.0, q_max: 1.0 }, "empty or reversed"),
        (Sweep::DynamicPressure { velocity: 2.0, q_min: 2.0, q_max: 1.0 }, "empty or reversed"),
        (Sweep::DynamicPressure { velocity: f64::NAN, q_min: 0.0, q_max: 1.0 }, "velocity"),
        (Sweep::DynamicPressure { velocity: 2.0, q_min: -1.0, q_max: 1.0 }, "negative"),
        (Sweep::Velocity { density: 1.0, v_min: 0.0, v_max: 1.0 }, "v_min"),
        (Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: f64::INFINITY }, "not finite"),
    ] {
        let err = flutter_search(&asm, sweep, &s).unwrap_err();
        assert!(err.to_string().contains(needle), "{err}");
    }
}

/// The state-space method with a minimum-state fit against the p-k method on the
/// tabulated (exact Theodorsen) data, for several sections: they agree within the fit's
/// error. The p-k reference uses 201 tables from k = 0 to 2 (spline error ~1e-9); the
/// state-space model fits the sample's own coarse table (8 or 12 k) with 6 lags.
#[test]
fn state_space_agrees_with_pk_within_the_fit_error() {
    use asero_aero::TypicalSection;
    use asero_flutter::pk::{PkSettings, pk_flutter};
    let sections: Vec<(&str, TypicalSection, f64, f64)> = vec![
        ("Hodges & Pierce 2-DOF", Samples::typical_section_2dof_settings(), 1.0, 4.0),
        (
            "2-DOF, a = -0.3, mu = 10",
            TypicalSection { a: -0.3, mu: 10.0, ..Samples::typical_section_2dof_settings() },
            1.0,
            4.0,
        ),
        ("Edwards 3-DOF", Samples::typical_section_3dof_settings(), 1.225, 600.0),
    ];
    for (name, section, density, v_max) in sections {
        let coarse = section.model().unwrap();
        let dense = TypicalSection {
            reduced_frequencies: (0..=200).map(|i| 2.0 * i as f64 / 200.0).collect(),
            ..section.clone()
        }
        .model()
        .unwrap();
        let sweep = Sweep::Velocity { density, v_min: v_max / 20.0, v_max };
        let pk = pk_flutter(&dense, sweep, &PkSettings::default()).unwrap();
        let fit =
            fit_model(&coarse, &FitSettings { roots: Roots::Default { lags: 6 }, ..FitSettings::default() }).unwrap();
        let asm = Assembler::new(&coarse, &fit.approximation).unwrap();
        let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
        let (p, s) = (&pk.flutter[0], &ss.flutter[0]);
        let e = fit.report.errors.normalized_error;
        eprintln!(
            "{name}: p-k V_f = {}, omega = {}; state space V_f = {}, omega = {}; fit error {e:.2e}",
            p.velocity, p.omega, s.velocity, s.omega
        );
        // Same bound as above: about 10 e, and at least 2e-3 (the coarse table's k
        // spacing limits what a fit can know between tables).
        let tol = (10.0 * e).max(2e-3);
        assert!((s.velocity / p.velocity - 1.0).abs() < tol, "{name}: V_f {} vs {}", s.velocity, p.velocity);
        assert!((s.omega / p.omega - 1.0).abs() < tol, "{name}: omega_f {} vs {}", s.omega, p.omega);
    }
}

/// Regression: Roger's method repeats each lag root once per column, so at `q = 0` the
/// lag roots are n_q-fold repeated and their eigenvectors rotate freely; the tracker used
/// to call every step ambiguous and creep at the minimum step until `max_points`.
#[test]
fn roger_repeated_lag_roots_do_not_stall_the_tracker() {
    let model = Samples::typical_section_3dof();
    let settings =
        FitSettings { method: asero_rfa::Method::Roger, roots: Roots::Default { lags: 2 }, ..FitSettings::default() };
    let fit = fit_model(&model, &settings).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let r =
        flutter_search(&asm, Sweep::Velocity { density: 1.225, v_min: 30.0, v_max: 600.0 }, &LocusSettings::default())
            .unwrap();
    assert!(!r.diagnostics.truncated && r.diagnostics.forced_steps == 0, "{:?}", r.diagnostics);
    assert_eq!(r.flutter.len(), 1);
}

#[test]
fn real_lag_roots_meeting_on_the_axis_do_not_stall_the_tracker() {
    // On the Goland wing (fixtures/goland.ron) two real lag roots meet near 650 ft/s and
    // leave the axis as a complex pair (to meet it again before 700 ft/s). Their eigenvectors coalesce at the branch point, so
    // neither the distance nor the correlation test can separate them; before the
    // real-axis-pair rule the tracker halved its step to the minimum there (3 forced
    // steps, 106 points, 226 solves).
    let model = asero_aero::Samples::goland_wing();
    let fit = fit_model(&model, &earlier_default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let r = flutter_search(
        &asm,
        Sweep::Velocity { density: 0.002378, v_min: 100.0, v_max: 700.0 },
        &LocusSettings::default(),
    )
    .unwrap();
    assert_eq!(r.diagnostics.forced_steps, 0, "{:?}", r.diagnostics);
    let lags: Vec<&Branch> = r.locus.branches.iter().filter(|b| matches!(b.origin, Origin::Lag(_))).collect();
    let paired = (0..r.locus.points.len()).filter(|&s| {
        lags.iter().any(|a| {
            a.roots[s].im > 0.0
                && lags.iter().any(|b| (b.roots[s] - a.roots[s].conj()).norm() <= 1e-9 * a.roots[s].norm())
        })
    });
    assert!(paired.count() > 0, "two lag roots form a complex pair somewhere in the sweep");
    // The flutter point is the one of the CLI's table (p-k on the tables: 449.4 ft/s).
    assert_eq!(r.flutter.len(), 1);
    assert!((r.flutter[0].velocity - 449.6).abs() < 0.1, "{:?}", r.flutter[0]);
}

/// A speed sweep over fourteen decades (1e-6 to 1e8, both inside the accepted range): the
/// refinement's finite difference near the bottom took `p − δ` to V = 0, and the search
/// failed with "velocity = 0 must be positive" (helper-45). Now it finishes; a range so
/// wide puts its smallest step (1e-7 of it) above the flutter speed, which the forced
/// step there reports, and the status says so.
#[test]
fn a_sweep_over_many_decades_finishes_and_says_where_it_is_coarse() {
    let (_, asm, _) = section_2dof();
    let r = flutter_search(&asm, Sweep::Velocity { density: 1.0, v_min: 1e-6, v_max: 1e8 }, &LocusSettings::default())
        .unwrap();
    assert!(!r.status.is_converged(), "{:?}", r.status);
    assert!(r.diagnostics.forced_steps > 0, "a forced step reported: {:?}", r.diagnostics);
}

/// With threads to spare the search solves the point its next step reaches beside the one
/// it needs (`locus::advance`), the lead-in's end beside the labelling at q = 0, and both
/// sides of an ambiguous step together; it uses a solve only where a serial run makes it,
/// so the search is the serial one, bit for bit, its count of eigen-solves included. The
/// Goland wing from 100 to 700 ft/s has a lead-in (q = 11.9 at its start), solves ahead
/// (checked with a temporary print: 9 at the cap) and an ambiguous step; a pool of one
/// thread solves nothing ahead.
#[test]
fn the_search_on_two_threads_is_the_serial_search() {
    let model = Samples::goland_wing();
    let fit = fit_model(&model, &FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let sweep = Sweep::Velocity { density: 0.002378, v_min: 100.0, v_max: 700.0 };
    let search = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| flutter_search(&asm, sweep, &LocusSettings::default()).unwrap())
    };
    let (serial, parallel) = (search(1), search(2));
    assert!(!serial.flutter.is_empty() && serial.locus.points.len() > 20, "{:?}", serial.diagnostics);
    assert_eq!(serial, parallel);
}
