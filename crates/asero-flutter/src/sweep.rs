//! [`Sweep`]: the swept parameter of every method, its one set of validation rules and the
//! flight condition at each parameter value.
//!
//! The rules (finite numbers, `min < max`, `q_min ≥ 0`, `v_min > 0`, a positive fixed
//! speed or density) are checked once, by `Sweep::range`; the state-space search reports a
//! violation as a [`SearchError`] ([`Sweep::validate`]), the p-k and k methods as the
//! [`FlutterError`] that names the field.

use crate::error::{FlutterError, SearchError};
use asero_model::FieldError;
use asero_statespace::{FlightCondition, StateSpaceError};
use serde::{Deserialize, Serialize};

/// Which parameter a root locus sweeps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sweep {
    /// Dynamic pressure from `q_min` to `q_max` at fixed true air speed (the paper's case:
    /// fixed Mach, the density varies).
    DynamicPressure {
        /// True air speed `V`.
        velocity: f64,
        /// Start of the range.
        q_min: f64,
        /// End of the range.
        q_max: f64,
    },
    /// True air speed from `v_min` to `v_max` at fixed density.
    Velocity {
        /// Air density `ρ`.
        density: f64,
        /// Start of the range.
        v_min: f64,
        /// End of the range.
        v_max: f64,
    },
}

