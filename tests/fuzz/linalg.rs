//! Linear algebra: CARE/LQR, Lyapunov, the PBH stabilizability test, eigenvalues, the
//! small solve, affine least squares — hostile entries, mismatched shapes, and
//! well-posed problems scaled by many decades (which must be solved, not refused).

use crate::*;
use flapping_flight::NumericsError;
use flapping_flight::numerics::linalg::{
    balance, balanced_eigenvalues, eigenvalues, eigenvalues_dyn, pseudo_inverse, safe_norm,
    singular_values, solve, svd,
};
use flapping_flight::numerics::lqr::{check_stabilizable, lqr, lyapunov};
use flapping_flight::numerics::lstsq::fit_affine;
use nalgebra::{DMatrix, SMatrix, SVector};

/// Cases in this module (asserted).
const CASES: u32 = 1900;

fn hostile_mat(r: usize, c: usize) -> BoxedStrategy<DMatrix<f64>> {
    prop::collection::vec(hostile(), r * c)
        .prop_map(move |v| DMatrix::from_vec(r, c, v))
        .boxed()
}

fn unit_mat(r: usize, c: usize) -> BoxedStrategy<DMatrix<f64>> {
    prop::collection::vec(-1.0f64..1.0, r * c)
        .prop_map(move |v| DMatrix::from_vec(r, c, v))
        .boxed()
}

/// A Hurwitz matrix: `B − (‖B‖_F + 0.1) I` for a random `B`.
fn hurwitz(b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = b.nrows();
    b - DMatrix::identity(n, n) * (b.norm() + 0.1)
}

fn max_re(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, |a, b| {
            if b.is_nan() { f64::NAN } else { a.max(b) }
        })
}

/// The plausibility of an error's contents: an "uncontrollable eigenvalue" must not be
/// clearly stable, and an "imaginary-axis eigenvalue" must be near the axis, relative
/// to the matrices' norms (issue #10's scale-dependent class).
fn plausible(e: &NumericsError, norm_a: f64, norm_h: f64) -> Result<(), Bad> {
    match *e {
        NumericsError::Unstabilizable { re, .. } => check(re >= -1e-6 * norm_a.max(1e-300), || {
            format!("`{e}` names a stable eigenvalue (‖A‖ = {norm_a:e})")
        }),
        NumericsError::ImaginaryAxisEigenvalue { re, .. } if re.is_finite() => {
            check(re.abs() <= 1e-6 * norm_h.max(1e-300), || {
                format!("`{e}` is far from the axis (‖H‖ ≈ {norm_h:e})")
            })
        }
        _ => Ok(()),
    }
}

/// The postconditions of an LQR solution: finite, `X` symmetric, `K = R⁻¹BᵀX`, the
/// closed loop `A − BK` Hurwitz (recomputed here), the Riccati residual small.
fn lqr_post(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    l: &flapping_flight::numerics::lqr::Lqr,
) -> Res {
    all_finite("X", l.x.iter().copied())?;
    all_finite("K", l.k.iter().copied())?;
    all_finite("residual", [l.relative_residual])?;
    check(l.relative_residual <= 1e-6, || {
        format!("relative Riccati residual {:e}", l.relative_residual)
    })?;
    let xn = l.x.norm().max(1e-300);
    check((&l.x - l.x.transpose()).amax() <= 1e-8 * xn, || {
        "X not symmetric".into()
    })?;
    let acl = a - b * &l.k;
    let re = max_re(&acl);
    check(re < 0.0, || {
        format!("closed loop not Hurwitz: max Re λ = {re:e}")
    })?;
    check(
        l.closed_loop.iter().all(|z| z.re < 0.0 && z.re.is_finite()),
        || "reported closed-loop eigenvalues not Hurwitz".into(),
    )?;
    if let Some(ri) = r.clone().try_inverse() {
        let k = ri * b.transpose() * &l.x;
        let scale = l.k.norm().max(1e-300);
        check((&k - &l.k).amax() <= 1e-6 * scale, || "K ≠ R⁻¹BᵀX".into())?;
    }
    let _ = q;
    Ok(Out::Accepted)
}

