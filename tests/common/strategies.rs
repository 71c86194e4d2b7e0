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
    let special = prop_oneof![
        Just(PI),
        Just(-PI),
        Just(FRAC_PI_2),
        Just(-FRAC_PI_2),
        Just(0.0)
    ];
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
    let size = prop_oneof![
        log_uniform(DISTANCE),
        log_uniform(1e-300..=1e-9),
        log_uniform(1e6..=1e300)
    ];
    let axis_point = (zeroish.clone(), size.clone(), sign(), any::<bool>())
        .prop_map(|(z, d, s, on_y)| if on_y { (z, s * d) } else { (s * d, z) });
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
    Pose::new(
        c * q.x - s * q.y + dx,
        s * q.x + c * q.y + dy,
        q.theta + dth,
    )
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
    (
        zeroish,
        log_uniform(DISTANCE),
        sign(),
        any::<bool>(),
        heading(),
    )
        .prop_map(|(z, d, s, on_y, th)| {
            let (x, y) = if on_y {
                (z * d.max(1.0), s * d)
            } else {
                (s * d, z * d.max(1.0))
            };
            ErrorPose::new(x, y, th)
        })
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
    (
        log_uniform(1e-300..=1e300),
        sign(),
        signed_zero(),
        heading(),
    )
        .prop_flat_map(|(d, s, z, th)| {
            tiny_offset(d)
                .prop_map(move |y| (ErrorPose::new(s * d, z, th), ErrorPose::new(s * d, y, th)))
        })
}

/// A pair (on, next) of errors with the same θ_e: `on` exactly on 𝒟 (x_e = ±0,
/// y_e = ±d, d log-uniform in [1e-300, 1e300]), `next` at the same y_e with
/// x_e a [`tiny_offset`] of d, of either sign.
pub fn next_to_y_axis() -> impl Strategy<Value = (ErrorPose<f64>, ErrorPose<f64>)> {
    (
        log_uniform(1e-300..=1e300),
        sign(),
        signed_zero(),
        heading(),
    )
        .prop_flat_map(|(d, s, z, th)| {
            tiny_offset(d)
                .prop_map(move |x| (ErrorPose::new(z, s * d, th), ErrorPose::new(x, s * d, th)))
        })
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
    (
        log_uniform(DISTANCE),
        log_uniform(ratio),
        sign(),
        sign(),
        heading(),
    )
        .prop_map(|(rho, r, sx, sy, th)| {
            let x = rho / (1.0 + r * r).sqrt();
            ErrorPose::new(sx * x, sy * (x * r), th)
        })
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
    let size = prop_oneof![
        log_uniform(DISTANCE),
        log_uniform(1e-300..=1e-9),
        log_uniform(1e6..=1e300)
    ];
    let near_d = (1i64..=4, sign(), size, sign())
        .prop_map(|(n, sx, d, sy)| (sx * ulps_from(0.0, n), sy * d));
    let point = prop_oneof![4 => regular, 1 => near_d];
    (point, heading()).prop_map(|((x, y), th)| ErrorPose::new(x, y, th))
}

/// An error q_e where the literal β forms keep precision: ρ log-uniform in
/// [`MODERATE_DISTANCE`], |y_e|/|x_e| log-uniform in [`MODERATE_RATIO`], all
/// four quadrants, any [`heading`].
pub fn moderate_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    (
        log_uniform(MODERATE_DISTANCE),
        log_uniform(MODERATE_RATIO),
        sign(),
        sign(),
        heading(),
    )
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
pub fn smooth_error_pose(
    x_margin: f64,
    alpha_margin: f64,
) -> impl Strategy<Value = ErrorPose<f64>> {
    let cos_part = prop_oneof![log_uniform(2.0 * x_margin..=1.0), 2.0 * x_margin..=1.0];
    let alpha_max = PI - 2.0 * alpha_margin;
    (
        log_uniform(MODERATE_DISTANCE),
        cos_part,
        sign(),
        sign(),
        -alpha_max..=alpha_max,
    )
        .prop_map(|(rho, c, sx, sy, alpha)| {
            let (x, y) = (sx * rho * c, sy * rho * (1.0 - c * c).max(0.0).sqrt());
            let theta_d = 2.0 * (y / x).atan();
            ErrorPose::new(x, y, sordalen::wrap_angle(alpha + theta_d))
        })
}

