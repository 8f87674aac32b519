//! The systems of chapter 4, each with what is known about it in closed form.
//!
//! Readings of ambiguous prints, used everywhere in the crate:
//! - A forcing printed `sin(t/T)` (Example 4.2.1, Example 4.4.1) has period `2πT`;
//!   the sweeps vary the printed `T`, so "O(T)" is in the printed parameter.
//! - In Examples 4.3.1, 4.3.2 and 4.4.1 the system is driven by the stroke
//!   *rate* `u̇`; with `u = g(v, t/T)` we take `u̇ = ∂g/∂t` at frozen `v`, the
//!   reading that gives the printed closed loop `2(1 − x)² cos²(2πt/T) − 1`.

use super::{ControlSystem, Feedback, Parametrization, PeriodicField, VectorField};
use crate::certified::field::{CertifiedField, Phase, eval_at, jacobian_at};
use crate::certified::ring::{Ring, point};
use crate::error::{IntegrationFailure, ModelError, NumericsError, positive};
use crate::numerics::filippov::{Side, SwitchedField};
use crate::numerics::roots::real_cubic_roots;
use inari::Interval;
use nalgebra::{SMatrix, Vector1, Vector2, Vector3};
use std::f64::consts::PI;

type V1 = Vector1<f64>;

/// Example 4.1, eq. (4.1): `x' = −x + A sin(2πt/T)`, period `T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex41 {
    /// The forcing's amplitude `A` (state units per second).
    pub amplitude: f64,
    /// The period `T` (s).
    pub period: f64,
}

impl Ex41 {
    /// Errors unless `amplitude` is finite and `period` finite and > 0.
    pub fn new(amplitude: f64, period: f64) -> Result<Self, ModelError> {
        Ok(Self {
            amplitude: crate::error::finite("amplitude", amplitude)?,
            period: positive("period", period)?,
        })
    }
    fn omega(&self) -> f64 {
        2.0 * PI / self.period
    }
    /// The solution as printed below (4.1): `e^{−t}x0 + a·A sin(2πt/T + φ)`,
    /// `a = T/(2π√(1 + T²/4π²))`, `φ = atan(2π/T)`. Erratum E1: wrong.
    pub fn printed_solution(&self, t: f64, x0: f64) -> f64 {
        let w = self.omega();
        let a = self.period / (2.0 * PI * (1.0 + self.period.powi(2) / (4.0 * PI * PI)).sqrt());
        (-t).exp() * x0 + a * self.amplitude * (w * t + w.atan()).sin()
    }
    /// The `T`-periodic limit cycle `x_T(t) = A/√(1+ω²) sin(ωt − atan ω)`, `ω = 2π/T`.
    pub fn limit_cycle(&self, t: f64) -> f64 {
        let w = self.omega();
        self.amplitude / (1.0 + w * w).sqrt() * (w * t - w.atan()).sin()
    }
    /// The exact solution `x(t) = e^{−t}(x0 − x_T(0)) + x_T(t)`.
    pub fn solution(&self, t: f64, x0: f64) -> f64 {
        (-t).exp() * (x0 - self.limit_cycle(0.0)) + self.limit_cycle(t)
    }
}

/// The field written once: `−x + A s`, `s = sin(2πt/T)` (issue #12). The f64 path
/// below evaluates this same expression; `certified` evaluates it on intervals.
impl CertifiedField<1> for Ex41 {
    fn period(&self) -> Interval {
        point(self.period)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.period)
    }
    fn eval<R: Ring>(&self, x: &[R; 1], p: &Phase<R>) -> [R; 1] {
        [-x[0].clone() + R::constant(self.amplitude) * p.s.clone()]
    }
}

impl VectorField<1> for Ex41 {
    fn eval(&self, t: f64, x: &V1) -> V1 {
        V1::new(eval_at(self, t, &[x[0]])[0])
    }
    fn jacobian(&self, t: f64, x: &V1) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(jacobian_at(self, t, &[x[0]])[0][0])
    }
}

impl PeriodicField<1> for Ex41 {
    fn period(&self) -> f64 {
        self.period
    }
}

/// Example 4.2.1: `x' = −2x sin²(t/T) + sin(t/T)`; period `2πT`; `f̄(x) = −x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex421 {
    /// The printed `T` (the period is `2πT`).
    pub t: f64,
    /// Coefficient of the forcing `sin(t/T)`: 1 in the thesis, 0 for the unforced variant.
    pub forcing: f64,
    /// Coefficient of an added `x² sin(t/T)` term (0 in the thesis). With `forcing = 0`
    /// this gives a nonlinear field with `f(0, t) = 0` and the same `f̄ = −x`, for bullet 4.
    pub quadratic: f64,
}

impl Ex421 {
    /// The thesis's field (forcing 1, no quadratic term) at the printed `T` (s, > 0).
    pub fn new(t: f64) -> Result<Self, ModelError> {
        Ok(Self {
            t: positive("T", t)?,
            forcing: 1.0,
            quadratic: 0.0,
        })
    }
    /// `x' = −2x sin²(t/T) + x² sin(t/T)`: `f(0, t) = 0`, `f̄(x) = −x` (not in the thesis).
    pub fn homogeneous(t: f64) -> Result<Self, ModelError> {
        Ok(Self {
            t: positive("T", t)?,
            forcing: 0.0,
            quadratic: 1.0,
        })
    }
}

