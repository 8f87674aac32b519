//! Shared by every proof target: assert each verdict, then snapshot the rounded records.

use flapping_flight::evidence::{Evidence, Verdict};

/// Significant digits in goldens: stable across platforms (integrator errors are
/// ~1e-10 relative) yet enough to see a changed figure.
pub const GOLDEN_DIGITS: usize = 3;

/// The ids `docs/inconclusive.md` lists as known-inconclusive (its table's first column).
#[allow(dead_code)] // used by assert_and_snapshot and proofs/records.rs
pub fn known_inconclusive() -> Vec<String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/inconclusive.md");
    let text = std::fs::read_to_string(path).expect("docs/inconclusive.md");
    text.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_string)
        .collect()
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
        .filter(|e| match e.verdict() {
            Verdict::Pass => known.contains(&e.id),
            Verdict::Inconclusive => !known.contains(&e.id),
            Verdict::Fail => true,
        })
        .map(|e| flapping_flight::report::table(std::slice::from_ref(e)))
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
