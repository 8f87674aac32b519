//! Regression: `ode_solvers` 0.6.2 publishes the DOP853 nodes `c_12 = c_13 = 0`
//! (upstream PR srenevey/ode-solvers#42); the vendored copy has them at 1. With
//! the published nodes, `y' = 7t⁶` aborts with a spurious `StiffnessDetected`
//! and periodic forcings take ~170 steps per 3e-4 s. This test fails on them.

use flapping_flight::model::from_fn::FnField;
use flapping_flight::numerics::integrate::{IntegratorOptions, Method, Schedule, flow};
use nalgebra::Vector1;

#[test]
fn dop853_integrates_a_non_autonomous_polynomial_exactly() {
    let f = FnField::new(|t: f64, _y: &Vector1<f64>| Vector1::new(7.0 * t.powi(6)));
    let mut o = IntegratorOptions::new(Method::Dop853, 1e-12, 1e-14).unwrap();
    o.detect_stiffness = true;
    let y = flow(&f, &Schedule::none(), 0.0, &Vector1::zeros(), 1.5, &o)
        .expect("no spurious stiffness");
    approx::assert_relative_eq!(y[0], 1.5f64.powi(7), max_relative = 1e-11);
}

#[test]
fn dop853_takes_few_steps_on_a_fast_sine_forcing() {
    // x' = −x + sin(628 t) over 3e-4 s is one short smooth step; the published
    // nodes force ~170. A wrong node makes the local error estimate O(h) at best.
    let f = FnField::new(|t: f64, y: &Vector1<f64>| Vector1::new(-y[0] + (628.0 * t).sin()));
    let o = IntegratorOptions::default();
    let y = flow(&f, &Schedule::none(), 0.0, &Vector1::new(1.0), 3e-4, &o).unwrap();
    // Exact: x = e^{-t}(1 − x_p(0)) + x_p(t), x_p = (sin ωt − ω cos ωt)/(1 + ω²).
    let w: f64 = 628.0;
    let xp = |t: f64| ((w * t).sin() - w * (w * t).cos()) / (1.0 + w * w);
    let exact = (-3e-4f64).exp() * (1.0 - xp(0.0)) + xp(3e-4);
    approx::assert_relative_eq!(y[0], exact, epsilon = 1e-12, max_relative = 1e-10);
}
