//! The p-k check of state-space crossings (`asero flutter`, `asero study`): the p-k method
//! on the tabulated `Q(ik)` near each flutter and divergence point
//! (`asero_flutter::pk_check`), its report entry ([`PkCheckReport`], the `pk_check` of
//! docs/flutter-format.md and docs/study-format.md), its text line, and the warning when the
//! two methods differ by more than [`WARN_PCT`] with the likely cause.

use crate::numbers::{sig, sig_digits};
use asero_flutter::pk::{PkSettings, RootKind, pk_flutter};
use asero_flutter::{CheckNote, Crossing, CrossingKind, Direction, PkCheck, PkCheckSettings, Status, Sweep, pk_check};
use asero_model::Model;
use serde::Serialize;

/// Differences above this (per cent, in the swept parameter or in the frequency) are
/// warned about: the rational approximation is then the largest error of the state-space
/// flutter point (the p-k iterations agree to `1e-9`; a fit worth using moves the point
/// by a few tenths of a per cent, as the default 4-lag fit of the 2-DOF sample does).
pub const WARN_PCT: f64 = 0.5;

/// The p-k check of one crossing in a report: the p-k point (`null`s when none was found)
/// and its differences from the state-space point, `100 (pk − ss) / ss`.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PkCheckReport {
    /// Dynamic pressure of the p-k crossing.
    pub q: Option<f64>,
    /// True air speed.
    pub velocity: Option<f64>,
    /// Frequency, rad/s (0 for divergence).
    pub omega: Option<f64>,
    /// Reduced frequency `ω b / V` of the p-k root.
    pub k: Option<f64>,
    /// `q` difference, %.
    pub q_diff_pct: Option<f64>,
    /// `V` difference, % (0 for a `q` sweep: the speed is fixed).
    pub velocity_diff_pct: Option<f64>,
    /// `ω` difference, % (0 for divergence).
    pub omega_diff_pct: Option<f64>,
    /// `converged`, `flagged` (a point, with a note) or `not_converged` (no point).
    pub status: Status,
    /// Why the status is not `converged` (`null` when it is; `zero_root_criterion` says
    /// how a converged divergence beside rigid-body roots was found).
    pub note: Option<CheckNote>,
    /// Why the check could not be done at all (the p-k solve's error; `null` when it was
    /// done). The state-space point stands; the text and a warning say the check is missing.
    pub error: Option<String>,
    /// Whether the sweep is in speed (else in `q`): which difference is the parameter's.
    #[serde(skip)]
    speed_sweep: bool,
    /// The state-space crossing's reduced frequency `ω b / V` (warnings only).
    #[serde(skip)]
    state_space_k: f64,
}

impl PkCheckReport {
    fn of(c: &PkCheck, sweep: &Sweep, state_space_k: f64) -> PkCheckReport {
        let p = c.point;
        let speed_sweep = matches!(sweep, Sweep::Velocity { .. });
        PkCheckReport {
            q: p.map(|p| p.q),
            velocity: p.map(|p| p.velocity),
            omega: p.map(|p| p.omega),
            k: p.map(|p| p.k),
            q_diff_pct: p.map(|p| p.q_diff_pct),
            velocity_diff_pct: p.map(|p| p.velocity_diff_pct),
            omega_diff_pct: p.map(|p| p.omega_diff_pct),
            status: c.status,
            note: c.note,
            error: None,
            speed_sweep,
            state_space_k,
        }
    }

    /// The entry of a check that could not be done (`error`: why).
    fn failed(error: String, sweep: &Sweep, state_space_k: f64) -> PkCheckReport {
        PkCheckReport {
            q: None,
            velocity: None,
            omega: None,
            k: None,
            q_diff_pct: None,
            velocity_diff_pct: None,
            omega_diff_pct: None,
            status: Status::NotConverged,
            note: None,
            error: Some(error),
            speed_sweep: matches!(sweep, Sweep::Velocity { .. }),
            state_space_k,
        }
    }

    /// The larger difference of the swept parameter (`V` for a speed sweep, `q` for a `q`
    /// sweep) and the frequency, in absolute value.
    fn largest_diff(&self) -> Option<f64> {
        let parameter = if self.speed_sweep { self.velocity_diff_pct } else { self.q_diff_pct };
        Some(parameter?.abs().max(self.omega_diff_pct?.abs()))
    }

