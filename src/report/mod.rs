//! Evidence → a table for the terminal, and JSON for other tools.

use crate::evidence::{Evidence, Verdict, round_sig};
use std::fmt::Write;

/// A plain-text table: id, verdict, claim, measured (key figures), bound.
pub fn table(records: &[Evidence]) -> String {
    let mut s = String::new();
    for e in records {
        let v = match e.verdict() {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
        };
        let _ = writeln!(s, "{v}  {}", e.id);
        let _ = writeln!(s, "      claim:    {}", e.claim);
        let figs: Vec<String> = e
            .figures
            .iter()
            .filter(|f| !f.detail)
            .map(|f| format!("{} = {}", f.name, round_sig(f.value, 4, f.floor)))
            .collect();
        let _ = writeln!(s, "      measured: {}", figs.join(", "));
        for r in &e.requirements {
            let _ = writeln!(
                s,
                "      bound:    [{}] {}  ({})",
                if r.holds { "ok" } else { "FAILS" },
                r.bound,
                r.source
            );
        }
        if let Some(x) = &e.erratum {
            let _ = writeln!(s, "      erratum:  {x} (docs/errata.md)");
        }
        if let Some(x) = &e.reading {
            let _ = writeln!(s, "      reading:  {x}");
        }
    }
    let pass = records.iter().filter(|e| e.passed()).count();
    let _ = writeln!(s, "{} passed, {} failed", pass, records.len() - pass);
    s
}

/// The JSON list written by `verify --json`.
pub fn json(records: &[Evidence]) -> String {
    serde_json::to_string_pretty(records).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}
