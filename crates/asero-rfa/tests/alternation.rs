//! The alternation and the root search: monotone cost, pinned work counters, statuses,
//! and identities of the weighting.

mod common;

use asero_rfa::{
    AeroData, ConstraintSet, ErrorReport, FitLimit, FitSettings, Method, NelderMead, RootOptimization, RootProgress,
    Roots, Solver, Start, Status, TermWeights, Weighting, fit, fit_with_progress,
};
use common::*;
use proptest::prelude::*;

/// The alternation at fixed roots (not the default solver).
fn alternation() -> FitSettings {
    FitSettings { solver: Solver::Alternation, root_optimization: RootOptimization::Off, ..FitSettings::default() }
}

/// The fixed problem of the pinned counters: a 4-mode, 2-control, 1-gust "strip" wing
/// with two strips at 10 k from 0 to 1.
fn fixed_problem() -> AeroData {
    strip_data(&mut Rng(7), 4, 2, 1, 2, &k_list(10, 1.0))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn cost_never_increases_across_alternation_steps(
        seed in any::<u64>(),
        ns in 1usize..5,
        nc in 0usize..3,
        ng in 0usize..2,
        nl in 1usize..5,
        nk in 6usize..11,
        strips in 1usize..6,
        special in any::<bool>(),
        given_start in any::<bool>(),
    ) {
        let mut rng = Rng(seed);
        let data = strip_data(&mut rng, ns, nc, ng, strips, &k_list(nk, 1.0));
        let constraints = if special { ConstraintSet::Special { eliminated: vec![ns - 1] } } else { ConstraintSet::Regular };
        let start = if given_start { Start::Given(rng.matrix(ns, nl)) } else { Start::Roger };
        // A tolerance no sweep meets, so that all 40 sweeps run.
        let s = FitSettings { roots: Roots::Default { lags: nl }, constraints, start, max_iterations: 40, tolerance: 1e-300, ..alternation() };
        let f = fit(&data, &s).unwrap();
        let h = &f.report.cost_history;
        prop_assert!(h.len() >= 2);
        // Every step is an exact least-squares minimum from the previous point; what can
        // go up is round-off in sums of squares of size up to h[0]: 1e-12 h[0].
        for w in h.windows(2) {
            prop_assert!(w[1] <= w[0] + 1e-12 * h[0], "cost rose from {} to {}", w[0], w[1]);
        }
        // The reduced cost the alternation tracks is the true weighted cost of the result
        // (evaluated directly from Q̃): the projection loses nothing.
        let last = *h.last().unwrap();
        prop_assert!((last - f.report.errors.cost).abs() <= 1e-9 * f.report.errors.cost + 1e-12 * h[0],
            "tracked {} vs direct {}", last, f.report.errors.cost);
        prop_assert!(f.report.iterations <= 40);
    }
}

#[test]
fn work_counters_of_a_fixed_problem_are_pinned() {
    // Russell-style work counters: a change of the algorithm (start, line search, stopping
    // rule) shows up here. The values were produced by this implementation; the test
    // fails when they change, which is its purpose.
    let data = fixed_problem();
    let f = fit(&data, &FitSettings { roots: Roots::Default { lags: 3 }, ..alternation() }).unwrap();
    assert_eq!(f.report.status, Status::Converged);
    assert_eq!(f.report.iterations, 161);
    assert_eq!(f.report.total_iterations, 161);
    assert_eq!(f.report.evaluations, 0);
    assert_eq!(f.report.cost_history.len(), 1 + 2 * 161);
    let o = fit(
        &data,
        &FitSettings {
            roots: Roots::Default { lags: 2 },
            root_optimization: RootOptimization::NelderMead(NelderMead::default()),
            ..alternation()
        },
    )
    .unwrap();
    assert_eq!(o.report.status, Status::Converged);
    assert_eq!(o.report.evaluations, 47);
    assert_eq!(o.report.iterations, 6);
}

#[test]
fn a_fit_stopped_by_its_iteration_limit_says_so() {
    let data = fixed_problem();
    let f = fit(&data, &FitSettings { roots: Roots::Default { lags: 3 }, max_iterations: 3, ..alternation() }).unwrap();
    assert_eq!(f.report.status, Status::NotConverged);
    assert_eq!(f.report.limit, Some(FitLimit::MaxIterations));
    assert_eq!(f.report.limit.unwrap().as_str(), "max_iterations");
    assert_eq!(f.report.iterations, 3);
    assert_eq!(f.report.cost_history.len(), 1 + 2 * 3);
    // Still a usable fit: better than where it started.
    assert!(f.report.errors.cost < f.report.cost_history[0]);
    let full = fit(&data, &FitSettings { roots: Roots::Default { lags: 3 }, ..alternation() }).unwrap();
    assert!(full.report.errors.cost <= f.report.errors.cost);
}

