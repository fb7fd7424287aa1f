//! `asero build PLANFORM --out MODEL`: a model file from a planform file
//! (`docs/planform-format.md`), by `asero_wing::build`: beam modes, doublet-lattice
//! aerodynamics, control surfaces, gust, sensors.
//!
//! The planform (RON or JSON, by extension) is read here; the model is written atomically
//! through `crate::files`, and a summary (boxes, natural frequencies, build time) is
//! printed.

use crate::files;
use anyhow::{Context, Result};
use asero_model::Format;
use asero_wing::{Planform, Wing};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

/// Build a model file from a planform: beam modes on doublet-lattice boxes, control
/// surfaces, gust and sensors (docs/planform-format.md).
#[derive(clap::Args, Debug, Clone)]
pub struct BuildArgs {
    /// The planform file (.ron or .json).
    pub planform: PathBuf,
    /// Output model file (.ron or .json); written atomically.
    #[arg(long, value_name = "MODEL")]
    pub out: PathBuf,
}

/// Runs `asero build`.
pub fn run(args: &BuildArgs) -> Result<()> {
    let path = &args.planform;
    let format = Format::from_path(path).with_context(|| format!("{}", path.display()))?;
    let text = files::read_text(path)?;
    let planform = Planform::parse(&text, format).with_context(|| format!("{}", path.display()))?;
    files::refuse_input(&args.out)?;
    let start = Instant::now();
    let wing = Wing::new(&planform).with_context(|| format!("{}", path.display()))?;
    let model = wing.model().with_context(|| format!("{}", path.display()))?;
    let seconds = start.elapsed().as_secs_f64();
    files::write_model(&args.out, &model)?;
    Ok(crate::terminal::out(&summary(&wing, seconds, &args.out))?)
}

fn summary(wing: &Wing, seconds: f64, out: &std::path::Path) -> String {
    let p = &wing.planform;
    let mut s = String::new();
    writeln!(s, "model      {}", p.name).unwrap();
    writeln!(
        s,
        "sizes      {} boxes; {} modes, {} controls, {} gusts, {} sensors; Mach {}, {} k from {} to {}",
        wing.lattice.len(),
        wing.n_modes(),
        p.controls.len(),
        usize::from(p.gust.is_some()),
        p.sensors.len(),
        p.mach,
        p.reduced_frequencies.len(),
        p.reduced_frequencies[0],
        p.reduced_frequencies[p.reduced_frequencies.len() - 1]
    )
    .unwrap();
    writeln!(s, "modes      {:>3} {:>12} {:>16} {:>12}", "#", "name", "rad/s", "Hz").unwrap();
    for (i, w) in wing.modes.omega.iter().enumerate() {
        writeln!(
            s,
            "           {:>3} {:>12} {:>16.6} {:>12.6}",
            i + 1,
            wing.mode_names[i],
            w,
            w / (2.0 * std::f64::consts::PI)
        )
        .unwrap();
    }
    writeln!(s, "built in   {seconds:.3} s").unwrap();
    writeln!(s, "wrote      {}", out.display()).unwrap();
    s
}