#[test]
fn fuzz_linalg() {
    let mut m = Module::new("linalg");

    // --- Lyapunov ----------------------------------------------------------------------------
    m.fuzz(
        "lyapunov",
        150,
        (hostile_mat(2, 2), hostile_mat(2, 2)),
        |(a, q)| match lyapunov(&a, &q) {
            Ok(x) => {
                all_finite("X", x.iter().copied())?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        },
    );
    m.fuzz(
        "lyapunov (Hurwitz, scaled, mismatched)",
        150,
        (1usize..6)
            .prop_flat_map(|n| {
                (
                    unit_mat(n, n),
                    unit_mat(n, n),
                    -100.0f64..100.0,
                    -100.0f64..100.0,
                )
            })
            .prop_flat_map(|(b, c, sa, sq)| (Just(b), Just(c), Just(sa), Just(sq), 0usize..8)),
        |(b, c, sa, sq, shape)| {
            let n = b.nrows();
            let a = hurwitz(&b) * 10f64.powf(sa);
            let mut q = &c * c.transpose() * 10f64.powf(sq);
            if shape == 0 {
                q = DMatrix::zeros(n + 1, n + 1);
            }
            match lyapunov(&a, &q) {
                Ok(x) => {
                    check(shape != 0, || "mismatched shapes accepted".into())?;
                    all_finite("X", x.iter().copied())?;
                    let res = a.transpose() * &x + &x * &a + &q;
                    let scale = 2.0 * a.norm() * x.norm() + q.norm();
                    check(res.norm() <= 1e-8 * scale.max(1e-300), || {
                        format!("residual {:e} of scale {scale:e}", res.norm())
                    })?;
                    let lmin = x.clone().symmetric_eigenvalues().min();
                    check(lmin >= -1e-8 * x.norm(), || {
                        format!("X not ⪰ 0: λ_min = {lmin:e}")
                    })?;
                    Ok(Out::Accepted)
                }
                Err(e) => {
                    // A solvable, well-scaled problem must be solved.
                    check(shape == 0 || (sa - sq).abs() > 250.0, || {
                        format!("a Hurwitz A (scale 1e{sa:.0}) refused: {e}")
                    })?;
                    rejected(&e)
                }
            }
        },
    );

    // --- LQR ---------------------------------------------------------------------------------
    m.fuzz(
        "lqr",
        150,
        (
            hostile_mat(2, 2),
            hostile_mat(2, 2),
            hostile_mat(2, 2),
            hostile_mat(2, 2),
        ),
        |(a, b, q, r)| match lqr(&a, &b, &q, &r) {
            Ok(l) => {
                all_finite("K, X", l.k.iter().copied().chain(l.x.iter().copied()))?;
                lqr_post(&a, &b, &q, &r, &l)
            }
            Err(e) => {
                if a.iter().chain(b.iter()).all(|v| v.is_finite()) {
                    plausible(&e, a.norm(), a.norm() + b.norm() * b.norm() + q.norm())?;
                }
                rejected(&e)
            }
        },
    );
    m.fuzz(
        "lqr (mismatched shapes)",
        100,
        (
            0usize..4,
            0usize..4,
            0usize..4,
            0usize..4,
            0usize..4,
            0usize..4,
        ),
        |(an, am, bn, bm, qn, rn)| {
            let a = DMatrix::from_element(an, am, -1.0);
            let b = DMatrix::from_element(bn, bm, 1.0);
            let q = DMatrix::identity(qn, qn);
            let r = DMatrix::identity(rn, rn);
            let consistent = an == am && an > 0 && bn == an && bm > 0 && qn == an && rn == bm;
            match lqr(&a, &b, &q, &r) {
                Ok(l) => {
                    check(consistent, || "mismatched shapes accepted".into())?;
                    lqr_post(&a, &b, &q, &r, &l)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "lqr (controllable, scaled by decades)",
        200,
        (1usize..6, 1usize..4).prop_flat_map(|(n, k)| {
            (
                unit_mat(n, n),
                unit_mat(n, k),
                prop::array::uniform4(-30.0f64..30.0),
                any::<bool>(),
            )
        }),
        |(a0, b0, [sa, sb, sq, sr], stable)| {
            let n = a0.nrows();
            let k = b0.ncols();
            let a = if stable { hurwitz(&a0) } else { a0.clone() } * 10f64.powf(sa);
            // B with a full-rank first column block keeps (A, B) controllable generically.
            let b = &b0 * 10f64.powf(sb);
            let q = DMatrix::identity(n, n) * 10f64.powf(sq);
            let r = DMatrix::identity(k, k) * 10f64.powf(sr);
            let ctrb_ok = {
                let mut c = DMatrix::zeros(n, n * k);
                let mut blk = b0.clone();
                for i in 0..n {
                    c.view_mut((0, i * k), (n, k)).copy_from(&blk);
                    blk = &a0 * blk;
                }
                let s = c.singular_values();
                s.min() > 1e-3 * s.max()
            };
            match lqr(&a, &b, &q, &r) {
                Ok(l) => lqr_post(&a, &b, &q, &r, &l),
                Err(e) => {
                    plausible(
                        &e,
                        a.norm(),
                        a.norm() + b.norm().powi(2) / r.norm() + q.norm(),
                    )?;
                    // Well conditioned (controllability matrix σ_min/σ_max > 1e-3) and
                    // scaled within 1e±30: a stabilizing solution exists and must be found,
                    // unless the Riccati problem itself is beyond f64 (finding 13, decided:
                    // the closed-loop poles spread past f64's resolution, and the solver
                    // says so with ZeroToPrecision rather than return a gain that fails
                    // the equation entry by entry; README "Errors and limits").
                    // The three refusals that say "beyond f64" without a false claim
                    // (a false "unstabilizable" or "imaginary axis" is caught above).
                    let beyond = matches!(
                        e,
                        flapping_flight::NumericsError::ZeroToPrecision { .. }
                            | flapping_flight::NumericsError::Inaccurate { .. }
                            | flapping_flight::NumericsError::NotConverged { .. }
                    );
                    // Still open (finding 13, rest): an "imaginary axis" diagnosis for a
                    // controllable system with Q > 0, whose Hamiltonian has none; the
                    // eigenvalue is within 1e-9 relative of the axis, at the limit of
                    // the balanced Hamiltonian's precision.
                    let axis = matches!(
                        e,
                        flapping_flight::NumericsError::ImaginaryAxisEigenvalue { .. }
                    );
                    if ctrb_ok && axis && skip_known() {
                        return Ok(Out::Known(13));
                    }
                    check(!ctrb_ok || beyond, || {
                        format!("a controllable system refused: {e}")
                    })?;
                    rejected(&e)
                }
            }
        },
    );
    m.fuzz(
        "check_stabilizable",
        200,
        prop_oneof![
            1 => (hostile_mat(2, 2), hostile_mat(2, 1), Just(0.0), Just(0u8)),
            2 => (unit_mat(3, 3), unit_mat(3, 2), -150.0f64..150.0, 0u8..3),
        ],
        |(a0, b0, s, kind)| {
            // kind 0: as drawn; 1: stable diagonal with B = 0; 2: controllable, scaled.
            let (a, b) = match kind {
                1 => (
                    DMatrix::from_diagonal(&a0.diagonal().map(|d| -(d.abs() + 0.1)))
                        * 10f64.powf(s),
                    DMatrix::zeros(a0.nrows(), b0.ncols()),
                ),
                2 => (&a0 * 10f64.powf(s), b0.clone() * 10f64.powf(-s)),
                _ => (a0.clone(), b0.clone()),
            };
            match check_stabilizable(&a, &b) {
                Ok(()) => Ok(Out::Accepted),
                Err(e) => {
                    check(kind != 1, || {
                        format!("a stable diagonal A (1e{s:.0}) refused: {e}")
                    })?;
                    if kind == 2 {
                        let mut c = DMatrix::zeros(3, 6);
                        let mut blk = b0.clone();
                        for i in 0..3 {
                            c.view_mut((0, 2 * i), (3, 2)).copy_from(&blk);
                            blk = &a0 * blk;
                        }
                        let sv = c.singular_values();
                        check(sv.min() <= 1e-3 * sv.max(), || {
                            format!("a controllable (A, B) scaled by 1e±{s:.0} refused: {e}")
                        })?;
                    }
                    if a.iter().all(|v| v.is_finite()) {
                        plausible(&e, a.norm(), 0.0)?;
                    }
                    rejected(&e)
                }
            }
        },
    );

    // --- small dense linear algebra ---------------------------------------------------------
    m.fuzz(
        "linalg::eigenvalues",
        150,
        prop_oneof![
            1 => prop::collection::vec(hostile(), 9),
            2 => prop::collection::vec(-10.0f64..10.0, 9),
        ],
        |v| {
            let a = SMatrix::<f64, 3, 3>::from_column_slice(&v);
            let ev = match eigenvalues(&a) {
                Ok(ev) => ev,
                Err(e) => return rejected(&e),
            };
            if !v.iter().all(|x| x.is_finite() && x.abs() < 1e100) {
                all_finite("λ", ev.iter().flat_map(|z| [z.re, z.im]))?;
                return Ok(Out::Accepted);
            }
            check(ev.len() == 3, || format!("{} eigenvalues", ev.len()))?;
            all_finite("λ", ev.iter().flat_map(|z| [z.re, z.im]))?;
            check(ev.windows(2).all(|w| w[0].norm() >= w[1].norm()), || {
                format!("not sorted by modulus: {ev:?}")
            })?;
            let tr: f64 = ev.iter().map(|z| z.re).sum();
            let scale = a.norm().max(1e-300);
            check((tr - a.trace()).abs() <= 1e-9 * scale, || {
                format!("Σλ = {tr}, trace {}", a.trace())
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "linalg::solve",
        150,
        prop_oneof![
            1 => (prop::collection::vec(hostile(), 9), prop::collection::vec(hostile(), 3)),
            2 => (prop::collection::vec(-10.0f64..10.0, 9), prop::collection::vec(-10.0f64..10.0, 3)),
        ],
        |(v, w)| {
            let a = SMatrix::<f64, 3, 3>::from_column_slice(&v);
            let b = SVector::<f64, 3>::from_column_slice(&w);
            match solve(&a, &b) {
                Some(x) => {
                    all_finite("x", x.iter().copied())?;
                    let r = (a * x - b).amax();
                    let scale = a.amax() * x.amax() + b.amax();
                    check(r <= 1e-6 * scale.max(1e-300), || {
                        format!("|Ax − b| = {r:e} of scale {scale:e}")
                    })?;
                    Ok(Out::Accepted)
                }
                None => Ok(Out::Rejected),
            }
        },
    );

    m.fuzz(
        "eigenvalues_dyn, balanced_eigenvalues, balance",
        150,
        (0usize..5, 0usize..5, any::<bool>(), -200.0f64..200.0).prop_flat_map(|(r, c, h, s)| {
            (if h { hostile_mat(r, c) } else { unit_mat(r, c) }, Just(s))
        }),
        |(a0, s)| {
            // Graded scaling D A D⁻¹ with D = diag(10^{s·i/n}): badly balanced on purpose.
            let n = a0.nrows();
            let a = if a0.is_square() {
                DMatrix::from_fn(n, n, |i, j| {
                    a0[(i, j)] * 10f64.powf(s * (i as f64 - j as f64) / n.max(1) as f64)
                })
            } else {
                a0.clone()
            };
            let e1 = eigenvalues_dyn(&a);
            let e2 = balanced_eigenvalues(&a);
            if a.is_square() {
                let (b, d) = balance(&a);
                if a.iter().all(|v| v.is_finite()) {
                    all_finite("balance", b.iter().chain(d.iter()).copied())?;
                    let back = DMatrix::from_fn(n, n, |i, j| a[(i, j)] / d[i] * d[j]);
                    check((&back - &b).amax() <= 1e-12 * b.amax().max(1e-300), || {
                        format!("balance: D⁻¹AD ≠ the balanced matrix (d = {d:?})")
                    })?;
                }
            }
            let mut out = Out::Rejected;
            for (which, e) in [("eigenvalues_dyn", e1), ("balanced_eigenvalues", e2)] {
                match e {
                    Ok(ev) => {
                        check(a.is_square() && ev.len() == n, || {
                            format!(
                                "{which}: {} eigenvalues of a {}×{} matrix",
                                ev.len(),
                                a.nrows(),
                                a.ncols()
                            )
                        })?;
                        all_finite(which, ev.iter().flat_map(|z| [z.re, z.im]))?;
                        out = Out::Accepted;
                    }
                    Err(e) => {
                        rejected(&e)?;
                    }
                }
            }
            Ok(out)
        },
    );
    m.fuzz(
        "singular_values, svd, pseudo_inverse, safe_norm",
        150,
        (
            0usize..5,
            0usize..5,
            any::<bool>(),
            -300.0f64..300.0,
            hostile(),
        )
            .prop_flat_map(|(r, c, h, s, eps)| {
                (
                    if h { hostile_mat(r, c) } else { unit_mat(r, c) },
                    Just(s),
                    Just(eps),
                )
            }),
        |(a0, s, eps)| {
            let a = &a0 * 10f64.powf(s);
            let norm = safe_norm(&a);
            let finite_in = a.iter().all(|v| v.is_finite());
            if finite_in {
                all_finite("safe_norm", [norm])?;
                let amax = a.amax();
                check(
                    norm >= amax && norm <= amax * ((a.len().max(1)) as f64).sqrt() * (1.0 + 1e-12),
                    || format!("safe_norm {norm:e} for max entry {amax:e}"),
                )?;
            }
            let mut out = Out::Rejected;
            match singular_values(&a) {
                Ok(sv) => {
                    all_finite("σ", sv.iter().copied())?;
                    check(sv.iter().all(|x| *x >= 0.0), || {
                        "a negative singular value".into()
                    })?;
                    let top = sv.iter().copied().fold(0.0, f64::max);
                    check(top <= norm * (1.0 + 1e-9) + 1e-300, || {
                        format!("σ_max {top:e} > ‖A‖ {norm:e}")
                    })?;
                    out = Out::Accepted;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            match svd(&a) {
                Ok(d) => {
                    all_finite("SVD", d.singular_values.iter().copied())?;
                    if let (Some(u), Some(vt)) = (&d.u, &d.v_t) {
                        let rec = u * DMatrix::from_diagonal(&d.singular_values) * vt;
                        check((rec - &a).amax() <= 1e-10 * norm.max(1e-300), || {
                            "U Σ Vᵀ ≠ A".into()
                        })?;
                    }
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            match pseudo_inverse(&a, eps) {
                Ok(p) => {
                    all_finite("A⁺", p.iter().copied())?;
                    check(p.nrows() == a.ncols() && p.ncols() == a.nrows(), || {
                        "shape of A⁺".into()
                    })?;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            Ok(out)
        },
    );
    let _ = SVector::<f64, 1>::zeros();

    // --- affine least squares ----------------------------------------------------------------
    m.fuzz(
        "fit_affine",
        150,
        (0usize..8, 0usize..4, 0usize..3, 0usize..8)
            .prop_flat_map(|(n, p, q, n2)| (hostile_mat(n, p), hostile_mat(n2, q))),
        |(xs, ys)| match fit_affine(&xs, &ys) {
            Ok(f) => {
                all_finite(
                    "fit",
                    f.offset
                        .iter()
                        .chain(f.gain.iter())
                        .chain(&f.r_squared)
                        .chain(&f.max_residual)
                        .copied()
                        .chain([f.conditioning]),
                )?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        },
    );
    m.fuzz(
        "fit_affine (exact affine data)",
        200,
        (1usize..5, 1usize..4, 0usize..6).prop_flat_map(|(p, q, extra)| {
            (
                unit_mat(p + 1 + extra, p),
                unit_mat(q, 1),
                unit_mat(q, p),
                -50.0f64..50.0,
            )
        }),
        |(xs, w0, w, s)| {
            let xs = xs * 10f64.powf(s);
            let n = xs.nrows();
            let ys = DMatrix::from_fn(n, w0.nrows(), |i, j| {
                w0[(j, 0)] + (0..xs.ncols()).map(|k| w[(j, k)] * xs[(i, k)]).sum::<f64>()
            });
            match fit_affine(&xs, &ys) {
                Ok(f) => {
                    let scale = ys.amax().max(1e-300);
                    for j in 0..ys.ncols() {
                        check(f.max_residual[j] <= 1e-8 * scale, || {
                            format!(
                                "residual {:e} on exact data (scale {scale:e})",
                                f.max_residual[j]
                            )
                        })?;
                    }
                    let pred = DMatrix::from_fn(n, ys.ncols(), |i, j| {
                        f.offset[j]
                            + (0..xs.ncols())
                                .map(|k| f.gain[(j, k)] * xs[(i, k)])
                                .sum::<f64>()
                    });
                    check((pred - &ys).amax() <= 1e-8 * scale, || {
                        "the fit does not reproduce its samples".into()
                    })?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    m.finish(CASES);
}

// --- reproducers of the findings (docs/fuzz_findings.md), un-ignore with the fix -----------

/// Finding 13, decided: this system's A has eigenvalues 0 and −2e24 (a spread of
/// 24 decades); the solver refuses it (ZeroToPrecision or Inaccurate), by design.
#[test]
fn finding_13_lqr_refuses_a_scaled_controllable_system() {
    // A = 10^24.6 [[0, −0.09], [0, −0.54]], B = 10^−14.3 [[−0.63, −0.63], [−0.75, 0.10]],
    // Q = 10^3.6 I, R = 10^9.0 I: controllable (σ_min/σ_max of [B AB] > 1e-3).
    assert_reproducer_holds((), |()| {
        let a = DMatrix::from_column_slice(
            2,
            2,
            &[0.0, 0.0, -0.09030783769587483, -0.5356849662334217],
        ) * 10f64.powf(24.62933670592956);
        let b = DMatrix::from_column_slice(
            2,
            2,
            &[
                -0.6267759681205136,
                -0.7508881684283673,
                -0.6264022901543858,
                0.10276703775138109,
            ],
        ) * 10f64.powf(-14.257306640964831);
        let q = DMatrix::identity(2, 2) * 10f64.powf(3.598257511008146);
        let r = DMatrix::identity(2, 2) * 10f64.powf(9.030286897489043);
        match lqr(&a, &b, &q, &r) {
            Ok(l) => lqr_post(&a, &b, &q, &r, &l),
            Err(
                flapping_flight::NumericsError::ZeroToPrecision { .. }
                | flapping_flight::NumericsError::Inaccurate { .. },
            ) => Ok(Out::Accepted),
            Err(e) => Err(Bad::Post(format!("refused with another error: {e}"))),
        }
    });
}

#[test]
fn finding_14_eigenvalues_of_non_square_or_empty_panic() {
    assert_reproducer_holds((), |()| {
        check(
            eigenvalues_dyn(&DMatrix::<f64>::zeros(3, 1)).is_err(),
            || "a 3×1 accepted".into(),
        )?;
        check(
            balanced_eigenvalues(&DMatrix::<f64>::zeros(0, 0)).is_err(),
            || "a 0×0 accepted".into(),
        )?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_15_svd_of_empty_panics() {
    assert_reproducer_holds((), |()| {
        let e = DMatrix::<f64>::zeros(2, 0);
        check(singular_values(&e).is_err(), || {
            "singular values of a 2×0 accepted".into()
        })?;
        check(svd(&e).is_err(), || "SVD of a 2×0 accepted".into())?;
        check(pseudo_inverse(&e, 1e-12).is_err(), || {
            "pseudo-inverse of a 2×0 accepted".into()
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_16_solve_with_infinite_entries() {
    assert_reproducer_holds((), |()| {
        let a = SMatrix::<f64, 3, 3>::from_column_slice(&[
            0.0,
            0.0,
            f64::INFINITY,
            1e300,
            0.0,
            0.0,
            0.0,
            576450.168770938,
            -1e-300,
        ]);
        let b = SVector::<f64, 3>::new(1e300, 1e300, 1e-300);
        check(solve(&a, &b).is_none(), || {
            format!("Some({:?}) for a matrix with ∞", solve(&a, &b))
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_17_fit_affine_r_squared_nan() {
    assert_reproducer_holds((), |()| {
        let xs = DMatrix::<f64>::zeros(3, 0);
        let ys = DMatrix::from_column_slice(3, 1, &[0.0, 0.0, 1e300]);
        match fit_affine(&xs, &ys) {
            Ok(f) => accept_finite("r²", f.r_squared.iter().copied()),
            Err(e) => rejected(&e),
        }
    });
}
