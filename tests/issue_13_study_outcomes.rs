//! Issue #13: `run_study` was all-or-nothing. One point whose shooting failed discarded
//! the whole study, with an error naming neither the parameter nor the guess, and a point
//! kept only its largest multiplier. Now each point keeps bullets i/ii and has an orbit
//! outcome (the report, or a typed failure naming the parameter value, the guess and the
//! cause), each guess has its own outcome, every multiplier is kept with its error, an
//! option skips the orbit, and bullet iii cannot pass with a point without an orbit.

use flapping_flight::averaging::Averaged;
use flapping_flight::evidence::Verdict;
use flapping_flight::model::from_fn::{FnField, PeriodicFn};
use flapping_flight::numerics::convergence::Sweep;
use flapping_flight::theorems::generic::{
    AveragingStudy, GuessOutcome, OrbitOutcome, OrbitSearch, run_study,
};
use nalgebra::{Vector1, Vector2};
use std::f64::consts::PI;

type V1 = Vector1<f64>;

/// `x' = −x + sin(2πt/T)`, except at `T = bad`, where `x' = 1/2 − 0·x`: there the
/// monodromy is exactly 1 and `P(x) − x = T/2 ≠ 0`, so Newton meets a singular `M − I`
/// from every guess. The averaged field is `−x` at every `T` (given by the user).
#[allow(clippy::type_complexity)]
fn field(
    bad: f64,
    period: f64,
) -> Result<PeriodicFn<impl Fn(f64, &V1) -> V1>, flapping_flight::Error> {
    let slope = if period == bad { 0.0 } else { -1.0 };
    let drive = if period == bad { 0.0 } else { 1.0 };
    let offset = if period == bad { 0.5 } else { 0.0 };
    Ok(PeriodicFn::new(period, move |t: f64, x: &V1| {
        V1::new(slope * x[0] + drive * (2.0 * PI * t / period).sin() + offset)
    })?)
}

fn minus_x() -> FnField<fn(f64, &V1) -> V1> {
    FnField::new(|_t, x| -x)
}

#[test]
fn a_failed_shooting_is_one_points_outcome_not_the_studys_error() {
    let sweep = Sweep::dyadic(3, 9).unwrap();
    let bad = 2f64.powi(-5);
    let s = AveragingStudy::new("user/one-bad-point", sweep.clone(), V1::new(0.5));
    let r = run_study(&s, |t| field(bad, t), |_| Ok(minus_x())).expect("the study runs");
    assert_eq!(r.points.len(), sweep.values().len());
    for p in &r.points {
        assert!(p.finite_error.is_finite() && p.long_error.is_finite());
        assert_eq!(p.guesses.len(), s.guesses.len());
        if p.parameter == bad {
            let OrbitOutcome::Failed(f) = &p.orbit else {
                panic!("the bad point has an orbit: {:?}", p.orbit)
            };
            assert_eq!(f.parameter, bad);
            assert_eq!(f.guess, vec![0.0], "the first guess is named");
            assert_eq!(f.cause.kind, "Singular", "{}", f.cause);
            for (g, want) in p.guesses.iter().zip(&s.guesses) {
                let GuessOutcome::Failed(f) = g else {
                    panic!("a guess converged at the bad point")
                };
                assert_eq!(f.guess, vec![want[0]]);
                assert_eq!(f.parameter, bad);
            }
        } else {
            let o = p.orbit_report().expect("the other points have their orbit");
            assert!(p.converged().all(|g| g.near_equilibrium && !g.unstable));
            // x' = −x + sin: multiplier e^{−T} exactly.
            assert_eq!(o.multipliers.len(), 1);
            let m = o.multipliers[0];
            assert!((m.re - (-p.period).exp()).abs() < 1e-9, "{m:?}");
            assert_eq!(m.im, 0.0);
            assert!(m.error.is_some_and(|e| e > 0.0 && e < 1e-8), "{m:?}");
        }
    }
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(iii.verdict(), Verdict::Inconclusive, "{iii:#?}");
    assert_eq!(iii.get("points without an orbit"), Some(1.0));
    assert_eq!(iii.get("points whose shooting failed"), Some(1.0));
    let q = iii
        .requirements
        .iter()
        .find(|q| {
            q.bound
                .starts_with("a periodic orbit found at every sweep point")
        })
        .expect("the missing orbit is a requirement");
    assert!(q.bound.contains("T=0.0312"), "{}", q.bound);
    assert!(q.not_established.is_some());
}

