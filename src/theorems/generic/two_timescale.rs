//! Generic two-timescale studies (Theorem 4.4.2 and Lemma 4.4.1): a user's slow system
//! `x' = f(x, z)` (4.39), fast linear actuator `εz' = A_z z + g(v, t)` (4.40) with `g`
//! `T`-periodic in `t`, and feedback `v = l(x)`.
//!
//! Lemma 4.4.1: with `A_z` Hurwitz the fast system has a unique `T`-periodic steady state
//! `h_T(v, t)`; if `x*` is an exponentially stable equilibrium of the averaged slow field
//! `f̄(x, l(x)) = (1/T)∫₀ᵀ f(x, h_T(l(x), t)) dt`, then for small `ε` and `T` the full
//! system has a unique, locally exponentially stable `T`-periodic orbit with
//! `‖x_T − x*‖ ≤ k(ε + T)` and `‖z_T − h_T(l(x*), t)‖ ≤ k(ε + T)`, and `≤ kT` when
//! `p̄(0, 0) = 0` (the case this study holds the sizes to: an order fit in `T` at each
//! `ε`, [`TwoTimescaleStudy::expected_order`]).
//!
//! [`check_two_timescale_study`] measures, at every `(ε, T)` of the study: `h_T(l(x*), ·)`
//! by shooting the fast system ([`crate::averaging::two_timescale::steady_state`]), the
//! hypothesis on the averaged slow field ([`EquilibriumTest`], `f̄` by the periodic
//! trapezoid rule over `h_T`'s samples), and the full system's orbit (shot from
//! `(x*, h_T(l(x*), 0))`) with its size and every multiplier's error. The records carry
//! the user's names only.

use super::{equilibrium_evidence_at, order_evidence};
use crate::averaging::study::EquilibriumTest;
use crate::averaging::two_timescale::steady_state;
use crate::error::{Error, NumericsError};
use crate::evidence::{Evidence, round_sig};
use crate::model::{PeriodicField, VectorField};
use crate::numerics::convergence::Sweep;
use crate::numerics::periodic_orbit::{
    Multiplier, ShootingOptions, find_periodic_orbit, multipliers_with_error,
};
use nalgebra::{SMatrix, SVector};

/// One system of Lemma 4.4.1 at one `(ε, T)`: `x ∈ R^N`, `z ∈ R^K`, `v ∈ R^P`.
pub struct FastSlow<const N: usize, const K: usize, const P: usize, F, G, L> {
    /// The slow field `f(x, z)` of (4.39) (state units per second).
    pub slow: F,
    /// `A_z` of (4.40), Hurwitz (1/s, before the division by `ε`).
    pub fast_matrix: SMatrix<f64, K, K>,
    /// The fast system's input `g(v, t)` of (4.40), `T`-periodic in `t` (s).
    pub input: G,
    /// The feedback `v = l(x)`.
    pub feedback: L,
    /// The time-scale ratio `ε` (> 0) of the fast system.
    pub eps: f64,
    /// The period `T` of `g` (s).
    pub period: f64,
    /// The switching phases of `g` in `(0, 1)` (as [`PeriodicField::breakpoints`]).
    pub breakpoints: Vec<f64>,
}

impl<const N: usize, const K: usize, const P: usize, F, G, L> FastSlow<N, K, P, F, G, L>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, K>,
    L: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    /// The system with no switching phases. Errors if `eps` or `period` is not finite and
    /// > 0.
    pub fn new(
        slow: F,
        fast_matrix: SMatrix<f64, K, K>,
        input: G,
        feedback: L,
        eps: f64,
        period: f64,
    ) -> Result<Self, NumericsError> {
        Ok(Self {
            slow,
            fast_matrix,
            input,
            feedback,
            eps: crate::error::positive_arg("eps", eps)?,
            period: crate::error::positive_arg("period", period)?,
            breakpoints: Vec::new(),
        })
    }

    /// `h_T(l(x), t)` at the times of a period's samples (the shooting's grid from
    /// `t0 = 0`): the fast system's periodic steady state with `v = l(x)` frozen.
    pub fn steady_state_at(
        &self,
        x: &SVector<f64, N>,
        opts: &ShootingOptions,
    ) -> Result<crate::numerics::periodic_orbit::PeriodicOrbit<K>, NumericsError> {
        let v = (self.feedback)(x);
        steady_state(
            &self.fast_matrix,
            self.eps,
            |t| (self.input)(&v, t),
            self.period,
            &self.breakpoints,
            opts,
        )
    }

    /// The full system `(x, z)' = (f(x, z), (A_z z + g(l(x), t))/ε)` as a `T`-periodic field
    /// on `R^D`, `D = N + K` (else an `InvalidArgument` error).
    pub fn full<const D: usize>(
        &self,
    ) -> Result<FullSystem<'_, N, K, P, D, F, G, L>, NumericsError> {
        if N + K != D {
            return Err(NumericsError::InvalidArgument {
                name: "D (the full state's dimension)",
                value: D as f64,
                reason: "must be N + K, the slow and the fast dimensions",
            });
        }
        Ok(FullSystem { s: self })
    }
}

