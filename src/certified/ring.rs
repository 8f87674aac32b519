//! The number types a certified field is evaluated over: `f64` (the floating-point
//! path), [`Interval`] (enclosures), truncated Taylor series of either
//! ([`super::series::Series`]) and first-order duals ([`Dual`], for the variational
//! equation). A field written once against [`Ring`] runs on all of them.

use inari::Interval;
use std::ops::{Add, Mul, Neg, Sub};

/// A commutative ring with the model's constants embedded.
///
/// `constant(c)` must enclose the real number `c` exactly (an `f64` is exact in every
/// type here); constants that are not f64 numbers (π, 1/3) are passed to the field as
/// enclosures instead (through [`Ring::enclosure`], as the catalogue's fields pass `ω`).
pub trait Ring:
    Clone + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Neg<Output = Self>
{
    /// An enclosure of the real number `c` (exact for every type here).
    fn constant(c: f64) -> Self;
    /// An enclosure of a real number given as an interval (the midpoint for `f64`).
    fn enclosure(c: Interval) -> Self;
    /// The exact zero.
    fn zero() -> Self {
        Self::constant(0.0)
    }
    /// Exactly zero (not merely containing 0): products with it are skipped, which is
    /// what makes the duals of lifted constants free. `false` when unknown.
    fn is_zero(&self) -> bool {
        false
    }
}

impl Ring for f64 {
    fn constant(c: f64) -> Self {
        c
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
    fn enclosure(c: Interval) -> Self {
        c.mid()
    }
}

/// The point interval `[x, x]` (`x` finite).
pub fn point(x: f64) -> Interval {
    Interval::try_from((x, x)).unwrap_or(Interval::ENTIRE)
}

impl Ring for Interval {
    fn constant(c: f64) -> Self {
        point(c)
    }
    fn is_zero(&self) -> bool {
        self.inf() == 0.0 && self.sup() == 0.0
    }
    fn enclosure(c: Interval) -> Self {
        c
    }
}

/// `v + Σ dᵢ εᵢ` with `εᵢεⱼ = 0`: forward-mode derivatives along `N` directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<R, const N: usize> {
    /// The value `v`.
    pub v: R,
    /// The derivatives `dᵢ` along the `N` directions.
    pub d: [R; N],
}

impl<R: Ring, const N: usize> Dual<R, N> {
    /// The constant `v` (zero derivatives).
    pub fn lift(v: R) -> Self {
        Self {
            v,
            d: std::array::from_fn(|_| R::zero()),
        }
    }
}

impl<R: Ring, const N: usize> Add for Dual<R, N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = a.clone() + b;
        }
        Self { v: self.v + o.v, d }
    }
}

impl<R: Ring, const N: usize> Sub for Dual<R, N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for (a, b) in d.iter_mut().zip(o.d) {
            *a = a.clone() - b;
        }
        Self { v: self.v - o.v, d }
    }
}

// The product rule: a sum inside `mul` is what it is.
#[allow(clippy::suspicious_arithmetic_impl)]
impl<R: Ring, const N: usize> Mul for Dual<R, N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let d = std::array::from_fn(|i| {
            self.v.clone() * o.d[i].clone() + self.d[i].clone() * o.v.clone()
        });
        Self { v: self.v * o.v, d }
    }
}

impl<R: Ring, const N: usize> Neg for Dual<R, N> {
    type Output = Self;
    fn neg(self) -> Self {
        Self {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}

impl<R: Ring, const N: usize> Ring for Dual<R, N> {
    fn constant(c: f64) -> Self {
        Self::lift(R::constant(c))
    }
    fn is_zero(&self) -> bool {
        self.v.is_zero() && self.d.iter().all(|d| d.is_zero())
    }
    fn enclosure(c: Interval) -> Self {
        Self::lift(R::enclosure(c))
    }
}
