//! Routes for tests/route.rs (proofs/route.md): route poses q_0..q_m with optional speeds, and
//! planners, built directly so that every generated case is a route the planner must accept —
//! degenerate ones included: the same pose twice, poses on one line (ahead and behind), and a pure
//! turn in place.
#![allow(dead_code)]

use core::f64::consts::PI;
use core::ops::RangeInclusive;

use proptest::prelude::*;
use sordalen::limits::Limits;
use sordalen::route::{Planner, RoutePose};
use sordalen::{Gains, Pose};

use super::strategies::log_uniform;

/// Poses per route: m + 1 = 2 to 6.
pub const ROUTE_POSES: RangeInclusive<usize> = 2..=6;
/// Half the side of the box of route positions [m] (a 10 m box).
pub const ROUTE_HALF_SIDE: f64 = 5.0;
/// The minimum turning radius r_min [m], log-uniform.
pub const ROUTE_RADIUS: RangeInclusive<f64> = 0.2..=2.0;
/// The cruise speed [m/s].
pub const ROUTE_CRUISE: RangeInclusive<f64> = 0.2..=1.0;
/// The angular-rate limit ω_max [rad/s], when set.
pub const ROUTE_OMEGA_MAX: RangeInclusive<f64> = 0.5..=5.0;
/// Route pose speeds [m/s], when set (0 asks for a stop).
pub const ROUTE_SPEED: RangeInclusive<f64> = 0.05..=1.0;
/// Gains γ and k [1/s].
pub const ROUTE_GAIN: RangeInclusive<f64> = 0.5..=4.0;
/// Distances between collinear poses [m], log-uniform: down to 1e-6 m, a millionth of r_min.
pub const ROUTE_STEP: RangeInclusive<f64> = 1e-6..=8.0;
/// A drawn route leaves its start ([`leaves_its_start`]): some pose is at least this far from
/// q_0 [m] or turned from θ_0 by at least [`ROUTE_MIN_TURN`], or the goal is at least
/// [`ROUTE_GOAL_GAP`] from q_0. A route that stays within the resolution length of its start
/// (at most 5e-2 m over [`ROUTE_CRUISE`] and the defaults) and ends where it began merges into
/// q_0 and does not move (proofs/route.md §11), a refusal tested on its own.
pub const ROUTE_MIN_EXTENT: f64 = 0.1;
/// See [`ROUTE_MIN_EXTENT`] [rad].
pub const ROUTE_MIN_TURN: f64 = 0.05;
/// See [`ROUTE_MIN_EXTENT`] [m and rad]: 50 times MIN_SEGMENT·r_min at the largest r_min.
pub const ROUTE_GOAL_GAP: f64 = 1e-7;

/// Whether the route poses leave their start, in the sense of [`ROUTE_MIN_EXTENT`].
pub fn leaves_its_start(poses: &[Pose<f64>]) -> bool {
    let q0 = poses[0];
    let gap = |p: &Pose<f64>| {
        (
            (p.x - q0.x).hypot(p.y - q0.y),
            sordalen::wrap_angle(p.theta - q0.theta).abs(),
        )
    };
    let (d, t) = gap(poses.last().expect("q_m"));
    d >= ROUTE_GOAL_GAP
        || t >= ROUTE_GOAL_GAP
        || poses.iter().any(|p| {
            let (d, t) = gap(p);
            d >= ROUTE_MIN_EXTENT || t >= ROUTE_MIN_TURN
        })
}

/// How a route pose is placed after its predecessor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Next {
    /// Anywhere in the box, any heading.
    Free,
    /// The same pose, bit for bit.
    Same,
    /// On the line of the predecessor's heading, at a signed distance, same heading.
    OnLine,
    /// At the same position, another heading: a pure turn in place.
    TurnInPlace,
}

/// A pose in the route box, any heading in (−π, π].
pub fn route_pose_in_box() -> impl Strategy<Value = Pose<f64>> {
    let side = -ROUTE_HALF_SIDE..=ROUTE_HALF_SIDE;
    (side.clone(), side, -PI..=PI).prop_map(|(x, y, th)| Pose::new(x, y, th))
}

/// How each pose follows the previous one: mostly free, a quarter degenerate.
pub fn next_kind() -> impl Strategy<Value = Next> {
    prop_oneof![
        12 => Just(Next::Free),
        1 => Just(Next::Same),
        2 => Just(Next::OnLine),
        1 => Just(Next::TurnInPlace),
    ]
}

