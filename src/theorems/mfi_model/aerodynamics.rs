//! Chapter 3, the wing: the coefficients (3.2)–(3.3) and their maxima, lift and drag
//! (3.3)–(3.12) against the printed (3.11)–(3.12),
//! and the stroke-plane torque `Σ p × F` against the printed (3.17).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::aero::{Side, lift_3_3, lift_3_12_printed, normal_tangential, wing_force};
use crate::mfi::kinematics::{WingParams, wing_state};
use crate::mfi::morphology::Morphology;
use crate::mfi::wrench::torque_3_17;
use nalgebra::{SVector, Vector3};

/// Round-off of a few flops on forces of order f₀, with a factor 10: the error of the
/// identity checks below (measured deviations 2–7e-16).
const ROUND_OFF: &str =
    "round-off: a few flops × ε on O(1) quantities (units f₀, τ₀), with a factor 10";

/// Drag opposes the motion and lift points up on both half-strokes; the printed
/// (3.11)–(3.12) disagree with (3.3) once `C_T ≠ 0`.
pub fn lift_drag() -> Result<Evidence, Error> {
    let base = Morphology::blowfly()?;
    // x̂₀ = 3/4 makes C_rot = 0: the translational forces alone.
    let translational = Morphology {
        x0_hat: 0.75,
        ..base
    };
    let period = base.period();
    let (mut min_drag, mut min_lift_down, mut min_lift_up) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY);
    let (mut min_drag_rot, mut min_lift_rot) = (f64::INFINITY, f64::INFINITY);
    let (mut dev33, mut dev311) = (0.0f64, 0.0f64);
    for k in 1..400 {
        let t = period * k as f64 / 400.0;
        for beta in [0.0, 1.0] {
            let p = WingParams {
                beta,
                ..WingParams::default()
            };
            let w = wing_state(t, period, &p);
            for (m, is_translational) in [(&translational, true), (&base, false)] {
                let f = wing_force(m, Side::Left, &w, &Vector3::zeros());
                if f.speed < 1e-3 {
                    continue;
                }
                if beta == 0.0 && is_translational {
                    min_drag = min_drag.min(f.drag / m.f0());
                    if w.stroke_rate > 0.0 {
                        min_lift_up = min_lift_up.min(f.lift / m.f0());
                    } else {
                        min_lift_down = min_lift_down.min(f.lift / m.f0());
                    }
                }
                if beta == 0.0 && !is_translational {
                    min_drag_rot = min_drag_rot.min(f.drag / m.f0());
                    min_lift_rot = min_lift_rot.min(f.lift / m.f0());
                }
                // (3.3)-form against (3.12) as printed (aero::lift_3_3, aero::lift_3_12_printed).
                let (f_n, f_t) = normal_tangential(m, &f, &w);
                let l33 = lift_3_3(f_n, f_t, f.alpha);
                let l312 = lift_3_12_printed(f_n, f_t, f.alpha);
                dev33 = dev33.max((l33 - f.lift).abs() / m.f0());
                dev311 = dev311.max((l312 - f.lift).abs() / m.f0());
            }
        }
    }
    Ok(Evidence::new(
        "eq-3.11/lift-drag",
        "with α the geometric angle between chord and motion, the translational forces give drag opposing the motion and upward lift on both half-strokes; lift = F_N cos α − F_T sin α as (3.3), not (3.12) as printed",
    )
    .figure("min drag/f₀, translational (v = 0)", min_drag)
    .figure("min lift/f₀ on the downstroke, translational (v = 0)", min_lift_down)
    .figure("min lift/f₀ on the upstroke, translational (v = 0)", min_lift_up)
    .figure("min drag/f₀ with rotational force (v = 0)", min_drag_rot)
    .figure("min lift/f₀ with rotational force (v = 0)", min_lift_rot)
    .figure_with_floor("max |lift − (F_N cos α − F_T sin α)|/f₀", dev33, 1e-12)
    .figure("max |lift − (3.12) as printed|/f₀ (β = 1, C_T ≠ 0)", dev311)
    .at_least("translational drag ≥ 0 wherever the wing moves", "drag opposes the motion (§3.3.1)", min_drag, 0.0)
    .demonstration()
    .at_least("translational lift ≥ 0 on the downstroke", "the wing flips and keeps lifting", min_lift_down, 0.0)
    .demonstration()
    .at_least("translational lift ≥ 0 on the upstroke", "the wing flips and keeps lifting", min_lift_up, 0.0)
    .demonstration()
    .at_most("the vector force has the (3.3) decomposition to 1e-12 f₀", "round-off", dev33, 1e-12)
    .error(1e-14, ROUND_OFF)
    .above("(3.12) as printed misses it by > 1e-4 f₀", "an erratum must be seen, not assumed", dev311, 1e-4)
    .demonstration()
    .reading("rotational force (3.8) is signed with α̇: just after a reversal the wing pitches down (α̇ < 0) and the net normal force can briefly push forward and down")
    .erratum("E9"))
}

