//! One grid point: the hover design at that insect and weight scale, the exact
//! closed loop's periodic orbit by Newton shooting (continued from the neighbouring
//! frequency's orbit), its Floquet multipliers with an error bar, and what failed.
//!
//! The figures are the ones `fig-5.5/hover-orbit` and `sec-4.5/breaking-ratio` measure,
//! by the same code: `HoverScenario::new` (map fitted on 200 samples, `K_h` by LQR on
//! (5.21)), `find_periodic_orbit` with `flapping_shooting`, `spectral_radius_with_error`
//! (the monodromy again at tolerances / 100), `HoverLoop::peak_unclipped`,
//! `PeriodicOrbit::{mean, ripple, distance_from_one}`.

use super::grid::{Grid, LoopKind};
use crate::error::Error;
use crate::mfi::actuator::{ActuatedHeld, ActuatedHover, Thorax};
use crate::mfi::body::{FlappingBody, flapping_shooting};
use crate::mfi::control::HoverLoop;
use crate::mfi::scenario::{HoverScenario, faster_weights};
use crate::numerics::field::PeriodicField;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A failure of the continuation after the branch approached `|μ| = 1` is a fold. On
/// the orbit near hover the slowest multiplier is `|μ| ≈ e^{−σT}` (σ the averaged
/// design's slowest rate), so every multiplier tends to 1 as `T → 0` and `|μ|` itself
/// says little; the branch approaches the unit circle when its decay rate
/// `−ln(max|μ|)/T` falls below `FOLD_NEAR·σ`, a fraction of what averaging predicts
/// (negative once it has crossed: an unstable neighbour). Theorem 4.3.1's orbit is lost
/// where a multiplier reaches the unit circle; §4.5 (`sec-4.5/breaking-ratio`) left
/// open whether by a fold. 0.5 is a choice: on the blowfly's grid the ratio is 0.8–1.2
/// above 90 Hz, and 0.2–0.4 on the last stable orbits before the branch is lost.
pub const FOLD_NEAR: f64 = 0.5;

/// An orbit whose mean position is farther than this from hover (m) is not the hover
/// orbit: with the command saturated on every component the loop is the open-loop
/// insect, invariant under translation, and shooting from hover at low frequencies
/// finds such orbits 10⁸–10¹³ m away (a multiplier exactly 1). 1 m is 100 body
/// lengths; the farthest orbits continued from hover sit 0.1 m off.
pub const FAR: f64 = 1.0;

/// Newton iterations per point: continuation converges in 2–3, a start from hover in
/// at most 8 on the blowfly's grid. A point that needs more is recorded as having no
/// orbit (with the message), not searched for longer.
pub const MAX_NEWTON: usize = 12;

/// Trial steps per Newton iteration (the full step and three halvings): an iteration
/// that finds no decrease of the residual ends the search. The checks allow 20 (and
/// take a tiny step anyway), which costs tens of seconds at a point with no orbit.
pub const MAX_HALVINGS: usize = 4;

/// Accepted integrator steps per quarter wingbeat: one wingbeat at 30 Hz takes about
/// 1000 per quarter at the tolerances of `flapping_integrator`; a tumbling trial state
/// that needs ten times that is refused as `TooManySteps` rather than integrated for
/// seconds.
pub const MAX_STEPS: u32 = 10_000;

/// The shooting options of every point: `flapping_shooting` (the tolerances of the
/// checks, so an orbit found here is the checks' orbit) with the work limits above.
pub fn atlas_shooting() -> crate::numerics::periodic_orbit::ShootingOptions {
    let mut sh = flapping_shooting();
    sh.max_iterations = MAX_NEWTON;
    sh.max_halvings = MAX_HALVINGS;
    sh.integrator.max_steps = MAX_STEPS;
    sh
}

/// Tightening of the second monodromy behind the error bar of max|μ|, as the checks
/// (`fig-5.5/hover-orbit`, `fig-5.5/hover-order-in-T`) use.
pub const TIGHTEN: f64 = 100.0;

/// Why a point does not hold hover (the first that applies, in this order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// No design: the wing area cannot carry the weight, or the LQR has no solution.
    Design,
    /// Shooting found no orbit, and the neighbour (if any) was not near |μ| = 1.
    NoOrbit,
    /// Shooting found no orbit after the branch approached μ = +1 ([`FOLD_NEAR`]).
    Fold,
    /// Shooting converged to an orbit more than [`FAR`] from hover: not the hover orbit.
    Far,
    /// An orbit with a multiplier outside the unit circle beyond its error bar.
    Unstable,
    /// max|μ| within its error bar of 1 (or its error could not be estimated).
    Marginal,
    /// A stable orbit whose unclipped command leaves the unit box (‖v‖∞ > 1).
    Saturated,
}

