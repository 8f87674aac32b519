//! Layer 3: one function per theorem bullet, returning [`Evidence`].
//!
//! | module | thesis |
//! |---|---|
//! | [`ex_4_1`] | Example 4.1 closed forms and bounds |
//! | [`lemma_4_2_1`] | Theorem 4.2.1 / Lemma 4.2.1, Examples 4.1 and 4.2.1 |
//! | [`thm_4_3_1`] | Theorem 4.3.1, Examples 4.3.1, 4.3.2, 4.3.3 |
//! | [`brockett`] | Brockett's necessary condition, Example 4.3.3 and the nonholonomic integrator |
//! | [`thm_4_4_1`] | Theorem 4.4.1 |
//! | [`thm_4_4_2`] | Theorem 4.4.2, Lemma 4.4.1, Example 4.4.1 |
//! | [`ex_4_4_2`] | Example 4.4.2 and Table 4.1 |
//! | [`mfi_model`] | chapter 3 and §5.1: the flight model, (5.16)–(5.18), §1.2 |
//! | [`flight_control`] | §5.2: hover designed on (5.21), flown on the exact model |
//! | [`sawtooth`] | §5.4.1: the sawtooth wing's mean wrench (5.38)–(5.39) |
//! | [`generic`] | the study any user's periodic system goes through |

pub mod brockett;
pub mod ex_4_1;
pub mod ex_4_4_2;
pub mod flight_control;
pub mod generic;
pub mod lemma_4_2_1;
pub mod mfi_model;
pub mod pwm;
pub mod sawtooth;
pub mod thm_4_3_1;
pub mod thm_4_4_1;
pub mod thm_4_4_2;

use crate::error::Error;
use crate::evidence::Evidence;

/// A named group of checks, as `verify` runs them and `proofs/` asserts them.
pub struct Group {
    pub name: &'static str,
    pub run: fn() -> Result<Vec<Evidence>, Error>,
}

/// Every chapter-4 group, in thesis order.
pub fn chapter4() -> Vec<Group> {
    vec![
        Group {
            name: "Example 4.1",
            run: ex_4_1::checks,
        },
        Group {
            name: "Theorem 4.2.1 / Lemma 4.2.1",
            run: lemma_4_2_1::checks,
        },
        Group {
            name: "Theorem 4.3.1 (Examples 4.3.1-4.3.3)",
            run: thm_4_3_1::checks,
        },
        Group {
            name: "Brockett's condition",
            run: brockett::checks,
        },
        Group {
            name: "Theorem 4.4.1",
            run: thm_4_4_1::checks,
        },
        Group {
            name: "Theorem 4.4.2 / Lemma 4.4.1 (Example 4.4.1)",
            run: thm_4_4_2::checks,
        },
        Group {
            name: "Example 4.4.2 / Table 4.1",
            run: ex_4_4_2::checks,
        },
    ]
}

/// The flight-model groups (chapter 3, §5.1).
pub fn chapter5() -> Vec<Group> {
    vec![
        Group {
            name: "MFI model (chapter 3, section 5.1)",
            run: mfi_model::checks,
        },
        Group {
            name: "Flight control (section 5.2)",
            run: flight_control::checks,
        },
        Group {
            name: "Sawtooth wing (section 5.4.1)",
            run: sawtooth::checks,
        },
        Group {
            name: "PWM-driven wing (section 5.4.2)",
            run: pwm::checks,
        },
    ]
}

/// Every group `verify` runs.
pub fn all() -> Vec<Group> {
    let mut g = chapter4();
    g.extend(chapter5());
    g
}
