//! Small dense linear algebra: eigenvalues, singular values, balancing and a linear solve.
//!
//! All go through nalgebra's dynamic decompositions (Schur, SVD, LU with partial
//! pivoting); the sizes here are at most ~24, so the copy costs nothing next to
//! the integrations that produce the matrices. nalgebra's plain
//! `complex_eigenvalues()` and `singular_values()` iterate without a limit (and do
//! not return on some non-finite or extreme input): every iterative decomposition
//! here goes through a `try_*` with an iteration budget, and rejects non-finite
//! entries first.

use crate::error::NumericsError;
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};

/// The QR and SVD iterations' total budget: LAPACK's 30 sweeps per row (`dhseqr`'s
/// `30 · max(10, n)`), tripled for the SVD's slower deflation.
fn iteration_budget(n: usize) -> usize {
    90 * n.max(10)
}

fn finite(m: &DMatrix<f64>, what: &'static str) -> Result<(), NumericsError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(NumericsError::InvalidArgument {
            name: what,
            value: f64::NAN,
            reason: "entries must be finite",
        })
    }
}

/// A square, non-empty matrix (nalgebra's Schur form panics on the others).
fn square(m: &DMatrix<f64>) -> Result<(), NumericsError> {
    if m.nrows() == 0 || m.nrows() != m.ncols() {
        return Err(NumericsError::InvalidArgument {
            name: "matrix columns (for its eigenvalues)",
            value: m.ncols() as f64,
            reason: "must equal the row count, ≥ 1 (a non-empty square matrix)",
        });
    }
    Ok(())
}

/// A matrix with at least one row and one column (nalgebra's SVD panics on an empty one).
fn non_empty(m_rows: usize, m_cols: usize) -> Result<(), NumericsError> {
    if m_rows == 0 || m_cols == 0 {
        return Err(NumericsError::InvalidArgument {
            name: "matrix size (rows × columns, for its SVD)",
            value: (m_rows * m_cols) as f64,
            reason: "must be ≥ 1: at least one row and one column",
        });
    }
    Ok(())
}

/// Eigenvalues of a non-empty square matrix (real Schur form, bounded iterations).
pub fn eigenvalues_dyn(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, NumericsError> {
    square(m)?;
    finite(m, "matrix for its eigenvalues")?;
    let n = m.nrows();
    nalgebra::Schur::try_new(m.clone(), f64::EPSILON, iteration_budget(n))
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
        .ok_or(NumericsError::NotConverged {
            what: "QR algorithm (Schur form) for eigenvalues",
            change: f64::NAN,
            evaluations: iteration_budget(n),
        })
}

/// Singular values of a non-empty real or complex matrix (bounded iterations).
pub fn singular_values<T: nalgebra::ComplexField<RealField = f64>>(
    m: &DMatrix<T>,
) -> Result<DVector<f64>, NumericsError> {
    non_empty(m.nrows(), m.ncols())?;
    let n = m.nrows().max(m.ncols());
    if !m.iter().all(|v| v.clone().is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "matrix for its singular values",
            value: f64::NAN,
            reason: "entries must be finite",
        });
    }
    nalgebra::SVD::try_new(m.clone(), false, false, f64::EPSILON, iteration_budget(n))
        .map(|s| s.singular_values)
        .ok_or(NumericsError::NotConverged {
            what: "SVD iteration",
            change: f64::NAN,
            evaluations: iteration_budget(n),
        })
}

/// The full SVD of a non-empty real matrix (bounded iterations).
pub fn svd(
    m: &DMatrix<f64>,
) -> Result<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>, NumericsError> {
    non_empty(m.nrows(), m.ncols())?;
    finite(m, "matrix for its SVD")?;
    let n = m.nrows().max(m.ncols());
    nalgebra::SVD::try_new(m.clone(), true, true, f64::EPSILON, iteration_budget(n)).ok_or(
        NumericsError::NotConverged {
            what: "SVD iteration",
            change: f64::NAN,
            evaluations: iteration_budget(n),
        },
    )
}

