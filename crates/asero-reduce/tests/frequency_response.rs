//! Over the frequency range of interest, the reduced models' frequency-response error
//! against the full model. On the fighter wing's roll-rate response the paper's ordering
//! holds (truncation 7.2e-3 > static 2.0e-3 > dynamic 4.0e-4); on the 3-DOF section's gust
//! response both residualizations beat truncation but dynamic does not beat static (see
//! that test).

use asero_aero::Samples;
use asero_model::GustFilter;
use asero_reduce::{Method, ReductionSpec, Selection, reduce};
use asero_rfa::{FitSettings, Roots, fit_model};
use asero_statespace::{Assembler, FlightCondition, Input, Output};
use faer::c64;

#[test]
fn gust_response_errors_of_residualized_models_are_below_truncation() {
    // The 3-DOF section (h, α, β) with a Dryden gust; eliminate the flap mode β (300 rad/s),
    // at 80% of the flutter speed.
    let mut model = Samples::typical_section_3dof();
    model.gusts[0].filter = Some(GustFilter::Dryden { sigma: 1.0, scale_length: 300.0 });
    // Special constraints for the eliminated mode (the seed's Table 2: they zero the
    // partitions dynamic residualization neglects, Eqs. 26–28).
    let constraints = asero_rfa::ConstraintSet::Special { eliminated: vec![2] };
    let fit =
        fit_model(&model, &FitSettings { roots: Roots::Default { lags: 4 }, constraints, ..FitSettings::default() })
            .unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let v = 240.0;
    let full = asm.assemble(FlightCondition::from_density(1.225, v).unwrap()).unwrap();
    let omega_max = model.k_max() * v / model.semichord;
    let mut errors = Vec::new();
    for method in [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization] {
        let red = reduce(&full, &ReductionSpec { method, eliminate: Selection::Highest(1) }).unwrap();
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for i in 1..=200 {
            let s = c64::new(0.0, omega_max * i as f64 / 200.0);
            let hf = full.frequency_response(s, Input::Gust, Output::Modes).unwrap();
            let hr = red.frequency_response(s, Input::Gust, Output::Modes).unwrap();
            // The retained modes h and α are the first two rows of the full response.
            for r in 0..2 {
                worst = worst.max((hf[(r, 0)] - hr[(r, 0)]).norm());
                scale = scale.max(hf[(r, 0)].norm());
            }
        }
        errors.push(worst / scale);
    }
    eprintln!(
        "relative gust-response errors: truncation {:.3e}, static {:.3e}, dynamic {:.3e}",
        errors[0], errors[1], errors[2]
    );
    // Both residualizations beat truncation. Dynamic does NOT beat static here (measured
    // 1.25e-2 against 1.14e-2 with special constraints, 1.39e-2 against 1.27e-2 with
    // regular ones): on this strongly coupled flap mode the paper's ordering does not
    // hold for the gust response, while on HA145B's flutter speed it does
    // (tests/flutter_ha145b.rs). Reported, not hidden; worth a closer look.
    assert!(errors[1] < errors[0] && errors[2] < errors[0], "{errors:?}");
}

#[test]
fn roll_rate_response_errors_order_as_the_paper_says_on_the_fighter_wing() {
    // The fighter wing (fixtures/fighter-wing.ron: roll + 10 elastic modes, four surfaces,
    // a roll-rate sensor), at 250 m/s sea level (80 % of its flutter speed), the 5 highest
    // elastic modes eliminated: the response of the roll rate to each surface command over
    // the frequency range of interest (up to k_max V / b).
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron"))
        .expect("the fixture parses");
    let fit = fit_model(&model, &FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let v = 250.0;
    let full = asm.assemble(FlightCondition::from_density(1.225, v).unwrap()).unwrap();
    let omega_max = model.k_max() * v / model.semichord;
    let mut errors = Vec::new();
    for method in [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization] {
        let red = reduce(&full, &ReductionSpec { method, eliminate: Selection::Highest(5) }).unwrap();
        let (mut worst, mut scale): (f64, f64) = (0.0, 0.0);
        for i in 1..=200 {
            let s = c64::new(0.0, omega_max * i as f64 / 200.0);
            let hf = full.frequency_response(s, Input::Control, Output::Sensors).unwrap();
            let hr = red.frequency_response(s, Input::Control, Output::Sensors).unwrap();
            for c in 0..hf.ncols() {
                worst = worst.max((hf[(0, c)] - hr[(0, c)]).norm());
                scale = scale.max(hf[(0, c)].norm());
            }
        }
        errors.push(worst / scale);
    }
    eprintln!(
        "relative roll-rate response errors: truncation {:.3e}, static {:.3e}, dynamic {:.3e}",
        errors[0], errors[1], errors[2]
    );
    // The paper's ordering holds here: truncation > static > dynamic.
    assert!(errors[2] < errors[1] && errors[1] < errors[0], "{errors:?}");
}
