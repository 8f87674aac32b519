//! The PWM-driven wing (§5.4.2), for tracking (no target in the issues): one mean wrench
//! over the actuator's steady state, and one second of hover with PWM inputs held over
//! each wingbeat on the exact 16-state model with actuator dynamics.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::mfi::pwm::PwmInsect;
use flapping_flight::mfi::scenario::PwmHoverScenario;
use flapping_flight::numerics::integrate::IntegratorOptions;
use nalgebra::SVector;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let ins = PwmInsect::blowfly().unwrap();
    let v = SVector::<f64, 6>::from([0.6, 0.45, 0.1, -0.1, 0.05, 0.1]);
    c.bench_function("PWM mean wrench (5.36)-(5.37) over the steady state", |b| {
        b.iter(|| ins.mean_wrench(black_box(&v)).unwrap())
    });
    let lp = PwmHoverScenario::blowfly().unwrap().hover_loop();
    let o = IntegratorOptions::default();
    let mut x = SVector::<f64, 12>::zeros();
    x[7] = 0.05;
    let s0 = lp.start(&x).unwrap();
    let mut g = c.benchmark_group("PWM hover");
    g.sample_size(10);
    g.bench_function("1 s, 150 wingbeats, v held per wingbeat", |b| {
        b.iter(|| {
            let mut s = s0;
            for k in 0..150 {
                s = lp.wingbeat(k, &s, &o).unwrap();
            }
            s
        })
    });
    g.finish();
}

criterion_group!(pwm, benches);
criterion_main!(pwm);
