//! The QR iteration of module `hqr` for larger matrices: shifts from **aggressive early
//! deflation** (Braman, Byers & Mathias, "The multishift QR algorithm. Part II: Aggressive
//! early deflation", SIAM J. Matrix Anal. Appl. 23, 2002; the scheme of LAPACK's `dlaqr0`
//! and `dlaqr3`), eigenvalues alone.
//!
//! Each iteration takes a trailing window of the active block, computes its real Schur
//! form `T = Vᵀ W V`, and reads from the "spike" `s Vᵀ e₁` (the window's coupling to the
//! rest, `s = h_(k,k−1)` at the window's top) which of `T`'s eigenvalues are already
//! converged: those whose spike entries are negligible deflate at once, often many per
//! iteration, long before a subdiagonal entry of `H` becomes small (the standard test of
//! [`crate::hqr::francis`]). The others are reordered to the top of `T` and serve as the
//! shifts of the next QR sweeps (several double steps in a row, one per pair). The window
//! is brought back to Hessenberg form and its transformation applied to the rows above it.
//!
//! Differences from LAPACK, all on the side of simplicity: the sweeps are consecutive
//! double steps ([`crate::hqr::double_step`]), not a chain of small bulges with
//! accumulated transformations; the blocks are reordered by the direct swapping of Bai &
//! Demmel (1993) through the QR factorization of `[−X; I]`, `X` the solution of the 2×2
//! Sylvester equation, rather than by `dlaexc`'s case-by-case reflectors.

use crate::hqr::{double_step, exceptional_shift, francis, sign, split_point, standardize};

/// The smallest matrix whose eigenvalues come from this module; below, the standard
/// double-shift iteration ([`crate::hqr::francis`]) alone. Measured (best of 30 solves of
/// the benches' synthetic aeroelastic matrices, 2-vCPU machine): the double-shift
/// iteration alone is faster up to 175 rows (0.59 against 0.70 ms at 80, 2.96 against
/// 3.11 ms at 150, 4.5 against 4.8–5.0 ms at 175), this module from 200 (5.8–6.0 against
/// 6.2–6.5 ms at 200, 11.0 against 12.2–12.8 ms at 250).
pub(crate) const AED_MIN_N: usize = 180;

/// Within the iteration, an active block below this size is finished by the double-shift
/// iteration (LAPACK's `NMIN`, 75; measured here against 120 and 190 as the threshold:
/// 16.1–17.1 ms at 300 rows for 75 and 120, 17.8 for 190).
const AED_TAIL_N: usize = 75;

/// An aggressive early deflation that deflates more than this percentage of its window
/// skips the QR sweep (LAPACK's `NIBBLE`).
const NIBBLE: usize = 50;

/// Iterations without a deflation after which the window doubles (LAPACK's `KEXNW`).
const KEXNW: usize = 5;

/// Iterations without a deflation after which the shifts are exceptional (LAPACK's
/// `KEXSH`).
const KEXSH: usize = 6;

/// The number of shifts per iteration for an active block of `nh` rows, made even
/// (LAPACK's `iparmq`): it also sizes the deflation window, up to 500 rows.
fn shifts_for(nh: usize) -> usize {
    let ns = if nh < 30 {
        2
    } else if nh < 60 {
        4
    } else if nh < 150 {
        10
    } else if nh < 590 {
        (nh / ((nh as f64).log2().round() as usize)).max(10)
    } else {
        64
    };
    (ns - ns % 2).max(2)
}

/// The eigenvalues of the row-major upper Hessenberg `n × n` matrix `h` (overwritten) into
/// `wr`, `wi`, as [`crate::hqr::hqr`] gives them; `false` when the iteration did not
/// converge in `30 max(10, n)` iterations (LAPACK's limit). `work` is the workspace
/// (resized as needed, so a caller that keeps it allocates once). Runs under `pulp`'s
/// runtime SIMD dispatch, as module `hqr`'s kernels do.
pub(crate) fn multishift_qr(h: &mut [f64], n: usize, wr: &mut [f64], wi: &mut [f64], work: &mut Vec<f64>) -> bool {
    struct Op<'a>(&'a mut [f64], usize, &'a mut [f64], &'a mut [f64], &'a mut Vec<f64>);
    impl pulp::WithSimd for Op<'_> {
        type Output = bool;
        #[inline(always)]
        fn with_simd<S: pulp::Simd>(self, _: S) -> bool {
            let Op(h, n, wr, wi, work) = self;
            multishift(h, n, wr, wi, work)
        }
    }
    pulp::Arch::new().dispatch(Op(h, n, wr, wi, work))
}

