//! The two traits every solver here works on: a vector field `x' = f(t, x)` and a
//! `T`-periodic one. They are defined with the solvers, below the models, so that
//! the dependency runs one way: `model` implements them and may use numerics
//! (roots, differences), numerics never names a model.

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
        super::differences::central_jacobian_balanced(|y| self.eval(t, y), x)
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
