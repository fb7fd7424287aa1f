//! Levenberg–Marquardt for the fit: the minimum-state problem in `(D, E)` at fixed roots,
//! in `(D, E, ln γ)` together, or in `(D, ln γ)` with `E` eliminated (variable projection,
//! [`ProjectedMs`]), and Roger's problem in `ln γ` by variable projection.
//!
//! **The residuals.** Term `(i, j)` with constraint pattern `p` has the weighted residual
//! `r_ij = w_ij (β_ij + B_p(γ) c_ij)` over the `2 n_k` real and imaginary parts of the
//! tables (module docs of `fit`): `β_ij = diag(w_l) b_ij` does not depend on the roots,
//! column `m` of `B_p` depends on `γ_m` alone. With `c_ij,m = D_im E_mj` the Jacobian of
//! `r_ij` has three `2 n_k × n_L` blocks, `w B_p diag(E_:j)` (in `D_i:`), `w B_p diag(D_i:)`
//! (in `E_:j`) and `w B'_p diag(c_ij)` (in `x = ln γ`, `B'_p = ∂B_p/∂x`), so the Gauss–Newton
//! matrix `Jᵀ J` is assembled from three `n_L × n_L` Gram matrices per pattern,
//! `G = B_pᵀ B_p`, `H = B_pᵀ B'_p`, `K = B'_pᵀ B'_p`, scaled term by term: a few `n_L²`
//! operations per term, no `2 n_k`-row Jacobian is ever formed.
//!
//! **Roger** (free `c_ij` per term): for fixed roots every `c_ij` is its own linear least
//! squares, so the cost is a function of `x` alone (variable projection, Golub and Pereyra
//! 1973). Its Gauss–Newton matrix in Kaufman's simplification (BIT 15, 1975) is
//! `Σ w² diag(c) (K − Hᵀ G⁻¹ H) diag(c)` and its gradient `Σ w diag(c) B'ᵀ r` (the part
//! through `c` vanishes at the inner optimum).
//!
//! **The iteration** (Nielsen's damping update, Madsen, Nielsen and Tingleff, "Methods
//! for non-linear least squares problems", 2004, §3.2): solve
//! `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀ r` by Cholesky, accept the step when it lowers the cost.
//! Roots stay inside their bounds (a root at a bound whose step points out is held
//! there for the step, the others are clipped) and at least the minimum separation apart
//! (a step that would bring two closer is shortened). After every accepted minimum-state
//! step the scaling freedom `D → D S`, `E → S⁻¹ E` is fixed by unit rows of `E`.

use crate::problem::{Problem, Projected};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};

/// Relative tolerance in `ln γ` within which a root counts as at a bound or at the
/// minimum separation (0.1 % in `γ`: finer placement does not change a fit measurably).
pub(crate) const AT_BOUND_TOLERANCE: f64 = 1e-3;

/// The lag basis of every constraint pattern at one set of roots.
pub(crate) struct Basis {
    /// `2 n_k`.
    rows: usize,
    /// `B_p`, column-major (`b[p][m * rows + row]`).
    b: Vec<Vec<f64>>,
    /// `∂B_p/∂ ln γ`, same layout.
    db: Vec<Vec<f64>>,
    /// `G = BᵀB`, `H = BᵀB'`, `K = B'ᵀB'`, `n_L × n_L` row-major per pattern.
    g: Vec<Vec<f64>>,
    h: Vec<Vec<f64>>,
    k: Vec<Vec<f64>>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Basis {
    pub(crate) fn new(problem: &Problem<'_>, gamma: &[f64]) -> Basis {
        let nl = gamma.len();
        let rows = 2 * problem.data.n_tables();
        let np = problem.patterns.len();
        let (mut b, mut db, mut g, mut h, mut k) = (vec![], vec![], vec![], vec![], vec![]);
        for p in 0..np {
            let mut bp = vec![0.0; rows * nl];
            let mut dbp = vec![0.0; rows * nl];
            for m in 0..nl {
                for row in 0..rows {
                    let (v, d) = problem.basis_entry(p, row, gamma[m]);
                    bp[m * rows + row] = v;
                    dbp[m * rows + row] = d;
                }
            }
            let gram = |x: &[f64], y: &[f64]| -> Vec<f64> {
                (0..nl * nl)
                    .map(|ab| {
                        dot(&x[(ab / nl) * rows..(ab / nl + 1) * rows], &y[(ab % nl) * rows..(ab % nl + 1) * rows])
                    })
                    .collect()
            };
            g.push(gram(&bp, &bp));
            h.push(gram(&bp, &dbp));
            k.push(gram(&dbp, &dbp));
            b.push(bp);
            db.push(dbp);
        }
        Basis { rows, b, db, g, h, k }
    }
}

/// Limits of the roots in `x = ln γ`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RootBox {
    pub lo: f64,
    pub hi: f64,
    /// Smallest separation `x_b − x_a` of two roots.
    pub sep: f64,
}

