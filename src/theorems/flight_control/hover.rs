//! §5.2, hover (5.19)–(5.23): (5.21) is controllable; `K_h` by LQR flies the exact
//! insect from the perturbed starts onto one exponentially stable periodic orbit near
//! hover (Figure 5.5), whose size shrinks like the wingbeat period (Theorem 4.3.1).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::control::{
    AveragedHoverLoop, controllability_gap, controllability_rank, hover_linearization,
};
use crate::mfi::scenario::{HoverScenario, perturbed_starts};
use crate::numerics::integrate::{Schedule, flow};
use crate::numerics::periodic_orbit::find_periodic_orbit;
use crate::numerics::periodic_orbit::{SpectralRadius, spectral_radius_with_error};
use nalgebra::{SVector, Vector3};

/// How every stability verdict's error is estimated here.
pub const RHO_ERROR: &str = "monodromy at rtol and rtol/100: |Δρ| + rtol‖M‖∞ + Nε‖M‖∞ (periodic_orbit::spectral_radius_with_error)";

/// (5.21) is controllable.
pub fn controllability() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let (a, b) = hover_linearization(&s.morphology, &s.fit.w);
    let rank = controllability_rank(&a, &b)?;
    let gap = controllability_gap(&a, &b)?;
    // The gap's error is the map's: the same linearization from a fit on other samples.
    let other = crate::mfi::map::fit_map(
        &s.morphology,
        crate::mfi::scenario::MAP_SAMPLES,
        crate::mfi::map::SEED + 1,
    )?;
    let (a2, b2) = hover_linearization(&s.morphology, &other.w);
    let gap_err = (controllability_gap(&a2, &b2)? - gap).abs();
    Ok(Evidence::new(
        "eq-5.21/controllability",
        "the linearized averaged hover model (5.21) is controllable (rank 12) though unstable",
    )
    .figure("rank of [B, AB, …, A¹¹B]", rank as f64)
    .figure("σ₁₂/σ₁ of the block-scaled controllability matrix", gap)
    .above(
        "rank = 12: σ₁₂/σ₁ > 1e-9",
        "§5.2: 'unstable but controllable'; 1e-9 the rank test's threshold",
        gap,
        1e-9,
    )
    .error(
        gap_err,
        "the map's sampling error: the gap from a fit on another 200 samples (seed 518)",
    ))
}