/// The field written once: `−2x s² + a s + b x² s`, `s = sin(t/T)` (issue #12).
impl CertifiedField<1> for Ex421 {
    fn period(&self) -> Interval {
        Interval::TAU * point(self.t)
    }
    fn omega(&self) -> Interval {
        point(1.0) / point(self.t)
    }
    fn eval<R: Ring>(&self, x: &[R; 1], p: &Phase<R>) -> [R; 1] {
        let (x, s) = (x[0].clone(), &p.s);
        // −2x·(s·s): the forcing's square first (a series without derivatives), so the
        // state's duals meet one product, not two.
        let mut f = R::constant(-2.0) * x.clone() * (s.clone() * s.clone());
        // Terms with a zero coefficient are left out, not multiplied by 0: a Taylor
        // product of series costs O(P²).
        if self.forcing != 0.0 {
            f = f + R::constant(self.forcing) * s.clone();
        }
        if self.quadratic != 0.0 {
            f = f + R::constant(self.quadratic) * x.clone() * x * s.clone();
        }
        [f]
    }
}

impl VectorField<1> for Ex421 {
    fn eval(&self, t: f64, x: &V1) -> V1 {
        V1::new(eval_at(self, t, &[x[0]])[0])
    }
    fn jacobian(&self, t: f64, x: &V1) -> SMatrix<f64, 1, 1> {
        SMatrix::<f64, 1, 1>::new(jacobian_at(self, t, &[x[0]])[0][0])
    }
}

impl PeriodicField<1> for Ex421 {
    fn period(&self) -> f64 {
        2.0 * PI * self.t
    }
}

/// `x' = 2w² − 1` with `w = u̇` the stroke rate: eq. (4.16), the vertical dynamics of hover.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StrokeRateSystem;

impl ControlSystem<1, 1> for StrokeRateSystem {
    fn eval(&self, _x: &V1, w: &V1) -> V1 {
        V1::new(2.0 * w[0] * w[0] - 1.0)
    }
}

/// Example 4.3.1: `u = v sin(2πt/T)`; yields the rate `u̇ = v(2π/T) cos(2πt/T)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineStroke {
    /// The period `T` (s).
    pub period: f64,
}

impl SineStroke {
    /// Errors unless `period` (s) is finite and > 0.
    pub fn new(period: f64) -> Result<Self, ModelError> {
        Ok(Self {
            period: positive("period", period)?,
        })
    }
    /// The stroke position `u = v sin(2πt/T)` (for plots and input sizes).
    pub fn position(&self, v: f64, t: f64) -> f64 {
        v * (2.0 * PI * t / self.period).sin()
    }
}

impl Parametrization<1, 1> for SineStroke {
    fn period(&self) -> f64 {
        self.period
    }
    fn eval(&self, v: &V1, t: f64) -> V1 {
        let w = 2.0 * PI / self.period;
        V1::new(v[0] * w * (w * t).cos())
    }
}

/// Example 4.3.2: the sawtooth `u = v(4t/T − 1)` then `v(1 − 4(t − T/2)/T)`; rate `±4v/T`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SawtoothStroke {
    /// The period `T` (s).
    pub period: f64,
}

impl SawtoothStroke {
    /// Errors unless `period` (s) is finite and > 0.
    pub fn new(period: f64) -> Result<Self, ModelError> {
        Ok(Self {
            period: positive("period", period)?,
        })
    }
}

impl Parametrization<1, 1> for SawtoothStroke {
    fn period(&self) -> f64 {
        self.period
    }
    fn eval(&self, v: &V1, t: f64) -> V1 {
        let s = (t / self.period).rem_euclid(1.0);
        let sign = if s < 0.5 { 1.0 } else { -1.0 };
        V1::new(sign * 4.0 * v[0] / self.period)
    }
    fn breakpoints(&self) -> Vec<f64> {
        vec![0.5]
    }
}

/// `v = c(1 − x)`: the feedbacks of Examples 4.3.1 (`c = T/2π`) and 4.3.2 (`c = T/(4√2)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineFeedback {
    /// `c` in `v = c(1 − x)`.
    pub gain: f64,
}

impl Feedback<1, 1> for AffineFeedback {
    fn eval(&self, x: &V1) -> V1 {
        V1::new(self.gain * (1.0 - x[0]))
    }
}

/// The closed loop of Example 4.3.1, eq. (4.18).
pub type Ex431 = super::closed_loop::ClosedLoop<StrokeRateSystem, SineStroke, AffineFeedback, 1, 1>;
/// The closed loop of Example 4.3.2.
pub type Ex432 =
    super::closed_loop::ClosedLoop<StrokeRateSystem, SawtoothStroke, AffineFeedback, 1, 1>;

/// Example 4.3.1 at period `T`: closed loop `x' = 2(1 − x)² cos²(2πt/T) − 1`.
pub fn ex_4_3_1(period: f64) -> Result<Ex431, ModelError> {
    Ok(Ex431::new(
        StrokeRateSystem,
        SineStroke::new(period)?,
        AffineFeedback {
            gain: period / (2.0 * PI),
        },
    ))
}

/// Example 4.3.1's closed loop as a [`CertifiedField`]: `2(g(1 − x) ω cos ωt)² − 1`
/// with the loop's own gain `g` (the f64 `T/2π`) and `ω = 2π/T` enclosed. The f64
/// path stays the generic [`super::closed_loop::ClosedLoop`] composition (system,
/// input, feedback as separate f64 traits); `tests/certified_properties.rs` checks
/// that the two expressions agree.
impl CertifiedField<1> for Ex431 {
    fn period(&self) -> Interval {
        point(self.input.period)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.input.period)
    }
    fn eval<R: Ring>(&self, x: &[R; 1], p: &Phase<R>) -> [R; 1] {
        let v = R::constant(self.feedback.gain) * (R::constant(1.0) - x[0].clone());
        let w = v * R::enclosure(CertifiedField::omega(self)) * p.c.clone();
        [R::constant(2.0) * w.clone() * w - R::constant(1.0)]
    }
}

