//! **Every record is its own test**, named by its id: `cargo test --release -- --list`
//! lists the theorem list, `cargo test --release -- lemma-4.2.1/iii` runs one bullet,
//! and a failure prints the record with the figure and bound that broke it.
//!
//! A record passes the test when its verdict is `pass`, or `inconclusive` and listed in
//! docs/inconclusive.md (with its reason); a `fail`, or an unlisted inconclusive, fails.
//! Records a check produces together share one run of it.

use flapping_flight::evidence::Evidence;
use flapping_flight::theorems::{self, Check};
use libtest_mimic::{Arguments, Failed, Trial};
use std::sync::{Arc, OnceLock};

mod common;

type Shared = Arc<OnceLock<Result<Vec<Evidence>, String>>>;

fn trial(
    id: &'static str,
    check: Check,
    shared: Shared,
    known: Arc<Vec<(String, Vec<String>)>>,
) -> Trial {
    Trial::test(id, move || {
        let records = shared
            .get_or_init(|| check.run().map_err(|e| e.to_string()))
            .as_ref()
            .map_err(|e| Failed::from(format!("the check producing {id} did not run: {e}")))?;
        let e = records
            .iter()
            .find(|e| e.id == id)
            .ok_or_else(|| Failed::from(format!("{id} was declared but not produced")))?;
        common::verdict_as_documented(e, &known).map_err(|why| {
            format!(
                "{why}\n{}",
                flapping_flight::report::table(std::slice::from_ref(e))
            )
            .into()
        })
    })
    .with_kind(e_kind(id))
}

/// The id's first segment as the trial's kind (`[eq-5.24]` in the output).
fn e_kind(id: &str) -> String {
    id.split('/').next().unwrap_or(id).to_string()
}

fn main() {
    let args = Arguments::from_args();
    let known = Arc::new(common::known_inconclusive());
    let mut trials = Vec::new();
    for g in theorems::all() {
        for c in g.checks {
            let shared: Shared = Arc::new(OnceLock::new());
            for id in c.ids {
                trials.push(trial(id, *c, shared.clone(), known.clone()));
            }
        }
    }
    // The list itself: every id it names must exist.
    let ids: Vec<&'static str> = theorems::all().iter().flat_map(|g| g.ids()).collect();
    let listed = known.clone();
    trials.push(Trial::test(
        "docs/inconclusive.md names only existing ids",
        move || {
            let unknown: Vec<&String> = listed
                .iter()
                .map(|(id, _)| id)
                .filter(|id| !ids.contains(&id.as_str()))
                .collect();
            if unknown.is_empty() {
                Ok(())
            } else {
                Err(format!("unknown ids in docs/inconclusive.md: {unknown:?}").into())
            }
        },
    ));
    libtest_mimic::run(&args, trials).exit();
}
