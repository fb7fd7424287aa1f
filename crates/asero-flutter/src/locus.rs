//! Root loci with mode tracking, and flutter and divergence points of a state-space
//! system family.
//!
//! **Tracking.** Every one of the `n` roots is followed by continuity from `q = 0`, where
//! it is labelled by its origin ([`label_roots`]). Between two parameter values the roots
//! are matched by an optimal assignment on the distance to the *predicted* root (secant
//! extrapolation of each branch): each root's nearest, where those are distinct and
//! clearly nearest (then they are the optimum), otherwise the Jonker–Volgenant solver of
//! the `lsap` crate (SciPy's `linear_sum_assignment`); a step needs only the eigenvalues
//! (the cheap solve). A
//! match is *ambiguous* when a branch's nearest competitor lies less than twice as far as
//! its match; then the eigenvectors decide: the right eigenvectors of the roots concerned
//! (the ambiguous branches' matches and competitors) are computed at both points, by
//! inverse iteration on the eigenvalues already found ([`crate::eigen::eigenvector`]:
//! one complex LU each, a tenth of a solve for all `n` vectors at 416 states), and the
//! assignment of those branches is redone on `distance + (1 − |vᵢᴴ uⱼ|)`; it is accepted
//! when each ambiguous branch's match correlates strongly (≥ 0.9) with its previous
//! eigenvector and every competitor weakly (≤ 0.5). Otherwise — or when a root moved further than
//! [`LocusSettings::max_relative_change`] from its prediction — the step is halved; steps
//! grow again when roots move little. A step forced at the minimum size is counted in the
//! status. (Eigenvectors of nearly repeated roots, such as Roger's repeated lags, rotate
//! freely; ambiguity is therefore judged by eigenvalue distance, with roots numerically
//! equal to the match not counted as competitors. Nor does the partner of a real-axis
//! event count — two real roots meeting to leave the axis as a complex pair, or a pair
//! returning to it: their eigenvectors coalesce at the branch point, so no step would
//! separate them, and either assignment describes the same pair.)
//!
//! **Two solves at once.** Where rayon's pool (the caller's, or the global one) has a thread
//! to spare, a step at the largest step size also solves the point one full step beyond it
//! (where the next step goes once this one is accepted at that size, as most are), and an
//! ambiguous step solves its two points' eigenvectors together, and an open loop's
//! lead-in end is solved beside the labelling at `q = 0`, each by `rayon::join`. A
//! solve ahead is used only when the search reaches its point, and counted only then: the
//! search, its diagnostics included, is the serial one bit for bit (each eigen-solve is
//! serial). The 416-state search of `benches/README.md` takes 0.83–0.95 of its serial time
//! on two threads.
//!
//! **Flutter points** are sign changes of `Re λ` of a complex branch (`Im λ > 0`; the
//! conjugate is not counted twice) from stable to unstable (onset) or back (end of a hump),
//! unstable meaning `Re λ > START_TOLERANCE · max(|λ|, ω_ref)` as at the start of the sweep
//! (round-off on the axis, an undamped structure at `q = 0`, is no crossing),
//! refined by Newton's method on the bordered eigenproblem in `(p, λ, v)` with the
//! analytic sensitivity `dλ/dp` (see `refine`: one small LU per iteration instead of an
//! eigen-solve), confirmed by an eigenvalue solve at the result, with Brent's method (the
//! crate's one bracketed root finder) as the fallback. **Divergence** is the same for a real root crossing zero.
//!
//! **Frequency range of interest.** A crossing whose reduced frequency `k = ω b / V`
//! exceeds the largest tabulated `k` is reported in [`FlutterSearch::beyond_range`], not
//! as flutter: the rational fit extrapolates there (a poorly fitted high mode may look
//! unstable at every speed).

use crate::eigen::{Roots, Vectors, eigen, eigenvector, state_matrix};
use crate::error::SearchError;
use crate::root1d::{Solution, brent};
use crate::sweep::Sweep;
use crate::types::{Direction, DivergencePoint, FlutterPoint, UnstableRoot, unstable};
use asero_model::Status;
use asero_statespace::{BlockKind, FlightCondition, StateSpace, SystemFamily};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// Settings of the sweep, tracking and refinement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocusSettings {
    /// The first step is the range divided by this. Default 40 (the paper's Fig. 2 shows
    /// loci that 40 steps resolve; adaptivity does the rest).
    pub initial_steps: usize,
    /// Largest step of the recorded sweep, as a fraction of its range (the unrecorded
    /// lead-ins from `q = 0` are limited by the step control alone). Default 0.05.
    pub max_step_fraction: f64,
    /// Smallest step, as a fraction of the range, below which an ambiguous step is
    /// accepted and counted as forced. Default 1e-7.
    pub min_step_fraction: f64,
    /// A step is refused when a root lands further than this from its prediction,
    /// relative to `max(|λ|, ω_ref)` with `ω_ref` the largest structural root at `q = 0`
    /// divided by 100. Default 0.05.
    pub max_relative_change: f64,
    /// Stop refining when the parameter changes by less than this, relative. Default
    /// 1e-13 (the issue asks for 1e-10; the Newton iteration gets there in 3–5 steps).
    pub refine_tolerance: f64,
    /// Newton iteration limit of the refinement. Default 60.
    pub max_refine_iterations: usize,
    /// A root is real when `|Im λ| ≤ real_tolerance · max(|λ|, 1)`. Default 1e-9.
    pub real_tolerance: f64,
    /// Upper end of the frequency range of interest in rad/s; `None` means the default
    /// `k_max V / b` at the crossing's speed (the largest tabulated `k`).
    pub omega_max: Option<f64>,
    /// Hard limit on accepted steps. Default 5000.
    pub max_points: usize,
}

impl Default for LocusSettings {
    fn default() -> Self {
        LocusSettings {
            initial_steps: 40,
            max_step_fraction: 0.05,
            min_step_fraction: 1e-7,
            max_relative_change: 0.05,
            refine_tolerance: 1e-13,
            max_refine_iterations: 60,
            real_tolerance: 1e-9,
            omega_max: None,
            max_points: 5000,
        }
    }
}

/// What a branch started as at `q = 0`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// A structural mode (by name).
    Mode(String),
    /// Aerodynamic lag state `i` (1-based).
    Lag(usize),
    /// An actuator (control-surface name).
    Actuator(String),
    /// A gust filter (gust name).
    Gust(String),
}

/// One tracked branch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// Its label: the origin, with ` (conjugate)` for the `Im λ < 0` twin of a pair.
    pub label: String,
    /// Its origin at `q = 0`.
    pub origin: Origin,
    /// The root at each accepted parameter value (`Locus::points`).
    pub roots: Vec<c64>,
}

/// A flight condition of the locus.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LocusPoint {
    /// Dynamic pressure.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
    /// Density.
    pub density: f64,
}

/// A root locus: the flight conditions and every branch's roots there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Locus {
    /// What was swept.
    pub sweep: Sweep,
    /// The accepted flight conditions, in sweep order (the `q = 0` labelling path of a
    /// velocity sweep is not included).
    pub points: Vec<LocusPoint>,
    /// The branches.
    pub branches: Vec<Branch>,
}

impl From<FlightCondition> for LocusPoint {
    fn from(f: FlightCondition) -> LocusPoint {
        LocusPoint { q: f.q, velocity: f.velocity, density: f.density }
    }
}

/// The counters of a search: what it cost and what went wrong. Their verdict,
/// [`SearchDiagnostics::status`], is [`FlutterSearch::status`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchDiagnostics {
    /// Dense eigenvalue problems solved (sweep and refinement; the eigenvectors an
    /// ambiguous step takes by inverse iteration are not counted, a solve for all of them
    /// where inverse iteration does not serve is).
    pub eigen_solves: usize,
    /// Steps accepted at the minimum step size although ambiguous.
    pub forced_steps: usize,
    /// Refinements that hit their iteration limit (their point is still reported).
    pub unconverged_refinements: usize,
    /// Whether the sweep stopped at `max_points` before the end of the range.
    pub truncated: bool,
}

impl SearchDiagnostics {
    /// The verdict of these counters: [`Status::NotConverged`] when a refinement hit its
    /// iteration limit (`unconverged_refinements > 0`); else [`Status::Flagged`] when steps
    /// were forced at the minimum size or the sweep was cut at `max_points`
    /// (`forced_steps > 0` or `truncated`); else [`Status::Converged`].
    pub fn status(&self) -> Status {
        if self.unconverged_refinements > 0 {
            Status::NotConverged
        } else if self.forced_steps > 0 || self.truncated {
            Status::Flagged
        } else {
            Status::Converged
        }
    }
}

/// A step accepted at the minimum size although the roots did not match unambiguously
/// (one of [`SearchDiagnostics::forced_steps`]): where it was, so that a `flagged` status
/// says which part of the locus to check.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForcedStep {
    /// The flight condition before the step.
    pub from: LocusPoint,
    /// The flight condition after it.
    pub to: LocusPoint,
    /// Which leg of the search it was on; the lead-ins are not recorded in the locus.
    pub leg: ForcedLeg,
}

