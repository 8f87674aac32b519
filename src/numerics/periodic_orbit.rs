//! Periodic orbits of `T`-periodic systems by Newton shooting on the period map.
//!
//! The period map is `P(x0) = φ(t0 + T; t0, x0)`; a `T`-periodic solution is a
//! fixed point `P(x*) = x*`. Newton's step solves `(M − I) δ = −(P(x) − x)`
//! with the monodromy `M = ∂P/∂x0` from the variational equations. The
//! eigenvalues of `M` at the fixed point are the Floquet multipliers: the
//! orbit is locally exponentially stable iff all lie strictly inside the unit circle.

use super::field::PeriodicField;
use super::integrate::{IntegratorOptions, Schedule, flow_with_sensitivity, grid, sample};
use super::linalg::{eigenvalues, solve};
use crate::error::NumericsError;
use nalgebra::{Complex, SMatrix, SVector};

/// Options of the shooting method.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShootingOptions {
    /// Converged when `‖P(x) − x‖∞ ≤ tol·(1 + ‖x‖∞)`.
    pub tol: f64,
    /// Most Newton iterations before `NewtonDidNotConverge` (default 40).
    pub max_iterations: usize,
    /// Trial steps of one Newton iteration (the full step, then halved): a trial is
    /// taken when the residual decreases, or, after 17 halvings (λ < 1e-5), anyway.
    /// With fewer than 18 trials an iteration that finds no decrease ends the search
    /// with `NewtonDidNotConverge` at once: a cheap failure, for sweeps that expect
    /// some points to have no orbit (the atlas). Default 20.
    pub max_halvings: usize,
    /// The integrator of the period map and its variational equations.
    pub integrator: IntegratorOptions,
    /// Samples per period for the orbit's amplitude (sup norm), on top of the switching phases.
    pub samples_per_period: usize,
    /// Phase of the section: shooting starts at `t0 = phase·T`.
    pub phase: f64,
}

/// Most samples per period a shooting may ask for: the samples are stored, so this
/// bounds the memory an orbit takes (16 MB for N = 12); raise it by sampling the orbit
/// yourself with `numerics::integrate::sample`.
pub const MAX_SAMPLES_PER_PERIOD: usize = 1 << 17;

impl ShootingOptions {
    /// The same options with the shooting tolerance and the integrator's `rtol` and
    /// `atol` divided by `factor`: the second run whose difference from the first
    /// estimates the first's error.
    pub fn tighter(&self, factor: f64) -> Self {
        Self {
            tol: self.tol / factor,
            integrator: IntegratorOptions {
                rtol: self.integrator.rtol / factor,
                atol: self.integrator.atol / factor,
                ..self.integrator
            },
            ..*self
        }
    }

    /// Checks the options: `tol` finite and > 0, `phase` finite in [0, 1),
    /// `samples_per_period` at most [`MAX_SAMPLES_PER_PERIOD`], valid integrator options.
    pub fn validate(&self) -> Result<(), NumericsError> {
        crate::error::positive_arg("tol", self.tol)?;
        if !(self.phase.is_finite() && (0.0..1.0).contains(&self.phase)) {
            return Err(NumericsError::InvalidArgument {
                name: "phase",
                value: self.phase,
                reason: "must be finite and in [0, 1)",
            });
        }
        if self.samples_per_period > MAX_SAMPLES_PER_PERIOD {
            return Err(NumericsError::InvalidArgument {
                name: "samples_per_period",
                value: self.samples_per_period as f64,
                reason: "at most MAX_SAMPLES_PER_PERIOD (2^17): the samples are stored",
            });
        }
        self.integrator.validate()
    }
}

impl Default for ShootingOptions {
    /// `tol = 1e-10`: ten times above the integrator's `rtol`, so the fixed point is
    /// resolved as far as the period map itself is.
    fn default() -> Self {
        Self {
            tol: 1e-10,
            max_iterations: 40,
            max_halvings: 20,
            integrator: IntegratorOptions::default(),
            samples_per_period: 256,
            phase: 0.0,
        }
    }
}

