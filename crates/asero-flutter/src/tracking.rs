//! Mode tracking of the p-k and k methods: the branches' candidates, their assignment to
//! predicted roots by the Hungarian algorithm (Kuhn 1955, Munkres 1957; the `lsap` crate's
//! Jonker–Volgenant solver) on the cost `|p − p_pred| / max(|p_pred|, p_floor) + w (1 − MAC)`,
//! and the continuation over a parameter grid with step halving (see [`crate::pk`] for the
//! rules that make a step acceptable). The swept parameter is the p-k method's `V` or `q`, or
//! the k-method's `k`; the solver of one parameter value is the method's.

use crate::error::{FlutterError, check_finite, check_positive};
use asero_model::FieldError;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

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

impl TrackingSettings {
    pub(crate) fn check(&self, prefix: &str) -> Result<(), FlutterError> {
        check_finite(&format!("{prefix}.mac_weight"), self.mac_weight)?;
        if self.mac_weight < 0.0 {
            return Err(FlutterError::Field(FieldError::OutOfRange {
                field: format!("{prefix}.mac_weight"),
                value: self.mac_weight,
                reason: "must not be negative".into(),
            }));
        }
        check_positive(&format!("{prefix}.ambiguity_ratio"), self.ambiguity_ratio)?;
        if self.ambiguity_ratio > 1.0 {
            return Err(FlutterError::Field(FieldError::OutOfRange {
                field: format!("{prefix}.ambiguity_ratio"),
                value: self.ambiguity_ratio,
                reason: "must not exceed 1".into(),
            }));
        }
        check_positive(&format!("{prefix}.max_relative_jump"), self.max_relative_jump)?;
        check_positive(&format!("{prefix}.prediction_ratio"), self.prediction_ratio)?;
        check_positive(&format!("{prefix}.close_ratio"), self.close_ratio)
    }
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

/// A step of a p-k or k-method tracking accepted as [`Tracking::Ambiguous`] (still not
/// acceptable at the smallest step: a jump of the branch's solution, as where a p-k pair's
/// oscillatory solution ends on the real axis, or branches crossing too closely to tell
/// apart): the branch, the speed and `q` on either side, and its root's frequency (rad/s)
/// and damping `g` there (`±∞`, `null` in JSON, for a real root). These steps are what make
/// a p-k or k status `flagged` ([`crate::pk::PkResult::ambiguous_steps`],
/// [`crate::kmethod::KResult::ambiguous_steps`]), unless every branch so marked in the
/// step is well damped at both ends ([`AmbiguousStep::damped`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmbiguousStep {
    /// The branch.
    pub branch: String,
    /// Speed before the step.
    pub velocity_from: f64,
    /// Speed after the step.
    pub velocity_to: f64,
    /// Dynamic pressure before the step.
    pub q_from: f64,
    /// Dynamic pressure after the step.
    pub q_to: f64,
    /// The root's frequency before the step, rad/s.
    pub omega_from: f64,
    /// The root's frequency after the step, rad/s.
    pub omega_to: f64,
    /// The root's damping `g` before the step.
    pub g_from: f64,
    /// The root's damping `g` after the step.
    pub g_to: f64,
    /// Whether the step is benign: this is the only branch marked in it (so no two branches
    /// can have swapped labels there) and its root is well damped at both ends (`g ≤
    /// −`[`DAMPED_G`]; a real root by `2 Re p / ω` with the branch's frequency at the start
    /// of the sweep), so no crossing can hide in it either. Such a step does not flag the
    /// status.
    pub damped: bool,
}

/// The damping `g` at or below which an ambiguous step's root counts as well damped at an
/// end ([`AmbiguousStep::damped`]). Such steps are at the smallest step, `1/1024` of the
/// grid's (`max_halvings` 10): for a root to reach the axis and return inside one it would
/// have to rise by 0.1 in `g` there, about 100 per grid step, where the fastest rise of any
/// sample model's branch near the axis is 0.05 per grid step (measured with `--method pk
/// --loci` on Goland, HA145B, the 2- and 3-DOF sections and the fighter wing: 0.016,
/// 0.011, 0.034, 0.053 and 0.042 per step of range/100). The p-k method's steps of this
/// kind are where a heavily damped pair's oscillatory solution ends on the real axis
/// (Goland's mode 1 at 558 ft/s with `g = −3.3`, the 2-DOF section's `h` at `g = −2.6`).
pub const DAMPED_G: f64 = 0.1;

