//! Sup-norm distances between two trajectories sampled on a common grid, and a sup
//! over a continuous trajectory as an interval `[lower, upper]`: a sampled maximum
//! alone runs low, the direction that helps every `≤` bound pass.

use super::integrate::check_grid_len;
use crate::error::{NumericsError, positive_arg};

/// A grid on `[0, t_end]` with `per_period` points per `period` (at least `min_points`),
/// ending at `t_end` exactly. `t_end` finite (a negative one runs backwards), `period`
/// finite and > 0 (in the same time unit); at most
/// [`MAX_GRID_POINTS`](super::integrate::MAX_GRID_POINTS) points, checked before anything
/// is allocated (`t_end = 12`, `period = 1e-9` would be 3.8e11 points).
///
/// With 32 points per period the sampled sup of a sinusoid underestimates the
/// true sup by at most `1 − cos(π/32) ≈ 0.5 %`, the same fraction at every `T`,
/// so fitted orders are unaffected.
pub fn sample_times(
    t_end: f64,
    period: f64,
    per_period: usize,
    min_points: usize,
) -> Result<Vec<f64>, NumericsError> {
    if !t_end.is_finite() {
        return Err(NumericsError::InvalidArgument {
            name: "t_end",
            value: t_end,
            reason: "must be finite",
        });
    }
    positive_arg("period", period)?;
    // In f64 first: the count may not fit a usize.
    let by_period = (t_end.abs() / period * per_period as f64).ceil();
    let n = by_period.max(min_points as f64).max(1.0);
    check_grid_len(n + 1.0)?;
    let n = n as usize;
    let mut ts: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
    // `t_end·n/n` may miss `t_end` by an ulp: the documented end is `t_end` itself.
    ts[n] = t_end;
    Ok(ts)
}

/// Largest distance `d(a_i, b_i)` and the time at which it occurs.
pub fn sup_distance<A, B>(
    times: &[f64],
    a: &[A],
    b: &[B],
    mut d: impl FnMut(&A, &B) -> f64,
) -> (f64, f64) {
    let mut best = (0.0, times.first().copied().unwrap_or(0.0));
    for ((t, x), y) in times.iter().zip(a).zip(b) {
        let v = d(x, y);
        if v > best.0 || v.is_nan() {
            best = (v, *t);
        }
    }
    best
}

/// `sup_t g(x(t))` of a continuous trajectory as an interval: `lower` is attained at a
/// sample, `upper` is an estimated upper end for what lies between samples (through a
/// slope bound taken as [`SLOPE_SAFETY`] times the sampled speeds: an estimate, not an
/// enclosure; the certified path of interval arithmetic is what encloses).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupBound {
    /// The largest sampled value of `g` (attained at `at`).
    pub lower: f64,
    /// The estimated upper end between samples (not an enclosure; see the type's doc).
    pub upper: f64,
    /// Time of the sample attaining `lower`.
    pub at: f64,
}

impl SupBound {
    /// Half the width, `(upper − lower)/2`: the error of the midpoint.
    pub fn half_width(&self) -> f64 {
        0.5 * (self.upper - self.lower)
    }
}

/// Factor on the larger end speed that bounds the speed between two samples. The
/// sampling grids here resolve the trajectory (≥ 32 samples per period, and the
/// intervals near the sup are refined 16-fold), so the speed changes little within an
/// interval; a factor 2 covers a change of 100 %. An estimate, not an enclosure.
pub const SLOPE_SAFETY: f64 = 2.0;

/// The bound on one interval `[t_k, t_{k+1}]` of length `h` for a 1-Lipschitz `g`
/// (a Euclidean distance): `g(x(t)) ≤ min(g_k + (t − t_k)L, g_{k+1} + (t_{k+1} − t)L)`,
/// whose largest value is `(g_k + g_{k+1} + hL)/2`, with `L = SLOPE_SAFETY·max(s_k, s_{k+1})`
/// and `s` the speeds `‖x'‖` at the samples.
pub fn interval_upper(h: f64, g: (f64, f64), s: (f64, f64)) -> f64 {
    let l = SLOPE_SAFETY * s.0.max(s.1);
    // Never below the larger end value (hL may be tiny against |g_k − g_{k+1}|).
    (0.5 * (g.0 + g.1 + h * l)).max(g.0.max(g.1))
}

