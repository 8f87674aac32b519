//! §5.4.1: the sawtooth wing's mean wrench (5.38)–(5.39), by quadrature of
//! (5.36)–(5.37), against the closed form derived in `mfi::sawtooth` and the print.

mod drag_sign;
mod hover;
mod linearization;

use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::morphology::Morphology;
use crate::mfi::sawtooth::{SawParams, Sawtooth};
pub use drag_sign::drag_sign;
pub use linearization::linearization;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `v = (ρ_l, ρ_r, κ_l, κ_r, γ_l, γ_r)` (the order of (5.41)) to the two wings.
pub(crate) fn wings(v: &nalgebra::SVector<f64, 6>) -> (SawParams, SawParams) {
    SawParams::split(v)
}

/// (5.38)–(5.39): the mean wrench by quadrature, the derived closed form and the print.
pub fn mean_wrench() -> Result<Vec<Evidence>, Error> {
    let m = Morphology::blowfly()?;
    let s = Sawtooth::balanced(&m)?;
    let f0 = m.f0();
    let t0 = f0 * s.arm;
    let nominal = SawParams {
        rho: 0.5,
        kappa: 0.0,
        gamma: 0.0,
    };
    let w0 = s.mean_by_quadrature(&nominal, &nominal, 16)?;
    let mut rng = ChaCha8Rng::seed_from_u64(5_38);
    let mut draw = || SawParams {
        rho: rng.random_range(0.3..0.7),
        kappa: rng.random_range(-0.3..0.3),
        gamma: rng.random_range(-0.3..0.3),
    };
    let (mut dev_closed, mut dev_refine) = (0.0f64, 0.0f64);
    let mut dev_printed = [0.0f64; 6];
    for _ in 0..20 {
        let (l, r) = (draw(), draw());
        let q = s.mean_by_quadrature(&l, &r, 16)?;
        let q2 = s.mean_by_quadrature(&l, &r, 32)?;
        let c = s.mean_closed_form(&l, &r);
        let p = s.mean_printed(&l, &r);
        for i in 0..6 {
            let unit = if i < 3 { f0 } else { t0 };
            dev_closed = dev_closed.max((c[i] - q[i]).abs() / unit);
            dev_refine = dev_refine.max((q2[i] - q[i]).abs() / unit);
            dev_printed[i] = dev_printed[i].max((p[i] - q[i]).abs() / unit);
        }
    }
    let names = ["f_x", "f_y", "f_z", "τ_x", "τ_y", "τ_z"];
    let mut e = Evidence::new(
        "eq-5.38/mean-wrench",
        "the mean wrench of the sawtooth wing (quadrature of (5.36)–(5.37)) equals the derived closed form; the printed (5.38)–(5.39) reproduce f_z and f_x's structure but not the sinc argument, the torque scale or the signs",
    )
    .figure("A₀ balancing the weight, rad", s.a0)
    .figure_with_floor("|f̄_z(v₀)/mg − 1|", (w0[2] / f0 - 1.0).abs(), 1e-12)
    .figure_with_floor("max |derived − quadrature| (units mg, mg·r̂₂R), 20 random v", dev_closed, 1e-12)
    .figure_with_floor("max change 16 → 32 nodes per piece", dev_refine, 1e-12);
    for i in 0..6 {
        e = e.figure(
            format!("max |printed − quadrature| {} (units mg, mg·r̂₂R)", names[i]),
            dev_printed[i],
        );
    }
    let printed_wrong = dev_printed.iter().filter(|d| **d > 1e-3).count();
    let out = vec![
        e.within(
            "f̄(v₀) = mg ẑ to 1e-12",
            "A₀ chosen by f₀ = 32AA₀²/T² (5.41)",
            w0[2] / f0,
            1.0,
            1e-12,
        )
        .demonstration()
        .at_most(
            "derived closed form = quadrature to 1e-12",
            "Gauss–Legendre on smooth pieces, converged (16 → 32 nodes)",
            dev_closed,
            1e-12,
        )
        .error(
            dev_refine + 1e-13,
            "the quadrature's own error: 16 vs 32 nodes, plus round-off of 64-node sums",
        )
        .at_most(
            "f̄_z as printed agrees with the quadrature to 1e-12",
            "(5.38)'s f_z",
            dev_printed[2],
            1e-12,
        )
        .error(
            dev_refine + 1e-13,
            "the quadrature's own error: 16 vs 32 nodes, plus round-off of 64-node sums",
        )
        .above(
            "at least one printed component misses by > 1e-3",
            "an erratum must be seen",
            printed_wrong as f64,
            0.0,
        )
        .demonstration()
        .erratum("E12"),
    ];
    Ok(out)
}

/// (5.36) as printed: the right wing's `f_x`, `f_y` terms with the left wing's angle `φ_l`.
fn force_5_36_printed(a: f64, (pl, dl): (f64, f64), (_pr, dr): (f64, f64)) -> [f64; 3] {
    let (ql, qr) = (dl.abs() * dl, dr.abs() * dr);
    let (sl, cl) = libm::sincos(pl);
    [
        a * (-ql * cl - qr * cl),
        a * (ql * sl - qr * sl),
        a * (dl * dl + dr * dr),
    ]
}

