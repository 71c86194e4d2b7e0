//! Named input domains for the property tests, shared by every test binary.
//!
//! Each domain says what it covers; the edge-case generators cover the
//! singular sets of proofs/singular-sets.md exactly and within a few ulps.
#![allow(dead_code)]

use core::f64::consts::{FRAC_PI_2, PI};
use core::ops::RangeInclusive;

use proptest::prelude::*;
use sordalen::{ErrorPose, Gains, Pose};

/// Distances ρ = √(x_e² + y_e²) [m] of the accuracy domain (issue: 1e-9 to 1e6).
pub const DISTANCE: RangeInclusive<f64> = 1e-9..=1e6;
/// Ratios |y_e|/|x_e| of the accuracy domain, besides exactly 0 and ∞.
pub const RATIO: RangeInclusive<f64> = 1e-300..=1e300;
/// Gains γ and k [1/s] of the convergence properties.
pub const GAIN: RangeInclusive<f64> = 0.1..=10.0;
/// Half the side of the box of initial positions [m] (a 20 m box).
pub const BOX_HALF_SIDE: f64 = 10.0;

/// A value log-uniform in `range` (both ends > 0).
pub fn log_uniform(range: RangeInclusive<f64>) -> impl Strategy<Value = f64> {
    let (lo, hi) = (range.start().ln(), range.end().ln());
    (lo..=hi).prop_map(f64::exp)
}

/// +1 or −1.
pub fn sign() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.0), Just(-1.0)]
}

/// `x` moved by `n` ulps (towards +∞ for n > 0).
pub fn ulps_from(x: f64, n: i64) -> f64 {
    let mut v = x;
    for _ in 0..n.unsigned_abs() {
        v = if n > 0 { v.next_up() } else { v.next_down() };
    }
    v
}

/// A heading θ_e [rad]: uniform in (−π, π], or within 4 ulps of ±π, ±π/2 or 0.
pub fn heading() -> impl Strategy<Value = f64> {
    let special = prop_oneof![Just(PI), Just(-PI), Just(FRAC_PI_2), Just(-FRAC_PI_2), Just(0.0)];
    prop_oneof![
        3 => -PI..=PI,
        1 => (special, -4i64..=4).prop_map(|(c, n)| ulps_from(c, n)),
    ]
}

/// A point (x_e, y_e) of the accuracy domain: ρ log-uniform in [`DISTANCE`],
/// |y_e|/|x_e| log-uniform in [`RATIO`] or exactly 0 or ∞, all four quadrants.
pub fn plane_point() -> impl Strategy<Value = (f64, f64)> {
    let ratio = prop_oneof![
        8 => log_uniform(RATIO),
        1 => Just(0.0),
        1 => Just(f64::INFINITY),
    ];
    (log_uniform(DISTANCE), ratio, sign(), sign()).prop_map(|(rho, r, sx, sy)| {
        if r.is_infinite() {
            (0.0, sy * rho)
        } else if r >= 1.0 {
            let y = rho / (1.0 + (1.0 / r).powi(2)).sqrt();
            (sx * (y / r), sy * y)
        } else {
            let x = rho / (1.0 + r * r).sqrt();
            (sx * x, sy * (x * r))
        }
    })
}

/// An error q_e over the whole accuracy domain.
pub fn error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    (plane_point(), heading()).prop_map(|((x, y), th)| ErrorPose::new(x, y, th))
}

/// An error q_e on or next to a singular set: the origin, the x_e axis and the
/// y_e axis exactly and within a few ulps of zero (subnormal offsets), both
/// signs of zero, and tiny and huge distances.
pub fn edge_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    let zeroish = prop_oneof![
        Just(0.0),
        Just(-0.0),
        (1i64..=4, sign()).prop_map(|(n, s)| s * ulps_from(0.0, n)),
    ];
    let size = prop_oneof![log_uniform(DISTANCE), log_uniform(1e-300..=1e-9), log_uniform(1e6..=1e300)];
    let axis_point = (zeroish.clone(), size.clone(), sign(), any::<bool>()).prop_map(|(z, d, s, on_y)| {
        if on_y { (z, s * d) } else { (s * d, z) }
    });
    let point = prop_oneof![
        4 => axis_point,
        1 => (zeroish.clone(), zeroish).prop_map(|(x, y)| (x, y)),
    ];
    (point, heading()).prop_map(|((x, y), th)| ErrorPose::new(x, y, th))
}

/// Any finite f64, weighted towards the extremes.
pub fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter_map("finite", |v| v.is_finite().then_some(v)),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(-f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        -10.0..10.0,
    ]
}

/// Gains (γ, k) with both in [`GAIN`].
pub fn gains() -> impl Strategy<Value = Gains<f64>> {
    (GAIN, GAIN).prop_map(|(g, k)| Gains::new(g, k).expect("GAIN is a valid domain"))
}

