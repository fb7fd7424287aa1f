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
//! `|Δk| ≤ k_tolerance · max(k, 10⁻³)` ([`PkSettings::k_tolerance`]); a bracket of the
//! residual, once found, bounds the secant steps (bisection when one leaves it). A real
//! root has `k = 0`: it is consistent at once. Since the residual at `k = 0` is
//! `|Im p(0)| b/V ≥ 0`, an iteration that has seen only negative residuals for 12 trials
//! tries `k = 0` next: the root there is real (consistent) or the bracket is found (near a
//! pair's split on the real axis the oscillatory solution vanishes at a fold of the
//! residual, and the secant steps would wander to the iteration limit). The damping is
//! Nastran's `g = 2 Re p / |Im p|`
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
//! linear extrapolation (onto the real axis when it would fall below it; not across a
//! change of regime, where the locus has a kink: into or out of the table, onto the real
//! axis).
//!
//! **Continuation, branch by branch** (the fast tier). Each branch's root is converged
//! from its prediction by its own `k` iteration, each trial `k` solving only that branch's
//! eigenpair by Newton's method on the bordered quadratic eigenproblem
//! `(M p² + C p + K̃) ξ = 0`, `cᴴ ξ = 1` (`c` the predicted eigenvector; see
//! `PkSystem::converge_newton`): one `(n_s + 1)²` complex LU per Newton step, `Q`
//! interpolated once per `k`, no allocation. Predicted to a few per cent, a branch needs
//! two to four `k` trials of one to three Newton steps.
//!
//! **Acceptance and the robust tier.** A step is acceptable ([`TrackingSettings`]) when
//! every root lands near its prediction (relative to its size and to its movement over the
//! previous step), no two branches land on one root, and no two pass each other closer
//! than they move in the step (the test that tells a veering from a crossing). A step that
//! is not acceptable is halved (a shorter step from a better prediction). A branch whose
//! Newton iteration does not converge, or that is still not acceptable at the halving
//! limit, is solved again the robust way: each trial `k` a full eigen-solve of `A(k)`, whose roots are assigned to all
//! branches' predictions by the Hungarian algorithm (Kuhn 1955, Munkres 1957) on the cost
//! `|p − p_pred| / max(|p_pred|, p_floor) + w (1 − MAC)`, MAC the modal assurance
//! criterion between the structural parts of the eigenvectors, so that a branch cannot take
//! a root another branch explains better; the assignment must also be clear (the assigned
//! root not nearly as costly as the branch's next-best). A step still not acceptable after
//! [`TrackingSettings::max_halvings`] is accepted and flagged [`Tracking::Ambiguous`] (a
//! true crossing or coalescence). All `n_s` branches are tracked, heavily damped ones
//! included. On HA145B (10 modes, 161 speeds) 2 of about 1,800 branch points need the
//! robust tier, where mode 1's pair meets the real axis (`benches/README.md`). A branch
//! whose pair has just met on the real axis follows the less stable of the two real roots
//! (the one that can go on to divergence).
//!
//! Every sign change of `Re p` on a branch is refined by Brent's method (Brent 1973) on
//! the tracked root's `Re p(s)`, re-converging `k` at each trial, to a relative width
//! [`PkSettings::refine_tolerance`] in `s`. An oscillatory root crossing is a
//! [`FlutterPoint`], a real root crossing a [`DivergencePoint`]; a destabilizing crossing
//! followed by a stabilizing one on the same branch records the latter in
//! `restabilizes_at_q` (a hump mode). A crossing whose points were beyond the table or
//! did not converge is not called flutter: it is listed in [`PkResult::excluded`] with its
//! reason (beyond the table also where the crossing root's own `k` is, as at `q = 0`);
//! so is an oscillatory crossing slower than the in-vacuo floor, at a `k` deep below the
//! first tabulated `k > 0`, within 1 % in `q` of where a real root crosses `p = 0`
//! ([`Exclusion::AtDivergence`]: that divergence, seen by a branch on a slow pair). No crossing in the range is an ordinary result (empty lists). Sign changes
//! within one step of the grid that return within the same step are not seen: choose
//! `steps` accordingly.
//!
//! **Real roots no branch shows.** The `n_s` branches follow one root each of the `2 n_s`
//! roots of the p-k equations; a real root that none follows can cross `p = 0` unseen (the
//! fighter wing's free roll at 30 m/s: the roll branch stays on its root at `p = 0`, and
//! the root that diverges near 702,000 Pa is its other one). The real p-k roots are those
//! of `det T(p) = 0` with `Q` at `k = 0`, so the number of them in the right half plane is
//! odd exactly when `det M` and the zero-root determinant (`T(0)` with each rigid-body
//! column the aerodynamics do not stiffen divided by `p`) differ in sign. One eigen-solve
//! of `A(0)` at the first point lists the untracked roots already unstable there; across a
//! step where the determinant changes sign while the tracked roots' parity does not, an
//! eigen-solve on each side tells an onset from an end, and the crossing is refined on
//! the determinant by Brent's method. In a step the tracking accepted as ambiguous (whose
//! branches may have swapped roots) the parity says nothing: there a sign change with no
//! branch's crossing inside is reported from every unstable real root's count on either
//! side ([`UntrackedKind::DivergenceInAmbiguousStep`]). They are reported in `divergence` and
//! `unstable_at_start`, each also in [`PkResult::untracked`], and flag the status
//! ([`PkDiagnostics::untracked_real_roots`]). Two crossings within one step (untracked,
//! or one of each) cancel in the determinant and are not seen, as two tracked ones
//! returning within a step are not.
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

use crate::crossing::mark_restabilization;
use crate::eigen::{Vectors, eigen};
use crate::error::{check_count, check_positive};
use crate::interp::{QAt, TabulatedQ};
use crate::modes::{label_modes, mat};
use crate::root1d::{MAX_BRENT, brent};
use crate::sweep::Sweep;
use crate::tracking::{self, Effort, Pred, Root, continuation, interpolate, linspace};
use crate::types::{Direction, DivergencePoint, FlutterPoint, UnstableRoot, unstable};
use asero_model::{Model, Status};
use asero_statespace::FlightCondition;
use faer::Mat;
use faer::linalg::solvers::Solve;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

pub use crate::crossing::{ExcludedCrossing, Exclusion};
pub use crate::error::FlutterError;
pub use crate::interp::Interpolation;
pub use crate::tracking::{AmbiguousStep, DAMPED_G, Tracking, TrackingSettings};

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
    /// How each branch point is solved. Default [`PkSolver::Continuation`] (the same roots
    /// as [`PkSolver::FullEigen`] to the `k` tolerance, measured 20× faster on HA145B:
    /// `benches/README.md`).
    #[serde(default)]
    pub solver: PkSolver,
    /// A budget of work: the sweep stops at the last accepted point once it has made this
    /// many full eigen-solves ([`PkDiagnostics::eigen_solves`]), the status
    /// `not_converged` and [`PkDiagnostics::stopped_at_q`] saying where. Default `None`
    /// (no limit: a p-k solution asked for runs to the end). The state-space search's check
    /// of the whole sweep (`asero flutter`) sets one, since there the p-k sweep is a check
    /// and some ranges cost it 10⁵ solves and more (HA145B at 10,000 in/s to 1,500 psi).
    #[serde(default)]
    pub max_eigen_solves: Option<usize>,
}

/// How [`pk_flutter`] solves each branch point (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PkSolver {
    /// Newton's method on each branch's own eigenpair from its prediction, with the full
    /// eigen-solve as the fallback of a branch whose step is not acceptable.
    #[default]
    Continuation,
    /// A full eigen-solve of `A(k)` at every trial `k`, all roots assigned to all branches
    /// (the reference the continuation is tested against).
    FullEigen,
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
            solver: PkSolver::default(),
            max_eigen_solves: None,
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

/// Counters of a p-k solution (pinned by tests, so that an algorithm change shows up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PkDiagnostics {
    /// Points of the sweep with [`PointStatus::NotConverged`].
    pub not_converged: usize,
    /// Points of the sweep with [`PointStatus::BeyondTable`].
    pub beyond_table: usize,
    /// Steps accepted as [`Tracking::Ambiguous`], but for the benign ones below: what flags
    /// the status.
    pub ambiguous_steps: usize,
    /// Steps accepted as ambiguous with one branch so marked, well damped at both ends
    /// ([`AmbiguousStep::damped`], `g ≤ −`[`DAMPED_G`]): listed and counted, not flagging,
    /// since no labels can swap and no crossing can hide there (typically a heavily damped
    /// pair whose oscillatory p-k solution ends on the real axis).
    #[serde(default)]
    pub damped_ambiguous_steps: usize,
    /// Full eigenvalue problems solved, lead-in and refinement included (the labelling at
    /// `q = 0`, and the points solved the robust way).
    pub eigen_solves: usize,
    /// Newton steps of the branch-by-branch continuation (one `(n_s + 1)²` complex LU each).
    #[serde(default)]
    pub newton_steps: usize,
    /// Branch points solved the robust way (all roots, assigned to all branches) because
    /// the Newton iteration failed or its step was not acceptable.
    #[serde(default)]
    pub robust_points: usize,
    /// Real roots in the right half plane that no tracked branch shows, found by the sign
    /// of the p-k equations' zero-root determinant ([`PkResult::untracked`]): a
    /// divergence crossing or an unstable real root at the start off every branch's locus.
    /// Flags the status: the loci miss a root.
    #[serde(default)]
    pub untracked_real_roots: usize,
    /// Where the sweep stopped at [`PkSettings::max_eigen_solves`] (the last accepted
    /// point's `q`): no crossing beyond it is known. `None`: it ran to its end. Makes the
    /// status `not_converged`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped_at_q: Option<f64>,
}

