//! The generic averaging study's verdicts: Evidence for every bullet of Lemma 4.2.1
//! that applies, from a [`StudyResult`] (the study itself, a user's own `T`-periodic
//! field, its averaged field and a sweep of `T`, runs in [`crate::averaging::study`]).
//!
//! This is the code path every chapter-4 example goes through; see
//! `examples/custom_system.rs` for a system that is not in the thesis.

use crate::error::{Error, NumericsError};
use crate::evidence::Evidence;
use crate::numerics::convergence::{PowerLawFit, fit_power_law};

/// Order tolerance of the acceptance rule: fitted order `1 ± 0.1`.
pub const ORDER_TOLERANCE: f64 = 0.1;
/// RMS residual of `ln e` about the fitted line below which the power law is
/// called clean (a 5 % scatter); above it the sweep has not settled.
pub const CLEAN_FIT_RMS: f64 = 0.05;
/// Smallest span `max T / min T` accepted for an order claim.
pub const MIN_SPAN: f64 = 50.0;

mod bullets;
pub mod control;
pub mod limit_cycle;
pub mod singular;
pub mod two_timescale;

pub use crate::averaging::study::{
    AveragingStudy, EquilibriumCheck, EquilibriumTest, GuessOrbit, GuessOutcome, OrbitFailure,
    OrbitOutcome, OrbitReport, OrbitSearch, StudyError, StudyPoint, StudyResult, check_periodic,
    run_study,
};
pub use crate::numerics::limit_cycle::{LimitCycleReport, PhaseCondition};
pub use control::{
    BulletIds, StudyEvidence, check_control_study, check_control_study_with_average, check_study,
    equilibrium_evidence, equilibrium_evidence_at,
};
pub use limit_cycle::{check_limit_cycle, limit_cycle_evidence};
pub use singular::{
    Perturbed, SingularEvidence, SingularPoint, SingularStudy, check_singular_study,
};
pub use two_timescale::{
    FastSlow, TwoTimescaleEvidence, TwoTimescalePoint, TwoTimescaleStudy, check_two_timescale_study,
};

/// Adds a sweep's values and a fit's figures to a record. `values` has one entry per
/// parameter and `fit` is the fit of this sweep (one local slope fewer than points),
/// else an `InvalidArgument` error.
pub fn with_sweep_figures(
    mut e: Evidence,
    parameter: &str,
    what: &str,
    params: &[f64],
    values: &[f64],
    fit: &PowerLawFit,
) -> Result<Evidence, NumericsError> {
    if values.len() != params.len() {
        return Err(NumericsError::InvalidArgument {
            name: "values (their count)",
            value: values.len() as f64,
            reason: "must equal the count of sweep parameters",
        });
    }
    if !params.is_empty() && fit.local_slopes.len() + 1 != params.len() {
        return Err(NumericsError::InvalidArgument {
            name: "fit.local_slopes (their count)",
            value: fit.local_slopes.len() as f64,
            reason: "must be one fewer than the sweep's points (the fit of this sweep)",
        });
    }
    e.sweeps
        .push(sweep_data(parameter, what, params, values, fit, None));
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
    Ok(e)
}

/// A sweep and its fit as data for the report's log–log plot; `expected`: the order
/// and tolerance a requirement holds the fit to.
pub fn sweep_data(
    parameter: &str,
    what: &str,
    params: &[f64],
    values: &[f64],
    fit: &PowerLawFit,
    expected: Option<(f64, f64)>,
) -> crate::evidence::SweepData {
    crate::evidence::SweepData {
        parameter: parameter.into(),
        what: what.into(),
        params: params.to_vec(),
        values: values.to_vec(),
        order: fit.order,
        constant: fit.constant,
        local_slopes: fit.local_slopes.clone(),
        expected,
    }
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
    let mut e = e;
    if let Some(s) = e.sweeps.last_mut() {
        s.expected = Some((expected, ORDER_TOLERANCE));
    }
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
        "a convergence study: an order fitted over at least a factor 50 in the parameter",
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
    let e = with_sweep_figures(e, parameter, what, &ps, &vs, &fit)?;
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
