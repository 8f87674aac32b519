//! **Example 4.1**: `x' = −x + A sin(2πt/T)`, averaged `x̄' = −x̄`.
//!
//! The printed closed-form solution is wrong (E1) and so is the printed bound
//! `|x − x̄| ≤ AT/2π` for `x(0) = x̄(0)` (E3, the corrected bound is `AT/π`);
//! the limit cycle `x_T = A/√(1+ω²) sin(ωt − atan ω)` and `|x_T| ≤ AT/2π` hold.

mod common;
use flapping_flight::theorems::ex_4_1;

#[test]
fn example_4_1_closed_forms_and_bounds() {
    let records = ex_4_1::checks().expect("checks run");
    common::assert_and_snapshot("ex_4_1", &records);
}
