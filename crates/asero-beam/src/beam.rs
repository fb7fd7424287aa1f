//! The beam, its element matrices, boundary conditions and modes.

use crate::error::BeamError;
use faer::Mat;

/// Degrees of freedom per node: `w` (displacement, up), `w' = dw/dy` (slope), `θ` (twist).
pub const DOFS_PER_NODE: usize = 3;

/// Four-point Gauss–Legendre rule on `[0, 1]` (exact for polynomials of degree 7: every
/// element integrand here, Hermite × Hermite included, has degree ≤ 6).
const GAUSS4: [(f64, f64); 4] = [
    (0.5 * (1.0 - 0.861_136_311_594_052_6), 0.5 * 0.347_854_845_137_453_8),
    (0.5 * (1.0 - 0.339_981_043_584_856_3), 0.5 * 0.652_145_154_862_546_1),
    (0.5 * (1.0 + 0.339_981_043_584_856_3), 0.5 * 0.652_145_154_862_546_1),
    (0.5 * (1.0 + 0.861_136_311_594_052_6), 0.5 * 0.347_854_845_137_453_8),
];

/// Properties of one element, constant along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Bending stiffness `EI` (> 0).
    pub bending_stiffness: f64,
    /// Torsional stiffness `GJ` (> 0).
    pub torsional_stiffness: f64,
    /// Mass per unit length `m` (> 0).
    pub mass_per_length: f64,
    /// Torsional (pitch) mass moment of inertia per unit length about the elastic axis
    /// `I_θ`; must exceed `m x_cg²`.
    pub torsional_inertia: f64,
    /// Centre of mass aft of the elastic axis `x_cg` (positive aft); couples bending and
    /// torsion through the static unbalance `S = m x_cg`.
    pub cg_offset: f64,
}

/// A concentrated mass attached rigidly to the elastic axis at station `y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    /// Station along the beam (between root and tip; need not be a node).
    pub y: f64,
    /// Mass (≥ 0).
    pub mass: f64,
    /// Pitch inertia about the elastic axis (≥ `mass · x_offset²`).
    pub inertia: f64,
    /// Centre of mass aft of the elastic axis (positive aft).
    pub x_offset: f64,
}

/// The root boundary condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Root {
    /// `w = w' = θ = 0` at the root.
    Clamped,
    /// The root is carried by a rigid link from a roll axis along `x` at `y = 0` (a roll
    /// sting): `w(y₀) = y₀ φ`, `w'(y₀) = φ`, `θ(y₀) = 0` with the roll angle `φ` free. For
    /// `y₀ = 0` this is a pinned root with free slope. The beam then has one rigid-body
    /// mode, the roll `w = φ y` (right wing up for `φ > 0`: a right-handed rotation about
    /// the aft `x` axis).
    FreeInRoll {
        /// Roll inertia of what the sting carries besides the beam (a fuselage half, a
        /// balance), about the roll axis (≥ 0).
        roll_inertia: f64,
    },
}

/// A straight beam along `y` (the elastic axis) from the root node `nodes[0]` to the tip:
/// Euler–Bernoulli bending with Hermite cubic elements (`w`, `w'` per node), St-Venant
/// torsion with linear elements (`θ` per node), consistent mass matrices including the
/// bending–torsion coupling of the centre-of-mass offset, and concentrated masses.
///
/// **Signs.** `w` up (`z`), `θ` nose up: a right-handed rotation about `+y` with `x` aft,
/// so a point `x` aft of the elastic axis moves by `z = w − θ x`. The kinetic energy per
/// length is `½ (m ẇ² − 2 m x_cg ẇ θ̇ + I_θ θ̇²)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Beam {
    /// Node stations, strictly increasing; `nodes[0]` is the root.
    pub nodes: Vec<f64>,
    /// One section per element (`nodes.len() − 1`).
    pub sections: Vec<Section>,
    /// Concentrated masses.
    pub point_masses: Vec<PointMass>,
    /// The root condition.
    pub root: Root,
}

/// The assembled matrices over all nodal degrees of freedom `(w, w', θ)` per node, node by
/// node, before the root condition is applied (the roll inertia of
/// [`Root::FreeInRoll`] sits on the root slope, which equals the roll angle).
#[derive(Clone, Debug)]
pub struct BeamMatrices {
    /// Stiffness, `3 n_nodes × 3 n_nodes`.
    pub stiffness: Mat<f64>,
    /// Mass, `3 n_nodes × 3 n_nodes`.
    pub mass: Mat<f64>,
}

