//! The p-k check of one state-space crossing: the p-k method ([`crate::pk`]) solved on the
//! *tabulated* `Q(ik)` near a flutter or divergence point of the state-space search, so
//! that the user sees whether the rational approximation is adequate where it matters.
//!
//! # Method
//!
//! The swept parameter `s` is the sweep's (`V` at the sweep's density, or `q` at its
//! speed: the same flight-condition rule as [`crate::pk::pk_flutter`]), and `s₀` the
//! crossing's value of it. No sweep from `q = 0` is made:
//!
//! 1. At `s₀` one p-k root is converged ([`crate::pk`]'s `k` iteration, unchanged) on the
//!    branch that matches the crossing: the root of `A(k)` nearest the prediction `p = iω₀`
//!    (flutter; `Re p = 0` at a state-space crossing, so this is the root nearest `ω₀` in
//!    frequency among the lightly damped ones) or `p = 0` (divergence: the real root
//!    nearest zero, `k = 0`, consistent at once).
//! 2. The root is followed outward from `s₀` in steps of [`PkCheckSettings::step`]
//!    (relative to `s₀`), each step predicted linearly from the two before and assigned by
//!    the p-k cost (distance to the prediction and `1 − MAC`), first on the side where the
//!    crossing should lie (where `Re p` has the other sign, given the crossing's
//!    direction), then on the other, until `Re p` changes sign or the offset reaches
//!    [`PkCheckSettings::max_offset`]. A state-space point within a step of the p-k one
//!    costs two or three solves here.
//! 3. The sign change is refined by Brent's method (module `root1d`) on `Re p(s)`, each
//!    trial re-converging `k` from the interpolated prediction, to
//!    [`PkSettings::refine_tolerance`], as `pk_flutter` refines its crossings; so a check
//!    finds `pk_flutter`'s point to the tolerances of the two iterations.
//!
//! The differences are `100 (x_pk − x_ss) / x_ss` for `q`, `V` and `ω` (the p-k value
//! relative to the state-space one; `0` for the frequency of a divergence, where both are
//! zero), the state-space `q` and `V` being the sweep's flight condition at `s₀`. For a speed sweep the density is the sweep's, so the `q` difference is about
//! twice the `V` one; for a `q` sweep the speed is fixed and the `V` difference is zero.
//!
//! **Rigid-body modes.** Where modes that the aerodynamics do not stiffen (a free roll:
//! zero columns of `K` and `Re Q(0)`) keep a p-k root at `p = 0` at every flight
//! condition, the root nearest zero does not move and step 1 would "find" any divergence.
//! A divergence is then where one more root reaches `p = 0`: the sign change of `det` of
//! `K − q Re Q(0)` with those columns replaced by their damping `B − q (b/V) (Im Q/k)(0)`
//! (the p-k equations' columns divided by `p`), looked for outward from `s₀` in the same
//! steps and refined by Brent's method ([`CheckNote::ZeroRootCriterion`], status
//! `converged`).
//!
//! A check that finds no sign change within the offset, whose `k` iteration does not
//! converge at the crossing, or whose refinement fails has no point and the status
//! [`Status::NotConverged`], with the reason in [`PkCheck::note`]. A crossing whose root
//! asks for a `k` above the table (solved, as `pk_flutter` does, with `Q` at the top of the
//! table) or whose root is of the other kind (a real root at a flutter point, an
//! oscillatory one at a divergence point) has its point, [`Status::Flagged`] and the note.
//!
//! ```
//! use asero_flutter::{Crossing, CrossingKind, Direction, PkCheckSettings, Sweep, pk_check};
//! let model = asero_aero::Samples::typical_section_2dof();
//! let sweep = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 };
//! // A state-space flutter onset near V = 2.18, ω = 0.649 (b = 1, ρ = 1).
//! let crossing = Crossing {
//!     q: 0.5 * 2.18 * 2.18, velocity: 2.18, omega: 0.649,
//!     kind: CrossingKind::Flutter, direction: Direction::Destabilizing,
//! };
//! let check = pk_check(&model, sweep, crossing, &PkCheckSettings::default())?;
//! let p = check.point.expect("a p-k crossing near the state-space one");
//! assert!((p.velocity - 2.184).abs() < 0.01 && p.velocity_diff_pct.abs() < 0.5);
//! # Ok::<(), asero_flutter::pk::FlutterError>(())
//! ```

