//! Steady lift-curve slopes against lifting-surface values from the literature, the
//! Helmbold/DATCOM estimate and the Prandtl–Glauert rule, and their convergence as the
//! boxes are refined.

mod common;
use asero_dlm::Division;
use common::{half_wing, helmbold, lift_slope};
use std::f64::consts::PI;

/// Slopes on three lattices, each twice as fine in both directions, and the Richardson
/// extrapolation for first-order convergence (the vortex lattice with uniform spanwise
/// boxes converges like `1/n` at the square tips).
fn refined(ar: f64, tan_le: f64, taper: (f64, f64), semispan: f64, mach: f64) -> ([f64; 3], f64) {
    let _ = ar;
    let s = [(8, 4), (16, 8), (32, 16)].map(|(ns, nc)| {
        lift_slope(&[half_wing(semispan, taper.0, taper.1, tan_le, Division::Uniform(ns), Division::Uniform(nc))], mach)
    });
    let (d1, d2) = (s[1] - s[0], s[2] - s[1]);
    // Observed ratio of successive differences r; the limit is s2 + d2 r / (1 − r).
    let r = d2 / d1;
    (s, s[2] + d2 * r / (1.0 - r))
}

/// Tuck's fit to his accurate numerical solutions of the lifting-surface equation for
/// rectangular flat plates: `a = 2π − (π/A)(ln A + 2.5620) + (1.404/A²)(ln A + 3.645)`
/// (E. O. Tuck, "Some accurate solutions of the lifting surface integral equation",
/// J. Austral. Math. Soc. Ser. B 35 (1993) 127–144; formula as transcribed in E. Branlard's
/// `welib` wing-coefficient module). A large-aspect-ratio expansion: used for A >= 4 only.
fn tuck(a: f64) -> f64 {
    2.0 * PI - PI / a * (a.ln() + 2.5620) + 1.404 / (a * a) * (a.ln() + 3.645)
}

#[test]
fn rectangular_wings_converge_to_lifting_surface_theory() {
    for ar in [4.0, 8.0] {
        let (s, limit) = refined(ar, 0.0, (1.0, 1.0), ar / 2.0, 0.0);
        // Convergence: each refinement changes the slope less, by about half (first order).
        let (d1, d2) = (s[1] - s[0], s[2] - s[1]);
        assert!(d1 < 0.0 && d2 < 0.0, "AR {ar}: the lattice overshoots and decreases monotonically: {s:?}");
        assert!(d2.abs() < 0.7 * d1.abs(), "AR {ar}: differences must shrink: {d1} {d2}");
        // Extrapolated slope vs Tuck: 1% covers the residual second-order term of the
        // extrapolation (|d2|·r² ≈ 0.4%) and the fit's own error at A = 4.
        let t = tuck(ar);
        assert!((limit - t).abs() < 0.01 * t, "AR {ar}: extrapolated {limit} vs Tuck {t}");
        // Helmbold (DATCOM) assumes elliptic loading; rectangular wings lose more lift to
        // their tips, so lifting-surface theory lies 5–7% below it at these aspect ratios
        // (Tuck's values are 6.7% and 6.5% below). The converged slope must lie below,
        // within 8%.
        let h = helmbold(ar, 0.0, 0.0);
        assert!(limit < h && limit > 0.92 * h, "AR {ar}: {limit} vs Helmbold {h}");
    }
}

