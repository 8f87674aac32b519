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
//! The Example 4.3.3 records are in `ex_4_3_3` (averaging, stabilization,
//! zero-order-hold tracking), `phi_inverse` (φ of (4.22)–(4.23) is not invertible,
//! E15) and `continuous` (the continuous loop, event-located; tracking, E16).

mod continuous;
mod ex_4_3_3;
mod hypotheses;
mod phi_inverse;
mod ripple;

pub use continuous::ex_4_3_3_continuous_checks;
pub use ex_4_3_3::{ex_4_3_3_averaging_checks, ex_4_3_3_checks};
pub use hypotheses::hypotheses as ex_4_3_2_hypotheses;
pub use phi_inverse::ex_4_3_3_phi_inverse;
pub use ripple::ripple_vs_slope_check as ex_4_3_3_ripple_vs_slope;

use super::generic::{AveragingStudy, BulletIds, check_control_study_with_average, order_evidence};
use super::registry::{Check, Run};
use crate::averaging::Averaged;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::{averaged_stroke_loop, ex_4_3_1, ex_4_3_2};
use crate::model::from_fn::FnField;
use crate::numerics::convergence::Sweep;
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use crate::numerics::periodic_orbit::{SpectralRadius, spectral_radius_with_error};
use nalgebra::Vector1;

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
    // The generic Theorem 4.3.1 study, as a user's system runs it; the thesis prints no
    // finite-horizon or hypothesis claim for this example, so only bullets ii and iii
    // are its records.
    let ids = BulletIds {
        hypothesis: "thm-4.3.1/hypothesis/ex-4.3.1".into(),
        finite_horizon: "thm-4.3.1/finite-horizon/ex-4.3.1".into(),
        long_horizon: "thm-4.3.1/long-horizon/ex-4.3.1".into(),
        orbit: "thm-4.3.1/orbit/ex-4.3.1".into(),
    };
    let r =
        check_control_study_with_average(&s, &ids, |t| Ok(ex_4_3_1(t)?), |_| Ok(stroke_average()))?;
    out.push(r.long_horizon.reading("u̇ = ∂g/∂t at frozen v"));
    out.push(r.orbit);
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

/// Example 4.3.1's linearization of (4.17) (E17). The print has `x̄̇_l = (2π/T)(v − v*)`;
/// the derivative of `v²(2π/T)² − 1` at `v* = T/2π` is `2v*(2π/T)² = 4π/T`, twice that.
/// With the printed feedback `v = v* − (T/2π)x̄_l` the averaged loop's rate is then 2, not
/// the printed reading's 1: the slope at 0 of the quadrature-averaged closed loop
/// (1 − x)² − 1 (central difference, exact for a quadratic up to round-off), and the
/// exact loop's orbit multiplier `μ = e^{−rT}` with `r → 2` as `T → 0` (Theorem 4.3.1:
/// the orbit's monodromy is the averaged loop's `e^{T f̄′(0)}` up to `O(T²)`). Each
/// figure is held within 0.5 of 2, half the distance between the two readings, so it
/// decides between them. The stability conclusion stands.
pub fn ex_4_3_1_linearization() -> Result<Evidence, Error> {
    let avg = Averaged::new(ex_4_3_1(0.05)?)?;
    let h = 1e-4;
    let slope = (avg.eval(0.0, &V1::new(h))[0] - avg.eval(0.0, &V1::new(-h))[0]) / (2.0 * h);
    // Quadrature round-off (1e-15 per value, 64 nodes) over the step.
    let slope_err = 1e-13 / h;
    // The open-loop gain ∂f̄/∂v at v*, in units of 2π/T, from the loop's slope and
    // h's printed slope ∂v/∂x = −T/2π: f̄′_x = (∂f̄/∂v)(∂v/∂x).
    let gain_units = -slope;
    let sh = ShootingOptions::default();
    let (mut rates, mut rate_errs, mut periods) = (Vec::new(), Vec::new(), Vec::new());
    for k in [4, 6, 8] {
        let t = 2f64.powi(-k);
        let f = ex_4_3_1(t)?;
        let orbit = find_periodic_orbit(&f, &V1::zeros(), &sh)?;
        let SpectralRadius { value, error, .. } =
            spectral_radius_with_error(&f, &orbit, &sh, 100.0)?;
        rates.push(-value.ln() / t);
        // d(−ln μ/T)/dμ = −1/(μT).
        rate_errs.push(error / (value * t));
        periods.push(t);
    }
    let (rate, rate_err) = (rates[2], rate_errs[2]);
    Ok(Evidence::new(
        "ex-4.3.1/linearization",
        "the linearization of (4.17) at v* = T/2π has the gain 4π/T (printed 2π/T): with v = v* − (T/2π)x̄ the averaged loop decays at rate 2, not 1, and so does the exact loop's orbit",
    )
    .figure("∂f̄/∂v at v*, in units of 2π/T (printed 1)", gain_units)
    .figure("slope of the averaged closed loop at 0 (printed reading −1)", slope)
    .figure("orbit decay rate −ln μ / T at T = 2⁻⁴", rates[0])
    .figure("orbit decay rate −ln μ / T at T = 2⁻⁶", rates[1])
    .figure("orbit decay rate −ln μ / T at T = 2⁻⁸", rate)
    .within(
        "the averaged loop's slope is −2 (the printed gain gives −1): within 0.5 of −2",
        "d/dv[v²(2π/T)² − 1] at v* = T/2π is 4π/T; times ∂v/∂x = −T/2π: −2",
        slope,
        -2.0,
        0.5,
    )
    .error(slope_err, "quadrature round-off over the difference step 1e-4")
    .within(
        "the exact orbit's decay rate at T = 2⁻⁸ is 2 (the printed gain gives 1): within 0.5 of 2",
        "Theorem 4.3.1: the orbit's monodromy is e^{T f̄′(0)} + O(T²), f̄′(0) = −2",
        rate,
        2.0,
        0.5,
    )
    .error(rate_err, "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error), over μT")
    .erratum("E17")
    .reading("u̇ = ∂g/∂t at frozen v"))
}