/// [`SupBound`] from samples `(t_k, g_k, s_k)` (values of `g` and speeds), refining the
/// intervals that could hold the sup with `refine(k)`, which returns samples strictly
/// inside `[t_k, t_{k+1}]` plus both ends. A NaN anywhere gives NaN bounds.
pub fn sup_bound<E>(
    times: &[f64],
    g: &[f64],
    speed: &[f64],
    mut refine: impl FnMut(usize) -> Result<(Vec<f64>, Vec<f64>, Vec<f64>), E>,
) -> Result<SupBound, E> {
    let n = times.len().min(g.len()).min(speed.len());
    if n == 0 {
        return Ok(SupBound {
            lower: f64::NAN,
            upper: f64::NAN,
            at: f64::NAN,
        });
    }
    let (mut lower, mut at) = (f64::NEG_INFINITY, times[0]);
    for k in 0..n {
        if g[k] > lower || g[k].is_nan() {
            (lower, at) = (g[k], times[k]);
        }
    }
    if n == 1 || lower.is_nan() {
        return Ok(SupBound {
            lower,
            upper: lower,
            at,
        });
    }
    let uppers: Vec<f64> = (0..n - 1)
        .map(|k| {
            interval_upper(
                times[k + 1] - times[k],
                (g[k], g[k + 1]),
                (speed[k], speed[k + 1]),
            )
        })
        .collect();
    let mut upper = lower;
    for (k, &u) in uppers.iter().enumerate() {
        if u <= lower {
            continue;
        }
        // This interval could hold a larger value: look inside it.
        let (t, gs, ss) = refine(k)?;
        for j in 0..t.len() {
            if gs[j] > lower || gs[j].is_nan() {
                (lower, at) = (gs[j], t[j]);
            }
        }
        for j in 0..t.len().saturating_sub(1) {
            let u = interval_upper(t[j + 1] - t[j], (gs[j], gs[j + 1]), (ss[j], ss[j + 1]));
            if u > upper || u.is_nan() {
                upper = u;
            }
        }
    }
    // Intervals skipped above are bounded by the lower end reached so far.
    Ok(SupBound {
        lower,
        upper: upper.max(lower),
        at,
    })
}

/// [`SupBound`] of `g(t, x(t))` along a solution of `f` known at `(times, xs)`, with
/// `speed(t, x) ≥ |d/dt g|` (for `g = ‖x − y(t)‖`, `‖f(t, x) − y'(t)‖`): the intervals
/// that could hold the sup are re-integrated on 16 sub-intervals from their left sample.
pub fn sup_along<const N: usize, F: super::field::VectorField<N>>(
    f: &F,
    schedule: &super::integrate::Schedule,
    times: &[f64],
    xs: &[nalgebra::SVector<f64, N>],
    g: impl Fn(f64, &nalgebra::SVector<f64, N>) -> f64,
    speed: impl Fn(f64, &nalgebra::SVector<f64, N>) -> f64,
    opts: &super::integrate::IntegratorOptions,
) -> Result<SupBound, crate::error::NumericsError> {
    let gs: Vec<f64> = times.iter().zip(xs).map(|(t, x)| g(*t, x)).collect();
    let ss: Vec<f64> = times.iter().zip(xs).map(|(t, x)| speed(*t, x)).collect();
    sup_bound(times, &gs, &ss, |k| {
        let (t0, t1) = (times[k], times[k + 1]);
        let ts: Vec<f64> = (0..=16).map(|j| t0 + (t1 - t0) * j as f64 / 16.0).collect();
        let sub = super::integrate::sample(f, schedule, t0, &xs[k], &ts, opts)?;
        let gk = ts.iter().zip(&sub).map(|(t, x)| g(*t, x)).collect();
        let sk = ts.iter().zip(&sub).map(|(t, x)| speed(*t, x)).collect();
        Ok((ts, gk, sk))
    })
}
