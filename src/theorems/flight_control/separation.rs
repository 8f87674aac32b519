//! §4.5 ¶3 and §5.4.2 on the full model: where separation of timescales stops carrying
//! the actuated hover design (5.27)–(5.31). The thorax is the hardware (resonant at the
//! wingbeat, `ω₀ = 2π·150`, its `Q` set by its damping); the designer picks the loop's
//! bandwidth. So the ratio `r = (ω₀/2Q)/bandwidth` is swept by redesigning `K_h` for a
//! bandwidth ([`HoverScenario::with_bandwidth`]) at fixed thorax, at `Q = 2, 3, 4` (the range
//! §5.4.2 names), with `sec-4.5/separation-ratio/examples`' criterion (E53): the actuated
//! loop's slowest Floquet rate within 10 % of the loop that ignores the actuators.

use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::actuator::{ActuatedHover, Thorax};
use crate::mfi::body::flapping_shooting;
use crate::mfi::scenario::HoverScenario;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use nalgebra::SVector;

/// "Separation applies": the actuated loop's slowest rate within this fraction of the
/// actuator-free loop's (E53's reading of "can be applied").
const TOLERANCE: f64 = 0.1;

/// Bisection steps on the lower threshold, over `[1, 3]`: a bracket of 1/8. (A fifth step
/// lands at Q = 2 on r = 1.1875, where shooting fails only after 20 s.)
const BISECTIONS: usize = 4;

/// One loop of the sweep: the actuator-free and actuated hover orbits at one ratio.
#[derive(Debug, Clone, Copy)]
struct SepPoint {
    /// `(ω₀/2Q)/bandwidth`, the thorax's own decay rate over the loop's `max|λ|`.
    ratio: f64,
    /// The loop's bandwidth `max|λ|`, rad/s.
    bandwidth: f64,
    /// The LQR design's slowest decay rate (averaged linear model (5.21)), 1/s.
    design_rate: f64,
    /// The actuator-free exact loop's slowest Floquet rate `−ln ρ / T`, 1/s, and its error.
    free_rate: (f64, f64),
    /// The actuated loop's, `None` when shooting from the actuators' steady state at hover
    /// finds no orbit; its max |μ| and the error of that.
    act: Option<(f64, f64, f64, f64)>,
    /// Mean |p| of the actuated orbit, m (NaN without an orbit).
    offset: f64,
}

impl SepPoint {
    /// `(act rate / free rate, its error)`; `(−∞, 0)` without an orbit.
    fn rel(&self) -> (f64, f64) {
        match self.act {
            Some((rate, err, _, _)) => {
                let q = rate / self.free_rate.0;
                (
                    q,
                    q * (err / rate.abs() + self.free_rate.1 / self.free_rate.0),
                )
            }
            None => (f64::NEG_INFINITY, 0.0),
        }
    }
    /// Separation applies here (E53's criterion).
    fn applies(&self) -> bool {
        (self.rel().0 - 1.0).abs() <= TOLERANCE
    }
}

/// Slowest Floquet rate `−ln ρ / T` and its error from ρ's.
fn rate_of(rho: f64, err: f64, period: f64) -> (f64, f64) {
    (-rho.ln() / period, err / (rho * period))
}

