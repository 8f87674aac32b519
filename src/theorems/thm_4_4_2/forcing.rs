//! §4.5's forcing-frequency rule on chapter 4's examples (row R4-137): "averaging theory can
//! be applied to systems for which the frequency of the forcing is at least 3–5 times larger
//! than the bandwidth of the slow system".
//!
//! Tested as E53 tested the separation rule: the slow system's bandwidth is the averaged
//! design's decay rate, 2/s in both examples (`x̄' = (1 − x̄)² − 1`); the forcing frequency is
//! the input's angular frequency `ω` (rad/s); `R = ω/2`. "Can be applied" is read as the
//! exact loop's slowest Floquet rate `−ln ρ/period` within 10 % of the design's 2/s.
//!
//! - Example 4.3.1, (4.18): `x' = 2(1 − x)² cos²(2πt/T) − 1`, `ω = 2π/T`.
//! - Example 4.4.1, (4.42) at `ε = 0.05` (`1/ε` = 10× the loop's rate, the separated regime),
//!   `ω = 1/T` (the forcing `sin(t/T)`), whose averaged design (4.44) has rates 2 and `1/ε − 2`.
//! - Example 4.3.2 needs no sweep: its closed loop is `x' = (1 − x)² − 1` at every `t`, so the
//!   exact rate equals the design's at every forcing frequency (the rule is not needed there).
//!
//! The threshold `R*` (the least ratio above which the rate stays within 10 %) is located by
//! bisection in `ln R` between a scanned ratio that fails and the next that holds.

use super::input::relative_rate;
use crate::error::Error;
use crate::evidence::Evidence;
use crate::model::catalogue::{Ex441, ex_4_3_1};
use crate::numerics::periodic_orbit::{
    ShootingOptions, find_periodic_orbit, spectral_radius_with_error,
};
use nalgebra::{Vector1, Vector2};
use std::f64::consts::PI;

/// Which example.
#[derive(Clone, Copy)]
enum Example {
    /// Example 4.3.1 at `T = π/R`.
    Ex431,
    /// Example 4.4.1 at the given `ε`, `T = 1/(2R)`.
    Ex441(f64),
}

/// The exact loop's slowest rate over the design's 2/s at ratio `r`, and its error.
fn rel_rate(ex: Example, r: f64) -> Result<(f64, f64), Error> {
    let sh = ShootingOptions::default();
    match ex {
        Example::Ex431 => {
            let f = ex_4_3_1(PI / r)?;
            let orb = find_periodic_orbit(&f, &Vector1::zeros(), &sh)?;
            let rho = spectral_radius_with_error(&f, &orb, &sh, 100.0)?;
            Ok(relative_rate(&rho, orb.period))
        }
        Example::Ex441(eps) => {
            let f = Ex441::new(eps, 1.0 / (2.0 * r))?;
            let orb = find_periodic_orbit(&f, &Vector2::new(0.0, f.slow_manifold(0.0, 0.0)), &sh)?;
            let rho = spectral_radius_with_error(&f, &orb, &sh, 100.0)?;
            Ok(relative_rate(&rho, orb.period))
        }
    }
}

/// The scanned ratios.
const RATIOS: [f64; 12] = [
    0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 10.0, 20.0, 50.0, 100.0,
];

/// A scan: `(R, rate / 2, its error)` per scanned ratio.
type Scan = Vec<(f64, f64, f64)>;

/// The rule fails at a point: the rate is off by more than 10 %, or there is no orbit (NaN).
fn fails(rel: f64) -> bool {
    rel.is_nan() || (rel - 1.0).abs() > 0.1
}