impl Cause {
    /// Every cause, in the order above.
    pub const ALL: [Cause; 7] = [
        Cause::Design,
        Cause::NoOrbit,
        Cause::Fold,
        Cause::Far,
        Cause::Unstable,
        Cause::Marginal,
        Cause::Saturated,
    ];

    /// The JSON name.
    pub fn label(&self) -> &'static str {
        match self {
            Cause::Design => "design",
            Cause::NoOrbit => "no_orbit",
            Cause::Fold => "fold",
            Cause::Far => "far",
            Cause::Unstable => "unstable",
            Cause::Marginal => "marginal",
            Cause::Saturated => "saturated",
        }
    }
}

/// Where Newton started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// From hover (the origin; for the actuated loop the actuators on their steady state).
    Hover,
    /// From the neighbouring (next higher) frequency's orbit: continuation.
    Neighbour,
}

/// The hover design at a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Design {
    /// Closed-loop bandwidth max|λ| of the averaged linear loop (5.21), rad/s.
    #[serde(with = "crate::json::reals")]
    pub bandwidth: f64,
    /// Wingbeat 2πf over the bandwidth (§4.5's separation; the rule of thumb asks 3–5).
    #[serde(with = "crate::json::reals")]
    pub ratio: f64,
    /// Slowest decay rate of the averaged loop, 1/s.
    #[serde(with = "crate::json::reals")]
    pub slowest_rate: f64,
    /// The (balanced) wing area, m².
    #[serde(with = "crate::json::reals")]
    pub wing_area: f64,
    /// The weight scale of the design (`scenario::faster_weights`): the grid's, or the
    /// one solved for a `bandwidth` axis's target.
    #[serde(with = "crate::json::reals")]
    pub weight_scale: f64,
}

/// One point's record: one JSON line of the atlas.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointRecord {
    /// The grid's hash ([`Grid::hash`]).
    pub grid: String,
    /// The point's index in the grid (row-major, last axis fastest).
    pub index: usize,
    /// The axis values, by axis name.
    pub at: BTreeMap<String, f64>,
    /// `None` when no design exists (cause `design`).
    pub design: Option<Design>,
    /// Newton shooting converged to a periodic orbit.
    pub orbit: bool,
    /// Where Newton started (`None` when it did not run).
    pub start: Option<Start>,
    /// Newton iterations taken.
    pub newton_iterations: Option<usize>,
    /// Largest Floquet multiplier modulus, and its error
    /// (`spectral_radius_with_error`: monodromy at tolerances and at tolerances / 100).
    #[serde(with = "crate::json::reals")]
    pub max_mu: Option<f64>,
    /// The error of `max_mu`.
    #[serde(with = "crate::json::reals")]
    pub max_mu_error: Option<f64>,
    /// `min_i |μ_i − 1|`: how close a multiplier is to +1 (a fold has one there).
    #[serde(with = "crate::json::reals")]
    pub distance_from_one: Option<f64>,
    /// `−ln(max|μ|)/T`, 1/s: the orbit's slowest decay rate (negative: unstable), to
    /// compare with the averaged design's `slowest_rate`.
    #[serde(with = "crate::json::reals")]
    pub decay_rate: Option<f64>,
    /// The multiplier of largest modulus, `[re, im]`: how stability is lost (real
    /// positive: through +1, a fold or a branch point; real negative: through −1, period
    /// doubling; complex: a pair, a torus).
    #[serde(with = "crate::json::reals")]
    pub dominant_multiplier: Option<[f64; 2]>,
    /// Largest unclipped ‖v‖∞ = ‖K x̃‖∞ on the orbit's samples (> 1: saturated).
    #[serde(with = "crate::json::reals")]
    pub peak_unclipped_v: Option<f64>,
    /// The orbit's mean position's distance from hover |p̄|, m.
    #[serde(with = "crate::json::reals")]
    pub offset: Option<f64>,
    /// The orbit's mean pitch θ̄, deg (positive nose-down, ZYX Euler).
    #[serde(with = "crate::json::reals")]
    pub pitch_offset_deg: Option<f64>,
    /// Peak-to-peak pitch over the period, deg.
    #[serde(with = "crate::json::reals")]
    pub pitch_ripple_deg: Option<f64>,
    /// `None`: the point holds hover (a stable orbit, ‖v‖∞ ≤ 1).
    pub cause: Option<Cause>,
    /// The error behind a failure, as the library reports it.
    pub message: Option<String>,
    /// The orbit's state at the section t = 0 (SI units, radians): the next point's
    /// Newton guess, and a resumed run's (so a resumed line equals an uninterrupted one).
    #[serde(with = "crate::json::reals")]
    pub x0: Option<Vec<f64>>,
}

