//! Realizations of the actuators (Eq. 6) and gust shaping filters (Eq. 8), and the
//! Lyapunov equation that gives the variance of a filter's output.

use asero_model::{Actuator, GustFilter};
use faer::Mat;
use faer::linalg::solvers::Solve;

/// A single-input filter in state-space form with the outputs Eq. (6)/(8) need:
/// `ẋ = A x + B u`, output `y = C0 x`, its derivative `ẏ = C1 x + D1 u`, and (for
/// actuators) the second derivative `ÿ = C2 x`.
#[derive(Clone, Debug)]
pub struct Realization {
    /// `A`, `n × n`.
    pub A: Mat<f64>,
    /// `B`, `n × 1`.
    pub B: Mat<f64>,
    /// `C0`, `1 × n`: the output.
    pub C0: Mat<f64>,
    /// `C1`, `1 × n`: the output's derivative (`C0 A`).
    pub C1: Mat<f64>,
    /// `D1`: the input's direct contribution to the output's derivative (`C0 B`).
    pub D1: f64,
    /// `C2`, `1 × n`: the second derivative, `C1 A` (valid where `C1 B = 0`).
    pub C2: Mat<f64>,
}

impl Realization {
    /// Controllable canonical (phase-variable) form of `num(s)/den(s)` with monic
    /// `den(s) = sⁿ + d[n−1] sⁿ⁻¹ + … + d[0]` and `num(s) = c[n−1] sⁿ⁻¹ + … + c[0]`
    /// (strictly proper). The derivative outputs follow from the state equation, so they
    /// are exact: `ẏ = C0 (A x + B u)`.
    pub fn phase_variable(den: &[f64], num: &[f64]) -> Realization {
        let n = den.len();
        assert_eq!(num.len(), n, "numerator must have n coefficients for a strictly proper filter");
        let A = Mat::from_fn(n, n, |i, j| {
            if i + 1 == n {
                -den[j]
            } else if j == i + 1 {
                1.0
            } else {
                0.0
            }
        });
        let B = Mat::from_fn(n, 1, |i, _| if i + 1 == n { 1.0 } else { 0.0 });
        let C0 = Mat::from_fn(1, n, |_, j| num[j]);
        let C1 = &C0 * &A;
        let D1 = (&C0 * &B)[(0, 0)];
        let C2 = &C1 * &A;
        Realization { A, B, C0, C1, D1, C2 }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.A.nrows()
    }
}

/// The third-order actuator `δ/u = a0/(s³ + a2 s² + a1 s + a0)` in phase-variable form,
/// states `{δ, δ̇, δ̈}` (the seed's Eq. 6): `C_c0 = [1 0 0]`, `C_c1 = [0 1 0]`,
/// `C_c2 = [0 0 1]`, `B_c = [0 0 a0]ᵀ`.
pub fn actuator(a: &Actuator) -> Realization {
    match *a {
        Actuator::ThirdOrder { a0, a1, a2 } => {
            // Scale the input instead of the output so that the states are δ, δ̇, δ̈.
            let mut r = Realization::phase_variable(&[a0, a1, a2], &[1.0, 0.0, 0.0]);
            r.B[(2, 0)] = a0;
            r.D1 = 0.0;
            r
        }
    }
}

/// The von Kármán rational fit's coefficients, in powers of `a s` with `a = 1.339 L/V`:
/// numerator `1 + 2.7478 (as) + 0.3398 (as)²`, denominator
/// `1 + 2.9958 (as) + 1.9754 (as)² + 0.1539 (as)³` (the third-order fit of the vertical
/// von Kármán spectrum used in MIL-HDBK-1797 implementations and by Hoblit, "Gust Loads
/// on Aircraft", 1988).
const VON_KARMAN_NUM: [f64; 3] = [1.0, 2.7478, 0.3398];
const VON_KARMAN_DEN: [f64; 4] = [1.0, 2.9958, 1.9754, 0.1539];

/// The gust shaping filter from unit-intensity white noise `w` (`E[w(t) w(t+θ)] = δ(θ)`)
/// to gust velocity `w_g`, at true air speed `V`.
///
/// - Dryden: `H(s) = σ √τ (1 + √3 τ s)/(1 + τ s)²`, `τ = L/V`, whose output variance is
///   exactly `σ²` (the one-sided Dryden PSD `σ² (L/πV)(1+3(Lω/V)²)/(1+(Lω/V)²)²`
///   integrates to `σ²` over `0 ≤ ω < ∞`).
/// - von Kármán: the third-order fit above, with its gain scaled so that the output
///   variance is exactly `σ²` (the fit's own variance differs from `σ²` by the fit error).
pub fn gust_filter(f: &GustFilter, velocity: f64) -> Realization {
    match *f {
        GustFilter::Dryden { sigma, scale_length } => {
            let tau = scale_length / velocity;
            // den: s² + (2/τ) s + 1/τ²; num: σ√τ/τ² (1 + √3 τ s).
            let g = sigma * tau.sqrt() / (tau * tau);
            Realization::phase_variable(&[1.0 / (tau * tau), 2.0 / tau], &[g, g * 3f64.sqrt() * tau])
        }
        GustFilter::VonKarman { sigma, scale_length } => {
            let a = 1.339 * scale_length / velocity;
            let lead = VON_KARMAN_DEN[3] * a * a * a;
            let den: Vec<f64> = (0..3).map(|p| VON_KARMAN_DEN[p] * a.powi(p as i32) / lead).collect();
            let num: Vec<f64> = (0..3).map(|p| VON_KARMAN_NUM[p] * a.powi(p as i32) / lead).collect();
            let mut r = Realization::phase_variable(&den, &num);
            let var = output_variance(&r);
            let scale = sigma / var.sqrt();
            r.C0 = &r.C0 * faer::Scale(scale);
            r.C1 = &r.C1 * faer::Scale(scale);
            r.C2 = &r.C2 * faer::Scale(scale);
            r.D1 *= scale;
            r
        }
    }
}

/// Solves the Lyapunov equation `A P + P Aᵀ + Q = 0` for stable `A` by its Kronecker form
/// `(I ⊗ A + A ⊗ I) vec P = −vec Q` (dense, for the small filters and models here).
pub fn lyapunov(a: &Mat<f64>, q: &Mat<f64>) -> Mat<f64> {
    let n = a.nrows();
    assert!(a.ncols() == n && q.nrows() == n && q.ncols() == n, "lyapunov: shapes");
    let nn = n * n;
    // vec index: p[(i, j)] ↔ i + n j (column-major).
    let mut k = Mat::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for p in 0..n {
                k[(row, p + n * j)] += a[(i, p)]; // (A P)_ij = Σ_p A_ip P_pj
                k[(row, i + n * p)] += a[(j, p)]; // (P Aᵀ)_ij = Σ_p P_ip A_jp
            }
        }
    }
    let rhs = Mat::from_fn(nn, 1, |r, _| -q[(r % n, r / n)]);
    let x = k.partial_piv_lu().solve(&rhs);
    Mat::from_fn(n, n, |i, j| x[(i + n * j, 0)])
}

/// Variance of the output `C0 x` of a filter driven by unit-intensity white noise:
/// `C0 P C0ᵀ` with `A P + P Aᵀ + B Bᵀ = 0`.
pub fn output_variance(r: &Realization) -> f64 {
    let p = lyapunov(&r.A, &(&r.B * r.B.transpose()));
    (&r.C0 * &p * r.C0.transpose())[(0, 0)]
}
