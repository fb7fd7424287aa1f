//! Rational function approximation of tabulated unsteady aerodynamics `Q(ik)`.
//!
//! `asero-rfa` has one job: fit tabulated generalized aerodynamic forces with Eq. (2) of
//! Karpel's "Reduced-Order Aeroelastic Models via Dynamic Residualization" (J. Aircraft,
//! 1990),
//!
//! `Q̃(s̄) = A_0 + A_1 s̄ + A_2 s̄² + D (s̄ I − R)⁻¹ E s̄`,
//!
//! by the minimum-state (MS) method (`n_L` lag states in total) or by Roger's method
//! (`n_L` lags per column of `Q`), under the per-term constraints of Eqs. (26)–(28). It
//! depends on `asero-model` only and knows nothing about state space: the coefficients
//! are in the model file's sign (`+q Q ξ`), and the state-space layer converts.
//!
//! Main types:
//!
//! - [`AeroData`]: the tables `Q(ik_l)` (from a [`asero_model::Model`] or given directly);
//! - [`FitSettings`]: method, [`Roots`] (default `γ_i = 1.7 k_max (i/(n_L+1))²`, see
//!   [`default_roots`]), [`ConstraintSet`] (serde data: `regular`, `special(..)`,
//!   `custom(..)`; `FitSettings::default()` has the seed's `regular`, the CLI's default is
//!   [`ConstraintSet::for_model`], which also matches rigid-body columns' damping at the
//!   lowest `k`), [`Weighting`], iteration limits, [`RootOptimization`];
//! - [`fit`] → [`Fit`]: a [`RationalApproximation`] (serde: the fit file) and a
//!   [`FitReport`] with its [`Status`] (asero's one vocabulary, re-exported from
//!   `asero-model`), the [`FitLimit`] it stopped on, work counters and [`ErrorReport`].
//!
//! How the fit works (substitution of the constraints, projection, Levenberg–Marquardt on
//! `D` and `E`, the gradient root search with its analytic derivatives in `ln γ`, and the
//! older alternation and Nelder–Mead search kept as options) is documented at [`fit()`]
//! and, for users of the CLI, in `docs/fit-format.md` (which also specifies the fit file).
//! By default the roots are optimized and the number of lags is [`automatic_lags`].
//! No file I/O here: the fit file is the serde form of [`RationalApproximation`], read
//! and written by the caller (e.g. with `asero_model::parse`).
//!
//! ```
//! use asero_rfa::{AeroData, FitSettings, Roots, Status};
//! use num_complex::Complex64;
//! // One term, Q(ik) = 1 + 0.3 ik − 0.1 k² + 0.5 ik/(ik + 0.2): Eq. (2) with one lag.
//! let k = vec![0.0, 0.1, 0.2, 0.4, 0.6, 0.8, 1.0];
//! let q = k.iter().map(|&k| {
//!     let s = Complex64::new(0.0, k);
//!     vec![vec![1.0 + 0.3 * s + 0.1 * s * s + 0.5 * s / (s + 0.2)]]
//! }).collect();
//! let data = AeroData::from_complex(1, 0, 0, k, q)?;
//! let settings = FitSettings { roots: Roots::Given(vec![0.2]), ..FitSettings::default() };
//! let fit = asero_rfa::fit(&data, &settings)?;
//! assert_eq!(fit.report.status, Status::Converged);
//! assert!(fit.report.errors.normalized_error < 1e-12);
//! assert!((fit.approximation.A1[0][0] - 0.3).abs() < 1e-12);
//! # Ok::<(), asero_rfa::FitError>(())
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod approximation;
mod constraints;
mod data;
mod error;
mod fit;
mod lm;
mod lstsq;
mod problem;
mod report;
mod settings;
mod weights;

pub use approximation::{Method, RationalApproximation};
pub use asero_model::Status;
pub use constraints::{
    Coefficient, ColumnSelection, ConstraintSet, Override, RowSelection, Rule, TermConstraint, TermConstraints,
};
pub use data::AeroData;
pub use error::FitError;
pub use fit::{Fit, RootProgress, fit, fit_model, fit_with_progress};
pub use report::{ErrorReport, FitLimit, FitReport, TermError};
pub use settings::{
    DEFAULT_LAGS, FitSettings, GIVEN_ROOT_RANGE, GradientSearch, NelderMead, RootOptimization, Roots, Solver, Start,
    automatic_lags, check_roots, default_roots,
};
pub use weights::{TermWeights, Weighting};
