//! Beam finite elements of a wing: natural frequencies and mass-normalized mode shapes.
//!
//! `asero-beam` has one job: turn a beam description — a straight elastic axis along `y`
//! with bending stiffness `EI`, torsional stiffness `GJ`, mass and torsional inertia per
//! length, a centre-of-mass offset, concentrated masses and a root condition — into the
//! modes of the generalized eigenproblem `K x = ω² M x`. It depends on no other asero crate
//! (only faer); `asero-wing` interpolates its modes onto aerodynamic boxes. No file I/O.
//!
//! - [`Beam`]: nodes, one [`Section`] per element, [`PointMass`]es, a [`Root`]
//!   (clamped, or free in roll on a sting: one rigid roll mode).
//! - [`Beam::matrices`]: consistent stiffness and mass over the nodal dofs `(w, w', θ)`:
//!   Hermite cubic bending elements (the classical `EI/h³ [12 6h −12 6h; …]` and
//!   `m h/420 [156 22h 54 −13h; …]` matrices, here integrated by exact Gauss quadrature),
//!   linear torsion elements, the coupling `−∫ m x_cg N_wᵀ N_θ dy` of the static unbalance
//!   (Przemieniecki, *Theory of Matrix Structural Analysis*, 1968, ch. 5 and 11).
//! - [`Beam::modes`] → [`Modes`]: `ω` ascending, `Φᵀ M Φ = I`, `Φᵀ K Φ = diag(ω²)`, and
//!   [`Modes::shape`], `(w, dw/dy, θ)` anywhere along the beam from the element shape
//!   functions.
//! - [`BeamError`]: bad input, naming the field.
//!
//! **Signs:** `w` up, `θ` nose up (right-handed about `+y` with `x` aft, `y` toward the
//! tip); a point `x` aft of the elastic axis moves by `w − θ x`.
//!
//! ```
//! use asero_beam::{Beam, Root, Section};
//! // A uniform cantilever: ω₁ = (1.87510)² √(EI / (m L⁴)).
//! let s = Section { bending_stiffness: 1.0, torsional_stiffness: 1.0, mass_per_length: 1.0,
//!                   torsional_inertia: 1e-4, cg_offset: 0.0 };
//! let modes = Beam::uniform(0.0, 1.0, 20, s, Root::Clamped).modes(1)?;
//! assert!((modes.omega[0] / 1.875_104_069f64.powi(2) - 1.0).abs() < 1e-6);
//! // On a roll sting the first mode is the rigid roll w = φ y, at zero frequency.
//! let free = Beam::uniform(0.0, 1.0, 20, s, Root::FreeInRoll { roll_inertia: 0.0 }).modes(2)?;
//! assert_eq!(free.omega[0], 0.0);
//! let tip = free.shape(0, 1.0)?;
//! assert!((tip.w - tip.slope).abs() < 1e-12); // w = φ y at y = 1
//! # Ok::<(), asero_beam::BeamError>(())
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod beam;
mod error;

pub use beam::{Beam, BeamMatrices, DOFS_PER_NODE, MAX_OMEGA2_ERROR, Modes, PointMass, Root, Section, Shape};
pub use error::BeamError;
