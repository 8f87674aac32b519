//! Layer 2: models as plain data implementing small traits.
//!
//! A model never integrates itself (DESIGN.md): it only evaluates its field.
//! Time `t` is in seconds; a periodic field states its period `T` explicitly,
//! so that a thesis forcing printed `sin(t/T)` is a field of period `2πT`.

pub mod brockett;
pub mod catalogue;
pub mod closed_loop;
pub mod from_fn;

use nalgebra::SVector;

/// The field traits live with the solvers that integrate them (numerics knows no
/// model); every model implements them.
pub use crate::numerics::field::{PeriodicField, VectorField};

/// A control system `x' = f(x, u)` with state in `R^N` and input in `R^M` (eq. (4.11)).
pub trait ControlSystem<const N: usize, const M: usize> {
    /// `f(x, u)`: the state's rate (state units per second).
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
    /// `h(x)`: the input parameters at state `x`.
    fn eval(&self, x: &SVector<f64, N>) -> SVector<f64, P>;
}
