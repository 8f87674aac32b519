//! Chapter 3 and §5.1: the flying-insect model and the thesis's claims about it.
//!
//! Ids name the equation, section or figure each check settles: `eq-3.11/…`
//! (lift and drag), `eq-3.17/…` (stroke-plane torque), `eq-5.2/…` (Euler
//! kinematics), `eq-5.7/…` (the mean wrench), `eq-5.16/…` and `eq-5.17/…` (the
//! fitted map), `eq-5.18/…` (five controllable degrees of freedom), `sec-1.2/…`
//! (accelerations), `open-loop/…` (hover is not an equilibrium of the exact model).

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::aero::{Side, c_n, c_t, wing_axes, wing_force};
use crate::mfi::body::{
    AveragedBody, FlappingBody, euler_to_body_rate, euler_to_body_rate_printed,
    flapping_integrator, rotation, vee,
};
use crate::mfi::kinematics::{WingParams, wing_state};
use crate::mfi::map::{
    self, SEED, decoupling, fit_map, jacobian_at_zero, normalized, printed_w, singular_values,
};
use crate::mfi::morphology::Morphology;
use crate::mfi::wrench::{mean_wrench, mean_wrench_with};
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use nalgebra::{Matrix3, SVector, Vector3};

/// Drag opposes the motion and lift points up on both half-strokes; the printed
/// (3.11)–(3.12) disagree with (3.3) once `C_T ≠ 0`.
pub fn lift_drag() -> Result<Evidence, Error> {
    let base = Morphology::blowfly();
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
                // (3.3)-form: L = F_N cos α − F_T sin α with F_N the signed normal-force scalar.
                let q = 0.5 * m.air_density * m.wing_area;
                let s = if w.stroke_rate >= 0.0 { 1.0 } else { -1.0 };
                let f_n = q
                    * (c_n(f.alpha) * f.speed.powi(2)
                        + m.c_rot() * m.c_hat * m.max_chord() * s * w.rotation_rate * f.speed);
                let f_t = q * c_t(f.alpha) * f.speed.powi(2);
                let l33 = f_n * f.alpha.cos() - f_t * f.alpha.sin();
                // (3.12) as printed, reading its α as the rotation angle |ϕ| = |α − 90°|.
                let phi = (f.alpha - std::f64::consts::FRAC_PI_2).abs();
                let l312 = f_n * phi.sin() + f_t * phi.cos();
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
    .require("translational drag ≥ 0 wherever the wing moves", "drag opposes the motion (§3.3.1)", min_drag >= 0.0)
    .require("translational lift ≥ 0 on both half-strokes", "the wing flips and keeps lifting", min_lift_down >= 0.0 && min_lift_up >= 0.0)
    .require("the vector force has the (3.3) decomposition to 1e-12 f₀", "round-off", dev33 <= 1e-12)
    .require("(3.12) as printed misses it by > 1e-4 f₀", "an erratum must be seen, not assumed", dev311 > 1e-4)
    .reading("rotational force (3.8) is signed with α̇: just after a reversal the wing pitches down (α̇ < 0) and the net normal force can briefly push forward and down")
    .erratum("E9"))
}

/// `Σ p × F` against the printed (3.17).
pub fn torque() -> Result<Evidence, Error> {
    let m = Morphology::blowfly();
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
        // Signed drag along ∓e_φ as (3.16) uses it: F_D = −F·e_φ.
        let (_, er_r, _) = wing_axes(Side::Right, &wr, m.stroke_sign);
        let (_, er_l, _) = wing_axes(Side::Left, &wl, m.stroke_sign);
        let (dr, dl) = (-fr.force.dot(&er_r), -fl.force.dot(&er_l));
        let (lr, ll) = (fr.force[2], fl.force[2]);
        let k_arm = m.r2_hat * m.wing_length;
        let s = m.stroke_sign;
        let (sl, cl) = wl.stroke.sin_cos();
        let (sr, cr) = wr.stroke.sin_cos();
        let printed =
            Vector3::new(ll * cl - lr * cr, -s * (dl * sl + dr * sr), s * (dl - dr)) * k_arm;
        let fixed_y = -(ll * s * sl + lr * s * sr) * k_arm;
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
    .require("τ_x, τ_z agree to 1e-12 τ₀", "round-off", dev_xz <= 1e-12)
    .require("corrected τ_y agrees to 1e-12 τ₀", "round-off", dev_y_fixed <= 1e-12)
    .require("printed τ_y misses by > 1e-3 τ₀", "an erratum must be seen", dev_y_printed > 1e-3)
    .reading("p = r̂₂R(σ_φ sin φ, ±cos φ, 0), σ_φ = stroke_sign")
    .erratum("E7"))
}

