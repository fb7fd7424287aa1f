//! theory.md identities 3–6 of the reduction, the reduced partition, the closed loop of a
//! truncated model, and the error cases.
#![allow(non_snake_case)]

mod common;

use asero_flutter::eigen::{Vectors, system_roots};
use asero_reduce::{Method, ReduceError, ReducedFamily, ReductionSpec, Selection, Split, reduce, reduce_modes};
use asero_statespace::{FlightCondition, Input, Output, StateSpace};
use common::*;
use faer::{Mat, c64};

const METHODS: [Method; 3] = [Method::Truncation, Method::StaticResidualization, Method::DynamicResidualization];

#[test]
fn no_modes_eliminated_returns_the_full_model_exactly() {
    for full in [ase_system(), goland_system()] {
        for m in METHODS {
            let red = reduce_modes(&full, &[], m).unwrap();
            // Exact: nothing is computed when n_e = 0.
            assert_same_system(&red, &full, 0.0, &format!("{m:?}"));
            assert_eq!(red.partition, full.partition);
        }
    }
}

#[test]
fn truncation_equals_deleting_rows_and_columns() {
    for (full, elim) in [(goland_system(), vec![1, 4, 5]), (ase_system(), vec![0])] {
        let red = reduce_modes(&full, &elim, Method::Truncation).unwrap();
        let split = Split::new(&full, &elim).unwrap();
        // Exact: F = G = G_w = H = 0 adds exact zeros.
        assert_same_system(&red, &deleted(&full, &split), 0.0, "truncation");
        assert_eq!(red.n_states(), full.n_states() - 2 * elim.len());
    }
}

#[test]
fn reduced_partition_drops_and_renumbers_the_eliminated_modes() {
    let full = goland_system();
    for m in METHODS {
        let red = reduce_modes(&full, &[1, 4], m).unwrap();
        let p = &red.partition;
        assert_eq!(p.n_states(), red.n_states());
        let kept: Vec<usize> = p.modes.iter().map(|s| s.model_index).collect();
        assert_eq!(kept, vec![0, 2, 3, 5]);
        let names: Vec<&str> = full.partition.modes.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(p.eliminated, vec![names[1].to_string(), names[4].to_string()]);
        for (i, s) in p.modes.iter().enumerate() {
            assert_eq!(s.name, names[s.model_index]);
            assert_eq!((s.displacement, s.velocity), (i, kept.len() + i));
            // The ξ rows stay ξ̇ = ξ̇ for every method (A_re is zero in the ξ_r rows).
            assert_eq!(red.A[(s.displacement, s.velocity)], 1.0);
        }
        for (a, b) in p.blocks.iter().zip(&full.partition.blocks).skip(2) {
            assert_eq!(a.len, b.len, "{:?} keeps its length", a.kind);
        }
    }
}

fn steady(sys: &StateSpace, input: Input, output: Output) -> Mat<c64> {
    sys.frequency_response(c64::new(0.0, 0.0), input, output).expect("no root at s = 0 below divergence")
}

fn assert_close_c(a: &Mat<c64>, b: &Mat<c64>, tol: f64, what: &str) {
    let scale = (0..b.nrows())
        .flat_map(|i| (0..b.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| b[(i, j)].norm())
        .fold(0.0, f64::max);
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let d = (a[(i, j)] - b[(i, j)]).norm();
            assert!(d <= tol * scale, "{what}[{i}][{j}]: {:?} vs {:?}", a[(i, j)], b[(i, j)]);
        }
    }
}

