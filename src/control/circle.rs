//! The circle map z = F(q_e) of eqs. (5)–(9) and the rows b1, b2 of
//! B(q_e) in eq. (11).
//!
//! Every point (x_e, y_e) off the y_e axis lies on exactly one circle of the
//! family 𝒪 of eq. (5): the circle through the origin, centred on the y_e axis
//! and tangent to the x_e axis there. θ_d is the angle of its tangent at the
//! cart, a the signed arc length from the origin, α the heading error to that
//! tangent.
//!
//! The printed formulas are written in β = y_e/x_e; they divide by zero on the
//! y_e axis and lose all precision near y_e = 0. This module evaluates the same
//! functions through the half-angle φ = arctan(y_e/x_e) and the unit vector
//! (x_e, y_e)/ρ instead (derivation: proofs/circle-map.md), which is accurate
//! over the whole plane and needs one arctangent and, for α, b1 and b2, one
//! `sin_cos` of θ_e. Where both components are in the range where their squares
//! are safely normal (every state a cart visits off the axes) a shorter form in
//! ρ² and 1/y_e, without a square root, is evaluated inline; the exact forms sit
//! out of line behind that one well-predicted branch (proofs/circle-map.md §5).
//!
//! # Conventions on the singular sets (proofs/singular-sets.md)
//! - y_e = 0, x_e ≠ 0: a = x_e, θ_d = 0; the functions are smooth there.
//! - The set 𝒟, x_e = 0 (either sign of zero), y_e ≠ 0: every output is the
//!   limit from x_e > 0. θ_d = π, a = (π/2)·|y_e| > 0.
//! - The origin: θ_d = 0, a = 0, α = θ_e wrapped, b1 = cos θ_e, b2 = 0.
//! - The set ℰ, α = −π: α is reported in (−π, π], so ℰ is reported as α = π.
//! - b2 grows like 2/ρ; below ρ = 2/`MAX` (subnormal distances) it saturates at
//!   ±`MAX`. [`CircleMap::b2_a`], the product the law needs, never does.
//!
//! Every output is finite for finite input; nothing panics.

use crate::frame::ErrorPose;
use crate::pose::wrap_angle;
use crate::real::Real;

/// The bound B = √(1 + π²/4) ≈ 1.862 on |b1| over the whole plane (proofs/circle-map.md §2,
/// Statement item 3): b1 = cos α − m(θ_d)·sin α with |m| ≤ π/2. The sequencer's turn caps and
/// stop gain and the scenario checks derive their bounds from it.
///
/// ```
/// use sordalen::circle;
/// let b: f64 = circle::b1_bound();
/// assert!((b - (1.0 + core::f64::consts::PI.powi(2) / 4.0).sqrt()).abs() < 1e-15);
/// ```
#[must_use]
pub fn b1_bound<T: Real>() -> T {
    (T::one() + T::PI() * T::PI() / T::lit(4.0)).sqrt()
}

/// The circle map at one error q_e: z = F(q_e) = (a, α) of eq. (9), the
/// tangent angle θ_d, and the rows b1, b2 of B(q_e), eq. (11).
/// Proof: [`proofs::circle_map`](crate::proofs::circle_map) (eqs. (6)–(13)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CircleMap<T> {
    /// Tangent angle θ_d(x_e, y_e) of the circle at the cart, eq. (6), in
    /// (−π, π] \[rad\].
    pub theta_d: T,
    /// Signed arc length a(x_e, y_e) from the origin to the cart along the
    /// circle, eq. (7) \[m\]; it has the sign of x_e, and ρ ≤ |a| ≤ (π/2)·ρ.
    pub a: T,
    /// Orientation error α = θ_e − θ_d wrapped to (−π, π], eq. (8) \[rad\].
    pub alpha: T,
    /// b1 = ∂a/∂x_e·cos θ_e + ∂a/∂y_e·sin θ_e, eq. (11) \[1\]: the rate of a per
    /// unit of v. |b1| ≤ √(1 + π²/4).
    pub b1: T,
    /// b2 = −(∂θ_d/∂x_e·cos θ_e + ∂θ_d/∂y_e·sin θ_e), eqs. (11), (13) \[1/m\]:
    /// the rate of α per unit of v. |b2| ≤ 2/ρ.
    pub b2: T,
    /// The product b2·a \[1\], computed without forming b2; |b2·a| ≤ π.
    pub b2_a: T,
}