    /// The printed line (without the point's name); `speed_unit` and `pressure_unit` are
    /// printed after the speed and the pressure as given (with their leading space, or empty
    /// where the surrounding text names the units once).
    pub fn text(&self, speed_unit: &str, pressure_unit: &str) -> String {
        let tail = || {
            format!("{}{}", self.status, self.note.map(|n| format!(" ({})", self.note_text(&n))).unwrap_or_default())
        };
        match (self.q, self.velocity, self.omega, self.k) {
            // A real root (divergence): no frequency to compare.
            (Some(q), Some(v), Some(0.0), Some(_)) => format!(
                "q = {}{pressure_unit} ({:+.3} %), V = {}{speed_unit} ({:+.3} %), a real root: {}",
                sig(q),
                self.q_diff_pct.unwrap_or(0.0),
                sig(v),
                self.velocity_diff_pct.unwrap_or(0.0),
                tail()
            ),
            (Some(q), Some(v), Some(w), Some(k)) => format!(
                "q = {}{pressure_unit} ({:+.3} %), V = {}{speed_unit} ({:+.3} %), omega = {} rad/s = {} Hz ({:+.3} %), \
                 k = {}: {}",
                sig(q),
                self.q_diff_pct.unwrap_or(0.0),
                sig(v),
                self.velocity_diff_pct.unwrap_or(0.0),
                sig(w),
                sig(w / std::f64::consts::TAU),
                self.omega_diff_pct.unwrap_or(0.0),
                sig(k),
                tail()
            ),
            _ => match &self.error {
                Some(e) => format!("not done: {e}"),
                None => format!(
                    "no p-k point: {} ({})",
                    self.status,
                    self.note.map(|n| self.note_text(&n)).unwrap_or_else(|| "no reason given".into())
                ),
            },
        }
    }

    /// The warning about this check of `what` (e.g. `flutter onset of branch alpha`), if it
    /// needs one: a difference above [`WARN_PCT`], a flagged point or no p-k point, with
    /// the likely cause: a p-k crossing beyond the tabulated `k_max`, a state-space crossing
    /// beyond it (the fit extrapolates there), or else too few lags for a fit of
    /// `aero_states` lag states.
    ///
    /// `k_range`: the lowest nonzero and the largest tabulated `k`.
    pub fn warning(&self, what: &str, k_range: (f64, f64), aero_states: usize) -> Option<String> {
        let k_max = k_range.1;
        if let Some(e) = &self.error {
            return Some(format!(
                "warning: p-k check of the {what}: not done: {e}; the state-space point stands unchecked"
            ));
        }
        // `zero_root_criterion` says how a converged point was found, not a problem: its
        // difference counts as any point's.
        let problem_note = self.note.filter(|n| *n != CheckNote::ZeroRootCriterion);
        let problem = match (problem_note, self.largest_diff()) {
            (Some(n), _) => self.note_text(&n),
            (None, Some(d)) if d > WARN_PCT => {
                format!("it differs from the state space by {} % (more than {WARN_PCT} %)", sig_digits(d, 4))
            }
            _ => return None,
        };
        let cause = match self.note {
            Some(CheckNote::BeyondTable { k_wanted }) => {
                format!(
                    "the p-k crossing's k = {} lies beyond the tabulated k_max = {}: the tables do not cover it",
                    sig(k_wanted),
                    sig(k_max)
                )
            }
            Some(
                CheckNote::NotConverged
                | CheckNote::RefinementFailed
                | CheckNote::OtherKind { .. }
                | CheckNote::ZeroPressure
                | CheckNote::PersistentZeroRoot
                | CheckNote::OtherDirection,
            ) => {
                return Some(format!("warning: p-k check of the {what}: {problem}"));
            }
            Some(CheckNote::ZeroRootCriterion) => "the fit's damping of the rigid-body columns as k -> 0, which sets \
                 this divergence: the default constraints match Im Q there at the lowest tabulated k, others (or a \
                 --fit file fitted with others) leave it to the least squares (docs/fit-format.md)"
                .to_string(),
            _ => likely_cause("state-space crossing's", self.state_space_k, k_range, aero_states),
        };
        Some(format!("warning: p-k check of the {what}: {problem}; likely cause: {cause}"))
    }

    /// A note in words.
    fn note_text(&self, n: &CheckNote) -> String {
        match *n {
            CheckNote::BeyondTable { k_wanted } => {
                format!("the p-k root asks for k = {}, beyond the table", sig(k_wanted))
            }
            CheckNote::OtherKind { kind: RootKind::Real } => "the p-k root at the crossing is real".into(),
            CheckNote::OtherKind { kind: RootKind::Oscillatory } => {
                "the p-k root at the crossing is oscillatory".into()
            }
            CheckNote::NoCrossing { min, max } => {
                let (what, a, b) = if self.speed_sweep { ("V", sig(min), sig(max)) } else { ("q", sig(min), sig(max)) };
                format!("no p-k crossing of the tabulated Q(ik) for {what} from {a} to {b}")
            }
            CheckNote::NotConverged => "the p-k k iteration did not converge at the crossing".into(),
            CheckNote::OtherDirection => "the p-k crossing there is of the other direction, an onset where the state \
                 space has an end or the reverse: the two methods disagree on which side is unstable"
                .into(),
            CheckNote::RefinementFailed => "the refinement of the p-k crossing failed".into(),
            CheckNote::ZeroPressure => {
                "not checked: the crossing is at q = 0, the start of the sweep (no aerodynamics there)".into()
            }
            CheckNote::PersistentZeroRoot => "not checked: the p-k equations have a root at p = 0 at every q, which \
                 cannot be told from a divergence; --method pk finds the divergence on its own branches"
                .into(),
            CheckNote::ZeroRootCriterion => "where one more p-k root reaches p = 0: rigid-body modes the \
                 aerodynamics do not stiffen have a root there at every q"
                .into(),
        }
    }
}

