//! Errors of the state-space layer: bad user input, each naming what is wrong.

use thiserror::Error;

/// What is wrong with the inputs of an assembly or a closed loop.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StateSpaceError {
    /// The model does not validate.
    #[error(transparent)]
    Model(#[from] asero_model::ModelError),
    /// A flight-condition value out of range.
    #[error("flight condition: {field} = {value} {reason}")]
    Flight {
        /// `q`, `velocity` or `density`.
        field: &'static str,
        /// The value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// The fit was made for another model.
    #[error("the fit does not match the model: {what}")]
    FitMismatch {
        /// What differs.
        what: String,
    },
    /// A fit with a non-zero `A2` in a gust column (the model has no `ẅ_g`).
    #[error(
        "the fit has A2[{row}][{col}] = {value} in a gust column; gust columns need A2 = 0 (no gust acceleration in Eq. 5)"
    )]
    GustApparentMass {
        /// Row.
        row: usize,
        /// Column of `Q`.
        col: usize,
        /// The value.
        value: f64,
    },
    /// A [`crate::GustInput::Realizations`] entry that does not fit the model or is not
    /// a single-input realization.
    #[error("gust realization: {what}")]
    GustRealization {
        /// What is wrong.
        what: String,
    },
    /// Acceleration sensors need `M̄_s⁻¹` (Eq. 12).
    #[error(
        "sensor '{sensor}' measures acceleration, which needs a non-singular M̄s = Ms + (q b²/V²) As2 (Eq. 12); it is singular at q = {q}"
    )]
    SingularMass {
        /// The first acceleration sensor.
        sensor: String,
        /// The dynamic pressure.
        q: f64,
    },
    /// Gains of the wrong size.
    #[error(
        "gains: {found} values given, {}",
        if *expected == 0 {
            format!(
                "but the model has no feedback loop to close ({inputs} control inputs, {outputs} sensors): give no gains"
            )
        } else {
            format!("expected {expected} ({inputs} inputs x {outputs} outputs, row by row)")
        }
    )]
    GainLength {
        /// `n_u · n_y`.
        expected: usize,
        /// `n_u`.
        inputs: usize,
        /// `n_y`.
        outputs: usize,
        /// Values given.
        found: usize,
    },
    /// A NaN or infinite gain.
    #[error("gains[{index}] = {value} is not finite")]
    NonFiniteGain {
        /// Position in the list.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The system at a flight condition has a non-finite entry: the model, the fit, the
    /// gains or the flight condition overflow (e.g. a speed of 1e-300 puts `q b / V` and
    /// `R V / b` out of range).
    #[error(
        "the state-space system at q = {q:.6e}, V = {velocity:.6e} has {matrix}[{row}][{col}] = {value}: the model, the fit, the gains or the flight condition overflow"
    )]
    NonFinite {
        /// `Z`, `A`, `B`, `Bw`, `C`, `D` or `Dw`.
        matrix: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The entry.
        value: f64,
        /// Dynamic pressure.
        q: f64,
        /// Speed.
        velocity: f64,
    },
    /// `I − D G_c` is singular (Eq. 25).
    #[error("the closed loop is ill-posed: I - D Gc is singular (Eq. 25)")]
    SingularFeedthroughLoop,
}
