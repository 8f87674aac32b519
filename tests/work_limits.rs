//! Work limits (issue #10): a call whose work would be unbounded — a tiny period, a
//! long horizon, a time origin where the period is below f64's resolution — is a
//! typed error before any step is taken, naming the limit to raise.

use flapping_flight::NumericsError;
use flapping_flight::model::catalogue::Ex41;
use flapping_flight::numerics::integrate::{
    DEFAULT_MAX_SWITCHES, IntegratorOptions, Schedule, flow, flow_with_sensitivity,
};
use nalgebra::Vector1;

#[test]
fn too_many_switches_is_a_work_limit_error_before_any_step() {
    let f = Ex41::new(1.0, 1e-12).unwrap();
    let s = Schedule::of(&f).unwrap();
    let o = IntegratorOptions::default();
    let x0 = Vector1::new(1.0);
    // 1e12 periods: refused at once, with the limit's name in the message.
    let e = flow(&f, &s, 0.0, &x0, 1.0, &o).unwrap_err();
    assert!(
        matches!(e, NumericsError::WorkLimit { allowed, .. } if allowed == DEFAULT_MAX_SWITCHES as f64),
        "{e:?}"
    );
    assert!(e.to_string().contains("max_switches"), "{e}");
    assert!(flow_with_sensitivity(&f, &s, 0.0, &x0, 1.0, &o).is_err());
    // The limit is an option: a small one refuses what the default allows.
    let f = Ex41::new(1.0, 1e-2).unwrap();
    let s = Schedule::of(&f).unwrap();
    assert!(flow(&f, &s, 0.0, &x0, 1.0, &o).is_ok());
    let small = IntegratorOptions {
        max_switches: 10,
        ..o
    };
    assert!(matches!(
        flow(&f, &s, 0.0, &x0, 1.0, &small),
        Err(NumericsError::WorkLimit { .. })
    ));
    let zero = IntegratorOptions {
        max_switches: 0,
        ..o
    };
    assert!(zero.validate().is_err());
}

#[test]
fn a_period_below_the_resolution_of_time_is_refused_not_looped_on() {
    // At t = 1e20 a period of 1 is below one ulp of t: the stepping could not advance.
    let f = Ex41::new(1.0, 1.0).unwrap();
    let s = Schedule::of(&f).unwrap();
    let o = IntegratorOptions::default();
    let e = flow(&f, &s, 1e20, &Vector1::new(1.0), 1e20 + 1e6, &o).unwrap_err();
    assert!(
        matches!(
            e,
            NumericsError::InvalidArgument {
                name: "switching period",
                ..
            }
        ),
        "{e:?}"
    );
}

#[test]
fn eigenvalues_and_singular_values_have_an_iteration_budget() {
    use flapping_flight::numerics::linalg::{eigenvalues_dyn, singular_values};
    use nalgebra::DMatrix;
    // Found by fuzzing: a finite 3×3 on which nalgebra's `complex_eigenvalues()`
    // (an unbounded QR iteration) never returns. The budgeted one returns an error.
    let m = DMatrix::from_row_slice(
        3,
        3,
        &[-1.0, 1e-160, -1.0, 1.7e308, 1e160, 0.5, 0.5, -1.7e308, 0.0],
    );
    assert!(matches!(
        eigenvalues_dyn(&m),
        Err(NumericsError::NotConverged { .. })
    ));
    let mut nan = DMatrix::<f64>::identity(3, 3);
    nan[(1, 2)] = f64::NAN;
    assert!(eigenvalues_dyn(&nan).is_err());
    assert!(singular_values(&nan).is_err());
    // Ordinary input is unaffected.
    let ev = eigenvalues_dyn(&DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, 0.0])).unwrap();
    assert!(
        ev.iter()
            .all(|l| l.re.abs() < 1e-15 && (l.im.abs() - 1.0).abs() < 1e-15)
    );
}
