//! The gust input forms of the assembly (`GustInput`): the gust-velocity form times the
//! shaping filter is the filtered form, and a given realization equal to the filter
//! reproduces the default assembly.

mod common;

use asero_statespace::filters::gust_filter;
use asero_statespace::{Assembler, FlightCondition, GustForm, GustInput, Input, Output, StateSpaceError};
use common::{Rng, fit, model};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

fn max_rel(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
    let scale = (0..b.nrows())
        .flat_map(|i| (0..b.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| b[(i, j)].norm())
        .fold(0.0, f64::max);
    (0..a.nrows())
        .flat_map(|i| (0..a.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| (a[(i, j)] - b[(i, j)]).norm())
        .fold(0.0, f64::max)
        / scale.max(1e-300)
}

/// `H_filtered(s) = [H_{w_g}(s) + s H_{ẇ_g}(s)] F(s)` with `F(s) = C0 (sI − A_f)⁻¹ B_f`
/// the Dryden filter's transfer function from noise to gust velocity: the two forms
/// differ only in where the filter sits (to round-off: 1e-10 of the largest entry, the
/// solves being of condition ~1e3 here).
#[test]
fn velocity_form_times_the_filter_is_the_filtered_form() {
    let mut rng = Rng(0x5eed_1234_abcd);
    for _ in 0..5 {
        let m = model(&mut rng);
        let f = fit(&m, 3, &mut rng);
        let asm = Assembler::new(&m, &f).unwrap();
        let flight = FlightCondition::new(1.3, 2.0).unwrap();
        let filtered = asm.assemble(flight).unwrap();
        let velocity = asm.assemble_with(flight, &GustInput::Velocity).unwrap();
        assert_eq!(velocity.gust_form, GustForm::Velocity);
        assert_eq!(
            velocity.gust_inputs,
            ["dryden.w_g", "dryden.w_g_dot", "unfiltered.w_g", "unfiltered.w_g_dot"].map(String::from)
        );
        assert_eq!(velocity.n_states() + 2, filtered.n_states(), "no gust states in the velocity form");
        let r = gust_filter(m.gusts[0].filter.as_ref().unwrap(), flight.velocity);
        for w in [0.05, 0.7, 3.0, 20.0] {
            let s = c64::new(0.0, w);
            let n = r.order();
            let sa = Mat::<c64>::from_fn(
                n,
                n,
                |i, j| if i == j { s } else { c64::new(0.0, 0.0) } - c64::new(r.A[(i, j)], 0.0),
            );
            let b = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(r.B[(i, 0)], 0.0));
            let x = sa.partial_piv_lu().solve(&b);
            let fs: c64 = (0..n).map(|j| c64::new(r.C0[(0, j)], 0.0) * x[(j, 0)]).sum();
            for out in [Output::Sensors, Output::Modes] {
                let hf = filtered.frequency_response(s, Input::Gust, out).unwrap();
                let hv = velocity.frequency_response(s, Input::Gust, out).unwrap();
                let combined = Mat::<c64>::from_fn(hv.nrows(), 1, |i, _| (hv[(i, 0)] + s * hv[(i, 1)]) * fs);
                let expect = Mat::<c64>::from_fn(hf.nrows(), 1, |i, _| hf[(i, 0)]);
                let d = max_rel(&combined, &expect);
                assert!(d < 1e-10, "ω = {w}, {out:?}: relative difference {d:.3e}");
            }
        }
    }
}

/// The Dryden filter given as a realization assembles the very matrices of the default.
#[test]
fn given_filter_realization_is_the_default_assembly() {
    let mut rng = Rng(0xfeed_0042);
    let m = model(&mut rng);
    let f = fit(&m, 2, &mut rng);
    let asm = Assembler::new(&m, &f).unwrap();
    let flight = FlightCondition::new(0.8, 3.0).unwrap();
    let a = asm.assemble(flight).unwrap();
    let r = gust_filter(m.gusts[0].filter.as_ref().unwrap(), flight.velocity);
    let b = asm.assemble_with(flight, &GustInput::Realizations(vec![(0, r)])).unwrap();
    assert_eq!(b.gust_form, GustForm::Given);
    for (x, y) in [(&a.Z, &b.Z), (&a.A, &b.A), (&a.Bw, &b.Bw), (&a.C, &b.C), (&a.Dw, &b.Dw)] {
        assert_eq!(x, y);
    }
}

#[test]
fn bad_realizations_are_errors() {
    let mut rng = Rng(7);
    let m = model(&mut rng);
    let f = fit(&m, 2, &mut rng);
    let asm = Assembler::new(&m, &f).unwrap();
    let flight = FlightCondition::new(0.8, 3.0).unwrap();
    let r = gust_filter(m.gusts[0].filter.as_ref().unwrap(), flight.velocity);
    for given in [vec![(2, r.clone())], vec![(0, r.clone()), (0, r.clone())]] {
        let e = asm.assemble_with(flight, &GustInput::Realizations(given)).unwrap_err();
        assert!(matches!(e, StateSpaceError::GustRealization { .. }), "{e}");
    }
    let mut bad = r.clone();
    bad.C0 = Mat::zeros(1, 5);
    let e = asm.assemble_with(flight, &GustInput::Realizations(vec![(1, bad)])).unwrap_err();
    assert!(e.to_string().contains("gust column 1"), "{e}");
}
