//! Example 4.3.3 (PWM on `x' = u`, `y' = u³`): the averaged field, stabilization and
//! the zero-order-hold figure eight.

use super::super::generic::{order_evidence, require_order, with_sweep_figures};
use super::continuous::{CHUNKS, ex_4_3_3_continuous_checks, switched_run};
use super::phi_inverse::ex_4_3_3_phi_inverse;
use crate::averaging::{Averaged, Trajectory};
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::VectorField;
use crate::model::catalogue::{Ex433Law, Ex433Tracking, Ex433TrackingAveraged, ex_4_3_3};
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::integrate::{IntegratorOptions, Schedule, sample};
use nalgebra::Vector2;

/// Example 4.3.3, every record: [`ex_4_3_3_averaging_checks`], [`ex_4_3_3_phi_inverse`],
/// [`ex_4_3_3_continuous_checks`].
pub fn ex_4_3_3_checks() -> Result<Vec<Evidence>, Error> {
    let mut out = ex_4_3_3_averaging_checks()?;
    out.push(ex_4_3_3_phi_inverse()?);
    out.extend(ex_4_3_3_continuous_checks()?);
    Ok(out)
}

/// Example 4.3.3: PWM stabilization of `x' = u`, `y' = u³` and figure-eight tracking.
pub fn ex_4_3_3_averaging_checks() -> Result<Vec<Evidence>, Error> {
    let mut out = Vec::new();
    // The averaged field of the PWM closed loop is (−x, −y) (4.24)–(4.25).
    let avg = Averaged::new(ex_4_3_3(0.05)?)?;
    let mut worst = 0.0f64;
    for p in [(0.3, -0.2), (-1.0, 0.5), (0.01, 0.02), (0.5, 0.1)] {
        let x = Vector2::new(p.0, p.1);
        worst = worst.max((avg.eval(0.0, &x) + x).amax());
    }
    out.push(
        Evidence::new(
            "ex-4.3.3/averaged-field",
            "with (v₁, v₂) = φ⁻¹(−x, −y) the averaged PWM loop is x̄' = −x̄, ȳ' = −ȳ (4.24)–(4.25)",
        )
        .figure_with_floor("max |f̄_quadrature + x|", worst, 1e-12)
        .at_most(
            "agreement to 1e-10",
            "Gauss–Legendre exact on the constant pieces; Newton-polished cubic roots",
            worst,
            1e-10,
        )
        .demonstration()
        .reading("φ⁻¹ picks, of up to three real roots, the one with the smallest max(|v₁|, |v₂|)"),
    );
    // Stabilization: exact vs averaged from (0.5, 0.5) over [0, 8].
    let sweep = Sweep::dyadic(3, 9)?;
    let o = IntegratorOptions::default();
    let x0 = Vector2::new(0.5, 0.5);
    let (mut errs, mut finals) = (Vec::new(), Vec::new());
    let (mut switched_change, mut crossings, mut slides) = (0.0f64, 0u64, 0u64);
    for &t in sweep.values() {
        let f = ex_4_3_3(t)?;
        let times = sample_times(8.0, t, 32, 2000)?;
        let xs = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &o)?;
        let (sup, _) = sup_distance(&times, &xs, &times, |a, s| (a - x0 * (-s).exp()).norm());
        errs.push(sup);
        finals.push(xs.last().map(|x| x.norm()).unwrap_or(f64::NAN));
        // The feedback jumps on y = x³ and y = 4x³ (E15), and Dop853 steps across them:
        // the event-located run says how many crossings there are and what stepping
        // across them costs.
        let (xe, st) = switched_run(t, Ex433Law::Stabilize, &x0, &times, CHUNKS, 1.0)?;
        let (sup_e, _) = sup_distance(&times, &xe, &times, |a, s| (a - x0 * (-s).exp()).norm());
        switched_change = switched_change.max((sup_e - sup).abs() / sup);
        crossings += st.crossings;
        slides += st.slides;
    }
    let params = sweep.values().to_vec();
    let fit = fit_power_law(&params, &errs)?;
    let last_norm = finals.iter().copied().fold(0.0, f64::max);
    let e = with_sweep_figures(
        Evidence::new("ex-4.3.3/stabilization", "the PWM feedback (4.26) stabilizes x' = u, y' = u³; exact and averaged solutions differ by O(T)"),
        "T",
        "sup|x−x̄| on [0,8]",
        &params,
        &errs,
        &fit,
    )?
    .figure("max ‖x(8)‖", last_norm)
    .figure_with_floor("crossings of a fold (κ = y/x³ = 1, 4), all T (event-located run)", crossings as f64, 0.0)
    .figure_with_floor("slides along a fold, all T (event-located run)", slides as f64, 0.0)
    .diagnostic("event-located run (numerics::filippov): largest relative change of the sup", switched_change)
    .reading("v = φ⁻¹(−x(t)) evaluated continuously (E15: h is discontinuous on y = x³ and y = 4x³, so Theorem 4.3.1's hypothesis h ∈ C² fails and the O(T) is measured). From (0.5, 0.5) the run starts on the fold κ = y/x³ = 4 and κ then grows in both PWM phases, so it meets no jump after t = 0: this record tests the smooth branch; ex-4.3.3/stabilization-across-folds starts below κ = 1");
    // At every T: ‖x(8)‖ ≤ ‖x̄(8)‖ + (the sup distance measured at that T), i.e. the
    // exact loop has decayed as far as averaging says, not just stayed close.
    let xbar8 = x0.norm() * (-8.0f64).exp();
    let decayed = finals.iter().zip(&errs).all(|(xf, err)| *xf <= xbar8 + err);
    let e = e.require(
        "‖x(8)‖ ≤ ‖x̄(8)‖ + sup|x − x̄| at every T (x̄(8) = 0.5√2 e⁻⁸)",
        "the averaged loop's decay plus the measured averaging error: a triangle inequality, true whenever the sup is measured over [0, 8]",
        decayed,
    )
    .demonstration();
    out.push(require_order(
        e,
        &fit,
        1.0,
        sweep.span(),
        "Theorem 4.3.1, long-horizon bullet",
    ));
    // Tracking the figure eight (4.27).
    let mut terrs = Vec::new();
    for &t in sweep.values() {
        let f = Ex433Tracking::new(t)?;
        let times = sample_times(3.0, t, 32, 2000)?;
        let z0 = Vector2::zeros();
        let xs = f.simulate_sampled(&z0, &times)?;
        let avg = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &o)?;
        let ys: Vec<_> = times.iter().map(|&s| avg.at(s)).collect();
        let (sup, _) = sup_distance(&times, &xs, &ys, |a, b| (a - b).norm());
        terrs.push(sup);
    }
    // Held over a period, v moves x by exactly T·φ(v) = T·V(kT, x(kT)): at the period
    // starts this loop is forward Euler with step T on x̄' = V(t, x̄), whichever preimage
    // φ⁻¹ picks, and within a period x moves by O(T). Euler's convergence (global
    // error O(T) for a Lipschitz field) is what covers it, not Theorem 4.3.1.
    out.push(order_evidence(
        Evidence::new("ex-4.3.3/figure-eight", "tracking (sin 2πt, sin 4πt) with (4.27): the exact loop follows the averaged one within O(T)")
            .reading("v = φ⁻¹(V) updated at each period start and held (zero-order hold); see Ex433Tracking::simulate_sampled. Covered by forward Euler's convergence (at the period starts the loop is Euler's method with step T on x̄' = V(t, x̄)), not by Theorem 4.3.1; the continuous loop is ex-4.3.3/figure-eight-continuous"),
        "T",
        "sup|x−x̄| on [0,3]",
        &params,
        &terrs,
        1.0,
        "forward Euler with step T on the averaged loop: global error O(T), plus O(T) within a period",
    )?);
    Ok(out)
}
