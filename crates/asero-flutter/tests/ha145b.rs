//! MSC Nastran's aeroelastic example HA145B (the BAH jet transport wing, real
//! doublet-lattice data, `fixtures/op4/ha145b.op4` imported to `fixtures/ha145b.ron`):
//! the state-space flutter speed with a minimum-state fit agrees with the p-k method on
//! the tabulated matrices within the fit's error; the V-g-f tables of the p-k and state-space
//! methods agree at the tabulated `k` within it, and the p-k and k flutter points within
//! 0.1 % (issue #16's acceptance).

use asero_flutter::pk::{PkSettings, pk_flutter};
use asero_flutter::{LocusSettings, Sweep, flutter_search};
use asero_rfa::{FitSettings, Roots, fit_model};
use asero_statespace::Assembler;

const RHO: f64 = 1.1468e-7; // sea level, lbf s² / in⁴ (the deck's reference density)

#[test]
fn state_space_and_pk_flutter_of_ha145b_agree_within_the_fit_error() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let sweep = Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let p = &pk.flutter[0];
    for lags in [4, 6] {
        let fit = fit_model(&model, &FitSettings { roots: Roots::Default { lags }, ..FitSettings::default() }).unwrap();
        let e = fit.report.errors.normalized_error;
        let asm = Assembler::new(&model, &fit.approximation).unwrap();
        let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
        let s = &ss.flutter[0];
        eprintln!(
            "HA145B, {lags} lags (fit error {e:.3e}): state space V_f = {:.1} in/s, omega = {:.3}; p-k V_f = {:.1}, omega = {:.3}",
            s.velocity, s.omega, p.velocity, p.omega
        );
        assert_eq!(s.branch, p.branch, "the same mode flutters");
        // The flutter speed moves by about the fit's normalized error times the
        // sensitivity of the flutter determinant to Q (order a few here, with seven
        // tabulated k from 1e-6 to 1 and a cubic spline between them on the p-k side):
        // 10 e bounds it.
        let tol = 10.0 * e;
        assert!(
            (s.velocity / p.velocity - 1.0).abs() < tol,
            "{lags} lags: V_f {} vs {} (tolerance {tol:.3})",
            s.velocity,
            p.velocity
        );
        assert!((s.omega / p.omega - 1.0).abs() < tol, "{lags} lags: omega_f {} vs {}", s.omega, p.omega);
    }
}

