//! Generic Theorem 4.3.1 studies: a user's control system `x' = f(x, u)` (4.11), periodic
//! input `u = g(v, t/T)` (4.12) and feedback `v = h(x)` (4.15), checked bullet by bullet
//! through the same [`run_study`] and [`StudyResult`] records as the thesis's own
//! Examples 4.3.1 (`thm-4.3.1/long-horizon/ex-4.3.1`, `thm-4.3.1/orbit/ex-4.3.1` are built
//! by [`check_control_study_with_average`]).
//!
//! Theorem 4.3.1 turns the closed loop `f_gh(x, t/T) = f(x, g(h(x), t/T))` into a
//! `T`-periodic field and applies Lemma 4.2.1 to it: if `x*` is an exponentially stable
//! equilibrium of the averaged closed loop `f̄_gh(x) = ∫₀¹ f(x, g(h(x), τ)) dτ` (4.14),
//! then `x − x̄ = O(T)` on `[0, b]` (bullet i) and on `[0, ∞)` (bullet ii), and the loop
//! has a unique, locally exponentially stable `T`-periodic orbit of size `O(T)` about `x*`
//! (bullet iii). [`check_control_study`] measures the hypothesis and the three bullets;
//! the averaged closed loop is the quadrature mean of the user's own loop
//! ([`Averaged`], 64-node trapezoid over the period, split at the parametrization's
//! breakpoints), or the user's closed form ([`check_control_study_with_average`]).
//!
//! The records carry the user's names only: ids from [`BulletIds`], claims naming
//! [`AveragingStudy::system`], sources citing the theorem's bullets; no erratum of the
//! thesis and no example of it.

use super::{AveragingStudy, StudyResult, run_study};
use crate::averaging::Averaged;
use crate::averaging::study::EquilibriumTest;
use crate::error::Error;
use crate::evidence::{Evidence, round_sig};
use crate::model::closed_loop::ClosedLoop;
use crate::model::{ControlSystem, Feedback, Parametrization, PeriodicField, VectorField};

/// The ids of a study's four records.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BulletIds {
    /// The hypothesis: `x*` an exponentially stable equilibrium of the averaged field.
    pub hypothesis: String,
    /// Bullet i: `x − x̄ = O(T)` on `[0, b]`.
    pub finite_horizon: String,
    /// Bullet ii: `x − x̄ = O(T)` on `[0, ∞)`.
    pub long_horizon: String,
    /// Bullet iii: the unique, exponentially stable orbit of size `O(T)`.
    pub orbit: String,
}

impl BulletIds {
    /// `{system}/averaged-equilibrium`, `{system}/finite-horizon`,
    /// `{system}/long-horizon`, `{system}/orbit`.
    pub fn for_system(system: &str) -> Self {
        Self {
            hypothesis: format!("{system}/averaged-equilibrium"),
            finite_horizon: format!("{system}/finite-horizon"),
            long_horizon: format!("{system}/long-horizon"),
            orbit: format!("{system}/orbit"),
        }
    }
}

/// A study and its records: the hypothesis and bullets i–iii.
#[derive(Debug, Clone)]
pub struct StudyEvidence {
    /// Every point's measurements ([`run_study`]).
    pub result: StudyResult,
    /// `x*` is a zero of the averaged field with a Hurwitz Jacobian at every sweep value.
    pub hypothesis: Evidence,
    /// Bullet i ([`StudyResult::finite_horizon`]).
    pub finite_horizon: Evidence,
    /// Bullet ii ([`StudyResult::long_horizon`]).
    pub long_horizon: Evidence,
    /// Bullet iii ([`StudyResult::orbit`]).
    pub orbit: Evidence,
}

impl StudyEvidence {
    /// The four records in order: hypothesis, bullets i, ii, iii.
    pub fn records(&self) -> Vec<Evidence> {
        vec![
            self.hypothesis.clone(),
            self.finite_horizon.clone(),
            self.long_horizon.clone(),
            self.orbit.clone(),
        ]
    }
}

/// The hypothesis record from one [`EquilibriumTest`] per sweep value (`params`, in the
/// parameter's unit): the largest residual `‖f̄(x*)‖∞` held to the tests' tolerance
/// `1e-8·(1 + ‖x*‖∞)`, and the largest real part of the Jacobian's eigenvalues held below
/// 0, with the central difference's round-off (`4e-11` relative, [`VectorField::jacobian`])
/// times `‖J‖∞`, with a factor 25, as its error. Per sweep value: `max Re λ` as a detail.
pub fn equilibrium_evidence(
    id: impl Into<String>,
    system: &str,
    parameter: &str,
    params: &[f64],
    tests: &[EquilibriumTest],
) -> Evidence {
    let at: Vec<String> = params
        .iter()
        .map(|p| format!("{parameter}={}", round_sig(*p, 3, 0.0)))
        .collect();
    equilibrium_evidence_at(id, system, parameter, &at, tests)
}