/// `Σ p × F` against the printed (3.17).
pub fn torque() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let period = m.period();
    let (mut dev_xz, mut dev_y_printed, mut dev_y_fixed) = (0.0f64, 0.0f64, 0.0f64);
    let v = SVector::<f64, 6>::from([0.4, -0.3, 0.5, -0.2, 0.3, 0.1]);
    let (pr, pl) = crate::mfi::kinematics::split(&v);
    for k in 0..200 {
        let t = period * k as f64 / 200.0;
        let (wr, wl) = (wing_state(t, period, &pr), wing_state(t, period, &pl));
        let (fr, fl) = (
            wing_force(&m, Side::Right, &wr, &Vector3::zeros()),
            wing_force(&m, Side::Left, &wl, &Vector3::zeros()),
        );
        let tau = fr.cop.cross(&fr.force) + fl.cop.cross(&fl.force);
        let t317 = torque_3_17(&m, (&wr, &fr), (&wl, &fl));
        let (printed, fixed_y) = (t317.printed, t317.corrected[1]);
        dev_xz =
            dev_xz.max((printed[0] - tau[0]).abs().max((printed[2] - tau[2]).abs()) / m.tau0());
        dev_y_printed = dev_y_printed.max((printed[1] - tau[1]).abs() / m.tau0());
        dev_y_fixed = dev_y_fixed.max((fixed_y - tau[1]).abs() / m.tau0());
    }
    Ok(Evidence::new(
        "eq-3.17/torque",
        "the stroke-plane torque Σ p × F has τ_x, τ_z as printed in (3.17) (τ_z with the stroke sign) but τ_y = −r̂₂R(F_L^l sin φ_l + F_L^r sin φ_r): lift, not drag",
    )
    .figure_with_floor("max |τ_x, τ_z (3.17) − Σ p × F|/τ₀", dev_xz, 1e-12)
    .figure("max |τ_y (3.17) as printed − Σ p × F|/τ₀", dev_y_printed)
    .figure_with_floor("max |τ_y corrected − Σ p × F|/τ₀", dev_y_fixed, 1e-12)
    .at_most("τ_x, τ_z agree to 1e-12 τ₀", "round-off", dev_xz, 1e-12)
    .error(1e-14, ROUND_OFF)
    .at_most("corrected τ_y agrees to 1e-12 τ₀", "round-off", dev_y_fixed, 1e-12)
    .error(1e-14, ROUND_OFF)
    .above("printed τ_y misses by > 1e-3 τ₀", "an erratum must be seen", dev_y_printed, 1e-3)
    .demonstration()
    .reading("p = r̂₂R(σ_φ sin φ, ±cos φ, 0), σ_φ = stroke_sign")
    .erratum("E7"))
}

/// Grid points of [`coefficients`] on `α ∈ [0, 90°]`: step `h = (π/2)/GRID` ≈ 1.7e-4 rad.
const GRID: usize = 9000;

/// A bound on `|dC_L/dα|` over `[0, 90°]` (per radian): with (3.2)–(3.3),
/// `C_L = 1.7 sin 2α − 0.4 cos²2α sin α` below 45° and `1.7 sin 2α` above, so
/// `|C_L′| ≤ 3.4 + 0.4·(4 + 1) = 5.4`. Between grid points a Lipschitz function exceeds the
/// larger neighbour by at most `L·h/2`: the upper ends below are sampled maxima plus that.
const LIFT_SLOPE_BOUND: f64 = 5.4;

