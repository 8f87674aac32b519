//! Invariants of the flight model over random kinematics and states (fixed seed).

use flapping_flight::mfi::Morphology;
use flapping_flight::mfi::aero::{Side, wing_force_at_rest, wing_force_vector};
use flapping_flight::mfi::body::{euler_to_body_rate, rotation, vee};
use flapping_flight::mfi::kinematics::{WingParams, WingState, split, wing_state};
use flapping_flight::mfi::wrench::{kinks, mean_wrench, mean_wrench_with, wrench_at};
use nalgebra::{Matrix3, SVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(150),
        failure_persistence: None,
        ..Config::default()
    }
}

fn v6() -> impl Strategy<Value = SVector<f64, 6>> {
    proptest::array::uniform6(-1.0f64..1.0).prop_map(SVector::from)
}

/// Mean wrenches are compared at 1e-9 of the unit (f₀ for forces, τ₀ for torques):
/// the quadrature converges to 1e-12 (eq-5.7/convergence).
fn close(m: &Morphology, a: &SVector<f64, 6>, b: &SVector<f64, 6>) -> bool {
    (0..6).all(|i| (a[i] - b[i]).abs() <= 1e-9 * if i < 3 { m.f0() } else { m.tau0() })
}

proptest! {
    #![proptest_config(config(24))]

    /// Mirror-symmetric wing motion: zero mean lateral force, roll torque and yaw torque.
    #[test]
    fn symmetric_wings_give_no_lateral_force_roll_or_yaw(g in -1.0f64..1.0, b in -1.0f64..1.0, r in -1.0f64..1.0) {
        let m = Morphology::blowfly().unwrap();
        let w = mean_wrench(&m, &SVector::from([g, g, b, b, r, r])).unwrap().wrench;
        prop_assert!(w[1].abs() <= 1e-12 * m.f0() && w[3].abs() <= 1e-12 * m.tau0() && w[5].abs() <= 1e-12 * m.tau0(), "{w:?}");
    }

    /// Swapping the wings mirrors the wrench: f_y, τ_x, τ_z change sign.
    #[test]
    fn swapping_the_wings_mirrors_the_wrench(v in v6()) {
        let m = Morphology::blowfly().unwrap();
        let s = SVector::from([v[1], v[0], v[3], v[2], v[5], v[4]]);
        let (a, b) = (mean_wrench(&m, &v).unwrap().wrench, mean_wrench(&m, &s).unwrap().wrench);
        let mirrored = SVector::from([b[0], -b[1], b[2], -b[3], b[4], -b[5]]);
        prop_assert!(close(&m, &a, &mirrored), "{a:?} vs {mirrored:?}");
    }

    /// The mean wrench does not depend on where the period starts.
    #[test]
    fn mean_wrench_is_invariant_to_the_start_of_the_period(v in v6(), start in 0.0f64..1.0) {
        let m = Morphology::blowfly().unwrap();
        let a = mean_wrench_with(&m, &v, 48, 0.0).unwrap().wrench;
        let b = mean_wrench_with(&m, &v, 48, start).unwrap().wrench;
        prop_assert!(close(&m, &a, &b));
    }

    /// A half-period phase shift of both wings (`t → t + T/2` in every g) leaves the
    /// mean unchanged: it is the same integrand over a shifted period.
    #[test]
    fn half_period_shift_leaves_the_mean_unchanged(v in v6()) {
        let m = Morphology::blowfly().unwrap();
        let a = mean_wrench_with(&m, &v, 48, 0.0).unwrap().wrench;
        let b = mean_wrench_with(&m, &v, 48, 0.5).unwrap().wrench;
        prop_assert!(close(&m, &a, &b));
    }

    /// At fixed wing shape, forces scale as ρ·(wingbeat frequency)².
    #[test]
    fn forces_scale_with_density_and_frequency_squared(v in v6(), k in 0.5f64..3.0, q in 0.5f64..2.0) {
        let m = Morphology::blowfly().unwrap();
        let m2 = Morphology { wingbeat_frequency: m.wingbeat_frequency * k, air_density: m.air_density * q, ..m };
        let (a, b) = (mean_wrench(&m, &v).unwrap().wrench, mean_wrench(&m2, &v).unwrap().wrench);
        prop_assert!(close(&m, &(a * (q * k * k)), &b));
    }

    /// The closed-form force at rest (the mean wrench's integrand) is the general
    /// quasi-steady force with zero body velocity, on both sides, both stroke-angle
    /// conventions, for rotations past 45° (C_T on) and past 90° (κ flips).
    #[test]
    fn at_rest_force_is_the_general_force(
        stroke in -2.0f64..2.0, stroke_rate in -3000.0f64..3000.0,
        rotation in -2.0f64..2.0, rotation_rate in -5000.0f64..5000.0,
        left in proptest::bool::ANY, toward_head in proptest::bool::ANY,
    ) {
        let m = Morphology { stroke_sign: if toward_head { 1.0 } else { -1.0 }, ..Morphology::blowfly().unwrap() };
        let side = if left { Side::Left } else { Side::Right };
        let w = WingState { stroke, stroke_rate, rotation, rotation_rate };
        let (f, cop) = wing_force_at_rest(&m, side, &w);
        let (g, cop_g) = wing_force_vector(&m, side, &w, &Vector3::zeros());
        // Round-off of a few operations on forces of size |g| (plus 1e-20 N for U = 0).
        prop_assert!((f - g).amax() <= 1e-13 * g.amax() + 1e-20, "{f:?} vs {g:?}");
        prop_assert!((cop - cop_g).amax() <= 1e-18);
    }

    /// The cuts of the quadrature are where the integrand bends, and the flip is not
    /// one of them. One-sided first and second differences at step h: at a reversal
    /// the slope jumps by O(f₀) whatever h; at a C_T switch the curvature does; at the
    /// flip (ϕ = 0) both jumps shrink with h, as at any smooth point.
    #[test]
    fn kinks_are_where_the_integrand_bends(v in v6()) {
        let m = Morphology::blowfly().unwrap();
        let t = m.period();
        let g = |s: f64| {
            let mut x = wrench_at(&m, &v, s * t, &Vector3::zeros());
            for i in 3..6 { x[i] /= m.wing_length; }
            x / m.f0()
        };
        let jumps = |s0: f64, h: f64| {
            let d1 = ((g(s0 + h) - g(s0)) / h - (g(s0) - g(s0 - h)) / h).amax();
            let d2 = ((g(s0 + 2.0 * h) - 2.0 * g(s0 + h) + g(s0))
                - (g(s0) - 2.0 * g(s0 - h) + g(s0 - 2.0 * h))).amax() / (h * h);
            (d1, d2)
        };
        let (pr, pl) = split(&v);
        for p in [pr, pl] {
            // The mid-stroke reversal sits at s = 1/2 for every v (φ̇ = 0 there), and ϕ̇ = −πω/4.
            let (d1, _) = jumps(0.5, 1e-5);
            prop_assert!(d1 > 0.1, "reversal slope jump {d1}");
            // The flip of the upstroke, by bisection on ϕ in (0.4, 0.6).
            let phi = |s: f64| wing_state(s * t, t, &p).rotation;
            let (mut a, mut b) = (0.4, 0.6);
            prop_assume!(phi(a) > 0.0 && phi(b) < 0.0);
            for _ in 0..80 {
                let c = 0.5 * (a + b);
                if phi(c) > 0.0 { a = c } else { b = c }
            }
            // With β ≈ 0 the flip meets the reversal at s = 1/2 (ϕ(1/2) = βπ/15): skip those.
            prop_assume!((a - 0.5).abs() > 1e-3);
            // A jump J(h) = J₀ + O(h): J₀ from h and h/10 (Richardson).
            let j0 = |s0: f64| {
                let ((a1, a2), (b1, b2)) = (jumps(s0, 1e-4), jumps(s0, 1e-5));
                ((10.0 * b1 - a1) / 9.0, (10.0 * b2 - a2) / 9.0)
            };
            let (f1, f2) = j0(a);
            prop_assert!(f1.abs() <= 1e-4 && f2.abs() <= 1e-2, "flip at {a}: {f1} {f2}");
            for k in kinks(t, &p) {
                let (k1, k2) = j0(k);
                prop_assert!(k1 > 0.1 || k2 > 0.05, "kink at {k}: {k1} {k2}");
            }
        }
    }

    /// The kinks found without sampling (closed-form reversals, the cubic's extrema of ϕ)
    /// are those a dense scan finds: every sign change of φ̇ and of |ϕ| − π/4 on 20,000
    /// points, for parameters well outside the unit box (γ up to 10 adds two reversals).
    #[test]
    fn kinks_match_a_dense_scan(g in -10.0f64..10.0, b in -4.0f64..4.0, r in -1.0f64..1.0) {
        let m = Morphology::blowfly().unwrap();
        let t = m.period();
        let p = WingParams { gamma: g, beta: b, rho: r };
        let mut found = kinks(t, &p);
        found.sort_by(f64::total_cmp);
        found.dedup_by(|x, y| (*x - *y).abs() < 1e-12);
        let n = 20_000;
        let f = |s: f64| {
            let w = wing_state(s * t, t, &p);
            [w.stroke_rate, w.rotation.abs() - std::f64::consts::FRAC_PI_4]
        };
        let mut scan = Vec::new();
        let mut prev = f(0.0);
        for k in 1..n {
            let s = k as f64 / n as f64;
            let cur = f(s);
            for i in 0..2 {
                if prev[i] * cur[i] < 0.0 {
                    scan.push(s);
                }
            }
            prev = cur;
        }
        // Each scanned sign change has a found kink within one scan step, and vice versa
        // (except pairs closer than the scan step, which the scan cannot see).
        for s in &scan {
            prop_assert!(found.iter().any(|k| (k - s).abs() <= 1.0 / n as f64), "scan {s} not in {found:?}");
        }
        for k in &found {
            let near = scan.iter().any(|s| (k - s).abs() <= 1.0 / n as f64);
            let pair = found.iter().any(|j| j != k && (j - k).abs() <= 2.0 / n as f64);
            prop_assert!(near || pair, "kink {k} not in the scan {scan:?}");
        }
    }

    /// Rotation matrices are orthonormal with det 1; Euler kinematics agree with ω̂ = RᵀṘ.
    #[test]
    fn euler_kinematics_are_consistent(f in -3.0f64..3.0, t in -1.4f64..1.4, p in -3.0f64..3.0, df in -5.0f64..5.0, dt in -5.0f64..5.0, dp in -5.0f64..5.0) {
        let th = Vector3::new(f, t, p);
        let rate = Vector3::new(df, dt, dp);
        let r = rotation(&th);
        prop_assert!((r.transpose() * r - Matrix3::identity()).amax() <= 1e-14);
        prop_assert!((r.determinant() - 1.0).abs() <= 1e-14);
        let h = 1e-6;
        let rdot = (rotation(&(th + rate * h)) - rotation(&(th - rate * h))) / (2.0 * h);
        let omega = vee(&(r.transpose() * rdot));
        prop_assert!((euler_to_body_rate(&th) * rate - omega).amax() <= 1e-7 * (1.0 + rate.amax()));
    }
}

