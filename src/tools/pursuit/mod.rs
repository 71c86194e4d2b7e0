//! A plain pure-pursuit follower of a dense path (feature `sim`), the controller users pick
//! instead, run side by side with the sequencer on fitted paths (proofs/pursuit.md).
//!
//! It follows the input polyline itself, as nav2's Regulated Pure Pursuit (RPP) follows a
//! `nav_msgs/Path`, with RPP's regulations off: at every step it finds the cart's nearest point
//! on the polyline (searched forwards from the last one over [`SEARCH_DISTANCE`] of path, as RPP
//! searches `max_robot_pose_search_dist`), takes the look-ahead point ("carrot"), the first point
//! of the polyline after the nearest one at the distance [`LOOKAHEAD`] from the cart
//! (interpolated on its segment, as RPP's `use_interpolation`; the end of the run where no point
//! of it is that far), and steers on the circle through the cart, tangent to its heading,
//! through the carrot: κ = 2·y_L/d², with (x_L, y_L) the carrot in the cart's frame and d the
//! actual distance to it (κ = 0 for d² ≤ [`MIN_CARROT_DISTANCE_SQ`], RPP's `calculateCurvature`).
//! The speed is the cruise speed, forwards where the carrot is ahead (x_L ≥ 0) and backwards
//! where it is behind (RPP's `allow_reversing`), and ω = κ·v.
//!
//! Direction reversals (cusps) cut the polyline into runs: a vertex where consecutive segments
//! point against each other (a negative dot product, RPP's cusp test) ends a run, the look-ahead
//! never passes it, and once the cart's nearest point is the cusp itself (the cart at or past the
//! cusp's normal line) the follower goes on to the next run, where the carrot lies behind it and
//! it drives backwards.
//!
//! Arrival: the first step with the cart within [`GOAL_TOLERANCE`] of the goal (the polyline's
//! last point) on the last run; the command is zero from then on (latched, as a nav2 controller
//! stops once its goal checker reports success). Plain pursuit has no way to turn on the spot to
//! the goal's heading (RPP's `use_rotate_to_heading` is off here), so the heading is not part of
//! arrival; the final heading error is what it is, and proofs/pursuit.md reports it.
//!
//! Under [`Limits`] the command goes through the limits layer as the sequencer's does
//! ([`Limiter`]: one scale for v and ω, which keeps the curvature; the acceleration limits
//! against the last command, from rest at the first step).
//!
//! ```
//! use sordalen::Controller;
//! use sordalen::pursuit::PurePursuit;
//!
//! // An L-shaped path, a point every 5 cm.
//! let mut points: Vec<(f64, f64)> = (0..=40).map(|i| (0.05 * f64::from(i), 0.0)).collect();
//! points.extend((1..=40).map(|i| (2.0, 0.05 * f64::from(i))));
//! let mut pursuit = PurePursuit::new(&points, 0.5)?;
//! let (mut q, h) = (pursuit.start(), 0.02);
//! let mut k = 0;
//! while !pursuit.arrived() && k < 5_000 {
//!     q = q.advance(pursuit.step(k as f64 * h, &q).command, h);
//!     k += 1;
//! }
//! assert!(pursuit.arrived() && (q.x - 2.0).hypot(q.y - 2.0) <= 0.25);
//! # Ok::<(), sordalen::pursuit::PursuitError>(())
//! ```

#[cfg(feature = "route")]
pub mod compare;

use crate::controller::{Controller, Event, Hybrid, Phase, Step, Switch};
use crate::limits::{Limited, Limiter, Limits};
use crate::pose::{Command, Pose};
use crate::real::{self, OutOfRange};

/// The look-ahead distance L \[m\]: the example value of nav2's Regulated Pure Pursuit
/// documentation (`lookahead_dist: 0.6`).
pub const LOOKAHEAD: f64 = 0.6;

/// The goal tolerance \[m\]: nav2's default goal checker (`SimpleGoalChecker`,
/// `xy_goal_tolerance: 0.25`). Its yaw tolerance (0.25 rad) is not used: see the module docs.
pub const GOAL_TOLERANCE: f64 = 0.25;

