//! faer against the hand-written QR iteration for the eigenvalues of real non-symmetric
//! matrices (the measurement behind `eigen::HQR_MAX_N`; results in `benches/README.md`).
//! `faer_values` is faer alone on the balanced matrix; `eigen_values` is
//! `eigen(.., Vectors::None)` (balancing included, so it is charged a little more; faer
//! beyond `HQR_MAX_N`).

use asero_flutter::eigen::{Vectors, balance, eigen};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

mod common;

fn compare(c: &mut Criterion) {
    let mut g = c.benchmark_group("solver");
    for n in [16, 38, 60, 100, 150, 200, 250, 300, 416] {
        let (_, a) = common::synthetic(n);
        let (b, _) = balance(&a);
        g.bench_with_input(BenchmarkId::new("faer_values", n), &b, |bench, b| {
            bench.iter(|| black_box(b).eigenvalues().unwrap())
        });
        // `eigen(.., Vectors::None)`: balancing plus the solver `eigen.rs` chooses.
        g.bench_with_input(BenchmarkId::new("eigen_values", n), &a, |bench, a| {
            bench.iter(|| eigen(black_box(a), Vectors::None))
        });
        g.bench_with_input(BenchmarkId::new("faer_values_and_right_vectors", n), &a, |bench, a| {
            bench.iter(|| eigen(black_box(a), Vectors::Right))
        });
    }
    g.finish();
}

criterion_group!(benches, compare);
criterion_main!(benches);
