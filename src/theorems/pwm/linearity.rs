//! §5.4.2, Figure 5.9: "The validity of a linear approximation of the mean wrench is
//! illustrated in Figure 5.9", judged by a stated criterion (erratum E14).
//!
//! **Criterion.** A component of the PWM wing's mean wrench is *linear* on a box when the
//! affine least-squares fit explains at least 90 % of its variance over uniform samples of
//! the box, `R² ≥ 0.9`. Then the unexplained rms is at most `√(1 − 0.9) = 32 %` of the
//! component's spread, inside the factor ½ by which an LQR design such as (5.53) tolerates a
//! channel's gain being smaller than modelled (its guaranteed gain margin [½, ∞)): a map
//! valid at this level can stand in for the wing in the design. (The crate reads Figure 5.3's
//! "quite accurate" for the 2-DOF map as `R² ≥ 0.95`; the 0.95 verdicts are figures here.)
//! The least-squares fit has the largest `R²` of any affine map on the same samples, so a
//! component below 0.9 is not linear in this sense under any linear map, (5.52) included.
//!
//! **Range.** The thesis's box `‖v − v₀‖∞ ≤ 0.2` (§5.4.2), 200 uniform samples as Figure 5.9
//! (seed 517), `v = (d_l, d_r, ν_l, ν_r, δ_l, δ_r)`. The `R²`'s sampling error is the largest
//! change over eight other seeds (518–525). The half box `‖v − v₀‖∞ ≤ 0.1` is a second regime
//! (figures). `R²` of the linearization at `v₀` (the exact Jacobian) is a figure beside the
//! fit's.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::map::{MapFit, SEED, fit_pairs, unit_box_samples};
use crate::mfi::pwm::{BOX, PwmInsect, jacobian_at_v0, v0};
use crate::mfi::scenario::MAP_SAMPLES;
use nalgebra::SVector;

/// The `R²` level read as "linear" (module docs).
pub const LINEAR_R2: f64 = 0.9;

/// Component names, rows of the wrench.
const NAMES: [&str; 6] = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];

/// The affine fit of the PWM mean wrench on `n` samples uniform in `‖v − v₀‖∞ ≤ b` (seed).
fn fit_on_box(ins: &PwmInsect, b: f64, seed: u64) -> Result<MapFit, Error> {
    let dvs: Vec<SVector<f64, 6>> = unit_box_samples(MAP_SAMPLES, seed)?
        .into_iter()
        .map(|u| u * b)
        .collect();
    let mut ws = Vec::with_capacity(dvs.len());
    for dv in &dvs {
        ws.push(ins.mean_wrench(&(v0() + dv))?);
    }
    fit_pairs(&dvs, &ws)
}

/// `R²` per component of the linearization `w̄(v₀) + J(v − v₀)` on the fit's samples.
fn jacobian_r2(fit: &MapFit, w0: &SVector<f64, 6>, j: &nalgebra::SMatrix<f64, 6, 6>) -> [f64; 6] {
    let n = fit.samples.len() as f64;
    let mut out = [0.0; 6];
    for (i, o) in out.iter_mut().enumerate() {
        let mean = fit.samples.iter().map(|(_, w, _)| w[i]).sum::<f64>() / n;
        let (mut ss_res, mut ss_tot) = (0.0, 0.0);
        for (dv, w, _) in &fit.samples {
            let pred = w0[i] + (j * dv)[i];
            ss_res += (w[i] - pred).powi(2);
            ss_tot += (w[i] - mean).powi(2);
        }
        *o = 1.0 - ss_res / ss_tot;
    }
    out
}

/// `fig-5.9/linearity` (E14).
pub fn linearity() -> Result<Evidence, Error> {
    let ins = PwmInsect::blowfly()?;
    let w0 = ins.mean_wrench(&v0())?;
    let j = jacobian_at_v0(&ins)?;
    let mut e = Evidence::new(
        "fig-5.9/linearity",
        "Figure 5.9's 'validity of a linear approximation' of the PWM wing's mean wrench over ‖v − v₀‖∞ ≤ 0.2, read as R² ≥ 0.9 of the best affine fit: f_x, τ_y and τ_z are linear, f_z and τ_x are not (the duty cycle's nonlinearity, E14)",
    )
    .erratum("E14")
    .reading("R² of the affine least-squares fit on 200 uniform samples (seed 517) of each box, v = (d_l, d_r, ν_l, ν_r, δ_l, δ_r); 'linear' is R² ≥ 0.9 (module docs: unexplained rms ≤ 32 % of the spread, inside LQR's gain margin ½); the sampling error is the largest change of R² over seeds 518–525; R² of the exact linearization at v₀ beside it; the half box ‖v − v₀‖∞ ≤ 0.1 as a second regime");
    let mut per_box = Vec::new();
    for (label, b) in [("‖v − v₀‖∞ ≤ 0.2", BOX), ("‖v − v₀‖∞ ≤ 0.1", 0.5 * BOX)]
    {
        let fit = fit_on_box(&ins, b, SEED)?;
        let mut err = [0.0f64; 6];
        for seed in SEED + 1..=SEED + 8 {
            let other = fit_on_box(&ins, b, seed)?;
            for (i, x) in err.iter_mut().enumerate() {
                *x = x.max((other.r_squared[i] - fit.r_squared[i]).abs());
            }
        }
        let jr = jacobian_r2(&fit, &w0, &j);
        let linear: Vec<&str> = [0usize, 2, 3, 4, 5]
            .into_iter()
            .filter(|&i| fit.r_squared[i] >= LINEAR_R2)
            .map(|i| NAMES[i])
            .collect();
        for i in 0..6 {
            e = e
                .figure(format!("R² {} ({label})", NAMES[i]), fit.r_squared[i])
                .figure(
                    format!("R² {} of the linearization at v₀ ({label})", NAMES[i]),
                    jr[i],
                )
                .diagnostic(format!("R² {} sampling error ({label})", NAMES[i]), err[i]);
        }
        e = e
            .figure(
                format!("controlled components with R² ≥ 0.9 ({label})"),
                linear.len() as f64,
            )
            .figure(
                format!("controlled components with R² ≥ 0.95 ({label})"),
                [0usize, 2, 3, 4, 5]
                    .into_iter()
                    .filter(|&i| fit.r_squared[i] >= 0.95)
                    .count() as f64,
            )
            .reading(format!(
                "linear at R² ≥ 0.9 on {label}: {}",
                linear.join(", ")
            ));
        per_box.push((fit.r_squared, err));
    }
    let (r2, err) = per_box[0];
    for i in [0usize, 2, 3, 4, 5] {
        e = if [0usize, 4, 5].contains(&i) {
            e.at_least(
                format!("{}: R² ≥ 0.9 on ‖v − v₀‖∞ ≤ 0.2", NAMES[i]),
                "§5.4.2, Figure 5.9: the linear approximation (5.52) is valid for this component (R² ≥ 0.9, module docs)",
                r2[i],
                LINEAR_R2,
            )
        } else {
            e.below(
                format!("{}: R² < 0.9 on ‖v − v₀‖∞ ≤ 0.2", NAMES[i]),
                "§5.4.2, Figure 5.9 claim validity for every component: this one is not linear on the thesis's box (E14)",
                r2[i],
                LINEAR_R2,
            )
        }
        .error(err[i], "the fit's sampling error: the largest |ΔR²| over seeds 518–525 (200 samples each)");
    }
    Ok(e)
}
