//! Performance targets of issue #2 (targets, not tests):
//! - the periodic orbit of Example 4.2.1 at T = 0.01 in under 1 ms;
//! - the whole chapter-4 `verify` in under 10 s on one core.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::model::catalogue::Ex421;
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::Vector1;
use std::hint::black_box;

fn orbit_ex_4_2_1(c: &mut Criterion) {
    let f = Ex421::new(0.01).unwrap();
    let opts = ShootingOptions::default();
    c.bench_function("periodic orbit, Example 4.2.1, T = 0.01", |b| {
        b.iter(|| find_periodic_orbit(black_box(&f), &Vector1::new(0.3), &opts).unwrap())
    });
}

fn chapter4_verify(c: &mut Criterion) {
    let mut g = c.benchmark_group("chapter 4");
    g.sample_size(10);
    g.bench_function("all chapter-4 checks (verify)", |b| {
        b.iter(|| {
            for grp in flapping_flight::theorems::chapter4() {
                black_box(grp.run().unwrap());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, orbit_ex_4_2_1, chapter4_verify);
criterion_main!(benches);
