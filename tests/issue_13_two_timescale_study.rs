//! Issue #13, generic two-timescale studies (Lemma 4.4.1): a user's slow system, fast
//! linear actuator and feedback get the hypothesis, the orbit's sizes at each `ε` and its
//! stability (`theorems::generic::check_two_timescale_study`).
//!
//! The system (not in the thesis): `x₁' = −x₁ + z² − ½`, `x₂' = x₁ − x₂`,
//! `εz' = −z + v·√(1 + (εω)²)·sin ωt` (`ω = 2π/T`), `v = l(x) = 1 − x₁`. The independent
//! argument:
//! - the fast steady state is `h_T(v, t) = v sin(ωt − φ)`, `φ = atan(εω)` (substitute:
//!   `εh' + h = v sin(ωt − φ) + εωv cos(ωt − φ) = v√(1 + (εω)²) sin ωt`);
//! - so `f̄(x) = (−x₁ + (1 − x₁)²/2 − ½, x₁ − x₂) = (−2x₁ + x₁²/2, x₁ − x₂)`: `x* = 0`, the
//!   Jacobian `[[−2, 0], [1, −1]]`, eigenvalues −2 and −1: the hypothesis holds;
//! - `p̄(0, 0)` (Lemma 4.4.1) is the mean of `∂h/∂v · l′ · f₁(0, h) = −sin(·)(sin²(·) − ½)`,
//!   odd in the sine: 0, so both sizes are `O(T)` at each `ε`;
//! - the slow orbit is driven by `h² − ½ = −½ cos 2(ωt − φ)`: `x₁` oscillates with
//!   amplitude `≈ 1/(4ω) = T/8π`, `O(T)`.

use flapping_flight::error::{Error, NumericsError};
use flapping_flight::evidence::Verdict;
use flapping_flight::model::VectorField;
use flapping_flight::numerics::convergence::Sweep;
use flapping_flight::numerics::periodic_orbit::ShootingOptions;
use flapping_flight::theorems::generic::two_timescale::AveragedSlow;
use flapping_flight::theorems::generic::{FastSlow, TwoTimescaleStudy, check_two_timescale_study};
use nalgebra::{SMatrix, Vector1, Vector2};
use std::f64::consts::PI;

type V1 = Vector1<f64>;
type V2 = Vector2<f64>;

#[allow(clippy::type_complexity)]
fn system(
    eps: f64,
    t: f64,
    sign: f64,
) -> Result<
    FastSlow<2, 1, 1, impl Fn(&V2, &V1) -> V2, impl Fn(&V1, f64) -> V1, impl Fn(&V2) -> V1>,
    Error,
> {
    let w = 2.0 * PI / t;
    let gain = (1.0 + (eps * w).powi(2)).sqrt();
    Ok(FastSlow::new(
        move |x: &V2, z: &V1| V2::new(sign * x[0] + z[0] * z[0] - 0.5, x[0] - x[1]),
        SMatrix::<f64, 1, 1>::new(-1.0),
        move |v: &V1, s: f64| V1::new(v[0] * gain * (w * s).sin()),
        |x: &V2| V1::new(1.0 - x[0]),
        eps,
        t,
    )?)
}

#[test]
fn a_users_fast_slow_system_passes_lemma_4_4_1() {
    // The sizes are O(T) for T well below the fast system's crossover εω ≈ 1 (T ≈ 2πε):
    // at ε = 0.01 a sweep from T = 1/8 straddles it (local slopes 1.41, 0.94, 0.64, 0.91,
    // …: not a clean power law, and the record says so), so ε ≥ 0.05 with T ≤ 1/16.
    let s = TwoTimescaleStudy::<2>::new(
        "user/actuated",
        vec![0.05, 0.2],
        Sweep::dyadic(4, 10).unwrap(),
    );
    let ev =
        check_two_timescale_study::<2, 1, 1, 3, _, _, _>(&s, |e, t| system(e, t, -1.0)).unwrap();
    let records = ev.records();
    assert_eq!(records.len(), 6);
    for r in &records {
        assert_eq!(r.verdict(), Verdict::Pass, "{r:?}");
        assert!(r.erratum.is_none() && r.reading.is_none());
        assert!(r.id.starts_with("user/actuated/"), "{}", r.id);
        let text = serde_json::to_string(r).unwrap();
        assert!(
            !text.contains("Example") && !text.contains("ex-4"),
            "{text}"
        );
    }
    let abscissa = ev
        .hypothesis
        .get("max Re λ of ∂f̄/∂x(x*) over the sweep")
        .unwrap();
    assert!((abscissa + 1.0).abs() < 1e-4, "{abscissa}");
    // The slow orbit's size → T/8π (x₁'s amplitude; x₂ is a further low-pass).
    for p in ev.points.iter().filter(|p| p.period == 2f64.powi(-10)) {
        let k = p.slow_size / p.period * 8.0 * PI;
        assert!((k - 1.0).abs() < 0.05, "ε = {}: size·8π/T = {k}", p.eps);
    }
}