/// Whether a root with damping `g0` and `g1` at the ends of a step is well damped at both
/// ([`DAMPED_G`]; `−∞` is a stable real root, NaN is not damped).
pub(crate) fn well_damped(g0: f64, g1: f64) -> bool {
    g0 <= -DAMPED_G && g1 <= -DAMPED_G
}

/// The damping an end of a step is judged by: `g` of an oscillatory root; for a real root
/// (`g = ±∞`) `2 Re p / ω_ref`, as if it had `ω_ref`, the branch's frequency at the start of
/// the sweep (a real root near zero is no more damped than an oscillatory one near the
/// axis); NaN (not damped) where `ω_ref` is zero (a rigid-body branch).
pub(crate) fn judged_g(g: f64, re: f64, omega_ref: f64) -> f64 {
    if g.is_finite() {
        g
    } else if omega_ref > 0.0 {
        2.0 * re / omega_ref
    } else {
        f64::NAN
    }
}

/// Whether an ambiguous step with the branches `marked` is benign
/// ([`AmbiguousStep::damped`]): one branch marked, well damped at both ends (the damping
/// [`judged_g`] of the branch at the step's two points, by `g_at(branch, point)`).
pub(crate) fn benign_step(marked: &[usize], j: usize, g_at: impl Fn(usize, usize) -> f64) -> bool {
    matches!(marked, &[b] if well_damped(g_at(b, j - 1), g_at(b, j)))
}

/// One branch point as [`ambiguous_steps`] reads it: `(V, q, ω, g, tracking, Re p)`.
pub(crate) type StepPoint = (f64, f64, f64, f64, Tracking, f64);

/// The ambiguous steps of branches given as `(label, points)` in their tracking order: each
/// point marked [`Tracking::Ambiguous`] with the one before it.
pub(crate) fn ambiguous_steps<'a>(branches: impl Iterator<Item = (&'a str, Vec<StepPoint>)>) -> Vec<AmbiguousStep> {
    let branches: Vec<(&str, Vec<StepPoint>)> = branches.collect();
    // Branches marked at each step (the branches' points are the same steps, in order).
    let steps = branches.iter().map(|(_, p)| p.len()).max().unwrap_or(0);
    let marked: Vec<usize> = (0..steps)
        .map(|j| branches.iter().filter(|(_, p)| p.get(j).is_some_and(|x| x.4 == Tracking::Ambiguous)).count())
        .collect();
    let mut out = Vec::new();
    for (label, points) in &branches {
        let omega_ref = points.first().map_or(0.0, |p| p.2);
        for (j, w) in points.windows(2).enumerate() {
            let ((v0, q0, w0, g0, _, re0), (v1, q1, w1, g1, t, re1)) = (w[0], w[1]);
            if t == Tracking::Ambiguous {
                out.push(AmbiguousStep {
                    branch: label.to_string(),
                    velocity_from: v0,
                    velocity_to: v1,
                    q_from: q0,
                    q_to: q1,
                    omega_from: w0,
                    omega_to: w1,
                    g_from: g0,
                    g_to: g1,
                    damped: marked[j + 1] == 1
                        && well_damped(judged_g(g0, re0, omega_ref), judged_g(g1, re1, omega_ref)),
                });
            }
        }
    }
    out
}

/// `n + 1` equally spaced values from `a` to `b` (the ends exact).
pub(crate) fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..=n).map(|i| if i == n { b } else { a + (b - a) * i as f64 / n as f64 }).collect()
}

/// A branch's predicted root and eigenvector.
#[derive(Clone, Debug)]
pub struct Pred {
    pub value: Complex64,
    pub vector: Vec<Complex64>,
    /// Expected movement of the root over the step (`None`: unknown, first step).
    pub movement: Option<f64>,
    /// The [`Regime`] of the root the prediction starts from (0 where there is none).
    pub last_regime: u8,
}

