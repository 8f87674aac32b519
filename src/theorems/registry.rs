//! The check registry: every check declares the record ids it produces, so a golden's
//! id leads to one line of code and `verify --only <id>` runs one check.
//! `tests/registry.rs` asserts that each check produces exactly what it declares.

use crate::error::Error;
use crate::evidence::Evidence;

/// How a check runs: one record, or several that share one computation.
#[derive(Clone, Copy)]
pub enum Run {
    One(fn() -> Result<Evidence, Error>),
    Many(fn() -> Result<Vec<Evidence>, Error>),
}

/// One registered check: the record ids it produces, in order, and how to run it.
/// `tests/registry.rs` runs every check and asserts it produces exactly `ids`.
#[derive(Clone, Copy)]
pub struct Check {
    pub ids: &'static [&'static str],
    pub run: Run,
}

impl Check {
    pub const fn new(ids: &'static [&'static str], run: Run) -> Self {
        Self { ids, run }
    }

    /// Runs the check.
    pub fn run(&self) -> Result<Vec<Evidence>, Error> {
        match self.run {
            Run::One(f) => Ok(vec![f()?]),
            Run::Many(f) => f(),
        }
    }
}

/// Runs the checks in order and concatenates their records.
pub fn run_checks(checks: &[Check]) -> Result<Vec<Evidence>, Error> {
    let mut out = Vec::new();
    for c in checks {
        out.extend(c.run()?);
    }
    Ok(out)
}

/// A named group of checks, as `verify` runs them and `proofs/` asserts them.
#[derive(Clone, Copy)]
pub struct Group {
    pub name: &'static str,
    pub checks: &'static [Check],
}

impl Group {
    /// Runs every check of the group.
    pub fn run(&self) -> Result<Vec<Evidence>, Error> {
        run_checks(self.checks)
    }

    /// Every record id the group declares, in order.
    pub fn ids(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.checks.iter().flat_map(|c| c.ids.iter().copied())
    }
}

/// `id` matches `pattern` if it is the id itself or a prefix ending at a `/`
/// (`eq-5.24` matches `eq-5.24/cruise-trim`, not `eq-5.2/W`).
pub fn id_matches(id: &str, pattern: &str) -> bool {
    id == pattern
        || (id.starts_with(pattern)
            && (pattern.ends_with('/') || id[pattern.len()..].starts_with('/')))
}
