//! Discrete gusts: the response to a 1-cos gust by exact discretization.
//!
//! The CS-25.341(a) gust is `w_g(t) = (U_ds/2)(1 − cos(π V t / H))` for
//! `0 ≤ t ≤ 2H/V` (gust gradient `H`, design gust velocity `U_ds`), zero outside. On
//! `[0, 2H/V]` it is the output of the signal generator
//!
//! `ġ = S g`, `g = {1, cos Ωt, sin Ωt}`, `S = [0 0 0; 0 0 −Ω; 0 Ω 0]`, `Ω = πV/H`,
//!
//! with `w_g = (U_ds/2)[1 −1 0] g` and `ẇ_g = (U_ds/2)[0 0 Ω] g`
//! ([`OneMinusCosine::generator`]). Assembled as the gust states `x_g`
//! ([`asero_statespace::GustInput::Realizations`]) the whole system is autonomous during
//! the gust, so `x(t_{k+1}) = e^{MΔt} x(t_k)` is exact at the samples (no hold
//! assumption on the input); at `t = 2H/V`, where `w_g = ẇ_g = 0`, the generator states
//! are set to zero and the free response follows with the same `e^{MΔt}`. Reductions
//! of that system (`asero-reduce`) treat the generator like a gust filter, so dynamic
//! residualization keeps the rate of the eliminated modes' gust forces.
//!
//! The matrix exponential is nalgebra's (scaling and squaring with Padé approximants,
//! Al-Mohy & Higham 2009).

use crate::error::ResponseError;
use crate::explicit::Explicit;
use asero_statespace::filters::Realization;
use asero_statespace::{Assembler, BlockKind, FlightCondition, GustForm, GustInput, StateSpace, StateSpaceError};
use faer::Mat;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// Samples per period of the fastest oscillatory root for the default time step: 40,
/// so that a sampled sinusoid's peak is within `1 − cos(π/40)` = 0.3 % before the
/// parabolic refinement of [`Peak`] (which brings it to ~1e-6).
pub const SAMPLES_PER_PERIOD: f64 = 40.0;

/// Below this many samples per period of the fastest oscillatory root a given time step
/// is reported as coarse ([`TimeWarning::CoarseStep`]): 10, where a sampled peak may be
/// 5 % low before refinement.
pub const COARSE_SAMPLES_PER_PERIOD: f64 = 10.0;

/// The default time step is at most the gust duration over this (so the gust itself is
/// sampled finely even in a slow model): 100.
pub const SAMPLES_PER_GUST: f64 = 100.0;

/// The most time steps of one response: 2,000,000 (16 MB per output).
pub const MAX_STEPS: usize = 2_000_000;

/// A 1-cos discrete gust (CS-25.341(a) shape).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OneMinusCosine {
    /// Gust gradient `H`: the distance to the peak, half the gust length (model length
    /// units; CS-25 uses 9 to 107 m).
    pub gradient: f64,
    /// Design gust velocity `U_ds`, the peak of `w_g` (model velocity units).
    pub amplitude: f64,
}

impl OneMinusCosine {
    /// A gust with gradient `H > 0` and peak velocity `U_ds` (finite, non-zero; negative
    /// is a down gust).
    pub fn new(gradient: f64, amplitude: f64) -> Result<OneMinusCosine, ResponseError> {
        if !(gradient.is_finite() && gradient > 0.0 && gradient <= 1e100) {
            return Err(ResponseError::Setting {
                field: "gust gradient H".into(),
                value: asero_model::field::number(gradient),
                reason: "must be positive and finite (model length units)".into(),
            });
        }
        if !(amplitude.is_finite() && amplitude != 0.0 && amplitude.abs() <= 1e100) {
            return Err(ResponseError::Setting {
                field: "design gust velocity".into(),
                value: asero_model::field::number(amplitude),
                reason: "must be finite and non-zero (model velocity units)".into(),
            });
        }
        Ok(OneMinusCosine { gradient, amplitude })
    }

    /// The gust's duration `2H/V`.
    pub fn duration(&self, velocity: f64) -> f64 {
        2.0 * self.gradient / velocity
    }

    /// `Ω = πV/H`, rad/s.
    pub fn frequency(&self, velocity: f64) -> f64 {
        std::f64::consts::PI * velocity / self.gradient
    }