/// Example 4.3.2 at period `T`: closed loop `x' = (1 − x)² − 1` at every `t`.
pub fn ex_4_3_2(period: f64) -> Result<Ex432, ModelError> {
    Ok(Ex432::new(
        StrokeRateSystem,
        SawtoothStroke::new(period)?,
        AffineFeedback {
            gain: period / (4.0 * 2f64.sqrt()),
        },
    ))
}

/// Example 4.3.2's closed loop as a [`CertifiedField`] with the thesis's exact gain:
/// `x' = 2(±4v/T)² − 1`, `v = (T/(4√2))(1 − x)`, the sign `+` on the first half period
/// and `−` on the second (two pieces, switching at `T/2`). The gain `T/(4√2)` and `4/T`
/// are enclosed, so the real field is exactly `(1 − x)² − 1` on both pieces and the
/// origin is exactly an equilibrium (the f64 loop [`ex_4_3_2`], with its rounded
/// gain, moves it by about 1e-16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex432Exact {
    /// `T` in s.
    pub period: f64,
}

impl Ex432Exact {
    /// Errors unless `period` (s) is finite and > 0.
    pub fn new(period: f64) -> Result<Self, ModelError> {
        Ok(Self {
            period: positive("period", period)?,
        })
    }
}

impl CertifiedField<1> for Ex432Exact {
    fn period(&self) -> Interval {
        point(self.period)
    }
    fn omega(&self) -> Interval {
        Interval::TAU / point(self.period)
    }
    fn breakpoints(&self) -> &[f64] {
        &[0.5]
    }
    fn eval<R: Ring>(&self, x: &[R; 1], p: &Phase<R>) -> [R; 1] {
        let t = point(self.period);
        let gain = t / (point(4.0) * point(2.0).sqrt());
        let sign = if p.piece == 0 { 1.0 } else { -1.0 };
        // u̇ = ±4v/T (the sawtooth's slope at frozen v).
        let rate = R::enclosure(point(sign * 4.0) / t * gain) * (R::constant(1.0) - x[0].clone());
        [R::constant(2.0) * rate.clone() * rate - R::constant(1.0)]
    }
}

/// The averaged closed loop of Examples 4.3.1 and 4.3.2 (and (4.45)): `x' = (1 − x)² − 1`.
pub fn averaged_stroke_loop(x: f64) -> f64 {
    (1.0 - x).powi(2) - 1.0
}

/// Example 4.3.3, eq. (4.19): `x' = u`, `y' = u³`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CubicPair;

impl ControlSystem<2, 1> for CubicPair {
    fn eval(&self, _x: &Vector2<f64>, u: &V1) -> Vector2<f64> {
        Vector2::new(u[0], u[0].powi(3))
    }
}

/// The PWM input (4.20): `u = v₁` on `[kT, kT + ρT)`, `u = −v₂` on the rest; ρ = 0.75 in the thesis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pwm {
    /// The period `T` (s).
    pub period: f64,
    /// The duty ratio `ρ`: the fraction of the period on which `u = v₁`.
    pub duty: f64,
}

impl Pwm {
    /// `period` in s, finite and > 0; `duty` in `[1e-6, 1 − 1e-6]` and more than 1e-9
    /// from 1/2. At 1/2 the map (4.22)–(4.23) degenerates (its cubic loses its leading
    /// term); within 1e-6 of 0 or 1 the preimages grow like `duty^(−1/3)` and the cubic's
    /// coefficients under- or overflow (`duty = 5e-324` gave NaN preimages).
    pub fn new(period: f64, duty: f64) -> Result<Self, ModelError> {
        if !(duty.is_finite() && (1e-6..=1.0 - 1e-6).contains(&duty) && (duty - 0.5).abs() > 1e-9) {
            return Err(ModelError::InvalidParameter {
                name: "duty",
                value: duty,
                reason: "must lie in [1e-6, 1 − 1e-6] and differ from 1/2 by more than 1e-9",
            });
        }
        Ok(Self {
            period: positive("period", period)?,
            duty,
        })
    }

    /// The averaged input map φ of (4.22)–(4.23): `V₁ = ρv₁ − (1−ρ)v₂`, `V₂ = ρv₁³ − (1−ρ)v₂³`.
    pub fn phi(&self, v: &Vector2<f64>) -> Vector2<f64> {
        let (a, b) = (self.duty, 1.0 - self.duty);
        Vector2::new(a * v[0] - b * v[1], a * v[0].powi(3) - b * v[1].powi(3))
    }

    /// All real preimages `(v₁, v₂)` of `(V₁, V₂)` under φ (one to three).
    ///
    /// Substituting `v₂ = (ρv₁ − V₁)/(1 − ρ)` into (4.23) gives a cubic in `v₁`
    /// (for ρ = 3/4: `−6v₁³ + 27V₁v₁² − 36V₁²v₁ + 16V₁³ − V₂ = 0`), solved by
    /// Cardano/trigonometric formulas and polished by Newton.
    pub fn preimages(&self, big_v: &Vector2<f64>) -> Vec<Vector2<f64>> {
        let (a, b) = (self.duty, 1.0 - self.duty);
        let (v1, v2) = (big_v[0], big_v[1]);
        let b2 = b * b;
        let c3 = a - a.powi(3) / b2;
        let c2 = 3.0 * a * a * v1 / b2;
        let c1 = -3.0 * a * v1 * v1 / b2;
        let c0 = v1.powi(3) / b2 - v2;
        real_cubic_roots(c3, c2, c1, c0)
            .into_iter()
            .map(|r| Vector2::new(r, (a * r - v1) / b))
            .collect()
    }

