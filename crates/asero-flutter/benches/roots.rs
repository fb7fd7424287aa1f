//! Root extraction time against model size (the seed's Table 3 sizes and larger), and a
//! whole open-loop flutter solve of a 26-state model. Results: `benches/README.md`.

use asero_aero::{GustColumn, StripWing};
use asero_flutter::eigen::{SmallSolver, Vectors, set_eigenvalue_solver, system_roots};
use asero_flutter::{LocusSettings, Sweep, flutter_search};
use asero_rfa::{FitSettings, Roots, fit_model};
use asero_statespace::{Assembler, FlightCondition};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

mod common;
use common::synthetic;

/// The Goland wing by strip theory with `modes` Ritz modes and `lags` MS lags: a real
/// aeroelastic system of `2 · modes + lags` states.
fn goland(bending: usize, torsion: usize, lags: usize) -> Assembler {
    let wing =
        StripWing { bending_modes: bending, torsion_modes: torsion, gust: GustColumn::None, ..StripWing::goland() };
    let model = wing.model().expect("Goland settings are valid");
    let fit =
        fit_model(&model, &FitSettings { roots: Roots::Default { lags }, ..FitSettings::default() }).expect("fit");
    Assembler::new(&model, &fit.approximation).expect("assembly")
}

fn roots_vs_n(c: &mut Criterion) {
    let mut group = c.benchmark_group("roots");
    // The seed's Table 3 sizes from the Goland wing (bending, torsion Ritz modes, 4 lags:
    // n = 2 (b + t) + 4), then larger synthetic systems.
    let mut systems: Vec<(usize, faer::Mat<f64>, faer::Mat<f64>)> = Vec::new();
    for (b, t, n) in [(3, 3, 16), (6, 5, 26), (6, 6, 28), (9, 8, 38)] {
        let sys = goland(b, t, 4).assemble(FlightCondition::new(20.0, 400.0).unwrap()).unwrap();
        assert_eq!(sys.n_states(), n);
        systems.push((n, sys.Z, sys.A));
    }
    // The default model (the fighter wing: 11 modes, 6 lags, 4 third-order actuators, a
    // Dryden gust filter: 42 states) at its open-loop flutter point
    // (fixtures/expected/fighter-wing.json), as `asero ss fixtures/fighter-wing.ron --q Q
    // --velocity V --out fw.npz` exports it: `lapack_roots.py fw.npz` times LAPACK on the
    // same matrix (the sum of |A| printed by both identifies it).
    {
        let model = asero_model::Model::from_ron_str(include_str!("../../../fixtures/fighter-wing.ron")).unwrap();
        let fit = fit_model(&model, &FitSettings::default()).expect("fit");
        let asm = Assembler::new(&model, &fit.approximation).expect("assembly");
        let sys = asm.assemble(FlightCondition::new(56052.70018113192, 302.51382206541166).unwrap()).unwrap();
        let sum: f64 = (0..sys.A.nrows())
            .flat_map(|i| (0..sys.A.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| sys.A[(i, j)].abs())
            .sum();
        eprintln!("fighter wing at its flutter point: {} states, sum |A| = {sum:.12e}", sys.n_states());
        systems.push((sys.n_states(), sys.Z, sys.A));
    }
    for n in [100, 200, 250, 300] {
        let (z, a) = synthetic(n);
        systems.push((n, z, a));
    }
    // `ASERO_EXPORT_NPY=DIR`: each state matrix Z⁻¹A as DIR/roots-N.npy, for
    // `lapack_roots.py DIR/roots-*.npy` (LAPACK on the very matrices timed here).
    if let Some(dir) = std::env::var_os("ASERO_EXPORT_NPY") {
        for (n, z, a) in &systems {
            let s = asero_flutter::eigen::state_matrix(z, a);
            write_npy(&std::path::Path::new(&dir).join(format!("roots-{n}.npy")), &s);
        }
    }
    for (n, z, a) in &systems {
        group.bench_with_input(BenchmarkId::new("values", n), &(z, a), |bench, (z, a)| {
            bench.iter(|| system_roots(black_box(z), black_box(a), Vectors::None))
        });
        // The same with nalgebra's Schur form for the eigenvalues (the path before #17).
        set_eigenvalue_solver(SmallSolver::NalgebraSchur);
        group.bench_with_input(BenchmarkId::new("values_nalgebra_schur", n), &(z, a), |bench, (z, a)| {
            bench.iter(|| system_roots(black_box(z), black_box(a), Vectors::None))
        });
        set_eigenvalue_solver(SmallSolver::HouseholderHqr);
        group.bench_with_input(BenchmarkId::new("values_householder", n), &(z, a), |bench, (z, a)| {
            bench.iter(|| system_roots(black_box(z), black_box(a), Vectors::None))
        });
        set_eigenvalue_solver(SmallSolver::Hqr);
        group.bench_with_input(BenchmarkId::new("values+right", n), &(z, a), |bench, (z, a)| {
            bench.iter(|| system_roots(black_box(z), black_box(a), Vectors::Right))
        });
    }
    group.finish();
}

/// `m` as a NumPy `.npy` file (format 1.0, little-endian f64, C order).
fn write_npy(path: &std::path::Path, m: &faer::Mat<f64>) {
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({}, {}), }}", m.nrows(), m.ncols());
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            bytes.extend_from_slice(&m[(i, j)].to_le_bytes());
        }
    }
    std::fs::write(path, bytes).expect("write the .npy file");
}

fn flutter_26(c: &mut Criterion) {
    let asm = goland(6, 5, 4);
    let sweep = Sweep::Velocity { density: 0.002378, v_min: 100.0, v_max: 700.0 };
    let settings = LocusSettings::default();
    let r = flutter_search(&asm, sweep, &settings).unwrap();
    eprintln!(
        "26-state Goland: {} flutter point(s), first {:?}; {:?}",
        r.flutter.len(),
        r.flutter.first().map(|f| (f.velocity, f.omega)),
        r.diagnostics
    );
    c.bench_function("flutter_search/goland_26_states", |bench| {
        bench.iter(|| flutter_search(black_box(&asm), sweep, &settings).unwrap())
    });
}

/// The whole flutter solve (`flutter_search`, default settings, sea-level-like density 1,
/// V = 1 to 20: q up to 200) against size: the synthetic model of `m` modes and 8 lags,
/// 16 to 416 states (issue #17's scale item; table and plot in `benches/README.md`).
fn flutter_vs_n(c: &mut Criterion) {
    let mut g = c.benchmark_group("flutter_vs_n");
    g.sample_size(10);
    let sweep = Sweep::Velocity { density: 1.0, v_min: 1.0, v_max: 20.0 };
    let settings = LocusSettings::default();
    for m in [4, 8, 16, 32, 64, 128, 204] {
        let (model, approx) = common::synthetic_model(m, 8);
        let asm = Assembler::new(&model, &approx).expect("assembly");
        let r = flutter_search(&asm, sweep, &settings).unwrap();
        let n = 2 * m + 8;
        eprintln!(
            "{n} states: {} flutter point(s), first {:?}; {:?}",
            r.flutter.len(),
            r.flutter.first().map(|f| (f.velocity, f.omega, f.branch.clone())),
            r.diagnostics
        );
        g.bench_with_input(BenchmarkId::from_parameter(n), &asm, |bench, asm| {
            bench.iter(|| flutter_search(black_box(asm), sweep, &settings).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, roots_vs_n, flutter_26, flutter_vs_n);
criterion_main!(benches);
