//! `asero fit`: fit a model's `Q(ik)` tables with the minimum-state or Roger
//! approximation (`asero-rfa`), print the error table (or JSON), write the coefficients.
//!
//! Also the pieces later commands reuse to get a fit: [`FitSource`] (`--fit FILE` or the
//! fit options) and [`obtain_fit`]. The fit file and the `--json` schema are documented
//! in `docs/fit-format.md`.

use anyhow::{Context, Result, bail};
use asero_model::{Format, Model};
use asero_rfa::{
    AeroData, ConstraintSet, ErrorReport, Fit, FitSettings, FitStatus, Method, NelderMead, RationalApproximation,
    RootOptimization, Roots, Weighting,
};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Number of lags when neither `--lags` nor `--roots` is given: four, as in the seed's
/// example (11 modes, 4 lag states).
pub const DEFAULT_LAGS: usize = 4;

/// Number of terms listed as the worst in the reports.
pub const WORST_TERMS: usize = 10;

/// The `--method` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// Karpel's minimum-state method: n_L lag states in total.
    Ms,
    /// Roger's method: n_L lags per column of Q.
    Roger,
}

/// How to make a fit: the options shared by `asero fit` and the commands that need one.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct FitOptions {
    /// Number of lag roots n_L (default 4, or the number of --roots).
    #[arg(long, value_name = "N")]
    pub lags: Option<usize>,
    /// Lag coefficients gamma_i > 0, comma-separated, for the lag terms s/(s + gamma)
    /// (R = -diag(gamma)). Default: gamma_i = 1.7 k_max (i/(n_L+1))^2 (ZAERO's default).
    #[arg(long, value_name = "G1,G2,..", value_delimiter = ',', allow_hyphen_values = true)]
    pub roots: Option<Vec<f64>>,
    /// Optimize the lag roots (Nelder-Mead over ln gamma, the alternation inside).
    #[arg(long)]
    pub optimize_roots: bool,
    /// Constraints of Eqs. (26)-(28): `regular` (default), `special:<modes>` (modes to be
    /// eliminated, comma-separated, by name or 0-based index), or a constraint-set file
    /// (.ron or .json).
    #[arg(long, value_name = "regular|special:<modes>|FILE")]
    pub constraints: Option<String>,
}

/// Where a command gets its rational approximation: a fit file, or a fit made now from
/// the fit options.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct FitSource {
    /// A fit file written by `asero fit --out` (.ron or .json), instead of fitting; it must
    /// match the model (sizes and k list).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["fit_method", "lags", "roots", "optimize_roots", "constraints"])]
    pub fit: Option<PathBuf>,
    /// Fit method when fitting now (default ms); `--fit-method` because `--method` of
    /// `asero flutter` chooses the flutter method.
    #[arg(long = "fit-method", id = "fit_method", value_name = "ms|roger", value_enum)]
    pub method: Option<MethodArg>,
    /// The fit options (used when there is no --fit).
    #[command(flatten)]
    pub options: FitOptions,
}

/// Fit the model's Q(ik) tables with the minimum-state (default) or Roger approximation,
/// print the error table, and optionally write the fit file.
#[derive(clap::Args, Clone, Debug)]
pub struct FitArgs {
    /// The model file (.ron or .json).
    pub model: PathBuf,
    /// Fit method (default ms).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// The fit options.
    #[command(flatten)]
    pub options: FitOptions,
    /// Write the fit (A0, A1, A2, D, E, R, constraints, k) to this file: .ron or .json (a
    /// fit file that `--fit` loads), or .mat, .npz, .csv (exports); written atomically.
    #[arg(long, value_name = "FIT.ron")]
    pub out: Option<PathBuf>,
    /// Print the report as JSON (a stable interface: docs/fit-format.md) instead of the
    /// table.
    #[arg(long)]
    pub json: bool,
    /// Plots (docs/plots.md): `fit-<i>-<j>` per term, Re and Im of Q (tabulated) and of the
    /// fit against k.
    #[command(flatten)]
    pub plots: crate::plots::PlotArgs,
    /// The terms of Q to plot: `row,column;row,column;...`, 0-based indices or names
    /// (default: the diagonal terms of the structural block).
    #[arg(long, value_name = "I,J;..", requires = "plot")]
    pub plot_terms: Option<String>,
}

