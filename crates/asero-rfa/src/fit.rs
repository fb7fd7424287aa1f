//! The fit: constraint substitution, Roger's method, the minimum-state alternation and
//! the root search.
//!
//! **Substitution.** Write `L_m(k) = ik / (ik + γ_m)` and, for term `(i, j)`, the lag
//! coefficients `c_m = D_im E_mj` (minimum state) or free `c_m` (Roger). Then
//! `Q̃_ij(ik) = A0 + ik A1 − k² A2 + Σ_m c_m L_m(k)` with `A0 = Re Q_ij(ik_0)` (Eq. 26) and
//!
//! - Eq. (27), `Im` match at `k_g`: `A1 = (Im Q_ij(ik_g) − Σ_m c_m Im L_m(k_g)) / k_g`;
//!   or `A1 = 0`;
//! - Eq. (28), `Re` match at `k_f`: `A2 = (A0 + Σ_m c_m Re L_m(k_f) − Re Q_ij(ik_f)) / k_f²`;
//!   or `A2 = 0`.
//!
//! So the residual of term `(i, j)` over all tables, real and imaginary parts,
//! `r_ij = W (b_ij + B_p c_ij)`, is affine in `c_ij`, where `B_p` (`2 n_k × n_L`) depends
//! only on the term's constraint pattern `p` and the roots, and `W = w_ij diag(w_l)`.
//!
//! **Projection.** One QR per pattern, `diag(w_l) B_p = Q_p T_p`, turns every term's
//! `‖r_ij‖²` into `w_ij² (‖t_ij + T_p c_ij‖² + ρ_ij)` with `t_ij` the first `n_L`
//! components of `Q_pᵀ diag(w_l) b_ij` and `ρ_ij` the squared norm of the others. The
//! alternation then works on `n_L` equations per term instead of `2 n_k`.
//!
//! **Alternation.** For fixed `D`, column `j`'s cost `Σ_i w_ij² ‖t_ij + T_p diag(D_i) E_j‖²`
//! is linear least squares in `E_j` (`n_s n_L × n_L`); for fixed `E`, row `i`'s cost is
//! linear least squares in `D_i` (`n_q n_L × n_L`). Each is solved exactly (column-pivoted
//! QR), so the cost never increases. After each sweep the scaling freedom `D → D S`,
//! `E → S⁻¹ E` is fixed by making every row of `E` unit length.

use crate::approximation::{Method, RationalApproximation};
use crate::constraints::{Rule, TermConstraint, TermConstraints};
use crate::data::AeroData;
use crate::error::{FitError, settings};
use crate::lm;
use crate::lstsq;
use crate::report::{ErrorReport, FitLimit, FitReport};
use crate::settings::{FitSettings, NelderMead, RootOptimization, Solver, Start};
use crate::weights::ResolvedWeights;
use asero_model::Status;
use asero_model::{Model, Rows};
use faer::Mat;
use num_complex::Complex64;

/// A fitted approximation and the account of its fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The coefficients of Eq. (2).
    pub approximation: RationalApproximation,
    /// Status, work counters, errors.
    pub report: FitReport,
}

/// Fits the tables of a model ([`fit`] on [`AeroData::from_model`]).
pub fn fit_model(model: &Model, settings: &FitSettings) -> Result<Fit, FitError> {
    fit(&AeroData::from_model(model)?, settings)
}

/// Fits `Q(ik)` with Eq. (2) by the settings' method, constraints and weights.
///
/// **Substitution of the constraints** (Eqs. 26–28). With `L_m(k) = ik / (ik + γ_m)` and
/// the lag coefficients of term `(i, j)`, `c_m = D_im E_mj` (minimum state) or free
/// (Roger), `Q̃_ij(ik) = A0 + ik A1 − k² A2 + Σ_m c_m L_m(k)` with `A0 = Re Q_ij(ik_0)`,
/// `A1 = (Im Q_ij(ik_g) − Σ_m c_m Im L_m(k_g)) / k_g` for an `Im` match at `k_g` (else 0)
/// and `A2 = (A0 + Σ_m c_m Re L_m(k_f) − Re Q_ij(ik_f)) / k_f²` for a `Re` match at `k_f`
/// (else 0). So every term's weighted residual over the tables is affine in its `c`.
///
/// **Projection.** Per constraint pattern and set of roots, one QR (faer) of the lag
/// basis reduces each term to `n_L` equations plus a constant that no `c` can reduce.
///
/// **Roger**: one least squares per term. **Minimum state**: from Roger's fit (best
/// rank-1 approximation of each lag matrix, [`crate::Start::Roger`]) alternate exact
/// least squares for each column of `E` (`D` fixed) and each row of `D` (`E` fixed),
/// with an extrapolation line search on `D` that is kept only when it lowers the cost;
/// after each sweep the rows of `E` are scaled to unit length (the `D S`, `S⁻¹ E`
/// freedom). The cost never increases; the alternation stops when a sweep lowers it by
/// at most [`FitSettings::tolerance`] of itself (or it reaches round-off), or at
/// [`FitSettings::max_iterations`] ([`FitLimit::MaxIterations`]).
///
/// **Roots** ([`RootOptimization::NelderMead`]): a derivative-free Nelder–Mead search over
/// `ln γ` (no gradients, so none to verify), each evaluation an alternation warm-started
/// from the best `D` so far; the final alternation at the best roots (sorted increasing)
/// uses the full tolerance.
///
/// Errors are bad input only: bad roots, constraints that name untabulated `k` or
/// indices out of range, too few tables for the lags, bad weights or settings. A fit that
/// stops on a limit returns normally with its [`Status`].
pub fn fit(data: &AeroData, settings: &FitSettings) -> Result<Fit, FitError> {
    fit_with_progress(data, settings, &mut |_| {})
}

