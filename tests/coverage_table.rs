//! docs/coverage.md, the second pass of issue #11: the thesis, sentence by sentence,
//! against the checks. No check is run. The record ids come from the registry
//! (`theorems::all()`, each group's declared `ids()`).
//!
//! What is asserted:
//! - every id named in the table is a record the crate produces. Backticked tokens in
//!   the "checked by" column must all be ids. Id-like backticked tokens in any other
//!   column must be ids too, and `prefix/*` must match at least one.
//! - `covered` and `partly` rows name at least one id in "checked by", and no other row
//!   names any there. The status is one of the four the legend defines.
//! - every record id of the registry appears somewhere in the table: a new check must be
//!   placed against the thesis.
//! - every numbered equation of chapters 3, 4 and 5 has a row: (3.1)–(3.21), (4.1)–(4.49),
//!   (5.1)–(5.53). When the thesis is at hand (`FLAPPING_THESIS`, else
//!   /work/shared/thesis.md), that list is compared with its `\tag{…}`s.
//! - every theorem, lemma, example, table and section of the pass has a row.
//! - the errata column cites every erratum of docs/errata.md and no other E…. Every P…
//!   it cites is in the list of possible errata, and every entry of that list is cited.
//! - the summary's counts are the table's.

use flapping_flight::theorems;
use std::collections::{BTreeMap, BTreeSet};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Every record id the registry declares.
fn registry_ids() -> BTreeSet<&'static str> {
    theorems::all().iter().flat_map(|g| g.ids()).collect()
}

/// The cells of a Markdown table line. `\|` is a literal bar inside a cell.
fn cells(line: &str) -> Vec<String> {
    let s = line.trim();
    let s = s.strip_prefix('|').unwrap_or(s);
    let s = s.strip_suffix('|').unwrap_or(s);
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cur.push('|');
                chars.next();
            }
            '|' => out.push(std::mem::take(&mut cur).trim().to_string()),
            _ => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// A coverage row: `# | where | printed | status | checked by | errata | notes`.
#[derive(Debug)]
struct Row {
    key: String,
    place: String,
    status: String,
    checked_by: String,
    errata: String,
    all: String,
}

/// `(coverage rows, possible-errata rows)`. A table's kind is set by its header's first
/// cell, `#` or `P`.
fn tables(text: &str) -> (Vec<Row>, Vec<Vec<String>>) {
    let mut rows = Vec::new();
    let mut errata = Vec::new();
    let mut kind: Option<String> = None;
    for line in text.lines() {
        if !line.trim_start().starts_with('|') {
            kind = None;
            continue;
        }
        let c = cells(line);
        if c.iter().all(|x| x.chars().all(|ch| ch == '-' || ch == ':')) {
            continue; // the separator line
        }
        match kind.as_deref() {
            None => kind = Some(c[0].clone()),
            Some("#") => {
                assert_eq!(c.len(), 7, "a coverage row has 7 cells: {line}");
                rows.push(Row {
                    key: c[0].clone(),
                    place: c[1].clone(),
                    status: c[3].clone(),
                    checked_by: c[4].clone(),
                    errata: c[5].clone(),
                    all: c.join(" | "),
                });
            }
            Some("P") => {
                assert_eq!(c.len(), 5, "a possible-erratum row has 5 cells: {line}");
                errata.push(c);
            }
            Some(_) => {}
        }
    }
    (rows, errata)
}

/// The contents of every `…` span.
fn backticked(s: &str) -> Vec<&str> {
    s.split('`').skip(1).step_by(2).collect()
}

/// A token shaped like a record id: a lowercase first letter, at least one `/`, and
/// only id characters (ids are `ex-4.1/solution`, `eq-5.2/W`, `table-4.1/Q`, …).
fn id_like(tok: &str) -> bool {
    tok.contains('/')
        && tok.starts_with(|c: char| c.is_ascii_lowercase())
        && tok
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '.' | '/' | '*'))
}

/// `tok` names a record: the id itself, or `prefix/*` matching at least one.
fn names_a_record(tok: &str, ids: &BTreeSet<&str>) -> bool {
    match tok.strip_suffix("/*") {
        Some(prefix) => ids.iter().any(|id| {
            id.strip_prefix(prefix)
                .is_some_and(|rest| rest.starts_with('/'))
        }),
        None => ids.contains(tok),
    }
}

/// Tokens `<letter><digits>` (E5, P12) in `s`.
fn labels(s: &str, letter: char) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let b: Vec<char> = s.chars().collect();
    for i in 0..b.len() {
        let starts = b[i] == letter && (i == 0 || !b[i - 1].is_alphanumeric());
        if !starts {
            continue;
        }
        let digits: String = b[i + 1..]
            .iter()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        let end = i + 1 + digits.len();
        if !digits.is_empty() && (end == b.len() || !b[end].is_alphanumeric()) {
            out.insert(format!("{letter}{digits}"));
        }
    }
    out
}

