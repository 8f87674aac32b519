//! §5.4.2's reason for the pitch entries of (5.52) (erratum E33): "the pitch torque `τ̄_y`
//! is affected by both the duty cycle `d` and the voltage offset `δV₀`. This is to be
//! expected since they both affect the offset of the stroke angle,
//! `Φ_off = K(V_a(2d − 1) + δV₀)`", with (5.52) printing `τ_y/d = τ_y/δ = −0.3τ₀`.
//!
//! By `Φ_off`, `∂Φ_off/∂d = 2KV_a = 2KV₀` and `∂Φ_off/∂δ = KV₀` at `v₀` (rad per unit
//! parameter), so if the offset were the mechanism `τ_y/d = 2τ_y/δ`. A constant voltage
//! `δV₀` shifts the linear actuator's steady state rigidly by `KV₀δ`, so `δ` acts through
//! the offset alone; `d` also reshapes the stroke (a faster and a slower half-stroke).
//! Measured per wing (the left wing's columns), with the pure offset's torque
//! `∂τ_y/∂Φ` (the steady state shifted rigidly) as the yardstick, in three `Q` regimes.
//!
//! Units: `τ₀ = mg r̂₂R` as (5.52), angles rad.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::morphology::Morphology;
use crate::mfi::pwm::{PwmActuator, PwmInsect, PwmParams, v0};
use crate::numerics::quadrature::GaussLegendre;
use nalgebra::{SVector, Vector2};

/// Step of the central differences in `d`, `δ` and the rigid shift (rad).
const H: f64 = 1e-4;

/// Mean `τ_y` (N·m) over the steady state of `v`, with the left wing's stroke shifted
/// rigidly by `shift` rad: the same Gauss–Legendre rule as `PwmInsect::mean_wrench`
/// (16 nodes between the switches and reversals; a rigid shift moves no reversal).
fn mean_tau_y(ins: &PwmInsect, v: &SVector<f64, 6>, shift: f64) -> Result<f64, Error> {
    let (pl, pr) = PwmParams::split(v);
    let (sl, sr) = (ins.steady_state(&pl)?, ins.steady_state(&pr)?);
    let mut cuts = vec![0.0, pl.duty, pr.duty, 1.0];
    cuts.extend(ins.reversals(&sl));
    cuts.extend(ins.reversals(&sr));
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-14);
    let gl = GaussLegendre::cached(16)?;
    let t = ins.period();
    let mut acc = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
            let s = (a + (b - a) * x) * t;
            let l = sl.at(s) + Vector2::new(shift, 0.0);
            acc += ins.wrench(&l, &sr.at(s))[4] * ((b - a) * wt);
        }
    }
    Ok(acc)
}

/// Mean stroke angle of the left wing's steady state (rad), 8192 samples of a period
/// (the closed form is `a_DC = K(V_a(2d − 1) + V_off)`, (5.51)).
fn mean_stroke(ins: &PwmInsect, v: &SVector<f64, 6>) -> Result<f64, Error> {
    let (pl, _) = PwmParams::split(v);
    let ss = ins.steady_state(&pl)?;
    let n = 8192;
    let t = ins.period();
    Ok((0..n)
        .map(|i| ss.at(t * i as f64 / n as f64)[0])
        .sum::<f64>()
        / n as f64)
}