/// The full system of a [`FastSlow`] on `R^D` (`x` the first `N` components, `z` the
/// last `K`).
pub struct FullSystem<'a, const N: usize, const K: usize, const P: usize, const D: usize, F, G, L> {
    s: &'a FastSlow<N, K, P, F, G, L>,
}

impl<const N: usize, const K: usize, const P: usize, const D: usize, F, G, L> VectorField<D>
    for FullSystem<'_, N, K, P, D, F, G, L>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, K>,
    L: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    fn eval(&self, t: f64, s: &SVector<f64, D>) -> SVector<f64, D> {
        // D = N + K (checked by FastSlow::full), so every index is in range.
        let x = SVector::<f64, N>::from_fn(|i, _| s[i]);
        let z = SVector::<f64, K>::from_fn(|i, _| s[N + i]);
        let dx = (self.s.slow)(&x, &z);
        let dz = (self.s.fast_matrix * z + (self.s.input)(&(self.s.feedback)(&x), t)) / self.s.eps;
        SVector::<f64, D>::from_fn(|i, _| if i < N { dx[i] } else { dz[i - N] })
    }
}

impl<const N: usize, const K: usize, const P: usize, const D: usize, F, G, L> PeriodicField<D>
    for FullSystem<'_, N, K, P, D, F, G, L>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, K>,
    L: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    fn period(&self) -> f64 {
        self.s.period
    }
    fn breakpoints(&self) -> Vec<f64> {
        self.s.breakpoints.clone()
    }
}

/// The averaged slow field `f̄(x, l(x)) = (1/T)∫₀ᵀ f(x, h_T(l(x), t)) dt` of Lemma 4.4.1,
/// `h_T` shot at each evaluation and the mean the periodic trapezoid rule over its
/// samples. A failed steady state evaluates to NaN (which the hypothesis then refuses).
pub struct AveragedSlow<'a, const N: usize, const K: usize, const P: usize, F, G, L> {
    /// The system.
    pub system: &'a FastSlow<N, K, P, F, G, L>,
    /// The fast steady state's shooting options.
    pub shooting: ShootingOptions,
}

impl<const N: usize, const K: usize, const P: usize, F, G, L> VectorField<N>
    for AveragedSlow<'_, N, K, P, F, G, L>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, K>,
    L: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    fn eval(&self, _t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        match self.system.steady_state_at(x, &self.shooting) {
            Ok(h) if h.samples.len() > 1 => {
                let n = h.samples.len() - 1;
                let sum = h.samples[..n]
                    .iter()
                    .fold(SVector::<f64, N>::zeros(), |acc, z| {
                        acc + (self.system.slow)(x, z)
                    });
                sum / n as f64
            }
            _ => SVector::repeat(f64::NAN),
        }
    }
}

/// What to measure: a grid of `ε` and a sweep of `T`.
#[derive(Debug, Clone)]
pub struct TwoTimescaleStudy<const N: usize> {
    /// Name of the system in ids and claims.
    pub system: String,
    /// The values of `ε` (each finite and > 0).
    pub eps: Vec<f64>,
    /// The values of `T` (s).
    pub sweep: Sweep,
    /// `x*`, the equilibrium of the averaged slow field (state units).
    pub equilibrium: SVector<f64, N>,
    /// Shooting options of the fast steady state and of the full orbit.
    pub shooting: ShootingOptions,
    /// The order in `T` the orbit's sizes are held to at fixed `ε` (1: Lemma 4.4.1 with
    /// `p̄(0, 0) = 0`).
    pub expected_order: f64,
}

impl<const N: usize> TwoTimescaleStudy<N> {
    /// Defaults: `x* = 0`, default shooting, expected order 1.
    pub fn new(system: impl Into<String>, eps: Vec<f64>, sweep: Sweep) -> Self {
        Self {
            system: system.into(),
            eps,
            sweep,
            equilibrium: SVector::zeros(),
            shooting: ShootingOptions::default(),
            expected_order: 1.0,
        }
    }
}