impl PointRecord {
    /// The orbit is stable beyond its error bar.
    pub fn stable(&self) -> bool {
        self.orbit && !matches!(self.cause, Some(c) if c <= Cause::Marginal)
    }

    /// The point holds hover: a stable orbit, not saturated.
    pub fn holds(&self) -> bool {
        self.cause.is_none()
    }

    /// The wingbeat/bandwidth ratio, if there is a design.
    pub fn ratio(&self) -> Option<f64> {
        self.design.as_ref().map(|d| d.ratio)
    }
}

/// What the orbit search gave, before the cause is decided.
struct OrbitFigures {
    start: Start,
    iterations: usize,
    max_mu: f64,
    max_mu_error: Option<f64>,
    stable: Option<bool>,
    distance_from_one: f64,
    decay_rate: f64,
    dominant: Option<[f64; 2]>,
    peak: f64,
    offset: f64,
    pitch_offset_deg: f64,
    pitch_ripple_deg: f64,
    message: Option<String>,
    x0: Vec<f64>,
}

/// Measures point `index` of `grid` (hash `hash`); `neighbour` is the record of the
/// point before it on its line (the next higher frequency), whose orbit is the guess.
/// Never an error: whatever fails is the point's `cause` and `message`.
pub fn measure(
    grid: &Grid,
    hash: &str,
    index: usize,
    neighbour: Option<&PointRecord>,
) -> PointRecord {
    let coords = grid.coords(index);
    let mut rec = PointRecord {
        grid: hash.to_string(),
        index,
        at: grid
            .axes
            .iter()
            .zip(&coords)
            .map(|(a, v)| (a.name.clone(), *v))
            .collect(),
        design: None,
        orbit: false,
        start: None,
        newton_iterations: None,
        max_mu: None,
        max_mu_error: None,
        distance_from_one: None,
        decay_rate: None,
        dominant_multiplier: None,
        peak_unclipped_v: None,
        offset: None,
        pitch_offset_deg: None,
        pitch_ripple_deg: None,
        cause: None,
        message: None,
        x0: None,
    };
    let scenario = grid.morphology_at(&coords).and_then(|m| {
        let s = HoverScenario::new(m, faster_weights(grid.weights(&coords)))?;
        match grid.target_bandwidth(&coords) {
            Some(target) => s.with_bandwidth(target),
            None => Ok((s, grid.weights(&coords))),
        }
    });
    let (s, weight_scale) = match scenario {
        Ok(s) => s,
        Err(e) => {
            rec.cause = Some(Cause::Design);
            rec.message = Some(e.to_string());
            return rec;
        }
    };
    rec.design = Some(Design {
        bandwidth: s.design.bandwidth(),
        ratio: s.wingbeat_over_bandwidth(),
        slowest_rate: s.design.slowest_rate(),
        wing_area: s.morphology.wing_area,
        weight_scale,
    });
    // Continue from the neighbour's orbit if it is the hover branch's (not a far one).
    let guess = neighbour
        .filter(|n| n.orbit && n.cause != Some(Cause::Far))
        .and_then(|n| n.x0.as_deref());
    let lp = s.hover_loop();
    let actuated = ActuatedHover {
        hover: lp,
        thorax: Thorax::blowfly(),
    };
    let found = match grid.loop_kind {
        LoopKind::Continuous => orbit_figures(&lp, &lp, SVector::<f64, 12>::zeros(), guess),
        LoopKind::Actuated => {
            let hover = actuated.on_steady_state(0.0, &SVector::zeros());
            orbit_figures(&actuated, &lp, hover, guess)
        }
        LoopKind::Held => held_figures(
            |x: &SVector<f64, 12>| FlappingBody {
                morphology: lp.morphology,
                v: lp.command(x),
            },
            &lp,
            SVector::<f64, 12>::zeros(),
            guess,
        ),
        LoopKind::ActuatedHeld => held_figures(
            |x: &SVector<f64, 20>| ActuatedHeld {
                morphology: lp.morphology,
                thorax: actuated.thorax,
                v: lp.command(&body_of(x)),
            },
            &lp,
            actuated.on_steady_state(0.0, &SVector::zeros()),
            guess,
        ),
    };
    let f = match found {
        Ok(f) => f,
        Err(e) => {
            rec.cause = Some(if guess.is_some() && neighbour.is_some_and(near_fold) {
                Cause::Fold
            } else {
                Cause::NoOrbit
            });
            rec.start = Some(if guess.is_some() {
                Start::Neighbour
            } else {
                Start::Hover
            });
            rec.message = Some(e.to_string());
            return rec;
        }
    };
    rec.orbit = true;
    rec.start = Some(f.start);
    rec.newton_iterations = Some(f.iterations);
    rec.max_mu = Some(f.max_mu);
    rec.max_mu_error = f.max_mu_error;
    rec.distance_from_one = Some(f.distance_from_one);
    rec.decay_rate = Some(f.decay_rate);
    rec.dominant_multiplier = f.dominant;
    rec.peak_unclipped_v = Some(f.peak);
    rec.offset = Some(f.offset);
    rec.pitch_offset_deg = Some(f.pitch_offset_deg);
    rec.pitch_ripple_deg = Some(f.pitch_ripple_deg);
    rec.message = f.message;
    rec.x0 = Some(f.x0);
    rec.cause = match f.stable {
        _ if f.offset > FAR => Some(Cause::Far),
        Some(false) => Some(Cause::Unstable),
        None => Some(Cause::Marginal),
        Some(true) if f.peak > 1.0 => Some(Cause::Saturated),
        Some(true) => None,
    };
    rec
}

