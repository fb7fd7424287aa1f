//! The strip-theory cantilever wing: Ritz frequencies against closed-form beam values,
//! the modal projection against hand-integrable cases, the Goland wing's flutter point,
//! and the validation of the settings.

use asero_aero::{AeroError, GustColumn, StripWing, section_q};
use asero_model::FieldError;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Clamped-free Euler–Bernoulli eigenvalues λ_n and mode-shape constants σ_n, Blevins,
/// *Formulas for Natural Frequency and Mode Shape* (1979), table 8-1, as printed.
const LAMBDA: [f64; 3] = [1.875104069, 4.694091133, 7.854757438];
const SIGMA_1: f64 = 0.734095514;

fn uncoupled() -> StripWing {
    StripWing { x_alpha: 0.0, gust: GustColumn::Sears { filter: None }, ..StripWing::goland() }
}

#[test]
fn uncoupled_frequencies_are_the_closed_form_beam_values() {
    let wing = uncoupled();
    let model = wing.model().unwrap();
    let got: Vec<f64> = asero_model::natural_frequencies(&model).into_iter().map(Option::unwrap).collect();
    let l = wing.semispan;
    let bending = (wing.bending_stiffness / (wing.mass_per_length * l.powi(4))).sqrt();
    let torsion = (wing.torsional_stiffness / (wing.pitch_inertia * l * l)).sqrt();
    let mut expected: Vec<(f64, f64)> = LAMBDA
        .iter()
        // λ² carries the table's 10-digit rounding: relative 2 · 5e-10 / 1.875 ≈ 6e-10.
        .map(|lam| (lam * lam * bending, 1e-9))
        // Exact torsion modes in the basis: only quadrature and eigen-solve round-off.
        .chain((1..=3).map(|j| ((2 * j - 1) as f64 * PI / 2.0 * torsion, 1e-12)))
        .collect();
    expected.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(got.len(), 6);
    for (g, (e, tol)) in got.iter().zip(&expected) {
        assert!((g - e).abs() <= tol * e, "{g} vs {e}");
    }
    // Mass-normalized modes.
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(model.mass[i][j], if i == j { 1.0 } else { 0.0 });
        }
    }
}

#[test]
fn uncoupled_modal_q_is_the_strip_q_times_hand_integrals() {
    // With x_α = 0, mode 1 is the first bending function φ₁/√(m l) (∫₀¹ φ₁² = 1) and mode
    // 2 the first torsion function ψ₁/√(I_α l/2). So Q₁₁ = Q₂,hh / m, Q₂₂ = Q₂,αα / I_α,
    // and the uniform-gust columns are Q₂,hg l ∫φ₁/√(m l) with ∫₀¹ φ₁ dξ = 2σ₁/λ₁ (because
    // cos λ cosh λ = −1), and Q₂,αg l (2/π)/√(I_α l/2).
    let wing = uncoupled();
    let model = wing.model().unwrap();
    let (m, i_a, l) = (wing.mass_per_length, wing.pitch_inertia, wing.semispan);
    let n = model.n_modes();
    for t in &model.aero.tables {
        let q2 = section_q(t.k, wing.a, wing.semichord, 1.0);
        let q = |i: usize, j: usize| Complex64::new(t.re[i][j], t.im[i][j]);
        let scale = q2.iter().flatten().map(|z| z.norm()).fold(1.0, f64::max);
        // Quadrature and projection round-off relative to the largest entry.
        let tol = 1e-12 * scale;
        assert!((q(0, 0) - q2[0][0] / m).norm() <= tol / m, "k {}", t.k);
        assert!((q(1, 1) - q2[1][1] / i_a).norm() <= tol / i_a, "k {}", t.k);
        let gust_bending = q2[0][3] * l * (2.0 * SIGMA_1 / LAMBDA[0]) / (m * l).sqrt();
        let gust_torsion = q2[1][3] * l * (2.0 / PI) / (i_a * l / 2.0).sqrt();
        // σ₁ and λ₁ are printed to 9–10 digits: relative 1e-9.
        assert!((q(0, n) - gust_bending).norm() <= 1e-9 * gust_bending.norm() + tol, "k {}", t.k);
        assert!((q(1, n) - gust_torsion).norm() <= 1e-12 * gust_torsion.norm() + tol, "k {}", t.k);
    }
}

