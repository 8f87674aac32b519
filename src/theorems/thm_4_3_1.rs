//! Theorem 4.3.1: averaging for non-affine control systems.
//!
//! **Theorem 4.3.1.** For `x' = f(x, u)` (4.11) with `f ∈ C²`, the periodic input
//! `u = g(v, t/T)` (4.12) (`g` 1-periodic in `τ`, `C²`) and the feedback `v = h(x)`
//! (4.15), if the origin is exponentially stable for the averaged closed loop
//! `x̄' = f̄_gh(x̄) = ∫₀¹ f(x̄, g(h(x̄), τ)) dτ` (4.14), then for `T < T*`:
//! `x(t, T) − x̄(t) = O(T)` on `[0, ∞)`, and the closed loop has a unique, locally
//! exponentially stable `T`-periodic orbit with `‖x_T‖ ≤ kT`.
//!
//! Examples: 4.3.1 (sine stroke, `O(T)` orbit), 4.3.2 (sawtooth stroke, orbit
//! identically zero), 4.3.3 (PWM on `x' = u, y' = u³`, stabilization and tracking).

use super::generic::{
    AveragingStudy, order_evidence, require_order, run_study, with_sweep_figures,
};
use super::registry::{Check, Run};
use crate::averaging::{Averaged, Trajectory};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::{
    Ex433Tracking, Ex433TrackingAveraged, averaged_stroke_loop, ex_4_3_1, ex_4_3_2, ex_4_3_3,
};
use crate::model::from_fn::FnField;
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use crate::numerics::periodic_orbit::{SpectralRadius, spectral_radius_with_error};
use nalgebra::{Vector1, Vector2};

type V1 = Vector1<f64>;

fn stroke_average() -> FnField<fn(f64, &V1) -> V1> {
    FnField::new(|_t, x| V1::new(averaged_stroke_loop(x[0])))
}

/// Example 4.3.1: the averaged field, the `O(T)` bullets, and the input size `∝ T`.
pub fn ex_4_3_1_checks() -> Result<Vec<Evidence>, Error> {
    let mut out = Vec::new();
    // The averaged closed loop by quadrature equals (1 − x)² − 1 (4.17 with h).
    let avg = Averaged::new(ex_4_3_1(0.05)?)?;
    let mut worst = 0.0f64;
    for x in [-1.0, 0.0, 0.5, 1.5] {
        worst = worst.max((avg.eval(0.0, &V1::new(x))[0] - averaged_stroke_loop(x)).abs());
    }
    out.push(
        Evidence::new(
            "thm-4.3.1/averaged-field/ex-4.3.1",
            "the averaged closed loop of (4.16) with (4.18) is (1 − x)² − 1",
        )
        .figure_with_floor("max |f̄_quadrature − ((1−x)² − 1)|", worst, 1e-13)
        .at_most(
            "agreement to 1e-12",
            "64-node trapezoid exact for cos²; round-off",
            worst,
            1e-12,
        )
        .demonstration()
        .reading("u̇ = ∂g/∂t at frozen v"),
    );
    let mut s = AveragingStudy::new("ex-4.3.1", Sweep::dyadic(2, 8)?, V1::new(0.5));
    s.guesses = vec![V1::zeros(), V1::new(-0.2), V1::new(0.2)];
    let r = run_study(&s, |t| Ok(ex_4_3_1(t)?), |_| Ok(stroke_average()))?;
    out.push(
        r.long_horizon("thm-4.3.1/long-horizon/ex-4.3.1")?
            .reading("u̇ = ∂g/∂t at frozen v"),
    );
    out.push(r.orbit("thm-4.3.1/orbit/ex-4.3.1")?);
    // Input size: sup |u| = (T/2π)·sup|1 − x| along the orbit.
    let params: Vec<f64> = s.sweep.values().to_vec();
    let mut sizes = Vec::new();
    for &t in &params {
        let f = ex_4_3_1(t)?;
        let orbit = find_periodic_orbit(&f, &V1::zeros(), &s.shooting)?;
        let sup = orbit
            .times
            .iter()
            .zip(&orbit.samples)
            .map(|(tt, x)| f.input.position(f.feedback.gain * (1.0 - x[0]), *tt).abs())
            .fold(0.0, f64::max);
        sizes.push(sup);
    }
    out.push(order_evidence(
        Evidence::new(
            "ex-4.3.1/input-size",
            "the stroke amplitude on the limit cycle shrinks like T (u̇, not u, drives x)",
        ),
        "T",
        "sup|u|",
        &params,
        &sizes,
        1.0,
        "Example 4.3.1: v = (T/2π)(1 − x)",
    )?);
    Ok(out)
}

