//! The argument groups that several commands share (clap `Args` structs flattened into
//! each command's own arguments): where the fit comes from ([`FitSource`], [`FitOptions`]),
//! one flight condition ([`FlightArgs`]), a swept range ([`SweepArgs`]), the system at one
//! flight condition ([`SystemArgs`]) and the plot options ([`PlotArgs`]).
//!
//! This module owns the flags and their parsing into library values; it runs nothing and
//! depends on no other module of the CLI but `limits`, whose value parsers range-check
//! every number as it is parsed (the ranges are stated in the messages and in
//! docs/limits.md).

use crate::limits;
use crate::numbers::sig;
use anyhow::{Result, bail};
use asero_flutter::Sweep;
use asero_statespace::FlightCondition;
use std::path::PathBuf;

/// The fit `--method` (`asero fit`) and `--fit-method` (commands that fit on the way) values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FitMethodArg {
    /// Karpel's minimum-state method: n_L lag states in total.
    Ms,
    /// Roger's method: n_L lags per column of Q.
    Roger,
}

/// How the fit places its lag roots (`--optimize-roots` values).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootSearchArg {
    /// Levenberg-Marquardt on the roots with D and E (the default).
    Gradient,
    /// Nelder-Mead over ln gamma (derivative free; 50-300 times slower).
    NelderMead,
}

/// How to make a fit: the options shared by `asero fit` and the commands that need one.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct FitOptions {
    /// Number of lag roots n_L (default min(6, n_k - 1) for n_k tables, or the number of
    /// --roots); `asero fit` also takes a range A..B (inclusive) and fits each n_L in it.
    #[arg(long, value_name = "N|A..B", value_parser = parse_lags)]
    pub lags: Option<Lags>,
    /// Starting lag coefficients gamma_i > 0, comma-separated, for the lag terms
    /// s/(s + gamma) (R = -diag(gamma)); optimized from there unless --fixed-roots.
    /// Default: gamma_i = 1.7 k_max (i/(n_L+1))^2 (ZAERO's default). Each in (0, 1000], at
    /// most 100 of them.
    #[arg(long, value_name = "G1,G2,..", value_delimiter = ',', allow_hyphen_values = true, value_parser = limits::root)]
    pub roots: Option<Vec<f64>>,
    /// How to optimize the lag roots: gradient (the default, also without this flag) or
    /// nelder-mead.
    #[arg(long, value_name = "METHOD", value_enum, num_args = 0..=1, default_missing_value = "gradient")]
    pub optimize_roots: Option<RootSearchArg>,
    /// Keep the lag roots where they start (ZAERO's formula, or --roots) instead of
    /// optimizing them.
    #[arg(long, conflicts_with = "optimize_roots")]
    pub fixed_roots: bool,
    /// Constraints of Eqs. (26)-(28): `regular` (the seed's: data match at k_max),
    /// `special:<modes>` (modes to be eliminated, comma-separated, by name or 0-based index),
    /// or a constraint-set file (.ron or .json). Default: regular, but a rigid-body mode's
    /// column matches Im Q at the lowest tabulated k, its damping as k -> 0, which sets the
    /// divergence of a free-free or free-rolling model (docs/fit-format.md).
    #[arg(long, value_name = "regular|special:<modes>|FILE")]
    pub constraints: Option<String>,
    /// The model's Mach set to use, for a model with several (`aero` a list of sets;
    /// default: the first, with a note); `asero flutter` takes a list (each set in turn).
    /// Each in [0, 100].
    #[arg(long, value_name = "M", value_delimiter = ',', allow_hyphen_values = true, value_parser = limits::mach)]
    pub mach: Vec<f64>,
}

/// `--lags`: one number of lags or an inclusive range of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lags {
    /// `N`.
    One(usize),
    /// `A..B`, `1 <= A <= B`.
    Range(usize, usize),
}

/// Most lags a fit takes (`--lags`, and the number of `--roots`): far beyond any
/// tabulation (the lags need `2 (n_k - 1)` equations per term), and a bound on the memory
/// a typo can ask for (docs/limits.md).
pub const MAX_LAGS: usize = 100;

