//! The conventions of the circle map on its singular sets (proofs/singular-sets.md): the x_e
//! axis, the set 𝒟 (x_e = 0, y_e ≠ 0), the origin, the set ℰ (α = −π), and finiteness of every
//! output for every finite input.
//!
//! Several values here are exact by construction (for example a = x_e on the x_e axis, where
//! ρ = |x_e| and φ/sin φ = 1 are formed without rounding); those are compared with `==` and
//! the test says why. Everything else is compared with a named tolerance.

mod common;

use approx::assert_relative_eq;
use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::{CircleMap, ErrorPose, Gains, PointLaw, Pose, circle, law, wrap_angle};

const EPS: f64 = f64::EPSILON;

/// Rounding of an output of `circle::eval` of size O(1) (θ_d, α, b1, b2_a, and a/ρ, b2·ρ
/// relatively): each is formed from correctly rounded or 1-ulp library values (`atan2`,
/// `hypot`, `sin_cos`) by at most four further roundings of terms bounded by 2, so its error
/// is below 4ε. Derived.
const ROUNDING: f64 = 4.0 * EPS;

/// Absolute error of one rounding into the subnormal range is at most 2^−1075; where an
/// expected value and the computed one are both subnormal they may differ by twice that,
/// 2^−1074 = 5e-324. Derived.
const UNDERFLOW: f64 = 5e-324;

/// Lipschitz constant of every output (absolutely for θ_d, α, b1, b2_a; relatively for a and b2)
/// with respect to the ratio r of the small coordinate to the large one, next to the x_e axis
/// (r = |y_e/x_e|) and next to 𝒟 (r = |x_e/y_e|). Derived from the forms of
/// proofs/circle-map.md §1–§3 (φ moves by at most r): |Δθ_d|, |Δα| ≤ 2r; |Δa|/|a| ≤ r;
/// |Δb2|/|b2 scale| ≤ 2r; |Δb2_a| ≤ (2 + π)r; |Δb1| ≤ 2r·(|∂a_x/∂θ_d| + |∂a_y/∂θ_d|) with
/// |∂a_x/∂θ_d|, |∂a_y/∂θ_d| ≤ 1 + sup|m'| + sup|m| = 2 + π/2, so |Δb1| ≤ 15r. With r < 2e-23
/// on the generated offsets this term is below 4e-22, far below [`ROUNDING`].
const RATIO_SLOPE: f64 = 16.0;

/// `x` with ±∞ replaced by ±`f64::MAX`: the documented saturation of a and b2.
fn saturate(x: f64) -> f64 {
    if x.is_infinite() {
        f64::MAX.copysign(x)
    } else {
        x
    }
}

/// +1 for y ≥ +0, −1 for y ≤ −0 (the sign bit).
fn sign_of(y: f64) -> f64 {
    1.0f64.copysign(y)
}

/// The angle x − y reduced to (−π, π]: the distance of two angles modulo 2π.
fn angle_diff(x: f64, y: f64) -> f64 {
    wrap_angle(x - y)
}

/// True when every field of the map is finite.
fn all_finite(z: &CircleMap<f64>) -> bool {
    [z.theta_d, z.a, z.alpha, z.b1, z.b2, z.b2_a]
        .iter()
        .all(|v| v.is_finite())
}

// ---------------------------------------------------------------------------------------------
// §1 The x_e axis.

/// The exact conventions on the x_e axis at `q_e` (y_e = ±0, x_e ≠ 0 finite).
fn check_x_axis(q_e: &ErrorPose<f64>) -> Result<(), TestCaseError> {
    let z = circle::eval(q_e);
    let (sin_e, cos_e) = q_e.theta_e.sin_cos();
    // Exact by construction: ρ = hypot(x_e, ±0) = |x_e|, φ = atan2(±0, |x_e|) = ±0, so
    // q = 1 and a = sign(x_e)·|x_e|·1; ∇a = (1, ±0) so b1 = 1·cos θ_e + (±0)·sin θ_e.
    prop_assert_eq!(z.a, q_e.x_e, "a at {:?}", q_e);
    prop_assert_eq!(z.theta_d, 0.0, "θ_d at {:?}", q_e);
    prop_assert_eq!(z.b1, cos_e, "b1 at {:?}", q_e);
    // Exact: θ_e − (±0) = θ_e.
    prop_assert_eq!(z.alpha, wrap_angle(q_e.theta_e), "α at {:?}", q_e);
    // b2·a = 2q·sin(φ − θ_e) = −2 sin θ_e (φ = 0, q = 1), to rounding.
    prop_assert!(
        (z.b2_a + 2.0 * sin_e).abs() <= ROUNDING * (2.0 * sin_e).abs() + UNDERFLOW,
        "b2·a = {:e}, want {:e} at {q_e:?}",
        z.b2_a,
        -2.0 * sin_e
    );
    // b2 = −2 sin θ_e / x_e to rounding (saturated where 2/|x_e| overflows).
    let b2 = saturate(-2.0 * sin_e / q_e.x_e);
    prop_assert!(
        (z.b2 - b2).abs() <= ROUNDING * b2.abs() + UNDERFLOW,
        "b2 = {:e}, want {b2:e} at {q_e:?}",
        z.b2
    );
    Ok(())
}