/// What one `(ε, T)` gave.
#[derive(Debug, Clone, PartialEq)]
pub struct TwoTimescalePoint {
    /// `ε`.
    pub eps: f64,
    /// `T` (s).
    pub period: f64,
    /// `sup_t ‖x_T(t) − x*‖₂` over the orbit's samples (state units).
    pub slow_size: f64,
    /// `sup_t ‖z_T(t) − h_T(l(x*), t)‖₂` over the same samples (fast-state units).
    pub fast_size: f64,
    /// `max |μ|` of the full orbit, and its error (monodromy at two tolerances).
    pub spectral_radius: f64,
    /// The error of `spectral_radius`.
    pub spectral_radius_error: f64,
    /// Every multiplier of the full orbit, with its error.
    pub multipliers: Vec<Multiplier>,
    /// `max |μ|` of the fast steady state alone (`e^{T max Re λ(A_z)/ε}`).
    pub fast_spectral_radius: f64,
}

/// The records of a two-timescale study.
#[derive(Debug, Clone)]
pub struct TwoTimescaleEvidence {
    /// Every `(ε, T)`, `ε` outer, `T` inner.
    pub points: Vec<TwoTimescalePoint>,
    /// `x*` an exponentially stable equilibrium of `f̄(x, l(x))` at every `(ε, T)`.
    pub hypothesis: Evidence,
    /// Per `ε`: `sup‖x_T − x*‖ = O(T^p)`.
    pub slow_size: Vec<Evidence>,
    /// Per `ε`: `sup‖z_T − h_T(l(x*), t)‖ = O(T^p)`.
    pub fast_size: Vec<Evidence>,
    /// Every orbit locally exponentially stable: `|μ| < 1`.
    pub stability: Evidence,
}

impl TwoTimescaleEvidence {
    /// Every record: hypothesis, the slow sizes, the fast sizes, stability.
    pub fn records(&self) -> Vec<Evidence> {
        let mut out = vec![self.hypothesis.clone()];
        out.extend(self.slow_size.iter().cloned());
        out.extend(self.fast_size.iter().cloned());
        out.push(self.stability.clone());
        out
    }
}

/// Lemma 4.4.1 on a user's system: `system(ε, T)` builds it at each point of the study.
/// Ids: `{system}/averaged-equilibrium`, `{system}/slow-size/eps={ε}`,
/// `{system}/fast-size/eps={ε}`, `{system}/orbit-stability`.
///
/// Errors: an empty or non-positive `ε` grid, `D ≠ N + K`, a fast matrix that is not
/// Hurwitz (the fast steady state's), a failed shooting of the full orbit or of its
/// error bars (named by `ε` and `T`), and the fits' errors.
pub fn check_two_timescale_study<
    const N: usize,
    const K: usize,
    const P: usize,
    const D: usize,
    F,
    G,
    L,
