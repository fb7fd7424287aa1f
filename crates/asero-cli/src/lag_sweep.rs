//! `asero fit --lags A..B`: the fit error against the number of lags (cf. Tiffany and
//! Adams, NASA TP-2776), one fit per `n_L`, with the same options otherwise; with a swept
//! range also each fit's state-space flutter point and its p-k check on the tables. A
//! table, or with `--json` a [`LagSweep`] (docs/fit-format.md, "The lag sweep").

use crate::args::{FitMethodArg, FitOptions, Lags, RootSearchArg};
use crate::numbers::{sig, sig_digits, unit_suffix};
use crate::table::{Align, Table};
use anyhow::{Context, Result};
use asero_flutter::{CheckNote, Direction, LocusSettings, Sweep, flutter_search};
use asero_model::Model;
use asero_rfa::{AeroData, Fit, FitLimit, Status};
use asero_statespace::Assembler;
use serde::Serialize;
use std::fmt::Write as _;
use std::time::Instant;

/// The first destabilizing state-space flutter point of one fit, with its p-k check.
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct LagFlutter {
    /// The branch that goes unstable (its `q = 0` origin).
    pub branch: String,
    /// Dynamic pressure `q_f`.
    pub q: f64,
    /// True air speed `V_f`.
    pub velocity: f64,
    /// Frequency `ω_f`, rad/s.
    pub omega: f64,
    /// Reduced frequency `ω_f b / V_f`.
    pub k: f64,
    /// p-k relative to state space, `100 (pk − ss) / ss`: `q` (`null` without a p-k point).
    pub pk_q_diff_pct: Option<f64>,
    /// The same for `V` (0 for a `q` sweep, where the speed is fixed).
    pub pk_velocity_diff_pct: Option<f64>,
    /// The same for `ω`.
    pub pk_omega_diff_pct: Option<f64>,
    /// How the p-k check ended: `converged`, `flagged` or `not_converged` (no p-k point).
    pub pk_status: Status,
    /// Why `pk_status` is not `converged` (the `note` of docs/flutter-format.md's
    /// `pk_check`; `null` when it is).
    pub pk_note: Option<CheckNote>,
}

/// The first destabilizing divergence point of one fit (state space).
#[derive(Serialize, Clone, Debug, PartialEq)]
pub struct LagDivergence {
    /// The branch, named by the structural mode of its static deformation as
    /// `asero flutter` names it (docs/flutter-format.md).
    pub branch: String,
    /// The tracked branch's name where it differs (a lag root at `q = 0`); absent
    /// otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracked_branch: Option<String>,
    /// Dynamic pressure `q_d`.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
}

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
    /// Wall-clock time of the fit, seconds (this machine, this run; the flutter search
    /// is not counted).
    pub seconds: f64,
    /// With a swept range: the first flutter onset in it (`null` without one, or
    /// without a range).
    pub flutter: Option<LagFlutter>,
    /// With a swept range: the first divergence onset in it (`null` likewise).
    pub divergence: Option<LagDivergence>,
    /// With a swept range: how the state-space search ended (`null` without a range).
    pub search_status: Option<Status>,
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
    /// The swept range of the flutter searches (`null`: no flutter searched).
    pub sweep: Option<Sweep>,
    /// One entry per `n_L`, increasing.
    pub fits: Vec<LagFit>,
    /// The model's unit system, for the flutter parameter's column header (`None`:
    /// "model units", no unit shown).
    #[serde(skip)]
    pub units: Option<asero_model::Units>,
}

