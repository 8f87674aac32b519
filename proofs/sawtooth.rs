//! **§5.4.1, the sawtooth wing**: constant-rate strokes (5.32), normal force only
//! (5.33)–(5.35); the mean wrench of (5.36)–(5.37) by quadrature equals the closed
//! form derived in `mfi::sawtooth`; the printed (5.38)–(5.39) are erratum E12.

mod common;
use flapping_flight::theorems::sawtooth;

#[test]
fn sawtooth_mean_wrench_closed_form() {
    let records = sawtooth::checks().expect("checks run");
    common::assert_and_snapshot("sawtooth", &records);
}
