//! §5.3's reason for the actuators' steady state (erratum E34): "for `g(v, t) = q(t) + Q(t)v`
//! the corresponding steady state solution of the fast system (5.28) is
//! `u = h_T(v, t) = g(t) + G(t)v`, since `dh_T(v, t)/dt = q(t) + Q(t)v`".
//!
//! The fast system (5.28) is second order, `M ü + B u̇ + K u = V`, and (5.30) defines
//! `q + Qv = M(g̈ + G̈v) + B(ġ + Ġv) + K(g + Gv)`: so `h_T = g + Gv` solves it, which is the
//! reason (the conclusion is right, and the stable system has one periodic steady state). The
//! printed reason `dh_T/dt = q + Qv` equates a rate (rad/s) with a voltage (here a torque,
//! N·m): scaling `M, B, K` by 2 doubles `q + Qv` and leaves `h_T` unchanged. At `v = 0` the
//! kinematics are pure harmonics at the resonance `ω₀` (150 Hz), where `M g̈ + K g = 0`, so
//! `q = B ġ` and the printed relation holds up to the constant `B`; with `v ≠ 0` (the
//! `sin³` terms carry a third harmonic) it is not even proportional.
//!
//! Thorax of `crate::mfi::actuator::Thorax` (per angle `M = J`, `B = Jω₀/Q`, `K = Jω₀²`),
//! angles in rad, torques in N·m, time in s.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::actuator::Thorax;
use crate::mfi::kinematics::{split, wing_accelerations, wing_state};
use nalgebra::SVector;

/// Samples per wingbeat of the RK4 integration of the actuators.
const STEPS: usize = 4000;

/// `(h, ḣ, V)` of the four angles `(φ_r, φ_l, ϕ_r, ϕ_l)` at time `t`: the commanded
/// kinematics and the feedforward (5.30) `V = J(g̈ + (ω₀/Q)ġ + ω₀²g)`.
fn command(th: &Thorax, period: f64, v: &SVector<f64, 6>, t: f64) -> [(f64, f64, f64); 4] {
    let (pr, pl) = split(v);
    let mut out = [(0.0, 0.0, 0.0); 4];
    for (k, p) in [pr, pl].iter().enumerate() {
        let w = wing_state(t, period, p);
        let (sdd, rdd) = wing_accelerations(t, period, p);
        out[k] = (
            w.stroke,
            w.stroke_rate,
            th.torque(w.stroke, w.stroke_rate, sdd),
        );
        out[2 + k] = (
            w.rotation,
            w.rotation_rate,
            th.torque(w.rotation, w.rotation_rate, rdd),
        );
    }
    out
}

/// The actuators driven by the feedforward from rest for `beats` wingbeats (classical RK4,
/// `STEPS` per wingbeat); over the last wingbeat, `sup|u − h_T|/sup|h_T|`.
fn steady_state_miss(th: &Thorax, period: f64, v: &SVector<f64, 6>, beats: usize) -> f64 {
    let dt = period / STEPS as f64;
    let mut s = [[0.0f64; 2]; 4];
    let (mut miss, mut size) = (0.0f64, 0.0f64);
    let rhs = |t: f64, s: &[[f64; 2]; 4]| {
        let c = command(th, period, v, t);
        let mut d = [[0.0; 2]; 4];
        for k in 0..4 {
            d[k] = [s[k][1], th.acceleration(s[k][0], s[k][1], c[k].2)];
        }
        d
    };
    let add = |s: &[[f64; 2]; 4], d: &[[f64; 2]; 4], h: f64| {
        let mut o = *s;
        for k in 0..4 {
            o[k][0] += h * d[k][0];
            o[k][1] += h * d[k][1];
        }
        o
    };
    for i in 0..beats * STEPS {
        let t = i as f64 * dt;
        let k1 = rhs(t, &s);
        let k2 = rhs(t + dt / 2.0, &add(&s, &k1, dt / 2.0));
        let k3 = rhs(t + dt / 2.0, &add(&s, &k2, dt / 2.0));
        let k4 = rhs(t + dt, &add(&s, &k3, dt));
        for k in 0..4 {
            for j in 0..2 {
                s[k][j] += dt / 6.0 * (k1[k][j] + 2.0 * k2[k][j] + 2.0 * k3[k][j] + k4[k][j]);
            }
        }
        if i + 1 > (beats - 1) * STEPS {
            let c = command(th, period, v, t + dt);
            for k in 0..4 {
                miss = miss.max((s[k][0] - c[k].0).abs());
                size = size.max(c[k].0.abs());
            }
        }
    }
    miss / size
}

/// Over a wingbeat: `‖ḣ − cV‖/‖ḣ‖` with the least-squares constant `c` (all four angles),
/// and `c`.
fn proportionality(th: &Thorax, period: f64, v: &SVector<f64, 6>) -> (f64, f64) {
    let n = 2048;
    let (mut hv, mut vv, mut hh) = (0.0, 0.0, 0.0);
    let mut pts = Vec::with_capacity(4 * n);
    for i in 0..n {
        for (_, hd, vt) in command(th, period, v, period * i as f64 / n as f64) {
            hv += hd * vt;
            vv += vt * vt;
            hh += hd * hd;
            pts.push((hd, vt));
        }
    }
    let c = hv / vv;
    let res: f64 = pts.iter().map(|(hd, vt)| (hd - c * vt).powi(2)).sum();
    ((res / hh).sqrt(), c)
}

