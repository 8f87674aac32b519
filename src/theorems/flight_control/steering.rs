//! §5.2, steering: on the spot (the hover gain in the target-heading frame) and by
//! banking while translating (an LQR about a coordinated-turn trim, heading frame).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::control::{HoverLoop, HoverWeights};
use crate::mfi::scenario::HoverScenario;
use crate::numerics::integrate::{Schedule, sample};
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use crate::theorems::flight_control::hover::RHO_ERROR;
use nalgebra::{SVector, Vector3};

/// Steering on the spot: turn to a 45° heading from hover, flown on the exact model.
pub fn yaw_on_the_spot() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let m = s.morphology;
    let target = 45f64.to_radians();
    let lp = HoverLoop {
        heading: target,
        ..s.hover_loop()
    };
    let o = flapping_integrator();
    let sched = Schedule::of(&lp)?;
    // 2 s (300 wingbeats) sampled 8 times a wingbeat, the start included.
    let ts: Vec<f64> = (0..=8 * 300).map(|k| k as f64 * m.period() / 8.0).collect();
    let mut xs = vec![SVector::<f64, 12>::zeros()];
    xs.extend(sample(&lp, &sched, 0.0, &xs[0], &ts[1..], &o)?);
    let x = xs[xs.len() - 1];
    let t90 = ts
        .iter()
        .zip(&xs)
        .skip(1)
        .find(|(_, x)| x[8] >= 0.9 * target)
        .map_or(f64::NAN, |(t, _)| *t);
    let vb = lp.command_sup(&sched, &ts, &xs, &o)?;
    let vmax = vb.lower;
    let orbit = find_periodic_orbit(&lp, &x, &flapping_shooting())?;
    let rho = spectral_radius_with_error(&lp, &orbit, &flapping_shooting(), 100.0)?;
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
    .diagnostic("error of max |μ|", rho.error)
    .below("heading within 1° of 45°", "the yaw mode of (5.21) is stabilized; 1° a chosen scale (the thesis: 'feasible', no number)", (mean[8] - target).abs().to_degrees(), 1.0)
    .regression()
    .below("|μ| < 1", "Theorem 4.3.1", rho.value, 1.0)
    .error(rho.error, RHO_ERROR)
    .figure("upper end of max ‖v‖∞ (between samples)", vb.upper)
    .at_most("‖v‖∞ ≤ 1 during the turn (the sup's upper end)", "§5.2", vb.upper, 1.0)
    .error(vb.upper - vb.lower, "the sup's interval: upper end minus the refined sampled maximum (compare::sup_along)")
    .below("position held within 1 mm", "hover about the start point; 1 mm a chosen scale (by yaw symmetry this is the hover orbit's 0.31 mm)", Vector3::new(mean[0], mean[1], mean[2]).norm(), 1e-3)
    .regression())
}