use crate::error::{FlutterError, check_positive};
use crate::pk::{PkExtra, PkSettings, PkSystem, PointStatus, RootKind, kind_of};
use crate::root1d::{MAX_BRENT, brent};
use crate::sweep::Sweep;
use crate::tracking::{Pred, Root};
use crate::types::{Direction, DivergencePoint, FlutterPoint};
use asero_model::field::{self, FieldError};
use asero_model::{Model, Status};
use asero_statespace::FlightCondition;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Whether a crossing is a flutter or a divergence point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CrossingKind {
    /// An oscillatory root crossing `Re p = 0` at `ω > 0`.
    Flutter,
    /// A real root crossing zero (`ω = 0`).
    Divergence,
}

/// A crossing of the state-space search to be checked (build it from a
/// [`FlutterPoint`] or a [`DivergencePoint`] with `From`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crossing {
    /// Dynamic pressure: the parameter of a `q` sweep (not read for a speed sweep, whose
    /// `q` is `½ ρ V²` at the sweep's density).
    pub q: f64,
    /// True air speed: the parameter of a speed sweep (not read for a `q` sweep, whose
    /// speed is the sweep's).
    pub velocity: f64,
    /// Frequency, rad/s (ignored for divergence, taken as 0).
    pub omega: f64,
    /// Flutter or divergence.
    pub kind: CrossingKind,
    /// Onset or end: which side of the crossing is unstable, so which side the p-k
    /// crossing is looked for first.
    pub direction: Direction,
}

impl From<&FlutterPoint> for Crossing {
    fn from(f: &FlutterPoint) -> Crossing {
        Crossing { q: f.q, velocity: f.velocity, omega: f.omega, kind: CrossingKind::Flutter, direction: f.direction }
    }
}

impl From<&DivergencePoint> for Crossing {
    fn from(d: &DivergencePoint) -> Crossing {
        Crossing { q: d.q, velocity: d.velocity, omega: 0.0, kind: CrossingKind::Divergence, direction: d.direction }
    }
}

/// Settings of [`pk_check`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkCheckSettings {
    /// The p-k iteration: [`PkSettings::interpolation`], `k_tolerance`, `max_iterations`,
    /// `refine_tolerance` and `tracking.mac_weight` are used (the sweep's `steps`,
    /// `lead_in_steps` and the step-halving rules are not: there is no sweep). Default
    /// [`PkSettings::default`], so that a check and a `pk_flutter` sweep solve alike.
    pub pk: PkSettings,
    /// Step of the outward search, relative to the crossing's parameter. Default 0.01:
    /// a rational approximation worth using puts the state-space point within a few
    /// per cent of the p-k one, and a step that short keeps the root's prediction good.
    pub step: f64,
    /// Largest relative offset searched on each side. Default 0.2: beyond it the two
    /// crossings are hardly "the same point", and the search (at most
    /// `2 max_offset / step` solves, 40 by default) stays cheap against a sweep.
    pub max_offset: f64,
}

impl Default for PkCheckSettings {
    fn default() -> Self {
        PkCheckSettings { pk: PkSettings::default(), step: 0.01, max_offset: 0.2 }
    }
}

impl PkCheckSettings {
    fn check(&self) -> Result<(), FlutterError> {
        self.pk.check()?;
        check_positive("settings.step", self.step)?;
        check_positive("settings.max_offset", self.max_offset)?;
        if self.max_offset >= 1.0 {
            return Err(FieldError::OutOfRange {
                field: "settings.max_offset".into(),
                value: self.max_offset,
                reason: "must be below 1 (the parameter stays positive)".into(),
            }
            .into());
        }
        if self.step > self.max_offset {
            return Err(FieldError::OutOfRange {
                field: "settings.step".into(),
                value: self.step,
                reason: format!("must not exceed settings.max_offset = {}", self.max_offset).into(),
            }
            .into());
        }
        Ok(())
    }
}

