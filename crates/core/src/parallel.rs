//! Independent runs spread over the machine's cores: the segments of a fit or a comparison. With
//! the standard library's threads (native builds) the items are shared out interleaved (neighbours
//! often cost alike) over `available_parallelism` scoped threads; without them (`no_std`, wasm32)
//! they run in order on the caller's thread. The results come back in the items' order either way,
//! and each item's result is the same bits as a run on its own.

use alloc::vec::Vec;

/// `f` of every item, in the items' order.
#[cfg(all(feature = "std", not(target_arch = "wasm32")))]
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(items.len());
    if threads <= 1 {
        return items.iter().map(f).collect();
    }
    let f = &f;
    let parts: Vec<Vec<(usize, R)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                scope.spawn(move || {
                    items
                        .iter()
                        .enumerate()
                        .skip(k)
                        .step_by(threads)
                        .map(|(i, x)| (i, f(x)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        // a worker's panic is the caller's, as if it had run the item itself
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut all: Vec<(usize, R)> = parts.into_iter().flatten().collect();
    all.sort_by_key(|p| p.0);
    all.into_iter().map(|p| p.1).collect()
}

/// `f` of every item, in the items' order (no threads in this build).
#[cfg(not(all(feature = "std", not(target_arch = "wasm32"))))]
pub fn map<T, R>(items: &[T], f: impl Fn(&T) -> R) -> Vec<R> {
    items.iter().map(f).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn keeps_the_order() {
        let v: alloc::vec::Vec<u64> = (0..101).collect();
        let out = super::map(&v, |x| x * x);
        assert!(out.iter().enumerate().all(|(i, &y)| y == (i * i) as u64));
    }
}