impl PkDiagnostics {
    /// The verdict of these counters: [`Status::NotConverged`] when a point of the sweep
    /// reached [`PkSettings::max_iterations`] (`not_converged > 0`); else
    /// [`Status::Flagged`] when steps were accepted as ambiguous (`ambiguous_steps > 0`;
    /// not `damped_ambiguous_steps`); else [`Status::Converged`].
    ///
    /// Real roots no branch shows (`untracked_real_roots > 0`) flag it too.
    ///
    /// Points beyond the table do not flag the solution: a mode whose frequency is above
    /// the table's at low speed (`k = ω b / V` grows as `V` falls) is expected to be there;
    /// they are reported once per branch in [`PkResult::beyond_table`], marked in the
    /// V-g-f table, and a crossing that involves one is never called flutter
    /// ([`PkResult::excluded`]).
    pub fn status(&self) -> Status {
        if self.not_converged > 0 || self.stopped_at_q.is_some() {
            Status::NotConverged
        } else if self.ambiguous_steps > 0 || self.untracked_real_roots > 0 {
            Status::Flagged
        } else {
            Status::Converged
        }
    }
}

/// The points of one branch whose root asks for a `k` above the table: solved with `Q` at
/// the largest tabulated `k`, not valid p-k roots (reported once per branch).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BeyondTableRange {
    /// The branch.
    pub branch: String,
    /// Its points beyond the table.
    pub points: usize,
    /// The lowest speed of those points.
    pub v_min: f64,
    /// The highest speed of those points.
    pub v_max: f64,
    /// The largest `k` asked for.
    pub k_wanted_max: f64,
    /// The largest tabulated `k`.
    pub k_max: f64,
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
    /// Per branch with points above the table, their speed range (in branch order).
    pub beyond_table: Vec<BeyondTableRange>,
    /// Roots already unstable at the first speed of the sweep ([`crate::START_TOLERANCE`]
    /// against the in-vacuo roots' scale): they cross nothing in the range.
    pub unstable_at_start: Vec<UnstableRoot>,
    /// Real roots no tracked branch shows (module doc, "Real roots no branch shows"), also
    /// listed in `divergence` or `unstable_at_start`; counted in
    /// [`PkDiagnostics::untracked_real_roots`].
    #[serde(default)]
    pub untracked: Vec<UntrackedRoot>,
    /// The verdict, from the counters by [`PkDiagnostics::status`]: `not_converged` if a
    /// point's `k` iteration hit its limit, `flagged` if steps were ambiguous or a real
    /// root is off every branch, else
    /// `converged` (points beyond the table are reported in `beyond_table`).
    pub status: Status,
    /// The counters behind the status.
    pub diagnostics: PkDiagnostics,
}

/// A real p-k root in the right half plane that no tracked branch shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UntrackedRoot {
    /// Where: the divergence point, or the start of the sweep.
    pub q: f64,
    /// True air speed there.
    pub velocity: f64,
    /// Density there.
    pub density: f64,
    /// A root unstable at the start: its value `p` (1/s, real, positive); `None` for a
    /// divergence, whose root is zero there.
    pub re: Option<f64>,
    /// The structural mode with the largest share `|ξ_i|² M_ii` of its eigenvector.
    pub branch: String,
    /// A divergence crossing (its direction) or a root unstable at the start.
    pub kind: UntrackedKind,
    /// A divergence whose refinement did not converge (the determinant not finite inside
    /// the step): the step's range of `q`, the point being its end on the unstable side.
    /// `None`: refined.
    pub within: Option<[f64; 2]>,
}

/// [`Exclusion::Jump`]: a crossing whose refined oscillatory root has a damping ratio
/// `|ζ| = |Re p| / |p|` above this is where `Re p(s)` jumps, not where it passes zero:
/// Brent's method brackets a discontinuity as it does a zero, and ends at it. Measured on
/// the p-k sweeps of the sample models: every genuine crossing at `|ζ| ≤ 1.6·10⁻¹²` (the
/// refinement's `1e-12` in the parameter, the `k` iteration's `1e-12`), every jump at
/// `|ζ| ≥ 0.045` (the 2-DOF section at 100, q to 1e6: alpha at q = 1.73, and an h "end"
/// and "onset" at the same 41,725; the fighter wing at 600 m/s to 1e8 Pa: elastic_7 and
/// elastic_5 "ending" at 1.677e7 at one frequency, |ζ| = 0.20).
const JUMP_ZETA: f64 = 1e-6;

/// Two branches' crossings whose `q` and frequency agree to this relative difference are
/// one root taken by both (see the flutter list's merge in [`pk_flutter_with_progress`]).
const SAME_ROOT: f64 = 1e-9;

/// [`Exclusion::AtDivergence`]: a slow pair's crossing within this fraction of `q` of a
/// zero of the zero-root determinant is at that divergence. Measured: 6e-5 on the fighter
/// wing's case (density 0.1 to 12,000 m/s); a genuine flutter point shares its `q` with a
/// divergence only by chance.
const AT_DIVERGENCE_Q: f64 = 1e-2;

/// [`Exclusion::AtDivergence`]: and at a `k` below this fraction of the first tabulated
/// `k > 0`, deep in the gap where `Q` is interpolated from `k = 0` (the fighter wing's:
/// 1.2e-5 against 0.02; the slowest genuine flutter of the sample sweeps, its elastic_5 at
/// 6e-4, which the state space has too, lies away from any divergence).
const AT_DIVERGENCE_K: f64 = 0.1;

/// Halvings from an end on the axis toward the other end, looking for the step's crossing
/// inside it (a root that dips below the axis before it rises): to `2⁻¹²` of the step.
const BRACKET_SEARCH: i32 = 12;

/// What an [`UntrackedRoot`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UntrackedKind {
    /// A divergence crossing, at the zero-root determinant's sign change (refined).
    Divergence {
        /// Onset or end.
        direction: Direction,
    },
    /// A divergence crossing inside a step the tracking accepted as ambiguous, where no
    /// branch's crossing shows it: at the zero-root determinant's sign change (refined),
    /// onset or end by the count of every unstable real root on either side. (The branches
    /// of such a step may have swapped roots, so their parity cannot tell a tracked
    /// crossing from an untracked one; the determinant needs no tracking.)
    DivergenceInAmbiguousStep {
        /// Onset or end.
        direction: Direction,
    },
    /// Unstable at the first point of the sweep.
    UnstableAtStart,
}

impl PkResult {
    /// The steps accepted as ambiguous, branch by branch (what makes the status
    /// `flagged`): where, and the branch's root on either side.
    pub fn ambiguous_steps(&self) -> Vec<AmbiguousStep> {
        crate::tracking::ambiguous_steps(self.branches.iter().map(|b| {
            let points = b.points.iter().map(|p| (p.velocity, p.q, p.omega, p.damping_g, p.tracking, p.eigenvalue.re));
            (b.label.as_str(), points.collect())
        }))
    }
}

/// Trials of the `k` iteration after which, if every residual so far was negative, the
/// next trial is `k = 0`, where the residual `|Im p(0)| b/V − 0` cannot be negative: there
/// the root is real (consistent at `k = 0`) or the residual brackets a consistent `k`.
/// Without it the secant steps of such a branch wander until `max_iterations`: near a
/// pair's split on the real axis the consistent oscillatory root disappears at a fold of
/// the residual (measured on the Goland wing's mode 1 near 558 ft/s: residuals
/// `−7·10⁻⁵ … −7·10⁻²` for 100 trials, 46 such points, 4,483 full solves). 12 by
/// measurement on the five sample models with p-k crossings, both solvers: every root and
/// crossing bit for bit as without the anchor, Goland's continuation 4,483 → 99 full solves;
/// 8 and 10 move mode 1's split by one sub-step (another consistent root, 0.008 ft/s
/// earlier), 3 and 4 take the real root before the oscillatory iteration converges and
/// cost more halvings than they save.
const ANCHOR_AFTER: usize = 12;

/// Absolute floor of the `k` tolerance: `|Δk| ≤ tol · max(k, K_FLOOR)`.
const K_FLOOR: f64 = 1e-3;

impl PkSettings {
    pub(crate) fn check(&self) -> Result<(), FlutterError> {
        check_count("settings.steps", self.steps)?;
        check_count("settings.max_iterations", self.max_iterations)?;
        check_count("settings.lead_in_steps", self.lead_in_steps)?;
        check_positive("settings.k_tolerance", self.k_tolerance)?;
        check_positive("settings.refine_tolerance", self.refine_tolerance)?;
        self.tracking.check("settings.tracking")
    }
}

/// What a p-k root carries besides its value and vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PkExtra {
    /// The reduced frequency at which `Q` was evaluated.
    pub k: f64,
    /// How the `k` iteration ended.
    pub status: PointStatus,
    /// Iterations of `k` spent.
    pub iterations: usize,
}

impl tracking::Regime for PkExtra {
    /// Within the table (0), above it (1), or a real root (2).
    fn regime(&self, value: Complex64) -> u8 {
        if matches!(self.status, PointStatus::BeyondTable { .. }) {
            1
        } else if kind_of(value) == RootKind::Real {
            REAL_REGIME
        } else {
            0
        }
    }

    fn project(p: Complex64) -> Complex64 {
        Complex64::new(p.re, p.im.max(0.0))
    }
}

/// The p-k equations of one model: the per-speed solve ([`PkSystem::converge`]) that
/// [`pk_flutter`] sweeps and `pk_check` (module `pk_check`) runs near one crossing.
pub(crate) struct PkSystem<'m> {
    model: &'m Model,
    n: usize,
    b: f64,
    minv: Mat<f64>,
    minv_k: Mat<f64>,
    minv_b: Mat<f64>,
    /// `M`, `B`, `K` row-major, for the Newton iteration on `T(p) = M p² + C p + K̃`.
    m_rows: Vec<f64>,
    b_rows: Vec<f64>,
    k_rows: Vec<f64>,
    q: TabulatedQ,
    pub(crate) floor: f64,
    /// [`PkSystem::persistent_zero_columns`], found once.
    persistent: Vec<usize>,
}

