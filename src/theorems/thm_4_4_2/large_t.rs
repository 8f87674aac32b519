//! Lemma 4.4.1's `kT` bound on Example 4.4.1 (4.42) where `T` is comparable to or larger than
//! `ε`, held to a derived `k`.
//!
//! **The first harmonic in closed form.** In the fast time `θ = t/T − φ` (φ = atan(ε/T),
//! `r = ε/T`) (4.42) reads `dx/dθ = T(2z² − 1)`, `r dz/dθ = −z + √(1+r²)(1 − x) sin(θ + φ)`.
//! With `w = 1 − x` and `S = sin θ` (the frozen steady state, `r S' = −S + √(1+r²) sin(θ+φ)`),
//! write `z = wS + y`; then exactly `r y' = −y − r w' S`. To first order in `T`
//! (uniformly in `r`): `w' = T cos 2θ`, so `y` solves `r y' + y = −(rT/2)(sin 3θ − sin θ)`:
//! `y = −(rT/2)[(sin 3θ − 3r cos 3θ)/(1 + 9r²) − (sin θ − r cos θ)/(1 + r²)]`.
//! The ripple of `x` is `−(T/2) sin 2θ`, and the mean of `dx/dθ` vanishes on the orbit when
//! `−2x̄ + 4⟨S y⟩/T·T = 0`, i.e. `x̄ = 2⟨S y⟩ = rT/(2(1 + r²))`. Hence
//!
//! `x_T = T(ρ(r) − ½ sin 2θ) + O(T²)`, `ρ(r) = r/(2(1 + r²))`,
//! `sup|x_T| = k₀(r)·T + O(T²)`, `k₀(r) = ½ + r/(2(1 + r²)) ≤ ¾` (equality at `T = ε`),
//!
//! and `z_T − h_T(l(0), t) = −x S + y + O(T²)`, whose sup is `k_z(r)·T + O(T²)` with
//! `k_z(r) = max_θ |−(ρ − ½ sin 2θ) sin θ + y/T|`.
//!
//! So Lemma 4.4.1's `k` for this example is `¾` (x) and `max_r k_z(r)` (z) at leading order:
//! the centre offset `x̄`, of order `min(ε, T)`, is largest where `T = ε` and vanishes in both
//! limits `T ≪ ε` (x̄ ≈ T²/2ε) and `T ≫ ε` (x̄ ≈ ε/2).
//!
//! The same formula explains why `lemma-4.4.1/orbit/ex-4.4.1`'s fixed-`ε` sweeps fit orders
//! away from 1: along `T = 2⁻⁹ … 2⁻³` at fixed `ε` the constant `k₀(ε/T)` itself moves between
//! ½ and ¾, and the fitted order of `k₀(ε/T)·T` is 0.963, 1.085, 1.085 at ε = 0.01, 0.05, 0.2.
//!
//! [`large_t_check`] runs fixed-`r` sweeps (`r = ε/T ∈ {⅛, ½, 1, 2}`, `T = 2⁻⁹ … 2⁻³`) so that
//! the leading constant is fixed along each sweep, holds the measured upper ends to `¾T` and
//! `k_z·T`, and fits the order of the remainder `|sup − k₀T|` (2 if the first harmonic is right).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::Ex441;
use crate::numerics::compare::{SupBound, sup_along};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::integrate::Schedule;
use crate::numerics::periodic_orbit::{PeriodicOrbit, ShootingOptions, find_periodic_orbit};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// `k₀(r) = ½ + r/(2(1 + r²))`: the leading constant of `sup|x_T|/T`, `r = ε/T`.
pub fn k_x(r: f64) -> f64 {
    0.5 + r / (2.0 * (1.0 + r * r))
}

/// `(z_T − h_T(l(0), t))/T` to first order at phase `θ = t/T − φ`:
/// `−(ρ − ½ sin 2θ) sin θ + y/T`.
fn z_first_order(r: f64, th: f64) -> f64 {
    let rho = r / (2.0 * (1.0 + r * r));
    let (d1, d3) = (1.0 + r * r, 1.0 + 9.0 * r * r);
    let (s1, c1, s3, c3) = (th.sin(), th.cos(), (3.0 * th).sin(), (3.0 * th).cos());
    let v = -0.5 * r * ((s3 - 3.0 * r * c3) / d3 - (s1 - r * c1) / d1);
    -(rho - 0.5 * (2.0 * th).sin()) * s1 + v
}

