//! The generic averaging study's verdicts: Evidence for every bullet of Lemma 4.2.1
//! that applies, from a [`StudyResult`] (the study itself, a user's own `T`-periodic
//! field, its averaged field and a sweep of `T`, runs in [`crate::averaging::study`]).
//!
//! This is the code path every chapter-4 example goes through; see
//! `examples/custom_system.rs` for a system that is not in the thesis.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::numerics::convergence::{PowerLawFit, fit_power_law};
use crate::numerics::periodic_orbit::SpectralRadius;

/// Order tolerance of the acceptance rule: fitted order `1 ± 0.1`.
pub const ORDER_TOLERANCE: f64 = 0.1;
/// RMS residual of `ln e` about the fitted line below which the power law is
/// called clean (a 5 % scatter); above it the sweep has not settled.
pub const CLEAN_FIT_RMS: f64 = 0.05;
/// Smallest span `max T / min T` accepted for an order claim.
pub const MIN_SPAN: f64 = 50.0;

pub use crate::averaging::study::{AveragingStudy, StudyPoint, StudyResult, run_study};

/// Adds a sweep's values and a fit's figures to a record.
pub fn with_sweep_figures(
    mut e: Evidence,
    parameter: &str,
    what: &str,
    params: &[f64],
    values: &[f64],
    fit: &PowerLawFit,
) -> Evidence {
    e = e
        .figure("fitted order", fit.order)
        .figure_with_floor("standard error of the order", fit.order_std_error, 1e-6)
        .figure("fitted constant k", fit.constant)
        .figure(format!("max {what}/{parameter}^p"), fit.max_constant)
        .figure("rms log residual", fit.rms_log_residual)
        .figure(
            format!("sweep span (max/min {parameter})"),
            params_span(params),
        );
    for (i, (p, v)) in params.iter().zip(values).enumerate() {
        e = e.detail(
            format!(
                "{what} at {parameter}={}",
                crate::evidence::round_sig(*p, 3, 0.0)
            ),
            *v,
        );
        if i > 0 {
            e = e.detail(
                format!(
                    "local slope to {parameter}={}",
                    crate::evidence::round_sig(*p, 3, 0.0)
                ),
                fit.local_slopes[i - 1],
            );
        }
    }
    e
}

fn params_span(p: &[f64]) -> f64 {
    let max = p.iter().copied().fold(f64::MIN, f64::max);
    let min = p.iter().copied().fold(f64::MAX, f64::min);
    max / min
}

/// The order requirement shared by every O(T) claim: fitted order within
/// `±ORDER_TOLERANCE` of `expected` (numerical, with two standard errors of the slope),
/// a clean fit (a quality gate chosen by this crate: regression), a span of at least
/// `MIN_SPAN` (fixed by the sweep's design: demonstration).
pub fn require_order(
    e: Evidence,
    fit: &PowerLawFit,
    expected: f64,
    span: f64,
    source: &str,
) -> Evidence {
    e.within(
        format!("|fitted order − {expected}| ≤ {ORDER_TOLERANCE}"),
        source.to_string(),
        fit.order,
        expected,
        ORDER_TOLERANCE,
    )
    .error(
        fit.order_half_width(),
        "the 95 % half-width of the log–log slope: Student's t (n − 2 dof) × its standard error",
    )
    .at_most(
        format!("rms log residual ≤ {CLEAN_FIT_RMS}"),
        "convergence study: a clean power law over the sweep",
        fit.rms_log_residual,
        CLEAN_FIT_RMS,
    )
    .regression()
    .at_least(
        format!("sweep span ≥ {MIN_SPAN}"),
        "issue #2: orders over at least a factor 50",
        span,
        MIN_SPAN,
    )
    .demonstration()
}

/// Values at or below this are integrator noise (the default figure floor: the
/// integrators' `atol` 1e-12 with a margin): they are reported, never fitted.
pub const FIT_NOISE_FLOOR: f64 = crate::evidence::DEFAULT_FLOOR;

