//! Exact recovery: tables generated from a known minimum-state (or Roger) model are
//! refitted with the true roots to round-off, and the coefficients come back.

mod common;

use asero_rfa::{
    Coefficient, ColumnSelection, ConstraintSet, FitSettings, Method, Override, Roots, RowSelection, Start, Status, fit,
};
use common::*;

/// The bound on the refitted relative error. The data are exactly of the form
/// of Eq. (2) and every least squares is solved by orthogonal factorizations, so what is
/// left is round-off amplified by the conditioning of the lag basis (roots a factor ~3
/// apart over 11 k): far below 1e-10.
const EXACT: f64 = 1e-10;

fn check_recovery(constraints: ConstraintSet, start: Start, seed: u64) {
    let mut rng = Rng(seed);
    let (ns, nc, ng) = (4, 2, 1);
    let gamma = [0.08, 0.3, 0.9];
    let k = k_list(11, 1.0);
    let truth = random_ms(&mut rng, ns, nc, ng, &gamma, &constraints, &k);
    let data = data_of(&truth, &k);
    let settings = FitSettings {
        roots: Roots::Given(gamma.to_vec()),
        constraints: constraints.clone(),
        start,
        ..FitSettings::default()
    };
    let f = fit(&data, &settings).unwrap();
    assert_eq!(f.report.status, Status::Converged);
    assert!(f.report.errors.normalized_error < EXACT, "normalized error {:e}", f.report.errors.normalized_error);
    assert!(f.report.errors.max_term_error < EXACT, "max term error {:e}", f.report.errors.max_term_error);
    let a = &f.approximation;
    assert_eq!(a.method, Method::MinimumState);
    assert_eq!(a.aero_states(), 3);
    assert_eq!(a.roots(), gamma.to_vec());
    // The coefficients themselves: with 11 k, {1, ik, k², L_m} are independent on the
    // table, so A0, A1, A2 and every lag matrix D[:,m] E[m,:] are unique. Entries are
    // O(1); 1e-8 allows the conditioning of recovering coefficients from values.
    assert!(max_diff(&a.A0, &truth.A0) < 1e-12, "A0 is Re Q(0) exactly");
    assert!(max_diff(&a.A1, &truth.A1) < 1e-8, "A1 {:e}", max_diff(&a.A1, &truth.A1));
    assert!(max_diff(&a.A2, &truth.A2) < 1e-8, "A2 {:e}", max_diff(&a.A2, &truth.A2));
    for m in 0..gamma.len() {
        let d = max_diff(&lag_matrix(a, m), &lag_matrix(&truth, m));
        assert!(d < 1e-8, "lag matrix {m}: {d:e}");
    }
    // The scaling freedom is fixed: unit rows of E.
    for m in 0..gamma.len() {
        let norm: f64 = a.E[m].iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-14, "row {m} of E has norm {norm}");
    }
    // The approximation evaluates to the truth off the table as well, also off the
    // imaginary axis (the same function: 1e-8 from the coefficient accuracy above).
    for s in [num_complex::Complex64::new(0.1, 0.37), num_complex::Complex64::new(-0.02, 1.4)] {
        let (x, y) = (a.evaluate(s), truth.evaluate(s));
        for i in 0..ns {
            for j in 0..ns + nc + ng {
                assert!((x[i][j] - y[i][j]).norm() < 1e-8 * (1.0 + y[i][j].norm()));
            }
        }
    }
}

#[test]
fn ms_data_are_refitted_exactly_with_regular_constraints() {
    check_recovery(ConstraintSet::Regular, Start::Roger, 1);
}

#[test]
fn ms_data_are_refitted_exactly_with_special_constraints() {
    check_recovery(ConstraintSet::Special { eliminated: vec![2, 3] }, Start::Roger, 2);
}

#[test]
fn ms_data_are_refitted_exactly_with_per_partition_overrides() {
    let set = ConstraintSet::Custom {
        base: Box::new(ConstraintSet::Special { eliminated: vec![3] }),
        overrides: vec![
            Override {
                rows: RowSelection::All,
                columns: ColumnSelection::Gusts,
                a1: Some(Coefficient::Zero),
                a2: None,
            },
            Override {
                rows: RowSelection::Modes(vec![0, 1]),
                columns: ColumnSelection::Controls,
                a1: Some(Coefficient::MatchAt(0.5)),
                a2: Some(Coefficient::MatchAt(0.3)),
            },
            Override {
                rows: RowSelection::Modes(vec![2]),
                columns: ColumnSelection::Columns(vec![0, 4]),
                a1: None,
                a2: Some(Coefficient::Zero),
            },
        ],
    };
    check_recovery(set, Start::Roger, 3);
}

#[test]
fn ms_data_are_refitted_exactly_from_a_perturbed_start() {
    // Start the alternation away from the truth: the alternation itself must converge,
    // not only Roger's start be exact.
    let mut rng = Rng(4);
    let gamma = [0.08, 0.3, 0.9];
    let k = k_list(11, 1.0);
    let truth = random_ms(&mut rng, 4, 2, 1, &gamma, &ConstraintSet::Regular, &k);
    let d0: Vec<Vec<f64>> = truth.D.iter().map(|r| r.iter().map(|v| v + 0.3 * rng.uniform()).collect()).collect();
    check_recovery(ConstraintSet::Regular, Start::Given(d0), 4);
}

#[test]
fn roger_data_are_refitted_exactly_by_roger() {
    // A Roger model: full-rank lag matrices, which MS with 3 states cannot represent.
    let mut rng = Rng(5);
    let (ns, nc, ng) = (3, 1, 1);
    let nq = ns + nc + ng;
    let gamma = [0.1, 0.45];
    let k = k_list(10, 0.8);
    let ms = random_ms(&mut rng, ns, nc, ng, &[0.2], &ConstraintSet::Regular, &k);
    let mut truth = ms.clone();
    truth.method = Method::Roger;
    truth.R = gamma.iter().flat_map(|&g| std::iter::repeat_n(-g, nq)).collect();
    truth.E = (0..2 * nq).map(|r| (0..nq).map(|j| if r % nq == j { 1.0 } else { 0.0 }).collect()).collect();
    truth.D = rng.matrix(ns, 2 * nq);
    let data = data_of(&truth, &k);
    let settings = FitSettings { method: Method::Roger, roots: Roots::Given(gamma.to_vec()), ..FitSettings::default() };
    let f = fit(&data, &settings).unwrap();
    assert_eq!(f.report.status, Status::Converged);
    assert!(f.report.errors.normalized_error < EXACT, "{:e}", f.report.errors.normalized_error);
    let a = &f.approximation;
    assert_eq!(a.aero_states(), 2 * nq);
    assert_eq!(a.R, truth.R);
    assert_eq!(a.E, truth.E);
    // Same 1e-8 as above: coefficients recovered from values.
    assert!(max_diff(&a.D, &truth.D) < 1e-8);
    assert!(max_diff(&a.A1, &truth.A1) < 1e-8 && max_diff(&a.A2, &truth.A2) < 1e-8);
    // And the MS fit with as many states as Roger's lags cannot: the lag matrices have
    // rank > 1 (an independent check that the data are not trivially easy).
    let ms_fit = fit(&data, &FitSettings { roots: Roots::Given(gamma.to_vec()), ..FitSettings::default() }).unwrap();
    assert!(ms_fit.report.errors.normalized_error > 1e3 * EXACT);
}