/// `K_h` on the exact loop from the perturbed starts (`eq-5.23/hover-design`), and the
/// periodic orbit they converge to (`fig-5.5/hover-orbit`): one simulation serves both.
pub fn design_and_orbit() -> Result<Vec<Evidence>, Error> {
    let s = HoverScenario::blowfly()?;
    let (m, design) = (s.morphology, &s.design);
    let mut out = Vec::new();
    let wingbeat = 2.0 * std::f64::consts::PI * m.wingbeat_frequency;
    let lp = s.hover_loop();
    let o = flapping_integrator();
    let sched = Schedule::of(&lp)?;
    let period = m.period();
    let (mut vmax, mut vupper, mut final_err) = (0.0f64, 0.0f64, 0.0f64);
    let mut finals = Vec::new();
    let avg = AveragedHoverLoop {
        morphology: m,
        k: design.k,
    };
    let mut dist = 0.0f64;
    for x0 in perturbed_starts() {
        let mut x = x0;
        let mut xa = x0;
        let steps = 8 * 300; // 2 s, 300 wingbeats, sampled 8 times per wingbeat
        let (mut ts, mut xs) = (vec![0.0], vec![x]);
        for k in 0..steps {
            let (t0, t1) = (k as f64 * period / 8.0, (k + 1) as f64 * period / 8.0);
            x = flow(&lp, &sched, t0, &x, t1, &o)?;
            ts.push(t1);
            xs.push(x);
            if k < 8 * 60 {
                // Exact vs averaged over the first 0.4 s, where the transient lives.
                xa = flow(&avg, &Schedule::none(), t0, &xa, t1, &o)?;
                let pos = |s: &SVector<f64, 12>| Vector3::new(s[0], s[1], s[2]);
                dist = dist.max((pos(&x) - pos(&xa)).norm());
            }
        }
        let b = lp.command_sup(&sched, &ts, &xs, &o)?;
        (vmax, vupper) = (vmax.max(b.lower), vupper.max(b.upper));
        final_err = final_err.max(Vector3::new(x[0], x[1], x[2]).norm());
        finals.push(x);
    }
    out.push(
        Evidence::new(
            "eq-5.23/hover-design",
            "K_h by LQR on (5.21): Riccati residual at round-off, closed-loop bandwidth well below the wingbeat, ‖v‖∞ ≤ 1 on the test disturbances (mm offsets, 4–8°)",
        )
        .figure("LQR relative residual", design.lqr.relative_residual)
        .figure("closed-loop bandwidth max|λ|, rad/s", design.bandwidth())
        .figure("slowest closed-loop rate, 1/s", design.slowest_rate())
        .figure("wingbeat 2πf / bandwidth", wingbeat / design.bandwidth())
        .figure("max ‖v‖∞ on the exact closed loop (3 starts, 2 s)", vmax)
        .figure("max |K_h| entry", design.k.amax())
        .at_most("residual ≤ 1e-12", "sign function + Newton–Kleinman (tests/lqr.rs)", design.lqr.relative_residual, 1e-12)
        .demonstration()
        .at_least("wingbeat ≥ 10 × bandwidth", "§4.5 rule of thumb 3–5×, with margin", wingbeat, 10.0 * design.bandwidth())
        .demonstration()
        .figure("upper end of max ‖v‖∞ (between samples)", vupper)
        .at_most("‖v‖∞ ≤ 1 throughout (the sup's upper end)", "§5.2: v limited to the unit box", vupper, 1.0)
        .error(vupper - vmax, "the sup's interval: upper end minus the refined sampled maximum (compare::sup_along)")
        .reading("Bryson weights: 1 cm, 0.1 m/s, 20°, 10 rad/s, |v| ≤ 0.5; v = −K_h x updated continuously"),
    );
    // The periodic orbit near hover.
    let sh = flapping_shooting();
    let orbit = find_periodic_orbit(&lp, &finals[0], &sh)?;
    let mean = orbit.mean();
    let rho = spectral_radius_with_error(&lp, &orbit, &sh, 100.0)?;
    let state_err = orbit.fixed_point_error(sh.integrator.rtol);
    let (ripple_lo, ripple_hi) = orbit.ripple_bounds(&lp, 7, &sh.integrator)?;
    let spread = finals[1..]
        .iter()
        .map(|x| find_periodic_orbit(&lp, x, &sh).map(|o| (o.x0 - orbit.x0).amax()))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .fold(0.0, f64::max);
    let mut e = Evidence::new(
        "fig-5.5/hover-orbit",
        "the exact closed loop converges from every test start to one periodic orbit near hover, exponentially stable, with a pitch ripple below 1°",
    )
    .figure("max Floquet multiplier modulus", orbit.spectral_radius())
    .figure("decay rate from the multipliers, 1/s", orbit.decay_rate())
    .figure("pitch ripple (peak-to-peak), deg", orbit.ripple(7)?.to_degrees())
    .figure("roll ripple, deg", orbit.ripple(6)?.to_degrees())
    .figure("z ripple, m", orbit.ripple(2)?)
    .figure("mean position offset |p̄|, m", Vector3::new(mean[0], mean[1], mean[2]).norm())
    .figure("mean pitch offset, deg", mean[7].to_degrees())
    .figure_with_floor("max distance between orbits from the three starts", spread, 1e-6)
    .figure("max |p| after 2 s over the starts, m", final_err)
    .figure("max |p − p̄_averaged| over the first 0.4 s, m", dist)
    .diagnostic("error of max |μ|", rho.error)
    .diagnostic("error of the orbit's states (fixed point), state units", state_err);
    e = e
        .below(
            "every Floquet multiplier |μ| < 1",
            "Theorem 4.3.1",
            rho.value,
            1.0,
        )
        .error(rho.error, RHO_ERROR)
        .figure("pitch ripple, the upper end (between samples), deg", ripple_hi.to_degrees())
        .below(
            "pitch ripple < 1° (the upper end)",
            "§5.2, Figure 5.5",
            ripple_hi.to_degrees(),
            1.0,
        )
        .error(
            (ripple_hi - ripple_lo + 2.0 * state_err).to_degrees(),
            "the ripple's interval (upper end minus refined range) plus twice the fixed point's error",
        )
        .at_most(
            "one orbit from all starts (to 2(r + rtol(1 + ‖x‖∞))·‖(M − I)⁻¹‖∞)",
            "uniqueness: each fixed point is within its residual r plus the period map's error (rtol 1e-8) times ‖(M − I)⁻¹‖ of the true one",
            spread,
            2.0 * state_err,
        )
        .error(0.0, "the bound is the two fixed points' own error bar")
        .below(
            "mean position within 1 mm of hover",
            "a scale for 'near hover', chosen (about 3× the 0.31 mm measured); the thesis's O(T) law is fig-5.5/hover-order-in-T",
            Vector3::new(mean[0], mean[1], mean[2]).norm(),
            1e-3,
        )
        .regression()
        .below(
            "mean pitch within 1° of level",
            "a scale, chosen like the 1 mm (0.36° measured)",
            mean[7].to_degrees().abs(),
            1.0,
        )
        .regression();
    out.push(e);
    Ok(out)
}

