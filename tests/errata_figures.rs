//! The numbers docs/errata.md quotes from its records are the records' numbers.
//!
//! A quoted figure carries a machine-readable tag right after the quote, an HTML comment
//! that Markdown does not show:
//!
//! ```text
//! <!-- fig: record-id / figure name = 0.00905 ±5e-5 -->
//! ```
//!
//! `record-id` is a `verify` record, `figure name` one of its figures exactly as the
//! record names it (`verify --json` keys), the value is the number as quoted (in the
//! figure's own units: a quote in per cent is tagged as the fraction), and `±` the
//! tolerance the quote's digits carry (half a unit of its last digit, unless the tag says
//! otherwise). A tag may also read `|figure| = …` to compare the absolute value, for a
//! quote that states a size without its sign (unless the record has a figure of that very
//! name, bars included, which is then the one compared). The test runs every check that produces a
//! tagged record, once, and asserts each tagged figure lies within its tolerance. A quote
//! without a tag is not tested: the list of entries with tags is in the report of
//! `tagged_entries_are_listed`.

use flapping_flight::evidence::Evidence;
use flapping_flight::theorems::{self, Check};
use std::collections::{BTreeMap, BTreeSet};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// One tag: the erratum it sits in, the record, the figure, the quoted value and tolerance,
/// and whether the absolute value is compared.
#[derive(Debug, Clone, PartialEq)]
struct Quote {
    erratum: String,
    record: String,
    /// The name as tagged (a record's own name may be `|κ* − 1|`).
    raw: String,
    figure: String,
    value: f64,
    tol: f64,
    absolute: bool,
}

/// Parses `record / figure = value ±tol` (the inside of a tag).
fn parse_tag(erratum: &str, body: &str) -> Result<Quote, String> {
    let (record, rest) = body
        .split_once(" / ")
        .ok_or_else(|| format!("no ' / ' in tag '{body}'"))?;
    let (figure, number) = rest
        .rsplit_once(" = ")
        .ok_or_else(|| format!("no ' = ' in tag '{body}'"))?;
    let (value, tol) = number
        .split_once('±')
        .ok_or_else(|| format!("no '±' in tag '{body}'"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|e| format!("'{s}' in tag '{body}': {e}"))
    };
    let figure = figure.trim();
    let raw = figure.to_string();
    let (figure, absolute) = match figure.strip_prefix('|').and_then(|f| f.strip_suffix('|')) {
        Some(f) => (f.to_string(), true),
        None => (figure.to_string(), false),
    };
    Ok(Quote {
        erratum: erratum.to_string(),
        record: record.trim().to_string(),
        raw,
        figure,
        value: parse(value)?,
        tol: parse(tol)?,
        absolute,
    })
}

/// Every tag of docs/errata.md, with the `## E…` heading it sits under.
fn quotes() -> Vec<Quote> {
    let text = std::fs::read_to_string(root().join("docs/errata.md")).expect("docs/errata.md");
    let mut out = Vec::new();
    let mut erratum = String::new();
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            erratum = h.split(' ').next().unwrap_or("").to_string();
        }
        let mut rest = line;
        while let Some(i) = rest.find("<!-- fig:") {
            let after = &rest[i + "<!-- fig:".len()..];
            let j = after
                .find("-->")
                .unwrap_or_else(|| panic!("unclosed tag in {erratum}: {line}"));
            out.push(
                parse_tag(&erratum, after[..j].trim()).unwrap_or_else(|e| panic!("{erratum}: {e}")),
            );
            rest = &after[j..];
        }
    }
    out
}

/// The checks producing `records`, each once, and their records by id.
fn run_records(records: &BTreeSet<String>) -> BTreeMap<String, Evidence> {
    let checks: Vec<Check> = theorems::all()
        .iter()
        .flat_map(|g| g.checks.iter().copied())
        .filter(|c| c.ids.iter().any(|id| records.contains(*id)))
        .collect();
    let mut out = BTreeMap::new();
    for e in theorems::run_checks(&checks).expect("the tagged checks run") {
        out.insert(e.id.clone(), e);
    }
    out
}

#[test]
fn tags_parse() {
    let q = parse_tag(
        "E9",
        "eq-3.11/lift-drag / max |lift − (3.12) as printed|/f₀ (β = 1, C_T ≠ 0) = 0.00905 ±5e-6",
    )
    .unwrap();
    assert_eq!(q.record, "eq-3.11/lift-drag");
    assert_eq!(
        q.figure,
        "max |lift − (3.12) as printed|/f₀ (β = 1, C_T ≠ 0)"
    );
    assert_eq!((q.value, q.tol, q.absolute), (0.00905, 5e-6, false));
    let a = parse_tag("E5", "r / |x/y| = 2 ±0.5").unwrap();
    assert_eq!((a.figure.as_str(), a.absolute), ("x/y", true));
    assert!(parse_tag("E1", "no separator = 1 ±1").is_err());
    assert!(parse_tag("E1", "r / f = 1").is_err());
}

#[test]
fn quoted_figures_match_their_records() {
    let qs = quotes();
    assert!(
        qs.len() >= 40,
        "only {} tagged figures in docs/errata.md",
        qs.len()
    );
    let ids: BTreeSet<String> = qs.iter().map(|q| q.record.clone()).collect();
    let records = run_records(&ids);
    let mut wrong = Vec::new();
    for q in &qs {
        let Some(e) = records.get(&q.record) else {
            wrong.push(format!("{}: no record {}", q.erratum, q.record));
            continue;
        };
        // A name the record has literally (`|κ* − 1|`) is that figure; otherwise `|name|`
        // asks for the absolute value of `name`.
        let (v, absolute) = match e.get(&q.raw) {
            Some(v) => (Some(v), false),
            None => (e.get(&q.figure), q.absolute),
        };
        let Some(v) = v else {
            wrong.push(format!(
                "{}: {} has no figure '{}' (it has: {:?})",
                q.erratum,
                q.record,
                q.figure,
                e.figures
                    .iter()
                    .map(|f| f.name.as_str())
                    .collect::<Vec<_>>()
            ));
            continue;
        };
        let v = if absolute { v.abs() } else { v };
        // A NaN fails too.
        let within = (v - q.value).abs() <= q.tol;
        if !within {
            wrong.push(format!(
                "{}: {} / {} is {v:.6e}, quoted {} ±{}",
                q.erratum, q.record, q.figure, q.value, q.tol
            ));
        }
    }
    assert!(
        wrong.is_empty(),
        "quotes that do not match their records:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn tagged_entries_are_listed() {
    // The errata whose figures are tagged: an entry that loses its tags is noticed.
    let tagged: BTreeSet<String> = quotes().into_iter().map(|q| q.erratum).collect();
    let expected: BTreeSet<String> = TAGGED.iter().map(|s| s.to_string()).collect();
    assert_eq!(tagged, expected, "the errata with tagged figures changed");
}

/// The errata whose quoted figures carry tags (the others quote none, or quote only
/// closed forms, or are typographical).
const TAGGED: &[&str] = &[
    "E1", "E2", "E3", "E4", "E5", "E6", "E7", "E8", "E9", "E10", "E11", "E12", "E13", "E14", "E15",
    "E16", "E17", "E18", "E19", "E20", "E21", "E22", "E23", "E24", "E25", "E26", "E27", "E28",
    "E29", "E30", "E31", "E32", "E33", "E34", "E35", "E45", "E46", "E50", "E51", "E52", "E53",
    "E54", "E55", "E56", "E59",
];
