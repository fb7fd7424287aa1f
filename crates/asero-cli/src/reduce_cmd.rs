//! `asero reduce`: the reduced-order system (Karpel's Eqs. 15-25) at one flight
//! condition, written in the schema of `asero ss` (JSON, .mat, .npz or .csv).

use crate::acquire::{gains_for, prepare};
use crate::args::{FitSource, FlightArgs};
use crate::labels::Unresolved;
use anyhow::{Result, bail};
use asero_model::Model;
use asero_reduce::{Method, ReductionSpec, Selection};
use asero_statespace::SystemFile;
use std::path::PathBuf;

/// The reduction method (`--method`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceMethod {
    /// Mode truncation: the eliminated states are set to zero.
    Truncation,
    /// Static residualization, Eqs. (19)-(20).
    Static,
    /// Dynamic residualization, Eqs. (21)-(24).
    Dynamic,
}

impl ReduceMethod {
    /// The crate's method.
    pub fn method(self) -> Method {
        match self {
            ReduceMethod::Truncation => Method::Truncation,
            ReduceMethod::Static => Method::StaticResidualization,
            ReduceMethod::Dynamic => Method::DynamicResidualization,
        }
    }
}

/// `asero reduce MODEL [fit source] --q Q --velocity V (--eliminate LIST | --eliminate-highest N)
/// --method truncation|static|dynamic [--gains ..] [--out FILE]`.
#[derive(clap::Args, Clone, Debug)]
pub struct ReduceArgs {
    /// The model file.
    pub model: PathBuf,
    /// Where the aerodynamic fit comes from.
    #[command(flatten)]
    pub fit: FitSource,
    /// The flight condition.
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Modes to eliminate, comma-separated: mode names or 0-based mode indices.
    #[arg(
        long,
        value_delimiter = ',',
        value_name = "MODES",
        required_unless_present = "eliminate_highest",
        conflicts_with = "eliminate_highest"
    )]
    pub eliminate: Option<Vec<String>>,
    /// Eliminate the N modes of highest natural frequency (ranked by K_ii / M_ii at q = 0;
    /// 1 to n_modes - 1).
    #[arg(long, value_name = "N", value_parser = crate::limits::at_least_one)]
    pub eliminate_highest: Option<usize>,
    /// Reduction method.
    #[arg(long, value_enum)]
    pub method: ReduceMethod,
    /// Closed-loop gains G_c (n_u x n_y, row by row): the reduced closed loop, Eq. (25);
    /// each in [-1e6, 1e6].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::limits::gain)]
    pub gains: Option<Vec<f64>>,
    /// Output file: .json, .mat, .npz or .csv, by extension; JSON on stdout when absent.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The selection of `--eliminate` (names or 0-based indices) or `--eliminate-highest`.
pub fn selection(eliminate: Option<&[String]>, highest: Option<usize>, model: &Model) -> Result<Selection> {
    if let Some(n) = highest {
        if n == 0 {
            bail!("--eliminate-highest 0: nothing to eliminate");
        }
        if n >= model.n_modes() {
            bail!("--eliminate-highest {n}: the model has {} modes and at least one must be retained", model.n_modes());
        }
        return Ok(Selection::Highest(n));
    }
    let list = eliminate.unwrap_or_default();
    if list.is_empty() {
        bail!("give --eliminate MODES or --eliminate-highest N");
    }
    let mut ix = Vec::new();
    for tok in list.iter().map(|t| t.trim()) {
        let i = crate::labels::name_or_index(tok, &model.modes).map_err(|e| match e {
            Unresolved::Neither => anyhow::anyhow!(
                "--eliminate: unknown mode '{tok}': neither a mode name nor a 0-based index (modes: {})",
                model.modes.join(", ")
            ),
            Unresolved::OutOfRange(i) => {
                anyhow::anyhow!("--eliminate: mode index {i} is out of range: the model has {} modes", model.n_modes())
            }
        })?;
        if !ix.contains(&i) {
            ix.push(i);
        }
    }
    Ok(Selection::Indices(ix))
}

/// Runs `asero reduce`.
pub fn run(args: &ReduceArgs) -> Result<()> {
    let format = crate::system_cmd::output_format(args.out.as_deref())?;
    let flight = args.flight.flight()?;
    let (model, asm) = prepare(&args.model, &args.fit)?;
    let eliminate = selection(args.eliminate.as_deref(), args.eliminate_highest, &model)?;
    let spec = ReductionSpec { method: args.method.method(), eliminate };
    // The family ranks `Highest` at q = 0 and checks rigid-body modes on the structure.
    let family = asero_reduce::ReducedFamily::new(asm, spec)?;
    let mut sys = family.system(flight)?;
    if let Some(g) = &args.gains {
        let gains = gains_for(&sys, g)?;
        sys = sys.closed_loop(&gains)?;
    }
    crate::system_cmd::write_system(&SystemFile::from_system(&model.name, &sys), format, args.out.as_deref())
}
