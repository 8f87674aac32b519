//! Convergence studies: orders by slope over a sweep, not by one point.
//!
//! From values `e_i` measured at parameters `T_i` we fit `e ≈ k·T^p` by least
//! squares on `(ln T, ln e)` and report the RMS residual of that line, so a
//! check can tell a clean order from noise, and the local slopes between
//! successive points, so a reader sees where the asymptotic regime begins.

use crate::error::NumericsError;
use serde::Serialize;

/// Most values of a [`Sweep`] (a convergence study uses a handful; the values are stored).
pub const MAX_SWEEP_VALUES: usize = 1 << 16;

/// A sweep's length against [`MAX_SWEEP_VALUES`], before anything is allocated.
fn check_sweep_len(n: f64) -> Result<(), NumericsError> {
    if n > MAX_SWEEP_VALUES as f64 {
        return Err(NumericsError::WorkLimit {
            limit: "convergence::MAX_SWEEP_VALUES (a constant: ask for fewer values)",
            needed: n,
            allowed: MAX_SWEEP_VALUES as f64,
        });
    }
    Ok(())
}

/// A validated sweep of a small positive parameter (a period `T`, a ratio `ε`). As JSON
/// `{"values": [...]}`; read back through [`Sweep::new`], so a sweep read from a file is
/// validated like one built in code.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(try_from = "SweepValues")]
pub struct Sweep {
    values: Vec<f64>,
}

/// A sweep's values as read, before [`Sweep::new`] checks them.
#[derive(serde::Deserialize)]
struct SweepValues {
    values: Vec<f64>,
}

impl TryFrom<SweepValues> for Sweep {
    type Error = NumericsError;
    fn try_from(v: SweepValues) -> Result<Self, NumericsError> {
        Sweep::new(v.values)
    }
}

impl Sweep {
    /// At least 3 and at most [`MAX_SWEEP_VALUES`] values, all finite and > 0, strictly decreasing or increasing.
    pub fn new(values: Vec<f64>) -> Result<Self, NumericsError> {
        check_sweep_len(values.len() as f64)?;
        if values.len() < 3 {
            return Err(NumericsError::TooFewPoints {
                what: "sweep",
                need: 3,
                got: values.len(),
            });
        }
        for &v in &values {
            if !(v.is_finite() && v > 0.0) {
                return Err(NumericsError::InvalidArgument {
                    name: "sweep value",
                    value: v,
                    reason: "must be finite and > 0",
                });
            }
        }
        let inc = values.windows(2).all(|w| w[1] > w[0]);
        let dec = values.windows(2).all(|w| w[1] < w[0]);
        if !(inc || dec) {
            return Err(NumericsError::InvalidArgument {
                name: "sweep",
                value: values[1],
                reason: "values must be strictly monotone",
            });
        }
        Ok(Self { values })
    }

    /// `start, start·ratio, …` (n values, 3 ≤ n ≤ [`MAX_SWEEP_VALUES`]).
    pub fn geometric(start: f64, ratio: f64, n: usize) -> Result<Self, NumericsError> {
        if !(ratio.is_finite() && ratio > 0.0 && ratio != 1.0) {
            return Err(NumericsError::InvalidArgument {
                name: "ratio",
                value: ratio,
                reason: "must be finite, > 0 and ≠ 1",
            });
        }
        // The count is checked before the values are allocated (2^32 of them aborted).
        check_sweep_len(n as f64)?;
        Self::new((0..n).map(|k| start * ratio.powi(k as i32)).collect())
    }

    /// `2^-k` for k in `k_min..=k_max`, largest first (at most [`MAX_SWEEP_VALUES`]
    /// values; `2^-k` must be a positive finite f64, so −1023 ≤ k ≤ 1074).
    pub fn dyadic(k_min: i32, k_max: i32) -> Result<Self, NumericsError> {
        check_sweep_len(k_max as f64 - k_min as f64 + 1.0)?;
        Self::new((k_min..=k_max).map(|k| 2f64.powi(-k)).collect())
    }

    /// The sweep's values, in order (the parameter's unit).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// max / min of the sweep.
    pub fn span(&self) -> f64 {
        let max = self.values.iter().copied().fold(f64::MIN, f64::max);
        let min = self.values.iter().copied().fold(f64::MAX, f64::min);
        max / min
    }
}