/// Issue #16's acceptance, first half: on HA145B the p-k V-g-f table agrees with the
/// state-space table at the tabulated `k` within the fit's own error.
///
/// Each structural branch of the p-k table is interpolated (linearly, between two plain
/// rows) to the speed where its `k` equals a tabulated `k_l`, and the state-space table's
/// branch of the same name to that speed. There the p-k method sees the table itself, the
/// state-space model the fit, so the two roots differ by the fit's error near `k_l` times
/// the share of the aerodynamic force in the root, at most about one:
/// `|Δp| / ω ≲ e_l`, with `e_l` the fit's reported `error_per_k` at `k_l` or its
/// neighbours (the largest of the three: a damped root sees `Q̃` off the axis, between
/// the tables). Hence `|Δf| / f ≤ e_l` and `|Δg| ≤ 2 e_l` (`g = 2 Re p / ω`).
///
/// Rows with `|g| > G_LIGHT` are left out: the p-k method is exact for harmonic motion
/// only (it evaluates `Q` at the real `k = ω b / V`, the state space `Q̃` at `p b / V`), and
/// its damping is off by a term of first order in `g` besides the fit's error (HA145B's
/// `mode 1` at `k = 0.05`, `g = −1.09`: 5e-2 with either fit).
#[test]
fn pk_and_state_space_vgf_tables_of_ha145b_agree_at_the_tabulated_k_within_the_fit_error() {
    use asero_flutter::vgf::{VgfPoint, VgfTable};
    /// Lightly damped: a damping ratio of 5 % or less, the range a V-g table is read for.
    const G_LIGHT: f64 = 0.1;
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let sweep = Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 };
    let pk = VgfTable::from_pk(&pk_flutter(&model, sweep, &PkSettings::default()).unwrap(), &model, None);
    let tables: Vec<f64> = model.aero.tables.iter().map(|t| t.k).collect();
    // `y` interpolated linearly between two rows, a fraction `t` of the way from `a` to `b`.
    let lerp = |a: &VgfPoint, b: &VgfPoint, t: f64, y: fn(&VgfPoint) -> f64| y(a) + t * (y(b) - y(a));
    for lags in [4, 6] {
        let fit = fit_model(&model, &FitSettings { roots: Roots::Default { lags }, ..FitSettings::default() }).unwrap();
        let e_k = &fit.report.errors.error_per_k;
        let asm = Assembler::new(&model, &fit.approximation).unwrap();
        // A locus five times as dense as the default (steps of 1 % of the range, the p-k
        // grid's), so that interpolating it adds little to the comparison.
        let settings = LocusSettings { max_step_fraction: 0.01, ..LocusSettings::default() };
        let ss = VgfTable::from_search(&flutter_search(&asm, sweep, &settings).unwrap(), &model, None);
        let mut compared = Vec::new();
        for b in &pk.branches {
            let s = ss.branches.iter().find(|s| s.branch == b.branch).expect("the same structural branches");
            for (l, &kl) in tables.iter().enumerate() {
                let e = e_k[l.saturating_sub(1)..=(l + 1).min(tables.len() - 1)].iter().copied().fold(0.0, f64::max);
                for w in b.points.windows(2) {
                    let (a, c) = (&w[0], &w[1]);
                    let plain = a.note.is_none() && c.note.is_none() && a.g.is_some() && c.g.is_some();
                    if !plain || (a.k - kl) * (c.k - kl) > 0.0 || a.k == c.k {
                        continue;
                    }
                    let t = (kl - a.k) / (c.k - a.k);
                    let (v, g_pk, f_pk) =
                        (lerp(a, c, t, |p| p.velocity), lerp(a, c, t, |p| p.g.unwrap()), lerp(a, c, t, |p| p.hz));
                    if g_pk.abs() > G_LIGHT {
                        continue;
                    }
                    let sw = s.points.windows(2).find(|w| w[0].velocity <= v && v <= w[1].velocity).unwrap();
                    let u = (v - sw[0].velocity) / (sw[1].velocity - sw[0].velocity);
                    let g_ss = lerp(&sw[0], &sw[1], u, |p| p.g.expect("an oscillatory state-space root"));
                    let f_ss = lerp(&sw[0], &sw[1], u, |p| p.hz);
                    eprintln!(
                        "{lags} lags, {} at k = {kl} (V = {v:.1} in/s): g {g_pk:+.5} (p-k) {g_ss:+.5} (ss), \
                         f {f_pk:.5} Hz, df/f = {:+.2e}, e = {e:.2e}",
                        b.branch,
                        f_ss / f_pk - 1.0
                    );
                    assert!(
                        (g_ss - g_pk).abs() <= 2.0 * e,
                        "{lags} lags, {} at k = {kl}: g {g_ss} vs {g_pk}",
                        b.branch
                    );
                    assert!(
                        (f_ss / f_pk - 1.0).abs() <= e,
                        "{lags} lags, {} at k = {kl}: f {f_ss} vs {f_pk}",
                        b.branch
                    );
                    compared.push(b.branch.clone());
                }
            }
        }
        // Not a vacuous comparison: most structural modes meet a tabulated k lightly damped.
        compared.dedup();
        assert!(compared.len() >= 6, "{lags} lags: compared only {compared:?}");
    }
}

/// Issue #16's acceptance, second half: the flutter point of the p-k method agrees with
/// the k method's within 0.1 % (both solve the same equations at `g = 0` on the same
/// spline of the table: they differ by their iterations' tolerances only), and each lies
/// between the two rows of its V-g-f table where `g` changes sign.
#[test]
fn pk_and_k_flutter_points_of_ha145b_agree_and_lie_where_their_tables_change_sign() {
    use asero_flutter::kmethod::{KSettings, k_method};
    use asero_flutter::vgf::{VgfPoint, VgfTable};
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let sweep = Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 };
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let k = k_method(&model, sweep, &KSettings::default()).unwrap();
    let (p, q) = (&pk.flutter[0], &k.flutter[0]);
    assert_eq!(p.branch, q.branch);
    // The k grid takes the high modes to speeds far above the range (1e9 in/s), where
    // their tracking has ambiguous steps: counted apart, not listed, not flagging the status
    // (before, they flagged every HA145B k solution); the listed steps all meet the range.
    assert!(k.diagnostics.ambiguous_steps_outside_range > 0, "{:?}", k.diagnostics);
    let listed = k.ambiguous_steps();
    assert!(listed.iter().all(|a| a.velocity_from.min(a.velocity_to) <= 20000.0), "{listed:?}");
    assert_eq!(k.status == asero_model::Status::Flagged, k.diagnostics.ambiguous_steps > 0);
    for (what, a, b) in [("V", p.velocity, q.velocity), ("omega", p.omega, q.omega), ("q", p.q, q.q)] {
        assert!((a / b - 1.0).abs() < 1e-3, "{what}: p-k {a}, k {b}");
    }
    let brackets = |points: &[VgfPoint], v: f64| {
        points.windows(2).any(|w| {
            let (lo, hi) = (w[0].velocity.min(w[1].velocity), w[0].velocity.max(w[1].velocity));
            (lo..=hi).contains(&v) && w[0].g.unwrap() * w[1].g.unwrap() <= 0.0
        })
    };
    let t = VgfTable::from_pk(&pk, &model, None);
    let b = t.branches.iter().find(|b| b.branch == p.branch).unwrap();
    assert!(brackets(&b.points, p.velocity), "the p-k table's g changes sign at V_f");
    let t = VgfTable::from_k(&k, &model, None);
    let b = t.branches.iter().find(|b| b.branch == q.branch).unwrap();
    assert!(brackets(&b.points, q.velocity), "the k table's g changes sign at V_f");
}

