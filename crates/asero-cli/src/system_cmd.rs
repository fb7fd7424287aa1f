//! `asero ss` (the state-space system at one flight condition, as JSON), `asero roots`
//! (its roots, labelled by their origin), and the flight-condition options they share.

use crate::fit::FitSource;
use anyhow::{Context, Result, bail};
use asero_model::Model;
use asero_statespace::{Assembler, FlightCondition, StateSpace, SystemFile};
use std::path::PathBuf;

/// One flight condition: `--q Q --velocity V`, or `--density RHO --velocity V`.
#[derive(clap::Args, Clone, Debug)]
pub struct FlightArgs {
    /// Dynamic pressure q (model units).
    #[arg(long, conflicts_with = "density", allow_hyphen_values = true)]
    pub q: Option<f64>,
    /// Air density rho (q = rho V^2 / 2).
    #[arg(long, allow_hyphen_values = true)]
    pub density: Option<f64>,
    /// True air speed V.
    #[arg(long, allow_hyphen_values = true)]
    pub velocity: f64,
}

impl FlightArgs {
    /// The flight condition.
    pub fn flight(&self) -> Result<FlightCondition> {
        Ok(match (self.q, self.density) {
            (Some(q), None) => FlightCondition::new(q, self.velocity)?,
            (None, Some(rho)) => FlightCondition::from_density(rho, self.velocity)?,
            _ => bail!("give --q Q or --density RHO with --velocity V"),
        })
    }
}

/// The system at one flight condition: the model, its fit, the flight condition and
/// optional closed-loop gains (shared by `asero ss` and `asero roots`).
#[derive(clap::Args, Clone, Debug)]
pub struct SystemArgs {
    /// The model file.
    pub model: PathBuf,
    /// Where the aerodynamic fit comes from.
    #[command(flatten)]
    pub fit: FitSource,
    /// The flight condition.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Closed-loop gains G_c (n_u x n_y, row by row; n_u values for one sensor).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub gains: Option<Vec<f64>>,
}