/// Runs `asero fit`.
pub fn run(args: &FitArgs) -> Result<()> {
    let model = crate::files::read_model(&args.model)?;
    // .ron/.json: the fit file later commands load; .mat/.npz/.csv: exports (docs/export.md).
    let export = match &args.out {
        Some(p) if Format::from_path(p).is_err() => {
            Some(asero_io::export::ExportFormat::from_path(p).map_err(|_| {
                anyhow::anyhow!("{}: expected .ron or .json (a fit file) or .mat, .npz, .csv (an export)", p.display())
            })?)
        }
        _ => None,
    };
    let terms = match &args.plot_terms {
        Some(t) => crate::plots::parse_terms(t, &model)?,
        None => (0..model.n_modes()).map(|i| (i, i)).collect(),
    };
    let fit = fit_model(&args.options, args.method, &model, &args.model)?;
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        for (stem, figure) in crate::plots::fit_terms(&model, &fit.approximation, &terms)? {
            plotted.extend(crate::plots::write(dir, args.plots.plot_format, &stem, &figure)?);
        }
    }
    if let Some(path) = &args.out {
        use asero_io::export::{ExportFormat, fit_to_csv, fit_to_mat, fit_to_npz};
        let bytes = match export {
            None => asero_model::parse::to_string(&fit.approximation, Format::from_path(path)?).into_bytes(),
            Some(ExportFormat::Mat) => fit_to_mat(&fit.approximation)?,
            Some(ExportFormat::Npz) => fit_to_npz(&fit.approximation)?,
            Some(ExportFormat::Csv) => fit_to_csv(&fit.approximation)?.into_bytes(),
            Some(ExportFormat::Json) => unreachable!(".json is a fit file"),
        };
        crate::files::write_atomic(path, &bytes)?;
    }
    if args.json {
        let v = report_json(&model, &fit, args.out.as_deref());
        println!("{}", serde_json::to_string_pretty(&v).expect("a JSON value serializes"));
    } else {
        print!("{}", report_text(&model, &fit));
        if let Some(p) = &args.out {
            println!("fit written to {}", p.display());
        }
        if !plotted.is_empty() {
            println!("{}", crate::plots::written(&plotted));
        }
    }
    Ok(())
}

/// Runs the fit, with a progress report of the root search when it is on.
pub fn fit_reporting(data: &AeroData, settings: &FitSettings, label: &str) -> Result<Fit, asero_rfa::FitError> {
    let reporter = match &settings.root_optimization {
        RootOptimization::NelderMead(nm) => {
            Some(crate::progress::Reporter::new(format!("{label}: root search"), nm.max_evaluations as u64))
        }
        RootOptimization::Off => None,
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
        });
    }
    fit
}

/// The fit settings of the options for this model (the model resolves mode names in
/// `--constraints special:<modes>`).
pub fn fit_settings_from(options: &FitOptions, method: Option<MethodArg>, model: &Model) -> Result<FitSettings> {
    let method = match method.unwrap_or(MethodArg::Ms) {
        MethodArg::Ms => Method::MinimumState,
        MethodArg::Roger => Method::Roger,
    };
    let roots = match (&options.roots, options.lags) {
        (Some(g), Some(n)) if g.len() != n => {
            bail!("--lags {n} but --roots gives {} lag coefficients", g.len())
        }
        (Some(g), _) => Roots::Given(g.clone()),
        (None, n) => Roots::Default { lags: n.unwrap_or(DEFAULT_LAGS) },
    };
    let constraints = match &options.constraints {
        None => ConstraintSet::Regular,
        Some(text) => parse_constraints(text, model)?,
    };
    let root_optimization = if options.optimize_roots {
        RootOptimization::NelderMead(NelderMead::default())
    } else {
        RootOptimization::Off
    };
    Ok(FitSettings { method, roots, constraints, root_optimization, ..FitSettings::default() })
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
            let index = match model.mode_index(tok) {
                Some(i) => i,
                None => tok.parse::<usize>().map_err(|_| {
                    anyhow::anyhow!(
                        "--constraints {text}: '{tok}' is neither a mode name nor a 0-based mode index (modes: {})",
                        model.modes.join(", ")
                    )
                })?,
            };
            if index >= model.n_modes() {
                bail!(
                    "--constraints {text}: mode index {index} is out of range: the model has {} modes",
                    model.n_modes()
                );
            }
            eliminated.push(index);
        }
        return Ok(ConstraintSet::Special { eliminated });
    }
    let path = Path::new(t);
    let format = Format::from_path(path).with_context(|| {
        format!("--constraints {text}: expected regular, special:<modes>, or a constraint-set file (.ron or .json)")
    })?;
    let body = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    asero_model::parse::from_str(&body, format).with_context(|| format!("{}", path.display()))
}