impl RootBox {
    /// Indices of roots within [`AT_BOUND_TOLERANCE`] of a bound or of the minimum
    /// separation from another root.
    pub(crate) fn at_bound(&self, x: &[f64]) -> Vec<usize> {
        (0..x.len())
            .filter(|&m| {
                x[m] - self.lo <= AT_BOUND_TOLERANCE
                    || self.hi - x[m] <= AT_BOUND_TOLERANCE
                    || (0..x.len()).any(|o| o != m && (x[m] - x[o]).abs() - self.sep <= AT_BOUND_TOLERANCE)
            })
            .collect()
    }
}

/// Limits and tolerance of one Levenberg–Marquardt run.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Control {
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by at most `tolerance` times the cost
    /// (with the damping small, or twice in a row).
    pub tolerance: f64,
    /// Costs at or below this are round-off: stop.
    pub floor: f64,
    /// Also stop when the last [`WINDOW`] accepted steps together lowered the cost by at
    /// most this fraction of it (a search crawling along a flat valley); 0 for never.
    pub stall: f64,
}

/// The number of accepted steps [`Control::stall`] looks back over.
pub(crate) const WINDOW: usize = 25;

/// How a run ended.
pub(crate) struct Outcome {
    pub cost: f64,
    pub iterations: usize,
    pub evaluations: usize,
    pub converged: bool,
    pub history: Vec<f64>,
}

/// A least-squares problem in the parameters `p` for [`run`].
trait Objective {
    fn n_params(&self) -> usize;
    /// Where the roots `x = ln γ` sit in `p`, if they are free.
    fn roots(&self) -> Option<(usize, RootBox)>;
    /// The cost `‖r‖²` at `p`.
    fn cost(&mut self, p: &[f64]) -> f64;
    /// `JᵀJ` into `n` and `Jᵀr` into `g` at `p`; returns the cost.
    fn normal(&mut self, p: &[f64], n: &mut Mat<f64>, g: &mut [f64]) -> f64;
    /// After an accepted step: fix a gauge freedom (same cost).
    fn after_step(&self, _p: &mut [f64]) {}
}

/// Largest damping before the run gives up on finding a lower cost: the point is
/// stationary to round-off (or held by a bound).
const MAX_DAMPING: f64 = 1e16;

fn run(obj: &mut dyn Objective, p: &mut Vec<f64>, ctl: Control, progress: &mut dyn FnMut(usize, f64)) -> Outcome {
    let np = obj.n_params();
    let mut n = Mat::<f64>::zeros(np, np);
    let mut g = vec![0.0; np];
    let mut f = obj.normal(p, &mut n, &mut g);
    let mut history = vec![f];
    let mut evaluations = 1;
    let mut lambda = 1e-3;
    let mut nu = 2.0;
    let mut small = 0;
    let mut iterations = 0;
    let mut converged = f <= ctl.floor;
    let mut fresh = true;
    let mut trial = p.clone();
    while !converged && iterations < ctl.max_iterations {
        iterations += 1;
        if !fresh {
            // (The cost recomputed at the accepted, renormalized point can differ from the
            // accepted one by round-off, so a recorded cost can repeat to the last digit.)
            f = obj.normal(p, &mut n, &mut g);
            fresh = true;
        }
        let dmax = (0..np).map(|k| n[(k, k)]).fold(0.0, f64::max);
        if dmax == 0.0 || !dmax.is_finite() {
            // No parameter moves the residual (or it overflowed): nothing to do.
            converged = dmax == 0.0;
            break;
        }
        let mut accepted = false;
        while lambda <= MAX_DAMPING {
            let Some(delta) = constrained_step(obj.roots(), p, &n, &g, lambda, dmax) else {
                lambda *= nu;
                nu *= 2.0;
                continue;
            };
            // Predicted decrease of ‖r + J δ‖²: −2 gᵀδ − δᵀ N δ.
            let nd: f64 = (0..np).map(|r| delta[r] * (0..np).map(|c| n[(r, c)] * delta[c]).sum::<f64>()).sum();
            let pred = -2.0 * dot(&g, &delta) - nd;
            trial.iter_mut().zip(p.iter().zip(&delta)).for_each(|(t, (a, d))| *t = a + d);
            let f_new = obj.cost(&trial);
            evaluations += 1;
            if f_new.is_finite() && f_new < f && pred > 0.0 {
                let rho = (f - f_new) / pred;
                lambda *= (1.0 / 3.0f64).max(1.0 - (2.0 * rho - 1.0).powi(3));
                nu = 2.0;
                let rel = (f - f_new) / f_new.max(f64::MIN_POSITIVE);
                obj.after_step(&mut trial);
                std::mem::swap(p, &mut trial);
                f = f_new;
                history.push(f);
                fresh = false;
                accepted = true;
                if f <= ctl.floor {
                    converged = true;
                } else if rel <= ctl.tolerance {
                    small += 1;
                    converged = lambda < 1.0 || small >= 2;
                } else {
                    small = 0;
                }
                let h = history.len();
                if h > WINDOW && history[h - 1 - WINDOW] - f <= ctl.stall * f {
                    converged = true;
                }
                break;
            }
            lambda *= nu;
            nu *= 2.0;
        }
        progress(iterations, f);
        if !accepted {
            // No damping finds a lower cost: stationary to round-off, or held by a bound.
            converged = true;
        }
    }
    Outcome { cost: f, iterations, evaluations, converged, history }
}

