//! How much of the machine a computation may use, passed to every parallel entry point of the
//! library (the model is faer's `Par`): [`Parallelism::Sequential`], rayon's global pool, or a
//! dedicated pool of `n` threads. [`Parallelism::install`] runs a closure so that every rayon
//! parallel iterator inside it, however deeply nested, runs on that pool: a build asked to
//! run on two threads uses two threads in its sampling, pruning and mode checks alike.
//! Dedicated pools are made once per thread count and kept for the life of the process.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use serde::{Deserialize, Serialize};

/// How many threads a computation may use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Parallelism {
    /// One thing after another: parallel loops inside run on a one-thread pool.
    Sequential,
    /// rayon's global pool (every core unless `RAYON_NUM_THREADS` or the binary says
    /// otherwise).
    #[default]
    Rayon,
    /// A dedicated rayon pool of this many named threads.
    Threads(usize),
}

impl Parallelism {
    /// Threads this setting uses (the global pool's size for [`Parallelism::Rayon`]).
    pub fn threads(self) -> usize {
        match self {
            Parallelism::Sequential => 1,
            Parallelism::Rayon => rayon::current_num_threads(),
            Parallelism::Threads(n) => n.max(1),
        }
    }

    /// Run `f` with every rayon parallel loop inside it on this setting's pool. On rayon's
    /// global pool `f` runs on the calling thread as it is.
    pub fn install<T: Send>(self, f: impl FnOnce() -> T + Send) -> T {
        match self {
            Parallelism::Rayon => f(),
            Parallelism::Sequential => pool(1).install(f),
            Parallelism::Threads(n) => pool(n.max(1)).install(f),
        }
    }
}

/// The dedicated pool of `n` threads, made on first use.
fn pool(n: usize) -> Arc<rayon::ThreadPool> {
    static POOLS: OnceLock<Mutex<HashMap<usize, Arc<rayon::ThreadPool>>>> = OnceLock::new();
    let mut pools = POOLS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    pools
        .entry(n)
        .or_insert_with(|| {
            Arc::new(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .thread_name(move |i| format!("fivebar-{n}-{i}"))
                    .build()
                    .unwrap_or_else(|e| panic!("cannot build a rayon pool of {n} threads: {e}")),
            )
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn install_bounds_the_threads_of_nested_loops() {
        // Inside the pool, rayon reports the pool's size, and a parallel loop (nested in
        // another) sees no more distinct threads than that.
        for (par, want) in [(Parallelism::Sequential, 1), (Parallelism::Threads(3), 3)] {
            let (size, distinct) = par.install(|| {
                let names: std::collections::HashSet<String> = (0..64)
                    .into_par_iter()
                    .flat_map_iter(|_| {
                        (0..4).map(|_| {
                            std::thread::sleep(std::time::Duration::from_micros(200));
                            std::thread::current().name().unwrap_or("").to_string()
                        })
                    })
                    .collect();
                (rayon::current_num_threads(), names.len())
            });
            assert_eq!(size, want, "{par:?}");
            assert!(distinct <= want, "{par:?}: {distinct} threads");
            assert_eq!(par.threads(), want);
        }
        // The same pool is reused.
        assert!(Arc::ptr_eq(&pool(3), &pool(3)));
    }
}
