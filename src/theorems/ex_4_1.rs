//! Example 4.1: `x' = −x + A sin(2πt/T)` (4.1), averaged `x̄' = −x̄` (4.2).
//!
//! The thesis states the solution `x(t) = e^{−t}x0 + a A sin(2πt/T + φ)`,
//! `a = T/(2π√(1+T²/4π²))`, `φ = atan(2π/T)`, and the bounds
//! `|x(t) − x̄(t)| ≤ AT/2π` and `|x_T(t)| ≤ AT/2π`.
//! The integration decides: the printed solution is wrong twice (the phase is
//! `−φ` and the transient `−e^{−t}x_T(0)` is missing, erratum E1), and with it
//! the first bound: for `x(0) = x̄(0)` the distance reaches `≈ AT/π` (E3).
//! The limit-cycle bound holds.

use super::registry::{Check, Run};
use crate::averaging::Averaged;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::Ex41;
use crate::numerics::compare::{sample_times, sup_along};
use crate::numerics::convergence::Sweep;
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::Vector1;
use std::f64::consts::PI;

type V1 = Vector1<f64>;

/// Agreement of a closed form with the integration: `rtol = 1e-10` per step over
/// ~10³ steps on an `O(1)` solution gives errors ~1e-8 at most.
const CLOSED_FORM_TOL: f64 = 1e-8;

/// The integrator 100× tighter than the default: a second run whose difference from
/// the first estimates the first's error.
fn tight() -> IntegratorOptions {
    IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..IntegratorOptions::default()
    }
}

const TIGHT_RUN: &str = "the same run at rtol 1e-12: the largest change";

/// Printed vs corrected closed-form solution against the integrator.
pub fn solution() -> Result<Evidence, Error> {
    let f = Ex41::new(1.0, 0.5)?;
    let x0 = 1.0;
    let o = IntegratorOptions::default();
    let times = sample_times(5.0, f.period, 64, 0)?;
    let xs = sample(&f, &Schedule::of(&f)?, 0.0, &V1::new(x0), &times, &o)?;
    let xt = sample(&f, &Schedule::of(&f)?, 0.0, &V1::new(x0), &times, &tight())?;
    let run_err = xs
        .iter()
        .zip(&xt)
        .map(|(a, b)| (a - b).amax())
        .fold(0.0, f64::max);
    let (mut dev_printed, mut dev_fixed) = (0.0f64, 0.0f64);
    for (t, x) in times.iter().zip(&xs) {
        dev_printed = dev_printed.max((f.printed_solution(*t, x0) - x[0]).abs());
        dev_fixed = dev_fixed.max((f.solution(*t, x0) - x[0]).abs());
    }
    Ok(Evidence::new(
        "ex-4.1/solution",
        "the closed-form solution of (4.1) is e^{−t}(x0 − x_T(0)) + x_T(t), x_T = A/√(1+ω²) sin(ωt − atan ω)",
    )
    .figure("T", f.period)
    .figure("max |printed − integrated| on [0,5]", dev_printed)
    .figure_with_floor("max |corrected − integrated| on [0,5]", dev_fixed, 1e-10)
    .at_most(
        format!("corrected form matches the integration to {CLOSED_FORM_TOL:e}"),
        "integrator rtol 1e-10",
        dev_fixed,
        CLOSED_FORM_TOL,
    )
    .error(run_err, TIGHT_RUN)
    .above(
        "printed form misses the integration by > 1e-3",
        "an erratum must be seen, not assumed",
        dev_printed,
        1e-3,
    )
    .demonstration()
    .erratum("E1"))
}

/// `sup |x − x̄|` over a sweep of `T`, against the printed `AT/2π` and the corrected `AT/π`.
pub fn distance_bound() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let o = IntegratorOptions::default();
    let mut e = Evidence::new(
        "ex-4.1/distance-bound",
        "with x(0) = x̄(0), |x(t) − x̄(t)| ≤ AT/π (the thesis prints AT/2π, which the exact solution exceeds)",
    )
    .erratum("E3");
    let (mut worst_corrected, mut max_ratio, mut worst_upper) = (0.0f64, 0.0f64, 0.0f64);
    let mut dist_err = 0.0f64;
    for &t in sweep.values() {
        let f = Ex41::new(1.0, t)?;
        let x0 = 1.0;
        let times = sample_times(6.0, t, 64, 0)?;
        let xs = sample(&f, &Schedule::of(&f)?, 0.0, &V1::new(x0), &times, &o)?;
        // x̄ = e^{−t}x0: the sup of |x − x̄| as an interval (its upper end bounds what
        // lies between samples), with |d/dt (x − x̄)| = |f(t, x) + e^{−t}x0|.
        let b = sup_along(
            &f,
            &Schedule::of(&f)?,
            &times,
            &xs,
            |s, x| (x[0] - (-s).exp() * x0).abs(),
            |s, x| (f.eval(s, x)[0] + (-s).exp() * x0).abs(),
            &o,
        )?;
        let sup = b.lower;
        worst_upper = worst_upper.max(b.upper / (f.amplitude * t / PI));
        let xt = sample(&f, &Schedule::of(&f)?, 0.0, &V1::new(x0), &times, &tight())?;
        let run = xs
            .iter()
            .zip(&xt)
            .map(|(a, b)| (a - b).amax())
            .fold(0.0, f64::max);
        dist_err = dist_err.max(run / (f.amplitude * t / PI));
        let printed = f.amplitude * t / (2.0 * PI);
        max_ratio = max_ratio.max(sup / printed);
        worst_corrected = worst_corrected.max(sup / (2.0 * printed));
        e = e.figure(
            format!(
                "sup|x−x̄| / (AT/2π) at T={}",
                crate::evidence::round_sig(t, 3, 0.0)
            ),
            sup / printed,
        );
    }
    Ok(e.figure("max sup|x−x̄| / (AT/π)", worst_corrected)
        .figure("max upper end of sup|x−x̄| / (AT/π)", worst_upper)
        .figure("max sup|x−x̄| / (AT/2π)", max_ratio)
        .at_most(
            "sup|x − x̄| ≤ AT/π at every T (the sup's upper end)",
            "corrected bound: |x_T| + |x_T(0)|e^{−t} ≤ 2A/ω",
            worst_upper,
            1.0,
        )
        .error(
            dist_err,
            "the solution rerun at rtol 1e-12: the largest change, relative to AT/π",
        )
        .above(
            "the printed AT/2π is exceeded",
            "an erratum must be seen, not assumed",
            max_ratio,
            1.0,
        )
        .demonstration())
}