/// How far along the path, from the last nearest point, the nearest point is searched \[m\]:
/// RPP's `max_robot_pose_search_dist` defaults to half the local costmap's extent, 1.5 m for the
/// 3 m × 3 m local costmap of nav2's default parameters.
pub const SEARCH_DISTANCE: f64 = 1.5;

/// Below this squared distance to the carrot \[m²\] the curvature is 0 (RPP's
/// `calculateCurvature`: `carrot_dist2 > 0.001`).
pub const MIN_CARROT_DISTANCE_SQ: f64 = 0.001;

/// Consecutive points closer than this \[m\] are one point (a zero-length segment has no
/// direction for the cusp test).
pub const DUPLICATE_DISTANCE: f64 = 1e-9;

/// Why a follower could not be built.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PursuitError {
    /// A point's coordinate is NaN or infinite.
    #[error("point {index} of the path is not finite")]
    NotFinite {
        /// The 0-based index of the point.
        index: usize,
    },
    /// Fewer than two distinct points.
    #[error("the path needs at least two distinct points")]
    TooFewPoints,
    /// A setting is NaN, infinite or out of range.
    #[error("pursuit setting {} = {:?} is out of range ({})", .0.field, .0.value, .0.range)]
    OutOfRange(OutOfRange),
}

impl From<OutOfRange> for PursuitError {
    fn from(e: OutOfRange) -> Self {
        Self::OutOfRange(e)
    }
}

/// Where the cart's nearest point on the polyline is: on segment `seg` (from point `seg` to
/// `seg + 1`) at the fraction `u` ∈ \[0, 1\] of it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Nearest {
    seg: usize,
    u: f64,
}

/// The plain pure-pursuit follower of a polyline (module docs): a [`Controller`] that
/// [`crate::sim::run`] drives as it drives the sequencer.
#[derive(Debug, Clone, PartialEq)]
pub struct PurePursuit {
    /// The polyline's points, duplicates dropped.
    points: Vec<(f64, f64)>,
    /// The arc length at each point \[m\].
    station: Vec<f64>,
    /// The last point index of each run: the cusps, then the last point.
    run_ends: Vec<usize>,
    cruise: f64,
    lookahead: f64,
    goal_tolerance: f64,
    search: f64,
    limits: Limits<f64>,
    limiter: Option<Limiter<f64>>,
    /// The 0-based run the cart is on.
    run: usize,
    nearest: Nearest,
    arrived: bool,
}

impl PurePursuit {
    /// The follower of the polyline through `points` \[m\] at the cruise speed `cruise`
    /// \[m/s\] (finite, > 0), with [`LOOKAHEAD`], [`GOAL_TOLERANCE`], [`SEARCH_DISTANCE`] and no
    /// limits. Consecutive points within [`DUPLICATE_DISTANCE`] of each other count once.
    pub fn new(points: &[(f64, f64)], cruise: f64) -> Result<Self, PursuitError> {
        real::check("cruise", cruise, cruise > 0.0, "> 0")?;
        let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
        for (index, &p) in points.iter().enumerate() {
            if !(p.0.is_finite() && p.1.is_finite()) {
                return Err(PursuitError::NotFinite { index });
            }
            if kept.last().is_none_or(|&l| dist(l, p) > DUPLICATE_DISTANCE) {
                kept.push(p);
            }
        }
        if kept.len() < 2 {
            return Err(PursuitError::TooFewPoints);
        }
        let mut station = vec![0.0];
        for w in kept.windows(2) {
            station.push(station[station.len() - 1] + dist(w[0], w[1]));
        }
        let mut run_ends: Vec<usize> = (1..kept.len() - 1)
            .filter(|&i| {
                let (a, b, c) = (kept[i - 1], kept[i], kept[i + 1]);
                (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) < 0.0
            })
            .collect();
        run_ends.push(kept.len() - 1);
        Ok(Self {
            points: kept,
            station,
            run_ends,
            cruise,
            lookahead: LOOKAHEAD,
            goal_tolerance: GOAL_TOLERANCE,
            search: SEARCH_DISTANCE,
            limits: Limits::none(),
            limiter: None,
            run: 0,
            nearest: Nearest { seg: 0, u: 0.0 },
            arrived: false,
        })
    }

