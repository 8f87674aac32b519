//! Deterministic parallel maps: the points of a sweep computed concurrently on the
//! current rayon pool, their results returned in index order, so a parallel run is
//! byte-identical to the serial one.
//!
//! Every point is computed by the same code on one thread, whatever the thread count,
//! and results are only ever combined afterwards in index order (floating-point sums
//! are not associative, so a reduction in completion order would change the bits).

use rayon::prelude::*;

/// `f` on every item, concurrently on the current rayon pool (the caller's
/// `ThreadPool::install`, else rayon's global pool), results in the items' order.
/// On failure, the error of the **first** failing item in index order (not the first
/// to fail in time), so the error too is the serial run's; the other items still run.
pub fn par_map_ordered<T, R, E, F>(items: &[T], f: F) -> Result<Vec<R>, E>
where
    T: Sync,
    R: Send,
    E: Send,
    F: Fn(&T) -> Result<R, E> + Sync,
{
    // One task per item: the points of a sweep cost milliseconds to seconds each, far
    // above rayon's per-task overhead, and uneven (a low frequency integrates longer).
    let results: Vec<Result<R, E>> = items.par_iter().with_max_len(1).map(&f).collect();
    results.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_keep_the_items_order_and_the_first_error_in_that_order_wins() {
        let xs: Vec<u32> = (0..100).collect();
        let ok: Result<Vec<u32>, u32> = par_map_ordered(&xs, |x| Ok(x * 2));
        assert_eq!(ok.unwrap(), (0..100).map(|x| x * 2).collect::<Vec<_>>());
        let err: Result<Vec<u32>, u32> =
            par_map_ordered(&xs, |x| if x % 10 == 7 { Err(*x) } else { Ok(*x) });
        assert_eq!(err, Err(7));
    }
}