/// A `T`-periodic solution and what is known about it.
#[derive(Debug, Clone)]
pub struct PeriodicOrbit<const N: usize> {
    /// The orbit's state at the section `t0`.
    pub x0: SVector<f64, N>,
    /// The section's time `t0 = phase·T` (s).
    pub t0: f64,
    /// The period `T` (s), the field's.
    pub period: f64,
    /// `∂P/∂x0` at the fixed point.
    pub monodromy: SMatrix<f64, N, N>,
    /// Eigenvalues of the monodromy.
    pub multipliers: Vec<Complex<f64>>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final `‖P(x) − x‖∞`.
    pub residual: f64,
    /// The orbit sampled at `times` over one period (both ends included).
    pub times: Vec<f64>,
    /// The orbit's states at `times`.
    pub samples: Vec<SVector<f64, N>>,
}

impl<const N: usize> PeriodicOrbit<N> {
    /// Largest modulus of the Floquet multipliers.
    pub fn spectral_radius(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    /// `sup_t ‖x_T(t) − center‖₂` over the sampled period (the orbit's size about `center`).
    pub fn amplitude_about(&self, center: &SVector<f64, N>) -> f64 {
        self.samples
            .iter()
            .map(|x| (x - center).norm())
            .fold(0.0, f64::max)
    }

    /// `sup_t ‖x_T(t) − center‖₂` as an interval: the sampled maximum refined, and an
    /// upper end that bounds what lies between samples (see
    /// [`super::compare::sup_bound`]): every interval whose bound could exceed the
    /// samples' maximum is re-integrated on 16 sub-intervals from its left sample.
    pub fn amplitude_bounds<F: PeriodicField<N>>(
        &self,
        f: &F,
        center: &SVector<f64, N>,
        opts: &IntegratorOptions,
    ) -> Result<super::compare::SupBound, NumericsError> {
        let schedule = Schedule::of(f)?;
        let g: Vec<f64> = self.samples.iter().map(|x| (x - center).norm()).collect();
        let speed: Vec<f64> = self
            .times
            .iter()
            .zip(&self.samples)
            .map(|(t, x)| f.eval(*t, x).norm())
            .collect();
        super::compare::sup_bound(&self.times, &g, &speed, |k| {
            let (t0, t1) = (self.times[k], self.times[k + 1]);
            let ts: Vec<f64> = (0..=16).map(|j| t0 + (t1 - t0) * j as f64 / 16.0).collect();
            let xs = sample(f, &schedule, t0, &self.samples[k], &ts, opts)?;
            let gs = xs.iter().map(|x| (x - center).norm()).collect();
            let ss = ts
                .iter()
                .zip(&xs)
                .map(|(t, x)| f.eval(*t, x).norm())
                .collect();
            Ok((ts, gs, ss))
        })
    }

    /// `sup_t ‖x_T(t)‖₂`: the size of the limit cycle about the origin (Lemma 4.2.1, bullet 3).
    pub fn amplitude(&self) -> f64 {
        self.amplitude_about(&SVector::zeros())
    }

    /// Peak-to-peak size of component `i < N` over the period (the ripple), in the
    /// component's unit.
    pub fn ripple(&self, i: usize) -> Result<f64, NumericsError> {
        if i >= N {
            return Err(NumericsError::InvalidArgument {
                name: "component",
                value: i as f64,
                reason: "must be below the state's dimension",
            });
        }
        let (lo, hi) = self
            .samples
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x[i]), hi.max(x[i]))
            });
        Ok(hi - lo)
    }

    /// Mean of the orbit over the period (trapezoid over the samples).
    pub fn mean(&self) -> SVector<f64, N> {
        let n = self.samples.len();
        let mut acc = SVector::<f64, N>::zeros();
        for k in 0..n - 1 {
            acc += (self.samples[k] + self.samples[k + 1])
                * (0.5 * (self.times[k + 1] - self.times[k]));
        }
        acc / self.period
    }

    /// Error of the fixed point `x0`, in the state's units, to first order:
    /// `(r + rtol·(1 + ‖x0‖∞))·‖(M − I)⁻¹‖∞` with `r` the Newton residual reached and
    /// `rtol` the integrator's tolerance (the period map's own error, taken as one rtol of
    /// the state; the plateau study eq-5.4 measures it below that). A state at time `t`
    /// moves by `Φ(t)` times this; for the stable orbits here `‖Φ(t)‖ ≤ 1` to first order
    /// over a period is not guaranteed, so this is the error at the section. Infinite if
    /// `M − I` is singular.
    pub fn fixed_point_error(&self, rtol: f64) -> f64 {
        let a = self.monodromy - SMatrix::<f64, N, N>::identity();
        a.try_inverse().map_or(f64::INFINITY, |inv| {
            let norm = (0..N)
                .map(|i| (0..N).map(|j| inv[(i, j)].abs()).sum::<f64>())
                .fold(0.0, f64::max);
            (self.residual + rtol * (1.0 + self.x0.amax())) * norm
        })
    }

    /// Peak-to-peak size of component `i` as an interval: the refined sampled range, and
    /// an upper end that bounds what lies between samples (the sups of `x_i` and `−x_i`
    /// by [`super::compare::sup_along`], speed `|f_i|`). Returns `(lower, upper)`.
    pub fn ripple_bounds<F: PeriodicField<N>>(
        &self,
        f: &F,
        i: usize,
        opts: &IntegratorOptions,
    ) -> Result<(f64, f64), NumericsError> {
        if i >= N {
            return Err(NumericsError::InvalidArgument {
                name: "component",
                value: i as f64,
                reason: "must be below the state's dimension",
            });
        }
        let schedule = Schedule::of(f)?;
        let speed = |t: f64, x: &SVector<f64, N>| f.eval(t, x)[i].abs();
        let hi = super::compare::sup_along(
            f,
            &schedule,
            &self.times,
            &self.samples,
            |_, x| x[i],
            speed,
            opts,
        )?;
        let lo = super::compare::sup_along(
            f,
            &schedule,
            &self.times,
            &self.samples,
            |_, x| -x[i],
            speed,
            opts,
        )?;
        Ok((hi.lower + lo.lower, hi.upper + lo.upper))
    }

    /// `min_i |μ_i − 1|`: how far the orbit is from a multiplier at 1 (a non-isolated
    /// orbit, or a continuum of them, has one there).
    pub fn distance_from_one(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|z| (z - Complex::new(1.0, 0.0)).norm())
            .fold(f64::INFINITY, f64::min)
    }

    /// Slowest exponential rate of approach, `−ln ρ(M)/T` (1/s).
    pub fn decay_rate(&self) -> f64 {
        -self.spectral_radius().ln() / self.period
    }
}