/// The k-method (V-g) damping `g` and frequency of the mode whose frequency lies in
/// `band` at reduced frequency `k`: eigenvalues λ = (1 + ig)/ω² of
/// `K⁻¹ (M + ρ b² Q(ik) / (2k²))` (with `M = I`, `K = diag ω²`).
fn vg(wing: &StripWing, k: f64, band: (f64, f64)) -> (f64, f64) {
    let model = StripWing { reduced_frequencies: vec![0.0, 0.5 * k, k], ..wing.clone() }.model().unwrap();
    let t = &model.aero.tables[2];
    let n = model.n_modes();
    let b = model.semichord;
    let f = wing.density * b * b / (2.0 * k * k);
    let a = faer::Mat::<Complex64>::from_fn(n, n, |i, j| {
        let mass = if i == j { 1.0 } else { 0.0 };
        (mass + f * Complex64::new(t.re[i][j], t.im[i][j])) / model.stiffness[i][i]
    });
    let lambdas = a.eigenvalues().unwrap();
    lambdas
        .iter()
        .map(|l| (l.im / l.re, 1.0 / l.re.sqrt()))
        .filter(|(_, w)| (band.0..band.1).contains(w))
        .fold((f64::NEG_INFINITY, 0.0), |acc, x| if x.0 > acc.0 { x } else { acc })
}

#[test]
fn goland_flutter_point() {
    // Goland (1945) flutter point as commonly quoted for Theodorsen strip theory:
    // V_F ≈ 450 ft/s, ω_F ≈ 70 rad/s (e.g. 137 m/s and 70.7 rad/s in Patil, Hodges &
    // Cesnik's validation of the Goland wing). Tolerances 1 % on V and 2 % on ω: the
    // literature differs in modelling details (number of modes, exact versus Ritz
    // structure) by about that much.
    let wing = StripWing::goland();
    let band = (50.0, 100.0);
    let (mut lo, mut hi) = (0.40, 0.55); // g > 0 at lo (high speed), g < 0 at hi
    assert!(vg(&wing, lo, band).0 > 0.0 && vg(&wing, hi, band).0 < 0.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if vg(&wing, mid, band).0 > 0.0 { lo = mid } else { hi = mid }
    }
    let k_f = 0.5 * (lo + hi);
    let (_, w_f) = vg(&wing, k_f, band);
    let v_f = w_f * wing.semichord / k_f;
    assert!((v_f - 450.0).abs() <= 0.01 * 450.0, "V_F = {v_f} ft/s");
    assert!((w_f - 70.7).abs() <= 0.02 * 70.7, "ω_F = {w_f} rad/s");
}

#[test]
fn bad_settings_name_the_field() {
    let base = StripWing::goland();
    let field = |w: StripWing| match w.model().unwrap_err() {
        AeroError::Field(FieldError::NonFinite { field, .. } | FieldError::OutOfRange { field, .. }) => field,
        AeroError::Field(FieldError::CountOutOfRange { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(field(StripWing { semispan: 0.0, ..base.clone() }), "semispan");
    assert_eq!(field(StripWing { semichord: f64::NAN, ..base.clone() }), "semichord");
    assert_eq!(field(StripWing { bending_stiffness: -1.0, ..base.clone() }), "bending_stiffness");
    assert_eq!(field(StripWing { pitch_inertia: 0.2, ..base.clone() }), "pitch_inertia");
    assert_eq!(field(StripWing { bending_modes: 21, ..base.clone() }), "bending_modes");
    assert_eq!(field(StripWing { bending_modes: 0, torsion_modes: 0, ..base.clone() }), "torsion_modes");
    assert_eq!(
        field(StripWing { reduced_frequencies: vec![0.0, -0.1, 0.2], ..base.clone() }),
        "reduced_frequencies[1]"
    );
    assert!(matches!(
        StripWing { reduced_frequencies: vec![0.1, 0.2, 0.3], ..base }.model(),
        Err(AeroError::Model(asero_model::ModelError::NoSteadyTable { .. }))
    ));
}
