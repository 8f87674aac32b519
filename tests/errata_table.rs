//! The erratum table: every erratum a check cites has an entry in docs/errata.md, and
//! every entry is cited by some check (so none is left without its evidence), except the
//! typographical ones (`- **Kind:** typographical`), a typo, a unit or a cross-reference, whose
//! evidence is the corrected reading (and the record that uses it, where one does); each of
//! those must say so and must not be cited by a check as if it had been measured. The
//! table of ids and titles is a golden: a new, renamed or dropped erratum is reviewed.
//! Every record an entry names as its evidence exists (from the registry, no check run).
//! docs/coverage.md cites every erratum in the rows it concerns (tests/coverage_table.rs).

use flapping_flight::theorems;
use std::collections::BTreeSet;

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `(id, title)` of each `## E… — title` heading.
fn table() -> Vec<(String, String)> {
    let text = std::fs::read_to_string(root().join("docs/errata.md")).expect("docs/errata.md");
    text.lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|l| l.split_once(" — "))
        .map(|(id, title)| (id.to_string(), title.to_string()))
        .collect()
}

/// Ids of the entries marked `- **Kind:** typographical`.
fn typographical() -> BTreeSet<String> {
    let text = std::fs::read_to_string(root().join("docs/errata.md")).expect("docs/errata.md");
    let mut out = BTreeSet::new();
    let mut current = None;
    for l in text.lines() {
        if let Some(h) = l.strip_prefix("## ") {
            current = h.split(' ').next().map(str::to_string);
        } else if l.starts_with("- **Kind:** typographical")
            && let Some(id) = &current
        {
            out.insert(id.clone());
        }
    }
    out
}

/// Every `.rs` file below `dir`, recursively: splitting a file into a folder must not
/// hide a citation.
fn sources(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    out
}

/// Ids cited as `.erratum("E…")` in the crate's sources.
fn cited() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for path in sources(&root().join("src")) {
        let text = std::fs::read_to_string(&path).unwrap();
        for part in text.split("erratum(\"").skip(1) {
            if let Some(id) = part.split('"').next() {
                out.insert(id.to_string());
            }
        }
    }
    out
}

#[test]
fn citations_in_nested_folders_are_found() {
    let nested = sources(&root().join("src"))
        .iter()
        .any(|p| p.ends_with("theorems/flight_control/cruise.rs"));
    assert!(nested, "the walk must reach src/theorems/flight_control/");
    assert!(
        cited().contains("E11"),
        "E11 is cited in flight_control/cruise.rs"
    );
}

#[test]
fn every_cited_erratum_has_an_entry_and_every_entry_is_cited() {
    let t = table();
    let ids: BTreeSet<String> = t.iter().map(|(id, _)| id.clone()).collect();
    assert_eq!(ids.len(), t.len(), "duplicate erratum headings: {t:?}");
    let c = cited();
    let typo = typographical();
    let missing: Vec<_> = c.difference(&ids).collect();
    let uncited: Vec<_> = ids
        .difference(&c)
        .filter(|id| !typo.contains(*id))
        .collect();
    let measured_typos: Vec<_> = typo.intersection(&c).collect();
    assert!(
        measured_typos.is_empty(),
        "typographical errata cited by a check (a measured erratum is not typographical): {measured_typos:?}"
    );
    assert!(
        typo.len() >= 9,
        "the typographical entries (E36–E44) must be marked: found {typo:?}"
    );
    assert!(
        missing.is_empty(),
        "cited but not in docs/errata.md: {missing:?}"
    );
    assert!(
        uncited.is_empty(),
        "in docs/errata.md but cited by no check: {uncited:?}"
    );
    insta::with_settings!({
        snapshot_path => "../golden",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        insta::assert_yaml_snapshot!("errata_table", t);
    });
}

/// A backticked token shaped like a record id (`ex-4.1/solution`, `table-4.1/*`).
fn id_like(tok: &str) -> bool {
    tok.contains('/')
        && tok.starts_with(|c: char| c.is_ascii_lowercase())
        && tok
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '.' | '/' | '*'))
}

#[test]
fn every_record_an_erratum_names_exists() {
    let ids: BTreeSet<&str> = theorems::all().iter().flat_map(|g| g.ids()).collect();
    let text = std::fs::read_to_string(root().join("docs/errata.md")).expect("docs/errata.md");
    let mut named = 0;
    let mut missing = Vec::new();
    for tok in text.split('`').skip(1).step_by(2).filter(|t| id_like(t)) {
        named += 1;
        let found = match tok.strip_suffix("/*") {
            Some(prefix) => ids.iter().any(|id| {
                id.strip_prefix(prefix)
                    .is_some_and(|rest| rest.starts_with('/'))
            }),
            None => ids.contains(tok),
        };
        if !found {
            missing.push(tok);
        }
    }
    assert!(
        named >= 30,
        "only {named} record ids found in docs/errata.md"
    );
    assert!(
        missing.is_empty(),
        "docs/errata.md names records that do not exist: {missing:?}"
    );
}