    /// The preimage on one branch of the cubic in `v₁` of [`Pwm::preimages`], continued
    /// past the folds where two real roots meet and turn complex: `Smallest` and
    /// `Largest` are the extreme real roots (one root: that root); `Middle` is the middle
    /// real root, a double root at a fold, and the common real part of the complex pair
    /// beyond it (continuous across the fold, as an integrator's stage needs).
    pub fn branch(&self, big_v: &Vector2<f64>, branch: PreimageBranch) -> Vector2<f64> {
        let (a, b) = (self.duty, 1.0 - self.duty);
        let roots: Vec<f64> = self.preimages(big_v).iter().map(|p| p[0]).collect();
        // The sum of the three roots, −c₂/c₃, in the coefficients of `preimages`.
        let sum = -(3.0 * a * a * big_v[0] / (b * b)) / (a - a.powi(3) / (b * b));
        let v1 = match (branch, roots.as_slice()) {
            (_, []) => f64::NAN,
            (PreimageBranch::Smallest, r) => r[0],
            (PreimageBranch::Largest, r) => r[r.len() - 1],
            (PreimageBranch::Middle, [r]) => 0.5 * (sum - r),
            // Two roots: one is double (2d + s = sum); the middle is the double one.
            (PreimageBranch::Middle, [p, q]) => {
                if (2.0 * p + q - sum).abs() <= (2.0 * q + p - sum).abs() {
                    *p
                } else {
                    *q
                }
            }
            (PreimageBranch::Middle, r) => r[1],
        };
        Vector2::new(v1, (a * v1 - big_v[0]) / b)
    }

    /// φ⁻¹ with the tie-break rule: of the real preimages, the one with the smallest
    /// input amplitude `max(|v₁|, |v₂|)`; equal amplitudes go to the larger `v₁`.
    /// (Minimal actuator effort; deterministic.)
    pub fn inverse(&self, big_v: &Vector2<f64>) -> Vector2<f64> {
        let mut best: Option<(f64, Vector2<f64>)> = None;
        for p in self.preimages(big_v) {
            let amp = p[0].abs().max(p[1].abs());
            let better = match best {
                None => true,
                Some((ba, bp)) => {
                    amp < ba - 1e-14 * ba.max(1.0)
                        || ((amp - ba).abs() <= 1e-14 * ba.max(1.0) && p[0] > bp[0])
                }
            };
            if better {
                best = Some((amp, p));
            }
        }
        best.map(|b| b.1).unwrap_or_else(Vector2::zeros)
    }
}

/// A branch of φ⁻¹ by the rank of its `v₁` among the roots of the cubic ([`Pwm::branch`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PreimageBranch {
    /// The root with the smallest `v₁`.
    Smallest,
    /// The middle real root, continued past the folds ([`Pwm::branch`]).
    Middle,
    /// The root with the largest `v₁`.
    Largest,
}

impl Parametrization<2, 1> for Pwm {
    fn period(&self) -> f64 {
        self.period
    }
    fn eval(&self, v: &Vector2<f64>, t: f64) -> V1 {
        let s = (t / self.period).rem_euclid(1.0);
        V1::new(if s < self.duty { v[0] } else { -v[1] })
    }
    fn breakpoints(&self) -> Vec<f64> {
        vec![self.duty]
    }
}

/// The feedback of (4.25)–(4.26): `(v₁, v₂) = φ⁻¹(−x, −y)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmInverseFeedback {
    /// The PWM input whose map φ is inverted.
    pub pwm: Pwm,
}

impl Feedback<2, 2> for PwmInverseFeedback {
    fn eval(&self, x: &Vector2<f64>) -> Vector2<f64> {
        self.pwm.inverse(&Vector2::new(-x[0], -x[1]))
    }
}

/// The closed loop (4.26) of Example 4.3.3.
pub type Ex433 = super::closed_loop::ClosedLoop<CubicPair, Pwm, PwmInverseFeedback, 1, 2>;

/// Example 4.3.3 at PWM period `T`, duty 0.75.
pub fn ex_4_3_3(period: f64) -> Result<Ex433, ModelError> {
    let pwm = Pwm::new(period, 0.75)?;
    Ok(Ex433::new(CubicPair, pwm, PwmInverseFeedback { pwm }))
}

/// Most PWM periods [`Ex433Tracking::simulate_sampled`] steps through (one cubic solve
/// each, about 0.1 µs: 2^22 periods is under a second).
pub const MAX_SAMPLED_PERIODS: usize = 1 << 22;

/// The averaged feedback `V(t, x)` that the PWM loop (4.26) realizes through
/// `(v₁, v₂) = φ⁻¹(V)`; the averaged loop is `x̄' = V(t, x̄)` (4.24). `∂V/∂x = −I` for
/// every law. `r(t) = (sin 2πt, sin 4πt)` ([`Ex433Tracking::reference`]), t in s.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ex433Law {
    /// (4.25): `V = −x`.
    Stabilize,
    /// (4.27) as printed: `V = −(x − r(t))`. Its averaged loop lags the reference: `x̄ − r`
    /// tends to a sinusoid of amplitude `ω/√(1 + ω²)` per coordinate (erratum E16).
    Track,
    /// (4.27) with the reference's rate fed forward: `V = ṙ(t) − (x − r(t))`, whose
    /// averaged loop has `x̄ − r = e^{−t}(x̄(0) − r(0))` (E16's corrected law).
    TrackFeedforward,
}

