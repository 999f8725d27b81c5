//! [`L`] on x86-64: one AVX register, its arithmetic by AVX intrinsics.
//!
//! The operations are the ones `wide::f64x4` uses when AVX is a target
//! feature of the build, so each lane has the bits of [`super::W`]'s.
//! Loading and storing lanes ([`Lane::from_array`], [`Real::splat`],
//! [`Lane::to_array`]) is plain data and runs anywhere (the coefficient
//! tables are built by baseline code); the arithmetic runs only in code
//! compiled for AVX2 ([`crate::isa::Simd::run`] of an [`crate::isa::Avx2`]
//! token), the only code that instantiates the kernel with [`L`]
//! ([`super::Packed`]). [`L`] is crate-private, so no code outside the
//! crate can do arithmetic on one.

use super::super::Coeffs;
use super::super::real::Real;
use super::{LANES, Lane};
use std::arch::x86_64::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// One f64 per lane in an AVX register.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct L(__m256d);

/// A mask of [`L`]: all bits set where true.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub struct M(__m256d);

impl PartialEq for L {
    fn eq(&self, b: &L) -> bool {
        self.to_array() == b.to_array()
    }
}

/// An AVX intrinsic on lanes.
macro_rules! avx {
    ($e:expr) => {
        // SAFETY: the intrinsic needs a CPU with AVX. `L` is crate-private
        // (`contact::lanes` is `pub(crate)`, no public item holds one), and
        // the crate does arithmetic on `L` only in `batch`'s kernels, run
        // inside `Simd::run` of an `Avx2` token (`Packed for Avx2`), which
        // `Avx2::new` makes only where the CPU has AVX2 and FMA
        unsafe { $e }
    };
}

impl Lane for L {
    #[inline(always)]
    fn from_array(a: [f64; LANES]) -> Self {
        // SAFETY: `[f64; 4]` and `__m256d` have the same size and every bit
        // pattern is valid for both; a move, no AVX instruction
        L(unsafe { std::mem::transmute::<[f64; LANES], __m256d>(a) })
    }
    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        // SAFETY: as in `from_array`: same size, every bit pattern valid
        unsafe { std::mem::transmute::<__m256d, [f64; LANES]>(self.0) }
    }
    /// `wide`'s: `minpd`, then `self` where `b` is NaN.
    #[inline(always)]
    fn min(self, b: L) -> L {
        let nan = avx!(_mm256_cmp_pd::<_CMP_UNORD_Q>(b.0, b.0));
        let m = avx!(_mm256_min_pd(self.0, b.0));
        L(avx!(_mm256_blendv_pd(m, self.0, nan)))
    }
    #[inline(always)]
    fn mask(b: [bool; LANES]) -> M {
        M(Self::from_array(b.map(|t| if t { f64::from_bits(u64::MAX) } else { 0.0 })).0)
    }
    #[inline(always)]
    fn with_coeffs<T>(k: &Coeffs<L>, f: impl FnOnce(&Coeffs<L>) -> T) -> T {
        f(k)
    }
}

impl Real for L {
    type Mask = M;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self::from_array([v; LANES])
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        L(avx!(_mm256_sqrt_pd(self.0)))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        let bits = L::splat(f64::from_bits(i64::MAX as u64));
        L(avx!(_mm256_and_pd(self.0, bits.0)))
    }
    /// `maxpd(x, 0)`: `wide`'s `max` with 0, whose NaN test of 0 is false.
    #[inline(always)]
    fn max0(self) -> Self {
        L(avx!(_mm256_max_pd(self.0, _mm256_setzero_pd())))
    }
    #[inline(always)]
    fn copysign_of(self, sign: L) -> Self {
        let s = avx!(_mm256_and_pd(sign.0, L::splat(-0.0).0));
        L(avx!(_mm256_or_pd(self.abs().0, s)))
    }
    #[inline(always)]
    fn gt(self, b: L) -> M {
        M(avx!(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, b.0)))
    }
    #[inline(always)]
    fn lt(self, b: L) -> M {
        M(avx!(_mm256_cmp_pd::<_CMP_LT_OQ>(self.0, b.0)))
    }
    #[inline(always)]
    fn eq0(self) -> M {
        M(avx!(_mm256_cmp_pd::<_CMP_EQ_OQ>(
            self.0,
            _mm256_setzero_pd()
        )))
    }
    #[inline(always)]
    fn and(a: M, b: M) -> M {
        M(avx!(_mm256_and_pd(a.0, b.0)))
    }
    #[inline(always)]
    fn select(m: M, a: L, b: L) -> L {
        L(avx!(_mm256_blendv_pd(b.0, a.0, m.0)))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for L {
            type Output = L;
            #[inline(always)]
            fn $f(self, b: L) -> L {
                L(avx!($intr(self.0, b.0)))
            }
        }
    };
}
lane_op!(Add, add, _mm256_add_pd);
lane_op!(Sub, sub, _mm256_sub_pd);
lane_op!(Mul, mul, _mm256_mul_pd);
lane_op!(Div, div, _mm256_div_pd);

impl Neg for L {
    type Output = L;
    /// The sign bit flipped, as `wide`'s.
    #[inline(always)]
    fn neg(self) -> L {
        L(avx!(_mm256_xor_pd(self.0, L::splat(-0.0).0)))
    }
}
