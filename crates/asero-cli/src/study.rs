//! `asero study`: Karpel's "Numerical Example" on any model. The full model's open- and
//! closed-loop flutter, then for 1..=N eliminated highest-frequency modes the flutter of
//! the truncated, statically and dynamically residualized models and their errors
//! (Table 1), regular vs special constraints for the full model (Table 2), model sizes and
//! time per root extraction (Table 3), and the error ratios residualization / truncation.
//! Schema: docs/study-format.md.

use crate::fit::FitSource;
use crate::flutter_cmd::SweepArgs;
use crate::system_cmd::gains_for;
use anyhow::{Context, Result, bail};
use asero_flutter::{ClosedLoop, Direction, FlutterPoint, LocusSettings, Sweep, SystemFamily, flutter_search};
use asero_model::Model;
use asero_reduce::{Method, ReducedFamily, ReductionSpec, Selection};
use asero_statespace::{Assembler, FlightCondition, StateSpace};
use faer::Mat;
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// What the study runs on without MODEL: the default fighter-like wing
/// (`asero_wing::Samples::fighter_wing()`, built from the embedded planform
/// `fixtures/planform/fighter-wing.ron` by the doublet-lattice and beam code), its sweep
/// (`Samples::fighter_wing_flight()`: sea level, 22.5 to 450 m/s) and its gains
/// (`Samples::fighter_wing_gains()`, unless `--gains` is given).
const DEFAULT_LABEL: &str = "fighter wing (embedded default: fixtures/planform/fighter-wing.ron, built by asero-wing)";

/// `asero study [MODEL] [fit source] [(--velocity V --q-max Q | --density RHO --v-max V)]
/// [--eliminate-up-to N] [--constraints regular|special] [--gains ..] [--json]`.
///
/// Without MODEL the default fighter wing (`asero_wing::Samples::fighter_wing()`) is
/// studied with its default gains, and without a range its sweep is density 1.225, V from
/// 22.5 to 450 (SI units). `--constraints special`
/// fits twice (regular, and special:<the N eliminated modes>) and compares the full
/// model's flutter with each (Table 2); the reductions use the regular fit.
#[derive(clap::Args, Clone, Debug)]
#[command(
    after_help = "Without MODEL the default model is studied: the fighter-like wing on a roll sting built from fixtures/planform/fighter-wing.ron (docs/planform-format.md; the same as fixtures/fighter-wing.ron), with its default gains unless --gains is given; without a range its sweep is --density 1.225 with V from 22.5 to 450 (m/s). HA145B: asero study fixtures/ha145b.ron --density 1.1468e-7 --v-min 1000 --v-max 20000. Each model's first destabilizing flutter point in the range is compared with the full model's. --constraints special fits twice (regular, and special:<the N eliminated modes>) and compares the full model's flutter with each. Output: docs/study-format.md."
)]
pub struct StudyArgs {
    /// The model file (default: the fighter wing of asero-wing, with its gains).
    pub model: Option<PathBuf>,
    /// Where the aerodynamic fit comes from (`--constraints special` compares regular
    /// and special constraints).
    #[command(flatten)]
    pub fit: FitSource,
    /// The swept range (default for the default model: --density 1.225 --v-min 22.5
    /// --v-max 450).
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Largest number N of highest-frequency modes eliminated (default min(5, n_modes - 1)).
    #[arg(long, value_name = "N")]
    pub eliminate_up_to: Option<usize>,
    /// Closed-loop gains G_c (n_u x n_y, row by row): closed-loop flutter too.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub gains: Option<Vec<f64>>,
    /// Root extractions timed per model (Table 3).
    #[arg(long, default_value_t = 200, value_name = "COUNT")]
    pub repetitions: usize,
    /// Print JSON (docs/study-format.md).
    #[arg(long)]
    pub json: bool,
    /// Plots (docs/plots.md): `study-open-loop` (and `study-closed-loop` with --gains), the
    /// q_f and omega_f errors of the three reductions against the number of eliminated modes.
    #[command(flatten)]
    pub plots: crate::plots::PlotArgs,
}

/// One flutter point of the study.
#[derive(Clone, Copy, Debug)]
struct Point {
    q: f64,
    omega: f64,
    velocity: f64,
}

/// Open- and closed-loop flutter of one model.
#[derive(Clone, Copy, Debug)]
struct Pair {
    open: Option<Point>,
    closed: Option<Point>,
}

