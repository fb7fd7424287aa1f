//! [`FitError`]: what is wrong with the input of a fit. Every variant names the field or
//! the term it concerns. How a fit *ended* (converged or not) is not an error: see
//! [`crate::Status`].

use thiserror::Error;

/// Bad input to a fit, or a loaded approximation that does not fit its data.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FitError {
    /// The tabulated data: sizes, non-finite values, the `k` list.
    #[error("{field}: {message}")]
    Data {
        /// The field, e.g. `aero.tables[2].k`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A setting out of its range (tolerance, iteration limit, number of lags, start).
    #[error("{field}: {message}")]
    Settings {
        /// The setting, e.g. `tolerance`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A lag coefficient `γ_i` that is not positive and finite, i.e. a root `R_i = −γ_i`
    /// that is not negative.
    #[error(
        "roots[{index}]: lag coefficient gamma = {value} must be positive and finite \
         (the root R = -gamma must be negative)"
    )]
    NonNegativeRoot {
        /// Index of the root.
        index: usize,
        /// The `γ` given.
        value: f64,
    },
    /// A given lag coefficient outside [`crate::GIVEN_ROOT_RANGE`] (relative to `k_max`).
    #[error(
        "roots[{index}]: lag coefficient gamma = {} is outside {min:.3e} .. {max:.3e} (1e-6 .. 1e4 times the largest tabulated k = {k_max}): such a lag term is numerically a pure stiffness or apparent-mass term",
        asero_model::field::number(*.value)
    )]
    RootOutOfRange {
        /// Index of the root.
        index: usize,
        /// The `γ` given.
        value: f64,
        /// The largest tabulated `k`.
        k_max: f64,
        /// The smallest `γ` allowed.
        min: f64,
        /// The largest `γ` allowed.
        max: f64,
    },
    /// Two lag coefficients are equal (to a relative `1e-8`): the roots of Eq. (2) must be
    /// distinct.
    #[error(
        "roots[{first}] and roots[{second}]: lag coefficient gamma = {value} is repeated; the roots must be distinct"
    )]
    RepeatedRoot {
        /// The first index.
        first: usize,
        /// The second index.
        second: usize,
        /// The repeated value.
        value: f64,
    },
    /// A data-match constraint at a `k` that is not tabulated, or at the steady table.
    #[error("{field}: k = {k} {reason}; tabulated k: {tabulated}")]
    ConstraintK {
        /// The constraint, e.g. `constraints.custom.overrides[1].a1`.
        field: String,
        /// The `k` asked for.
        k: f64,
        /// Why it cannot be used.
        reason: &'static str,
        /// The tabulated list, for the message.
        tabulated: String,
    },
    /// An index (mode, column) out of range in a constraint set.
    #[error("{field}: index {index} is out of range: there are {count} {what}")]
    IndexOutOfRange {
        /// The list entry, e.g. `constraints.special.eliminated[2]`.
        field: String,
        /// The index given.
        index: usize,
        /// How many there are.
        count: usize,
        /// What is counted ("modes", "columns", …).
        what: &'static str,
    },
    /// Any other inconsistency in a constraint set.
    #[error("{field}: {message}")]
    Constraint {
        /// The constraint.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A term has fewer real equations left after its constraints than lag coefficients
    /// to fit.
    #[error(
        "term ({row}, {column}): {tables} tables give {equations} real equations after its \
         constraints, fewer than the {unknowns} lag coefficients to fit; add tables or use \
         fewer lags"
    )]
    TooFewTables {
        /// Row of `Q`.
        row: usize,
        /// Column of `Q`.
        column: usize,
        /// Tables given.
        tables: usize,
        /// Real equations: `2 (n_k − 1)` less one per data-match constraint.
        equations: usize,
        /// Lag coefficients per term (`n_L`).
        unknowns: usize,
    },
    /// Bad weights.
    #[error("{field}: {message}")]
    Weights {
        /// The weight, e.g. `weighting.per_k[3]`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The fit came out non-finite (the data or the roots overflow the arithmetic): no
    /// approximation is returned rather than one of NaN.
    #[error("the fit is not finite ({what}); the tables or the lag roots (gamma = {roots}) are too extreme for it")]
    NonFinite {
        /// What was found non-finite, e.g. `normalized error NaN`.
        what: String,
        /// The final roots.
        roots: String,
    },
    /// A rational approximation that is malformed or does not belong to the data it is
    /// used with (sizes, `k` list).
    #[error("{field}: {message}")]
    Mismatch {
        /// The field of the approximation, e.g. `k` or `D`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

pub(crate) fn data(field: impl Into<String>, message: impl Into<String>) -> FitError {
    FitError::Data { field: field.into(), message: message.into() }
}

pub(crate) fn settings(field: impl Into<String>, message: impl Into<String>) -> FitError {
    FitError::Settings { field: field.into(), message: message.into() }
}

pub(crate) fn mismatch(field: impl Into<String>, message: impl Into<String>) -> FitError {
    FitError::Mismatch { field: field.into(), message: message.into() }
}
