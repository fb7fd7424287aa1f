//! Errors of the reduction layer: bad input, each naming what is wrong.

use asero_statespace::StateSpaceError;
use thiserror::Error;

/// What is wrong with a reduction request.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ReduceError {
    /// A mode name that is not among the system's retained modes.
    #[error("unknown mode '{name}': the system's modes are {known:?}")]
    UnknownMode {
        /// The name asked for.
        name: String,
        /// The retained modes' names.
        known: Vec<String>,
    },
    /// A model index that is not a retained mode of the system.
    #[error("mode index {index} is not a retained mode of the system (model indices present: {present:?})")]
    IndexOutOfRange {
        /// The index asked for.
        index: usize,
        /// The model indices of the retained modes.
        present: Vec<usize>,
    },
    /// The request would eliminate every structural mode.
    #[error("cannot eliminate all {n_modes} structural modes: at least one must be retained")]
    AllModesEliminated {
        /// Number of retained modes of the system.
        n_modes: usize,
    },
    /// Residualization of modes with zero stiffness (rigid-body modes: their rows of
    /// `K̄_ee` vanish).
    #[error(
        "cannot residualize {}: K̄_ee is singular at q = {q} (they have zero stiffness: rigid-body modes); truncate \
         them instead",
        names(modes)
    )]
    RigidBodyModes {
        /// The modes with zero stiffness.
        modes: Vec<String>,
        /// The dynamic pressure of the check.
        q: f64,
    },
    /// Residualization where `K̄_ee = K_ee + q Ā0_ee` (structural plus aerodynamic
    /// stiffness of the eliminated modes) is singular although no mode lacks stiffness: the
    /// eliminated modes, with the retained ones held still, diverge statically at this `q`,
    /// and static or dynamic residualization is undefined there.
    #[error(
        "cannot residualize {} at q = {q}: their stiffness with its aerodynamic part, K̄_ee, is singular there (the \
         eliminated modes, the retained ones held still, diverge statically at this q; residualization is \
         undefined at it); truncate them, or eliminate fewer",
        names(modes)
    )]
    SingularStiffness {
        /// The eliminated modes.
        modes: Vec<String>,
        /// The dynamic pressure.
        q: f64,
    },
    /// `X_22 = K̄_ee + D̄_e E_s,e` of dynamic residualization (Eq. 23) is singular.
    #[error("dynamic residualization: X22 = K̄_ee + D̄_e E_s,e is singular at q = {q} (Eq. 23)")]
    SingularX22 {
        /// The dynamic pressure.
        q: f64,
    },
    /// The reduced `Z̃ = Z_rr − A_re H` (Eq. 18) is singular.
    #[error("the reduced mass matrix Z̃ = Z_rr - A_re H is singular at q = {q} (Eq. 18)")]
    SingularReducedMass {
        /// The dynamic pressure.
        q: f64,
    },
    /// Residualization of a system that is already reduced (its `Z` no longer has the
    /// structure of Eq. 9 that the constraint matrices are read from).
    #[error(
        "residualization needs a full system; this one already eliminated {eliminated:?} (truncate further, or reduce the full system once)"
    )]
    AlreadyReduced {
        /// The modes eliminated before.
        eliminated: Vec<String>,
    },
    /// Constraint matrices of the wrong shape (Eq. 16).
    #[error("constraint matrix {which} is {found_rows}x{found_cols}, expected {rows}x{cols}")]
    ConstraintShape {
        /// `F`, `G`, `G_w` or `H`.
        which: &'static str,
        /// Expected rows (`2 n_e`).
        rows: usize,
        /// Expected columns.
        cols: usize,
        /// Rows given.
        found_rows: usize,
        /// Columns given.
        found_cols: usize,
    },
    /// The state-space layer rejected the flight condition or the assembly.
    #[error(transparent)]
    StateSpace(#[from] StateSpaceError),
}

/// `modes 'a', 'b'` or `mode 'a'`: mode names as the error messages list them.
fn names(modes: &[String]) -> String {
    let list: Vec<String> = modes.iter().map(|m| format!("'{m}'")).collect();
    format!("{} {}", if modes.len() == 1 { "mode" } else { "modes" }, list.join(", "))
}
