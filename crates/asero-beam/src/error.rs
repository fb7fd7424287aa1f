//! The error type: bad beam input, each variant naming the field.

use thiserror::Error;

/// What is wrong with a [`crate::Beam`] or a request to its modes. Fields are named as
/// paths, e.g. `sections[3].bending_stiffness` or `point_masses[0].y`.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BeamError {
    /// Fewer than two nodes (a beam needs at least one element).
    #[error("nodes: {count} nodes given, at least 2 are needed (one element)")]
    TooFewNodes {
        /// The number of nodes given.
        count: usize,
    },
    /// The node stations are not strictly increasing.
    #[error("nodes[{index}]: y = {} does not exceed the previous node's y = {}", num(*value), num(*previous))]
    NodesNotIncreasing {
        /// The offending node.
        index: usize,
        /// Its station.
        value: f64,
        /// The previous node's station.
        previous: f64,
    },
    /// One section per element is needed.
    #[error("sections: {sections} sections given for {elements} elements (one per element)")]
    SectionCount {
        /// Sections given.
        sections: usize,
        /// Elements (nodes − 1).
        elements: usize,
    },
    /// A NaN or infinite number.
    #[error("{field}: value {} is not finite", num(*value))]
    NonFinite {
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number that must be positive (stiffness, mass per length) is not.
    #[error("{field}: value {} must be positive", num(*value))]
    NotPositive {
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number that must not be negative (a concentrated mass, a roll inertia) is.
    #[error("{field}: value {} must not be negative", num(*value))]
    Negative {
        /// The field.
        field: String,
        /// The value.
        value: f64,
    },
    /// An inertia about the elastic axis below what the mass and its offset imply
    /// (`I_θ ≥ m x²`: the inertia about the centre of mass cannot be negative; for a
    /// section it must be positive so that the mass matrix is positive definite).
    #[error("{field}: inertia {} about the elastic axis is below m x_cg² = {} (the inertia about the centre of mass would be {})", num(*inertia), num(*minimum), num(inertia - minimum))]
    InertiaTooSmall {
        /// The field.
        field: String,
        /// The inertia given.
        inertia: f64,
        /// `m x²`.
        minimum: f64,
    },
    /// A concentrated mass outside the beam.
    #[error("point_masses[{index}].y: y = {} is outside the beam [{}, {}]", num(*y), num(*root), num(*tip))]
    PointMassOutside {
        /// The point mass.
        index: usize,
        /// Its station.
        y: f64,
        /// Root station.
        root: f64,
        /// Tip station.
        tip: f64,
    },
    /// More modes (or none) requested than the beam has degrees of freedom.
    #[error("modes: {requested} modes requested; between 1 and {available} are available")]
    ModeCount {
        /// Modes requested.
        requested: usize,
        /// Free degrees of freedom.
        available: usize,
    },
    /// A station outside the beam, where the shape functions are undefined.
    #[error("y = {} is outside the beam [{}, {}]", num(*y), num(*root), num(*tip))]
    OutsideBeam {
        /// The station asked for.
        y: f64,
        /// Root station.
        root: f64,
        /// Tip station.
        tip: f64,
    },
    /// The mass matrix is not positive definite (Cholesky fails).
    #[error("the assembled mass matrix is not positive definite")]
    MassNotPositiveDefinite,
    /// The symmetric eigen-solve did not converge.
    #[error("the symmetric eigen-solve of the beam did not converge")]
    EigenSolve,
    /// A requested mode's `ω²` is not resolved in double precision: its error bound (from
    /// the residual of `K x = ω² M x`) exceeds [`crate::MAX_OMEGA2_ERROR`] of it (or the
    /// computed `ω²` is not positive), because the beam's properties span too many orders
    /// of magnitude.
    #[error(
        "elastic mode {mode}: {}; the beam's stiffness or inertia spans too many orders of magnitude for double \
         precision (the lowest omega^2 of the discretized beam is {omega2_min:.4e} 1/s^2)",
        if *bound == f64::INFINITY {
            "the eigen-solve found no positive omega^2 (the stiffness matrix is not positive definite in double \
             precision)"
                .to_string()
        } else {
            format!("omega^2 = {omega2:.4e} 1/s^2 is resolved only to {bound:.1e} relative (more than {limit:e})")
        }
    )]
    Unresolved {
        /// The elastic mode, from 1.
        mode: usize,
        /// Its computed `ω²`.
        omega2: f64,
        /// The bound on its relative error (infinite for a computed `ω² ≤ 0`).
        bound: f64,
        /// The limit, [`crate::MAX_OMEGA2_ERROR`].
        limit: f64,
        /// The smallest computed `ω²` of the discretized beam.
        omega2_min: f64,
    },
}

/// A number as a message shows it: as written (`0.5`, `-1`, `NaN`) where that is short, in
/// exponent form (`1e-30`, `1e300`) where Rust's shortest round-trip digits run long (1e-30
/// printed 32 characters). The rule of `asero_model::field::number`, which this crate,
/// depending on no other asero crate, cannot call.
fn num(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 24 { plain } else { format!("{x:e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Extreme values read as numbers, not as 32 digits of zeros.
    #[test]
    fn messages_write_extreme_numbers_in_exponent_form() {
        let e =
            BeamError::InertiaTooSmall { field: "sections[0].torsional_inertia".into(), inertia: 1e-30, minimum: 2.0 };
        let m = e.to_string();
        assert!(m.contains("inertia 1e-30 about") && m.contains("m x_cg² = 2 ("), "{m}");
        let m = BeamError::NotPositive { field: "f".into(), value: -1e300 }.to_string();
        assert_eq!(m, "f: value -1e300 must be positive");
        let m = BeamError::NonFinite { field: "f".into(), value: f64::NAN }.to_string();
        assert_eq!(m, "f: value NaN is not finite");
        assert_eq!(num(0.25), "0.25");
    }
}
