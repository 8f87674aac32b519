//! Systems for Brockett's necessary condition (thesis ref. \[12\]), with rigorous Jacobian bounds.
//!
//! The condition: if `x' = f(x, u)`, `f(0, 0) = 0`, is stabilizable by a
//! continuous static feedback, then the image `f(N)` of every neighbourhood `N`
//! of `(0, 0)` contains a neighbourhood of `0 ∈ R^n`. A certificate that it
//! fails is a point `w` near `0` with a proven lower bound `dist(w, f(N)) > 0`.

use super::ControlSystem;
use crate::error::NumericsError;
use nalgebra::{SVector, Vector1, Vector2, Vector3};

/// A control system that bounds, over a box of `(x, u)`, the Euclidean norm of
/// each column of its Jacobian `∂f/∂(x, u)`. Then for `p, c` in the box
/// `‖f(p) − f(c)‖ ≤ Σ_j L_j |p_j − c_j|` (mean-value theorem, column by column).
pub trait ColumnBounds<const N: usize, const M: usize>: ControlSystem<N, M> {
    /// `out[j] ≥ sup_box ‖∂f/∂p_j‖₂`, with `p = (x, u)` and the box `[lo, hi]`: all three
    /// of length N + M, else an `InvalidArgument` error (see [`check_joint_len`]).
    fn column_bounds(&self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> Result<(), NumericsError>;
}

/// Every slice of a joint point `p = (x, u)` has length `N + M` (a shorter one panicked
/// on indexing).
pub fn check_joint_len<const N: usize, const M: usize>(
    slices: &[&[f64]],
) -> Result<(), NumericsError> {
    for s in slices {
        if s.len() != N + M {
            return Err(NumericsError::InvalidArgument {
                name: "joint point (x, u) length",
                value: s.len() as f64,
                reason: "must be N + M (state and input dimensions)",
            });
        }
    }
    Ok(())
}

fn amax(lo: f64, hi: f64) -> f64 {
    lo.abs().max(hi.abs())
}

/// Example 4.3.3's `x' = u`, `y' = u³` as a Brockett system (state `(x, y)`, input `u`).
pub use super::catalogue::CubicPair;

impl ColumnBounds<2, 1> for CubicPair {
    fn column_bounds(&self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> Result<(), NumericsError> {
        check_joint_len::<2, 1>(&[lo, hi, out])?;
        let u = amax(lo[2], hi[2]);
        out[0] = 0.0;
        out[1] = 0.0;
        out[2] = (1.0 + 9.0 * u.powi(4)).sqrt();
        Ok(())
    }
}

/// Brockett's nonholonomic integrator: `x' = u₁`, `y' = u₂`, `z' = x u₂ − y u₁`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NonholonomicIntegrator;

impl ControlSystem<3, 2> for NonholonomicIntegrator {
    fn eval(&self, s: &Vector3<f64>, u: &Vector2<f64>) -> Vector3<f64> {
        Vector3::new(u[0], u[1], s[0] * u[1] - s[1] * u[0])
    }
}

impl ColumnBounds<3, 2> for NonholonomicIntegrator {
    fn column_bounds(&self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> Result<(), NumericsError> {
        check_joint_len::<3, 2>(&[lo, hi, out])?;
        let (x, y) = (amax(lo[0], hi[0]), amax(lo[1], hi[1]));
        let (u1, u2) = (amax(lo[3], hi[3]), amax(lo[4], hi[4]));
        out[0] = u2;
        out[1] = u1;
        out[2] = 0.0;
        out[3] = (1.0 + y * y).sqrt();
        out[4] = (1.0 + x * x).sqrt();
        Ok(())
    }
}

/// `x' = −x + u₁`, `y' = u₂`: fully actuated, satisfies Brockett's condition (a control).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FullyActuated;

impl ControlSystem<2, 2> for FullyActuated {
    fn eval(&self, s: &Vector2<f64>, u: &Vector2<f64>) -> Vector2<f64> {
        Vector2::new(-s[0] + u[0], u[1])
    }
}

impl ColumnBounds<2, 2> for FullyActuated {
    fn column_bounds(&self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> Result<(), NumericsError> {
        check_joint_len::<2, 2>(&[lo, hi, out])?;
        out.copy_from_slice(&[1.0, 0.0, 1.0, 1.0]);
        Ok(())
    }
}

/// `x' = u` in one dimension: trivially satisfies the condition.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Integrator1;

impl ControlSystem<1, 1> for Integrator1 {
    fn eval(&self, _s: &Vector1<f64>, u: &Vector1<f64>) -> Vector1<f64> {
        *u
    }
}

impl ColumnBounds<1, 1> for Integrator1 {
    fn column_bounds(&self, lo: &[f64], hi: &[f64], out: &mut [f64]) -> Result<(), NumericsError> {
        check_joint_len::<1, 1>(&[lo, hi, out])?;
        out[0] = 0.0;
        out[1] = 1.0;
        Ok(())
    }
}

/// `f` at a joint point `p = (x, u)` of length `N + M` (else an `InvalidArgument` error).
pub fn eval_joint<const N: usize, const M: usize, S: ControlSystem<N, M>>(
    s: &S,
    p: &[f64],
) -> Result<SVector<f64, N>, NumericsError> {
    check_joint_len::<N, M>(&[p])?;
    let x = SVector::<f64, N>::from_iterator(p[..N].iter().copied());
    let u = SVector::<f64, M>::from_iterator(p[N..N + M].iter().copied());
    Ok(s.eval(&x, &u))
}
