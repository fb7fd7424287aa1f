//! `asero flutter`: root loci, flutter and divergence points by the state-space method
//! (and, where `asero-flutter` provides them, the p-k and k methods on the tabulated data).
//!
//! Every method's result becomes one [`FlutterReport`]: `--json` serializes it (the schema
//! of docs/flutter-format.md) and [`FlutterReport::text`] prints it.

use crate::acquire::{gains_for, prepare};
use crate::args::{FitSource, PlotArgs, SweepArgs};
use crate::labels::damping_ratio;
use anyhow::{Result, bail};
use asero_flutter::kmethod::KDiagnostics;
use asero_flutter::pk::{ExcludedCrossing, PkDiagnostics};
use asero_flutter::{
    Direction, DivergencePoint, FlutterPoint, FlutterSearch, LocusSettings, SearchDiagnostics, SearchError, Status,
    Sweep, SweepProgress, flutter_search_with_progress,
};
use asero_statespace::Assembler;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::PathBuf;

/// `asero flutter MODEL [fit source] (--velocity V --q-max Q | --density RHO --v-max V) ...`.
#[derive(clap::Args, Clone, Debug)]
pub struct FlutterArgs {
    /// The model file.
    pub model: PathBuf,
    /// Where the aerodynamic fit comes from.
    #[command(flatten)]
    pub fit: FitSource,
    /// The swept range.
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Closed-loop gains G_c (n_u x n_y, row by row; n_u values for one sensor).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub gains: Option<Vec<f64>>,
    /// Upper end of the frequency range of interest, rad/s (default: k_max V / b, the
    /// largest tabulated k at the crossing's speed).
    #[arg(long)]
    pub omega_max: Option<f64>,
    /// Write every tracked branch to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub loci: Option<PathBuf>,
    /// Print JSON (a stable interface, docs/flutter-format.md).
    #[arg(long)]
    pub json: bool,
    /// Method: the state-space model with the fit (default), or the p-k / k method on the
    /// tabulated Q(ik) (no fit; open loop only; cubic-spline interpolation in k).
    #[arg(long, value_enum, default_value_t = MethodArg::Statespace)]
    pub method: MethodArg,
    /// Plots (docs/plots.md): `root-locus` (state space) and `damping-frequency` (every
    /// method).
    #[command(flatten)]
    pub plots: PlotArgs,
}

/// The `--method` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MethodArg {
    /// State-space model (Eqs. 4-14) with the rational fit.
    Statespace,
    /// Nastran-style p-k method on the tabulated Q(ik).
    Pk,
    /// k-method (V-g) on the tabulated Q(ik).
    K,
}

/// The flutter search of the options: the open loop, or the closed loop with `--gains`.
pub fn search(asm: &Assembler, sweep: Sweep, gains: Option<&[f64]>, settings: &LocusSettings) -> Result<FlutterSearch> {
    // Progress in per-mille of the sweep range (stderr, terminal only; see `progress`).
    let reporter = crate::progress::Reporter::new("flutter sweep", 1000);
    let mut report = |p: SweepProgress| {
        reporter.tick((p.fraction * 1000.0).round() as u64, &format!("{} points, at {:.6e}", p.points, p.parameter))
    };
    let result: Result<FlutterSearch, SearchError> = match gains {
        Some(g) => {
            let gains = gains_for(&asm.assemble(sweep.flight(sweep.bounds().0)?)?, g)?;
            flutter_search_with_progress(&asero_flutter::ClosedLoop { open: asm, gains }, sweep, settings, &mut report)
        }
        None => flutter_search_with_progress(asm, sweep, settings, &mut report),
    };
    reporter.finish("sweep done");
    Ok(result?)
}

/// The `--loci` CSV: one row per branch and point.
pub fn loci_csv(r: &FlutterSearch) -> String {
    let mut s = String::from("q,velocity,density,branch,re,im,damping_ratio,frequency_rad_s\n");
    for b in &r.locus.branches {
        for (p, l) in r.locus.points.iter().zip(&b.roots) {
            let label = if b.label.contains(',') || b.label.contains('"') {
                format!("\"{}\"", b.label.replace('"', "\"\""))
            } else {
                b.label.clone()
            };
            writeln!(
                s,
                "{:e},{:e},{:e},{},{:e},{:e},{:e},{:e}",
                p.q,
                p.velocity,
                p.density,
                label,
                l.re,
                l.im,
                damping_ratio(*l),
                l.im.abs()
            )
            .unwrap();
        }
    }
    s
}