/// The neighbour's orbit was approaching the unit circle: its decay rate below
/// `FOLD_NEAR` times its design's slowest averaged rate (see [`FOLD_NEAR`]).
fn near_fold(n: &PointRecord) -> bool {
    match (&n.design, n.decay_rate) {
        (Some(d), Some(rate)) => rate < FOLD_NEAR * d.slowest_rate,
        _ => false,
    }
}

/// The periodic orbit of `f` (a loop whose first 12 states are the body's, flown by
/// `lp`'s feedback): Newton from `guess` (the neighbour's orbit) if it is given and of
/// the right size, else from `hover`.
fn orbit_figures<const N: usize, F: PeriodicField<N>>(
    f: &F,
    lp: &HoverLoop,
    hover: SVector<f64, N>,
    guess: Option<&[f64]>,
) -> Result<OrbitFigures, Error> {
    let sh = atlas_shooting();
    // Continuation only: if Newton fails from the neighbour's orbit the branch is lost
    // there (a fold, or no orbit), and the next point starts again from hover.
    let (orbit, start) = match neighbour_guess::<N>(guess) {
        Some(g) => (find_periodic_orbit(f, &g, &sh)?, Start::Neighbour),
        None => (find_periodic_orbit(f, &hover, &sh)?, Start::Hover),
    };
    let samples: Vec<SVector<f64, 12>> = orbit.samples.iter().map(body_of).collect();
    let radius = spectral_radius_with_error(f, &orbit, &sh, TIGHTEN)
        .map(|r| (r.value, r.error))
        .map_err(Error::from);
    let peak = lp.peak_unclipped(&samples);
    figures_of(&orbit, start, radius, peak)
}

/// The neighbour's orbit as a guess, if it is of this loop's size and finite.
fn neighbour_guess<const N: usize>(guess: Option<&[f64]>) -> Option<SVector<f64, N>> {
    guess
        .filter(|g| g.len() == N && g.iter().all(|v| v.is_finite()))
        .map(SVector::<f64, N>::from_column_slice)
}

/// The body's 12 states of a loop's state (the actuated loops append the actuators').
fn body_of<const N: usize>(x: &SVector<f64, N>) -> SVector<f64, 12> {
    SVector::<f64, 12>::from_fn(|i, _| x[i])
}

/// Relative central-difference steps of the held loop's multipliers: a step study
/// (truncation grows with the step, the map's integration error with its inverse), as
/// `lemma-4.4.1/thorax-held-v` does; the first step's value, the spread as its error.
pub const HELD_STEPS: [f64; 3] = [1e-5, 1e-6, 1e-4];

/// Relative residual at which the held loop's Newton stops (`thorax-held-v`'s).
pub const HELD_TOL: f64 = 1e-7;