/// Solves `(N + λ diag(N)) δ = −g` with the parameters `map`ped onto reduced ones
/// (`None`: held at zero; several parameters on one index: moved together).
fn reduced_solve(n: &Mat<f64>, g: &[f64], lambda: f64, dmax: f64, map: &[Option<usize>]) -> Option<Vec<f64>> {
    let np = g.len();
    let nr = map.iter().flatten().max().map_or(0, |m| m + 1);
    let mut a = Mat::<f64>::zeros(nr, nr);
    let mut rhs = Mat::<f64>::zeros(nr, 1);
    for r in 0..np {
        let Some(ri) = map[r] else { continue };
        rhs[(ri, 0)] -= g[r];
        a[(ri, ri)] += lambda * n[(r, r)].max(1e-12 * dmax);
        for c in 0..np {
            if let Some(ci) = map[c] {
                a[(ri, ci)] += n[(r, c)];
            }
        }
    }
    let step = a.llt(Side::Lower).ok()?.solve(&rhs);
    let delta: Vec<f64> = map.iter().map(|m| m.map_or(0.0, |i| step[(i, 0)])).collect();
    delta.iter().all(|d| d.is_finite()).then_some(delta)
}

/// The damped step at `p`, kept feasible for the roots (an active-set method): a root at a
/// bound whose step points out is held there, and two neighbouring roots at the minimum
/// separation whose step would bring them closer are moved together (tied), the step
/// solved again each time; then roots are clipped to the bounds, and a step that would
/// bring two other roots closer than the separation is shortened to where the first pair
/// reaches it. `None` when the damped matrix is not positive definite.
fn constrained_step(
    roots: Option<(usize, RootBox)>,
    p: &[f64],
    n: &Mat<f64>,
    g: &[f64],
    lambda: f64,
    dmax: f64,
) -> Option<Vec<f64>> {
    let np = g.len();
    let mut map: Vec<Option<usize>> = (0..np).map(Some).collect();
    let renumber = |map: &mut Vec<Option<usize>>| {
        let mut ids: Vec<usize> = map.iter().flatten().copied().collect();
        ids.sort_unstable();
        ids.dedup();
        for m in map.iter_mut().flatten() {
            *m = ids.binary_search(m).unwrap_or(0);
        }
    };
    renumber(&mut map);
    let Some((off, rb)) = roots else {
        return reduced_solve(n, g, lambda, dmax, &map);
    };
    // Neighbouring roots (in increasing order) and whether they are at the separation.
    let mut order: Vec<usize> = (off..np).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let at_wall = |a: usize, b: usize| p[b] - p[a] <= rb.sep * (1.0 + 1e-9) + 1e-12;
    for _ in 0..=2 * (np - off) {
        let mut delta = reduced_solve(n, g, lambda, dmax, &map)?;
        let mut tied_more = false;
        for m in off..np {
            if map[m].is_some() && ((p[m] <= rb.lo && delta[m] < 0.0) || (p[m] >= rb.hi && delta[m] > 0.0)) {
                // Hold it, and whatever is tied to it.
                let old = map[m];
                map.iter_mut().filter(|x| **x == old).for_each(|x| *x = None);
                tied_more = true;
            }
        }
        for w in order.windows(2) {
            let (a, b) = (w[0], w[1]);
            if at_wall(a, b) && delta[b] < delta[a] && map[a] != map[b] {
                // Tie b to a (held roots stay held: tie the other one to it).
                let target = map[a].or(map[b]);
                let old = [map[a], map[b]];
                for m in map.iter_mut() {
                    if old.contains(m) {
                        *m = target;
                    }
                }
                tied_more = true;
            }
        }
        if tied_more {
            renumber(&mut map);
            continue;
        }
        for m in off..np {
            // Clip to the bounds, and snap a root that lands within 1e-9 of one onto it
            // (so that the next step can hold it there instead of crawling towards it).
            let mut x = (p[m] + delta[m]).clamp(rb.lo, rb.hi);
            if x - rb.lo < 1e-9 {
                x = rb.lo;
            } else if rb.hi - x < 1e-9 {
                x = rb.hi;
            }
            delta[m] = x - p[m];
        }
        // Shorten to the first pair that would come closer than the separation.
        let mut t: f64 = 1.0;
        for w in order.windows(2) {
            let (a, b) = (w[0], w[1]);
            let gap = p[b] - p[a];
            let closing = delta[a] - delta[b];
            if closing > 0.0 && gap - closing < rb.sep {
                t = t.min(((gap - rb.sep) / closing).max(0.0));
            }
        }
        delta.iter_mut().for_each(|d| *d *= t);
        return Some(delta);
    }
    None
}

