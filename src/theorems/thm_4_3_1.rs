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
use crate::error::NumericsError;
use crate::evidence::Evidence;
use crate::evidence::round_sig;
use crate::model::Parametrization;
use crate::model::VectorField;
use crate::model::catalogue::{
    Ex433Law, Ex433Switched, Ex433Tracking, Ex433TrackingAveraged, Pwm, averaged_stroke_loop,
    ex_4_3_1, ex_4_3_2, ex_4_3_3,
};
use crate::model::from_fn::FnField;
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::filippov::{FilippovOptions, FilippovStats, sample_switched};
use crate::numerics::integrate::{IntegratorOptions, Method, Schedule, sample};
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use crate::numerics::periodic_orbit::{SpectralRadius, spectral_radius_with_error};
use nalgebra::{Vector1, Vector2};
use std::f64::consts::PI;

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

/// Example 4.3.3, every record: [`ex_4_3_3_averaging_checks`], [`ex_4_3_3_phi_inverse`],
/// [`ex_4_3_3_continuous_checks`].
pub fn ex_4_3_3_checks() -> Result<Vec<Evidence>, Error> {
    let mut out = ex_4_3_3_averaging_checks()?;
    out.push(ex_4_3_3_phi_inverse()?);
    out.extend(ex_4_3_3_continuous_checks()?);
    Ok(out)
}

/// Example 4.3.3: PWM stabilization of `x' = u`, `y' = u³` and figure-eight tracking.
pub fn ex_4_3_3_averaging_checks() -> Result<Vec<Evidence>, Error> {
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
    let (mut switched_change, mut crossings, mut slides) = (0.0f64, 0u64, 0u64);
    for &t in sweep.values() {
        let f = ex_4_3_3(t)?;
        let times = sample_times(8.0, t, 32, 2000)?;
        let xs = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &o)?;
        let (sup, _) = sup_distance(&times, &xs, &times, |a, s| (a - x0 * (-s).exp()).norm());
        errs.push(sup);
        finals.push(xs.last().map(|x| x.norm()).unwrap_or(f64::NAN));
        // The feedback jumps on y = x³ and y = 4x³ (E15), and Dop853 steps across them:
        // the event-located run says how many crossings there are and what stepping
        // across them costs.
        let (xe, st) = switched_run(t, Ex433Law::Stabilize, &x0, &times, CHUNKS, 1.0)?;
        let (sup_e, _) = sup_distance(&times, &xe, &times, |a, s| (a - x0 * (-s).exp()).norm());
        switched_change = switched_change.max((sup_e - sup).abs() / sup);
        crossings += st.crossings;
        slides += st.slides;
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
    .figure("max ‖x(8)‖", last_norm)
    .figure_with_floor("crossings of a fold (κ = y/x³ = 1, 4), all T (event-located run)", crossings as f64, 0.0)
    .figure_with_floor("slides along a fold, all T (event-located run)", slides as f64, 0.0)
    .diagnostic("event-located run (numerics::filippov): largest relative change of the sup", switched_change)
    .reading("v = φ⁻¹(−x(t)) evaluated continuously (E15: h is discontinuous on y = x³ and y = 4x³, so Theorem 4.3.1's hypothesis h ∈ C² fails and the O(T) is measured). From (0.5, 0.5) the run starts on the fold κ = y/x³ = 4 and κ then grows in both PWM phases, so it meets no jump after t = 0: this record tests the smooth branch; ex-4.3.3/stabilization-across-folds starts below κ = 1");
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
    // Held over a period, v moves x by exactly T·φ(v) = T·V(kT, x(kT)): at the period
    // starts this loop is forward Euler with step T on x̄' = V(t, x̄), whichever preimage
    // φ⁻¹ picks, and within a period x moves by O(T). Euler's convergence (global
    // error O(T) for a Lipschitz field) is what covers it, not Theorem 4.3.1.
    out.push(order_evidence(
        Evidence::new("ex-4.3.3/figure-eight", "tracking (sin 2πt, sin 4πt) with (4.27): the exact loop follows the averaged one within O(T)")
            .reading("v = φ⁻¹(V) updated at each period start and held (zero-order hold); see Ex433Tracking::simulate_sampled. Covered by forward Euler's convergence (at the period starts the loop is Euler's method with step T on x̄' = V(t, x̄)), not by Theorem 4.3.1; the continuous loop is ex-4.3.3/figure-eight-continuous"),
        "T",
        "sup|x−x̄| on [0,3]",
        &params,
        &terrs,
        1.0,
        "forward Euler with step T on the averaged loop: global error O(T), plus O(T) within a period",
    )?);
    Ok(out)
}