impl Ex433Law {
    /// `V(t, x)`.
    pub fn eval(self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        match self {
            Ex433Law::Stabilize => -x,
            Ex433Law::Track => Ex433Tracking::reference(t) - x,
            Ex433Law::TrackFeedforward => {
                Ex433Tracking::reference_rate(t) + Ex433Tracking::reference(t) - x
            }
        }
    }

    /// `∂V/∂t (t)` (independent of `x`).
    pub fn time_rate(self, t: f64) -> Vector2<f64> {
        match self {
            Ex433Law::Stabilize => Vector2::zeros(),
            Ex433Law::Track => Ex433Tracking::reference_rate(t),
            Ex433Law::TrackFeedforward => {
                Ex433Tracking::reference_acceleration(t) + Ex433Tracking::reference_rate(t)
            }
        }
    }
}

/// Figure-eight tracking, (4.26) with (4.27): `V = −(x − sin 2πt, y − sin 4πt)` (or
/// another [`Ex433Law`]). Not periodic in `T` (the reference has period 1 s); integrate
/// with `Schedule::periodic(T, &[0.75])`, or event-located with [`Ex433Switched`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex433Tracking {
    /// The PWM input (period `T`, duty 0.75).
    pub pwm: Pwm,
    /// The averaged-loop law `V(t, x)` whose φ⁻¹ is the input parameter.
    pub law: Ex433Law,
}

impl Ex433Tracking {
    /// The printed law (4.27) at PWM period `T` (s), duty 0.75.
    pub fn new(period: f64) -> Result<Self, ModelError> {
        Self::with_law(period, Ex433Law::Track)
    }
    /// `law` at PWM period `T` (s), duty 0.75.
    pub fn with_law(period: f64, law: Ex433Law) -> Result<Self, ModelError> {
        Ok(Self {
            pwm: Pwm::new(period, 0.75)?,
            law,
        })
    }
    /// The reference `(sin 2πt, sin 4πt)`.
    pub fn reference(t: f64) -> Vector2<f64> {
        Vector2::new((2.0 * PI * t).sin(), (4.0 * PI * t).sin())
    }
    /// `ṙ(t) = (2π cos 2πt, 4π cos 4πt)`, per s.
    pub fn reference_rate(t: f64) -> Vector2<f64> {
        Vector2::new(
            2.0 * PI * (2.0 * PI * t).cos(),
            4.0 * PI * (4.0 * PI * t).cos(),
        )
    }
    /// `r̈(t) = (−4π² sin 2πt, −16π² sin 4πt)`, per s².
    pub fn reference_acceleration(t: f64) -> Vector2<f64> {
        Vector2::new(
            -4.0 * PI * PI * (2.0 * PI * t).sin(),
            -16.0 * PI * PI * (4.0 * PI * t).sin(),
        )
    }
}

impl Ex433Tracking {
    /// The tracking loop with `v` updated at each period start `kT` and held over the
    /// period (zero-order hold, a wingbeat-by-wingbeat update). Within a period `u`
    /// is piecewise constant, so the state is piecewise linear and is computed exactly.
    ///
    /// Over a period with `v` held, `x` moves by exactly `T·φ(v) = T·V(kT, x(kT))`,
    /// whichever preimage φ⁻¹ picks: at the period starts this loop is forward Euler with
    /// step `T` on the averaged loop `x̄' = V(t, x̄)`.
    ///
    /// The continuous-time loop (`v = φ⁻¹(V(t, x(t)))`) is [`Ex433Switched`]: φ⁻¹ has no
    /// continuous selection (erratum E15) and the loop slides along the folds of φ
    /// (Filippov), which [`crate::numerics::filippov`] follows and a plain integrator
    /// does not (it stalls on its step limit).
    ///
    /// `x0` finite; `times` (s) finite, ≥ 0 and non-decreasing, the last at most
    /// [`MAX_SAMPLED_PERIODS`] periods: checked before the loop (a NaN time never ended
    /// it). A state that overflows is an `Integration { kind: NonFinite }` error.
    pub fn simulate_sampled(
        &self,
        x0: &Vector2<f64>,
        times: &[f64],
    ) -> Result<Vec<Vector2<f64>>, NumericsError> {
        let t_per = self.pwm.period;
        if let Some(&bad) = x0.iter().find(|x| !x.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name: "x0",
                value: bad,
                reason: "must be finite",
            });
        }
        let mut prev = 0.0;
        for &t in times {
            if !(t.is_finite() && t >= prev) {
                return Err(NumericsError::InvalidArgument {
                    name: "times",
                    value: t,
                    reason: "must be finite, ≥ 0 and non-decreasing",
                });
            }
            prev = t;
        }
        let periods = prev / t_per;
        if periods > MAX_SAMPLED_PERIODS as f64 {
            return Err(NumericsError::WorkLimit {
                limit: "catalogue::MAX_SAMPLED_PERIODS (a constant)",
                needed: periods,
                allowed: MAX_SAMPLED_PERIODS as f64,
            });
        }
        let mut out = Vec::with_capacity(times.len());
        let mut x = *x0;
        let mut k = 0u64;
        let mut idx = 0;
        while idx < times.len() {
            let tk = k as f64 * t_per;
            let v = self.pwm.inverse(&self.law.eval(tk, &x));
            let (u1, u2) = (v[0], -v[1]);
            let t_switch = tk + self.pwm.duty * t_per;
            let t_end = tk + t_per;
            let at = |t: f64, x: &Vector2<f64>| -> Vector2<f64> {
                let d1 = (t.min(t_switch) - tk).max(0.0);
                let d2 = (t - t_switch).max(0.0);
                x + Vector2::new(u1 * d1 + u2 * d2, u1.powi(3) * d1 + u2.powi(3) * d2)
            };
            while idx < times.len() && times[idx] <= t_end {
                let xi = at(times[idx], &x);
                if !(xi[0].is_finite() && xi[1].is_finite()) {
                    return Err(NumericsError::Integration {
                        t: times[idx],
                        kind: IntegrationFailure::NonFinite,
                    });
                }
                out.push(xi);
                idx += 1;
            }
            x = at(t_end, &x);
            k += 1;
        }
        Ok(out)
    }
}

