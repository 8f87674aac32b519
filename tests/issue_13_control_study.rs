//! Issue #13, generic Theorem 4.3.1 studies: a user's control system, parametrization and
//! feedback get the hypothesis and bullets i–iii through the code path of the thesis's
//! Example 4.3.1 (`theorems::generic::check_control_study`).
//!
//! The system (not in the thesis): `x' = u`, `y' = u² − 2y`, `u = g(v, τ) = v + a sin 2πτ`,
//! `v = h(x) = −x`. The independent argument:
//! - the averaged closed loop is, by hand (`∫₀¹ sin 2πτ dτ = 0`, `∫₀¹ sin² = ½`),
//!   `x̄' = −x̄`, `ȳ' = x̄² + a²/2 − 2ȳ`: the equilibrium `(0, a²/4)` with the triangular
//!   Jacobian `[[−1, 0], [2x̄, −2]]`, eigenvalues −1 and −2: the hypothesis holds;
//! - the exact loop's variational equation is triangular too (`δx' = −δx`,
//!   `δy' = −2u δx − 2δy`), so its Floquet multipliers are exactly `e^{−T}` and `e^{−2T}`:
//!   a stable orbit at every `T`;
//! - `x' = −x + a sin ωt` (`ω = 2π/T`) has the orbit `x_T = a(sin ωt − ω cos ωt)/(1 + ω²)`,
//!   size `→ aT/2π`, and `y_T − a²/4 ≈ −(a²/4ω) sin 2ωt`; with `a = 1` the sup of
//!   `‖(x_T, y_T − a²/4)‖` is `(1/ω)·max_c √(c(5 − c)/4)` over `c = cos² ∈ [0, 1]`, i.e.
//!   `T/2π` to leading order: an `O(T)` orbit.
//!
//! Hence all four records pass. With `v = +x` the averaged `x̄' = x̄` is unstable: refused
//! by default, and with `EquilibriumCheck::Measure` the hypothesis and bullet iii fail.

use flapping_flight::averaging::Averaged;
use flapping_flight::error::{Error, NumericsError};
use flapping_flight::evidence::{Evidence, Verdict};
use flapping_flight::model::VectorField;
use flapping_flight::model::from_fn::control_loop;
use flapping_flight::numerics::convergence::Sweep;
use flapping_flight::theorems::generic::{
    AveragingStudy, BulletIds, EquilibriumCheck, check_control_study,
    check_control_study_with_average,
};
use nalgebra::{Matrix2, Vector1, Vector2};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::f64::consts::PI;

type V1 = Vector1<f64>;
type V2 = Vector2<f64>;

/// The loop `x' = u, y' = u² − 2y`, `u = v + a sin 2πτ`, `v = gain·x`.
#[allow(clippy::type_complexity)]
fn square_loop(
    a: f64,
    gain: f64,
    period: f64,
) -> Result<impl flapping_flight::model::PeriodicField<2>, Error> {
    Ok(control_loop(
        period,
        |x: &V2, u: &V1| V2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
        move |v: &V1, tau: f64| V1::new(v[0] + a * (2.0 * PI * tau).sin()),
        move |x: &V2| V1::new(gain * x[0]),
    )?)
}

fn study(a: f64) -> AveragingStudy<2> {
    let mut s = AveragingStudy::new(
        "user/square-loop",
        Sweep::dyadic(3, 9).unwrap(),
        V2::new(0.5, 0.0),
    );
    s.equilibrium = V2::new(0.0, a * a / 4.0);
    s
}

fn no_thesis_names(records: &[Evidence]) {
    for r in records {
        assert!(r.erratum.is_none(), "{}: erratum {:?}", r.id, r.erratum);
        assert!(r.reading.is_none(), "{}: reading {:?}", r.id, r.reading);
        let text = serde_json::to_string(r).unwrap();
        for thesis in ["Example", "ex-4", "\"E1", "\"E2", "issue #"] {
            assert!(
                !text.contains(thesis),
                "{} carries {thesis:?}: {text}",
                r.id
            );
        }
        assert!(r.id.starts_with("user/square-loop/"), "{}", r.id);
    }
}

