//! The averaging study driver: a `T`-periodic field, its averaged field, a sweep of
//! `T`; for each `T` the exact and averaged solutions and the periodic orbit.
//! [`crate::theorems::generic`] turns a [`StudyResult`] into Evidence.
//!
//! **Per-point outcomes.** A study does not stop at the first sweep value whose orbit
//! cannot be shot: every [`StudyPoint`] keeps bullets i/ii (the trajectories' distances)
//! and has an [`OrbitOutcome`] (the orbit's report, a typed [`OrbitFailure`] naming the
//! parameter, the guess and the cause, or skipped), and every guess its own
//! [`GuessOutcome`]. Only the trajectories of bullets i/ii, the user's field
//! constructors and the up-front validation still end the study with an error (the
//! trajectories' with [`NumericsError::AtSweepValue`], naming the parameter).
//!
//! **Which orbit is the Lemma's.** The orbits found from the guesses are compared with
//! the smallest of them: an orbit whose state at the section lies farther from `x*` than
//! [`NEAR_FACTOR`] times the smallest converged orbit's size (floored at
//! [`NEAR_FLOOR`]`·(1 + ‖x*‖∞)` and at the orbit's own shooting resolution,
//! [`shooting_resolution`]) is *away from the equilibrium*, not the Lemma's orbit
//! (Lemma 4.2.1 speaks of the orbit in a neighbourhood of `x*`, of size `O(T)`), and is
//! reported as such ([`GuessOrbit::near_equilibrium`]); the point's orbit report is
//! built from the orbits near `x*` only. An orbit with a multiplier outside the unit
//! disk beyond its error bar is [`GuessOrbit::unstable`] (a saddle, or a repeller).

use super::Trajectory;
use crate::error::{Error, NumericsError};
use crate::model::{PeriodicField, VectorField};
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::Sweep;
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use crate::numerics::periodic_orbit::{
    Multiplier, PeriodicOrbit, ShootingOptions, find_periodic_orbit, multipliers_with_error,
    spectral_radius_with_error,
};
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// An orbit is near the equilibrium when `‖x0 − x*‖₂ ≤ NEAR_FACTOR · a` with `a` the size
/// `sup_t ‖x_T(t) − x*‖₂` of the smallest orbit converged at the same sweep value,
/// floored by [`NEAR_FLOOR`]`·(1 + ‖x*‖∞)` and by the orbit's own shooting resolution
/// `tol·(1 + ‖x0‖∞)·‖(M − I)⁻¹‖∞` ([`shooting_resolution`]: a weakly contracting orbit,
/// `|μ| = 1 − O(T)`, is located only to `tol/O(T)`, and a second shooting of the
/// equilibrium itself lands that far from it). Shootings of one orbit from different guesses agree to
/// the shooting's tolerance, and the orbit's own state at the section lies within its
/// size of `x*`; a state 10× farther out than the smallest orbit's size belongs to
/// another orbit (in the thesis's studies every guess reaches the same orbit).
pub const NEAR_FACTOR: f64 = 10.0;

/// The floor of the size scale of [`NEAR_FACTOR`], relative to `1 + ‖x*‖∞` (the state's
/// units): an orbit that is the equilibrium itself (size 0 or round-off) would otherwise
/// make every other converged shooting of it "far". The crate's figure noise floor
/// (`evidence::DEFAULT_FLOOR`, 1e-9: the integrators' `atol` with a margin).
pub const NEAR_FLOOR: f64 = crate::evidence::DEFAULT_FLOOR;

/// Whether a study shoots for the periodic orbit at each sweep value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OrbitSearch {
    /// Newton shooting from every guess (bullet iii).
    #[default]
    Shoot,
    /// No orbit: bullets i/ii only. Every point's orbit is [`OrbitOutcome::Skipped`],
    /// `guesses` may be empty, and the long-horizon error is the sampled sup alone.
    Skip,
}

/// Whether [`run_study`] refuses an equilibrium that is not an exponentially stable zero
/// of the averaged field (the hypothesis of Lemma 4.2.1 and Theorem 4.3.1), or measures
/// the bullets anyway.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EquilibriumCheck {
    /// Refuse with [`NumericsError::NotStableEquilibrium`] before anything is integrated.
    #[default]
    Require,
    /// Measure bullets i–iii whatever the averaged equilibrium: a study of a system that
    /// violates the hypothesis then fails where the measurement says (an unstable orbit
    /// fails bullet iii's `|μ| < 1`). The hypothesis itself is reported by
    /// [`crate::theorems::generic::equilibrium_evidence`].
    Measure,
}

