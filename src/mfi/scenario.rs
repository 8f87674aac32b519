//! The flight scenarios that checks, proofs, tests, benches and examples share,
//! written once: an insect, its fitted map (5.16) and its hover design (5.21)–(5.23).
//!
//! ```
//! use flapping_flight::mfi::scenario::HoverScenario;
//! let s = HoverScenario::blowfly().unwrap();
//! assert!(s.design.bandwidth() < 2.0 * std::f64::consts::PI * 150.0 / 10.0);
//! ```

use super::control::{HoverDesign, HoverLoop, HoverWeights, design_hover};
use super::map::{MapFit, SEED, fit_map};
use super::morphology::Morphology;
use super::pwm::{PwmHover, PwmInsect, fit_pwm_map};
use crate::error::Error;
use nalgebra::SVector;

/// Samples of the map fit (5.16): 200 uniform points of the unit box, as Figure 5.3.
pub const MAP_SAMPLES: usize = 200;

/// The map (5.16) of `morphology` fitted on [`MAP_SAMPLES`] samples, seed [`SEED`].
pub fn fitted_map(morphology: &Morphology) -> Result<MapFit, Error> {
    fit_map(morphology, MAP_SAMPLES, SEED)
}

/// An insect with its map fitted on [`MAP_SAMPLES`] samples (seed [`SEED`]) and the hover
/// gain `K_h` designed by LQR on (5.21) with `weights`.
#[derive(Debug, Clone, PartialEq)]
pub struct HoverScenario {
    /// The insect.
    pub morphology: Morphology,
    /// Its fitted map (5.16).
    pub fit: MapFit,
    /// The LQR weights of the design.
    pub weights: HoverWeights,
    /// The hover design (5.21)–(5.22).
    pub design: HoverDesign,
}

impl HoverScenario {
    /// Fits the map of `morphology` and designs `K_h` with `weights`.
    pub fn new(morphology: Morphology, weights: HoverWeights) -> Result<Self, Error> {
        let fit = fitted_map(&morphology)?;
        let design = design_hover(&morphology, &fit.w, &weights)?;
        Ok(Self {
            morphology,
            fit,
            weights,
            design,
        })
    }

    /// The balanced blowfly at 150 Hz, default (Bryson) weights: the hover of §5.2.
    pub fn blowfly() -> Result<Self, Error> {
        Self::new(Morphology::blowfly()?, HoverWeights::default())
    }

    /// The balanced fruit fly, default weights.
    pub fn fruit_fly() -> Result<Self, Error> {
        Self::new(Morphology::fruit_fly()?, HoverWeights::default())
    }

    /// The blowfly at wingbeat frequency `f` (Hz): the wing area re-balanced, the map
    /// refitted and `K_h` redesigned with the default weights.
    pub fn blowfly_at(f: f64) -> Result<Self, Error> {
        Self::insect_at(Morphology::blowfly()?, f)
    }

    /// The insect `m` at wingbeat frequency `f` (Hz): the wing area re-balanced, the map
    /// refitted and `K_h` redesigned with the default weights.
    pub fn insect_at(m: Morphology, f: f64) -> Result<Self, Error> {
        let m = Morphology {
            wingbeat_frequency: f,
            ..m
        }
        .balanced()?;
        Self::new(m, HoverWeights::default())
    }

    /// The same insect and map with `K_h` redesigned for `weights`.
    pub fn with_weights(&self, weights: HoverWeights) -> Result<Self, Error> {
        let design = design_hover(&self.morphology, &self.fit.w, &weights)?;
        Ok(Self {
            weights,
            design,
            ..self.clone()
        })
    }

