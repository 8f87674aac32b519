//! The translational force coefficients of a wing: the thesis's (3.2), or a published
//! alternative (a different aerodynamic model for §5.5 ¶2's "not critically bound to the
//! aerodynamic model presented in Section 3.3.1").
//!
//! Each model gives the normal and tangential coefficients `(C_N, C_T)` of (3.1) at the
//! angle of attack `α' = min(α, π − α) ∈ [0, π/2]` (the plate's inclination to the
//! flow, either edge leading). `C_N` acts along the wing normal against the normal
//! component of the motion, `C_T` along the chord against the chordwise component (a
//! negative `C_T` pulls toward the leading edge: leading-edge suction). Models published
//! as lift and drag coefficients are converted by inverting (3.3):
//! `C_N = C_L cos α' + C_D sin α'`, `C_T = C_D cos α' − C_L sin α'`.
//! The rotational force (3.8) is the same in every model.

use serde::{Deserialize, Serialize};

/// Which translational coefficients the quasi-steady force uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coefficients {
    /// The thesis's (3.2): `C_N = 3.4 sin α`, `C_T = 0.4 cos²(2α)` for `α ≤ 45°`, else 0.
    #[default]
    Thesis,
    /// Dickinson, Lehmann & Sane, "Wing rotation and the aerodynamic basis of insect
    /// flight", Science 284:1954–1960 (1999), the Robofly's steady translational fits
    /// (a *Drosophila* wing, Re ≈ 136): `C_L = 0.225 + 1.58 sin(2.13α − 7.20°)`,
    /// `C_D = 1.92 − 1.55 cos(2.04α − 9.82°)`, `α` in degrees, fitted on 0–90°.
    /// Its `C_L(90°) = 0.10 ≠ 0`, so its `C_T` jumps by 0.20 where the chord crosses the
    /// normal to the flow: the fit as published, not smoothed.
    Dickinson1999,
    /// Wang, Birch & Dickinson, "Unsteady forces and flows in low Reynolds number hovering
    /// flight: two-dimensional computations vs robotic wing experiments", J. Exp. Biol.
    /// 207:449–460 (2004), eqs (14)–(15): `C_L = 1.2 sin 2α`, `C_D = 1.4 − cos 2α`
    /// (less lift than (3.2): 1.2 against 1.7 at 45°, and `C_D(90°) = 2.4` against 3.4).
    Wang2004,
}

impl Coefficients {
    /// Every model, the thesis's first.
    pub const ALL: [Coefficients; 3] = [
        Coefficients::Thesis,
        Coefficients::Dickinson1999,
        Coefficients::Wang2004,
    ];

    /// `true` for the thesis's (3.2) (the default; not written when serialized, so an
    /// insect file or report of the thesis's model is unchanged by this option).
    pub fn is_thesis(&self) -> bool {
        *self == Coefficients::Thesis
    }

    /// A short name for reports.
    pub fn name(self) -> &'static str {
        match self {
            Coefficients::Thesis => "the thesis's (3.2)",
            Coefficients::Dickinson1999 => "Dickinson et al. 1999",
            Coefficients::Wang2004 => "Wang et al. 2004",
        }
    }

    /// `(C_N, C_T)` at `α' ∈ [0, π/2]` given `sin α' ≥ 0` and `cos α' ≥ 0` (dimensionless).
    pub fn normal_tangential(self, sin_a: f64, cos_a: f64) -> (f64, f64) {
        match self {
            Coefficients::Thesis => {
                // cos 2α' = 2cos²α' − 1; C_T ≠ 0 iff α' ≤ 45°.
                let ct = if cos_a * cos_a >= 0.5 {
                    0.4 * (2.0 * cos_a * cos_a - 1.0).powi(2)
                } else {
                    0.0
                };
                (3.4 * sin_a, ct)
            }
            Coefficients::Dickinson1999 => {
                let deg = sin_a.atan2(cos_a).to_degrees();
                let cl = 0.225 + 1.58 * (2.13 * deg - 7.20).to_radians().sin();
                let cd = 1.92 - 1.55 * (2.04 * deg - 9.82).to_radians().cos();
                (cl * cos_a + cd * sin_a, cd * cos_a - cl * sin_a)
            }
            Coefficients::Wang2004 => {
                // sin 2α = 2 sin α cos α, cos 2α = cos²α − sin²α: no trigonometry.
                let cl = 2.4 * sin_a * cos_a;
                let cd = 1.4 - (cos_a * cos_a - sin_a * sin_a);
                (cl * cos_a + cd * sin_a, cd * cos_a - cl * sin_a)
            }
        }
    }

    /// `(C_L, C_D)` at `α' ∈ [0, π/2]` from [`normal_tangential`](Self::normal_tangential)
    /// by (3.3): `C_L = C_N cos α' − C_T sin α'`, `C_D = C_N sin α' + C_T cos α'`.
    pub fn lift_drag(self, alpha: f64) -> (f64, f64) {
        let (s, c) = (alpha.sin().abs(), alpha.cos().abs());
        let (cn, ct) = self.normal_tangential(s, c);
        (cn * c - ct * s, cn * s + ct * c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_lift_and_drag_come_back_through_the_normal_and_tangential_split() {
        for k in 0..=90 {
            let a = (k as f64).to_radians();
            let (cl, cd) = Coefficients::Dickinson1999.lift_drag(a);
            let d = k as f64;
            assert!((cl - (0.225 + 1.58 * (2.13 * d - 7.20).to_radians().sin())).abs() < 1e-12);
            assert!((cd - (1.92 - 1.55 * (2.04 * d - 9.82).to_radians().cos())).abs() < 1e-12);
            let (cl, cd) = Coefficients::Wang2004.lift_drag(a);
            assert!((cl - 1.2 * (2.0 * a).sin()).abs() < 1e-12);
            assert!((cd - (1.4 - (2.0 * a).cos())).abs() < 1e-12);
            let (cn, ct) = Coefficients::Thesis.normal_tangential(a.sin(), a.cos());
            assert!((cn - 3.4 * a.sin()).abs() < 1e-12);
            let expect = if k <= 45 {
                0.4 * (2.0 * a).cos().powi(2)
            } else {
                0.0
            };
            assert!((ct - expect).abs() < 1e-12);
        }
    }

    #[test]
    fn the_thesis_is_the_default_and_is_not_serialized() {
        assert!(Coefficients::default().is_thesis());
        assert_eq!(
            serde_json::to_string(&Coefficients::Wang2004).unwrap(),
            "\"wang2004\""
        );
    }
}