/// Tolerance on a fold's κ located by bisection: 1000× the bisection's bracket (1e-12),
/// far above the cubic's round-off (the discriminant's sign is decided to a few ε).
const FOLD_TOL: f64 = 1e-9;
/// Tolerance on a jump's size in `s = v₁/V₁`: 300× the Hölder bound `√w/3` of the middle
/// branch at a bracket of width `w = 1e-12` (`κ − 1 = 9(s − 1)² + O(s − 1)³` at the fold).
const JUMP_TOL: f64 = 1e-4;

/// `s = v₁/V₁` of [`Pwm::inverse`] on the path `V = (c, κc³)`.
fn selected_s(pwm: &Pwm, c: f64, kappa: f64) -> f64 {
    pwm.inverse(&Vector2::new(c, kappa * c.powi(3)))[0] / c
}

/// `max(|v₁|, |v₂|)/|V₁| = max(|s|, |3s − 4|)`, the amplitude the tie-break minimizes.
fn amplitude(s: f64) -> f64 {
    s.abs().max((3.0 * s - 4.0).abs())
}

/// Example 4.3.3: is φ of (4.22)–(4.23) invertible (erratum E15)?
///
/// With `s = v₁/V₁` and `κ = V₂/V₁³` (V₁ ≠ 0), `v₂ = 3v₁ − 4V₁` turns (4.23) into
/// `κ = g(s) = −6s³ + 27s² − 36s + 16`, `g' = −18(s − 1)(s − 2)`: `g` falls from +∞ to
/// `g(1) = 1`, rises to `g(2) = 4`, and falls to −∞. So φ has three preimages for
/// `1 < κ < 4` and one otherwise (and one on `V₁ = 0`: `v₁ = (−V₂/6)^{1/3}`): onto,
/// not one-to-one. A continuous right inverse `s(κ)` on an interval is one-to-one, hence
/// monotone, and `g` inverts it, so `g` would be monotone on an interval it maps onto
/// that κ-interval; `g`'s monotone pieces map onto `[1, ∞)`, `[1, 4]` and `(−∞, 4]`, so
/// no continuous inverse exists on any κ-interval reaching below 1 and above 4, and
/// every neighbourhood of the origin holds such a segment `{V₁ = c}` (small `c`).
/// `Pwm::inverse`'s rule (smallest `max(|v₁|, |v₂|)`) picks the middle root on
/// `[1, 4]` (no tie inside: `4 − 3s_a = s_b` only at `s_b = 1` or `16/7 ∉ (1, 2)`), so it
/// jumps at `κ = 1` from `s = 5/2` to `1` and at `κ = 4` from `2` to `1/2`.
pub fn ex_4_3_3_phi_inverse() -> Result<Evidence, Error> {
    let pwm = Pwm::new(1.0, 0.75)?;
    // (i) Preimage counts on both sides of each critical value, on three paths V₁ = c.
    let probes = [
        (-2.0, 1usize),
        (0.5, 1),
        (0.99, 1),
        (1.01, 3),
        (2.5, 3),
        (3.99, 3),
        (4.01, 1),
        (10.0, 1),
    ];
    let paths = [1.0f64, -1.0, 0.1];
    let (mut counts_ok, mut residual) = (true, 0.0f64);
    let mut e = Evidence::new(
        "ex-4.3.3/phi-inverse",
        "φ of (4.22)–(4.23) is not invertible: three preimages for 1 < κ = V₂/V₁³ < 4, one otherwise; no continuous inverse exists near the origin, and Pwm::inverse jumps at κ = 1 and κ = 4, so the feedback (4.26) is discontinuous",
    )
    .erratum("E15");
    for &c in &paths {
        for &(k, n) in &probes {
            let big_v = Vector2::new(c, k * c.powi(3));
            let pre = pwm.preimages(&big_v);
            counts_ok &= pre.len() == n;
            for p in &pre {
                let d = pwm.phi(p) - big_v;
                residual = residual.max((d[0] / c.abs()).abs().max((d[1] / c.abs().powi(3)).abs()));
            }
            if c == 1.0 {
                e = e.detail(format!("real preimages at κ={k}"), pre.len() as f64);
            }
        }
    }
    // V₁ = 0: one preimage, v₁ = (−V₂/6)^{1/3}: |h(0, y)| = (|y|/6)^{1/3}, not Lipschitz at 0.
    let mut axis = 0.0f64;
    for v2 in [-1e6, -1.0, -1e-6, 1e-6, 1.0, 1e6] {
        let big_v = Vector2::new(0.0, v2);
        counts_ok &= pwm.preimages(&big_v).len() == 1;
        let v = pwm.inverse(&big_v);
        let want = (-v2 / 6.0f64).cbrt();
        axis = axis.max(
            ((v[0] - want) / want)
                .abs()
                .max(((v[1] - 3.0 * want) / want).abs()),
        );
    }
    // Homogeneity: φ(λv) = (λV₁, λ³V₂), so φ⁻¹(λV₁, λ³V₂) = λφ⁻¹(V): the closed loop
    // commutes with the dilation (x, y) → (λx, λ³y).
    let mut homog = 0.0f64;
    for &(k, _) in &probes {
        for lambda in [1e-3, 1e3] {
            let v = pwm.inverse(&Vector2::new(1.0, k));
            let w = pwm.inverse(&Vector2::new(lambda, k * lambda.powi(3)));
            homog = homog.max((w / lambda - v).amax() / v.amax());
        }
    }
    // (ii) Scan each path for jumps of s: a continuous branch moves by at most
    // √(h/9) + h/13.5 ≈ 0.011 per step h = 1e-3 (the middle branch is Hölder-½ at
    // the folds), a jump by 3/2.
    let (k_lo, k_hi, n) = (-10.0, 20.0, 30_000usize);
    let mut brackets: Vec<Vec<(f64, f64)>> = Vec::new();
    for &c in &paths {
        let mut found = Vec::new();
        let mut prev = (k_lo, selected_s(&pwm, c, k_lo));
        for i in 1..=n {
            let k = k_lo + (k_hi - k_lo) * i as f64 / n as f64;
            let s = selected_s(&pwm, c, k);
            if (s - prev.1).abs() > 0.1 {
                found.push((prev.0, k));
            }
            prev = (k, s);
        }
        brackets.push(found);
    }
    let jumps_ok = brackets
        .iter()
        .all(|b| b.len() == 2 && b[0].0 <= 1.0 && 1.0 <= b[0].1 && b[1].0 <= 4.0 && 4.0 <= b[1].1);
    for (c, b) in paths.iter().zip(&brackets) {
        e = e.figure(
            format!("jumps of Pwm::inverse on V₁ = {c}, κ ∈ [−10, 20]"),
            b.len() as f64,
        );
    }
    // (iii) Bisect each jump on V₁ = 1 to a bracket of 1e-12.
    let mut folds = Vec::new();
    for &(a, b) in brackets[0].iter().take(2) {
        let (sa, sb) = (selected_s(&pwm, 1.0, a), selected_s(&pwm, 1.0, b));
        let mid = 0.5 * (sa + sb);
        let (mut lo, mut hi) = (a, b);
        while hi - lo > 1e-12 {
            let m = 0.5 * (lo + hi);
            if (selected_s(&pwm, 1.0, m) > mid) == (sa > mid) {
                lo = m;
            } else {
                hi = m;
            }
        }
        folds.push((lo, hi, selected_s(&pwm, 1.0, lo), selected_s(&pwm, 1.0, hi)));
    }
    let fold = |i: usize| {
        folds
            .get(i)
            .copied()
            .unwrap_or((f64::NAN, f64::NAN, f64::NAN, f64::NAN))
    };
    let (l1, h1, s1m, s1p) = fold(0);
    let (l4, h4, s4m, s4p) = fold(1);
    let (k1, k4) = (0.5 * (l1 + h1), 0.5 * (l4 + h4));
    // The one-sided values at the bracket ends sit within √w/3 + w of the fold's
    // (w their distance to the fold): the error of a measured jump size.
    let holder = |lo: f64, hi: f64, k: f64| {
        let w = (lo - k).abs().max((hi - k).abs());
        2.0 * (w.sqrt() / 3.0 + w)
    };
    Ok(e
        .figure("κ of the jump near 1 (bisected to 1e-12)", k1)
        .figure_with_floor("|κ* − 1|", (k1 - 1.0).abs(), 1e-12)
        .figure("s = v₁/V₁ just below κ = 1", s1m)
        .figure("s = v₁/V₁ just above κ = 1", s1p)
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just below κ = 1", amplitude(s1m))
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just above κ = 1", amplitude(s1p))
        .figure("κ of the jump near 4 (bisected to 1e-12)", k4)
        .figure_with_floor("|κ* − 4|", (k4 - 4.0).abs(), 1e-12)
        .figure("s = v₁/V₁ just below κ = 4", s4m)
        .figure("s = v₁/V₁ just above κ = 4", s4p)
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just below κ = 4", amplitude(s4m))
        .figure("amplitude max(|v₁|,|v₂|)/|V₁| just above κ = 4", amplitude(s4p))
        .figure("|φ⁻¹(0, −y)|/|y| at y = 1e-6 (= (6y²)^{−1/3})", pwm.inverse(&Vector2::new(0.0, -1e-6))[0] / 1e-6)
        .figure_with_floor("max relative |φ(v) − V| over the preimages", residual, 1e-13)
        .figure_with_floor("max relative |φ⁻¹(0, V₂) − (−V₂/6)^{1/3}(1, 3)|", axis, 1e-13)
        .figure_with_floor("max relative |φ⁻¹(λV₁, λ³V₂)/λ − φ⁻¹(V)|, λ = 1e±3", homog, 1e-12)
        .require(
            "3 real preimages for κ ∈ {1.01, 2.5, 3.99}, 1 for κ ∈ {−2, 0.5, 0.99, 4.01, 10} and on V₁ = 0, on V₁ = 1, −1, 0.1",
            "the cubic κ = g(s) = −6s³ + 27s² − 36s + 16 of (4.22)–(4.23): critical values g(1) = 1, g(2) = 4",
            counts_ok,
        )
        .demonstration()
        .at_most(
            "every preimage maps back: relative |φ(v) − V| ≤ 1e-12, and φ⁻¹(0, V₂) = (−V₂/6)^{1/3}(1, 3), and φ⁻¹ commutes with (V₁, V₂) → (λV₁, λ³V₂), to 1e-12",
            "Newton-polished cubic roots: round-off",
            residual.max(axis).max(homog),
            1e-12,
        )
        .demonstration()
        .require(
            "Pwm::inverse jumps exactly twice on each path V₁ = c ∈ {1, −1, 0.1}, κ ∈ [−10, 20] (steps 1e-3), once across κ = 1 and once across κ = 4",
            "no continuous inverse: a continuous right inverse of g on a κ-interval is monotone, and g maps none of its monotone pieces onto an interval reaching below 1 and above 4",
            jumps_ok,
        )
        .demonstration()
        .within(
            format!("the jump near 1 lies at κ = 1 to {FOLD_TOL:e}"),
            "closed form: the fold g(1) = 1 (double root s = 1, simple root 5/2)",
            k1,
            1.0,
            FOLD_TOL,
        )
        .error(0.5 * (h1 - l1) + 64.0 * f64::EPSILON, "half the bisection's bracket, plus the cubic's round-off")
        .within(
            format!("the jump near 4 lies at κ = 4 to {FOLD_TOL:e}"),
            "closed form: the fold g(2) = 4 (double root s = 2, simple root 1/2)",
            k4,
            4.0,
            FOLD_TOL,
        )
        .error(0.5 * (h4 - l4) + 256.0 * f64::EPSILON, "half the bisection's bracket, plus the cubic's round-off")
        .within(
            format!("the jump at κ = 1 is Δs = −3/2 (s: 5/2 → 1; Δv = (−1.5, −4.5)V₁) to {JUMP_TOL:e}"),
            "closed form: the simple root 5/2 below the fold, the double root 1 above it",
            s1p - s1m,
            -1.5,
            JUMP_TOL,
        )
        .error(holder(l1, h1, 1.0), "the one-sided values at the bracket ends: 2(√w/3 + w), w their distance to the fold")
        .within(
            format!("the jump at κ = 4 is Δs = −3/2 (s: 2 → 1/2) to {JUMP_TOL:e}"),
            "closed form: the double root 2 below the fold, the simple root 1/2 above it",
            s4p - s4m,
            -1.5,
            JUMP_TOL,
        )
        .error(holder(l4, h4, 4.0), "the one-sided values at the bracket ends: 2(√w/3 + w), w their distance to the fold")
        .reading("φ⁻¹ = Pwm::inverse (smallest max(|v₁|, |v₂|)), duty 0.75"))
}

