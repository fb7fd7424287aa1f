//! Fit acquisition: what every command that needs a rational approximation does to get
//! one — the fit settings of the options ([`fit_settings_from`], [`parse_constraints`]), a
//! fresh fit with a progress report ([`fit_reporting`]), or a `--fit` file checked against
//! the model ([`load_fit`]); [`obtain_fit_with_errors`] chooses between them. Also the
//! assembled open-loop system of a command ([`prepare`]) and its `--gains` ([`gains_for`]).

use crate::args::{FitMethodArg, FitOptions, FitSource, Lags, MAX_LAGS, RootSearchArg};
use crate::labels::Unresolved;
use crate::limits::MAX_AERO_STATES;
use anyhow::{Context, Result, bail};
use asero_model::{Format, Model};
use asero_rfa::{
    AeroData, ConstraintSet, ErrorReport, Fit, FitSettings, Method, NelderMead, RationalApproximation,
    RootOptimization, Roots, Weighting,
};
use asero_statespace::{Assembler, StateSpace};
use std::path::Path;

/// Runs the fit, with a progress report of the root search when it is on.
///
/// # Errors
/// The fit's error, or a failed progress write (a closed stderr).
pub fn fit_reporting(data: &AeroData, settings: &FitSettings, label: &str) -> Result<Fit> {
    // The gradient search takes milliseconds to a few tenths of a second: no report.
    let reporter = match &settings.root_optimization {
        RootOptimization::NelderMead(nm) => {
            Some(crate::progress::Reporter::new(format!("{label}: root search"), nm.max_evaluations as u64))
        }
        RootOptimization::Off | RootOptimization::Gradient(_) => None,
    };
    let fit = asero_rfa::fit_with_progress(data, settings, &mut |p| {
        if let Some(r) = &reporter {
            r.tick(p.evaluations as u64, &format!("best normalized error {:.4e}", p.best_error));
        }
    });
    if let Some(r) = reporter {
        r.finish(&match &fit {
            Ok(f) => format!(
                "{} evaluations, normalized error {:.4e}",
                f.report.evaluations, f.report.errors.normalized_error
            ),
            Err(_) => "failed".into(),
        })?;
    }
    Ok(fit?)
}

/// The fit settings of the options for this model (the model resolves mode names in
/// `--constraints special:<modes>`).
pub fn fit_settings_from(options: &FitOptions, method: Option<FitMethodArg>, model: &Model) -> Result<FitSettings> {
    let method = match method.unwrap_or(FitMethodArg::Ms) {
        FitMethodArg::Ms => Method::MinimumState,
        FitMethodArg::Roger => Method::Roger,
    };
    let lags = match options.lags {
        None => None,
        Some(Lags::One(n)) => Some(n),
        Some(Lags::Range(a, b)) => bail!("--lags {a}..{b}: a range of lags is for `asero fit` only; give one number"),
    };
    let roots = match (&options.roots, lags) {
        (Some(g), Some(n)) if g.len() != n => {
            bail!("--lags {n} but --roots gives {} lag coefficients", g.len())
        }
        (Some(g), _) => Roots::Given(g.clone()),
        (None, Some(n)) => Roots::Default { lags: n },
        // asero_rfa::automatic_lags: min(6, n_k - 1), chosen by measurement (its docs).
        (None, None) => Roots::Automatic,
    };
    let n_lags = options.roots.as_ref().map(Vec::len).or(lags);
    let n_k = model.aero.tables.len();
    check_lag_states(n_lags.unwrap_or_else(|| asero_rfa::automatic_lags(n_k)), method, model)?;
    if let Some(g) = &options.roots {
        warn_roots_range(g, model.k_max())?;
    }
    if let Some(n) = n_lags.filter(|&n| n >= n_k) {
        crate::terminal::errln(&format!(
            "warning: {n} lags for {n_k} tabulated reduced frequencies: as many lag roots as tables or more, so \
             the data hardly determine them (each term has at most {} real equations); the fit nears interpolation and \
             its lag states may mean little between the tabulated k",
            2 * n_k.saturating_sub(1)
        ))?;
    }
    let constraints = match &options.constraints {
        // Regular, with the rigid-body columns' damping matched at the lowest k: chosen by
        // measurement against an independent divergence criterion (its docs).
        None => ConstraintSet::for_model(model),
        Some(text) => parse_constraints(text, model)?,
    };
    let root_optimization = match (options.fixed_roots, options.optimize_roots) {
        (true, _) => RootOptimization::Off,
        (false, Some(RootSearchArg::NelderMead)) => RootOptimization::NelderMead(NelderMead::default()),
        (false, _) => RootOptimization::default(),
    };
    Ok(FitSettings { method, roots, constraints, root_optimization, ..FitSettings::default() })
}

