//! §5.1's sentences on what each kinematic parameter changes (erratum E30), measured on the
//! kinematics (5.8)–(5.13) themselves.
//!
//! "`g_γ(t)` modifies only the stroke angle amplitude, `g_β(t)` modifies only the timing of
//! rotation of the angle of attack at the end of the downstroke, and `g_ρ(t)` modifies only the
//! offset of the stroke angle." With `g_φ = (π/3)cos(2πt/T)`, `g_γ = g_β = (π/15)sin³(πt/T) ≥ 0`
//! (zero at `t = 0`, largest at `t = T/2`) and `g_ρ = π/15`:
//! - `γ` moves one end of the stroke: the minimum rises by `γπ/15`, the maximum stays, so the
//!   half-amplitude falls by `γπ/30` and the offset rises by `γπ/30`, as much as the amplitude;
//! - `β` delays the rotation's zero crossing at `t = T/2` by `2β/(15π)·T` (to first order), and
//!   also adds `β(π/15)sin³(π/4) = 4.2°·β` to the rotation at mid-stroke `t = T/4`;
//! - `ρ` shifts the offset only (a constant).
//!
//! Angles in rad (degrees only in figure names that say so); `t` in units of `T`.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::kinematics::{WingParams, wing_state};
use crate::numerics::quadrature::GaussLegendre;

/// Half-amplitude and offset of the stroke `φ(t)` over one period, rad, from the extremes of
/// 16384 samples: for `γ, ρ ≥ 0` the extremes sit at `t = 0` and `T/2`, both on the grid.
fn amplitude_offset(p: &WingParams) -> (f64, f64) {
    let n = 16384;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..n {
        let s = wing_state(k as f64 / n as f64, 1.0, p).stroke;
        lo = lo.min(s);
        hi = hi.max(s);
    }
    (0.5 * (hi - lo), 0.5 * (hi + lo))
}

/// The rotation's zero crossing near `t = T/2` (falling), in units of `T`, by bisection.
fn reversal(p: &WingParams) -> f64 {
    let (mut a, mut b) = (0.4f64, 0.6f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if wing_state(m, 1.0, p).rotation > 0.0 {
            a = m
        } else {
            b = m
        }
    }
    0.5 * (a + b)
}

/// `sec-5.1/parameter-roles` (E30).
pub fn parameter_roles() -> Result<Evidence, Error> {
    let base = WingParams::default();
    let (a0, o0) = amplitude_offset(&base);
    let unit = |gamma: f64, beta: f64, rho: f64| WingParams { gamma, beta, rho };
    let (ag, og) = amplitude_offset(&unit(1.0, 0.0, 0.0));
    let (ar, or) = amplitude_offset(&unit(0.0, 0.0, 1.0));
    let (da_g, do_g) = (ag - a0, og - o0);
    let (da_r, do_r) = (ar - a0, or - o0);
    // β: the reversal at T/2 and the rotation at mid-stroke T/4 (and the stroke is untouched).
    let r0 = reversal(&base);
    let rb = reversal(&unit(0.0, 1.0, 0.0));
    let mid = (wing_state(0.25, 1.0, &unit(0.0, 1.0, 0.0)).rotation
        - wing_state(0.25, 1.0, &base).rotation)
        .to_degrees();
    let at_zero = (wing_state(0.0, 1.0, &unit(0.0, 1.0, 0.0)).rotation
        - wing_state(0.0, 1.0, &base).rotation)
        .abs();
    let pi = std::f64::consts::PI;
    Ok(Evidence::new(
        "sec-5.1/parameter-roles",
        "§5.1: g_ρ changes only the offset of the stroke (true), but g_γ ≥ 0 moves one end of the stroke, changing the offset as much as the amplitude, and g_β changes the mid-stroke rotation as well as delaying the reversal at T/2",
    )
    .reading("unit parameters (γ, β, ρ = 1) one at a time on (5.8)–(5.13); amplitude and offset from the stroke's extremes over 16384 samples of a period; the reversal is the rotation's falling zero near t = T/2 (bisection)")
    .figure("Δ half-amplitude per unit γ, rad", da_g)
    .figure("Δ offset per unit γ, rad", do_g)
    .figure_with_floor("Δ half-amplitude per unit ρ, rad", da_r, 1e-12)
    .figure("Δ offset per unit ρ, rad", do_r)
    .figure("delay of the rotation's zero at T/2 per unit β, T", rb - r0)
    .figure("Δ rotation at mid-stroke t = T/4 per unit β, deg", mid)
    .figure_with_floor("Δ rotation at t = 0 per unit β, rad", at_zero, 1e-12)
    .at_most(
        "γ: the offset moves as much as the half-amplitude, Δoffset = −Δamplitude = π/30, to 1e-6",
        "(5.8) with g_γ ≥ 0, zero at t = 0 and π/15 at t = T/2; an erratum must be seen",
        (do_g - pi / 30.0).abs().max((da_g + pi / 30.0).abs()),
        1e-6,
    )
    .demonstration()
    .at_most(
        "ρ: the half-amplitude does not move, and the offset moves by π/15, to 1e-12",
        "(5.8) with g_ρ = π/15 a constant: the print holds",
        da_r.abs().max((do_r - pi / 15.0).abs()),
        1e-12,
    )
    .demonstration()
    .above(
        "β: the reversal at T/2 is delayed (> 0.03 T per unit β) and the rotation at t = 0 is untouched (< 1e-12)",
        "(5.9) with g_β ≥ 0: 'a positive value for β results in a delayed timing of rotation' holds",
        (rb - r0).min(if at_zero < 1e-12 { f64::INFINITY } else { 0.0 }),
        0.03,
    )
    .demonstration()
    .above(
        "β also changes the rotation at mid-stroke by more than 3° per unit β: not only the timing",
        "(5.9): g_β(T/4) = (π/15)sin³(π/4); an erratum must be seen",
        mid,
        3.0,
    )
    .demonstration()
    .erratum("E30"))
}

