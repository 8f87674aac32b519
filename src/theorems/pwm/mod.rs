//! §5.4.2: the PWM-driven 1-DOF wing. The actuator's steady state (Table 5.1, (5.51))
//! three ways, the empirical map (5.52) with the scatter of Figure 5.9, and hover with
//! PWM inputs (5.53) on the exact model with actuator dynamics.

mod authority;
mod linearity;
mod pitch_offset;
mod steady_state;

use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::map::SEED;
use crate::mfi::pwm::{PwmInsect, fit_pwm_map, jacobian_at_v0, printed_map};
use crate::mfi::scenario::{MAP_SAMPLES, PwmHoverScenario};
use crate::numerics::integrate::IntegratorOptions;
use crate::numerics::linalg::eigenvalues;
use crate::numerics::newton::fixed_point;
pub use authority::{Reach, two_dof_reach};
use nalgebra::{SMatrix, SVector};
pub use steady_state::steady_state;

/// The mean wrench over the steady state: refining the rule.
pub fn mean_wrench_convergence() -> Result<Evidence, Error> {
    let ins = PwmInsect::blowfly()?;
    let v = SVector::<f64, 6>::from([0.6, 0.45, 0.1, -0.1, 0.05, 0.1]);
    let n =
        |k| -> Result<SVector<f64, 6>, Error> { Ok(ins.normalize(&ins.mean_wrench_with(&v, k)?)) };
    let (a, b, c) = (n(12)?, n(16)?, n(48)?);
    let d12 = (a - c).amax();
    let d16 = (b - c).amax();
    Ok(Evidence::new(
        "table-5.1/mean-wrench-convergence",
        "the PWM wing's mean wrench by Gauss–Legendre between the switches and reversals converges: 16 nodes per piece agree with 48 to round-off",
    )
    .figure_with_floor("12 vs 48 nodes, max |Δ| in f₀, τ₀", d12, 1e-12)
    .figure_with_floor("16 vs 48 nodes, max |Δ| in f₀, τ₀", d16, 1e-12)
    .at_most("16 vs 48 ≤ 1e-10", "the crate's quadrature standard for a mean over the wingbeat: a refinement changes it by < 1e-10 relative (a chosen level)", d16, 1e-10)
    .regression()
    .figure("balanced force constant A, N·s²", ins.force_constant)
    .figure("implied wing area (C = 3.5), mm²", ins.implied_wing_area() * 1e6)
    .figure("V₀ for a 120° stroke (K = 1 rad/V), V", ins.voltage)
    .reading("v = (0.6, 0.45, 0.1, −0.1, 0.05, 0.1); A balances f̄_z(v₀) = mg"))
}

