//! Adaptive Gauss–Kronrod (7–15) quadrature of vector-valued integrands, for band-limited
//! variances and as the independent check of the Lyapunov variances.
//!
//! The rule is QUADPACK's `qk15` (Piessens et al., 1983): the 15-point Kronrod extension
//! of the 7-point Gauss rule, exact for polynomials of degree 22 (Gauss: 13); the
//! difference of the two is the error estimate. Intervals are bisected globally, the one
//! with the largest estimated error first, until every component meets its tolerance.

/// Kronrod abscissae on `[-1, 1]` (non-negative half, descending; the last is 0).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights for the abscissae `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// The result of an adaptive integration.
#[derive(Clone, Debug, PartialEq)]
pub struct Integral {
    /// The integral of each component.
    pub value: Vec<f64>,
    /// The estimated absolute error of each component.
    pub error: Vec<f64>,
    /// Whether every component met its tolerance within the interval budget.
    pub converged: bool,
    /// Number of integrand evaluations.
    pub evaluations: usize,
}

/// Tolerances and budget of [`integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance per component (default 1e-8: two orders below the 1e-6 that the
    /// variance checks need; the summed error estimate has a round-off floor near 1e-9
    /// on lightly damped models, measured on the fighter wing).
    pub relative: f64,
    /// Most subintervals (default 4000, i.e. 60,000 evaluations).
    pub max_intervals: usize,
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance { relative: 1e-8, max_intervals: 4000 }
    }
}

struct Piece {
    lo: f64,
    hi: f64,
    value: Vec<f64>,
    error: Vec<f64>,
}

fn kronrod(f: &mut dyn FnMut(f64) -> Vec<f64>, lo: f64, hi: f64) -> Piece {
    let c = 0.5 * (lo + hi);
    let h = 0.5 * (hi - lo);
    let fc = f(c);
    let m = fc.len();
    let mut k: Vec<f64> = fc.iter().map(|v| v * WGK[7]).collect();
    let mut g: Vec<f64> = fc.iter().map(|v| v * WG[3]).collect();
    for (j, (&x, &wk)) in XGK.iter().zip(&WGK).enumerate().take(7) {
        let (f1, f2) = (f(c - h * x), f(c + h * x));
        for i in 0..m {
            let s = f1[i] + f2[i];
            k[i] += wk * s;
            if j % 2 == 1 {
                g[i] += WG[j / 2] * s;
            }
        }
    }
    let value: Vec<f64> = k.iter().map(|v| v * h).collect();
    let error = k.iter().zip(&g).map(|(a, b)| ((a - b) * h).abs()).collect();
    Piece { lo, hi, value, error }
}

/// `∫ f` over `[lo, hi]` split first at `breaks` (points inside the interval where `f`
/// has sharp features, e.g. resonance frequencies), for `f` returning `m` components.
pub fn integrate(f: &mut dyn FnMut(f64) -> Vec<f64>, lo: f64, hi: f64, breaks: &[f64], tol: Tolerance) -> Integral {
    assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "integrate: bad interval [{lo}, {hi}]");
    let mut points: Vec<f64> = breaks.iter().copied().filter(|b| *b > lo && *b < hi).collect();
    points.sort_by(f64::total_cmp);
    points.dedup();
    let mut edges = vec![lo];
    edges.extend(points);
    edges.push(hi);
    let mut pieces: Vec<Piece> = edges.windows(2).filter(|w| w[1] > w[0]).map(|w| kronrod(f, w[0], w[1])).collect();
    let mut evaluations = 15 * pieces.len();
    if pieces.is_empty() {
        let m = f(lo).len();
        return Integral { value: vec![0.0; m], error: vec![0.0; m], converged: true, evaluations: 1 };
    }
    let m = pieces[0].value.len();
    let totals = |pieces: &[Piece]| {
        let mut v = vec![0.0; m];
        let mut e = vec![0.0; m];
        for p in pieces {
            for i in 0..m {
                v[i] += p.value[i];
                e[i] += p.error[i];
            }
        }
        (v, e)
    };
    loop {
        let (value, error) = totals(&pieces);
        let scale: Vec<f64> = value.iter().map(|v| tol.relative * v.abs().max(f64::MIN_POSITIVE)).collect();
        let converged = error.iter().zip(&scale).all(|(e, s)| e <= s);
        if converged || pieces.len() >= tol.max_intervals {
            return Integral { value, error, converged, evaluations };
        }
        // Bisect every piece whose error exceeds its share of the tolerance (the
        // largest first when the budget runs short): O(N log N) work in all.
        let share = 1.0 / pieces.len() as f64;
        let weight = |p: &Piece| p.error.iter().zip(&scale).map(|(e, s)| e / s).fold(0.0, f64::max);
        let mut order: Vec<(f64, usize)> = pieces.iter().enumerate().map(|(i, p)| (weight(p), i)).collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0));
        let room = tol.max_intervals.saturating_sub(pieces.len()).max(1);
        let split: Vec<usize> = order.iter().filter(|(w, _)| *w > share).take(room).map(|(_, i)| *i).collect();
        let split = if split.is_empty() { vec![order[0].1] } else { split };
        let mut keep = vec![true; pieces.len()];
        let mut fresh = Vec::with_capacity(2 * split.len());
        for &i in &split {
            let p = &pieces[i];
            let mid = 0.5 * (p.lo + p.hi);
            if !(mid > p.lo && mid < p.hi) {
                // The interval cannot be split further: accept its estimate.
                pieces[i].error.iter_mut().for_each(|e| *e = 0.0);
                continue;
            }
            keep[i] = false;
            fresh.push(kronrod(f, p.lo, mid));
            fresh.push(kronrod(f, mid, p.hi));
            evaluations += 30;
        }
        let mut k = 0;
        pieces.retain(|_| {
            k += 1;
            keep[k - 1]
        });
        pieces.extend(fresh);
    }
}

/// `∫₀^∞ f(ω) dω` by the substitution `ω = c t/(1 − t)`, `t ∈ [0, 1)`, with the breaks
/// mapped; `c > 0` is the frequency scale (where the integrand's features are). The
/// integrand must decay faster than `1/ω` (as `|H|²` of a strictly proper output does).
pub fn integrate_half_line(f: &mut dyn FnMut(f64) -> Vec<f64>, c: f64, breaks: &[f64], tol: Tolerance) -> Integral {
    assert!(c > 0.0 && c.is_finite(), "integrate_half_line: scale {c}");
    let m = f(c).len();
    let mut g = |t: f64| {
        if t >= 1.0 {
            return vec![0.0; m];
        }
        let w = c * t / (1.0 - t);
        let jac = c / ((1.0 - t) * (1.0 - t));
        f(w).into_iter().map(|v| v * jac).collect()
    };
    let tb: Vec<f64> = breaks.iter().filter(|b| **b > 0.0 && b.is_finite()).map(|b| b / (b + c)).collect();
    integrate(&mut g, 0.0, 1.0, &tb, tol)
}
