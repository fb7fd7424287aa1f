//! A system already unstable at the start of a sweep is a result of every method
//! (`unstable_at_start`), never "no flutter in range"; and the eigen path gives typed
//! errors, never a panic or a hang, on non-finite or overflowing input.

use asero_flutter::eigen::{EigenError, Vectors, balance, eigen};
use asero_flutter::kmethod::{KSettings, k_method};
use asero_flutter::pk::{PkSettings, pk_flutter};
use asero_flutter::{LocusSettings, SearchError, Sweep, flutter_search};
use asero_statespace::Assembler;
use faer::Mat;

/// The 2-DOF typical section flutters near U/(b ω_α) = 2.18 (Theodorsen): a speed sweep
/// from 3 to 4 starts above it, so the pitch-plunge flutter branch is unstable at the
/// first point of every method.
fn above_flutter() -> (asero_model::Model, Sweep) {
    (asero_aero::Samples::typical_section_2dof(), Sweep::Velocity { density: 1.0, v_min: 3.0, v_max: 4.0 })
}

#[test]
fn state_space_reports_the_instability_at_the_start_of_a_sweep() {
    let (model, sweep) = above_flutter();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let r = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    assert!(r.flutter.iter().all(|f| f.direction != asero_flutter::Direction::Destabilizing));
    assert!(!r.unstable_at_start.is_empty(), "the flutter branch starts unstable: {:?}", r.flutter);
    for u in &r.unstable_at_start {
        assert!(u.re > 0.0 && u.omega >= 0.0);
        // hz is omega / 2π (to round-off).
        assert!((u.hz * 2.0 * std::f64::consts::PI - u.omega).abs() <= 1e-12 * u.omega.max(1.0));
    }
    // The same search from below the flutter speed starts stable (no false alarm).
    let below = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 };
    let r = flutter_search(&asm, below, &LocusSettings::default()).unwrap();
    assert!(r.unstable_at_start.is_empty(), "{:?}", r.unstable_at_start);
    assert_eq!(r.flutter.len(), 1);
}

#[test]
fn pk_and_k_report_the_instability_at_the_start_of_a_sweep() {
    let (model, sweep) = above_flutter();
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    assert!(pk.unstable_at_start.iter().any(|u| u.branch == "alpha" && u.omega > 0.0), "{:?}", pk.unstable_at_start);
    let k = k_method(&model, sweep, &KSettings::default()).unwrap();
    assert!(k.unstable_at_start.iter().any(|u| u.branch == "alpha"), "{:?}", k.unstable_at_start);
    // Below the flutter speed, neither flags anything.
    let below = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 };
    assert!(pk_flutter(&model, below, &PkSettings::default()).unwrap().unstable_at_start.is_empty());
    assert!(k_method(&model, below, &KSettings::default()).unwrap().unstable_at_start.is_empty());
}

/// Negative structural damping: unstable at q = 0 already, so a q sweep from 0 shows no
/// crossing for that mode; it must be reported, not silence.
#[test]
fn negative_damping_is_unstable_at_the_start() {
    let mut model = asero_aero::Samples::typical_section_2dof();
    let n = model.n_modes();
    model.damping = Some((0..n).map(|i| (0..n).map(|j| if i == j { -0.05 } else { 0.0 }).collect()).collect());
    let sweep = Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max: 0.01 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    assert_eq!(pk.unstable_at_start.len(), n, "{:?}", pk.unstable_at_start);
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let r = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    let structural: Vec<_> = r.unstable_at_start.iter().filter(|u| model.modes.contains(&u.branch)).collect();
    assert_eq!(structural.len(), n, "{:?}", r.unstable_at_start);
}

/// Balancing ended never once a row norm overflowed (the doubling loop met inf); now it is
/// bounded, and the eigen-solve answers a typed error for a non-finite matrix.
#[test]
fn balancing_ends_and_eigen_refuses_non_finite_matrices() {
    for bad in [f64::INFINITY, f64::NAN, f64::NEG_INFINITY] {
        let a = Mat::from_fn(4, 4, |i, j| if (i, j) == (1, 2) { bad } else { (i + 2 * j) as f64 });
        let (_, d) = balance(&a);
        assert!(d.iter().all(|x| x.is_finite() && *x > 0.0));
        match eigen(&a, Vectors::Right) {
            Err(EigenError::NonFinite { row: 1, col: 2, .. }) => {}
            other => panic!("expected NonFinite at (1, 2), got {other:?}"),
        }
    }
    // Finite entries whose row sums overflow (1e308 twice in a row): balancing ends, the
    // scaling factors stay finite and positive.
    let a = Mat::from_fn(3, 3, |i, j| if i == 0 && j > 0 { 1e308 } else { 1.0 });
    let (_, d) = balance(&a);
    assert!(d.iter().all(|x| x.is_finite() && *x > 0.0), "{d:?}");
}

