//! Rigid-body dynamics with ZYX Euler angles: (3.13), (3.14), (3.18), (5.1)–(5.2).
//!
//! `R(Θ) = e^{ẑψ} e^{ŷθ} e^{x̂φ}` with `Θ = (φ roll, θ pitch, ψ yaw)`; the body
//! angular velocity is `ω^b = W(Θ) Θ̇` with
//! `W = [[1, 0, −s_θ], [0, c_φ, s_φ c_θ], [0, −s_φ, c_φ c_θ]]`.
//! The thesis prints `W` with `ψ` in place of `φ` (erratum E6); the check
//! `eq-5.2/W` compares both with `ω̂ = RᵀṘ` by finite differences.
//!
//! State `x = (p, ṗ, Θ, Θ̇) ∈ R¹²` (world position and velocity, Euler angles and rates).
//! `p̈ = −(b/m) ṗ + g + (1/m) R f_a^b` with `g = (0, 0, −g)` (gravity points down:
//! the thesis's `f_g^b = Rᵀ(0, 0, mg)` has the sign of an upward force, erratum E8);
//! `Θ̈ = (IW)⁻¹[τ_a^b − WΘ̇ × IWΘ̇ − IẆΘ̇]`.

use super::morphology::Morphology;
use super::wrench::wrench_at;
use crate::model::{PeriodicField, VectorField};
use crate::numerics::integrate::IntegratorOptions;
use crate::numerics::periodic_orbit::ShootingOptions;
use nalgebra::{Matrix3, SVector, Vector3};

/// The sines and cosines of the Euler angles, computed once per right-hand side
/// and shared by `R`, `W`, `Ẇ` and `W⁻¹`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerTrig {
    sf: f64,
    cf: f64,
    st: f64,
    ct: f64,
    sp: f64,
    cp: f64,
}

impl EulerTrig {
    /// The sines and cosines of the Euler angles `(roll, pitch, yaw)` (rad).
    pub fn new(euler: &Vector3<f64>) -> Self {
        let (sf, cf) = libm::sincos(euler[0]);
        let (st, ct) = libm::sincos(euler[1]);
        let (sp, cp) = libm::sincos(euler[2]);
        Self {
            sf,
            cf,
            st,
            ct,
            sp,
            cp,
        }
    }

    /// `R(Θ) = R_z(ψ) R_y(θ) R_x(φ)`, (5.2).
    pub fn rotation(&self) -> Matrix3<f64> {
        let (sf, cf, st, ct) = (self.sf, self.cf, self.st, self.ct);
        let (sp, cp) = (self.sp, self.cp);
        Matrix3::new(
            ct * cp,
            sf * st * cp - cf * sp,
            cf * st * cp + sf * sp,
            ct * sp,
            sf * st * sp + cf * cp,
            cf * st * sp - sf * cp,
            -st,
            sf * ct,
            cf * ct,
        )
    }

    /// `W(Θ)` with `ω^b = W Θ̇` (corrected, E6).
    pub fn body_rate(&self) -> Matrix3<f64> {
        let Self { sf, cf, st, ct, .. } = *self;
        Matrix3::new(1.0, 0.0, -st, 0.0, cf, sf * ct, 0.0, -sf, cf * ct)
    }

    /// `Ẇ(Θ, Θ̇)`.
    pub fn body_rate_dot(&self, rate: &Vector3<f64>) -> Matrix3<f64> {
        let Self { sf, cf, st, ct, .. } = *self;
        let (fd, td) = (rate[0], rate[1]);
        Matrix3::new(
            0.0,
            0.0,
            -ct * td,
            0.0,
            -sf * fd,
            cf * ct * fd - sf * st * td,
            0.0,
            -cf * fd,
            -sf * ct * fd - cf * st * td,
        )
    }

    /// `W(Θ)⁻¹` in closed form (ZYX: singular at `θ = ±π/2`).
    pub fn euler_rate(&self) -> Matrix3<f64> {
        let Self { sf, cf, st, ct, .. } = *self;
        let (tt, sec) = (st / ct, 1.0 / ct);
        Matrix3::new(1.0, sf * tt, cf * tt, 0.0, cf, -sf, 0.0, sf * sec, cf * sec)
    }
}

/// `R(Θ) = R_z(ψ) R_y(θ) R_x(φ)`, as printed in (5.2).
pub fn rotation(euler: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(euler).rotation()
}

