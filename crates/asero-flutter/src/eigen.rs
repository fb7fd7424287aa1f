//! Roots of `Z ẋ = A x`: the eigenvalues of `Z⁻¹ A`, balanced, with right and left
//! eigenvectors on request and a residual check.
//!
//! **Why balance.** faer 0.24 does not balance before its non-symmetric (Hessenberg–QR)
//! eigensolver. ASE matrices mix frequencies of 1 to 3000 rad/s and states of very
//! different units (lag states, actuator `δ̈`), so their rows and columns differ in norm by
//! many orders of magnitude; measured here, faer alone loses about four digits on an
//! aeroelastic 28-state matrix and all of them on a badly scaled one. We apply LAPACK's
//! `gebal` scaling step (Parlett & Reinsch 1969; LAPACK `dgebal`, job = 'S'): a diagonal
//! similarity `D⁻¹ A D` with powers of two (exact in floating point) that makes each row
//! and column of the off-diagonal part of similar norm. Eigenvalues are unchanged;
//! eigenvectors map back by `D`.
//!
//! **Structure.** For the full-size model `Z = diag(I, M̄_s, I, I, I)`: only the `ξ̇` rows
//! need `M̄_s⁻¹`, so [`state_matrix`] solves with the `n_s × n_s` block alone (the rows
//! where `Z` is an identity row are copied). Reduced models with a general `Z̃` fall back
//! to a full LU solve.
//!
//! **Block triangular form.** For eigenvalues alone the matrix is first split into the
//! strongly connected components of its nonzero pattern (the diagonal blocks of a
//! permutation to block upper triangular form: exact), each balanced and solved alone; an
//! open-loop model's actuators and gust filter are blocks of their own.
//!
//! **Choice of solver (measured, see `benches/README.md`).** After balancing: for
//! eigenvalues alone up to [`HQR_MAX_N`] states, the hand-written reduction to Hessenberg
//! form by Gaussian elimination with pivoting (EISPACK's `elmhes`: half the arithmetic of
//! Householder reflections, which take over where its growth is large) and the
//! double-shift QR without accumulation (module `hqr`, EISPACK's `hqr`; 0.38–0.46× LAPACK's
//! `dgeev` at 26–42 states, 0.41× at 100; from 180 states its shifts come from aggressive
//! early deflation, module `aed`), with an iteration limit and faer as the fallback; faer
//! beyond (its blocked multishift QR wins from about 300 states; its shift counts and
//! deflation windows from 150 states are ours, measured: `values_shift_count`). nalgebra's real
//! Schur form (which accumulates the orthogonal factor; nalgebra 0.35's
//! `complex_eigenvalues` *without* a limit never returns on some matrices, its issue #611)
//! and the Householder reduction stay selectable by [`set_eigenvalue_solver`] for the
//! benchmark. For eigenvectors, faer's dense eigensolver (nalgebra has no non-symmetric
//! eigenvectors).

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use thiserror::Error;

/// Why the roots of a matrix could not be computed. Callers that assemble the matrix from
/// user input (a flight condition, a fit) say which input; this names the entry.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum EigenError {
    /// An entry is NaN or infinite (an overflow upstream: the matrix has no roots to find).
    #[error("the state matrix has a non-finite entry ({value} at row {row}, column {col})")]
    NonFinite {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// A root is beyond the range of `f64` (`|λ| > 1.8e308`: the matrix is finite, its
    /// largest entries near the limit).
    #[error("a root of the {n} x {n} state matrix overflows (|root| > 1.8e308)")]
    Overflow {
        /// The matrix size.
        n: usize,
    },
    /// The eigensolver did not converge (faer's QR iteration limit) on a finite matrix of
    /// this size.
    #[error("the eigensolver did not converge on the {n} x {n} state matrix")]
    NotConverged {
        /// The matrix size.
        n: usize,
    },
}

/// The first non-finite entry of `a`, column by column, as an [`EigenError::NonFinite`].
pub fn check_finite(a: &Mat<f64>) -> Result<(), EigenError> {
    match asero_statespace::linalg::first_non_finite(a) {
        Some((row, col, value)) => Err(EigenError::NonFinite { row, col, value }),
        None => Ok(()),
    }
}

/// Whether to compute eigenvectors (enum, not a boolean: call sites read as data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Vectors {
    /// Eigenvalues only (the cheapest).
    None,
    /// Right eigenvectors `V` (`Z⁻¹A V = V Λ`).
    Right,
    /// Right and left eigenvectors (`Wᴴ Z⁻¹A = Λ Wᴴ`, normalized `wᵢᴴ vᵢ = 1`).
    Both,
}

/// The roots of a system, with eigenvectors on request.
#[derive(Clone, Debug)]
pub struct Roots {
    /// Eigenvalues `λ` (rad/s), in the solver's order.
    pub values: Vec<c64>,
    /// Right eigenvectors as columns (unit 2-norm), when requested.
    pub right: Option<Mat<c64>>,
    /// Left eigenvectors as columns, scaled so that `wᵢᴴ vᵢ = 1`, when requested.
    pub left: Option<Mat<c64>>,
}

impl Roots {
    /// `max_i ‖A vᵢ − λᵢ vᵢ‖ / (‖A‖_F ‖vᵢ‖)` of the right eigenvectors against `a`, the
    /// matrix they were computed from (`Z⁻¹A`); `None` without right eigenvectors. A
    /// backward-stable solver gives a small multiple of machine epsilon.
    ///
    /// Computed on request (it was computed with every eigen-solve with vectors before, and
    /// read by no caller but the tests): the product `A V` is an `n³` product (two real
    /// ones, `A Re V` and `A Im V`), measured at 300 states, as one complex product, at about
    /// a quarter of the solve with vectors (36.8 → 26.6–28.9 ms without it). Also
    /// [`eigenvector`]'s acceptance test, on one vector.
    pub fn residual(&self, a: &Mat<f64>) -> Option<f64> {
        let v = self.right.as_ref()?;
        let n = a.nrows();
        assert!(a.ncols() == n && v.nrows() == n && v.ncols() == self.values.len(), "residual: shapes");
        // `A V` as the real products `A Re V` and `A Im V` (no complex copy of `A`).
        let k = v.ncols();
        let av_re = a * Mat::<f64>::from_fn(n, k, |i, j| v[(i, j)].re);
        let av_im = a * Mat::<f64>::from_fn(n, k, |i, j| v[(i, j)].im);
        let anorm = a.norm_l2().max(f64::MIN_POSITIVE);
        let residual = (0..k)
            .map(|j| {
                let vnorm = (0..n).map(|i| v[(i, j)].norm_sqr()).sum::<f64>().sqrt();
                (0..n)
                    .map(|i| (c64::new(av_re[(i, j)], av_im[(i, j)]) - self.values[j] * v[(i, j)]).norm_sqr())
                    .sum::<f64>()
                    .sqrt()
                    / (anorm * vnorm.max(f64::MIN_POSITIVE))
            })
            .fold(0.0, f64::max);
        Some(residual)
    }
}

/// `Z⁻¹ A`, exploiting `Z` rows that are identity rows.
///
/// An ASE model's `Z` is `diag(I, M̄_s, I, I, I)` (Eqs. 9–10): only the `m` structural
/// rows need a solve, `M̄_s X = A_S`. Up to [`SMALL_SOLVE_MAX_M`] such rows the LU
/// factorization with partial pivoting and the substitutions are done here on row-major
/// copies (no allocation beyond the two copies; measured 12.5 → 9.9 µs for the whole of
/// this function at 38 states), by faer beyond. A singular `M̄_s` gives non-finite
/// entries, which [`eigen`] reports ([`EigenError::NonFinite`]).
pub fn state_matrix(z: &Mat<f64>, a: &Mat<f64>) -> Mat<f64> {
    solved_state_matrix(z, a).into_owned()
}

