//! Stability verdicts carry the multipliers' error: an orbit with |μ| = 1 exactly
//! (an undamped forced oscillator, a pure rotation) is marginal, never "stable" or
//! "unstable" by round-off; a damped one is stable with its error bar.

use flapping_flight::evidence::{Evidence, Verdict};
use flapping_flight::model::from_fn::PeriodicFn;
use flapping_flight::numerics::periodic_orbit::{
    ShootingOptions, find_periodic_orbit, spectral_radius_with_error,
};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// `x'' + c x' + x = cos(2πt/T)` as a first-order system, period `T`.
fn oscillator(c: f64, t: f64) -> PeriodicFn<impl Fn(f64, &Vector2<f64>) -> Vector2<f64>> {
    PeriodicFn::new(t, move |s: f64, x: &Vector2<f64>| {
        Vector2::new(x[1], -c * x[1] - x[0] + (2.0 * PI * s / t).cos())
    })
    .expect("a valid period")
}

fn verdict(rho: f64, err: f64) -> Verdict {
    Evidence::new("test", "stable")
        .figure("max |μ|", rho)
        .below("|μ| < 1", "Floquet", rho, 1.0)
        .error(err, "monodromy at two tolerances")
        .verdict()
}

#[test]
fn undamped_oscillators_are_marginal_never_stable_or_unstable() {
    let opts = ShootingOptions::default();
    // Periods away from resonance (T = 2πk would make M − I singular).
    for t in [0.7, 1.3, 2.9, 4.1] {
        let f = oscillator(0.0, t);
        let orbit = find_periodic_orbit(&f, &Vector2::zeros(), &opts).expect("an orbit");
        let r = spectral_radius_with_error(&f, &orbit, &opts, 100.0).expect("error bar");
        assert!((r.value - 1.0).abs() < 1e-9, "|μ| = {} at T = {t}", r.value);
        assert!(
            r.error >= (r.value - 1.0).abs(),
            "error {} hides nothing",
            r.error
        );
        assert_eq!(r.stable(), None, "T = {t}: |μ| = 1 is marginal");
        assert_eq!(verdict(r.value, r.error), Verdict::Inconclusive, "T = {t}");
    }
}

#[test]
fn a_pure_rotation_is_marginal() {
    let f = PeriodicFn::new(1.0, |_t: f64, x: &Vector2<f64>| Vector2::new(-x[1], x[0])).unwrap();
    let opts = ShootingOptions::default();
    let orbit = find_periodic_orbit(&f, &Vector2::new(1e-3, 0.0), &opts).expect("the origin");
    let r = spectral_radius_with_error(&f, &orbit, &opts, 100.0).unwrap();
    assert!(orbit.x0.norm() < 1e-9);
    assert_eq!(r.stable(), None, "ρ = {} ± {}", r.value, r.error);
    assert_eq!(verdict(r.value, r.error), Verdict::Inconclusive);
}

#[test]
fn a_damped_oscillator_is_stable_with_its_error_bar() {
    let opts = ShootingOptions::default();
    for (c, t) in [(0.5, 1.3), (0.1, 2.9), (0.02, 4.1)] {
        let f = oscillator(c, t);
        let orbit = find_periodic_orbit(&f, &Vector2::zeros(), &opts).unwrap();
        let r = spectral_radius_with_error(&f, &orbit, &opts, 100.0).unwrap();
        // |μ| = e^{−cT/2} exactly for this linear system.
        let exact = (-c * t / 2.0f64).exp();
        assert!(
            (r.value - exact).abs() <= r.error.max(1e-9),
            "{} vs {exact}",
            r.value
        );
        assert!(r.error > 0.0 && r.error < 1e-6, "error {}", r.error);
        assert_eq!(r.stable(), Some(true));
        assert_eq!(verdict(r.value, r.error), Verdict::Pass);
    }
}

#[test]
fn an_antidamped_oscillator_is_unstable() {
    let opts = ShootingOptions::default();
    let f = oscillator(-0.2, 1.3);
    let orbit = find_periodic_orbit(&f, &Vector2::zeros(), &opts).unwrap();
    let r = spectral_radius_with_error(&f, &orbit, &opts, 100.0).unwrap();
    assert_eq!(r.stable(), Some(false));
    assert_eq!(verdict(r.value, r.error), Verdict::Fail);
}
