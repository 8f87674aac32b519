//! A field written once, evaluated over every number type: `f64` for the
//! floating-point path, intervals for enclosures, Taylor series of intervals for the
//! validated integrator, duals for its variational equation.
//!
//! The time dependence is a sinusoidal forcing carried as `s = sin(ωt)`,
//! `c = cos(ωt)`: the field is a polynomial (or any [`Ring`] expression) in
//! `(x, s, c)`, so no transcendental function of an interval enters the field. The
//! integrator supplies `s` and `c` (their Taylor series, with `sin`/`cos` of the step's
//! phase enclosed by [`super::trig`]).

use super::ring::Ring;
use inari::Interval;

/// `x' = f(x, sin ωt, cos ωt)` with period `2π/ω`.
pub trait CertifiedField<const N: usize> {
    /// An enclosure of the period.
    fn period(&self) -> Interval;
    /// An enclosure of `ω = 2π/period` (rad per unit time).
    fn omega(&self) -> Interval;
    /// `f(x; s, c)`.
    fn eval<R: Ring>(&self, x: &[R; N], s: &R, c: &R) -> [R; N];
}