#[test]
fn the_averaged_slow_field_and_the_steady_state_are_the_closed_forms() {
    let (eps, t) = (0.05, 0.02);
    let sys = system(eps, t, -1.0).unwrap();
    let sh = ShootingOptions::default();
    let h = sys.steady_state_at(&V2::new(0.3, 0.0), &sh).unwrap();
    let (w, phi) = (2.0 * PI / t, (eps * 2.0 * PI / t).atan());
    for (s, z) in h.times.iter().zip(&h.samples) {
        let closed = 0.7 * (w * s - phi).sin();
        assert!((z[0] - closed).abs() < 1e-8, "{} vs {closed}", z[0]);
    }
    let avg = AveragedSlow {
        system: &sys,
        shooting: sh,
    };
    for (a, b) in [(0.0, 0.0), (0.3, -0.2), (-0.5, 1.0)] {
        let q = avg.eval(0.0, &V2::new(a, b));
        let hand = V2::new(-2.0 * a + a * a / 2.0, a - b);
        assert!((q - hand).amax() < 1e-8, "{q} vs {hand}");
    }
}

#[test]
fn an_unstable_slow_system_fails_the_hypothesis_and_the_stability() {
    // x₁' = 3x₁ + z² − ½: f̄₁ = 3x₁ + (1 − x₁)²/2 − ½ = 2x₁ + x₁²/2, slope +2 at 0.
    let s = TwoTimescaleStudy::<2>::new(
        "user/actuated-unstable",
        vec![0.05],
        Sweep::dyadic(3, 9).unwrap(),
    );
    let ev =
        check_two_timescale_study::<2, 1, 1, 3, _, _, _>(&s, |e, t| system(e, t, 3.0)).unwrap();
    assert_eq!(
        ev.hypothesis.verdict(),
        Verdict::Fail,
        "{:?}",
        ev.hypothesis
    );
    assert_eq!(ev.stability.verdict(), Verdict::Fail, "{:?}", ev.stability);
}

#[test]
fn a_wrong_full_dimension_and_an_empty_eps_grid_are_typed_errors() {
    let s = TwoTimescaleStudy::<2>::new("user/x", vec![0.05], Sweep::dyadic(3, 5).unwrap());
    let e = check_two_timescale_study::<2, 1, 1, 4, _, _, _>(&s, |e, t| system(e, t, -1.0));
    assert!(
        matches!(
            e,
            Err(Error::Numerics(NumericsError::InvalidArgument { .. }))
        ),
        "{:?}",
        e.map(|_| ())
    );
    let mut s = s;
    s.eps.clear();
    let e = check_two_timescale_study::<2, 1, 1, 3, _, _, _>(&s, |e, t| system(e, t, -1.0));
    assert!(
        matches!(e, Err(Error::Numerics(NumericsError::TooFewPoints { .. }))),
        "{:?}",
        e.map(|_| ())
    );
}

/// The hypothesis record's error bar on max Re λ covers its real error. `f̄` here is
/// computed (the fast steady state shot at every evaluation), so its Jacobian carries
/// the shooting's noise over the difference step; the bar is the larger of the round-off
/// floor 1e-9·‖J‖∞ and the abscissa's change at 8× the step, and the exact value −1 (the
/// hand Jacobian's) must lie within it. Measured: error 6e-15, bar 2e-9 (the floor: this
/// fast system is linear, and its steady state is shot to round-off).
#[test]
fn the_hypothesis_error_bar_covers_the_computed_fields_error() {
    let s = TwoTimescaleStudy::<2>::new(
        "user/actuated-bar",
        vec![0.05],
        Sweep::dyadic(4, 6).unwrap(),
    );
    let ev =
        check_two_timescale_study::<2, 1, 1, 3, _, _, _>(&s, |e, t| system(e, t, -1.0)).unwrap();
    let r = ev
        .hypothesis
        .requirements
        .iter()
        .find(|r| r.bound.contains("Re λ < 0"))
        .unwrap();
    let (bar, _) = r.error.clone().unwrap();
    let abscissa = ev
        .hypothesis
        .get("max Re λ of ∂f̄/∂x(x*) over the sweep")
        .unwrap();
    assert!(
        (abscissa + 1.0).abs() <= bar,
        "max Re λ = {abscissa}, bar {bar}: the bar misses the error {}",
        (abscissa + 1.0).abs()
    );
    assert!(bar < 1e-2, "a bar of {bar} hides nothing useful");
    eprintln!(
        "hypothesis: max Re λ = {abscissa}, error {} , bar {bar}",
        (abscissa + 1.0).abs()
    );
}

// Theorem 4.4.1 on a user's system (not in the thesis): x' = −2x + y,
// εy' = −y + ε(c + x²). The equilibrium is y = 2x with εx² − 2x + εc = 0, so
// x* = (1 − √(1 − ε²c))/ε = εc/2 + O(ε³) and ‖(x*, y*)‖ = √5·x* ≈ (√5/2)·c·ε: O(ε), and
// (0, 0) for c = 0. The Jacobian [[−2, 1], [2x*, −1/ε]] has trace < 0 and determinant
// 2/ε − 2x* > 0: stable. For ε²c > 1 there is no equilibrium at all (ε beyond ε*).
mod singular {
    use super::*;
    use flapping_flight::theorems::generic::{Perturbed, SingularStudy, check_singular_study};

