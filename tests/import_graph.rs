//! The module graph of `src/` has one-way dependencies: no import cycle between files,
//! and the layers of `lib.rs` are only ever used downward (a module may use those
//! listed before it, never after). Parsed from the sources: `crate::…` and `super::…`
//! paths, and a parent module's references to its own children (`child::item`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Top-level modules by layer; an edge must go to a strictly lower layer.
const LAYERS: &[(&str, u32)] = &[
    ("error", 0),
    ("evidence", 0),
    ("json", 0),
    ("output", 1),
    ("numerics", 1),
    ("certified", 1),
    ("model", 2),
    ("averaging", 3),
    ("mfi", 3),
    ("theorems", 4),
    ("atlas", 5),
    ("report", 6),
    ("insect", 7),
    ("guide", 8),
];

fn modules(root: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src is readable") {
            let p = entry.expect("entry").path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let rel = p.strip_prefix(root).expect("under src").with_extension("");
                let mut parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                if parts.last().is_some_and(|l| l == "mod") {
                    parts.pop();
                }
                if parts == ["lib"] || parts == ["main"] {
                    continue;
                }
                let text = std::fs::read_to_string(&p).expect("readable");
                let code: String = text
                    .lines()
                    .map(|l| l.split("//").next().unwrap_or(""))
                    .collect::<Vec<_>>()
                    .join("\n");
                out.insert(parts.join("::"), code);
            }
        }
    }
    out
}

/// The longest module that prefixes `path` (`mfi::control::HoverLoop` → `mfi::control`).
fn resolve(names: &BTreeSet<String>, path: &str) -> Option<String> {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len())
        .rev()
        .map(|i| parts[..i].join("::"))
        .find(|c| names.contains(c))
}

/// Paths after `prefix`, with one level of `{a, b::c}` groups expanded.
fn paths_after(code: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().last();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let head: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
            .collect();
        let head = head.trim_end_matches(':').to_string();
        let after = &rest[head.len()..];
        if let Some(group) = after.strip_prefix("::{") {
            let body = group.split('}').next().unwrap_or("");
            for item in body.split(',') {
                let item = item.trim().split([' ', ':']).next().unwrap_or("");
                if !item.is_empty() && item != "self" {
                    out.push(format!("{head}::{item}"));
                }
            }
        }
        out.push(head);
    }
    out
}

fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    let names: BTreeSet<String> = mods.keys().cloned().collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (m, code) in &mods {
        let mut add = |t: Option<String>| {
            if let Some(t) = t
                && &t != m
                && !m.starts_with(&format!("{t}::"))
            {
                edges.entry(m.clone()).or_default().insert(t);
            }
        };
        for p in paths_after(code, "crate::") {
            add(resolve(&names, &p));
        }
        let parent = m.rsplit_once("::").map(|(a, _)| a).unwrap_or("");
        for p in paths_after(code, "super::") {
            let full = if parent.is_empty() {
                p
            } else {
                format!("{parent}::{p}")
            };
            add(resolve(&names, &full));
        }
        // A parent's references to its children: `child::item`.
        for child in names
            .iter()
            .filter_map(|n| n.strip_prefix(&format!("{m}::")))
        {
            if !child.contains("::") && !paths_after(code, &format!("{child}::")).is_empty() {
                edges
                    .entry(m.clone())
                    .or_default()
                    .insert(format!("{m}::{child}"));
            }
        }
        edges.entry(m.clone()).or_default();
    }
    edges
}

fn cycle_from(
    edges: &BTreeMap<String, BTreeSet<String>>,
    node: &str,
    state: &mut BTreeMap<String, u8>,
    stack: &mut Vec<String>,
) -> Option<Vec<String>> {
    state.insert(node.to_string(), 1);
    stack.push(node.to_string());
    for next in edges.get(node).into_iter().flatten() {
        match state.get(next).copied().unwrap_or(0) {
            1 => {
                let i = stack.iter().position(|s| s == next).unwrap_or(0);
                let mut c = stack[i..].to_vec();
                c.push(next.clone());
                return Some(c);
            }
            0 => {
                if let Some(c) = cycle_from(edges, next, state, stack) {
                    return Some(c);
                }
            }
            _ => {}
        }
    }
    stack.pop();
    state.insert(node.to_string(), 2);
    None
}

#[test]
fn src_has_no_import_cycle() {
    let edges = graph();
    assert!(edges.len() > 40, "parsed only {} modules", edges.len());
    let mut state = BTreeMap::new();
    for node in edges.keys() {
        if state.get(node).copied().unwrap_or(0) == 0 {
            let c = cycle_from(&edges, node, &mut state, &mut Vec::new());
            assert!(
                c.is_none(),
                "import cycle: {}",
                c.unwrap_or_default().join(" → ")
            );
        }
    }
}

#[test]
fn layers_are_used_only_downward() {
    let layer = |m: &str| {
        let top = m.split("::").next().unwrap_or(m);
        LAYERS.iter().find(|(n, _)| *n == top).map(|(_, l)| *l)
    };
    let mut wrong = Vec::new();
    for (from, tos) in graph() {
        let lf = layer(&from).unwrap_or_else(|| panic!("{from} has no layer in LAYERS"));
        for to in tos {
            let same_top = from.split("::").next() == to.split("::").next();
            let lt = layer(&to).unwrap_or_else(|| panic!("{to} has no layer in LAYERS"));
            if !same_top && lt >= lf {
                wrong.push(format!("{from} → {to}"));
            }
        }
    }
    assert!(wrong.is_empty(), "upward or sideways uses: {wrong:?}");
}

#[test]
fn the_parser_sees_a_cycle_when_there_is_one() {
    // The test must be able to fail: a two-module cycle is found.
    let mut edges = BTreeMap::new();
    edges.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    edges.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    let c = cycle_from(&edges, "a", &mut BTreeMap::new(), &mut Vec::new());
    assert_eq!(c, Some(vec!["a".into(), "b".into(), "a".into()]));
    assert_eq!(
        paths_after("use crate::mfi::{control::HoverLoop, map};", "crate::"),
        vec!["mfi::control", "mfi::map", "mfi"]
    );
}
