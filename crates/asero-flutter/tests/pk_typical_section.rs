//! The p-k and k methods on Theodorsen typical sections with dense `k` tables: the two
//! methods against each other (their equations coincide at `g = 0`), the tabulated
//! solution against an exact-Theodorsen k-method written here, the refinement of the
//! flutter point, the closed-form divergence speed, and the published Hodges & Pierce case.

use asero_aero::{Flap, GustColumn, Samples, TypicalSection, section_q};
use asero_flutter::kmethod::{KSettings, k_method};
use asero_flutter::pk::{Exclusion, PkPoint, PkSettings, PointStatus, pk_flutter};
use asero_flutter::{Direction, FlutterPoint, Status, Sweep};
use asero_model::Model;
use num_complex::Complex64;

/// `n + 1` tables from `k = 0` to `k_max`, no gust column.
fn dense(settings: TypicalSection, k_max: f64, n: usize) -> Model {
    TypicalSection {
        gust: GustColumn::None,
        reduced_frequencies: (0..=n).map(|i| k_max * i as f64 / n as f64).collect(),
        ..settings
    }
    .model()
    .expect("valid section")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The first onset of a list.
fn onset(points: &[FlutterPoint]) -> &FlutterPoint {
    points.iter().find(|f| f.direction == Direction::Destabilizing).expect("a flutter onset in the range")
}

/// The p-k and k-method flutter onsets agree, at fixed density and at fixed speed.
///
/// Tolerance `1e-8` relative: both methods evaluate the same spline of the same tables, and
/// at `g = 0` (k-method) and `Re p = 0` (p-k) they solve the same equation
/// `(−ω² M + K − q Q(ik)) ξ = 0`; what is left is the iteration tolerances (`k` to `1e-12`,
/// the crossings to `1e-12` relative) amplified by the conditioning of the crossing
/// (measured differences are about `1e-13`). The branch labels are not compared: the
/// k-method's branches are curves in `k` at fixed density, the p-k method's curves in `V`;
/// they share only their `g = 0` points, and a branch that coalesces with another near
/// flutter may carry either label (the Edwards section does).
fn check_agreement(model: &Model, density: f64, v_range: (f64, f64)) -> FlutterPoint {
    let sweep = Sweep::Velocity { density, v_min: v_range.0, v_max: v_range.1 };
    let pk = pk_flutter(model, sweep, &PkSettings::default()).expect("p-k solves");
    let km = k_method(model, sweep, &KSettings::default()).expect("k-method solves");
    let (p, k) = (onset(&pk.flutter), onset(&km.flutter));
    for (name, a, b) in [("V", p.velocity, k.velocity), ("omega", p.omega, k.omega), ("k", p.k, k.k), ("q", p.q, k.q)] {
        assert!(rel(a, b) < 1e-8, "{}: fixed density, {name}: p-k {a} vs k {b}", model.name);
    }
    assert!(model.modes.contains(&p.branch) && model.modes.contains(&k.branch));
    // At fixed speed V_f, sweeping q: the same point, now a crossing in q.
    let v = p.velocity;
    let sweep_q = Sweep::DynamicPressure { velocity: v, q_min: 0.5 * p.q, q_max: 1.5 * p.q };
    let pkq = pk_flutter(model, sweep_q, &PkSettings::default()).expect("p-k solves");
    let kmq = k_method(model, sweep_q, &KSettings::default()).expect("k-method solves");
    let (pq, kq) = (onset(&pkq.flutter), onset(&kmq.flutter));
    for (name, a, b) in [
        ("q", pq.q, p.q),
        ("q", kq.q, p.q),
        ("omega", pq.omega, p.omega),
        ("omega", kq.omega, p.omega),
        ("k", kq.k, p.k),
    ] {
        assert!(rel(a, b) < 1e-8, "{}: fixed speed, {name}: {a} vs {b}", model.name);
    }
    assert!(rel(pq.density, density) < 1e-8 && rel(kq.density, density) < 1e-8);
    println!(
        "{}: V_f = {:.10}, omega_f = {:.10}, k_f = {:.10}, q_f = {:.10}",
        model.name, p.velocity, p.omega, p.k, p.q
    );
    p.clone()
}

#[test]
fn k_and_pk_agree_on_two_dof_sections() {
    // Hodges & Pierce (2011) sec. 5.6 and two variants; b = 1, ω_α = 1, ρ = 1.
    let hp = Samples::typical_section_2dof_settings();
    let cases = [
        TypicalSection { name: "2dof hodges-pierce".into(), ..hp.clone() },
        TypicalSection {
            name: "2dof a=-0.3 mu=10".into(),
            a: -0.3,
            x_alpha: 0.2,
            r_alpha2: 0.25,
            mu: 10.0,
            omega_h: 0.5,
            ..hp.clone()
        },
        TypicalSection {
            name: "2dof a=-0.4 mu=50".into(),
            a: -0.4,
            x_alpha: 0.25,
            r_alpha2: 0.36,
            mu: 50.0,
            omega_h: 0.3,
            ..hp
        },
    ];
    for case in cases {
        let model = dense(case, 2.0, 200);
        // k = ω b / V ≤ 2 at V ≥ 0.6 for ω ≤ 1.2: the sweep starts inside the table.
        let f = check_agreement(&model, 1.0, (0.6, 6.0));
        assert!(f.k > 0.05 && f.k < 2.0);
    }
}

#[test]
fn k_and_pk_agree_on_three_dof_sections() {
    // Edwards' plunge–pitch–flap section and a variant with a softer flap and lighter
    // section; ρ = 1.225, b = 1; tables to k = 4 (the flap branch, 345 rad/s, is beyond
    // the table below V = 86 and reported so).
    let ed = Samples::typical_section_3dof_settings();
    let soft = TypicalSection {
        name: "3dof soft flap mu=20".into(),
        mu: 20.0,
        flap: Flap::Structural { c: 0.6, x_beta: 0.0125, r_beta2: 0.00625, omega_beta: 150.0 },
        ..ed.clone()
    };
    for case in [ed, soft] {
        let model = dense(case, 4.0, 400);
        check_agreement(&model, 1.225, (80.0, 500.0));
    }
}

/// The exact-Theodorsen k-method of a 2-DOF section, independent of the crate: closed-form
/// 2×2 eigenvalues of `(M + ½ρ(b/k)² Q(ik))⁻¹ K` with `Q` from `asero_aero::section_q` at
/// each `k` (no table), and bisection on `g(k)` of each root (ordered by frequency).
fn exact_k_method(s: &TypicalSection) -> (f64, f64) {
    let m = s.mass_per_span();
    let (b, xa, r2) = (s.semichord, s.x_alpha, s.r_alpha2);
    let mm = [[m, m * xa * b], [m * xa * b, m * r2 * b * b]];
    let kk = [m * s.omega_h.powi(2), m * r2 * b * b * s.omega_alpha.powi(2)];
    // Roots (ω, g) at k, ascending in ω.
    let roots = |k: f64| -> [(f64, f64); 2] {
        let q = section_q(k, s.a, b, 1.0);
        let c = 0.5 * s.reference_density * (b / k).powi(2);
        let a = |i: usize, j: usize| Complex64::new(mm[i][j], 0.0) + q[i][j] * c;
        // A⁻¹ K for 2×2: adj(A) K / det A.
        let det = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
        let x = [[a(1, 1) * kk[0] / det, -a(0, 1) * kk[1] / det], [-a(1, 0) * kk[0] / det, a(0, 0) * kk[1] / det]];
        let tr = x[0][0] + x[1][1];
        let dt = x[0][0] * x[1][1] - x[0][1] * x[1][0];
        let disc = (tr * tr - dt * 4.0).sqrt();
        let mut out = [(tr + disc) * 0.5, (tr - disc) * 0.5].map(|nu| {
            let lam = 1.0 / nu;
            (1.0 / lam.re.sqrt(), lam.im / lam.re)
        });
        out.sort_by(|p, q| p.0.total_cmp(&q.0));
        out
    };
    let mut best: Option<(f64, f64)> = None;
    for i in 0..2 {
        let ks: Vec<f64> = (0..=400).map(|j| 2.0 - 1.9 * j as f64 / 400.0).collect();
        for w in ks.windows(2) {
            let (g0, g1) = (roots(w[0])[i].1, roots(w[1])[i].1);
            if g0 < 0.0 && g1 >= 0.0 {
                let (mut lo, mut hi) = (w[1], w[0]);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if roots(mid)[i].1 >= 0.0 { lo = mid } else { hi = mid }
                }
                let k = 0.5 * (lo + hi);
                let v = roots(k)[i].0 * b / k;
                if best.is_none_or(|(bv, _)| v < bv) {
                    best = Some((v, k));
                }
            }
        }
    }
    best.expect("an exact flutter point")
}

