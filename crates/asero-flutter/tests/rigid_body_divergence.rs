//! The static divergence of a model with a rigid-body mode (the default model: a wing
//! free in roll on a sting) against an independent criterion on the tabulated data.
//!
//! The roll column of `K_s − q Re Q(0)` is zero, so `p = 0` is a root at every `q`, and
//! the divergence is where a second root reaches `p = 0`. Near `p = 0` the roll column of
//! `M p² + B p + K − q Q(p b/V)` is `p (B − q (b/V) Q₁)` to first order, with `Q₁` the
//! aerodynamic damping `Im Q(ik)/k` as `k → 0`; dividing it by `p`, the divergence is the
//! `q` at which `det` of `K_s − q Re Q(0)` with its roll column replaced by
//! `B − q (b/V) Q₁` vanishes. For the state space `Q₁` is the fit's `A₁ + D(−R)⁻¹E`; here
//! it is read off the table at the lowest `k` — the reference needs no fit.

use asero_flutter::{Direction, LocusSettings, Sweep, flutter_search};
use asero_rfa::{ConstraintSet, FitSettings, fit_model};
use asero_statespace::Assembler;

/// `det` of the criterion's matrix at `q` (module docs), the rigid-body column `r`'s
/// damping taken from table 1 (the lowest `k ≠ 0`).
fn criterion(model: &asero_model::Model, r: usize, velocity: f64, q: f64) -> f64 {
    let n = model.n_modes();
    let (steady, low) = (&model.aero.tables[0], &model.aero.tables[1]);
    let b = model.damping_or_zero();
    let c = model.semichord;
    faer::Mat::<f64>::from_fn(n, n, |i, j| {
        if j == r {
            b[i][r] - q * (c / velocity) * low.im[i][r] / low.k
        } else {
            model.stiffness[i][j] - q * steady.re[i][j]
        }
    })
    .determinant()
}

/// The one root of the criterion in `(0, q_max)`: a scan of 400 steps for the sign change,
/// then bisection to round-off.
fn criterion_root(model: &asero_model::Model, r: usize, velocity: f64, q_max: f64) -> f64 {
    let f = |q: f64| criterion(model, r, velocity, q);
    let grid: Vec<f64> = (1..=400).map(|i| q_max * f64::from(i) / 400.0).collect();
    let changes: Vec<(f64, f64)> =
        grid.windows(2).filter(|w| f(w[0]).signum() != f(w[1]).signum()).map(|w| (w[0], w[1])).collect();
    let &[(mut lo, mut hi)] = changes.as_slice() else { panic!("one sign change of the criterion: {changes:?}") };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid).signum() == f(lo).signum() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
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
    assert!(u.re > 0.0, "its root on the unstable side is in the right half plane: {}", u.re);
    assert_eq!(pk.diagnostics.untracked_real_roots, 1);
    assert_eq!(pk.status, asero_model::Status::Flagged, "a root off every branch flags the loci");

    // Started above the divergence, the same root is unstable at the start, off every branch.
    let above = Sweep::DynamicPressure { velocity, q_min: 1.07 * reference, q_max };
    let pk = pk_flutter(&model, above, &PkSettings::default()).unwrap();
    let [u] = pk.untracked.as_slice() else { panic!("one untracked root: {:?}", pk.untracked) };
    assert_eq!(u.kind, UntrackedKind::UnstableAtStart);
    assert!(pk.unstable_at_start.iter().any(|s| s.re == u.re && s.omega == 0.0), "{:?}", pk.unstable_at_start);
    assert!(pk.divergence.is_empty(), "no crossing in the range: {:?}", pk.divergence);
    assert_eq!(pk.status, asero_model::Status::Flagged);
}
