//! Equilibria of autonomous fields by Newton's method.

use super::periodic_orbit::solve;
use crate::error::NumericsError;
use crate::model::VectorField;
use nalgebra::SVector;

/// A zero of `f(0, ·)` near `guess`: Newton with the field's Jacobian, stopping at
/// `‖f‖∞ ≤ tol`. Errors on a singular Jacobian or after 50 iterations.
pub fn equilibrium<const N: usize, F: VectorField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    tol: f64,
) -> Result<SVector<f64, N>, NumericsError> {
    let mut x = *guess;
    for it in 0..50 {
        let r = f.eval(0.0, &x);
        if r.amax() <= tol {
            return Ok(x);
        }
        let j = f.jacobian(0.0, &x);
        let dx = solve(&j, &(-r)).ok_or(NumericsError::Singular {
            context: "Newton for an equilibrium (singular Jacobian)",
            rank: N.saturating_sub(1),
            need: N,
        })?;
        x += dx;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(NumericsError::NewtonDidNotConverge {
                iterations: it + 1,
                residual: f64::INFINITY,
            });
        }
    }
    Err(NumericsError::NewtonDidNotConverge {
        iterations: 50,
        residual: f.eval(0.0, &x).amax(),
    })
}