/// (5.52): the fitted map against the print, with the exact Jacobian beside it.
pub fn map() -> Result<Evidence, Error> {
    let ins = PwmInsect::blowfly()?;
    let fit = fit_pwm_map(&ins, MAP_SAMPLES, SEED)?;
    let j = jacobian_at_v0(&ins)?;
    let (f0, t0) = (ins.morphology.f0(), ins.tau0());
    let unit = |i: usize| if i < 3 { f0 } else { t0 };
    let jn = SMatrix::<f64, 6, 6>::from_fn(|i, k| j[(i, k)] / unit(i));
    let wn = SMatrix::<f64, 6, 6>::from_fn(|i, k| fit.w[(i, k)] / unit(i));
    let pm = printed_map();
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let cols = ["d_l", "d_r", "ν_l", "ν_r", "δ_l", "δ_r"];
    let mut e = Evidence::new(
        "eq-5.52/pwm-map",
        "the mean-wrench map of the PWM wing (5.52): the printed sparsity pattern, f_z/ν = f₀, and f_x, τ_z authority an order of magnitude below the sawtooth map's (a ≈ 0.9); signs and sizes against the print",
    );
    // Pattern: every printed non-zero is ≥ 5 % of its row's largest Jacobian entry, every
    // printed zero ≤ 20 % (rows with a controllable entry; f_y has none in the print).
    let (mut pattern, mut sign_mismatch) = (true, Vec::new());
    let (mut largest_zero, mut smallest_nonzero) = (0.0f64, f64::INFINITY);
    for i in [0usize, 2, 3, 4, 5] {
        let row_max = (0..6).map(|k| jn[(i, k)].abs()).fold(0.0, f64::max);
        for k in 0..6 {
            let x = jn[(i, k)];
            if pm[(i, k)] != 0.0 {
                smallest_nonzero = smallest_nonzero.min(x.abs() / row_max);
                pattern &= x.abs() >= 0.05 * row_max;
                e = e.figure(format!("{}/{} exact", names[i], cols[k]), x);
                e = e.figure(format!("{}/{} fitted", names[i], cols[k]), wn[(i, k)]);
                e = e.figure(format!("{}/{} printed", names[i], cols[k]), pm[(i, k)]);
                if x.signum() != pm[(i, k)].signum() {
                    sign_mismatch.push(format!("{}/{}", names[i], cols[k]));
                }
            } else {
                largest_zero = largest_zero.max(x.abs() / row_max);
                pattern &= x.abs() <= 0.2 * row_max;
            }
        }
    }
    let fy_max = (0..6).map(|k| jn[(1, k)].abs()).fold(0.0, f64::max);
    // The other polarity (positive voltage driving the stroke the other way, K < 0): which
    // printed signs would it reproduce?
    let reversed = PwmInsect {
        actuator: crate::mfi::pwm::PwmActuator {
            gain: -ins.actuator.gain,
            ..ins.actuator
        },
        ..ins
    };
    let jr = jacobian_at_v0(&reversed)?;
    let reversed_mismatch = (0..6)
        .flat_map(|i| (0..6).map(move |k| (i, k)))
        .filter(|&(i, k)| pm[(i, k)] != 0.0 && jr[(i, k)].signum() != pm[(i, k)].signum())
        .count();
    for (i, n) in names.iter().enumerate() {
        e = e.figure(format!("R² {n}"), fit.r_squared[i]);
    }
    let fz_exact = (jn[(2, 2)] - 1.0).abs().max((jn[(2, 3)] - 1.0).abs());
    let authority = jn[(0, 0)].abs().max(jn[(5, 0)].abs());
    Ok(e
        .figure("largest |f_y| entry (f₀)", fy_max)
        .figure("printed signs not reproduced", sign_mismatch.len() as f64)
        .figure("printed signs not reproduced, reversed polarity", reversed_mismatch as f64)
        .figure("largest printed-zero entry / its row's largest", largest_zero)
        .figure("smallest printed non-zero entry / its row's largest", smallest_nonzero)
        .require(
            "the printed sparsity pattern: printed zeros ≤ 20 %, printed non-zeros ≥ 5 % of their row's largest entry",
            "(5.52): zeros are 'much smaller than the largest entries in the same row'; 20 % and 5 % are this reading of 'much', not the thesis's numbers (the figures show the margins)",
            pattern,
        )
        .regression()
        .at_most("f_z/ν = f₀ per wing to 1e-6", "f_z ∝ (1 + ν)² per wing: ∂/∂ν = 2·f₀/2 (derived)", fz_exact, 1e-6)
        .error(1e-10, "central differences h = 1e-4 of a quadratic: round-off ε/h ≈ 2e-12, factor 50")
        .at_most(
            "|f_x/d|, |τ_z/d| ≤ 0.2 (sawtooth: 0.81, 1.0)",
            "§5.4.2: 'almost an order of magnitude smaller' than map (5.43) (a ≈ 0.9); 0.2 ≈ a quarter of the sawtooth's entries",
            authority,
            0.2,
        )
        .regression()
        .require(
            "some printed entries differ in sign, under either polarity",
            "an erratum must be seen (E14): no reading of the unstated polarity reproduces the print",
            !sign_mismatch.is_empty() && reversed_mismatch > 0,
        )
        .demonstration()
        .erratum("E14")
        .reading(format!(
            "signs differing from the print: {}; fitted on 200 samples (seed 517) in ‖v − v₀‖∞ ≤ 0.2, exact Jacobian by central differences (h = 1e-4); units f₀ = mg, τ₀ = mg r̂₂R; `figure 5.9 --out f.csv` writes the scatter",
            sign_mismatch.join(", ")
        )))
}