/// What to measure, and where. As JSON (`Serialize`/`Deserialize`), vectors as plain
/// arrays of `N` numbers; a study read back is validated again by [`run_study`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AveragingStudy<const N: usize> {
    /// Name of the system in ids, e.g. `ex-4.2.1`.
    pub system: String,
    /// Name of the swept parameter in figures (`T`).
    pub parameter: String,
    /// The values of the parameter (validated: finite, > 0, monotone).
    pub sweep: Sweep,
    /// `x(0) = x̄(0)`.
    #[serde(with = "crate::json::reals")]
    pub x0: SVector<f64, N>,
    /// `b` of bullet 1: the finite horizon `[0, b]`.
    pub finite_horizon: f64,
    /// Horizon of bullet 2; beyond it the sup is taken as the orbit's size about the
    /// averaged equilibrium, which is what `|x − x̄|` tends to as `t → ∞`.
    pub long_horizon: f64,
    /// The exponentially stable equilibrium of the averaged system.
    #[serde(with = "crate::json::reals")]
    pub equilibrium: SVector<f64, N>,
    /// Samples per period for sup norms (see `numerics::compare::sample_times`).
    pub samples_per_period: usize,
    /// Starting guesses for the orbit, offsets from `equilibrium`; all should reach one
    /// orbit (each guess's outcome is reported, [`StudyPoint::guesses`]).
    #[serde(with = "crate::json::reals")]
    pub guesses: Vec<SVector<f64, N>>,
    /// The shooting's tolerances and limits.
    pub shooting: ShootingOptions,
    /// The order the theorem gives in the swept parameter (1 for `O(T)`): the fitted
    /// orders of bullets i–iii are held to it. Finite and > 0.
    pub expected_order: f64,
    /// Whether to shoot for the orbit (default) or skip it (bullets i/ii only).
    #[serde(default)]
    pub orbit: OrbitSearch,
    /// Whether a non-stable averaged equilibrium is refused (default) or measured.
    #[serde(default)]
    pub equilibrium_check: EquilibriumCheck,
}

impl<const N: usize> AveragingStudy<N> {
    /// Defaults: `b = 2`, long horizon 12 (time constants of order 1), 32 samples
    /// per period, guesses at ±0.1 along each axis, the orbit shot.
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
            orbit: OrbitSearch::Shoot,
            equilibrium_check: EquilibriumCheck::Require,
        }
    }
}

/// Why a shooting failed, as owned data: the [`NumericsError`]'s variant name and its
/// message. As JSON `{"kind": …, "message": …}`, read back equal.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct StudyError {
    /// The error's variant, e.g. `Singular`, `NewtonDidNotConverge`
    /// ([`NumericsError::kind`]).
    pub kind: String,
    /// The error's message (its `Display`).
    pub message: String,
}

impl From<&NumericsError> for StudyError {
    fn from(e: &NumericsError) -> Self {
        Self {
            kind: e.kind().to_string(),
            message: e.to_string(),
        }
    }
}

impl From<NumericsError> for StudyError {
    fn from(e: NumericsError) -> Self {
        Self::from(&e)
    }
}

impl std::fmt::Display for StudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// A shooting that did not give an orbit: at which parameter value, from which guess,
/// and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitFailure {
    /// The sweep value (`T`, in the parameter's unit).
    #[serde(with = "crate::json::reals")]
    pub parameter: f64,
    /// The guess, as an offset from the equilibrium `x*` (state units).
    #[serde(with = "crate::json::reals")]
    pub guess: Vec<f64>,
    /// Why: Newton did not converge, `M − I` was singular, the integration failed, or
    /// the multipliers' error bar could not be computed (the error's kind and message).
    pub cause: StudyError,
}