/// The mean vertical force of both wings, N, for the base stroke `g_φ = (π/3)cos θ` (5.10)
/// and a sinusoidal rotation `ϕ = a sin θ` (`a = π/4` is (5.11)), `θ = 2πt/T`, body at
/// rest, by the crate's quasi-steady force ([`wing_force_at_rest`]); and an error estimate.
///
/// The integrand has kinks at the reversals (`θ = 0, π`: `|φ̇|`) and, for `a > π/4`, where
/// `C_T` switches on (`|sin ϕ| = sin 45°`): each smooth piece gets `sub` panels of 16-point
/// Gauss–Legendre. Returned with the change from halving `sub` (the coarser rule's error,
/// an upper estimate for the finer one's, which converges exponentially on each piece).
fn base_lift(m: &crate::mfi::morphology::Morphology, a: f64, gl: &GaussLegendre) -> (f64, f64) {
    use crate::mfi::aero::{Side, wing_force_at_rest};
    use crate::mfi::kinematics::WingState;
    use std::f64::consts::PI;
    let w = 2.0 * PI / m.period();
    let mut cuts = vec![0.0, PI, 2.0 * PI];
    let s45 = std::f64::consts::FRAC_1_SQRT_2;
    if a.sin().abs() > s45 && a.abs() < PI / 2.0 {
        // |sin(a sin θ)| = sin 45° ⇔ |sin θ| = (π/4)/a.
        let th = ((PI / 4.0) / a).asin();
        cuts.extend([th, PI - th, PI + th, 2.0 * PI - th]);
    }
    cuts.sort_by(f64::total_cmp);
    let lift = |sub: usize| {
        let mut sum = 0.0;
        for piece in cuts.windows(2) {
            let h = (piece[1] - piece[0]) / sub as f64;
            for k in 0..sub {
                let lo = piece[0] + k as f64 * h;
                for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
                    let th = lo + h * x;
                    let (s, c) = th.sin_cos();
                    let st = WingState {
                        stroke: PI / 3.0 * c,
                        stroke_rate: -PI / 3.0 * w * s,
                        rotation: a * s,
                        rotation_rate: a * w * c,
                    };
                    let fz = wing_force_at_rest(m, Side::Right, &st).0[2]
                        + wing_force_at_rest(m, Side::Left, &st).0[2];
                    sum += wt * h * fz;
                }
            }
        }
        sum / (2.0 * PI)
    };
    let (coarse, fine) = (lift(4), lift(8));
    (fine, (fine - coarse).abs())
}