    /// The same follower with the look-ahead distance `lookahead` \[m\] (finite, > 0).
    pub fn with_lookahead(self, lookahead: f64) -> Result<Self, PursuitError> {
        real::check("lookahead", lookahead, lookahead > 0.0, "> 0")?;
        Ok(Self { lookahead, ..self })
    }

    /// The same follower with the goal tolerance `tolerance` \[m\] (finite, > 0).
    pub fn with_goal_tolerance(self, tolerance: f64) -> Result<Self, PursuitError> {
        real::check("goal_tolerance", tolerance, tolerance > 0.0, "> 0")?;
        Ok(Self {
            goal_tolerance: tolerance,
            ..self
        })
    }

    /// The same follower with the search distance `search` \[m\] (finite, > 0).
    pub fn with_search_distance(self, search: f64) -> Result<Self, PursuitError> {
        real::check("search_distance", search, search > 0.0, "> 0")?;
        Ok(Self { search, ..self })
    }

    /// The same follower under `limits`, applied as the sequencer applies them.
    #[must_use]
    pub fn with_limits(self, limits: Limits<f64>) -> Self {
        Self { limits, ..self }
    }

    /// The polyline's points, duplicates dropped.
    #[must_use]
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The indices (into [`PurePursuit::points`]) of the cusps, where the direction reverses.
    #[must_use]
    pub fn cusps(&self) -> &[usize] {
        &self.run_ends[..self.run_ends.len() - 1]
    }

    /// The goal: the polyline's last point.
    #[must_use]
    pub fn goal(&self) -> (f64, f64) {
        self.points[self.points.len() - 1]
    }

    /// The cruise speed \[m/s\].
    #[must_use]
    pub const fn cruise(&self) -> f64 {
        self.cruise
    }

    /// The look-ahead distance \[m\].
    #[must_use]
    pub const fn lookahead(&self) -> f64 {
        self.lookahead
    }

    /// The goal tolerance \[m\].
    #[must_use]
    pub const fn goal_tolerance(&self) -> f64 {
        self.goal_tolerance
    }

    /// A start on the path: its first point, heading along its first segment.
    #[must_use]
    pub fn start(&self) -> Pose<f64> {
        let (a, b) = (self.points[0], self.points[1]);
        Pose::new(a.0, a.1, (b.1 - a.1).atan2(b.0 - a.0))
    }

    /// The 0-based run the cart is on: 0 before the first cusp.
    #[must_use]
    pub const fn run(&self) -> usize {
        self.run
    }

    /// The first and last point index of the current run.
    fn run_span(&self) -> (usize, usize) {
        let first = if self.run == 0 {
            0
        } else {
            self.run_ends[self.run - 1]
        };
        (first, self.run_ends[self.run])
    }

    /// The point at `n`.
    fn at(&self, n: Nearest) -> (f64, f64) {
        let (a, b) = (self.points[n.seg], self.points[n.seg + 1]);
        (a.0 + n.u * (b.0 - a.0), a.1 + n.u * (b.1 - a.1))
    }

    /// The nearest point of the current run to `p`, searched from `from` forwards over the
    /// segments that start within the search distance of it (the first of equals).
    fn nearest_from(&self, from: Nearest, p: (f64, f64)) -> Nearest {
        let (_, last) = self.run_span();
        let reach = self.station[from.seg]
            + from.u * (self.station[from.seg + 1] - self.station[from.seg])
            + self.search;
        let mut best = (f64::INFINITY, from);
        for seg in from.seg..last {
            if seg > from.seg && self.station[seg] > reach {
                break;
            }
            let lo = if seg == from.seg { from.u } else { 0.0 };
            let u = project(self.points[seg], self.points[seg + 1], p).max(lo);
            let n = Nearest { seg, u };
            let d = dist(self.at(n), p);
            if d < best.0 {
                best = (d, n);
            }
        }
        best.1
    }

