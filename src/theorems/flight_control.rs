//! §5.2: hover control designed on the averaged model, flown on the exact one.
//!
//! (5.21) is built from the fitted map (5.16); `K_h` by LQR (Bryson weights,
//! [`HoverWeights`]); the exact insect flies `u = g₀(t) + G(t)v`, `v = −K_h x`
//! (5.23). Theorem 4.3.1 predicts convergence to a periodic orbit near hover;
//! §5.2 says its pitch ripple is below 1° (Figure 5.5).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{AveragedBody, flapping_integrator, flapping_shooting};
use crate::mfi::control::{
    HoverLoop, HoverWeights, controllability_rank, design_hover, hover_linearization,
};
use crate::mfi::map::{SEED, fit_map};
use crate::mfi::morphology::Morphology;
use crate::mfi::wrench::mean_wrench;
use crate::model::VectorField;
use crate::numerics::integrate::{Schedule, flow};
use crate::numerics::periodic_orbit::find_periodic_orbit;
use nalgebra::{SVector, Vector3};

/// The perturbed starts of the hover tests: position offsets of a few mm, attitude of several degrees.
pub fn test_starts() -> Vec<SVector<f64, 12>> {
    let mut out = Vec::new();
    for (p, ang) in [
        ([3e-3, 0.0, -2e-3], [5.0, -5.0, 0.0]),
        ([-2e-3, 3e-3, 2e-3], [-4.0, 6.0, 8.0]),
        ([0.0, 0.0, 0.0], [0.0, 8.0, 0.0]),
    ] {
        let mut x = SVector::<f64, 12>::zeros();
        for i in 0..3 {
            x[i] = p[i];
            x[6 + i] = f64::to_radians(ang[i]);
        }
        out.push(x);
    }
    out
}

/// The averaged closed loop `x' = s(x) + S(x) w̄(−Kx)` with the exact mean wrench by quadrature.
struct AveragedHover {
    morphology: Morphology,
    k: nalgebra::SMatrix<f64, 6, 12>,
}

impl VectorField<12> for AveragedHover {
    fn eval(&self, _t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        let v = -(self.k * x);
        let w = mean_wrench(&self.morphology, &v)
            .map(|m| m.wrench)
            .unwrap_or_else(|_| SVector::repeat(f64::NAN));
        AveragedBody {
            morphology: self.morphology,
            mean_wrench: w,
        }
        .eval(0.0, x)
    }
}

/// The blowfly at wingbeat frequency `f` (wing area re-balanced), its map refitted and
/// `K_h` designed with the default weights.
fn hover_design_at(f: f64) -> Result<(Morphology, crate::mfi::control::HoverDesign), Error> {
    let m = Morphology {
        wingbeat_frequency: f,
        ..Morphology::blowfly()
    }
    .balanced()?;
    let fit = fit_map(&m, 200, SEED)?;
    let d = design_hover(&m, &fit.w, &HoverWeights::default())?;
    Ok((m, d))
}

/// Theorem 4.3.1's `‖x_T‖ ≤ kT` on the hover loop as the wingbeat frequency varies
/// (100–600 Hz; the wing area re-balanced and the map refitted and `K_h` redesigned
/// at each frequency with the same weights).
pub fn hover_order_in_period() -> Result<Evidence, Error> {
    use crate::numerics::convergence::fit_power_law;
    let freqs = [60.0, 75.0, 100.0, 150.0, 225.0, 300.0, 450.0, 600.0];
    let (mut periods, mut sup, mut att, mut rate_rip, mut rho) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), 0.0f64);
    for f in freqs {
        let (m, d) = hover_design_at(f)?;
        let lp = HoverLoop::new(m, d.k);
        let o = find_periodic_orbit(&lp, &SVector::zeros(), &flapping_shooting())?;
        let mean = o.mean();
        periods.push(1.0 / f);
        sup.push(o.amplitude());
        att.push(Vector3::new(mean[6], mean[7], mean[8]).norm());
        rate_rip.push(
            o.samples
                .iter()
                .map(|x| (x.fixed_rows::<3>(9) - mean.fixed_rows::<3>(9)).norm())
                .fold(0.0, f64::max),
        );
        rho = rho.max(o.spectral_radius());
    }
    let f_sup = fit_power_law(&periods, &sup)?;
    let f_att = fit_power_law(&periods, &att)?;
    let f_rate = fit_power_law(&periods, &rate_rip)?;
    // Where the law ends: at 50 Hz the orbit's own command saturates (unclipped ‖v‖∞ > 1).
    let (m50, d50) = hover_design_at(50.0)?;
    let lp50 = HoverLoop::new(m50, d50.k);
    let o50 = find_periodic_orbit(&lp50, &SVector::zeros(), &flapping_shooting())?;
    let line50 = f_sup.constant * (1.0f64 / 50.0).powf(f_sup.order);
    let sat50 = o50
        .samples
        .iter()
        .map(|x| lp50.unclipped_command(x).amax())
        .fold(0.0, f64::max);
    let e = super::generic::with_sweep_figures(
        Evidence::new(
            "fig-5.5/hover-order-in-T",
            "the exact hover orbit's size sup‖x_T‖ shrinks like the wingbeat period T (Theorem 4.3.1), from 60 to 600 Hz",
        ),
        "T",
        "sup‖x_T‖",
        &periods,
        &sup,
        &f_sup,
    );
    Ok(e.figure("fitted order of the mean attitude offset", f_att.order)
        .figure("fitted order of the angular-rate ripple", f_rate.order)
        .figure("max Floquet multiplier modulus over the sweep", rho)
        .figure("50 Hz: sup‖x_T‖ over the fitted O(T) line", o50.amplitude() / line50)
        .figure("50 Hz: peak unclipped ‖v‖∞ on the orbit", sat50)
        .require("|fitted order of sup‖x_T‖ − 1| ≤ 0.1", "Theorem 4.3.1: ‖x_T‖ ≤ kT", (f_sup.order - 1.0).abs() <= 0.1)
        .require("rms log residual ≤ 0.05", "a clean power law", f_sup.rms_log_residual <= 0.05)
        .require("|μ| < 1 at every frequency", "exponentially stable orbit", rho < 1.0)
        .reading("span 10 in T; at 50 Hz the orbit saturates the command and leaves the O(T) line (figures), and below 41 Hz the orbit is lost (sec-4.5/breaking-ratio); map refitted and K_h redesigned per frequency"))
}

