//! Families of state-space systems over flight conditions: the trait [`SystemFamily`]
//! that root loci and flutter searches (`asero-flutter`) ask for systems, its
//! implementation for the full open loop [`Assembler`] (Eqs. 4–14 at each
//! [`FlightCondition`]), and [`ClosedLoop`], the closed loop `u = G_c y` of any family
//! (Eq. 25, which is Eq. 14 when `D = 0`). Reduced models implement the trait in
//! `asero-reduce` (`ReducedFamily`).
//!
//! Each family has its own error type ([`SystemFamily::Error`]): [`StateSpaceError`] for
//! the [`Assembler`], the open family's for a [`ClosedLoop`], `ReduceError` for a reduced
//! model. Errors are carried as they are, not turned into text.

use crate::assemble::Assembler;
use crate::error::StateSpaceError;
use crate::flight::FlightCondition;
use crate::system::StateSpace;
use faer::Mat;

/// A family of systems over flight conditions: the full open loop ([`Assembler`],
/// Eqs. 4–14), a closed loop ([`ClosedLoop`], Eq. 25), or a reduced model (from
/// `asero-reduce`, Eqs. 15–18).
pub trait SystemFamily {
    /// What can go wrong producing a system of this family. It can hold the state-space
    /// layer's errors (every family is built on it, and [`ClosedLoop`] adds its own).
    type Error: std::error::Error + From<StateSpaceError> + Send + Sync + 'static;
    /// The system at one flight condition.
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, Self::Error>;
    /// The reference semichord `b` (for `k = ω b / V`).
    fn semichord(&self) -> f64;
    /// The largest reduced frequency the aerodynamic data cover.
    fn k_max(&self) -> f64;
    /// The system with its feedback gains scaled by `fraction ∈ [0, 1]`: branches are
    /// labelled on the open loop at `q = 0` and followed as the gains grow to their value.
    /// Families without feedback return [`SystemFamily::system`].
    fn system_with_gain_fraction(&self, flight: FlightCondition, fraction: f64) -> Result<StateSpace, Self::Error> {
        let _ = fraction;
        self.system(flight)
    }
    /// Whether [`SystemFamily::system_with_gain_fraction`] depends on its fraction.
    fn has_feedback(&self) -> bool {
        false
    }
}

/// The full open loop: [`Assembler::assemble`] at each flight condition (Eqs. 4–14).
impl SystemFamily for Assembler {
    type Error = StateSpaceError;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, StateSpaceError> {
        self.assemble(flight)
    }
    fn semichord(&self) -> f64 {
        Assembler::semichord(self)
    }
    fn k_max(&self) -> f64 {
        Assembler::k_max(self)
    }
}

impl<F: SystemFamily + ?Sized> SystemFamily for &F {
    type Error = F::Error;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, F::Error> {
        (**self).system(flight)
    }
    fn semichord(&self) -> f64 {
        (**self).semichord()
    }
    fn k_max(&self) -> f64 {
        (**self).k_max()
    }
    fn system_with_gain_fraction(&self, flight: FlightCondition, fraction: f64) -> Result<StateSpace, F::Error> {
        (**self).system_with_gain_fraction(flight, fraction)
    }
    fn has_feedback(&self) -> bool {
        (**self).has_feedback()
    }
}

/// The closed loop `u = G_c y` of another family (Eq. 14, or Eq. 25 with feedthrough),
/// owning it or borrowing it (`open: &assembler`).
///
/// Its error type is the open family's: closing the loop can fail with a
/// [`StateSpaceError`] (gains of the wrong size, a singular `I − D G_c`), which every
/// family's error can hold ([`SystemFamily::Error`]).
pub struct ClosedLoop<F: SystemFamily> {
    /// The open-loop family.
    pub open: F,
    /// `G_c`, `n_u × n_y`.
    pub gains: Mat<f64>,
}

impl<F: SystemFamily> SystemFamily for ClosedLoop<F> {
    type Error = F::Error;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, F::Error> {
        Ok(self.open.system(flight)?.closed_loop(&self.gains)?)
    }
    fn semichord(&self) -> f64 {
        self.open.semichord()
    }
    fn k_max(&self) -> f64 {
        self.open.k_max()
    }
    fn system_with_gain_fraction(&self, flight: FlightCondition, fraction: f64) -> Result<StateSpace, F::Error> {
        Ok(self
            .open
            .system_with_gain_fraction(flight, fraction)?
            .closed_loop(&(&self.gains * faer::Scale(fraction)))?)
    }
    fn has_feedback(&self) -> bool {
        true
    }
}
