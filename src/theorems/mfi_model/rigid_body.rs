//! The rigid body (3.13), (3.18), (5.1)–(5.2): the rotation, the Euler-rate matrix `W`
//! against the print, and the Euler-angle equations against Newton–Euler.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{euler_to_body_rate, euler_to_body_rate_printed, rotation, vee};
use crate::mfi::morphology::Morphology;
use crate::numerics::differences::central_derivative;
use nalgebra::{Matrix3, SVector, Vector3};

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
        let rdot = central_derivative(|s| rotation(&(th + rate * s)), h);
        let omega = vee(&(r.transpose() * rdot));
        dev_w = dev_w.max((euler_to_body_rate(&th) * rate - omega).amax());
        dev_printed = dev_printed.max((euler_to_body_rate_printed(&th) * rate - omega).amax());
    }
    Ok(vec![
        Evidence::new("eq-5.2/rotation", "R(Θ) of (5.2) is orthonormal with det 1 (printed R is right)")
            .figure_with_floor("max |RᵀR − I|", orth, 1e-14)
            .figure_with_floor("max |det R − 1|", det, 1e-14)
            .at_most("RᵀR = I to 1e-14", "round-off", orth, 1e-14)
            .error(1e-15, "round-off: 3 products of unit entries, about 4ε")
            .at_most("det R = 1 to 1e-14", "round-off", det, 1e-14)
            .error(1e-15, "round-off: about 4ε"),
        Evidence::new("eq-5.2/W", "ω^b = W(Θ)Θ̇ with W = [[1,0,−s_θ],[0,c_φ,s_φc_θ],[0,−s_φ,c_φc_θ]]; the printed W has ψ for φ")
            .figure_with_floor("max |WΘ̇ − vee(RᵀṘ)| (corrected)", dev_w, 1e-8)
            .figure("max |WΘ̇ − vee(RᵀṘ)| (printed)", dev_printed)
            .at_most("corrected W matches finite differences to 1e-8", "central differences, h = 1e-6: error h² ≈ 1e-12 plus round-off ε/h ≈ 1e-10", dev_w, 1e-8)
            .error(1e-9, "the finite difference's own error: ε‖R‖‖Θ̇‖/h ≈ 4e-10 plus h²‖Θ̇‖³/6, with a factor 2")
            .above("printed W misses by > 1e-3", "an erratum must be seen", dev_printed, 1e-3)
            .demonstration()
            .erratum("E6"),
    ])
}

/// The Euler-angle form (3.18)/(5.1) integrates the Newton–Euler equations (3.13).
pub fn newton_euler() -> Result<Evidence, Error> {
    use crate::mfi::body::{euler_to_body_rate_dot, rigid_body_rhs};
    let m = Morphology::blowfly()?;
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
        let fd = central_derivative(|s| euler_to_body_rate(&(euler + rate * s)), h);
        wdot_dev = wdot_dev.max((fd - euler_to_body_rate_dot(&euler, &rate)).amax());
    }
    Ok(Evidence::new(
        "eq-3.18/newton-euler",
        "the Euler-angle equations (3.18)/(5.1) satisfy the Newton–Euler equations (3.13) with ω = WΘ̇ (corrected W)",
    )
    .figure_with_floor("max residual of (3.13), units f₀ and τ₀", worst, 1e-12)
    .figure_with_floor("max |Ẇ − finite difference of W|", wdot_dev, 1e-8)
    .at_most("residual ≤ 1e-9", "round-off of a 3×3 solve on ill-scaled inertia (1e-9 kg·m²)", worst, 1e-9)
    .error(1e-13, "round-off: cond(I W)·n·ε ≈ 1e-14 for |θ| ≤ 0.5 rad, with a factor 10")
    .at_most("Ẇ matches central differences to 1e-8", "h = 1e-6: truncation h² plus round-off ε/h", wdot_dev, 1e-8)
    .error(1e-9, "the finite difference's own error: ε‖W‖‖Θ̇‖/h ≈ 1e-10, with a factor 10"))
}