/// Every guess failing is not an error, and with no orbit anywhere bullet iii has no
/// NaN figure: it is inconclusive, never a pass and never a NaN-caused fail.
#[test]
fn no_orbit_anywhere_is_inconclusive() {
    let sweep = Sweep::dyadic(3, 5).unwrap();
    let s = AveragingStudy::new("user/no-orbit", sweep, V1::new(0.5));
    // x' = 1/2 at every T: no orbit; the user's averaged field is −x (a wrong average,
    // bullets i/ii fail, which is right).
    let r = run_study(&s, |t| field(t, t), |_| Ok(minus_x())).unwrap();
    assert!(r.points.iter().all(|p| p.orbit_report().is_none()));
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(iii.verdict(), Verdict::Inconclusive, "{iii:#?}");
    assert!(iii.figures.iter().all(|f| !f.value.is_nan()));
    assert_eq!(iii.get("points without an orbit"), Some(3.0));
}

#[test]
fn the_orbit_can_be_skipped() {
    let mut s = AveragingStudy::new("user/skip", Sweep::dyadic(3, 9).unwrap(), V1::new(0.5));
    s.orbit = OrbitSearch::Skip;
    s.guesses.clear();
    let r = run_study(&s, |t| field(-1.0, t), |_| Ok(minus_x())).unwrap();
    assert!(r.points.iter().all(|p| p.orbit == OrbitOutcome::Skipped));
    assert!(r.points.iter().all(|p| p.guesses.is_empty()));
    assert_eq!(r.finite_horizon("i").unwrap().verdict(), Verdict::Pass);
    assert_eq!(r.long_horizon("ii").unwrap().verdict(), Verdict::Pass);
    let iii = r.orbit("iii").unwrap();
    assert_eq!(iii.verdict(), Verdict::Inconclusive);
    assert_eq!(
        iii.get("points whose orbit was not computed (skipped)"),
        Some(7.0)
    );
}

/// Every multiplier, with its error: `x' = A x + b sin(2πt/T)` with `A = [[−1, 2],
/// [0, −3]]` has the monodromy `e^{AT}`, multipliers `e^{−T}` and `e^{−3T}`.
#[test]
fn every_multiplier_is_kept_with_its_error() {
    let f = |period: f64| {
        PeriodicFn::new(period, move |t: f64, x: &Vector2<f64>| {
            let w = (2.0 * PI * t / period).sin();
            Vector2::new(-x[0] + 2.0 * x[1] + w, -3.0 * x[1] + 0.5 * w)
        })
    };
    let s = AveragingStudy::new(
        "user/pair",
        Sweep::dyadic(3, 9).unwrap(),
        Vector2::new(0.5, -0.5),
    );
    let r = run_study(&s, |t| Ok(f(t)?), |t| Ok(Averaged::new(f(t)?)?)).unwrap();
    for p in &r.points {
        let o = p.orbit_report().unwrap();
        assert_eq!(o.multipliers.len(), 2);
        let mut got: Vec<f64> = o.multipliers.iter().map(|m| m.re).collect();
        got.sort_by(f64::total_cmp);
        let want = [(-3.0 * p.period).exp(), (-p.period).exp()];
        for (m, (g, w)) in o.multipliers.iter().zip(got.iter().zip(want)) {
            assert!((g - w).abs() < 1e-9, "T = {}: {g} vs {w}", p.parameter);
            assert_eq!(m.im, 0.0);
            let e = m.error.unwrap();
            assert!(e > 0.0 && e < 1e-8, "error {e}");
        }
        let top = o
            .multipliers
            .iter()
            .map(|m| m.modulus())
            .fold(0.0, f64::max);
        assert_eq!(top, o.spectral_radius);
    }
    for e in [r.finite_horizon("i"), r.long_horizon("ii"), r.orbit("iii")] {
        assert_eq!(e.unwrap().verdict(), Verdict::Pass);
    }
}

