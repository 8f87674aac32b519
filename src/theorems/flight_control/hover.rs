//! §5.2, hover (5.19)–(5.23): (5.21) is controllable; `K_h` by LQR flies the exact
//! insect from the perturbed starts onto one exponentially stable periodic orbit near
//! hover (Figure 5.5), whose size shrinks like the wingbeat period (Theorem 4.3.1).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::control::{
    AveragedHoverLoop, HoverWeights, controllability_gap, controllability_rank, hover_linearization,
};
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{HoverScenario, perturbed_starts};
use crate::numerics::integrate::{Schedule, flow};
use crate::numerics::periodic_orbit::find_periodic_orbit;
use crate::numerics::periodic_orbit::{SpectralRadius, spectral_radius_with_error};
use nalgebra::{SVector, Vector3};

/// How every stability verdict's error is estimated here.
pub const RHO_ERROR: &str = "monodromy at rtol and rtol/100: |Δρ| + rtol‖M‖∞ + Nε‖M‖∞ (periodic_orbit::spectral_radius_with_error)";

/// (5.21) is controllable (the rank of the column-block-scaled Kalman matrix, SI units);
/// `eq-5.21/unstable-but-controllable` measures "unstable" and repeats the rank test in
/// two scalings.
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
        "the linearized averaged hover model (5.21) is controllable (rank 12); its instability is measured by eq-5.21/unstable-but-controllable",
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