/// The circle map F(q_e) and the rows of B(q_e), eqs. (6)–(13).
///
/// ```
/// use sordalen::{ErrorPose, circle};
/// use core::f64::consts::FRAC_PI_2;
/// // (1, 1) lies a quarter of the way round the unit circle centred at (0, 1).
/// let z = circle::eval(&ErrorPose::new(1.0, 1.0, FRAC_PI_2));
/// assert!((z.a - FRAC_PI_2).abs() < 1e-15);
/// assert!((z.theta_d - FRAC_PI_2).abs() < 1e-15);
/// assert!(z.alpha.abs() < 1e-15); // heading along the tangent
/// assert!((z.b1 - 1.0).abs() < 1e-15); // then a grows at the rate v
/// ```
/// Proof: [`proofs::circle_map`](crate::proofs::circle_map) (and [`proofs::singular_sets`](crate::proofs::singular_sets)).
#[must_use]
#[inline(always)]
pub fn eval<T: Real>(q_e: &ErrorPose<T>) -> CircleMap<T> {
    let ErrorPose {
        x_e: x,
        y_e: y,
        theta_e,
    } = *q_e;
    // The generic case, inlined into the caller: both components in the range where their
    // squares are safely normal and finite. Off it (the axes, the origin, tiny and huge
    // distances, NaN) the exact forms, out of line.
    let (ax, ay) = (x.abs(), y.abs());
    if ax >= T::NORM_SMALL && ay >= T::NORM_SMALL && ax <= T::NORM_BIG && ay <= T::NORM_BIG {
        generic(x, y, theta_e)
    } else {
        exact(x, y, theta_e)
    }
}

/// The circle map in the forms that are exact on the singular sets and scale tiny and huge
/// distances (proofs/circle-map.md §5, proofs/singular-sets.md).
#[inline(never)]
fn exact<T: Real>(x: T, y: T, theta_e: T) -> CircleMap<T> {
    let zero = T::zero();
    let one = T::one();
    let two = T::lit(2.0);
    let (sin_e, cos_e) = theta_e.sin_cos();

    if x == zero && y == zero {
        return CircleMap {
            theta_d: zero,
            a: zero,
            alpha: wrap_angle(theta_e),
            b1: cos_e,
            b2: zero,
            b2_a: zero,
        };
    }

    // Scale by an exact power of two so that ρ² is safely normal: θ_d, α, b1 and b2·a do not
    // depend on the scale, a scales like ρ and b2 like 1/ρ (proofs/circle-map.md §5).
    // s = sign(x_e), with +1 on x_e = ±0, taken before scaling can flush a subnormal to zero.
    let s = if x < zero { -one } else { one };
    let big = x.abs().max(y.abs());
    let (x, y, up) = if big < T::NORM_SMALL {
        (x * T::SCALE_UP, y * T::SCALE_UP, T::SCALE_UP)
    } else if big > T::NORM_BIG {
        (x * T::SCALE_DOWN, y * T::SCALE_DOWN, T::SCALE_DOWN)
    } else {
        (x, y, one)
    };
    let rho = (x * x + y * y).sqrt();
    // The unit vector (x̂, ŷ) = (x_e, y_e)/ρ, by division so that it is exactly (±1, 0) on the axis.
    let (xh, yh) = (x / rho, y / rho);

    // φ = arctan(y_e/x_e) in [−π/2, π/2].
    let phi = (s * y).atan2(x.abs());
    let (sin_phi, cos_phi) = (s * yh, xh.abs());
    let q = phi_over_sin(phi, sin_phi);

    // θ_d = 2φ (eq. 6); its sine and cosine from φ's, without a trig call.
    let u = two * phi;
    let sin_u = two * sin_phi * cos_phi;
    let cos_u = (cos_phi - sin_phi) * (cos_phi + sin_phi);
    let m = tangent_normal_slope(u, sin_u, sin_phi, q);

    // ∇a = t − m·n with t = (cos θ_d, sin θ_d), n = (−sin θ_d, cos θ_d).
    let a_x = cos_u + m * sin_u;
    let a_y = sin_u - m * cos_u;
    let cross = yh * cos_e - xh * sin_e;

    let theta_d = if u == -T::PI() { T::PI() } else { u };
    CircleMap {
        theta_d,
        a: (s * rho * q / up).saturate(),
        alpha: wrap_angle(theta_e - theta_d),
        b1: a_x * cos_e + a_y * sin_e,
        b2: b2(x, y, rho, up, cos_e, sin_e, cross),
        b2_a: two * s * q * cross,
    }
}