impl<'m> PkSystem<'m> {
    pub(crate) fn new(model: &'m Model, interpolation: Interpolation) -> PkSystem<'m> {
        let n = model.n_modes();
        let m = mat(&model.mass);
        let minv = m.partial_piv_lu().solve(Mat::<f64>::identity(n, n));
        let minv_k = &minv * mat(&model.stiffness);
        let damping = model.damping_or_zero();
        let minv_b = &minv * mat(&damping);
        let rows = |r: &[Vec<f64>]| r.iter().flat_map(|row| row.iter().copied()).collect::<Vec<f64>>();
        let mut sys = PkSystem {
            model,
            n,
            b: model.semichord,
            minv,
            minv_k,
            minv_b,
            m_rows: rows(&model.mass),
            b_rows: rows(&damping),
            k_rows: rows(&model.stiffness),
            q: TabulatedQ::new(model, interpolation),
            floor: 1.0,
            persistent: Vec::new(),
        };
        sys.persistent = sys.find_persistent_zero_columns();
        sys
    }

    /// The overflow guard of the p-k and k methods: a bound on every entry of the p-k state
    /// matrix over the sweep (`q ≤ q_max`, `V ≥ v_min`), from `M⁻¹K`, `M⁻¹B` and `M⁻¹Q(ik)`
    /// at the tabulated `k` and between them (with a margin of 4 for the spline's
    /// overshoot). Beyond [`MAX_ENTRY`] the eigen-solves would overflow: a typed error
    /// naming the terms, instead of a non-finite matrix reaching the eigensolver.
    pub(crate) fn check_magnitude(&self, q_max: f64, v_min: f64) -> Result<(), FlutterError> {
        let max_abs = |m: &Mat<f64>| {
            (0..m.nrows())
                .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
                .fold(0.0f64, |a, (i, j)| a.max(m[(i, j)].abs()))
        };
        let ks = self.model.k_values();
        let (mut re, mut iok) = (0.0f64, 0.0f64);
        for w in ks.windows(2) {
            for k in [w[0], 0.5 * (w[0] + w[1]), w[1]] {
                if let Some(qa) = self.q.eval(k) {
                    re = re.max(max_abs(&(&self.minv * &qa.re)));
                    iok = iok.max(max_abs(&(&self.minv * &qa.im_over_k)));
                }
            }
        }
        let terms = [
            ("M^-1 K", max_abs(&self.minv_k)),
            ("M^-1 B", max_abs(&self.minv_b)),
            ("q_max M^-1 Re Q", 4.0 * q_max * re),
            ("(q_max b / V_min) M^-1 Im Q / k", 4.0 * q_max * self.b / v_min * iok),
        ];
        match terms.iter().find(|(_, x)| !(x.is_finite() && *x <= MAX_ENTRY)) {
            Some(&(term, value)) => Err(FlutterError::Overflow { term, value, limit: MAX_ENTRY }),
            None => Ok(()),
        }
    }

    /// The modes whose p-k columns vanish at `p = 0` whatever `q`: rigid-body modes
    /// ([`asero_model::rigid_body_modes`]) whose column of `Re Q(0)` is zero too (every
    /// entry at most `1e-12` of the largest `|Re Q(0)|`: round-off of the tables), a free
    /// roll. Each puts a root at `p = 0` at every flight condition.
    pub(crate) fn persistent_zero_columns(&self) -> &[usize] {
        &self.persistent
    }

    fn find_persistent_zero_columns(&self) -> Vec<usize> {
        let Some(q0) = self.q.eval(0.0) else { return Vec::new() };
        crate::static_mode::persistent_zero_columns(self.model, &q0.re)
    }

    /// The p-k equations' condition for one more root at `p = 0` when the columns `zero`
    /// ([`PkSystem::persistent_zero_columns`]) already put one there each: `det` of
    /// `K − q Re Q(0)` with each such column replaced by `B − q (b/V) (Im Q / k)(0)`, the
    /// column of `T(p) = M p² + (B − q (b/V) Im Q/k) p + K − q Re Q` divided by `p` at
    /// `p = 0` (at a real root the p-k `k` is 0). `T(p)`'s determinant is `p^m` times it
    /// to first order, so its sign change is where a real root passes through zero.
    ///
    /// Its columns and rows are scaled first ([`scaled_determinant`]): the sign and the
    /// zeros are the determinant's, while the value stays within `[−1, 1]` where the plain
    /// determinant of a large model overflows (200 modes with `K_ii ~ 10⁶` would give
    /// `10¹²⁰⁰`).
    pub(crate) fn zero_root_determinant(&self, cond: FlightCondition, zero: &[usize]) -> f64 {
        let n = self.n;
        let q0 = self.q.eval(0.0).expect("k = 0 lies in every validated table range");
        let c = cond.q * self.b / cond.velocity;
        scaled_determinant(Mat::<f64>::from_fn(n, n, |i, j| {
            if zero.contains(&j) {
                self.b_rows[i * n + j] - c * q0.im_over_k[(i, j)]
            } else {
                self.k_rows[i * n + j] - cond.q * q0.re[(i, j)]
            }
        }))
    }

    /// The real roots of `A(0)` at `cond` in the right half plane (beyond
    /// [`crate::START_TOLERANCE`]) that no root of `step` equals (to `10⁻⁶` relative; with
    /// `step` `None`, every one), each with the mode of the largest share `|ξ_i|² M_ii` of
    /// its eigenvector, smallest first.
    fn untracked_at(
        &self,
        cond: FlightCondition,
        step: Option<&tracking::Step<PkExtra>>,
        solves: &mut usize,
    ) -> Vec<(f64, String)> {
        let qat = self.q.eval(0.0).expect("k = 0 lies in every validated table range");
        // Tracked: equal to a branch's root to 1e-6 relative, a round-off floor of 1e-12 of the
        // in-vacuo scale (an absolute 1e-6 of it took the fighter wing's diverging root,
        // 1e-7 1/s at 0.1 Pa past the crossing, for the roll's persistent zero, which the
        // deflation below has removed).
        let tracked = |p: Complex64| {
            step.is_some_and(|st| st.roots.iter().any(|r| (r.value - p).norm() <= 1e-6 * p.norm() + 1e-12 * self.floor))
        };
        // A persistent-zero mode's displacement column of `A(0)` is zero (its stiffness and
        // `Re Q(0)` columns are), so `A(0)` is block triangular with that state's `0` apart:
        // the other roots are those of `A(0)` without its row and column, exactly. Kept in,
        // a real root near the crossing lies next to that zero, and the two can come out as
        // a complex pair of round-off size (the fighter wing 0.3 Pa past its divergence).
        let full = self.state(cond, Some(&qat));
        let n = self.n;
        let keep: Vec<usize> = (0..2 * n).filter(|&i| i >= n || !self.persistent.contains(&i)).collect();
        let a = Mat::<f64>::from_fn(keep.len(), keep.len(), |i, j| full[(keep[i], keep[j])]);
        *solves += 1;
        let found = eigen(&a, Vectors::Right)
            .expect("the p-k matrix is finite (check_magnitude) and faer's QR converges on finite matrices");
        let right = found.right.as_ref().expect("right eigenvectors were requested");
        // The velocity part `p ξ` of each eigenvector (its last `n` entries) has the shape of `ξ`.
        let v0 = keep.len() - n;
        let mut roots: Vec<(f64, String)> = (0..keep.len())
            .filter(|&c| {
                let p = found.values[c];
                kind_of(p) == RootKind::Real && unstable(p.re, p.norm(), self.floor) && !tracked(p)
            })
            .map(|c| {
                let share = |i: usize| right[(v0 + i, c)].norm_sqr() * self.model.mass[i][i].abs();
                let mode = (0..n).max_by(|&x, &y| share(x).total_cmp(&share(y))).unwrap_or(0);
                (found.values[c].re, self.model.modes[mode].clone())
            })
            .collect();
        roots.sort_by(|x, y| x.0.total_cmp(&y.0));
        roots
    }

    /// `A(k)` at the condition; `qat = None` is the aerodynamics-free matrix (`q = 0`).
    fn state(&self, cond: FlightCondition, qat: Option<&QAt>) -> Mat<f64> {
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
        let roots = eigen(a, Vectors::Right)
            .expect("the p-k matrix is finite (check_magnitude) and faer's QR converges on finite matrices");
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
    pub(crate) fn in_vacuo(&mut self, v: f64, solves: &mut usize) -> Vec<Root<PkExtra>> {
        let n = self.n;
        let a = self.state(FlightCondition { q: 0.0, velocity: v, density: 0.0 }, None);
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

    /// The `k` iteration of one root at speed `v` from `k_start`: `at(k)` solves the
    /// eigenproblem at `k` (within the table) for the branch's root and its ambiguity
    /// (`None`: that solver failed, and so does the iteration). Secant steps on the residual
    /// `r(k) = |Im p(k)| b/V − k` after a first fixed-point step, bisection of the bracket
    /// when a secant step leaves it (the assignment may switch roots inside it). Returns the
    /// root of the last trial, its ambiguity and how the iteration ended.
    fn iterate_k(
        &self,
        v: f64,
        k_start: f64,
        s: &PkSettings,
        at: &mut dyn FnMut(f64) -> Option<(Complex64, f64)>,
    ) -> Option<(Complex64, f64, PkExtra)> {
        let k_of = |p: Complex64| p.im.abs() * self.b / v;
        let k_max = self.q.k_max();
        let mut k = k_start;
        let mut previous: Option<(f64, f64)> = None;
        // Bracket of the residual: r > 0 at `lo`, r < 0 at `hi`.
        let mut lo: Option<f64> = None;
        let mut hi: Option<f64> = None;
        let mut last = None;
        let mut p_previous: Option<Complex64> = None;
        for it in 1..=s.max_iterations {
            let beyond = k > k_max;
            let k_eval = k.min(k_max);
            let (p, amb) = at(k_eval)?;
            let k_new = k_of(p);
            let residual = k_new - k_eval;
            let done = |status| (p, amb, PkExtra { k: k_eval, status, iterations: it });
            if (beyond || k_eval == k_max) && k_new > k_max {
                return Some(done(PointStatus::BeyondTable { k_wanted: k_new }));
            }
            // Consistent: k to its tolerance; or the root itself stationary to that tolerance
            // between two trials with k consistent to its square root. The second case is
            // where a pair meets on the real axis: the eigenvalue is ill-conditioned there,
            // the k residual stalls at the noise level of Im p (measured on HA145B's mode 1
            // near 17,500 in/s: 1e-15 to 3e-12 with k ≈ 1e-5), and what remains of it cannot
            // move the root by more than the tolerance.
            let tol = s.k_tolerance * k_eval.max(K_FLOOR);
            let stationary = p_previous.is_some_and(|pp| (p - pp).norm() <= s.k_tolerance * p.norm().max(self.floor))
                && residual.abs() <= s.k_tolerance.sqrt() * k_eval.max(K_FLOOR);
            if residual.abs() <= tol || stationary {
                return Some(done(PointStatus::Converged));
            }
            p_previous = Some(p);
            last = Some(done(PointStatus::NotConverged { residual: residual.abs() }));
            if residual > 0.0 {
                lo = Some(k_eval);
            } else {
                hi = Some(k_eval);
            }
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
            } else if lo.is_none() && it == ANCHOR_AFTER {
                // Every residual so far negative: try the end where it cannot be.
                next = 0.0;
            }
            previous = Some((k_eval, residual));
            k = next;
        }
        last
    }

    /// Converges branch `b` at `cond` the robust way: the `k` iteration of one root, each
    /// trial a full eigen-solve of `A(k)` whose roots are assigned to all the branches'
    /// predictions `preds` (a single prediction, `b = 0`, takes the root nearest it in the
    /// assignment cost).
    pub(crate) fn converge(
        &self,
        cond: FlightCondition,
        b: usize,
        preds: &[Pred],
        s: &PkSettings,
        solves: &mut usize,
    ) -> Root<PkExtra> {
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
        let mut vector = Vec::new();
        let mut at = |k: f64| {
            let qat = self.q.eval(k).expect("k within the table");
            let (c, amb) = pick(&self.state(cond, Some(&qat)), solves);
            vector = c.vector;
            Some((c.value, amb))
        };
        let (value, ambiguity, extra) =
            self.iterate_k(v, k_of(preds[b].value), s, &mut at).expect("the eigen-solve of a finite matrix succeeds");
        if matches!(extra.status, PointStatus::NotConverged { .. }) {
            // No consistent oscillatory root: near the splitting of a pair on the real axis
            // the branch's consistent root may be the real one (k = 0).
            let qat = self.q.eval(0.0).expect("k = 0 within the table");
            let (c, amb) = pick(&self.state(cond, Some(&qat)), solves);
            if kind_of(c.value) == RootKind::Real {
                let extra = PkExtra { k: 0.0, status: PointStatus::Converged, iterations: s.max_iterations + 1 };
                return Root { value: c.value, vector: c.vector, ambiguity: amb, extra };
            }
        }
        Root { value, vector, ambiguity, extra }
    }

    /// Converges one branch at `cond` the fast way, by continuation from its prediction
    /// `pred`: the same `k` iteration as [`PkSystem::converge`], each trial solving the
    /// branch's own eigenpair of `T(p) ξ = (M p² + C p + K̃) ξ = 0` (`C = B − q (b/V) Q_I/k`,
    /// `K̃ = K − q Q_R`: the roots of `A(k)`) by Newton's method on the bordered system
    ///
    /// ```text
    /// [ T(p)   T'(p) ξ ] [ Δξ ]     [ T(p) ξ    ]
    /// [ cᴴ     0       ] [ Δp ] = − [ cᴴ ξ − 1  ],    T'(p) = 2 M p + C,
    /// ```
    ///
    /// `c` the predicted eigenvector (Ruhe, "Algorithms for the nonlinear eigenvalue
    /// problem", SIAM J. Numer. Anal. 10(4), 1973), started from the root of the previous
    /// trial: one `(n_s + 1)²` complex LU per Newton step, no allocation (the workspace
    /// `ws`). `None` when an iteration does not converge (then the caller solves the branch
    /// with [`PkSystem::converge`]); the root is not assigned against the other branches
    /// (ambiguity 0): [`tracking::continuation`] checks the step as a whole.
    fn converge_newton(
        &self,
        cond: FlightCondition,
        pred: &Pred,
        s: &PkSettings,
        ws: &mut NewtonWork,
        steps: &mut usize,
    ) -> Option<Root<PkExtra>> {
        let n = self.n;
        let v = cond.velocity;
        let k_of = |p: Complex64| p.im.abs() * self.b / v;
        let scale = pred.value.norm().max(self.floor);
        ws.c.copy_from_slice(&pred.vector);
        let cc: f64 = ws.c.iter().map(|x| x.norm_sqr()).sum();
        if !(cc > 0.0 && cc.is_finite()) {
            return None;
        }
        // ξ₀ = c / |c|², so that cᴴ ξ₀ = 1.
        for i in 0..n {
            ws.xi[i] = ws.c[i] / cc;
        }
        let mut p = pred.value;
        let (value, extra) = if cond.q == 0.0 {
            ws.form(self, cond, false);
            p = ws.newton(&self.m_rows, p, scale, steps)?;
            (p, PkExtra { k: k_of(p), status: PointStatus::Converged, iterations: 1 })
        } else {
            let mut at = |k: f64| {
                if !self.q.eval_into(k, &mut ws.qat) {
                    return None;
                }
                ws.form(self, cond, true);
                p = ws.newton(&self.m_rows, p, scale, steps)?;
                Some((p, 0.0))
            };
            let (value, _, extra) = self.iterate_k(v, k_of(pred.value), s, &mut at)?;
            if matches!(extra.status, PointStatus::NotConverged { .. }) {
                return None;
            }
            (value, extra)
        };
        // The root with Im p ≥ 0 (the coefficients are real: the conjugate pair is a root).
        let flip = value.im < 0.0;
        let norm = ws.xi.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let vector = ws.xi.iter().map(|x| if flip { x.conj() } else { *x } / norm).collect();
        let value = if flip { value.conj() } else { value };
        Some(Root { value, vector, ambiguity: 0.0, extra })
    }

    /// All branches (or branch `only`) at `cond`: with [`Effort::Fast`] each by
    /// [`PkSystem::converge_newton`] (falling back to [`PkSystem::converge`] for a branch
    /// whose Newton iteration fails), with [`Effort::Robust`] each by `converge`.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        cond: FlightCondition,
        preds: &[Pred],
        only: Option<usize>,
        effort: Effort,
        s: &PkSettings,
        ws: &mut NewtonWork,
        counts: &mut Counts,
    ) -> Vec<Root<PkExtra>> {
        (0..self.n)
            .map(|b| match only {
                Some(o) if o != b => Root {
                    value: preds[b].value,
                    vector: preds[b].vector.clone(),
                    ambiguity: 0.0,
                    extra: PkExtra { k: 0.0, status: PointStatus::Converged, iterations: 0 },
                },
                _ => {
                    let fast = match effort {
                        Effort::Fast => self.converge_newton(cond, &preds[b], s, ws, &mut counts.newton_steps),
                        Effort::Robust => None,
                    };
                    let root = fast.unwrap_or_else(|| {
                        counts.robust_points += 1;
                        self.converge(cond, b, preds, s, &mut counts.eigen_solves)
                    });
                    if kind_of(root.value) == RootKind::Real && preds[b].last_regime != REAL_REGIME {
                        self.less_stable_of_the_pair(cond, &preds[b], root, s, &mut counts.eigen_solves)
                    } else {
                        root
                    }
                }
            })
            .collect()
    }
}

/// The determinant of `a` with each column, then each row, divided by its largest magnitude
/// (a zero one left as it is): positive factors continuous in `a`, so the sign and the zeros
/// of `det a`, its value within `[−1, 1]` (Hadamard's bound), and no entry lost to another's
/// scale (a mode scaled by 10²⁰, the same problem, puts 10²⁰ in its row and column, which
/// rows alone leave against 1 in the others' rows: the sign was round-off).
fn scaled_determinant(mut a: Mat<f64>) -> f64 {
    let (rows, cols) = (a.nrows(), a.ncols());
    for j in 0..cols {
        let largest = (0..rows).fold(0.0f64, |m, i| m.max(a[(i, j)].abs()));
        if largest > 0.0 {
            (0..rows).for_each(|i| a[(i, j)] /= largest);
        }
    }
    for i in 0..rows {
        let largest = (0..cols).fold(0.0f64, |m, j| m.max(a[(i, j)].abs()));
        if largest > 0.0 {
            (0..cols).for_each(|j| a[(i, j)] /= largest);
        }
    }
    a.determinant()
}

/// The [`tracking::Regime`] of a real root.
const REAL_REGIME: u8 = 2;

impl PkSystem<'_> {
    /// A branch whose pair has just met on the real axis (its last root oscillatory, its
    /// new one real) follows the less stable of the two real roots, as the labelling at
    /// `q = 0` gives an overdamped mode its less stable root: it is the one that can go on
    /// to divergence, and following the other would hide it (measured on HA145B: mode 1's
    /// pair splits near 17,500 in/s and its right root reaches zero at 19,767 in/s).
    /// The two are taken from all real roots of `A(0)` (a real root is consistent at
    /// `k = 0` at once) within [`TrackingSettings::max_relative_jump`] of the prediction
    /// plus the step's expected movement, of the branch's shape (MAC at least 1/2).
    fn less_stable_of_the_pair(
        &self,
        cond: FlightCondition,
        pred: &Pred,
        root: Root<PkExtra>,
        s: &PkSettings,
        solves: &mut usize,
    ) -> Root<PkExtra> {
        let qat = self.q.eval(0.0).expect("k = 0 within the table");
        let reach = s.tracking.max_relative_jump * pred.value.norm().max(self.floor);
        // The pair's other root lies across the point where the two met, which the linear
        // prediction (its `Im p` clamped at 0) overshoots by up to the step's expected
        // movement: the window is the reach plus that movement. On HA145B at 20,000 in/s the
        // pair meets after q = 17.6 psi; at 18.4 psi its roots are -10.44 and -6.18 1/s, the
        // prediction -9.36 and the reach 1.87, so the less stable root, the one that
        // diverges at 22.4 psi, was out of reach and the divergence went unreported. Within
        // the window a root of the pair has the branch's shape (MAC 0.9999 for both roots
        // there); another mode's real root does not (at least 1/2 is asked).
        let window = reach + pred.movement.unwrap_or(0.0);
        let best = self
            .candidates(&self.state(cond, Some(&qat)), solves)
            .into_iter()
            .filter(|c| {
                kind_of(c.value) == RootKind::Real
                    && (c.value - pred.value).norm() <= window
                    && tracking::mac(&pred.vector, &c.vector) >= 0.5
            })
            .max_by(|x, y| x.value.re.total_cmp(&y.value.re));
        match best {
            Some(c) if c.value.re > root.value.re => Root {
                value: c.value,
                vector: c.vector,
                ambiguity: root.ambiguity,
                extra: PkExtra { k: 0.0, status: PointStatus::Converged, iterations: root.extra.iterations },
            },
            _ => root,
        }
    }
}