/// Why a check has no point, or a flagged one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckNote {
    /// The p-k root at the crossing asks for a `k` above the largest tabulated one: it was
    /// solved with `Q` at the top of the table, the tables do not cover the crossing.
    BeyondTable {
        /// The reduced frequency `ω b / V` the root asks for.
        k_wanted: f64,
    },
    /// The p-k root at the crossing is of the other kind: real at a flutter point, or
    /// oscillatory at a divergence point.
    OtherKind {
        /// The kind of the p-k root.
        kind: RootKind,
    },
    /// The p-k damping of the matched branch does not change sign between `min` and `max`
    /// of the swept parameter (`s₀ (1 ± max_offset)`, or where the search stopped).
    NoCrossing {
        /// The smallest parameter value searched.
        min: f64,
        /// The largest.
        max: f64,
    },
    /// The `k` iteration reached its limit at the crossing.
    NotConverged,
    /// Brent's method met a non-finite damping or did not reach its tolerance.
    RefinementFailed,
    /// The crossing is at zero dynamic pressure (the start of a sweep from `q = 0`, where
    /// the system is already unstable or restabilizes): there is no aerodynamics to check.
    ZeroPressure,
    /// Divergence: the p-k root nearest zero is zero (to round-off) at the crossing and at
    /// `s₀ (1 − max_offset)` alike, and no rigid-body column explains it
    /// (`PkSystem::persistent_zero_columns` is empty), so the check cannot tell the crossing
    /// from it. (The fighter wing's check once "passed" its state-space divergence at
    /// +0.000 % on the roll's `p = 0`, 10 % from the p-k method's own divergence.)
    PersistentZeroRoot,
    /// Divergence with rigid-body modes the aerodynamics do not stiffen (a free roll: the
    /// p-k equations have a root at `p = 0` at every `q`): the point is where one more root
    /// reaches `p = 0`, the sign change of `det` of `K − q Re Q(0)` with those modes'
    /// columns replaced by their damping `B − q (b/V) (Im Q / k)(0)` (the p-k equations'
    /// columns divided by `p`), refined by Brent's method; status `converged`.
    ZeroRootCriterion,
    /// The p-k crossing found is of the other direction: an onset where the state space
    /// has an end, or the reverse (status `flagged`): the two methods disagree on which
    /// side is unstable there.
    OtherDirection,
}

/// The p-k crossing found, and its differences from the state-space one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkCheckPoint {
    /// Dynamic pressure.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
    /// Density.
    pub density: f64,
    /// Frequency `|Im p|`, rad/s (0 for a real root).
    pub omega: f64,
    /// The reduced frequency `ω b / V` of the root (above the table when flagged so).
    pub k: f64,
    /// `100 (q_pk − q_ss) / q_ss`.
    pub q_diff_pct: f64,
    /// `100 (V_pk − V_ss) / V_ss` (zero for a `q` sweep: the speed is fixed).
    pub velocity_diff_pct: f64,
    /// `100 (ω_pk − ω_ss) / ω_ss`; 0 when both are zero (divergence).
    pub omega_diff_pct: f64,
}

/// Counters of a check (pinned by tests, so that an algorithm change shows up).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PkCheckDiagnostics {
    /// Parameter values at which the branch's root was converged (start, search,
    /// refinement and the final point).
    pub solves: usize,
    /// Eigenvalue problems solved (every `k` iteration, and the in-vacuo roots).
    pub eigen_solves: usize,
}

/// The result of [`pk_check`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PkCheck {
    /// The p-k crossing (`None` when none was found: see `note`).
    pub point: Option<PkCheckPoint>,
    /// [`Status::Converged`]: a point, no note; [`Status::Flagged`]: a point with a note
    /// ([`CheckNote::BeyondTable`], [`CheckNote::OtherKind`]); [`Status::NotConverged`]:
    /// no point ([`CheckNote::NoCrossing`], [`CheckNote::NotConverged`],
    /// [`CheckNote::RefinementFailed`], [`CheckNote::ZeroPressure`],
    /// [`CheckNote::PersistentZeroRoot`]). A divergence of a model with rigid-body modes
    /// the aerodynamics do not stiffen is `converged` with [`CheckNote::ZeroRootCriterion`].
    pub status: Status,
    /// Why the status is not `converged`; with a `converged` point, how it was found
    /// ([`CheckNote::ZeroRootCriterion`] only).
    pub note: Option<CheckNote>,
    /// The counters.
    pub diagnostics: PkCheckDiagnostics,
}

