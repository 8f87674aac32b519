//! Chapter 4's models and the generic study: the catalogue's constructors and closed
//! forms, closures as models (`model::from_fn`), averaged fields and trajectories, the
//! study driver `run_study` with user closures, its verdicts, the two-timescale
//! steady state, Brockett's systems and certificates, Example 4.4.2's measurement.

use crate::*;
use flapping_flight::Error;
use flapping_flight::averaging::two_timescale::{spectral_abscissa, steady_state};
use flapping_flight::averaging::{Averaged, Trajectory};
use flapping_flight::error::NumericsError;
use flapping_flight::evidence::Evidence;
use flapping_flight::model::brockett::{
    ColumnBounds, CubicPair, FullyActuated, Integrator1, NonholonomicIntegrator, eval_joint,
};
use flapping_flight::model::catalogue::*;
use flapping_flight::model::closed_loop::ClosedLoop;
use flapping_flight::model::from_fn::{
    ControlFn, FeedbackFn, FnField, ParamFn, PeriodicFn, control_loop,
};
use flapping_flight::model::{Parametrization, PeriodicField, VectorField};
use flapping_flight::numerics::convergence::{PowerLawFit, Sweep};
use flapping_flight::numerics::filippov::{FilippovOptions, Side, SwitchedField, sample_switched};
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow};
use flapping_flight::numerics::periodic_orbit::{Multiplier, ShootingOptions, find_periodic_orbit};
use flapping_flight::theorems::brockett::{directions, distance_bounds, search};
use flapping_flight::theorems::generic::{
    AveragingStudy, BulletIds, EquilibriumCheck, FastSlow, GuessOrbit, GuessOutcome, OrbitFailure,
    OrbitOutcome, OrbitReport, Perturbed, SingularStudy, StudyPoint, StudyResult,
    TwoTimescaleStudy, check_control_study, check_singular_study, check_two_timescale_study,
    order_evidence, require_order, run_study, with_sweep_figures,
};
use nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector3};
use std::f64::consts::PI;

/// Cases in this module (asserted).
const CASES: u32 = 2320;

const LAWS: [Ex433Law; 3] = [
    Ex433Law::Stabilize,
    Ex433Law::Track,
    Ex433Law::TrackFeedforward,
];
const BRANCHES: [PreimageBranch; 3] = [
    PreimageBranch::Smallest,
    PreimageBranch::Middle,
    PreimageBranch::Largest,
];

/// Whether an orbit found by shooting is periodic: one more period from `x0` returns to
/// it, to the shooting tolerance (and the integration's own error).
fn periodic<const N: usize, F: PeriodicField<N>>(
    f: &F,
    o: &flapping_flight::numerics::periodic_orbit::PeriodicOrbit<N>,
    opts: &ShootingOptions,
) -> Result<(), Bad> {
    let s = Schedule::of(f).map_err(|e| Bad::Post(format!("schedule: {e}")))?;
    let x1 = flow(f, &s, o.t0, &o.x0, o.t0 + o.period, &opts.integrator)
        .map_err(|e| Bad::Post(format!("the orbit's own period fails: {e}")))?;
    let gap = (x1 - o.x0).amax();
    let tol =
        10.0 * opts.tol * (1.0 + o.x0.amax()) + 1e3 * opts.integrator.rtol * (1.0 + o.x0.amax());
    check(gap <= tol, || {
        format!("not periodic: |P(x0) − x0| = {gap:e} > {tol:e}")
    })
}

/// A user's right-hand side, as data (closures are built from it inside the case).
#[derive(Debug, Clone, Copy)]
enum Kind {
    /// `x' = −a x + A sin(2πt/T)`.
    Forced(f64, f64),
    /// `x' = c x²` (blows up in finite time for `c x0 > 0`).
    Blowup(f64),
    /// Returns NaN after phase `s` of each period.
    NanAfter(f64),
    /// `x' = −λ(x − sin 2πt/T)`: stiff for large λ.
    Stiff(f64),
    /// `x' = −x ± 1` switching at phase `d` (declared as a breakpoint or not).
    Switch(f64, bool),
    /// `x' = c`: no periodic orbit unless `c = 0`.
    Constant(f64),
}

fn kind() -> BoxedStrategy<Kind> {
    prop_oneof![
        (mostly(4, 0.1f64..5.0), mostly(4, -3.0f64..3.0)).prop_map(|(a, b)| Kind::Forced(a, b)),
        mostly(4, -2.0f64..2.0).prop_map(Kind::Blowup),
        mostly(4, 0.0f64..1.0).prop_map(Kind::NanAfter),
        mostly(4, decades(0.0, 6.0)).prop_map(Kind::Stiff),
        (mostly(4, 0.05f64..0.95), any::<bool>()).prop_map(|(d, b)| Kind::Switch(d, b)),
        mostly(4, -1.0f64..1.0).prop_map(Kind::Constant),
    ]
    .boxed()
}

fn rhs(
    k: Kind,
    period: f64,
) -> impl Fn(f64, &Vector1<f64>) -> Vector1<f64> + Send + Sync + 'static {
    move |t: f64, x: &Vector1<f64>| {
        let s = (t / period).rem_euclid(1.0);
        let w = 2.0 * PI * t / period;
        Vector1::new(match k {
            Kind::Forced(a, b) => -a * x[0] + b * w.sin(),
            Kind::Blowup(c) => c * x[0] * x[0],
            Kind::NanAfter(p) => {
                if s > p {
                    f64::NAN
                } else {
                    -x[0]
                }
            }
            Kind::Stiff(l) => -l * (x[0] - w.sin()),
            Kind::Switch(d, _) => -x[0] + if s < d { 1.0 } else { -1.0 },
            Kind::Constant(c) => c,
        })
    }
}

fn user_field(
    k: Kind,
    period: f64,
) -> Result<PeriodicFn<impl Fn(f64, &Vector1<f64>) -> Vector1<f64> + Send + Sync>, Error> {
    let f = PeriodicFn::new(period, rhs(k, period))?;
    Ok(match k {
        Kind::Switch(d, true) => f.with_breakpoints(&[d])?,
        _ => f,
    })
}

