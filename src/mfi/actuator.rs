//! Thorax actuators, (3.21) and (5.27)–(5.31): each wing angle is a stable second-order
//! system driven by an actuator torque, `J ü + (Jω₀/Q) u̇ + Jω₀² u = V`, for the four
//! angles `u = (φ_r, φ_l, ϕ_r, ϕ_l)` (decoupled: the thesis designs the thorax "almost
//! decoupled at all frequencies").
//!
//! Assumed (the thesis gives only Q = 3 at f₀ = 150 Hz and the 10 µN·m limit):
//! `J = 4e-12 kg·m²` per angle (a 0.1 mg wing of 11 mm, `m_w R²/3`, plus transmission),
//! so the nominal stroke needs about 1.2 µN·m at resonance.
//!
//! The feedforward (5.30) `V = q(t) + Q(t)v = J(g̈ + (ω₀/Q)ġ + ω₀²g)` with `g = g(v, t)`
//! makes the kinematics the actuators' steady state `h_T(v, t)` (Lemma 4.4.1).

use super::body::{EulerTrig, rigid_body_rhs_with};
use super::control::HoverLoop;
use super::kinematics::{
    WingParams, WingState, basis, split, wing_accelerations_at, wing_state, wing_state_at,
};
use super::morphology::Morphology;
use super::wrench::{wrench_at, wrench_from_states};
use crate::model::{PeriodicField, VectorField};
use nalgebra::{SVector, Vector3};

/// Thorax parameters, the same for the four angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thorax {
    /// Resonant frequency ω₀, rad/s.
    pub omega0: f64,
    /// Quality factor Q.
    pub q: f64,
    /// Effective inertia per angle J, kg·m².
    pub inertia: f64,
    /// Actuator torque limit, N·m (10 µN·m, §3.3.3).
    pub torque_limit: f64,
}

impl Thorax {
    /// Q = 3 at 150 Hz, J = 4e-12 kg·m², 10 µN·m.
    pub fn blowfly() -> Self {
        Self {
            omega0: 2.0 * std::f64::consts::PI * 150.0,
            q: 3.0,
            inertia: 4e-12,
            torque_limit: 10e-6,
        }
    }

    /// The torque that makes `(u, u̇, ü)` a solution, (5.27).
    pub fn torque(&self, u: f64, du: f64, ddu: f64) -> f64 {
        self.inertia * (ddu + self.omega0 / self.q * du + self.omega0 * self.omega0 * u)
    }

    /// `ü` under torque `V`.
    pub fn acceleration(&self, u: f64, du: f64, v: f64) -> f64 {
        v / self.inertia - self.omega0 / self.q * du - self.omega0 * self.omega0 * u
    }
}

/// Hover with actuator dynamics: state `(x ∈ R¹², u ∈ R⁴, u̇ ∈ R⁴)`, `u = (φ_r, φ_l, ϕ_r, ϕ_l)`.
/// The torques are the feedforward (5.31) of the commanded kinematics at `v = clip(−K x̃)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatedHover {
    /// The hover loop (insect, gain `K`, heading) whose kinematics are commanded.
    pub hover: HoverLoop,
    /// The thorax actuators (5.29)–(5.31) that drive the wings.
    pub thorax: Thorax,
}

impl ActuatedHover {
    /// The four torques at time `t` and body state `x`.
    pub fn torques(&self, t: f64, x: &SVector<f64, 12>) -> [f64; 4] {
        feedforward(
            &self.thorax,
            self.hover.morphology.period(),
            &self.hover.command(x),
            t,
        )
    }

    /// The state with the actuators on their steady state for the body state `x` at `t`.
    pub fn on_steady_state(&self, t: f64, x: &SVector<f64, 12>) -> SVector<f64, 20> {
        let period = self.hover.morphology.period();
        let (pr, pl): (WingParams, WingParams) = split(&self.hover.command(x));
        let (wr, wl) = (wing_state(t, period, &pr), wing_state(t, period, &pl));
        let mut s = SVector::<f64, 20>::zeros();
        s.fixed_rows_mut::<12>(0).copy_from(x);
        let u = [wr.stroke, wl.stroke, wr.rotation, wl.rotation];
        let du = [
            wr.stroke_rate,
            wl.stroke_rate,
            wr.rotation_rate,
            wl.rotation_rate,
        ];
        for i in 0..4 {
            s[12 + i] = u[i];
            s[16 + i] = du[i];
        }
        s
    }
}

impl VectorField<20> for ActuatedHover {
    fn eval(&self, t: f64, s: &SVector<f64, 20>) -> SVector<f64, 20> {
        let x = SVector::<f64, 12>::from_fn(|i, _| s[i]);
        actuated_rhs(
            &self.hover.morphology,
            &self.thorax,
            &self.torques(t, &x),
            s,
        )
    }
}

/// The rigid body under the wrench of the actuators' angles and rates, and the
/// actuators under the torques `tq`: state `(x, u, u̇)` as in [`ActuatedHover`].
/// The wings' states `(right, left)` from the actuator block of a state vector:
/// `(φ_r, φ_l, ϕ_r, ϕ_l)` at indices 12–15 and their rates at 16–19 (the 20-state actuated
/// insect, and the first 20 states of [`WrenchDefect`]'s 26).
fn wing_states(s: &[f64]) -> (WingState, WingState) {
    (
        WingState {
            stroke: s[12],
            stroke_rate: s[16],
            rotation: s[14],
            rotation_rate: s[18],
        },
        WingState {
            stroke: s[13],
            stroke_rate: s[17],
            rotation: s[15],
            rotation_rate: s[19],
        },
    )
}