>(
    s: &TwoTimescaleStudy<N>,
    system: impl Fn(f64, f64) -> Result<FastSlow<N, K, P, F, G, L>, Error>,
) -> Result<TwoTimescaleEvidence, Error>
where
    F: Fn(&SVector<f64, N>, &SVector<f64, K>) -> SVector<f64, N>,
    G: Fn(&SVector<f64, P>, f64) -> SVector<f64, K>,
    L: Fn(&SVector<f64, N>) -> SVector<f64, P>,
{
    if s.eps.is_empty() {
        return Err(NumericsError::TooFewPoints {
            what: "values of ε",
            need: 1,
            got: 0,
        }
        .into());
    }
    for &e in &s.eps {
        crate::error::positive_arg("eps", e)?;
    }
    crate::error::positive_arg("expected_order", s.expected_order)?;
    s.shooting.validate()?;
    if !s.equilibrium.iter().all(|v| v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "equilibrium",
            value: f64::NAN,
            reason: "must be finite",
        }
        .into());
    }
    let xs = s.equilibrium;
    let (mut points, mut tests, mut at) = (Vec::new(), Vec::new(), Vec::new());
    for &eps in &s.eps {
        for &t in s.sweep.values() {
            let named = |what: &'static str| {
                move |cause: NumericsError| NumericsError::AtSweepValue {
                    parameter_name: format!("(ε, T) = ({}, T)", crate::error::num(eps)),
                    parameter: t,
                    what,
                    cause: Box::new(cause),
                }
            };
            let sys = system(eps, t)?;
            let full = sys.full::<D>()?;
            let h = sys
                .steady_state_at(&xs, &s.shooting)
                .map_err(named("the fast steady state h_T(l(x*), t)"))?;
            let avg = AveragedSlow {
                system: &sys,
                shooting: s.shooting,
            };
            tests.push(
                EquilibriumTest::of(&avg, &xs).map_err(named("the averaged slow field at x*"))?,
            );
            at.push(format!(
                "ε={}, T={}",
                round_sig(eps, 3, 0.0),
                round_sig(t, 3, 0.0)
            ));
            let guess = SVector::<f64, D>::from_fn(|i, _| if i < N { xs[i] } else { h.x0[i - N] });
            let orbit = find_periodic_orbit(&full, &guess, &s.shooting)
                .map_err(named("the full system's periodic orbit"))?;
            if orbit.times != h.times {
                return Err(named("the fast steady state's sample times")(
                    NumericsError::InvalidArgument {
                        name: "sample times",
                        value: orbit.times.len() as f64,
                        reason: "the full orbit and the fast steady state must share one grid",
                    },
                )
                .into());
            }
            let (mut slow_size, mut fast_size) = (0.0f64, 0.0f64);
            for (y, hz) in orbit.samples.iter().zip(&h.samples) {
                let dx = SVector::<f64, N>::from_fn(|i, _| y[i] - xs[i]);
                let dz = SVector::<f64, K>::from_fn(|i, _| y[N + i] - hz[i]);
                slow_size = slow_size.max(dx.norm());
                fast_size = fast_size.max(dz.norm());
            }
            let (rho, multipliers) = multipliers_with_error(&full, &orbit, &s.shooting, 100.0)
                .map_err(named("the full orbit's multipliers"))?;
            points.push(TwoTimescalePoint {
                eps,
                period: t,
                slow_size,
                fast_size,
                spectral_radius: rho.value,
                spectral_radius_error: rho.error,
                multipliers,
                fast_spectral_radius: h.spectral_radius(),
            });
        }
    }
    let hypothesis = equilibrium_evidence_at(
        format!("{}/averaged-equilibrium", s.system),
        &s.system,
        "(ε, T)",
        &at,
        &tests,
    );
    let params: Vec<f64> = s.sweep.values().to_vec();
    let big_o = if s.expected_order == 1.0 {
        "O(T)".to_string()
    } else {
        format!("O(T^{})", s.expected_order)
    };
    let (mut slow, mut fast) = (Vec::new(), Vec::new());
    for (k, &eps) in s.eps.iter().enumerate() {
        let row = &points[k * params.len()..(k + 1) * params.len()];
        let e_txt = round_sig(eps, 3, 0.0);
        slow.push(order_evidence(
            Evidence::new(
                format!("{}/slow-size/eps={e_txt}", s.system),
                format!(
                    "{}: at ε={e_txt} the orbit's slow state stays within {big_o} of x*",
                    s.system
                ),
            ),
            "T",
            "sup‖x_T − x*‖",
            &params,
            &row.iter().map(|p| p.slow_size).collect::<Vec<_>>(),
            s.expected_order,
            "Lemma 4.4.1 with p̄(0,0) = 0: ‖x_T‖ ≤ kT",
        )?);
        fast.push(order_evidence(
            Evidence::new(
                format!("{}/fast-size/eps={e_txt}", s.system),
                format!(
                    "{}: at ε={e_txt} the orbit's fast state stays within {big_o} of the steady state h_T(l(x*), t)",
                    s.system
                ),
            ),
            "T",
            "sup‖z_T − h_T‖",
            &params,
            &row.iter().map(|p| p.fast_size).collect::<Vec<_>>(),
            s.expected_order,
            "Lemma 4.4.1 with p̄(0,0) = 0: ‖z_T − h_T(l(0), t)‖ ≤ kT",
        )?);
    }
    let worst = points
        .iter()
        .max_by(|a, b| a.spectral_radius.total_cmp(&b.spectral_radius));
    let (rho, rho_err) = worst.map_or((f64::NAN, f64::NAN), |p| {
        (p.spectral_radius, p.spectral_radius_error)
    });
    let fast_rho = points
        .iter()
        .map(|p| p.fast_spectral_radius)
        .fold(0.0, f64::max);
    let mut stability = Evidence::new(
        format!("{}/orbit-stability", s.system),
        format!(
            "{}: the full system has a locally exponentially stable T-periodic orbit at every (ε, T)",
            s.system
        ),
    )
    .figure("max Floquet multiplier modulus", rho)
    .figure("max |μ| of the fast steady state alone", fast_rho);
    for p in &points {
        stability = stability.detail(
            format!(
                "max |μ| at ε={}, T={}",
                round_sig(p.eps, 3, 0.0),
                round_sig(p.period, 3, 0.0)
            ),
            p.spectral_radius,
        );
    }
    let stability = stability
        .below(
            "every Floquet multiplier |μ| < 1",
            "Lemma 4.4.1: a unique, locally exponentially stable T-periodic orbit",
            rho,
            1.0,
        )
        .error(
            rho_err,
            "monodromy at rtol and rtol/100: |Δρ| + rtol‖M‖∞ + Nε‖M‖∞",
        );
    Ok(TwoTimescaleEvidence {
        points,
        hypothesis,
        slow_size: slow,
        fast_size: fast,
        stability,
    })
}