/// `R(Θ)` is a rotation and `ω̂ = RᵀṘ` equals `W Θ̇` with the corrected `W`, not the printed one.
pub fn euler_kinematics() -> Result<Vec<Evidence>, Error> {
    let (mut orth, mut det, mut dev_w, mut dev_printed) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let h = 1e-6;
    for k in 0..50 {
        let a = k as f64;
        let th = Vector3::new(
            (0.7 * a).sin() * 1.2,
            (1.3 * a).cos() * 0.9,
            (0.4 * a).sin() * 3.0,
        );
        let rate = Vector3::new(
            (0.3 * a).cos(),
            (0.9 * a).sin() * 2.0,
            (1.7 * a).cos() * 0.5,
        );
        let r = rotation(&th);
        orth = orth.max((r.transpose() * r - Matrix3::identity()).amax());
        det = det.max((r.determinant() - 1.0).abs());
        let rdot = (rotation(&(th + rate * h)) - rotation(&(th - rate * h))) / (2.0 * h);
        let omega = vee(&(r.transpose() * rdot));
        dev_w = dev_w.max((euler_to_body_rate(&th) * rate - omega).amax());
        dev_printed = dev_printed.max((euler_to_body_rate_printed(&th) * rate - omega).amax());
    }
    Ok(vec![
        Evidence::new("eq-5.2/rotation", "R(Θ) of (5.2) is orthonormal with det 1 (printed R is right)")
            .figure_with_floor("max |RᵀR − I|", orth, 1e-14)
            .figure_with_floor("max |det R − 1|", det, 1e-14)
            .require("orthonormal to 1e-14", "round-off", orth <= 1e-14 && det <= 1e-14),
        Evidence::new("eq-5.2/W", "ω^b = W(Θ)Θ̇ with W = [[1,0,−s_θ],[0,c_φ,s_φc_θ],[0,−s_φ,c_φc_θ]]; the printed W has ψ for φ")
            .figure_with_floor("max |WΘ̇ − vee(RᵀṘ)| (corrected)", dev_w, 1e-8)
            .figure("max |WΘ̇ − vee(RᵀṘ)| (printed)", dev_printed)
            .require("corrected W matches finite differences to 1e-8", "central differences, h = 1e-6: error h² ≈ 1e-12 plus round-off ε/h ≈ 1e-10", dev_w <= 1e-8)
            .require("printed W misses by > 1e-3", "an erratum must be seen", dev_printed > 1e-3)
            .erratum("E6"),
    ])
}

