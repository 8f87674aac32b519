//! Rigorous enclosures of `sin` and `cos` on intervals, without MPFR: argument
//! reduction by an enclosure of 2π, then the Taylor polynomial of degree 2M + 1 with
//! its Lagrange remainder `|y|^{2M+3}/(2M+3)!` (alternating, so bounded by the first
//! dropped term's magnitude). Results are intersected with [−1, 1].

use super::ring::point;
use inari::{Interval, const_interval};

/// Terms of the series: with |y| ≤ 4 after reduction, 4^41/41! < 1e-24.
const TERMS: usize = 20;

fn reduce(x: Interval) -> Interval {
    let k = (x.mid() / std::f64::consts::TAU).round();
    if k == 0.0 || !k.is_finite() {
        x
    } else {
        x - point(k) * Interval::TAU
    }
}

fn series(y: Interval, odd: bool) -> Interval {
    // Σ (−1)^j y^{2j+o}/(2j+o)!, terms by recurrence: term_j = term_{j−1}·(−y²)/((n−1)n).
    let y2 = y.sqr();
    let mut term = if odd { y } else { point(1.0) };
    let mut n = if odd { 1.0 } else { 0.0 };
    let mut sum = term;
    for _ in 0..TERMS {
        n += 2.0;
        term = -(term * y2) / point((n - 1.0) * n);
        sum += term;
    }
    // Remainder: the next term's magnitude on |y| ≤ mag(y).
    n += 2.0;
    let mut r = point(y.mag());
    let mut f = point(1.0);
    let mut k = 1.0;
    let mut pw = point(1.0);
    while k <= n {
        pw *= r;
        f *= point(k);
        k += 1.0;
    }
    r = pw / f;
    let rem = Interval::try_from((-r.sup(), r.sup())).unwrap_or(Interval::ENTIRE);
    (sum + rem).intersection(const_interval!(-1.0, 1.0))
}

/// An enclosure of `sin(x)` over the interval `x`.
pub fn sin(x: Interval) -> Interval {
    if x.is_empty() || !x.inf().is_finite() || !x.sup().is_finite() || x.wid() >= 3.0 {
        return const_interval!(-1.0, 1.0);
    }
    series(reduce(x), true)
}

/// An enclosure of `cos(x)` over the interval `x`.
pub fn cos(x: Interval) -> Interval {
    if x.is_empty() || !x.inf().is_finite() || !x.sup().is_finite() || x.wid() >= 3.0 {
        return const_interval!(-1.0, 1.0);
    }
    series(reduce(x), false)
}