/// `eq-5.30/steady-state-reason` (E34).
pub fn steady_state_reason() -> Result<Evidence, Error> {
    let period = crate::mfi::morphology::Morphology::blowfly()?.period();
    let asym = SVector::<f64, 6>::from([0.3, -0.2, 0.4, -0.1, 0.2, 0.1]);
    let mut e = Evidence::new(
        "eq-5.30/steady-state-reason",
        "§5.3: under V = q + Qv (5.30) the actuators' steady state is h_T = g + Gv, because h_T solves M ḧ + B ḣ + K h = q + Qv (right), not because dh_T/dt = q + Qv (printed): that relation changes with the thorax's scale while h_T does not, and with v ≠ 0 ḣ_T is not even proportional to q + Qv",
    )
    .reading("thorax of crate::mfi::actuator (J = 4e-12 kg·m², ω₀ = 2π·150 rad/s) at Q = 3 and Q = 10, and with J doubled; RK4 from rest, 4000 steps per wingbeat, 100 wingbeats, the miss over the last; v = 0 and v = (0.3, −0.2, 0.4, −0.1, 0.2, 0.1)");
    let (mut worst_ss, mut worst_scale, mut worst_zero, mut least_asym) =
        (0.0f64, 0.0f64, 0.0f64, f64::INFINITY);
    for q in [3.0, 10.0] {
        let th = Thorax {
            q,
            ..Thorax::blowfly()
        };
        let th2 = Thorax {
            inertia: 2.0 * th.inertia,
            ..th
        };
        for (name, v) in [("v = 0", SVector::<f64, 6>::zeros()), ("v ≠ 0", asym)] {
            let tag = format!("Q = {q}, {name}");
            let (m1, m2) = (
                steady_state_miss(&th, period, &v, 100),
                steady_state_miss(&th2, period, &v, 100),
            );
            worst_ss = worst_ss.max(m1).max(m2);
            // q + Qv at 2J against J, at a few instants.
            for i in 0..16 {
                let t = period * i as f64 / 16.0;
                let (a, b) = (command(&th, period, &v, t), command(&th2, period, &v, t));
                for k in 0..4 {
                    if a[k].2.abs() > 0.0 {
                        worst_scale = worst_scale.max((b[k].2 / a[k].2 - 2.0).abs());
                    }
                }
            }
            let (res, c) = proportionality(&th, period, &v);
            if name == "v = 0" {
                worst_zero = worst_zero.max(res);
            } else {
                least_asym = least_asym.min(res);
            }
            e = e
                .figure_with_floor(
                    format!("sup|u − h_T|/sup|h_T|, last wingbeat ({tag})"),
                    m1,
                    1e-9,
                )
                .figure_with_floor(
                    format!("sup|u − h_T|/sup|h_T|, J doubled ({tag})"),
                    m2,
                    1e-9,
                )
                .figure_with_floor(format!("‖ḣ_T − c(q + Qv)‖/‖ḣ_T‖ ({tag})"), res, 1e-12)
                .figure(format!("least-squares c, rad/(N·m·s) ({tag})"), c);
        }
    }
    Ok(e
        .at_most(
            "the actuators settle on h_T = g + Gv (M ḧ + B ḣ + K h = q + Qv): sup|u − h_T| ≤ 1e-8 sup|h_T| over the 100th wingbeat, every Q, v and J",
            "(5.28)–(5.30): a stable linear system has one periodic steady state; the transient e^{−ω₀t/2Q} is below 1e-13 after 100 wingbeats at Q = 10, RK4's error (3ω₀Δt)⁴ ≈ 5e-10 at the third harmonic",
            worst_ss,
            1e-8,
        )
        .demonstration()
        .at_most(
            "doubling the thorax's J doubles q + Qv (to 1e-12 relative) while h_T is the same: dh_T/dt = q + Qv cannot hold at both scales; an erratum must be seen",
            "(5.30): q + Qv = J(g̈ + (ω₀/Q)ġ + ω₀²g) is linear in J; h_T = g + Gv does not depend on it",
            worst_scale,
            1e-12,
        )
        .demonstration()
        .at_most(
            "v = 0, at resonance: ḣ_T = c(q + Qv) to 1e-9 (the printed relation holds up to the constant c = Q/(Jω₀))",
            "g₀ is a harmonic at ω₀: J(g̈ + ω₀²g) = 0, so q = (Jω₀/Q)ġ",
            worst_zero,
            1e-9,
        )
        .demonstration()
        .above(
            "v ≠ 0: ḣ_T is not proportional to q + Qv: least-squares residual > 1 %",
            "the sin³ terms of (5.12) carry a third harmonic, where J(g̈ + ω₀²g) ≠ 0",
            least_asym,
            1e-2,
        )
        .demonstration()
        .erratum("E34"))
}
