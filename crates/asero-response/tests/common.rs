//! Sample systems of the response tests.
#![allow(dead_code)]

use asero_model::{GustFilter, Model};
use asero_statespace::{Assembler, FlightCondition};

/// The model's own default fit (minimum state, four lags), assembled.
pub fn assembler(model: &Model) -> Assembler {
    let fit = asero_rfa::fit_model(model, &asero_rfa::FitSettings::default()).expect("sample models fit");
    Assembler::new(model, &fit.approximation).expect("a model's own fit matches it")
}

/// The Edwards section with flap, actuator, Dryden gust and a pitch-rate and an
/// acceleration sensor (fixtures/typical-section-ase.ron), at 60 m/s.
pub fn section() -> (Assembler, FlightCondition) {
    (assembler(&asero_aero::Samples::typical_section_ase()), FlightCondition::from_density(1.225, 60.0).unwrap())
}

/// The fighter wing (the default model, with its Dryden gust σ = 1 m/s, L = 533.4 m), at
/// sea level and 200 m/s (below its 302 m/s flutter speed).
pub fn fighter() -> (Assembler, FlightCondition) {
    let m = asero_wing::Samples::fighter_wing();
    assert_eq!(m.gusts[0].filter, Some(GustFilter::Dryden { sigma: 1.0, scale_length: 533.4 }));
    (assembler(&m), FlightCondition::from_density(1.225, 200.0).unwrap())
}
