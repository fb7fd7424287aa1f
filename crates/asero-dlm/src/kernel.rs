//! The planar oscillatory kernel and its integration along a doublet line.
//!
//! Everything here is for receiver and sender in the `z = 0` plane, where only Landahl's
//! `K1` term of the kernel survives (`T1 = 1`, `T2 = 0`).

use faer::c64;

/// Laschka's exponential approximation `1 − u/√(1+u²) ≈ Σ a_n e^{−n c u}` (u ≥ 0), with
/// `c = 0.372`, as printed in Blair (1992), WL-TR-92-3028, p. 89 (after Rodden, Giesing &
/// Kálmán 1971, AGARD CP-80, eq. A.4).
pub(crate) const LASCHKA_C: f64 = 0.372;
/// The eleven Laschka coefficients `a_1 … a_11` (same source); they sum to 1 within 2e-5.
pub(crate) const LASCHKA_A: [f64; 11] = [
    0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.183630, 545.98537, -644.78155, 328.72755,
    -64.279511,
];

/// `(n c)²` for `n = 1…11`.
const NC2: [f64; 11] = {
    let mut v = [0.0; 11];
    let mut n = 0;
    while n < 11 {
        let nc = (n + 1) as f64 * LASCHKA_C;
        v[n] = nc * nc;
        n += 1;
    }
    v
};

/// The k-independent part of one kernel sample: a point on a sender's doublet line seen
/// from a receiver, `x0` aft and `r1 = |y0|` across, at Mach `M`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sample {
    /// Streamwise distance receiver − sender point.
    x0: f64,
    /// Spanwise distance `|y0|`.
    r1: f64,
    /// Whether `u1 < 0`, `u1 = (M R − x0) / (β² r1)` (the receiver is inside the sender's
    /// "downstream" Mach region).
    u_negative: bool,
    /// `M (R − M x0) / β²`: `k1 u1 + ω x0 / U = (ω/U) · this`.
    phase_per_kb: f64,
    /// `1 − |u1|/√(1+u1²)`, evaluated without cancellation.
    g: f64,
    /// `a_n e^{−n c |u1|}`, `n = 1…11` (all zero when negligible).
    pw: [f64; 11],
    /// Whether `pw` is not all zero.
    has_pw: bool,
    /// `M r1 / (R √(1+u1²))`.
    t2: f64,
    /// Steady kernel `K10 = −1 − x0/R`.
    k10: f64,
}

impl Sample {
    /// Prepares a sample; `None` when the receiver sits on the doublet line itself
    /// (`x0 = r1 = 0`), which a lattice of distinct boxes never produces.
    pub(crate) fn new(x0: f64, r1: f64, mach: f64) -> Option<Sample> {
        let beta2 = 1.0 - mach * mach;
        let r = (x0 * x0 + beta2 * r1 * r1).sqrt();
        if r == 0.0 {
            return None;
        }
        // R − M x0 > 0 whenever R > 0 and M < 1.
        let rm = r - mach * x0;
        let num = mach * r - x0; // u1 β² r1
        // s = 1/√(1+u1²) = β² r1 / (R − M x0); |u1| s = |M R − x0| / (R − M x0).
        let s = beta2 * r1 / rm;
        let us = num.abs() / rm;
        let g = s * s / (1.0 + us);
        // |u1|, +∞ at r1 = 0.
        let u_abs = if r1 > 0.0 { num.abs() / (beta2 * r1) } else { f64::INFINITY };
        let k10 = if x0 >= 0.0 { -1.0 - x0 / r } else { -beta2 * r1 * r1 / (r * (r - x0)) };
        let e = (-LASCHKA_C * u_abs).exp();
        let mut pw = [0.0; 11];
        let has_pw = e > 1e-300;
        if has_pw {
            let mut en = 1.0;
            for n in 0..11 {
                en *= e;
                pw[n] = LASCHKA_A[n] * en;
            }
        }
        Some(Sample {
            x0,
            r1,
            u_negative: num < 0.0,
            phase_per_kb: mach * rm / beta2,
            g,
            pw,
            has_pw,
            t2: mach * r1 * s / r,
            k10,
        })
    }