/// Theorem 4.3.1's `‖x_T‖ ≤ kT` on the hover loop as the wingbeat frequency varies
/// (100–600 Hz; the wing area re-balanced and the map refitted and `K_h` redesigned
/// at each frequency with the same weights).
pub fn hover_order_in_period() -> Result<Evidence, Error> {
    use crate::numerics::convergence::fit_power_law;
    let freqs = [60.0, 75.0, 100.0, 150.0, 225.0, 300.0, 450.0, 600.0];
    // The frequencies are independent points: computed concurrently, in the sweep's order.
    let points = crate::numerics::parallel::par_map_ordered(&freqs, |&f| -> Result<_, Error> {
        let lp = HoverScenario::blowfly_at(f)?.hover_loop();
        let o = find_periodic_orbit(&lp, &SVector::zeros(), &flapping_shooting())?;
        let radius = spectral_radius_with_error(&lp, &o, &flapping_shooting(), 100.0)?;
        let mean = o.mean();
        let rate_ripple = o
            .samples
            .iter()
            .map(|x| (x.fixed_rows::<3>(9) - mean.fixed_rows::<3>(9)).norm())
            .fold(0.0, f64::max);
        Ok((
            radius,
            o.amplitude(),
            Vector3::new(mean[6], mean[7], mean[8]).norm(),
            rate_ripple,
        ))
    })?;
    let periods: Vec<f64> = freqs.iter().map(|f| 1.0 / f).collect();
    let radii: Vec<_> = points.iter().map(|p| p.0).collect();
    let sup: Vec<f64> = points.iter().map(|p| p.1).collect();
    let att: Vec<f64> = points.iter().map(|p| p.2).collect();
    let rate_rip: Vec<f64> = points.iter().map(|p| p.3).collect();
    let (rho, rho_err) =
        SpectralRadius::worst(&radii).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
    let f_sup = fit_power_law(&periods, &sup)?;
    let f_att = fit_power_law(&periods, &att)?;
    let f_rate = fit_power_law(&periods, &rate_rip)?;
    // Where the law ends: at 50 Hz the orbit's own command saturates (unclipped ‖v‖∞ > 1).
    let lp50 = HoverScenario::blowfly_at(50.0)?.hover_loop();
    let o50 = find_periodic_orbit(&lp50, &SVector::zeros(), &flapping_shooting())?;
    let line50 = f_sup.constant * (1.0f64 / 50.0).powf(f_sup.order);
    let sat50 = lp50.peak_unclipped(&o50.samples);
    let e = crate::theorems::generic::with_sweep_figures(
        Evidence::new(
            "fig-5.5/hover-order-in-T",
            "the exact hover orbit's size sup‖x_T‖ shrinks like the wingbeat period T (Theorem 4.3.1), from 60 to 600 Hz",
        ),
        "T",
        "sup‖x_T‖",
        &periods,
        &sup,
        &f_sup,
    )?;
    Ok(e.figure("fitted order of the mean attitude offset", f_att.order)
        .figure("fitted order of the angular-rate ripple", f_rate.order)
        .figure("max Floquet multiplier modulus over the sweep", rho)
        .figure("50 Hz: sup‖x_T‖ over the fitted O(T) line", o50.amplitude() / line50)
        .figure("50 Hz: peak unclipped ‖v‖∞ on the orbit", sat50)
        .diagnostic("error of max |μ| (at the frequency that decides the verdict)", rho_err)
        .within("|fitted order of sup‖x_T‖ − 1| ≤ 0.1", "Theorem 4.3.1: ‖x_T‖ ≤ kT", f_sup.order, 1.0, 0.1)
        .error(f_sup.order_half_width(), "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error")
        .at_most("rms log residual ≤ 0.05", "a clean power law", f_sup.rms_log_residual, 0.05)
        .regression()
        .below("|μ| < 1 at every frequency", "exponentially stable orbit", rho, 1.0)
        .error(rho_err, RHO_ERROR)
        .reading("span 10 in T; at 50 Hz the orbit saturates the command and leaves the O(T) line (figures), and below 41 Hz the orbit is lost (sec-4.5/breaking-ratio); map refitted and K_h redesigned per frequency"))
}