/// How far a fit's root search ([`RootOptimization::NelderMead`]) has come: reported to
/// [`fit_with_progress`]'s callback after every cost evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootProgress {
    /// Cost evaluations so far (1, 2, …).
    pub evaluations: usize,
    /// The search's limit, [`NelderMead::max_evaluations`] (it usually stops earlier, on
    /// its tolerance).
    pub max_evaluations: usize,
    /// The normalized error ([`crate::ErrorReport::normalized_error`]) of the best roots
    /// so far, at the search's inner tolerance; never increasing.
    pub best_error: f64,
}

/// [`fit`], calling `progress` after every cost evaluation of the root search (not at all
/// when [`FitSettings::root_optimization`] is off: the alternation alone takes
/// milliseconds). The result is the same as [`fit`]'s.
pub fn fit_with_progress(
    data: &AeroData,
    settings: &FitSettings,
    progress: &mut dyn FnMut(RootProgress),
) -> Result<Fit, FitError> {
    settings.check()?;
    let gamma0 = settings.gammas(data.k_max())?;
    let terms = settings.constraints.resolve(data)?;
    let weights = settings.weighting.resolve(data)?;
    let problem = Problem::new(data, terms, weights);
    problem.check_equations(gamma0.len())?;
    let d_start = match (&settings.method, &settings.start) {
        (Method::MinimumState, Start::Given(d)) => Some(check_start(d, data.n_modes(), gamma0.len())?),
        _ => None,
    };
    let mut counters = Counters::default();
    let solved = match settings.method {
        Method::Roger => solve_roger(&problem, &gamma0, settings, &mut counters, progress),
        Method::MinimumState => solve_minimum_state(&problem, &gamma0, d_start, settings, &mut counters, progress),
    };
    let Solved { approximation, iterations, history, alternation_converged, roots_converged, roots_at_bound, gamma } =
        solved;
    let errors = ErrorReport::with_weights(&approximation, data, &problem.w);
    let limit = if !alternation_converged {
        Some(FitLimit::MaxIterations)
    } else if !roots_converged {
        Some(FitLimit::MaxEvaluations)
    } else {
        None
    };
    let status = match (limit, roots_at_bound.is_empty()) {
        (Some(_), _) => Status::NotConverged,
        (None, false) => Status::AtBound,
        (None, true) => Status::Converged,
    };
    let report = FitReport {
        status,
        limit,
        roots_at_bound,
        method: settings.method,
        roots: gamma,
        initial_roots: gamma0,
        iterations,
        total_iterations: counters.iterations,
        evaluations: counters.evaluations,
        cost_history: history,
        errors,
    };
    Ok(Fit { approximation, report })
}

/// What a method's solve gives [`fit_with_progress`].
struct Solved {
    approximation: RationalApproximation,
    /// Iterations of the final solve and its cost history.
    iterations: usize,
    history: Vec<f64>,
    alternation_converged: bool,
    roots_converged: bool,
    roots_at_bound: Vec<usize>,
    /// The final roots, sorted increasing when they were optimized.
    gamma: Vec<f64>,
}

/// The roots' box of a search from `gamma0`: `bounds` (relative to `k_max`) widened to
/// include `gamma0`, in `ln γ`.
fn root_box(gamma0: &[f64], bounds: [f64; 2], min_separation: f64, k_max: f64) -> lm::RootBox {
    let lo = (bounds[0] * k_max).min(gamma0.iter().cloned().fold(f64::INFINITY, f64::min)).ln();
    let hi = (bounds[1] * k_max).max(gamma0.iter().cloned().fold(0.0, f64::max)).ln();
    lm::RootBox { lo, hi, sep: (1.0 + min_separation).ln().max(crate::settings::REPEATED_ROOT) }
}

/// The error a progress report shows for cost `f`.
fn normalized(problem: &Problem<'_>, f: f64) -> f64 {
    if problem.total > 0.0 { (f / problem.total).sqrt() } else { f.sqrt() }
}

fn solve_roger(
    problem: &Problem<'_>,
    gamma0: &[f64],
    settings: &FitSettings,
    counters: &mut Counters,
    progress: &mut dyn FnMut(RootProgress),
) -> Solved {
    let k_max = problem.data.k_max();
    let (gamma, roots_converged, roots_at_bound) = match &settings.root_optimization {
        RootOptimization::Off => (gamma0.to_vec(), true, Vec::new()),
        RootOptimization::NelderMead(nm) => {
            let found = search_roots(problem, gamma0, None, settings, nm, k_max, counters, progress);
            (found.gamma, found.converged, found.at_bound)
        }
        RootOptimization::Gradient(gs) => {
            let rb = root_box(gamma0, gs.bounds, gs.min_separation, k_max);
            let ctl = lm::Control {
                max_iterations: gs.max_iterations,
                tolerance: gs.tolerance,
                floor: ROUNDOFF * problem.total,
            };
            let (gamma, out, at_bound) = lm::roger_roots(problem, gamma0, rb, ctl, &mut |it, f| {
                progress(RootProgress {
                    evaluations: it,
                    max_evaluations: gs.max_iterations,
                    best_error: normalized(problem, f),
                })
            });
            counters.evaluations += out.evaluations;
            counters.iterations += out.iterations;
            (gamma, out.converged, at_bound)
        }
    };
    let proj = problem.project(&gamma);
    let (c, _) = problem.roger(&proj);
    Solved {
        approximation: problem.roger_approximation(&gamma, &c, &settings.constraints),
        iterations: 0,
        history: Vec::new(),
        alternation_converged: true,
        roots_converged,
        roots_at_bound,
        gamma,
    }
}

