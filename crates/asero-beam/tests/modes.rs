//! The beam's modes against closed-form Euler–Bernoulli and torsion values, the defining
//! identities of mass-normalized modes, and an independent Ritz solution (asero-aero's
//! `StripWing`) for coupled bending–torsion.

use asero_beam::{Beam, BeamError, DOFS_PER_NODE, PointMass, Root, Section};
use faer::Mat;

/// Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), table 8-1: `λ = βL`,
/// clamped-free, roots of `cos λ cosh λ = −1`.
const CLAMPED_FREE: [f64; 3] = [1.875104069, 4.694091133, 7.854757438];
/// Blevins (1979), table 8-1, pinned-free: roots of `tan λ = tanh λ`.
const PINNED_FREE: [f64; 2] = [3.926602312, 7.068582745];

const L: f64 = 2.0;
const EI: f64 = 3.0;
const M: f64 = 1.5;
const GJ: f64 = 5.0;
const I_THETA: f64 = 0.02;

fn section() -> Section {
    Section {
        bending_stiffness: EI,
        torsional_stiffness: GJ,
        mass_per_length: M,
        torsional_inertia: I_THETA,
        cg_offset: 0.0,
    }
}

/// Bending modes: no twist anywhere (uncoupled beam, `x_cg = 0`).
fn is_bending(modes: &asero_beam::Modes, p: usize) -> bool {
    let n = modes.nodes.len();
    let wmax = (0..n).map(|i| modes.nodal(p, i).w.abs()).fold(0.0, f64::max);
    let tmax = (0..n).map(|i| modes.nodal(p, i).twist.abs()).fold(0.0, f64::max);
    // Uncoupled: the twist of a bending mode is round-off, many orders below its w.
    tmax < 1e-8 * wmax
}

fn bending_frequencies(beam: &Beam, count: usize) -> Vec<f64> {
    let modes = beam.modes(beam.nodes.len() * DOFS_PER_NODE - 3).unwrap();
    (0..modes.n_modes())
        .filter(|&p| p >= modes.rigid_modes && is_bending(&modes, p))
        .map(|p| modes.omega[p])
        .take(count)
        .collect()
}

fn torsion_frequencies(beam: &Beam, count: usize) -> Vec<f64> {
    let modes = beam.modes(beam.nodes.len() * DOFS_PER_NODE - 3).unwrap();
    (0..modes.n_modes())
        .filter(|&p| p >= modes.rigid_modes && !is_bending(&modes, p))
        .map(|p| modes.omega[p])
        .take(count)
        .collect()
}

fn euler_bernoulli(lambda: f64) -> f64 {
    lambda * lambda * (EI / (M * L.powi(4))).sqrt()
}

#[test]
fn cantilever_bending_matches_euler_bernoulli() {
    let beam = Beam::uniform(0.0, L, 40, section(), Root::Clamped);
    let w = bending_frequencies(&beam, 3);
    for (n, lam) in CLAMPED_FREE.iter().enumerate() {
        let exact = euler_bernoulli(*lam);
        // Hermite cubic elements with consistent mass: the eigenvalue error is
        // ≈ (βh)⁴/720 (third mode, 40 elements: 2e-6 in ω², 1e-6 in ω); Blevins' 10 digits
        // add 1e-9. 2e-6 covers both.
        assert!((w[n] / exact - 1.0).abs() < 2e-6, "mode {}: {} vs {exact}", n + 1, w[n]);
    }
}

#[test]
fn bending_converges_at_fourth_order() {
    // Halving h divides the error by 2⁴ = 16 asymptotically; 12 allows for the
    // pre-asymptotic range of the coarsest mesh.
    let exact = euler_bernoulli(CLAMPED_FREE[2]);
    let err: Vec<f64> = [5, 10, 20]
        .iter()
        .map(|&n| (bending_frequencies(&Beam::uniform(0.0, L, n, section(), Root::Clamped), 3)[2] / exact - 1.0).abs())
        .collect();
    assert!(err[0] / err[1] > 12.0 && err[1] / err[2] > 12.0, "errors {err:?}");
}