/// An error q_e with ρ log-uniform in [`DISTANCE`] and |y_e|/|x_e|
/// log-uniform in `ratio` (both ends > 0, up to 1e300: the point is built
/// without squaring the ratio), all four quadrants, θ_e from [`heading`].
pub fn error_pose_at_ratio(ratio: RangeInclusive<f64>) -> impl Strategy<Value = ErrorPose<f64>> {
    (
        log_uniform(DISTANCE),
        log_uniform(ratio),
        sign(),
        sign(),
        heading(),
    )
        .prop_map(|(rho, r, sx, sy, th)| {
            let (x, y) = point_at_ratio(rho, r, sx, sy);
            ErrorPose::new(x, y, th)
        })
}

/// As [`edge_error_pose`] but at normal (not subnormal) distances ρ ≥ 1e-300: the
/// x_e and y_e axes exactly and within a few ulps of zero, both signs of zero,
/// tiny and huge distances, and the origin exactly (±0, ±0); not the points with
/// both coordinates subnormal and nonzero.
pub fn normal_edge_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    let zeroish = prop_oneof![
        Just(0.0),
        Just(-0.0),
        (1i64..=4, sign()).prop_map(|(n, s)| s * ulps_from(0.0, n)),
    ];
    let size = prop_oneof![
        log_uniform(DISTANCE),
        log_uniform(1e-300..=1e-9),
        log_uniform(1e6..=1e300)
    ];
    let axis_point = (zeroish, size, sign(), any::<bool>())
        .prop_map(|(z, d, s, on_y)| if on_y { (z, s * d) } else { (s * d, z) });
    let point = prop_oneof![
        4 => axis_point,
        1 => (signed_zero(), signed_zero()),
    ];
    (point, heading()).prop_map(|((x, y), th)| ErrorPose::new(x, y, th))
}

// ---------------------------------------------------------------------------
// Paths of tests/path.rs and tests/sequencer.rs (proofs/sequencer.md).

/// Legs per generated path, n − 1: paths of n = 2 to 6 poses.
pub const PATH_LEGS: RangeInclusive<usize> = 1..=5;
/// Arc length L of a generated leg [m].
pub const LEG_LENGTH: RangeInclusive<f64> = 0.5..=3.0;
/// The largest |turn| ψ of a generated leg [rad], 0.8π. The leg is an arc of turn ψ < π, so p_{i−1}
/// lies on p_i's circle with the circle's tangent as heading, and
/// |x_{i−1}^i| = L·sin|ψ|/|ψ| ≥ L·sin(0.8π)/(0.8π) > 0.23·L ≥ 0.117 m.
pub const LEG_TURN_MAX: f64 = 0.8 * PI;
/// |v_i| [m/s] of a waypoint that is not a stop.
pub const PATH_SPEED: RangeInclusive<f64> = 0.1..=1.0;
/// Accuracies ε_i [m]: at most 0.01 m, below 1/11 of the smallest |x_{i−1}^i| (0.117 m), so
/// `PathError::CrossesYAxis` cannot occur.
pub const PATH_EPS: RangeInclusive<f64> = 1e-3..=1e-2;
/// Stand-still times T_i [s].
pub const PATH_DWELL: RangeInclusive<f64> = 0.1..=2.0;
/// Gains γ and k [1/s] of generated paths.
pub const PATH_GAIN: RangeInclusive<f64> = 0.5..=4.0;
/// The largest |v_{n−1}|/(γ·|d_{n−1}|) = 1 − δ of a generated terminal leg: with 0.8, δ ≥ 0.2 and
/// γ exceeds the bound −v_{n−1}/d_{n−1} of `PathError::TerminalGain` by a factor ≥ 1.25.
pub const TERMINAL_SPEED_RATIO: f64 = 0.8;
/// Half the side of the box of start positions p_1 [m].
pub const PATH_START_HALF_SIDE: f64 = 5.0;