/// The work counters of one p-k solution.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Counts {
    pub eigen_solves: usize,
    pub newton_steps: usize,
    pub robust_points: usize,
}

/// Most Newton steps per trial `k` of [`PkSystem::converge_newton`]: from a prediction
/// good to a few per cent it converges quadratically in three to five.
const MAX_NEWTON_STEPS: usize = 30;

/// The workspace of [`PkSystem::converge_newton`], allocated once per solution.
pub(crate) struct NewtonWork {
    n: usize,
    /// `Q_ss` at the trial `k`.
    qat: QAt,
    /// `C = B − q (b/V) Q_I/k` and `K̃ = K − q Q_R`, row-major.
    cm: Vec<f64>,
    km: Vec<f64>,
    /// The normalization vector `c` and the iterate `ξ`.
    c: Vec<Complex64>,
    xi: Vec<Complex64>,
    /// The bordered matrix, row-major `(n+1)²`, and the right-hand side.
    jac: Vec<Complex64>,
    rhs: Vec<Complex64>,
}

impl NewtonWork {
    pub(crate) fn new(n: usize) -> NewtonWork {
        let z = || Mat::<f64>::zeros(n, n);
        NewtonWork {
            n,
            qat: QAt { re: z(), im: z(), im_over_k: z() },
            cm: vec![0.0; n * n],
            km: vec![0.0; n * n],
            c: vec![Complex64::ZERO; n],
            xi: vec![Complex64::ZERO; n],
            jac: vec![Complex64::ZERO; (n + 1) * (n + 1)],
            rhs: vec![Complex64::ZERO; n + 1],
        }
    }