/// The whole order claim in one step: fit `values ≈ k·params^p`, add the sweep's
/// figures to `e`, and hold the order to `expected` ([`require_order`]). Points at or
/// below [`FIT_NOISE_FLOOR`] are left out of the fit; when fewer than three remain the
/// quantity is reported as at the noise floor (0 to the integrator's accuracy, which
/// satisfies every `≤ kT`), not fitted.
pub fn order_evidence(
    e: Evidence,
    parameter: &str,
    what: &str,
    params: &[f64],
    values: &[f64],
    expected: f64,
    source: &str,
) -> Result<Evidence, Error> {
    let above: Vec<(f64, f64)> = params
        .iter()
        .zip(values)
        .filter(|(_, v)| v.is_nan() || v.abs() > FIT_NOISE_FLOOR)
        .map(|(p, v)| (*p, *v))
        .collect();
    if above.len() < 3 {
        let max = values.iter().copied().fold(0.0, f64::max);
        return Ok(e
            .figure_with_floor(format!("max {what} over the sweep"), max, FIT_NOISE_FLOOR)
            .figure("points above the noise floor", above.len() as f64)
            .at_most(
                format!("{what} is at the noise floor at every {parameter}: not fitted"),
                format!("{source}; the quantity is 0 to the integrator's accuracy, so every ≤ k{parameter} holds"),
                max,
                FIT_NOISE_FLOOR,
            )
            .error(0.0, "the floor is the integrator's accuracy: the error bar itself"));
    }
    let (ps, vs): (Vec<f64>, Vec<f64>) = above.into_iter().unzip();
    let fit = fit_power_law(&ps, &vs)?;
    let span = params_span(&ps);
    let e = with_sweep_figures(e, parameter, what, &ps, &vs, &fit);
    let e = if ps.len() < params.len() {
        e.figure(
            "points at the noise floor, left out of the fit",
            (params.len() - ps.len()) as f64,
        )
    } else {
        e
    };
    Ok(require_order(e, &fit, expected, span, source))
}