/// The counters behind a method's status.
#[derive(Serialize, Clone, Debug)]
#[serde(untagged)]
pub enum Counters {
    /// The state-space search.
    StateSpace(SearchDiagnostics),
    /// p-k.
    Pk(PkDiagnostics),
    /// k.
    K(KDiagnostics),
}

/// The report of `asero flutter`, every method: `--json` is this value
/// (docs/flutter-format.md), the text is [`FlutterReport::text`].
#[derive(Serialize, Clone, Debug)]
pub struct FlutterReport {
    /// `statespace`, `pk` or `k`.
    pub method: &'static str,
    /// The swept range.
    pub sweep: Sweep,
    /// Flutter crossings (onsets and ends) in the range.
    pub flutter: Vec<FlutterPoint>,
    /// Divergence crossings (empty for the k method).
    pub divergence: Vec<DivergencePoint>,
    /// State space: crossings above the tabulated `k` (the fit extrapolates there).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub beyond_range: Option<Vec<FlutterPoint>>,
    /// p-k and k: crossings not reported, with the reason.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excluded: Option<Vec<ExcludedCrossing>>,
    /// How the method ended: `converged`, `flagged` or `not_converged`
    /// (docs/flutter-format.md).
    pub status: Status,
    /// The counters behind the status.
    pub diagnostics: Counters,
    /// State space: the number of points of the locus (text only).
    #[serde(skip)]
    pub points: usize,
}

impl FlutterReport {
    /// The report of a state-space search.
    pub fn statespace(r: &FlutterSearch) -> FlutterReport {
        FlutterReport {
            method: "statespace",
            sweep: r.locus.sweep,
            flutter: r.flutter.clone(),
            divergence: r.divergence.clone(),
            beyond_range: Some(r.beyond_range.clone()),
            excluded: None,
            status: r.status,
            diagnostics: Counters::StateSpace(r.diagnostics.clone()),
            points: r.locus.points.len(),
        }
    }

    /// The report of a p-k solution.
    pub fn pk(r: &asero_flutter::pk::PkResult) -> FlutterReport {
        FlutterReport {
            method: "pk",
            sweep: r.sweep,
            flutter: r.flutter.clone(),
            divergence: r.divergence.clone(),
            beyond_range: None,
            excluded: Some(r.excluded.clone()),
            status: r.status,
            diagnostics: Counters::Pk(r.diagnostics),
            points: 0,
        }
    }

    /// The report of a k-method solution.
    pub fn k(r: &asero_flutter::kmethod::KResult) -> FlutterReport {
        FlutterReport {
            method: "k",
            sweep: r.sweep,
            flutter: r.flutter.clone(),
            divergence: Vec::new(),
            beyond_range: None,
            excluded: Some(r.excluded.clone()),
            status: r.status,
            diagnostics: Counters::K(r.diagnostics),
            points: 0,
        }
    }

    /// The printed report: the flutter table, divergence, crossings beyond the table, and
    /// the work summary (state space) or the status with its counters (p-k, k).
    pub fn text(&self) -> String {
        let mut s = String::new();
        if self.method != "statespace" {
            writeln!(s, "{} method on the tabulated Q(ik)", self.method).unwrap();
        }
        self.flutter_table(&mut s);
        for d in &self.divergence {
            writeln!(
                s,
                "divergence: branch {} at q = {:.8e} (V = {:.6}), {:?}",
                d.branch, d.q, d.velocity, d.direction
            )
            .unwrap();
        }
        for f in self.beyond_range.iter().flatten() {
            writeln!(s, "beyond the tabulated k (not flutter: the fit extrapolates): branch {} crosses at q = {:.6e}, omega = {:.4} rad/s, k = {:.4}", f.branch, f.q, f.omega, f.k).unwrap();
        }
        match &self.diagnostics {
            Counters::StateSpace(st) => {
                writeln!(
                    s,
                    "status: {} ({} eigenvalue solves, {} points, {} forced steps{})",
                    self.status,
                    st.eigen_solves,
                    self.points,
                    st.forced_steps,
                    if st.truncated { ", TRUNCATED at max_points" } else { "" }
                )
                .unwrap();
                if st.unconverged_refinements > 0 {
                    writeln!(
                        s,
                        "warning: {} crossing(s) did not converge to the refinement tolerance",
                        st.unconverged_refinements
                    )
                    .unwrap();
                }
            }
            counters => {
                // The counters behind the status (a `flagged` status says which points to look at).
                let counts = serde_json::to_value(counters).expect("counters serialize");
                let counts: Vec<String> =
                    counts.as_object().map(|m| m.iter().map(|(k, v)| format!("{k} {v}")).collect()).unwrap_or_default();
                writeln!(s, "status: {} ({})", self.status, counts.join(", ")).unwrap();
            }
        }
        s
    }

