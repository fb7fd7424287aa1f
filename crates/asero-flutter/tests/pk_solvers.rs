//! The p-k continuation (Newton on each branch's eigenpair, the default) against the full
//! eigen-solve at every trial `k` with all roots assigned to all branches
//! (`PkSolver::FullEigen`, the algorithm it replaced) on every sample model with flutter or
//! divergence in its range: the same crossings, to the tolerance of the iterations. Both
//! converge `k` to 1e-12 and refine the crossings to 1e-12 relative in the swept parameter,
//! so the points agree to about 1e-11; 1e-9 leaves room for the refinement's own brackets.
//! (HA145B, with its real-axis split, is compared root by root in `ha145b.rs`.)

use asero_flutter::Sweep;
use asero_flutter::pk::{PkResult, PkSettings, PkSolver, PointStatus, RootKind, pk_flutter};
use asero_model::{Model, Status};

fn both(model: &Model, sweep: Sweep) -> (PkResult, PkResult) {
    let fast = pk_flutter(model, sweep, &PkSettings::default()).unwrap();
    let full = pk_flutter(model, sweep, &PkSettings { solver: PkSolver::FullEigen, ..PkSettings::default() }).unwrap();
    (fast, full)
}

fn same_crossings(name: &str, fast: &PkResult, full: &PkResult) {
    eprintln!("{name}: continuation {:?}\n{name}: full eigen   {:?}", fast.diagnostics, full.diagnostics);
    assert_eq!(fast.flutter.len(), full.flutter.len(), "{name}: {:?} vs {:?}", fast.flutter, full.flutter);
    for (a, b) in fast.flutter.iter().zip(&full.flutter) {
        assert_eq!((&a.branch, a.direction), (&b.branch, b.direction), "{name}");
        assert!((a.velocity / b.velocity - 1.0).abs() < 1e-9, "{name}: V {} vs {}", a.velocity, b.velocity);
        assert!((a.omega / b.omega - 1.0).abs() < 1e-9, "{name}: omega {} vs {}", a.omega, b.omega);
    }
    assert_eq!(fast.divergence.len(), full.divergence.len(), "{name}: {:?} vs {:?}", fast.divergence, full.divergence);
    for (a, b) in fast.divergence.iter().zip(&full.divergence) {
        assert_eq!(a.branch, b.branch, "{name}");
        assert!((a.velocity / b.velocity - 1.0).abs() < 1e-9, "{name}: V {} vs {}", a.velocity, b.velocity);
    }
    assert_eq!(fast.excluded.len(), full.excluded.len(), "{name}: excluded crossings");
    // The continuation is never less converged than the reference.
    assert!(fast.diagnostics.not_converged <= full.diagnostics.not_converged, "{name}");
    assert!(fast.status != Status::NotConverged || full.status == Status::NotConverged, "{name}");
}

#[test]
fn continuation_and_full_eigen_find_the_same_crossings_on_the_samples() {
    let cases: [(&str, &str, Sweep); 4] = [
        (
            "fighter wing",
            include_str!("../../../fixtures/fighter-wing.ron"),
            Sweep::Velocity { density: 1.225, v_min: 22.5, v_max: 450.0 },
        ),
        (
            "Goland wing",
            include_str!("../../../fixtures/goland.ron"),
            Sweep::Velocity { density: 0.002378, v_min: 100.0, v_max: 700.0 },
        ),
        (
            "typical section 2dof",
            include_str!("../../../fixtures/typical-section-2dof.ron"),
            Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 4.0 },
        ),
        (
            "typical section 3dof",
            include_str!("../../../fixtures/typical-section-3dof.ron"),
            Sweep::Velocity { density: 1.225, v_min: 5.0, v_max: 60.0 },
        ),
    ];
    let mut crossings = 0;
    for (name, text, sweep) in cases {
        let model = Model::from_ron_str(text).unwrap();
        let (fast, full) = both(&model, sweep);
        same_crossings(name, &fast, &full);
        crossings += fast.flutter.len() + fast.divergence.len();
    }
    // Not a vacuous comparison: the samples do cross in these ranges.
    assert!(crossings >= 3, "{crossings} crossings compared");
}

