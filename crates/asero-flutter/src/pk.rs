//! The p-k method on the tabulated `Q(ik)`: root loci, flutter and divergence points in the
//! frequency domain, without a rational approximation. With [`crate::kmethod`] it is the
//! independent reference that asero's state-space flutter results are checked against.
//!
//! # Equations
//!
//! In the model file's sign (the generalized aerodynamic force is `+q Q ξ`, Nastran's
//! `M ü + K u = q QHH u`), the structural equations for motion `ξ e^{pt}` are
//!
//! ```text
//! (M p² + B p + K − q Q(ik)) ξ = 0,     q = ½ ρ V²,   k = ω b / V,   ω = Im p,
//! ```
//!
//! with `M`, `B`, `K` the structural partition of the model and `Q` its `n_s × n_s` block
//! `Q_ss` (control and gust columns play no part in flutter). `Q` is known only on the
//! imaginary axis; the p-k method (Hassig, "An Approximate True Damping Solution of the
//! Flutter Equation by Determinant Iteration", J. Aircraft 8(11), 1971) evaluates it at the
//! reduced frequency of the root itself and iterates `k` to consistency. We use Nastran's
//! form of it (MSC Nastran *Aeroelastic Analysis User's Guide*, sec. "The PK method of
//! flutter solution"): with `Q = Q_R + i Q_I` at `k`, the aerodynamic term is split into a
//! stiffness `q Q_R` and a damping `q (b/V) Q_I / k` (exact for harmonic motion, `p = iω`:
//! `i ω (b/V) Q_I/k = i Q_I`), and the roots are the eigenvalues of the real first-order
//! system
//!
//! ```text
//! A(k) = [ 0                       I                          ]
//!        [ −M⁻¹ (K − q Q_R(k))     −M⁻¹ (B − q (b/V) Q_I(k)/k) ].
//! ```
//!
//! For each branch, `k` starts from the prediction of the branch's root and is iterated
//! until `k = |Im p| b / V` for the root of `A(k)` assigned to the branch (secant steps on
//! the residual `|Im p(k)| b/V − k` after a first fixed-point step), to
//! `|Δk| ≤ k_tolerance · max(k, 10⁻³)` ([`PkSettings::k_tolerance`]). A real root has
//! `k = 0`: it is consistent at once. The damping is Nastran's `g = 2 Re p / |Im p|`
//! (the PK method's `p = ω (γ ± i)`, `g = 2γ`); for a real root it is `±∞` and the root
//! is marked [`RootKind::Real`]. `Q_I / k` and `Q` between the tabulated `k` come from
//! [`Interpolation`] (module `interp`: natural cubic spline by default); `k` above the
//! table is never extrapolated: the root is solved with `Q` at the top of the table and
//! the point is marked [`PointStatus::BeyondTable`].
//!
//! At `Re p = 0` the p-k equations are `(−ω² M + iω B + K − q Q(ik)) ξ = 0`, the k-method's
//! equations at `g = 0` ([`crate::kmethod`]): the two methods share their flutter points
//! (for `B = 0`), to the tolerance of the iterations.
//!
//! # Sweeps, tracking and crossings
//!
//! The swept parameter `s` is `V` at fixed density ([`Sweep::Velocity`]) or `q` at fixed
//! `V` ([`Sweep::DynamicPressure`]; the density is then `2q/V²`), on
//! [`PkSettings::steps`] equal intervals. The branches are labelled by structural mode at
//! `q = 0` (the in-vacuo roots, each given the mode of largest kinetic-energy share by an
//! optimal assignment) and carried to the start of the sweep by a lead-in from `q = 0` at the
//! starting speed. From one parameter value to the next each branch's root is predicted by
//! linear extrapolation, and the roots of `A(k)` are assigned to branches by the Hungarian
//! algorithm (Kuhn 1955, Munkres 1957) on the cost `|p − p_pred| / max(|p_pred|, p_floor) +
//! w (1 − MAC)`, MAC the modal assurance criterion between the structural parts of the
//! eigenvectors. A step is halved ([`TrackingSettings`]) when an assignment is ambiguous
//! (the assigned root not clearly the branch's cheapest), a root lands far from its
//! prediction (relative to its size or to its movement over the previous step), two
//! branches land on one root, or two branches pass each other closer than they move in
//! the step (the test that tells a veering from a crossing); after
//! [`TrackingSettings::max_halvings`] the step is accepted and flagged
//! [`Tracking::Ambiguous`] (a true crossing or coalescence). All `n_s` branches are
//! tracked, heavily damped ones included. For the `k` iteration of each branch the roots
//! of its own `A(k)` are assigned to all branches' predictions, so that a branch cannot
//! take a root another branch explains better.
//!
//! Every sign change of `Re p` on a branch is refined by Brent's method (Brent 1973) on
//! the tracked root's `Re p(s)`, re-converging `k` at each trial, to a relative width
//! [`PkSettings::refine_tolerance`] in `s`. An oscillatory root crossing is a
//! [`FlutterPoint`], a real root crossing a [`DivergencePoint`]; a destabilizing crossing
//! followed by a stabilizing one on the same branch records the latter in
//! `restabilizes_at_q` (a hump mode). A crossing whose points were beyond the table or
//! did not converge is not called flutter: it is listed in [`PkResult::excluded`] with its
//! reason. No crossing in the range is an ordinary result (empty lists). Sign changes
//! within one step of the grid that return within the same step are not seen: choose
//! `steps` accordingly.
//!
//! ```
//! use asero_flutter::pk::{pk_flutter, PkSettings};
//! use asero_flutter::Sweep;
//! // Hodges & Pierce's section (b = 1, ω_α = 1, ρ = 1), tables up to k = 1.
//! let model = asero_aero::Samples::typical_section_2dof();
//! let sweep = Sweep::Velocity { density: 1.0, v_min: 1.2, v_max: 2.6 };
//! let result = pk_flutter(&model, sweep, &PkSettings::default())?;
//! let f = &result.flutter[0];
//! assert_eq!(f.branch, "alpha");
//! // 2.1839 with dense tables; the sample's eight tables are good to a few 1e-3.
//! assert!((f.velocity - 2.184).abs() < 0.01);
//! # Ok::<(), asero_flutter::pk::FlutterError>(())
//! ```