/// One example's scan and threshold: `(scan, R*, its error)`; `R* = NaN` if no scanned ratio
/// fails, `∞` if none holds.
fn threshold(ex: Example) -> Result<(Scan, f64, f64), Error> {
    let mut scan = Vec::new();
    for r in RATIOS {
        // No orbit found (shooting fails) counts as failing the rule: rate NaN.
        let (rel, err) = rel_rate(ex, r).unwrap_or((f64::NAN, 0.0));
        scan.push((r, rel, err));
    }
    // The last failing ratio: above it every scanned ratio holds.
    let last_fail = scan.iter().rposition(|(_, rel, _)| fails(*rel));
    let Some(i) = last_fail else {
        return Ok((scan, f64::NAN, 0.0));
    };
    if i + 1 == scan.len() {
        return Ok((scan, f64::INFINITY, 0.0));
    }
    let (mut lo, mut hi) = (scan[i].0.ln(), scan[i + 1].0.ln());
    let mut worst_err = scan[i].2.max(scan[i + 1].2);
    for _ in 0..12 {
        let mid = 0.5 * (lo + hi);
        let (rel, err) = rel_rate(ex, mid.exp()).unwrap_or((f64::NAN, 0.0));
        worst_err = worst_err.max(err);
        if fails(rel) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // The bracket's half-width in R; the rate's own error moves the crossing by err/|slope|,
    // bounded by the slope between the bracketing scan points.
    let slope = ((scan[i + 1].1 - scan[i].1) / (scan[i + 1].0 - scan[i].0)).abs();
    let r_star = (0.5 * (lo + hi)).exp();
    let bracket = 0.5 * (hi.exp() - lo.exp());
    let from_rate = if slope > 0.0 {
        worst_err / slope
    } else {
        f64::INFINITY
    };
    Ok((scan, r_star, bracket + from_rate))
}

/// §4.5's 3–5× forcing-frequency rule on Examples 4.3.1 and 4.4.1.
pub fn forcing_ratio_check() -> Result<Evidence, Error> {
    let mut e = Evidence::new(
        "sec-4.5/forcing-ratio/examples",
        "§4.5: averaging applies once the forcing frequency is 3–5 times the slow system's bandwidth. Measured as the least ratio R = ω/2 above which the exact loop's slowest Floquet rate is within 10 % of the averaged design's 2/s: Example 4.3.1 meets it at every R ≥ 0.25 (the rule is conservative there), Example 4.4.1 at ε = 0.02 likewise, but Example 4.4.1 at ε = 0.1 (Figure 4.9's) only from R* ≈ 7.1: at Figure 4.9's T = 0.1 (R = 5) its loop decays 1.18 times faster than the design",
    )
    .erratum("E56")
    .reading("bandwidth of the slow system = the averaged design's decay rate 2/s; forcing frequency = the input's ω in rad/s (2π/T in 4.3.1, 1/T in 4.4.1, whose forcing is sin(t/T)); 'can be applied' = slowest Floquet rate within 10 % of 2/s (as E53); R scanned over 0.25 … 100, R* bisected (12 halvings in ln R) between the last failing scanned ratio and the next; Example 4.3.2's loop is time-invariant, its rate 2/s at every T");
    let src = "§4.5's rule of thumb; 10 % a chosen reading of 'can be applied' (as E53)";
    let err_how = "monodromy at rtol and rtol/100 (periodic_orbit::spectral_radius_with_error), over ρ·period";
    for (name, ex) in [
        ("4.3.1", Example::Ex431),
        ("4.4.1 (ε = 0.1)", Example::Ex441(0.1)),
        ("4.4.1 (ε = 0.02)", Example::Ex441(0.02)),
    ] {
        let (scan, r_star, err) = threshold(ex)?;
        for (r, rel, _) in &scan {
            e = e.figure(format!("{name}: slowest rate / 2 at R = {r}"), *rel);
        }
        e = if r_star.is_nan() {
            // Every scanned ratio holds: R* is below the scan.
            e.figure(
                format!("{name}: threshold R* at most (every scanned R holds)"),
                RATIOS[0],
            )
        } else {
            e.figure(format!("{name}: threshold R*"), r_star)
                .figure(format!("{name}: its error"), err)
        };
        let at = |r: f64| {
            scan.iter()
                .find(|p| p.0 == r)
                .copied()
                .unwrap_or((r, f64::NAN, 0.0))
        };
        if name.contains("0.1") {
            let (_, rel5, err5) = at(5.0);
            let (_, rel10, err10) = at(10.0);
            e = e
                .above(format!("{name} at R = 5 (Figure 4.9's T = 0.1): |slowest rate / 2 − 1| > 0.1, the rule fails"), "E56: measured", (rel5 - 1.0).abs(), 0.1)
                .error(err5, err_how)
                .within(format!("{name} at R = 10: slowest rate / 2 within 0.1 of 1"), src, rel10, 1.0, 0.1)
                .error(err10, err_how)
                .above(format!("{name}: the threshold R* lies above 5"), "E56: the rule's 3–5× does not suffice here", r_star, 5.0)
                .error(err, "the bisection bracket's half-width plus the rate's error over the local slope of the scan");
        } else {
            for r in [0.25, 3.0, 5.0] {
                let (_, rel, er) = at(r);
                e = e
                    .within(
                        format!("{name} at R = {r}: slowest rate / 2 within 0.1 of 1"),
                        src,
                        rel,
                        1.0,
                        0.1,
                    )
                    .error(er, err_how);
            }
        }
    }
    Ok(e)
}
