//! The planform build: exact identities of the generalized forces, the default model and
//! its fixture, and the errors of bad planforms.

use asero_model::{FieldError, Format, Model};
use asero_wing::{ControlSpec, Edge, Planform, Samples, Wing, WingError, build};

/// A small swept, tapered wing with a leading- and a trailing-edge surface that share the
/// hinge at 25 % chord over the whole span, a gust, and a clamped root.
fn small_wing() -> Planform {
    let text = r#"(
        name: "small wing",
        panels: [(name: "w", root_leading_edge: (0.0, 0.0), root_chord: 1.0,
                  tip_leading_edge: (0.8, 2.5), tip_chord: 0.5,
                  spanwise: uniform(6), chordwise: fractions([0.0, 0.25, 0.5, 0.75, 1.0]))],
        beam: (elastic_axis: chord_fraction(0.35),
               stations: [(y: 0.0, bending_stiffness: 2.0e4, torsional_stiffness: 1.5e4, mass_per_length: 5.0, torsional_inertia: 0.2, cg_offset: 0.05),
                          (y: 2.5, bending_stiffness: 4.0e3, torsional_stiffness: 3.0e3, mass_per_length: 2.0, torsional_inertia: 0.04, cg_offset: 0.02)],
               elements: 10, root: clamped),
        modes: 4,
        mach: 0.5,
        reduced_frequencies: [0.0, 0.1, 0.3],
        reference_semichord: 0.4,
        symmetry: symmetric,
        controls: [
            (name: "le", edge: leading_edge, span: (0.0, 1.0), hinge: 0.25),
            (name: "te", edge: trailing_edge, span: (0.0, 1.0), hinge: 0.25),
        ],
        gust: (reference_x: 0.3),
        sensors: [accelerometer(name: "tip", x: 1.0, y: 2.5)],
    )"#;
    Planform::parse(text, Format::Ron).unwrap()
}

fn column(model: &Model, table: usize, j: usize) -> Vec<(f64, f64)> {
    let t = &model.aero.tables[table];
    (0..model.n_modes()).map(|i| (t.re[i][j], t.im[i][j])).collect()
}

fn max_abs(model: &Model) -> f64 {
    model.aero.tables.iter().flat_map(|t| t.re.iter().chain(&t.im)).flatten().fold(0.0, |a: f64, b| a.max(b.abs()))
}

#[test]
fn leading_plus_trailing_edge_surface_is_a_rigid_pitch_and_at_k0_the_gust() {
    // The LE and TE surfaces share the hinge line and span the whole wing, and both move
    // by h = −δ (x − x_hinge): together every box pitches rigidly about the hinge line. At
    // k = 0 the normalwash of that pitch is −1 everywhere, which is also the normalwash of
    // a unit gust angle at k = 0 (e^0 = 1): the columns must agree to round-off of the
    // linear solve (1e-10 of the largest entry; the lattice is well conditioned).
    let p = small_wing();
    let wing = Wing::new(&p).unwrap();
    // Every box belongs to exactly one of the two surfaces.
    let (le, te) = (&wing.control_boxes[0], &wing.control_boxes[1]);
    assert_eq!(le.len() + te.len(), wing.lattice.len());
    assert!(le.iter().all(|b| !te.contains(b)));
    assert_eq!(le.len(), 6, "one box per strip ahead of the 25 % hinge");
    let model = wing.model().unwrap();
    let n_s = model.n_modes();
    let tol = 1e-10 * max_abs(&model);
    let (cl, ct, cg) = (column(&model, 0, n_s), column(&model, 0, n_s + 1), column(&model, 0, n_s + 2));
    for i in 0..n_s {
        assert!((cl[i].0 + ct[i].0 - cg[i].0).abs() < tol, "row {i}: {} + {} vs {}", cl[i].0, ct[i].0, cg[i].0);
        assert!(cl[i].1.abs() < tol && ct[i].1.abs() < tol && cg[i].1.abs() < tol);
    }
    // At k > 0 the sum is still the rigid pitch about the hinge line, whose normalwash
    // −1 − i (k/b)(x − x_hinge) differs from the gust's −e^{−ik(x−x₀)/b}: the columns
    // must differ there (the test above is not vacuous).
    let (cl, ct, cg) = (column(&model, 2, n_s), column(&model, 2, n_s + 1), column(&model, 2, n_s + 2));
    let diff: f64 = (0..n_s).map(|i| (cl[i].1 + ct[i].1 - cg[i].1).abs()).fold(0.0, f64::max);
    assert!(diff > 1e-3 * max_abs(&model), "{diff}");
}

