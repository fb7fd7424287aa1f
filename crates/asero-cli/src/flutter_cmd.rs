//! `asero flutter`: root loci, flutter and divergence points by the state-space method
//! (and, where `asero-flutter` provides them, the p-k and k methods on the tabulated data).

use crate::fit::FitSource;
use crate::system_cmd::{damping_ratio, gains_for, prepare};
use anyhow::{Result, bail};
use asero_flutter::{FlutterSearch, LocusSettings, SearchError, Sweep, SweepProgress, flutter_search_with_progress};
use asero_statespace::{Assembler, FlightCondition};
use std::fmt::Write as _;
use std::path::PathBuf;

/// The swept range: `--velocity V --q-max Q [--q-min]` or `--density RHO --v-max V [--v-min]`.
#[derive(clap::Args, Clone, Debug)]
pub struct SweepArgs {
    /// Fixed true air speed of a dynamic-pressure sweep.
    #[arg(long, requires = "q_max", conflicts_with_all = ["density", "v_max", "v_min"], allow_hyphen_values = true)]
    pub velocity: Option<f64>,
    /// Largest dynamic pressure of the sweep.
    #[arg(long, allow_hyphen_values = true)]
    pub q_max: Option<f64>,
    /// Smallest dynamic pressure (default 0).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub q_min: f64,
    /// Fixed density of a velocity sweep.
    #[arg(long, requires = "v_max", allow_hyphen_values = true)]
    pub density: Option<f64>,
    /// Largest speed of the sweep.
    #[arg(long, allow_hyphen_values = true)]
    pub v_max: Option<f64>,
    /// Smallest speed (default v_max / 20).
    #[arg(long, allow_hyphen_values = true)]
    pub v_min: Option<f64>,
}

impl SweepArgs {
    /// The sweep.
    pub fn sweep(&self) -> Result<Sweep> {
        Ok(match (self.velocity, self.q_max, self.density, self.v_max) {
            (Some(velocity), Some(q_max), None, None) => Sweep::DynamicPressure { velocity, q_min: self.q_min, q_max },
            (None, None, Some(density), Some(v_max)) => {
                Sweep::Velocity { density, v_min: self.v_min.unwrap_or(v_max / 20.0), v_max }
            }
            _ => bail!(
                "give either --velocity V --q-max Q (a q sweep at fixed speed) or --density RHO --v-max V (a speed sweep at fixed density)"
            ),
        })
    }
}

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
    pub plots: crate::plots::PlotArgs,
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
            let f = match sweep {
                Sweep::DynamicPressure { velocity, q_min, .. } => FlightCondition::new(q_min, velocity)?,
                Sweep::Velocity { density, v_min, .. } => FlightCondition::from_density(density, v_min)?,
            };
            let gains = gains_for(&asm.assemble(f)?, g)?;
            flutter_search_with_progress(&asero_flutter::ClosedLoop { open: asm, gains }, sweep, settings, &mut report)
        }
        None => flutter_search_with_progress(asm, sweep, settings, &mut report),
    };
    reporter.finish("sweep done");
    Ok(result?)
}

/// The `--json` form of a search.
pub fn json(r: &FlutterSearch) -> serde_json::Value {
    serde_json::json!({
        "method": "statespace",
        "sweep": r.locus.sweep,
        "flutter": r.flutter,
        "divergence": r.divergence,
        "beyond_range": r.beyond_range,
        "status": r.diagnostics,
    })
}

