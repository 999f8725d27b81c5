//! The number type the contact law is written over, and a 3-vector of it.
//!
//! Every sub-model of the law is one generic function over [`Real`]: plain
//! `f64` (one contact, `Mask = bool`) or a packed lane type
//! (crate-private, [`super::batch::LANES`] contacts side by side). A
//! branch of the scalar law is written as a [`Real::select`] between the
//! values computed both ways, so that the packed lanes can take it per lane;
//! IEEE arithmetic is exact per lane and every function keeps one fixed
//! association of its sums and products, so each lane has the bits of the
//! same contact evaluated alone.

use glam::DVec3;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number per contact: `f64`, or one per lane of a packed type.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A truth value per contact.
    type Mask: Copy;
    /// The same value in every lane.
    fn splat(v: f64) -> Self;
    /// Square root per lane.
    fn sqrt(self) -> Self;
    /// Absolute value per lane.
    fn abs(self) -> Self;
    /// `f64::max(self, 0.0)` (NaN gives 0).
    fn max0(self) -> Self;
    /// `f64::copysign(self, sign)`.
    fn copysign_of(self, sign: Self) -> Self;
    /// `self > b` per lane.
    fn gt(self, b: Self) -> Self::Mask;
    /// `self < b` per lane.
    fn lt(self, b: Self) -> Self::Mask;
    /// `self == 0.0` (true for both zeros).
    fn eq0(self) -> Self::Mask;
    /// `a && b` per lane.
    fn and(a: Self::Mask, b: Self::Mask) -> Self::Mask;
    /// `a` where `m`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `m` when it is one truth value that code may branch on (one
    /// contact), `None` for packed lanes, which take both sides.
    #[inline(always)]
    fn known(_m: Self::Mask) -> Option<bool> {
        None
    }
}

/// A value that [`select_with`] can choose per lane: a number, a vector, or
/// a pair of them.
pub trait Select<R: Real>: Copy {
    /// `a` where `m`, else `b`.
    fn select(m: R::Mask, a: Self, b: Self) -> Self;
}

impl<R: Real> Select<R> for R {
    #[inline(always)]
    fn select(m: R::Mask, a: Self, b: Self) -> Self {
        R::select(m, a, b)
    }
}

impl<R: Real> Select<R> for V3<R> {
    #[inline(always)]
    fn select(m: R::Mask, a: Self, b: Self) -> Self {
        V3::select(m, a, b)
    }
}

impl<R: Real, A: Select<R>, B: Select<R>> Select<R> for (A, B) {
    #[inline(always)]
    fn select(m: R::Mask, a: Self, b: Self) -> Self {
        (A::select(m, a.0, b.0), B::select(m, a.1, b.1))
    }
}

/// `a()` where `m`, else `b()`: one contact branches and computes only the
/// side it takes (a square root or a division it skips), packed lanes
/// compute both and select per lane. Either way each lane gets the bits of
/// the side it takes, so the law stays one source for every width.
///
/// The closures are `#[inline(always)]` at every call: the AVX2 lanes'
/// arithmetic is intrinsics that inline only into code compiled for AVX2
/// ([`crate::isa`]), so a closure left to the inliner's choice would stay a
/// function of its own, calling each intrinsic.
#[inline(always)]
pub fn select_with<R: Real, T: Select<R>>(
    m: R::Mask,
    a: impl FnOnce() -> T,
    b: impl FnOnce() -> T,
) -> T {
    match R::known(m) {
        Some(true) => a(),
        Some(false) => b(),
        None => T::select(m, a(), b()),
    }
}

impl Real for f64 {
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max0(self) -> Self {
        self.max(0.0)
    }
    #[inline(always)]
    fn copysign_of(self, sign: Self) -> Self {
        self.copysign(sign)
    }
    #[inline(always)]
    fn gt(self, b: Self) -> bool {
        self > b
    }
    #[inline(always)]
    fn lt(self, b: Self) -> bool {
        self < b
    }
    #[inline(always)]
    fn eq0(self) -> bool {
        self == 0.0
    }
    #[inline(always)]
    fn and(a: bool, b: bool) -> bool {
        a && b
    }
    #[inline(always)]
    fn select(m: bool, a: Self, b: Self) -> Self {
        if m { a } else { b }
    }
    #[inline(always)]
    fn known(m: bool) -> Option<bool> {
        Some(m)
    }
}

/// A 3-vector of [`Real`]; its products keep glam's association.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct V3<R> {
    /// x component.
    pub x: R,
    /// y component.
    pub y: R,
    /// z component.
    pub z: R,
}

impl<R: Real> V3<R> {
    /// The zero vector.
    #[inline(always)]
    pub fn zero() -> Self {
        let z = R::splat(0.0);
        V3 { x: z, y: z, z }
    }
    /// glam's order: `(x x' + y y') + z z'`.
    #[inline(always)]
    pub fn dot(self, b: Self) -> R {
        self.x * b.x + self.y * b.y + self.z * b.z
    }
    /// `v . v`.
    #[inline(always)]
    pub fn length_squared(self) -> R {
        self.dot(self)
    }
    /// glam's order: `(y z' - y' z, z x' - z' x, x y' - x' y)`.
    #[inline(always)]
    pub fn cross(self, b: Self) -> Self {
        V3 {
            x: self.y * b.z - b.y * self.z,
            y: self.z * b.x - b.z * self.x,
            z: self.x * b.y - b.x * self.y,
        }
    }
    /// `s v`.
    #[inline(always)]
    pub fn scale(self, s: R) -> Self {
        V3 {
            x: s * self.x,
            y: s * self.y,
            z: s * self.z,
        }
    }
    /// `a` where `m`, else `b`.
    #[inline(always)]
    pub fn select(m: R::Mask, a: Self, b: Self) -> Self {
        V3 {
            x: R::select(m, a.x, b.x),
            y: R::select(m, a.y, b.y),
            z: R::select(m, a.z, b.z),
        }
    }
}

impl V3<f64> {
    /// As a glam vector.
    #[inline(always)]
    pub fn to_dvec3(self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }
}

impl From<DVec3> for V3<f64> {
    #[inline(always)]
    fn from(v: DVec3) -> Self {
        V3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

impl<R: Real> Add for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        V3 {
            x: self.x + b.x,
            y: self.y + b.y,
            z: self.z + b.z,
        }
    }
}

impl<R: Real> Sub for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        V3 {
            x: self.x - b.x,
            y: self.y - b.y,
            z: self.z - b.z,
        }
    }
}

impl<R: Real> Neg for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        V3 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

/// `v / s`, per component.
impl<R: Real> Div<R> for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn div(self, s: R) -> Self {
        V3 {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
}

/// `v s`, per component (the Taylor update's form).
impl<R: Real> Mul<R> for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, s: R) -> Self {
        V3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}
