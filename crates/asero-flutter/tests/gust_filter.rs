//! A gust filter is decoupled from flutter: its states are driven by the white noise `w`
//! alone and only drive the structure, so the state matrix is block triangular and its
//! roots are those without the filter plus the filter's poles. Checked on the default
//! model (fixtures/fighter-wing.ron), whose gust has a Dryden filter (σ = 1 m/s,
//! L = 533.4 m): the filter adds a double real pole at −V/L and moves no flutter point.

use asero_flutter::eigen::{Vectors, system_roots};
use asero_flutter::*;
use asero_model::{GustFilter, Model};
use asero_rfa::{FitSettings, RootOptimization, Roots, fit_model};
use asero_statespace::{Assembler, FlightCondition, StateSpace};
use faer::c64;

/// The default gains of the fighter wing (`asero_wing::Samples::fighter_wing_gains()`,
/// restated: asero-flutter's tests may not depend on asero-wing).
const GAINS: [f64; 4] = [0.0, -0.005, 0.005, 0.0025];

fn roots(sys: &StateSpace) -> Vec<c64> {
    system_roots(&sys.Z, &sys.A, Vectors::None).expect("finite system").values
}

#[test]
fn the_default_models_gust_filter_adds_its_poles_and_moves_no_flutter_point() {
    let with = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).expect("the fixture parses");
    let Some(GustFilter::Dryden { sigma, scale_length }) = with.gusts[0].filter else {
        panic!("the default model's gust has a Dryden filter: {:?}", with.gusts[0].filter)
    };
    assert_eq!((sigma, scale_length), (1.0, 533.4));
    let mut without = with.clone();
    without.gusts[0].filter = None;
    // One fit for both (the filter is not part of Q); 4 lags at ZAERO's roots keep the
    // test fast, and the claim holds for any fit.
    let settings = FitSettings {
        roots: Roots::Default { lags: 4 },
        root_optimization: RootOptimization::Off,
        ..FitSettings::default()
    };
    let fit = fit_model(&with, &settings).expect("the fixture fits");
    let asm_with = Assembler::new(&with, &fit.approximation).unwrap();
    let asm_without = Assembler::new(&without, &fit.approximation).unwrap();

    // Roots at 250 m/s, sea level: those without the filter, plus −V/L twice.
    let v = 250.0;
    let flight = FlightCondition::from_density(1.225, v).unwrap();
    let (sys_with, sys_without) = (asm_with.assemble(flight).unwrap(), asm_without.assemble(flight).unwrap());
    assert_eq!(sys_with.n_states(), sys_without.n_states() + 2);
    assert_eq!(sys_with.gust_inputs, vec!["gust".to_string()]);
    assert!(sys_without.gust_inputs.is_empty());
    let mut left = roots(&sys_with);
    let scale = left.iter().map(|l| l.norm()).fold(1.0, f64::max);
    for r in roots(&sys_without) {
        let (i, d) =
            left.iter().enumerate().map(|(i, l)| (i, (l - r).norm())).min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
        // Round-off of the eigensolver on a matrix of norm `scale`.
        assert!(d <= 1e-10 * scale, "root {r} of the model without the filter: nearest {} at {d:e}", left[i]);
        left.swap_remove(i);
    }
    assert_eq!(left.len(), 2, "{left:?}");
    // A double pole (a 2×2 Jordan block in the phase-variable form) is computed to about
    // √ε of its size: 1e-6 relative allows that with a margin of 100.
    let pole = -v / scale_length;
    for l in &left {
        assert!((l - c64::new(pole, 0.0)).norm() <= 1e-6 * pole.abs(), "filter root {l} vs −V/L = {pole}");
    }

    // The flutter points, open and closed loop, agree to round-off (the refinement's
    // 1e-13 and the eigensolver's; measured 1e-11 in `cargo xtask validate`).
    let sweep = Sweep::Velocity { density: 1.225, v_min: 22.5, v_max: 450.0 };
    let ls = LocusSettings::default();
    let gains = sys_with.gains_from_list(&GAINS).unwrap();
    let open = (flutter_search(&asm_with, sweep, &ls).unwrap(), flutter_search(&asm_without, sweep, &ls).unwrap());
    let closed = (
        flutter_search(&ClosedLoop { open: &asm_with, gains: gains.clone() }, sweep, &ls).unwrap(),
        flutter_search(&ClosedLoop { open: &asm_without, gains }, sweep, &ls).unwrap(),
    );
    for (what, (a, b)) in [("open loop", open), ("closed loop", closed)] {
        assert!(!b.flutter.is_empty(), "{what}: the fighter wing flutters below 450 m/s");
        assert_eq!(a.flutter.len(), b.flutter.len(), "{what}: {:#?} vs {:#?}", a.flutter, b.flutter);
        for (x, y) in a.flutter.iter().zip(&b.flutter) {
            assert_eq!(x.branch, y.branch, "{what}");
            for (name, p, q) in [("q", x.q, y.q), ("omega", x.omega, y.omega), ("velocity", x.velocity, y.velocity)] {
                assert!(
                    (p - q).abs() <= 1e-9 * q.abs(),
                    "{what} {}: {name} {p} with the filter, {q} without",
                    x.branch
                );
            }
        }
        assert_eq!(a.divergence.len(), b.divergence.len(), "{what}");
        // The filter's branches are the two extra ones, stable throughout.
        let gust: Vec<_> = a.locus.branches.iter().filter(|br| br.origin == Origin::Gust("gust".into())).collect();
        assert_eq!(gust.len(), 2, "{what}");
        assert_eq!(a.locus.branches.len(), b.locus.branches.len() + 2, "{what}");
        assert!(gust.iter().all(|br| br.roots.iter().all(|l| l.re < 0.0)), "{what}");
    }
}