/// The loop with `v = φ⁻¹(V(t, x(t)))` evaluated continuously (the reading of Theorem
/// 4.3.1's `v = h(x)`), through [`Pwm::inverse`]: discontinuous in `x` where `V` crosses
/// a fold of φ (erratum E15), so a plain integrator must not be trusted with it.
impl VectorField<2> for Ex433Tracking {
    fn eval(&self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        let v = self.pwm.inverse(&self.law.eval(t, x));
        let u = self.pwm.eval(&v, t)[0];
        Vector2::new(u, u.powi(3))
    }
}

/// The continuous loop of [`Ex433Tracking`] (duty 3/4) as a field switched on the folds
/// of φ, for [`crate::numerics::filippov::sample_switched`].
///
/// With `κ = V₂/V₁³`, φ has three real preimages for `1 < κ < 4` and one otherwise
/// (E15); `ψ = (V₂ − V₁³)(V₂ − 4V₁³)` is negative exactly where there are three.
/// [`Pwm::inverse`]'s smallest-amplitude rule takes the middle root there (the
/// negative side's field, `PreimageBranch::Middle`) and the only root elsewhere (the
/// positive side's: the smallest root of the cubic where `V₂ > 2.5V₁³`, which continues
/// the κ > 4 branch (V₁ > 0) across `κ = 4`, and the largest below, which continues the
/// κ < 1 branch across `κ = 1`). On `ψ = 0` it takes the fold's double root: the
/// negative side, the tie-break.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex433Switched {
    tracking: Ex433Tracking,
}

impl Ex433Switched {
    /// `law` at PWM period `T` (s), duty 0.75 (the only duty the folds above are for).
    pub fn new(period: f64, law: Ex433Law) -> Result<Self, ModelError> {
        Ok(Self {
            tracking: Ex433Tracking::with_law(period, law)?,
        })
    }
    /// The PWM period `T` (s).
    pub fn period(&self) -> f64 {
        self.tracking.pwm.period
    }
    /// The switching times' phases within a period (the PWM edge at 0.75).
    pub fn breakpoints(&self) -> Vec<f64> {
        self.tracking.pwm.breakpoints()
    }
    /// The plain loop ([`Ex433Tracking`]'s `VectorField`, through `Pwm::inverse`).
    pub fn plain(&self) -> Ex433Tracking {
        self.tracking
    }
    fn field_of(&self, t: f64, big_v: &Vector2<f64>, branch: PreimageBranch) -> Vector2<f64> {
        let pwm = &self.tracking.pwm;
        let v = pwm.branch(big_v, branch);
        let u = pwm.eval(&v, t)[0];
        Vector2::new(u, u.powi(3))
    }
}

impl SwitchedField<2> for Ex433Switched {
    fn switching(&self, t: f64, x: &Vector2<f64>) -> f64 {
        let w = self.tracking.law.eval(t, x);
        let c = w[0].powi(3);
        (w[1] - c) * (w[1] - 4.0 * c)
    }
    fn switching_rate(&self, t: f64, x: &Vector2<f64>, dx: &Vector2<f64>) -> f64 {
        let law = self.tracking.law;
        let w = law.eval(t, x);
        let dw = law.time_rate(t) - dx;
        let c = w[0].powi(3);
        let dc = 3.0 * w[0] * w[0] * dw[0];
        (dw[1] - dc) * (w[1] - 4.0 * c) + (w[1] - c) * (dw[1] - 4.0 * dc)
    }
    fn side_field(&self, t: f64, x: &Vector2<f64>, side: Side) -> Vector2<f64> {
        let w = self.tracking.law.eval(t, x);
        let branch = match side {
            Side::Negative => PreimageBranch::Middle,
            Side::Positive if w[1] > 2.5 * w[0].powi(3) => PreimageBranch::Smallest,
            Side::Positive => PreimageBranch::Largest,
        };
        self.field_of(t, &w, branch)
    }
    fn tie_side(&self) -> Side {
        Side::Negative
    }
}

/// The averaged tracking loop `x̄' = −(x̄ − sin 2πt)`, `ȳ' = −(ȳ − sin 4πt)` (4.24), (4.27).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ex433TrackingAveraged;

impl Ex433TrackingAveraged {
    /// The closed-form solution from `x̄(0) = x0`: with `ω = (2π, 4π)`, per coordinate
    /// `x̄ = x̄_ss(t) + e^{−t}(x̄(0) − x̄_ss(0))`, `x̄_ss = sin(ωt − atan ω)/√(1 + ω²)`:
    /// the steady state lags the reference by `atan ω` (81.0°, 85.5°) and is
    /// `1/√(1 + ω²)` (0.157, 0.0793) of its size.
    pub fn solution(t: f64, x0: &Vector2<f64>) -> Vector2<f64> {
        let ss = |w: f64, t: f64| (w * t - w.atan()).sin() / (1.0 + w * w).sqrt();
        let decay = (-t).exp();
        Vector2::new(
            ss(2.0 * PI, t) + decay * (x0[0] - ss(2.0 * PI, 0.0)),
            ss(4.0 * PI, t) + decay * (x0[1] - ss(4.0 * PI, 0.0)),
        )
    }
}

