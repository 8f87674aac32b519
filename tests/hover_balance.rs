//! On the exact hover orbit the mean aerodynamic force balances gravity: a periodic
//! orbit has zero mean acceleration and zero mean velocity, so (1/T)∫ R f dt = mg ẑ.
//! A consistency check of the orbit, the wrench and the rigid body together.

use flapping_flight::mfi::body::rotation;
use flapping_flight::mfi::scenario::HoverScenario;
use flapping_flight::mfi::wrench::wrench_at;
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::{SVector, Vector3};

#[test]
fn closed_loop_mean_force_at_the_hover_orbit_balances_gravity() {
    let s = HoverScenario::blowfly().unwrap();
    let (m, lp) = (s.morphology, s.hover_loop());
    let opts = ShootingOptions {
        samples_per_period: 1024,
        ..ShootingOptions::default()
    };
    let orbit = find_periodic_orbit(&lp, &SVector::zeros(), &opts).unwrap();
    let mut acc = Vector3::zeros();
    let n = orbit.samples.len();
    for k in 0..n - 1 {
        let f = |i: usize| {
            let x = &orbit.samples[i];
            let r = rotation(&Vector3::new(x[6], x[7], x[8]));
            let vb = r.transpose() * Vector3::new(x[3], x[4], x[5]);
            let w = wrench_at(&m, &lp.command(x), orbit.times[i], &vb);
            r * Vector3::new(w[0], w[1], w[2])
        };
        acc += (f(k) + f(k + 1)) * (0.5 * (orbit.times[k + 1] - orbit.times[k]));
    }
    let mean = acc / orbit.period;
    // Trapezoid on 1024 samples of a force with kinks: error ~1e-5 of its 2.5 mg ripple.
    assert!(
        (mean - Vector3::new(0.0, 0.0, m.f0())).amax() <= 1e-4 * m.f0(),
        "mean force {mean:?}, mg = {}",
        m.f0()
    );
}