#[test]
fn uniform_torsion_matches_the_closed_form_and_the_discrete_solution() {
    let n_el = 40;
    let h = L / n_el as f64;
    let beam = Beam::uniform(0.0, L, n_el, section(), Root::Clamped);
    let w = torsion_frequencies(&beam, 3);
    for n in 1..=3 {
        let kappa = (2 * n - 1) as f64 * std::f64::consts::PI / (2.0 * L);
        let exact = kappa * (GJ / I_THETA).sqrt();
        // Linear elements, consistent mass: the discrete modes of a uniform fixed-free bar
        // are sin(κ y_j) with the continuum κ (a fixed-free bar is half of a symmetric
        // fixed-fixed one), and ω_h² = (GJ/I) 6 (1 − cos κh) / (h² (2 + cos κh)) exactly;
        // the only error is round-off.
        let c = (kappa * h).cos();
        let discrete = (GJ / I_THETA * 6.0 * (1.0 - c) / (h * h * (2.0 + c))).sqrt();
        assert!((w[n - 1] / discrete - 1.0).abs() < 1e-10, "mode {n}: {} vs discrete {discrete}", w[n - 1]);
        // Against the continuum: ω_h/ω − 1 ≈ (κh)²/24 (the expansion of the formula above).
        let bound = (kappa * h).powi(2) / 24.0 * 1.01;
        assert!(w[n - 1] >= exact && w[n - 1] / exact - 1.0 < bound, "mode {n}: {} vs {exact}", w[n - 1]);
    }
}

#[test]
fn free_in_roll_has_one_rigid_mode_and_pinned_free_bending() {
    let beam = Beam::uniform(0.0, L, 40, section(), Root::FreeInRoll { roll_inertia: 0.0 });
    let modes = beam.modes(beam.nodes.len() * DOFS_PER_NODE - 2).unwrap();
    assert_eq!(modes.rigid_modes, 1);
    let first_elastic = modes.omega[1];
    let zeros = modes.omega.iter().filter(|&&w| w < 1e-6 * first_elastic).count();
    assert_eq!(zeros, 1, "frequencies {:?}", &modes.omega[..4]);
    // The rigid mode is strain free: ‖K φ₀‖ is round-off of ‖K‖ ‖φ₀‖.
    let k = beam.matrices().unwrap().stiffness;
    let phi0: Vec<f64> = (0..k.nrows()).map(|i| modes.shapes[(i, 0)]).collect();
    let kphi: f64 =
        (0..k.nrows()).map(|i| (0..k.nrows()).map(|j| k[(i, j)] * phi0[j]).sum::<f64>().powi(2)).sum::<f64>().sqrt();
    let knorm = k.norm_l2();
    let pnorm: f64 = phi0.iter().map(|x| x * x).sum::<f64>().sqrt();
    assert!(kphi < 1e-12 * knorm * pnorm, "‖K φ₀‖ = {kphi}");
    // It is w = φ y: w' is the same at every node and w = y w'.
    for i in 0..modes.nodes.len() {
        let s = modes.nodal(0, i);
        assert!((s.w - modes.nodes[i] * s.slope).abs() < 1e-14 && s.twist == 0.0);
    }
    // Elastic bending: the pinned-free beam (tolerance as for the cantilever).
    let w = bending_frequencies(&beam, 2);
    for (n, lam) in PINNED_FREE.iter().enumerate() {
        let exact = euler_bernoulli(*lam);
        assert!((w[n] / exact - 1.0).abs() < 2e-6, "mode {}: {} vs {exact}", n + 1, w[n]);
    }
}

