//! The identities of the state-space assembly (theory.md, "Identities that must hold").

mod common;

use asero_model::{Actuator, GustFilter, SensorKind};
use asero_statespace::*;
use common::*;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use proptest::prelude::*;

fn cmat(rows: usize, cols: usize, f: impl Fn(usize, usize) -> c64) -> Mat<c64> {
    Mat::from_fn(rows, cols, f)
}

fn rel_diff(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
    let mut num: f64 = 0.0;
    let mut den: f64 = 0.0;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            num = num.max((a[(i, j)] - b[(i, j)]).norm());
            den = den.max(b[(i, j)].norm());
        }
    }
    // At q = 0 the gust response is exactly zero on both sides.
    if den == 0.0 { num } else { num / den }
}

/// Eq. (1) in the frequency domain, in the model file's sign, built directly from `Q̃(ik)`,
/// the actuator and gust-filter transfer functions and the sensor equation:
/// `(M s² + B s + K − q Q̃_s) ξ = (−M_c s² + q Q̃_c) δ + (q/V) Q̃_g w_g`.
/// Returns (ξ per u, y per u, ξ per w, y per w) for the actuated controls and filtered gusts.
fn frequency_domain(model: &asero_model::Model, fit: &RationalApproximation, q: f64, v: f64, k: f64) -> [Mat<c64>; 4] {
    let b = model.semichord;
    let s = c64::new(0.0, k * v / b);
    let ns = model.n_modes();
    let qt = fit.evaluate_at_k(k);
    let damping = model.damping_or_zero();
    let t = cmat(ns, ns, |i, j| model.mass[i][j] * s * s + damping[i][j] * s + model.stiffness[i][j] - q * qt[i][j]);
    let mc = model.control_mass_coupling();
    let mut rhs_u = Vec::new();
    for (j, c) in model.controls.iter().enumerate() {
        let Some(Actuator::ThirdOrder { a0, a1, a2 }) = c.actuator else { continue };
        let act = a0 / (s * s * s + a2 * s * s + a1 * s + a0);
        rhs_u.push((0..ns).map(|i| (-mc[i][j] * s * s + q * qt[i][ns + j]) * act).collect::<Vec<_>>());
    }
    let mut rhs_w = Vec::new();
    for (j, g) in model.gusts.iter().enumerate() {
        let Some(GustFilter::Dryden { sigma, scale_length }) = g.filter else { continue };
        let tau = scale_length / v;
        let h = sigma * tau.sqrt() * (1.0 + 3f64.sqrt() * tau * s) / ((1.0 + tau * s) * (1.0 + tau * s));
        let col = ns + model.n_controls() + j;
        rhs_w.push((0..ns).map(|i| q / v * qt[i][col] * h).collect::<Vec<_>>());
    }
    let lu = t.partial_piv_lu();
    let solve = |rhs: &Vec<Vec<c64>>| lu.solve(&cmat(ns, rhs.len(), |i, j| rhs[j][i]));
    let (xu, xw) = (solve(&rhs_u), solve(&rhs_w));
    let sensors = |x: &Mat<c64>| {
        cmat(model.sensors.len(), x.ncols(), |r, j| {
            let sen = &model.sensors[r];
            let factor = match sen.kind {
                SensorKind::AngularVelocity => s,
                SensorKind::Acceleration => s * s,
            };
            (0..ns).map(|i| sen.modal[i] * x[(i, j)]).sum::<c64>() * factor
        })
    };
    let (yu, yw) = (sensors(&xu), sensors(&xw));
    [xu, yu, xw, yw]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Identity 1: the state-space transfer functions at `s = i k V / b` equal Eq. (1) with
    /// `Q̃(ik)`, for controls, gusts and both sensor kinds. Tolerance 1e-10 relative: the
    /// two sides are different dense solves of well-conditioned systems of size ≤ 20,
    /// whose round-off is ~1e-14 times the condition number.
    #[test]
    fn state_space_equals_frequency_domain(seed in 1u64..u64::MAX, q in 0.0..5.0f64, v in 10.0..300.0f64, k in 0.01..1.5f64, na in 1usize..5) {
        let mut rng = Rng(seed);
        let model = model(&mut rng);
        let fit = fit(&model, na, &mut rng);
        let sys = assemble(&model, &fit, FlightCondition::new(q, v).unwrap()).unwrap();
        let s = c64::new(0.0, k * v / model.semichord);
        let [xu, yu, xw, yw] = frequency_domain(&model, &fit, q, v, k);
        let pairs = [
            (sys.frequency_response(s, Input::Control, Output::Modes).unwrap(), xu),
            (sys.frequency_response(s, Input::Control, Output::Sensors).unwrap(), yu),
            (sys.frequency_response(s, Input::Gust, Output::Modes).unwrap(), xw),
            (sys.frequency_response(s, Input::Gust, Output::Sensors).unwrap(), yw),
        ];
        for (i, (ss, fd)) in pairs.iter().enumerate() {
            prop_assert_eq!((ss.nrows(), ss.ncols()), (fd.nrows(), fd.ncols()));
            let e = rel_diff(ss, fd);
            prop_assert!(e < 1e-10, "pair {}: relative difference {:e}", i, e);
        }
    }
}

