//! The CARE/LQR solver against closed forms, its invariants over random
//! stabilizable systems, and its typed errors.

use approx::assert_relative_eq;
use flapping_flight::NumericsError;
use flapping_flight::numerics::lqr::{check_stabilizable, lqr, lyapunov};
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

/// The double integrator `ẋ₁ = x₂, ẋ₂ = u` with `Q = diag(q₁, q₂)`, `R = r`:
/// `K = [√(q₁/r), √(q₂/r + 2√(q₁/r))]`.
#[test]
fn a_decoupled_design_with_structural_zeros_is_accepted() {
    // The sawtooth wing's hover (sec-5.4.1/sawtooth-hover): its map (5.41) has exact zeros,
    // so X has structural zeros that come out at round-off. The componentwise residual used
    // to divide round-off by round-off there and refuse the design at input weights 0.02,
    // 0.1 and 1 (it passed only at 0.5). Each must now solve, with a closed loop that is
    // Hurwitz and a normwise residual at round-off, recomputed here from X.
    use flapping_flight::mfi::control::{HoverWeights, design_hover};
    use flapping_flight::mfi::morphology::Morphology;
    use flapping_flight::mfi::sawtooth::{SawParams, Sawtooth, v0};
    let m = Morphology::blowfly().unwrap();
    let saw = Sawtooth::balanced(&m).unwrap();
    let mean = |v: &nalgebra::SVector<f64, 6>| {
        let (l, r) = SawParams::split(v);
        saw.mean_closed_form(&l, &r)
    };
    let j = flapping_flight::numerics::differences::central_jacobian_of(mean, &v0(), 1e-5);
    for input in [0.02, 0.1, 0.5, 1.0] {
        let w = HoverWeights {
            input,
            ..HoverWeights::default()
        };
        let d = design_hover(&m, &j, &w).unwrap_or_else(|e| panic!("input {input}: {e}"));
        assert!(
            d.lqr.closed_loop.iter().all(|l| l.re < 0.0),
            "input {input}"
        );
        // AᵀX + XA − XBR⁻¹BᵀX + Q with R = I/input², Q the Bryson weights.
        let a = DMatrix::from_column_slice(12, 12, d.a.as_slice());
        let b = DMatrix::from_column_slice(12, 6, d.b.as_slice());
        let mut q = DMatrix::<f64>::zeros(12, 12);
        for i in 0..3 {
            q[(i, i)] = w.position.powi(-2);
            q[(3 + i, 3 + i)] = w.velocity.powi(-2);
            q[(6 + i, 6 + i)] = w.angle.powi(-2);
            q[(9 + i, 9 + i)] = w.rate.powi(-2);
        }
        let x = &d.lqr.x;
        let xbrbx = x * &b * b.transpose() * x * input.powi(2);
        let res = a.transpose() * x + x * &a - &xbrbx + &q;
        let scale = q.norm() + 2.0 * (a.transpose() * x).norm() + xbrbx.norm();
        assert!(
            res.norm() / scale < 1e-10,
            "input {input}: residual {}",
            res.norm() / scale
        );
    }
}

fn double_integrator_gain(q1: f64, q2: f64, r: f64) -> [f64; 2] {
    let k1 = (q1 / r).sqrt();
    [k1, (q2 / r + 2.0 * k1).sqrt()]
}

fn di() -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
    )
}

#[test]
fn scaled_problems_keep_their_gain() {
    // Issue #10: these were "not stabilizable" or "an eigenvalue on the imaginary axis".
    let (a, b) = di();
    let (q, r) = (DMatrix::identity(2, 2), DMatrix::identity(1, 1));
    let k0 = double_integrator_gain(1.0, 1.0, 1.0);
    // (s = 1e-200 would underflow S = s²BR⁻¹Bᵀ to 0: the limit of f64, not of the solver.)
    for s in [1e-150, 1e-100, 1e-30, 1.0, 1e30, 1e100, 1e150] {
        // Time scaling (sA, sB) and weight scaling (sQ, sR) leave K unchanged.
        let k = lqr(&(&a * s), &(&b * s), &q, &r).unwrap().k;
        assert_relative_eq!(k[0], k0[0], max_relative = 1e-12);
        assert_relative_eq!(k[1], k0[1], max_relative = 1e-12);
        let k = lqr(&a, &b, &(&q * s), &(&r * s)).unwrap().k;
        assert_relative_eq!(k[0], k0[0], max_relative = 1e-12);
        assert_relative_eq!(k[1], k0[1], max_relative = 1e-12);
    }
    // Changes of state coordinate x₁ → x₁/s make the poles no further apart: solved.
    for s in [1e-100, 1e-20, 1e20, 1e100] {
        let a_s = DMatrix::from_row_slice(2, 2, &[0.0, s, 0.0, 0.0]);
        let q_s = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0 / (s * s), 1.0]));
        let k = lqr(&a_s, &b, &q_s, &r).unwrap().k;
        // u = −K'[x₁/s, x₂] with the standard gain K' = k0.
        assert_relative_eq!(k[0] * s, k0[0], max_relative = 1e-9);
        assert_relative_eq!(k[1], k0[1], max_relative = 1e-9);
    }
}

