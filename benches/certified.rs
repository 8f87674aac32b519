//! Certified orbits (issue #12). Target: Example 4.2.1 at T = 0.01 — existence,
//! size and stability proved — in under 20 ms on one core.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::certified::orbit::certify;
use flapping_flight::model::catalogue::{Ex41, Ex421};
use std::hint::black_box;

fn certified(c: &mut Criterion) {
    let f = Ex421::new(0.01).unwrap();
    c.bench_function("certified orbit, Example 4.2.1, T = 0.01", |b| {
        b.iter(|| certify(black_box(&f), [0.01], [0.0], 15).unwrap())
    });
    let g = Ex41::new(1.0, 0.01).unwrap();
    c.bench_function("certified orbit, Example 4.1, T = 0.01", |b| {
        b.iter(|| certify(black_box(&g), [g.limit_cycle(0.0)], [0.0], 15).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = certified
}
criterion_main!(benches);