/// Legs per path of the wide domain ([`wide_valid_path`]): paths of n = 2 to 13 poses.
pub const WIDE_PATH_LEGS: RangeInclusive<usize> = 1..=12;
/// Accuracies ε_i [m] of the wide domain, log-uniform: 0.1 mm (where one 1 kHz step at 1 m/s
/// crosses the whole neighbourhood) to 5 cm, still below the smallest |x_{i−1}^i| (0.117 m), so
/// `PathError::CrossesYAxis` cannot occur.
pub const WIDE_PATH_EPS: RangeInclusive<f64> = 1e-4..=5e-2;
/// Gains γ and k [1/s] of the wide domain, log-uniform.
pub const WIDE_PATH_GAIN: RangeInclusive<f64> = 0.1..=10.0;

/// The poses p_1..p_n of a path of lines and arcs: p_1 = `start`, and p_j is reached from p_{j−1}
/// by driving in the direction σ (+1 forward, −1 backward) along the arc of length L on which the
/// heading turns by ψ (a line for ψ = 0), one `(σ, L, ψ)` per leg.
///
/// Why the arc is the circle of p_j's family (eq. (5)) with p_{j−1}'s heading its tangent: the arc
/// is a circle through p_j tangent to θ_j, and for a turn |ψ| < π the chord from p_{j−1} to p_j
/// bisects the headings, so in p_j's frame p_{j−1} has the polar angle φ = −ψ/2 (forward) and
/// heading −ψ = 2φ = θ_d (proofs/circle-map.md §1); backward, p_{j−1} is ahead, φ = −ψ/2 again and
/// the heading is the tangent too. Its arc length a about p_j is d_{j−1} = −σL.
pub fn path_poses(start: Pose<f64>, legs: &[(f64, f64, f64)]) -> Vec<Pose<f64>> {
    let mut poses = vec![start];
    for &(sigma, length, turn) in legs {
        let last = *poses.last().expect("starts with p_1");
        let u = sordalen::Command {
            v: sigma,
            omega: turn / length,
        };
        poses.push(last.advance(u, length));
    }
    poses
}

/// A generated path: p_1..p_{n−1} with v_i, ε_i, T_i; p_n; the gains γ, k.
pub type PathData = (Vec<sordalen::Waypoint<f64>>, Pose<f64>, Gains<f64>);

/// The random choices of a path: p_1, (σ, L, ψ) of each leg ([`path_poses`]), the choices of
/// each waypoint, γ and k.
type PathChoice = (
    Pose<f64>,
    Vec<(f64, f64, f64)>,
    Vec<WaypointChoice>,
    f64,
    f64,
);

/// One waypoint's random choices: |v_i| in [`PATH_SPEED`], whether it is a stop anyway, whether a
/// stop gets a stand-still it does not need, the stand-still time, ε_i.
type WaypointChoice = (f64, bool, bool, f64, f64);

/// The path of `legs` (see [`path_poses`]) with the speeds, stops and stand-stills of `choices`,
/// made valid for `Path::new` by construction:
/// - v_i has the sign σ of the legs on both sides of p_i, or is 0: a stop where they differ (a
///   reversal), and where the choice says so;
/// - a stand-still only at a stop, and always at a stop p_i whose next leg ends at a stop too and is
///   not the last (otherwise `PathError::RestToRest`);
/// - |v_{n−1}| ≤ [`TERMINAL_SPEED_RATIO`]·γ·L_n on the terminal leg (`PathError::TerminalGain`).
fn build_path(
    start: Pose<f64>,
    legs: &[(f64, f64, f64)],
    choices: &[WaypointChoice],
    gamma: f64,
    k: f64,
) -> PathData {
    use sordalen::Waypoint;
    let poses = path_poses(start, legs);
    let n = poses.len();
    // Waypoint i (1-based, i < n) has leg i arriving (i ≥ 2) and leg i + 1 leaving; leg j is
    // legs[j − 2].
    let speed = |i: usize| -> f64 {
        let (magnitude, stop, ..) = choices[i - 1];
        let sigma_out = legs[i - 1].0;
        let reversal = i >= 2 && legs[i - 2].0 != sigma_out;
        if reversal || stop {
            return 0.0;
        }
        let magnitude = if i == n - 1 {
            magnitude.min(TERMINAL_SPEED_RATIO * gamma * legs[i - 1].1)
        } else {
            magnitude
        };
        sigma_out * magnitude
    };
    let speeds: Vec<f64> = (1..n).map(speed).collect();
    let waypoints = (1..n)
        .map(|i| {
            let (_, _, extra_dwell, dwell, eps) = choices[i - 1];
            let v = speeds[i - 1];
            let next_is_rest = i + 1 < n && speeds[i] == 0.0;
            let dwell = if v == 0.0 && (next_is_rest || extra_dwell) {
                dwell
            } else {
                0.0
            };
            Waypoint::new(poses[i - 1], v, eps).with_dwell(dwell)
        })
        .collect();
    let gains = Gains::new(gamma, k).expect("PATH_GAIN is a valid domain");
    (waypoints, poses[n - 1], gains)
}