    /// The incremental kernel numerator `P1 = K1 e^{−iω x0/U} − K10` at `kb = ω/U`
    /// (reduced frequency over reference length). Vanishes at `kb = 0`.
    ///
    /// With `I1(|u1|) = e^{−i k1|u1|} B`, `B = g − i k1 Σ_n a_n e^{−nc|u1|}/(nc + i k1)`:
    /// for `u1 >= 0`, `K1 e^{−iωx0/U} = −e^{−iφ} (B + t2)`; for `u1 < 0` (reflection
    /// `I1(u1) = 2 Re I1(0) − conj I1(|u1|)`), `K1 e^{−iωx0/U} = −2 Re I1(0) e^{−iωx0/U}
    /// + e^{−iφ} (conj B − t2)`, where `φ = k1 u1 + ω x0/U = (ω/U) M (R − M x0)/β²`.
    #[inline]
    pub(crate) fn increment(&self, kb: f64) -> c64 {
        let k1 = kb * self.r1;
        let k12 = k1 * k1;
        let mut inv = [0.0; 11];
        for n in 0..11 {
            inv[n] = 1.0 / (NC2[n] + k12);
        }
        // Σ a_n e^{−nc|u1|} / (nc + i k1) = Σ pw_n (nc − i k1) / ((nc)² + k1²)
        let (mut sr, mut si) = (0.0, 0.0);
        if self.has_pw {
            for n in 0..11 {
                let t = self.pw[n] * inv[n];
                sr += t * ((n + 1) as f64 * LASCHKA_C);
                si += t;
            }
            si *= -k1;
        }
        // B = g − i k1 (sr + i si) = (g + k1 si) − i k1 sr
        let b = c64::new(self.g + k1 * si, -k1 * sr);
        let ph = kb * self.phase_per_kb;
        let e_phi = c64::new(ph.cos(), -ph.sin());
        let k1_term = if self.u_negative {
            // Re I1(0) = 1 + k1 Im Σ(0), Im Σ(0) = −k1 Σ a_n / ((nc)² + k1²).
            let mut z = 0.0;
            for n in 0..11 {
                z += LASCHKA_A[n] * inv[n];
            }
            let re_i1_0 = 1.0 - k12 * z;
            let px = kb * self.x0;
            c64::new(px.cos(), -px.sin()) * (-2.0 * re_i1_0) + e_phi * c64::new(b.re - self.t2, -b.im)
        } else {
            -e_phi * c64::new(b.re + self.t2, b.im)
        };
        k1_term - self.k10
    }
}

/// Nodes of the quartic fit along the doublet line, as fractions of the semi-width `e`
/// (Rodden, Taylor & McIntosh 1998: the two ends, the quarter points and the middle).
pub(crate) const NODES: [f64; 5] = [-1.0, -0.5, 0.0, 0.5, 1.0];

/// Coefficients `c[p][n]` of the Lagrange polynomials `L_p(t) = Σ_n c[p][n] t^n` on
/// [`NODES`].
pub(crate) fn lagrange() -> [[f64; 5]; 5] {
    let mut c = [[0.0; 5]; 5];
    for p in 0..5 {
        let mut poly = [0.0; 5];
        poly[0] = 1.0;
        let mut deg = 0;
        for q in 0..5 {
            if q == p {
                continue;
            }
            let d = NODES[p] - NODES[q];
            // poly *= (t − t_q) / d
            let mut next = [0.0; 5];
            for n in 0..=deg {
                next[n + 1] += poly[n] / d;
                next[n] -= poly[n] * NODES[q] / d;
            }
            poly = next;
            deg += 1;
        }
        c[p] = poly;
    }
    c
}