impl StudyResult {
    fn params(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.parameter).collect()
    }

    fn order_evidence(
        &self,
        id: String,
        claim: String,
        what: &str,
        values: Vec<f64>,
        source: &str,
    ) -> Result<Evidence, Error> {
        order_evidence(
            Evidence::new(id, claim),
            &self.parameter,
            what,
            &self.params(),
            &values,
            1.0,
            source,
        )
    }

    /// Bullet 1: `x(t, T) − x̄(t) = O(T)` on `[0, b]` (printed O(1): erratum E2).
    pub fn finite_horizon(&self, id: impl Into<String>) -> Result<Evidence, Error> {
        let v = self.points.iter().map(|p| p.finite_error).collect();
        Ok(self
            .order_evidence(
                id.into(),
                format!(
                    "{}: sup over [0, b] of |x − x̄| is O({}) (the Lemma prints O(1))",
                    self.system, self.parameter
                ),
                "sup|x−x̄| on [0,b]",
                v,
                "Theorem 4.2.1, bullet 1, after t = Tτ",
            )?
            .erratum("E2"))
    }

    /// Bullet 2: `x(t, T) − x̄(t) = O(T)` on `[0, ∞)`.
    pub fn long_horizon(&self, id: impl Into<String>) -> Result<Evidence, Error> {
        let v = self.points.iter().map(|p| p.long_error).collect();
        self.order_evidence(
            id.into(),
            format!(
                "{}: sup over [0, ∞) of |x − x̄| is O({})",
                self.system, self.parameter
            ),
            "sup|x−x̄| on [0,∞)",
            v,
            "Lemma 4.2.1, bullet 2",
        )
    }

    /// Bullet 3: a unique, locally exponentially stable periodic orbit with `‖x_T‖ ≤ kT`.
    pub fn orbit(&self, id: impl Into<String>) -> Result<Evidence, Error> {
        let v = self.points.iter().map(|p| p.amplitude).collect();
        let mut e = self.order_evidence(
            id.into(),
            format!(
                "{}: a unique, locally exponentially stable periodic orbit whose size is O({})",
                self.system, self.parameter
            ),
            "sup‖x_T − x*‖",
            v,
            "Lemma 4.2.1, bullet 3",
        )?;
        let all: Vec<SpectralRadius> = self
            .points
            .iter()
            .map(|p| SpectralRadius {
                value: p.spectral_radius,
                error: p.spectral_radius_error,
                tight: f64::NAN,
            })
            .collect();
        let (rho, rho_err) =
            SpectralRadius::worst(&all).map_or((f64::NAN, f64::NAN), |r| (r.value, r.error));
        let spread = self
            .points
            .iter()
            .map(|p| p.uniqueness_spread)
            .fold(0.0, f64::max);
        let (isolation, isolation_err) = self
            .points
            .iter()
            .map(|p| (p.distance_from_one, p.spectral_radius_error))
            .min_by(|a, b| (a.0 - a.1).total_cmp(&(b.0 - b.1)))
            .unwrap_or((f64::NAN, f64::NAN));
        // The spread against the bound at each point: the worst ratio decides.
        let (spread_margin_pt, _) = self
            .points
            .iter()
            .fold((None, f64::NEG_INFINITY), |acc, p| {
                let r = p.uniqueness_spread / p.uniqueness_bound;
                if r > acc.1 { (Some(p), r) } else { acc }
            });
        let (spread_at, bound_at) = spread_margin_pt.map_or((f64::NAN, f64::NAN), |p| {
            (p.uniqueness_spread, p.uniqueness_bound)
        });
        e = e
            .figure("max Floquet multiplier modulus", rho)
            .figure_with_floor(
                "max distance between orbits from different guesses",
                spread,
                1e-8,
            )
            .diagnostic("error of the max multiplier modulus", rho_err)
            .below(
                "every Floquet multiplier |μ| < 1",
                "Lemma 4.2.1, bullet 3: locally exponentially stable",
                rho,
                1.0,
            )
            .error(rho_err, "monodromy at rtol and rtol/100: |Δρ| + rtol‖M‖∞ + Nε‖M‖∞")
            .at_most(
                "orbits from all guesses agree to 2·tol·(1 + ‖x‖∞)·‖(M − I)⁻¹‖∞",
                "uniqueness: each fixed point is within its residual times ‖(M − I)⁻¹‖ of the true one",
                spread_at,
                bound_at,
            )
            .error(0.0, "the bound is the shootings' own error bar; the spread is computed exactly from the fixed points")
            .figure("min |μ − 1| over the sweep", isolation)
            .above(
                "the orbit is isolated: no multiplier at 1 (min |μ − 1| beyond its error)",
                "a non-isolated orbit (a continuum: a circle of equilibria, a conservative system) is never called stable",
                isolation,
                0.0,
            )
            .error(isolation_err, "the multipliers' error at that point (as for |μ| < 1)");
        Ok(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evidence::Verdict;

    #[test]
    fn a_size_at_the_noise_floor_is_reported_not_fitted() {
        let ts = [0.1, 0.05, 0.025, 0.0125];
        for zeros in [[0.0; 4], [1e-16, 0.0, 3e-17, 1e-16]] {
            let e = order_evidence(Evidence::new("x", "c"), "T", "size", &ts, &zeros, 1.0, "s")
                .expect("no fit error on zeros");
            assert!(e.get("fitted order").is_none(), "{e:?}");
            assert_eq!(e.get("points above the noise floor"), Some(0.0));
            assert_eq!(e.verdict(), Verdict::Pass);
        }
        // A clean O(T) law still fits.
        let ts8: Vec<f64> = (0..8).map(|k| 0.5f64.powi(k)).collect();
        let lin8: Vec<f64> = ts8.iter().map(|t| 2.0 * t).collect();
        let e =
            order_evidence(Evidence::new("x", "c"), "T", "size", &ts8, &lin8, 1.0, "s").unwrap();
        assert!((e.get("fitted order").unwrap() - 1.0).abs() < 1e-12);
    }
}