/// Points on the x_e axis checked in every case besides the generated one: both signs of zero,
/// θ_e = ±π, the extremes of the range, and shrunk failures of `x_axis_gives_a_equal_to_x_e`.
const X_AXIS_POINTS: [(f64, f64, f64); 10] = [
    (1.0, 0.0, 0.0),
    (-2.5, 0.0, 1.0),
    (3.0, -0.0, -PI),
    (-1e-300, -0.0, PI),
    (f64::MAX, 0.0, FRAC_PI_2),
    (-f64::MAX, 0.0, -2.0),
    (5e-324, 0.0, 1.0),
    (-5e-324, -0.0, 7.0),
    // Shrunk failure: b2 = −9.9819582589693e-166 against −2 sin θ_e/x_e =
    // −9.981958264046301e-166 (5e-10 relative): in `circle::b2`, (2/ρ²)·sin θ_e underflows to a
    // subnormal (4e-315) before the product with x_e. (At 1.3038198344382747e151 before d69631a.)
    (2.453_720_536_096_348_3e149, 0.0, PI),
    // Shrunk failure (at 6.027224900316327e-24; 49 is the same case): b1 = 0.9999999999999998,
    // not cos 0 = 1, because x̂ = x_e·(1/ρ) = 49·fl(1/49) = 1 − 2^−53 is not exactly 1, so
    // cos θ_d = cos²φ − sin²φ ≠ 1 (circle::eval since d69631a).
    (49.0, 0.0, 0.0),
];

/// Pairs (on the x_e axis, next to it) checked in every case of
/// `x_axis_is_approached_continuously` besides the generated one.
const NEXT_TO_X_AXIS_POINTS: [[(f64, f64, f64); 2]; 1] = [
    // Shrunk failures at (3.29e-15, 1e-323, 0) and (5.23e-16, 5e-324, 1.63); here the worst of a
    // scan: a = 0.7 instead of 0.8. φ = atan2(y_e, x_e) = 3.5e-323 and sin φ = y_e·(1/ρ) =
    // 4e-323 are subnormals with three significant bits, rounded differently, so
    // q = φ/sin φ = 7/8 (circle::eval since d69631a; before it, y_e/ρ was rounded like φ).
    [(0.8, 0.0, 0.3), (0.8, 3e-323, 0.3)],
];

proptest! {
    /// Checks proofs/singular-sets.md §1: on the x_e axis (y_e = ±0, x_e ≠ 0 over the whole
    /// finite range) a = x_e, θ_d = 0, b1 = cos θ_e and α = wrap(θ_e) exactly, and
    /// b2 = −2 sin θ_e/x_e, b2·a = −2 sin θ_e to rounding.
    #[test]
    fn x_axis_gives_a_equal_to_x_e(q_e in x_axis_error_pose()) {
        check_x_axis(&q_e)?;
        for &(x, y, th) in &X_AXIS_POINTS {
            check_x_axis(&ErrorPose::new(x, y, th))?;
        }
    }

    /// Checks proofs/singular-sets.md §1: the x_e-axis values are the limits from y_e ≠ 0: at
    /// y_e a few ulps of zero or 1e-300·|x_e| every output is within rounding (plus the
    /// first-order change [`RATIO_SLOPE`]·r, r = |y_e/x_e| < 2e-23) of its y_e = 0 value.
    #[test]
    fn x_axis_is_approached_continuously((on, next) in next_to_x_axis()) {
        let fixed = NEXT_TO_X_AXIS_POINTS
            .iter()
            .map(|&[(x0, y0, t0), (x, y, t)]| (ErrorPose::new(x0, y0, t0), ErrorPose::new(x, y, t)));
        for (on, next) in core::iter::once((on, next)).chain(fixed) {
            check_next_to_x_axis(&on, &next)?;
        }
    }
}

