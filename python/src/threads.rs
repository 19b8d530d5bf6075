//! `threads=`: 1 runs on the calling thread, 0 on rayon's global pool (one thread
//! per core), `n > 1` on a pool of `n` threads, made once per `n` and kept.

use std::sync::{Arc, Mutex};

use pyo3::exceptions::PyRuntimeError;
use pyo3::PyResult;
use rayon::{ThreadPool, ThreadPoolBuilder};

/// The pools made so far, by thread count.
static POOLS: Mutex<Vec<(usize, Arc<ThreadPool>)>> = Mutex::new(Vec::new());

/// The pool of `n` (> 1) threads.
fn pool(n: usize) -> PyResult<Arc<ThreadPool>> {
    // A poisoned lock only means another call panicked while holding it; the list is intact.
    let mut pools = POOLS.lock().unwrap_or_else(|p| p.into_inner());
    if let Some((_, p)) = pools.iter().find(|(k, _)| *k == n) {
        return Ok(p.clone());
    }
    let p = Arc::new(
        ThreadPoolBuilder::new()
            .num_threads(n)
            .thread_name(|i| format!("s2l2-{i}"))
            .build()
            .map_err(|e| PyRuntimeError::new_err(format!("thread pool of {n}: {e}")))?,
    );
    pools.push((n, p.clone()));
    Ok(p)
}

/// Runs `f(parallel)`: `f(false)` on this thread for `threads == 1`, `f(true)` inside
/// the pool of `threads` otherwise (0: rayon's global pool).
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce(bool) -> R + Send) -> PyResult<R> {
    match threads {
        1 => Ok(f(false)),
        0 => Ok(f(true)),
        n => Ok(pool(n)?.install(|| f(true))),
    }
}