/// Equation numbers written `(N.M)` in `s`.
fn equation_refs(s: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for part in s.split('(').skip(1) {
        if let Some((inner, _)) = part.split_once(')') {
            let ok = inner.split_once('.').is_some_and(|(a, b)| {
                !a.is_empty()
                    && !b.is_empty()
                    && a.chars().all(|c| c.is_ascii_digit())
                    && b.chars().all(|c| c.is_ascii_digit())
            });
            if ok {
                out.insert(inner.to_string());
            }
        }
    }
    out
}

/// The numbered equations of chapters 3–5, as the thesis numbers them. (4.28) is printed
/// in the thesis (§4.5 cites "(4.28)–(4.29)") but the transcription has no tag for it.
/// The transcription tags (4.40) as "4.4.4".
fn thesis_equations() -> Vec<String> {
    let mut v = Vec::new();
    for (ch, n) in [(3, 21), (4, 49), (5, 53)] {
        for i in 1..=n {
            v.push(format!("{ch}.{i}"));
        }
    }
    v
}

fn coverage() -> (Vec<Row>, Vec<Vec<String>>, String) {
    let text = read("docs/coverage.md");
    let (rows, errata) = tables(&text);
    assert!(rows.len() > 200, "only {} coverage rows parsed", rows.len());
    (rows, errata, text)
}

const STATUSES: [&str; 4] = ["covered", "partly", "no check needed", "NOT COVERED"];

#[test]
fn every_id_named_exists_and_statuses_are_consistent() {
    let ids = registry_ids();
    let (rows, errata, _) = coverage();
    let mut keys = BTreeSet::new();
    let mut bad = Vec::new();
    for r in &rows {
        assert!(keys.insert(r.key.clone()), "row {} appears twice", r.key);
        assert!(
            STATUSES.contains(&r.status.as_str()),
            "{}: status `{}` is not one of {STATUSES:?}",
            r.key,
            r.status
        );
        let named = backticked(&r.checked_by);
        for tok in &named {
            if !ids.contains(tok) {
                bad.push(format!("{}: checked by `{tok}`", r.key));
            }
        }
        let needs_ids = r.status == "covered" || r.status == "partly";
        assert_eq!(
            !named.is_empty(),
            needs_ids,
            "{} ({}): `covered`/`partly` rows name ids in \"checked by\", others none: {:?}",
            r.key,
            r.status,
            r.checked_by
        );
        for tok in backticked(&r.all) {
            if id_like(tok) && !names_a_record(tok, &ids) {
                bad.push(format!("{}: `{tok}`", r.key));
            }
        }
    }
    for e in &errata {
        for tok in backticked(&e.join(" ")) {
            if id_like(tok) && !names_a_record(tok, &ids) {
                bad.push(format!("{}: `{tok}`", e[0]));
            }
        }
    }
    assert!(bad.is_empty(), "record ids that do not exist: {bad:#?}");
}

#[test]
fn every_record_is_placed_in_the_table() {
    let (_, _, text) = coverage();
    let named: BTreeSet<&str> = backticked(&text).into_iter().collect();
    let missing: Vec<_> = registry_ids()
        .into_iter()
        .filter(|id| !named.contains(id))
        .collect();
    assert!(
        missing.is_empty(),
        "records with no row in docs/coverage.md: {missing:?}"
    );
}

#[test]
fn every_numbered_equation_of_chapters_3_to_5_has_a_row() {
    let (rows, _, _) = coverage();
    let placed: BTreeSet<String> = rows.iter().flat_map(|r| equation_refs(&r.place)).collect();
    let missing: Vec<_> = thesis_equations()
        .into_iter()
        .filter(|e| !placed.contains(e))
        .collect();
    assert!(
        missing.is_empty(),
        "equations with no row (their number in the \"where\" column): {missing:?}"
    );
}

#[test]
fn the_equation_list_is_the_thesis_own() {
    let path =
        std::env::var("FLAPPING_THESIS").unwrap_or_else(|_| "/work/shared/thesis.md".to_string());
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("{path} not found: the equation list is not compared with the thesis's tags");
        return;
    };
    let mut tags = BTreeSet::new();
    for part in text.split("\\tag{").skip(1) {
        let tag = part.split('}').next().unwrap_or("");
        let tag = if tag == "4.4.4" { "4.40" } else { tag };
        if ["3.", "4.", "5."].iter().any(|p| tag.starts_with(p)) {
            tags.insert(tag.to_string());
        }
    }
    let mut listed: BTreeSet<String> = thesis_equations().into_iter().collect();
    assert!(listed.remove("4.28"), "(4.28) is the one untagged equation");
    assert_eq!(
        tags, listed,
        "the thesis's tags of chapters 3–5 differ from the list the table is held to"
    );
}

