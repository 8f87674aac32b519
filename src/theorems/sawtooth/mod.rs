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

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(&["eq-5.34/drag-sign"], Run::One(drag_sign)),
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
