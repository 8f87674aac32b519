//! Example 4.4.1's input (4.46) and its growth with `1/ε` and `1/T` (§4.4's footnote and
//! the sentence on Figure 4.10); Theorem 4.4.2's `z` bound on the `p̄(0, 0) ≠ 0` system; and
//! §4.5's "3–5 times" separation ratio, read on Examples 4.4.1 and 4.4.2.
//!
//! The input to the fast system of (4.42) is `v(x, t) = (1/ε) l(x) sin(t/T)`
//! `= √(ε² + T²)/(εT) · (1 − x) sin(t/T)` (4.46), dimensionless per s; its amplitude on
//! the orbit is `sup_t |v(x_T(t), t)|` over one period `2πT`, whose upper end is the
//! sampled maximum plus a slope allowance between samples
//! ([`crate::numerics::compare::sup_along`], intervals that could hold the sup refined).

use super::super::generic::{ORDER_TOLERANCE, sweep_data};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::{Ex441, Ex442, Offset442};
use crate::numerics::compare::sup_along;
use crate::numerics::convergence::{PowerLawFit, fit_power_law};
use crate::numerics::integrate::Schedule;
use crate::numerics::periodic_orbit::{
    ShootingOptions, SpectralRadius, find_periodic_orbit, spectral_radius_with_error,
};
use nalgebra::Vector2;

/// `(lower, upper)` of `sup_t |v(x_T(t), t)|` over a period of (4.42)'s orbit, and `sup|x_T|`.
fn input_amplitude(eps: f64, t: f64) -> Result<(f64, f64, f64), Error> {
    let f = Ex441::new(eps, t)?;
    let sh = ShootingOptions::default();
    let orb = find_periodic_orbit(&f, &Vector2::new(0.0, f.slow_manifold(0.0, 0.0)), &sh)?;
    // (4.46)'s coefficient √(ε² + T²)/(εT): the model's gain over ε.
    let c = f.gain() / eps;
    let g = |s: f64, x: &Vector2<f64>| c * ((1.0 - x[0]) * (s / t).sin()).abs();
    // |d/dt v| along the solution: x' = 2z² − 1 (4.42).
    let speed = |s: f64, x: &Vector2<f64>| {
        let dx = 2.0 * x[1] * x[1] - 1.0;
        c * (-dx * (s / t).sin() + (1.0 - x[0]) * (s / t).cos() / t).abs()
    };
    let b = sup_along(
        &f,
        &Schedule::none(),
        &orb.times,
        &orb.samples,
        g,
        speed,
        &sh.integrator,
    )?;
    // sup|x_T| as an upper end too: |x'| = |2z² − 1| bounds its slope.
    let sup_x = sup_along(
        &f,
        &Schedule::none(),
        &orb.times,
        &orb.samples,
        |_, x| x[0].abs(),
        |_, x| (2.0 * x[1] * x[1] - 1.0).abs(),
        &sh.integrator,
    )?
    .upper;
    Ok((b.lower, b.upper, sup_x))
}

/// One regime of a sweep of the input amplitude: the fitted order of its upper end in the
/// swept parameter, with the fit's half-width plus the change of the order when the lower
/// end is fitted instead.
struct Regime {
    label: &'static str,
    params: Vec<f64>,
    upper: Vec<f64>,
    fit: PowerLawFit,
    error: f64,
    /// `A(smallest parameter) / A(largest)`, upper ends.
    growth: f64,
}

fn regime(
    label: &'static str,
    params: Vec<f64>,
    at: impl Fn(f64) -> (f64, f64),
) -> Result<Regime, Error> {
    let (mut lower, mut upper) = (Vec::new(), Vec::new());
    for &p in &params {
        let (eps, t) = at(p);
        let (lo, hi, _) = input_amplitude(eps, t)?;
        lower.push(lo);
        upper.push(hi);
    }
    let fit = fit_power_law(&params, &upper)?;
    let fit_lo = fit_power_law(&params, &lower)?;
    let error = fit.order_half_width() + (fit.order - fit_lo.order).abs();
    let growth = upper[0] / upper[upper.len() - 1];
    Ok(Regime {
        label,
        params,
        upper,
        fit,
        error,
        growth,
    })
}