/// A valid path of lines and arcs with its gains: (p_1..p_{n−1} with v_i, ε_i, T_i; p_n; γ, k).
///
/// n − 1 legs in [`PATH_LEGS`], p_1 in the box of [`PATH_START_HALF_SIDE`] with any heading, each
/// leg forward or backward (independently, so reversals are common) along an arc of length in
/// [`LEG_LENGTH`] and turn |ψ| ≤ [`LEG_TURN_MAX`] (a straight line with weight 1/5); speeds in
/// [`PATH_SPEED`] with a stop (v_i = 0) at every reversal and with weight 1/4 elsewhere, a
/// stand-still in [`PATH_DWELL`] at half the stops and wherever a rest-to-rest leg needs one;
/// ε_i log-uniform in [`PATH_EPS`]; γ, k in [`PATH_GAIN`]. Every heading mismatch is zero (up to
/// rounding): the cart that starts at p_1 on p_1's heading follows the nominal arcs.
pub fn valid_path() -> impl Strategy<Value = PathData> {
    paths(false, false)
}

/// A valid path as [`valid_path`] makes, on the wide domain: [`WIDE_PATH_LEGS`] legs, ε_i
/// log-uniform in [`WIDE_PATH_EPS`], γ and k log-uniform in [`WIDE_PATH_GAIN`].
pub fn wide_valid_path() -> impl Strategy<Value = PathData> {
    paths_in(
        WIDE_PATH_LEGS,
        WIDE_PATH_EPS,
        log_uniform(WIDE_PATH_GAIN).boxed(),
        false,
        false,
    )
}

/// A valid path as [`valid_path`] makes, with every leg forward and no stop: the cart never has to
/// come to rest before p_n, so every switch is made at speed, across the boundary of an
/// ε-neighbourhood or an axis.
pub fn valid_moving_path() -> impl Strategy<Value = PathData> {
    paths(false, true)
}

/// A valid path as [`valid_path`] makes, with every leg straight: all poses on one line with one
/// heading, driven forwards and backwards with stops and stand-stills. A cart that leaves p_i
/// early (at |a| ≤ ε_i before it) is still on the next leg's line, so a run from p_1 stays on the
/// nominal path.
pub fn valid_line_path() -> impl Strategy<Value = PathData> {
    paths(true, false)
}

/// The strategy of [`valid_path`], of [`valid_line_path`] when `straight`, of
/// [`valid_moving_path`] when `moving`.
fn paths(straight: bool, moving: bool) -> impl Strategy<Value = PathData> {
    paths_in(PATH_LEGS, PATH_EPS, PATH_GAIN.boxed(), straight, moving)
}

/// [`paths`] with `legs` legs, ε_i log-uniform in `eps`, and each gain drawn from `gain`.
fn paths_in(
    legs: RangeInclusive<usize>,
    eps: RangeInclusive<f64>,
    gain: BoxedStrategy<f64>,
    straight: bool,
    moving: bool,
) -> impl Strategy<Value = PathData> {
    let side = -PATH_START_HALF_SIDE..=PATH_START_HALF_SIDE;
    let start = (side.clone(), side, -PI..=PI).prop_map(|(x, y, th)| Pose::new(x, y, th));
    let leg = move || {
        let turn = if straight {
            Just(0.0).boxed()
        } else {
            prop_oneof![1 => Just(0.0), 4 => -LEG_TURN_MAX..=LEG_TURN_MAX].boxed()
        };
        let direction = if moving {
            Just(1.0).boxed()
        } else {
            sign().boxed()
        };
        (direction, LEG_LENGTH, turn)
    };
    let choice = move || {
        let stop = if moving {
            Just(false).boxed()
        } else {
            prop_oneof![3 => Just(false), 1 => Just(true)].boxed()
        };
        (
            PATH_SPEED,
            stop,
            any::<bool>(),
            PATH_DWELL,
            log_uniform(eps.clone()),
        )
    };
    legs.prop_flat_map(move |count| {
        (
            start.clone(),
            proptest::collection::vec(leg(), count),
            proptest::collection::vec(choice(), count),
            gain.clone(),
            gain.clone(),
        )
    })
    .prop_map(|(start, legs, choices, gamma, k): PathChoice| {
        build_path(start, &legs, &choices, gamma, k)
    })
}