#[test]
fn sizes_and_partition_follow_the_model() {
    let mut rng = Rng(7);
    let model = model(&mut rng);
    let fit = fit(&model, 4, &mut rng);
    let sys = assemble(&model, &fit, FlightCondition::new(1.0, 50.0).unwrap()).unwrap();
    // 3 + 3 structural, 4 lags, 2 actuated surfaces × 3, one Dryden gust × 2.
    assert_eq!(sys.n_states(), 3 + 3 + 4 + 6 + 2);
    let names: Vec<_> = sys.partition.blocks.iter().map(|b| (b.kind.name(), b.start, b.len)).collect();
    assert_eq!(names, vec![("xi", 0, 3), ("xi_dot", 3, 3), ("x_a", 6, 4), ("x_c", 10, 6), ("x_g", 16, 2)]);
    assert_eq!(sys.inputs, vec!["c1", "c2"]);
    assert_eq!(sys.gust_inputs, vec!["dryden"]);
    assert_eq!(sys.outputs, vec!["rate", "acc"]);
    assert_eq!(sys.partition.modes[2].velocity, 5);
}

fn eigenvalues(sys: &StateSpace) -> Vec<c64> {
    let zinv = asero_statespace::linalg::inverse(&sys.Z).unwrap();
    let mut ev = (&zinv * &sys.A).eigenvalues().unwrap();
    ev.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    ev
}

/// With `q = 0` the roots are the structural roots `±i ω_n` (plus the damping), the lag
/// roots `V/b R`, the actuator poles and the gust-filter poles (double at `−V/L`).
#[test]
fn roots_at_zero_dynamic_pressure() {
    let mut rng = Rng(11);
    let mut model = model(&mut rng);
    model.damping = None;
    let fit = fit(&model, 3, &mut rng);
    let v = 80.0;
    let sys = assemble(&model, &fit, FlightCondition::new(0.0, v).unwrap()).unwrap();
    let mut expected: Vec<c64> = Vec::new();
    for w2 in asero_model::natural_frequencies_squared(&model) {
        expected.push(c64::new(0.0, w2.sqrt()));
        expected.push(c64::new(0.0, -w2.sqrt()));
    }
    expected.extend(fit.R.iter().map(|r| c64::new(r * v / model.semichord, 0.0)));
    for (a0, a1, a2) in [(8000.0, 1200.0, 40.0), (50000.0, 3900.0, 90.0)] {
        // roots of s³ + a2 s² + a1 s + a0 from the companion matrix
        let comp = Mat::from_fn(3, 3, |i, j| {
            if i == 0 {
                [-a2, -a1, -a0][j]
            } else if j + 1 == i {
                1.0
            } else {
                0.0
            }
        });
        expected.extend(comp.eigenvalues().unwrap());
    }
    expected.extend([c64::new(-v / 50.0, 0.0); 2]);
    expected.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    let got = eigenvalues(&sys);
    assert_eq!(got.len(), expected.len());
    for (g, e) in got.iter().zip(&expected) {
        // 1e-6 relative: the double gust pole is defective, so it splits by √ε ≈ 1e-8.
        assert!((g - e).norm() <= 1e-6 * e.norm().max(1.0), "{g} vs {e}");
    }
}

#[test]
fn zero_gain_closed_loop_is_the_open_loop() {
    let mut rng = Rng(3);
    let model = model(&mut rng);
    let fit = fit(&model, 2, &mut rng);
    let sys = assemble(&model, &fit, FlightCondition::new(2.0, 60.0).unwrap()).unwrap();
    let cl = sys.closed_loop(&Mat::zeros(2, 2)).unwrap();
    for (a, b) in [(&cl.A, &sys.A), (&cl.Bw, &sys.Bw), (&cl.B, &sys.B), (&cl.C, &sys.C), (&cl.Dw, &sys.Dw)] {
        assert_eq!(a, b);
    }
}

