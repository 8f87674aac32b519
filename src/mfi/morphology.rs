//! Insect morphology: every physical parameter of the flight model, SI units.
//!
//! The thesis says only "a typical blowfly" (§3.3.2). From its line of work
//! (Deng, Schenato, Wu, Sastry, IEEE T-RO 2006, Part I): m = 100 mg, R = 11 mm,
//! wingbeat 150 Hz. Everything else is an assumption, documented here and
//! configurable (TOML):
//! - `r̂₂ = 0.65`, `ĉ = 0.6` (mid-range of the thesis's 0.6–0.7 and 0.5–0.75, §3.3.1);
//! - rotation axis `x̂₀ = 1/4` (§3.3.1), so `C_rot = 2π(3/4 − x̂₀) = π`;
//! - air density 1.2 kg/m³, g = 9.81 m/s²;
//! - `c_max = 1.25·A_w/R` (maximum chord 1.25 × mean chord);
//! - wing area `A_w` chosen so that the symmetric stroke (v = 0) balances the
//!   weight, the thesis's normalization `f₀ = mg` ([`Morphology::balanced`]);
//! - body inertia diag(3.3, 3.3, 1.0)·1e-9 kg·m² and damping b = 2e-4 N·s/m
//!   (values used for 100 mg robotic insects);
//! - stroke plane horizontal through the centre of mass (`R_cb = I`, `p_cb = 0`),
//!   with an optional origin offset and tilt about the body y axis;
//! - the stroke angle `φ` is measured toward the **tail** (`stroke_sign = −1`):
//!   then `t ∈ (0, T/2)` of (5.10) is the downstroke (back to front), a positive
//!   `β` delays the rotation at the end of the downstroke and gives forward
//!   thrust, as §5.1 says, and the fitted `W` has the printed signs of (5.17) in
//!   its `f_x`, `τ_x`, `τ_y` (ρ) and `τ_z` entries. The other reading (φ toward
//!   the head, as the positions printed under (3.17) suggest) flips exactly
//!   those signs; `stroke_sign = +1` selects it (`eq-5.17/W` reports both).

use super::coefficients::Coefficients;
use crate::error::ModelError;
use serde::{Deserialize, Serialize};

/// All parameters of one insect (or MFI). Build with [`Morphology::blowfly`],
/// [`Morphology::fruit_fly`], [`Morphology::from_toml_str`], then `validate`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Morphology {
    /// Body mass `m`, kg.
    pub mass: f64,
    /// Wing length `R`, m.
    pub wing_length: f64,
    /// Wingbeat frequency `1/T`, Hz.
    pub wingbeat_frequency: f64,
    /// Normalized radius of the centre of pressure `r̂₂`, in (0, 1).
    pub r2_hat: f64,
    /// Normalized rotational chord `ĉ`, in (0, 1).
    pub c_hat: f64,
    /// Rotation axis from the leading edge, fraction of chord `x̂₀`, in [0, 1).
    pub x0_hat: f64,
    /// Air density `ρ`, kg/m³.
    pub air_density: f64,
    /// Area of one wing `A_w`, m².
    pub wing_area: f64,
    /// Maximum chord over mean chord (`c_max = ratio·A_w/R`), ≥ 1.
    pub max_chord_ratio: f64,
    /// Body inertia about the centre of mass, diagonal in the body frame, kg·m².
    pub inertia: [f64; 3],
    /// Linear body damping `b` (`f_d = −b v`), N·s/m, ≥ 0.
    pub body_damping: f64,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Origin of the stroke plane (wing hinges) in the body frame, m (`p_cb`).
    pub stroke_plane_origin: [f64; 3],
    /// Tilt of the stroke plane about the body y axis, rad (positive: nose-down tilt of the plane's x axis).
    pub stroke_plane_tilt: f64,
    /// Sign of the stroke angle: `−1` (the default, and the crate's convention) measures
    /// `φ` toward the tail; `+1` toward the head (the reading of the positions printed
    /// under (3.16)–(3.17), `p = r̂₂R(sin φ, ±cos φ, 0)`). See the module docs.
    #[serde(default = "toward_the_tail")]
    pub stroke_sign: f64,
    /// The translational force coefficients: the thesis's (3.2) (the default, and not
    /// written when serialized) or a published alternative (`"dickinson1999"`,
    /// `"wang2004"`; see [`Coefficients`]).
    #[serde(default, skip_serializing_if = "Coefficients::is_thesis")]
    pub coefficients: Coefficients,
}

fn toward_the_tail() -> f64 {
    -1.0
}

impl Morphology {
    /// The blowfly's parameters before balancing: `A_w = 30 mm²` is a starting value,
    /// not one that carries the weight. [`Morphology::blowfly`] balances it.
    pub fn blowfly_unbalanced() -> Self {
        Self {
            mass: 1e-4,
            wing_length: 11e-3,
            wingbeat_frequency: 150.0,
            r2_hat: 0.65,
            c_hat: 0.6,
            x0_hat: 0.25,
            air_density: 1.2,
            wing_area: 3.0e-5,
            max_chord_ratio: 1.25,
            inertia: [3.3e-9, 3.3e-9, 1.0e-9],
            body_damping: 2e-4,
            gravity: 9.81,
            stroke_plane_origin: [0.0; 3],
            stroke_plane_tilt: 0.0,
            stroke_sign: -1.0,
            coefficients: Coefficients::Thesis,
        }
    }

