//! Limit cycles of autonomous systems `x' = f(x)` by Newton shooting with the period as
//! an unknown.
//!
//! An autonomous periodic orbit has no given period and no preferred phase: any point
//! of it is a fixed point of the flow over one period, `φ_T(x0) = x0`. The unknowns are
//! `(x0, T) ∈ R^{N+1}` and the `N` periodicity equations are closed by one phase
//! condition `nᵀx0 = c` (a hyperplane the orbit crosses, [`PhaseCondition`]). Newton's
//! step solves the bordered system
//!
//! ```text
//! [ M − I   f(φ_T(x0)) ] [δx]     [φ_T(x0) − x0]
//! [ nᵀ      0          ] [δT] = − [nᵀx0 − c    ]
//! ```
//!
//! with the monodromy `M = ∂φ_T/∂x0` from the variational equations
//! ([`super::integrate::flow_with_sensitivity`]). At the orbit, `f(x0)` is an
//! eigenvector of `M` with eigenvalue 1 (a shift along the orbit is again the orbit):
//! the *trivial* multiplier. The other `N − 1` decide orbital stability: the orbit is
//! orbitally asymptotically stable when all of them lie strictly inside the unit circle
//! (the Andronov–Witt theorem; e.g. Hale, *Ordinary Differential Equations*, §VI.2;
//! Strogatz, *Nonlinear Dynamics and Chaos*, §8.7). The bordered matrix is regular
//! exactly when the trivial multiplier is simple and `nᵀf(x0) ≠ 0` (the section is
//! transversal).
//!
//! The trivial multiplier is computed, not imposed: its distance from 1 is an
//! a-posteriori figure of the monodromy's accuracy, and it enters the nontrivial
//! multipliers' error bars ([`limit_cycle_with_error`]).

use super::field::VectorField;
use super::integrate::{Schedule, flow_with_sensitivity, grid, sample};
use super::linalg::eigenvalues;
use super::periodic_orbit::{Multiplier, ShootingOptions};
use crate::error::NumericsError;
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// The phase condition that fixes which point of the orbit is `x0`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhaseCondition {
    /// `⟨f(x_g), x0 − x_g⟩ = 0` with `x_g` the guess: the hyperplane through the guess
    /// orthogonal to the flow there (the standard orthogonality condition with the guess
    /// as the reference; with a fixed reference every Newton iterate solves the same
    /// system). Needs `f(x_g) ≠ 0`.
    #[default]
    Orthogonal,
    /// A Poincaré section `x0[component] = value` (the state's units).
    Section {
        /// Index of the state component, `< N`.
        component: usize,
        /// Its value on the section.
        value: f64,
    },
}

/// A periodic orbit of an autonomous field.
#[derive(Debug, Clone)]
pub struct LimitCycle<const N: usize> {
    /// The orbit's state on the phase condition's hyperplane.
    pub x0: SVector<f64, N>,
    /// The period `T` (the field's time units, s for the crate's models).
    pub period: f64,
    /// `∂φ_T/∂x0` at `x0`.
    pub monodromy: SMatrix<f64, N, N>,
    /// Eigenvalues of the monodromy, by decreasing modulus (the trivial one included).
    pub multipliers: Vec<Complex<f64>>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final `max(‖φ_T(x0) − x0‖∞, |nᵀx0 − c|)`.
    pub residual: f64,
    /// The orbit sampled at `times` over one period, `0..=T` (both ends included).
    pub times: Vec<f64>,
    /// The states at `times`.
    pub samples: Vec<SVector<f64, N>>,
    /// The hyperplane `nᵀx = c` used (unit `n`), so a second shooting can reuse it.
    normal: SVector<f64, N>,
    offset: f64,
}

impl<const N: usize> LimitCycle<N> {
    /// The index in [`LimitCycle::multipliers`] of the trivial multiplier: the one
    /// nearest 1.
    pub fn trivial_index(&self) -> usize {
        nearest_one(&self.multipliers)
    }

    /// `|μ_trivial − 1|`: 0 for the exact monodromy, so a figure of its accuracy.
    pub fn trivial_distance(&self) -> f64 {
        (self.multipliers[self.trivial_index()] - Complex::new(1.0, 0.0)).norm()
    }

    /// `max |μ|` over the nontrivial multipliers.
    pub fn nontrivial_radius(&self) -> f64 {
        let k = self.trivial_index();
        self.multipliers
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, z)| z.norm())
            .fold(0.0, f64::max)
    }

    /// `sup_t |x_i(t)|` over the samples, per component (the state's units).
    pub fn max_abs(&self) -> Vec<f64> {
        (0..N)
            .map(|i| self.samples.iter().map(|x| x[i].abs()).fold(0.0, f64::max))
            .collect()
    }
}

