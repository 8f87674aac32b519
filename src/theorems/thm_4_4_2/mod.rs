//! Theorem 4.4.2 and Lemma 4.4.1 (averaging with a fast linear actuator), Example 4.4.1.
//!
//! **Theorem 4.4.2.** For `x' = f(x, z)` (4.33), `εz' = A_z z + g(x, t)` (4.34),
//! `g` `T`-periodic, `A_z` Hurwitz: the fast system has a unique `T`-periodic
//! steady state `h_T(x, t)`; if the origin of `x' = f̄_T(x) = (1/T)∫ f(x, h_T(x,t)) dt`
//! is exponentially stable, then for small `ε` and `T` there is a unique, locally
//! exponentially stable `T`-periodic orbit with `‖x_{T,ε}‖ ≤ k(ε + T)` and
//! `‖z_{T,ε} − h_T(0, t)‖ ≤ k(ε + T)`; if `p̄(0, 0) = 0` both bounds are `kT`.
//!
//! **Lemma 4.4.1** is the same with `g = g(v, t)` and a feedback `v = l(x)`.
//!
//! **Example 4.4.1** (4.42): `x' = 2z² − 1`, `εz' = −z + (√(ε²+T²)/T)(1 − x) sin(t/T)`,
//! `h_T(l(x), t) = (1 − x) sin(t/T − φ)`, `φ = atan(ε/T)`, and the reduced systems
//! (4.43) (small ε), (4.44) (small T), (4.45) (both). Here `p̄(0, 0) = 0`.
//!
//! Readings: the forcing `sin(t/T)` has period `2πT`; the `z` of (4.45) is printed
//! `(1 − x) sin²(t/T − φ)` but must equal (4.43)'s `(1 − x) sin(t/T − φ)` (erratum E4).
//! The proof's sign of `p` (4.36) is `p = −(∂h_T/∂x) f`; with it `p̄ = 2(1 − x)y` as printed in (4.44).
//! `proof` evaluates the proof's (4.35)–(4.38) and Lemma 4.4.1's equation for `h_T` as printed
//! and corrected (errata E24, E25, E28).

mod forcing;
mod input;
mod large_t;
mod proof;
mod reduced;

use super::registry::{Check, Run};
use crate::averaging::two_timescale::steady_state;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::{Ex441, Offset442};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::periodic_orbit::{
    ShootingOptions, SpectralRadius, find_periodic_orbit, spectral_radius_with_error,
};
use crate::numerics::quadrature::PeriodicRule;
pub use forcing::forcing_ratio_check;
pub use input::{
    ex442_envelope_rate, input_formula_check, input_tradeoff_check, input_vs_eps_check,
    separation_ratio_check, z_bound_check,
};
pub use large_t::large_t_check;
use nalgebra::{SMatrix, Vector1, Vector2};
pub use reduced::reduced_systems_check;
use std::f64::consts::PI;

/// `h_T` by shooting on the fast system equals the closed form of Example 4.4.1.
pub fn steady_state_check() -> Result<Evidence, Error> {
    let (eps, t, x) = (0.05, 0.02, 0.3);
    let f = Ex441::new(eps, t)?;
    let a = SMatrix::<f64, 1, 1>::new(-1.0);
    let g = move |s: f64| Vector1::new(f.gain() * (1.0 - x) * (s / t).sin());
    let orbit = steady_state(&a, eps, g, 2.0 * PI * t, &[], &ShootingOptions::default())?;
    // tol 1e-12, rtol 1e-12, atol 1e-14.
    let tight = ShootingOptions::default().tighter(100.0);
    let orbit_t = steady_state(&a, eps, g, 2.0 * PI * t, &[], &tight)?;
    let run_err = orbit
        .samples
        .iter()
        .zip(&orbit_t.samples)
        .map(|(p, q)| (p - q).amax())
        .fold(0.0, f64::max);
    let dev = orbit
        .times
        .iter()
        .zip(&orbit.samples)
        .map(|(s, z)| (z[0] - f.slow_manifold(x, *s)).abs())
        .fold(0.0, f64::max);
    Ok(Evidence::new(
        "thm-4.4.2/steady-state/ex-4.4.1",
        "the T-periodic steady state of εz' = −z + l(x) sin(t/T) is h_T = (1 − x) sin(t/T − atan(ε/T))",
    )
    .figure_with_floor("max |h_T(shooting) − closed form|", dev, 1e-10)
    .figure("Floquet multiplier of the fast system", orbit.spectral_radius())
    .at_most("agreement to 1e-8", "integrator rtol 1e-10 over 256 samples", dev, 1e-8)
    .error(run_err, "the steady state shot again at tol and rtol 1e-12: the largest change over the samples")
    .below("unique and stable: |μ| < 1", "A_z = −1 Hurwitz: the multiplier is e^{−2πT/ε} by construction", orbit.spectral_radius(), 1.0)
    .demonstration())
}

