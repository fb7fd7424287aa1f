//! `asero ss` (the state-space system at one flight condition, as JSON or an export) and
//! `asero roots` (its roots, labelled by their origin), and the system writer that
//! `asero reduce` shares.

use crate::acquire::{gains_for, prepare};
use crate::args::SystemArgs;
use crate::labels::damping_ratio;
use crate::numbers::{sig, sig_digits};
use crate::table::{Align, Table};
use anyhow::{Context, Result};
use asero_statespace::{FlightCondition, SystemFile};
use serde::Serialize;
use std::path::PathBuf;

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
    /// How the gusts enter: `noise` (unit white noise through the shaping filters) or
    /// `velocity` (the gust velocity w_g and its rate as inputs, two per gust column, no
    /// filter states); docs/statespace-format.md, "Gust inputs".
    #[arg(long, value_enum, default_value_t = GustInputArg::Noise)]
    pub gust_input: GustInputArg,
}

/// `--gust-input` of `asero ss`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GustInputArg {
    /// Unit-intensity white noise through the gust filters (the default).
    Noise,
    /// The gust velocity and its rate.
    Velocity,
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

/// Runs `asero ss`.
pub fn run_ss(args: &SsArgs) -> Result<()> {
    let format = output_format(args.out.as_deref())?;
    let a = &args.system;
    let flight = a.flight.flight()?;
    let (model, asm) = prepare(&a.model, &a.fit)?;
    let input = match args.gust_input {
        GustInputArg::Noise => asero_statespace::GustInput::Filters,
        GustInputArg::Velocity => asero_statespace::GustInput::Velocity,
    };
    let mut sys = asm.assemble_with(flight, &input)?;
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
    use asero_io::export::{ExportFormat, check_system, system_to_csv, system_to_mat, system_to_npz};
    let name = out.map_or_else(|| "stdout".to_string(), |p| p.display().to_string());
    // Every format refuses a non-finite entry (JSON would write it as null).
    check_system(file).with_context(|| format!("{name}: the system at {}", flight_text(&file.flight)))?;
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
        Some(p) => {
            crate::files::write_atomic(p, &bytes)?;
            Ok(crate::files::announce("system", p)?)
        }
        None => Ok(crate::terminal::out_bytes(&bytes)?),
    }
}

/// A flight condition in an error message.
fn flight_text(f: &FlightCondition) -> String {
    format!("q = {}, V = {}", crate::limits::number(f.q), crate::limits::number(f.velocity))
}

/// Runs `asero roots`: the roots at the flight condition, each labelled by tracking it
/// from `q = 0` at the same speed.
pub fn run_roots(args: &RootsArgs) -> Result<()> {
    let a = &args.system;
    let flight = a.flight.flight()?;
    let (model, asm) = prepare(&a.model, &a.fit)?;
    let family: Box<dyn asero_flutter::SystemFamily<Error = asero_statespace::StateSpaceError>> = match &a.gains {
        Some(g) => {
            let sys = asm.assemble(flight)?;
            let gains = gains_for(&sys, g)?;
            Box::new(asero_flutter::ClosedLoop { open: asm, gains })
        }
        None => Box::new(asm),
    };
    let labelled = asero_flutter::roots_at(family.as_ref(), flight, &asero_flutter::LocusSettings::default())?;
    let report = RootsReport {
        flight,
        units: model.units,
        roots: labelled
            .iter()
            .map(|(label, l)| LabelledRoot {
                branch: label.clone(),
                re: l.re,
                im: l.im,
                frequency: l.norm(),
                omega: l.im.abs(),
                hz: l.im.abs() / (2.0 * std::f64::consts::PI),
                damping_ratio: damping_ratio(*l),
            })
            .collect(),
    };
    if args.json {
        crate::terminal::outln(&serde_json::to_string_pretty(&report).expect("a roots report serializes"))?;
    } else {
        crate::terminal::out(&report.text())?;
    }
    Ok(())
}

/// One root of `asero roots`.
#[derive(Serialize, Clone, Debug)]
pub struct LabelledRoot {
    /// The branch label: the mode, lag, actuator or filter state it starts from at `q = 0`.
    pub branch: String,
    /// Real part, 1/s.
    pub re: f64,
    /// Imaginary part, rad/s.
    pub im: f64,
    /// `|λ|`, rad/s: the undamped natural frequency of a complex pair, the magnitude of a
    /// real root (the text's `|lambda|` column).
    pub frequency: f64,
    /// `|Im λ|`, rad/s: the damped frequency (0 for a real root), as the flutter tables'
    /// `omega`.
    pub omega: f64,
    /// `omega` in Hz (the text's `Hz` column).
    pub hz: f64,
    /// `ζ = −Re λ / |λ|`.
    pub damping_ratio: f64,
}

/// The report of `asero roots` (`--json` is this value; docs/flutter-format.md).
#[derive(Serialize, Clone, Debug)]
pub struct RootsReport {
    /// The flight condition.
    pub flight: FlightCondition,
    /// The roots, labelled.
    pub roots: Vec<LabelledRoot>,
    /// The model's unit system, for the units of the text (`None`: "model units").
    #[serde(skip)]
    pub units: Option<asero_model::Units>,
}

impl RootsReport {
    /// The printed table.
    pub fn text(&self) -> String {
        use std::fmt::Write as _;
        let f = &self.flight;
        let mut s = String::new();
        let u = crate::numbers::Quantities::of(self.units);
        writeln!(
            s,
            "roots at q = {} {}, V = {} {}, density = {} {}",
            sig(f.q),
            u.pressure,
            sig(f.velocity),
            u.velocity,
            sig(f.density),
            u.density
        )
        .unwrap();
        let mut t = Table::new(&[
            ("branch", Align::Left),
            ("Re (1/s)", Align::Right),
            ("Im (rad/s)", Align::Right),
            ("|lambda| (rad/s)", Align::Right),
            ("Hz", Align::Right),
            ("zeta", Align::Right),
        ]);
        for r in &self.roots {
            t.row(vec![
                r.branch.clone(),
                sig(r.re),
                sig(r.im),
                sig(r.frequency),
                sig(r.hz),
                sig_digits(r.damping_ratio, 5),
            ]);
        }
        s.push_str(&t.render());
        s
    }
}