fn nearest_one(mu: &[Complex<f64>]) -> usize {
    mu.iter()
        .enumerate()
        .min_by(|a, b| {
            (a.1 - Complex::new(1.0, 0.0))
                .norm()
                .total_cmp(&(b.1 - Complex::new(1.0, 0.0)).norm())
        })
        .map_or(0, |(k, _)| k)
}

/// Finds the limit cycle of the autonomous field `f` near the state `guess` and the
/// period `period_guess` (> 0, the field's time units) by bordered Newton shooting
/// (module doc). `f` is integrated from `t = 0` and must not depend on `t` (spot-checked:
/// a field that reads `t` is refused with `InvalidArgument` naming `f` and the time).
///
/// `opts`: `tol` (converged when the residual is `≤ tol·(1 + ‖x0‖∞)`),
/// `max_iterations`, `max_halvings` (damped steps as in
/// [`super::periodic_orbit::find_periodic_orbit`]; a trial with `T ≤ 0` is rejected),
/// `integrator`, `samples_per_period`; `phase` is not used (the phase condition is
/// `phase`).
///
/// Errors: `N < 2` (a scalar autonomous system has no nonconstant periodic orbit), a
/// non-finite guess, `period_guess` not finite and > 0, invalid options, a section
/// component `≥ N` or a non-finite value, `f(guess) = 0` with [`PhaseCondition::Orthogonal`]
/// (an equilibrium: no flow direction), a singular bordered matrix (`Singular`: the
/// section is tangent to the flow, or the trivial multiplier is not simple), no
/// convergence (`NewtonDidNotConverge`), convergence to an equilibrium (`InvalidArgument`
/// naming `guess`: the sampled orbit's extent `max‖x(t) − x0‖∞` is at most
/// `1000·tol·(1 + ‖x0‖∞)`), and the integrator's errors.
pub fn find_limit_cycle<const N: usize, F: VectorField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    period_guess: f64,
    phase: PhaseCondition,
    opts: &ShootingOptions,
) -> Result<LimitCycle<N>, NumericsError> {
    if N < 2 {
        return Err(NumericsError::InvalidArgument {
            name: "N (the state dimension)",
            value: N as f64,
            reason: "must be at least 2: a scalar autonomous system has no nonconstant periodic orbit",
        });
    }
    opts.validate()?;
    crate::error::positive_arg("period_guess", period_guess)?;
    if !guess.iter().all(|v| v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "guess",
            value: f64::NAN,
            reason: "must be finite",
        });
    }
    check_autonomous(f, guess, period_guess)?;
    let (normal, offset) = match phase {
        PhaseCondition::Orthogonal => {
            let v = f.eval(0.0, guess);
            let norm = v.norm();
            let is_flow = norm.is_finite() && norm > 0.0;
            if !is_flow {
                return Err(NumericsError::InvalidArgument {
                    name: "guess",
                    value: norm,
                    reason: "f(guess) must be finite and nonzero for the orthogonal phase condition (the guess is an equilibrium)",
                });
            }
            let n = v / norm;
            (n, n.dot(guess))
        }
        PhaseCondition::Section { component, value } => {
            if component >= N || !value.is_finite() {
                return Err(NumericsError::InvalidArgument {
                    name: "PhaseCondition::Section",
                    value: component as f64,
                    reason: "the component must be < N and the value finite",
                });
            }
            let mut n = SVector::<f64, N>::zeros();
            n[component] = 1.0;
            (n, value)
        }
    };
    shoot(f, guess, period_guess, normal, offset, opts)
}

/// A cheap spot-check that `f` does not depend on `t` (shooting integrates from
/// `t = 0` and a phase shift of a solution must be a solution): `f(t, x) = f(0, x)` to a
/// relative 1e-9 at three times spread over the guessed period and beyond, at the guess
/// and two nearby states. A field that reads `t` is refused, naming the time.
fn check_autonomous<const N: usize, F: VectorField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    period_guess: f64,
) -> Result<(), NumericsError> {
    let scale = 0.01 * (1.0 + guess.amax());
    for (k, frac) in [0.381_966, 1.618_034, 7.236_068].into_iter().enumerate() {
        let t = frac * period_guess;
        let mut x = *guess;
        if k > 0 {
            for (j, c) in x.iter_mut().enumerate() {
                *c += scale * if (j + k) % 2 == 0 { 1.0 } else { -0.5 };
            }
        }
        let (a, b) = (f.eval(0.0, &x), f.eval(t, &x));
        let diff = (a - b).amax();
        // Negated on purpose: a NaN difference is a mismatch.
        let same = diff <= 1e-9 * (1.0 + a.amax());
        if !same && a.iter().chain(b.iter()).all(|v| v.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name: "f (must not depend on t: f(t, x) ≠ f(0, x) at this t)",
                value: t,
                reason: "a limit cycle is sought for an autonomous field; a periodically forced one has periodic orbits of the forcing's period (averaging::run_study)",
            });
        }
    }
    Ok(())
}

