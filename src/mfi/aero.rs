//! Quasi-steady aerodynamics of one wing, eqs. (3.1)–(3.12).
//!
//! Frame: the stroke plane, `x̄` toward the head, `ȳ` toward the left wing, `z̄` up.
//! For a wing on side `σ` (+1 left, −1 right) at stroke angle `φ`, with the stroke
//! sign `σ_φ` (`Morphology::stroke_sign`; the default −1 measures `φ` toward the
//! tail, +1 toward the head): span `e_r = (σ_φ sin φ, σ cos φ, 0)`, stroke direction
//! `e_φ = ∂e_r/∂φ = (σ_φ cos φ, −σ sin φ, 0)`, chord (trailing → leading edge)
//! `c = −sin ϕ e_φ + cos ϕ z̄`.
//!
//! **The angle convention, settled.** The angle of attack `α ∈ [0, π]` is the
//! geometric angle between the chord and the direction of motion `d` of the
//! centre of pressure relative to the air: `cos α = c·d`. Without body motion
//! `α = π/2 + s ϕ` with `s = sign(φ̇)`, so `α = 90° − |ϕ|` on both half-strokes
//! of the nominal motion (the wing flips at each reversal and keeps its leading
//! edge leading) and `α̇ = s ϕ̇`. An advanced or delayed flip gives `α > 90°`
//! for part of the stroke.
//!
//! Forces are built as vectors, so no sign is left to a formula:
//! - normal force (3.6)+(3.8): `F_N = ½ρA_w(C_N(α) U² + C_rot ĉ c_max α̇ U)` along
//!   the wing normal, opposing the normal component of the motion;
//! - tangential force (3.7): `F_T = ½ρA_w C_T(α) U²` along the chord, opposing the
//!   chordwise component of the motion; `C_T` is printed for `α ≤ 45°` only, and
//!   is applied to `min(α, π − α)` when the trailing edge leads;
//! - lift = vertical component, drag = component opposing `d`. For the nominal
//!   motion this is `L = F_N cos α − F_T sin α = F_N sin ϕ − F_T cos ϕ`,
//!   `D = F_N sin α + F_T cos α`, as (3.3) states for the coefficients; (3.11)–(3.12)
//!   as printed use `ϕ` for `α` and flip the sign of the `F_T` terms (erratum E9).

use super::kinematics::WingState;
use super::morphology::Morphology;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Which wing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The right wing.
    Right,
    /// The left wing.
    Left,
}

impl Side {
    /// `σ`: +1 for the left wing (at +ȳ), −1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }
}

/// `C_N(α) = 3.4 sin α` (3.2): the thesis's model ([`Coefficients::Thesis`]); the force
/// itself uses the morphology's [`Coefficients`].
///
/// [`Coefficients`]: super::coefficients::Coefficients
/// [`Coefficients::Thesis`]: super::coefficients::Coefficients::Thesis
pub fn c_n(alpha: f64) -> f64 {
    3.4 * alpha.sin()
}

/// `C_T(α) = 0.4 cos²(2α)` for `α ≤ 45°`, else 0 (3.2); applied to `min(α, π − α)`.
pub fn c_t(alpha: f64) -> f64 {
    let a = alpha.min(PI - alpha);
    if a <= PI / 4.0 {
        0.4 * (2.0 * a).cos().powi(2)
    } else {
        0.0
    }
}

/// `C_L = C_N cos α − C_T sin α`, `C_D = C_N sin α + C_T cos α` (3.3).
pub fn lift_drag_coefficients(alpha: f64) -> (f64, f64) {
    let (cn, ct) = (c_n(alpha), c_t(alpha));
    (
        cn * alpha.cos() - ct * alpha.sin(),
        cn * alpha.sin() + ct * alpha.cos(),
    )
}

/// The aerodynamic force on one wing, in the stroke-plane frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingForce {
    /// Total force, N.
    pub force: Vector3<f64>,
    /// Centre of pressure relative to the hinge, m.
    pub cop: Vector3<f64>,
    /// Vertical component of `force`, N.
    pub lift: f64,
    /// Component of `force` opposing the motion of the centre of pressure, N.
    pub drag: f64,
    /// Angle of attack, rad.
    pub alpha: f64,
    /// Speed of the centre of pressure relative to the air, m/s.
    pub speed: f64,
}