    /// The same insect and map with `K_h` redesigned for the closed-loop bandwidth
    /// `max|λ|` = `target` (rad/s): the weights [`faster_weights`]`(s)` with the scale `s`
    /// solved for by bisection on `ln s` over [[`BANDWIDTH_SCALES`]] to a relative
    /// `1e-9` in `s`. Returns the scenario and `s`. The bandwidth grows with `s` (Q × s²,
    /// R fixed: a cheaper state error is a faster loop); bisection needs only that the
    /// range's ends bracket the target, and an unbracketed target is
    /// [`ModelError::Unreachable`](crate::error::ModelError::Unreachable) with the range
    /// reached. A target ≤ 0 or not finite is an invalid parameter.
    pub fn with_bandwidth(&self, target: f64) -> Result<(Self, f64), Error> {
        use crate::error::ModelError;
        if !(target.is_finite() && target > 0.0) {
            return Err(ModelError::InvalidParameter {
                name: "target bandwidth",
                value: target,
                reason: "must be finite and > 0 (rad/s)",
            }
            .into());
        }
        let at = |s: f64| self.with_weights(faster_weights(s));
        let (mut lo, mut hi) = BANDWIDTH_SCALES;
        let (b_lo, b_hi) = (at(lo)?.design.bandwidth(), at(hi)?.design.bandwidth());
        if !(b_lo <= target && target <= b_hi) {
            return Err(ModelError::Unreachable {
                what: "target bandwidth (rad/s)",
                target,
                parameter: "the weight scale",
                range: BANDWIDTH_SCALES,
                reached: (b_lo, b_hi),
            }
            .into());
        }
        // 0.5·log2(1e8/1e-9) ≈ 28 halvings of ln s; 64 is a bound, never reached.
        for _ in 0..64 {
            if hi / lo <= 1.0 + 1e-9 {
                break;
            }
            let mid = (lo * hi).sqrt();
            if at(mid)?.design.bandwidth() < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let s = (lo * hi).sqrt();
        Ok((at(s)?, s))
    }

    /// The exact insect under `v = −K_h x` (5.23), continuous update, heading 0.
    pub fn hover_loop(&self) -> HoverLoop {
        HoverLoop::new(self.morphology, self.design.k)
    }

    /// The exact loop's periodic orbit, shot from hover (the origin) with
    /// [`flapping_shooting`](super::body::flapping_shooting), and its largest Floquet
    /// multiplier with its error (monodromy at rtol and rtol/100, as fig-5.5/hover-orbit).
    pub fn hover_orbit(
        &self,
    ) -> Result<
        (
            crate::numerics::periodic_orbit::PeriodicOrbit<12>,
            crate::numerics::periodic_orbit::SpectralRadius,
        ),
        Error,
    > {
        use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
        let lp = self.hover_loop();
        let sh = super::body::flapping_shooting();
        let orbit = find_periodic_orbit(&lp, &SVector::<f64, 12>::zeros(), &sh)?;
        let rho = spectral_radius_with_error(&lp, &orbit, &sh, 100.0)?;
        Ok((orbit, rho))
    }

    /// Wingbeat `2πf` over the closed-loop bandwidth `max|λ|` (§4.5's separation).
    pub fn wingbeat_over_bandwidth(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.morphology.wingbeat_frequency / self.design.bandwidth()
    }
}

/// The weight scales over which [`HoverScenario::with_bandwidth`] searches: 10⁻⁴–10⁴,
/// the Bryson maxima divided by up to 10⁴ either way. On the blowfly at 150 Hz they
/// reach bandwidths of 2.15 to 3.98·10⁵ rad/s (the default design's: 35 rad/s).
pub const BANDWIDTH_SCALES: (f64, f64) = (1e-4, 1e4);

/// The PWM-driven blowfly (§5.4.2) with its map (5.52) fitted on [`MAP_SAMPLES`] samples
/// of `‖v − v₀‖∞ ≤ 0.2` (seed [`SEED`]) and the hover gain of (5.53): LQR on (5.21)
/// with the Bryson weights but `|v − v₀| ≤ 0.1`, the box the map is fitted in.
#[derive(Debug, Clone, PartialEq)]
pub struct PwmHoverScenario {
    /// The PWM-driven blowfly.
    pub insect: PwmInsect,
    /// Its fitted map (5.52).
    pub fit: MapFit,
    /// The LQR weights of the design.
    pub weights: HoverWeights,
    /// The hover design with the map (5.52).
    pub design: HoverDesign,
}

impl PwmHoverScenario {
    /// The PWM blowfly hover of `eq-5.53/pwm-hover`.
    pub fn blowfly() -> Result<Self, Error> {
        let insect = PwmInsect::blowfly()?;
        let fit = fit_pwm_map(&insect, MAP_SAMPLES, SEED)?;
        let weights = HoverWeights {
            input: 0.1,
            ..HoverWeights::default()
        };
        let design = design_hover(&insect.morphology, &fit.w, &weights)?;
        Ok(Self {
            insect,
            fit,
            weights,
            design,
        })
    }

    /// The exact PWM insect with actuator dynamics under `v = v₀ − K_h x`, held per wingbeat.
    pub fn hover_loop(&self) -> PwmHover {
        PwmHover {
            insect: self.insect,
            k: self.design.k,
        }
    }
}

/// The Bryson weights divided by `scale` on every state (a faster loop for `scale > 1`),
/// input weight unchanged.
pub fn faster_weights(scale: f64) -> HoverWeights {
    let base = HoverWeights::default();
    HoverWeights {
        position: base.position / scale,
        velocity: base.velocity / scale,
        angle: base.angle / scale,
        rate: base.rate / scale,
        input: base.input,
    }
}

/// The perturbed starts of the hover tests, state `(p, ṗ, Θ, Θ̇)`: position offsets of a
/// few mm, attitude of several degrees, at rest.
pub fn perturbed_starts() -> Vec<SVector<f64, 12>> {
    let mut out = Vec::new();
    for (p, ang) in [
        ([3e-3, 0.0, -2e-3], [5.0, -5.0, 0.0]),
        ([-2e-3, 3e-3, 2e-3], [-4.0, 6.0, 8.0]),
        ([0.0, 0.0, 0.0], [0.0, 8.0, 0.0]),
    ] {
        let mut x = SVector::<f64, 12>::zeros();
        for i in 0..3 {
            x[i] = p[i];
            x[6 + i] = f64::to_radians(ang[i]);
        }
        out.push(x);
    }
    out
}