/// `100 (x − reference) / reference`, 0 when both are zero.
fn diff_pct(x: f64, reference: f64) -> f64 {
    if x == reference { 0.0 } else { 100.0 * (x - reference) / reference }
}

impl Crossing {
    /// The crossing's value of the sweep's parameter, and its frequency (0 for
    /// divergence), checked.
    fn parameter(&self, sweep: &Sweep) -> Result<(f64, f64), FlutterError> {
        let s = match sweep {
            Sweep::Velocity { .. } => field::check_positive("crossing.velocity", self.velocity)?,
            Sweep::DynamicPressure { .. } => field::check_positive("crossing.q", self.q)?,
        };
        let omega = match self.kind {
            CrossingKind::Flutter => field::check_positive("crossing.omega", self.omega)?,
            CrossingKind::Divergence => 0.0,
        };
        Ok((s, omega))
    }
}

/// One root of the followed branch at one parameter value.
type Solved = (f64, Root<PkExtra>);

/// Linear prediction at `s` from the last two solved values (the last alone at first).
fn predict(path: &[Solved], s: f64) -> Pred {
    let (s1, r1) = &path[path.len() - 1];
    let value = match path.len() {
        1 => r1.value,
        n => {
            let (s0, r0) = &path[n - 2];
            r1.value + (r1.value - r0.value) * ((s - s1) / (s1 - s0))
        }
    };
    Pred { value, vector: r1.vector.clone(), movement: None, last_regime: 0 }
}

/// Whether `Re p` changes sign from `a` to `b` (or reaches zero at `b`).
fn changes_sign(a: f64, b: f64) -> bool {
    (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0)
}

