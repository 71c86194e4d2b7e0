//! The floating-point types the crate is generic over.
//!
//! Every algorithm in the core is written once, for any [`Real`]; the trait is
//! implemented for `f32` and `f64` only, so that constants can be converted
//! without a fallible cast.

use core::fmt::{Debug, Display};
use num_traits::{Float, FloatConst};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A floating-point scalar: `f32` or `f64`.
///
/// The trait is sealed: the core's accuracy arguments (series cut-offs,
/// saturation at the largest finite value) are made for IEEE 754 binary32 and
/// binary64 and for nothing else.
pub trait Real:
    Float + FloatConst + Debug + Display + Default + Send + Sync + 'static + sealed::Sealed
{
    /// Below this magnitude, x² + y² may lose precision to underflow.
    const NORM_SMALL: Self;
    /// Above this magnitude, x² + y² may overflow.
    const NORM_BIG: Self;

    /// The value of an `f64` literal in this type, rounded to nearest.
    fn lit(value: f64) -> Self;

    /// √(x² + y²) to within an ulp, without overflow or underflow: the plain formula where the
    /// squares are safely normal and finite, `hypot` elsewhere (it is several times slower).
    #[must_use]
    #[inline]
    fn norm(x: Self, y: Self) -> Self {
        let m = x.abs().max(y.abs());
        if m > Self::NORM_SMALL && m < Self::NORM_BIG {
            (x * x + y * y).sqrt()
        } else {
            x.hypot(y)
        }
    }

    /// `self` with an infinite value replaced by the finite value of the same
    /// sign and largest magnitude; finite values and NaN pass unchanged.
    #[must_use]
    #[inline]
    fn saturate(self) -> Self {
        if self.is_infinite() {
            Self::max_value().copysign(self)
        } else {
            self
        }
    }
}

impl Real for f32 {
    const NORM_SMALL: Self = 8.881_784e-16; // 2^-50: squares ≥ 2^-100, normal
    const NORM_BIG: Self = 1.152_921_5e18; // 2^60: squares ≤ 2^121, finite
    #[inline]
    fn lit(value: f64) -> Self {
        // Rounding to nearest is the documented intent of the conversion.
        #[allow(clippy::cast_possible_truncation)]
        let v = value as f32;
        v
    }
}

impl Real for f64 {
    const NORM_SMALL: Self = 3.186_183_822_264_905e-145; // 2^-480: squares ≥ 2^-960, normal
    const NORM_BIG: Self = 3.273_390_607_896_142e150; // 2^500: squares ≤ 2^1001, finite
    #[inline]
    fn lit(value: f64) -> Self {
        value
    }
}