#[test]
fn root_search_improves_the_fit_and_keeps_roots_distinct_and_positive() {
    let data = fixed_problem();
    for method in [Method::MinimumState, Method::Roger] {
        let plain = fit(&data, &FitSettings { method, roots: Roots::Default { lags: 3 }, ..alternation() }).unwrap();
        let nm = NelderMead::default();
        let s = FitSettings {
            method,
            roots: Roots::Default { lags: 3 },
            root_optimization: RootOptimization::NelderMead(nm.clone()),
            ..alternation()
        };
        let o = fit(&data, &s).unwrap();
        // The alternation at the final roots converged (the search itself may end on a
        // bound or its evaluation limit).
        assert_ne!(o.report.limit, Some(FitLimit::MaxIterations));
        assert!(o.report.evaluations > 0 && o.report.evaluations <= nm.max_evaluations + 3);
        // The search starts at the plain fit's roots and keeps its best point; a small
        // slack allows the looser inner tolerance of the search (1e-6 relative in cost).
        assert!(
            o.report.errors.cost <= plain.report.errors.cost * (1.0 + 1e-5),
            "{method:?}: {} vs {}",
            o.report.errors.cost,
            plain.report.errors.cost
        );
        let g = &o.report.roots;
        assert_eq!(&o.approximation.roots(), g);
        assert!(g.iter().all(|&x| x > 0.0 && x.is_finite()));
        for w in g.windows(2) {
            assert!(w[1] >= w[0] * (1.0 + nm.min_separation) * (1.0 - 1e-12), "roots {g:?}");
        }
        assert_eq!(o.report.initial_roots, plain.report.roots);
    }
    // An evaluation limit that cannot be met is a status, not an error.
    let short = FitSettings {
        roots: Roots::Default { lags: 3 },
        root_optimization: RootOptimization::NelderMead(NelderMead { max_evaluations: 5, ..NelderMead::default() }),
        ..alternation()
    };
    let r = fit(&data, &short).unwrap().report;
    assert_eq!(r.status, Status::NotConverged);
    assert_eq!(r.limit, Some(FitLimit::MaxEvaluations));
}

#[test]
fn progress_reports_every_root_evaluation_and_changes_nothing() {
    let data = fixed_problem();
    let nm = NelderMead { max_evaluations: 60, ..NelderMead::default() };
    let s = FitSettings {
        roots: Roots::Default { lags: 3 },
        root_optimization: RootOptimization::NelderMead(nm.clone()),
        ..alternation()
    };
    let mut seen: Vec<RootProgress> = Vec::new();
    let with = fit_with_progress(&data, &s, &mut |p| seen.push(p)).unwrap();
    // The callback is an observer: the same fit, bit for bit.
    assert_eq!(with, fit(&data, &s).unwrap());
    // One report per evaluation, counted 1, 2, …, against the limit.
    assert_eq!(seen.len(), with.report.evaluations);
    assert!(seen.iter().enumerate().all(|(i, p)| p.evaluations == i + 1 && p.max_evaluations == nm.max_evaluations));
    // The best error so far never increases, and the final alternation (full tolerance,
    // warm-started at the best point) can only lower it further; 1e-12 relative allows
    // the round-off of the two ways of summing the cost.
    assert!(seen.windows(2).all(|w| w[1].best_error <= w[0].best_error));
    let last = seen.last().unwrap().best_error;
    assert!(
        with.report.errors.normalized_error <= last * (1.0 + 1e-12),
        "{} vs {last}",
        with.report.errors.normalized_error
    );
    // No root search, no reports.
    let mut calls = 0;
    fit_with_progress(&data, &alternation(), &mut |_| calls += 1).unwrap();
    assert_eq!(calls, 0);
}