use crate::eigen::{Vectors, eigen};
use crate::interp::{QAt, TabulatedQ};
use crate::types::{Direction, DivergencePoint, FlutterPoint, Sweep};
use asero_model::{Model, ModelError};
use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub(crate) use tracking::{Pred, Root, continuation};

/// How `Q(ik)` is interpolated between the tabulated reduced frequencies (see module
/// `interp` for the equations).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// Natural cubic spline per real and imaginary entry (de Boor 1978): `O(h⁴)` error
    /// inside the table. The default, for accuracy on the tables of typical decks.
    #[default]
    CubicSpline,
    /// Piecewise linear (Nastran's FLUTTER `IMETH = L`): `O(h²)` error.
    Linear,
}

/// Bad input to [`pk_flutter`] or [`crate::kmethod::k_method`]. Each variant names the
/// field.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FlutterError {
    /// A NaN or infinite number.
    #[error("{field}: value {value} is not finite")]
    NonFinite {
        /// The field, e.g. `sweep.velocity.v_min`.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number outside its allowed range.
    #[error("{field}: value {value} is out of range: {reason}")]
    OutOfRange {
        /// The field.
        field: String,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        reason: &'static str,
    },
    /// A sweep range whose end equals its start.
    #[error("{field}: the range {min} .. {max} is empty; the end must exceed the start")]
    EmptyRange {
        /// The range, e.g. `sweep.velocity` (`v_min .. v_max`).
        field: String,
        /// Its start.
        min: f64,
        /// Its end.
        max: f64,
    },
    /// A sweep range whose end lies below its start.
    #[error("{field}: the range {min} .. {max} is reversed; the end must exceed the start")]
    ReversedRange {
        /// The range.
        field: String,
        /// Its start.
        min: f64,
        /// Its end.
        max: f64,
    },
    /// A count or setting that must be positive is not.
    #[error("{field}: {value} is out of range: {reason}")]
    CountOutOfRange {
        /// The field.
        field: String,
        /// The value.
        value: usize,
        /// The allowed range, in words.
        reason: &'static str,
    },
    /// A model feature the method does not handle.
    #[error("{field}: {reason}")]
    Unsupported {
        /// The model field.
        field: String,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The model fails [`Model::validate`].
    #[error("invalid model: {0}")]
    Model(#[from] ModelError),
}

/// Settings of the mode tracking shared by the p-k and k methods.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackingSettings {
    /// Weight `w` of `1 − MAC` in the assignment cost (the eigenvalue distance is relative,
    /// so both terms are of order one). Default 1: neither dominates.
    pub mac_weight: f64,
    /// A branch's assignment is ambiguous when its cost exceeds this fraction of the cost
    /// of its next-best root. Default 0.5: the assigned root must be at least twice as
    /// close as any other.
    pub ambiguity_ratio: f64,
    /// A root that moved more than this fraction of `max(|p_pred|, p_floor)` from its
    /// linear prediction makes the step too long. Default 0.2.
    pub max_relative_jump: f64,
    /// A root whose distance from its linear prediction exceeds this fraction of its
    /// expected movement over the step (its movement over the previous step, scaled by
    /// the step length), plus `10⁻⁶ max(|p_pred|, p_floor)`, makes the step too long.
    /// This is what tells a veering (the eigenvalue continues, the eigenvector turns) from
    /// a crossing (the eigenvector continues) when one step jumps over either: a wrong
    /// assignment lands a gap away from the prediction. Default 0.5: a linear predictor's
    /// error is `½ h² |p''|` against a movement `h |p'|`, far below it on a resolved locus.
    pub prediction_ratio: f64,
    /// Two branches whose roots, moving linearly over the step, pass closer to each other
    /// than this fraction of the larger of their movements make the step too long: a
    /// veering (roots approach, mode shapes swap, eigenvalues continue) is only told from a
    /// crossing (mode shapes continue) once the steps are short against the gap. A true
    /// crossing (the gap closes) is refined to [`TrackingSettings::max_halvings`] and
    /// flagged. Default 1.
    pub close_ratio: f64,
    /// How often one step may be halved before it is accepted and flagged
    /// [`Tracking::Ambiguous`]. Default 10 (steps down to 1/1024 of the grid).
    pub max_halvings: u32,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        TrackingSettings {
            mac_weight: 1.0,
            ambiguity_ratio: 0.5,
            max_relative_jump: 0.2,
            prediction_ratio: 0.5,
            close_ratio: 1.0,
            max_halvings: 10,
        }
    }
}

/// Settings of [`pk_flutter`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkSettings {
    /// Number of equal intervals of the swept parameter. Default 100 (halved locally by
    /// the tracking as needed).
    pub steps: usize,
    /// Interpolation of `Q` in `k`. Default [`Interpolation::CubicSpline`].
    pub interpolation: Interpolation,
    /// Convergence of the `k` iteration: `|k(p) − k| ≤ k_tolerance · max(k, 10⁻³)`.
    /// Default `1e-12`, far tighter than Nastran's FLUTTER default `EPS = 10⁻³`, because
    /// this is a reference solution; secant steps reach it in a few iterations.
    pub k_tolerance: f64,
    /// Most iterations of `k` per root; beyond, the point is
    /// [`PointStatus::NotConverged`] (unless the branch's root at `k = 0` is real, a
    /// consistent real root). Default 100: enough for 50 bisections of a bracket after
    /// the secant steps fail.
    pub max_iterations: usize,
    /// Relative width in the swept parameter to which a crossing is refined. Default
    /// `1e-12`, so that the reported points are good to `1e-10` relative.
    pub refine_tolerance: f64,
    /// Steps of the lead-in from `q = 0` to the start of the sweep (at the starting speed)
    /// that carries the structural labels. Default 10.
    pub lead_in_steps: usize,
    /// Mode tracking.
    pub tracking: TrackingSettings,
}

impl Default for PkSettings {
    fn default() -> Self {
        PkSettings {
            steps: 100,
            interpolation: Interpolation::CubicSpline,
            k_tolerance: 1e-12,
            max_iterations: 100,
            refine_tolerance: 1e-12,
            lead_in_steps: 10,
            tracking: TrackingSettings::default(),
        }
    }
}

/// Whether a root is oscillatory or real.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RootKind {
    /// `Im p > 0`.
    Oscillatory,
    /// `Im p = 0` (to round-off): `k = 0`, `g = ±∞`.
    Real,
}