/// Finds the `T`-periodic orbit of `f` near `guess` by Newton shooting.
///
/// Steps are damped (halved, up to `opts.max_halvings` trials, 20 by default) when the
/// residual would grow, so guesses anywhere in the basin of a stable orbit converge.
pub fn find_periodic_orbit<const N: usize, F: PeriodicField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    opts: &ShootingOptions,
) -> Result<PeriodicOrbit<N>, NumericsError> {
    opts.validate()?;
    if !guess.iter().all(|v| v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "guess",
            value: f64::NAN,
            reason: "must be finite",
        });
    }
    let schedule = Schedule::of(f)?;
    let period = schedule.period();
    let t0 = opts.phase * period;
    let t1 = t0 + period;
    let o = &opts.integrator;
    let mut x = *guess;
    let (px, mut m) = flow_with_sensitivity(f, &schedule, t0, &x, t1, o)?;
    let mut r = px - x;
    let mut res = r.amax();
    let mut it = 0;
    while res > opts.tol * (1.0 + x.amax()) {
        if it >= opts.max_iterations {
            return Err(NumericsError::NewtonDidNotConverge {
                iterations: it,
                residual: res,
            });
        }
        it += 1;
        let a = m - SMatrix::<f64, N, N>::identity();
        let delta = solve(&a, &(-r)).ok_or(NumericsError::Singular {
            context: "Newton shooting (M − I is singular: a multiplier equals 1)",
            rank: N.saturating_sub(1),
            need: N,
        })?;
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..opts.max_halvings {
            let xt = x + delta * lambda;
            if let Ok((pxt, mt)) = flow_with_sensitivity(f, &schedule, t0, &xt, t1, o) {
                let rt = pxt - xt;
                if rt.amax() < res || lambda < 1e-5 {
                    x = xt;
                    m = mt;
                    r = rt;
                    res = rt.amax();
                    accepted = true;
                    break;
                }
            }
            lambda *= 0.5;
        }
        if !accepted {
            return Err(NumericsError::NewtonDidNotConverge {
                iterations: it,
                residual: res,
            });
        }
    }
    let mut times = grid(t0, t1, opts.samples_per_period.max(8))?;
    for &s in schedule.phases() {
        times.push(t0 + s * period);
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    let samples = sample(f, &schedule, t0, &x, &times, o)?;
    Ok(PeriodicOrbit {
        x0: x,
        t0,
        period,
        monodromy: m,
        multipliers: eigenvalues(&m)?,
        iterations: it,
        residual: res,
        times,
        samples,
    })
}

