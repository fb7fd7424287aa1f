//! Shared helpers of the reduction tests: sample systems, deletion of rows and columns,
//! decoupled-mode augmentation, matrix comparison.
#![allow(non_snake_case, dead_code)]

use asero_model::Model;
use asero_reduce::Split;
use asero_statespace::{Assembler, FlightCondition, Partition, StateSpace};
use faer::Mat;

/// The fit of a model with the default settings (minimum state, four lags).
pub fn assembler(model: &Model) -> Assembler {
    let fit = asero_rfa::fit_model(model, &asero_rfa::FitSettings::default()).expect("sample models fit");
    Assembler::new(model, &fit.approximation).expect("a model's own fit matches it")
}

/// The Edwards section with flap control, actuator, Dryden gust and two sensors, at a
/// flight condition well below its flutter pressure (stable, non-singular K̄).
pub fn ase_system() -> StateSpace {
    let asm = assembler(&asero_aero::Samples::typical_section_ase());
    asm.assemble(FlightCondition::from_density(1.225, 60.0).unwrap()).unwrap()
}

/// The six-mode Goland wing at a moderate speed.
pub fn goland_system() -> StateSpace {
    let asm = assembler(&asero_aero::Samples::goland_wing());
    asm.assemble(FlightCondition::from_density(1.225, 100.0).unwrap()).unwrap()
}

/// HA145B (ten modes, MSC Nastran example), read from the fixture.
pub fn ha145b() -> Model {
    Model::from_ron_str(include_str!("../../../fixtures/ha145b.ron")).expect("the fixture parses")
}

fn sub(m: &Mat<f64>, rows: &[usize], cols: &[usize]) -> Mat<f64> {
    Mat::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// The system with the rows and columns of `x_e` deleted (theory.md identity 4).
pub fn deleted(sys: &StateSpace, split: &Split) -> StateSpace {
    let r = &split.r;
    let all_u: Vec<usize> = (0..sys.B.ncols()).collect();
    let all_w: Vec<usize> = (0..sys.Bw.ncols()).collect();
    let all_y: Vec<usize> = (0..sys.C.nrows()).collect();
    StateSpace {
        Z: sub(&sys.Z, r, r),
        A: sub(&sys.A, r, r),
        B: sub(&sys.B, r, &all_u),
        Bw: sub(&sys.Bw, r, &all_w),
        C: sub(&sys.C, &all_y, r),
        ..sys.clone()
    }
}

/// `max |a − b| ≤ tol · max(max |b|, 1e-300)`, with a message naming the matrix.
pub fn assert_close(a: &Mat<f64>, b: &Mat<f64>, tol: f64, what: &str) {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "{what}: shapes");
    let scale = (0..b.nrows())
        .flat_map(|i| (0..b.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| b[(i, j)].abs())
        .fold(0.0, f64::max);
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            let d = (a[(i, j)] - b[(i, j)]).abs();
            assert!(
                d <= tol * scale.max(1e-300),
                "{what}[{i}][{j}]: {} vs {} (diff {d:e}, scale {scale:e})",
                a[(i, j)],
                b[(i, j)]
            );
        }
    }
}

/// All seven matrices equal within `tol` (relative to each matrix of `b`).
pub fn assert_same_system(a: &StateSpace, b: &StateSpace, tol: f64, what: &str) {
    for (name, x, y) in [
        ("Z", &a.Z, &b.Z),
        ("A", &a.A, &b.A),
        ("B", &a.B, &b.B),
        ("Bw", &a.Bw, &b.Bw),
        ("C", &a.C, &b.C),
        ("D", &a.D, &b.D),
        ("Dw", &a.Dw, &b.Dw),
    ] {
        assert_close(x, y, tol, &format!("{what}: {name}"));
    }
}

/// A decoupled mode: name, mass, damping, stiffness.
pub struct Extra {
    /// Mode name.
    pub name: &'static str,
    /// Generalized mass.
    pub m: f64,
    /// Generalized damping.
    pub c: f64,
    /// Generalized stiffness.
    pub k: f64,
}

/// `sys` with extra structural modes that have zero coupling in M, K, Q (no aerodynamic
/// rows or columns, no lag-state inputs) and zero sensor entries: the state space of such
/// a model, built directly (the mode's rows are `m ξ̈ = −c ξ̇ − k ξ`).
pub fn with_decoupled_modes(sys: &StateSpace, extra: &[Extra]) -> StateSpace {
    let ns = sys.partition.modes.len();
    let ne = extra.len();
    let nt = ns + ne;
    let n_old = sys.n_states();
    let n = n_old + 2 * ne;
    let map = |i: usize| {
        if i < ns {
            i
        } else if i < 2 * ns {
            i + ne
        } else {
            i + 2 * ne
        }
    };
    let mut Z = Mat::<f64>::zeros(n, n);
    let mut A = Mat::<f64>::zeros(n, n);
    for i in 0..n_old {
        for j in 0..n_old {
            Z[(map(i), map(j))] = sys.Z[(i, j)];
            A[(map(i), map(j))] = sys.A[(i, j)];
        }
    }
    for (k, e) in extra.iter().enumerate() {
        let (d, v) = (ns + k, nt + ns + k);
        Z[(d, d)] = 1.0;
        Z[(v, v)] = e.m;
        A[(d, v)] = 1.0;
        A[(v, d)] = -e.k;
        A[(v, v)] = -e.c;
    }
    let rows = |m: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, m.ncols());
        for i in 0..n_old {
            for j in 0..m.ncols() {
                out[(map(i), j)] = m[(i, j)];
            }
        }
        out
    };
    let mut C = Mat::<f64>::zeros(sys.C.nrows(), n);
    for i in 0..sys.C.nrows() {
        for j in 0..n_old {
            C[(i, map(j))] = sys.C[(i, j)];
        }
    }
    let mut names: Vec<(usize, String)> = sys.partition.modes.iter().map(|m| (m.model_index, m.name.clone())).collect();
    names.extend(extra.iter().enumerate().map(|(k, e)| (ns + k, e.name.to_string())));
    let len = |kind| sys.partition.block(kind).len;
    use asero_statespace::BlockKind::*;
    let partition = Partition::standard(&names, len(Aero), len(Control), len(Gust));
    StateSpace { Z, A, B: rows(&sys.B), Bw: rows(&sys.Bw), C, partition, ..sys.clone() }
}