#[test]
fn large_weights_are_solved_or_called_beyond_precision() {
    // Q = qI: closed-loop poles ≈ −√q and −1, a spread of √q. Measured relative error
    // of K₁ = √q: 0 to q = 1e16, 1.3e-7 at 1e18, 7e-7 at 1e20; from 1e24 the typed
    // error (the normwise residual alone accepted gains 1.5 % off at 1e30 and 80 %
    // off at 1e32: the componentwise residual refuses them), never a false
    // "imaginary axis".
    let (a, b) = di();
    let r = DMatrix::identity(1, 1);
    for (q, tol) in [(1e10, 1e-12), (1e16, 1e-12), (1e20, 1e-6)] {
        let k = lqr(&a, &b, &(DMatrix::identity(2, 2) * q), &r).unwrap().k;
        let want = double_integrator_gain(q, q, 1.0);
        assert_relative_eq!(k[0], want[0], max_relative = tol);
        assert_relative_eq!(k[1], want[1], max_relative = tol);
    }
    for q in [1e30, 1e32, 1e60, 1e100, 1e200] {
        let e = lqr(&a, &b, &(DMatrix::identity(2, 2) * q), &r);
        assert!(
            matches!(e, Err(NumericsError::ZeroToPrecision { .. })),
            "q = {q:e}: {e:?}"
        );
    }
}

#[test]
fn a_stable_system_at_the_edge_of_f64_is_stabilizable() {
    // Issue #10: "uncontrollable eigenvalue −1.8e308" for a stable diagonal system.
    let a = DMatrix::from_row_slice(2, 2, &[-1.7e308, 0.0, 0.0, -1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 0.0]);
    check_stabilizable(&a, &b).unwrap();
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 1.0]);
    check_stabilizable(&a, &b).unwrap();
    // Its Riccati equation spans 308 decades: a typed error, not a false verdict.
    let e = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1));
    assert!(
        matches!(e, Err(NumericsError::ZeroToPrecision { .. })),
        "{e:?}"
    );
    // A truly unstabilizable one stays so at any scale.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 2.0]);
    let b = DMatrix::from_row_slice(2, 1, &[1.0, 0.0]);
    for s in [1e-150, 1.0, 1e150] {
        assert!(check_stabilizable(&(&a * s), &b).is_err());
        assert!(check_stabilizable(&a, &(&b * s)).is_err());
    }
}

/// 10^k for k in the range: the scale factors of the invariance tests.
fn decade(k: std::ops::Range<i32>) -> impl Strategy<Value = f64> {
    k.prop_map(|k| 10f64.powi(k))
}

proptest! {
    #![proptest_config(Config { cases: 48, rng_seed: RngSeed::Fixed(2001), failure_persistence: None, ..Config::default() })]

    /// The exact invariances of the CARE, over random systems and scales of up to
    /// 1e±100: (A, B, sQ, sR) and (sA, sB, Q, R) have the gain K; (A, βB, Q, β²R) has
    /// K/β; the state change x = Dx̃ has KD; and the stabilizability verdict ignores
    /// the scales of A and B.
    #[test]
    fn the_gain_is_invariant_under_exact_rescalings(
        av in proptest::collection::vec(-2.0f64..2.0, 16),
        bv in proptest::collection::vec(-1.0f64..1.0, 8),
        s in decade(-100..100), beta in decade(-100..100),
        dv in proptest::collection::vec(decade(-6..6), 4),
    ) {
        let a = DMatrix::from_row_slice(4, 4, &av);
        let b = DMatrix::from_row_slice(4, 2, &bv);
        let stab = check_stabilizable(&a, &b).is_ok();
        prop_assert_eq!(check_stabilizable(&(&a * s), &b).is_ok(), stab);
        prop_assert_eq!(check_stabilizable(&a, &(&b * s)).is_ok(), stab);
        prop_assume!(stab);
        let (q, r) = (DMatrix::identity(4, 4), DMatrix::identity(2, 2));
        let k = lqr(&a, &b, &q, &r).unwrap().k;
        let close = |x: &DMatrix<f64>, y: &DMatrix<f64>, tol: f64| (x - y).amax() <= tol * y.amax();
        let k1 = lqr(&a, &b, &(&q * s), &(&r * s)).unwrap().k;
        prop_assert!(close(&k1, &k, 1e-10), "{k1} vs {k}");
        let k2 = lqr(&(&a * s), &(&b * s), &q, &r).unwrap().k;
        prop_assert!(close(&k2, &k, 1e-10), "{k2} vs {k}");
        let k3 = lqr(&a, &(&b * beta), &q, &(&r * (beta * beta))).unwrap().k * beta;
        prop_assert!(close(&k3, &k, 1e-10), "{k3} vs {k}");
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(dv));
        let di = d.clone().try_inverse().unwrap();
        let k4 = lqr(&(&di * &a * &d), &(&di * &b), &(&d * &q * &d), &r).unwrap().k;
        prop_assert!(close(&k4, &(&k * &d), 1e-8), "{k4} vs {}", &k * &d);
    }
}
