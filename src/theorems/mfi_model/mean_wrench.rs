//! The mean wrench (5.7): converged quadrature, and the accelerations it commands
//! in the unit box (§1.2).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::map::{self, SEED};
use crate::mfi::morphology::Morphology;
use crate::mfi::wrench::{mean_wrench, mean_wrench_with};
use nalgebra::{SVector, Vector3};

/// The mean wrench converges: doubling the nodes per piece changes it by < 1e-10, and it
/// does not depend on where the period starts.
pub fn mean_wrench_convergence() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let vs = map::unit_box_samples(20, SEED + 1)?;
    let (mut change, mut shift) = (0.0f64, 0.0f64);
    let scale = m.f0().max(m.tau0() / m.wing_length);
    for v in &vs {
        let a = mean_wrench_with(&m, v, 48, 0.0)?.wrench;
        let b = mean_wrench_with(&m, v, 96, 0.0)?.wrench;
        let c = mean_wrench_with(&m, v, 48, 0.37)?.wrench;
        let rel = |x: &SVector<f64, 6>| {
            let mut s = *x;
            for i in 3..6 {
                s[i] /= m.wing_length;
            }
            s
        };
        change = change.max(rel(&(a - b)).amax() / scale);
        shift = shift.max(rel(&(a - c)).amax() / scale);
    }
    // Without the kink splitting, for comparison: 256-node trapezoid vs 512.
    let v = vs[0];
    let trap = |n: usize| -> SVector<f64, 6> {
        let mut acc = SVector::<f64, 6>::zeros();
        for k in 0..n {
            acc += crate::mfi::wrench::wrench_at(
                &m,
                &v,
                m.period() * k as f64 / n as f64,
                &Vector3::zeros(),
            );
        }
        acc / n as f64
    };
    let trap_change = (trap(256) - trap(512)).amax() / m.f0();
    Ok(Evidence::new(
        "eq-5.7/convergence",
        "the mean wrench by Gauss–Legendre between the kinks (reversals and the C_T switch; the flip is smooth and not cut) is converged: 48 → 96 nodes per period changes it by < 1e-10",
    )
    .figure_with_floor("max relative change 48 → 96 nodes per period (20 random v)", change, 1e-10)
    .figure_with_floor("max relative change when the period starts at phase 0.37", shift, 1e-10)
    .figure("trapezoid 256 → 512 nodes, no splitting (relative)", trap_change)
    .below("refinement changes < 1e-10", "the crate's quadrature standard for a mean over the wingbeat: a refinement changes it by < 1e-10 relative (a chosen level)", change, 1e-10)
    .regression()
    .below("start-phase invariance < 1e-10", "the integrand is periodic (a chosen level)", shift, 1e-10)
    .regression())
}

/// Error of a maximum over the unit box taken at its 64 vertices: the map is affine to
/// R² ≥ 0.95 on the controlled rows with residuals ≤ 0.013 f₀ (eq-5.16/fit), so the box's
/// maximum of |f̄| exceeds the vertices' by at most about that residual.
const VERTEX_ERROR: &str =
    "the vertices stand for the box: the affine map's largest residual (eq-5.16/fit)";

/// §1.2: the accelerations the map can command within the unit box (all 64 vertices).
pub fn accelerations() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let (mut fmax, mut net) = (0.0f64, 0.0f64);
    let fit = crate::mfi::scenario::fitted_map(&m)?;
    let fmax_err = fit.max_residual[..3].iter().copied().fold(0.0, f64::max) / m.f0();
    let mut ang = [0.0f64; 3];
    for k in 0..64u32 {
        let v = SVector::<f64, 6>::from_fn(|i, _| if (k >> i) & 1 == 1 { 1.0 } else { -1.0 });
        let w = mean_wrench(&m, &v)?.wrench;
        let f = Vector3::new(w[0], w[1], w[2]);
        fmax = fmax.max(f.norm() / m.f0());
        net = net.max((f - Vector3::new(0.0, 0.0, m.f0())).norm() / m.f0());
        for i in 0..3 {
            ang[i] = ang[i].max((w[3 + i] / m.inertia[i]).abs().to_degrees());
        }
    }
    Ok(Evidence::new(
        "sec-1.2/accelerations",
        "within ‖v‖∞ ≤ 1 the mean aerodynamic force reaches 1.1–1.3 mg and angular accelerations reach the order of 60,000 deg/s² (with the assumed inertia)",
    )
    .figure("max |f̄|/(mg) over the 64 vertices", fmax)
    .figure("max |f̄ − mg ẑ|/(mg)", net)
    .figure("max roll acceleration, deg/s²", ang[0])
    .figure("max pitch acceleration, deg/s²", ang[1])
    .figure("max yaw acceleration, deg/s²", ang[2])
    .figure("assumed I_xx, kg·m²", m.inertia[0])
    .at_least("max |f̄|/(mg) ≥ 1.1", "§1.2: 1.1–1.3 mg", fmax, 1.1)
    .error(fmax_err, VERTEX_ERROR)
    .at_most("max |f̄|/(mg) ≤ 1.3", "§1.2: 1.1–1.3 mg", fmax, 1.3)
    .error(fmax_err, VERTEX_ERROR)
    .within(
        "the largest angular acceleration within a factor 2 of 60,000 deg/s²",
        "§1.2; scales as 1/I, and I is assumed: a regression of the assumed inertia, not evidence for §1.2",
        ang.iter().copied().fold(0.0, f64::max).log2(),
        60_000f64.log2(),
        1.0,
    )
    .regression()
    .reading("accelerations at the vertices of the unit box: the map is affine to R² ≥ 0.98, so its extremes are there"))
}

