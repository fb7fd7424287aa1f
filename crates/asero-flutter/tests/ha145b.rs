//! MSC Nastran's aeroelastic example HA145B (the BAH jet transport wing, real
//! doublet-lattice data, `fixtures/op4/ha145b.op4` imported to `fixtures/ha145b.ron`):
//! the state-space flutter speed with a minimum-state fit agrees with the p-k method on
//! the tabulated matrices within the fit's error.

use asero_flutter::pk::{PkSettings, pk_flutter};
use asero_flutter::{LocusSettings, Sweep, flutter_search};
use asero_rfa::{FitSettings, Roots, fit_model};
use asero_statespace::Assembler;

const RHO: f64 = 1.1468e-7; // sea level, lbf s² / in⁴ (the deck's reference density)

#[test]
fn state_space_and_pk_flutter_of_ha145b_agree_within_the_fit_error() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let sweep = Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let p = &pk.flutter[0];
    for lags in [4, 6] {
        let fit = fit_model(&model, &FitSettings { roots: Roots::Default { lags }, ..FitSettings::default() }).unwrap();
        let e = fit.report.errors.normalized_error;
        let asm = Assembler::new(&model, &fit.approximation).unwrap();
        let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
        let s = &ss.flutter[0];
        eprintln!(
            "HA145B, {lags} lags (fit error {e:.3e}): state space V_f = {:.1} in/s, omega = {:.3}; p-k V_f = {:.1}, omega = {:.3}",
            s.velocity, s.omega, p.velocity, p.omega
        );
        assert_eq!(s.branch, p.branch, "the same mode flutters");
        // The flutter speed moves by about the fit's normalized error times the
        // sensitivity of the flutter determinant to Q (order a few here, with seven
        // tabulated k from 1e-6 to 1 and a cubic spline between them on the p-k side):
        // 10 e bounds it.
        let tol = 10.0 * e;
        assert!(
            (s.velocity / p.velocity - 1.0).abs() < tol,
            "{lags} lags: V_f {} vs {} (tolerance {tol:.3})",
            s.velocity,
            p.velocity
        );
        assert!((s.omega / p.omega - 1.0).abs() < tol, "{lags} lags: omega_f {} vs {}", s.omega, p.omega);
    }
}