/// How the `k` iteration of one point ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PointStatus {
    /// `k` consistent with the root to [`PkSettings::k_tolerance`].
    Converged,
    /// [`PkSettings::max_iterations`] reached.
    NotConverged {
        /// The last residual `|Im p| b / V − k`.
        residual: f64,
    },
    /// The root asks for a `k` above the largest tabulated one; it was solved with `Q` at
    /// the top of the table and is not a valid p-k root.
    BeyondTable {
        /// The reduced frequency the root asks for.
        k_wanted: f64,
    },
}

/// Whether the step that produced a point was assigned unambiguously.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tracking {
    /// Unambiguous.
    Clear,
    /// Accepted after [`TrackingSettings::max_halvings`] without a clear assignment
    /// (coalescing roots, a real root splitting): branch identities may swap here.
    Ambiguous,
}

/// One root of one branch at one value of the swept parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkPoint {
    /// Dynamic pressure.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
    /// Density.
    pub density: f64,
    /// Reduced frequency at which `Q` was evaluated (`= ω b / V` when converged).
    pub k: f64,
    /// Frequency `ω = |Im p|`, rad/s.
    pub omega: f64,
    /// Nastran's damping `g = 2 Re p / |Im p|` (`±∞` for a real root).
    pub damping_g: f64,
    /// The root `p` (rad/s), `Im p ≥ 0`.
    pub eigenvalue: Complex64,
    /// Oscillatory or real.
    pub kind: RootKind,
    /// How the `k` iteration ended.
    pub status: PointStatus,
    /// Iterations of `k` spent.
    pub iterations: usize,
    /// How the step was assigned.
    pub tracking: Tracking,
}

/// One tracked branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkBranch {
    /// The structural mode it starts from at `q = 0`.
    pub label: String,
    /// Its roots along the sweep, in parameter order (grid points and halved steps).
    pub points: Vec<PkPoint>,
}

/// Why a crossing is not reported as flutter or divergence.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Exclusion {
    /// The root's `k` lies above the table.
    BeyondTable {
        /// The reduced frequency the root asks for.
        k_wanted: f64,
    },
    /// The `k` iteration did not converge at the crossing.
    NotConverged,
    /// The refinement could not evaluate the branch (k-method: a root without a real
    /// frequency inside the bracket).
    RefinementFailed,
    /// k-method at fixed speed: the side of the matched point that is unstable could not
    /// be determined.
    DirectionUndetermined,
}

/// A sign change of the damping that is not reported as flutter or divergence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExcludedCrossing {
    /// Dynamic pressure at the crossing.
    pub q: f64,
    /// True air speed at the crossing.
    pub velocity: f64,
    /// Reduced frequency of the root (the wanted one when beyond the table).
    pub k: f64,
    /// Branch label.
    pub branch: String,
    /// Why it is excluded.
    pub reason: Exclusion,
}

/// Summary of a p-k solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PkStatus {
    /// Every point converged inside the table and every step was assigned clearly.
    Clean,
    /// Some points are flagged; see [`PkDiagnostics`].
    Flagged,
}

/// Counters of a p-k solution (pinned by tests, so that an algorithm change shows up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PkDiagnostics {
    /// Points of the sweep with [`PointStatus::NotConverged`].
    pub not_converged: usize,
    /// Points of the sweep with [`PointStatus::BeyondTable`].
    pub beyond_table: usize,
    /// Steps accepted as [`Tracking::Ambiguous`].
    pub ambiguous_steps: usize,
    /// Eigenvalue problems solved, lead-in and refinement included.
    pub eigen_solves: usize,
}

/// The result of [`pk_flutter`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkResult {
    /// The sweep solved.
    pub sweep: Sweep,
    /// One branch per structural mode, in the order of the model's modes.
    pub branches: Vec<PkBranch>,
    /// Flutter crossings (both directions), in parameter order.
    pub flutter: Vec<FlutterPoint>,
    /// Divergence crossings, in parameter order.
    pub divergence: Vec<DivergencePoint>,
    /// Crossings not reported as flutter or divergence, with the reason.
    pub excluded: Vec<ExcludedCrossing>,
    /// Summary.
    pub status: PkStatus,
    /// Counters.
    pub diagnostics: PkDiagnostics,
}

/// Absolute floor of the `k` tolerance: `|Δk| ≤ tol · max(k, K_FLOOR)`.
const K_FLOOR: f64 = 1e-3;

/// Most Brent iterations of a refinement (Brent's method needs at most about
/// `log2(range/tol)²` steps; 200 is never reached in practice).
pub(crate) const MAX_BRENT: usize = 200;

/// The flight condition at one parameter value.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Condition {
    pub q: f64,
    pub velocity: f64,
    pub density: f64,
}

/// The flight condition of `sweep` at parameter `s`.
pub(crate) fn condition(sweep: &Sweep, s: f64) -> Condition {
    match *sweep {
        Sweep::Velocity { density, .. } => Condition { q: 0.5 * density * s * s, velocity: s, density },
        Sweep::DynamicPressure { velocity, .. } => {
            Condition { q: s, velocity, density: 2.0 * s / (velocity * velocity) }
        }
    }
}

fn check_finite(field: &str, x: f64) -> Result<(), FlutterError> {
    if x.is_finite() { Ok(()) } else { Err(FlutterError::NonFinite { field: field.into(), value: x }) }
}

pub(crate) fn check_positive(field: &str, x: f64) -> Result<(), FlutterError> {
    check_finite(field, x)?;
    if x > 0.0 {
        Ok(())
    } else {
        Err(FlutterError::OutOfRange { field: field.into(), value: x, reason: "must be positive" })
    }
}

fn check_range(field: &str, min: f64, max: f64) -> Result<(), FlutterError> {
    if max == min {
        Err(FlutterError::EmptyRange { field: field.into(), min, max })
    } else if max < min {
        Err(FlutterError::ReversedRange { field: field.into(), min, max })
    } else {
        Ok(())
    }
}

