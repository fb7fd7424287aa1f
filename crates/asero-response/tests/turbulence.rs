//! Continuous turbulence: the Lyapunov variances against independent quadrature of the
//! frequency response, and the reported infinite figures.

mod common;

use asero_response::quadrature::{Tolerance, integrate, integrate_half_line};
use asero_response::{Figure, Infinite, TurbulenceSettings, continuous_turbulence, frequency_response};
use asero_statespace::{FlightCondition, StateSpace};
use std::f64::consts::PI;

/// The Kronrod and Gauss constants: the 15-point rule is exact for degree ≤ 22 and the
/// embedded 7-point rule for degree ≤ 13, so the error estimate of `x^p` is round-off for
/// `p ≤ 13` and the value is exact for `p ≤ 22` (a typo in any constant breaks one).
#[test]
fn kronrod_rule_is_exact_for_polynomials() {
    for p in 0..=22 {
        let exact = if p % 2 == 0 { 2.0 / (p as f64 + 1.0) } else { 0.0 };
        let mut f = |x: f64| vec![x.powi(p)];
        let r = integrate(&mut f, -1.0, 1.0, &[], Tolerance { relative: 1.0, max_intervals: 1 });
        assert!((r.value[0] - exact).abs() < 1e-14, "x^{p}: {} vs {exact}", r.value[0]);
        if p <= 13 {
            assert!(r.error[0] < 1e-14, "x^{p}: Gauss error estimate {}", r.error[0]);
        }
    }
    // and the half line: ∫₀^∞ dx/(1+x²) = π/2, ∫₀^∞ dx/(1+x²)² = π/4.
    let mut f = |x: f64| vec![1.0 / (1.0 + x * x), 1.0 / (1.0 + x * x).powi(2)];
    let r = integrate_half_line(&mut f, 1.0, &[], Tolerance::default());
    assert!((r.value[0] - PI / 2.0).abs() < 1e-12 && (r.value[1] - PI / 4.0).abs() < 1e-12, "{:?}", r.value);
}

/// `(1/π) ∫₀^∞ Σ_w |H_ow(iω)|² dω` per output by quadrature of the frequency response
/// (one LU of `iωZ − A` per point: nothing shared with the Schur/Lyapunov path).
fn variance_by_quadrature(sys: &StateSpace, outputs: &[usize]) -> Vec<f64> {
    let nu = sys.inputs.len();
    let scale = sys.flight.velocity / 1.0;
    let mut f = |w: f64| {
        let r = frequency_response(sys, &[w]).unwrap();
        let h = r.h[0].as_ref().expect("not at a root");
        outputs.iter().map(|&o| h[o][nu..].iter().map(|(re, im)| re * re + im * im).sum::<f64>()).collect::<Vec<f64>>()
    };
    // Breaks at the roots' frequencies so the resonance peaks are resolved.
    let roots: Vec<f64> = {
        let ex = asero_response::Explicit::new(sys).unwrap();
        ex.M.complex_eigenvalues().iter().map(|l| l.im.abs().max(1e-3)).collect()
    };
    let r = integrate_half_line(&mut f, scale.max(1.0), &roots, Tolerance { relative: 1e-8, max_intervals: 20000 });
    assert!(
        r.converged,
        "quadrature did not converge: {:?} of {:?} in {} evaluations",
        r.error, r.value, r.evaluations
    );
    r.value.iter().map(|v| v / PI).collect()
}

fn finite(f: &Figure) -> f64 {
    f.value().unwrap_or_else(|| panic!("expected a finite figure, got {f:?}"))
}

/// The acceptance check of issue #15: σ² from the Lyapunov solution equals the integral
/// of the output PSD to 1e-6 relative, on outputs with bounded bandwidth (the modal
/// displacements, whose |H|² falls as ω⁻⁴, and the rate sensor, ω⁻²). The quadrature is
/// converged to 1e-8 (its error estimate, summed over thousands of pieces, has a
/// round-off floor near 1e-9), so 1e-6 leaves room only for the Lyapunov solve's own error.
#[test]
fn lyapunov_variance_equals_psd_integral() {
    for (name, (asm, flight)) in [("section", common::section()), ("fighter", common::fighter())] {
        let sys = asm.assemble(flight).unwrap();
        let t = continuous_turbulence(&sys, &TurbulenceSettings::default()).unwrap();
        let finite: Vec<usize> = (0..t.outputs.len()).filter(|&o| t.outputs[o].rms.value().is_some()).collect();
        assert!(finite.len() >= 2, "{name}: only {} finite outputs", finite.len());
        let q = variance_by_quadrature(&sys, &finite);
        for (k, &o) in finite.iter().enumerate() {
            let s = t.outputs[o].rms.value().unwrap();
            let rel = (s * s - q[k]).abs() / q[k];
            assert!(
                rel < 1e-6,
                "{name} {}: Lyapunov σ² {} vs quadrature {} (rel {rel:.2e})",
                t.outputs[o].name,
                s * s,
                q[k]
            );
        }
    }
}