/// A pose with position in the 20 m box and any heading in (−π, π].
pub fn pose_in_box() -> impl Strategy<Value = Pose<f64>> {
    let side = -BOX_HALF_SIDE..=BOX_HALF_SIDE;
    (side.clone(), side, -PI..=PI).prop_map(|(x, y, th)| Pose::new(x, y, th))
}

/// A rigid motion of the plane (translation [m], rotation [rad]).
pub fn rigid_motion() -> impl Strategy<Value = (f64, f64, f64)> {
    (-100.0..=100.0, -100.0..=100.0, -PI..=PI)
}

/// Applies the rigid motion (dx, dy, dθ) — rotation about the origin, then
/// translation — to a pose.
pub fn move_pose(q: &Pose<f64>, (dx, dy, dth): (f64, f64, f64)) -> Pose<f64> {
    let (s, c) = dth.sin_cos();
    Pose::new(c * q.x - s * q.y + dx, s * q.x + c * q.y + dy, q.theta + dth)
}

/// An error q_e on or within a few ulps of the x_e or y_e axis (both signs of zero, subnormal
/// offsets), at a distance in [`DISTANCE`]: the edge cases of the accuracy domain.
pub fn axis_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    let zeroish = prop_oneof![
        Just(0.0),
        Just(-0.0),
        (1i64..=4, sign()).prop_map(|(n, s)| s * ulps_from(0.0, n)),
        (log_uniform(1e-300..=1e-290), sign()).prop_map(|(r, s)| s * r),
    ];
    (zeroish, log_uniform(DISTANCE), sign(), any::<bool>(), heading()).prop_map(
        |(z, d, s, on_y, th)| {
            let (x, y) = if on_y { (z * d.max(1.0), s * d) } else { (s * d, z * d.max(1.0)) };
            ErrorPose::new(x, y, th)
        },
    )
}

/// A magnitude over the whole positive finite range of f64: log-uniform in
/// [1e-300, 1e300], or exactly the smallest subnormal, the smallest normal or `MAX`.
pub fn any_magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => log_uniform(1e-300..=1e300),
        1 => Just(5e-324),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(f64::MAX),
    ]
}

/// ±0, either sign.
pub fn signed_zero() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), Just(-0.0)]
}

/// An error exactly on the x_e axis off the origin: x_e = ±[`any_magnitude`],
/// y_e = ±0 (proofs/singular-sets.md §1).
pub fn x_axis_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    (any_magnitude(), sign(), signed_zero(), heading())
        .prop_map(|(d, s, z, th)| ErrorPose::new(s * d, z, th))
}

/// An error exactly on the set 𝒟: x_e = ±0, y_e = ±[`any_magnitude`]
/// (proofs/singular-sets.md §2).
pub fn y_axis_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    (signed_zero(), any_magnitude(), sign(), heading())
        .prop_map(|(z, d, s, th)| ErrorPose::new(z, s * d, th))
}

/// A nonzero offset tiny against a coordinate of magnitude `d` ≥ 1e-300:
/// 1 to 4 ulps of zero (subnormal), or 1e-300·`d` (at least one ulp); either
/// sign. The ratio |offset|/`d` is at most 4·5e-324/1e-300 < 2e-23.
pub fn tiny_offset(d: f64) -> impl Strategy<Value = f64> {
    let magnitude = prop_oneof![
        (1i64..=4).prop_map(|n| ulps_from(0.0, n)),
        Just((1e-300 * d).max(5e-324)),
    ];
    (magnitude, sign()).prop_map(|(m, s)| s * m)
}

/// A pair (on, next) of errors with the same θ_e: `on` exactly on the x_e axis
/// (x_e = ±d, d log-uniform in [1e-300, 1e300], y_e = ±0), `next` at the same
/// x_e with y_e a [`tiny_offset`] of d.
pub fn next_to_x_axis() -> impl Strategy<Value = (ErrorPose<f64>, ErrorPose<f64>)> {
    (log_uniform(1e-300..=1e300), sign(), signed_zero(), heading()).prop_flat_map(
        |(d, s, z, th)| {
            tiny_offset(d).prop_map(move |y| {
                (ErrorPose::new(s * d, z, th), ErrorPose::new(s * d, y, th))
            })
        },
    )
}

/// A pair (on, next) of errors with the same θ_e: `on` exactly on 𝒟 (x_e = ±0,
/// y_e = ±d, d log-uniform in [1e-300, 1e300]), `next` at the same y_e with
/// x_e a [`tiny_offset`] of d, of either sign.
pub fn next_to_y_axis() -> impl Strategy<Value = (ErrorPose<f64>, ErrorPose<f64>)> {
    (log_uniform(1e-300..=1e300), sign(), signed_zero(), heading()).prop_flat_map(
        |(d, s, z, th)| {
            tiny_offset(d).prop_map(move |x| {
                (ErrorPose::new(z, s * d, th), ErrorPose::new(x, s * d, th))
            })
        },
    )
}