/// The orbit is the equilibrium itself: `x' = −x + 0·sin(2πt/T)` has the orbit `x ≡ 0`
/// exactly. The size check neither fits round-off nor errors: it says the size is at the
/// noise floor at every T, which satisfies every `≤ kT`.
#[test]
fn an_orbit_that_is_the_equilibrium_gets_a_clear_statement() {
    let f = |period: f64| {
        PeriodicFn::new(period, move |t: f64, x: &V1| {
            V1::new(-x[0] + 0.0 * (2.0 * PI * t / period).sin())
        })
    };
    let s = AveragingStudy::new("user/zero", Sweep::dyadic(3, 9).unwrap(), V1::new(0.5));
    let r = run_study(&s, |t| Ok(f(t)?), |t| Ok(Averaged::new(f(t)?)?)).unwrap();
    for p in &r.points {
        let o = p.orbit_report().unwrap();
        assert!(o.amplitude <= 1e-12, "{}", o.amplitude);
        // Every guess reached x*, and all are near it (the floor of the size scale).
        assert!(p.converged().count() == s.guesses.len());
        assert!(p.converged().all(|g| g.near_equilibrium), "{p:?}");
    }
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(iii.verdict(), Verdict::Pass, "{iii:#?}");
    assert_eq!(iii.get("fitted order"), None);
    assert_eq!(iii.get("points above the noise floor"), Some(0.0));
    assert!(
        iii.requirements.iter().any(|q| q
            .bound
            .contains("is at the noise floor at every T: not fitted")),
        "{iii:#?}"
    );
}

/// `x' = −x + x³ + T sin(2πt/T)`: the average `−x + x³` is stable at 0 and unstable at
/// ±1, so the exact system has a stable orbit near 0 (size `O(T²)`) and unstable ones
/// near ±1 (multiplier ≈ `e^{2T}`). A guess at offset 1 converges to the unstable one.
#[allow(clippy::type_complexity)]
fn cubic(period: f64) -> Result<PeriodicFn<impl Fn(f64, &V1) -> V1>, flapping_flight::Error> {
    Ok(PeriodicFn::new(period, move |t: f64, x: &V1| {
        V1::new(-x[0] + x[0].powi(3) + period * (2.0 * PI * t / period).sin())
    })?)
}

#[test]
fn a_saddle_orbit_away_from_the_equilibrium_is_flagged() {
    let mut s = AveragingStudy::new("user/cubic", Sweep::dyadic(3, 9).unwrap(), V1::new(0.3));
    s.guesses = vec![V1::zeros(), V1::new(1.0)];
    s.expected_order = 2.0;
    let r = run_study(&s, cubic, |t| Ok(Averaged::new(cubic(t)?)?)).unwrap();
    for p in &r.points {
        let far: Vec<_> = p.converged().filter(|g| !g.near_equilibrium).collect();
        assert_eq!(far.len(), 1, "T = {}", p.parameter);
        let g = far[0];
        assert_eq!(g.guess, vec![1.0]);
        assert!((g.distance_from_equilibrium - 1.0).abs() < 0.05, "{g:?}");
        assert!(g.unstable, "{g:?}");
        assert!(g.spectral_radius > 1.0 && g.multipliers[0].re > 1.0);
        // The point's orbit is the stable one near x*.
        let o = p.orbit_report().unwrap();
        assert!(o.spectral_radius < 1.0 && o.distance_from_equilibrium < 0.01);
    }
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(
        iii.get("unstable orbits found away from x* (saddles or repellers)"),
        Some(7.0)
    );
    assert!(iii.figures.iter().any(|f| f.name
        == "unstable orbit away from x* at T=0.125 (guess 2): distance of x0 from x*"
        && (f.value - 1.0).abs() < 0.05));
    assert_eq!(iii.verdict(), Verdict::Pass, "{iii:#?}");
}