/// An orbit one guess converged to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuessOrbit {
    /// The guess, as an offset from `x*` (state units).
    #[serde(with = "crate::json::reals")]
    pub guess: Vec<f64>,
    /// The orbit's state at the section `t0 = phase·T` (state units).
    #[serde(with = "crate::json::reals")]
    pub x0: Vec<f64>,
    /// `‖x0 − x*‖₂` (state units).
    #[serde(with = "crate::json::reals")]
    pub distance_from_equilibrium: f64,
    /// `sup_t ‖x_T(t) − x*‖₂` over the sampled period (state units).
    #[serde(with = "crate::json::reals")]
    pub amplitude: f64,
    /// `max |μ|` of the orbit's monodromy.
    #[serde(with = "crate::json::reals")]
    pub spectral_radius: f64,
    /// The error of `spectral_radius` (monodromy at two tolerances), estimated only for
    /// an orbit with `spectral_radius ≥ 1` (a candidate saddle); `None` otherwise.
    #[serde(with = "crate::json::reals")]
    pub spectral_radius_error: Option<f64>,
    /// Every Floquet multiplier, without error bars (those of the point's orbit are in
    /// [`OrbitReport::multipliers`]).
    pub multipliers: Vec<Multiplier>,
    /// Within [`NEAR_FACTOR`] × the smallest converged orbit's size of `x*` (module docs):
    /// a candidate for the Lemma's orbit. `false`: another orbit, away from `x*`.
    pub near_equilibrium: bool,
    /// A multiplier outside the unit disk beyond its error bar
    /// (`spectral_radius − spectral_radius_error > 1`): a saddle or a repeller, not a
    /// stable orbit.
    pub unstable: bool,
}

/// What one guess gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GuessOutcome {
    /// Newton converged to an orbit.
    Converged(GuessOrbit),
    /// Newton (or the integration under it) failed.
    Failed(OrbitFailure),
}

/// The periodic orbit of one sweep point: the orbit near `x*` (from the guesses whose
/// orbit is near it), its size, every multiplier with its error, and how well the
/// guesses agree.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitReport {
    /// The state at the section of the orbit from the first guess near `x*` (state units).
    #[serde(with = "crate::json::reals")]
    pub x0: Vec<f64>,
    /// `‖x0 − x*‖₂` (state units).
    #[serde(with = "crate::json::reals")]
    pub distance_from_equilibrium: f64,
    /// `sup_t ‖x_T(t) − x*‖₂` (state units), of the same orbit: bullet iii's size.
    #[serde(with = "crate::json::reals")]
    pub amplitude: f64,
    /// `max |μ|` over the orbits near `x*` (the largest one's).
    #[serde(with = "crate::json::reals")]
    pub spectral_radius: f64,
    /// The error of `spectral_radius` (monodromy at two tolerances,
    /// [`crate::numerics::periodic_orbit::spectral_radius_with_error`]).
    #[serde(with = "crate::json::reals")]
    pub spectral_radius_error: f64,
    /// Every Floquet multiplier of that orbit (the one with the largest `ρ`), each with
    /// its error ([`crate::numerics::periodic_orbit::multipliers_with_error`]).
    pub multipliers: Vec<Multiplier>,
    /// `min |μ − 1|` over the multipliers (the orbit with the largest `ρ`): a multiplier
    /// at 1 within its error means a non-isolated orbit (a continuum of them).
    #[serde(with = "crate::json::reals")]
    pub distance_from_one: f64,
    /// Largest distance between the orbits near `x*` found from the different guesses
    /// (state units).
    #[serde(with = "crate::json::reals")]
    pub uniqueness_spread: f64,
    /// How far apart two converged shootings of one orbit can land:
    /// `2·tol·(1 + ‖x‖∞)·‖(M − I)⁻¹‖∞` (each fixed point is within its residual
    /// times `‖(M − I)⁻¹‖` of the true one). Infinite when `M − I` is singular.
    #[serde(with = "crate::json::reals")]
    pub uniqueness_bound: f64,
}

/// The orbit of one sweep point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OrbitOutcome {
    /// At least one guess converged: the orbit near `x*`.
    Found(OrbitReport),
    /// No guess converged (the first guess's failure; every guess's is in
    /// [`StudyPoint::guesses`]), or the multipliers' error bar could not be computed.
    Failed(OrbitFailure),
    /// [`OrbitSearch::Skip`]: not computed.
    Skipped,
}

/// One point of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyPoint {
    /// The sweep value (`T`, in the parameter's unit).
    #[serde(with = "crate::json::reals")]
    pub parameter: f64,
    /// The field's period at this value (s).
    #[serde(with = "crate::json::reals")]
    pub period: f64,
    /// `sup_{[0,b]} ‖x − x̄‖` (state units).
    #[serde(with = "crate::json::reals")]
    pub finite_error: f64,
    /// `sup_{[0,∞)} ‖x − x̄‖` (state units): the sampled sup over the long horizon, and
    /// the orbit's size when the orbit was found (see `AveragingStudy::long_horizon`);
    /// the sampled sup alone when it was not.
    #[serde(with = "crate::json::reals")]
    pub long_error: f64,
    /// The orbit of this point.
    pub orbit: OrbitOutcome,
    /// Each guess's outcome, in the order of `AveragingStudy::guesses` (empty when the
    /// orbit is skipped).
    pub guesses: Vec<GuessOutcome>,
}