#[test]
fn static_and_dynamic_residualization_keep_the_steady_state_response() {
    // At s = 0 every derivative vanishes, so both residualizations satisfy the eliminated
    // equations exactly: H(0) = −C A⁻¹ B + D is unchanged. Tolerance 1e-9: two LU solves
    // of matrices with condition numbers up to ~1e5 (stiffness vs. lag-root scales).
    let full = ase_system();
    for m in [Method::StaticResidualization, Method::DynamicResidualization] {
        for elim in [vec![0], vec![1]] {
            let red = reduce_modes(&full, &elim, m).unwrap();
            for input in [Input::Control, Input::Gust] {
                // The sensors (pitch rate, acceleration) read zero at s = 0, so they are
                // compared with a floor of 1e-9 of the retained displacements' response.
                let modes = steady(&full, input, Output::Modes);
                let what = format!("{m:?} eliminating {elim:?}, {input:?}");
                let retained = steady(&red, input, Output::Modes);
                let kept: Vec<usize> = (0..2).filter(|i| !elim.contains(i)).collect();
                let full_kept = Mat::<c64>::from_fn(kept.len(), modes.ncols(), |i, j| modes[(kept[i], j)]);
                assert_close_c(&retained, &full_kept, 1e-9, &format!("{what} -> modes"));
                let (ys, yf) = (steady(&red, input, Output::Sensors), steady(&full, input, Output::Sensors));
                let floor = (0..modes.nrows()).map(|i| modes[(i, 0)].norm()).fold(0.0, f64::max);
                for i in 0..ys.nrows() {
                    assert!(
                        (ys[(i, 0)] - yf[(i, 0)]).norm() <= 1e-9 * (yf[(i, 0)].norm() + floor),
                        "{what} -> sensor {i}"
                    );
                }
            }
        }
    }
    // Truncation does not keep it (a check that the test can fail).
    let tr = reduce_modes(&full, &[1], Method::Truncation).unwrap();
    let (a, b) = (steady(&tr, Input::Control, Output::Modes), steady(&full, Input::Control, Output::Modes));
    assert!((a[(0, 0)] - b[(0, 0)]).norm() > 1e-3 * b[(0, 0)].norm());
}

fn extras() -> Vec<Extra> {
    vec![
        Extra { name: "decoupled 1", m: 2.0, c: 3.0, k: 2.0 * 2000.0_f64.powi(2) },
        Extra { name: "decoupled 2", m: 0.5, c: 1.0, k: 0.5 * 3000.0_f64.powi(2) },
    ]
}

#[test]
fn decoupled_eliminated_modes_leave_the_retained_subsystem_exact() {
    for base in [ase_system(), goland_system()] {
        let full = with_decoupled_modes(&base, &extras());
        for m in METHODS {
            // By name, and as the two highest-frequency modes (2000 and 3000 rad/s).
            for sel in [Selection::Names(vec!["decoupled 2".into(), "decoupled 1".into()]), Selection::Highest(2)] {
                let red = reduce(&full, &ReductionSpec { method: m, eliminate: sel }).unwrap();
                // Exact: every coupling block that enters F, G, G_w, H, A_re, C_e is an
                // exact zero, so the corrections are exact zeros.
                assert_same_system(&red, &base, 0.0, &format!("{m:?}"));
                assert_eq!(red.partition.modes, base.partition.modes);
                assert_eq!(red.partition.eliminated, vec!["decoupled 1".to_string(), "decoupled 2".to_string()]);
            }
        }
    }
}

fn sorted_roots(sys: &StateSpace) -> Vec<c64> {
    let mut v = system_roots(&sys.Z, &sys.A, Vectors::None).expect("finite system").values;
    v.sort_by(|a, b| a.im.total_cmp(&b.im).then(a.re.total_cmp(&b.re)));
    v
}

#[test]
fn closing_the_loop_after_truncation_gives_the_truncated_closed_loop_roots() {
    let full = ase_system();
    let gains = full.gains_from_list(&[0.05, -0.002]).unwrap();
    for elim in [vec![0], vec![1]] {
        let reduced_then_closed = reduce_modes(&full, &elim, Method::Truncation).unwrap().closed_loop(&gains).unwrap();
        let split = Split::new(&full, &elim).unwrap();
        let closed_then_truncated = deleted(&full.closed_loop(&gains).unwrap(), &split);
        let (a, b) = (sorted_roots(&reduced_then_closed), sorted_roots(&closed_then_truncated));
        assert_eq!(a.len(), b.len());
        // The two state matrices are the same sums of the same products, so the roots
        // agree to round-off of the eigensolver (1e-10 relative to |λ|).
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).norm() <= 1e-10 * y.norm().max(1.0), "{x:?} vs {y:?}");
        }
    }
}

