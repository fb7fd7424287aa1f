//! The structural mode of a divergence point, so that every method names it the same.
//!
//! Divergence is the static instability: at the divergence pressure `q_d` the root is
//! `p = 0` and the structure deforms as the null vector of
//!
//! ```text
//! (K − q_d Q(0)) ξ = 0
//! ```
//!
//! (`Q(0)` the tabulated steady block `Q_ss`, in the model file's `+q Q ξ` sign; the
//! state-space fit reproduces it at `k = 0` under the regular constraints). The methods
//! track different roots to it: the p-k method a structural branch (HA145B: `mode 1`), the
//! state-space search the real root that reaches zero, which may have started as a lag root
//! at `q = 0` (HA145B: `lag 1`, whose eigenvector near `q_d` is the deformation `ξ`). Named
//! by its deformation, the point is the same in both: [`divergence_mode`] takes `ξ` (the
//! right singular vector of the smallest singular value of `K − q_d Q(0)`) and returns the
//! structural mode with the largest strain-energy share `|ξ_i|² K_ii / Σ_j |ξ_j|² K_jj`,
//! with that share: at least [`MIN_SHARE`] the mode dominates the deformation; below it
//! the deformation is mixed, and the mode is the one that holds most of it (a structural
//! name all the same, where the tracked one may be `lag 6` or `gust NAME #2`: the fighter
//! wing's divergences are 44 % `elastic_3` at 702,000 Pa).
//!
//! A rigid-body mode the aerodynamics do not stiffen (a free roll: its columns of `K` and
//! `Re Q(0)` vanish, [`persistent_zero_columns`]) makes `K − q Q(0)` singular at every `q`,
//! its null vector that mode alone, which has no strain energy. There the divergence is a
//! steady motion of that mode with a deformation — the real root through `p = 0` beside
//! the persistent one — and its condition is that of the p-k equations divided by `p`:
//! each such column is replaced by its damping `B − q (b/V) (Im Q/k)(0)` (the speed enters
//! here), so `ξ` holds the elastic deformation and, in those entries, the rate. The
//! strain-energy share is unchanged by that (`K_jj = 0` there).

use crate::interp::{Interpolation, TabulatedQ};
use asero_model::Model;
use faer::Mat;

/// The smallest strain-energy share at which a mode dominates a divergence deformation
/// (one half: then no other mode can have as large a one); below it the deformation is
/// mixed.
pub const MIN_SHARE: f64 = 0.5;

/// The structural mode that dominates a static deformation.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticMode {
    /// Index of the mode (0-based, the model's order).
    pub mode: usize,
    /// Its name.
    pub name: String,
    /// Its strain-energy share of the deformation, in `(0, 1]`: the largest of the modes'
    /// (below [`MIN_SHARE`], a mixed deformation).
    pub share: f64,
}

/// The modes whose columns of the static problem vanish whatever `q`: rigid-body modes
/// ([`asero_model::rigid_body_modes`]) whose column of `Re Q(0)` is zero too (every entry
/// at most `1e-12` of the largest `|Re Q(0)|`: round-off of the tables), a free roll. Each
/// puts a root at `p = 0` at every flight condition. `re0` is `Re Q(0)`.
pub(crate) fn persistent_zero_columns(model: &Model, re0: &Mat<f64>) -> Vec<usize> {
    let n = model.n_modes();
    let largest = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).fold(0.0f64, |a, (i, j)| a.max(re0[(i, j)].abs()));
    asero_model::rigid_body_modes(model)
        .into_iter()
        .filter(|&j| (0..n).all(|i| re0[(i, j)].abs() <= 1e-12 * largest))
        .collect()
}

