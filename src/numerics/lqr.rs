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
use crate::numerics::linalg::{
    balance, balanced_eigenvalues, eigenvalues_dyn, power_of_two_factor, safe_norm,
    singular_values, svd,
};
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

/// PBH test: every eigenvalue `λ` of `A` with `Re λ ≥ 0` (to working precision) must
/// have `rank [A − λI, B] = n`.
///
/// Scale-aware: `A` is balanced first (an exact similarity `D⁻¹AD`, `B → D⁻¹B`, which
/// leaves stabilizability unchanged), and the rank is judged on `[(A − λI)/a, B/b]`
/// with `a`, `b` the blocks' own norms, since the rank of `[M, N]` does not depend
/// on scaling `M` and `N` separately. So `(sA, B)`, `(A, sB)` and `(sA, sB)` get the
/// verdict of `(A, B)` for any `s` that keeps the entries finite.
pub fn check_stabilizable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), NumericsError> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n || n == 0 {
        return Err(NumericsError::InvalidArgument {
            name: "A, B",
            value: n as f64,
            reason: "A must be square and non-empty, B must have as many rows",
        });
    }
    if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "A, B",
            value: f64::NAN,
            reason: "entries must be finite",
        });
    }
    let (ab, d) = balance(a);
    let bb = DMatrix::from_fn(n, b.ncols(), |i, j| b[(i, j)] / d[i]);
    let bn = safe_norm(&bb);
    if bn == 0.0 {
        // No input: stabilizable iff A is Hurwitz.
        if let Some(l) = balanced_eigenvalues(a)?.into_iter().find(unstable) {
            return Err(NumericsError::Unstabilizable { re: l.re, im: l.im });
        }
        return Ok(());
    }
    let an = safe_norm(&ab);
    for lam in eigenvalues_dyn(&ab)?.iter() {
        // An eigenvalue further left than round-off of ‖A‖ is stable whatever B is.
        if lam.re < -1e-10 * an {
            continue;
        }
        let sa = an.max(lam.norm()).max(f64::MIN_POSITIVE);
        let mut m = DMatrix::<Complex<f64>>::zeros(n, n + b.ncols());
        for i in 0..n {
            for j in 0..n {
                m[(i, j)] = Complex::new(ab[(i, j)] / sa, 0.0)
                    - if i == j {
                        *lam / sa
                    } else {
                        Complex::new(0.0, 0.0)
                    };
            }
            for j in 0..b.ncols() {
                m[(i, n + j)] = Complex::new(bb[(i, j)] / bn, 0.0);
            }
        }
        let s = singular_values(&m)?;
        let smin = s.iter().copied().fold(f64::INFINITY, f64::min);
        if smin.is_nan() || smin <= 1e-10 {
            return Err(NumericsError::Unstabilizable {
                re: lam.re,
                im: lam.im,
            });
        }
    }
    Ok(())
}

/// Hurwitz test of one eigenvalue; a NaN is not Hurwitz either.
fn unstable(l: &Complex<f64>) -> bool {
    l.re.is_nan() || l.re >= 0.0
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
    safe_norm(&res) / (safe_norm(q) + 2.0 * safe_norm(&atx) + safe_norm(&xsx)).max(1e-300)
}

/// The Riccati residual entry by entry, each against the size of the terms that make
/// it (`|Aᵀ||X| + |X||A| + |X||S||X| + |Q|`): a solution with a wrong small entry
/// has a small normwise residual (the large entries dominate the norm) but not a
/// small componentwise one. Entries whose terms are below round-off of the diagonal
/// terms they couple (`64ε √(s_ii s_jj)`) are skipped: there the terms are themselves
/// round-off (a structural zero of `X` computed as 1e-20, say) and the ratio of two
/// round-offs says nothing. Before
/// this floor, a decoupled design (the sawtooth wing's hover, `sec-5.4.1/sawtooth-hover`,
/// whose map has exact zeros) was refused with a "residual" of 1 while its normwise
/// residual was at round-off (`tests/lqr.rs`).
fn componentwise_residual(
    a: &DMatrix<f64>,
    s: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let atx = a.transpose() * x;
    let res = &atx + atx.transpose() - x * s * x + q;
    let (aa, sa, xa, qa) = (a.abs(), s.abs(), x.abs(), q.abs());
    let atxa = aa.transpose() * &xa;
    let scale = &atxa + atxa.transpose() + &xa * sa * &xa + qa;
    let n = scale.nrows();
    let mut worst = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            let s = scale[(i, j)];
            // Round-off of the diagonal terms that entry (i, j) couples.
            let floor = 64.0 * f64::EPSILON * (scale[(i, i)] * scale[(j, j)]).sqrt();
            if s > floor {
                worst = worst.max(res[(i, j)].abs() / s);
            }
        }
    }
    worst
}

/// The largest relative Riccati residual a solution may have: far above the
/// round-off of a well-posed problem (~1e-15), far below that of a wrong subspace.
const MAX_RELATIVE_RESIDUAL: f64 = 1e-8;