/// The minimum-state problem in `p = [D (row-major) | E (by column) | x]`.
struct MinimumState<'p, 'a> {
    problem: &'p Problem<'a>,
    beta: &'p [f64],
    nl: usize,
    /// The roots when fixed; `None` when they are parameters.
    fixed: Option<(Vec<f64>, Basis)>,
    bounds: RootBox,
    r: Vec<f64>,
}

impl MinimumState<'_, '_> {
    fn offsets(&self) -> (usize, usize) {
        let (ns, nq) = (self.problem.data.n_modes(), self.problem.data.n_columns());
        (ns * self.nl, (ns + nq) * self.nl)
    }

    /// Visits every term with its `c` and residual; returns the cost.
    fn terms(&mut self, p: &[f64], mut visit: impl FnMut(usize, usize, &[f64], &[f64], &Basis, usize)) -> f64 {
        let (ns, nq, nl) = (self.problem.data.n_modes(), self.problem.data.n_columns(), self.nl);
        let (eo, xo) = self.offsets();
        let owned;
        let basis = match &self.fixed {
            Some((_, b)) => b,
            None => {
                let gamma: Vec<f64> = p[xo..xo + nl].iter().map(|x| x.exp()).collect();
                owned = Basis::new(self.problem, &gamma);
                &owned
            }
        };
        let rows = basis.rows;
        let mut c = vec![0.0; nl];
        let mut cost = 0.0;
        for i in 0..ns {
            for j in 0..nq {
                let t = i * nq + j;
                let pat = self.problem.pattern_of[t];
                let w = self.problem.w.term(nq, i, j);
                for m in 0..nl {
                    c[m] = p[i * nl + m] * p[eo + j * nl + m];
                }
                let bp = &basis.b[pat];
                let beta = &self.beta[t * rows..(t + 1) * rows];
                for row in 0..rows {
                    let mut v = beta[row];
                    for m in 0..nl {
                        v += bp[m * rows + row] * c[m];
                    }
                    self.r[row] = w * v;
                }
                cost += dot(&self.r[..rows], &self.r[..rows]);
                visit(i, j, &c, &self.r[..rows], basis, pat);
            }
        }
        cost
    }
}

impl Objective for MinimumState<'_, '_> {
    fn n_params(&self) -> usize {
        let (_, xo) = self.offsets();
        xo + if self.fixed.is_some() { 0 } else { self.nl }
    }

    fn roots(&self) -> Option<(usize, RootBox)> {
        if self.fixed.is_some() { None } else { Some((self.offsets().1, self.bounds)) }
    }

    fn cost(&mut self, p: &[f64]) -> f64 {
        self.terms(p, |_, _, _, _, _, _| {})
    }