/// [`state_matrix`], borrowing `a` itself when `Z = I` (a reduced or user-built model
/// with an identity `Z`, the benches' synthetic systems: no copy of `A`).
fn solved_state_matrix<'a>(z: &Mat<f64>, a: &'a Mat<f64>) -> std::borrow::Cow<'a, Mat<f64>> {
    use std::borrow::Cow;
    let n = z.nrows();
    assert!(z.ncols() == n && a.nrows() == n && a.ncols() == n, "state_matrix: shapes");
    // Rows that are not identity rows, found column by column (contiguous in faer).
    let mut other = vec![false; n];
    for j in 0..n {
        for (i, (&x, o)) in z.col(j).iter().zip(other.iter_mut()).enumerate() {
            *o |= x != f64::from(u8::from(i == j));
        }
    }
    let others: Vec<usize> = (0..n).filter(|&i| other[i]).collect();
    if others.is_empty() {
        return Cow::Borrowed(a);
    }
    let coupled = (0..n).filter(|&j| !other[j]).any(|j| others.iter().any(|&i| z[(i, j)] != 0.0));
    if coupled {
        return Cow::Owned(z.partial_piv_lu().solve(a));
    }
    // Z = [I 0; 0 Z_SS] up to a permutation: solve only the S rows.
    let m = others.len();
    let mut out = a.clone();
    if m > SMALL_SOLVE_MAX_M {
        let zss = Mat::from_fn(m, m, |i, j| z[(others[i], others[j])]);
        let rhs = Mat::from_fn(m, n, |i, j| a[(others[i], j)]);
        let x = zss.partial_piv_lu().solve(&rhs);
        for (r, &i) in others.iter().enumerate() {
            for j in 0..n {
                out[(i, j)] = x[(r, j)];
            }
        }
        return Cow::Owned(out);
    }
    let mut lu: Vec<f64> = others.iter().flat_map(|&i| others.iter().map(move |&j| z[(i, j)])).collect();
    let mut x: Vec<f64> = vec![0.0; m * n];
    for j in 0..n {
        let col = a.col(j);
        for (r, &i) in others.iter().enumerate() {
            x[r * n + j] = col[i];
        }
    }
    small_lu_solve(&mut lu, m, &mut x, n);
    for j in 0..n {
        let mut col = out.col_mut(j);
        for (r, &i) in others.iter().enumerate() {
            col[i] = x[r * n + j];
        }
    }
    Cow::Owned(out)
}

/// The largest `M̄_s` (rows) that [`state_matrix`] factors with its own unblocked
/// row-major LU; faer's blocked LU beyond. A bound on the unblocked `O(m³)` arithmetic,
/// not a measured crossover (measured only at 17 rows, the 38-state Goland wing).
pub const SMALL_SOLVE_MAX_M: usize = 64;

/// Solves `L U X = P B` in place: `lu` is the row-major `m × m` matrix (overwritten by its
/// factors), `x` the row-major `m × k` right-hand sides (overwritten by the solution).
/// Gaussian elimination with partial pivoting (row exchanges applied to `x` as they are
/// made), then back substitution; every inner loop runs along a row.
fn small_lu_solve(lu: &mut [f64], m: usize, x: &mut [f64], k: usize) {
    struct Op<'a>(&'a mut [f64], usize, &'a mut [f64], usize);
    impl pulp::WithSimd for Op<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) {
            small_lu_solve_impl(self.0, self.1, self.2, self.3)
        }
    }
    pulp::Arch::new().dispatch(Op(lu, m, x, k))
}

#[inline(always)]
fn small_lu_solve_impl(lu: &mut [f64], m: usize, x: &mut [f64], k: usize) {
    assert!(lu.len() == m * m && x.len() == m * k, "small_lu_solve: shapes");
    for c in 0..m {
        let pivot = (c..m).max_by(|&i, &j| lu[i * m + c].abs().total_cmp(&lu[j * m + c].abs())).unwrap_or(c);
        if pivot != c {
            for j in 0..m {
                lu.swap(pivot * m + j, c * m + j);
            }
            for j in 0..k {
                x.swap(pivot * k + j, c * k + j);
            }
        }
        let d = lu[c * m + c];
        let (top, bottom) = lu.split_at_mut((c + 1) * m);
        let row_c = &top[c * m..];
        let (xtop, xbottom) = x.split_at_mut((c + 1) * k);
        let xrow_c = &xtop[c * k..];
        for (row, xrow) in bottom.chunks_exact_mut(m).zip(xbottom.chunks_exact_mut(k)) {
            let l = row[c] / d;
            if l != 0.0 {
                for (r, u) in row[c + 1..].iter_mut().zip(&row_c[c + 1..]) {
                    *r -= l * u;
                }
                for (r, u) in xrow.iter_mut().zip(xrow_c) {
                    *r -= l * u;
                }
            }
        }
    }
    for c in (0..m).rev() {
        let (top, bottom) = x.split_at_mut((c + 1) * k);
        let xrow = &mut top[c * k..];
        for (r, xr) in (c + 1..m).zip(bottom.chunks_exact(k)) {
            let u = lu[c * m + r];
            if u != 0.0 {
                for (t, v) in xrow.iter_mut().zip(xr) {
                    *t -= u * v;
                }
            }
        }
        let d = lu[c * m + c];
        for t in xrow.iter_mut() {
            *t /= d;
        }
    }
}

/// LAPACK `gebal` scaling (job 'S'): returns the balanced matrix `D⁻¹ A D` and `diag(D)`
/// (powers of two). Rows/columns with zero off-diagonal norm are left alone. The scaling
/// is [`balancing`]'s.
pub fn balance(a: &Mat<f64>) -> (Mat<f64>, Vec<f64>) {
    let d = balancing(a);
    (Mat::from_fn(a.nrows(), a.ncols(), |i, j| scaled_entry(a[(i, j)], d[j], 1.0 / d[i])), d)
}

/// `diag(D)` of LAPACK's `gebal` scaling (job 'S', Parlett & Reinsch's 1-norm sweeps):
/// each index in turn, its column's and its row's off-diagonal 1-norms `c`, `r` of the
/// scaled matrix are brought within a factor of two of each other by a power of two `f`,
/// kept if `c + r` falls below 0.95 of its value; sweeps until none is kept.
///
/// Bounded like LAPACK's (`dgebal` stops scaling where a factor or a norm would leave
/// `[SFMIN, SFMAX]`): a row or column whose norm is not finite is left alone, and the
/// factor of one step stays within `2^±`[`MAX_SCALE_EXPONENT`], so the loop ends on any
/// input, infinities included (it did not before: an overflowing norm doubled for ever).
///
/// The scaled matrix is never formed during the sweeps: `|D⁻¹AD|ᵢⱼ = |aᵢⱼ| dⱼ / dᵢ`
/// exactly (powers of two), and a sum of terms scaled by a common power of two is the
/// scaled sum, so `c = dᵢ Σⱼ |aⱼᵢ| / dⱼ` runs down a column of `a` and `r = (1/dᵢ) Σⱼ
/// |aᵢⱼ| dⱼ` along a row of its row-major copy (a workspace kept by the thread), each in
/// eight interleaved partial sums. Before, each kept step scaled a row and a column of a
/// copy of `a`, and each row sum walked a row of the column-major matrix in one serial
/// chain of additions. Measured interleaved in one process (medians of 60, with the
/// scaled matrix formed): 0.86–1.14 against 0.39–0.53 ms at 300 states (four sweeps, 283
/// kept steps), 1.8–2.5 against 0.81–0.95 ms at 416, 53 against 29 µs at 100
/// (`benches/README.md`). The partial sums add in another order than the serial sums did,
/// so a sum may differ in its last bit and a comparison exactly at a threshold could go
/// the other way; checked against the code before by a temporary assertion over the tests
/// of `asero-flutter`, `asero-cli`, `asero-reduce`, `asero-response` and `cargo xtask
/// validate`, `D` was the same to the bit on every matrix, and so was `D⁻¹AD` except where
/// the code before had flushed entries to zero through an intermediate underflow (the
/// fighter wing at density 1e-300; here they are exact, [`scaled_entry`]).
fn balancing(a: &Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    assert!(a.ncols() == n, "balancing: shapes");
    let mut d = vec![1.0; n];
    let mut dinv = vec![1.0; n];
    with_workspace(&BALANCE_ROWS, n * n, |rows| {
        for j in 0..n {
            for (i, &x) in column(a, j).iter().enumerate() {
                rows[i * n + j] = x;
            }
        }
        balancing_sweeps(a, rows, &mut d, &mut dinv);
    });
    d
}