/// The fighter wing's closed loop (its default roll-rate gains) below flutter: the Schur
/// form exists at every speed of a grid (with a deflation tolerance of ε alone nalgebra's
/// QR iteration stalls at most of them: `SCHUR_DEFLATION`; without it this test fails), the roll-rate σ is finite,
/// and at one speed σ² of the modal displacements equals the PSD integral of the
/// frequency response (one LU per point, nothing shared with the Schur form) to 1e-6, as
/// in the open loop.
#[test]
fn closed_loop_schur_form_converges_and_is_accurate() {
    let (asm, _) = common::fighter();
    let gains = asero_wing::Samples::fighter_wing_gains();
    let closed = |v: f64| {
        let sys = asm.assemble(asero_statespace::FlightCondition::from_density(1.225, v).unwrap()).unwrap();
        sys.closed_loop(&sys.gains_from_list(&gains).unwrap()).unwrap()
    };
    // From 70 m/s (below, the elastic_3 root is unstable beyond the tabulated k, where
    // the fit extrapolates) to 270 m/s (the closed loop flutters at 285 m/s).
    for k in 0..=20 {
        let v = 70.0 + 10.0 * k as f64;
        let t = continuous_turbulence(&closed(v), &TurbulenceSettings::default())
            .unwrap_or_else(|e| panic!("closed loop at V = {v}: {e}"));
        assert!(finite(&t.outputs.iter().find(|o| o.name == "roll_rate").unwrap().rms) > 0.0, "V = {v}");
    }
    let sys = closed(242.0);
    let t = continuous_turbulence(&sys, &TurbulenceSettings::default()).unwrap();
    let xi: Vec<usize> = (0..t.outputs.len())
        .filter(|&o| t.outputs[o].name.starts_with("xi.") && t.outputs[o].rms.value().is_some())
        .collect();
    let q = variance_by_quadrature(&sys, &xi);
    for (k, &o) in xi.iter().enumerate() {
        let s = t.outputs[o].rms.value().unwrap();
        let rel = (s * s - q[k]).abs() / q[k];
        assert!(rel < 1e-6, "{}: Lyapunov σ² {} vs quadrature {} (rel {rel:.2e})", t.outputs[o].name, s * s, q[k]);
    }
}

/// What is infinite is said so: the section's accelerometer has a white-noise
/// feedthrough (the Dryden filter's direct term reaches ξ̈), its pitch-rate sensor a
/// white-noise rate; the fighter's roll angle is a free integrator (no roll stiffness).
#[test]
fn infinite_figures_are_reported_with_their_reason() {
    let (asm, flight) = common::section();
    let t = continuous_turbulence(&asm.assemble(flight).unwrap(), &TurbulenceSettings::default()).unwrap();
    let by_name = |n: &str| t.outputs.iter().find(|o| o.name == n).unwrap_or_else(|| panic!("no output {n}"));
    let acc = t
        .outputs
        .iter()
        .find(|o| matches!(o.rms, Figure::Infinite { reason: Infinite::Feedthrough }))
        .expect("an accelerometer");
    assert!(acc.name.contains("acc"), "{}", acc.name);
    assert!(matches!(by_name("pitch rate").n0_hz, Figure::Infinite { reason: Infinite::RateFeedthrough }));
    // displacements: finite σ and N₀
    for o in t.outputs.iter().filter(|o| o.name.starts_with("xi.")) {
        assert!(finite(&o.rms) > 0.0 && finite(&o.n0_hz) > 0.0, "{o:?}");
    }
    let (asm, flight) = common::fighter();
    let t = continuous_turbulence(&asm.assemble(flight).unwrap(), &TurbulenceSettings::default()).unwrap();
    assert_eq!(t.integrators, vec!["xi.roll".to_string()]);
    let roll = t.outputs.iter().find(|o| o.name == "xi.roll").unwrap();
    assert_eq!(roll.rms, Figure::Infinite { reason: Infinite::Integrator { state: "xi.roll".into() } });
    assert!(finite(&t.outputs.iter().find(|o| o.name == "roll_rate").unwrap().rms) > 0.0);
}

