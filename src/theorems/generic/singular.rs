//! Generic Theorem 4.4.1 studies: a user's autonomous two-timescale system
//! `x' = f(x, y)` (4.31), `εy' = A_y y + ε p(x, y)` (4.32), `x ∈ R^N`, `y ∈ R^K`.
//!
//! **Theorem 4.4.1.** With `f, p ∈ C¹`, `f(0, 0) = 0` and `A_y`, `A_x = ∂f/∂x(0, 0)`
//! Hurwitz, there is `ε*` such that for `0 < ε < ε*` the system has a unique equilibrium
//! `(x*, y*) = O(ε)`, locally exponentially stable; if `p(0, 0) = 0` it is `(0, 0)`.
//!
//! [`check_singular_study`] measures, at every `ε` of the study's sweep, the equilibrium
//! Newton finds from each guess (each guess's outcome kept), its size `‖(x*, y*)‖₂`, and
//! the eigenvalues of the full Jacobian there with their error
//! ([`EquilibriumTest::abscissa_error`]). Its records:
//! - `{system}/hypotheses`: `f(0, 0) = 0`, `A_y` Hurwitz and `A_x` Hurwitz, evaluated;
//! - `{system}/equilibrium-size`: `(x*, y*) = O(ε^p)` by a fitted order
//!   ([`SingularStudy::expected_order`], 1 for the theorem), or, when `p(0, 0) = 0`,
//!   `(x*, y*) = (0, 0)` to Newton's resolution (a demonstration: the origin is then an
//!   equilibrium by construction; what is measured is that Newton, started away from it,
//!   returns to it);
//! - `{system}/equilibrium-stability`: `Re λ < 0` at every `ε`, with the error bar, and
//!   how far apart the guesses' equilibria landed (figures: the theorem's uniqueness is
//!   local, so a second equilibrium far away is counted, not failed).
//!
//! The records carry the user's names only. A point where no guess converges is kept as
//! a failure (it names `ε`, the guess and the cause) and fails the stability record: for
//! `ε` beyond `ε*` there may be no equilibrium at all, which the theorem allows.

use super::control::nan_max;
use super::order_evidence;
use crate::averaging::study::{EquilibriumTest, StudyError};
use crate::error::{Error, NumericsError};
use crate::evidence::{Evidence, round_sig};
use crate::model::VectorField;
use crate::numerics::convergence::Sweep;
use crate::numerics::newton::equilibrium;
use nalgebra::{SMatrix, SVector};

/// The system of Theorem 4.4.1: `x' = f(x, y)`, `εy' = A_y y + ε p(x, y)`.
pub struct Perturbed<const N: usize, const K: usize, F, P> {
    /// `f(x, y)` of (4.31) (state units per second), with `f(0, 0) = 0`.
    pub slow: F,
    /// `A_y` of (4.32), Hurwitz (1/s, before the division by `ε`).
    pub fast_matrix: SMatrix<f64, K, K>,
    /// `p(x, y)` of (4.32) (fast-state units per second).
    pub perturbation: P,
}

impl<const N: usize, const K: usize, F, P> Perturbed<N, K, F, P>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    P: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    /// The system at `ε` as one autonomous field on `R^D`, `D = N + K`
    /// (`(x, y)' = (f(x, y), A_y y/ε + p(x, y))`). Errors if `ε` is not finite and > 0 or
    /// `D ≠ N + K`.
    pub fn at<const D: usize>(
        &self,
        eps: f64,
    ) -> Result<PerturbedField<'_, N, K, D, F, P>, NumericsError> {
        crate::error::positive_arg("eps", eps)?;
        if N + K != D {
            return Err(NumericsError::InvalidArgument {
                name: "D (the full state's dimension)",
                value: D as f64,
                reason: "must be N + K, the slow and the fast dimensions",
            });
        }
        Ok(PerturbedField { s: self, eps })
    }
}

/// A [`Perturbed`] system at one `ε`, as a field on `R^D` (`x` the first `N`
/// components, `y` the last `K`).
pub struct PerturbedField<'a, const N: usize, const K: usize, const D: usize, F, P> {
    s: &'a Perturbed<N, K, F, P>,
    eps: f64,
}