#[test]
fn morphology_constructors_and_toml_reject_bad_values_naming_the_field() {
    use flapping_flight::Error;
    let m = Morphology::blowfly().unwrap();
    for (bad, field) in [
        (Morphology { mass: 0.0, ..m }, "mass"),
        (
            Morphology {
                wing_length: -1.0,
                ..m
            },
            "wing_length",
        ),
        (
            Morphology {
                wing_area: f64::NAN,
                ..m
            },
            "wing_area",
        ),
        (
            Morphology {
                inertia: [1e-9, 0.0, 1e-9],
                ..m
            },
            "inertia[1]",
        ),
        (Morphology { r2_hat: 1.2, ..m }, "r2_hat"),
        (Morphology { c_hat: 0.0, ..m }, "c_hat"),
        (
            Morphology {
                wingbeat_frequency: f64::INFINITY,
                ..m
            },
            "wingbeat_frequency",
        ),
    ] {
        let e = bad.validate().unwrap_err();
        assert!(e.to_string().contains(field), "{e} should name {field}");
    }
    assert!(matches!(
        Morphology::from_toml_str("mass = -1.0"),
        Err(Error::Model(_))
    ));
    let e = Morphology::from_toml_str("wingspan = 3.0").unwrap_err();
    assert!(e.to_string().contains("wingspan"), "{e}");
    let e = Morphology::from_toml_str("mass = \"heavy\"").unwrap_err();
    assert!(matches!(e, Error::Config { .. }), "{e}");
    assert!(matches!(
        Morphology::from_toml_file(std::path::Path::new("/nonexistent/insect.toml")),
        Err(Error::File { .. })
    ));
    assert!(mean_wrench(&m, &SVector::from([f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0])).is_err());
}

