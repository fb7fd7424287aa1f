//! The data of an aeroservoelastic (ASE) model and the schema of asero's model file.
//!
//! `asero-model` is the bottom layer of asero: every other crate takes a [`Model`] and
//! nothing here knows about rational approximations, state space or flutter. A model is
//! the data of Eq. (1) of Karpel's "Reduced-Order Aeroelastic Models via Dynamic
//! Residualization" (J. Aircraft, 1990) in generalized coordinates:
//!
//! - the structure: mode names, generalized mass `M_s`, stiffness `K_s`, damping `B_s`;
//! - control surfaces ([`Control`]): inertia coupling `M_c` and third-order actuators;
//! - gust inputs ([`Gust`]) with optional Dryden shaping filters;
//! - sensors ([`Sensor`]): angular velocity `φ' ξ̇` or acceleration `φ ξ̈` (Eq. 7);
//! - tabulated generalized aerodynamic forces `Q(ik)` ([`Aero`]), `n_s × (n_s+n_c+n_g)`.
//!
//! **Sign.** The generalized aerodynamic force is `+q Q ξ`, Nastran's convention
//! (`M ü + K u = q QHH u`); the paper's `Q` is its negative. Gust columns are per unit
//! gust angle `w_g / V`. See `docs/model-format.md` for the full schema.
//!
//! [`Model::validate`] checks sizes, finiteness, symmetry and positive definiteness of the
//! mass, the `k` list (sorted, non-negative, a steady table at `k ≤` [`K_ZERO_THRESHOLD`])
//! and returns a [`ModelError`] naming the field. The parsers in [`parse`] read RON and JSON
//! text (no file I/O in this crate: the caller reads the file).
//!
//! [`FieldError`] (module [`field`]) is the one error of an input number or count that is
//! not finite or out of range, naming the field, with its `check_*` functions; the model,
//! the aerodynamic settings and the planform all report it.
//!
//! [`Status`] is the verdict vocabulary that every iterative result in asero reports
//! (`converged`, `at_bound`, `flagged`, `not_converged`), kept here, in the bottom layer,
//! so that the fit and the flutter methods share it.
//!
//! ```
//! use asero_model::{Model, Format};
//! let text = r#"(
//!     name: "one mode", semichord: 1.0, modes: ["h"],
//!     mass: [[1.0]], stiffness: [[4.0]],
//!     aero: (mach: 0.0, tables: [
//!         (k: 0.0, re: [[0.0]], im: [[0.0]]),
//!         (k: 0.5, re: [[0.1]], im: [[-0.2]]),
//!         (k: 1.0, re: [[0.3]], im: [[-0.5]]),
//!     ]),
//! )"#;
//! let model = Model::from_str_as(text, Format::Ron)?;
//! assert_eq!(model.n_modes(), 1);
//! let w = asero_model::natural_frequencies(&model);
//! assert!((w[0].unwrap() - 2.0).abs() < 1e-14);
//! # Ok::<(), asero_model::ModelError>(())
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

pub mod field;
mod model;
pub mod parse;
mod status;
mod structure;
mod validate;

pub use field::FieldError;
pub use model::{
    Actuator, Aero, AeroTable, Control, Gust, GustFilter, MACH_MATCH, Model, NoMachSet, Rows, Sensor, SensorKind, Units,
};
pub use parse::Format;
pub use status::Status;
pub use structure::{RIGID_BODY_STIFFNESS, natural_frequencies, natural_frequencies_squared, rigid_body_modes};
pub use validate::{K_ZERO_THRESHOLD, MIN_TABLES, ModelError, SYMMETRY_TOLERANCE};