/// The averaged field and `p̄` of (4.44), by quadrature of the definitions in Theorem 4.4.2,
/// and the sign of `p` (E19). The proof's line before (4.35) has
/// `εẏ = εż − ε∂h_T/∂t − ε(∂h_T/∂x)ẋ`, so `p = −(∂h_T/∂x) f`, whose mean is (4.44)'s
/// `p̄ = 2(1 − x)y`. (4.36) prints `+ε(∂h_ε/∂x) f`: with that sign the mean is
/// `−2(1 − x)y`, the opposite of (4.44). Both are measured here.
pub fn averaged_field_check() -> Result<Evidence, Error> {
    let f = Ex441::new(0.05, 0.02)?;
    let rule = PeriodicRule::new(&[], 64)?;
    let period = 2.0 * PI * f.t;
    let (mut worst, mut worst_plus, mut gap) = (0.0f64, 0.0f64, 0.0f64);
    for (x, y) in [(0.0, 0.0), (0.3, 0.1), (-0.5, 0.4), (1.2, -0.3)] {
        let m = rule.mean::<3>(period, 0.0, |s| {
            let h = f.slow_manifold(x, s);
            let dh_dx = -(s / f.t - f.phase_lag()).sin();
            let fx = 2.0 * (h + y) * (h + y) - 1.0;
            nalgebra::Vector3::new(fx, -dh_dx * fx, dh_dx * fx)
        });
        let printed = Vector2::new(
            (1.0 - x) * (1.0 - x) + 2.0 * y * y - 1.0,
            2.0 * (1.0 - x) * y,
        );
        worst = worst.max((Vector2::new(m[0], m[1]) - printed).amax());
        // With (4.36)'s + sign: the mean is −p̄ of (4.44).
        worst_plus = worst_plus.max((m[2] + printed[1]).abs());
        gap = gap.max((m[2] - printed[1]).abs());
    }
    Ok(Evidence::new(
        "eq-4.44/averaged-field",
        "f̄(x, y) = (1 − x)² + 2y² − 1 and p̄(x, y) = 2(1 − x)y, with p = −(∂h_T/∂x) f (the sign of the proof's line before (4.35)); (4.36)'s printed + gives −2(1 − x)y",
    )
    .figure_with_floor("max |quadrature − printed (4.44)|", worst, 1e-13)
    .figure_with_floor("max |p̄ with (4.36)'s + sign − (−2(1 − x)y)|", worst_plus, 1e-13)
    .figure("max |p̄ with (4.36)'s + sign − (4.44)'s p̄| over the test points", gap)
    .at_most("agreement to 1e-12", "64-node trapezoid exact for trigonometric polynomials of degree 3", worst, 1e-12)
    .demonstration()
    .at_most(
        "with (4.36)'s + sign the mean is −2(1 − x)y, to 1e-12",
        "p = +(∂h_T/∂x) f is the negative of the proof's previous line",
        worst_plus,
        1e-12,
    )
    .demonstration()
    .erratum("E19"))
}

