//! Where the last lookup in a schedule's knots ended: the integrator asks for times that move
//! forward a little at a time, so the next answer is almost always that knot or the one after
//! it, and a lookup costs two comparisons instead of a binary search. A binary search over a
//! million knots (24 MB) missed the cache at most of its 20 levels: a third of a run of a 1 M-row
//! schedule went to it.

use core::sync::atomic::{AtomicUsize, Ordering::Relaxed};

/// A remembered knot index. Only a hint: every answer is checked against the knots, so a stale
/// or shared cursor (several threads running the same schedule) gives the same results, to
/// the bit, as a plain binary search. Clones carry the hint; it takes no part in comparisons or
/// serialisation.
#[derive(Debug, Default)]
pub struct KnotCursor(AtomicUsize);

impl Clone for KnotCursor {
    fn clone(&self) -> Self {
        Self(AtomicUsize::new(self.0.load(Relaxed)))
    }
}

impl PartialEq for KnotCursor {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl KnotCursor {
    /// `knots.partition_point(|k| time(k) <= t_s)`, the index of the first knot after `t_s`, for
    /// knots sorted by `time`: the remembered index or the next one when either is the answer
    /// (`time(k - 1) <= t_s < time(k)`, the ends open), a binary search otherwise.
    #[inline]
    pub fn after<T>(&self, knots: &[T], time: impl Fn(&T) -> f64, t_s: f64) -> usize {
        let n = knots.len();
        let is_answer =
            |k: usize| (k == 0 || time(&knots[k - 1]) <= t_s) && (k == n || t_s < time(&knots[k]));
        let k = self.0.load(Relaxed);
        if k <= n && is_answer(k) {
            return k;
        }
        let k = if k < n && is_answer(k + 1) {
            k + 1
        } else {
            knots.partition_point(|q| time(q) <= t_s)
        };
        self.0.store(k, Relaxed);
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_answers_as_a_binary_search_in_any_order_of_lookups() {
        // knots with repeated times, lookups forward, backward, at knots, outside, NaN
        let knots = [0.0, 1.0, 1.0, 2.5, 3.0, 7.0, 7.0, 7.5];
        let cursor = KnotCursor::default();
        let mut rng = crate::rng::Rng::new(3);
        let mut times: alloc::vec::Vec<f64> = (0..400).map(|k| -1.0 + 0.025 * k as f64).collect();
        for _ in 0..400 {
            times.push(-1.0 + 10.0 * rng.unit());
        }
        times.extend(knots);
        times.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        for t in times {
            let want = knots.partition_point(|&q| q <= t);
            assert_eq!(cursor.after(&knots, |&q| q, t), want, "t = {t}");
        }
        assert_eq!(KnotCursor::default().after(&[] as &[f64], |&q| q, 1.0), 0);
    }
}
