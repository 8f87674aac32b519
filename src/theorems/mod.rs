//! The checks: one function per theorem bullet or claim, returning
//! [`crate::evidence::Evidence`], registered by the record ids they produce
//! ([`registry`]; each group module's `CHECKS` table). [`select`] is what
//! `verify --only` uses.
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
//! | [`certified`] | computer-assisted proofs: the orbits of Examples 4.1, 4.2.1, 4.3.1 and Lemma 4.2.1(iv) |
//! | [`mfi_model`] | chapter 3 and §5.1: the flight model, (5.16)–(5.18), §1.2 |
//! | [`flight_control`] | §5.2: hover designed on (5.21), flown on the exact model |
//! | [`sawtooth`] | §5.4.1: the sawtooth wing's mean wrench (5.38)–(5.39) |
//! | [`pwm`] | §5.4.2: the PWM-driven wing, Table 5.1, (5.52)–(5.53) |
//! | [`registry`] | `Check { ids, run }`, groups |
//! | [`generic`] | the study any user's periodic system goes through |

pub mod brockett;
pub mod certified;
pub mod ex_4_1;
pub mod ex_4_4_2;
pub mod flight_control;
pub mod generic;
pub mod lemma_4_2_1;
pub mod mfi_model;
pub mod pwm;
pub mod registry;
pub mod sawtooth;
pub mod thm_4_3_1;
pub mod thm_4_4_1;
pub mod thm_4_4_2;

pub use registry::{Check, Group, Run, id_matches, run_checks, run_each};

/// Every chapter-4 group, in thesis order.
pub fn chapter4() -> Vec<Group> {
    vec![
        Group {
            name: "Example 4.1",
            checks: ex_4_1::CHECKS,
        },
        Group {
            name: "Theorem 4.2.1 / Lemma 4.2.1",
            checks: lemma_4_2_1::CHECKS,
        },
        Group {
            name: "Theorem 4.3.1 (Examples 4.3.1-4.3.3)",
            checks: thm_4_3_1::CHECKS,
        },
        Group {
            name: "Brockett's condition",
            checks: brockett::CHECKS,
        },
        Group {
            name: "Theorem 4.4.1",
            checks: thm_4_4_1::CHECKS,
        },
        Group {
            name: "Theorem 4.4.2 / Lemma 4.4.1 (Example 4.4.1)",
            checks: thm_4_4_2::CHECKS,
        },
        Group {
            name: "Example 4.4.2 / Table 4.1",
            checks: ex_4_4_2::CHECKS,
        },
        Group {
            name: "Certified enclosures (interval arithmetic)",
            checks: certified::CHECKS,
        },
    ]
}

/// The flight-model groups (chapter 3, §5.1–5.4).
pub fn chapter5() -> Vec<Group> {
    vec![
        Group {
            name: "MFI model (chapter 3, section 5.1)",
            checks: mfi_model::CHECKS,
        },
        Group {
            name: "Flight control (section 5.2)",
            checks: flight_control::CHECKS,
        },
        Group {
            name: "Sawtooth wing (section 5.4.1)",
            checks: sawtooth::CHECKS,
        },
        Group {
            name: "PWM-driven wing (section 5.4.2)",
            checks: pwm::CHECKS,
        },
    ]
}

/// Every group `verify` runs.
pub fn all() -> Vec<Group> {
    let mut g = chapter4();
    g.extend(chapter5());
    g
}

/// What `verify --only PATTERN` selected: the checks to run, and which of their
/// records to keep.
pub struct Selection {
    /// `(group, check)` pairs, in registry order.
    pub checks: Vec<(Group, Check)>,
    /// `None`: keep every record; `Some(p)`: only records whose id matches `p`.
    pub id_filter: Option<String>,
}

/// Selects by group name (a substring, e.g. `4.3`), or else by record id or id prefix
/// (`lemma-4.2.1/iii/ex-4.1`, `eq-5.24`). Nothing matching is an error that lists
/// the groups and the id prefixes that exist.
pub fn select(pattern: &str) -> Result<Selection, String> {
    let groups = all();
    let by_group: Vec<(Group, Check)> = groups
        .iter()
        .filter(|g| g.name.contains(pattern))
        .flat_map(|g| g.checks.iter().map(move |c| (*g, *c)))
        .collect();
    if !by_group.is_empty() {
        return Ok(Selection {
            checks: by_group,
            id_filter: None,
        });
    }
    let by_id: Vec<(Group, Check)> = groups
        .iter()
        .flat_map(|g| g.checks.iter().map(move |c| (*g, *c)))
        .filter(|(_, c)| c.ids.iter().any(|id| id_matches(id, pattern)))
        .collect();
    if !by_id.is_empty() {
        return Ok(Selection {
            checks: by_id,
            id_filter: Some(pattern.to_string()),
        });
    }
    let mut prefixes: Vec<&str> = groups
        .iter()
        .flat_map(|g| g.ids())
        .map(|id| id.split('/').next().unwrap_or(id))
        .collect();
    prefixes.dedup();
    let mut seen = std::collections::BTreeSet::new();
    prefixes.retain(|p| seen.insert(*p));
    let names: Vec<&str> = groups.iter().map(|g| g.name).collect();
    Err(format!(
        "no group or record id matches `{pattern}`\n  groups: {}\n  id prefixes: {}",
        names.join("; "),
        prefixes.join(", ")
    ))
}