/// The fraction of the lowest nonzero tabulated `k` below which a state-space flutter
/// crossing that the p-k check does not confirm is blamed on the untabulated gap above
/// `k = 0` rather than on too few lags: a tenth, where the fit's behaviour is set by its lag
/// roots alone (a root `γ` there contributes `ik/(ik + γ)`, which turns from 0 to 1 within
/// the gap). The two-mode example's `lag 1` crossing at `k = 0.001` (table from 0.2, lag
/// roots at `γ = 0.001` and `0.0011`) is one.
const LOW_K_FRACTION: f64 = 0.1;

/// The lowest nonzero (above `K_ZERO_THRESHOLD`) and the largest tabulated `k` of `model`,
/// as [`PkCheckReport::warning`] takes them (`(k_max, k_max)` without an unsteady table).
pub fn k_range(model: &Model) -> (f64, f64) {
    let k_max = model.k_max();
    (model.k_lowest_unsteady().unwrap_or(k_max), k_max)
}

/// The budget of the p-k sweep that checks a whole state-space sweep
/// ([`asero_flutter::pk::PkSettings::max_eigen_solves`]). The twelve sample sweeps of the
/// regression checks need 4 to 807 full eigen-solves (0.01–0.04 s); a q sweep of HA145B at
/// 10,000 in/s to 1,500 psi, far above its flight envelope, needs 107,461 (14 s), one at
/// 1,000 in/s to 100 psi more than 400,000, the fighter wing at 600 m/s to 1e8 Pa more
/// than 10,000 (about 0.28 ms each). At 5,000, six times the largest sample, no sample is
/// cut and a pathological range costs the check about a second, not minutes (the budget is
/// asked after every trial, so it is overrun by one trial's solves at most).
pub const SWEEP_CHECK_MAX_SOLVES: usize = 5_000;

/// Two p-k crossings whose `q` agree to this relative difference are the same crossing:
/// a point check and the sweep refine the same `Re p(s) = 0` by Brent's method to `1e-12`
/// relative, with `k` converged to `1e-12` (`PkSettings`), so the same crossing agrees to
/// about `1e-10`; two distinct crossings this close would be one root on two branches.
const SAME_CROSSING: f64 = 1e-6;

/// The p-k method over the whole sweep of a state-space search (`pk_sweep_check` of
/// docs/flutter-format.md): its crossings that no state-space point's check found (a
/// crossing the state space misses: a hump its fit's error hides, say), compared where the
/// p-k sweep got to.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PkSweepCheck {
    /// The p-k sweep's status (`not_converged` where it stopped at its budget).
    pub status: Status,
    /// Its full eigen-solves.
    pub eigen_solves: usize,
    /// Where it stopped at its budget of [`SWEEP_CHECK_MAX_SOLVES`] eigen-solves (`q`;
    /// crossings above are not compared); `null`: it covered the range.
    pub stopped_at_q: Option<f64>,
    /// Its crossings within the table (flutter and divergence, as `--method pk` reports
    /// them).
    pub crossings: usize,
    /// Those of them the state space does not have ([`sweep_check`] says how they are
    /// matched).
    pub unmatched: Vec<PkOnly>,
    /// Why the sweep could not be done (`null` when it was).
    pub error: Option<String>,
    /// A speed sweep's density (text only: where a stopped sweep got to, in speed too).
    #[serde(skip)]
    density: Option<f64>,
}