    /// `(w_g(t), ẇ_g(t))` at speed `V`.
    pub fn velocity(&self, t: f64, velocity: f64) -> (f64, f64) {
        if !(0.0..=self.duration(velocity)).contains(&t) {
            return (0.0, 0.0);
        }
        let w = self.frequency(velocity);
        let u = 0.5 * self.amplitude;
        (u * (1.0 - (w * t).cos()), u * w * (w * t).sin())
    }

    /// The signal generator of the module docs as a gust realization (no input).
    pub fn generator(&self, velocity: f64) -> Realization {
        let w = self.frequency(velocity);
        let u = 0.5 * self.amplitude;
        let a = Mat::from_fn(3, 3, |i, j| match (i, j) {
            (1, 2) => -w,
            (2, 1) => w,
            _ => 0.0,
        });
        let c0 = Mat::from_fn(1, 3, |_, j| [u, -u, 0.0][j]);
        let c1 = &c0 * &a;
        let c2 = &c1 * &a;
        Realization { A: a, B: Mat::zeros(3, 1), C0: c0, C1: c1, D1: 0.0, C2: c2 }
    }

    /// The generator's state at `t = 0`: `{1, cos 0, sin 0}`.
    pub const INITIAL_STATE: [f64; 3] = [1.0, 1.0, 0.0];

    /// The open-loop system at `flight` with this gust on gust column `column` as its
    /// gust states (the input form that [`one_minus_cosine`] needs).
    pub fn assemble(
        &self,
        assembler: &Assembler,
        flight: FlightCondition,
        column: usize,
    ) -> Result<StateSpace, StateSpaceError> {
        assembler.assemble_with(flight, &GustInput::Realizations(vec![(column, self.generator(flight.velocity))]))
    }
}

/// Time settings of [`one_minus_cosine`]; `None` chooses the default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TimeSettings {
    /// Time step, s (default: the smaller of one 40th of the fastest oscillatory root's
    /// period, [`SAMPLES_PER_PERIOD`], and a 100th of the gust, [`SAMPLES_PER_GUST`]);
    /// rounded down so that the gust ends on a step.
    pub dt: Option<f64>,
    /// Record length from the gust's start, s (default: the gust plus three times the
    /// longest natural period `2π/|λ|` of the stable roots, so that the slowest mode has
    /// had time to respond; at least twice the gust). A record shorter than the gust is
    /// lengthened to it, with [`TimeWarning::Lengthened`].
    pub duration: Option<f64>,
}

/// A peak of one output.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// The largest value and its time (refined by a parabola through the three samples
    /// around the largest sample).
    pub max: f64,
    /// Time of `max`, s.
    pub t_max: f64,
    /// The smallest value and its time (refined likewise).
    pub min: f64,
    /// Time of `min`, s.
    pub t_min: f64,
}

impl Peak {
    /// `max(|max|, |min|)`.
    pub fn abs(&self) -> f64 {
        self.max.abs().max(self.min.abs())
    }
}

/// Something the caller should know about a time response.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum TimeWarning {
    /// The time step gives fewer than [`COARSE_SAMPLES_PER_PERIOD`] samples per period of
    /// the fastest oscillatory root: the samples are exact, but a peak between samples
    /// may be missed.
    CoarseStep {
        /// The step, s.
        dt: f64,
        /// The fastest root's `|Im λ|`, rad/s.
        omega: f64,
        /// Samples per its period.
        samples_per_period: f64,
    },
    /// The record asked for ([`TimeSettings::duration`]) ends before the gust does: it was
    /// lengthened to the gust (`2H/V`, rounded up to a step), since the response during
    /// the gust is what a record must hold.
    Lengthened {
        /// The duration asked for, s.
        requested: f64,
        /// The record's length, s.
        used: f64,
    },
    /// The system has roots that are not stable: the response grows.
    Unstable {
        /// `(Re, Im)` rad/s.
        roots: Vec<(f64, f64)>,
    },
    /// An output has not settled by the end of the record: over its last tenth it still
    /// moves by more than 5 % of the peak (`max |y − y_end|`), so a later peak is possible.
    /// (An output that settles on a non-zero value, such as a free roll angle, has.)
    NotSettled {
        /// The output.
        output: String,
        /// `max |y − y_end|` over the last tenth divided by the peak.
        ratio: f64,
    },
}

