//! The static divergence of a model with a rigid-body mode (the default model: a wing
//! free in roll on a sting) against an independent criterion on the tabulated data.
//!
//! The roll column of `K_s − q Re Q(0)` is zero, so `p = 0` is a root at every `q`, and
//! the divergence is where a second root reaches `p = 0`. Near `p = 0` the roll column of
//! `M p² + B p + K − q Q(p b/V)` is `p (B − q (b/V) Q₁)` to first order, with `Q₁` the
//! aerodynamic damping `Im Q(ik)/k` as `k → 0`; dividing it by `p`, the divergence is the
//! `q` at which `det` of `K_s − q Re Q(0)` with its roll column replaced by
//! `B − q (b/V) Q₁` vanishes. For the state space `Q₁` is the fit's `A₁ + D(−R)⁻¹E`; here
//! it is read off the table at the lowest `k` — the reference needs no fit. The same
//! determinant (no column replaced, on the Goland wing) checks the p-k method's divergences
//! where its branches do not follow the diverging roots.

use asero_flutter::{Direction, LocusSettings, Sweep, flutter_search};
use asero_rfa::{ConstraintSet, FitSettings, fit_model};
use asero_statespace::Assembler;

/// `det` of the criterion's matrix at `q` (module docs), the rigid-body column `r`'s
/// damping taken from table 1 (the lowest `k ≠ 0`); `None`: no column replaced, `det` of
/// `K_s − q Re Q(0)`.
fn criterion(model: &asero_model::Model, r: Option<usize>, velocity: f64, q: f64) -> f64 {
    let n = model.n_modes();
    let (steady, low) = (&model.aero.tables[0], &model.aero.tables[1]);
    let b = model.damping_or_zero();
    let c = model.semichord;
    faer::Mat::<f64>::from_fn(n, n, |i, j| {
        if Some(j) == r {
            b[i][j] - q * (c / velocity) * low.im[i][j] / low.k
        } else {
            model.stiffness[i][j] - q * steady.re[i][j]
        }
    })
    .determinant()
}

/// The roots of the criterion in `(0, q_max)`: a scan of 400 steps for sign changes, then
/// bisection of each to round-off.
fn criterion_roots(model: &asero_model::Model, r: Option<usize>, velocity: f64, q_max: f64) -> Vec<f64> {
    criterion_roots_along(model, r, |_| velocity, q_max)
}

/// [`criterion_roots`] along a sweep whose speed at `q` is `speed(q)` (a speed sweep at
/// fixed density: `V = sqrt(2 q / rho)`).
fn criterion_roots_along(
    model: &asero_model::Model,
    r: Option<usize>,
    speed: impl Fn(f64) -> f64,
    q_max: f64,
) -> Vec<f64> {
    let grid: Vec<f64> = (1..=400).map(|i| q_max * f64::from(i) / 400.0).collect();
    roots_on(|q| criterion(model, r, speed(q), q), &grid)
}

/// The roots of `f` between the points of `grid`: its sign changes, each bisected to
/// round-off.
fn roots_on(f: impl Fn(f64) -> f64, grid: &[f64]) -> Vec<f64> {
    let changes = grid.windows(2).filter(|w| f(w[0]).signum() != f(w[1]).signum());
    changes
        .map(|w| {
            let (mut lo, mut hi) = (w[0], w[1]);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid).signum() == f(lo).signum() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect()
}

/// The one root of the criterion in `(0, q_max)`.
fn criterion_root(model: &asero_model::Model, r: usize, velocity: f64, q_max: f64) -> f64 {
    let roots = criterion_roots(model, Some(r), velocity, q_max);
    let &[q] = roots.as_slice() else { panic!("one sign change of the criterion: {roots:?}") };
    q
}

#[test]
fn the_default_fit_gives_the_divergence_of_a_free_rolling_wing() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    assert_eq!(asero_model::rigid_body_modes(&model), vec![0], "the roll mode is the one rigid-body mode");
    let (velocity, q_max) = (300.0, 8e5);
    let reference = criterion_root(&model, 0, velocity, q_max);
    let settings = FitSettings { constraints: ConstraintSet::for_model(&model), ..FitSettings::default() };
    let fit = fit_model(&model, &settings).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let ss = flutter_search(&asm, Sweep::DynamicPressure { velocity, q_min: 0.0, q_max }, &LocusSettings::default())
        .unwrap();
    let onsets: Vec<f64> =
        ss.divergence.iter().filter(|d| d.direction == Direction::Destabilizing).map(|d| d.q).collect();
    let [q] = onsets.as_slice() else { panic!("one divergence onset: {:?}", ss.divergence) };
    eprintln!("divergence: state space {q:.1} Pa, criterion {reference:.1} Pa");
    // The criterion's own error: the damping read at k = 0.02 instead of its limit at
    // k -> 0; read at k = 0.05 it moves the root by 0.06 %, and a linear extrapolation
    // of the two to k = 0 by 0.04 %. The fit matches Im Q at k = 0.02 in the roll column
    // (ConstraintSet::for_model) and bends between 0 and 0.02 by its lag terms: 0.3 %
    // bounds both, a thirtieth of the 10 % by which the seed's regular constraints (Im
    // matched at k_max) miss it.
    assert!((q / reference - 1.0).abs() < 3e-3, "state space {q} against the criterion's {reference}");
}