/// Adds a regime's sweep, figures and its order requirement (`expected ± ORDER_TOLERANCE`).
fn with_regime(e: Evidence, r: &Regime, name: &str, expected: f64, source: &str) -> Evidence {
    let mut e = e;
    e.sweeps.push(sweep_data(
        name,
        &format!("sup|v| on the orbit, {}", r.label),
        &r.params,
        &r.upper,
        &r.fit,
        Some((expected, ORDER_TOLERANCE)),
    ));
    e.figure(format!("fitted order of sup|v| in {name}, {}", r.label), r.fit.order)
        .figure(format!("its standard error, {}", r.label), r.fit.order_std_error)
        .figure(
            format!("sup|v| at the smallest {name} / at the largest, {}", r.label),
            r.growth,
        )
        .within(
            format!("order of sup|v| in {name} is {expected} ± {ORDER_TOLERANCE}, {}", r.label),
            source,
            r.fit.order,
            expected,
            ORDER_TOLERANCE,
        )
        .error(
            r.error,
            "the fit's 95 % half-width (Student's t × standard error) plus the change of the order when the sampled maxima (lower ends) are fitted instead of the upper ends",
        )
}

/// (4.46): `(1/ε) l(x) sin(t/T)` with `l(x) = (√(ε² + T²)/T)(1 − x)` equals
/// `√(ε² + T²)/(εT) · (1 − x) sin(t/T)`, and both equal the forcing term of the model's
/// `z` equation (its `ż` at `z = 0`); the amplitude at `x = 0` is `√(1/T² + 1/ε²)`.
pub fn input_formula_check() -> Result<Evidence, Error> {
    let (mut worst, mut worst_model, mut worst_amp) = (0.0f64, 0.0f64, 0.0f64);
    for (eps, t) in [
        (0.1, 0.1),
        (0.1, 0.02),
        (0.02, 0.1),
        (0.02, 0.02),
        (0.003, 0.7),
    ] {
        let f = Ex441::new(eps, t)?;
        let printed_coeff = (eps * eps + t * t).sqrt() / (eps * t);
        worst_amp =
            worst_amp.max((printed_coeff / (1.0 / (t * t) + 1.0 / (eps * eps)).sqrt() - 1.0).abs());
        for x in [-0.7, 0.0, 0.3, 1.4] {
            for k in 0..16 {
                let s = 2.0 * std::f64::consts::PI * t * k as f64 / 16.0 + 0.01 * t;
                let lhs = (1.0 / eps) * f.gain() * (1.0 - x) * (s / t).sin();
                let rhs = printed_coeff * (1.0 - x) * (s / t).sin();
                let scale = printed_coeff * (1.0 - x).abs();
                worst = worst.max((lhs - rhs).abs() / scale);
                let model = f.eval(s, &Vector2::new(x, 0.0))[1];
                worst_model = worst_model.max((model - rhs).abs() / scale);
            }
        }
    }
    Ok(Evidence::new(
        "eq-4.46/input",
        "(4.46): v(x, t) = (1/ε) l(x) sin(t/T) = √(ε² + T²)/(εT) · (1 − x) sin(t/T), the forcing of (4.42)'s z equation; its amplitude at x = 0 is √(1/T² + 1/ε²)",
    )
    .figure_with_floor("max |(1/ε)l(x) sin(t/T) − printed (4.46)| / amplitude", worst, 1e-15)
    .figure_with_floor("max |model's ż at z = 0 − printed (4.46)| / amplitude", worst_model, 1e-15)
    .figure_with_floor("max |√(ε²+T²)/(εT) / √(1/T² + 1/ε²) − 1|", worst_amp, 1e-15)
    .at_most("the two forms agree to 1e-13", "the identity (1/ε)·√(ε²+T²)/T = √(ε²+T²)/(εT), evaluated at 5 (ε, T) × 4 x × 16 phases", worst, 1e-13)
    .demonstration()
    .at_most("the model's forcing is (4.46) to 1e-13", "Ex441's z equation (4.42) evaluated at z = 0", worst_model, 1e-13)
    .demonstration()
    .at_most("the amplitude is √(1/T² + 1/ε²) to 1e-13", "√(ε²+T²)/(εT) = √(1/T² + 1/ε²)", worst_amp, 1e-13)
    .demonstration())
}