    fn flutter_table(&self, s: &mut String) {
        if self.flutter.is_empty() {
            writeln!(s, "no flutter in range").unwrap();
            return;
        }
        writeln!(
            s,
            "{:<24} {:>15} {:>13} {:>13} {:>12} {:>9}  direction",
            "branch", "q", "omega rad/s", "V", "density", "k"
        )
        .unwrap();
        for f in &self.flutter {
            let dir = match f.direction {
                Direction::Destabilizing => match f.restabilizes_at_q {
                    Some(q) => format!("onset (hump: stable again at q = {q:.6e})"),
                    None => "onset".into(),
                },
                Direction::Stabilizing => "end".into(),
            };
            writeln!(
                s,
                "{:<24} {:>15.8e} {:>13.6} {:>13.6} {:>12.5e} {:>9.5}  {dir}",
                f.branch, f.q, f.omega, f.velocity, f.density, f.k
            )
            .unwrap();
        }
    }
}

/// A p-k or k run: its report, and its branches for the damping/frequency plot.
fn frequency_domain(args: &FlutterArgs) -> Result<()> {
    if args.gains.is_some() {
        bail!("--gains: the p-k and k methods here are open loop; use --method statespace for a closed loop");
    }
    if args.loci.is_some() {
        bail!("--loci: only the state-space method writes loci");
    }
    let model = crate::files::read_model(&args.model)?;
    let sweep = args.sweep.sweep()?;
    use crate::plots::FrequencyBranch;
    let (report, branches) = match args.method {
        MethodArg::Pk => {
            let r = asero_flutter::pk::pk_flutter(&model, sweep, &asero_flutter::pk::PkSettings::default())?;
            let branches: Vec<FrequencyBranch> = r
                .branches
                .iter()
                .map(|b| FrequencyBranch {
                    label: b.label.clone(),
                    points: b.points.iter().map(|p| (p.q, p.velocity, p.damping_g, p.omega)).collect(),
                })
                .collect();
            (FlutterReport::pk(&r), branches)
        }
        MethodArg::K => {
            let r = asero_flutter::kmethod::k_method(&model, sweep, &asero_flutter::kmethod::KSettings::default())?;
            let branches: Vec<FrequencyBranch> = r
                .branches
                .iter()
                .map(|b| FrequencyBranch {
                    label: b.label.clone(),
                    points: b.points.iter().map(|p| (p.q, p.velocity, p.damping_g, p.omega)).collect(),
                })
                .collect();
            (FlutterReport::k(&r), branches)
        }
        MethodArg::Statespace => unreachable!("handled by run"),
    };
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        let figure = crate::plots::flutter_frequency_domain(&model.name, report.method, &sweep, &branches)?;
        plotted = crate::plots::write(dir, args.plots.plot_format, "damping-frequency", &figure)?;
    }
    print_report(&report, args.json, &plotted);
    Ok(())
}

fn print_report(report: &FlutterReport, json: bool, plotted: &[PathBuf]) {
    if json {
        println!("{}", serde_json::to_string_pretty(report).expect("a flutter report serializes"));
        return;
    }
    print!("{}", report.text());
    if !plotted.is_empty() {
        println!("{}", crate::plots::written(plotted));
    }
}

/// Runs `asero flutter`.
pub fn run(args: &FlutterArgs) -> Result<()> {
    if args.method != MethodArg::Statespace {
        return frequency_domain(args);
    }
    let sweep = args.sweep.sweep()?;
    sweep.validate()?;
    let (model, asm) = prepare(&args.model, &args.fit)?;
    let settings = LocusSettings { omega_max: args.omega_max, ..LocusSettings::default() };
    let r = search(&asm, sweep, args.gains.as_deref(), &settings)?;
    if let Some(p) = &args.loci {
        crate::files::write_atomic(p, loci_csv(&r).as_bytes())?;
    }
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        for (stem, figure) in crate::plots::flutter_statespace(&model.name, &r)? {
            plotted.extend(crate::plots::write(dir, args.plots.plot_format, stem, &figure)?);
        }
    }
    print_report(&FlutterReport::statespace(&r), args.json, &plotted);
    Ok(())
}
