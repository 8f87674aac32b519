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