/// `base · 2^j` for `j = lo ..= hi`: the sweeps' grids.
fn doublings(lo: i32, hi: i32, base: f64) -> Vec<f64> {
    (lo..=hi).map(|j| base * 2f64.powi(j)).collect()
}

/// §4.4's footnote: "the magnitude of the input … to the fast system must increase as ε
/// decreases", measured on Example 4.4.1's exact closed loop in both regimes.
pub fn input_vs_eps_check() -> Result<Evidence, Error> {
    let t_a = 0.05;
    let small = regime(
        "ε ≪ T (T = 0.05, ε = T/256 … T/4)",
        doublings(-8, -2, t_a),
        |e| (e, t_a),
    )?;
    let t_b = 0.001;
    let large = regime(
        "T ≪ ε (T = 0.001, ε = 4T … 256T)",
        doublings(2, 8, t_b),
        |e| (e, t_b),
    )?;
    let e = Evidence::new(
        "ex-4.4.1/input-vs-eps",
        "§4.4 footnote: the input to the fast system must grow as ε decreases. On (4.42)'s orbit the amplitude sup|v| grows as 1/ε where ε ≪ T, and is set by T (independent of ε) where T ≪ ε",
    )
    .reading("the input's magnitude read as sup_t |v(x_T(t), t)| over a period of the exact loop's orbit (upper end: sampled maximum plus a slope allowance); (4.46) predicts √(1/T² + 1/ε²)(1 + O(T))");
    let e = with_regime(
        e,
        &small,
        "ε",
        -1.0,
        "(4.46): sup|v| = √(1/T² + 1/ε²)(1 + O(T)) → 1/ε for ε ≪ T",
    );
    Ok(with_regime(
        e,
        &large,
        "ε",
        0.0,
        "(4.46): sup|v| → 1/T for T ≪ ε: the footnote's growth is absent",
    ))
}