/// Issue #17: the p-k continuation (Newton on each branch's eigenpair) against the full
/// eigen-solve with all roots assigned to all branches, on HA145B over 161 speeds. Both
/// converge each point's `k` to `k_tolerance = 1e-12`; a root moves with `k` by at most
/// `|dp/dk| Δk`, so at the grid speeds (both methods' solutions contain them) the roots
/// agree to about 1e-12 relative: 1e-9 leaves room for the ill-conditioned roots where
/// mode 1's pair meets the real axis (their eigenvalue condition number is large, and
/// the two methods reach them from different predictions). The flutter points are
/// refined to 1e-12 in V by both. The continuation's solution is clean: no point left
/// unconverged, no ambiguous step; the high modes' points above the table at low speed are
/// reported once per branch.
#[test]
fn pk_continuation_matches_the_full_eigen_solve_on_ha145b() {
    use asero_flutter::pk::{PkSolver, PointStatus};
    use asero_model::Status;
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let sweep = Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 };
    let fast = pk_flutter(&model, sweep, &PkSettings { steps: 160, ..PkSettings::default() }).unwrap();
    let full =
        pk_flutter(&model, sweep, &PkSettings { steps: 160, solver: PkSolver::FullEigen, ..PkSettings::default() })
            .unwrap();
    eprintln!("continuation {:?}\nfull eigen   {:?}", fast.diagnostics, full.diagnostics);
    assert_eq!(fast.status, Status::Converged, "{:?}", fast.diagnostics);
    assert_eq!((fast.diagnostics.not_converged, fast.diagnostics.ambiguous_steps), (0, 0));
    assert!(fast.diagnostics.robust_points * 50 < fast.branches.len() * 161, "{:?}", fast.diagnostics);
    assert_eq!(fast.flutter.len(), full.flutter.len());
    for (a, b) in fast.flutter.iter().zip(&full.flutter) {
        assert_eq!(a.branch, b.branch);
        assert!((a.velocity / b.velocity - 1.0).abs() < 1e-10, "{} vs {}", a.velocity, b.velocity);
        assert!((a.omega / b.omega - 1.0).abs() < 1e-9, "{} vs {}", a.omega, b.omega);
    }
    // The divergence of mode 1 (its pair splits on the real axis near 17,500 in/s; the
    // right root of the two reaches zero): found by both, at the same speed.
    assert_eq!(fast.divergence.len(), 1, "{:?}", fast.divergence);
    assert_eq!(fast.divergence.len(), full.divergence.len());
    for (a, b) in fast.divergence.iter().zip(&full.divergence) {
        assert_eq!(a.branch, b.branch);
        assert!((a.velocity / b.velocity - 1.0).abs() < 1e-10, "{} vs {}", a.velocity, b.velocity);
    }
    let grid: Vec<f64> = (0..=160).map(|i| 1000.0 + 19000.0 * i as f64 / 160.0).collect();
    let mut compared = 0;
    for (bf, bu) in fast.branches.iter().zip(&full.branches) {
        assert_eq!(bf.label, bu.label);
        let beyond = bf.points.iter().filter(|p| matches!(p.status, PointStatus::BeyondTable { .. })).count();
        let reported = fast.beyond_table.iter().find(|r| r.branch == bf.label).map_or(0, |r| r.points);
        assert_eq!(beyond, reported, "{}: beyond-table points reported once per branch", bf.label);
        for &v in &grid {
            let at = |pts: &[asero_flutter::pk::PkPoint]| {
                pts.iter().find(|p| (p.velocity - v).abs() <= 1e-9 * v).cloned().expect("grid speed in the solution")
            };
            let (pf, pu) = (at(&bf.points), at(&bu.points));
            if pf.status != PointStatus::Converged || pu.status != PointStatus::Converged {
                assert_eq!(
                    std::mem::discriminant(&pf.status),
                    std::mem::discriminant(&pu.status),
                    "{} at {v}",
                    bf.label
                );
                continue;
            }
            let d = (pf.eigenvalue - pu.eigenvalue).norm() / pu.eigenvalue.norm();
            assert!(d < 1e-9, "{} at V = {v}: {} vs {} ({d:.1e})", bf.label, pf.eigenvalue, pu.eigenvalue);
            compared += 1;
        }
    }
    assert!(compared > 900, "{compared} points compared");
}