impl StudyPoint {
    /// The orbit's report, if it was found.
    pub fn orbit_report(&self) -> Option<&OrbitReport> {
        match &self.orbit {
            OrbitOutcome::Found(r) => Some(r),
            _ => None,
        }
    }

    /// The orbits converged from the guesses.
    pub fn converged(&self) -> impl Iterator<Item = &GuessOrbit> {
        self.guesses.iter().filter_map(|g| match g {
            GuessOutcome::Converged(o) => Some(o),
            GuessOutcome::Failed(_) => None,
        })
    }

    /// The guesses whose shooting failed.
    pub fn failed_guesses(&self) -> impl Iterator<Item = &OrbitFailure> {
        self.guesses.iter().filter_map(|g| match g {
            GuessOutcome::Failed(f) => Some(f),
            GuessOutcome::Converged(_) => None,
        })
    }
}

/// All points of a study. As JSON (`Serialize` and `Deserialize`: a result written reads
/// back equal, non-finite numbers as `"NaN"`/`"inf"`/`"-inf"`); errors as
/// [`StudyError`]s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyResult {
    /// [`AveragingStudy::system`].
    pub system: String,
    /// [`AveragingStudy::parameter`].
    pub parameter: String,
    /// `max/min` of the sweep.
    #[serde(with = "crate::json::reals")]
    pub span: f64,
    /// One per sweep value, in the sweep's order.
    pub points: Vec<StudyPoint>,
    /// [`AveragingStudy::expected_order`].
    #[serde(with = "crate::json::reals")]
    pub expected_order: f64,
}

/// How many points [`check_periodic`] evaluates the field at.
pub const PERIODICITY_POINTS: usize = 5;

/// The relative tolerance of [`check_periodic`]: `‖f(t + T, x) − f(t, x)‖∞ ≤
/// PERIODICITY_RTOL·(1 + ‖f(t, x)‖∞)`. A field written with `sin(2πt/T)` meets it with
/// round-off to spare (the phase `2π(t + T)/T` is off by a few ε), and a field whose true
/// period is not `T` misses it by `O(‖f‖)`.
pub const PERIODICITY_RTOL: f64 = 1e-9;

/// Spot-checks that the exact field is `T`-periodic, `T = f.period()` (s): at
/// [`PERIODICITY_POINTS`] deterministic points `(t_k, x_k)`, `f(t_k + T, x_k) = f(t_k, x_k)`
/// to [`PERIODICITY_RTOL`]`·(1 + ‖f(t_k, x_k)‖∞)`. Lemma 4.2.1 (thesis §4.2) and the
/// study's averaged field assume the period the field declares; a field whose true period
/// is `2T` but declared `T` would otherwise be averaged over the wrong window silently.
///
/// The points (no randomness, so a study is reproducible): phases
/// `t_k = frac(k·φ)·T` with `φ` the golden ratio's conjugate (`k = 0..5`: 0, 0.618, 0.236,
/// 0.854, 0.472 of a period, away from the usual switching phases 0.25/0.5/0.75), and
/// states `x_k = x* + δ·(frac(k·√2 + φ/2) − ½, frac(k·√3 + φ/2) − ½, …)` componentwise with
/// `δ = 0.02·(1 + ‖x*‖∞)` (in `x*`'s units), so within 1 % of the equilibrium's scale.
/// A non-finite value is a mismatch (NaN ≠ NaN): the field must be defined near `x*`.
///
/// Errors: [`NumericsError::NotPeriodic`] naming `parameter_name = parameter`, `t`, `x`
/// and the two values.
pub fn check_periodic<const N: usize, F: PeriodicField<N>>(
    f: &F,
    equilibrium: &SVector<f64, N>,
    parameter_name: &str,
    parameter: f64,
) -> Result<(), NumericsError> {
    const PHI: f64 = 0.618_033_988_749_894_9;
    const ROOTS: [f64; 6] = [
        std::f64::consts::SQRT_2,
        1.732_050_807_568_877_2,
        2.236_067_977_499_79,
        2.645_751_311_064_590_6,
        3.316_624_790_355_4,
        3.605_551_275_463_989,
    ];
    let period = f.period();
    let delta = 0.02 * (1.0 + equilibrium.amax());
    let vec_text = |v: &SVector<f64, N>| {
        let parts: Vec<String> = v.iter().map(|&c| crate::error::num(c)).collect();
        format!("({})", parts.join(", "))
    };
    for k in 0..PERIODICITY_POINTS {
        let kf = k as f64;
        let t = (kf * PHI).fract() * period;
        let mut x = *equilibrium;
        for (j, c) in x.iter_mut().enumerate() {
            // One Weyl sequence per component, in √2, √3, √5, √7, √11, √13 (shifted by φ
            // every six components): deterministic and not aligned with each other.
            let root = ROOTS[j % ROOTS.len()] + (j / ROOTS.len()) as f64 * PHI;
            *c += delta * ((kf * root + 0.5 * PHI).fract() - 0.5);
        }
        let value = f.eval(t, &x);
        let shifted = f.eval(t + period, &x);
        let diff = (shifted - value).amax();
        let tol = PERIODICITY_RTOL * (1.0 + value.amax());
        // Negated on purpose: a NaN difference is a mismatch.
        let periodic = diff <= tol;
        if !periodic {
            return Err(NumericsError::NotPeriodic {
                parameter_name: parameter_name.to_string(),
                parameter,
                period,
                t,
                mismatch: Box::new(crate::error::PeriodMismatch {
                    x: vec_text(&x),
                    value: vec_text(&value),
                    shifted: vec_text(&shifted),
                }),
            });
        }
    }
    Ok(())
}