/// Validates a sweep and returns its parameter range `(s_min, s_max)`.
pub(crate) fn check_sweep(sweep: &Sweep) -> Result<(f64, f64), FlutterError> {
    match *sweep {
        Sweep::Velocity { density, v_min, v_max } => {
            check_positive("sweep.velocity.density", density)?;
            check_positive("sweep.velocity.v_min", v_min)?;
            check_finite("sweep.velocity.v_max", v_max)?;
            check_range("sweep.velocity (v_min .. v_max)", v_min, v_max)?;
            Ok((v_min, v_max))
        }
        Sweep::DynamicPressure { velocity, q_min, q_max } => {
            check_positive("sweep.dynamic_pressure.velocity", velocity)?;
            check_finite("sweep.dynamic_pressure.q_min", q_min)?;
            if q_min < 0.0 {
                return Err(FlutterError::OutOfRange {
                    field: "sweep.dynamic_pressure.q_min".into(),
                    value: q_min,
                    reason: "must not be negative",
                });
            }
            check_finite("sweep.dynamic_pressure.q_max", q_max)?;
            check_range("sweep.dynamic_pressure (q_min .. q_max)", q_min, q_max)?;
            Ok((q_min, q_max))
        }
    }
}

pub(crate) fn check_count(field: &str, value: usize) -> Result<(), FlutterError> {
    if value >= 1 {
        Ok(())
    } else {
        Err(FlutterError::CountOutOfRange { field: field.into(), value, reason: "must be at least 1" })
    }
}

impl TrackingSettings {
    pub(crate) fn check(&self, prefix: &str) -> Result<(), FlutterError> {
        check_finite(&format!("{prefix}.mac_weight"), self.mac_weight)?;
        if self.mac_weight < 0.0 {
            return Err(FlutterError::OutOfRange {
                field: format!("{prefix}.mac_weight"),
                value: self.mac_weight,
                reason: "must not be negative",
            });
        }
        check_positive(&format!("{prefix}.ambiguity_ratio"), self.ambiguity_ratio)?;
        if self.ambiguity_ratio > 1.0 {
            return Err(FlutterError::OutOfRange {
                field: format!("{prefix}.ambiguity_ratio"),
                value: self.ambiguity_ratio,
                reason: "must not exceed 1",
            });
        }
        check_positive(&format!("{prefix}.max_relative_jump"), self.max_relative_jump)?;
        check_positive(&format!("{prefix}.prediction_ratio"), self.prediction_ratio)?;
        check_positive(&format!("{prefix}.close_ratio"), self.close_ratio)
    }
}

impl PkSettings {
    fn check(&self) -> Result<(), FlutterError> {
        check_count("settings.steps", self.steps)?;
        check_count("settings.max_iterations", self.max_iterations)?;
        check_count("settings.lead_in_steps", self.lead_in_steps)?;
        check_positive("settings.k_tolerance", self.k_tolerance)?;
        check_positive("settings.refine_tolerance", self.refine_tolerance)?;
        self.tracking.check("settings.tracking")
    }
}

/// `n + 1` equally spaced values from `a` to `b` (the ends exact).
pub(crate) fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| if i == n { b } else { a + (b - a) * i as f64 / n as f64 }).collect()
}

/// Mode tracking: candidates, the Hungarian assignment and parameter continuation with
/// step halving, shared by the p-k and k methods.
pub(crate) mod tracking {
    use super::TrackingSettings;
    use num_complex::Complex64;

    /// A branch's predicted root and eigenvector.
    #[derive(Clone, Debug)]
    pub struct Pred {
        pub value: Complex64,
        pub vector: Vec<Complex64>,
        /// Expected movement of the root over the step (`None`: unknown, first step).
        pub movement: Option<f64>,
    }

    /// A root assigned to a branch.
    #[derive(Clone, Debug)]
    pub struct Root<E> {
        pub value: Complex64,
        pub vector: Vec<Complex64>,
        /// Cost of the assigned root over the cost of the branch's next-best root.
        pub ambiguity: f64,
        pub extra: E,
    }

    /// A candidate root and its (structural, unit-norm) eigenvector.
    #[derive(Clone, Debug)]
    pub struct Candidate {
        pub value: Complex64,
        pub vector: Vec<Complex64>,
    }

    /// One accepted parameter value.
    #[derive(Clone, Debug)]
    pub struct Step<E> {
        pub s: f64,
        pub roots: Vec<Root<E>>,
        /// Per branch: accepted without a clear assignment.
        pub flagged: Vec<bool>,
    }

    impl<E> Step<E> {
        /// Whether any branch of the step is flagged.
        pub fn ambiguous(&self) -> bool {
            self.flagged.iter().any(|&f| f)
        }
    }