/// An output folder (`--plot`, `--csv`): refused at once when a file that is not a folder
/// has its name, so that the work is not done first (the folder itself is made when the
/// results are written, so that a run that fails writes nothing).
pub fn output_folder(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    match std::fs::metadata(&path) {
        Ok(m) if !m.is_dir() => Err(format!("{text} exists and is not a folder")),
        _ => Ok(path),
    }
}

fn parse_lags(text: &str) -> Result<Lags, String> {
    let number = |t: &str| -> Result<usize, String> {
        let n = crate::limits::whole(t).ok_or_else(|| format!("'{t}' is not a whole number of lags"))?;
        if n == 0 {
            return Err("the number of lags must be at least 1".into());
        }
        if n > MAX_LAGS {
            return Err(format!(
                "{} lags is more than the limit of {MAX_LAGS} (MAX_LAGS in crates/asero-cli/src/args.rs: lags need \
                 2 (n_k - 1) equations per term, and real tabulations have 6-30 k)",
                t.trim()
            ));
        }
        Ok(n)
    };
    match text.split_once("..") {
        None => number(text).map(Lags::One),
        Some((a, b)) => {
            let (a, b) = (number(a)?, number(b)?);
            if a > b {
                return Err(format!("the range {text} is empty: write the smaller number first ({b}..{a})"));
            }
            Ok(Lags::Range(a, b))
        }
    }
}

/// Where a command gets its rational approximation: a fit file, or a fit made now from
/// the fit options.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct FitSource {
    /// A fit file written by `asero fit --out` (.ron or .json), instead of fitting; it must
    /// match the model (sizes and k list).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["fit_method", "lags", "roots", "optimize_roots", "fixed_roots", "constraints"])]
    pub fit: Option<PathBuf>,
    /// Fit method when fitting now (default ms); `--fit-method` because `--method` of
    /// `asero flutter` chooses the flutter method.
    #[arg(long = "fit-method", id = "fit_method", value_name = "ms|roger", value_enum)]
    pub method: Option<FitMethodArg>,
    /// The fit options (used when there is no --fit).
    #[command(flatten)]
    pub options: FitOptions,
    /// A fit already made in this run, for the Mach set it records (a run over several
    /// flight conditions fits each Mach set once, not once per altitude).
    #[arg(skip)]
    pub made: Vec<(asero_rfa::RationalApproximation, asero_rfa::ErrorReport)>,
}

/// One flight condition: `--q Q --velocity V`, or `--density RHO --velocity V`.
#[derive(clap::Args, Clone, Debug)]
pub struct FlightArgs {
    /// Dynamic pressure q (model units; 0 to 1e12).
    #[arg(long, conflicts_with = "density", allow_hyphen_values = true, value_parser = limits::dynamic_pressure)]
    pub q: Option<f64>,
    /// Air density rho (q = rho V^2 / 2; 0 to 1e6).
    #[arg(long, allow_hyphen_values = true, value_parser = limits::density)]
    pub density: Option<f64>,
    /// True air speed V (1e-6 to 1e8).
    #[arg(long, allow_hyphen_values = true, value_parser = limits::velocity)]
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
    /// Closed-loop gains G_c (n_u x n_y, row by row; n_u values for one sensor; each in
    /// [-1e6, 1e6]).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = limits::gain)]
    pub gains: Option<Vec<f64>>,
}

/// The swept range: `--velocity V --q-max Q [--q-min]` or `--density RHO --v-max V [--v-min]`.
#[derive(clap::Args, Clone, Debug)]
pub struct SweepArgs {
    /// Fixed true air speed of a dynamic-pressure sweep (1e-6 to 1e8).
    #[arg(
        long,
        requires = "q_max",
        conflicts_with_all = ["density", "v_max", "v_min"],
        allow_hyphen_values = true,
        value_parser = limits::velocity
    )]
    pub velocity: Option<f64>,
    /// Largest dynamic pressure of the sweep (0 to 1e12).
    #[arg(long, allow_hyphen_values = true, value_parser = limits::dynamic_pressure)]
    pub q_max: Option<f64>,
    /// Smallest dynamic pressure of a q sweep (default 0; below --q-max; not with a speed
    /// sweep, whose q follows from its density and speeds).
    #[arg(
        long,
        conflicts_with_all = ["density", "v_max", "v_min"],
        allow_hyphen_values = true,
        value_parser = limits::dynamic_pressure
    )]
    pub q_min: Option<f64>,
    /// Fixed density of a velocity sweep (0 to 1e6; positive for a sweep); `asero
    /// flutter` takes a list (`1.225,0.9,0.5`, FLFACT-style: a sweep at each).
    #[arg(long, requires = "v_max", value_delimiter = ',', allow_hyphen_values = true, value_parser = limits::density)]
    pub density: Vec<f64>,
    /// Largest speed of the sweep (1e-6 to 1e8).
    #[arg(long, allow_hyphen_values = true, value_parser = limits::velocity)]
    pub v_max: Option<f64>,
    /// Smallest speed (default v_max / 20; below --v-max).
    #[arg(long, allow_hyphen_values = true, value_parser = limits::velocity)]
    pub v_min: Option<f64>,
}