impl<const N: usize, const K: usize, const D: usize, F, P> VectorField<D>
    for PerturbedField<'_, N, K, D, F, P>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    P: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    fn eval(&self, _t: f64, s: &SVector<f64, D>) -> SVector<f64, D> {
        // D = N + K (checked by Perturbed::at), so every index is in range.
        let x = SVector::<f64, N>::from_fn(|i, _| s[i]);
        let y = SVector::<f64, K>::from_fn(|i, _| s[N + i]);
        let dx = (self.s.slow)(&x, &y);
        let dy = self.s.fast_matrix * y / self.eps + (self.s.perturbation)(&x, &y);
        SVector::<f64, D>::from_fn(|i, _| if i < N { dx[i] } else { dy[i - N] })
    }
}

/// What to measure: a sweep of `ε` and Newton's guesses.
#[derive(Debug, Clone)]
pub struct SingularStudy<const D: usize> {
    /// Name of the system in ids and claims.
    pub system: String,
    /// The values of `ε` (dimensionless, > 0).
    pub sweep: Sweep,
    /// Newton's starting points `(x, y)` (state units), each tried at every `ε`. Default:
    /// the origin and a point 0.05 off it in every component (the second one tells a
    /// Newton that stays where it starts from one that finds the equilibrium).
    pub guesses: Vec<SVector<f64, D>>,
    /// Newton's tolerance on `‖F‖∞` (state units per second; default 1e-12).
    pub newton_tolerance: f64,
    /// The order in `ε` the equilibrium's size is held to when `p(0, 0) ≠ 0` (1: the
    /// theorem's `O(ε)`).
    pub expected_order: f64,
}

impl<const D: usize> SingularStudy<D> {
    /// Defaults: guesses `0` and `0.05·(1, …, 1)`, tolerance 1e-12, order 1.
    pub fn new(system: impl Into<String>, sweep: Sweep) -> Self {
        Self {
            system: system.into(),
            sweep,
            guesses: vec![SVector::zeros(), SVector::repeat(0.05)],
            newton_tolerance: 1e-12,
            expected_order: 1.0,
        }
    }
}

/// What one `ε` gave.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularPoint {
    /// `ε`.
    pub eps: f64,
    /// Each guess's equilibrium `(x*, y*)` (state units), or why Newton failed, in the
    /// order of [`SingularStudy::guesses`].
    pub guesses: Vec<Result<Vec<f64>, StudyError>>,
    /// The equilibrium of the first guess that converged, `None` if none did.
    pub equilibrium: Option<Vec<f64>>,
    /// `‖(x*, y*)‖₂` of that equilibrium (state units; NaN if none).
    pub size: f64,
    /// `max Re λ` of the full Jacobian there (1/s; NaN if none).
    pub abscissa: f64,
    /// Its error ([`EquilibriumTest::abscissa_error`]; NaN if none).
    pub abscissa_error: f64,
    /// The largest distance of another converged guess's equilibrium from it (state
    /// units): above Newton's resolution, a second equilibrium.
    pub spread: f64,
}

/// The records of a Theorem 4.4.1 study.
#[derive(Debug, Clone)]
pub struct SingularEvidence {
    /// Every `ε`, in the sweep's order.
    pub points: Vec<SingularPoint>,
    /// `f(0, 0) = 0`, `A_y` and `A_x` Hurwitz.
    pub hypotheses: Evidence,
    /// `(x*, y*) = O(ε)`, or `(0, 0)` when `p(0, 0) = 0`.
    pub size: Evidence,
    /// Locally exponentially stable at every `ε`.
    pub stability: Evidence,
}

impl SingularEvidence {
    /// Every record: hypotheses, size, stability.
    pub fn records(&self) -> Vec<Evidence> {
        vec![
            self.hypotheses.clone(),
            self.size.clone(),
            self.stability.clone(),
        ]
    }
}

/// Newton's resolution of an equilibrium: `tol·‖J⁻¹‖` is the distance a residual of
/// `tol` allows; with `‖J⁻¹‖` not computed here, the zero test and the count of guesses
/// that landed elsewhere use `SPREAD_FACTOR · tol` relative to `1 + ‖x*‖∞`. A chosen
/// factor: 1e4 covers an inverse Jacobian up to 1e4 (time constants up to 1e4 s).
pub const SPREAD_FACTOR: f64 = 1e4;