/// Finite-part moments `J_n(ŷ) = ∫_{−1}^{1} t^n / (ŷ − t)² dt`, `n = 0…4` (Hadamard finite
/// part for `|ŷ| < 1`, Cauchy principal value for the `n`-th term's `1/(t − ŷ)` part).
/// Closed form near the line, a convergent series (no cancellation) for `|ŷ| > 3`.
pub(crate) fn moments(yh: f64) -> [f64; 5] {
    let mut j = [0.0; 5];
    if yh.abs() > 3.0 {
        // 1/(ŷ − t)² = Σ_m (m+1) t^m / ŷ^{m+2}; ∫ t^{n+m} = 2/(n+m+1) for n+m even.
        let inv = 1.0 / yh;
        for (n, jn) in j.iter_mut().enumerate() {
            let mut pw = inv * inv; // ŷ^{−(m+2)} at m = 0
            let mut sum = 0.0;
            for m in 0..80 {
                if (n + m) % 2 == 0 {
                    let term = (m + 1) as f64 * pw * 2.0 / (n + m + 1) as f64;
                    sum += term;
                    if term.abs() < 1e-18 * sum.abs() {
                        break;
                    }
                }
                pw *= inv;
            }
            *jn = sum;
        }
        return j;
    }
    let y = yh;
    let q = [2.0 / (y * y - 1.0), ((1.0 - y) / (1.0 + y)).abs().ln(), 2.0, -2.0 * y, (2.0 + 6.0 * y * y) / 3.0];
    const BINOM: [[f64; 5]; 5] = [
        [1.0, 0.0, 0.0, 0.0, 0.0],
        [1.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 2.0, 1.0, 0.0, 0.0],
        [1.0, 3.0, 3.0, 1.0, 0.0],
        [1.0, 4.0, 6.0, 4.0, 1.0],
    ];
    for n in 0..5 {
        let mut s = 0.0;
        for m in 0..=n {
            s += BINOM[n][m] * y.powi((n - m) as i32) * q[m];
        }
        j[n] = s;
    }
    j
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laschka_coefficients_reproduce_the_function_they_approximate() {
        // At u = 0, 1 − u/√(1+u²) = 1; Laschka's fit is accurate to a few 1e-5 (its
        // printed eight digits sum to 1.000017).
        let s: f64 = LASCHKA_A.iter().sum();
        assert!((s - 1.0).abs() < 5e-5, "{s}");
        for u in [0.1, 0.5, 1.0, 2.0, 5.0] {
            let exact = 1.0 - u / (1.0f64 + u * u).sqrt();
            let fit: f64 =
                LASCHKA_A.iter().enumerate().map(|(n, a)| a * (-((n + 1) as f64) * LASCHKA_C * u).exp()).sum();
            // The approximation's documented accuracy is of order 1e-3 absolute.
            assert!((fit - exact).abs() < 2e-3, "u = {u}: {fit} vs {exact}");
        }
    }

    #[test]
    fn lagrange_polynomials_are_cardinal() {
        let c = lagrange();
        for p in 0..5 {
            for q in 0..5 {
                let v: f64 = (0..5).map(|n| c[p][n] * NODES[q].powi(n as i32)).sum();
                assert!((v - if p == q { 1.0 } else { 0.0 }).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn moments_closed_form_and_series_agree_and_match_quadrature() {
        // Where both branches apply (|ŷ| ≈ 3), they agree to round-off.
        for yh in [3.0000001f64, -3.0000001, 4.0, 10.0] {
            let s = moments(yh);
            let y = yh;
            let q = [2.0 / (y * y - 1.0), ((1.0 - y) / (1.0 + y)).abs().ln(), 2.0, -2.0 * y, (2.0 + 6.0 * y * y) / 3.0];
            let c = [q[0], y * q[0] + q[1], y * y * q[0] + 2.0 * y * q[1] + q[2]];
            for n in 0..3 {
                assert!((s[n] - c[n]).abs() < 1e-11 * (1.0 + c[n].abs()), "{yh} {n}: {} {}", s[n], c[n]);
            }
            // Off the line, the integral is regular: compare with Simpson on 2000 intervals.
            let m = 2000;
            for n in 0..5 {
                let f = |t: f64| t.powi(n as i32) / ((yh - t) * (yh - t));
                let h = 2.0 / m as f64;
                let mut acc = f(-1.0) + f(1.0);
                for i in 1..m {
                    acc += if i % 2 == 1 { 4.0 } else { 2.0 } * f(-1.0 + i as f64 * h);
                }
                let simpson = acc * h / 3.0;
                assert!((s[n] - simpson).abs() < 1e-9 * (1.0 + simpson.abs()), "{yh} {n}");
            }
        }
    }

    #[test]
    fn increment_vanishes_at_zero_frequency_and_far_upstream() {
        for &(x0, r1, m) in &[(1.0, 0.3, 0.0), (-2.0, 0.5, 0.5), (3.0, 0.0, 0.8), (0.2, 4.0, 0.3)] {
            let s = Sample::new(x0, r1, m).unwrap();
            assert!(s.increment(0.0).norm() < 1e-14, "{x0} {r1} {m}");
        }
        // Directly behind the doublet (r1 = 0, x0 > 0): K1 = −2, so P1 = 2(1 − e^{−i k x0}).
        let s = Sample::new(1.5, 0.0, 0.4).unwrap();
        let kb = 0.7;
        let expect = (c64::new(1.0, 0.0) - c64::new((kb * 1.5f64).cos(), -(kb * 1.5f64).sin())) * 2.0;
        assert!((s.increment(kb) - expect).norm() < 1e-12);
        // Directly ahead (r1 = 0, x0 < 0): nothing.
        assert!(Sample::new(-1.5, 0.0, 0.4).unwrap().increment(kb).norm() < 1e-14);
    }

    #[test]
    fn kernel_matches_direct_quadrature_of_i1() {
        // K1 = −I1 − M r1 e^{−i k1 u1} / (R √(1+u1²)), I1 = ∫_{u1}^∞ e^{−i k1 u} (1+u²)^{−3/2} du,
        // by brute-force quadrature, against the Laschka form. The exponential fit is good to
        // ~1e-3 in 1 − u/√(1+u²); the kernel inherits an error of that order times k1.
        for &(x0, r1, m, kb) in
            &[(0.8, 0.5, 0.0, 1.0), (-0.6, 0.9, 0.5, 0.8), (2.0, 0.7, 0.7, 1.5), (0.3, 2.0, 0.3, 0.5)]
        {
            let beta2: f64 = 1.0 - m * m;
            let r = (x0 * x0 + beta2 * r1 * r1).sqrt();
            let u1 = (m * r - x0) / (beta2 * r1);
            let k1 = kb * r1;
            // I1 = ∫_{u1}^{U} + tail; substitute u = u1 + v, trapezoid on a fine grid to U = 400.
            let n = 400_000;
            let upper = 400.0;
            let h = (upper - u1) / n as f64;
            let f = |u: f64| c64::new((k1 * u).cos(), -(k1 * u).sin()) / (1.0 + u * u).powf(1.5);
            let mut acc = (f(u1) + f(upper)) * 0.5;
            for i in 1..n {
                acc += f(u1 + i as f64 * h);
            }
            let i1 = acc * h;
            let k1v = -i1 - c64::new((k1 * u1).cos(), -(k1 * u1).sin()) * (m * r1 / (r * (1.0 + u1 * u1).sqrt()));
            let p_direct = k1v * c64::new((kb * x0).cos(), -(kb * x0).sin()) - (-1.0 - x0 / r);
            let p = Sample::new(x0, r1, m).unwrap().increment(kb);
            assert!((p - p_direct).norm() < 3e-3 * (1.0 + k1), "{x0} {r1} {m} {kb}: {p} vs {p_direct}");
        }
    }
}