/// A bound on `|d(C_T/C_N)/dα|` over `[30°, 45°]` (per radian):
/// `C_T/C_N = 0.4 cos²2α/(3.4 sin α)`, whose derivative is at most
/// `0.8·|sin 4α|/(3.4 sin α) + 0.4 cos²2α cos α/(3.4 sin²α) ≤ 0.8/1.7 + 0.1/0.85 < 0.6`.
const RATIO_SLOPE_BOUND: f64 = 0.6;

/// §3.3.1's sentences on the coefficients (3.2)–(3.3), and §5.4.1's choice of 45°:
/// - "the maximum lift coefficient is achieved for angles of attack of approximately 45°";
/// - "for high angles of attack, the tangential component … gives only a minor
///   contribution", read as: `C_T ≤ C_N/10` for every `α ≥ 30°` (a chosen reading of
///   "high" and "minor"), with where it fails (`C_T > C_N` below 6.8°);
/// - §5.4.1: "fixed at 45°, because it is the angle that generates maximum vertical thrust",
///   with (5.33)'s normal force alone: vertical thrust `∝ sin α cos α`.
///
/// Each "maximum at 45°" is the statement that the function's upper end outside
/// `|α − 45°| < 1°` ("approximately": a chosen width) is below its value at 45°: sampled on
/// the grid, plus the Lipschitz allowance `L·h/2`.
pub fn coefficients() -> Result<Evidence, Error> {
    use crate::mfi::aero::{c_n, c_t};
    use std::f64::consts::FRAC_PI_4;
    let h = std::f64::consts::FRAC_PI_2 / GRID as f64;
    let width = 1f64.to_radians();
    let lift = |a: f64| crate::mfi::aero::lift_drag_coefficients(a).0;
    let thrust = |a: f64| a.sin() * a.cos();
    let (mut lift_max, mut lift_arg, mut lift_out, mut thrust_out) =
        (f64::NEG_INFINITY, 0.0, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let (mut ratio_high, mut crossing) = (0.0f64, f64::NAN);
    let mut prev_above: Option<bool> = None;
    for k in 0..=GRID {
        let a = k as f64 * h;
        let cl = lift(a);
        if cl > lift_max {
            (lift_max, lift_arg) = (cl, a);
        }
        if (a - FRAC_PI_4).abs() >= width {
            lift_out = lift_out.max(cl);
            thrust_out = thrust_out.max(thrust(a));
        }
        if a >= 30f64.to_radians() {
            ratio_high = ratio_high.max(c_t(a) / c_n(a));
        }
        // The angle below which the tangential coefficient exceeds the normal one.
        let above = c_t(a) > c_n(a);
        if prev_above == Some(true) && !above && crossing.is_nan() {
            crossing = a;
        }
        prev_above = Some(above);
    }
    // The regions' own ends, so that every gap between samples is at most h wide and
    // each point of it within h/2 of a sample (what the allowance L·h/2 covers).
    for a in [FRAC_PI_4 - width, FRAC_PI_4 + width] {
        lift_out = lift_out.max(lift(a));
        thrust_out = thrust_out.max(thrust(a));
    }
    let thirty = 30f64.to_radians();
    ratio_high = ratio_high.max(c_t(thirty) / c_n(thirty));
    let lift_45 = lift(FRAC_PI_4);
    let thrust_45 = thrust(FRAC_PI_4);
    // Upper ends between grid points (sin α cos α = sin 2α/2 has slope ≤ 1).
    let lift_out_upper = lift_out + LIFT_SLOPE_BOUND * h / 2.0;
    let thrust_out_upper = thrust_out + h / 2.0;
    // C_T = 0 above 45° (3.2), so the sup over [30°, 90°] is over [30°, 45°].
    let ratio_upper = ratio_high + RATIO_SLOPE_BOUND * h / 2.0;
    Ok(Evidence::new(
        "sec-3.3.1/coefficients",
        "with (3.2)–(3.3) the lift coefficient is largest at α ≈ 45°, and the tangential coefficient is minor at high α; with (5.33) the vertical thrust is largest at α = 45° (§5.4.1)",
    )
    .reading("\"approximately 45°\": within 1°; \"high angles\": α ≥ 30°; \"minor\": C_T ≤ C_N/10 (chosen readings)")
    .figure("max C_L on the grid", lift_max)
    .figure("α of the max C_L on the grid, deg", lift_arg.to_degrees())
    .figure("C_L(45°)", lift_45)
    .figure("upper end of C_L for |α − 45°| ≥ 1°", lift_out_upper)
    .figure("upper end of sin α cos α for |α − 45°| ≥ 1°", thrust_out_upper)
    .figure("upper end of C_T/C_N for α ≥ 30°", ratio_upper)
    .figure("α below which C_T > C_N, deg", crossing.to_degrees())
    .below(
        "C_L's upper end outside 45° ± 1° is below C_L(45°)",
        "§3.3.1: the maximum lift coefficient is at approximately 45° (the upper end: sampled max + L·h/2, L = 5.4)",
        lift_out_upper,
        lift_45,
    )
    .error(1e-14, ROUND_OFF)
    .at_most(
        "C_T/C_N ≤ 0.1 for every α ≥ 30°",
        "§3.3.1: at high angles of attack the tangential component is a minor contribution (the upper end: sampled max + L·h/2, L = 0.6)",
        ratio_upper,
        0.1,
    )
    .error(1e-14, ROUND_OFF)
    .below(
        "sin α cos α's upper end outside 45° ± 1° is below its value at 45°",
        "§5.4.1 with (5.33): 45° generates the maximum vertical thrust (the upper end: sampled max + h/2)",
        thrust_out_upper,
        thrust_45,
    )
    .error(1e-14, ROUND_OFF))
}

/// §3.3.1 below (3.1): "the orientation of these forces is always opposite to the wing
/// velocity", of the translational normal and tangential forces (3.1).
///
/// Read as: each has a non-positive component along the velocity `d` of the centre of
/// pressure relative to the air (they oppose the motion). Read strictly (antiparallel to
/// `d`) it contradicts (3.3): a force along `−d` has no lift when the body is at rest (`d`
/// lies in the stroke plane), yet `C_L` peaks at 45° (erratum E54). Sampled over the
/// hover kinematics (β = 0, 1), random inputs of the unit box, body velocities of (3.10)
/// up to 1 m/s along each axis, both stroke conventions, blowfly and fruit fly. `F_N` and
/// `F_T` are the force's components on the wing normal `n = c × e_r` and on the chord `c`
/// (orthonormal, both ⊥ the span `e_r`): the model without the rotational force (x̂₀ = ¾).
pub fn force_orientation() -> Result<Evidence, Error> {
    use crate::mfi::aero::wing_axes;
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3_07);
    let mut params: Vec<WingParams> = [0.0, 1.0]
        .iter()
        .map(|&beta| WingParams {
            beta,
            ..WingParams::default()
        })
        .collect();
    for _ in 0..6 {
        params.push(WingParams {
            gamma: rng.random_range(-1.0..1.0),
            beta: rng.random_range(-1.0..1.0),
            rho: rng.random_range(-1.0..1.0),
        });
    }
    let mut velocities = vec![Vector3::zeros()];
    for axis in 0..3 {
        for s in [-1.0, 1.0] {
            let mut u = Vector3::zeros();
            u[axis] = s;
            velocities.push(u);
        }
    }
    velocities.push(Vector3::new(0.3, 0.2, -0.25));
    let (mut max_n, mut max_t, mut min_sin, mut max_angle) =
        (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::INFINITY, 0.0f64);
    let (mut rot_along, mut moving, mut samples) = (0usize, 0usize, 0usize);
    for base in [Morphology::blowfly()?, Morphology::fruit_fly()?] {
        for stroke_sign in [-1.0, 1.0] {
            let full = Morphology {
                stroke_sign,
                ..base
            };
            let translational = Morphology {
                x0_hat: 0.75,
                ..full
            };
            let period = full.period();
            for p in &params {
                for vb in &velocities {
                    // Body speeds in units of the wing's mean speed, so the fruit fly sees the
                    // same regimes (reversed flow, forward flight) as the blowfly.
                    let vb = vb * (full.r2_hat * full.wing_length * full.wingbeat_frequency * 4.0);
                    for k in 0..128 {
                        let t = period * (k as f64 + 0.37) / 128.0;
                        let w = wing_state(t, period, p);
                        for side in [Side::Right, Side::Left] {
                            samples += 1;
                            let (e_r, e_phi, chord) = wing_axes(side, &w, stroke_sign);
                            let r_cp = full.r2_hat * full.wing_length;
                            let v = e_phi * (r_cp * w.stroke_rate) + vb;
                            let u = v - e_r * v.dot(&e_r);
                            if u.norm() < 1e-3 * r_cp * full.wingbeat_frequency {
                                continue;
                            }
                            moving += 1;
                            let d = u / u.norm();
                            let f = wing_force(&translational, side, &w, &vb).force;
                            let normal = chord.cross(&e_r);
                            let (f_n, f_t) = (normal * f.dot(&normal), chord * f.dot(&chord));
                            if f_n.norm() > 0.0 {
                                max_n = max_n.max(f_n.dot(&d) / f_n.norm());
                                min_sin = min_sin.min(-f_n.dot(&d) / f_n.norm());
                            }
                            // C_T ≠ 0 only where |cos α| = |c·d| ≥ cos 45° (3.2); elsewhere F·c is
                            // round-off of a force along n.
                            if chord.dot(&d).powi(2) >= 0.5 && f_t.norm() > 0.0 {
                                max_t = max_t.max(f_t.dot(&d) / f_t.norm());
                            }
                            if f.norm() > 0.0 {
                                let c = (-f.dot(&d) / f.norm()).clamp(-1.0, 1.0);
                                max_angle = max_angle.max(c.acos().to_degrees());
                            }
                            // The rotational force (3.8) alone: the full force less the
                            // translational one.
                            let f_rot = wing_force(&full, side, &w, &vb).force - f;
                            if f_rot.dot(&d) > 0.0 {
                                rot_along += 1;
                            }
                        }
                    }
                }
            }
        }
    }
    Ok(Evidence::new(
        "sec-3.3.1/force-orientation",
        "the translational normal and tangential forces (3.1) each oppose the wing's velocity relative to the air (a non-positive component along it) in every regime sampled; they are not antiparallel to it, which (3.3)'s lift rules out",
    )
    .figure_with_floor("wing samples (2 insects × 2 conventions × 8 inputs × 8 body velocities × 128 instants × 2 wings)", samples as f64, 0.0)
    .figure_with_floor("samples with the wing moving relative to the air", moving as f64, 0.0)
    .figure("max F_N·d/|F_N|", max_n)
    .figure("max F_T·d/|F_T|", max_t)
    .figure("min cos∠(F_N, −d) = min sin α", min_sin)
    .figure("max angle between F_N + F_T and −d, degrees", max_angle)
    .figure_with_floor("share of moving samples where the rotational force (3.8) has F_rot·d > 0", rot_along as f64 / moving.max(1) as f64, 0.0)
    .at_most("F_N·d ≤ 0 wherever the wing moves", "the normal force is set against the normal velocity (3.1), read as 'opposite'", max_n, 0.0)
    .demonstration()
    .at_most("F_T·d ≤ 0 wherever C_T ≠ 0", "the tangential force is set against the chordwise velocity (3.1), read as 'opposite'", max_t, 0.0)
    .demonstration()
    .above("the translational force leans > 10° from −d somewhere", "the strict reading (antiparallel) must be seen to fail: with it (3.3) would give no lift at rest", max_angle, 10.0)
    .demonstration()
    .reading("'opposite' read as a non-positive component along the velocity of the centre of pressure relative to the air (3.10); the rotational force (3.8) is signed with α̇ (R3-13) and is not part of this sentence")
    .erratum("E54"))
}