    /// The carrot for the cart at `p` with the nearest point `n`: the first point of the run
    /// after `n` at the look-ahead distance from `p`, else the run's end.
    fn carrot(&self, n: Nearest, p: (f64, f64)) -> (f64, f64) {
        let (_, last) = self.run_span();
        let l = self.lookahead;
        let mut a = self.at(n);
        if dist(a, p) >= l {
            return a;
        }
        for i in n.seg + 1..=last {
            let b = self.points[i];
            if dist(b, p) >= l {
                return exit_point(a, b, p, l);
            }
            a = b;
        }
        self.points[last]
    }

    /// Whether the nearest point `n` is the end of the current run.
    fn at_run_end(&self, n: Nearest) -> bool {
        n.seg + 1 == self.run_span().1 && n.u >= 1.0
    }

    /// Whether `p` is within the goal tolerance on the last run.
    fn within_goal(&self, p: (f64, f64)) -> bool {
        self.run + 1 == self.run_ends.len() && dist(p, self.goal()) <= self.goal_tolerance
    }

    /// Moves on to the next run, its nearest point its first.
    fn next_run(&mut self) {
        self.run += 1;
        let (first, _) = self.run_span();
        self.nearest = Nearest { seg: first, u: 0.0 };
    }

    /// The pursuit command at `q` with the nearest point `n`, before the limits, with the
    /// carrot's distance and bearing.
    fn pursue(&self, n: Nearest, q: &Pose<f64>) -> (Command<f64>, f64, f64) {
        if self.arrived {
            return (Command::default(), 0.0, 0.0);
        }
        let c = self.carrot(n, (q.x, q.y));
        let (s, co) = q.theta.sin_cos();
        let (dx, dy) = (c.0 - q.x, c.1 - q.y);
        let (x_l, y_l) = (co * dx + s * dy, -s * dx + co * dy);
        let d2 = x_l * x_l + y_l * y_l;
        let kappa = if d2 > MIN_CARROT_DISTANCE_SQ {
            2.0 * y_l / d2
        } else {
            0.0
        };
        let v = if x_l >= 0.0 {
            self.cruise
        } else {
            -self.cruise
        };
        (
            Command {
                v,
                omega: kappa * v,
            },
            d2.sqrt(),
            y_l.atan2(x_l),
        )
    }

    fn step_of(&self, limited: Limited<f64>, a: f64, alpha: f64, switched: bool) -> Step<f64> {
        Step {
            command: limited.command,
            index: self.run + 1,
            phase: if self.arrived {
                Phase::Arrived
            } else {
                Phase::Start
            },
            a,
            alpha,
            switch: switched.then_some(Switch::Reached),
            scale: limited.scale,
            curvature_kept: limited.curvature_kept,
        }
    }
}

impl Controller<f64> for PurePursuit {
    /// The pursuit step: the nearest point (forwards from the last), the next run once it is the
    /// cusp, arrival within the goal tolerance, then the command through the limits. `Step::a`
    /// is the distance to the carrot \[m\] and `Step::alpha` its bearing in the cart's frame
    /// \[rad\], both 0 once arrived; `Step::index` is the 1-based run; `Step::switch` is
    /// `Reached` at the step that moves to the next run.
    fn step(&mut self, t: f64, q: &Pose<f64>) -> Step<f64> {
        let p = (q.x, q.y);
        let mut switched = false;
        if !self.arrived {
            self.nearest = self.nearest_from(self.nearest, p);
            while self.at_run_end(self.nearest) && self.run + 1 < self.run_ends.len() {
                self.next_run();
                self.nearest = self.nearest_from(self.nearest, p);
                switched = true;
            }
            self.arrived = self.within_goal(p);
        }
        let (u, a, alpha) = self.pursue(self.nearest, q);
        let limited = if self.limits.is_none() {
            Limited {
                command: u,
                scale: 1.0,
                curvature_kept: true,
            }
        } else {
            let limiter = self.limiter.get_or_insert(Limiter::at_rest(t));
            let (dt, _) = limiter.advance(t);
            limiter.apply(&self.limits, u, dt)
        };
        self.step_of(limited, a, alpha, switched)
    }

