//! Small dense linear algebra on fixed-size matrices: eigenvalues and a linear solve.
//!
//! Both go through nalgebra's dynamic decompositions (Schur, LU with partial
//! pivoting); the sizes here are at most 20, so the copy costs nothing next to
//! the integrations that produce the matrices.

use nalgebra::{Complex, DMatrix, SMatrix, SVector};

/// Eigenvalues of a small square matrix (Schur decomposition), sorted by decreasing modulus.
pub fn eigenvalues<const N: usize>(m: &SMatrix<f64, N, N>) -> Vec<Complex<f64>> {
    let d = DMatrix::from_column_slice(N, N, m.as_slice());
    let mut ev: Vec<Complex<f64>> = d.complex_eigenvalues().iter().copied().collect();
    ev.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    ev
}

/// Solves `a x = b` for a small square system (LU with partial pivoting);
/// `None` if `a` is singular to working precision.
pub fn solve<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let d = DMatrix::from_column_slice(N, N, a.as_slice());
    let rhs = nalgebra::DVector::from_column_slice(b.as_slice());
    let x = d.lu().solve(&rhs)?;
    if x.iter().all(|v| v.is_finite()) {
        Some(SVector::<f64, N>::from_column_slice(x.as_slice()))
    } else {
        None
    }
}
