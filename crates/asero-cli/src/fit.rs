//! `asero fit`: fit a model's `Q(ik)` tables with the minimum-state or Roger
//! approximation (`asero-rfa`), print the error table (or JSON), write the coefficients.
//!
//! The report is one [`FitReport`] value: `--json` serializes it (the schema of
//! `docs/fit-format.md`, so the compiler checks it) and [`FitReport::text`] prints it.
//! How other commands get a fit is [`crate::acquire`]'s job.

use crate::acquire::fit_reporting;
use crate::args::{FitMethodArg, FitOptions, Lags, PlotArgs, SweepArgs};
use crate::numbers::sig;
use crate::table::{Align, Table};
use crate::terminal;
use anyhow::{Context, Result, bail};
use asero_model::{Format, Model};
use asero_rfa::{
    AeroData, Coefficient, ColumnSelection, ConstraintSet, Fit, FitLimit, Method, RowSelection, Status, TermError,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Number of terms listed as the worst in the reports.
pub const WORST_TERMS: usize = 10;

/// Fit the model's Q(ik) tables with the minimum-state (default) or Roger approximation,
/// print the error table, and optionally write the fit file.
#[derive(clap::Args, Clone, Debug)]
pub struct FitArgs {
    /// The model file (.ron or .json).
    pub model: PathBuf,
    /// Fit method (default ms).
    #[arg(long, value_enum)]
    pub method: Option<FitMethodArg>,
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
    pub plots: PlotArgs,
    /// The terms of Q to plot: `row,column;row,column;...`, 0-based indices or names
    /// (default: the diagonal terms of the structural block).
    #[arg(long, value_name = "I,J;..", requires = "plot")]
    pub plot_terms: Option<String>,
    /// With --lags A..B only: the range of a state-space flutter search of each fit, whose
    /// first onset and its p-k check on the tables are added to the table (as `asero
    /// flutter --lags N` finds them).
    #[command(flatten, next_help_heading = "Flutter of each fit (--lags A..B)")]
    pub sweep: SweepArgs,
}

/// Runs `asero fit`.
pub fn run(args: &FitArgs) -> Result<()> {
    let model = crate::files::read_model(&args.model)?;
    let model = crate::acquire::at_mach(model, &args.options.mach, &args.model.display().to_string())?;
    if let Some(Lags::Range(a, b)) = args.options.lags {
        return run_range(args, &model, (a, b));
    }
    if args.sweep.given() {
        bail!(
            "the sweep options of `asero fit` (--velocity V --q-max Q, or --density RHO --v-max V) add each fit's \
             flutter point to a range of lags: give --lags A..B; for the flutter of one fit use `asero flutter`"
        );
    }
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
    let settings = crate::acquire::fit_settings_from(&args.options, args.method, &model)?;
    if let Some(out) = &args.out {
        // Before the work: the inputs are read (model, constraint set).
        crate::files::refuse_input(out)?;
    }
    let data = AeroData::from_model(&model).with_context(|| format!("{}", args.model.display()))?;
    let fit = fit_reporting(&data, &settings, &model.name).with_context(|| format!("{}: fit", args.model.display()))?;
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        for (stem, figure) in crate::plots::fit_terms(&model, &fit.approximation, &terms)? {
            plotted.extend(crate::plots::write(dir, args.plots.plot_format, &stem, &figure)?);
        }
    }
    if let Some(path) = &args.out {
        use asero_io::export::{ExportFormat, fit_to_csv, fit_to_mat, fit_to_npz};
        let bytes = match export {
            None => {
                // A fit file too holds finite numbers only (JSON would write null).
                asero_io::export::check_fit(&fit.approximation).with_context(|| format!("{}", path.display()))?;
                asero_model::parse::to_string(&fit.approximation, Format::from_path(path)?).into_bytes()
            }
            Some(ExportFormat::Mat) => fit_to_mat(&fit.approximation).with_context(|| format!("{}", path.display()))?,
            Some(ExportFormat::Npz) => fit_to_npz(&fit.approximation).with_context(|| format!("{}", path.display()))?,
            Some(ExportFormat::Csv) => {
                fit_to_csv(&fit.approximation).with_context(|| format!("{}", path.display()))?.into_bytes()
            }
            Some(ExportFormat::Json) => unreachable!(".json is a fit file"),
        };
        crate::files::write_atomic(path, &bytes)?;
    }
    let report = FitReport::new(&model, &fit, args.out.as_deref());
    if args.json {
        terminal::outln(&serde_json::to_string_pretty(&report).expect("a fit report serializes"))?;
    } else {
        terminal::out(&report.text())?;
        if let Some(p) = &args.out {
            crate::files::announce("fit", p)?;
        }
        if !plotted.is_empty() {
            terminal::outln(&crate::plots::written(&plotted))?;
        }
    }
    Ok(())
}