/// The first destabilizing flutter point in the range.
fn first_onset<F: SystemFamily>(f: F, sweep: Sweep, gains: Option<&Mat<f64>>) -> Result<Option<Point>> {
    let settings = LocusSettings::default();
    let r = match gains {
        Some(g) => flutter_search(&ClosedLoop { open: f, gains: g.clone() }, sweep, &settings)?,
        None => flutter_search(&f, sweep, &settings)?,
    };
    Ok(r.flutter.iter().find(|p| p.direction == Direction::Destabilizing).map(|p: &FlutterPoint| Point {
        q: p.q,
        omega: p.omega,
        velocity: p.velocity,
    }))
}

fn pair<F: SystemFamily + Copy>(f: F, sweep: Sweep, gains: Option<&Mat<f64>>) -> Result<Pair> {
    Ok(Pair {
        open: first_onset(f, sweep, None)?,
        closed: match gains {
            Some(g) => first_onset(f, sweep, Some(g))?,
            None => None,
        },
    })
}

fn pct(x: f64, reference: f64) -> f64 {
    100.0 * (x - reference) / reference
}

fn point_json(p: Option<Point>, reference: Option<Point>) -> Value {
    match p {
        None => Value::Null,
        Some(p) => {
            let mut v = json!({"q": p.q, "omega": p.omega, "velocity": p.velocity});
            if let Some(r) = reference {
                v["q_error_pct"] = json!(pct(p.q, r.q));
                v["omega_error_pct"] = json!(pct(p.omega, r.omega));
            }
            v
        }
    }
}

fn method_name(m: Method) -> &'static str {
    match m {
        Method::Truncation => "truncation",
        Method::StaticResidualization => "static",
        Method::DynamicResidualization => "dynamic",
    }
}

const METHODS: [Method; 3] = [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization];

/// One row of Table 1.
struct Row {
    eliminated: usize,
    names: Vec<String>,
    results: [Pair; 3],
}

/// Mean seconds per root extraction of `sys` over `reps` calls.
fn time_roots(sys: &StateSpace, reps: usize) -> f64 {
    let reps = reps.max(1);
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(asero_flutter::eigen::system_roots(&sys.Z, &sys.A, asero_flutter::eigen::Vectors::None));
    }
    t.elapsed().as_secs_f64() / reps as f64
}

/// How good a fit of the study is (from its report, or computed for a `--fit` file).
#[derive(Clone, Debug)]
struct FitQuality {
    normalized_error: f64,
    max_term_error: f64,
    status: Option<asero_rfa::FitStatus>,
    aero_states: usize,
}

impl FitQuality {
    fn json(&self) -> Value {
        json!({
            "normalized_error": self.normalized_error,
            "max_term_error": self.max_term_error,
            "status": self.status.map(|s| s.as_str()),
            "aero_states": self.aero_states,
        })
    }
}

fn assembler(model: &Model, fit: &FitSource, label: &str) -> Result<(Assembler, FitQuality)> {
    let f = crate::fit::obtain_fit_with_errors(fit, model)?;
    let quality = FitQuality {
        normalized_error: f.errors.normalized_error,
        max_term_error: f.errors.max_term_error,
        status: f.status,
        aero_states: f.approximation.aero_states(),
    };
    Ok((Assembler::new(model, &f.approximation).with_context(|| label.to_string())?, quality))
}