/// Divergence is static: a real root at `p = 0` makes `K − q Q(0)` singular, whatever the
/// speed, so the fixed-speed p-k method must find mode 1's divergence at the same `q` as
/// the fixed-density one (`½ ρ V_D²`). At 20,000 in/s it went unreported: where mode 1's
/// pair met on the real axis the branch took the stable real root (the other, the one that
/// diverges, lay outside the prediction's reach), and once found, the refined root at
/// `p ≈ 3e-21 i` was called a flutter point at 5e-22 Hz.
#[test]
fn the_fixed_speed_pk_method_finds_the_static_divergence() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let speed =
        pk_flutter(&model, Sweep::Velocity { density: RHO, v_min: 1000.0, v_max: 20000.0 }, &PkSettings::default())
            .unwrap();
    let [reference] = speed.divergence.as_slice() else { panic!("one divergence: {:?}", speed.divergence) };
    let fixed = pk_flutter(
        &model,
        Sweep::DynamicPressure { velocity: 20000.0, q_min: 0.0, q_max: 80.0 },
        &PkSettings::default(),
    )
    .unwrap();
    let [d] = fixed.divergence.as_slice() else { panic!("one divergence: {:?}", fixed.divergence) };
    assert_eq!((d.branch.as_str(), d.direction), (reference.branch.as_str(), reference.direction));
    // Both refined to 1e-12 relative in their parameter (`refine_tolerance`); 1e-9 in q.
    assert!((d.q / reference.q - 1.0).abs() < 1e-9, "{} against {}", d.q, reference.q);
    assert!(fixed.flutter.iter().all(|f| f.omega > 1e-3), "no flutter point at zero frequency: {:?}", fixed.flutter);
}

/// A real root through infinity is no divergence. At 3000 in/s and q up to 30 psi the
/// fit's apparent mass makes `M̄_s = M_s + q (b/V)² A_s2` singular near q = 9.9 psi (the
/// density there is about 19 times sea level's): lag 6 jumps from −1e10 to +1.4e8 1/s, and
/// that was reported as the first divergence, before the static one at 22.4 psi that the
/// p-k method (the reference) finds at every speed.
#[test]
fn a_root_through_infinity_is_not_a_divergence() {
    let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).unwrap();
    let fit = fit_model(&model, &FitSettings::default()).unwrap();
    let asm = Assembler::new(&model, &fit.approximation).unwrap();
    let v = 3000.0;
    let sweep = Sweep::DynamicPressure { velocity: v, q_min: 0.0, q_max: 30.0 };
    let ss = flutter_search(&asm, sweep, &LocusSettings::default()).unwrap();
    let pk = pk_flutter(&model, sweep, &PkSettings::default()).unwrap();
    let [reference] = pk.divergence.as_slice() else { panic!("p-k: one divergence {:?}", pk.divergence) };
    let [d] = ss.divergence.as_slice() else { panic!("state space: one divergence {:?}", ss.divergence) };
    // Static divergence from the fit's A_s0 against p-k's Q(0): the fit's error at k = 0
    // (its normalized error is 4e-3; 1 % bounds it).
    assert!((d.q / reference.q - 1.0).abs() < 1e-2, "{} against p-k {}", d.q, reference.q);
    let [t] = ss.through_infinity.as_slice() else { panic!("one root through infinity: {:?}", ss.through_infinity) };
    assert!(t.q < d.q, "{t:?}");
    // Z = diag(I, M̄_s, I, ...): det Z = det M̄_s changes sign just below the reported q
    // (the first point past the singular one; the steps there are at the minimum size).
    let det = |q: f64| {
        let f = asero_statespace::FlightCondition::new(q, v).unwrap();
        asm.assemble(f).unwrap().Z.determinant()
    };
    assert!(det(t.q) * det(0.99 * t.q) < 0.0, "det Z: {} at q = {}, {} at 0.99 q", det(t.q), t.q, det(0.99 * t.q));
}