/// Displacement, slope and twist of a mode at a station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// `w` (up).
    pub w: f64,
    /// `dw/dy`.
    pub slope: f64,
    /// `θ` (nose up).
    pub twist: f64,
}

/// The lowest modes of a beam, mass-normalized: `Φᵀ M Φ = I`, `Φᵀ K Φ = diag(ω²)`.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Node stations (copied from the beam).
    pub nodes: Vec<f64>,
    /// Natural frequencies `ω` (rad/s if the inputs are consistent), ascending; the rigid
    /// roll mode of [`Root::FreeInRoll`] is first, with `ω = 0` exactly.
    pub omega: Vec<f64>,
    /// Mode shapes over all nodal degrees of freedom (`(w, w', θ)` per node, the
    /// constrained root values included), one column per mode.
    pub shapes: Mat<f64>,
    /// Number of rigid-body modes (0 or 1), first in the list.
    pub rigid_modes: usize,
}

fn check_finite(field: impl FnOnce() -> String, x: f64) -> Result<(), BeamError> {
    if x.is_finite() { Ok(()) } else { Err(BeamError::NonFinite { field: field(), value: x }) }
}

fn check_positive(field: impl Fn() -> String, x: f64) -> Result<(), BeamError> {
    check_finite(&field, x)?;
    if x > 0.0 { Ok(()) } else { Err(BeamError::NotPositive { field: field(), value: x }) }
}

fn check_non_negative(field: impl Fn() -> String, x: f64) -> Result<(), BeamError> {
    check_finite(&field, x)?;
    if x >= 0.0 { Ok(()) } else { Err(BeamError::Negative { field: field(), value: x }) }
}

/// Hermite cubic shape functions at `ξ ∈ [0, 1]` on an element of length `h`: values,
/// first and second derivatives with respect to `y`, for the dofs `(w₁, w₁', w₂, w₂')`.
fn hermite(xi: f64, h: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    let n = [1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)];
    let d = [(6.0 * x2 - 6.0 * xi) / h, 1.0 - 4.0 * xi + 3.0 * x2, (6.0 * xi - 6.0 * x2) / h, 3.0 * x2 - 2.0 * xi];
    let dd = [(12.0 * xi - 6.0) / (h * h), (6.0 * xi - 4.0) / h, (6.0 - 12.0 * xi) / (h * h), (6.0 * xi - 2.0) / h];
    (n, d, dd)
}

impl Beam {
    /// A uniform beam from `root` to `tip` with `elements` equal elements.
    pub fn uniform(root: f64, tip: f64, elements: usize, section: Section, root_condition: Root) -> Beam {
        let n = elements.max(1);
        Beam {
            nodes: (0..=n).map(|i| root + (tip - root) * i as f64 / n as f64).collect(),
            sections: vec![section; n],
            point_masses: Vec::new(),
            root: root_condition,
        }
    }

    /// Root station `nodes[0]`.
    pub fn root_station(&self) -> f64 {
        self.nodes[0]
    }

    /// Tip station (the last node).
    pub fn tip_station(&self) -> f64 {
        *self.nodes.last().expect("checked: at least two nodes")
    }