/// The pose after `prev` placed by `kind`, from the raw draws `free` (a box pose), `step` (a
/// distance) with `sign`, and `turn` (a heading change in (−π, π], not 0).
pub fn place(
    prev: Pose<f64>,
    kind: Next,
    free: Pose<f64>,
    step: f64,
    sign: f64,
    turn: f64,
) -> Pose<f64> {
    match kind {
        Next::Free => free,
        Next::Same => prev,
        Next::OnLine => {
            let (s, c) = prev.theta.sin_cos();
            Pose::new(
                prev.x + sign * step * c,
                prev.y + sign * step * s,
                prev.theta,
            )
        }
        Next::TurnInPlace => Pose::new(prev.x, prev.y, sordalen::wrap_angle(prev.theta + turn)),
    }
}

/// [`next_kind`] without [`Next::Same`]: a move.
pub fn moving_kind() -> impl Strategy<Value = Next> {
    prop_oneof![
        12 => Just(Next::Free),
        2 => Just(Next::OnLine),
        1 => Just(Next::TurnInPlace),
    ]
}

/// The poses of a route: q_0 in the box, q_1 placed by [`moving_kind`] (so that the route moves:
/// an all-equal route is an error, tested on its own), each later one by [`next_kind`]; the route
/// leaves its start ([`leaves_its_start`]).
pub fn route_poses() -> impl Strategy<Value = Vec<Pose<f64>>> {
    let step = |kind: BoxedStrategy<Next>| {
        (
            kind,
            route_pose_in_box(),
            log_uniform(ROUTE_STEP),
            super::strategies::sign(),
            prop_oneof![0.05..=PI, -PI..=-0.05],
        )
    };
    (
        route_pose_in_box(),
        step(moving_kind().boxed()),
        prop::collection::vec(
            step(next_kind().boxed()),
            ROUTE_POSES.start() - 2..=ROUTE_POSES.end() - 2,
        ),
    )
        .prop_map(|(q0, first, rest)| {
            let mut poses = vec![q0];
            for (kind, free, d, sign, turn) in core::iter::once(first).chain(rest) {
                let prev = *poses.last().expect("q_0");
                poses.push(place(prev, kind, free, d, sign, turn));
            }
            poses
        })
        .prop_filter("the route leaves its start", |poses| {
            leaves_its_start(poses)
        })
}

/// A route with an optional speed at each interior pose (a stop, 0, one time in six of those).
pub fn route() -> impl Strategy<Value = Vec<RoutePose>> {
    route_poses().prop_flat_map(with_speeds)
}

/// `poses` with an optional speed at each interior pose: none (4 in 6), a stop (1 in 6), or one
/// of [`ROUTE_SPEED`] (1 in 6).
fn with_speeds(poses: Vec<Pose<f64>>) -> impl Strategy<Value = Vec<RoutePose>> {
    let m = poses.len() - 1;
    let speeds = prop::collection::vec(
        prop_oneof![
            4 => Just(None),
            1 => Just(Some(0.0)),
            1 => ROUTE_SPEED.prop_map(Some),
        ],
        m + 1,
    );
    speeds.prop_map(move |speeds| {
        poses
            .iter()
            .zip(speeds)
            .enumerate()
            .map(|(j, (&pose, speed))| RoutePose {
                pose,
                speed: if j == 0 || j == m { None } else { speed },
            })
            .collect()
    })
}

/// A planner: r_min log-uniform in [`ROUTE_RADIUS`], v_cruise in [`ROUTE_CRUISE`], gains in
/// [`ROUTE_GAIN`], ω_max in [`ROUTE_OMEGA_MAX`] half of the time, the other settings default.
pub fn planner() -> impl Strategy<Value = Planner> {
    (
        log_uniform(ROUTE_RADIUS),
        ROUTE_CRUISE,
        ROUTE_GAIN,
        ROUTE_GAIN,
        prop::option::of(ROUTE_OMEGA_MAX),
    )
        .prop_map(|(r, v, gamma, k, omega_max)| {
            let gains = Gains::new(gamma, k).expect("ROUTE_GAIN is a valid domain");
            let p = Planner::new(r, v, gains).expect("the domains are valid settings");
            match omega_max {
                Some(w) => p.with_omega_max(w).expect("ROUTE_OMEGA_MAX is valid"),
                None => p,
            }
        })
}