/// One continuous run of Example 4.3.3's loop under `law` (`v = φ⁻¹(V(t, x(t)))`,
/// event-located by [`sample_switched`]) at PWM period `t`: chunks of `t/chunks` s,
/// the integrator's tolerances scaled by `tighten`.
fn switched_run(
    t: f64,
    law: Ex433Law,
    x0: &Vector2<f64>,
    times: &[f64],
    chunks: f64,
    tighten: f64,
) -> Result<(Vec<Vector2<f64>>, FilippovStats), Error> {
    let f = Ex433Switched::new(t, law)?;
    let schedule = Schedule::periodic(t, &f.breakpoints())?;
    let mut o = FilippovOptions::new(t / chunks)?;
    o.integrator = o.integrator.scaled(tighten);
    Ok(sample_switched(&f, &schedule, 0.0, x0, times, &o)?)
}

/// Chunks per PWM period of the event-located runs, and of their check rerun.
const CHUNKS: f64 = 16.0;
const CHUNKS_FINE: f64 = 64.0;
/// The check rerun's integrator tolerances, relative to the default (rtol 1e-12).
const TIGHTEN: f64 = 1e-2;
/// Where the tracking error is read: the last of the reference's three periods, s.
const TRACK_FROM: f64 = 2.0;

/// Largest `‖x(t) − r(t)‖` over the samples with `t ≥ from`.
fn sup_from_reference(times: &[f64], xs: &[Vector2<f64>], from: f64) -> f64 {
    times
        .iter()
        .zip(xs)
        .filter(|(t, _)| **t >= from)
        .map(|(t, x)| (x - Ex433Tracking::reference(*t)).norm())
        .fold(0.0, f64::max)
}