/// A p-k crossing the state space does not have.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct PkOnly {
    /// `flutter` or `divergence`.
    pub kind: CrossingKind,
    /// The p-k branch; a divergence is named by the mode of its static deformation
    /// (`asero_flutter::divergence_mode`), as the state space's divergence points are.
    pub branch: String,
    /// Divergence: the p-k branch's name, where the point is named by its deformation's
    /// mode and that differs; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracked_branch: Option<String>,
    /// `destabilizing` (onset) or `stabilizing` (end).
    pub direction: Direction,
    /// Dynamic pressure.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
    /// Frequency, rad/s (0 for divergence).
    pub omega: f64,
    /// Reduced frequency `ω b / V` (0 for divergence).
    pub k: f64,
    /// The state-space root nearest the p-k one at the same flight condition (`[Re, Im]`,
    /// 1/s and rad/s; nearest to `iω`, or to 0 for divergence): how near the state space
    /// comes to this crossing. `null` where its eigen-solve failed. For divergence, roots
    /// exactly at 0 are left out: a free rigid-body mode's, at `p = 0` at every `q`.
    pub state_space_root: Option<[f64; 2]>,
    /// Divergence: the state space's own root is at `p ≈ 0` there too (within
    /// [`AT_ZERO`] of the lowest structural frequency), so the crossing is likely the
    /// state space's, which its search did not resolve (text and warnings only).
    #[serde(skip)]
    at_zero: bool,
    /// A point's check found this crossing with the other direction (and is flagged
    /// `other_direction`, with its own warning): listed, not warned about again.
    #[serde(skip)]
    other_direction: bool,
}

/// A state-space root within this fraction of the lowest structural frequency of `p = 0`
/// at a p-k divergence the search did not report is that divergence unresolved, not a
/// missing one: the 2-DOF section at 100, q to 1e6, has its real root at -1.0e-12 1/s
/// where the p-k divergence of h is (q = 4), inside nine forced steps.
const AT_ZERO: f64 = 1e-6;

impl PkSweepCheck {
    /// The printed lines (after the points' checks): the unmatched crossings, a stop at the
    /// budget, or one line for a sweep whose crossings all matched but that did not end
    /// `converged`; none when everything matched and it did.
    pub fn text(&self, speed_unit: &str, q_unit: &str) -> String {
        let mut s = String::new();
        if let Some(e) = &self.error {
            return format!("p-k sweep over the range: not done: {e}\n");
        }
        if !self.unmatched.is_empty() {
            s.push_str(&format!(
                "p-k crossings over the range that the state space does not have ({} of the p-k sweep's {}):\n",
                self.unmatched.len(),
                self.crossings
            ));
            for u in &self.unmatched {
                s.push_str(&format!("  {}: {}; {}\n", u.name(), u.text(speed_unit, q_unit), u.nearest_words()));
            }
        }
        if self.stopped_at_q.is_some() {
            s.push_str(&format!(
                "p-k sweep over the range: stopped at {} after {} eigen-solves (its budget: {SWEEP_CHECK_MAX_SOLVES}): crossings above \
                 it not compared\n",
                self.stop_words(speed_unit, q_unit),
                self.eigen_solves
            ));
        } else if self.unmatched.is_empty() && self.status != Status::Converged {
            // Everything matched, but the reference itself is not clean: say so once.
            let why = match self.status {
                Status::Flagged => "its tracking was ambiguous in places",
                _ => "its k iteration did not converge in places",
            };
            let agree = match self.crossings {
                0 => "it has no crossings".to_string(),
                1 => "its one crossing is the state space's".to_string(),
                n => format!("its {n} crossings are all the state space's"),
            };
            s.push_str(&format!(
                "p-k sweep over the range: {agree}; it is {} ({} eigen-solves): {why} (`--method pk` says where)\n",
                self.status, self.eigen_solves
            ));
        }
        s
    }

    /// Where a stopped sweep got to: `q = …` and, for a speed sweep, `(V = …)`.
    fn stop_words(&self, speed_unit: &str, q_unit: &str) -> String {
        let q = self.stopped_at_q.unwrap_or(f64::NAN);
        match self.density {
            Some(rho) if rho > 0.0 => {
                format!("q = {}{q_unit} (V = {}{speed_unit})", sig(q), sig((2.0 * q / rho).sqrt()))
            }
            _ => format!("q = {}{q_unit}", sig(q)),
        }
    }

    /// The stderr warnings: each unmatched crossing, with its likely cause, and a stopped
    /// or failed sweep. `k_range` and `aero_states` as [`PkCheckReport::warning`] takes
    /// them.
    pub fn warnings(&self, speed_unit: &str, q_unit: &str, k_range: (f64, f64), aero_states: usize) -> Vec<String> {
        if let Some(e) = &self.error {
            return vec![format!(
                "warning: p-k sweep over the range: not done: {e}; crossings only it would find are not looked for"
            )];
        }
        let tracking = match self.status {
            Status::Flagged => " (the p-k sweep's tracking was ambiguous in places: `--method pk` says where)",
            Status::NotConverged if self.stopped_at_q.is_none() => {
                " (the p-k sweep's k iteration did not converge in places: `--method pk` says where)"
            }
            _ => "",
        };
        let mut out: Vec<String> = self
            .unmatched
            .iter()
            // A crossing a point check found in the other direction is that check's warning.
            .filter(|u| !u.other_direction)
            .map(|u| {
                format!(
                    "warning: the p-k method on the tabulated Q(ik) has a {} at {} that the state-space search does \
                     not{tracking}; {}; likely cause: {}",
                    u.name(),
                    u.text(speed_unit, q_unit),
                    u.nearest_words(),
                    if u.at_zero {
                        "the state space's search stepped over it: its own root is at p = 0 there (a narrower \
                         range around it resolves it)"
                            .to_string()
                    } else {
                        likely_cause("crossing's", u.k, k_range, aero_states)
                    }
                )
            })
            .collect();
        if self.stopped_at_q.is_some() {
            out.push(format!(
                "warning: p-k sweep over the range stopped at {} after {} eigen-solves (its budget: {SWEEP_CHECK_MAX_SOLVES}): \
                 crossings only the p-k method finds above it are not looked for; `--method pk` runs it to the end",
                self.stop_words(speed_unit, q_unit),
                self.eigen_solves
            ));
        }
        out
    }
}

