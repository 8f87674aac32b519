//! Issue #4 target (not a test): an LQR design for a 12-state, 6-input system in under 1 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::numerics::lqr::lqr;
use nalgebra::DMatrix;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // A chain of six double integrators with weak damping (the shape of the hover model (5.21)).
    let n = 12;
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut b = DMatrix::<f64>::zeros(n, 6);
    for i in 0..6 {
        a[(2 * i, 2 * i + 1)] = 1.0;
        a[(2 * i + 1, 2 * i + 1)] = -2.0;
        b[(2 * i + 1, i)] = 1.0 + 0.1 * i as f64;
    }
    a[(1, 4)] = 9.81; // a gravity-like coupling
    let q = DMatrix::<f64>::identity(n, n);
    let r = DMatrix::<f64>::identity(6, 6);
    c.bench_function("LQR design, 12 states, 6 inputs", |bn| {
        bn.iter(|| lqr(black_box(&a), &b, &q, &r).unwrap())
    });
}

criterion_group!(lqr_bench, bench);
criterion_main!(lqr_bench);