/// [`balancing`]'s sweeps on `a` and its row-major copy `rows`, under `pulp`'s runtime
/// dispatch (AVX2 where the machine has it: the same arithmetic in the same order).
fn balancing_sweeps(a: &Mat<f64>, rows: &[f64], d: &mut [f64], dinv: &mut [f64]) {
    struct Op<'a>(&'a Mat<f64>, &'a [f64], &'a mut [f64], &'a mut [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) {
            let Op(a, rows, d, dinv) = self;
            sweeps_impl(a, rows, d, dinv)
        }
    }
    pulp::Arch::new().dispatch(Op(a, rows, d, dinv))
}

#[inline(always)]
fn sweeps_impl(a: &Mat<f64>, rows: &[f64], d: &mut [f64], dinv: &mut [f64]) {
    const RADIX: f64 = 2.0;
    let n = a.nrows();
    for _sweep in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let col = column(a, i);
            let row = &rows[i * n..(i + 1) * n];
            let c = d[i] * (abs_scaled_sum(&col[..i], &dinv[..i]) + abs_scaled_sum(&col[i + 1..], &dinv[i + 1..]));
            let r = dinv[i] * (abs_scaled_sum(&row[..i], &d[..i]) + abs_scaled_sum(&row[i + 1..], &d[i + 1..]));
            let s = c + r;
            if c == 0.0 || r == 0.0 || !s.is_finite() {
                continue;
            }
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            let mut steps = 0;
            while cc < rr / RADIX && steps < MAX_SCALE_EXPONENT {
                cc *= RADIX;
                rr /= RADIX;
                f *= RADIX;
                steps += 1;
            }
            while cc >= rr * RADIX && steps > -MAX_SCALE_EXPONENT {
                cc /= RADIX;
                rr *= RADIX;
                f /= RADIX;
                steps -= 1;
            }
            if cc + rr < 0.95 * s && (d[i] * f).is_normal() {
                converged = false;
                d[i] *= f;
                dinv[i] = 1.0 / d[i];
            }
        }
        if converged {
            break;
        }
    }
}

/// `Σⱼ |xⱼ| sⱼ` in eight interleaved partial sums (one serial chain of additions was the
/// balancing's bottleneck).
#[inline(always)]
fn abs_scaled_sum(x: &[f64], s: &[f64]) -> f64 {
    assert!(x.len() == s.len(), "abs_scaled_sum: shapes");
    let (xc, sc) = (x.chunks_exact(8), s.chunks_exact(8));
    let (xr, sr) = (xc.remainder(), sc.remainder());
    let mut acc = [0.0f64; 8];
    for (x, s) in xc.zip(sc) {
        for k in 0..8 {
            acc[k] += x[k].abs() * s[k];
        }
    }
    let tail: f64 = xr.iter().zip(sr).map(|(x, s)| x.abs() * s).sum();
    ((acc[0] + acc[4]) + (acc[2] + acc[6])) + ((acc[1] + acc[5]) + (acc[3] + acc[7])) + tail
}

/// The largest power of two by which one balancing step scales a row (LAPACK's bound is
/// the safe range of `f64`, `2^±1022`; half of it keeps every product of two factors
/// finite).
pub const MAX_SCALE_EXPONENT: i32 = 511;

/// Eigenvalues (and eigenvectors) of a real square matrix `a`, balanced first.
///
/// A non-finite entry is an [`EigenError::NonFinite`] (it comes from an overflow
/// upstream; the caller names the flight condition), faer's non-convergence an
/// [`EigenError::NotConverged`]; neither panics.
pub fn eigen(a: &Mat<f64>, vectors: Vectors) -> Result<Roots, EigenError> {
    let n = a.nrows();
    let anrm = max_abs(a);
    if !anrm.is_finite() {
        check_finite(a)?;
    }
    // LAPACK `dgeev`'s guard: a matrix whose largest entry is outside [SMLNUM, BIGNUM]
    // is scaled into it (by a power of two here, so exactly, but for entries that the
    // scaling takes below the smallest normal number, which are then negligible against
    // the largest), solved, and its eigenvalues scaled back; eigenvectors do not change.
    // Without it the QR iterations overflow on entries near 1e308 (faer 0.24's multishift
    // QR then panics on an out-of-bounds index).
    let exponent = if anrm > 0.0 { anrm.log2().ceil() as i32 } else { 0 };
    let shift = if exponent > SCALE_MAX_EXPONENT {
        SCALE_MAX_EXPONENT - exponent
    } else if anrm > 0.0 && exponent < -SCALE_MAX_EXPONENT {
        -SCALE_MAX_EXPONENT - exponent
    } else {
        0
    };
    if shift == 0 {
        return eigen_in_range(a, vectors);
    }
    let factor = 2f64.powi(shift);
    let mut roots = eigen_in_range(&Mat::from_fn(n, n, |i, j| a[(i, j)] * factor), vectors)?;
    for v in &mut roots.values {
        *v /= factor;
    }
    if roots.values.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(EigenError::Overflow { n });
    }
    Ok(roots)
}