/// The Euler-angle form (3.18)/(5.1) integrates the Newton–Euler equations (3.13).
pub fn newton_euler() -> Result<Evidence, Error> {
    use crate::mfi::body::{euler_to_body_rate_dot, rigid_body_rhs};
    let m = Morphology::blowfly();
    let inertia = Matrix3::from_diagonal(&Vector3::from(m.inertia));
    let (mut worst, mut wdot_dev) = (0.0f64, 0.0f64);
    for k in 0..40 {
        let a = k as f64;
        let mut x = SVector::<f64, 12>::zeros();
        for i in 0..12 {
            x[i] = (0.37 * a + 1.3 * i as f64).sin() * if (6..9).contains(&i) { 1.0 } else { 0.5 };
        }
        let wrench = SVector::<f64, 6>::from_fn(|i, _| {
            (0.7 * a + i as f64).cos() * if i < 3 { m.f0() } else { m.tau0() }
        });
        let d = rigid_body_rhs(&m, &x, &wrench);
        let euler = Vector3::new(x[6], x[7], x[8]);
        let rate = Vector3::new(x[9], x[10], x[11]);
        let acc = Vector3::new(d[9], d[10], d[11]);
        let w = euler_to_body_rate(&euler);
        let omega = w * rate;
        let omega_dot = w * acc + euler_to_body_rate_dot(&euler, &rate) * rate;
        // (3.13): I ω̇ + ω × Iω = τ.
        let tau = Vector3::new(wrench[3], wrench[4], wrench[5]);
        let res = inertia * omega_dot + omega.cross(&(inertia * omega)) - tau;
        worst = worst.max(res.amax() / m.tau0());
        // Translational: m v̇^b + ω × m v^b = f^b − b v^b + gravity, in the world frame p̈ = R(...)/m.
        let r = rotation(&euler);
        let f = Vector3::new(wrench[0], wrench[1], wrench[2]);
        let vel = Vector3::new(x[3], x[4], x[5]);
        let p_dd = Vector3::new(d[3], d[4], d[5]);
        let res_t = p_dd * m.mass
            - (r * f - vel * m.body_damping + Vector3::new(0.0, 0.0, -m.mass * m.gravity));
        worst = worst.max(res_t.amax() / m.f0());
        // Ẇ, hand-derived, against central differences of W along Θ̇ (not circular).
        let h = 1e-6;
        let fd = (euler_to_body_rate(&(euler + rate * h))
            - euler_to_body_rate(&(euler - rate * h)))
            / (2.0 * h);
        wdot_dev = wdot_dev.max((fd - euler_to_body_rate_dot(&euler, &rate)).amax());
    }
    Ok(Evidence::new(
        "eq-3.18/newton-euler",
        "the Euler-angle equations (3.18)/(5.1) satisfy the Newton–Euler equations (3.13) with ω = WΘ̇ (corrected W)",
    )
    .figure_with_floor("max residual of (3.13), units f₀ and τ₀", worst, 1e-12)
    .figure_with_floor("max |Ẇ − finite difference of W|", wdot_dev, 1e-8)
    .require("residual ≤ 1e-9", "round-off of a 3×3 solve on ill-scaled inertia (1e-9 kg·m²)", worst <= 1e-9)
    .require("Ẇ matches central differences to 1e-8", "h = 1e-6: truncation h² plus round-off ε/h", wdot_dev <= 1e-8))
}

/// The mean wrench converges: doubling the nodes per piece changes it by < 1e-10, and it
/// does not depend on where the period starts.
pub fn mean_wrench_convergence() -> Result<Evidence, Error> {
    let m = Morphology::blowfly();
    let vs = map::unit_box_samples(20, SEED + 1);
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
    .require("refinement changes < 1e-10", "issue #3", change < 1e-10)
    .require("start-phase invariance < 1e-10", "the integrand is periodic", shift < 1e-10))
}