/// The mode of the divergence deformation of `model` at dynamic pressure `q` and true air
/// speed `velocity` (module doc; the speed matters only for a free rigid-body mode, whose
/// column is its damping there): the mode of the largest strain-energy share. `None` when
/// `q`, `velocity` or the model's numbers give no finite matrix or no decomposition, or
/// when the deformation has no strain energy at all.
pub fn divergence_mode(model: &Model, q: f64, velocity: f64) -> Option<StaticMode> {
    let n = model.n_modes();
    if n == 0 || !q.is_finite() || model.validate().is_err() {
        return None;
    }
    let q0 = TabulatedQ::new(model, Interpolation::CubicSpline).eval(0.0)?;
    let free = persistent_zero_columns(model, &q0.re);
    let speed_known = velocity.is_finite() && velocity > 0.0;
    if !free.is_empty() && !speed_known {
        return None;
    }
    let damping = model.damping_or_zero();
    let c = model.semichord / velocity;
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        if free.contains(&j) {
            damping[i][j] - q * c * q0.im_over_k[(i, j)]
        } else {
            model.stiffness[i][j] - q * q0.re[(i, j)]
        }
    });
    if (0..n).any(|i| (0..n).any(|j| !a[(i, j)].is_finite())) {
        return None;
    }
    let svd = a.svd().ok()?;
    let s = svd.S().column_vector();
    let last = (0..n).min_by(|&x, &y| s[x].total_cmp(&s[y]))?;
    let xi: Vec<f64> = (0..n).map(|i| svd.V()[(i, last)]).collect();
    let energy: Vec<f64> = (0..n).map(|i| xi[i] * xi[i] * model.stiffness[i][i].abs()).collect();
    let total: f64 = energy.iter().sum();
    if !(total > 0.0 && total.is_finite()) {
        return None;
    }
    let (mode, e) = energy.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    Some(StaticMode { mode, name: model.modes[mode].clone(), share: e / total })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model with unit masses, stiffness `diag(k)` and the steady `Q(0) = q0` (the same
    /// at `k = 0.5` and `1`, with an imaginary part): at `q` the matrix is `K − q q0`.
    fn model(k: &[f64], q0: &[&[f64]]) -> Model {
        let n = k.len();
        let rows = |f: &dyn Fn(usize, usize) -> f64| {
            let r: Vec<String> = (0..n)
                .map(|i| format!("[{}]", (0..n).map(|j| format!("{:?}", f(i, j))).collect::<Vec<_>>().join(", ")))
                .collect();
            format!("[{}]", r.join(", "))
        };
        let names: Vec<String> = (0..n).map(|i| format!("\"m{i}\"")).collect();
        let text = format!(
            "(name: \"t\", semichord: 1.0, modes: [{}], mass: {}, stiffness: {}, aero: (mach: 0.0, tables: [
               (k: 0.0, re: {q}, im: {z}), (k: 0.5, re: {q}, im: {h}), (k: 1.0, re: {q}, im: {i})]))",
            names.join(", "),
            rows(&|i, j| f64::from(u8::from(i == j))),
            rows(&|i, j| if i == j { k[i] } else { 0.0 }),
            q = rows(&|i, j| q0[i][j]),
            z = rows(&|_, _| 0.0),
            h = rows(&|i, j| if i == j { 0.05 } else { 0.0 }),
            i = rows(&|i, j| if i == j { 0.1 } else { 0.0 }),
        );
        Model::from_ron_str(&text).unwrap()
    }

    #[test]
    fn a_deformation_one_mode_dominates_is_named_by_it() {
        // K = diag(1, 4), Q(0) = diag(2, 0): det(K − q Q(0)) = 4 (1 − 2q) vanishes at
        // q = 1/2 with ξ = (1, 0): all the strain energy in m0.
        let m = divergence_mode(&model(&[1.0, 4.0], &[&[2.0, 0.0], &[0.0, 0.0]]), 0.5, 1.0).unwrap();
        assert_eq!((m.mode, m.name.as_str()), (0, "m0"));
        // One minus the share is the round-off of a 2 × 2 SVD.
        assert!((m.share - 1.0).abs() < 1e-12, "{}", m.share);
        // Coupled: Q(0) = [[2, c], [c, 0]], c = 0.3: det = 4 (1 − 2q) − c² q² = 0 at
        // q = (−8 + √(64 + 16 c²)) / (2 c²), where the first row gives ξ_1 / ξ_0 =
        // (1 − 2q) / (c q) = r, so m0's share is 1 / (1 + 4 r²).
        let c: f64 = 0.3;
        let q = (-8.0 + (64.0 + 16.0 * c * c).sqrt()) / (2.0 * c * c);
        let r = (1.0 - 2.0 * q) / (c * q);
        let m = divergence_mode(&model(&[1.0, 4.0], &[&[2.0, c], &[c, 0.0]]), q, 1.0).unwrap();
        assert_eq!(m.name, "m0");
        // The SVD's round-off, amplified by the conditioning of the null vector (~10).
        assert!((m.share - 1.0 / (1.0 + 4.0 * r * r)).abs() < 1e-10, "{} vs {}", m.share, 1.0 / (1.0 + 4.0 * r * r));
        assert!(m.share < 1.0 - 1e-3);
    }

    #[test]
    fn a_deformation_no_mode_dominates_has_its_share_below_one_half() {
        // K = I, Q(0) = the matrix of ones (eigenvalue 3 on (1, 1, 1)): divergence at
        // q = 1/3 with a third of the strain energy in each mode.
        let ones: &[f64] = &[1.0, 1.0, 1.0];
        let m = model(&[1.0, 1.0, 1.0], &[ones, ones, ones]);
        let mixed = divergence_mode(&m, 1.0 / 3.0, 1.0).unwrap();
        // A 3 x 3 SVD's round-off.
        assert!((mixed.share - 1.0 / 3.0).abs() < 1e-12, "{mixed:?}");
        assert!(mixed.share < MIN_SHARE);
        // Non-finite input: None, never a panic.
        assert_eq!(divergence_mode(&m, 1.0 / 3.0, f64::NAN), Some(mixed), "the speed enters only a free mode");
        assert_eq!(divergence_mode(&m, f64::NAN, 1.0), None);
        assert_eq!(divergence_mode(&m, f64::INFINITY, 1.0), None);
    }

    /// A free roll (the fighter wing on its sting): `K − q Q(0)` is singular at every `q`
    /// with the roll alone as null vector, which has no strain energy. With the roll column
    /// replaced by its damping the deformation is the elastic part of the steady rolling
    /// motion at the divergence. Its shares do not depend on the speed: with no structural
    /// damping in the roll column (modal damping `2 ζ ω m` vanishes at `ω = 0`) that column
    /// is `−q (b/V) (Im Q/k)(0)`, so `V` scales the roll rate alone.
    #[test]
    fn a_free_roll_divergence_is_named_by_its_elastic_deformation() {
        let wing = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
        let q0 = TabulatedQ::new(&wing, Interpolation::CubicSpline).eval(0.0).unwrap();
        assert_eq!(persistent_zero_columns(&wing, &q0.re), vec![0], "the roll");
        assert!(wing.damping_or_zero().iter().all(|row| row[0] == 0.0), "no structural damping in the roll column");
        // The divergence near 702,000 Pa (tests/rigid_body_divergence.rs).
        let (slow, fast) =
            (divergence_mode(&wing, 701_953.0, 30.0).unwrap(), divergence_mode(&wing, 701_953.0, 300.0).unwrap());
        assert_eq!(slow.mode, fast.mode);
        assert_ne!(wing.modes[slow.mode], "roll", "an elastic mode: the roll has no strain energy");
        // The same null vector up to the SVD's round-off, amplified by the gap to the next
        // singular value (1e3 of 1e5 here).
        assert!((slow.share - fast.share).abs() < 1e-9, "{slow:?} {fast:?}");
        // A free mode needs a speed.
        assert_eq!(divergence_mode(&wing, 701_953.0, 0.0), None);
    }
}
