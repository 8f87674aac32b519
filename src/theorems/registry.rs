//! The check registry: every check declares the record ids it produces, so a golden's
//! id leads to one line of code and `verify --only <id>` runs one check.
//! `tests/registry.rs` asserts that each check produces exactly what it declares.

use crate::error::Error;
use crate::evidence::Evidence;

/// How a check runs: one record, or several that share one computation.
#[derive(Clone, Copy)]
pub enum Run {
    /// A check that produces one record.
    One(fn() -> Result<Evidence, Error>),
    /// A check that produces several records from one computation, in `ids`' order.
    Many(fn() -> Result<Vec<Evidence>, Error>),
}

/// One registered check: the record ids it produces, in order, and how to run it.
/// `tests/registry.rs` runs every check and asserts it produces exactly `ids`.
#[derive(Clone, Copy)]
pub struct Check {
    /// The record ids the check produces, in order.
    pub ids: &'static [&'static str],
    /// How it runs.
    pub run: Run,
}

impl Check {
    /// The check producing `ids` by `run`.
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

/// Runs the checks concurrently on the current rayon pool and concatenates their
/// records in the checks' order: the same records, in the same order, as one after
/// the other (each check is computed by the same code on one thread). On failure, the
/// error of the first failing check in that order.
pub fn run_checks(checks: &[Check]) -> Result<Vec<Evidence>, Error> {
    let per_check = crate::numerics::parallel::par_map_ordered(checks, Check::run)?;
    Ok(per_check.into_iter().flatten().collect())
}

/// What one check gave: its records, or why it could not produce them.
pub type CheckOutcome = Result<Vec<Evidence>, Error>;

/// Runs every check, concurrently on the current rayon pool (`ThreadPool::install`,
/// else rayon's global pool), and returns each check's outcome at its index: the
/// serial run's outcomes, whatever the thread count or the finishing order.
///
/// Checks are **started in the order given**, each by the first free thread (a shared
/// counter), so `started(i)` is called in index order, as a serial run would, and a
/// progress line per group reads the same; `finished(i)` is called as check `i` ends
/// (in any order). A failing check does not stop the others: `verify` reports every
/// error. The checks' inner sweeps ([`crate::numerics::parallel`]) use idle threads.
pub fn run_each(
    checks: &[Check],
    started: &(dyn Fn(usize) + Sync),
    finished: &(dyn Fn(usize) + Sync),
) -> Vec<CheckOutcome> {
    use std::sync::Mutex;
    let n = checks.len();
    // The next index to start; `started` is called under this lock, so its calls are
    // in index order even when two threads take consecutive indices at once.
    let next = Mutex::new(0usize);
    let done: Mutex<Vec<(usize, CheckOutcome)>> = Mutex::new(Vec::new());
    let workers = rayon::current_num_threads().clamp(1, n.max(1));
    rayon::scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| {
                loop {
                    let i = {
                        let mut k = next.lock().unwrap_or_else(|p| p.into_inner());
                        let i = *k;
                        if i >= n {
                            break;
                        }
                        *k += 1;
                        started(i);
                        i
                    };
                    let r = checks[i].run();
                    finished(i);
                    // A poisoned lock means another worker panicked, and rayon re-raises
                    // that panic at the end of the scope: keep the data either way.
                    done.lock().unwrap_or_else(|p| p.into_inner()).push((i, r));
                }
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|p| p.into_inner());
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// A named group of checks, as `verify` runs them and `proofs/` asserts them.
#[derive(Clone, Copy)]
pub struct Group {
    /// The group's name (`verify`'s section, the `proofs/` test's).
    pub name: &'static str,
    /// Its checks, in the order `verify` prints them.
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