/// Lemma 4.4.1 on (4.42): `p̄(0, 0) = 0`, so `‖x_T‖ ≤ kT` and `‖z_T − h_T(l(0), t)‖ ≤ kT`
/// with `k` independent of `ε`.
pub fn orbit_check() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let params = sweep.values().to_vec();
    let sh = ShootingOptions::default();
    let mut e = Evidence::new(
        "lemma-4.4.1/orbit/ex-4.4.1",
        "(4.42) has a unique, exponentially stable periodic orbit with sup|x_T| ≤ kT and sup|z_T − h_T(l(0),t)| ≤ kT, k uniform in ε (p̄(0,0) = 0)",
    );
    let (mut kmin, mut kmax, mut zk) = (f64::MAX, 0.0f64, 0.0f64);
    let mut radii = Vec::new();
    let mut fits = Vec::new();
    let mut zfits = Vec::new();
    for eps in [0.01, 0.05, 0.2] {
        let mut amps = Vec::new();
        let mut zs = Vec::new();
        for &t in &params {
            let f = Ex441::new(eps, t)?;
            // Upper ends between samples, not the sampled maxima.
            let (orb, bx, bz, _) = large_t::orbit_with_sups(eps, t, &sh)?;
            let (sup_x, sup_z) = (bx.upper, bz.upper);
            amps.push(sup_x);
            zs.push(sup_z);
            radii.push(spectral_radius_with_error(&f, &orb, &sh, 100.0)?);
            kmin = kmin.min(sup_x / t);
            kmax = kmax.max(sup_x / t);
            zk = zk.max(sup_z / t);
        }
        let fit = fit_power_law(&params, &amps)?;
        fits.push((eps, fit.order, fit.order_half_width()));
        let zfit = fit_power_law(&params, &zs)?;
        zfits.push((eps, zfit.order, zfit.order_half_width()));
        let expected = Some((1.0, super::generic::ORDER_TOLERANCE));
        e.sweeps.push(super::generic::sweep_data(
            "T",
            &format!("sup|x_T| at ε={eps}"),
            &params,
            &amps,
            &fit,
            expected,
        ));
        e.sweeps.push(super::generic::sweep_data(
            "T",
            &format!("sup|z_T − h_T| at ε={eps}"),
            &params,
            &zs,
            &zfit,
            expected,
        ));
        e = e
            .figure(format!("fitted order of sup|x_T| at ε={eps}"), fit.order)
            .figure(format!("fitted k at ε={eps}"), fit.constant);
    }
    let (rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    Ok(e.figure("min sup|x_T|/T", kmin)
        .figure("max sup|x_T|/T", kmax)
        .figure("max sup|z_T − h_T(l(0),t)|/T", zk)
        .figure("max Floquet multiplier modulus", rho)
        .figure("sweep span (max/min T)", sweep.span())
        .with(|mut e| {
            for (eps, order, se) in &fits {
                e = e
                    .within(
                        format!("order of sup|x_T| in T is 1 ± 0.1 at ε={eps}"),
                        "Lemma 4.4.1 with p̄(0,0) = 0",
                        *order,
                        1.0,
                        super::generic::ORDER_TOLERANCE,
                    )
                    .error(*se, "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error");
            }
            for (eps, order, hw) in &zfits {
                e = e
                    .figure(format!("fitted order of sup|z_T − h_T| at ε={eps}"), *order)
                    .within(
                        format!("order of sup|z_T − h_T(l(0),t)| in T is 1 ± 0.1 at ε={eps}"),
                        "Lemma 4.4.1, second bound: ‖z_T − h_T‖ ≤ kT",
                        *order,
                        1.0,
                        super::generic::ORDER_TOLERANCE,
                    )
                    .error(*hw, "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error");
            }
            e
        })
        .below(
            "sup|x_T|/T varies by less than 2× over ε ∈ {0.01, 0.05, 0.2}",
            "k independent of ε; 2× a chosen scale",
            kmax / kmin,
            2.0,
        )
        .regression()
        .at_most(
            "sup|z_T − h_T|/T ≤ 1",
            "Lemma 4.4.1, second bound; k = 1 chosen (measured constant ≈ 1/3)",
            zk,
            1.0,
        )
        .regression()
        .below("|μ| < 1", "locally exponentially stable", rho, 1.0)
        .error(
            rho_err,
            "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error)",
        )
        .reading("period 2πT; every sup an upper end between samples: the sampled maximum plus a slope allowance (numerics::compare::sup_along)"))
}

