//! Roots, root loci with mode tracking, flutter and divergence points; the p-k and k
//! methods on tabulated aerodynamics as independent references.
//!
//! `asero-flutter` sits on `asero-statespace` (and reads `asero-model` for the
//! frequency-domain methods). Its parts:
//!
//! - [`eigen`]: the roots of `Z ẋ = A x` — `Z⁻¹A` with the `M̄_s` block solve, LAPACK-style
//!   balancing (faer 0.24 does not balance; measured, it loses 2–4 digits on aeroelastic
//!   matrices and all of them on badly scaled ones), left and right eigenvectors and a
//!   residual. Solvers by measurement (`benches/README.md`): eigenvalues alone through
//!   the block triangular form, then a hand-written Hessenberg reduction by Gaussian
//!   elimination and double-shift QR up to 250 states (under half of LAPACK's `dgeev`
//!   time at the seed's sizes; shifts from aggressive early deflation from 180 states),
//!   faer's multishift QR beyond; eigenvectors by faer.
//! - [`flutter_search`] over a [`SystemFamily`] (the open loop [`asero_statespace::Assembler`],
//!   a [`ClosedLoop`], or a reduced model, `asero_reduce::ReducedFamily`; the trait and
//!   `ClosedLoop` live in `asero-statespace` and are re-exported here; each family has its
//!   own error type, which [`SearchError::System`] carries as it is): every root tracked
//!   from `q = 0` by an optimal assignment on predicted roots, eigenvector correlation
//!   deciding ambiguous steps, adaptive steps; branches labelled by their `q = 0` origin
//!   ([`Origin`]); flutter onsets and ends (hump modes) and divergence refined by Newton on
//!   the bordered eigenproblem with the analytic `dλ/dp`; crossings above the tabulated `k`
//!   reported apart (the fit extrapolates there). [`roots_at`] labels the roots at one
//!   flight condition.
//! - [`pk`] and [`kmethod`]: Nastran-style p-k and the k (V-g) method on the *tabulated*
//!   `Q(ik)` (cubic-spline interpolation in `k`), with the same kind of tracking.
//! - [`pk_check`](mod@pk_check) ([`pk_check()`] and its types, re-exported here): the p-k
//!   check of one state-space [`Crossing`] (a flutter or divergence point): the p-k
//!   method's per-speed solve started at the crossing, followed outward a step at a time
//!   to the p-k sign change and refined by Brent's method (a few solves, no sweep), with
//!   the differences in per cent ([`PkCheck`]): whether the rational approximation is
//!   adequate where it matters.
//! - [`vgf`]: the V-g-f table of any method's result ([`vgf::VgfTable`]: per branch and
//!   point `V`, `ρ`, `q`, the root, `g`, `ζ`, `f` in Hz, `ω`, `k`), one damping definition
//!   per column; [`divergence_mode`] names a divergence point by the structural mode of its
//!   static deformation, so that every method names it the same.
//!
//! - [`matched`]: the matched-point analysis, `V_f(h) = M a(h)` over a grid of altitudes
//!   refined by Brent's method, with the instability speed and the speed of sound given
//!   as closures (the crate knows no atmosphere).
//!
//! Inside, one file per job: `locus` (the state-space search), `pk`, `kmethod`, `pk_check`,
//! and what they share: `sweep` ([`Sweep`], its one set of validation rules and the flight
//! condition at each parameter value, an [`asero_statespace::FlightCondition`]), `error`
//! ([`SearchError`], [`pk::FlutterError`] and the input checks), `root1d` (the one bracketed
//! root finder, Brent's method), `interp` (the tabulated `Q(ik)`), `tracking` (the p-k and
//! k branch continuation), `modes` (structural matrices and mode labels), `crossing`
//! (excluded crossings, hump marking) and `types` (flutter and divergence points).
//!
//! "No flutter in range" is an empty list, not an error; bad ranges are [`SearchError`]s.
//! Every method ends with a [`Status`] (`asero_model`'s verdict, re-exported here) and the
//! counters behind it: [`FlutterSearch::status`] and [`SearchDiagnostics`],
//! [`pk::PkResult::status`] and [`pk::PkDiagnostics`], [`kmethod::KResult::status`] and
//! [`kmethod::KDiagnostics`], [`PkCheck::status`] (its rule documented there) and
//! [`PkCheckDiagnostics`]; each counters type's `status()` documents its rule.
//!
//! ```
//! use asero_flutter::{LocusSettings, Sweep, flutter_search};
//! let model = asero_aero::Samples::typical_section_2dof();
//! let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).unwrap();
//! let asm = asero_statespace::Assembler::new(&model, &fit.approximation).unwrap();
//! let r = flutter_search(&asm, Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 }, &LocusSettings::default()).unwrap();
//! assert_eq!(r.flutter.len(), 1); // near U/(b ω_α) = 2.18 (Theodorsen, V-g reference)
//! ```
#![deny(missing_docs)]
#![allow(non_snake_case)]

mod aed;
mod crossing;
pub mod eigen;
mod error;
mod hqr;
mod interp;
pub mod kmethod;
mod locus;
pub mod matched;
mod modes;
pub mod pk;
pub mod pk_check;
mod root1d;
mod static_mode;
mod sweep;
mod tracking;
mod types;
pub mod vgf;

pub use asero_model::Status;
pub use asero_statespace::{ClosedLoop, SystemFamily};
pub use error::SearchError;
pub use locus::{
    Branch, FlutterSearch, ForcedLeg, ForcedStep, Locus, LocusPoint, LocusSettings, Origin, SearchDiagnostics,
    SweepProgress, flutter_search, flutter_search_with_progress, label_roots, roots_at,
};
pub use pk_check::{
    CheckNote, Crossing, CrossingKind, PkCheck, PkCheckDiagnostics, PkCheckPoint, PkCheckSettings, pk_check,
};
pub use static_mode::{MIN_SHARE, StaticMode, divergence_mode};
pub use sweep::Sweep;
pub use types::{Direction, DivergencePoint, FlutterPoint, START_TOLERANCE, UnstableRoot};

/// A uniform number in `[-0.5, 0.5)` at each call (xorshift64 from `seed`, which must not
/// be zero): the unit tests' reproducible randomness.
#[cfg(test)]
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
