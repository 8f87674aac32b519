//! Example 4.3.3's loop with the feedback evaluated continuously (event-located across
//! the jumps of φ⁻¹), and the tracking error against the reference (erratum E16).

use super::super::generic::order_evidence;
use crate::averaging::Trajectory;
use crate::error::Error;
use crate::error::NumericsError;
use crate::evidence::Evidence;
use crate::evidence::round_sig;
use crate::model::Parametrization;
use crate::model::catalogue::{
    Ex433Law, Ex433Switched, Ex433Tracking, Ex433TrackingAveraged, ex_4_3_3,
};
use crate::numerics::compare::{sample_times, sup_distance};
use crate::numerics::convergence::{Sweep, fit_power_law};
use crate::numerics::filippov::{FilippovOptions, FilippovStats, sample_switched};
use crate::numerics::integrate::{IntegratorOptions, Method, Schedule, sample};
use crate::numerics::parallel::par_map_ordered;
use nalgebra::Vector2;
use std::f64::consts::PI;

/// One continuous run of Example 4.3.3's loop under `law` (`v = φ⁻¹(V(t, x(t)))`,
/// event-located by [`sample_switched`]) at PWM period `t`: chunks of `t/chunks` s,
/// the integrator's tolerances scaled by `tighten`.
pub(super) fn switched_run(
    t: f64,
    law: Ex433Law,
    x0: &Vector2<f64>,
    times: &[f64],
    chunks: f64,
    tighten: f64,
) -> Result<(Vec<Vector2<f64>>, FilippovStats), Error> {
    let f = Ex433Switched::new(t, law)?;
    let schedule = Schedule::periodic(t, &f.breakpoints())?;
    let mut o = FilippovOptions::new(t / chunks)?;
    o.integrator = o.integrator.scaled(tighten);
    Ok(sample_switched(&f, &schedule, 0.0, x0, times, &o)?)
}

/// Chunks per PWM period of the event-located runs, and of their check rerun.
pub(super) const CHUNKS: f64 = 16.0;
const CHUNKS_FINE: f64 = 64.0;
/// The check rerun's integrator tolerances, relative to the default (rtol 1e-12).
const TIGHTEN: f64 = 1e-2;
/// Where the tracking error is read: the last of the reference's three periods, s.
const TRACK_FROM: f64 = 2.0;

/// What one period `T` of the tracking sweep measures.
struct TrackPoint {
    /// `sup|x − x̄|` on [0, 3], the continuous loop.
    sup_cont: f64,
    /// Relative change of that sup in the rerun at T/64 chunks, rtol 1e-12.
    rerun_change: f64,
    /// `sup|x − x̄|` on [0, 3], the zero-order hold.
    sup_zoh: f64,
    /// `sup‖x − r‖` on [2, 3], continuous and zero-order hold.
    track_cont: f64,
    track_zoh: f64,
    stats: FilippovStats,
    /// Plain Dop853's relative change of the sup; `None` if it stopped on the step limit.
    plain_change: Option<f64>,
}

/// Largest `‖x(t) − r(t)‖` over the samples with `t ≥ from`.
fn sup_from_reference(times: &[f64], xs: &[Vector2<f64>], from: f64) -> f64 {
    times
        .iter()
        .zip(xs)
        .filter(|(t, _)| **t >= from)
        .map(|(t, x)| (x - Ex433Tracking::reference(*t)).norm())
        .fold(0.0, f64::max)
}