/// Example 4.4.1, Figure 4.10: "both parameters have the effect of requiring a larger
/// amplitude": sweeps of `T` in both regimes, and the four `(ε, T)` of Figures 4.9–4.10.
pub fn input_tradeoff_check() -> Result<Evidence, Error> {
    let e_c = 0.05;
    let small_t = regime(
        "T ≪ ε (ε = 0.05, T = ε/256 … ε/4)",
        doublings(-8, -2, e_c),
        |t| (e_c, t),
    )?;
    let e_d = 0.001;
    let large_t = regime(
        "ε ≪ T (ε = 0.001, T = 4ε … 256ε)",
        doublings(2, 8, e_d),
        |t| (e_d, t),
    )?;
    // Figure 4.10's four cases.
    let mut fig = Vec::new();
    for (eps, t) in [(0.1, 0.1), (0.1, 0.02), (0.02, 0.1), (0.02, 0.02)] {
        fig.push(input_amplitude(eps, t)?);
    }
    let mid = |i: usize| 0.5 * (fig[i].0 + fig[i].1);
    let hw = |i: usize| 0.5 * (fig[i].1 - fig[i].0);
    // A ratio of midpoints and its error from the two half-widths.
    let ratio = |i: usize, j: usize| {
        (
            mid(i) / mid(j),
            mid(i) / mid(j) * (hw(i) / mid(i) + hw(j) / mid(j)),
        )
    };
    let (r_eps, r_eps_err) = ratio(2, 0);
    let (r_t, r_t_err) = ratio(1, 0);
    let (r_both, r_both_err) = ratio(3, 1);
    let e = Evidence::new(
        "ex-4.4.1/input-tradeoff",
        "Example 4.4.1, Figure 4.10: decreasing ε or T requires a larger input amplitude. On (4.42)'s orbit sup|v| grows as 1/T where T ≪ ε and is set by ε where ε ≪ T; at Figure 4.10's four (ε, T) each decrease raises it",
    )
    .reading("the amplitude read as sup_t |v(x_T(t), t)| over a period of the exact loop's orbit (upper end: sampled maximum plus a slope allowance); Figure 4.10's (ε, T) ∈ {0.1, 0.02}² as in report::figures; (4.46) predicts √(1/T² + 1/ε²)(1 + O(T))");
    let e = with_regime(e, &small_t, "T", -1.0, "(4.46): sup|v| → 1/T for T ≪ ε");
    let e = with_regime(
        e,
        &large_t,
        "T",
        0.0,
        "(4.46): sup|v| → 1/ε for ε ≪ T: decreasing T no longer costs amplitude",
    );
    let mut e = e;
    for (i, (eps, t)) in [(0.1f64, 0.1f64), (0.1, 0.02), (0.02, 0.1), (0.02, 0.02)]
        .iter()
        .enumerate()
    {
        e = e
            .figure(format!("sup|v| upper end at ε={eps}, T={t}"), fig[i].1)
            .figure(
                format!("√(1/T² + 1/ε²) at ε={eps}, T={t}"),
                (1.0 / (t * t) + 1.0 / (eps * eps)).sqrt(),
            )
            .figure(format!("sup|x_T| at ε={eps}, T={t}"), fig[i].2);
    }
    Ok(e.above(
        "decreasing ε (0.1 → 0.02 at T = 0.1) raises sup|v|: ratio > 1",
        "(4.46): √(1/T² + 1/ε²) grows as ε falls",
        r_eps,
        1.0,
    )
    .error(
        r_eps_err,
        "the two amplitudes' half-widths (sampled maximum to upper end), relative, summed",
    )
    .above(
        "decreasing T (0.1 → 0.02 at ε = 0.1) raises sup|v|: ratio > 1",
        "(4.46): √(1/T² + 1/ε²) grows as T falls",
        r_t,
        1.0,
    )
    .error(
        r_t_err,
        "the two amplitudes' half-widths (sampled maximum to upper end), relative, summed",
    )
    .above(
        "decreasing both ((0.1, 0.02) → (0.02, 0.02)) raises it further: ratio > 1",
        "(4.46)",
        r_both,
        1.0,
    )
    .error(
        r_both_err,
        "the two amplitudes' half-widths (sampled maximum to upper end), relative, summed",
    ))
}

