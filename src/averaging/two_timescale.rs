//! The `T`-periodic steady state of a fast linear system, Theorem 4.4.2:
//! `ε ∂h/∂t = A h + g(t)`, `h(t + T) = h(t)`, unique when `A` is Hurwitz.

use crate::error::NumericsError;
use crate::model::from_fn::PeriodicFn;
use crate::numerics::linalg::eigenvalues;
use crate::numerics::periodic_orbit::{PeriodicOrbit, ShootingOptions, find_periodic_orbit};
use nalgebra::{SMatrix, SVector};

/// Largest real part of the eigenvalues of `a` (an error for non-finite entries).
pub fn spectral_abscissa<const K: usize>(a: &SMatrix<f64, K, K>) -> Result<f64, NumericsError> {
    Ok(eigenvalues(a)?
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max))
}

/// `h_T(t)` for `ε z' = A z + g(t)`, `g` of period `period` with switching phases
/// `breakpoints`. Errors if `A` is not Hurwitz, if `−max Re λ(A)·T/ε < 1e-8` (the
/// multiplier is 1 to working precision), or if `ε ≤ 0`. The system is linear, so
/// one Newton step of the shooting method is exact up to the integrator's error.
pub fn steady_state<const K: usize>(
    a: &SMatrix<f64, K, K>,
    eps: f64,
    g: impl Fn(f64) -> SVector<f64, K>,
    period: f64,
    breakpoints: &[f64],
    opts: &ShootingOptions,
) -> Result<PeriodicOrbit<K>, NumericsError> {
    crate::error::positive_arg("eps", eps)?;
    let abscissa = spectral_abscissa(a)?;
    if abscissa.is_nan() || abscissa >= 0.0 {
        return Err(NumericsError::InvalidArgument {
            name: "A (spectral abscissa)",
            value: abscissa,
            reason: "the fast system matrix must be Hurwitz",
        });
    }
    // The slowest multiplier e^{αT/ε} must differ from 1 in f64, or the periodic
    // solution is not isolated to working precision (α = −5e-324 returned the guess).
    let contraction = -abscissa * period / eps;
    if contraction.is_nan() || contraction < 1e-8 {
        return Err(NumericsError::InvalidArgument {
            name: "A (spectral abscissa)",
            value: abscissa,
            reason: "too close to 0 for this period and ε: need −max Re λ · T/ε ≥ 1e-8 for an isolated periodic solution",
        });
    }
    let a = *a;
    let f = PeriodicFn::new(period, move |t: f64, z: &SVector<f64, K>| {
        (a * z + g(t)) / eps
    })
    .map_err(|_| NumericsError::InvalidArgument {
        name: "period",
        value: period,
        reason: "must be finite and > 0",
    })?
    .with_breakpoints(breakpoints)
    .map_err(|_| NumericsError::InvalidArgument {
        name: "breakpoints",
        value: f64::NAN,
        reason: "phases must be increasing in (0, 1)",
    })?;
    find_periodic_orbit(&f, &SVector::zeros(), opts)
}
