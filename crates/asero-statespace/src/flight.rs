//! The flight condition: dynamic pressure and true air speed.

use crate::error::StateSpaceError;
use serde::{Deserialize, Serialize};

/// A flight condition: dynamic pressure `q` and true air speed `V` (model units), and the
/// density when it was given (`q = ½ ρ V²`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlightCondition {
    /// Dynamic pressure `q ≥ 0`.
    pub q: f64,
    /// True air speed `V > 0`.
    pub velocity: f64,
    /// Air density `ρ = 2 q / V²`.
    pub density: f64,
}

impl FlightCondition {
    /// From dynamic pressure and speed (the paper's sweep: fixed `V`, `q` varies).
    pub fn new(q: f64, velocity: f64) -> Result<FlightCondition, StateSpaceError> {
        if !velocity.is_finite() || velocity <= 0.0 {
            return Err(StateSpaceError::Flight {
                field: "velocity",
                value: velocity,
                reason: "must be positive and finite",
            });
        }
        if !q.is_finite() || q < 0.0 {
            return Err(StateSpaceError::Flight { field: "q", value: q, reason: "must be non-negative and finite" });
        }
        Ok(FlightCondition { q, velocity, density: 2.0 * q / (velocity * velocity) })
    }

    /// From density and speed: `q = ½ ρ V²`.
    pub fn from_density(density: f64, velocity: f64) -> Result<FlightCondition, StateSpaceError> {
        if !density.is_finite() || density < 0.0 {
            return Err(StateSpaceError::Flight {
                field: "density",
                value: density,
                reason: "must be non-negative and finite",
            });
        }
        FlightCondition::new(0.5 * density * velocity * velocity, velocity)
    }
}