#[inline(always)]
fn multishift(h: &mut [f64], n: usize, wr: &mut [f64], wi: &mut [f64], work: &mut Vec<f64>) -> bool {
    assert!(h.len() == n * n && wr.len() >= n && wi.len() >= n && n >= 4, "multishift: shapes");
    let nwmax = (n - 1) / 3;
    let nsmax = ((n - 3) / 6).max(2);
    // T, V, a Householder vector and a row.
    work.resize(2 * nwmax * nwmax + 2 * nwmax, 0.0);
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += h[i * n + j].abs();
        }
    }
    let itmax = 30 * n.max(10);
    let (mut kbot, mut ndfl, mut it, mut nw) = (n as isize - 1, 1, 0, 0);
    while kbot >= 0 {
        let kb = kbot as usize;
        let ktop = split_point(h, n, 0, kb, anorm);
        let nh = kb + 1 - ktop;
        if nh < AED_TAIL_N {
            if !francis(h, n, ktop, kb, None, wr, wi) {
                return false;
            }
            kbot = ktop as isize - 1;
            ndfl = 1;
            continue;
        }
        it += 1;
        if it > itmax {
            return false;
        }
        // The window: LAPACK's size, doubled after KEXNW iterations without a deflation,
        // one row more where that keeps a small subdiagonal entry out of it.
        let nwr = shifts_for(nh).min(nwmax);
        let nwupbd = nh.min(nwmax);
        nw = if ndfl < KEXNW { nwupbd.min(nwr) } else { nwupbd.min(2 * nw) };
        if nw < nwmax {
            if nw + 1 >= nh {
                nw = nh.min(nwmax);
            } else {
                let kwtop = kb + 1 - nw;
                if h[kwtop * n + kwtop - 1].abs() > h[(kwtop - 1) * n + kwtop - 2].abs() {
                    nw += 1;
                }
            }
        }
        let (ld, ls) = early_deflation(h, n, ktop, kb, nw, wr, wi, work);
        kbot = kb as isize - ld as isize;
        ndfl = if ld > 0 { 1 } else { ndfl + 1 };
        let remaining = (kbot + 1 - ktop as isize).max(0) as usize;
        if !(ld == 0 || (100 * ld <= nw * NIBBLE && remaining > AED_TAIL_N.min(nwmax))) {
            continue;
        }
        let kb = kbot as usize;
        let mut ns = shifts_for(nh).min(nsmax).min((kb - ktop).max(2));
        ns -= ns % 2;
        let ks;
        if ndfl % KEXSH == 0 {
            // Exceptional shifts, from the trailing subdiagonal entries.
            ks = kb + 1 - ns;
            let mut i = kb;
            while i > ks && i >= ktop + 2 {
                store_exceptional_shift(h, n, i, wr, wi);
                i -= 2;
            }
        } else if ls >= ns / 2 && ls >= 2 {
            // The undeflated eigenvalues of the window, the ones nearest its bottom.
            ks = kb + 1 - ls.min(ns);
        } else {
            // Too few: the eigenvalues of the trailing ns × ns block.
            ks = kb + 1 - ns;
            let t = &mut work[..ns * ns];
            for i in 0..ns {
                for j in 0..ns {
                    t[i * ns + j] = if j + 1 >= i { h[(ks + i) * n + ks + j] } else { 0.0 };
                }
            }
            if !francis(t, ns, 0, ns - 1, None, &mut wr[ks..=kb], &mut wi[ks..=kb]) {
                store_exceptional_shift(h, n, kb, wr, wi);
            }
        }
        sweeps(h, n, ktop, kb, (&wr[ks..=kb], &wi[ks..=kb]), anorm);
    }
    true
}

/// The exceptional shift pair at row `i` ([`exceptional_shift`]) written to `wr, wi` at
/// `i − 1, i` as the conjugate pair `x ± i √(−w)` that [`sweeps`] reads back as `(x, x, w)`.
#[inline(always)]
fn store_exceptional_shift(h: &[f64], n: usize, i: usize, wr: &mut [f64], wi: &mut [f64]) {
    let (x, _, w) = exceptional_shift(h, n, i);
    let im = (-w).sqrt();
    (wr[i - 1], wi[i - 1], wr[i], wi[i]) = (x, -im, x, im);
}