/// Theorem 4.4.2's second bound, `‖z_T − h_T(0, t)‖ ≤ k(ε + T)`, on the `p̄(0, 0) ≠ 0`
/// system of [`super::offset_check`], along two rays: `ε = T/8` (`T` the larger) and
/// `ε = 8T` (`ε` the larger). `h_T(0, t) = a sin(t/T − φ)`, `a = T/√(T² + ε²)`.
pub fn z_bound_check() -> Result<Evidence, Error> {
    let sh = ShootingOptions::default();
    let ts: Vec<f64> = (0..7).map(|j| 0.005 * 2f64.powi(j)).collect();
    let mut e = Evidence::new(
        "thm-4.4.2/z-bound/pbar-nonzero",
        "Theorem 4.4.2, second bound: on x' = −x + z, εz' = −z + (1 − x) sin(t/T) (p̄(0,0) ≠ 0) sup|z_T − h_T(0, t)| ≤ k(ε + T): along ε = T/8 and along ε = 8T it shrinks at least linearly, with a bounded k",
    )
    .reading("constructed system of thm-4.4.2/offset/pbar-nonzero (not in the thesis); sup over a period: sampled maximum plus a slope allowance (numerics::compare::sup_along); T = 0.005 … 0.32 on the ray ε = T/8, T = 0.000625 … 0.04 on the ray ε = 8T (ε the same range)");
    let mut ks = Vec::new();
    let mut fits = Vec::new();
    for (label, ratio, scale) in [("ε = T/8", 0.125, 1.0), ("ε = 8T", 8.0, 0.125)] {
        let params: Vec<f64> = ts.iter().map(|t| t * scale).collect();
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for &t in &params {
            let eps = ratio * t;
            let f = Offset442::new(eps, t)?;
            let orb = find_periodic_orbit(&f, &Vector2::zeros(), &sh)?;
            let a = f.gain();
            let phi = (eps / t).atan();
            let g = |s: f64, x: &Vector2<f64>| (x[1] - f.steady_state(0.0, s)).abs();
            let speed =
                |s: f64, x: &Vector2<f64>| (f.eval(s, x)[1] - a * (s / t - phi).cos() / t).abs();
            let b = sup_along(
                &f,
                &Schedule::none(),
                &orb.times,
                &orb.samples,
                g,
                speed,
                &sh.integrator,
            )?;
            lo.push(b.lower);
            hi.push(b.upper);
            ks.push(b.upper / (eps + t));
        }
        let fit = fit_power_law(&params, &hi)?;
        let fit_lo = fit_power_law(&params, &lo)?;
        let err = fit.order_half_width() + (fit.order - fit_lo.order).abs();
        e.sweeps.push(sweep_data(
            "T",
            &format!("sup|z_T − h_T(0,t)|, {label}"),
            &params,
            &hi,
            &fit,
            Some((1.0, ORDER_TOLERANCE)),
        ));
        e = e
            .figure(
                format!("fitted order of sup|z_T − h_T(0,t)| in T, {label}"),
                fit.order,
            )
            .figure(format!("its standard error, {label}"), fit.order_std_error)
            .figure(
                format!("max sup|z_T − h_T(0,t)|/(ε + T), {label}"),
                hi.iter()
                    .zip(&params)
                    .map(|(h, t)| h / (t * (1.0 + ratio)))
                    .fold(0.0, f64::max),
            );
        fits.push((label, fit.order, err));
    }
    let kmax = ks.iter().copied().fold(0.0, f64::max);
    for (label, order, err) in fits {
        e = e
            .at_least(
                format!("order of sup|z_T − h_T(0,t)| along {label} ≥ 1 − {ORDER_TOLERANCE}"),
                "Theorem 4.4.2: ≤ k(ε + T), and ε + T ∝ T on the ray",
                order,
                1.0 - ORDER_TOLERANCE,
            )
            .error(err, "the fit's 95 % half-width plus the change of the order when the sampled maxima are fitted instead of the upper ends");
    }
    Ok(e.figure("max sup|z_T − h_T(0,t)|/(ε + T), both rays", kmax)
        .at_most(
            "sup|z_T − h_T(0,t)| ≤ (ε + T) on both rays (k = 1)",
            "Theorem 4.4.2, second bound; k = 1 chosen from the measurement (the theorem gives no value)",
            kmax,
            1.0,
        )
        .regression())
}

/// One loop's slowest Floquet decay rate, relative to the separated design's rate 2/s, with
/// its error.
pub(super) fn relative_rate(rho: &SpectralRadius, period: f64) -> (f64, f64) {
    let rate = -rho.value.ln() / period;
    (rate / 2.0, rho.error / (rho.value * period) / 2.0)
}