/// The largest componentwise residual ([`componentwise_residual`]). Measured on the
/// double integrator with `Q = qI`: with it, gains come out with relative error 0 up
/// to q = 1e16, 1.3e-7 at 1e18, 7e-7 at 1e20, and from 1e24 the problem is refused;
/// the normwise test alone accepted gains 1.5 % off at 1e30 and 80 % off at 1e32.
const MAX_ENTRYWISE_RESIDUAL: f64 = 1e-6;

/// An eigenvalue of the balanced Hamiltonian below this fraction of its norm is 0 at
/// working precision: the sign iteration loses it (measured: it still solves a double
/// integrator whose closed-loop poles are 1e15 apart, and fails at 1e20).
const ZERO_TO_PRECISION: f64 = 1e-12;

/// Symplectic balancing (Benner 2001): powers of two `d` such that, with
/// `D = diag d`, `D⁻¹AD`, `D⁻¹SD⁻¹` and `DQD` have balanced rows and columns. It is
/// the similarity `diag(D, D⁻¹)` of the Hamiltonian `[[A, −S], [−Q, −Aᵀ]]`, which
/// keeps it Hamiltonian; the Riccati solution becomes `DXD`.
fn symplectic_balance(
    a: &mut DMatrix<f64>,
    s: &mut DMatrix<f64>,
    q: &mut DMatrix<f64>,
) -> nalgebra::DVector<f64> {
    let n = a.nrows();
    let mut d = nalgebra::DVector::from_element(n, 1.0);
    for _sweep in 0..200 {
        let mut changed = false;
        for i in 0..n {
            // Scaling by f multiplies column i of A and row/column i of Q (c), and
            // divides row i of A and row/column i of S (r).
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
                c += q[(j, i)].abs();
                r += s[(i, j)].abs();
            }
            let Some(f) = power_of_two_factor(c, r) else {
                continue;
            };
            changed = true;
            d[i] *= f;
            for j in 0..n {
                if j != i {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                    s[(i, j)] /= f;
                    s[(j, i)] /= f;
                    q[(i, j)] *= f;
                    q[(j, i)] *= f;
                }
            }
            s[(i, i)] /= f * f;
            q[(i, i)] *= f * f;
        }
        if !changed {
            break;
        }
    }
    d
}

/// The matrix sign function of `h` by Newton's iteration with determinant scaling.
/// `None` when an iterate is singular or it does not converge in 100 steps (both
/// happen with an eigenvalue on, or at working precision near, the imaginary axis).
fn sign(h: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let m = h.nrows();
    let mut z = h.clone();
    for _ in 0..100 {
        let det = z.clone().lu().determinant().abs();
        let c = if det > 0.0 && det.is_finite() {
            det.powf(-1.0 / m as f64)
        } else {
            1.0
        };
        let zi = (z.clone() * c).try_inverse()?;
        let next = (z.clone() * c + zi) * 0.5;
        if !next.iter().all(|v| v.is_finite()) {
            return None;
        }
        let change = safe_norm(&(&next - &z)) / safe_norm(&next).max(1e-300);
        z = next;
        if change < 1e-13 {
            return Some(z);
        }
    }
    None
}

