//! [`ImportError`]: why OUTPUT4 matrices could not be imported into a model, shared by
//! [`crate::import_op4`] and the table layouts of [`crate::qhh`] (a module of its own so
//! that neither of them imports the other).

use crate::op4::Op4Matrix;
use asero_model::ModelError;
use asero_model::field::{MAX_MAGNITUDE, number};
use thiserror::Error;

/// Why matrices could not be imported into a model. Each variant names the matrix.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ImportError {
    /// No matrix of that name in the file.
    #[error(
        "{role}: no matrix named '{name}' in the file ({})",
        if available.is_empty() { "it has none".to_string() } else { format!("it has: {}", available.join(", ")) }
    )]
    Missing {
        /// `mass`, `stiffness`, `damping` or `aero`.
        role: &'static str,
        /// The name asked for.
        name: String,
        /// The names in the file.
        available: Vec<String>,
    },
    /// A structural matrix name that appears more than once in the file with different
    /// contents (identical copies are accepted as one).
    #[error(
        "{role}: {count} matrices are named '{name}' and they differ: the file holds more than one {role} matrix; keep one, or give the one to use another name"
    )]
    Repeated {
        /// `mass`, `stiffness` or `damping`.
        role: &'static str,
        /// The first matrix's name.
        name: String,
        /// How many have the name.
        count: usize,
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
    /// The matrices of one name (a [`crate::qhh::Stack`]) that do not hold the tables
    /// asked for.
    #[error("{role}: {stack}: {reason}")]
    Tables {
        /// `aero` or `gust`.
        role: &'static str,
        /// The matrices, in words ([`crate::qhh::Stack::describe`]).
        stack: String,
        /// What does not match.
        reason: String,
    },
    /// A structural matrix that holds the extra points of the controls and couples them
    /// with the modes by stiffness or damping, which the model cannot hold.
    #[error(
        "{role}: matrix {name}, entry ({row}, {col}), is {}: it couples {mode} with control '{control}' (extra point {extra}); \
         an asero model has no stiffness or damping coupling of a control surface (its rotation is set by its \
         actuator), so it cannot be dropped without changing the model",
        number(*.value)
    )]
    Coupling {
        /// `stiffness` or `damping`.
        role: &'static str,
        /// The matrix.
        name: String,
        /// Row of the entry, 1-based (as Nastran counts).
        row: usize,
        /// Column of the entry, 1-based.
        col: usize,
        /// The entry.
        value: f64,
        /// The mode it couples (`mode 3`).
        mode: String,
        /// The control it couples.
        control: String,
        /// The extra point's position in the matrix, 1-based.
        extra: usize,
    },
    /// A mass matrix holding the extra points whose coupling of a mode and an extra point
    /// differs on the two sides of the diagonal (beyond [`asero_model::SYMMETRY_TOLERANCE`]
    /// of its largest entry), so that the control's mass coupling is not defined.
    #[error(
        "{role}: matrix {name} is not symmetric: entry ({row}, {col}) is {} but entry ({col}, {row}) is {}; the \
         mass coupling of control '{control}' is the extra point's column over the modes, which a symmetric \
         matrix defines",
        number(*.value),
        number(*.transposed)
    )]
    NotSymmetric {
        /// `mass`.
        role: &'static str,
        /// The matrix.
        name: String,
        /// Row of the entry (a mode), 1-based.
        row: usize,
        /// Column of the entry (the extra point), 1-based.
        col: usize,
        /// Entry `(row, col)`.
        value: f64,
        /// Entry `(col, row)`.
        transposed: f64,
        /// The control of that extra point.
        control: String,
    },
    /// An entry of a matrix beyond [`asero_model::field::MAX_MAGNITUDE`], the largest
    /// magnitude a model holds (the model's validation would refuse it naming the model's
    /// field; this names the matrix and the entry in the file).
    #[error(
        "{role}: matrix {matrix}, entry ({row}, {col}), is {}: beyond {}, the largest magnitude a model holds{table}",
        number(*.value),
        number(MAX_MAGNITUDE)
    )]
    Magnitude {
        /// `mass`, `stiffness`, `damping`, `aero` or `gust`.
        role: &'static str,
        /// The matrix, and which of its name ([`crate::qhh::Stack::matrix_in_words`]).
        matrix: String,
        /// Row of the entry in the matrix, 1-based (as Nastran counts).
        row: usize,
        /// Column of the entry in the matrix, 1-based.
        col: usize,
        /// The real or imaginary part that is too large.
        value: f64,
        /// The table it is in, in words (`; in the table of Mach 0.8, k = 0.3`), or empty.
        table: String,
    },
    /// Import settings that contradict each other (a gust matrix without gust names, no Mach set).
    #[error("{0}")]
    Settings(String),
    /// An empty `k` list.
    #[error("aero: no reduced frequencies k were given")]
    NoK,
    /// The model built does not validate. (Its message is this error's; it is not also a
    /// `source`, so that a report of the error chain says it once.)
    #[error("the imported model is invalid: {0}")]
    Model(ModelError),
}

impl From<ModelError> for ImportError {
    fn from(e: ModelError) -> ImportError {
        ImportError::Model(e)
    }
}

impl ImportError {
    pub(crate) fn missing(role: &'static str, name: &str, matrices: &[Op4Matrix]) -> ImportError {
        ImportError::Missing { role, name: name.into(), available: matrices.iter().map(|m| m.name.clone()).collect() }
    }
}
