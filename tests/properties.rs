//! Property tests of the numerical core and the chapter-4 models.
//!
//! Every property runs a fixed number of cases from a fixed seed, so `cargo test`
//! is fast and gives the same numbers on every run.

use flapping_flight::averaging::Averaged;
use flapping_flight::model::catalogue::{
    Ex41, Ex421, Ex433Law, Ex433Switched, Ex441, Ex442, Pwm, SawtoothStroke, SineStroke,
};
use flapping_flight::model::from_fn::{FnField, PeriodicFn};
use flapping_flight::model::{PeriodicField, VectorField};
use flapping_flight::numerics::convergence::{Sweep, fit_power_law};
use flapping_flight::numerics::filippov::{Side, SwitchedField};
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow};
use flapping_flight::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use flapping_flight::numerics::quadrature::{GaussLegendre, periodic_mean};
use flapping_flight::numerics::roots::real_cubic_roots;
use nalgebra::{Vector1, Vector2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(20031201),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(32))]

    /// Averaging a field that does not depend on t returns it (to round-off).
    #[test]
    fn averaging_a_time_independent_field_returns_it(a in -3.0f64..3.0, b in -3.0f64..3.0, x in -2.0f64..2.0, y in -2.0f64..2.0, period in 1e-3f64..10.0) {
        let f = PeriodicFn::new(period, move |_t: f64, s: &Vector2<f64>| Vector2::new(a * s[0] + s[1] * s[1], b * s[0].sin())).unwrap();
        let g = |s: &Vector2<f64>| Vector2::new(a * s[0] + s[1] * s[1], b * s[0].sin());
        let avg = Averaged::new(f).unwrap();
        let s = Vector2::new(x, y);
        prop_assert!((avg.eval(0.0, &s) - g(&s)).amax() <= 1e-13 * (1.0 + g(&s).amax()));
    }

    /// The mean over a period does not depend on where the period starts.
    #[test]
    fn periodic_mean_is_invariant_to_the_start(t0 in -5.0f64..5.0, c in 0.1f64..3.0) {
        let period = 0.7;
        let f = |t: f64| Vector1::new((2.0 * std::f64::consts::PI * t / period).cos().powi(2) * c + (t / period * std::f64::consts::TAU).sin().exp());
        let (m0, _) = periodic_mean(f, period, 0.0, &[], 1e-13).unwrap();
        let (m1, _) = periodic_mean(f, period, t0, &[], 1e-13).unwrap();
        prop_assert!((m0 - m1).amax() <= 1e-12 * (1.0 + m0.amax()));
    }

    /// The orbit found from any guess in the basin is periodic to tolerance and is the same orbit.
    #[test]
    fn orbit_is_periodic_from_random_guesses(guess in -0.9f64..0.9, k in 3i32..8) {
        let t = 2f64.powi(-k);
        let f = Ex421::new(t).unwrap();
        let opts = ShootingOptions::default();
        let orbit = find_periodic_orbit(&f, &Vector1::new(guess), &opts).unwrap();
        let x1 = flow(&f, &Schedule::of(&f).unwrap(), 0.0, &orbit.x0, f.period(), &IntegratorOptions::default()).unwrap();
        prop_assert!((x1 - orbit.x0).amax() <= 1e-9);
        let reference = find_periodic_orbit(&f, &Vector1::zeros(), &opts).unwrap();
        prop_assert!((reference.x0 - orbit.x0).amax() <= 1e-9);
        prop_assert!(orbit.spectral_radius() < 1.0);
    }

    /// The order fit recovers p from synthetic k·T^p data with 2 % multiplicative noise.
    #[test]
    fn order_fit_recovers_the_exponent(p in 0.3f64..3.0, k in 0.01f64..100.0, noise in proptest::collection::vec(-0.02f64..0.02, 8)) {
        let sweep = Sweep::dyadic(1, 8).unwrap();
        let e: Vec<f64> = sweep.values().iter().zip(&noise).map(|(t, n)| k * t.powf(p) * (1.0 + n)).collect();
        let fit = fit_power_law(sweep.values(), &e).unwrap();
        // |Δp| ≤ max noise spread / ln(span) = 0.04/ln 128 < 0.01.
        prop_assert!((fit.order - p).abs() <= 0.01, "p = {p}, fitted {}", fit.order);
        prop_assert!(fit.rms_log_residual <= 0.025);
        prop_assert!((fit.constant / k - 1.0).abs() <= 0.05);
    }

    /// Every constructor rejects NaN, infinite and non-positive periods with an error.
    #[test]
    fn constructors_reject_bad_periods(bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(0.0), -10.0f64..0.0]) {
        prop_assert!(Ex41::new(1.0, bad).is_err());
        prop_assert!(Ex421::new(bad).is_err());
        prop_assert!(SineStroke::new(bad).is_err());
        prop_assert!(SawtoothStroke::new(bad).is_err());
        prop_assert!(Pwm::new(bad, 0.75).is_err());
        prop_assert!(Ex441::new(bad, 0.1).is_err());
        prop_assert!(Ex441::new(0.1, bad).is_err());
        prop_assert!(Ex442::at_resonance(bad, 1.0, 1.0).is_err());
        prop_assert!(PeriodicFn::new(bad, |_t: f64, x: &Vector1<f64>| *x).is_err());
        prop_assert!(Schedule::periodic(bad, &[]).is_err());
        prop_assert!(periodic_mean(|_t| Vector1::new(1.0), bad, 0.0, &[], 1e-12).is_err());
        prop_assert!(Sweep::new(vec![1.0, bad, 0.25]).is_err());
    }

    /// φ ∘ φ⁻¹ = id for the PWM map (4.22)–(4.23), for every real preimage.
    #[test]
    fn pwm_inverse_is_a_right_inverse(v1 in -2.0f64..2.0, v2 in -2.0f64..2.0, duty in 0.55f64..0.95) {
        let pwm = Pwm::new(0.1, duty).unwrap();
        let big = Vector2::new(v1, v2);
        let pre = pwm.preimages(&big);
        prop_assert!(!pre.is_empty() && pre.len() <= 3);
        for p in pre {
            prop_assert!((pwm.phi(&p) - big).amax() <= 1e-10 * (1.0 + big.amax()));
        }
        prop_assert!((pwm.phi(&pwm.inverse(&big)) - big).amax() <= 1e-10 * (1.0 + big.amax()));
    }

    /// The switched view of Example 4.3.3's loop ([`Ex433Switched`]) is `Pwm::inverse`:
    /// off the folds, the side of ψ = (V₂ − V₁³)(V₂ − 4V₁³) picks the same preimage
    /// (the middle root where ψ < 0, the only root where ψ > 0).
    #[test]
    fn the_switched_view_is_pwm_inverse_off_the_folds(x in -2.0f64..2.0, y in -4.0f64..4.0, t in 0.0f64..1.0) {
        let law = Ex433Law::Track;
        let f = Ex433Switched::new(0.1, law).unwrap();
        let psi = f.switching(t, &Vector2::new(x, y));
        prop_assume!(psi.abs() > 1e-9);
        let side = if psi > 0.0 { Side::Positive } else { Side::Negative };
        let want = f.plain().eval(t, &Vector2::new(x, y));
        let got = f.side_field(t, &Vector2::new(x, y), side);
        prop_assert!((got - want).amax() <= 1e-9 * (1.0 + want.amax()), "{got:?} vs {want:?}");
    }

    /// Real roots of a cubic with known roots are all found.
    #[test]
    fn cubic_roots_are_found(a in -3.0f64..3.0, b in -3.0f64..3.0, c in -3.0f64..3.0, lead in 0.5f64..4.0) {
        prop_assume!((a - b).abs() > 1e-3 && (b - c).abs() > 1e-3 && (a - c).abs() > 1e-3);
        let (c2, c1, c0) = (-lead * (a + b + c), lead * (a * b + b * c + a * c), -lead * a * b * c);
        let r = real_cubic_roots(lead, c2, c1, c0);
        prop_assert_eq!(r.len(), 3);
        let mut want = [a, b, c];
        want.sort_by(f64::total_cmp);
        for (x, y) in r.iter().zip(want) {
            prop_assert!((x - y).abs() <= 1e-8);
        }
    }
}

