//! The instruction set the hot loops run in, chosen at run time.
//!
//! The release binary is built for the architecture's baseline (SSE2 on
//! x86-64) and carries the force pass's sweeps (the pair, wall and mesh
//! sweeps with the packed contact kernel, and the fused kicks) compiled
//! twice on x86-64: for the baseline and for AVX2 (with FMA allowed). The
//! first pass takes [`Isa::best`] (AVX2 where `is_x86_feature_detected!`
//! finds it), unless `SCREE_ISA` (`baseline`, `avx2` or `native`, the
//! best) or [`choose`] (`scree bench --isa`) names one; the process keeps
//! the choice.
//!
//! **The same bits on every set.** Each packed operation is the same IEEE
//! operation per lane whatever the registers' width
//! (`contact::lanes`), and no fused multiply-add is formed: Rust
//! does not contract `a * b + c`, so the FMA feature only lets the
//! compiler choose other encodings. So the choice changes the speed,
//! never a bit of a result (`tests/isa.rs`).
//!
//! **How code is compiled for a set.** A function generic over [`Simd`]
//! runs its body inside [`Simd::run`] (inlined into a caller compiled for
//! the same set, else a function of its own compiled for it) or
//! [`Simd::run_apart`] (always a function of its own), so that everything
//! its body inlines is compiled for that set. A [`Simd`] value is a token:
//! [`Avx2`] exists only where the CPU runs AVX2 (its field is private and
//! [`Avx2::new`] tests the CPU), so running code compiled for AVX2 behind
//! a token is sound.
//!
//! **Which way the dependency goes.** This module knows instruction sets
//! only: the choice, the tokens and the dispatch. The packed lane type of
//! each set (AVX registers for [`Avx2`], `wide`'s SSE2 pairs for
//! [`Baseline`]) belongs to the contact kernel, which maps each token to
//! its lanes in the crate: `contact` depends on `isa`, never the reverse.

use std::fmt;
use std::str::FromStr;
use std::sync::atomic::{AtomicU8, Ordering};

/// An instruction set that a [`Simd`] token compiles code for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// The architecture's baseline: SSE2 on x86-64 (the build's own target).
    Baseline,
    /// AVX2 and FMA (x86-64).
    Avx2,
}

impl Isa {
    /// Every set this build carries code for.
    pub const ALL: &[Isa] = &[Isa::Baseline, Isa::Avx2];

    /// The name `SCREE_ISA` and `--isa` take.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
        }
    }

    /// True if this CPU runs the set.
    pub fn runs_here(self) -> bool {
        match self {
            Isa::Baseline => true,
            Isa::Avx2 => Avx2::new().is_some(),
        }
    }

    /// The fastest set this CPU runs.
    pub fn best() -> Isa {
        if Isa::Avx2.runs_here() {
            Isa::Avx2
        } else {
            Isa::Baseline
        }
    }

    /// The sets this CPU runs.
    pub fn here() -> Vec<Isa> {
        Isa::ALL.iter().copied().filter(|i| i.runs_here()).collect()
    }
}

