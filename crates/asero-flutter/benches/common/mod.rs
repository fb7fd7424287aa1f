//! Shared by the benchmarks: an aeroelastic-like system of any size.

/// An aeroelastic-like `Z, A` of `n = 2 m + 4` states for sizes beyond the strip-theory
/// wing's Ritz basis: `m` coupled modes of 1 to 3000 rad/s, 2% damping, 4 lag states
/// (deterministic pseudo-random coupling).
pub fn synthetic(n: usize) -> (faer::Mat<f64>, faer::Mat<f64>) {
    let m = (n - 4) / 2;
    let mut seed = 0x9e3779b97f4a7c15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let w: Vec<f64> = (0..m).map(|i| 3000f64.powf(i as f64 / (m - 1) as f64)).collect();
    let mut a = faer::Mat::<f64>::zeros(n, n);
    for i in 0..m {
        a[(i, m + i)] = 1.0;
        a[(m + i, i)] = -w[i] * w[i];
        a[(m + i, m + i)] = -0.04 * w[i];
        for j in 0..m {
            if j != i {
                a[(m + i, j)] += 0.01 * w[i] * w[j] * rnd();
            }
        }
        for l in 0..4 {
            a[(m + i, 2 * m + l)] = 50.0 * rnd();
            a[(2 * m + l, m + i)] = rnd();
        }
    }
    for l in 0..4 {
        a[(2 * m + l, 2 * m + l)] = -[5.0, 20.0, 80.0, 300.0][l];
    }
    (faer::Mat::identity(n, n), a)
}