/// The banked turn (§5.2): trim, LQR about it in the heading frame, the exact loop.
pub fn banked_turn() -> Result<Evidence, Error> {
    use crate::mfi::control::design_about_trim;
    use crate::mfi::turn::{turn_residual, turn_trim};
    let s = HoverScenario::blowfly()?;
    let (m, fit) = (s.morphology, &s.fit);
    let (speed, rate) = (0.5, 2.0);
    let trim = turn_trim(&m, &fit.w0, &fit.w, speed, rate)?;
    // The trim balances the averaged model in the heading frame, but for the map's
    // lateral force f_y(v_trim) (not controllable): |dz/dt(z*)| ≤ |f_y|/m + round-off.
    let residual = turn_residual(&m, &fit.w0, &fit.w, &trim).amax();
    let fy = (fit.w0 + fit.w * trim.v)[1].abs() / m.mass;
    let design = design_about_trim(&m, &fit.w0, &fit.w, trim, &HoverWeights::default())?;
    let (lqr, lp) = (design.lqr, design.lp);
    // Enter the turn from straight, level flight at the same speed.
    let mut z0 = SVector::<f64, 9>::zeros();
    z0[0] = speed;
    let (z, peak) = lp.settle(&z0, 300, &flapping_integrator())?;
    let orbit = find_periodic_orbit(&lp, &z, &flapping_shooting())?;
    let rho = spectral_radius_with_error(&lp, &orbit, &flapping_shooting(), 100.0)?;
    let state_err = orbit.fixed_point_error(flapping_shooting().integrator.rtol);
    let mean = orbit.mean();
    let mean_speed = mean[0].hypot(mean[1]);
    // On a periodic orbit of the heading frame ψ̃ is periodic: the mean yaw rate is Ω exactly,
    // and the path is a circle of radius (mean horizontal speed)/Ω.
    let radius = mean_speed / rate;
    let j = super::averaging::judge(&lp, &orbit)?;
    let zbar = j.commanded + j.design_defect;
    let zbar_radius = zbar[0].hypot(zbar[1]) / rate;
    let zbar_miss = (zbar_radius - trim.radius()).abs() / trim.radius();
    Ok(Evidence::new(
        "sec-5.2/banked-turn",
        "steering by banking while translating: the LQR designed about a coordinated-turn trim of the averaged model (heading frame) flies the exact insect, entering from straight flight, onto a stable periodic orbit that turns at the commanded rate on a circle; as Theorem 4.3.1 concludes, its mean velocity lies within the averaging offset kT of the equilibrium z̄ of the exact system's average; with (3.10) in the exact model z̄'s circle is not V/Ω (E35): the commanded circle is flown where the design model is the exact system's average (without (3.10): sec-5.2/banked-turn-body-velocity; with the map at the (3.10) trim: sec-5.2/banked-turn-map-at-trim), not by the map fitted at hover flown with (3.10), which flies ≈ 0.8 V/Ω",
    )
    .figure("commanded speed, m/s", speed)
    .figure("commanded turn rate, rad/s", rate)
    .figure("trim bank angle, deg", trim.bank.to_degrees())
    .figure("trim pitch, deg", trim.pitch.to_degrees())
    .figure("trim |F|/mg", trim.thrust / m.f0())
    .figure("‖v_trim‖∞", trim.v.amax())
    .figure("max |dz/dt|, trim (averaged)", residual)
    .figure("|f_y(v_trim)|/m, m/s²", fy)
    .at_most("the trim balances up to the lateral force: max |dz/dt| ≤ |f_y|/m + 1e-9", "derived trim (module docs of mfi::turn); f_y is not controllable (5.18)", residual, fy + 1e-9)
    .demonstration()
    .figure("closed-loop bandwidth (averaged), rad/s", lqr.closed_loop.iter().map(|l| l.norm()).fold(0.0, f64::max))
    .figure("max |μ|", orbit.spectral_radius())
    .figure("mean bank on the orbit, deg", mean[3].to_degrees())
    .figure("mean heading lag ψ̃, deg", mean[5].to_degrees())
    .figure("mean horizontal speed, m/s", mean_speed)
    .figure("turn radius flown, m", radius)
    .figure("turn radius commanded, m", trim.radius())
    .figure("mean vertical speed, m/s", mean[2])
    .figure("peak unclipped ‖v‖∞", peak)
    .diagnostic("error of max |μ|", rho.error)
    .diagnostic("error of the orbit's states (fixed point), state units", state_err)
    .below("|μ| < 1", "Theorem 4.3.1 about the turn trim (T-periodic in the heading frame)", rho.value, 1.0)
    .error(rho.error, RHO_ERROR)
    .above(
        "banks into the turn: mean bank has the trim's sign",
        "§5.2: the insect rolls to the side of the turn",
        mean[3] * trim.bank.signum(),
        0.0,
    )
    .error(state_err, "the fixed point's error (periodic_orbit::fixed_point_error)")
    .within(
        "mean bank within 50 % of the trim's",
        "tolerance measured, like eq-5.26/cruise (16 % off)",
        mean[3],
        trim.bank,
        0.5 * trim.bank.abs(),
    )
    .regression()
    .within(
        "radius within 50 % of V/Ω",
        "tolerance measured (21 % short)",
        radius,
        trim.radius(),
        0.5 * trim.radius(),
    )
    .regression()
    .below("altitude held: |v̄_z| < 0.05 m/s", "tolerance chosen", mean[2].abs(), 0.05)
    .regression()
    .below("heading lag < 10°", "tolerance chosen", mean[5].abs().to_degrees(), 10.0)
    .regression()
    .figure("z̄: radius of the exact average's equilibrium, m", zbar_radius)
    .figure("|r(z̄) − V/Ω|/(V/Ω)", zbar_miss)
    .figure("|z̄ − v*|/|v*|", j.design_defect.norm() / j.commanded.norm())
    .figure("unclipped ‖v‖∞ commanded at z̄", lp.unclipped_command(&j.equilibrium).amax())
    .figure("|v̄ − z̄|, measured offset, m/s", j.offset())
    .figure("|δ₁|, m/s", j.first.norm())
    .figure("|δ₂|, m/s", j.second.norm())
    .figure("|v̄ − z̄|/(|δ₁| + |δ₂|)", j.offset() / j.derived())
    .figure("velocity ripple, sampled max |v − v̄|, m/s", j.ripple)
    .diagnostic("error of v̄, m/s", j.measured_error)
    .diagnostic("quadrature error of z̄, δ₁", j.predicted_error)
    .at_most(
        "Theorem 4.3.1's conclusion: the orbit's mean velocity (heading frame) lies within the derived averaging offset of the exact average's equilibrium, |v̄ − z̄| ≤ |δ₁| + |δ₂| (so |r − r(z̄)| ≤ that over Ω)",
        "Theorem 4.3.1 (Theorem 4.4.2 / Lemma 4.4.1 with ε = 0, no actuator) about the turn trim, T-periodic in the heading frame; kT at this T derived as δ₁ plus its second-order estimate δ₂ (flight_control::averaging), as eq-5.26/cruise",
        j.offset() / j.derived(),
        1.0,
    )
    .error((j.measured_error + j.predicted_error) / j.derived(), "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error (2048 against 1024 cells), over |δ₁| + |δ₂|")
    .above(
        "E35 shown: the exact average's equilibrium is not the commanded circle, its radius |r(z̄) − V/Ω| > 0.1 V/Ω: Theorem 4.3.1's hypothesis that the design model is the exact system's average fails with (3.10)",
        "(5.6) without (3.10) is the design model; with (3.10) the exact system's average is another field (E35); 0.1 a chosen level, as eq-5.26/cruise (kT/|v*| is 0.015 here)",
        zbar_miss,
        0.1,
    )
    .demonstration()
    .erratum("E35")
    .reading("errors in the frame turning at Ω (yaw symmetry makes the loop T-periodic there); v clipped to the unit box; Bryson weights of the cruise design; Theorem 4.3.1 read as in eq-5.26/cruise: x̄ = z̄, the equilibrium of this loop's exact average (with (3.10), 2048 cells per wingbeat), kT = |δ₁| + |δ₂| derived at this T (δ₂ an estimate, not a bound); r(z̄) = |z̄'s horizontal velocity|/Ω"))
}

/// The loop of `sec-5.2/banked-turn` at `(V, Ω)`: the turn's trim on the map fitted at
/// hover, LQR about it (Bryson weights), entered from straight flight at `V` (`z0`) and
/// settled for 300 wingbeats, and its periodic orbit in the heading frame.
fn hover_map_turn(
    s: &HoverScenario,
    speed: f64,
    rate: f64,
) -> Result<
    (
        crate::mfi::turn::TurnTrim,
        crate::mfi::turn::TurnLoop,
        SVector<f64, 9>,
        crate::numerics::periodic_orbit::PeriodicOrbit<9>,
    ),
    Error,
> {
    use crate::mfi::control::design_about_trim;
    use crate::mfi::turn::turn_trim;
    let (m, fit) = (&s.morphology, &s.fit);
    let trim = turn_trim(m, &fit.w0, &fit.w, speed, rate)?;
    let lp = design_about_trim(m, &fit.w0, &fit.w, trim, &HoverWeights::default())?.lp;
    let mut z0 = SVector::<f64, 9>::zeros();
    z0[0] = speed;
    let (z, _) = lp.settle(&z0, 300, &flapping_integrator())?;
    let orbit = find_periodic_orbit(&lp, &z, &flapping_shooting())?;
    Ok((trim, lp, z0, orbit))
}