fn shoot<const N: usize, F: VectorField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    period_guess: f64,
    normal: SVector<f64, N>,
    offset: f64,
    opts: &ShootingOptions,
) -> Result<LimitCycle<N>, NumericsError> {
    let schedule = Schedule::none();
    let o = &opts.integrator;
    let eval = |x: &SVector<f64, N>, t: f64| -> Result<_, NumericsError> {
        let (px, m) = flow_with_sensitivity(f, &schedule, 0.0, x, t, o)?;
        let r = px - x;
        let s = normal.dot(x) - offset;
        Ok((px, m, r, s, r.amax().max(s.abs())))
    };
    let mut x = *guess;
    let mut t = period_guess;
    let (mut px, mut m, mut r, mut s, mut res) = eval(&x, t)?;
    let mut it = 0;
    while res > opts.tol * (1.0 + x.amax()) {
        if it >= opts.max_iterations {
            return Err(NumericsError::NewtonDidNotConverge {
                iterations: it,
                residual: res,
            });
        }
        it += 1;
        let fp = f.eval(t, &px);
        let mut a = DMatrix::<f64>::zeros(N + 1, N + 1);
        let mut b = DVector::<f64>::zeros(N + 1);
        for i in 0..N {
            for j in 0..N {
                a[(i, j)] = m[(i, j)] - if i == j { 1.0 } else { 0.0 };
            }
            a[(i, N)] = fp[i];
            a[(N, i)] = normal[i];
            b[i] = -r[i];
        }
        b[N] = -s;
        let singular = NumericsError::Singular {
            context: "limit-cycle shooting (the bordered matrix [M − I, f; nᵀ, 0] is singular: the section is tangent to the flow, or the trivial multiplier 1 is not simple)",
            rank: N,
            need: N + 1,
        };
        if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
            return Err(singular);
        }
        let delta = a.lu().solve(&b).ok_or(singular.clone())?;
        if !delta.iter().all(|v| v.is_finite()) {
            return Err(singular);
        }
        let dx = SVector::<f64, N>::from_iterator(delta.iter().take(N).copied());
        let dt = delta[N];
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..opts.max_halvings {
            let xt = x + dx * lambda;
            let tt = t + dt * lambda;
            let trial = if tt > 0.0 && tt.is_finite() {
                eval(&xt, tt).ok()
            } else {
                None
            };
            if let Some(trial) = trial
                && (trial.4 < res || lambda < 1e-5)
            {
                x = xt;
                t = tt;
                (px, m, r, s, res) = trial;
                accepted = true;
                break;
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
    let times = grid(0.0, t, opts.samples_per_period.max(8))?;
    let samples = sample(f, &schedule, 0.0, &x, &times, o)?;
    // An equilibrium on the hyperplane solves the same equations for every T: refused,
    // when the sampled orbit stays within 1000 shooting tolerances of x0.
    let extent = samples.iter().map(|y| (y - x).amax()).fold(0.0, f64::max);
    let is_cycle = extent > 1e3 * opts.tol * (1.0 + x.amax());
    if !is_cycle {
        return Err(NumericsError::InvalidArgument {
            name: "guess",
            value: extent,
            reason: "the shooting converged to an equilibrium (the orbit's extent max‖x(t) − x0‖∞ is within 1000 tolerances): start nearer the cycle",
        });
    }
    Ok(LimitCycle {
        x0: x,
        period: t,
        monodromy: m,
        multipliers: eigenvalues(&m)?,
        iterations: it,
        residual: res,
        times,
        samples,
        normal,
        offset,
    })
}

/// A limit cycle with error bars on its period and multipliers. As JSON (`Serialize`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LimitCycleReport {
    /// The period `T` (the field's time units).
    #[serde(with = "crate::json::reals")]
    pub period: f64,
    /// `|T_t − T|`, `T_t` the period shot again at the tighter tolerances.
    #[serde(with = "crate::json::reals")]
    pub period_error: f64,
    /// The orbit's state on the phase condition's hyperplane.
    #[serde(with = "crate::json::reals")]
    pub x0: Vec<f64>,
    /// `sup_t |x_i(t)|` per component over one period (the state's units).
    #[serde(with = "crate::json::reals")]
    pub max_abs: Vec<f64>,
    /// Every multiplier, by decreasing modulus, with its error (the trivial one's error
    /// is its observed change between the two tolerances plus round-off).
    pub multipliers: Vec<Multiplier>,
    /// Index in `multipliers` of the trivial multiplier (the one nearest 1).
    pub trivial_index: usize,
    /// `|μ_trivial − 1|`: the monodromy's accuracy (0 exactly).
    #[serde(with = "crate::json::reals")]
    pub trivial_distance: f64,
    /// `max |μ|` over the nontrivial multipliers.
    #[serde(with = "crate::json::reals")]
    pub spectral_radius: f64,
    /// Its error (see [`limit_cycle_with_error`]).
    #[serde(with = "crate::json::reals")]
    pub spectral_radius_error: f64,
    /// `min |μ − 1|` over the nontrivial multipliers: how well the trivial one is
    /// told apart (it should be far above `trivial_distance`).
    #[serde(with = "crate::json::reals")]
    pub nontrivial_gap: f64,
    /// Newton iterations of the first shooting.
    pub iterations: usize,
    /// Final residual of the first shooting.
    #[serde(with = "crate::json::reals")]
    pub residual: f64,
}

impl LimitCycleReport {
    /// The nontrivial multipliers (all but `trivial_index`), in order.
    pub fn nontrivial(&self) -> Vec<Multiplier> {
        self.multipliers
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != self.trivial_index)
            .map(|(_, m)| *m)
            .collect()
    }
}

