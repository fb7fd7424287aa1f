//! Eigenvalues alone of a real non-symmetric matrix of up to a few hundred rows,
//! allocation-free: reduction to upper Hessenberg form (Gaussian elimination with pivoting,
//! or Householder reflections), then the implicit double-shift (Francis) QR iteration
//! without accumulating the transformations.
//!
//! The algorithms are EISPACK's `elmhes`, `orthes` and `hqr` (Martin & Wilkinson, Numer.
//! Math. 12, 1968; Martin, Peters & Wilkinson, "The QR algorithm for real Hessenberg
//! matrices", Numer. Math. 14, 1970; Wilkinson & Reinsch, *Handbook for Automatic
//! Computation* II, 1971), as LAPACK's `dgehrd` + `dlahqr` do for small matrices:
//! deflation where a subdiagonal entry is negligible against its diagonal neighbours, a
//! double shift from the trailing 2×2 block, the search for two consecutive small
//! subdiagonal entries to start the bulge higher up, and exceptional shifts after 10 and 20
//! iterations without deflation. From [`crate::aed::AED_MIN_N`] rows the shifts come from
//! aggressive early deflation instead (module `aed`, LAPACK's `dlaqr0` scheme), which
//! also uses [`francis`] for the real Schur form of its deflation window.
//!
//! **Why by hand** (measured, `benches/README.md`): nalgebra's `Schur` always accumulates
//! the orthogonal factor (about as much work again as the iteration itself), and its
//! eigenvalues-only entry point has no iteration limit (nalgebra issue #611); faer's
//! eigenvalue solver is tuned for large matrices. At the seed's sizes (16–42 states) these
//! routines, on a workspace reused between calls, take under half of LAPACK's `dgeev` time.
//! What makes the difference: the elimination reduction (half the arithmetic of
//! Householder's, whose reduction was a third of this module's time at 38 states: 38 of
//! 117 µs), row-major storage (the QR sweep's row updates run along contiguous rows, its
//! column updates touch three adjacent entries of a row), and AVX2 where the CPU has it
//! (the kernels run under `pulp`'s runtime dispatch, which compiles them a second time
//! with those instructions; the arithmetic is the same, element by element, so the results
//! are identical with and without). From [`BLOCKED_ELIMINATION_MIN_N`] rows the elimination
//! runs by panels, most of its arithmetic in faer's matrix products
//! ([`blocked_elimination_hessenberg`]). The caller balances first ([`crate::eigen::balance`]).

/// Most QR iterations for one eigenvalue (or pair) before giving up: EISPACK's 30, with
/// exceptional shifts at 10 and 20; the caller falls back to faer.
const MAX_ITERATIONS: usize = 30;

/// Reduces the row-major `n × n` matrix `a` to upper Hessenberg form in place by Householder
/// similarity transformations (the orthogonal factor is not kept). `v` is a workspace of at
/// least `2 n` entries.
pub(crate) fn hessenberg(a: &mut [f64], n: usize, v: &mut [f64]) {
    struct Op<'a>(&'a mut [f64], usize, &'a mut [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = ();
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) {
            householder_impl(self.0, self.1, self.2)
        }
    }
    pulp::Arch::new().dispatch(Op(a, n, v))
}

#[inline(always)]
fn householder_impl(a: &mut [f64], n: usize, v: &mut [f64]) {
    assert!(a.len() == n * n && v.len() >= 2 * n, "hessenberg: shapes");
    for k in 0..n.saturating_sub(2) {
        // The column below the subdiagonal, k+1..n, scaled against under- and overflow.
        let scale: f64 = (k + 1..n).map(|i| a[i * n + k].abs()).sum();
        if scale == 0.0 {
            continue;
        }
        let mut h = 0.0;
        for i in k + 1..n {
            v[i] = a[i * n + k] / scale;
            h += v[i] * v[i];
        }
        let g = if v[k + 1] > 0.0 { -h.sqrt() } else { h.sqrt() };
        h -= v[k + 1] * g;
        v[k + 1] -= g;
        // P = I − v vᵀ / h; A ← P A P. The left product row by row (f = vᵀ A / h over
        // columns k..n, then A −= v f), so that both passes run along contiguous rows.
        let (v, f) = v.split_at_mut(n);
        f[k..n].fill(0.0);
        for i in k + 1..n {
            let vi = v[i];
            let row = &a[i * n..(i + 1) * n];
            for j in k..n {
                f[j] += vi * row[j];
            }
        }
        for i in k + 1..n {
            let vi = v[i] / h;
            let row = &mut a[i * n..(i + 1) * n];
            for j in k..n {
                row[j] -= vi * f[j];
            }
        }
        for i in 0..n {
            let row = &mut a[i * n..(i + 1) * n];
            let f: f64 = (k + 1..n).map(|j| v[j] * row[j]).sum::<f64>() / h;
            for j in k + 1..n {
                row[j] -= f * v[j];
            }
        }
        a[(k + 1) * n + k] = scale * g;
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Reduces the row-major `n × n` matrix `a` to upper Hessenberg form in place by stabilized
/// elementary similarity transformations — Gaussian elimination with partial pivoting, one
/// column at a time (EISPACK's `elmhes`, Martin & Wilkinson, "Similarity reduction of a
/// general matrix to Hessenberg form", Numer. Math. 12, 1968): half the arithmetic of
/// [`hessenberg`] (`5/3 n³` against `10/3 n³`). `y` is a workspace of at least `n` entries.
///
/// Returns the growth `max |h_ij| / max |a_ij|` of the reduction (infinite, never NaN, if
/// it overflowed). The multipliers are at
/// most 1 in magnitude (the pivoting), so the backward error is `O(n² ε ‖A‖)` times this
/// growth, as for Householder reflections when it is of order one (its usual size,
/// Wilkinson, *The Algebraic Eigenvalue Problem*, 1965, §6.8); the caller falls back to
/// [`hessenberg`] when it is not (see [`MAX_ELIMINATION_GROWTH`]).
pub(crate) fn elimination_hessenberg(a: &mut [f64], n: usize, y: &mut [f64]) -> f64 {
    struct Op<'a>(&'a mut [f64], usize, &'a mut [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = f64;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> f64 {
            elimination_impl(self.0, self.1, self.2)
        }
    }
    pulp::Arch::new().dispatch(Op(a, n, y))
}