/// A speed of 1e-300 overflows `q b / V`: the assembler names the matrix and the flight
/// condition; the search returns the error, not a panic in the eigensolver.
#[test]
fn an_overflowing_flight_condition_is_a_typed_error() {
    let model = asero_aero::Samples::typical_section_2dof();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let sweep = Sweep::DynamicPressure { velocity: 1e-300, q_min: 0.0, q_max: 1.0 };
    let e = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, SearchError::System(_)), "{e:?}");
    assert!(text.contains("non-finite") || text.contains("overflow"), "{text}");
    // The p-k method's overflow guard: a Q scaled to 1e300 cannot enter an eigen-solve.
    let mut big = model.clone();
    for t in &mut big.aero.tables {
        for row in t.re.iter_mut().chain(t.im.iter_mut()) {
            for x in row {
                *x *= 1e300;
            }
        }
    }
    let e =
        pk_flutter(&big, Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 }, &PkSettings::default()).unwrap_err();
    assert!(e.to_string().contains("overflow"), "{e}");
}

/// An undamped structure's roots lie on the imaginary axis at `q = 0`, and at a density so
/// small that the aerodynamic terms fall below round-off every root stays there: `Re λ` is
/// then round-off (about `1e-15 |λ|`, either sign), and its sign changes are not crossings.
/// They made flutter `end` rows at `q = 0` (or 1e-13) of every undamped mode in a `q` sweep
/// from 0, and rows of onsets and ends at `q ≈ 1e-296` in a speed sweep at density 1e-300.
#[test]
fn round_off_on_the_axis_is_not_a_crossing() {
    let model = asero_aero::Samples::typical_section_2dof();
    assert!(model.damping.is_none(), "the sample is undamped");
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    // q from 0 at V = 2: the flutter onset near q = 2.4 (Theodorsen's U/(b ω_α) = 2.18 at
    // density 1) is the one crossing; nothing at the start, where every root is neutral.
    let r = flutter_search(
        &asm,
        Sweep::DynamicPressure { velocity: 2.0, q_min: 0.0, q_max: 4.0 },
        &LocusSettings::default(),
    )
    .unwrap();
    assert!(r.flutter.iter().all(|f| f.q > 0.1), "{:?}", r.flutter);
    assert!(r.divergence.iter().all(|d| d.q > 0.1), "{:?}", r.divergence);
    assert!(r.unstable_at_start.is_empty(), "{:?}", r.unstable_at_start);
    // The one real crossing is still found.
    assert_eq!(r.flutter.len(), 1, "{:?}", r.flutter);
    // At density 1e-300 the aerodynamic forces are 1e-300 of the structure's: no crossing.
    let r =
        flutter_search(&asm, Sweep::Velocity { density: 1e-300, v_min: 0.5, v_max: 4.0 }, &LocusSettings::default())
            .unwrap();
    assert!(r.flutter.is_empty() && r.divergence.is_empty() && r.beyond_range.is_empty(), "{:?}", r.flutter);
}

/// The k method at density 1e-300: `g` is round-off (either sign) on every branch, and
/// its sign changes are no neutral points (on the Goland wing they were onset and end rows
/// of mode 2 at `q ≈ 6e-296`).
#[test]
fn the_k_method_finds_no_crossing_in_round_off() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let sweep = Sweep::Velocity { density: 1e-300, v_min: 50.0, v_max: 1000.0 };
    let k = k_method(&model, sweep, &KSettings::default()).unwrap();
    assert!(k.flutter.is_empty() && k.unstable_at_start.is_empty(), "{:?}", k.flutter);
    // At sea level the flutter onset (p-k 449.4 ft/s, docs/validation.md; Goland 450)
    // is still a crossing.
    let sea_level = Sweep::Velocity { density: 0.002378, v_min: 50.0, v_max: 1000.0 };
    let k = k_method(&model, sea_level, &KSettings::default()).unwrap();
    assert!(k.flutter.iter().any(|f| (f.velocity / 449.4 - 1.0).abs() < 0.01), "{:?}", k.flutter);
}