    /// Checks the input; every other method calls it.
    ///
    /// # Errors
    /// Fewer than two nodes, nodes not strictly increasing or not finite, a section count
    /// other than one per element, non-positive `EI`, `GJ`, `m`, `I_θ ≤ m x_cg²`, negative
    /// point masses or inertias, point masses outside the beam, a negative roll inertia.
    pub fn check(&self) -> Result<(), BeamError> {
        if self.nodes.len() < 2 {
            return Err(BeamError::TooFewNodes { count: self.nodes.len() });
        }
        for (i, &y) in self.nodes.iter().enumerate() {
            check_finite(|| format!("nodes[{i}]"), y)?;
            if i > 0 && y <= self.nodes[i - 1] {
                return Err(BeamError::NodesNotIncreasing { index: i, value: y, previous: self.nodes[i - 1] });
            }
        }
        let elements = self.nodes.len() - 1;
        if self.sections.len() != elements {
            return Err(BeamError::SectionCount { sections: self.sections.len(), elements });
        }
        for (i, s) in self.sections.iter().enumerate() {
            check_positive(|| format!("sections[{i}].bending_stiffness"), s.bending_stiffness)?;
            check_positive(|| format!("sections[{i}].torsional_stiffness"), s.torsional_stiffness)?;
            check_positive(|| format!("sections[{i}].mass_per_length"), s.mass_per_length)?;
            check_positive(|| format!("sections[{i}].torsional_inertia"), s.torsional_inertia)?;
            check_finite(|| format!("sections[{i}].cg_offset"), s.cg_offset)?;
            let minimum = s.mass_per_length * s.cg_offset * s.cg_offset;
            if s.torsional_inertia <= minimum {
                return Err(BeamError::InertiaTooSmall {
                    field: format!("sections[{i}].torsional_inertia"),
                    inertia: s.torsional_inertia,
                    minimum,
                });
            }
        }
        let (root, tip) = (self.root_station(), self.tip_station());
        for (i, p) in self.point_masses.iter().enumerate() {
            check_finite(|| format!("point_masses[{i}].y"), p.y)?;
            if p.y < root || p.y > tip {
                return Err(BeamError::PointMassOutside { index: i, y: p.y, root, tip });
            }
            check_non_negative(|| format!("point_masses[{i}].mass"), p.mass)?;
            check_non_negative(|| format!("point_masses[{i}].inertia"), p.inertia)?;
            check_finite(|| format!("point_masses[{i}].x_offset"), p.x_offset)?;
            let minimum = p.mass * p.x_offset * p.x_offset;
            // Relative slack for a pure point mass written as I = m x² in decimal digits.
            if p.inertia < minimum * (1.0 - 1e-12) {
                return Err(BeamError::InertiaTooSmall {
                    field: format!("point_masses[{i}].inertia"),
                    inertia: p.inertia,
                    minimum,
                });
            }
        }
        if let Root::FreeInRoll { roll_inertia } = self.root {
            check_non_negative(|| "root.roll_inertia".into(), roll_inertia)?;
        }
        Ok(())
    }

    /// The element containing `y` and the local coordinate `ξ ∈ [0, 1]`.
    fn locate(&self, y: f64) -> Result<(usize, f64), BeamError> {
        locate(&self.nodes, y)
    }

    /// Assembles stiffness and mass over all nodal degrees of freedom (see
    /// [`BeamMatrices`]).
    ///
    /// # Errors
    /// As [`Beam::check`].
    pub fn matrices(&self) -> Result<BeamMatrices, BeamError> {
        self.check()?;
        let n = DOFS_PER_NODE * self.nodes.len();
        let mut k = Mat::<f64>::zeros(n, n);
        let mut m = Mat::<f64>::zeros(n, n);
        for (e, s) in self.sections.iter().enumerate() {
            let h = self.nodes[e + 1] - self.nodes[e];
            // Local dofs (w₁, w₁', θ₁, w₂, w₂', θ₂) → global.
            let g = |a: usize| DOFS_PER_NODE * e + a;
            let wdof = [g(0), g(1), g(3), g(4)];
            let tdof = [g(2), g(5)];
            for &(xi, wq) in &GAUSS4 {
                let dy = wq * h;
                let (nw, _, ddw) = hermite(xi, h);
                let nt = [1.0 - xi, xi];
                let dt = [-1.0 / h, 1.0 / h];
                for a in 0..4 {
                    for b in 0..4 {
                        k[(wdof[a], wdof[b])] += dy * s.bending_stiffness * ddw[a] * ddw[b];
                        m[(wdof[a], wdof[b])] += dy * s.mass_per_length * nw[a] * nw[b];
                    }
                    for b in 0..2 {
                        let c = -dy * s.mass_per_length * s.cg_offset * nw[a] * nt[b];
                        m[(wdof[a], tdof[b])] += c;
                        m[(tdof[b], wdof[a])] += c;
                    }
                }
                for a in 0..2 {
                    for b in 0..2 {
                        k[(tdof[a], tdof[b])] += dy * s.torsional_stiffness * dt[a] * dt[b];
                        m[(tdof[a], tdof[b])] += dy * s.torsional_inertia * nt[a] * nt[b];
                    }
                }
            }
        }
        for p in &self.point_masses {
            let (e, xi) = self.locate(p.y)?;
            let h = self.nodes[e + 1] - self.nodes[e];
            let (nw, _, _) = hermite(xi, h);
            let g = |a: usize| DOFS_PER_NODE * e + a;
            let wdof = [g(0), g(1), g(3), g(4)];
            let tdof = [g(2), g(5)];
            let nt = [1.0 - xi, xi];
            for a in 0..4 {
                for b in 0..4 {
                    m[(wdof[a], wdof[b])] += p.mass * nw[a] * nw[b];
                }
                for b in 0..2 {
                    let c = -p.mass * p.x_offset * nw[a] * nt[b];
                    m[(wdof[a], tdof[b])] += c;
                    m[(tdof[b], wdof[a])] += c;
                }
            }
            for a in 0..2 {
                for b in 0..2 {
                    m[(tdof[a], tdof[b])] += p.inertia * nt[a] * nt[b];
                }
            }
        }
        if let Root::FreeInRoll { roll_inertia } = self.root {
            m[(1, 1)] += roll_inertia;
        }
        Ok(BeamMatrices { stiffness: k, mass: m })
    }

