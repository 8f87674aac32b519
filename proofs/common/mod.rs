//! Shared by every proof target: assert each verdict, then snapshot the rounded records.

use flapping_flight::evidence::{Evidence, Verdict};

/// Significant digits in goldens: stable across platforms (integrator errors are
/// ~1e-10 relative) yet enough to see a changed figure.
pub const GOLDEN_DIGITS: usize = 3;

/// What `docs/inconclusive.md` lists: each known-inconclusive record id (a `## `id``
/// heading) with the bound texts of its inconclusive requirements (the `- ` bullets).
#[allow(dead_code)] // used by assert_and_snapshot and proofs/records.rs
pub fn known_inconclusive() -> Vec<(String, Vec<String>)> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/inconclusive.md");
    let text = std::fs::read_to_string(path).expect("docs/inconclusive.md");
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for line in text.lines() {
        if let Some(id) = line.strip_prefix("## `").and_then(|l| l.split('`').next()) {
            out.push((id.to_string(), Vec::new()));
        } else if let (Some(bound), Some(last)) = (line.strip_prefix("- "), out.last_mut()) {
            last.1.push(bound.trim().to_string());
        }
    }
    out
}

/// Whether `e`'s verdict is what docs/inconclusive.md says: `Ok` for a pass that is not
/// listed, or an inconclusive record whose inconclusive requirements are exactly the
/// listed ones; `Err` with the reason otherwise (a fail always).
#[allow(dead_code)]
pub fn verdict_as_documented(e: &Evidence, known: &[(String, Vec<String>)]) -> Result<(), String> {
    let listed = known.iter().find(|(id, _)| *id == e.id);
    match (e.verdict(), listed) {
        (Verdict::Pass, None) => Ok(()),
        (Verdict::Pass, Some(_)) => Err(format!(
            "{} passes but docs/inconclusive.md lists it: take its section out",
            e.id
        )),
        (Verdict::Inconclusive, None) => Err(format!(
            "{} is inconclusive and docs/inconclusive.md does not list it",
            e.id
        )),
        (Verdict::Inconclusive, Some((_, bounds))) => {
            let mut got: Vec<String> = e
                .requirements
                .iter()
                .filter(|r| r.outcome() == Verdict::Inconclusive)
                .map(|r| r.bound.clone())
                .collect();
            let mut want = bounds.clone();
            got.sort();
            want.sort();
            if got == want {
                Ok(())
            } else {
                Err(format!(
                    "{}: inconclusive requirements {got:?}, docs/inconclusive.md lists {want:?}",
                    e.id
                ))
            }
        }
        (Verdict::Fail, _) => Err(format!("{} fails", e.id)),
    }
}

/// Fails with every failing record printed in full (and every inconclusive one that
/// docs/inconclusive.md does not list, or listed one that is not inconclusive), then
/// compares the goldens.
#[allow(dead_code)] // not used by proofs/records.rs
pub fn assert_and_snapshot(name: &str, records: &[Evidence]) {
    assert!(!records.is_empty(), "{name}: no evidence produced");
    let known = known_inconclusive();
    let bad: Vec<String> = records
        .iter()
        .filter_map(|e| {
            verdict_as_documented(e, &known).err().map(|why| {
                format!(
                    "{why}\n{}",
                    flapping_flight::report::table(std::slice::from_ref(e))
                )
            })
        })
        .collect();
    assert!(
        bad.is_empty(),
        "{name}: failing, unlisted inconclusive, or listed-but-passing checks (docs/inconclusive.md):\n{}",
        bad.join("\n")
    );
    let rounded: Vec<_> = records.iter().map(|e| e.rounded(GOLDEN_DIGITS)).collect();
    insta::with_settings!({
        snapshot_path => "../../golden",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        insta::assert_yaml_snapshot!(name, rounded);
    });
}

/// The record with this id (panics with the known ids if absent).
#[allow(dead_code)] // used by some proof targets, not all
pub fn find<'a>(records: &'a [Evidence], id: &str) -> &'a Evidence {
    records.iter().find(|e| e.id == id).unwrap_or_else(|| {
        let ids: Vec<_> = records.iter().map(|e| e.id.as_str()).collect();
        panic!("no record `{id}`; have {ids:?}")
    })
}

/// Snapshots a matrix rounded to `GOLDEN_DIGITS`, entries below `floor` shown as `< floor`.
#[allow(dead_code)] // used by some proof targets, not all
pub fn snapshot_matrix<const R: usize, const C: usize>(
    name: &str,
    m: &nalgebra::SMatrix<f64, R, C>,
    floor: f64,
) {
    let rows: Vec<Vec<String>> = (0..R)
        .map(|i| {
            (0..C)
                .map(|j| flapping_flight::evidence::round_sig(m[(i, j)], GOLDEN_DIGITS, floor))
                .collect()
        })
        .collect();
    insta::with_settings!({
        snapshot_path => "../../golden",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        insta::assert_yaml_snapshot!(name, rows);
    });
}