/// σ and N₀ of the displacements from the Lyapunov solution equal the band-limited
/// quadrature figures for a band far above every root (ω_max = 1e9 rad/s): the truncated
/// tails are `∝ (ω_c/ω_max)³` for |H_ξ|² and `∝ ω_c/ω_max` ≈ 1e-6 for ω²|H_ξ|²
/// (ω_c ≈ 10³ rad/s, the fastest roots), hence 1e-6 on σ and 1e-5 on N₀.
#[test]
fn band_limited_figures_converge_to_the_stationary_ones() {
    let (asm, flight) = common::section();
    let sys = asm.assemble(flight).unwrap();
    let exact = continuous_turbulence(&sys, &TurbulenceSettings::default()).unwrap();
    let band = continuous_turbulence(&sys, &TurbulenceSettings { band: Some(1e9), ..Default::default() }).unwrap();
    let displacements = exact.outputs.iter().zip(&band.outputs).filter(|(e, _)| e.name.starts_with("xi."));
    assert_eq!(displacements.clone().count(), 2, "plunge and pitch");
    for (e, b) in displacements {
        let bl = b.band_limited.as_ref().unwrap();
        assert!(bl.converged);
        if let (Some(x), Some(y)) = (e.rms.value(), bl.rms.value()) {
            assert!((x - y).abs() < 1e-6 * x, "{}: rms {x} vs band {y}", e.name);
        }
        if let (Some(x), Some(y)) = (e.n0_hz.value(), bl.n0_hz.value()) {
            assert!((x - y).abs() < 1e-5 * x, "{}: N0 {x} vs band {y}", e.name);
        }
    }
}

/// The Dryden filter alone: the output variance stays σ² (filters.rs has the unit
/// test; here through the whole path, a model whose gust drives nothing but the filter).
#[test]
fn dryden_output_variance_is_sigma_squared() {
    use asero_statespace::filters::{gust_filter, output_variance};
    for (sigma, l, v) in [(1.0, 533.4, 200.0), (3.0, 762.0, 50.0), (0.2, 10.0, 300.0)] {
        let r = gust_filter(&asero_model::GustFilter::Dryden { sigma, scale_length: l }, v);
        let var = output_variance(&r);
        assert!((var - sigma * sigma).abs() < 1e-12 * sigma * sigma, "σ={sigma} L={l} V={v}: {var}");
    }
}

#[test]
fn bad_settings_and_forms_are_errors() {
    let (asm, flight) = common::section();
    let sys = asm.assemble(flight).unwrap();
    for b in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = continuous_turbulence(&sys, &TurbulenceSettings { band: Some(b), ..Default::default() }).unwrap_err();
        assert!(e.to_string().contains("omega_max"), "{e}");
    }
    let v = asm.assemble_with(flight, &asero_statespace::GustInput::Velocity).unwrap();
    let e = continuous_turbulence(&v, &TurbulenceSettings::default()).unwrap_err();
    assert!(e.to_string().contains("shaping filter"), "{e}");
    // beyond flutter: not stationary, the roots named
    let (asm, _) = common::fighter();
    let fast = asero_statespace::FlightCondition::from_density(1.225, 420.0).unwrap();
    let e = continuous_turbulence(&asm.assemble(fast).unwrap(), &TurbulenceSettings::default()).unwrap_err();
    assert!(e.to_string().contains("no stationary response") && e.to_string().contains("Hz"), "{e}");
}

/// The response is linear in the filter's `σ`: every finite figure of σ = 1e20 is 1e20 times
/// that of σ = 1 (to round-off; the N₀ figures, ratios of two RMS, unchanged), and nothing
/// becomes a free integrator. Before, the search for free integrators measured "zero"
/// against the largest entry of the state matrix, the filter's `σ`-scaled coupling, so that
/// every state of the section looked free and every output read `inf (free integrator ..)`.
#[test]
fn figures_scale_with_the_filters_sigma() {
    let mut model = asero_aero::Samples::typical_section_ase();
    let flight = FlightCondition::from_density(1.225, 60.0).unwrap();
    let run = |m: &asero_model::Model| {
        continuous_turbulence(&common::assembler(m).assemble(flight).unwrap(), &TurbulenceSettings::default()).unwrap()
    };
    let base = run(&model);
    let Some(asero_model::GustFilter::Dryden { scale_length, .. }) = model.gusts[0].filter else {
        panic!("the section's gust has a Dryden filter")
    };
    model.gusts[0].filter = Some(asero_model::GustFilter::Dryden { sigma: 1e20, scale_length });
    let big = run(&model);
    assert!(big.integrators.is_empty(), "{:?}", big.integrators);
    let mut compared = 0;
    for (a, b) in base.outputs.iter().zip(&big.outputs) {
        assert_eq!(a.rms.value().is_some(), b.rms.value().is_some(), "{}: {:?} vs {:?}", a.name, a.rms, b.rms);
        if let (Some(x), Some(y)) = (a.rms.value(), b.rms.value()) {
            // 1e-9: the two Lyapunov solutions' round-off (balanced Schur forms, ~1e-12),
            // with margin.
            assert!((y / (1e20 * x) - 1.0).abs() < 1e-9, "{}: {x} and {y}", a.name);
            compared += 1;
        }
        if let (Some(x), Some(y)) = (a.n0_hz.value(), b.n0_hz.value()) {
            assert!((y / x - 1.0).abs() < 1e-9, "{}: N0 {x} and {y}", a.name);
        }
    }
    assert!(compared >= 2, "the displacements at least");
}
