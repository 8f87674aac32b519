//! Steps 3–6: the hover LQR design (5.21)–(5.22), the exact closed-loop hover orbit
//! (5.23) with its multipliers, the breaking-ratio search (§4.5) and the sensitivity of
//! `W` to the unstated parameters.

use super::file::ControlWeights;
use crate::error::Error;
use crate::mfi::map::normalized;
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::{HoverScenario, fitted_map};
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use crate::theorems::flight_control::breaking_ratio::FloquetBreak;
use crate::theorems::mfi_model::wrench_map::{SENSITIVITY_ENTRIES, sensitivity_variants};
use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

/// Step 3: the hover design (5.21)–(5.22).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlReport {
    /// The Bryson maxima used.
    pub weights: ControlWeights,
    /// Rank of the controllability matrix of (5.21) (12: controllable).
    pub controllability_rank: usize,
    /// Relative residual of the Riccati solution.
    #[serde(with = "crate::json::reals")]
    pub lqr_residual: f64,
    /// Closed-loop bandwidth max|λ| of the averaged linear loop, rad/s.
    #[serde(with = "crate::json::reals")]
    pub bandwidth: f64,
    /// Slowest closed-loop decay rate, 1/s.
    #[serde(with = "crate::json::reals")]
    pub slowest_rate: f64,
    /// Wingbeat 2πf over the bandwidth (§4.5: 3–5× suffices by the rule of thumb).
    #[serde(with = "crate::json::reals")]
    pub wingbeat_over_bandwidth: f64,
    /// Largest |entry| of `K_h`.
    #[serde(with = "crate::json::reals")]
    pub max_gain: f64,
}

/// Step 4: the exact closed-loop hover orbit (5.23), Figure 5.5.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitReport {
    /// Shooting from hover converged.
    pub found: bool,
    /// Why not, or why the error bar is missing.
    pub message: Option<String>,
    /// Newton iterations.
    pub newton_iterations: Option<usize>,
    /// Every Floquet multiplier, `[re, im]`, by decreasing modulus.
    #[serde(with = "crate::json::reals")]
    pub multipliers: Vec<[f64; 2]>,
    /// max |μ| and its error bar (the monodromy again at tolerances / 100).
    #[serde(with = "crate::json::reals")]
    pub max_mu: Option<f64>,
    /// The error bar of `max_mu`.
    #[serde(with = "crate::json::reals")]
    pub max_mu_error: Option<f64>,
    /// `true`: max|μ| + error < 1; `false`: max|μ| − error > 1; `None`: within the bar.
    pub stable: Option<bool>,
    /// Decay rate −ln(max|μ|)/T, 1/s.
    #[serde(with = "crate::json::reals")]
    pub decay_rate: Option<f64>,
    /// Pitch ripple peak to peak on the orbit's samples, and its upper end between
    /// samples, degrees (§5.2: below 1°).
    #[serde(with = "crate::json::reals")]
    pub pitch_ripple_deg: Option<f64>,
    /// The ripple's upper end between samples (degrees).
    #[serde(with = "crate::json::reals")]
    pub pitch_ripple_upper_deg: Option<f64>,
    /// Mean position offset |p̄|, m, and mean pitch θ̄, degrees.
    #[serde(with = "crate::json::reals")]
    pub mean_offset: Option<f64>,
    /// The mean pitch θ̄ (degrees).
    #[serde(with = "crate::json::reals")]
    pub mean_pitch_deg: Option<f64>,
    /// Largest unclipped ‖v‖∞ on the orbit (> 1: the command saturates).
    #[serde(with = "crate::json::reals")]
    pub peak_unclipped_v: Option<f64>,
}

/// Step 5: the lowest wingbeat frequency with a stable hover orbit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BreakingReport {
    /// Lowest wingbeat frequency found with a stable orbit, Hz.
    #[serde(with = "crate::json::reals")]
    pub lowest_stable_hz: f64,
    /// Wingbeat/bandwidth there (the breaking ratio, §4.5).
    #[serde(with = "crate::json::reals")]
    pub ratio: f64,
    /// max |μ| there.
    #[serde(with = "crate::json::reals")]
    pub max_mu: f64,
    /// Peak unclipped ‖v‖∞ there.
    #[serde(with = "crate::json::reals")]
    pub peak_unclipped_v: f64,
    /// The highest frequency with an unstable or no orbit, Hz (`None`: every frequency
    /// scanned was stable, down to `scanned_down_to_hz`).
    #[serde(with = "crate::json::reals")]
    pub highest_unstable_hz: Option<f64>,
    /// The lowest frequency scanned (Hz).
    #[serde(with = "crate::json::reals")]
    pub scanned_down_to_hz: f64,
    /// How the map is refitted at each frequency.
    pub method: String,
}

/// One variant of step 6.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityRow {
    /// The assumption varied, in words.
    pub variant: String,
    /// The entries of [`SENSITIVITY_ENTRIES`] (units f₀, τ₀), or why the variant fails.
    #[serde(with = "crate::json::reals")]
    pub entries: Option<[f64; 6]>,
    /// Why the variant fails, when it does.
    pub message: Option<String>,
}

/// Step 6: the dominant entries of `W` across the unstated assumptions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensitivityReport {
    /// The entries' names, `f_x/β_r` …
    pub entries: [String; 6],
    /// One row per variant.
    pub variants: Vec<SensitivityRow>,
    /// Largest relative change of an entry from the baseline over the variants.
    #[serde(with = "crate::json::reals")]
    pub max_relative_change: f64,
    /// Every entry keeps its baseline sign in every variant.
    pub signs_kept: bool,
}

