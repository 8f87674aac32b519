//! §1.2 ¶4, §5.4.2 and §5.5 ¶4 on the PWM wing's map (5.52): rank five on its controlled
//! rows, and its authority against the 2-DOF wing's map (5.17) (erratum E45).
//!
//! - `eq-5.52/five-dof`: the singular values of the five controlled rows
//!   `(f_x, f_z, τ_x, τ_y, τ_z)` of the PWM map, for the exact Jacobian at `v₀` and for the
//!   fitted map the hover design (5.53) uses. "Rank five" is `σ₅ > 0`, decided against the
//!   map's numerical error through Weyl's inequality `|σ_k(A) − σ_k(B)| ≤ ‖A − B‖₂ ≤ ‖A − B‖_F`:
//!   for the Jacobian, two resolutions (step 1e-4 with 16 Gauss nodes per piece against step
//!   1e-3 with 48). For the fit, Weyl's bound from a second sampling is larger than `σ₅`
//!   (the fit's `f_z` and `τ_x` columns move with the samples, E14), so the fit's error is
//!   `σ₅`'s own spread over eight other samplings (seeds 518–525).
//! - `sec-5.5/pwm-authority`: "the magnitude of the inputs controlling these five degree of
//!   freedom is decreased if compared with a two-degree of freedom wing analog control"
//!   (§1.2 ¶4; §5.5 ¶4: "the torque and force generation mechanisms are smaller in
//!   magnitude"). The reach of a component over a box is `max |w̄_i(v) − w̄_i(centre)|`:
//!   measured on the exact mean wrench at the 64 vertices and the 200 fit samples of each
//!   box, and predicted by the fitted map as `b·Σ_k |W_ik|`. The boxes are the thesis's own:
//!   `‖v‖∞ ≤ 1` for the 2-DOF wing (§5.1, Figure 5.3: where (5.17) "is quite accurate") and
//!   `‖v − v₀‖∞ ≤ 0.2` for the PWM wing (§5.4.2: where (5.52) is fitted, "to avoid
//!   nonlinearities or unfeasible wing trajectories").
//!
//! Units: forces in `f₀ = mg`; torques in `mgR` for both wings (the PWM map's own unit
//! `τ₀ = mg r̂₂R` is converted by the factor `r̂₂`). Signs do not enter (reaches are
//! magnitudes).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::map::{SEED, fit_map, normalized};
use crate::mfi::morphology::Morphology;
use crate::mfi::pwm::{BOX, PwmInsect, fit_pwm_map, v0};
use crate::mfi::scenario::{MAP_SAMPLES, fitted_map};
use crate::mfi::wrench::mean_wrench;
use crate::numerics::differences::central_jacobian;
use crate::numerics::linalg::singular_values;
use nalgebra::{DMatrix, SMatrix, SVector};

/// The five controlled rows `(f_x, f_z, τ_x, τ_y, τ_z)` of a wrench map.
pub const CONTROLLED: [usize; 5] = [0, 2, 3, 4, 5];

/// Component names, rows of the wrench.
const NAMES: [&str; 6] = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];

/// Singular values (descending) of the five controlled rows of `w`.
fn controlled_singular_values(w: &SMatrix<f64, 6, 6>) -> Result<Vec<f64>, Error> {
    let d = DMatrix::from_fn(5, 6, |i, j| w[(CONTROLLED[i], j)]);
    let mut s: Vec<f64> = singular_values(&d)?.iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(s)
}