/// Theorem 4.4.1 on a user's system: `system` built once (its `ε`-independent parts),
/// evaluated at each `ε` of the sweep.
///
/// Errors: no guesses, a non-finite guess, a tolerance or order that is not finite
/// and positive, `D ≠ N + K`, and non-finite Jacobians at the origin. Newton's failures are the
/// points' outcomes, not errors.
pub fn check_singular_study<const N: usize, const K: usize, const D: usize, F, P>(
    s: &SingularStudy<D>,
    system: &Perturbed<N, K, F, P>,
) -> Result<SingularEvidence, Error>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    P: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    if s.guesses.is_empty() {
        return Err(NumericsError::TooFewPoints {
            what: "Newton guesses",
            need: 1,
            got: 0,
        }
        .into());
    }
    if !s.guesses.iter().all(|g| g.iter().all(|v| v.is_finite())) {
        return Err(NumericsError::InvalidArgument {
            name: "guesses",
            value: f64::NAN,
            reason: "every component must be finite",
        }
        .into());
    }
    crate::error::positive_arg("newton_tolerance", s.newton_tolerance)?;
    crate::error::positive_arg("expected_order", s.expected_order)?;
    // Validates D = N + K before any work.
    system.at::<D>(1.0)?;
    let hypotheses = hypotheses_evidence(s, system)?;
    let p00 = (system.perturbation)(&SVector::zeros(), &SVector::zeros()).amax();
    let preserved = p00 == 0.0;

    let mut points = Vec::new();
    for &eps in s.sweep.values() {
        let field = system.at::<D>(eps)?;
        let outcomes: Vec<Result<SVector<f64, D>, StudyError>> = s
            .guesses
            .iter()
            .map(|g| equilibrium(&field, g, s.newton_tolerance).map_err(StudyError::from))
            .collect();
        let first = outcomes.iter().find_map(|o| o.as_ref().ok()).copied();
        let (size, abscissa, abscissa_error, spread) = match &first {
            Some(x) => {
                let test = EquilibriumTest::of(&field, x)?;
                let spread = outcomes
                    .iter()
                    .filter_map(|o| o.as_ref().ok())
                    .map(|y| (y - x).norm())
                    .fold(0.0, f64::max);
                (x.norm(), test.abscissa(), test.abscissa_error, spread)
            }
            None => (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        };
        points.push(SingularPoint {
            eps,
            guesses: outcomes
                .into_iter()
                .map(|o| o.map(|x| x.iter().copied().collect()))
                .collect(),
            equilibrium: first.map(|x| x.iter().copied().collect()),
            size,
            abscissa,
            abscissa_error,
            spread,
        });
    }

    // The fit runs on the values of ε with an equilibrium; a missing one fails the
    // record below (the study's sweep claims 0 < ε < ε*).
    let (eps, sizes): (Vec<f64>, Vec<f64>) = points
        .iter()
        .filter(|p| p.equilibrium.is_some())
        .map(|p| (p.eps, p.size))
        .unzip();
    let missing = points.len() - eps.len();
    // Newton's resolution at each point: SPREAD_FACTOR·tol·(1 + ‖x*‖∞).
    let tolerances: Vec<f64> = points
        .iter()
        .map(|p| {
            let amax = p
                .equilibrium
                .as_ref()
                .map_or(0.0, |x| x.iter().fold(0.0, |a: f64, v| a.max(v.abs())));
            SPREAD_FACTOR * s.newton_tolerance * (1.0 + amax)
        })
        .collect();
    let resolution = tolerances.iter().copied().fold(0.0, f64::max);
    let size = if preserved {
        let max = sizes.iter().copied().fold(0.0, f64::max);
        Evidence::new(
            format!("{}/equilibrium-size", s.system),
            format!(
                "{}: with p(0,0) = 0 the equilibrium is (0, 0) at every ε",
                s.system
            ),
        )
        .figure_with_floor("max ‖(x*, y*)‖ over the sweep", max, 1e-300)
        .at_most(
            format!("‖(x*, y*)‖ ≤ {SPREAD_FACTOR}·tol·(1 + ‖x*‖∞)"),
            "Theorem 4.4.1: if p(0,0) = 0 then (x*, y*) = (0, 0); the bound is Newton's resolution",
            max,
            resolution,
        )
        .demonstration()
    } else {
        let big_o = if s.expected_order == 1.0 {
            "O(ε)".to_string()
        } else {
            format!("O(ε^{})", s.expected_order)
        };
        order_evidence(
            Evidence::new(
                format!("{}/equilibrium-size", s.system),
                format!(
                    "{}: the equilibrium moves from the origin by {big_o}",
                    s.system
                ),
            )
            .figure("max ‖p(0, 0)‖∞", p00),
            "ε",
            "‖(x*, y*)‖",
            &eps,
            &sizes,
            s.expected_order,
            "Theorem 4.4.1: a unique equilibrium (x*, y*) = O(ε)",
        )?
    }
    .figure("values of ε where no guess converged", missing as f64)
    .at_most(
        "an equilibrium at every ε of the sweep (fewer than 1 missing)",
        "Theorem 4.4.1: an equilibrium for 0 < ε < ε* (the sweep is the study's claim of ε*)",
        missing as f64,
        0.5,
    )
    .error(0.0, "a count, exact");

    let abscissa = points
        .iter()
        .map(|p| p.abscissa)
        .fold(f64::NEG_INFINITY, nan_max);
    let abscissa_error = points.iter().map(|p| p.abscissa_error).fold(0.0, nan_max);
    let spread = points.iter().map(|p| p.spread).fold(0.0, nan_max);
    // The theorem's uniqueness is local: another equilibrium far away is no
    // contradiction, so it is counted and named, not failed.
    let elsewhere = points
        .iter()
        .zip(&tolerances)
        .filter(|(p, tol)| p.spread > **tol)
        .count();
    let mut stability = Evidence::new(
        format!("{}/equilibrium-stability", s.system),
        format!(
            "{}: the equilibrium is locally exponentially stable at every ε",
            s.system
        ),
    )
    .figure(
        "max Re λ of the Jacobian at (x*, y*) over the sweep",
        abscissa,
    )
    .figure_with_floor(
        "largest distance between the guesses' equilibria",
        spread,
        1e-300,
    )
    .figure(
        "points where a guess landed on another equilibrium",
        elsewhere as f64,
    );
    for p in &points {
        stability = stability.detail(
            format!("max Re λ at ε={}", round_sig(p.eps, 3, 0.0)),
            p.abscissa,
        );
    }
    let stability = stability
        .below(
            "Re λ < 0 at every ε",
            "Theorem 4.4.1: the equilibrium is locally exponentially stable",
            abscissa,
            0.0,
        )
        .error(
            abscissa_error,
            "the larger of round-off (1e-9·‖J‖∞) and the change of max Re λ at 8× the difference step (EquilibriumTest::abscissa_error)",
        )
        ;
    Ok(SingularEvidence {
        points,
        hypotheses,
        size,
        stability,
    })
}

