//! A field written once, evaluated over every number type: `f64` for the
//! floating-point path, intervals for enclosures, Taylor series of intervals for the
//! validated integrator, duals for its variational equation.
//!
//! The time dependence is a sinusoidal forcing carried as `s = sin(ωt)`,
//! `c = cos(ωt)`, and, for piecewise fields (a PWM or sawtooth input), the index of
//! the piece of the period: the field is a polynomial (or any [`Ring`] expression) in
//! `(x, s, c)` on each piece, so no transcendental function of an interval enters the
//! field. The integrator supplies `s` and `c` (their Taylor series, with `sin`/`cos`
//! of the step's phase enclosed by [`super::trig`]) and never lets a step straddle a
//! switch.

use super::ring::Ring;
use inari::Interval;

/// Where in the period the field is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phase<R> {
    /// `sin ωt`.
    pub s: R,
    /// `cos ωt`.
    pub c: R,
    /// The piece of the period: `k` on `[b_{k−1}, b_k)·period`, with `b` the
    /// [`CertifiedField::breakpoints`] and `b_{−1} = 0` (always 0 for a smooth field).
    pub piece: usize,
}

/// `x' = f(x; sin ωt, cos ωt, piece)` with period `2π/ω`.
pub trait CertifiedField<const N: usize> {
    /// An enclosure of the period.
    fn period(&self) -> Interval;
    /// An enclosure of `ω = 2π/period` (rad per unit time).
    fn omega(&self) -> Interval;
    /// Fractions of the period in `(0, 1)`, increasing, at which the field switches
    /// from one piece to the next (the switching times `b·period` are then enclosed
    /// from the period's enclosure). Empty for a smooth field.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }
    /// `f(x; phase)`.
    fn eval<R: Ring>(&self, x: &[R; N], p: &Phase<R>) -> [R; N];
}

/// The piece of the period that phase `fraction ∈ [0, 1)` lies in.
pub fn piece_at(breakpoints: &[f64], fraction: f64) -> usize {
    breakpoints.iter().take_while(|&&b| fraction >= b).count()
}

/// The field on `f64` at time `t` (ω and the period at their midpoints): the
/// floating-point path of a field written once. `t` in the field's time unit.
pub fn eval_at<F: CertifiedField<N>, const N: usize>(f: &F, t: f64, x: &[f64; N]) -> [f64; N] {
    let (w, p) = (f.omega().mid(), f.period().mid());
    let piece = piece_at(f.breakpoints(), (t / p).rem_euclid(1.0));
    let (s, c) = (w * t).sin_cos();
    f.eval(x, &Phase { s, c, piece })
}

/// `∂f/∂x` at time `t` by dual numbers (row `i`: `∂f_i/∂x_j`), on the same
/// expression as [`eval_at`].
pub fn jacobian_at<F: CertifiedField<N>, const N: usize>(
    f: &F,
    t: f64,
    x: &[f64; N],
) -> [[f64; N]; N] {
    use super::ring::Dual;
    let (w, p) = (f.omega().mid(), f.period().mid());
    let piece = piece_at(f.breakpoints(), (t / p).rem_euclid(1.0));
    let (s, c) = (w * t).sin_cos();
    let xd: [Dual<f64, N>; N] = std::array::from_fn(|i| Dual {
        v: x[i],
        d: std::array::from_fn(|j| if i == j { 1.0 } else { 0.0 }),
    });
    let phase = Phase {
        s: Dual::lift(s),
        c: Dual::lift(c),
        piece,
    };
    f.eval(&xd, &phase).map(|d| d.d)
}