/// Does the exact hover loop, designed on the average at wingbeat frequency `f`, hold a
/// 3° pitch perturbation for 1 s? "Holds" = stays within 1 cm and 0.5 rad and the
/// integrator succeeds. Returns (holds, wingbeat/bandwidth ratio, peak unclipped ‖v‖∞).
fn holds_hover(f: f64) -> Result<(bool, f64, f64), Error> {
    let (m, d) = hover_design_at(f)?;
    let ratio = 2.0 * std::f64::consts::PI * f / d.bandwidth();
    let lp = HoverLoop::new(m, d.k);
    let o = flapping_integrator();
    let sched = Schedule::of(&lp)?;
    let mut x = SVector::<f64, 12>::zeros();
    x[7] = 3f64.to_radians();
    let mut peak = 0.0f64;
    let beats = f.ceil() as usize;
    for k in 0..beats {
        match flow(&lp, &sched, k as f64 / f, &x, (k + 1) as f64 / f, &o) {
            Ok(y) => x = y,
            Err(_) => return Ok((false, ratio, peak)),
        }
        peak = peak.max(lp.unclipped_command(&x).amax());
        let pos = Vector3::new(x[0], x[1], x[2]).norm();
        let ang = Vector3::new(x[6], x[7], x[8]).amax();
        if !(pos < 0.01 && ang < 0.5) {
            return Ok((false, ratio, peak));
        }
    }
    Ok((true, ratio, peak))
}