/// Double QR steps on the active block `ktop..=kbot`, one for each pair of the shifts
/// `(wr, wi)` (complex pairs adjacent; a lone real shift is used twice), each on the
/// lowest unreduced block that remains.
#[inline(always)]
fn sweeps(h: &mut [f64], n: usize, ktop: usize, kbot: usize, (wr, wi): (&[f64], &[f64]), anorm: f64) {
    let last = wr.len() - 1;
    let mut i = 0;
    while i <= last {
        let shift = if wi[i] != 0.0 {
            let step = if i < last && wi[i + 1] == -wi[i] { 2 } else { 1 };
            let shift = (wr[i], wr[i], -wi[i] * wi[i]);
            i += step;
            shift
        } else if i < last && wi[i + 1] == 0.0 {
            i += 2;
            (wr[i - 2], wr[i - 1], 0.0)
        } else {
            i += 1;
            (wr[i - 1], wr[i - 1], 0.0)
        };
        let l = split_point(h, n, ktop, kbot, anorm);
        if kbot < l + 2 {
            return;
        }
        double_step(h, n, l, kbot, shift, None);
    }
}

/// Aggressive early deflation on the trailing `nw × nw` window of the active block
/// `ktop..=kbot` of `h` (row length `n`). Returns `(ld, ls)`: `ld` eigenvalues deflated,
/// written to `wr, wi[kbot+1−ld..=kbot]`, and `ls` undeflated eigenvalues of the window,
/// written to the `ls` places above them, for shifts. `h` is updated only when something
/// deflated (or the window is the whole active block).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn early_deflation(
    h: &mut [f64],
    n: usize,
    ktop: usize,
    kbot: usize,
    nw: usize,
    wr: &mut [f64],
    wi: &mut [f64],
    work: &mut [f64],
) -> (usize, usize) {
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let kwtop = kbot + 1 - nw;
    let s = if kwtop == ktop { 0.0 } else { h[kwtop * n + kwtop - 1] };
    let (t, rest) = work.split_at_mut(nw * nw);
    let (v, rest) = rest.split_at_mut(nw * nw);
    let (u, rest) = rest.split_at_mut(nw);
    let row = &mut rest[..nw];
    for i in 0..nw {
        for j in 0..nw {
            t[i * nw + j] = if j + 1 >= i { h[(kwtop + i) * n + kwtop + j] } else { 0.0 };
            v[i * nw + j] = if i == j { 1.0 } else { 0.0 };
        }
    }
    if !francis(t, nw, 0, nw - 1, Some(v), &mut wr[kwtop..=kbot], &mut wi[kwtop..=kbot]) {
        return (0, 0);
    }
    // From the bottom: a block deflates when its spike entries are negligible; one that
    // does not is moved to the top of those checked, out of the way.
    let (mut ns, mut ilst) = (nw, 0);
    while ilst < ns {
        let two = ns >= 2 && t[(ns - 1) * nw + ns - 2] != 0.0;
        if !two {
            let mut near = t[(ns - 1) * nw + ns - 1].abs();
            if near == 0.0 {
                near = s.abs();
            }
            if (s * v[ns - 1]).abs() <= smlnum.max(ulp * near) {
                ns -= 1;
            } else {
                move_block(t, nw, v, ns - 1, ilst);
                ilst += 1;
            }
        } else {
            let mut near = t[(ns - 1) * nw + ns - 1].abs()
                + t[(ns - 1) * nw + ns - 2].abs().sqrt() * t[(ns - 2) * nw + ns - 1].abs().sqrt();
            if near == 0.0 {
                near = s.abs();
            }
            if (s * v[ns - 1]).abs().max((s * v[ns - 2]).abs()) <= smlnum.max(ulp * near) {
                ns -= 2;
            } else {
                move_block(t, nw, v, ns - 2, ilst);
                ilst += 2;
            }
        }
    }
    // The window's eigenvalues, from the (standardized) blocks of T.
    let mut i = 0;
    while i < nw {
        if i + 1 < nw && t[(i + 1) * nw + i] != 0.0 {
            let im = t[i * nw + i + 1].abs().sqrt() * t[(i + 1) * nw + i].abs().sqrt();
            (wr[kwtop + i], wi[kwtop + i]) = (t[i * nw + i], -im);
            (wr[kwtop + i + 1], wi[kwtop + i + 1]) = (t[(i + 1) * nw + i + 1], im);
            i += 2;
        } else {
            (wr[kwtop + i], wi[kwtop + i]) = (t[i * nw + i], 0.0);
            i += 1;
        }
    }
    if ns == nw && s != 0.0 {
        // Nothing deflated: H stays as it was; the eigenvalues serve as shifts.
        return (0, ns);
    }
    if s != 0.0 {
        let mut spike = 0.0;
        if ns > 0 {
            // The spike's undeflated part onto its first entry by a reflector, then T's
            // leading ns × ns block back to Hessenberg form; V accumulates both.
            for i in 0..ns {
                u[i] = s * v[i];
            }
            let (beta, tau) = reflector(&mut u[..ns]);
            spike = beta;
            if tau != 0.0 {
                reflect_rows(t, nw, 0, &u[..ns], tau, 0, row);
                reflect_columns(t, nw, 0, ns, 0, &u[..ns], tau);
                reflect_columns(v, nw, 0, nw, 0, &u[..ns], tau);
            }
            for k in 0..ns.saturating_sub(2) {
                let m = ns - k - 1;
                for i in 0..m {
                    u[i] = t[(k + 1 + i) * nw + k];
                }
                let (beta, tau) = reflector(&mut u[..m]);
                if tau != 0.0 {
                    reflect_rows(t, nw, k + 1, &u[..m], tau, k + 1, row);
                    reflect_columns(t, nw, 0, ns, k + 1, &u[..m], tau);
                    reflect_columns(v, nw, 0, nw, k + 1, &u[..m], tau);
                }
                t[(k + 1) * nw + k] = beta;
                for i in k + 2..ns {
                    t[i * nw + k] = 0.0;
                }
            }
        }
        h[kwtop * n + kwtop - 1] = spike;
    }
    for i in 0..nw {
        for j in i.saturating_sub(1)..nw {
            h[(kwtop + i) * n + kwtop + j] = t[i * nw + j];
        }
    }
    // The rows of the active block above the window: H₁₂ ← H₁₂ V.
    for r in ktop..kwtop {
        let hr = &mut h[r * n + kwtop..r * n + kbot + 1];
        row.fill(0.0);
        for (x, vk) in hr.iter().zip(v.chunks_exact(nw)) {
            for (y, w) in row.iter_mut().zip(vk) {
                *y += x * w;
            }
        }
        hr.copy_from_slice(row);
    }
    (nw - ns, ns)
}

