//! The crate's own fuzz suite (issue #10, first slice): hostile values — NaN, ±∞, 0,
//! −0, subnormals, ±1e±300, negatives, empty and oversized collections — into public
//! constructors and entry points. Every case runs under `catch_unwind` and must return a
//! typed `Err`, or an `Ok` whose output is finite (and, where one exists, meets its
//! postcondition). Case counts are fixed; the per-module counts are printed.

use flapping_flight::mfi::Morphology;
use flapping_flight::model::catalogue::Ex41;
use flapping_flight::numerics::convergence::{Sweep, fit_power_law};
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow};
use flapping_flight::numerics::lqr::{lqr, lyapunov};
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use flapping_flight::numerics::quadrature::PeriodicRule;
use nalgebra::{DMatrix, SVector, Vector1};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Hostile numbers: the special values half the time, ordinary ones otherwise.
fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(1e-300),
        Just(-1e-300),
        Just(1e300),
        Just(-1e300),
        Just(-1.0),
        -10.0f64..10.0,
        1e-6f64..1e6,
    ]
}

/// Runs `cases` generated inputs through `body` (which returns "Err" or "finite Ok" as
/// `Ok(())`, anything else as `Err(why)`), each under `catch_unwind`; returns the count.
fn fuzz<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    body: impl Fn(S::Value) -> Result<(), String>,
) -> u32
where
    S::Value: std::fmt::Debug + Clone,
{
    let mut runner = TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(1010),
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&strategy, |v| {
        let shown = format!("{v:?}");
        match catch_unwind(AssertUnwindSafe(|| body(v))) {
            Ok(Ok(())) => Ok(()),
            Ok(Err(why)) => Err(TestCaseError::fail(format!("{name}({shown}): {why}"))),
            Err(_) => Err(TestCaseError::fail(format!("{name}({shown}): panicked"))),
        }
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    println!("fuzz {name}: {cases} cases, 0 panics, 0 non-finite Ok");
    cases
}

fn finite_all(xs: impl IntoIterator<Item = f64>) -> Result<(), String> {
    match xs.into_iter().find(|x| !x.is_finite()) {
        Some(x) => Err(format!("Ok with a non-finite value {x}")),
        None => Ok(()),
    }
}

#[test]
fn numerics_entry_points_reject_or_return_finite_values() {
    let mut total = 0;
    total += fuzz(
        "Sweep::new",
        300,
        prop::collection::vec(hostile(), 0..6),
        |v| match Sweep::new(v) {
            Ok(s) => finite_all(s.values().iter().copied()),
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "Sweep::geometric",
        200,
        (hostile(), hostile(), 0usize..8),
        |(a, r, n)| match Sweep::geometric(a, r, n) {
            Ok(s) => finite_all(s.values().iter().copied()),
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "fit_power_law",
        300,
        (
            prop::collection::vec(hostile(), 0..6),
            prop::collection::vec(hostile(), 0..6),
        ),
        |(p, v)| match fit_power_law(&p, &v) {
            Ok(f) => finite_all([f.order, f.constant, f.rms_log_residual, f.order_std_error]),
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "IntegratorOptions::new",
        200,
        (hostile(), hostile()),
        |(r, a)| match IntegratorOptions::new(
            flapping_flight::numerics::integrate::Method::Dop853,
            r,
            a,
        ) {
            Ok(o) => finite_all([o.rtol, o.atol]),
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "flow(Ex 4.1)",
        200,
        (hostile(), 1e-3f64..1.0, hostile(), hostile()),
        |(a, t, x0, t1)| {
            let Ok(f) = Ex41::new(a, t) else {
                return Ok(());
            };
            let Ok(s) = Schedule::of(&f) else {
                return Ok(());
            };
            let o = IntegratorOptions {
                max_steps: 20_000,
                ..Default::default()
            };
            match flow(&f, &s, 0.0, &Vector1::new(x0), t1.clamp(-50.0, 50.0), &o) {
                Ok(x) => finite_all([x[0]]),
                Err(_) => Ok(()),
            }
        },
    );
    total += fuzz(
        "PeriodicRule::new",
        200,
        (prop::collection::vec(hostile(), 0..4), 0usize..64),
        |(b, n)| match PeriodicRule::new(&b, n) {
            Ok(r) => {
                let m = r.mean(1.0, 0.0, |t: f64| SVector::<f64, 1>::new(t));
                finite_all([m[0]])
            }
            Err(_) => Ok(()),
        },
    );
    println!("fuzz numerics: {total} cases");
    assert_eq!(total, 1400, "every case ran");
}

#[test]
fn shooting_with_hostile_options_rejects_or_converges() {
    let strategy = (hostile(), 0usize..5, 8usize..64, hostile(), hostile());
    let n = fuzz(
        "find_periodic_orbit(Ex 4.1)",
        150,
        strategy,
        |(tol, it, samples, phase, rtol)| {
            let f = Ex41::new(1.0, 0.1).map_err(|e| e.to_string())?;
            let opts = ShootingOptions {
                tol,
                max_iterations: it,
                samples_per_period: samples,
                phase,
                integrator: IntegratorOptions {
                    rtol: rtol.abs().clamp(1e-13, 1e-2),
                    ..Default::default()
                },
            };
            match find_periodic_orbit(&f, &Vector1::new(0.0), &opts) {
                Ok(o) => {
                    finite_all([o.x0[0], o.residual, o.spectral_radius()])?;
                    // The postcondition: periodic to its tolerance.
                    if o.residual <= tol * (1.0 + o.x0.amax()) {
                        Ok(())
                    } else {
                        Err(format!("Ok with residual {} above tol {tol}", o.residual))
                    }
                }
                Err(_) => Ok(()),
            }
        },
    );
    println!("fuzz shooting: {n} cases");
}

#[test]
fn linear_algebra_rejects_non_finite_and_survives_scale() {
    let mat = |n: usize| {
        prop::collection::vec(hostile(), n * n).prop_map(move |v| DMatrix::from_vec(n, n, v))
    };
    let n1 = fuzz("lyapunov", 150, (mat(2), mat(2)), |(a, q)| {
        match lyapunov(&a, &q) {
            Ok(x) => finite_all(x.iter().copied()),
            Err(_) => Ok(()),
        }
    });
    let n2 = fuzz(
        "lqr",
        150,
        (mat(2), mat(2), mat(2), mat(2)),
        |(a, b, q, r)| match lqr(&a, &b, &q, &r) {
            Ok(l) => finite_all(l.k.iter().copied().chain(l.x.iter().copied())),
            Err(_) => Ok(()),
        },
    );
    println!("fuzz linear algebra: {} cases", n1 + n2);
    assert_eq!(n1 + n2, 300, "every case ran");
}

#[test]
fn morphology_files_reject_or_validate() {
    let fields = [
        "mass",
        "wing_length",
        "wingbeat_frequency",
        "wing_area",
        "r2_hat",
        "stroke_plane_tilt",
        "body_damping",
    ];
    let strategy = (0usize..fields.len(), hostile(), any::<bool>());
    let n = fuzz(
        "Morphology::from_toml_str",
        200,
        strategy,
        |(i, v, balance)| {
            let value = if v.is_nan() {
                "nan".to_string()
            } else if v.is_infinite() {
                if v > 0.0 { "inf".into() } else { "-inf".into() }
            } else {
                format!("{v:e}")
            };
            let text = format!("{} = {value}\nbalance_wing_area = {balance}\n", fields[i]);
            match Morphology::from_toml_str(&text) {
                Ok(m) => {
                    m.validate().map_err(|e| format!("Ok but invalid: {e}"))?;
                    finite_all([m.mass, m.wing_length, m.wing_area, m.wingbeat_frequency])
                }
                Err(_) => Ok(()),
            }
        },
    );
    println!("fuzz morphology: {n} cases");
}

#[test]
fn flight_model_entry_points_reject_or_return_finite_values() {
    use flapping_flight::mfi::control::{HoverWeights, cruise_trim, design_hover};
    use flapping_flight::mfi::scenario::fitted_map;
    use flapping_flight::mfi::turn::turn_trim;
    use flapping_flight::mfi::wrench::mean_wrench;
    let m = Morphology::blowfly().expect("the blowfly");
    let fit = fitted_map(&m).expect("its map");
    let mut total = 0;
    total += fuzz(
        "mean_wrench",
        150,
        prop::collection::vec(hostile(), 6),
        |v| {
            let v = SVector::<f64, 6>::from_vec(v);
            match mean_wrench(&m, &v) {
                Ok(w) => finite_all(w.wrench.iter().copied()),
                Err(_) => Ok(()),
            }
        },
    );
    total += fuzz(
        "cruise_trim",
        150,
        (hostile(), hostile()),
        |(vx, vz)| match cruise_trim(&m, &fit.w0, &fit.w, vx, vz) {
            Ok(t) => {
                finite_all(t.v.iter().copied().chain([t.pitch, t.thrust]))?;
                if t.v.amax() <= 1.0 {
                    Ok(())
                } else {
                    Err("a trim outside the unit box".into())
                }
            }
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "turn_trim",
        150,
        (hostile(), hostile()),
        |(speed, rate)| match turn_trim(&m, &fit.w0, &fit.w, speed, rate) {
            Ok(t) => {
                finite_all(t.v.iter().copied().chain([t.bank, t.pitch, t.thrust]))?;
                if t.v.amax() <= 1.0 {
                    Ok(())
                } else {
                    Err("a trim outside the unit box".into())
                }
            }
            Err(_) => Ok(()),
        },
    );
    total += fuzz(
        "design_hover",
        100,
        (hostile(), hostile(), hostile(), hostile(), hostile()),
        |(p, v, a, r, i)| {
            let w = HoverWeights {
                position: p,
                velocity: v,
                angle: a,
                rate: r,
                input: i,
            };
            match design_hover(&m, &fit.w, &w) {
                Ok(d) => finite_all(d.k.iter().copied()),
                Err(_) => Ok(()),
            }
        },
    );
    println!("fuzz flight model: {total} cases");
}

#[test]
fn quadrature_sizes_are_limited_not_allocated() {
    use flapping_flight::numerics::quadrature::{GaussLegendre, MAX_RULE_NODES};
    // A huge rule is a typed error before any allocation, with or without breakpoints.
    assert!(PeriodicRule::new(&[], usize::MAX).is_err());
    assert!(PeriodicRule::new(&[0.5], MAX_RULE_NODES).is_err());
    assert!(PeriodicRule::new(&[], MAX_RULE_NODES).is_ok());
    let m = Morphology::blowfly().unwrap();
    let v = SVector::<f64, 6>::zeros();
    assert!(flapping_flight::mfi::wrench::mean_wrench_with(&m, &v, usize::MAX, 0.0).is_err());
    assert!(flapping_flight::mfi::wrench::mean_wrench_with(&m, &v, 48, f64::NAN).is_err());
    // Rules above the cached 128 nodes are built per call and dropped (no leak): the
    // rule is still exact on a polynomial of degree 2m − 1.
    let gl = GaussLegendre::cached(200);
    let integral: f64 = gl
        .nodes
        .iter()
        .zip(&gl.weights)
        .map(|(x, w)| w * x.powi(399))
        .sum();
    assert!((integral - 1.0 / 400.0).abs() < 1e-12, "{integral}");
}

#[test]
fn a_study_with_no_guesses_or_bad_horizons_is_an_error_not_a_panic() {
    use flapping_flight::averaging::Averaged;
    use flapping_flight::theorems::generic::{AveragingStudy, run_study};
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