    fn normal(&mut self, p: &[f64], n: &mut Mat<f64>, g: &mut [f64]) -> f64 {
        let nl = self.nl;
        let nq = self.problem.data.n_columns();
        let (eo, xo) = self.offsets();
        let free = self.fixed.is_none();
        n.fill(0.0);
        g.iter_mut().for_each(|v| *v = 0.0);
        let problem = self.problem;
        let mut u = vec![0.0; nl];
        let mut v = vec![0.0; nl];
        self.terms(p, |i, j, c, r, basis, pat| {
            let w = problem.w.term(nq, i, j);
            let rows = basis.rows;
            for m in 0..nl {
                u[m] = dot(&basis.b[pat][m * rows..(m + 1) * rows], r);
                if free {
                    v[m] = dot(&basis.db[pat][m * rows..(m + 1) * rows], r);
                }
            }
            let (gp, hp, kp) = (&basis.g[pat], &basis.h[pat], &basis.k[pat]);
            let w2 = w * w;
            let d = |m: usize| p[i * nl + m];
            let e = |m: usize| p[eo + j * nl + m];
            for a in 0..nl {
                let (da, ea) = (i * nl + a, eo + j * nl + a);
                g[da] += w * e(a) * u[a];
                g[ea] += w * d(a) * u[a];
                for b in 0..nl {
                    let (db, eb) = (i * nl + b, eo + j * nl + b);
                    let gab = w2 * gp[a * nl + b];
                    n[(da, db)] += e(a) * gab * e(b);
                    n[(ea, eb)] += d(a) * gab * d(b);
                    n[(da, eb)] += e(a) * gab * d(b);
                    n[(eb, da)] += e(a) * gab * d(b);
                }
                if free {
                    let xa = xo + a;
                    g[xa] += w * c[a] * v[a];
                    for b in 0..nl {
                        let xb = xo + b;
                        let hab = w2 * hp[a * nl + b] * c[b];
                        let (da, ea) = (i * nl + a, eo + j * nl + a);
                        n[(da, xb)] += e(a) * hab;
                        n[(xb, da)] += e(a) * hab;
                        n[(ea, xb)] += d(a) * hab;
                        n[(xb, ea)] += d(a) * hab;
                        n[(xa, xb)] += w2 * c[a] * kp[a * nl + b] * c[b];
                    }
                }
            }
        })
    }

    fn after_step(&self, p: &mut [f64]) {
        self.normalize(p);
    }
}

impl MinimumState<'_, '_> {
    fn normalize(&self, p: &mut [f64]) {
        let (ns, nq, nl) = (self.problem.data.n_modes(), self.problem.data.n_columns(), self.nl);
        let (eo, _) = self.offsets();
        for m in 0..nl {
            let s = (0..nq).map(|j| p[eo + j * nl + m].powi(2)).sum::<f64>().sqrt();
            if s > 0.0 && s.is_finite() {
                (0..nq).for_each(|j| p[eo + j * nl + m] /= s);
                (0..ns).for_each(|i| p[i * nl + m] *= s);
            }
        }
    }
}

/// The roots a search ended at (`x = ln γ`, from the `given` γ), in increasing order: the
/// permutation, the roots and their `ln γ`. A root the search did not move keeps its given
/// value (`exp(ln γ)` can differ from it by an ulp).
fn sorted_roots(x: &[f64], given: &[f64]) -> (Vec<usize>, Vec<f64>, Vec<f64>) {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let gamma = order.iter().map(|&m| if x[m] == given[m].ln() { given[m] } else { x[m].exp() }).collect();
    let xs = order.iter().map(|&m| x[m]).collect();
    (order, gamma, xs)
}

/// A minimum-state solution.
pub(crate) struct MsSolution {
    /// The roots, sorted increasing.
    pub gamma: Vec<f64>,
    pub D: Vec<Vec<f64>>,
    pub E: Vec<Vec<f64>>,
    pub outcome: Outcome,
    pub at_bound: Vec<usize>,
}

