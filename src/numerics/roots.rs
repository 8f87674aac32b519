//! Roots of scalar functions: real roots of a cubic in closed form, and a
//! bracketed Newton iteration with a bisection safeguard.

use std::f64::consts::PI;

/// Real roots of `c3 x³ + c2 x² + c1 x + c0` (finite coefficients, c3 ≠ 0), ascending,
/// Newton-polished. Outside that domain (c3 = 0, NaN, ∞) the roots are NaN or ∞: NaN in,
/// NaN out, a plain value by design (the callers pass validated coefficients).
pub fn real_cubic_roots(c3: f64, c2: f64, c1: f64, c0: f64) -> Vec<f64> {
    let (a, b, c) = (c2 / c3, c1 / c3, c0 / c3);
    // The roots' scale: beyond 2^±100 the formulas' squares and cubes under- or overflow
    // (−x³ + 1e-300 gave the root 0, −x³ + 5e-324 x gave NaN), so solve for y = x/s with
    // s a power of two (exact) and O(1) coefficients.
    let m = a.abs().max(b.abs().sqrt()).max(c.abs().cbrt());
    // (m = 0 is x³ = 0, which the formulas below solve exactly.)
    if m > 0.0 && m.is_finite() && !(2f64.powi(-100)..=2f64.powi(100)).contains(&m) {
        let s = 2f64.powi(m.log2().floor() as i32);
        return real_cubic_roots(1.0, a / s, b / s / s, c / s / s / s)
            .into_iter()
            .map(|y| y * s)
            .collect();
    }
    // Depressed cubic t³ + p t + q with x = t − a/3.
    let p = b - a * a / 3.0;
    let q = 2.0 * a.powi(3) / 27.0 - a * b / 3.0 + c;
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    let shift = -a / 3.0;
    let mut roots = if disc > 0.0 {
        let s = disc.sqrt();
        vec![(-q / 2.0 + s).cbrt() + (-q / 2.0 - s).cbrt() + shift]
    } else if p == 0.0 {
        vec![shift]
    } else {
        let r = 2.0 * (-p / 3.0).sqrt();
        let arg = (3.0 * q / (p * r)).clamp(-1.0, 1.0);
        let theta = arg.acos() / 3.0;
        (0..3)
            .map(|k| r * (theta - 2.0 * PI * k as f64 / 3.0).cos() + shift)
            .collect()
    };
    for x in roots.iter_mut() {
        for _ in 0..3 {
            let f = ((c3 * *x + c2) * *x + c1) * *x + c0;
            let df = (3.0 * c3 * *x + 2.0 * c2) * *x + c1;
            if df != 0.0 && (f / df).is_finite() {
                *x -= f / df;
            }
        }
    }
    roots.sort_by(f64::total_cmp);
    roots.dedup_by(|x, y| (*x - *y).abs() <= 1e-12 * (1.0 + y.abs()));
    roots
}

/// The root of `f` (value, derivative) in `[a, b]`, where `f` changes sign and `f(a) = fa`:
/// Newton's method from the bisection point, falling back to bisection whenever a
/// step leaves the bracket, to `|Δx| ≤ 1e-15` or a bracket of 4 ulps. A step landing
/// within 1e-12 outside the bracket is pulled onto its end, so a root that sits on an
/// end to round-off (a sample point that is itself the root) is found there.
/// At most 64 iterations: the bracket halves at least every other one.
pub fn newton_bracketed(f: impl Fn(f64) -> (f64, f64), mut a: f64, mut b: f64, fa: f64) -> f64 {
    const SLACK: f64 = 1e-12;
    let neg_at_a = fa < 0.0;
    let mut x = 0.5 * (a + b);
    for _ in 0..64 {
        let (fx, dfx) = f(x);
        if fx == 0.0 {
            return x;
        }
        // Keep [a, b] a bracket.
        if (fx < 0.0) == neg_at_a {
            a = x;
        } else {
            b = x;
        }
        let newton = x - fx / dfx;
        let next = if newton >= a - SLACK && newton <= b + SLACK {
            newton.clamp(a, b)
        } else {
            // Also taken when the step is not finite (dfx = 0).
            0.5 * (a + b)
        };
        if (next - x).abs() <= 1e-15 || b - a <= 4.0 * f64::EPSILON {
            return next;
        }
        x = next;
    }
    x
}