/// (5.16)–(5.18): the fitted map, its quality, the printed W, five degrees of freedom.
pub fn wrench_map() -> Result<Vec<Evidence>, Error> {
    let m = Morphology::blowfly();
    let fit = fit_map(&m, 200, SEED)?;
    let (w0, j) = jacobian_at_zero(&m)?;
    let wn = normalized(&m, &fit.w);
    let jn = normalized(&m, &j);
    let pw = printed_w();
    let mut out = Vec::new();
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let params = ["γ_r", "γ_l", "β_r", "β_l", "ρ_r", "ρ_l"];
    let mut e = Evidence::new(
        "eq-5.16/fit",
        "the affine map w̄(v) ≈ w₀ + Wv fitted on 200 random v in ‖v‖∞ ≤ 1 (seed 517) explains the controlled rows (R² ≥ 0.95)",
    )
    .figure("w₀_z/f₀ (fit)", fit.w0[2] / m.f0())
    .figure("w̄(0)_z/f₀ (exact)", w0[2] / m.f0());
    let mut controlled_ok = true;
    for (i, name) in names.iter().enumerate() {
        e = e.figure(format!("R² {name}"), fit.r_squared[i]);
        let unit = if i < 3 { m.f0() } else { m.tau0() };
        e = e.figure(
            format!("max residual {}/unit", names[i]),
            fit.max_residual[i] / unit,
        );
        if i != 1 {
            controlled_ok &= fit.r_squared[i] >= 0.95;
        }
    }
    let dev = (wn - jn).amax();
    out.push(
        e.figure("max |W_fit − ∂w̄/∂v(0)| (units f₀, τ₀)", dev)
            .require(
                "R² ≥ 0.95 on f_x, f_z, τ_x, τ_y, τ_z",
                "Figure 5.3: 'quite accurate' in the unit box",
                controlled_ok,
            )
            .require(
                "w̄(0) = mg ẑ to 1e-9",
                "wing area balanced (Morphology::balanced)",
                (w0[2] / m.f0() - 1.0).abs() < 1e-9,
            ),
    );
    // Entry by entry against (5.17).
    let mut e = Evidence::new(
        "eq-5.17/W",
        "the fitted W (units f₀, τ₀) against the printed (5.17): sparsity, signs and sizes of the printed non-zero entries",
    )
    .erratum("E10")
    .reading("stroke angle measured toward the tail (see Morphology); φ toward the head flips the f_x, τ_y(ρ), τ_z and β-τ_x signs");
    let mut disagreements = Vec::new();
    for i in 0..6 {
        let row_max = (0..6).map(|c| wn[(i, c)].abs()).fold(0.0, f64::max);
        for c in 0..6 {
            e = e.figure(format!("W[{},{}] fitted", names[i], params[c]), wn[(i, c)]);
            let (fit_v, pr_v) = (wn[(i, c)], pw[(i, c)]);
            let negligible = fit_v.abs() < 0.2 * row_max;
            if pr_v != 0.0 {
                e = e.figure_with_floor(
                    format!("W[{},{}] printed", names[i], params[c]),
                    pr_v,
                    0.0,
                );
                if negligible {
                    disagreements.push(format!(
                        "{}/{}: printed {pr_v}, fitted negligible",
                        names[i], params[c]
                    ));
                } else if fit_v.signum() != pr_v.signum() {
                    disagreements.push(format!("{}/{}: sign", names[i], params[c]));
                } else if !(0.5..=2.0).contains(&(fit_v / pr_v)) {
                    disagreements.push(format!("{}/{}: size", names[i], params[c]));
                }
            } else if i != 1 && !negligible {
                disagreements.push(format!(
                    "{}/{}: printed 0, fitted not negligible",
                    names[i], params[c]
                ));
            }
        }
    }
    // The disagreements documented in docs/errata.md, E10. Any other (or fewer) fails:
    // a changed model must be reviewed against the print again.
    let expected = [
        "f_z/γ_r: sign",
        "f_z/γ_l: sign",
        "τ_y/γ_r: printed 0, fitted not negligible",
        "τ_y/γ_l: printed 0, fitted not negligible",
        "τ_y/β_r: printed 0.01, fitted negligible",
        "τ_y/β_l: printed -0.01, fitted negligible",
    ];
    let agree = disagreements.len() == expected.len()
        && expected
            .iter()
            .all(|x| disagreements.iter().any(|d| d == x));
    let mut e = e.figure("disagreements with the print", disagreements.len() as f64);
    for (k, d) in disagreements.iter().enumerate() {
        e = e.reading(format!("disagreement {}: {d}", k + 1));
    }
    out.push(e.require(
        "the fitted W disagrees with (5.17) exactly in the six entries of E10 (sign, size within 2×, negligible = below 0.2 × row max)",
        "the measurement decides; E10 documents each disagreement",
        agree,
    ));
    // The 5-DOF claim.
    let s = singular_values(&wn);
    let (t, res, lateral) = decoupling(&wn)?;
    let mut e = Evidence::new(
        "eq-5.18/five-dof",
        "W has five significant singular values; T ∈ R^{6×5} with WT = [e₁ e₃ e₄ e₅ e₆] exists, so forward and vertical force and the three torques are independently controllable; the lateral force is not",
    );
    for (k, sv) in s.iter().enumerate() {
        e = e.figure(format!("singular value {} of W (f₀, τ₀ units)", k + 1), *sv);
    }
    out.push(
        e.figure_with_floor("max |WT − E| on the five rows", res, 1e-12)
            .figure("max |lateral force per unit ṽ| (units f₀)", lateral.amax())
            .figure("max |T| entry", t.amax())
            .require(
                "σ₅/σ₁ ≥ 0.1 and σ₆/σ₁ ≤ 0.01",
                "rank 5 at the 1 % level",
                s[4] / s[0] >= 0.1 && s[5] / s[0] <= 0.01,
            )
            .require(
                "WT = E on the five controlled rows to 1e-10",
                "pseudoinverse of a well-conditioned 5×6 block",
                res <= 1e-10,
            ),
    );
    Ok(out)
}

