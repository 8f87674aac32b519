//! A rigorous `exp` on intervals without MPFR (inari's transcendental functions need
//! its `gmp` feature): `exp(x) = exp(x/2^k)^(2^k)` with `|x/2^k| ≤ 1/8`, the Taylor
//! polynomial of degree 16 and its Lagrange remainder `|y|^17/17! · e^{|y|}`
//! (`e^{1/8} < 2`), then `k` outward-rounded squarings.

use super::ring::point;
use inari::Interval;

/// Degree of the Taylor polynomial: `(1/8)^17/17! · 2 < 1e-29`.
const DEGREE: u32 = 16;

fn exp_point(x: f64) -> Interval {
    if !x.is_finite() || x.abs() > 700.0 {
        return Interval::ENTIRE;
    }
    let mut k = 0;
    while x.abs() / f64::powi(2.0, k) > 0.125 {
        k += 1;
    }
    // Division by a power of two is exact in binary floating point.
    let y = point(x / f64::powi(2.0, k));
    let mut term = point(1.0);
    let mut sum = point(1.0);
    for n in 1..=DEGREE {
        term = term * y / point(f64::from(n));
        sum += term;
    }
    let mut r = point(y.mag());
    let mut pw = point(1.0);
    let mut fact = point(1.0);
    for n in 1..=DEGREE + 1 {
        pw *= r;
        fact *= point(f64::from(n));
    }
    r = pw / fact * point(2.0);
    let rem = Interval::try_from((-r.sup(), r.sup())).unwrap_or(Interval::ENTIRE);
    let mut e = sum + rem;
    for _ in 0..k {
        e = e.sqr();
    }
    e
}

/// An enclosure of `exp(x)` over the interval `x` (empty for an empty `x`; beyond
/// |x| ≤ 700 the ends are 0 or +∞, which still enclose).
pub fn exp(x: Interval) -> Interval {
    if x.is_empty() {
        return Interval::EMPTY;
    }
    let lo = if x.inf() < -700.0 || x.inf().is_nan() {
        0.0
    } else {
        exp_point(x.inf()).inf().max(0.0)
    };
    let hi = if x.sup() > 700.0 || x.sup().is_nan() {
        f64::INFINITY
    } else {
        exp_point(x.sup()).sup()
    };
    Interval::try_from((lo, hi)).unwrap_or(Interval::ENTIRE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encloses_f64_exp() {
        for x in [
            -700.0, -30.5, -1.0, -1e-9, 0.0, 1e-300, 0.3, 1.0, 2.5, 100.0, 699.0,
        ] {
            let e = exp(point(x));
            let f = f64::exp(x);
            assert!(
                e.inf() <= f * (1.0 + 4e-16) && f * (1.0 - 4e-16) <= e.sup(),
                "{x}"
            );
            // k squarings double the relative radius k times: 2^13·2⁻⁵³ at |x| = 700.
            assert!(e.wid() <= 1e-9 * f.max(f64::MIN_POSITIVE), "{x}: {e:?}");
            if x.abs() <= 1.0 {
                assert!(e.wid() <= 1e-13 * f, "{x}: {e:?}");
            }
        }
        assert!(exp(point(1.0)).contains(std::f64::consts::E));
        let w = exp(Interval::try_from((-1.0, 1.0)).unwrap());
        assert!(w.inf() < (-1.0f64).exp() && w.sup() > std::f64::consts::E);
        assert!(exp(Interval::EMPTY).is_empty());
        assert_eq!(exp(Interval::ENTIRE).inf(), 0.0);
    }
}