/// Example 4.3.2: the sawtooth makes the closed loop autonomous; its limit cycle is zero.
pub fn ex_4_3_2_checks() -> Result<Vec<Evidence>, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let opts = ShootingOptions::default();
    let (mut worst_amp, mut worst_t) = (0.0f64, 0.0f64);
    let mut resolution = 0.0f64;
    let mut radii = Vec::new();
    for &t in sweep.values() {
        let f = ex_4_3_2(t)?;
        // The field is independent of t: compare with (1 − x)² − 1 at switching-side phases.
        for ph in [0.1, 0.49, 0.51, 0.9] {
            for x in [-0.5, 0.0, 0.8] {
                let d = (f.eval(ph * t, &V1::new(x))[0] - averaged_stroke_loop(x)).abs();
                worst_t = worst_t.max(d);
            }
        }
        let orbit = find_periodic_orbit(&f, &V1::new(0.3), &opts)?;
        worst_amp = worst_amp.max(orbit.amplitude());
        radii.push(spectral_radius_with_error(&f, &orbit, &opts, 100.0)?);
        resolution = resolution.max(orbit.fixed_point_error(opts.integrator.rtol));
    }
    let (worst_rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    Ok(vec![
        Evidence::new(
            "ex-4.3.2/zero-limit-cycle",
            "with the sawtooth stroke the exact closed loop is x' = (1 − x)² − 1 at every t, so its limit cycle is x_T ≡ 0",
        )
        .figure_with_floor("max |f_gh(x, t) − ((1−x)² − 1)|", worst_t, 1e-12)
        .figure_with_floor("max sup|x_T| (orbit from x0 = 0.3)", worst_amp, 1e-10)
        .figure("max Floquet multiplier modulus", worst_rho)
        .figure("shooting resolution (r + rtol(1 + |x|))·|(M − I)⁻¹| (largest over T)", resolution)
        .at_most("the field is t-independent to 1e-12", "round-off in 32v²/T²: the identity f = (1 − x)² − 1 evaluated", worst_t, 1e-12)
        .demonstration()
        .at_most(
            "sup|x_T| within the shooting's resolution (the limit cycle is 0)",
            "the fixed point is within (r + rtol(1 + |x|))·|(M − I)⁻¹| of the true one (r the residual reached, rtol 1e-10 the integrator)",
            worst_amp,
            resolution,
        )
        .error(0.0, "the bound is the shooting's own error bar")
        .below("|μ| < 1", "Theorem 4.3.1: exponentially stable", worst_rho, 1.0)
        .error(rho_err, "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error)")
        .reading("u̇ = ±4v/T on the two half-periods"),
    ])
}