/// The hypothesis of Lemma 4.2.1 and Theorem 4.3.1 at one sweep value: is `x*` a zero of
/// the averaged field `f̄` with the Jacobian `∂f̄/∂x(x*)` Hurwitz?
#[derive(Debug, Clone, PartialEq)]
pub struct EquilibriumTest {
    /// `‖f̄(x*)‖∞` (state units per second).
    pub residual: f64,
    /// The tolerance of "a zero": `1e-8·(1 + ‖x*‖∞)` (state units per second).
    pub tolerance: f64,
    /// The eigenvalues of the central-difference Jacobian `∂f̄/∂x(x*)` (1/s).
    pub eigenvalues: Vec<nalgebra::Complex<f64>>,
    /// `‖∂f̄/∂x(x*)‖∞` (1/s): the scale of the eigenvalues' round-off.
    pub jacobian_norm: f64,
    /// The error of [`Self::abscissa`] (1/s): the larger of the round-off floor
    /// `1e-9·max(1, ‖J‖∞)` (the balanced difference's ≈ 4e-11 relative, with a factor 25)
    /// and the abscissa's change when the Jacobian is taken again by central differences
    /// with [`JACOBIAN_CHECK_FACTOR`] times the step. That change sees what the floor
    /// cannot: an `f̄` that is itself computed (a shot steady state, a quadrature) carries
    /// noise `δ`, and its Jacobian `δ/h`. Infinite when the second Jacobian's eigenvalues
    /// cannot be computed.
    pub abscissa_error: f64,
}

/// The step factor of [`EquilibriumTest::abscissa_error`]'s second Jacobian: 8× the
/// balanced step. Its truncation is 64× the first's (64·4e-11 relative, still below the
/// hypothesis's margins), and its noise 1/8 of the first's, so the change between the
/// two estimates the larger of the first's errors within a factor of about 1.
pub const JACOBIAN_CHECK_FACTOR: f64 = 8.0;