/// The two loops at bandwidth `(ω₀/2Q)/r` of `base`'s thorax `design_thorax`, the actuated
/// one flying `thorax` (the same, or a stiffer one for the control).
fn sep_point(
    s: &HoverScenario,
    design_thorax: Thorax,
    thorax: Thorax,
    r: f64,
    with_errors: bool,
) -> Result<SepPoint, Error> {
    let rate = design_thorax.omega0 / (2.0 * design_thorax.q);
    let (sc, _) = s.with_bandwidth(rate / r)?;
    let hover = sc.hover_loop();
    let sh = flapping_shooting();
    let free = find_periodic_orbit(&hover, &SVector::zeros(), &sh)?;
    // ρ's error only where a requirement reads it (the tight re-shooting is the cost):
    // ρ from the monodromy at rtol/100, its error the change from rtol. (RHO_ERROR's bound
    // adds rtol‖M‖∞ for the unscaled monodromy, ≈ 4e-3 here, too coarse for rates within
    // 10 %; the step in tolerance is the error estimate used instead.)
    let radius =
        |o: &crate::numerics::periodic_orbit::PeriodicOrbit<12>| -> Result<(f64, f64), Error> {
            if with_errors {
                let r = spectral_radius_with_error(&hover, o, &sh, 10.0)?;
                Ok((r.tight, (r.value - r.tight).abs()))
            } else {
                Ok((o.spectral_radius(), 0.0))
            }
        };
    let rf = radius(&free)?;
    let act = ActuatedHover { hover, thorax };
    let (act_pt, offset) =
        match find_periodic_orbit(&act, &act.on_steady_state(0.0, &SVector::zeros()), &sh) {
            Ok(o) => {
                let ra = if with_errors {
                    let r = spectral_radius_with_error(&act, &o, &sh, 10.0)?;
                    (r.tight, (r.value - r.tight).abs())
                } else {
                    (o.spectral_radius(), 0.0)
                };
                let (v, e) = rate_of(ra.0, ra.1, o.period);
                let m = o.mean();
                (
                    Some((v, e, ra.0, ra.1)),
                    (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt(),
                )
            }
            Err(_) => (None, f64::NAN),
        };
    Ok(SepPoint {
        ratio: r,
        bandwidth: sc.design.bandwidth(),
        design_rate: sc.design.slowest_rate(),
        free_rate: rate_of(rf.0, rf.1, free.period),
        act: act_pt,
        offset,
    })
}

/// The lower threshold at thorax `th`: bisection on `r ∈ [1, 3]` for where separation
/// starts to apply. Returns `(failing end, passing end)` and their points; an error if
/// `r = 1` applies or `r = 3` does not (no bracket).
fn lower_threshold(s: &HoverScenario, th: Thorax) -> Result<(SepPoint, SepPoint), Error> {
    let mut lo = sep_point(s, th, th, 1.0, false)?;
    let mut hi = sep_point(s, th, th, 3.0, false)?;
    if lo.applies() || !hi.applies() {
        return Err(crate::error::NumericsError::InvalidArgument {
            name: "separation ratio bracket [1, 3]",
            value: th.q,
            reason: "the criterion does not change sign over the bracket (Q given)",
        }
        .into());
    }
    for _ in 0..BISECTIONS {
        let mid = sep_point(s, th, th, 0.5 * (lo.ratio + hi.ratio), false)?;
        if mid.applies() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // The passing end again, with its multipliers' error (a requirement reads it).
    Ok((lo, sep_point(s, th, th, hi.ratio, true)?))
}

/// `sec-4.5/separation-ratio/mfi`: the rule of thumb of §4.5 ¶3 (fast bandwidth 3–5 times
/// the slow one) and §5.4.2 (for `Q = 2`–4 the actuators' bandwidth ≈ ω₀, so a loop a few
/// times slower than the wingbeat) on the actuated blowfly hover (erratum E55).
pub fn separation_ratio_mfi() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let base = Thorax::blowfly();
    let mut e = Evidence::new(
        "sec-4.5/separation-ratio/mfi",
        "§4.5 ¶3: separation of timescales applies once the fast system's bandwidth is 3–5 times the slow system's; §5.4.2: for Q = 2–4 the actuators' bandwidth is ≈ ω₀, so the loop needs to be only a few times slower than the wingbeat. On the actuated blowfly hover, with the actuators' decay rate ω₀/2Q as their bandwidth, the threshold lies below 3 at Q = 2, 3, 4, but above the rule's range the loop is off by more than 10 % (Q = 4 at r = 5, Q = 3 at r = 8): the actuators' mean wrench defect, not their lag, which a thorax 8 times stiffer removes. With ω₀ as the actuators' bandwidth (§5.4.2) the threshold ω₀/bandwidth is 2Q times that: 4.5–5 at Q = 2, 7.5–8.25 at Q = 3, 18–19 at Q = 4, and a loop 5 times slower than ω₀ is unstable at Q = 3",
    )
    .erratum("E55")
    .reading("r = (ω₀/2Q)/bandwidth, the actuators' slowest decay rate over the loop's max|λ| (as lemma-4.4.1/thorax-hover's ratio, inverted); swept by redesigning K_h for the bandwidth (Bryson weights scaled, HoverScenario::with_bandwidth) at fixed thorax ω₀ = 2π·150, J = 4e-12 kg·m², Q = 2, 3, 4: the thorax is the hardware, the bandwidth the designer's choice. 'Applies' read as E53 reads it: the actuated loop's slowest Floquet rate −ln ρ/T within 10 % of the actuator-free exact loop's (the same wingbeat, so the averaging error is common to both); no orbit found by shooting from the actuators' steady state at hover counts as not applying. The lower threshold by bisection on r ∈ [1, 3] (4 steps, bracket 1/8)");
    let src = "§4.5's rule of thumb; 10 % E53's reading of 'can be applied'";
    let err_how = "ρ's change from the monodromy at rtol to rtol/100, at both loops, through −ln ρ/T into the ratio";
    let mut thresholds = Vec::new();
    let mut at3 = Vec::new();
    let mut at5 = Vec::new();
    for q in [2.0, 3.0, 4.0] {
        let th = Thorax { q, ..base };
        let (lo, hi) = lower_threshold(&s, th)?;
        let p4 = sep_point(&s, th, th, 4.0, false)?;
        let p5 = sep_point(&s, th, th, 5.0, true)?;
        // The r = 3 point is the bisection's first passing end only if no step passed.
        let p3 = sep_point(&s, th, th, 3.0, true)?;
        let tag = format!("Q = {q}");
        e = e
            .figure(
                format!("actuator decay rate ω₀/2Q, 1/s ({tag})"),
                th.omega0 / (2.0 * q),
            )
            .figure(format!("lower threshold: last failing r ({tag})"), lo.ratio)
            .figure(
                format!("lower threshold: first passing r ({tag})"),
                hi.ratio,
            )
            .figure(
                format!("lower threshold in ω₀/bandwidth, passing end ({tag})"),
                2.0 * q * hi.ratio,
            )
            .figure(
                format!("act/free rate at the passing end ({tag})"),
                hi.rel().0,
            )
            .diagnostic(format!("its error ({tag})"), hi.rel().1);
        for p in [&p3, &p4, &p5] {
            let pt = format!("{tag}, r = {}", p.ratio);
            e = e
                .figure(format!("bandwidth, rad/s ({pt})"), p.bandwidth)
                .figure(format!("act/free slowest rate ({pt})"), p.rel().0)
                .figure(
                    format!("free/design slowest rate ({pt})"),
                    p.free_rate.0 / p.design_rate,
                )
                .figure(format!("actuated orbit's mean |p|, m ({pt})"), p.offset);
        }
        thresholds.push((q, lo, hi));
        at3.push((q, p3));
        at5.push((q, p5));
    }
    // Above the rule's range at the design's Q, and the control with the thorax 8 times
    // stiffer (the same loop: r still counted against the design thorax's ω₀/2Q).
    let q3 = Thorax { q: 3.0, ..base };
    let stiff = Thorax {
        omega0: 8.0 * base.omega0,
        ..q3
    };
    let p8 = sep_point(&s, q3, q3, 8.0, true)?;
    let p8s = sep_point(&s, q3, stiff, 8.0, true)?;
    e = e
        .figure("act/free slowest rate (Q = 3, r = 8)", p8.rel().0)
        .figure("actuated orbit's mean |p|, m (Q = 3, r = 8)", p8.offset)
        .figure(
            "act/free slowest rate (Q = 3, r = 8, thorax ω₀ × 8)",
            p8s.rel().0,
        )
        .figure(
            "actuated orbit's mean |p|, m (Q = 3, r = 8, thorax ω₀ × 8)",
            p8s.offset,
        );
    // §5.4.2's reading: the loop 5 times slower than ω₀ (r = 5/(2Q)). Not at Q = 4: there
    // shooting finds no orbit, after 40 s.
    let mut five = Vec::new();
    for q in [2.0, 3.0] {
        let th = Thorax { q, ..base };
        let p = sep_point(&s, th, th, 5.0 / (2.0 * q), true)?;
        let (rho, rho_err) = p.act.map_or((f64::INFINITY, 0.0), |a| (a.2, a.3));
        e = e
            .figure(
                format!("max |μ| with actuators at ω₀/bandwidth = 5 (Q = {q})"),
                rho,
            )
            .figure(
                format!("act/free slowest rate at ω₀/bandwidth = 5 (Q = {q})"),
                p.rel().0,
            );
        five.push((q, rho, rho_err, p.rel()));
    }
    for (q, lo, hi) in &thresholds {
        let width = hi.ratio - lo.ratio;
        e = e
            .at_most(
                format!("Q = {q}: separation applies from a ratio below 3 (the bisection's passing end)"),
                src,
                hi.ratio,
                3.0,
            )
            .error(width + hi.rel().1, "the bisection bracket's width plus the act/free rate's error at its passing end (ρ's error at both loops)");
    }
    for (q, p) in &at3 {
        let (v, err) = p.rel();
        e = e
            .within(
                format!("Q = {q}, r = 3: act/free slowest rate within 0.1 of 1"),
                src,
                v,
                1.0,
                TOLERANCE,
            )
            .error(err, err_how);
    }
    for (q, p) in &at5 {
        let (v, err) = p.rel();
        if *q == 4.0 {
            e = e
                .above(format!("Q = {q}, r = 5: |act/free slowest rate − 1| > 0.1 (the rule's upper end does not suffice)"), "E55: the actuators' mean wrench defect moves the weak loop's orbit", (v - 1.0).abs(), TOLERANCE)
                .error(err, err_how);
        } else {
            e = e
                .within(
                    format!("Q = {q}, r = 5: act/free slowest rate within 0.1 of 1"),
                    src,
                    v,
                    1.0,
                    TOLERANCE,
                )
                .error(err, err_how);
        }
    }
    let (v8, e8) = p8.rel();
    let (v8s, e8s) = p8s.rel();
    e = e
        .above("Q = 3, r = 8: |act/free slowest rate − 1| > 0.1 (above the rule's range)", "E55", (v8 - 1.0).abs(), TOLERANCE)
        .error(e8, err_how)
        .within("the same loop with the thorax 8 times stiffer: within 0.1 of 1 (the deviation is the actuators')", "E55's attribution", v8s, 1.0, TOLERANCE)
        .error(e8s, err_how);
    for (q, rho, err, rel) in five {
        if q == 2.0 {
            e = e
                .within("Q = 2: the loop 5 times slower than ω₀: act/free slowest rate within 0.1 of 1", "§5.4.2's rule of thumb (a few times slower than the wingbeat, ω₀ = 2π·150); 10 % as above", rel.0, 1.0, TOLERANCE)
                .error(rel.1, err_how);
        } else {
            e = e
                .above(format!("Q = {q}: the loop 5 times slower than ω₀ is unstable with actuators (|μ| > 1)"), "E55: §5.4.2's 'bandwidth of the actuators ≈ ω₀' for Q = 2–4", rho, 1.0)
                .error(err, "the change of ρ from the monodromy at rtol to rtol/100");
        }
    }
    Ok(e)
}