    /// Modal assurance criterion `|aᴴb|² / (|a|² |b|²)`.
    pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
        let ab: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
        let aa: f64 = a.iter().map(|x| x.norm_sqr()).sum();
        let bb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
        if aa == 0.0 || bb == 0.0 { 0.0 } else { ab.norm_sqr() / (aa * bb) }
    }

    /// Assignment cost of candidate `c` to a branch predicted at `p`.
    pub fn cost(p: &Pred, c: &Candidate, floor: f64, w: f64) -> f64 {
        let d = (c.value - p.value).norm() / p.value.norm().max(floor);
        let v = d + w * (1.0 - mac(&p.vector, &c.vector)).max(0.0);
        if v.is_finite() { v } else { 1e300 }
    }

    /// Minimum-cost assignment of `n` rows to distinct columns of an `n × m` cost matrix,
    /// `n ≤ m`, by the `lsap` crate (Jonker–Volgenant, SciPy's `linear_sum_assignment`,
    /// also used by the state-space tracker). Returns the column of each row.
    pub fn hungarian(cost: &[Vec<f64>]) -> Vec<usize> {
        let n = cost.len();
        if n == 0 {
            return Vec::new();
        }
        let m = cost[0].len();
        assert!(n <= m, "hungarian: more rows than columns");
        let flat: Vec<f64> = cost.iter().flat_map(|r| r.iter().copied()).collect();
        let (rows, cols) = lsap::solve(n, m, &flat, false).expect("a finite cost matrix has an assignment");
        let mut out = vec![0usize; n];
        for (r, c) in rows.into_iter().zip(cols) {
            out[r] = c;
        }
        out
    }

    /// Assigns candidates to all predicted branches; returns each branch's candidate index
    /// and its ambiguity.
    pub fn assign(preds: &[Pred], cands: &[Candidate], floor: f64, w: f64) -> (Vec<usize>, Vec<f64>) {
        let c: Vec<Vec<f64>> = preds.iter().map(|p| cands.iter().map(|c| cost(p, c, floor, w)).collect()).collect();
        let a = hungarian(&c);
        let amb = (0..preds.len())
            .map(|b| {
                let own = c[b][a[b]];
                let second = (0..cands.len()).filter(|&j| j != a[b]).map(|j| c[b][j]).fold(f64::INFINITY, f64::min);
                if !second.is_finite() {
                    0.0
                } else if second > 0.0 {
                    own / second
                } else if own > 0.0 {
                    f64::INFINITY
                } else {
                    1.0
                }
            })
            .collect();
        (a, amb)
    }

    /// Linear prediction of every branch at `s` from the last two accepted steps.
    pub fn predict<E>(steps: &[Step<E>], s: f64) -> Vec<Pred> {
        let last = &steps[steps.len() - 1];
        let prev = (steps.len() >= 2).then(|| &steps[steps.len() - 2]);
        last.roots
            .iter()
            .enumerate()
            .map(|(b, r)| {
                let (value, movement) = match prev {
                    Some(p) if p.s != last.s => {
                        let ratio = (s - last.s) / (last.s - p.s);
                        let d = r.value - p.roots[b].value;
                        (r.value + d * ratio, Some(d.norm() * ratio.abs()))
                    }
                    _ => (r.value, None),
                };
                Pred { value, vector: r.vector.clone(), movement }
            })
            .collect()
    }

    /// Closest approach of two roots moving linearly from `a0`, `b0` to `a1`, `b1`.
    fn closest(a0: Complex64, a1: Complex64, b0: Complex64, b1: Complex64) -> f64 {
        let d0 = a0 - b0;
        let dd = (a1 - a0) - (b1 - b0);
        let n = dd.norm_sqr();
        let t = if n > 0.0 { (-(d0.conj() * dd).re / n).clamp(0.0, 1.0) } else { 0.0 };
        (d0 + dd * t).norm()
    }

    /// Which branches of a step from `last` are assigned acceptably: clearly (ambiguity
    /// within the ratio), near their prediction, not on the same root as another branch,
    /// and not passing another branch closer than the step's movement.
    pub fn acceptable<E>(
        last: &[Root<E>],
        roots: &[Root<E>],
        preds: &[Pred],
        floor: f64,
        t: &TrackingSettings,
    ) -> Vec<bool> {
        let mut ok: Vec<bool> = roots
            .iter()
            .zip(preds)
            .map(|(r, p)| {
                let miss = (r.value - p.value).norm();
                let scale = p.value.norm().max(floor);
                r.ambiguity <= t.ambiguity_ratio
                    && miss <= t.max_relative_jump * scale
                    && p.movement.is_none_or(|m| miss <= t.prediction_ratio * m + 1e-6 * scale)
            })
            .collect();
        for a in 0..roots.len() {
            for b in a + 1..roots.len() {
                let scale = roots[a].value.norm().max(roots[b].value.norm()).max(floor);
                let (a0, a1, b0, b1) = (last[a].value, roots[a].value, last[b].value, roots[b].value);
                let moved = (a1 - a0).norm().max((b1 - b0).norm());
                if (a1 - b1).norm() <= 1e-9 * scale || closest(a0, a1, b0, b1) < t.close_ratio * moved {
                    ok[a] = false;
                    ok[b] = false;
                }
            }
        }
        ok
    }

    /// The solver of one parameter value: given the predictions of all branches, the roots
    /// of all branches (or, with `Some(b)`, of branch `b`, the others copied from the
    /// predictions).
    pub type Solver<'a, E> = dyn FnMut(f64, &[Pred], Option<usize>) -> Vec<Root<E>> + 'a;

    /// Continuation of the branches `first` (at `grid[0]`) over `grid`, halving steps whose
    /// assignment is not acceptable. After a step accepted only at the halving limit, the
    /// following steps double until the grid point is reached (accepted flagged if still
    /// unclear), so a persistent ambiguity costs `O(max_halvings)` steps, not `2^max`.
    pub fn continuation<E: Clone>(
        grid: &[f64],
        first: Vec<Root<E>>,
        t: &TrackingSettings,
        floor: f64,
        solve: &mut Solver<'_, E>,
    ) -> Vec<Step<E>> {
        let flagged = vec![false; first.len()];
        let mut steps = vec![Step { s: grid[0], roots: first, flagged }];
        for &target in &grid[1..] {
            let mut forced_h: Option<f64> = None;
            while steps[steps.len() - 1].s != target {
                let s0 = steps[steps.len() - 1].s;
                let remaining = target - s0;
                let mut h = match forced_h {
                    Some(hf) if (2.0 * hf).abs() < remaining.abs() => 2.0 * hf,
                    _ => remaining,
                };
                let mut halvings = 0;
                loop {
                    let s = if h == remaining { target } else { s0 + h };
                    let preds = predict(&steps, s);
                    let roots = solve(s, &preds, None);
                    let branch_ok = acceptable(&steps[steps.len() - 1].roots, &roots, &preds, floor, t);
                    let ok = branch_ok.iter().all(|&o| o);
                    if ok || halvings >= t.max_halvings || forced_h.is_some() {
                        forced_h = if ok { None } else { Some(h) };
                        steps.push(Step { s, roots, flagged: branch_ok.iter().map(|o| !o).collect() });
                        break;
                    }
                    h *= 0.5;
                    halvings += 1;
                }
            }
        }
        steps
    }
}

