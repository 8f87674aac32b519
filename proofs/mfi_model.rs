//! **Chapter 3 and §5.1**: the quasi-steady aerodynamics (3.1)–(3.12), the
//! stroke-plane wrench (3.15)–(3.17), ZYX Euler kinematics (5.2), the mean wrench
//! (5.7), its affine map (5.16) against the printed (5.17), the five controllable
//! degrees of freedom (5.18), and the accelerations of §1.2.

mod common;
use flapping_flight::mfi::{Morphology, map, scenario};
use flapping_flight::theorems::mfi_model;

#[test]
fn flight_model_claims_hold_or_are_errata() {
    let records = mfi_model::checks().expect("checks run");
    common::assert_and_snapshot("mfi_model", &records);
}

#[test]
fn fitted_w_golden_to_three_digits() {
    // W in units of f₀, τ₀, the figure a reviewer compares with (5.17).
    let m = Morphology::blowfly().unwrap();
    let fit = scenario::fitted_map(&m).unwrap();
    common::snapshot_matrix("eq_5_17_fitted_w", &map::normalized(&m, &fit.w), 1e-4);
}

#[test]
fn exact_jacobian_golden_beside_the_fit() {
    // ∂w̄/∂v at v = 0 by central differences: the linear part of the map without the
    // fit's averaging of the nonlinearity over the unit box.
    let m = Morphology::blowfly().unwrap();
    let (_, j) = map::jacobian_at_zero(&m).unwrap();
    common::snapshot_matrix("eq_5_16_jacobian_at_zero", &map::normalized(&m, &j), 1e-4);
}

#[test]
fn the_fit_rejects_a_rank_deficient_design() {
    // Every sample with γ_r = γ_l: the design cannot separate the two columns.
    let m = Morphology::blowfly().unwrap();
    let vs: Vec<_> = map::unit_box_samples(40, 1)
        .unwrap()
        .into_iter()
        .map(|mut v| {
            v[1] = v[0];
            v
        })
        .collect();
    let err = map::fit_map_on(&m, &vs).unwrap_err();
    assert!(err.to_string().contains("singular"), "{err}");
}