/// The Householder reflector `P = I − τ u uᵀ` with `P x = β e₁` (LAPACK's `dlarfg`): `x` is
/// overwritten by `u` (`u₀ = 1`); returns `(β, τ)`, `τ = 0` when `x` is already a multiple of
/// `e₁`.
fn reflector(x: &mut [f64]) -> (f64, f64) {
    let alpha = x[0];
    let xnorm = x[1..].iter().fold(0.0f64, |a, &b| a.hypot(b));
    x[0] = 1.0;
    if xnorm == 0.0 {
        return (alpha, 0.0);
    }
    let beta = -sign(alpha.hypot(xnorm), alpha);
    let tau = (beta - alpha) / beta;
    let scale = 1.0 / (alpha - beta);
    for y in &mut x[1..] {
        *y *= scale;
    }
    (beta, tau)
}

/// `A ← P A` on rows `r0..r0+len(u)` and columns `c0..n` of the row-major square `a`.
#[inline(always)]
fn reflect_rows(a: &mut [f64], n: usize, r0: usize, u: &[f64], tau: f64, c0: usize, f: &mut [f64]) {
    let f = &mut f[c0..n];
    f.fill(0.0);
    for (i, ui) in u.iter().enumerate() {
        for (fj, x) in f.iter_mut().zip(&a[(r0 + i) * n + c0..(r0 + i + 1) * n]) {
            *fj += ui * x;
        }
    }
    for (i, ui) in u.iter().enumerate() {
        let g = tau * ui;
        for (x, fj) in a[(r0 + i) * n + c0..(r0 + i + 1) * n].iter_mut().zip(f.iter()) {
            *x -= g * fj;
        }
    }
}

/// `A ← A P` on rows `r0..r1` and columns `c0..c0+len(u)` of the row-major `a` (row length
/// `n`).
#[inline(always)]
fn reflect_columns(a: &mut [f64], n: usize, r0: usize, r1: usize, c0: usize, u: &[f64], tau: f64) {
    for row in a[r0 * n..r1 * n].chunks_exact_mut(n) {
        let x = &mut row[c0..c0 + u.len()];
        let d: f64 = x.iter().zip(u).map(|(a, b)| a * b).sum::<f64>() * tau;
        for (y, ui) in x.iter_mut().zip(u) {
            *y -= d * ui;
        }
    }
}

