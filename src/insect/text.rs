//! The report as JSON (`--json`) and as text.

use super::InsectReport;
use super::map::{MapSource, RANK_LEVEL};
use crate::error::Error;

/// A number for the text report: 3 significant digits.
pub(super) fn n3(x: f64) -> String {
    crate::evidence::round_sig(x, 3, 0.0)
}

fn opt(x: Option<f64>) -> String {
    x.map_or("—".into(), n3)
}

impl InsectReport {
    /// The JSON `--json` writes (pretty, one trailing newline).
    pub fn json(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(self)
            .map(|s| s + "\n")
            .map_err(|e| Error::Config {
                message: format!("cannot serialize the report: {e}"),
            })
    }

    /// The readable report.
    pub fn text(&self) -> String {
        let m = &self.morphology;
        let b = &self.balance;
        let mut s = String::new();
        let mut line = |t: String| {
            s.push_str(&t);
            s.push('\n');
        };
        line(format!("insect: {}", self.name));
        line(format!(
            "  m = {} kg, R = {} m, f = {} Hz, tilt = {} rad",
            n3(m.mass),
            n3(m.wing_length),
            n3(m.wingbeat_frequency),
            n3(m.stroke_plane_tilt)
        ));
        if !m.coefficients.is_thesis() {
            // Said only when it is not (3.2), so the thesis's insects' reports are unchanged.
            line(format!(
                "  force coefficients: {} (not (3.2); src/mfi/coefficients.rs)",
                m.coefficients.name()
            ));
        }
        line("1. wing area (§5.1: w̄(0) = mg ẑ)".into());
        line(format!(
            "  {} A_w = {} m² (given {}), lift/weight = {}, aspect ratio R²/A_w = {}",
            if b.balanced { "balanced:" } else { "given:" },
            n3(b.wing_area),
            n3(b.given_wing_area),
            crate::evidence::round_sig(b.lift_over_weight, 6, 0.0),
            n3(b.aspect_ratio)
        ));
        line(format!(
            "  w̄(0)/(f₀, τ₀) = [{}]",
            b.mean_wrench_at_zero.map(n3).join(", ")
        ));
        let mp = &self.map;
        line(format!(
            "2. mean-wrench map (5.16), {}",
            match &mp.source {
                MapSource::Model { samples } => format!("model, {samples} samples"),
                MapSource::Data { file, samples } => format!("data {file}, {samples} samples"),
            }
        ));
        line(format!(
            "  R² (f_x f_y f_z τ_x τ_y τ_z) = [{}]",
            mp.r_squared.map(n3).join(", ")
        ));
        for (i, row) in ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"]
            .iter()
            .enumerate()
        {
            line(format!("  W[{row}] = [{}]", mp.w[i].map(n3).join(", ")));
        }
        line(format!(
            "  singular values = [{}], rank {} at {} %",
            mp.singular_values.map(n3).join(", "),
            mp.rank,
            RANK_LEVEL * 100.0
        ));
        line(match (mp.decoupling_residual, &mp.decoupling_error) {
            (Some(r), _) => format!(
                "  five controllable DOF ({}): decoupling (5.18) residual {}",
                mp.controllable.join(", "),
                n3(r)
            ),
            (None, Some(e)) => format!("  five controllable DOF: no decoupling (5.18): {e}"),
            _ => "  five controllable DOF: —".into(),
        });
        let c = &self.control;
        line("3. hover LQR (5.21)–(5.22)".into());
        line(format!(
            "  weights: {} m, {} m/s, {}°, {} rad/s, |v| ≤ {}",
            n3(c.weights.position),
            n3(c.weights.velocity),
            n3(c.weights.angle_deg),
            n3(c.weights.rate),
            n3(c.weights.input)
        ));
        line(format!(
            "  controllability rank {}, Riccati residual {}, bandwidth {} rad/s, slowest rate {} 1/s, wingbeat/bandwidth {}, max |K_h| {}",
            c.controllability_rank,
            n3(c.lqr_residual),
            n3(c.bandwidth),
            n3(c.slowest_rate),
            n3(c.wingbeat_over_bandwidth),
            n3(c.max_gain)
        ));
        let o = &self.orbit;
        line("4. exact closed-loop hover orbit (5.23), Figure 5.5".into());
        if o.found {
            line(format!(
                "  max |μ| = {} ± {} ({}), decay rate {} 1/s, Newton {} iterations",
                opt(o.max_mu),
                opt(o.max_mu_error),
                match o.stable {
                    Some(true) => "stable",
                    Some(false) => "unstable",
                    None => "marginal",
                },
                opt(o.decay_rate),
                o.newton_iterations.unwrap_or(0)
            ));
            line(format!(
                "  multipliers |μ| = [{}]",
                o.multipliers
                    .iter()
                    .map(|z| n3(z[0].hypot(z[1])))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
            line(format!(
                "  pitch ripple {}° (upper end {}°), mean |p̄| {} m, mean pitch {}°, peak unclipped ‖v‖∞ {}",
                opt(o.pitch_ripple_deg),
                opt(o.pitch_ripple_upper_deg),
                opt(o.mean_offset),
                opt(o.mean_pitch_deg),
                opt(o.peak_unclipped_v)
            ));
        }
        if let Some(msg) = &o.message {
            line(format!("  note: {msg}"));
        }
        line("5. lowest wingbeat with a stable orbit (§4.5, the breaking ratio)".into());
        match &self.breaking {
            Some(br) => {
                line(format!(
                    "  {} Hz (wingbeat/bandwidth {}, max |μ| {}, peak unclipped ‖v‖∞ {}); {}",
                    n3(br.lowest_stable_hz),
                    n3(br.ratio),
                    n3(br.max_mu),
                    n3(br.peak_unclipped_v),
                    match br.highest_unstable_hz {
                        Some(f) => format!("unstable or lost at {} Hz", n3(f)),
                        None => format!(
                            "stable at every frequency scanned, down to {} Hz",
                            n3(br.scanned_down_to_hz)
                        ),
                    }
                ));
            }
            None => line(format!(
                "  not computed: {}",
                self.breaking_message.as_deref().unwrap_or("—")
            )),
        }
        line("6. sensitivity of W to the unstated parameters (eq-5.17/sensitivity)".into());
        match &self.sensitivity {
            Some(sr) => {
                line(format!("  {:<28} {}", "variant", sr.entries.join("  ")));
                for v in &sr.variants {
                    line(match (&v.entries, &v.message) {
                        (Some(e), _) => format!("  {:<28} {}", v.variant, e.map(n3).join("  ")),
                        (None, m) => format!("  {:<28} {}", v.variant, m.as_deref().unwrap_or("—")),
                    });
                }
                line(format!(
                    "  largest relative change {}, signs kept: {}",
                    n3(sr.max_relative_change),
                    if sr.signs_kept { "yes" } else { "no" }
                ));
            }
            None => {
                line("  not computed: the map is from data (the variants are the model's)".into())
            }
        }
        line(format!("verdict: {}", self.verdict));
        for n in &self.notes {
            line(format!("note: {n}"));
        }
        s
    }
}
