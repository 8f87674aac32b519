//! Layer 1: models as plain data implementing small traits.
//!
//! A model never integrates itself (DESIGN.md): it only evaluates its field.
//! Time `t` is in seconds; a periodic field states its period `T` explicitly,
//! so that a thesis forcing printed `sin(t/T)` is a field of period `2πT`.

pub mod brockett;
pub mod catalogue;
pub mod closed_loop;
pub mod from_fn;

use nalgebra::{SMatrix, SVector};

/// A (possibly time-varying) vector field `x' = f(t, x)` on `R^N`.
pub trait VectorField<const N: usize> {
    /// `f(t, x)`. Must not allocate: it runs inside every integrator stage.
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N>;

    /// `∂f/∂x (t, x)`, used by the variational equations of the period map.
    ///
    /// The default is a central difference with step `h_j = ε^{1/3}·max(1, |x_j|)`,
    /// whose truncation and round-off errors balance at about `ε^{2/3} ≈ 4e-11`
    /// relative; models with a cheap analytic Jacobian override it.
    fn jacobian(&self, t: f64, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        central_difference_jacobian(|y| self.eval(t, y), x)
    }
}

/// A vector field that is periodic in `t`: `f(t + T, x) = f(t, x)`.
pub trait PeriodicField<const N: usize>: VectorField<N> {
    /// The period `T` in seconds (> 0).
    fn period(&self) -> f64;

    /// Phases `s ∈ (0, 1)` at which `f` is discontinuous in `t` (switches of a
    /// PWM or sawtooth input), in increasing order. The integrator stops at
    /// `t = (k + s)·T` so that no step straddles a switch.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// A control system `x' = f(x, u)` with state in `R^N` and input in `R^M` (eq. (4.11)).
pub trait ControlSystem<const N: usize, const M: usize> {
    fn eval(&self, x: &SVector<f64, N>, u: &SVector<f64, M>) -> SVector<f64, N>;
}

/// A periodic input parametrization `u = g(v, t/T)` (eq. (4.12)), `v ∈ R^P`, `u ∈ R^M`.
pub trait Parametrization<const P: usize, const M: usize> {
    /// The period `T` of the input, seconds.
    fn period(&self) -> f64;
    /// `g(v, t/T)` at time `t`.
    fn eval(&self, v: &SVector<f64, P>, t: f64) -> SVector<f64, M>;
    /// Switching phases in `(0, 1)`, as [`PeriodicField::breakpoints`].
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// A static feedback `v = h(x)` (eq. (4.15)).
pub trait Feedback<const N: usize, const P: usize> {
    fn eval(&self, x: &SVector<f64, N>) -> SVector<f64, P>;
}

/// Central-difference Jacobian of `f` at `x`; see [`VectorField::jacobian`].
pub fn central_difference_jacobian<const N: usize, const K: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, K>,
    x: &SVector<f64, N>,
) -> SMatrix<f64, K, N> {
    let mut j = SMatrix::<f64, K, N>::zeros();
    let base = f64::EPSILON.cbrt();
    for c in 0..N {
        let h = base * x[c].abs().max(1.0);
        let mut xp = *x;
        let mut xm = *x;
        xp[c] += h;
        xm[c] -= h;
        let col = (f(&xp) - f(&xm)) / (xp[c] - xm[c]);
        j.set_column(c, &col);
    }
    j
}

impl<const N: usize, F: VectorField<N> + ?Sized> VectorField<N> for &F {
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (**self).eval(t, x)
    }
    fn jacobian(&self, t: f64, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        (**self).jacobian(t, x)
    }
}

impl<const N: usize, F: PeriodicField<N> + ?Sized> PeriodicField<N> for &F {
    fn period(&self) -> f64 {
        (**self).period()
    }
    fn breakpoints(&self) -> Vec<f64> {
        (**self).breakpoints()
    }
}