/// Relative residual at which the wingbeat map's fixed point is accepted (see [`hover`]).
const FIXED_POINT_TOL: f64 = 1e-8;

/// The held PWM hover loop's orbit: 2 s from 2 mm / 5° of pitch, then the fixed point of
/// the wingbeat map and its multipliers (shared by [`hover`] and [`hover_unseparated`]).
struct HeldOrbit {
    z: SVector<f64, 16>,
    residual: f64,
    rho: f64,
    rho_err: f64,
    after: f64,
    vmax: f64,
}

/// `beats` wingbeats of settling (300 = 2 s) from 2 mm / 5° before Newton; with 0, Newton
/// starts at hover itself (a loop that may be unstable, and whose command would clip at
/// the perturbed start, making the map flat there).
fn held_orbit(
    lp: &crate::mfi::pwm::PwmHover,
    o: &IntegratorOptions,
    beats: usize,
) -> Result<HeldOrbit, Error> {
    let o = *o;
    let mut x = SVector::<f64, 12>::zeros();
    if beats > 0 {
        x[0] = 2e-3;
        x[7] = 5f64.to_radians();
    }
    let mut s = lp.start(&x)?;
    let mut vmax = 0.0f64;
    for k in 0..beats {
        vmax = vmax.max(lp.unclipped_command(&s).amax());
        s = lp.wingbeat(k, &s, &o)?;
    }
    let after = s.fixed_rows::<3>(0).norm();
    // The fixed point of the wingbeat map (the periodic orbit of the held loop), by
    // Newton with a central-difference Jacobian, and its multipliers.
    // Tolerance 1e-8 relative to 1 + ‖z‖∞ (‖z‖∞ ≈ 400 rad/s, the actuator rate): a wingbeat's
    // global error at rtol 1e-10 over its ~50 steps; Newton stalls near 1.4e-9 from some starts.
    let (z, _, residual) = fixed_point(
        |z: &SVector<f64, 16>| lp.wingbeat(0, z, &o),
        &s,
        FIXED_POINT_TOL,
    )?;
    // Multipliers from a map integrated at rtol 1e-12, step 1e-5·(1 + |z_j|): converged to
    // 1e-5 in |μ| over h ∈ [1e-6, 1e-4] (at rtol 1e-10 they scatter by 5e-3).
    let tight = IntegratorOptions {
        rtol: 1e-12,
        atol: 1e-14,
        ..o
    };
    let jac = crate::numerics::differences::central_jacobian_rel(
        |z: &SVector<f64, 16>| lp.wingbeat(0, z, &tight),
        &z,
        1e-5,
    )?;
    let rho_of = |j: &nalgebra::SMatrix<f64, 16, 16>| -> Result<f64, crate::NumericsError> {
        Ok(eigenvalues(j)?.iter().map(|l| l.norm()).fold(0.0, f64::max))
    };
    let rho = rho_of(&jac)?;
    let mut rho_err = 0.0f64;
    for h in [1e-6, 1e-4] {
        let j = crate::numerics::differences::central_jacobian_rel(
            |z: &SVector<f64, 16>| lp.wingbeat(0, z, &tight),
            &z,
            h,
        )?;
        rho_err = rho_err.max((rho_of(&j)? - rho).abs());
    }
    Ok(HeldOrbit {
        z,
        residual,
        rho,
        rho_err,
        after,
        vmax,
    })
}

