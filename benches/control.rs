//! Issue #4 target (not a test): one second of simulated closed-loop hover on the exact
//! model with actuator dynamics (150 wingbeats) in under 50 ms on one core.

use criterion::{Criterion, criterion_group, criterion_main};
use flapping_flight::mfi::actuator::{ActuatedHover, Thorax};
use flapping_flight::mfi::body::flapping_integrator;
use flapping_flight::mfi::scenario::HoverScenario;
use flapping_flight::numerics::integrate::{Schedule, flow};
use nalgebra::SVector;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let act = ActuatedHover {
        hover: HoverScenario::blowfly().unwrap().hover_loop(),
        thorax: Thorax::blowfly(),
    };
    let sched = Schedule::of(&act).unwrap();
    let o = flapping_integrator();
    let mut x0 = SVector::<f64, 12>::zeros();
    x0[7] = 0.05;
    let s0 = act.on_steady_state(0.0, &x0);
    let mut g = c.benchmark_group("closed loop");
    g.sample_size(10);
    g.bench_function("1 s of hover with actuators (150 wingbeats)", |b| {
        b.iter(|| flow(&act, &sched, 0.0, black_box(&s0), 1.0, &o).unwrap())
    });
    g.finish();
}

criterion_group!(control, bench);
criterion_main!(control);