    /// `C` and `K̃` at `cond` from `self.qat` (`aero`), or `B` and `K` (`q = 0`).
    fn form(&mut self, sys: &PkSystem<'_>, cond: FlightCondition, aero: bool) {
        let n = self.n;
        let c = cond.q * sys.b / cond.velocity;
        for r in 0..n {
            for col in 0..n {
                let e = r * n + col;
                let (qr, qi) = if aero { (self.qat.re[(r, col)], self.qat.im_over_k[(r, col)]) } else { (0.0, 0.0) };
                self.cm[e] = sys.b_rows[e] - c * qi;
                self.km[e] = sys.k_rows[e] - cond.q * qr;
            }
        }
    }

    /// Newton's method on the bordered system from `(p, self.xi)`, to `|Δp| ≤ 10⁻¹³ scale`
    /// (the step after that is below round-off: quadratic convergence), or to where the steps
    /// stop shrinking once below `√ε scale` (an ill-conditioned root, near a pair meeting on
    /// the real axis, is attainable only to `ε κ scale`). `None` when it does not converge in
    /// [`MAX_NEWTON_STEPS`] or meets a singular bordered matrix.
    fn newton(&mut self, m: &[f64], mut p: Complex64, scale: f64, steps: &mut usize) -> Option<Complex64> {
        let n = self.n;
        let n1 = n + 1;
        let mut dp_previous = f64::INFINITY;
        for _ in 0..MAX_NEWTON_STEPS {
            *steps += 1;
            let p2 = p * p;
            let mut border = Complex64::ZERO;
            for r in 0..n {
                let (mut res, mut dres) = (Complex64::ZERO, Complex64::ZERO);
                for col in 0..n {
                    let e = r * n + col;
                    let t = p2 * m[e] + p * self.cm[e] + self.km[e];
                    let dt = p * (2.0 * m[e]) + self.cm[e];
                    self.jac[r * n1 + col] = t;
                    res += t * self.xi[col];
                    dres += dt * self.xi[col];
                }
                self.jac[r * n1 + n] = dres;
                self.rhs[r] = -res;
                self.jac[n * n1 + r] = self.c[r].conj();
                border += self.c[r].conj() * self.xi[r];
            }
            self.jac[n * n1 + n] = Complex64::ZERO;
            self.rhs[n] = Complex64::ONE - border;
            if !lu_solve_in_place(&mut self.jac, n1, &mut self.rhs) {
                return None;
            }
            for i in 0..n {
                self.xi[i] += self.rhs[i];
            }
            let dp = self.rhs[n];
            p += dp;
            if !(p.re.is_finite() && p.im.is_finite()) {
                return None;
            }
            let d = dp.norm();
            if d <= 1e-13 * scale || (d <= f64::EPSILON.sqrt() * scale && d > 0.5 * dp_previous) {
                return Some(p);
            }
            dp_previous = d;
        }
        None
    }
}

/// Solves `a x = b` in place (`a` row-major `n × n`, overwritten by its LU factors; `b` by
/// `x`) by Gaussian elimination with partial pivoting; `false` on a zero or non-finite
/// pivot. Hand-written for the `(n_s + 1)²` bordered systems of the p-k Newton iteration
/// (10–50 unknowns), where it needs no allocation and no set-up, unlike a general LU.
///
/// A row whose largest entry is below `2⁻⁴⁰⁰` or above `2⁴⁰⁰` (with `b`'s entry) is first
/// scaled by a power of two, exactly, to about 1: the pivot search compares squared
/// magnitudes, which underflow to 0 below about `10⁻¹⁶²` (a free mode's row of `T(p)` at a
/// density of 10⁻²⁰⁰, where its root and every entry of its row are of the order of `q`,
/// made every Newton step fail). Rows in between are left as they are (the same bits).
fn lu_solve_in_place(a: &mut [Complex64], n: usize, b: &mut [Complex64]) -> bool {
    assert!(a.len() == n * n && b.len() == n, "lu_solve_in_place: shapes");
    const SAFE: f64 = 2.5822498780869086e-121; // 2^-400
    for r in 0..n {
        let row = &mut a[r * n..(r + 1) * n];
        let largest = row.iter().fold(0.0f64, |m, x| m.max(x.re.abs()).max(x.im.abs()));
        if !largest.is_finite() {
            return false;
        }
        if largest > 0.0 && !(SAFE..=1.0 / SAFE).contains(&largest) {
            // At most 2^±1000, which a subnormal row's 2^1074 would overflow.
            let scale = (-(largest.log2().round())).clamp(-1000.0, 1000.0).exp2();
            row.iter_mut().for_each(|x| *x *= scale);
            b[r] *= scale;
        }
    }
    for col in 0..n {
        let (mut piv, mut best) = (col, a[col * n + col].norm_sqr());
        for r in col + 1..n {
            let v = a[r * n + col].norm_sqr();
            if v > best {
                (piv, best) = (r, v);
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return false;
        }
        if piv != col {
            for j in 0..n {
                a.swap(col * n + j, piv * n + j);
            }
            b.swap(col, piv);
        }
        let d = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / d;
            if f != Complex64::ZERO {
                for j in col + 1..n {
                    let u = a[col * n + j];
                    a[r * n + j] -= f * u;
                }
                let bc = b[col];
                b[r] -= f * bc;
            }
        }
    }
    for r in (0..n).rev() {
        let mut x = b[r];
        for j in r + 1..n {
            x -= a[r * n + j] * b[j];
        }
        b[r] = x / a[r * n + r];
    }
    true
}

/// The largest entry the p-k and k methods let into an eigen-solve: `√(f64::MAX)` / 10⁴,
/// so that squares and sums over a few thousand entries (norms in balancing and
/// Householder steps) stay finite.
pub(crate) const MAX_ENTRY: f64 = 1e150;

