//! A persistent team of worker threads for the parallel regions of a step.
//!
//! A step of a small case (the paper's drum and ledge: 1,600 particles)
//! is short, and its parallel force pass only pays if handing work to the
//! other thread costs far less than the step. A worker that has gone to
//! sleep does not: waking a parked rayon worker after the serial part of a
//! step costs a large part of such a step per fork-join on a VM, where the
//! idle vCPU itself halts (`docs/performance.md`).
//! So the team's workers wait for the next job by spinning, then yielding
//! (other processes get the core), and only park after `PARK_AFTER`
//! without work, i.e. between runs or during long output writes, never
//! between the steps of a run.
//!
//! [`Team::run`] runs a job on the calling thread (index 0) and on every
//! worker (indices 1..n) and returns when all have finished; a panic in
//! any of them is re-raised on the caller.

use std::any::Any;
use std::cell::{Cell, UnsafeCell};
use std::marker::PhantomData;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// A waiting worker spins this long before it starts yielding its core.
const SPIN_FOR: Duration = Duration::from_micros(20);
/// A waiting worker parks (sleeps until woken) after this long without work.
const PARK_AFTER: Duration = Duration::from_millis(2);

/// The job of one dispatch, its lifetime erased (see [`Team::run`]).
type Job = *const (dyn Fn(usize) + Sync + 'static);

/// One completion flag per worker, on its own cache line.
#[repr(align(128))]
struct Done(AtomicU64);

struct Inner {
    /// Dispatch counter; a worker runs the job when it changes.
    epoch: AtomicU64,
    /// The current job: written by the dispatcher before it bumps `epoch`
    /// (release) and only then read by workers (acquire); not written
    /// again until every worker has reported the epoch done.
    job: UnsafeCell<Option<Job>>,
    /// Per worker (index `t - 1`), the last epoch it finished.
    done: Vec<Done>,
    /// A panic caught in a worker, for the caller to re-raise.
    panic: Mutex<Option<Box<dyn Any + Send>>>,
    /// Parked workers; the dispatcher bumps `epoch` under this lock.
    parked: Mutex<usize>,
    wake: Condvar,
    shutdown: AtomicBool,
}

// SAFETY: `job` is only accessed under the protocol stated on the field
// (one dispatcher at a time, `Team` is not `Sync`); the rest is atomics
// and locks.
unsafe impl Sync for Inner {}
// SAFETY: as for `Sync`: the job pointer is read only under the protocol.
unsafe impl Send for Inner {}

/// The items of one [`Team::each`] or [`Team::share`], shared with the
/// workers: each index is dereferenced by one thread only.
struct Items<T>(*mut T);
// SAFETY: see the type's invariant; the items outlive the dispatch.
unsafe impl<T: Send> Sync for Items<T> {}

/// A team of `threads` threads: the caller and `threads - 1` workers.
///
/// Not `Sync`: one thread at a time dispatches (a job cannot reach the
/// team either, so dispatches never nest), which is what lets `Inner::job`
/// do without a lock.
///
/// ```compile_fail
/// fn shared<T: Sync>() {}
/// shared::<scree::team::Team>();
/// ```
pub struct Team {
    inner: Arc<Inner>,
    workers: Vec<JoinHandle<()>>,
    _one_dispatcher: PhantomData<Cell<()>>,
}

impl std::fmt::Debug for Team {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Team({} threads)", self.threads())
    }
}

impl Team {
    /// Spawns `threads - 1` workers (none for one thread).
    pub fn new(threads: usize) -> Team {
        let threads = threads.max(1);
        let inner = Arc::new(Inner {
            epoch: AtomicU64::new(0),
            job: UnsafeCell::new(None),
            done: (1..threads).map(|_| Done(AtomicU64::new(0))).collect(),
            panic: Mutex::new(None),
            parked: Mutex::new(0),
            wake: Condvar::new(),
            shutdown: AtomicBool::new(false),
        });
        let workers = (1..threads)
            .map(|t| {
                let inner = Arc::clone(&inner);
                std::thread::Builder::new()
                    .name(format!("scree-team-{t}"))
                    .spawn(move || worker(&inner, t))
                    .expect("spawning a worker thread")
            })
            .collect();
        Team {
            inner,
            workers,
            _one_dispatcher: PhantomData,
        }
    }