/// What the continuation needs to know of a method's roots beyond their value.
pub trait Regime {
    /// The regime of a root (`value` is the root itself). Where a locus passes from one
    /// regime to another it is continuous but not smooth, so a linear prediction across
    /// the join misses by a fixed fraction of the step and halving cannot make it
    /// acceptable: roots of different regimes are not compared with their linear
    /// prediction (the other tests of [`acceptable`] still apply). The p-k method's
    /// regimes: within the table, above it (`Q` frozen at the largest tabulated `k`), and
    /// real (a pair that met on the real axis). Default: one regime.
    fn regime(&self, _value: Complex64) -> u8 {
        0
    }

    /// The prediction `p` moved to where the method's roots lie (the p-k method tracks the
    /// roots with `Im p ≥ 0`: a prediction below the axis goes onto it). Default: `p`.
    fn project(p: Complex64) -> Complex64 {
        p
    }
}

impl Regime for () {}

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

/// Linear prediction of every branch at `s` from the last two accepted steps (the last
/// root itself, movement unknown, where the two are of different regimes).
pub fn predict<E: Regime>(steps: &[Step<E>], s: f64) -> Vec<Pred> {
    let last = &steps[steps.len() - 1];
    let prev = (steps.len() >= 2).then(|| &steps[steps.len() - 2]);
    last.roots
        .iter()
        .enumerate()
        .map(|(b, r)| {
            let (value, movement) = match prev {
                // Across a change of regime the slope is not the locus's: no prediction.
                Some(p) if p.s != last.s && p.roots[b].extra.regime(p.roots[b].value) == r.extra.regime(r.value) => {
                    let ratio = (s - last.s) / (last.s - p.s);
                    let d = r.value - p.roots[b].value;
                    (r.value + d * ratio, Some(d.norm() * ratio.abs()))
                }
                _ => (r.value, None),
            };
            Pred { value: E::project(value), vector: r.vector.clone(), movement, last_regime: r.extra.regime(r.value) }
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
pub fn acceptable<E: Regime>(
    last: &[Root<E>],
    roots: &[Root<E>],
    preds: &[Pred],
    floor: f64,
    t: &TrackingSettings,
) -> Vec<bool> {
    let mut ok: Vec<bool> = roots
        .iter()
        .zip(preds)
        .zip(last)
        .map(|((r, p), l)| {
            let miss = (r.value - p.value).norm();
            let scale = p.value.norm().max(floor);
            let same_regime = r.extra.regime(r.value) == l.extra.regime(l.value);
            r.ambiguity <= t.ambiguity_ratio
                && miss <= t.max_relative_jump * scale
                && (!same_regime || p.movement.is_none_or(|m| miss <= t.prediction_ratio * m + 1e-6 * scale))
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

/// How hard the solver of one parameter value works (enum, not a boolean).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effort {
    /// The cheap solver (the p-k method's Newton iteration on each branch's own eigenpair):
    /// tried first; a branch it does not assign acceptably is solved again with
    /// [`Effort::Robust`] before the step is halved.
    Fast,
    /// The full solver (all roots of the eigenproblem, assigned to all branches).
    Robust,
}

/// The solver of one parameter value: given the predictions of all branches, the roots
/// of all branches (or, with `Some(b)`, of branch `b`, the others copied from the
/// predictions).
pub type Solver<'a, E> = dyn FnMut(f64, &[Pred], Option<usize>, Effort) -> Vec<Root<E>> + 'a;

/// Continuation of the branches `first` (at `grid[0]`) over `grid`, halving steps whose
/// assignment is not acceptable. After a step accepted only at the halving limit, the
/// following steps double until the grid point is reached (accepted flagged if still
/// unclear), so a persistent ambiguity costs `O(max_halvings)` steps, not `2^max`.
///
/// `efforts` lists the solver's tiers, cheapest first (`[Effort::Robust]` for a solver
/// with one tier): steps are tried and halved with the first tier; where a step would be
/// accepted flagged (at the halving limit), the branches that are not acceptable are solved
/// again, one by one, with the next tiers first.
///
/// `stop` is asked before each step, with the last accepted step's parameter: once it says
/// so, the continuation ends there (a budget of work; the steps so far are those of an
/// unstopped run). It may also report progress.
pub fn continuation<E: Clone + Regime>(
    grid: &[f64],
    first: Vec<Root<E>>,
    t: &TrackingSettings,
    floor: f64,
    efforts: &[Effort],
    solve: &mut Solver<'_, E>,
    stop: &dyn Fn(f64) -> bool,
) -> Vec<Step<E>> {
    assert!(!efforts.is_empty(), "continuation: at least one effort");
    let flagged = vec![false; first.len()];
    let mut steps = vec![Step { s: grid[0], roots: first, flagged }];
    'grid: for &target in &grid[1..] {
        let mut forced_h: Option<f64> = None;
        while steps[steps.len() - 1].s != target {
            if stop(steps[steps.len() - 1].s) {
                break 'grid;
            }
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
                let mut roots = solve(s, &preds, None, efforts[0]);
                // The budget is asked again after each trial (one trial can cost many
                // solves): the trial is dropped and the continuation ends at the last step.
                if stop(s0) {
                    break 'grid;
                }
                let last = &steps[steps.len() - 1].roots;
                let mut branch_ok = acceptable(last, &roots, &preds, floor, t);
                // The next tiers only where the step would otherwise be accepted flagged:
                // a shorter step mends what a poor prediction spoils (the cheap tier from a
                // better start), the costlier tier what the cheap one cannot resolve.
                let last_chance = halvings >= t.max_halvings || forced_h.is_some();
                for &effort in efforts[1..].iter().filter(|_| last_chance) {
                    if branch_ok.iter().all(|&o| o) {
                        break;
                    }
                    for b in (0..roots.len()).filter(|&b| !branch_ok[b]) {
                        roots[b] = solve(s, &preds, Some(b), effort).swap_remove(b);
                        if stop(s0) {
                            break 'grid;
                        }
                    }
                    branch_ok = acceptable(last, &roots, &preds, floor, t);
                }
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

/// Interpolated predictions between two accepted steps (vectors from the nearer one).
pub(crate) fn interpolate<E: Regime>(a: &Step<E>, b: &Step<E>, s: f64) -> Vec<Pred> {
    let t = (s - a.s) / (b.s - a.s);
    a.roots
        .iter()
        .zip(&b.roots)
        .map(|(ra, rb)| Pred {
            value: ra.value + (rb.value - ra.value) * t,
            vector: if t < 0.5 { ra.vector.clone() } else { rb.vector.clone() },
            movement: None,
            last_regime: if t < 0.5 { ra.extra.regime(ra.value) } else { rb.extra.regime(rb.value) },
        })
        .collect()
}

#[cfg(test)]
mod tests {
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

    /// A step is benign only with one branch marked and that branch at `g ≤ −0.1` at both
    /// ends: two marked branches may have swapped labels, a lightly damped one may cross.
    #[test]
    fn only_a_lone_well_damped_branch_makes_an_ambiguous_step_benign() {
        let p = |g: f64, t: Tracking| (1.0, 1.0, 1.0, g, t, if g.is_finite() { 0.5 * g } else { -3.0 });
        let (c, a) = (Tracking::Clear, Tracking::Ambiguous);
        let steps = |other: Vec<StepPoint>| {
            ambiguous_steps([("one", vec![p(-3.0, c), p(f64::NEG_INFINITY, a)]), ("two", other)].into_iter())
        };
        let lone = steps(vec![p(-0.01, c), p(-0.01, c)]);
        assert_eq!(lone.iter().map(|s| (s.branch.as_str(), s.damped)).collect::<Vec<_>>(), [("one", true)]);
        let pair = steps(vec![p(-0.5, c), p(-0.5, a)]);
        assert!(pair.len() == 2 && pair.iter().all(|s| !s.damped), "{pair:?}");
        let light = ambiguous_steps([("one", vec![p(-0.05, c), p(-3.0, a)])].into_iter());
        assert!(!light[0].damped && !well_damped(f64::NAN, -1.0) && well_damped(-0.1, f64::NEG_INFINITY));
        // A real root is judged against the branch's starting frequency (1 here): -3 1/s is
        // g = -6, well damped; -0.01 1/s is g = -0.02, not; a rigid-body branch never is.
        let real = |re: f64| (1.0, 1.0, 0.0, f64::NEG_INFINITY, a, re);
        let judged = |re: f64| ambiguous_steps([("one", vec![p(-3.0, c), real(re)])].into_iter())[0].damped;
        assert!(judged(-3.0) && !judged(-0.01));
        assert!(judged_g(f64::NEG_INFINITY, -3.0, 0.0).is_nan());
    }
}
