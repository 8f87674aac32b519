//! §5.2: hover control designed on the averaged model, flown on the exact one.
//!
//! (5.21) is built from the fitted map (5.16); `K_h` by LQR (Bryson weights,
//! [`crate::mfi::control::HoverWeights`]); the exact insect flies `u = g₀(t) + G(t)v`,
//! `v = −K_h x` (5.23). Theorem 4.3.1 predicts convergence to a periodic orbit near
//! hover; §5.2 says its pitch ripple is below 1° (Figure 5.5). The set-up is
//! [`crate::mfi::scenario::HoverScenario`]; each file holds one family of claims.
//!
//! | file | ids |
//! |---|---|
//! | [`hover`] | `eq-5.20/blocks`, `eq-5.21/controllability`, `eq-5.21/a-matrix`, `eq-5.23/…`, `fig-5.5/…` |
//! | [`linear_stability`] | `eq-5.21/unstable-but-controllable`, `eq-5.24/unstable-but-controllable` |
//! | [`steering`] | `sec-5.2/yaw-on-the-spot`, `sec-5.2/banked-turn`, `sec-5.2/banked-turn-body-velocity`, `sec-5.2/banked-turn-map-at-trim`, `eq-5.26/cruise-residual-order`, `eq-5.26/cruise-averaging-bound` |
//! | [`breaking_ratio`] | `sec-4.5/breaking-ratio` |
//! | [`separation`] | `sec-4.5/separation-ratio/mfi` |
//! | [`forcing_ratio`] | `sec-4.5/forcing-ratio/mfi` |
//! | [`thorax`] | `lemma-4.4.1/thorax-…` |
//! | [`cruise`] | `eq-5.24/cruise-trim`, `eq-5.24/linearization`, `eq-5.26/cruise`, `eq-5.26/cruise-body-velocity`, `eq-5.26/cruise-map-at-trim` |
//! | [`feedforward`] | `eq-5.30/steady-state-reason` |
//! | [`averaging`] | (the first-order averaging prediction the cruise and turn records use) |

pub mod averaging;
pub mod breaking_ratio;
pub mod cruise;
pub mod feedforward;
pub mod forcing_ratio;
pub mod hover;
pub mod linear_stability;
pub mod separation;
pub mod steering;
pub mod thorax;

use super::registry::{Check, Run};
use crate::error::Error;
use crate::evidence::Evidence;

/// The group's checks, in the order `verify` prints them.
pub const CHECKS: &[Check] = &[
    Check::new(
        &["eq-5.21/controllability"],
        Run::One(hover::controllability),
    ),
    Check::new(&["eq-5.21/a-matrix"], Run::One(hover::a_matrix)),
    Check::new(&["eq-5.20/blocks"], Run::One(hover::blocks_5_20)),
    Check::new(
        &[
            "eq-5.21/unstable-but-controllable",
            "eq-5.24/unstable-but-controllable",
        ],
        Run::Many(linear_stability::unstable_but_controllable),
    ),
    Check::new(
        &["eq-5.23/hover-design", "fig-5.5/hover-orbit"],
        Run::Many(hover::design_and_orbit),
    ),
    Check::new(
        &["fig-5.5/hover-order-in-T"],
        Run::One(hover::hover_order_in_period),
    ),
    Check::new(
        &["fig-5.5/hover-order-in-T/fruit-fly"],
        Run::One(hover::hover_order_in_period_fruit_fly),
    ),
    Check::new(
        &["sec-5.2/yaw-on-the-spot"],
        Run::One(steering::yaw_on_the_spot),
    ),
    Check::new(
        &["sec-4.5/breaking-ratio"],
        Run::One(breaking_ratio::breaking_point),
    ),
    Check::new(
        &["lemma-4.4.1/thorax-hover"],
        Run::One(thorax::thorax_hover),
    ),
    Check::new(
        &["sec-4.5/separation-ratio/mfi"],
        Run::One(separation::separation_ratio_mfi),
    ),
    Check::new(
        &["sec-4.5/forcing-ratio/mfi"],
        Run::One(forcing_ratio::forcing_ratio_mfi),
    ),
    Check::new(
        &["lemma-4.4.1/thorax-held-v"],
        Run::One(thorax::thorax_held_v),
    ),
    Check::new(
        &["lemma-4.4.1/thorax-offset-first-order"],
        Run::One(thorax::thorax_offset_first_order),
    ),
    Check::new(
        &["lemma-4.4.1/thorax-z-offset"],
        Run::One(thorax::thorax_z_offset),
    ),
    Check::new(&["eq-5.24/cruise-trim"], Run::One(cruise::trim)),
    Check::new(&["eq-5.24/linearization"], Run::One(cruise::linearization)),
    Check::new(&["eq-5.26/cruise"], Run::One(cruise::cruise_loop)),
    Check::new(&["sec-5.2/banked-turn"], Run::One(steering::banked_turn)),
    Check::new(
        &["sec-5.2/banked-turn-body-velocity"],
        Run::One(steering::banked_turn_body_velocity),
    ),
    Check::new(
        &["sec-5.2/banked-turn-map-at-trim"],
        Run::One(steering::banked_turn_map_at_trim),
    ),
    Check::new(
        &["eq-5.30/steady-state-reason"],
        Run::One(feedforward::steady_state_reason),
    ),
    Check::new(
        &["eq-5.26/cruise-body-velocity"],
        Run::One(cruise::cruise_body_velocity),
    ),
    Check::new(
        &["eq-5.26/cruise-map-at-trim"],
        Run::One(cruise::cruise_map_at_trim),
    ),
    Check::new(
        &["eq-5.26/cruise-residual-order"],
        Run::One(steering::cruise_residual_order),
    ),
    Check::new(
        &["eq-5.26/cruise-averaging-bound"],
        Run::One(steering::cruise_averaging_bound),
    ),
];

/// Every record of the group.
pub fn checks() -> Result<Vec<Evidence>, Error> {
    super::registry::run_checks(CHECKS)
}