proptest! {
    #![proptest_config(config(16))]

    /// A constant field integrates exactly across switching times (the schedule costs no accuracy).
    #[test]
    fn schedule_splitting_is_exact_for_piecewise_constant_fields(t_end in 0.01f64..3.0, duty in 0.1f64..0.9) {
        let period = 0.05;
        let f = PeriodicFn::new(period, move |t: f64, _x: &Vector1<f64>| {
            Vector1::new(if (t / period).rem_euclid(1.0) < duty { 1.0 } else { -1.0 })
        }).unwrap().with_breakpoints(&[duty]).unwrap();
        let x = flow(&f, &Schedule::of(&f).unwrap(), 0.0, &Vector1::zeros(), t_end, &IntegratorOptions::default()).unwrap();
        let full = (t_end / period).floor();
        let rest = t_end - full * period;
        let exact = full * period * (2.0 * duty - 1.0) + rest.min(duty * period) - (rest - duty * period).max(0.0);
        prop_assert!((x[0] - exact).abs() <= 1e-12);
    }
}

#[test]
fn gauss_legendre_integrates_polynomials_exactly() {
    for m in 1..20 {
        let gl = GaussLegendre::new(m).unwrap();
        for deg in 0..(2 * m) {
            let q: f64 = gl
                .nodes
                .iter()
                .zip(&gl.weights)
                .map(|(x, w)| w * x.powi(deg as i32))
                .sum();
            approx::assert_relative_eq!(q, 1.0 / (deg as f64 + 1.0), max_relative = 1e-13);
        }
    }
}

