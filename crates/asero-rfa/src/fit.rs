//! The fit: which solver, which starts, which root search, and the report. The
//! mathematics below is carried out in `problem.rs` (substitution, projection, the
//! alternation) and `lm.rs` (Levenberg–Marquardt and variable projection).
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
use crate::data::AeroData;
use crate::error::{FitError, settings};
use crate::lm;
use crate::lstsq;
use crate::problem::{Alternation, PRESWEEPS, Problem, ROUNDOFF};
use crate::report::{ErrorReport, FitLimit, FitReport};
use crate::settings::{FitSettings, NelderMead, RootOptimization, Solver, Start};
use asero_model::Status;
use asero_model::{Model, Rows};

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
/// **Roger**: one least squares per term. **Minimum state** at fixed roots
/// ([`Solver::LevenbergMarquardt`], the default): Levenberg–Marquardt on `D` and `E`
/// together from two starts — Roger's fit (best rank-1 approximation of each lag matrix,
/// [`crate::Start::Roger`]) and five sweeps of the alternation — the lower cost kept; it
/// stops when an accepted step lowers the cost by at most [`FitSettings::tolerance`] of
/// itself, or at [`FitSettings::max_iterations`] ([`FitLimit::MaxIterations`]).
/// [`Solver::Alternation`]: exact least squares for each column of `E` (`D` fixed) and
/// each row of `D` (`E` fixed) in turn, with an extrapolation line search on `D`; the
/// cost never increases, but it converges linearly. The rows of `E` end at unit length
/// (the `D S`, `S⁻¹ E` freedom).
///
/// **Roots** ([`RootOptimization::Gradient`], the default): from the fixed-roots solution,
/// variable projection (`E` eliminated) and Levenberg–Marquardt in `(D, E, ln γ)`, from
/// the given or ZAERO's roots and (unless the roots were given) from log-spaced ones, the
/// lowest cost kept; roots stay in their bounds and apart by an active set, and those
/// left on a bound or at the separation make the status [`Status::AtBound`]
/// ([`crate::GradientSearch`] has the stopping rules). For Roger, variable projection on
/// the roots alone. [`RootOptimization::NelderMead`]: a derivative-free Nelder–Mead
/// search over `ln γ`, each evaluation an alternation warm-started from the best `D` so
/// far, then the fixed-roots solve at the best roots (sorted increasing).
///
/// Errors are bad input only: bad roots, constraints that name untabulated `k` or
/// indices out of range, too few tables for the lags, bad weights or settings. A fit that
/// stops on a limit returns normally with its [`Status`].
pub fn fit(data: &AeroData, settings: &FitSettings) -> Result<Fit, FitError> {
    fit_with_progress(data, settings, &mut |_| {})
}

