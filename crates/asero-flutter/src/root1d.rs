//! The one bracketed 1-D root finder of the crate: Brent's method (Brent 1973,
//! *Algorithms for Minimization without Derivatives*, ch. 4), which combines bisection,
//! the secant step and inverse quadratic interpolation and never leaves its bracket.
//!
//! It refines the crossings of the p-k method ([`crate::pk`]: `Re p(s) = 0`), of the
//! k-method ([`crate::kmethod`]: `g(k) = 0`, and the speed match of a fixed-speed point)
//! and, as the fallback of the bordered-Newton refinement, those of the state-space search
//! (`Re λ(p) = 0`).

/// Most iterations of the p-k and k refinements (Brent's method needs at most about
/// `log2(range/tol)²` steps; 200 is never reached in practice).
pub(crate) const MAX_BRENT: usize = 200;

/// Where Brent's method stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Solution {
    /// The best abscissa (the end of the final bracket with the smaller `|f|`).
    pub x: f64,
    /// Whether the bracket reached the tolerance (or `f` was exactly zero) within the
    /// iteration limit.
    pub converged: bool,
}

/// Brent's method for a root of `f` in `[a, b]` with `f(a) f(b) ≤ 0` (`fa`, `fb` given),
/// to an interval of width `rel_tol · max(|a|, |b|)`, in at most `max_iterations`
/// evaluations of `f`. A non-finite `f` stops it: `None`.
pub(crate) fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    rel_tol: f64,
    max_iterations: usize,
) -> Option<Solution> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    let tol = rel_tol * a.abs().max(b.abs());
    for _ in 0..max_iterations {
        if (fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * tol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Some(Solution { x: b, converged: true });
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    Some(Solution { x: b, converged: false })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_converges_on_a_cubic() {
        let r = brent(|x| x * x * x - 2.0, 1.0, 2.0, -1.0, 6.0, 1e-14, MAX_BRENT).unwrap().x;
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
    }
}
