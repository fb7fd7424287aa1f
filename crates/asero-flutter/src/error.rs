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
    /// [`crate::pk::PkSettings::max_eigen_solves`] ran out in the lead-in from `q = 0` to
    /// the sweep's start (at its speed): the sweep has no first point.
    #[error(
        "the p-k solution spent its budget of eigen-solves ({solves}) in the lead-in from q = 0 to the sweep's start q = {q_start:e}, stopping at q = {q:e}: no sweep was made"
    )]
    BudgetSpent {
        /// The solves made.
        solves: usize,
        /// Where the lead-in stopped.
        q: f64,
        /// The sweep's starting `q`.
        q_start: f64,
    },
    /// A model feature the method does not handle.
    #[error("{field}: {reason}")]
    Unsupported {
        /// The model field.
        field: String,
        /// Why, and what to use instead.
        reason: &'static str,
    },
    /// The model and the range would put entries beyond the eigen-solve's safe range
    /// ([`crate::pk`]'s `MAX_ENTRY`, 10¹⁵⁰) into the matrices: an overflow, reported
    /// instead of a non-finite matrix.
    #[error(
        "the model and the sweep overflow the eigen-solve: the largest entry of {term} over the range is {value:e} (the limit is {limit:e}); check the model's units and the range"
    )]
    Overflow {
        /// The term of the matrix that overflows.
        term: &'static str,
        /// Its bound over the range.
        value: f64,
        /// The limit.
        limit: f64,
    },
    /// The k-method's eigenproblem at a reduced frequency has no finite matrix (a singular
    /// `M + c Q(ik)` or `K − ω² M`, or an overflow) or no converged eigen-solve.
    #[error("k-method at k = {k}: {what}; check the model's mass, stiffness and aerodynamic matrices and the range")]
    Singular {
        /// The reduced frequency.
        k: f64,
        /// What failed.
        what: &'static str,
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
    /// The roots at a flight condition of the sweep could not be computed: a non-finite
    /// state matrix `Z⁻¹A` (an overflow in the model, the fit or the flight condition, or a
    /// singular `M̄_s`), or the eigensolver's non-convergence.
    #[error(
        "no roots at q = {q:.6e}, V = {velocity:.6e}: {error}; check the model, the fit and the range for values that overflow"
    )]
    Eigen {
        /// Dynamic pressure of the flight condition.
        q: f64,
        /// Its speed.
        velocity: f64,
        /// What the eigen solve found.
        error: crate::eigen::EigenError,
    },
}

impl SearchError {
    /// An eigen-solve failure at `flight`.
    pub(crate) fn eigen(
        flight: asero_statespace::FlightCondition,
    ) -> impl FnOnce(crate::eigen::EigenError) -> SearchError {
        move |error| SearchError::Eigen { q: flight.q, velocity: flight.velocity, error }
    }

    /// Wraps a family's error.
    pub(crate) fn system<E: std::error::Error + Send + Sync + 'static>(error: E) -> SearchError {
        SearchError::System(Box::new(error))
    }
}

/// `Ok` when `x` is finite, else [`FlutterError::Field`] (`FieldError::NonFinite`) naming
/// `field`.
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
