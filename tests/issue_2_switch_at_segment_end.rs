//! Regression: the solver evaluates stages at both ends of a step; at a switching
//! time the field's piece was decided by round-off, so a PWM field integrated to
//! its switch could pick up the next piece's value and lose O(h) accuracy
//! (found by the property `schedule_splitting_is_exact_for_piecewise_constant_fields`,
//! t_end = 0.405, duty = 0.1). Stage times are now pulled 64 ulps inside each segment.

use flapping_flight::model::from_fn::PeriodicFn;
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow};
use nalgebra::Vector1;

#[test]
fn pwm_integral_is_exact_up_to_a_switch() {
    let (period, duty) = (0.05, 0.1);
    let f = PeriodicFn::new(period, move |t: f64, _x: &Vector1<f64>| {
        Vector1::new(if (t / period).rem_euclid(1.0) < duty {
            1.0
        } else {
            -1.0
        })
    })
    .unwrap()
    .with_breakpoints(&[duty])
    .unwrap();
    let t_end = 0.4049959782144804;
    let x = flow(
        &f,
        &Schedule::of(&f).unwrap(),
        0.0,
        &Vector1::zeros(),
        t_end,
        &IntegratorOptions::default(),
    )
    .unwrap();
    let full = (t_end / period).floor();
    let rest = t_end - full * period;
    let exact = full * period * (2.0 * duty - 1.0) + rest.min(duty * period)
        - (rest - duty * period).max(0.0);
    assert!(
        (x[0] - exact).abs() <= 1e-12,
        "x = {}, exact = {exact}",
        x[0]
    );
}