/// The p-k method at a fixed speed of 30 m/s: the roll branch stays on its root at `p = 0`
/// and no branch follows the real root that diverges, so the tracked loci miss it; the
/// zero-root determinant's sign (`pk` module doc, "Real roots no branch shows") finds it.
/// Before, the run ended `converged` with no divergence: a silent miss.
#[test]
fn the_pk_method_finds_a_divergence_no_branch_tracks_and_says_so() {
    use asero_flutter::pk::{PkSettings, UntrackedKind, pk_flutter};
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    let (velocity, q_max) = (30.0, 8e5);
    let reference = criterion_root(&model, 0, velocity, q_max);
    let sweep = Sweep::DynamicPressure { velocity, q_min: 0.0, q_max };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let [d] = pk.divergence.as_slice() else { panic!("one divergence: {:?}", pk.divergence) };
    assert_eq!(d.direction, Direction::Destabilizing);
    // The p-k determinant takes the damping column's `(Im Q/k)(0)` from the spline's limit
    // at k = 0, the reference from the table at k = 0.02: 0.06 % apart at most (the first
    // test's measurement of that difference); 1e-3 bounds it.
    assert!((d.q / reference - 1.0).abs() < 1e-3, "p-k {} against the criterion's {reference}", d.q);
    let [u] = pk.untracked.as_slice() else { panic!("one untracked root: {:?}", pk.untracked) };
    assert_eq!(u.kind, UntrackedKind::Divergence { direction: Direction::Destabilizing });
    assert_eq!(u.q, d.q, "the untracked entry is the divergence point");
    assert_eq!((u.re, u.within), (None, None), "a refined divergence: {u:?}");
    assert_eq!(pk.diagnostics.untracked_real_roots, 1);
    assert_eq!(pk.status, asero_model::Status::Flagged, "a root off every branch flags the loci");

    // A range 30 Pa wide around it: the diverging root is 1e-7 1/s at the first point past
    // the crossing, beside the roll's persistent zero (helper-42: it was taken for it).
    let narrow = Sweep::DynamicPressure { velocity, q_min: d.q - 23.0, q_max: d.q + 7.0 };
    let pk_narrow = pk_flutter(&model, narrow, &PkSettings::default()).unwrap();
    let [n] = pk_narrow.divergence.as_slice() else { panic!("one divergence: {:?}", pk_narrow.divergence) };
    assert!((n.q / d.q - 1.0).abs() < 1e-10, "the same point: {} against {}", n.q, d.q);

    // Started above the divergence, the same root is unstable at the start, off every branch.
    let above = Sweep::DynamicPressure { velocity, q_min: 1.07 * reference, q_max };
    let pk = pk_flutter(&model, above, &PkSettings::default()).unwrap();
    let [u] = pk.untracked.as_slice() else { panic!("one untracked root: {:?}", pk.untracked) };
    assert_eq!(u.kind, UntrackedKind::UnstableAtStart);
    let re = u.re.expect("the root's value at the start");
    assert!(re > 0.0, "in the right half plane: {re}");
    assert!(pk.unstable_at_start.iter().any(|s| s.re == re && s.omega == 0.0), "{:?}", pk.unstable_at_start);
    assert!(pk.divergence.is_empty(), "no crossing in the range: {:?}", pk.divergence);
    assert_eq!(pk.status, asero_model::Status::Flagged);
}