impl VectorField<2> for Ex433TrackingAveraged {
    fn eval(&self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
        -(x - Ex433Tracking::reference(t))
    }
}

/// Example 4.4.1, eq. (4.42): `x' = 2z² − 1`, `εz' = −z + (√(ε²+T²)/T)(1 − x) sin(t/T)`.
/// State `(x, z)`; period `2πT`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex441 {
    /// The fast system's time-scale ratio `ε` (> 0).
    pub eps: f64,
    /// The printed `T` (s; the period is `2πT`).
    pub t: f64,
}

impl Ex441 {
    /// Errors unless `eps` and `t` are finite and > 0.
    pub fn new(eps: f64, t: f64) -> Result<Self, ModelError> {
        Ok(Self {
            eps: positive("eps", eps)?,
            t: positive("T", t)?,
        })
    }
    /// `φ = atan(ε/T)`.
    pub fn phase_lag(&self) -> f64 {
        (self.eps / self.t).atan()
    }
    /// The gain `√(ε²+T²)/T` of `l(x) = gain·(1 − x)`.
    pub fn gain(&self) -> f64 {
        (self.eps * self.eps + self.t * self.t).sqrt() / self.t
    }
    /// `h_T(l(x), t) = (1 − x) sin(t/T − φ)`: the steady state of the fast system (4.43).
    pub fn slow_manifold(&self, x: f64, t: f64) -> f64 {
        (1.0 - x) * (t / self.t - self.phase_lag()).sin()
    }
}

/// Example 4.4.1 as a [`CertifiedField`]: `(2z² − 1, (−z + g(1 − x) s)/ε)`,
/// `s = sin(t/T)`, with the model's f64 gain `g` and `1/ε` enclosed.
impl CertifiedField<2> for Ex441 {
    fn period(&self) -> Interval {
        Interval::TAU * point(self.t)
    }
    fn omega(&self) -> Interval {
        point(1.0) / point(self.t)
    }
    fn eval<R: Ring>(&self, y: &[R; 2], p: &Phase<R>) -> [R; 2] {
        let s = &p.s;
        let (x, z) = (y[0].clone(), y[1].clone());
        let inv_eps = R::enclosure(point(1.0) / point(self.eps));
        [
            R::constant(2.0) * z.clone() * z.clone() - R::constant(1.0),
            (-z + R::constant(self.gain()) * (R::constant(1.0) - x) * s.clone()) * inv_eps,
        ]
    }
}

impl VectorField<2> for Ex441 {
    fn eval(&self, t: f64, s: &Vector2<f64>) -> Vector2<f64> {
        Vector2::from(eval_at(self, t, &[s[0], s[1]]))
    }
    fn jacobian(&self, t: f64, s: &Vector2<f64>) -> SMatrix<f64, 2, 2> {
        let j = jacobian_at(self, t, &[s[0], s[1]]);
        SMatrix::<f64, 2, 2>::new(j[0][0], j[0][1], j[1][0], j[1][1])
    }
}

impl PeriodicField<2> for Ex441 {
    fn period(&self) -> f64 {
        2.0 * PI * self.t
    }
}

/// (4.43): `x' = 2(1 − x)² sin²(t/T − φ) − 1`, the fast system at its steady state (small ε).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex441SmallEps(pub Ex441);

impl VectorField<1> for Ex441SmallEps {
    fn eval(&self, t: f64, x: &V1) -> V1 {
        let z = self.0.slow_manifold(x[0], t);
        V1::new(2.0 * z * z - 1.0)
    }
}

impl PeriodicField<1> for Ex441SmallEps {
    fn period(&self) -> f64 {
        2.0 * PI * self.0.t
    }
}

/// (4.44): `x' = (1 − x)² + 2y² − 1`, `y' = −y/ε + 2(1 − x)y` with `y = z − h_T(l(x), t)` (small T).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex441SmallT(pub Ex441);

impl VectorField<2> for Ex441SmallT {
    fn eval(&self, _t: f64, s: &Vector2<f64>) -> Vector2<f64> {
        let (x, y) = (s[0], s[1]);
        Vector2::new(
            (1.0 - x).powi(2) + 2.0 * y * y - 1.0,
            -y / self.0.eps + 2.0 * (1.0 - x) * y,
        )
    }
}

/// A perturbed autonomous system for Theorem 4.4.1 (not in the thesis):
/// `x' = −x + y + x²`, `εy' = −y + ε p(x, y)` with `p = c + x y + y²`.
/// `A_x = −1`, `A_y = −1`; `p(0, 0) = c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbed441 {
    /// The time-scale ratio `ε` (> 0).
    pub eps: f64,
    /// `c = p(0, 0)`: 0 keeps the equilibrium at the origin.
    pub c: f64,
}

impl VectorField<2> for Perturbed441 {
    fn eval(&self, _t: f64, s: &Vector2<f64>) -> Vector2<f64> {
        let (x, y) = (s[0], s[1]);
        let p = self.c + x * y + y * y;
        Vector2::new(-x + y + x * x, (-y + self.eps * p) / self.eps)
    }
}

