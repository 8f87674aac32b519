//! Computer-assisted proofs for chapter 4's periodic orbits (issue #12): interval
//! arithmetic over `inari` (IEEE 1788), a validated Taylor integrator, Krawczyk's
//! operator for existence and uniqueness, enclosures of the orbit's size and of its
//! monodromy matrix; and, for Example 4.3.3's PWM loop, whose feedback is not
//! Lipschitz at its orbit, a contraction proof by homogeneity ([`homogeneous`]).
//!
//! A model is written once as a [`field::CertifiedField`], generic over the number
//! type ([`ring::Ring`]: `f64`, intervals, Taylor series, duals); the floating-point
//! path evaluates the same expression on `f64`.
//!
//! Nothing here is a tolerance: every number a proof reports is an outward-rounded
//! enclosure, and a failure is an error, never a weaker claim.

pub mod elementary;
pub mod field;
pub mod homogeneous;
pub mod integrate;
pub mod orbit;
pub mod ring;
pub mod series;
pub mod trig;
