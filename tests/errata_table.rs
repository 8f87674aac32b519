//! The erratum table: every erratum a check cites has an entry in docs/errata.md, and
//! every entry is cited by some check (so none is left without its evidence). The
//! table of ids and titles is a golden: a new, renamed or dropped erratum is reviewed.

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

/// Ids cited as `.erratum("E…")` in the checks' sources.
fn cited() -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for dir in ["src/theorems", "src/mfi"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                for part in text.split("erratum(\"").skip(1) {
                    if let Some(id) = part.split('"').next() {
                        out.insert(id.to_string());
                    }
                }
            }
        }
    }
    out
}

#[test]
fn every_cited_erratum_has_an_entry_and_every_entry_is_cited() {
    let t = table();
    let ids: BTreeSet<String> = t.iter().map(|(id, _)| id.clone()).collect();
    assert_eq!(ids.len(), t.len(), "duplicate erratum headings: {t:?}");
    let c = cited();
    let missing: Vec<_> = c.difference(&ids).collect();
    let uncited: Vec<_> = ids.difference(&c).collect();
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