/// Refuses a fit whose lag states would exceed [`MAX_AERO_STATES`] (`n_L` for the
/// minimum-state method, `n_L` per column of `Q` for Roger's) or whose `--roots` give more
/// than [`MAX_LAGS`], before anything is allocated for it.
fn check_lag_states(n_lags: usize, method: Method, model: &Model) -> Result<()> {
    if n_lags > MAX_LAGS {
        bail!(
            "--roots: {n_lags} lag coefficients is more than the limit of {MAX_LAGS} lags (MAX_LAGS in \
             crates/asero-cli/src/args.rs: lags need 2 (n_k - 1) equations per term, and real tabulations have 6-30 k)"
        );
    }
    let states = match method {
        Method::MinimumState => n_lags,
        Method::Roger => n_lags.saturating_mul(model.n_columns()),
    };
    if states > MAX_AERO_STATES {
        bail!(
            "{n_lags} lags for {} columns of Q make {states} aerodynamic states, more than the limit of \
             {MAX_AERO_STATES} (MAX_AERO_STATES in {}: the state matrices are dense); give fewer --lags, or use the \
             minimum-state method (n_L states in all)",
            model.n_columns(),
            crate::limits::FILE
        );
    }
    Ok(())
}

/// Warns about `--roots` far from this model's tabulated `k`: the root search keeps roots
/// within `1e-3 k_max .. 10 k_max` (`asero_rfa`'s bounds), and a root far outside that
/// hardly lags (above) or acts as a constant (below) anywhere in the tables, so the fit and
/// the flutter points found with it may be poor without any other sign.
fn warn_roots_range(roots: &[f64], k_max: f64) -> std::io::Result<()> {
    let (lo, hi) = (1e-3 * k_max, 10.0 * k_max);
    for &g in roots.iter().filter(|&&g| g < lo || g > hi) {
        crate::terminal::errln(&format!(
            "warning: --roots: gamma = {} lies outside 1e-3 k_max .. 10 k_max = {} .. {} of this model's tables \
             (k_max = {k_max}), where the root search keeps roots; a lag root far above the tabulated k hardly lags \
             there and one far below acts as a constant, so the fit may be poor where flutter is",
            crate::limits::number(g),
            crate::limits::number(lo),
            crate::limits::number(hi)
        ))?;
    }
    Ok(())
}

/// Parses `--constraints`: `regular`, `special:<modes>` (names or 0-based indices; a
/// token that is a mode's name is that mode, otherwise it must be an index), or the path
/// of a constraint-set file (.ron/.json, the serde form of `ConstraintSet`).
pub fn parse_constraints(text: &str, model: &Model) -> Result<ConstraintSet> {
    let t = text.trim();
    if t == "regular" {
        return Ok(ConstraintSet::Regular);
    }
    if t == "special" {
        bail!("--constraints special needs the modes to be eliminated: special:<modes>, e.g. special:3,4");
    }
    if let Some(list) = t.strip_prefix("special:") {
        let mut eliminated = Vec::new();
        for tok in list.split(',').map(str::trim) {
            if tok.is_empty() {
                bail!("--constraints {text}: empty mode in the list");
            }
            let index = crate::labels::name_or_index(tok, &model.modes).map_err(|e| match e {
                Unresolved::Neither => anyhow::anyhow!(
                    "--constraints {text}: '{tok}' is neither a mode name nor a 0-based mode index (modes: {})",
                    model.modes.join(", ")
                ),
                Unresolved::OutOfRange(index) => anyhow::anyhow!(
                    "--constraints {text}: mode index {index} is out of range: the model has {} modes",
                    model.n_modes()
                ),
            })?;
            eliminated.push(index);
        }
        return Ok(ConstraintSet::Special { eliminated });
    }
    let path = Path::new(t);
    let Ok(format) = Format::from_path(path) else {
        bail!("--constraints {text}: expected regular, special:<modes>, or a constraint-set file (.ron or .json)")
    };
    let body = crate::files::read_text(path)?;
    asero_model::parse::from_str(&body, format).with_context(|| format!("{}", path.display()))
}

