//! **Example 4.4.2 / Table 4.1**: scaling of ripple, responsiveness, input
//! amplification and forcing period with `Q`, `ω₀`, `k`, `m` for a resonant
//! second-order actuator. Every exponent is fitted on the periodic orbit and held
//! to the table within 0.05; the input column is erratum E5.

mod common;
use flapping_flight::theorems::ex_4_4_2;

#[test]
fn table_4_1_exponents_match_measurement() {
    let records = ex_4_4_2::checks().expect("checks run");
    common::assert_and_snapshot("ex_4_4_2", &records);
}

#[test]
fn resonant_input_gain_equals_damping() {
    use flapping_flight::model::catalogue::Ex442;
    for (m, b, k) in [(1.0, 2.0, 2500.0), (0.3, 0.7, 90.0), (5.0, 0.1, 1.0)] {
        let f = Ex442::at_resonance(m, b, k).unwrap();
        approx::assert_relative_eq!(f.input_gain(), b, max_relative = 1e-12);
    }
}