/// A violated rule of a [`Sweep`], naming the field (`sweep.velocity.v_min`, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum SweepProblem {
    /// A NaN or infinite number.
    NonFinite { field: &'static str, value: f64 },
    /// A number that must be positive is not.
    NotPositive { field: &'static str, value: f64 },
    /// A number that must not be negative is.
    Negative { field: &'static str, value: f64 },
    /// `min == max`.
    Empty { field: &'static str, min: f64, max: f64 },
    /// `max < min`.
    Reversed { field: &'static str, min: f64, max: f64 },
}

impl From<SweepProblem> for FlutterError {
    fn from(p: SweepProblem) -> FlutterError {
        match p {
            SweepProblem::NonFinite { field, value } => {
                FlutterError::Field(FieldError::NonFinite { field: field.into(), value })
            }
            SweepProblem::NotPositive { field, value } => FlutterError::Field(FieldError::OutOfRange {
                field: field.into(),
                value,
                reason: "must be positive".into(),
            }),
            SweepProblem::Negative { field, value } => FlutterError::Field(FieldError::OutOfRange {
                field: field.into(),
                value,
                reason: "must not be negative".into(),
            }),
            SweepProblem::Empty { field, min, max } => FlutterError::EmptyRange { field: field.into(), min, max },
            SweepProblem::Reversed { field, min, max } => FlutterError::ReversedRange { field: field.into(), min, max },
        }
    }
}

/// `Ok` when `x` is finite and positive.
fn positive(field: &'static str, x: f64) -> Result<(), SweepProblem> {
    if !x.is_finite() {
        Err(SweepProblem::NonFinite { field, value: x })
    } else if x > 0.0 {
        Ok(())
    } else {
        Err(SweepProblem::NotPositive { field, value: x })
    }
}

/// `Ok` when `x` is finite.
fn finite(field: &'static str, x: f64) -> Result<(), SweepProblem> {
    if x.is_finite() { Ok(()) } else { Err(SweepProblem::NonFinite { field, value: x }) }
}

/// `Ok` when `min < max`.
fn ordered(field: &'static str, min: f64, max: f64) -> Result<(), SweepProblem> {
    if max == min {
        Err(SweepProblem::Empty { field, min, max })
    } else if max < min {
        Err(SweepProblem::Reversed { field, min, max })
    } else {
        Ok(())
    }
}

impl Sweep {
    /// The swept range `(min, max)` as given (unchecked).
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Sweep::DynamicPressure { q_min, q_max, .. } => (q_min, q_max),
            Sweep::Velocity { v_min, v_max, .. } => (v_min, v_max),
        }
    }

    /// The sweep's one set of rules: the fixed speed or density finite and positive, the
    /// bounds finite, `v_min > 0` or `q_min ≥ 0`, `min < max`. Returns the swept range
    /// `(min, max)`, or the first rule violated.
    pub(crate) fn range(&self) -> Result<(f64, f64), SweepProblem> {
        match *self {
            Sweep::Velocity { density, v_min, v_max } => {
                positive("sweep.velocity.density", density)?;
                positive("sweep.velocity.v_min", v_min)?;
                finite("sweep.velocity.v_max", v_max)?;
                ordered("sweep.velocity (v_min .. v_max)", v_min, v_max)?;
                Ok((v_min, v_max))
            }
            Sweep::DynamicPressure { velocity, q_min, q_max } => {
                positive("sweep.dynamic_pressure.velocity", velocity)?;
                finite("sweep.dynamic_pressure.q_min", q_min)?;
                if q_min < 0.0 {
                    return Err(SweepProblem::Negative { field: "sweep.dynamic_pressure.q_min", value: q_min });
                }
                finite("sweep.dynamic_pressure.q_max", q_max)?;
                ordered("sweep.dynamic_pressure (q_min .. q_max)", q_min, q_max)?;
                Ok((q_min, q_max))
            }
        }
    }

    /// Checks the range: finite, `min < max`, `q_min ≥ 0`, `v_min > 0`, positive fixed
    /// speed or density (the rules of every method; the p-k and k methods report the same
    /// violations as [`FlutterError`]s naming the field).
    pub fn validate(&self) -> Result<(), SearchError> {
        self.range().map(|_| ()).map_err(|p| self.search_error(p))
    }

    /// A violated rule in the words of the state-space search.
    fn search_error(&self, p: SweepProblem) -> SearchError {
        let (lo, hi) = self.bounds();
        let what = match (p, *self) {
            (SweepProblem::Empty { .. } | SweepProblem::Reversed { .. }, _) => {
                format!("empty or reversed range {lo} .. {hi}")
            }
            (SweepProblem::Negative { .. }, _) => format!("q_min = {lo} is negative"),
            (
                SweepProblem::NonFinite { field, value } | SweepProblem::NotPositive { field, value },
                Sweep::Velocity { .. },
            ) if field == "sweep.velocity.density" => format!("density = {value} must be positive"),
            (
                SweepProblem::NonFinite { field, value } | SweepProblem::NotPositive { field, value },
                Sweep::DynamicPressure { .. },
            ) if field == "sweep.dynamic_pressure.velocity" => format!("velocity = {value} must be positive"),
            (SweepProblem::NonFinite { .. }, _) => format!("bounds {lo} .. {hi} are not finite"),
            (SweepProblem::NotPositive { .. }, _) => format!("v_min = {lo} must be positive"),
        };
        SearchError::Range { what }
    }

    /// The flight condition of the state-space search at parameter `p` (`q` or `V`, as
    /// swept), through the checked constructors of [`FlightCondition`] (for a velocity
    /// sweep the density is recomputed as `2q/V²`). `flight(bounds().0)` is the start of
    /// the sweep, where the CLI sizes closed-loop gains and ranks modes.
    pub fn flight(&self, p: f64) -> Result<FlightCondition, StateSpaceError> {
        match *self {
            Sweep::DynamicPressure { velocity, .. } => FlightCondition::new(p, velocity),
            Sweep::Velocity { density, .. } => FlightCondition::from_density(density, p),
        }
    }

    /// The flight condition of the p-k and k methods at parameter `s` of a valid sweep:
    /// `q = ½ ρ s²` at the sweep's density exactly, or `ρ = 2 s / V²` at its speed.
    /// The lowest and highest speed over the parameter range `s_min .. s_max`.
    pub(crate) fn velocity_range(&self, s_min: f64, s_max: f64) -> (f64, f64) {
        match *self {
            Sweep::Velocity { .. } => (s_min, s_max),
            Sweep::DynamicPressure { velocity, .. } => (velocity, velocity),
        }
    }

    pub(crate) fn condition(&self, s: f64) -> FlightCondition {
        match *self {
            Sweep::Velocity { density, .. } => FlightCondition { q: 0.5 * density * s * s, velocity: s, density },
            Sweep::DynamicPressure { velocity, .. } => {
                FlightCondition { q: s, velocity, density: 2.0 * s / (velocity * velocity) }
            }
        }
    }
}
