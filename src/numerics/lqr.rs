//! Continuous algebraic Riccati equation and LQR gains.
//!
//! `AᵀX + XA − XBR⁻¹BᵀX + Q = 0`, `K = R⁻¹BᵀX`, so that `u = −Kx` minimizes
//! `∫ xᵀQx + uᵀRu dt`. No maintained Rust crate solves it, so it is written here:
//! the matrix sign function of the Hamiltonian `H = [[A, −BR⁻¹Bᵀ], [−Q, −Aᵀ]]`
//! (Newton's iteration with determinant scaling, Byers 1987) gives the stable
//! invariant subspace; two or more Newton–Kleinman steps (Kleinman 1968) then
//! refine `X` to the Riccati residual of round-off. Checked against closed forms
//! and over random stabilizable systems (`tests/lqr.rs`).

use crate::error::NumericsError;
use nalgebra::{Complex, DMatrix};

/// The solution and what it does.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// Stabilizing solution `X = Xᵀ ⪰ 0`.
    pub x: DMatrix<f64>,
    /// Gain `K = R⁻¹BᵀX` (the control is `u = −Kx`).
    pub k: DMatrix<f64>,
    /// Eigenvalues of `A − BK`.
    pub closed_loop: Vec<Complex<f64>>,
    /// `‖AᵀX + XA − XBR⁻¹BᵀX + Q‖_F / (‖Q‖_F + ‖AᵀX‖_F + ‖XBR⁻¹BᵀX‖_F)`.
    pub relative_residual: f64,
}

fn check_shapes(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<(), NumericsError> {
    let n = a.nrows();
    let bad = |name, v: usize| NumericsError::InvalidArgument {
        name,
        value: v as f64,
        reason: "dimension mismatch",
    };
    if a.ncols() != n || n == 0 {
        return Err(bad("A", a.ncols()));
    }
    if b.nrows() != n {
        return Err(bad("B", b.nrows()));
    }
    if q.nrows() != n || q.ncols() != n {
        return Err(bad("Q", q.nrows()));
    }
    let m = b.ncols();
    if r.nrows() != m || r.ncols() != m || m == 0 {
        return Err(bad("R", r.nrows()));
    }
    for (name, mat) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        if !mat.iter().all(|v| v.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name,
                value: f64::NAN,
                reason: "entries must be finite",
            });
        }
    }
    Ok(())
}

/// PBH test: every eigenvalue `λ` of `A` with `Re λ ≥ −tol` must have `rank [A − λI, B] = n`.
pub fn check_stabilizable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), NumericsError> {
    let n = a.nrows();
    let scale = a.norm().max(b.norm()).max(1e-300);
    for lam in a.complex_eigenvalues().iter() {
        if lam.re < -1e-10 * scale {
            continue;
        }
        let mut m = DMatrix::<Complex<f64>>::zeros(n, n + b.ncols());
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = Complex::new(a[(i, j)], 0.0)
                    - if i == j { *lam } else { Complex::new(0.0, 0.0) };
            }
            for j in 0..b.ncols() {
                m[(i, n + j)] = Complex::new(b[(i, j)], 0.0);
            }
        }
        let s = m.singular_values();
        let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
        if smin <= 1e-10 * scale {
            return Err(NumericsError::Unstabilizable {
                re: lam.re,
                im: lam.im,
            });
        }
    }
    Ok(())
}

/// Solves `AᵀX + XA + Q = 0` for stable `A` (Kronecker form; n ≤ ~20).
pub fn lyapunov(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, NumericsError> {
    let n = a.nrows();
    if a.ncols() != n || q.nrows() != n || q.ncols() != n || n == 0 {
        return Err(NumericsError::InvalidArgument {
            name: "A, Q",
            value: n as f64,
            reason: "must be square, non-empty and of one size",
        });
    }
    for (name, mat) in [("A", a), ("Q", q)] {
        if !mat.iter().all(|v| v.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name,
                value: f64::NAN,
                reason: "entries must be finite",
            });
        }
    }
    let at = a.transpose();
    let mut big = DMatrix::<f64>::zeros(n * n, n * n);
    // vec(AᵀX + XA) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(X), column-major vec.
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                big[(j * n + i, j * n + k)] += at[(i, k)];
                big[(j * n + i, k * n + i)] += at[(j, k)];
            }
        }
    }
    let rhs = nalgebra::DVector::from_iterator(n * n, q.iter().map(|v| -v));
    let sol = big.lu().solve(&rhs).ok_or(NumericsError::Singular {
        context: "Lyapunov equation (A has eigenvalues summing to 0)",
        rank: n * n - 1,
        need: n * n,
    })?;
    let x = DMatrix::from_column_slice(n, n, sol.as_slice());
    let x = (&x + x.transpose()) * 0.5;
    // A solution that overflows (eigenvalues of A near cancelling, at extreme scales) is
    // not a solution: report it, never a NaN inside Ok.
    if !x.iter().all(|v| v.is_finite()) {
        return Err(NumericsError::Singular {
            context: "Lyapunov equation (the solution overflows: A is singular to working precision at this scale)",
            rank: n * n - 1,
            need: n * n,
        });
    }
    Ok(x)
}

