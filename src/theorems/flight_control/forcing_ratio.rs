//! §4.5 ¶3's forcing-frequency rule on the MFI (rows R4-137, R5-131): "the averaging theory
//! can be applied to systems for which the frequency of the forcing is at least 3–5 times
//! larger than the bandwidth of the slow system".
//!
//! The reference is the loop's own averaged system, not the LQR design model: the exact mean
//! wrench (5.7) (averaged over a wingbeat, not the affine map (5.16)) closed with the same
//! `K_h`, `x' = F(x) = f̄(x, −K_h x)` ([`AveragedHoverLoop`]). Theorem 4.3.1 compares the exact
//! loop with that system; the design model differs from it by the affine fit and by (3.10)
//! (16 % in rate even at 40×, `sec-4.5/separation-ratio/mfi`'s free/design figures), which
//! no forcing frequency removes.
//!
//! The wingbeat stays the blowfly's 150 Hz and the loop is made faster (the Bryson weights
//! divided by a scale, [`faster_weights`]), so the ratio `R = 2πf / max|λ(∂F)|` falls. The
//! loop is actuator-free (the wing kinematics (5.17) commanded directly). "Applies" is read as
//! E53/E56 read it: the exact loop's slowest Floquet rate `−ln ρ/T` within 10 % of the
//! averaged loop's slowest rate `min −Re λ(∂F)`.

use super::hover::hover_jacobian;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::mfi::body::{flapping_integrator, flapping_shooting};
use crate::mfi::control::{AveragedHoverLoop, HoverWeights};
use crate::mfi::scenario::{HoverScenario, faster_weights};
use crate::model::VectorField;
use crate::numerics::integrate::Schedule;
use crate::numerics::linalg::eigenvalues;
use crate::numerics::periodic_orbit::{find_periodic_orbit, spectral_radius_with_error};
use nalgebra::{SMatrix, SVector};

/// "Averaging applies": the exact loop's slowest rate within this fraction of the averaged
/// loop's (E53's and E56's reading of "can be applied").
pub const TOLERANCE: f64 = 0.1;

/// The averaged loop's linearization at its equilibrium: `(max|λ|, min −Re λ)` (1/s) and the
/// error of the slowest rate (the change when the difference step is halved).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AveragedRates {
    /// `max|λ(∂F)|`, rad/s: the averaged loop's bandwidth.
    pub bandwidth: f64,
    /// `min −Re λ(∂F)`, 1/s: its slowest decay rate.
    pub slowest: f64,
    /// The slowest rate's error: its change from 48 to 96 nodes a period, plus the at-rest
    /// field's change when the difference step is halved.
    pub error: f64,
    /// The bandwidth's change from 48 to 96 nodes a period.
    pub bandwidth_error: f64,
}

/// [`hover_jacobian`] with the default weights' scales (1 cm, 0.1 m/s, 20°, 10 rad/s),
/// whatever the loop's own weights.
fn jacobian(
    f: &AveragedHoverLoop,
    x0: &SVector<f64, 12>,
    c: f64,
) -> Result<SMatrix<f64, 12, 12>, Error> {
    hover_jacobian(f, x0, &HoverWeights::default(), c)
}

