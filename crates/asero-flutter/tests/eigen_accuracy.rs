//! Accuracy of the balanced eigensolver against eigenvalues computed in 50-digit
//! arithmetic (mpmath) from the same doubles: `fixtures/reference/eigen_mpmath.py` made
//! `eigen_reference.txt`.

use asero_flutter::eigen::{Vectors, balance, eigen};
use faer::{Mat, c64};

/// Parses Python's `float.hex()` output.
fn parse_hex(s: &str) -> f64 {
    let (neg, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
    let s = s.strip_prefix("0x").expect("hex float");
    let (mant, exp) = s.split_once('p').expect("exponent");
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let mut m = u64::from_str_radix(int, 16).unwrap() as f64;
    for (i, c) in frac.chars().enumerate() {
        m += c.to_digit(16).unwrap() as f64 * 16f64.powi(-(i as i32 + 1));
    }
    let v = m * 2f64.powi(exp.parse::<i32>().unwrap());
    if neg { -v } else { v }
}

fn cases() -> Vec<(String, Mat<f64>, Vec<c64>)> {
    let text = include_str!("../../../fixtures/reference/eigen_reference.txt");
    let mut lines = text.lines();
    let mut out = Vec::new();
    while let Some(h) = lines.next() {
        let parts: Vec<&str> = h.split_whitespace().collect();
        assert_eq!(parts[0], "matrix");
        let n: usize = parts[2].parse().unwrap();
        let rows: Vec<Vec<f64>> =
            (0..n).map(|_| lines.next().unwrap().split_whitespace().map(parse_hex).collect()).collect();
        let m = Mat::from_fn(n, n, |i, j| rows[i][j]);
        let e: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        assert_eq!(e[0], "eigenvalues");
        let ev = (0..n)
            .map(|_| {
                let v: Vec<f64> = lines.next().unwrap().split_whitespace().map(|x| x.parse().unwrap()).collect();
                c64::new(v[0], v[1])
            })
            .collect();
        out.push((parts[1].to_string(), m, ev));
    }
    out
}

/// Largest error `|λ − λ_ref| / scale(λ_ref)` after pairing each computed value with its
/// nearest reference.
fn worst_error_by(got: &[c64], reference: &[c64], scale: impl Fn(c64) -> f64) -> f64 {
    let mut used = vec![false; reference.len()];
    let mut worst: f64 = 0.0;
    for g in got {
        let (j, _) = reference
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .min_by(|a, b| (a.1 - g).norm().total_cmp(&(b.1 - g).norm()))
            .unwrap();
        used[j] = true;
        worst = worst.max((reference[j] - g).norm() / scale(reference[j]));
    }
    worst
}

fn worst_error(got: &[c64], reference: &[c64]) -> f64 {
    worst_error_by(got, reference, |r| r.norm())
}

#[test]
fn balanced_eigenvalues_match_the_high_precision_reference() {
    for (name, a, reference) in cases() {
        let roots = eigen(&a, Vectors::Right).expect("finite matrix");
        // The eigenvalues-only path uses another solver (nalgebra's Schur form): it must
        // meet the same bound.
        let values_only = eigen(&a, Vectors::None).expect("finite matrix").values;
        let err = worst_error(&roots.values, &reference).max(worst_error(&values_only, &reference));
        let unbalanced = worst_error(&a.eigenvalues().unwrap(), &reference);
        let (b, _) = balance(&a);
        // First-order perturbation theory: a backward-stable solver on the balanced matrix
        // B errs by |Δλᵢ| ≲ κᵢ ‖E‖ with ‖E‖ ≈ n ε ‖B‖_F and κᵢ = ‖wᵢ‖‖vᵢ‖/|wᵢᴴvᵢ| the
        // eigenvalue's condition number (computed here from B's own eigenvectors).
        let rb = eigen(&b, Vectors::Both).expect("finite matrix");
        let (v, w) = (rb.right.unwrap(), rb.left.unwrap());
        let n = a.nrows();
        let mut worst_ratio: f64 = 0.0;
        for i in 0..n {
            let nv = (0..n).map(|k| v[(k, i)].norm_sqr()).sum::<f64>().sqrt();
            let nw = (0..n).map(|k| w[(k, i)].norm_sqr()).sum::<f64>().sqrt();
            let kappa = nv * nw; // wᵢᴴ vᵢ = 1 by normalization
            let lambda = rb.values[i];
            let reference_i =
                reference.iter().min_by(|x, y| (*x - lambda).norm().total_cmp(&(*y - lambda).norm())).unwrap();
            let bound = kappa * n as f64 * f64::EPSILON * b.norm_l2();
            for set in [&roots.values, &values_only] {
                let computed =
                    set.iter().min_by(|x, y| (*x - reference_i).norm().total_cmp(&(*y - reference_i).norm())).unwrap();
                worst_ratio = worst_ratio.max((computed - reference_i).norm() / bound);
            }
        }
        eprintln!(
            "{name}: balanced {err:.2e} relative ({worst_ratio:.3} of the perturbation bound); faer alone {unbalanced:.2e}; residual {:.2e}",
            roots.residual(&a).unwrap()
        );
        assert!(worst_ratio < 1.0, "{name}: an eigenvalue error exceeds its perturbation bound ({worst_ratio})");
        assert!(err < 1e-9, "{name}: relative eigenvalue error {err:e}");
    }
}

#[test]
fn balancing_is_an_exact_similarity() {
    let (_, a, _) = cases().remove(1);
    let (b, d) = balance(&a);
    for i in 0..a.nrows() {
        assert!(d[i].log2().fract() == 0.0, "scalings are powers of two");
        for j in 0..a.ncols() {
            // D⁻¹ A D with powers of two is exact in floating point.
            assert_eq!(b[(i, j)], a[(i, j)] / d[i] * d[j]);
        }
    }
}

#[test]
fn left_and_right_eigenvectors_are_biorthonormal() {
    let (_, a, _) = cases().remove(0);
    let r = eigen(&a, Vectors::Both).expect("finite matrix");
    let (v, w) = (r.right.clone().unwrap(), r.left.clone().unwrap());
    let n = a.nrows();
    let ac = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
    let wa = w.adjoint() * &ac;
    for i in 0..n {
        // wᵢᴴ A = λᵢ wᵢᴴ, relative to ‖A‖‖wᵢ‖
        let wn = (0..n).map(|k| w[(k, i)].norm_sqr()).sum::<f64>().sqrt();
        let res = (0..n).map(|k| (wa[(i, k)] - r.values[i] * w[(k, i)].conj()).norm_sqr()).sum::<f64>().sqrt();
        assert!(res < 1e-12 * a.norm_l2() * wn, "left residual {res:e}");
        let dot: c64 = (0..n).map(|k| w[(k, i)].conj() * v[(k, i)]).sum();
        assert!((dot - 1.0).norm() < 1e-12);
    }
    assert!(r.residual(&a).unwrap() < 1e-13);
}

/// The benchmarks' aeroelastic-like systems (`benches/common`), shared so that the sizes
/// the benches time are the sizes tested here.
#[allow(dead_code)]
#[path = "../benches/common/mod.rs"]
mod common;

/// From 65 to 250 states the eigenvalues alone come from the hand-written elimination +
/// QR path (`eigen::HQR_MAX_N`; aggressive early deflation from 180 states), where no
/// high-precision reference exists: against a second
/// method, faer's dense eigensolver on the same balanced matrix, each eigenvalue agrees
/// within the sum of the two solvers' first-order perturbation bounds `2 κᵢ n ε ‖B‖_F`
/// (both are backward stable; `κᵢ` from faer's left and right eigenvectors). On the
/// benchmarks' synthetic systems of 100, 150, 200 and 250 states (modes of 1 to 3000
/// rad/s).
#[test]
fn eigenvalues_alone_up_to_hqr_max_n_agree_with_the_full_solve() {
    for n in [100, 150, 200, asero_flutter::eigen::HQR_MAX_N] {
        let (_, a) = common::synthetic(n);
        let values = eigen(&a, Vectors::None).expect("finite matrix").values;
        let (b, _) = balance(&a);
        let rb = eigen(&b, Vectors::Both).expect("finite matrix");
        let (v, w) = (rb.right.as_ref().unwrap(), rb.left.as_ref().unwrap());
        let bound_scale = 2.0 * n as f64 * f64::EPSILON * b.norm_l2();
        // κᵢ = ‖wᵢ‖‖vᵢ‖ (wᵢᴴvᵢ = 1), looked up by the reference value it belongs to.
        let kappa: Vec<f64> = (0..n)
            .map(|i| {
                let nv = (0..n).map(|k| v[(k, i)].norm_sqr()).sum::<f64>().sqrt();
                let nw = (0..n).map(|k| w[(k, i)].norm_sqr()).sum::<f64>().sqrt();
                nv * nw
            })
            .collect();
        let worst = worst_error_by(&values, &rb.values, |r| {
            let i = rb.values.iter().position(|&x| x == r).expect("a reference value");
            kappa[i] * bound_scale
        });
        eprintln!("{n} states: the largest difference is {worst:.3} of the bound");
        assert!(worst < 1.0, "{n} states: an eigenvalue differs by more than its bound ({worst})");
    }
}

/// Inverse iteration (`eigenvector`, the tracking's eigenvectors of an ambiguous step's
/// roots) gives the full solve's eigenvectors: on the reference matrices and the benches'
/// synthetic systems of 38 and 100 states, for every eigenvalue the full solve found,
/// the residual `‖A x − λ x‖` is within `1e-12 ‖A‖_F` (a backward-stable pair: a few ulps
/// of `‖A‖`, times `n`), and for each eigenvalue separated from the others by more than
/// `1e-6 ‖A‖_F` the vector is the solver's to `|xᴴ v| ≥ 1 − 1e-8` (first-order error
/// `n ε ‖A‖ / gap`, below `1e-8` at such gaps, squared in the correlation's defect).
#[test]
fn inverse_iteration_gives_the_full_solves_eigenvectors() {
    use asero_flutter::eigen::eigenvector;
    let mut matrices: Vec<(String, Mat<f64>)> = cases().into_iter().map(|(name, a, _)| (name, a)).collect();
    for n in [38, 100] {
        matrices.push((format!("synthetic {n}"), common::synthetic(n).1));
    }
    let mut compared = 0;
    for (name, a) in &matrices {
        let r = eigen(a, Vectors::Right).expect("finite matrix");
        let v = r.right.as_ref().unwrap();
        let n = a.nrows();
        let frobenius = a.norm_l2();
        for (i, &lambda) in r.values.iter().enumerate() {
            let x = eigenvector(a, lambda).unwrap_or_else(|| panic!("{name}: no vector for {lambda}"));
            let residual = (0..n)
                .map(|row| {
                    let ax: c64 = (0..n).map(|c| x[c] * a[(row, c)]).sum();
                    (ax - lambda * x[row]).norm_sqr()
                })
                .sum::<f64>()
                .sqrt();
            assert!(residual <= 1e-12 * frobenius, "{name}, {lambda}: residual {residual:e}");
            let gap = r
                .values
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != i)
                .map(|(_, &z)| (z - lambda).norm())
                .fold(f64::INFINITY, f64::min);
            if gap > 1e-6 * frobenius {
                let dot: c64 = (0..n).map(|k| x[k].conj() * v[(k, i)]).sum();
                assert!(dot.norm() >= 1.0 - 1e-8, "{name}, {lambda}: |xᴴv| = {}", dot.norm());
                compared += 1;
            }
        }
    }
    // Not an empty test: most of the roots are that well separated (86 of the 194).
    let total: usize = matrices.iter().map(|(_, a)| a.nrows()).sum();
    assert!(3 * compared >= total, "only {compared} of {total} vectors compared");
}

/// Where `A − λI` is singular to the last bit (an eigenvalue that is a diagonal entry of
/// a triangular matrix), the shifted iteration still gives the vector; a value that is no
/// eigenvalue, a non-finite one and the empty matrix give none.
#[test]
fn inverse_iteration_at_an_exact_eigenvalue_and_refusals() {
    use asero_flutter::eigen::eigenvector;
    let a = Mat::from_fn(3, 3, |i, j| [[2.0, 1.0, 0.0], [0.0, 3.0, 1.0], [0.0, 0.0, 5.0]][i][j]);
    let x = eigenvector(&a, c64::new(3.0, 0.0)).expect("an eigenvalue");
    // The exact eigenvector of 3: (1, 1, 0)/√2.
    let dot = (x[0] + x[1]).norm() / 2f64.sqrt();
    assert!((dot - 1.0).abs() < 1e-12 && x[2].norm() < 1e-12, "{x:?}");
    assert!(eigenvector(&a, c64::new(4.0, 0.0)).is_none());
    assert!(eigenvector(&a, c64::new(f64::NAN, 0.0)).is_none());
    assert!(eigenvector(&Mat::<f64>::zeros(0, 0), c64::new(1.0, 0.0)).is_none());
}
