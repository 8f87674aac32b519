//! The affine mean-wrench map `w̄(v) ≈ w₀ + W v` (5.16), fitted by least squares,
//! the exact Jacobian at `v = 0`, the printed map (5.17), and the 5-DOF claim (5.18).

use super::morphology::Morphology;
use super::wrench::mean_wrench;
use crate::error::{Error, NumericsError};
use crate::numerics::lstsq::fit_affine;
use nalgebra::{DMatrix, SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seed of the random kinematic parameters (fixed: the same fit on every run).
pub const SEED: u64 = 5_17;

/// Most samples of [`unit_box_samples`] and [`fit_map`] (2^20: 48 MB of parameters, and
/// a fit evaluates one mean wrench per sample, about 7 µs each).
pub const MAX_MAP_SAMPLES: usize = 1 << 20;

/// `n` points uniform in the unit box `‖v‖∞ ≤ 1`, from a ChaCha8 stream seeded with `seed`;
/// `n` at most [`MAX_MAP_SAMPLES`], checked before anything is allocated.
pub fn unit_box_samples(n: usize, seed: u64) -> Result<Vec<SVector<f64, 6>>, NumericsError> {
    if n > MAX_MAP_SAMPLES {
        return Err(NumericsError::WorkLimit {
            limit: "map::MAX_MAP_SAMPLES (a constant)",
            needed: n as f64,
            allowed: MAX_MAP_SAMPLES as f64,
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    Ok((0..n)
        .map(|_| SVector::<f64, 6>::from_fn(|_, _| rng.random_range(-1.0..=1.0)))
        .collect())
}

/// A fitted map with its quality, like Figure 5.3.
#[derive(Debug, Clone, PartialEq)]
pub struct MapFit {
    /// The offset `w₀` of the map `w̄(v) ≈ w₀ + W v` (5.16) (N, N·m; body frame).
    pub w0: SVector<f64, 6>,
    /// The gain `W` of (5.16), per unit of `v`.
    pub w: SMatrix<f64, 6, 6>,
    /// `R²` of the fit, per wrench component.
    pub r_squared: [f64; 6],
    /// The largest `|w̄ − (w₀ + W v)|` over the samples, per component (N, N·m).
    pub max_residual: [f64; 6],
    /// `(v, exact w̄(v), predicted w₀ + W v)` for every sample (the scatter of Figure 5.3).
    pub samples: Vec<(SVector<f64, 6>, SVector<f64, 6>, SVector<f64, 6>)>,
}

/// Fits (5.16) from `n` random samples (seed `seed`). A rank-deficient design is an error.
pub fn fit_map(m: &Morphology, n: usize, seed: u64) -> Result<MapFit, Error> {
    let vs = unit_box_samples(n, seed)?;
    fit_map_on(m, &vs)
}

/// Fits (5.16) on the given parameter vectors.
pub fn fit_map_on(m: &Morphology, vs: &[SVector<f64, 6>]) -> Result<MapFit, Error> {
    let mut ws = Vec::with_capacity(vs.len());
    for v in vs {
        ws.push(mean_wrench(m, v)?.wrench);
    }
    fit_pairs(vs, &ws)
}

/// The affine least-squares fit `w ≈ w₀ + W v` of given pairs `(v, w)`, with its quality.
/// One `w` per `v` (else an `InvalidArgument` error); a rank-deficient design is an error.
pub fn fit_pairs(vs: &[SVector<f64, 6>], ws: &[SVector<f64, 6>]) -> Result<MapFit, Error> {
    if ws.len() != vs.len() {
        return Err(NumericsError::InvalidArgument {
            name: "ws (their count)",
            value: ws.len() as f64,
            reason: "must equal the count of vs (one wrench per parameter vector)",
        }
        .into());
    }
    let xs = DMatrix::from_fn(vs.len(), 6, |i, j| vs[i][j]);
    let ys = DMatrix::from_fn(vs.len(), 6, |i, j| ws[i][j]);
    let fit = fit_affine(&xs, &ys)?;
    let w0 = SVector::<f64, 6>::from_iterator(fit.offset.iter().copied());
    let w = SMatrix::<f64, 6, 6>::from_fn(|i, j| fit.gain[(i, j)]);
    let samples = vs
        .iter()
        .zip(ws)
        .map(|(v, e)| (*v, *e, w0 + w * v))
        .collect();
    let mut r2 = [0.0; 6];
    let mut mr = [0.0; 6];
    r2.copy_from_slice(&fit.r_squared);
    mr.copy_from_slice(&fit.max_residual);
    Ok(MapFit {
        w0,
        w,
        r_squared: r2,
        max_residual: mr,
        samples,
    })
}

/// `∂w̄/∂v (0)` by central differences with step 1e-3: the truncation error is
/// `h²/6·w̄'''` ≈ 1e-7 relative for a map that is affine to a few per cent.
pub fn jacobian_at_zero(
    m: &Morphology,
) -> Result<(SVector<f64, 6>, SMatrix<f64, 6, 6>), NumericsError> {
    let h = 1e-3;
    let w0 = mean_wrench(m, &SVector::zeros())?.wrench;
    let j = crate::numerics::differences::central_jacobian(
        |v| Ok::<_, NumericsError>(mean_wrench(m, v)?.wrench),
        &SVector::zeros(),
        h,
    )?;
    Ok((w0, j))
}

/// The printed `W` of (5.17) in units of `f₀` (rows 1–3) and `τ₀` (rows 4–6).
pub fn printed_w() -> SMatrix<f64, 6, 6> {
    SMatrix::<f64, 6, 6>::from_row_slice(&[
        0.0, 0.0, 0.1, 0.1, 0.0, 0.0, //
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, //
        0.15, 0.15, 0.0, 0.0, 0.0, 0.0, //
        0.05, -0.05, 0.0, 0.0, 0.0, 0.0, //
        0.0, 0.0, 0.01, -0.01, 0.05, 0.05, //
        0.0, 0.0, 0.06, -0.06, 0.0, 0.0,
    ])
}

/// `W` in units of `f₀`, `τ₀` (row-wise scaling).
pub fn normalized(m: &Morphology, w: &SMatrix<f64, 6, 6>) -> SMatrix<f64, 6, 6> {
    let mut out = *w;
    for i in 0..6 {
        let unit = if i < 3 { m.f0() } else { m.tau0() };
        for j in 0..6 {
            out[(i, j)] /= unit;
        }
    }
    out
}

/// Singular values of `W`, descending (an error for non-finite entries).
pub fn singular_values(w: &SMatrix<f64, 6, 6>) -> Result<[f64; 6], NumericsError> {
    let d = DMatrix::from_column_slice(6, 6, w.as_slice());
    let mut s: Vec<f64> = crate::numerics::linalg::singular_values(&d)?
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    let mut out = [0.0; 6];
    out.copy_from_slice(&s);
    Ok(out)
}

/// The decoupling `T ∈ R^{6×5}` of (5.18): `W T = E`, `E = [e₁ e₃ e₄ e₅ e₆]`
/// (forward force, vertical force, three torques), by the pseudoinverse of `W`
/// with the lateral row dropped. Returns `T` and the residual `‖W T − E‖∞` over the
/// five controlled rows, plus the lateral row `e₂ᵀ W T` (what the lateral force does).
pub fn decoupling(
    w: &SMatrix<f64, 6, 6>,
) -> Result<(SMatrix<f64, 6, 5>, f64, SVector<f64, 5>), NumericsError> {
    // All of W, the lateral row too: it is not used for T but its image is returned.
    if let Some(&bad) = w.iter().find(|v| !v.is_finite()) {
        return Err(NumericsError::InvalidArgument {
            name: "W entry",
            value: bad,
            reason: "must be finite",
        });
    }
    let rows = [0usize, 2, 3, 4, 5];
    let w5 = DMatrix::from_fn(5, 6, |i, j| w[(rows[i], j)]);
    let pinv = crate::numerics::linalg::pseudo_inverse(
        &w5,
        1e-12 * crate::numerics::linalg::safe_norm(&w5),
    )
    .map_err(|_| NumericsError::Singular {
        context: "decoupling (pseudoinverse)",
        rank: 0,
        need: 5,
    })?;
    let t = SMatrix::<f64, 6, 5>::from_fn(|i, j| pinv[(i, j)]);
    let wt = w * t;
    let mut res = 0.0f64;
    for (k, &r) in rows.iter().enumerate() {
        for j in 0..5 {
            let target = if j == k { 1.0 } else { 0.0 };
            res = res.max((wt[(r, j)] - target).abs());
        }
    }
    let lateral = SVector::<f64, 5>::from_fn(|j, _| wt[(1, j)]);
    let s = singular_values(&SMatrix::<f64, 6, 6>::from_fn(|i, j| {
        if i == 1 { 0.0 } else { w[(i, j)] }
    }))?;
    if s[4] <= 1e-9 * s[0] {
        return Err(NumericsError::Singular {
            context: "decoupling: the five controlled rows of W",
            rank: 4,
            need: 5,
        });
    }
    Ok((t, res, lateral))
}
