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
    // The five constants below are the range analysis of the crate's own forms (circle-map.md
    // §5, singular-sets.md): hidden from the documentation, public only because the tests that
    // place states at those boundaries (tests/point_step.rs and others) name them.
    /// Below this magnitude, x² + y² may lose precision to underflow.
    #[doc(hidden)]
    const NORM_SMALL: Self;
    /// Above this magnitude, x² + y² may overflow.
    #[doc(hidden)]
    const NORM_BIG: Self;
    /// A power of two that brings any finite value below [`Real::NORM_SMALL`] to at least it
    /// without overflow: 2^600 for f64, 2^100 for f32.
    #[doc(hidden)]
    const SCALE_UP: Self;
    /// The reciprocal of [`Real::SCALE_UP`], which brings any finite value above
    /// [`Real::NORM_BIG`] below it without underflow of the larger component.
    #[doc(hidden)]
    const SCALE_DOWN: Self;
    /// √ε: below this |φ|, φ/sin φ = 1 + φ²/6 rounds to 1.
    #[doc(hidden)]
    const SQRT_EPSILON: Self;

    /// The value of an `f64` literal in this type, rounded to nearest.
    fn lit(value: f64) -> Self;

    /// The least value greater than `self` (`f64::next_up`).
    #[must_use]
    fn next_up(self) -> Self;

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
        // Two selects on comparisons that are false for NaN: a min and a max instruction.
        let max = Self::max_value();
        let below = if self > max { max } else { self };
        if below < -max { -max } else { below }
    }
}

/// A value rejected by [`check`]: NaN, infinite, or outside its range. Each constructor's error
/// reports it in its own words ([`crate::GainsError`], [`crate::ArrivalError`],
/// [`crate::LimitsError`], [`crate::ConfigError`]); the generic message is
/// "{field} = {value} is out of range ({range})".
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{field} = {value} is out of range ({range})")]
pub struct OutOfRange {
    /// The field or parameter.
    pub field: &'static str,
    /// The rejected value, as an `f64`.
    pub value: f64,
    /// The allowed range, in words (`"> 0"`, `">= 0"`, …).
    pub range: &'static str,
}

/// The one "finite and in range" check of the crate's validated constructors: `value` if it is
/// finite and `ok` (the range condition, evaluated by the caller), else [`OutOfRange`] with
/// `field`, the value as an `f64` and `range` in words.
///
/// ```
/// use sordalen::real::{OutOfRange, check};
/// assert_eq!(check("k", 2.0, 2.0 > 0.0, "> 0"), Ok(2.0));
/// let nan = check("k", f64::NAN, true, "> 0").unwrap_err();
/// assert!(nan.value.is_nan() && nan.field == "k");
/// assert_eq!(
///     check("k", 0.0_f32, 0.0 > 0.0, "> 0"),
///     Err(OutOfRange { field: "k", value: 0.0, range: "> 0" })
/// );
/// ```
#[inline]
pub fn check<T: Real>(
    field: &'static str,
    value: T,
    ok: bool,
    range: &'static str,
) -> Result<T, OutOfRange> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(OutOfRange {
            field,
            value: value.to_f64().unwrap_or(f64::NAN),
            range,
        })
    }
}

/// [`check`] for the range > 0.
#[inline]
pub fn positive<T: Real>(field: &'static str, value: T) -> Result<T, OutOfRange> {
    check(field, value, value > T::zero(), "> 0")
}

/// [`check`] for the range ≥ 0 (`">= 0"` in words).
#[inline]
pub fn non_negative<T: Real>(field: &'static str, value: T) -> Result<T, OutOfRange> {
    check(field, value, value >= T::zero(), ">= 0")
}

impl Real for f32 {
    const NORM_SMALL: Self = pow2_f32(-50); // squares ≥ 2^-100, normal
    const NORM_BIG: Self = pow2_f32(60); // squares ≤ 2^121, finite
    const SCALE_UP: Self = pow2_f32(100); // 2^-149 becomes 2^-49
    const SCALE_DOWN: Self = pow2_f32(-100); // 2^128 becomes 2^28
    const SQRT_EPSILON: Self = 3.452_669_8e-4; // 2^-11.5, rounded
    #[inline]
    fn lit(value: f64) -> Self {
        // Rounding to nearest is the documented intent of the conversion.
        #[allow(clippy::cast_possible_truncation)]
        let v = value as f32;
        v
    }
    #[inline]
    fn next_up(self) -> Self {
        f32::next_up(self)
    }
}

impl Real for f64 {
    const NORM_SMALL: Self = pow2_f64(-480); // squares ≥ 2^-960, normal
    const NORM_BIG: Self = pow2_f64(500); // squares ≤ 2^1001, finite
    const SCALE_UP: Self = pow2_f64(600); // 2^-1074 becomes 2^-474
    const SCALE_DOWN: Self = pow2_f64(-600); // 2^1024 becomes 2^424
    const SQRT_EPSILON: Self = pow2_f64(-26);
    #[inline]
    fn lit(value: f64) -> Self {
        value
    }
    #[inline]
    fn next_up(self) -> Self {
        f64::next_up(self)
    }
}

/// 2^e as an f64, exactly, for a normal exponent e.
const fn pow2_f64(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// 2^e as an f32, exactly, for a normal exponent e.
const fn pow2_f32(e: i32) -> f32 {
    f32::from_bits(((127 + e) as u32) << 23)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_two_are_exact() {
        assert_eq!(pow2_f64(-600), 1.0 / (2.0f64.powi(300) * 2.0f64.powi(300)));
        assert_eq!(pow2_f64(600) * pow2_f64(-600), 1.0);
        assert_eq!(pow2_f32(100) * pow2_f32(-100), 1.0);
        assert_eq!(pow2_f64(-26), f64::EPSILON.sqrt());
    }
}