/// The limit cycle (as [`find_limit_cycle`]) with error bars: it is shot again from the
/// converged `(x0, T)` on the same hyperplane with the shooting and integrator tolerances
/// divided by `tighten` (≥ 2), as [`super::periodic_orbit::spectral_radius_with_error`]
/// does. Each multiplier `μ_i` of `M` is matched to the nearest unmatched eigenvalue `ν`
/// of the tighter monodromy `M_t`, and its error is
/// `max(|ν − μ_i|, ‖M_t − M‖_F, rtol·‖M‖∞, |μ_trivial − 1|) + N·ε·‖M‖∞`: the observed
/// change, the matrix's change, the looser run's own accuracy, the trivial
/// multiplier's distance from its exact value 1 (an a-posteriori figure of the same
/// monodromy's error), and the eigenvalue solver's round-off. The spectral radius's
/// error is the same with `|ρ(M_t) − ρ(M)|` over the nontrivial ones. An estimate, not an
/// enclosure (a `numerical` figure, DESIGN.md); for a non-normal `M` the eigenvector
/// conditioning multiplies the matrix's change, not included.
///
/// Errors: those of [`find_limit_cycle`] for the first shooting, `tighten` not finite
/// and ≥ 2, and the tighter shooting's failure (no fallback: an orbit that cannot be
/// shot tighter has no error bar).
pub fn limit_cycle_with_error<const N: usize, F: VectorField<N>>(
    f: &F,
    guess: &SVector<f64, N>,
    period_guess: f64,
    phase: PhaseCondition,
    opts: &ShootingOptions,
    tighten: f64,
) -> Result<(LimitCycle<N>, LimitCycleReport), NumericsError> {
    let is_valid = tighten.is_finite() && tighten >= 2.0;
    if !is_valid {
        return Err(NumericsError::InvalidArgument {
            name: "tighten",
            value: tighten,
            reason: "must be finite and ≥ 2",
        });
    }
    let c = find_limit_cycle(f, guess, period_guess, phase, opts)?;
    let tight_opts = ShootingOptions {
        samples_per_period: 8,
        ..opts.tighter(tighten)
    };
    let t = shoot(f, &c.x0, c.period, c.normal, c.offset, &tight_opts)?;
    let k = c.trivial_index();
    let trivial_distance = c.trivial_distance();
    let norm = (0..N)
        .map(|i| (0..N).map(|j| c.monodromy[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let floor = (t.monodromy - c.monodromy)
        .norm()
        .max(opts.integrator.rtol * norm)
        .max(trivial_distance);
    let round_off = N as f64 * f64::EPSILON * norm;
    let mut tight = t.multipliers.clone();
    let mut multipliers = Vec::with_capacity(N);
    for (i, mu) in c.multipliers.iter().enumerate() {
        let nearest = tight
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 - mu).norm().total_cmp(&(b.1 - mu).norm()))
            .map(|(j, _)| j);
        let change = match nearest {
            Some(j) => (tight.swap_remove(j) - mu).norm(),
            None => f64::NAN,
        };
        let error = if i == k {
            change + round_off
        } else {
            change.max(floor) + round_off
        };
        multipliers.push(Multiplier {
            re: mu.re,
            im: mu.im,
            error: Some(error),
        });
    }
    let rho = c.nontrivial_radius();
    let rho_t = t.nontrivial_radius();
    let spectral_radius_error = (rho_t - rho).abs().max(floor) + round_off;
    let nontrivial_gap = c
        .multipliers
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != k)
        .map(|(_, z)| (z - Complex::new(1.0, 0.0)).norm())
        .fold(f64::INFINITY, f64::min);
    let report = LimitCycleReport {
        period: c.period,
        period_error: (t.period - c.period).abs(),
        x0: c.x0.iter().copied().collect(),
        max_abs: c.max_abs(),
        multipliers,
        trivial_index: k,
        trivial_distance,
        spectral_radius: rho,
        spectral_radius_error,
        nontrivial_gap,
        iterations: c.iterations,
        residual: c.residual,
    };
    Ok((c, report))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    struct Closure<G>(G);
    impl<G: Fn(&Vector2<f64>) -> Vector2<f64>> VectorField<2> for Closure<G> {
        fn eval(&self, _t: f64, x: &Vector2<f64>) -> Vector2<f64> {
            (self.0)(x)
        }
    }

    /// `r' = r(1 − r²)`, `θ' = 1` in Cartesian form: the unit circle, period 2π,
    /// nontrivial multiplier `e^{−2·2π}` (the radial linearisation `−2` over one period).
    #[test]
    fn hopf_normal_form_circle() {
        let f = Closure(|x: &Vector2<f64>| {
            let r2 = x.norm_squared();
            Vector2::new(x[0] * (1.0 - r2) - x[1], x[1] * (1.0 - r2) + x[0])
        });
        let (c, r) = limit_cycle_with_error(
            &f,
            &Vector2::new(1.3, 0.1),
            5.0,
            PhaseCondition::Section {
                component: 1,
                value: 0.0,
            },
            &ShootingOptions::default(),
            100.0,
        )
        .unwrap();
        assert!(
            (c.period - 2.0 * std::f64::consts::PI).abs() < 1e-8,
            "{}",
            c.period
        );
        assert!((c.x0[0] - 1.0).abs() < 1e-8 && c.x0[1].abs() < 1e-12);
        let expected = (-4.0 * std::f64::consts::PI).exp();
        assert!((r.spectral_radius - expected).abs() < 1e-7, "{r:?}");
        assert!(r.trivial_distance < 1e-7, "{r:?}");
        assert!(r.spectral_radius_error > 0.0 && r.spectral_radius_error < 1e-6);
    }

    /// The Hopf field forced by `0.1 sin t`: not autonomous, refused before shooting.
    #[test]
    fn a_forced_field_is_refused() {
        struct Forced;
        impl VectorField<2> for Forced {
            fn eval(&self, t: f64, x: &Vector2<f64>) -> Vector2<f64> {
                let r2 = x.norm_squared();
                Vector2::new(
                    x[0] * (1.0 - r2) - x[1] + 0.1 * t.sin(),
                    x[1] * (1.0 - r2) + x[0],
                )
            }
        }
        let e = find_limit_cycle(
            &Forced,
            &Vector2::new(1.3, 0.1),
            5.0,
            PhaseCondition::Orthogonal,
            &ShootingOptions::default(),
        );
        match e {
            Err(NumericsError::InvalidArgument { name, value, .. }) => {
                assert!(name.starts_with("f (must not depend on t"), "{name}");
                assert!(value > 0.0);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn an_equilibrium_guess_is_refused() {
        let f = Closure(|x: &Vector2<f64>| Vector2::new(-x[1], x[0]));
        let e = find_limit_cycle(
            &f,
            &Vector2::zeros(),
            6.0,
            PhaseCondition::Orthogonal,
            &ShootingOptions::default(),
        );
        assert!(matches!(
            e,
            Err(NumericsError::InvalidArgument { name: "guess", .. })
        ));
    }
}