/// `sec-5.1/base-kinematics` (row R5-022, erratum E50): "g_ϕ(t) and g_φ(t) generate a
/// symmetric motion with maximum lift production".
///
/// Symmetric: at `v = 0` the mean wrench has no forward or lateral force and no torque.
/// Maximum lift: read as "among rotations of the same shape, `a sin(2πt/T)`, the amplitude
/// `a = π/4` of (5.11) gives the largest mean lift" (the stroke (5.10) held: a larger stroke
/// gives more lift without bound, so the claim can only concern the rotation). Measured on
/// the crate's model (3.1)–(3.5) (translational and rotational forces) and on (5.33)'s
/// normal force alone (vertical force ∝ sin α cos α φ̇², evaluated in closed form on a grid).
pub fn base_kinematics() -> Result<Evidence, Error> {
    use crate::mfi::morphology::Morphology;
    use crate::mfi::wrench::mean_wrench;
    use nalgebra::SVector;
    use std::f64::consts::PI;
    let m = Morphology::blowfly()?;
    let (f0, t0) = (m.f0(), m.tau0());
    let w0 = mean_wrench(&m, &SVector::zeros())?.wrench;
    let asym = [w0[0] / f0, w0[1] / f0, w0[3] / t0, w0[4] / t0, w0[5] / t0]
        .iter()
        .fold(0.0f64, |acc, x| acc.max(x.abs()));
    let gl = GaussLegendre::new(16)?;
    let (l45, e45) = base_lift(&m, PI / 4.0, &gl);
    let crate_dev = (l45 - w0[2]).abs() / f0;
    // The sweep: a from 20° to 80° in steps of 0.25°.
    let (mut best_a, mut best, mut best_err, mut err_max) = (0.0, f64::NEG_INFINITY, 0.0, 0.0f64);
    for k in 0..=240 {
        let a = (20.0 + 0.25 * k as f64).to_radians();
        let (l, e) = base_lift(&m, a, &gl);
        err_max = err_max.max(e);
        if l > best {
            (best_a, best, best_err) = (a, l, e);
        }
    }
    // (5.33): F_N ∝ sin α φ̇², vertical ∝ sin α cos α sin²θ with α = π/2 − a|sin θ|: the mean
    // over θ ∈ [0, π] by 16-point Gauss–Legendre on 64 panels (smooth there: sin θ ≥ 0).
    let lift_533_with = |a: f64, panels: usize| {
        let h = PI / panels as f64;
        (0..panels)
            .flat_map(|k| {
                gl.nodes
                    .iter()
                    .zip(&gl.weights)
                    .map(move |(x, w)| (k, x, w))
            })
            .map(|(k, x, w)| {
                let th = (k as f64 + x) * h;
                let al = PI / 2.0 - a * th.sin();
                w * h * al.sin() * al.cos() * th.sin().powi(2)
            })
            .sum::<f64>()
    };
    let lift_533 = |a: f64| lift_533_with(a, 64);
    let (mut best_533_a, mut best_533) = (0.0, f64::NEG_INFINITY);
    for k in 0..=240 {
        let a = (20.0 + 0.25 * k as f64).to_radians();
        let l = lift_533(a);
        if l > best_533 {
            (best_533_a, best_533) = (a, l);
        }
    }
    let l45_533 = lift_533(PI / 4.0);
    // Error of the relative gain: both lifts against their 32-panel values.
    let err_533 = ((lift_533_with(PI / 4.0, 32) - l45_533).abs()
        + (lift_533_with(best_533_a, 32) - best_533).abs())
        / l45_533.abs();
    let gain = (best - l45) / f0;
    let gain_err = (best_err + e45) / f0;
    Ok(Evidence::new(
        "sec-5.1/base-kinematics",
        "§5.1: the base kinematics g_φ, g_ϕ (5.10)–(5.11) give a symmetric motion (no mean forward or lateral force, no mean torque) with maximum lift: the symmetry holds; among rotations a sin(2πt/T) the amplitude π/4 is not the lift maximum in either force model",
    )
    .reading("'maximum lift' read over the rotation amplitude a of ϕ = a sin(2πt/T), the stroke (5.10) held (more stroke gives more lift without bound); a on a 0.25° grid over 20°–80°; the crate's quasi-steady force (translational + rotational, body at rest, horizontal stroke plane), and (5.33)'s normal force alone")
    .figure_with_floor("max |f̄_x|, |f̄_y| (f₀), |τ̄| (τ₀) at v = 0", asym, 1e-12)
    .figure("mean lift at a = π/4, f₀", l45 / f0)
    .figure_with_floor("|this quadrature − the crate's mean wrench| at a = π/4, f₀", crate_dev, 1e-12)
    .figure("lift-maximizing amplitude on the grid, deg (crate's model)", best_a.to_degrees())
    .figure("mean lift there, f₀", best / f0)
    .figure("lift at π/4 over the grid's best (crate's model)", l45 / best)
    .figure("lift-maximizing amplitude on the grid, deg ((5.33) alone)", best_533_a.to_degrees())
    .figure("lift at π/4 over the grid's best ((5.33) alone)", l45_533 / best_533)
    .diagnostic("largest quadrature error estimate over the sweep, f₀", err_max / f0)
    .at_most("symmetric: no mean f_x, f_y or torque at v = 0, to 1e-9 (f₀, τ₀)", "the fore–aft and left–right symmetry of (5.10)–(5.11): zero", asym, 1e-9)
    .error(1e-12, "the quadrature of the mean wrench (eq-5.7/convergence: converged to round-off)")
    .at_most("this quadrature is the crate's mean wrench at a = π/4 (to 1e-9 f₀)", "the same force model and kinematics (5.10)–(5.11), integrated two ways", crate_dev, 1e-9)
    .demonstration()
    .above(
        "crate's model: the best amplitude on the grid lifts more than π/4 does (f₀), beyond the quadrature error",
        "'maximum lift production' (§5.1) read over a: an erratum must be seen (E50)",
        gain,
        0.0,
    )
    .error(gain_err, "the two quadratures' error estimates (halving the panels)")
    .above(
        "(5.33) alone: the best amplitude lifts more than π/4 does (relative, > 1e-3)",
        "the same reading on the sawtooth section's force model: the vertical force sin α cos α is largest at α = 45°, but a sinusoidal rotation reaches 45° only at mid-stroke",
        best_533 / l45_533 - 1.0,
        1e-3,
    )
    .error(err_533, "both lifts against the same rule on half the panels (smooth integrand)")
    .erratum("E50"))
}
