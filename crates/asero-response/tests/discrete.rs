//! The 1-cos gust response: exact discretization against a closed form, against
//! fine-step time marching of the gust-velocity input form, and the warnings.
#![allow(non_snake_case)]

mod common;

use asero_response::{OneMinusCosine, TimeSettings, TimeWarning, one_minus_cosine};
use asero_statespace::{GustInput, StateSpace};
use faer::Mat;

/// A one-state plant `ẋ = −a x + b0 w_g + b1 ẇ_g`, `y = x`, with the generator as its
/// gust states, built by hand: the closed form below is then the exact answer.
fn scalar_system(a: f64, b0: f64, b1: f64, gust: &OneMinusCosine, v: f64) -> StateSpace {
    let (asm, flight) = common::section();
    let template = gust.assemble(&asm, asero_statespace::FlightCondition::new(flight.q, v).unwrap(), 0).unwrap();
    let g = gust.generator(v);
    let n = 4;
    let mut A = Mat::<f64>::zeros(n, n);
    A[(0, 0)] = -a;
    for j in 0..3 {
        A[(0, 1 + j)] = b0 * g.C0[(0, j)] + b1 * g.C1[(0, j)];
        for i in 0..3 {
            A[(1 + i, 1 + j)] = g.A[(i, j)];
        }
    }
    let mut C = Mat::<f64>::zeros(1, n);
    C[(0, 0)] = 1.0;
    // No structural part: x sits in the aero block, the generator in the gust block.
    let partition = asero_statespace::Partition::standard(&[], 1, 0, 3);
    StateSpace {
        Z: Mat::identity(n, n),
        A,
        B: Mat::zeros(n, 0),
        Bw: Mat::zeros(n, 1),
        C,
        D: Mat::zeros(1, 0),
        Dw: Mat::zeros(1, 1),
        partition,
        inputs: vec![],
        gust_inputs: vec!["gust".into()],
        outputs: vec!["x".into()],
        flight: template.flight,
        gust_form: template.gust_form,
        loop_: template.loop_,
    }
}

/// `x(t)` of `ẋ + a x = b0 w + b1 ẇ`, `x(0) = 0`, `w = (U/2)(1 − cos Ωt)` on
/// `[0, T]`, then free decay: the responses to `1`, `cos Ωt` and `sin Ωt` are
/// `(1 − e^{−at})/a`, `(a cos Ωt + Ω sin Ωt − a e^{−at})/(a² + Ω²)` and
/// `(a sin Ωt − Ω cos Ωt + Ω e^{−at})/(a² + Ω²)`.
fn closed_form(a: f64, b0: f64, b1: f64, u: f64, w: f64, tg: f64, t: f64) -> f64 {
    let during = |t: f64| {
        let e = (-a * t).exp();
        let one = (1.0 - e) / a;
        let cos = (a * (w * t).cos() + w * (w * t).sin() - a * e) / (a * a + w * w);
        let sin = (a * (w * t).sin() - w * (w * t).cos() + w * e) / (a * a + w * w);
        0.5 * u * (b0 * (one - cos) + b1 * w * sin)
    };
    if t <= tg { during(t) } else { during(tg) * (-a * (t - tg)).exp() }
}

/// Exact discretization is exact at the samples: round-off only (1e-12 of the peak,
/// after ~1000 steps of a product with e^{MΔt}).
#[test]
fn scalar_plant_matches_the_closed_form() {
    let v = 100.0;
    for (a, b0, b1, h) in [(3.0, 1.0, 0.0, 30.0), (0.5, 0.2, 1.5, 100.0), (40.0, -2.0, 0.3, 9.0)] {
        let gust = OneMinusCosine::new(h, 7.0).unwrap();
        let sys = scalar_system(a, b0, b1, &gust, v);
        let r = one_minus_cosine(&sys, &gust, &TimeSettings { dt: Some(gust.duration(v) / 50.0), duration: Some(3.0) })
            .unwrap();
        let y = &r.values[0];
        let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (k, &t) in r.time.iter().enumerate() {
            let e = closed_form(a, b0, b1, 7.0, gust.frequency(v), gust.duration(v), t);
            assert!((y[k] - e).abs() < 1e-12 * peak, "a={a} t={t}: {} vs {e}", y[k]);
        }
    }
}