/// Hover with PWM inputs on the exact model with actuator dynamics (5.53).
pub fn hover() -> Result<Evidence, Error> {
    let sc = PwmHoverScenario::blowfly()?;
    let (ins, design, lp) = (sc.insect, &sc.design, sc.hover_loop());
    let o = IntegratorOptions::default();
    let HeldOrbit {
        z,
        residual,
        rho,
        rho_err,
        after,
        vmax,
    } = held_orbit(&lp, &o, 300)?;
    // Pitch ripple over the orbit's wingbeat.
    let body = crate::mfi::pwm::PwmBody {
        insect: ins,
        v: lp.command(&z),
    };
    let times: Vec<f64> = (0..=64).map(|k| k as f64 / 64.0 * ins.period()).collect();
    let xs = crate::numerics::integrate::sample(
        &body,
        &crate::numerics::integrate::Schedule::of(&body)?,
        0.0,
        &z,
        &times,
        &o,
    )?;
    let pitch: Vec<f64> = xs.iter().map(|x| x[7]).collect();
    let ripple = pitch.iter().copied().fold(f64::MIN, f64::max)
        - pitch.iter().copied().fold(f64::MAX, f64::min);
    let bw = design.bandwidth();
    let act_rate = ins.actuator.omega0 / (2.0 * ins.actuator.q);
    Ok(Evidence::new(
        "eq-5.53/pwm-hover",
        "hover with PWM inputs: v = v₀ + K x from the fitted map (5.52), held over each wingbeat, stabilizes the exact model with actuator dynamics (5.45) when the control bandwidth is well below the actuator's (Lemma 4.4.1)",
    )
    .figure("closed-loop bandwidth, rad/s", bw)
    .figure("actuator decay rate ω₀/2Q, 1/s", act_rate)
    .figure("max |μ| of the wingbeat map, orbit", rho)
    .figure_with_floor("fixed-point residual (relative)", residual, 1e-8)
    .figure("|p| after 2 s from 2 mm / 5°, m", after)
    .figure("orbit |p|, m", z.fixed_rows::<3>(0).norm())
    .figure("orbit pitch ripple, deg", ripple.to_degrees())
    .figure("max ‖K x‖∞ before the ±0.2 clip", vmax)
    .diagnostic("error of max |μ| (steps 1e-5 vs 1e-4 and 1e-6)", rho_err)
    .below("|μ| < 1", "exponential stability of the orbit (Floquet)", rho, 1.0)
    .error(rho_err, "multipliers of the map at rtol 1e-12 by central differences: the spread over steps h = 1e-6, 1e-5, 1e-4 (relative)")
    .at_most("fixed point found to 1e-8", "Newton on the wingbeat map: one wingbeat's global error at rtol 1e-10 (~50 steps)", residual, FIXED_POINT_TOL)
    .demonstration()
    .at_most("bandwidth ≤ actuator rate / 3", "Lemma 4.4.1 and §5.4.2's rule: the slow system 'at least a few times' slower than the fast one (3 read as 'a few'): the design's precondition", bw, act_rate / 3.0)
    .demonstration()
    .reading("Bryson weights of the hover design with |v − v₀| ≤ 0.1; actuators start on the steady state of v₀; v computed at t = kT from the body state and held for the wingbeat"))
}