/// Fits the model with the options; errors are prefixed with the model file.
fn fit_model(options: &FitOptions, method: Option<MethodArg>, model: &Model, model_path: &Path) -> Result<Fit> {
    let settings = fit_settings_from(options, method, model)?;
    let data = AeroData::from_model(model).with_context(|| format!("{}", model_path.display()))?;
    fit_reporting(&data, &settings, &model.name).with_context(|| format!("{}: fit", model_path.display()))
}

/// Reads a fit file and checks it against the model (well formed, same sizes and `k`).
pub fn load_fit(path: &Path, model: &Model) -> Result<RationalApproximation> {
    let format = Format::from_path(path).with_context(|| format!("{}", path.display()))?;
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
    let a: RationalApproximation =
        asero_model::parse::from_str(&text, format).with_context(|| format!("{}", path.display()))?;
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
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
    pub status: Option<FitStatus>,
}

/// [`obtain_fit`] with the fit's errors: the report of a fresh fit, or for a `--fit` file
/// the errors computed against the model's tables with the default weighting (the
/// weighting of every CLI fit).
pub fn obtain_fit_with_errors(src: &FitSource, model: &Model) -> Result<ObtainedFit> {
    if let Some(path) = &src.fit {
        let approximation = load_fit(path, model)?;
        let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
        let errors = ErrorReport::compute(&approximation, &data, &Weighting::default())
            .with_context(|| format!("{}: errors against the model '{}'", path.display(), model.name))?;
        return Ok(ObtainedFit { approximation, errors, status: None });
    }
    let settings = fit_settings_from(&src.options, src.method, model)?;
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    let fit = fit_reporting(&data, &settings, &model.name).with_context(|| format!("model '{}': fit", model.name))?;
    if fit.report.status != FitStatus::Converged {
        eprintln!(
            "warning: the fit of '{}' stopped with status {} after {} iterations (normalized error {:.4e}); using it",
            model.name,
            fit.report.status.as_str(),
            fit.report.iterations,
            fit.report.errors.normalized_error
        );
    }
    Ok(ObtainedFit { approximation: fit.approximation, errors: fit.report.errors, status: Some(fit.report.status) })
}

/// The names of the columns of `Q`: modes, controls, gusts.
pub fn column_names(model: &Model) -> Vec<String> {
    model
        .modes
        .iter()
        .cloned()
        .chain(model.controls.iter().map(|c| c.name.clone()))
        .chain(model.gusts.iter().map(|g| g.name.clone()))
        .collect()
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::MinimumState => "ms",
        Method::Roger => "roger",
    }
}

/// The `--json` report (schema in docs/fit-format.md).
pub fn report_json(model: &Model, fit: &Fit, out: Option<&Path>) -> serde_json::Value {
    let r = &fit.report;
    let e = &r.errors;
    let cols = column_names(model);
    let k = &fit.approximation.k;
    serde_json::json!({
        "format": "asero-fit-report",
        "version": 1,
        "model": model.name,
        "method": method_name(r.method),
        "lags": r.roots.len(),
        "roots": r.roots,
        "initial_roots": r.initial_roots,
        "aero_states": fit.approximation.aero_states(),
        "status": r.status.as_str(),
        "iterations": r.iterations,
        "total_iterations": r.total_iterations,
        "root_evaluations": r.evaluations,
        "normalized_error": e.normalized_error,
        "max_term_error": e.max_term_error,
        "error_per_k": k.iter().zip(&e.error_per_k).map(|(k, err)| serde_json::json!({"k": k, "error": err})).collect::<Vec<_>>(),
        "worst_terms": e.worst_terms(WORST_TERMS).iter().map(|t| serde_json::json!({
            "row": t.row,
            "column": t.column,
            "row_name": model.modes[t.row],
            "column_name": cols[t.column],
            "error": t.error,
        })).collect::<Vec<_>>(),
        "term_errors": e.term_errors,
        "constraints": serde_json::to_value(&fit.approximation.constraints).expect("a constraint set serializes"),
        "out": out.map(|p| p.display().to_string()),
    })
}