    fn arrived(&self) -> bool {
        self.arrived
    }

    fn limits(&self) -> &Limits<f64> {
        &self.limits
    }
}

/// The continuous-time view, so that the simulator's continuous mode can integrate the follower
/// too (the comparison of proofs/pursuit.md runs it sampled): between events the nearest point
/// is searched from the one of the last event; the event is the cart passing the normal line
/// at the end of the nearest point's segment ([`Hybrid::guard`]), where the search moves on
/// (and, at a cusp, the run), or arrival within the goal tolerance
/// ([`Hybrid::crossing_guard`]).
impl Hybrid<f64> for PurePursuit {
    fn command_at(&self, _phase_time: f64, _t: f64, q: &Pose<f64>) -> Step<f64> {
        let n = self.nearest_from(self.nearest, (q.x, q.y));
        let (u, a, alpha) = self.pursue(n, q);
        let none = Limited {
            command: u,
            scale: 1.0,
            curvature_kept: true,
        };
        self.step_of(none, a, alpha, false)
    }

    fn guard(&self, _t: f64, q: &Pose<f64>) -> Option<f64> {
        if self.arrived {
            return None;
        }
        let seg = self.nearest.seg;
        let last_run = self.run + 1 == self.run_ends.len();
        if last_run && seg + 2 == self.points.len() {
            return None;
        }
        let (a, b) = (self.points[seg], self.points[seg + 1]);
        let len = dist(a, b);
        Some(((b.0 - q.x) * (b.0 - a.0) + (b.1 - q.y) * (b.1 - a.1)) / len)
    }

    fn crossing_guard(&self, q: &Pose<f64>) -> Option<f64> {
        (!self.arrived && self.run + 1 == self.run_ends.len())
            .then(|| dist((q.x, q.y), self.goal()) - self.goal_tolerance)
    }

    fn fire(&mut self, t: f64, q: &Pose<f64>) -> Event {
        let p = (q.x, q.y);
        // One of the two guards fired: arrival if the cart is within the goal tolerance, or on
        // the last run where the segment's guard has not (the event located a rounding short).
        let segment_fired = self.guard(t, q).is_some_and(|g| g <= 0.0);
        let last_run = self.run + 1 == self.run_ends.len();
        if self.within_goal(p) || (last_run && !segment_fired) {
            self.arrived = true;
            return Event::Arrived;
        }
        let seg = self.nearest.seg;
        if self.at_run_end(Nearest { seg, u: 1.0 }) && self.run + 1 < self.run_ends.len() {
            self.next_run();
        } else {
            // At least the next segment, so that every event moves on.
            let next = self.nearest_from(self.nearest, p);
            self.nearest = if next.seg > seg {
                next
            } else {
                Nearest {
                    seg: seg + 1,
                    u: 0.0,
                }
            };
        }
        Event::Switched { to: self.run + 1 }
    }
}

/// Distance between two points \[m\].
fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (b.0 - a.0).hypot(b.1 - a.1)
}

/// The fraction in \[0, 1\] of the segment `a`–`b` at the foot of `p`.
fn project(a: (f64, f64), b: (f64, f64), p: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// The point where the segment `a`–`b`, from `a` within the distance `l` of `p` to `b` at least
/// `l` from it, leaves the circle of radius `l` about `p` (RPP's `circleSegmentIntersection`).
fn exit_point(a: (f64, f64), b: (f64, f64), p: (f64, f64), l: f64) -> (f64, f64) {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (fx, fy) = (a.0 - p.0, a.1 - p.1);
    let qa = dx * dx + dy * dy;
    let qb = 2.0 * (fx * dx + fy * dy);
    let qc = fx * fx + fy * fy - l * l;
    let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
    let u = ((-qb + disc.sqrt()) / (2.0 * qa)).clamp(0.0, 1.0);
    (a.0 + u * dx, a.1 + u * dy)
}