/// A TOML value to put in place of a scenario field (cli/tests/cli.rs): each kind of bad input the
/// schema must reject — `nan`, `inf`, zero, negatives, huge and tiny magnitudes, coordinates past
/// `scenario::MAX_COORDINATE`, wrong types (string, boolean, datetime, table, arrays of the wrong
/// length or with a NaN) — and valid poses and numbers, among them any finite f64 ([`any_finite`]).
pub fn toml_value() -> impl Strategy<Value = String> {
    let tokens = [
        "nan",
        "-nan",
        "inf",
        "+inf",
        "-inf",
        "0",
        "-0.0",
        "-1",
        "2",
        "0.5",
        "-0.5",
        "1e308",
        "-1e308",
        "1e-300",
        "1e13",
        "\"x\"",
        "\"sampled\"",
        "\"continuous\"",
        "true",
        "1979-05-27",
        "{}",
        "{ seed = 1, position = 0.001, heading = 0.001 }",
        "[]",
        "[1.0, 2.0]",
        "[nan, 0.0, 0.0]",
        "[1e13, 0.0, 0.0]",
        "[0.0, 0.0, 0.0]",
        "[1.0, 2.0, 3.0]",
        "[1.0, 2.0, 3.0, 4.0]",
    ];
    prop_oneof![
        3 => proptest::sample::select(tokens.to_vec()).prop_map(str::to_owned),
        1 => any_finite().prop_map(|v| format!("{v:?}")),
    ]
}

/// A number for plot input (tests/plot.rs): NaN, ±∞, zero, huge (±1e13, beyond `plot::LIMIT`),
/// tiny, and ordinary values, among them any finite f64 ([`any_finite`]).
pub fn plot_value() -> impl Strategy<Value = f64> {
    let specials = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        1e13,
        -1e13,
        1e-300,
        1.0,
        -1.0,
        0.5,
    ];
    prop_oneof![
        2 => proptest::sample::select(specials.to_vec()),
        2 => -10.0..=10.0f64,
        1 => any_finite(),
    ]
}

/// A simulated outcome for plot input (tests/plot.rs): 0 to 40 samples whose times, poses and
/// commands are drawn from [`plot_value`] (so possibly unsorted, repeated or non-finite), with
/// random index and phase changes, 0 to 3 switches and an optional arrival time.
pub fn plot_outcome() -> impl Strategy<Value = sordalen::sim::Outcome> {
    use sordalen::Phase;
    use sordalen::sim::{Outcome, Sample, SwitchRecord};
    let phase = proptest::sample::select(vec![
        Phase::Start,
        Phase::Transit,
        Phase::Align,
        Phase::Arrived,
    ]);
    let sample = (
        plot_value(),
        plot_value(),
        plot_value(),
        plot_value(),
        plot_value(),
        plot_value(),
        1usize..4,
        phase,
    )
        .prop_map(|(t, x, y, theta, v, omega, index, phase)| Sample {
            t,
            clock: t,
            pose: Pose::new(x, y, theta),
            command: sordalen::Command { v, omega },
            scale: 1.0,
            curvature_kept: true,
            index,
            phase,
        });
    let switch =
        (plot_value(), 1usize..5, plot_value(), plot_value()).prop_map(|(t, to_index, a, b)| {
            SwitchRecord {
                t,
                to_index,
                v_before: a,
                v_after: b,
                pose: Pose::new(a, b, 0.0),
            }
        });
    (
        proptest::collection::vec(sample, 0..40),
        proptest::collection::vec(switch, 0..4),
        proptest::option::of(plot_value()),
    )
        .prop_map(|(samples, switches, arrival_time)| Outcome {
            samples,
            switches,
            arrival_time,
            arrival_measured: None,
        })
}

