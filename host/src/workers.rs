//! Independent jobs on worker threads: every item's result, in the items' order, whatever
//! order they finished in. Runs share what `job` borrows (the engine and its compiled
//! components); each makes its own store, cell and world, so the results are those of
//! one worker.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};

/// A worker's stack, as large as a process's main thread: a guest runs on its host
/// thread's stack, up to the engine's wasm stack limit, with the host's frames below.
const WORKER_STACK_BYTES: usize = 8 << 20;

/// `job` of every item, on up to `workers` threads (at least one).
pub fn map_in_order<T: Sync, R: Send>(items: &[T], workers: usize, job: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<R>>> = Mutex::new(std::iter::repeat_with(|| None).take(items.len()).collect());
    std::thread::scope(|scope| {
        let work = || {
            loop {
                let index = next.fetch_add(1, Ordering::SeqCst);
                let Some(item) = items.get(index) else { break };
                let result = job(item);
                if let Some(slot) = slots.lock().unwrap_or_else(PoisonError::into_inner).get_mut(index) {
                    *slot = Some(result);
                }
            }
        };
        let spawned = (0..workers.clamp(1, items.len().max(1)))
            .filter(|_| std::thread::Builder::new().stack_size(WORKER_STACK_BYTES).spawn_scoped(scope, work).is_ok())
            .count();
        // No thread could be made: the jobs run here, one after another.
        if spawned == 0 {
            work();
        }
    });
    slots.into_inner().unwrap_or_else(PoisonError::into_inner).into_iter().flatten().collect()
}

/// The machine's cores, the default number of workers.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_come_in_the_items_order_on_any_number_of_workers() {
        let items: Vec<u64> = (0..40).collect();
        for workers in [1, 2, 7, 100] {
            // Later items finish first: the order must come from the items, not the clock.
            let results = map_in_order(&items, workers, |&n| {
                std::thread::sleep(std::time::Duration::from_micros(40 - n));
                n * n
            });
            assert_eq!(results, items.iter().map(|n| n * n).collect::<Vec<_>>(), "{workers} workers");
        }
        assert!(map_in_order(&[] as &[u64], 4, |&n| n).is_empty());
    }
}