/// §1.2: the accelerations the map can command within the unit box (all 64 vertices).
pub fn accelerations() -> Result<Evidence, Error> {
    let m = Morphology::blowfly();
    let (mut fmax, mut net) = (0.0f64, 0.0f64);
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
    .require("max |f̄|/(mg) within [1.1, 1.3]", "§1.2", (1.1..=1.3).contains(&fmax))
    .require(
        "the largest angular acceleration within a factor 2 of 60,000 deg/s²",
        "§1.2; scales as 1/I, and I is assumed",
        {
            let a = ang.iter().copied().fold(0.0, f64::max);
            (30_000.0..=120_000.0).contains(&a)
        },
    )
    .reading("accelerations at the vertices of the unit box: the map is affine to R² ≥ 0.98, so its extremes are there"))
}

/// Open loop at v = 0 from rest: hover is an equilibrium of the averaged model, not of the exact one.
pub fn open_loop() -> Result<Evidence, Error> {
    let m = Morphology::blowfly();
    let v = SVector::<f64, 6>::zeros();
    let exact = FlappingBody { morphology: m, v };
    let avg = AveragedBody {
        morphology: m,
        mean_wrench: mean_wrench(&m, &v)?.wrench,
    };
    let o = flapping_integrator();
    let beats = 15.0;
    let times: Vec<f64> = (0..=(beats as usize * 64))
        .map(|k| k as f64 * m.period() / 64.0)
        .collect();
    let x0 = SVector::<f64, 12>::zeros();
    let xs = sample(&exact, &Schedule::of(&exact)?, 0.0, &x0, &times, &o)?;
    let ys = sample(&avg, &Schedule::none(), 0.0, &x0, &times, &o)?;
    let ripple_z = xs.iter().map(|x| x[2]).fold(f64::NEG_INFINITY, f64::max)
        - xs.iter().map(|x| x[2]).fold(f64::INFINITY, f64::min);
    let pitch = xs.iter().map(|x| x[7].abs()).fold(0.0, f64::max);
    let drift = xs
        .last()
        .map(|x| Vector3::new(x[0], x[1], x[2]).norm())
        .unwrap_or(f64::NAN);
    let avg_drift = ys.iter().map(|y| y.amax()).fold(0.0, f64::max);
    // (5.1) with the printed f_g^b = Rᵀ(0, 0, +mg): the same balanced lift plus an upward weight.
    let printed_gravity = {
        use crate::model::VectorField;
        let d = avg.eval(0.0, &x0);
        (d[5] + 2.0 * m.gravity) / m.gravity
    };
    let mut max_acc = 0.0f64;
    for (t, x) in times.iter().zip(&xs) {
        max_acc = max_acc.max(exact.eval_acc(*t, x));
    }
    Ok(Evidence::new(
        "open-loop/hover",
        "at v = 0 from rest, the averaged model stays at hover (w̄(0) = mg ẑ) while the exact, time-periodic model ripples and drifts: hover is not an equilibrium",
    )
    .figure("wingbeats simulated", beats)
    .figure("exact: peak-to-peak z ripple, m", ripple_z)
    .figure("exact: max |pitch|, rad", pitch)
    .figure("exact: distance from the start after 15 wingbeats, m", drift)
    .figure_with_floor("averaged: max |state|", avg_drift, 1e-12)
    .figure("exact: max instantaneous |acceleration|/g", max_acc / m.gravity)
    .require("the averaged state stays at 0 to 1e-9", "hover is an equilibrium of (5.6) at v = 0", avg_drift <= 1e-9)
    .require("the exact state moves by > 1e-6 m", "the wing forces are periodic, not constant", drift > 1e-6 && ripple_z > 0.0)
    .figure("averaged z̈/g with the printed gravity f_g = Rᵀ(0, 0, +mg)", printed_gravity)
    .require("the printed gravity sign cannot hover (z̈ = 2g)", "an erratum must be seen (E8)", (printed_gravity - 2.0).abs() < 1e-9)
    .erratum("E8")
    .reading("instantaneous wing forces include the body's velocity (3.10); body at rest, level, at t = 0"))
}

