//! The flying insect: morphology and TOML, kinematics, aerodynamics, the wrench and its
//! mean, the rigid body, the map, hover/cruise/turn control and trims, thorax actuators,
//! the sawtooth and PWM wings, the shared scenarios.

use crate::*;
use flapping_flight::mfi::Morphology;
use flapping_flight::mfi::actuator::{ActuatedHeld, ActuatedHover, Thorax};
use flapping_flight::mfi::aero::{
    Side, c_n, c_t, lift_3_3, lift_3_12_printed, lift_drag_coefficients, normal_tangential,
    wing_axes, wing_force, wing_force_at_rest, wing_force_vector,
};
use flapping_flight::mfi::body::*;
use flapping_flight::mfi::coefficients::Coefficients;
use flapping_flight::mfi::control::*;
use flapping_flight::mfi::kinematics::{
    WingParams, WingState, basis, inputs, split, wing_accelerations, wing_accelerations_at,
    wing_state, wing_state_at,
};
use flapping_flight::mfi::map::{
    decoupling, fit_map, fit_map_on, fit_pairs, jacobian_at_zero, normalized, printed_w,
    singular_values, unit_box_samples,
};
use flapping_flight::mfi::pwm::*;
use flapping_flight::mfi::sawtooth::{SawParams, Sawtooth, one_dof_wrench, sinc};
use flapping_flight::mfi::scenario::*;
use flapping_flight::mfi::trim::printed_cruise_blocks;
use flapping_flight::mfi::turn::{
    TurnLoop, TurnTrim, turn_linearization, turn_residual, turn_trim,
};
use flapping_flight::mfi::wrench::{
    kinks, kinks_of, mean_wrench, mean_wrench_with, stroke_plane_rotation, torque_3_17, wrench_at,
    wrench_from_states,
};
use flapping_flight::model::{PeriodicField, VectorField};
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, flow, sample};
use flapping_flight::numerics::periodic_orbit::find_periodic_orbit;
use flapping_flight::numerics::validate_phases;
use nalgebra::{Matrix3, SMatrix, SVector, Vector2, Vector3};
use std::f64::consts::PI;

/// Cases in this module (asserted).
const CASES: u32 = 3289;

type V6 = SVector<f64, 6>;

fn v6(s: impl Strategy<Value = f64> + Clone + 'static) -> BoxedStrategy<V6> {
    prop::collection::vec(s, 6).prop_map(V6::from_vec).boxed()
}

/// Parameters in the unit box mostly, hostile sometimes.
fn unit_v() -> BoxedStrategy<V6> {
    v6(mostly(5, -1.0f64..1.0))
}

/// Finite, moderate numbers (the domain of the plain formulas).
fn moderate(xs: &[f64]) -> bool {
    xs.iter().all(|v| v.is_finite() && v.abs() < 1e6)
}

/// `v` with both wings alike: `(γ, γ, β, β, ρ, ρ)`.
fn symmetric(v: &V6) -> V6 {
    V6::from([v[0], v[0], v[2], v[2], v[4], v[4]])
}

/// A perturbed blowfly: field `i` (of the TOML names) scaled by `10^u`.
fn perturbed(i: usize, u: f64) -> Morphology {
    let mut m = *blowfly();
    let k = 10f64.powf(u);
    match i {
        0 => m.mass *= k,
        1 => m.wing_length *= k,
        2 => m.wingbeat_frequency *= k,
        3 => m.wing_area *= k,
        4 => m.body_damping *= k,
        5 => m.air_density *= k,
        6 => m.stroke_plane_tilt = u / 3.0,
        _ => m.r2_hat = (0.5 + u / 10.0).clamp(0.05, 0.95),
    }
    m
}

/// The weight is carried: the mean vertical force at `v = 0` is `mg`.
/// `Ok(false)`: missed within finding 26's region (the caller counts it as known).
fn carries_weight(m: &Morphology) -> Result<bool, Bad> {
    let w = mean_wrench(m, &V6::zeros()).map_err(|e| Bad::Post(format!("mean wrench: {e}")))?;
    check(close(w.wrench[2] / m.f0(), 1.0, 1e-8), || {
        format!(
            "balanced wing lifts {:e} N for a weight of {:e} N",
            w.wrench[2],
            m.f0()
        )
    })?;
    Ok(true)
}

fn toml_value(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:e}")
    }
}

const FIELDS: [&str; 7] = [
    "mass",
    "wing_length",
    "wingbeat_frequency",
    "wing_area",
    "r2_hat",
    "stroke_plane_tilt",
    "body_damping",
];

