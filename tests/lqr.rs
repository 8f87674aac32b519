//! The CARE/LQR solver against closed forms, its invariants over random
//! stabilizable systems, and its typed errors.

use approx::assert_relative_eq;
use flapping_flight::NumericsError;
use flapping_flight::numerics::lqr::{lqr, lyapunov};
use nalgebra::DMatrix;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

#[test]
fn double_integrator_matches_the_closed_form() {
    // A = [[0,1],[0,0]], B = [0;1], Q = I, R = 1: X = [[√3, 1], [1, √3]], K = [1, √3].
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let s = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
    let r3 = 3f64.sqrt();
    assert_relative_eq!(
        s.x,
        DMatrix::from_row_slice(2, 2, &[r3, 1.0, 1.0, r3]),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        s.k,
        DMatrix::from_row_slice(1, 2, &[1.0, r3]),
        epsilon = 1e-12
    );
    assert!(s.relative_residual < 1e-14, "{}", s.relative_residual);
}

#[test]
fn scalar_riccati_matches_the_closed_form() {
    for (a, b, q, r) in [
        (1.0, 1.0, 1.0, 1.0),
        (-2.0, 0.5, 3.0, 0.1),
        (5.0, 2.0, 0.0, 1.0),
    ] {
        let s = lqr(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, b),
            &DMatrix::from_element(1, 1, q),
            &DMatrix::from_element(1, 1, r),
        )
        .unwrap();
        let x = r * (a + (a * a + b * b * q / r).sqrt()) / (b * b);
        assert_relative_eq!(s.x[(0, 0)], x, max_relative = 1e-12);
    }
}

#[test]
fn typed_errors_for_bad_problems() {
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    // The second (unstable) mode is not actuated.
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    assert!(matches!(
        lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)),
        Err(NumericsError::Unstabilizable { .. })
    ));
    // R not positive definite.
    let b2 = DMatrix::identity(2, 2);
    let r_bad = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    assert!(matches!(
        lqr(&a, &b2, &DMatrix::identity(2, 2), &r_bad),
        Err(NumericsError::InvalidArgument { name: "R", .. })
    ));
    // An undamped oscillator with Q = 0: the Hamiltonian has eigenvalues ±i.
    let osc = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0]);
    let e = lqr(
        &osc,
        &DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        &DMatrix::zeros(2, 2),
        &DMatrix::identity(1, 1),
    );
    assert!(
        matches!(e, Err(NumericsError::ImaginaryAxisEigenvalue { .. })),
        "{e:?}"
    );
    // NaN entries.
    let mut q = DMatrix::identity(2, 2);
    q[(0, 1)] = f64::NAN;
    assert!(lqr(&a, &b2, &q, &DMatrix::identity(2, 2)).is_err());
}

#[test]
fn lyapunov_solves_its_equation() {
    let a = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.0, 0.0, -3.0, 1.0, 0.5, 0.0, -2.0]);
    let q = DMatrix::from_row_slice(3, 3, &[2.0, 0.1, 0.0, 0.1, 1.0, 0.2, 0.0, 0.2, 3.0]);
    let x = lyapunov(&a, &q).unwrap();
    let res = a.transpose() * &x + &x * &a + &q;
    assert!(res.amax() < 1e-12, "{res}");
}

proptest! {
    #![proptest_config(Config { cases: 48, rng_seed: RngSeed::Fixed(1968), failure_persistence: None, ..Config::default() })]

    /// Random (generically controllable) systems: symmetric PSD X, small residual, Hurwitz closed loop.
    #[test]
    fn random_stabilizable_systems(av in proptest::collection::vec(-2.0f64..2.0, 16), bv in proptest::collection::vec(-1.0f64..1.0, 8), qd in proptest::collection::vec(0.1f64..3.0, 4), rd in proptest::collection::vec(0.1f64..3.0, 2)) {
        let a = DMatrix::from_row_slice(4, 4, &av);
        let b = DMatrix::from_row_slice(4, 2, &bv);
        prop_assume!(flapping_flight::numerics::lqr::check_stabilizable(&a, &b).is_ok());
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(qd));
        let r = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(rd));
        let s = lqr(&a, &b, &q, &r).unwrap();
        prop_assert!(s.relative_residual < 1e-10, "residual {}", s.relative_residual);
        prop_assert!((&s.x - s.x.transpose()).amax() <= 1e-12 * s.x.amax());
        prop_assert!(s.x.symmetric_eigenvalues().min() >= -1e-10 * s.x.amax());
        prop_assert!(s.closed_loop.iter().all(|l| l.re < 0.0));
    }
}