/// Step 4: shooting from hover with the checks' options (`flapping_shooting`), the
/// error bar as `fig-5.5/hover-orbit`'s (tolerances / 100).
pub(super) fn orbit_report(s: &HoverScenario) -> (OrbitReport, String) {
    let lp = s.hover_loop();
    let sh = crate::mfi::body::flapping_shooting();
    let mut r = OrbitReport {
        found: false,
        message: None,
        newton_iterations: None,
        multipliers: Vec::new(),
        max_mu: None,
        max_mu_error: None,
        stable: None,
        decay_rate: None,
        pitch_ripple_deg: None,
        pitch_ripple_upper_deg: None,
        mean_offset: None,
        mean_pitch_deg: None,
        peak_unclipped_v: None,
    };
    let mut csv = String::from("t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n");
    let o = match find_periodic_orbit(&lp, &SVector::zeros(), &sh) {
        Ok(o) => o,
        Err(e) => {
            r.message = Some(e.to_string());
            return (r, csv);
        }
    };
    for (t, x) in o.times.iter().zip(&o.samples) {
        csv.push_str(&format!(
            "{t:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e}\n",
            x[0],
            x[1],
            x[2],
            x[6].to_degrees(),
            x[7].to_degrees(),
            x[8].to_degrees()
        ));
    }
    r.found = true;
    r.newton_iterations = Some(o.iterations);
    let mut mus: Vec<[f64; 2]> = o.multipliers.iter().map(|z| [z.re, z.im]).collect();
    mus.sort_by(|a, b| {
        b[0].hypot(b[1])
            .total_cmp(&a[0].hypot(a[1]))
            .then(b[0].total_cmp(&a[0]))
            .then(b[1].total_cmp(&a[1]))
    });
    r.multipliers = mus;
    r.max_mu = Some(o.spectral_radius());
    r.decay_rate = Some(o.decay_rate());
    let mean = o.mean();
    r.mean_offset = Some(Vector3::new(mean[0], mean[1], mean[2]).norm());
    r.mean_pitch_deg = Some(mean[7].to_degrees());
    r.peak_unclipped_v = Some(lp.peak_unclipped(&o.samples));
    r.pitch_ripple_deg = o.ripple(7).ok().map(f64::to_degrees);
    match o.ripple_bounds(&lp, 7, &sh.integrator) {
        Ok((_, hi)) => r.pitch_ripple_upper_deg = Some(hi.to_degrees()),
        Err(e) => r.message = Some(format!("the ripple's upper end: {e}")),
    }
    match spectral_radius_with_error(&lp, &o, &sh, 100.0) {
        Ok(rho) => {
            r.max_mu_error = Some(rho.error);
            r.stable = rho.stable();
        }
        Err(e) => {
            r.message = Some(format!(
                "the error bar of max|μ| could not be estimated: {e}"
            ))
        }
    }
    (r, csv)
}

/// Step 5's report from the search's result.
pub(super) fn breaking_report(b: &FloquetBreak, from_data: bool) -> BreakingReport {
    BreakingReport {
        lowest_stable_hz: b.stable_hz,
        ratio: b.stable.0,
        max_mu: b.stable.1,
        peak_unclipped_v: b.stable.2,
        highest_unstable_hz: b.unstable_hz,
        scanned_down_to_hz: b.scanned_down_to_hz,
        method: if from_data {
            "sec-4.5/breaking-ratio's Floquet scan and bisection: at each frequency the wing area re-balanced and K_h redesigned on the measured W (held: the data are at one frequency)".into()
        } else {
            "sec-4.5/breaking-ratio's Floquet scan and bisection: at each frequency the wing area re-balanced, the map refitted and K_h redesigned with the same weights".into()
        },
    }
}

/// Step 6: `eq-5.17/sensitivity`'s variants on this insect, each re-balanced.
pub(super) fn sensitivity_report(base: &Morphology) -> Result<SensitivityReport, Error> {
    let mut variants = Vec::new();
    let mut baseline: Option<[f64; 6]> = None;
    let (mut worst, mut signs_kept) = (0.0f64, true);
    for (name, m) in sensitivity_variants(base) {
        let entries = m.balanced().and_then(|m| {
            let w = normalized(&m, &fitted_map(&m)?.w);
            Ok(SENSITIVITY_ENTRIES.map(|(r, c, _)| w[(r, c)]))
        });
        match entries {
            Ok(e) => {
                if let Some(b) = baseline {
                    for j in 0..6 {
                        worst = worst.max(((e[j] - b[j]) / b[j]).abs());
                        signs_kept &= e[j] * b[j] > 0.0;
                    }
                } else {
                    baseline = Some(e);
                }
                variants.push(SensitivityRow {
                    variant: name.into(),
                    entries: Some(e),
                    message: None,
                });
            }
            Err(e) => {
                // The baseline itself was balanced in step 1; a variant may not balance.
                signs_kept = false;
                variants.push(SensitivityRow {
                    variant: name.into(),
                    entries: None,
                    message: Some(e.to_string()),
                });
            }
        }
    }
    Ok(SensitivityReport {
        entries: SENSITIVITY_ENTRIES.map(|(_, _, n)| n.to_string()),
        variants,
        max_relative_change: worst,
        signs_kept,
    })
}