/// Brent's method (Brent 1973, *Algorithms for Minimization without Derivatives*, ch. 4)
/// for a root of `f` in `[a, b]` with `f(a) f(b) < 0`, to an interval of relative width
/// `rel_tol`. Returns the best abscissa. A non-finite `f` stops it (returns `None`).
pub(crate) fn brent(mut f: impl FnMut(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64, rel_tol: f64) -> Option<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    let tol = rel_tol * a.abs().max(b.abs());
    for _ in 0..MAX_BRENT {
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
            return Some(b);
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
    Some(b)
}

/// For each branch (a structural eigenvector), the mode it is labelled with: an optimal
/// one-to-one assignment maximizing the kinetic-energy shares `|x_i|² M_ii / Σ_j |x_j|² M_jj`.
pub(crate) fn label_modes(model: &Model, vectors: &[Vec<Complex64>]) -> Vec<usize> {
    let n = model.n_modes();
    let cost: Vec<Vec<f64>> = vectors
        .iter()
        .map(|x| {
            let e: Vec<f64> = (0..n).map(|i| x[i].norm_sqr() * model.mass[i][i].abs()).collect();
            let total: f64 = e.iter().sum::<f64>().max(f64::MIN_POSITIVE);
            e.iter().map(|ei| 1.0 - ei / total).collect()
        })
        .collect();
    tracking::hungarian(&cost)
}

/// Matrix of a model's rows.
pub(crate) fn mat(rows: &[Vec<f64>]) -> Mat<f64> {
    Mat::from_fn(rows.len(), rows.len(), |i, j| rows[i][j])
}

/// What a p-k root carries besides its value and vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PkExtra {
    k: f64,
    status: PointStatus,
    iterations: usize,
}

/// The p-k equations of one model.
struct PkSystem<'m> {
    model: &'m Model,
    n: usize,
    b: f64,
    minv: Mat<f64>,
    minv_k: Mat<f64>,
    minv_b: Mat<f64>,
    q: TabulatedQ,
    floor: f64,
}

impl<'m> PkSystem<'m> {
    fn new(model: &'m Model, interpolation: Interpolation) -> PkSystem<'m> {
        let n = model.n_modes();
        let m = mat(&model.mass);
        let minv = m.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
        let minv_k = &minv * mat(&model.stiffness);
        let minv_b = &minv * mat(&model.damping_or_zero());
        PkSystem {
            model,
            n,
            b: model.semichord,
            minv,
            minv_k,
            minv_b,
            q: TabulatedQ::new(model, interpolation),
            floor: 1.0,
        }
    }

    /// `A(k)` at the condition; `qat = None` is the aerodynamics-free matrix (`q = 0`).
    fn state(&self, cond: Condition, qat: Option<&QAt>) -> Mat<f64> {
        let n = self.n;
        let (stiff, damp) = match qat {
            None => (self.minv_k.clone(), self.minv_b.clone()),
            Some(qa) => {
                let r = &self.minv * &qa.re;
                let i = &self.minv * &qa.im_over_k;
                let c = cond.q * self.b / cond.velocity;
                (
                    Mat::from_fn(n, n, |a, b| self.minv_k[(a, b)] - cond.q * r[(a, b)]),
                    Mat::from_fn(n, n, |a, b| self.minv_b[(a, b)] - c * i[(a, b)]),
                )
            }
        };
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => 0.0,
            (true, false) => {
                if j - n == i {
                    1.0
                } else {
                    0.0
                }
            }
            (false, true) => -stiff[(i - n, j)],
            (false, false) => -damp[(i - n, j - n)],
        })
    }

    /// The roots with `Im p ≥ 0` of `a` and the structural parts of their eigenvectors.
    fn candidates(&self, a: &Mat<f64>, solves: &mut usize) -> Vec<tracking::Candidate> {
        *solves += 1;
        let n = self.n;
        let roots = eigen(a, Vectors::Right);
        let right = roots.right.as_ref().expect("right eigenvectors were requested");
        (0..2 * n)
            .filter(|&j| roots.values[j].im >= 0.0)
            .map(|j| {
                let mut v: Vec<Complex64> = (0..n).map(|i| right[(i, j)]).collect();
                let norm = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
                if norm > 0.0 {
                    v.iter_mut().for_each(|x| *x /= norm);
                }
                tracking::Candidate { value: roots.values[j], vector: v }
            })
            .collect()
    }

    /// The in-vacuo roots (`q = 0`), one per mode in the model's order, at speed `v`.
    fn in_vacuo(&mut self, v: f64, solves: &mut usize) -> Vec<Root<PkExtra>> {
        let n = self.n;
        let a = self.state(Condition { q: 0.0, velocity: v, density: 0.0 }, None);
        let mut cands = self.candidates(&a, solves);
        // Oscillatory roots first, then the real ones by decreasing real part (a
        // zero-frequency or overdamped mode contributes its less stable root).
        cands.sort_by(|x, y| {
            let ox = x.value.im > 0.0;
            let oy = y.value.im > 0.0;
            oy.cmp(&ox).then(if ox { std::cmp::Ordering::Equal } else { y.value.re.total_cmp(&x.value.re) })
        });
        cands.truncate(n);
        let modes = label_modes(self.model, &cands.iter().map(|c| c.vector.clone()).collect::<Vec<_>>());
        let mut out: Vec<Option<Root<PkExtra>>> = vec![None; n];
        for (c, &mode) in cands.into_iter().zip(&modes) {
            let extra = PkExtra { k: c.value.im.abs() * self.b / v, status: PointStatus::Converged, iterations: 0 };
            out[mode] = Some(Root { value: c.value, vector: c.vector, ambiguity: 0.0, extra });
        }
        let out: Vec<Root<PkExtra>> = out.into_iter().map(|r| r.expect("one root per mode")).collect();
        self.floor = 1e-3 * out.iter().map(|r| r.value.norm()).fold(0.0, f64::max);
        if self.floor.is_nan() || self.floor <= 0.0 {
            self.floor = 1e-3;
        }
        out
    }

    /// Converges branch `b` at `cond`.
    fn converge(&self, cond: Condition, b: usize, preds: &[Pred], s: &PkSettings, solves: &mut usize) -> Root<PkExtra> {
        let v = cond.velocity;
        let k_of = |p: Complex64| p.im.abs() * self.b / v;
        let w = s.tracking.mac_weight;
        let pick = |a: &Mat<f64>, solves: &mut usize| {
            let cands = self.candidates(a, solves);
            let (asg, amb) = tracking::assign(preds, &cands, self.floor, w);
            (cands[asg[b]].clone(), amb[b])
        };
        if cond.q == 0.0 {
            let (c, amb) = pick(&self.state(cond, None), solves);
            let extra = PkExtra { k: k_of(c.value), status: PointStatus::Converged, iterations: 1 };
            return Root { value: c.value, vector: c.vector, ambiguity: amb, extra };
        }
        let k_max = self.q.k_max();
        let mut k = k_of(preds[b].value);
        let mut previous: Option<(f64, f64)> = None;
        // Bracket of the residual r(k) = |Im p(k)| b/V − k: r > 0 at `lo`, r < 0 at `hi`.
        let mut lo: Option<f64> = None;
        let mut hi: Option<f64> = None;
        let mut last = None;
        for it in 1..=s.max_iterations {
            let beyond = k > k_max;
            let k_eval = k.min(k_max);
            let qat = self.q.eval(k_eval).expect("k within the table");
            let (c, amb) = pick(&self.state(cond, Some(&qat)), solves);
            let k_new = k_of(c.value);
            let residual = k_new - k_eval;
            let done = |status| Root {
                value: c.value,
                vector: c.vector.clone(),
                ambiguity: amb,
                extra: PkExtra { k: k_eval, status, iterations: it },
            };
            if (beyond || k_eval == k_max) && k_new > k_max {
                return done(PointStatus::BeyondTable { k_wanted: k_new });
            }
            if residual.abs() <= s.k_tolerance * k_eval.max(K_FLOOR) {
                return done(PointStatus::Converged);
            }
            last = Some(done(PointStatus::NotConverged { residual: residual.abs() }));
            if residual > 0.0 {
                lo = Some(k_eval);
            } else {
                hi = Some(k_eval);
            }
            // Secant on r after a first fixed-point step; bisection of the bracket when the
            // secant step leaves it (the assignment may switch roots inside it).
            let mut next = match previous {
                Some((kp, rp)) if rp != residual => {
                    let ks = k_eval - residual * (k_eval - kp) / (residual - rp);
                    if ks.is_finite() && ks >= 0.0 { ks } else { k_new }
                }
                _ => k_new,
            };
            if let (Some(l), Some(h)) = (lo, hi) {
                let (a, z) = (l.min(h), l.max(h));
                if !(next > a && next < z) {
                    next = 0.5 * (a + z);
                }
            }
            previous = Some((k_eval, residual));
            k = next;
        }
        // No consistent oscillatory root: near the splitting of a pair on the real axis the
        // branch's consistent root may be the real one (k = 0).
        let qat = self.q.eval(0.0).expect("k = 0 within the table");
        let (c, amb) = pick(&self.state(cond, Some(&qat)), solves);
        if kind_of(c.value) == RootKind::Real {
            let extra = PkExtra { k: 0.0, status: PointStatus::Converged, iterations: s.max_iterations + 1 };
            return Root { value: c.value, vector: c.vector, ambiguity: amb, extra };
        }
        last.expect("at least one iteration")
    }

    /// All branches (or branch `only`) at `cond`.
    fn solve(
        &self,
        cond: Condition,
        preds: &[Pred],
        only: Option<usize>,
        s: &PkSettings,
        solves: &mut usize,
    ) -> Vec<Root<PkExtra>> {
        (0..self.n)
            .map(|b| match only {
                Some(o) if o != b => Root {
                    value: preds[b].value,
                    vector: preds[b].vector.clone(),
                    ambiguity: 0.0,
                    extra: PkExtra { k: 0.0, status: PointStatus::Converged, iterations: 0 },
                },
                _ => self.converge(cond, b, preds, s, solves),
            })
            .collect()
    }
}