/// With the saddle's guess alone, the saddle is the orbit nearest to x* that was found:
/// bullet iii fails (a measured unstable orbit), it does not pass.
#[test]
fn a_saddle_alone_fails_bullet_iii() {
    let mut s = AveragingStudy::new("user/cubic", Sweep::dyadic(3, 9).unwrap(), V1::new(0.3));
    s.guesses = vec![V1::new(1.0)];
    s.expected_order = 2.0;
    let r = run_study(&s, cubic, |t| Ok(Averaged::new(cubic(t)?)?)).unwrap();
    for p in &r.points {
        let g = p.converged().next().unwrap();
        assert!(g.unstable && g.near_equilibrium, "{g:?}");
    }
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(iii.verdict(), Verdict::Fail);
    assert_eq!(
        iii.get("points whose orbit nearest x* is unstable (|μ| > 1 beyond its error)"),
        Some(7.0)
    );
}

/// A trajectory of bullets i/ii that cannot be integrated still ends the study, with an
/// error that names the parameter value: `x' = x²` from 0.5 blows up at t = 2.
#[test]
fn a_failed_trajectory_names_the_parameter() {
    let bad = 2f64.powi(-5);
    let blow_up = |period: f64| {
        let q = if period == bad { 1.0 } else { 0.0 };
        PeriodicFn::new(period, move |t: f64, x: &V1| {
            V1::new(q * x[0] * x[0] + (q - 1.0) * x[0] + (1.0 - q) * (2.0 * PI * t / period).sin())
        })
    };
    let s = AveragingStudy::new("user/blow-up", Sweep::dyadic(3, 9).unwrap(), V1::new(0.5));
    let e = run_study(&s, |t| Ok(blow_up(t)?), |_| Ok(minus_x())).expect_err("x' = x² blows up");
    let m = e.to_string();
    assert!(
        m.starts_with("the exact trajectory from x0 at T = 0.03125: "),
        "{m}"
    );
}

#[test]
fn a_study_result_is_written_as_json() {
    let sweep = Sweep::dyadic(3, 9).unwrap();
    let bad = 2f64.powi(-5);
    let s = AveragingStudy::new("user/json", sweep, V1::new(0.5));
    let r = run_study(&s, |t| field(bad, t), |_| Ok(minus_x())).unwrap();
    let text = serde_json::to_string(&r).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["system"], "user/json");
    assert_eq!(v["expected_order"], 1.0);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 7);
    let p0 = &pts[0];
    assert_eq!(p0["parameter"], 0.125);
    assert_eq!(
        p0["finite_error"].as_f64().unwrap(),
        r.points[0].finite_error
    );
    let o = &p0["orbit"]["found"];
    let rep = r.points[0].orbit_report().unwrap();
    assert_eq!(o["spectral_radius"].as_f64().unwrap(), rep.spectral_radius);
    assert_eq!(
        o["multipliers"][0]["re"].as_f64().unwrap(),
        rep.multipliers[0].re
    );
    assert_eq!(
        o["multipliers"][0]["error"].as_f64().unwrap(),
        rep.multipliers[0].error.unwrap()
    );
    assert_eq!(
        p0["guesses"][1]["converged"]["guess"][0].as_f64().unwrap(),
        -0.1
    );
    let failed = &pts[2]["orbit"]["failed"];
    assert_eq!(failed["parameter"].as_f64().unwrap(), bad);
    assert_eq!(failed["cause"]["kind"], "Singular", "{failed}");
    assert!(
        failed["cause"]["message"]
            .as_str()
            .unwrap()
            .contains("singular"),
        "{failed}"
    );
    // The result reads back equal, failures and all.
    let back: flapping_flight::theorems::generic::StudyResult =
        serde_json::from_str(&text).unwrap();
    assert_eq!(back, r);
    // The study itself reads back.
    let js = serde_json::to_string(&s).unwrap();
    let back: AveragingStudy<1> = serde_json::from_str(&js).unwrap();
    assert_eq!(back.sweep, s.sweep);
    assert_eq!(back.guesses, s.guesses);
    assert_eq!(back.x0, s.x0);
    assert_eq!(back.shooting, s.shooting);
    assert_eq!(back.orbit, OrbitSearch::Shoot);
    // A vector of the wrong length, or an invalid sweep, is refused when read.
    let wrong = js.replace("\"x0\":[0.5]", "\"x0\":[0.5,1.0]");
    assert!(serde_json::from_str::<AveragingStudy<1>>(&wrong).is_err());
    let wrong = js.replace("\"values\":[0.125", "\"values\":[-0.125");
    assert_ne!(wrong, js);
    assert!(serde_json::from_str::<AveragingStudy<1>>(&wrong).is_err());
}