/// Reads a fit file and checks it against the model (well formed, same sizes and `k`).
pub fn load_fit(path: &Path, model: &Model) -> Result<RationalApproximation> {
    let format = Format::from_path(path).with_context(|| format!("{}", path.display()))?;
    let text = crate::files::read_text(path)?;
    let a: RationalApproximation = asero_model::parse::from_str(&text, format).with_context(|| {
        // A model file given as the fit is the likely slip: its fields are not a fit's.
        let model_file = text.contains("modes") && text.contains("stiffness");
        let hint =
            if model_file { " (this looks like a model file: --fit takes what `asero fit --out` writes)" } else { "" };
        format!("{}: not a fit file{hint}", path.display())
    })?;
    if a.aero_states() > MAX_AERO_STATES {
        bail!(
            "{}: {} aerodynamic states is more than the limit of {MAX_AERO_STATES} (MAX_AERO_STATES in {}: the \
             state matrices are dense)",
            path.display(),
            a.aero_states(),
            crate::limits::FILE
        );
    }
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    a.validate().with_context(|| format!("{}: not a valid fit", path.display()))?;
    a.check_against(&data).with_context(|| format!("{}: does not match the model '{}'", path.display(), model.name))?;
    Ok(a)
}

/// The approximation a command uses: the `--fit` file (checked against the model), or a
/// fit made now from the options. A fresh fit that did not converge is used, with a
/// warning on stderr naming its status.
pub fn obtain_fit(src: &FitSource, model: &Model) -> Result<RationalApproximation> {
    Ok(obtain_fit_with_errors(src, model)?.approximation)
}

/// A fit a command uses and how good it is.
pub struct ObtainedFit {
    /// The approximation.
    pub approximation: RationalApproximation,
    /// Its errors against the model's tables (default weighting, as `asero fit` reports).
    pub errors: ErrorReport,
    /// How the fit ended; `None` for a `--fit` file.
    pub status: Option<asero_rfa::Status>,
}

/// [`obtain_fit`] with the fit's errors: the report of a fresh fit, or for a `--fit` file
/// the errors computed against the model's tables with the default weighting (the
/// weighting of every CLI fit).
pub fn obtain_fit_with_errors(src: &FitSource, model: &Model) -> Result<ObtainedFit> {
    if let Some((a, e)) = src.made.iter().find(|(a, _)| a.mach == Some(model.aero.mach)) {
        return Ok(ObtainedFit { approximation: a.clone(), errors: e.clone(), status: None });
    }
    if let Some(path) = &src.fit {
        let approximation = load_fit(path, model)?;
        let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
        let errors = ErrorReport::compute(&approximation, &data, &Weighting::default())
            .with_context(|| format!("{}: errors against the model '{}'", path.display(), model.name))?;
        if !(errors.normalized_error.is_finite() && errors.max_term_error.is_finite()) {
            bail!(
                "{}: the fit's error against the model '{}' is not finite (normalized error {}): the fit file is unusable",
                path.display(),
                model.name,
                errors.normalized_error
            );
        }
        return Ok(ObtainedFit { approximation, errors, status: None });
    }
    let settings = fit_settings_from(&src.options, src.method, model)?;
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    let fit = fit_reporting(&data, &settings, &model.name).with_context(|| format!("model '{}': fit", model.name))?;
    // Which fit, when a command makes several (the study's special fits).
    let name = match src.options.constraints.as_deref().map(str::trim) {
        Some(c) if c != "regular" => format!("{}' with constraints '{c}", model.name),
        _ => model.name.clone(),
    };
    warn_status(&name, &fit)?;
    Ok(ObtainedFit { approximation: fit.approximation, errors: fit.report.errors, status: Some(fit.report.status) })
}