/// Why the exact flapping models integrate at `rtol = 1e-8` ([`flapping_integrator`]):
/// one wingbeat of the open loop from rest, and one of the hover loop from a
/// perturbed start, against a reference at `rtol = 1e-13`.
pub fn integrator_plateau() -> Result<Evidence, Error> {
    use crate::mfi::control::{HoverLoop, HoverWeights, design_hover};
    use crate::numerics::integrate::flow;
    let m = Morphology::blowfly();
    let open = FlappingBody {
        morphology: m,
        v: SVector::zeros(),
    };
    let fit = fit_map(&m, 200, SEED)?;
    let design = design_hover(&m, &fit.w, &HoverWeights::default())?;
    let hover = HoverLoop::new(m, design.k);
    let mut x_pert = SVector::<f64, 12>::zeros();
    x_pert[0] = 2e-3;
    x_pert[7] = 5f64.to_radians();
    let reference = IntegratorOptions {
        rtol: 1e-13,
        atol: 1e-16,
        ..IntegratorOptions::default()
    };
    let tight = IntegratorOptions::default();
    let used = flapping_integrator();
    let mut e = Evidence::new(
        "eq-5.4/integrator-plateau",
        "the exact flapping model's global error over a wingbeat plateaus: the kinks that move with the body's velocity (3.10) limit it, so the flapping models integrate at rtol 1e-8 instead of 1e-10",
    );
    let mut worst_ratio = 0.0f64;
    let mut worst_used = 0.0f64;
    type Run<'a> = &'a dyn Fn(&IntegratorOptions) -> Result<SVector<f64, 12>, Error>;
    let runs: [(&str, Run); 2] = [
        ("open loop from rest", &|o| {
            Ok(flow(
                &open,
                &Schedule::of(&open)?,
                0.0,
                &SVector::zeros(),
                m.period(),
                o,
            )?)
        }),
        ("hover loop, 2 mm / 5° start", &|o| {
            Ok(flow(
                &hover,
                &Schedule::of(&hover)?,
                0.0,
                &x_pert,
                m.period(),
                o,
            )?)
        }),
    ];
    for (name, run) in runs {
        let x_ref = run(&reference)?;
        let scale = x_ref.amax().max(1e-30);
        let err_tight = (run(&tight)? - x_ref).amax() / scale;
        let err_used = (run(&used)? - x_ref).amax() / scale;
        worst_ratio = worst_ratio.max(err_used / err_tight.max(1e-300));
        worst_used = worst_used.max(err_used);
        e = e
            .figure(format!("relative error, rtol 1e-10 ({name})"), err_tight)
            .figure(format!("relative error, rtol 1e-8 ({name})"), err_used);
    }
    Ok(e
        .require(
            "100× looser tolerance costs < 10× in error",
            "a smooth problem's global error scales with the tolerance (~100×); less means the kinks, not the tolerance, set the error",
            worst_ratio < 10.0,
        )
        .require(
            "relative error ≤ 1e-5 per wingbeat at rtol 1e-8",
            "far below the O(T) effects measured (ripples ~1e-2 of the state)",
            worst_used <= 1e-5,
        )
        .reading("error in the sup norm of the state after one wingbeat, relative to the state's largest component; reference Dop853 at rtol 1e-13, atol 1e-16"))
}