    /// The rigid roll mode `w = y`, `w' = 1`, `θ = 0` over all nodal dofs (roll angle 1).
    pub fn roll_vector(&self) -> Vec<f64> {
        let mut r = vec![0.0; DOFS_PER_NODE * self.nodes.len()];
        for (i, &y) in self.nodes.iter().enumerate() {
            r[DOFS_PER_NODE * i] = y;
            r[DOFS_PER_NODE * i + 1] = 1.0;
        }
        r
    }

    /// The `count` lowest modes, mass-normalized, ascending in frequency. Each elastic
    /// mode's sign makes its largest mass-weighted component (`|x_i| √M_ii`) positive; the
    /// roll mode has a positive roll angle.
    ///
    /// With [`Root::FreeInRoll`] the roll mode `r` (`w = y`) is known in closed form and
    /// strain-free (`K r = 0`); it is taken as mode 1 with `ω = 0` exactly and the elastic
    /// modes are solved in its `M`-orthogonal complement: `u = E v − r̂ (r̂ᵀ M E v)` with
    /// `E` the dofs other than the roll angle, which gives `K_c = Eᵀ K E` (the clamped-slope
    /// stiffness) and `M_c = Eᵀ M E − (Eᵀ M r̂)(r̂ᵀ M E)`. Solving the singular problem
    /// directly would leave a round-off "zero" of order `√(ε) ω_max`.
    ///
    /// # Errors
    /// As [`Beam::check`]; [`BeamError::ModeCount`] for `count` zero or above the number
    /// of free dofs; [`BeamError::MassNotPositiveDefinite`], [`BeamError::EigenSolve`].
    pub fn modes(&self, count: usize) -> Result<Modes, BeamError> {
        let BeamMatrices { stiffness: k, mass: m } = self.matrices()?;
        let n_full = k.nrows();
        // Free dofs: everything but the root node's three; FreeInRoll adds the roll angle.
        let interior: Vec<usize> = (DOFS_PER_NODE..n_full).collect();
        let available = interior.len() + usize::from(matches!(self.root, Root::FreeInRoll { .. }));
        if count == 0 || count > available {
            return Err(BeamError::ModeCount { requested: count, available });
        }
        let sub =
            |a: &Mat<f64>| Mat::<f64>::from_fn(interior.len(), interior.len(), |i, j| a[(interior[i], interior[j])]);
        let kc = sub(&k);
        let mut shapes = Mat::<f64>::zeros(n_full, count);
        let mut omega = Vec::with_capacity(count);
        match self.root {
            Root::Clamped => {
                let (w2, x) = generalized_eigen(&kc, &sub(&m), count)?;
                for p in 0..count {
                    omega.push(w2[p].sqrt());
                    for (i, &d) in interior.iter().enumerate() {
                        shapes[(d, p)] = x[(i, p)];
                    }
                }
                Ok(Modes { nodes: self.nodes.clone(), omega, shapes, rigid_modes: 0 })
            }
            Root::FreeInRoll { .. } => {
                let r = self.roll_vector();
                let mr: Vec<f64> = (0..n_full).map(|i| (0..n_full).map(|j| m[(i, j)] * r[j]).sum()).collect();
                let rho: f64 = r.iter().zip(&mr).map(|(a, b)| a * b).sum();
                let scale = 1.0 / rho.sqrt();
                // Eᵀ M r̂.
                let emr: Vec<f64> = interior.iter().map(|&d| mr[d] * scale).collect();
                let mc = Mat::<f64>::from_fn(interior.len(), interior.len(), |i, j| {
                    m[(interior[i], interior[j])] - emr[i] * emr[j]
                });
                omega.push(0.0);
                for d in 0..n_full {
                    shapes[(d, 0)] = r[d] * scale;
                }
                if count > 1 {
                    let (w2, v) = generalized_eigen(&kc, &mc, count - 1)?;
                    for p in 0..count - 1 {
                        omega.push(w2[p].sqrt());
                        let c: f64 = (0..interior.len()).map(|i| emr[i] * v[(i, p)]).sum();
                        for d in 0..n_full {
                            shapes[(d, p + 1)] = -r[d] * scale * c;
                        }
                        for (i, &d) in interior.iter().enumerate() {
                            shapes[(d, p + 1)] += v[(i, p)];
                        }
                    }
                }
                // Signs after the projection: largest mass-weighted component positive.
                for p in 1..count {
                    fix_sign(&mut shapes, p, &m);
                }
                Ok(Modes { nodes: self.nodes.clone(), omega, shapes, rigid_modes: 1 })
            }
        }
    }
}

