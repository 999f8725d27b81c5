//! What this machine offers a run: its cores as pools of worker threads,
//! and a probe of how fast a core runs right now. The run driver, the
//! bench and the estimate all use it; it uses none of them.

use crate::error::{Error, failed, input};
use rayon::ThreadPool;
use std::time::Instant;

/// Most worker threads a run takes per core of the machine.
pub const THREADS_PER_CORE: usize = 4;

/// Refuses a count of worker threads (given as `name`, e.g. `--threads`)
/// below 1 or above [`THREADS_PER_CORE`] times this machine's cores: more
/// only queue on the cores (the results do not depend on the count).
pub fn check_threads(n: usize, name: &str) -> Result<(), Error> {
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let most = THREADS_PER_CORE * cores;
    if n == 0 || n > most {
        return Err(input(format!(
            "{name} {n}: allowed 1 to {most} ({THREADS_PER_CORE} per core of the {cores} cores this machine has); leave it out for one per core"
        )));
    }
    Ok(())
}

/// A rayon pool of `threads` workers (`None`: one per core), checked by
/// [`check_threads`] as the argument `threads`.
pub fn pool(threads: Option<usize>) -> Result<ThreadPool, Error> {
    pool_for(threads, "threads")
}

/// [`pool`], naming the count `name` in a refusal (`--threads`).
pub fn pool_for(threads: Option<usize>, name: &str) -> Result<ThreadPool, Error> {
    if let Some(n) = threads {
        check_threads(n, name)?;
    }
    let n = threads.unwrap_or(0);
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .map_err(|e| failed(format!("cannot start {n} threads: {e}")))
}

/// How fast this core runs right now on a chain of dependent 64-bit
/// shift-xor-multiply steps, in billions of steps per second (each step
/// needs the one before, and two cannot be folded into one as affine
/// steps can; on x86 a step is 5 cycles of latency, so 5x this is the
/// clock the chain saw, in GHz). It catches a core clocked down or
/// time-sliced away; it barely sees other tenants sharing the core's
/// caches and execution units, which slow the bench's memory-bound
/// stepping far more. Rows are only comparable at similar probes, and even
/// then only roughly.
pub fn clock_probe() -> f64 {
    let n = 4_000_000u64;
    let t0 = Instant::now();
    let mut x = std::hint::black_box(0x2545_F491_4F6C_DD1Du64);
    for _ in 0..n {
        x = (x ^ (x >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
    std::hint::black_box(x);
    n as f64 / t0.elapsed().as_secs_f64() / 1e9
}