fn solve_minimum_state(
    problem: &Problem<'_>,
    gamma0: &[f64],
    d_start: Option<Rows>,
    settings: &FitSettings,
    counters: &mut Counters,
    progress: &mut dyn FnMut(RootProgress),
) -> Solved {
    let k_max = problem.data.k_max();
    let floor = ROUNDOFF * problem.total;
    // The roots of the fixed-roots solve and its start.
    let (gamma, warm, nm_result) = match &settings.root_optimization {
        RootOptimization::NelderMead(nm) => {
            let found = search_roots(problem, gamma0, d_start, settings, nm, k_max, counters, progress);
            (found.gamma.clone(), found.d.clone(), Some(found))
        }
        _ => (gamma0.to_vec(), d_start, None),
    };
    let proj = problem.project(&gamma);
    let alt = match settings.solver {
        Solver::Alternation => problem.minimum_state(&proj, warm, settings.max_iterations, settings.tolerance),
        Solver::LevenbergMarquardt => {
            let ctl = lm::Control { max_iterations: settings.max_iterations, tolerance: settings.tolerance, floor };
            let solve = |D: Rows, E: Rows| {
                let s = lm::minimum_state(problem, &gamma, &D, &E, None, ctl, &mut |_, _| {});
                Alternation {
                    D: s.D,
                    E: s.E,
                    cost: s.outcome.cost,
                    iterations: s.outcome.iterations,
                    converged: s.outcome.converged,
                    history: s.outcome.history,
                }
            };
            match warm {
                Some(d) => {
                    let mut e = vec![vec![0.0; problem.data.n_columns()]; gamma.len()];
                    let mut ws = lstsq::Workspace::new(problem.data.n_modes() * gamma.len(), gamma.len());
                    problem.e_step(&proj, &d, &mut e, &mut ws);
                    solve(d, e)
                }
                None => {
                    // Two starts, the better kept: the bilinear problem has several local
                    // minima, and Roger's rank-1 start and a few sweeps of the alternation
                    // lead into different ones (on HA145B with 4 lags the first is 14 %
                    // lower, with 6 lags the second 0.4 %; benches/README.md).
                    let (d, e) = problem.roger_start(&proj);
                    let first = solve(d, e);
                    let a = problem.minimum_state(&proj, None, PRESWEEPS, settings.tolerance);
                    let mut second = solve(a.D, a.E);
                    second.iterations += first.iterations + a.iterations;
                    if first.cost <= second.cost {
                        Alternation { iterations: second.iterations, ..first }
                    } else {
                        second
                    }
                }
            }
        }
    };
    counters.iterations += alt.iterations;
    let (gamma, D, E, iterations, history, alternation_converged, roots_converged, roots_at_bound) =
        match (&settings.root_optimization, nm_result) {
            (RootOptimization::Gradient(gs), _) => {
                let rb = root_box(gamma0, gs.bounds, gs.min_separation, k_max);
                let ctl = lm::Control { max_iterations: gs.max_iterations, tolerance: gs.tolerance, floor };
                let s = lm::minimum_state(problem, &gamma, &alt.D, &alt.E, Some(rb), ctl, &mut |it, f| {
                    progress(RootProgress {
                        evaluations: it,
                        max_evaluations: gs.max_iterations,
                        best_error: normalized(problem, f),
                    })
                });
                counters.evaluations += s.outcome.evaluations;
                counters.iterations += s.outcome.iterations;
                let (it, conv) = (s.outcome.iterations, s.outcome.converged);
                (s.gamma, s.D, s.E, it, s.outcome.history, true, conv, s.at_bound)
            }
            (_, Some(found)) => {
                (gamma, alt.D, alt.E, alt.iterations, alt.history, alt.converged, found.converged, found.at_bound)
            }
            _ => (gamma, alt.D, alt.E, alt.iterations, alt.history, alt.converged, true, Vec::new()),
        };
    let c = problem.products(&D, &E);
    let mut a = problem.approximation(Method::MinimumState, &gamma, &c, &settings.constraints);
    a.D = D;
    a.E = E;
    a.R = gamma.iter().map(|g| -g).collect();
    Solved { approximation: a, iterations, history, alternation_converged, roots_converged, roots_at_bound, gamma }
}

fn check_start(d: &Rows, ns: usize, nl: usize) -> Result<Rows, FitError> {
    if d.len() != ns {
        return Err(settings("start.given", format!("D has {} rows, expected n_s = {ns}", d.len())));
    }
    for (i, r) in d.iter().enumerate() {
        if r.len() != nl {
            return Err(settings(format!("start.given[{i}]"), format!("has {} entries, expected n_L = {nl}", r.len())));
        }
        if let Some(m) = r.iter().position(|v| !v.is_finite()) {
            return Err(settings(format!("start.given[{i}][{m}]"), format!("value {} is not finite", r[m])));
        }
    }
    Ok(d.clone())
}

