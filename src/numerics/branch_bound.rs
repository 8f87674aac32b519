//! Best-first branch and bound: a proven lower bound on the minimum of a function
//! over a box, from bounds on its partial slopes.
//!
//! On a sub-box with centre `c` and edges `h_j`, a function `g` whose slope along
//! coordinate `j` is at most `L_j` on the box satisfies `g(p) ≥ g(c) − Σ_j L_j h_j/2`
//! (mean-value theorem, coordinate by coordinate). The box with the smallest such
//! bound is split in two across the edge with the largest `L_j h_j`, until a stop
//! rule holds. Rounding in these sums is ~1e-16 relative: far below the margins that
//! the crate certifies with it, and not enclosed (this is not interval arithmetic).

use crate::error::NumericsError;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// What the search proved and found.
#[derive(Debug, Clone, PartialEq)]
pub struct MinimumBounds {
    /// Proven: `g ≥ lower` on the whole box (may be ≤ 0 for a distance: nothing proven).
    pub lower: f64,
    /// Attained: some centre `c` has `g(c) = upper`.
    pub upper: f64,
    /// Boxes evaluated.
    pub boxes: usize,
}

/// When to stop: `lower ≥ lower_over_upper · upper` (a certificate), `upper ≤ reached`,
/// or `budget` boxes evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stop {
    /// Stop once the certified lower bound is at least this fraction of the best value
    /// found (dimensionless).
    pub lower_over_upper: f64,
    /// Stop once a value at or below this is attained (the units of `g`).
    pub reached: f64,
    /// Stop after this many boxes evaluated.
    pub budget: usize,
}

struct Cell {
    lb: f64,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// The slope bounds on this cell: they choose the edge to split.
    slopes: Vec<f64>,
}
impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.lb == o.lb
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    // Min-heap on the lower bound.
    fn cmp(&self, o: &Self) -> Ordering {
        o.lb.total_cmp(&self.lb)
    }
}

/// Bounds `min g` over the box `[lo, hi]` (`lo` and `hi` of the same length, else an
/// `InvalidArgument` error before any evaluation). `value(c)` is `g` at a point; `slopes(lo, hi,
/// out)` writes `out[j] ≥ sup |∂g/∂p_j|` over the sub-box (any rigorous over-estimate).
pub fn minimize_lipschitz(
    lo: Vec<f64>,
    hi: Vec<f64>,
    mut value: impl FnMut(&[f64]) -> f64,
    mut slopes: impl FnMut(&[f64], &[f64], &mut [f64]),
    stop: Stop,
) -> Result<MinimumBounds, NumericsError> {
    if hi.len() != lo.len() {
        return Err(NumericsError::InvalidArgument {
            name: "hi (its length)",
            value: hi.len() as f64,
            reason: "must equal the length of lo (one interval per coordinate)",
        });
    }
    let d = lo.len();
    let mut upper = f64::INFINITY;
    let mut make = |lo: Vec<f64>, hi: Vec<f64>, upper: &mut f64| -> Cell {
        let c: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| 0.5 * (a + b)).collect();
        let dist = value(&c);
        *upper = upper.min(dist);
        let mut cols = vec![0.0; d];
        slopes(&lo, &hi, &mut cols);
        let spread: f64 = (0..d).map(|j| cols[j] * (hi[j] - lo[j]) * 0.5).sum();
        Cell {
            lb: dist - spread,
            lo,
            hi,
            slopes: cols,
        }
    };
    let mut heap = BinaryHeap::new();
    heap.push(make(lo, hi, &mut upper));
    let mut boxes = 1;
    while let Some(cell) = heap.pop() {
        if cell.lb >= stop.lower_over_upper * upper || upper <= stop.reached || boxes >= stop.budget
        {
            return Ok(MinimumBounds {
                lower: cell.lb,
                upper,
                boxes,
            });
        }
        // Split across the edge with the largest slope × width.
        let w = |j: usize| cell.slopes[j] * (cell.hi[j] - cell.lo[j]);
        let j = (0..d).max_by(|&a, &b| w(a).total_cmp(&w(b))).unwrap_or(0);
        let mid = 0.5 * (cell.lo[j] + cell.hi[j]);
        let (mut hi1, mut lo2) = (cell.hi.clone(), cell.lo.clone());
        hi1[j] = mid;
        lo2[j] = mid;
        heap.push(make(cell.lo, hi1, &mut upper));
        heap.push(make(lo2, cell.hi, &mut upper));
        boxes += 2;
    }
    Ok(MinimumBounds {
        lower: f64::NEG_INFINITY,
        upper,
        boxes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_the_minimum_of_a_shifted_paraboloid() {
        // g(x, y) = (x − 0.3)² + (y + 0.2)² + 0.1 on [−1, 1]²: min 0.1, |∂g/∂x| ≤ 2 max|x − 0.3|.
        let g = |p: &[f64]| (p[0] - 0.3).powi(2) + (p[1] + 0.2).powi(2) + 0.1;
        let slopes = |lo: &[f64], hi: &[f64], out: &mut [f64]| {
            out[0] = 2.0 * (lo[0] - 0.3).abs().max((hi[0] - 0.3).abs());
            out[1] = 2.0 * (lo[1] + 0.2).abs().max((hi[1] + 0.2).abs());
        };
        let stop = Stop {
            lower_over_upper: 0.99,
            reached: 0.0,
            budget: 100_000,
        };
        let b = minimize_lipschitz(vec![-1.0, -1.0], vec![1.0, 1.0], g, slopes, stop).unwrap();
        assert!(b.lower <= 0.1 && b.lower >= 0.099 * 0.99, "{b:?}");
        assert!(b.upper >= 0.1 && b.upper <= 0.1 / 0.99 + 1e-12, "{b:?}");
    }
}