#[test]
fn a_users_control_system_passes_every_bullet_with_closed_form_multipliers() {
    let a = 1.0;
    let s = study(a);
    let ids = BulletIds::for_system(&s.system);
    let ev = check_control_study(&s, &ids, |t| {
        Ok(control_loop(
            t,
            |x: &V2, u: &V1| V2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
            move |v: &V1, tau: f64| V1::new(v[0] + a * (2.0 * PI * tau).sin()),
            |x: &V2| V1::new(-x[0]),
        )?)
    })
    .unwrap();
    let records = ev.records();
    for r in &records {
        assert_eq!(r.verdict(), Verdict::Pass, "{r:?}");
    }
    no_thesis_names(&records);
    assert_eq!(
        records.iter().map(|r| r.id.as_str()).collect::<Vec<_>>(),
        [
            "user/square-loop/averaged-equilibrium",
            "user/square-loop/finite-horizon",
            "user/square-loop/long-horizon",
            "user/square-loop/orbit",
        ]
    );
    // The hypothesis: eigenvalues −1 and −2 (max Re λ = −1).
    let abscissa = ev
        .hypothesis
        .get("max Re λ of ∂f̄/∂x(x*) over the sweep")
        .unwrap();
    assert!((abscissa + 1.0).abs() < 1e-6, "{abscissa}");
    // Multipliers e^{−T}, e^{−2T}; size → T/2π.
    for p in &ev.result.points {
        let t = p.parameter;
        let o = p.orbit_report().expect("an orbit at every T");
        let mut mods: Vec<f64> = o.multipliers.iter().map(|m| m.re.hypot(m.im)).collect();
        mods.sort_by(f64::total_cmp);
        assert!(
            (mods[0] - (-2.0 * t).exp()).abs() < 1e-9,
            "T = {t}: {mods:?}"
        );
        assert!((mods[1] - (-t).exp()).abs() < 1e-9, "T = {t}: {mods:?}");
        for m in &o.multipliers {
            assert!(m.error.is_some_and(|e| e < 1e-8), "{m:?}");
        }
        assert!(p.converged().all(|g| g.near_equilibrium), "T = {t}");
    }
    let last = ev.result.points.last().unwrap();
    let size = last.orbit_report().unwrap().amplitude / last.parameter;
    assert!(
        (size * 2.0 * PI - 1.0).abs() < 0.01,
        "size/T = {size}, closed form 1/2π"
    );
}

#[test]
fn the_quadrature_average_is_the_hand_average() {
    let a = 1.5;
    let f = square_loop(a, -1.0, 0.01).unwrap();
    let avg = Averaged::new(f).unwrap();
    for (x, y) in [(0.0, 0.0), (0.3, -0.2), (-1.0, 2.0)] {
        let q = avg.eval(0.0, &V2::new(x, y));
        let hand = V2::new(-x, x * x + a * a / 2.0 - 2.0 * y);
        assert!((q - hand).amax() < 1e-12, "{q} vs {hand}");
    }
}

#[test]
fn the_closed_form_average_gives_the_same_records() {
    let s = study(1.0);
    let ids = BulletIds::for_system(&s.system);
    let quad = check_control_study(&s, &ids, |t| {
        Ok(control_loop(
            t,
            |x: &V2, u: &V1| V2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
            |v: &V1, tau: f64| V1::new(v[0] + (2.0 * PI * tau).sin()),
            |x: &V2| V1::new(-x[0]),
        )?)
    })
    .unwrap();
    let closed = check_control_study_with_average(
        &s,
        &ids,
        |t| {
            Ok(control_loop(
                t,
                |x: &V2, u: &V1| V2::new(u[0], u[0] * u[0] - 2.0 * x[1]),
                |v: &V1, tau: f64| V1::new(v[0] + (2.0 * PI * tau).sin()),
                |x: &V2| V1::new(-x[0]),
            )?)
        },
        |_| {
            Ok(flapping_flight::model::from_fn::FnField::new(
                |_t: f64, x: &V2| V2::new(-x[0], x[0] * x[0] + 0.5 - 2.0 * x[1]),
            ))
        },
    )
    .unwrap();
    for (q, c) in quad.records().iter().zip(closed.records()) {
        assert_eq!(q.verdict(), c.verdict());
    }
    let (q, c) = (
        quad.finite_horizon.get("fitted order").unwrap(),
        closed.finite_horizon.get("fitted order").unwrap(),
    );
    assert!((q - c).abs() < 1e-6, "{q} vs {c}");
}

#[test]
fn an_unstable_feedback_is_refused_or_fails_the_hypothesis_and_the_orbit() {
    let mut s = study(1.0);
    s.sweep = Sweep::dyadic(3, 8).unwrap();
    let ids = BulletIds::for_system(&s.system);
    let e = check_control_study(&s, &ids, |t| Ok(loop_of(1.0, t)?));
    assert!(
        matches!(
            e,
            Err(Error::Numerics(NumericsError::NotStableEquilibrium { .. }))
        ),
        "{:?}",
        e.map(|_| ())
    );
    s.equilibrium_check = EquilibriumCheck::Measure;
    let ev = check_control_study(&s, &ids, |t| Ok(loop_of(1.0, t)?)).unwrap();
    assert_eq!(
        ev.hypothesis.verdict(),
        Verdict::Fail,
        "{:?}",
        ev.hypothesis
    );
    assert_eq!(ev.orbit.verdict(), Verdict::Fail, "{:?}", ev.orbit);
    // The orbit's largest multiplier is e^{T} (δx' = +δx).
    for p in &ev.result.points {
        let rho = p.orbit_report().unwrap().spectral_radius;
        assert!((rho - p.parameter.exp()).abs() < 1e-9, "{rho}");
    }
}

#[allow(clippy::type_complexity)]
fn loop_of(
    gain: f64,
    t: f64,
) -> Result<
    flapping_flight::model::closed_loop::ClosedLoop<
        flapping_flight::model::from_fn::ControlFn<fn(&V2, &V1) -> V2>,
        flapping_flight::model::from_fn::ParamFn<fn(&V1, f64) -> V1>,
        flapping_flight::model::from_fn::FeedbackFn<Box<dyn Fn(&V2) -> V1>>,
        1,
        1,
    >,
    flapping_flight::error::ModelError,
