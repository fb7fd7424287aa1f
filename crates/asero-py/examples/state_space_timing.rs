//! The library side of the binding-overhead figure of docs/python.md: the time of the
//! calls `asero.Fit.state_space` makes (`Assembler::new`, `assemble_with`) for the default
//! model (the fighter wing, its default fit) at one flight condition, without Python.
//! `crates/asero-py/tests/overhead.py` times the Python call on the same model; the
//! difference is the binding's overhead. Run in the same profile as the module:
//! `cargo run -p asero-py --example state_space_timing [--release]`.

use asero_statespace::{Assembler, FlightCondition, GustInput};
use std::time::Instant;

fn main() {
    let model = asero_wing::Samples::fighter_wing();
    let fit = asero_rfa::fit_model(&model, &asero_rfa::FitSettings::default()).expect("the default fit");
    let flight = FlightCondition::from_density(1.225, 200.0).expect("a flight condition");
    let once = || {
        let asm = Assembler::new(&model, &fit.approximation).expect("assembler");
        asm.assemble_with(flight, &GustInput::Filters).expect("system")
    };
    let n_states = once().n_states();
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let reps = 200;
        let t = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(once());
        }
        best = best.min(t.elapsed().as_secs_f64() / f64::from(reps));
    }
    println!(
        "library Assembler::new + assemble_with, fighter wing ({n_states} states): {:.1} us per call (best of 7 x 200)",
        best * 1e6
    );
}
