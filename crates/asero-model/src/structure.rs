//! Properties of the structural partition that need no aerodynamics.

use crate::model::Model;

/// The squared natural frequencies `ω²` of `(K_s − ω² M_s) ξ = 0`, ascending.
///
/// Computed as the eigenvalues of `L⁻¹ K L⁻ᵀ` with `M_s = L Lᵀ` (Cholesky), using the
/// symmetric part of `K_s` (structural stiffness matrices are symmetric; a model file may
/// carry round-off asymmetry). Negative values mean a statically unstable structure and
/// are returned as they are, not hidden behind a NaN square root.
///
/// # Panics
/// If the model has not been validated (mass not positive definite).
pub fn natural_frequencies_squared(model: &Model) -> Vec<f64> {
    let n = model.n_modes();
    let m = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (model.mass[i][j] + model.mass[j][i]));
    let k = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (model.stiffness[i][j] + model.stiffness[j][i]));
    let llt = m.llt(faer::Side::Lower).expect("mass matrix validated as positive definite");
    let l = llt.L();
    // C = L⁻¹ K L⁻ᵀ
    let mut x = k.clone();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, x.as_mut(), faer::Par::Seq);
    let mut c = x.transpose().to_owned();
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, c.as_mut(), faer::Par::Seq);
    let c = faer::Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let mut w2 = c.self_adjoint_eigenvalues(faer::Side::Lower).expect("symmetric eigensolver converges");
    w2.sort_by(f64::total_cmp);
    w2
}

/// Natural frequencies in rad/s: `√(ω²)`, with a negative `ω²` reported as `None`.
pub fn natural_frequencies(model: &Model) -> Vec<Option<f64>> {
    natural_frequencies_squared(model).into_iter().map(|w2| if w2 >= 0.0 { Some(w2.sqrt()) } else { None }).collect()
}

/// Relative size below which a stiffness row and column count as zero in
/// [`rigid_body_modes`]: `1e-8` of the largest modal stiffness `ω²_max = max_i K_ii / M_ii`,
/// in the mass-normalized sense (`|K_ij| ≤ 1e-8 ω²_max √(M_ii M_jj)`), i.e. a natural
/// frequency below `10⁻⁴` of the highest mode's. Rigid-body modes from a normal-modes
/// solution come out at `ω² ≈ 10⁻¹⁰ … 10⁻⁶` of the elastic ones' (round-off of the
/// eigensolution, relative to its largest eigenvalue), elastic modes of aircraft models
/// within `10⁻⁶` of each other in `ω²` (a 0.1 Hz mode beside a 100 Hz one).
pub const RIGID_BODY_STIFFNESS: f64 = 1e-8;

/// The generalized coordinates that are rigid-body modes: those whose row and column of
/// `K_s` vanish in the mass-normalized sense, `|K_ij|, |K_ji| ≤` [`RIGID_BODY_STIFFNESS`]
/// `ω²_max √(M_ii M_jj)` for every `i` with `ω²_max = max_i K_ii / M_ii` — so the answer
/// does not depend on how each mode is normalized (unit modal mass, unit displacement or
/// any other scaling of a coordinate scales its rows and columns of `K` and `M` alike).
/// 0-based, ascending. This is the modal-coordinate test (a normal-modes solution's
/// rigid-body modes, as Nastran's and `asero build`'s roll-sting wing have them); a
/// singular `K_s` whose null space mixes coordinates (physical degrees of freedom joined
/// only by springs) has no such coordinate and gives none. A structure without stiffness
/// (`K_s = 0`) is all rigid-body modes.
///
/// # Panics
/// If the model has not been validated (a mass diagonal not positive).
pub fn rigid_body_modes(model: &Model) -> Vec<usize> {
    let n = model.n_modes();
    let (k, m) = (&model.stiffness, &model.mass);
    assert!((0..n).all(|i| m[i][i] > 0.0), "a validated mass matrix has a positive diagonal");
    let w2_max = (0..n).map(|i| k[i][i] / m[i][i]).fold(0.0_f64, f64::max);
    let limit = |i: usize, j: usize| RIGID_BODY_STIFFNESS * w2_max * (m[i][i] * m[j][j]).sqrt();
    (0..n).filter(|&j| (0..n).all(|i| k[i][j].abs() <= limit(i, j) && k[j][i].abs() <= limit(i, j))).collect()
}