/// Levenberg–Marquardt on the minimum-state problem from `(gamma, D, E)`; the roots move
/// when `bounds` is given, within it.
pub(crate) fn minimum_state(
    problem: &Problem<'_>,
    gamma: &[f64],
    D: &[Vec<f64>],
    E: &[Vec<f64>],
    bounds: Option<RootBox>,
    ctl: Control,
    progress: &mut dyn FnMut(usize, f64),
) -> MsSolution {
    let (ns, nq, nl) = (problem.data.n_modes(), problem.data.n_columns(), gamma.len());
    let beta = problem.beta();
    let fixed = match bounds {
        Some(_) => None,
        None => Some((gamma.to_vec(), Basis::new(problem, gamma))),
    };
    let mut obj = MinimumState {
        problem,
        beta: &beta,
        nl,
        fixed,
        bounds: bounds.unwrap_or(RootBox { lo: f64::NEG_INFINITY, hi: f64::INFINITY, sep: 0.0 }),
        r: vec![0.0; 2 * problem.data.n_tables()],
    };
    let (eo, xo) = obj.offsets();
    let mut p = vec![0.0; obj.n_params()];
    for i in 0..ns {
        p[i * nl..(i + 1) * nl].copy_from_slice(&D[i]);
    }
    for j in 0..nq {
        for m in 0..nl {
            p[eo + j * nl + m] = E[m][j];
        }
    }
    if bounds.is_some() {
        for m in 0..nl {
            p[xo + m] = gamma[m].ln();
        }
    }
    obj.normalize(&mut p);
    let outcome = run(&mut obj, &mut p, ctl, progress);
    let (order, gamma_sorted, at_bound) = match bounds {
        Some(rb) => {
            let (order, g, xs) = sorted_roots(&p[xo..xo + nl], gamma);
            (order, g, rb.at_bound(&xs))
        }
        None => ((0..nl).collect(), gamma.to_vec(), Vec::new()),
    };
    let D = (0..ns).map(|i| order.iter().map(|&m| p[i * nl + m]).collect()).collect();
    let E = order.iter().map(|&m| (0..nq).map(|j| p[eo + j * nl + m]).collect()).collect();
    MsSolution { gamma: gamma_sorted, D, E, outcome, at_bound }
}

/// Roger's problem in `p = x = ln γ` (variable projection).
struct Roger<'p, 'a> {
    problem: &'p Problem<'a>,
    beta: &'p [f64],
    bounds: RootBox,
    nl: usize,
}

impl Roger<'_, '_> {
    fn solve(&self, x: &[f64]) -> (Vec<f64>, Projected, f64) {
        let gamma: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let proj = self.problem.project(&gamma);
        let (c, cost) = self.problem.roger(&proj);
        (c, proj, cost)
    }
}

impl Objective for Roger<'_, '_> {
    fn n_params(&self) -> usize {
        self.nl
    }

    fn roots(&self) -> Option<(usize, RootBox)> {
        Some((0, self.bounds))
    }

    fn cost(&mut self, p: &[f64]) -> f64 {
        self.solve(p).2
    }

    fn normal(&mut self, p: &[f64], n: &mut Mat<f64>, g: &mut [f64]) -> f64 {
        let nl = p.len();
        let (ns, nq) = (self.problem.data.n_modes(), self.problem.data.n_columns());
        let (c, _, cost) = self.solve(p);
        let gamma: Vec<f64> = p.iter().map(|v| v.exp()).collect();
        let basis = Basis::new(self.problem, &gamma);
        let rows = basis.rows;
        // M_p = K − Hᵀ G⁻¹ H per pattern (Kaufman).
        let mpat: Vec<Vec<f64>> = (0..basis.g.len())
            .map(|pat| {
                let gm = Mat::<f64>::from_fn(nl, nl, |a, b| basis.g[pat][a * nl + b]);
                let hm = Mat::<f64>::from_fn(nl, nl, |a, b| basis.h[pat][a * nl + b]);
                let ginv_h = match gm.llt(Side::Lower) {
                    Ok(l) => l.solve(&hm),
                    Err(_) => Mat::<f64>::zeros(nl, nl),
                };
                (0..nl * nl)
                    .map(|ab| {
                        let (a, b) = (ab / nl, ab % nl);
                        basis.k[pat][ab] - (0..nl).map(|q| hm[(q, a)] * ginv_h[(q, b)]).sum::<f64>()
                    })
                    .collect()
            })
            .collect();
        n.fill(0.0);
        g.iter_mut().for_each(|v| *v = 0.0);
        let mut r = vec![0.0; rows];
        for i in 0..ns {
            for j in 0..nq {
                let t = i * nq + j;
                let pat = self.problem.pattern_of[t];
                let w = self.problem.w.term(nq, i, j);
                let ct = &c[t * nl..(t + 1) * nl];
                let beta = &self.beta[t * rows..(t + 1) * rows];
                for row in 0..rows {
                    r[row] = w * (beta[row] + (0..nl).map(|m| basis.b[pat][m * rows + row] * ct[m]).sum::<f64>());
                }
                for a in 0..nl {
                    g[a] += w * ct[a] * dot(&basis.db[pat][a * rows..(a + 1) * rows], &r);
                    for b in 0..nl {
                        n[(a, b)] += w * w * ct[a] * mpat[pat][a * nl + b] * ct[b];
                    }
                }
            }
        }
        cost
    }
}