/// Moves the diagonal block of the standardized quasi-triangular `t` (square, row length
/// `n`) that starts at row `ifst` up to row `ilst` (a block boundary above it) by swaps with
/// the blocks above (LAPACK's `dtrexc`), `v` accumulating. Stops early where a swap would
/// not be stable or the block splits; `t` stays a valid Schur form either way.
fn move_block(t: &mut [f64], n: usize, v: &mut [f64], ifst: usize, ilst: usize) {
    let size = |t: &[f64], j: usize| if j + 1 < n && t[(j + 1) * n + j] != 0.0 { 2 } else { 1 };
    let mut here = ifst;
    let nb = size(t, here);
    while here > ilst {
        let above = if here >= 2 && t[(here - 1) * n + here - 2] != 0.0 { 2 } else { 1 };
        if here < ilst + above {
            return;
        }
        if !swap_blocks(t, n, v, here - above, above, nb) {
            return;
        }
        here -= above;
        if size(t, here) != nb {
            return;
        }
    }
}

/// Swaps the adjacent diagonal blocks `T₁₁` (`n1 × n1` at row `j`) and `T₂₂` (`n2 × n2`
/// below it) of the standardized quasi-triangular `t` by an orthogonal similarity, `v`
/// accumulating (Bai & Demmel, "On swapping diagonal blocks in real Schur form", Linear
/// Algebra Appl. 186, 1993): with `T₁₁ X − X T₂₂ = T₁₂`, the columns of `[−X; I]` span the
/// invariant subspace of `T₂₂`'s eigenvalues, so the orthogonal factor `Q` of their QR
/// factorization brings them to the top. `false`, and `t` unchanged, when the swapped
/// block's coupling back `(Qᵀ D Q)₂₁` exceeds `10 ε ‖D‖` (the swap would not be stable).
fn swap_blocks(t: &mut [f64], n: usize, v: &mut [f64], j: usize, n1: usize, n2: usize) -> bool {
    let m = n1 + n2;
    let mut d = [[0.0f64; 4]; 4];
    let mut dnorm = 0.0f64;
    for r in 0..m {
        for c in 0..m {
            d[r][c] = t[(j + r) * n + j + c];
            dnorm = dnorm.max(d[r][c].abs());
        }
    }
    let thresh = (10.0 * f64::EPSILON * dnorm).max(f64::MIN_POSITIVE / f64::EPSILON);
    let x = sylvester(&d, n1, n2);
    // M = [−X; I] (m × n2); Q = H₀ H₁ from its Householder QR.
    let mut mm = [[0.0f64; 2]; 4];
    for r in 0..n1 {
        for c in 0..n2 {
            mm[r][c] = -x[r][c];
        }
    }
    for c in 0..n2 {
        mm[n1 + c][c] = 1.0;
    }
    let mut q = [[0.0f64; 4]; 4];
    for (i, row) in q.iter_mut().enumerate().take(m) {
        row[i] = 1.0;
    }
    for c in 0..n2 {
        let mut u = [0.0f64; 4];
        for r in c..m {
            u[r - c] = mm[r][c];
        }
        let (_, tau) = reflector(&mut u[..m - c]);
        if tau == 0.0 {
            continue;
        }
        // M ← H M (the later columns), Q ← Q H.
        for cc in c + 1..n2 {
            let dot: f64 = (c..m).map(|r| u[r - c] * mm[r][cc]).sum::<f64>() * tau;
            for r in c..m {
                mm[r][cc] -= dot * u[r - c];
            }
        }
        for row in q.iter_mut().take(m) {
            let dot: f64 = (c..m).map(|r| row[r] * u[r - c]).sum::<f64>() * tau;
            for r in c..m {
                row[r] -= dot * u[r - c];
            }
        }
    }
    // Tentatively on D: Qᵀ D Q, and the test.
    let mut dq = [[0.0f64; 4]; 4];
    for r in 0..m {
        for c in 0..m {
            dq[r][c] = (0..m).map(|k| d[r][k] * q[k][c]).sum();
        }
    }
    for r in n2..m {
        for c in 0..n2 {
            let e: f64 = (0..m).map(|k| q[k][r] * dq[k][c]).sum();
            if e.abs() > thresh || e.is_nan() {
                return false;
            }
        }
    }
    // Accepted: rows j..j+m (columns j..n) by Qᵀ, columns j..j+m (rows 0..j+m) and V by Q.
    for c in j..n {
        let mut col = [0.0f64; 4];
        for r in 0..m {
            col[r] = (0..m).map(|k| q[k][r] * t[(j + k) * n + c]).sum();
        }
        for r in 0..m {
            t[(j + r) * n + c] = col[r];
        }
    }
    for row in t[..(j + m) * n].chunks_exact_mut(n).chain(v.chunks_exact_mut(n)) {
        let mut out = [0.0f64; 4];
        for (c, o) in out.iter_mut().enumerate().take(m) {
            *o = (0..m).map(|k| row[j + k] * q[k][c]).sum();
        }
        row[j..j + m].copy_from_slice(&out[..m]);
    }
    for r in n2..m {
        for c in 0..n2 {
            t[(j + r) * n + j + c] = 0.0;
        }
    }
    if n2 == 2 {
        standardize(t, n, j, v);
    }
    if n1 == 2 {
        standardize(t, n, j + n2, v);
    }
    true
}