/// What a crossing is called in the text and the warnings: `flutter onset of branch B`,
/// `flutter end of …`, `divergence of …`, `divergence end of …`.
pub fn crossing_name(kind: CrossingKind, direction: Direction, branch: &str) -> String {
    let onset = direction == Direction::Destabilizing;
    match (kind, onset) {
        (CrossingKind::Flutter, true) => format!("flutter onset of branch {branch}"),
        (CrossingKind::Flutter, false) => format!("flutter end of branch {branch}"),
        (CrossingKind::Divergence, true) => format!("divergence of branch {branch}"),
        (CrossingKind::Divergence, false) => format!("divergence end of branch {branch}"),
    }
}

impl PkOnly {
    fn name(&self) -> String {
        crossing_name(self.kind, self.direction, &self.branch)
    }

    fn text(&self, speed_unit: &str, q_unit: &str) -> String {
        let at = format!("q = {}{q_unit}, V = {}{speed_unit}", sig(self.q), sig(self.velocity));
        match self.kind {
            CrossingKind::Divergence => format!("{at}, a real root"),
            CrossingKind::Flutter => format!(
                "{at}, omega = {} rad/s = {} Hz, k = {}",
                sig(self.omega),
                sig(self.omega / std::f64::consts::TAU),
                sig(self.k)
            ),
        }
    }

    /// The state space's nearest root in words.
    fn nearest_words(&self) -> String {
        match (self.state_space_root, self.kind) {
            (None, _) => "the state space's roots there could not be computed".into(),
            (Some([re, im]), CrossingKind::Flutter) if im == 0.0 => {
                format!("the state space's nearest root there is real: p = {}", root_words(re, im))
            }
            (Some([re, im]), CrossingKind::Flutter) => {
                let zeta = -re / re.hypot(im);
                let stable = if re < 0.0 {
                    "stable"
                } else if re == 0.0 {
                    "neutral"
                } else {
                    "unstable"
                };
                format!(
                    "the state space's nearest root there: zeta = {} ({stable}) at omega = {} rad/s",
                    sig(zeta),
                    sig(im.abs())
                )
            }
            (Some([re, im]), CrossingKind::Divergence) => {
                format!("the state space's root nearest p = 0 there: p = {}", root_words(re, im))
            }
        }
    }
}

fn root_words(re: f64, im: f64) -> String {
    if im == 0.0 {
        format!("{} 1/s", sig(re))
    } else {
        format!("{} {} {}i 1/s", sig(re), if im < 0.0 { "-" } else { "+" }, sig(im.abs()))
    }
}

/// The likely cause of a difference between the p-k method and the state space at a
/// crossing (`whose`: `state-space crossing's`, say) of reduced frequency `k`, where no p-k
/// note explains it: beyond the table (the fit extrapolates), far below its first unsteady
/// `k`, or else too few lags.
fn likely_cause(whose: &str, k: f64, (k_low, k_max): (f64, f64), aero_states: usize) -> String {
    let states = if aero_states == 1 { "state" } else { "states" };
    if k > k_max {
        format!(
            "the {whose} k = {} lies beyond the tabulated k_max = {}: the fit extrapolates there, the tables do not cover it",
            sig(k),
            sig(k_max)
        )
    } else if k > 0.0 && k < LOW_K_FRACTION * k_low {
        // A flutter crossing far below the first unsteady table: between k = 0 and it the
        // fit is held by no data (a lag root there, at the root search's lower bound, makes
        // a feature of its own).
        format!(
            "the {whose} k = {} lies far below the lowest nonzero tabulated k = {}: between k = 0 and it no data \
             hold the fit (look for lag roots there in `asero fit`); tabulate lower k",
            sig(k),
            sig(k_low)
        )
    } else {
        format!(
            "too few lags: the rational approximation ({aero_states} aerodynamic {states}) is not accurate enough there; refit with more (--lags)"
        )
    }
}