/// The printed flutter table.
pub fn table(r: &FlutterSearch) -> String {
    let mut s = String::new();
    if r.flutter.is_empty() {
        writeln!(s, "no flutter in range").unwrap();
    } else {
        writeln!(
            s,
            "{:<24} {:>15} {:>13} {:>13} {:>12} {:>9}  direction",
            "branch", "q", "omega rad/s", "V", "density", "k"
        )
        .unwrap();
        for f in &r.flutter {
            let dir = match f.direction {
                asero_flutter::Direction::Destabilizing => match f.restabilizes_at_q {
                    Some(q) => format!("onset (hump: stable again at q = {q:.6e})"),
                    None => "onset".into(),
                },
                asero_flutter::Direction::Stabilizing => "end".into(),
            };
            writeln!(
                s,
                "{:<24} {:>15.8e} {:>13.6} {:>13.6} {:>12.5e} {:>9.5}  {dir}",
                f.branch, f.q, f.omega, f.velocity, f.density, f.k
            )
            .unwrap();
        }
    }
    for d in &r.divergence {
        writeln!(s, "divergence: branch {} at q = {:.8e} (V = {:.6}), {:?}", d.branch, d.q, d.velocity, d.direction)
            .unwrap();
    }
    for f in &r.beyond_range {
        writeln!(s, "beyond the tabulated k (not flutter: the fit extrapolates): branch {} crosses at q = {:.6e}, omega = {:.4} rad/s, k = {:.4}", f.branch, f.q, f.omega, f.k).unwrap();
    }
    let st = &r.diagnostics;
    writeln!(
        s,
        "({} eigenvalue solves, {} points, {} forced steps{})",
        st.eigen_solves,
        r.locus.points.len(),
        st.forced_steps,
        if st.truncated { ", TRUNCATED at max_points" } else { "" }
    )
    .unwrap();
    if st.unconverged_refinements > 0 {
        writeln!(s, "warning: {} crossing(s) did not converge to the refinement tolerance", st.unconverged_refinements)
            .unwrap();
    }
    s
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

/// The text and JSON of a p-k or k result.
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
    let (name, flutter, divergence, excluded, status, diagnostics, branches) = match args.method {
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
            let d = serde_json::to_value(r.diagnostics)?;
            (
                "pk",
                r.flutter,
                r.divergence,
                serde_json::to_value(&r.excluded)?,
                serde_json::to_value(format!("{}", r.status))?,
                d,
                branches,
            )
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
            let d = serde_json::to_value(r.diagnostics)?;
            (
                "k",
                r.flutter,
                Vec::new(),
                serde_json::to_value(&r.excluded)?,
                serde_json::to_value(format!("{}", r.status))?,
                d,
                branches,
            )
        }
        MethodArg::Statespace => unreachable!("handled by run"),
    };
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        let figure = crate::plots::flutter_frequency_domain(&model.name, name, &sweep, &branches)?;
        plotted = crate::plots::write(dir, args.plots.plot_format, "damping-frequency", &figure)?;
    }
    if args.json {
        let v = serde_json::json!({"method": name, "sweep": sweep, "flutter": flutter, "divergence": divergence, "excluded": excluded, "status": status, "diagnostics": diagnostics});
        println!("{}", serde_json::to_string_pretty(&v).unwrap());
        return Ok(());
    }
    let search = FlutterSearch {
        locus: asero_flutter::Locus { sweep, points: Vec::new(), branches: Vec::new() },
        flutter,
        divergence,
        beyond_range: Vec::new(),
        status: asero_flutter::Status::Converged,
        diagnostics: asero_flutter::SearchDiagnostics {
            eigen_solves: 0,
            forced_steps: 0,
            unconverged_refinements: 0,
            truncated: false,
        },
    };
    let text = table(&search);
    // The last line is the state-space work summary; the frequency-domain status replaces it.
    let mut lines: Vec<&str> = text.lines().collect();
    lines.pop();
    println!("{} method on the tabulated Q(ik)", name);
    for l in lines {
        println!("{l}");
    }
    // The counters behind the status (a `Flagged` status says which points to look at).
    let counts: Vec<String> =
        diagnostics.as_object().map(|m| m.iter().map(|(k, v)| format!("{k} {v}")).collect()).unwrap_or_default();
    println!("status: {} ({})", status.as_str().unwrap_or(""), counts.join(", "));
    if !plotted.is_empty() {
        println!("{}", crate::plots::written(&plotted));
    }
    Ok(())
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
    if args.json {
        println!("{}", serde_json::to_string_pretty(&json(&r)).unwrap());
    } else {
        print!("{}", table(&r));
        if !plotted.is_empty() {
            println!("{}", crate::plots::written(&plotted));
        }
    }
    Ok(())
}