impl FlappingBody {
    fn eval_acc(&self, t: f64, x: &SVector<f64, 12>) -> f64 {
        use crate::model::VectorField;
        let d = self.eval(t, x);
        Vector3::new(d[3], d[4], d[5]).norm()
    }
}

/// How the dominant entries of `W` depend on the assumptions the thesis does not state.
pub fn sensitivity() -> Result<Evidence, Error> {
    let base = Morphology::blowfly();
    let variants: [(&str, Morphology); 7] = [
        ("baseline", base),
        (
            "r̂₂ = 0.6",
            Morphology {
                r2_hat: 0.6,
                ..base
            },
        ),
        (
            "r̂₂ = 0.7",
            Morphology {
                r2_hat: 0.7,
                ..base
            },
        ),
        ("ĉ = 0.5", Morphology { c_hat: 0.5, ..base }),
        (
            "ĉ = 0.75",
            Morphology {
                c_hat: 0.75,
                ..base
            },
        ),
        (
            "hinges 1 mm above the CoM",
            Morphology {
                stroke_plane_origin: [0.0, 0.0, 1e-3],
                ..base
            },
        ),
        (
            "stroke plane tilted 10°",
            Morphology {
                stroke_plane_tilt: 10f64.to_radians(),
                ..base
            },
        ),
    ];
    // (row, column, name) of the entries that carry the map.
    let entries = [
        (0, 2, "f_x/β_r"),
        (2, 0, "f_z/γ_r"),
        (3, 0, "τ_x/γ_r"),
        (4, 4, "τ_y/ρ_r"),
        (4, 0, "τ_y/γ_r"),
        (5, 2, "τ_z/β_r"),
    ];
    let mut e = Evidence::new(
        "eq-5.17/sensitivity",
        "the dominant entries of W keep their signs, and change size by tens of per cent, across the unstated assumptions (r̂₂, ĉ, hinge offset, stroke-plane tilt)",
    );
    let mut base_signs = [0.0f64; 6];
    let mut signs_kept = true;
    for (k, (name, m)) in variants.iter().enumerate() {
        let m = m.balanced()?;
        let w = normalized(&m, &fit_map(&m, 200, SEED)?.w);
        for (j, (r, c, label)) in entries.iter().enumerate() {
            e = e.figure(format!("{label} ({name})"), w[(*r, *c)]);
            if k == 0 {
                base_signs[j] = w[(*r, *c)].signum();
            } else if w[(*r, *c)].signum() != base_signs[j] {
                signs_kept = false;
            }
        }
    }
    Ok(e.require(
        "every dominant entry keeps its sign in every variant",
        "the reading of (5.17) must not hang on an unstated parameter",
        signs_kept,
    )
    .reading("wing area re-balanced (w̄(0) = mg ẑ) for each variant; forces in f₀ do not depend on r̂₂ once balanced (U ∝ r̂₂ and A_w absorbs it), torques in τ₀ scale with r̂₂"))
}

pub fn checks() -> Result<Vec<Evidence>, Error> {
    let mut out = vec![lift_drag()?, torque()?];
    out.extend(euler_kinematics()?);
    out.push(newton_euler()?);
    out.push(mean_wrench_convergence()?);
    out.extend(wrench_map()?);
    out.push(sensitivity()?);
    out.push(accelerations()?);
    out.push(open_loop()?);
    out.push(integrator_plateau()?);
    Ok(out)
}