#[test]
fn dense_tables_reproduce_exact_theodorsen() {
    // Tolerance 1e-6 relative: the only difference is the natural cubic spline of Q at
    // h = 0.01 (error O(h⁴) inside the table; measured about 2e-9 on V_f).
    let hp = Samples::typical_section_2dof_settings();
    for s in [hp.clone(), TypicalSection { a: -0.3, x_alpha: 0.2, r_alpha2: 0.25, mu: 10.0, omega_h: 0.5, ..hp }] {
        let (v_exact, k_exact) = exact_k_method(&s);
        let model = dense(s, 2.0, 200);
        let r = pk_flutter(&model, Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 4.0 }, &PkSettings::default())
            .unwrap();
        let f = onset(&r.flutter);
        assert!(rel(f.velocity, v_exact) < 1e-6, "V_f {} vs exact {v_exact}", f.velocity);
        assert!(rel(f.k, k_exact) < 1e-6, "k_f {} vs exact {k_exact}", f.k);
        println!("exact Theodorsen: V_f = {v_exact:.10}, k_f = {k_exact:.10}; tabulated p-k: V_f = {:.10}", f.velocity);
    }
}

#[test]
fn the_refined_flutter_point_is_a_neutral_root() {
    // A second sweep that ends exactly at the reported V_f: there the tracked root of the
    // flutter branch must have |Re p| < 1e-10 |p| (the refinement's 1e-12 relative width
    // in V times |d Re p / dV| V / |p| of order one).
    for (model, rho, v_min, v_max) in [
        (dense(Samples::typical_section_2dof_settings(), 2.0, 200), 1.0, 0.6, 4.0),
        (dense(Samples::typical_section_3dof_settings(), 4.0, 400), 1.225, 80.0, 500.0),
    ] {
        let r = pk_flutter(&model, Sweep::Velocity { density: rho, v_min, v_max }, &PkSettings::default()).unwrap();
        let f = onset(&r.flutter);
        let again = pk_flutter(
            &model,
            Sweep::Velocity { density: rho, v_min: 0.98 * f.velocity, v_max: f.velocity },
            &PkSettings { steps: 4, ..PkSettings::default() },
        )
        .unwrap();
        let branch = again.branches.iter().find(|b| b.label == f.branch).expect("the flutter branch");
        let p = branch.points.last().unwrap();
        assert_eq!(p.status, PointStatus::Converged);
        assert!(
            p.eigenvalue.re.abs() < 1e-10 * p.eigenvalue.norm(),
            "Re p = {:e}, |p| = {}",
            p.eigenvalue.re,
            p.eigenvalue.norm()
        );
        assert!(rel(p.omega, f.omega) < 1e-9 && rel(p.k, f.k) < 1e-9);
        // k is consistent: k = ω b / V.
        assert!(rel(p.k, p.omega * model.semichord / p.velocity) < 1e-11);
    }
}

