//! Sup-norm distances between two trajectories sampled on a common grid.

/// A grid on `[0, t_end]` with `per_period` points per `period` (at least `min_points`).
///
/// With 32 points per period the sampled sup of a sinusoid underestimates the
/// true sup by at most `1 − cos(π/32) ≈ 0.5 %`, the same fraction at every `T`,
/// so fitted orders are unaffected.
pub fn sample_times(t_end: f64, period: f64, per_period: usize, min_points: usize) -> Vec<f64> {
    let by_period = if period.is_finite() && period > 0.0 {
        (t_end / period * per_period as f64).ceil() as usize
    } else {
        0
    };
    let n = by_period.max(min_points).max(1);
    (0..=n).map(|k| t_end * k as f64 / n as f64).collect()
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