/// [`equilibrium_evidence`] with each test's point named by `at[i]` (e.g. `ε=0.1, T=0.01`);
/// `parameter` names the swept quantity in the claim.
pub fn equilibrium_evidence_at(
    id: impl Into<String>,
    system: &str,
    parameter: &str,
    at: &[String],
    tests: &[EquilibriumTest],
) -> Evidence {
    let residual = tests.iter().map(|t| t.residual).fold(0.0, nan_max);
    let tolerance = tests
        .iter()
        .map(|t| t.tolerance)
        .fold(f64::INFINITY, f64::min);
    let abscissa = tests
        .iter()
        .map(EquilibriumTest::abscissa)
        .fold(f64::NEG_INFINITY, nan_max);
    let abscissa_error = tests.iter().map(|t| t.abscissa_error).fold(0.0, nan_max);
    let mut e = Evidence::new(
        id,
        format!(
            "{system}: x* is an exponentially stable equilibrium of the averaged field at every {parameter}"
        ),
    )
    .figure_with_floor("max ‖f̄(x*)‖∞ over the sweep", residual, 1e-15)
    .figure("max Re λ of ∂f̄/∂x(x*) over the sweep", abscissa);
    for (p, t) in at.iter().zip(tests) {
        e = e.detail(format!("max Re λ at {p}"), t.abscissa());
    }
    e.at_most(
        "f̄(x*) = 0 to 1e-8·(1 + ‖x*‖∞)",
        "Theorem 4.3.1's hypothesis (Lemma 4.2.1's): x* is an equilibrium of the averaged field",
        residual,
        tolerance,
    )
    .error(0.0, "the residual is evaluated, not estimated")
    .below(
        "every eigenvalue of ∂f̄/∂x(x*) has Re λ < 0",
        "Theorem 4.3.1's hypothesis: x* exponentially stable for the averaged field",
        abscissa,
        0.0,
    )
    .error(
        abscissa_error,
        "the larger of round-off (1e-9·‖J‖∞) and the change of max Re λ with the Jacobian taken again at 8× the difference step (EquilibriumTest::abscissa_error)",
    )
}

/// `max` that keeps a NaN (so a NaN figure shows and fails its requirement).
pub(super) fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Any averaging study, as the thesis's are run: the hypothesis at every sweep value
/// ([`EquilibriumTest`] on `averaged(T)`), [`run_study`], and the bullets'
/// records with the ids `ids`.
///
/// Errors: those of [`run_study`] (with the default
/// [`crate::averaging::study::EquilibriumCheck::Require`] a non-stable averaged
/// equilibrium is refused there; with `Measure` it is this record's failure) and of the
/// bullets' fits.
pub fn check_study<const N: usize, F, G>(
    s: &AveragingStudy<N>,
    ids: &BulletIds,
    exact: impl Fn(f64) -> Result<F, Error>,
    averaged: impl Fn(f64) -> Result<G, Error>,
) -> Result<StudyEvidence, Error>
where
    F: PeriodicField<N>,
    G: VectorField<N>,
{
    let result = run_study(s, &exact, &averaged)?;
    let params: Vec<f64> = s.sweep.values().to_vec();
    let tests = params
        .iter()
        .map(|&p| Ok(EquilibriumTest::of(&averaged(p)?, &s.equilibrium)?))
        .collect::<Result<Vec<_>, Error>>()?;
    let hypothesis = equilibrium_evidence(
        ids.hypothesis.clone(),
        &s.system,
        &s.parameter,
        &params,
        &tests,
    );
    Ok(StudyEvidence {
        hypothesis,
        finite_horizon: result.finite_horizon(ids.finite_horizon.clone())?,
        long_horizon: result.long_horizon(ids.long_horizon.clone())?,
        orbit: result.orbit(ids.orbit.clone())?,
        result,
    })
}

/// Theorem 4.3.1 on a user's closed loop: `closed_loop(T)` builds
/// `x' = f(x, g(h(x), t/T))` at each sweep value (e.g. with
/// [`crate::model::from_fn::control_loop`]), the averaged closed loop (4.14) is its
/// quadrature mean ([`Averaged::new`]: exact for trigonometric polynomials in `τ` of
/// degree below 64, and for piecewise ones split at the parametrization's breakpoints),
/// and the records are [`check_study`]'s.
pub fn check_control_study<const N: usize, const M: usize, const P: usize, S, G, H>(
    s: &AveragingStudy<N>,
    ids: &BulletIds,
    closed_loop: impl Fn(f64) -> Result<ClosedLoop<S, G, H, M, P>, Error>,
) -> Result<StudyEvidence, Error>
where
    S: ControlSystem<N, M>,
    G: Parametrization<P, M>,
    H: Feedback<N, P>,
{
    check_study(s, ids, &closed_loop, |t| {
        Ok(Averaged::new(closed_loop(t)?)?)
    })
}

/// [`check_control_study`] with the averaged closed loop given in closed form,
/// `averaged(T)` (a field of `x` alone; its `t` is ignored by the study). The thesis's
/// Example 4.3.1 is checked this way, with `f̄ = (1 − x)² − 1`.
pub fn check_control_study_with_average<
    const N: usize,
    const M: usize,
    const P: usize,
    S,
    G,
    H,
    A,
>(
    s: &AveragingStudy<N>,
    ids: &BulletIds,
    closed_loop: impl Fn(f64) -> Result<ClosedLoop<S, G, H, M, P>, Error>,
    averaged: impl Fn(f64) -> Result<A, Error>,
) -> Result<StudyEvidence, Error>
where
    S: ControlSystem<N, M>,
    G: Parametrization<P, M>,
    H: Feedback<N, P>,
    A: VectorField<N>,
{
    check_study(s, ids, closed_loop, averaged)
}
