//! The closed loop of Theorem 4.3.1: `x' = f(x, g(h(x), t/T))`, eqs. (4.13) and (4.15).

use super::{ControlSystem, Feedback, Parametrization, PeriodicField, VectorField};
use nalgebra::SVector;
use std::marker::PhantomData;

/// `f_gh(x, t/T) = f(x, g(h(x), t/T))`; periodic with the parametrization's period.
///
/// The feedback is evaluated continuously in time (v = h(x(t))), the reading of
/// Theorem 4.3.1; a wingbeat-by-wingbeat update would be a sampled-data loop.
pub struct ClosedLoop<S, G, H, const M: usize, const P: usize> {
    /// The control system `f(x, u)` (4.11).
    pub system: S,
    /// The periodic input parametrization `g(v, t/T)` (4.12); its period is the loop's.
    pub input: G,
    /// The feedback `v = h(x)` (4.15).
    pub feedback: H,
    _dims: PhantomData<([(); M], [(); P])>,
}

impl<S, G, H, const M: usize, const P: usize> ClosedLoop<S, G, H, M, P> {
    /// The loop `x' = f(x, g(h(x), t/T))` of the three parts.
    pub fn new(system: S, input: G, feedback: H) -> Self {
        Self {
            system,
            input,
            feedback,
            _dims: PhantomData,
        }
    }
}

impl<const N: usize, const M: usize, const P: usize, S, G, H> VectorField<N>
    for ClosedLoop<S, G, H, M, P>
where
    S: ControlSystem<N, M>,
    G: Parametrization<P, M>,
    H: Feedback<N, P>,
{
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let v = self.feedback.eval(x);
        let u = self.input.eval(&v, t);
        self.system.eval(x, &u)
    }
}

impl<const N: usize, const M: usize, const P: usize, S, G, H> PeriodicField<N>
    for ClosedLoop<S, G, H, M, P>
where
    S: ControlSystem<N, M>,
    G: Parametrization<P, M>,
    H: Feedback<N, P>,
{
    fn period(&self) -> f64 {
        self.input.period()
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.input.breakpoints()
    }
}
