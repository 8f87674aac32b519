//! `flapping_flight report --out DIR`: a static, self-contained HTML report (issue #14).
//!
//! Four kinds of file, all plain HTML with inline CSS and no network access:
//! - `index.html`: every record of `verify` (id, claim, kind, outcome, measured
//!   figures, each requirement's bound, margin and error), grouped by chapter; each
//!   linked to its erratum (`errata.html#E5`), to the coverage row of the thesis
//!   equation its id names (`coverage.html#R5-12`), and to the thesis figure its id
//!   names (`figures/5.3.html`), and to its sweep's log–log plot
//!   (`figures/records/ID.svg`) when it fits an order; then every regenerated figure
//!   as an `<img>`.
//! - `figures/N.html`: one figure with its caption, note, SVG, CSV and records.
//! - `errata.html`: `docs/errata.md`, one `id="EN"` section per erratum.
//! - `coverage.html`: `docs/coverage.md`, its tables as HTML tables, one `id` per row.
//! - `figures/N.svg`, `figures/N.csv`, `figures/records/ID.svg`: written by the caller
//!   with [`super::figures::plot::svg`].
//!
//! A few lines of JavaScript filter the index by outcome. Without JavaScript the
//! checkboxes stay hidden and every row is shown. Every text is HTML-escaped, and the
//! output depends only on its inputs (no dates, no paths): reruns are byte-identical.

use super::figures::Figure as ThesisFigure;
use crate::evidence::{Evidence, Verdict, round_sig};
use std::collections::BTreeMap;
use std::fmt::Write;

/// `docs/errata.md`, compiled in so the report does not depend on the working directory.
pub const ERRATA_MD: &str = include_str!("../../docs/errata.md");
/// `docs/coverage.md`.
pub const COVERAGE_MD: &str = include_str!("../../docs/coverage.md");

/// `<`, `>`, `&`, `"` and `'` as entities.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

const CSS: &str = "body{font-family:sans-serif;max-width:72em;margin:1em auto;padding:0 1em;\
line-height:1.4;color:#222}table{border-collapse:collapse;margin:0.5em 0;width:100%}\
td,th{border:1px solid #ccc;padding:0.2em 0.4em;vertical-align:top;text-align:left}\
th{background:#eee}code{background:#f4f4f4;padding:0 0.2em}.pass{color:#176b1c}\
.fail{color:#b00020;font-weight:bold}.inconclusive{color:#8a5a00}\
nav a{margin-right:1em}figure{margin:1em 0;border-top:1px solid #ddd}\
figure img{max-width:100%}.small{font-size:0.9em;color:#555}#filter{display:none}";

fn page(title: &str, body: &str, script: &str) -> String {
    page_at(title, body, script, "")
}

/// A page `up` (`""` or `"../"`) below the report's top directory.
fn page_at(title: &str, body: &str, script: &str, up: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
<title>{}</title>\n<style>{CSS}</style>\n</head>\n<body>\n<nav><a href=\"{up}index.html\">Checks</a>\
<a href=\"{up}errata.html\">Errata</a><a href=\"{up}coverage.html\">Coverage</a>\
<a href=\"{up}index.html#figures\">Figures</a></nav>\n{body}{script}</body>\n</html>\n",
        escape(title)
    )
}

/// The thesis chapter a record belongs to, from its id's first segment: the first
/// number in it (`ex-4.1` → 4, `eq-5.18` → 5, `sec-1.2` → 1); `brockett` is
/// chapter 4 (Example 4.3.3); other ids without a number → 0 ("other").
pub fn chapter(id: &str) -> u32 {
    let head = id.split('/').next().unwrap_or(id);
    let digits: String = head
        .chars()
        .skip_while(|c| !c.is_ascii_digit())
        .take_while(|c| c.is_ascii_digit())
        .collect();
    match digits.parse() {
        Ok(n) => n,
        Err(_) if head.starts_with("brockett") => 4,
        Err(_) => 0,
    }
}

