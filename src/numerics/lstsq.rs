//! Affine least squares `y ≈ w₀ + W x`, with rank and fit-quality diagnostics.

use crate::error::NumericsError;
use nalgebra::{DMatrix, DVector};

/// `w₀`, `W` and how well they fit.
#[derive(Debug, Clone, PartialEq)]
pub struct AffineFit {
    /// Offset (length q).
    pub offset: DVector<f64>,
    /// Gain (q × p).
    pub gain: DMatrix<f64>,
    /// Coefficient of determination of each output row (1 − SS_res/SS_tot; NaN-free:
    /// a constant output gets 1 if fitted exactly, else 0).
    pub r_squared: Vec<f64>,
    /// Largest absolute residual of each output row.
    pub max_residual: Vec<f64>,
    /// Smallest singular value of the design `[1 X]` over its largest.
    pub conditioning: f64,
}

/// Fits `y_i ≈ w₀ + W x_i` by SVD least squares. `xs`: n × p, `ys`: n × q.
/// Errors if `n < p + 1`, on non-finite data, or if the design has rank < p + 1
/// (relative singular value below 1e-12), or if a coefficient overflows f64.
pub fn fit_affine(xs: &DMatrix<f64>, ys: &DMatrix<f64>) -> Result<AffineFit, NumericsError> {
    let (n, p) = xs.shape();
    let q = ys.ncols();
    if ys.nrows() != n {
        return Err(NumericsError::InvalidArgument {
            name: "ys",
            value: ys.nrows() as f64,
            reason: "must have one row per sample",
        });
    }
    if n < p + 1 {
        return Err(NumericsError::TooFewPoints {
            what: "affine fit",
            need: p + 1,
            got: n,
        });
    }
    if !xs.iter().chain(ys.iter()).all(|v| v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "data",
            value: f64::NAN,
            reason: "samples must be finite",
        });
    }
    let mut design = DMatrix::<f64>::zeros(n, p + 1);
    design.column_mut(0).fill(1.0);
    design.view_mut((0, 1), (n, p)).copy_from(xs);
    let svd = super::linalg::svd(&design)?;
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    let cond = if smax > 0.0 { smin / smax } else { 0.0 };
    // A NaN condition (NaN data) is singular too.
    if cond.is_nan() || cond <= 1e-12 {
        let rank = svd
            .singular_values
            .iter()
            .filter(|s| **s > 1e-12 * smax)
            .count();
        return Err(NumericsError::Singular {
            context: "affine least squares (design matrix)",
            rank,
            need: p + 1,
        });
    }
    // Outputs beyond 2^500 are fitted in units of a power of two (exact), so the sums of
    // squares behind r² cannot overflow (1e300 gave r² = 1 − ∞/∞ = NaN).
    let amax = ys.amax();
    let unit = if amax > 2f64.powi(500) {
        2f64.powi(amax.log2().floor() as i32)
    } else {
        1.0
    };
    let ys = &(ys / unit);
    let coef = svd
        .solve(ys, 1e-12 * smax)
        .map_err(|_| NumericsError::Singular {
            context: "affine least squares",
            rank: 0,
            need: p + 1,
        })?;
    let pred = &design * &coef;
    let mut r2 = Vec::with_capacity(q);
    let mut maxr = Vec::with_capacity(q);
    for j in 0..q {
        let y = ys.column(j);
        let mean = y.mean();
        let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
        let res: Vec<f64> = y
            .iter()
            .zip(pred.column(j).iter())
            .map(|(a, b)| a - b)
            .collect();
        let ss_res: f64 = res.iter().map(|r| r * r).sum();
        r2.push(if ss_tot > 0.0 {
            1.0 - ss_res / ss_tot
        } else if ss_res == 0.0 {
            1.0
        } else {
            0.0
        });
        maxr.push(res.iter().fold(0.0f64, |m, r| m.max(r.abs())));
    }
    let fit = AffineFit {
        offset: coef.row(0).transpose() * unit,
        gain: coef.rows(1, p).transpose() * unit,
        r_squared: r2,
        max_residual: maxr.iter().map(|r| r * unit).collect(),
        conditioning: cond,
    };
    let outputs = fit.offset.iter().chain(fit.gain.iter());
    if let Some(&bad) = outputs
        .chain(&fit.r_squared)
        .chain(&fit.max_residual)
        .find(|v| !v.is_finite())
    {
        return Err(NumericsError::InvalidArgument {
            name: "affine fit coefficient",
            value: bad,
            reason: "overflows f64: rescale the samples",
        });
    }
    Ok(fit)
}