/// A two-timescale system for Theorem 4.4.2 whose `p̄(0, 0) ≠ 0` (not in the thesis):
/// `x' = −x + z`, `εz' = −z + (1 − x) sin(t/T)`; period `2πT`.
/// Here `h_T(x, t) = (1 − x) a sin(t/T − φ)`, `a = T/√(T²+ε²)`, `f̄_T(x) = −x`
/// and `p̄(0, 0) = a²/2`, so the orbit's centre moves by `O(ε)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Offset442 {
    /// The fast system's time-scale ratio `ε` (> 0).
    pub eps: f64,
    /// The printed `T` (s; the period is `2πT`).
    pub t: f64,
}

impl Offset442 {
    /// Errors unless `eps` and `t` are finite and > 0.
    pub fn new(eps: f64, t: f64) -> Result<Self, ModelError> {
        Ok(Self {
            eps: positive("eps", eps)?,
            t: positive("T", t)?,
        })
    }
    /// `a = T/√(T²+ε²)`.
    pub fn gain(&self) -> f64 {
        self.t / (self.t * self.t + self.eps * self.eps).sqrt()
    }
    /// `h_T(x, t)`.
    pub fn steady_state(&self, x: f64, t: f64) -> f64 {
        (1.0 - x) * self.gain() * (t / self.t - (self.eps / self.t).atan()).sin()
    }
}

impl VectorField<2> for Offset442 {
    fn eval(&self, t: f64, s: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(
            -s[0] + s[1],
            (-s[1] + (1.0 - s[0]) * (t / self.t).sin()) / self.eps,
        )
    }
}

impl PeriodicField<2> for Offset442 {
    fn period(&self) -> f64 {
        2.0 * PI * self.t
    }
}

/// Example 4.4.2: `x' = 2ż² − 1`, `m z'' = −b ż − k z + v`, `v = (1/(ωA))(1 − x) sin ωt`
/// with `A = |1/(m(jω)² + b jω + k)|`. State `(x, z, ż)`; period `2π/ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ex442 {
    /// The actuator's mass `m` of `m z'' = −b ż − k z + v` (the example's units).
    pub m: f64,
    /// Its damping `b`.
    pub b: f64,
    /// Its stiffness `k`.
    pub k: f64,
    /// The drive frequency `ω` (rad per unit time; the period is `2π/ω`).
    pub omega: f64,
}

impl Ex442 {
    /// Driven at resonance, `ω = ω₀ = √(k/m)`.
    pub fn at_resonance(m: f64, b: f64, k: f64) -> Result<Self, ModelError> {
        let (m, b, k) = (positive("m", m)?, positive("b", b)?, positive("k", k)?);
        Ok(Self {
            m,
            b,
            k,
            omega: (k / m).sqrt(),
        })
    }
    /// From `(Q, ω₀, m)`: `k = mω₀²`, `b = mω₀/Q`.
    pub fn from_q(q: f64, omega0: f64, m: f64) -> Result<Self, ModelError> {
        let (q, w, m) = (
            positive("Q", q)?,
            positive("omega0", omega0)?,
            positive("m", m)?,
        );
        Self::at_resonance(m, m * w / q, m * w * w)
    }
    /// The quality factor `Q = √(mk)/b`.
    pub fn q(&self) -> f64 {
        (self.m * self.k).sqrt() / self.b
    }
    /// The natural frequency `ω₀ = √(k/m)` (the unit of `ω`).
    pub fn omega0(&self) -> f64 {
        (self.k / self.m).sqrt()
    }
    /// `|T(jω)|`.
    pub fn magnitude(&self) -> f64 {
        let w = self.omega;
        1.0 / ((self.k - self.m * w * w).powi(2) + (self.b * w).powi(2)).sqrt()
    }
    /// `M = 1/(ωA)`: the input amplitude per unit `(1 − x)`; `= b` at resonance.
    pub fn input_gain(&self) -> f64 {
        1.0 / (self.omega * self.magnitude())
    }
    /// `τ_c = 2Q/ω₀ = 2m/b`.
    pub fn tau_c(&self) -> f64 {
        2.0 * self.m / self.b
    }
    /// The input `v(x, t)`.
    pub fn input(&self, x: f64, t: f64) -> f64 {
        self.input_gain() * (1.0 - x) * (self.omega * t).sin()
    }
    /// `(ẋ, ż, z̈)` at state `s = (x, z, ż)` under input `v` (N): the plant alone, so a
    /// different input law (the printed one of erratum E5) drives the same mechanics.
    pub fn plant(&self, s: &Vector3<f64>, v: f64) -> Vector3<f64> {
        let (z, zd) = (s[1], s[2]);
        Vector3::new(
            2.0 * zd * zd - 1.0,
            zd,
            (-self.b * zd - self.k * z + v) / self.m,
        )
    }
}

impl VectorField<3> for Ex442 {
    fn eval(&self, t: f64, s: &Vector3<f64>) -> Vector3<f64> {
        self.plant(s, self.input(s[0], t))
    }
    fn jacobian(&self, t: f64, s: &Vector3<f64>) -> SMatrix<f64, 3, 3> {
        let dv = -self.input_gain() * (self.omega * t).sin();
        SMatrix::<f64, 3, 3>::new(
            0.0,
            0.0,
            4.0 * s[2],
            0.0,
            0.0,
            1.0,
            dv / self.m,
            -self.k / self.m,
            -self.b / self.m,
        )
    }
}

impl PeriodicField<3> for Ex442 {
    fn period(&self) -> f64 {
        2.0 * PI / self.omega
    }
}