fn actuated_rhs(
    m: &Morphology,
    thorax: &Thorax,
    tq: &[f64; 4],
    s: &SVector<f64, 20>,
) -> SVector<f64, 20> {
    let x = SVector::<f64, 12>::from_fn(|i, _| s[i]);
    let trig = EulerTrig::new(&Vector3::new(x[6], x[7], x[8]));
    let r = trig.rotation();
    let v_body = r.transpose() * Vector3::new(x[3], x[4], x[5]);
    let (right, left) = wing_states(s.as_slice());
    let w = wrench_from_states(m, &right, &left, &v_body);
    let dx = rigid_body_rhs_with(m, &x, &w, &trig, &r);
    let mut out = SVector::<f64, 20>::zeros();
    out.fixed_rows_mut::<12>(0).copy_from(&dx);
    for i in 0..4 {
        out[12 + i] = s[16 + i];
        out[16 + i] = thorax.acceleration(s[12 + i], s[16 + i], tq[i]);
    }
    out
}

/// The feedforward torques (5.31) of kinematic parameters `v` at time `t`.
fn feedforward(thorax: &Thorax, period: f64, v: &SVector<f64, 6>, t: f64) -> [f64; 4] {
    let (pr, pl) = split(v);
    // One basis for both wings, angles and accelerations (a right-hand-side hot path).
    let b = basis(t, period);
    let mut out = [0.0; 4];
    for (k, p) in [pr, pl].iter().enumerate() {
        let w = wing_state_at(&b, p);
        let (sdd, rdd) = wing_accelerations_at(&b, p);
        out[k] = thorax.torque(w.stroke, w.stroke_rate, sdd);
        out[2 + k] = thorax.torque(w.rotation, w.rotation_rate, rdd);
    }
    out
}

/// The actuated insect with the kinematic parameters `v` held (one wingbeat of the
/// wingbeat-by-wingbeat loop): torques (5.31) of `g(v, t)` for the fixed `v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatedHeld {
    /// The insect.
    pub morphology: Morphology,
    /// The thorax actuators (5.29)–(5.31).
    pub thorax: Thorax,
    /// The kinematic parameters `v = (γ_r, γ_l, β_r, β_l, ρ_r, ρ_l)` (5.14), held.
    pub v: SVector<f64, 6>,
}

impl VectorField<20> for ActuatedHeld {
    fn eval(&self, t: f64, s: &SVector<f64, 20>) -> SVector<f64, 20> {
        let tq = feedforward(&self.thorax, self.morphology.period(), &self.v, t);
        actuated_rhs(&self.morphology, &self.thorax, &tq, s)
    }
}

impl PeriodicField<20> for ActuatedHeld {
    fn period(&self) -> f64 {
        self.morphology.period()
    }
}

impl PeriodicField<20> for ActuatedHover {
    fn period(&self) -> f64 {
        self.hover.morphology.period()
    }
}

/// The actuators' filtering defect along a hover loop: state `(x ∈ R¹², u ∈ R⁴, u̇ ∈ R⁴,
/// I ∈ R⁶)`. The actuators are driven by the feedforward (5.31) of `v = clip(−K x̃)`, as in
/// [`ActuatedHover`]; `I` integrates `w(u, u̇) − w(g(v, t), ġ(v, t))`, the body wrench of
/// the wings the actuators produce minus that of the commanded kinematics (body frame,
/// N and N·m, both with the body's velocity (3.10)). With `actuated_body` false the body
/// flies the commanded kinematics (the actuator-free loop [`HoverLoop`]) and the
/// actuators only observe it; with it true the body flies the actuators' wings
/// ([`ActuatedHover`]). Over a wingbeat of a periodic orbit, `ΔI/T` is the mean wrench
/// the actuators' lag adds: Lemma 4.4.1's `εp̄` term, the part of the offset that is O(ε).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchDefect {
    /// The actuated loop (hover loop and thorax).
    pub loop_: ActuatedHover,
    /// Whether the body flies the actuators' wings (true) or the commanded ones (false).
    pub actuated_body: bool,
}

impl WrenchDefect {
    /// The start `(x, steady state of the actuators for x at t, I = 0)`.
    pub fn start(&self, t: f64, x: &SVector<f64, 12>) -> SVector<f64, 26> {
        let s = self.loop_.on_steady_state(t, x);
        SVector::<f64, 26>::from_fn(|i, _| if i < 20 { s[i] } else { 0.0 })
    }
}

impl VectorField<26> for WrenchDefect {
    fn eval(&self, t: f64, s: &SVector<f64, 26>) -> SVector<f64, 26> {
        let m = &self.loop_.hover.morphology;
        let x = SVector::<f64, 12>::from_fn(|i, _| s[i]);
        let trig = EulerTrig::new(&Vector3::new(x[6], x[7], x[8]));
        let r = trig.rotation();
        let v_body = r.transpose() * Vector3::new(x[3], x[4], x[5]);
        let (right, left) = wing_states(s.as_slice());
        let actual = wrench_from_states(m, &right, &left, &v_body);
        let commanded = wrench_at(m, &self.loop_.hover.command(&x), t, &v_body);
        let w = if self.actuated_body {
            actual
        } else {
            commanded
        };
        let dx = rigid_body_rhs_with(m, &x, &w, &trig, &r);
        let tq = self.loop_.torques(t, &x);
        let mut out = SVector::<f64, 26>::zeros();
        out.fixed_rows_mut::<12>(0).copy_from(&dx);
        for i in 0..4 {
            out[12 + i] = s[16 + i];
            out[16 + i] = self.loop_.thorax.acceleration(s[12 + i], s[16 + i], tq[i]);
        }
        for i in 0..6 {
            out[20 + i] = actual[i] - commanded[i];
        }
        out
    }
}

impl PeriodicField<26> for WrenchDefect {
    fn period(&self) -> f64 {
        self.loop_.hover.morphology.period()
    }
}
