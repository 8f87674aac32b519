//! Performance targets of issue #3 (targets, not tests): one mean wrench under
//! 10 µs; the 200-sample map fit under 2 ms; one wingbeat of the open-loop model
//! under 100 µs.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::mfi::body::{FlappingBody, flapping_integrator};
use flapping_flight::mfi::{Morphology, map, wrench::mean_wrench};
use flapping_flight::numerics::integrate::{Schedule, flow};
use nalgebra::SVector;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let m = Morphology::blowfly().unwrap();
    let v = SVector::<f64, 6>::from([0.3, -0.5, 0.7, 0.2, -0.9, 0.4]);
    c.bench_function("mean wrench (5.7)", |b| {
        b.iter(|| mean_wrench(black_box(&m), black_box(&v)).unwrap())
    });
    c.bench_function("map fit, 200 samples (5.16)", |b| {
        b.iter(|| map::fit_map(black_box(&m), 200, map::SEED).unwrap())
    });
    let body = FlappingBody {
        morphology: m,
        v: SVector::zeros(),
    };
    let o = flapping_integrator();
    let sched = Schedule::of(&body).unwrap();
    c.bench_function("one wingbeat, open loop", |b| {
        b.iter(|| {
            flow(
                &body,
                &sched,
                0.0,
                black_box(&SVector::<f64, 12>::zeros()),
                m.period(),
                &o,
            )
            .unwrap()
        })
    });
}

criterion_group!(mfi, benches);
criterion_main!(mfi);
