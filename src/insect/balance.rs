//! Step 1: the wing area, balanced so that the mean lift at `v = 0` is `mg` (§5.1), or
//! the given area checked to carry the weight.

use super::file::InsectFile;
use crate::error::{Error, ModelError};
use crate::mfi::morphology::Morphology;
use crate::mfi::wrench::mean_wrench;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// A given (not balanced) wing area must carry the weight to this relative error: the
/// hover design linearizes about `w̄(0) = mg ẑ` (5.21), and a 0.1 % miss is a steady
/// vertical force the feedback must hold with a position offset (of ~1e-3·g/ω² ≈ µm at
/// the blowfly's bandwidth). A chosen tolerance: balance the area for an exact trim.
pub const WEIGHT_TOLERANCE: f64 = 1e-3;

/// Largest wing area over wing length squared (one wing's inverse aspect ratio): a
/// mean chord longer than the wing is not the thin wing of the quasi-steady model
/// (§3.3.1); insect wings have `R²/A_w` ≈ 2.5–5. A balanced area above this is an
/// error, not a design (the 3e10 m² wings).
pub const MAX_AREA_OVER_LENGTH_SQUARED: f64 = 1.0;

/// Step 1: the wing area, balanced or checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Balance {
    /// The file asked for the area to be solved for.
    pub balanced: bool,
    /// The area in the file (or the blowfly's, if absent), m².
    #[serde(with = "crate::json::reals")]
    pub given_wing_area: f64,
    /// The area flown, m².
    #[serde(with = "crate::json::reals")]
    pub wing_area: f64,
    /// Mean lift at v = 0 over mg with the area flown.
    #[serde(with = "crate::json::reals")]
    pub lift_over_weight: f64,
    /// The whole mean wrench at v = 0 in units of f₀ = mg (forces) and τ₀ = mgR
    /// (torques): hover is a trim only if all but the third are ≈ 0 (a tilted stroke
    /// plane or offset hinges leave a forward force or a pitch torque).
    #[serde(with = "crate::json::reals")]
    pub mean_wrench_at_zero: [f64; 6],
    /// One wing's aspect ratio R²/A_w.
    #[serde(with = "crate::json::reals")]
    pub aspect_ratio: f64,
}

/// Step 1 on `file`: the insect flown, and what was measured. An error
/// ([`ModelError::WeightNotCarried`]) if no area carries the weight, if the given one
/// misses it by more than [`WEIGHT_TOLERANCE`], or if the area is larger than
/// [`MAX_AREA_OVER_LENGTH_SQUARED`]·R².
pub fn balance(file: &InsectFile) -> Result<(Morphology, Balance), Error> {
    let given = file.morphology;
    let m = if file.balance {
        given.balanced()?
    } else {
        given.validate()?;
        given
    };
    let w = mean_wrench(&m, &SVector::zeros())?.wrench;
    let lift_over_weight = w[2] / m.f0();
    if !(lift_over_weight - 1.0).abs().le(&WEIGHT_TOLERANCE) {
        return Err(ModelError::WeightNotCarried {
            wing_area: m.wing_area,
            lift_over_weight,
            reason: if file.balance {
                "the balanced area misses the weight"
            } else {
                "the given wing area misses the weight by more than 0.1 % (insect::WEIGHT_TOLERANCE): set balance_wing_area = true, or correct wing_area"
            },
        }
        .into());
    }
    let ratio = m.wing_area / (m.wing_length * m.wing_length);
    // NaN is refused too.
    if ratio.is_nan() || ratio > MAX_AREA_OVER_LENGTH_SQUARED {
        return Err(ModelError::WeightNotCarried {
            wing_area: m.wing_area,
            lift_over_weight,
            reason: "only with a wing area above wing_length² (a mean chord longer than the wing, insect::MAX_AREA_OVER_LENGTH_SQUARED): the wing is too short, too slow or too light-loaded for this mass",
        }
        .into());
    }
    let mut mw = [0.0; 6];
    for i in 0..6 {
        mw[i] = w[i] / if i < 3 { m.f0() } else { m.tau0() };
    }
    Ok((
        m,
        Balance {
            balanced: file.balance,
            given_wing_area: given.wing_area,
            wing_area: m.wing_area,
            lift_over_weight,
            mean_wrench_at_zero: mw,
            aspect_ratio: 1.0 / ratio,
        },
    ))
}
