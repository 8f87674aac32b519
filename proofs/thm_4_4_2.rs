//! **Theorem 4.4.2 / Lemma 4.4.1** (two timescales): for `x' = f(x, z)`,
//! `εz' = A_z z + g(x, t)` with `A_z` Hurwitz and `g` `T`-periodic, the fast system
//! has a unique periodic steady state `h_T`; if `x' = f̄_T(x)` has an exponentially
//! stable origin, there is a unique, locally exponentially stable periodic orbit with
//! `‖x_{T,ε}‖ ≤ k(ε + T)`, `‖z − h_T(0, t)‖ ≤ k(ε + T)`, and `≤ kT` when `p̄(0,0) = 0`.
//!
//! Example 4.4.1: `h_T` by shooting, the averaged field (4.44), the orbit bound `kT`
//! uniform in ε, and the exact system (4.42) against each reduced system
//! (4.43)–(4.45) with fitted orders; plus a system with `p̄(0,0) ≠ 0`.

mod common;
use flapping_flight::theorems::thm_4_4_2;

#[test]
fn theorem_4_4_2_and_lemma_4_4_1_hold_on_example_4_4_1() {
    let records = thm_4_4_2::checks().expect("checks run");
    common::assert_and_snapshot("thm_4_4_2", &records);
}