/// `k_z(r) = max_θ |(z_T − h_T(l(0), t))/T|` to first order: every local maximum of `|u|`
/// over 4096 phases is refined by golden-section search on its two neighbouring cells (`u` is
/// a trigonometric polynomial of degree 3, so no cell holds two maxima), to ~1e-12.
pub fn k_z(r: f64) -> f64 {
    const N: usize = 4096;
    let h = 2.0 * PI / N as f64;
    let g = |th: f64| z_first_order(r, th).abs();
    let vals: Vec<f64> = (0..N).map(|j| g(j as f64 * h)).collect();
    let mut best = 0.0f64;
    for j in 0..N {
        let (prev, next) = (vals[(j + N - 1) % N], vals[(j + 1) % N]);
        if vals[j] < prev || vals[j] < next {
            continue;
        }
        let (mut a, mut b) = ((j as f64 - 1.0) * h, (j as f64 + 1.0) * h);
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (c, d) = (b - phi * (b - a), a + phi * (b - a));
            if g(c) > g(d) {
                b = d;
            } else {
                a = c;
            }
        }
        best = best.max(g(0.5 * (a + b))).max(vals[j]);
    }
    best
}

/// `max_r k_z(r)` over 481 log-spaced `r ∈ [2⁻¹², 2¹²]` (the limits `r → 0`, `r → ∞` are
/// reached inside that range to < 1e-3).
pub fn k_z_uniform() -> f64 {
    (0..=480)
        .map(|j| k_z((2.0f64).powf(-12.0 + 24.0 * j as f64 / 480.0)))
        .fold(0.0, f64::max)
}

/// Example 4.4.1's orbit at `(ε, T)` and its two sups as bounds between samples (`x'`
/// = 2z² − 1 and `d/dt (z − h_T(l(0), t)) = ż − cos(t/T − φ)/T` bound the rates), with the
/// fixed point's error: `(sup|x_T|, sup|z_T − h_T(l(0),t)|, fixed-point error)`.
pub(super) fn orbit_sups(
    eps: f64,
    t: f64,
    sh: &ShootingOptions,
) -> Result<(SupBound, SupBound, f64), Error> {
    let (_, bx, bz, fp) = orbit_with_sups(eps, t, sh)?;
    Ok((bx, bz, fp))
}

/// [`orbit_sups`] with the orbit itself (for its Floquet multipliers).
pub(super) fn orbit_with_sups(
    eps: f64,
    t: f64,
    sh: &ShootingOptions,
) -> Result<(PeriodicOrbit<2>, SupBound, SupBound, f64), Error> {
    let f = Ex441::new(eps, t)?;
    let orb = find_periodic_orbit(&f, &Vector2::new(0.0, f.slow_manifold(0.0, 0.0)), sh)?;
    let phi = f.phase_lag();
    let bx = sup_along(
        &f,
        &Schedule::none(),
        &orb.times,
        &orb.samples,
        |_, x| x[0].abs(),
        |_, x| (2.0 * x[1] * x[1] - 1.0).abs(),
        &sh.integrator,
    )?;
    let bz = sup_along(
        &f,
        &Schedule::none(),
        &orb.times,
        &orb.samples,
        |s, x| (x[1] - f.slow_manifold(0.0, s)).abs(),
        |s, x| (f.eval(s, x)[1] - (s / t - phi).cos() / t).abs(),
        &sh.integrator,
    )?;
    let fp = orb.fixed_point_error(sh.integrator.rtol);
    Ok((orb, bx, bz, fp))
}

/// One orbit's upper ends: `(sup|x_T|, its error, sup|z_T − h_T(l(0),t)|, its error)`, the
/// error being the gap to the sampled maximum plus the fixed point's error.
fn upper_ends(eps: f64, t: f64, sh: &ShootingOptions) -> Result<[f64; 4], Error> {
    let (bx, bz, fp) = orbit_sups(eps, t, sh)?;
    Ok([
        bx.upper,
        bx.upper - bx.lower + fp,
        bz.upper,
        bz.upper - bz.lower + fp,
    ])
}

/// The remainder's expected order: the first harmonic is exact to `O(T²)`.
const REMAINDER_ORDER: f64 = 2.0;