/// The leg of the search a [`ForcedStep`] was on (JSON: `{"kind": "sweep"}`,
/// `{"kind": "pressure_lead_in"}`, `{"kind": "gain_lead_in", "from": 0.5, "to": 0.75}`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ForcedLeg {
    /// The recorded sweep: both ends are points of the locus.
    Sweep,
    /// The lead-in from `q = 0` to the start of the sweep, at the sweep's first speed (the
    /// step's ends give the dynamic pressures).
    PressureLeadIn,
    /// The lead-in of a closed loop's gains from zero to their values, at `q = 0` and the
    /// sweep's first speed (both ends of the step are that flight condition): between these
    /// fractions of the gains.
    GainLeadIn {
        /// The fraction of the gains before the step.
        from: f64,
        /// The fraction after it.
        to: f64,
    },
}

/// The result of a flutter search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlutterSearch {
    /// The tracked root locus.
    pub locus: Locus,
    /// Flutter crossings in the frequency range of interest, in sweep order.
    pub flutter: Vec<FlutterPoint>,
    /// Divergence crossings.
    pub divergence: Vec<DivergencePoint>,
    /// Crossings above the frequency range of interest (not flutter: the fit extrapolates).
    pub beyond_range: Vec<FlutterPoint>,
    /// Real roots that change sign through infinity, not through zero: the mass matrix
    /// `M̄_s = M_s + q (b/V)² A_s2` in `Z` is singular there, and beyond it the model has a
    /// real root far above the range of interest, of either sign. Not a divergence: the
    /// fit's apparent mass `A_s2` cancels the structure's mass at this `q` and speed
    /// (`q (b/V)²` large: a low speed at a high `q`). `q` is the first point of the
    /// sweep past the singular one (the step's unstable end; steps there are forced to the
    /// minimum size).
    pub through_infinity: Vec<DivergencePoint>,
    /// Roots already unstable at the first point of the sweep (one per complex pair, the
    /// upper root; [`crate::START_TOLERANCE`]): they cross nothing in the range, so they are
    /// not in `flutter` or `divergence`.
    pub unstable_at_start: Vec<UnstableRoot>,
    /// The verdict, from the counters by [`SearchDiagnostics::status`]: `not_converged` if a
    /// refinement hit its limit, `flagged` if steps were forced or the sweep truncated, else
    /// `converged`.
    pub status: Status,
    /// The counters behind the status.
    pub diagnostics: SearchDiagnostics,
    /// Where the forced steps were, in the order taken (as many as
    /// `diagnostics.forced_steps`).
    #[serde(default)]
    pub forced: Vec<ForcedStep>,
}

/// Labels the roots of a system at `q = 0` by the block of the state vector that is
/// "upstream" in their eigenvector: at `q = 0` the matrix is block triangular in the order
/// actuators and gust filters → structure → lags, so an actuator root's eigenvector has
/// `x_c` components, a structural one none in `x_c`, `x_g`, and a lag root only `x_a`.
pub fn label_roots(sys: &StateSpace, roots: &Roots, real_tolerance: f64) -> Vec<(String, Origin)> {
    let v = roots.right.as_ref().expect("labelling needs right eigenvectors");
    let part = &sys.partition;
    let n = sys.n_states();
    let blk = |k: BlockKind| part.block(k);
    (0..n)
        .map(|j| {
            let lambda = roots.values[j];
            // Each entry's magnitude once (`hypot`: each was taken many times, 45 ms of a
            // 416-state search's labelling).
            let mags: Vec<f64> = (0..n).map(|i| v[(i, j)].norm()).collect();
            let mag = |i: usize| mags[i];
            let total: f64 = (0..n).map(|i| mag(i).powi(2)).sum::<f64>().sqrt();
            let tiny = 1e-7 * total;
            let group_norm =
                |start: usize, len: usize| (start..start + len).map(|i| mag(i).powi(2)).sum::<f64>().sqrt();
            let c = blk(BlockKind::Control);
            let g = blk(BlockKind::Gust);
            let origin = if group_norm(c.start, c.len) > tiny {
                let per = c.len / sys.inputs.len().max(1);
                let best = (0..sys.inputs.len())
                    .max_by(|&a, &b| group_norm(c.start + a * per, per).total_cmp(&group_norm(c.start + b * per, per)))
                    .unwrap();
                Origin::Actuator(sys.inputs[best].clone())
            } else if group_norm(g.start, g.len) > tiny {
                let per = g.len / sys.gust_inputs.len().max(1);
                let best = (0..sys.gust_inputs.len())
                    .max_by(|&a, &b| group_norm(g.start + a * per, per).total_cmp(&group_norm(g.start + b * per, per)))
                    .unwrap();
                Origin::Gust(sys.gust_inputs[best].clone())
            } else {
                let modes = &part.modes;
                // At q = 0 a lag root's eigenvector has no structural part at all; a
                // structural root has one — for a rigid-body mode at λ = 0 only in the
                // displacement. Which mode: displacements weighted by |λ| (so that they
                // compare with velocities, v = λ d), unweighted where that leaves nothing.
                let present =
                    modes.iter().map(|m| mag(m.displacement).powi(2) + mag(m.velocity).powi(2)).sum::<f64>().sqrt();
                let weighted =
                    |m: &asero_statespace::ModeStates| (mag(m.displacement) * lambda.norm()).hypot(mag(m.velocity));
                let unweighted = |m: &asero_statespace::ModeStates| mag(m.displacement).hypot(mag(m.velocity));
                if present > tiny && !modes.is_empty() {
                    let weights: Vec<f64> = modes.iter().map(weighted).collect();
                    let by_weight = weights.iter().copied().fold(0.0, f64::max) > 0.0;
                    let measures: Vec<f64> = if by_weight { weights } else { modes.iter().map(unweighted).collect() };
                    let best = (0..modes.len()).max_by(|&a, &b| measures[a].total_cmp(&measures[b])).unwrap();
                    Origin::Mode(modes[best].name.clone())
                } else {
                    let a = blk(BlockKind::Aero);
                    let best = (0..a.len).max_by(|&x, &y| mag(a.start + x).total_cmp(&mag(a.start + y))).unwrap_or(0);
                    Origin::Lag(best + 1)
                }
            };
            let base = match &origin {
                Origin::Mode(m) => m.clone(),
                Origin::Lag(i) => format!("lag {i}"),
                Origin::Actuator(a) => format!("actuator {a}"),
                Origin::Gust(g) => format!("gust {g}"),
            };
            let conj = lambda.im < -real_tolerance * lambda.norm().max(1.0);
            (if conj { format!("{base} (conjugate)") } else { base }, origin)
        })
        .collect()
}

/// Makes labels unique by numbering repeats (`bend`, `bend #2`, …).
fn uniquify(labels: &mut [(String, Origin)]) {
    for i in 0..labels.len() {
        let mut count = 1;
        for j in 0..i {
            if labels[j].0 == labels[i].0 || labels[j].0.starts_with(&format!("{} #", labels[i].0)) {
                count += 1;
            }
        }
        if count > 1 {
            labels[i].0 = format!("{} #{count}", labels[i].0);
        }
    }
}

struct State {
    p: f64,
    flight: FlightCondition,
    values: Vec<c64>,
    /// `Z⁻¹A` at this point (kept so that eigenvectors can be computed when a later step
    /// needs them, without assembling again).
    matrix: Mat<f64>,
    /// Unit right eigenvectors of some branches, once computed.
    vectors: SomeVectors,
}

struct Tracker<'a, F: SystemFamily + ?Sized> {
    family: &'a F,
    settings: &'a LocusSettings,
    omega_ref: f64,
    eigen_solves: usize,
    /// The forced steps so far (their number is `SearchDiagnostics::forced_steps`).
    forced: Vec<ForcedStep>,
}

/// The cost matrix with any non-finite entry (an overflow of roots near `f64::MAX`: the
/// assembler keeps entries below it, but a prediction can overflow) replaced by a cost far
/// above any real one, so that the assignment is always defined.
fn finite_costs(mut cost: Vec<f64>) -> Vec<f64> {
    for c in &mut cost {
        if !c.is_finite() {
            *c = 1e300;
        }
    }
    cost
}

/// How far below every other cost of its row a row's least cost must lie for the
/// assignment to be taken from the row minima (`row_minima`): `1e-9` in the costs' units
/// (distances relative to a root's scale, plus `1 − |vᵢᴴ uⱼ|` where the eigenvectors
/// decide). That is far above the general solver's own round-off on such costs (`n` ulps
/// of the largest potential it forms: `1e-13` at 416 states for costs up to `1e3`), so
/// that where the margin holds both give the same assignment, and below any difference
/// that decides a match (roots within `1e-7` of each other count as the same root).
const ASSIGNMENT_MARGIN: f64 = 1e-9;