/// `asero fit --lags A..B`: the table or JSON of [`crate::lag_sweep`]; with `--plot`, the
/// other root mode's sweep too (fixed roots beside optimized ones, or the gradient search
/// beside `--fixed-roots`), for the figures.
fn run_range(args: &FitArgs, model: &Model, range: (usize, usize)) -> Result<()> {
    let (a, b) = range;
    if args.out.is_some() {
        bail!("--lags {a}..{b} fits several models: --out takes one (give one number of lags)");
    }
    if args.plot_terms.is_some() {
        bail!("--plot-terms: with --lags {a}..{b} the plots are the errors against n_L, not terms of Q");
    }
    let sweep = match args.sweep.given() {
        true => {
            let s = args.sweep.sweep()?;
            s.validate()?;
            crate::acquire::warn_left_out(model)?;
            Some(s)
        }
        false => None,
    };
    let report = crate::lag_sweep::run(model, &args.options, args.method, range, sweep)?;
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        let other_roots =
            FitOptions { fixed_roots: !args.options.fixed_roots, optimize_roots: None, ..args.options.clone() };
        let other = crate::lag_sweep::run(model, &other_roots, args.method, range, sweep)?;
        let (optimized, fixed) = if args.options.fixed_roots { (&other, &report) } else { (&report, &other) };
        let (error, flutter) = crate::plots::fit_lags(optimized, fixed)?;
        plotted = crate::plots::write(dir, args.plots.plot_format, "fit-lags-error", &error)?;
        match flutter {
            Some(figure) => {
                plotted.extend(crate::plots::write(dir, args.plots.plot_format, "fit-lags-flutter", &figure)?)
            }
            None if sweep.is_some() => terminal::errln(
                "note: no fit has a flutter onset with a p-k point in the range: no fit-lags-flutter plot",
            )?,
            None => {}
        }
    }
    if args.json {
        terminal::outln(&serde_json::to_string_pretty(&report).expect("a lag sweep serializes"))?;
    } else {
        terminal::out(&report.text())?;
        if !plotted.is_empty() {
            terminal::outln(&crate::plots::written(&plotted))?;
        }
    }
    Ok(())
}

/// The error at one tabulated `k` (`error_per_k`).
#[derive(Serialize, Clone, Debug)]
pub struct KError {
    /// The reduced frequency.
    pub k: f64,
    /// The normalized error over all terms at this `k`.
    pub error: f64,
}

/// One of the worst terms, with the names of its row and column.
#[derive(Serialize, Clone, Debug)]
pub struct WorstTerm {
    /// Row of `Q` (0-based mode index).
    pub row: usize,
    /// Column of `Q` (0-based: modes, then controls, then gusts).
    pub column: usize,
    /// The row's mode name.
    pub row_name: String,
    /// The column's name.
    pub column_name: String,
    /// Relative RMS error over `k`.
    pub error: f64,
}