/// A p-k crossing of the sweep is the state space's `crossing` (its check found another
/// point, or none) where both are of one kind and direction, their frequencies within this
/// fraction of each other, and their swept parameters within the check's reach
/// ([`PkCheckSettings::max_offset`], 20 %: "beyond it the two crossings are hardly the same
/// point"). The fighter wing at density 0.1 to 12,000 m/s: elastic_5's onset at 6,894.76
/// m/s (2.87 rad/s) in the state space, 6,899.62 m/s (2.97 rad/s, 3.5 % apart) in the p-k
/// sweep; its check followed a real root instead and says so.
const SAME_FREQUENCY: f64 = 0.1;

/// ... and where the state-space crossing is at the start of a q sweep from 0 (an undamped
/// structure's roots, on the axis at `q = 0`), its p-k twin is within this fraction of the
/// sweep's end: far below any step of either method (the p-k's grid is a hundredth of the
/// range). The 3-DOF section at 1e7 m/s to 1e6 Pa: beta's onset at q = 0 in the state
/// space, at 6.5e-9 Pa in the p-k sweep.
const AT_THE_START: f64 = 1e-6;

/// The lowest elastic in-vacuo frequency of `model` (rad/s: its natural frequencies, the
/// rigid-body modes' left out; 0 without any, or for a model that does not validate).
fn lowest_structural_frequency(model: &Model) -> f64 {
    if model.validate().is_err() {
        return 0.0;
    }
    let rigid = asero_model::rigid_body_modes(model).len();
    asero_model::natural_frequencies(model).into_iter().skip(rigid).flatten().next().unwrap_or(0.0)
}

/// The p-k method over the whole `sweep` of a state-space search of `model`, its
/// crossings compared with the state space's: a p-k crossing is the state space's where a
/// point's check found it (`checked`: those p-k points' `q` and the points' directions),
/// where a state-space crossing of its kind and direction lies near it (`crossings`, those
/// above the tabulated `k` included; see [`SAME_FREQUENCY`]), or where it is an onset near
/// the start of a sweep the state space starts unstable at its frequency
/// (`unstable_at_start`: those roots' frequencies); any other is one the state space does
/// not have. `roots` gives the state-space roots at a flight condition (the nearest is
/// reported).
pub fn sweep_check(
    model: &Model,
    sweep: Sweep,
    checked: &[(f64, Direction)],
    crossings: &[Crossing],
    unstable_at_start: &[f64],
    roots: &dyn Fn(asero_statespace::FlightCondition) -> Option<Vec<num_complex::Complex64>>,
) -> PkSweepCheck {
    let settings = PkSettings { max_eigen_solves: Some(SWEEP_CHECK_MAX_SOLVES), ..PkSettings::default() };
    let r = match pk_flutter(model, sweep, &settings) {
        Ok(r) => r,
        Err(e) => {
            return PkSweepCheck {
                status: Status::NotConverged,
                eigen_solves: 0,
                stopped_at_q: None,
                crossings: 0,
                unmatched: Vec::new(),
                error: Some(e.to_string()),
                density: None,
            };
        }
    };
    let reach = PkCheckSettings::default().max_offset;
    let s_max = match sweep {
        Sweep::Velocity { v_max, .. } => v_max,
        Sweep::DynamicPressure { q_max, .. } => q_max,
    };
    let speed_sweep = matches!(sweep, Sweep::Velocity { .. });
    // Frequencies far below every structural one (a slow pair near a divergence) are
    // compared against the lowest of those instead: theirs is ill-determined (helper-47: the
    // fighter wing at 800 m/s, elastic_5 at 3.03 rad/s in p-k, 1.85 in the state space, 1 %
    // apart in q; the lowest elastic frequency is 21 rad/s).
    let omega_low = lowest_structural_frequency(model);
    let same_frequency = |a: f64, b: f64| (a - b).abs() <= SAME_FREQUENCY * a.max(b).max(omega_low);
    let matched = |kind: CrossingKind, direction: Direction, q: f64, velocity: f64, omega: f64| {
        // A point check's p-k crossing, of the point's direction (one of the other direction
        // is flagged by that check and listed here).
        let found =
            checked.iter().any(|&(c, d)| d == direction && (q - c).abs() <= SAME_CROSSING * c.abs().max(q.abs()));
        let near = crossings.iter().any(|c| {
            let (s, s_c) = if speed_sweep { (velocity, c.velocity) } else { (q, c.q) };
            c.kind == kind
                && c.direction == direction
                && (s - s_c).abs() <= (reach * s_c.max(s)).max(AT_THE_START * s_max)
                && same_frequency(omega, c.omega)
        });
        // An onset near the start of the sweep where the state space is unstable already
        // (the Goland wing from 448.5 ft/s: mode_2 unstable at the start, the p-k onset
        // 0.2 % above it).
        let s_start = sweep.bounds().0;
        let s = if speed_sweep { velocity } else { q };
        let at_start = direction == Direction::Destabilizing
            && kind == CrossingKind::Flutter
            && (s - s_start).abs() <= (reach * s.max(s_start)).max(AT_THE_START * s_max)
            && unstable_at_start.iter().any(|&w| same_frequency(omega, w));
        found || near || at_start
    };
    let nearest = |q: f64, velocity: f64, density: f64, omega: f64| -> Option<[f64; 2]> {
        let all = roots(asero_statespace::FlightCondition { q, velocity, density })?;
        let target = num_complex::Complex64::new(0.0, omega);
        let z = all
            .into_iter()
            .filter(|z| z.im >= 0.0 && (omega > 0.0 || *z != num_complex::Complex64::ZERO))
            .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))?;
        Some([z.re, z.im])
    };
    let flutter = r
        .flutter
        .iter()
        .map(|f| (CrossingKind::Flutter, f.branch.clone(), f.direction, f.q, f.velocity, f.density, f.omega, f.k));
    let divergence = r
        .divergence
        .iter()
        .map(|d| (CrossingKind::Divergence, d.branch.clone(), d.direction, d.q, d.velocity, d.density, 0.0, 0.0));
    let all: Vec<_> = flutter.chain(divergence).collect();
    // A crossing at q = 0 (the start of a sweep from 0, where the p-k method's k = ωb/V
    // is all but 0 at very high speed) is not compared, as the point checks do not check
    // one (`zero_pressure`).
    let unmatched = all
        .iter()
        .filter(|c| c.3 > 0.0 && !matched(c.0, c.2, c.3, c.4, c.6))
        .map(|(kind, branch, direction, q, velocity, density, omega, k)| {
            let root = nearest(*q, *velocity, *density, *omega);
            let named = match kind {
                CrossingKind::Divergence => asero_flutter::divergence_mode(model, *q, *velocity).map(|m| m.name),
                CrossingKind::Flutter => None,
            };
            let tracked_branch = named.as_ref().filter(|name| *name != branch).map(|_| branch.clone());
            PkOnly {
                kind: *kind,
                branch: named.unwrap_or_else(|| branch.clone()),
                tracked_branch,
                direction: *direction,
                q: *q,
                velocity: *velocity,
                omega: *omega,
                k: *k,
                state_space_root: root,
                at_zero: *kind == CrossingKind::Divergence
                    && root.is_some_and(|[re, im]| re.hypot(im) <= AT_ZERO * omega_low),
                other_direction: checked
                    .iter()
                    .any(|&(c, d)| d != *direction && (q - c).abs() <= SAME_CROSSING * c.abs().max(q.abs())),
            }
        })
        .collect();
    PkSweepCheck {
        status: r.status,
        eigen_solves: r.diagnostics.eigen_solves,
        stopped_at_q: r.diagnostics.stopped_at_q,
        density: match sweep {
            Sweep::Velocity { density, .. } => Some(density),
            Sweep::DynamicPressure { .. } => None,
        },
        crossings: all.len(),
        unmatched,
        error: None,
    }
}