/// The text report: summary, error per `k`, worst terms, the term-error matrix.
pub fn report_text(model: &Model, fit: &Fit) -> String {
    let r = &fit.report;
    let e = &r.errors;
    let a = &fit.approximation;
    let cols = column_names(model);
    let mut s = String::new();
    let list = |v: &[f64]| v.iter().map(|x| format!("{x:.6}")).collect::<Vec<_>>().join(", ");
    let method = match r.method {
        Method::MinimumState => "minimum state",
        Method::Roger => "Roger",
    };
    writeln!(s, "model             {}", model.name).unwrap();
    writeln!(s, "method            {method}, {} lags, {} aerodynamic states", r.roots.len(), a.aero_states()).unwrap();
    writeln!(s, "roots (gamma)     {}   (R = -gamma)", list(&r.roots)).unwrap();
    if r.evaluations > 0 {
        writeln!(s, "initial roots     {}", list(&r.initial_roots)).unwrap();
    }
    writeln!(s, "constraints       {}", constraints_summary(&a.constraints, model)).unwrap();
    let status = match r.status {
        FitStatus::Converged => "converged".to_string(),
        FitStatus::MaxIterations => "stopped at the iteration limit (max_iterations), not converged".to_string(),
        FitStatus::RootsMaxEvaluations => "root search stopped at its evaluation limit (max_evaluations)".to_string(),
    };
    writeln!(
        s,
        "status            {status}; {} iterations at the final roots, {} in all, {} root evaluations",
        r.iterations, r.total_iterations, r.evaluations
    )
    .unwrap();
    writeln!(s, "normalized error  {:.4e}", e.normalized_error).unwrap();
    let worst = e.worst_terms(WORST_TERMS);
    if let Some(w) = worst.first() {
        writeln!(s, "max term error    {:.4e}  (row {}, column {})", w.error, model.modes[w.row], cols[w.column])
            .unwrap();
    }
    writeln!(s, "\nerror per k (normalized over all terms):").unwrap();
    writeln!(s, "  {:>10} {:>12}", "k", "error").unwrap();
    for (k, err) in a.k.iter().zip(&e.error_per_k) {
        writeln!(s, "  {k:>10.4} {err:>12.4e}").unwrap();
    }
    writeln!(s, "\nworst terms (relative RMS error over k):").unwrap();
    writeln!(s, "  {:<16} {:<16} {:>12}", "row", "column", "error").unwrap();
    for t in &worst {
        writeln!(s, "  {:<16} {:<16} {:>12.4e}", model.modes[t.row], cols[t.column], t.error).unwrap();
    }
    writeln!(s, "\nterm errors (relative RMS error over k), rows modes, columns modes/controls/gusts:").unwrap();
    write!(s, "  {:<12}", "").unwrap();
    for c in &cols {
        write!(s, " {:>10}", truncate(c, 10)).unwrap();
    }
    writeln!(s).unwrap();
    for (i, row) in e.term_errors.iter().enumerate() {
        write!(s, "  {:<12}", truncate(&model.modes[i], 12)).unwrap();
        for v in row {
            write!(s, " {v:>10.2e}").unwrap();
        }
        writeln!(s).unwrap();
    }
    s
}

fn truncate(name: &str, n: usize) -> String {
    name.chars().take(n).collect()
}

fn constraints_summary(c: &ConstraintSet, model: &Model) -> String {
    match c {
        ConstraintSet::Regular => "regular (data match at k_max for every term)".into(),
        ConstraintSet::Special { eliminated } => format!(
            "special, eliminated modes: {}",
            eliminated
                .iter()
                .map(|&i| model.modes.get(i).cloned().unwrap_or_else(|| i.to_string()))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        ConstraintSet::Custom { overrides, .. } => format!("custom ({} overrides)", overrides.len()),
    }
}