impl EquilibriumTest {
    /// Evaluates `f̄` and its Jacobian at `x*` (errors: non-finite Jacobian entries).
    pub fn of<const N: usize, G: VectorField<N>>(
        g: &G,
        equilibrium: &SVector<f64, N>,
    ) -> Result<Self, NumericsError> {
        let residual = g.eval(0.0, equilibrium).amax();
        let j = g.jacobian(0.0, equilibrium);
        let eigenvalues = crate::numerics::linalg::eigenvalues(&j)?;
        let jacobian_norm = (0..N)
            .map(|i| (0..N).map(|k| j[(i, k)].abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let check = crate::numerics::differences::central_jacobian_balanced_times(
            |y| g.eval(0.0, y),
            equilibrium,
            JACOBIAN_CHECK_FACTOR,
        );
        let floor = 1e-9 * jacobian_norm.max(1.0);
        let abscissa_error = match crate::numerics::linalg::eigenvalues(&check) {
            Ok(l) => floor.max((max_re(&l) - max_re(&eigenvalues)).abs()),
            Err(_) => f64::INFINITY,
        };
        Ok(Self {
            residual,
            tolerance: 1e-8 * (1.0 + equilibrium.amax()),
            eigenvalues,
            jacobian_norm,
            abscissa_error,
        })
    }

    /// The largest real part of the eigenvalues (1/s; `−∞` for `N = 0`).
    pub fn abscissa(&self) -> f64 {
        max_re(&self.eigenvalues)
    }

    /// A zero within the tolerance, every eigenvalue in the open left half-plane. A NaN
    /// residual or eigenvalue is not stable.
    pub fn stable(&self) -> bool {
        // Negated on purpose: a NaN residual must be refused.
        let is_zero = self.residual <= self.tolerance;
        is_zero && self.eigenvalues.iter().all(|l| l.re < 0.0)
    }

    /// The eigenvalues as text, `a ± bj` each, comma-separated.
    pub fn eigenvalues_text(&self) -> String {
        self.eigenvalues
            .iter()
            .map(|l| {
                format!(
                    "{} {} {}j",
                    crate::error::num(l.re),
                    if l.im < 0.0 { "−" } else { "+" },
                    crate::error::num(l.im.abs())
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `max Re λ` (`−∞` for none; NaN kept).
fn max_re(l: &[nalgebra::Complex<f64>]) -> f64 {
    l.iter().map(|l| l.re).fold(f64::NEG_INFINITY, |a, b| {
        if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.max(b)
        }
    })
}

/// Runs the study: for each `T`, the exact and averaged solutions from `x0` and the
/// periodic orbit from each guess. `exact(T)` and `averaged(T)` build the fields.
///
/// Errors: an invalid study (no guesses when the orbit is shot, bad horizons, a
/// non-finite state, invalid shooting options), an equilibrium that is not an
/// exponentially stable zero of the averaged field (`NotStableEquilibrium`), an exact
/// field that is not periodic with its declared period at a spot-checked point
/// (`NotPeriodic`, [`check_periodic`]), a sample grid over its limit, the closures' own errors, and a failed trajectory of bullets
/// i/ii (`AtSweepValue`, naming the parameter). A failed shooting is not an error: it is
/// that point's [`OrbitOutcome::Failed`] and that guess's [`GuessOutcome::Failed`].
pub fn run_study<const N: usize, F, G>(
    s: &AveragingStudy<N>,
    exact: impl Fn(f64) -> Result<F, Error>,
    averaged: impl Fn(f64) -> Result<G, Error>,
) -> Result<StudyResult, Error>
where
    F: PeriodicField<N>,
    G: VectorField<N>,
{
    if s.orbit == OrbitSearch::Shoot && s.guesses.is_empty() {
        return Err(NumericsError::TooFewPoints {
            what: "guesses of the periodic orbit",
            need: 1,
            got: 0,
        }
        .into());
    }
    crate::error::positive_arg("finite_horizon", s.finite_horizon)?;
    crate::error::positive_arg("expected_order", s.expected_order)?;
    crate::error::positive_arg("long_horizon", s.long_horizon)?;
    if s.long_horizon < s.finite_horizon {
        return Err(NumericsError::InvalidArgument {
            name: "long_horizon",
            value: s.long_horizon,
            reason: "must be at least the finite horizon",
        }
        .into());
    }
    if !s
        .x0
        .iter()
        .chain(s.equilibrium.iter())
        .all(|v| v.is_finite())
    {
        return Err(NumericsError::InvalidArgument {
            name: "x0, equilibrium",
            value: f64::NAN,
            reason: "must be finite",
        }
        .into());
    }
    s.shooting.validate()?;
    // The exact field's declared period, spot-checked first: the averaged field (and so
    // the equilibrium check below) is only meaningful over the field's true period.
    for &p in s.sweep.values() {
        check_periodic(&exact(p)?, &s.equilibrium, &s.parameter, p)?;
    }
    // Lemma 4.2.1's hypothesis, checked before anything is integrated: the study's centre
    // is an exponentially stable equilibrium of the averaged field at every sweep value.
    let checked: &[f64] = match s.equilibrium_check {
        EquilibriumCheck::Require => s.sweep.values(),
        EquilibriumCheck::Measure => &[],
    };
    for &p in checked {
        let test = EquilibriumTest::of(&averaged(p)?, &s.equilibrium)?;
        if !test.stable() {
            return Err(NumericsError::NotStableEquilibrium {
                parameter_name: s.parameter.clone(),
                parameter: p,
                residual: test.residual,
                eigenvalues: test.eigenvalues_text(),
            }
            .into());
        }
    }
    // Every sweep value's sample grid against its limit before any integration: the
    // largest grid is usually the last (the smallest period).
    for &p in s.sweep.values() {
        let period = exact(p)?.period();
        let by_period = (s.long_horizon / period * s.samples_per_period as f64).ceil();
        crate::numerics::integrate::check_grid_len(by_period.max(2000.0) + 1.0)?;
    }
    let o: IntegratorOptions = s.shooting.integrator;
    let mut points = Vec::new();
    for &p in s.sweep.values() {
        let at = |what: &'static str| {
            move |cause: NumericsError| NumericsError::AtSweepValue {
                parameter_name: s.parameter.clone(),
                parameter: p,
                what,
                cause: Box::new(cause),
            }
        };
        let f = exact(p)?;
        let g = averaged(p)?;
        let schedule = Schedule::of(&f).map_err(at("the exact field's switching schedule"))?;
        let period = f.period();
        let times = sample_times(s.long_horizon, period, s.samples_per_period, 2000)
            .map_err(at("the sample grid"))?;
        let xs = sample(&f, &schedule, 0.0, &s.x0, &times, &o)
            .map_err(at("the exact trajectory from x0"))?;
        let avg = Trajectory::smooth(&g, 0.0, &s.x0, s.long_horizon, 4000, &o)
            .map_err(at("the averaged trajectory from x0"))?;
        let ys: Vec<SVector<f64, N>> = times.iter().map(|&t| avg.at(t)).collect();
        let nb = times.partition_point(|&t| t <= s.finite_horizon);
        let (finite_error, _) =
            sup_distance(&times[..nb], &xs[..nb], &ys[..nb], |a, b| (a - b).norm());
        let (sup_l, _) = sup_distance(&times, &xs, &ys, |a, b| (a - b).norm());
        let (orbit, guesses) = match s.orbit {
            OrbitSearch::Skip => (OrbitOutcome::Skipped, Vec::new()),
            OrbitSearch::Shoot => shoot_point(s, &f, p),
        };
        let long_error = match &orbit {
            OrbitOutcome::Found(r) => sup_l.max(r.amplitude),
            _ => sup_l,
        };
        points.push(StudyPoint {
            parameter: p,
            period,
            finite_error,
            long_error,
            orbit,
            guesses,
        });
    }
    Ok(StudyResult {
        system: s.system.clone(),
        parameter: s.parameter.clone(),
        span: s.sweep.span(),
        expected_order: s.expected_order,
        points,
    })
}

/// How far a converged shooting's fixed point can lie from the true one:
/// `tol·(1 + ‖x0‖∞)·‖(M − I)⁻¹‖∞` (its residual, at most the tolerance scaled by the state,
/// times the inverse of the fixed-point map's Jacobian), state units; infinite when
/// `M − I` is singular. Half of [`OrbitReport::uniqueness_bound`]'s term, and the floor of
/// the near rule ([`NEAR_FACTOR`]).
pub fn shooting_resolution<const N: usize>(o: &PeriodicOrbit<N>, tol: f64) -> f64 {
    let a = o.monodromy - nalgebra::SMatrix::<f64, N, N>::identity();
    a.try_inverse()
        .map(|inv| {
            let norm = (0..N)
                .map(|i| (0..N).map(|j| inv[(i, j)].abs()).sum::<f64>())
                .fold(0.0, f64::max);
            tol * (1.0 + o.x0.amax()) * norm
        })
        .unwrap_or(f64::INFINITY)
}

fn to_vec<const N: usize>(v: &SVector<f64, N>) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The orbit of one sweep value from every guess (module docs: which orbit is the
/// Lemma's). Never an error: a failure is the point's outcome.
fn shoot_point<const N: usize, F: PeriodicField<N>>(
    s: &AveragingStudy<N>,
    f: &F,
    p: f64,
) -> (OrbitOutcome, Vec<GuessOutcome>) {
    let xs = &s.equilibrium;
    let failure = |g0: &SVector<f64, N>, cause: NumericsError| OrbitFailure {
        parameter: p,
        guess: to_vec(g0),
        cause: StudyError::from(cause),
    };
    let shot: Vec<Result<PeriodicOrbit<N>, NumericsError>> = s
        .guesses
        .iter()
        .map(|g0| find_periodic_orbit(f, &(xs + g0), &s.shooting))
        .collect();
    let amplitudes: Vec<f64> = shot
        .iter()
        .map(|r| r.as_ref().map_or(f64::NAN, |o| o.amplitude_about(xs)))
        .collect();
    let smallest = amplitudes
        .iter()
        .copied()
        .filter(|a| !a.is_nan())
        .fold(f64::INFINITY, f64::min);
    let floor = smallest.max(NEAR_FLOOR * (1.0 + xs.amax()));
    let mut outcomes = Vec::with_capacity(shot.len());
    // The orbits near x*, with their guesses, in the guesses' order.
    let mut near: Vec<(&SVector<f64, N>, &PeriodicOrbit<N>)> = Vec::new();
    for ((g0, r), &amplitude) in s.guesses.iter().zip(&shot).zip(&amplitudes) {
        match r {
            Err(cause) => outcomes.push(GuessOutcome::Failed(failure(g0, cause.clone()))),
            Ok(orbit) => {
                let distance = (orbit.x0 - xs).norm();
                // The scale is floored by this shooting's own uncertainty: two shootings
                // of one orbit land up to their resolutions apart.
                let scale = NEAR_FACTOR * floor.max(shooting_resolution(orbit, s.shooting.tol));
                // A NaN distance is kept near, where its figures show.
                let near_equilibrium = distance.is_nan() || distance <= scale;
                let rho = orbit.spectral_radius();
                let rho_err = if rho >= 1.0 {
                    spectral_radius_with_error(f, orbit, &s.shooting, 100.0)
                        .ok()
                        .map(|r| r.error)
                } else {
                    None
                };
                if near_equilibrium {
                    near.push((g0, orbit));
                }
                outcomes.push(GuessOutcome::Converged(GuessOrbit {
                    guess: to_vec(g0),
                    x0: to_vec(&orbit.x0),
                    distance_from_equilibrium: distance,
                    amplitude,
                    spectral_radius: rho,
                    spectral_radius_error: rho_err,
                    multipliers: Multiplier::of(orbit),
                    near_equilibrium,
                    unstable: rho_err.is_some_and(|e| rho - e > 1.0),
                }));
            }
        }
    }
    let Some(&(_, first)) = near.first() else {
        let cause = shot
            .iter()
            .zip(&s.guesses)
            .find_map(|(r, g0)| r.as_ref().err().map(|e| failure(g0, e.clone())));
        return match cause {
            Some(c) => (OrbitOutcome::Failed(c), outcomes),
            // Unreachable: some guess converged, and the smallest converged orbit is near.
            None => (
                OrbitOutcome::Failed(failure(
                    &SVector::zeros(),
                    NumericsError::InvalidArgument {
                        name: "orbits near the equilibrium",
                        value: 0.0,
                        reason: "none of the converged orbits is near x*",
                    },
                )),
                outcomes,
            ),
        };
    };
    let spread = near
        .iter()
        .map(|(_, o)| (o.x0 - first.x0).norm())
        .fold(0.0, f64::max);
    let amplitude = first.amplitude_about(xs);
    let &(worst_guess, worst) = near
        .iter()
        .max_by(|a, b| a.1.spectral_radius().total_cmp(&b.1.spectral_radius()))
        .unwrap_or(&near[0]);
    let (rho, multipliers) = match multipliers_with_error(f, worst, &s.shooting, 100.0) {
        Ok(r) => r,
        Err(cause) => return (OrbitOutcome::Failed(failure(worst_guess, cause)), outcomes),
    };
    let uniqueness_bound = near
        .iter()
        .map(|(_, o)| 2.0 * shooting_resolution(o, s.shooting.tol))
        .fold(0.0, f64::max);
    (
        OrbitOutcome::Found(OrbitReport {
            x0: to_vec(&first.x0),
            distance_from_equilibrium: (first.x0 - xs).norm(),
            amplitude,
            spectral_radius: rho.value,
            spectral_radius_error: rho.error,
            multipliers,
            distance_from_one: worst.distance_from_one(),
            uniqueness_spread: spread,
            uniqueness_bound,
        }),
        outcomes,
    )
}