/// Lemma 4.4.1's `kT` bounds on (4.42) where `T ≳ ε`, against the derived `k` of the module doc.
pub fn large_t_check() -> Result<Evidence, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let ts = sweep.values().to_vec();
    let n = ts.len();
    let sh = ShootingOptions::default();
    let kz_star = k_z_uniform();
    let mut e = Evidence::new(
        "lemma-4.4.1/orbit-large-T/ex-4.4.1",
        "(4.42) where T is comparable to or larger than ε (ε = T/32 … 2T, T = 2⁻⁹ … 2⁻³): sup|x_T| ≤ kT and sup|z_T − h_T(l(0),t)| ≤ kT, order 1 in T at fixed ε/T, with k derived from the orbit's first harmonic: sup|x_T|/T → k₀(ε/T) = ½ + r/(2(1 + r²)) ≤ ¾, uniform in ε",
    )
    .reading("period 2πT; fixed r = ε/T ∈ {1/32, 1/8, 1/2, 1, 2} along each sweep (the leading constant is then fixed), T = 2⁻⁹ … 2⁻³; sups over a period: sampled maximum plus a slope allowance (numerics::compare::sup_along), the upper ends held");
    let rs = [0.03125, 0.125, 0.5, 1.0, 2.0];
    let (mut kx_max, mut kz_max, mut err_max, mut excess) = (0.0f64, 0.0f64, 0.0f64, f64::MIN);
    let (mut worst_x, mut worst_z) = (f64::MIN, f64::MIN);
    let mut reqs = Vec::new();
    for r in rs {
        let (k0, kz) = (k_x(r), k_z(r));
        let (mut sx, mut sz, mut lx, mut lz, mut rx, mut rz) = (
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
            Vec::new(),
        );
        let mut errs = Vec::new();
        for &t in &ts {
            let [ux, ex, uz, ez] = upper_ends(r * t, t, &sh)?;
            kx_max = kx_max.max(ux / t);
            kz_max = kz_max.max(uz / t);
            err_max = err_max.max(ex.max(ez) / t);
            excess = excess.max((ux / t - 0.75) / t);
            worst_x = worst_x.max(ux / (0.75 * t * (1.0 + t)));
            worst_z = worst_z.max(uz / (kz_star * t * (1.0 + t)));
            sx.push(ux);
            sz.push(uz);
            lx.push(ux - ex);
            lz.push(uz - ez);
            rx.push((ux - k0 * t).abs());
            rz.push((uz - kz * t).abs());
            errs.push((ex / t, ez / t));
            e = e
                .detail(format!("sup|x_T|/T at r={r}, T={t}"), ux / t)
                .detail(format!("sup|z_T − h_T|/T at r={r}, T={t}"), uz / t);
        }
        let fits = [
            fit_power_law(&ts, &sx)?,
            fit_power_law(&ts, &lx)?,
            fit_power_law(&ts, &sz)?,
            fit_power_law(&ts, &lz)?,
            // The remainder is fitted over T ≤ 2⁻⁴: the orbit's two peaks differ by
            // 2ρT = rT/(1 + r²), which at r = 1/32 and T = 2⁻³ (0.0038) is below the second-order
            // term (≈ 0.3T² = 0.0047), so there the sup can switch peaks and the remainder is
            // not a power law.
            fit_power_law(&ts[1..], &rx[1..])?,
            fit_power_law(&ts[1..], &rz[1..])?,
        ];
        // Richardson on sup/T = k + cT + O(T²): the limit from the two smallest T.
        let (s1x, s2x) = (sx[n - 1] / ts[n - 1], sx[n - 2] / ts[n - 2]);
        let (s1z, s2z) = (sz[n - 1] / ts[n - 1], sz[n - 2] / ts[n - 2]);
        let (limx, limz) = (2.0 * s1x - s2x, 2.0 * s1z - s2z);
        e = e
            .figure(format!("k₀(r) = ½ + r/(2(1 + r²)) at r={r}"), k0)
            .figure(format!("k_z(r) at r={r}"), kz)
            .figure(format!("limit of sup|x_T|/T (Richardson) at r={r}"), limx)
            .figure(
                format!("limit of sup|z_T − h_T|/T (Richardson) at r={r}"),
                limz,
            )
            .figure(format!("order of sup|x_T| in T at r={r}"), fits[0].order)
            .figure(
                format!("order of sup|z_T − h_T| in T at r={r}"),
                fits[2].order,
            )
            .figure(
                format!("order of |sup|x_T| − k₀T| in T at r={r}"),
                fits[4].order,
            )
            .figure(
                format!("its standard error at r={r}, x"),
                fits[4].order_std_error,
            )
            .figure(
                format!("order of |sup|z_T − h_T| − k_zT| in T at r={r}"),
                fits[5].order,
            )
            .figure(
                format!("its standard error at r={r}, z"),
                fits[5].order_std_error,
            );
        let (e1x, e1z) = errs[n - 1];
        reqs.push((
            r,
            fits,
            (limx, k0, (s1x - s2x).abs() + 2.0 * e1x),
            (limz, kz, (s1z - s2z).abs() + 2.0 * e1z),
        ));
    }
    e = e
        .figure("max sup|x_T|/T (upper ends)", kx_max)
        .figure("max sup|z_T − h_T(l(0),t)|/T (upper ends)", kz_max)
        .figure("k_z = max_r k_z(r)", kz_star)
        .figure(
            "max (sup|x_T|/T − ¾)/T: the second-order excess over ¾",
            excess,
        )
        .figure(
            "max error of sup/T (gap to sampled max + fixed point)",
            err_max,
        )
        .figure("sweep span (max/min T)", sweep.span());
    let half = "the 95 % half-width of the log–log slope (Student's t × standard error) plus the change of the order when the sampled maxima are fitted instead of the upper ends";
    for (r, fits, (limx, k0, errx), (limz, kz, errz)) in reqs {
        e = e
            .within(format!("order of sup|x_T| in T is 1 ± 0.1 at r={r}"), "Lemma 4.4.1 with p̄(0,0) = 0: ≤ kT", fits[0].order, 1.0, super::super::generic::ORDER_TOLERANCE)
            .error(fits[0].order_half_width() + (fits[0].order - fits[1].order).abs(), half)
            .within(format!("order of sup|z_T − h_T(l(0),t)| in T is 1 ± 0.1 at r={r}"), "Lemma 4.4.1, second bound: ≤ kT", fits[2].order, 1.0, super::super::generic::ORDER_TOLERANCE)
            .error(fits[2].order_half_width() + (fits[2].order - fits[3].order).abs(), half)
            .within(format!("sup|x_T|/T → k₀(r) = ½ + r/(2(1 + r²)): the Richardson limit within 1e-3 at r={r}"), "the first harmonic (module doc); 1e-3 a chosen scale (0.2 % of k₀)", limx, k0, 1e-3)
            .error(errx, "the change between the two smallest T (the extrapolation's size) plus twice the upper end's error there")
            .within(format!("sup|z_T − h_T|/T → k_z(r): the Richardson limit within 1e-3 at r={r}"), "the first harmonic (module doc); 1e-3 a chosen scale", limz, kz, 1e-3)
            .error(errz, "the change between the two smallest T (the extrapolation's size) plus twice the upper end's error there")
            .with(|e| {
                // At r = 1/32 the two peaks (gap rT/(1 + r²)) stay within the second-order term
                // up to T ≈ 2⁻⁵, so the remainder is not yet a power law over T ≤ 2⁻⁴ (fitted
                // 1.85 ± 0.17 at 95 %): its order is reported, not asserted.
                if r < 0.1 {
                    return e;
                }
                e.within(format!("the remainder |sup|x_T| − k₀T| is O(T²): order 2 ± 0.25 over T ≤ 2⁻⁴ at r={r}"), "the first harmonic is exact to first order in T (module doc); 0.25 a chosen allowance", fits[4].order, REMAINDER_ORDER, 0.25)
                    .error(fits[4].order_half_width(), "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error")
            });
    }
    Ok(e
        .at_most("sup|x_T| ≤ ¾T(1 + T) at every point", "k = max_r k₀(r) = ¾ (derived), with an allowance ¾T² for the O(T²) remainder (chosen; its measured constant is ≤ 0.04)", worst_x, 1.0)
        .regression()
        .at_most("sup|z_T − h_T(l(0),t)| ≤ k_z T(1 + T) at every point", "k_z = max_r k_z(r) (derived), with the same allowance", worst_z, 1.0)
        .regression())
}