/// Jacobian at `x0` of the exact loop's own average `F(x) = (1/T)∫₀ᵀ f(t, x) dt`, `f` the
/// [`crate::mfi::control::HoverLoop`] field (5.4) with the body's velocity in the wing forces
/// (3.10): the wingbeat average of central-difference Jacobians of `f` (steps as
/// [`jacobian`]), by the crate's [`PeriodicRule`](crate::numerics::quadrature::PeriodicRule):
/// Gauss–Legendre on the pieces between the kinks of the commanded kinematics at `x0` and
/// phase 0, about `nodes` per period (`max(4, nodes/pieces)` a piece).
fn loop_average_jacobian(
    s: &HoverScenario,
    x0: &SVector<f64, 12>,
    nodes: usize,
) -> Result<SMatrix<f64, 12, 12>, Error> {
    use crate::mfi::kinematics::split;
    use crate::numerics::quadrature::PeriodicRule;
    let lp = s.hover_loop();
    let m = s.morphology;
    let period = m.period();
    let (pr, pl) = split(&lp.command(x0));
    let mut cuts: Vec<f64> = crate::mfi::wrench::kinks_of(period, &[pr, pl])
        .into_iter()
        .map(|c| c.rem_euclid(1.0))
        .filter(|c| *c > 1e-13 && *c < 1.0 - 1e-13)
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
    // The crate's kink-aware rule (Gauss–Legendre on each smooth piece); a Jacobian that
    // fails at a node comes out non-finite and is refused below.
    let rule = PeriodicRule::new(&cuts, nodes)?;
    let w = HoverWeights::default();
    let flat = rule.mean::<144>(period, 0.0, |t| {
        match super::hover::hover_jacobian_at(&lp, t, x0, &w, 1.0) {
            Ok(j) => SVector::<f64, 144>::from_column_slice(j.as_slice()),
            Err(_) => SVector::<f64, 144>::repeat(f64::NAN),
        }
    });
    let jac = SMatrix::<f64, 12, 12>::from_column_slice(flat.as_slice());
    if !jac.iter().all(|c| c.is_finite()) {
        return Err(crate::error::NumericsError::InvalidArgument {
            name: "exact hover field's average",
            value: f64::NAN,
            reason: "not finite near its equilibrium",
        }
        .into());
    }
    Ok(jac)
}

/// `(max|λ|, min −Re λ)` of a Jacobian.
fn rates_of(j: &SMatrix<f64, 12, 12>) -> Result<(f64, f64), Error> {
    let ev = eigenvalues(j)?;
    Ok((
        ev.iter().map(|l| l.norm()).fold(0.0, f64::max),
        ev.iter().map(|l| -l.re).fold(f64::INFINITY, f64::min),
    ))
}