/// The assignment of each row `i < n` to its nearest column, where that is the optimal
/// assignment of the `n × n` costs `cost(i, j)`; `None` where it may not be. `key(i, j)`
/// orders a row's columns as its costs do (the costs themselves, or the squared distances
/// of which they are an increasing function).
///
/// Where each row's least cost lies in a column of its own, more than
/// [`ASSIGNMENT_MARGIN`] below the row's other costs, those columns are the assignment:
/// the sum of the row minima bounds every assignment's cost from below, and any other
/// assignment takes some row's larger cost, so it is the unique optimum. That is the
/// usual step of a sweep, where each root has moved a small fraction of its distance to
/// the others. Keys outside `f64`'s normal range (`1e-300` to `1e300`: squares that
/// underflow or overflow, non-finite costs) may not order their columns, so a row whose
/// second-least key lies there is left to the general solver, as is a non-finite key.
fn row_minima(n: usize, key: impl Fn(usize, usize) -> f64, cost: impl Fn(usize, usize) -> f64) -> Option<Vec<usize>> {
    let mut taken = vec![false; n];
    let mut cols = Vec::with_capacity(n);
    for i in 0..n {
        let (mut least, mut at, mut second, mut next) = (f64::INFINITY, n, f64::INFINITY, n);
        for j in 0..n {
            let k = key(i, j);
            if k < least {
                (second, next, least, at) = (least, at, k, j);
            } else if k < second {
                (second, next) = (k, j);
            }
        }
        if at == n || taken[at] {
            return None;
        }
        if next < n {
            let normal = second > 1e-300 && second < 1e300;
            if !(normal && cost(i, next) > cost(i, at) + ASSIGNMENT_MARGIN) {
                return None;
            }
        }
        taken[at] = true;
        cols.push(at);
    }
    Some(cols)
}

/// The minimum-cost assignment of rows to columns of an `n × n` cost matrix (row-major):
/// the column of each row. Non-finite costs count as `1e300` (`finite_costs`). From the
/// row minima where they are the optimum (`row_minima`); otherwise by the `lsap` crate
/// (Jonker–Volgenant, SciPy's `linear_sum_assignment`).
fn assignment(n: usize, cost: Vec<f64>) -> Vec<usize> {
    let cost = finite_costs(cost);
    assert_eq!(cost.len(), n * n, "assignment: an n × n cost matrix");
    let at = |i: usize, j: usize| cost[i * n + j];
    row_minima(n, at, at)
        .unwrap_or_else(|| lsap::solve(n, n, &cost, false).expect("a square finite cost matrix has an assignment").1)
}

/// [`assignment`] of the costs `|a_i − b_j| / scale_i` (`magnitude`), the distances of the
/// tracking, without forming them where the row minima decide: those are found by the
/// squared distances, and only each row's two nearest costs are formed. At 416 states the
/// `n²` square roots and divisions of the whole matrix took 2.6 ms a step, longer than
/// the rest of the step's tracking.
fn nearest_assignment(a: &[c64], b: &[c64], scale: impl Fn(usize) -> f64) -> Vec<usize> {
    let n = a.len();
    assert_eq!(b.len(), n, "nearest_assignment: as many roots on each side");
    let squared = |i: usize, j: usize| {
        let d = a[i] - b[j];
        d.re * d.re + d.im * d.im
    };
    let cost = |i: usize, j: usize| magnitude(a[i] - b[j]) / scale(i);
    row_minima(n, squared, cost).unwrap_or_else(|| {
        assignment(n, (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| cost(i, j)).collect())
    })
}

/// `Z⁻¹A` of a point's system and its eigenvalues.
type Solved = (Mat<f64>, Vec<c64>);

/// A point solved ahead, beside another solve: its parameter, its flight condition and
/// the solve's result.
type Ahead = (f64, FlightCondition, Result<Solved, SearchError>);

/// `Z⁻¹A` of a system and its eigenvalues ([`Tracker::values`] without the count).
fn system_values(sys: &StateSpace) -> Result<Solved, SearchError> {
    let s = state_matrix(&sys.Z, &sys.A);
    let values = eigen(&s, Vectors::None).map_err(SearchError::eigen(sys.flight))?.values;
    Ok((s, values))
}

/// Whether a second eigen-solve made beside the one needed can run on another thread:
/// rayon's pool (the caller's, or the global one of one thread per core) has more than one.
/// With one (`asero --jobs 1`) nothing is solved ahead, which would be work thrown away
/// whenever the step is not taken.
fn threads_to_spare() -> bool {
    rayon::current_num_threads() > 1
}

/// `|z|` as `√(re² + im²)`, several times faster than `hypot` (`c64::norm`), which guards
/// against overflow and underflow in the squares: it is used where they leave `f64`'s
/// range. For the `n²` distances and correlations of the tracking: at 416 states `hypot`
/// took 8.8 % of a flutter solve (`benches/README.md`). Within 1 ulp of `hypot`.
#[inline]
pub(crate) fn magnitude(z: c64) -> f64 {
    let s = z.re * z.re + z.im * z.im;
    if s > 1e-300 && s < 1e300 { s.sqrt() } else { z.norm() }
}

/// `|aᴴ b|`: the correlation of two unit eigenvectors.
fn correlation(a: &[c64], b: &[c64]) -> f64 {
    magnitude(a.iter().zip(b).map(|(x, y)| x.conj() * y).sum())
}

/// Unit right eigenvectors of some of a point's roots, by index (a branch's, or a root's
/// in the solver's order): those an ambiguous step needed, kept for the next one from the
/// same point.
type SomeVectors = BTreeMap<usize, Vec<c64>>;

/// An ambiguous step decided by the eigenvectors: the roots in branch order, and the
/// eigenvectors it computed, by branch.
type Resolved = (Vec<c64>, SomeVectors);

/// At most this many eigenvectors of one point by inverse iteration (`eigen::eigenvector`,
/// one complex LU each) before all `n` are taken from one solve with eigenvectors instead:
/// that solve cost 13 such LUs on the 416-state search's matrices (60 against 4.6 ms) and
/// 8 to 15 on test matrices of 38 and 100 states, so 8 keeps inverse iteration no dearer
/// where measured; an ambiguous step usually needs two to four.
const INVERSE_ITERATIONS_MAX: usize = 8;

/// The eigenvectors of `values[k]` for each `k` of `wanted` not yet in `known` (`values`
/// the eigenvalues of `matrix`): by inverse iteration, side by side where rayon has
/// threads, a root whose conjugate is also wanted taking the conjugate's vector (the matrix
/// is real); or, for more than [`INVERSE_ITERATIONS_MAX`] or where an iteration fails its
/// residual test, all of them from one solve with eigenvectors (counted in `solves`).
fn add_vectors(
    matrix: &Mat<f64>,
    values: &[c64],
    wanted: &[usize],
    known: &mut SomeVectors,
    solves: &mut usize,
) -> Result<(), crate::eigen::EigenError> {
    use rayon::prelude::*;
    let missing: Vec<usize> = wanted.iter().copied().filter(|k| !known.contains_key(k)).collect();
    // A root below the real axis whose exact conjugate is known or wanted too takes the
    // conjugate's vector.
    let partner: Vec<Option<usize>> = missing
        .iter()
        .map(|&k| {
            let z = values[k];
            (z.im < 0.0).then(|| missing.iter().chain(known.keys()).copied().find(|&m| values[m] == z.conj())).flatten()
        })
        .collect();
    let direct: Vec<usize> = missing.iter().zip(&partner).filter(|(_, p)| p.is_none()).map(|(&k, _)| k).collect();
    let found: Option<Vec<Vec<c64>>> = if direct.len() <= INVERSE_ITERATIONS_MAX {
        direct.par_iter().map(|&k| eigenvector(matrix, values[k])).collect()
    } else {
        None
    };
    match found {
        Some(found) => {
            for (k, v) in direct.iter().copied().zip(found) {
                known.insert(k, v);
            }
            for (&k, m) in missing.iter().zip(&partner) {
                if let Some(m) = m {
                    let v = known[m].iter().map(|x| x.conj()).collect();
                    known.insert(k, v);
                }
            }
        }
        None => {
            *solves += 1;
            let roots = eigen(matrix, Vectors::Right)?;
            // Same matrix, another solver: each value is matched to within round-off.
            let cols = nearest_assignment(values, &roots.values, |_| 1.0);
            let v = roots.right.expect("requested");
            for k in missing {
                known.insert(k, (0..v.nrows()).map(|r| v[(r, cols[k])]).collect());
            }
        }
    }
    Ok(())
}

/// The verdict on a match of roots between two points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Match {
    /// Every branch has a clear nearest root.
    Clear,
    /// Some branch has a competitor almost as near as its match (the eigenvectors may
    /// decide).
    Ambiguous,
    /// A root moved further than `max_relative_change` from its prediction (only a smaller
    /// step helps).
    TooFar,
}

