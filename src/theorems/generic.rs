//! The generic averaging study: a user's own `T`-periodic field, its averaged
//! field, a sweep of `T`, and Evidence for every bullet of Lemma 4.2.1 that applies.
//!
//! This is the code path every chapter-4 example goes through; see
//! `examples/custom_system.rs` for a system that is not in the thesis.

use crate::averaging::Trajectory;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::{PeriodicField, VectorField};
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::{PowerLawFit, Sweep, fit_power_law};
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use nalgebra::SVector;

/// Order tolerance of the acceptance rule: fitted order `1 ± 0.1`.
pub const ORDER_TOLERANCE: f64 = 0.1;
/// RMS residual of `ln e` about the fitted line below which the power law is
/// called clean (a 5 % scatter); above it the sweep has not settled.
pub const CLEAN_FIT_RMS: f64 = 0.05;
/// Smallest span `max T / min T` accepted for an order claim.
pub const MIN_SPAN: f64 = 50.0;

/// What to measure, and where.
#[derive(Debug, Clone)]
pub struct AveragingStudy<const N: usize> {
    /// Name of the system in ids, e.g. `ex-4.2.1`.
    pub system: String,
    /// Name of the swept parameter in figures (`T`).
    pub parameter: String,
    pub sweep: Sweep,
    /// `x(0) = x̄(0)`.
    pub x0: SVector<f64, N>,
    /// `b` of bullet 1: the finite horizon `[0, b]`.
    pub finite_horizon: f64,
    /// Horizon of bullet 2; beyond it the sup is taken as the orbit's size about the
    /// averaged equilibrium, which is what `|x − x̄|` tends to as `t → ∞`.
    pub long_horizon: f64,
    /// The exponentially stable equilibrium of the averaged system.
    pub equilibrium: SVector<f64, N>,
    /// Samples per period for sup norms (see `numerics::compare::sample_times`).
    pub samples_per_period: usize,
    /// Starting guesses for the orbit, offsets from `equilibrium`; all must reach one orbit.
    pub guesses: Vec<SVector<f64, N>>,
    pub shooting: ShootingOptions,
    /// Expected order in the swept parameter.
    pub expected_order: f64,
}