/// The Goland wing at 100 ft/s to 30,000 lbf/ft²: three divergences, of which the p-k
/// branches follow only the first (mode 1's pair splits on the real axis and its branch
/// follows one real root; the next two roots to cross are not on any branch). Each p-k
/// onset equals a root of `det(K − q Re Q(0))` on Goland's `k = 0` table (no rigid-body
/// mode), the two untracked ones listed as such (helper-42: the second was missed, the
/// third reported with the second's root).
#[test]
fn the_pk_method_reports_every_divergence_a_determinant_sees() {
    use asero_flutter::pk::{PkSettings, UntrackedKind, pk_flutter};
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let (velocity, q_max) = (100.0, 30000.0);
    let reference = criterion_roots(&model, None, velocity, q_max);
    assert_eq!(reference.len(), 3, "{reference:?}");
    let pk =
        pk_flutter(&model, Sweep::DynamicPressure { velocity, q_min: 0.0, q_max }, &PkSettings::default()).unwrap();
    let onsets: Vec<f64> =
        pk.divergence.iter().filter(|d| d.direction == Direction::Destabilizing).map(|d| d.q).collect();
    assert_eq!(onsets.len(), 3, "{:?}", pk.divergence);
    for (q, r) in onsets.iter().zip(&reference) {
        // Both are roots of the same determinant (the p-k one at k = 0 from the spline, which
        // passes through the k = 0 table): equal to the refinement's 1e-12 in q, 1e-9 allowed.
        assert!((q / r - 1.0).abs() < 1e-9, "p-k {q} against {r}");
    }
    let untracked: Vec<f64> = pk.untracked.iter().map(|u| u.q).collect();
    assert_eq!(untracked, onsets[1..], "the second and third are on no branch: {:?}", pk.untracked);
    assert!(pk.untracked.iter().all(|u| u.kind == UntrackedKind::Divergence { direction: Direction::Destabilizing }));
}

/// The p-k divergences are the zero crossings of `det(K − q Re Q(0))` and nothing else:
/// two real roots meeting or splitting in the right half plane (one of them a branch's) are
/// no divergence, and a crossing whose refined root has a round-off frequency is not
/// flutter (helper-43: the ASE section's speed sweep to 1000 m/s reported a false onset and
/// end; the Goland wing at 3000 ft/s called its divergence at 814.7 lbf/ft² flutter of mode 2
/// at 1.5e-14 rad/s). The reference is the determinant on each model's `k = 0` table.
#[test]
fn the_pk_divergences_are_the_determinants_zero_crossings() {
    use asero_flutter::pk::{PkSettings, pk_flutter};
    let ase = asero_model::Model::from_ron_str(include_str!("../../../fixtures/typical-section-ase.ron")).unwrap();
    let goland = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let cases = [
        (ase, Sweep::Velocity { density: 1.225, v_min: 50.0, v_max: 1000.0 }),
        (goland, Sweep::DynamicPressure { velocity: 3000.0, q_min: 0.0, q_max: 30000.0 }),
    ];
    for (model, sweep) in cases {
        assert_eq!(model.aero.tables[0].k, 0.0, "the reference needs the k = 0 table");
        let q_max = match sweep {
            Sweep::Velocity { density, v_max, .. } => 0.5 * density * v_max * v_max,
            Sweep::DynamicPressure { q_max, .. } => q_max,
        };
        // The determinant does not depend on the speed without a rigid-body column.
        let reference = criterion_roots(&model, None, 1.0, q_max);
        let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
        let found: Vec<f64> = pk.divergence.iter().map(|d| d.q).collect();
        assert_eq!(found.len(), reference.len(), "{}: p-k {found:?}, determinant {reference:?}", model.name);
        for (q, r) in found.iter().zip(&reference) {
            // Roots of the same determinant (the spline passes through the k = 0 table).
            assert!((q / r - 1.0).abs() < 1e-9, "{}: p-k {q} against {r}", model.name);
        }
        assert!(pk.flutter.iter().all(|f| f.omega > 1e-6), "{}: {:?}", model.name, pk.flutter);
    }
}

