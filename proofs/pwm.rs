//! **§5.4.2, the PWM-driven 1-DOF wing**: the actuator (5.45)–(5.46) under the PWM
//! voltage (5.48); its periodic stroke by closed form, shooting and the Fourier series of
//! Table 5.1/(5.51) (corrected: erratum E13); the empirical map (5.52) against the print
//! (erratum E14); hover with PWM inputs held over each wingbeat (5.53) on the exact
//! model with actuator dynamics.

mod common;
use flapping_flight::mfi::map::SEED;
use flapping_flight::mfi::pwm::{PwmInsect, fit_pwm_map, jacobian_at_v0};
use flapping_flight::theorems::pwm;

#[test]
fn pwm_wing_claims_hold_or_are_errata() {
    let records = pwm::checks().expect("checks run");
    common::assert_and_snapshot("pwm", &records);
}

#[test]
fn pwm_map_golden_to_three_digits() {
    // The fitted W of (5.52) and the exact Jacobian at v₀, in f₀ = mg and τ₀ = mg r̂₂R.
    let ins = PwmInsect::blowfly().unwrap();
    let norm = |w: &nalgebra::SMatrix<f64, 6, 6>| {
        nalgebra::SMatrix::<f64, 6, 6>::from_fn(|i, j| {
            w[(i, j)]
                / if i < 3 {
                    ins.morphology.f0()
                } else {
                    ins.tau0()
                }
        })
    };
    let fit = fit_pwm_map(&ins, 200, SEED).unwrap();
    common::snapshot_matrix("eq_5_52_fitted_w", &norm(&fit.w), 1e-4);
    common::snapshot_matrix(
        "eq_5_52_jacobian_at_v0",
        &norm(&jacobian_at_v0(&ins).unwrap()),
        1e-4,
    );
}