/// A point (x_e, y_e) with |y_e| ≥ |x_e|, so that |θ_d| ∈ [π/2, π]: ρ
/// log-uniform in [`DISTANCE`], |y_e|/|x_e| log-uniform in [1, 1e300] or ∞
/// (the set 𝒟), all four quadrants.
pub fn steep_plane_point() -> impl Strategy<Value = (f64, f64)> {
    let ratio = prop_oneof![
        6 => log_uniform(1.0..=1e300),
        1 => Just(1.0),
        1 => Just(f64::INFINITY),
    ];
    (log_uniform(DISTANCE), ratio, sign(), sign()).prop_map(|(rho, r, sx, sy)| {
        if r.is_infinite() {
            (0.0, sy * rho)
        } else {
            let y = rho / (1.0 + (1.0 / r).powi(2)).sqrt();
            (sx * (y / r), sy * y)
        }
    })
}

/// An error q_e with ρ log-uniform in [`DISTANCE`] and |y_e|/|x_e| in
/// `ratio` (log-uniform, both ends > 0), all four quadrants, θ_e from [`heading`].
pub fn error_pose_with_ratio(ratio: RangeInclusive<f64>) -> impl Strategy<Value = ErrorPose<f64>> {
    (log_uniform(DISTANCE), log_uniform(ratio), sign(), sign(), heading()).prop_map(
        |(rho, r, sx, sy, th)| {
            let x = rho / (1.0 + r * r).sqrt();
            ErrorPose::new(sx * x, sy * (x * r), th)
        },
    )
}

/// An error q_e of the accuracy domain at least a factor 1e6 closer to the x_e
/// axis than to 𝒟 (|y_e| ≤ 1e6·|x_e|, including y_e = 0): away from 𝒟 and
/// the origin.
pub fn off_y_axis_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    prop_oneof![
        8 => error_pose_with_ratio(1e-300..=1e6),
        1 => (log_uniform(DISTANCE), sign(), heading())
            .prop_map(|(d, s, th)| ErrorPose::new(s * d, 0.0, th)),
    ]
}

/// Gains (γ, k) over the whole positive finite range of f64, each
/// log-uniform in [1e-300, 1e300], log-uniform in [1e300, 1e308] (where the
/// products of eq. (15) can overflow), or exactly 5e-324 or `MAX`; all valid
/// for `Gains::new`.
pub fn wide_gains() -> impl Strategy<Value = Gains<f64>> {
    let gain = || {
        prop_oneof![
            3 => log_uniform(1e-300..=1e300),
            2 => log_uniform(1e300..=1e308),
            1 => Just(5e-324),
            1 => Just(f64::MAX),
        ]
    };
    (gain(), gain()).prop_map(|(g, k)| Gains::new(g, k).expect("positive finite gains are valid"))
}

// ---------------------------------------------------------------------------
// Domains of tests/kinematics.rs, tests/circle_algebra.rs and
// tests/circle_definition.rs.

/// Speeds v [m/s] of the kinematics tests.
pub const SPEED: RangeInclusive<f64> = -2.0..=2.0;
/// Turn rates ω [rad/s] of the kinematics tests.
pub const TURN_RATE: RangeInclusive<f64> = -5.0..=5.0;
/// Durations h [s] of one call of `Pose::advance`.
pub const DURATION: RangeInclusive<f64> = 0.0..=1.0;
/// Distances ρ [m] of the derivative and invariance tests: six decades, while
/// the rounding of a 100 m rigid motion (~1e-13 m) stays far below ρ.
pub const MODERATE_DISTANCE: RangeInclusive<f64> = 1e-3..=1e3;
/// Ratios |y_e|/|x_e| where the literal β forms of eqs. (6)–(7) keep precision.
pub const MODERATE_RATIO: RangeInclusive<f64> = 1e-3..=1e3;

/// Any finite angle [rad]: [`any_finite`], magnitudes log-uniform up to
/// 1e300, ±π/2, ±π, ±2π, ±3π within 4 ulps, and kπ (|k| ≤ 1e6) within 4 ulps.
pub fn any_angle() -> impl Strategy<Value = f64> {
    let near = prop_oneof![
        Just(PI),
        Just(-PI),
        Just(FRAC_PI_2),
        Just(-FRAC_PI_2),
        Just(2.0 * PI),
        Just(-2.0 * PI),
        Just(3.0 * PI),
        Just(-3.0 * PI),
    ];
    prop_oneof![
        2 => any_finite(),
        1 => (log_uniform(1.0..=1e300), sign()).prop_map(|(m, s)| s * m),
        1 => (near, -4i64..=4).prop_map(|(c, n)| ulps_from(c, n)),
        1 => (-1_000_000i32..=1_000_000, -4i64..=4).prop_map(|(k, n)| ulps_from(f64::from(k) * PI, n)),
    ]
}