/// The p-k check of one state-space crossing: the p-k crossing near it on the tabulated
/// `Q(ik)` (module doc: start at the crossing, search outward, Brent), and the differences.
///
/// `sweep` gives the flight-condition rule (its density or its speed) and the parameter;
/// its range is checked but does not bound the search (a p-k crossing just outside the
/// range is still found).
///
/// # Errors
/// [`FlutterError`] naming the field: a sweep that breaks its rules, a crossing with a
/// non-positive or non-finite speed, `q` (for a `q` sweep) or flutter frequency, settings
/// out of range, or a model that fails validation. Finding no p-k crossing is a status.
pub fn pk_check(
    model: &Model,
    sweep: Sweep,
    crossing: Crossing,
    settings: &PkCheckSettings,
) -> Result<PkCheck, FlutterError> {
    let (s_min, s_max) = sweep.range()?;
    if crossing.q == 0.0 {
        return Ok(PkCheck {
            point: None,
            status: Status::NotConverged,
            note: Some(CheckNote::ZeroPressure),
            diagnostics: PkCheckDiagnostics::default(),
        });
    }
    let (s0, omega0) = crossing.parameter(&sweep)?;
    settings.check()?;
    model.validate()?;
    let mut sys = PkSystem::new(model, settings.pk.interpolation);
    // The walk stays within s₀ (1 ± max_offset).
    let (walk_lo, walk_hi) = (s0 * (1.0 - settings.max_offset).max(0.0), s0 * (1.0 + settings.max_offset));
    let (v_lo, _) = sweep.velocity_range(walk_lo.min(s_min), walk_hi.max(s_max));
    sys.check_magnitude(sweep.condition(walk_hi.max(s_max)).q, v_lo.max(f64::MIN_POSITIVE))?;
    let mut eigen_solves = 0usize;
    // The in-vacuo roots set the floor of the assignment cost (their size), as in a sweep.
    sys.in_vacuo(sweep.condition(s0).velocity, &mut eigen_solves);
    let sys = &sys;
    let mut solves = 0usize;
    let mut solve = |s: f64, pred: &Pred, eigen_solves: &mut usize| {
        solves += 1;
        sys.converge(sweep.condition(s), 0, std::slice::from_ref(pred), &settings.pk, eigen_solves)
    };
    let target = Pred { value: Complex64::new(0.0, omega0), vector: Vec::new(), movement: None, last_regime: 0 };
    let start: Solved = (s0, solve(s0, &target, &mut eigen_solves));
    if crossing.kind == CrossingKind::Divergence {
        // A root at p = 0 whatever the flight condition (a rigid-body mode the
        // aerodynamics do not stiffen) is no divergence, and would "pass" any.
        // Round-off: `|p|` within 1e-9 of the in-vacuo roots' scale (`floor`).
        let zero = |p: Complex64| p.norm() <= 1e-9 * sys.floor;
        let away = s0 * (1.0 - settings.max_offset).max(0.5);
        if zero(start.1.value) && zero(solve(away, &target, &mut eigen_solves).value) {
            let columns = sys.persistent_zero_columns();
            let diagnostics = PkCheckDiagnostics { eigen_solves, solves: 2 };
            if columns.is_empty() {
                let note = Some(CheckNote::PersistentZeroRoot);
                return Ok(PkCheck { point: None, status: Status::NotConverged, note, diagnostics });
            }
            return Ok(zero_root_check(sys, &sweep, s0, settings, columns, diagnostics));
        }
    }
    // The unstable side is above s₀ for an onset: if Re p(s₀) > 0 the p-k onset lies below.
    let rising = crossing.direction == Direction::Destabilizing;
    let first = if (start.1.value.re > 0.0) == rising { -1.0 } else { 1.0 };
    // Steps per side (the last one clamped to `max_offset`; the slack keeps 0.2 / 0.01 at 20).
    let n = (settings.max_offset / settings.step - 1e-9).ceil() as usize;
    let (mut lo, mut hi) = (s0, s0);
    let mut bracket: Option<(Solved, Solved)> = None;
    if start.1.value.re == 0.0 {
        bracket = Some((start.clone(), start.clone()));
    }
    'sides: for side in [first, -first] {
        if bracket.is_some() {
            break;
        }
        let mut path = vec![start.clone()];
        for j in 1..=n {
            let s = s0 * (1.0 + side * (j as f64 * settings.step).min(settings.max_offset));
            let root = solve(s, &predict(&path, s), &mut eigen_solves);
            (lo, hi) = (lo.min(s), hi.max(s));
            let last = &path[path.len() - 1];
            if changes_sign(last.1.value.re, root.value.re) {
                bracket = Some((last.clone(), (s, root)));
                continue 'sides;
            }
            path.push((s, root));
        }
    }
    let Some((a, z)) = bracket else {
        let note = Some(CheckNote::NoCrossing { min: lo, max: hi });
        let diagnostics = PkCheckDiagnostics { solves, eigen_solves };
        return Ok(PkCheck { point: None, status: Status::NotConverged, note, diagnostics });
    };
    let between = |s: f64| {
        let t = if z.0 == a.0 { 0.0 } else { (s - a.0) / (z.0 - a.0) };
        let vector = if t < 0.5 { a.1.vector.clone() } else { z.1.vector.clone() };
        Pred { value: a.1.value + (z.1.value - a.1.value) * t, vector, movement: None, last_regime: 0 }
    };
    let s_star = if z.1.value.re == 0.0 {
        Some(z.0)
    } else {
        let mut f = |s: f64| solve(s, &between(s), &mut eigen_solves).value.re;
        brent(&mut f, a.0, z.0, a.1.value.re, z.1.value.re, settings.pk.refine_tolerance, MAX_BRENT)
            .filter(|r| r.converged)
            .map(|r| r.x)
    };
    // The p-k crossing's own direction: unstable on the side of larger `s`, an onset.
    let (below, above) = if a.0 <= z.0 { (&a.1, &z.1) } else { (&z.1, &a.1) };
    let onset = above.value.re > below.value.re;
    let (point, status, note) = match s_star {
        None => (None, Status::NotConverged, Some(CheckNote::RefinementFailed)),
        Some(s) => {
            let root = solve(s, &between(s), &mut eigen_solves);
            let reference = (sweep.condition(s0), omega0);
            match judge(&root, sweep.condition(s), reference, crossing.kind, model.semichord) {
                (point, Status::Converged, None) if onset != rising && a.0 != z.0 => {
                    (point, Status::Flagged, Some(CheckNote::OtherDirection))
                }
                judged => judged,
            }
        }
    };
    Ok(PkCheck { point, status, note, diagnostics: PkCheckDiagnostics { solves, eigen_solves } })
}

