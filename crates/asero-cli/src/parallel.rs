//! Parallel work of the CLI on rayon's thread pool: the study's flutter and gust cases,
//! the flight conditions of `asero flutter` (and the fits of its Mach sets), several model
//! files in one `asero flutter` call.
//!
//! The pool is built once, by [`init`], with the global `--jobs N` (default: rayon's, one
//! thread per core; `--jobs 1` runs everything on one thread). Parallelism over whole
//! items lives here, in the CLI; inside an item only `asero-flutter`'s state-space search
//! uses the pool, to run two independent eigen-solves side by side (`rayon::join`, serial
//! solves, only the solves a serial run makes used), and faer is built without its rayon
//! feature: each item's numbers are the same on any thread and for any `--jobs`.
//!
//! **Determinism:** [`map`] returns its results in the order of its items, and each
//! item's writes to stdout and stderr are captured ([`crate::terminal::capture`]) and
//! replayed in that order, so the output is byte for byte that of a serial run whatever
//! `--jobs` is. An item that fails ends the work with its error after the output of the
//! items before it, as a serial run would; items after a failed one are not started.

use anyhow::{Result, anyhow};
use rayon::prelude::*;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The stack of each worker thread: 8 MiB, the main thread's on Linux (rayon's default is
/// the 2 MiB of a spawned thread), so that work moved off the main thread has the room it
/// had there.
const STACK_BYTES: usize = 8 << 20;

/// Builds the global thread pool with `jobs` threads (`None`: one per core, or
/// `RAYON_NUM_THREADS`, rayon's default).
pub fn init(jobs: Option<usize>) -> Result<()> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .stack_size(STACK_BYTES)
        .thread_name(|i| format!("asero-{i}"))
        .build_global()
        .map_err(|e| anyhow!("--jobs: cannot start the worker threads: {e}"))
}

/// `f` run with a thread pool of `jobs` threads (`None`: one per core) made for the call,
/// the workers' stacks as [`init`]'s: for a caller of the library that has no `--jobs`
/// (the Python module), where the global pool may already exist.
pub fn in_pool<R: Send>(jobs: Option<usize>, f: impl FnOnce() -> Result<R> + Send) -> Result<R> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .stack_size(STACK_BYTES)
        .thread_name(|i| format!("asero-{i}"))
        .build()
        .map_err(|e| anyhow!("cannot start the worker threads: {e}"))?;
    pool.install(f)
}

/// `f` of every item, run in parallel, in the order of `items`; the output each item
/// writes is replayed in that order, and `task` reports progress, one step per item
/// (`label` says which item was just done). The first error, in the order of the items,
/// is returned after the output of the items before it.
pub fn map<T, R>(
    task: &str,
    items: &[T],
    label: impl Fn(&T) -> String + Sync,
    f: impl Fn(&T) -> Result<R> + Sync,
) -> Result<Vec<R>>
where
    T: Sync,
    R: Send,
{
    let progress = crate::progress::Reporter::new(task, items.len() as u64);
    let done = Mutex::new(0u64);
    let failed = AtomicUsize::new(usize::MAX);
    let results: Vec<Option<(Result<R>, crate::terminal::Captured)>> = items
        .par_iter()
        .enumerate()
        .map(|(i, item)| {
            // An earlier item failed: this one's result would never be used.
            if failed.load(Ordering::Relaxed) < i {
                return None;
            }
            let (r, captured) = crate::terminal::capture(|| f(item));
            if r.is_err() {
                failed.fetch_min(i, Ordering::Relaxed);
            }
            let mut n = done.lock().unwrap_or_else(|e| e.into_inner());
            *n += 1;
            progress.tick(*n, &label(item));
            Some((r, captured))
        })
        .collect();
    let mut out = Vec::with_capacity(items.len());
    // An item left out (`None`) comes after a failed one, whose error returns first.
    for (r, captured) in results.into_iter().flatten() {
        captured.replay()?;
        out.push(r?);
    }
    progress.finish(&format!("all {}", items.len()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn results_and_output_in_item_order() {
        let items: Vec<usize> = (0..64).collect();
        let (r, captured) = crate::terminal::capture(|| {
            map(
                "test",
                &items,
                |i| i.to_string(),
                |&i| {
                    crate::terminal::outln(&format!("item {i}"))?;
                    Ok(i * i)
                },
            )
        });
        assert_eq!(r.unwrap(), items.iter().map(|i| i * i).collect::<Vec<_>>());
        let expected: String = items.iter().map(|i| format!("item {i}\n")).collect();
        assert_eq!(captured.stdout_text(), expected);
    }

    #[test]
    fn first_error_in_item_order_after_the_output_before_it() {
        let items: Vec<usize> = (0..32).collect();
        let (r, captured) = crate::terminal::capture(|| {
            map(
                "test",
                &items,
                |i| i.to_string(),
                |&i| {
                    crate::terminal::outln(&format!("item {i}"))?;
                    if i == 5 || i == 20 { Err(anyhow!("item {i} failed")) } else { Ok(i) }
                },
            )
        });
        assert_eq!(r.unwrap_err().to_string(), "item 5 failed");
        let expected: String = (0..=5).map(|i| format!("item {i}\n")).collect();
        assert_eq!(captured.stdout_text(), expected);
    }
}
