//! Biomimetic wing kinematics, eqs. (5.8)–(5.14).
//!
//! `φ(t; v) = g_φ(t) + γ g_γ(t) + ρ g_ρ(t)` (stroke angle, (5.8)) and
//! `ϕ(t; v) = g_ϕ(t) + β g_β(t)` (rotation angle, `ϕ = 90° − α`, (5.9)), with
//! `g_φ = (π/3) cos(2πt/T)`, `g_ϕ = (π/4) sin(2πt/T)`,
//! `g_γ = g_β = (π/15) sin³(πt/T)` on `[0, T)` extended periodically, `g_ρ = π/15`.
//! `v = (γ_r, γ_l, β_r, β_l, ρ_r, ρ_l)` (5.14).
//!
//! Conventions: the stroke angle is measured in the stroke plane from the
//! lateral axis, for both wings (mirror symmetry), with the sign
//! `σ_φ = Morphology::stroke_sign`: the centre of pressure is at
//! `r̂₂R(σ_φ sin φ, ±cos φ, 0)`. The crate's default `σ_φ = −1` measures `φ` toward
//! the **tail** (see `mfi::morphology` for why); `σ_φ = +1`, toward the head, is
//! the reading of the positions printed under (3.16)–(3.17). These functions
//! give the angles only; the sign enters where the angles become vectors
//! (`aero::wing_axes`). The rotation angle is the angle of the chord from the
//! vertical; `ϕ > 0` tilts the chord toward `−e_φ`.

use nalgebra::SVector;
use std::f64::consts::PI;

/// Angles and rates of one wing at one instant, rad and rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingState {
    /// Stroke angle `φ`.
    pub stroke: f64,
    /// Its rate `φ̇`.
    pub stroke_rate: f64,
    /// Rotation angle `ϕ = 90° − α` (nominal).
    pub rotation: f64,
    /// Its rate `ϕ̇`.
    pub rotation_rate: f64,
}

/// Kinematic parameters of one wing: amplitude `γ`, rotation timing `β`, offset `ρ`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingParams {
    /// `γ`: the weight of `g_γ` in the stroke angle (5.8).
    pub gamma: f64,
    /// `β`: the weight of `g_β` in the rotation angle (5.9).
    pub beta: f64,
    /// `ρ`: the weight of the stroke offset `g_ρ = π/15` (5.8).
    pub rho: f64,
}

/// Splits `v = (γ_r, γ_l, β_r, β_l, ρ_r, ρ_l)` into (right, left).
pub fn split(v: &SVector<f64, 6>) -> (WingParams, WingParams) {
    (
        WingParams {
            gamma: v[0],
            beta: v[2],
            rho: v[4],
        },
        WingParams {
            gamma: v[1],
            beta: v[3],
            rho: v[5],
        },
    )
}

/// The parametrizing functions at one instant, shared by both wings:
/// `(sin ωt, cos ωt, g_γ, ġ_γ, g̈_γ)` with `ω = 2π/T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    sn: f64,
    cs: f64,
    g: f64,
    gd: f64,
    gdd: f64,
    w: f64,
}

/// The basis functions of (5.10)–(5.13) at time `t`.
///
/// One `sin_cos` serves all of them: with `s = frac(t/T)`, `a = sin πs`, `b = cos πs`,
/// `sin 2πs = 2ab`, `cos 2πs = 1 − 2a²`, `g_γ = (π/15)a³`, `ġ_γ = (π/15)(3π/T)a²b`,
/// `g̈_γ = (π/15)(π/T)²(6ab² − 3a³)`.
pub fn basis(t: f64, period: f64) -> Basis {
    let s = phase(t / period);
    let (a, b) = libm::sincos(PI * s);
    let (k, pi_t) = (PI / 15.0, PI / period);
    Basis {
        sn: 2.0 * a * b,
        cs: 1.0 - 2.0 * a * a,
        g: k * a * a * a,
        gd: k * 3.0 * pi_t * a * a * b,
        gdd: k * pi_t * pi_t * (6.0 * a * b * b - 3.0 * a * a * a),
        w: 2.0 * PI / period,
    }
}

/// Rates and their derivatives at phase `s` (one `sin_cos`): what a root search
/// on the kinks needs. Derivatives are with respect to the phase `s = t/T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Jet {
    /// `φ̇` and `dφ̇/ds = T φ̈`.
    pub stroke_rate: (f64, f64),
    /// `ϕ` and `dϕ/ds = T ϕ̇`.
    pub rotation: (f64, f64),
    /// `ϕ̇` and `dϕ̇/ds = T ϕ̈`.
    pub rotation_rate: (f64, f64),
}

/// `frac(s)`, without the cost of `fmod` when `s` is already in `[0, 1)` (the hot case).
fn phase(s: f64) -> f64 {
    if (0.0..1.0).contains(&s) {
        s
    } else {
        s.rem_euclid(1.0)
    }
}

/// [`Jet`] of a wing at phase `s`, period `T`, from [`basis`].
pub(crate) fn jet(s: f64, period: f64, p: &WingParams) -> Jet {
    let b = basis(s * period, period);
    let w = wing_state_at(&b, p);
    let (stroke_acc, rotation_acc) = wing_accelerations_at(&b, p);
    Jet {
        stroke_rate: (w.stroke_rate, period * stroke_acc),
        rotation: (w.rotation, period * w.rotation_rate),
        rotation_rate: (w.rotation_rate, period * rotation_acc),
    }
}

/// The wing's angles at time `t` for parameters `p`, wingbeat period `T` (5.8)–(5.13).
pub fn wing_state(t: f64, period: f64, p: &WingParams) -> WingState {
    wing_state_at(&basis(t, period), p)
}

/// [`wing_state`] from precomputed basis functions.
pub fn wing_state_at(b: &Basis, p: &WingParams) -> WingState {
    let Basis {
        sn, cs, g, gd, w, ..
    } = *b;
    WingState {
        stroke: PI / 3.0 * cs + p.gamma * g + p.rho * PI / 15.0,
        stroke_rate: -PI / 3.0 * w * sn + p.gamma * gd,
        rotation: PI / 4.0 * sn + p.beta * g,
        rotation_rate: PI / 4.0 * w * cs + p.beta * gd,
    }
}

/// `u = g₀(t) + G(t) v` as `(φ_r, φ_l, ϕ_r, ϕ_l)`, eq. (5.14).
pub fn inputs(t: f64, period: f64, v: &SVector<f64, 6>) -> SVector<f64, 4> {
    let (r, l) = split(v);
    let (wr, wl) = (wing_state(t, period, &r), wing_state(t, period, &l));
    SVector::<f64, 4>::new(wr.stroke, wl.stroke, wr.rotation, wl.rotation)
}

/// Second derivatives `(φ̈, ϕ̈)` of the kinematics at time `t` (for the actuator
/// feedforward (5.27)/(5.30)).
pub fn wing_accelerations(t: f64, period: f64, p: &WingParams) -> (f64, f64) {
    wing_accelerations_at(&basis(t, period), p)
}

/// [`wing_accelerations`] from precomputed basis functions.
pub fn wing_accelerations_at(b: &Basis, p: &WingParams) -> (f64, f64) {
    let w2 = b.w * b.w;
    (
        -PI / 3.0 * w2 * b.cs + p.gamma * b.gdd,
        -PI / 4.0 * w2 * b.sn + p.beta * b.gdd,
    )
}