#[test]
fn divergence_of_the_hodges_pierce_section_is_the_closed_form() {
    // Static divergence of the typical section: q_D = K_α / (2π b² · 2 (½ + a)) (Hodges &
    // Pierce 2011, sec. 5.2; Bisplinghoff, Ashley & Halfman 1955), i.e.
    // U_D / (b ω_α) = √(μ r² / (2 (½ + a))) = √8 for this section. Tolerance 1e-10: the
    // refinement's width (1e-12) plus the spline's value at k = 0, which is the table's.
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let r =
        pk_flutter(&model, Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 3.5 }, &PkSettings::default()).unwrap();
    let d = r.divergence.iter().find(|d| d.direction == Direction::Destabilizing).expect("divergence in range");
    let (mu, r2, a) = (20.0_f64, 0.24, -0.2);
    let u_d = (mu * r2 / (2.0 * (0.5 + a))).sqrt();
    assert!(rel(d.velocity, u_d) < 1e-10, "U_D {} vs {u_d}", d.velocity);
    assert!(rel(d.q, 0.5 * u_d * u_d) < 1e-10);
}

#[test]
fn hodges_pierce_flutter_speed_against_the_published_value() {
    // Published reference: Hodges & Pierce, *Introduction to Structural Dynamics and
    // Aeroelasticity*, 2nd ed. (Cambridge, 2011), the p-k example of sec. 5.5/5.6 for
    // a = −1/5, e = −1/10, μ = 20, r² = 6/25, σ = 2/5: U_F / (b ω_θ) ≈ 2.165, as quoted
    // to this project (the printed page could not be checked here).
    //
    // With exact Theodorsen aerodynamics both methods give 2.18391 (and so does the
    // independent exact k-method of `dense_tables_reproduce_exact_theodorsen`): 0.87 %
    // above the quoted value, more than its digits allow. The quoted 2.165 is consistent
    // with an approximate C(k) (R. T. Jones' two-lag approximation gives 2.1704, by the
    // same equations), which the book may have used. The tolerance below is therefore 1 %
    // and records the discrepancy, not the accuracy of the method; tighten it to the
    // printed digits once the value and its aerodynamics are confirmed.
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let r =
        pk_flutter(&model, Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 3.0 }, &PkSettings::default()).unwrap();
    let f = onset(&r.flutter);
    assert!(rel(f.velocity, 2.165) < 0.01, "U_F/(b ω_α) = {}", f.velocity);
    // The flutter frequency lies between the uncoupled plunge (0.4) and pitch (1) ones.
    assert!(f.omega > 0.4 && f.omega < 1.0);
}