/// `sec-5.2/banked-turn-body-velocity` (erratum E35, on the turn): how much of the banked
/// turn's radius shortfall the body-velocity term (3.10) explains. The loop of
/// `sec-5.2/banked-turn` (LQR about the turn trim of the map fitted at hover), flown on the
/// exact model with (3.10) and with the wings' airspeed of (3.9)
/// ([`crate::mfi::turn::TurnLoopWithout310`]), at that record's turn and at half its rate.
pub fn banked_turn_body_velocity() -> Result<Evidence, Error> {
    use crate::mfi::turn::TurnLoopWithout310;
    let s = HoverScenario::blowfly()?;
    let mut e = Evidence::new(
        "sec-5.2/banked-turn-body-velocity",
        "the banked turn's radius shortfall is the body-velocity term (3.10), which the design model lacks: switching (3.10) off in the exact model removes more than half of the shortfall of the flown radius against V/Ω, at every turn tested; without (3.10) the loop is held to Theorem 4.3.1 with kT derived: its mean velocity (heading frame) lies within kT of its exact average's equilibrium z̄ and it flies the circle V/Ω to (|z̄ − v*| + kT)/Ω",
    )
    .reading("the loop of sec-5.2/banked-turn, entered from straight flight at the same speed; 'without (3.10)' is the exact model with the wings' airspeed of (3.9) (mfi::body::flapping_rhs_without_body_velocity); radius = mean horizontal speed / Ω on the heading frame's periodic orbit; a share is (r_without − r_with)/(V/Ω − r_with); 'more than half' is what attributing a cause means here, as in eq-5.26/cruise-body-velocity");
    let (mut least_share, mut err) = (f64::INFINITY, 0.0f64);
    let mut held = super::cruise::HeldWithout::default();
    for (speed, rate) in [(0.5, 2.0), (0.5, 1.0)] {
        let (trim, lp, z0, with) = hover_map_turn(&s, speed, rate)?;
        let sh = flapping_shooting();
        let off = TurnLoopWithout310(lp);
        let (z2, _) = off.settle(&z0, 300, &flapping_integrator())?;
        let without = find_periodic_orbit(&off, &z2, &sh)?;
        let j = super::averaging::judge_field(&off, &lp.trim.state(), &without)?;
        super::cruise::fold_without(&mut held, &j);
        let radius = |mean: SVector<f64, 9>| mean[0].hypot(mean[1]) / rate;
        let (r_with, r_without) = (radius(with.mean()), radius(without.mean()));
        let r_cmd = trim.radius();
        let fp_err = (with.fixed_point_error(sh.integrator.rtol)
            + without.fixed_point_error(sh.integrator.rtol))
            / rate;
        let gap = r_cmd - r_with;
        let share = (r_without - r_with) / gap;
        least_share = least_share.min(share);
        err = err.max(fp_err * (1.0 + share.abs()) / gap.abs());
        let tag = format!("V={speed}, Ω={rate}");
        e = e
            .figure(format!("turn radius commanded V/Ω ({tag}), m"), r_cmd)
            .figure(format!("turn radius flown with (3.10) ({tag}), m"), r_with)
            .figure(
                format!("turn radius flown without (3.10) ({tag}), m"),
                r_without,
            )
            .figure(
                format!("radius shortfall with (3.10) ({tag}), fraction of V/Ω"),
                gap / r_cmd,
            )
            .figure(
                format!("radius shortfall without (3.10) ({tag}), fraction of V/Ω"),
                (r_cmd - r_without) / r_cmd,
            )
            .figure(
                format!("share of the shortfall removed by switching (3.10) off ({tag})"),
                share,
            )
            .figure(
                format!("max |μ| without (3.10) ({tag})"),
                without.spectral_radius(),
            )
            .figure(
                format!("mean bank with (3.10) ({tag}), deg"),
                with.mean()[3].to_degrees(),
            )
            .figure(
                format!("mean bank without (3.10) ({tag}), deg"),
                without.mean()[3].to_degrees(),
            )
            .figure(format!("trim bank ({tag}), deg"), trim.bank.to_degrees());
        e = super::cruise::without_figures(e, &tag, &j);
    }
    Ok(held
        .requirements(e, "the circle (heading frame, so |r − V/Ω| ≤ that over Ω)")
        .above(
            "the attribution: switching (3.10) off in the exact loop removes more than half of the radius shortfall, at every turn",
            "sec-5.2/banked-turn attributes its 21 % shortfall to (3.10); 'more than half' is what attributing a cause means here",
            least_share,
            0.5,
        )
        .error(err, "the fixed points' errors (periodic_orbit::fixed_point_error) of both loops, over Ω and the shortfall")
        .erratum("E35"))
}

