//! The error type of the settings structs' constructors.

use asero_model::ModelError;
use asero_model::field::{FieldError, check_reduced_frequency};
use thiserror::Error;

/// What is wrong with the settings of a [`crate::TypicalSection`] or [`crate::StripWing`].
/// Each variant names the field (as a path such as `flap.control.c` or
/// `reduced_frequencies[3]`).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum AeroError {
    /// A NaN or infinite number, or a number or a count outside its allowed range (numbers
    /// of Ritz functions), naming the field.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// The eigen-solve of the structural model failed to converge.
    #[error("{field}: the symmetric eigen-solve of the Ritz model did not converge")]
    EigenSolve {
        /// The settings whose structure was being solved.
        field: String,
    },
    /// The assembled model fails [`asero_model::Model::validate`] (for example a `k` list
    /// without a steady table, an unstable actuator or a sensor of the wrong length).
    #[error("the assembled model is invalid: {0}")]
    Model(#[from] ModelError),
}

/// Each `k` finite and non-negative; sorting and the steady table are left to
/// [`asero_model::Model::validate`].
pub(crate) fn check_reduced_frequencies(field: &str, ks: &[f64]) -> Result<(), AeroError> {
    for (i, &k) in ks.iter().enumerate() {
        check_reduced_frequency(&format!("{field}[{i}]"), k)?;
    }
    Ok(())
}