#[test]
fn the_gust_at_k0_is_a_unit_angle_of_attack_with_lift_up() {
    // An upward gust of angle 1 is the flow of a unit nose-up angle of attack: normalwash
    // −1 at every box, Δcp from the steady lattice, and for a clamped wing the steady
    // lift (Σ Δcp A) must be positive and the gust column must be Hᵀ A Δcp exactly as the
    // library's generalized force of that pressure (round-off of the same solve, 1e-12).
    let p = small_wing();
    let wing = Wing::new(&p).unwrap();
    let d = asero_dlm::aic(&wing.lattice, &wing.flow, 0.0).unwrap();
    let alpha = asero_dlm::Mat::<asero_dlm::c64>::from_fn(wing.lattice.len(), 1, |_, _| asero_dlm::c64::new(-1.0, 0.0));
    let dcp = asero_dlm::pressures(&d, alpha.as_ref()).unwrap();
    let lift: f64 = wing.lattice.boxes.iter().enumerate().map(|(i, b)| dcp[(i, 0)].re * b.area).sum();
    assert!(lift > 0.0, "lift {lift}");
    // The lift slope of this AR≈7 (with its image) swept wing lies below 2π per unit area
    // and above half of it: a sanity band for the sign and the scaling of Δcp.
    let area = wing.lattice.area();
    let cla = lift / area;
    assert!(cla > std::f64::consts::PI && cla < 2.0 * std::f64::consts::PI, "C_Lα = {cla}");
    let q = wing.generalized_forces(&dcp);
    let model = wing.model().unwrap();
    let g = column(&model, 0, model.n_modes() + 2);
    for i in 0..model.n_modes() {
        assert!((q[(i, 0)].re - g[i].0).abs() < 1e-12 * max_abs(&model), "row {i}");
    }
}

#[test]
fn the_roll_mode_has_no_steady_force_and_is_damped() {
    let model = Samples::fighter_wing();
    assert_eq!(model.modes[0], "roll");
    // A steady roll angle changes no angle of attack (h = φ y, ∂h/∂x = 0): its column of
    // Q(0) is exactly zero.
    for i in 0..model.n_modes() {
        assert_eq!(model.aero.tables[0].re[i][0], 0.0, "row {i}");
        assert_eq!(model.aero.tables[0].im[i][0], 0.0, "row {i}");
    }
    // A roll rate meets aerodynamic roll damping: with the force +q Q ξ, Im Q_rr < 0 at
    // every k > 0.
    for t in &model.aero.tables[1..] {
        assert!(t.im[0][0] < 0.0, "k = {}: Im Q_rr = {}", t.k, t.im[0][0]);
    }
    // The roll-rate sensor reads the roll mode's root slope (mode 1 is w = φ y with
    // φ = 1/√(roll generalized inertia) > 0).
    let s = &model.sensors[0];
    assert!(s.modal[0] > 0.0);
}

#[test]
fn the_default_model_has_the_seeds_sizes() {
    let model = Samples::fighter_wing();
    model.validate().unwrap();
    assert_eq!(model.n_modes(), 11);
    assert_eq!(model.n_controls(), 4);
    assert_eq!(model.n_gusts(), 1);
    assert_eq!(model.n_sensors(), 1);
    assert_eq!(model.aero.mach, 0.9);
    let k = model.k_values();
    assert_eq!(k.len(), 10);
    assert_eq!((k[0], k[9]), (0.0, 0.6));
    assert!(model.controls.iter().all(|c| c.actuator.is_some()));
    assert_eq!(Samples::fighter_wing_gains().len(), model.n_controls() * model.n_sensors());
    // One rigid mode, then 10 elastic modes, ascending.
    let w = asero_model::natural_frequencies(&model);
    assert!(w[0].unwrap().abs() < 1e-9);
    assert!(w[1..].iter().all(|w| w.unwrap() > 1.0));
}