/// `sec-5.4.2/pitch-offset` (E33).
pub fn pitch_offset() -> Result<Evidence, Error> {
    let mut e = Evidence::new(
        "sec-5.4.2/pitch-offset",
        "§5.4.2: d and δ both move the stroke offset (∂Φ_off/∂d = 2∂Φ_off/∂δ, as printed), and δ's pitch torque is the offset's, but d's is not: τ_y/d is a small fraction of the 2τ_y/δ the offset predicts, and not the printed τ_y/d = τ_y/δ",
    )
    .reading("ω₀ = 2π·150 rad/s, K = 1 rad/V, V₀ set for a 120° stroke at each Q, A balancing f̄_z(v₀) = mg (PwmInsect::new); left-wing columns at v₀ = (½, ½, 0, 0, 0, 0), central differences h = 1e-4; the pure offset's torque from the steady state shifted rigidly");
    let (mut worst_formula, mut worst_delta, mut largest_ratio) = (0.0f64, 0.0f64, 0.0f64);
    for q in [2.0, 3.0, 6.0] {
        let act = PwmActuator {
            q,
            ..PwmActuator::blowfly()
        };
        let ins = PwmInsect::new(Morphology::blowfly()?, act)?;
        let t0 = ins.tau0();
        let at = |i: usize, h: f64| {
            let mut v = v0();
            v[i] += h;
            v
        };
        let (id, idelta) = (0usize, 4usize);
        let dty_dd = (mean_tau_y(&ins, &at(id, H), 0.0)? - mean_tau_y(&ins, &at(id, -H), 0.0)?)
            / (2.0 * H)
            / t0;
        let dty_ddelta = (mean_tau_y(&ins, &at(idelta, H), 0.0)?
            - mean_tau_y(&ins, &at(idelta, -H), 0.0)?)
            / (2.0 * H)
            / t0;
        let dty_dphi =
            (mean_tau_y(&ins, &v0(), H)? - mean_tau_y(&ins, &v0(), -H)?) / (2.0 * H) / t0;
        let dphi_dd =
            (mean_stroke(&ins, &at(id, H))? - mean_stroke(&ins, &at(id, -H))?) / (2.0 * H);
        let dphi_ddelta =
            (mean_stroke(&ins, &at(idelta, H))? - mean_stroke(&ins, &at(idelta, -H))?) / (2.0 * H);
        let kv0 = ins.actuator.gain * ins.voltage;
        worst_formula = worst_formula
            .max((dphi_dd / (2.0 * kv0) - 1.0).abs())
            .max((dphi_ddelta / kv0 - 1.0).abs());
        worst_delta = worst_delta.max((dty_ddelta / (dty_dphi * dphi_ddelta) - 1.0).abs());
        let ratio = dty_dd / dty_ddelta;
        largest_ratio = largest_ratio.max(ratio.abs());
        let tag = format!("Q = {q}");
        e = e
            .figure(format!("τ_y/d_l, τ₀ ({tag})"), dty_dd)
            .figure(format!("τ_y/δ_l, τ₀ ({tag})"), dty_ddelta)
            .figure(format!("∂τ_y/∂Φ (rigid offset), τ₀/rad ({tag})"), dty_dphi)
            .figure(format!("∂Φ_off/∂d / KV₀ ({tag})"), dphi_dd / kv0)
            .figure(format!("∂Φ_off/∂δ / KV₀ ({tag})"), dphi_ddelta / kv0)
            .figure(format!("(τ_y/d)/(τ_y/δ) ({tag})"), ratio)
            .figure(
                format!("share of τ_y/d the offset explains, (τ_y/d)/(∂τ_y/∂Φ·∂Φ_off/∂d) ({tag})"),
                dty_dd / (dty_dphi * dphi_dd),
            );
    }
    Ok(e
        .at_most(
            "Φ_off = K(V_a(2d − 1) + δV₀): ∂Φ_off/∂d = 2KV₀ and ∂Φ_off/∂δ = KV₀ to 1e-6 relative at every Q (the print holds)",
            "(5.51)'s a_DC; central differences h = 1e-4 of an affine function of d and δ, and a mean over 8192 samples of a piecewise-exponential steady state (error ≈ 1e-8)",
            worst_formula,
            1e-6,
        )
        .demonstration()
        .at_most(
            "δ acts through the offset alone: τ_y/δ = ∂τ_y/∂Φ · ∂Φ_off/∂δ to 1e-6 relative at every Q",
            "a constant voltage shifts the linear actuator's steady state rigidly (superposition); central differences h = 1e-4, truncation ≈ h² ≈ 1e-8",
            worst_delta,
            1e-6,
        )
        .demonstration()
        .below(
            "|(τ_y/d)/(τ_y/δ)| < 0.5 at every Q: neither the offset's 2 nor the printed 1; an erratum must be seen",
            "§5.4.2's reason (τ_y/d = 2τ_y/δ) and (5.52) (τ_y/d = τ_y/δ); 0.5 a chosen threshold, a quarter of the offset's prediction",
            largest_ratio,
            0.5,
        )
        .demonstration()
        .erratum("E33"))
}
