//! Criterion benchmark of the minimum-state fit on an AFW-sized synthetic problem: 11
//! modes, 4 controls, 1 gust (`Q` is 11 × 16), 10 reduced frequencies from 0 to 0.6 (the
//! seed's example), 4 lags. Results and the machine are recorded in `benches/README.md`.

#[path = "../tests/common/mod.rs"]
mod common;

use asero_rfa::{AeroData, FitSettings, NelderMead, RootOptimization, Roots, Solver, fit};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn problem() -> AeroData {
    common::strip_data(&mut common::Rng(2024), 11, 4, 1, 8, &common::k_list(10, 0.6))
}

fn bench(c: &mut Criterion) {
    let data = problem();
    // The settings of the first measurements (4 lags at ZAERO's roots, the alternation),
    // beside today's defaults.
    let plain = FitSettings {
        roots: Roots::Default { lags: 4 },
        root_optimization: RootOptimization::Off,
        solver: Solver::Alternation,
        ..FitSettings::default()
    };
    let optimized =
        FitSettings { root_optimization: RootOptimization::NelderMead(NelderMead::default()), ..plain.clone() };
    let default = FitSettings::default();
    for (name, s) in [("alternation", &plain), ("with_root_optimization", &optimized), ("default", &default)] {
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
    g.bench_function("default", |b| b.iter(|| fit(black_box(&data), black_box(&default)).unwrap()));
    g.finish();
}

/// Nastran's HA145B tables (`fixtures/ha145b.ron`: 10 modes, 7 k), compiled in.
fn ha145b() -> AeroData {
    let text = include_str!("../../../fixtures/ha145b.ron");
    let model: asero_model::Model = asero_model::parse::from_str(text, asero_model::Format::Ron).unwrap();
    AeroData::from_model(&model).unwrap()
}

fn bench_ha145b(c: &mut Criterion) {
    let data = ha145b();
    let settings = |lags: usize, root_optimization: RootOptimization, solver: Solver| FitSettings {
        roots: Roots::Default { lags },
        root_optimization,
        solver,
        ..FitSettings::default()
    };
    let cases = [
        ("plain_6_lags_alternation", settings(6, RootOptimization::Off, Solver::Alternation)),
        ("plain_6_lags", settings(6, RootOptimization::Off, Solver::LevenbergMarquardt)),
        (
            "optimized_6_lags_nelder_mead",
            settings(6, RootOptimization::NelderMead(NelderMead::default()), Solver::Alternation),
        ),
        ("optimized_6_lags", settings(6, RootOptimization::default(), Solver::LevenbergMarquardt)),
        ("optimized_8_lags", settings(8, RootOptimization::default(), Solver::LevenbergMarquardt)),
    ];
    for (name, s) in &cases {
        let f = fit(&data, s).unwrap();
        eprintln!(
            "ha145b {name}: status {}, {} iterations at the final roots, {} in all, {} evaluations, normalized error {:.4e}",
            f.report.status,
            f.report.iterations,
            f.report.total_iterations,
            f.report.evaluations,
            f.report.errors.normalized_error
        );
    }
    let mut g = c.benchmark_group("ms_fit_ha145b");
    g.sample_size(10);
    for (name, s) in &cases {
        g.bench_function(*name, |b| b.iter(|| fit(black_box(&data), black_box(s)).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench, bench_ha145b);
criterion_main!(benches);
