//! **Brockett's necessary condition** [12]: if `x' = f(x, u)`, `f(0,0) = 0`, is
//! stabilizable by continuous static feedback, the image of every neighbourhood of
//! `(0, 0)` contains a neighbourhood of `0`.
//!
//! Certified to fail (a missed point `w`, `|w| = δ`, with a proven lower bound on
//! its distance from the image) for Example 4.3.3's `x' = u, y' = u³` and for the
//! nonholonomic integrator; seen to pass on a fully actuated system.

mod common;
use flapping_flight::theorems::brockett;

#[test]
fn brockett_condition_fails_on_cubic_and_nonholonomic_and_passes_on_fully_actuated() {
    let records = brockett::checks().expect("checks run");
    common::assert_and_snapshot("brockett", &records);
}

#[test]
fn the_certificate_can_fail_a_reachable_point() {
    // (δ, δ³) lies on the image curve of x' = u, y' = u³: no certificate may exist.
    use flapping_flight::model::catalogue::CubicPair;
    let d = 0.05;
    let b = brockett::distance_bounds(
        &CubicPair,
        &nalgebra::Vector2::new(d, d.powi(3)),
        0.1,
        0.1,
        1e-9,
        20_000,
    )
    .unwrap();
    assert!(b.lower <= 0.0 && b.upper < 1e-6, "{b:?}");
}