/// `W(Θ)` with `ω^b = W Θ̇` (corrected).
pub fn euler_to_body_rate(euler: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(euler).body_rate()
}

/// `W(Θ)` exactly as printed in (5.2) (with `ψ` where `φ` belongs).
pub fn euler_to_body_rate_printed(euler: &Vector3<f64>) -> Matrix3<f64> {
    let (st, ct) = euler[1].sin_cos();
    let (sp, cp) = euler[2].sin_cos();
    Matrix3::new(1.0, 0.0, -st, 0.0, cp, sp * ct, 0.0, -sp, cp * ct)
}

/// `Ẇ(Θ, Θ̇)`.
pub fn euler_to_body_rate_dot(euler: &Vector3<f64>, rate: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(euler).body_rate_dot(rate)
}

/// `ω̂ → ω` (the vee map).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// `W(Θ)⁻¹` in closed form (ZYX: singular at `θ = ±π/2`).
pub fn body_rate_to_euler(euler: &Vector3<f64>) -> Matrix3<f64> {
    EulerTrig::new(euler).euler_rate()
}

/// The 12-state rigid body driven by a body-frame wrench, (5.1).
pub fn rigid_body_rhs(
    m: &Morphology,
    x: &SVector<f64, 12>,
    wrench: &SVector<f64, 6>,
) -> SVector<f64, 12> {
    let trig = EulerTrig::new(&Vector3::new(x[6], x[7], x[8]));
    rigid_body_rhs_with(m, x, wrench, &trig, &trig.rotation())
}

/// As [`rigid_body_rhs`] with the Euler trigonometry and `R(Θ)` already computed.
pub fn rigid_body_rhs_with(
    m: &Morphology,
    x: &SVector<f64, 12>,
    wrench: &SVector<f64, 6>,
    trig: &EulerTrig,
    r: &Matrix3<f64>,
) -> SVector<f64, 12> {
    let vel = Vector3::new(x[3], x[4], x[5]);
    let rate = Vector3::new(x[9], x[10], x[11]);
    let f = Vector3::new(wrench[0], wrench[1], wrench[2]);
    let tau = Vector3::new(wrench[3], wrench[4], wrench[5]);
    let acc =
        -vel * (m.body_damping / m.mass) + Vector3::new(0.0, 0.0, -m.gravity) + r * f / m.mass;
    let inertia = Matrix3::from_diagonal(&Vector3::from(m.inertia));
    let w = trig.body_rate();
    let wd = trig.body_rate_dot(&rate);
    let omega = w * rate;
    let rhs = tau - omega.cross(&(inertia * omega)) - inertia * wd * rate;
    // (IW)⁻¹ = W⁻¹ I⁻¹ (I diagonal); W⁻¹ is singular at θ = ±π/2, where the
    // infinities reach the integrator, which reports a non-finite state.
    let i_inv_rhs = Vector3::new(
        rhs[0] / m.inertia[0],
        rhs[1] / m.inertia[1],
        rhs[2] / m.inertia[2],
    );
    let ddot = trig.euler_rate() * i_inv_rhs;
    let mut out = SVector::<f64, 12>::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&vel);
    out.fixed_rows_mut::<3>(3).copy_from(&acc);
    out.fixed_rows_mut::<3>(6).copy_from(&rate);
    out.fixed_rows_mut::<3>(9).copy_from(&ddot);
    out
}

/// `x' = s(x) + S(x) w(g(v, t), ġ(v, t))` (5.4): the rigid body under the instantaneous
/// wing wrench of kinematic parameters `v`, with the body's velocity in the wing forces (3.10).
/// Shared by every exact (flapping) model, open or closed loop.
pub fn flapping_rhs(
    m: &Morphology,
    v: &SVector<f64, 6>,
    t: f64,
    x: &SVector<f64, 12>,
) -> SVector<f64, 12> {
    flapping_rhs_with(m, v, t, x, true)
}

/// The one body of [`flapping_rhs`] and [`flapping_rhs_without_body_velocity`]: the
/// body's velocity in the wings' airspeed (3.10) or left out (3.9).
fn flapping_rhs_with(
    m: &Morphology,
    v: &SVector<f64, 6>,
    t: f64,
    x: &SVector<f64, 12>,
    body_velocity: bool,
) -> SVector<f64, 12> {
    let trig = EulerTrig::new(&Vector3::new(x[6], x[7], x[8]));
    let r = trig.rotation();
    let v_body = if body_velocity {
        r.transpose() * Vector3::new(x[3], x[4], x[5])
    } else {
        Vector3::zeros()
    };
    let w = wrench_at(m, v, t, &v_body);
    rigid_body_rhs_with(m, x, &w, &trig, &r)
}