/// Frobenius norm of the five controlled rows of `a − b`: a bound on `‖a − b‖₂` there.
fn controlled_distance(a: &SMatrix<f64, 6, 6>, b: &SMatrix<f64, 6, 6>) -> f64 {
    CONTROLLED
        .iter()
        .flat_map(|&i| (0..6).map(move |k| (i, k)))
        .map(|(i, k)| (a[(i, k)] - b[(i, k)]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// `W` of the PWM wing in units `f₀` (forces) and `τ₀ = mg r̂₂R` (torques), (5.52)'s units.
fn pwm_normalized(ins: &PwmInsect, w: &SMatrix<f64, 6, 6>) -> SMatrix<f64, 6, 6> {
    let (f0, t0) = (ins.morphology.f0(), ins.tau0());
    SMatrix::<f64, 6, 6>::from_fn(|i, k| w[(i, k)] / if i < 3 { f0 } else { t0 })
}

/// `eq-5.52/five-dof`: the PWM map has rank five on its controlled rows.
pub fn five_dof() -> Result<Evidence, Error> {
    let ins = PwmInsect::blowfly()?;
    let jac = |nodes: usize, h: f64| -> Result<SMatrix<f64, 6, 6>, Error> {
        let j = central_jacobian(|v| ins.mean_wrench_with(v, nodes), &v0(), h)?;
        Ok(pwm_normalized(&ins, &j))
    };
    let j = jac(16, 1e-4)?;
    let j_other = jac(48, 1e-3)?;
    let fit = pwm_normalized(&ins, &fit_pwm_map(&ins, MAP_SAMPLES, SEED)?.w);
    let fit_other = pwm_normalized(&ins, &fit_pwm_map(&ins, MAP_SAMPLES, SEED + 1)?.w);
    let (sj, sf) = (
        controlled_singular_values(&j)?,
        controlled_singular_values(&fit)?,
    );
    let err_j = controlled_distance(&j, &j_other);
    let weyl_f = controlled_distance(&fit, &fit_other);
    // The fit's σ₅ over eight other samplings: its own sampling spread.
    let mut err_f = 0.0f64;
    for seed in SEED + 1..=SEED + 8 {
        let w = pwm_normalized(&ins, &fit_pwm_map(&ins, MAP_SAMPLES, seed)?.w);
        err_f = err_f.max((controlled_singular_values(&w)?[4] - sf[4]).abs());
    }
    let mut e = Evidence::new(
        "eq-5.52/five-dof",
        "the PWM wing's map (5.52) has rank five on its controlled rows (f_x, f_z, τ_x, τ_y, τ_z): the fifth singular value exceeds the map's numerical error, for the exact Jacobian at v₀ and for the fitted map",
    )
    .reading("units f₀ = mg and τ₀ = mg r̂₂R (5.52); σ_k of the 5×6 block of the controlled rows; the error of a singular value is bounded by Weyl's inequality, |Δσ_k| ≤ ‖ΔW‖₂ ≤ ‖ΔW‖_F, with ΔW the difference of two resolutions (Jacobian: step 1e-4 and 16 Gauss nodes per piece against step 1e-3 and 48); the fit's σ₅ error is its largest change over eight other samplings (seeds 518–525, 200 samples each in ‖v − v₀‖∞ ≤ 0.2): Weyl's bound from two samplings, ‖W(517) − W(518)‖_F, is a figure, larger than σ₅, because the fit's f_z and τ_x columns move with the samples (the map is not linear in d there, E14), which moves σ₁ and σ₂ but hardly σ₅");
    for (k, s) in sj.iter().enumerate() {
        e = e.figure(
            format!("σ{} of the controlled rows, exact Jacobian", k + 1),
            *s,
        );
    }
    for (k, s) in sf.iter().enumerate() {
        e = e.figure(format!("σ{} of the controlled rows, fitted map", k + 1), *s);
    }
    Ok(e
        .figure("σ5/σ1, exact Jacobian", sj[4] / sj[0])
        .figure("σ5/σ1, fitted map", sf[4] / sf[0])
        .figure("‖ΔW‖_F on the controlled rows, two fits (seeds 517, 518): Weyl's bound", weyl_f)
        .figure("largest |Δσ5| of the fit over seeds 518–525", err_f)
        .diagnostic("‖ΔW‖_F on the controlled rows, two Jacobian resolutions", err_j)
        .above(
            "σ5 of the exact Jacobian's controlled rows > 0",
            "§1.2 ¶4, §5.4.2, §5.5 ¶4: the PWM wing 'can still ensure controllability of five independent degrees of freedom': rank five of the map from v to the five controlled components",
            sj[4],
            0.0,
        )
        .error(err_j, "Weyl: ‖J(h = 1e-4, 16 nodes) − J(h = 1e-3, 48 nodes)‖_F on the controlled rows")
        .above(
            "σ5 of the fitted map's controlled rows > 0",
            "as above, for the map the hover design (5.53) inverts",
            sf[4],
            0.0,
        )
        .error(err_f, "the fit's sampling error of σ5: its largest change over seeds 518–525 (200 samples each)"))
}

/// The reach of every component over the samples `ws` about `centre`: `max |w_i − centre_i|`.
fn measured_reach(ws: &[SVector<f64, 6>], centre: &SVector<f64, 6>) -> [f64; 6] {
    let mut r = [0.0f64; 6];
    for w in ws {
        for i in 0..6 {
            r[i] = r[i].max((w[i] - centre[i]).abs());
        }
    }
    r
}

/// The reach `b·Σ_k |W_ik|` of the affine map `W` over the box of half-width `b`.
fn linear_reach(w: &SMatrix<f64, 6, 6>, b: f64) -> [f64; 6] {
    let mut r = [0.0f64; 6];
    for (i, ri) in r.iter_mut().enumerate() {
        *ri = b * (0..6).map(|k| w[(i, k)].abs()).sum::<f64>();
    }
    r
}

/// The 64 vertices of the box `‖v − centre‖∞ ≤ b`.
fn vertices(centre: &SVector<f64, 6>, b: f64) -> Vec<SVector<f64, 6>> {
    (0..64u32)
        .map(|bits| {
            SVector::<f64, 6>::from_fn(|k, _| centre[k] + if bits >> k & 1 == 1 { b } else { -b })
        })
        .collect()
}

/// The 2-DOF wing's mean-wrench reach over `‖v‖∞ ≤ 1` (units `f₀`, `mgR`): measured on the
/// exact mean wrench (5.7) at the box's 64 vertices and the 200 samples of the fit (seed
/// 517), and predicted by the fitted map (5.16) (seeds 517 and 518).
pub fn two_dof_reach(m: &Morphology) -> Result<Reach, Error> {
    let fit = fitted_map(m)?;
    let other = fit_map(m, MAP_SAMPLES, SEED + 1)?;
    let centre = normalize_2dof(m, &mean_wrench(m, &SVector::zeros())?.wrench);
    let mut ws = Vec::new();
    for v in vertices(&SVector::zeros(), 1.0) {
        ws.push(normalize_2dof(m, &mean_wrench(m, &v)?.wrench));
    }
    for (_, w, _) in &fit.samples {
        ws.push(normalize_2dof(m, w));
    }
    Ok(Reach {
        measured: measured_reach(&ws, &centre),
        fitted: linear_reach(&normalized(m, &fit.w), 1.0),
        fitted_other: linear_reach(&normalized(m, &other.w), 1.0),
    })
}

/// A wing's reach per wrench component (units `f₀`, `mgR`), see [`two_dof_reach`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Measured on the exact mean wrench at the box's vertices and the fit's samples.
    pub measured: [f64; 6],
    /// Predicted by the fitted map (seed 517), `b·Σ_k |W_ik|`.
    pub fitted: [f64; 6],
    /// The same with the map fitted on seed 518 (the fit's sampling error).
    pub fitted_other: [f64; 6],
}

fn normalize_2dof(m: &Morphology, w: &SVector<f64, 6>) -> SVector<f64, 6> {
    SVector::<f64, 6>::from_fn(|i, _| w[i] / if i < 3 { m.f0() } else { m.tau0() })
}

/// The PWM wing's reach over `‖v − v₀‖∞ ≤ 0.2`, in units `f₀` and `mgR` (as
/// [`two_dof_reach`]), and the fitted `W` in `f₀`, `mgR`.
fn pwm_reach(ins: &PwmInsect) -> Result<(Reach, SMatrix<f64, 6, 6>), Error> {
    let m = &ins.morphology;
    let fit = fit_pwm_map(ins, MAP_SAMPLES, SEED)?;
    let other = fit_pwm_map(ins, MAP_SAMPLES, SEED + 1)?;
    let centre = normalize_2dof(m, &ins.mean_wrench(&v0())?);
    let mut ws = Vec::new();
    for v in vertices(&v0(), BOX) {
        ws.push(normalize_2dof(m, &ins.mean_wrench(&v)?));
    }
    for (_, w, _) in &fit.samples {
        ws.push(normalize_2dof(m, w));
    }
    let wn = normalized(m, &fit.w);
    Ok((
        Reach {
            measured: measured_reach(&ws, &centre),
            fitted: linear_reach(&wn, BOX),
            fitted_other: linear_reach(&normalized(m, &other.w), BOX),
        },
        wn,
    ))
}

/// `sec-5.5/pwm-authority` (E45): the PWM wing's reach against the 2-DOF wing's, per
/// component.
pub fn pwm_authority() -> Result<Evidence, Error> {
    let ins = PwmInsect::blowfly()?;
    let m = Morphology::blowfly()?;
    let r2 = two_dof_reach(&m)?;
    let (r2_meas, r2_lin, r2_lin_other) = (r2.measured, r2.fitted, r2.fitted_other);
    let (rp, wp) = pwm_reach(&ins)?;
    let (rp_meas, rp_lin, rp_lin_other) = (rp.measured, rp.fitted, rp.fitted_other);
    let mut e = Evidence::new(
        "sec-5.5/pwm-authority",
        "§1.2 ¶4 and §5.5 ¶4: the PWM wing's reachable mean wrench is smaller than the 2-DOF wing's, each on the box where the thesis uses its map; true for f_x, τ_y and τ_z, false for f_z and τ_x, which the PWM wing reaches further",
    )
    .erratum("E45")
    .reading("reach of a component = max |w̄_i(v) − w̄_i(centre)| over the box, measured on the exact mean wrench at the box's 64 vertices and its 200 fit samples; 2-DOF: (5.7) over ‖v‖∞ ≤ 1 (§5.1, Figure 5.3); PWM: (5.36)–(5.37) on the actuator's steady state over ‖v − v₀‖∞ ≤ 0.2 (§5.4.2); the fitted maps predict b·Σ_k|W_ik|; units f₀ = mg, and mgR for the torques of both wings; ratio = PWM reach / 2-DOF reach");
    let mut decreased = Vec::new();
    let mut increased = Vec::new();
    let mut checks = Vec::new();
    for &i in &CONTROLLED {
        let n = NAMES[i];
        let ratio = rp_meas[i] / r2_meas[i];
        let ratio_lin = rp_lin[i] / r2_lin[i];
        let ratio_other = rp_lin_other[i] / r2_lin_other[i];
        // The uncertainty of the ratio: exact against linear reading, and the fit's sampling.
        let err = (ratio - ratio_lin).abs() + (ratio_lin - ratio_other).abs();
        // The PWM box's half-width at which its linear reach equals the 2-DOF's.
        let row: f64 = (0..6).map(|k| wp[(i, k)].abs()).sum();
        let break_even = r2_lin[i] / row;
        e = e
            .figure(format!("{n} reach, 2-DOF, measured"), r2_meas[i])
            .figure(format!("{n} reach, 2-DOF, fitted map"), r2_lin[i])
            .figure(format!("{n} reach, PWM, measured"), rp_meas[i])
            .figure(format!("{n} reach, PWM, fitted map"), rp_lin[i])
            .figure(format!("{n} reach ratio PWM/2-DOF, measured"), ratio)
            .figure(format!("{n} reach ratio PWM/2-DOF, fitted maps"), ratio_lin)
            .figure(
                format!("{n}: PWM box half-width where the fitted reaches are equal"),
                break_even,
            )
            .diagnostic(format!("{n} reach ratio, error"), err);
        if ratio < 1.0 {
            decreased.push(n);
        } else {
            increased.push(n);
        }
        checks.push((n, ratio, err));
    }
    for (n, ratio, err) in checks {
        e = if ["f_x", "τ_y", "τ_z"].contains(&n) {
            e.below(
                format!("{n}: PWM reach / 2-DOF reach < 1"),
                "§1.2 ¶4, §5.5 ¶4: the PWM wing's authority 'decreases': holds for this component",
                ratio,
                1.0,
            )
        } else {
            e.above(
                format!("{n}: PWM reach / 2-DOF reach > 1"),
                "§1.2 ¶4, §5.5 ¶4 claim < 1 for every component: this one is the erratum (E45)",
                ratio,
                1.0,
            )
        }
        .error(err, "|measured ratio − fitted maps' ratio| + |fitted ratio, seed 517 − seed 518|: the linear reading and the fit's sampling");
    }
    Ok(e.figure(
        "components with a smaller PWM reach",
        decreased.len() as f64,
    )
    .reading(format!(
        "smaller with the PWM wing: {}; larger: {}",
        decreased.join(", "),
        increased.join(", ")
    )))
}