/// A second stable orbit, away from x*: `x' = −x(x² − 1)(x² − 4) + sin(2πt/T)` averages
/// to a field stable at 0 and ±2 (unstable at ±1). A guess at 2 finds the stable orbit
/// there: reported away from x*, not unstable, and named by bullet iii, which still
/// passes on the orbit near 0.
#[test]
fn a_stable_orbit_away_from_the_equilibrium_is_named() {
    let f = |period: f64| {
        PeriodicFn::new(period, move |t: f64, x: &V1| {
            let y = x[0];
            V1::new(-y * (y * y - 1.0) * (y * y - 4.0) + (2.0 * PI * t / period).sin())
        })
    };
    let mut s = AveragingStudy::new("user/bistable", Sweep::dyadic(3, 9).unwrap(), V1::new(0.3));
    s.guesses = vec![V1::zeros(), V1::new(2.0)];
    let r = run_study(&s, |t| Ok(f(t)?), |t| Ok(Averaged::new(f(t)?)?)).unwrap();
    for p in &r.points {
        let g = p.converged().nth(1).unwrap();
        assert!(!g.near_equilibrium && !g.unstable, "{g:?}");
        assert!((g.distance_from_equilibrium - 2.0).abs() < 0.05, "{g:?}");
        assert!(g.spectral_radius < 1.0);
    }
    let iii = r.orbit("user/iii").unwrap();
    assert_eq!(
        iii.get("orbits found away from x* (not the Lemma's orbit)"),
        Some(7.0)
    );
    assert_eq!(
        iii.get("unstable orbits found away from x* (saddles or repellers)"),
        Some(0.0)
    );
    assert!(
        iii.get("an orbit away from x* at T=0.125 (guess 2): distance of x0 from x*")
            .is_some_and(|d| (d - 2.0).abs() < 0.05)
    );
    assert_eq!(iii.verdict(), Verdict::Pass, "{iii:#?}");
}

