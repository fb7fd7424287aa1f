//! The error type of the planform and the build, each variant naming the field.

use asero_beam::BeamError;
use asero_dlm::DlmError;
use asero_model::{FieldError, ModelError};
use thiserror::Error;

/// What is wrong with a planform. Fields are named as paths of the planform file, e.g.
/// `controls[2].hinge` or `reduced_frequencies[3]`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WingError {
    /// Malformed text, an unknown or a missing field (line and column in the message).
    #[error("{0}")]
    Parse(ModelError),
    /// A NaN or infinite number, or a number, a count or a list length outside its allowed
    /// range, naming the field.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// A hinge line outside the surface (its chord fraction not strictly between 0 and 1).
    #[error(
        "controls[{index}].hinge ({name}): chord fraction {hinge} is outside the surface; a hinge line lies strictly between the leading edge (0) and the trailing edge (1)"
    )]
    HingeOutside {
        /// The control's index.
        index: usize,
        /// Its name.
        name: String,
        /// The hinge fraction given.
        hinge: f64,
    },
    /// A hinge line that does not run along box edges.
    #[error(
        "controls[{index}].hinge ({name}): chord fraction {hinge} is not a chordwise box edge of panel '{panel}' (its edges are {edges:?}); put a box edge at the hinge with `chordwise: fractions([...])`"
    )]
    HingeNotOnBoxEdge {
        /// The control's index.
        index: usize,
        /// Its name.
        name: String,
        /// The hinge fraction.
        hinge: f64,
        /// The panel.
        panel: String,
        /// The panel's chordwise box edges.
        edges: Vec<f64>,
    },
    /// A span fraction out of `[0, 1]`, or `η₀ ≥ η₁`.
    #[error("controls[{index}].span ({name}): [{eta0}, {eta1}]: {reason}")]
    SpanFractions {
        /// The control's index.
        index: usize,
        /// Its name.
        name: String,
        /// `η₀`.
        eta0: f64,
        /// `η₁`.
        eta1: f64,
        /// What is wrong.
        reason: String,
    },
    /// A control-surface span end that does not fall on a strip edge.
    #[error(
        "controls[{index}].span ({name}): η = {eta} (y = {y}) is not a spanwise strip edge; the nearest strip edge is at y = {nearest}"
    )]
    SpanNotOnStripEdge {
        /// The control's index.
        index: usize,
        /// Its name.
        name: String,
        /// The span fraction.
        eta: f64,
        /// Its station.
        y: f64,
        /// The nearest strip edge.
        nearest: f64,
    },
    /// The beam does not reach a point where the structure is needed.
    #[error("{what} at y = {y} lies outside the beam [{root}, {tip}]: the beam must span the whole lifting surface")]
    OutsideBeam {
        /// What needs the structure there (a box, a sensor).
        what: String,
        /// The station.
        y: f64,
        /// Beam root.
        root: f64,
        /// Beam tip.
        tip: f64,
    },
    /// Two fields that do not go together.
    #[error("{field}: {reason}")]
    Inconsistent {
        /// The field.
        field: String,
        /// Why.
        reason: String,
    },
    /// Bad panels or flow for the doublet-lattice method (a box of zero area, Mach ≥ 1,
    /// k < 0, …), from `asero-dlm`.
    #[error("panels: {0}")]
    Dlm(DlmError),
    /// Bad beam input, from `asero-beam` (fields relative to `beam`).
    #[error("beam: {0}")]
    Beam(BeamError),
    /// The assembled model fails [`asero_model::Model::validate`] (for example an unstable
    /// actuator, or a `mass_coupling` of the wrong length).
    #[error("the assembled model is invalid: {0}")]
    Model(ModelError),
}

// Plain `From`s rather than `#[from]`: the inner error is part of the message, not a
// separate source, so an error chain (anyhow's `{:#}`) prints it once.
impl From<DlmError> for WingError {
    fn from(e: DlmError) -> WingError {
        WingError::Dlm(e)
    }
}

impl From<BeamError> for WingError {
    fn from(e: BeamError) -> WingError {
        WingError::Beam(e)
    }
}