/// The averaged loop of `s` at its equilibrium. The equilibrium by chord iterations from hover
/// (to 1e-13 in every entry) on the exact mean wrench at rest (5.7) ([`AveragedHoverLoop`]):
/// at an equilibrium the body is at rest, so (3.10) does not move it. The rates from the
/// exact loop's own average [`loop_average_jacobian`] (48 nodes a period; the error is the
/// change to 96, plus the change when the difference step is halved on the at-rest field).
/// Also returns the at-rest averaged loop's slowest rate (without (3.10)) and the averaged
/// loop's fastest rate `max −Re λ`.
fn averaged_rates(s: &HoverScenario) -> Result<(AveragedRates, f64, f64), Error> {
    let f = AveragedHoverLoop {
        morphology: s.morphology,
        k: s.design.k,
    };
    let j0 = jacobian(&f, &SVector::zeros(), 1.0)?;
    let jinv = j0
        .try_inverse()
        .ok_or(crate::error::NumericsError::Singular {
            context: "the averaged hover Jacobian",
            rank: 11,
            need: 12,
        })?;
    let mut x = SVector::<f64, 12>::zeros();
    let mut converged = false;
    for _ in 0..100 {
        let step = jinv * f.eval(0.0, &x);
        x -= step;
        if !x.iter().all(|c| c.is_finite()) {
            break;
        }
        if step.amax() < 1e-13 {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(crate::error::NumericsError::InvalidArgument {
            name: "averaged hover equilibrium",
            value: x.amax(),
            reason: "chord iterations did not converge in 100 steps",
        }
        .into());
    }
    let (_, rest) = rates_of(&jacobian(&f, &x, 1.0)?)?;
    let (_, rest_half) = rates_of(&jacobian(&f, &x, 0.5)?)?;
    let ja = loop_average_jacobian(s, &x, 48)?;
    let (bw, slow) = rates_of(&ja)?;
    let fastest = eigenvalues(&ja)?
        .iter()
        .map(|l| -l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    let (bw_fine, slow_fine) = rates_of(&loop_average_jacobian(s, &x, 96)?)?;
    Ok((
        AveragedRates {
            bandwidth: bw,
            slowest: slow,
            error: (slow - slow_fine).abs() + (rest - rest_half).abs(),
            bandwidth_error: (bw - bw_fine).abs(),
        },
        rest,
        fastest,
    ))
}

/// One loop of the sweep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcingPoint {
    /// The weight scale ([`faster_weights`]).
    pub scale: f64,
    /// `R = 2πf / max|λ(∂F)|`.
    pub ratio: f64,
    /// The averaged loop's rates.
    pub averaged: AveragedRates,
    /// The at-rest averaged loop's slowest rate ((5.7) without (3.10)), 1/s.
    pub at_rest: f64,
    /// The LQR design model's (5.21) bandwidth and slowest rate, rad/s and 1/s.
    pub design: (f64, f64),
    /// The exact loop's slowest Floquet rate `−ln ρ/T` (1/s, ρ from the monodromy at rtol/100)
    /// and its error (ρ's change from rtol to rtol/100, through `−ln ρ/T`); `None` if shooting
    /// from hover finds no orbit or the orbit is unstable.
    pub exact: Option<(f64, f64)>,
    /// The exact loop's fastest Floquet rate `−ln min|μ| / T` and the averaged loop's fastest
    /// `max −Re λ(∂F)` (1/s), compared for the record (the criterion reads the slowest).
    pub fastest: (f64, f64),
    /// The unclipped command on the exact orbit, `sup ‖v‖∞`: (sampled max, upper end).
    pub command: (f64, f64),
}

impl ForcingPoint {
    /// `(exact rate / averaged rate, its error)`: the two rates' errors, relative, summed;
    /// `(NaN, 0)` without a stable orbit.
    pub fn rel(&self) -> (f64, f64) {
        match self.exact {
            Some((r, e)) => {
                let q = r / self.averaged.slowest;
                (
                    q,
                    q * (e / r.abs() + self.averaged.error / self.averaged.slowest.abs()),
                )
            }
            None => (f64::NAN, 0.0),
        }
    }
    /// Averaging applies here (E53/E56's criterion); a missing orbit fails it.
    pub fn applies(&self) -> bool {
        let (q, _) = self.rel();
        q.is_finite() && (q - 1.0).abs() <= TOLERANCE
    }
}

/// The point at weight scale `scale` on the insect of `s` (map and morphology kept, `K_h`
/// redesigned for [`faster_weights`]`(scale)`).
pub fn forcing_point(s: &HoverScenario, scale: f64) -> Result<ForcingPoint, Error> {
    let sc = s.with_weights(faster_weights(scale))?;
    let (avg, at_rest, avg_fastest) = averaged_rates(&sc)?;
    let hover = sc.hover_loop();
    let sh = flapping_shooting();
    let (exact, command, exact_fastest) = match find_periodic_orbit(&hover, &SVector::zeros(), &sh)
    {
        Ok(o) => {
            // ρ from the monodromy at rtol/100; its error the change from rtol (as
            // sec-4.5/separation-ratio/mfi: RHO_ERROR's rtol‖M‖∞ on the unscaled monodromy is
            // too coarse for a 10 % test on a rate ≈ a few 1/s at T = 6.7 ms).
            let r = spectral_radius_with_error(&hover, &o, &sh, 100.0)?;
            let rho = r.tight;
            let exact = (rho < 1.0).then(|| {
                (
                    -rho.ln() / o.period,
                    (r.value - r.tight).abs() / (rho * o.period),
                )
            });
            let o_int = flapping_integrator();
            let sup = hover.command_sup(&Schedule::of(&hover)?, &o.times, &o.samples, &o_int)?;
            let mu_min = o
                .multipliers
                .iter()
                .map(|z| z.norm())
                .fold(f64::INFINITY, f64::min);
            (exact, (sup.lower, sup.upper), -mu_min.ln() / o.period)
        }
        Err(_) => (None, (f64::NAN, f64::NAN), f64::NAN),
    };
    Ok(ForcingPoint {
        scale,
        ratio: 2.0 * std::f64::consts::PI * sc.morphology.wingbeat_frequency / avg.bandwidth,
        averaged: avg,
        at_rest,
        fastest: (exact_fastest, avg_fastest),
        design: (sc.design.bandwidth(), sc.design.slowest_rate()),
        exact,
        command,
    })
}

/// The weight scales swept first (the default design at 1; faster loops above).
const SCALES: [f64; 5] = [0.5, 1.0, 2.0, 4.0, 8.0];

/// Bisection steps in `ln scale` on `[8, 16]` for the edge of the unit box (the unclipped
/// command's sup, upper end, reaching 1): a bracket of 2^(1/16) in scale.
const EDGE_BISECTIONS: usize = 4;

/// `sec-4.5/forcing-ratio/mfi`: §4.5 ¶3's "frequency of the forcing at least 3–5 times larger
/// than the bandwidth of the slow system" on the actuator-free blowfly hover at 150 Hz, the
/// loop made faster until its command reaches the edge of the unit box.
pub fn forcing_ratio_mfi() -> Result<Evidence, Error> {
    let s = HoverScenario::blowfly()?;
    let mut pts: Vec<ForcingPoint> = Vec::new();
    for sc in SCALES {
        pts.push(forcing_point(&s, sc)?);
    }
    let in_box = |p: &ForcingPoint| p.command.1 < 1.0;
    // The edge of the unit box between scale 8 (in) and 16 (out).
    let (mut lo, mut hi) = (8f64.ln(), 16f64.ln());
    let mut out = forcing_point(&s, hi.exp())?;
    let bracket_ok = in_box(&pts[pts.len() - 1]) && !in_box(&out);
    for _ in 0..EDGE_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let p = forcing_point(&s, mid.exp())?;
        if in_box(&p) {
            lo = mid;
            pts.push(p);
        } else {
            hi = mid;
            out = p;
        }
    }
    pts.sort_by(|a, b| b.ratio.total_cmp(&a.ratio));
    let edge = pts[pts.len() - 1];
    let mut e = Evidence::new(
        "sec-4.5/forcing-ratio/mfi",
        "§4.5 ¶3: averaging applies once the forcing frequency is 3–5 times the slow system's bandwidth. On the actuator-free blowfly hover at 150 Hz, the loop made faster (LQR weights scaled) until its command reaches the edge of the unit box, the exact loop's slowest Floquet rate stays within 10 % of its own averaged loop's (the exact wingbeat-averaged field, with the body's velocity in the wing forces (3.10), closed with the same K_h) at every ratio R = 2πf/bandwidth down to R = 2.18 (the unit box's edge): the threshold R* lies below the rule's 3, which holds here (conservatively)",
    )
    .reading("slow system = the exact loop's own average F(x) = (1/T)∫ f(t, x) dt (the flapping field (5.4) with (3.10), v = −K_h x) linearized at its equilibrium (which is the at-rest averaged loop's: the body is at rest there); its bandwidth = max|λ(∂F)|, the forcing frequency the wingbeat's 2πf; 'can be applied' = the exact loop's slowest Floquet rate −ln ρ/T within 10 % of min −Re λ(∂F) (E53/E56's reading); the wingbeat fixed at 150 Hz and the loop made faster by dividing the Bryson weights by a scale (0.5, 1, 2, 4, 8, then bisection in ln scale on [8, 16] for the unit box's edge, 4 steps); only points whose unclipped command stays in the unit box (sup ‖v‖∞ upper end < 1) enter: beyond it the loop saturates and leaves the box the map is fitted in")
    .reading("not the LQR design model (5.21) as the reference: it lacks (3.10), which moves the slowest mode by 4–25 % from the design's (figure 'averaged/design slowest rate': 1.156 at R = 38, 0.748 at R = 12.8), a gap no forcing frequency removes; the affine fit itself moves the slowest rate by < 1 % ('at-rest averaged/design')")
    .reading("the criterion reads the slowest mode, as E53/E56; the fastest (at the bandwidth itself) is reported too ('exact/averaged fastest rate'): it drifts from 1.03 at R = 38 to 0.91 at R = 3 and 0.88 at R = 2.2, so read on the fastest mode the 10 % would be crossed between R ≈ 3 and 2.5 (not a requirement)");
    let src = "§4.5's rule of thumb; 10 % E53's/E56's reading of 'can be applied'";
    let (mut worst, mut worst_err, mut cmd_max, mut cmd_err) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut all_stable = true;
    for p in &pts {
        let tag = format!("scale {:.4}", p.scale);
        let (q, qe) = p.rel();
        e = e
            .figure(format!("R = 2πf/max|λ(∂F)| ({tag})"), p.ratio)
            .figure(
                format!("R against the design's bandwidth ({tag})"),
                2.0 * std::f64::consts::PI * s.morphology.wingbeat_frequency / p.design.0,
            )
            .figure(
                format!("averaged loop's slowest rate, 1/s ({tag})"),
                p.averaged.slowest,
            )
            .figure(format!("exact/averaged slowest rate ({tag})"), q)
            .diagnostic(format!("its error ({tag})"), qe)
            .figure(
                format!("exact/averaged fastest rate ({tag})"),
                p.fastest.0 / p.fastest.1,
            )
            .figure(
                format!("averaged/design slowest rate ({tag})"),
                p.averaged.slowest / p.design.1,
            )
            .figure(
                format!("at-rest averaged/design slowest rate ({tag})"),
                p.at_rest / p.design.1,
            )
            .figure(
                format!("sup ‖v‖∞ of the unclipped command, upper end ({tag})"),
                p.command.1,
            );
        if q.is_finite() {
            if (q - 1.0).abs() >= worst {
                worst = (q - 1.0).abs();
                worst_err = qe;
            }
        } else {
            all_stable = false;
        }
        if p.command.1 >= cmd_max {
            cmd_max = p.command.1;
            cmd_err = p.command.1 - p.command.0;
        }
    }
    Ok(e
        .figure("smallest R reached in the unit box", edge.ratio)
        .figure("R just outside the unit box (the edge bisection's failing end)", out.ratio)
        .figure("sup ‖v‖∞ there, upper end", out.command.1)
        .figure("exact/averaged slowest rate there (saturating, not counted)", out.rel().0)
        .figure("threshold R* at most (every point in the box applies)", edge.ratio)
        .figure("largest |exact/averaged slowest rate − 1| over the points", worst)
        .require(
            "the unit box's edge is bracketed (scale 8 inside, 16 outside) and every point has a stable orbit",
            "the bisection needs a sign change; the criterion needs an orbit",
            bracket_ok && all_stable,
        )
        .demonstration()
        .at_most(
            "every swept point's unclipped command stays in the unit box (largest sup ‖v‖∞, upper end)",
            "the fitted map's box (5.16); the sweep is meant without saturation",
            cmd_max,
            1.0,
        )
        .error(cmd_err, "the sup's interval (HoverLoop::command_sup: upper end minus the refined sampled maximum)")
        .at_most(
            "averaging applies at every swept point: |exact/averaged slowest rate − 1| ≤ 0.1 (largest)",
            src,
            worst,
            TOLERANCE,
        )
        .error(worst_err, "the monodromy at rtol and rtol/100 (ρ's change), plus the averaged Jacobian's change from 48 to 96 nodes a period and with the difference step halved")
        .at_most(
            "the threshold R* lies at or below the rule's 3: the smallest R reached in the box, where averaging still applies, is ≤ 3",
            "§4.5 ¶3 (3–5×), read at its lower end: a rule that suffices at 3 suffices at 5",
            edge.ratio,
            3.0,
        )
        .error(edge.ratio * edge.averaged.bandwidth_error / edge.averaged.bandwidth, "max|λ(∂F)|'s change from 48 to 96 nodes a period, relative, times R"))
}
