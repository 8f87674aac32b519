//! The Micromechanical Flying Insect model (chapter 3, §5.1).
//!
//! | module | thesis |
//! |---|---|
//! | [`morphology`] | body and wing parameters, validated |
//! | [`insects`] | the blowfly, the fruit fly, TOML files: wing area balanced to carry the weight |
//! | [`kinematics`] | the wing parametrization (5.8)–(5.14) |
//! | [`aero`] | quasi-steady aerodynamics (3.1)–(3.12) |
//! | [`coefficients`] | the force coefficients: (3.2), or a published alternative (§5.5 ¶2) |
//! | [`wrench`] | body-frame wrench (3.15)–(3.17), mean wrench (5.7) |
//! | [`body`] | rigid-body dynamics (3.13), (3.18), (5.1)–(5.2) |
//! | [`control`] | hover, cruise (5.19)–(5.26) |
//! | [`trim`] | the cruise trim (5.24), minimum-norm trim parameters |
//! | [`turn`] | the banked turn (§5.2) |
//! | [`actuator`] | thorax actuators (3.21), (5.27)–(5.31) |
//! | [`sawtooth`] | the 1-DOF sawtooth wing (5.32)–(5.42) |
//! | [`pwm`] | the PWM-driven 1-DOF wing (5.45)–(5.53) |
//! | [`map`] | the affine mean-wrench map (5.16), its fit and the 5-DOF claim (5.18) |
//! | [`scenario`] | the shared set-ups: insect, fitted map, hover design, perturbed starts |

pub mod actuator;
pub mod aero;
pub mod body;
pub mod coefficients;
pub mod control;
pub mod insects;
pub mod kinematics;
pub mod map;
pub mod morphology;
pub mod pwm;
pub mod sawtooth;
pub mod scenario;
pub mod trim;
pub mod turn;
pub mod wrench;

pub use morphology::Morphology;
