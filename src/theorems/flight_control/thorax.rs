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

/// The mean-wrench defect `w̄_act − w̄_cmd` (body frame) of [`WrenchDefect`] over one
/// wingbeat, after `settle` wingbeats from `start` at `t0`.
fn mean_defect(
    d: &crate::mfi::actuator::WrenchDefect,
    t0: f64,
    start: &SVector<f64, 26>,
    settle: usize,
) -> Result<SVector<f64, 6>, Error> {
    let o = flapping_integrator();
    let sched = Schedule::of(d)?;
    let t = d.loop_.hover.morphology.period();
    let a = flow(d, &sched, t0, start, t0 + settle as f64 * t, &o)?;
    let b = flow(
        d,
        &sched,
        t0 + settle as f64 * t,
        &a,
        t0 + (settle + 1) as f64 * t,
        &o,
    )?;
    Ok(SVector::<f64, 6>::from_fn(|i, _| {
        (b[20 + i] - a[20 + i]) / t
    }))
}

/// Central-difference Jacobian of the averaged hover loop (5.19)–(5.20) with the exact
/// mean wrench (5.7) at hover, and `∂ẋ/∂w̄` there (the averaged body's response to an
/// added constant body wrench).
fn averaged_jacobians(
    s: &HoverScenario,
) -> Result<
    (
        nalgebra::SMatrix<f64, 12, 12>,
        nalgebra::SMatrix<f64, 12, 6>,
    ),
    Error,
> {
    use crate::mfi::body::AveragedBody;
    use crate::mfi::control::AveragedHoverLoop;
    use crate::model::VectorField;
    let m = s.morphology;
    let avg = AveragedHoverLoop {
        morphology: m,
        k: s.design.k,
    };
    // Steps 1e-4 of the loop's Bryson scales.
    let jac = super::hover::hover_jacobian(&avg, &SVector::zeros(), &s.weights, 1.0)?;
    let w0 = crate::mfi::wrench::mean_wrench(&m, &SVector::zeros())?.wrench;
    let mut bw = nalgebra::SMatrix::<f64, 12, 6>::zeros();
    let at = |dw: &SVector<f64, 6>| {
        AveragedBody {
            morphology: m,
            mean_wrench: w0 + dw,
        }
        .eval(0.0, &SVector::zeros())
    };
    for j in 0..6 {
        let mut e = SVector::<f64, 6>::zeros();
        e[j] = 1e-6 * m.mass * m.gravity;
        bw.set_column(j, &((at(&e) - at(&-e)) / (2.0 * e[j])));
    }
    Ok((jac, bw))
}

/// One regime of [`thorax_offset_first_order`]: the offset measured and derived.
struct OffsetPoint {
    /// Lemma 4.4.1's ε: the closed-loop bandwidth over the actuators' decay rate ω₀/2Q.
    eps: f64,
    /// Lemma 4.4.1's T: the bandwidth over the wingbeat's 2πf (time in units of 1/bandwidth,
    /// the wingbeat as sin(t/T), Example 4.4.1's convention).
    t: f64,
    /// Mean position of the actuated orbit, m.
    measured: Vector3<f64>,
    /// Mean position of the actuator-free orbit, m.
    free: Vector3<f64>,
    /// First-order prediction: the free orbit's mean plus the averaged loop's equilibrium
    /// shift under the defect measured along the free orbit, m.
    predicted: Vector3<f64>,
    /// The same with the defect measured along the actuated orbit itself, m.
    self_consistent: Vector3<f64>,
    /// The mean vertical force the actuators add along the free orbit, N.
    defect_fz: f64,
    /// The error of the actuated orbit's mean position (m): its change when the orbit is
    /// shot at tolerances ten times tighter. And its max |μ|.
    fp_err: f64,
    mu: f64,
}

/// The equilibrium shift of the averaged hover loop (exact mean wrench (5.7), `v = −Kx`)
/// under an added constant body wrench `dw`: the root of `F(x) + B_w dw = 0` minus that of
/// `F(x) = 0`, by chord iterations on the Jacobian at hover (to 1e-12 m·, rad·).
fn averaged_shift(s: &HoverScenario, dw: &SVector<f64, 6>) -> Result<SVector<f64, 12>, Error> {
    use crate::mfi::control::AveragedHoverLoop;
    use crate::model::VectorField;
    let (jac, bw) = averaged_jacobians(s)?;
    let jinv = jac
        .try_inverse()
        .ok_or(crate::error::NumericsError::Singular {
            context: "the averaged hover Jacobian",
            rank: 11,
            need: 12,
        })?;
    let avg = AveragedHoverLoop {
        morphology: s.morphology,
        k: s.design.k,
    };
    let root = |dw: &SVector<f64, 6>| -> Result<SVector<f64, 12>, Error> {
        let mut x = SVector::<f64, 12>::zeros();
        for _ in 0..100 {
            let step = jinv * (avg.eval(0.0, &x) + bw * dw);
            x -= step;
            if !x.iter().all(|c| c.is_finite()) {
                break;
            }
            if step.amax() < 1e-12 {
                return Ok(x);
            }
        }
        Err(crate::error::NumericsError::InvalidArgument {
            name: "averaged equilibrium under a constant wrench",
            value: dw.amax(),
            reason: "chord iterations did not converge in 100 steps",
        }
        .into())
    };
    Ok(root(dw)? - root(&SVector::zeros())?)
}