/// The k method at fixed speed: its `damping_g` there (`Im z / Re z`) is an aerodynamic
/// ratio, not a stability measure, so the start of a `q` sweep is judged by the classical
/// k-method at the start's density. On the Goland wing at 448.159 ft/s the p-k method
/// (the independent reference here) has the mode-2 onset near q = 240.6 lbf/ft^2: from
/// q = 0 nothing is unstable at the start (the code before reported mode_1 with
/// `Re p = 1811 1/s`), from 300 mode 2 and only it is, from 230 none.
#[test]
fn the_fixed_speed_k_method_judges_the_start_by_its_density() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let v = 448.159;
    let from = |q_min: f64| Sweep::DynamicPressure { velocity: v, q_min, q_max: 400.0 };
    let pk = pk_flutter(&model, from(0.0), &PkSettings::default()).unwrap();
    let onset = pk.flutter.iter().find(|f| f.direction == asero_flutter::Direction::Destabilizing).expect("an onset");
    assert!(onset.q > 230.0 && onset.q < 300.0, "{:?}", pk.flutter);
    for (q_min, expect) in [(0.0, vec![]), (230.0, vec![]), (300.0, vec![onset.branch.clone()])] {
        let k = k_method(&model, from(q_min), &KSettings::default()).unwrap();
        let labels: Vec<String> = k.unstable_at_start.iter().map(|u| u.branch.clone()).collect();
        assert_eq!(labels, expect, "q_min {q_min}: {:?}", k.unstable_at_start);
        assert_eq!(k.diagnostics.start_undetermined, 0, "q_min {q_min}");
        assert!(k.unstable_at_start.iter().all(|u| u.re > 0.0 && u.omega > 0.0));
        let p = pk_flutter(&model, from(q_min), &PkSettings::default()).unwrap();
        let pk_labels: Vec<String> = p.unstable_at_start.iter().map(|u| u.branch.clone()).collect();
        assert_eq!(labels, pk_labels, "q_min {q_min}: the p-k method's start");
    }
}

/// The k method's direction at fixed density is `g` rising with `V`, a first-order reading
/// that fails where the branch's speed turns back across the crossing. On the 2-DOF section
/// at density 0.046 the `alpha` branch crosses `g = 0` while its speed falls (8.9703 to
/// 8.9530): the rule called it an `end`, where the p-k method (the reference) has an onset
/// at V = 8.9666. The neutral point is now kept with its direction undecided, and flags.
#[test]
fn a_k_method_crossing_where_the_speed_turns_back_is_undecided() {
    let model = asero_aero::Samples::typical_section_2dof();
    let sweep = Sweep::Velocity { density: 0.046, v_min: 1.0, v_max: 20.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let onset = pk.flutter.iter().find(|f| f.direction == asero_flutter::Direction::Destabilizing).expect("p-k onset");
    let k = k_method(&model, sweep, &KSettings::default()).unwrap();
    // Near the p-k onset (the k-method's neutral point is the p-k method's, to the two
    // interpolations of the table: 1e-3).
    let near = |v: f64| (v / onset.velocity - 1.0).abs() < 1e-3;
    assert!(
        !k.flutter.iter().any(|f| near(f.velocity) && f.direction == asero_flutter::Direction::Stabilizing),
        "{:?}",
        k.flutter
    );
    let undecided = k.excluded.iter().filter(|e| e.reason == asero_flutter::pk::Exclusion::DirectionUndetermined);
    assert!(undecided.clone().any(|e| near(e.velocity)), "{:?} against p-k {}", k.excluded, onset.velocity);
    assert_eq!(k.diagnostics.undecided_directions, undecided.count());
    assert_eq!(k.status, asero_model::Status::Flagged);
}

/// The p-k method's crossings use the start's round-off tolerance too: in a `q` sweep from
/// 0 of the undamped 3-DOF section at 300 m/s, alpha's `Re p` at q = 0 is round-off of
/// either sign, and its sign change made an `end` row at q = 0. The onset of h (near
/// 55,800 Pa, as the state-space method finds it within the fit's error) stays.
#[test]
fn the_pk_method_finds_no_crossing_in_round_off() {
    let model = asero_aero::Samples::typical_section_3dof();
    assert!(model.damping.is_none(), "the sample is undamped");
    let sweep = Sweep::DynamicPressure { velocity: 300.0, q_min: 0.0, q_max: 300_000.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    assert!(pk.flutter.iter().all(|f| f.q > 1.0), "{:?}", pk.flutter);
    assert!(pk.divergence.iter().all(|d| d.q > 1.0), "{:?}", pk.divergence);
    let onset = pk.flutter.iter().find(|f| f.direction == asero_flutter::Direction::Destabilizing).expect("an onset");
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    let s = ss.flutter.iter().find(|f| f.direction == asero_flutter::Direction::Destabilizing).expect("an onset");
    // The two differ by the fit's error (its normalized error is below 1e-2 here): 5 %.
    assert_eq!(s.branch, onset.branch);
    assert!((s.q / onset.q - 1.0).abs() < 0.05, "state space {} against p-k {}", s.q, onset.q);
}