#[test]
fn the_fixture_is_a_fresh_build_of_the_planform() {
    // fixtures/fighter-wing.ron is written by `asero build fixtures/planform/fighter-wing.ron
    // --out fixtures/fighter-wing.ron`. RON prints floats to round-trip, so a fresh build on
    // the same machine is bit-identical; faer chooses SIMD kernels at run time, so allow
    // 1e-9 of each matrix's scale for another CPU (the build is well conditioned). If this
    // fails after a change to the planform or the code, regenerate the fixture.
    let fixture = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    let fresh = Samples::fighter_wing();
    assert_eq!(fixture.modes, fresh.modes);
    assert_eq!(fixture.controls, fresh.controls);
    assert_eq!(fixture.gusts, fresh.gusts);
    assert_eq!(fixture.semichord, fresh.semichord);
    let close = |a: &[Vec<f64>], b: &[Vec<f64>], what: &str| {
        let scale = a.iter().flatten().fold(0.0, |m: f64, x| m.max(x.abs())).max(1e-300);
        for (i, (ra, rb)) in a.iter().zip(b).enumerate() {
            assert_eq!(ra.len(), rb.len());
            for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
                assert!((x - y).abs() <= 1e-9 * scale, "{what}[{i}][{j}]: fixture {x} vs fresh {y}");
            }
        }
    };
    close(&fixture.mass, &fresh.mass, "mass");
    close(&fixture.stiffness, &fresh.stiffness, "stiffness");
    close(fixture.damping.as_ref().unwrap(), fresh.damping.as_ref().unwrap(), "damping");
    let sensors = |m: &Model| m.sensors.iter().map(|s| s.modal.clone()).collect::<Vec<_>>();
    close(&sensors(&fixture), &sensors(&fresh), "sensors");
    assert_eq!(fixture.k_values(), fresh.k_values());
    for (a, b) in fixture.aero.tables.iter().zip(&fresh.aero.tables) {
        close(&a.re, &b.re, &format!("k = {} re", a.k));
        close(&a.im, &b.im, &format!("k = {} im", a.k));
    }
}