/// The report of `asero fit`: `--json` is this value (docs/fit-format.md), the text is
/// [`FitReport::text`].
#[derive(Serialize, Clone, Debug)]
pub struct FitReport {
    /// Always `asero-fit-report`.
    pub format: &'static str,
    /// Schema version (1).
    pub version: u32,
    /// The model's name.
    pub model: String,
    /// `ms` or `roger`.
    pub method: &'static str,
    /// Number of lag roots.
    pub lags: usize,
    /// The final lag roots `γ` (`R = −diag(γ)`).
    pub roots: Vec<f64>,
    /// The lag roots the root search started from.
    pub initial_roots: Vec<f64>,
    /// Aerodynamic states of the state-space model.
    pub aero_states: usize,
    /// How the fit ended: `converged`, `at_bound` or `not_converged` (docs/fit-format.md).
    pub status: Status,
    /// With `not_converged`: the limit it stopped on (`max_iterations`, `max_evaluations`).
    pub limit: Option<FitLimit>,
    /// With `at_bound`: the indices into `roots` of the roots held at a bound of the root
    /// search.
    pub roots_at_bound: Vec<usize>,
    /// Alternation iterations at the final roots.
    pub iterations: usize,
    /// Alternation iterations in all (every root evaluation).
    pub total_iterations: usize,
    /// Root-search evaluations (0 without `--optimize-roots`).
    pub root_evaluations: usize,
    /// The normalized error over all terms and `k`.
    pub normalized_error: f64,
    /// The largest term error.
    pub max_term_error: f64,
    /// The error at each tabulated `k`.
    pub error_per_k: Vec<KError>,
    /// The [`WORST_TERMS`] worst terms, worst first.
    pub worst_terms: Vec<WorstTerm>,
    /// Every term's error, rows modes, columns modes/controls/gusts.
    pub term_errors: Vec<Vec<f64>>,
    /// The constraint set of the fit (its serde form, as in the fit file).
    pub constraints: ConstraintSet,
    /// The `--out` file, if any.
    pub out: Option<String>,
    /// The model's mode names (rows of the term-error table; text only).
    #[serde(skip)]
    pub modes: Vec<String>,
    /// The column names of `Q` (text only).
    #[serde(skip)]
    pub columns: Vec<String>,
    /// Whether `constraints` is the default for a model with rigid-body modes
    /// ([`ConstraintSet::for_model`], not plain `regular`; text only).
    #[serde(skip)]
    pub rigid_body_default: bool,
}

impl FitReport {
    /// The report of `fit` of `model`, written to `out`.
    pub fn new(model: &Model, fit: &Fit, out: Option<&Path>) -> FitReport {
        let r = &fit.report;
        let e = &r.errors;
        let columns = crate::labels::column_names(model);
        let worst_terms = e
            .worst_terms(WORST_TERMS)
            .iter()
            .map(|t: &TermError| WorstTerm {
                row: t.row,
                column: t.column,
                row_name: model.modes[t.row].clone(),
                column_name: columns[t.column].clone(),
                error: t.error,
            })
            .collect();
        FitReport {
            format: "asero-fit-report",
            version: 1,
            model: model.name.clone(),
            method: match r.method {
                Method::MinimumState => "ms",
                Method::Roger => "roger",
            },
            lags: r.roots.len(),
            roots: r.roots.clone(),
            initial_roots: r.initial_roots.clone(),
            aero_states: fit.approximation.aero_states(),
            status: r.status,
            limit: r.limit,
            roots_at_bound: r.roots_at_bound.clone(),
            iterations: r.iterations,
            total_iterations: r.total_iterations,
            root_evaluations: r.evaluations,
            normalized_error: e.normalized_error,
            max_term_error: e.max_term_error,
            error_per_k: fit
                .approximation
                .k
                .iter()
                .zip(&e.error_per_k)
                .map(|(&k, &error)| KError { k, error })
                .collect(),
            worst_terms,
            term_errors: e.term_errors.clone(),
            constraints: fit.approximation.constraints.clone(),
            out: out.map(|p| p.display().to_string()),
            modes: model.modes.clone(),
            columns,
            rigid_body_default: fit.approximation.constraints != ConstraintSet::Regular
                && fit.approximation.constraints == ConstraintSet::for_model(model),
        }
    }