    /// Threads of the team, the caller included.
    pub fn threads(&self) -> usize {
        self.workers.len() + 1
    }

    /// Runs `job(t)` for every `t` in `0..threads()`, `t = 0` on the
    /// calling thread, and returns when all have returned.
    pub fn run(&self, job: &(dyn Fn(usize) + Sync)) {
        if self.workers.is_empty() {
            job(0);
            return;
        }
        let inner = &*self.inner;
        // SAFETY: the pointer is only dereferenced by workers between the
        // epoch bump below and their `done` store, and this function does
        // not return (or unwind) before every worker's `done` store.
        let erased: Job = unsafe { std::mem::transmute(job as *const (dyn Fn(usize) + Sync)) };
        // SAFETY: no worker reads `job` now: each reported the last epoch
        // done before the last dispatch returned, and this is the only
        // dispatcher (`Team` is not `Sync`)
        unsafe { *inner.job.get() = Some(erased) };
        let epoch = {
            let parked = inner.parked.lock().unwrap_or_else(|e| e.into_inner());
            let e = inner.epoch.fetch_add(1, Ordering::AcqRel) + 1;
            if *parked > 0 {
                inner.wake.notify_all();
            }
            e
        };
        let mine = catch_unwind(AssertUnwindSafe(|| job(0)));
        let start = Instant::now();
        for d in &inner.done {
            while d.0.load(Ordering::Acquire) != epoch {
                pause(start);
            }
        }
        if let Err(p) = mine {
            resume_unwind(p);
        }
        let theirs = inner.panic.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(p) = theirs {
            resume_unwind(p);
        }
    }

    /// Runs `f` on every item of `items`, item `t` on thread `t`
    /// (`items.len()` must not exceed [`Team::threads`]).
    pub fn each<T: Send>(&self, items: &mut [T], f: impl Fn(&mut T) + Sync) {
        assert!(items.len() <= self.threads(), "more items than threads");
        let (base, n) = (Items(items.as_mut_ptr()), items.len());
        let base = &base;
        self.run(&|t| {
            if t < n {
                // SAFETY: t < n, and thread t is the only one with index t
                f(unsafe { &mut *base.0.add(t) })
            }
        });
    }

    /// Runs `f` on every item of `items`, each exactly once, handing the
    /// items out in order to whichever thread is free (any number of
    /// items): a thread slowed by something else takes fewer.
    pub fn share<T: Send>(&self, items: &mut [T], f: impl Fn(&mut T) + Sync) {
        let (base, n) = (Items(items.as_mut_ptr()), items.len());
        let (base, next) = (&base, AtomicUsize::new(0));
        self.run(&|_| {
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                if i >= n {
                    break;
                }
                // SAFETY: i < n, and no other thread got i
                f(unsafe { &mut *base.0.add(i) })
            }
        });
    }
}

impl Drop for Team {
    fn drop(&mut self) {
        if self.workers.is_empty() {
            return;
        }
        let inner = &*self.inner;
        inner.shutdown.store(true, Ordering::Release);
        {
            let _parked = inner.parked.lock().unwrap_or_else(|e| e.into_inner());
            inner.epoch.fetch_add(1, Ordering::AcqRel);
            inner.wake.notify_all();
        }
        for w in self.workers.drain(..) {
            let _ = w.join();
        }
    }
}

/// Spins first, then yields the core to whatever else wants it.
#[inline]
fn pause(since: Instant) {
    if since.elapsed() < SPIN_FOR {
        for _ in 0..64 {
            std::hint::spin_loop();
        }
    } else {
        std::thread::yield_now();
    }
}