/// How far "on the order of" stretches in [`magnitudes`]: a factor 2 either way of the printed range.
const ORDER_FACTOR: f64 = 2.0;

/// §5.1's magnitudes (`sec-5.1/magnitudes`): "the insect can generate forward or vertical
/// thrust on the order of 0.2–0.4 mg, and angular torques of order 0.1–0.2 mRg". Each
/// component's reach `max |w̄_i(v) − w̄_i(0)|` over the unit box `‖v‖∞ ≤ 1` (where §5.1 uses
/// (5.17)), measured on the exact mean wrench (5.7) at the 64 vertices and the 200 fit samples
/// ([`crate::theorems::pwm::two_dof_reach`]); forces in `mg`, torques in `mgR`. "On the order
/// of [a, b]" is read as within a factor 2 of the range, `[a/2, 2b]` (a chosen reading: the
/// printed ranges are themselves a factor 2 wide); the strict reading `[a, b]` is reported.
pub fn magnitudes() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let r = crate::theorems::pwm::two_dof_reach(&m)?;
    let (meas, lin, lin_other) = (r.measured, r.fitted, r.fitted_other);
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let mut e = Evidence::new(
        "sec-5.1/magnitudes",
        "§5.1: over ‖v‖∞ ≤ 1 the map (5.17) gives forward and vertical thrust on the order of 0.2–0.4 mg and torques of order 0.1–0.2 mgR, 'on the order of' read as within a factor 2 of the printed range",
    )
    .reading("reach = max |w̄_i(v) − w̄_i(0)| over the exact mean wrench at the 64 vertices and 200 fit samples of ‖v‖∞ ≤ 1; the fitted map's b·Σ_k|W_ik| beside it; forces in mg, torques in mgR; 'on the order of [a, b]' = within [a/2, 2b] (chosen), the strict [a, b] a figure; compared on log₂ scale");
    let mut strict = Vec::new();
    for (i, (lo, hi)) in [
        (0usize, (0.2f64, 0.4f64)),
        (2, (0.2, 0.4)),
        (3, (0.1, 0.2)),
        (4, (0.1, 0.2)),
        (5, (0.1, 0.2)),
    ] {
        let n = names[i];
        let err = (meas[i] - lin[i]).abs() + (lin[i] - lin_other[i]).abs();
        if (lo..=hi).contains(&meas[i]) {
            strict.push(n);
        }
        let centre = 0.5 * (lo * hi).log2();
        let half = 0.5 * (hi / lo).log2() + ORDER_FACTOR.log2();
        e = e
            .figure(format!("{n} reach, measured"), meas[i])
            .figure(format!("{n} reach, fitted map"), lin[i])
            .diagnostic(format!("{n} reach, error"), err)
            .within(
                format!("{n}: reach within a factor 2 of {lo}–{hi}"),
                "§5.1's magnitudes, 'on the order of' read as a factor 2 (chosen)",
                meas[i].log2(),
                centre,
                half,
            )
            .error(err / meas[i] / std::f64::consts::LN_2, "|measured − fitted-map reach| + |fit seed 517 − 518| (the vertices stand for the box, and the fit's sampling), on log₂ scale");
    }
    Ok(e.figure(
        "components inside the printed range itself",
        strict.len() as f64,
    )
    .reading(format!(
        "inside the printed range itself: {}",
        if strict.is_empty() {
            "none".to_string()
        } else {
            strict.join(", ")
        }
    )))
}
