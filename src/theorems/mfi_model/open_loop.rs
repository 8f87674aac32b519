//! The exact, flapping model in open loop: hover is an equilibrium of the averaged
//! model only (and the printed gravity sign of (5.1) cannot hover); and the
//! integrator tolerance the flapping models run at, by a convergence study.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{AveragedBody, FlappingBody, flapping_integrator};
use crate::mfi::morphology::Morphology;
use crate::mfi::scenario::HoverScenario;
use crate::mfi::wrench::mean_wrench;
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use nalgebra::{SVector, Vector3};

/// Open loop at v = 0 from rest: hover is an equilibrium of the averaged model, not of the exact one.
pub fn open_loop() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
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
    let printed_gravity = avg.vertical_acceleration_printed_gravity(&x0) / m.gravity;
    let mut max_acc = 0.0f64;
    for (t, x) in times.iter().zip(&xs) {
        max_acc = max_acc.max(acceleration_norm(&exact, *t, x));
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
    .at_most("the averaged state stays at 0 to 1e-9", "hover is an equilibrium of (5.6) at v = 0", avg_drift, 1e-9)
    .demonstration()
    .above("the exact state moves by > 1e-6 m", "the wing forces are periodic, not constant", drift, 1e-6)
    .error(1e-8, "integrator error over 15 wingbeats at rtol 1e-8 (eq-5.4: ≈ 4e-7 relative per wingbeat on mm-scale states)")
    .figure("averaged z̈/g with the printed gravity f_g = Rᵀ(0, 0, +mg)", printed_gravity)
    .below("the printed gravity sign cannot hover (z̈ = 2g)", "an erratum must be seen (E8)", (printed_gravity - 2.0).abs(), 1e-9)
    .demonstration()
    .erratum("E8")
    .reading("instantaneous wing forces include the body's velocity (3.10); body at rest, level, at t = 0"))
}

/// Why the exact flapping models integrate at `rtol = 1e-8` ([`flapping_integrator`]):
/// one wingbeat of the open loop from rest, and one of the hover loop from a
/// perturbed start, against a reference at `rtol = 1e-13`.
pub fn integrator_plateau() -> Result<Evidence, Error> {
    use crate::numerics::integrate::flow;
    let m = Morphology::blowfly()?;
    let open = FlappingBody {
        morphology: m,
        v: SVector::zeros(),
    };
    let hover = HoverScenario::blowfly()?.hover_loop();
    let mut x_pert = SVector::<f64, 12>::zeros();
    x_pert[0] = 2e-3;
    x_pert[7] = 5f64.to_radians();
    let reference = IntegratorOptions {
        rtol: 1e-13,
        atol: 1e-16,
        ..IntegratorOptions::default()
    };
    // The reference's own error: the reference against a run at rtol 1e-12.
    let check = IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-15,
        ..IntegratorOptions::default()
    };
    let tight = IntegratorOptions::default();
    let used = flapping_integrator();
    let mut e = Evidence::new(
        "eq-5.4/integrator-plateau",
        "the exact flapping model's global error over a wingbeat plateaus: the kinks that move with the body's velocity (3.10) limit it, so the flapping models integrate at rtol 1e-8 instead of 1e-10",
    );
    let mut worst_ratio = 0.0f64;
    let (mut ratio_err, mut ref_err) = (0.0f64, 0.0f64);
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
        let err_ref = (run(&check)? - x_ref).amax() / scale;
        let ratio = err_used / err_tight.max(1e-300);
        if ratio >= worst_ratio {
            // Each error is known to ± the reference's error.
            ratio_err = ratio * (err_ref / err_tight.max(1e-300) + err_ref / err_used.max(1e-300));
        }
        worst_ratio = worst_ratio.max(ratio);
        ref_err = ref_err.max(err_ref);
        worst_used = worst_used.max(err_used);
        e = e
            .figure(format!("relative error, rtol 1e-10 ({name})"), err_tight)
            .figure(format!("relative error, rtol 1e-8 ({name})"), err_used)
            .diagnostic(format!("reference vs rtol 1e-12 ({name})"), err_ref);
    }
    Ok(e
        .below(
            "100× looser tolerance costs < 10× in error",
            "a smooth problem's global error scales with the tolerance (~100×); less means the kinks, not the tolerance, set the error",
            worst_ratio,
            10.0,
        )
        .error(ratio_err, "each error is known to ± the reference's own error (reference at rtol 1e-13 vs 1e-12)")
        .at_most(
            "relative error ≤ 1e-5 per wingbeat at rtol 1e-8",
            "far below the O(T) effects measured (ripples ~1e-2 of the state)",
            worst_used,
            1e-5,
        )
        .error(ref_err, "the reference's own error (reference at rtol 1e-13 vs 1e-12)")
        .reading("error in the sup norm of the state after one wingbeat, relative to the state's largest component; reference Dop853 at rtol 1e-13, atol 1e-16"))
}