/// Example 4.4.1's loop at bandwidth ratio `r` (fast pole `1/ε` over the slow rate 2/s),
/// `T = 0.01`: (relative slowest rate, its error, spectral radius, its error).
fn ex441_at(r: f64) -> Result<(f64, f64, f64, f64), Error> {
    let sh = ShootingOptions::default();
    let f = Ex441::new(1.0 / (2.0 * r), 0.01)?;
    let orb = find_periodic_orbit(&f, &Vector2::new(0.0, f.slow_manifold(0.0, 0.0)), &sh)?;
    let rho = spectral_radius_with_error(&f, &orb, &sh, 100.0)?;
    let (rel, err) = relative_rate(&rho, orb.period);
    Ok((rel, err, rho.value, rho.error))
}

/// Example 4.4.2's loop at bandwidth ratio `r` (actuator rate `ω₀/2Q` over 2/s), `Q = 25`,
/// `m = 1`, `ω₀ = 100r`: (relative slowest rate, its error).
fn ex442_at(r: f64) -> Result<(f64, f64), Error> {
    let f = Ex442::from_q(25.0, 100.0 * r, 1.0)?;
    let (vals, rho) = super::super::ex_4_4_2::measure(&f)?;
    let period = vals[3];
    Ok(relative_rate(&rho, period))
}

/// Example 4.4.2's slowest averaged rate at ratio `r`, over 2/s: the envelope `a` of `ż`
/// (resonant actuator, envelope rate `λ = ω₀/2Q = 2r`) follows `1 − x` as
/// `ȧ = −λ(a − (1 − x))`, and `x̄' = a² − 1`; linearized at `(0, 1)`:
/// `s² + λs + 2λ = 0`, so the slowest rate is `λ/2` for `λ < 8` (a complex pair) and
/// `(λ − √(λ² − 8λ))/2` above, which tends to 2 only as `λ → ∞`.
pub fn ex442_envelope_rate(r: f64) -> f64 {
    let l = 2.0 * r;
    let rate = if l < 8.0 {
        l / 2.0
    } else {
        (l - (l * l - 8.0 * l).sqrt()) / 2.0
    };
    rate / 2.0
}

