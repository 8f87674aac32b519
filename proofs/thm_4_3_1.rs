//! **Theorem 4.3.1** (averaging for non-affine control systems).
//!
//! For `x' = f(x, u)` (4.11), `u = g(v, t/T)` (4.12), `v = h(x)` (4.15): if the
//! origin of `x̄' = ∫₀¹ f(x̄, g(h(x̄), τ)) dτ` is exponentially stable then
//! `x − x̄ = O(T)` on `[0, ∞)` and the closed loop has a unique, locally
//! exponentially stable `T`-periodic orbit with `‖x_T‖ ≤ kT`.
//!
//! Examples 4.3.1 (sine stroke: orbit `O(T)`), 4.3.2 (sawtooth: orbit zero to
//! integrator accuracy; its sawtooth against the theorem's hypotheses, erratum E29), 4.3.3 (PWM
//! stabilization and figure-eight tracking).

mod common;
use flapping_flight::theorems::thm_4_3_1;

#[test]
fn theorem_4_3_1_holds_on_examples_4_3_1_to_4_3_3() {
    let mut records = thm_4_3_1::ex_4_3_1_checks().expect("4.3.1 runs");
    records.push(thm_4_3_1::ex_4_3_1_linearization().expect("4.3.1's linearization runs"));
    records.push(thm_4_3_1::ex_4_3_1_no_equilibrium().expect("4.3.1's equilibrium check runs"));
    records.extend(thm_4_3_1::ex_4_3_2_checks().expect("4.3.2 runs"));
    records.push(thm_4_3_1::ex_4_3_2_hypotheses().expect("4.3.2's hypotheses check runs"));
    records.extend(thm_4_3_1::ex_4_3_3_checks().expect("4.3.3 runs"));
    records.push(thm_4_3_1::ex_4_3_3_ripple_vs_slope().expect("4.3.3's ripple check runs"));
    common::assert_and_snapshot("thm_4_3_1", &records);
}