/// The unit right eigenvector of `a` for its eigenvalue `lambda` (as a solve of `a` gave
/// it), by inverse iteration: one complex LU of `a − μI` and two solves from a fixed start
/// vector (LAPACK's `dhsein` does the same on the Hessenberg form), `μ = λ`, or, where
/// that LU is singular to the last bit (an eigenvalue that is an entry of a triangular
/// block, exact), `λ` moved by `2⁻⁴⁰` of `max(|λ|, max |aᵢⱼ|)`. After two solves the
/// eigenvector's share has grown over any other by `(gap / |λ − μ|)²`, where `gap` is the
/// distance to the next eigenvalue: to round-off unless the two nearly coincide, as at a
/// coalescence, where every solver's eigenvectors are ill-determined.
///
/// `None` where the residual `‖a x − λ x‖` ([`Roots::residual`]) exceeds `1e-8 ‖a‖_F` (a backward-stable pair
/// has a few ulps of it; the `2⁻⁴⁰` shift adds `1e-12`): `lambda` no eigenvalue of `a`, or
/// a non-finite result. Each costs `(8/3) n³` flops: at 416 states 4.6 ms, against 60 ms
/// for all `n` vectors by [`eigen`].
pub fn eigenvector(a: &Mat<f64>, lambda: c64) -> Option<Vec<c64>> {
    let n = a.nrows();
    assert_eq!(a.ncols(), n, "eigenvector: a square matrix");
    if n == 0 || !(lambda.re.is_finite() && lambda.im.is_finite()) {
        return None;
    }
    let size = lambda.norm().max(max_abs(a));
    // A fixed start with no special direction: the iteration, and so its result, is the
    // same on every thread and every run.
    let start = Mat::<c64>::from_fn(n, 1, |r, _| {
        let t = r as f64;
        c64::new(1.0 + 0.5 * (t * 0.618_033_988_749_895).fract(), (t * std::f64::consts::SQRT_2).fract() - 0.5)
    });
    let unit = |mut x: Mat<c64>| {
        let norm = x.norm_l2();
        (norm.is_finite() && norm > 0.0).then(|| {
            x *= faer::Scale(c64::new(1.0 / norm, 0.0));
            x
        })
    };
    for shift in [0.0, size * 2f64.powi(-40)] {
        let mu = lambda + c64::new(shift, 0.0);
        let shifted =
            Mat::<c64>::from_fn(n, n, |r, c| c64::new(a[(r, c)], 0.0) - if r == c { mu } else { c64::new(0.0, 0.0) });
        let lu = shifted.partial_piv_lu();
        let Some(x) = unit(lu.solve(&start)).and_then(|x| unit(lu.solve(&x))) else { continue };
        let pair = Roots { values: vec![lambda], right: Some(x), left: None };
        let residual = pair.residual(a).expect("a vector");
        return (residual <= 1e-8).then(|| pair.right.expect("a vector").col(0).iter().copied().collect());
    }
    None
}

/// Column `j` of `a` as a slice (faer's columns are contiguous; its column iterator is
/// not a slice's, and slower).
fn column(a: &Mat<f64>, j: usize) -> &[f64] {
    a.col(j).try_as_col_major().expect("faer's columns are contiguous").as_slice()
}

/// The largest `|aᵢⱼ|`, or NaN if an entry is not finite (`x · 0` is NaN exactly for an
/// infinite or NaN `x`): one pass in four interleaved lanes, where the finite check and
/// the maximum were two serial passes (0.10–0.12 against 0.07–0.08 ms at 300 states).
fn max_abs(a: &Mat<f64>) -> f64 {
    let (mut big, mut poison) = ([0.0f64; 4], [0.0f64; 4]);
    for j in 0..a.ncols() {
        let chunks = column(a, j).chunks_exact(4);
        let tail = chunks.remainder();
        for x in chunks {
            for k in 0..4 {
                big[k] = big[k].max(x[k].abs());
                poison[k] += x[k] * 0.0;
            }
        }
        for &x in tail {
            big[0] = big[0].max(x.abs());
            poison[0] += x * 0.0;
        }
    }
    if poison.iter().any(|p| p.is_nan()) {
        return f64::NAN;
    }
    big.iter().fold(0.0, |m, &x| m.max(x))
}

/// The binary exponent beyond which [`eigen`] scales the matrix (LAPACK's `BIGNUM =
/// ε / √SAFMIN` ≈ 2^459; the same bound below, `SMLNUM` ≈ 2^−459).
const SCALE_MAX_EXPONENT: i32 = 459;

/// [`eigen`] on a finite matrix whose largest entry is within `2^±459`.
fn eigen_in_range(a: &Mat<f64>, vectors: Vectors) -> Result<Roots, EigenError> {
    let n = a.nrows();
    if vectors == Vectors::None {
        return Ok(Roots { values: block_triangular_eigenvalues(a)?, right: None, left: None });
    }
    let d = balancing(a);
    let (values, u) = with_balanced(a, &d, |b| faer_evd(b, true))?;
    let u = u.expect("eigenvectors were asked for");
    // Back-transform v = D u and normalize.
    let mut v = Mat::<c64>::from_fn(n, n, |i, j| u[(i, j)] * d[i]);
    for j in 0..n {
        let norm = (0..n).map(|i| v[(i, j)].norm_sqr()).sum::<f64>().sqrt();
        for i in 0..n {
            v[(i, j)] /= norm;
        }
    }
    let left = (vectors == Vectors::Both).then(|| {
        // Rows of V⁻¹ are the left eigenvectors with wᵢᴴ vᵢ = 1 (non-defective case).
        let vinv = v.partial_piv_lu().solve(Mat::<c64>::identity(n, n));
        Mat::<c64>::from_fn(n, n, |i, j| vinv[(j, i)].conj())
    });
    Ok(Roots { values, right: Some(v), left })
}

/// Eigenvalues of `a` through its block upper triangular form: the strongly connected
/// components of the graph of its nonzero entries (Tarjan 1972) are the diagonal blocks of
/// a symmetric permutation of `a` to block triangular form, so the eigenvalues of `a` are
/// exactly those of the blocks (permutations are exact in floating point). Each block is
/// balanced and solved alone: a 1×1 block is its entry, a 2×2 block by
/// [`block_eigenvalues`]. In an open-loop ASE model the actuators and the gust filter are
/// driven by nothing inside the system, so they form their own blocks and only the
/// structure with its lag states is solved as one (the default model's 42 states: one
/// block of 28, four actuators of 3 and a gust filter of 2; `benches/README.md`).
fn block_triangular_eigenvalues(a: &Mat<f64>) -> Result<Vec<c64>, EigenError> {
    let n = a.nrows();
    let blocks = strongly_connected_components(a);
    if blocks.len() == 1 {
        return balanced_eigenvalues(a, &balancing(a));
    }
    let mut values = Vec::with_capacity(n);
    for block in blocks {
        match block.len() {
            1 => values.push(c64::new(a[(block[0], block[0])], 0.0)),
            2 => {
                let (i, j) = (block[0], block[1]);
                values.extend(block_eigenvalues(a[(i, i)], a[(i, j)], a[(j, i)], a[(j, j)]));
            }
            m => {
                let sub = Mat::from_fn(m, m, |r, c| a[(block[r], block[c])]);
                values.extend(balanced_eigenvalues(&sub, &balancing(&sub))?);
            }
        }
    }
    Ok(values)
}

/// The strongly connected components of the directed graph with an edge `i → j` for each
/// nonzero `a[(i, j)]`, `i ≠ j` (Tarjan's algorithm, iterative so that no size can overflow
/// the stack), each component's indices sorted.
fn strongly_connected_components(a: &Mat<f64>) -> Vec<Vec<usize>> {
    let n = a.nrows();
    const UNSEEN: usize = usize::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0usize; n];
    let mut on_stack = vec![false; n];
    let mut stack: Vec<usize> = Vec::with_capacity(n);
    // The depth-first path: (vertex, next column to look at).
    let mut path: Vec<(usize, usize)> = Vec::with_capacity(n);
    let mut next_index = 0;
    let mut out = Vec::new();
    for root in 0..n {
        if index[root] != UNSEEN {
            continue;
        }
        path.push((root, 0));
        index[root] = next_index;
        low[root] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root] = true;
        while let Some(&mut (v, ref mut j)) = path.last_mut() {
            // The next successor of v not yet looked at.
            let mut descended = false;
            while *j < n {
                let w = *j;
                *j += 1;
                if w == v || a[(v, w)] == 0.0 {
                    continue;
                }
                if index[w] == UNSEEN {
                    index[w] = next_index;
                    low[w] = next_index;
                    next_index += 1;
                    stack.push(w);
                    on_stack[w] = true;
                    path.push((w, 0));
                    descended = true;
                    break;
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
            }
            if descended {
                continue;
            }
            // v is finished.
            path.pop();
            if let Some(&(parent, _)) = path.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut component = Vec::new();
                loop {
                    let w = stack.pop().expect("v is on the stack");
                    on_stack[w] = false;
                    component.push(w);
                    if w == v {
                        break;
                    }
                }
                component.sort_unstable();
                out.push(component);
            }
        }
    }
    out
}