/// Lemma 4.4.1's `kT` bounds on (4.42) where `T ≪ ε` (`T = ε/512 … ε/8` at each
/// `ε ∈ {0.01, 0.05, 0.2}`): the asymptotic regime that [`orbit_check`]'s sweep
/// (`T = 2⁻⁹ … 2⁻³`, which crosses `T = ε` at ε = 0.01 and 0.05) does not stay in, and where
/// its local slopes drift.
pub fn orbit_small_t_check() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let sh = ShootingOptions::default();
    let mut e = Evidence::new(
        "lemma-4.4.1/orbit-small-T/ex-4.4.1",
        "(4.42) where T ≪ ε: sup|x_T| ≤ kT and sup|z_T − h_T(l(0),t)| ≤ kT with order 1 in T as T → 0 (p̄(0,0) = 0), k uniform in ε",
    )
    .reading("period 2πT; T = ε·2⁻⁹ … ε·2⁻³ at each ε (span 64); sups over a period: sampled maximum plus a slope allowance (numerics::compare::sup_along), the upper ends fitted");
    let mut reqs = Vec::new();
    let (mut kmax, mut kmin, mut zk) = (0.0f64, f64::MAX, 0.0f64);
    for eps in [0.01, 0.05, 0.2] {
        let params: Vec<f64> = sweep.values().iter().map(|k| eps * k).collect();
        let (mut xs, mut zs, mut xs_lo, mut zs_lo) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for &t in &params {
            // Upper ends between samples: x' = 2z² − 1; d/dt (z − h_T(l(0), t)) = ż − cos(t/T − φ)/T.
            let (bx, bz, _) = large_t::orbit_sups(eps, t, &sh)?;
            kmax = kmax.max(bx.upper / t);
            kmin = kmin.min(bx.lower / t);
            zk = zk.max(bz.upper / t);
            xs.push(bx.upper);
            zs.push(bz.upper);
            xs_lo.push(bx.lower);
            zs_lo.push(bz.lower);
        }
        for (what, vals, lo) in [
            ("sup|x_T|", &xs, &xs_lo),
            ("sup|z_T − h_T(l(0),t)|", &zs, &zs_lo),
        ] {
            let fit = fit_power_law(&params, vals)?;
            let fit_lo = fit_power_law(&params, lo)?;
            e.sweeps.push(super::generic::sweep_data(
                "T",
                &format!("{what} at ε={eps} (T = ε/512 … ε/8)"),
                &params,
                vals,
                &fit,
                Some((1.0, super::generic::ORDER_TOLERANCE)),
            ));
            e = e
                .figure(format!("fitted order of {what} at ε={eps}"), fit.order)
                .figure(
                    format!("its standard error at ε={eps}, {what}"),
                    fit.order_std_error,
                );
            reqs.push((
                format!("order of {what} in T is 1 ± 0.1 at ε={eps}"),
                fit.order,
                fit.order_half_width() + (fit.order - fit_lo.order).abs(),
            ));
        }
    }
    e = e
        .figure("min sup|x_T|/T", kmin)
        .figure("max sup|x_T|/T", kmax)
        .figure("max sup|z_T − h_T(l(0),t)|/T", zk)
        .figure("sweep span (max/min T)", sweep.span());
    for (bound, order, hw) in reqs {
        e = e
            .within(bound, "Lemma 4.4.1 with p̄(0,0) = 0: ≤ kT", order, 1.0, super::generic::ORDER_TOLERANCE)
            .error(hw, "the 95 % half-width of the log–log slope (Student's t × standard error) plus the change of the order when the sampled maxima are fitted instead of the upper ends");
    }
    Ok(e.below(
        "sup|x_T|/T varies by less than 2× over ε ∈ {0.01, 0.05, 0.2}",
        "k independent of ε; 2× a chosen scale (as lemma-4.4.1/orbit/ex-4.4.1)",
        kmax / kmin,
        2.0,
    )
    .regression())
}