impl<F: SystemFamily + ?Sized> Tracker<'_, F> {
    /// `Z⁻¹A` of a system and its eigenvalues (no eigenvectors: the cheap solve).
    fn values(&mut self, sys: &StateSpace) -> Result<(Mat<f64>, Vec<c64>), SearchError> {
        self.eigen_solves += 1;
        system_values(sys)
    }

    fn scale(&self, lambda: c64) -> f64 {
        lambda.norm().max(self.omega_ref)
    }

    /// Matches the roots at the new point to the branches by eigenvalue distance to the
    /// prediction. Returns the permutation (branch → new index) and the verdict.
    fn assign(&self, prev: &[c64], predicted: &[c64], new: &[c64]) -> (Vec<usize>, Match) {
        let n = predicted.len();
        let cols = nearest_assignment(predicted, new, |i| self.scale(prev[i]));
        let mut verdict = Match::Clear;
        for i in 0..n {
            let j = cols[i];
            let scale = self.scale(prev[i]);
            let d1 = (predicted[i] - new[j]).norm();
            if d1 > self.settings.max_relative_change * scale {
                return (cols, Match::TooFar);
            }
            // A competitor that is the partner of branch i in a real-axis event (two real
            // roots meeting to form a complex pair, or a pair splitting into two real
            // roots) does not make the match ambiguous: the two roots are the same
            // eigenvalue pair either way, and near the branch point their eigenvectors
            // coalesce, so no step size would tell them apart.
            let ambiguous = self.competitors(predicted[i], new, j, scale).any(|k| {
                let partner = cols.iter().position(|&c| c == k).expect("a permutation");
                !self.real_axis_pair(prev[i], prev[partner], scale)
            });
            if ambiguous {
                verdict = Match::Ambiguous;
            }
        }
        (cols, verdict)
    }

    /// Whether two branches' roots `a`, `b` are a pair meeting on (or leaving) the real
    /// axis: both real and within `max_relative_change` of each other, or each other's
    /// conjugates within that distance of the axis.
    fn real_axis_pair(&self, a: c64, b: c64, scale: f64) -> bool {
        let near = self.settings.max_relative_change * scale;
        let real = |z: c64| z.im.abs() <= self.settings.real_tolerance * z.norm().max(1.0);
        let both_real = real(a) && real(b) && (a - b).norm() <= near;
        let conjugates = (a - b.conj()).norm() <= 1e-9 * scale && a.im.abs() <= near;
        both_real || conjugates
    }

    /// The roots other than `new[j]` that lie almost as near to `predicted` as `new[j]`
    /// (less than twice as far), judged by eigenvalue distance: eigenvectors of nearly repeated
    /// roots, such as Roger's repeated lags, rotate freely and would make every step look
    /// ambiguous. Roots numerically equal to `new[j]` are not competitors.
    fn competitors<'s>(
        &self,
        predicted: c64,
        new: &'s [c64],
        j: usize,
        scale: f64,
    ) -> impl Iterator<Item = usize> + 's {
        let d1 = (predicted - new[j]).norm();
        let any = d1 > 1e-6 * scale;
        // `(2 d1)²` with room for the squares' rounding: a root whose squared distance
        // exceeds it is no nearer than `2 d1` by `norm` either, and is passed over without
        // the two `hypot`s (`n²` a step; at 416 states most of the assignment's time).
        // Where the bound overflows, every root goes to the exact test.
        let bound = 4.0 * d1 * d1 * (1.0 + 1e-12);
        (0..new.len()).filter(move |&k| {
            let z = predicted - new[k];
            any && k != j
                && (z.re * z.re + z.im * z.im <= bound || !bound.is_finite())
                && (new[k] - new[j]).norm() > 1e-7 * scale
                && z.norm() < 2.0 * d1
        })
    }

    /// The roots other than `new[j]`, the match of a branch predicted at `predicted`, that
    /// lie less than twice as far from the prediction and are not numerically `new[j]`:
    /// [`Tracker::competitors`] without its floor on the distance, the test of `resolve`.
    fn near_roots(&self, predicted: c64, new: &[c64], j: usize, scale: f64) -> Vec<usize> {
        let d1 = (predicted - new[j]).norm();
        (0..new.len())
            .filter(|&k| {
                k != j && magnitude(new[k] - new[j]) > 1e-7 * scale && magnitude(predicted - new[k]) < 2.0 * d1
            })
            .collect()
    }

    /// An ambiguous match, decided by eigenvector correlation where it can be. The roots
    /// concerned are each branch's match and its competitors (roots less than twice as far
    /// from its prediction), where it has any, and the branches matched to them; their
    /// right eigenvectors at both points (`add_vectors`: by inverse iteration), and those
    /// branches' assignment redone on `distance + (1 − |vᵢᴴ uⱼ|)`, the others keeping
    /// theirs. Where the new assignment gives a branch a competitor outside the set, the
    /// set grows and the assignment is redone. It is accepted when, for every branch with a
    /// competitor, its match correlates strongly (≥ 0.9) with the branch's previous
    /// eigenvector and every competitor weakly (≤ 0.5). Returns the roots in branch order
    /// and the new eigenvectors by branch, or `None` (halve the step).
    fn resolve(
        &mut self,
        state: &mut State,
        predicted: &[c64],
        perm: &[usize],
        new: &[c64],
        new_matrix: &Mat<f64>,
        new_flight: FlightCondition,
    ) -> Result<Option<Resolved>, SearchError> {
        let n = predicted.len();
        let mut owner = vec![0; n];
        for (i, &j) in perm.iter().enumerate() {
            owner[j] = i;
        }
        let scales: Vec<f64> = state.values.iter().map(|&v| self.scale(v)).collect();
        let mut roots = BTreeSet::new();
        for i in 0..n {
            let near = self.near_roots(predicted[i], new, perm[i], scales[i]);
            if !near.is_empty() {
                roots.insert(perm[i]);
                roots.extend(near);
            }
        }
        let mut new_vectors = SomeVectors::new();
        let (mut rows, mut cols);
        loop {
            let columns: Vec<usize> = roots.iter().copied().collect();
            rows = columns.iter().map(|&j| owner[j]).collect::<Vec<usize>>();
            // Both points' eigenvectors: independent, side by side where rayon has a thread to spare.
            let mut solves = (0, 0);
            let (previous, latest) = rayon::join(
                || add_vectors(&state.matrix, &state.values, &rows, &mut state.vectors, &mut solves.0),
                || add_vectors(new_matrix, new, &columns, &mut new_vectors, &mut solves.1),
            );
            self.eigen_solves += solves.0 + solves.1;
            previous.map_err(SearchError::eigen(state.flight))?;
            latest.map_err(SearchError::eigen(new_flight))?;
            let m = rows.len();
            let mut cost = vec![0.0; m * m];
            for (a, &i) in rows.iter().enumerate() {
                for (b, &j) in columns.iter().enumerate() {
                    let c = correlation(&state.vectors[&i], &new_vectors[&j]);
                    cost[a * m + b] = magnitude(predicted[i] - new[j]) / scales[i] + (1.0 - c.min(1.0));
                }
            }
            cols = perm.to_vec();
            for (a, b) in assignment(m, cost).into_iter().enumerate() {
                cols[rows[a]] = columns[b];
            }
            let outside: Vec<usize> = rows
                .iter()
                .flat_map(|&i| self.near_roots(predicted[i], new, cols[i], scales[i]))
                .filter(|k| !roots.contains(k))
                .collect();
            if outside.is_empty() {
                break;
            }
            roots.extend(outside);
        }
        for &i in &rows {
            let j = cols[i];
            let d1 = (predicted[i] - new[j]).norm();
            if d1 > self.settings.max_relative_change * scales[i] {
                return Ok(None);
            }
            let near = self.near_roots(predicted[i], new, j, scales[i]);
            let previous = &state.vectors[&i];
            if near.iter().any(|k| correlation(previous, &new_vectors[k]) > 0.5) {
                return Ok(None);
            }
            if !near.is_empty() && d1 > 1e-6 * scales[i] && correlation(previous, &new_vectors[&j]) < 0.9 {
                return Ok(None);
            }
        }
        let values = cols.iter().map(|&j| new[j]).collect();
        let vectors = rows.iter().map(|&i| (i, new_vectors[&cols[i]].clone())).collect();
        Ok(Some((values, vectors)))
    }
}

/// A leg of the tracking path. The recorded sweep starts with steps of
/// `range / initial_steps` and never exceeds `max_step_fraction` of its range. A lead-in
/// (gains from zero to their value, `q = 0` to the start of the sweep) is not recorded —
/// only the continuity of the labels matters there — so it tries its whole range in one
/// step and is limited by the step control alone (prediction error, ambiguity), which
/// halves on demand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Leg {
    /// The gains from zero (the parameter is their fraction).
    Gains,
    /// `q = 0` to the start of the sweep (the parameter is `q`).
    Pressure,
    Sweep,
}

/// Where a search stands, for progress reports ([`flutter_search_with_progress`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepProgress {
    /// The fraction of the sweep range covered, `0` to `1` (the lead-ins from `q = 0` count
    /// as `0`; the refinements come after `1`).
    pub fraction: f64,
    /// The parameter reached (`q` or `V`, as swept).
    pub parameter: f64,
    /// Accepted points so far.
    pub points: usize,
}

/// Tracks every root of `family` over `sweep` and finds flutter and divergence points.
pub fn flutter_search<F: SystemFamily + ?Sized>(
    family: &F,
    sweep: Sweep,
    settings: &LocusSettings,
) -> Result<FlutterSearch, SearchError> {
    flutter_search_with_progress(family, sweep, settings, &mut |_| {})
}