/// `asero ss MODEL (--fit FIT | fit options) --q Q --velocity V [--gains ..] [--out FILE]`.
#[derive(clap::Args, Clone, Debug)]
pub struct SsArgs {
    /// Model, fit, flight condition, gains.
    #[command(flatten)]
    pub system: SystemArgs,
    /// Output file: .json, .mat (MATLAB level 5), .npz (NumPy) or .csv, by extension
    /// (docs/statespace-format.md, docs/export.md); JSON on stdout when absent.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `asero roots MODEL (--fit FIT | fit options) --q Q --velocity V [--gains ..]`.
#[derive(clap::Args, Clone, Debug)]
pub struct RootsArgs {
    /// Model, fit, flight condition, gains.
    #[command(flatten)]
    pub system: SystemArgs,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Warns on stderr about control surfaces without actuators and gusts without filters,
/// which the state-space model leaves out.
pub fn warn_left_out(model: &Model) {
    for c in model.controls.iter().filter(|c| c.actuator.is_none()) {
        eprintln!("note: control '{}' has no actuator: it is locked (delta = 0) in the state-space model", c.name);
    }
    for g in model.gusts.iter().filter(|g| g.filter.is_none()) {
        eprintln!("note: gust '{}' has no filter: it is not an input of the state-space model", g.name);
    }
}

/// The model, its fit and the assembler.
pub fn prepare(model_path: &std::path::Path, fit: &FitSource) -> Result<(Model, Assembler)> {
    let model = crate::files::read_model(model_path)?;
    let approximation = crate::fit::obtain_fit(fit, &model)?;
    let asm = Assembler::new(&model, &approximation).with_context(|| format!("{}", model_path.display()))?;
    warn_left_out(&model);
    Ok((model, asm))
}

/// The gain matrix from a `--gains` list, for `sys`.
pub fn gains_for(sys: &StateSpace, gains: &[f64]) -> Result<faer::Mat<f64>> {
    Ok(sys.gains_from_list(gains)?)
}

/// Runs `asero ss`.
pub fn run_ss(args: &SsArgs) -> Result<()> {
    let format = output_format(args.out.as_deref())?;
    let a = &args.system;
    let flight = a.flight.flight()?;
    let (model, asm) = prepare(&a.model, &a.fit)?;
    let mut sys = asm.assemble(flight)?;
    if let Some(g) = &a.gains {
        let gains = gains_for(&sys, g)?;
        sys = sys.closed_loop(&gains)?;
    }
    write_system(&SystemFile::from_system(&model.name, &sys), format, args.out.as_deref())
}

/// The format of a system output file by its extension (JSON on stdout when absent);
/// called before any work so that a bad name fails at once.
pub fn output_format(out: Option<&std::path::Path>) -> Result<asero_io::export::ExportFormat> {
    Ok(match out {
        Some(p) => asero_io::export::ExportFormat::from_path(p)?,
        None => asero_io::export::ExportFormat::Json,
    })
}

/// Writes a system (`asero ss`, `asero reduce`) in `format` to `out` (atomically) or stdout.
pub fn write_system(
    file: &SystemFile,
    format: asero_io::export::ExportFormat,
    out: Option<&std::path::Path>,
) -> Result<()> {
    use asero_io::export::{ExportFormat, system_to_csv, system_to_mat, system_to_npz};
    let bytes = match format {
        ExportFormat::Json => {
            let mut text = serde_json::to_string(file).expect("a system serializes");
            text.push('\n');
            text.into_bytes()
        }
        ExportFormat::Mat => system_to_mat(file)?,
        ExportFormat::Npz => system_to_npz(file)?,
        ExportFormat::Csv => system_to_csv(file)?.into_bytes(),
    };
    match out {
        Some(p) => crate::files::write_atomic(p, &bytes),
        None => {
            use std::io::Write;
            std::io::stdout().write_all(&bytes)?;
            Ok(())
        }
    }
}

/// Runs `asero roots`: the roots at the flight condition, each labelled by tracking it
/// from `q = 0` at the same speed.
pub fn run_roots(args: &RootsArgs) -> Result<()> {
    let a = &args.system;
    let flight = a.flight.flight()?;
    let (_, asm) = prepare(&a.model, &a.fit)?;
    let family: Box<dyn asero_flutter::SystemFamily<Error = asero_statespace::StateSpaceError>> = match &a.gains {
        Some(g) => {
            let sys = asm.assemble(flight)?;
            let gains = gains_for(&sys, g)?;
            Box::new(asero_flutter::ClosedLoop { open: asm, gains })
        }
        None => Box::new(asm),
    };
    let labelled = asero_flutter::roots_at(family.as_ref(), flight, &asero_flutter::LocusSettings::default())?;
    if args.json {
        let rows: Vec<serde_json::Value> = labelled
            .iter()
            .map(|(label, l)| serde_json::json!({"branch": label, "re": l.re, "im": l.im, "frequency": l.norm(), "damping_ratio": damping_ratio(*l)}))
            .collect();
        println!("{}", serde_json::to_string_pretty(&serde_json::json!({"flight": flight, "roots": rows})).unwrap());
        return Ok(());
    }
    println!("roots at q = {}, V = {}, density = {}", flight.q, flight.velocity, flight.density);
    println!("{:<28} {:>16} {:>16} {:>14} {:>10}", "branch", "Re (1/s)", "Im (rad/s)", "|lambda|", "zeta");
    for (label, l) in &labelled {
        println!("{:<28} {:>16.6} {:>16.6} {:>14.6} {:>10.5}", label, l.re, l.im, l.norm(), damping_ratio(*l));
    }
    Ok(())
}

/// `ζ = −Re λ / |λ|` (1 for a root at zero).
pub fn damping_ratio(l: faer::c64) -> f64 {
    if l.norm() == 0.0 { 1.0 } else { -l.re / l.norm() }
}
