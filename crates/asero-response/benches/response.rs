//! The Lyapunov solve (continuous turbulence) and one 1-cos response on the default model
//! (the fighter wing with its Dryden gust) at 200 m/s, sea level. Results:
//! `benches/README.md`.

use asero_response::{
    Explicit, OneMinusCosine, SchurForm, TimeSettings, TurbulenceSettings, continuous_turbulence, one_minus_cosine,
};
use asero_statespace::{Assembler, FlightCondition};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn default_model() -> (Assembler, FlightCondition) {
    let m = asero_wing::Samples::fighter_wing();
    let fit = asero_rfa::fit_model(&m, &asero_rfa::FitSettings::default()).expect("the default model fits");
    (Assembler::new(&m, &fit.approximation).expect("assembly"), FlightCondition::from_density(1.225, 200.0).unwrap())
}

fn turbulence(c: &mut Criterion) {
    let (asm, flight) = default_model();
    let sys = asm.assemble(flight).unwrap();
    let mut group = c.benchmark_group("turbulence");
    group.bench_function(format!("schur_lyapunov_n{}", sys.n_states()), |b| {
        b.iter(|| {
            let ex = Explicit::new(black_box(&sys)).unwrap();
            let sf = SchurForm::new(&ex).unwrap();
            let bw = sf.project_rows(&ex.Bw);
            black_box(sf.lyapunov(&(&bw * bw.adjoint())))
        })
    });
    group.bench_function("rms_and_n0_all_outputs", |b| {
        b.iter(|| black_box(continuous_turbulence(black_box(&sys), &TurbulenceSettings::default()).unwrap()))
    });
    group.finish();
}

fn discrete(c: &mut Criterion) {
    let (asm, flight) = default_model();
    let gust = OneMinusCosine::new(60.0, 10.0).unwrap();
    let sys = gust.assemble(&asm, flight, 0).unwrap();
    let mut group = c.benchmark_group("one_minus_cosine");
    group.sample_size(20);
    group.bench_function(format!("H60_default_step_n{}", sys.n_states()), |b| {
        b.iter(|| black_box(one_minus_cosine(black_box(&sys), &gust, &TimeSettings::default()).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, turbulence, discrete);
criterion_main!(benches);