/// (5.21)'s `A`, block by block, against the linearization of (5.19)–(5.20) (E18). The
/// Jacobian of the averaged body (5.19) at hover (`Θ = 0`, at rest, mean wrench
/// `w₀ = (0, 0, mg, 0, 0, 0)`: lift balancing the weight) is taken by central
/// differences (`VectorField::jacobian`) and compared with the crate's
/// `hover_linearization`, then with (5.21) as printed, reordered from `(Θ, Θ̇, p, ṗ)` to
/// the body's `(p, ṗ, Θ, Θ̇)`. The printed `p̈` row `[M, 0, −(c/m)I, 0]` puts the damping
/// on `p`, where (5.20) has it on `ṗ`: as printed, `p̈ = −(c/m)p + MΘ`, a spring of
/// frequency `√(c/m)` with no damping, instead of `p̈ = −(c/m)ṗ + MΘ`.
pub fn a_matrix() -> Result<Evidence, Error> {
    use crate::mfi::body::AveragedBody;
    use crate::model::VectorField;
    use nalgebra::SMatrix;
    let s = HoverScenario::blowfly()?;
    let m = s.morphology;
    let mut w0 = SVector::<f64, 6>::zeros();
    w0[2] = m.mass * m.gravity;
    let body = AveragedBody {
        morphology: m,
        mean_wrench: w0,
    };
    let x0 = SVector::<f64, 12>::zeros();
    let rest = body.eval(0.0, &x0).amax();
    let j = body.jacobian(0.0, &x0);
    let (a, _) = hover_linearization(&m, &s.fit.w);
    let crate_err = (j - a).amax();
    // (5.21) as printed, in the body's order: 3×3 blocks (row, column), body block
    // 0 = p, 1 = ṗ, 2 = Θ, 3 = Θ̇ (the print's order is Θ, Θ̇, p, ṗ).
    let c_m = m.body_damping / m.mass;
    let g = m.gravity;
    let eye = |i: usize, k: usize| if i == k { 1.0 } else { 0.0 };
    let mm = |i: usize, k: usize| match (i, k) {
        (0, 1) => g,
        (1, 0) => -g,
        _ => 0.0,
    };
    let mut printed = SMatrix::<f64, 12, 12>::zeros();
    for i in 0..3 {
        for k in 0..3 {
            printed[(6 + i, 9 + k)] = eye(i, k); // Θ̇ row: [0, I, 0, 0]
            printed[(i, 3 + k)] = eye(i, k); // ṗ row: [0, 0, 0, I]
            printed[(3 + i, 6 + k)] = mm(i, k); // p̈ row: M on Θ …
            printed[(3 + i, k)] = -c_m * eye(i, k); // … and −(c/m)I on p, as printed
        }
    }
    let diff = printed - j;
    let block_max = |r: usize, c: usize| {
        (0..3)
            .flat_map(|i| (0..3).map(move |k| (i, k)))
            .map(|(i, k)| diff[(3 * r + i, 3 * c + k)].abs())
            .fold(0.0, f64::max)
    };
    let mut others = 0.0f64;
    for r in 0..4 {
        for c in 0..4 {
            if (r, c) != (1, 0) && (r, c) != (1, 1) {
                others = others.max(block_max(r, c));
            }
        }
    }
    let (on_p, on_pdot) = (block_max(1, 0), block_max(1, 1));
    // The translational modes: as printed p̈ = −(c/m)p, eigenvalues ±j√(c/m); derived
    // p̈ = −(c/m)ṗ, eigenvalues 0 and −c/m.
    let eig = crate::numerics::linalg::eigenvalues::<12>;
    let printed_max_im = eig(&printed)?
        .iter()
        .map(|l| l.im.abs())
        .fold(0.0, f64::max);
    let derived_min_re = eig(&j)?.iter().map(|l| l.re).fold(f64::INFINITY, f64::min);
    // Central differences of a smooth field with step 1e-6(1 + |x|): truncation of
    // order g·h² for the rotation, round-off of order 1e-16·|f|/h.
    let fd_err = 1e-6;
    Ok(Evidence::new(
        "eq-5.21/a-matrix",
        "(5.21)'s A is the linearization of (5.19)–(5.20) at hover, block by block: the crate's hover_linearization is; the print's p̈ row [M, 0, −(c/m)I, 0] puts the damping on p instead of ṗ",
    )
    .figure_with_floor("‖ẋ‖∞ of (5.19) at hover with w₀ = mg ẑ", rest, 1e-12)
    .figure_with_floor("max |J − A_crate| (J the Jacobian of (5.19))", crate_err, 1e-9)
    .figure("c/m, 1/s", c_m)
    .figure("|printed − J| on the p̈/p block", on_p)
    .figure("|printed − J| on the p̈/ṗ block", on_pdot)
    .figure_with_floor("max |printed − J| on the other 14 blocks", others, 1e-9)
    .figure("max |Im λ| of the printed A (√(c/m) if p is a spring), 1/s", printed_max_im)
    .figure("min Re λ of the derived A (−c/m), 1/s", derived_min_re)
    .at_most(
        "the crate's A is (5.19)'s Jacobian at hover: max |J − A_crate| ≤ 1e-5",
        "linearizing (5.19) with w̄ = w₀ + Wv gives (5.20); central differences to ~1e-6",
        crate_err,
        1e-5,
    )
    .error(fd_err, "central differences, step 1e-6(1 + |x|)")
    .at_most(
        "the printed A agrees with J outside the p̈ row's p and ṗ blocks: ≤ 1e-5",
        "(5.21) as printed, reordered to (p, ṗ, Θ, Θ̇)",
        others,
        1e-5,
    )
    .error(fd_err, "central differences, step 1e-6(1 + |x|)")
    .within(
        "the printed p̈/p block differs from J by c/m (−(c/m)I where J has 0)",
        "(5.20): p̈ = −(c/m)ṗ + MΘ + W_f v/m",
        on_p,
        c_m,
        1e-5,
    )
    .error(fd_err, "central differences, step 1e-6(1 + |x|)")
    .demonstration()
    .within(
        "the printed p̈/ṗ block differs from J by c/m (0 where J has −(c/m)I)",
        "(5.20): p̈ = −(c/m)ṗ + MΘ + W_f v/m",
        on_pdot,
        c_m,
        1e-5,
    )
    .error(fd_err, "central differences, step 1e-6(1 + |x|)")
    .demonstration()
    .erratum("E18"))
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
    // §5.2's "only the pitch angle exhibits an oscillatory behavior": roll's and yaw's ripple
    // (upper ends) against pitch's (lower end).
    let (_, roll_hi) = orbit.ripple_bounds(&lp, 6, &sh.integrator)?;
    let (_, yaw_hi) = orbit.ripple_bounds(&lp, 8, &sh.integrator)?;
    let others_share = roll_hi.max(yaw_hi) / ripple_lo;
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
        .figure("roll ripple, the upper end (between samples), deg", roll_hi.to_degrees())
        .figure("yaw ripple, the upper end (between samples), deg", yaw_hi.to_degrees())
        .below(
            "only pitch oscillates: roll's and yaw's ripple (upper ends) below 1 % of pitch's (lower end)",
            "§5.2: 'only the pitch angle exhibits an oscillatory behavior' (1 % is this reading of 'only')",
            others_share,
            0.01,
        )
        .error(
            2.0 * state_err / ripple_lo,
            "twice the fixed point's error over the pitch ripple (the upper ends already bound the sampling)",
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
    order_in_period(OrderSweep {
        id: "fig-5.5/hover-order-in-T",
        claim: "the exact hover orbit's size sup‖x_T‖ shrinks like the wingbeat period T (Theorem 4.3.1), from 60 to 600 Hz",
        insect: Morphology::blowfly()?,
        freqs: &[60.0, 75.0, 100.0, 150.0, 225.0, 300.0, 450.0, 600.0],
        low: 50.0,
        nominal: None,
        reading: "span 10 in T; at 50 Hz the orbit saturates the command and leaves the O(T) line (figures), and below 41 Hz the orbit is lost (sec-4.5/breaking-ratio); map refitted and K_h redesigned per frequency",
    })
}

/// [`hover_order_in_period`] on the fruit fly (nominal 220 Hz), the second insect of
/// §4.3's "the wingbeat period of flying insects is small enough" (issue 3 of §4.3).
pub fn hover_order_in_period_fruit_fly() -> Result<Evidence, Error> {
    order_in_period(OrderSweep {
        id: "fig-5.5/hover-order-in-T/fruit-fly",
        claim: "the fruit fly's exact hover orbit shrinks like the wingbeat period T (Theorem 4.3.1), from 147 to 880 Hz, around its 220 Hz",
        insect: Morphology::fruit_fly()?,
        freqs: &[147.0, 220.0, 330.0, 440.0, 660.0, 880.0],
        low: 88.0,
        nominal: Some(220.0),
        reading: "span 6 in T around the nominal 220 Hz; the blowfly's LQR weights (HoverWeights::default), so the fruit fly's loop is faster relative to its wingbeat (the ratio figure); at 88 Hz the orbit leaves the O(T) line and its command saturates (figures), and at 55 Hz no orbit is found; map refitted and K_h redesigned per frequency",
    })
}

/// One insect's sweep for [`order_in_period`].
struct OrderSweep<'a> {
    id: &'a str,
    claim: &'a str,
    insect: Morphology,
    freqs: &'a [f64],
    /// A frequency below the sweep, reported as figures (where the law ends).
    low: f64,
    /// The insect's own frequency, if its wingbeat-to-bandwidth ratio is reported.
    nominal: Option<f64>,
    reading: &'a str,
}

