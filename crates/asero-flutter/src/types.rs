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

/// A root already unstable at the first point of a sweep. A sweep reports crossings of the
/// stability boundary; a root that starts on the unstable side never crosses it, so every
/// method lists these apart: the system is unstable before the range begins (negative
/// damping or stiffness, strong feedback gains), which is not "no flutter in range".
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnstableRoot {
    /// Label of the branch.
    pub branch: String,
    /// Its real part `Re p` in 1/s (the k-method: `g ω / 2`, the same to first order in `g`).
    pub re: f64,
    /// Its frequency `|Im p|` in rad/s (0 for a real root).
    pub omega: f64,
    /// The same in Hz.
    pub hz: f64,
    /// Its reduced frequency `k = ω b / V` at the start.
    pub k: f64,
    /// Whether `k` lies above the tabulated range (state space: `ω` above the frequency
    /// range of interest, where the fit extrapolates; p-k: the point is beyond the table).
    /// Such a root is reported like a crossing beyond the table: not flutter, but the
    /// model is unstable there.
    pub beyond_table: bool,
}

impl UnstableRoot {
    /// The entry for a root of branch `branch` with real part `re`, frequency `omega`
    /// (rad/s) and reduced frequency `k`.
    pub fn new(branch: &str, re: f64, omega: f64, k: f64, beyond_table: bool) -> UnstableRoot {
        UnstableRoot {
            branch: branch.to_string(),
            re,
            omega,
            hz: omega / (2.0 * std::f64::consts::PI),
            k,
            beyond_table,
        }
    }
}

/// A root `p` is unstable at the start of a sweep when `Re p > START_TOLERANCE · max(|p|,
/// floor)` (`floor`: each method's scale of the structural roots). Round-off puts the roots
/// of an undamped structure and of rigid-body modes at `|Re p| ≈ 10⁻¹⁵ |A|`; a damping
/// ratio of −10⁻⁹ is six orders above that and far below any physical instability.
pub const START_TOLERANCE: f64 = 1e-9;

/// Whether `re` is unstable for a root of size `norm` with the method's `floor`.
pub(crate) fn unstable(re: f64, norm: f64, floor: f64) -> bool {
    re > START_TOLERANCE * norm.max(floor)
}
