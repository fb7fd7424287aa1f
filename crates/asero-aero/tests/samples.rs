//! The sample models: they build, validate and carry what their documentation promises.

use asero_aero::{Samples, section_q};
use asero_model::{Actuator, GustFilter, SensorKind};
use num_complex::Complex64;

/// `fixtures/reference/hodges_pierce_flutter.py`: k-method flutter point of the Hodges &
/// Pierce section from the classical dimensional load expressions and SciPy's Theodorsen
/// function (code independent of this crate's).
const HP_FLUTTER: &str = include_str!("../../../fixtures/reference/hodges_pierce_flutter.csv");

#[test]
fn every_name_builds_its_sample() {
    assert_eq!(Samples::NAMES.len(), 4);
    for name in Samples::NAMES {
        let model = Samples::by_name(name).unwrap_or_else(|| panic!("{name}"));
        model.validate().unwrap();
        assert_eq!(model.aero.tables[0].k, 0.0, "{name}: steady table first");
        assert!(model.k_max() <= 1.0 + 1e-15);
    }
    assert_eq!(Samples::by_name("typical-section-2dof"), Some(Samples::typical_section_2dof()));
    assert_eq!(Samples::by_name("typical-section-3dof"), Some(Samples::typical_section_3dof()));
    assert_eq!(Samples::by_name("typical-section-ase"), Some(Samples::typical_section_ase()));
    assert_eq!(Samples::by_name("goland"), Some(Samples::goland_wing()));
    assert_eq!(Samples::by_name("no such sample"), None);
}

#[test]
fn samples_have_the_documented_contents() {
    let two = Samples::typical_section_2dof();
    assert_eq!(two.modes, ["h", "alpha"]);
    assert_eq!((two.n_controls(), two.n_gusts()), (0, 1));

    let three = Samples::typical_section_3dof();
    assert_eq!(three.modes, ["h", "alpha", "beta"]);
    assert_eq!(three.n_gusts(), 1);
    let ks = three.k_values();
    assert_eq!(ks.len(), 12);
    assert_eq!((ks[0], ks[11]), (0.0, 1.0));

    let ase = Samples::typical_section_ase();
    assert_eq!(ase.modes, ["h", "alpha"]);
    assert_eq!(ase.n_controls(), 1);
    assert_eq!(ase.n_columns(), 4);
    let Some(Actuator::ThirdOrder { a0, a1, a2 }) = ase.controls[0].actuator else { panic!("actuator") };
    // The documented roots: (s + 100)(s² + 140 s + 100²).
    assert_eq!((a0, a1, a2), (100.0 * 100.0 * 100.0, 100.0 * 100.0 + 140.0 * 100.0, 100.0 + 140.0));
    assert!(matches!(ase.gusts[0].filter, Some(GustFilter::Dryden { .. })));
    assert_eq!(ase.sensors.len(), 2);
    assert_eq!(ase.sensors[0].kind, SensorKind::AngularVelocity);
    assert_eq!(ase.sensors[0].modal, [0.0, 1.0]);
    assert_eq!(ase.sensors[1].kind, SensorKind::Acceleration);
    assert!(ase.controls[0].mass_coupling.as_ref().unwrap().iter().all(|x| *x != 0.0));

    let goland = Samples::goland_wing();
    assert_eq!(goland.n_modes(), 6);
    assert_eq!(goland.n_gusts(), 1);
    assert_eq!(goland.semichord, 3.0);
    let w = asero_model::natural_frequencies(&goland);
    assert!(w.windows(2).all(|p| p[0].unwrap() <= p[1].unwrap()));
}

#[test]
fn two_dof_sample_flutters_at_the_reference_point() {
    // k-method on the sample's M, K with Q(ik) from section_q (the flutter k lies between
    // tabulated values): find g(k) = 0 by bisection and compare U_F, ω_F, k_F with the
    // independent SciPy computation. Tolerance 1e-9: bisection to 1e-14 in k and the 1e-12
    // agreement of the two Theodorsen functions, amplified by the slope dg/dk.
    let settings = Samples::typical_section_2dof_settings();
    let model = Samples::typical_section_2dof();
    let b = model.semichord;
    let rho = settings.reference_density;
    let vg = |k: f64| -> (f64, f64) {
        let q = section_q(k, settings.a, b, 1.0);
        let f = rho * b * b / (2.0 * k * k);
        let kinv = {
            let s = &model.stiffness;
            let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
            [[s[1][1] / det, -s[0][1] / det], [-s[1][0] / det, s[0][0] / det]]
        };
        let a = faer::Mat::<Complex64>::from_fn(2, 2, |i, j| {
            (0..2).map(|l| kinv[i][l] * (model.mass[l][j] + f * q[l][j])).sum::<Complex64>()
        });
        a.eigenvalues()
            .unwrap()
            .iter()
            .map(|l| (l.im / l.re, 1.0 / l.re.sqrt()))
            .fold((f64::NEG_INFINITY, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc })
    };
    // g > 0 at the lower k (higher speed), g < 0 at the higher k.
    let (mut lo, mut hi) = (0.25, 0.35);
    assert!(vg(lo).0 > 0.0 && vg(hi).0 < 0.0);
    while hi - lo > 1e-14 {
        let mid = 0.5 * (lo + hi);
        if vg(mid).0 > 0.0 { lo = mid } else { hi = mid }
    }
    let k_f = 0.5 * (lo + hi);
    let (_, w_f) = vg(k_f);
    let u_f = w_f * b / k_f / (b * settings.omega_alpha);
    let line = HP_FLUTTER.lines().last().unwrap();
    let r: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
    assert!((u_f - r[0]).abs() < 1e-9, "U_F {u_f} vs {}", r[0]);
    assert!((w_f / settings.omega_alpha - r[1]).abs() < 1e-9);
    assert!((k_f - r[2]).abs() < 1e-9);
}