/// [`flutter_search`], calling `progress` at each accepted point of the sweep (the search
/// itself is the same).
pub fn flutter_search_with_progress<F: SystemFamily + ?Sized>(
    family: &F,
    sweep: Sweep,
    settings: &LocusSettings,
    progress: &mut dyn FnMut(SweepProgress),
) -> Result<FlutterSearch, SearchError> {
    sweep.validate()?;
    let (lo, hi) = sweep.bounds();
    let mut tracker = Tracker { family, settings, omega_ref: 1.0, eigen_solves: 0, forced: Vec::new() };
    // Labels at q = 0, at the sweep's first speed.
    let v0 = match sweep {
        Sweep::DynamicPressure { velocity, .. } => velocity,
        Sweep::Velocity { v_min, .. } => v_min,
    };
    let f0 = FlightCondition::new(0.0, v0)?;
    let sys0 = family.system_with_gain_fraction(f0, 0.0).map_err(SearchError::system)?;
    let matrix0 = state_matrix(&sys0.Z, &sys0.A);
    // The lead-in from q = 0 to the sweep's first point is one step where it goes well: an
    // open loop's first point is solved beside the labelling's solve where rayon has a
    // thread to spare (used, and counted, only if the lead-in takes that step).
    let q_start = sweep.flight(lo)?.q;
    let lead_in = (q_start > 0.0 && !family.has_feedback() && threads_to_spare())
        .then(|| FlightCondition::new(q_start, v0).ok().and_then(|f| Some((f, family.system(f).ok()?))))
        .flatten();
    tracker.eigen_solves += 1;
    let (roots0, lead_in) = match &lead_in {
        Some((f, sys)) => {
            let (roots0, solved) = rayon::join(|| eigen(&matrix0, Vectors::Right), || system_values(sys));
            (roots0, Some((q_start, *f, solved)))
        }
        None => (eigen(&matrix0, Vectors::Right), None),
    };
    let roots0 = roots0.map_err(SearchError::eigen(f0))?;
    let mut labels = label_roots(&sys0, &roots0, settings.real_tolerance);
    uniquify(&mut labels);
    let structural_max = roots0
        .values
        .iter()
        .zip(&labels)
        .filter(|(_, l)| matches!(l.1, Origin::Mode(_)))
        .map(|(v, _)| v.norm())
        .fold(0.0, f64::max);
    tracker.omega_ref = (structural_max / 100.0).max(1e-6);
    // The labelling's eigenvectors, for a first ambiguous step from `q = 0`.
    let v = roots0.right.as_ref().expect("requested");
    let vectors = (0..v.ncols()).map(|c| (c, (0..v.nrows()).map(|r| v[(r, c)]).collect())).collect();
    let mut state = State { p: 0.0, flight: f0, values: roots0.values.clone(), matrix: matrix0, vectors };
    let mut slope: Option<Vec<c64>> = None;
    let mut sink = |_: &State| {};
    // Gains from zero to their value at q = 0 (closed loops are labelled by their open loop).
    if family.has_feedback() {
        let path = |t: f64| Ok((f0, family.system_with_gain_fraction(f0, t).map_err(SearchError::system)?));
        advance(&mut tracker, &path, &mut state, &mut slope, 1.0, Leg::Gains, &mut sink, &mut None, None)?;
        slope = None;
    }
    // From q = 0 to the start of the sweep (a q-sweep at the first speed).
    if q_start > 0.0 {
        state.p = 0.0;
        let path = |q: f64| {
            let f = FlightCondition::new(q, v0)?;
            Ok((f, family.system(f).map_err(SearchError::system)?))
        };
        advance(&mut tracker, &path, &mut state, &mut slope, q_start, Leg::Pressure, &mut sink, &mut None, lead_in)?;
    }
    // The sweep proper.
    state.p = lo;
    let n = state.values.len();
    let mut branches: Vec<Branch> =
        labels.iter().map(|(l, o)| Branch { label: l.clone(), origin: o.clone(), roots: Vec::new() }).collect();
    let (b0, v_start) = (family.semichord(), state.flight.velocity);
    let omega_max_start = settings.omega_max.unwrap_or(family.k_max() * v_start / b0);
    let unstable_at_start: Vec<UnstableRoot> = (0..n)
        .filter(|&i| unstable(state.values[i].re, state.values[i].norm(), tracker.omega_ref))
        .filter(|&i| state.values[i].im >= 0.0)
        .map(|i| {
            let (re, omega) = (state.values[i].re, state.values[i].im);
            UnstableRoot::new(&branches[i].label, re, omega, omega * b0 / v_start, omega > omega_max_start)
        })
        .collect();
    let mut points = Vec::new();
    let mut history: Vec<(f64, FlightCondition, Vec<c64>)> = Vec::new();
    let mut record = |s: &State| {
        points.push(s.flight.into());
        for i in 0..n {
            branches[i].roots.push(s.values[i]);
        }
        history.push((s.p, s.flight, s.values.clone()));
        progress(SweepProgress { fraction: (s.p - lo) / (hi - lo), parameter: s.p, points: points.len() });
    };
    record(&state);
    slope = None;
    let mut truncated = Some(false);
    let path = |p: f64| {
        let f = sweep.flight(p)?;
        Ok((f, family.system(f).map_err(SearchError::system)?))
    };
    advance(&mut tracker, &path, &mut state, &mut slope, hi, Leg::Sweep, &mut record, &mut truncated, None)?;
    let truncated = truncated.unwrap_or(false);

    // Crossings.
    let b = family.semichord();
    let k_max = family.k_max();
    let mut flutter = Vec::new();
    let mut beyond = Vec::new();
    let mut divergence = Vec::new();
    let mut through_infinity = Vec::new();
    let mut unconverged = 0;
    let tol = settings.real_tolerance;
    // A root is unstable when `Re λ` exceeds the start's round-off tolerance (`unstable`,
    // `START_TOLERANCE`): an undamped structure's roots at `q = 0`, or every root at a
    // density so small that the aerodynamic terms are below round-off, lie at `|Re λ| ≈
    // 1e-15 |λ|` with either sign, and a sign change of that noise is no crossing (it made
    // flutter `end` rows at `q = 0` of every undamped mode in a `q` sweep from 0).
    let omega_ref = tracker.omega_ref;
    let is_unstable = |z: c64| unstable(z.re, z.norm(), omega_ref);
    // The upper end of the frequency range of interest at a speed (`--omega-max`, or the
    // table's `k_max V / b`).
    let omega_max_at = |velocity: f64| settings.omega_max.unwrap_or(k_max * velocity / b);
    for i in 0..n {
        for s in 1..history.len() {
            let (a, bb) = (history[s - 1].2[i], history[s].2[i]);
            let real_a = a.im.abs() <= tol * a.norm().max(1.0);
            let real_b = bb.im.abs() <= tol * bb.norm().max(1.0);
            if is_unstable(a) == is_unstable(bb) {
                continue;
            }
            let direction = if is_unstable(bb) { Direction::Destabilizing } else { Direction::Stabilizing };
            // Where `Re λ` does not change sign, the end that is not unstable lies within the
            // tolerance above the axis (`0 < Re λ ≤ START_TOLERANCE · |λ|`, a damping ratio
            // under 1e-9): the crossing is that point, to the tolerance; there is no
            // bracket to refine.
            let bracketed = (a.re <= 0.0) != (bb.re <= 0.0);
            let crossing = |tracker: &mut Tracker<'_, F>| -> Result<(f64, c64, bool), SearchError> {
                if bracketed {
                    refine(tracker, &sweep, &history[s - 1], &history[s], i, settings)
                } else {
                    let at = if is_unstable(a) { &history[s] } else { &history[s - 1] };
                    Ok((at.0, at.2[i], true))
                }
            };
            if real_a && real_b {
                // A real root changes sign through zero (divergence) or through infinity,
                // where `M̄_s = M_s + q (b/V)² A_s2` is singular. Through infinity both ends
                // of the step lie far above the range of interest, on either side (HA145B at
                // 3000 in/s: lag 6 from −1e10 to +1.4e8 1/s at q = 9.9 psi, which was the
                // first "divergence", before the true one at 22.4 psi); through zero they
                // cannot, since an accepted step moves a root by a fraction of `|λ|`. Such a
                // step is not refined: there is no `Re λ = 0` to find, and the refinement
                // would settle on another root. Its `q` is the step's unstable end.
                let point = |f: FlightCondition| DivergencePoint {
                    q: f.q,
                    velocity: f.velocity,
                    density: f.density,
                    branch: branches[i].label.clone(),
                    direction,
                };
                let (f0, f1) = (history[s - 1].1, history[s].1);
                if a.norm() > omega_max_at(f0.velocity) && bb.norm() > omega_max_at(f1.velocity) {
                    through_infinity.push(point(if is_unstable(bb) { f1 } else { f0 }));
                    continue;
                }
                let (p, _, converged) = crossing(&mut tracker)?;
                unconverged += usize::from(!converged);
                divergence.push(point(sweep.flight(p)?));
            } else if a.im > 0.0 && bb.im > 0.0 {
                let (p, lambda, converged) = crossing(&mut tracker)?;
                unconverged += usize::from(!converged);
                let f = sweep.flight(p)?;
                let omega = lambda.im;
                let k = omega * b / f.velocity;
                let point = FlutterPoint {
                    q: f.q,
                    omega,
                    velocity: f.velocity,
                    density: f.density,
                    k,
                    branch: branches[i].label.clone(),
                    direction,
                    restabilizes_at_q: None,
                };
                if omega > omega_max_at(f.velocity) { beyond.push(point) } else { flutter.push(point) }
            }
        }
    }
    for list in [&mut flutter, &mut beyond] {
        list.sort_by(|x, y| x.q.total_cmp(&y.q));
        for idx in 0..list.len() {
            if list[idx].direction == Direction::Destabilizing {
                let end = list[idx + 1..]
                    .iter()
                    .find(|p| p.branch == list[idx].branch && p.direction == Direction::Stabilizing)
                    .map(|p| p.q);
                list[idx].restabilizes_at_q = end;
            }
        }
    }
    divergence.sort_by(|x, y| x.q.total_cmp(&y.q));
    let diagnostics = SearchDiagnostics {
        eigen_solves: tracker.eigen_solves,
        forced_steps: tracker.forced.len(),
        unconverged_refinements: unconverged,
        truncated,
    };
    Ok(FlutterSearch {
        locus: Locus { sweep, points, branches },
        flutter,
        divergence,
        beyond_range: beyond,
        through_infinity,
        unstable_at_start,
        status: diagnostics.status(),
        diagnostics,
        forced: tracker.forced,
    })
}

