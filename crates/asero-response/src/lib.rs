//! Gust and control responses of asero's state-space models.
//!
//! `asero-response` sits on `asero-statespace`: it takes an assembled (or reduced, or
//! closed-loop) [`StateSpace`] `Z ẋ = A x + B u + B_w w`, `y = C x + D u + D_w w` and
//! returns what a loads or control engineer asks of it, for the sensors and for the
//! displacement `ξ_i` of every retained structural mode ([`Explicit`]):
//!
//! - **frequency responses** `H(iω) = C (iωZ − A)⁻¹ B + D` of every output to every
//!   control and gust input on a grid ([`frequency_response`], [`log_grid`]); for the
//!   gust-velocity input form ([`asero_statespace::GustInput::Velocity`]) per unit gust
//!   velocity, `H = H_{w_g} + iω H_{ẇ_g}`;
//! - **continuous turbulence** ([`continuous_turbulence`]): the RMS `σ_y` and the
//!   characteristic frequency `N₀ = σ_ẏ/(2π σ_y)` of each output under unit-intensity
//!   white noise through the gust filters of Eq. (8), from the Lyapunov equation
//!   `M P + P Mᵀ + B_w B_wᵀ = 0`, `M = Z⁻¹A`, solved by Bartels–Stewart on the complex
//!   Schur form ([`SchurForm`]); infinite figures are reported with their reason
//!   ([`Infinite`]), band-limited ones by adaptive quadrature ([`quadrature`]);
//! - **discrete gusts** ([`one_minus_cosine`]): the 1-cos gust of CS-25.341(a) by exact
//!   discretization, the gust being the output of a signal generator assembled as the
//!   gust states ([`OneMinusCosine::generator`], [`asero_statespace::GustInput::Realizations`]).
//!
//! It does no file I/O and knows nothing about flutter, fits or reduction methods; the
//! CLI's `asero response` and the study's Table 4 are built on it.
//!
//! **Linear algebra.** The Schur form and the matrix exponential are nalgebra's
//! (`Schur`, `exp`): faer 0.24 keeps its Schur decomposition private and has no matrix
//! exponential. The frequency responses use faer's LU.
//!
//! ```
//! use asero_response::{OneMinusCosine, TimeSettings, TurbulenceSettings, continuous_turbulence, one_minus_cosine};
//! # fn demo(assembler: &asero_statespace::Assembler, flight: asero_statespace::FlightCondition) -> Result<(), Box<dyn std::error::Error>> {
//! let sys = assembler.assemble(flight)?;                      // gusts through their filters
//! let rms = continuous_turbulence(&sys, &TurbulenceSettings::default())?;
//! let gust = OneMinusCosine::new(30.0, 10.0)?;                // H = 30 m, U_ds = 10 m/s
//! let sys1 = gust.assemble(assembler, flight, 0)?;            // the generator as x_g
//! let response = one_minus_cosine(&sys1, &gust, &TimeSettings::default())?;
//! println!("{} peaks at {:.4}", response.outputs[0], response.peaks[0].abs());
//! # let _ = rms; Ok(()) }
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod discrete;
mod error;
mod explicit;
mod frequency;
pub mod quadrature;
mod turbulence;

pub use asero_statespace::StateSpace;
pub use discrete::{
    COARSE_SAMPLES_PER_PERIOD, MAX_STEPS, OneMinusCosine, Peak, SAMPLES_PER_GUST, SAMPLES_PER_PERIOD, TimeResponse,
    TimeSettings, TimeWarning, one_minus_cosine,
};
pub use error::ResponseError;
pub use explicit::{Explicit, INTEGRATOR_TOLERANCE, SCHUR_DEFLATION, STABILITY_TOLERANCE, SchurForm};
pub use frequency::{
    FrequencyResponse, ResponseMatrix, filter_response, frequency_response, log_grid, per_gust_velocity,
};
pub use turbulence::{
    BandLimited, FEEDTHROUGH_TOLERANCE, Figure, Infinite, OutputTurbulence, Turbulence, TurbulenceSettings,
    continuous_turbulence,
};