#[test]
fn no_flutter_below_the_flutter_speed_is_a_result() {
    let model = dense(Samples::typical_section_2dof_settings(), 2.0, 200);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.6, v_max: 2.0 };
    let r = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    assert!(r.flutter.is_empty() && r.divergence.is_empty() && r.excluded.is_empty());
    assert_eq!(r.status, Status::Converged);
    let k = k_method(&model, sweep, &KSettings::default()).unwrap();
    assert!(k.flutter.is_empty());
    // Every branch, every point: converged, inside the table, labelled by mode.
    assert_eq!(r.branches.iter().map(|b| b.label.as_str()).collect::<Vec<_>>(), ["h", "alpha"]);
    assert!(
        r.branches.iter().all(|b| b.points.len() == 101 && b.points.iter().all(|p| p.status == PointStatus::Converged))
    );
    // Work counters, pinned so that an algorithm change shows up (update them with the
    // change): two full eigen-solves (the in-vacuo labelling, and the search for real
    // roots no branch follows at the first point, q > 0), every other point by the
    // branch-by-branch Newton continuation (the lead-in and 100 steps of 2 branches, a few
    // k trials of one to three Newton steps each), none by the robust tier.
    eprintln!("{:?}", r.diagnostics);
    assert_eq!(r.diagnostics.eigen_solves, 2);
    assert_eq!(r.diagnostics.robust_points, 0);
    assert_eq!(r.diagnostics.newton_steps, 2016);
}

#[test]
fn a_branch_beyond_the_table_is_reported_not_hidden() {
    // The default Hodges & Pierce sample tabulates k ≤ 1: at V = 0.5 the pitch branch
    // (ω ≈ 1) asks for k ≈ 2.
    let model = Samples::typical_section_2dof();
    let r =
        pk_flutter(&model, Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 0.9 }, &PkSettings::default()).unwrap();
    let alpha = &r.branches[1];
    assert!(matches!(alpha.points[0].status, PointStatus::BeyondTable { k_wanted } if k_wanted > 1.0));
    // Reported once for the branch, with its speed range and the k it asks for; expected
    // at low speed, so the solution itself is not flagged.
    let beyond: Vec<&PkPoint> =
        alpha.points.iter().filter(|p| matches!(p.status, PointStatus::BeyondTable { .. })).collect();
    assert_eq!(r.diagnostics.beyond_table, beyond.len());
    assert_eq!(r.beyond_table.len(), 1, "{:?}", r.beyond_table);
    let b = &r.beyond_table[0];
    assert_eq!((b.branch.as_str(), b.points, b.k_max), ("alpha", beyond.len(), 1.0));
    assert_eq!(b.v_min, 0.5);
    assert_eq!(b.v_max, beyond.iter().map(|p| p.velocity).fold(0.0, f64::max));
    let wanted = beyond.iter().map(|p| match p.status {
        PointStatus::BeyondTable { k_wanted } => k_wanted,
        _ => unreachable!(),
    });
    assert_eq!(b.k_wanted_max, wanted.fold(0.0, f64::max));
    assert_eq!(r.status, Status::Converged);
}