fn locate(nodes: &[f64], y: f64) -> Result<(usize, f64), BeamError> {
    let (root, tip) = (nodes[0], nodes[nodes.len() - 1]);
    if !(y >= root && y <= tip) {
        return Err(BeamError::OutsideBeam { y, root, tip });
    }
    // The last element whose start is ≤ y.
    let e = nodes.partition_point(|&x| x <= y).saturating_sub(1).min(nodes.len() - 2);
    let h = nodes[e + 1] - nodes[e];
    Ok((e, ((y - nodes[e]) / h).clamp(0.0, 1.0)))
}

fn fix_sign(shapes: &mut Mat<f64>, p: usize, m: &Mat<f64>) {
    let mut best = 0;
    let mut best_val = 0.0;
    for i in 0..shapes.nrows() {
        let v = shapes[(i, p)].abs() * m[(i, i)].max(0.0).sqrt();
        if v > best_val {
            best_val = v;
            best = i;
        }
    }
    if shapes[(best, p)] < 0.0 {
        for i in 0..shapes.nrows() {
            shapes[(i, p)] = -shapes[(i, p)];
        }
    }
}

/// The `count` smallest eigenvalues (ascending) and their `M`-normalized eigenvectors of
/// `K x = λ M x`, `K` and `M` symmetric positive definite, each from whichever of two
/// symmetric eigen-solves resolves it better:
///
/// - the direct form: Cholesky `M = L Lᵀ`, `L⁻¹ K L⁻ᵀ u = λ u`, `x = L⁻ᵀ u`; its `λ_p`
///   come out to `n u λ_max` absolute (a backward-stable solve), `n u λ_max / λ_p`
///   relative: the high modes well, the low ones poorly when `K` spans many orders (on the
///   default fighter wing's planform, the root station's bending stiffness raised from
///   2.5e6 to 1e14 moved the first `ω²` by 2e-4, to 1e16 the fourth mode's `ω` by 2 %, and
///   from 1e18 some `ω²` came out negative: 0 Hz modes);
/// - the inverse form: Cholesky `K = R Rᵀ`, `R⁻¹ M R⁻ᵀ y = μ y` with `μ = 1/λ`, `x = R⁻ᵀ y /
///   √μ`; `λ_p` to `n u λ_p / λ_1` relative: the low modes well, whatever the stiffest
///   element.
///
/// A requested mode that neither resolves to [`MAX_OMEGA2_ERROR`] relative by these bounds
/// (or has no positive `λ` in either) is [`BeamError::Unresolved`]. Signs: largest
/// mass-weighted component positive.
fn generalized_eigen(k: &Mat<f64>, m: &Mat<f64>, count: usize) -> Result<(Vec<f64>, Mat<f64>), BeamError> {
    let n = m.nrows();
    assert!(k.nrows() == n && (1..=n).contains(&count), "generalized_eigen: shapes");
    let tolerance = n as f64 * f64::EPSILON;
    let direct = symmetric_pencil(k, m)?;
    let lambda_direct = |p: usize| direct.0[p];
    let lambda_max = lambda_direct(n - 1);
    // K fails its Cholesky factorization only in an extreme property range (a restrained
    // beam with positive stiffness has K positive definite): then the direct form alone.
    let inverse = symmetric_pencil(m, k).ok();
    let mut lambda = Vec::with_capacity(count);
    let mut x = Mat::<f64>::zeros(n, count);
    for p in 0..count {
        let mut best = (f64::INFINITY, f64::NAN);
        if lambda_direct(p) > 0.0 {
            best = (tolerance * lambda_max / lambda_direct(p), lambda_direct(p));
            x.col_mut(p).copy_from(direct.1.col(p));
        }
        if let Some((mu, y)) = &inverse {
            // μ ascending: the p-th smallest λ is the p-th largest μ.
            let (mu_p, mu_max) = (mu[n - 1 - p], mu[n - 1]);
            let bound = tolerance * mu_max / mu_p;
            if mu_p > 0.0 && bound < best.0 {
                best = (bound, 1.0 / mu_p);
                let scale = 1.0 / mu_p.sqrt();
                for i in 0..n {
                    x[(i, p)] = y[(i, n - 1 - p)] * scale;
                }
            }
        }
        let (bound, value) = best;
        if bound.is_nan() || bound > MAX_OMEGA2_ERROR {
            return Err(BeamError::Unresolved {
                mode: p + 1,
                omega2: value,
                bound,
                limit: MAX_OMEGA2_ERROR,
                omega2_min: lambda.first().copied().unwrap_or(value),
            });
        }
        lambda.push(value);
        fix_sign(&mut x, p, m);
    }
    Ok((lambda, x))
}