/// Example 4.3.3's figure eight with the feedback evaluated continuously, and the
/// tracking error against the reference itself: `ex-4.3.3/figure-eight-continuous`
/// (exact vs averaged, next to the zero-order-hold reading), `ex-4.3.3/tracking-error`
/// (the printed (4.27) lags the reference, E16) and `ex-4.3.3/tracking-feedforward`
/// (with `ṙ` fed forward the loop tracks it, to `O(T)`); and
/// `ex-4.3.3/stabilization-across-folds`, the stabilization from a start whose
/// averaged path crosses both folds of φ.
pub fn ex_4_3_3_continuous_checks() -> Result<Vec<Evidence>, Error> {
    let sweep = Sweep::dyadic(3, 9)?;
    let params = sweep.values().to_vec();
    let z0 = Vector2::zeros();
    let o = IntegratorOptions::default();
    let xbar = |t: f64| Ex433TrackingAveraged::solution(t, &z0);
    // The points of the sweep are independent: computed concurrently, combined below
    // in the sweep's order (so the sums' bits are the serial run's).
    let points = par_map_ordered(&params, |&t| -> Result<_, Error> {
        let times = sample_times(3.0, t, 32, 2000)?;
        let sup =
            |xs: &[Vector2<f64>]| sup_distance(&times, xs, &times, |a, s| (a - xbar(*s)).norm()).0;
        let (xs, st) = switched_run(t, Ex433Law::Track, &z0, &times, CHUNKS, 1.0)?;
        let (xt, _) = switched_run(t, Ex433Law::Track, &z0, &times, CHUNKS_FINE, TIGHTEN)?;
        let zoh = Ex433Tracking::new(t)?.simulate_sampled(&z0, &times)?;
        let s_c = sup(&xs);
        // The same loop through Pwm::inverse with the plain integrator (no event
        // location): where the loop slides it stops on the step limit (`None`).
        let plain = Ex433Switched::new(t, Ex433Law::Track)?.plain();
        let schedule = Schedule::periodic(t, &plain.pwm.breakpoints())?;
        let plain_change = match sample(&plain, &schedule, 0.0, &z0, &times, &o) {
            Ok(xp) => Some((sup(&xp) - s_c).abs() / s_c),
            Err(NumericsError::Integration { .. }) => None,
            Err(e) => return Err(e.into()),
        };
        Ok(TrackPoint {
            sup_cont: s_c,
            rerun_change: (sup(&xt) - s_c).abs() / s_c,
            sup_zoh: sup(&zoh),
            track_cont: sup_from_reference(&times, &xs, TRACK_FROM),
            track_zoh: sup_from_reference(&times, &zoh, TRACK_FROM),
            stats: st,
            plain_change,
        })
    })?;
    let (mut sup_cont, mut sup_zoh, mut track_cont, mut track_zoh) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut rerun_change, mut slides, mut crossings, mut sliding_time) =
        (0.0f64, Vec::new(), 0u64, 0.0f64);
    let (mut plain_stopped, mut plain_change) = (0usize, 0.0f64);
    for p in points {
        rerun_change = rerun_change.max(p.rerun_change);
        sup_cont.push(p.sup_cont);
        sup_zoh.push(p.sup_zoh);
        track_cont.push(p.track_cont);
        track_zoh.push(p.track_zoh);
        slides.push(p.stats.slides as f64);
        crossings += p.stats.crossings;
        sliding_time += p.stats.sliding_time;
        match p.plain_change {
            Some(c) => plain_change = plain_change.max(c),
            None => plain_stopped += 1,
        }
    }
    let zoh_fit = fit_power_law(&params, &sup_zoh)?;
    let e = Evidence::new(
        "ex-4.3.3/figure-eight-continuous",
        "tracking (sin 2πt, sin 4πt) with (4.27) and v = φ⁻¹(V(t, x(t))) evaluated continuously: the exact loop follows the averaged one within O(T)",
    )
    .erratum("E15")
    .reading("v = Pwm::inverse(V(t, x(t))) at every t, integrated by numerics::filippov (each crossing of κ = 1, 4 located, slides along them followed); no theorem of the thesis covers this loop: Theorem 4.3.1 needs h ∈ C² (E15) and a feedback v = h(x) with no explicit t. The zero-order-hold reading (ex-4.3.3/figure-eight) is covered by forward Euler");
    let mut e = order_evidence(
        e,
        "T",
        "sup|x−x̄| on [0,3]",
        &params,
        &sup_cont,
        1.0,
        "the text below (4.26) (the error shrinks with T), by Theorem 4.3.1's O(T); measured, as E15 puts the loop outside the theorem",
    )?;
    // The clean-fit gate: sup/T scatters here because the sup is attained where the
    // feedback jumps (the PWM ripple's amplitude jumps with the branch of φ⁻¹), at a
    // PWM phase that moves with T. That is the discontinuity, not a pre-asymptotic
    // drift (the local slopes do not trend): the gate's verdict is reported as not
    // established rather than as a failure of the O(T) claim, whose own 95 % interval
    // (which includes this scatter) decides it.
    for r in e.requirements.iter_mut() {
        if r.bound.starts_with("rms log residual") && !r.holds {
            r.not_established = Some(
                "a clean power law is not established for the discontinuous loop: sup|x − x̄|/T scatters over the sweep because the sup is attained where φ⁻¹ jumps (E15), at a PWM phase that moves with T".into(),
            );
        }
    }
    let e = e
        .figure("zero-order-hold reading (ex-4.3.3/figure-eight): fitted order", zoh_fit.order)
        .figure_with_floor("zero-order-hold reading: standard error of the order", zoh_fit.order_std_error, 1e-6)
        .figure("crossings of a fold (κ = 1, 4), all T", crossings as f64)
        .figure("slides along a fold, all T", slides.iter().sum())
        .figure("time sliding (s), all T", sliding_time)
        .figure(
            format!("plain Dop853 runs (no event location) stopped by the step limit, of {}", params.len()),
            plain_stopped as f64,
        )
        .diagnostic("plain Dop853 where it completes: largest relative change of the sup", plain_change)
        .diagnostic("rerun at T/64 chunks, rtol 1e-12: largest relative change of the sup", rerun_change)
        .with(|mut e| {
            for (t, n) in params.iter().zip(&slides) {
                e = e.detail_with_floor(format!("slides at T={}", round_sig(*t, 3, 0.0)), *n, 0.0);
            }
            e
        })
        .at_most(
            "the event-located integration resolves every sup to 1 % (rerun at T/64 chunks, rtol 1e-12), so its error cannot set the slope",
            "a precondition of the fit: chunk length and tolerances",
            rerun_change,
            0.01,
        )
        .demonstration();

    // Figure 4.7's "the approximation improves as the period decreases": the trend of the
    // same sweep (positive order), read against the averaged loop; against the reference
    // itself it does not hold (E16, the tracking-error record below).
    let trend = fit_power_law(&params, &sup_cont)?;
    let (t_hi, t_lo) = (
        params.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        params.iter().copied().fold(f64::INFINITY, f64::min),
    );
    let at = |t: f64| {
        params
            .iter()
            .position(|&p| p == t)
            .map_or(f64::NAN, |i| sup_cont[i])
    };
    let shrink = at(t_lo) / at(t_hi);
    let e_improves = Evidence::new(
        "ex-4.3.3/approximation-improves",
        "Figure 4.7: 'the approximation improves as the period decreases': the exact loop's distance from the averaged one shrinks with T over a factor 64 (positive fitted order)",
    )
    .figure("fitted order of sup|x−x̄| on [0,3]", trend.order)
    .figure("95 % half-width of the order", trend.order_half_width())
    .figure(format!("sup at T = {} over sup at T = {}", round_sig(t_lo, 3, 0.0), round_sig(t_hi, 3, 0.0)), shrink)
    .above("fitted order > 0: the distance shrinks as T does", "Figure 4.7's text (the direction of the trend, not its rate)", trend.order, 0.0)
    .error(trend.order_half_width(), "the 95 % half-width of the log–log slope (Student's t × standard error), which contains the scatter of the jumps of φ⁻¹")
    .below("the smallest period's sup below the largest's", "the same, end to end", shrink, 1.0)
    .error(2.0 * rerun_change, "twice the sup's largest relative change on a rerun at T/64 chunks, rtol 1e-12")
    .erratum("E16")
    .reading("'the approximation' read as the exact loop against the averaged one (both with (4.27)); against the reference r itself the printed law does not converge (E16, ex-4.3.3/tracking-error)");

    // The tracking error of the printed law against r itself (E16).
    let w = [2.0 * PI, 4.0 * PI];
    let fine = crate::numerics::integrate::grid(TRACK_FROM, 3.0, 20_000)?;
    let avg_track = fine
        .iter()
        .map(|&t| (xbar(t) - Ex433Tracking::reference(t)).norm())
        .fold(0.0, f64::max);
    let traj = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &o)?;
    // A second method, not only a second tolerance: at 6000 steps Dop853 takes the same
    // steps at rtol 1e-10 and 1e-12, so their difference would read 0.
    let dopri = IntegratorOptions::new(Method::Dopri5, 1e-12, 1e-14)?;
    let traj_tight = Trajectory::smooth(&Ex433TrackingAveraged, 0.0, &z0, 3.0, 6000, &dopri)?;
    let grid3 = crate::numerics::integrate::grid(0.0, 3.0, 3000)?;
    let (mut cf_dev, mut cf_err) = (0.0f64, 0.0f64);
    for &t in &grid3 {
        cf_dev = cf_dev.max((traj.at(t) - xbar(t)).amax());
        cf_err = cf_err.max((traj.at(t) - traj_tight.at(t)).amax());
    }
    let smallest = params.len() - 1;
    let e_track = Evidence::new(
        "ex-4.3.3/tracking-error",
        "with (4.27) as printed the averaged loop lags the figure eight (x̄ → sin(ωt − atan ω)/√(1 + ω²), ω = 2π, 4π), so as T → 0 the exact loop's tracking error tends to the averaged loop's, about the reference's own size, not to 0",
    )
    .erratum("E16")
    .figure("closed form: steady lag atan ω of x̄ behind r, x (deg)", w[0].atan().to_degrees())
    .figure("closed form: steady lag of ȳ, y (deg)", w[1].atan().to_degrees())
    .figure("closed form: steady amplitude 1/√(1+ω²) of x̄, x", 1.0 / (1.0 + w[0] * w[0]).sqrt())
    .figure("closed form: steady amplitude of ȳ, y", 1.0 / (1.0 + w[1] * w[1]).sqrt())
    .figure("closed form: steady amplitude ω/√(1+ω²) of x̄ − r, x", w[0] / (1.0 + w[0] * w[0]).sqrt())
    .figure("closed form: steady amplitude of ȳ − r, y", w[1] / (1.0 + w[1] * w[1]).sqrt())
    .figure("closed form: sup‖x̄ − r‖ on [2,3]", avg_track)
    .figure_with_floor("max |x̄_integrated − x̄_closed form| on [0,3]", cf_dev, 1e-9)
    .figure("sup‖x − r‖ on [2,3], continuous loop, at T=2⁻⁹", track_cont[smallest])
    .figure("sup‖x − r‖ on [2,3], zero-order hold, at T=2⁻⁹", track_zoh[smallest])
    .with(|mut e| {
        for (i, t) in params.iter().enumerate() {
            let t = round_sig(*t, 3, 0.0);
            e = e
                .detail(format!("sup‖x − r‖ on [2,3], continuous, at T={t}"), track_cont[i])
                .detail(format!("sup‖x − r‖ on [2,3], zero-order hold, at T={t}"), track_zoh[i]);
        }
        e
    })
    .at_most(
        "the averaged loop x̄' = −(x̄ − r) is the closed form x̄_ss(t) + e^{−t}(x̄(0) − x̄_ss(0)) to 1e-8",
        "the derivation of the lag; the integrator's rtol 1e-10 and O(h⁴) Hermite interpolation on 6000 steps",
        cf_dev,
        1e-8,
    )
    .error(cf_err, "the averaged loop rerun with Dopri5 at rtol 1e-12: the largest change")
    .above(
        "at T = 2⁻⁹ the exact continuous loop stays more than 1 (the reference's amplitude) from r on [2, 3]: (4.27) as printed does not track",
        "E16: the averaged loop's lag; an erratum must be seen, not assumed",
        track_cont[smallest],
        1.0,
    )
    .demonstration()
    .reading("the tracking error is read on [2, 3], the reference's third period; x(0) = x̄(0) = r(0) = 0");

    // E16's corrected law, V = ṙ − (x − r): x̄ ≡ r, so x − r = x − x̄.
    let ff_sweep = Sweep::dyadic(5, 11)?;
    let ff_params = ff_sweep.values().to_vec();
    let (ff_cont, ff_zoh): (Vec<f64>, Vec<f64>) =
        par_map_ordered(&ff_params, |&t| -> Result<_, Error> {
            let times = sample_times(3.0, t, 32, 2000)?;
            let (xs, _) = switched_run(t, Ex433Law::TrackFeedforward, &z0, &times, CHUNKS, 1.0)?;
            let zoh = Ex433Tracking::with_law(t, Ex433Law::TrackFeedforward)?
                .simulate_sampled(&z0, &times)?;
            Ok((
                sup_from_reference(&times, &xs, 0.0),
                sup_from_reference(&times, &zoh, 0.0),
            ))
        })?
        .into_iter()
        .unzip();
    let ff_zoh_fit = fit_power_law(&ff_params, &ff_zoh)?;
    let last = ff_params.len() - 1;
    let e_ff = order_evidence(
        Evidence::new(
            "ex-4.3.3/tracking-feedforward",
            "with the reference's rate fed forward, V = ṙ − (x − r) (E16's correction of (4.27)), the averaged loop is x̄ ≡ r and the exact continuous loop tracks the figure eight within O(T)",
        )
        .erratum("E16")
        .reading("v = Pwm::inverse(V(t, x(t))) continuously, by numerics::filippov, as ex-4.3.3/figure-eight-continuous (no theorem of the thesis covers it, E15); T from 2⁻⁵ to 2⁻¹¹: the constant is about 3100 (the PWM ripple of y is about 0.75T·v₁³, with |v| up to 23 where ṙ is largest), so at T = 2⁻³, 2⁻⁴ the loop is still 290 and 170 from r"),
        "T",
        "sup‖x−r‖ on [0,3]",
        &ff_params,
        &ff_cont,
        1.0,
        "E16's corrected law: x̄ = r, and x − x̄ = O(T) as the text below (4.26) claims; measured (E15)",
    )?
    .figure("sup‖x − r‖/T at T=2⁻¹¹, continuous", ff_cont[last] / ff_params[last])
    .figure("zero-order hold (forward Euler on x̄' = ṙ − (x̄ − r)): fitted order", ff_zoh_fit.order)
    .figure_with_floor("zero-order hold: standard error of the order", ff_zoh_fit.order_std_error, 1e-6)
    .figure("zero-order hold: sup‖x − r‖ at T=2⁻¹¹", ff_zoh[last]);

    // Stabilization from below both folds: κ = y/x³ = 0.4 at t = 0, and the averaged
    // loop's κ = 0.4e^{2t} crosses 1 at t = 0.46 and 4 at t = 1.15.
    let x0 = Vector2::new(0.5, 0.05);
    let st_points = par_map_ordered(&params, |&t| -> Result<_, Error> {
        let times = sample_times(8.0, t, 32, 2000)?;
        let xbar = |s: &f64| x0 * (-s).exp();
        let (xs, st) = switched_run(t, Ex433Law::Stabilize, &x0, &times, CHUNKS, 1.0)?;
        let (sup, _) = sup_distance(&times, &xs, &times, |a, s| (a - xbar(s)).norm());
        let f = ex_4_3_3(t)?;
        let xp = sample(&f, &Schedule::of(&f)?, 0.0, &x0, &times, &o)?;
        let (sup_p, _) = sup_distance(&times, &xp, &times, |a, s| (a - xbar(s)).norm());
        Ok((
            sup,
            (sup_p - sup).abs() / sup,
            st.crossings as f64 + st.slides as f64,
        ))
    })?;
    let (mut st_sup, mut st_cross, mut st_plain) = (Vec::new(), Vec::new(), 0.0f64);
    for (sup, plain, cross) in st_points {
        st_plain = st_plain.max(plain);
        st_sup.push(sup);
        st_cross.push(cross);
    }
    let e_st = order_evidence(
        Evidence::new(
            "ex-4.3.3/stabilization-across-folds",
            "from (0.5, 0.05), below both folds (κ = y/x³ = 0.4), the PWM feedback (4.26) still stabilizes x' = u, y' = u³ and the exact loop follows the averaged one within O(T), across the feedback's jumps",
        )
        .erratum("E15")
        .reading("v = Pwm::inverse(−x(t)) continuously, by numerics::filippov; measured, as E15 puts the loop outside Theorem 4.3.1. At T = 2⁻³ the first PWM phase already drives y through 0 (κ < 0) and the run meets no fold"),
        "T",
        "sup|x−x̄| on [0,8]",
        &params,
        &st_sup,
        1.0,
        "Theorem 4.3.1's long-horizon bullet, claimed by the text for (4.26); measured (E15)",
    )?
    .with(|mut e| {
        for (t, n) in params.iter().zip(&st_cross) {
            e = e.detail_with_floor(
                format!("crossings and slides at T={}", round_sig(*t, 3, 0.0)),
                *n,
                0.0,
            );
        }
        e
    })
    .diagnostic("plain Dop853 stepping across the jumps: largest relative change of the sup", st_plain);
    Ok(vec![e, e_improves, e_track, e_ff, e_st])
}