impl fmt::Display for Isa {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Isa {
    type Err = String;
    /// `baseline`, `avx2`, or `native` (the best this CPU runs).
    fn from_str(s: &str) -> Result<Isa, String> {
        match s {
            "baseline" => Ok(Isa::Baseline),
            "avx2" => Ok(Isa::Avx2),
            "native" => Ok(Isa::best()),
            _ => Err(format!(
                "unknown instruction set `{s}`: expected baseline, avx2 or native"
            )),
        }
    }
}

/// The process's choice: 0 until the first [`chosen`], else the set's
/// index in [`Isa::ALL`] plus one.
static CHOSEN: AtomicU8 = AtomicU8::new(0);

/// Makes `isa` the set the hot loops run in from now on; an error if this
/// CPU does not run it.
pub fn choose(isa: Isa) -> Result<(), String> {
    if !isa.runs_here() {
        return Err(format!("this CPU does not run {isa}"));
    }
    let k = Isa::ALL
        .iter()
        .position(|&i| i == isa)
        .expect("a listed set");
    CHOSEN.store(k as u8 + 1, Ordering::Relaxed);
    Ok(())
}

/// The set the hot loops run in: the one [`choose`] or `SCREE_ISA` named,
/// else [`Isa::best`]. A `SCREE_ISA` that names no set or one this CPU
/// does not run gets a warning and the best.
pub fn chosen() -> Isa {
    match CHOSEN.load(Ordering::Relaxed) {
        0 => {
            let isa = from_env();
            choose(isa).expect("a set this CPU runs");
            isa
        }
        k => Isa::ALL[k as usize - 1],
    }
}

/// The set `SCREE_ISA` names, if this CPU runs it, else the best.
#[cold]
fn from_env() -> Isa {
    let Ok(s) = std::env::var("SCREE_ISA") else {
        return Isa::best();
    };
    match s.parse::<Isa>() {
        Ok(isa) if isa.runs_here() => isa,
        Ok(isa) => {
            eprintln!(
                "warning: SCREE_ISA={s}: this CPU does not run {isa}; using {}",
                Isa::best()
            );
            Isa::best()
        }
        Err(e) => {
            eprintln!("warning: SCREE_ISA: {e}; using {}", Isa::best());
            Isa::best()
        }
    }
}

/// A token for an instruction set: code generic over it is compiled for
/// the set, and a value exists only where the CPU runs it.
pub trait Simd: Copy + Send + Sync + 'static {
    /// The set.
    const ISA: Isa;
    /// The token, if this CPU runs the set.
    fn new() -> Option<Self>;
    /// `f()` compiled for this set: inlined into a caller compiled for it,
    /// else a call to a function of its own.
    fn run<T>(self, f: impl FnOnce() -> T) -> T;
    /// `f()` in a function of its own compiled for this set, never inlined
    /// (to keep a caller's loop in registers).
    fn run_apart<T>(self, f: impl FnOnce() -> T) -> T;
}

/// The baseline: code compiled for the build's target.
#[derive(Clone, Copy, Debug)]
pub struct Baseline;

impl Simd for Baseline {
    const ISA: Isa = Isa::Baseline;
    fn new() -> Option<Self> {
        Some(Baseline)
    }
    #[inline(always)]
    fn run<T>(self, f: impl FnOnce() -> T) -> T {
        f()
    }
    #[inline(always)]
    fn run_apart<T>(self, f: impl FnOnce() -> T) -> T {
        apart(f)
    }
}

#[inline(never)]
fn apart<T>(f: impl FnOnce() -> T) -> T {
    f()
}

/// AVX2 and FMA. Only [`Avx2::new`] makes one, where the CPU has both.
#[derive(Clone, Copy, Debug)]
pub struct Avx2(());

impl Simd for Avx2 {
    const ISA: Isa = Isa::Avx2;
    fn new() -> Option<Self> {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Some(Avx2(()));
        }
        None
    }
    #[inline(always)]
    fn run<T>(self, f: impl FnOnce() -> T) -> T {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: `avx2` needs a CPU with AVX2 and FMA; `self` proves
            // it: an `Avx2` is made only by `Avx2::new` (its field is
            // private), after `is_x86_feature_detected!` found both
            unsafe { avx2(f) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        f()
    }
    #[inline(always)]
    fn run_apart<T>(self, f: impl FnOnce() -> T) -> T {
        #[cfg(target_arch = "x86_64")]
        {
            // SAFETY: as in `run`: `self` exists only where the CPU has
            // AVX2 and FMA
            unsafe { avx2_apart(f) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        apart(f)
    }
}

/// `f()` compiled for AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn avx2<T>(f: impl FnOnce() -> T) -> T {
    f()
}

/// [`avx2`], never inlined.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
unsafe fn avx2_apart<T>(f: impl FnOnce() -> T) -> T {
    f()
}

/// The AVX2 token if the process runs in AVX2 ([`chosen`]), else `None`
/// (the hot loops take [`Baseline`]).
#[inline]
pub fn chosen_avx2() -> Option<Avx2> {
    match chosen() {
        Isa::Avx2 => Avx2::new(),
        Isa::Baseline => None,
    }
}
