//! Small dense linear least squares `min ‖A x − b‖` by column-pivoted Householder QR,
//! with the rank decided from the diagonal of `R` and the residual norm read off `Qᵀ b`
//! (no cancellation: it is the norm of the trailing components).
//!
//! Two implementations of the same algorithm: [`solve`] calls faer (used where a solve
//! is done once per set of roots, and as the reference in the tests), [`Workspace`] is a
//! plain column-major Householder QR on reused buffers for the alternation's many tiny
//! systems (`n_s n_L × n_L` and `n_q n_L × n_L`): for a 44 × 4 system faer's blocked,
//! allocating factorization took 6.5 µs, the workspace takes a fraction of a microsecond,
//! and the alternation does tens of thousands of them inside a root search.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::householder;
use faer::{Conj, Mat, MatRef, Par};

/// A least-squares solution.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
    /// The minimizer (a basic solution when `A` is rank-deficient: the variables that the
    /// pivoting puts last are zero).
    pub x: Vec<f64>,
    /// `‖A x − b‖²`.
    pub residual_sq: f64,
}

/// Relative threshold on `|R_kk| / |R_00|` below which a column counts as dependent:
/// `max(m, n) ε`, LAPACK's default rank tolerance for `xGELSY`-type solvers.
fn rank_tolerance(m: usize, n: usize) -> f64 {
    m.max(n) as f64 * f64::EPSILON
}

/// `Qᵀ b` for a factorization with Householder basis and coefficients.
pub(crate) fn apply_qt(basis: MatRef<'_, f64>, coeff: MatRef<'_, f64>, rhs: &mut Mat<f64>) {
    let mut buf =
        MemBuffer::new(householder::apply_block_householder_sequence_transpose_on_the_left_in_place_scratch::<f64>(
            basis.nrows(),
            coeff.nrows(),
            rhs.ncols(),
        ));
    householder::apply_block_householder_sequence_transpose_on_the_left_in_place_with_conj(
        basis,
        coeff,
        Conj::No,
        rhs.as_mut(),
        Par::Seq,
        MemStack::new(&mut buf),
    );
}

/// Solves `min ‖A x − b‖²` for `A` of size `m × n`, `m ≥ n`.
pub(crate) fn solve(a: MatRef<'_, f64>, b: &[f64]) -> Solution {
    let (m, n) = a.shape();
    assert!(m >= n && b.len() == m, "least squares needs m >= n and b of length m ({m} x {n}, b {})", b.len());
    // faer scales the matrix by its largest column norm: an all-zero matrix (a zero
    // column of D, zero weights) is answered here.
    let zero = (0..n).all(|j| (0..m).all(|i| a[(i, j)] == 0.0));
    if n == 0 || zero {
        return Solution { x: vec![0.0; n], residual_sq: b.iter().map(|v| v * v).sum() };
    }
    let qr = a.col_piv_qr();
    let mut rhs = Mat::<f64>::from_fn(m, 1, |i, _| b[i]);
    apply_qt(qr.Q_basis(), qr.Q_coeff(), &mut rhs);
    let r = qr.R();
    let r00 = r[(0, 0)].abs();
    let tol = rank_tolerance(m, n) * r00;
    let rank = if r00 == 0.0 { 0 } else { (0..n).take_while(|&k| r[(k, k)].abs() > tol).count() };
    let mut y = vec![0.0; n];
    for i in (0..rank).rev() {
        let mut s = rhs[(i, 0)];
        for j in i + 1..rank {
            s -= r[(i, j)] * y[j];
        }
        y[i] = s / r[(i, i)];
    }
    let residual_sq = (rank..m).map(|i| rhs[(i, 0)] * rhs[(i, 0)]).sum();
    let (fwd, _) = qr.P().arrays();
    let mut x = vec![0.0; n];
    for j in 0..n {
        x[fwd[j]] = y[j];
    }
    Solution { x, residual_sq }
}

/// Reused buffers for [`Workspace::solve`]: fill [`Workspace::a`] (column-major, leading
/// dimension `m`) and [`Workspace::b`], then solve.
#[derive(Clone, Debug, Default)]
pub(crate) struct Workspace {
    /// `A`, column-major: `a[j * m + i] = A_ij`.
    pub a: Vec<f64>,
    /// `b`, length `m`.
    pub b: Vec<f64>,
    /// The solution after [`Workspace::solve`].
    pub x: Vec<f64>,
    perm: Vec<usize>,
    rdiag: Vec<f64>,
    y: Vec<f64>,
}