/// Whether a root is real, to round-off.
fn kind_of(p: Complex64) -> RootKind {
    if p.im.abs() <= 8.0 * f64::EPSILON * p.norm() { RootKind::Real } else { RootKind::Oscillatory }
}

/// Nastran's `g = 2 Re p / |Im p|`; `±∞` for a real root.
fn damping_of(p: Complex64) -> f64 {
    match kind_of(p) {
        RootKind::Oscillatory => 2.0 * p.re / p.im.abs(),
        RootKind::Real => {
            if p.re == 0.0 {
                0.0
            } else {
                f64::INFINITY.copysign(p.re)
            }
        }
    }
}

/// Interpolated predictions between two accepted steps (vectors from the nearer one).
pub(crate) fn interpolate<E>(a: &tracking::Step<E>, b: &tracking::Step<E>, s: f64) -> Vec<Pred> {
    let t = (s - a.s) / (b.s - a.s);
    a.roots
        .iter()
        .zip(&b.roots)
        .map(|(ra, rb)| Pred {
            value: ra.value + (rb.value - ra.value) * t,
            vector: if t < 0.5 { ra.vector.clone() } else { rb.vector.clone() },
            movement: None,
        })
        .collect()
}

/// Sets `restabilizes_at_q` of each onset to the next end on the same branch.
pub(crate) fn mark_restabilization(flutter: &mut [FlutterPoint], order: impl Fn(&FlutterPoint) -> f64) {
    let n = flutter.len();
    for i in 0..n {
        if flutter[i].direction != Direction::Destabilizing {
            continue;
        }
        let key = order(&flutter[i]);
        let next = (0..n)
            .filter(|&j| flutter[j].branch == flutter[i].branch && order(&flutter[j]) > key)
            .min_by(|&x, &y| order(&flutter[x]).total_cmp(&order(&flutter[y])));
        if let Some(j) = next {
            if flutter[j].direction == Direction::Stabilizing {
                flutter[i].restabilizes_at_q = Some(flutter[j].q);
            }
        }
    }
}

