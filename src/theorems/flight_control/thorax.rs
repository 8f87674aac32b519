//! Lemma 4.4.1 on the full model: hover through the thorax actuators (5.27)–(5.31),
//! with the control bandwidth separated from the actuators' or not, and why the
//! actuated orbit sits off hover (the within-wingbeat ripple of `v`).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::scenario::{HoverScenario, faster_weights};
use crate::numerics::compare::sup_along;
use crate::numerics::integrate::{Schedule, flow, sample};
use crate::numerics::newton::map_spectral_radius;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use crate::theorems::flight_control::hover::RHO_ERROR;
use nalgebra::{SVector, Vector3};

/// How the held-v multipliers' error is estimated.
const FD_MULTIPLIER_SOURCE: &str = "central differences of the wingbeat map integrated at rtol 1e-12: the spread of |μ| over steps 1e-6, 1e-5, 1e-4 (relative)";

/// Lemma 4.4.1 on the full model: hover through the thorax actuators (5.27)–(5.31).
pub fn thorax_hover() -> Result<Evidence, Error> {
    use crate::mfi::actuator::{ActuatedHover, Thorax};
    let s = HoverScenario::blowfly()?;
    let m = s.morphology;
    let thorax = Thorax::blowfly();
    let actuator_rate = thorax.omega0 / (2.0 * thorax.q);
    let mut e = Evidence::new(
        "lemma-4.4.1/thorax-hover",
        "with the thorax actuators in the loop (feedforward (5.31)), hover stays stable when the control bandwidth is a few times below the actuators' (decay rate ω₀/2Q), and loses stability when the two are comparable, while the actuator-free loop is still stable",
    )
    .figure("actuator decay rate ω₀/2Q, 1/s", actuator_rate)
    .reading("J = 4e-12 kg·m² per angle (assumed); the actuators start on their steady state; v clipped to the unit box");
    let mut results = Vec::new();
    for scale in [1.0, 4.0] {
        let sc = s.with_weights(faster_weights(scale))?;
        let d = &sc.design;
        let hover = sc.hover_loop();
        let act = ActuatedHover { hover, thorax };
        let free = find_periodic_orbit(&hover, &SVector::zeros(), &flapping_shooting())?;
        // Settle for 2 s from a perturbed start, then shoot.
        let mut x0 = SVector::<f64, 12>::zeros();
        x0[0] = 3e-3;
        x0[7] = 5f64.to_radians();
        let mut st = act.on_steady_state(0.0, &x0);
        let o = flapping_integrator();
        let sched = Schedule::of(&act)?;
        // The largest torque magnitude at (t, state), the feedforward (5.31) of all angles.
        let peak_torque = |t: f64, s: &SVector<f64, 20>| {
            let x = SVector::<f64, 12>::from_fn(|i, _| s[i]);
            act.torques(t, &x)
                .iter()
                .fold(0.0f64, |a, q| a.max(q.abs()))
        };
        // |d/dt max_i |τ_i|| ≤ max_i |dτ_i/dt| along the flow, by a forward difference over
        // δ = T/10⁴ (the torque is smooth between samples, its scale set by the wingbeat).
        let delta = m.period() * 1e-4;
        let torque_rate = |t: f64, s: &SVector<f64, 20>| {
            use crate::model::VectorField;
            let x = SVector::<f64, 12>::from_fn(|i, _| s[i]);
            let s2 = s + act.eval(t, s) * delta;
            let x2 = SVector::<f64, 12>::from_fn(|i, _| s2[i]);
            let (a, b) = (act.torques(t + delta, &x2), act.torques(t, &x));
            a.iter()
                .zip(&b)
                .map(|(p, q)| (p - q).abs())
                .fold(0.0f64, f64::max)
                / delta
        };
        // 2 s (300 wingbeats) sampled 8 times a wingbeat, the start included.
        let ts: Vec<f64> = (0..=300 * 8).map(|k| k as f64 * m.period() / 8.0).collect();
        let mut ss = vec![st];
        ss.extend(sample(&act, &sched, 0.0, &st, &ts[1..], &o)?);
        st = ss[ss.len() - 1];
        let transient = sup_along(&act, &sched, &ts, &ss, peak_torque, torque_rate, &o)?;
        let orbit = find_periodic_orbit(&act, &st, &flapping_shooting())?;
        let on_orbit = sup_along(
            &act,
            &sched,
            &orbit.times,
            &orbit.samples,
            peak_torque,
            torque_rate,
            &o,
        )?;
        let b = if on_orbit.upper >= transient.upper {
            on_orbit
        } else {
            transient
        };
        let (tmax, tmax_err) = (b.upper, b.upper - b.lower);
        let rho = spectral_radius_with_error(&act, &orbit, &flapping_shooting(), 100.0)?;
        let rho_free = spectral_radius_with_error(&hover, &free, &flapping_shooting(), 100.0)?;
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
            .figure(
                format!("peak actuator torque (the sup's upper end), N·m ({tag})"),
                tmax,
            )
            .diagnostic(
                format!("error of max |μ| with actuators ({tag})"),
                rho.error,
            );
        results.push((
            rho,
            rho_free,
            (tmax, tmax_err),
            d.bandwidth() / actuator_rate,
        ));
    }
    let (slow, fast) = (results[0], results[1]);
    Ok(e
        .at_most(
            "separated: bandwidth ≤ actuator rate/3",
            "the design's precondition: §4.5/§5.4.2's 'a few times' read as 3",
            slow.3,
            1.0 / 3.0,
        )
        .demonstration()
        .below(
            "separated: stable with actuators (|μ| < 1)",
            "Lemma 4.4.1",
            slow.0.value,
            1.0,
        )
        .error(slow.0.error, RHO_ERROR)
        .at_most(
            "separated: peak actuator torque ≤ 10 µN·m (the sup's upper end)",
            "§3.3.3 torque limit",
            slow.2.0,
            thorax.torque_limit,
        )
        .error(slow.2.1, "the sup's interval (compare::sup_along over the transient, 8 samples a wingbeat, and the orbit, 256): upper end minus the refined maximum")
        .at_least(
            "not separated: ratio ≥ 0.5",
            "the design's precondition (ratio ≈ 1)",
            fast.3,
            0.5,
        )
        .demonstration()
        .above(
            "not separated: unstable with actuators (|μ| > 1)",
            "Lemma 4.4.1 needs the separation; §5.3: 'likely to fail' (a remark, not a theorem)",
            fast.0.value,
            1.0,
        )
        .error(fast.0.error, RHO_ERROR)
        .below(
            "not separated: stable without actuators (|μ| < 1)",
            "Theorem 4.3.1",
            fast.1.value,
            1.0,
        )
        .error(fast.1.error, RHO_ERROR))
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
    let s = HoverScenario::blowfly()?;
    let (m, fit, d) = (s.morphology, &s.fit, &s.design);
    let _ = (fit, d);
    let hover = s.hover_loop();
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
    let rho = |ev: Vec<nalgebra::Complex<f64>>| ev.iter().map(|l| l.norm()).fold(0.0, f64::max);
    // For the bound below: Newton's own Jacobians (at rtol 1e-8).
    let rf = rho(crate::numerics::linalg::eigenvalues(&jf)?);
    let ra = rho(crate::numerics::linalg::eigenvalues(&ja)?);
    // The multipliers themselves: the maps integrated at rtol 1e-12, a step study.
    let tight = crate::numerics::integrate::IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..o
    };
    let steps = [1e-5, 1e-6, 1e-4];
    let (rf_t, rf_err) = map_spectral_radius(
        |x: &SVector<f64, 12>| hover.held_wingbeat(x, &tight),
        &xf,
        &steps,
    )?;
    let (ra_t, ra_err) = map_spectral_radius(
        |s: &SVector<f64, 20>| -> Result<SVector<f64, 20>, Error> {
            let b = act(s);
            Ok(flow(&b, &Schedule::of(&b)?, 0.0, s, t, &tight)?)
        },
        &sf,
        &steps,
    )?;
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
    .figure("held v: max |μ| actuator-free (wingbeat map)", rf_t)
    .figure("held v: max |μ| with actuators (wingbeat map)", ra_t)
    .diagnostic("held v: error of max |μ| actuator-free (step spread)", rf_err)
    .diagnostic("held v: error of max |μ| with actuators (step spread)", ra_err)
    .figure("continuous v: max |μ| actuator-free", cont_free_orbit.spectral_radius())
    .below("held v: the actuator-free orbit is stable", "multipliers of the wingbeat map inside the unit circle", rf_t, 1.0)
    .error(rf_err, FD_MULTIPLIER_SOURCE)
    .below("held v: the actuated orbit is stable", "multipliers of the wingbeat map inside the unit circle", ra_t, 1.0)
    .error(ra_err, FD_MULTIPLIER_SOURCE)
    .within(
        "the two readings of v agree in stability: |μ| within 0.01",
        "DESIGN: the readings differ in the orbit's offset, not its stability; 0.01 is a quarter of σT = 0.044 (σ the decay rate), a chosen scale", rf_t, cont_free_orbit.spectral_radius(), 0.01)
    .regression()
    .figure("held v: bound on the offsets' difference, m", held_bound)
    .within(
        "held v: the offsets agree within the fixed points' error bound",
        "on the held orbit the actuators sit on the steady state of the same v, so the orbits coincide by construction; each fixed point is within tol(1 + ‖s‖∞)/(1 − ρ) of the true one (contraction)", held_act, held_free, held_bound)
    .demonstration()
    .above(
        "continuous v separates them by > 1 cm",
        "the effect explained (2.6 cm measured, 1 cm a third of it): fails if the ripple mechanism goes away",
        (ca - cf).abs(),
        1e-2,
    )
    .regression()
    .reading("v computed from the body state at the start of each wingbeat and held; actuators start on the steady state; fixed points of the wingbeat map by Newton (tol 1e-7 = 10 × rtol)"))
}