/// An angle already in (−π, π] [rad]: uniform, π and the successor of −π
/// within 4 ulps inwards, ±0, subnormals and the smallest normal.
pub fn interval_angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => (-PI..PI).prop_map(|t| -t),
        1 => (0i64..=4).prop_map(|n| ulps_from(PI, -n)),
        1 => (1i64..=4).prop_map(|n| ulps_from(-PI, n)),
        1 => prop_oneof![Just(0.0), Just(-0.0), Just(5e-324), Just(-5e-324), Just(f64::MIN_POSITIVE)],
    ]
}

/// An input u = (v, ω) with v in [`SPEED`], ω in [`TURN_RATE`], and, on the
/// edge, ω = 0 or v = 0 exactly.
pub fn command() -> impl Strategy<Value = sordalen::Command<f64>> {
    use sordalen::Command;
    prop_oneof![
        4 => (SPEED, TURN_RATE).prop_map(|(v, omega)| Command { v, omega }),
        1 => SPEED.prop_map(|v| Command { v, omega: 0.0 }),
        1 => TURN_RATE.prop_map(|omega| Command { v: 0.0, omega }),
    ]
}

/// The point s·(ρ/√(1 + r²), ρ r/√(1 + r²)) with |y|/|x| = r, as in [`plane_point`].
fn point_at_ratio(rho: f64, r: f64, sx: f64, sy: f64) -> (f64, f64) {
    if r >= 1.0 {
        let y = rho / (1.0 + (1.0 / r).powi(2)).sqrt();
        (sx * (y / r), sy * y)
    } else {
        let x = rho / (1.0 + r * r).sqrt();
        (sx * x, sy * (x * r))
    }
}

/// An error q_e off the set 𝒟, x_e ≠ 0: ρ in [`DISTANCE`] with |y_e|/|x_e|
/// log-uniform in [`RATIO`] or exactly 0, or x_e a few subnormal ulps from
/// zero beside y_e of any size from 1e-300 to 1e300.
pub fn off_d_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    let ratio = prop_oneof![8 => log_uniform(RATIO), 1 => Just(0.0)];
    let regular = (log_uniform(DISTANCE), ratio, sign(), sign())
        .prop_map(|(rho, r, sx, sy)| point_at_ratio(rho, r, sx, sy));
    let size = prop_oneof![log_uniform(DISTANCE), log_uniform(1e-300..=1e-9), log_uniform(1e6..=1e300)];
    let near_d = (1i64..=4, sign(), size, sign()).prop_map(|(n, sx, d, sy)| (sx * ulps_from(0.0, n), sy * d));
    let point = prop_oneof![4 => regular, 1 => near_d];
    (point, heading()).prop_map(|((x, y), th)| ErrorPose::new(x, y, th))
}

/// An error q_e where the literal β forms keep precision: ρ log-uniform in
/// [`MODERATE_DISTANCE`], |y_e|/|x_e| log-uniform in [`MODERATE_RATIO`], all
/// four quadrants, any [`heading`].
pub fn moderate_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    (log_uniform(MODERATE_DISTANCE), log_uniform(MODERATE_RATIO), sign(), sign(), heading())
        .prop_map(|(rho, r, sx, sy, th)| {
            let (x, y) = point_at_ratio(rho, r, sx, sy);
            ErrorPose::new(x, y, th)
        })
}

/// An error q_e a margin away from the discontinuities of F (the set 𝒟, the
/// origin and ℰ): ρ log-uniform in [`MODERATE_DISTANCE`], |x_e| ≥ 2·x_margin·ρ,
/// and |α| ≤ π − 2·alpha_margin with α = θ_e − 2 arctan(y_e/x_e), built by
/// choosing α and setting θ_e = wrap(α + θ_d). The factors 2 leave room for
/// the rounding of later computations of q_e.
pub fn smooth_error_pose(x_margin: f64, alpha_margin: f64) -> impl Strategy<Value = ErrorPose<f64>> {
    let cos_part = prop_oneof![log_uniform(2.0 * x_margin..=1.0), 2.0 * x_margin..=1.0];
    let alpha_max = PI - 2.0 * alpha_margin;
    (log_uniform(MODERATE_DISTANCE), cos_part, sign(), sign(), -alpha_max..=alpha_max).prop_map(
        |(rho, c, sx, sy, alpha)| {
            let (x, y) = (sx * rho * c, sy * rho * (1.0 - c * c).max(0.0).sqrt());
            let theta_d = 2.0 * (y / x).atan();
            ErrorPose::new(x, y, sordalen::wrap_angle(alpha + theta_d))
        },
    )
}