/// Fits `model` once per `n_L` of `range` with `options` otherwise; with `sweep`, also
/// searches each fit's state-space model for flutter over it and checks the first onset by
/// p-k.
pub fn run(
    model: &Model,
    options: &FitOptions,
    method: Option<FitMethodArg>,
    range: (usize, usize),
    sweep: Option<Sweep>,
) -> Result<LagSweep> {
    let data = AeroData::from_model(model).with_context(|| format!("model '{}'", model.name))?;
    let roots = match (options.fixed_roots, options.optimize_roots) {
        (true, _) => "fixed",
        (false, Some(RootSearchArg::NelderMead)) => "nelder_mead",
        _ => "gradient",
    };
    let reporter = crate::progress::Reporter::new(format!("lag sweep ({roots} roots)"), (range.1 - range.0 + 1) as u64);
    let mut fits = Vec::new();
    for lags in range.0..=range.1 {
        let one = FitOptions { lags: Some(Lags::One(lags)), ..options.clone() };
        let settings = crate::acquire::fit_settings_from(&one, method, model)?;
        let start = Instant::now();
        let fit = asero_rfa::fit(&data, &settings)
            .with_context(|| format!("model '{}': fit with {lags} lags", model.name))?;
        let seconds = start.elapsed().as_secs_f64();
        let mut entry = entry(lags, &fit, seconds);
        if let Some(sweep) = sweep {
            flutter_of(model, &fit, sweep, &mut entry).with_context(|| format!("{lags} lags"))?;
        }
        fits.push(entry);
        reporter.tick(fits.len() as u64, &format!("n_L = {lags}"));
    }
    reporter.finish(&format!("{} fits", fits.len()))?;
    Ok(LagSweep {
        format: "asero-fit-lag-sweep",
        version: 1,
        model: model.name.clone(),
        roots,
        sweep,
        fits,
        units: model.units,
    })
}

/// The entry of one fit, without flutter.
fn entry(lags: usize, fit: &Fit, seconds: f64) -> LagFit {
    let r = &fit.report;
    LagFit {
        lags,
        aero_states: r.errors.aero_states,
        normalized_error: r.errors.normalized_error,
        max_term_error: r.errors.max_term_error,
        status: r.status,
        limit: r.limit,
        roots: r.roots.clone(),
        seconds,
        flutter: None,
        divergence: None,
        search_status: None,
    }
}

/// The state-space flutter search of `fit` over `sweep` (the open loop, default locus
/// settings: what `asero flutter --lags N` does) and the p-k check of its first onset.
fn flutter_of(model: &Model, fit: &Fit, sweep: Sweep, entry: &mut LagFit) -> Result<()> {
    let asm = Assembler::new(model, &fit.approximation)?;
    let r = flutter_search(&asm, sweep, &LocusSettings::default())?;
    entry.search_status = Some(r.status);
    entry.divergence = r.divergence.iter().find(|d| d.direction == Direction::Destabilizing).map(|d| {
        let mode = asero_flutter::divergence_mode(model, d.q, d.velocity).map(|m| m.name).filter(|m| *m != d.branch);
        LagDivergence {
            branch: mode.clone().unwrap_or_else(|| d.branch.clone()),
            tracked_branch: mode.map(|_| d.branch.clone()),
            q: d.q,
            velocity: d.velocity,
        }
    });
    let Some(f) = r.flutter.iter().find(|f| f.direction == Direction::Destabilizing) else { return Ok(()) };
    let check = crate::pk_check::check(model, sweep, f.into());
    entry.flutter = Some(LagFlutter {
        branch: f.branch.clone(),
        q: f.q,
        velocity: f.velocity,
        omega: f.omega,
        k: f.k,
        pk_q_diff_pct: check.q_diff_pct,
        pk_velocity_diff_pct: check.velocity_diff_pct,
        pk_omega_diff_pct: check.omega_diff_pct,
        pk_status: check.status,
        pk_note: check.note,
    });
    Ok(())
}

impl LagFlutter {
    /// The p-k difference of the swept parameter, % (`V` for a speed sweep, `q` for a `q`
    /// sweep, whose speed is fixed).
    pub fn parameter_diff_pct(&self, sweep: &Sweep) -> Option<f64> {
        match sweep {
            Sweep::Velocity { .. } => self.pk_velocity_diff_pct,
            Sweep::DynamicPressure { .. } => self.pk_q_diff_pct,
        }
    }
}