/// Advances `state` along `path` (parameter → flight condition and system) to `end`, calling `record` at each accepted
/// point. `truncated` (when `Some`) receives whether `max_points` stopped the sweep.
/// `ahead`: a point already solved beside another solve, used if the leg's first step
/// reaches it.
#[allow(clippy::too_many_arguments)] // one leg of the sweep: the tracker's state and the leg's ends, passed apart
fn advance<F: SystemFamily + ?Sized>(
    tracker: &mut Tracker<'_, F>,
    path: &dyn Fn(f64) -> Result<(FlightCondition, StateSpace), SearchError>,
    state: &mut State,
    slope: &mut Option<Vec<c64>>,
    end: f64,
    leg: Leg,
    record: &mut dyn FnMut(&State),
    truncated: &mut Option<bool>,
    ahead: Option<Ahead>,
) -> Result<(), SearchError> {
    let settings = tracker.settings;
    let start = state.p;
    let range = end - start;
    let h_max = match leg {
        Leg::Gains | Leg::Pressure => range,
        Leg::Sweep => settings.max_step_fraction * range,
    };
    let h_min = settings.min_step_fraction * range;
    let mut h = match leg {
        Leg::Gains | Leg::Pressure => range,
        Leg::Sweep => range / settings.initial_steps as f64,
    };
    let mut accepted = 0;
    // The point a step of `h` from `p` reaches (the last step lands on `end`).
    let reach = |p: f64, h: f64| {
        let step = h.min(end - p);
        if end - p - step < 1e-12 * range { end } else { p + step }
    };
    // The eigenvalues of the point the next step reaches if this one is accepted with little
    // movement (the step grown by half, to the cap at most), solved beside it where rayon has
    // a thread to spare: most steps are (the 416-state sweep of `benches/README.md`: 31 of
    // its 37 accepted, the coalescence of its modes 1 and 2 left by steps growing from a
    // twentieth of the cap). Only a solve whose point is then reached is used and counted,
    // so the search and its diagnostics are those of a serial run, bit for bit.
    let mut ahead = ahead;
    while state.p < end {
        if accepted >= settings.max_points {
            if let Some(t) = truncated.as_mut() {
                *t = true;
            }
            break;
        }
        let step = h.min(end - state.p);
        let p_new = reach(state.p, h);
        // A point solved ahead comes with its flight condition: its system, assembled for
        // that solve, is not assembled again.
        let (flight, solved) = match ahead.take() {
            Some((p, flight, solved)) if p == p_new => (flight, solved),
            _ => {
                let (flight, sys) = path(p_new)?;
                let p_ahead = reach(p_new, (step * 1.5).min(h_max));
                let next = (matches!(leg, Leg::Sweep) && p_ahead > p_new && threads_to_spare())
                    .then(|| path(p_ahead))
                    .and_then(Result::ok);
                let solved = match next {
                    Some((next_flight, next_sys)) => {
                        let (solved, solved_ahead) = rayon::join(|| system_values(&sys), || system_values(&next_sys));
                        ahead = Some((p_ahead, next_flight, solved_ahead));
                        solved
                    }
                    None => system_values(&sys),
                };
                (flight, solved)
            }
        };
        tracker.eigen_solves += 1;
        let (matrix, new_values) = solved?;
        let predicted: Vec<c64> = match slope {
            Some(sl) => state.values.iter().zip(sl.iter()).map(|(v, d)| v + d * (p_new - state.p)).collect(),
            None => state.values.clone(),
        };
        let (perm, verdict) = tracker.assign(&state.values, &predicted, &new_values);
        let in_order = || perm.iter().map(|&j| new_values[j]).collect::<Vec<_>>();
        let (ok, values, vectors) = match verdict {
            Match::Clear => (true, in_order(), SomeVectors::new()),
            Match::Ambiguous => match tracker.resolve(state, &predicted, &perm, &new_values, &matrix, flight)? {
                Some((values, vectors)) => (true, values, vectors),
                None => (false, in_order(), SomeVectors::new()),
            },
            Match::TooFar => (false, in_order(), SomeVectors::new()),
        };
        if !ok && step > h_min {
            h = step / 2.0;
            continue;
        }
        if !ok {
            let (from, to) = (state.flight.into(), flight.into());
            let leg = match leg {
                Leg::Gains => ForcedLeg::GainLeadIn { from: state.p, to: p_new },
                Leg::Pressure => ForcedLeg::PressureLeadIn,
                Leg::Sweep => ForcedLeg::Sweep,
            };
            tracker.forced.push(ForcedStep { from, to, leg });
        }
        let moved = values
            .iter()
            .zip(&predicted)
            .zip(&state.values)
            .map(|((v, pr), old)| (v - pr).norm() / old.norm().max(tracker.omega_ref))
            .fold(0.0, f64::max);
        *slope = Some(values.iter().zip(&state.values).map(|(v, old)| (v - old) / (p_new - state.p)).collect());
        *state = State { p: p_new, flight, values, matrix, vectors };
        record(state);
        accepted += 1;
        if ok && moved < settings.max_relative_change / 4.0 {
            h = (step * 1.5).min(h_max);
        } else {
            h = step;
        }
    }
    Ok(())
}

