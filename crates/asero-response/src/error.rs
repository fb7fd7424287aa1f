//! Errors of the response layer: bad user input and systems without the asked-for
//! response, each naming what is wrong.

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
        "no stationary response at q = {q:.6e}, V = {velocity:.6e}: roots not stable (Re >= -1e-9 |lambda|max): {listing}"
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

/// The roots of a [`ResponseError::NotStationary`] as text: `re ± i·im rad/s (f Hz)`.
pub(crate) fn format_roots(roots: &[(f64, f64)]) -> String {
    roots
        .iter()
        .map(|(re, im)| {
            format!(
                "{re:.4e} {} {:.4e}i rad/s ({:.4} Hz)",
                if *im < 0.0 { '-' } else { '+' },
                im.abs(),
                im.abs() / (2.0 * std::f64::consts::PI)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}