/// The number after `prefix` in the id's first segment: `eq-5.18/x` with `eq-` →
/// `5.18`.
fn numbered(id: &str, prefix: &str) -> Option<String> {
    let head = id.split('/').next()?;
    let rest = head.strip_prefix(prefix)?;
    let n: String = rest
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let n = n.trim_end_matches('.');
    (!n.is_empty()).then(|| n.to_string())
}

fn outcome_class(v: Verdict) -> &'static str {
    match v {
        Verdict::Pass => "pass",
        Verdict::Inconclusive => "inconclusive",
        Verdict::Fail => "fail",
    }
}

const FILTER_JS: &str = "<script>\n(function(){var f=document.getElementById('filter');\
f.style.display='block';var boxes=f.querySelectorAll('input');\
function apply(){var on={};for(var i=0;i<boxes.length;i++){on[boxes[i].value]=boxes[i].checked;}\
var rows=document.querySelectorAll('tr[data-outcome]');for(var j=0;j<rows.length;j++){\
rows[j].style.display=on[rows[j].getAttribute('data-outcome')]?'':'none';}}\
for(var k=0;k<boxes.length;k++){boxes[k].addEventListener('change',apply);}apply();})();\n</script>\n";

/// One figure of the report: the thesis figure and, if its computation failed, why.
pub struct FigureEntry<'a> {
    /// The thesis figure.
    pub figure: &'a ThesisFigure,
    /// `Err(message)` when its data or SVG could not be made (then no file is linked).
    pub written: Result<(), String>,
}