/// Where averaging stops carrying the design: lower the wingbeat frequency at fixed
/// weights (wing area re-balanced, map refitted, K_h redesigned: the bandwidth stays
/// ≈ 34 rad/s) until the exact loop no longer holds hover; bisection on the frequency.
pub fn breaking_point() -> Result<Evidence, Error> {
    let (mut lo, mut hi) = (20.0f64, 150.0f64);
    let (ok_hi, _, _) = holds_hover(hi)?;
    let (ok_lo, _, _) = holds_hover(lo)?;
    for _ in 0..7 {
        let mid = 0.5 * (lo + hi);
        if holds_hover(mid)?.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let (_, ratio_hold, peak_hold) = holds_hover(hi)?;
    let (_, ratio_break, _) = holds_hover(lo)?;
    // The orbit's own stability: scan down to the first frequency whose orbit is unstable
    // or gone, then bisect on |μ| = 1.
    let scan = [150.0, 100.0, 70.0, 55.0, 50.0, 45.0, 42.0, 40.0, 35.0, 30.0];
    let mut stable = (scan[0], orbit_at(scan[0])?);
    let mut unstable = None;
    for &f in &scan[1..] {
        let r = orbit_at(f)?;
        if r.1 < 1.0 {
            stable = (f, r);
        } else {
            unstable = Some((f, r));
            break;
        }
    }
    let (mut f_s, mut r_s) = stable;
    let (mut f_u, _) = unstable.unwrap_or((f64::NAN, (f64::NAN, f64::INFINITY, f64::NAN)));
    if f_u.is_finite() {
        for _ in 0..5 {
            let mid = 0.5 * (f_s + f_u);
            let r = orbit_at(mid)?;
            if r.1 < 1.0 {
                (f_s, r_s) = (mid, r);
            } else {
                f_u = mid;
            }
        }
    }
    let ratio_floquet = r_s.0;
    Ok(Evidence::new(
        "sec-4.5/breaking-ratio",
        "the averaged design stops carrying the exact insect when the wingbeat is only a few times faster than the closed loop; the thesis's rule of thumb is 3–5×",
    )
    .figure("lowest wingbeat that holds hover, Hz", hi)
    .figure("highest wingbeat that fails, Hz", lo)
    .figure("wingbeat/bandwidth where it still holds", ratio_hold)
    .figure("wingbeat/bandwidth where it fails", ratio_break)
    .figure("peak unclipped ‖v‖∞ at the lowest holding wingbeat", peak_hold)
    .figure("lowest wingbeat with a stable orbit (Floquet), Hz", f_s)
    .figure("highest wingbeat with an unstable or no orbit, Hz", f_u)
    .figure("wingbeat/bandwidth, last stable orbit (Floquet)", ratio_floquet)
    .figure("max |μ| there", r_s.1)
    .figure("peak unclipped ‖v‖∞ on that orbit", r_s.2)
    .require("150 Hz holds and 20 Hz fails (the bracket is real)", "the bisection needs a sign change", ok_hi && !ok_lo)
    .require(
        "the breaking ratio is of the order of the rule of thumb: between 2 and 20",
        "§4.5 (3–5×); an order-of-magnitude check, the rule is not a theorem",
        (2.0..=20.0).contains(&ratio_break),
    )
    .require(
        "the orbit loses stability (|μ| crosses 1) at a ratio between 2 and 20, below the holding ratio",
        "§4.5; the 3° perturbation leaves the shrinking basin before the orbit itself goes unstable",
        f_u.is_finite() && (2.0..=20.0).contains(&ratio_floquet) && ratio_floquet <= ratio_hold,
    )
    .reading("holding = within 1 cm and 0.5 rad for 1 s after a 3° pitch perturbation, v clipped to the unit box; bisection to 1 Hz; the Floquet crossing by shooting from hover, bisection to 0.1 Hz; below ≈ 52 Hz the orbit itself saturates (unclipped ‖v‖∞ > 1)"))
}

/// `(wingbeat/bandwidth, max |μ|, peak unclipped ‖v‖∞)` of the hover orbit at wingbeat `f`,
/// with `|μ| = ∞` when shooting finds no orbit.
fn orbit_at(f: f64) -> Result<(f64, f64, f64), Error> {
    let (m, d) = hover_design_at(f)?;
    let ratio = 2.0 * std::f64::consts::PI * f / d.bandwidth();
    let lp = HoverLoop::new(m, d.k);
    Ok(
        match find_periodic_orbit(&lp, &SVector::zeros(), &flapping_shooting()) {
            Ok(o) => (
                ratio,
                o.spectral_radius(),
                o.samples
                    .iter()
                    .map(|x| lp.unclipped_command(x).amax())
                    .fold(0.0, f64::max),
            ),
            Err(_) => (ratio, f64::INFINITY, f64::NAN),
        },
    )
}

/// Lemma 4.4.1 on the full model: hover through the thorax actuators (5.27)–(5.31).
pub fn thorax_hover() -> Result<Evidence, Error> {
    use crate::mfi::actuator::{ActuatedHover, Thorax};
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let thorax = Thorax::blowfly();
    let actuator_rate = thorax.omega0 / (2.0 * thorax.q);
    let base = HoverWeights::default();
    let mut e = Evidence::new(
        "lemma-4.4.1/thorax-hover",
        "with the thorax actuators in the loop (feedforward (5.31)), hover stays stable when the control bandwidth is a few times below the actuators' (decay rate ω₀/2Q), and loses stability when the two are comparable, while the actuator-free loop is still stable",
    )
    .figure("actuator decay rate ω₀/2Q, 1/s", actuator_rate)
    .reading("J = 4e-12 kg·m² per angle (assumed); the actuators start on their steady state; v clipped to the unit box");
    let mut results = Vec::new();
    for scale in [1.0, 4.0] {
        let w = HoverWeights {
            position: base.position / scale,
            velocity: base.velocity / scale,
            angle: base.angle / scale,
            rate: base.rate / scale,
            input: base.input,
        };
        let d = design_hover(&m, &fit.w, &w)?;
        let hover = HoverLoop::new(m, d.k);
        let act = ActuatedHover { hover, thorax };
        let free = find_periodic_orbit(&hover, &SVector::zeros(), &flapping_shooting())?;
        // Settle for 2 s from a perturbed start, then shoot.
        let mut x0 = SVector::<f64, 12>::zeros();
        x0[0] = 3e-3;
        x0[7] = 5f64.to_radians();
        let mut st = act.on_steady_state(0.0, &x0);
        let o = flapping_integrator();
        let sched = Schedule::of(&act)?;
        let mut tmax = 0.0f64;
        for k in 0..300 {
            let (t0, t1) = (k as f64 * m.period(), (k + 1) as f64 * m.period());
            st = flow(&act, &sched, t0, &st, t1, &o)?;
            let x = SVector::<f64, 12>::from_fn(|i, _| st[i]);
            for q in act.torques(t1, &x) {
                tmax = tmax.max(q.abs());
            }
        }
        let orbit = find_periodic_orbit(&act, &st, &flapping_shooting())?;
        let tag = format!("bandwidth {:.0} rad/s", d.bandwidth());
        let mean = orbit.mean();
        e = e
            .figure(
                format!("control/actuator rate ratio ({tag})"),
                d.bandwidth() / actuator_rate,
            )
            .figure(
                format!("max |μ| with actuators ({tag})"),
                orbit.spectral_radius(),
            )
            .figure(
                format!("max |μ| actuator-free ({tag})"),
                free.spectral_radius(),
            )
            .figure(
                format!("mean |p| with actuators, m ({tag})"),
                Vector3::new(mean[0], mean[1], mean[2]).norm(),
            )
            .figure(
                format!("mean pitch with actuators, deg ({tag})"),
                mean[7].to_degrees(),
            )
            .figure(
                format!("mean pitch actuator-free, deg ({tag})"),
                free.mean()[7].to_degrees(),
            )
            .figure(format!("peak actuator torque, N·m ({tag})"), tmax);
        results.push((
            orbit.spectral_radius(),
            free.spectral_radius(),
            tmax,
            d.bandwidth() / actuator_rate,
        ));
    }
    let (slow, fast) = (results[0], results[1]);
    Ok(e.require(
        "separated (bandwidth ≤ actuator rate/3): stable with actuators, torque ≤ 10 µN·m",
        "Lemma 4.4.1; §3.3.3 torque limit",
        slow.3 <= 1.0 / 3.0 && slow.0 < 1.0 && slow.2 <= thorax.torque_limit,
    )
    .require(
        "not separated (ratio ≈ 1): unstable with actuators, stable without",
        "Lemma 4.4.1 needs the separation; §5.3",
        fast.3 >= 0.5 && fast.0 > 1.0 && fast.1 < 1.0,
    ))
}

/// Steering on the spot: turn to a 45° heading from hover, flown on the exact model.
pub fn yaw_on_the_spot() -> Result<Evidence, Error> {
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let d = design_hover(&m, &fit.w, &HoverWeights::default())?;
    let target = 45f64.to_radians();
    let lp = HoverLoop {
        heading: target,
        ..HoverLoop::new(m, d.k)
    };
    let o = flapping_integrator();
    let sched = Schedule::of(&lp)?;
    let mut x = SVector::<f64, 12>::zeros();
    let mut vmax = 0.0f64;
    let mut t90 = f64::NAN;
    for i in 0..(8 * 300) {
        let (t0, t1) = (
            i as f64 * m.period() / 8.0,
            (i + 1) as f64 * m.period() / 8.0,
        );
        x = flow(&lp, &sched, t0, &x, t1, &o)?;
        vmax = vmax.max(lp.unclipped_command(&x).amax());
        if t90.is_nan() && x[8] >= 0.9 * target {
            t90 = t1;
        }
    }
    let orbit = find_periodic_orbit(&lp, &x, &flapping_shooting())?;
    let mean = orbit.mean();
    Ok(Evidence::new(
        "sec-5.2/yaw-on-the-spot",
        "steering on the spot: the hover gain, with errors taken in the target-heading frame, turns the exact insect to a 45° heading and holds it on a stable periodic orbit near the start point",
    )
    .figure("mean heading on the final orbit, deg", mean[8].to_degrees())
    .figure("time to 90 % of the turn, s", t90)
    .figure("mean position offset on the orbit, m", Vector3::new(mean[0], mean[1], mean[2]).norm())
    .figure("max |μ|", orbit.spectral_radius())
    .figure("max ‖v‖∞ during the turn", vmax)
    .require("heading within 1° of 45°", "the yaw mode of (5.21) is stabilized", (mean[8] - target).abs().to_degrees() < 1.0)
    .require("|μ| < 1", "Theorem 4.3.1", orbit.spectral_radius() < 1.0)
    .require("‖v‖∞ ≤ 1 during the turn", "§5.2", vmax <= 1.0)
    .require("position held within 1 mm", "hover about the start point", Vector3::new(mean[0], mean[1], mean[2]).norm() < 1e-3))
}

/// Why the actuated loop's orbit sits centimetres off hover: the within-wingbeat ripple
/// of `v = −K x` (the state ripples at the wingbeat) is what the actuators filter. With
/// `v` held over each wingbeat (computed at its start), the ripple is gone from the
/// command and the actuated and actuator-free loops should sit at the same place.
pub fn thorax_held_v() -> Result<Evidence, Error> {
    use crate::mfi::actuator::{ActuatedHeld, ActuatedHover, Thorax};
    use crate::mfi::body::FlappingBody;
    use crate::numerics::integrate::sample;
    use crate::numerics::newton::fixed_point;
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let d = design_hover(&m, &fit.w, &HoverWeights::default())?;
    let hover = HoverLoop::new(m, d.k);
    let thorax = Thorax::blowfly();
    let o = flapping_integrator();
    let t = m.period();
    let free = |x: &SVector<f64, 12>| FlappingBody {
        morphology: m,
        v: hover.command(x),
    };
    let act = |s: &SVector<f64, 20>| ActuatedHeld {
        morphology: m,
        thorax,
        v: hover.command(&SVector::<f64, 12>::from_fn(|i, _| s[i])),
    };
    let free_map = |x: &SVector<f64, 12>| hover.held_wingbeat(x, &o);
    let act_map = |s: &SVector<f64, 20>| -> Result<SVector<f64, 20>, Error> {
        let b = act(s);
        Ok(flow(&b, &Schedule::of(&b)?, 0.0, s, t, &o)?)
    };
    let mut x0 = SVector::<f64, 12>::zeros();
    x0[0] = 3e-3;
    x0[7] = 5f64.to_radians();
    let continuous = ActuatedHover { hover, thorax };
    let (mut x, mut st) = (x0, continuous.on_steady_state(0.0, &x0));
    for _ in 0..300 {
        x = free_map(&x)?;
        st = act_map(&st)?;
    }
    const TOL: f64 = 1e-7;
    let (xf, jf, _) = fixed_point(free_map, &x, TOL)?;
    let (sf, ja, _) = fixed_point(act_map, &st, TOL)?;
    let times: Vec<f64> = (0..=64).map(|k| k as f64 / 64.0 * t).collect();
    let mean_p = |xs: &[Vec<f64>]| {
        let n = xs.len() - 1;
        Vector3::from_fn(|i, _| xs[..n].iter().map(|x| x[i]).sum::<f64>() / n as f64).norm()
    };
    let fb = free(&xf);
    let pf: Vec<Vec<f64>> = sample(&fb, &Schedule::of(&fb)?, 0.0, &xf, &times, &o)?
        .iter()
        .map(|x| x.iter().copied().collect())
        .collect();
    let ab = act(&sf);
    let pa: Vec<Vec<f64>> = sample(&ab, &Schedule::of(&ab)?, 0.0, &sf, &times, &o)?
        .iter()
        .map(|x| x.iter().copied().collect())
        .collect();
    let (held_free, held_act) = (mean_p(&pf), mean_p(&pa));
    let rho = |j: &dyn Fn() -> Vec<nalgebra::Complex<f64>>| {
        j().iter().map(|l| l.norm()).fold(0.0, f64::max)
    };
    let rf = rho(&|| crate::numerics::periodic_orbit::eigenvalues(&jf));
    let ra = rho(&|| crate::numerics::periodic_orbit::eigenvalues(&ja));
    let held_bound = TOL * ((1.0 + xf.amax()) / (1.0 - rf) + (1.0 + sf.amax()) / (1.0 - ra));
    // The continuous-v loops (as in lemma-4.4.1/thorax-hover).
    let cont_free_orbit = find_periodic_orbit(&hover, &SVector::zeros(), &flapping_shooting())?;
    let cont_free = cont_free_orbit.mean();
    let cont_act = find_periodic_orbit(
        &continuous,
        &continuous.on_steady_state(0.0, &SVector::zeros()),
        &flapping_shooting(),
    )?
    .mean();
    let norm3 = |v: &[f64]| Vector3::new(v[0], v[1], v[2]).norm();
    let (cf, ca) = (norm3(cont_free.as_slice()), norm3(cont_act.as_slice()));
    Ok(Evidence::new(
        "lemma-4.4.1/thorax-held-v",
        "the actuated hover orbit's offset comes from the within-wingbeat ripple of v = −Kx, which the actuators filter: with v held over each wingbeat the actuated and actuator-free orbits sit at the same place",
    )
    .figure("continuous v: mean |p| actuator-free, m", cf)
    .figure("continuous v: mean |p| with actuators, m", ca)
    .figure("held v: mean |p| actuator-free, m", held_free)
    .figure("held v: mean |p| with actuators, m", held_act)
    .figure("held v: max |μ| actuator-free (wingbeat map)", rf)
    .figure("held v: max |μ| with actuators (wingbeat map)", ra)
    .figure("continuous v: max |μ| actuator-free", cont_free_orbit.spectral_radius())
    .require("held v: both orbits stable", "multipliers of the wingbeat map inside the unit circle", rf < 1.0 && ra < 1.0)
    .require(
        "the two readings of v agree in stability: |μ| within 0.01",
        "DESIGN: the readings differ in the orbit's offset, not its stability; 0.01 is a quarter of σT = 0.044 (σ the decay rate), the scale of an O(T) change in |μ| = e^{−σT}",
        (rf - cont_free_orbit.spectral_radius()).abs() <= 0.01,
    )
    .figure("held v: bound on the offsets' difference, m", held_bound)
    .require(
        "held v: the offsets agree within the fixed points' error bound",
        "on the held orbit the actuators sit on the steady state of the same v, so the orbits coincide; each fixed point is within tol(1 + ‖s‖∞)/(1 − ρ) of the true one (contraction)",
        (held_act - held_free).abs() <= held_bound,
    )
    .require(
        "continuous v separates them by > 1 cm",
        "the effect explained (2.6 cm measured, 1 cm a third of it): fails if the ripple mechanism goes away",
        (ca - cf).abs() > 1e-2,
    )
    .reading("v computed from the body state at the start of each wingbeat and held; actuators start on the steady state; fixed points of the wingbeat map by Newton (tol 1e-7 = 10 × rtol)"))
}

/// The banked turn (§5.2): trim, LQR about it in the heading frame, the exact loop.
pub fn banked_turn() -> Result<Evidence, Error> {
    use crate::mfi::control::design_cruise;
    use crate::mfi::turn::{TurnLoop, turn_linearization, turn_residual, turn_trim};
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let (speed, rate) = (0.5, 2.0);
    let trim = turn_trim(&m, &fit.w0, &fit.w, speed, rate)?;
    // The trim balances the averaged model in the heading frame, but for the map's
    // lateral force f_y(v_trim) (not controllable): |dz/dt(z*)| ≤ |f_y|/m + round-off.
    let residual = turn_residual(&m, &fit.w0, &fit.w, &trim).amax();
    let fy = (fit.w0 + fit.w * trim.v)[1].abs() / m.mass;
    let (a, b) = turn_linearization(&m, &fit.w0, &fit.w, &trim);
    let (k, lqr) = design_cruise(&a, &b, &HoverWeights::default())?;
    let lp = TurnLoop {
        morphology: m,
        trim,
        k,
    };
    // Enter the turn from straight, level flight at the same speed.
    let mut z0 = SVector::<f64, 9>::zeros();
    z0[0] = speed;
    let (z, peak) = lp.settle(&z0, 300, &flapping_integrator())?;
    let orbit = find_periodic_orbit(&lp, &z, &flapping_shooting())?;
    let mean = orbit.mean();
    let mean_speed = mean[0].hypot(mean[1]);
    // On a periodic orbit of the heading frame ψ̃ is periodic: the mean yaw rate is Ω exactly,
    // and the path is a circle of radius (mean horizontal speed)/Ω.
    let radius = mean_speed / rate;
    Ok(Evidence::new(
        "sec-5.2/banked-turn",
        "steering by banking while translating: the LQR designed about a coordinated-turn trim of the averaged model (heading frame) flies the exact insect, entering from straight flight, onto a stable periodic orbit that turns at the commanded rate on a circle",
    )
    .figure("commanded speed, m/s", speed)
    .figure("commanded turn rate, rad/s", rate)
    .figure("trim bank angle, deg", trim.bank.to_degrees())
    .figure("trim pitch, deg", trim.pitch.to_degrees())
    .figure("trim |F|/mg", trim.thrust / m.f0())
    .figure("‖v_trim‖∞", trim.v.amax())
    .figure("max |dz/dt|, trim (averaged)", residual)
    .figure("|f_y(v_trim)|/m, m/s²", fy)
    .require("the trim balances up to the lateral force: max |dz/dt| ≤ |f_y|/m + 1e-9", "derived trim (module docs of mfi::turn); f_y is not controllable (5.18)", residual <= fy + 1e-9)
    .figure("closed-loop bandwidth (averaged), rad/s", lqr.closed_loop.iter().map(|l| l.norm()).fold(0.0, f64::max))
    .figure("max |μ|", orbit.spectral_radius())
    .figure("mean bank on the orbit, deg", mean[3].to_degrees())
    .figure("mean heading lag ψ̃, deg", mean[5].to_degrees())
    .figure("mean horizontal speed, m/s", mean_speed)
    .figure("turn radius flown, m", radius)
    .figure("turn radius commanded, m", trim.radius())
    .figure("mean vertical speed, m/s", mean[2])
    .figure("peak unclipped ‖v‖∞", peak)
    .require("|μ| < 1", "Theorem 4.3.1 about the turn trim (T-periodic in the heading frame)", orbit.spectral_radius() < 1.0)
    .require(
        "banks into the turn: mean bank within 50 % of the trim's, same sign",
        "the trim's bank carries the centripetal force; tolerance measured, like eq-5.26/cruise",
        mean[3] * trim.bank > 0.0 && (mean[3] - trim.bank).abs() <= 0.5 * trim.bank.abs(),
    )
    .require(
        "radius within 50 % of V/Ω, altitude held (|v_z| < 0.05 m/s), heading lag < 10°",
        "the design model lacks the body-velocity term (3.10), as in cruise (≈ 20 % slow); tolerance measured",
        (radius - trim.radius()).abs() <= 0.5 * trim.radius() && mean[2].abs() < 0.05 && mean[5].abs() < 10f64.to_radians(),
    )
    .reading("errors in the frame turning at Ω (yaw symmetry makes the loop T-periodic there); v clipped to the unit box; Bryson weights of the cruise design"))
}

/// Cruise (5.24)–(5.26): trim, linearization against the printed blocks, the exact loop.
pub fn cruise() -> Result<Vec<Evidence>, Error> {
    use crate::mfi::control::{CruiseLoop, cruise_linearization, cruise_trim, design_cruise};
    use nalgebra::Matrix3;
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let mut out = Vec::new();
    let trim = cruise_trim(&m, &fit.w0, &fit.w, 1.0, 0.0)?;
    // Balance: R(Θ₀)(0, 0, f₀) = c v* + mg ẑ.
    let r = crate::mfi::body::rotation(&Vector3::new(0.0, trim.pitch, 0.0));
    let balance = (r * Vector3::new(0.0, 0.0, trim.thrust)
        - (trim.velocity * m.body_damping + Vector3::new(0.0, 0.0, m.f0())))
    .amax()
        / m.f0();
    let infeasible = cruise_trim(&m, &fit.w0, &fit.w, 5.0, 0.0).is_err();
    out.push(
        Evidence::new("eq-5.24/cruise-trim", "θ₀ = atan(cv_x/(cv_z + mg)) and f₀ = √((cv_z + mg)² + (cv_x)²) balance damping and weight; a trim outside the unit box is refused")
            .figure("θ₀ at 1 m/s, deg", trim.pitch.to_degrees())
            .figure("f₀/mg at 1 m/s", trim.thrust / m.f0())
            .figure("‖v_trim‖∞ at 1 m/s", trim.v.amax())
            .figure_with_floor("|R(Θ₀)f₀ẑ − (cv* + mgẑ)|/mg", balance, 1e-14)
            .require("balance to 1e-14 mg", "round-off", balance <= 1e-14)
            .require("5 m/s is a typed error (infeasible trim)", "issue #4: bad input gets a typed error", infeasible),
    );
    let (a, b) = cruise_linearization(&m, &fit.w0, &fit.w, &trim);
    let (sn, cs) = trim.pitch.sin_cos();
    let f = trim.thrust / m.mass;
    let n1 = Matrix3::new(0.0, f * cs, 0.0, -f, 0.0, f * sn, 0.0, -f * sn, 0.0);
    let a_vt = a.fixed_view::<3, 3>(0, 3).into_owned();
    let inertia = Matrix3::from_diagonal(&Vector3::from(m.inertia));
    let n2 = Matrix3::new(1.0, 0.0, -sn, 0.0, 1.0, 0.0, 0.0, 0.0, cs);
    let w_tau = fit.w.fixed_view::<3, 6>(3, 0).into_owned();
    let b_th = b.fixed_view::<3, 6>(6, 0).into_owned();
    let inv = |x: Matrix3<f64>| x.try_inverse().unwrap_or_else(|| Matrix3::repeat(f64::NAN));
    let dev_in = (b_th - inv(inertia * n2) * w_tau).amax() / b_th.amax();
    let dev_ni = (b_th - inv(n2 * inertia) * w_tau).amax() / b_th.amax();
    // The lateral row of the map gives a small f_y at trim, which (5.24)'s N₁ leaves out.
    let fy = (fit.w0 + fit.w * trim.v)[1] / m.mass;
    let dev_n1 = (a_vt - n1).amax();
    out.push(
        Evidence::new(
            "eq-5.24/linearization",
            "the linearized cruise model (central differences of the averaged model) has the printed N₁ and Θ̈-block (I N₂)⁻¹W_τ, not the printed (N₂ I)⁻¹W_τ",
        )
        .figure("max |A_vΘ − N₁|, 1/s²", dev_n1)
        .figure("|f_y|/m (trim; the lateral row), m/s²", fy.abs())
        .figure_with_floor("max |B_Θ̈ − (I N₂)⁻¹W_τ| (relative)", dev_in, 1e-6)
        .figure("max |B_Θ̈ − (N₂ I)⁻¹W_τ| (relative)", dev_ni)
        .require("N₁ holds up to the lateral force: |A_vΘ − N₁| ≤ 2|f_y|/m + 1e-6", "N₁ assumes f = f₀ẑ exactly", dev_n1 <= 2.0 * fy.abs() + 1e-6)
        .require("(I N₂)⁻¹W_τ to 1e-6", "central differences, h = 1e-7", dev_in <= 1e-6)
        .require("(N₂ I)⁻¹W_τ as printed misses by > 1 %", "an erratum must be seen (I_x ≠ I_z)", dev_ni > 1e-2)
        .erratum("E11"),
    );
    let mut e = Evidence::new(
        "eq-5.26/cruise",
        "under u = g₀(t) + G(t)(v_trim − K_c x) the exact insect, started at hover, converges to a periodic orbit flying straight at constant mean velocity (1 m/s forward; 1 m/s with a 0.3 m/s climb)",
    )
    .reading("v clipped to the unit box; the map is fitted at hover, without the body-velocity term (3.10) the exact model has");
    let mut ok = true;
    for (vx, vz) in [(1.0, 0.0), (1.0, 0.3)] {
        let trim = cruise_trim(&m, &fit.w0, &fit.w, vx, vz)?;
        let (a, b) = cruise_linearization(&m, &fit.w0, &fit.w, &trim);
        let (k, _) = design_cruise(&a, &b, &HoverWeights::default())?;
        let lp = CruiseLoop {
            morphology: m,
            trim: crate::mfi::turn::TurnTrim::from_cruise(&trim),
            k,
        };
        let (z, peak) = lp.settle(&SVector::zeros(), 300, &flapping_integrator())?;
        let orbit = find_periodic_orbit(&lp, &z, &flapping_shooting())?;
        let mean = orbit.mean();
        let tag = format!("v*=({vx}, {vz})");
        e = e
            .figure(format!("mean v_x ({tag}), m/s"), mean[0])
            .figure(format!("mean v_y ({tag}), m/s"), mean[1])
            .figure(format!("mean v_z ({tag}), m/s"), mean[2])
            .figure(format!("mean pitch ({tag}), deg"), mean[4].to_degrees())
            .figure(format!("trim pitch ({tag}), deg"), trim.pitch.to_degrees())
            .figure(format!("max |μ| ({tag})"), orbit.spectral_radius())
            .figure(format!("peak unclipped ‖v‖∞ ({tag})"), peak);
        ok &= orbit.spectral_radius() < 1.0
            && mean[0] > 0.5 * vx
            && mean[1].abs() < 0.05 * vx
            && (mean[2] - vz).abs() < 0.1;
    }
    out.push(e.require(
        "|μ| < 1; mean forward speed > v*/2, lateral < 5 % of v*, climb within 0.1 m/s",
        "Theorem 4.3.1 about a trim; the speed shortfall (≈ 20 %) is the design model's missing (3.10), reported not hidden",
        ok,
    ));
    Ok(out)
}

pub fn checks() -> Result<Vec<Evidence>, Error> {
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let (a, b) = hover_linearization(&m, &fit.w);
    let rank = controllability_rank(&a, &b);
    let mut out = vec![
        Evidence::new(
            "eq-5.21/controllability",
            "the linearized averaged hover model (5.21) is controllable (rank 12) though unstable",
        )
        .figure("rank of [B, AB, …, A¹¹B]", rank as f64)
        .require("rank = 12", "§5.2: 'unstable but controllable'", rank == 12),
    ];
    let weights = HoverWeights::default();
    let design = design_hover(&m, &fit.w, &weights)?;
    let wingbeat = 2.0 * std::f64::consts::PI * m.wingbeat_frequency;
    let lp = HoverLoop::new(m, design.k);
    let o = flapping_integrator();
    let sched = Schedule::of(&lp)?;
    let period = m.period();
    let (mut vmax, mut final_err) = (0.0f64, 0.0f64);
    let mut finals = Vec::new();
    let avg = AveragedHover {
        morphology: m,
        k: design.k,
    };
    let mut dist = 0.0f64;
    for x0 in test_starts() {
        let mut x = x0;
        let mut xa = x0;
        let steps = 8 * 300; // 2 s, 300 wingbeats, sampled 8 times per wingbeat
        for k in 0..steps {
            let (t0, t1) = (k as f64 * period / 8.0, (k + 1) as f64 * period / 8.0);
            x = flow(&lp, &sched, t0, &x, t1, &o)?;
            vmax = vmax.max(lp.unclipped_command(&x).amax());
            if k < 8 * 60 {
                // Exact vs averaged over the first 0.4 s, where the transient lives.
                xa = flow(&avg, &Schedule::none(), t0, &xa, t1, &o)?;
                let pos = |s: &SVector<f64, 12>| Vector3::new(s[0], s[1], s[2]);
                dist = dist.max((pos(&x) - pos(&xa)).norm());
            }
        }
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
        .require("residual ≤ 1e-12", "sign function + Newton–Kleinman (tests/lqr.rs)", design.lqr.relative_residual <= 1e-12)
        .require("wingbeat ≥ 10 × bandwidth", "§4.5 rule of thumb 3–5×, with margin", wingbeat >= 10.0 * design.bandwidth())
        .require("‖v‖∞ ≤ 1 throughout", "§5.2: v limited to the unit box", vmax <= 1.0)
        .reading("Bryson weights: 1 cm, 0.1 m/s, 20°, 10 rad/s, |v| ≤ 0.5; v = −K_h x updated continuously"),
    );
    // The periodic orbit near hover.
    let sh = flapping_shooting();
    let orbit = find_periodic_orbit(&lp, &finals[0], &sh)?;
    let mean = orbit.mean();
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
    .figure("pitch ripple (peak-to-peak), deg", orbit.ripple(7).to_degrees())
    .figure("roll ripple, deg", orbit.ripple(6).to_degrees())
    .figure("z ripple, m", orbit.ripple(2))
    .figure("mean position offset |p̄|, m", Vector3::new(mean[0], mean[1], mean[2]).norm())
    .figure("mean pitch offset, deg", mean[7].to_degrees())
    .figure_with_floor("max distance between orbits from the three starts", spread, 1e-6)
    .figure("max |p| after 2 s over the starts, m", final_err)
    .figure("max |p − p̄_averaged| over the first 0.4 s, m", dist);
    e = e
        .require(
            "every Floquet multiplier |μ| < 1",
            "Theorem 4.3.1",
            orbit.spectral_radius() < 1.0,
        )
        .require(
            "pitch ripple < 1°",
            "§5.2, Figure 5.5",
            orbit.ripple(7).to_degrees() < 1.0,
        )
        .require(
            "one orbit from all starts (to 2·tol·(1 + ‖x‖∞)/(1 − ρ))",
            "uniqueness: a fixed point with residual r of a map contracting by ρ is within r/(1 − ρ) of the true one; shooting tol 1e-7",
            spread <= 2.0 * sh.tol * (1.0 + orbit.x0.amax()) / (1.0 - orbit.spectral_radius()),
        )
        .require(
            "orbit within 1 mm and 1° of hover on average",
            "O(T) offset of Theorem 4.3.1",
            Vector3::new(mean[0], mean[1], mean[2]).norm() < 1e-3
                && mean[7].to_degrees().abs() < 1.0,
        );
    out.push(e);
    out.push(hover_order_in_period()?);
    out.push(yaw_on_the_spot()?);
    out.push(breaking_point()?);
    out.push(thorax_hover()?);
    out.push(thorax_held_v()?);
    out.extend(cruise()?);
    out.push(banked_turn()?);
    Ok(out)
}