/// `sup|x_T|` of an orbit of [`Offset442`] as an upper end between samples (the rate
/// `|ẋ| = |−x + z|` bounds the slope; numerics::compare::sup_along).
fn offset_sup(
    f: &Offset442,
    orb: &crate::numerics::periodic_orbit::PeriodicOrbit<2>,
    sh: &ShootingOptions,
) -> Result<crate::numerics::compare::SupBound, Error> {
    use crate::model::VectorField;
    Ok(crate::numerics::compare::sup_along(
        f,
        &crate::numerics::integrate::Schedule::none(),
        &orb.times,
        &orb.samples,
        |_, x| x[0].abs(),
        |s, x| f.eval(s, x)[0].abs(),
        &sh.integrator,
    )?)
}

/// Theorem 4.4.2 with `p̄(0, 0) ≠ 0`: the orbit's centre moves by `O(ε)`.
pub fn offset_check() -> Result<Evidence, Error> {
    let sh = ShootingOptions::default();
    let e = Evidence::new(
        "thm-4.4.2/offset/pbar-nonzero",
        "x' = −x + z, εz' = −z + (1 − x) sin(t/T): p̄(0,0) = a²/2 ≠ 0, so the orbit's mean sits at the averaged equilibrium x* = εa²/(2 + εa²) = O(ε), and sup|x_T| ≤ k(ε + T)",
    )
    .reading("constructed for this bullet (not in the thesis); a = T/√(T²+ε²); sup|x_T| an upper end between samples (numerics::compare::sup_along)");
    let (mut worst_mean, mut worst_k, mut min_shift) = (0.0f64, 0.0f64, f64::MAX);
    for t in [0.01, 0.04] {
        // ε ≤ T/2 keeps a² ≥ 0.8; for ε ≫ T the fast system filters the forcing
        // (a → 0) and the shift εa²/2 vanishes faster than ε.
        for eps in [t / 32.0, t / 8.0, t / 2.0] {
            let f = Offset442::new(eps, t)?;
            let orb = find_periodic_orbit(&f, &Vector2::zeros(), &sh)?;
            let a2 = f.gain().powi(2);
            let xstar = eps * a2 / (2.0 + eps * a2);
            let mean = orb.mean()[0];
            let sup_x = offset_sup(&f, &orb, &sh)?.upper;
            worst_mean = worst_mean.max((mean - xstar).abs() / (t * t));
            worst_k = worst_k.max(sup_x / (eps + t));
            min_shift = min_shift.min(xstar / eps);
        }
    }
    Ok(e.figure("max |mean x_T − x*| / T²", worst_mean)
        .figure("max sup|x_T| / (ε + T)", worst_k)
        .figure("min x*/ε", min_shift)
        .at_most(
            "|mean x_T − x*| ≤ T² on the grid",
            "the O(T²) law of thm-4.4.2/offset/second-order (order 1.99, constant 0.47 over T ∈ [0.005, 0.32]), with the constant's margin 2",
            worst_mean,
            1.0,
        )
        .regression()
        .at_most(
            "sup|x_T| ≤ 2(ε + T)",
            "Theorem 4.4.2: k(ε + T); k = 2 chosen (measured k ≈ 1)",
            worst_k,
            2.0,
        )
        .regression()
        .at_least(
            "x*/ε ≥ 0.25 for ε ≤ T/2: the shift is of order ε, not smaller",
            "p̄(0,0) = a²/2 ≠ 0: x* = εa²/(2 + εa²) in closed form",
            min_shift,
            0.25,
        )
        .demonstration())
}

