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
    /// The value of an `f64` literal in this type, rounded to nearest.
    fn lit(value: f64) -> Self;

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
    #[inline]
    fn lit(value: f64) -> Self {
        // Rounding to nearest is the documented intent of the conversion.
        #[allow(clippy::cast_possible_truncation)]
        let v = value as f32;
        v
    }
}

impl Real for f64 {
    #[inline]
    fn lit(value: f64) -> Self {
        value
    }
}