/// Root loci, flutter and divergence points of `model` by the p-k method over `sweep`.
///
/// # Errors
/// [`FlutterError`] naming the field: a sweep range that is empty or reversed, a
/// non-positive density, speed or `v_min`, a negative `q_min`, a NaN anywhere, settings
/// out of range, or a model that fails validation. How the solution went (points not
/// converged, beyond the table, ambiguous steps) is reported in the result, not as an error.
pub fn pk_flutter(model: &Model, sweep: Sweep, settings: &PkSettings) -> Result<PkResult, FlutterError> {
    let (s_min, s_max) = check_sweep(&sweep)?;
    settings.check()?;
    model.validate()?;
    let mut sys = PkSystem::new(model, settings.interpolation);
    let mut solves = 0usize;
    let start = condition(&sweep, s_min);
    let mut roots = sys.in_vacuo(start.velocity, &mut solves);
    let floor = sys.floor;
    let sys = &sys;
    if start.q > 0.0 {
        let v = start.velocity;
        let grid = linspace(0.0, start.q, settings.lead_in_steps);
        let mut f = |q: f64, preds: &[Pred], only: Option<usize>| {
            sys.solve(Condition { q, velocity: v, density: 2.0 * q / (v * v) }, preds, only, settings, &mut solves)
        };
        let lead = continuation(&grid, roots, &settings.tracking, floor, &mut f);
        roots = lead.into_iter().last().expect("at least one step").roots;
    }
    let grid = linspace(s_min, s_max, settings.steps);
    let steps = {
        let mut f = |s: f64, preds: &[Pred], only: Option<usize>| {
            sys.solve(condition(&sweep, s), preds, only, settings, &mut solves)
        };
        continuation(&grid, roots, &settings.tracking, floor, &mut f)
    };

    let n = sys.n;
    let mut diagnostics = PkDiagnostics::default();
    let branches: Vec<PkBranch> = (0..n)
        .map(|b| PkBranch {
            label: model.modes[b].clone(),
            points: steps
                .iter()
                .map(|st| {
                    let r = &st.roots[b];
                    let c = condition(&sweep, st.s);
                    PkPoint {
                        q: c.q,
                        velocity: c.velocity,
                        density: c.density,
                        k: r.extra.k,
                        omega: r.value.im.abs(),
                        damping_g: damping_of(r.value),
                        eigenvalue: r.value,
                        kind: kind_of(r.value),
                        status: r.extra.status,
                        iterations: r.extra.iterations,
                        tracking: if st.flagged[b] { Tracking::Ambiguous } else { Tracking::Clear },
                    }
                })
                .collect(),
        })
        .collect();
    for br in &branches {
        for p in &br.points {
            match p.status {
                PointStatus::Converged => {}
                PointStatus::NotConverged { .. } => diagnostics.not_converged += 1,
                PointStatus::BeyondTable { .. } => diagnostics.beyond_table += 1,
            }
        }
    }
    diagnostics.ambiguous_steps = steps.iter().filter(|s| s.ambiguous()).count();

    // Crossings of Re p = 0, refined.
    let mut flutter = Vec::new();
    let mut divergence = Vec::new();
    let mut excluded = Vec::new();
    for j in 0..steps.len() - 1 {
        for b in 0..n {
            let (r0, r1) = (steps[j].roots[b].value.re, steps[j + 1].roots[b].value.re);
            let direction = if r0 < 0.0 && r1 >= 0.0 {
                Direction::Destabilizing
            } else if r0 > 0.0 && r1 <= 0.0 {
                Direction::Stabilizing
            } else {
                continue;
            };
            let (a, z) = (&steps[j], &steps[j + 1]);
            let mut f = |s: f64| {
                let preds = interpolate(a, z, s);
                sys.solve(condition(&sweep, s), &preds, Some(b), settings, &mut solves)[b].value.re
            };
            let s_star = if r1 == 0.0 { Some(z.s) } else { brent(&mut f, a.s, z.s, r0, r1, settings.refine_tolerance) };
            let Some(s_star) = s_star else { continue };
            let preds = interpolate(a, z, s_star);
            let c = condition(&sweep, s_star);
            let root = sys.solve(c, &preds, Some(b), settings, &mut solves).swap_remove(b);
            let beyond = [a.roots[b].extra.status, z.roots[b].extra.status, root.extra.status]
                .into_iter()
                .find_map(|st| if let PointStatus::BeyondTable { k_wanted } = st { Some(k_wanted) } else { None });
            let label = model.modes[b].clone();
            let reason = if let Some(k_wanted) = beyond {
                Some(Exclusion::BeyondTable { k_wanted })
            } else if root.extra.status != PointStatus::Converged {
                Some(Exclusion::NotConverged)
            } else {
                None
            };
            if let Some(reason) = reason {
                let k = if let Exclusion::BeyondTable { k_wanted } = reason { k_wanted } else { root.extra.k };
                excluded.push(ExcludedCrossing { q: c.q, velocity: c.velocity, k, branch: label, reason });
                continue;
            }
            match kind_of(root.value) {
                RootKind::Real => divergence.push(DivergencePoint {
                    q: c.q,
                    velocity: c.velocity,
                    density: c.density,
                    branch: label,
                    direction,
                }),
                RootKind::Oscillatory => {
                    let omega = root.value.im.abs();
                    flutter.push(FlutterPoint {
                        q: c.q,
                        omega,
                        velocity: c.velocity,
                        density: c.density,
                        k: omega * model.semichord / c.velocity,
                        branch: label,
                        direction,
                        restabilizes_at_q: None,
                    })
                }
            }
        }
    }
    flutter.sort_by(|x: &FlutterPoint, y| x.q.total_cmp(&y.q));
    divergence.sort_by(|x: &DivergencePoint, y| x.q.total_cmp(&y.q));
    // Along either sweep q grows with the parameter.
    mark_restabilization(&mut flutter, |f| f.q);
    diagnostics.eigen_solves = solves;
    let status = if diagnostics.not_converged == 0 && diagnostics.beyond_table == 0 && diagnostics.ambiguous_steps == 0
    {
        PkStatus::Clean
    } else {
        PkStatus::Flagged
    };
    Ok(PkResult { sweep, branches, flutter, divergence, excluded, status, diagnostics })
}

#[cfg(test)]
mod tests {
    use super::tracking::hungarian;
    use super::*;

    #[test]
    fn hungarian_finds_the_optimum_of_a_small_rectangular_problem() {
        // Brute force over all injective maps of 3 rows into 4 columns.
        let c = vec![vec![4.0, 1.0, 3.0, 2.5], vec![2.0, 0.0, 5.0, 1.0], vec![3.0, 2.0, 2.0, 9.0]];
        let a = hungarian(&c);
        let total: f64 = (0..3).map(|i| c[i][a[i]]).sum();
        let mut best = f64::INFINITY;
        for x in 0..4 {
            for y in 0..4 {
                for z in 0..4 {
                    if x != y && y != z && x != z {
                        best = best.min(c[0][x] + c[1][y] + c[2][z]);
                    }
                }
            }
        }
        assert_eq!(total, best);
    }

    #[test]
    fn brent_converges_on_a_cubic() {
        let r = brent(|x| x * x * x - 2.0, 1.0, 2.0, -1.0, 6.0, 1e-14).unwrap();
        assert!((r - 2f64.cbrt()).abs() < 1e-13);
    }
}