/// The circle map where 2⁻⁴⁸⁰ ≤ |x_e|, |y_e| ≤ 2⁵⁰⁰ in f64 (2⁻⁵⁰ and 2⁶⁰ in f32), in the forms
/// of proofs/circle-map.md §5 that need no square root: with ρ² = x_e² + y_e², φ = arctan(y_e/x_e)
/// and t = φ/y_e = s·q/ρ, a = t·ρ², sin θ_d = 2x_e y_e/ρ², cos θ_d = (x_e − y_e)(x_e + y_e)/ρ²,
/// 1/(2 sin²φ) = ρ²/(2y_e²), q² = t²ρ², b2 = 2w/ρ² and b2·a = 2t·w with w = y_e cos θ_e − x_e sin θ_e.
/// The three divisions, y_e/x_e, 1/ρ² and 1/y_e, are independent of each other; nothing after the
/// arctangent divides.
#[inline(always)]
pub(crate) fn generic<T: Real>(x: T, y: T, theta_e: T) -> CircleMap<T> {
    let one = T::one();
    let two = T::lit(2.0);
    let r2 = x * x + y * y;
    let inv_r2 = one / r2;
    let inv_y = one / y;
    // φ = arctan(y_e/x_e) in (−π/2, π/2), and t = φ/y_e. The quotient is normal, and `atan`
    // (condition ≤ 1) passes on its rounding as at most half an ulp; it costs half of `atan2`
    // (proofs/circle-map.md §5).
    let phi = (y / x).atan();
    let t = phi * inv_y;
    let (sin_e, cos_e) = theta_e.sin_cos();

    // θ_d = 2φ (eq. 6), its sine and cosine without a trig call.
    let u = two * phi;
    let sin_u = two * x * y * inv_r2;
    let cos_u = (x - y) * (x + y) * inv_r2;
    let m = if u.abs() >= one {
        // (θ_d − sin θ_d)/(2 sin²φ), the quotient of `tangent_normal_slope`.
        (u - sin_u) * (r2 * inv_y * inv_y) * T::lit(0.5)
    } else {
        two * u * slope_series(u) * (t * t * r2)
    };

    let a_x = cos_u + m * sin_u;
    let a_y = sin_u - m * cos_u;
    let w = y * cos_e - x * sin_e;
    let theta_d = if u == -T::PI() { T::PI() } else { u };
    CircleMap {
        theta_d,
        a: t * r2,
        alpha: wrap_angle(theta_e - theta_d),
        b1: a_x * cos_e + a_y * sin_e,
        b2: two * w * inv_r2,
        b2_a: two * t * w,
    }
}

