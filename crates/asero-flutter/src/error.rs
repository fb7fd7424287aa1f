//! Errors of the flutter library and the checks of its inputs.
//!
//! [`FlutterError`] is the bad input of the frequency-domain methods ([`crate::pk`],
//! [`crate::kmethod`]), each variant naming the field; [`SearchError`] the bad input of the
//! state-space search ([`crate::flutter_search`]). Both methods validate a [`crate::Sweep`]
//! by the same rules (module `sweep`), each reporting it in its own words. How a solution
//! went (no flutter, points beyond the table, steps forced) is never an error: it is the
//! status of the result.

use asero_model::ModelError;
use asero_model::field::{self, FieldError};
use asero_statespace::StateSpaceError;
use thiserror::Error;

/// Bad input to [`crate::pk::pk_flutter`] or [`crate::kmethod::k_method`]. Each variant names the
/// field.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FlutterError {
    /// A number or count that is not finite or outside its range
    /// ([`asero_model::FieldError`]: `NonFinite`, `OutOfRange`, `CountOutOfRange`, the
    /// field named as a path such as `sweep.velocity.v_min` or `settings.steps`).
    #[error(transparent)]
    Field(#[from] FieldError),
    /// A sweep range whose end equals its start.
    #[error("{field}: the range {min} .. {max} is empty; the end must exceed the start")]
    EmptyRange {
        /// The range, e.g. `sweep.velocity` (`v_min .. v_max`).
        field: String,
        /// Its start.
        min: f64,
        /// Its end.
        max: f64,
    },
    /// A sweep range whose end lies below its start.
    #[error("{field}: the range {min} .. {max} is reversed; the end must exceed the start")]
    ReversedRange {
        /// The range.
        field: String,
        /// Its start.
        min: f64,
        /// Its end.
        max: f64,
    },
    /// A model feature the method does not handle.
    #[error("{field}: {reason}")]
    Unsupported {
        /// The model field.
        field: String,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The model fails [`asero_model::Model::validate`].
    #[error("invalid model: {0}")]
    Model(#[from] ModelError),
}

/// Bad input to a search.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SearchError {
    /// The range is empty, reversed or not finite.
    #[error("sweep range: {what}")]
    Range {
        /// What is wrong.
        what: String,
    },
    /// The state-space layer rejected a flight condition of the sweep.
    #[error(transparent)]
    StateSpace(#[from] StateSpaceError),
    /// The family could not produce the system at a flight condition: its own error
    /// ([`asero_statespace::SystemFamily::Error`]: a [`StateSpaceError`] for the open or
    /// closed loop of an `Assembler`, a `ReduceError` for a reduced model), carried as it
    /// is (downcast it to inspect it). Transparent: its `Display` and `source()` are that
    /// error's.
    #[error(transparent)]
    System(Box<dyn std::error::Error + Send + Sync + 'static>),
}

impl SearchError {
    /// Wraps a family's error.
    pub(crate) fn system<E: std::error::Error + Send + Sync + 'static>(error: E) -> SearchError {
        SearchError::System(Box::new(error))
    }
}

/// `Ok` when `x` is finite, else [`FlutterError::NonFinite`] naming `field`.
pub(crate) fn check_finite(field: &str, x: f64) -> Result<(), FlutterError> {
    field::check_finite(field, x)?;
    Ok(())
}

pub(crate) fn check_positive(field: &str, x: f64) -> Result<(), FlutterError> {
    field::check_positive(field, x)?;
    Ok(())
}

pub(crate) fn check_count(field: &str, value: usize) -> Result<(), FlutterError> {
    if value >= 1 {
        Ok(())
    } else {
        Err(FieldError::CountOutOfRange { field: field.into(), value, reason: "must be at least 1".into() }.into())
    }
}