fn order_in_period(sw: OrderSweep<'_>) -> Result<Evidence, Error> {
    use crate::numerics::convergence::fit_power_law;
    let OrderSweep {
        id,
        claim,
        insect,
        freqs,
        low,
        nominal,
        reading,
    } = sw;
    // The frequencies are independent points: computed concurrently, in the sweep's order.
    let points = crate::numerics::parallel::par_map_ordered(freqs, |&f| -> Result<_, Error> {
        let lp = HoverScenario::insect_at(insect, f)?.hover_loop();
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
    // Where the law ends: at the low frequency the orbit's own command saturates
    // (unclipped ‖v‖∞ > 1) for the blowfly.
    let lp_low = HoverScenario::insect_at(insect, low)?.hover_loop();
    let o_low = find_periodic_orbit(&lp_low, &SVector::zeros(), &flapping_shooting())?;
    let line_low = f_sup.constant * (1.0f64 / low).powf(f_sup.order);
    let sat_low = lp_low.peak_unclipped(&o_low.samples);
    let mut e = crate::theorems::generic::with_sweep_figures(
        Evidence::new(id, claim),
        "T",
        "sup‖x_T‖",
        &periods,
        &sup,
        &f_sup,
    )?;
    if let Some(s) = e.sweeps.last_mut() {
        s.expected = Some((1.0, 0.1));
    }
    if let Some(f) = nominal {
        let r = HoverScenario::insect_at(insect, f)?.wingbeat_over_bandwidth();
        e = e.figure(format!("{f} Hz: wingbeat over the loop's bandwidth"), r);
    }
    Ok(e.figure("fitted order of the mean attitude offset", f_att.order)
        .figure("fitted order of the angular-rate ripple", f_rate.order)
        .figure("max Floquet multiplier modulus over the sweep", rho)
        .figure(format!("{low} Hz: sup‖x_T‖ over the fitted O(T) line"), o_low.amplitude() / line_low)
        .figure(format!("{low} Hz: peak unclipped ‖v‖∞ on the orbit"), sat_low)
        .diagnostic("error of max |μ| (at the frequency that decides the verdict)", rho_err)
        .within("|fitted order of sup‖x_T‖ − 1| ≤ 0.1", "Theorem 4.3.1: ‖x_T‖ ≤ kT", f_sup.order, 1.0, 0.1)
        .error(f_sup.order_half_width(), "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error")
        .at_most("rms log residual ≤ 0.05", "a clean power law", f_sup.rms_log_residual, 0.05)
        .regression()
        .below("|μ| < 1 at every frequency", "exponentially stable orbit", rho, 1.0)
        .error(rho_err, RHO_ERROR)
        .reading(reading))
}

/// `eq-5.20/blocks`: (5.20)'s `A` and `B` as the crate writes them by hand
/// ([`hover_linearization`]) against central differences of the averaged model (5.19),
/// `x' = s(x) + S(x)w̄(v)` with the affine map `w̄(v) = w₀ + Wv`, `w₀ = mg ẑ` (the
/// assumption `f₀ = mg` under (5.20)) and the fitted `W` of (5.17), at hover `x = 0`,
/// `v = 0`. Body state order `(p, ṗ, Θ, Θ̇)` (m, m/s, rad, rad/s), so `A`'s blocks are
/// 1/s or 1/s² and `B`'s m/s² or rad/s² per unit of `v`. Two steps (1e-4 and 1e-6) give the
/// differences' error (their difference: the coarse step's truncation `h²f‴/6` dominates).
/// Beside it, the same `A` and `B` with the exact mean wrench (5.7) in place of the map: its
/// `A` needs `w̄(0) = mg ẑ`, which the balanced wing gives only in `f_z`, and its `B` is
/// the tangent `∂w̄/∂v(0)`, not the fitted `W` (figures, not (5.20)'s claim).
pub fn blocks_5_20() -> Result<Evidence, Error> {
    use crate::mfi::body::rigid_body_rhs;
    use crate::numerics::differences::central_jacobian_of;
    use nalgebra::SMatrix;
    let s = HoverScenario::blowfly()?;
    let m = s.morphology;
    let mut w0 = SVector::<f64, 6>::zeros();
    w0[2] = m.mass * m.gravity;
    let w = s.fit.w;
    let (a, b) = hover_linearization(&m, &w);
    let x0 = SVector::<f64, 12>::zeros();
    let v0 = SVector::<f64, 6>::zeros();
    let jac = |h: f64| {
        (
            central_jacobian_of(|x| rigid_body_rhs(&m, x, &(w0 + w * v0)), &x0, h),
            central_jacobian_of(|v| rigid_body_rhs(&m, &x0, &(w0 + w * v)), &v0, h),
        )
    };
    let (a1, b1) = jac(1e-6);
    let (a2, b2) = jac(1e-4);
    // Block (r, c) of a matrix with 3-row blocks and `cw`-column blocks.
    fn block_max<const C: usize>(d: &SMatrix<f64, 12, C>, r: usize, c: usize, cw: usize) -> f64 {
        let mut x = 0.0f64;
        for i in 0..3 {
            for k in 0..cw {
                x = x.max(d[(3 * r + i, cw * c + k)].abs());
            }
        }
        x
    }
    let da = a1 - a;
    let db = b1 - b;
    let (ea, eb) = ((a1 - a2).amax(), (b1 - b2).amax());
    let names = ["p", "ṗ", "Θ", "Θ̇"];
    // The structurally non-zero blocks of (5.20): A (row, column), B rows.
    let a_blocks = [
        (0, 1, "ṗ/ṗ = I"),
        (1, 1, "p̈/ṗ = −(c/m)I"),
        (1, 2, "p̈/Θ = M (g θ, −g φ)"),
        (2, 3, "Θ̇/Θ̇ = I"),
    ];
    let b_blocks = [(1, "p̈ = W_f/m"), (3, "Θ̈ = I⁻¹W_τ")];
    let mut others_a = 0.0f64;
    for r in 0..4 {
        for c in 0..4 {
            if !a_blocks.iter().any(|&(br, bc, _)| (br, bc) == (r, c)) {
                others_a = others_a.max(block_max(&da, r, c, 3));
            }
        }
    }
    let others_b = block_max(&db, 0, 0, 6).max(block_max(&db, 2, 0, 6));
    // Signs: every entry larger than 1e-6 of its matrix's largest, in A_crate and in J.
    let sign_flips = |x: &[f64], y: &[f64], scale: f64| {
        x.iter()
            .zip(y)
            .filter(|(p, q)| {
                (p.abs() > 1e-6 * scale || q.abs() > 1e-6 * scale) && p.signum() != q.signum()
            })
            .count()
    };
    let flips = sign_flips(a.as_slice(), a1.as_slice(), a.amax())
        + sign_flips(b.as_slice(), b1.as_slice(), b.amax());
    let rel_a = da.amax() / a.amax();
    let rel_b = db.amax() / b.amax();
    let err_a = (ea + 16.0 * f64::EPSILON * a.amax() / 1e-6) / a.amax();
    let err_b = (eb + 16.0 * f64::EPSILON * b.amax() / 1e-6) / b.amax();
    // The exact mean wrench (5.7) in place of the map.
    let exact0 = crate::mfi::wrench::mean_wrench(&m, &v0)?.wrench;
    let (_, tangent) = crate::mfi::map::jacobian_at_zero(&m)?;
    let (_, b_exact) = hover_linearization(&m, &tangent);
    let tau0 = m.tau0();
    let mut e = Evidence::new(
        "eq-5.20/blocks",
        "(5.20)'s A and B, the linearization of (5.19) at hover with w̄ = mg ẑ + Wv, are the crate's hand-written blocks, entry by entry and sign by sign",
    )
    .reading("(5.19) with the affine map of (5.17) and w₀ = mg ẑ, as (5.20) assumes; central differences at x = 0, v = 0 with steps 1e-6 (compared) and 1e-4 (the error); blocks in the body order (p, ṗ, Θ, Θ̇)");
    for &(r, c, what) in &a_blocks {
        e = e.figure_with_floor(
            format!(
                "A block {}/{} ({what}): max |J − A_crate|",
                names[r], names[c]
            ),
            block_max(&da, r, c, 3),
            1e-7,
        );
    }
    for &(r, what) in &b_blocks {
        let scale = block_max(&b, r, 0, 6);
        e = e.figure_with_floor(
            format!(
                "B block {} ({what}): max |J_v − B_crate| / max |B block|",
                names[r],
            ),
            block_max(&db, r, 0, 6) / scale,
            1e-7,
        );
    }
    Ok(e.figure_with_floor("A's other 12 blocks (zero in (5.20)): max |J|, 1/s or 1/s²", others_a, 1e-7)
        .figure_with_floor("B's p and Θ rows (zero in (5.20)): max |J_v| / max |B|", others_b / b.amax(), 1e-7)
        .figure("sign disagreements (entries above 1e-6 of the largest)", flips as f64)
        .figure("exact (5.7) at v = 0: f_z/mg", exact0[2] / m.f0())
        .figure_with_floor("exact (5.7) at v = 0: max(|f_x|, |f_y|)/mg", exact0[0].abs().max(exact0[1].abs()) / m.f0(), 1e-9)
        .figure_with_floor("exact (5.7) at v = 0: max |τ|/τ₀", exact0.fixed_rows::<3>(3).amax() / tau0, 1e-9)
        .figure("B with the tangent ∂w̄/∂v(0) of (5.7) against B_crate (fitted W): max |ΔB| / max |B|", (b_exact - b).amax() / b.amax())
        .diagnostic("error of max |J − A_crate| / max |A|", err_a)
        .diagnostic("error of max |J_v − B_crate| / max |B|", err_b)
        .at_most(
            "A: max |J − A_crate| ≤ 1e-6 max |A|",
            "(5.20): p̈ = −(c/m)ṗ + W_f v/m + g(θ, −φ, 0), Θ̈ = I⁻¹W_τ v; 1e-6 chosen, far above the differences' error",
            rel_a,
            1e-6,
        )
        .error(err_a, "steps 1e-6 against 1e-4 (their difference), plus round-off 16ε max|A|/h")
        .at_most(
            "B: max |J_v − B_crate| ≤ 1e-6 max |B|",
            "(5.20), as above",
            rel_b,
            1e-6,
        )
        .error(err_b, "steps 1e-6 against 1e-4 (their difference), plus round-off 16ε max|B|/h")
        .at_most(
            "no sign differs between J and the crate's A, B (entries above 1e-6 of the largest)",
            "(5.20)'s signs, g(θ, −φ, 0) among them",
            flips as f64,
            0.0,
        )
        .demonstration())
}

/// Central-difference Jacobian of a hover loop's field `f` at `x0` (at `t = 0`: the
/// averaged loops are autonomous), steps `c·h_j` with `h_j` = 1e-4 of `w`'s Bryson scales
/// (position, velocity, angle, rate), so each state is nudged in proportion to its size. A
/// non-finite column is an error.
pub(super) fn hover_jacobian<F: crate::model::VectorField<12>>(
    f: &F,
    x0: &SVector<f64, 12>,
    w: &HoverWeights,
    c: f64,
) -> Result<nalgebra::SMatrix<f64, 12, 12>, Error> {
    hover_jacobian_at(f, 0.0, x0, w, c)
}

/// [`hover_jacobian`] at time `t` (for a periodic field's Jacobian along the wingbeat).
pub(super) fn hover_jacobian_at<F: crate::model::VectorField<12>>(
    f: &F,
    t: f64,
    x0: &SVector<f64, 12>,
    w: &HoverWeights,
    c: f64,
) -> Result<nalgebra::SMatrix<f64, 12, 12>, Error> {
    let h = |j: usize| c * 1e-4 * [w.position, w.velocity, w.angle, w.rate][j / 3];
    let mut jac = nalgebra::SMatrix::<f64, 12, 12>::zeros();
    for j in 0..12 {
        let mut e = SVector::<f64, 12>::zeros();
        e[j] = h(j);
        let col = (f.eval(t, &(x0 + e)) - f.eval(t, &(x0 - e))) / (2.0 * h(j));
        if !col.iter().all(|c| c.is_finite()) {
            return Err(crate::error::NumericsError::InvalidArgument {
                name: "averaged hover field",
                value: f64::NAN,
                reason: "not finite near its equilibrium",
            }
            .into());
        }
        jac.set_column(j, &col);
    }
    Ok(jac)
}