/// The largest `n` whose eigenvalues-only solve goes to the hand-written QR iteration of
/// module `hqr` (faer beyond). Measured on the benches' synthetic aeroelastic matrices,
/// balancing included on both sides: `benches/solvers.rs`, 0.31 against faer's 0.72 ms at
/// 60 states, 1.05 against 1.80 ms at 100; interleaved in one process (medians of 15),
/// 5.7–6.2 against 6.6–7.0 ms at 200, 10.4–11.2 against 12.7–13.3 ms at 250 (aggressive
/// early deflation from 180 states, module `aed`), but 16.7–16.9 against 16.6–16.8 ms at
/// 300, 25.6–26.3 against 23.5 at 350 and 40–42 against 33–34 at 416, where faer's blocked
/// multishift sweeps (accumulated transformations applied by matrix products) overtake our
/// double steps.
pub const HQR_MAX_N: usize = 250;

/// Eigenvalues of `D⁻¹ a D`, `d` the diagonal of [`balancing`]'s `D` (the scaled matrix is
/// formed where each solver wants it: row-major in the QR's workspace, column-major in a
/// workspace of the thread for faer's): the hand-written QR iteration up to
/// [`HQR_MAX_N`] states (module `hqr`, with an iteration limit; faer when it does not
/// converge within the limit), faer beyond.
///
/// With [`SmallSolver::NalgebraSchur`] (benchmarks) the eigenvalues are read off
/// nalgebra's quasi-triangular factor `T` here rather than by its
/// `Schur::complex_eigenvalues`, which returns `NaN` imaginary parts for a 2×2 block whose
/// discriminant rounds to a tiny negative number (met on the typical section with an
/// actuator: a pair of nearly equal real roots).
fn balanced_eigenvalues(a: &Mat<f64>, d: &[f64]) -> Result<Vec<c64>, EigenError> {
    let n = a.nrows();
    let faer_values = || with_balanced(a, d, |b| faer_evd(b, false)).map(|(values, _)| values);
    if n > HQR_MAX_N {
        return faer_values();
    }
    match eigenvalue_solver() {
        solver @ (SmallSolver::Hqr | SmallSolver::HouseholderHqr) => {
            if let Some(values) = hqr_eigenvalues(a, d, solver == SmallSolver::Hqr) {
                return Ok(values);
            }
            return faer_values();
        }
        SmallSolver::NalgebraSchur => {}
    }
    let m = nalgebra::DMatrix::from_fn(n, n, |i, j| scaled_entry(a[(i, j)], d[j], 1.0 / d[i]));
    // 30 QR sweeps per eigenvalue is LAPACK's `dhseqr` budget (ITMAX = 30 · max(10, n)).
    let Some(schur) = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 30 * n.max(10)) else {
        return faer_values();
    };
    let (_, t) = schur.unpack();
    let mut values = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            values.extend(block_eigenvalues(t[(i, i)], t[(i, i + 1)], t[(i + 1, i)], t[(i + 1, i + 1)]));
            i += 2;
        } else {
            values.push(c64::new(t[(i, i)], 0.0));
            i += 1;
        }
    }
    Ok(values)
}

/// faer's multishift QR with its shift count and deflation window at 150 states and more
/// set by measurement rather than by faer's table (which follows LAPACK's `iparmq`: 32
/// shifts from 150 to 590 states, 64 beyond). On the benches' synthetic aeroelastic
/// matrices, balanced, sequential, interleaved medians of 15 to 40 (2026-12-25, the Zen 5
/// 2-vCPU machine; `benches/README.md`), eigenvalues alone: 12 shifts with a window of 16
/// took 5.90 against 7.40 ms at 250 states, 7.90 against 9.61 at 300; 16 with 20 16.6
/// against 18.9 ms at 416 (and, unbalanced, 24 with 28 44.7 against 69.1 ms at 600, 32 with
/// 36 87.0 against 117 at 800). With eigenvectors (more of the work in matrix products, which more shifts
/// feed better): 16 with 20 3.19 against 3.40 ms at 150, 5.25 against 5.85 at 200, 12.3
/// against 13.0 at 300; 24 with 28 26.3 against 27.5 ms at 416 (16 with 20: 28.2). So
/// `n/25` shifts for eigenvalues, `n/17` with vectors, even, within 12 (16) to 32, and a
/// window four wider; faer's own below 150 states (the same bits there) and from 1000 (not
/// measured).
extern "C" fn values_shift_count(n: usize, nh: usize) -> usize {
    measured_shifts(n, 25, 12).unwrap_or_else(|| (faer_schur_defaults().recommended_shift_count)(n, nh))
}

/// The deflation window that goes with [`values_shift_count`].
extern "C" fn values_deflation_window(n: usize, nh: usize) -> usize {
    measured_shifts(n, 25, 12).map_or_else(|| (faer_schur_defaults().recommended_deflation_window)(n, nh), |s| s + 4)
}

/// The shift count with eigenvectors ([`values_shift_count`]).
extern "C" fn vectors_shift_count(n: usize, nh: usize) -> usize {
    measured_shifts(n, 17, 16).unwrap_or_else(|| (faer_schur_defaults().recommended_shift_count)(n, nh))
}

/// The deflation window that goes with [`vectors_shift_count`].
extern "C" fn vectors_deflation_window(n: usize, nh: usize) -> usize {
    measured_shifts(n, 17, 16).map_or_else(|| (faer_schur_defaults().recommended_deflation_window)(n, nh), |s| s + 4)
}

/// `n / per_shift` shifts, even, within `least` to 32, where they were measured (150 to
/// 999 states); `None` elsewhere (faer's own).
fn measured_shifts(n: usize, per_shift: usize, least: usize) -> Option<usize> {
    (150..1000).contains(&n).then(|| (n / per_shift / 2 * 2).clamp(least, 32))
}

fn faer_schur_defaults() -> faer::linalg::evd::SchurParams {
    <faer::linalg::evd::SchurParams as faer::Auto<f64>>::auto()
}