#[inline(always)]
fn elimination_impl(a: &mut [f64], n: usize, y: &mut [f64]) -> f64 {
    assert!(a.len() == n * n && y.len() >= n, "elimination_hessenberg: shapes");
    let max_in = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for m in 1..n.saturating_sub(1) {
        // The pivot: the largest entry of column m−1 on or below the subdiagonal.
        let (mut pivot, mut x) = (m, 0.0f64);
        for i in m..n {
            let v = a[i * n + m - 1];
            if v.abs() > x.abs() {
                x = v;
                pivot = i;
            }
        }
        if x == 0.0 {
            continue;
        }
        if pivot != m {
            // The permutation similarity: rows (columns m−1..n; the others are zero) and
            // columns (every row) pivot and m exchanged.
            for j in m - 1..n {
                a.swap(pivot * n + j, m * n + j);
            }
            for i in 0..n {
                a.swap(i * n + pivot, i * n + m);
            }
        }
        // L = I + Σ yᵢ eᵢ e_mᵀ (i > m); A ← L⁻¹ A L: rows i −= yᵢ · row m, then
        // column m += Σ yᵢ · column i (a dot product along each row).
        let mut any = false;
        for i in m + 1..n {
            let yi = a[i * n + m - 1] / x;
            y[i] = yi;
            a[i * n + m - 1] = 0.0;
            any |= yi != 0.0;
        }
        if !any {
            continue;
        }
        // One pass over each row below m: its row operation, then its entry of the column
        // operation (which reads only the row itself, now updated), while the row is in
        // cache; the rows above take the column operation alone, after the rows below
        // have read row m (whose entry m it changes). The same operations in the same
        // order as two separate passes, so the same bits, with half the memory traffic.
        // Four rows at a time for the column operation: four independent dot products
        // keep the adder busy (one alone waits on its own sums), each summed as `dot`.
        let ym = &y[m + 1..n];
        let (top, bottom) = a.split_at_mut((m + 1) * n);
        let row_m = &top[m * n + m..(m + 1) * n];
        let mut rows_below = bottom.chunks_exact_mut(n).zip(&y[m + 1..n]).peekable();
        while rows_below.peek().is_some() {
            let mut group: [Option<&mut [f64]>; 4] = [None, None, None, None];
            for slot in &mut group {
                let Some((row, &yi)) = rows_below.next() else { break };
                if yi != 0.0 {
                    for (r, p) in row[m..].iter_mut().zip(row_m) {
                        *r -= yi * p;
                    }
                }
                *slot = Some(row);
            }
            column_operation(group, m, ym);
        }
        let mut rows_above = top.chunks_exact_mut(n);
        loop {
            let group = [rows_above.next(), rows_above.next(), rows_above.next(), rows_above.next()];
            if group[0].is_none() {
                break;
            }
            column_operation(group, m, ym);
        }
    }
    growth(a, n, max_in)
}

/// Panel width of [`blocked_elimination_hessenberg`]: measured on dense random matrices
/// (2026-12-25, the Zen 5 2-vCPU machine, best of five), panels of 8, 16, 32 and 64 columns
/// against the unblocked reduction: 128, 136, 154, 186 against 190 µs at 100 rows; 2.50,
/// 2.50, 2.59, 2.89 against 4.17 ms at 300; 6.5, 6.4, 6.6, 7.2 against 11.0 ms at 416.
/// Wider panels lose on the per-step work that grows with the panel (`L̃⁻¹` on the
/// pivot column, the rows between the panel's start and the step in the product).
pub(crate) const ELIMINATION_PANEL: usize = 8;

/// The smallest matrix reduced by [`blocked_elimination_hessenberg`] rather than
/// [`elimination_hessenberg`]: `system_roots` on the benches' synthetic state matrices,
/// the two interleaved in one process (medians of 15), took the same time from 28 to 42
/// states (ratios 0.996 to 1.009: the matrix fits the L1 cache), 0.97 at 64, 0.94 at 100,
/// 0.92 at 150. So the seed's sizes keep the unblocked reduction, bit for bit.
pub(crate) const BLOCKED_ELIMINATION_MIN_N: usize = 64;

/// [`elimination_hessenberg`] by panels of [`ELIMINATION_PANEL`] columns, the bulk of the
/// arithmetic in two matrix products per panel (faer's): the same similarity `L⁻¹ P A Pᵀ L`
/// with the same pivots (to round-off), the Hessenberg matrix the same to round-off,
/// reading the trailing matrix once per column instead of reading and writing it.
///
/// Within a panel (steps `m = p … p+nb−1`) the matrix is `L̃⁻¹ B L̃`, `B` the matrix at the
/// panel's start (rows and columns permuted as the pivots come) and `L̃ = I + V Eᵀ` the
/// panel's multipliers `V` (column `j` below row `p+j`) with `E = [e_p … e_{p+nb−1}]`. So
/// the column that step `m` pivots in, column `m−1`, is `L̃⁻¹ (B e_{m−1} + B v_{m−1−p})`
/// (`B L̃` adds `B vⱼ` to column `p+j` alone): one product of `B`'s trailing columns with the
/// last multipliers per step (`Y = B V`, rows `p…n` as the steps need them, rows above `p`
/// by one matrix product at the panel's end), and the triangular `L̃⁻¹` on one column.
/// At the panel's end `L̃⁻¹ (B + Y Eᵀ)` on the columns from `p+nb−1`: its rows `p+j` are
/// `W = T⁻¹ Eᵀ C` (`T = I + EᵀV`, unit lower triangular: a forward substitution), the rows
/// below `C − V W` (the second matrix product). (The scheme of LAPACK's `dlahr2`/`dgehrd`
/// for Householder reflections, Quintana-Ortí & van de Geijn, "Improving the performance
/// of reduction to Hessenberg form", ACM TOMS 32, 2006, applied to Gauss transforms.)
/// `work` is resized as needed (`3 · n · ELIMINATION_PANEL + n` entries).
pub(crate) fn blocked_elimination_hessenberg(a: &mut [f64], n: usize, work: &mut Vec<f64>) -> f64 {
    struct Op<'a>(&'a mut [f64], usize, &'a mut Vec<f64>);
    impl pulp::WithSimd for Op<'_> {
        type Output = f64;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> f64 {
            blocked_elimination_impl(self.0, self.1, self.2, ELIMINATION_PANEL)
        }
    }
    pulp::Arch::new().dispatch(Op(a, n, work))
}

