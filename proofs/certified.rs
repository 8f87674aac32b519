//! **Certified enclosures** (issue #12): computer-assisted proofs, by interval
//! arithmetic, that Examples 4.1, 4.2.1, 4.3.1 and Lemma 4.2.1(iv)'s homogeneous system
//! have, at every `T` of their sweeps, a unique `T`-periodic orbit in an explicit
//! box, of enclosed size, with its multiplier proved inside the unit disk; and that
//! Example 4.3.3's PWM loop contracts to the origin in a homogeneous norm.

mod common;
use flapping_flight::theorems::certified;

#[test]
fn periodic_orbits_are_proved_to_exist_be_unique_and_stable() {
    let records = certified::checks().expect("checks run");
    common::assert_and_snapshot("certified", &records);
}