/// The level-turn trim of the model with (3.10), in the heading frame: bank `φ`, pitch `θ`
/// (rad) and kinematic parameters `v` such that the mean wrench with the body moving at
/// `R(φ, θ, 0)ᵀ(V, 0, 0)` (the wings' airspeed of (3.10)) is the wrench the turn needs:
/// the body-frame force `R(φ, θ, 0)ᵀ(bV, mΩV, mg)` in all three components (the lateral
/// one through the bank) and the torque `ω × Iω`, `ω = W(Θ)(0, 0, Ω)`. Gauss–Newton with
/// minimum-norm steps in `(v, θ, φ)` from the hover map's trim ([`crate::mfi::turn::turn_trim`]),
/// central differences of step 1e-4; forces in `f₀`, torques in `τ₀`; each mean wrench by
/// [`super::cruise::TRIM_MIDPOINTS`] midpoints, as `eq-5.26/cruise-map-at-trim`'s trim.
fn turn_trim_with_3_10(
    m: &crate::mfi::morphology::Morphology,
    start: &crate::mfi::turn::TurnTrim,
) -> Result<crate::mfi::turn::TurnTrim, Error> {
    use super::cruise::{TRIM_MIDPOINTS, mean_wrench_moving};
    use crate::mfi::body::{euler_to_body_rate, rotation};
    let (speed, rate) = (start.speed, start.rate);
    let f_world = Vector3::new(m.body_damping * speed, m.mass * rate * speed, m.f0());
    let inertia = Vector3::from(m.inertia);
    let need = |bank: f64, pitch: f64| {
        let euler = Vector3::new(bank, pitch, 0.0);
        let r = rotation(&euler);
        let omega = euler_to_body_rate(&euler) * Vector3::new(0.0, 0.0, rate);
        (
            r.transpose() * Vector3::new(speed, 0.0, 0.0),
            r.transpose() * f_world,
            omega.cross(&inertia.component_mul(&omega)),
        )
    };
    let residual = |u: &SVector<f64, 8>| -> SVector<f64, 6> {
        let v = SVector::<f64, 6>::from_fn(|i, _| u[i]);
        let (vb, f, tau) = need(u[7], u[6]);
        let w = mean_wrench_moving(m, &v, &vb, TRIM_MIDPOINTS);
        SVector::<f64, 6>::from_fn(|i, _| {
            if i < 3 {
                (w[i] - f[i]) / m.f0()
            } else {
                (w[i] - tau[i - 3]) / m.tau0()
            }
        })
    };
    let mut u = SVector::<f64, 8>::zeros();
    u.fixed_rows_mut::<6>(0).copy_from(&start.v);
    (u[6], u[7]) = (start.pitch, start.bank);
    for _ in 0..30 {
        let r = residual(&u);
        if r.amax() < 1e-8 {
            return Ok(crate::mfi::turn::TurnTrim {
                pitch: u[6],
                bank: u[7],
                v: SVector::<f64, 6>::from_fn(|i, _| u[i]),
                ..*start
            });
        }
        let j = crate::numerics::differences::central_jacobian_of(residual, &u, 1e-4);
        let jd = nalgebra::DMatrix::from_column_slice(6, 8, j.as_slice());
        let pinv = crate::numerics::linalg::pseudo_inverse(&jd, 1e-12)?;
        let du = pinv * nalgebra::DVector::from_column_slice(r.as_slice());
        for i in 0..8 {
            u[i] -= du[i];
        }
    }
    Err(crate::error::NumericsError::InvalidArgument {
        name: "turn trim with (3.10)",
        value: residual(&u).amax(),
        reason: "Gauss–Newton did not reach a residual below 1e-8 (f₀, τ₀) in 30 steps",
    }
    .into())
}

/// One turn design on the map fitted at the (3.10) trim `t3`, flown from straight flight at
/// its speed: `(mean horizontal speed m/s, its error m/s, max |μ|, ‖v_trim‖∞ on the map,
/// mean bank rad)`. With `exact_v` the loop holds the (3.10) trim's own kinematics instead
/// of the trim solved on the refitted map. A turn of rate 0 is a straight cruise.
fn fly_turn_map_at_trim(
    m: &crate::mfi::morphology::Morphology,
    t3: &crate::mfi::turn::TurnTrim,
    seed: u64,
    exact_v: bool,
) -> Result<(f64, f64, f64, f64, f64), Error> {
    let (_, orbit, v_map) = turn_loop_map_at_trim(m, t3, seed, exact_v)?;
    let mean = orbit.mean();
    Ok((
        mean[0].hypot(mean[1]),
        orbit.fixed_point_error(flapping_shooting().integrator.rtol),
        orbit.spectral_radius(),
        v_map,
        mean[3],
    ))
}

/// [`fly_turn_map_at_trim`]'s loop, its periodic orbit and `‖v_trim‖∞` on the map.
fn turn_loop_map_at_trim(
    m: &crate::mfi::morphology::Morphology,
    t3: &crate::mfi::turn::TurnTrim,
    seed: u64,
    exact_v: bool,
) -> Result<
    (
        crate::mfi::turn::TurnLoop,
        crate::numerics::periodic_orbit::PeriodicOrbit<9>,
        f64,
    ),
    Error,
> {
    use crate::mfi::body::rotation;
    use crate::mfi::control::design_about_trim;
    let r = rotation(&Vector3::new(t3.bank, t3.pitch, 0.0));
    let vb = r.transpose() * Vector3::new(t3.speed, 0.0, 0.0);
    let fit = super::cruise::map_at_trim(m, &t3.v, &vb, seed)?;
    let f = r.transpose()
        * Vector3::new(
            m.body_damping * t3.speed,
            m.mass * t3.rate * t3.speed,
            m.f0(),
        );
    let euler = Vector3::new(t3.bank, t3.pitch, 0.0);
    let omega = crate::mfi::body::euler_to_body_rate(&euler) * Vector3::new(0.0, 0.0, t3.rate);
    let tau = omega.cross(&Vector3::from(m.inertia).component_mul(&omega));
    let v = crate::mfi::trim::trim_parameters(
        &fit.w0,
        &fit.w,
        [f[0], f[2], tau[0], tau[1], tau[2]],
        "commanded turn",
        t3.rate * t3.speed,
    )?;
    let trim = if exact_v {
        *t3
    } else {
        crate::mfi::turn::TurnTrim { v, ..*t3 }
    };
    let lp = design_about_trim(m, &fit.w0, &fit.w, trim, &HoverWeights::default())?.lp;
    let mut z0 = SVector::<f64, 9>::zeros();
    z0[0] = t3.speed;
    let sh = flapping_shooting();
    let (z, _) = lp.settle(&z0, 300, &flapping_integrator())?;
    let orbit = find_periodic_orbit(&lp, &z, &sh)?;
    Ok((lp, orbit, v.amax()))
}