/// Variable-projection Levenberg–Marquardt on Roger's roots from `gamma`; returns the
/// roots sorted increasing, the outcome and the roots at a bound.
pub(crate) fn roger_roots(
    problem: &Problem<'_>,
    gamma: &[f64],
    bounds: RootBox,
    ctl: Control,
    progress: &mut dyn FnMut(usize, f64),
) -> (Vec<f64>, Outcome, Vec<usize>) {
    let beta = problem.beta();
    let mut obj = Roger { problem, beta: &beta, bounds, nl: gamma.len() };
    let mut p: Vec<f64> = gamma.iter().map(|g| g.ln()).collect();
    let outcome = run(&mut obj, &mut p, ctl, progress);
    let (_, roots, xs) = sorted_roots(&p, gamma);
    (roots, outcome, bounds.at_bound(&xs))
}

/// The minimum-state problem with `E` eliminated (variable projection): parameters
/// `p = [D (row-major) | x]`, each column `E_:j` the exact least squares at `(D, x)`.
///
/// Column `j`'s residual is `r_j = β_j + A_j E_j` with `A_j` the `n_s 2 n_k × n_L` matrix
/// whose block `i` is `w_ij B_p diag(D_i:)`; Kaufman's Jacobian is `P⊥_j (∂A_j/∂θ) E_j`, so
/// `JᵀJ = Σ_j (∂A_j E_j)ᵀ(∂A_j E_j) − Y_jᵀ Y_j` with `Y_j = Q_jᵀ ∂A_j E_j` (`Q_j` an
/// orthonormal basis of `A_j`): the first part from the Gram matrices as in the joint
/// problem, the second `n_L` rows per column. The gradient is `(∂A E)ᵀ r` (`r ⊥ A_j`).
struct ProjectedMs<'p, 'a> {
    problem: &'p Problem<'a>,
    beta: &'p [f64],
    nl: usize,
    bounds: RootBox,
}

impl ProjectedMs<'_, '_> {
    fn split(&self, p: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
        let (ns, nl) = (self.problem.data.n_modes(), self.nl);
        let D = (0..ns).map(|i| p[i * nl..(i + 1) * nl].to_vec()).collect();
        let gamma = p[ns * nl..].iter().map(|x| x.exp()).collect();
        (D, gamma)
    }

    /// Every column's `E` at `p`, and the cost.
    fn solve_e(&self, p: &[f64]) -> (Vec<Vec<f64>>, f64) {
        let (ns, nq, nl) = (self.problem.data.n_modes(), self.problem.data.n_columns(), self.nl);
        let (D, gamma) = self.split(p);
        let proj = self.problem.project(&gamma);
        let mut E = vec![vec![0.0; nq]; nl];
        let mut ws = crate::lstsq::Workspace::new(ns * nl, nl);
        let cost = self.problem.e_step(&proj, &D, &mut E, &mut ws);
        (E, cost)
    }
}

impl Objective for ProjectedMs<'_, '_> {
    fn n_params(&self) -> usize {
        (self.problem.data.n_modes() + 1) * self.nl
    }

    fn roots(&self) -> Option<(usize, RootBox)> {
        Some((self.problem.data.n_modes() * self.nl, self.bounds))
    }

    fn cost(&mut self, p: &[f64]) -> f64 {
        self.solve_e(p).1
    }