    #[allow(clippy::type_complexity)]
    fn perturbed(
        a: f64,
        c: f64,
    ) -> Perturbed<1, 1, impl Fn(&V1, &V1) -> V1, impl Fn(&V1, &V1) -> V1> {
        Perturbed {
            slow: move |x: &V1, y: &V1| V1::new(a * x[0] + y[0]),
            fast_matrix: SMatrix::<f64, 1, 1>::new(-1.0),
            perturbation: move |x: &V1, _y: &V1| V1::new(c + x[0] * x[0]),
        }
    }

    #[test]
    fn the_equilibrium_moves_by_o_eps_and_is_stable() {
        let s = SingularStudy::<2>::new("user/singular", Sweep::dyadic(3, 10).unwrap());
        let ev = check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 1.0)).unwrap();
        for r in ev.records() {
            assert_eq!(r.verdict(), Verdict::Pass, "{r:?}");
            assert!(r.id.starts_with("user/singular/"), "{}", r.id);
            assert!(r.erratum.is_none() && r.reading.is_none());
        }
        for p in &ev.points {
            let x = (1.0 - (1.0f64 - p.eps * p.eps).sqrt()) / p.eps;
            let closed = 5f64.sqrt() * x;
            assert!(
                (p.size - closed).abs() < 1e-12,
                "ε = {}: {} vs {closed}",
                p.eps,
                p.size
            );
            assert!(p.guesses.iter().all(|g| g.is_ok()));
        }
        let order = ev.size.get("fitted order").unwrap();
        assert!((order - 1.0).abs() < 0.01, "{order}");
    }

    #[test]
    fn with_p_zero_at_the_origin_the_equilibrium_is_the_origin() {
        let s = SingularStudy::<2>::new("user/singular-zero", Sweep::dyadic(3, 10).unwrap());
        let ev = check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 0.0)).unwrap();
        assert_eq!(ev.size.verdict(), Verdict::Pass, "{:?}", ev.size);
        // The origin is an equilibrium by construction: its size test is a demonstration.
        assert_eq!(
            ev.size.requirements[0].kind,
            flapping_flight::evidence::Kind::Demonstration
        );
        assert_eq!(ev.stability.verdict(), Verdict::Pass, "{:?}", ev.stability);
        // Newton from 0.05 came back to the origin.
        for p in &ev.points {
            assert!(p.size < 1e-10, "{}", p.size);
        }
    }

    #[test]
    fn an_unstable_slow_system_fails_the_hypothesis_and_the_stability() {
        // x' = +x + y: A_x = 1. The equilibrium y = −x, −y + ε(1 + x²) = 0 exists, and the
        // Jacobian [[1, 1], [2x, −1/ε]] has determinant −1/ε − 2x < 0: a saddle.
        let s = SingularStudy::<2>::new("user/singular-unstable", Sweep::dyadic(3, 10).unwrap());
        let ev = check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(1.0, 1.0)).unwrap();
        assert_eq!(
            ev.hypotheses.verdict(),
            Verdict::Fail,
            "{:?}",
            ev.hypotheses
        );
        assert_eq!(ev.stability.verdict(), Verdict::Fail, "{:?}", ev.stability);
    }

    #[test]
    fn beyond_eps_star_no_equilibrium_is_a_points_failure_not_an_error() {
        // c = 2: no equilibrium for ε > 1/√2; the sweep starts at ε = 1.
        let s = SingularStudy::<2>::new("user/singular-far", Sweep::dyadic(0, 8).unwrap());
        let ev = check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 2.0)).unwrap();
        let first = &ev.points[0];
        assert!(first.equilibrium.is_none() && first.size.is_nan());
        assert!(first.guesses.iter().all(|g| g.is_err()));
        assert!(ev.points[1..].iter().all(|p| p.equilibrium.is_some()));
        assert_eq!(ev.stability.verdict(), Verdict::Fail, "{:?}", ev.stability);
    }

    #[test]
    fn bad_studies_are_typed_errors() {
        let mut s = SingularStudy::<2>::new("user/singular-bad", Sweep::dyadic(3, 6).unwrap());
        s.guesses.clear();
        assert!(check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 1.0)).is_err());
        let mut s = SingularStudy::<2>::new("user/singular-bad", Sweep::dyadic(3, 6).unwrap());
        s.guesses[0][1] = f64::NAN;
        assert!(check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 1.0)).is_err());
        let mut s = SingularStudy::<2>::new("user/singular-bad", Sweep::dyadic(3, 6).unwrap());
        s.newton_tolerance = 0.0;
        assert!(check_singular_study::<1, 1, 2, _, _>(&s, &perturbed(-2.0, 1.0)).is_err());
        // D ≠ N + K.
        let s = SingularStudy::<3>::new("user/singular-bad", Sweep::dyadic(3, 6).unwrap());
        assert!(check_singular_study::<1, 1, 3, _, _>(&s, &perturbed(-2.0, 1.0)).is_err());
    }
}
