//! Shared by every proof target: assert each verdict, then snapshot the rounded records.

use flapping_flight::evidence::Evidence;

/// Significant digits in goldens: stable across platforms (integrator errors are
/// ~1e-10 relative) yet enough to see a changed figure.
pub const GOLDEN_DIGITS: usize = 3;

/// Fails with every failing record printed in full, then compares the goldens.
pub fn assert_and_snapshot(name: &str, records: &[Evidence]) {
    assert!(!records.is_empty(), "{name}: no evidence produced");
    let failing: Vec<String> = records
        .iter()
        .filter(|e| !e.passed())
        .map(|e| flapping_flight::report::table(std::slice::from_ref(e)))
        .collect();
    assert!(
        failing.is_empty(),
        "{name}: failing checks:\n{}",
        failing.join("\n")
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