    fn normal(&mut self, p: &[f64], n: &mut Mat<f64>, g: &mut [f64]) -> f64 {
        let (ns, nq, nl) = (self.problem.data.n_modes(), self.problem.data.n_columns(), self.nl);
        let (D, gamma) = self.split(p);
        let (E, cost) = self.solve_e(p);
        let basis = Basis::new(self.problem, &gamma);
        let rows = basis.rows;
        let xo = ns * nl;
        let np = self.n_params();
        n.fill(0.0);
        g.iter_mut().for_each(|v| *v = 0.0);
        let mut r = vec![0.0; rows];
        let mut y = Mat::<f64>::zeros(nl, np);
        for j in 0..nq {
            let a = Mat::<f64>::from_fn(ns * rows, nl, |row, m| {
                let i = row / rows;
                let t = i * nq + j;
                self.problem.w.term(nq, i, j) * basis.b[self.problem.pattern_of[t]][m * rows + row % rows] * D[i][m]
            });
            let q = a.qr().compute_thin_Q();
            y.fill(0.0);
            for i in 0..ns {
                let t = i * nq + j;
                let pat = self.problem.pattern_of[t];
                let w = self.problem.w.term(nq, i, j);
                let (bp, dbp) = (&basis.b[pat], &basis.db[pat]);
                let c: Vec<f64> = (0..nl).map(|m| D[i][m] * E[m][j]).collect();
                let beta = &self.beta[t * rows..(t + 1) * rows];
                for row in 0..rows {
                    r[row] = w * (beta[row] + (0..nl).map(|m| bp[m * rows + row] * c[m]).sum::<f64>());
                }
                let (gp, hp, kp) = (&basis.g[pat], &basis.h[pat], &basis.k[pat]);
                let w2 = w * w;
                for a in 0..nl {
                    let ua = dot(&bp[a * rows..(a + 1) * rows], &r);
                    let va = dot(&dbp[a * rows..(a + 1) * rows], &r);
                    g[i * nl + a] += w * E[a][j] * ua;
                    g[xo + a] += w * c[a] * va;
                    for b in 0..nl {
                        let dd = w2 * E[a][j] * gp[a * nl + b] * E[b][j];
                        n[(i * nl + a, i * nl + b)] += dd;
                        let dx = w2 * E[a][j] * hp[a * nl + b] * c[b];
                        n[(i * nl + a, xo + b)] += dx;
                        n[(xo + b, i * nl + a)] += dx;
                        n[(xo + a, xo + b)] += w2 * c[a] * kp[a * nl + b] * c[b];
                    }
                    // Y = Qᵀ ∂A E, block i of Q against B_a and B'_a.
                    for k in 0..nl {
                        let (mut sb, mut sd) = (0.0, 0.0);
                        for row in 0..rows {
                            let qv = q[(i * rows + row, k)];
                            sb += qv * bp[a * rows + row];
                            sd += qv * dbp[a * rows + row];
                        }
                        y[(k, i * nl + a)] += w * E[a][j] * sb;
                        y[(k, xo + a)] += w * c[a] * sd;
                    }
                }
            }
            for c1 in 0..np {
                for c2 in 0..np {
                    let s: f64 = (0..nl).map(|k| y[(k, c1)] * y[(k, c2)]).sum();
                    n[(c1, c2)] -= s;
                }
            }
        }
        cost
    }

    fn after_step(&self, p: &mut [f64]) {
        // The scale of each column of D is free (E takes the inverse): unit columns.
        let (ns, nl) = (self.problem.data.n_modes(), self.nl);
        for m in 0..nl {
            let s = (0..ns).map(|i| p[i * nl + m].powi(2)).sum::<f64>().sqrt();
            if s > 0.0 && s.is_finite() {
                (0..ns).for_each(|i| p[i * nl + m] /= s);
            }
        }
    }
}

/// The root search by variable projection ([`ProjectedMs`]) from `(gamma, D)`.
pub(crate) fn minimum_state_projected(
    problem: &Problem<'_>,
    gamma: &[f64],
    D: &[Vec<f64>],
    bounds: RootBox,
    ctl: Control,
    progress: &mut dyn FnMut(usize, f64),
) -> MsSolution {
    let (ns, nl) = (problem.data.n_modes(), gamma.len());
    let beta = problem.beta();
    let mut obj = ProjectedMs { problem, beta: &beta, nl, bounds };
    let mut p = vec![0.0; obj.n_params()];
    for i in 0..ns {
        p[i * nl..(i + 1) * nl].copy_from_slice(&D[i]);
    }
    for m in 0..nl {
        p[ns * nl + m] = gamma[m].ln();
    }
    obj.after_step(&mut p);
    let outcome = run(&mut obj, &mut p, ctl, progress);
    let (E, _) = obj.solve_e(&p);
    let (order, gamma_sorted, xs) = sorted_roots(&p[ns * nl..], gamma);
    let D = (0..ns).map(|i| order.iter().map(|&m| p[i * nl + m]).collect()).collect();
    let nq = problem.data.n_columns();
    let mut E: Vec<Vec<f64>> = order.iter().map(|&m| E[m].clone()).collect();
    // Unit rows of E, as every other path returns (D takes the scale).
    let mut D: Vec<Vec<f64>> = D;
    for m in 0..nl {
        let s = (0..nq).map(|j| E[m][j].powi(2)).sum::<f64>().sqrt();
        if s > 0.0 && s.is_finite() {
            E[m].iter_mut().for_each(|v| *v /= s);
            D.iter_mut().for_each(|row| row[m] *= s);
        }
    }
    let at_bound = bounds.at_bound(&xs);
    MsSolution { gamma: gamma_sorted, D, E, outcome, at_bound }
}
