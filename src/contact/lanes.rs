//! The packed lane type: one f64 per contact, [`LANES`] contacts side by
//! side (a packed AVX register where the target has AVX).

use super::real::Real;
use std::ops::{Add, Div, Mul, Neg, Sub};
use wide::f64x4;

/// Contacts per batch.
pub const LANES: usize = 4;

/// One f64 per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct L(f64x4);

/// A lane mask: all bits set where true.
#[derive(Clone, Copy, Debug)]
pub struct M(f64x4);

impl L {
    #[inline(always)]
    pub fn from_array(a: [f64; LANES]) -> Self {
        L(f64x4::from(a))
    }
    #[inline(always)]
    pub fn to_array(self) -> [f64; LANES] {
        self.0.to_array()
    }
    /// `f64::min` per lane, for finite values.
    #[inline(always)]
    pub fn min(self, b: L) -> L {
        L(self.0.min(b.0))
    }
}

impl M {
    #[inline(always)]
    pub fn from_bools(b: [bool; LANES]) -> Self {
        M(f64x4::from(
            b.map(|t| if t { f64::from_bits(u64::MAX) } else { 0.0 }),
        ))
    }
}

impl Real for L {
    type Mask = M;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        L(f64x4::splat(v))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        L(self.0.sqrt())
    }
    #[inline(always)]
    fn abs(self) -> Self {
        L(self.0.abs())
    }
    #[inline(always)]
    fn max0(self) -> Self {
        L(self.0.max(f64x4::ZERO))
    }
    #[inline(always)]
    fn copysign_of(self, sign: L) -> Self {
        L(self.0.abs() | (sign.0 & f64x4::splat(-0.0)))
    }
    #[inline(always)]
    fn gt(self, b: L) -> M {
        M(self.0.simd_gt(b.0))
    }
    #[inline(always)]
    fn lt(self, b: L) -> M {
        M(self.0.simd_lt(b.0))
    }
    #[inline(always)]
    fn eq0(self) -> M {
        M(self.0.simd_eq(f64x4::ZERO))
    }
    #[inline(always)]
    fn and(a: M, b: M) -> M {
        M(a.0 & b.0)
    }
    #[inline(always)]
    fn select(m: M, a: L, b: L) -> L {
        L(m.0.select(a.0, b.0))
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for L {
            type Output = L;
            #[inline(always)]
            fn $f(self, b: L) -> L {
                L(self.0 $op b.0)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for L {
    type Output = L;
    #[inline(always)]
    fn neg(self) -> L {
        L(-self.0)
    }
}
