//! The typical section's `Q(ik)`, mass and stiffness: an independent vortex-lattice
//! reference, identities that hold exactly, published quasi-steady values, and the
//! validation of the settings.

use asero_aero::{
    AeroError, Flap, GustColumn, SectionSensor, TFunctions, TypicalSection, gust_hinge_coefficient, section_q,
    theodorsen,
};
use asero_model::{Actuator, FieldError, GustFilter, ModelError, SensorKind};
use num_complex::Complex64;
use std::f64::consts::PI;

/// `fixtures/reference/flap_vlm.py`: a frequency-domain lumped-vortex lattice with a
/// harmonic wake (not Theodorsen's theory), Richardson-extrapolated from 1000 and 2000
/// panels, with an error estimate per entry. `b = 1`.
const VLM: &str = include_str!("../../../fixtures/reference/flap_vlm.csv");

fn max_abs(q: &[[Complex64; 4]; 3]) -> f64 {
    q.iter().flatten().map(|z| z.norm()).fold(0.0, f64::max)
}

#[test]
fn q_matches_the_vortex_lattice_reference() {
    let mut count = 0;
    let mut worst = 0.0f64;
    for line in VLM.lines().filter(|l| !l.starts_with('#') && !l.starts_with('a')) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let (a, c, k) = (v[0], v[1], v[2]);
        let (row, col) = (v[3] as usize, v[4] as usize);
        let reference = Complex64::new(v[5], v[6]);
        let err = v[7];
        let got = section_q(k, a, 1.0, c)[row][col];
        // Tolerance: twice the script's discretization-error estimate (|R − R'| of two
        // Richardson extrapolations, which bounds the error of the finer one), plus 1e-6
        // for the entries whose estimate happens to vanish.
        let tol = 2.0 * err + 1e-6;
        worst = worst.max((got - reference).norm() / tol);
        assert!(
            (got - reference).norm() <= tol,
            "a {a} c {c} k {k} Q[{row}][{col}]: {got} vs vortex lattice {reference} (tol {tol:.1e})"
        );
        count += 1;
    }
    assert_eq!(count, 3 * 5 * 12, "every case of the fixture was read");
    assert!(worst <= 1.0);
}

#[test]
fn two_dof_block_matches_the_classical_dimensional_form() {
    // Theodorsen's lift (up) and moment about the elastic axis (nose up) in the form of
    // Bisplinghoff, Ashley & Halfman (1955) and Hodges & Pierce (2011, ch. 5):
    //   L = πρb²(ḧ + Vα̇ − baα̈) + 2πρVbC(ḣ + Vα + b(½ − a)α̇)
    //   M = πρb²(baḧ − Vb(½ − a)α̇ − b²(⅛ + a²)α̈) + 2πρVb²(a + ½)C(ḣ + Vα + b(½ − a)α̇)
    // evaluated dimensionally for harmonic motion at arbitrary ρ, V, b; force in +h = −L.
    let (rho, speed, b) = (1.3, 7.0, 0.8);
    let q = 0.5 * rho * speed * speed;
    for a in [-0.5, -0.2, 0.3] {
        for k in [0.0, 0.05, 0.3, 1.0, 3.0] {
            let w = k * speed / b;
            let iw = Complex64::new(0.0, w);
            let c = theodorsen(k);
            // Loads for unit h (column 0) and unit α (column 1).
            let lift = |h: Complex64, al: Complex64| {
                PI * rho * b * b * (iw * iw * h + speed * iw * al - b * a * iw * iw * al)
                    + 2.0 * PI * rho * speed * b * c * (iw * h + speed * al + b * (0.5 - a) * iw * al)
            };
            let moment = |h: Complex64, al: Complex64| {
                PI * rho
                    * b
                    * b
                    * (b * a * iw * iw * h - speed * b * (0.5 - a) * iw * al - b * b * (0.125 + a * a) * iw * iw * al)
                    + 2.0 * PI * rho * speed * b * b * (a + 0.5) * c * (iw * h + speed * al + b * (0.5 - a) * iw * al)
            };
            let one = Complex64::new(1.0, 0.0);
            let zero = Complex64::new(0.0, 0.0);
            let expected =
                [[-lift(one, zero) / q, -lift(zero, one) / q], [moment(one, zero) / q, moment(zero, one) / q]];
            let got = section_q(k, a, b, 1.0);
            let scale = max_abs(&got);
            for i in 0..2 {
                for j in 0..2 {
                    // Round-off of sums of O(scale) terms.
                    assert!((got[i][j] - expected[i][j]).norm() <= 1e-13 * scale, "a {a} k {k} [{i}][{j}]");
                }
            }
        }
    }
}