/// Whether a root is real, to round-off.
pub(crate) fn kind_of(p: Complex64) -> RootKind {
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

/// Root loci, flutter and divergence points of `model` by the p-k method over `sweep`.
///
/// # Errors
/// [`FlutterError`] naming the field: a sweep range that is empty or reversed, a
/// non-positive density, speed or `v_min`, a negative `q_min`, a NaN anywhere, settings
/// out of range, or a model that fails validation. How the solution went (points not
/// converged, beyond the table, ambiguous steps) is reported in the result, not as an error.
pub fn pk_flutter(model: &Model, sweep: Sweep, settings: &PkSettings) -> Result<PkResult, FlutterError> {
    pk_flutter_with_progress(model, sweep, settings, &|_| {})
}

/// [`pk_flutter`], calling `progress` with the fraction of the sweep done (0 to 1, the
/// swept parameter's) before each step of the continuation: a long sweep (HA145B far above
/// its envelope takes minutes) can show that it moves.
pub fn pk_flutter_with_progress(
    model: &Model,
    sweep: Sweep,
    settings: &PkSettings,
    progress: &dyn Fn(f64),
) -> Result<PkResult, FlutterError> {
    let (s_min, s_max) = sweep.range()?;
    settings.check()?;
    model.validate()?;
    let mut sys = PkSystem::new(model, settings.interpolation);
    let (v_lo, _) = sweep.velocity_range(s_min, s_max);
    sys.check_magnitude(sweep.condition(s_max).q, v_lo)?;
    let mut counts = Counts::default();
    let mut ws = NewtonWork::new(sys.n);
    let start = sweep.condition(s_min);
    let mut roots = sys.in_vacuo(start.velocity, &mut counts.eigen_solves);
    let floor = sys.floor;
    let sys = &sys;
    let (tiers, refine): (&[Effort], Effort) = match settings.solver {
        PkSolver::Continuation => (&[Effort::Fast, Effort::Robust], Effort::Fast),
        PkSolver::FullEigen => (&[Effort::Robust], Effort::Robust),
    };
    // The budget (`max_eigen_solves`), lead-in included: set by the solver once spent,
    // read by the continuation before each step and after each trial.
    let spent = std::cell::Cell::new(false);
    let budget = |counts: &Counts| {
        if settings.max_eigen_solves.is_some_and(|m| counts.eigen_solves >= m) {
            spent.set(true);
        }
    };
    if start.q > 0.0 {
        let v = start.velocity;
        let grid = linspace(0.0, start.q, settings.lead_in_steps);
        let mut f = |q: f64, preds: &[Pred], only: Option<usize>, effort: Effort| {
            let cond = FlightCondition { q, velocity: v, density: 2.0 * q / (v * v) };
            let roots = sys.solve(cond, preds, only, effort, settings, &mut ws, &mut counts);
            budget(&counts);
            roots
        };
        let lead = continuation(&grid, roots, &settings.tracking, floor, tiers, &mut f, &|_| spent.get());
        let last = lead.into_iter().last().expect("at least one step");
        if last.s != start.q {
            // Stopped short of the start: there are no roots of the sweep's first point.
            return Err(FlutterError::BudgetSpent { solves: counts.eigen_solves, q: last.s, q_start: start.q });
        }
        roots = last.roots;
    }
    let stop = |s: f64| {
        progress((s - s_min) / (s_max - s_min));
        spent.get()
    };
    let grid = linspace(s_min, s_max, settings.steps);
    let steps = {
        let mut f = |s: f64, preds: &[Pred], only: Option<usize>, effort: Effort| {
            let roots = sys.solve(sweep.condition(s), preds, only, effort, settings, &mut ws, &mut counts);
            budget(&counts);
            roots
        };
        continuation(&grid, roots, &settings.tracking, floor, tiers, &mut f, &stop)
    };

    let n = sys.n;
    let unstable_at_start: Vec<UnstableRoot> = steps[0]
        .roots
        .iter()
        .enumerate()
        .filter(|(_, r)| unstable(r.value.re, r.value.norm(), floor))
        .map(|(b, r)| {
            let beyond = matches!(r.extra.status, PointStatus::BeyondTable { .. });
            UnstableRoot::new(&model.modes[b], r.value.re, r.value.im.abs(), r.extra.k, beyond)
        })
        .collect();
    let mut diagnostics = PkDiagnostics::default();
    let last = steps[steps.len() - 1].s;
    progress((last - s_min) / (s_max - s_min));
    diagnostics.stopped_at_q = (last != s_max).then(|| sweep.condition(last).q);
    let branches: Vec<PkBranch> = (0..n)
        .map(|b| PkBranch {
            label: model.modes[b].clone(),
            points: steps
                .iter()
                .map(|st| {
                    let r = &st.roots[b];
                    let c = sweep.condition(st.s);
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
    // A step flags the status unless it is benign: one branch marked, well damped at both ends.
    let (damped, flagging): (Vec<usize>, Vec<usize>) =
        (1..steps.len()).filter(|&j| steps[j].ambiguous()).partition(|&j| {
            let marked: Vec<usize> = (0..n).filter(|&b| steps[j].flagged[b]).collect();
            tracking::benign_step(&marked, j, |b, i| {
                let (p, omega_ref) = (&branches[b].points[i], branches[b].points[0].omega);
                tracking::judged_g(p.damping_g, p.eigenvalue.re, omega_ref)
            })
        });
    diagnostics.ambiguous_steps = flagging.len();
    diagnostics.damped_ambiguous_steps = damped.len();
    let beyond_table: Vec<BeyondTableRange> = branches
        .iter()
        .filter_map(|br| {
            let wanted: Vec<(f64, f64)> = br
                .points
                .iter()
                .filter_map(|p| match p.status {
                    PointStatus::BeyondTable { k_wanted } => Some((p.velocity, k_wanted)),
                    _ => None,
                })
                .collect();
            (!wanted.is_empty()).then(|| BeyondTableRange {
                branch: br.label.clone(),
                points: wanted.len(),
                v_min: wanted.iter().map(|w| w.0).fold(f64::INFINITY, f64::min),
                v_max: wanted.iter().map(|w| w.0).fold(f64::NEG_INFINITY, f64::max),
                k_wanted_max: wanted.iter().map(|w| w.1).fold(0.0, f64::max),
                k_max: sys.q.k_max(),
            })
        })
        .collect();

    // The p-k equations' zero-root determinant at every point: a real root crosses p = 0
    // within a step exactly where it changes sign an odd number of times (module doc, "Real
    // roots no branch shows").
    let zero = sys.persistent_zero_columns();
    let det = |s: f64| sys.zero_root_determinant(sweep.condition(s), zero);
    let d: Vec<f64> = steps.iter().map(|st| det(st.s)).collect();
    // Its zeros (q), each step's sign change refined: where real roots cross p = 0.
    // Its zero in each step where it changes sign (finite ends), refined once by Brent and
    // read by every check below: the tracked divergences' refinement, the slow pairs at a
    // divergence, the untracked roots. `None` elsewhere, or where Brent did not converge.
    let zero_at: Vec<Option<f64>> = (0..steps.len() - 1)
        .map(|j| {
            let change = d[j].is_finite() && d[j + 1].is_finite() && d[j] * d[j + 1] < 0.0;
            let r = change
                .then(|| brent(det, steps[j].s, steps[j + 1].s, d[j], d[j + 1], settings.refine_tolerance, MAX_BRENT));
            r.flatten().filter(|r| r.converged).map(|r| r.x)
        })
        .collect();
    let zeros: Vec<f64> = zero_at.iter().flatten().map(|&s| sweep.condition(s).q).collect();
    // The first tabulated k above zero: below it Q is interpolated from k = 0.
    let k_first = model.aero.tables.iter().map(|t| t.k).filter(|&k| k > 0.0).fold(f64::INFINITY, f64::min);

    // Crossings of Re p = 0, refined.
    let mut flutter = Vec::new();
    let mut divergence = Vec::new();
    let mut excluded = Vec::new();
    for j in 0..steps.len() - 1 {
        let first_of_step = divergence.len();
        for b in 0..n {
            let (p0, p1) = (steps[j].roots[b].value, steps[j + 1].roots[b].value);
            let (r0, r1) = (p0.re, p1.re);
            // Unstable beyond round-off, as at the start (`unstable`, START_TOLERANCE): an
            // undamped structure's roots at q = 0 have `Re p` of either sign at 1e-16 |p|,
            // and that sign change made an `end` row at q = 0 (the 3-DOF section's alpha at
            // 300 m/s), as it did in the state-space and k methods.
            let (u0, u1) = (unstable(r0, p0.norm(), floor), unstable(r1, p1.norm(), floor));
            if u0 == u1 {
                continue;
            }
            let direction = if u1 { Direction::Destabilizing } else { Direction::Stabilizing };
            let (a, z) = (&steps[j], &steps[j + 1]);
            let mut f = |s: f64| {
                let preds = interpolate(a, z, s);
                sys.solve(sweep.condition(s), &preds, Some(b), refine, settings, &mut ws, &mut counts)[b].value.re
            };
            // Where the raw sign does not change, the end that is not unstable lies within the
            // tolerance above the axis (an undamped structure at q = 0). The crossing may
            // still lie inside the step, the root dipping below the axis first: points are
            // tried from that end inward, halving, for a bracket (helper-46: the 2-DOF
            // section at 10, q to 1e6, had an onset "at q = 0", its one step 0 to 1e6/16).
            // Without one, the crossing is that end.
            let s_star = if r0 * r1 >= 0.0 {
                let (calm, wild, r_wild) = if u0 { (z.s, a.s, r0) } else { (a.s, z.s, r1) };
                let mut bracket = None;
                let mut inner = wild;
                for m in 1..=BRACKET_SEARCH {
                    let s_m = calm + (wild - calm) * 0.5f64.powi(m);
                    let r_m = f(s_m);
                    if !r_m.is_finite() {
                        continue;
                    }
                    if r_m * r_wild < 0.0 {
                        bracket = Some((s_m, r_m, inner));
                        break;
                    }
                    // A finite point on the unstable side: the bracket's other end.
                    inner = s_m;
                }
                match bracket {
                    Some((s_m, r_m, inner)) => {
                        let r_inner = f(inner);
                        brent(&mut f, s_m, inner, r_m, r_inner, settings.refine_tolerance, MAX_BRENT).map(|r| r.x)
                    }
                    None => Some(calm),
                }
            } else {
                brent(&mut f, a.s, z.s, r0, r1, settings.refine_tolerance, MAX_BRENT).map(|r| r.x)
            };
            let Some(s_star) = s_star else { continue };
            let preds = interpolate(a, z, s_star);
            let c = sweep.condition(s_star);
            let root = sys.solve(c, &preds, Some(b), refine, settings, &mut ws, &mut counts).swap_remove(b);
            // Beyond the table where the crossing root is: its status, or its own k (at q = 0
            // the roots are the in-vacuo ones, solved without Q, so no status says so: the
            // Goland wing at 100 ft/s had a mode 2 "onset" at q = 0 with k = 2.87, the table
            // ending at 1; helper-45). Not where an end of the step is: a wide step whose
            // start lies beyond the table threw away the 2-DOF section's flutter at
            // k = 0.30, its step starting at V = 0.01 with k = 103 (helper-46).
            let beyond = match root.extra.status {
                PointStatus::BeyondTable { k_wanted } => Some(k_wanted),
                _ => (root.extra.k > sys.q.k_max()).then_some(root.extra.k),
            };
            let label = model.modes[b].clone();
            // An oscillatory root off the axis where Brent's method ended: `Re p(s)` jumped
            // there (the branch changed roots inside an ambiguous step), it did not cross.
            let oscillatory =
                kind_of(root.value) == RootKind::Oscillatory && root.value.im.abs() > crate::START_TOLERANCE * floor;
            let zeta = -root.value.re / root.value.norm();
            let reason = if let Some(k_wanted) = beyond {
                Some(Exclusion::BeyondTable { k_wanted })
            } else if root.extra.status != PointStatus::Converged {
                Some(Exclusion::NotConverged)
            } else if oscillatory && zeta.abs() > JUMP_ZETA {
                Some(Exclusion::Jump { zeta })
            } else {
                None
            };
            if let Some(reason) = reason {
                let k = if let Exclusion::BeyondTable { k_wanted } = reason { k_wanted } else { root.extra.k };
                excluded.push(ExcludedCrossing { q: c.q, velocity: c.velocity, k, branch: label, reason });
                continue;
            }
            // At a divergence `p → 0`, so `kind_of`'s test relative to `|p|` cannot tell a
            // real root there (HA145B at 20,000 in/s: p = 3e-21 i at q = 22.4 psi, reported
            // as flutter at 5e-22 Hz): a crossing between two real roots whose refined `Im p`
            // is round-off against their magnitudes is a divergence. So is one whose refined
            // `Im p` is below START_TOLERANCE of the in-vacuo scale, whatever its ends (the
            // Goland wing at 3000 ft/s: mode 2 "fluttering" at 1.5e-14 rad/s at q = 814.7,
            // the divergence the state space finds there; helper-43).
            let between_real =
                kind_of(a.roots[b].value) == RootKind::Real && kind_of(z.roots[b].value) == RootKind::Real;
            let scale = a.roots[b].value.norm().max(z.roots[b].value.norm());
            let static_root = root.value.im.abs() <= crate::START_TOLERANCE * floor;
            let kind = if static_root || (between_real && root.value.im.abs() <= 8.0 * f64::EPSILON * scale) {
                RootKind::Real
            } else {
                kind_of(root.value)
            };
            match kind {
                RootKind::Real => {
                    // Checked and refined on the determinant, which needs no tracking: where
                    // it keeps its sign no real root crossed zero (a branch that jumped, or
                    // two real roots in the right half plane that met: HA145B at 10,000 in/s,
                    // a false "end" at 711 psi); where it changes sign its zero is the point
                    // (a branch landing on a rigid-body root at p = 0 ended its crossing at
                    // the step's end: the fighter wing with negative roll damping, 40,000 Pa
                    // for 37,369; helper-44).
                    let (d0, d1) = (d[j], d[j + 1]);
                    let c = if d0.is_finite() && d1.is_finite() && d0 != 0.0 && d1 != 0.0 {
                        if d0 * d1 > 0.0 {
                            let reason = Exclusion::NoZeroCrossing;
                            excluded.push(ExcludedCrossing {
                                q: c.q,
                                velocity: c.velocity,
                                k: 0.0,
                                branch: label,
                                reason,
                            });
                            continue;
                        }
                        zero_at[j].map_or(c, |s| sweep.condition(s))
                    } else {
                        c
                    };
                    divergence.push(DivergencePoint {
                        q: c.q,
                        velocity: c.velocity,
                        density: c.density,
                        branch: label,
                        direction,
                    })
                }
                RootKind::Oscillatory => {
                    let omega = root.value.im.abs();
                    // A pair far slower than any structural root, at a k deep in the
                    // untabulated gap below the first k > 0, crossing where a real root
                    // crosses p = 0 (a zero of the determinant within 1 % in q), is that
                    // divergence seen by this branch, not flutter: near p = 0 the
                    // k-dependence of the interpolated Q pairs the diverging root with
                    // another near zero (a free roll's). The fighter wing at density 0.1 to
                    // 12,000 m/s: elastic_6 "fluttered" at 0.094 rad/s, k = 1.2e-5 (the
                    // first k > 0 is 0.02), 341 Pa (6e-5) after the roll's divergence at
                    // 6,061,558 Pa, where the state space has the divergence alone
                    // (helper-44). All three tests are needed: a step can be wide, and
                    // the 2-DOF section's textbook flutter at 0.65 rad/s, k = 0.30 (beside
                    // a 1000 rad/s mode that sets the floor at 1 rad/s), shares a step with
                    // its divergence on a sweep from 0.01 to 1e5 (helper-45).
                    let k = omega * model.semichord / c.velocity;
                    let near_zero = zeros.iter().any(|&qd| (qd - c.q).abs() <= AT_DIVERGENCE_Q * c.q);
                    if omega < floor && k < AT_DIVERGENCE_K * k_first && near_zero {
                        let reason = Exclusion::AtDivergence { omega };
                        excluded.push(ExcludedCrossing { q: c.q, velocity: c.velocity, k, branch: label, reason });
                        continue;
                    }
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
        // Tracked divergences of both directions in one step are one root crossing once
        // (the determinant changed sign, so an odd number crossed: each was refined on its
        // zero) taken by two branches, one of them jumping (helper-45: the Goland wing at
        // 0.01 ft/s had an onset and an end at the same 7332.43 lbf/ft²). Every unstable real
        // root counted on either side decides which one it is; the other is left out.
        let added = &divergence[first_of_step..];
        let mixed = added.iter().any(|d: &DivergencePoint| d.direction == Direction::Destabilizing)
            && added.iter().any(|d| d.direction == Direction::Stabilizing);
        if mixed {
            let count =
                |i: usize, solves: &mut usize| sys.untracked_at(sweep.condition(steps[i].s), None, solves).len() as i64;
            let change = count(j + 1, &mut counts.eigen_solves) - count(j, &mut counts.eigen_solves);
            // No change in the count (roots within the round-off tolerance of the axis):
            // nothing to decide by, all are kept.
            let keep = match change.signum() {
                1 => Some(Direction::Destabilizing),
                -1 => Some(Direction::Stabilizing),
                _ => None,
            };
            let mut kept = false;
            for d in divergence.split_off(first_of_step) {
                if keep.is_none() {
                    divergence.push(d);
                } else if Some(d.direction) == keep && !kept {
                    kept = true;
                    divergence.push(d);
                } else {
                    let reason = Exclusion::OneRootTwoBranches;
                    excluded.push(ExcludedCrossing { q: d.q, velocity: d.velocity, k: 0.0, branch: d.branch, reason });
                }
            }
        }
    }
    let mut unstable_at_start = unstable_at_start;
    let tracked: Vec<f64> = divergence.iter().map(|d: &DivergencePoint| d.q).collect();
    let untracked = untracked_real_roots(sys, &sweep, &steps, (&d, &zero_at), &tracked, &mut counts.eigen_solves);
    for u in &untracked {
        match u.kind {
            UntrackedKind::Divergence { direction } | UntrackedKind::DivergenceInAmbiguousStep { direction } => {
                divergence.push(DivergencePoint {
                    q: u.q,
                    velocity: u.velocity,
                    density: u.density,
                    branch: u.branch.clone(),
                    direction,
                })
            }
            UntrackedKind::UnstableAtStart => {
                unstable_at_start.push(UnstableRoot::new(&u.branch, u.re.unwrap_or(0.0), 0.0, 0.0, false))
            }
        }
    }
    diagnostics.untracked_real_roots = untracked.len();
    flutter.sort_by(|x: &FlutterPoint, y| x.q.total_cmp(&y.q));
    // One root on two branches: crossings of one direction at one q and frequency (to
    // `SAME_ROOT`, far below any two distinct roots' separation and far above the
    // refinement's 1e-12) on different branches are one root that two branches converged
    // to; the first in q order is kept (at an equal q, the first in mode order), the other
    // excluded (helper-47: the
    // 2-DOF section at 5, q to 1e6, had h and alpha "onsets" at 2.01511, 0.574119 rad/s).
    let mut kept: Vec<FlutterPoint> = Vec::with_capacity(flutter.len());
    for f in flutter {
        let twin = kept.iter().any(|g| {
            g.branch != f.branch
                && g.direction == f.direction
                && (g.q - f.q).abs() <= SAME_ROOT * g.q.abs().max(f.q.abs())
                && (g.omega - f.omega).abs() <= SAME_ROOT * g.omega.max(f.omega)
        });
        if twin {
            let reason = Exclusion::OneRootTwoBranches;
            excluded.push(ExcludedCrossing { q: f.q, velocity: f.velocity, k: f.k, branch: f.branch, reason });
        } else {
            kept.push(f);
        }
    }
    let mut flutter = kept;
    // A branch whose root jumps at a point between two steps changes sign in both (stable
    // at the point, unstable either side): the same exclusion twice, the 2-DOF section at
    // 100, q to 1e6, listed "h's damping changes sign at q = 41725.3 by a jump" twice
    // (helper-48). Each is kept once, the first.
    let mut once: Vec<ExcludedCrossing> = Vec::with_capacity(excluded.len());
    for e in excluded {
        if !once.contains(&e) {
            once.push(e);
        }
    }
    let excluded = once;
    divergence.sort_by(|x: &DivergencePoint, y| x.q.total_cmp(&y.q));
    // Along either sweep q grows with the parameter.
    mark_restabilization(&mut flutter, |f| f.q);
    diagnostics.eigen_solves = counts.eigen_solves;
    diagnostics.newton_steps = counts.newton_steps;
    diagnostics.robust_points = counts.robust_points;
    let status = diagnostics.status();
    Ok(PkResult {
        sweep,
        branches,
        flutter,
        divergence,
        excluded,
        beyond_table,
        unstable_at_start,
        untracked,
        status,
        diagnostics,
    })
}

/// Real roots in the right half plane that no tracked branch shows (module doc, "Real roots
/// no branch shows"). The p-k real roots are those of `det T(p) = 0` with `Q` at `k = 0`,
/// `T(p) = M p² + (B − q (b/V) Im Q/k) p + K − q Re Q`, a polynomial in `p` with leading
/// coefficient `det M`; with the persistent-zero columns divided by `p`
/// ([`PkSystem::zero_root_determinant`]) its value at `p = 0` is `det M · Π (−p_i)` over
/// the other roots, where a complex pair gives `|p_i|² > 0` and a real root `−p_i`. So the
/// real roots with `Re p > 0` number odd exactly when that determinant and `det M` differ in
/// sign: the determinant changes sign across a step exactly where an odd number of real
/// roots cross `p = 0` (two that meet or split off the axis leave it alone). At the first
/// point (if `q > 0`; at `q = 0` each mode's less stable root is its branch's) one
/// eigen-solve of `A(0)` lists every untracked root in the right half plane. Across a step
/// where the determinant changes sign and the branches' parity does not, an untracked root
/// crossed: an eigen-solve on each side counts them (more after: an onset; fewer: an end;
/// a root within [`START_TOLERANCE`] of the axis is round-off and not counted), and the
/// crossing is refined by Brent's method on the determinant (polynomial in the swept
/// parameter: no pole can fake a sign change). A tracked and an untracked root crossing in
/// one step cancel, as two untracked ones do. In a step accepted as ambiguous, a sign change
/// with no tracked divergence (`tracked`, their `q`) inside is counted on every unstable
/// real root instead ([`UntrackedKind::DivergenceInAmbiguousStep`]).
/// `d` is that determinant at each point of `steps`, `zero_at` its zero in each step
/// (refined by Brent where it changes sign and Brent converged).
///
/// [`START_TOLERANCE`]: crate::START_TOLERANCE
fn untracked_real_roots(
    sys: &PkSystem<'_>,
    sweep: &Sweep,
    steps: &[tracking::Step<PkExtra>],
    (d, zero_at): (&[f64], &[Option<f64>]),
    tracked: &[f64],
    solves: &mut usize,
) -> Vec<UntrackedRoot> {
    let tracked_odd = |st: &tracking::Step<PkExtra>| {
        let unstable_real =
            |r: &&Root<PkExtra>| kind_of(r.value) == RootKind::Real && unstable(r.value.re, r.value.norm(), sys.floor);
        st.roots.iter().filter(unstable_real).count() % 2 == 1
    };
    let untracked =
        |j: usize, solves: &mut usize| sys.untracked_at(sweep.condition(steps[j].s), Some(&steps[j]), solves);
    let every = |j: usize, solves: &mut usize| sys.untracked_at(sweep.condition(steps[j].s), None, solves);
    let entry = |s_at: f64, re: Option<f64>, branch: String, kind: UntrackedKind, within: Option<[f64; 2]>| {
        let c = sweep.condition(s_at);
        UntrackedRoot { q: c.q, velocity: c.velocity, density: c.density, re, branch, kind, within }
    };
    let mut out = Vec::new();
    // At the start every root the branches miss is looked for (a parity cannot count two);
    // at q = 0 every mode's less stable root is a branch's, so nothing can be missed there.
    if sweep.condition(steps[0].s).q > 0.0 {
        for (re, branch) in untracked(0, solves) {
            out.push(entry(steps[0].s, Some(re), branch, UntrackedKind::UnstableAtStart, None));
        }
    }
    for j in 0..steps.len() - 1 {
        // A real root crosses p = 0 where the determinant changes sign (a NaN or a zero at an
        // end is no change); a tracked one where the branches' parity changes too. Where the
        // branches' parity changes and the determinant's does not, two real roots in the
        // right half plane met or split there, one of them a branch's: no crossing of zero
        // (helper-43: reading that as one made false divergences on four samples).
        // In a step the tracking accepted as ambiguous the branches may have swapped roots,
        // so their parity says nothing (the 2-DOF section at 100 from q = 0 to 1000: a branch
        // taking the untracked root there read as an untracked divergence end beside the
        // tracked onset at q = 4); only the determinant is read there (below).
        let (d0, d1) = (d[j], d[j + 1]);
        let sign_change = d0.is_finite() && d1.is_finite() && d0 * d1 < 0.0;
        if !sign_change {
            continue;
        }
        let (a, z) = (steps[j].s, steps[j + 1].s);
        let ambiguous = steps[j + 1].ambiguous();
        // In an ambiguous step the determinant still counts: a real root crossed zero there.
        // Where no branch's crossing in the step shows it (a tracked divergence is refined on
        // the same determinant, so it lies inside), it is reported from every unstable real
        // root's count on either side (fighter wing at 30 m/s to 1e8 Pa, the Goland wing at
        // 100 ft/s to 1e7, the 2-DOF section at 100 to 30,000: divergences the state space
        // finds, missing from p-k; helper-44).
        let (qa, qz) = (sweep.condition(a).q, sweep.condition(z).q);
        if ambiguous && tracked.iter().any(|t| (qa.min(qz)..=qa.max(qz)).contains(t)) {
            continue;
        }
        if !ambiguous && tracked_odd(&steps[j]) != tracked_odd(&steps[j + 1]) {
            continue;
        }
        // The count on either side (untracked roots, or in an ambiguous step every one)
        // tells an onset from an end.
        let (before, after) = if ambiguous {
            (every(j, solves), every(j + 1, solves))
        } else {
            (untracked(j, solves), untracked(j + 1, solves))
        };
        if after.len() == before.len() {
            // A root within the round-off tolerance of the axis at an end: nothing to report.
            continue;
        }
        let onset = after.len() > before.len();
        let (side, roots) = if onset { (j + 1, after) } else { (j, before) };
        // The crossing root is the one nearest zero on the unstable side.
        let branch = roots[0].1.clone();
        let direction = if onset { Direction::Destabilizing } else { Direction::Stabilizing };
        let kind = if ambiguous {
            UntrackedKind::DivergenceInAmbiguousStep { direction }
        } else {
            UntrackedKind::Divergence { direction }
        };
        out.push(match zero_at[j] {
            Some(s_zero) => entry(s_zero, None, branch, kind, None),
            // Not converged (the determinant not finite inside the step): the step.
            None => entry(steps[side].s, None, branch, kind, Some([qa.min(qz), qa.max(qz)])),
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Scaling an equation does not change the solution: a 3×3 system with one row
    /// multiplied by 10⁻³⁰⁰ (whose squared entries underflow to 0) solves to the unscaled
    /// system's solution, to the round-off of a well-conditioned 3×3 solve (the scaled
    /// row's inputs carry one rounding each: 1e-14; a subnormal row, 1e-310, keeps only
    /// about 40 of its bits, so 1e-11 there).
    #[test]
    fn a_tiny_row_solves_as_its_unscaled_equation() {
        let c = |re: f64, im: f64| Complex64::new(re, im);
        let a = [
            c(4.0, 1.0),
            c(1.0, 0.0),
            c(0.5, -1.0),
            c(1.0, 2.0),
            c(3.0, 0.0),
            c(-1.0, 0.5),
            c(0.0, 1.0),
            c(2.0, 1.0),
            c(5.0, 0.0),
        ];
        let b = [c(1.0, 0.0), c(0.0, 1.0), c(2.0, -1.0)];
        let (mut a1, mut b1) = (a, b);
        assert!(lu_solve_in_place(&mut a1, 3, &mut b1));
        for tiny in [1e-300, 1e300, 1e-310] {
            let (mut a2, mut b2) = (a, b);
            (3..6).for_each(|j| a2[j] *= tiny);
            b2[1] *= tiny;
            assert!(lu_solve_in_place(&mut a2, 3, &mut b2), "row scaled by {tiny}");
            let tol = if tiny < 1e-307 { 1e-11 } else { 1e-14 };
            for (x, y) in b1.iter().zip(&b2) {
                assert!((x - y).norm() <= tol * x.norm().max(1.0), "{x} vs {y} (row scaled by {tiny})");
            }
        }
    }

    /// The identity behind [`untracked_real_roots`]: the real roots of `A(0)` in the right
    /// half plane number odd exactly when the zero-root determinant and `det M` differ in
    /// sign. Checked against a full eigen-solve on the 2-DOF section (no rigid-body mode;
    /// past its divergence at q = 4 one real root is unstable) and on the fighter wing
    /// (free roll, its column replaced; divergence near 702,000 Pa at 30 m/s), below and
    /// above each divergence.
    #[test]
    fn the_determinants_sign_counts_the_unstable_real_roots() {
        let wing = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
        let cases = [
            (asero_aero::Samples::typical_section_2dof(), 2.0, [1.0, 3.0, 4.5, 6.0]),
            (wing, 30.0, [1e5, 6.5e5, 7.5e5, 8e5]),
        ];
        for (model, velocity, pressures) in cases {
            let sys = PkSystem::new(&model, Interpolation::CubicSpline);
            let zero = sys.persistent_zero_columns();
            let mass_sign = scaled_determinant(mat(&model.mass)).signum();
            let qat = sys.q.eval(0.0).unwrap();
            let mut counts = Vec::new();
            for q in pressures {
                let cond = FlightCondition { q, velocity, density: 2.0 * q / (velocity * velocity) };
                let d = sys.zero_root_determinant(cond, zero);
                let roots = eigen(&sys.state(cond, Some(&qat)), Vectors::None).unwrap();
                // A root within 1e-9 of the largest is the persistent zero or round-off.
                let scale = roots.values.iter().map(|v| v.norm()).fold(0.0, f64::max);
                let positive = roots.values.iter().filter(|v| v.im == 0.0 && v.re > 1e-9 * scale).count();
                assert_eq!(d * mass_sign < 0.0, positive % 2 == 1, "q = {q}: det {d}, {positive} unstable real roots");
                counts.push(positive);
            }
            assert!(counts.contains(&0) && counts.iter().any(|&c| c % 2 == 1), "both signs checked: {counts:?}");
        }
    }
}