#[derive(Default)]
struct Counters {
    iterations: usize,
    evaluations: usize,
}

/// `L(k) = ik / (ik + γ)`.
fn lag(k: f64, g: f64) -> Complex64 {
    let d = k * k + g * g;
    Complex64::new(k * k / d, g * k / d)
}

/// `γ ∂L/∂γ = −ik γ / (ik + γ)²`, the derivative of [`lag`] in `ln γ`.
fn lag_derivative(k: f64, g: f64) -> Complex64 {
    let d = k * k + g * g;
    Complex64::new(-2.0 * g * g * k * k / (d * d), g * k * (k * k - g * g) / (d * d))
}

/// The problem at fixed data, constraints and weights.
pub(crate) struct Problem<'a> {
    pub(crate) data: &'a AeroData,
    terms: TermConstraints,
    pub(crate) w: ResolvedWeights,
    /// Distinct constraint patterns and the pattern of each term (row-major).
    pub(crate) patterns: Vec<TermConstraint>,
    pub(crate) pattern_of: Vec<usize>,
    /// `Σ w² |Q|²`: the scale below which a cost is round-off.
    pub(crate) total: f64,
}

/// The projected problem at one set of roots.
pub(crate) struct Projected {
    nl: usize,
    /// `T_p` per pattern, `n_L × n_L` upper triangular.
    t_pattern: Vec<Mat<f64>>,
    /// The same, row-major: `t_flat[p][r * n_L + m] = T_p[r, m]`.
    t_flat: Vec<Vec<f64>>,
    /// `w_ij t_ij`, `n_L` per term, row-major over terms.
    t: Vec<f64>,
    /// `Σ_ij w_ij² ρ_ij`, the part of the cost no lag coefficient can reduce.
    rest: f64,
}

/// The result of an alternation.
pub(crate) struct Alternation {
    pub D: Rows,
    pub E: Rows,
    pub cost: f64,
    pub iterations: usize,
    pub converged: bool,
    pub history: Vec<f64>,
}

/// Costs below `ROUNDOFF · Σ w²|Q|²` are round-off (normalized error below 1e-14): an
/// exact fit; the alternation stops there.
const ROUNDOFF: f64 = 1e-28;

/// Sweeps of the alternation before the second Levenberg–Marquardt start at fixed roots.
const PRESWEEPS: usize = 5;

/// Largest extrapolation factor `β` of the alternation's line search.
const MAX_EXTRAPOLATION: f64 = 64.0;

