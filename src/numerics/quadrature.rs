//! The mean of a `T`-periodic function over one period.
//!
//! For a smooth periodic integrand the trapezoid rule on `n` equally spaced
//! nodes is spectrally accurate (its error decays like the Fourier
//! coefficients of order `n`). When the integrand switches inside the period
//! (PWM, sawtooth, a wing flip) the period is cut at the switching phases and
//! each smooth piece gets Gauss–Legendre, which is exact for polynomial pieces
//! of degree < 2m and spectrally accurate for analytic ones.

use crate::error::{NumericsError, positive_arg};
use nalgebra::SVector;

/// Gauss–Legendre nodes and weights on `[0, 1]`.
#[derive(Debug, Clone)]
pub struct GaussLegendre {
    /// The nodes in `(0, 1)`, increasing.
    pub nodes: Vec<f64>,
    /// The weights, one per node, summing to 1.
    pub weights: Vec<f64>,
}

impl GaussLegendre {
    /// `m`-point rule (`m = 0` counts as 1; at most [`MAX_GAUSS_NODES`], checked before
    /// the `O(m²)` work), nodes by Newton's method on `P_m` from the Chebyshev-like guess
    /// `cos(π(i − 1/4)/(m + 1/2))`; accurate to round-off for m ≤ 500.
    pub fn new(m: usize) -> Result<Self, NumericsError> {
        let m = m.max(1);
        check_gauss_nodes(m)?;
        let mut nodes = vec![0.0; m];
        let mut weights = vec![0.0; m];
        for i in 0..m.div_ceil(2) {
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, z);
                for k in 2..=m {
                    let p2 = ((2 * k - 1) as f64 * z * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                let (p, pm1) = if m == 1 { (z, 1.0) } else { (p1, p0) };
                dp = m as f64 * (z * p - pm1) / (z * z - 1.0);
                let dz = p / dp;
                z -= dz;
                if dz.abs() < 1e-16 {
                    break;
                }
            }
            if m == 1 {
                z = 0.0;
                dp = 1.0;
            }
            let w = 2.0 / ((1.0 - z * z) * dp * dp);
            // Map [-1, 1] → [0, 1].
            nodes[i] = 0.5 * (1.0 - z);
            nodes[m - 1 - i] = 0.5 * (1.0 + z);
            weights[i] = 0.5 * w;
            weights[m - 1 - i] = 0.5 * w;
        }
        if m == 1 {
            nodes[0] = 0.5;
            weights[0] = 1.0;
        }
        Ok(Self { nodes, weights })
    }
}

/// A Gauss–Legendre node count against [`MAX_GAUSS_NODES`].
pub(crate) fn check_gauss_nodes(m: usize) -> Result<(), NumericsError> {
    if m > MAX_GAUSS_NODES {
        return Err(NumericsError::WorkLimit {
            limit: "quadrature::MAX_GAUSS_NODES (a constant: nodes per smooth piece)",
            needed: m as f64,
            allowed: MAX_GAUSS_NODES as f64,
        });
    }
    Ok(())
}

impl GaussLegendre {
    /// The `m`-point rule from a table built once per process (m ≤ 128), so hot
    /// loops do not pay for Newton's iterations; a larger `m` (at most
    /// [`MAX_GAUSS_NODES`]) is built for the call and dropped after it (it used to be
    /// leaked on every call).
    pub fn cached(m: usize) -> Result<std::borrow::Cow<'static, GaussLegendre>, NumericsError> {
        use std::sync::OnceLock;
        static TABLE: OnceLock<Vec<GaussLegendre>> = OnceLock::new();
        let m = m.max(1);
        if m <= 128 {
            // 1 ≤ k ≤ 128 is within the limit: the table cannot fail to build.
            let table = TABLE.get_or_init(|| {
                (0..=128)
                    .map(|k| GaussLegendre::new(k).expect("k ≤ 128 ≤ MAX_GAUSS_NODES"))
                    .collect()
            });
            Ok(std::borrow::Cow::Borrowed(&table[m]))
        } else {
            Ok(std::borrow::Cow::Owned(GaussLegendre::new(m)?))
        }
    }
}

/// Most Gauss–Legendre nodes on one piece: building the rule costs `O(m²)` and it is
/// accurate to round-off up to about 500; more is refused with a typed error.
pub const MAX_GAUSS_NODES: usize = 4096;
/// Most nodes of a [`PeriodicRule`] (the rule is stored: 16 MB at this size).
pub const MAX_RULE_NODES: usize = 1 << 20;

/// A fixed rule for the mean over one period: phases `s_i ∈ [0, 1)` and weights summing to 1.
#[derive(Debug, Clone)]
pub struct PeriodicRule {
    phases: Vec<f64>,
    weights: Vec<f64>,
}