/// The spectral radius of an orbit's monodromy with an error bar.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralRadius {
    /// `max |μ|` from the orbit's monodromy.
    pub value: f64,
    /// Its numerical error (see [`spectral_radius_with_error`]).
    pub error: f64,
    /// `max |μ|` from the monodromy at the tighter tolerance.
    pub tight: f64,
}

impl SpectralRadius {
    /// The verdict-deciding one of several: the largest `ρ − error` if any is above 1
    /// (a sure instability anywhere decides), else the largest `ρ + error` (the point
    /// closest to straddling 1). A `max |μ|` taken at the largest `ρ` alone can miss a
    /// point with a slightly smaller `ρ` and a larger error.
    pub fn worst(all: &[SpectralRadius]) -> Option<SpectralRadius> {
        let unstable = all
            .iter()
            .filter(|r| r.value - r.error > 1.0)
            .max_by(|a, b| (a.value - a.error).total_cmp(&(b.value - b.error)));
        unstable
            .or_else(|| {
                all.iter()
                    .max_by(|a, b| (a.value + a.error).total_cmp(&(b.value + b.error)))
            })
            .copied()
    }

    /// Stable only if `ρ + error < 1`, unstable only if `ρ − error > 1`; `None` when
    /// the error bar straddles 1 (marginal: a conservative system, a non-isolated orbit).
    pub fn stable(&self) -> Option<bool> {
        if self.value + self.error < 1.0 {
            Some(true)
        } else if self.value - self.error > 1.0 {
            Some(false)
        } else {
            None
        }
    }
}

/// `max |μ|` of `orbit` with its error. The orbit is shot again from its state with the
/// shooting and integrator tolerances divided by `tighten` (≥ 2), so both the fixed
/// point's and the integration's errors reach the tighter monodromy `M_t` (if that
/// Newton fails, `M_t` is the monodromy at the same state). The error is
/// `max(|ρ(M_t) − ρ(M)|, ‖M_t − M‖_F, rtol·‖M‖∞) + N·ε·‖M‖∞`: the observed change, the
/// change of the matrix (which bounds the eigenvalues' for a normal `M`; for a
/// non-normal one the eigenvector conditioning multiplies it, not included), the
/// accuracy the looser monodromy can claim whatever the difference shows (two runs can
/// agree by chance), and the eigenvalue solver's round-off. An estimate, not an
/// enclosure: the kind DESIGN.md asks of a `numerical` figure.
pub fn spectral_radius_with_error<const N: usize, F: PeriodicField<N>>(
    f: &F,
    orbit: &PeriodicOrbit<N>,
    opts: &ShootingOptions,
    tighten: f64,
) -> Result<SpectralRadius, NumericsError> {
    let m = tight_monodromy(f, orbit, opts, tighten)?;
    radius_against(orbit, &m, opts)
}

/// The monodromy of `orbit` at tolerances divided by `tighten` (see
/// [`spectral_radius_with_error`]).
fn tight_monodromy<const N: usize, F: PeriodicField<N>>(
    f: &F,
    orbit: &PeriodicOrbit<N>,
    opts: &ShootingOptions,
    tighten: f64,
) -> Result<SMatrix<f64, N, N>, NumericsError> {
    if !(tighten.is_finite() && tighten >= 2.0) {
        return Err(NumericsError::InvalidArgument {
            name: "tighten",
            value: tighten,
            reason: "must be finite and ≥ 2",
        });
    }
    let schedule = Schedule::of(f)?;
    let o = IntegratorOptions {
        rtol: opts.integrator.rtol / tighten,
        atol: opts.integrator.atol / tighten,
        ..opts.integrator
    };
    let tight_opts = ShootingOptions {
        tol: opts.tol / tighten,
        integrator: o,
        samples_per_period: 8,
        ..*opts
    };
    Ok(match find_periodic_orbit(f, &orbit.x0, &tight_opts) {
        Ok(t) => t.monodromy,
        Err(_) => {
            flow_with_sensitivity(
                f,
                &schedule,
                orbit.t0,
                &orbit.x0,
                orbit.t0 + orbit.period,
                &o,
            )?
            .1
        }
    })
}

