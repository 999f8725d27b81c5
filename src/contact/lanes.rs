//! The packed lane types: one f64 per contact, [`LANES`] contacts side by
//! side.
//!
//! - [`L`]: the lanes of the coefficient tables ([`super::Coeffs<L>`]) and
//!   of the AVX2 code ([`crate::isa::Avx2`]). On x86-64 it is one AVX
//!   register (`lanes/avx.rs`), whose arithmetic runs only in code compiled
//!   for AVX2; elsewhere it is [`W`].
//! - [`W`]: `wide::f64x4`, whose implementation `wide` picks from the
//!   build's target features: two SSE2 registers in the baseline x86-64
//!   build ([`crate::isa::Baseline`]), NEON on aarch64.
//!
//! Both have the same semantics lane by lane, so the kernel gives the same
//! bits in either: IEEE `+ - * / sqrt`; `min` as `minpd` with a NaN in
//! `b` giving `self`; [`Real::max0`] as `maxpd(x, 0)` (NaN and `-0` give
//! `+0`); comparisons ordered, giving all-ones lanes; `select` by the mask.
//!
//! **Crate-private.** [`L`]'s arithmetic is AVX instructions, which a CPU
//! without AVX does not run: the module and everything that holds an
//! [`L`] (the kernels of [`super::batch`], the lanes of
//! [`super::Tables`]) are crate-private, and the crate does arithmetic on
//! [`L`] only inside [`crate::isa::Simd::run`] of an [`crate::isa::Avx2`]
//! token, which exists only where the CPU has AVX2. A library user reaches
//! the contact law through its scalar form ([`super::evaluate`]) and the
//! force pass ([`crate::forces`]).
//!
//! **Dependencies.** [`Packed`] maps each instruction-set token of
//! [`crate::isa`] to its lane type here: this module depends on `isa`,
//! `isa` on nothing of the contact law.

use super::Coeffs;
use super::real::Real;
use crate::isa::{Avx2, Baseline, Simd};
use std::ops::{Add, Div, Mul, Neg, Sub};
use wide::f64x4;

#[cfg(target_arch = "x86_64")]
mod avx;
#[cfg(target_arch = "x86_64")]
pub use avx::L;

/// The lanes of the coefficient tables (no AVX on this architecture).
#[cfg(not(target_arch = "x86_64"))]
pub type L = W;

/// Contacts per batch.
pub const LANES: usize = 4;

/// An instruction-set token with the lane type of its set: the kernel
/// instantiated with `S` runs on `S::L` inside [`Simd::run`] of the token.
pub trait Packed: Simd {
    /// The packed lane type whose arithmetic is this set's.
    type L: Lane;
}

impl Packed for Baseline {
    type L = W;
}

impl Packed for Avx2 {
    /// AVX registers: only an [`Avx2`] token, which exists only where the
    /// CPU has AVX2, runs their arithmetic.
    #[cfg(target_arch = "x86_64")]
    type L = L;
    #[cfg(not(target_arch = "x86_64"))]
    type L = W;
}

/// A packed lane type the kernel runs on.
pub trait Lane: Real {
    fn from_array(a: [f64; LANES]) -> Self;
    fn to_array(self) -> [f64; LANES];
    /// `f64::min` per lane, for finite values.
    fn min(self, b: Self) -> Self;
    /// All bits set in the lanes where `b`.
    fn mask(b: [bool; LANES]) -> Self::Mask;
    /// `f(k)` with the table `k` in this lane type.
    fn with_coeffs<T>(k: &Coeffs<L>, f: impl FnOnce(&Coeffs<Self>) -> T) -> T;
}

/// One f64 per lane, in `wide`'s registers for the build's target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct W(f64x4);

/// A mask of [`W`]: all bits set where true.
#[derive(Clone, Copy, Debug)]
pub struct WM(f64x4);

impl Lane for W {
    #[inline(always)]
    fn from_array(a: [f64; LANES]) -> Self {
        W(f64x4::from(a))
    }
    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        self.0.to_array()
    }
    #[inline(always)]
    fn min(self, b: W) -> W {
        W(self.0.min(b.0))
    }
    #[inline(always)]
    fn mask(b: [bool; LANES]) -> WM {
        WM(f64x4::from(
            b.map(|t| if t { f64::from_bits(u64::MAX) } else { 0.0 }),
        ))
    }
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn with_coeffs<T>(k: &Coeffs<L>, f: impl FnOnce(&Coeffs<W>) -> T) -> T {
        f(&k.map(|l| W::from_array(l.to_array())))
    }
    #[cfg(not(target_arch = "x86_64"))]
    #[inline(always)]
    fn with_coeffs<T>(k: &Coeffs<L>, f: impl FnOnce(&Coeffs<W>) -> T) -> T {
        f(k)
    }
}

impl Real for W {
    type Mask = WM;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        W(f64x4::splat(v))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        W(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        W(self.0.abs())
    }
    #[inline(always)]
    fn max0(self) -> Self {
        W(self.0.max(f64x4::ZERO))
    }
    #[inline(always)]
    fn copysign_of(self, sign: W) -> Self {
        W(self.0.abs() | (sign.0 & f64x4::splat(-0.0)))
    }
    #[inline(always)]
    fn gt(self, b: W) -> WM {
        WM(self.0.simd_gt(b.0))
    }
    #[inline(always)]
    fn lt(self, b: W) -> WM {
        WM(self.0.simd_lt(b.0))
    }
    #[inline(always)]
    fn eq0(self) -> WM {
        WM(self.0.simd_eq(f64x4::ZERO))
    }
    #[inline(always)]
    fn and(a: WM, b: WM) -> WM {
        WM(a.0 & b.0)
    }
    #[inline(always)]
    fn select(m: WM, a: W, b: W) -> W {
        W(m.0.select(a.0, b.0))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for W {
            type Output = W;
            #[inline(always)]
            fn $f(self, b: W) -> W {
                W(self.0 $op b.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for W {
    type Output = W;
    #[inline(always)]
    fn neg(self) -> W {
        W(-self.0)
    }
}
