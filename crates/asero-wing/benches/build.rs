//! The default model (`Samples::fighter_wing`): the AIC and `Q` at its 10 reduced
//! frequencies, the geometry and modes alone, and the whole build. Figures in README.md.

use asero_wing::{Samples, Wing, build};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let planform = Samples::fighter_wing_planform();
    let wing = Wing::new(&planform).unwrap();
    c.bench_function("fighter wing: AIC + Q at 10 k", |b| b.iter(|| black_box(&wing).aero_tables().unwrap()));
    c.bench_function("fighter wing: lattice, beam modes, interpolation", |b| {
        b.iter(|| Wing::new(black_box(&planform)).unwrap())
    });
    c.bench_function("fighter wing: whole build (parse + build)", |b| {
        b.iter(|| {
            build(
                &asero_wing::Planform::parse(black_box(asero_wing::FIGHTER_WING_PLANFORM), asero_model::Format::Ron)
                    .unwrap(),
            )
            .unwrap()
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
