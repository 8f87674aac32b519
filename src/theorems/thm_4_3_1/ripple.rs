//! Example 4.3.3's sentence on Figure 4.7: "the oscillations around the desired trajectory
//! are greater when the tangent to the desired curve is negative. This is because it is not
//! possible to generate a vector field with that orientation … the closed loop system
//! approximates that direction by zigzagging".
//!
//! Measured on the zero-order-hold loop ([`Ex433Tracking::simulate_sampled`]: `v` held over
//! each PWM period), whose path within a period is piecewise linear with one corner at the
//! PWM edge `kT + 0.75T`: the zigzag of period `k` is the corner's distance from the chord
//! `x(kT) → x((k+1)T)`, exactly `0.1875T·‖(v₁ + v₂, v₁³ + v₂³)‖`, no sampling between.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::{Ex433Law, Ex433Tracking};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// Where the ripple is read: the reference's third period, s (the loop's transient,
/// `e^{−t}`, is down to `e^{−2}`).
const FROM: f64 = 2.0;

/// What one run measures: mean zigzag / T over the periods where the reference's tangent
/// `dy*/dx* = 2cos 4πt / cos 2πt` is negative and where it is positive (both ends of the
/// period agreeing), and the same split by the averaged velocity `V` (sign of `V₁V₂`).
struct Split {
    neg_ref: f64,
    pos_ref: f64,
    neg_v: f64,
    pos_v: f64,
    /// Mean ‖x − r‖ at the period starts, over [2, 3].
    distance: f64,
}

fn tangent_sign(t: f64) -> f64 {
    ((4.0 * PI * t).cos() * (2.0 * PI * t).cos()).signum()
}

fn split(t_per: f64, law: Ex433Law) -> Result<Split, Error> {
    let f = Ex433Tracking::with_law(t_per, law)?;
    let n = (3.0 / t_per).floor() as usize;
    let mut times = Vec::with_capacity(3 * n);
    for k in 0..n {
        let tk = k as f64 * t_per;
        times.extend([tk, tk + 0.75 * t_per, tk + t_per]);
    }
    let xs = f.simulate_sampled(&Vector2::zeros(), &times)?;
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (mut nr, mut pr, mut nv, mut pv, mut dist) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let tk = times[3 * k];
        if tk < FROM {
            continue;
        }
        let (x0, xm, x1) = (xs[3 * k], xs[3 * k + 1], xs[3 * k + 2]);
        let zig = (xm - x0 - 0.75 * (x1 - x0)).norm() / t_per;
        dist.push((x0 - Ex433Tracking::reference(tk)).norm());
        let (s0, s1) = (tangent_sign(tk), tangent_sign(tk + t_per));
        if s0 == s1 {
            if s0 < 0.0 { nr.push(zig) } else { pr.push(zig) }
        }
        let v = f.law.eval(tk, &x0);
        if v[0] * v[1] < 0.0 {
            nv.push(zig)
        } else {
            pv.push(zig)
        }
    }
    Ok(Split {
        neg_ref: mean(&nr),
        pos_ref: mean(&pr),
        neg_v: mean(&nv),
        pos_v: mean(&pv),
        distance: mean(&dist),
    })
}

/// `ex-4.3.3/ripple-vs-slope`: the zigzag where the reference's tangent is negative
/// against where it is positive, for the printed law (4.27) and E16's feedforward law,
/// at `T = 2⁻⁵`, `2⁻⁷`, `2⁻⁹`; and split by the slope of the averaged velocity `V`, the
/// direction the loop is actually asked to move (erratum E52).
pub fn ripple_vs_slope_check() -> Result<Evidence, Error> {
    let periods = [2f64.powi(-5), 2f64.powi(-7), 2f64.powi(-9)];
    let mut e = Evidence::new(
        "ex-4.3.3/ripple-vs-slope",
        "Example 4.3.3, Figure 4.7: 'the oscillations around the desired trajectory are greater when the tangent to the desired curve is negative'. On the printed loop (4.27) they are smaller there (ratio 0.55–0.75); they are larger (about 2×) where the averaged velocity V, which lags the reference (E16), has a negative slope, as the text's reason (the field (u, u³) has slope u² ≥ 0) predicts; with the reference's rate fed forward (x tracks r) the tangent split gives about 1.02",
    )
    .erratum("E52")
    .reading("zero-order-hold loop (v = φ⁻¹(V) held over each PWM period, ex-4.3.3/figure-eight's reading): its path is piecewise linear, so the zigzag of a period (the PWM corner's distance from the period's chord) is exact; mean zigzag/T over the periods in [2, 3] s; 'the tangent to the desired curve' read as dy*/dx* of r(t) = (sin 2πt, sin 4πt), periods straddling a sign change left out");
    let (mut printed_ref, mut printed_v, mut ff_ref) = (Vec::new(), Vec::new(), Vec::new());
    for (law, name) in [
        (Ex433Law::Track, "(4.27) as printed"),
        (
            Ex433Law::TrackFeedforward,
            "feedforward V = ṙ − (x − r) (E16)",
        ),
    ] {
        for &t in &periods {
            let s = split(t, law)?;
            let tl = format!("T = 2^{}", t.log2().round());
            e = e
                .figure(
                    format!("{name}, {tl}: mean zigzag/T, tangent < 0"),
                    s.neg_ref,
                )
                .figure(
                    format!("{name}, {tl}: mean zigzag/T, tangent > 0"),
                    s.pos_ref,
                )
                .figure(
                    format!("{name}, {tl}: ratio (tangent < 0)/(tangent > 0)"),
                    s.neg_ref / s.pos_ref,
                )
                .figure(
                    format!("{name}, {tl}: ratio by the sign of V₁V₂ (< 0 over > 0)"),
                    s.neg_v / s.pos_v,
                )
                .figure(
                    format!("{name}, {tl}: mean ‖x − r‖ at the period starts"),
                    s.distance,
                );
            if law == Ex433Law::Track {
                printed_ref.push((tl.clone(), s.neg_ref / s.pos_ref));
                printed_v.push((tl, s.neg_v / s.pos_v));
            } else {
                ff_ref.push((tl, s.neg_ref / s.pos_ref));
            }
        }
    }
    let round_off =
        "the zero-order-hold loop is computed in closed form (piecewise linear): round-off only";
    for (tl, r) in printed_ref {
        e = e
            .below(
                format!("(4.27) as printed, {tl}: the zigzag is smaller where the reference's tangent is negative (ratio < 1): the sentence fails as written"),
                "E52: the loop lags the reference by 81°–86° (E16), so its direction is not the reference's tangent",
                r,
                1.0,
            )
            .error(1e-9, round_off);
    }
    for (tl, r) in printed_v {
        e = e
            .above(
                format!("(4.27) as printed, {tl}: the zigzag is larger where V₁V₂ < 0 (ratio > 1): the text's reason holds for the direction the loop is asked to move"),
                "Example 4.3.3: (u, u³) has slope u² ≥ 0, so a mean direction of negative slope needs a larger zigzag",
                r,
                1.0,
            )
            .error(1e-9, round_off);
    }
    for (tl, r) in ff_ref {
        e = e
            .above(
                format!("feedforward, {tl}: where x tracks r, the zigzag is larger where the tangent is negative (ratio > 1)"),
                "Example 4.3.3's sentence, on E16's corrected law",
                r,
                1.0,
            )
            .error(1e-9, round_off);
    }
    Ok(e)
}