/// The pseudo-inverse of a non-empty matrix, singular values below `eps` treated as 0
/// (bounded SVD).
pub fn pseudo_inverse(m: &DMatrix<f64>, eps: f64) -> Result<DMatrix<f64>, NumericsError> {
    svd(m)?
        .pseudo_inverse(eps)
        .map_err(|_| NumericsError::InvalidArgument {
            name: "pseudo-inverse threshold",
            value: eps,
            reason: "must be ≥ 0",
        })
}

/// Eigenvalues of a small square matrix (Schur decomposition), sorted by decreasing modulus.
pub fn eigenvalues<const N: usize>(
    m: &SMatrix<f64, N, N>,
) -> Result<Vec<Complex<f64>>, NumericsError> {
    let d = DMatrix::from_column_slice(N, N, m.as_slice());
    let mut ev = eigenvalues_dyn(&d)?;
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(ev)
}

/// Solves `a x = b` for a small square system (LU with partial pivoting);
/// `None` if an entry of `a` or `b` is not finite, or `a` is singular to working
/// precision.
pub fn solve<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    // A finite x from an infinite entry is no solution (A x − b is NaN).
    if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return None;
    }
    let d = DMatrix::from_column_slice(N, N, a.as_slice());
    let rhs = nalgebra::DVector::from_column_slice(b.as_slice());
    let x = d.lu().solve(&rhs)?;
    if x.iter().all(|v| v.is_finite()) {
        Some(SVector::<f64, N>::from_column_slice(x.as_slice()))
    } else {
        None
    }
}

/// A norm that does not overflow: `max|mᵢⱼ| · ‖m / max|mᵢⱼ|‖_F` (the Frobenius norm,
/// computed without squaring entries near `f64::MAX`).
pub fn safe_norm(m: &DMatrix<f64>) -> f64 {
    let s = m.amax();
    if s == 0.0 || !s.is_finite() {
        return s;
    }
    s * (m / s).norm()
}

/// Parlett–Reinsch balancing with powers of two: `d` such that `D⁻¹ m D`
/// (`D = diag d`) has each row's and column's off-diagonal sums within a factor of
/// about 2. Exact (powers of two), so the eigenvalues are those of `m`; computed on
/// the balanced matrix they are accurate on badly scaled input, where the Schur
/// form of `m` itself loses the small ones.
pub fn balance(m: &DMatrix<f64>) -> (DMatrix<f64>, nalgebra::DVector<f64>) {
    let n = m.nrows();
    let mut b = m.clone();
    let mut d = nalgebra::DVector::from_element(n, 1.0);
    for _sweep in 0..200 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                c += b[(j, i)].abs();
                r += b[(i, j)].abs();
            }
            let Some(f) = power_of_two_factor(c, r) else {
                continue;
            };
            changed = true;
            d[i] *= f;
            // The diagonal entry is unchanged (and must not pass through /f then *f).
            for j in (0..n).filter(|&j| j != i) {
                b[(i, j)] /= f;
                b[(j, i)] *= f;
            }
        }
        if !changed {
            break;
        }
    }
    (b, d)
}

/// The power of two `f` that brings `c·f` and `r/f` within a factor of 2 of each
/// other, when that lowers `c + r` by more than 5 % (Parlett–Reinsch's rule);
/// `None` otherwise, or when either sum is zero or not finite.
pub(crate) fn power_of_two_factor(c: f64, r: f64) -> Option<f64> {
    if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
        return None;
    }
    let (mut f, mut cs) = (1.0f64, c);
    // Exponent arithmetic instead of a loop: f = 2^k with c·4^k ≈ r.
    // Clamped so that f² stays finite; a larger gap takes further sweeps.
    let k = ((r.log2() - c.log2()) / 2.0).round().clamp(-300.0, 300.0);
    if k != 0.0 {
        f = 2f64.powi(k as i32);
        cs = c * f * f;
    }
    if f != 1.0 && (cs + r) / f < 0.95 * (c + r) {
        Some(f)
    } else {
        None
    }
}

/// Eigenvalues of a square matrix computed on its balanced form (see [`balance`]).
pub fn balanced_eigenvalues(m: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, NumericsError> {
    square(m)?;
    finite(m, "matrix for its eigenvalues")?;
    eigenvalues_dyn(&balance(m).0)
}