/// The solution `X` (`n1 × n2`) of `T₁₁ X − X T₂₂ = T₁₂` for the blocks of the `m × m`
/// (`m = n1 + n2`) leading part of `d`, by Gaussian elimination with complete pivoting on
/// its Kronecker form (at most 4 × 4; LAPACK's `dlasy2`), a pivot below `ε` times the
/// largest entry replaced by that bound (nearly equal eigenvalues: `X` large, and the swap
/// then fails its stability test rather than dividing by zero).
fn sylvester(d: &[[f64; 4]; 4], n1: usize, n2: usize) -> [[f64; 2]; 2] {
    let nk = n1 * n2;
    let mut k = [[0.0f64; 4]; 4];
    let mut b = [0.0f64; 4];
    for c in 0..n2 {
        for r in 0..n1 {
            let row = c * n1 + r;
            b[row] = d[r][n1 + c];
            for kk in 0..n1 {
                k[row][c * n1 + kk] += d[r][kk];
            }
            for kk in 0..n2 {
                k[row][kk * n1 + r] -= d[n1 + kk][n1 + c];
            }
        }
    }
    let kmax = k.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
    let smin = (f64::EPSILON * kmax).max(f64::MIN_POSITIVE / f64::EPSILON);
    let mut perm = [0usize, 1, 2, 3];
    for step in 0..nk {
        let (mut pi, mut pj, mut best) = (step, step, -1.0);
        for (i, ki) in k.iter().enumerate().take(nk).skip(step) {
            for (jj, x) in ki.iter().enumerate().take(nk).skip(step) {
                if x.abs() > best {
                    (pi, pj, best) = (i, jj, x.abs());
                }
            }
        }
        k.swap(step, pi);
        b.swap(step, pi);
        for row in k.iter_mut() {
            row.swap(step, pj);
        }
        perm.swap(step, pj);
        if k[step][step].abs() < smin {
            k[step][step] = smin;
        }
        for i in step + 1..nk {
            let f = k[i][step] / k[step][step];
            for jj in step..nk {
                k[i][jj] -= f * k[step][jj];
            }
            b[i] -= f * b[step];
        }
    }
    let mut y = [0.0f64; 4];
    for i in (0..nk).rev() {
        let s: f64 = (i + 1..nk).map(|jj| k[i][jj] * y[jj]).sum();
        y[i] = (b[i] - s) / k[i][i];
    }
    let mut x = [[0.0f64; 2]; 2];
    for (i, &p) in perm.iter().enumerate().take(nk) {
        x[p % n1][p / n1] = y[i];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::hqr::dense;

    fn matmul(a: &[f64], b: &[f64], n: usize) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..n {
                for j in 0..n {
                    c[i * n + j] += a[i * n + k] * b[k * n + j];
                }
            }
        }
        c
    }

    fn transpose(a: &[f64], n: usize) -> Vec<f64> {
        (0..n * n).map(|k| a[(k % n) * n + k / n]).collect()
    }

    /// `‖V T Vᵀ − A‖_max` and `‖Vᵀ V − I‖_max`.
    fn schur_residuals(a: &[f64], t: &[f64], v: &[f64], n: usize) -> (f64, f64) {
        let back = matmul(&matmul(v, t, n), &transpose(v, n), n);
        let r = back.iter().zip(a).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let vtv = matmul(&transpose(v, n), v, n);
        let o = (0..n * n).fold(0.0f64, |m, k| m.max((vtv[k] - if k / n == k % n { 1.0 } else { 0.0 }).abs()));
        (r, o)
    }

    /// The Schur form of [`francis`] and the swaps of [`swap_blocks`] are orthogonal
    /// similarities (`V T Vᵀ = A`, `VᵀV = I` to round-off: `n ε` times the norm, here
    /// 1e-13 for these 12- to 40-row matrices of unit entries), `T` is quasi-triangular with
    /// standard 2×2 blocks, and a swap exchanges the blocks' eigenvalues.
    #[test]
    fn schur_form_and_block_swaps_are_similarities() {
        for (n, seed) in [(12, 11), (25, 12), (40, 13)] {
            let a = dense(n, seed);
            let mut h = a.clone();
            crate::hqr::hessenberg(&mut h, n, &mut vec![0.0; 2 * n]);
            // Householder's Q is not kept: check T against the Hessenberg matrix instead.
            let hess = h.clone();
            let mut v: Vec<f64> = (0..n * n).map(|k| if k / n == k % n { 1.0 } else { 0.0 }).collect();
            let (mut wr, mut wi) = (vec![0.0; n], vec![0.0; n]);
            assert!(francis(&mut h, n, 0, n - 1, Some(&mut v), &mut wr, &mut wi));
            let (r, o) = schur_residuals(&hess, &h, &v, n);
            assert!(r <= 1e-13 && o <= 1e-13, "n = {n}: residual {r:e}, orthogonality {o:e}");
            let standard = |t: &[f64]| {
                for i in 1..n {
                    for j in 0..i - 1 {
                        assert_eq!(t[i * n + j], 0.0, "below the subdiagonal at ({i}, {j})");
                    }
                    if t[i * n + i - 1] != 0.0 {
                        assert!(i + 1 >= n || t[(i + 1) * n + i] == 0.0, "two consecutive subdiagonal entries at {i}");
                        assert_eq!(t[i * n + i], t[(i - 1) * n + i - 1], "2×2 block at {i}: unequal diagonal");
                        assert!(t[i * n + i - 1] * t[(i - 1) * n + i] < 0.0, "2×2 block at {i}: real eigenvalues");
                    }
                }
            };
            standard(&h);
            // Every swap of adjacent blocks, top to bottom.
            let mut j = 0;
            let mut swaps = 0;
            while j + 1 < n {
                let n1 = if t_sub(&h, n, j) { 2 } else { 1 };
                if j + n1 >= n {
                    break;
                }
                let n2 = if t_sub(&h, n, j + n1) { 2 } else { 1 };
                let before: Vec<f64> = (0..n1).map(|i| h[(j + i) * n + j + i]).collect();
                if swap_blocks(&mut h, n, &mut v, j, n1, n2) {
                    swaps += 1;
                    standard(&h);
                    // T₁₁'s eigenvalues (real parts) are now below T₂₂'s.
                    let after: Vec<f64> = (0..n1).map(|i| h[(j + n2 + i) * n + j + n2 + i]).collect();
                    for (x, y) in before.iter().zip(&after) {
                        assert!((x - y).abs() <= 1e-12, "n = {n}, block at {j}: {x} became {y}");
                    }
                }
                j += n2;
            }
            assert!(swaps > n / 4, "n = {n}: only {swaps} swaps accepted");
            let (r, o) = schur_residuals(&hess, &h, &v, n);
            assert!(r <= 1e-13 && o <= 1e-13, "n = {n} after the swaps: residual {r:e}, orthogonality {o:e}");
        }
    }

    fn t_sub(t: &[f64], n: usize, j: usize) -> bool {
        j + 1 < n && t[(j + 1) * n + j] != 0.0
    }

    /// Each computed eigenvalue against the nearest unused one of `reference`, relative to
    /// `bound(reference value)`: the worst ratio.
    fn worst_ratio(wr: &[f64], wi: &[f64], reference: &[faer::c64], bound: impl Fn(usize) -> f64) -> f64 {
        let mut used = vec![false; reference.len()];
        let mut worst = 0.0f64;
        for (re, im) in wr.iter().zip(wi) {
            let z = faer::c64::new(*re, *im);
            let (j, d) = (0..reference.len())
                .filter(|&j| !used[j])
                .map(|j| (j, (reference[j] - z).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("as many references as eigenvalues");
            used[j] = true;
            worst = worst.max(d / bound(j));
        }
        worst
    }

    /// The iteration with early deflation against a second method, faer's dense solver, on
    /// the same Hessenberg matrices (random, 200 and 260 rows; not balanced: balancing a
    /// Hessenberg matrix grades it, and faer then loses three digits on these): every
    /// eigenvalue within the sum of the two backward-stable solvers' first-order bounds
    /// `2 κᵢ n ε ‖H‖_F`, `κᵢ = ‖uᵢ‖ ‖wᵢ‖` from faer's right eigenvectors `U` and the rows
    /// `wᵢ` of `U⁻¹`.
    #[test]
    fn early_deflation_agrees_with_faer_within_the_perturbation_bound() {
        use faer::linalg::solvers::Solve;
        for (n, seed) in [(200, 21), (260, 22)] {
            let mut h = dense(n, seed);
            crate::hqr::hessenberg(&mut h, n, &mut vec![0.0; 2 * n]);
            let m = faer::Mat::from_fn(n, n, |i, j| h[i * n + j]);
            let evd = m.eigen().expect("faer converges");
            let u = evd.U();
            let reference: Vec<faer::c64> = (0..n).map(|i| evd.S()[i]).collect();
            let w = u.partial_piv_lu().solve(faer::Mat::<faer::c64>::identity(n, n));
            let scale = 2.0 * n as f64 * f64::EPSILON * m.norm_l2();
            let kappa = |i: usize| {
                let nu = (0..n).map(|k| u[(k, i)].norm_sqr()).sum::<f64>().sqrt();
                let nw = (0..n).map(|k| w[(i, k)].norm_sqr()).sum::<f64>().sqrt();
                nu * nw * scale
            };
            let (mut wr, mut wi) = (vec![0.0; n], vec![0.0; n]);
            assert!(multishift(&mut h, n, &mut wr, &mut wi, &mut Vec::new()), "n = {n}: not converged");
            let worst = worst_ratio(&wr, &wi, &reference, kappa);
            eprintln!("{n} rows: the largest difference is {worst:.3} of the bound");
            assert!(worst < 1.0, "n = {n}: an eigenvalue differs by {worst} of its bound");
        }
    }

    /// The cyclic shift (ones on the subdiagonal and in the corner): eigenvalues the n-th
    /// roots of unity, all of one modulus — the case where the standard shifts stall and
    /// only the exceptional ones make progress. The matrix is normal, so each computed
    /// eigenvalue is within the backward error, a small multiple of `n ε` (1e-12 at 200 rows,
    /// 20 times `n ε`).
    #[test]
    fn roots_of_unity_of_the_cyclic_shift() {
        let n = 200;
        let mut h = vec![0.0; n * n];
        for i in 1..n {
            h[i * n + i - 1] = 1.0;
        }
        h[n - 1] = 1.0;
        let (mut wr, mut wi) = (vec![0.0; n], vec![0.0; n]);
        assert!(multishift(&mut h, n, &mut wr, &mut wi, &mut Vec::new()));
        let reference: Vec<faer::c64> =
            (0..n).map(|k| faer::c64::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64)).collect();
        let worst = worst_ratio(&wr, &wi, &reference, |_| 1e-12);
        assert!(worst < 1.0, "an eigenvalue differs by {:e}", worst * 1e-12);
    }

    /// The standard form of a 2×2 block keeps its eigenvalues (trace and determinant) and
    /// is a rotation (`G B' Gᵀ = B`), for real, complex, nearly equal and defective blocks.
    #[test]
    fn standard_blocks() {
        let cases = [
            [1.0, 2.0, 3.0, 4.0],
            [1.0, -2.0, 3.0, 1.0],
            [0.0, 1.0, -1.0, 0.0],
            [2.0, 1.0, 0.0, 2.0],
            [2.0, 0.0, 1.0, 2.0],
            [1.0, 1e-9, 1e-9, 1.0],
            [1.0, 3.0, -1e-17, 1.0],
            [-5.0, 7.0, -0.3, 2.0],
        ];
        for [a, b, c, d] in cases {
            let ([a2, b2, c2, d2], cs, sn) = crate::hqr::standard_block(a, b, c, d);
            assert!(c2 == 0.0 || (a2 == d2 && b2 * c2 < 0.0), "{:?} -> {:?}", [a, b, c, d], [a2, b2, c2, d2]);
            // G B' Gᵀ with G = [cs −sn; sn cs].
            let g = [[cs, -sn], [sn, cs]];
            let bp = [[a2, b2], [c2, d2]];
            let mut back = [[0.0; 2]; 2];
            for i in 0..2 {
                for j in 0..2 {
                    back[i][j] = (0..2).map(|k| (0..2).map(|l| g[i][k] * bp[k][l] * g[j][l]).sum::<f64>()).sum();
                }
            }
            let orig = [[a, b], [c, d]];
            for i in 0..2 {
                for j in 0..2 {
                    assert!((back[i][j] - orig[i][j]).abs() <= 1e-15 * 10.0, "{orig:?}: back {back:?}");
                }
            }
            assert!((cs * cs + sn * sn - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
    }
}