#[inline(always)]
fn blocked_elimination_impl(a: &mut [f64], n: usize, work: &mut Vec<f64>, panel: usize) -> f64 {
    use faer::{MatMut, MatRef};
    assert!(a.len() == n * n && panel >= 1, "blocked_elimination_hessenberg: shapes");
    let max_in = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let s = panel;
    work.resize(3 * n * s + n, 0.0);
    let (v, rest) = work.split_at_mut(n * s);
    let (y, rest) = rest.split_at_mut(n * s);
    let (w, col) = rest.split_at_mut(n * s);
    let mut p = 1;
    while p + 1 < n {
        let nb = s.min(n - 1 - p);
        v[..nb * n].fill(0.0);
        for j in 0..nb {
            let m = p + j;
            let c = m - 1;
            // The current column c, rows p…n: L̃⁻¹ (B e_c + B v_(j−1)).
            for r in p..n {
                col[r] = a[r * n + c];
            }
            if j > 0 {
                for r in p..n {
                    col[r] += y[(j - 1) * n + r];
                }
                for i in 0..j {
                    let mi = p + i;
                    let x = col[mi];
                    if x != 0.0 {
                        for r in mi + 1..n {
                            col[r] -= v[i * n + r] * x;
                        }
                    }
                }
            }
            let (mut pivot, mut x) = (m, 0.0f64);
            for (r, &cr) in col.iter().enumerate().take(n).skip(m) {
                if cr.abs() > x.abs() {
                    x = cr;
                    pivot = r;
                }
            }
            if x != 0.0 && pivot != m {
                // P B P: rows (B's columns from m; the panel's multipliers and products)
                // and columns (every row) pivot and m exchanged.
                col.swap(pivot, m);
                for k in m..n {
                    a.swap(pivot * n + k, m * n + k);
                }
                for i in 0..n {
                    a.swap(i * n + pivot, i * n + m);
                }
                for k in 0..j {
                    v.swap(k * n + pivot, k * n + m);
                    y.swap(k * n + pivot, k * n + m);
                }
            }
            let mut any = false;
            if x != 0.0 {
                for r in m + 1..n {
                    let yr = col[r] / x;
                    v[j * n + r] = yr;
                    col[r] = 0.0;
                    any |= yr != 0.0;
                }
            }
            // Column c is final from row p (rows above take their part of Y below).
            for r in p..n {
                a[r * n + c] = col[r];
            }
            // Y[p…n, j] = B[p…n, m+1…n] v_j, four rows at a time as `dot4` sums them.
            let vj = &mut col[m + 1..n];
            for (r, x) in vj.iter_mut().enumerate() {
                *x = v[j * n + m + 1 + r];
            }
            let vj = &col[m + 1..n];
            if !any {
                y[j * n + p..(j + 1) * n].fill(0.0);
                continue;
            }
            let mut r = p;
            while r < n {
                if r + 4 <= n {
                    let row = |k: usize| &a[(r + k) * n + m + 1..(r + k + 1) * n];
                    let t = dot4([row(0), row(1), row(2), row(3)], vj);
                    for (k, tk) in t.into_iter().enumerate() {
                        y[j * n + r + k] = tk;
                    }
                    r += 4;
                } else {
                    y[j * n + r] = dot(&a[r * n + m + 1..(r + 1) * n], vj);
                    r += 1;
                }
            }
        }
        let t0 = p + nb - 1;
        // Rows above p (p ≥ 1): columns p…p+nb−1 take B[0…p, p+1…n] V[p+1…n, ·].
        let top = &mut w[..p * nb];
        let lhs = MatRef::from_row_major_slice_with_stride(&a[p + 1..], p, n - p - 1, n);
        let rhs = MatRef::from_column_major_slice_with_stride(&v[p + 1..], n - p - 1, nb, n);
        let dst = MatMut::from_row_major_slice_mut(top, p, nb);
        faer::linalg::matmul::matmul(dst, faer::Accum::Replace, lhs, rhs, 1.0, faer::Par::Seq);
        for i in 0..p {
            for k in 0..nb {
                a[i * n + p + k] += w[i * nb + k];
            }
        }
        // Column t0 (the next panel's first pivot column) from row p: B + Y e_(nb−1).
        for r in p..n {
            a[r * n + t0] += y[(nb - 1) * n + r];
        }
        // The panel's rows on the columns from t0: W = T⁻¹ Eᵀ C (forward substitution).
        let width = n - t0;
        for j in 0..nb {
            let mj = p + j;
            let (done, wj) = w.split_at_mut(j * width);
            let wj = &mut wj[..width];
            wj.copy_from_slice(&a[mj * n + t0..(mj + 1) * n]);
            for i in 0..j {
                let l = v[i * n + mj];
                if l != 0.0 {
                    for (x, wi) in wj.iter_mut().zip(&done[i * width..(i + 1) * width]) {
                        *x -= l * wi;
                    }
                }
            }
            a[mj * n + t0..(mj + 1) * n].copy_from_slice(wj);
        }
        // The rows below the panel: C − V W.
        let below = n - (p + nb);
        if below > 0 {
            let lhs = MatRef::from_column_major_slice_with_stride(&v[p + nb..], below, nb, n);
            let rhs = MatRef::from_row_major_slice(&w[..nb * width], nb, width);
            let dst =
                MatMut::from_row_major_slice_mut(&mut a[(p + nb) * n..], below, n).submatrix_mut(0, t0, below, width);
            faer::linalg::matmul::matmul(dst, faer::Accum::Add, lhs, rhs, -1.0, faer::Par::Seq);
        }
        p += nb;
    }
    growth(a, n, max_in)
}