/// Runs `asero study`.
pub fn run(args: &StudyArgs) -> Result<()> {
    let (model, label) = match &args.model {
        Some(p) => (crate::files::read_model(p)?, p.display().to_string()),
        None => (asero_wing::Samples::fighter_wing(), DEFAULT_LABEL.to_string()),
    };
    let s = &args.sweep;
    let no_range = s.velocity.is_none() && s.q_max.is_none() && s.density.is_none() && s.v_max.is_none();
    let sweep = if no_range && args.model.is_none() {
        let f = asero_wing::Samples::fighter_wing_flight();
        Sweep::Velocity { density: f.density, v_min: s.v_min.unwrap_or(f.v_min), v_max: f.v_max }
    } else {
        s.sweep()?
    };
    sweep.validate()?;
    let n_modes = model.n_modes();
    if n_modes < 2 {
        bail!("the model has {n_modes} mode(s): a study needs at least two (one retained, one eliminated)");
    }
    let n_max = args.eliminate_up_to.unwrap_or(5.min(n_modes - 1));
    if n_max == 0 {
        bail!("--eliminate-up-to 0: nothing to eliminate");
    }
    if n_max >= n_modes {
        bail!(
            "--eliminate-up-to {n_max}: the model has {n_modes} modes and at least one must be retained (N <= {})",
            n_modes - 1
        );
    }
    let special = args.fit.options.constraints.as_deref().map(str::trim) == Some("special");
    let mut regular_fit = args.fit.clone();
    if special {
        regular_fit.options.constraints = Some("regular".into());
    }
    let (asm, regular_quality) = assembler(&model, &regular_fit, &label)?;
    crate::system_cmd::warn_left_out(&model);

    let rest = match sweep {
        Sweep::DynamicPressure { velocity, q_min, .. } => FlightCondition::new(q_min, velocity)?,
        Sweep::Velocity { density, v_min, .. } => FlightCondition::from_density(density, v_min)?,
    };
    let default_gains = args.model.is_none().then(asero_wing::Samples::fighter_wing_gains);
    let gain_list = args.gains.as_ref().or(default_gains.as_ref());
    let gains = match gain_list {
        Some(g) => Some(gains_for(&asm.assemble(rest)?, g)?),
        None => None,
    };
    let gains = gains.as_ref();

    // Progress: one step per flutter case (full, each reduction, the special fit's model).
    let cases = 1 + 3 * n_max + usize::from(special);
    let progress = crate::progress::Reporter::new("study", cases as u64);
    let mut done = 0u64;
    let full = pair(&asm, sweep, gains)?;
    done += 1;
    progress.tick(done, "full model");
    let mut rows = Vec::new();
    for n in 1..=n_max {
        let mut results = [Pair { open: None, closed: None }; 3];
        let mut names = Vec::new();
        for (j, m) in METHODS.iter().enumerate() {
            let fam = ReducedFamily::new(asm.clone(), ReductionSpec { method: *m, eliminate: Selection::Highest(n) })
                .with_context(|| format!("eliminating the {n} highest modes by {}", method_name(*m)))?;
            if names.is_empty() {
                names = fam.eliminated(rest.velocity)?.iter().map(|&i| model.modes[i].clone()).collect();
            }
            results[j] = pair(&fam, sweep, gains)?;
            done += 1;
            progress.tick(done, &format!("{n} eliminated, {}", method_name(*m)));
        }
        rows.push(Row { eliminated: n, names, results });
    }

    // Table 2: regular vs special constraints (the full model).
    let constraints = if special {
        let names = &rows[n_max - 1].names;
        let ix: Vec<String> = names.iter().map(|n| model.mode_index(n).expect("a model mode").to_string()).collect();
        let mut sf = args.fit.clone();
        sf.options.constraints = Some(format!("special:{}", ix.join(",")));
        let (sasm, special_quality) = assembler(&model, &sf, &label)?;
        let sgains = match gain_list {
            Some(g) => Some(gains_for(&sasm.assemble(rest)?, g)?),
            None => None,
        };
        let p = pair(&sasm, sweep, sgains.as_ref())?;
        done += 1;
        progress.tick(done, "special constraints");
        Some((names.clone(), p, special_quality))
    } else {
        None
    };
    progress.finish(&format!("{cases} flutter cases"));

    // Plots: the errors of Table 1 as bars against the number eliminated.
    let mut plotted = Vec::new();
    if let Some(dir) = &args.plots.plot {
        let loops: Vec<(&str, &str, bool)> = if gains.is_some() {
            vec![("study-open-loop", "open loop", false), ("study-closed-loop", "closed loop", true)]
        } else {
            vec![("study-open-loop", "open loop", false)]
        };
        for (stem, title, cl) in loops {
            let reference = if cl { full.closed } else { full.open };
            let errors: crate::plots::StudyErrors = rows
                .iter()
                .map(|row| {
                    std::array::from_fn(|j| {
                        let p = if cl { row.results[j].closed } else { row.results[j].open };
                        match (p, reference) {
                            (Some(p), Some(r)) => Some((pct(p.q, r.q), pct(p.omega, r.omega))),
                            _ => None,
                        }
                    })
                })
                .collect();
            match crate::plots::study(&model.name, title, &errors) {
                Some(figure) => plotted.extend(crate::plots::write(dir, args.plots.plot_format, stem, &figure)?),
                None => eprintln!(
                    "note: no {title} flutter errors to plot (no flutter point of the full model or of any reduced model in the range); {stem} not written"
                ),
            }
        }
    }

    // Table 3: sizes and time per root extraction at the full model's flutter condition.
    let at = match full.open {
        Some(p) => FlightCondition::new(p.q, p.velocity)?,
        None => match sweep {
            Sweep::DynamicPressure { velocity, q_max, .. } => FlightCondition::new(q_max, velocity)?,
            Sweep::Velocity { density, v_max, .. } => FlightCondition::from_density(density, v_max)?,
        },
    };
    let mut timing = Vec::new();
    let full_sys = asm.assemble(at)?;
    timing.push(("full".to_string(), full_sys.n_states(), time_roots(&full_sys, args.repetitions)));
    for m in METHODS {
        let fam = ReducedFamily::new(asm.clone(), ReductionSpec { method: m, eliminate: Selection::Highest(n_max) })?;
        let sys = fam.system(at)?;
        timing.push((method_name(m).to_string(), sys.n_states(), time_roots(&sys, args.repetitions)));
    }

    // Summary: residualization errors as fractions of truncation's (|q error|).
    let ratio = |row: &Row, j: usize| -> Option<f64> {
        let f = full.open?;
        let t = pct(row.results[0].open?.q, f.q).abs();
        let e = pct(row.results[j].open?.q, f.q).abs();
        if t > 0.0 { Some(e / t) } else { None }
    };
    let mean = |j: usize| -> Option<f64> {
        let v: Vec<f64> = rows.iter().filter_map(|r| ratio(r, j)).collect();
        if v.is_empty() { None } else { Some(v.iter().sum::<f64>() / v.len() as f64) }
    };

    if args.json {
        let closed = |p: &Pair, r: Option<Point>| if gains.is_some() { Some(point_json(p.closed, r)) } else { None };
        let mut fullv = json!({"open_loop": point_json(full.open, None)});
        if let Some(c) = closed(&full, None) {
            fullv["closed_loop"] = c;
        }
        let mut reductions = Vec::new();
        for row in &rows {
            for (j, m) in METHODS.iter().enumerate() {
                let p = &row.results[j];
                let mut v = json!({"eliminated": row.eliminated, "eliminated_modes": row.names, "method": method_name(*m), "open_loop": point_json(p.open, full.open)});
                if let Some(c) = closed(p, full.closed) {
                    v["closed_loop"] = c;
                }
                reductions.push(v);
            }
        }
        let mut out = json!({
            "model": model.name,
            "sweep": sweep,
            "n_modes": n_modes,
            "eliminate_up_to": n_max,
            "full": fullv,
            "fit": regular_quality.json(),
            "reductions": reductions,
            "timing": {
                "flight": at,
                "repetitions": args.repetitions.max(1),
                "eliminated": n_max,
                "models": timing.iter().map(|(m, n, t)| json!({"model": m, "n_states": n, "seconds_per_root_extraction": t})).collect::<Vec<_>>(),
            },
            "summary": {
                "per_eliminated": rows.iter().map(|r| json!({"eliminated": r.eliminated, "static_over_truncation": ratio(r, 1), "dynamic_over_truncation": ratio(r, 2)})).collect::<Vec<_>>(),
                "mean_static_over_truncation": mean(1),
                "mean_dynamic_over_truncation": mean(2),
            },
        });
        if let Some((names, p, special_quality)) = &constraints {
            let mut reg = json!({"open_loop": point_json(full.open, None), "fit": regular_quality.json()});
            let mut sp = json!({"open_loop": point_json(p.open, full.open), "fit": special_quality.json()});
            if gains.is_some() {
                reg["closed_loop"] = point_json(full.closed, None);
                sp["closed_loop"] = point_json(p.closed, full.closed);
            }
            out["constraints"] = json!({"special_modes": names, "regular": reg, "special": sp});
        }
        println!("{}", serde_json::to_string_pretty(&out).unwrap());
        return Ok(());
    }

    let mut s = String::new();
    let fmt_pt = |p: Option<Point>| match p {
        Some(p) => format!("q_f = {:.6e}, omega_f = {:.5} rad/s, V_f = {:.4}", p.q, p.omega, p.velocity),
        None => "no flutter in range".into(),
    };
    writeln!(s, "study of {} ({} modes), {:?}", label, n_modes, sweep).unwrap();
    writeln!(
        s,
        "fit ({} aerodynamic states): normalized error {:.4e}, max term error {:.4e}",
        regular_quality.aero_states, regular_quality.normalized_error, regular_quality.max_term_error
    )
    .unwrap();
    writeln!(s, "full model, open loop:   {}", fmt_pt(full.open)).unwrap();
    if gains.is_some() {
        writeln!(s, "full model, closed loop: {}", fmt_pt(full.closed)).unwrap();
    }
    let cell = |p: Option<Point>, r: Option<Point>, q: bool| match (p, r) {
        (Some(p), Some(r)) => format!("{:>11.4}", if q { pct(p.q, r.q) } else { pct(p.omega, r.omega) }),
        (None, _) => format!("{:>11}", "none"),
        _ => format!("{:>11}", "-"),
    };
    let loops: Vec<(&str, bool)> =
        if gains.is_some() { vec![("open loop", false), ("closed loop", true)] } else { vec![("open loop", false)] };
    for (title, cl) in loops {
        let reference = if cl { full.closed } else { full.open };
        writeln!(s, "\nTable 1 ({title}): flutter errors, % of the full model").unwrap();
        writeln!(
            s,
            "{:>4}  {:>11} {:>11} {:>11}  {:>11} {:>11} {:>11}  eliminated",
            "N", "q trunc", "q static", "q dynamic", "w trunc", "w static", "w dynamic"
        )
        .unwrap();
        for row in &rows {
            let get = |j: usize| if cl { row.results[j].closed } else { row.results[j].open };
            writeln!(
                s,
                "{:>4}  {} {} {}  {} {} {}  {}",
                row.eliminated,
                cell(get(0), reference, true),
                cell(get(1), reference, true),
                cell(get(2), reference, true),
                cell(get(0), reference, false),
                cell(get(1), reference, false),
                cell(get(2), reference, false),
                row.names.join(", ")
            )
            .unwrap();
        }
    }
    if let Some((names, p, special_quality)) = &constraints {
        let shift = |x: Option<Point>, r: Option<Point>| match (x, r) {
            (Some(x), Some(r)) => {
                format!("  (q_f {:+.4} %, omega_f {:+.4} % of regular)", pct(x.q, r.q), pct(x.omega, r.omega))
            }
            _ => String::new(),
        };
        writeln!(s, "\nTable 2: full model with regular and special constraints (special: {})", names.join(", "))
            .unwrap();
        writeln!(s, "  regular, open loop:   {}", fmt_pt(full.open)).unwrap();
        writeln!(s, "  special, open loop:   {}{}", fmt_pt(p.open), shift(p.open, full.open)).unwrap();
        if gains.is_some() {
            writeln!(s, "  regular, closed loop: {}", fmt_pt(full.closed)).unwrap();
            writeln!(s, "  special, closed loop: {}{}", fmt_pt(p.closed), shift(p.closed, full.closed)).unwrap();
        }
        writeln!(s, "  fit errors ({} aerodynamic states; the special constraints fix more coefficients, so their fit is poorer):", regular_quality.aero_states).unwrap();
        writeln!(s, "    {:<10} {:>17} {:>15}  status", "fit", "normalized error", "max term error").unwrap();
        for (name, q) in [("regular", &regular_quality), ("special", special_quality)] {
            let status = q.status.map_or("(fit file)", |st| st.as_str());
            writeln!(s, "    {:<10} {:>17.4e} {:>15.4e}  {status}", name, q.normalized_error, q.max_term_error)
                .unwrap();
        }
    }
    writeln!(
        s,
        "\nTable 3: size and time per root extraction ({} eliminated; {} repetitions at q = {:.6e}, V = {:.4})",
        n_max,
        args.repetitions.max(1),
        at.q,
        at.velocity
    )
    .unwrap();
    writeln!(s, "{:<12} {:>6} {:>16}", "model", "n", "ms per extraction").unwrap();
    for (m, n, t) in &timing {
        writeln!(s, "{:<12} {:>6} {:>16.5}", m, n, t * 1e3).unwrap();
    }
    let f = |x: Option<f64>| x.map(|x| format!("{:.1}%", 100.0 * x)).unwrap_or_else(|| "-".into());
    writeln!(
        s,
        "\nopen-loop q_f error relative to truncation's (mean over N): static {}, dynamic {}",
        f(mean(1)),
        f(mean(2))
    )
    .unwrap();
    if !plotted.is_empty() {
        writeln!(s, "{}", crate::plots::written(&plotted)).unwrap();
    }
    print!("{s}");
    Ok(())
}