fn worker(inner: &Inner, t: usize) {
    let mut seen = 0;
    loop {
        let idle = Instant::now();
        let mut epoch = inner.epoch.load(Ordering::Acquire);
        while epoch == seen {
            if idle.elapsed() > PARK_AFTER {
                let mut parked = inner.parked.lock().unwrap_or_else(|e| e.into_inner());
                *parked += 1;
                while inner.epoch.load(Ordering::Acquire) == seen {
                    parked = inner.wake.wait(parked).unwrap_or_else(|e| e.into_inner());
                }
                *parked -= 1;
            } else {
                pause(idle);
            }
            epoch = inner.epoch.load(Ordering::Acquire);
        }
        seen = epoch;
        if inner.shutdown.load(Ordering::Acquire) {
            return;
        }
        // SAFETY: the dispatcher wrote the job before the epoch we acquired
        // and keeps it alive until our `done` store below.
        let job = unsafe { (*inner.job.get()).expect("a job for every epoch") };
        // SAFETY: as above: the job lives until our `done` store
        if let Err(p) = catch_unwind(AssertUnwindSafe(|| unsafe { (*job)(t) })) {
            *inner.panic.lock().unwrap_or_else(|e| e.into_inner()) = Some(p);
        }
        inner.done[t - 1].0.store(epoch, Ordering::Release);
    }
}

/// A [`Team`] made on first use for the thread count asked, remade when it
/// changes. Cloning gives an empty slot (threads are not shared).
#[derive(Debug, Default)]
pub struct TeamSlot(Option<Team>);

impl Clone for TeamSlot {
    fn clone(&self) -> Self {
        TeamSlot(None)
    }
}

impl TeamSlot {
    /// The team for `threads` threads.
    pub fn get(&mut self, threads: usize) -> &Team {
        if self.0.as_ref().is_none_or(|t| t.threads() != threads) {
            self.0 = None; // join the old workers first
            self.0 = Some(Team::new(threads));
        }
        self.0.as_ref().expect("just made")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_index_runs_once_per_dispatch() {
        let team = Team::new(3);
        let hits: Vec<AtomicUsize> = (0..3).map(|_| AtomicUsize::new(0)).collect();
        for _ in 0..1000 {
            team.run(&|t| {
                hits[t].fetch_add(1, Ordering::Relaxed);
            });
        }
        assert!(hits.iter().all(|h| h.load(Ordering::Relaxed) == 1000));
    }

    #[test]
    fn each_gives_every_thread_its_own_item() {
        let team = Team::new(2);
        let mut items = vec![vec![0u32; 4]; 2];
        for round in 0..100u32 {
            team.each(&mut items, |v| v.iter_mut().for_each(|x| *x += round));
        }
        assert!(items.iter().flatten().all(|&x| x == 4950));
    }

    #[test]
    fn share_hands_every_item_out_once() {
        for threads in [1, 2, 3] {
            let team = Team::new(threads);
            let mut items: Vec<(usize, u32)> = (0..37).map(|k| (k, 0)).collect();
            for _ in 0..50 {
                team.share(&mut items, |it| it.1 += 1);
            }
            assert!(items.iter().all(|it| it.1 == 50), "{threads} threads");
            team.share(&mut [] as &mut [u8], |_| unreachable!());
        }
    }

    #[test]
    fn parked_workers_wake_for_the_next_job() {
        let team = Team::new(2);
        let n = AtomicUsize::new(0);
        team.run(&|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        std::thread::sleep(PARK_AFTER * 5);
        team.run(&|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.load(Ordering::Relaxed), 4);
    }

    #[test]
    fn a_worker_panic_reaches_the_caller_and_the_team_goes_on() {
        let team = Team::new(2);
        let r = catch_unwind(AssertUnwindSafe(|| {
            team.run(&|t| assert!(t != 1, "worker fails"));
        }));
        assert!(r.is_err());
        let n = AtomicUsize::new(0);
        team.run(&|_| {
            n.fetch_add(1, Ordering::Relaxed);
        });
        assert_eq!(n.load(Ordering::Relaxed), 2);
    }
}