/// The near rule's floor is the shooting's own resolution `tol·(1 + ‖x0‖∞)·‖(M − I)⁻¹‖∞`:
/// Kapitza's pendulum in momentum coordinates (`examples/controlled_system.rs`, β = 2,
/// g/l = 1, c = 0.2), whose orbit is the upright equilibrium itself, at `T = 2⁻⁹`. Its
/// multipliers are `1 − O(T)`, so the guesses ±0.1 reach x* only to about 3e-8, above
/// the size floor `10·NEAR_FLOOR = 1e-8`; before the resolution floor they were called
/// "orbits found away from x*". They are the orbit at x*.
#[test]
fn an_orbit_reached_to_the_shootings_resolution_is_near() {
    type V2 = Vector2<f64>;
    let (beta, c) = (2.0, 0.2);
    let s = AveragingStudy::new(
        "user/kapitza",
        Sweep::dyadic(7, 9).unwrap(),
        V2::new(0.3, 0.0),
    );
    let r = run_study(
        &s,
        |t| {
            Ok(PeriodicFn::new(t, move |tt: f64, x: &V2| {
                let w = (2.0 * PI * tt / t).sin();
                let (sn, cs) = x[0].sin_cos();
                let d = x[1] - beta * w * sn;
                V2::new(d, sn - c * d + beta * w * cs * d)
            })?)
        },
        |_| {
            Ok(FnField::new(move |_t: f64, x: &V2| {
                V2::new(
                    x[1],
                    x[0].sin() - c * x[1] - beta * beta / 4.0 * (2.0 * x[0]).sin(),
                )
            }))
        },
    )
    .unwrap();
    let mut worst = 0.0f64;
    for p in &r.points {
        for g in p.converged() {
            worst = worst.max(g.distance_from_equilibrium);
            assert!(g.near_equilibrium, "T = {}: {g:?}", p.parameter);
        }
    }
    println!("largest distance of a guess's orbit from x*: {worst:.2e}");
    assert!(worst > 1e-8, "the case must exercise the floor: {worst:e}");
    let iii = r.orbit("iii").unwrap();
    assert!(
        !iii.figures.iter().any(|f| f.name.contains("away")),
        "{iii:?}"
    );
    assert_eq!(iii.verdict(), Verdict::Pass);
}

/// Non-finite numbers (an infinite uniqueness bound, a NaN) are written as "inf"/"NaN"
/// and read back equal in value; a wrong text is refused.
#[test]
fn non_finite_numbers_of_a_result_round_trip() {
    let s = AveragingStudy::new("user/json-inf", Sweep::dyadic(3, 5).unwrap(), V1::new(0.5));
    let mut r = run_study(&s, |t| field(-1.0, t), |_| Ok(minus_x())).unwrap();
    let OrbitOutcome::Found(o) = &mut r.points[0].orbit else {
        panic!("an orbit")
    };
    o.uniqueness_bound = f64::INFINITY;
    r.points[1].finite_error = f64::NEG_INFINITY;
    let text = serde_json::to_string(&r).unwrap();
    assert!(text.contains("\"uniqueness_bound\":\"inf\""), "{text}");
    let back: flapping_flight::theorems::generic::StudyResult =
        serde_json::from_str(&text).unwrap();
    assert_eq!(back, r);
    r.points[2].long_error = f64::NAN;
    let text = serde_json::to_string(&r).unwrap();
    let back: flapping_flight::theorems::generic::StudyResult =
        serde_json::from_str(&text).unwrap();
    assert!(back.points[2].long_error.is_nan());
    // Inside vectors too: the orbit's state, a guess, a multiplier (was: `null`, which
    // did not read back).
    let OrbitOutcome::Found(o) = &mut r.points[0].orbit else {
        panic!("an orbit")
    };
    o.x0[0] = f64::NAN;
    o.multipliers[0].re = f64::INFINITY;
    o.multipliers[0].error = Some(f64::NAN);
    let text = serde_json::to_string(&r).unwrap();
    assert!(text.contains("\"x0\":[\"NaN\""), "{text}");
    let back: flapping_flight::theorems::generic::StudyResult =
        serde_json::from_str(&text).unwrap();
    let OrbitOutcome::Found(b) = &back.points[0].orbit else {
        panic!("an orbit")
    };
    assert!(b.x0[0].is_nan() && b.multipliers[0].re == f64::INFINITY);
    assert!(b.multipliers[0].error.is_some_and(f64::is_nan));
    assert!(
        serde_json::from_str::<flapping_flight::theorems::generic::StudyResult>(
            &text.replace("\"NaN\"", "\"infinity\"")
        )
        .is_err()
    );
}