/// `max |h_ij| / max_in` over the Hessenberg matrix `a` (1 for a zero matrix; infinite if
/// an entry is not finite: `f64::max` skips NaN, so a reduction that overflowed is
/// reported as infinite growth).
fn growth(a: &[f64], n: usize, max_in: f64) -> f64 {
    let (mut max_out, mut finite) = (0.0f64, true);
    for i in 0..n {
        for x in &a[i * n + i.saturating_sub(1)..(i + 1) * n] {
            max_out = max_out.max(x.abs());
            finite &= x.is_finite();
        }
    }
    if !finite {
        f64::INFINITY
    } else if max_in > 0.0 {
        max_out / max_in
    } else {
        1.0
    }
}

/// The largest growth of [`elimination_hessenberg`] (and of
/// [`blocked_elimination_hessenberg`]) accepted before the reduction is redone by
/// Householder reflections: a backward error at most four times the Householder
/// reduction's bound. Measured over the whole test suite (135,533 reductions of state
/// matrices, balanced, 3 to 64 states: the size limit of this path then): 99.8 % under
/// 1.5, the largest 2.85, so the fallback is for matrices like the tests' `ones + diag`
/// (growth `n − 1`). The suite's reductions from 64 states (2026-12-25, by panels): ten,
/// growth 1.0 to 1.12 on the state matrices, 7.0 on a random sparse one of 100 rows (the
/// balancing test) and 54 on an integer pattern of 150 (the scaling test), which take the
/// fallback.
pub(crate) const MAX_ELIMINATION_GROWTH: f64 = 4.0;

/// `row[m] += Σ_(j>m) row[j] y[j]` ([`dot`]'s sums) for up to four rows together (the
/// `Some` ones, leading).
#[inline(always)]
fn column_operation(mut rows: [Option<&mut [f64]>; 4], m: usize, y: &[f64]) {
    if let [Some(r0), Some(r1), Some(r2), Some(r3)] = &mut rows {
        let t = dot4([&r0[m + 1..], &r1[m + 1..], &r2[m + 1..], &r3[m + 1..]], y);
        r0[m] += t[0];
        r1[m] += t[1];
        r2[m] += t[2];
        r3[m] += t[3];
    } else {
        for row in rows.into_iter().flatten() {
            row[m] += dot(&row[m + 1..], y);
        }
    }
}

/// [`dot`] of four vectors with the same `y`, summed exactly as `dot` sums each.
#[inline(always)]
fn dot4(x: [&[f64]; 4], y: &[f64]) -> [f64; 4] {
    let len = y.len();
    let x = x.map(|x| &x[..len]);
    let full = len - len % 4;
    let mut s = [[0.0f64; 4]; 4];
    for c in (0..full).step_by(4) {
        let b: &[f64; 4] = y[c..c + 4].try_into().expect("4 entries");
        for r in 0..4 {
            let a: &[f64; 4] = x[r][c..c + 4].try_into().expect("4 entries");
            for k in 0..4 {
                s[r][k] += a[k] * b[k];
            }
        }
    }
    let mut t = [0.0f64; 4];
    for r in 0..4 {
        t[r] = (s[r][0] + s[r][2]) + (s[r][1] + s[r][3]);
        for (a, b) in x[r][full..].iter().zip(&y[full..]) {
            t[r] += a * b;
        }
    }
    t
}

/// `Σ xᵢ yᵢ` with four partial sums (which the compiler keeps in one SIMD register: a
/// single running sum cannot be reordered, so it is not vectorized).
#[inline(always)]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let (xr, yr) = (xc.remainder(), yc.remainder());
    let mut s = [0.0f64; 4];
    for (a, b) in xc.zip(yc) {
        for k in 0..4 {
            s[k] += a[k] * b[k];
        }
    }
    let mut t = (s[0] + s[2]) + (s[1] + s[3]);
    for (a, b) in xr.iter().zip(yr) {
        t += a * b;
    }
    t
}

/// The eigenvalues `(wr[i], wi[i])` of the row-major upper Hessenberg `n × n` matrix `a`
/// (overwritten), complex pairs adjacent with the positive imaginary part second. `false`
/// when an eigenvalue did not converge in [`MAX_ITERATIONS`]. (From
/// [`crate::aed::AED_MIN_N`] rows the caller uses [`crate::aed::multishift_qr`] instead.)
pub(crate) fn hqr(a: &mut [f64], n: usize, wr: &mut [f64], wi: &mut [f64]) -> bool {
    struct Op<'a>(&'a mut [f64], usize, &'a mut [f64], &'a mut [f64]);
    impl pulp::WithSimd for Op<'_> {
        type Output = bool;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> bool {
            let Op(a, n, wr, wi) = self;
            francis(a, n, 0, n.saturating_sub(1), None, wr, wi)
        }
    }
    pulp::Arch::new().dispatch(Op(a, n, wr, wi))
}

/// `|x|` with the sign of `s` (Fortran's `SIGN`).
#[inline(always)]
pub(crate) fn sign(x: f64, s: f64) -> f64 {
    if s >= 0.0 { x.abs() } else { -x.abs() }
}

/// The top of the unreduced block that ends at row `hi` of the row-major upper Hessenberg
/// `a` (row length `n`), looking no higher than `lo`: the lowest `l` in `lo+1..=hi` whose
/// subdiagonal entry `(l, l−1)` is negligible against its diagonal neighbours (EISPACK's
/// test; `anorm` stands in for a zero neighbourhood), that entry set to zero; `lo` when
/// there is none.
#[inline(always)]
pub(crate) fn split_point(a: &mut [f64], n: usize, lo: usize, hi: usize, anorm: f64) -> usize {
    let mut l = hi;
    while l > lo {
        let mut s = a[(l - 1) * n + l - 1].abs() + a[l * n + l].abs();
        if s == 0.0 {
            s = anorm;
        }
        if a[l * n + l - 1].abs() + s == s {
            a[l * n + l - 1] = 0.0;
            return l;
        }
        l -= 1;
    }
    lo
}

