//! A sup norm is an interval, never a sampled maximum alone. On Example 4.1, whose
//! limit cycle is known in closed form (`sup|x_T| = A/√(1 + ω²)`), the reported upper
//! end is at least the true sup at every T, and the refined lower end is within the
//! integrator's error of it, even with a coarse grid whose raw maximum runs low.

use flapping_flight::model::catalogue::Ex41;
use flapping_flight::numerics::compare::{SupBound, sup_bound};
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::Vector1;
use std::f64::consts::PI;

#[test]
fn example_4_1_sup_upper_end_is_at_least_the_true_sup_at_every_period() {
    for samples in [8, 32, 256] {
        let opts = ShootingOptions {
            samples_per_period: samples,
            ..ShootingOptions::default()
        };
        for k in 2..=8 {
            let t = 2f64.powi(-k);
            let f = Ex41::new(1.0, t).unwrap();
            let orbit = find_periodic_orbit(&f, &Vector1::zeros(), &opts).unwrap();
            let w = 2.0 * PI / t;
            let exact = 1.0 / (1.0 + w * w).sqrt();
            let b = orbit
                .amplitude_bounds(&f, &Vector1::zeros(), &opts.integrator)
                .unwrap();
            assert!(
                b.upper >= exact,
                "T = {t}, {samples}/period: upper {} < {exact}",
                b.upper
            );
            assert!(
                b.lower <= exact + 1e-9,
                "T = {t}: lower {} above {exact}",
                b.lower
            );
            assert!(
                exact - b.lower <= 1e-3 * exact,
                "refined lower {} vs {exact}",
                b.lower
            );
            // The raw sampled maximum, for comparison, may be low by 1 − cos(π/samples).
            assert!(orbit.amplitude() <= b.lower + 1e-15);
            assert!(
                b.upper - exact <= 0.05 * exact,
                "upper {} loose vs {exact}",
                b.upper
            );
        }
    }
}

#[test]
fn the_interval_bound_covers_a_peak_between_samples() {
    // g(t) = sin t sampled at 0, 1, 2, 3 (peak 1 at π/2 lies between samples 1 and 2),
    // speed |cos t|: the upper end must cover 1, the lower end is a sample.
    let ts = [0.0, 1.0, 2.0, 3.0];
    let g: Vec<f64> = ts.iter().map(|t: &f64| t.sin()).collect();
    let s: Vec<f64> = ts.iter().map(|t: &f64| t.cos().abs()).collect();
    let b: SupBound = sup_bound(&ts, &g, &s, |k| {
        let sub: Vec<f64> = (0..=16).map(|j| ts[k] + j as f64 / 16.0).collect();
        let gs = sub.iter().map(|t| t.sin()).collect();
        let ss = sub.iter().map(|t| t.cos().abs()).collect();
        Ok::<_, ()>((sub, gs, ss))
    })
    .unwrap();
    assert!(b.upper >= 1.0 && b.lower <= 1.0 && b.lower > 0.999, "{b:?}");
}
