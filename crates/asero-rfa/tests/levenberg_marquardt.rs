//! The default solvers: Levenberg–Marquardt at fixed roots (monotone, stationary) and the
//! gradient root search (a local minimum in the roots; exact data recovered from wrong
//! roots).

mod common;

use asero_rfa::{
    ConstraintSet, FitSettings, GradientSearch, Method, RootOptimization, Roots, Solver, Start, Status, fit,
};
use common::*;
use proptest::prelude::*;

fn fixed(lags: usize) -> FitSettings {
    FitSettings { roots: Roots::Default { lags }, root_optimization: RootOptimization::Off, ..FitSettings::default() }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn accepted_steps_lower_the_cost_and_the_tracked_cost_is_the_true_one(
        seed in any::<u64>(),
        ns in 1usize..5,
        nc in 0usize..3,
        ng in 0usize..2,
        nl in 1usize..5,
        nk in 6usize..11,
        strips in 1usize..6,
        special in any::<bool>(),
    ) {
        let data = strip_data(&mut Rng(seed), ns, nc, ng, strips, &k_list(nk, 1.0));
        let constraints = if special { ConstraintSet::Special { eliminated: vec![ns - 1] } } else { ConstraintSet::Regular };
        for (search, s) in [(false, FitSettings { constraints: constraints.clone(), ..fixed(nl) }),
                  (true, FitSettings { roots: Roots::Default { lags: nl }, constraints: constraints.clone(), ..FitSettings::default() })] {
            let f = fit(&data, &s).unwrap();
            let h = &f.report.cost_history;
            // Only steps that lower the cost are accepted; the cost recomputed at an accepted
            // (renormalized) point may differ from the accepted one by round-off, so a
            // recorded cost may repeat: 1e-14 relative.
            for w in h.windows(2) {
                prop_assert!(w[1] <= w[0] * (1.0 + 1e-14), "cost rose from {} to {}", w[0], w[1]);
            }
            // The cost the solver tracks (residuals summed directly) is the weighted cost
            // of the result evaluated from Q̃: two sums of the same squares, 1e-9.
            let last = *h.last().unwrap();
            prop_assert!((last - f.report.errors.cost).abs() <= 1e-9 * f.report.errors.cost + 1e-14 * h[0],
                "tracked {} vs direct {}", last, f.report.errors.cost);
            // At fixed roots the solver converges. The root search may stop on its
            // iteration limit where the problem is nearly interpolation (as many unknowns
            // as equations, e.g. 4 lags on 6 k), its minimum at the bounds: that is a
            // status, never an error.
            if !search {
                prop_assert!(f.report.status != Status::NotConverged, "{:?}", f.report);
            }
        }
    }
}

#[test]
fn levenberg_marquardt_ends_at_a_stationary_point_of_the_alternation() {
    // At a stationary point of the cost in (D, E) an exact E solve and D solve cannot lower
    // it: one alternation sweep from the result lowers the cost by at most 1e-7 relative
    // (the solver's tolerance is 1e-8 per step; the sweep is an exact block minimization).
    for (seed, lags) in [(7, 3), (11, 4), (2024, 2)] {
        let data = strip_data(&mut Rng(seed), 4, 2, 1, 3, &k_list(10, 1.0));
        let lm = fit(&data, &fixed(lags)).unwrap();
        let sweep = fit(
            &data,
            &FitSettings {
                solver: Solver::Alternation,
                start: Start::Given(lm.approximation.D.clone()),
                max_iterations: 1,
                ..fixed(lags)
            },
        )
        .unwrap();
        let (a, b) = (lm.report.errors.cost, sweep.report.errors.cost);
        assert!(b >= a * (1.0 - 1e-7), "seed {seed}: one sweep lowered {a} to {b}");
    }
}