/// A tracked divergence is refined on the determinant, not on the branch's root: with the
/// roll given negative damping the roll branch is unstable at the start and its real root
/// returns through zero, where the branch lands on the roll's persistent root at `p = 0`;
/// refined on that jump the "end" sat at the grid's 40,000 Pa (helper-44). Against the
/// criterion with the same damping column.
#[test]
fn a_tracked_divergence_is_refined_on_the_determinant() {
    use asero_flutter::pk::{PkSettings, pk_flutter};
    let mut model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    model.damping.as_mut().expect("the fixture states its damping")[0][0] = -5.0;
    let (velocity, q_max) = (300.0, 1e6);
    let first = criterion_roots(&model, Some(0), velocity, q_max)[0];
    let pk =
        pk_flutter(&model, Sweep::DynamicPressure { velocity, q_min: 0.0, q_max }, &PkSettings::default()).unwrap();
    let end = pk.divergence.iter().find(|d| d.direction == Direction::Stabilizing).expect("the roll root's return");
    // The criterion's damping read at k = 0.02 against the spline's limit at k = 0 (the first
    // test's 0.06 %): 1e-3 bounds it; the grid's step is 1e4 Pa, 27 % of the point.
    assert!((end.q / first - 1.0).abs() < 1e-3, "p-k {} against the criterion's {first}", end.q);
}

/// At density 0.1 to 12,000 m/s the roll's untracked root diverges at 6.06e6 Pa, and the
/// branch of elastic_6 there follows a pair of 0.094 rad/s (k = 1.2e-5) whose damping
/// changes sign 341 Pa later: near `p = 0` the k-dependence of `Q` pairs the diverging root
/// with another near zero. The state space has the divergence alone. That crossing is the
/// divergence seen by a slow branch, not flutter: it is listed in `excluded`
/// (`AtDivergence`), and the divergences are the criterion's zeros along the sweep
/// (helper-44's find: it had been a flutter onset).
#[test]
fn a_slow_pair_at_a_divergence_is_not_flutter() {
    use asero_flutter::pk::{Exclusion, PkSettings, pk_flutter};
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    let (density, v_max) = (0.1, 12000.0);
    let sweep = Sweep::Velocity { density, v_min: 600.0, v_max };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let reference =
        criterion_roots_along(&model, Some(0), |q| (2.0 * q / density).sqrt(), 0.5 * density * v_max * v_max);
    let onsets: Vec<f64> = pk.divergence.iter().map(|d| d.q).collect();
    assert_eq!(onsets.len(), reference.len(), "p-k {:?} against the criterion's {reference:?}", pk.divergence);
    for (q, r) in onsets.iter().zip(&reference) {
        // As in the 30 m/s test: the reference's damping column read at k = 0.02.
        assert!((q / r - 1.0).abs() < 1e-3, "p-k {q} against the criterion's {r}");
    }
    let slow: Vec<_> = pk.flutter.iter().filter(|f| f.omega < 1.0).collect();
    assert!(slow.is_empty(), "no flutter far below every structural frequency: {slow:?}");
    let at: Vec<_> = pk.excluded.iter().filter(|e| matches!(e.reason, Exclusion::AtDivergence { .. })).collect();
    let [e] = at.as_slice() else { panic!("one crossing at the divergence: {:?}", pk.excluded) };
    let last = onsets.last().unwrap();
    // In the divergence's sweep step: 341 Pa in 6.06e6.
    assert!((e.q / last - 1.0).abs() < 1e-3, "{e:?} at the divergence {last}");
    assert_eq!(e.branch, "elastic_6");
}