/// A planner with a maximum leg angle anywhere in [0.2, 0.95π] instead of the default.
pub fn planner_any_angle() -> impl Strategy<Value = Planner> {
    (planner(), 0.2..=0.95 * PI).prop_map(|(p, a)| p.with_max_angle(a).expect("in (0, π)"))
}

/// A planner for velocity limits ([`Planner::with_limits`]) and those limits: the planner of
/// [`planner`] without its own ω_max, ω_max in [`ROUTE_OMEGA_MAX`] always, v_max in
/// [`ROUTE_CRUISE`] half of the time (so that it binds on the cruise speed or not).
pub fn limited_planner() -> impl Strategy<Value = (Planner, Limits<f64>)> {
    (
        log_uniform(ROUTE_RADIUS),
        ROUTE_CRUISE,
        ROUTE_GAIN,
        ROUTE_GAIN,
        ROUTE_OMEGA_MAX,
        prop::option::of(ROUTE_CRUISE),
    )
        .prop_map(|(r, v, gamma, k, omega_max, v_max)| {
            let gains = Gains::new(gamma, k).expect("ROUTE_GAIN is a valid domain");
            let mut limits = Limits::none()
                .with_omega_max(omega_max)
                .expect("ROUTE_OMEGA_MAX is valid");
            if let Some(v_max) = v_max {
                limits = limits.with_v_max(v_max).expect("ROUTE_CRUISE is valid");
            }
            let p = Planner::new(r, v, gains)
                .and_then(|p| p.with_limits(&limits))
                .expect("the domains are valid settings");
            (p, limits)
        })
}

/// Distances [m] between near-identical route poses, log-uniform (proofs/route.md §11).
pub const NEAR_GAP: RangeInclusive<f64> = 1e-6..=1e-3;
/// Short collinear steps [m], log-uniform: from 1e-6 m to beyond the resolution length at 1 kHz.
pub const SHORT_STEP: RangeInclusive<f64> = 1e-6..=0.1;
/// Poses per near-identical route: 2 to 4.
pub const NEAR_POSES: RangeInclusive<usize> = 2..=4;

/// The pose after `prev` for a route with near-identical poses and short steps: free in the box
/// (`kind` 0), near-identical (1: moved by `gap` in the direction `bearing`, the heading turned by
/// ±`gap` rad or kept), or a short collinear step (2: `step` ahead or behind on its line).
pub fn place_near(
    prev: Pose<f64>,
    kind: u8,
    free: Pose<f64>,
    (gap, bearing, turn): (f64, f64, f64),
    (step, sign): (f64, f64),
) -> Pose<f64> {
    match kind {
        0 => free,
        1 => Pose::new(
            prev.x + gap * bearing.cos(),
            prev.y + gap * bearing.sin(),
            sordalen::wrap_angle(prev.theta + turn * gap),
        ),
        _ => place(prev, Next::OnLine, free, step, sign, 0.0),
    }
}

/// A route of [`NEAR_POSES`] poses where each pose after the first is free (1/3), near-identical
/// to its predecessor ([`NEAR_GAP`], 1/3) or a short collinear step from it ([`SHORT_STEP`],
/// 1/3), with speeds as [`route`] draws them (proofs/route.md §11).
pub fn near_route() -> impl Strategy<Value = Vec<RoutePose>> {
    let step = (
        0u8..3,
        route_pose_in_box(),
        (
            log_uniform(NEAR_GAP),
            -PI..=PI,
            prop_oneof![Just(0.0), Just(1.0), Just(-1.0)],
        ),
        (log_uniform(SHORT_STEP), super::strategies::sign()),
    );
    (
        route_pose_in_box(),
        prop::collection::vec(step, NEAR_POSES.start() - 1..=NEAR_POSES.end() - 1),
    )
        .prop_map(|(q0, steps)| {
            let mut poses = vec![q0];
            for (kind, free, near, short) in steps {
                let prev = *poses.last().expect("q_0");
                poses.push(place_near(prev, kind, free, near, short));
            }
            poses
        })
        .prop_filter("the route leaves its start", |poses| {
            leaves_its_start(poses)
        })
        .prop_flat_map(with_speeds)
}