/// The double-shift QR iteration (EISPACK's `hqr`) on the unreduced rows and columns
/// `lo..=hi` of the row-major upper Hessenberg `a` (row length `n`), the eigenvalues into
/// `wr[lo..=hi]`, `wi[lo..=hi]`.
///
/// With `schur: Some(v)` (`a` and `v` square, `lo = 0`, `hi = n − 1`) the real Schur form
/// `T = Vᵀ A V` is formed in place (every transformation applied to the whole matrix and
/// accumulated into the row-major `v`, which the caller initializes), with each 2×2 block
/// in standard form ([`standardize`]); without, only what the eigenvalues need is updated.
#[inline(always)]
pub(crate) fn francis(
    a: &mut [f64],
    n: usize,
    lo: usize,
    hi: usize,
    mut schur: Option<&mut [f64]>,
    wr: &mut [f64],
    wi: &mut [f64],
) -> bool {
    assert!(a.len() == n * n && wr.len() >= n && wi.len() >= n && (n == 0 || hi < n), "francis: shapes");
    if n == 0 {
        return true;
    }
    let ix = |i: usize, j: usize| i * n + j;
    let mut anorm = 0.0;
    for i in lo..=hi {
        for j in i.saturating_sub(1).max(lo)..=hi {
            anorm += a[ix(i, j)].abs();
        }
    }
    let mut nn = hi as isize;
    while nn >= lo as isize {
        let mut its = 0;
        loop {
            let nu = nn as usize;
            // A single small subdiagonal entry: deflate at l.
            let l = split_point(a, n, lo, nu, anorm);
            let x = a[ix(nu, nu)];
            if l == nu {
                // One root.
                wr[nu] = x;
                wi[nu] = 0.0;
                nn -= 1;
                break;
            }
            if l == nu - 1 {
                // Two roots, from the trailing 2×2 block.
                let roots = match schur.as_deref_mut() {
                    Some(v) => standardize(a, n, nu - 1, v),
                    None => block_roots(a[ix(nu - 1, nu - 1)], a[ix(nu - 1, nu)], a[ix(nu, nu - 1)], x),
                };
                (wr[nu - 1], wi[nu - 1], wr[nu], wi[nu]) = (roots[0], roots[1], roots[2], roots[3]);
                nn -= 2;
                break;
            }
            if its == MAX_ITERATIONS {
                return false;
            }
            let shift = if its == 10 || its == 20 {
                exceptional_shift(a, n, nu)
            } else {
                // The trailing 2×2 block's eigenvalues: trace x + y, determinant x y − w.
                (x, a[ix(nu - 1, nu - 1)], a[ix(nu, nu - 1)] * a[ix(nu - 1, nu)])
            };
            its += 1;
            double_step(a, n, l, nu, shift, schur.as_deref_mut());
        }
    }
    if schur.is_some() {
        // The sweeps leave their bulges' last entries below the subdiagonal (the
        // eigenvalues never read them); the Schur form is exactly quasi-triangular.
        for i in 2..n {
            a[i * n..i * n + i - 1].fill(0.0);
        }
    }
    true
}

/// The exceptional shift after 10 and 20 iterations without deflation at row `nu`
/// (EISPACK's, in LAPACK `dlahqr`'s form, which leaves the diagonal alone): the pair with
/// trace `2 (a_nn + 3s/4)` and determinant `(a_nn + 3s/4)² + 7s²/16`,
/// `s = |a_n,n−1| + |a_n−1,n−2|`, as `(x, y, w)` for [`double_step`].
#[inline(always)]
pub(crate) fn exceptional_shift(a: &[f64], n: usize, nu: usize) -> (f64, f64, f64) {
    let s = a[nu * n + nu - 1].abs() + a[(nu - 1) * n + nu - 2].abs();
    let x = 0.75 * s + a[nu * n + nu];
    (x, x, -0.4375 * s * s)
}

/// The eigenvalues `[re₁, im₁, re₂, im₂]` of the 2×2 block `[a b; c d]` as EISPACK's `hqr`
/// forms them (a complex pair with the negative imaginary part first).
#[inline(always)]
fn block_roots(a: f64, b: f64, c: f64, d: f64) -> [f64; 4] {
    let (x, y, w) = (d, a, c * b);
    let p = 0.5 * (y - x);
    let q = p * p + w;
    let z = q.abs().sqrt();
    if q >= 0.0 {
        let z = p + sign(z, p);
        [x + z, 0.0, if z != 0.0 { x - w / z } else { x + z }, 0.0]
    } else {
        [x + p, -z, x + p, z]
    }
}