#[test]
fn warren_12_wing_matches_its_published_lifting_surface_slope() {
    // The "Warren 12" planform: semispan √2, root chord 1.5, tip chord 0.5, leading edge
    // swept 53.54°, aspect ratio 2√2, area 2√2. Published lifting-surface slope
    // C_Lα = 2.743 per radian (the reference value used in the Great OWL Publishing
    // "Surfaces" vortex-lattice manual, Validation 3, p. 109, and in the FLOWVLM validation
    // cases; the planform is the AGARD/RAE lifting-surface comparison case).
    let tan_le = 53.54f64.to_radians().tan();
    let (s, limit) = refined(2.0 * 2f64.sqrt(), tan_le, (1.5, 0.5), 2f64.sqrt(), 0.0);
    let (d1, d2) = (s[1] - s[0], s[2] - s[1]);
    assert!(d2.abs() < 0.7 * d1.abs(), "differences must shrink: {s:?}");
    // 1%: the extrapolation's residual (≈ 0.3%) and the three-digit published value.
    assert!((limit - 2.743).abs() < 0.01 * 2.743, "Warren 12: extrapolated {limit}, {s:?}");
    // Helmbold/DATCOM with the half-chord sweep: within 5% (the formula's typical accuracy
    // for moderately swept tapered wings, DATCOM §4.1.3.2).
    let semispan = 2f64.sqrt();
    let tan_half = (semispan * tan_le + 0.5 * 0.5 - 0.5 * 1.5) / semispan;
    let h = helmbold(2.0 * 2f64.sqrt(), 0.0, tan_half);
    assert!((limit - h).abs() < 0.05 * h, "{limit} vs Helmbold {h}");
}

#[test]
fn compressibility_follows_the_prandtl_glauert_rule() {
    // Göthert / Prandtl–Glauert: the slope of a wing at Mach M equals 1/β times the
    // incompressible slope of the wing stretched streamwise by 1/β (aspect ratio βA,
    // tan Λ / β). Same box counts on both: equal to round-off, since the steady part is
    // the vortex lattice in (x/β, y).
    let m: f64 = 0.6;
    let beta = (1.0 - m * m).sqrt();
    for tan_le in [0.0, 1.0] {
        let at_m = lift_slope(&[half_wing(2.0, 1.0, 0.6, tan_le, Division::Uniform(12), Division::Uniform(6))], m);
        let stretched = lift_slope(
            &[half_wing(2.0, 1.0 / beta, 0.6 / beta, tan_le / beta, Division::Uniform(12), Division::Uniform(6))],
            0.0,
        ) / beta;
        assert!((at_m - stretched).abs() < 1e-12 * at_m, "{at_m} vs {stretched}");
    }
    // Rectangular AR 8 at M = 0.6: the extrapolated slope vs Tuck's value for the
    // equivalent aspect ratio βA = 6.4, divided by β (1%, as for M = 0), and Helmbold's
    // compressible form (below, within 8%, as at M = 0).
    let (_, limit) = refined(8.0, 0.0, (1.0, 1.0), 4.0, m);
    let t = tuck(8.0 * beta) / beta;
    assert!((limit - t).abs() < 0.01 * t, "M 0.6: {limit} vs {t}");
    let h = helmbold(8.0, m, 0.0);
    assert!(limit < h && limit > 0.92 * h, "M 0.6: {limit} vs Helmbold {h}");
}

#[test]
fn two_dimensional_slope_is_2_pi_over_beta() {
    // A very wide rectangular wing at mid-span approaches the 2-D slope 2π/β; the steady
    // part is exact for a flat plate with one chordwise box (the ¼–¾ rule), so the
    // remaining error is the finite span: the mid-span section of an AR 400 wing is within
    // 0.5% of 2-D (lifting-line induced angle ~ C_L/(π A) at the centre).
    for m in [0.0, 0.8] {
        let beta = (1.0f64 - m * m).sqrt();
        let s = 200.0;
        let p = half_wing(s, 1.0, 1.0, 0.0, common::geometric(s, 0.5, 1.2), Division::Uniform(1));
        let lat = asero_dlm::Lattice::new(&[p]).unwrap();
        let flow = asero_dlm::Flow { mach: m, symmetry: asero_dlm::Symmetry::Symmetric, reference_semichord: 0.5 };
        let d = asero_dlm::aic(&lat, &flow, 0.0).unwrap();
        let w = asero_dlm::Mat::<asero_dlm::c64>::from_fn(lat.len(), 1, |_, _| asero_dlm::c64::new(-1.0, 0.0));
        let dcp = asero_dlm::pressures(&d, w.as_ref()).unwrap();
        let cl0 = dcp[(0, 0)].re; // one box per strip: the section lift coefficient
        let exact = 2.0 * PI / beta;
        assert!(cl0 > 0.0, "positive lift for nose-up incidence");
        assert!((cl0 - exact).abs() < 0.005 * exact, "M {m}: {cl0} vs {exact}");
    }
}