/// faer's dense eigen-solve of `b` (already balanced), sequential, with the shift counts
/// and deflation windows of [`values_shift_count`] and [`vectors_shift_count`]: the eigenvalues and, with `vectors`, the right eigenvectors
/// (a complex pair's from its real and imaginary columns, as faer's `Mat::eigen` forms
/// them; normalized by the caller).
fn faer_evd(b: faer::MatRef<'_, f64>, vectors: bool) -> Result<(Vec<c64>, Option<Mat<c64>>), EigenError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, EvdParams};
    let n = b.nrows();
    let mut params = <EvdParams as faer::Auto<f64>>::auto();
    if vectors {
        params.schur.recommended_shift_count = vectors_shift_count;
        params.schur.recommended_deflation_window = vectors_deflation_window;
    } else {
        params.schur.recommended_shift_count = values_shift_count;
        params.schur.recommended_deflation_window = values_deflation_window;
    }
    let params = faer::Spec::new(params);
    let want = if vectors { ComputeEigenvectors::Yes } else { ComputeEigenvectors::No };
    let par = faer::Par::Seq;
    let req = evd::evd_scratch::<f64>(n, ComputeEigenvectors::No, want, par, params);
    let mut s_re = faer::diag::Diag::<f64>::zeros(n);
    let mut s_im = faer::diag::Diag::<f64>::zeros(n);
    let mut u_real = vectors.then(|| Mat::<f64>::zeros(n, n));
    let u_out = u_real.as_mut().map(|u| u.as_mut());
    let solve = |stack: &mut MemStack| evd::evd_real(b, s_re.as_mut(), s_im.as_mut(), None, u_out, par, stack, params);
    // The workspace is reused on each thread: a fresh one of several MB is new memory to the
    // kernel at every solve (page faults, 3 % of a 416-state search). Beyond 64 MB, or if the
    // thread's workspace is in use, a fresh one.
    let need = req.unaligned_bytes_required();
    let solved = EVD_SCRATCH.with(|w| match w.try_borrow_mut() {
        Ok(mut w) if need <= 64 << 20 => {
            if w.len() < need {
                w.resize(need, std::mem::MaybeUninit::uninit());
            }
            solve(MemStack::new(&mut w[..need]))
        }
        _ => solve(MemStack::new(&mut MemBuffer::new(req))),
    });
    solved.map_err(|_| EigenError::NotConverged { n })?;
    // With vectors, a complex pair is its first eigenvalue and its conjugate, with the
    // real and imaginary parts of the first eigenvector in two columns (as faer's
    // `Mat::eigen` reads them; its `Mat::eigenvalues` reads the pair as stored).
    let (s_re, s_im) = (s_re.column_vector(), s_im.column_vector());
    let mut values: Vec<c64> = (0..n).map(|j| c64::new(s_re[j], s_im[j])).collect();
    let mut u = vectors.then(|| Mat::<c64>::zeros(n, n));
    let mut j = 0;
    while j < n {
        let pair = s_im[j] != 0.0 && j + 1 < n;
        if pair && vectors {
            values[j + 1] = values[j].conj();
        }
        if let (Some(u), Some(ur)) = (u.as_mut(), u_real.as_ref()) {
            for i in 0..n {
                if pair {
                    u[(i, j)] = c64::new(ur[(i, j)], ur[(i, j + 1)]);
                    u[(i, j + 1)] = c64::new(ur[(i, j)], -ur[(i, j + 1)]);
                } else {
                    u[(i, j)] = c64::new(ur[(i, j)], 0.0);
                }
            }
        }
        j += if pair { 2 } else { 1 };
    }
    Ok((values, u))
}

/// `f(D⁻¹ a D)`, `d` the diagonal of `D` (powers of two: [`scaled_entry`]), the scaled
/// matrix formed in a workspace of the thread ([`with_workspace`]).
fn with_balanced<R>(a: &Mat<f64>, d: &[f64], f: impl FnOnce(faer::MatRef<'_, f64>) -> R) -> R {
    let n = a.nrows();
    assert!(a.ncols() == n && d.len() == n, "with_balanced: shapes");
    let dinv: Vec<f64> = d.iter().map(|d| 1.0 / d).collect();
    with_workspace(&BALANCED, n * n, |b| {
        for (j, bj) in b.chunks_exact_mut(n.max(1)).enumerate().take(n) {
            for ((x, &aij), &di) in bj.iter_mut().zip(column(a, j)).zip(&dinv) {
                *x = scaled_entry(aij, d[j], di);
            }
        }
        f(faer::MatRef::from_column_major_slice(b, n, n))
    })
}

/// `x dⱼ / dᵢ` for powers of two `dⱼ` and `dᵢ = 1 / dinv_i`: one multiplication by the
/// factor `dⱼ / dᵢ`, exact where the factor is a normal number (the result is then the
/// correctly rounded `x dⱼ / dᵢ`); two, in the order that keeps the intermediate within
/// range, where the factor itself is not.
#[inline(always)]
fn scaled_entry(x: f64, dj: f64, dinv_i: f64) -> f64 {
    let factor = dj * dinv_i;
    if factor.is_normal() {
        return x * factor;
    }
    let t = x * dj;
    if t.is_normal() { t * dinv_i } else { x * dinv_i * dj }
}

/// `f` on a workspace of `len` entries (contents unspecified) kept by the thread in
/// `cell`: a fresh large buffer at every solve is new memory to the kernel, whose page
/// faults cost about as much as filling it. A fresh one where the kept one is in use, or
/// for more than 64 MB (not kept).
fn with_workspace<R>(
    cell: &'static std::thread::LocalKey<std::cell::RefCell<Vec<f64>>>,
    len: usize,
    f: impl FnOnce(&mut [f64]) -> R,
) -> R {
    cell.with(|w| match w.try_borrow_mut() {
        Ok(mut w) if len <= (64 << 20) / 8 => {
            if w.len() < len {
                w.resize(len, 0.0);
            }
            f(&mut w[..len])
        }
        _ => f(&mut vec![0.0; len]),
    })
}

/// The eigenvalues-only solver of small matrices (up to [`HQR_MAX_N`] states).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SmallSolver {
    /// Gaussian elimination with pivoting to Hessenberg form (Householder where its growth
    /// is large) and the double-shift QR iteration without accumulation (module `hqr`), on
    /// a per-thread workspace: the default.
    Hqr,
    /// The same with Householder reflections always (the default before the elimination
    /// reduction, kept for the benchmark that compares them).
    HouseholderHqr,
    /// nalgebra's real Schur form (accumulates the orthogonal factor): the choice before
    /// issue #17, kept for the benchmark that compares them.
    NalgebraSchur,
}

/// The per-thread buffers of [`hqr_eigenvalues`]: the Hessenberg matrix (row-major), the
/// Householder vector with its product row (or the blocked elimination's panel), the real
/// and imaginary parts, and the
/// workspace of the aggressive early deflation (module `aed`).
type HqrWork = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);

thread_local! {
    /// The workspace of faer's eigen-solve ([`faer_evd`]), reused between calls on a thread.
    static EVD_SCRATCH: std::cell::RefCell<Vec<std::mem::MaybeUninit<u8>>> = const { std::cell::RefCell::new(Vec::new()) };
    /// [`balancing`]'s row-major copy of the matrix.
    static BALANCE_ROWS: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
    /// [`with_balanced`]'s scaled matrix.
    static BALANCED: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
    static SOLVER: std::cell::Cell<SmallSolver> = const { std::cell::Cell::new(SmallSolver::Hqr) };
    /// The Hessenberg matrix and the eigenvalue buffers, reused between calls on a thread
    /// (a locus solves thousands of same-sized problems).
    static WORK: std::cell::RefCell<HqrWork> =
        const { std::cell::RefCell::new((Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new())) };
}

/// Chooses the small-matrix eigenvalue solver of this thread (benchmarks only: both give
/// the eigenvalues to round-off).
pub fn set_eigenvalue_solver(solver: SmallSolver) {
    SOLVER.with(|s| s.set(solver));
}

fn eigenvalue_solver() -> SmallSolver {
    SOLVER.with(|s| s.get())
}