#[test]
fn hinge_at_the_leading_edge_is_a_pitch_about_the_leading_edge() {
    // With c = −1 the flap is the whole chord rotating about the leading edge, trailing
    // edge down, i.e. nose up: z = b(x + 1)β = b(x − a)β + (1 + a) b β. So β acts as
    // α = β plus h = (1 + a) b β, and its hinge moment is the moment about the leading
    // edge = moment about the elastic axis + (1 + a) b × force in +h:
    //   Q[i][β] = Q[i][α] + (1+a) b Q[i][h]                (rows h, α)
    //   Q[β][j] = Q[α][j] + (1+a) b Q[h][j]                (columns h, α, gust)
    //   Q[β][β] = Q[α][α] + (1+a) b (Q[α][h] + Q[h][α]) + (1+a)² b² Q[h][h]
    // This exercises every T-function at c = −1 and the gust hinge-moment series.
    let b = 0.7;
    for a in [-0.4, 0.0, 0.3] {
        let d = (1.0 + a) * b;
        for k in [0.0, 0.1, 0.5, 1.3, 4.0] {
            let q = section_q(k, a, b, -1.0);
            // Round-off relative to the largest entry.
            let tol = 1e-13 * max_abs(&q);
            for i in 0..2 {
                assert!((q[i][2] - (q[i][1] + d * q[i][0])).norm() <= tol, "a {a} k {k} row {i}");
            }
            for j in [0, 1, 3] {
                assert!((q[2][j] - (q[1][j] + d * q[0][j])).norm() <= tol, "a {a} k {k} col {j}");
            }
            let bb = q[1][1] + d * (q[1][0] + q[0][1]) + d * d * q[0][0];
            assert!((q[2][2] - bb).norm() <= tol, "a {a} k {k} beta-beta");
        }
    }
}

#[test]
fn steady_values_are_thin_airfoil_theory() {
    let b = 1.5;
    for c in [-0.5, 0.0, 0.6] {
        let a = -0.5; // elastic axis at the quarter chord
        let q = section_q(0.0, a, b, c);
        // Lift slope 2π, acting at the quarter chord; no steady force from plunge.
        assert!(q[0][0].norm() < 1e-14 && q[1][0].norm() < 1e-14 && q[2][0].norm() < 1e-14);
        assert!((q[0][1].re + 2.0 * PI * 2.0 * b).abs() < 1e-12);
        assert!(q[1][1].re.abs() < 1e-12);
        // Glauert (1927), ARC R&M 1095, flat plate with hinged flap, hinge at c
        // (θ_h = arccos(−c) from the leading edge): C_Lβ = 2(π − θ_h + sin θ_h),
        // C_m,c/4 β = −½ (1 − cos θ_h) sin θ_h, coefficients on the chord 2b.
        let theta = (-c).acos();
        let cl_beta = 2.0 * (PI - theta + theta.sin());
        let cm_beta = -0.5 * (1.0 - theta.cos()) * theta.sin();
        assert!((q[0][2].re + 2.0 * b * cl_beta).abs() < 1e-12, "c {c}");
        assert!((q[1][2].re - 4.0 * b * b * cm_beta).abs() < 1e-12, "c {c}");
        // Everything steady is real.
        assert!(q.iter().flatten().all(|z| z.im == 0.0));
        // A steady gust is an angle of attack w_g / V: the gust column equals the pitch
        // column at k = 0 (the hinge row tests the gust hinge-moment series).
        for i in 0..3 {
            assert!((q[i][3] - q[i][1]).norm() < 1e-12 * max_abs(&q), "c {c} row {i}");
        }
    }
}

#[test]
fn small_k_approaches_the_steady_table() {
    let (a, b, c) = (-0.4, 1.0, 0.6);
    let q0 = section_q(0.0, a, b, c);
    let mut previous = f64::INFINITY;
    for k in [1e-3, 1e-5, 1e-7] {
        let q = section_q(k, a, b, c);
        let diff = (0..3)
            .flat_map(|i| (0..4).map(move |j| (i, j)))
            .map(|(i, j)| (q[i][j] - q0[i][j]).norm())
            .fold(0.0, f64::max);
        // C(k) − 1 = O(k ln k) (see the theodorsen tests) and every coefficient of C in Q is
        // below 4π(1 + T10) < 60 here, so |Q(ik) − Q(0)| ≤ 60·2k(1 + |ln k|).
        assert!(diff <= 120.0 * k * (1.0 + k.ln().abs()), "k {k}: {diff}");
        // And it shrinks at least like k ln k between the steps (factor 100 in k).
        assert!(diff < previous / 50.0);
        previous = diff;
    }
}