/// [`flapping_rhs`] with the wing forces of (3.9): the body's velocity left out of the
/// wings' airspeed, so the wrench depends on `(g(v, t), ġ(v, t))` alone, as (5.3)–(5.6)
/// assume. Only for measuring what the body-velocity term (3.10) does
/// (`eq-5.26/cruise-body-velocity`); the crate's exact model is [`flapping_rhs`].
pub fn flapping_rhs_without_body_velocity(
    m: &Morphology,
    v: &SVector<f64, 6>,
    t: f64,
    x: &SVector<f64, 12>,
) -> SVector<f64, 12> {
    flapping_rhs_with(m, v, t, x, false)
}

/// Integrator options for the exact flapping models (5.4), open or closed loop:
/// Dop853 with `rtol = 1e-8`, `atol = 1e-10`.
///
/// Why looser than the crate's default (1e-10, 1e-12): the wing forces have kinks that
/// move with the body's velocity (3.10) — the corner of `U` at a reversal and the `C_T`
/// switch — which no fixed schedule can place, so the global error of a wingbeat
/// plateaus (near 1e-6 of the state) whatever the tolerance. Tightening from 1e-8 to
/// 1e-10 costs 805 instead of 477 evaluations per wingbeat and gains less than a factor
/// 10 in accuracy, where a smooth problem would gain ~100: `eq-5.4/integrator-plateau`
/// measures both and fails if the plateau goes away.
pub fn flapping_integrator() -> IntegratorOptions {
    IntegratorOptions {
        rtol: 1e-8,
        atol: 1e-10,
        ..IntegratorOptions::default()
    }
}

/// Shooting options for the exact flapping models: [`flapping_integrator`] and a
/// fixed-point tolerance of 1e-7, ten times above its `rtol` (the period map is
/// resolved no better than that).
pub fn flapping_shooting() -> ShootingOptions {
    ShootingOptions {
        tol: 1e-7,
        integrator: flapping_integrator(),
        ..ShootingOptions::default()
    }
}

/// The open-loop flapping insect: instantaneous wing forces (with the body's velocity,
/// (3.10)) at fixed kinematic parameters `v`. Periodic with the wingbeat period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlappingBody {
    /// The insect.
    pub morphology: Morphology,
    /// The kinematic parameters `v` (5.14), held.
    pub v: SVector<f64, 6>,
}

impl VectorField<12> for FlappingBody {
    fn eval(&self, t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        flapping_rhs(&self.morphology, &self.v, t, x)
    }
}

impl PeriodicField<12> for FlappingBody {
    fn period(&self) -> f64 {
        self.morphology.period()
    }
    /// The kinks of the wing forces (reversals and the C_T switch; see `wrench::kinks`) for this `v`,
    /// so the integrator steps to them instead of straddling them.
    fn breakpoints(&self) -> Vec<f64> {
        let (pr, pl) = super::kinematics::split(&self.v);
        let period = self.morphology.period();
        let mut k = super::wrench::kinks(period, &pr);
        k.extend(super::wrench::kinks(period, &pl));
        k.retain(|s| *s > 1e-12 && *s < 1.0 - 1e-12);
        k.sort_by(f64::total_cmp);
        k.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        k
    }
}

/// The averaged body: the same rigid body driven by the mean wrench `w̄(v)` (5.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AveragedBody {
    /// The insect.
    pub morphology: Morphology,
    /// The mean wrench `(f̄, τ̄)` (N, N·m; body frame) that drives it.
    pub mean_wrench: SVector<f64, 6>,
}

impl AveragedBody {
    /// `z̈` of (5.1) with gravity as printed, `f_g^b = Rᵀ(0, 0, +mg)`: the same balanced
    /// lift plus an upward weight, so `z̈ = z̈_corrected + 2g` (erratum E8).
    pub fn vertical_acceleration_printed_gravity(&self, x: &SVector<f64, 12>) -> f64 {
        self.eval(0.0, x)[5] + 2.0 * self.morphology.gravity
    }
}

impl VectorField<12> for AveragedBody {
    fn eval(&self, _t: f64, x: &SVector<f64, 12>) -> SVector<f64, 12> {
        rigid_body_rhs(&self.morphology, x, &self.mean_wrench)
    }
}
