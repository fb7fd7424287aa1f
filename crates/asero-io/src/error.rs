//! [`ImportError`]: why OUTPUT4 matrices could not be imported into a model, shared by
//! [`crate::import_op4`] and the table layouts of [`crate::qhh`] (a module of its own so
//! that neither of them imports the other).

use crate::op4::Op4Matrix;
use asero_model::ModelError;
use thiserror::Error;

/// Why matrices could not be imported into a model. Each variant names the matrix.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ImportError {
    /// No matrix of that name in the file.
    #[error("{role}: no matrix named '{name}' in the file (it has: {})", available.join(", "))]
    Missing {
        /// `mass`, `stiffness`, `damping` or `aero`.
        role: &'static str,
        /// The name asked for.
        name: String,
        /// The names in the file.
        available: Vec<String>,
    },
    /// A structural matrix that is complex.
    #[error("{role}: matrix {name} is complex; a structural matrix must be real")]
    NotReal {
        /// The role.
        role: &'static str,
        /// The matrix.
        name: String,
    },
    /// A matrix of the wrong size.
    #[error("{role}: matrix {name} is {} x {}, expected {} x {}", found.0, found.1, expected.0, expected.1)]
    Shape {
        /// The role.
        role: &'static str,
        /// The matrix.
        name: String,
        /// Expected rows and columns.
        expected: (usize, usize),
        /// Rows and columns found.
        found: (usize, usize),
    },
    /// A side-by-side aerodynamic matrix whose columns do not match the modes and `k` list.
    #[error("aero: matrix {name} is {nrows} x {ncols}; {reason} ({n_k} values of k were given)")]
    AeroColumns {
        /// The matrix.
        name: String,
        /// Its rows.
        nrows: usize,
        /// Its columns.
        ncols: usize,
        /// Number of `k` values given.
        n_k: usize,
        /// What does not match.
        reason: String,
    },
    /// Several matrices of the aerodynamic name, but not one per `k`.
    #[error("aero: {found} matrices are named '{name}', but {n_k} values of k were given")]
    AeroCount {
        /// The name.
        name: String,
        /// How many matrices have it.
        found: usize,
        /// Number of `k` values given.
        n_k: usize,
    },
    /// An empty `k` list.
    #[error("aero: no reduced frequencies k were given")]
    NoK,
    /// The model built does not validate.
    #[error("the imported model is invalid: {0}")]
    Model(#[from] ModelError),
}

impl ImportError {
    pub(crate) fn missing(role: &'static str, name: &str, matrices: &[Op4Matrix]) -> ImportError {
        ImportError::Missing { role, name: name.into(), available: matrices.iter().map(|m| m.name.clone()).collect() }
    }
}
