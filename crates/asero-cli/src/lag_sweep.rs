//! `asero fit --lags A..B`: the fit error against the number of lags (cf. Tiffany and
//! Adams, NASA TP-2776), one fit per `n_L`, with the same options otherwise; a table, or
//! with `--json` a [`LagSweep`] (docs/fit-format.md, "Lag sweep").

use crate::args::{FitMethodArg, FitOptions, Lags};
use anyhow::{Context, Result};
use asero_model::Model;
use asero_rfa::{AeroData, FitLimit, Status};
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// One fit of the sweep.
#[derive(Serialize, Clone, Debug)]
pub struct LagFit {
    /// `n_L`.
    pub lags: usize,
    /// Aerodynamic states of the state-space model.
    pub aero_states: usize,
    /// The normalized error over all terms and `k`.
    pub normalized_error: f64,
    /// The largest term error.
    pub max_term_error: f64,
    /// How the fit ended (docs/fit-format.md).
    pub status: Status,
    /// With `not_converged`: the limit it stopped on.
    pub limit: Option<FitLimit>,
    /// The final lag roots.
    pub roots: Vec<f64>,
    /// Wall-clock time of the fit, seconds (this machine, this run).
    pub seconds: f64,
}

/// The report of `asero fit --lags A..B`.
#[derive(Serialize, Clone, Debug)]
pub struct LagSweep {
    /// Always `asero-fit-lag-sweep`.
    pub format: &'static str,
    /// Schema version (1).
    pub version: u32,
    /// The model's name.
    pub model: String,
    /// `gradient`, `nelder_mead` or `fixed`.
    pub roots: &'static str,
    /// One entry per `n_L`, increasing.
    pub fits: Vec<LagFit>,
}

/// Fits `model` once per `n_L` of `range` with `options` otherwise.
pub fn run(
    model: &Model,
    options: &FitOptions,
    method: Option<FitMethodArg>,
    range: (usize, usize),
) -> Result<LagSweep> {
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    let mut fits = Vec::new();
    for lags in range.0..=range.1 {
        let one = FitOptions { lags: Some(Lags::One(lags)), ..options.clone() };
        let settings = crate::acquire::fit_settings_from(&one, method, model)?;
        let start = Instant::now();
        let fit = asero_rfa::fit(&data, &settings)
            .with_context(|| format!("model '{}': fit with {lags} lags", model.name))?;
        let seconds = start.elapsed().as_secs_f64();
        let r = &fit.report;
        fits.push(LagFit {
            lags,
            aero_states: r.errors.aero_states,
            normalized_error: r.errors.normalized_error,
            max_term_error: r.errors.max_term_error,
            status: r.status,
            limit: r.limit,
            roots: r.roots.clone(),
            seconds,
        });
    }
    let roots = match (options.fixed_roots, options.optimize_roots) {
        (true, _) => "fixed",
        (false, Some(crate::args::RootSearchArg::NelderMead)) => "nelder_mead",
        _ => "gradient",
    };
    Ok(LagSweep { format: "asero-fit-lag-sweep", version: 1, model: model.name.clone(), roots, fits })
}

impl LagSweep {
    /// The table.
    pub fn text(&self) -> String {
        let mut s = String::new();
        writeln!(s, "model             {}", self.model).unwrap();
        writeln!(s, "lag roots         {}", self.roots.replace('_', "-")).unwrap();
        writeln!(
            s,
            "{:>4} {:>11} {:>16} {:>14} {:>10}  status",
            "n_L", "aero states", "normalized error", "max term error", "time ms"
        )
        .unwrap();
        for f in &self.fits {
            writeln!(
                s,
                "{:>4} {:>11} {:>16.4e} {:>14.4e} {:>10.1}  {}",
                f.lags,
                f.aero_states,
                f.normalized_error,
                f.max_term_error,
                1e3 * f.seconds,
                f.status
            )
            .unwrap();
        }
        s
    }
}
