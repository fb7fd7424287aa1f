//! Issue #7: the closed-loop roots of residualized models (reduce, then close the loop by
//! Eq. 25) converge to the full closed-loop roots as fewer modes are eliminated. On the
//! fighter wing (fixtures/fighter-wing.ron: 11 modes, four surfaces with actuators, a
//! roll-rate sensor) with its default gains, below flutter.

mod common;

use asero_flutter::eigen::{Vectors, system_roots};
use asero_model::Model;
use asero_reduce::{Method, Selection, reduce_modes};
use asero_statespace::{FlightCondition, StateSpace};
use faer::c64;

/// The default gains of the fighter wing (`asero_wing::Samples::fighter_wing_gains()`,
/// restated: asero-reduce's tests may not depend on asero-wing).
const GAINS: [f64; 4] = [0.0, -0.005, 0.005, 0.0025];

fn roots(sys: &StateSpace) -> Vec<c64> {
    system_roots(&sys.Z, &sys.A, Vectors::None).expect("finite system").values
}

/// The worst relative distance from each reference root to the nearest root of `sys`.
fn worst_error(reference: &[c64], sys: &StateSpace) -> f64 {
    let r = roots(sys);
    reference
        .iter()
        .map(|s| r.iter().map(|x| (x - s).norm()).fold(f64::INFINITY, f64::min) / s.norm())
        .fold(0.0, f64::max)
}

#[test]
fn residualized_closed_loop_roots_converge_as_fewer_modes_are_eliminated() {
    let model = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).expect("the fixture parses");
    let asm = common::assembler(&model);
    // Sea level, 250 m/s: 80 % of the open-loop flutter speed (306 m/s) and of the
    // closed-loop one (285 m/s, docs/planform-format.md), so every root is stable.
    let full = asm.assemble(FlightCondition::from_density(1.225, 250.0).unwrap()).unwrap();
    let gains = full.gains_from_list(&GAINS).unwrap();
    let closed = full.closed_loop(&gains).unwrap();
    // The reference: the full closed-loop roots of the lowest elastic modes, the ones
    // retained in every reduced model (up to 5 of the 10 elastic modes eliminated; the
    // sixth-highest, elastic_5, is at 167 rad/s, the actuators' complex poles near
    // 180 rad/s): complex roots below 140 rad/s.
    let reference: Vec<c64> = roots(&closed).into_iter().filter(|l| l.im > 1.0 && l.im < 140.0).collect();
    assert!(reference.len() >= 3, "{reference:?}");
    let mut by_method = Vec::new();
    for method in [Method::StaticResidualization, Method::DynamicResidualization] {
        let mut errors = Vec::new();
        for eliminated in (0..=5).rev() {
            let ix = Selection::Highest(eliminated).resolve(&full).unwrap();
            let reduced = reduce_modes(&full, &ix, method).unwrap();
            // Eq. (25): the reduced model's feedthrough D̃ enters the closed loop.
            let reduced_closed = reduced.closed_loop(&gains).unwrap();
            errors.push((eliminated, worst_error(&reference, &reduced_closed)));
        }
        eprintln!("{method:?}: worst relative root error by modes eliminated {errors:?}");
        // Nothing eliminated is the full model (theory.md identity 3): round-off of the
        // eigensolver only.
        let exact = errors.last().unwrap().1;
        assert!(exact <= 1e-10, "{method:?}: {exact:e} with nothing eliminated");
        // Convergence: each step towards the full model (one mode fewer eliminated) brings
        // the roots closer, and the error with one mode eliminated is well below that
        // with five. A slack of 5 % on each step allows the error of one root to trade
        // places with another's; the test fails on any real growth.
        for w in errors.windows(2) {
            assert!(w[1].1 <= 1.05 * w[0].1, "{method:?}: the error grows from {:?} to {:?}", w[0], w[1]);
        }
        assert!(errors[4].1 < 0.5 * errors[0].1, "{method:?}: {errors:?}");
        by_method.push(errors);
    }
    // The paper's ordering, closed loop: dynamic residualization's roots are closer than
    // static's at every count eliminated (measured here by a factor of 2.5 to 4).
    for (s, d) in by_method[0].iter().zip(&by_method[1]).filter(|(s, _)| s.0 > 0) {
        assert!(d.1 < s.1, "{} eliminated: dynamic {:e} vs static {:e}", s.0, d.1, s.1);
    }
}
