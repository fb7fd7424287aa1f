//! Errors of the response layer: bad user input and systems without the asked-for
//! response, each naming what is wrong.

use asero_model::field::significant;
use thiserror::Error;

/// Why a response cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ResponseError {
    /// A setting out of range (negative time step, empty list, …).
    #[error("{field} = {value}: {reason}")]
    Setting {
        /// The setting.
        field: String,
        /// Its value, as given.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// `Z` is singular: the system has no explicit form `ẋ = Z⁻¹A x + …`.
    #[error("the system's Z matrix is singular: no explicit state equation (a zero mass?)")]
    SingularZ,
    /// The stationary response of continuous turbulence needs an asymptotically stable
    /// system; these roots are not (flutter, divergence, or a neutrally stable mode that
    /// the turbulence drives).
    #[error(
        "no stationary response at q = {}, V = {}: roots not stable (Re >= -1e-9 max |lambda|): {listing}",
        significant(*q, 6),
        significant(*velocity, 6)
    )]
    NotStationary {
        /// The roots `(Re, Im)` in rad/s.
        roots: Vec<(f64, f64)>,
        /// The roots as text, `re ± im i rad/s (f Hz)`.
        listing: String,
        /// Dynamic pressure.
        q: f64,
        /// Speed.
        velocity: f64,
    },
    /// The Schur decomposition did not converge (a NaN or a pathological matrix).
    #[error("the Schur decomposition of Z⁻¹A did not converge (n = {n})")]
    Schur {
        /// Size.
        n: usize,
    },
    /// The system is not in the form the response needs.
    #[error("{what}")]
    Form {
        /// What is wrong.
        what: String,
    },
}

/// The roots of a [`ResponseError::NotStationary`] as text: `re ± im i rad/s (f Hz)`, five
/// significant digits each (`3.2976 + 17.191i rad/s (2.7361 Hz)`).
pub(crate) fn format_roots(roots: &[(f64, f64)]) -> String {
    roots
        .iter()
        .map(|(re, im)| {
            format!(
                "{} {} {}i rad/s ({} Hz)",
                significant(*re, 5),
                if *im < 0.0 { '-' } else { '+' },
                significant(im.abs(), 5),
                significant(im.abs() / (2.0 * std::f64::consts::PI), 5)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}