/// The offset of the actuated hover orbit of scenario `s` with thorax `thorax`, measured
/// and derived to first order ([`OffsetPoint`]).
fn offset_point(
    s: &HoverScenario,
    thorax: crate::mfi::actuator::Thorax,
) -> Result<OffsetPoint, Error> {
    use crate::mfi::actuator::{ActuatedHover, WrenchDefect};
    let hover = s.hover_loop();
    let act = ActuatedHover { hover, thorax };
    let sh = flapping_shooting();
    let free = find_periodic_orbit(&hover, &SVector::zeros(), &sh)?;
    let orbit = find_periodic_orbit(&act, &act.on_steady_state(0.0, &SVector::zeros()), &sh)?;
    // The mean's numerical error: the same orbit shot at tolerances ten times tighter.
    let tight = find_periodic_orbit(&act, &orbit.x0, &sh.tighter(10.0))?;
    // Along the actuator-free orbit: the actuators observe it from their steady state at
    // the section and settle for 30 wingbeats (decay e^{−30 T ω₀/2Q} ≤ e^{−31}).
    let observe = WrenchDefect {
        loop_: act,
        actuated_body: false,
    };
    let dw_free = mean_defect(&observe, free.t0, &observe.start(free.t0, &free.x0), 30)?;
    // Along the actuated orbit itself: already periodic, no settling.
    let fly = WrenchDefect {
        loop_: act,
        actuated_body: true,
    };
    let s0 = SVector::<f64, 26>::from_fn(|i, _| if i < 20 { orbit.x0[i] } else { 0.0 });
    let dw_act = mean_defect(&fly, orbit.t0, &s0, 0)?;
    let p = |v: &[f64]| Vector3::new(v[0], v[1], v[2]);
    let fm = p(free.mean().as_slice());
    let bw = s.design.bandwidth();
    Ok(OffsetPoint {
        eps: bw * 2.0 * thorax.q / thorax.omega0,
        t: bw / (2.0 * std::f64::consts::PI * s.morphology.wingbeat_frequency),
        measured: p(orbit.mean().as_slice()),
        free: fm,
        predicted: fm + p(averaged_shift(s, &dw_free)?.as_slice()),
        self_consistent: fm + p(averaged_shift(s, &dw_act)?.as_slice()),
        defect_fz: dw_free[2],
        fp_err: (p(orbit.mean().as_slice()) - p(tight.mean().as_slice())).norm(),
        mu: orbit.spectral_radius(),
    })
}