    /// The text report: summary, error per `k`, worst terms, the term-error matrix.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let list = |v: &[f64]| v.iter().map(|&x| sig(x)).collect::<Vec<_>>().join(", ");
        let method = if self.method == "ms" { "minimum state" } else { "Roger" };
        writeln!(s, "model             {}", self.model).unwrap();
        writeln!(s, "method            {method}, {} lags, {} aerodynamic states", self.lags, self.aero_states).unwrap();
        writeln!(s, "roots (gamma)     {}   (R = -gamma)", list(&self.roots)).unwrap();
        if self.root_evaluations > 0 {
            writeln!(s, "initial roots     {}", list(&self.initial_roots)).unwrap();
        }
        writeln!(s, "constraints       {}", self.constraints_summary()).unwrap();
        let status = match (self.status, self.limit) {
            (Status::NotConverged, Some(FitLimit::MaxIterations)) => {
                "not_converged (stopped at the iteration limit, max_iterations)".to_string()
            }
            (Status::NotConverged, Some(FitLimit::MaxEvaluations)) => {
                "not_converged (the root search stopped at its evaluation limit, max_evaluations)".to_string()
            }
            (Status::AtBound, _) => format!(
                "at_bound (root(s) {} held at a bound of the root search: 10 % from the next root, or at 1e-3 or 10 k_max; the best roots may lie beyond)",
                self.roots_at_bound.iter().map(|&i| sig(self.roots[i])).collect::<Vec<_>>().join(", ")
            ),
            (status, _) => status.to_string(),
        };
        writeln!(
            s,
            "status            {status}; {} iterations at the final roots, {} in all, {} root evaluations",
            self.iterations, self.total_iterations, self.root_evaluations
        )
        .unwrap();
        writeln!(s, "normalized error  {:.4e}", self.normalized_error).unwrap();
        if let Some(w) = self.worst_terms.first() {
            writeln!(s, "max term error    {:.4e}  (row {}, column {})", w.error, w.row_name, w.column_name).unwrap();
        }
        writeln!(s, "\nerror per k (normalized over all terms):").unwrap();
        let mut t = Table::new(&[("k", Align::Right), ("error", Align::Right)]).indented("  ");
        for e in &self.error_per_k {
            t.row(vec![sig(e.k), format!("{:.4e}", e.error)]);
        }
        s.push_str(&t.render());
        writeln!(s, "\nworst terms (relative RMS error over k):").unwrap();
        let mut t =
            Table::new(&[("row", Align::Left), ("column", Align::Left), ("error", Align::Right)]).indented("  ");
        for w in &self.worst_terms {
            t.row(vec![w.row_name.clone(), w.column_name.clone(), format!("{:.4e}", w.error)]);
        }
        s.push_str(&t.render());
        writeln!(s, "\nterm errors (relative RMS error over k), rows modes, columns modes/controls/gusts:").unwrap();
        let columns: Vec<(&str, Align)> =
            std::iter::once(("", Align::Left)).chain(self.columns.iter().map(|c| (c.as_str(), Align::Right))).collect();
        let mut t = Table::new(&columns).indented("  ");
        for (i, row) in self.term_errors.iter().enumerate() {
            t.row(std::iter::once(self.modes[i].clone()).chain(row.iter().map(|v| format!("{v:.2e}"))).collect());
        }
        s.push_str(&t.render());
        s
    }

    fn constraints_summary(&self) -> String {
        let mut s = set_summary(&self.constraints, &self.modes, &self.columns);
        if self.rigid_body_default {
            s.push_str(
                " (the default for rigid-body modes: their damping as k -> 0 sets the divergence; --constraints regular \
                 for the seed's)",
            );
        }
        s
    }
}

/// One line for a constraint set: the preset, and each override in the modes' and
/// columns' names (`regular; then A1 of the columns roll matched at k = 0.02`).
fn set_summary(set: &ConstraintSet, modes: &[String], columns: &[String]) -> String {
    let names = |list: &[usize], names: &[String]| {
        list.iter().map(|&i| names.get(i).cloned().unwrap_or_else(|| i.to_string())).collect::<Vec<_>>().join(", ")
    };
    match set {
        ConstraintSet::Regular => "regular (data match at k_max for every term)".into(),
        ConstraintSet::Special { eliminated } => format!("special, eliminated modes: {}", names(eliminated, modes)),
        ConstraintSet::Custom { base, overrides } => {
            let mut s = set_summary(base, modes, columns);
            for o in overrides {
                let rows = match &o.rows {
                    RowSelection::All => String::new(),
                    RowSelection::Modes(m) => {
                        format!(" in the row{} {}", if m.len() == 1 { "" } else { "s" }, names(m, modes))
                    }
                };
                let cols = match &o.columns {
                    ColumnSelection::All => "every column".to_string(),
                    ColumnSelection::Structure => "the structural columns".to_string(),
                    ColumnSelection::Controls => "the control columns".to_string(),
                    ColumnSelection::Gusts => "the gust columns".to_string(),
                    ColumnSelection::Modes(m) | ColumnSelection::Columns(m) => {
                        format!("the column{} {}", if m.len() == 1 { "" } else { "s" }, names(m, columns))
                    }
                };
                let rule = |c: &Coefficient| match c {
                    Coefficient::MatchHighest => "matched at k_max".to_string(),
                    Coefficient::MatchAt(k) => format!("matched at k = {}", sig(*k)),
                    Coefficient::Zero => "zero".to_string(),
                };
                for (name, c) in [("A1", &o.a1), ("A2", &o.a2)] {
                    if let Some(c) = c {
                        write!(s, "; then {name} of {cols}{rows} {}", rule(c)).unwrap();
                    }
                }
            }
            s
        }
    }
}