/// A non-uniform beam with every feature: tapered properties, cg offsets, point masses,
/// a root away from the roll axis with a roll inertia.
fn general_beam(root: Root) -> Beam {
    let nodes: Vec<f64> = (0..=24).map(|i| 0.3 + 1.7 * (i as f64 / 24.0).powf(1.2)).collect();
    let sections = (0..24)
        .map(|e| {
            let t = e as f64 / 24.0;
            let m = 2.0 * (1.0 - 0.6 * t);
            let x = 0.05 * (1.0 + t);
            Section {
                bending_stiffness: 40.0 * (1.0 - 0.7 * t).powi(3),
                torsional_stiffness: 9.0 * (1.0 - 0.7 * t).powi(3),
                mass_per_length: m,
                torsional_inertia: m * x * x + 0.03 * (1.0 - 0.5 * t),
                cg_offset: x,
            }
        })
        .collect();
    Beam {
        nodes,
        sections,
        point_masses: vec![
            PointMass { y: 1.1, mass: 0.4, inertia: 0.4 * 0.1 * 0.1 + 0.002, x_offset: -0.1 },
            PointMass { y: 2.0, mass: 0.2, inertia: 0.2 * 0.15 * 0.15, x_offset: 0.15 },
        ],
        root,
    }
}

fn check_normalization(beam: &Beam) {
    let mats = beam.matrices().unwrap();
    let n_free = mats.mass.nrows() - 3 + usize::from(matches!(beam.root, Root::FreeInRoll { .. }));
    let modes = beam.modes(n_free).unwrap();
    let phi = &modes.shapes;
    let mm: Mat<f64> = phi.transpose() * &mats.mass * phi;
    let kk: Mat<f64> = phi.transpose() * &mats.stiffness * phi;
    let w2max = modes.omega.last().unwrap().powi(2);
    for i in 0..modes.n_modes() {
        for j in 0..modes.n_modes() {
            let eye = if i == j { 1.0 } else { 0.0 };
            // Round-off of a symmetric eigen-solve of size n ≈ 75: n ε in M-units, n ε ω_max²
            // in K-units; 1e-11 leaves a margin of ~30.
            assert!((mm[(i, j)] - eye).abs() < 1e-11, "ΦᵀMΦ[{i}][{j}] = {}", mm[(i, j)]);
            let want = if i == j { modes.omega[i].powi(2) } else { 0.0 };
            assert!((kk[(i, j)] - want).abs() < 1e-11 * w2max, "ΦᵀKΦ[{i}][{j}] = {} vs {want}", kk[(i, j)]);
        }
    }
}

#[test]
fn modes_are_mass_normalized_and_diagonalize_the_stiffness() {
    check_normalization(&general_beam(Root::Clamped));
    check_normalization(&general_beam(Root::FreeInRoll { roll_inertia: 0.7 }));
}

#[test]
fn the_interpolated_shape_is_the_element_field() {
    let beam = general_beam(Root::FreeInRoll { roll_inertia: 0.7 });
    let modes = beam.modes(6).unwrap();
    for p in 0..6 {
        // At nodes the interpolation returns the nodal values.
        for i in 0..modes.nodes.len() {
            let s = modes.shape(p, modes.nodes[i]).unwrap();
            let n = modes.nodal(p, i);
            assert!(
                (s.w - n.w).abs() < 1e-14 && (s.slope - n.slope).abs() < 1e-12 && (s.twist - n.twist).abs() < 1e-14
            );
        }
        // Between nodes dw/dy is the derivative of w: a central difference of step δ has
        // error ≈ δ² w'''/6 (w''' bounded by the mode's curvature scale, ~1e3 here);
        // δ = 1e-5 keeps both it and the cancellation error ε|w|/δ below 1e-8.
        for &y in &[0.41, 0.97, 1.33, 1.91] {
            let d = 1e-5;
            let fd = (modes.shape(p, y + d).unwrap().w - modes.shape(p, y - d).unwrap().w) / (2.0 * d);
            assert!((modes.shape(p, y).unwrap().slope - fd).abs() < 1e-7, "mode {p} at y = {y}");
        }
    }
    // Outside the beam: a typed error.
    assert!(matches!(modes.shape(0, 0.1), Err(BeamError::OutsideBeam { .. })));
}