/// Span, stroke direction and chord of a wing.
/// `stroke_sign` = +1 measures `φ` toward the head, −1 (the crate's default) toward the tail.
pub fn wing_axes(
    side: Side,
    w: &WingState,
    stroke_sign: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let s = side.sign();
    let (sp, cp) = libm::sincos(w.stroke);
    let e_r = Vector3::new(stroke_sign * sp, s * cp, 0.0);
    let e_phi = Vector3::new(stroke_sign * cp, -s * sp, 0.0);
    let (sr, cr) = libm::sincos(w.rotation);
    let chord = e_phi * (-sr) + Vector3::new(0.0, 0.0, cr);
    (e_r, e_phi, chord)
}

/// Force and centre of pressure only (the hot path of the mean wrench): no `acos`.
pub fn wing_force_vector(
    m: &Morphology,
    side: Side,
    w: &WingState,
    body_velocity: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let c = force_core(m, side, w, body_velocity);
    (c.force, c.cop)
}

/// [`wing_force_vector`] for a body at rest (the mean wrench (5.7)), in closed form.
///
/// With no body velocity the motion is along the stroke direction: `U = r̂₂R|φ̇|`,
/// `d = sign(φ̇) e_φ`, and with `k` = `stroke_sign`, `σ` = side,
/// `n = c × e_r = (−σ cos ϕ cos φ, k cos ϕ sin φ, −kσ sin ϕ)`, `n·d = −kσ sign(φ̇) cos ϕ`.
/// The normal force `−3.4 q (n·d) U n` and the rotational force `−κ q C_rot ĉ c_max ϕ̇ U n`
/// (`κ = sign(e_φ·n) = −kσ sign(cos ϕ)`) then combine into one multiple of `n`, and the
/// tangential force is `sign(φ̇) sign(sin ϕ) q C_T U² c`. Same numbers as the general
/// path (the property test `at_rest_force_is_the_general_force` holds them together),
/// without its projection, square root and division.
pub fn wing_force_at_rest(
    m: &Morphology,
    side: Side,
    w: &WingState,
) -> (Vector3<f64>, Vector3<f64>) {
    if !m.coefficients.is_thesis() {
        // The closed form below is (3.2)'s; another model takes the general path.
        let c = force_core(m, side, w, &Vector3::zeros());
        return (c.force, c.cop);
    }
    let (sg, k) = (side.sign(), m.stroke_sign);
    let (sp, cp) = libm::sincos(w.stroke);
    let (sr, cr) = libm::sincos(w.rotation);
    let r_cp = m.r2_hat * m.wing_length;
    let cop = Vector3::new(k * sp, sg * cp, 0.0) * r_cp;
    let speed = r_cp * w.stroke_rate.abs();
    let q = 0.5 * m.air_density * m.wing_area;
    let normal = Vector3::new(-sg * cr * cp, k * cr * sp, -k * sg * sr);
    let ks = k * sg;
    let kappa = if -ks * cr >= 0.0 { 1.0 } else { -1.0 };
    let along_n = q
        * speed
        * (3.4 * ks * cr * r_cp * w.stroke_rate
            - kappa * m.c_rot() * m.c_hat * m.max_chord() * w.rotation_rate);
    let mut force = normal * along_n;
    // C_T ≠ 0 iff |cos α| = |sin ϕ| ≥ cos 45°; cos 2α' = 2 sin²ϕ − 1.
    if sr * sr >= 0.5 {
        let ct = 0.4 * (2.0 * sr * sr - 1.0).powi(2);
        let sign = if (w.stroke_rate >= 0.0) == (sr >= 0.0) {
            1.0
        } else {
            -1.0
        };
        let chord = Vector3::new(-sr * k * cp, sr * sg * sp, cr);
        force += chord * (sign * q * ct * speed * speed);
    }
    (force, cop)
}

struct Core {
    force: Vector3<f64>,
    cop: Vector3<f64>,
    /// Unit direction of motion (zero when the wing is at rest).
    d: Vector3<f64>,
    cos_a: f64,
    speed: f64,
}