/// `|p̈|` of the exact body at `(t, x)`, m/s².
fn acceleration_norm(body: &FlappingBody, t: f64, x: &SVector<f64, 12>) -> f64 {
    use crate::model::VectorField;
    let d = body.eval(t, x);
    Vector3::new(d[3], d[4], d[5]).norm()
}

/// §5 intro: "there is no input u*(t) such that s(0) + S(0)w(u*(t), u̇*(t)) = 0", for every
/// input, not only `g₀`.
///
/// The argument (the record's requirements are its steps, each an identity of the model):
/// 1. At `x = 0` the body is at rest, so (3.10) adds nothing and each force (3.6)–(3.8)
///    carries `U_cp = r̂₂Rφ̇`: a wing at a stroke reversal (`φ̇ = 0`) exerts nothing.
/// 2. Each wing's force is ⊥ its span (`n`, `c` ⊥ `e_r`), so about a hinge at the centre of
///    mass its torque is `r̂₂R|F|`; and `|F| ≤ qU(3.8U + C_rot ĉ c_max|ϕ̇|)` (C_N ≤ 3.4, C_T ≤ 0.4).
/// 3. Balance at every `t`: zero torque makes `|F_l| = |F_r|`, `f_z = mg` makes their sum ≥ mg,
///    so each wing needs `U ≥ U_min(Ȧ)` at every `t`, `Ȧ` a bound on `|ϕ̇|`: `φ̇` never vanishes,
///    keeps its sign, and the stroke advances by at least `δ = U_min/(r̂₂R)` rad/s, past any
///    bounded stroke (|φ| ≤ 90°, the reading) within `π/δ`. The wings must flap back and forth,
///    and at each reversal the wrench is zero (for the crate's family, at t = 0 and T/2).
pub fn no_hover_input() -> Result<Evidence, Error> {
    use crate::mfi::aero::{Side, wing_axes, wing_force};
    use crate::mfi::kinematics::WingState;
    use crate::mfi::wrench::wrench_at;
    use rand::{Rng, SeedableRng};
    use std::f64::consts::PI;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5_006);
    let (mut at_reversal, mut max_reversal_wrench) = (0.0f64, 0.0f64);
    let (mut max_ratio, mut max_spanwise) = (0.0f64, 0.0f64);
    let mut e = Evidence::new(
        "sec-5/no-hover-input",
        "no wing motion holds the body at x = 0: a wing at a reversal exerts no force, and a balance at every instant would need both strokes to advance monotonically, without bound",
    );
    for (name, m) in [
        ("blowfly", Morphology::blowfly()?),
        ("fruit fly", Morphology::fruit_fly()?),
    ] {
        let (period, r_cp) = (m.period(), m.r2_hat * m.wing_length);
        let q = 0.5 * m.air_density * m.wing_area;
        let k_rot = m.c_rot() * m.c_hat * m.max_chord();
        let rest = Vector3::zeros();
        for _ in 0..400 {
            for side in [Side::Right, Side::Left] {
                // Any wing state, rates up to 20× the hover kinematics' peaks.
                let mut w = WingState {
                    stroke: rng.random_range(-PI..PI),
                    stroke_rate: 0.0,
                    rotation: rng.random_range(-PI..PI),
                    rotation_rate: rng.random_range(-20.0..20.0) * PI / period,
                };
                at_reversal =
                    at_reversal.max(wing_force(&m, side, &w, &rest).force.norm() / m.f0());
                w.stroke_rate = rng.random_range(-20.0..20.0) * PI / period;
                let f = wing_force(&m, side, &w, &rest).force;
                let u = r_cp * w.stroke_rate.abs();
                let bound = q * u * (3.8 * u + k_rot * w.rotation_rate.abs());
                max_ratio = max_ratio.max(f.norm() / bound);
                let (e_r, _, _) = wing_axes(side, &w, m.stroke_sign);
                if f.norm() > 0.0 {
                    max_spanwise = max_spanwise.max(e_r.dot(&f).abs() / f.norm());
                }
            }
        }
        // The crate's family: every wing reverses at t = 0 and T/2, whatever v.
        for _ in 0..64 {
            let v = SVector::<f64, 6>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            for t in [0.0, 0.5 * period] {
                let w = wrench_at(&m, &v, t, &rest);
                max_reversal_wrench = max_reversal_wrench.max(w.amax() / m.f0().min(m.tau0()));
            }
        }
        // |ϕ̇| over the unit box: (π/4)(2π/T) + max|ġ_γ| = (π²/T)(1/2 + 2/(15√3)).
        let a_box = PI * PI / period * (0.5 + 2.0 / (15.0 * 3f64.sqrt()));
        for (label, a_dot) in [("|β| ≤ 1", a_box), ("10× that", 10.0 * a_box)] {
            let (qa, qb) = (3.8 * q, q * k_rot * a_dot);
            let u_min = (-qb + (qb * qb + 2.0 * qa * m.f0()).sqrt()) / (2.0 * qa);
            let delta = u_min / r_cp;
            e = e
                .figure(
                    format!("{name}, |ϕ̇| ≤ Ȧ ({label}): least |φ̇| of a balance, rad/s"),
                    delta,
                )
                .figure(
                    format!("{name}, |ϕ̇| ≤ Ȧ ({label}): wingbeats for it to sweep 180°"),
                    PI / delta / period,
                );
        }
    }
    Ok(e
        .figure_with_floor("max |F|/f₀ of a wing at a reversal (φ̇ = 0), 800 random states per insect", at_reversal, 0.0)
        .figure("max |F| / qU(3.8U + C_rot ĉ c_max|ϕ̇|), 800 random moving states per insect", max_ratio)
        .figure_with_floor("max |e_r·F|/|F| (force ⊥ span)", max_spanwise, 1e-12)
        .figure_with_floor("max |w(t)| at t = 0, T/2 over 64 random v per insect (units f₀, τ₀)", max_reversal_wrench, 1e-15)
        .at_most("a wing at a reversal exerts no force", "(3.6)–(3.9): every force carries U_cp = r̂₂Rφ̇ (body at rest)", at_reversal, 0.0)
        .demonstration()
        .at_most("|F| ≤ qU(3.8U + C_rot ĉ c_max|ϕ̇|)", "C_N ≤ 3.4, C_T ≤ 0.4 in (3.2); n ⊥ c", max_ratio, 1.0)
        .demonstration()
        .at_most("the force is ⊥ the span to 1e-12", "n = c × e_r and c are ⊥ e_r: the torque about the hinge is r̂₂R|F|", max_spanwise, 1e-12)
        .demonstration()
        .at_most("the crate's inputs leave the wrench zero at t = 0 and T/2", "φ̇ = −(π/3)ω sin ωt + γġ_γ vanishes there for every v (5.8)", max_reversal_wrench, 1e-12)
        .demonstration()
        .reading("u*(t) read as any C¹ wing motion with |ϕ̇| bounded and the stroke bounded (|φ| ≤ 90°: the wing cannot pass through the body); both hinges at the centre of mass, as in both insects of the crate; with offset hinges step 3's |F_l| = |F_r| does not follow and the argument is not made"))
}