#[test]
fn every_theorem_example_table_and_section_has_a_row() {
    let (rows, _, text) = coverage();
    let places: String = rows
        .iter()
        .map(|r| r.place.as_str())
        .collect::<Vec<_>>()
        .join("\n");
    let headings: String = text
        .lines()
        .filter(|l| l.starts_with("## "))
        .collect::<Vec<_>>()
        .join("\n");
    let items = [
        "Thm 4.2.1",
        "Lemma 4.2.1",
        "Ex 4.2.1",
        "Thm 4.3.1",
        "Ex 4.3.1",
        "Ex 4.3.2",
        "Ex 4.3.3",
        "Thm 4.4.1",
        "Thm 4.4.2",
        "Lemma 4.4.1",
        "Ex 4.4.1",
        "Ex 4.4.2",
        "Thm 4.6.1",
        "Proof of Thm 4.4.1",
        "Table 4.1",
        "Table 5.1",
    ];
    for item in items {
        assert!(places.contains(item), "no row for {item}");
    }
    let sections = [
        "1.2", "3.1", "3.2", "3.3.1", "3.3.2", "3.3.3", "3.4", "4.1", "4.2", "4.3", "4.4", "4.5",
        "4.6", "5.1", "5.2", "5.3", "5.4", "5.4.1", "5.4.2", "5.5",
    ];
    for s in sections {
        let mark = format!("§{s}");
        assert!(
            places.contains(&mark) || headings.contains(&mark),
            "no row or heading for {mark}"
        );
    }
}

#[test]
fn errata_are_cited_both_ways() {
    let recorded: BTreeSet<String> = read("docs/errata.md")
        .lines()
        .filter_map(|l| l.strip_prefix("## "))
        .filter_map(|l| l.split_once(" — "))
        .map(|(id, _)| id.to_string())
        .collect();
    assert!(
        recorded.len() >= 16,
        "errata.md lists {} errata",
        recorded.len()
    );
    let (rows, errata, _) = coverage();
    let column: String = rows
        .iter()
        .map(|r| r.errata.as_str())
        .collect::<Vec<_>>()
        .join(" ");
    let cited_e = labels(&column, 'E');
    let missing: Vec<_> = recorded.difference(&cited_e).collect();
    let unknown: Vec<_> = cited_e.difference(&recorded).collect();
    assert!(
        missing.is_empty(),
        "errata with no row in docs/coverage.md: {missing:?}"
    );
    assert!(
        unknown.is_empty(),
        "coverage.md cites errata that errata.md lacks: {unknown:?}"
    );

    let listed: BTreeSet<String> = errata.iter().map(|e| e[0].clone()).collect();
    assert_eq!(
        listed.len(),
        errata.len(),
        "a possible erratum is listed twice"
    );
    let cited_p = labels(&column, 'P');
    let unlisted: Vec<_> = cited_p.difference(&listed).collect();
    let uncited: Vec<_> = listed.difference(&cited_p).collect();
    assert!(
        unlisted.is_empty(),
        "rows cite possible errata that are not listed: {unlisted:?}"
    );
    assert!(
        uncited.is_empty(),
        "possible errata no row cites: {uncited:?}"
    );
    for e in &errata {
        let kind = e[1].split_whitespace().next().unwrap_or("");
        assert!(
            kind == "S" || kind == "T",
            "{}: kind `{}` is S or T",
            e[0],
            e[1]
        );
    }
}

#[test]
fn the_summary_counts_the_table() {
    let (rows, errata, text) = coverage();
    let summary: BTreeMap<String, usize> = text
        .lines()
        .filter_map(|l| l.strip_prefix("- "))
        .filter_map(|l| l.rsplit_once(": "))
        .filter_map(|(k, v)| v.trim().parse().ok().map(|n| (k.to_string(), n)))
        .collect();
    let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
    let kind = |k: &str| errata.iter().filter(|e| e[1].starts_with(k)).count();
    let expected = [
        ("rows", rows.len()),
        ("covered", count("covered")),
        ("partly covered", count("partly")),
        ("no check needed", count("no check needed")),
        ("NOT COVERED", count("NOT COVERED")),
        ("possible errata (not yet recorded)", errata.len()),
        ("of which substantive", kind("S")),
        ("of which typographical", kind("T")),
    ];
    for (label, n) in expected {
        assert_eq!(
            summary.get(label),
            Some(&n),
            "summary line `- {label}: …` should read {n}"
        );
    }
}

#[test]
fn parsing_helpers() {
    assert_eq!(cells("| a | b \\| c | `x` |"), ["a", "b | c", "`x`"]);
    assert!(id_like("eq-5.2/W") && id_like("table-4.1/*") && id_like("brockett/ex-4.3.3"));
    assert!(!id_like("1/Q") && !id_like("f_x/d") && !id_like("sup|x|/T") && !id_like("a b/c"));
    let ids: BTreeSet<&str> = ["table-4.1/Q", "eq-5.2/W"].into_iter().collect();
    assert!(names_a_record("table-4.1/*", &ids) && !names_a_record("table-4/*", &ids));
    assert_eq!(
        labels("E5, P12; E15 (E1x) PE3", 'E'),
        ["E15", "E5"].iter().map(|s| s.to_string()).collect()
    );
    assert_eq!(
        equation_refs("(4.22), (4.23) and (4.4.4) (Q) (x.1)"),
        ["4.22", "4.23"].iter().map(|s| s.to_string()).collect()
    );
}
