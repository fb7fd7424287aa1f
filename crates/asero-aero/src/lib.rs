//! Sources of tabulated unsteady aerodynamic forces `Q(ik)`: models to fit, reduce and
//! fly through the rest of asero.
//!
//! `asero-aero` has one job: turn a few physical parameters into an [`asero_model::Model`]
//! whose `Q(ik)` tables come from classical incompressible theory. It sits directly on
//! `asero-model` and on nothing else of asero; it knows nothing about rational
//! approximations, state space or flutter solutions. No file I/O.
//!
//! - [`theodorsen`] and [`sears`]: Theodorsen's `C(k)` and Sears' `S(k)` (midchord gust
//!   reference).
//! - [`TypicalSection`]: Theodorsen's plunge–pitch(–flap) section (NACA Report 496) with
//!   the flap as a mode or as a control surface ([`Flap`]), an optional gust column
//!   ([`GustColumn`]) and sensors ([`SectionSensor`]); [`section_q`] is its `Q(ik)` and
//!   [`TFunctions`] Theodorsen's geometric functions.
//! - [`StripWing`]: a uniform cantilever wing, Ritz bending and torsion modes and
//!   Theodorsen strips; [`StripWing::goland`] is the Goland (1945) wing.
//! - [`Samples`]: the sample models used across the workspace and by `asero sample`.
//!
//! **Sign.** Every `Q` here is in the model file's convention: the generalized aerodynamic
//! force is `+q Q ξ` (Nastran's `M ü + K u = q QHH u`), with `q = ½ ρ V²` and
//! `k = ω b / V`. Gust columns are per unit gust angle `w_g / V`. Plunge is positive down,
//! pitch nose up, flap trailing edge down. Settings are validated; a bad field is an
//! [`AeroError`] that names it.
//!
//! ```
//! use asero_aero::{Samples, TypicalSection, GustColumn, theodorsen};
//!
//! // C(0) = 1 and C(k) -> 1/2 as k grows.
//! assert_eq!(theodorsen(0.0).re, 1.0);
//! assert!((theodorsen(1e3).re - 0.5).abs() < 1e-3);
//!
//! // A plunge-pitch section with a gust column.
//! let section = TypicalSection { gust: GustColumn::Sears { filter: None }, ..TypicalSection::default() };
//! let model = section.model()?;
//! assert_eq!(model.modes, ["h", "alpha"]);
//! assert_eq!(model.n_columns(), 3);
//! // Steady lift slope 2π: force in +h (down) per unit pitch is −2π · 2b.
//! let b = model.semichord;
//! assert!((model.aero.tables[0].re[0][1] + 4.0 * std::f64::consts::PI * b).abs() < 1e-12);
//!
//! // The samples, by name.
//! for name in Samples::NAMES {
//!     assert!(Samples::by_name(name).unwrap().validate().is_ok());
//! }
//! # Ok::<(), asero_aero::AeroError>(())
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod error;
mod functions;
mod quadrature;
mod samples;
mod section;
mod strip;

pub use error::AeroError;
pub use functions::{sears, theodorsen};
pub use samples::Samples;
pub use section::{
    DEFAULT_REDUCED_FREQUENCIES, Flap, GustColumn, SectionSensor, TFunctions, TypicalSection, gust_hinge_coefficient,
    section_q,
};
pub use strip::{MAX_RITZ_FUNCTIONS, QUADRATURE_POINTS, StripWing};