#[test]
fn a_zero_weight_at_one_k_removes_that_table_from_the_fit() {
    // Identity: corrupting a table that has weight 0 changes nothing.
    let data = fixed_problem();
    let k = data.k().to_vec();
    let l = 4; // not the steady table, not k_max (the constraint table)
    let mut q: Vec<Vec<Vec<num_complex::Complex64>>> = (0..k.len()).map(|t| data.table(t).to_vec()).collect();
    for row in q[l].iter_mut() {
        for v in row.iter_mut() {
            *v = *v * 3.0 + 1.0;
        }
    }
    let corrupted = AeroData::from_complex(4, 2, 1, k.clone(), q).unwrap();
    let mut per_k = vec![1.0; k.len()];
    per_k[l] = 0.0;
    let s = FitSettings {
        roots: Roots::Default { lags: 3 },
        weighting: Weighting { terms: TermWeights::Uniform, per_k: Some(per_k) },
        ..alternation()
    };
    let (a, b) = (fit(&data, &s).unwrap(), fit(&corrupted, &s).unwrap());
    assert_eq!(a.report.iterations, b.report.iterations);
    // The weighted problems are identical; the only difference is the zero-weighted rows
    // entering the projections as exact zeros: 1e-10 of O(1) coefficients.
    assert!(max_diff(&a.approximation.D, &b.approximation.D) < 1e-10);
    assert!(max_diff(&a.approximation.A1, &b.approximation.A1) < 1e-10);
    assert!(a.report.errors.error_per_k[l] < b.report.errors.error_per_k[l]);
}

#[test]
fn the_error_report_of_a_reloaded_fit_is_the_fits_own() {
    let data = fixed_problem();
    let s = FitSettings { roots: Roots::Default { lags: 3 }, ..alternation() };
    let f = fit(&data, &s).unwrap();
    let text = asero_model::parse::to_string(&f.approximation, asero_model::Format::Json);
    let back = asero_model::parse::from_str(&text, asero_model::Format::Json).unwrap();
    let r = ErrorReport::compute(&back, &data, &s.weighting).unwrap();
    assert_eq!(r, f.report.errors);
    // And its parts are consistent: the normalized error is the root of the cost over
    // the weighted data norm, and the worst term is the maximum.
    let worst = r.worst_terms(3);
    assert_eq!(worst.len(), 3);
    assert_eq!(worst[0].error, r.max_term_error);
    assert!(worst[0].error >= worst[1].error && worst[1].error >= worst[2].error);
    assert_eq!(r.aero_states, 3);
}

#[test]
fn root_search_with_a_single_root() {
    // One root: the classic Nelder–Mead coefficients (Gao–Han's shrink factor is 0 at n = 1).
    let data = fixed_problem();
    let plain = fit(&data, &FitSettings { roots: Roots::Default { lags: 1 }, ..alternation() }).unwrap();
    let o = fit(
        &data,
        &FitSettings {
            roots: Roots::Default { lags: 1 },
            root_optimization: RootOptimization::NelderMead(NelderMead::default()),
            ..alternation()
        },
    )
    .unwrap();
    assert_eq!(o.report.status, Status::Converged);
    assert!(o.report.errors.cost <= plain.report.errors.cost * (1.0 + 1e-5));
    // The search moved the root (the default 1.7 k_max / 4 is not optimal here).
    assert!(o.report.roots[0] != plain.report.roots[0] && o.report.errors.cost < plain.report.errors.cost);
}

#[test]
fn a_root_held_at_its_bound_is_reported_at_bound() {
    // One lag started low with an upper bound of 0.06 k_max: the search is stopped by the
    // bound and cannot tell the root from it (within its x_tolerance in ln γ); the fit says
    // so instead of `converged`.
    let data = fixed_problem();
    let k_max = data.k_max();
    let nm = NelderMead { bounds: [1e-3, 0.06], ..NelderMead::default() };
    let s = FitSettings {
        roots: Roots::Given(vec![0.05 * k_max]),
        root_optimization: RootOptimization::NelderMead(nm.clone()),
        ..alternation()
    };
    let r = fit(&data, &s).unwrap().report;
    assert_eq!(r.status, Status::AtBound, "roots {:?}", r.roots);
    assert_eq!(r.roots_at_bound, vec![0]);
    assert!(
        (r.roots[0] / (0.06 * k_max)).ln().abs() <= nm.x_tolerance,
        "root {} vs bound {}",
        r.roots[0],
        0.06 * k_max
    );
    // The same search with the default bounds is free.
    let free = fit(&data, &FitSettings { root_optimization: RootOptimization::NelderMead(NelderMead::default()), ..s })
        .unwrap()
        .report;
    assert!(free.roots_at_bound.is_empty() && free.status != Status::AtBound, "roots {:?}", free.roots);
}