/// The time response of a system to a 1-cos gust.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TimeResponse {
    /// The gust.
    pub gust: OneMinusCosine,
    /// The gust's duration `2H/V`, s.
    pub gust_duration: f64,
    /// The time step, s.
    pub dt: f64,
    /// Sample times, s (`k Δt`).
    pub time: Vec<f64>,
    /// Output names (sensors, then `xi.<mode>`).
    pub outputs: Vec<String>,
    /// `values[o][k]`: output `o` at `time[k]`.
    pub values: Vec<Vec<f64>>,
    /// The gust velocity `w_g` at the samples.
    pub gust_velocity: Vec<f64>,
    /// Peaks per output.
    pub peaks: Vec<Peak>,
    /// Warnings.
    pub warnings: Vec<TimeWarning>,
}

fn setting(field: &str, value: f64, reason: &str) -> ResponseError {
    ResponseError::Setting { field: field.into(), value: asero_model::field::number(value), reason: reason.into() }
}

/// The response of `sys` (assembled with the gust's generator as its gust states,
/// [`OneMinusCosine::assemble`], possibly reduced or closed-loop) to the 1-cos gust
/// `gust`, from rest, by exact discretization (module docs).
pub fn one_minus_cosine(
    sys: &StateSpace,
    gust: &OneMinusCosine,
    settings: &TimeSettings,
) -> Result<TimeResponse, ResponseError> {
    let xg = sys.partition.block(BlockKind::Gust);
    if sys.gust_form != GustForm::Given || xg.len != 3 {
        return Err(ResponseError::Form {
            what: format!(
                "a 1-cos response needs the system assembled with the gust generator as its only gust states (OneMinusCosine::assemble); this one has {} gust states of form {:?}",
                xg.len, sys.gust_form
            ),
        });
    }
    let v = sys.flight.velocity;
    let tg = gust.duration(v);
    if !(tg.is_finite() && tg > 0.0) {
        return Err(setting("gust duration 2H/V", tg, "must be positive and finite"));
    }
    let ex = Explicit::new(sys)?;
    let n = ex.n_states();
    // Roots of the system without the generator (whose roots 0, ±iΩ are the input's).
    let plant: Vec<usize> = (0..n).filter(|i| *i < xg.start || *i >= xg.start + 3).collect();
    let mp = DMatrix::from_fn(plant.len(), plant.len(), |i, j| ex.M[(plant[i], plant[j])]);
    let roots: Vec<(f64, f64)> = crate::explicit::eigenvalues_of(&mp)?.iter().map(|c| (c.re, c.im)).collect();
    let big = roots.iter().map(|r| r.0.hypot(r.1)).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    let fastest = roots.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let mut warnings = Vec::new();
    let unstable: Vec<(f64, f64)> =
        roots.iter().copied().filter(|r| r.0 > crate::explicit::STABILITY_TOLERANCE * big).collect();
    if !unstable.is_empty() {
        warnings.push(TimeWarning::Unstable { roots: unstable });
    }
    let dt_req = match settings.dt {
        Some(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(setting("dt", dt, "must be a positive finite time step (s)"));
            }
            dt
        }
        None => {
            let by_root =
                if fastest > 0.0 { 2.0 * std::f64::consts::PI / (SAMPLES_PER_PERIOD * fastest) } else { f64::INFINITY };
            by_root.min(tg / SAMPLES_PER_GUST)
        }
    };
    let steps_in_gust = (tg / dt_req).ceil().max(1.0);
    if steps_in_gust > MAX_STEPS as f64 {
        let chosen = if settings.dt.is_some() {
            "this step".to_string()
        } else {
            format!(
                "the default step, {SAMPLES_PER_PERIOD} samples per period of the fastest root ({} rad/s),",
                asero_model::field::number(fastest)
            )
        };
        return Err(setting(
            "dt",
            dt_req,
            &format!(
                "{chosen} gives {steps_in_gust:.3e} steps in the gust, which lasts {} s (at most {MAX_STEPS}): \
                 raise dt or shorten the gust",
                asero_model::field::number(tg)
            ),
        ));
    }
    let dt = tg / steps_in_gust;
    let n_gust = steps_in_gust as usize;
    if fastest > 0.0 {
        let spp = 2.0 * std::f64::consts::PI / (fastest * dt);
        if spp < COARSE_SAMPLES_PER_PERIOD {
            warnings.push(TimeWarning::CoarseStep { dt, omega: fastest, samples_per_period: spp });
        }
    }
    let duration = match settings.duration {
        Some(d) => {
            if !(d.is_finite() && d > 0.0) {
                return Err(setting("duration", d, "must be a positive finite time (s)"));
            }
            d
        }
        None => {
            let slow = roots
                .iter()
                .map(|r| r.0.hypot(r.1))
                .filter(|&m| m > 1e-6 * big)
                .map(|m| 2.0 * std::f64::consts::PI / m)
                .fold(0.0, f64::max);
            (tg + 3.0 * slow).max(2.0 * tg)
        }
    };
    let steps_f = (duration / dt).ceil();
    if steps_f > MAX_STEPS as f64 {
        return Err(setting(
            "duration",
            duration,
            &format!("needs {steps_f:.0} steps of {dt:.3e} s, more than {MAX_STEPS}: shorten the record or raise dt"),
        ));
    }
    let steps = (steps_f as usize).max(n_gust);
    if settings.duration.is_some() && (steps_f as usize) < n_gust {
        warnings.push(TimeWarning::Lengthened { requested: duration, used: n_gust as f64 * dt });
    }
    let phi = (&ex.M * dt).exp();
    if phi.iter().any(|v| !v.is_finite()) {
        return Err(ResponseError::Form { what: format!("exp(M dt) overflows at dt = {dt:.3e} s") });
    }
    let mut x = DVector::<f64>::zeros(n);
    for (k, g) in OneMinusCosine::INITIAL_STATE.iter().enumerate() {
        x[xg.start + k] = *g;
    }
    let no = ex.C.nrows();
    let mut values = vec![Vec::with_capacity(steps + 1); no];
    let mut time = Vec::with_capacity(steps + 1);
    let mut gust_velocity = Vec::with_capacity(steps + 1);
    let mut y = DVector::<f64>::zeros(no);
    let mut next = DVector::<f64>::zeros(n);
    for k in 0..=steps {
        let t = k as f64 * dt;
        if k == n_gust {
            for i in 0..3 {
                x[xg.start + i] = 0.0;
            }
        }
        y.gemv(1.0, &ex.C, &x, 0.0);
        for o in 0..no {
            values[o].push(y[o]);
        }
        time.push(t);
        gust_velocity.push(if k < n_gust { gust.velocity(t, v).0 } else { 0.0 });
        next.gemv(1.0, &phi, &x, 0.0);
        std::mem::swap(&mut x, &mut next);
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ResponseError::Form {
                what: format!("the response overflows at t = {t:.4e} s (an unstable system)"),
            });
        }
    }
    let peaks: Vec<Peak> = values.iter().map(|y| peak(y, dt)).collect();
    for (o, y) in values.iter().enumerate() {
        let tail = &y[y.len() - (y.len() / 10).max(1)..];
        let end = *tail.last().expect("a record has samples");
        let late = tail.iter().fold(0.0f64, |a, v| a.max((v - end).abs()));
        let p = peaks[o].abs();
        if p > 0.0 && late > 0.05 * p {
            warnings.push(TimeWarning::NotSettled { output: ex.outputs[o].clone(), ratio: late / p });
        }
    }
    Ok(TimeResponse {
        gust: *gust,
        gust_duration: tg,
        dt,
        time,
        outputs: ex.outputs,
        values,
        gust_velocity,
        peaks,
        warnings,
    })
}

/// The extremes of a sampled signal, each refined by the parabola through it and its
/// neighbours.
fn peak(y: &[f64], dt: f64) -> Peak {
    let refine = |k: usize, sign: f64| -> (f64, f64) {
        let t = k as f64 * dt;
        if k == 0 || k + 1 >= y.len() {
            return (y[k], t);
        }
        let (a, b, c) = (sign * y[k - 1], sign * y[k], sign * y[k + 1]);
        let den = a - 2.0 * b + c;
        if den >= 0.0 {
            return (y[k], t);
        }
        let d = 0.5 * (a - c) / den;
        (sign * (b - 0.25 * (a - c) * d), t + d * dt)
    };
    let (mut kmax, mut kmin) = (0, 0);
    for k in 0..y.len() {
        if y[k] > y[kmax] {
            kmax = k;
        }
        if y[k] < y[kmin] {
            kmin = k;
        }
    }
    let (max, t_max) = refine(kmax, 1.0);
    let (min, t_min) = refine(kmin, -1.0);
    Peak { max, t_max, min, t_min }
}