#[test]
fn toml_round_trip_and_balancing() {
    let m = Morphology::from_toml_str("mass = 2e-4\nbalance_wing_area = true").unwrap();
    assert_eq!(m.mass, 2e-4);
    let w = mean_wrench(&m, &SVector::zeros()).unwrap().wrench;
    approx::assert_relative_eq!(w[2], m.f0(), max_relative = 1e-9);
    let text = toml::to_string(&Morphology::fruit_fly().unwrap()).unwrap();
    assert_eq!(
        Morphology::from_toml_str(&text).unwrap(),
        Morphology::fruit_fly().unwrap()
    );
}

#[test]
fn the_fruit_fly_is_balanced_too() {
    let m = Morphology::fruit_fly().unwrap();
    let w = mean_wrench(&m, &SVector::zeros()).unwrap().wrench;
    approx::assert_relative_eq!(w[2], m.f0(), max_relative = 1e-9);
    assert!(m.wing_area < Morphology::blowfly().unwrap().wing_area / 5.0);
}

#[test]
fn turn_trim_balances_and_refuses_an_infeasible_turn() {
    use flapping_flight::mfi::turn::turn_trim;
    let m = Morphology::blowfly().unwrap();
    let fit = flapping_flight::mfi::scenario::fitted_map(&m).unwrap();
    let trim = turn_trim(&m, &fit.w0, &fit.w, 0.5, 2.0).unwrap();
    // Banks into the turn (Ω > 0: centripetal force toward +y needs φ < 0 in ZYX).
    assert!(trim.bank < 0.0 && trim.pitch > 0.0);
    // R(Θ) ẑ |F| is the required world force (bV, mΩV, mg).
    let r = rotation(&Vector3::new(trim.bank, trim.pitch, 0.0));
    let f = r * Vector3::new(0.0, 0.0, trim.thrust);
    let want = Vector3::new(m.body_damping * 0.5, m.mass * 2.0 * 0.5, m.f0());
    assert!(
        (f - want).amax() <= 1e-15 * m.f0().max(1.0),
        "{f:?} vs {want:?}"
    );
    // A tight, fast turn needs far more than the map gives: a typed error.
    let e = turn_trim(&m, &fit.w0, &fit.w, 3.0, 20.0).unwrap_err();
    assert!(e.to_string().contains("infeasible"), "{e}");
    assert!(turn_trim(&m, &fit.w0, &fit.w, f64::NAN, 1.0).is_err());
}