/// `‖M‖∞`, the largest absolute row sum.
fn inf_norm<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    (0..N)
        .map(|i| (0..N).map(|j| m[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// The floor every multiplier's error shares: `max(‖M_t − M‖_F, rtol·‖M‖∞)`, and the
/// solver's round-off `N·ε·‖M‖∞` (see [`spectral_radius_with_error`]).
fn shared_error<const N: usize>(
    orbit: &PeriodicOrbit<N>,
    m: &SMatrix<f64, N, N>,
    opts: &ShootingOptions,
) -> (f64, f64) {
    let norm = inf_norm(&orbit.monodromy);
    (
        (m - orbit.monodromy)
            .norm()
            .max(opts.integrator.rtol * norm),
        N as f64 * f64::EPSILON * norm,
    )
}

fn radius_against<const N: usize>(
    orbit: &PeriodicOrbit<N>,
    m: &SMatrix<f64, N, N>,
    opts: &ShootingOptions,
) -> Result<SpectralRadius, NumericsError> {
    let rho = orbit.spectral_radius();
    let tight = eigenvalues(m)?.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let (floor, round_off) = shared_error(orbit, m, opts);
    let error = (tight - rho).abs().max(floor) + round_off;
    Ok(SpectralRadius {
        value: rho,
        error,
        tight,
    })
}

/// One Floquet multiplier `μ = re + i·im` (dimensionless: the factor by which a
/// perturbation along its eigenvector grows over one period), with its numerical error
/// when one was estimated.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Multiplier {
    /// `Re μ`.
    #[serde(with = "crate::json::reals")]
    pub re: f64,
    /// `Im μ`.
    #[serde(with = "crate::json::reals")]
    pub im: f64,
    /// The error of `μ` as a complex number (a bound on `|Δμ|`, see
    /// [`multipliers_with_error`]); `None` when not estimated.
    #[serde(with = "crate::json::reals")]
    pub error: Option<f64>,
}

impl Multiplier {
    /// `|μ|`.
    pub fn modulus(&self) -> f64 {
        self.re.hypot(self.im)
    }

    /// The multipliers of `orbit` without error bars, in the eigenvalue solver's order.
    pub fn of<const N: usize>(orbit: &PeriodicOrbit<N>) -> Vec<Multiplier> {
        orbit
            .multipliers
            .iter()
            .map(|z| Multiplier {
                re: z.re,
                im: z.im,
                error: None,
            })
            .collect()
    }
}

/// Every Floquet multiplier of `orbit` with its error, and the spectral radius with its
/// error exactly as [`spectral_radius_with_error`] gives it (the same tighter monodromy
/// `M_t` serves both, so this costs one tight shooting). Each multiplier `μ_i` of `M`
/// is matched to the nearest unmatched eigenvalue `ν` of `M_t` (in the solver's order),
/// and its error is `max(|ν − μ_i|, ‖M_t − M‖_F, rtol·‖M‖∞) + N·ε·‖M‖∞`: the observed
/// change, the matrix's change, the looser run's own accuracy and round-off, as for the
/// radius. For a defective or nearly defective `M` (a Jordan block) the eigenvalues move
/// like the square root of the matrix's change: the observed change then shows it, the
/// floor does not bound it.
pub fn multipliers_with_error<const N: usize, F: PeriodicField<N>>(
    f: &F,
    orbit: &PeriodicOrbit<N>,
    opts: &ShootingOptions,
    tighten: f64,
) -> Result<(SpectralRadius, Vec<Multiplier>), NumericsError> {
    let m = tight_monodromy(f, orbit, opts, tighten)?;
    let radius = radius_against(orbit, &m, opts)?;
    let mut tight = eigenvalues(&m)?;
    let (floor, round_off) = shared_error(orbit, &m, opts);
    let mut out = Vec::with_capacity(orbit.multipliers.len());
    for mu in &orbit.multipliers {
        let nearest = tight
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - mu).norm().total_cmp(&(b.1 - mu).norm()))
            .map(|(k, _)| k);
        let change = match nearest {
            Some(k) => (tight.swap_remove(k) - mu).norm(),
            None => f64::NAN,
        };
        out.push(Multiplier {
            re: mu.re,
            im: mu.im,
            error: Some(change.max(floor) + round_off),
        });
    }
    Ok((radius, out))
}