/// b2 = 2(y_e cos θ_e − x_e sin θ_e)/ρ², eq. (13), from the inputs scaled by `up` (so that ρ² is
/// safely normal); the result is for the unscaled inputs. `cross` = ŷ cos θ_e − x̂ sin θ_e.
///
/// Each term is formed as ((2w/ρ²)·up)·c with w = y_e or x_e and c = cos θ_e or sin θ_e: the
/// intermediate 2w/ρ² at the true scale is never smaller than the term because |c| ≤ 1, so a
/// subnormal y_e, or a tiny c, is rounded once at the magnitude of its term. Where that
/// overflows (ρ below about 1e-308) the unit-vector form 2·cross/ρ, saturated at ±`MAX`, gives the
/// sign (proofs/singular-sets.md §5).
#[inline]
fn b2<T: Real>(x: T, y: T, rho: T, up: T, cos_e: T, sin_e: T, cross: T) -> T {
    let two = T::lit(2.0);
    let k2 = two / (rho * rho);
    let b2 = ((k2 * y) * up) * cos_e - ((k2 * x) * up) * sin_e;
    if b2.is_finite() {
        b2
    } else {
        ((two * cross / rho) * up).saturate()
    }
}

/// q(φ) = φ/sin φ for |φ| ≤ π/2, with its limit 1 at φ = 0; in [1, π/2].
#[inline]
fn phi_over_sin<T: Real>(phi: T, sin_phi: T) -> T {
    if phi == T::zero() {
        T::one()
    } else {
        phi / sin_phi
    }
}

/// m(θ_d) = (θ_d − sin θ_d)/(1 − cos θ_d) = −∇a·n, the slope of a across the
/// circles (proofs/circle-map.md §2); odd, in [−π/2, π/2] for |θ_d| ≤ π.
///
/// `u` = θ_d = 2φ, `sin_u` = sin θ_d, `sin_phi` = sin φ, `q` = φ/sin φ.
/// For |θ_d| ≥ 1 the quotient is formed directly: the numerator then cancels
/// by at most a factor 1/(1 − sin 1) < 6.3. Below 1, θ_d − sin θ_d is a
/// series in θ_d³ and the denominator 2 sin²φ = θ_d²/(2q²) is divided out
/// exactly, so m = 2·θ_d·S(θ_d²)·q², which neither cancels nor underflows.
#[inline]
fn tangent_normal_slope<T: Real>(u: T, sin_u: T, sin_phi: T, q: T) -> T {
    let two = T::lit(2.0);
    if u.abs() >= T::one() {
        return (u - sin_u) / (two * sin_phi * sin_phi);
    }
    two * u * slope_series(u) * q * q
}

/// S(u²) = (u − sin u)/u³ for |u| < 1, the series of [`tangent_normal_slope`] below 1.
#[inline]
fn slope_series<T: Real>(u: T) -> T {
    // (u − sin u)/u³ = Σ_{j≥0} (−1)^j u^{2j}/(2j+3)!, truncated after u¹⁴:
    // the first omitted term is below 6/19! < 5e-17 of the sum for |u| < 1.
    const C: [f64; 8] = [
        1.0 / 6.0,
        -1.0 / 120.0,
        1.0 / 5040.0,
        -1.0 / 362_880.0,
        1.0 / 39_916_800.0,
        -1.0 / 6_227_020_800.0,
        1.0 / 1_307_674_368_000.0,
        -1.0 / 355_687_428_096_000.0,
    ];
    // Estrin's scheme: a dependency chain of depth 4 instead of Horner's 8.
    let c = |i: usize| T::lit(C[i]);
    let w = u * u;
    let w2 = w * w;
    let w4 = w2 * w2;
    let p01 = c(0) + c(1) * w;
    let p23 = c(2) + c(3) * w;
    let p45 = c(4) + c(5) * w;
    let p67 = c(6) + c(7) * w;
    (p01 + w2 * p23) + w4 * (p45 + w2 * p67)
}