fn expect_err(p: &Planform) -> WingError {
    match build(p) {
        Err(e) => e,
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn a_hinge_outside_the_surface_is_an_error() {
    for hinge in [1.2, 0.0, 1.0, -0.1, f64::NAN] {
        let mut p = small_wing();
        p.controls[1].hinge = hinge;
        let e = expect_err(&p);
        assert!(matches!(&e, WingError::HingeOutside { index: 1, name, .. } if name == "te"), "{e}");
        assert!(e.to_string().contains("controls[1].hinge"), "{e}");
    }
    // Inside, but not on a box edge.
    let mut p = small_wing();
    p.controls[0].hinge = 0.3;
    let e = expect_err(&p);
    assert!(matches!(&e, WingError::HingeNotOnBoxEdge { index: 0, panel, .. } if panel == "w"), "{e}");
}

#[test]
fn span_fractions_are_checked() {
    for (span, reason) in
        [([-0.1, 0.5], "[0, 1]"), ([0.5, 1.5], "[0, 1]"), ([0.5, 0.5], "below"), ([0.8, 0.2], "below")]
    {
        let mut p = small_wing();
        p.controls[0].span = span;
        let e = expect_err(&p);
        assert!(matches!(e, WingError::SpanFractions { index: 0, .. }), "{e}");
        assert!(e.to_string().contains(reason), "{e}");
    }
    // In range, but not on a strip edge (6 strips: edges at multiples of 1/6).
    let mut p = small_wing();
    p.controls[0].span = [0.0, 0.5 + 0.01];
    assert!(matches!(expect_err(&p), WingError::SpanNotOnStripEdge { index: 0, .. }));
    let mut p = small_wing();
    p.controls[0].span = [1.0 / 6.0, 0.5];
    p.controls.push(ControlSpec {
        name: "extra".into(),
        edge: Edge::TrailingEdge,
        span: [0.5, 1.0],
        hinge: 0.75,
        actuator: None,
        mass_coupling: None,
    });
    assert!(build(&p).is_ok());
}

#[test]
fn mach_k_and_boxes_are_checked() {
    let mut p = small_wing();
    p.mach = 1.0;
    let e = expect_err(&p);
    assert!(matches!(&e, WingError::Field(FieldError::OutOfRange { field, .. }) if field == "mach"), "{e}");
    let mut p = small_wing();
    p.reduced_frequencies = vec![0.0, -0.1, 0.3];
    let e = expect_err(&p);
    assert!(
        matches!(&e, WingError::Field(FieldError::OutOfRange { field, .. }) if field == "reduced_frequencies[1]"),
        "{e}"
    );
    // A panel of zero span: boxes of zero area, reported by the lattice with the panel.
    let mut p = small_wing();
    p.panels[0].tip_leading_edge[1] = 0.0;
    let e = expect_err(&p);
    assert!(matches!(e, WingError::Dlm(asero_dlm::DlmError::DegenerateBox { .. })), "{e}");
    // Zero chord everywhere.
    let mut p = small_wing();
    p.panels[0].root_chord = 0.0;
    p.panels[0].tip_chord = 0.0;
    assert!(matches!(expect_err(&p), WingError::Dlm(asero_dlm::DlmError::DegenerateBox { .. })));
}

#[test]
fn other_bad_planforms_name_the_field() {
    let mut p = small_wing();
    p.beam.stations[1].bending_stiffness = -1.0;
    let e = expect_err(&p);
    assert!(e.to_string().starts_with("beam.stations[1].bending_stiffness"), "{e}");
    let mut p = small_wing();
    p.beam.stations[1].y = 2.0; // the beam stops short of the tip
    assert!(matches!(expect_err(&p), WingError::OutsideBeam { .. }));
    let mut p = small_wing();
    p.beam.root = asero_wing::RootSpec::FreeInRoll { roll_inertia: 1.0 };
    assert!(matches!(expect_err(&p), WingError::Inconsistent { .. }));
    let mut p = small_wing();
    p.modes = 0;
    assert!(matches!(expect_err(&p), WingError::Field(FieldError::CountOutOfRange { .. })));
    let mut p = small_wing();
    p.controls[0].mass_coupling = Some(vec![1.0]); // 4 modes
    assert!(matches!(expect_err(&p), WingError::Model(_)));
    // Unknown fields are parse errors with a position.
    let text = r#"(name: "x", panelz: [])"#;
    let e = Planform::parse(text, Format::Ron).unwrap_err();
    assert!(e.to_string().contains("panelz"), "{e}");
}

#[test]
fn the_planform_round_trips_through_json() {
    let p = Samples::fighter_wing_planform();
    let json = p.to_string_as(Format::Json);
    assert_eq!(Planform::parse(&json, Format::Json).unwrap(), p);
}

/// The message of a planform's error.
fn message(p: &Planform) -> String {
    expect_err(p).to_string()
}

#[test]
fn huge_planform_is_refused_before_allocating() {
    use asero_wing::DivisionSpec;
    // 10⁶ and 10¹² boxes: the lattice alone would need gigabytes to petabytes; the sizes
    // are refused first (a test that allocated them would abort, not fail).
    for n in [1000, 1_000_000, usize::MAX] {
        let mut p = small_wing();
        p.panels[0].spanwise = DivisionSpec::Uniform(n);
        p.panels[0].chordwise = DivisionSpec::Cosine(n);
        let e = message(&p);
        assert!(e.starts_with("panels: ") && e.contains("limit of 4000 (MAX_BOXES"), "{e}");
        assert!(e.contains("crates/asero-wing/src/planform.rs"), "{e}");
    }
    let mut p = small_wing();
    p.beam.elements = 10_000_000;
    let e = message(&p);
    assert!(
        e.starts_with("beam.elements: 10000000 is out of range: more than the limit of 1000 (MAX_BEAM_ELEMENTS"),
        "{e}"
    );
    let mut p = small_wing();
    p.modes = 1_000_000;
    assert!(message(&p).contains("limit of 1000 (MAX_MODES"));
    let mut p = small_wing();
    p.reduced_frequencies = (0..201).map(|i| i as f64 * 0.01).collect();
    assert!(message(&p).contains("limit of 200 (MAX_REDUCED_FREQUENCIES"));
    // 3000 boxes are allowed alone, but not at 20 k (1.8·10⁸ entries of D(k)).
    let mut p = small_wing();
    p.panels[0].spanwise = DivisionSpec::Uniform(750);
    p.panels[0].chordwise = DivisionSpec::Uniform(4);
    p.reduced_frequencies = (0..20).map(|i| i as f64 * 0.01).collect();
    let e = message(&p);
    assert!(e.starts_with("reduced_frequencies: 20 is out of range") && e.contains("MAX_AIC_ENTRIES"), "{e}");
    assert_eq!(p.box_count(), 3000);
}

#[test]
fn absurd_planform_numbers_name_the_field() {
    let mut p = small_wing();
    p.panels[0].tip_chord = 1e308;
    let e = message(&p);
    // (FieldError prints a long value in exponent form: 1e308, not 309 digits.)
    assert!(e.starts_with("panels[0].tip_chord: value 1e308 is out of range: beyond 4e5"), "{e}");
    let mut p = small_wing();
    p.panels[0].root_leading_edge[1] = f64::INFINITY;
    assert!(message(&p).starts_with("panels[0].root_leading_edge[1]: value inf is not finite"));
    let mut p = small_wing();
    p.reference_semichord = 1e300;
    let e = message(&p);
    assert!(
        e.starts_with("reference_semichord: value ") && e.contains("is out of range: must lie in [1e-6, 1e9]"),
        "{e}"
    );
    let mut p = small_wing();
    p.beam.stations[0].bending_stiffness = 1e300;
    let e = message(&p);
    assert!(
        e.starts_with("beam.stations[0].bending_stiffness: value ") && e.contains("is out of range: its magnitude"),
        "{e}"
    );
    let mut p = small_wing();
    p.beam.stations[1].mass_per_length = 1e-300;
    let e = message(&p);
    assert!(e.starts_with("beam.stations[1].mass_per_length: value ") && e.contains("is out of range"), "{e}");
    let mut p = small_wing();
    p.controls[0].actuator = Some(asero_model::Actuator::ThirdOrder { a0: 1e300, a1: 1e300, a2: 1e300 });
    let e = message(&p);
    assert!(e.starts_with("controls[0].actuator.third_order.a0: value ") && e.contains("is out of range"), "{e}");
    let mut p = small_wing();
    p.reduced_frequencies[2] = 1e300;
    let e = message(&p);
    assert!(e.starts_with("reduced_frequencies[2]: value ") && e.contains("is out of range: above 1000"), "{e}");
    let mut p = small_wing();
    p.damping = Some(asero_wing::Damping::Modal(1e300));
    let e = message(&p);
    assert!(e.starts_with("damping.modal: value ") && e.contains("is out of range"), "{e}");
    let mut p = small_wing();
    p.sensors = vec![asero_wing::SensorSpec::Accelerometer { name: "s".into(), x: 1e308, y: 1.0 }];
    let e = message(&p);
    assert!(e.starts_with("sensors[0].x: value ") && e.contains("is out of range: beyond"), "{e}");
    // A gust scale length of 1e-300 would put the filter's poles V/L at infinity.
    let mut p = small_wing();
    p.gust.as_mut().unwrap().filter = Some(asero_model::GustFilter::Dryden { sigma: 1.0, scale_length: 1e-300 });
    let e = message(&p);
    assert!(
        e.starts_with("gust.filter.dryden.scale_length: value 1e-300") && e.contains("must lie in [4e-4, 4e8]"),
        "{e}"
    );
    // A negative or zero σ is named by the planform's field, before any build work.
    for sigma in [-1.0, 0.0, 1e-300] {
        p.gust.as_mut().unwrap().filter = Some(asero_model::GustFilter::VonKarman { sigma, scale_length: 300.0 });
        let e = message(&p);
        assert!(e.starts_with("gust.filter.von_karman.sigma: value"), "{e}");
    }
    p.gust.as_mut().unwrap().filter = Some(asero_model::GustFilter::Dryden { sigma: 1.0, scale_length: 300.0 });
    assert!(build(&p).is_ok());
}

#[test]
fn a_station_inertia_below_m_x_squared_names_the_station() {
    let mut p = small_wing();
    p.beam.stations[0].torsional_inertia = 5.0 * 0.05 * 0.05; // exactly m x_cg²
    let e = message(&p);
    assert!(e.starts_with("beam.stations[0].torsional_inertia: inertia"), "{e}");
    assert!(!e.contains("sections"), "{e}");
    // Both stations pass, but m x_cg² of the interpolated mid-span sections exceeds the
    // interpolated inertia: the error names the stations around the element.
    let mut p = small_wing();
    p.beam.stations[0].mass_per_length = 1.0;
    p.beam.stations[0].cg_offset = 1.0;
    p.beam.stations[0].torsional_inertia = 1.01;
    p.beam.stations[1].mass_per_length = 100.0;
    p.beam.stations[1].cg_offset = 0.1;
    p.beam.stations[1].torsional_inertia = 1.01;
    let e = message(&p);
    assert!(e.starts_with("beam.stations[0..=1].torsional_inertia: at beam element"), "{e}");
    assert!(!e.contains("sections"), "{e}");
}