/// `sec-5.2/banked-turn-map-at-trim`: the banked turn redesigned as
/// `eq-5.26/cruise-map-at-trim` redesigns cruise: the turn's trim solved on the model with
/// (3.10) ([`turn_trim_with_3_10`]), the map (5.16) fitted there at the trim's body
/// velocity, the LQR about the trim redesigned on it, flown on the exact model with
/// (3.10), at `sec-5.2/banked-turn`'s turn and at half its rate.
pub fn banked_turn_map_at_trim() -> Result<Evidence, Error> {
    use crate::mfi::map::SEED;
    let s = HoverScenario::blowfly()?;
    let m = s.morphology;
    let mut e = Evidence::new(
        "sec-5.2/banked-turn-map-at-trim",
        "the banked turn's radius shortfall is (3.10) missing from the design model, shown a second way: with the turn's trim and the map fitted at it on the model with (3.10), the redesigned loop flies the commanded circle V/Ω on the exact model with (3.10), at every turn tested",
    )
    .reading("the trim of the model with (3.10) in the heading frame: bank and pitch free, the mean wing wrench with the body moving at R(φ, θ, 0)ᵀ(V, 0, 0) equal to the turn's R(φ, θ, 0)ᵀ(bV, mΩV, mg) and ω × Iω, minimum-norm kinematics; the map (5.16) refitted on 200 samples in a box of radius 0.25 about that trim with (3.10) at that body velocity by 2048 midpoints (eq-5.26/cruise-map-at-trim's); LQR (Bryson weights) about the trim as sec-5.2/banked-turn; the exact loop entered from straight flight at the same speed; radius = mean horizontal speed / Ω on the heading frame's periodic orbit; 'flies V/Ω' read as the mean velocity (V, 0, 0) in the heading frame, held to the averaging theorem's derived distance as eq-5.26/cruise-map-at-trim (|r − V/Ω| ≤ |v̄ − v*|/Ω); a share is (r_refit − r_hover map)/(V/Ω − r_hover map)");
    let (mut worst_ratio, mut err_ratio) = (0.0f64, 0.0f64);
    let (mut least_share, mut err_share) = (f64::INFINITY, 0.0f64);
    for (speed, rate) in [(0.5, 2.0), (0.5, 1.0)] {
        let tag = format!("V={speed}, Ω={rate}");
        let (t0, _, _, old) = hover_map_turn(&s, speed, rate)?;
        let sh = flapping_shooting();
        let r_old = old.mean()[0].hypot(old.mean()[1]) / rate;
        let fp_old = old.fixed_point_error(sh.integrator.rtol) / rate;
        let t3 = turn_trim_with_3_10(&m, &t0)?;
        let (lp1, o1, v_map) = turn_loop_map_at_trim(&m, &t3, SEED, false)?;
        let (lp2, o2, _) = turn_loop_map_at_trim(&m, &t3, SEED + 1, false)?;
        let rtol = sh.integrator.rtol;
        let (u_new, fp_new, mu, bank) = (
            o1.mean()[0].hypot(o1.mean()[1]),
            o1.fixed_point_error(rtol),
            o1.spectral_radius(),
            o1.mean()[3],
        );
        let (u_new2, fp_new2) = (o2.mean()[0].hypot(o2.mean()[1]), o2.fixed_point_error(rtol));
        let (j1, j2) = (
            super::averaging::judge(&lp1, &o1)?,
            super::averaging::judge(&lp2, &o2)?,
        );
        for j in [&j1, &j2] {
            let (r, r_err) = j.against_map_bound();
            if r > worst_ratio {
                worst_ratio = r;
                err_ratio = r_err;
            }
        }
        // The trim's own kinematics instead of the refitted map's: is the miss the fit's?
        let (u_x, _, _, _, _) = fly_turn_map_at_trim(&m, &t3, SEED, true)?;
        let (r_new, r_new2, r_x) = (u_new / rate, u_new2 / rate, u_x / rate);
        let (fp_new, fp_new2) = (fp_new / rate, fp_new2 / rate);
        let r_cmd = t0.radius();
        let sampling = (r_new - r_new2).abs();
        let miss = (r_new - r_cmd).abs() / r_cmd;
        let gap = r_cmd - r_old;
        let share = (r_new - r_old) / gap;
        let e_new = sampling + fp_new + fp_new2;
        least_share = least_share.min(share);
        err_share = err_share.max((e_new + fp_old * (1.0 + share.abs())) / gap.abs());
        e = e
            .figure(format!("turn radius commanded V/Ω ({tag}), m"), r_cmd)
            .figure(format!("hover map: radius flown ({tag}), m"), r_old)
            .figure(
                format!("trim bank, hover map ({tag}), deg"),
                t0.bank.to_degrees(),
            )
            .figure(
                format!("trim bank with (3.10) ({tag}), deg"),
                t3.bank.to_degrees(),
            )
            .figure(
                format!("trim pitch, hover map ({tag}), deg"),
                t0.pitch.to_degrees(),
            )
            .figure(
                format!("trim pitch with (3.10) ({tag}), deg"),
                t3.pitch.to_degrees(),
            )
            .figure(
                format!("‖v_trim‖∞ of the trim with (3.10) ({tag})"),
                t3.v.amax(),
            )
            .figure(format!("‖v_trim‖∞ on the map at that trim ({tag})"), v_map)
            .figure(format!("map at the trim: radius flown ({tag}), m"), r_new)
            .figure(
                format!("map at the trim, other samples: radius flown ({tag}), m"),
                r_new2,
            )
            .figure(
                format!("|r − V/Ω|/(V/Ω) with the map at the trim ({tag})"),
                miss,
            )
            .figure(
                format!("share of the shortfall removed by the map at the trim ({tag})"),
                share,
            )
            .figure(
                format!("mean bank with the map at the trim ({tag}), deg"),
                bank.to_degrees(),
            )
            .figure(
                format!("radius flown holding the (3.10) trim's own kinematics ({tag}), m"),
                r_x,
            )
            .figure(format!("max |μ| with the map at the trim ({tag})"), mu);
        e = j1.map_at_trim_figures(&j2, e, &tag);
        e = e
            .figure(
                format!("derived bound on |r − V/Ω|/(V/Ω) ({tag})"),
                (j1.design_defect.norm() + j1.derived()) / rate / r_cmd,
            )
            .diagnostic(
                format!("sampling error of the radius with the map at the trim ({tag}), m"),
                sampling,
            );
    }
    Ok(e
        .above(
            "the attribution, a second way: the design on the map at the turn's (3.10) trim removes more than half of the radius shortfall, at every turn",
            "sec-5.2/banked-turn attributes its 21 % shortfall to (3.10); 'more than half' as in sec-5.2/banked-turn-body-velocity",
            least_share,
            0.5,
        )
        .error(err_share, "the refit's sampling error (another 200 samples) and the orbits' fixed-point errors, over the shortfall")
        .at_most(
            "flies the commanded circle to the averaging theorem's derived distance: |v̄ − v*| ≤ |z̄ − v*| + |δ₁| + |δ₂| (heading frame, so |r − V/Ω| ≤ that over Ω) at every turn, both samplings' designs (largest ratio)",
            "Theorem 4.3.1 (Theorem 4.4.2 with ε = 0): the exact orbit within kT of the exact averaged equilibrium z̄; kT at this T derived as δ₁ plus its second-order estimate δ₂ (flight_control::averaging, no measured orbit enters it), z̄ − v* the design model's own defect at the trim, computed; as eq-5.26/cruise-map-at-trim. The thesis states no tolerance; the former 1 % was the crate's own reading",
            worst_ratio,
            1.0,
        )
        .error(err_ratio, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error (2048 against 1024 cells), over the bound")
        .erratum("E35"))
}

/// `eq-5.26/cruise-residual-order`: how the 1.1–1.5 % by which the loops designed on the
/// map at the (3.10) trim still miss their target (`eq-5.26/cruise-map-at-trim`,
/// `sec-5.2/banked-turn-map-at-trim`) scales with the wingbeat period. The blowfly at
/// 150, 300 and 600 Hz ([`HoverScenario::blowfly_at`]: the wing area re-balanced for hover,
/// the map refitted; everything else the same), cruise at 1 m/s and the turn at
/// V = 0.5 m/s, Ω = 2 rad/s, each redesigned on the map at its (3.10) trim.
pub fn cruise_residual_order() -> Result<Evidence, Error> {
    use crate::mfi::control::design_about_trim;
    use crate::mfi::map::SEED;
    use crate::mfi::turn::turn_trim;
    use crate::numerics::convergence::fit_power_law;
    let freqs = [150.0, 300.0, 600.0];
    let mut e = Evidence::new(
        "eq-5.26/cruise-residual-order",
        "the 1.1–1.5 % by which the loops designed on the map at the (3.10) trim still miss their target is a wingbeat effect: it vanishes as the wingbeat period T → 0, at least as fast as T (Theorem 4.3.1's order for the exact loop against the averaged one it is designed on), and faster than the (3.10) effect it is left from, so it is not a fixed share of that effect (which an error in the design model's (3.10) would be), for cruise and for the banked turn",
    )
    .reading("the blowfly at 150, 300 and 600 Hz (HoverScenario::blowfly_at: the wing area re-balanced so hover still balances, the hover map refitted; mass, inertia, wing length, stroke and damping unchanged, so the wings' speed grows with f and the (3.10) effect itself shrinks like T: the hover map's shortfall is reported beside it); at each f the (3.10) trim, the map fitted there and the LQR redesigned as eq-5.26/cruise-map-at-trim and sec-5.2/banked-turn-map-at-trim, flown from straight flight at the target speed; the residual is (V − mean horizontal speed)/V on the periodic orbit (for the turn, the radius's shortfall over V/Ω); orders by a log–log fit over the three periods");
    let mut least_order = f64::INFINITY;
    let mut order_err = 0.0f64;
    // Smallest (order of the residual − order of the hover-map shortfall), and its error.
    let (mut least_gap, mut gap_err) = (f64::INFINITY, 0.0f64);
    for (speed, rate) in [(1.0, 0.0), (0.5, 2.0)] {
        let tag = if rate == 0.0 {
            format!("cruise v* = {speed} m/s")
        } else {
            format!("turn V = {speed} m/s, Ω = {rate} rad/s")
        };
        let (mut misses, mut shorts, mut periods) = (Vec::new(), Vec::new(), Vec::new());
        let mut fp_rel = 0.0f64;
        for f in freqs {
            let s = HoverScenario::blowfly_at(f)?;
            let (m, fit) = (s.morphology, &s.fit);
            let t0 = turn_trim(&m, &fit.w0, &fit.w, speed, rate)?;
            let lp = design_about_trim(&m, &fit.w0, &fit.w, t0, &HoverWeights::default())?.lp;
            let mut z0 = SVector::<f64, 9>::zeros();
            z0[0] = speed;
            let sh = flapping_shooting();
            let (z, _) = lp.settle(&z0, 300, &flapping_integrator())?;
            let old = find_periodic_orbit(&lp, &z, &sh)?;
            let u_old = old.mean()[0].hypot(old.mean()[1]);
            let t3 = turn_trim_with_3_10(&m, &t0)?;
            let (u, fp, mu, _, _) = fly_turn_map_at_trim(&m, &t3, SEED, false)?;
            let miss = (speed - u) / speed;
            fp_rel = fp_rel.max(fp / speed / miss);
            misses.push(miss);
            shorts.push((speed - u_old) / speed);
            periods.push(1.0 / f);
            e = e
                .figure(
                    format!("residual miss, map at the (3.10) trim ({tag}, {f} Hz)"),
                    miss,
                )
                .figure(
                    format!("shortfall of the hover-map design ({tag}, {f} Hz)"),
                    (speed - u_old) / speed,
                )
                .figure(
                    format!("pitch of the (3.10) trim ({tag}, {f} Hz), deg"),
                    t3.pitch.to_degrees(),
                )
                .figure(format!("max |μ| ({tag}, {f} Hz)"), mu);
        }
        let fm = fit_power_law(&periods, &misses)?;
        let fs = fit_power_law(&periods, &shorts)?;
        // The orbits' fixed-point errors move ln(miss) by at most fp_rel; over the fit's
        // ln-range of T (ln 4) that moves the slope by at most 2·fp_rel/ln 4.
        let err = fm.order_std_error + 2.0 * fp_rel / 4f64.ln();
        if fm.order < least_order {
            least_order = fm.order;
            order_err = err;
        }
        if fm.order - fs.order < least_gap {
            least_gap = fm.order - fs.order;
            gap_err = err + fs.order_std_error;
        }
        e = e
            .figure(format!("order in T of the residual ({tag})"), fm.order)
            .figure(format!("its standard error ({tag})"), fm.order_std_error)
            .figure(
                format!("local slopes of the residual ({tag}), first"),
                fm.local_slopes[0],
            )
            .figure(
                format!("local slopes of the residual ({tag}), second"),
                fm.local_slopes[1],
            )
            .figure(
                format!("order in T of the hover-map shortfall ({tag})"),
                fs.order,
            )
            .figure(
                format!("its standard error, shortfall ({tag})"),
                fs.order_std_error,
            );
    }
    Ok(e
        .figure("smallest order of the residual over the two loops", least_order)
        .at_least(
            "the residual vanishes with the wingbeat period at least as fast as T: fitted order ≥ 1, for cruise and turn (the smaller)",
            "Theorem 4.3.1: the exact loop stays within O(T) of the averaged one it is designed on, so a residual of averaging is at least first order in T",
            least_order,
            1.0,
        )
        .error(order_err, "the fit's standard error plus the orbits' fixed-point errors' effect on the slope")
        .figure("smallest order of the residual minus that of the hover-map shortfall", least_gap)
        .above(
            "the residual shrinks faster than the (3.10) effect it is left from: its order exceeds the hover-map shortfall's, for cruise and turn (the smaller difference)",
            "a design-model error in (3.10) would stay a fixed share of the (3.10) effect (order difference 0); a wingbeat effect on top of (3.10)'s scaling has a larger order",
            least_gap,
            0.0,
        )
        .error(gap_err, "both fits' standard errors plus the orbits' fixed-point errors' effect on the slope")
        .erratum("E35"))
}

/// One regime of [`cruise_averaging_bound`].
struct Regime {
    tag: String,
    period: f64,
    judged: super::averaging::Judged,
    /// The commanded radius `V/Ω` (m), `None` for cruise.
    radius: Option<f64>,
    rate: f64,
}

/// `eq-5.26/cruise-averaging-bound`: cruise (5.26) and the banked turn, each redesigned on
/// the map at its (3.10) trim (`eq-5.26/cruise-map-at-trim`, `sec-5.2/banked-turn-map-at-trim`),
/// held to the averaging theorem's `kT` with `k` derived ([`super::averaging::predict`]), at 150, 300 and
/// 600 Hz ([`crate::mfi::scenario::HoverScenario::blowfly_at`]). Velocities m/s in the
/// heading frame, `T` in s.
pub fn cruise_averaging_bound() -> Result<Evidence, Error> {
    use crate::mfi::map::SEED;
    use crate::mfi::scenario::HoverScenario;
    use crate::mfi::turn::turn_trim;
    use crate::numerics::convergence::fit_power_law;
    let freqs = [150.0, 300.0, 600.0];
    let loops = [(1.0, 0.0), (0.5, 0.0), (0.5, 2.0), (0.5, 1.0)];
    let mut e = Evidence::new(
        "eq-5.26/cruise-averaging-bound",
        "(5.26) 'stabilizes the insect motion to a straight trajectory with constant velocity' (and the banked turn to its circle V/Ω), judged by the averaging theorem with a derived k: the exact orbit's mean velocity lies within kT of the exact averaged loop's equilibrium, k derived from the first-order averaging offset and its second-order estimate (no measured offset enters k); the offset is that first-order term, to its second order; so each loop flies v* to within the design model's own defect at the trim plus kT, at 150, 300 and 600 Hz",
    )
    .reading("the loops of eq-5.26/cruise-residual-order (cruise 1 and 0.5 m/s, the level turn V = 0.5 m/s at Ω = 2 and 1 rad/s, each redesigned on the map at its (3.10) trim, flown from straight flight), the blowfly at 150, 300 and 600 Hz (HoverScenario::blowfly_at); Theorem 4.3.1's ‖x_T − x̄‖ ≤ kT (Theorem 4.4.2 / Lemma 4.4.1 with ε = 0: the wing kinematics are the input, no actuator) read on the orbit's mean velocity (heading frame, |·|₂, m/s; the ripple about the mean is reported); x̄ = z̄, the equilibrium of the exact averaged loop (the mean of the exact wing forces with (3.10), 2048 cells per wingbeat), not the affine map's trim z* = v*; first order δ₁ = −J̄⁻¹⟨A(t)η(t)⟩ (η the zero-mean ripple of the state frozen at z̄, A = F_z(t, z̄)), second order δ₂ from the linear periodic problem about z̄ solved exactly, the ripple's quadratic rectification, the cross term at z̄ + δ₁ and F̄'s curvature (flight_control::averaging); k = max over the twelve regimes of (|δ₁| + |δ₂|)/T in (m/s)/s; the second order's check at 150 Hz only, where |δ₂| (3.4–3.8e-4 m/s) is ten times the orbit's error (at most 3.3e-5 m/s); at 300 and 600 Hz |δ₂| (1.9–2.3e-5, 1.8–2.9e-6 m/s) is at or below it (up to 5.4e-5), so the second order is not resolved there");
    let mut regimes: Vec<Regime> = Vec::new();
    for f in freqs {
        let s = HoverScenario::blowfly_at(f)?;
        let (m, fit) = (s.morphology, &s.fit);
        for (speed, rate) in loops {
            let t0 = turn_trim(&m, &fit.w0, &fit.w, speed, rate)?;
            let t3 = turn_trim_with_3_10(&m, &t0)?;
            let (lp, orbit, _) = turn_loop_map_at_trim(&m, &t3, SEED, false)?;
            let tag = if rate == 0.0 {
                format!("cruise {speed} m/s, {f} Hz")
            } else {
                format!("turn V = {speed} m/s, Ω = {rate} rad/s, {f} Hz")
            };
            regimes.push(Regime {
                tag,
                period: m.period(),
                judged: super::averaging::judge(&lp, &orbit)?,
                radius: (rate != 0.0).then(|| t0.radius()),
                rate,
            });
        }
    }
    let k = regimes
        .iter()
        .map(|r| r.judged.derived() / r.period)
        .fold(0.0, f64::max);
    let (mut law, mut law_err, mut claim, mut claim_err) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut second, mut second_err) = (0.0f64, 0.0f64);
    for r in &regimes {
        let j = &r.judged;
        let err = j.measured_error + j.predicted_error;
        let kt = k * r.period;
        if j.offset() / kt > law {
            (law, law_err) = (j.offset() / kt, err / kt);
        }
        let bound = j.design_defect.norm() + kt;
        if j.miss() / bound > claim {
            (claim, claim_err) = (j.miss() / bound, err / bound);
        }
        if r.period > 1.0 / 200.0 && j.beyond_second() / j.second.norm() > second {
            (second, second_err) = (j.beyond_second() / j.second.norm(), err / j.second.norm());
        }
        let tag = &r.tag;
        let speed = j.commanded.norm();
        e = e
            .figure(format!("|v̄ − v*|/|v*| ({tag})"), j.miss() / speed)
            .figure(format!("|v̄ − z̄|, measured offset ({tag}), m/s"), j.offset())
            .figure(
                format!("|z̄ − v*|, design model's defect ({tag}), m/s"),
                j.design_defect.norm(),
            )
            .figure(format!("|δ₁| ({tag}), m/s"), j.first.norm())
            .figure(format!("|δ₂| ({tag}), m/s"), j.second.norm())
            .figure(
                format!("|v̄ − z̄ − δ₁|/|v̄ − z̄| ({tag})"),
                (j.measured - j.commanded - j.design_defect - j.first).norm() / j.offset(),
            )
            .diagnostic(format!("|v̄ − z̄ − δ₁ − δ₂|, m/s ({tag})"), j.beyond_second())
            .figure(
                format!("(|z̄ − v*| + kT)/|v*| ({tag})"),
                (j.design_defect.norm() + k * r.period) / speed,
            )
            .figure(
                format!("velocity ripple, sampled max |v − v̄| ({tag}), m/s"),
                j.ripple,
            )
            .diagnostic(format!("error of v̄ ({tag}), m/s"), j.measured_error)
            .diagnostic(
                format!("quadrature error of the prediction ({tag})"),
                j.predicted_error,
            );
        if let Some(rc) = r.radius {
            let flown = j.measured[0].hypot(j.measured[1]) / r.rate;
            e = e
                .figure(format!("radius flown ({tag}), m"), flown)
                .figure(format!("(V/Ω − r)/(V/Ω) ({tag})"), (rc - flown) / rc);
        }
    }
    // The first-order term's order over the three periods, beside the measured offset's.
    let mut orders = Vec::new();
    for (i, (speed, rate)) in loops.iter().enumerate() {
        let pick = |g: &dyn Fn(&super::averaging::Judged) -> f64| -> Vec<f64> {
            (0..freqs.len())
                .map(|fi| g(&regimes[fi * loops.len() + i].judged))
                .collect()
        };
        let ts: Vec<f64> = freqs.iter().map(|f| 1.0 / f).collect();
        let fm = fit_power_law(&ts, &pick(&|j| j.offset()))?;
        let fp = fit_power_law(&ts, &pick(&|j| j.first.norm()))?;
        orders.push((format!("V = {speed}, Ω = {rate}"), fm, fp));
    }
    for (tag, fm, fp) in &orders {
        e = e
            .figure(format!("order in T of |v̄ − z̄| ({tag})"), fm.order)
            .figure(format!("order in T of |δ₁| ({tag})"), fp.order)
            .figure(
                format!("its standard error, |δ₁| ({tag})"),
                fp.order_std_error,
            );
    }
    Ok(e
        .figure("k derived: max over the regimes of (|δ₁| + |δ₂|)/T, (m/s)/s", k)
        .figure("kT at 150 Hz, m/s", k / 150.0)
        .figure("largest |v̄ − z̄ − δ₁ − δ₂|/|δ₂| (150 Hz)", second)
        .figure("largest |v̄ − z̄|/(kT)", law)
        .figure("largest |v̄ − v*|/(|z̄ − v*| + kT)", claim)
        .at_most(
            "the offset is the first-order averaging term to its second order: what δ₁ + δ₂ leaves of |v̄ − z̄| is below |δ₂|, in every regime at 150 Hz (largest ratio; at 300 and 600 Hz |δ₂| is below the orbit's error)",
            "the derivation (flight_control::averaging): v̄ − z̄ = δ₁ + δ₂ + O(T³), so a right δ₂ leaves less than itself",
            second,
            1.0,
        )
        .error(second_err, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error (2048 against 1024 cells), over |δ₂|")
        .at_most(
            "Theorem 4.3.1's size law with k derived: |v̄ − z̄| ≤ kT in every regime (largest ratio)",
            "Theorem 4.3.1 (Theorem 4.4.2 / Lemma 4.4.1 with ε = 0); k from the first order plus its second-order estimate, the largest over the twelve regimes, no measured offset in it",
            law,
            1.0,
        )
        .error(law_err, "the orbit's fixed-point error, the mean's change when shot ten times tighter, and the prediction's quadrature error, over kT")
        .at_most(
            "(5.26) flies v* (the turn its circle) to the averaging distance: |v̄ − v*| ≤ |z̄ − v*| + kT in every regime (largest ratio)",
            "§5.2: 'stabilizes the insect motion to a straight trajectory with constant velocity', designed at v*; Theorem 4.3.1's kT with k derived, plus z̄ − v*, the design model's own defect at the trim (computed, not an averaging effect); the thesis states no tolerance",
            claim,
            1.0,
        )
        .error(claim_err, "as above, over the bound")
        .erratum("E35"))
}