#[test]
fn integrator_reports_non_finite_right_hand_sides() {
    let f = FnField::new(|t: f64, _x: &Vector1<f64>| {
        Vector1::new(if t > 0.5 { f64::NAN } else { 1.0 })
    });
    let e = flow(
        &f,
        &Schedule::none(),
        0.0,
        &Vector1::zeros(),
        1.0,
        &IntegratorOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            flapping_flight::NumericsError::Integration {
                kind: flapping_flight::error::IntegrationFailure::NonFinite,
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn integrator_reports_blow_up_with_its_time() {
    // x' = x², x(0) = 1 blows up at t = 1.
    let f = FnField::new(|_t: f64, x: &Vector1<f64>| Vector1::new(x[0] * x[0]));
    let e = flow(
        &f,
        &Schedule::none(),
        0.0,
        &Vector1::new(1.0),
        2.0,
        &IntegratorOptions::default(),
    )
    .unwrap_err();
    match e {
        flapping_flight::NumericsError::Integration { t, .. } => {
            assert!((t - 1.0).abs() < 1e-3, "failed at {t}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn newton_reports_non_convergence_with_its_residual() {
    // x' = 1 + x² − cos(2πt/T)·0: no periodic orbit (the flow only increases).
    let f = PeriodicFn::new(0.1, |_t: f64, x: &Vector1<f64>| {
        Vector1::new(1.0 + 0.1 * x[0] * x[0])
    })
    .unwrap();
    let e = find_periodic_orbit(&f, &Vector1::zeros(), &ShootingOptions::default()).unwrap_err();
    assert!(
        matches!(
            e,
            flapping_flight::NumericsError::NewtonDidNotConverge { .. }
                | flapping_flight::NumericsError::Singular { .. }
        ),
        "{e:?}"
    );
}

#[test]
fn sweeps_need_three_points_and_fits_need_positive_values() {
    assert!(matches!(
        Sweep::new(vec![1.0, 0.5]),
        Err(flapping_flight::NumericsError::TooFewPoints {
            need: 3,
            got: 2,
            ..
        })
    ));
    assert!(fit_power_law(&[1.0, 0.5, 0.25], &[1.0, 0.0, 0.1]).is_err());
    assert!(fit_power_law(&[1.0, 0.5, 0.25], &[1.0, f64::NAN, 0.1]).is_err());
    assert!(
        IntegratorOptions::new(flapping_flight::numerics::Method::Dop853, -1.0, 1e-12).is_err()
    );
    assert!(Pwm::new(0.1, 0.5).is_err());
}

#[test]
fn dopri5_and_dop853_agree_on_a_forced_system() {
    use flapping_flight::numerics::Method;
    let f = Ex41::new(1.0, 0.05).unwrap();
    let s = Schedule::of(&f).unwrap();
    let a = flow(
        &f,
        &s,
        0.0,
        &Vector1::new(1.0),
        3.0,
        &IntegratorOptions::new(Method::Dop853, 1e-11, 1e-13).unwrap(),
    )
    .unwrap();
    let b = flow(
        &f,
        &s,
        0.0,
        &Vector1::new(1.0),
        3.0,
        &IntegratorOptions::new(Method::Dopri5, 1e-11, 1e-13).unwrap(),
    )
    .unwrap();
    let exact = f.solution(3.0, 1.0);
    // ~10³ steps at rtol 1e-11: global errors ~1e-8 at most.
    approx::assert_abs_diff_eq!(a[0], exact, epsilon = 1e-8);
    approx::assert_abs_diff_eq!(b[0], exact, epsilon = 1e-8);
}
