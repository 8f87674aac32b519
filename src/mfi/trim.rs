//! Trims of the averaged model: the steady straight flight of (5.24), and the
//! minimum-norm kinematic parameters that realize a trim's wrench on the affine map.
//! The banked turn's trim ([`super::turn::turn_trim`]) builds on the same solve.

use super::morphology::Morphology;
use crate::error::NumericsError;
use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector3};

/// A steady straight flight of the averaged model, (5.24): body pitched by `θ₀`,
/// mean thrust `f₀` along the body z axis, world velocity `v* = (v_x, 0, v_z)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CruiseTrim {
    /// The world velocity `v* = (v_x, 0, v_z)` (m/s).
    pub velocity: Vector3<f64>,
    /// `θ₀ = atan(c v_x / (c v_z + mg))`.
    pub pitch: f64,
    /// `f₀ = √((c v_z + mg)² + (c v_x)²)`.
    pub thrust: f64,
    /// Kinematic parameters giving `w̄ = (0, ·, f₀, 0, 0, 0)` on the affine map (minimum norm).
    pub v: SVector<f64, 6>,
}

/// The trim of (5.24) for a commanded velocity `(v_x, 0, v_z)`, on the affine map `w₀ + Wv`.
/// A trim needing `‖v‖∞ > 1` is refused: the map is only trusted in the unit box.
pub fn cruise_trim(
    m: &Morphology,
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    vx: f64,
    vz: f64,
) -> Result<CruiseTrim, crate::error::Error> {
    use crate::error::ModelError;
    let c = m.body_damping;
    let (vx, vz) = (
        crate::error::finite("v_x", vx)?,
        crate::error::finite("v_z", vz)?,
    );
    let up = c * vz + m.f0();
    if up <= 0.0 {
        return Err(ModelError::InvalidParameter {
            name: "v_z",
            value: vz,
            reason: "descent faster than free fall at this damping: no upward thrust trims it",
        }
        .into());
    }
    let pitch = (c * vx / up).atan();
    let thrust = (up * up + (c * vx).powi(2)).sqrt();
    let v = trim_parameters(
        w0,
        w,
        [0.0, thrust, 0.0, 0.0, 0.0],
        "commanded velocity",
        vx.hypot(vz),
    )?;
    Ok(CruiseTrim {
        velocity: Vector3::new(vx, 0.0, vz),
        pitch,
        thrust,
        v,
    })
}

/// The kinematic parameters of a trim: the minimum-norm `v` with `(f_x, f_z, τ)` of the
/// affine map equal to `target` (the lateral force is not controllable, (5.18)). A trim
/// needing `‖v‖∞ > 1` is refused: the map is only trusted in the unit box.
pub(crate) fn trim_parameters(
    w0: &SVector<f64, 6>,
    w: &SMatrix<f64, 6, 6>,
    target: [f64; 5],
    what: &'static str,
    value: f64,
) -> Result<SVector<f64, 6>, crate::error::Error> {
    let rows = [0usize, 2, 3, 4, 5];
    let a = DMatrix::from_fn(5, 6, |i, j| w[(rows[i], j)]);
    let rhs = nalgebra::DVector::from_fn(5, |i, _| target[i] - w0[rows[i]]);
    let pinv = crate::numerics::linalg::pseudo_inverse(&a, 1e-12).map_err(|_| {
        NumericsError::Singular {
            context: "trim",
            rank: 0,
            need: 5,
        }
    })?;
    let v = SVector::<f64, 6>::from_iterator((pinv * rhs).iter().copied());
    // NaN (an overflowing target: an extreme rate or speed) is infeasible too.
    if !(v.iter().all(|x| x.is_finite()) && v.amax() <= 1.0) {
        return Err(crate::error::ModelError::InvalidParameter {
            name: what,
            value,
            reason: "infeasible trim: needs kinematic parameters outside ‖v‖∞ ≤ 1",
        }
        .into());
    }
    Ok(v)
}

/// The blocks of the linearized cruise model (5.24) as printed, at a trim: `N₁ = ∂p̈/∂Θ`
/// (1/s², the thrust `f₀/m` rotated by the pitch) and `N₂`, the Euler-rate matrix `W` at
/// `Θ₀ = (0, θ₀, 0)` (dimensionless). The printed `Θ̈` block is `(N₂ I)⁻¹W_τ`; the
/// linearization gives `(I N₂)⁻¹W_τ` (erratum E11).
pub fn printed_cruise_blocks(m: &Morphology, trim: &CruiseTrim) -> (Matrix3<f64>, Matrix3<f64>) {
    let (sn, cs) = trim.pitch.sin_cos();
    let f = trim.thrust / m.mass;
    let n1 = Matrix3::new(0.0, f * cs, 0.0, -f, 0.0, f * sn, 0.0, -f * sn, 0.0);
    let n2 = Matrix3::new(1.0, 0.0, -sn, 0.0, 1.0, 0.0, 0.0, 0.0, cs);
    (n1, n2)
}