/// Eigenvalues (ascending) and `B`-normalized eigenvectors of `A x = λ B x` by Cholesky
/// `B = L Lᵀ` and the symmetric eigen-solve of `L⁻¹ A L⁻ᵀ`:
/// [`BeamError::MassNotPositiveDefinite`] when `B` is not positive definite (the errors
/// name `B` the mass: for the inverse form the caller discards them),
/// [`BeamError::EigenSolve`] when the solve fails.
fn symmetric_pencil(a: &Mat<f64>, b: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>), BeamError> {
    use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
    let n = b.nrows();
    let llt = b.llt(faer::Side::Lower).map_err(|_| BeamError::MassNotPositiveDefinite)?;
    let l = llt.L();
    let mut x = a.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), faer::Par::Seq);
    let mut c = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), faer::Par::Seq);
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let eig = c.self_adjoint_eigen(faer::Side::Lower).map_err(|_| BeamError::EigenSolve)?;
    let values: Vec<f64> = (0..n).map(|i| eig.S()[i]).collect();
    let mut vectors = eig.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), vectors.as_mut(), faer::Par::Seq);
    Ok((values, vectors))
}

/// The largest relative error bound of a requested mode's `ω²` that [`Beam::modes`]
/// accepts, the smaller of `n u λ_max / λ_p` and `n u λ_p / λ_1` (`n` dofs, `u` the unit
/// round-off): `ω` then to 5e-7, below the six digits the summaries print. The smaller of
/// the two is at most `n u √(λ_max / λ_1)`, so only a beam whose `ω²` span more than about
/// 2e15 (with 100 dofs) can fail, and only in its middle modes; the default fighter
/// wing's span 4.5e7.
pub const MAX_OMEGA2_ERROR: f64 = 1e-6;

impl Modes {
    /// Number of modes.
    pub fn n_modes(&self) -> usize {
        self.omega.len()
    }

    /// Nodal values `(w, w', θ)` of `mode` at node `node`.
    pub fn nodal(&self, mode: usize, node: usize) -> Shape {
        let d = DOFS_PER_NODE * node;
        Shape { w: self.shapes[(d, mode)], slope: self.shapes[(d + 1, mode)], twist: self.shapes[(d + 2, mode)] }
    }

    /// `(w, dw/dy, θ)` of `mode` at station `y`, interpolated with the element shape
    /// functions (Hermite cubic for `w`, linear for `θ`): the same fields the mass and
    /// stiffness matrices were built from.
    ///
    /// # Errors
    /// [`BeamError::OutsideBeam`] for `y` outside `[root, tip]` (or NaN).
    ///
    /// # Panics
    /// If `mode ≥ n_modes()` (an internal indexing bug).
    pub fn shape(&self, mode: usize, y: f64) -> Result<Shape, BeamError> {
        assert!(mode < self.n_modes(), "mode {mode} of {}", self.n_modes());
        let (e, xi) = locate(&self.nodes, y)?;
        let h = self.nodes[e + 1] - self.nodes[e];
        let (n, d, _) = hermite(xi, h);
        let a = self.nodal(mode, e);
        let b = self.nodal(mode, e + 1);
        let dofs = [a.w, a.slope, b.w, b.slope];
        Ok(Shape {
            w: (0..4).map(|i| n[i] * dofs[i]).sum(),
            slope: (0..4).map(|i| d[i] * dofs[i]).sum(),
            twist: (1.0 - xi) * a.twist + xi * b.twist,
        })
    }

    /// Frequencies in hertz.
    pub fn hertz(&self) -> Vec<f64> {
        self.omega.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect()
    }
}