/// The p-k check of `crossing` (a point of a state-space search of `model` over `sweep`).
/// A p-k solve that fails (an overflowing eigenproblem, say) makes an entry with its
/// `error`, not a failed command: the state-space result it would check is complete.
pub fn check(model: &Model, sweep: Sweep, crossing: Crossing) -> PkCheckReport {
    let state_space_k = match crossing.kind {
        CrossingKind::Flutter => crossing.omega * model.semichord / crossing.velocity,
        CrossingKind::Divergence => 0.0,
    };
    match pk_check(model, sweep, crossing, &PkCheckSettings::default()) {
        Ok(c) => PkCheckReport::of(&c, &sweep, state_space_k),
        Err(e) => PkCheckReport::failed(e.to_string(), &sweep, state_space_k),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sweep check that stopped at its budget says where in `q` and, for a speed sweep,
    /// in `V = √(2q/ρ)` too (it gave only `q`); a sweep whose crossings all matched but whose
    /// tracking was ambiguous says so once (it printed nothing); a clean one prints nothing.
    #[test]
    fn a_stopped_or_flagged_sweep_says_so() {
        let sweep = |status, stopped_at_q, density| PkSweepCheck {
            status,
            eigen_solves: 5000,
            stopped_at_q,
            crossings: 2,
            unmatched: Vec::new(),
            error: None,
            density,
        };
        let stopped = sweep(Status::NotConverged, Some(2e5), Some(1.25));
        let text = stopped.text(" m/s", " Pa");
        assert!(text.contains("stopped at q = 200000 Pa (V = 565.685 m/s) after 5000 eigen-solves"), "{text}");
        let warning = &stopped.warnings(" m/s", " Pa", (0.01, 1.0), 4)[0];
        assert!(warning.contains("stopped at q = 200000 Pa (V = 565.685 m/s) after"), "{warning}");
        let q_sweep = sweep(Status::NotConverged, Some(2e5), None).text(" m/s", " Pa");
        assert!(q_sweep.contains("stopped at q = 200000 Pa after"), "{q_sweep}");
        let flagged = sweep(Status::Flagged, None, Some(1.25)).text(" m/s", " Pa");
        assert_eq!(
            flagged,
            "p-k sweep over the range: its 2 crossings are all the state space's; it is flagged (5000 eigen-solves): \
             its tracking was ambiguous in places (`--method pk` says where)\n"
        );
        let unconverged = sweep(Status::NotConverged, None, None).text(" m/s", " Pa");
        assert!(
            unconverged.contains("it is not_converged (5000 eigen-solves): its k iteration did not converge"),
            "{unconverged}"
        );
        assert_eq!(sweep(Status::Converged, None, Some(1.25)).text(" m/s", " Pa"), "");
        // A sweep that could not be made (its lead-in spent the budget): one line, no
        // crossings claimed.
        let e = asero_flutter::pk::FlutterError::BudgetSpent { solves: 1_000_000, q: 1e-3, q_start: 2.5 };
        let failed = PkSweepCheck { error: Some(e.to_string()), ..sweep(Status::NotConverged, None, Some(1.25)) };
        let text = failed.text(" m/s", " Pa");
        assert_eq!(text, format!("p-k sweep over the range: not done: {e}\n"));
        let warnings = failed.warnings(" m/s", " Pa", (0.01, 1.0), 4);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("not done: the p-k solution spent its budget") && warnings[0].contains("lead-in"));
    }

    /// The units given follow the speed and the pressure (a flutter point and a real root),
    /// and nothing is added where none is given (model units: the table's header says so).
    #[test]
    fn the_line_gives_q_and_v_their_units() {
        let check = |omega: f64| PkCheckReport {
            q: Some(9.26271),
            velocity: Some(12709.8),
            omega: Some(omega),
            k: Some(0.100118),
            q_diff_pct: Some(-0.15),
            velocity_diff_pct: Some(-0.075),
            omega_diff_pct: Some(0.131),
            status: Status::Converged,
            note: None,
            error: None,
            speed_sweep: true,
            state_space_k: 0.1,
        };
        let flutter = check(19.393).text(" in/s", " psi");
        assert!(flutter.starts_with("q = 9.26271 psi (-0.150 %), V = 12709.8 in/s (-0.075 %), omega = 19.393 rad/s"));
        assert!(
            check(0.0)
                .text(" in/s", " psi")
                .starts_with("q = 9.26271 psi (-0.150 %), V = 12709.8 in/s (-0.075 %), a real root")
        );
        assert!(check(19.393).text("", "").starts_with("q = 9.26271 (-0.150 %), V = 12709.8 (-0.075 %), omega"));
    }

    /// A check that could not be done is an entry with its error, a text line and a
    /// warning that say so, not a failed command.
    #[test]
    fn a_failed_check_is_reported_not_fatal() {
        let sweep = Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: 2.0 };
        let c = PkCheckReport::failed("the model and the sweep overflow the eigen-solve".into(), &sweep, 0.1);
        assert_eq!(c.text(" m/s", " Pa"), "not done: the model and the sweep overflow the eigen-solve");
        let w = c.warning("flutter onset of branch a", (0.1, 1.0), 4).expect("a warning");
        assert!(w.contains("not done: the model and the sweep overflow") && w.contains("stands unchecked"), "{w}");
        let json = serde_json::to_value(&c).unwrap();
        assert_eq!(json["status"], "not_converged");
        assert_eq!(json["error"], "the model and the sweep overflow the eigen-solve");
        assert!(json["q"].is_null());
    }

    /// An unconfirmed flutter crossing far below the first unsteady table is blamed on that
    /// gap, not on too few lags; one within a tenth of it still on the lags.
    #[test]
    fn a_crossing_below_the_tabulated_k_names_the_gap() {
        let sweep = Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max: 200.0 };
        let at = |k: f64| PkCheckReport {
            note: Some(CheckNote::NoCrossing { min: 119.0, max: 179.0 }),
            ..PkCheckReport::failed(String::new(), &sweep, k)
        };
        let at = |k: f64| PkCheckReport { error: None, ..at(k) };
        let low = at(0.001).warning("flutter onset of branch lag 1", (0.2, 1.0), 3).unwrap();
        assert!(low.contains("k = 0.001 lies far below the lowest nonzero tabulated k = 0.2"), "{low}");
        let near = at(0.05).warning("flutter onset of branch lag 1", (0.2, 1.0), 3).unwrap();
        assert!(near.contains("likely cause: too few lags"), "{near}");
    }
}