/// Eigenvalues of `D⁻¹ a D` (`d`: the diagonal of `D`) by module `hqr`; `None` when the QR iteration does not
/// converge (the caller falls back to faer). With `elimination`, the Hessenberg form is
/// made by Gaussian elimination (by panels from
/// [`crate::hqr::BLOCKED_ELIMINATION_MIN_N`] rows), and made again by Householder reflections when the
/// elimination's growth exceeds [`crate::hqr::MAX_ELIMINATION_GROWTH`].
fn hqr_eigenvalues(a: &Mat<f64>, d: &[f64], elimination: bool) -> Option<Vec<c64>> {
    let n = a.nrows();
    WORK.with(|w| {
        let (h, v, wr, wi, work) = &mut *w.borrow_mut();
        h.resize(n * n, 0.0);
        v.resize(2 * n, 0.0);
        wr.resize(n, 0.0);
        wi.resize(n, 0.0);
        // The scaled matrix, row-major ([`scaled_entry`]).
        let dinv: Vec<f64> = d.iter().map(|d| 1.0 / d).collect();
        let copy = |h: &mut [f64]| {
            for j in 0..n {
                for (i, (&x, &di)) in column(a, j).iter().zip(&dinv).enumerate() {
                    h[i * n + j] = scaled_entry(x, d[j], di);
                }
            }
        };
        copy(h);
        let growth = match elimination {
            true if n >= crate::hqr::BLOCKED_ELIMINATION_MIN_N => crate::hqr::blocked_elimination_hessenberg(h, n, v),
            true => crate::hqr::elimination_hessenberg(h, n, v),
            false => f64::INFINITY,
        };
        if growth > crate::hqr::MAX_ELIMINATION_GROWTH {
            if elimination {
                copy(h);
            }
            crate::hqr::hessenberg(h, n, v);
        }
        let converged = if n >= crate::aed::AED_MIN_N {
            crate::aed::multishift_qr(h, n, wr, wi, work)
        } else {
            crate::hqr::hqr(h, n, wr, wi)
        };
        converged.then(|| (0..n).map(|i| c64::new(wr[i], wi[i])).collect())
    })
}

/// The eigenvalues of `[a b; c d]`: `m ± √(p² + bc)` with `m = (a+d)/2`, `p = (a−d)/2`;
/// a real pair is formed as `m + s`, then `(ad − bc)/(m + s)` to avoid cancellation.
fn block_eigenvalues(a: f64, b: f64, c: f64, d: f64) -> [c64; 2] {
    let m = 0.5 * (a + d);
    let p = 0.5 * (a - d);
    let disc = p * p + b * c;
    if disc < 0.0 {
        let w = (-disc).sqrt();
        [c64::new(m, w), c64::new(m, -w)]
    } else {
        let s = disc.sqrt();
        let big = if m >= 0.0 { m + s } else { m - s };
        let small = if big != 0.0 { (a * d - b * c) / big } else { 0.0 };
        [c64::new(big, 0.0), c64::new(small, 0.0)]
    }
}