/// Example 4.3.3: PWM stabilization of `x' = u`, `y' = u³` and figure-eight tracking.
pub fn ex_4_3_3_checks() -> Result<Vec<Evidence>, Error> {
    let mut out = Vec::new();
    // The averaged field of the PWM closed loop is (−x, −y) (4.24)–(4.25).
    let avg = Averaged::new(ex_4_3_3(0.05)?)?;
    let mut worst = 0.0f64;
    for p in [(0.3, -0.2), (-1.0, 0.5), (0.01, 0.02), (0.5, 0.1)] {
        let x = Vector2::new(p.0, p.1);
        worst = worst.max((avg.eval(0.0, &x) + x).amax());
    }
    out.push(
        Evidence::new(
            "ex-4.3.3/averaged-field",
            "with (v₁, v₂) = φ⁻¹(−x, −y) the averaged PWM loop is x̄' = −x̄, ȳ' = −ȳ (4.24)–(4.25)",
        )
        .figure_with_floor("max |f̄_quadrature + x|", worst, 1e-12)
        .at_most(
            "agreement to 1e-10",
            "Gauss–Legendre exact on the constant pieces; Newton-polished cubic roots",
            worst,
            1e-10,
        )
        .demonstration()
        .reading("φ⁻¹ picks, of up to three real roots, the one with the smallest max(|v₁|, |v₂|)"),
    );
    // Stabilization: exact vs averaged from (0.5, 0.5) over [0, 8].
    let sweep = Sweep::dyadic(3, 9)?;
    let o = IntegratorOptions::default();
    let x0 = Vector2::new(0.5, 0.5);
    let (mut errs, mut finals) = (Vec::new(), Vec::new());
    for &t in sweep.values() {
        let f = ex_4_3_3(t)?;
        let times = sample_times(8.0, t, 32, 2000)?;
        let xs = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &o)?;
        let (sup, _) = sup_distance(&times, &xs, &times, |a, s| (a - x0 * (-s).exp()).norm());
        errs.push(sup);
        finals.push(xs.last().map(|x| x.norm()).unwrap_or(f64::NAN));
    }
    let params = sweep.values().to_vec();
    let fit = fit_power_law(&params, &errs)?;
    let last_norm = finals.iter().copied().fold(0.0, f64::max);
    let e = with_sweep_figures(
        Evidence::new("ex-4.3.3/stabilization", "the PWM feedback (4.26) stabilizes x' = u, y' = u³; exact and averaged solutions differ by O(T)"),
        "T",
        "sup|x−x̄| on [0,8]",
        &params,
        &errs,
        &fit,
    )?
    .figure("max ‖x(8)‖", last_norm);
    // At every T: ‖x(8)‖ ≤ ‖x̄(8)‖ + (the sup distance measured at that T), i.e. the
    // exact loop has decayed as far as averaging says, not just stayed close.
    let xbar8 = x0.norm() * (-8.0f64).exp();
    let decayed = finals.iter().zip(&errs).all(|(xf, err)| *xf <= xbar8 + err);
    let e = e.require(
        "‖x(8)‖ ≤ ‖x̄(8)‖ + sup|x − x̄| at every T (x̄(8) = 0.5√2 e⁻⁸)",
        "the averaged loop's decay plus the measured averaging error: a triangle inequality, true whenever the sup is measured over [0, 8]",
        decayed,
    )
    .demonstration();
    out.push(require_order(
        e,
        &fit,
        1.0,
        sweep.span(),
        "Theorem 4.3.1, long-horizon bullet",
    ));
    // Tracking the figure eight (4.27).
    let mut terrs = Vec::new();
    for &t in sweep.values() {
        let f = Ex433Tracking::new(t)?;
        let times = sample_times(3.0, t, 32, 2000)?;
        let z0 = Vector2::zeros();
        let xs = f.simulate_sampled(&z0, &times)?;
        let avg = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &o)?;
        let ys: Vec<_> = times.iter().map(|&s| avg.at(s)).collect();
        let (sup, _) = sup_distance(&times, &xs, &ys, |a, b| (a - b).norm());
        terrs.push(sup);
    }
    out.push(order_evidence(
        Evidence::new("ex-4.3.3/figure-eight", "tracking (sin 2πt, sin 4πt) with (4.27): the exact loop follows the averaged one within O(T)")
            .reading("v = φ⁻¹(V) updated at each period start and held (zero-order hold); see Ex433Tracking::simulate_sampled"),
        "T",
        "sup|x−x̄| on [0,3]",
        &params,
        &terrs,
        1.0,
        "Theorem 4.3.1 with a slowly varying reference",
    )?);
    Ok(out)
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(
        &[
            "thm-4.3.1/averaged-field/ex-4.3.1",
            "thm-4.3.1/long-horizon/ex-4.3.1",
            "thm-4.3.1/orbit/ex-4.3.1",
            "ex-4.3.1/input-size",
        ],
        Run::Many(ex_4_3_1_checks),
    ),
    Check::new(&["ex-4.3.2/zero-limit-cycle"], Run::Many(ex_4_3_2_checks)),
    Check::new(
        &[
            "ex-4.3.3/averaged-field",
            "ex-4.3.3/stabilization",
            "ex-4.3.3/figure-eight",
        ],
        Run::Many(ex_4_3_3_checks),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
