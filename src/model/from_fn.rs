//! Closures as models: the generic API for a user's own system.
//!
//! ```
//! use flapping_flight::model::from_fn::PeriodicFn;
//! use nalgebra::Vector1;
//! // x' = -x + cos(2πt/T)², period T = 0.1 s
//! let f = PeriodicFn::new(0.1, |t: f64, x: &Vector1<f64>| {
//!     Vector1::new(-x[0] + (2.0 * std::f64::consts::PI * t / 0.1).cos().powi(2))
//! }).unwrap();
//! ```

use super::closed_loop::ClosedLoop;
use super::{ControlSystem, Feedback, Parametrization, PeriodicField, VectorField};
use crate::error::{ModelError, positive};
use nalgebra::SVector;

fn validate_phases(phases: &[f64]) -> Result<Vec<f64>, ModelError> {
    crate::numerics::validate_phases(phases).map_err(|e| {
        let value = match e {
            crate::error::NumericsError::InvalidArgument { value, .. } => value,
            _ => f64::NAN,
        };
        ModelError::InvalidParameter {
            name: "breakpoints",
            value,
            reason: "phases must be finite, increasing, in (0, 1)",
        }
    })?;
    Ok(phases.to_vec())
}

/// A time-varying (not necessarily periodic) field from a closure `f(t, x)`.
pub struct FnField<F> {
    f: F,
}

impl<F> FnField<F> {
    /// The field `x' = f(t, x)` of the closure `f`.
    pub fn new(f: F) -> Self {
        Self { f }
    }
}

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>> VectorField<N>
    for FnField<F>
{
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.f)(t, x)
    }
}

/// A `T`-periodic field from a closure `f(t, x)`; the closure must really be periodic.
pub struct PeriodicFn<F> {
    f: F,
    period: f64,
    breakpoints: Vec<f64>,
}

impl<F> PeriodicFn<F> {
    /// Errors if `period` is not finite and > 0.
    pub fn new(period: f64, f: F) -> Result<Self, ModelError> {
        Ok(Self {
            f,
            period: positive("period", period)?,
            breakpoints: Vec::new(),
        })
    }
    /// Switching phases in (0, 1), increasing.
    pub fn with_breakpoints(mut self, phases: &[f64]) -> Result<Self, ModelError> {
        self.breakpoints = validate_phases(phases)?;
        Ok(self)
    }
}

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>> VectorField<N>
    for PeriodicFn<F>
{
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.f)(t, x)
    }
}

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>> PeriodicField<N>
    for PeriodicFn<F>
{
    fn period(&self) -> f64 {
        self.period
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.breakpoints.clone()
    }
}

/// `x' = f(x, u)` from a closure.
pub struct ControlFn<F>(pub F);

impl<const N: usize, const M: usize, F> ControlSystem<N, M> for ControlFn<F>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>,
{
    fn eval(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N> {
        (self.0)(x, u)
    }
}

/// `t/T mod 1` in `[0, 1)` for a finite `t` (NaN for a NaN or infinite `t`).
///
/// `(t/T).rem_euclid(1)` rounds a tiny negative phase up to 1 and is NaN when `t/T`
/// overflows; those cases take the exact `t mod T` (fmod is exact) instead, and a
/// phase that still rounds to 1 is 0 (the same point of the period).
fn phase(t: f64, period: f64) -> f64 {
    let s = (t / period).rem_euclid(1.0);
    if (0.0..1.0).contains(&s) || !t.is_finite() {
        return s;
    }
    let s = t.rem_euclid(period) / period;
    if (0.0..1.0).contains(&s) { s } else { 0.0 }
}

/// `u = g(v, t/T)` from a closure `g(v, phase)` with `phase = t/T mod 1 ∈ [0, 1)`.
pub struct ParamFn<F> {
    g: F,
    period: f64,
    breakpoints: Vec<f64>,
}

impl<F> ParamFn<F> {
    /// The parametrization `u = g(v, t/T)` of period `period` (s) from the closure
    /// `g(v, phase)`, `phase ∈ [0, 1)`; errors if `period` is not finite and > 0.
    pub fn new(period: f64, g: F) -> Result<Self, ModelError> {
        Ok(Self {
            g,
            period: positive("period", period)?,
            breakpoints: Vec::new(),
        })
    }
    /// Switching phases of `g` in (0, 1), increasing (where `g` jumps in `τ`).
    pub fn with_breakpoints(mut self, phases: &[f64]) -> Result<Self, ModelError> {
        self.breakpoints = validate_phases(phases)?;
        Ok(self)
    }
}

impl<const P: usize, const M: usize, F> Parametrization<P, M> for ParamFn<F>
where
    F: Fn(&SVector<f64, P>, f64) -> SVector<f64, M>,
{
    fn period(&self) -> f64 {
        self.period
    }
    fn eval(&self, v: &SVector<f64, P>, t: f64) -> SVector<f64, M> {
        (self.g)(v, phase(t, self.period))
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.breakpoints.clone()
    }
}

/// `v = h(x)` from a closure.
pub struct FeedbackFn<F>(pub F);

impl<const N: usize, const P: usize, F: Fn(&SVector<f64, N>) -> SVector<f64, P>> Feedback<N, P>
    for FeedbackFn<F>
{
    fn eval(&self, x: &SVector<f64, N>) -> SVector<f64, P> {
        (self.0)(x)
    }
}

/// The closed loop of Theorem 4.3.1, `x' = f(x, g(h(x), t/T))` (eqs. (4.11), (4.12),
/// (4.15)), from three closures: the control system `f(x, u)` (`x ∈ R^N`, `u ∈ R^M`), the
/// parametrization `g(v, τ)` with `τ = t/T mod 1 ∈ [0, 1)` (`v ∈ R^P`), and the feedback
/// `h(x)`. `period` is `T` (s). Errors if `period` is not finite and > 0.
///
/// ```
/// use flapping_flight::model::from_fn::control_loop;
/// use flapping_flight::model::VectorField;
/// use nalgebra::{Vector1, Vector2};
/// use std::f64::consts::PI;
/// // x' = u, y' = u² − 2y with u = v + sin 2πτ and v = −x.
/// let f = control_loop(
///     0.01,
///     |x: &Vector2<f64>, u: &Vector1<f64>| Vector2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
///     |v: &Vector1<f64>, tau: f64| Vector1::new(v[0] + (2.0 * PI * tau).sin()),
///     |x: &Vector2<f64>| Vector1::new(-x[0]),
/// )
/// .unwrap();
/// assert_eq!(f.eval(0.0, &Vector2::new(1.0, 0.0)), Vector2::new(-1.0, 1.0));
/// ```
#[allow(clippy::type_complexity)]
pub fn control_loop<const N: usize, const M: usize, const P: usize, F, G, H>(
    period: f64,
    f: F,
    g: G,
    h: H,
) -> Result<ClosedLoop<ControlFn<F>, ParamFn<G>, FeedbackFn<H>, M, P>, ModelError>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, M>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, M>,
    H: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    Ok(ClosedLoop::new(
        ControlFn(f),
        ParamFn::new(period, g)?,
        FeedbackFn(h),
    ))
}
