//! The PWM actuator's steady state (Table 5.1, (5.51)) over random waveforms, and bad
//! input to the PWM model (fixed seed, fixed case count).

use flapping_flight::mfi::pwm::{PwmActuator, PwmInsect, PwmParams};
use flapping_flight::model::from_fn::PeriodicFn;
use flapping_flight::numerics::integrate::{IntegratorOptions, Schedule, sample};
use nalgebra::SVector;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(545),
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(16))]

    /// The Fourier steady state satisfies the ODE to truncation accuracy: integrating
    /// (5.45) under the PWM voltage from the series' state at t = 0 tracks the series over
    /// one period within the truncation bounds — the start's error `e₀` (≤ the tail bounds
    /// `b`) propagates as `e^{At}e₀`, so `|x_i − h_{N,i}| ≤ Σ_j |e^{At}|_ij b_j + b_i` — and
    /// the closed form is within `b` of the series everywhere.
    #[test]
    fn fourier_steady_state_solves_the_ode(d in 0.1f64..0.9, nu in -0.3f64..0.3, delta in -0.3f64..0.3) {
        let ins = PwmInsect::blowfly().unwrap();
        let p = PwmParams { duty: d, amplitude: nu, offset: delta };
        let n = 200;
        let (bh, bd) = ins.fourier_tail_bounds(&p, n);
        let act = ins.actuator;
        let t = ins.period();
        let field = PeriodicFn::new(t, move |tt: f64, x: &SVector<f64, 2>| {
            let (a, b) = act.rhs(x[0], x[1], ins.voltage(&p, tt));
            SVector::<f64, 2>::new(a, b)
        }).unwrap().with_breakpoints(&[d]).unwrap();
        let start = ins.fourier(&p, n, 0.0, false);
        let x0 = SVector::<f64, 2>::new(start[0], start[1]);
        let times: Vec<f64> = (0..=50).map(|k| k as f64 / 50.0 * t).collect();
        let xs = sample(&field, &Schedule::of(&field).unwrap(), 0.0, &x0, &times, &IntegratorOptions::default()).unwrap();
        let ss = ins.steady_state(&p).unwrap();
        for (tt, x) in times.iter().zip(&xs) {
            let f = ins.fourier(&p, n, *tt, false);
            let e = act.propagator(*tt).abs();
            // Integrator: rtol 1e-10 of |h| ≤ 2 rad, |ḣ| ≤ 1e3 rad/s, with margin.
            let lim_h = e[(0, 0)] * bh + e[(0, 1)] * bd + bh + 1e-8;
            let lim_d = e[(1, 0)] * bh + e[(1, 1)] * bd + bd + 1e-5;
            prop_assert!((x[0] - f[0]).abs() <= lim_h, "h at {tt}: {} vs {} (bound {lim_h})", x[0], f[0]);
            prop_assert!((x[1] - f[1]).abs() <= lim_d, "ḣ at {tt}: {} vs {} (bound {lim_d})", x[1], f[1]);
            let c = ss.at(*tt);
            prop_assert!((c[0] - f[0]).abs() <= bh && (c[1] - f[1]).abs() <= bd);
        }
    }

    /// Mirror symmetry: the same waveform on both wings gives no lateral force, roll or yaw torque.
    #[test]
    fn symmetric_pwm_gives_no_lateral_force_roll_or_yaw(d in 0.3f64..0.7, nu in -0.2f64..0.2, delta in -0.2f64..0.2) {
        let ins = PwmInsect::blowfly().unwrap();
        let w = ins.normalize(&ins.mean_wrench(&SVector::from([d, d, nu, nu, delta, delta])).unwrap());
        prop_assert!(w[1].abs() <= 1e-12 && w[3].abs() <= 1e-12 && w[5].abs() <= 1e-12, "{w:?}");
    }
}

#[test]
fn pwm_rejects_bad_input_with_typed_errors() {
    let ins = PwmInsect::blowfly().unwrap();
    for (p, field) in [
        (
            PwmParams {
                duty: 0.0,
                ..PwmParams::NOMINAL
            },
            "duty",
        ),
        (
            PwmParams {
                duty: 1.2,
                ..PwmParams::NOMINAL
            },
            "duty",
        ),
        (
            PwmParams {
                duty: f64::NAN,
                ..PwmParams::NOMINAL
            },
            "duty",
        ),
        (
            PwmParams {
                amplitude: -1.0,
                ..PwmParams::NOMINAL
            },
            "amplitude",
        ),
        (
            PwmParams {
                offset: f64::INFINITY,
                ..PwmParams::NOMINAL
            },
            "offset",
        ),
    ] {
        let e = ins.steady_state(&p).unwrap_err();
        assert!(e.to_string().contains(field), "{e} should name {field}");
    }
    let overdamped = PwmActuator {
        q: 0.4,
        ..PwmActuator::blowfly()
    };
    let e = PwmInsect::new(ins.morphology, overdamped).unwrap_err();
    assert!(e.to_string().contains('q'), "{e}");
    let e = PwmInsect::new(
        ins.morphology,
        PwmActuator {
            omega0: -1.0,
            ..PwmActuator::blowfly()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("omega0"), "{e}");
    assert!(
        ins.mean_wrench(&SVector::from([0.5, 1.5, 0.0, 0.0, 0.0, 0.0]))
            .is_err()
    );
}