/// Waypoints for plot input (tests/plot.rs): 0 to 4 poses with coordinates from [`plot_value`].
pub fn plot_waypoints() -> impl Strategy<Value = Vec<Pose<f64>>> {
    proptest::collection::vec(
        (plot_value(), plot_value(), plot_value()).prop_map(|(x, y, theta)| Pose::new(x, y, theta)),
        0..4,
    )
}

// ---------------------------------------------------------------------------
// Domains of tests/convergence.rs (proofs/convergence.md).

/// A nonzero coordinate of a start in the 20 m box: ± log-uniform in [1e-3, `BOX_HALF_SIDE`] [m].
fn box_coordinate() -> impl Strategy<Value = f64> {
    (log_uniform(1e-3..=BOX_HALF_SIDE), sign()).prop_map(|(d, s)| s * d)
}

/// A start of the convergence runs towards the reference q_r = (0, 0, 0), where the error frame
/// is the identity bit for bit (q_e = q): a [`pose_in_box`] (weight 6), or exactly on a singular
/// set of the circle map (proofs/singular-sets.md): on 𝒟 (x = ±0) or on the x axis (y = ±0) with
/// a [`heading`], or on ℰ (α = −π, reported π): heading π on the x axis, heading 0 on 𝒟. Never the
/// origin itself (ρ = 0 has already arrived).
pub fn convergence_start() -> impl Strategy<Value = Pose<f64>> {
    prop_oneof![
        6 => pose_in_box(),
        1 => (signed_zero(), box_coordinate(), heading()).prop_map(|(x, y, th)| Pose::new(x, y, th)),
        1 => (box_coordinate(), signed_zero(), heading()).prop_map(|(x, y, th)| Pose::new(x, y, th)),
        1 => (signed_zero(), box_coordinate()).prop_map(|(x, y)| Pose::new(x, y, 0.0)),
        1 => (box_coordinate(), signed_zero()).prop_map(|(x, y)| Pose::new(x, y, PI)),
    ]
}

/// The largest α₁ [rad] for which c = cos α₁ − (π/2) sin α₁ of proofs/closed-loop.md §3 is
/// positive is arctan(2/π) = 0.5669; the α₁ of the arc-length property are drawn up to this.
pub const ALPHA_1: RangeInclusive<f64> = 0.05..=0.55;

/// The ratio h/h_max of a sampling period to the bound h_max of proofs/convergence.md §5:
/// log-uniform in [0.05, 1], or exactly 1 (weight 1/4).
pub fn sampling_fraction() -> impl Strategy<Value = f64> {
    prop_oneof![3 => log_uniform(0.05..=1.0), 1 => Just(1.0)]
}

/// A pose on a circle of the family 𝒪 about q_r = (0, 0, 0) (eq. (5)), heading along its tangent,
/// so that α = 0: p = R(sin τ, 1 − cos τ) (formed as 2R sin²(τ/2), without cancellation), θ = τ,
/// with the radius R = ±log-uniform in [1e-2, 10] [m] (centre (0, R)) and ±τ uniform in
/// [1e-3, 0.999π] (θ_d = τ, proofs/circle-map.md §1; τ = 0 is the origin, τ = ±π the set 𝒟).
pub fn on_circle_pose() -> impl Strategy<Value = Pose<f64>> {
    (log_uniform(1e-2..=10.0), sign(), 1e-3..=0.999 * PI, sign()).prop_map(|(r, s, t, st)| {
        let (radius, tau) = (s * r, st * t);
        Pose::new(
            radius * tau.sin(),
            2.0 * radius * (0.5 * tau).sin().powi(2),
            tau,
        )
    })
}

/// Any finite pose: x, y and θ each from [`any_finite`].
pub fn any_finite_pose() -> impl Strategy<Value = Pose<f64>> {
    (any_finite(), any_finite(), any_finite()).prop_map(|(x, y, th)| Pose::new(x, y, th))
}

