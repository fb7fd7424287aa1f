//! A reduced model over flight conditions: assemble the full system, reduce it. It is a
//! [`SystemFamily`] (the trait of `asero-statespace`), so flutter searches take it as it is.

use crate::error::ReduceError;
use crate::reduce::{Method, ReductionSpec, Selection, reduce_modes};
use asero_statespace::{Assembler, FlightCondition, StateSpace, SystemFamily};

/// The reduced model of an [`Assembler`]'s full model at any flight condition: each call
/// of [`ReducedFamily::system`] assembles the full system (Eqs. 5–12) and reduces it
/// (Eqs. 16–18). The eliminated set is the same at every flight condition: names and
/// indices are what they say, and [`Selection::Highest`] is ranked on the system at
/// `q = 0` (the structural `K_s`, `M_s`). It is a [`SystemFamily`] with [`ReduceError`]
/// as its error: a flutter search or an [`asero_statespace::ClosedLoop`] takes it (or
/// `&ReducedFamily`) directly.
#[derive(Clone, Debug)]
pub struct ReducedFamily {
    /// The full model's assembler.
    pub assembler: Assembler,
    /// What to eliminate and how.
    pub spec: ReductionSpec,
}

impl ReducedFamily {
    /// Checks the spec on the system at `q = 0` (unknown names or indices, all modes
    /// eliminated, and for residualization rigid-body modes: singular structural `K_s,ee`)
    /// and returns the family.
    pub fn new(assembler: Assembler, spec: ReductionSpec) -> Result<ReducedFamily, ReduceError> {
        let family = ReducedFamily { assembler, spec };
        let at_rest = family.assembler.assemble(FlightCondition::new(0.0, 1.0)?)?;
        let ix = family.spec.eliminate.resolve(&at_rest)?;
        if family.spec.method.residualizes() {
            // Residualizing at q = 0 fails exactly when a structural K_s,ee is singular.
            reduce_modes(&at_rest, &ix, family.spec.method)?;
        }
        Ok(family)
    }

    /// The model indices of the eliminated modes (ascending).
    pub fn eliminated(&self, velocity: f64) -> Result<Vec<usize>, ReduceError> {
        let at_rest = self.assembler.assemble(FlightCondition::new(0.0, velocity)?)?;
        self.spec.eliminate.resolve(&at_rest)
    }

    /// The reduced system at `flight`.
    pub fn system(&self, flight: FlightCondition) -> Result<StateSpace, ReduceError> {
        let full = self.assembler.assemble(flight)?;
        let ix = match &self.spec.eliminate {
            Selection::Highest(_) => self.eliminated(flight.velocity)?,
            other => other.resolve(&full)?,
        };
        reduce_modes(&full, &ix, self.spec.method)
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.spec.method
    }

    /// The reference semichord `b` (for `k = ω b / V`).
    pub fn semichord(&self) -> f64 {
        self.assembler.semichord()
    }

    /// The largest tabulated reduced frequency of the fit.
    pub fn k_max(&self) -> f64 {
        self.assembler.k_max()
    }
}

/// The reduced model as a family of systems: [`ReducedFamily::system`] (Eqs. 16–18 on the
/// full system of Eqs. 5–12) at each flight condition.
impl SystemFamily for ReducedFamily {
    type Error = ReduceError;
    fn system(&self, flight: FlightCondition) -> Result<StateSpace, ReduceError> {
        ReducedFamily::system(self, flight)
    }
    fn semichord(&self) -> f64 {
        ReducedFamily::semichord(self)
    }
    fn k_max(&self) -> f64 {
        ReducedFamily::k_max(self)
    }
}