/// `lemma-4.4.1/thorax-offset-first-order`: Lemma 4.4.1's `‖x_T‖ ≤ k(ε + T)` on the actuated
/// hover orbit, with `k` derived. The offset to first order: the actuators' lag behind the
/// wingbeat ripple of `v = −Kx`, and the wing rates' `G(t)v̇` (which the actuator-free
/// model's `ġ = ∂g/∂t` at frozen `v` leaves out, and any actuator produces), add a mean wrench
/// `Δw̄` ([`crate::mfi::actuator::WrenchDefect`] along the actuator-free orbit); the
/// averaged loop answers a constant wrench with an equilibrium shift ([`averaged_shift`]).
/// Measured in three regimes: the design (150 Hz, ω₀ at the wingbeat), a stiffer thorax
/// (ω₀ × 2, 4, 8 at the same Q and J: ε smaller at fixed T), and a faster insect (300 and
/// 600 Hz, re-balanced, map refitted, gain redesigned, ω₀ = 2πf: ε and T halved together).
pub fn thorax_offset_first_order() -> Result<Evidence, Error> {
    use crate::mfi::actuator::Thorax;
    use crate::numerics::convergence::fit_power_law;
    let s = HoverScenario::blowfly()?;
    let thorax = Thorax::blowfly();
    // Position scale of ‖x‖: the design's Bryson position maximum (1 cm).
    let scale = s.weights.position;
    let (pts, joint) = six_regimes(&s, thorax, offset_point)?;
    let mut e = Evidence::new(
        "lemma-4.4.1/thorax-offset-first-order",
        "Lemma 4.4.1's size law ‖x_T‖ ≤ k(ε + T) on the actuated hover orbit, with k derived (not fitted): the offset is the mean wrench the actuators add (their lag behind the wingbeat ripple of v, and the wing rates' G(t)v̇), through the averaged loop; every regime's offset is within k(ε + T); it scales as ε + T when both shrink; with ε alone shrinking it tends to a T-sized limit of the other sign",
    )
    .reading("ε = bandwidth/(ω₀/2Q) and T = bandwidth/(2πf): time in units of the closed loop's 1/max|λ|, the wingbeat as sin(t/T) (Example 4.4.1's convention), the actuators' slowest decay rate as the fast rate 1/ε; ‖x_T‖ read as the orbit's mean position offset |p̄| over the design's position scale 1 cm (the Bryson maximum; the ripple about the mean is O(T) and is fig-5.5's); first order: the mean wrench defect w(u, u̇) − w(g(v, t), ∂g/∂t) along the actuator-free orbit (actuators driven by (5.31) but not flying the body), pushed through the exact averaged loop's equilibrium (chord iterations on F(x) + B_w Δw̄ = 0), added to the free orbit's mean; its second-order error estimated by the same with the defect along the actuated orbit");
    let mut worst = 0.0f64; // largest |measured − mechanism| / |actuator-free offset|
    let mut k_derived = 0.0f64;
    for (tag, q) in &pts {
        let err = (q.predicted - q.self_consistent).norm();
        worst = worst.max((q.measured - q.self_consistent).norm() / q.free.norm());
        k_derived = k_derived.max((q.predicted.norm() + err) / scale / (q.eps + q.t));
        e = e
            .figure(format!("ε ({tag})"), q.eps)
            .figure(format!("T ({tag})"), q.t)
            .figure(format!("measured mean z, m ({tag})"), q.measured[2])
            .figure(format!("measured |p̄|, m ({tag})"), q.measured.norm())
            .figure(
                format!("first order (free orbit's defect): |p̄|, m ({tag})"),
                q.predicted.norm(),
            )
            .figure(
                format!("first order: |measured − predicted|/|measured| ({tag})"),
                (q.measured - q.predicted).norm() / q.measured.norm(),
            )
            .figure(format!("second-order estimate, m ({tag})"), err)
            .figure(
                format!("mechanism (actuated orbit's defect): |measured − predicted|, m ({tag})"),
                (q.measured - q.self_consistent).norm(),
            )
            .figure(format!("actuator-free |p̄|, m ({tag})"), q.free.norm())
            .figure(
                format!("mean vertical force the actuators add (free orbit), N ({tag})"),
                q.defect_fz,
            )
            .figure(
                format!("‖x_T‖/(ε + T) ({tag})"),
                q.measured.norm() / scale / (q.eps + q.t),
            )
            .figure(format!("max |μ| with actuators ({tag})"), q.mu)
            .diagnostic(
                format!("fixed-point error of the actuated orbit ({tag})"),
                q.fp_err,
            );
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = joint
        .iter()
        .map(|&i| (pts[i].1.eps + pts[i].1.t, pts[i].1.measured.norm() / scale))
        .unzip();
    let fit = fit_power_law(&xs, &ys)?;
    let d = &pts[0].1;
    // Every regime's offset against the one derived k; the worst ratio and its error.
    let (mut ratio, mut ratio_err) = (0.0f64, 0.0f64);
    for (_, q) in &pts {
        let r = q.measured.norm() / scale / (k_derived * (q.eps + q.t));
        if r > ratio {
            ratio = r;
            ratio_err = q.fp_err / scale / (k_derived * (q.eps + q.t));
        }
    }
    Ok(e
        .figure("largest |measured − mechanism| / actuator-free |p̄|", worst)
        .figure("k derived: max over the regimes of (|first order| + estimate)/(1 cm·(ε + T))", k_derived)
        .figure("k(ε + T) at the design point, in units of 1 cm", k_derived * (d.eps + d.t))
        .figure("largest ‖x_T‖/(k(ε + T)) over the regimes", ratio)
        .figure("order of ‖x_T‖ in ε + T (150, 300, 600 Hz)", fit.order)
        .figure("its standard error", fit.order_std_error)
        .at_most(
            "every regime's offset within k(ε + T), k derived (‖x_T‖ in units of 1 cm; largest ratio)",
            "Lemma 4.4.1; k from the first-order derivation (the free orbit's defect through the averaged loop) plus its second-order estimate, the largest over the six regimes (no measured offset enters k)",
            ratio,
            1.0,
        )
        .error(ratio_err, "the measured mean's change when the orbit is shot at tolerances ten times tighter, over k(ε + T)")
        .at_most(
            "the mechanism: the mean wrench the actuators add along the orbit, through the averaged loop's equilibrium, puts the orbit's mean where it is measured, to within the actuator-free orbit's own offset, in every regime (largest ratio)",
            "Theorem 4.3.1/4.4.2: the orbit sits at the averaged equilibrium to O(T); the actuator-free orbit's offset |p̄_free| is that O(T) term measured (a scale, not a bound)",
            worst,
            1.0,
        )
        .regression()
        .within(
            "‖x_T‖ scales as (ε + T)¹ when ε and T shrink together: fitted order within 1 ± 0.1",
            "Lemma 4.4.1 (order 1 in ε + T); ±0.1 a chosen window",
            fit.order,
            1.0,
            0.1,
        )
        .error(fit.order_std_error, "the fit's standard error")
        .regression())
}

/// `‖z − h_T(v, t)‖` in Lemma 4.4.1's coordinates for the thorax (5.27): the four angles
/// `u = (φ_r, φ_l, ϕ_r, ϕ_l)` (rad) and their rates over ω₀ (rad), the largest of the eight
/// deviations from the steady state `h_T(v, t) = (g(v, t), ∂g/∂t(v, t)/ω₀)` of the
/// frozen-`v` feedforward (5.30)–(5.31). `z` is read from a state's entries 12–19.
fn z_deviation(
    m: &crate::mfi::morphology::Morphology,
    omega0: f64,
    v: &SVector<f64, 6>,
    t: f64,
    z: &[f64],
) -> f64 {
    use crate::mfi::kinematics::{split, wing_state};
    let (pr, pl) = split(v);
    let (wr, wl) = (
        wing_state(t, m.period(), &pr),
        wing_state(t, m.period(), &pl),
    );
    let h = [
        wr.stroke,
        wl.stroke,
        wr.rotation,
        wl.rotation,
        wr.stroke_rate / omega0,
        wl.stroke_rate / omega0,
        wr.rotation_rate / omega0,
        wl.rotation_rate / omega0,
    ];
    (0..8)
        .map(|i| {
            let zi = if i < 4 { z[12 + i] } else { z[12 + i] / omega0 };
            (zi - h[i]).abs()
        })
        .fold(0.0, f64::max)
}

/// L1 norms of the thorax's impulse response `k(t) = e^{−σt} sin(ω_d t)/ω_d` (one angle of
/// (5.27) per unit `ü`-forcing: `ë + (ω₀/Q)ė + ω₀²e = δ`), σ = ω₀/2Q, ω_d = ω₀√(1 − 1/4Q²),
/// for `Q > 1/2`: `(‖k‖₁, ‖k′‖₁, a bound on ‖k″‖₁)` in s², s, 1.
/// - `‖k‖₁ = coth(πσ/2ω_d)/ω₀²`: over each half period `π/ω_d` the integral of `e^{−σt}|sin ω_d t|`
///   is `ω_d(1 + a)/ω₀²` times `aⁿ`, `a = e^{−πσ/ω_d}`; summed, `(1 + a)/(1 − a) = coth(πσ/2ω_d)`.
/// - `‖k′‖₁` is `k`'s total variation: from `k(0) = 0` through its extrema at `t_n = t₀ + nπ/ω_d`,
///   `t₀ = atan(ω_d/σ)/ω_d`, where `|k(t_n)| = e^{−σt_n}/ω₀`, back to 0: `2e^{−σt₀}/(ω₀(1 − a))`.
/// - `k″ = −(ω₀/Q)k′ − ω₀²k` for `t > 0`, so `‖k″‖₁ ≤ (ω₀/Q)‖k′‖₁ + ω₀²‖k‖₁`.
fn impulse_l1(thorax: &crate::mfi::actuator::Thorax) -> (f64, f64, f64) {
    let (w0, q) = (thorax.omega0, thorax.q);
    let sigma = w0 / (2.0 * q);
    let wd = w0 * (1.0 - 1.0 / (4.0 * q * q)).sqrt();
    let a = (-std::f64::consts::PI * sigma / wd).exp();
    let k1 = 1.0 / (std::f64::consts::PI * sigma / (2.0 * wd)).tanh() / (w0 * w0);
    let t0 = (wd / sigma).atan() / wd;
    let kp1 = 2.0 * (-sigma * t0).exp() / (w0 * (1.0 - a));
    (k1, kp1, w0 / q * kp1 + w0 * w0 * k1)
}

/// The z-part's bound on an orbit of the actuated hover, entry by entry. With `v = −K x̃`
/// (inside the unit box), `h(t) = g(v(t), t)` the commanded angles and `e = u − h` the
/// actuators' tracking error, the feedforward (5.31) takes `∂g/∂t` at frozen `v`, so for
/// each angle `ë + (ω₀/Q)ė + ω₀²e = −(ẏ + w)`, `y = G(t)v̇ = ḣ − ∂g/∂t`, `w = Ġ(t)v̇ + (ω₀/Q)y`
/// (`g` is affine in `v`, (5.14)). On a periodic orbit `e` is the periodic response, and
/// integrating `k * ẏ` by parts (`k(0) = 0`, `k′(0) = 1`): `e = −(k′ * y + k * w)` and
/// `ė + y = −(k″ * y + k′ * w)`. So, with Lemma 4.4.1's `z − h_T(l(0), t) = (h_T(v, t) −
/// h_T(0, t)) + (z − h_T(v, t))`, the angle entry is at most `sup|Gv| + ‖k′‖₁ sup|y| +
/// ‖k‖₁ sup|w|` and the rate entry (over ω₀) `sup|Ġv|/ω₀ + (‖k″‖₁ sup|y| + ‖k′‖₁ sup|w|)/ω₀`.
/// The sups are upper ends between samples ([`sup_along`]). Returns the bound (the largest
/// of the eight entries, rad) and the sum of the sup intervals' widths it used (its error).
fn z_bound(
    act: &crate::mfi::actuator::ActuatedHover,
    orbit: &crate::numerics::periodic_orbit::PeriodicOrbit<20>,
) -> Result<(f64, f64), Error> {
    use crate::mfi::kinematics::{WingState, split, wing_state};
    use crate::model::VectorField;
    let m = act.hover.morphology;
    let th = act.thorax;
    let (k1, kp1, kpp1) = impulse_l1(&th);
    let (w0, c) = (th.omega0, th.omega0 / th.q);
    let period = m.period();
    let o = flapping_integrator();
    let sched = Schedule::of(act)?;
    // G(t)p and Ġ(t)p for the four angles (φ_r, φ_l, ϕ_r, ϕ_l): the kinematics of p minus
    // the nominal ones (affine in p).
    let g_of = |t: f64, p: &SVector<f64, 6>| -> ([f64; 4], [f64; 4]) {
        let (pr, pl) = split(p);
        let zero = crate::mfi::kinematics::WingParams {
            gamma: 0.0,
            beta: 0.0,
            rho: 0.0,
        };
        let n: WingState = wing_state(t, period, &zero);
        let (r, l) = (wing_state(t, period, &pr), wing_state(t, period, &pl));
        (
            [
                r.stroke - n.stroke,
                l.stroke - n.stroke,
                r.rotation - n.rotation,
                l.rotation - n.rotation,
            ],
            [
                r.stroke_rate - n.stroke_rate,
                l.stroke_rate - n.stroke_rate,
                r.rotation_rate - n.rotation_rate,
                l.rotation_rate - n.rotation_rate,
            ],
        )
    };
    // (v, v̇) on a state: v = −K x̃ unclipped (the orbit stays in the box: checked by the
    // caller), v̇ = −K ẋ.
    let vs = |t: f64, st: &SVector<f64, 20>| {
        let x = SVector::<f64, 12>::from_fn(|i, _| st[i]);
        let dx = SVector::<f64, 12>::from_fn(|i, _| act.eval(t, st)[i]);
        (act.hover.unclipped_command(&x), -(act.hover.k * dx))
    };
    // The four scalar functions of entry `i`, selected by `which`: 0 |Gv|, 1 |Ġv|, 2 |y|, 3 |w|.
    let scalar = |which: usize, i: usize, t: f64, st: &SVector<f64, 20>| -> f64 {
        let (v, vd) = vs(t, st);
        let (gv, gdv) = g_of(t, &v);
        let (y, gdy) = g_of(t, &vd);
        match which {
            0 => gv[i].abs(),
            1 => gdv[i].abs(),
            2 => y[i].abs(),
            _ => (gdy[i] + c * y[i]).abs(),
        }
    };
    let delta = period * 1e-4;
    let mut bound = 0.0f64;
    let mut width = 0.0f64;
    for i in 0..4 {
        let mut sups = [0.0f64; 4];
        let mut widths = [0.0f64; 4];
        for which in 0..4 {
            let g = |t: f64, st: &SVector<f64, 20>| scalar(which, i, t, st);
            let r = |t: f64, st: &SVector<f64, 20>| {
                let st2 = st + act.eval(t, st) * delta;
                (g(t + delta, &st2) - g(t, st)).abs() / delta
            };
            let b = sup_along(act, &sched, &orbit.times, &orbit.samples, g, r, &o)?;
            sups[which] = b.upper;
            widths[which] = b.upper - b.lower;
        }
        let angle = sups[0] + kp1 * sups[2] + k1 * sups[3];
        let rate = (sups[1] + kpp1 * sups[2] + kp1 * sups[3]) / w0;
        let (wa, wr) = (
            widths[0] + kp1 * widths[2] + k1 * widths[3],
            (widths[1] + kpp1 * widths[2] + kp1 * widths[3]) / w0,
        );
        if angle > bound {
            (bound, width) = (angle, wa);
        }
        if rate > bound {
            (bound, width) = (rate, wr);
        }
    }
    Ok((bound, width))
}

/// One regime of [`thorax_z_offset`].
struct ZPoint {
    eps: f64,
    t: f64,
    /// `sup_t ‖z_T − h_T(l(0), t)‖` on the actuated orbit: (sampled max, upper end).
    measured: (f64, f64),
    /// Its split: the commanded kinematics' own deviation `h_T(l(x_T), t) − h_T(l(0), t)`,
    /// and the actuators' tracking error `z_T − h_T(l(x_T), t)` (sampled maxima).
    commanded: f64,
    tracking: f64,
    /// First order: the same sup with the actuators observing the actuator-free orbit
    /// (driven by its (5.31) feedforward, not flying the body): (sampled max, upper end).
    predicted: (f64, f64),
    /// The derived bound on the sup ([`z_bound`]), rad, and its error (the widths of the sup
    /// intervals it used).
    bound: (f64, f64),
    /// The orbit's unclipped command, sup ‖v‖∞ (sampled max, upper end): the bound needs it < 1.
    command: (f64, f64),
}

/// The z-part of Lemma 4.4.1 on the actuated hover of `s` with `thorax` ([`ZPoint`]).
fn z_point(s: &HoverScenario, thorax: crate::mfi::actuator::Thorax) -> Result<ZPoint, Error> {
    use crate::mfi::actuator::{ActuatedHover, WrenchDefect};
    use crate::model::VectorField;
    let m = s.morphology;
    let hover = s.hover_loop();
    let act = ActuatedHover { hover, thorax };
    let sh = flapping_shooting();
    let o = flapping_integrator();
    let w0 = thorax.omega0;
    let zero = SVector::<f64, 6>::zeros();
    let orbit = find_periodic_orbit(&act, &act.on_steady_state(0.0, &SVector::zeros()), &sh)?;
    // |d/dt g| by a forward difference over δ = T/10⁴ along the field (g is smooth between
    // samples, its scale the wingbeat's), as lemma-4.4.1/thorax-hover's torque rate.
    let delta = m.period() * 1e-4;
    let g20 = |t: f64, st: &SVector<f64, 20>| z_deviation(&m, w0, &zero, t, st.as_slice());
    let r20 = |t: f64, st: &SVector<f64, 20>| {
        let st2 = st + act.eval(t, st) * delta;
        (g20(t + delta, &st2) - g20(t, st)).abs() / delta
    };
    let sched = Schedule::of(&act)?;
    let sup = sup_along(&act, &sched, &orbit.times, &orbit.samples, g20, r20, &o)?;
    let bound = z_bound(&act, &orbit)?;
    // The command's sup along the body's samples: the rate from the actuated field.
    let cmd = sup_along(
        &act,
        &sched,
        &orbit.times,
        &orbit.samples,
        |_, st| {
            hover
                .unclipped_command(&SVector::<f64, 12>::from_fn(|i, _| st[i]))
                .amax()
        },
        |t, st| {
            let dx = SVector::<f64, 12>::from_fn(|i, _| act.eval(t, st)[i]);
            (hover.k * dx).amax()
        },
        &o,
    )?;
    let command = (cmd.lower, cmd.upper);
    let (mut commanded, mut tracking) = (0.0f64, 0.0f64);
    for (t, st) in orbit.times.iter().zip(&orbit.samples) {
        let x = SVector::<f64, 12>::from_fn(|i, _| st[i]);
        let v = hover.command(&x);
        tracking = tracking.max(z_deviation(&m, w0, &v, *t, st.as_slice()));
        // h_T(v, t) − h_T(0, t): a state carrying h_T(v, t) in entries 12–19.
        let hv = act.on_steady_state(*t, &x);
        commanded = commanded.max(z_deviation(&m, w0, &zero, *t, hv.as_slice()));
    }
    // First order: the actuators observing the actuator-free orbit, settled 30 wingbeats
    // (decay e^{−30 T ω₀/2Q} ≤ e^{−31}), then one period sampled 256 times.
    let free = find_periodic_orbit(&hover, &SVector::zeros(), &sh)?;
    let obs = WrenchDefect {
        loop_: act,
        actuated_body: false,
    };
    let osched = Schedule::of(&obs)?;
    let t_end = free.t0 + 30.0 * m.period();
    let s0 = flow(
        &obs,
        &osched,
        free.t0,
        &obs.start(free.t0, &free.x0),
        t_end,
        &o,
    )?;
    let ts: Vec<f64> = (0..=256)
        .map(|k| t_end + k as f64 * m.period() / 256.0)
        .collect();
    let mut ss = vec![s0];
    ss.extend(sample(&obs, &osched, t_end, &s0, &ts[1..], &o)?);
    let g26 = |t: f64, st: &SVector<f64, 26>| z_deviation(&m, w0, &zero, t, st.as_slice());
    let r26 = |t: f64, st: &SVector<f64, 26>| {
        let st2 = st + obs.eval(t, st) * delta;
        (g26(t + delta, &st2) - g26(t, st)).abs() / delta
    };
    let pred = sup_along(&obs, &osched, &ts, &ss, g26, r26, &o)?;
    let bw = s.design.bandwidth();
    Ok(ZPoint {
        eps: bw * 2.0 * thorax.q / thorax.omega0,
        t: bw / (2.0 * std::f64::consts::PI * m.wingbeat_frequency),
        measured: (sup.lower, sup.upper),
        commanded,
        tracking,
        predicted: (pred.lower, pred.upper),
        bound,
        command,
    })
}

/// Labelled regime points, and the indices of those where ε and T shrink together.
type Regimes<P> = (Vec<(String, P)>, Vec<usize>);

/// The six regimes of the thorax size-law records, each `point(scenario, thorax)`: the
/// design (150 Hz, ω₀ = 2π·150), the thorax 2, 4 and 8 times stiffer, and the insect at
/// 300 and 600 Hz with ω₀ = 2πf. The second value lists the regimes where ε and T shrink
/// together (the design, 300 Hz, 600 Hz).
fn six_regimes<P>(
    s: &HoverScenario,
    thorax: crate::mfi::actuator::Thorax,
    point: impl Fn(&HoverScenario, crate::mfi::actuator::Thorax) -> Result<P, Error>,
) -> Result<Regimes<P>, Error> {
    use crate::mfi::actuator::Thorax;
    let mut pts: Vec<(String, P)> = vec![("design: 150 Hz, ω₀ = 2π·150".into(), point(s, thorax)?)];
    for k in [2.0, 4.0, 8.0] {
        let th = Thorax {
            omega0: thorax.omega0 * k,
            ..thorax
        };
        pts.push((format!("stiffer thorax: ω₀ × {k}"), point(s, th)?));
    }
    let mut joint = vec![0usize];
    for f in [300.0, 600.0] {
        let sf = HoverScenario::blowfly_at(f)?;
        let th = Thorax {
            omega0: 2.0 * std::f64::consts::PI * f,
            ..thorax
        };
        joint.push(pts.len());
        pts.push((format!("faster insect: {f} Hz, ω₀ = 2πf"), point(&sf, th)?));
    }
    Ok((pts, joint))
}

/// `lemma-4.4.1/thorax-z-offset`: Lemma 4.4.1's `‖z_T − h_T(l(0), t)‖ ≤ k(ε + T)` on the
/// actuated hover orbit, in the regimes of `lemma-4.4.1/thorax-offset-first-order`. `z` is the
/// thorax's state (angles, rates over ω₀), `h_T(v, t)` its steady state under the frozen-`v`
/// feedforward (5.30)–(5.31), `l(x) = −K_h x`, so `h_T(l(0), t)` is the nominal hover stroke
/// `g₀(t)`. The sup is an upper end between samples ([`sup_along`]), held in every regime to
/// the bound [`z_bound`] derives from the thorax ODE and the orbit's `v`, `v̇`.
pub fn thorax_z_offset() -> Result<Evidence, Error> {
    use crate::mfi::actuator::Thorax;
    use crate::numerics::convergence::fit_power_law;
    let s = HoverScenario::blowfly()?;
    let thorax = Thorax::blowfly();
    let (pts, joint) = six_regimes(&s, thorax, z_point)?;
    let mut e = Evidence::new(
        "lemma-4.4.1/thorax-z-offset",
        "Lemma 4.4.1's ‖z_T − h_T(l(0), t)‖ ≤ k(ε + T) on the actuated hover orbit: in six regimes the thorax's state stays within a bound derived from the thorax ODE (the commanded part sup|Gv|, the tracking error through the impulse response's L1 norms from sup|Gv̇| and sup|Ġv̇ + (ω₀/Q)Gv̇| on the orbit), and the sup shrinks at least as ε + T when ε and T shrink together",
    )
    .reading("z = the thorax's state (φ_r, φ_l, ϕ_r, ϕ_l in rad, their rates over ω₀), the norm the largest of the eight entries; h_T(v, t) = (g(v, t), ∂g/∂t(v, t)/ω₀), the steady state of the frozen-v feedforward (5.30)–(5.31); l(x) = −K_h x, so l(0) = 0 and h_T(l(0), t) is the nominal stroke g₀(t); ε = bandwidth/(ω₀/2Q), T = bandwidth/(2πf) as lemma-4.4.1/thorax-offset-first-order; sup over the orbit as an upper end between samples (compare::sup_along, the rate by a forward difference over T/10⁴)");
    let mut k_derived = 0.0f64;
    for (tag, q) in &pts {
        k_derived = k_derived.max(q.predicted.1 / (q.eps + q.t));
        e = e
            .figure(format!("ε + T ({tag})"), q.eps + q.t)
            .figure(
                format!("sup ‖z_T − h_T(l(0), t)‖, upper end, rad ({tag})"),
                q.measured.1,
            )
            .figure(
                format!(
                    "commanded part sup ‖h_T(l(x_T), t) − h_T(l(0), t)‖ (sampled), rad ({tag})"
                ),
                q.commanded,
            )
            .figure(
                format!("tracking part sup ‖z_T − h_T(l(x_T), t)‖ (sampled), rad ({tag})"),
                q.tracking,
            )
            .figure(
                format!("first order (free orbit observed), upper end, rad ({tag})"),
                q.predicted.1,
            )
            .figure(format!("sup/(ε + T) ({tag})"), q.measured.1 / (q.eps + q.t))
            .figure(format!("derived bound on the sup, rad ({tag})"), q.bound.0)
            .figure(
                format!("sup/derived bound ({tag})"),
                q.measured.1 / q.bound.0,
            )
            .figure(
                format!("derived bound/(ε + T), rad ({tag})"),
                q.bound.0 / (q.eps + q.t),
            )
            .figure(
                format!("sup ‖v‖∞ of the unclipped command, upper end ({tag})"),
                q.command.1,
            )
            .diagnostic(format!("sampled max on the orbit ({tag})"), q.measured.0);
    }
    let (mut ratio, mut ratio_err) = (0.0f64, 0.0f64);
    for (_, q) in &pts {
        let r = q.measured.1 / (k_derived * (q.eps + q.t));
        if r > ratio {
            ratio = r;
            ratio_err = (q.measured.1 - q.measured.0) / (k_derived * (q.eps + q.t));
        }
    }
    // The derived bound: the largest sup/bound, its error (the measured sup's interval plus
    // the bound's own sup intervals, over the bound), the command's largest sup.
    let (mut b_ratio, mut b_err, mut k_bound) = (0.0f64, 0.0f64, 0.0f64);
    let (mut cmd, mut cmd_err) = (0.0f64, 0.0f64);
    for (_, q) in &pts {
        let r = q.measured.1 / q.bound.0;
        if r > b_ratio {
            b_ratio = r;
            b_err = (q.measured.1 - q.measured.0 + q.bound.1) / q.bound.0;
        }
        k_bound = k_bound.max(q.bound.0 / (q.eps + q.t));
        if q.command.1 > cmd {
            (cmd, cmd_err) = (q.command.1, q.command.1 - q.command.0);
        }
    }
    let (xs, ys): (Vec<f64>, Vec<f64>) = joint
        .iter()
        .map(|&i| (pts[i].1.eps + pts[i].1.t, pts[i].1.measured.1))
        .unzip();
    let fit = fit_power_law(&xs, &ys)?;
    Ok(e
        .figure("k from the first order: max over the regimes of its upper end/(ε + T), rad", k_derived)
        .figure("largest sup/(k(ε + T)) over the regimes", ratio)
        .figure("order of the sup in ε + T (150, 300, 600 Hz)", fit.order)
        .figure("its standard error", fit.order_std_error)
        .figure("k from the derived bound: max over the regimes of bound/(ε + T), rad", k_bound)
        .figure("largest sup/derived bound over the regimes", b_ratio)
        .figure("largest sup ‖v‖∞ of the unclipped command over the regimes", cmd)
        .at_most(
            "every regime's orbit keeps its unclipped command in the unit box (the bound's v = −K x̃ is unclipped; largest sup ‖v‖∞, upper end)",
            "the derivation's hypothesis",
            cmd,
            1.0,
        )
        .error(cmd_err, "the sup's interval (upper end minus the refined sampled maximum)")
        .at_most(
            "every regime's sup ‖z_T − h_T(l(0), t)‖ within its derived bound sup|Gv| + ‖k′‖₁ sup|y| + ‖k‖₁ sup|w| (angles), sup|Ġv|/ω₀ + (‖k″‖₁ sup|y| + ‖k′‖₁ sup|w|)/ω₀ (rates) (largest ratio)",
            "Lemma 4.4.1's z-part through the thorax ODE: the tracking error is the actuators' periodic response to the feedforward's frozen-v defect ẏ + w, bounded by the impulse response's L1 norms (impulse_l1); the commanded part is h_T(v, t) − h_T(0, t) = (Gv, Ġv/ω₀)",
            b_ratio,
            1.0,
        )
        .error(b_err, "the measured sup's interval plus the bound's own sup intervals (upper end minus refined maximum), over the bound")
        .at_most(
            "every regime's sup within k(ε + T), k from the first order (largest ratio; a consistency figure, the derived bound above is the lemma's test)",
            "Lemma 4.4.1; k the largest first-order prediction over (ε + T)",
            ratio,
            1.0,
        )
        .error(ratio_err, "the sup's interval (upper end minus sampled max), over k(ε + T)")
        .regression()
        .at_least(
            "the sup shrinks at least as fast as (ε + T) when ε and T shrink together: fitted order ≥ 1",
            "Lemma 4.4.1 (‖z_T − h_T(l(0), t)‖ ≤ k(ε + T))",
            fit.order,
            1.0,
        )
        .error(fit.order_std_error, "the fit's standard error (3 points)"))
}

#[cfg(test)]
mod impulse_tests {
    /// The closed forms of [`super::impulse_l1`] against a trapezoid sum of `|k|`, `|k′|`,
    /// `|k″|` over 60 decay times (e^{−60} left out), at Q = 2, 3, 4.
    #[test]
    fn l1_norms_match_quadrature() {
        for q in [2.0, 3.0, 4.0] {
            let th = crate::mfi::actuator::Thorax {
                q,
                ..crate::mfi::actuator::Thorax::blowfly()
            };
            let (k1, kp1, kpp1) = super::impulse_l1(&th);
            let (w0, sigma) = (th.omega0, th.omega0 / (2.0 * q));
            let wd = w0 * (1.0 - 1.0 / (4.0 * q * q)).sqrt();
            let n = 2_000_000;
            let dt = 60.0 / sigma / n as f64;
            let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
            for i in 0..=n {
                let t = i as f64 * dt;
                let wt = if i == 0 || i == n { 0.5 } else { 1.0 } * dt;
                let e = (-sigma * t).exp();
                let (s, co) = (wd * t).sin_cos();
                let k = e * s / wd;
                let kp = e * (co - sigma / wd * s);
                let kpp = -w0 / q * kp - w0 * w0 * k;
                a += k.abs() * wt;
                b += kp.abs() * wt;
                c += kpp.abs() * wt;
            }
            assert!((a - k1).abs() < 1e-6 * k1, "‖k‖₁ at Q = {q}: {a} vs {k1}");
            assert!(
                (b - kp1).abs() < 1e-6 * kp1,
                "‖k′‖₁ at Q = {q}: {b} vs {kp1}"
            );
            assert!(
                c <= kpp1 * (1.0 + 1e-9),
                "‖k″‖₁ at Q = {q}: {c} above the bound {kpp1}"
            );
        }
    }
}
