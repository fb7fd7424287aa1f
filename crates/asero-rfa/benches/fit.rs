//! Criterion benchmark of the minimum-state fit on an AFW-sized synthetic problem: 11
//! modes, 4 controls, 1 gust (`Q` is 11 × 16), 10 reduced frequencies from 0 to 0.6 (the
//! seed's example), 4 lags. Results and the machine are recorded in `benches/README.md`.

#[path = "../tests/common/mod.rs"]
mod common;

use asero_rfa::{AeroData, FitSettings, NelderMead, RootOptimization, fit};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn problem() -> AeroData {
    common::strip_data(&mut common::Rng(2024), 11, 4, 1, 8, &common::k_list(10, 0.6))
}

fn bench(c: &mut Criterion) {
    let data = problem();
    let plain = FitSettings::default();
    let optimized = FitSettings {
        root_optimization: RootOptimization::NelderMead(NelderMead::default()),
        ..FitSettings::default()
    };
    for (name, s) in [("alternation", &plain), ("with_root_optimization", &optimized)] {
        let f = fit(&data, s).unwrap();
        eprintln!(
            "{name}: status {:?}, {} sweeps at the final roots, {} in all, {} root evaluations, normalized error {:.4e}, roots {:?}",
            f.report.status,
            f.report.iterations,
            f.report.total_iterations,
            f.report.evaluations,
            f.report.errors.normalized_error,
            f.report.roots
        );
    }
    let mut g = c.benchmark_group("ms_fit_11x16_10k_4lags");
    g.sample_size(10);
    g.bench_function("alternation", |b| b.iter(|| fit(black_box(&data), black_box(&plain)).unwrap()));
    g.bench_function("with_root_optimization", |b| b.iter(|| fit(black_box(&data), black_box(&optimized)).unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