/// A record's file name stem for its sweep plot (`figures/records/STEM.svg`): the id
/// with every character but ASCII letters, digits, `.` and `-` replaced by `_`.
pub fn record_stem(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// `figures/N.html`: one figure on its own page, with its caption, the note on what
/// the crate chose, the SVG, its data as CSV (`N.csv`) and the records that name it.
pub fn figure_page(f: &FigureEntry, records: &[&Evidence]) -> String {
    let n = escape(f.figure.number);
    let mut b = format!(
        "<h1>Figure {n}</h1>\n<p>{}</p>\n<p class=\"small\">{}</p>\n",
        escape(f.figure.caption),
        escape(f.figure.note)
    );
    match &f.written {
        Ok(()) => {
            let _ = writeln!(
                b,
                "<p><a href=\"{n}.svg\"><img src=\"{n}.svg\" alt=\"Figure {n}\"></a></p>\n\
<p>Data: <a href=\"{n}.csv\">{n}.csv</a> (every point drawn).</p>"
            );
        }
        Err(msg) => {
            let _ = writeln!(b, "<p class=\"fail\">not drawn: {}</p>", escape(msg));
        }
    }
    if !records.is_empty() {
        b.push_str("<h2>Records of this figure</h2>\n<ul>\n");
        for e in records {
            let v = e.verdict();
            let _ = writeln!(
                b,
                "<li><a href=\"../index.html#{id}\"><code>{id}</code></a>: \
<span class=\"{}\">{}</span>, {}</li>",
                outcome_class(v),
                v.label().to_lowercase(),
                escape(&e.claim),
                id = escape(&e.id)
            );
        }
        b.push_str("</ul>\n");
    }
    page_at(&format!("Figure {}", f.figure.number), &b, "", "../")
}

/// `index.html`. `errors` are the checks that returned an error instead of records
/// (`GROUP (IDS): MESSAGE`); `coverage_rows` maps an equation number (`5.18`) to the
/// `id` of its first row in `coverage.html` (see [`coverage`]).
pub fn index(
    records: &[Evidence],
    errors: &[String],
    figures: &[FigureEntry],
    coverage_rows: &BTreeMap<String, String>,
    sweep_plots: &BTreeMap<String, String>,
) -> String {
    let mut b = String::new();
    b.push_str("<h1>Schenato's thesis, checked</h1>\n");
    let count = |v: Verdict| records.iter().filter(|e| e.verdict() == v).count();
    let _ = writeln!(
        b,
        "<p>{} records: <span class=\"pass\">{} pass</span>, <span class=\"fail\">{} fail</span>, \
<span class=\"inconclusive\">{} inconclusive</span>; {} checks gave an error. \
Made by <code>flapping_flight report</code>; the same records as <code>verify --json</code>.</p>",
        records.len(),
        count(Verdict::Pass),
        count(Verdict::Fail),
        count(Verdict::Inconclusive),
        errors.len()
    );
    let _ = writeln!(
        b,
        "<pre class=\"small\">{}</pre>",
        escape(&super::counts(records))
    );
    if !errors.is_empty() {
        b.push_str("<h2 id=\"errors\">Checks that gave an error</h2>\n<ul>\n");
        for e in errors {
            let _ = writeln!(b, "<li class=\"fail\">{}</li>", escape(e));
        }
        b.push_str("</ul>\n");
    }
    b.push_str(
        "<form id=\"filter\"><b>Show:</b> \
<label><input type=\"checkbox\" value=\"pass\" checked> pass</label> \
<label><input type=\"checkbox\" value=\"fail\" checked> fail</label> \
<label><input type=\"checkbox\" value=\"inconclusive\" checked> inconclusive</label></form>\n",
    );
    let written: BTreeMap<&str, bool> = figures
        .iter()
        .map(|f| (f.figure.number, f.written.is_ok()))
        .collect();
    let mut chapters: BTreeMap<u32, Vec<&Evidence>> = BTreeMap::new();
    for e in records {
        chapters.entry(chapter(&e.id)).or_default().push(e);
    }
    b.push_str("<p>Chapters: ");
    for ch in chapters.keys() {
        let _ = write!(b, "<a href=\"#chapter-{ch}\">{}</a> ", chapter_name(*ch));
    }
    b.push_str("<a href=\"#figures\">Figures</a></p>\n");
    for (ch, recs) in &chapters {
        let _ = writeln!(
            b,
            "<h2 id=\"chapter-{ch}\">{}</h2>\n<table>\n<tr><th>id</th><th>outcome</th>\
<th>kind</th><th>claim</th><th>measured</th><th>bounds (outcome, margin, error)</th>\
<th>links</th></tr>",
            chapter_name(*ch)
        );
        for e in recs {
            row(&mut b, e, &written, coverage_rows, sweep_plots);
        }
        b.push_str("</table>\n");
    }
    b.push_str("<h2 id=\"figures\">Figures</h2>\n");
    for f in figures {
        let n = escape(f.figure.number);
        let _ = writeln!(
            b,
            "<figure id=\"figure-{n}\">\n<figcaption><b>Figure {n}.</b> {}<br><span class=\"small\">{}</span></figcaption>",
            escape(f.figure.caption),
            escape(f.figure.note)
        );
        match &f.written {
            Ok(()) => {
                let _ = writeln!(
                    b,
                    "<a href=\"figures/{n}.html\"><img src=\"figures/{n}.svg\" alt=\"Figure {n}\" loading=\"lazy\"></a>"
                );
            }
            Err(msg) => {
                let _ = writeln!(b, "<p class=\"fail\">not drawn: {}</p>", escape(msg));
            }
        }
        b.push_str("</figure>\n");
    }
    page("flapping_flight: the checks", &b, FILTER_JS)
}

fn chapter_name(ch: u32) -> String {
    if ch == 0 {
        "Other".into()
    } else {
        format!("Chapter {ch}")
    }
}

fn row(
    b: &mut String,
    e: &Evidence,
    written: &BTreeMap<&str, bool>,
    coverage_rows: &BTreeMap<String, String>,
    sweep_plots: &BTreeMap<String, String>,
) {
    let v = e.verdict();
    let class = outcome_class(v);
    let id = escape(&e.id);
    let measured: Vec<String> = e
        .figures
        .iter()
        .filter(|f| !f.detail)
        .map(|f| escape(&super::measured_text(f)))
        .collect();
    let bounds: Vec<String> = e
        .requirements
        .iter()
        .map(|r| {
            let o = r.outcome();
            let mut s = format!(
                "<span class=\"{}\">{}</span> ({}) {} <span class=\"small\">({})</span>",
                outcome_class(o),
                o.label().to_lowercase(),
                r.kind.label(),
                escape(&r.bound),
                escape(&r.source)
            );
            if let Some(m) = r.margin() {
                let _ = write!(s, "; margin {}", escape(&round_sig(m, 3, 0.0)));
            }
            match &r.error {
                Some((err, how)) => {
                    let _ = write!(
                        s,
                        "; error {} <span class=\"small\">({})</span>",
                        escape(&round_sig(*err, 2, 0.0)),
                        escape(how)
                    );
                }
                None if r.margin().is_some() => s.push_str("; no error estimate"),
                None => {}
            }
            if let Some(why) = &r.not_established {
                let _ = write!(s, "<br>not established: {}", escape(why));
            }
            s
        })
        .collect();
    let mut links = Vec::new();
    if let Some(x) = &e.erratum {
        let x = escape(x);
        links.push(format!("<a href=\"errata.html#{x}\">erratum {x}</a>"));
    }
    if let Some(n) = numbered(&e.id, "eq-") {
        match coverage_rows.get(&n) {
            Some(row) => links.push(format!(
                "<a href=\"coverage.html#{}\">eq. ({})</a>",
                escape(row),
                escape(&n)
            )),
            None => links.push(format!("eq. ({})", escape(&n))),
        }
    }
    if let Some(n) = numbered(&e.id, "fig-")
        && written.get(n.as_str()) == Some(&true)
    {
        let n = escape(&n);
        links.push(format!("<a href=\"figures/{n}.html\">figure {n}</a>"));
    }
    if let Some(path) = sweep_plots.get(&e.id) {
        links.push(format!("<a href=\"{}\">log–log sweep</a>", escape(path)));
    }
    let mut claim = escape(&e.claim);
    if let Some(r) = &e.reading {
        let _ = write!(
            claim,
            "<br><span class=\"small\">reading: {}</span>",
            escape(r)
        );
    }
    let _ = writeln!(
        b,
        "<tr id=\"{id}\" data-outcome=\"{class}\"><td><code>{id}</code></td>\
<td class=\"{class}\">{}</td><td>{}</td><td>{claim}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        v.label().to_lowercase(),
        e.kind_of_record().label(),
        measured.join("<br>"),
        bounds.join("<br>"),
        links.join("<br>")
    );
}

/// Inline markdown: `code`, **bold**; everything else escaped.
fn inline(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in s.split('`').enumerate() {
        if k % 2 == 1 {
            let _ = write!(out, "<code>{}</code>", escape(part));
        } else {
            for (j, p) in part.split("**").enumerate() {
                if j % 2 == 1 {
                    let _ = write!(out, "<strong>{}</strong>", escape(p));
                } else {
                    out.push_str(&escape(p));
                }
            }
        }
    }
    out
}

/// A heading's `id`: an erratum `E5 — …` → `E5`; otherwise its words, lowercased,
/// joined by `-`, with a numeric suffix if the id was already used.
fn heading_id(text: &str, used: &mut BTreeMap<String, usize>) -> String {
    let first = text.split_whitespace().next().unwrap_or("");
    let base = if first.len() > 1
        && first.starts_with('E')
        && first[1..].chars().all(|c| c.is_ascii_digit())
    {
        first.to_string()
    } else {
        let slug: String = text
            .chars()
            .map(|c| {
                if c.is_alphanumeric() {
                    c.to_ascii_lowercase()
                } else {
                    '-'
                }
            })
            .collect();
        let slug: Vec<&str> = slug.split('-').filter(|w| !w.is_empty()).collect();
        let s = slug.join("-");
        if s.is_empty() { "section".into() } else { s }
    };
    unique(base, used)
}

/// `base`, or `base-N` if it was already used.
fn unique(base: String, used: &mut BTreeMap<String, usize>) -> String {
    let n = used.entry(base.clone()).or_insert(0);
    *n += 1;
    if *n == 1 { base } else { format!("{base}-{n}") }
}

/// A table row's cells: split at each `|` outside a `code` span (`|x − x̄|` stays whole).
fn cells(line: &str) -> Vec<&str> {
    let t = line.trim().trim_start_matches('|');
    let t = t.strip_suffix('|').unwrap_or(t);
    let mut out = Vec::new();
    let (mut start, mut code) = (0, false);
    for (k, c) in t.char_indices() {
        match c {
            '`' => code = !code,
            '|' if !code => {
                out.push(t[start..k].trim());
                start = k + 1;
            }
            _ => {}
        }
    }
    out.push(t[start..].trim());
    out
}

/// Minimal markdown → HTML: `#` headings (with ids, see `heading_id`), `|` tables
/// (a row whose first cell is a row label such as `R1-01` gets it as its `id`), `-`
/// lists (nested items flattened), paragraphs, `code` and **bold**. Returns the body
/// and, for each `(N.M)` named in a table row's second cell, the id of its first row.
pub fn markdown(md: &str) -> (String, BTreeMap<String, String>) {
    let mut out = String::new();
    let mut rows = BTreeMap::new();
    let mut used = BTreeMap::new();
    let mut para: Vec<&str> = Vec::new();
    let mut in_list = false;
    let mut in_table = false;
    let flush_para = |out: &mut String, para: &mut Vec<&str>| {
        if !para.is_empty() {
            let _ = writeln!(out, "<p>{}</p>", inline(&para.join(" ")));
            para.clear();
        }
    };
    for line in md.lines() {
        let t = line.trim();
        // A line that is one HTML comment (errata.md's `<!-- fig: … -->` tags, read by
        // tests/errata_figures.rs) renders to nothing, as in Markdown.
        if t.starts_with("<!--") && t.ends_with("-->") {
            continue;
        }
        let is_item = t.starts_with("- ") || t.starts_with("* ");
        let is_table = t.starts_with('|');
        // A list item's continuation: an indented line inside a list.
        if in_list && !is_item && !t.is_empty() && line.starts_with(' ') {
            let _ = write!(out, " {}", inline(t));
            continue;
        }
        if in_list && !is_item {
            out.push_str("</li>\n</ul>\n");
            in_list = false;
        }
        if in_table && !is_table {
            out.push_str("</table>\n");
            in_table = false;
        }
        if t.is_empty() {
            flush_para(&mut out, &mut para);
        } else if let Some(level) = t
            .split_once(' ')
            .filter(|(h, _)| !h.is_empty() && h.len() <= 6 && h.chars().all(|c| c == '#'))
            .map(|(h, rest)| (h.len(), rest))
        {
            flush_para(&mut out, &mut para);
            let (n, text) = level;
            let id = heading_id(text, &mut used);
            let _ = writeln!(out, "<h{n} id=\"{}\">{}</h{n}>", escape(&id), inline(text));
        } else if is_item {
            flush_para(&mut out, &mut para);
            if in_list {
                out.push_str("</li>\n");
            } else {
                out.push_str("<ul>\n");
                in_list = true;
            }
            let _ = write!(out, "<li>{}", inline(&t[2..]));
        } else if is_table {
            flush_para(&mut out, &mut para);
            let c = cells(t);
            if c.iter()
                .all(|x| !x.is_empty() && x.chars().all(|ch| matches!(ch, '-' | ':')))
            {
                continue;
            }
            if !in_table {
                out.push_str("<table>\n<tr>");
                for x in &c {
                    let _ = write!(out, "<th>{}</th>", inline(x));
                }
                out.push_str("</tr>\n");
                in_table = true;
                continue;
            }
            let label = c.first().copied().unwrap_or("");
            let is_label = !label.is_empty()
                && label
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '.');
            if is_label {
                let id = unique(label.to_string(), &mut used);
                let _ = write!(out, "<tr id=\"{}\">", escape(&id));
                if let Some(where_) = c.get(1) {
                    for n in equation_numbers(where_) {
                        rows.entry(n).or_insert_with(|| id.clone());
                    }
                }
            } else {
                out.push_str("<tr>");
            }
            for x in &c {
                let _ = write!(out, "<td>{}</td>", inline(x));
            }
            out.push_str("</tr>\n");
        } else {
            para.push(t);
        }
    }
    flush_para(&mut out, &mut para);
    if in_list {
        out.push_str("</li>\n</ul>\n");
    }
    if in_table {
        out.push_str("</table>\n");
    }
    (out, rows)
}

