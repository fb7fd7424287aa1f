//! Reduced-order aeroservoelastic models: Karpel's Eqs. (15)–(25).
//!
//! `asero-reduce` has one job: from a full state-space system it removes the states
//! `x_e = {ξ_e, ξ̇_e}` of chosen structural modes, expressing them through the retained
//! states `x_r = {ξ_r, ξ̇_r, x_a, x_c, x_g}` (Eq. 15) by a constraint (Eq. 16)
//!
//! `x_e = F x_r + G u + G_w w + H ẋ_r`,
//!
//! which turns the retained rows into the reduced system of Eqs. (17)–(18), again a
//! [`StateSpace`] (with feedthrough `D̃`). It sits on `asero-statespace` and knows nothing
//! about eigenvalues or flutter. There is **one code path** ([`reduce_with`]); the three
//! [`Method`]s only supply `F, G, G_w, H` ([`constraint`]):
//!
//! - **mode truncation**: all zero;
//! - **static residualization**, Eqs. (19)–(20): `K̄_ee ξ_e = F_1 x_r − F̄_w,e w − M̄_er ξ̈_r`;
//! - **dynamic residualization**, Eqs. (21)–(24): adds `ξ̇_e` from the derivative of the
//!   eliminated equations, through `X = [K̄_ee B̄_ee; 0 X_22]`, inverted in block form.
//!
//! **Everything is read off the assembled full system** and its [`Partition`], not the
//! model: the `ξ̇` rows of `A` are `[−K̄_s −B̄_s −D̄ −F̄_c −F̄_g]`, the `ξ̇` rows of `B_w` are
//! `−F̄_w`, the `ξ̇` block of `Z` is `M̄_s`, and the rows of `o = {x_a, x_c, x_g}` give
//! `ẋ_o = A_o x + B_o u + B_w,o w` (so `E_s,e`, `R̄`, `E_c C_c1`, `A_c`, `B_c`, `A_g`, `B_g`).
//! The dynamic `F_2`, `G`, `G_w` are `A_e,o` times those rows, which is Eq. (23) term by
//! term. **The `D̄_e E_g D_g1 w` term** of Eq. (23), which the paper neglects, is *kept*:
//! it is the `ẋ_a` row's `w` column and enters `G_w` like the other terms (it is zero
//! when no gust filter has a direct term `D_g1`).
//!
//! Main types: [`Method`], [`Selection`] (by model index, by name, or the `n`
//! highest-frequency modes, ranked by `K̄_ii / M̄_ii`), [`ReductionSpec`], [`Constraint`],
//! [`Split`], the entry points [`reduce`] and [`reduce_modes`], and [`ReducedFamily`]
//! (assembler + spec, one reduced system per flight condition). `ReducedFamily`
//! implements `asero-statespace`'s [`asero_statespace::SystemFamily`] with [`ReduceError`]
//! as its error, so a flutter search (`asero-flutter`) or an
//! [`asero_statespace::ClosedLoop`] takes it directly. The reduced [`Partition`] drops the
//! eliminated modes (blocks and [`asero_statespace::ModeStates`] renumbered) and lists
//! their names in `partition.eliminated`. The closed loop of a reduced model is
//! [`StateSpace::closed_loop`] (Eq. 25, with `D̃`).
//!
//! Rigid-body modes (zero stiffness, singular `K̄_ee`) cannot be residualized
//! ([`ReduceError::RigidBodyModes`]); they may be truncated. Nor can modes at a `q` where
//! their stiffness with its aerodynamic part, `K̄_ee`, is singular (the eliminated modes
//! diverge there with the retained ones held still: [`ReduceError::SingularStiffness`]).
//!
//! ```
//! use asero_reduce::{Method, ReductionSpec, Selection, reduce};
//! # fn demo(full: &asero_statespace::StateSpace) -> Result<(), asero_reduce::ReduceError> {
//! let spec = ReductionSpec { method: Method::DynamicResidualization, eliminate: Selection::Highest(2) };
//! let reduced = reduce(full, &spec)?;
//! assert_eq!(reduced.n_states(), full.n_states() - 4);
//! assert_eq!(reduced.partition.eliminated.len(), 2);
//! # Ok(()) }
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod error;
mod family;
mod reduce;

pub use asero_statespace::{Partition, StateSpace};
pub use error::ReduceError;
pub use family::ReducedFamily;
pub use reduce::{Constraint, Method, ReductionSpec, Selection, Split, constraint, reduce, reduce_modes, reduce_with};