/// A pose about the reference `q_r`, for the finiteness properties: exactly at q_r's position
/// with a [`heading`] (the origin of the error frame), at an [`edge_error_pose`] or an
/// [`error_pose`] mapped back by `from_error_frame` (next to 𝒟, the x_e axis, ℰ; tiny and huge
/// distances), or any finite pose. Where q_r + q_e overflows (q_r near ±`MAX`), the pose at q_r's
/// position is used instead, so every pose is finite.
pub fn pose_about(q_r: Pose<f64>) -> impl Strategy<Value = Pose<f64>> {
    let at = move |q_e: ErrorPose<f64>| {
        let q = sordalen::frame::from_error_frame(&q_e, &q_r);
        if q.x.is_finite() && q.y.is_finite() && q.theta.is_finite() {
            q
        } else {
            Pose::new(q_r.x, q_r.y, q_e.theta_e)
        }
    };
    prop_oneof![
        1 => heading().prop_map(move |th| Pose::new(q_r.x, q_r.y, th)),
        2 => edge_error_pose().prop_map(at),
        1 => error_pose().prop_map(at),
        2 => any_finite_pose(),
    ]
}

/// A time increment between two samples [s]: 0, ordinary (up to 1 s), or log-uniform up to
/// 1e300, so that sample times run from 0 over the whole finite range.
pub fn time_increment() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        3 => 0.0..=1.0,
        1 => log_uniform(1.0..=1e300),
    ]
}

// ---------------------------------------------------------------------------
// Starts near p_1 for tests/path_following.rs (proofs/path-following.md).

/// The largest distance of a generated start from p_1 [m]: a few centimetres. Below every
/// |x_1^2| > 0.117 m ([`LEG_TURN_MAX`]): the Start phase keeps the cart within (π/2)·0.05 m of p_1
/// (|a| does not grow under eq. (22)), on the approach side of p_2's y axis.
pub const NEAR_START_DISTANCE: f64 = 0.05;
/// The largest heading offset of a generated start from θ_1 [rad].
pub const NEAR_START_HEADING: f64 = 0.3;

/// A [`valid_path`] and a start q_0 near its first pose p_1.
#[derive(Debug, Clone)]
pub struct NearStart {
    /// The path and gains.
    pub path: PathData,
    /// The start q_0.
    pub start: Pose<f64>,
}

/// A [`valid_path`] with a start q_0 = p_1 ⊕ (r cos β, r sin β, Δθ) in p_1's frame: r uniform in
/// [0, [`NEAR_START_DISTANCE`]], β any direction (so behind, beside and ahead of p_1, and next to
/// p_1's set 𝒟), Δθ uniform in ±[`NEAR_START_HEADING`]; with weight 1/8 exactly p_1.
pub fn valid_path_near_start() -> impl Strategy<Value = NearStart> {
    near_start(valid_path())
}

/// The largest distance of a start of the wide domain from p_1 [m].
pub const WIDE_START_DISTANCE: f64 = 1.0;
/// The largest heading offset of a start of the wide domain from θ_1 [rad]: any heading.
pub const WIDE_START_HEADING: f64 = PI;

/// A [`wide_valid_path`] with a start q_0 = p_1 ⊕ (r cos β, r sin β, Δθ): r uniform in
/// [0, [`WIDE_START_DISTANCE`]], β any direction, Δθ uniform in ±[`WIDE_START_HEADING`]; with
/// weight 1/8 exactly p_1. A start that far may lie past p_2's y axis: the Start phase brings the
/// cart to p_1 first.
pub fn wide_path_near_start() -> impl Strategy<Value = NearStart> {
    near_start_within(wide_valid_path(), WIDE_START_DISTANCE, WIDE_START_HEADING)
}

/// A [`valid_moving_path`] with a start as [`valid_path_near_start`] makes.
pub fn valid_moving_path_near_start() -> impl Strategy<Value = NearStart> {
    near_start(valid_moving_path())
}

/// `paths` with starts near p_1 as [`valid_path_near_start`] describes.
fn near_start(paths: impl Strategy<Value = PathData>) -> impl Strategy<Value = NearStart> {
    near_start_within(paths, NEAR_START_DISTANCE, NEAR_START_HEADING)
}

/// `paths` with starts within `distance` and `heading` of p_1 as [`valid_path_near_start`]
/// describes.
fn near_start_within(
    paths: impl Strategy<Value = PathData>,
    distance: f64,
    heading: f64,
) -> impl Strategy<Value = NearStart> {
    let offset = prop_oneof![
        1 => Just((0.0, 0.0, 0.0)),
        7 => (0.0..=distance, -PI..=PI, -heading..=heading),
    ];
    (paths, offset).prop_map(|(path, (r, beta, dth))| {
        let p1 = path.0[0].pose;
        let q_e = ErrorPose::new(r * beta.cos(), r * beta.sin(), dth);
        let start = sordalen::frame::from_error_frame(&q_e, &p1);
        NearStart { path, start }
    })
}

