//! **Theorem 4.4.1**: for `x' = f(x, y)`, `εy' = A_y y + ε p(x, y)` with `f(0,0) = 0`
//! and `A_x`, `A_y` Hurwitz, the unique equilibrium is `O(ε)` and locally
//! exponentially stable, and it is `(0, 0)` when `p(0, 0) = 0`.

mod common;
use flapping_flight::theorems::thm_4_4_1;

#[test]
fn perturbed_equilibrium_is_order_eps_and_stable() {
    let records = thm_4_4_1::checks().expect("checks run");
    common::assert_and_snapshot("thm_4_4_1", &records);
}