/// (5.36) as printed against each wing's own angle (E12): they agree when the wings
/// move alike (`φ_l = φ_r`) and part once they do not, and in print the force of the
/// right wing moves with the left wing's offset alone, which no quasi-steady wing does.
pub fn printed_right_wing() -> Result<Evidence, Error> {
    let m = Morphology::blowfly()?;
    let s = Sawtooth::balanced(&m)?;
    let f0 = m.f0();
    let n = 400;
    let times: Vec<f64> = (0..n)
        .map(|k| (k as f64 + 0.5) / n as f64 * s.period)
        .collect();
    let force = |l: &SawParams, r: &SawParams, t: f64| {
        let w = s.wrench(l, r, t);
        [w[0], w[1], w[2]]
    };
    let printed = |l: &SawParams, r: &SawParams, t: f64| {
        force_5_36_printed(s.force_constant, s.stroke(l, t), s.stroke(r, t))
    };
    let gap = |l: &SawParams, r: &SawParams| {
        let mut mean = [0.0f64; 3];
        let mut peak = 0.0f64;
        for &t in &times {
            let (a, b) = (force(l, r, t), printed(l, r, t));
            for i in 0..3 {
                mean[i] += (b[i] - a[i]) / n as f64;
                peak = peak.max((b[i] - a[i]).abs() / f0);
            }
        }
        (mean.map(|x| x.abs() / f0), peak)
    };
    let alike = SawParams {
        rho: 0.4,
        kappa: 0.2,
        gamma: 0.15,
    };
    let (_, same_peak) = gap(&alike, &alike);
    // Offsets of opposite sign: a yaw/roll command (γ_l = −γ_r), the asymmetric case.
    let (l, r) = (
        SawParams {
            gamma: 0.2,
            ..alike
        },
        SawParams {
            gamma: -0.2,
            ..alike
        },
    );
    let (mean_gap, peak_gap) = gap(&l, &r);
    // The right wing held, the left wing's offset changed: the printed right-wing terms move.
    let right = SawParams {
        rho: 0.5,
        kappa: 0.0,
        gamma: 0.0,
    };
    let right_terms = |left: &SawParams, t: f64| {
        let (pl, _) = s.stroke(left, t);
        let (_, dr) = s.stroke(&right, t);
        let qr = dr.abs() * dr;
        let (sl, cl) = libm::sincos(pl);
        [-s.force_constant * qr * cl, -s.force_constant * qr * sl]
    };
    let mut moved = 0.0f64;
    for &t in &times {
        let (a, b) = (
            right_terms(
                &SawParams {
                    gamma: -0.3,
                    ..right
                },
                t,
            ),
            right_terms(
                &SawParams {
                    gamma: 0.3,
                    ..right
                },
                t,
            ),
        );
        moved = moved.max((a[0] - b[0]).abs().max((a[1] - b[1]).abs()) / f0);
    }
    Ok(Evidence::new(
        "eq-5.36/printed-right-wing",
        "(5.36) as printed, with cos φ_l and sin φ_l in the right wing's terms, equals the force of each wing at its own angle only when the wings move alike; otherwise it misses, and its right-wing force follows the left wing's offset",
    )
    .figure_with_floor("max |printed − own angles|/mg, wings alike (ρ 0.4, κ 0.2, γ 0.15), 400 instants", same_peak, 1e-15)
    .figure("max |printed − own angles|/mg, γ_l = 0.2, γ_r = −0.2", peak_gap)
    .figure("|mean f_x printed − own angles|/mg, γ_l = 0.2, γ_r = −0.2", mean_gap[0])
    .figure("|mean f_y printed − own angles|/mg, γ_l = 0.2, γ_r = −0.2", mean_gap[1])
    .figure_with_floor("|mean f_z printed − own angles|/mg, γ_l = 0.2, γ_r = −0.2", mean_gap[2], 1e-15)
    .figure("max change of the printed right-wing f_x, f_y terms/mg when only γ_l goes −0.3 → 0.3", moved)
    .at_most("printed = own angles when φ_l = φ_r, to 1e-12 mg", "round-off: the two forms are one expression then", same_peak, 1e-12)
    .demonstration()
    .above("printed misses own angles by > 1e-3 mg once φ_l ≠ φ_r", "a misprint must be seen (E12)", peak_gap, 1e-3)
    .demonstration()
    .above("the printed right-wing terms move by > 1e-3 mg with the left wing's offset alone", "a quasi-steady wing's force depends on its own state only (3.6)–(3.9)", moved, 1e-3)
    .demonstration()
    .erratum("E12"))
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(&["eq-5.34/drag-sign"], Run::One(drag_sign)),
    Check::new(
        &["eq-5.36/printed-right-wing"],
        Run::One(printed_right_wing),
    ),
    Check::new(&["eq-5.38/mean-wrench"], Run::Many(mean_wrench)),
    Check::new(
        &[
            "eq-5.41/linearization",
            "eq-5.42/pseudoinverse",
            "eq-5.43/virtual-inputs",
        ],
        Run::Many(linearization),
    ),
    Check::new(&["sec-5.4.1/sawtooth-hover"], Run::One(hover::hover)),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