/// One edit of one number of a scenario file (cli/tests/cli.rs, proofs/cli.md §8).
#[derive(Debug, Clone)]
pub enum NumericEdit {
    /// Replace the number by this literal.
    Token(&'static str),
    /// Multiply it by 10^j.
    Scale(i32),
    /// Change its sign.
    Negate,
}

/// The numeric mutations of the issue-17 run: the extremes (subnormals, 1e±300, near f64::MAX),
/// steps around the simulator's limits, gains at which RK4 or the sampled loop is unstable, and
/// the original number scaled by a power of ten in [10⁻⁶, 10⁶] or negated.
pub fn numeric_edit() -> impl Strategy<Value = NumericEdit> {
    let tokens = [
        "0",
        "-0.0",
        "5e-324",
        "2.2250738585072014e-308",
        "1e-300",
        "1e-9",
        "1e-7",
        "0.001",
        "0.02",
        "0.2",
        "0.5",
        "1.5",
        "2",
        "10",
        "3000",
        "2000001",
        "1e6",
        "1e12",
        "-1e12",
        "1e100",
        "1e302",
        "1e308",
        "1.797e308",
        "-1",
        "-0.5",
        "3.141592653589793",
    ];
    prop_oneof![
        3 => proptest::sample::select(tokens.to_vec()).prop_map(NumericEdit::Token),
        3 => (-6..=6_i32).prop_map(NumericEdit::Scale),
        1 => Just(NumericEdit::Negate),
    ]
}

/// The byte ranges of the numbers in the values of `text` (after ` = `, outside comments), in
/// order: `0.9`, each coordinate of `[0.9, 0.9, 0.5]`.
pub fn number_spans(text: &str) -> Vec<core::ops::Range<usize>> {
    let mut spans = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let code = line.split('#').next().unwrap_or("");
        if let Some(eq) = code.find(" = ") {
            let b = code.as_bytes();
            let mut i = eq + 3;
            while i < b.len() {
                let start = i;
                let number =
                    |c: u8| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'-' | b'+');
                if (b[i].is_ascii_digit() || b[i] == b'-')
                    && (i == eq + 3 || matches!(b[i - 1], b' ' | b'[' | b','))
                {
                    while i < b.len() && number(b[i]) {
                        i += 1;
                    }
                    if code[start..i].parse::<f64>().is_ok() {
                        spans.push(offset + start..offset + i);
                    }
                } else {
                    i += 1;
                }
            }
        }
        offset += line.len();
    }
    spans
}

/// `text` with the number at `span` edited.
pub fn edit_number(text: &str, span: core::ops::Range<usize>, edit: &NumericEdit) -> String {
    let old: f64 = text[span.clone()].parse().expect("a number span");
    let new = match edit {
        NumericEdit::Token(t) => (*t).to_owned(),
        NumericEdit::Scale(j) => format!("{:?}", old * 10f64.powi(*j)),
        NumericEdit::Negate => format!("{:?}", -old),
    };
    format!("{}{new}{}", &text[..span.start], &text[span.end..])
}

// ---------------------------------------------------------------------------
// The point-stabilisation runs of Fig. 4 (Section II), shared by the simulator and limits tests.

/// The Section II law of Fig. 4: γ = 1.35, k = 4.60, to the origin.
pub fn fig4_law() -> sordalen::PointLaw<f64> {
    sordalen::PointLaw::new(
        Gains::new(1.35, 4.60).expect("valid gains"),
        Pose::new(0.0, 0.0, 0.0),
    )
}

/// The 16 starts of Fig. 4: on the unit circle every 22.5°, heading θ_0 = π/2.
pub fn fig4_starts() -> impl Iterator<Item = Pose<f64>> {
    (0..16).map(|j| {
        let phi = 2.0 * PI * f64::from(j) / 16.0;
        Pose::new(phi.cos(), phi.sin(), FRAC_PI_2)
    })
}