fn force_core(m: &Morphology, side: Side, w: &WingState, body_velocity: &Vector3<f64>) -> Core {
    let (e_r, e_phi, chord) = wing_axes(side, w, m.stroke_sign);
    let r_cp = m.r2_hat * m.wing_length;
    let cop = e_r * r_cp;
    let v = e_phi * (r_cp * w.stroke_rate) + body_velocity;
    // Only the motion in the chord plane loads the blade (span-wise flow ignored).
    let u = v - e_r * v.dot(&e_r);
    let speed = u.norm();
    if speed <= 1e-14 * (1.0 + r_cp * w.stroke_rate.abs()) {
        return Core {
            force: Vector3::zeros(),
            cop,
            d: Vector3::zeros(),
            cos_a: 0.0,
            speed,
        };
    }
    let d = u / speed;
    let cos_a = chord.dot(&d).clamp(-1.0, 1.0);
    let normal = chord.cross(&e_r);
    let q = 0.5 * m.air_density * m.wing_area;
    // Trig-free arguments: sin α = |n·d| (d lies in the chord plane), and for
    // α' = min(α, π − α), sin α' = sin α, cos α' = |cos α|.
    let sin_a = normal.dot(&d).abs();
    let (cn, ct) = m.coefficients.normal_tangential(sin_a, cos_a.abs());
    let n_dir = if d.dot(&normal) >= 0.0 {
        -normal
    } else {
        normal
    };
    let c_dir = if d.dot(&chord) >= 0.0 { -chord } else { chord };
    // Rotational force (3.8): magnitude q C_rot ĉ c_max α̇ U along the normal force. With
    // α = π/2 + sϕ (s = sign of the stroke-wise motion) and the normal force along
    // −sign(d·n) n, the sign s cancels: the force is −κ q C_rot ĉ c_max ϕ̇ U n with
    // κ = sign(e_φ·n), fixed by the wing's geometry. Written so, it stays continuous when
    // the body's velocity reverses the flow (3.10) while U ≠ 0.
    let kappa = if e_phi.dot(&normal) >= 0.0 { 1.0 } else { -1.0 };
    let f_rot =
        normal * (-kappa * q * m.c_rot() * m.c_hat * m.max_chord() * w.rotation_rate * speed);
    let f_n = q * cn * speed * speed;
    let f_t = q * ct * speed * speed;
    Core {
        force: n_dir * f_n + f_rot + c_dir * f_t,
        cop,
        d,
        cos_a,
        speed,
    }
}

/// Quasi-steady force on one wing, (3.5)–(3.12), with the body's velocity
/// `body_velocity` (stroke-plane frame) added to the wing's own, (3.10).
pub fn wing_force(
    m: &Morphology,
    side: Side,
    w: &WingState,
    body_velocity: &Vector3<f64>,
) -> WingForce {
    let c = force_core(m, side, w, body_velocity);
    if c.speed == 0.0 || c.d == Vector3::zeros() {
        return WingForce {
            force: c.force,
            cop: c.cop,
            lift: 0.0,
            drag: 0.0,
            alpha: PI / 2.0,
            speed: c.speed,
        };
    }
    WingForce {
        force: c.force,
        cop: c.cop,
        lift: c.force[2],
        drag: -c.force.dot(&c.d),
        alpha: c.cos_a.acos(),
        speed: c.speed,
    }
}

/// The signed normal and tangential force scalars of the (3.3) decomposition, N:
/// `F_N = ½ρA_w(C_N(α)U² + C_rot ĉ c_max s ϕ̇ U)` with `s = sign(φ̇)` (rotational force
/// signed with `α̇ = s ϕ̇`), `F_T = ½ρA_w C_T(α) U²`, from a computed force `f` (its `α`, `U`)
/// and the wing state `w`. Body at rest.
pub fn normal_tangential(m: &Morphology, f: &WingForce, w: &WingState) -> (f64, f64) {
    let q = 0.5 * m.air_density * m.wing_area;
    let s = if w.stroke_rate >= 0.0 { 1.0 } else { -1.0 };
    let f_n = q
        * (c_n(f.alpha) * f.speed.powi(2)
            + m.c_rot() * m.c_hat * m.max_chord() * s * w.rotation_rate * f.speed);
    let f_t = q * c_t(f.alpha) * f.speed.powi(2);
    (f_n, f_t)
}

/// Lift as (3.3) decomposes it, `L = F_N cos α − F_T sin α`, α the geometric angle of attack.
pub fn lift_3_3(f_n: f64, f_t: f64, alpha: f64) -> f64 {
    f_n * alpha.cos() - f_t * alpha.sin()
}

/// Lift as (3.12) is printed, reading its α as the rotation angle `|ϕ| = |α − 90°|`:
/// `L = F_N sin ϕ + F_T cos ϕ`. Wrong once `C_T ≠ 0` (the `F_T` term's sign; erratum E9).
pub fn lift_3_12_printed(f_n: f64, f_t: f64, alpha: f64) -> f64 {
    let phi = (alpha - std::f64::consts::FRAC_PI_2).abs();
    f_n * phi.sin() + f_t * phi.cos()
}