/// The check of a divergence where rigid-body columns (`zero`) put a p-k root at `p = 0`
/// at every flight condition: the sign change of [`PkSystem::zero_root_determinant`]
/// (the p-k equations' condition for one more root there) looked for outward from `s₀` in
/// the walk's steps and within its offset, then refined by Brent's method to
/// `refine_tolerance`. A converged point carries [`CheckNote::ZeroRootCriterion`].
fn zero_root_check(
    sys: &PkSystem<'_>,
    sweep: &Sweep,
    s0: f64,
    settings: &PkCheckSettings,
    zero: &[usize],
    diagnostics: PkCheckDiagnostics,
) -> PkCheck {
    let f = |s: f64| sys.zero_root_determinant(sweep.condition(s), zero);
    let n = (settings.max_offset / settings.step - 1e-9).ceil() as usize;
    let f0 = f(s0);
    let (mut lo, mut hi) = (s0, s0);
    let mut bracket = (f0 == 0.0).then_some((s0, f0, s0, f0));
    // The last point of each side, below and above s₀: (s, f(s)).
    let mut last = [(s0, f0); 2];
    'outward: for j in 1..=n {
        if bracket.is_some() {
            break;
        }
        let offset = (j as f64 * settings.step).min(settings.max_offset);
        for (end, side) in last.iter_mut().zip([-1.0, 1.0]) {
            let (a, fa) = *end;
            let b = s0 * (1.0 + side * offset);
            let fb = f(b);
            (lo, hi) = (lo.min(b), hi.max(b));
            if fa == 0.0 || fa.signum() != fb.signum() {
                bracket = Some((a, fa, b, fb));
                continue 'outward;
            }
            *end = (b, fb);
        }
    }
    let point = bracket.and_then(|(a, fa, b, fb)| {
        if fa == 0.0 {
            return Some(a);
        }
        brent(f, a, b, fa, fb, settings.pk.refine_tolerance, MAX_BRENT).filter(|r| r.converged).map(|r| r.x)
    });
    let (point, status, note) = match (bracket, point) {
        (None, _) => (None, Status::NotConverged, CheckNote::NoCrossing { min: lo, max: hi }),
        (Some(_), None) => (None, Status::NotConverged, CheckNote::RefinementFailed),
        (Some(_), Some(s)) => {
            let (c, c0) = (sweep.condition(s), sweep.condition(s0));
            let point = PkCheckPoint {
                q: c.q,
                velocity: c.velocity,
                density: c.density,
                omega: 0.0,
                k: 0.0,
                q_diff_pct: diff_pct(c.q, c0.q),
                velocity_diff_pct: diff_pct(c.velocity, c0.velocity),
                omega_diff_pct: 0.0,
            };
            (Some(point), Status::Converged, CheckNote::ZeroRootCriterion)
        }
    };
    PkCheck { point, status, note: Some(note), diagnostics }
}

/// The check's verdict on the p-k root at the refined crossing.
fn judge(
    root: &Root<PkExtra>,
    c: FlightCondition,
    (c0, omega0): (FlightCondition, f64),
    kind_wanted: CrossingKind,
    semichord: f64,
) -> (Option<PkCheckPoint>, Status, Option<CheckNote>) {
    let kind = kind_of(root.value);
    let omega = if kind == RootKind::Real { 0.0 } else { root.value.im.abs() };
    let point = PkCheckPoint {
        q: c.q,
        velocity: c.velocity,
        density: c.density,
        omega,
        k: omega * semichord / c.velocity,
        q_diff_pct: diff_pct(c.q, c0.q),
        velocity_diff_pct: diff_pct(c.velocity, c0.velocity),
        omega_diff_pct: diff_pct(omega, omega0),
    };
    let expected = match kind_wanted {
        CrossingKind::Flutter => RootKind::Oscillatory,
        CrossingKind::Divergence => RootKind::Real,
    };
    match root.extra.status {
        PointStatus::NotConverged { .. } => (None, Status::NotConverged, Some(CheckNote::NotConverged)),
        PointStatus::BeyondTable { k_wanted } => {
            (Some(PkCheckPoint { k: k_wanted, ..point }), Status::Flagged, Some(CheckNote::BeyondTable { k_wanted }))
        }
        PointStatus::Converged if kind != expected => {
            (Some(point), Status::Flagged, Some(CheckNote::OtherKind { kind }))
        }
        PointStatus::Converged => (Some(point), Status::Converged, None),
    }
}