#[test]
fn gust_column_is_sears_lift_at_the_quarter_chord() {
    // Force in +h = −L = −4π q b S w_g/V; moment about the elastic axis b(½ + a) L.
    let (a, b) = (-0.3, 2.0);
    for k in [0.0, 0.2, 1.0, 5.0] {
        let q = section_q(k, a, b, 1.0);
        let s = asero_aero::sears(k);
        assert!((q[0][3] + 4.0 * PI * b * s).norm() < 1e-13 * q[0][3].norm().max(1.0));
        assert!((q[1][3] - b * (0.5 + a) * (-q[0][3])).norm() < 1e-13 * q[0][3].norm().max(1.0));
        // No flap (c = 1): no hinge moment.
        assert_eq!(q[2][3], Complex64::new(0.0, 0.0));
    }
    // Hermitian symmetry and NaN conventions of the series.
    assert_eq!(gust_hinge_coefficient(-0.7, 0.5), gust_hinge_coefficient(0.7, 0.5).conj());
    assert!(gust_hinge_coefficient(f64::NAN, 0.5).re.is_nan());
    assert!(gust_hinge_coefficient(0.5, 1.5).re.is_nan());
    // Large k stays finite (the Bessel sequence switches from recurrence to jn).
    assert!(gust_hinge_coefficient(250.0, 0.6).norm().is_finite());
}

#[test]
fn t_functions_vanish_for_a_flap_of_zero_chord() {
    let t = TFunctions::new(-0.3, 1.0);
    for v in [t.t1, t.t3, t.t4, t.t5, t.t7, t.t8, t.t9, t.t10, t.t11, t.t12, t.t13] {
        assert!(v.abs() < 1e-15);
    }
}

fn three_dof() -> TypicalSection {
    TypicalSection {
        flap: Flap::Structural { c: 0.6, x_beta: 0.0125, r_beta2: 0.00625, omega_beta: 3.0 },
        gust: GustColumn::Sears { filter: None },
        ..TypicalSection::default()
    }
}

#[test]
fn dropping_the_flap_reproduces_the_two_dof_model_exactly() {
    let with_flap = three_dof().model().unwrap();
    let without = TypicalSection { flap: Flap::None, ..three_dof() }.model().unwrap();
    assert_eq!(with_flap.modes, ["h", "alpha", "beta"]);
    assert_eq!(without.modes, ["h", "alpha"]);
    for i in 0..2 {
        for j in 0..2 {
            assert_eq!(with_flap.mass[i][j], without.mass[i][j]);
            assert_eq!(with_flap.stiffness[i][j], without.stiffness[i][j]);
        }
    }
    for (t3, t2) in with_flap.aero.tables.iter().zip(&without.aero.tables) {
        assert_eq!(t3.k, t2.k);
        for i in 0..2 {
            // Columns h, α and the gust (last) column.
            for (j3, j2) in [(0, 0), (1, 1), (3, 2)] {
                assert_eq!(t3.re[i][j3], t2.re[i][j2]);
                assert_eq!(t3.im[i][j3], t2.im[i][j2]);
            }
        }
    }
}

#[test]
fn divergence_dynamic_pressure_from_the_steady_table() {
    // Static equilibrium K ξ = q Re Q(0) ξ. For plunge–pitch, Re Q(0) has a zero h column,
    // so det(K − q Q0) = K_hh (K_αα − q Q0_αα) and q_D = K_αα / (4π b² (½ + a)): the
    // classical q_D = K_α / (2π · 2b · b(½ + a)) (lift slope 2π on chord 2b, arm b(½ + a)).
    // Here it is found as 1/λ_max of K⁻¹ Re Q(0) (2×2 eigenvalues by the quadratic
    // formula), not by the formula's algebra.
    let section = TypicalSection::default();
    let model = section.model().unwrap();
    let k = &model.stiffness;
    let q0 = &model.aero.tables[0].re;
    let det_k = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    let inv = [[k[1][1] / det_k, -k[0][1] / det_k], [-k[1][0] / det_k, k[0][0] / det_k]];
    let a_mat: Vec<Vec<f64>> =
        (0..2).map(|i| (0..2).map(|j| inv[i][0] * q0[0][j] + inv[i][1] * q0[1][j]).collect()).collect();
    let tr = a_mat[0][0] + a_mat[1][1];
    let det = a_mat[0][0] * a_mat[1][1] - a_mat[0][1] * a_mat[1][0];
    let lambda_max = 0.5 * (tr + (tr * tr - 4.0 * det).sqrt());
    let q_d = 1.0 / lambda_max;
    let b = section.semichord;
    let formula = k[1][1] / (2.0 * PI * 2.0 * b * b * (0.5 + section.a));
    assert!((q_d - formula).abs() < 1e-12 * formula);
    // For the Hodges & Pierce parameters U_D/(b ω_α) = √(μ r² / (1 + 2a)) = √8.
    let u_d = (2.0 * q_d / section.reference_density).sqrt() / (b * section.omega_alpha);
    assert!((u_d - 8f64.sqrt()).abs() < 1e-12);
}