/// A step the p-k tracking accepted as ambiguous may hold a divergence no branch's crossing
/// shows; the zero-root determinant needs no tracking, so its sign change there is reported
/// (`DivergenceInAmbiguousStep`). Before, these were missing from p-k while the state space
/// had them (helper-44): the 2-DOF section at 100 to q = 30,000 (its divergence at q = 4
/// inside one ambiguous step), the Goland wing at 100 ft/s to 1e8 (the first of three), the
/// fighter wing at 30 m/s to 1e8 Pa (702,000 Pa). The reference: the criterion's zeros on
/// a logarithmic grid, 1 to q_max (the ranges span eight decades).
#[test]
fn a_divergence_inside_an_ambiguous_step_is_reported() {
    use asero_flutter::pk::{PkSettings, UntrackedKind, pk_flutter};
    let section = asero_aero::Samples::typical_section_2dof();
    let goland = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let wing = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    // The tolerances: no rigid-body column, the same determinant as p-k's (1e-9, the
    // refinement's round-off); the wing's roll column read at k = 0.02 (1e-3, the 30 m/s
    // test's bound), for its first root, the one the ambiguous step held.
    // The last field: whether the ambiguous-step report must be what finds one (the
    // Goland wing's first divergence is now a tracked crossing, its first step bracketed
    // inside: either way it must be there).
    let cases = [
        (section, None, 100.0, 3e4_f64, 1e-9, None, true),
        (goland, None, 100.0, 1e8, 1e-9, None, false),
        (wing, Some(0), 30.0, 1e8, 1e-3, Some(1), true),
    ];
    for (model, r, velocity, q_max, tolerance, first, by_ambiguous_step) in cases {
        let grid: Vec<f64> = (0..=4000).map(|i| q_max.powf(f64::from(i) / 4000.0)).collect();
        let mut reference = roots_on(|q| criterion(&model, r, velocity, q), &grid);
        if let Some(n) = first {
            reference.truncate(n);
        }
        let pk =
            pk_flutter(&model, Sweep::DynamicPressure { velocity, q_min: 0.0, q_max }, &PkSettings::default()).unwrap();
        let found: Vec<f64> = pk.divergence.iter().map(|d| d.q).take(reference.len()).collect();
        assert_eq!(found.len(), reference.len(), "{}: p-k {:?}, criterion {reference:?}", model.name, pk.divergence);
        for (q, r) in found.iter().zip(&reference) {
            assert!((q / r - 1.0).abs() < tolerance, "{}: p-k {q} against the criterion's {r}", model.name);
        }
        let inside: Vec<_> =
            pk.untracked.iter().filter(|u| matches!(u.kind, UntrackedKind::DivergenceInAmbiguousStep { .. })).collect();
        assert!(
            !by_ambiguous_step || !inside.is_empty(),
            "{}: found in an ambiguous step: {:?}",
            model.name,
            pk.untracked
        );
        assert_eq!(pk.status, asero_model::Status::Flagged.worst(pk.status), "an ambiguous step flags the run");
        // No flutter at a k above the table, not even at q = 0 where the roots are the
        // in-vacuo ones (helper-45: the Goland wing's mode 2 "onset" at q = 0, k = 2.87).
        let k_max = model.aero.tables.iter().map(|t| t.k).fold(0.0, f64::max);
        assert!(pk.flutter.iter().all(|f| f.k <= k_max), "{}: {:?}", model.name, pk.flutter);
        assert!(!pk.status.is_converged());
    }
}

/// The 2-DOF section's textbook flutter (0.65 rad/s, k = 0.30) beside its divergence, on a
/// model with one more mode at 1000 rad/s that the air does not touch (which puts the p-k
/// in-vacuo floor at 1 rad/s, above the flutter frequency), on a sweep wide enough that
/// the flutter and the divergence share a step: flutter all the same, as without that mode
/// (helper-45: the first form of the at-divergence rule, frequency and step only, threw
/// it away). The k test (0.30 is far above the table's first k > 0) keeps it.
#[test]
fn a_genuine_flutter_beside_a_divergence_stays_flutter() {
    let plain = asero_aero::Samples::typical_section_2dof();
    let mut stiff = plain.clone();
    let n = stiff.n_modes();
    stiff.modes.push("stiff".into());
    for (rows, diagonal) in [(&mut stiff.mass, 1.0), (&mut stiff.stiffness, 1e6)] {
        for r in rows.iter_mut() {
            r.push(0.0);
        }
        let mut last = vec![0.0; n + 1];
        last[n] = diagonal;
        rows.push(last);
    }
    for t in &mut stiff.aero.tables {
        for part in [&mut t.re, &mut t.im] {
            // Q's columns: the modes, then the gusts'.
            for r in part.iter_mut() {
                r.insert(n, 0.0);
            }
            let width = part[0].len();
            part.push(vec![0.0; width]);
        }
    }
    stiff.validate().unwrap();
    // To 1e6 as well: there one step runs from V = 0.01 (k = 103, beyond the table) past
    // the flutter, and a crossing was judged by its step's ends, not its own k = 0.30
    // (helper-46: "its root asks for k = 102.551 above the table").
    for v_max in [1e5, 1e6] {
        check_flutter_kept(&plain, &stiff, v_max);
    }
}