impl Workspace {
    /// Buffers for systems up to `m × n`.
    pub fn new(m: usize, n: usize) -> Workspace {
        Workspace {
            a: vec![0.0; m * n],
            b: vec![0.0; m],
            x: vec![0.0; n],
            perm: vec![0; n],
            rdiag: vec![0.0; n],
            y: vec![0.0; n],
        }
    }

    /// Solves `min ‖A x − b‖²` for the `m × n` system in the buffers (destroying them),
    /// `m ≥ n`; the solution is in [`Workspace::x`], the return value is `‖A x − b‖²`.
    /// Rank-deficient systems get the basic solution (as [`solve`]).
    pub fn solve(&mut self, m: usize, n: usize) -> f64 {
        assert!(
            m >= n && self.a.len() >= m * n && self.b.len() >= m && self.x.len() >= n,
            "workspace too small for {m} x {n}"
        );
        let a = &mut self.a[..m * n];
        let b = &mut self.b[..m];
        let tol2 = rank_tolerance(m, n).powi(2);
        for j in 0..n {
            self.perm[j] = j;
        }
        let mut rank = 0;
        let mut first2 = 0.0;
        for k in 0..n {
            let (mut best, mut best2) = (k, -1.0);
            for j in k..n {
                let s: f64 = a[j * m + k..(j + 1) * m].iter().map(|v| v * v).sum();
                if s > best2 {
                    best2 = s;
                    best = j;
                }
            }
            if k == 0 {
                first2 = best2;
            }
            if best2 <= 0.0 || best2 <= tol2 * first2 {
                break;
            }
            if best != k {
                for i in 0..m {
                    a.swap(k * m + i, best * m + i);
                }
                self.perm.swap(k, best);
            }
            let norm = best2.sqrt();
            let x0 = a[k * m + k];
            let alpha = if x0 >= 0.0 { -norm } else { norm };
            // v = x − α e_0 in place of the column; H = I − 2 v vᵀ / (vᵀ v).
            a[k * m + k] = x0 - alpha;
            let (head, tail) = a.split_at_mut((k + 1) * m);
            let v = &head[k * m + k..(k + 1) * m];
            let vtv: f64 = v.iter().map(|x| x * x).sum();
            for j in k + 1..n {
                let c = &mut tail[(j - k - 1) * m + k..(j - k) * m];
                let f = 2.0 * v.iter().zip(c.iter()).map(|(p, q)| p * q).sum::<f64>() / vtv;
                c.iter_mut().zip(v).for_each(|(q, p)| *q -= f * p);
            }
            let f = 2.0 * v.iter().zip(&b[k..]).map(|(p, q)| p * q).sum::<f64>() / vtv;
            b[k..].iter_mut().zip(v).for_each(|(q, p)| *q -= f * p);
            self.rdiag[k] = alpha;
            rank = k + 1;
        }
        for i in (0..rank).rev() {
            let mut s = b[i];
            for j in i + 1..rank {
                s -= a[j * m + i] * self.y[j];
            }
            self.y[i] = s / self.rdiag[i];
        }
        self.x[..n].iter_mut().for_each(|v| *v = 0.0);
        for j in 0..rank {
            self.x[self.perm[j]] = self.y[j];
        }
        b[rank..].iter().map(|v| v * v).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Solves with the workspace.
    fn solve_ws(a: &Mat<f64>, b: &[f64]) -> Solution {
        let (m, n) = a.shape();
        let mut ws = Workspace::new(m, n);
        for j in 0..n {
            for i in 0..m {
                ws.a[j * m + i] = a[(i, j)];
            }
        }
        ws.b.copy_from_slice(b);
        let r = ws.solve(m, n);
        Solution { x: ws.x[..n].to_vec(), residual_sq: r }
    }

    #[test]
    fn workspace_agrees_with_faer_on_full_rank_and_rank_deficient_systems() {
        // Reference: faer's column-pivoted QR (`solve`). Both are backward stable, the
        // systems are well conditioned (full rank) or exactly deficient: 1e-12.
        let full = Mat::<f64>::from_fn(44, 4, |i, j| ((i * 7 + j * 3) as f64).sin() + if i == j { 2.0 } else { 0.0 });
        let mut deficient = full.clone();
        for i in 0..44 {
            deficient[(i, 3)] = deficient[(i, 0)] - 2.0 * deficient[(i, 1)];
        }
        let mut zero_col = full.clone();
        for i in 0..44 {
            zero_col[(i, 2)] = 0.0;
        }
        let b: Vec<f64> = (0..44).map(|i| (i as f64 * 0.3).cos()).collect();
        for a in [&full, &deficient, &zero_col] {
            let (r, w) = (solve(a.as_ref(), &b), solve_ws(a, &b));
            assert!(
                (r.residual_sq - w.residual_sq).abs() < 1e-12 * (1.0 + r.residual_sq),
                "{} vs {}",
                r.residual_sq,
                w.residual_sq
            );
            // The fitted values agree (the basic solutions may differ where A is deficient).
            let fit = |x: &[f64]| (0..44).map(|i| (0..4).map(|j| a[(i, j)] * x[j]).sum::<f64>()).collect::<Vec<_>>();
            let (fr, fw) = (fit(&r.x), fit(&w.x));
            assert!(fr.iter().zip(&fw).all(|(p, q)| (p - q).abs() < 1e-12), "fitted values differ");
        }
        let z = solve_ws(&Mat::<f64>::zeros(5, 2), &[1.0, 0.0, 0.0, 0.0, 2.0]);
        assert_eq!((z.x, z.residual_sq), (vec![0.0, 0.0], 5.0));
    }

    fn residual(a: &Mat<f64>, x: &[f64], b: &[f64]) -> Vec<f64> {
        (0..a.nrows()).map(|i| (0..a.ncols()).map(|j| a[(i, j)] * x[j]).sum::<f64>() - b[i]).collect()
    }

    #[test]
    fn full_rank_solution_satisfies_the_normal_equations_and_reports_its_residual() {
        let a = Mat::<f64>::from_fn(7, 3, |i, j| ((i * 3 + j * 5) % 7) as f64 - 2.5 + if i == j { 4.0 } else { 0.0 });
        let b: Vec<f64> = (0..7).map(|i| (i as f64).sin()).collect();
        let s = solve(a.as_ref(), &b);
        let r = residual(&a, &s.x, &b);
        // Normal equations Aᵀ r = 0 to round-off (entries of A and b are O(1)).
        for j in 0..3 {
            let g: f64 = (0..7).map(|i| a[(i, j)] * r[i]).sum();
            assert!(g.abs() < 1e-13, "A^T r [{j}] = {g}");
        }
        let rr: f64 = r.iter().map(|v| v * v).sum();
        assert!((rr - s.residual_sq).abs() < 1e-14 * (1.0 + rr));
    }

    #[test]
    fn rank_deficient_columns_get_a_basic_solution_with_the_optimal_residual() {
        // Column 2 = column 0 + column 1: rank 2.
        let a = Mat::<f64>::from_fn(6, 3, |i, j| match j {
            0 => i as f64,
            1 => 1.0,
            _ => i as f64 + 1.0,
        });
        let b = vec![1.0, 0.0, 2.0, 1.0, 3.0, 2.0];
        let s = solve(a.as_ref(), &b);
        assert!(s.x.iter().all(|v| v.is_finite()));
        // Optimal residual: that of the full-rank problem with columns 0 and 1.
        let a2 = Mat::<f64>::from_fn(6, 2, |i, j| a[(i, j)]);
        let s2 = solve(a2.as_ref(), &b);
        assert!((s.residual_sq - s2.residual_sq).abs() < 1e-12);
        let r = residual(&a, &s.x, &b);
        assert!((r.iter().map(|v| v * v).sum::<f64>() - s.residual_sq).abs() < 1e-12);
    }

    #[test]
    fn a_zero_column_gets_zero_and_the_others_their_solution() {
        let a = Mat::<f64>::from_fn(5, 2, |i, j| if j == 0 { 0.0 } else { 1.0 + i as f64 });
        let b: Vec<f64> = (0..5).map(|i| 2.0 * (1.0 + i as f64)).collect();
        let s = solve(a.as_ref(), &b);
        assert_eq!(s.x[0], 0.0);
        // b = 2 a_1 exactly: x_1 = 2 to round-off, zero residual.
        assert!((s.x[1] - 2.0).abs() < 1e-14 && s.residual_sq < 1e-26, "{s:?}");
    }

    #[test]
    fn zero_matrix_gives_zero_and_the_norm_of_b() {
        let a = Mat::<f64>::zeros(4, 2);
        let s = solve(a.as_ref(), &[1.0, 2.0, 0.0, 2.0]);
        assert_eq!(s.x, vec![0.0, 0.0]);
        assert_eq!(s.residual_sq, 9.0);
    }
}