#[test]
fn control_flap_is_a_control_column_with_mass_coupling() {
    let actuator = Actuator::ThirdOrder { a0: 1e6, a1: 2.4e4, a2: 240.0 };
    let section = TypicalSection {
        flap: Flap::Control { c: 0.6, x_beta: 0.0125, r_beta2: 0.00625, actuator: actuator.clone() },
        gust: GustColumn::Sears { filter: Some(GustFilter::Dryden { sigma: 1.0, scale_length: 100.0 }) },
        sensors: vec![
            SectionSensor::PitchRate { name: "q".into() },
            SectionSensor::Acceleration { name: "az".into(), x: 0.5 },
        ],
        ..TypicalSection::default()
    };
    let model = section.model().unwrap();
    let structural = three_dof().model().unwrap();
    assert_eq!(model.modes, ["h", "alpha"]);
    assert_eq!(model.n_controls(), 1);
    assert_eq!(model.controls[0].actuator, Some(actuator));
    // M_c is the β column of the structural-flap mass matrix, rows h and α.
    let mc = model.control_mass_coupling();
    for i in 0..2 {
        assert_eq!(mc[i][0], structural.mass[i][2]);
    }
    // Q columns: h, α, flap, gust; the flap column equals the structural β column.
    assert_eq!(model.n_columns(), 4);
    for (tc, ts) in model.aero.tables.iter().zip(&structural.aero.tables) {
        for i in 0..2 {
            assert_eq!(tc.re[i][2], ts.re[i][2]);
            assert_eq!(tc.im[i][3], ts.im[i][3]);
        }
    }
    assert_eq!(model.sensors[0].kind, SensorKind::AngularVelocity);
    assert_eq!(model.sensors[0].modal, [0.0, 1.0]);
    assert_eq!(model.sensors[1].kind, SensorKind::Acceleration);
    assert_eq!(model.sensors[1].modal, [1.0, section.semichord * (0.5 - section.a)]);
}

fn field_of(err: AeroError) -> String {
    match err {
        AeroError::Field(FieldError::NonFinite { field, .. } | FieldError::OutOfRange { field, .. }) => field,
        other => panic!("unexpected error {other:?}"),
    }
}

#[test]
fn bad_settings_name_the_field() {
    let base = three_dof();
    let cases: Vec<(TypicalSection, &str)> = vec![
        (TypicalSection { mu: 0.0, ..base.clone() }, "mu"),
        (TypicalSection { mu: -3.0, ..base.clone() }, "mu"),
        (TypicalSection { semichord: 0.0, ..base.clone() }, "semichord"),
        (TypicalSection { a: f64::NAN, ..base.clone() }, "a"),
        (TypicalSection { reference_density: -1.0, ..base.clone() }, "reference_density"),
        (TypicalSection { r_alpha2: 0.005, ..base.clone() }, "r_alpha2"),
        (TypicalSection { omega_h: -1.0, ..base.clone() }, "omega_h"),
        (TypicalSection { reduced_frequencies: vec![0.0, 0.1, -0.2], ..base.clone() }, "reduced_frequencies[2]"),
        (TypicalSection { reduced_frequencies: vec![0.0, f64::NAN, 0.2], ..base.clone() }, "reduced_frequencies[1]"),
        (
            TypicalSection {
                flap: Flap::Structural { c: 1.5, x_beta: 0.0, r_beta2: 0.01, omega_beta: 1.0 },
                ..base.clone()
            },
            "flap.structural.c",
        ),
        (
            TypicalSection {
                flap: Flap::Structural { c: 0.5, x_beta: 0.0, r_beta2: 0.0, omega_beta: 1.0 },
                ..base.clone()
            },
            "flap.structural.r_beta2",
        ),
        (
            TypicalSection {
                flap: Flap::Control {
                    c: -1.2,
                    x_beta: 0.0,
                    r_beta2: 0.01,
                    actuator: Actuator::ThirdOrder { a0: 1.0, a1: 3.0, a2: 3.0 },
                },
                ..base.clone()
            },
            "flap.control.c",
        ),
    ];
    for (settings, field) in cases {
        assert_eq!(field_of(settings.model().unwrap_err()), field);
    }
    // Rules of the model file surface as AeroError::Model naming the model's field.
    let no_steady = TypicalSection { reduced_frequencies: vec![0.1, 0.2, 0.3], ..base.clone() };
    assert!(matches!(no_steady.model(), Err(AeroError::Model(ModelError::NoSteadyTable { .. }))));
    let unstable = TypicalSection {
        flap: Flap::Control {
            c: 0.6,
            x_beta: 0.0,
            r_beta2: 0.01,
            actuator: Actuator::ThirdOrder { a0: 10.0, a1: 1.0, a2: 1.0 },
        },
        ..base
    };
    assert!(matches!(unstable.model(), Err(AeroError::Model(ModelError::Field(FieldError::OutOfRange { .. })))));
}