#[test]
fn coupled_bending_torsion_matches_the_ritz_goland_wing() {
    // The Goland wing (asero-aero's StripWing, a Ritz solution on the exact uncoupled
    // eigenfunctions) against beam elements. StripWing measures h down and the cg offset
    // as x_α b: z up with w = −h gives the same frequencies.
    let mut ritz = asero_aero::StripWing::goland();
    let g = ritz.clone();
    let mut frequencies = |nb: usize, nt: usize| {
        ritz.bending_modes = nb;
        ritz.torsion_modes = nt;
        // The Ritz model is in its own modes: M = I, K = diag(ω²), ascending.
        let k = ritz.model().unwrap().stiffness;
        (0..k.len()).map(|i| k[i][i].sqrt()).collect::<Vec<f64>>()
    };
    let reference = frequencies(14, 14);
    let coarser = frequencies(10, 10);
    let s = Section {
        bending_stiffness: g.bending_stiffness,
        torsional_stiffness: g.torsional_stiffness,
        mass_per_length: g.mass_per_length,
        torsional_inertia: g.pitch_inertia,
        cg_offset: g.x_alpha * g.semichord,
    };
    let fe = |n: usize| Beam::uniform(0.0, g.semispan, n, s, Root::Clamped).modes(3).unwrap().omega;
    let fine = fe(80);
    let medium = fe(40);
    for p in 0..3 {
        // Tolerance: the two discretizations' own error estimates (the change from the
        // coarser to the finer Ritz basis and FE mesh; both converge from above), tripled,
        // plus a round-off floor.
        let estimate = (coarser[p] - reference[p]).abs() + (medium[p] - fine[p]).abs();
        let tol = 3.0 * estimate + 1e-9 * reference[p];
        assert!(
            (fine[p] - reference[p]).abs() < tol,
            "mode {}: FE {} vs Ritz {} (tol {tol})",
            p + 1,
            fine[p],
            reference[p]
        );
        // And the estimate itself is small: both are converged to 0.1 % (the linear torsion
        // elements dominate: O(h²)).
        assert!(estimate < 1e-3 * reference[p], "mode {}: estimate {estimate}", p + 1);
    }
    // Goland (1945) quotes 48.2 and 95.7 rad/s ... StripWing's 3+3 basis documents 48.2,
    // 95.7, 243.8 rad/s; the converged values lie at or below (Rayleigh–Ritz bounds).
    assert!(fine[0] <= 48.25 && fine[1] <= 95.75, "{fine:?}");
}

#[test]
fn bad_input_is_a_typed_error_naming_the_field() {
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.sections[2].bending_stiffness = 0.0;
    match b.modes(2) {
        Err(BeamError::NotPositive { field, .. }) => assert_eq!(field, "sections[2].bending_stiffness"),
        other => panic!("{other:?}"),
    }
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.sections[1].torsional_stiffness = -1.0;
    assert!(
        matches!(b.check(), Err(BeamError::NotPositive { field, .. }) if field == "sections[1].torsional_stiffness")
    );
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.sections[0].mass_per_length = f64::NAN;
    assert!(matches!(b.check(), Err(BeamError::NonFinite { field, .. }) if field == "sections[0].mass_per_length"));
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.nodes[2] = b.nodes[1];
    assert!(matches!(b.check(), Err(BeamError::NodesNotIncreasing { index: 2, .. })));
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.sections.pop();
    assert!(matches!(b.check(), Err(BeamError::SectionCount { sections: 3, elements: 4 })));
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.sections[3].cg_offset = 0.2; // m x² = 0.06 > I_θ = 0.02
    assert!(matches!(b.check(), Err(BeamError::InertiaTooSmall { .. })));
    let mut b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    b.point_masses.push(PointMass { y: 1.5, mass: 1.0, inertia: 0.0, x_offset: 0.0 });
    assert!(matches!(b.check(), Err(BeamError::PointMassOutside { index: 0, .. })));
    let b = Beam::uniform(0.0, 1.0, 4, section(), Root::FreeInRoll { roll_inertia: -1.0 });
    assert!(matches!(b.check(), Err(BeamError::Negative { field, .. }) if field == "root.roll_inertia"));
    let b = Beam::uniform(0.0, 1.0, 4, section(), Root::Clamped);
    assert!(matches!(b.modes(0), Err(BeamError::ModeCount { .. })));
    assert!(matches!(b.modes(13), Err(BeamError::ModeCount { requested: 13, available: 12 })));
    let b = Beam { nodes: vec![0.0], sections: vec![], point_masses: vec![], root: Root::Clamped };
    assert!(matches!(b.check(), Err(BeamError::TooFewNodes { count: 1 })));
}