/// The stabilizing solution of the CARE and the LQR gain.
///
/// Scale-aware: the problem is solved in exactly rescaled coordinates — `Q` and `R`
/// divided by one power of two (which leaves `K` unchanged), the Hamiltonian
/// balanced symplectically and normalized in time — and the solution verified there
/// (closed loop Hurwitz, relative residual below 1e-8) before it is mapped back. So
/// `(sA, sB, Q, R)`, `(A, B, sQ, sR)` and diagonal changes of state coordinates give
/// the same gain (up to the coordinate change) across many decades of `s`.
///
/// Errors: mismatched or non-finite inputs; `R` not symmetric positive definite;
/// `(A, B)` not stabilizable; an eigenvalue of the Hamiltonian on the imaginary axis
/// to working precision (e.g. `(A, Q)` with an unobservable mode on the axis), which
/// is diagnosed only when the solve fails, so a widely spread but well-posed spectrum
/// is not mistaken for one; a solution that overflows f64.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, NumericsError> {
    check_shapes(a, b, q, r)?;
    let n = a.nrows();
    let rmax = r.amax();
    if (r - r.transpose()).amax() > 1e-12 * rmax {
        return Err(NumericsError::InvalidArgument {
            name: "R",
            value: (r - r.transpose()).amax(),
            reason: "must be symmetric",
        });
    }
    // Q/c and R/c have the same gain; c a power of two near ‖R‖ keeps it exact.
    let c = if rmax > 0.0 {
        2f64.powi(rmax.log2().round() as i32)
    } else {
        1.0
    };
    let (rs, qs) = (r / c, (q + q.transpose()) * (0.5 / c));
    let rchol = rs
        .clone()
        .cholesky()
        .ok_or(NumericsError::InvalidArgument {
            name: "R",
            value: eigenvalues_dyn(r).map_or(f64::NAN, |ev| {
                ev.iter().map(|l| l.re).fold(f64::INFINITY, f64::min)
            }),
            reason: "must be positive definite",
        })?;
    check_stabilizable(a, b)?;
    let rinv_bt = rchol.solve(&b.transpose());
    let overflow = |what| NumericsError::InvalidArgument {
        name: what,
        value: f64::INFINITY,
        reason: "overflows f64 at this scale: rescale the problem",
    };
    let s = b * &rinv_bt;
    if !s.iter().chain(qs.iter()).all(|v| v.is_finite()) {
        return Err(overflow("B R⁻¹ Bᵀ"));
    }
    // Balanced coordinates: Ã = D⁻¹AD, S̃ = D⁻¹SD⁻¹, Q̃ = DQD, X̃ = DXD.
    let (mut ab, mut sb, mut qb) = (a.clone(), s.clone(), qs);
    let d = symplectic_balance(&mut ab, &mut sb, &mut qb);
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&ab);
    h.view_mut((0, n), (n, n)).copy_from(&(-&sb));
    h.view_mut((n, 0), (n, n)).copy_from(&(-&qb));
    h.view_mut((n, n), (n, n)).copy_from(&(-ab.transpose()));
    // The sign function does not see a positive time scale; normalizing by the largest
    // entry (a power of two) keeps the iterates and the determinant scaling in range.
    let hmax = h.amax();
    if !hmax.is_finite() {
        return Err(overflow("the Hamiltonian"));
    }
    let tau = if hmax > 0.0 {
        2f64.powi(hmax.log2().floor() as i32)
    } else {
        1.0
    };
    let diagnose = |h: &DMatrix<f64>| {
        let hn = safe_norm(h);
        let worst = match balanced_eigenvalues(h) {
            Ok(ev) => ev
                .into_iter()
                .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs())),
            Err(e) => return e,
        };
        match worst {
            // Below the round-off of ‖H‖ an eigenvalue cannot be told from 0.
            Some(l) if l.norm().is_nan() || l.norm() <= ZERO_TO_PRECISION * hn => {
                NumericsError::ZeroToPrecision {
                    context: "CARE Hamiltonian",
                    ratio: l.norm() / hn,
                }
            }
            Some(l) if l.re.abs() <= 1e-9 * l.norm() => NumericsError::ImaginaryAxisEigenvalue {
                re: l.re * tau,
                im: l.im * tau,
            },
            _ => NumericsError::NotConverged {
                what: "CARE (matrix sign function of the Hamiltonian)",
                change: f64::NAN,
                evaluations: 100,
            },
        }
    };
    let h = h / tau;
    let Some(z) = sign(&h) else {
        return Err(diagnose(&h));
    };
    // [W12; W22 + I] X̃ = −[W11 + I; W21], solved in the least-squares sense.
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
    let mut x = svd(&lhs)?
        .solve(&rhs, 1e-14)
        .map_err(|_| NumericsError::Singular {
            context: "CARE stable subspace",
            rank: 0,
            need: n,
        })?;
    x = (&x + x.transpose()) * 0.5;
    // Newton–Kleinman refinement in the balanced coordinates (A − SX is the closed
    // loop and XSX = KᵀRK, so only S is needed).
    for _ in 0..4 {
        let ak = &ab - &sb * &x;
        if balanced_eigenvalues(&ak).map_or(true, |ev| ev.iter().any(unstable)) {
            break;
        }
        let m = &qb + &x * &sb * &x;
        let Ok(next) = lyapunov(&ak, &m) else {
            break;
        };
        let change = safe_norm(&(&next - &x)) / safe_norm(&next).max(1e-300);
        x = next;
        if change < 1e-14 {
            break;
        }
    }
    let acl = &ab - &sb * &x;
    let closed_loop: Vec<Complex<f64>> = balanced_eigenvalues(&acl)?;
    let relative_residual = riccati_residual(&ab, &sb, &qb, &x);
    let entrywise = componentwise_residual(&ab, &sb, &qb, &x);
    if closed_loop.iter().any(unstable)
        || relative_residual.is_nan()
        || relative_residual > MAX_RELATIVE_RESIDUAL
        || entrywise.is_nan()
        || entrywise > MAX_ENTRYWISE_RESIDUAL
    {
        return Err(match diagnose(&h) {
            e @ (NumericsError::ImaginaryAxisEigenvalue { .. }
            | NumericsError::ZeroToPrecision { .. }) => e,
            _ => NumericsError::Inaccurate {
                context: "CARE (closed loop not Hurwitz, or the Riccati residual above 1e-8 normwise or 1e-6 entry by entry)",
                residual: relative_residual.max(entrywise),
            },
        });
    }
    // Back to the given coordinates: X = c D⁻¹X̃D⁻¹, K = R⁻¹BᵀX = (R/c)⁻¹Bᵀ D⁻¹X̃D⁻¹.
    let xs = DMatrix::from_fn(n, n, |i, j| x[(i, j)] / (d[i] * d[j]));
    let k = &rinv_bt * &xs;
    let x = xs * c;
    if !x.iter().chain(k.iter()).all(|v| v.is_finite()) {
        return Err(overflow("the Riccati solution"));
    }
    Ok(Lqr {
        x,
        k,
        closed_loop,
        relative_residual,
    })
}