/// The whole ASE model: the generator-augmented system by exact discretization against
/// classical RK4 time marching of the gust-velocity input form (`w = {w_g, ẇ_g}` from
/// the analytic gust), an independent assembly and integrator. RK4 with h = Δt/8 has a
/// global error ~ (h|λ|max)⁴ ≈ 1e-7 of the peak here, hence 1e-6.
#[test]
fn ase_model_matches_fine_step_time_marching() {
    for (name, (asm, flight)) in [("section", common::section()), ("fighter", common::fighter())] {
        let gust = OneMinusCosine::new(25.0, 5.0).unwrap();
        let sys = gust.assemble(&asm, flight, 0).unwrap();
        let settings = TimeSettings { dt: None, duration: Some(1.5 * gust.duration(flight.velocity) + 0.3) };
        let r = one_minus_cosine(&sys, &gust, &settings).unwrap();
        let vel = asm.assemble_with(flight, &GustInput::Velocity).unwrap();
        let ex = asero_response::Explicit::new(&vel).unwrap();
        let n = ex.n_states();
        let v = flight.velocity;
        let rhs = |t: f64, x: &nalgebra::DVector<f64>| {
            let (w, wd) = gust.velocity(t, v);
            let mut dx = &ex.M * x;
            for i in 0..n {
                dx[i] += ex.Bw[(i, 0)] * w + ex.Bw[(i, 1)] * wd;
            }
            dx
        };
        let sub = 8;
        let h = r.dt / sub as f64;
        let mut x = nalgebra::DVector::<f64>::zeros(n);
        let no = ex.C.nrows();
        let mut worst: f64 = 0.0;
        let scale: Vec<f64> = r.values.iter().map(|y| y.iter().fold(0.0f64, |m, v| m.max(v.abs()))).collect();
        for k in 0..r.time.len() {
            let y = &ex.C * &x;
            for o in 0..no {
                let (wg, wgd) = gust.velocity(r.time[k], v);
                let yo = y[o] + ex.Dw[(o, 0)] * wg + ex.Dw[(o, 1)] * wgd;
                if scale[o] > 0.0 {
                    worst = worst.max((yo - r.values[o][k]).abs() / scale[o]);
                }
            }
            for s in 0..sub {
                let t = r.time[k] + s as f64 * h;
                let k1 = rhs(t, &x);
                let k2 = rhs(t + h / 2.0, &(&x + &k1 * (h / 2.0)));
                let k3 = rhs(t + h / 2.0, &(&x + &k2 * (h / 2.0)));
                let k4 = rhs(t + h, &(&x + &k3 * h));
                x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            }
        }
        assert!(worst < 1e-6, "{name}: worst relative difference {worst:.3e}");
    }
}

#[test]
fn bad_gusts_and_steps_are_errors_or_warnings() {
    for (h, u) in [(0.0, 1.0), (-5.0, 1.0), (f64::NAN, 1.0), (f64::INFINITY, 1.0), (10.0, 0.0), (10.0, f64::NAN)] {
        assert!(OneMinusCosine::new(h, u).is_err(), "H={h} U={u}");
    }
    let (asm, flight) = common::fighter();
    let gust = OneMinusCosine::new(30.0, 10.0).unwrap();
    let sys = gust.assemble(&asm, flight, 0).unwrap();
    for dt in [0.0, -1.0, f64::NAN] {
        assert!(one_minus_cosine(&sys, &gust, &TimeSettings { dt: Some(dt), duration: None }).is_err());
    }
    // A step of one gust length: exact samples, but far too coarse for the elastic modes.
    let r = one_minus_cosine(&sys, &gust, &TimeSettings { dt: Some(0.05), duration: Some(1.0) }).unwrap();
    assert!(r.warnings.iter().any(|w| matches!(w, TimeWarning::CoarseStep { .. })), "{:?}", r.warnings);
    // The default step: no coarse-step warning, nor a lengthened record.
    let r = one_minus_cosine(&sys, &gust, &TimeSettings::default()).unwrap();
    assert!(!r.warnings.iter().any(|w| matches!(w, TimeWarning::CoarseStep { .. })), "{:?}", r.warnings);
    assert!(!r.warnings.iter().any(|w| matches!(w, TimeWarning::Lengthened { .. })), "{:?}", r.warnings);
    // A record asked to end before the gust does is lengthened to the gust, and says so.
    let tg = gust.duration(flight.velocity);
    let r = one_minus_cosine(&sys, &gust, &TimeSettings { dt: None, duration: Some(1e-9) }).unwrap();
    let used = r.warnings.iter().find_map(|w| match w {
        TimeWarning::Lengthened { requested, used } if *requested == 1e-9 => Some(*used),
        _ => None,
    });
    // The gust ends on a step (the step is rounded down so that it does): to round-off.
    assert!(used.is_some_and(|u| (u / tg - 1.0).abs() < 1e-12), "{used:?} against 2H/V = {tg}: {:?}", r.warnings);
    assert!((r.time.last().copied().unwrap() / tg - 1.0).abs() < 1e-12);
    // The filtered form is not a 1-cos system.
    assert!(one_minus_cosine(&asm.assemble(flight).unwrap(), &gust, &TimeSettings::default()).is_err());
    // Beyond flutter the response grows: said so.
    let fast = asero_statespace::FlightCondition::from_density(1.225, 420.0).unwrap();
    let sys = gust.assemble(&asm, fast, 0).unwrap();
    let r = one_minus_cosine(&sys, &gust, &TimeSettings { dt: None, duration: Some(0.5) }).unwrap();
    assert!(r.warnings.iter().any(|w| matches!(w, TimeWarning::Unstable { .. })), "{:?}", r.warnings);
}