/// The held-v loop (the other reading of (5.23), `HoverLoop::held_wingbeat`): `v`
/// computed from the state at each wingbeat's start and held over it. Its orbit is a
/// fixed point of the wingbeat map `x ↦ φ_T(x; v = −K x)`, found by Newton on the map
/// (central-difference Jacobians) from the neighbour's orbit or from `hover`; its
/// multipliers are the eigenvalues of that map's Jacobian, differenced on the map
/// integrated at rtol 1e-12 over the steps [`HELD_STEPS`]. `field(x)` is the wingbeat's
/// field with the command held at `x`'s. The command is constant over the wingbeat, so
/// the peak unclipped `‖K x̃‖∞` is exact at the section, not a sampled maximum.
fn held_figures<const N: usize, F: PeriodicField<N>>(
    field: impl Fn(&SVector<f64, N>) -> F,
    lp: &HoverLoop,
    hover: SVector<f64, N>,
    guess: Option<&[f64]>,
) -> Result<OrbitFigures, Error> {
    use crate::numerics::differences::central_jacobian_rel;
    use crate::numerics::integrate::{IntegratorOptions, Schedule, flow, sample};
    use crate::numerics::linalg::eigenvalues;
    use crate::numerics::newton::fixed_point_counted;
    let sh = atlas_shooting();
    let period = lp.morphology.period();
    let map = |x: &SVector<f64, N>, o: &IntegratorOptions| -> Result<SVector<f64, N>, Error> {
        let f = field(x);
        Ok(flow(&f, &Schedule::of(&f)?, 0.0, x, period, o)?)
    };
    let (start, from) = match neighbour_guess::<N>(guess) {
        Some(g) => (Start::Neighbour, g),
        None => (Start::Hover, hover),
    };
    let (x0, _, residual, iterations) =
        fixed_point_counted(|x| map(x, &sh.integrator), &from, HELD_TOL)?;
    let tight = IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..sh.integrator
    };
    let mut radii = Vec::with_capacity(HELD_STEPS.len());
    let mut first = None;
    for h in HELD_STEPS {
        let j = central_jacobian_rel(|x| map(x, &tight), &x0, h)?;
        let mu = eigenvalues(&j)?;
        radii.push(mu.iter().map(|z| z.norm()).fold(0.0, f64::max));
        first.get_or_insert((j, mu));
    }
    let (monodromy, multipliers) =
        first.ok_or(Error::Numerics(crate::error::NumericsError::TooFewPoints {
            what: "steps of the held loop's multipliers",
            need: 1,
            got: 0,
        }))?;
    let error = radii
        .iter()
        .map(|r| (r - radii[0]).abs())
        .fold(0.0, f64::max);
    let f = field(&x0);
    let times: Vec<f64> = (0..=sh.samples_per_period)
        .map(|k| k as f64 / sh.samples_per_period as f64 * period)
        .collect();
    let samples = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &sh.integrator)?;
    let orbit = crate::numerics::periodic_orbit::PeriodicOrbit {
        x0,
        t0: 0.0,
        period,
        monodromy,
        multipliers,
        iterations,
        residual,
        times,
        samples,
    };
    let peak = lp.unclipped_command(&body_of(&x0)).amax();
    figures_of(&orbit, start, Ok((radii[0], error)), peak)
}

/// The figures of an orbit found from `start`, its `max|μ|` with error (or why none),
/// and the peak unclipped command on it.
fn figures_of<const N: usize>(
    orbit: &crate::numerics::periodic_orbit::PeriodicOrbit<N>,
    start: Start,
    radius: Result<(f64, f64), Error>,
    peak: f64,
) -> Result<OrbitFigures, Error> {
    use crate::numerics::periodic_orbit::SpectralRadius;
    let mean = body_of(&orbit.mean());
    let (max_mu_error, stable, message) = match radius {
        Ok((value, error)) => (
            Some(error),
            SpectralRadius {
                value,
                error,
                tight: value,
            }
            .stable(),
            None,
        ),
        Err(e) => (
            None,
            None,
            Some(format!(
                "the error bar of max|μ| could not be estimated: {e}"
            )),
        ),
    };
    Ok(OrbitFigures {
        start,
        iterations: orbit.iterations,
        max_mu: orbit.spectral_radius(),
        max_mu_error,
        stable,
        distance_from_one: orbit.distance_from_one(),
        decay_rate: orbit.decay_rate(),
        dominant: orbit
            .multipliers
            .iter()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .map(|z| [z.re, z.im]),
        peak,
        offset: Vector3::new(mean[0], mean[1], mean[2]).norm(),
        pitch_offset_deg: mean[7].to_degrees(),
        pitch_ripple_deg: orbit.ripple(7)?.to_degrees(),
        message,
        x0: orbit.x0.iter().copied().collect(),
    })
}
