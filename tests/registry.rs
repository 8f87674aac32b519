//! The check registry: every check produces exactly the record ids it declares, ids are
//! unique, and `verify --only` selects by group name, id or id prefix, and refuses a
//! pattern that matches nothing.

use flapping_flight::evidence::{Evidence, Kind, Verdict};
use flapping_flight::theorems::{self, id_matches, select};
use std::collections::BTreeSet;

/// Every numerical requirement carries a finite margin and error, and no record passes
/// with a numerical requirement whose error reaches its margin.
fn verdict_rests_on_numbers(e: &Evidence) {
    for r in &e.requirements {
        if r.kind == Kind::Numerical {
            let m = r.margin().unwrap_or(f64::NAN);
            let err = r.error.as_ref().map_or(f64::NAN, |(x, _)| *x);
            assert!(
                m.is_finite() && err.is_finite(),
                "{}: numerical requirement `{}` lacks a finite margin ({m}) or error ({err})",
                e.id,
                r.bound
            );
            if e.verdict() == Verdict::Pass {
                assert!(
                    m > err,
                    "{}: passes with `{}` margin {m} ≤ error {err}",
                    e.id,
                    r.bound
                );
            }
        }
    }
}

#[test]
fn every_check_produces_the_ids_it_declares() {
    let mut seen = BTreeSet::new();
    for g in theorems::all() {
        for c in g.checks {
            let got = c
                .run()
                .unwrap_or_else(|e| panic!("{} {:?}: {e}", g.name, c.ids));
            assert_eq!(
                got.iter().map(|e| e.id.as_str()).collect::<Vec<_>>(),
                c.ids,
                "{}: declared ids differ from produced",
                g.name
            );
            for e in &got {
                verdict_rests_on_numbers(e);
            }
            for id in c.ids {
                assert!(seen.insert(*id), "id {id} declared twice");
            }
        }
    }
    assert!(seen.len() >= 73, "only {} ids", seen.len());
}

#[test]
fn an_id_prefix_selects_only_its_checks() {
    let sel = select("eq-5.24").expect("eq-5.24 exists");
    let ids: Vec<&str> = sel
        .checks
        .iter()
        .flat_map(|(_, c)| c.ids.iter().copied())
        .collect();
    // A check is selected whole: the one of eq-5.24/unstable-but-controllable also
    // produces eq-5.21's record, which the id filter then leaves out of the output.
    assert_eq!(
        ids,
        [
            "eq-5.21/unstable-but-controllable",
            "eq-5.24/unstable-but-controllable",
            "eq-5.24/cruise-trim",
            "eq-5.24/linearization"
        ]
    );
    assert_eq!(sel.id_filter.as_deref(), Some("eq-5.24"));
    // A prefix ends at a '/': eq-5.2 is not a prefix of eq-5.24/….
    assert!(id_matches("eq-5.2/W", "eq-5.2"));
    assert!(!id_matches("eq-5.24/cruise-trim", "eq-5.2"));
    let one = select("lemma-4.2.1/iii/ex-4.1").expect("a full id");
    assert_eq!(one.checks.len(), 1);
}

#[test]
fn a_group_name_selects_the_whole_group() {
    let sel = select("4.3").expect("groups with 4.3 in the name");
    assert!(sel.id_filter.is_none());
    let names: BTreeSet<&str> = sel.checks.iter().map(|(g, _)| g.name).collect();
    assert!(
        names.contains("Theorem 4.3.1 (Examples 4.3.1-4.3.3)"),
        "{names:?}"
    );
}

#[test]
fn a_pattern_matching_nothing_is_an_error_listing_what_exists() {
    for bad in ["nomatch", "thm-4.3", "EQ-5.24", "eq-5.2/w"] {
        let err = select(bad)
            .err()
            .unwrap_or_else(|| panic!("`{bad}` matched"));
        assert!(
            err.contains("groups:") && err.contains("Example 4.1"),
            "{err}"
        );
        assert!(
            err.contains("eq-5.24") && err.contains("lemma-4.2.1"),
            "{err}"
        );
    }
}