/// §4.5 ¶3: "separation of timescales can be applied to systems for which the bandwidth of
/// the fast system is 3–5 times larger than the bandwidth of the slow system, as shown in
/// Examples 4.4.1 and 4.4.2". The slow system's bandwidth is the separated design's rate
/// 2/s (`x' = (1 − x)² − 1`, both examples); the fast one's is `1/ε` (4.4.1) and `ω₀/2Q`
/// (4.4.2). "Can be applied" is read as: the exact loop's slowest decay rate is the
/// separated design's to 10 %. In 4.4.1 the averaged linearization of (4.44) is
/// `diag(−2, 2 − 1/ε)`, so the rate is `min(2, 2(r − 1))`: the design's from `r = 2`,
/// unstable below `r = 1`. In 4.4.2 the actuator's envelope couples to `x`
/// ([`ex442_envelope_rate`]): at `r = 3` the loop is an oscillatory pair decaying at 3/s, at
/// `r = 5` its slowest rate is 2.76/s, and 10 % of 2/s is reached only from `r ≈ 12`
/// (erratum E53).
pub fn separation_ratio_check() -> Result<Evidence, Error> {
    let ratios_441 = [0.8, 1.25, 3.0, 5.0, 25.0];
    let mut a = Vec::new();
    for &r in &ratios_441 {
        a.push(ex441_at(r)?);
    }
    let ratios_442 = [0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 15.0];
    let mut b = Vec::new();
    for &r in &ratios_442 {
        b.push(ex442_at(r)?);
    }
    let mut e = Evidence::new(
        "sec-4.5/separation-ratio/examples",
        "§4.5: separation of timescales applies once the fast system's bandwidth is 3–5 times the slow system's, 'as shown in Examples 4.4.1 and 4.4.2'. Example 4.4.1 shows it (its loop decays at the separated design's rate 2/s to 10 % from ratio 2 on); Example 4.4.2 does not (at ratios 3 and 5 its loop decays 1.5 and 1.38 times faster, oscillating below 4; 10 % is reached only between 10 and 15)",
    )
    .erratum("E53")
    .reading("bandwidths as decay rates: slow 2/s (the separated loop x' = (1 − x)² − 1 of (4.45) and of Example 4.4.2), fast 1/ε (4.4.1) and ω₀/2Q (4.4.2); ratio r = fast/slow. 'Applies' read as the exact loop's slowest Floquet rate within 10 % of 2/s. 4.4.1 at T = 0.01, ε = 1/(2r); 4.4.2 at Q = 25, m = 1, ω₀ = 100r. The thesis prints no Q, ω₀ for Figures 4.12–4.15; Figure 4.9's ε = 0.1, 0.02 are r = 5, 25")
    .figure("Figure 4.9's ratio r = 1/(2ε) at ε = 0.1", 5.0)
    .figure("Figure 4.9's ratio r = 1/(2ε) at ε = 0.02", 25.0);
    for (r, (rel, _, rho, _)) in ratios_441.iter().zip(&a) {
        e = e
            .figure(format!("4.4.1: slowest rate / 2 at r = {r}"), *rel)
            .figure(format!("4.4.1: spectral radius at r = {r}"), *rho)
            .figure(
                format!("4.4.1: averaged prediction min(1, r − 1) at r = {r}"),
                (r - 1.0).min(1.0),
            );
    }
    let mut model_dev = 0.0f64;
    for (r, (rel, _)) in ratios_442.iter().zip(&b) {
        let pred = ex442_envelope_rate(*r);
        model_dev = model_dev.max((rel - pred).abs());
        e = e
            .figure(format!("4.4.2: slowest rate / 2 at r = {r}"), *rel)
            .figure(format!("4.4.2: envelope prediction at r = {r}"), pred);
    }
    let src = "§4.5's rule of thumb; 10 % a chosen reading of 'can be applied'";
    let err_how = "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error), over ρ·period";
    for (i, r) in [(2usize, 3.0), (3, 5.0)] {
        e = e
            .within(
                format!("4.4.1 at r = {r}: slowest rate / 2 within 0.1 of 1"),
                src,
                a[i].0,
                1.0,
                0.1,
            )
            .error(a[i].1, err_how);
    }
    for (i, r) in [(3usize, 3.0), (4, 5.0), (5, 10.0)] {
        e = e
            .above(format!("4.4.2 at r = {r}: |slowest rate / 2 − 1| > 0.1 (the separated design's rate is not reached)"), "E53: the envelope's coupling to x (ex442_envelope_rate)", (b[i].0 - 1.0).abs(), 0.1)
            .error(b[i].1, err_how);
    }
    Ok(e
        .within("4.4.2 at r = 15: slowest rate / 2 within 0.1 of 1", src, b[6].0, 1.0, 0.1)
        .error(b[6].1, err_how)
        .figure("4.4.2: max |measured − envelope prediction| of rate / 2", model_dev)
        .at_most("4.4.2: the envelope model gives the measured rate to 0.02 (of rate / 2)", "the derivation in ex442_envelope_rate; 0.02 a chosen allowance for its O(T) and O(1/Q) terms", model_dev, 0.02)
        .regression()
        .above("4.4.1 at r = 0.8: unstable (spectral radius > 1)", "the averaged y-mode rate 2 − 1/ε = 2(1 − r) > 0", a[0].2, 1.0)
        .error(a[0].3, err_how)
        .below("4.4.1 at r = 1.25: the rate falls short of the design's (rate / 2 < 0.9)", "the averaged y-mode rate 2(r − 1) = 0.5/s < 2/s", a[1].0, 0.9)
        .error(a[1].1, err_how)
        .below("4.4.2 at r = 0.5: the rate falls short of the design's (rate / 2 < 0.9)", "the envelope model: slowest rate λ/2 = r = 0.5/s against 2/s", b[0].0, 0.9)
        .error(b[0].1, err_how))
}
