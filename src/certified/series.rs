//! Truncated Taylor series `Σ_{j<P} c_j τʲ` with coefficients in a ring: the
//! arithmetic of the interval Taylor method (Moore 1966). Products are Cauchy
//! products truncated at degree `P − 1`; everything of higher degree is dropped, so a
//! series is exact in its first `P` coefficients whenever its factors are.
//!
//! `n` counts the leading coefficients that are known (the rest are not yet computed,
//! stored as 0): a sum or product is known to `min(n_a, n_b)`, and only those are
//! computed. A constant is known to all `P` (its higher coefficients are exactly 0).
//! The Picard iteration of the integrator fixes one coefficient per pass, so this
//! cuts its cost from `P³/2` to `P³/6` interval operations.

use super::ring::Ring;
use inari::Interval;
use std::ops::{Add, Mul, Neg, Sub};

/// A truncated Taylor series `Σ_{j<P} c[j] τʲ` over a [`Ring`], of which the first `n`
/// coefficients are known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Series<R, const P: usize> {
    /// The coefficients `c[j]` of `τʲ`.
    pub c: [R; P],
    /// Known leading coefficients (1 ≤ n ≤ P).
    pub n: usize,
    /// A constant (only `c[0]` nonzero, exactly): products with it cost `O(n)`.
    pub constant: bool,
}

impl<R: Ring, const P: usize> Series<R, P> {
    /// The constant series `v` (only `c[0]` nonzero, all `P` coefficients known).
    pub fn constant_series(v: R) -> Self {
        let mut c: [R; P] = std::array::from_fn(|_| R::zero());
        c[0] = v;
        Self {
            c,
            n: P,
            constant: true,
        }
    }
    /// A series with all `P` coefficients known.
    pub fn full(c: [R; P]) -> Self {
        Self {
            c,
            n: P,
            constant: false,
        }
    }
    /// Exactly the zero series.
    fn is_zero_series(&self) -> bool {
        self.constant && self.c[0].is_zero()
    }
    /// `c·self` for a constant `c` (`O(n)`; the zero series when `c` is exactly 0).
    fn scaled(&self, c: &R) -> Self {
        if c.is_zero() {
            return Self::constant_series(R::zero());
        }
        let mut out = self.c.clone();
        for a in out.iter_mut().take(self.n) {
            *a = c.clone() * a.clone();
        }
        Self {
            c: out,
            n: self.n,
            constant: self.constant,
        }
    }
}

impl<R: Ring, const P: usize> Add for Series<R, P> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        if o.is_zero_series() {
            return self;
        }
        if self.is_zero_series() {
            return o;
        }
        let n = self.n.min(o.n);
        let mut c = self.c;
        for (a, b) in c.iter_mut().zip(o.c).take(n) {
            *a = a.clone() + b;
        }
        Self {
            c,
            n,
            constant: self.constant && o.constant,
        }
    }
}

impl<R: Ring, const P: usize> Sub for Series<R, P> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        if o.is_zero_series() {
            return self;
        }
        let n = self.n.min(o.n);
        let mut c = self.c;
        for (a, b) in c.iter_mut().zip(o.c).take(n) {
            *a = a.clone() - b;
        }
        Self {
            c,
            n,
            constant: self.constant && o.constant,
        }
    }
}

impl<R: Ring, const P: usize> Mul for Series<R, P> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        if self.constant {
            return o.scaled(&self.c[0]);
        }
        if o.constant {
            return self.scaled(&o.c[0]);
        }
        let n = self.n.min(o.n);
        let c = std::array::from_fn(|k| {
            if k >= n {
                return R::zero();
            }
            let mut s = self.c[0].clone() * o.c[k].clone();
            for j in 1..=k {
                s = s + self.c[j].clone() * o.c[k - j].clone();
            }
            s
        });
        Self {
            c,
            n,
            constant: false,
        }
    }
}

impl<R: Ring, const P: usize> Neg for Series<R, P> {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            c: self.c.map(|x| -x),
            n: self.n,
            constant: self.constant,
        }
    }
}

impl<R: Ring, const P: usize> Ring for Series<R, P> {
    fn constant(v: f64) -> Self {
        Self::constant_series(R::constant(v))
    }
    fn is_zero(&self) -> bool {
        self.is_zero_series()
    }
    fn enclosure(v: Interval) -> Self {
        Self::constant_series(R::enclosure(v))
    }
}
