//! Result types shared by the state-space flutter search and the p-k / k methods: the
//! flutter and divergence points and the direction of a crossing.

use serde::{Deserialize, Serialize};

/// The direction of a crossing of `Re λ = 0`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// From stable to unstable as the parameter grows: flutter (or divergence) onset.
    Destabilizing,
    /// From unstable back to stable (the end of a hump mode).
    Stabilizing,
}

/// A flutter point: a complex root pair crossing the imaginary axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlutterPoint {
    /// Dynamic pressure `q_f`.
    pub q: f64,
    /// Flutter frequency `ω_f` in rad/s.
    pub omega: f64,
    /// True air speed `V_f`.
    pub velocity: f64,
    /// Density `ρ_f = 2 q_f / V_f²`.
    pub density: f64,
    /// Reduced frequency `k_f = ω_f b / V_f`.
    pub k: f64,
    /// Label of the branch (its `q = 0` origin: a mode name, `lag i`, an actuator, a gust).
    pub branch: String,
    /// Onset (`destabilizing`) or end (`stabilizing`) of the instability.
    pub direction: Direction,
    /// For an onset: the parameter value (q) where the same branch re-stabilizes within
    /// the range (a hump mode), if it does.
    pub restabilizes_at_q: Option<f64>,
}

/// A divergence point: a real root crossing zero.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DivergencePoint {
    /// Dynamic pressure `q_d`.
    pub q: f64,
    /// True air speed.
    pub velocity: f64,
    /// Density.
    pub density: f64,
    /// Label of the branch.
    pub branch: String,
    /// Onset or end.
    pub direction: Direction,
}