impl<const N: usize> AveragingStudy<N> {
    /// Defaults: `b = 2`, long horizon 12 (time constants of order 1), 32 samples
    /// per period, guesses at ±0.1 along each axis.
    pub fn new(system: impl Into<String>, sweep: Sweep, x0: SVector<f64, N>) -> Self {
        let mut guesses = vec![SVector::zeros()];
        for i in 0..N {
            for s in [-0.1, 0.1] {
                let mut g = SVector::zeros();
                g[i] = s;
                guesses.push(g);
            }
        }
        Self {
            system: system.into(),
            parameter: "T".into(),
            sweep,
            x0,
            finite_horizon: 2.0,
            long_horizon: 12.0,
            equilibrium: SVector::zeros(),
            samples_per_period: 32,
            guesses,
            shooting: ShootingOptions::default(),
            expected_order: 1.0,
        }
    }
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPoint {
    pub parameter: f64,
    pub period: f64,
    /// `sup_{[0,b]} ‖x − x̄‖`.
    pub finite_error: f64,
    /// `sup_{[0,∞)} ‖x − x̄‖` (see `AveragingStudy::long_horizon`).
    pub long_error: f64,
    /// `sup_t ‖x_T(t) − x*‖`.
    pub amplitude: f64,
    pub spectral_radius: f64,
    /// Largest distance between orbits found from the different guesses.
    pub uniqueness_spread: f64,
}

/// All points of a study.
#[derive(Debug, Clone)]
pub struct StudyResult {
    pub system: String,
    pub parameter: String,
    pub span: f64,
    pub points: Vec<StudyPoint>,
}

/// Runs the study: for each `T`, the exact and averaged solutions from `x0` and the
/// periodic orbit from each guess. `exact(T)` and `averaged(T)` build the fields.
pub fn run_study<const N: usize, F, G>(
    s: &AveragingStudy<N>,
    exact: impl Fn(f64) -> Result<F, Error>,
    averaged: impl Fn(f64) -> Result<G, Error>,
) -> Result<StudyResult, Error>
where
    F: PeriodicField<N>,
    G: VectorField<N>,
{
    let o: IntegratorOptions = s.shooting.integrator;
    let mut points = Vec::new();
    for &p in s.sweep.values() {
        let f = exact(p)?;
        let g = averaged(p)?;
        let schedule = Schedule::of(&f)?;
        let period = f.period();
        let times = sample_times(s.long_horizon, period, s.samples_per_period, 2000);
        let xs = sample(&f, &schedule, 0.0, &s.x0, &times, &o)?;
        let avg = Trajectory::smooth(&g, 0.0, &s.x0, s.long_horizon, 4000, &o)?;
        let ys: Vec<SVector<f64, N>> = times.iter().map(|&t| avg.at(t)).collect();
        let nb = times.partition_point(|&t| t <= s.finite_horizon);
        let (finite_error, _) =
            sup_distance(&times[..nb], &xs[..nb], &ys[..nb], |a, b| (a - b).norm());
        let (sup_l, _) = sup_distance(&times, &xs, &ys, |a, b| (a - b).norm());
        let mut orbits = Vec::new();
        for g0 in &s.guesses {
            orbits.push(find_periodic_orbit(&f, &(s.equilibrium + g0), &s.shooting)?);
        }
        let first = &orbits[0];
        let spread = orbits
            .iter()
            .map(|o| (o.x0 - first.x0).norm())
            .fold(0.0, f64::max);
        let amplitude = first.amplitude_about(&s.equilibrium);
        let rho = orbits
            .iter()
            .map(|o| o.spectral_radius())
            .fold(0.0, f64::max);
        points.push(StudyPoint {
            parameter: p,
            period,
            finite_error,
            long_error: sup_l.max(amplitude),
            amplitude,
            spectral_radius: rho,
            uniqueness_spread: spread,
        });
    }
    Ok(StudyResult {
        system: s.system.clone(),
        parameter: s.parameter.clone(),
        span: s.sweep.span(),
        points,
    })
}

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
/// `±ORDER_TOLERANCE` of `expected`, a clean fit, a span of at least `MIN_SPAN`.
pub fn require_order(
    e: Evidence,
    fit: &PowerLawFit,
    expected: f64,
    span: f64,
    source: &str,
) -> Evidence {
    e.require(
        format!("|fitted order − {expected}| ≤ {ORDER_TOLERANCE}"),
        source.to_string(),
        (fit.order - expected).abs() <= ORDER_TOLERANCE,
    )
    .require(
        format!("rms log residual ≤ {CLEAN_FIT_RMS}"),
        "convergence study: a clean power law over the sweep",
        fit.rms_log_residual <= CLEAN_FIT_RMS,
    )
    .require(
        format!("sweep span ≥ {MIN_SPAN}"),
        "issue #2: orders over at least a factor 50",
        span >= MIN_SPAN,
    )
}

/// The whole order claim in one step: fit `values ≈ k·params^p`, add the sweep's
/// figures to `e`, and hold the order to `expected` ([`require_order`]).
pub fn order_evidence(
    e: Evidence,
    parameter: &str,
    what: &str,
    params: &[f64],
    values: &[f64],
    expected: f64,
    source: &str,
) -> Result<Evidence, Error> {
    let fit = fit_power_law(params, values)?;
    let span = params_span(params);
    let e = with_sweep_figures(e, parameter, what, params, values, &fit);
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
        let rho = self
            .points
            .iter()
            .map(|p| p.spectral_radius)
            .fold(0.0, f64::max);
        let spread = self
            .points
            .iter()
            .map(|p| p.uniqueness_spread)
            .fold(0.0, f64::max);
        e = e
            .figure("max Floquet multiplier modulus", rho)
            .figure_with_floor(
                "max distance between orbits from different guesses",
                spread,
                1e-8,
            )
            .require(
                "every Floquet multiplier |μ| < 1",
                "Lemma 4.2.1, bullet 3: locally exponentially stable",
                rho < 1.0,
            )
            .require(
                "orbits from all guesses agree to 1e-8",
                "uniqueness; shooting tolerance 1e-10 times the conditioning of M − I",
                spread <= 1e-8,
            );
        Ok(e)
    }
}