    /// The fruit fly's parameters before balancing (see [`Morphology::fruit_fly`]):
    /// m = 1 mg, R = 2.5 mm, 220 Hz; inertia and damping scaled as m·L² and ρ-free
    /// L-scaling from the blowfly (assumptions).
    pub fn fruit_fly_unbalanced() -> Self {
        Self {
            mass: 1e-6,
            wing_length: 2.5e-3,
            wingbeat_frequency: 220.0,
            r2_hat: 0.6,
            c_hat: 0.65,
            x0_hat: 0.25,
            air_density: 1.2,
            wing_area: 2.0e-6,
            max_chord_ratio: 1.2,
            inertia: [4.0e-13, 4.0e-13, 1.3e-13],
            body_damping: 1.0e-6,
            gravity: 9.81,
            stroke_plane_origin: [0.0; 3],
            stroke_plane_tilt: 0.0,
            stroke_sign: -1.0,
            coefficients: Coefficients::Thesis,
        }
    }

    /// Checks every field (the error names the field), then the derived units
    /// [`period`](Self::period), [`f0`](Self::f0), [`tau0`](Self::tau0) and
    /// [`max_chord`](Self::max_chord): each finite and at least `f64::MIN_POSITIVE`.
    pub fn validate(&self) -> Result<(), ModelError> {
        use crate::error::{finite, positive};
        positive("mass", self.mass)?;
        positive("wing_length", self.wing_length)?;
        positive("wingbeat_frequency", self.wingbeat_frequency)?;
        positive("air_density", self.air_density)?;
        positive("wing_area", self.wing_area)?;
        positive("gravity", self.gravity)?;
        for (i, name) in ["inertia[0]", "inertia[1]", "inertia[2]"]
            .into_iter()
            .enumerate()
        {
            positive(name, self.inertia[i])?;
        }
        let unit = |name: &'static str, v: f64, closed_low: bool| -> Result<(), ModelError> {
            let ok = v.is_finite() && (if closed_low { v >= 0.0 } else { v > 0.0 }) && v < 1.0;
            if ok {
                Ok(())
            } else {
                Err(ModelError::InvalidParameter {
                    name,
                    value: v,
                    reason: if closed_low {
                        "must lie in [0, 1)"
                    } else {
                        "must lie in (0, 1)"
                    },
                })
            }
        };
        unit("r2_hat", self.r2_hat, false)?;
        unit("c_hat", self.c_hat, false)?;
        unit("x0_hat", self.x0_hat, true)?;
        if !(self.max_chord_ratio.is_finite() && self.max_chord_ratio >= 1.0) {
            return Err(ModelError::InvalidParameter {
                name: "max_chord_ratio",
                value: self.max_chord_ratio,
                reason: "must be finite and ≥ 1",
            });
        }
        if !(self.body_damping.is_finite() && self.body_damping >= 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "body_damping",
                value: self.body_damping,
                reason: "must be finite and ≥ 0",
            });
        }
        for (i, name) in [
            "stroke_plane_origin[0]",
            "stroke_plane_origin[1]",
            "stroke_plane_origin[2]",
        ]
        .into_iter()
        .enumerate()
        {
            finite(name, self.stroke_plane_origin[i])?;
        }
        finite("stroke_plane_tilt", self.stroke_plane_tilt)?;
        if self.stroke_sign != 1.0 && self.stroke_sign != -1.0 {
            return Err(ModelError::InvalidParameter {
                name: "stroke_sign",
                value: self.stroke_sign,
                reason: "must be +1 (toward the head) or -1 (toward the tail)",
            });
        }
        // Each field in range can still give a derived unit that over- or underflows
        // (a wing_length of 5e-324 made max_chord ∞): those are errors too.
        for (name, v) in [
            ("period = 1 / wingbeat_frequency", self.period()),
            ("f0 = mass·gravity", self.f0()),
            ("tau0 = mass·gravity·wing_length", self.tau0()),
            (
                "max_chord = max_chord_ratio·wing_area / wing_length",
                self.max_chord(),
            ),
        ] {
            if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value: v,
                    reason: "must be a finite normal f64 (> 2.2e-308): the fields' scales are out of range",
                });
            }
        }
        Ok(())
    }

    /// Wingbeat period `T`, s.
    pub fn period(&self) -> f64 {
        1.0 / self.wingbeat_frequency
    }
    /// `f₀ = mg`, N.
    pub fn f0(&self) -> f64 {
        self.mass * self.gravity
    }
    /// `τ₀ = mgR`, N·m (the unit of (5.17)).
    pub fn tau0(&self) -> f64 {
        self.mass * self.gravity * self.wing_length
    }
    /// `c_max`, m.
    pub fn max_chord(&self) -> f64 {
        self.max_chord_ratio * self.wing_area / self.wing_length
    }
    /// `C_rot = 2π(3/4 − x̂₀)` (3.4).
    pub fn c_rot(&self) -> f64 {
        2.0 * std::f64::consts::PI * (0.75 - self.x0_hat)
    }
}