fn riccati_residual(a: &DMatrix<f64>, s: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let atx = a.transpose() * x;
    let xsx = x * s * x;
    let res = &atx + atx.transpose() - &xsx + q;
    res.norm() / (q.norm() + 2.0 * atx.norm() + xsx.norm()).max(1e-300)
}

/// The stabilizing solution of the CARE and the LQR gain.
///
/// Errors: mismatched or non-finite inputs; `R` not symmetric positive definite;
/// `(A, B)` not stabilizable; an imaginary-axis eigenvalue of the Hamiltonian
/// (e.g. `(A, Q)` with an unobservable mode on the axis).
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, NumericsError> {
    check_shapes(a, b, q, r)?;
    let n = a.nrows();
    if (r - r.transpose()).amax() > 1e-12 * r.amax().max(1e-300) {
        return Err(NumericsError::InvalidArgument {
            name: "R",
            value: (r - r.transpose()).amax(),
            reason: "must be symmetric",
        });
    }
    let rchol = r.clone().cholesky().ok_or(NumericsError::InvalidArgument {
        name: "R",
        value: r.symmetric_eigenvalues().min(),
        reason: "must be positive definite",
    })?;
    check_stabilizable(a, b)?;
    let q = (q + q.transpose()) * 0.5;
    let rinv_bt = rchol.solve(&b.transpose());
    let s = b * &rinv_bt;
    // Hamiltonian and its sign.
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&s));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let hn = h.norm().max(1e-300);
    for lam in h.complex_eigenvalues().iter() {
        if lam.re.abs() <= 1e-9 * hn {
            return Err(NumericsError::ImaginaryAxisEigenvalue {
                re: lam.re,
                im: lam.im,
            });
        }
    }
    let mut z = h.clone();
    let mut converged = false;
    for _ in 0..100 {
        let det = z.clone().lu().determinant().abs();
        let c = if det > 0.0 && det.is_finite() {
            det.powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let zi = (z.clone() * c)
            .try_inverse()
            .ok_or(NumericsError::ImaginaryAxisEigenvalue {
                re: 0.0,
                im: f64::NAN,
            })?;
        let next = (z.clone() * c + zi) * 0.5;
        let change = (&next - &z).norm() / next.norm().max(1e-300);
        z = next;
        if change < 1e-13 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(NumericsError::NotConverged {
            what: "matrix sign function",
            change: f64::NAN,
            evaluations: 100,
        });
    }
    // [W12; W22 + I] X = −[W11 + I; W21], solved in the least-squares sense.
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + DMatrix::<f64>::identity(n, n)));
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + DMatrix::<f64>::identity(n, n))));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let svd = lhs.svd(true, true);
    let mut x = svd
        .solve(&rhs, 1e-14)
        .map_err(|_| NumericsError::Singular {
            context: "CARE stable subspace",
            rank: 0,
            need: n,
        })?;
    x = (&x + x.transpose()) * 0.5;
    // Newton–Kleinman refinement.
    for _ in 0..4 {
        let k = &rinv_bt * &x;
        let ak = a - b * &k;
        if ak.complex_eigenvalues().iter().any(|l| l.re >= 0.0) {
            break;
        }
        let m = &q + k.transpose() * r * &k;
        let next = lyapunov(&ak, &m)?;
        let change = (&next - &x).norm() / next.norm().max(1e-300);
        x = next;
        if change < 1e-14 {
            break;
        }
    }
    let k = &rinv_bt * &x;
    let acl = a - b * &k;
    let closed_loop: Vec<Complex<f64>> = acl.complex_eigenvalues().iter().copied().collect();
    let relative_residual = riccati_residual(a, &s, &q, &x);
    // `!(re < 0)` on purpose: a NaN eigenvalue is not Hurwitz either.
    if closed_loop.iter().any(|l| l.re.is_nan() || l.re >= 0.0) {
        return Err(NumericsError::NotConverged {
            what: "CARE: closed loop not Hurwitz",
            change: relative_residual,
            evaluations: 0,
        });
    }
    Ok(Lqr {
        x,
        k,
        closed_loop,
        relative_residual,
    })
}