impl SweepArgs {
    /// The sweep.
    pub fn sweep(&self) -> Result<Sweep> {
        if self.density.len() > 1 {
            bail!("--density: this command takes one density (`asero flutter` takes a list)");
        }
        self.check_order()?;
        Ok(match (self.velocity, self.q_max, self.density.first().copied(), self.v_max) {
            (Some(velocity), Some(q_max), None, None) => {
                Sweep::DynamicPressure { velocity, q_min: self.q_start(), q_max }
            }
            (None, None, Some(density), Some(v_max)) => Sweep::Velocity { density, v_min: self.v_start(v_max), v_max },
            _ => bail!(
                "give either --velocity V --q-max Q (a q sweep at fixed speed) or --density RHO --v-max V (a speed sweep at fixed density)"
            ),
        })
    }

    /// The speed range's start: `--v-min`, or its default `v_max / 20`.
    fn v_start(&self, v_max: f64) -> f64 {
        self.v_min.unwrap_or(v_max / 20.0)
    }

    /// The q range's start: `--q-min`, or its default 0.
    fn q_start(&self) -> f64 {
        self.q_min.unwrap_or(0.0)
    }

    /// Checks the order of whichever ranges are given (`--v-min` below `--v-max`, `--q-min`
    /// below `--q-max`), before a density or a flight condition is known: several models
    /// or conditions report a reversed range once, as the command's error.
    pub fn check_order(&self) -> Result<()> {
        // The sweep's own message; a reversed range's with the flags that set its ends.
        let named = |e: asero_flutter::SearchError, [lo, hi]: [&str; 2], given: bool, start: f64, end: f64| {
            if start.partial_cmp(&end) == Some(std::cmp::Ordering::Less) {
                return anyhow::Error::from(e);
            }
            let start = if given { format!("{lo} {}", sig(start)) } else { format!("{lo} (default {})", sig(start)) };
            anyhow::anyhow!("{e} ({start} is not below {hi} {})", sig(end))
        };
        if let Some(v_max) = self.v_max {
            let v_min = self.v_start(v_max);
            Sweep::Velocity { density: 1.0, v_min, v_max }
                .validate()
                .map_err(|e| named(e, ["--v-min", "--v-max"], self.v_min.is_some(), v_min, v_max))?;
        }
        if let (Some(velocity), Some(q_max)) = (self.velocity, self.q_max) {
            let q_min = self.q_start();
            Sweep::DynamicPressure { velocity, q_min, q_max }
                .validate()
                .map_err(|e| named(e, ["--q-min", "--q-max"], self.q_min.is_some(), q_min, q_max))?;
        }
        Ok(())
    }

    /// Whether any option of the group was given.
    pub fn given(&self) -> bool {
        !self.is_empty() || self.v_min.is_some() || self.q_min.is_some()
    }

    /// Whether no range option was given at all (the study's default model then uses its
    /// own sweep).
    pub fn is_empty(&self) -> bool {
        self.velocity.is_none() && self.q_max.is_none() && self.density.is_empty() && self.v_max.is_none()
    }
}

/// The plot options shared by the commands that draw.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct PlotArgs {
    /// Write plots into this folder (created if missing); the file names per command are
    /// in docs/plots.md.
    #[arg(long, value_name = "DIR", value_parser = output_folder)]
    pub plot: Option<PathBuf>,
    /// The image formats of --plot.
    #[arg(long, value_enum, default_value_t = PlotFormat::Both, value_name = "svg|png|both")]
    pub plot_format: PlotFormat,
}

/// The `--plot-format` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum PlotFormat {
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
    /// Both (default).
    #[default]
    Both,
}