/// A uniform cantilever of 20 elements with its first element `factor` times stiffer in
/// bending and torsion.
fn stiff_root(factor: f64, root: Root) -> Beam {
    let mut beam = Beam::uniform(0.0, L, 20, section(), root);
    beam.sections[0].bending_stiffness *= factor;
    beam.sections[0].torsional_stiffness *= factor;
    beam
}

/// A root element far stiffer than the rest is rigid for the low modes: the beam is then a
/// cantilever of length 0.95 L clamped at y = 0.05 L (Euler–Bernoulli, to the
/// discretization and, at 1e3 times, the element's remaining flexibility: 2e-3 bounds both
/// here). At 1e20 times the direct eigen-solve gave negative `ω²` (0 Hz modes); the low
/// modes are now resolved, and asking for every mode, whose middle ones no double-precision
/// solve resolves, is a typed error, not a model.
#[test]
fn a_rigid_root_segment_is_resolved_or_refused() {
    let short = euler_bernoulli(1.875_104_069) / 0.95f64.powi(2);
    for factor in [1e3, 1e20] {
        let modes = stiff_root(factor, Root::Clamped).modes(3).unwrap();
        assert!((modes.omega[0] / short - 1.0).abs() < 2e-3, "{factor}: {} against {short}", modes.omega[0]);
    }
    // The rigid segment's limit is the same at 1e12 and 1e20 (converged to round-off: the
    // inverse form resolves the low modes whatever the stiffest element).
    let (a, b) = (stiff_root(1e12, Root::Clamped).modes(3).unwrap(), stiff_root(1e20, Root::Clamped).modes(3).unwrap());
    for p in 0..3 {
        assert!((a.omega[p] / b.omega[p] - 1.0).abs() < 1e-9, "mode {p}: {} vs {}", a.omega[p], b.omega[p]);
    }
    // Stiffness graded over 30 orders of magnitude, element by element: its ω² fill the
    // whole range, and the middle ones no double-precision solve resolves.
    for root in [Root::Clamped, Root::FreeInRoll { roll_inertia: 0.0 }] {
        let mut beam = Beam::uniform(0.0, L, 20, section(), root);
        for (e, s) in beam.sections.iter_mut().enumerate() {
            s.bending_stiffness *= 10f64.powf(1.5 * e as f64);
            s.torsional_stiffness *= 10f64.powf(1.5 * e as f64);
        }
        let all = beam.nodes.len() * DOFS_PER_NODE - 3 + usize::from(matches!(root, Root::FreeInRoll { .. }));
        match beam.modes(all) {
            Err(BeamError::Unresolved { mode, bound, limit, .. }) => {
                assert!(mode >= 1 && bound > limit, "{mode} {bound} {limit}")
            }
            other => panic!("{root:?}: expected Unresolved, got {:?}", other.map(|m| m.omega)),
        }
    }
}