/// Eq. (25) with `D = 0` equals Eq. (14): `Ā = A + B G C`, `B̄_w = B_w + B G D_w`.
#[test]
fn eq25_without_feedthrough_is_eq14() {
    let mut rng = Rng(5);
    let model = model(&mut rng);
    let fit = fit(&model, 2, &mut rng);
    let sys = assemble(&model, &fit, FlightCondition::new(2.0, 60.0).unwrap()).unwrap();
    let g = sys.gains_from_list(&[0.1, -0.2, 0.05, 0.3]).unwrap();
    let cl = sys.closed_loop(&g).unwrap();
    let a14 = &sys.A + &sys.B * &g * &sys.C;
    let bw14 = &sys.Bw + &sys.B * &g * &sys.Dw;
    // Same products in a different association order: round-off only.
    assert!((&cl.A - &a14).norm_max() <= 1e-13 * a14.norm_max());
    assert!((&cl.Bw - &bw14).norm_max() <= 1e-13 * bw14.norm_max().max(1.0));
}

/// Eq. (25) with a feedthrough: the closed-loop transfer function from the external
/// command `r` to `y` is `(I − H G)⁻¹ H`, `H` the open-loop one, at any `s`.
#[test]
fn closed_loop_with_feedthrough_matches_the_loop_algebra() {
    let mut rng = Rng(9);
    let model = model(&mut rng);
    let fit = fit(&model, 2, &mut rng);
    let mut sys = assemble(&model, &fit, FlightCondition::new(1.0, 60.0).unwrap()).unwrap();
    sys.D = Mat::from_fn(2, 2, |i, j| 0.2 * rng.uniform() + if i == j { 0.1 } else { 0.0 });
    let g = sys.gains_from_list(&[0.3, -0.2, 0.1, 0.4]).unwrap();
    let cl = sys.closed_loop(&g).unwrap();
    let s = c64::new(-0.5, 7.0);
    let h = sys.frequency_response(s, Input::Control, Output::Sensors).unwrap();
    let gc = Mat::<c64>::from_fn(2, 2, |i, j| c64::new(g[(i, j)], 0.0));
    let i_hg = Mat::<c64>::identity(2, 2) - &h * &gc;
    let expected = i_hg.partial_piv_lu().solve(&h);
    let got = cl.frequency_response(s, Input::Control, Output::Sensors).unwrap();
    assert!(rel_diff(&got, &expected) < 1e-10, "{:e}", rel_diff(&got, &expected));
}

#[test]
fn dryden_output_variance_is_sigma_squared() {
    for (sigma, l, v) in [(1.0, 50.0, 100.0), (3.0, 1750.0, 800.0), (0.2, 10.0, 5.0)] {
        let r = filters::gust_filter(&GustFilter::Dryden { sigma, scale_length: l }, v);
        let var = filters::output_variance(&r);
        // Lyapunov solve of a 2×2 system: round-off ~1e-15; 1e-10 as the issue asks.
        assert!((var - sigma * sigma).abs() < 1e-10 * sigma * sigma, "{var} vs {}", sigma * sigma);
    }
}

#[test]
fn von_karman_filter_has_variance_sigma_squared_and_the_fit_shape() {
    let (sigma, l, v) = (2.0, 300.0, 150.0);
    let r = filters::gust_filter(&GustFilter::VonKarman { sigma, scale_length: l }, v);
    assert_eq!(r.order(), 3);
    assert!((filters::output_variance(&r) - sigma * sigma).abs() < 1e-10 * sigma * sigma);
    // The realization's transfer function is proportional to the published rational fit.
    let a = 1.339 * l / v;
    let tf = |s: c64| {
        let x = (Mat::<c64>::from_fn(3, 3, |i, j| if i == j { s } else { c64::new(0.0, 0.0) })
            - Mat::<c64>::from_fn(3, 3, |i, j| c64::new(r.A[(i, j)], 0.0)))
        .partial_piv_lu()
        .solve(Mat::<c64>::from_fn(3, 1, |i, _| c64::new(r.B[(i, 0)], 0.0)));
        (0..3).map(|j| r.C0[(0, j)] * x[(j, 0)]).sum::<c64>()
    };
    let fit = |s: c64| {
        let x = a * s;
        (1.0 + 2.7478 * x + 0.3398 * x * x) / (1.0 + 2.9958 * x + 1.9754 * x * x + 0.1539 * x * x * x)
    };
    let ratio0 = tf(c64::new(0.0, 0.3)) / fit(c64::new(0.0, 0.3));
    for w in [0.01, 1.0, 10.0] {
        let s = c64::new(0.0, w);
        assert!((tf(s) / fit(s) - ratio0).norm() < 1e-10 * ratio0.norm());
    }
}

#[test]
fn lyapunov_solution_satisfies_the_equation() {
    let a = Mat::from_fn(4, 4, |i, j| if i == j { -1.0 - i as f64 } else { 0.3 * ((i * 3 + j) as f64).sin() });
    let q = Mat::from_fn(4, 4, |i, j| if i == j { 1.0 } else { 0.1 });
    let p = filters::lyapunov(&a, &q);
    let r = &a * &p + &p * a.transpose() + &q;
    assert!(r.norm_max() < 1e-12);
}