/// Refines the crossing of `Re λ_i = 0` between two accepted points. Returns the
/// parameter, the root there, and whether it converged.
///
/// **Method: Newton on the bordered eigenproblem.** The unknowns are the parameter `p`,
/// the root `λ` and its right eigenvector `v`; the equations `(S(p) − λ I) v = 0`,
/// `cᴴ v = 1` (`c` the starting vector) and `Re λ = 0`. Each iteration factorizes the
/// bordered matrix `J = [S − λI, −v; cᴴ, 0]` once (an `(n+1)²` complex LU, far cheaper than
/// an eigen-solve) and uses it twice: for the Newton correction of `(v, λ)` at fixed `p`,
/// and for the analytic sensitivity `J [v_p; λ_p] = [−S' v; 0]`, i.e. `dλ/dp`
/// (`S' = dS/dp` by a central difference of the assembled matrices, exact to round-off
/// where `S` is quadratic in `p`, as in a `q` sweep or a velocity sweep at fixed density).
/// Then `p ← p − Re λ / Re λ_p`. The start is the secant point of the bracket and the
/// eigenpair there; the result is confirmed by one eigenvalue solve at the final `p` (the
/// reported root is the solver's, so its real part is that of an eigenvalue, not of the
/// iteration). Should the iteration leave the bracket or not settle, Brent's method on
/// `Re λ(p)`, eigenvalues only, takes over (`fallback`).
fn refine<F: SystemFamily + ?Sized>(
    tracker: &mut Tracker<'_, F>,
    sweep: &Sweep,
    left: &(f64, FlightCondition, Vec<c64>),
    right: &(f64, FlightCondition, Vec<c64>),
    i: usize,
    settings: &LocusSettings,
) -> Result<(f64, c64, bool), SearchError> {
    let (la, lb) = (left.2[i], right.2[i]);
    let (lo, hi) = (left.0.min(right.0), left.0.max(right.0));
    let want_real = la.im.abs() <= settings.real_tolerance * la.norm().max(1.0);
    let interpolate = |p: f64| la + (lb - la) * ((p - left.0) / (right.0 - left.0));
    // The root of `values` nearest to `pred` (upper half plane for a complex branch).
    let pick = |values: &[c64], pred: c64| -> usize {
        (0..values.len())
            .filter(|&j| want_real || values[j].im > 0.0)
            .min_by(|&x, &y| (values[x] - pred).norm().total_cmp(&(values[y] - pred).norm()))
            .unwrap_or(0)
    };
    let matrix_at = |p: f64| -> Result<Mat<f64>, SearchError> {
        let sys = tracker.family.system(sweep.flight(p)?).map_err(SearchError::system)?;
        Ok(state_matrix(&sys.Z, &sys.A))
    };
    let p0 = left.0 + (right.0 - left.0) * (-la.re) / (lb.re - la.re);
    let s0 = matrix_at(p0)?;
    tracker.eigen_solves += 1;
    let values = eigen(&s0, Vectors::None).map_err(SearchError::eigen(sweep.flight(p0)?))?.values;
    let j0 = pick(&values, interpolate(p0));
    let n = s0.nrows();
    let mut lambda = values[j0];
    // The start's eigenvector by inverse iteration (one complex LU, where a solve for every
    // eigenvector cost twice the eigenvalues' at 416 states), or from that solve where
    // inverse iteration fails its residual test.
    let mut start = SomeVectors::new();
    add_vectors(&s0, &values, &[j0], &mut start, &mut tracker.eigen_solves)
        .map_err(SearchError::eigen(sweep.flight(p0)?))?;
    let mut v = start.remove(&j0).expect("added");
    let c = v.clone();
    let mut p = p0;
    let mut s = s0;
    let mut newton_converged = false;
    for _ in 0..settings.max_refine_iterations.min(30) {
        let mut delta = 1e-6 * (hi - lo).max(p.abs() * 1e-3);
        // Never past half-way to zero, so that `p − δ` is a flight condition (`V > 0`)
        // where a step spans decades: from V = 1e-6 to 1e8, `1e-6 (hi − lo)` reached V = 0
        // and the search failed (helper-45).
        if p > 0.0 {
            delta = delta.min(0.5 * p);
        }
        let (pp, pm) = (p + delta, (p - delta).max(0.0));
        let (sp, sm) = (matrix_at(pp)?, matrix_at(pm)?);
        let j = Mat::<c64>::from_fn(n + 1, n + 1, |r, k| match (r < n, k < n) {
            (true, true) => c64::new(s[(r, k)], 0.0) - if r == k { lambda } else { c64::new(0.0, 0.0) },
            (true, false) => -v[r],
            (false, true) => c[k].conj(),
            (false, false) => c64::new(0.0, 0.0),
        });
        let lu = j.partial_piv_lu();
        let mut rhs = Mat::<c64>::zeros(n + 1, 2);
        for r in 0..n {
            let mut sv = c64::new(0.0, 0.0);
            let mut dsv = c64::new(0.0, 0.0);
            for k in 0..n {
                sv += s[(r, k)] * v[k];
                dsv += (sp[(r, k)] - sm[(r, k)]) / (pp - pm) * v[k];
            }
            rhs[(r, 0)] = -(sv - lambda * v[r]);
            rhs[(r, 1)] = -dsv;
        }
        rhs[(n, 0)] = -((0..n).map(|k| c[k].conj() * v[k]).sum::<c64>() - 1.0);
        let x = lu.solve(&rhs);
        let dlambda = x[(n, 0)];
        for r in 0..n {
            v[r] += x[(r, 0)];
        }
        lambda += dlambda;
        let lambda_p = x[(n, 1)];
        if !(lambda.re.is_finite() && lambda_p.re.is_finite()) || lambda_p.re == 0.0 {
            break;
        }
        let dp = -lambda.re / lambda_p.re;
        let p_new = p + dp;
        if !(p_new >= lo && p_new <= hi) {
            break;
        }
        let scale = tracker.scale(lambda);
        if dp.abs() <= settings.refine_tolerance * p.abs().max(1e-300) && dlambda.norm() <= 1e-12 * scale {
            newton_converged = true;
            break;
        }
        for r in 0..n {
            v[r] += x[(r, 1)] * dp;
        }
        lambda += lambda_p * dp;
        p = p_new;
        s = matrix_at(p)?;
    }
    if newton_converged {
        tracker.eigen_solves += 1;
        let values = eigen(&s, Vectors::None).map_err(SearchError::eigen(sweep.flight(p)?))?.values;
        let j = pick(&values, lambda);
        if (values[j] - lambda).norm() <= 1e-6 * tracker.scale(lambda) {
            return Ok((p, values[j], true));
        }
    }
    fallback(tracker, sweep, left, right, i, settings, &pick)
}

/// The fallback refinement: Brent's method (the crate's one bracketed root finder, module
/// `root1d`) on `Re λ_i(p)` over the bracket of the two accepted points, eigenvalues only,
/// following the branch by the root nearest to its linear interpolation between them; to
/// a bracket of relative width [`LocusSettings::refine_tolerance`], in at most
/// [`LocusSettings::max_refine_iterations`] evaluations. Returns the parameter, the root
/// there (the one the method evaluated at that parameter) and whether it converged.
fn fallback<F: SystemFamily + ?Sized>(
    tracker: &mut Tracker<'_, F>,
    sweep: &Sweep,
    left: &(f64, FlightCondition, Vec<c64>),
    right: &(f64, FlightCondition, Vec<c64>),
    i: usize,
    settings: &LocusSettings,
    pick: &dyn Fn(&[c64], c64) -> usize,
) -> Result<(f64, c64, bool), SearchError> {
    let (la, lb) = (left.2[i], right.2[i]);
    // Every evaluated (p, λ), so that the root at Brent's answer is known without a solve.
    let mut seen: Vec<(f64, c64)> = vec![(left.0, la), (right.0, lb)];
    let mut failure: Option<SearchError> = None;
    let mut f = |p: f64| -> f64 {
        let pred = la + (lb - la) * ((p - left.0) / (right.0 - left.0));
        let sys = match sweep
            .flight(p)
            .map_err(SearchError::from)
            .and_then(|f| tracker.family.system(f).map_err(SearchError::system))
        {
            Ok(sys) => sys,
            Err(e) => {
                failure = Some(e);
                return f64::NAN;
            }
        };
        let values = match tracker.values(&sys) {
            Ok((_, values)) => values,
            Err(e) => {
                failure = Some(e);
                return f64::NAN;
            }
        };
        let lambda = values[pick(&values, pred)];
        seen.push((p, lambda));
        lambda.re
    };
    let solution =
        brent(&mut f, left.0, right.0, la.re, lb.re, settings.refine_tolerance, settings.max_refine_iterations);
    if let Some(e) = failure {
        return Err(e);
    }
    let root_at = |p: f64| seen.iter().rev().find(|(x, _)| *x == p).map(|&(_, l)| l);
    match solution {
        Some(Solution { x, converged }) => Ok((x, root_at(x).expect("Brent answers an evaluated point"), converged)),
        // A non-finite root: the last point evaluated, not converged.
        None => {
            let &(p, lambda) = seen.last().expect("the ends are in the list");
            Ok((p, lambda, false))
        }
    }
}

