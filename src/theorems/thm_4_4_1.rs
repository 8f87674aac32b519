//! Theorem 4.4.1 (perturbed equilibrium of a two-timescale autonomous system).
//!
//! **Theorem 4.4.1.** For `x' = f(x, y)` (4.31), `εy' = A_y y + ε p(x, y)` (4.32)
//! with `f, p ∈ C¹`, `f(0, 0) = 0` and `A_y`, `A_x = ∂f/∂x(0, 0)` Hurwitz, there is
//! `ε*` such that for `0 < ε < ε*` the system has a unique equilibrium
//! `(x*, y*) = O(ε)`, locally exponentially stable; if `p(0, 0) = 0` it is `(0, 0)`.
//!
//! Checked on `x' = −x + y + x²`, `εy' = −y + ε(c + xy + y²)` (not in the thesis):
//! `c = 1` gives `y* ≈ ε`, `x* ≈ ε`; `c = 0` keeps the origin.

use super::generic::{require_order, with_sweep_figures};
use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::Perturbed441;
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::linalg::eigenvalues;
use crate::numerics::newton::equilibrium;
use nalgebra::Vector2;

/// All records of the group: they share one computation.
pub fn records() -> Result<Vec<Evidence>, Error> {
    // ε = 1/4 is beyond ε*: y = x − x² ≤ 1/4 cannot meet y = ε(1 + xy + y²) ≥ 1/4,
    // so there is no equilibrium at all. The sweep starts at ε = 1/8.
    let sweep = Sweep::dyadic(3, 10)?;
    let eps: Vec<f64> = sweep.values().to_vec();
    let (mut sizes, mut worst_re) = (Vec::new(), f64::NEG_INFINITY);
    let (mut zero_size, mut zero_re) = (0.0f64, f64::NEG_INFINITY);
    for &e in &eps {
        let f = Perturbed441 { eps: e, c: 1.0 };
        let x = equilibrium(&f, &Vector2::zeros(), 1e-14)?;
        sizes.push(x.norm());
        worst_re = worst_re.max(
            eigenvalues(&f.jacobian(0.0, &x))?
                .iter()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max),
        );
        let g = Perturbed441 { eps: e, c: 0.0 };
        let x0 = equilibrium(&g, &Vector2::new(0.05, 0.05), 1e-14)?;
        zero_size = zero_size.max(x0.norm());
        zero_re = zero_re.max(
            eigenvalues(&g.jacobian(0.0, &x0))?
                .iter()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max),
        );
    }
    let fit = fit_power_law(&eps, &sizes)?;
    let e = with_sweep_figures(
        Evidence::new(
            "thm-4.4.1/perturbed-equilibrium",
            "with p(0,0) ≠ 0 the equilibrium moves by O(ε) and stays exponentially stable",
        )
        .reading("x' = −x + y + x², εy' = −y + ε(1 + xy + y²); constructed for this theorem"),
        "ε",
        "‖(x*, y*)‖",
        &eps,
        &sizes,
        &fit,
    )?
    .figure("max Re λ of the Jacobian at (x*, y*)", worst_re)
    .below(
        "Re λ < 0 at every ε",
        "Theorem 4.4.1: locally exponentially stable",
        worst_re,
        0.0,
    )
    .error(1e-6, "eigenvalues of the central-difference Jacobian: ≈ 4e-11 relative × ‖J‖ ≤ 1/ε = 1024, with a factor 25");
    let e = require_order(e, &fit, 1.0, sweep.span(), "Theorem 4.4.1: (x*, y*) = O(ε)");
    let z = Evidence::new(
        "thm-4.4.1/preserved-equilibrium",
        "with p(0,0) = 0 the equilibrium is (0, 0) for every ε, exponentially stable",
    )
    .reading("x' = −x + y + x², εy' = −y + ε(xy + y²); Newton started at (0.05, 0.05)")
    .figure_with_floor("max ‖(x*, y*)‖", zero_size, 1e-12)
    .figure("max Re λ of the Jacobian", zero_re)
    .at_most(
        "‖(x*, y*)‖ ≤ 1e-12",
        "Newton tolerance 1e-14 on a unit-scale Jacobian",
        zero_size,
        1e-12,
    )
    .demonstration()
    .below("Re λ < 0", "Theorem 4.4.1", zero_re, 0.0)
    .error(1e-6, "eigenvalues of the central-difference Jacobian: ≈ 4e-11 relative × ‖J‖ ≤ 1024, with a factor 25");
    Ok(vec![e, z])
}

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[Check::new(
    &[
        "thm-4.4.1/perturbed-equilibrium",
        "thm-4.4.1/preserved-equilibrium",
    ],
    Run::Many(records),
)];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