fn check_flutter_kept(plain: &asero_model::Model, stiff: &asero_model::Model, v_max: f64) {
    use asero_flutter::pk::{Exclusion, PkSettings, pk_flutter};
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.01, v_max };
    let onsets = |m: &asero_model::Model| {
        let r = pk_flutter(m, sweep, &PkSettings::default()).unwrap();
        let at = r.excluded.iter().filter(|e| matches!(e.reason, Exclusion::AtDivergence { .. })).count();
        let f: Vec<(String, f64)> = r
            .flutter
            .iter()
            .filter(|f| f.direction == Direction::Destabilizing)
            .map(|f| (f.branch.clone(), f.velocity))
            .collect();
        (f, at)
    };
    let (with, excluded) = onsets(stiff);
    let (without, _) = onsets(plain);
    assert_eq!(excluded, 0, "no crossing at a divergence: {with:?}");
    let alpha = |list: &[(String, f64)]| list.iter().find(|(b, _)| b == "alpha").map(|f| f.1);
    let (a, b) = (alpha(&with).expect("the alpha onset"), alpha(&without).expect("the alpha onset"));
    // The independent reference: the V-g solution of the section on exact Theodorsen
    // aerodynamics, 2.18 (fixtures/reference/hodges_pierce_flutter.csv); the table's
    // interpolation moves it by well under 1 %.
    assert!((b / 2.18 - 1.0).abs() < 1e-2, "{b}");
    // The inert mode changes nothing in the p-k equations of the others: the same point to
    // the refinement's tolerance.
    assert!((a / b - 1.0).abs() < 1e-6, "{a} against {b}");
}

/// Two branches crossing zero the other way in one step where the determinant changes sign
/// once are one root taken by both (one jumped): the Goland wing at 0.01 ft/s to 1e6
/// lbf/ft² listed an onset and an end at the same 7332.43 (helper-45). The count of
/// unstable real roots on either side keeps the onset; the divergences are the criterion's
/// three zeros and no end.
#[test]
fn one_root_taken_by_two_branches_is_one_divergence() {
    use asero_flutter::pk::{Exclusion, PkSettings, pk_flutter};
    let goland = asero_model::Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let (velocity, q_max) = (0.01, 1e6_f64);
    let grid: Vec<f64> = (0..=4000).map(|i| q_max.powf(f64::from(i) / 4000.0)).collect();
    let reference = roots_on(|q| criterion(&goland, None, velocity, q), &grid);
    let pk =
        pk_flutter(&goland, Sweep::DynamicPressure { velocity, q_min: 0.0, q_max }, &PkSettings::default()).unwrap();
    let found: Vec<f64> = pk.divergence.iter().map(|d| d.q).collect();
    assert_eq!(found.len(), reference.len(), "p-k {:?}, criterion {reference:?}", pk.divergence);
    for (q, r) in found.iter().zip(&reference) {
        // The same determinant (no rigid-body column): the refinement's round-off.
        assert!((q / r - 1.0).abs() < 1e-9, "p-k {q} against the criterion's {r}");
    }
    assert!(pk.divergence.iter().all(|d| d.direction == Direction::Destabilizing), "{:?}", pk.divergence);
    assert!(pk.excluded.iter().any(|e| e.reason == Exclusion::OneRootTwoBranches), "{:?}", pk.excluded);
}

/// An undamped structure's roots sit on the axis at q = 0, so a first step whose far end is
/// unstable has no sign change to bracket; its crossing was put at q = 0 (helper-46: the
/// 2-DOF section at 10, q to 1e6, "flutter onset at q = 0"). Points halving toward q = 0
/// find where the root dips below the axis first. The reference: the same sweep to q = 10,
/// whose grid is 1e5 times finer.
#[test]
fn no_flutter_onset_is_put_at_q_zero_for_want_of_a_bracket() {
    use asero_flutter::pk::{PkSettings, pk_flutter};
    let model = asero_aero::Samples::typical_section_2dof();
    let lowest = |q_max: f64| {
        let pk =
            pk_flutter(&model, Sweep::DynamicPressure { velocity: 10.0, q_min: 0.0, q_max }, &PkSettings::default())
                .unwrap();
        assert!(pk.flutter.iter().all(|f| f.q > 0.0), "q_max {q_max}: {:?}", pk.flutter);
        pk.flutter.iter().filter(|f| f.direction == Direction::Destabilizing).map(|f| f.q).fold(f64::INFINITY, f64::min)
    };
    let (wide, fine) = (lowest(1e6), lowest(10.0));
    // Both refined by Brent to the default relative tolerance.
    assert!((wide / fine - 1.0).abs() < 1e-6, "to 1e6: {wide}, to 10: {fine}");
}