impl PeriodicRule {
    /// About `n` nodes. Without breakpoints: the `n`-point trapezoid rule.
    /// With breakpoints (increasing phases in (0, 1)): Gauss–Legendre with
    /// `max(4, n / pieces)` points on each smooth piece.
    pub fn new(breakpoints: &[f64], n: usize) -> Result<Self, NumericsError> {
        let n = n.max(1);
        if n > MAX_RULE_NODES {
            return Err(NumericsError::InvalidArgument {
                name: "nodes",
                value: n as f64,
                reason: "at most MAX_RULE_NODES (2^20) nodes per period",
            });
        }
        super::validate_phases(breakpoints)?;
        let mut cuts = vec![0.0];
        cuts.extend_from_slice(breakpoints);
        cuts.push(1.0);
        if cuts.len() == 2 {
            let phases = (0..n).map(|k| k as f64 / n as f64).collect();
            let weights = vec![1.0 / n as f64; n];
            return Ok(Self { phases, weights });
        }
        let pieces = cuts.len() - 1;
        if n / pieces > MAX_GAUSS_NODES {
            return Err(NumericsError::InvalidArgument {
                name: "nodes",
                value: n as f64,
                reason: "at most MAX_GAUSS_NODES (4096) Gauss–Legendre nodes per piece",
            });
        }
        let gl = GaussLegendre::new((n / pieces).max(4))?;
        let mut phases = Vec::with_capacity(pieces * gl.nodes.len());
        let mut weights = Vec::with_capacity(phases.capacity());
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            for (x, wt) in gl.nodes.iter().zip(&gl.weights) {
                phases.push(a + (b - a) * x);
                weights.push((b - a) * wt);
            }
        }
        Ok(Self { phases, weights })
    }

    /// The number of nodes of the rule over one period.
    pub fn len(&self) -> usize {
        self.phases.len()
    }

    /// Whether the rule has no nodes.
    pub fn is_empty(&self) -> bool {
        self.phases.is_empty()
    }

    /// `(1/T) ∫_{t0}^{t0+T} f(t) dt` by this rule (no allocation).
    pub fn mean<const N: usize>(
        &self,
        period: f64,
        t0: f64,
        mut f: impl FnMut(f64) -> SVector<f64, N>,
    ) -> SVector<f64, N> {
        let mut acc = SVector::<f64, N>::zeros();
        for (s, w) in self.phases.iter().zip(&self.weights) {
            acc += f(t0 + s * period) * *w;
        }
        acc
    }
}

/// What an adaptive mean cost and how far it converged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadratureInfo {
    /// Nodes of the final rule.
    pub nodes: usize,
    /// Max-norm change between the last two rules (the error estimate).
    pub last_change: f64,
}

/// The mean over one period `[t0, t0 + T]`, doubling the rule from 16 nodes until
/// two successive rules agree to `tol·(1 + ‖mean‖∞)` (at most 2^16 nodes). `period` and
/// `tol` finite and > 0; `t0` finite with `64 ε |t0| ≤ tol·period`: farther from 0 the
/// node times `t0 + s·T` are resolved worse than the tolerance (at `t0 = 1e300`,
/// `T = 1` every node was `t0`), an `InvalidArgument` error.
pub fn periodic_mean<const N: usize>(
    mut f: impl FnMut(f64) -> SVector<f64, N>,
    period: f64,
    t0: f64,
    breakpoints: &[f64],
    tol: f64,
) -> Result<(SVector<f64, N>, QuadratureInfo), NumericsError> {
    positive_arg("period", period)?;
    positive_arg("tol", tol)?;
    if !(t0.is_finite() && 64.0 * f64::EPSILON * t0.abs() <= tol * period) {
        return Err(NumericsError::InvalidArgument {
            name: "t0",
            value: t0,
            reason: "must be finite with 64 ε |t0| ≤ tol·period (the nodes t0 + s·T are resolved worse than tol beyond): shift the time origin",
        });
    }
    let mut n = 16;
    let mut prev = PeriodicRule::new(breakpoints, n)?.mean(period, t0, &mut f);
    let mut evals = n;
    let mut change = f64::INFINITY;
    while n < 1 << 16 {
        n *= 2;
        let rule = PeriodicRule::new(breakpoints, n)?;
        evals += rule.len();
        let next = rule.mean(period, t0, &mut f);
        if !next.iter().all(|v| v.is_finite()) {
            return Err(NumericsError::InvalidArgument {
                name: "integrand",
                value: f64::NAN,
                reason: "not finite at a quadrature node",
            });
        }
        change = (next - prev).amax();
        if change <= tol * (1.0 + next.amax()) {
            return Ok((
                next,
                QuadratureInfo {
                    nodes: rule.len(),
                    last_change: change,
                },
            ));
        }
        prev = next;
    }
    Err(NumericsError::NotConverged {
        what: "periodic mean",
        change,
        evaluations: evals,
    })
}