/// Tells on stderr how a fit that did not simply converge ended ([`fit_status_line`]).
pub fn warn_status(name: &str, fit: &Fit) -> std::io::Result<()> {
    match fit_status_line(name, &fit.report) {
        Some(line) => crate::terminal::errln(&line),
        None => Ok(()),
    }
}

/// The line of a fit that did not simply converge: a note for roots at the bounds of the
/// root search (a usable fit: the least squares would move them further), a warning for a
/// fit stopped on a limit; `None` for a converged fit.
pub fn fit_status_line(name: &str, r: &asero_rfa::FitReport) -> Option<String> {
    match r.status {
        asero_rfa::Status::Converged => None,
        asero_rfa::Status::AtBound => {
            let roots: Vec<String> = r.roots_at_bound.iter().map(|&m| crate::numbers::sig(r.roots[m])).collect();
            Some(format!(
                "note: the fit of '{name}' has lag roots gamma = {} at a bound of the root search (10 % apart, or \
                 1e-3 k_max..10 k_max): status at_bound, normalized error {:.4e}; using it",
                roots.join(", "),
                r.errors.normalized_error
            ))
        }
        _ => Some(format!(
            "warning: the fit of '{name}' stopped with status {} after {} iterations (normalized error {:.4e}); using it",
            r.status, r.iterations, r.errors.normalized_error
        )),
    }
}

/// Notes on stderr about what the state-space model leaves out ([`left_out_lines`]).
pub fn warn_left_out(model: &Model) -> std::io::Result<()> {
    for line in left_out_lines(model) {
        crate::terminal::errln(&line)?;
    }
    Ok(())
}

/// The notes of control surfaces without actuators and gusts without filters, which the
/// state-space model leaves out.
pub fn left_out_lines(model: &Model) -> Vec<String> {
    let controls = model.controls.iter().filter(|c| c.actuator.is_none()).map(|c| {
        format!("note: control '{}' has no actuator: it is locked (delta = 0) in the state-space model", c.name)
    });
    let gusts = model
        .gusts
        .iter()
        .filter(|g| g.filter.is_none())
        .map(|g| format!("note: gust '{}' has no filter: it is not an input of the state-space model", g.name));
    controls.chain(gusts).collect()
}

/// The model's Mach set that `--mach` picks (one value): that set, or without `--mach` the
/// first set, with a note on stderr where the model has several. `label` names the model
/// in the messages.
pub fn at_mach(model: Model, mach: &[f64], label: &str) -> Result<Model> {
    match mach {
        [] => {
            if !model.other_mach.is_empty() {
                crate::terminal::errln(&format!(
                    "note: {label} has Mach sets {}: using Mach {} (--mach picks another)",
                    mach_list(&model.mach_numbers()),
                    model.aero.mach
                ))?;
            }
            Ok(model)
        }
        [m] => model.at_mach(*m).with_context(|| format!("{label}: --mach {m}")),
        _ => bail!(
            "--mach {}: this command uses one Mach set; give one Mach number (`asero flutter` takes a list)",
            mach_list(mach)
        ),
    }
}

/// Mach numbers as a list in words (`0.5, 0.8`).
pub fn mach_list(mach: &[f64]) -> String {
    mach.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
}

/// The model, its fit and the assembler.
pub fn prepare(model_path: &std::path::Path, fit: &FitSource) -> Result<(Model, Assembler)> {
    let model = crate::files::read_model(model_path)?;
    let model = at_mach(model, &fit.options.mach, &model_path.display().to_string())?;
    let approximation = obtain_fit(fit, &model)?;
    let asm = Assembler::new(&model, &approximation).with_context(|| format!("{}", model_path.display()))?;
    warn_left_out(&model)?;
    Ok((model, asm))
}

/// The gain matrix from a `--gains` list, for `sys`.
pub fn gains_for(sys: &StateSpace, gains: &[f64]) -> Result<faer::Mat<f64>> {
    Ok(sys.gains_from_list(gains)?)
}
