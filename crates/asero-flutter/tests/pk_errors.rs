//! Bad input to the p-k and k methods: clear errors that name the field. How a solution
//! went (no flutter, points beyond the table) is a result, tested elsewhere.

use asero_aero::Samples;
use asero_flutter::Sweep;
use asero_flutter::kmethod::{KGrid, KSettings, k_method};
use asero_flutter::pk::{FlutterError, PkSettings, pk_flutter};
use asero_model::FieldError;

fn pk_err(sweep: Sweep) -> FlutterError {
    pk_flutter(&Samples::typical_section_2dof(), sweep, &PkSettings::default()).expect_err("bad input")
}

fn k_err(sweep: Sweep) -> FlutterError {
    k_method(&Samples::typical_section_2dof(), sweep, &KSettings::default()).expect_err("bad input")
}

/// The error names `field` in its message, and both methods give the same error (compared
/// by message: NaN values make `PartialEq` false).
fn check(sweep: Sweep, field: &str) -> FlutterError {
    let e = pk_err(sweep);
    assert!(e.to_string().contains(field), "'{e}' does not name {field}");
    assert_eq!(k_err(sweep).to_string(), e.to_string());
    e
}

#[test]
fn empty_and_reversed_ranges() {
    let e = check(Sweep::Velocity { density: 1.0, v_min: 2.0, v_max: 2.0 }, "sweep.velocity");
    assert!(matches!(e, FlutterError::EmptyRange { min: 2.0, max: 2.0, .. }), "{e:?}");
    assert!(e.to_string().contains("empty"));
    let e = check(Sweep::Velocity { density: 1.0, v_min: 3.0, v_max: 1.0 }, "sweep.velocity");
    assert!(matches!(e, FlutterError::ReversedRange { min: 3.0, max: 1.0, .. }), "{e:?}");
    assert!(e.to_string().contains("reversed"));
    let e = check(Sweep::DynamicPressure { velocity: 1.0, q_min: 1.0, q_max: 0.5 }, "sweep.dynamic_pressure");
    assert!(matches!(e, FlutterError::ReversedRange { .. }));
}

#[test]
fn nan_and_non_positive_values() {
    let e = check(Sweep::Velocity { density: 1.0, v_min: f64::NAN, v_max: 2.0 }, "sweep.velocity.v_min");
    assert!(matches!(e, FlutterError::Field(FieldError::NonFinite { .. })));
    check(Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: f64::NAN }, "sweep.velocity.v_max");
    check(Sweep::Velocity { density: f64::INFINITY, v_min: 1.0, v_max: 2.0 }, "sweep.velocity.density");
    let e = check(Sweep::Velocity { density: 0.0, v_min: 1.0, v_max: 2.0 }, "sweep.velocity.density");
    assert!(matches!(e, FlutterError::Field(FieldError::OutOfRange { .. })) && e.to_string().contains("positive"));
    // V = 0 has no reduced frequency (k = ω b / V).
    check(Sweep::Velocity { density: 1.0, v_min: 0.0, v_max: 2.0 }, "sweep.velocity.v_min");
    check(Sweep::DynamicPressure { velocity: f64::NAN, q_min: 0.0, q_max: 1.0 }, "sweep.dynamic_pressure.velocity");
    check(Sweep::DynamicPressure { velocity: 1.0, q_min: -1.0, q_max: 1.0 }, "sweep.dynamic_pressure.q_min");
    check(Sweep::DynamicPressure { velocity: 1.0, q_min: 0.0, q_max: f64::NAN }, "sweep.dynamic_pressure.q_max");
}

#[test]
fn bad_settings() {
    let model = Samples::typical_section_2dof();
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: 2.0 };
    let e = pk_flutter(&model, sweep, &PkSettings { steps: 0, ..PkSettings::default() }).unwrap_err();
    assert!(
        matches!(e, FlutterError::Field(FieldError::CountOutOfRange { value: 0, .. }))
            && e.to_string().contains("settings.steps")
    );
    let e = pk_flutter(&model, sweep, &PkSettings { k_tolerance: f64::NAN, ..PkSettings::default() }).unwrap_err();
    assert!(e.to_string().contains("settings.k_tolerance"), "{e}");
    // A k-method grid above the table would need extrapolation.
    let grid = KGrid::Values(vec![0.5, 1.5]);
    let e = k_method(&model, sweep, &KSettings { grid, ..KSettings::default() }).unwrap_err();
    assert!(
        matches!(e, FlutterError::Field(FieldError::OutOfRange { .. }))
            && e.to_string().contains("settings.grid.values[1]"),
        "{e}"
    );
}

#[test]
fn bad_models() {
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: 2.0 };
    let mut model = Samples::typical_section_2dof();
    model.mass[0][0] = f64::NAN;
    let e = pk_flutter(&model, sweep, &PkSettings::default()).unwrap_err();
    assert!(matches!(e, FlutterError::Model(_)) && e.to_string().contains("mass[0][0]"), "{e}");
    // Viscous damping: the k-method's eigenproblem is not linear in 1/ω²; p-k handles it.
    let mut model = Samples::typical_section_2dof();
    model.damping = Some(vec![vec![0.01, 0.0], vec![0.0, 0.0]]);
    let e = k_method(&model, sweep, &KSettings::default()).unwrap_err();
    assert!(matches!(e, FlutterError::Unsupported { .. }) && e.to_string().contains("damping"), "{e}");
    assert!(pk_flutter(&model, sweep, &PkSettings::default()).is_ok());
}
