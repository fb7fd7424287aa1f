//! State-space aeroservoelastic models: Karpel's Eqs. (4)–(14).
//!
//! `asero-statespace` sits on `asero-model` and `asero-rfa`: from a [`Model`] and a
//! [`RationalApproximation`] of its aerodynamics it assembles, at a [`FlightCondition`],
//!
//! `Z ẋ = A x + B u + B_w w`,  `y = C x + D u + D_w w`,  `x = {ξ, ξ̇, x_a, x_c, x_g}`
//!
//! exactly as Eqs. (5)–(12) of the seed (with the corrections of `theory.md`: the lag-state
//! row carries `E_c C_c1`, `E_g C_g1`, and `E_g D_g1` enters `B_w`). Third-order actuators
//! (Eq. 6) and Dryden or von Kármán gust filters (Eq. 8) are realized in phase-variable
//! form ([`filters`]); angular-velocity and acceleration sensors follow Eqs. (11)–(12).
//! [`StateSpace`] is the one system type of asero: full and reduced models alike, with
//! its [`Partition`] (named blocks and per-mode state indices), the closed loop
//! [`StateSpace::closed_loop`] (Eq. 25, which is Eq. 14 when `D = 0`) and the frequency
//! response [`StateSpace::frequency_response`].
//!
//! **Families.** [`SystemFamily`] ([`family`]) is a family of systems over flight
//! conditions, with its own error type: the full open loop [`Assembler`] (Eqs. 4–14), the
//! closed loop [`ClosedLoop`] of any family (Eq. 25), and reduced models (`asero-reduce`'s
//! `ReducedFamily`). Root loci and flutter searches (`asero-flutter`) take any family.
//!
//! **Signs.** Model files and fits use the force convention `+q Q ξ`; [`Assembler::new`]
//! is the one place that converts to the paper's `Q_paper = −Q_file`. Gust columns are per
//! unit gust angle `w_g/V`, so `1/V` appears in `K̄_g`, `B̄_g` and the lag-state gust term.
//!
//! This crate knows nothing about eigenvalues, flutter or reduction.
//!
//! ```
//! use asero_statespace::{Assembler, FlightCondition};
//! # fn fit_for(m: &asero_model::Model) -> asero_rfa::RationalApproximation { unimplemented!() }
//! # fn demo(model: &asero_model::Model, fit: &asero_rfa::RationalApproximation) -> Result<(), asero_statespace::StateSpaceError> {
//! let assembler = Assembler::new(model, fit)?;           // once per model and fit
//! for q in [0.0, 0.5, 1.0] {
//!     let sys = assembler.assemble(FlightCondition::new(q, 100.0)?)?;   // per flight condition
//!     assert_eq!(sys.Z.nrows(), sys.partition.n_states());
//! }
//! # Ok(()) }
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod assemble;
mod error;
mod export;
pub mod family;
pub mod filters;
mod flight;
pub mod linalg;
mod system;

pub use asero_model::Model;
pub use asero_rfa::RationalApproximation;
pub use assemble::{Assembler, GustInput, assemble};
pub use error::StateSpaceError;
pub use export::{BlockEntry, SystemFile};
pub use family::{ClosedLoop, SystemFamily};
pub use flight::FlightCondition;
pub use system::{Block, BlockKind, GustForm, Input, Loop, ModeStates, Output, Partition, StateSpace};
