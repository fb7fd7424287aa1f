//! Flutter of reduced HA145B models against the full model (Karpel's Table 1 kind of
//! comparison): the flutter speed error of truncation, static and dynamic residualization
//! as more high-frequency modes are eliminated. Printed with `--nocapture`.
#![allow(non_snake_case)]

mod common;

use asero_flutter::{LocusSettings, Sweep, SystemFamily, flutter_search};
use asero_reduce::{Method, ReducedFamily, ReductionSpec, Selection};

fn first_onset(f: &impl SystemFamily, sweep: Sweep) -> Option<(f64, f64)> {
    let r = flutter_search(f, sweep, &LocusSettings::default()).unwrap();
    r.flutter.iter().find(|p| p.direction == asero_flutter::Direction::Destabilizing).map(|p| (p.velocity, p.omega))
}

#[test]
fn ha145b_reduced_flutter_speeds() {
    let asm = common::assembler(&common::ha145b());
    let sweep = Sweep::Velocity { density: 1.1468e-7, v_min: 1000.0, v_max: 20000.0 };
    let (vf, wf) = first_onset(&asm, sweep).expect("HA145B flutters in the range");
    println!("full: V_f = {vf:.3}, omega_f = {wf:.4}");
    let mut errors = Vec::new();
    for n in [2usize, 4, 6] {
        let mut row = Vec::new();
        for m in [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization] {
            let fam =
                ReducedFamily::new(asm.clone(), ReductionSpec { method: m, eliminate: Selection::Highest(n) }).unwrap();
            let got = first_onset(&fam, sweep);
            let err = got.map(|(v, _)| (v - vf).abs() / vf);
            println!("eliminate {n} highest, {m:?}: {got:?}, relative V_f error {err:?}");
            row.push(err.unwrap_or(f64::INFINITY));
        }
        errors.push((n, row));
    }
    // Dynamic residualization is below both static residualization and truncation for
    // every n (measured: 8e-6, 9e-5, 1.3e-3 vs. >= 2.6e-3). Static is below truncation
    // when 2 or 6 modes are eliminated but NOT when 4 are (measured 0.42 % vs 0.32 %:
    // truncation's error changes sign with n and happens to be small there), so that
    // ordering is asserted for n = 2 and 6 only. No tolerance is needed: the gaps are
    // orders of magnitude above the search's refinement (1e-10 relative).
    for (n, row) in &errors {
        assert!(
            row[2] < row[1] && row[2] < row[0],
            "eliminating {n}: dynamic {} vs static {}, truncation {}",
            row[2],
            row[1],
            row[0]
        );
        if *n != 4 {
            assert!(row[1] < row[0], "eliminating {n}: static {} vs truncation {}", row[1], row[0]);
        }
    }
    // Once six of ten modes are gone, dynamic residualization stays within 0.5 % while
    // truncation is off by more than 5 %.
    let six = &errors.iter().find(|(n, _)| *n == 6).unwrap().1;
    assert!(six[2] < 0.005 && six[0] > 0.05, "{six:?}");
}