/// The continuity onto the x_e axis of `x_axis_is_approached_continuously` for one pair.
fn check_next_to_x_axis(on: &ErrorPose<f64>, next: &ErrorPose<f64>) -> Result<(), TestCaseError> {
    let (z0, z) = (circle::eval(on), circle::eval(next));
    let r = (next.y_e / next.x_e).abs();
    let tol = ROUNDING + RATIO_SLOPE * r;
    prop_assert!(
        (z.a - z0.a).abs() <= tol * z0.a.abs(),
        "a: {z:?} vs {z0:?} at {next:?}"
    );
    prop_assert!(
        angle_diff(z.theta_d, z0.theta_d).abs() <= tol,
        "θ_d: {z:?} vs {z0:?} at {next:?}"
    );
    prop_assert!(
        angle_diff(z.alpha, z0.alpha).abs() <= tol,
        "α: {z:?} vs {z0:?} at {next:?}"
    );
    prop_assert!(
        (z.b1 - z0.b1).abs() <= tol,
        "b1: {z:?} vs {z0:?} at {next:?}"
    );
    // b2 relative to its scale 2/ρ (it vanishes with sin θ_e on the axis).
    let b2_scale = 2.0 / next.x_e.abs();
    prop_assert!(
        (z.b2 - z0.b2).abs() <= tol * b2_scale,
        "b2: {z:?} vs {z0:?} at {next:?}"
    );
    prop_assert!(
        (z.b2_a - z0.b2_a).abs() <= tol,
        "b2·a: {z:?} vs {z0:?} at {next:?}"
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// §2 The set 𝒟.

/// The one-sided limit of the map at (x_e → 0±, y_e, θ_e) for y_e ≠ 0: `side` = +1 is the
/// convention on 𝒟, `side` = −1 the limit from x_e < 0. θ_d is reported as π from both sides
/// (its limits ±π agree modulo 2π); a_x → −1 from both sides, a_y → side·(π/2)·sign(y_e).
fn limit_on_d(y: f64, th: f64, side: f64) -> CircleMap<f64> {
    let (sin_e, cos_e) = th.sin_cos();
    let sy = sign_of(y);
    CircleMap {
        theta_d: PI,
        a: saturate(side * FRAC_PI_2 * y.abs()),
        alpha: wrap_angle(th - PI),
        b1: -cos_e + side * FRAC_PI_2 * sy * sin_e,
        b2: saturate(2.0 * cos_e / y),
        b2_a: side * PI * sy * cos_e,
    }
}

/// `z` agrees with `want` within `tol` (a and b2 relatively, the angles modulo 2π, the rest
/// absolutely); `b2_scale` is the scale of b2 (2/ρ).
fn near(z: &CircleMap<f64>, want: &CircleMap<f64>, tol: f64, b2_scale: f64) -> bool {
    (z.a - want.a).abs() <= tol * want.a.abs()
        && angle_diff(z.theta_d, want.theta_d).abs() <= tol
        && angle_diff(z.alpha, want.alpha).abs() <= tol
        && (z.b1 - want.b1).abs() <= tol
        && (z.b2 - want.b2).abs() <= tol * b2_scale.min(f64::MAX)
        && (z.b2_a - want.b2_a).abs() <= tol
}

/// The conventions on 𝒟 at `q_e` (x_e = ±0, y_e ≠ 0 finite).
fn check_on_d(q_e: &ErrorPose<f64>) -> Result<(), TestCaseError> {
    let z = circle::eval(q_e);
    let want = limit_on_d(q_e.y_e, q_e.theta_e, 1.0);
    // Exact: φ = atan2(y_e, +0) = ±fl(π/2), θ_d = 2φ = ±fl(π), and −fl(π) is reported as fl(π).
    prop_assert_eq!(z.theta_d, PI, "θ_d at {:?}", q_e);
    // Exact given θ_d = fl(π): the same subtraction and reduction.
    prop_assert_eq!(z.alpha, want.alpha, "α at {:?}", q_e);
    // a = (π/2)|y_e| to rounding (saturated beyond MAX).
    prop_assert!(
        (z.a - want.a).abs() <= ROUNDING * want.a + UNDERFLOW,
        "a = {:e}, want {:e} at {q_e:?}",
        z.a,
        want.a
    );
    prop_assert!(
        (z.b1 - want.b1).abs() <= ROUNDING,
        "b1 = {}, want {} at {q_e:?}",
        z.b1,
        want.b1
    );
    prop_assert!(
        (z.b2 - want.b2).abs() <= ROUNDING * want.b2.abs() + UNDERFLOW,
        "b2 = {:e}, want {:e} at {q_e:?}",
        z.b2,
        want.b2
    );
    prop_assert!(
        (z.b2_a - want.b2_a).abs() <= ROUNDING,
        "b2·a = {}, want {} at {q_e:?}",
        z.b2_a,
        want.b2_a
    );
    Ok(())
}

/// Points on 𝒟 checked in every case besides the generated ones: both signs of zero and of
/// y_e, θ_e on the axes, the extremes of the range, and shrunk failures of
/// `y_axis_takes_the_limit_from_positive_x_e`.
const D_POINTS: [(f64, f64, f64); 9] = [
    (0.0, 1.0, 0.0),
    (-0.0, 1.0, 0.0),
    (0.0, -2.0, FRAC_PI_2),
    (-0.0, -2.0, -FRAC_PI_2),
    (0.0, 3.0, PI),
    (-0.0, 1e-300, 1.0),
    (0.0, f64::MAX, -1.0),
    (-0.0, -5e-324, 1.0),
    // Shrunk failure: b2 = 1.7968590428241074e-166 against 2 cos θ_e/y_e =
    // 1.796859055221782e-166 (6.9e-9 relative): in `circle::b2`, (2/ρ²)·cos θ_e underflows to a
    // subnormal (2.6e-316) before the product with y_e. (At 1.4048330514375525e153, 3.5%
    // relative, before d69631a.)
    (0.0, 6.815_486_142_824_92e149, FRAC_PI_2),
];

proptest! {
    /// Checks proofs/singular-sets.md §2: on 𝒟 (x_e = ±0, y_e ≠ 0 over the whole finite range)
    /// θ_d = π, a = (π/2)|y_e|, b1 = −cos θ_e + (π/2)·sign(y_e)·sin θ_e, b2 = 2 cos θ_e/y_e,
    /// α = wrap(θ_e − π); these are the limits from x_e > 0: at x_e = +(a few ulps) or
    /// +1e-300·|y_e| every output is within rounding (plus [`RATIO_SLOPE`]·r, r = |x_e/y_e|)
    /// of them. From x_e < 0 the map tends to the other one-sided limit, a → −(π/2)|y_e|,
    /// b1 → −cos θ_e − (π/2)·sign(y_e)·sin θ_e, b2·a → −π·sign(y_e)·cos θ_e: a jumps across 𝒟.
    #[test]
    fn y_axis_takes_the_limit_from_positive_x_e(
        (on, next) in next_to_y_axis(),
        on_d in y_axis_error_pose(),
    ) {
        check_on_d(&on)?;
        check_on_d(&on_d)?;
        for &(x, y, th) in &D_POINTS {
            check_on_d(&ErrorPose::new(x, y, th))?;
        }
        let z = circle::eval(&next);
        let side = sign_of(next.x_e);
        let want = limit_on_d(next.y_e, next.theta_e, side);
        let r = (next.x_e / next.y_e).abs();
        let tol = ROUNDING + RATIO_SLOPE * r;
        prop_assert!(
            near(&z, &want, tol, 2.0 / next.y_e.abs()),
            "at {next:?}: got {z:?}, want the limit from side {side}: {want:?}"
        );
    }

    /// Checks proofs/singular-sets.md §2: across 𝒟 the sign of a jumps but |a|, θ_d and α
    /// (modulo 2π) and b2 are continuous: at x_e = ±(a few ulps) or ±1e-300·|y_e| they are within
    /// rounding (plus [`RATIO_SLOPE`]·r) of their values on 𝒟, and a has the sign of x_e.
    #[test]
    fn y_axis_keeps_abs_a_and_alpha_continuous((on, next) in next_to_y_axis()) {
        let (z0, z) = (circle::eval(&on), circle::eval(&next));
        let r = (next.x_e / next.y_e).abs();
        let tol = ROUNDING + RATIO_SLOPE * r;
        prop_assert!((z.a.abs() - z0.a.abs()).abs() <= tol * z0.a.abs(), "|a|: {z:?} vs {z0:?} at {next:?}");
        prop_assert_eq!(z.a.signum(), next.x_e.signum(), "sign of a at {:?}", next);
        prop_assert!(angle_diff(z.alpha, z0.alpha).abs() <= tol, "α: {z:?} vs {z0:?} at {next:?}");
        prop_assert!(angle_diff(z.theta_d, z0.theta_d).abs() <= tol, "θ_d: {z:?} vs {z0:?} at {next:?}");
        let b2_scale = 2.0 / next.y_e.abs();
        prop_assert!((z.b2 - z0.b2).abs() <= tol * b2_scale.min(f64::MAX), "b2: {z:?} vs {z0:?} at {next:?}");
    }
}

// ---------------------------------------------------------------------------------------------
// §3 The origin.

proptest! {
    /// Checks proofs/singular-sets.md §3: at the origin (every combination of signed zeros, every
    /// finite θ_e) θ_d = 0, a = 0, α = wrap(θ_e) ∈ (−π, π], b1 = cos θ_e, b2 = 0, b2·a = 0,
    /// exactly (returned by convention, with no arithmetic but the reduction of θ_e and its
    /// cosine), and the point law commands v = 0, ω = −k·wrap(θ_e) exactly.
    #[test]
    fn origin_convention(
        (x, y) in (signed_zero(), signed_zero()),
        th in prop_oneof![heading(), any_finite()],
        gains in gains(),
    ) {
        let z = circle::eval(&ErrorPose::new(x, y, th));
        let alpha = wrap_angle(th);
        prop_assert_eq!(z, CircleMap { theta_d: 0.0, a: 0.0, alpha, b1: th.cos(), b2: 0.0, b2_a: 0.0 });
        prop_assert!(z.alpha > -PI && z.alpha <= PI);
        // Exact: v = −(γ·b1)·0 = ±0 and ω = (γ·b1)·0 − k·α = −k·α.
        let u = law::point_command(&gains, &z);
        prop_assert_eq!(u.v, 0.0);
        prop_assert_eq!(u.omega, -gains.k() * alpha);
    }
}

// ---------------------------------------------------------------------------------------------
// §4 The set ℰ.

/// Points where θ_e − θ_d = ±π exactly in floating point: on the x_e axis (θ_e = ±π, θ_d = 0),
/// on 𝒟 (θ_e = ±0 or 2π, θ_d = π), on the diagonals (θ_d = 2·fl(π/4) = fl(π/2), or −fl(π/2)),
/// at the origin (θ_d = 0).
const E_POINTS: [(f64, f64, f64); 11] = [
    (1.0, 0.0, PI),
    (1.0, 0.0, -PI),
    (-3.0, -0.0, -PI),
    (0.0, 1.0, 0.0),
    (-0.0, -1.0, -0.0),
    (0.0, 2.0, 2.0 * PI),
    (1.0, 1.0, -FRAC_PI_2),
    (-1.0, 1.0, FRAC_PI_2),
    (2.0, -2.0, FRAC_PI_2),
    (0.0, 0.0, -PI),
    (-0.0, 0.0, PI),
];

proptest! {
    /// Checks proofs/singular-sets.md §4: ℰ is reported as α = +π, never −π. (i) At the points
    /// of [`E_POINTS`], and for |y_e| ≥ |x_e| (so |θ_d| ∈ [π/2, π]) with θ_e = θ_d ∓ π (exact by
    /// Sterbenz's lemma), θ_e − θ_d = ∓π exactly and α == π. (ii) Everywhere α and θ_d are in
    /// (−π, π]; at θ_e = θ_d ∓ π rounded, |θ_e − θ_d ± π| ≤ 2ε before the reduction, which adds
    /// at most ε, so π − |α| ≤ 3ε.
    #[test]
    fn set_e_is_reported_as_alpha_pi(
        (x, y, th) in proptest::sample::select(&E_POINTS[..]),
        (xs, ys) in steep_plane_point(),
        q_e in prop_oneof![error_pose(), edge_error_pose()],
        onto_e in any::<bool>(),
    ) {
        let z = circle::eval(&ErrorPose::new(x, y, th));
        prop_assert_eq!(z.alpha, PI, "α at ({}, {}, {}): {:?}", x, y, th, z);

        let theta_d = circle::eval(&ErrorPose::new(xs, ys, 0.0)).theta_d;
        prop_assert!(theta_d.abs() >= FRAC_PI_2);
        let th = if theta_d > 0.0 { theta_d - PI } else { theta_d + PI };
        prop_assert_eq!((th - theta_d).abs(), PI, "θ_e − θ_d not exact");
        let z = circle::eval(&ErrorPose::new(xs, ys, th));
        prop_assert_eq!(z.theta_d, theta_d);
        prop_assert_eq!(z.alpha, PI, "α at ({}, {}, {}): {:?}", xs, ys, th, z);

        let q_e = if onto_e {
            let theta_d = circle::eval(&q_e).theta_d;
            ErrorPose::new(q_e.x_e, q_e.y_e, if theta_d > 0.0 { theta_d - PI } else { theta_d + PI })
        } else {
            q_e
        };
        let z = circle::eval(&q_e);
        prop_assert!(z.alpha > -PI && z.alpha <= PI, "α = {} at {:?}", z.alpha, q_e);
        prop_assert!(z.theta_d > -PI && z.theta_d <= PI, "θ_d = {} at {:?}", z.theta_d, q_e);
        if onto_e {
            prop_assert!(PI - z.alpha.abs() <= 3.0 * EPS, "α = {} at {:?}", z.alpha, q_e);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// §5 Finiteness.

/// An error q_e for the finiteness property: any finite triple (weighted to the extremes and
/// signed zeros), the accuracy domain, or the edges and axes.
fn finite_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    prop_oneof![
        2 => (any_finite(), any_finite(), any_finite()).prop_map(|(x, y, th)| ErrorPose::new(x, y, th)),
        1 => error_pose(),
        1 => edge_error_pose(),
        1 => x_axis_error_pose(),
        1 => y_axis_error_pose(),
    ]
}

/// Errors and gains (x_e, y_e, θ_e, γ, k) checked in every case of
/// `every_output_is_finite_for_finite_input` besides the generated ones.
const FINITE_COMMAND_POINTS: [(f64, f64, f64, f64, f64); 3] = [
    // ω = ∞ − ∞: on 𝒟 b1 = −1, b2·a = −π, α = π, so γ·b1·(b2·a) and k·α are both +∞ at
    // γ = k = MAX. Shrunk failure (0, −1.7e-94, 0), γ = k = MAX; here the same at y_e = −1.
    (0.0, -1.0, 0.0, f64::MAX, f64::MAX),
    // ω = ∞·0: the cart heading radially (q_e = (cos 1, sin 1, 1), ρ = 1 exactly) has
    // b2·a = 0 exactly and b1 = 1.19, so γ·b1 = +∞ at γ = MAX. Found by a grid search.
    (
        0.540_302_305_868_139_8,
        0.841_470_984_807_896_5,
        1.0,
        f64::MAX,
        1.0,
    ),
    // The same as the first with γ = k = 1e308 off the axes (found by a grid search).
    (
        -0.557_788_944_723_618_1,
        0.7,
        1.278_090_452_261_306_8,
        1e308,
        1e308,
    ),
];

proptest! {
    /// Checks proofs/singular-sets.md §5: every output is finite for every finite input: the six
    /// fields of `circle::eval` at any finite q_e; the point command (v, ω) for every pair of
    /// gains `Gains::new` accepts (any positive finite γ, k, up to MAX; overflow saturates at
    /// ±MAX, the documented behaviour); and `PointLaw::command` for finite poses and references
    /// whose difference is finite (every coordinate and heading within ±MAX/4, so that
    /// q_e = T(θ_r)(q − q_r) cannot overflow: |x_e|, |y_e| ≤ √2·MAX/2, |θ − θ_r| ≤ MAX/2).
    #[test]
    fn every_output_is_finite_for_finite_input(
        q_e in finite_error_pose(),
        gains in wide_gains(),
        q in (any_finite(), any_finite(), any_finite()),
        q_r in (any_finite(), any_finite(), any_finite()),
    ) {
        let z = circle::eval(&q_e);
        prop_assert!(all_finite(&z), "{z:?} at {q_e:?}");
        let fixed = FINITE_COMMAND_POINTS
            .iter()
            .map(|&(x, y, th, g, k)| (ErrorPose::new(x, y, th), Gains::new(g, k).unwrap()));
        for (q_e, gains) in core::iter::once((q_e, gains)).chain(fixed) {
            let z = circle::eval(&q_e);
            let u = law::point_command(&gains, &z);
            prop_assert!(
                u.v.is_finite() && u.omega.is_finite(),
                "{u:?} at {q_e:?} with γ = {:e}, k = {:e}; map {z:?}",
                gains.gamma(),
                gains.k()
            );
        }
        let clamp = |v: f64| v.clamp(-f64::MAX / 4.0, f64::MAX / 4.0);
        let q = Pose::new(clamp(q.0), clamp(q.1), clamp(q.2));
        let q_r = Pose::new(clamp(q_r.0), clamp(q_r.1), clamp(q_r.2));
        let law = PointLaw::new(gains, q_r);
        let u = law.command(&q);
        prop_assert!(all_finite(&law.circle_map(&q)), "map at {q:?} towards {q_r:?}");
        prop_assert!(u.v.is_finite() && u.omega.is_finite(), "{u:?} at {q:?} towards {q_r:?}");
    }
}

/// Checks proofs/singular-sets.md §5: below subnormal distances b2 = 2(y_e cos θ_e −
/// x_e sin θ_e)/ρ² overflows and saturates: at x_e = 5e-324, y_e = 0, θ_e = 1, b2 = −MAX, while
/// b2·a = 2q·sin(φ − θ_e) = −2 sin θ_e (φ = 0, q = 1) stays finite, and so does the command. Likewise on 𝒟 at y_e = 5e-324: b2 = +MAX, b2·a = π·cos θ_e.
#[test]
fn b2_saturates_below_subnormal_distances() {
    let z = circle::eval(&ErrorPose::new(5e-324, 0.0, 1.0));
    assert_eq!(z.b2, -f64::MAX);
    assert_relative_eq!(z.b2_a, -2.0 * 1.0f64.sin(), max_relative = ROUNDING);
    assert_eq!(z.a, 5e-324);
    let u = law::point_command(&Gains::new(1.35, 4.60).unwrap(), &z);
    assert!(u.v.is_finite() && u.omega.is_finite(), "{u:?}");

    let z = circle::eval(&ErrorPose::new(0.0, 5e-324, 1.0));
    assert_eq!(z.b2, f64::MAX);
    assert_relative_eq!(z.b2_a, PI * 1.0f64.cos(), epsilon = ROUNDING);
    assert!(all_finite(&z));
}

// ---------------------------------------------------------------------------------------------
// f32.

/// Agreement of the f32 map with the f64 map at the same (f32-representable) inputs, each
/// output relative to its scale (1, ρ or 2/ρ): a few f32 roundings of O(1) terms,
/// 16·ε_f32 ≈ 1.9e-6, a factor 4 over the four-rounding count of [`ROUNDING`]. Measured at the
/// four generic points of `f32_conventions_match_f64`: worst 3.2e-7 (α at (0.001, −0.002, 3),
/// about one f32 ulp of 3).
const F32_TOL: f64 = 16.0 * f32::EPSILON as f64;

/// Checks proofs/singular-sets.md §5: in f32, through the same generic code, every output is
/// finite at the extremes and the conventions of §1–§4 hold: the x_e axis (a = x_e, θ_d = 0,
/// b1 = cos θ_e exactly), 𝒟 (θ_d = π, a = (π/2)|y_e|), the origin, ℰ reported as α = π, b2
/// saturating at −f32::MAX below subnormal distances; and at generic points the f32 map is within [`F32_TOL`] of
/// the f64 map.
#[test]
fn f32_conventions_match_f64() {
    use core::f32::consts::{FRAC_PI_2 as H32, PI as P32};
    // §1: the x_e axis.
    for &(x, y, th) in &[
        (3.5f32, 0.0f32, 0.7f32),
        (-1e-30, -0.0, -P32),
        (f32::MAX, 0.0, 2.0),
    ] {
        let z = circle::eval(&ErrorPose::new(x, y, th));
        assert_eq!(z.a, x);
        assert_eq!(z.theta_d, 0.0);
        assert_eq!(z.b1, th.cos());
        assert_eq!(z.alpha, wrap_angle(th));
        assert!(
            (z.b2_a + 2.0 * th.sin()).abs() <= 8.0 * f32::EPSILON,
            "{z:?}"
        );
    }
    // §2: 𝒟.
    for &(x, y, th) in &[
        (0.0f32, 2.0f32, 0.7f32),
        (-0.0, -3.0, -1.0),
        (0.0, f32::MAX, 0.0),
    ] {
        let z = circle::eval(&ErrorPose::new(x, y, th));
        let a = H32 * y.abs();
        assert_eq!(z.theta_d, P32);
        assert!(
            (z.a - a).abs() <= f32::EPSILON * a || (a.is_infinite() && z.a == f32::MAX),
            "{z:?}"
        );
        let b1 = -th.cos() + H32 * y.signum() * th.sin();
        assert!((z.b1 - b1).abs() <= 4.0 * f32::EPSILON, "{z:?}");
        assert_eq!(z.alpha, wrap_angle(th - P32));
    }
    // §3: the origin.
    let z = circle::eval(&ErrorPose::new(-0.0f32, 0.0, -P32));
    assert_eq!(
        z,
        CircleMap {
            theta_d: 0.0,
            a: 0.0,
            alpha: P32,
            b1: (-P32).cos(),
            b2: 0.0,
            b2_a: 0.0
        }
    );
    // §4: ℰ.
    assert_eq!(circle::eval(&ErrorPose::new(1.0f32, 0.0, -P32)).alpha, P32);
    assert_eq!(circle::eval(&ErrorPose::new(0.0f32, 1.0, 0.0)).alpha, P32);
    assert_eq!(circle::eval(&ErrorPose::new(1.0f32, 1.0, -H32)).alpha, P32);
    // §5: saturation and finiteness.
    let tiny = f32::from_bits(1); // 1.4e-45
    let z = circle::eval(&ErrorPose::new(tiny, 0.0f32, 1.0));
    assert_eq!(z.b2, -f32::MAX);
    assert!(
        (z.b2_a + 2.0 * 1.0f32.sin()).abs() <= 8.0 * f32::EPSILON,
        "{z:?}"
    );
    let gains = Gains::new(1.35f32, 4.60).unwrap();
    for &(x, y, th) in &[
        (f32::MAX, f32::MAX, f32::MAX),
        (-f32::MAX, f32::MAX, -f32::MAX),
        (tiny, -tiny, 1.0),
        (f32::MAX, tiny, 0.5),
        (f32::MIN_POSITIVE, 0.0, 3.0),
    ] {
        let z = circle::eval(&ErrorPose::new(x, y, th));
        assert!(
            [z.theta_d, z.a, z.alpha, z.b1, z.b2, z.b2_a]
                .iter()
                .all(|v| v.is_finite()),
            "{z:?}"
        );
        let u = law::point_command(&gains, &z);
        assert!(u.v.is_finite() && u.omega.is_finite(), "{u:?}");
    }
    // Generic points: the f32 map against the f64 map.
    let mut worst = 0.0f64;
    for &(x, y, th) in &[
        (1.0f32, 0.5f32, 0.3f32),
        (-2.0, 3.0, -2.5),
        (0.001, -0.002, 3.0),
        (-5.0, -0.25, 1.0),
    ] {
        let z32 = circle::eval(&ErrorPose::new(x, y, th));
        let z64 = circle::eval(&ErrorPose::new(f64::from(x), f64::from(y), f64::from(th)));
        let rho = f64::from(x).hypot(f64::from(y));
        for (got, want, scale) in [
            (z32.theta_d, z64.theta_d, 1.0),
            (z32.a, z64.a, rho),
            (z32.alpha, z64.alpha, 1.0),
            (z32.b1, z64.b1, 1.0),
            (z32.b2, z64.b2, 2.0 / rho),
            (z32.b2_a, z64.b2_a, 1.0),
        ] {
            let err = (f64::from(got) - want).abs() / scale;
            worst = worst.max(err);
            assert!(
                err <= F32_TOL,
                "f32 {got} vs f64 {want} at ({x}, {y}, {th}): {err:e}"
            );
        }
    }
    assert!(worst > 0.0, "f32 and f64 cannot agree exactly everywhere");
}