/// Where a branch takes another root inside an ambiguous step, `Re p` jumps across zero
/// and Brent's method, which brackets a jump as it does a zero, ends at it: those are
/// excluded as `jump`, not reported as flutter. The 2-DOF sample at V = 100 to q = 1e6 (a
/// range 250,000 times its divergence q = 4, so the steps are coarse) had an h "end" and an
/// h "onset" at one q = 41,725 and an alpha "onset" at q = 1.73 beside h's at 1.67. Each
/// reported crossing is checked by the p-k check from its own point (which converges the
/// root at the point and walks to its sign change): a genuine one is found again.
#[test]
fn a_jump_of_the_branch_is_not_a_crossing() {
    use asero_flutter::pk::Exclusion;
    use asero_flutter::{Crossing, PkCheckSettings, pk_check};
    let model = Samples::typical_section_2dof();
    let sweep = Sweep::DynamicPressure { velocity: 100.0, q_min: 0.0, q_max: 1e6 };
    let r = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let jumps: Vec<f64> = r
        .excluded
        .iter()
        .filter_map(|e| match e.reason {
            Exclusion::Jump { zeta } => Some(zeta),
            _ => None,
        })
        .collect();
    // Measured |zeta| 0.045 and 0.45 (twice): far from the axis, not round-off.
    assert!(jumps.len() >= 2 && jumps.iter().all(|z| z.abs() > 1e-2), "{:?}", r.excluded);
    for (i, a) in r.flutter.iter().enumerate() {
        for b in &r.flutter[i + 1..] {
            assert!(rel(a.q, b.q) > 1e-6, "two crossings at one q: {a:?} {b:?}");
        }
        let check = pk_check(&model, sweep, Crossing::from(a), &PkCheckSettings::default()).unwrap();
        let p = check.point.unwrap_or_else(|| panic!("{a:?}: {check:?}"));
        assert!(check.status == Status::Converged && rel(p.q, a.q) < 1e-9, "{a:?}: {check:?}");
    }
    assert!(!r.flutter.is_empty());
    // At 5, two branches converged to one root: h and alpha "onsets" at one q and frequency.
    // One is kept; the other is excluded as one root taken by two branches.
    let sweep = Sweep::DynamicPressure { velocity: 5.0, q_min: 0.0, q_max: 1e6 };
    let r = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    for (i, a) in r.flutter.iter().enumerate() {
        for b in &r.flutter[i + 1..] {
            assert!(rel(a.q, b.q) > 1e-6, "two crossings at one q: {a:?} {b:?}");
        }
    }
    let twin = r.excluded.iter().find(|e| e.reason == Exclusion::OneRootTwoBranches && e.k > 0.0);
    let twin = twin.unwrap_or_else(|| panic!("{:?}", r.excluded));
    assert!(r.flutter.iter().any(|f| rel(f.q, twin.q) < 1e-9 && f.branch != twin.branch), "{:?}", r.flutter);
}

/// The 2-DOF section at 100, q to 1e6: branch h's root jumps at q ≈ 41,725 (stable there,
/// unstable on both sides, inside ambiguous steps), a sign change in each of the two steps
/// that meet there. It is one exclusion, listed once (it was listed twice, helper-48); no
/// entry of the list repeats another.
#[test]
fn a_jump_between_two_steps_is_excluded_once() {
    let model = Samples::typical_section_2dof();
    let r =
        pk_flutter(&model, Sweep::DynamicPressure { velocity: 100.0, q_min: 0.0, q_max: 1e6 }, &PkSettings::default())
            .unwrap();
    let jumps: Vec<_> =
        r.excluded.iter().filter(|e| e.branch == "h" && matches!(e.reason, Exclusion::Jump { .. })).collect();
    assert_eq!(jumps.len(), 1, "{:?}", r.excluded);
    assert!((jumps[0].q / 41725.3 - 1.0).abs() < 1e-3, "{:?}", jumps[0]);
    for (i, e) in r.excluded.iter().enumerate() {
        assert!(!r.excluded[..i].contains(e), "{e:?} listed twice");
    }
}