/// How far a fit's root search has come: reported to [`fit_with_progress`]'s callback
/// after every cost evaluation (Nelder–Mead) or iteration (the gradient search, counted
/// over its successive searches).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootProgress {
    /// Cost evaluations (Nelder–Mead) or iterations (gradient) so far (1, 2, …).
    pub evaluations: usize,
    /// The search's limit: [`NelderMead::max_evaluations`], or four times
    /// [`crate::GradientSearch::max_iterations`] (its up to four searches); it usually
    /// stops earlier, on its tolerance.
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
    let gamma0 = settings.gammas(data.k_max(), data.n_tables())?;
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
    let finite = |m: &Rows| m.iter().flatten().all(|v| v.is_finite());
    let a = &approximation;
    if !(errors.normalized_error.is_finite()
        && finite(&a.A0)
        && finite(&a.A1)
        && finite(&a.A2)
        && finite(&a.D)
        && finite(&a.E)
        && a.R.iter().all(|v| v.is_finite()))
    {
        return Err(FitError::NonFinite {
            what: format!("normalized error {}", errors.normalized_error),
            roots: gamma.iter().map(|g| format!("{g:e}")).collect::<Vec<_>>().join(", "),
        });
    }
    let limit = if !alternation_converged {
        Some(FitLimit::MaxIterations)
    } else if !roots_converged {
        Some(FitLimit::MaxEvaluations)
    } else {
        None
    };
    // A fit at the target error of the gradient search has met its goal wherever its
    // roots are.
    let at_target = match &settings.root_optimization {
        RootOptimization::Gradient(gs) => errors.normalized_error <= gs.target_error,
        _ => false,
    };
    let status = match (limit, roots_at_bound.is_empty() || at_target) {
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
            let ctl = search_control(problem, gs);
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
    // The roots of the fixed-roots solve and its start.
    let (gamma, warm, nm_result) = match &settings.root_optimization {
        RootOptimization::NelderMead(nm) => {
            let found = search_roots(problem, gamma0, d_start, settings, nm, k_max, counters, progress);
            (found.gamma.clone(), found.d.clone(), Some(found))
        }
        _ => (gamma0.to_vec(), d_start, None),
    };
    let alt = fixed_roots_solve(problem, &gamma, warm, settings);
    counters.iterations += alt.iterations;
    let (gamma, D, E, iterations, history, alternation_converged, roots_converged, roots_at_bound) =
        match (&settings.root_optimization, nm_result) {
            (RootOptimization::Gradient(gs), _) => {
                let rb = root_box(gamma0, gs.bounds, gs.min_separation, k_max);
                let ctl = search_control(problem, gs);
                let mut done = 0;
                let mut best = gradient_searches(problem, &gamma, &alt, rb, ctl, gs, counters, &mut done, progress);
                // A second start where the roots were not given: log-spaced roots from
                // 0.03 k_max to k_max (the fixed-roots solve there first). On HA145B with
                // 6 lags it finds 4.151e-3 where ZAERO's start ends at 4.190e-3 (and
                // Nelder–Mead at 4.178e-3); the lower cost is kept.
                if !matches!(settings.roots, crate::Roots::Given(_)) && gamma.len() > 1 {
                    let n = gamma.len();
                    let start: Vec<f64> =
                        (0..n).map(|i| k_max * LOG_START.powf(1.0 - i as f64 / (n - 1) as f64)).collect();
                    let alt2 = fixed_roots_solve(problem, &start, None, settings);
                    counters.iterations += alt2.iterations;
                    let other = gradient_searches(problem, &start, &alt2, rb, ctl, gs, counters, &mut done, progress);
                    if other.outcome.cost < best.outcome.cost {
                        best = other;
                    }
                }
                let s = best;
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

/// The limits of one gradient search: its settings, and a floor at its target error (or
/// round-off).
fn search_control(problem: &Problem<'_>, gs: &crate::GradientSearch) -> lm::Control {
    lm::Control {
        max_iterations: gs.max_iterations,
        tolerance: gs.tolerance,
        floor: ROUNDOFF.max(gs.target_error.powi(2)) * problem.total,
        stall: gs.stall_tolerance,
    }
}

/// The lowest root of the second, log-spaced start of the gradient search, over `k_max`.
const LOG_START: f64 = 0.03;

/// The fixed-roots minimum-state solve at `gamma` by the settings' solver, from `warm`
/// (a `D`) or, with Levenberg–Marquardt, from two starts.
fn fixed_roots_solve(problem: &Problem<'_>, gamma: &[f64], warm: Option<Rows>, settings: &FitSettings) -> Alternation {
    let proj = problem.project(gamma);
    match settings.solver {
        Solver::Alternation => problem.minimum_state(&proj, warm, settings.max_iterations, settings.tolerance),
        Solver::LevenbergMarquardt => {
            let ctl = lm::Control {
                max_iterations: settings.max_iterations,
                tolerance: settings.tolerance,
                floor: ROUNDOFF * problem.total,
                stall: 0.0,
            };
            let solve = |D: Rows, E: Rows| {
                let s = lm::minimum_state(problem, gamma, &D, &E, None, ctl, &mut |_, _| {});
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
    }
}

/// The two gradient searches from one start, the lower cost kept: variable projection
/// (`E` eliminated) and Levenberg–Marquardt in `(D, E, ln γ)` together end in different
/// local minima, each the lower one on some of the fixtures (benches/README.md).
/// `done` counts the iterations reported to `progress` so far.
#[allow(clippy::too_many_arguments)]
fn gradient_searches(
    problem: &Problem<'_>,
    gamma: &[f64],
    start: &Alternation,
    rb: lm::RootBox,
    ctl: lm::Control,
    gs: &crate::GradientSearch,
    counters: &mut Counters,
    done: &mut usize,
    progress: &mut dyn FnMut(RootProgress),
) -> lm::MsSolution {
    // Iterations counted over every search of the fit, against their total limit.
    let mut report = |offset: usize, it: usize, f: f64| {
        progress(RootProgress {
            evaluations: offset + it,
            max_evaluations: 4 * gs.max_iterations,
            best_error: normalized(problem, f),
        })
    };
    let offset = *done;
    let first = lm::minimum_state_projected(problem, gamma, &start.D, rb, ctl, &mut |it, f| report(offset, it, f));
    let offset = offset + first.outcome.iterations;
    let second =
        lm::minimum_state(problem, gamma, &start.D, &start.E, Some(rb), ctl, &mut |it, f| report(offset, it, f));
    *done = offset + second.outcome.iterations;
    counters.evaluations += first.outcome.evaluations + second.outcome.evaluations;
    counters.iterations += first.outcome.iterations + second.outcome.iterations;
    if first.outcome.cost <= second.outcome.cost { first } else { second }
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
    // At a bound, or at the minimum separation from another root (as the gradient search).
    let at_bound = (0..n)
        .filter(|&i| {
            let x = xb[order[i]];
            x - lo <= x_tolerance
                || hi - x <= x_tolerance
                || (0..n).any(|o| o != order[i] && (x - xb[o]).abs() - sep <= x_tolerance)
        })
        .collect();
    FoundRoots { gamma, d, converged, at_bound }
}