> {
    control_loop(
        t,
        (|x: &V2, u: &V1| V2::new(u[0], u[0] * u[0] - 2.0 * x[1])) as fn(&V2, &V1) -> V2,
        (|v: &V1, tau: f64| V1::new(v[0] + (2.0 * PI * tau).sin())) as fn(&V1, f64) -> V1,
        Box::new(move |x: &V2| V1::new(gain * x[0])) as Box<dyn Fn(&V2) -> V1>,
    )
}

// ---- Property tests: random linear control systems ----

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(20031213),
        failure_persistence: None,
        ..Config::default()
    }
}

/// `S Λ S⁻¹` with eigenvalues `λ1, λ2` (real) or `λ1 ± iλ2` (complex).
fn matrix(complex: bool, l1: f64, l2: f64, s1: f64, s2: f64) -> Matrix2<f64> {
    let lambda = if complex {
        Matrix2::new(l1, l2, -l2, l1)
    } else {
        Matrix2::new(l1, 0.0, 0.0, l2)
    };
    let s = Matrix2::new(1.0, s1, s2, 1.0);
    s * lambda * s.try_inverse().expect("det 1 − s1 s2 ≥ 0.64")
}

/// `x' = A x + B u`, `u = v + c sin 2πτ`, `v = kᵀx`, with `A = A_cl − B kᵀ`: the closed loop
/// is `x' = A_cl x + B c sin(2πt/T)`, whose average is `A_cl x` (∫ sin = 0).
fn linear_records(
    a_cl: Matrix2<f64>,
    b: V2,
    k: V2,
    c: f64,
    check: EquilibriumCheck,
) -> Result<Vec<Evidence>, Error> {
    let a = a_cl - b * k.transpose();
    let mut s = AveragingStudy::new(
        "user/linear-control",
        Sweep::dyadic(3, 9)?,
        V2::new(0.5, -0.3),
    );
    s.equilibrium_check = check;
    let ids = BulletIds::for_system(&s.system);
    let ev = check_control_study(&s, &ids, |t| {
        Ok(control_loop(
            t,
            move |x: &V2, u: &V1| a * x + b * u[0],
            move |v: &V1, tau: f64| V1::new(v[0] + c * (2.0 * PI * tau).sin()),
            move |x: &V2| V1::new(k.dot(x)),
        )?)
    })?;
    Ok(ev.records())
}

fn sign() -> impl Strategy<Value = f64> {
    prop_oneof![Just(-1.0), Just(1.0)]
}

proptest! {
    #![proptest_config(config(12))]

    /// A random Hurwitz closed loop `A_cl` (real parts in [−3, −0.5]): the hypothesis and
    /// every bullet pass.
    #[test]
    fn random_stable_linear_control_systems_pass(
        complex in any::<bool>(),
        l1 in -3.0f64..-0.5,
        l2 in 0.5f64..3.0,
        s1 in -0.6f64..0.6,
        s2 in -0.6f64..0.6,
        b in (0.5f64..2.0, sign(), 0.5f64..2.0, sign()),
        k in (-2.0f64..2.0, -2.0f64..2.0),
        c in 0.5f64..2.0,
    ) {
        let l2 = if complex { l2 } else { -l2 };
        let a_cl = matrix(complex, l1, l2, s1, s2);
        let b = V2::new(b.0 * b.1, b.2 * b.3);
        let records = linear_records(a_cl, b, V2::new(k.0, k.1), c, EquilibriumCheck::Require)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        for r in &records {
            prop_assert_eq!(r.verdict(), Verdict::Pass, "A_cl = {}: {:?}", a_cl, r);
        }
    }

    /// The same family with an eigenvalue of `A_cl` in the right half-plane (real part
    /// 0.3–1.5): refused by default; measured, the hypothesis and bullet iii fail.
    #[test]
    fn random_unstable_linear_control_systems_fail_at_the_orbit(
        complex in any::<bool>(),
        l1 in 0.3f64..1.5,
        l2 in -3.0f64..1.5,
        s1 in -0.6f64..0.6,
        s2 in -0.6f64..0.6,
        k in (-2.0f64..2.0, -2.0f64..2.0),
    ) {
        let a_cl = matrix(complex, l1, l2, s1, s2);
        let (b, k) = (V2::new(1.0, 0.5), V2::new(k.0, k.1));
        let refused = linear_records(a_cl, b, k, 1.0, EquilibriumCheck::Require);
        let is_refused = matches!(
            refused,
            Err(Error::Numerics(NumericsError::NotStableEquilibrium { .. }))
        );
        prop_assert!(is_refused, "A_cl = {}", a_cl);
        let records = linear_records(a_cl, b, k, 1.0, EquilibriumCheck::Measure)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(records[0].verdict(), Verdict::Fail, "hypothesis: {:?}", records[0]);
        prop_assert_eq!(records[3].verdict(), Verdict::Fail, "orbit: {:?}", records[3]);
    }
}