/// Near 558 ft/s the Goland wing's mode 1 pair splits on the real axis: its consistent
/// oscillatory root vanishes at a fold of the `k` residual `|Im p(k)| b/V − k`, which stays
/// negative at every trial `k > 0`. The iteration's `k = 0` trial (where the residual cannot
/// be negative) finds the real root; before it, the secant steps wandered to the
/// 100-trial limit at every such point (4,483 full solves in this sweep). Both solvers.
#[test]
fn the_k_iteration_at_a_real_axis_split_ends_at_k_zero() {
    let model = Model::from_ron_str(include_str!("../../../fixtures/goland.ron")).unwrap();
    let sweep = Sweep::Velocity { density: 0.002378, v_min: 100.0, v_max: 700.0 };
    let (fast, full) = both(&model, sweep);
    for (name, r) in [("continuation", &fast), ("full eigen", &full)] {
        let limit = PkSettings::default().max_iterations;
        for b in &r.branches {
            for p in &b.points {
                assert!(
                    p.iterations < limit,
                    "{name}: {} at {} ft/s took {} trials",
                    b.label,
                    p.velocity,
                    p.iterations
                );
            }
        }
        let mode_1 = r.branches.iter().find(|b| b.label == "mode_1").expect("mode_1");
        let split = mode_1.points.iter().position(|p| p.kind == RootKind::Real).expect("mode 1 meets the real axis");
        assert!(split > 0 && mode_1.points[split - 1].kind != RootKind::Real, "{name}: oscillatory before the split");
        let p = &mode_1.points[split];
        assert!((550.0..570.0).contains(&p.velocity), "{name}: split at {} ft/s", p.velocity);
        assert_eq!((p.k, &p.status), (0.0, &PointStatus::Converged), "{name}");
    }
}

/// A budget of eigen-solves (`max_eigen_solves`) stops the sweep at its last accepted
/// point and says so; what it did compute is exactly the unstopped run's (the same
/// continuation, cut short): every root of every branch up to there, bit for bit, and the
/// crossings below it. Unlimited, it runs to the end as before.
#[test]
fn a_budget_of_eigen_solves_stops_the_sweep_and_says_where() {
    let model = asero_aero::Samples::typical_section_2dof();
    let sweep = Sweep::Velocity { density: 1.0, v_min: 0.5, v_max: 10.0 };
    let full = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    assert_eq!(full.diagnostics.stopped_at_q, None);
    let limit = full.diagnostics.eigen_solves / 2;
    let cut =
        pk_flutter(&model, sweep, &PkSettings { max_eigen_solves: Some(limit), ..PkSettings::default() }).unwrap();
    let q_stop = cut.diagnostics.stopped_at_q.expect("stopped");
    assert_eq!(cut.status, Status::NotConverged);
    let n = cut.branches[0].points.len();
    assert!(n >= 1 && n < full.branches[0].points.len(), "{n} points");
    assert_eq!(cut.branches[0].points[n - 1].q, q_stop);
    for (a, b) in cut.branches.iter().zip(&full.branches) {
        assert_eq!(a.points[..], b.points[..n], "{}", a.label);
    }
    // Not more than one step's solves past the budget: a step's trials are bounded by the
    // halvings and the k iteration's limit, not by the remaining range.
    assert!(cut.diagnostics.eigen_solves < full.diagnostics.eigen_solves, "{:?}", cut.diagnostics);
    let below: Vec<_> = full.flutter.iter().filter(|f| f.q < q_stop).collect();
    // Half the solves reach past the flutter onset near V = 2.18 (q = 2.38): the test sees a crossing kept.
    assert!(!below.is_empty(), "stopped at q = {q_stop}, before every crossing");
    assert_eq!(cut.flutter.iter().collect::<Vec<_>>(), below);
}

/// At a density of 10⁻³⁰⁰ the aerodynamic forces are nothing, and the p-k roots are the
/// in-vacuo roots. The fighter wing's free roll mode has a root and a whole row of `T(p)` of
/// the order of `q`, about 10⁻²⁹⁶ here: the Newton iteration's pivot search squared them to
/// 0 and failed at every step, and the robust tier then spent the 1,000,000-solve budget
/// (4.5 minutes). The reference is the same sweep at 10⁻¹² kg/m³, which the iteration always
/// solved: the aerodynamic terms there move the roots by about 10⁻¹² of their size, so the two
/// agree to 1e-9 of the largest root.
#[test]
fn a_vanishing_density_gives_the_in_vacuo_roots_without_the_robust_tier() {
    let model = Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
    let solve = |density: f64| {
        let sweep = Sweep::Velocity { density, v_min: 100.0, v_max: 400.0 };
        pk_flutter(&model, sweep, &PkSettings { max_eigen_solves: Some(1000), ..PkSettings::default() }).unwrap()
    };
    let (tiny, small) = (solve(1e-300), solve(1e-12));
    for r in [&tiny, &small] {
        assert_eq!(r.status, Status::Converged, "{:?}", r.diagnostics);
        assert_eq!(r.diagnostics.robust_points, 0, "{:?}", r.diagnostics);
        assert!(r.flutter.is_empty() && r.divergence.is_empty());
    }
    let largest = small.branches.iter().flat_map(|b| &b.points).map(|p| p.eigenvalue.norm()).fold(0.0, f64::max);
    for (a, b) in tiny.branches.iter().zip(&small.branches) {
        assert_eq!(a.label, b.label);
        assert_eq!(a.points.len(), b.points.len(), "{}", a.label);
        for (x, y) in a.points.iter().zip(&b.points) {
            assert!((x.eigenvalue - y.eigenvalue).norm() <= 1e-9 * largest, "{} at V = {}", a.label, x.velocity);
        }
    }
}