/// Theorem 4.4.2's constants "independent of each other" (P7): its proof takes `T*(ε)` from
/// Theorem 4.2.1 and a `k₂` of unstated `ε`-dependence, and averages (4.37)–(4.38), whose `ȳ`
/// is fast, which needs `T` small against `ε`. On the `p̄(0, 0) ≠ 0` system of
/// [`offset_check`] the statement `sup|x_T| ≤ k(ε + T)` is measured on a grid of `ε` and `T`
/// from `T = ε/64` to `T = 64ε`.
///
/// The bound `k = 1 + T`: as `ε → 0`, `z = (1 − x) sin(t/T)` and `y = 1 − x` solves
/// `y' = 1 − (1 + sin(t/T))y`, whose periodic solution is `y = e^{T cos(t/T)}I₀(T)(1 + O(T))`,
/// so `sup|x_T| = e^T I₀(T) − 1 = T + 3T²/4 + O(T³)`; for `ε > 0` the fast system's lag scales
/// the ripple by `a = T/√(T² + ε²) ≤ 1` and shifts the centre by `x* = εa²/(2 + εa²) ≤ ε/2`
/// (`offset_check`). So `sup|x_T| ≤ ε/2 + T + 3T²/4 ≤ (1 + T)(ε + T)`, up to `O(εT + T³)`.
/// (A first version held `k = 1`, the leading order; it missed the `3T²/4` and failed by 3.4 %
/// at `T = 0.08`, `ε = 0.00125`, where `e^T I₀(T) − 1` predicts 4.4 %.)
pub fn uniform_k_check() -> Result<Evidence, Error> {
    let sh = ShootingOptions::default();
    let grid = [0.00125, 0.005, 0.02, 0.08];
    let mut e = Evidence::new(
        "thm-4.4.2/uniform-constants/offset",
        "Theorem 4.4.2's statement with ε*, T* and k independent of each other: on x' = −x + z, εz' = −z + (1 − x) sin(t/T) the orbit exists, is stable, and sup|x_T| ≤ k(ε + T) with one k (1 + T, derived) from T = ε/64 (T ≪ ε) to T = 64ε (T ≫ ε), although the proof's T*(ε) would need T small against ε",
    )
    .reading("constructed system of thm-4.4.2/offset/pbar-nonzero (not in the thesis); ε, T ∈ {0.00125, 0.005, 0.02, 0.08}; orbits by shooting (default options); sup|x_T| an upper end between samples (numerics::compare::sup_along), its gap to the sampled maximum in the error");
    let (mut k_fast, mut k_slow, mut k_mid) = (0.0f64, 0.0f64, 0.0f64);
    let (mut kmin, mut err) = (f64::INFINITY, 0.0f64);
    let mut radii = Vec::new();
    for &eps in &grid {
        for &t in &grid {
            let f = Offset442::new(eps, t)?;
            let orb = find_periodic_orbit(&f, &Vector2::zeros(), &sh)?;
            let b = offset_sup(&f, &orb, &sh)?;
            let k = b.upper / ((eps + t) * (1.0 + t));
            err = err.max(
                (orb.fixed_point_error(sh.integrator.rtol) + b.upper - b.lower)
                    / ((eps + t) * (1.0 + t)),
            );
            radii.push(spectral_radius_with_error(&f, &orb, &sh, 100.0)?);
            kmin = kmin.min(k);
            let ratio = t / eps;
            if ratio >= 4.0 {
                k_fast = k_fast.max(k);
            } else if ratio <= 0.25 {
                k_slow = k_slow.max(k);
            } else {
                k_mid = k_mid.max(k);
            }
            e = e.detail(format!("sup|x_T|/((1 + T)(ε + T)) at ε={eps}, T={t}"), k);
        }
    }
    let (rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    Ok(e
        .figure("max sup|x_T|/((1 + T)(ε + T)), T ≥ 4ε", k_fast)
        .figure("max sup|x_T|/((1 + T)(ε + T)), T ≤ ε/4", k_slow)
        .figure("max sup|x_T|/((1 + T)(ε + T)), ε/4 < T < 4ε", k_mid)
        .figure("min sup|x_T|/((1 + T)(ε + T))", kmin)
        .figure("max Floquet multiplier modulus", rho)
        .below("an orbit exists and is stable at every grid point: |μ| < 1", "Theorem 4.4.2: a unique, locally exponentially stable orbit", rho, 1.0)
        .error(rho_err, "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error)")
        .at_most(
            "k = 1 + T holds where T ≪ ε (T ≤ ε/4): sup|x_T| ≤ (1 + T)(ε + T)",
            "the orbit to second order: sup|x_T| ≤ ε/2 + T + 3T²/4 ≤ (1 + T)(ε + T) (the doc comment's derivation)",
            k_slow,
            1.0,
        )
        .error(err, "the fixed point's error (periodic_orbit::fixed_point_error) over ε + T")
        .at_most(
            "the same k = 1 + T holds where T ≫ ε (T ≥ 4ε), outside the proof's T*(ε)",
            "the second-order orbit, as above",
            k_fast,
            1.0,
        )
        .error(err, "the fixed point's error (periodic_orbit::fixed_point_error) over ε + T")
        .at_most(
            "and in between (ε/4 < T < 4ε)",
            "the second-order orbit, as above",
            k_mid,
            1.0,
        )
        .error(err, "the fixed point's error (periodic_orbit::fixed_point_error) over ε + T"))
}

/// The orbit mean's distance from the averaged equilibrium is second order: a sweep of
/// `T` at `ε = T/8` and its fitted order (the bound of `offset/pbar-nonzero` made derived).
pub fn offset_order() -> Result<Evidence, Error> {
    let sh = ShootingOptions::default();
    let ts = [0.005, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32];
    let mut dev = Vec::new();
    for t in ts {
        let eps = t / 8.0;
        let f = Offset442::new(eps, t)?;
        let orb = find_periodic_orbit(&f, &Vector2::zeros(), &sh)?;
        let a2 = f.gain().powi(2);
        dev.push((orb.mean()[0] - eps * a2 / (2.0 + eps * a2)).abs());
    }
    crate::theorems::generic::order_evidence(
        Evidence::new(
            "thm-4.4.2/offset/second-order",
            "with p̄(0,0) ≠ 0 the orbit's mean differs from the averaged equilibrium x* by O(T²) (ε = T/8): first-order averaging places the centre exactly, the remainder is the second-order term",
        ),
        "T",
        "|mean x_T − x*|",
        &ts,
        &dev,
        2.0,
        "second-order averaging: the first-order average is exact to O(T), its correction O(T²)",
    )
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(
        &["thm-4.4.2/steady-state/ex-4.4.1"],
        Run::One(steady_state_check),
    ),
    Check::new(&["eq-4.44/averaged-field"], Run::One(averaged_field_check)),
    Check::new(
        &[
            "thm-4.4.2/proof-time-scale/ex-4.4.1",
            "thm-4.4.2/proof-chain-rule/ex-4.4.1",
        ],
        Run::Many(proof::records),
    ),
    Check::new(
        &["lemma-4.4.1/steady-state-equation/ex-4.4.1"],
        Run::One(proof::steady_state_equation),
    ),
    Check::new(&["lemma-4.4.1/orbit/ex-4.4.1"], Run::One(orbit_check)),
    Check::new(
        &["lemma-4.4.1/orbit-small-T/ex-4.4.1"],
        Run::One(orbit_small_t_check),
    ),
    Check::new(
        &["lemma-4.4.1/orbit-large-T/ex-4.4.1"],
        Run::One(large_t_check),
    ),
    Check::new(
        &[
            "ex-4.4.1/small-eps",
            "ex-4.4.1/small-T",
            "ex-4.4.1/both-small",
            "ex-4.4.1/grid",
        ],
        Run::Many(reduced_systems_check),
    ),
    Check::new(&["thm-4.4.2/offset/pbar-nonzero"], Run::One(offset_check)),
    Check::new(&["thm-4.4.2/offset/second-order"], Run::One(offset_order)),
    Check::new(
        &["thm-4.4.2/uniform-constants/offset"],
        Run::One(uniform_k_check),
    ),
    Check::new(&["thm-4.4.2/z-bound/pbar-nonzero"], Run::One(z_bound_check)),
    Check::new(&["eq-4.46/input"], Run::One(input_formula_check)),
    Check::new(&["ex-4.4.1/input-vs-eps"], Run::One(input_vs_eps_check)),
    Check::new(&["ex-4.4.1/input-tradeoff"], Run::One(input_tradeoff_check)),
    Check::new(
        &["sec-4.5/separation-ratio/examples"],
        Run::One(separation_ratio_check),
    ),
    Check::new(
        &["sec-4.5/forcing-ratio/examples"],
        Run::One(forcing_ratio_check),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