/// Every `(N.M)` in a text (`eq. (5.19) and (5.24)` → `5.19`, `5.24`).
fn equation_numbers(s: &str) -> Vec<String> {
    let mut v = Vec::new();
    for part in s.split('(').skip(1) {
        if let Some((n, _)) = part.split_once(')')
            && n.contains('.')
            && n.chars().all(|c| c.is_ascii_digit() || c == '.')
            && n.chars().next().is_some_and(|c| c.is_ascii_digit())
        {
            v.push(n.to_string());
        }
    }
    v
}

/// `errata.html`.
pub fn errata() -> String {
    let (body, _) = markdown(ERRATA_MD);
    page("flapping_flight: errata", &body, "")
}

/// `coverage.html`, and the equation number → row id map for [`index`].
pub fn coverage() -> (String, BTreeMap<String, String>) {
    let (body, rows) = markdown(COVERAGE_MD);
    (page("flapping_flight: coverage", &body, ""), rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chapters_from_ids() {
        assert_eq!(chapter("ex-4.1/solution"), 4);
        assert_eq!(chapter("thm-4.4.2/steady-state/ex-4.4.1"), 4);
        assert_eq!(chapter("brockett/certificate"), 4);
        assert_eq!(chapter("eq-3.17/pitch"), 3);
        assert_eq!(chapter("sec-1.2/accelerations"), 1);
        assert_eq!(chapter("fig-5.5/hover-orbit"), 5);
        assert_eq!(numbered("eq-5.18/five-dof", "eq-").as_deref(), Some("5.18"));
        assert_eq!(numbered("fig-5.5/x", "fig-").as_deref(), Some("5.5"));
        assert_eq!(numbered("ex-4.1", "eq-"), None);
    }

    #[test]
    fn comment_lines_render_to_nothing() {
        let (html, _) =
            markdown("- **Evidence:** a figure 0.5\n  <!-- fig: a/b / c = 0.5 ±0.05 -->\n\ntext");
        assert!(!html.contains("fig:"), "{html}");
        assert!(
            html.contains("a figure 0.5") && html.contains("<p>text</p>"),
            "{html}"
        );
    }

    #[test]
    fn markdown_is_escaped_and_errata_have_ids() {
        let (h, _) = markdown("## E5 — a <b> & `x<y`\n| a | b |\n|---|---|\n| R1 | (5.2) <i> |\n");
        assert!(h.contains("id=\"E5\""));
        assert!(h.contains("&lt;b&gt; &amp; <code>x&lt;y</code>"));
        assert!(h.contains("<tr id=\"R1\">"));
        assert!(h.contains("&lt;i&gt;"));
        assert!(!h.contains("<b>") && !h.contains("<i>"));
        assert_eq!(
            equation_numbers("§5.1 (5.19) and (5.24), (a)"),
            ["5.19", "5.24"]
        );
    }
}