/// §5.4.2's "the closed loop … is stable if the dynamics of the slow system … is
/// considerably slower than the dynamics of the fast systems" (row R5-129) in the other
/// regime: the same PWM hover with its Bryson state weights divided by `scale`, the first
/// of 2, 4, 8, … whose bandwidth reaches half the actuator's decay rate ω₀/2Q.
pub fn hover_unseparated() -> Result<Evidence, Error> {
    use crate::mfi::control::{HoverWeights, design_hover};
    let sc = PwmHoverScenario::blowfly()?;
    let ins = sc.insect;
    let act_rate = ins.actuator.omega0 / (2.0 * ins.actuator.q);
    let mut chosen = None;
    for k in 1..=10 {
        let scale = 2f64.powi(k);
        let w = HoverWeights {
            position: sc.weights.position / scale,
            velocity: sc.weights.velocity / scale,
            angle: sc.weights.angle / scale,
            rate: sc.weights.rate / scale,
            input: sc.weights.input,
        };
        let d = design_hover(&ins.morphology, &sc.fit.w, &w)?;
        if d.bandwidth() >= 0.5 * act_rate {
            chosen = Some((scale, d));
            break;
        }
    }
    let (scale, design) = chosen.ok_or(crate::NumericsError::NotConverged {
        what: "a PWM hover design with bandwidth ≥ half the actuator rate (state weights ÷ 2…1024)",
        change: f64::NAN,
        evaluations: 10,
    })?;
    let lp = crate::mfi::pwm::PwmHover {
        insect: ins,
        k: design.k,
    };
    let o = IntegratorOptions::default();
    let orbit = held_orbit(&lp, &o, 0)?;
    let ratio = design.bandwidth() / act_rate;
    Ok(Evidence::new(
        "eq-5.53/pwm-hover-unseparated",
        "§5.4.2's condition matters: the same PWM hover with its bandwidth raised to the actuator's decay rate ω₀/2Q (state weights ÷ 8) is unstable on the exact model with actuator dynamics, where the separated design (eq-5.53/pwm-hover) is stable",
    )
    .reading("Bryson state weights of eq-5.53/pwm-hover divided by 2, 4, 8, …, the first whose bandwidth reaches ω₀/2Q/2; input weight and the ±0.2 clip unchanged; Newton on the held wingbeat map from hover (no settling: the loop may be unstable); the 2-DOF wing at the same bandwidth without actuators is stable (lemma-4.4.1/thorax-hover, 0.946), so the wingbeat alone (5.9× the bandwidth) does not explain it")
    .figure("state weights divided by", scale)
    .figure("closed-loop bandwidth, rad/s", design.bandwidth())
    .figure("bandwidth / actuator decay rate ω₀/2Q", ratio)
    .figure("max |μ| of the wingbeat map, orbit", orbit.rho)
    .figure_with_floor("fixed-point residual (relative)", orbit.residual, 1e-8)
    .figure("orbit |p|, m", orbit.z.fixed_rows::<3>(0).norm())
    .diagnostic("error of max |μ| (steps 1e-5 vs 1e-4 and 1e-6)", orbit.rho_err)
    .at_least("not separated: bandwidth ≥ actuator rate / 2", "the regime's precondition (as lemma-4.4.1/thorax-hover's)", ratio, 0.5)
    .demonstration()
    .at_most("fixed point found to 1e-8", "Newton on the wingbeat map: one wingbeat's global error at rtol 1e-10", orbit.residual, FIXED_POINT_TOL)
    .demonstration()
    .above("not separated: unstable (|μ| > 1)", "Lemma 4.4.1 needs the separation; §5.4.2 claims stability only when the slow system is 'considerably slower' (a sufficient condition: this shows it is not idle)", orbit.rho, 1.0)
    .error(orbit.rho_err, "multipliers of the map at rtol 1e-12 by central differences: the spread over steps h = 1e-6, 1e-5, 1e-4 (relative)"))
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(
        &[
            "table-5.1/steady-state",
            "table-5.1/series-order-h",
            "table-5.1/series-order-hdot",
        ],
        Run::Many(steady_state),
    ),
    Check::new(
        &["table-5.1/mean-wrench-convergence"],
        Run::One(mean_wrench_convergence),
    ),
    Check::new(&["eq-5.52/pwm-map"], Run::One(map)),
    Check::new(&["eq-5.52/five-dof"], Run::One(authority::five_dof)),
    Check::new(
        &["sec-5.5/pwm-authority"],
        Run::One(authority::pwm_authority),
    ),
    Check::new(&["fig-5.9/linearity"], Run::One(linearity::linearity)),
    Check::new(&["eq-5.53/pwm-hover"], Run::One(hover)),
    Check::new(
        &["eq-5.53/pwm-hover-unseparated"],
        Run::One(hover_unseparated),
    ),
    Check::new(
        &["sec-5.4.2/pitch-offset"],
        Run::One(pitch_offset::pitch_offset),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
