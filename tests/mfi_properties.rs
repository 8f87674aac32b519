//! Invariants of the flight model over random kinematics and states (fixed seed).

use flapping_flight::mfi::Morphology;
use flapping_flight::mfi::body::{euler_to_body_rate, rotation, vee};
use flapping_flight::mfi::wrench::{mean_wrench, mean_wrench_with};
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
        let m = Morphology::blowfly();
        let w = mean_wrench(&m, &SVector::from([g, g, b, b, r, r])).unwrap().wrench;
        prop_assert!(w[1].abs() <= 1e-12 * m.f0() && w[3].abs() <= 1e-12 * m.tau0() && w[5].abs() <= 1e-12 * m.tau0(), "{w:?}");
    }

    /// Swapping the wings mirrors the wrench: f_y, τ_x, τ_z change sign.
    #[test]
    fn swapping_the_wings_mirrors_the_wrench(v in v6()) {
        let m = Morphology::blowfly();
        let s = SVector::from([v[1], v[0], v[3], v[2], v[5], v[4]]);
        let (a, b) = (mean_wrench(&m, &v).unwrap().wrench, mean_wrench(&m, &s).unwrap().wrench);
        let mirrored = SVector::from([b[0], -b[1], b[2], -b[3], b[4], -b[5]]);
        prop_assert!(close(&m, &a, &mirrored), "{a:?} vs {mirrored:?}");
    }

    /// The mean wrench does not depend on where the period starts.
    #[test]
    fn mean_wrench_is_invariant_to_the_start_of_the_period(v in v6(), start in 0.0f64..1.0) {
        let m = Morphology::blowfly();
        let a = mean_wrench_with(&m, &v, 48, 0.0).unwrap().wrench;
        let b = mean_wrench_with(&m, &v, 48, start).unwrap().wrench;
        prop_assert!(close(&m, &a, &b));
    }

    /// A half-period phase shift of both wings (`t → t + T/2` in every g) leaves the
    /// mean unchanged: it is the same integrand over a shifted period.
    #[test]
    fn half_period_shift_leaves_the_mean_unchanged(v in v6()) {
        let m = Morphology::blowfly();
        let a = mean_wrench_with(&m, &v, 48, 0.0).unwrap().wrench;
        let b = mean_wrench_with(&m, &v, 48, 0.5).unwrap().wrench;
        prop_assert!(close(&m, &a, &b));
    }

    /// At fixed wing shape, forces scale as ρ·(wingbeat frequency)².
    #[test]
    fn forces_scale_with_density_and_frequency_squared(v in v6(), k in 0.5f64..3.0, q in 0.5f64..2.0) {
        let m = Morphology::blowfly();
        let m2 = Morphology { wingbeat_frequency: m.wingbeat_frequency * k, air_density: m.air_density * q, ..m };
        let (a, b) = (mean_wrench(&m, &v).unwrap().wrench, mean_wrench(&m2, &v).unwrap().wrench);
        prop_assert!(close(&m, &(a * (q * k * k)), &b));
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
    let m = Morphology::blowfly();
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
    let text = toml::to_string(&Morphology::fruit_fly()).unwrap();
    assert_eq!(
        Morphology::from_toml_str(&text).unwrap(),
        Morphology::fruit_fly()
    );
}

#[test]
fn the_fruit_fly_is_balanced_too() {
    let m = Morphology::fruit_fly();
    let w = mean_wrench(&m, &SVector::zeros()).unwrap().wrench;
    approx::assert_relative_eq!(w[2], m.f0(), max_relative = 1e-9);
    assert!(m.wing_area < Morphology::blowfly().wing_area / 5.0);
}