impl<'a> Problem<'a> {
    pub(crate) fn new(data: &'a AeroData, terms: TermConstraints, w: ResolvedWeights) -> Problem<'a> {
        let (ns, nq, nk) = (data.n_modes(), data.n_columns(), data.n_tables());
        let mut patterns: Vec<TermConstraint> = Vec::new();
        let mut pattern_of = Vec::with_capacity(ns * nq);
        for i in 0..ns {
            for j in 0..nq {
                let t = terms.get(i, j);
                let p = match patterns.iter().position(|x| *x == t) {
                    Some(p) => p,
                    None => {
                        patterns.push(t);
                        patterns.len() - 1
                    }
                };
                pattern_of.push(p);
            }
        }
        let mut total = 0.0;
        for l in 0..nk {
            for i in 0..ns {
                for j in 0..nq {
                    total += (w.per_k[l] * w.term(nq, i, j)).powi(2) * data.value(l, i, j).norm_sqr();
                }
            }
        }
        Problem { data, terms, w, patterns, pattern_of, total }
    }

    fn ns(&self) -> usize {
        self.data.n_modes()
    }

    fn nq(&self) -> usize {
        self.data.n_columns()
    }

    /// Every term needs at least `n_L` real equations after its constraints.
    pub(crate) fn check_equations(&self, nl: usize) -> Result<(), FitError> {
        let nk = self.data.n_tables();
        for i in 0..self.ns() {
            for j in 0..self.nq() {
                let t = self.terms.get(i, j);
                let eq = (2 * (nk - 1)).saturating_sub(t.a1.is_match() as usize + t.a2.is_match() as usize);
                if eq < nl {
                    return Err(FitError::TooFewTables { row: i, column: j, tables: nk, equations: eq, unknowns: nl });
                }
            }
        }
        Ok(())
    }

    /// Row `row` of `diag(w_l) B_p` (real part of table `row / 2` when `row` is even,
    /// imaginary part when odd) in the column of root `g`, and its derivative in `ln g`.
    pub(crate) fn basis_entry(&self, p: usize, row: usize, g: f64) -> (f64, f64) {
        let pat = &self.patterns[p];
        let l = row / 2;
        let kl = self.data.k()[l];
        let (v, d) = if row % 2 == 0 {
            let (mut v, mut d) = (lag(kl, g).re, lag_derivative(kl, g).re);
            if let Rule::Match { k: kf, .. } = pat.a2 {
                let s = (kl / kf).powi(2);
                v -= s * lag(kf, g).re;
                d -= s * lag_derivative(kf, g).re;
            }
            (v, d)
        } else {
            let (mut v, mut d) = (lag(kl, g).im, lag_derivative(kl, g).im);
            if let Rule::Match { k: kg, .. } = pat.a1 {
                let s = kl / kg;
                v -= s * lag(kg, g).im;
                d -= s * lag_derivative(kg, g).im;
            }
            (v, d)
        };
        (self.w.per_k[l] * v, self.w.per_k[l] * d)
    }

    /// Row `row` of `diag(w_l) b_ij` for term `(i, j)` under pattern `p`.
    fn rhs_entry(&self, p: usize, row: usize, i: usize, j: usize) -> f64 {
        let pat = &self.patterns[p];
        let l = row / 2;
        let kl = self.data.k()[l];
        let q = self.data.value(l, i, j);
        let a0 = self.data.value(0, i, j).re;
        let v = if row % 2 == 0 {
            let mut v = a0 - q.re;
            if let Rule::Match { table, k: kf } = pat.a2 {
                v -= (kl / kf).powi(2) * (a0 - self.data.value(table, i, j).re);
            }
            v
        } else {
            let mut v = -q.im;
            if let Rule::Match { table, k: kg } = pat.a1 {
                v += (kl / kg) * self.data.value(table, i, j).im;
            }
            v
        };
        self.w.per_k[l] * v
    }

    /// `β_ij = diag(w_l) b_ij` of every term (row-major over terms, `2 n_k` each): the
    /// residual of term `(i, j)` is `w_ij (β_ij + B_p c_ij)`.
    pub(crate) fn beta(&self) -> Vec<f64> {
        let (nq, rows) = (self.nq(), 2 * self.data.n_tables());
        let mut out = Vec::with_capacity(self.ns() * nq * rows);
        for n in 0..self.ns() * nq {
            for row in 0..rows {
                out.push(self.rhs_entry(self.pattern_of[n], row, n / nq, n % nq));
            }
        }
        out
    }

    /// Projects every term on its pattern's lag basis at roots `gamma` (module docs).
    pub(crate) fn project(&self, gamma: &[f64]) -> Projected {
        let (ns, nq, nk, nl) = (self.ns(), self.nq(), self.data.n_tables(), gamma.len());
        assert!(2 * nk >= nl, "check_equations guarantees 2 n_k >= n_L");
        let mut t_pattern = Vec::with_capacity(self.patterns.len());
        let mut t = vec![0.0; ns * nq * nl];
        let mut rest = 0.0;
        for p in 0..self.patterns.len() {
            // diag(w_l) B_p.
            let b = Mat::<f64>::from_fn(2 * nk, nl, |row, m| self.basis_entry(p, row, gamma[m]).0);
            let members: Vec<usize> = (0..ns * nq).filter(|&n| self.pattern_of[n] == p).collect();
            // diag(w_l) b_ij for every member term, one column each.
            let mut rhs = Mat::<f64>::from_fn(2 * nk, members.len(), |row, c| {
                self.rhs_entry(p, row, members[c] / nq, members[c] % nq)
            });
            let qr = b.qr();
            lstsq::apply_qt(qr.Q_basis(), qr.Q_coeff(), &mut rhs);
            let r = qr.R();
            t_pattern.push(Mat::<f64>::from_fn(nl, nl, |a, c| if a <= c { r[(a, c)] } else { 0.0 }));
            for (c, &n) in members.iter().enumerate() {
                let (i, j) = (n / nq, n % nq);
                let wij = self.w.term(nq, i, j);
                for m in 0..nl {
                    t[n * nl + m] = wij * rhs[(m, c)];
                }
                let tail: f64 = (nl..2 * nk).map(|row| rhs[(row, c)].powi(2)).sum();
                rest += wij * wij * tail;
            }
        }
        let t_flat = t_pattern.iter().map(|tp| (0..nl * nl).map(|x| tp[(x / nl, x % nl)]).collect()).collect();
        Projected { nl, t_pattern, t_flat, t, rest }
    }

    /// The cost `Σ_ij w_ij² ‖t_ij + T_p c_ij‖² + rest` of lag coefficients `c`
    /// (`n_L` per term, row-major).
    pub(crate) fn cost(&self, proj: &Projected, c: &[f64]) -> f64 {
        let nl = proj.nl;
        let mut s = proj.rest;
        for n in 0..self.ns() * self.nq() {
            let (i, j) = (n / self.nq(), n % self.nq());
            let w = self.w.term(self.nq(), i, j);
            let tp = &proj.t_pattern[self.pattern_of[n]];
            for r in 0..nl {
                let mut v = proj.t[n * nl + r];
                for m in r..nl {
                    v += w * tp[(r, m)] * c[n * nl + m];
                }
                s += v * v;
            }
        }
        s
    }

    /// Roger's method: each term's `c_ij` by its own least squares. Returns the lag
    /// coefficients (`n_L` per term) and the cost.
    pub(crate) fn roger(&self, proj: &Projected) -> (Vec<f64>, f64) {
        let (nq, nl) = (self.nq(), proj.nl);
        let mut c = vec![0.0; self.ns() * nq * nl];
        let mut cost = proj.rest;
        for n in 0..self.ns() * nq {
            let w = self.w.term(nq, n / nq, n % nq);
            let tp = &proj.t_pattern[self.pattern_of[n]];
            let a = Mat::<f64>::from_fn(nl, nl, |r, m| w * tp[(r, m)]);
            let b: Vec<f64> = (0..nl).map(|r| -proj.t[n * nl + r]).collect();
            let s = lstsq::solve(a.as_ref(), &b);
            c[n * nl..(n + 1) * nl].copy_from_slice(&s.x);
            cost += s.residual_sq;
        }
        (c, cost)
    }

    /// `c_ij,m = D_im E_mj`, row-major over terms.
    pub(crate) fn products(&self, D: &Rows, E: &Rows) -> Vec<f64> {
        let (ns, nq) = (self.ns(), self.nq());
        let nl = E.len();
        let mut c = vec![0.0; ns * nq * nl];
        for i in 0..ns {
            for j in 0..nq {
                for m in 0..nl {
                    c[(i * nq + j) * nl + m] = D[i][m] * E[m][j];
                }
            }
        }
        c
    }

    /// The start of the alternation from Roger's fit: the best rank-1 approximation of
    /// each lag matrix `C_m = [c_ij,m]`.
    pub(crate) fn roger_start(&self, proj: &Projected) -> (Rows, Rows) {
        let (ns, nq, nl) = (self.ns(), self.nq(), proj.nl);
        let (c, _) = self.roger(proj);
        let mut D = vec![vec![0.0; nl]; ns];
        let mut E = vec![vec![0.0; nq]; nl];
        for m in 0..nl {
            let cm = Mat::<f64>::from_fn(ns, nq, |i, j| c[(i * nq + j) * nl + m]);
            match cm.thin_svd() {
                Ok(svd) => {
                    let s0 = svd.S().column_vector()[0];
                    for i in 0..ns {
                        D[i][m] = s0 * svd.U()[(i, 0)];
                    }
                    for j in 0..nq {
                        E[m][j] = svd.V()[(j, 0)];
                    }
                }
                Err(_) => {
                    // No SVD (does not happen for finite input): take the largest column.
                    let jmax = (0..nq)
                        .max_by(|&a, &b| {
                            let na: f64 = (0..ns).map(|i| cm[(i, a)].powi(2)).sum();
                            let nb: f64 = (0..ns).map(|i| cm[(i, b)].powi(2)).sum();
                            na.total_cmp(&nb)
                        })
                        .unwrap_or(0);
                    for i in 0..ns {
                        D[i][m] = cm[(i, jmax)];
                    }
                }
            }
        }
        (D, E)
    }

    /// The minimum-state alternation from `start` (a `D`), or from Roger's fit.
    ///
    /// Each sweep is an `E` step (every column's least squares, `D` fixed) and a `D` step
    /// (every row's, `E` fixed), then the scaling fix (unit rows of `E`). From the second
    /// sweep on, the `E` step is first tried from the extrapolated
    /// `D_x = D_n + β (D_n − D_{n−1})` (the line search that Bro, "Multi-way analysis in
    /// the food industry", 1998, ch. 4, uses against the slow "swamps" of alternating
    /// least squares); it is kept only if its cost is below the current one, otherwise
    /// the plain `E` step from `D_n` is done. `β` doubles on success (at most
    /// [`MAX_EXTRAPOLATION`]) and restarts at 1 on failure. So every accepted step is an
    /// exact minimization from a point no worse than the last: the cost never increases.
    pub(crate) fn minimum_state(
        &self,
        proj: &Projected,
        start: Option<Rows>,
        max_iterations: usize,
        tolerance: f64,
    ) -> Alternation {
        let (ns, nq, nl) = (self.ns(), self.nq(), proj.nl);
        let (mut D, mut E, mut prev) = match start {
            Some(d) => (d, vec![vec![0.0; nq]; nl], f64::INFINITY),
            None => {
                let (d, e) = self.roger_start(proj);
                let c0 = self.cost(proj, &self.products(&d, &e));
                (d, e, c0)
            }
        };
        let mut history = Vec::with_capacity(2 * max_iterations.min(1000) + 1);
        if prev.is_finite() {
            history.push(prev);
        }
        let mut ws_e = lstsq::Workspace::new(ns * nl, nl);
        let mut ws_d = lstsq::Workspace::new(nq * nl, nl);
        let floor = ROUNDOFF * self.total;
        let mut iterations = 0;
        let mut converged = false;
        let mut cost = prev;
        let mut last_d: Option<Rows> = None;
        let mut beta: f64 = 1.0;
        let mut e_try = E.clone();
        while iterations < max_iterations {
            iterations += 1;
            // E step, from the extrapolated D when that is better.
            let mut ce = f64::INFINITY;
            if let Some(d_old) = &last_d {
                let d_x: Rows = D
                    .iter()
                    .zip(d_old)
                    .map(|(n, o)| n.iter().zip(o).map(|(a, b)| a + beta * (a - b)).collect())
                    .collect();
                let c = self.e_step(proj, &d_x, &mut e_try, &mut ws_e);
                if c < cost {
                    ce = c;
                    D = d_x;
                    std::mem::swap(&mut E, &mut e_try);
                    beta = (beta * 2.0).min(MAX_EXTRAPOLATION);
                } else {
                    beta = 1.0;
                }
            }
            if !ce.is_finite() {
                ce = self.e_step(proj, &D, &mut E, &mut ws_e);
            }
            history.push(ce);
            last_d = Some(D.clone());
            let cd = self.d_step(proj, &E, &mut D, &mut ws_d);
            history.push(cd);
            // Fix the scaling freedom D -> D S, E -> S^-1 E: unit rows of E.
            for m in 0..nl {
                let s = E[m].iter().map(|v| v * v).sum::<f64>().sqrt();
                if s > 0.0 {
                    E[m].iter_mut().for_each(|v| *v /= s);
                    D.iter_mut().for_each(|row| row[m] *= s);
                    if let Some(d_old) = last_d.as_mut() {
                        d_old.iter_mut().for_each(|row| row[m] *= s);
                    }
                }
            }
            cost = cd;
            if cd <= floor || prev - cd <= tolerance * cd {
                converged = true;
                break;
            }
            prev = cd;
        }
        Alternation { D, E, cost, iterations, converged, history }
    }

    /// The `E` step: every column's least squares for `D` fixed. Returns the cost.
    pub(crate) fn e_step(&self, proj: &Projected, D: &Rows, E: &mut Rows, ws: &mut lstsq::Workspace) -> f64 {
        let (ns, nq, nl) = (self.ns(), self.nq(), proj.nl);
        let m_rows = ns * nl;
        let mut cost = proj.rest;
        for j in 0..nq {
            for i in 0..ns {
                let n = i * nq + j;
                let w = self.w.term(nq, i, j);
                let tp = &proj.t_flat[self.pattern_of[n]];
                for m in 0..nl {
                    let col = &mut ws.a[m * m_rows + i * nl..m * m_rows + (i + 1) * nl];
                    let f = w * D[i][m];
                    for r in 0..nl {
                        col[r] = f * tp[r * nl + m];
                    }
                }
                for r in 0..nl {
                    ws.b[i * nl + r] = -proj.t[n * nl + r];
                }
            }
            cost += ws.solve(m_rows, nl);
            for m in 0..nl {
                E[m][j] = ws.x[m];
            }
        }
        cost
    }

    /// The `D` step: every row's least squares for `E` fixed. Returns the cost.
    fn d_step(&self, proj: &Projected, E: &Rows, D: &mut Rows, ws: &mut lstsq::Workspace) -> f64 {
        let (ns, nq, nl) = (self.ns(), self.nq(), proj.nl);
        let m_rows = nq * nl;
        let mut cost = proj.rest;
        for i in 0..ns {
            for j in 0..nq {
                let n = i * nq + j;
                let w = self.w.term(nq, i, j);
                let tp = &proj.t_flat[self.pattern_of[n]];
                for m in 0..nl {
                    let col = &mut ws.a[m * m_rows + j * nl..m * m_rows + (j + 1) * nl];
                    let f = w * E[m][j];
                    for r in 0..nl {
                        col[r] = f * tp[r * nl + m];
                    }
                }
                for r in 0..nl {
                    ws.b[j * nl + r] = -proj.t[n * nl + r];
                }
            }
            cost += ws.solve(m_rows, nl);
            D[i].copy_from_slice(&ws.x[..nl]);
        }
        cost
    }

    /// `A0`, `A1`, `A2` from the lag coefficients by the constraints (module docs), with
    /// empty `D`, `E`, `R` for the caller to fill.
    fn approximation(
        &self,
        method: Method,
        gamma: &[f64],
        c: &[f64],
        constraints: &crate::ConstraintSet,
    ) -> RationalApproximation {
        let (ns, nq) = (self.ns(), self.nq());
        let nl = gamma.len();
        let mut A0 = vec![vec![0.0; nq]; ns];
        let mut A1 = vec![vec![0.0; nq]; ns];
        let mut A2 = vec![vec![0.0; nq]; ns];
        for i in 0..ns {
            for j in 0..nq {
                let n = i * nq + j;
                let cij = &c[n * nl..(n + 1) * nl];
                let a0 = self.data.value(0, i, j).re;
                A0[i][j] = a0;
                let t = self.terms.get(i, j);
                if let Rule::Match { table, k } = t.a1 {
                    let p: f64 = (0..nl).map(|m| cij[m] * lag(k, gamma[m]).im).sum();
                    A1[i][j] = (self.data.value(table, i, j).im - p) / k;
                }
                if let Rule::Match { table, k } = t.a2 {
                    let p: f64 = (0..nl).map(|m| cij[m] * lag(k, gamma[m]).re).sum();
                    A2[i][j] = (a0 + p - self.data.value(table, i, j).re) / (k * k);
                }
            }
        }
        RationalApproximation {
            method,
            n_modes: ns,
            n_controls: self.data.n_controls(),
            n_gusts: self.data.n_gusts(),
            A0,
            A1,
            A2,
            D: Vec::new(),
            E: Vec::new(),
            R: Vec::new(),
            k: self.data.k().to_vec(),
            constraints: constraints.clone(),
        }
    }

    /// Roger's result in the `D`, `E`, `R` form: `R` repeats each `−γ_m` `n_q` times,
    /// `E` stacks `n_L` identities, `D = [C_1 … C_nL]`.
    fn roger_approximation(
        &self,
        gamma: &[f64],
        c: &[f64],
        constraints: &crate::ConstraintSet,
    ) -> RationalApproximation {
        let (ns, nq, nl) = (self.ns(), self.nq(), gamma.len());
        let mut a = self.approximation(Method::Roger, gamma, c, constraints);
        a.R = gamma.iter().flat_map(|&g| std::iter::repeat_n(-g, nq)).collect();
        a.E = (0..nl * nq).map(|row| (0..nq).map(|j| if row % nq == j { 1.0 } else { 0.0 }).collect()).collect();
        a.D = (0..ns).map(|i| (0..nl * nq).map(|col| c[(i * nq + col % nq) * nl + col / nq]).collect()).collect();
        a
    }
}

/// What the root search found.
struct FoundRoots {
    /// The best roots, sorted increasing.
    gamma: Vec<f64>,
    /// The matching warm start for the final alternation (MS).
    d: Option<Rows>,
    /// Whether the search met its tolerance.
    converged: bool,
    /// Indices into `gamma` of the roots within `x_tolerance` (in `ln γ`, the search's own
    /// resolution) of a bound: the search cannot tell them from the bound.
    at_bound: Vec<usize>,
}

/// Nelder–Mead over `x = ln γ` of the converged cost.
#[allow(clippy::too_many_arguments)]
fn search_roots(
    problem: &Problem<'_>,
    gamma0: &[f64],
    d_start: Option<Rows>,
    settings: &FitSettings,
    nm: &NelderMead,
    k_max: f64,
    counters: &mut Counters,
    progress: &mut dyn FnMut(RootProgress),
) -> FoundRoots {
    let n = gamma0.len();
    let lm::RootBox { lo, hi, sep } = root_box(gamma0, nm.bounds, nm.min_separation, k_max);
    let feasible =
        |x: &[f64]| x.iter().all(|&v| v >= lo && v <= hi) && (0..n).all(|b| (0..b).all(|a| (x[a] - x[b]).abs() >= sep));
    // The best warm start so far (MS only).
    let mut best_d: Option<Rows> = d_start;
    let mut best_f = f64::INFINITY;
    let mut evaluate = |x: &[f64], check: bool, counters: &mut Counters| -> f64 {
        if check && !feasible(x) {
            return f64::INFINITY;
        }
        counters.evaluations += 1;
        let gamma: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let proj = problem.project(&gamma);
        let (f, d) = match settings.method {
            Method::Roger => (problem.roger(&proj).1, None),
            Method::MinimumState => {
                let alt = problem.minimum_state(&proj, best_d.clone(), nm.inner_max_iterations, nm.inner_tolerance);
                counters.iterations += alt.iterations;
                (alt.cost, Some(alt.D))
            }
        };
        if f < best_f {
            best_f = f;
            if d.is_some() {
                best_d = d;
            }
        }
        let best_error = if problem.total > 0.0 { (best_f / problem.total).sqrt() } else { best_f.sqrt() };
        progress(RootProgress { evaluations: counters.evaluations, max_evaluations: nm.max_evaluations, best_error });
        f
    };
    let x0: Vec<f64> = gamma0.iter().map(|g| g.ln()).collect();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    let f0 = evaluate(&x0, false, counters);
    simplex.push((x0.clone(), f0));
    for i in 0..n {
        let mut x = x0.clone();
        x[i] += nm.initial_step;
        if !feasible(&x) {
            x[i] = x0[i] - nm.initial_step;
        }
        let f = evaluate(&x, true, counters);
        simplex.push((x, f));
    }
    let nf = n as f64;
    let (alpha, beta, gam, delta) =
        if n >= 2 { (1.0, 1.0 + 2.0 / nf, 0.75 - 1.0 / (2.0 * nf), 1.0 - 1.0 / nf) } else { (1.0, 2.0, 0.5, 0.5) };
    let floor = ROUNDOFF * problem.total;
    let mut converged = false;
    let x_tolerance = nm.x_tolerance;
    // Rejected (infeasible) trial points cost no evaluation; bound the steps as well, so
    // that a simplex stuck against the constraints still ends.
    let mut steps = 0;
    loop {
        steps += 1;
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (fb, fw) = (simplex[0].1, simplex[n].1);
        let diameter = simplex
            .iter()
            .flat_map(|(x, _)| x.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        if fw.is_finite() && (fw - fb <= nm.tolerance * fb + floor) && diameter <= x_tolerance {
            converged = true;
            break;
        }
        if fb <= floor {
            converged = true;
            break;
        }
        if counters.evaluations >= nm.max_evaluations || steps > 4 * nm.max_evaluations {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|d| simplex[..n].iter().map(|(x, _)| x[d]).sum::<f64>() / nf).collect();
        let along =
            |t: f64| -> Vec<f64> { (0..n).map(|d| centroid[d] + t * (simplex[n].0[d] - centroid[d])).collect() };
        let xr = along(-alpha);
        let fr = evaluate(&xr, true, counters);
        if fr < simplex[0].1 {
            let xe = along(-alpha * beta);
            let fe = evaluate(&xe, true, counters);
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (xr, fr);
        } else {
            let (xc, fc) = if fr < fw {
                let xc = along(-alpha * gam);
                let fc = evaluate(&xc, true, counters);
                (xc, fc)
            } else {
                let xc = along(gam);
                let fc = evaluate(&xc, true, counters);
                (xc, fc)
            };
            if fc < fr.min(fw) {
                simplex[n] = (xc, fc);
            } else {
                let xb = simplex[0].0.clone();
                for v in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = (0..n).map(|d| xb[d] + delta * (v.0[d] - xb[d])).collect();
                    let f = evaluate(&x, true, counters);
                    *v = (x, f);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    let xb = &simplex[0].0;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| xb[a].total_cmp(&xb[b]));
    let gamma: Vec<f64> = order.iter().map(|&m| xb[m].exp()).collect();
    let d = best_d.map(|d| d.iter().map(|row| order.iter().map(|&m| row[m]).collect()).collect());
    let at_bound = (0..n).filter(|&i| xb[order[i]] - lo <= x_tolerance || hi - xb[order[i]] <= x_tolerance).collect();
    FoundRoots { gamma, d, converged, at_bound }
}