#[test]
fn the_gradient_search_ends_at_a_local_minimum_in_the_roots() {
    // Perturbing a free root (not at a bound or at the separation) by ±0.5 % in γ and
    // re-solving at fixed roots from the optimum's D cannot lower the cost (1e-9 relative
    // allows the fixed-roots solve's own tolerance).
    for method in [Method::MinimumState, Method::Roger] {
        let data = strip_data(&mut Rng(7), 4, 2, 1, 2, &k_list(10, 1.0));
        let s = FitSettings { method, roots: Roots::Default { lags: 3 }, ..FitSettings::default() };
        let o = fit(&data, &s).unwrap();
        assert_ne!(o.report.status, Status::NotConverged, "{method:?}: {:?}", o.report);
        let free: Vec<usize> = (0..3).filter(|m| !o.report.roots_at_bound.contains(m)).collect();
        assert!(!free.is_empty(), "{method:?}: every root at a bound: {:?}", o.report.roots);
        for &m in &free {
            for f in [0.995, 1.005] {
                let mut g = o.report.roots.clone();
                g[m] *= f;
                let start = match method {
                    Method::MinimumState => Start::Given(o.approximation.D.clone()),
                    Method::Roger => Start::Roger,
                };
                let p = fit(&data, &FitSettings { method, roots: Roots::Given(g), start, ..fixed(3) }).unwrap();
                assert!(
                    p.report.errors.cost >= o.report.errors.cost * (1.0 - 1e-9),
                    "{method:?}: root {m} x {f}: {} < {}",
                    p.report.errors.cost,
                    o.report.errors.cost
                );
            }
        }
    }
}

#[test]
fn exact_minimum_state_data_are_recovered_from_wrong_roots() {
    // Tables of an exact 3-lag minimum-state model; the search starts from ZAERO's roots
    // (0.106, 0.425, 0.956 for k_max = 1), not the true ones (0.08, 0.3, 0.9), and must
    // find the truth: zero error, the true roots. 1e-6 relative on the roots and 1e-8 on
    // the error are far above round-off and far below any other local minimum.
    let mut rng = Rng(5);
    let gamma = [0.08, 0.3, 0.9];
    let k = k_list(11, 1.0);
    let truth = random_ms(&mut rng, 4, 2, 1, &gamma, &ConstraintSet::Regular, &k);
    let data = data_of(&truth, &k);
    // No target error: the search must go to the bottom (round-off), not stop at 1e-5.
    let gs = GradientSearch { target_error: 0.0, ..GradientSearch::default() };
    let s = FitSettings {
        roots: Roots::Default { lags: 3 },
        root_optimization: RootOptimization::Gradient(gs),
        ..FitSettings::default()
    };
    let o = fit(&data, &s).unwrap();
    assert_eq!(o.report.status, Status::Converged, "{:?}", o.report);
    assert!(o.report.errors.normalized_error < 1e-8, "error {:e}", o.report.errors.normalized_error);
    for (g, t) in o.report.roots.iter().zip(gamma) {
        assert!((g / t - 1.0).abs() < 1e-6, "roots {:?}", o.report.roots);
    }
}

#[test]
fn a_root_pushed_against_its_bound_is_reported_at_bound() {
    // One lag with an upper bound of 0.06 k_max, started below it: the optimum lies above
    // the bound (the free search moves it there), so the root ends on the bound and the
    // fit says `at_bound`, not `converged`.
    let data = strip_data(&mut Rng(7), 4, 2, 1, 2, &k_list(10, 1.0));
    let k_max = data.k_max();
    let gs = GradientSearch { bounds: [1e-3, 0.06], ..GradientSearch::default() };
    let s = FitSettings {
        roots: Roots::Given(vec![0.05 * k_max]),
        root_optimization: RootOptimization::Gradient(gs),
        ..FitSettings::default()
    };
    let r = fit(&data, &s).unwrap().report;
    assert_eq!(r.status, Status::AtBound, "roots {:?}", r.roots);
    assert_eq!(r.roots_at_bound, vec![0]);
    assert!((r.roots[0] / (0.06 * k_max) - 1.0).abs() < 1e-12, "root {}", r.roots[0]);
    let free = fit(&data, &FitSettings { root_optimization: RootOptimization::default(), ..s }).unwrap().report;
    assert!(free.roots[0] > 0.06 * k_max && free.roots_at_bound.is_empty(), "roots {:?}", free.roots);
}

#[test]
fn a_recorded_cost_may_repeat_by_round_off_but_never_rises() {
    // The case CI's proptest found: the cost recomputed at an accepted, renormalized point
    // came out an ulp above the accepted one and the next step was accepted against it, so
    // two equal costs were recorded. Round-off, not a rise: 1e-14 relative.
    let data = strip_data(&mut Rng(3911689665085143590), 1, 2, 1, 4, &k_list(6, 1.0));
    let s = FitSettings {
        roots: Roots::Default { lags: 1 },
        constraints: ConstraintSet::Special { eliminated: vec![0] },
        ..FitSettings::default()
    };
    let h = fit(&data, &s).unwrap().report.cost_history;
    assert!(h.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-14)), "{h:?}");
}