#[test]
fn fuzz_mfi() {
    let mut m = Module::new("mfi");

    // --- morphology and files ----------------------------------------------------------------
    m.fuzz(
        "Morphology::validate (raw fields)",
        200,
        (0usize..16, hostile()),
        |(i, v)| {
            let mut m = *blowfly();
            match i {
                0 => m.mass = v,
                1 => m.wing_length = v,
                2 => m.wingbeat_frequency = v,
                3 => m.r2_hat = v,
                4 => m.c_hat = v,
                5 => m.x0_hat = v,
                6 => m.air_density = v,
                7 => m.wing_area = v,
                8 => m.max_chord_ratio = v,
                9 => m.inertia[1] = v,
                10 => m.body_damping = v,
                11 => m.gravity = v,
                12 => m.stroke_plane_origin[2] = v,
                13 => m.stroke_plane_tilt = v,
                14 => m.stroke_sign = v,
                _ => m.inertia = [v; 3],
            }
            match m.validate() {
                Ok(()) => {
                    let acc = [m.period(), m.f0(), m.tau0(), m.max_chord(), m.c_rot()];
                    accept_finite("accessors", acc)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "Morphology::from_toml_str",
        200,
        (0usize..FIELDS.len(), hostile(), any::<bool>()),
        |(i, v, balance)| {
            let text = format!(
                "{} = {}\nbalance_wing_area = {balance}\n",
                FIELDS[i],
                toml_value(v)
            );
            match Morphology::from_toml_str(&text) {
                Ok(m) => {
                    m.validate()
                        .map_err(|e| Bad::Post(format!("Ok but invalid: {e}")))?;
                    all_finite(
                        "morphology",
                        [m.mass, m.wing_length, m.wing_area, m.wingbeat_frequency],
                    )?;
                    if balance {
                        carries_weight(&m)?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "Morphology::from_toml_str (hostile text)",
        200,
        prop_oneof![
            hostile_text(),
            (0usize..FIELDS.len(), hostile_text())
                .prop_map(|(i, t)| format!("{} = {t}", FIELDS[i])),
            (0usize..FIELDS.len()).prop_map(|i| format!("{0} = 1.0\n{0} = 2.0", FIELDS[i])),
            prop::collection::vec(hostile(), 0..5).prop_map(|v| format!(
                "inertia = [{}]",
                v.iter()
                    .map(|x| toml_value(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            prop::collection::vec(hostile(), 0..5).prop_map(|v| format!(
                "stroke_plane_origin = [{}]\nbalance_wing_area = true",
                v.iter()
                    .map(|x| toml_value(*x))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            Just("balance_wing_area = 1".to_string()),
            Just("mass = \"heavy\"".to_string()),
            Just("[mass]\nvalue = 1".to_string()),
            Just("stroke_sign = 0.5".to_string()),
            Just("coefficients = \"bogus\"".to_string()),
            Just("coefficients = 3".to_string()),
            Just("coefficients = \"wang2004\"\nbalance_wing_area = true".to_string()),
            Just("mass = 1e-4\nwing_area = 1e-300\nbalance_wing_area = true".to_string()),
            Just("wingbeat_frequency = 1e-300\nbalance_wing_area = true".to_string()),
            Just("gravity = 1e300\nbalance_wing_area = true".to_string()),
            Just("unknown = 3".to_string()),
        ],
        |text| match Morphology::from_toml_str(&text) {
            Ok(m) => {
                m.validate()
                    .map_err(|e| Bad::Post(format!("Ok but invalid: {e}")))?;
                if text.contains("balance_wing_area = true") {
                    carries_weight(&m)?;
                }
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        },
    );
    m.fuzz(
        "Morphology::{balanced, blowfly, fruit_fly}",
        100,
        (0usize..8, mostly(4, -3.0f64..3.0)),
        |(i, u)| {
            let base = if u.is_finite() {
                perturbed(i, u)
            } else {
                Morphology {
                    mass: u,
                    ..*blowfly()
                }
            };
            match base.balanced() {
                Ok(m) => {
                    m.validate()
                        .map_err(|e| Bad::Post(format!("Ok but invalid: {e}")))?;
                    carries_weight(&m)?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "Morphology::from_toml_file",
        50,
        (0u8..6, hostile(), 0usize..FIELDS.len()),
        |(which, v, i)| {
            let dir = std::env::temp_dir().join(format!("ff-fuzz-toml-{}", std::process::id()));
            let _ = std::fs::create_dir_all(&dir);
            let path = match which {
                0 => std::path::PathBuf::from("/nonexistent/insect.toml"),
                1 => dir.clone(),
                2 => std::path::PathBuf::from("/dev/null"),
                3 => std::path::PathBuf::from(""),
                _ => {
                    let p = dir.join(format!("insect-{which}-{i}.toml"));
                    let text = if which == 4 {
                        format!("{} = {}\n", FIELDS[i], toml_value(v))
                    } else {
                        "\u{feff}mass = [1, 2\n\u{0}".to_string()
                    };
                    std::fs::write(&p, text).map_err(|e| Bad::Post(format!("setup: {e}")))?;
                    p
                }
            };
            match Morphology::from_toml_file(&path) {
                Ok(m) => {
                    m.validate()
                        .map_err(|e| Bad::Post(format!("Ok but invalid: {e}")))?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- kinematics and aerodynamics ----------------------------------------------------------
    m.fuzz(
        "kinematics",
        150,
        (
            mostly(4, -0.05f64..0.05),
            mostly(4, decades(-3.0, -1.0)),
            v6(mostly(4, -2.0f64..2.0)),
        ),
        |(t, period, v)| {
            let (r, l) = split(&v);
            let w = wing_state(t, period, &r);
            let b = basis(t, period);
            let w2 = wing_state_at(&b, &r);
            let u = inputs(t, period, &v);
            let (a1, a2) = wing_accelerations(t, period, &l);
            let (b1, b2) = wing_accelerations_at(&b, &l);
            let mut all = vec![t, period];
            all.extend(v.iter());
            if !moderate(&all) || period < 1e-6 {
                return Ok(Out::Survived);
            }
            let vals = [
                w.stroke,
                w.stroke_rate,
                w.rotation,
                w.rotation_rate,
                u[0],
                u[1],
                u[2],
                u[3],
                a1,
                a2,
            ];
            all_finite("wing", vals)?;
            check(w == w2 && (a1, a2) == (b1, b2), || {
                "the basis path differs".into()
            })?;
            // Periodic, and the rates are the derivatives of the angles.
            let wp = wing_state(t + period, period, &r);
            check(
                close(wp.stroke, w.stroke, 1e-9) && close(wp.rotation, w.rotation, 1e-9),
                || "not periodic".into(),
            )?;
            let h = 1e-6 * period;
            let s = (t / period).rem_euclid(1.0);
            if s > 1e-4 && s < 1.0 - 1e-4 && (t / period).abs() < 1e3 {
                let d = (wing_state(t + h, period, &r).stroke
                    - wing_state(t - h, period, &r).stroke)
                    / (2.0 * h);
                check(
                    (d - w.stroke_rate).abs() <= 1e-5 * (1.0 + w.stroke_rate.abs()),
                    || format!("dφ/dt = {d}, stroke_rate = {}", w.stroke_rate),
                )?;
            }
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "aero: coefficients, axes, forces",
        200,
        (
            mostly(4, -4.0f64..4.0),
            v6(mostly(4, -5.0f64..5.0)),
            any::<bool>(),
            mostly(4, -1.0f64..1.0),
            0usize..3,
        ),
        |(alpha, s, left, vb, model)| {
            let m = &Morphology {
                coefficients: Coefficients::ALL[model],
                ..*blowfly()
            };
            let side = if left { Side::Left } else { Side::Right };
            let w = WingState {
                stroke: s[0],
                stroke_rate: s[1] * 100.0,
                rotation: s[2],
                rotation_rate: s[3] * 100.0,
            };
            let body = Vector3::new(vb, s[4] * vb, s[5] * vb);
            let (cn, ct) = (c_n(alpha), c_t(alpha));
            let (cl, cd) = lift_drag_coefficients(alpha);
            let (er, ephi, chord) = wing_axes(side, &w, m.stroke_sign);
            let f = wing_force(m, side, &w, &body);
            let (fv, cop) = wing_force_vector(m, side, &w, &body);
            let (fr, copr) = wing_force_at_rest(m, side, &w);
            let (fr0, _) = wing_force_vector(m, side, &w, &Vector3::zeros());
            let (n_, t_) = normal_tangential(m, &f, &w);
            let l1 = lift_3_3(n_, t_, f.alpha);
            let l2 = lift_3_12_printed(n_, t_, f.alpha);
            let mut all = vec![alpha, vb];
            all.extend(s.iter());
            if !moderate(&all) {
                return Ok(Out::Survived);
            }
            all_finite("coefficients", [cn, ct, cl, cd])?;
            let a = alpha.rem_euclid(PI);
            let (mn, mt) = m
                .coefficients
                .normal_tangential(a.sin().abs(), a.cos().abs());
            let (ml, md) = m.coefficients.lift_drag(a);
            all_finite("the model's coefficients", [mn, mt, ml, md])?;
            check((0.0..=3.5).contains(&mn) && mt.abs() <= 0.45, || {
                format!("{:?}: C_N = {mn}, C_T = {mt}", m.coefficients)
            })?;
            check((0.0..=0.4).contains(&ct), || format!("C_T = {ct}"))?;
            all_finite(
                "force",
                f.force
                    .iter()
                    .chain(fv.iter())
                    .chain(cop.iter())
                    .chain(fr.iter())
                    .chain(copr.iter())
                    .copied()
                    .chain([f.lift, f.drag, f.alpha, f.speed, n_, t_, l1, l2]),
            )?;
            for (name, a) in [("e_r", er), ("e_φ", ephi), ("chord", chord)] {
                check(close(a.norm(), 1.0, 1e-12), || {
                    format!("|{name}| = {}", a.norm())
                })?;
            }
            check(er.dot(&ephi).abs() < 1e-12, || "e_r not ⊥ e_φ".into())?;
            check(
                (0.0..=PI).contains(&f.alpha) && f.speed >= 0.0 && f.lift == f.force[2],
                || format!("{f:?}"),
            )?;
            check(f.force == fv, || {
                "wing_force and wing_force_vector differ".into()
            })?;
            let scale = fr.amax().max(fr0.amax()).max(1e-30);
            check((fr - fr0).amax() <= 1e-9 * scale, || {
                format!("at rest {fr:?} vs general {fr0:?}")
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "wrench_at, wrench_from_states, torque_3_17, stroke_plane_rotation",
        100,
        (unit_v(), mostly(4, 0.0f64..0.01), mostly(4, -3.0f64..3.0)),
        |(v, t, tilt)| {
            let m = Morphology {
                stroke_plane_tilt: tilt,
                ..*blowfly()
            };
            let rot = stroke_plane_rotation(&m);
            let w = wrench_at(&m, &v, t, &Vector3::zeros());
            let (r, l) = split(&v);
            let (wr, wl) = (wing_state(t, m.period(), &r), wing_state(t, m.period(), &l));
            let ws = wrench_from_states(&m, &wr, &wl, &Vector3::zeros());
            let (fr, fl) = (
                wing_force(&m, Side::Right, &wr, &Vector3::zeros()),
                wing_force(&m, Side::Left, &wl, &Vector3::zeros()),
            );
            let tq = torque_3_17(&m, (&wr, &fr), (&wl, &fl));
            let mut all = vec![t, tilt];
            all.extend(v.iter());
            if !moderate(&all) {
                return Ok(Out::Survived);
            }
            all_finite(
                "wrench",
                w.iter()
                    .chain(ws.iter())
                    .chain(tq.printed.iter())
                    .chain(tq.corrected.iter())
                    .copied(),
            )?;
            check(
                (rot * rot.transpose() - Matrix3::identity()).amax() < 1e-12,
                || "R_cb not orthogonal".into(),
            )?;
            check((w - ws).amax() <= 1e-12 * w.amax().max(1e-12), || {
                "wrench_at ≠ wrench_from_states".into()
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "kinks, kinks_of",
        100,
        (
            v6(mostly(3, -10.0f64..10.0)),
            mostly(4, decades(-3.0, -1.0)),
        ),
        |(v, period)| {
            let (r, l) = split(&v);
            let k1 = kinks(period, &r);
            let k2 = kinks_of(period, &[r, l]);
            let mut all = vec![period];
            all.extend(v.iter());
            if !moderate(&all) {
                return Ok(Out::Survived);
            }
            all_finite("kinks", k1.iter().chain(&k2).copied())?;
            check(k1.iter().chain(&k2).all(|s| (0.0..1.0).contains(s)), || {
                format!("kinks {k2:?}")
            })?;
            check(k2.len() >= k1.len(), || "kinks_of lost kinks".into())?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "mean_wrench",
        150,
        prop::collection::vec(hostile(), 6),
        |v| {
            let v = V6::from_vec(v);
            match mean_wrench(blowfly(), &v) {
                Ok(w) => accept_finite("wrench", w.wrench.iter().copied()),
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "mean_wrench (symmetry, start phase)",
        150,
        (
            unit_v(),
            any::<bool>(),
            mostly(4, 0.0f64..1.0),
            prop_oneof![3 => Just(48usize), 1 => hostile_usize()],
        ),
        |(v, sym, start, nodes)| {
            let m = blowfly();
            let v = if sym { symmetric(&v) } else { v };
            let a = match mean_wrench(m, &v) {
                Ok(a) => a,
                Err(e) => return rejected(&e),
            };
            all_finite("wrench", a.wrench.iter().copied())?;
            check(a.pieces >= 1 && a.nodes >= a.pieces, || {
                format!("{} pieces, {} nodes", a.pieces, a.nodes)
            })?;
            if sym {
                // Mirror symmetry: no lateral force, roll or yaw torque.
                let (f0, t0) = (m.f0(), m.tau0());
                check(
                    a.wrench[1].abs() <= 1e-12 * f0
                        && a.wrench[3].abs() <= 1e-12 * t0
                        && a.wrench[5].abs() <= 1e-12 * t0,
                    || format!("a symmetric stroke gives {:?}", a.wrench),
                )?;
            }
            match mean_wrench_with(m, &v, nodes, start) {
                Ok(b) => {
                    all_finite("wrench", b.wrench.iter().copied())?;
                    if nodes >= 32 && v.amax() <= 2.0 {
                        let scale = m.f0().max(a.wrench.amax());
                        check((a.wrench - b.wrench).amax() <= 1e-9 * scale, || {
                            format!(
                                "the mean depends on the start phase: {:?} vs {:?}",
                                a.wrench, b.wrench
                            )
                        })?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- rigid body --------------------------------------------------------------------------
    m.fuzz(
        "body: rotations, rates, rigid_body_rhs, flapping_rhs",
        150,
        (v6(mostly(4, -3.0f64..3.0)), v6(mostly(4, -1.0f64..1.0))),
        |(e, x6)| {
            let m = blowfly();
            let euler = Vector3::new(e[0], e[1], e[2]);
            let rate = Vector3::new(e[3], e[4], e[5]);
            let trig = EulerTrig::new(&euler);
            let r = rotation(&euler);
            let w = euler_to_body_rate(&euler);
            let wp = euler_to_body_rate_printed(&euler);
            let wd = euler_to_body_rate_dot(&euler, &rate);
            let wi = body_rate_to_euler(&euler);
            let sk = Matrix3::new(0.0, -e[5], e[4], e[5], 0.0, -e[3], -e[4], e[3], 0.0);
            let ve = vee(&sk);
            let mut x = SVector::<f64, 12>::zeros();
            for i in 0..6 {
                x[i] = x6[i] * 1e-2;
                x[6 + i] = e[i];
            }
            let hover = V6::from([0.0, 0.0, m.f0(), 0.0, 0.0, 0.0]);
            let dx = rigid_body_rhs(m, &x, &hover);
            let dx2 = rigid_body_rhs_with(m, &x, &hover, &trig, &trig.rotation());
            let fl = flapping_rhs(m, &x6, 0.001, &x);
            let avg = AveragedBody {
                morphology: *m,
                mean_wrench: hover,
            };
            let pg = avg.vertical_acceleration_printed_gravity(&x);
            let mut all = e.iter().copied().collect::<Vec<_>>();
            all.extend(x6.iter());
            if !moderate(&all) {
                return Ok(Out::Survived);
            }
            all_finite(
                "R, W",
                r.iter()
                    .chain(w.iter())
                    .chain(wp.iter())
                    .chain(wd.iter())
                    .chain(ve.iter())
                    .copied(),
            )?;
            check(
                (r * r.transpose() - Matrix3::identity()).amax() < 1e-12
                    && close(r.determinant(), 1.0, 1e-12),
                || "R not a rotation".into(),
            )?;
            check((ve - rate).amax() == 0.0, || "vee(skew(ω)) ≠ ω".into())?;
            check(
                r == trig.rotation() && w == trig.body_rate() && wd == trig.body_rate_dot(&rate),
                || "EulerTrig differs".into(),
            )?;
            check(dx == dx2, || "rigid_body_rhs_with differs".into())?;
            if e[1].cos().abs() > 1e-3 {
                all_finite("W⁻¹", wi.iter().copied())?;
                check(
                    (w * wi - Matrix3::identity()).amax() < 1e-9 / e[1].cos().abs(),
                    || "W W⁻¹ ≠ I".into(),
                )?;
                all_finite("rhs", dx.iter().chain(fl.iter()).copied().chain([pg]))?;
                check(close(pg, dx[5] + 2.0 * m.gravity, 1e-12), || {
                    "printed gravity is not +2g".into()
                })?;
            }
            // At rest, level, the hover wrench balances gravity exactly.
            let z = rigid_body_rhs(m, &SVector::zeros(), &hover);
            check(z.amax() <= 1e-12 * m.gravity, || {
                format!("hover is not an equilibrium: {z:?}")
            })?;
            Ok(Out::Accepted)
        },
    );
    m.fuzz(
        "FlappingBody: breakpoints and one wingbeat",
        60,
        (v6(mostly(3, -1.5f64..1.5)), v6(mostly(4, -1e-2f64..1e-2))),
        |(v, x6)| {
            let body = FlappingBody {
                morphology: *blowfly(),
                v,
            };
            let b = body.breakpoints();
            if !v.iter().all(|x| x.is_finite() && x.abs() < 1e6) {
                return Ok(Out::Survived);
            }
            check(validate_phases(&b).is_ok(), || {
                format!("breakpoints {b:?} are not valid phases")
            })?;
            let mut x = SVector::<f64, 12>::zeros();
            for i in 0..6 {
                x[i] = x6[i];
            }
            let o = flapping_integrator();
            let s = Schedule::of(&body).map_err(|e| Bad::Post(e.to_string()))?;
            match flow(&body, &s, 0.0, &x, body.period(), &o) {
                Ok(y) => accept_finite("state", y.iter().copied()),
                Err(e) => rejected(&e),
            }
        },
    );

    // --- the map -------------------------------------------------------------------------------
    m.fuzz(
        "map: unit_box_samples, fit_map, fit_map_on, fit_pairs",
        100,
        (
            prop_oneof![3 => 0usize..30, 1 => hostile_usize()],
            any::<u64>(),
            0u8..3,
            unit_v(),
        ),
        |(n, seed, which, v)| {
            let vs = match unit_box_samples(n, seed) {
                Ok(vs) => vs,
                Err(e) => return rejected(&e),
            };
            if n >= 1 << 16 {
                // A fit's cost is proportional to the count asked for (7 µs a sample).
                return Ok(Out::Survived);
            }
            let m = blowfly();
            check(vs.len() == n && vs.iter().all(|v| v.amax() <= 1.0), || {
                "samples outside the unit box".into()
            })?;
            let fit = match which {
                0 => fit_map(m, n, seed),
                1 => {
                    let mut vs = vs.clone();
                    vs.push(v);
                    fit_map_on(m, &vs)
                }
                _ => {
                    let ws: Vec<V6> = vs
                        .iter()
                        .map(|v| blowfly_fit().w0 + blowfly_fit().w * v)
                        .collect();
                    fit_pairs(&vs, &ws)
                }
            };
            match fit {
                Ok(f) => {
                    all_finite(
                        "fit",
                        f.w0.iter()
                            .chain(f.w.iter())
                            .chain(&f.r_squared)
                            .chain(&f.max_residual)
                            .copied(),
                    )?;
                    // The fit reproduces its samples: predicted = w₀ + W v, and the
                    // residuals are the reported ones.
                    let big = f
                        .samples
                        .iter()
                        .map(|(_, e, p)| e.amax().max(p.amax()))
                        .fold(0.0, f64::max);
                    for (k, (sv, exact, pred)) in f.samples.iter().enumerate() {
                        check(
                            (f.w0 + f.w * sv - pred).amax() <= 1e-12 * pred.amax().max(1e-12),
                            || format!("sample {k}: predicted ≠ w₀ + W v"),
                        )?;
                        for i in 0..6 {
                            check(
                                (exact[i] - pred[i]).abs()
                                    <= f.max_residual[i] * (1.0 + 1e-9) + 1e-10 * big,
                                || format!("sample {k}: residual above max_residual"),
                            )?;
                        }
                        if which == 0 {
                            let w = mean_wrench(m, sv)
                                .map_err(|e| Bad::Post(e.to_string()))?
                                .wrench;
                            check(w == *exact, || {
                                format!("sample {k}: the exact value is not the mean wrench")
                            })?;
                        }
                    }
                    if which == 2 {
                        check(
                            (f.w - blowfly_fit().w).amax() <= 1e-9 * blowfly_fit().w.amax(),
                            || "exact affine pairs not recovered".into(),
                        )?;
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "map: fit_pairs (mismatched, hostile)",
        60,
        (
            prop::collection::vec(unit_v(), 0..12),
            prop::collection::vec(v6(hostile()), 0..12),
        ),
        |(vs, ws)| match fit_pairs(&vs, &ws) {
            Ok(f) => {
                check(vs.len() == ws.len(), || {
                    format!("{} inputs and {} outputs fitted", vs.len(), ws.len())
                })?;
                accept_finite("fit", f.w0.iter().chain(f.w.iter()).copied())
            }
            Err(e) => rejected(&e),
        },
    );
    m.fuzz(
        "map: jacobian_at_zero, normalized, singular_values, decoupling",
        80,
        (v6(hostile()), 0u8..3, 0usize..6),
        |(row, which, i)| {
            let m = blowfly();
            let mut w = match which {
                0 => blowfly_fit().w,
                1 => printed_w(),
                _ => SMatrix::<f64, 6, 6>::zeros(),
            };
            for j in 0..6 {
                w[(i, j)] = row[j];
            }
            let nw = normalized(m, &w);
            let finite_w = w.iter().all(|x| x.is_finite());
            if finite_w {
                all_finite("normalized", nw.iter().copied())?;
            }
            let mut out = Out::Rejected;
            match singular_values(&w) {
                Ok(s) => {
                    all_finite("σ", s)?;
                    check(s.windows(2).all(|p| p[0] >= p[1]) && s[5] >= 0.0, || {
                        format!("σ = {s:?}")
                    })?;
                    out = Out::Accepted;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            match decoupling(&w) {
                Ok((t, res, lat)) => {
                    all_finite("T", t.iter().chain(lat.iter()).copied().chain([res]))?;
                    check(res <= 1e-6, || format!("W T ≠ E: residual {res:e}"))?;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            if which == 0 && i == 0 {
                let (w0, j) = jacobian_at_zero(m).map_err(|e| Bad::Post(e.to_string()))?;
                all_finite("jacobian", w0.iter().chain(j.iter()).copied())?;
            }
            Ok(out)
        },
    );

    // --- control and trims --------------------------------------------------------------------
    m.fuzz(
        "design_hover",
        100,
        (hostile(), hostile(), hostile(), hostile(), hostile()),
        |(p, v, a, r, i)| {
            let w = HoverWeights {
                position: p,
                velocity: v,
                angle: a,
                rate: r,
                input: i,
            };
            match design_hover(blowfly(), &blowfly_fit().w, &w) {
                Ok(d) => {
                    all_finite("K", d.k.iter().copied())?;
                    hurwitz_design(&d)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "hover_linearization, controllability, design_hover (scaled weights)",
        100,
        (
            prop::array::uniform5(mostly(4, -4.0f64..4.0)),
            0usize..8,
            mostly(4, -2.0f64..2.0),
        ),
        |(us, i, u)| {
            let m = perturbed(i, u);
            let base = HoverWeights::default();
            let k = |j: usize| 10f64.powf(us[j]);
            let w = HoverWeights {
                position: base.position * k(0),
                velocity: base.velocity * k(1),
                angle: base.angle * k(2),
                rate: base.rate * k(3),
                input: base.input * k(4),
            };
            let (a, b) = hover_linearization(&m, &blowfly_fit().w);
            if m.validate().is_ok() {
                all_finite("A, B", a.iter().chain(b.iter()).copied())?;
                match controllability_rank(&a, &b) {
                    Ok(rk) => check(rk == 12, || format!("(5.21) has controllability rank {rk}"))?,
                    Err(e) => readable(&e.to_string())?,
                }
                if let Ok(g) = controllability_gap(&a, &b) {
                    check((0.0..=1.0).contains(&g), || format!("gap {g}"))?;
                }
            }
            match design_hover(&m, &blowfly_fit().w, &w) {
                Ok(d) => hurwitz_design(&d),
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz("cruise_trim", 150, (hostile(), hostile()), |(vx, vz)| {
        let (m, fit) = (blowfly(), blowfly_fit());
        match cruise_trim(m, &fit.w0, &fit.w, vx, vz) {
            Ok(t) => {
                all_finite("trim", t.v.iter().copied().chain([t.pitch, t.thrust]))?;
                check(t.v.amax() <= 1.0, || "a trim outside the unit box".into())?;
                // Balance: R(θ₀)(0, 0, f₀) = c v* + mg ẑ, and the map gives (0, f₀, 0, 0, 0).
                let r = rotation(&Vector3::new(0.0, t.pitch, 0.0));
                let bal = (r * Vector3::new(0.0, 0.0, t.thrust)
                    - (t.velocity * m.body_damping + Vector3::new(0.0, 0.0, m.f0())))
                .amax();
                check(bal <= 1e-12 * m.f0(), || {
                    format!("the trim does not balance: {bal:e} N")
                })?;
                let w = fit.w0 + fit.w * t.v;
                let want = [0.0, 0.0, t.thrust, 0.0, 0.0, 0.0];
                for i in [0usize, 2, 3, 4, 5] {
                    let unit = if i < 3 { m.f0() } else { m.tau0() };
                    check((w[i] - want[i]).abs() <= 1e-9 * unit, || {
                        format!("the map gives {w:?} at the trim")
                    })?;
                }
                let (n1, n2) = printed_cruise_blocks(m, &t);
                all_finite("printed blocks", n1.iter().chain(n2.iter()).copied())?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
    m.fuzz("turn_trim", 150, (hostile(), hostile()), |(speed, rate)| {
        let (m, fit) = (blowfly(), blowfly_fit());
        match turn_trim(m, &fit.w0, &fit.w, speed, rate) {
            Ok(t) => {
                all_finite(
                    "trim",
                    t.v.iter().copied().chain([
                        t.bank,
                        t.pitch,
                        t.thrust,
                        t.radius().abs().min(1.0),
                    ]),
                )?;
                check(t.v.amax() <= 1.0, || "a trim outside the unit box".into())?;
                // R(Θ)ẑ|F| is the required world force (bV, mΩV, mg).
                let r = rotation(&Vector3::new(t.bank, t.pitch, 0.0));
                let f = r * Vector3::new(0.0, 0.0, t.thrust);
                let want = Vector3::new(m.body_damping * speed, m.mass * rate * speed, m.f0());
                check((f - want).amax() <= 1e-12 * want.amax().max(m.f0()), || {
                    format!("{f:?} vs {want:?}")
                })?;
                // Balanced in the heading frame but for the map's lateral force.
                let res = turn_residual(m, &fit.w0, &fit.w, &t).amax();
                let fy = (fit.w0 + fit.w * t.v)[1].abs() / m.mass;
                check(
                    res <= fy + 1e-9 * (1.0 + t.rate.abs() * t.speed.abs() + m.gravity),
                    || format!("turn residual {res:e} > |f_y|/m = {fy:e}"),
                )?;
                all_finite("state", t.state().iter().copied())?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
    m.fuzz(
        "cruise and turn: linearizations, design_cruise, TurnLoop",
        40,
        (
            mostly(4, 0.0f64..1.0),
            mostly(4, -2.0f64..2.0),
            v6(mostly(4, -1e-2f64..1e-2)),
            0usize..3,
        ),
        |(speed, rate, dz, beats)| {
            let (m, fit) = (blowfly(), blowfly_fit());
            let trim = match turn_trim(m, &fit.w0, &fit.w, speed, rate) {
                Ok(t) => t,
                Err(e) => return rejected(&e),
            };
            let (a, b) = turn_linearization(m, &fit.w0, &fit.w, &trim);
            all_finite("A, B", a.iter().chain(b.iter()).copied())?;
            if let Ok(c) = cruise_trim(m, &fit.w0, &fit.w, speed, 0.0) {
                let (ac, bc) = cruise_linearization(m, &fit.w0, &fit.w, &c);
                all_finite("cruise A, B", ac.iter().chain(bc.iter()).copied())?;
                check(TurnTrim::from_cruise(&c).rate == 0.0, || {
                    "a cruise is a turn of rate 0".into()
                })?;
            }
            let (k, l) = match design_cruise(&a, &b, &HoverWeights::default()) {
                Ok(x) => x,
                Err(e) => return rejected(&e),
            };
            check(l.closed_loop.iter().all(|z| z.re < 0.0), || {
                "cruise design not Hurwitz".into()
            })?;
            let lp = TurnLoop {
                morphology: *m,
                trim,
                k,
            };
            let mut z0 = trim.state();
            for i in 0..6 {
                z0[i] += dz[i];
            }
            let _ = (lp.unclipped_command(&z0), lp.command(&z0));
            match lp.settle(&z0, beats, &flapping_integrator()) {
                Ok((z, peak)) => accept_finite("settled", z.iter().copied().chain([peak])),
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "HoverLoop: error, command, command_sup, held_wingbeat",
        60,
        (
            prop::collection::vec(mostly(4, -1e-2f64..1e-2), 12),
            mostly(4, -4.0f64..4.0),
            hostile(),
        ),
        |(xv, heading, rtol)| {
            let s = blowfly_scenario();
            let lp = HoverLoop {
                heading,
                ..s.hover_loop()
            };
            let x = SVector::<f64, 12>::from_vec(xv.clone());
            let e = lp.error(&x);
            let c = lp.command(&x);
            let u = lp.unclipped_command(&x);
            let domain = moderate(&xv) && heading.is_finite();
            if domain {
                all_finite(
                    "error, command",
                    e.iter().chain(c.iter()).chain(u.iter()).copied(),
                )?;
                check(c.amax() <= 1.0, || "a command outside the unit box".into())?;
                check(e[8] > -PI - 1e-12 && e[8] <= PI + 1e-12, || {
                    format!("heading error {} not wrapped", e[8])
                })?;
            }
            let o = IntegratorOptions {
                rtol,
                ..flapping_integrator()
            };
            match lp.held_wingbeat(&x, &o) {
                Ok(y) => {
                    all_finite("state", y.iter().copied())?;
                    let sched = Schedule::of(&lp).map_err(|e| Bad::Post(e.to_string()))?;
                    let ts = [0.0, 0.5 * lp.period(), lp.period()];
                    let xs = sample(&lp, &sched, 0.0, &x, &ts, &flapping_integrator())
                        .map_err(|e| Bad::Post(e.to_string()))?;
                    match lp.command_sup(&sched, &ts, &xs, &flapping_integrator()) {
                        Ok(b) => {
                            all_finite("sup", [b.lower, b.upper])?;
                            check(b.lower <= b.upper, || "sup bounds reversed".into())?;
                        }
                        Err(e) => readable(&e.to_string())?,
                    }
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "hover orbit carries the weight",
        8,
        (mostly(8, -0.5f64..0.5), mostly(8, -0.3f64..0.3)),
        |(heading, kscale)| {
            let s = blowfly_scenario();
            // Finding 30: the default Jacobian's step grows with |ψ|: far headings give a
            // wrong monodromy (a stable orbit reported with ρ > 1).
            if heading.abs() > 1e3 && skip_known() {
                return Ok(Out::Known(30));
            }
            let lp = HoverLoop {
                heading,
                k: s.design.k * (1.0 + kscale),
                morphology: s.morphology,
            };
            let mut guess = SVector::<f64, 12>::zeros();
            if heading.is_finite() {
                guess[8] = heading;
            }
            let opts = flapping_shooting();
            match find_periodic_orbit(&lp, &guess, &opts) {
                Ok(orbit) => {
                    all_finite("orbit", orbit.x0.iter().copied())?;
                    check(orbit.spectral_radius() < 1.0, || {
                        format!("hover orbit unstable: ρ = {}", orbit.spectral_radius())
                    })?;
                    // tests/hover_balance.rs: (1/T)∫ R f dt = mg ẑ on the orbit.
                    let m = s.morphology;
                    let mut acc = Vector3::zeros();
                    let n = orbit.samples.len();
                    for k in 0..n - 1 {
                        let f = |i: usize| {
                            let x = &orbit.samples[i];
                            let r = rotation(&Vector3::new(x[6], x[7], x[8]));
                            let vb = r.transpose() * Vector3::new(x[3], x[4], x[5]);
                            let w = wrench_at(&m, &lp.command(x), orbit.times[i], &vb);
                            r * Vector3::new(w[0], w[1], w[2])
                        };
                        acc += (f(k) + f(k + 1)) * (0.5 * (orbit.times[k + 1] - orbit.times[k]));
                    }
                    let mean = acc / orbit.period;
                    check(
                        (mean - Vector3::new(0.0, 0.0, m.f0())).amax() <= 5e-3 * m.f0(),
                        || format!("mean force {mean:?} on the orbit, weight {}", m.f0()),
                    )?;
                    let avg = AveragedHoverLoop {
                        morphology: m,
                        k: lp.k,
                    };
                    all_finite("averaged loop", avg.eval(0.0, &orbit.x0).iter().copied())?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );

    // --- actuators -------------------------------------------------------------------------------
    m.fuzz(
        "thorax actuators",
        80,
        (
            v6(mostly(4, -2.0f64..2.0)),
            prop::collection::vec(mostly(4, -1e-2f64..1e-2), 12),
            mostly(4, 0.0f64..0.01),
        ),
        |(u, xv, t)| {
            let th = Thorax::blowfly();
            let tq = th.torque(u[0], u[1] * 100.0, u[2] * 1e4);
            let acc = th.acceleration(u[0], u[1] * 100.0, tq);
            let s = blowfly_scenario();
            let act = ActuatedHover {
                hover: s.hover_loop(),
                thorax: th,
            };
            let x = SVector::<f64, 12>::from_vec(xv.clone());
            let torques = act.torques(t, &x);
            let st = act.on_steady_state(t, &x);
            let d1 = act.eval(t, &st);
            let held = ActuatedHeld {
                morphology: s.morphology,
                thorax: th,
                v: u,
            };
            let d2 = held.eval(t, &st);
            let mut all = u.iter().copied().collect::<Vec<_>>();
            all.extend(xv.iter().chain([&t]));
            if !moderate(&all) {
                return Ok(Out::Survived);
            }
            check(close(acc, u[2] * 1e4, 1e-9), || {
                format!("acceleration(torque(ü)) = {acc}, not {}", u[2] * 1e4)
            })?;
            all_finite(
                "actuated",
                torques
                    .iter()
                    .chain(st.iter())
                    .chain(d1.iter())
                    .chain(d2.iter())
                    .copied(),
            )?;
            check(
                torques.iter().all(|q| q.abs() <= 10.0 * th.torque_limit),
                || format!("torques {torques:?}"),
            )?;
            check(
                act.period() == s.morphology.period() && held.period() == s.morphology.period(),
                || "period".into(),
            )?;
            Ok(Out::Accepted)
        },
    );

    // --- the sawtooth wing -------------------------------------------------------------------
    m.fuzz(
        "sawtooth",
        150,
        (
            (
                mostly(4, 0.05f64..0.95),
                mostly(4, -0.3f64..0.3),
                mostly(4, -0.3f64..0.3),
            ),
            (
                mostly(4, 0.05f64..0.95),
                mostly(4, -0.3f64..0.3),
                mostly(4, -0.3f64..0.3),
            ),
            prop_oneof![3 => 16usize..64, 1 => hostile_usize()],
            mostly(4, 0.0f64..0.01),
            (0usize..8, mostly(6, -1.0f64..1.0)),
        ),
        |((r1, k1, g1), (r2, k2, g2), nodes, t, (i, u))| {
            let base = if u.is_finite() {
                perturbed(i, u)
            } else {
                Morphology {
                    mass: u,
                    ..*blowfly()
                }
            };
            let saw = match Sawtooth::balanced(&base) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let l = SawParams {
                rho: r1,
                kappa: k1,
                gamma: g1,
            };
            let r = SawParams {
                rho: r2,
                kappa: k2,
                gamma: g2,
            };
            // Balanced: the nominal stroke's mean vertical force is mg (5.41).
            let nominal = SawParams {
                rho: 0.5,
                kappa: 0.0,
                gamma: 0.0,
            };
            let fz = saw.mean_closed_form(&nominal, &nominal)[2];
            check(close(fz / base.f0(), 1.0, 1e-9), || {
                format!("the balanced sawtooth lifts {fz:e} for {:e}", base.f0())
            })?;
            let _ = (
                sinc(t),
                one_dof_wrench(saw.force_constant, saw.arm, (t, 1.0), (-t, 1.0)),
            );
            let params = [r1, k1, g1, r2, k2, g2, t];
            // The model's range: strokes below ±π, both downstroke fractions inside (0, 1),
            // enough nodes to resolve the pieces.
            let sweep = |p: &SawParams| saw.a0 * ((1.0 + p.kappa).abs() + p.gamma.abs());
            let domain = moderate(&params)
                && [r1, r2].iter().all(|p| *p > 1e-6 && *p < 1.0 - 1e-6)
                && sweep(&l) < PI
                && sweep(&r) < PI
                && nodes >= 16;
            let q = match saw.mean_by_quadrature(&l, &r, nodes) {
                Ok(q) => q,
                Err(e) => return rejected(&e),
            };
            let c = saw.mean_closed_form(&l, &r);
            let p = saw.mean_printed(&l, &r);
            let w = saw.wrench(&l, &r, t);
            let st = saw.stroke(&l, t);
            if !domain {
                return Ok(Out::Survived);
            }
            all_finite(
                "sawtooth",
                q.iter()
                    .chain(c.iter())
                    .chain(p.iter())
                    .chain(w.iter())
                    .copied()
                    .chain([st.0, st.1]),
            )?;
            let scale = c.amax().max(base.f0());
            check((q - c).amax() <= 1e-9 * scale, || {
                format!("quadrature {q:?} vs closed form {c:?}")
            })?;
            Ok(Out::Accepted)
        },
    );

    m.fuzz(
        "SawParams::split, printed_linearization, SawtoothBody, SawtoothHover: breakpoints, command, wingbeat",
        40,
        (
            v6(mostly(4, 0.0f64..1.0)),
            prop::collection::vec(mostly(4, -1e-2f64..1e-2), 12),
            0usize..3,
        ),
        |(v, xv, k)| {
            use flapping_flight::mfi::sawtooth::{
                HOVER_BOX, SawtoothBody, SawtoothHover, v0 as saw_v0,
            };
            let base = *blowfly();
            let saw = match Sawtooth::balanced(&base) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let (l, r) = SawParams::split(&v);
            check(l.rho.to_bits() == v[0].to_bits() && r.gamma.to_bits() == v[5].to_bits(), || {
                "split out of order".into()
            })?;
            all_finite("printed (5.41)", saw.printed_linearization().iter().copied())?;
            let body = SawtoothBody {
                morphology: base,
                saw,
                v,
            };
            let b = body.breakpoints();
            if v.iter().all(|x| x.is_finite()) {
                check(validate_phases(&b).is_ok(), || format!("breakpoints {b:?}"))?;
            }
            // A gain of the hover design's size (the 2-DOF scenario's), scaled down.
            let hover = SawtoothHover {
                morphology: base,
                saw,
                k: blowfly_scenario().design.k * 0.1,
            };
            let x = SVector::<f64, 12>::from_vec(xv.clone());
            let c = hover.command(&x);
            let _ = hover.unclipped_command(&x);
            if moderate(&xv) {
                check((c - saw_v0()).amax() <= HOVER_BOX + 1e-15, || {
                    "a sawtooth command outside its box".into()
                })?;
            }
            match hover.wingbeat(k, &x, &flapping_integrator()) {
                Ok(y) => accept_finite("state", y.iter().copied()),
                Err(e) => rejected(&e),
            }
        },
    );

    // --- the PWM wing ------------------------------------------------------------------------
    m.fuzz(
        "PwmInsect::new (balanced, 120° stroke)",
        60,
        (
            mostly(4, decades(2.5, 3.5)),
            mostly(4, 0.3f64..30.0),
            mostly(4, decades(-1.0, 1.0)),
            (0usize..8, mostly(6, -1.0f64..1.0)),
        ),
        |(w0, q, gain, (i, u))| {
            let base = if u.is_finite() {
                perturbed(i, u)
            } else {
                Morphology {
                    mass: u,
                    ..*blowfly()
                }
            };
            let act = PwmActuator {
                omega0: w0,
                q,
                gain,
            };
            match PwmInsect::new(base, act) {
                Ok(ins) => {
                    all_finite(
                        "insect",
                        [
                            ins.voltage,
                            ins.force_constant,
                            ins.period(),
                            ins.tau0(),
                            ins.implied_wing_area(),
                        ],
                    )?;
                    let fz = ins
                        .mean_wrench(&v0())
                        .map_err(|e| Bad::Post(e.to_string()))?[2];
                    check(close(fz / base.f0(), 1.0, 1e-9), || {
                        format!("the balanced PWM wing lifts {fz:e} for {:e}", base.f0())
                    })?;
                    let ss = ins
                        .steady_state(&PwmParams::NOMINAL)
                        .map_err(|e| Bad::Post(e.to_string()))?;
                    let (lo, hi) = ins.stroke_range(&ss);
                    check(close(hi - lo, 2.0 * PI / 3.0, 1e-9), || {
                        format!("stroke range {}°", (hi - lo).to_degrees())
                    })?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "PwmInsect: steady_state, fourier, voltage, reversals, mean_wrench",
        150,
        (
            mostly(4, 0.05f64..0.95),
            mostly(4, -0.5f64..0.5),
            mostly(4, -0.5f64..0.5),
            mostly(4, 0.0f64..0.01),
            prop_oneof![3 => 8usize..40, 1 => hostile_usize()],
            v6(mostly(5, -0.2f64..0.2)),
        ),
        |(duty, amp, off, t, n, dv)| {
            let ins = pwm_blowfly();
            let p = PwmParams {
                duty,
                amplitude: amp,
                offset: off,
            };
            if !(amp.abs() < 1e6 && off.abs() < 1e6) {
                let _ = (ins.voltage(&p, t), ins.steady_state(&p).map(|s| s.at(t)));
                return Ok(Out::Survived);
            }
            let volt = ins.voltage(&p, t);
            let _ = (
                ins.actuator.transfer(t * 1e5),
                ins.actuator.rhs(t, t, t),
                ins.actuator.propagator(t),
            );
            let ss = match ins.steady_state(&p) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let at = ss.at(t);
            if !(t.is_finite() && t.abs() < 1e6) {
                return Ok(Out::Survived);
            }
            all_finite(
                "steady state",
                [ss.x0[0], ss.x0[1], ss.x1[0], ss.x1[1], at[0], at[1]],
            )?;
            // Periodic: the piece from dT to T ends where the one from 0 began.
            let back = ss.at(ss.period * (1.0 - 1e-12));
            check(
                (back - ss.x0).amax() <= 1e-6 * (1.0 + ss.x0.amax() + ss.x0[1].abs() * 1e-3),
                || format!("not periodic: {back:?} vs {:?}", ss.x0),
            )?;
            let rev = ins.reversals(&ss);
            check(rev.iter().all(|s| (0.0..1.0).contains(s)), || {
                format!("reversals {rev:?}")
            })?;
            if n <= 4096 {
                let h = ins.fourier(&p, n, t, false);
                let _ = ins.fourier(&p, n, t, true);
                let (eh, _) = ins.fourier_tail_bounds(&p, n);
                all_finite("fourier", [h[0], h[1], eh, volt])?;
                check(
                    (h[0] - at[0]).abs() <= eh + 1e-9 * (1.0 + at[0].abs()),
                    || {
                        format!(
                            "Fourier h = {}, closed form {}, tail bound {eh:e}",
                            h[0], at[0]
                        )
                    },
                )?;
            }
            // Beyond 4096 harmonics `fourier` is not run: its cost is linear in the count
            // the caller asks for, with no allocation (see its docs and the module's "Not
            // fuzzed").
            let v = v0() + dv;
            match ins.mean_wrench(&v) {
                Ok(w) => {
                    all_finite(
                        "mean wrench",
                        w.iter().chain(ins.normalize(&w).iter()).copied(),
                    )?;
                    let w1 = ins.wrench(&at, &at);
                    all_finite("wrench", w1.iter().copied())?;
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "PwmInsect::mean_wrench_with, fit_pwm_map, jacobian_at_v0",
        40,
        (
            prop_oneof![3 => 8usize..40, 1 => hostile_usize()],
            0usize..20,
            any::<u64>(),
            v6(hostile()),
        ),
        |(nodes, n, seed, v)| {
            let ins = pwm_blowfly();
            let mut out = Out::Rejected;
            match ins.mean_wrench_with(&v, nodes) {
                Ok(w) => {
                    all_finite("mean wrench", w.iter().copied())?;
                    out = Out::Accepted;
                }
                Err(e) => {
                    rejected(&e)?;
                }
            }
            match fit_pwm_map(ins, n, seed) {
                Ok(f) => all_finite("fit", f.w0.iter().chain(f.w.iter()).copied())?,
                Err(e) => {
                    rejected(&e)?;
                }
            }
            if n == 0 {
                let j = jacobian_at_v0(ins).map_err(|e| Bad::Post(e.to_string()))?;
                all_finite("J", j.iter().chain(printed_map().iter()).copied())?;
            }
            Ok(out)
        },
    );
    m.fuzz(
        "PwmBody, PwmHover: breakpoints, command, start, wingbeat",
        40,
        (
            v6(mostly(4, 0.0f64..1.0)),
            prop::collection::vec(mostly(4, -1e-2f64..1e-2), 12),
            0usize..3,
        ),
        |(v, xv, k)| {
            let ins = pwm_blowfly();
            let body = PwmBody { insect: *ins, v };
            let b = body.breakpoints();
            if v.iter().all(|x| x.is_finite()) {
                check(validate_phases(&b).is_ok(), || format!("breakpoints {b:?}"))?;
            }
            let s = blowfly_scenario();
            let hover = PwmHover {
                insect: *ins,
                k: s.design.k * 0.1,
            };
            let x = SVector::<f64, 12>::from_vec(xv.clone());
            let start = match hover.start(&x) {
                Ok(s) => s,
                Err(e) => return rejected(&e),
            };
            let c = hover.command(&start);
            let _ = hover.unclipped_command(&start);
            if moderate(&xv) {
                check((c - v0()).amax() <= BOX + 1e-15, || {
                    "a PWM command outside its box".into()
                })?;
            }
            match hover.wingbeat(k, &start, &flapping_integrator()) {
                Ok(y) => accept_finite("state", y.iter().copied()),
                Err(e) => rejected(&e),
            }
        },
    );

    // --- scenarios ---------------------------------------------------------------------------------
    m.fuzz(
        "scenario: blowfly_at, insect_at, with_weights, faster_weights, HoverScenario::new",
        40,
        (
            mostly(4, decades(1.5, 3.0)),
            mostly(4, decades(-1.0, 1.0)),
            0u8..4,
        ),
        |(f, scale, which)| {
            let r = match which {
                0 => HoverScenario::blowfly_at(f),
                1 => blowfly_scenario().with_weights(faster_weights(scale)),
                3 => HoverScenario::insect_at(perturbed(3, scale.log10()), f),
                _ => HoverScenario::new(
                    perturbed(2, f.log10() - 150f64.log10()),
                    faster_weights(scale),
                ),
            };
            match r {
                Ok(s) => {
                    hurwitz_design(&s.design)?;
                    all_finite("scenario", [s.wingbeat_over_bandwidth()])?;
                    if which == 0 || which == 3 {
                        carries_weight(&s.morphology)?;
                    }
                    let _ = s.hover_loop();
                    Ok(Out::Accepted)
                }
                Err(e) => rejected(&e),
            }
        },
    );
    m.fuzz(
        "scenario: HoverScenario::with_bandwidth",
        30,
        mostly(4, decades(-1.0, 6.0)),
        |target| match blowfly_scenario().with_bandwidth(target) {
            Ok((s, scale)) => {
                hurwitz_design(&s.design)?;
                let (lo, hi) = flapping_flight::mfi::scenario::BANDWIDTH_SCALES;
                check((lo..=hi).contains(&scale), || {
                    format!("weight scale {scale} outside the search range")
                })?;
                check((s.design.bandwidth() / target - 1.0).abs() <= 1e-6, || {
                    format!("bandwidth {} for the target {target}", s.design.bandwidth())
                })?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        },
    );
    m.fuzz(
        "scenario: fixtures (blowfly, fruit fly, PWM hover, perturbed starts)",
        1,
        Just(()),
        |()| {
            let a = HoverScenario::blowfly().map_err(|e| Bad::Post(e.to_string()))?;
            let b = HoverScenario::fruit_fly().map_err(|e| Bad::Post(e.to_string()))?;
            let p = PwmHoverScenario::blowfly().map_err(|e| Bad::Post(e.to_string()))?;
            let _ = p.hover_loop();
            for m in [
                a.morphology,
                b.morphology,
                Morphology::fruit_fly().map_err(|e| Bad::Post(e.to_string()))?,
            ] {
                check(carries_weight(&m)?, || "a fixture misses its weight".into())?;
            }
            hurwitz_design(&a.design)?;
            hurwitz_design(&p.design)?;
            let (orbit, rho) = a.hover_orbit().map_err(|e| Bad::Post(e.to_string()))?;
            check(rho.value < 1.0 && rho.error.is_finite(), || {
                format!(
                    "the blowfly's hover orbit: max|μ| {} ± {}",
                    rho.value, rho.error
                )
            })?;
            all_finite("the hover orbit's mean", orbit.mean().iter().copied())?;
            check(perturbed_starts().len() == 3, || {
                "three perturbed starts".into()
            })?;
            let fit = fitted_map(blowfly()).map_err(|e| Bad::Post(e.to_string()))?;
            check(fit == *blowfly_fit(), || {
                "the fit is not deterministic".into()
            })?;
            Ok(Out::Accepted)
        },
    );
    let _ = Vector2::<f64>::zeros();
    let _ = WingParams::default();
    m.finish(CASES);
}

/// An LQR hover design's closed loop `A − BK` is Hurwitz (recomputed), and its figures finite.
fn hurwitz_design(d: &HoverDesign) -> Res {
    all_finite("K", d.k.iter().copied())?;
    let acl = d.a - d.b * d.k;
    let dm = nalgebra::DMatrix::from_column_slice(12, 12, acl.as_slice());
    let re = dm
        .complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max);
    check(re < 0.0, || {
        format!("hover closed loop not Hurwitz: max Re λ = {re:e}")
    })?;
    all_finite("design", [d.bandwidth(), d.slowest_rate()])?;
    check(d.slowest_rate() > 0.0, || "slowest rate ≤ 0".into())?;
    Ok(Out::Accepted)
}

// --- reproducers of the findings (docs/fuzz_findings.md), un-ignore with the fix -----------

#[test]
fn finding_24_fit_pairs_with_fewer_outputs_panics() {
    assert_reproducer_holds((), |()| {
        match fit_pairs(&[V6::zeros(); 8], &[V6::zeros(); 2]) {
            Ok(_) => Err(Bad::Post("fitted 8 inputs to 2 outputs".into())),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_25_validate_accepts_overflowing_derived_values() {
    assert_reproducer_holds((), |()| {
        let m = Morphology {
            wing_length: 5e-324,
            ..*blowfly()
        };
        match m.validate() {
            Ok(()) => accept_finite("max_chord", [m.max_chord()]),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_26_balanced_from_a_far_area_loses_digits() {
    assert_reproducer_holds((), |()| {
        let m = Morphology::from_toml_str(
            "wing_area = 7.334827414054674e5\nbalance_wing_area = true\n",
        )
        .map_err(|e| Bad::Post(e.to_string()))?;
        let lift = mean_wrench(&m, &V6::zeros())
            .map_err(|e| Bad::Post(e.to_string()))?
            .wrench[2];
        check(close(lift / m.f0(), 1.0, 1e-8), || {
            format!("lift {lift:e} N, weight {:e} N", m.f0())
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_27_mean_wrench_at_a_huge_start_phase() {
    assert_reproducer_holds((), |()| {
        match mean_wrench_with(blowfly(), &V6::zeros(), 48, 1e300) {
            Ok(w) => {
                check(close(w.wrench[2] / blowfly().f0(), 1.0, 1e-6), || {
                    format!("mean wrench {:?} at start 1e300", w.wrench)
                })?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_28_decoupling_nan_lateral_row() {
    assert_reproducer_holds((), |()| {
        let mut w = blowfly_fit().w;
        for j in 0..6 {
            w[(1, j)] = f64::NAN;
        }
        match decoupling(&w) {
            Ok((t, r, lat)) => accept_finite("T", t.iter().chain(lat.iter()).copied().chain([r])),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_29_settle_zero_beats_returns_a_nan_start() {
    assert_reproducer_holds((), |()| {
        let (m, fit) = (blowfly(), blowfly_fit());
        let trim = turn_trim(m, &fit.w0, &fit.w, 0.0, 0.0).map_err(|e| Bad::Post(e.to_string()))?;
        let (a, b) = turn_linearization(m, &fit.w0, &fit.w, &trim);
        let (k, _) = design_cruise(&a, &b, &HoverWeights::default())
            .map_err(|e| Bad::Post(e.to_string()))?;
        let lp = TurnLoop {
            morphology: *m,
            trim,
            k,
        };
        let z0 = SVector::<f64, 9>::repeat(f64::NAN);
        match lp.settle(&z0, 0, &flapping_integrator()) {
            Ok((z, p)) => accept_finite("settled", z.iter().copied().chain([p])),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
#[ignore = "finding 30 in docs/fuzz_findings.md"]
fn finding_30_far_heading_gives_a_wrong_monodromy() {
    assert_reproducer_holds((), |()| {
        let s = blowfly_scenario();
        let heading = 592170.5440202657;
        let lp = HoverLoop {
            heading,
            ..s.hover_loop()
        };
        let mut guess = SVector::<f64, 12>::zeros();
        guess[8] = heading;
        match find_periodic_orbit(&lp, &guess, &flapping_shooting()) {
            Ok(o) => {
                // Yaw is a symmetry: the same orbit as at heading 0, which is stable.
                check(o.spectral_radius() < 1.0, || {
                    format!("ρ = {}", o.spectral_radius())
                })?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_31_pwm_insect_with_a_tiny_omega() {
    assert_reproducer_holds((), |()| {
        let act = PwmActuator {
            omega0: 1e-300,
            q: 11.925458894245034,
            gain: 1.0,
        };
        match PwmInsect::new(*blowfly(), act) {
            Ok(i) => accept_finite("insect", [i.voltage, i.force_constant]),
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_34_balanced_with_a_tilted_stroke_plane() {
    assert_reproducer_holds((), |()| {
        let base = Morphology {
            stroke_plane_tilt: 7.343210336386243 / 3.0,
            ..*blowfly()
        };
        match base.balanced() {
            Ok(m) => {
                check(carries_weight(&m)?, || "".into())?;
                Ok(Out::Accepted)
            }
            Err(e) => rejected(&e),
        }
    });
}

#[test]
fn finding_36_fourier_tail_bound_after_no_harmonic() {
    assert_reproducer_holds((), |()| {
        let ins = pwm_blowfly();
        let p = PwmParams {
            duty: 0.39757227697595593,
            amplitude: 0.0,
            offset: 0.0,
        };
        let ss = ins.steady_state(&p).map_err(|e| Bad::Post(e.to_string()))?;
        let h = ins.fourier(&p, 0, 0.0, false)[0];
        let (eh, _) = ins.fourier_tail_bounds(&p, 0);
        check((h - ss.at(0.0)[0]).abs() <= eh, || {
            format!("|h₀ − φ| = {} > tail bound {eh}", (h - ss.at(0.0)[0]).abs())
        })?;
        Ok(Out::Accepted)
    });
}

#[test]
fn finding_4_sawtooth_and_pwm_node_counts_unbounded() {
    assert_reproducer_holds((), |()| {
        let saw = Sawtooth::balanced(blowfly()).map_err(|e| Bad::Post(e.to_string()))?;
        let p = SawParams {
            rho: 0.5,
            kappa: 0.0,
            gamma: 0.0,
        };
        if let Ok(q) = saw.mean_by_quadrature(&p, &p, 100_000) {
            all_finite("mean", q.iter().copied())?;
        }
        match pwm_blowfly().mean_wrench_with(&v0(), 100_000) {
            Ok(_) => Ok(Out::Accepted),
            Err(e) => rejected(&e),
        }
    });
}
