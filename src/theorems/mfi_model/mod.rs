//! Chapter 3 and §5.1: the flying-insect model and the thesis's claims about it.
//!
//! Ids name the equation, section or figure each check settles: `eq-3.11/…`
//! (lift and drag), `eq-3.17/…` (stroke-plane torque), `eq-5.2/…` (Euler
//! kinematics), `eq-5.7/…` (the mean wrench), `eq-5.16/…` and `eq-5.17/…` (the
//! fitted map), `eq-5.18/…` (five controllable degrees of freedom), `sec-1.2/…`
//! (accelerations), `open-loop/…` (hover is not an equilibrium of the exact model).
//!
//! | file | ids |
//! |---|---|
//! | [`aerodynamics`] | `eq-3.11/lift-drag`, `eq-3.17/torque`, `sec-3.3.1/force-orientation`, `sec-3.3.1/coefficients` |
//! | [`rigid_body`] | `eq-5.2/…`, `eq-3.18/newton-euler`, `eq-3.17/body-transform` |
//! | [`mean_wrench`] | `eq-5.7/convergence`, `sec-1.2/accelerations`, `sec-5.1/magnitudes` |
//! | [`wrench_map`] | `eq-5.16/fit`, `eq-5.17/…`, `eq-5.18/five-dof`, `sec-5.1/lateral-force`, `sec-5.4.2/comparable-reach` |
//! | [`other_models`] | `sec-5.5/other-aerodynamic-models` |
//! | [`open_loop`] | `open-loop/hover`, `sec-5/no-hover-input`, `eq-5.4/integrator-plateau` |
//! | [`parameter_roles`] | `sec-5.1/parameter-roles`, `sec-5.1/base-kinematics` |
//! | [`conventions`] | `sec-5.4/stroke-convention-maps` |
//! | [`second_pass`] | `eq-3.6/r2-definition`, `sec-5.1/stroke-convention`, `eq-3.17/moment-arm` |
//! | [`thorax_3_21`] | `eq-3.21/thorax`, `sec-3.3.3/harmonics` |

pub mod aerodynamics;
pub mod conventions;
pub mod mean_wrench;
pub mod open_loop;
pub mod other_models;
pub mod parameter_roles;
pub mod rigid_body;
pub mod second_pass;
pub mod thorax_3_21;
pub mod wrench_map;

use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(&["eq-3.11/lift-drag"], Run::One(aerodynamics::lift_drag)),
    Check::new(&["eq-3.17/torque"], Run::One(aerodynamics::torque)),
    Check::new(
        &["sec-3.3.1/force-orientation"],
        Run::One(aerodynamics::force_orientation),
    ),
    Check::new(
        &["sec-3.3.1/coefficients"],
        Run::One(aerodynamics::coefficients),
    ),
    Check::new(&["eq-3.17/moment-arm"], Run::One(second_pass::moment_arm)),
    Check::new(
        &["eq-5.2/rotation", "eq-5.2/W"],
        Run::Many(rigid_body::euler_kinematics),
    ),
    Check::new(
        &["eq-3.18/newton-euler"],
        Run::One(rigid_body::newton_euler),
    ),
    Check::new(
        &["eq-3.17/body-transform"],
        Run::One(rigid_body::body_transform),
    ),
    Check::new(
        &["eq-5.7/convergence"],
        Run::One(mean_wrench::mean_wrench_convergence),
    ),
    Check::new(
        &["eq-5.16/fit", "eq-5.17/W", "eq-5.18/five-dof"],
        Run::Many(wrench_map::wrench_map),
    ),
    Check::new(
        &["sec-5.1/lateral-force"],
        Run::One(wrench_map::lateral_force),
    ),
    Check::new(
        &["sec-5.4.2/comparable-reach"],
        Run::One(wrench_map::comparable_reach),
    ),
    Check::new(&["eq-5.17/sensitivity"], Run::One(wrench_map::sensitivity)),
    Check::new(
        &["sec-5.5/other-aerodynamic-models"],
        Run::One(other_models::other_models),
    ),
    Check::new(
        &["eq-5.17/sensitivity-cmax"],
        Run::One(wrench_map::sensitivity_cmax),
    ),
    Check::new(
        &["sec-1.2/accelerations"],
        Run::One(mean_wrench::accelerations),
    ),
    Check::new(&["sec-5.1/magnitudes"], Run::One(mean_wrench::magnitudes)),
    Check::new(&["open-loop/hover"], Run::One(open_loop::open_loop)),
    Check::new(
        &["sec-5/no-hover-input"],
        Run::One(open_loop::no_hover_input),
    ),
    Check::new(
        &["eq-5.4/integrator-plateau"],
        Run::One(open_loop::integrator_plateau),
    ),
    Check::new(
        &["sec-5.1/parameter-roles"],
        Run::One(parameter_roles::parameter_roles),
    ),
    Check::new(
        &["sec-5.1/base-kinematics"],
        Run::One(parameter_roles::base_kinematics),
    ),
    Check::new(
        &["eq-3.6/r2-definition"],
        Run::One(second_pass::r2_definition),
    ),
    Check::new(
        &["sec-5.1/stroke-convention"],
        Run::One(second_pass::stroke_convention),
    ),
    Check::new(
        &["sec-5.4/stroke-convention-maps"],
        Run::One(conventions::stroke_convention_maps),
    ),
    Check::new(&["eq-3.21/thorax"], Run::One(thorax_3_21::thorax_model)),
    Check::new(
        &["sec-3.3.3/harmonics"],
        Run::One(thorax_3_21::harmonics_against_q),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