/// A number with `digits` significant digits, or `-` for none.
fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |v| sig_digits(v, digits))
}

impl LagSweep {
    /// The table.
    pub fn text(&self) -> String {
        let mut s = String::new();
        writeln!(s, "model             {}", self.model).unwrap();
        writeln!(s, "lag roots         {}", self.roots.replace('_', "-")).unwrap();
        // The flutter parameter: V_f in a speed sweep, q_f in a q sweep (the speed is fixed).
        let speed = matches!(self.sweep, Some(Sweep::Velocity { .. }));
        let u = crate::numbers::Quantities::of(self.units);
        let (param, dparam) = if speed {
            (format!("V_f{}", unit_suffix(u.velocity)), "pk dV_f %")
        } else {
            (format!("q_f{}", unit_suffix(u.pressure)), "pk dq_f %")
        };
        if let Some(sweep) = &self.sweep {
            writeln!(
                s,
                "flutter           first onset in the {}; p-k differences: 100 (pk - ss) / ss",
                crate::numbers::sweep(sweep, self.units)
            )
            .unwrap();
        }
        let mut columns = vec![
            ("n_L", Align::Right),
            ("aero states", Align::Right),
            ("normalized error", Align::Right),
            ("max term error", Align::Right),
            ("time ms", Align::Right),
        ];
        if self.sweep.is_some() {
            columns.extend([
                (param.as_str(), Align::Right),
                ("omega_f rad/s", Align::Right),
                ("f_f Hz", Align::Right),
                (dparam, Align::Right),
                ("pk domega_f %", Align::Right),
            ]);
        }
        columns.push(("status", Align::Left));
        let mut t = Table::new(&columns);
        for f in &self.fits {
            let mut cells = vec![
                f.lags.to_string(),
                f.aero_states.to_string(),
                format!("{:.4e}", f.normalized_error),
                format!("{:.4e}", f.max_term_error),
                format!("{:.1}", 1e3 * f.seconds),
            ];
            if let Some(sweep) = &self.sweep {
                let fl = f.flutter.as_ref();
                let p = fl.map(|x| if speed { x.velocity } else { x.q });
                let (w, hz) = (fl.map(|x| x.omega), fl.map(|x| x.omega / std::f64::consts::TAU));
                let dp = fl.and_then(|x| x.parameter_diff_pct(sweep));
                let dw = fl.and_then(|x| x.pk_omega_diff_pct);
                cells.extend([cell(p, 6), cell(w, 6), cell(hz, 6), cell(dp, 3), cell(dw, 3)]);
            }
            cells.push(self.status_text(f));
            t.row(cells);
        }
        s.push_str(&t.render());
        if self.sweep.is_some() && self.fits.iter().any(|f| f.flutter.is_none()) {
            writeln!(s, "-: no flutter onset in the range (or, in the p-k columns, no p-k point)").unwrap();
        }
        s
    }

    /// The status column: the fit's, then what the flutter search and the p-k check add.
    fn status_text(&self, f: &LagFit) -> String {
        let mut parts = vec![f.status.to_string()];
        if let Some(st) = f.search_status.filter(|&st| st != Status::Converged) {
            parts.push(format!("search {st}"));
        }
        if let Some(st) = f.flutter.as_ref().map(|x| x.pk_status).filter(|&st| st != Status::Converged) {
            parts.push(format!("p-k {st}"));
        }
        if let Some(d) = &f.divergence {
            let u = crate::numbers::Quantities::of(self.units);
            let at = if matches!(self.sweep, Some(Sweep::Velocity { .. })) {
                format!("V = {}{}", sig(d.velocity), unit_suffix(u.velocity))
            } else {
                format!("q = {}{}", sig(d.q), unit_suffix(u.pressure))
            };
            parts.push(format!("divergence at {at} ({})", d.branch));
        }
        parts.join(", ")
    }
}