/// §3.3.2's fixed transform from the stroke-plane wrench to the body wrench,
/// `[f^b; τ^b] = [R_cbᵀ 0; −R_cbᵀ p̂_cb R_cbᵀ] [f^c; τ^c]` (row R3-32), against the crate's
/// [`wrench_at`](crate::mfi::wrench::wrench_at) and against first principles.
///
/// Reading: `R_cb` is the body frame's orientation relative to the stroke plane (so `R_cbᵀ`
/// maps stroke-plane coordinates to body coordinates) and `p_cb` is the body origin (the
/// centre of mass) in stroke-plane coordinates, i.e. `p_cb = −R_cb h` with `h` the hinge
/// origin in body coordinates (`Morphology::stroke_plane_origin`). Then
/// `τ^b = R_cbᵀ(τ^c − p_cb × f^c) = h × f^b + R_cbᵀ τ^c`. The other reading, `p_cb = h`, is
/// measured beside it. First principles: each wing's force `f_i` acts at its centre of
/// pressure `c_i` (stroke-plane frame, about the hinge), so about the centre of mass
/// `τ^b = Σ (h + R_cbᵀ c_i) × R_cbᵀ f_i`. Both are identities of the same numbers: a
/// demonstration, at round-off.
pub fn body_transform() -> Result<Evidence, Error> {
    use crate::mfi::aero::{Side, wing_force_vector};
    use crate::mfi::kinematics::{split, wing_state};
    use crate::mfi::wrench::{stroke_plane_rotation, wrench_at};
    let base = Morphology::blowfly()?;
    let r = base.wing_length;
    // Tilts and hinge offsets of the order the sensitivity check uses (±15°, ±0.2 R).
    let cases = [
        (0.0, [0.0, 0.0, 0.0]),
        (0.26, [0.1 * r, 0.0, 0.2 * r]),
        (-0.2, [-0.15 * r, 0.02 * r, 0.1 * r]),
    ];
    let (mut printed_dev, mut principle_dev, mut other_reading) = (0.0f64, 0.0f64, 0.0f64);
    let mut samples = 0usize;
    for (k, (tilt, origin)) in cases.iter().enumerate() {
        let m = Morphology {
            stroke_plane_tilt: *tilt,
            stroke_plane_origin: *origin,
            ..base
        };
        m.validate()?;
        let rt = stroke_plane_rotation(&m); // R_cbᵀ
        let rcb = rt.transpose();
        let h = Vector3::from(m.stroke_plane_origin);
        let p_cb = -(rcb * h);
        let kf = k as f64;
        let v = SVector::<f64, 6>::from_fn(|i, _| 0.6 * (1.1 * kf + 0.9 * i as f64).sin());
        let v_body = Vector3::new(0.3 * kf, -0.1, 0.2 * (kf - 1.0));
        let (pr, pl) = split(&v);
        for j in 0..32 {
            let t = (j as f64 + 0.37) / 32.0 * m.period();
            let crate_w = wrench_at(&m, &v, t, &v_body);
            let v_sp = rcb * v_body;
            let wings = [
                wing_force_vector(&m, Side::Right, &wing_state(t, m.period(), &pr), &v_sp),
                wing_force_vector(&m, Side::Left, &wing_state(t, m.period(), &pl), &v_sp),
            ];
            let (mut fc, mut tc, mut tau_principle) =
                (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
            for (f, cop) in wings {
                fc += f;
                tc += cop.cross(&f);
                tau_principle += (h + rt * cop).cross(&(rt * f));
            }
            let fb = rt * fc;
            let tau_printed = rt * (tc - p_cb.cross(&fc));
            let tau_other = rt * (tc - h.cross(&fc));
            let got_f = Vector3::new(crate_w[0], crate_w[1], crate_w[2]);
            let got_t = Vector3::new(crate_w[3], crate_w[4], crate_w[5]);
            let (f0, t0) = (m.f0(), m.tau0());
            printed_dev = printed_dev
                .max((got_f - fb).amax() / f0)
                .max((got_t - tau_printed).amax() / t0);
            principle_dev = principle_dev.max((got_t - tau_principle).amax() / t0);
            other_reading = other_reading.max((got_t - tau_other).amax() / t0);
            samples += 1;
        }
    }
    Ok(Evidence::new(
        "eq-3.17/body-transform",
        "§3.3.2's transform [f^b; τ^b] = [R_cbᵀ 0; −R_cbᵀp̂_cb R_cbᵀ][f^c; τ^c] is the body wrench about the centre of mass, with p_cb the centre of mass in stroke-plane coordinates: it equals the crate's wrench and the sum of r × f over the wings' centres of pressure",
    )
    .reading("R_cb: the body's orientation relative to the stroke plane (R_cbᵀ takes stroke-plane coordinates to body ones); p_cb: the body origin in stroke-plane coordinates, p_cb = −R_cb h with h the hinge in body coordinates; three stroke planes (tilt 0, 0.26, −0.2 rad; hinge offsets up to 0.2 R), 32 instants each, kinematics and body velocity varied")
    .figure("samples", samples as f64)
    .figure_with_floor("max |crate − printed transform|, f₀ and τ₀", printed_dev, 1e-14)
    .figure_with_floor("max |crate τ − Σ (h + R_cbᵀc_i) × R_cbᵀf_i|, τ₀", principle_dev, 1e-14)
    .figure("max |crate τ − printed transform with p_cb read as h|, τ₀", other_reading)
    .at_most("the printed transform is the crate's body wrench to 1e-12", "an identity (the same products, reordered): round-off", printed_dev, 1e-12)
    .demonstration()
    .at_most("the torque is Σ r_i × f_i about the centre of mass to 1e-12", "first principles (point forces at the centres of pressure): an identity, round-off", principle_dev, 1e-12)
    .demonstration()
    .above("reading p_cb as the hinge in body coordinates differs by > 1e-3 τ₀", "the sign of p_cb matters once the hinge is off the centre of mass: the reading is not free", other_reading, 1e-3)
    .demonstration())
}
