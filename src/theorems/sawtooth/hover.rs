//! §5.4.1's closing claim: the sawtooth wing is "sufficient to move the insect in any
//! direction, since it is possible to synthesize feedback laws … substitute the map (5.17)
//! with map (5.40)" (row R5-105). The hover design of (5.21)–(5.22) with the sawtooth
//! map's Jacobian (5.41) in place of (5.17), run on the exact body under the instantaneous
//! sawtooth wrench (5.36)–(5.37), parameters held per wingbeat.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::control::{HoverWeights, design_hover};
use crate::mfi::morphology::Morphology;
use crate::mfi::sawtooth::{SawParams, Sawtooth, SawtoothHover, v0};
use crate::numerics::integrate::IntegratorOptions;
use crate::numerics::newton::{fixed_point, map_spectral_radius};
use nalgebra::SVector;

/// Relative residual at which the wingbeat map's fixed point is accepted: a wingbeat's
/// global error at rtol 1e-10 over its steps, with room (as `eq-5.53/pwm-hover`'s).
const FIXED_POINT_TOL: f64 = 1e-8;

/// `sec-5.4.1/sawtooth-hover`.
pub fn hover() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let saw = Sawtooth::balanced(&m)?;
    let mean = |v: &SVector<f64, 6>| {
        let (l, r) = SawParams::split(v);
        saw.mean_closed_form(&l, &r)
    };
    // The map (5.40) linearized at v₀, (5.41) with its measured entries (E12).
    let j = crate::numerics::differences::central_jacobian_of(mean, &v0(), 1e-5);
    let weights = HoverWeights {
        input: 0.1,
        ..HoverWeights::default()
    };
    let design = design_hover(&m, &j, &weights)?;
    let lp = SawtoothHover {
        morphology: m,
        saw,
        k: design.k,
    };
    let o = IntegratorOptions::default();
    // "Any direction": 1 cm along each axis, and 10° of yaw, from rest; 2 s (300 wingbeats).
    let mut starts = Vec::new();
    for i in 0..3 {
        let mut x = SVector::<f64, 12>::zeros();
        x[i] = 1e-2;
        starts.push(x);
    }
    let mut yaw = SVector::<f64, 12>::zeros();
    yaw[8] = 10f64.to_radians();
    starts.push(yaw);
    let beats = 300;
    let mut ends = Vec::new();
    let mut vmax = 0.0f64;
    for x0 in &starts {
        let mut x = *x0;
        for k in 0..beats {
            vmax = vmax.max(lp.unclipped_command(&x).amax());
            x = lp.wingbeat(k, &x, &o)?;
        }
        ends.push(x);
    }
    let (z, _, residual) = fixed_point(
        |x: &SVector<f64, 12>| lp.wingbeat(0, x, &o),
        &ends[0],
        FIXED_POINT_TOL,
    )?;
    // Multipliers: the map at rtol 1e-12 by central differences; the spread over steps.
    let tight = IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..o
    };
    let (rho, rho_err) = map_spectral_radius(
        |x: &SVector<f64, 12>| lp.wingbeat(0, x, &tight),
        &z,
        &[1e-5, 1e-6, 1e-4],
    )?;
    // How far each start ended from the orbit, relative to where it began.
    let scaled = |x: &SVector<f64, 12>| {
        // Positions in cm, angles in 10°: the start offsets are 1 in these units.
        let mut s = SVector::<f64, 12>::zeros();
        for i in 0..3 {
            s[i] = x[i] / 1e-2;
            s[6 + i] = x[6 + i] / 10f64.to_radians();
        }
        s.amax()
    };
    // Newton's fixed point is within tol(1 + ‖z‖∞)/(1 − ρ) of the true one (a contraction
    // with rate ρ); in the offsets' units the smaller unit (1 cm) is the conservative one.
    let orbit_err = FIXED_POINT_TOL * (1.0 + z.amax()) / (1.0 - rho.min(1.0 - 1e-3)) / 1e-2;
    let worst_ratio = starts
        .iter()
        .zip(&ends)
        .map(|(a, b)| scaled(&(b - z)) / scaled(&(a - z)))
        .fold(0.0f64, f64::max);
    let rank5 = {
        // The controlled rows f_x, f_z, τ_x, τ_y, τ_z in units f₀, τ₀ = f₀ r̂₂R.
        let rows = [0usize, 2, 3, 4, 5];
        let b = nalgebra::DMatrix::from_fn(5, 6, |i, c| {
            let unit = if rows[i] < 3 {
                m.f0()
            } else {
                m.f0() * saw.arm
            };
            j[(rows[i], c)] / unit
        });
        let sv = b.singular_values();
        sv.iter().copied().fold(f64::INFINITY, f64::min)
    };
    Ok(Evidence::new(
        "sec-5.4.1/sawtooth-hover",
        "§5.4.1: with the sawtooth map (5.40)–(5.41) in place of (5.17), the hover design of (5.21)–(5.22) stabilizes the exact sawtooth insect, and returns it from displacements along every axis and in yaw",
    )
    .reading("LQR on (5.21) with B from the measured Jacobian of (5.40) at v₀ = (½, ½, 0, …) (Bryson weights of the hover design, |v − v₀| ≤ 0.1); v = v₀ + clip(−Kx, ±0.2) computed at t = kT and held over the wingbeat; the exact body (5.1) under (5.36)–(5.37) (right wing's cos φ_r, E12), body velocity ignored as (5.36) does; starts 1 cm along x, y, z and 10° of yaw, from rest; 'any direction' read as: each start ends within a tenth of its offset of the orbit after 2 s")
    .figure("closed-loop bandwidth, rad/s", design.bandwidth())
    .figure("σ₅ of the controlled rows (f_x, f_z, τ_x, τ_y, τ_z) of the map, f₀ and τ₀", rank5)
    .figure("max |μ| of the wingbeat map, orbit", rho)
    .figure_with_floor("fixed-point residual (relative)", residual, 1e-8)
    .figure("orbit |p|, m", z.fixed_rows::<3>(0).norm())
    // Floored: below 1e-6 it is the fixed point's own noise, not a platform-stable figure.
    .figure_with_floor("largest remaining offset after 2 s / initial (cm, 10° units)", worst_ratio, 1e-6)
    .figure("max ‖K x‖∞ before the ±0.2 clip", vmax)
    .diagnostic("error of max |μ| (steps 1e-5 vs 1e-4 and 1e-6)", rho_err)
    .above("the map's five controlled rows have rank five (σ₅ > 0.01)", "§5.4.1: five independently controllable wrench components (eq-5.42/pseudoinverse)", rank5, 0.01)
    .error(1e-8, "central differences h = 1e-5 of the closed form: round-off ε/h ≈ 2e-11, with room")
    .below("|μ| < 1: the loop closed on the sawtooth map stabilizes hover", "exponential stability of the orbit (Floquet; Theorem 4.3.1 on the held loop)", rho, 1.0)
    .error(rho_err, "multipliers of the map at rtol 1e-12 by central differences: the spread over steps h = 1e-6, 1e-5, 1e-4 (relative)")
    .at_most("fixed point found to 1e-8", "Newton on the wingbeat map: one wingbeat's global error at rtol 1e-10", residual, FIXED_POINT_TOL)
    .demonstration()
    .at_most("every start (1 cm along x, y, z; 10° yaw) ends within 0.1 of its offset from the orbit after 2 s", "'sufficient to move the insect in any direction' (§5.4.1), read as returning from each direction", worst_ratio, 0.1)
    .error(orbit_err, "the orbit's own error, tol·(1 + ‖z‖∞)/(1 − |μ|) (contraction) in the offsets' units (1 cm, 10°)"))
}