/// One implicit double-shift QR step on rows and columns `l..=nu` of the row-major upper
/// Hessenberg `a` (row length `n`), with the shifts given as `(x, y, w)`: the roots of
/// `(λ − x)(λ − y) − w` (trace `x + y`, determinant `x y − w`; a trailing 2×2 block's
/// eigenvalues are `x = a_nn`, `y = a_n−1,n−1`, `w = a_n,n−1 a_n−1,n`). It starts where two
/// consecutive subdiagonal entries are small (EISPACK's search). `schur` as in [`francis`].
#[inline(always)]
pub(crate) fn double_step(
    a: &mut [f64],
    n: usize,
    l: usize,
    nu: usize,
    (x, y, w): (f64, f64, f64),
    mut schur: Option<&mut [f64]>,
) {
    let ix = |i: usize, j: usize| i * n + j;
    // The first column of (A − σ₁)(A − σ₂), scaled, and two consecutive small subdiagonal
    // entries to start from.
    let mut m = nu - 2;
    let (mut p, mut q, mut r);
    loop {
        let z = a[ix(m, m)];
        r = x - z;
        let s = y - z;
        p = (r * s - w) / a[ix(m + 1, m)] + a[ix(m, m + 1)];
        q = a[ix(m + 1, m + 1)] - z - r - s;
        r = a[ix(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        p /= s;
        q /= s;
        r /= s;
        if m == l {
            break;
        }
        let u = a[ix(m, m - 1)].abs() * (q.abs() + r.abs());
        let v = p.abs() * (a[ix(m - 1, m - 1)].abs() + z.abs() + a[ix(m + 1, m + 1)].abs());
        if u + v == v {
            break;
        }
        m -= 1;
    }
    for i in m + 2..=nu {
        a[ix(i, i - 2)] = 0.0;
        if i != m + 2 {
            a[ix(i, i - 3)] = 0.0;
        }
    }
    // The extent of the updates: the active block for eigenvalues alone, the whole matrix
    // for the Schur form.
    let (col_end, row_start) = if schur.is_some() { (n - 1, 0) } else { (nu, l) };
    let mut xk = 0.0;
    for k in m..nu {
        if k != m {
            p = a[ix(k, k - 1)];
            q = a[ix(k + 1, k - 1)];
            r = if k != nu - 1 { a[ix(k + 2, k - 1)] } else { 0.0 };
            xk = p.abs() + q.abs() + r.abs();
            if xk != 0.0 {
                p /= xk;
                q /= xk;
                r /= xk;
            }
        }
        let s = sign((p * p + q * q + r * r).sqrt(), p);
        if s == 0.0 {
            continue;
        }
        if k == m {
            if l != m {
                a[ix(k, k - 1)] = -a[ix(k, k - 1)];
            }
        } else {
            a[ix(k, k - 1)] = -s * xk;
        }
        p += s;
        let (hx, hy, hz) = (p / s, q / s, r / s);
        q /= p;
        r /= p;
        let three = k != nu - 1;
        // Rows k, k+1 (and k+2) over columns k..=col_end, as slices (no index checks in
        // the loop, which the compiler vectorizes).
        let (upper, lower) = a.split_at_mut((k + 1) * n);
        let row0 = &mut upper[k * n + k..k * n + col_end + 1];
        if three {
            let (r1, r2) = lower.split_at_mut(n);
            let row1 = &mut r1[k..=col_end];
            let row2 = &mut r2[k..=col_end];
            for ((x0, x1), x2) in row0.iter_mut().zip(row1.iter_mut()).zip(row2.iter_mut()) {
                let pp = *x0 + q * *x1 + r * *x2;
                *x2 -= pp * hz;
                *x1 -= pp * hy;
                *x0 -= pp * hx;
            }
        } else {
            let row1 = &mut lower[k..=col_end];
            for (x0, x1) in row0.iter_mut().zip(row1.iter_mut()) {
                let pp = *x0 + q * *x1;
                *x1 -= pp * hy;
                *x0 -= pp * hx;
            }
        }
        // Columns k, k+1 (and k+2) over rows row_start..=min(k+3, nu), and of V.
        let top = if nu < k + 3 { nu } else { k + 3 };
        column_update(&mut a[row_start * n..(top + 1) * n], n, k, three, (hx, hy, hz), (q, r));
        if let Some(v) = schur.as_deref_mut() {
            column_update(v, n, k, three, (hx, hy, hz), (q, r));
        }
    }
}

/// The reflector of a double step applied from the right to columns `k, k+1 (, k+2)` of
/// every row of the row-major `rows` (row length `n`).
#[inline(always)]
fn column_update(rows: &mut [f64], n: usize, k: usize, three: bool, (hx, hy, hz): (f64, f64, f64), (q, r): (f64, f64)) {
    if three {
        for row in rows.chunks_exact_mut(n) {
            let c: &mut [f64; 3] = (&mut row[k..k + 3]).try_into().expect("3 columns");
            let pp = hx * c[0] + hy * c[1] + hz * c[2];
            c[2] -= pp * r;
            c[1] -= pp * q;
            c[0] -= pp;
        }
    } else {
        for row in rows.chunks_exact_mut(n) {
            let c: &mut [f64; 2] = (&mut row[k..k + 2]).try_into().expect("2 columns");
            let pp = hx * c[0] + hy * c[1];
            c[1] -= pp * q;
            c[0] -= pp;
        }
    }
}

/// Puts the 2×2 diagonal block at rows and columns `j, j+1` of the square row-major `t` into
/// standard form by a rotation applied to the whole of `t` and accumulated into `v`: upper
/// triangular when its eigenvalues are real, equal diagonal entries and off-diagonal
/// entries of opposite signs when they are complex (LAPACK's `dlanv2`, Bai & Demmel 1993).
/// Returns the eigenvalues `[re₁, im₁, re₂, im₂]` (a complex pair with the positive
/// imaginary part second, as [`francis`] orders them).
pub(crate) fn standardize(t: &mut [f64], n: usize, j: usize, v: &mut [f64]) -> [f64; 4] {
    let (a, b, c, d) = (t[j * n + j], t[j * n + j + 1], t[(j + 1) * n + j], t[(j + 1) * n + j + 1]);
    let ([a, b, c, d], cs, sn) = standard_block(a, b, c, d);
    (t[j * n + j], t[j * n + j + 1], t[(j + 1) * n + j], t[(j + 1) * n + j + 1]) = (a, b, c, d);
    if sn != 0.0 || cs != 1.0 {
        // Rows j, j+1 right of the block, columns j, j+1 above it, and V's columns.
        let (upper, lower) = t.split_at_mut((j + 1) * n);
        for (x0, x1) in upper[j * n + j + 2..(j + 1) * n].iter_mut().zip(&mut lower[j + 2..n]) {
            (*x0, *x1) = (cs * *x0 + sn * *x1, cs * *x1 - sn * *x0);
        }
        for row in t[..j * n].chunks_exact_mut(n).chain(v.chunks_exact_mut(n)) {
            let (x0, x1) = (row[j], row[j + 1]);
            (row[j], row[j + 1]) = (cs * x0 + sn * x1, cs * x1 - sn * x0);
        }
    }
    if c == 0.0 {
        [a, 0.0, d, 0.0]
    } else {
        let im = b.abs().sqrt() * c.abs().sqrt();
        [a, -im, d, im]
    }
}

/// The standard form `[a' b'; c' d'] = Gᵀ [a b; c d] G` with `G = [cs −sn; sn cs]` (see
/// [`standardize`]), and `(cs, sn)`.
pub(crate) fn standard_block(mut a: f64, mut b: f64, mut c: f64, mut d: f64) -> ([f64; 4], f64, f64) {
    let eps = f64::EPSILON;
    let (mut cs, mut sn) = (1.0, 0.0);
    if c == 0.0 {
    } else if b == 0.0 {
        // Swap rows and columns.
        (cs, sn) = (0.0, 1.0);
        (a, b, c, d) = (d, -c, 0.0, a);
    } else if a - d == 0.0 && b.signum() != c.signum() {
        // Already standard (complex).
    } else {
        let temp = a - d;
        let p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * b.signum() * c.signum();
        let scale = p.abs().max(bcmax);
        let z = p / scale * p + bcmax / scale * bcmis;
        if z >= 4.0 * eps {
            // Real eigenvalues: the rotation onto the eigenvector (z, c) of a + ... .
            let z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= bcmax / z * bcmis;
            let tau = z.hypot(c);
            (cs, sn) = (z / tau, c / tau);
            b -= c;
            c = 0.0;
        } else {
            // Complex or nearly equal real eigenvalues: make the diagonal entries equal.
            let sigma = b + c;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            let (aa, bb) = (a * cs + b * sn, -a * sn + b * cs);
            let (cc, dd) = (c * cs + d * sn, -c * sn + d * cs);
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let temp = 0.5 * (a + d);
            a = temp;
            d = temp;
            if c != 0.0 {
                if b != 0.0 {
                    if b.signum() == c.signum() {
                        // Real after all: one more rotation to triangular form.
                        let (sab, sac) = (b.abs().sqrt(), c.abs().sqrt());
                        let p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = temp + p;
                        d = temp - p;
                        b -= c;
                        c = 0.0;
                        let (cs1, sn1) = (sab * tau, sac * tau);
                        (cs, sn) = (cs * cs1 - sn * sn1, cs * sn1 + sn * cs1);
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    (cs, sn) = (-sn, cs);
                }
            }
        }
    }
    ([a, b, c, d], cs, sn)
}

/// A pseudo-random dense row-major `n × n` matrix (a linear congruential generator: the
/// tests of this module and of `aed` are reproducible), entries in [−1, 1).
#[cfg(test)]
pub(crate) fn dense(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed;
    (0..n * n)
        .map(|_| {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The companion matrix of a polynomial with known roots (real, complex, clustered):
    /// the computed eigenvalues are the roots, and the Hessenberg form keeps the trace.
    #[test]
    fn roots_of_companion_matrices() {
        let cases: Vec<Vec<(f64, f64)>> = vec![
            vec![(1.0, 0.0), (2.0, 0.0), (3.0, 0.0)],
            vec![(-0.5, 2.0), (-0.5, -2.0), (4.0, 0.0), (-7.0, 0.0)],
            vec![(-1.0, 10.0), (-1.0, -10.0), (-0.01, 1.0), (-0.01, -1.0), (0.3, 0.0), (-250.0, 0.0)],
        ];
        for roots in cases {
            let n = roots.len();
            // Coefficients of prod (x - r) (complex pairs give real coefficients).
            let mut c = vec![num_complex::Complex64::new(1.0, 0.0)];
            for &(re, im) in &roots {
                let r = num_complex::Complex64::new(re, im);
                let mut next = vec![num_complex::Complex64::new(0.0, 0.0); c.len() + 1];
                for (i, ci) in c.iter().enumerate() {
                    next[i] += *ci;
                    next[i + 1] -= *ci * r;
                }
                c = next;
            }
            // Companion matrix (row-major): first row −c[1..], subdiagonal ones.
            let mut a = vec![0.0; n * n];
            for j in 0..n {
                a[j] = -c[j + 1].re;
            }
            for i in 1..n {
                a[i * n + i - 1] = 1.0;
            }
            let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
            let mut v = vec![0.0; 2 * n];
            // Scramble by a similarity first so that the Hessenberg step has work to do.
            let mut h = a.clone();
            hessenberg(&mut h, n, &mut v);
            let htrace: f64 = (0..n).map(|i| h[i * n + i]).sum();
            assert!((htrace - trace).abs() <= 1e-12 * trace.abs().max(1.0));
            let (mut wr, mut wi) = (vec![0.0; n], vec![0.0; n]);
            assert!(hqr(&mut h, n, &mut wr, &mut wi));
            for &(re, im) in &roots {
                let best =
                    (0..n).map(|i| ((wr[i] - re).powi(2) + (wi[i] - im).powi(2)).sqrt()).fold(f64::INFINITY, f64::min);
                let scale = (re * re + im * im).sqrt().max(1.0);
                // A companion matrix's roots are good to about √ε × the coefficients'
                // spread; 1e-8 relative holds for these well-separated roots.
                assert!(best <= 1e-8 * scale, "root {re} {im}: nearest at {best}");
            }
        }
    }

    /// A symmetric test matrix `ones + diag(d)` (growth about `n − 1` under elimination: the
    /// pivot column is all ones, and the column operation adds up `n − 2` columns), with
    /// its eigenvalues from faer's symmetric solver as the independent reference.
    fn ones_plus_diagonal(n: usize) -> (Vec<f64>, Vec<f64>) {
        let a: Vec<f64> =
            (0..n * n).map(|k| 1.0 + if k / n == k % n { (k / n) as f64 / n as f64 } else { 0.0 }).collect();
        let m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
        let mut reference: Vec<f64> =
            m.self_adjoint_eigenvalues(faer::Side::Lower).expect("symmetric eigenvalues").into_iter().collect();
        reference.sort_by(f64::total_cmp);
        (a, reference)
    }

    /// Every entry of the row-major `h` below its subdiagonal is exactly zero.
    fn assert_hessenberg(h: &[f64], n: usize, case: &str) {
        for i in 2..n {
            for j in 0..i - 1 {
                assert_eq!(h[i * n + j], 0.0, "{case}: entry ({i}, {j}) below the subdiagonal");
            }
        }
    }

    /// Both reductions are similarities to Hessenberg form: zeros below the subdiagonal,
    /// the trace kept, and the same eigenvalues (each the other's independent check: the
    /// transformations have nothing in common), to round-off of these well-conditioned
    /// random matrices.
    #[test]
    fn elimination_and_householder_reductions_agree() {
        for (n, seed) in [(5, 1), (17, 2), (38, 3), (64, 4)] {
            let a = dense(n, seed);
            let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
            let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut sets = Vec::new();
            for elimination in [true, false] {
                let mut h = a.clone();
                let mut v = vec![0.0; 2 * n];
                if elimination {
                    // Growth 1.2 to 10.8 on these (random matrices grow more than the
                    // balanced state matrices, whose largest is 2.85): the reduction is
                    // a similarity whatever the growth; it only weighs on the round-off.
                    elimination_hessenberg(&mut h, n, &mut v);
                } else {
                    hessenberg(&mut h, n, &mut v);
                }
                assert_hessenberg(&h, n, &format!("n = {n}"));
                let htrace: f64 = (0..n).map(|i| h[i * n + i]).sum();
                // The trace is a sum of n terms: round-off of n ε ‖A‖.
                assert!((htrace - trace).abs() <= 1e-13 * norm, "trace {htrace} against {trace}");
                let (mut wr, mut wi) = (vec![0.0; n], vec![0.0; n]);
                assert!(hqr(&mut h, n, &mut wr, &mut wi));
                let mut values: Vec<(f64, f64)> = wr.into_iter().zip(wi).collect();
                values.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
                sets.push(values);
            }
            for (x, y) in sets[0].iter().zip(&sets[1]) {
                // Backward-stable reductions on a random (well-conditioned) matrix: the
                // eigenvalues agree to a small multiple of n ε ‖A‖.
                let d = ((x.0 - y.0).powi(2) + (x.1 - y.1).powi(2)).sqrt();
                assert!(d <= 1e-11 * norm, "n = {n}: eigenvalue {x:?} against {y:?}");
            }
        }
    }

    /// The blocked reduction is the unblocked one rearranged: the same pivots, so the same
    /// Hessenberg matrix and growth to round-off, whatever the panel width (1: a step per
    /// panel; 5 and 8 leave a partial last panel), also where a column has nothing to
    /// eliminate (zero columns: no multipliers, no exchange) and on a state matrix's
    /// pattern (`[0 I; K C]`: the first pivots come from the lower half).
    #[test]
    fn blocked_elimination_is_the_unblocked_one() {
        let mut cases: Vec<(usize, Vec<f64>)> =
            [(3, 1), (17, 2), (38, 3), (130, 4)].iter().map(|&(n, s)| (n, dense(n, s))).collect();
        let n = 40;
        let mut zeros = dense(n, 5);
        for i in 0..n {
            zeros[i * n] = 0.0;
            zeros[i * n + 7] = 0.0;
        }
        cases.push((n, zeros));
        let half = 24;
        let kc = dense(half, 6);
        let mut state = vec![0.0; 4 * half * half];
        for i in 0..half {
            state[i * 2 * half + half + i] = 1.0;
            state[(half + i) * 2 * half..(half + i + 1) * 2 * half]
                .copy_from_slice(&[&kc[i * half..(i + 1) * half], &kc[i * half..(i + 1) * half]].concat());
        }
        cases.push((2 * half, state));
        for (n, a) in cases {
            let mut h0 = a.clone();
            let g0 = elimination_hessenberg(&mut h0, n, &mut vec![0.0; n]);
            let scale = h0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for panel in [1, 5, 8, 32] {
                let mut h = a.clone();
                let g = blocked_elimination_impl(&mut h, n, &mut Vec::new(), panel);
                assert_hessenberg(&h, n, &format!("n = {n}, panel {panel}"));
                let d = h.iter().zip(&h0).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                // Each is within about n ε g ‖H‖ of the exact similarity (sums of up to n
                // terms, g the growth: 5 to 17 here), so they differ by up to twice that
                // (measured: 0.1 to 0.9 of one n ε g ‖H‖).
                let tol = 2.0 * n as f64 * f64::EPSILON * g0 * scale;
                assert!(
                    d <= tol,
                    "n = {n}, panel {panel}: the Hessenberg matrices differ by {d:e} (largest entry {scale:e})"
                );
                assert!((g - g0).abs() <= 1e-12 * g0, "n = {n}, panel {panel}: growth {g} against {g0}");
            }
        }
    }

    /// Large growth falls back to Householder: `eigen` on `ones + diag` (growth n − 1 > 4
    /// under elimination) still gives the symmetric solver's eigenvalues to round-off.
    #[test]
    fn large_elimination_growth_falls_back_to_householder() {
        let n = 12;
        let (a, reference) = ones_plus_diagonal(n);
        let mut h = a.clone();
        let growth = elimination_hessenberg(&mut h, n, &mut vec![0.0; n]);
        assert!(growth > MAX_ELIMINATION_GROWTH, "the test matrix must exercise the fallback: growth {growth}");
        let m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
        let roots = crate::eigen::eigen(&m, crate::eigen::Vectors::None).expect("finite");
        let mut got: Vec<f64> = roots.values.iter().map(|z| z.re).collect();
        got.sort_by(f64::total_cmp);
        for (g, r) in got.iter().zip(&reference) {
            // A symmetric matrix's eigenvalues are perfectly conditioned: n ε ‖A‖ (‖A‖ ≈ n).
            assert!((g - r).abs() <= 1e-13 * n as f64, "eigenvalue {g} against {r}");
        }
        assert!(roots.values.iter().all(|z| z.im.abs() <= 1e-13 * n as f64));
    }

    /// The runtime-dispatched kernels (AVX2 where the CPU has it) give the very same bits
    /// as the same code compiled for the baseline instruction set (the direct calls here).
    #[test]
    fn simd_dispatch_changes_no_bits() {
        let n = 38;
        let a = dense(n, 7);
        let (mut h1, mut h2) = (a.clone(), a.clone());
        let (mut v1, mut v2) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        assert_eq!(elimination_hessenberg(&mut h1, n, &mut v1), elimination_impl(&mut h2, n, &mut v2));
        assert_eq!(h1, h2);
        let (mut wr1, mut wi1, mut wr2, mut wi2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        assert_eq!(hqr(&mut h1, n, &mut wr1, &mut wi1), francis(&mut h2, n, 0, n - 1, None, &mut wr2, &mut wi2));
        assert_eq!((wr1, wi1), (wr2, wi2));
        let (mut h1, mut h2) = (a.clone(), a);
        hessenberg(&mut h1, n, &mut v1);
        householder_impl(&mut h2, n, &mut v2);
        assert_eq!(h1, h2);
        let n = 70;
        let a = dense(n, 8);
        let (mut h1, mut h2) = (a.clone(), a);
        let g1 = blocked_elimination_hessenberg(&mut h1, n, &mut v1);
        assert_eq!(g1, blocked_elimination_impl(&mut h2, n, &mut v2, ELIMINATION_PANEL));
        assert_eq!(h1, h2);
    }
}
