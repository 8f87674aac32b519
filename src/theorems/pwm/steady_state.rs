//! Table 5.1 and (5.51): the PWM actuator's steady state three ways (closed form,
//! shooting, the corrected Fourier series) and the series' convergence orders.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::pwm::{PwmInsect, PwmParams};
use crate::model::from_fn::PeriodicFn;
use crate::numerics::compare::sup_bound;
use crate::numerics::periodic_orbit::{ShootingOptions, find_periodic_orbit};
use crate::theorems::generic::order_evidence;
use nalgebra::SVector;

/// A PWM waveform off the nominal one, to test the series where it has every harmonic.
const TEST: PwmParams = PwmParams {
    duty: 0.4,
    amplitude: 0.1,
    offset: 0.05,
};

/// The steady state of (5.45) under (5.48): closed form, shooting, Fourier series.
pub fn steady_state() -> Result<Vec<Evidence>, Error> {
    let ins = PwmInsect::blowfly()?;
    let p = TEST;
    let ss = ins.steady_state(&p)?;
    let t = ins.period();
    // Shooting on the actuator alone, switching at dT.
    let act = ins.actuator;
    let field = PeriodicFn::new(t, move |tt: f64, x: &SVector<f64, 2>| {
        let (a, b) = act.rhs(x[0], x[1], ins.voltage(&p, tt));
        SVector::<f64, 2>::new(a, b)
    })?
    .with_breakpoints(&[p.duty])?;
    let orbit = find_periodic_orbit(&field, &SVector::zeros(), &ShootingOptions::default())?;
    // tol 1e-12, rtol 1e-12, atol 1e-14.
    let tight = ShootingOptions::default().tighter(100.0);
    let orbit_t = find_periodic_orbit(&field, &SVector::zeros(), &tight)?;
    let scale = ss.x0.abs();
    let shoot_dev = ((orbit.x0 - ss.x0).component_div(&scale)).amax();
    let shoot_err = ((orbit.x0 - orbit_t.x0).component_div(&scale)).amax();
    // The series against the closed form on 1000 points.
    let ns = [5.0, 10.0, 20.0, 40.0, 80.0, 160.0, 320.0];
    // 1000 points plus the switches, where ḣ has its corners.
    let mut grid: Vec<f64> = (0..1000).map(|k| k as f64 / 1000.0 * t).collect();
    grid.extend([0.0, p.duty * t]);
    let (mut eh, mut ed, mut worst_ratio, mut worst_lower) =
        (Vec::new(), Vec::new(), 0.0f64, 0.0f64);
    for n in ns {
        let n = n as usize;
        // The error peaks within ~T/(7N) of a switch: sample ±2T/N around each at T/(64N).
        let mut local = grid.clone();
        for c in [0.0, p.duty * t] {
            local.extend((-128..=128).map(|j| c + j as f64 * t / (64.0 * n as f64)));
        }
        local.sort_by(f64::total_cmp);
        local.dedup();
        let (bh, bd) = ins.fourier_tail_bounds(&p, n);
        // The sup of each component's error as an interval (compare::sup_bound): speeds by a
        // central difference over T·1e-7 of the closed forms, the candidate intervals
        // re-sampled 16-fold.
        let err = |tt: f64, i: usize| (ss.at(tt) - ins.fourier(&p, n, tt, false))[i].abs();
        let dt = t * 1e-7;
        let speed = |tt: f64, i: usize| {
            let d = |s: f64| (ss.at(s) - ins.fourier(&p, n, s, false))[i];
            ((d(tt + dt) - d(tt - dt)) / (2.0 * dt)).abs()
        };
        let mut sups = [0.0f64; 2];
        let mut lows = [0.0f64; 2];
        for i in 0..2 {
            let g: Vec<f64> = local.iter().map(|&tt| err(tt, i)).collect();
            let s: Vec<f64> = local.iter().map(|&tt| speed(tt, i)).collect();
            let b = sup_bound(&local, &g, &s, |k| {
                let (t0, t1) = (local[k], local[k + 1]);
                let ts: Vec<f64> = (0..=16).map(|j| t0 + (t1 - t0) * j as f64 / 16.0).collect();
                let gs = ts.iter().map(|&tt| err(tt, i)).collect();
                let sp = ts.iter().map(|&tt| speed(tt, i)).collect();
                Ok::<_, Error>((ts, gs, sp))
            })?;
            sups[i] = b.upper;
            lows[i] = b.lower;
        }
        worst_ratio = worst_ratio.max(sups[0] / bh).max(sups[1] / bd);
        worst_lower = worst_lower.max(lows[0] / bh).max(lows[1] / bd);
        eh.push(lows[0]);
        ed.push(lows[1]);
    }
    let printed = |n: usize| {
        grid.iter()
            .map(|&tt| (ss.at(tt)[1] - ins.fourier(&p, n, tt, true)[1]).abs())
            .fold(0.0, f64::max)
    };
    let (printed_dev, printed_40) = (printed(320), printed(40));
    let peak_rate = grid
        .iter()
        .map(|&tt| ss.at(tt)[1].abs())
        .fold(0.0, f64::max);
    // (5.45) as printed drives φ̈ with K·V: its DC gain is K/ω₀², (5.46)'s is K.
    let dc_printed = act.gain / act.omega0.powi(2);
    let dc_transfer = act.transfer(0.0).re;
    let e = Evidence::new(
        "table-5.1/steady-state",
        "the periodic stroke under the PWM voltage (5.48): closed form (piecewise exponentials), shooting and the Fourier series of Table 5.1/(5.51) agree; the series converges as N⁻² for h and N⁻¹ for ḣ",
    )
    .figure("duty d, ν, δ of the test waveform", p.duty)
    .figure("closed form vs shooting, max relative deviation", shoot_dev)
    .figure("max Floquet multiplier of the actuator alone", orbit.spectral_radius())
    .figure("printed ḣ column (ω₀ for nω₀), N = 320: max |ḣ error| / max |ḣ|", printed_dev / peak_rate)
    .figure("DC gain of (5.45) as printed, rad/V", dc_printed)
    .figure("DC gain of F(s) (5.46) and Table 5.1, rad/V", dc_transfer)
    .at_most("closed form = shooting to 1e-8", "shooting tol 1e-10, integrator rtol 1e-10", shoot_dev, 1e-8)
    .error(shoot_err, "shooting again at tol and rtol 1e-12: the relative change of the fixed point")
    .figure("max series error / tail bound over N (the sup's upper end)", worst_ratio)
    .at_most(
        "series error within the tail bound for every N (the sup's upper end)",
        "|aₙ||F(jnω₀)| ≤ 4V_aK/(πn(n² − 1)), summed exactly",
        worst_ratio,
        1.0,
    )
    .error(worst_ratio - worst_lower, "the sup's interval (compare::sup_bound): upper end minus the refined sampled maximum, over the bound")
    .require(
        "printed ḣ: error above the tail bound and not shrinking from N = 40 to 320",
        "a truncation error falls 8× over that range: an erratum must be seen (E13)",
        printed_dev > ins.fourier_tail_bounds(&p, 320).1 && printed_dev > 0.5 * printed_40,
    )
    .demonstration()
    .within(
        "DC gains differ by ω₀²",
        "(5.45) vs (5.46): an erratum must be seen (E13)", dc_transfer / dc_printed, act.omega0.powi(2), 1e-6 * act.omega0.powi(2))
    .demonstration();
    let main = e.erratum("E13").reading(
        "(5.45) read with Kω₀²V (the transfer function (5.46) and Table 5.1 agree on DC gain K); aₙ = 4V_a sin(πdn)/(πn) is a signed amplitude; K = 1 rad/V, V₀ sets a 120° stroke",
    );
    let series = |id: &str, claim: &str, what: &str, vals: &[f64], p: f64, src: &str| {
        order_evidence(Evidence::new(id, claim), "N", what, &ns, vals, p, src)
    };
    Ok(vec![
        main,
        series(
            "table-5.1/series-order-h",
            "the series (5.51) for h converges as N⁻² (coefficients fall as n⁻³)",
            "sup|h − h_N|",
            &eh,
            -2.0,
            "coefficients ~ n⁻³: tail ~ N⁻²",
        )?,
        series(
            "table-5.1/series-order-hdot",
            "the corrected series for ḣ converges as N⁻¹ (coefficients fall as n⁻²)",
            "sup|ḣ − ḣ_N|",
            &ed,
            -1.0,
            "coefficients ~ n⁻²: tail ~ N⁻¹",
        )?,
    ])
}