#[test]
fn fuzz_averaging() {
    let mut m = Module::new("averaging");

    // --- the catalogue ---------------------------------------------------------------------
    m.fuzz(
        "catalogue constructors and closed forms",
        300,
        (
            0u8..13,
            mostly(3, decades(-3.0, 2.0)),
            mostly(3, decades(-2.0, 2.0)),
            mostly(3, decades(-1.0, 2.0)),
            mostly(3, -5.0f64..5.0),
            mostly(3, -3.0f64..3.0),
        ),
        |(which, p, q, r, t, x)| {
            let moderate =
                |v: f64| v.is_finite() && (v == 0.0 || (1e-100..1e100).contains(&v.abs()));
            let in_domain = t.abs() < 1e6 && [p, q, r, t, x].into_iter().all(moderate);
            let plain = |v: &[f64]| -> Res {
                if in_domain {
                    accept_finite("closed forms", v.iter().copied())
                } else {
                    Ok(Out::Survived)
                }
            };
            let bad = |e: flapping_flight::ModelError| rejected(&e);
            match which {
                0 => match Ex41::new(x, p) {
                    Ok(f) => {
                        check(f.amplitude == x && f.period == p, || format!("{f:?}"))?;
                        if in_domain {
                            check(close(f.solution(0.0, x), x, 1e-12), || {
                                "solution(0, x0) ≠ x0".into()
                            })?;
                        }
                        plain(&[f.printed_solution(t, x), f.limit_cycle(t), f.solution(t, x)])
                    }
                    Err(e) => bad(e),
                },
                1 => match (Ex421::new(p), Ex421::homogeneous(p)) {
                    (Ok(a), Ok(b)) => accept_finite("Ex421", [a.period(), b.period()]),
                    (Err(e), _) | (_, Err(e)) => bad(e),
                },
                2 => match SineStroke::new(p) {
                    Ok(s) => plain(&[s.position(x, t), s.eval(&Vector1::new(x), t)[0]]),
                    Err(e) => bad(e),
                },
                3 => match SawtoothStroke::new(p) {
                    Ok(s) => plain(&[s.eval(&Vector1::new(x), t)[0]]),
                    Err(e) => bad(e),
                },
                4 => match (ex_4_3_1(p), ex_4_3_2(p)) {
                    (Ok(a), Ok(b)) => plain(&[
                        a.eval(t, &Vector1::new(x))[0],
                        b.eval(t, &Vector1::new(x))[0],
                        averaged_stroke_loop(x),
                    ]),
                    (Err(e), _) | (_, Err(e)) => bad(e),
                },
                5 => match Pwm::new(p, q / 100.0) {
                    Ok(w) => {
                        check(w.duty > 0.0 && w.duty < 1.0 && w.period == p, || {
                            format!("{w:?}")
                        })?;
                        plain(&[w.eval(&Vector2::new(x, t), t)[0]])
                    }
                    Err(e) => bad(e),
                },
                6 => match (ex_4_3_3(p), Ex433Tracking::new(p)) {
                    (Ok(a), Ok(b)) => {
                        let s = Vector2::new(x, -x);
                        let r = Ex433Tracking::reference(t);
                        plain(&[
                            a.eval(t, &s)[0],
                            a.eval(t, &s)[1],
                            b.eval(t, &s)[0],
                            r[0],
                            Ex433TrackingAveraged.eval(t, &s)[0],
                        ])
                    }
                    (Err(e), _) | (_, Err(e)) => bad(e),
                },
                7 => match Ex441::new(q, p) {
                    Ok(f) => {
                        check(
                            f.gain() >= 1.0 && f.phase_lag() > 0.0 && f.phase_lag() < PI / 2.0,
                            || format!("gain {}, lag {}", f.gain(), f.phase_lag()),
                        )?;
                        let s = Vector2::new(x, 0.5);
                        plain(&[
                            f.slow_manifold(x, t),
                            f.eval(t, &s)[1],
                            Ex441SmallEps(f).eval(t, &Vector1::new(x))[0],
                            Ex441SmallT(f).eval(t, &s)[0],
                        ])
                    }
                    Err(e) => bad(e),
                },
                8 => match Offset442::new(q, p) {
                    Ok(f) => {
                        check(f.gain() > 0.0 && f.gain() <= 1.0, || {
                            format!("gain {}", f.gain())
                        })?;
                        plain(&[f.steady_state(x, t), f.eval(t, &Vector2::new(x, x))[1]])
                    }
                    Err(e) => bad(e),
                },
                9 | 10 => {
                    let made = if which == 9 {
                        Ex442::at_resonance(p, q, r)
                    } else {
                        Ex442::from_q(r, q * 10.0, p)
                    };
                    match made {
                        Ok(f) => {
                            if !in_domain {
                                let _ =
                                    (f.q(), f.omega0(), f.magnitude(), f.input_gain(), f.tau_c());
                                return Ok(Out::Survived);
                            }
                            all_finite(
                                "Ex442",
                                [f.q(), f.omega0(), f.magnitude(), f.input_gain(), f.tau_c()],
                            )?;
                            // At resonance |T(jω₀)| = 1/(bω₀), so the input gain 1/(ω₀A) is b.
                            check(close(f.input_gain(), f.b, 1e-9), || {
                                format!("input gain {} ≠ b = {}", f.input_gain(), f.b)
                            })?;
                            check(close(f.tau_c(), 2.0 * f.m / f.b, 1e-12), || {
                                "τ_c ≠ 2m/b".into()
                            })?;
                            plain(&[f.input(x, t), f.eval(t, &Vector3::new(x, 0.1, -0.1))[2]])
                        }
                        Err(e) => bad(e),
                    }
                }
                11 => {
                    let f = Perturbed441 { eps: p, c: x };
                    plain(&[f.eval(t, &Vector2::new(x, 0.3))[1]])
                }
                _ => {
                    let lp = ClosedLoop::<_, _, _, 1, 1>::new(
                        StrokeRateSystem,
                        SineStroke { period: p },
                        AffineFeedback { gain: q },
                    );
                    plain(&[lp.eval(t, &Vector1::new(x))[0], lp.period()])
                }
            }
        },
    );
    m.fuzz(
        "catalogue fields: periodic orbits",
        100,
        (
            0u8..8,
            mostly(4, decades(-2.0, 0.0)),
            mostly(4, decades(-2.0, -0.5)),
        ),
        |(which, p, eps)| {
            let opts = ShootingOptions::default();
            macro_rules! shoot {
                ($f:expr, $g:expr) => {{
                    let f = match $f {
                        Ok(f) => f,
                        Err(e) => return rejected(&e),
                    };
                    match find_periodic_orbit(&f, &$g, &opts) {
                        Ok(o) => {
                            all_finite(
                                "orbit",
                                o.x0.iter()
                                    .chain(o.samples.iter().flat_map(|s| s.iter()))
                                    .copied(),
                            )?;
                            periodic(&f, &o, &opts)?;
                            Ok(Out::Accepted)
                        }
                        Err(e) => rejected(&e),
                    }
                }};
            }
            match which {
                0 => shoot!(Ex41::new(1.0, p), Vector1::new(0.0)),
                1 => shoot!(Ex421::new(p), Vector1::new(0.0)),
                2 => shoot!(ex_4_3_1(p), Vector1::new(0.0)),
                3 => shoot!(ex_4_3_2(p), Vector1::new(0.0)),
                4 => shoot!(ex_4_3_3(p), Vector2::new(0.01, 0.0)),
                5 => shoot!(Ex441::new(eps, p), Vector2::new(0.0, 0.0)),
                6 => shoot!(Offset442::new(eps, p), Vector2::new(0.0, 0.0)),
                _ => shoot!(Ex441::new(eps, p).map(Ex441SmallEps), Vector1::new(0.0)),
            }
        },
    );
    m.fuzz(
        "Pwm::{phi, preimages, inverse}",
        200,
        (
            mostly(4, 0.05f64..0.95),
            mostly(3, -3.0f64..3.0),
            mostly(3, -3.0f64..3.0),
        ),
        |(duty, v1, v2)| {
            let pwm = match Pwm::new(0.1, duty) {
                Ok(p) => p,
                Err(e) => return rejected(&e),
            };
            let big = Vector2::new(v1, v2);
            let pre = pwm.preimages(&big);
            let inv = pwm.inverse(&big);
            let fb = flapping_flight::model::Feedback::eval(
                &PwmInverseFeedback { pwm },
                &Vector2::new(-v1, -v2),
            );
            if !(v1.is_finite() && v2.is_finite() && v1.abs() < 1e100 && v2.abs() < 1e100) {
                return Ok(Out::Survived);
            }
            check((1..=3).contains(&pre.len()), || {
                format!("{} preimages of {big:?}", pre.len())
            })?;
            all_finite("preimages", pre.iter().flat_map(|p| [p[0], p[1]]))?;
            for p in &pre {
                let back = pwm.phi(p);
                let scale = 1.0 + v1.abs() + v2.abs() + p.amax().powi(3);
                check((back - big).amax() <= 1e-7 * scale, || {
                    format!("φ({p:?}) = {back:?}, not {big:?}")
                })?;
            }
            check(pre.iter().any(|p| (p - inv).amax() == 0.0), || {
                format!("inverse {inv:?} is not a preimage")
            })?;
            check(fb == inv, || "the feedback is not φ⁻¹(−x)".into())?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "Ex433Tracking::simulate_sampled",
        100,
        (
            prop_oneof![
                2 => prop::collection::vec(0.0f64..3.0, 0..20).prop_map(|mut v| { v.sort_by(f64::total_cmp); v }),
                1 => hostile_vec(0..4),
            ],
            mostly(4, decades(-2.0, -0.5)),
            mostly(4, -1.0f64..1.0),
        ),
        |(times, period, x0)| {
            let f = match Ex433Tracking::new(period) {
                Ok(f) => f,
                Err(e) => return rejected(&e),
            };
            let xs = match f.simulate_sampled(&Vector2::new(x0, -x0), &times) {
                Ok(xs) => xs,
                Err(e) => return rejected(&e),
            };
            check(xs.len() == times.len(), || format!("{} states for {} times", xs.len(), times.len()))?;
            check(
                x0.is_finite() && times.iter().all(|t| t.is_finite() && *t >= 0.0),
                || format!("accepted x0 = {x0:e}, times {times:?}"),
            )?;
            accept_finite("states", xs.iter().flat_map(|x| [x[0], x[1]]))
        },
    );

    // --- closures as models --------------------------------------------------------------
    m.fuzz(
        "from_fn: PeriodicFn, ParamFn, FnField, ControlFn, FeedbackFn",
        150,
        (
            hostile(),
            prop_oneof![hostile_vec(0..4), prop::collection::vec(0.0f64..1.0, 0..4)],
            hostile(),
            hostile(),
        ),
        |(period, phases, t, x)| {
            let f = PeriodicFn::new(period, |t: f64, x: &Vector1<f64>| {
                Vector1::new(t.sin() - x[0])
            });
            let g = ParamFn::new(period, |v: &Vector1<f64>, s: f64| Vector1::new(v[0] * s));
            let h = FnField::new(|t: f64, x: &Vector1<f64>| Vector1::new(t + x[0]));
            let c = ControlFn(|x: &Vector1<f64>, u: &Vector1<f64>| x + u);
            let fb = FeedbackFn(|x: &Vector1<f64>| -x);
            let _ =
                flapping_flight::model::ControlSystem::eval(&c, &Vector1::new(x), &Vector1::new(t));
            let _ = flapping_flight::model::Feedback::eval(&fb, &Vector1::new(x));
            let _ = h.eval(t, &Vector1::new(x));
            match (f, g) {
                (Ok(f), Ok(g)) => {
                    check(
                        PeriodicField::period(&f) == period
                            && Parametrization::<1, 1>::period(&g) == period,
                        || "period not kept".into(),
                    )?;
                    match (f.with_breakpoints(&phases), g.with_breakpoints(&phases)) {
                        (Ok(f), Ok(g)) => {
                            check(
                                f.breakpoints() == phases
                                    && Parametrization::<1, 1>::breakpoints(&g) == phases,
                                || "breakpoints not kept".into(),
                            )?;
                            check(
                                flapping_flight::numerics::validate_phases(&phases).is_ok(),
                                || format!("accepted phases {phases:?}"),
                            )?;
                            // ParamFn hands g the phase t/T mod 1, in [0, 1).
                            let s = g.eval(&Vector1::new(1.0), t)[0];
                            if !t.is_finite() {
                                return Ok(Out::Survived);
                            }
                            check((0.0..1.0).contains(&s), || {
                                format!("phase {s:?} at t = {t:?} (T = {period:?})")
                            })?;
                            accept_finite("f", [f.eval(t, &Vector1::new(0.0))[0]])
                        }
                        (Err(e), _) | (_, Err(e)) => rejected(&e),
                    }
                }
                (Err(e), _) | (_, Err(e)) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "user closures: flow, find_periodic_orbit, Averaged",
        150,
        (
            kind(),
            mostly(4, decades(-2.0, 0.5)),
            mostly(4, -2.0f64..2.0),
            prop_oneof![3 => Just(64usize), 1 => hostile_usize()],
        ),
        |(k, period, x0, nodes)| {
            let f = match user_field(k, period) {
                Ok(f) => f,
                Err(e) => return rejected(&e),
            };
            let opts = ShootingOptions::default();
            let mut out = Out::Rejected;
            match find_periodic_orbit(&f, &Vector1::new(x0), &opts) {
                Ok(o) => {
                    all_finite(
                        "orbit",
                        o.samples.iter().map(|s| s[0]).chain([o.x0[0], o.residual]),
                    )?;
                    periodic(&f, &o, &opts)?;
                    out = Out::Accepted;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            match Averaged::with_nodes(
                user_field(k, period).map_err(|e| Bad::Post(e.to_string()))?,
                nodes,
            ) {
                Ok(avg) => {
                    let _ = avg.inner();
                    let v = avg.eval(0.0, &Vector1::new(x0))[0];
                    if let Kind::Forced(a, b) = k
                        && [a, b, x0].iter().all(|v| v.is_finite() && v.abs() < 1e100)
                        && nodes >= 3
                    {
                        check(close(v, -a * x0, 1e-10 * (1.0 + b.abs())), || {
                            format!("mean field {v} ≠ −a x = {}", -a * x0)
                        })?;
                    }
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            Ok(out)
        },
    );
    m.fuzz(
        "Trajectory::{smooth, at}",
        100,
        (
            mostly(4, -1.0f64..1.0),
            mostly(4, 0.0f64..3.0),
            prop_oneof![3 => 1usize..400, 1 => hostile_usize()],
            mostly(4, -1.0f64..4.0),
            mostly(4, -2.0f64..2.0),
        ),
        |(t0, span, n, t, x0)| {
            let f = Ex41::new(1.0, 0.5).map_err(|e| Bad::Post(e.to_string()))?;
            let t1 = t0 + span;
            // More than 1e4 periods of the forced field: seconds of work the caller asked
            // for (bounded by n·max_steps), not a hang.
            if span / 0.5 > 1e4 {
                return Ok(Out::Survived);
            }
            match Trajectory::smooth(
                &f,
                t0,
                &Vector1::new(x0),
                t1,
                n,
                &IntegratorOptions::default(),
            ) {
                Ok(tr) => {
                    check(
                        tr.times.len() == n.max(1) + 1 && tr.states.len() == tr.times.len(),
                        || format!("{} times", tr.times.len()),
                    )?;
                    all_finite("states", tr.states.iter().chain(&tr.rates).map(|x| x[0]))?;
                    for (k, s) in tr.times.iter().zip(&tr.states) {
                        check(tr.at(*k) == *s, || format!("at({k}) is not the sample"))?;
                    }
                    let y = tr.at(t)[0];
                    if !t.is_finite() {
                        return Ok(Out::Survived);
                    }
                    all_finite("at", [y])?;
                    let tc = t.clamp(t0, t1);
                    let exact = (-(tc - t0)).exp() * (x0 - f.limit_cycle(t0)) + f.limit_cycle(tc);
                    let h = span / n.max(1) as f64;
                    check(
                        (y - exact).abs()
                            <= 1e-7 * (1.0 + x0.abs()) + 10.0 * h.powi(4) * (1.0 + x0.abs()),
                        || format!("at({t}) = {y}, exact {exact}"),
                    )?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- the study and its verdicts --------------------------------------------------------
    m.fuzz(
        "run_study (user closures, hostile studies)",
        40,
        (
            kind(),
            (mostly(6, 0.5f64..4.0), mostly(6, 1.0f64..6.0)),
            prop_oneof![4 => Just(16usize), 1 => hostile_usize()],
            prop::collection::vec(mostly(4, -0.2f64..0.2), 0..3),
            (mostly(6, -1.0f64..1.0), mostly(6, decades(-12.0, -6.0))),
            prop_oneof![3 => (2i32..5).prop_map(|k| (k, k + 2)), 1 => (-3i32..3, -3i32..3)],
        ),
        |(k, (b, long), samples, guesses, (x0, tol), (k0, k1))| {
            let sweep = match Sweep::dyadic(k0, k1) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let mut s = AveragingStudy::new("fuzz", sweep.clone(), Vector1::new(x0));
            s.finite_horizon = b;
            s.long_horizon = long;
            s.samples_per_period = samples;
            s.guesses = guesses.iter().map(|g| Vector1::new(*g)).collect();
            s.shooting.tol = tol;
            let r = run_study(
                &s,
                move |t| user_field(k, t),
                move |t| Ok(Averaged::new(user_field(k, t)?)?),
            );
            match r {
                Ok(res) => {
                    check(res.points.len() == sweep.values().len(), || {
                        format!("{} points", res.points.len())
                    })?;
                    for p in &res.points {
                        all_finite(
                            "point",
                            [p.parameter, p.period, p.finite_error, p.long_error],
                        )?;
                        check(p.guesses.len() == s.guesses.len(), || {
                            format!("{} guess outcomes", p.guesses.len())
                        })?;
                        if let Some(o) = p.orbit_report() {
                            all_finite(
                                "orbit",
                                [
                                    o.amplitude,
                                    o.spectral_radius,
                                    o.spectral_radius_error,
                                    o.distance_from_one,
                                    o.uniqueness_spread,
                                ],
                            )?;
                            check(o.uniqueness_bound >= 0.0, || {
                                format!("uniqueness bound {}", o.uniqueness_bound)
                            })?;
                            check(o.multipliers.len() == 1, || {
                                format!("{} multipliers", o.multipliers.len())
                            })?;
                        }
                        if let OrbitOutcome::Failed(f) = &p.orbit {
                            check(f.parameter == p.parameter, || {
                                format!("failure at {} in point {}", f.parameter, p.parameter)
                            })?;
                            readable(&f.cause.to_string())?;
                        }
                    }
                    // The result is data: it always writes as JSON.
                    serde_json::to_string(&res).map_err(|e| Bad::Post(e.to_string()))?;
                    for e in [
                        res.finite_horizon("i"),
                        res.long_horizon("ii"),
                        res.orbit("iii"),
                    ] {
                        match e {
                            Ok(ev) => {
                                let _ = ev.verdict();
                            }
                            Err(e) => {
                                readable(&e.to_string())?;
                            }
                        }
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "check_control_study, control_loop, EquilibriumTest (hostile linear loops)",
        30,
        (
            (mostly(6, -2.0f64..2.0), mostly(6, -2.0f64..2.0)),
            (mostly(6, -2.0f64..2.0), mostly(6, 0.1f64..2.0)),
            any::<bool>(),
            prop_oneof![3 => (3i32..5).prop_map(|k| (k, k + 2)), 1 => (-3i32..3, -3i32..3)],
        ),
        |((a, b), (k, c), measure, (k0, k1))| {
            let sweep = match Sweep::dyadic(k0, k1) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let mut s = AveragingStudy::new("user/fuzz", sweep, Vector1::new(0.3));
            if measure {
                s.equilibrium_check = EquilibriumCheck::Measure;
            }
            let ids = BulletIds::for_system(&s.system);
            let r = check_control_study(&s, &ids, |t| {
                Ok(control_loop(
                    t,
                    move |x: &Vector1<f64>, u: &Vector1<f64>| Vector1::new(a * x[0] + b * u[0]),
                    move |v: &Vector1<f64>, tau: f64| {
                        Vector1::new(v[0] + c * (2.0 * PI * tau).sin())
                    },
                    move |x: &Vector1<f64>| Vector1::new(k * x[0]),
                )?)
            });
            match r {
                Ok(ev) => {
                    let records = ev.records();
                    check(records.len() == 4, || format!("{} records", records.len()))?;
                    // x' = (a + bk)x + bc sin: the hypothesis is a + bk < 0.
                    let rate = a + b * k;
                    if !measure {
                        let slack = 1e-9 * (1.0 + a.abs() + (b * k).abs());
                        check(rate < slack, || {
                            format!("unstable loop {rate} passed the check")
                        })?;
                    }
                    for e in &records {
                        check(e.erratum.is_none(), || format!("{}: an erratum", e.id))?;
                        let _ = e.verdict();
                        serde_json::to_string(e).map_err(|e| Bad::Post(e.to_string()))?;
                    }
                    serde_json::to_string(&ev.result).map_err(|e| Bad::Post(e.to_string()))?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "check_two_timescale_study, FastSlow (hostile ε, T, A_z, gains)",
        20,
        (
            (mostly(6, decades(-2.0, -0.5)), mostly(6, -3.0f64..-0.2)),
            (mostly(6, -2.0f64..2.0), mostly(6, -2.0f64..2.0)),
            prop_oneof![3 => (4i32..6).prop_map(|k| (k, k + 2)), 1 => (-3i32..3, -3i32..3)],
            any::<bool>(),
        ),
        |((eps, az), (a, k), (k0, k1), empty)| {
            let sweep = match Sweep::dyadic(k0, k1) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let grid = if empty { Vec::new() } else { vec![eps] };
            let s = TwoTimescaleStudy::<1>::new("user/fuzz-fast-slow", grid, sweep);
            let r = check_two_timescale_study::<1, 1, 1, 2, _, _, _>(&s, |e, t| {
                Ok(FastSlow::new(
                    move |x: &Vector1<f64>, z: &Vector1<f64>| {
                        Vector1::new(a * x[0] + z[0] * z[0] - 0.5)
                    },
                    SMatrix::<f64, 1, 1>::new(az),
                    move |v: &Vector1<f64>, tt: f64| Vector1::new(v[0] * (2.0 * PI * tt / t).sin()),
                    move |x: &Vector1<f64>| Vector1::new(1.0 + k * x[0]),
                    e,
                    t,
                )?)
            });
            match r {
                Ok(ev) => {
                    check(!empty, || "an empty ε grid ran".into())?;
                    for p in &ev.points {
                        all_finite(
                            "point",
                            [
                                p.slow_size,
                                p.fast_size,
                                p.spectral_radius,
                                p.fast_spectral_radius,
                            ],
                        )?;
                    }
                    for e in ev.records() {
                        check(e.erratum.is_none(), || format!("{}: an erratum", e.id))?;
                        let _ = e.verdict();
                        serde_json::to_string(&e).map_err(|e| Bad::Post(e.to_string()))?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "check_singular_study, Perturbed::at (hostile ε sweep, A_x, A_y, p, guesses, tolerance)",
        20,
        (
            (mostly(6, -3.0f64..1.0), mostly(6, -3.0f64..1.0)),
            (mostly(6, -2.0f64..2.0), mostly(6, decades(-14.0, -6.0))),
            prop_oneof![3 => (2i32..4).prop_map(|k| (k, k + 6)), 1 => (-3i32..3, -3i32..3)],
            (mostly(6, -1.0f64..1.0), any::<bool>()),
        ),
        |((ax, ay), (c, tol), (k0, k1), (g, empty))| {
            let sweep = match Sweep::dyadic(k0, k1) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let mut s = SingularStudy::<2>::new("user/fuzz-singular", sweep);
            s.newton_tolerance = tol;
            s.guesses = if empty {
                Vec::new()
            } else {
                vec![Vector2::new(g, -g)]
            };
            let sys = Perturbed {
                slow: move |x: &Vector1<f64>, y: &Vector1<f64>| Vector1::new(ax * x[0] + y[0]),
                fast_matrix: SMatrix::<f64, 1, 1>::new(ay),
                perturbation: move |x: &Vector1<f64>, _y: &Vector1<f64>| {
                    Vector1::new(c + x[0] * x[0])
                },
            };
            match check_singular_study::<1, 1, 2, _, _>(&s, &sys) {
                Ok(ev) => {
                    check(!empty, || "no guesses ran".into())?;
                    check(g.is_finite(), || "a non-finite guess ran".into())?;
                    check(ev.points.len() == s.sweep.values().len(), || {
                        "a point per ε".into()
                    })?;
                    for p in &ev.points {
                        check(p.equilibrium.is_some() == p.size.is_finite(), || {
                            format!("ε = {}: size {} without an equilibrium", p.eps, p.size)
                        })?;
                    }
                    for e in ev.records() {
                        check(e.erratum.is_none(), || format!("{}: an erratum", e.id))?;
                        let _ = e.verdict();
                        serde_json::to_string(&e).map_err(|e| Bad::Post(e.to_string()))?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "order_evidence, require_order, with_sweep_figures",
        150,
        (
            hostile_vec(0..7),
            hostile_vec(0..7),
            hostile(),
            prop::collection::vec(hostile(), 0..7),
        ),
        |(params, values, expected, slopes)| {
            match order_evidence(
                Evidence::new("x", "c"),
                "T",
                "e",
                &params,
                &values,
                expected,
                "s",
            ) {
                Ok(e) => {
                    let _ = e.verdict();
                }
                Err(e) => {
                    readable(&e.to_string())?;
                }
            }
            let fit = PowerLawFit {
                order: expected,
                constant: 1.0,
                rms_log_residual: 0.0,
                order_std_error: 0.0,
                local_slopes: slopes.clone(),
                max_constant: 1.0,
            };
            let _ = require_order(Evidence::new("x", "c"), &fit, expected, 2.0, "s").verdict();
            match with_sweep_figures(Evidence::new("x", "c"), "T", "e", &params, &values, &fit) {
                Ok(e) => {
                    check(
                        values.len() == params.len()
                            && (params.is_empty() || slopes.len() + 1 == params.len()),
                        || "a fit of another sweep accepted".into(),
                    )?;
                    let _ = e.verdict();
                    Ok(Out::Survived)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "StudyResult::{finite_horizon, long_horizon, orbit}",
        100,
        prop::collection::vec(prop::collection::vec(hostile(), 10), 0..5),
        |pts| {
            let res = StudyResult {
                system: "fuzz".into(),
                parameter: "T".into(),
                span: 1.0,
                expected_order: 1.0,
                points: pts
                    .iter()
                    .map(|v| StudyPoint {
                        parameter: v[0],
                        period: v[1],
                        finite_error: v[2],
                        long_error: v[3],
                        orbit: if v[9].is_nan() {
                            OrbitOutcome::Skipped
                        } else if v[8].is_nan() {
                            OrbitOutcome::Failed(OrbitFailure {
                                parameter: v[0],
                                guess: vec![v[1]],
                                cause: NumericsError::NewtonDidNotConverge {
                                    iterations: 1,
                                    residual: v[2],
                                }
                                .into(),
                            })
                        } else {
                            OrbitOutcome::Found(OrbitReport {
                                x0: vec![v[4]],
                                distance_from_equilibrium: v[4].abs(),
                                amplitude: v[4],
                                spectral_radius: v[5],
                                spectral_radius_error: v[6],
                                multipliers: vec![Multiplier {
                                    re: v[5],
                                    im: 0.0,
                                    error: Some(v[6]),
                                }],
                                distance_from_one: v[7],
                                uniqueness_spread: v[8],
                                uniqueness_bound: v[9],
                            })
                        },
                        // A converged guess whose flags come from the hostile numbers.
                        guesses: vec![GuessOutcome::Converged(GuessOrbit {
                            guess: vec![v[1]],
                            x0: vec![v[2]],
                            distance_from_equilibrium: v[3],
                            amplitude: v[4],
                            spectral_radius: v[5],
                            spectral_radius_error: Some(v[6]),
                            multipliers: Vec::new(),
                            near_equilibrium: v[7] > 0.0,
                            unstable: v[5] - v[6] > 1.0,
                        })],
                    })
                    .collect(),
            };
            // Hostile numbers (NaN, ±∞) write as JSON too: the result's own fields as
            // "NaN"/"inf"/"-inf", which read back; vectors and multipliers as null.
            let text = serde_json::to_string(&res).map_err(|e| Bad::Post(e.to_string()))?;
            let in_vectors_finite = res.points.iter().all(|p| {
                let mut xs: Vec<f64> = Vec::new();
                if let OrbitOutcome::Found(o) = &p.orbit {
                    xs.extend(&o.x0);
                    for m in &o.multipliers {
                        xs.extend([m.re, m.im]);
                        xs.extend(m.error);
                    }
                }
                if let OrbitOutcome::Failed(f) = &p.orbit {
                    xs.extend(&f.guess);
                }
                for g in &p.guesses {
                    if let GuessOutcome::Converged(o) = g {
                        xs.extend(o.guess.iter().chain(&o.x0));
                    }
                }
                xs.iter().all(|x| x.is_finite())
            });
            if in_vectors_finite {
                let back: StudyResult =
                    serde_json::from_str(&text).map_err(|e| Bad::Post(e.to_string()))?;
                // Debug text: NaN reads back as NaN (and NaN != NaN).
                check(format!("{back:?}") == format!("{res:?}"), || {
                    format!("read back differs: {text}")
                })?;
            }
            for e in [
                res.finite_horizon("i"),
                res.long_horizon("ii"),
                res.orbit("iii"),
            ] {
                match e {
                    Ok(ev) => {
                        let _ = (ev.verdict(), ev.kind_of_record());
                    }
                    Err(e) => {
                        readable(&e.to_string())?;
                    }
                }
            }
            Ok(Out::Survived)
        },
    );
    m.fuzz(
        "a study with no guesses or bad horizons",
        50,
        (
            prop_oneof![Just(0usize), Just(3usize)],
            hostile(),
            hostile(),
            hostile(),
        ),
        |(g, finite, long, tol)| {
            let sweep = Sweep::dyadic(3, 5).map_err(|e| Bad::Post(e.to_string()))?;
            let mut s = AveragingStudy::new("ex-4.1", sweep, Vector1::new(1.0));
            s.guesses.truncate(g);
            s.finite_horizon = finite;
            s.long_horizon = long;
            s.shooting.tol = tol;
            let valid = g > 0
                && finite.is_finite()
                && finite > 0.0
                && long.is_finite()
                && long >= finite
                && tol.is_finite()
                && tol > 0.0;
            if valid {
                // A valid study is the expensive path: covered by the target above.
                return Ok(Out::Survived);
            }
            match run_study(
                &s,
                |t| Ok(Ex41::new(1.0, t)?),
                |t| Ok(Averaged::new(Ex41::new(1.0, t)?)?),
            ) {
                Ok(_) => Err(Bad::Post("an invalid study ran".into())),
                Err(e) => rejected(&e),
            }
        },
    );

    // --- two timescales ------------------------------------------------------------------
    m.fuzz(
        "two_timescale::{spectral_abscissa, steady_state}",
        120,
        (
            mostly(4, decades(-1.0, 2.0)),
            mostly(4, decades(-3.0, 0.0)),
            mostly(4, decades(-2.0, 1.0)),
            mostly(4, -2.0f64..2.0),
            phases_or_hostile(),
            prop::collection::vec(hostile(), 4),
        ),
        |(a, eps, period, amp, bps, h4)| {
            let a2 = SMatrix::<f64, 2, 2>::from_column_slice(&h4);
            match spectral_abscissa(&a2) {
                Ok(x) => {
                    if h4.iter().all(|v| v.is_finite() && v.abs() < 1e100) {
                        all_finite("abscissa", [x])?;
                    }
                }
                Err(e) => {
                    readable(&e.to_string())?;
                }
            }
            let am = SMatrix::<f64, 1, 1>::new(-a);
            let w = 2.0 * PI / period;
            let opts = ShootingOptions::default();
            match steady_state(
                &am,
                eps,
                move |t| SVector::<f64, 1>::new(amp * (w * t).sin()),
                period,
                &bps,
                &opts,
            ) {
                Ok(o) => {
                    all_finite("h", o.samples.iter().map(|s| s[0]))?;
                    // ε h' = −a h + A sin ωt: h(0) = −A εω/(a² + ε²ω²).
                    let exact = -amp * eps * w / (a * a + eps * eps * w * w);
                    check((o.x0[0] - exact).abs() <= 1e-6 * (1.0 + amp.abs()), || {
                        format!("h(0) = {}, exact {exact}", o.x0[0])
                    })?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- Brockett ------------------------------------------------------------------------
    m.fuzz(
        "brockett: eval_joint, column_bounds, distance_bounds, search",
        120,
        (
            0u8..4,
            prop::collection::vec(mostly(4, -0.2f64..0.2), 3),
            mostly(4, decades(-3.0, 0.0)),
            mostly(4, decades(-3.0, 0.0)),
            0usize..1500,
            0usize..7,
        ),
        |(which, w, rx, ru, budget, len)| {
            let dims = [(2usize, 1usize), (3, 2), (2, 2), (1, 1)][which as usize];
            let n = dims.0 + dims.1;
            let p = vec![0.05; len];
            let lo = vec![-rx; len];
            let hi = vec![rx; len];
            let mut out = vec![0.0; len];
            let domain = rx.is_finite()
                && ru.is_finite()
                && rx >= 0.0
                && ru >= 0.0
                && rx < 1e50
                && ru < 1e50
                && w.iter().all(|v| v.is_finite() && v.abs() < 1e50);
            macro_rules! sys {
                ($s:expr, $N:literal) => {{
                    let s = $s;
                    // A joint vector of another length than N + M is a typed error.
                    let lens = [
                        eval_joint(&s, &p).err(),
                        s.column_bounds(&lo, &hi, &mut out).err(),
                    ];
                    for e in lens.iter().flatten() {
                        rejected(e)?;
                    }
                    check(lens.iter().all(|e| e.is_some()) == (len != n), || {
                        format!("length {len} for N + M = {n}: {lens:?}")
                    })?;
                    let wv = SVector::<f64, $N>::from_iterator(w.iter().copied().take($N));
                    let b = distance_bounds(&s, &wv, rx, ru, 1e-6, budget)
                        .map_err(|e| Bad::Post(e.to_string()))?;
                    let found = search(
                        &s,
                        0.05,
                        rx.abs().min(1.0),
                        ru.abs().min(1.0),
                        budget.min(300),
                    )
                    .map_err(|e| Bad::Post(e.to_string()))?;
                    check(found.len() == directions::<$N>().len(), || {
                        "one certificate per direction".into()
                    })?;
                    if !domain {
                        return Ok(Out::Survived);
                    }
                    all_finite("bounds", [b.lower, b.upper])?;
                    check(b.lower <= b.upper * (1.0 + 1e-12) + 1e-15, || {
                        format!("lower {} > upper {}", b.lower, b.upper)
                    })?;
                    // The lower bound is proven: no point of the box gets closer.
                    let mut probe = vec![0.0; n];
                    for k in 0..16 {
                        for (j, pj) in probe.iter_mut().enumerate() {
                            let r = if j < $N { rx } else { ru };
                            *pj = r.abs() * (((k * 7 + j * 3) % 11) as f64 / 5.0 - 1.0);
                        }
                        let d = (eval_joint(&s, &probe).map_err(|e| Bad::Post(e.to_string()))?
                            - wv)
                            .norm();
                        check(d >= b.lower - 1e-12 * (1.0 + d), || {
                            format!("a point at distance {d} below the proven {}", b.lower)
                        })?;
                    }
                    for (wd, bd) in &found {
                        check(
                            bd.lower <= bd.upper * (1.0 + 1e-12) + 1e-15
                                && (wd.norm() - 0.05).abs() < 1e-12,
                            || "search certificate".into(),
                        )?;
                    }
                    Ok(Out::Accepted)
                }};
            }
            match which {
                0 => sys!(CubicPair, 2),
                1 => sys!(NonholonomicIntegrator, 3),
                2 => sys!(FullyActuated, 2),
                _ => sys!(Integrator1, 1),
            }
        },
    );
    m.fuzz(
        "ex_4_4_2::measure",
        30,
        (
            mostly(5, 2.0f64..50.0),
            mostly(5, 10.0f64..100.0),
            mostly(5, 0.5f64..2.0),
            any::<bool>(),
        ),
        |(q, w0, mass, raw)| {
            let f = if raw {
                // The public fields, unvalidated.
                Ex442 {
                    m: mass,
                    b: q,
                    k: w0,
                    omega: w0 / 10.0,
                }
            } else {
                match Ex442::from_q(q, w0, mass) {
                    Ok(f) => f,
                    Err(e) => return rejected(&e),
                }
            };
            match flapping_flight::theorems::ex_4_4_2::measure(&f) {
                Ok((vals, rho)) => accept_finite(
                    "measure",
                    vals.iter().copied().chain([rho.value, rho.error]),
                ),
                Err(e) => rejected(&e),
            }
        },
    );

    // --- Example 4.3.3's second pass: laws, branches of φ⁻¹, the switched loop -------------
    m.fuzz(
        "Ex433Law, Ex433Tracking's rates, Ex433TrackingAveraged",
        150,
        (
            0u8..3,
            mostly(4, -3.0f64..3.0),
            mostly(4, -2.0f64..2.0),
            mostly(4, -2.0f64..2.0),
            mostly(4, decades(-4.0, 0.0)),
        ),
        |(law, t, x, y, period)| {
            let law = LAWS[law as usize];
            let tr = match Ex433Tracking::with_law(period, law) {
                Ok(tr) => tr,
                Err(e) => return rejected(&e),
            };
            check(
                tr.law == law && tr.pwm.period == period && tr.pwm.duty == 0.75,
                || format!("{tr:?}"),
            )?;
            let s = Vector2::new(x, y);
            let v = law.eval(t, &s);
            let dv = law.time_rate(t);
            let r = Ex433Tracking::reference_rate(t);
            let a = Ex433Tracking::reference_acceleration(t);
            let sol = Ex433TrackingAveraged::solution(t, &s);
            let moderate = [t, x, y].iter().all(|v| v.is_finite() && v.abs() < 1e3);
            if !moderate {
                return Ok(Out::Survived);
            }
            all_finite(
                "laws",
                [
                    v[0], v[1], dv[0], dv[1], r[0], r[1], a[0], a[1], sol[0], sol[1],
                ],
            )?;
            // Rates against central differences in t (h = 1e-6: error ~h²·|f‴| + ε|f|/h).
            let h = 1e-6;
            let fd = |g: &dyn Fn(f64) -> Vector2<f64>| (g(t + h) - g(t - h)) / (2.0 * h);
            let near =
                |a: Vector2<f64>, b: Vector2<f64>, scale: f64| (a - b).amax() <= 1e-6 * scale;
            check(near(dv, fd(&|u| law.eval(u, &s)), 2e3), || {
                format!("time_rate {dv:?}")
            })?;
            check(near(r, fd(&Ex433Tracking::reference), 2e3), || {
                format!("reference_rate {r:?}")
            })?;
            check(near(a, fd(&Ex433Tracking::reference_rate), 2e4), || {
                format!("reference_acceleration {a:?}")
            })?;
            // The averaged loop's closed form solves it from x0.
            let s0 = Ex433TrackingAveraged::solution(0.0, &s);
            check(near(s0, s, 1.0 + s.amax()), || {
                format!("solution(0, x0) = {s0:?} ≠ {s:?}")
            })?;
            let ds = fd(&|u| Ex433TrackingAveraged::solution(u, &s));
            let rhs = Ex433TrackingAveraged.eval(t, &sol);
            check(near(ds, rhs, 1e2 * (1.0 + s.amax())), || {
                format!("d/dt solution {ds:?} ≠ {rhs:?}")
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "Pwm::branch (a preimage on each branch)",
        200,
        (
            prop_oneof![Just(0.75), 0.01f64..0.99, hostile()],
            mostly(4, -5.0f64..5.0),
            mostly(4, -50.0f64..50.0),
            0u8..3,
        ),
        |(duty, v1, v2, b)| {
            let pwm = match Pwm::new(0.1, duty) {
                Ok(p) => p,
                Err(e) => return rejected(&e),
            };
            let branch = BRANCHES[b as usize];
            let big = Vector2::new(v1, v2);
            let v = pwm.branch(&big, branch);
            let moderate = v1.is_finite() && v2.is_finite() && v1.abs() < 1e6 && v2.abs() < 1e6;
            if !moderate {
                return Ok(Out::Survived);
            }
            all_finite("branch", [v[0], v[1]])?;
            let roots = pwm.preimages(&big);
            if branch != PreimageBranch::Middle || roots.len() >= 2 {
                let back = pwm.phi(&v);
                let scale = 1.0 + big.amax() + v.amax().powi(3);
                check((back - big).amax() <= 1e-8 * scale, || {
                    format!(
                        "φ({v:?}) = {back:?}, not {big:?} ({branch:?}, {} roots)",
                        roots.len()
                    )
                })?;
            }
            // The branches are ordered by v₁.
            let [s, m, l] = BRANCHES.map(|b| pwm.branch(&big, b)[0]);
            if roots.len() == 3 {
                let tol = 1e-9 * (1.0 + l.abs().max(s.abs()));
                check(s <= m + tol && m <= l + tol, || {
                    format!("branches {s}, {m}, {l} out of order")
                })?;
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "Ex433Switched and its SwitchedField",
        150,
        (
            mostly(4, decades(-4.0, 0.0)),
            0u8..3,
            mostly(4, -3.0f64..3.0),
            mostly(4, -2.0f64..2.0),
            mostly(4, -2.0f64..2.0),
            (-1.0f64..1.0, -1.0f64..1.0),
        ),
        |(period, law, t, x, y, (dx, dy))| {
            let law = LAWS[law as usize];
            let f = match Ex433Switched::new(period, law) {
                Ok(f) => f,
                Err(e) => return rejected(&e),
            };
            check(
                f.period() == period && f.breakpoints() == vec![0.75] && f.plain().law == law,
                || format!("{f:?}"),
            )?;
            let s = Vector2::new(x, y);
            let d = Vector2::new(dx, dy);
            let psi = f.switching(t, &s);
            let rate = f.switching_rate(t, &s, &d);
            let fp = f.side_field(t, &s, Side::Positive);
            let fm = f.side_field(t, &s, Side::Negative);
            let _ = f.tie_side();
            if !([t, x, y].iter().all(|v| v.is_finite() && v.abs() < 1e3)) {
                return Ok(Out::Survived);
            }
            all_finite("switched field", [psi, rate, fp[0], fp[1], fm[0], fm[1]])?;
            // u and u³ on either side.
            for g in [fp, fm] {
                check(
                    (g[1] - g[0].powi(3)).abs() <= 1e-9 * (1.0 + g[1].abs()),
                    || format!("not (u, u³): {g:?}"),
                )?;
            }
            // The rate of ψ along (1, d) in (t, x), by a central difference.
            let h = 1e-6;
            let fd =
                (f.switching(t + h, &(s + d * h)) - f.switching(t - h, &(s - d * h))) / (2.0 * h);
            check(
                (fd - rate).abs() <= 1e-5 * (1.0 + rate.abs() + psi.abs()),
                || format!("switching_rate {rate}, central difference {fd}"),
            )?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "sample_switched(Ex433Switched) (short runs)",
        40,
        (
            prop_oneof![Just(1.0 / 32.0), Just(1.0 / 16.0), Just(0.25), hostile()],
            0u8..3,
            mostly(4, -1.0f64..1.0),
            mostly(4, -1.0f64..1.0),
            0.0f64..0.2,
        ),
        |(period, law, x, y, horizon)| {
            let law = LAWS[law as usize];
            let f = match Ex433Switched::new(period, law) {
                Ok(f) => f,
                Err(e) => return rejected(&e),
            };
            let schedule = match Schedule::periodic(period, &f.breakpoints()) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let o = match FilippovOptions::new(period / 16.0) {
                Ok(o) => o,
                Err(e) => return rejected(&e),
            };
            let times = [0.5 * horizon, horizon];
            match sample_switched(&f, &schedule, 0.0, &Vector2::new(x, y), &times, &o) {
                Ok((xs, st)) => {
                    check(xs.len() == 2, || "two states".into())?;
                    all_finite("states", xs.iter().flat_map(|v| [v[0], v[1]]))?;
                    all_finite("stats", [st.sliding_time, st.max_drift])?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.finish(CASES);
}

fn phases_or_hostile() -> BoxedStrategy<Vec<f64>> {
    prop_oneof![3 => Just(Vec::new()), 1 => hostile_vec(0..3), 1 => prop::collection::vec(0.0f64..1.0, 1..3)].boxed()
}

/// The fixed case of the original slice: a study with no guesses, infinite or NaN
/// horizons, or a NaN tolerance is a typed error, not a panic.
#[test]
fn a_study_with_no_guesses_or_bad_horizons_is_an_error_not_a_panic() {
    use std::panic::{AssertUnwindSafe, catch_unwind};
    let sweep = Sweep::dyadic(3, 5).unwrap();
    let base = AveragingStudy::new("ex-4.1", sweep, Vector1::new(1.0));
    let run = |s: &AveragingStudy<1>| {
        catch_unwind(AssertUnwindSafe(|| {
            run_study(
                s,
                |t| Ok(Ex41::new(1.0, t)?),
                |t| Ok(Averaged::new(Ex41::new(1.0, t)?)?),
            )
            .map(|_| ())
        }))
    };
    let mut s = base.clone();
    s.guesses.clear();
    assert!(matches!(run(&s), Ok(Err(_))), "no guesses");
    let mut s = base.clone();
    s.long_horizon = f64::INFINITY;
    assert!(matches!(run(&s), Ok(Err(_))), "infinite horizon");
    let mut s = base.clone();
    s.finite_horizon = f64::NAN;
    assert!(matches!(run(&s), Ok(Err(_))), "NaN horizon");
    let mut s = base;
    s.shooting.tol = f64::NAN;
    assert!(matches!(run(&s), Ok(Err(_))), "NaN tolerance");
}

// --- reproducers of the findings (docs/fuzz_findings.md), un-ignore with the fix -----------

#[test]
fn finding_18_simulate_sampled_never_ends_on_a_nan_time() {
    assert_reproducer_holds((), |()| {
        let f = Ex433Tracking::new(0.1).map_err(|e| Bad::Post(e.to_string()))?;
        match f.simulate_sampled(&Vector2::new(0.1, -0.1), &[0.5, f64::NAN]) {
            Ok(xs) => {
                check(xs.len() == 2, || "".into())?;
                accept_finite("states", xs.iter().flat_map(|x| [x[0], x[1]]))
            }
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_19_param_fn_phase_outside_0_1() {
    assert_reproducer_holds((), |()| {
        let g = ParamFn::new(1e300, |_: &Vector1<f64>, s: f64| Vector1::new(s))
            .map_err(|e| Bad::Post(e.to_string()))?;
        let s = g.eval(&Vector1::new(1.0), -1.0)[0];
        check((0.0..1.0).contains(&s), || {
            format!("phase {s:?} at t = -1, T = 1e300")
        })?;
        let g = ParamFn::new(5e-324, |_: &Vector1<f64>, s: f64| Vector1::new(s))
            .map_err(|e| Bad::Post(e.to_string()))?;
        let s = g.eval(&Vector1::new(1.0), 1e300)[0];
        check((0.0..1.0).contains(&s), || {
            format!("phase {s:?} at t = 1e300, T = 5e-324")
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_20_with_sweep_figures_short_fit_panics() {
    assert_reproducer_holds((), |()| {
        let fit = PowerLawFit {
            order: 1.0,
            constant: 1.0,
            rms_log_residual: 0.0,
            order_std_error: 0.0,
            local_slopes: vec![],
            max_constant: 1.0,
        };
        match with_sweep_figures(
            Evidence::new("x", "c"),
            "T",
            "e",
            &[0.1, 0.05],
            &[0.1, 0.05],
            &fit,
        ) {
            Ok(_) => Err(Bad::Post("a fit without slopes accepted".into())),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_21_brockett_slices_of_the_wrong_length_panic() {
    assert_reproducer_holds((), |()| {
        rejected(&eval_joint(&CubicPair, &[0.1]).expect_err("a 1-point joint vector"))?;
        let mut out = [0.0; 5];
        match FullyActuated.column_bounds(&[0.0; 4], &[0.0; 4], &mut out) {
            Ok(()) => Err(Bad::Post("an out of length 5 accepted".into())),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_22_pwm_degenerate_duty_gives_nan_preimages() {
    assert_reproducer_holds((), |()| {
        // Refused now (duty within 1e-6 of 0): a typed error is the fix.
        let pwm = match Pwm::new(0.1, 5e-324) {
            Ok(p) => p,
            Err(e) => return rejected(&e),
        };
        let pre = pwm.preimages(&Vector2::new(0.0, -0.31380613045508554));
        accept_finite("preimages", pre.iter().flat_map(|p| [p[0], p[1]]))
    });
}

#[test]
fn finding_23_steady_state_of_a_barely_hurwitz_a() {
    assert_reproducer_holds((), |()| {
        let amp = 0.8628311198935703;
        let w = 2.0 * PI;
        let o = steady_state(
            &SMatrix::<f64, 1, 1>::new(-5e-324),
            1.0,
            move |t| SVector::<f64, 1>::new(amp * (w * t).sin()),
            1.0,
            &[],
            &ShootingOptions::default(),
        );
        match o {
            Ok(o) => {
                let exact = -amp / w;
                check((o.x0[0] - exact).abs() <= 1e-6, || {
                    format!("h(0) = {}, the periodic solution has {exact}", o.x0[0])
                })?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
}