/// The roots of `family` at `flight`, each with the label of its branch, found by tracking
/// from `q = 0` at the same speed (so labels mean the same as in a root locus).
pub fn roots_at<F: SystemFamily + ?Sized>(
    family: &F,
    flight: FlightCondition,
    settings: &LocusSettings,
) -> Result<Vec<(String, c64)>, SearchError> {
    let q_max = if flight.q > 0.0 { flight.q } else { f64::MIN_POSITIVE };
    let search =
        flutter_search(family, Sweep::DynamicPressure { velocity: flight.velocity, q_min: 0.0, q_max }, settings)?;
    let mut out: Vec<(String, c64)> = search
        .locus
        .branches
        .iter()
        .map(|b| (b.label.clone(), if flight.q > 0.0 { *b.roots.last().unwrap() } else { b.roots[0] }))
        .collect();
    out.sort_by(|a, b| {
        a.1.im.abs().total_cmp(&b.1.im.abs()).then(b.1.im.total_cmp(&a.1.im)).then(a.1.re.total_cmp(&b.1.re))
    });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::uniform;
    use asero_statespace::{Loop, Partition, StateSpaceError};

    /// The total cost of an assignment.
    fn total(n: usize, cost: &[f64], cols: &[usize]) -> f64 {
        (0..n).map(|i| cost[i * n + cols[i]]).sum()
    }

    /// `add_vectors`: a few roots by inverse iteration (no solve counted), a root below the
    /// axis taking its conjugate's vector conjugated (the matrix is real), more than
    /// [`INVERSE_ITERATIONS_MAX`] from one solve with eigenvectors (counted); both give
    /// each root's eigenvector (`|xᴴ v| = 1` to `1e-8` on this matrix of well separated
    /// roots, first-order error `n ε ‖A‖ / gap`), and known vectors are kept.
    #[test]
    fn add_vectors_by_inverse_iteration_or_one_solve() {
        let mut rnd = uniform(0x5851f42d4c957f2d);
        let n = 20;
        let a = Mat::from_fn(n, n, |_, _| rnd());
        let values = eigen(&a, Vectors::None).expect("finite").values;
        let pair = (0..n).find(|&k| values[k].im > 0.0).expect("a complex pair");
        let below = (0..n).find(|&k| values[k] == values[pair].conj()).expect("its conjugate, exact");
        let other = (0..n).find(|&k| k != pair && k != below).expect("a third root");
        let (mut few, mut solves) = (SomeVectors::new(), 0);
        add_vectors(&a, &values, &[below, pair, other], &mut few, &mut solves).expect("vectors");
        assert_eq!((few.len(), solves), (3, 0));
        assert!(few[&below].iter().zip(&few[&pair]).all(|(x, y)| *x == y.conj()));
        let mut all = few.clone();
        all.remove(&other);
        let wanted: Vec<usize> = (0..n).collect();
        add_vectors(&a, &values, &wanted, &mut all, &mut solves).expect("vectors");
        assert_eq!((all.len(), solves), (n, 1));
        assert_eq!(all[&pair], few[&pair], "a known vector is kept");
        for k in 0..n {
            let x = eigenvector(&a, values[k]).expect("an eigenvalue");
            assert!(correlation(&x, &all[&k]) >= 1.0 - 1e-8, "root {k}: {}", correlation(&x, &all[&k]));
        }
    }

    /// Where the row minima give the assignment, it is the general solver's (the optimum,
    /// unique where the margin holds), checked on matrices where they mostly do (a
    /// permutation's costs well below the rest) and where they mostly do not (uniform
    /// costs, near ties, non-finite entries); and `assignment` is the optimum either way.
    #[test]
    fn row_minima_are_the_optimal_assignment_where_taken() {
        let mut rnd = uniform(0x2545f4914f6cdd1d);
        let (mut taken, mut left) = (0, 0);
        for case in 0..600 {
            let n = 1 + case % 40;
            let perm: Vec<usize> = {
                let mut p: Vec<usize> = (0..n).collect();
                for i in (1..n).rev() {
                    p.swap(i, ((rnd() + 0.5) * (i + 1) as f64) as usize % (i + 1));
                }
                p
            };
            let mut cost: Vec<f64> = (0..n * n).map(|_| rnd() + 0.5).collect();
            match case % 4 {
                // A permutation nearest in every row.
                0 | 1 => (0..n).for_each(|i| cost[i * n + perm[i]] *= 1e-3),
                // A near tie in some row: within the margin of the least.
                2 => {
                    (0..n).for_each(|i| cost[i * n + perm[i]] *= 1e-3);
                    if n > 1 {
                        cost[(perm[0] + 1) % n] = cost[perm[0]] + 1e-12;
                    }
                }
                // Uniform costs, with a non-finite entry.
                _ => cost[n * n / 2] = [f64::NAN, f64::INFINITY, 1e308][case % 3],
            }
            let finite = finite_costs(cost.clone());
            let solver = lsap::solve(n, n, &finite, false).expect("an assignment").1;
            let at = |i: usize, j: usize| finite[i * n + j];
            match row_minima(n, at, at) {
                Some(cols) => {
                    taken += 1;
                    assert_eq!(cols, solver, "case {case}: the row minima and the solver differ");
                }
                None => left += 1,
            }
            let cols = assignment(n, cost);
            assert_eq!(total(n, &finite, &cols), total(n, &finite, &solver), "case {case}");
        }
        // Both branches were exercised (else the test checks nothing of the fast path).
        assert!(taken > 200 && left > 100, "{taken} taken, {left} left to the solver");
    }

    /// `nearest_assignment` is the assignment of the whole matrix of `magnitude(aᵢ − bⱼ) /
    /// scaleᵢ`, on roots a small move from a permutation of each other, with roots
    /// repeated (ties), near the ends of `f64`'s range (squares that overflow or
    /// underflow), and non-finite.
    #[test]
    fn nearest_assignment_is_that_of_the_distances() {
        let mut rnd = uniform(0x9e3779b97f4a7c15);
        for case in 0..400 {
            let n = 1 + case % 30;
            let size = [1.0, 1e160, 1e-160, 1e-300, 1.0][case % 5];
            let b: Vec<c64> = (0..n).map(|_| c64::new(rnd(), rnd() * 10.0) * size).collect();
            let mut a: Vec<c64> =
                (0..n).map(|i| b[(i * 7 + case) % n] + c64::new(rnd(), rnd()) * 1e-3 * size).collect();
            let mut b = b;
            if case % 7 == 3 && n > 2 {
                b[1] = b[0];
            }
            if case % 11 == 5 {
                a[n / 2] = c64::new(f64::NAN, 0.0);
            }
            let scale = |i: usize| 0.5 + (i % 3) as f64;
            let cost: Vec<f64> = (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| magnitude(a[i] - b[j]) / scale(i))
                .collect();
            let solver = lsap::solve(n, n, &finite_costs(cost.clone()), false).expect("an assignment").1;
            let cols = nearest_assignment(&a, &b, scale);
            let finite = finite_costs(cost);
            assert_eq!(total(n, &finite, &cols), total(n, &finite, &solver), "case {case}");
            if row_minima(n, |i, j| finite[i * n + j], |i, j| finite[i * n + j]).is_some() {
                assert_eq!(cols, solver, "case {case}");
            }
        }
    }

    /// `magnitude` is `hypot` to 1 ulp of the result where the squares are in range (the
    /// square root of a correctly rounded sum of two correctly rounded squares: within
    /// 1.5 ulp, so 2 ulp of slack), and `hypot` itself where they are not.
    #[test]
    fn magnitude_is_hypot() {
        let mut rnd = uniform(0x9e3779b97f4a7c15);
        for e in -140..140 {
            for _ in 0..20 {
                let z = c64::new(rnd() * 10f64.powi(e), rnd() * 10f64.powi(e + (rnd() * 6.0) as i32));
                let (m, h) = (magnitude(z), z.norm());
                assert!((m - h).abs() <= 2.0 * f64::EPSILON * h, "{z}: {m} vs {h}");
            }
        }
        for z in [c64::new(1e200, 3e199), c64::new(1e-200, -2e-201), c64::new(0.0, 0.0), c64::new(f64::MAX, 1.0)] {
            assert_eq!(magnitude(z), z.norm(), "{z}");
        }
    }

    /// `ξ̈ + (0.1 − q) ξ̇ + ξ = 0`: `Re λ = −(0.1 − q)/2`, flutter exactly at `q = 0.1`
    /// with `ω = √(1 − (0.1 − q)²/4) = 1`.
    struct Negative;

    impl SystemFamily for Negative {
        type Error = StateSpaceError;
        fn system(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
            let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
                (0, 1) => 1.0,
                (1, 0) => -1.0,
                (1, 1) => -(0.1 - flight.q),
                _ => 0.0,
            });
            Ok(StateSpace {
                Z: Mat::identity(2, 2),
                A: a,
                B: Mat::zeros(2, 0),
                Bw: Mat::zeros(2, 0),
                C: Mat::zeros(0, 2),
                D: Mat::zeros(0, 0),
                Dw: Mat::zeros(0, 0),
                partition: Partition::standard(&[(0, "m".to_string())], 0, 0, 0),
                inputs: vec![],
                gust_inputs: vec![],
                gust_form: Default::default(),
                outputs: vec![],
                flight,
                loop_: Loop::Open,
            })
        }
        fn semichord(&self) -> f64 {
            1.0
        }
        fn k_max(&self) -> f64 {
            1e9
        }
    }

    fn root_at(q: f64) -> (f64, FlightCondition, Vec<c64>) {
        let f = FlightCondition::new(q, 1.0).unwrap();
        let sys = Negative.system(f).unwrap();
        let mut v = eigen(&state_matrix(&sys.Z, &sys.A), Vectors::None).unwrap().values;
        v.sort_by(|a, b| b.im.total_cmp(&a.im));
        (q, f, v)
    }

    /// Both refinements — the bordered Newton and its Brent fallback — find the exact
    /// crossing `q = 0.1` (to 1e-12: the tolerance is 1e-13, the root's sensitivity 1/2).
    #[test]
    fn newton_and_the_brent_fallback_find_the_exact_crossing() {
        let settings = LocusSettings::default();
        let sweep = Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max: 0.3 };
        let (left, right) = (root_at(0.02), root_at(0.25));
        let mut tracker =
            Tracker { family: &Negative, settings: &settings, omega_ref: 0.01, eigen_solves: 0, forced: Vec::new() };
        let (p, lambda, converged) = refine(&mut tracker, &sweep, &left, &right, 0, &settings).unwrap();
        assert!(
            converged && (p - 0.1).abs() < 1e-12 && lambda.re.abs() < 1e-12 && (lambda.im - 1.0).abs() < 1e-12,
            "Newton: {p} {lambda}"
        );
        let pick = |values: &[c64], pred: c64| {
            (0..values.len())
                .filter(|&j| values[j].im > 0.0)
                .min_by(|&x, &y| (values[x] - pred).norm().total_cmp(&(values[y] - pred).norm()))
                .unwrap()
        };
        let (p, lambda, converged) = fallback(&mut tracker, &sweep, &left, &right, 0, &settings, &pick).unwrap();
        assert!(converged && (p - 0.1).abs() < 1e-12 && lambda.re.abs() < 1e-12, "Brent: {p} {lambda}");
    }
}