#[test]
fn dynamic_residualization_has_feedthrough_and_closes_with_eq_25() {
    let full = ase_system();
    let red = reduce_modes(&full, &[1], Method::DynamicResidualization).unwrap();
    let dmax = (0..red.D.nrows()).map(|i| red.D[(i, 0)].abs()).fold(0.0, f64::max);
    assert!(dmax > 0.0, "G ≠ 0 gives D̃ ≠ 0");
    let stat = reduce_modes(&full, &[1], Method::StaticResidualization).unwrap();
    // Static residualization: G = 0 and H Z̃⁻¹ B̃ = 0 (B̃ lives in the actuator rows), so D̃ = 0.
    assert!((0..stat.D.nrows()).all(|i| stat.D[(i, 0)].abs() <= 1e-14 * dmax.max(1.0)));
    let gains = full.gains_from_list(&[0.05, -0.002]).unwrap();
    assert!(red.closed_loop(&gains).is_ok());
}

#[test]
fn bad_selections_are_clear_errors() {
    let full = goland_system();
    let spec = |eliminate| ReductionSpec { method: Method::Truncation, eliminate };
    match reduce(&full, &spec(Selection::Names(vec!["no such mode".into()]))) {
        Err(ReduceError::UnknownMode { name, .. }) => assert_eq!(name, "no such mode"),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        reduce(&full, &spec(Selection::Indices(vec![6]))),
        Err(ReduceError::IndexOutOfRange { index: 6, .. })
    ));
    assert!(matches!(
        reduce(&full, &spec(Selection::Indices((0..6).collect()))),
        Err(ReduceError::AllModesEliminated { n_modes: 6 })
    ));
    assert!(matches!(reduce(&full, &spec(Selection::Highest(6))), Err(ReduceError::AllModesEliminated { .. })));
    // A mode already eliminated is no longer there.
    let red = reduce_modes(&full, &[5], Method::Truncation).unwrap();
    assert!(matches!(reduce_modes(&red, &[5], Method::Truncation), Err(ReduceError::IndexOutOfRange { index: 5, .. })));
    let msg = reduce(&full, &spec(Selection::Names(vec!["x".into()]))).unwrap_err().to_string();
    assert!(msg.contains("unknown mode 'x'"), "{msg}");
}

#[test]
fn rigid_body_modes_can_be_truncated_but_not_residualized() {
    let base = goland_system();
    let full = with_decoupled_modes(&base, &[Extra { name: "rigid plunge", m: 1.0, c: 0.0, k: 0.0 }]);
    let elim = Selection::Names(vec!["rigid plunge".into()]);
    let tr = reduce(&full, &ReductionSpec { method: Method::Truncation, eliminate: elim.clone() }).unwrap();
    assert_same_system(&tr, &base, 0.0, "truncated rigid mode");
    for m in [Method::StaticResidualization, Method::DynamicResidualization] {
        match reduce(&full, &ReductionSpec { method: m, eliminate: elim.clone() }) {
            Err(e @ ReduceError::RigidBodyModes { .. }) => {
                let ReduceError::RigidBodyModes { ref modes, .. } = e else { unreachable!() };
                assert_eq!(modes, &vec!["rigid plunge".to_string()]);
                assert!(e.to_string().contains("rigid plunge"), "{e}");
            }
            other => panic!("{m:?}: {other:?}"),
        }
    }
    // Highest-frequency selection never picks a zero-stiffness mode first.
    let ix = Selection::Highest(1).resolve(&full).unwrap();
    assert_ne!(ix, vec![6]);
}

#[test]
fn reduced_family_matches_a_reduction_of_the_assembled_system() {
    let asm = assembler(&asero_aero::Samples::goland_wing());
    let spec = ReductionSpec { method: Method::DynamicResidualization, eliminate: Selection::Highest(2) };
    let fam = ReducedFamily::new(asm.clone(), spec.clone()).unwrap();
    let at_rest = asm.assemble(FlightCondition::new(0.0, 100.0).unwrap()).unwrap();
    let ix = spec.eliminate.resolve(&at_rest).unwrap();
    assert_eq!(fam.eliminated(100.0).unwrap(), ix);
    let flight = FlightCondition::from_density(1.225, 120.0).unwrap();
    let a = fam.system(flight).unwrap();
    let b = reduce_modes(&asm.assemble(flight).unwrap(), &ix, spec.method).unwrap();
    assert_same_system(&a, &b, 0.0, "family");
    assert!(matches!(
        ReducedFamily::new(asm, ReductionSpec { method: Method::Truncation, eliminate: Selection::Highest(6) }),
        Err(ReduceError::AllModesEliminated { .. })
    ));
}