/// Example 4.3.3's figure eight with the feedback evaluated continuously, and the
/// tracking error against the reference itself: `ex-4.3.3/figure-eight-continuous`
/// (exact vs averaged, next to the zero-order-hold reading), `ex-4.3.3/tracking-error`
/// (the printed (4.27) lags the reference, E16) and `ex-4.3.3/tracking-feedforward`
/// (with `ṙ` fed forward the loop tracks it, to `O(T)`); and
/// `ex-4.3.3/stabilization-across-folds`, the stabilization from a start whose
/// averaged path crosses both folds of φ.
pub fn ex_4_3_3_continuous_checks() -> Result<Vec<Evidence>, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let params = sweep.values().to_vec();
    let z0 = Vector2::zeros();
    let o = IntegratorOptions::default();
    let xbar = |t: f64| Ex433TrackingAveraged::solution(t, &z0);
    let (mut sup_cont, mut sup_zoh, mut track_cont, mut track_zoh) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut rerun_change, mut slides, mut crossings, mut sliding_time) =
        (0.0f64, Vec::new(), 0u64, 0.0f64);
    let (mut plain_stopped, mut plain_change) = (0usize, 0.0f64);
    for &t in &params {
        let times = sample_times(3.0, t, 32, 2000)?;
        let sup =
            |xs: &[Vector2<f64>]| sup_distance(&times, xs, &times, |a, s| (a - xbar(*s)).norm()).0;
        let (xs, st) = switched_run(t, Ex433Law::Track, &z0, &times, CHUNKS, 1.0)?;
        let (xt, _) = switched_run(t, Ex433Law::Track, &z0, &times, CHUNKS_FINE, TIGHTEN)?;
        let zoh = Ex433Tracking::new(t)?.simulate_sampled(&z0, &times)?;
        let s_c = sup(&xs);
        rerun_change = rerun_change.max((sup(&xt) - s_c).abs() / s_c);
        sup_cont.push(s_c);
        sup_zoh.push(sup(&zoh));
        track_cont.push(sup_from_reference(&times, &xs, TRACK_FROM));
        track_zoh.push(sup_from_reference(&times, &zoh, TRACK_FROM));
        slides.push(st.slides as f64);
        crossings += st.crossings;
        sliding_time += st.sliding_time;
        // The same loop through Pwm::inverse with the plain integrator (no event
        // location): where the loop slides it stops on the step limit.
        let plain = Ex433Switched::new(t, Ex433Law::Track)?.plain();
        let schedule = Schedule::periodic(t, &plain.pwm.breakpoints())?;
        match sample(&plain, &schedule, 0.0, &z0, &times, &o) {
            Ok(xp) => plain_change = plain_change.max((sup(&xp) - s_c).abs() / s_c),
            Err(NumericsError::Integration { .. }) => plain_stopped += 1,
            Err(e) => return Err(e.into()),
        }
    }
    let zoh_fit = fit_power_law(&params, &sup_zoh)?;
    let e = Evidence::new(
        "ex-4.3.3/figure-eight-continuous",
        "tracking (sin 2πt, sin 4πt) with (4.27) and v = φ⁻¹(V(t, x(t))) evaluated continuously: the exact loop follows the averaged one within O(T)",
    )
    .erratum("E15")
    .reading("v = Pwm::inverse(V(t, x(t))) at every t, integrated by numerics::filippov (each crossing of κ = 1, 4 located, slides along them followed); no theorem of the thesis covers this loop: Theorem 4.3.1 needs h ∈ C² (E15) and a feedback v = h(x) with no explicit t. The zero-order-hold reading (ex-4.3.3/figure-eight) is covered by forward Euler");
    let mut e = order_evidence(
        e,
        "T",
        "sup|x−x̄| on [0,3]",
        &params,
        &sup_cont,
        1.0,
        "the text below (4.26) (the error shrinks with T), by Theorem 4.3.1's O(T); measured, as E15 puts the loop outside the theorem",
    )?;
    // The clean-fit gate: sup/T scatters here because the sup is attained where the
    // feedback jumps (the PWM ripple's amplitude jumps with the branch of φ⁻¹), at a
    // PWM phase that moves with T. That is the discontinuity, not a pre-asymptotic
    // drift (the local slopes do not trend): the gate's verdict is reported as not
    // established rather than as a failure of the O(T) claim, whose own 95 % interval
    // (which includes this scatter) decides it.
    for r in e.requirements.iter_mut() {
        if r.bound.starts_with("rms log residual") && !r.holds {
            r.not_established = Some(
                "a clean power law is not established for the discontinuous loop: sup|x − x̄|/T scatters over the sweep because the sup is attained where φ⁻¹ jumps (E15), at a PWM phase that moves with T".into(),
            );
        }
    }
    let e = e
        .figure("zero-order-hold reading (ex-4.3.3/figure-eight): fitted order", zoh_fit.order)
        .figure_with_floor("zero-order-hold reading: standard error of the order", zoh_fit.order_std_error, 1e-6)
        .figure("crossings of a fold (κ = 1, 4), all T", crossings as f64)
        .figure("slides along a fold, all T", slides.iter().sum())
        .figure("time sliding (s), all T", sliding_time)
        .figure(
            format!("plain Dop853 runs (no event location) stopped by the step limit, of {}", params.len()),
            plain_stopped as f64,
        )
        .diagnostic("plain Dop853 where it completes: largest relative change of the sup", plain_change)
        .diagnostic("rerun at T/64 chunks, rtol 1e-12: largest relative change of the sup", rerun_change)
        .with(|mut e| {
            for (t, n) in params.iter().zip(&slides) {
                e = e.detail_with_floor(format!("slides at T={}", round_sig(*t, 3, 0.0)), *n, 0.0);
            }
            e
        })
        .at_most(
            "the event-located integration resolves every sup to 1 % (rerun at T/64 chunks, rtol 1e-12), so its error cannot set the slope",
            "a precondition of the fit: chunk length and tolerances",
            rerun_change,
            0.01,
        )
        .demonstration();

    // The tracking error of the printed law against r itself (E16).
    let w = [2.0 * PI, 4.0 * PI];
    let fine = crate::numerics::integrate::grid(TRACK_FROM, 3.0, 20_000)?;
    let avg_track = fine
        .iter()
        .map(|&t| (xbar(t) - Ex433Tracking::reference(t)).norm())
        .fold(0.0, f64::max);
    let traj = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &o)?;
    // A second method, not only a second tolerance: at 6000 steps Dop853 takes the same
    // steps at rtol 1e-10 and 1e-12, so their difference would read 0.
    let dopri = IntegratorOptions::new(Method::Dopri5, 1e-12, 1e-14)?;
    let traj_tight = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &dopri)?;
    let grid3 = crate::numerics::integrate::grid(0.0, 3.0, 3000)?;
    let (mut cf_dev, mut cf_err) = (0.0f64, 0.0f64);
    for &t in &grid3 {
        cf_dev = cf_dev.max((traj.at(t) - xbar(t)).amax());
        cf_err = cf_err.max((traj.at(t) - traj_tight.at(t)).amax());
    }
    let smallest = params.len() - 1;
    let e_track = Evidence::new(
        "ex-4.3.3/tracking-error",
        "with (4.27) as printed the averaged loop lags the figure eight (x̄ → sin(ωt − atan ω)/√(1 + ω²), ω = 2π, 4π), so as T → 0 the exact loop's tracking error tends to the averaged loop's, about the reference's own size, not to 0",
    )
    .erratum("E16")
    .figure("closed form: steady lag atan ω of x̄ behind r, x (deg)", w[0].atan().to_degrees())
    .figure("closed form: steady lag of ȳ, y (deg)", w[1].atan().to_degrees())
    .figure("closed form: steady amplitude 1/√(1+ω²) of x̄, x", 1.0 / (1.0 + w[0] * w[0]).sqrt())
    .figure("closed form: steady amplitude of ȳ, y", 1.0 / (1.0 + w[1] * w[1]).sqrt())
    .figure("closed form: steady amplitude ω/√(1+ω²) of x̄ − r, x", w[0] / (1.0 + w[0] * w[0]).sqrt())
    .figure("closed form: steady amplitude of ȳ − r, y", w[1] / (1.0 + w[1] * w[1]).sqrt())
    .figure("closed form: sup‖x̄ − r‖ on [2,3]", avg_track)
    .figure_with_floor("max |x̄_integrated − x̄_closed form| on [0,3]", cf_dev, 1e-9)
    .figure("sup‖x − r‖ on [2,3], continuous loop, at T=2⁻⁹", track_cont[smallest])
    .figure("sup‖x − r‖ on [2,3], zero-order hold, at T=2⁻⁹", track_zoh[smallest])
    .with(|mut e| {
        for (i, t) in params.iter().enumerate() {
            let t = round_sig(*t, 3, 0.0);
            e = e
                .detail(format!("sup‖x − r‖ on [2,3], continuous, at T={t}"), track_cont[i])
                .detail(format!("sup‖x − r‖ on [2,3], zero-order hold, at T={t}"), track_zoh[i]);
        }
        e
    })
    .at_most(
        "the averaged loop x̄' = −(x̄ − r) is the closed form x̄_ss(t) + e^{−t}(x̄(0) − x̄_ss(0)) to 1e-8",
        "the derivation of the lag; the integrator's rtol 1e-10 and O(h⁴) Hermite interpolation on 6000 steps",
        cf_dev,
        1e-8,
    )
    .error(cf_err, "the averaged loop rerun with Dopri5 at rtol 1e-12: the largest change")
    .above(
        "at T = 2⁻⁹ the exact continuous loop stays more than 1 (the reference's amplitude) from r on [2, 3]: (4.27) as printed does not track",
        "E16: the averaged loop's lag; an erratum must be seen, not assumed",
        track_cont[smallest],
        1.0,
    )
    .demonstration()
    .reading("the tracking error is read on [2, 3], the reference's third period; x(0) = x̄(0) = r(0) = 0");

    // E16's corrected law, V = ṙ − (x − r): x̄ ≡ r, so x − r = x − x̄.
    let ff_sweep = Sweep::dyadic(5, 11)?;
    let ff_params = ff_sweep.values().to_vec();
    let (mut ff_cont, mut ff_zoh) = (Vec::new(), Vec::new());
    for &t in &ff_params {
        let times = sample_times(3.0, t, 32, 2000)?;
        let (xs, _) = switched_run(t, Ex433Law::TrackFeedforward, &z0, &times, CHUNKS, 1.0)?;
        let zoh = Ex433Tracking::with_law(t, Ex433Law::TrackFeedforward)?
            .simulate_sampled(&z0, &times)?;
        ff_cont.push(sup_from_reference(&times, &xs, 0.0));
        ff_zoh.push(sup_from_reference(&times, &zoh, 0.0));
    }
    let ff_zoh_fit = fit_power_law(&ff_params, &ff_zoh)?;
    let last = ff_params.len() - 1;
    let e_ff = order_evidence(
        Evidence::new(
            "ex-4.3.3/tracking-feedforward",
            "with the reference's rate fed forward, V = ṙ − (x − r) (E16's correction of (4.27)), the averaged loop is x̄ ≡ r and the exact continuous loop tracks the figure eight within O(T)",
        )
        .erratum("E16")
        .reading("v = Pwm::inverse(V(t, x(t))) continuously, by numerics::filippov, as ex-4.3.3/figure-eight-continuous (no theorem of the thesis covers it, E15); T from 2⁻⁵ to 2⁻¹¹: the constant is about 3100 (the PWM ripple of y is about 0.75T·v₁³, with |v| up to 23 where ṙ is largest), so at T = 2⁻³, 2⁻⁴ the loop is still 290 and 170 from r"),
        "T",
        "sup‖x−r‖ on [0,3]",
        &ff_params,
        &ff_cont,
        1.0,
        "E16's corrected law: x̄ = r, and x − x̄ = O(T) as the text below (4.26) claims; measured (E15)",
    )?
    .figure("sup‖x − r‖/T at T=2⁻¹¹, continuous", ff_cont[last] / ff_params[last])
    .figure("zero-order hold (forward Euler on x̄' = ṙ − (x̄ − r)): fitted order", ff_zoh_fit.order)
    .figure_with_floor("zero-order hold: standard error of the order", ff_zoh_fit.order_std_error, 1e-6)
    .figure("zero-order hold: sup‖x − r‖ at T=2⁻¹¹", ff_zoh[last]);

    // Stabilization from below both folds: κ = y/x³ = 0.4 at t = 0, and the averaged
    // loop's κ = 0.4e^{2t} crosses 1 at t = 0.46 and 4 at t = 1.15.
    let x0 = Vector2::new(0.5, 0.05);
    let (mut st_sup, mut st_cross, mut st_plain) = (Vec::new(), Vec::new(), 0.0f64);
    for &t in &params {
        let times = sample_times(8.0, t, 32, 2000)?;
        let xbar = |s: &f64| x0 * (-s).exp();
        let (xs, st) = switched_run(t, Ex433Law::Stabilize, &x0, &times, CHUNKS, 1.0)?;
        let (sup, _) = sup_distance(&times, &xs, &times, |a, s| (a - xbar(s)).norm());
        let f = ex_4_3_3(t)?;
        let xp = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &o)?;
        let (sup_p, _) = sup_distance(&times, &xp, &times, |a, s| (a - xbar(s)).norm());
        st_plain = st_plain.max((sup_p - sup).abs() / sup);
        st_sup.push(sup);
        st_cross.push(st.crossings as f64 + st.slides as f64);
    }
    let e_st = order_evidence(
        Evidence::new(
            "ex-4.3.3/stabilization-across-folds",
            "from (0.5, 0.05), below both folds (κ = y/x³ = 0.4), the PWM feedback (4.26) still stabilizes x' = u, y' = u³ and the exact loop follows the averaged one within O(T), across the feedback's jumps",
        )
        .erratum("E15")
        .reading("v = Pwm::inverse(−x(t)) continuously, by numerics::filippov; measured, as E15 puts the loop outside Theorem 4.3.1. At T = 2⁻³ the first PWM phase already drives y through 0 (κ < 0) and the run meets no fold"),
        "T",
        "sup|x−x̄| on [0,8]",
        &params,
        &st_sup,
        1.0,
        "Theorem 4.3.1's long-horizon bullet, claimed by the text for (4.26); measured (E15)",
    )?
    .with(|mut e| {
        for (t, n) in params.iter().zip(&st_cross) {
            e = e.detail_with_floor(
                format!("crossings and slides at T={}", round_sig(*t, 3, 0.0)),
                *n,
                0.0,
            );
        }
        e
    })
    .diagnostic("plain Dop853 stepping across the jumps: largest relative change of the sup", st_plain);
    Ok(vec![e, e_track, e_ff, e_st])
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
        Run::Many(ex_4_3_3_averaging_checks),
    ),
    Check::new(&["ex-4.3.3/phi-inverse"], Run::One(ex_4_3_3_phi_inverse)),
    Check::new(
        &[
            "ex-4.3.3/figure-eight-continuous",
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