/// `e ≈ k·T^p` fitted on log–log axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PowerLawFit {
    /// The fitted order `p`.
    #[serde(with = "crate::json::reals")]
    pub order: f64,
    /// The fitted constant `k`.
    #[serde(with = "crate::json::reals")]
    pub constant: f64,
    /// RMS of the residuals of `ln e` about the line (0 for an exact power law).
    #[serde(with = "crate::json::reals")]
    pub rms_log_residual: f64,
    /// Standard error of the fitted order from the regression,
    /// `√(Σ r_i²/(n − 2) / Σ (ln T_i − mean)²)`: how far the scatter of the points lets
    /// the slope move. 0 for an exact power law (the points' own errors then decide).
    #[serde(with = "crate::json::reals")]
    pub order_std_error: f64,
    /// `ln(e_{i+1}/e_i) / ln(T_{i+1}/T_i)` between successive points.
    #[serde(with = "crate::json::reals")]
    pub local_slopes: Vec<f64>,
    /// `max_i e_i / T_i^p`: the constant that bounds every point.
    #[serde(with = "crate::json::reals")]
    pub max_constant: f64,
}

impl PowerLawFit {
    /// Half-width of the 95 % confidence interval of the order: Student's t quantile for
    /// `n − 2` degrees of freedom times the standard error (with 5 points, 3.18 standard
    /// errors, not 2). The scatter about the line includes any curvature of the
    /// pre-asymptotic range, so a drifting slope widens it.
    pub fn order_half_width(&self) -> f64 {
        student_t_975(self.local_slopes.len().saturating_sub(1)) * self.order_std_error
    }
}

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom (two-sided 95 %),
/// from the standard table; the normal 1.96 beyond 30.
pub fn student_t_975(dof: usize) -> f64 {
    const T: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    match dof {
        0 => f64::INFINITY,
        d if d <= 30 => T[d - 1],
        _ => 1.96,
    }
}

/// Least-squares fit of `ln e = ln k + p ln T`.
pub fn fit_power_law(params: &[f64], values: &[f64]) -> Result<PowerLawFit, NumericsError> {
    if params.len() != values.len() {
        return Err(NumericsError::InvalidArgument {
            name: "values",
            value: values.len() as f64,
            reason: "must have as many entries as the parameters",
        });
    }
    if params.len() < 3 {
        return Err(NumericsError::TooFewPoints {
            what: "power-law fit",
            need: 3,
            got: params.len(),
        });
    }
    for (&t, &e) in params.iter().zip(values) {
        if !(t.is_finite() && t > 0.0) {
            return Err(NumericsError::InvalidArgument {
                name: "parameter",
                value: t,
                reason: "must be finite and > 0 for a log-log fit",
            });
        }
        if !(e.is_finite() && e > 0.0) {
            return Err(NumericsError::InvalidArgument {
                name: "value",
                value: e,
                reason: "must be finite and > 0 for a log-log fit",
            });
        }
    }
    let n = params.len() as f64;
    let lx: Vec<f64> = params.iter().map(|t| t.ln()).collect();
    let ly: Vec<f64> = values.iter().map(|e| e.ln()).collect();
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxx: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return Err(NumericsError::Singular {
            context: "power-law fit (all parameters equal)",
            rank: 1,
            need: 2,
        });
    }
    let sxy: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let p = sxy / sxx;
    let lnk = my - p * mx;
    let ssr = lx
        .iter()
        .zip(&ly)
        .map(|(x, y)| (y - lnk - p * x).powi(2))
        .sum::<f64>();
    let rms = (ssr / n).sqrt();
    let order_std_error = (ssr / (n - 2.0) / sxx).sqrt();
    let local_slopes = lx
        .windows(2)
        .zip(ly.windows(2))
        .map(|(x, y)| (y[1] - y[0]) / (x[1] - x[0]))
        .collect();
    let max_constant = params
        .iter()
        .zip(values)
        .map(|(t, e)| e / t.powf(p))
        .fold(0.0, f64::max);
    Ok(PowerLawFit {
        order: p,
        constant: lnk.exp(),
        rms_log_residual: rms,
        order_std_error,
        local_slopes,
        max_constant,
    })
}