/// The `ε`-independent hypotheses: `f(0, 0) = 0`, `A_y` Hurwitz, `A_x` Hurwitz.
fn hypotheses_evidence<const N: usize, const K: usize, const D: usize, F, P>(
    s: &SingularStudy<D>,
    system: &Perturbed<N, K, F, P>,
) -> Result<Evidence, Error>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    P: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, K>,
{
    let slow_at_zero_y = crate::model::from_fn::FnField::new(|_t: f64, x: &SVector<f64, N>| {
        (system.slow)(x, &SVector::zeros())
    });
    let ax = EquilibriumTest::of(&slow_at_zero_y, &SVector::zeros())?;
    let ay = crate::numerics::linalg::eigenvalues(&system.fast_matrix)?;
    let ay_abscissa = ay.iter().map(|l| l.re).fold(f64::NEG_INFINITY, nan_max);
    let ay_norm = (0..K)
        .map(|i| {
            (0..K)
                .map(|k| system.fast_matrix[(i, k)].abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    Ok(Evidence::new(
        format!("{}/hypotheses", s.system),
        format!(
            "{}: f(0,0) = 0, and A_y and A_x = ∂f/∂x(0,0) are Hurwitz",
            s.system
        ),
    )
    .figure_with_floor("‖f(0, 0)‖∞", ax.residual, 1e-300)
    .figure("max Re λ of A_y", ay_abscissa)
    .figure("max Re λ of A_x", ax.abscissa())
    .at_most(
        "f(0, 0) = 0 to 1e-8",
        "Theorem 4.4.1's hypothesis",
        ax.residual,
        ax.tolerance,
    )
    .error(0.0, "the residual is evaluated, not estimated")
    .below(
        "every eigenvalue of A_y has Re λ < 0",
        "Theorem 4.4.1's hypothesis: A_y Hurwitz",
        ay_abscissa,
        0.0,
    )
    .error(
        1e-12 * ay_norm.max(1.0),
        "eigenvalues of the given matrix: round-off ≈ K·ε·‖A_y‖∞, with a large factor",
    )
    .below(
        "every eigenvalue of A_x has Re λ < 0",
        "Theorem 4.4.1's hypothesis: A_x Hurwitz",
        ax.abscissa(),
        0.0,
    )
    .error(
        ax.abscissa_error,
        "central-difference Jacobian at two steps (EquilibriumTest::abscissa_error)",
    ))
}