/// The roots of `Z ẋ = A x` (where `Z = I`, of `A` itself: no copy, 0.47–0.57 ms at 300
/// states before).
pub fn system_roots(z: &Mat<f64>, a: &Mat<f64>, vectors: Vectors) -> Result<Roots, EigenError> {
    eigen(&solved_state_matrix(z, a), vectors)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measured shift counts (`values_shift_count`): those of the bench README's table
    /// at its sizes, faer's own outside 150–999 states (below, the same bits as faer's
    /// defaults: every validated model is smaller).
    #[test]
    fn the_shift_counts_are_the_measured_ones() {
        let faer = faer_schur_defaults();
        for (n, values, vectors) in [(150, 12, 16), (300, 12, 16), (416, 16, 24), (600, 24, 32), (800, 32, 32)] {
            assert_eq!((values_shift_count(n, n), values_deflation_window(n, n)), (values, values + 4), "{n}");
            assert_eq!((vectors_shift_count(n, n), vectors_deflation_window(n, n)), (vectors, vectors + 4), "{n}");
        }
        for n in [2, 42, 149, 1000, 5000] {
            let own = ((faer.recommended_shift_count)(n, n), (faer.recommended_deflation_window)(n, n));
            assert_eq!((values_shift_count(n, n), values_deflation_window(n, n)), own, "{n}");
            assert_eq!((vectors_shift_count(n, n), vectors_deflation_window(n, n)), own, "{n}");
        }
    }

    /// Parlett & Reinsch's sweeps as written before [`balancing`] (each kept step scales a
    /// row and a column of a copy; serial sums over the scaled matrix): the reference.
    fn serial_balance(a: &Mat<f64>) -> Vec<f64> {
        let n = a.nrows();
        let mut b = a.clone();
        let mut d = vec![1.0; n];
        for _sweep in 0..100 {
            let mut converged = true;
            for i in 0..n {
                let (mut c, mut r) = (0.0f64, 0.0f64);
                for j in (0..n).filter(|&j| j != i) {
                    c += b[(j, i)].abs();
                    r += b[(i, j)].abs();
                }
                let s = c + r;
                if c == 0.0 || r == 0.0 || !s.is_finite() {
                    continue;
                }
                let (mut f, mut cc, mut rr, mut steps) = (1.0f64, c, r, 0);
                while cc < rr / 2.0 && steps < MAX_SCALE_EXPONENT {
                    (cc, rr, f, steps) = (cc * 2.0, rr / 2.0, f * 2.0, steps + 1);
                }
                while cc >= rr * 2.0 && steps > -MAX_SCALE_EXPONENT {
                    (cc, rr, f, steps) = (cc / 2.0, rr * 2.0, f / 2.0, steps - 1);
                }
                if cc + rr < 0.95 * s && (d[i] * f).is_normal() {
                    converged = false;
                    d[i] *= f;
                    for j in 0..n {
                        b[(i, j)] /= f;
                        b[(j, i)] *= f;
                    }
                }
            }
            if converged {
                break;
            }
        }
        d
    }

    /// Badly scaled matrices (`aᵢⱼ = rᵢⱼ 10^(sᵢ − sⱼ)`, `s` up to ±6, a third of the entries
    /// zero), of sizes that leave each tail of the eight-lane sums: [`balancing`] gives the
    /// reference's `D` (its sums add in another order, so a tie at a threshold could differ in
    /// principle: none here), `D⁻¹AD` is exact, and balancing it again keeps no step (the
    /// sweeps' fixed point); `Z = I` and the empty matrix solve.
    #[test]
    fn balancing_matches_the_serial_sweeps() {
        // Uniform in [0, 1) (the shift by ½ is exact on these multiples of 2⁻⁵³).
        let mut next = crate::uniform(0x2545f4914f6cdd1d);
        let mut rnd = move || next() + 0.5;
        for n in [0usize, 1, 2, 7, 8, 9, 37, 100] {
            let scale: Vec<f64> = (0..n).map(|_| 12.0 * rnd() - 6.0).collect();
            let a = Mat::from_fn(n, n, |i, j| {
                let x = rnd();
                if x < 1.0 / 3.0 { 0.0 } else { (2.0 * x - 1.0) * 10f64.powf(scale[i] - scale[j]) }
            });
            let (b, d) = balance(&a);
            assert_eq!(d, serial_balance(&a), "n = {n}");
            assert!(d.iter().any(|&d| d != 1.0) || n < 3, "n = {n}: nothing to balance");
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(b[(i, j)], a[(i, j)] * d[j] / d[i], "n = {n}, ({i}, {j})");
                }
            }
            assert!(balancing(&b).iter().all(|&d| d == 1.0), "n = {n}: a second balancing keeps a step");
            let z = Mat::identity(n, n);
            assert_eq!(system_roots(&z, &a, Vectors::None).unwrap().values.len(), n, "n = {n}");
        }
    }

    /// `x dⱼ / dᵢ` where the factor `dⱼ / dᵢ` leaves `f64`'s range (2^1200): exact, through
    /// the intermediate that stays within range; zero stays zero.
    #[test]
    fn scaled_entries_are_exact_beyond_the_factor_range() {
        let p = |e: i32| 2f64.powi(e);
        assert_eq!(scaled_entry(1.5 * p(-700), p(1000), p(200)), 1.5 * p(500));
        assert_eq!(scaled_entry(1.5 * p(700), p(-1000), p(-200)), 1.5 * p(-500));
        assert_eq!(scaled_entry(-3.0, p(4), p(-2)), -12.0);
        assert_eq!(scaled_entry(0.0, p(1000), p(200)), 0.0);
    }

    /// Eigenvalues are homogeneous, `λ(sB) = s λ(B)`: at scales near the ends of the `f64`
    /// range (where the QR iterations would overflow or underflow without [`eigen`]'s
    /// scaling) they are the unscaled matrix's times `s`, to round-off; a matrix whose
    /// roots exceed `f64` is an [`EigenError::Overflow`], not a panic (faer's multishift QR
    /// panicked on it), and subnormal entries give finite roots.
    #[test]
    fn eigenvalues_scale_with_the_matrix_at_the_ends_of_the_range() {
        for n in [5usize, 40, 150] {
            let b = Mat::<f64>::from_fn(n, n, |i, j| (((i * 7 + j * 13) % 11) as f64 - 5.0) / 5.0);
            let sorted = |v: Vec<c64>| {
                let mut v = v;
                v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
                v
            };
            let reference = sorted(eigen(&b, Vectors::None).expect("finite").values);
            let big = reference.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for scale in [3e300, 1e-300] {
                let a = Mat::<f64>::from_fn(n, n, |i, j| b[(i, j)] * scale);
                let got = sorted(eigen(&a, Vectors::None).expect("in range").values);
                for (g, r) in got.iter().zip(&reference) {
                    // The same solve up to the entries' rounding (one ulp each) and the
                    // eigenvalues' conditioning: 1e-9 of the largest covers it.
                    assert!((g / scale - r).norm() <= 1e-9 * big, "n = {n}, scale {scale:e}: {g} against {r}");
                }
            }
            let tiny = Mat::<f64>::from_fn(n, n, |i, j| b[(i, j)] * 1e-320);
            assert!(
                eigen(&tiny, Vectors::None).expect("subnormal entries").values.iter().all(|z| z.norm().is_finite())
            );
        }
        let huge = Mat::<f64>::from_fn(150, 150, |i, j| (((i * 7 + j * 13) % 11) as f64 - 5.0) * 6e306);
        assert_eq!(eigen(&huge, Vectors::None).unwrap_err(), EigenError::Overflow { n: 150 });
    }

    /// `Z X = A` to round-off for `Z = [I 0 0; 0 Z_SS 0; 0 0 I]` (the structural rows in
    /// the middle, as an ASE model orders them), by the row-major solve (`m` up to
    /// [`SMALL_SOLVE_MAX_M`], including a zero pivot candidate that needs an exchange) and
    /// by faer beyond; the identity rows of `A` pass through unchanged, bit for bit.
    #[test]
    fn state_matrix_solves_the_structural_rows() {
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for m in [1, 2, 17, SMALL_SOLVE_MAX_M, SMALL_SOLVE_MAX_M + 1] {
            let n = 2 * m + 3;
            let (lo, hi) = (m, 2 * m);
            let mut z = Mat::<f64>::identity(n, n);
            for i in lo..hi {
                for j in lo..hi {
                    z[(i, j)] = rnd() + if i == j { 2.0 } else { 0.0 };
                }
            }
            if m >= 2 {
                // A zero where the first pivot would be: the elimination must exchange rows.
                z[(lo, lo)] = 0.0;
            }
            let a = Mat::<f64>::from_fn(n, n, |_, _| rnd());
            let x = state_matrix(&z, &a);
            let zx = &z * &x;
            let scale = z.norm_l2() * x.norm_l2();
            for i in 0..n {
                for j in 0..n {
                    // Backward-stable solve: residual of order n ε ‖Z‖ ‖X‖.
                    assert!((zx[(i, j)] - a[(i, j)]).abs() <= 1e-13 * scale, "m = {m}: residual at ({i}, {j})");
                    if !(lo..hi).contains(&i) {
                        assert_eq!(x[(i, j)], a[(i, j)], "m = {m}: identity row {i}");
                    }
                }
            }
        }
        // A singular structural block: non-finite entries, which `eigen` reports.
        let mut z = Mat::<f64>::identity(4, 4);
        z[(1, 1)] = 0.0;
        let a = Mat::<f64>::from_fn(4, 4, |i, j| (i + j) as f64 + 1.0);
        assert!(matches!(eigen(&state_matrix(&z, &a), Vectors::None), Err(EigenError::NonFinite { .. })));
    }

    /// A matrix made block triangular by a hidden permutation: its components are the
    /// blocks, and the eigenvalues through them are the full solve's (to round-off).
    #[test]
    fn block_triangular_eigenvalues_match_the_full_solve() {
        // Blocks {0, 3, 5} (3×3), {1} (1×1), {2, 4} (2×2); couplings only from later to
        // earlier blocks in the order {2,4} → {0,3,5} → {1}.
        let n = 6;
        let mut a = Mat::<f64>::zeros(n, n);
        let entries = [
            (0, 3, 2.0),
            (3, 5, -1.5),
            (5, 0, 0.7),
            (0, 0, -0.3),
            (3, 3, 1.1),
            (5, 5, -2.0),
            (3, 0, 0.4),
            (1, 1, 4.0),
            (2, 4, 3.0),
            (4, 2, -5.0),
            (2, 2, -0.1),
            (4, 4, -0.2),
            (0, 1, 9.0),
            (5, 1, -3.0),
            (2, 0, 1.0),
            (4, 3, 2.5),
            (2, 1, 7.0),
        ];
        for &(i, j, x) in &entries {
            a[(i, j)] = x;
        }
        let mut comps = strongly_connected_components(&a);
        comps.sort();
        assert_eq!(comps, vec![vec![0, 3, 5], vec![1], vec![2, 4]]);
        let mut split = block_triangular_eigenvalues(&a).unwrap();
        let (b, _) = balance(&a);
        let mut full = b.eigenvalues().unwrap();
        let key = |z: &c64| (z.re, z.im);
        split.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
        full.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
        assert_eq!(split.len(), n);
        for (s, f) in split.iter().zip(&full) {
            assert!((s - f).norm() <= 1e-12 * (1.0 + f.norm()), "{s} vs {f}");
        }
    }

    /// The 2×2 block eigenvalues satisfy the defining identities: sum = trace and
    /// product = determinant, to round-off, including the near-repeated real pair whose
    /// discriminant rounds to a tiny negative number (where nalgebra's own routine gave NaN).
    #[test]
    fn block_eigenvalues_keep_trace_and_determinant() {
        for (a, b, c, d) in [
            (1.0, 2.0, -3.0, 4.0),
            (-0.4257182924766, 1e-9, -1e-9, -0.4257182924766),
            (5.0, 1.0, 1.0, -5.0),
            (0.0, 1.0, -1.0, 0.0),
            (-1e-3, 0.5, 2e-16, -1e-3 + 1e-15),
        ] {
            let [l1, l2] = block_eigenvalues(a, b, c, d);
            assert!(l1.re.is_finite() && l1.im.is_finite() && l2.re.is_finite() && l2.im.is_finite());
            let scale = a.abs().max(d.abs()).max((b * c).abs().sqrt()).max(1e-300);
            assert!(
                ((l1 + l2) - c64::new(a + d, 0.0)).norm() <= 4.0 * f64::EPSILON * scale,
                "trace of {a} {b} {c} {d}"
            );
            assert!(
                ((l1 * l2) - c64::new(a * d - b * c, 0.0)).norm() <= 8.0 * f64::EPSILON * scale * scale,
                "determinant of {a} {b} {c} {d}"
            );
        }
    }
}