/// The limit cycle: found by shooting, equal to the closed form, and `≤ AT/2π`.
pub fn limit_cycle() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(2, 8)?;
    let opts = ShootingOptions::default();
    let e = Evidence::new(
        "ex-4.1/limit-cycle",
        "the T-periodic limit cycle is x_T(t) = A/√(1+ω²) sin(ωt − atan ω) and |x_T| ≤ AT/2π",
    );
    let (mut worst_form, mut worst_ratio, mut form_err, mut closed_ratio) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let tight_opts = ShootingOptions {
        tol: 1e-12,
        integrator: tight(),
        ..opts
    };
    for &t in sweep.values() {
        let f = Ex41::new(1.0, t)?;
        let orbit = find_periodic_orbit(&f, &V1::zeros(), &opts)?;
        let tight_orbit = find_periodic_orbit(&f, &V1::zeros(), &tight_opts)?;
        for ((s, x), y) in orbit
            .times
            .iter()
            .zip(&orbit.samples)
            .zip(&tight_orbit.samples)
        {
            worst_form = worst_form.max((x[0] - f.limit_cycle(*s)).abs());
            form_err = form_err.max((x[0] - y[0]).abs());
        }
        // The closed form's sup over the printed bound: ω/√(1 + ω²) < 1 exactly.
        let w = 2.0 * PI / t;
        closed_ratio = closed_ratio.max((1.0 / (1.0 + w * w).sqrt()) / (t / (2.0 * PI)));
        // The true ratio is ω/√(1+ω²) = 1 − 2e-7 at T = 2⁻⁸: allow the integrator's
        // global error (1e-9 absolute, see CLOSED_FORM_TOL) on top of the printed bound.
        worst_ratio = worst_ratio.max((orbit.amplitude() - 1e-9) / (t / (2.0 * PI)));
    }
    Ok(
        e.figure_with_floor("max |x_T − closed form|", worst_form, 1e-10)
            .figure("max (sup|x_T| − 1e-9) / (AT/2π)", worst_ratio)
            .at_most(
                "orbit matches the closed form to 1e-9",
                "shooting tol 1e-10, integrator rtol 1e-10",
                worst_form,
                1e-9,
            )
            .error(form_err, "the orbit shot again at tol 1e-12, rtol 1e-12: the largest change over the samples")
            .figure("max closed-form sup|x_T| / (AT/2π)", closed_ratio)
            .at_most(
                "|x_T| ≤ AT/2π: the closed form's sup A/√(1+ω²) over AT/2π ≤ 1",
                "Example 4.1, as printed; ω/√(1 + ω²) < 1 in closed form, and the orbit found is the closed form (above). The numerical orbit's own sup cannot decide it: the true margin is 2e-7 at T = 2⁻⁸, below the sampled sup's resolution",
                closed_ratio,
                1.0,
            )
            .demonstration(),
    )
}

/// The averaged field by quadrature equals the printed `−x`.
pub fn averaged_field() -> Result<Evidence, Error> {
    let f = Ex41::new(1.0, 0.1)?;
    let avg = Averaged::new(f)?;
    let mut worst = 0.0f64;
    for x in [-2.0, -0.5, 0.0, 0.7, 3.0] {
        worst = worst.max((avg.eval(0.0, &V1::new(x))[0] + x).abs());
    }
    Ok(Evidence::new(
        "ex-4.1/averaged-field",
        "the mean of −x + A sin(2πt/T) over a period is −x (4.2)",
    )
    .figure_with_floor("max |f̄_quadrature(x) + x|", worst, 1e-13)
    .at_most(
        "agreement to 1e-12",
        "64-node trapezoid is exact for sin; round-off",
        worst,
        1e-12,
    )
    .demonstration())
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(&["ex-4.1/solution"], Run::One(solution)),
    Check::new(&["ex-4.1/distance-bound"], Run::One(distance_bound)),
    Check::new(&["ex-4.1/limit-cycle"], Run::One(limit_cycle)),
    Check::new(&["ex-4.1/averaged-field"], Run::One(averaged_field)),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