/// Example 4.3.1: "Only `u(t) = a₀ ± t/√2` would make the origin an equilibrium point, but
/// it does not satisfy the constraints on `u`". `x = 0` is an equilibrium of (4.16) iff
/// `2u̇² − 1 = 0` for all `t`, i.e. `u̇ = ±1/√2` (one sign, `u̇` being continuous), so
/// `u = a₀ ± t/√2`, and then `|u(t)| > U` once `t > √2(U + |a₀|)`.
pub fn ex_4_3_1_no_equilibrium() -> Result<Evidence, Error> {
    let mut worst_rate = 0.0f64;
    let mut min_excess = f64::INFINITY;
    for sign in [1.0, -1.0] {
        for a0 in [-0.5, 0.0, 0.5] {
            let u = |t: f64| a0 + sign * t * std::f64::consts::FRAC_1_SQRT_2;
            for k in 0..=20 {
                let t = 0.25 * k as f64;
                // u̇ from the closed form: the slope of u between t and t + 1 (u is affine).
                let du = u(t + 1.0) - u(t);
                worst_rate = worst_rate.max((2.0 * du * du - 1.0).abs());
            }
            for big_u in [1.0, 10.0, 100.0] {
                let t_exit = std::f64::consts::SQRT_2 * (big_u + f64::abs(a0)) + 1.0;
                min_excess = min_excess.min(u(t_exit).abs() - big_u);
            }
        }
    }
    Ok(Evidence::new(
        "ex-4.3.1/no-equilibrium",
        "Example 4.3.1: the origin of ẋ = 2u̇² − 1 is an equilibrium only for u = a₀ ± t/√2, which leaves every bound |u| ≤ U",
    )
    .figure_with_floor("max |2u̇² − 1| along u = a₀ ± t/√2", worst_rate, 1e-15)
    .figure("min (|u(√2(U + |a₀|) + 1)| − U) over U ∈ {1, 10, 100}, a₀ ∈ {−0.5, 0, 0.5}, both signs", min_excess)
    .at_most("u = a₀ ± t/√2 makes ẋ = 0 at every t: |2u̇² − 1| ≤ 1e-14", "u̇² = 1/2 by construction; round-off", worst_rate, 1e-14)
    .demonstration()
    .above("it leaves |u| ≤ U one second after t = √2(U + |a₀|): |u| − U > 0", "|u(t)| ≥ t/√2 − |a₀|, unbounded", min_excess, 0.0)
    .demonstration()
    .reading("u ∈ C¹ (u̇ continuous, so it keeps one sign); a₀, U sampled"))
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
    Check::new(
        &["ex-4.3.1/linearization"],
        Run::One(ex_4_3_1_linearization),
    ),
    Check::new(
        &["ex-4.3.1/no-equilibrium"],
        Run::One(ex_4_3_1_no_equilibrium),
    ),
    Check::new(&["ex-4.3.2/zero-limit-cycle"], Run::Many(ex_4_3_2_checks)),
    Check::new(&["ex-4.3.2/hypotheses"], Run::One(ex_4_3_2_hypotheses)),
    Check::new(
        &[
            "ex-4.3.3/averaged-field",
            "ex-4.3.3/stabilization",
            "ex-4.3.3/figure-eight",
        ],
        Run::Many(ex_4_3_3_averaging_checks),
    ),
    Check::new(&["ex-4.3.3/phi-inverse"], Run::One(ex_4_3_3_phi_inverse)),
    Check::new(
        &["ex-4.3.3/ripple-vs-slope"],
        Run::One(ex_4_3_3_ripple_vs_slope),
    ),
    Check::new(
        &[
            "ex-4.3.3/figure-eight-continuous",
            "ex-4.3.3/approximation-improves",
            "ex-4.3.3/tracking-error",
            "ex-4.3.3/tracking-feedforward",
            "ex-4.3.3/stabilization-across-folds",
        ],
        Run::Many(ex_4_3_3_continuous_checks),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
