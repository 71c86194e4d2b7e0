//! Route planning (feature `route`): from a few poses, a minimum turning radius r_min and a cruise
//! speed to a validated [`Path`] of the Section III sequencer (proofs/route.md).
//!
//! A route is poses q_0..q_m, each with an optional speed. Between consecutive poses the planner
//! takes the shortest curve of lines and arcs of radius r_min: a Dubins path (forwards only,
//! computed by the `dubins_paths` crate) or a Reeds–Shepp path (forwards and reversing,
//! [`reeds_shepp`]). The curve is then cut into legs the sequencer can follow:
//! - every line is one leg, and every arc of angle Θ is cut into ⌈Θ/Δ_max⌉ equal legs, Δ_max the
//!   maximum leg angle (default π/2, [`DEFAULT_MAX_ANGLE`]; any value in (0, π)): a leg is a line
//!   or an arc shorter than a half circle, so the start of each leg lies on the circle of eq. (5)
//!   through its end, and its heading is that circle's tangent;
//! - each waypoint's heading is the exact tangent of the curve there, q_0 becomes p_1 with
//!   v_1 = 0, q_m becomes p_n, and every route pose in between is a waypoint with its exact pose;
//! - each cusp (a change between driving forwards and reversing) becomes a stop, v = 0, and the
//!   reversed legs get negative speeds; a leg whose speed caps at both ends are below half its own
//!   cap (between two stops, the goal included, or two slow waypoints) is cut in two, so that no
//!   stand-still is needed, every leg is driven on the cubic profile or, the last, the terminal law
//!   entered moving, and no long leg crawls between two slow ends; the terminal leg is the last
//!   min(ℓ/2, 2·v_c/γ) of the last piece (ℓ its length, v_c its speed cap), so that the terminal law
//!   starts near |v_{n−1}| = γ|d_{n−1}|/2 and converges at a rate of order γ;
//! - speeds: |v_i| = min(v_cruise, ω_max·r_min on an adjacent arc, ℓ/T_min for either adjacent leg
//!   of arc length ℓ, the route pose's speed), T_min the shortest leg time (default 0.1 s,
//!   [`DEFAULT_MIN_LEG_TIME`]: a leg's profile lasts τ_f ≥ T_min, so a sampled controller sees it
//!   at many samples however short the planner made it), and on
//!   the terminal leg also ≤ [`TERMINAL_SPEED_FRACTION`]·γ·|d_{n−1}|, which makes the terminal
//!   condition γ > −v_{n−1}/d_{n−1} hold by construction, and divided by 1 + B·ε_{n−1}/|d_{n−1}|
//!   (B = √(1 + π²/4)), the most the terminal law's first speed can exceed v_{n−1} by when the
//!   switch onto it comes ε_{n−1} early;
//! - accuracies: ε_i = min(ε, c·ℓ_i, c·ℓ_{i+1}, |x_i^{i+1}|/2), where ℓ_i, ℓ_{i+1} are the arc lengths
//!   of the legs into and out of p_i, c = sinc(Δ_max)/8 ([`Planner::leg_fraction`], 1/(4π) for
//!   Δ_max = π/2), and ε defaults to r_min/100 ([`DEFAULT_EPS_PER_RADIUS`]). On an arc leg of angle
//!   Δ ≤ Δ_max, |x_i^{i+1}| = R sin Δ ≥ sinc(Δ_max)·ℓ_{i+1} = 8c·ℓ_{i+1}: the ε-neighbourhood of p_i
//!   stays 7/8 of the way from the y axis of p_{i+1}, so [`PathError::CrossesYAxis`] cannot fire,
//!   and on a short leg the cart switches close enough to p_i that the circles of p_{i+1}'s family
//!   near it are those of the planned arc (proofs/route.md §7).
//!
//! Segments shorter than [`MIN_SEGMENT_PER_RADIUS`]·r_min (the round-off of a planner's closed forms
//! on degenerate input: poses on one line, a segment of zero length) get no waypoint of their own;
//! they stay in the planned curve ([`Route::segments`]) and are absorbed into the next leg.
//!
//! ```
//! use sordalen::route::Planner;
//! use sordalen::{Gains, Pose, Sequencer, sequencer::{Config, Phase}};
//! let gains = Gains::new(2.0, 2.0)?;
//! let planner = Planner::new(0.5, 0.4, gains)?; // r_min = 0.5 m, v_cruise = 0.4 m/s
//! let route = planner.reeds_shepp(&[
//!     Pose::new(0.0, 0.0, 0.0),
//!     Pose::new(2.0, 1.0, 1.5),
//!     Pose::new(0.0, 1.0, 0.0), // behind the previous pose: reached by reversing
//! ])?;
//! let mut seq = Sequencer::new(route.path()?, Config::default())?;
//! let (mut q, h) = (Pose::new(0.0, 0.0, 0.0), 1e-3);
//! for k in 0..200_000 {
//!     q = q.advance(seq.step(k as f64 * h, &q).command, h);
//! }
//! assert_eq!(seq.phase(), Phase::Arrived);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod reeds_shepp;

use core::f64::consts::FRAC_PI_2;

use crate::circle;
use crate::frame::error_frame;
use crate::law::Gains;
use crate::limits::Limits;
use crate::path::{OwnedPath, Path, PathError, Waypoint};
use crate::pose::{Command, Pose, wrap_angle};

/// The default maximum angle Δ_max of an arc leg \[rad\]: π/2.
pub const DEFAULT_MAX_ANGLE: f64 = FRAC_PI_2;

/// The default accuracy ε per metre of r_min: ε = r_min/100.
pub const DEFAULT_EPS_PER_RADIUS: f64 = 0.01;

/// The default shortest time \[s\] of a leg's cubic profile: 0.1 s, a hundred samples at 1 kHz.
pub const DEFAULT_MIN_LEG_TIME: f64 = 0.1;

/// The terminal speed |v_{n−1}| is at most this fraction of γ·|d_{n−1}|, so that
/// δ = 1 + v_{n−1}/(d_{n−1}γ) ≥ 1/2 in the terminal law of eq. (24).
pub const TERMINAL_SPEED_FRACTION: f64 = 0.5;

/// √(1 + π²/4), the bound on |∇a| and on |b1| (proofs/circle-map.md §2).
const B1_MAX: f64 = 1.862_096_619_670_449_6;

/// Segments shorter than this many r_min get no waypoint of their own; so are pose-to-pose moves
/// whose poses agree to this many r_min in position and this many radians in heading.
pub const MIN_SEGMENT_PER_RADIUS: f64 = 1e-9;

/// The kind of a planned segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// An arc turning left (counter-clockwise in the heading's sense), curvature +1/r_min.
    Left,
    /// A line.
    Straight,
    /// An arc turning right, curvature −1/r_min.
    Right,
}

/// One segment of the planned curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// The pose at the start of the segment.
    pub start: Pose<f64>,
    /// Line or arc, and which way it turns.
    pub kind: SegmentKind,
    /// The arc length \[m\], ≥ 0.
    pub length: f64,
    /// +1 when driven forwards, −1 when reversing.
    pub direction: f64,
    /// The turning radius r_min \[m\] (also stored for lines, which do not use it).
    pub radius: f64,
}

impl Segment {
    /// The signed curvature κ \[1/m\]: dθ/ds along the heading, +1/r left, −1/r right, 0 on a line.
    #[must_use]
    pub fn curvature(&self) -> f64 {
        match self.kind {
            SegmentKind::Left => 1.0 / self.radius,
            SegmentKind::Straight => 0.0,
            SegmentKind::Right => -1.0 / self.radius,
        }
    }

    /// The angle the heading turns through \[rad\], ≥ 0: length/r on an arc, 0 on a line.
    #[must_use]
    pub fn turn(&self) -> f64 {
        self.length * self.curvature().abs()
    }

    /// The pose after driving `s` metres (0 ≤ s ≤ `length`) along the segment: the exact solution
    /// of eq. (1) for v = ±1, ω = ±κ ([`Pose::advance`]).
    #[must_use]
    pub fn pose_at(&self, s: f64) -> Pose<f64> {
        let u = Command {
            v: self.direction,
            omega: self.direction * self.curvature(),
        };
        self.start.advance(u, s)
    }

    /// The pose at the end of the segment.
    #[must_use]
    pub fn end(&self) -> Pose<f64> {
        self.pose_at(self.length)
    }
}

/// A pose of a route with an optional speed \[m/s\] there (a magnitude, ≥ 0; 0 asks for a stop).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoutePose {
    /// The pose to pass.
    pub pose: Pose<f64>,
    /// The speed magnitude wanted there, if any; the planner's limits still apply.
    pub speed: Option<f64>,
}

impl RoutePose {
    /// The route pose `pose` without a speed of its own.
    #[must_use]
    pub const fn new(pose: Pose<f64>) -> Self {
        Self { pose, speed: None }
    }

    /// The same route pose with the speed magnitude `speed` \[m/s\].
    #[must_use]
    pub const fn with_speed(self, speed: f64) -> Self {
        Self {
            speed: Some(speed),
            ..self
        }
    }
}

impl From<Pose<f64>> for RoutePose {
    fn from(pose: Pose<f64>) -> Self {
        Self::new(pose)
    }
}

/// Why a route could not be planned. `index` is the 0-based number of the route pose q_index.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RouteError {
    /// A planner setting is NaN, infinite or out of range.
    #[error("planner setting {field} = {value} is out of range ({range})")]
    Setting {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A route needs a start and at least one more pose.
    #[error("a route needs at least two poses, got {count}")]
    TooFewPoses {
        /// The number of poses given.
        count: usize,
    },
    /// A coordinate of a route pose is NaN or infinite.
    #[error("route pose {index}: {field} is not finite ({value})")]
    NonFinite {
        /// The route pose.
        index: usize,
        /// `x`, `y` or `theta`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// A speed is negative, NaN or infinite.
    #[error("route pose {index}: speed must be finite and >= 0 (a magnitude), got {speed}")]
    Speed {
        /// The route pose.
        index: usize,
        /// The speed.
        speed: f64,
    },
    /// The cart is at rest at q_0 (p_1, v_1 = 0) and at q_m (arrival): a speed there other than 0
    /// cannot be met.
    #[error(
        "route pose {index}: the cart is at rest at the first and the last pose, so its speed must be 0 or unset, got {speed}"
    )]
    EndpointSpeed {
        /// The route pose (0 or m).
        index: usize,
        /// The speed.
        speed: f64,
    },
    /// Every route pose equals the first: there is nothing to drive.
    #[error("the route does not move: every pose equals the first")]
    NoMotion,
    /// The planner found no curve from q_index to q_{index+1}.
    #[error("route poses {index} to {next}: no path found", next = index + 1)]
    NoPath {
        /// The first pose of the pair.
        index: usize,
    },
    /// The route would be cut into more than [`MAX_LEGS`] legs: `max_angle` is too small for its
    /// turns (each arc is cut into pieces of at most `max_angle`).
    #[error(
        "route poses {index} to {next}: the route would be cut into more than {limit} legs; raise max_angle ({max_angle})",
        next = index + 1
    )]
    TooManyLegs {
        /// The first pose of the pair at which the count passed the limit.
        index: usize,
        /// [`MAX_LEGS`].
        limit: usize,
        /// The planner's `max_angle` \[rad\].
        max_angle: f64,
    },
    /// The planned path failed `Path::new`; proofs/route.md §1 shows this cannot happen.
    #[error("the planned path failed validation: {0}")]
    Invalid(#[from] PathError),
}

/// The most legs a route is cut into: a route that needs more (a `max_angle` far below its
/// turns) is refused before its pieces are formed, so that no setting can exhaust memory.
pub const MAX_LEGS: usize = 1_000_000;

/// Turns routes into validated paths: the minimum turning radius, the cruise speed, the gains
/// the path is validated for, and the documented defaults of the other choices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    r_min: f64,
    v_cruise: f64,
    gains: Gains<f64>,
    omega_max: Option<f64>,
    max_angle: f64,
    eps: f64,
    dwell: f64,
    min_leg_time: f64,
}

fn setting(
    field: &'static str,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<(), RouteError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(RouteError::Setting {
            field,
            value,
            range,
        })
    }
}

/// sin(x)/x, with its limit 1 at 0.
fn sinc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sin() / x }
}

/// A piece of a segment that becomes one leg: `s0..s1` of segment `seg`.
#[derive(Debug, Clone, Copy)]
struct Piece {
    seg: usize,
    s0: f64,
    s1: f64,
    /// Its end pose (the route pose itself where the piece ends one).
    end: Pose<f64>,
    /// The route pose its end is, if any.
    route_end: Option<usize>,
    /// Its arc length along the whole route at its end \[m\].
    station: f64,
}

impl Planner {
    /// A planner for the turning radius `r_min` \[m\] > 0 and the cruise speed `v_cruise` \[m/s\] > 0,
    /// validating for `gains`; no angular-rate limit, Δ_max = π/2, ε = r_min/100, a shortest leg
    /// time of 0.1 s, no stand-still at stops.
    pub fn new(r_min: f64, v_cruise: f64, gains: Gains<f64>) -> Result<Self, RouteError> {
        setting("r_min", r_min, r_min > 0.0, "> 0")?;
        setting("v_cruise", v_cruise, v_cruise > 0.0, "> 0")?;
        Ok(Self {
            r_min,
            v_cruise,
            gains,
            omega_max: None,
            max_angle: DEFAULT_MAX_ANGLE,
            eps: DEFAULT_EPS_PER_RADIUS * r_min,
            dwell: 0.0,
            min_leg_time: DEFAULT_MIN_LEG_TIME,
        })
    }

    /// The same planner with the angular-rate limit `omega_max` \[rad/s\] > 0: a leg on an arc of
    /// radius R is driven at |v| ≤ ω_max·R.
    pub fn with_omega_max(self, omega_max: f64) -> Result<Self, RouteError> {
        setting("omega_max", omega_max, omega_max > 0.0, "> 0")?;
        Ok(Self {
            omega_max: Some(omega_max),
            ..self
        })
    }

    /// The same planner for the velocity limits of `limits` (proofs/route.md §10): the cruise
    /// speed lowered to v_max, and ω_max (a leg on an arc of radius R at |v| ≤ ω_max·R) taken from
    /// the limits where they set it. The acceleration limits are not used. Give the same limits to
    /// `Sequencer::with_limits`.
    pub fn with_limits(self, limits: &Limits<f64>) -> Result<Self, RouteError> {
        let mut planner = self;
        if let Some(v_max) = limits.v_max() {
            setting("v_max", v_max, v_max > 0.0, "> 0")?;
            planner.v_cruise = planner.v_cruise.min(v_max);
        }
        match limits.omega_max() {
            Some(w) => planner.with_omega_max(w),
            None => Ok(planner),
        }
    }

    /// The same planner with the maximum arc leg angle `max_angle` \[rad\] in (0, π).
    pub fn with_max_angle(self, max_angle: f64) -> Result<Self, RouteError> {
        setting(
            "max_angle",
            max_angle,
            max_angle > 0.0 && max_angle < core::f64::consts::PI,
            "in (0, pi)",
        )?;
        Ok(Self { max_angle, ..self })
    }

    /// The same planner with the accuracy `eps` \[m\] > 0 (an upper bound: short legs get less).
    pub fn with_eps(self, eps: f64) -> Result<Self, RouteError> {
        setting("eps", eps, eps > 0.0, "> 0")?;
        Ok(Self { eps, ..self })
    }

    /// The same planner with a stand-still of `dwell` \[s\] ≥ 0 at every stop (p_1, cusps, route
    /// poses of speed 0) except the goal.
    pub fn with_stop_dwell(self, dwell: f64) -> Result<Self, RouteError> {
        setting("dwell", dwell, dwell >= 0.0, ">= 0")?;
        Ok(Self { dwell, ..self })
    }

    /// The same planner with the shortest leg time `min_leg_time` \[s\] ≥ 0 (0: none): the speeds
    /// at both ends of a leg of arc length ℓ are at most ℓ/`min_leg_time`, so that its cubic profile
    /// lasts τ_f ≥ `min_leg_time`.
    pub fn with_min_leg_time(self, min_leg_time: f64) -> Result<Self, RouteError> {
        setting("min_leg_time", min_leg_time, min_leg_time >= 0.0, ">= 0")?;
        Ok(Self {
            min_leg_time,
            ..self
        })
    }

    /// The shortest leg time \[s\].
    #[must_use]
    pub fn min_leg_time(&self) -> f64 {
        self.min_leg_time
    }

    /// r_min \[m\].
    #[must_use]
    pub fn r_min(&self) -> f64 {
        self.r_min
    }

    /// v_cruise \[m/s\].
    #[must_use]
    pub fn v_cruise(&self) -> f64 {
        self.v_cruise
    }

    /// The gains the planned paths are validated for.
    #[must_use]
    pub fn gains(&self) -> Gains<f64> {
        self.gains
    }

    /// ω_max \[rad/s\], if set.
    #[must_use]
    pub fn omega_max(&self) -> Option<f64> {
        self.omega_max
    }

    /// Δ_max \[rad\].
    #[must_use]
    pub fn max_angle(&self) -> f64 {
        self.max_angle
    }

    /// The accuracy bound ε \[m\].
    #[must_use]
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// The stand-still time at stops \[s\].
    #[must_use]
    pub fn stop_dwell(&self) -> f64 {
        self.dwell
    }

    /// c = sinc(Δ_max)/8: ε_i ≤ c times the arc length of either leg at p_i (1/(4π) for
    /// Δ_max = π/2).
    #[must_use]
    pub fn leg_fraction(&self) -> f64 {
        0.125 * sinc(self.max_angle)
    }

    /// The cap ω_max·R on |v| for a leg on `seg`, or +∞.
    fn cap(&self, seg: &Segment) -> f64 {
        match (seg.kind, self.omega_max) {
            (SegmentKind::Straight, _) | (_, None) => f64::INFINITY,
            (_, Some(w)) => w * seg.radius,
        }
    }

    /// The shortest forward-only (Dubins) route through `route`.
    ///
    /// ```
    /// use sordalen::route::Planner;
    /// use sordalen::{Gains, Pose};
    /// let planner = Planner::new(1.0, 0.5, Gains::new(2.0, 2.0)?)?;
    /// let route = planner.dubins(&[Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 2.0, 3.14159)])?;
    /// assert!((route.length() - core::f64::consts::PI).abs() < 1e-4); // a half circle
    /// assert!(route.path()?.len() >= 3); // cut into legs of at most π/2
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn dubins<P: Into<RoutePose> + Copy>(&self, route: &[P]) -> Result<Route, RouteError> {
        self.plan(route, |index, q0, q1| {
            let from = dubins_paths::f64::PosRot::from_floats(q0.x, q0.y, q0.theta);
            let to = dubins_paths::f64::PosRot::from_floats(q1.x, q1.y, q1.theta);
            let path = dubins_paths::f64::DubinsPath::shortest_from(from, to, self.r_min)
                .map_err(|_| RouteError::NoPath { index })?;
            let kinds = path.path_type.to_segment_types().map(|k| match k {
                dubins_paths::SegmentType::L => SegmentKind::Left,
                dubins_paths::SegmentType::S => SegmentKind::Straight,
                dubins_paths::SegmentType::R => SegmentKind::Right,
            });
            Ok((0..3).map(|i| (kinds[i], path.segment_length(i))).collect())
        })
    }

    /// The shortest forwards-and-reversing (Reeds–Shepp) route through `route`.
    pub fn reeds_shepp<P: Into<RoutePose> + Copy>(&self, route: &[P]) -> Result<Route, RouteError> {
        self.plan(route, |index, q0, q1| {
            let (sin, cos) = q0.theta.sin_cos();
            let (dx, dy) = (q1.x - q0.x, q1.y - q0.y);
            let x = (cos * dx + sin * dy) / self.r_min;
            let y = (cos * dy - sin * dx) / self.r_min;
            let phi = wrap_angle(q1.theta - q0.theta);
            let word = reeds_shepp::shortest(x, y, phi).ok_or(RouteError::NoPath { index })?;
            Ok((0..word.len)
                .map(|i| (word.kinds[i], word.lengths[i] * self.r_min))
                .collect())
        })
    }

    /// Checks the route, plans each pair of poses with `pair` (signed segment lengths, < 0
    /// reversing), and cuts the curve into a validated path.
    fn plan<P, F>(&self, route: &[P], pair: F) -> Result<Route, RouteError>
    where
        P: Into<RoutePose> + Copy,
        F: Fn(usize, &Pose<f64>, &Pose<f64>) -> Result<Vec<(SegmentKind, f64)>, RouteError>,
    {
        let route: Vec<RoutePose> = route.iter().map(|&p| p.into()).collect();
        self.check(&route)?;
        let m = route.len() - 1;
        let tiny = MIN_SEGMENT_PER_RADIUS * self.r_min;

        let mut segments: Vec<Segment> = Vec::new();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut station = 0.0;
        for j in 0..m {
            let (q0, q1) = (route[j].pose, route[j + 1].pose);
            if (q1.x - q0.x).hypot(q1.y - q0.y) <= tiny
                && wrap_angle(q1.theta - q0.theta).abs() <= MIN_SEGMENT_PER_RADIUS
            {
                continue;
            }
            let first_piece = pieces.len();
            let mut pose = q0;
            for (kind, signed) in pair(j, &q0, &q1)? {
                if signed == 0.0 {
                    continue;
                }
                let seg = Segment {
                    start: pose,
                    kind,
                    length: signed.abs(),
                    direction: if signed < 0.0 { -1.0 } else { 1.0 },
                    radius: self.r_min,
                };
                pose = seg.end();
                let index = segments.len();
                segments.push(seg);
                if seg.length >= tiny {
                    let count = if kind == SegmentKind::Straight {
                        1.0
                    } else {
                        // At least one piece; the ratio is ≥ 0 and never NaN (max_angle > 0 is
                        // finite), +∞ where it overflows.
                        (seg.turn() / self.max_angle).ceil().max(1.0)
                    };
                    if count + pieces.len() as f64 > MAX_LEGS as f64 {
                        return Err(RouteError::TooManyLegs {
                            index: j,
                            limit: MAX_LEGS,
                            max_angle: self.max_angle,
                        });
                    }
                    let count = count as usize; // exact: an integer ≤ MAX_LEGS
                    for p in 0..count {
                        let s0 = seg.length * p as f64 / count as f64;
                        let s1 = if p + 1 == count {
                            seg.length
                        } else {
                            seg.length * (p + 1) as f64 / count as f64
                        };
                        pieces.push(Piece {
                            seg: index,
                            s0,
                            s1,
                            end: seg.pose_at(s1),
                            route_end: None,
                            station: station + s1,
                        });
                    }
                }
                station += seg.length;
            }
            if let Some(last) = pieces[first_piece..].last_mut() {
                last.end = q1;
                last.route_end = Some(j + 1);
                last.station = station;
            }
        }
        let Some(last) = pieces.last_mut() else {
            return Err(RouteError::NoMotion);
        };
        // The goal is q_m exactly, even when the last moves were below the segment threshold.
        last.end = route[m].pose;
        last.route_end = Some(m);
        last.station = station;

        let stops = |pieces: &[Piece]| -> Vec<bool> {
            let mut stop = vec![true];
            for k in 1..pieces.len() {
                let cusp =
                    segments[pieces[k - 1].seg].direction != segments[pieces[k].seg].direction;
                let asked = pieces[k - 1]
                    .route_end
                    .is_some_and(|r| route[r].speed == Some(0.0));
                stop.push(cusp || asked);
            }
            stop.push(true); // the goal
            stop
        };
        // Cut every slow leg in two (proofs/route.md §1, §7): a leg whose speed caps at both ends
        // are below half its own cap `own` gets a waypoint at its middle, at its own cap. This
        // covers every leg between two stops: no leg starts and ends at rest, so none needs a
        // stand-still (`PathError::RestToRest`) or the law of eq. (22), whose speed γ·b1·a the
        // planner does not bound, and the cubic of a long leg between two slow waypoints (after a
        // short leg, or at a route pose with a low speed) does not crawl the whole leg.
        let own = |p: &Piece| {
            let seg = &segments[p.seg];
            self.v_cruise
                .min(self.cap(seg))
                .min((p.s1 - p.s0) / self.min_leg_time)
        };
        let stop = stops(&pieces);
        let node = |k: usize| {
            if stop[k] {
                return 0.0;
            }
            let asked = pieces[k - 1]
                .route_end
                .and_then(|r| route[r].speed)
                .unwrap_or(f64::INFINITY);
            own(&pieces[k - 1]).min(own(&pieces[k])).min(asked)
        };
        let mut cut = Vec::with_capacity(pieces.len() + 4);
        for (k, p) in pieces.iter().enumerate() {
            if node(k).max(node(k + 1)) < 0.5 * own(p) {
                let seg = &segments[p.seg];
                let mid = 0.5 * (p.s0 + p.s1);
                cut.push(Piece {
                    s1: mid,
                    end: seg.pose_at(mid),
                    route_end: None,
                    station: p.station - (p.s1 - mid),
                    ..*p
                });
                cut.push(Piece { s0: mid, ..*p });
            } else {
                cut.push(*p);
            }
        }
        let mut pieces = cut;
        // The terminal leg: the last ℓ_T = min(ℓ/2, 2·v_c/γ) of the last piece, v_c its speed cap,
        // so that the terminal law is entered at |v_{n−1}| ≈ γ|d_{n−1}|/2, δ ≈ 1/2 and λ ≈ γ/2: it
        // then converges at a rate of order γ. Entered much slower than γ|d_{n−1}| it would creep,
        // λ = γc²/δ with c = |v_{n−1}|/(γ|d_{n−1}|) (proofs/route.md §7).
        if let Some(&last) = pieces.last() {
            let seg = &segments[last.seg];
            let length = last.s1 - last.s0;
            let v_c = self.v_cruise.min(self.cap(seg));
            let l_t = (0.5 * length).min(2.0 * v_c / self.gains.gamma());
            let at = last.s1 - l_t;
            let n_pieces = pieces.len();
            pieces[n_pieces - 1] = Piece {
                s1: at,
                end: seg.pose_at(at),
                route_end: None,
                station: last.station - l_t,
                ..last
            };
            pieces.push(Piece { s0: at, ..last });
        }
        let stop = stops(&pieces);

        // Waypoints w_0 = q_0, w_{k+1} = the end of piece k; w_N is the goal.
        let n = pieces.len();
        let mut poses = Vec::with_capacity(n + 1);
        poses.push(route[0].pose);
        poses.extend(pieces.iter().map(|p| p.end));
        let gamma = self.gains.gamma();
        let fraction = self.leg_fraction();
        let len = |k: usize| pieces[k].s1 - pieces[k].s0;
        let mut waypoints = Vec::with_capacity(n);
        for k in 0..n {
            let out = &segments[pieces[k].seg];
            let x = error_frame(&poses[k], &poses[k + 1]).x_e;
            let mut eps = self.eps.min(fraction * len(k)).min(0.5 * x.abs());
            if k > 0 {
                eps = eps.min(fraction * len(k - 1));
            }
            let v = if stop[k] {
                0.0
            } else {
                let inc = &segments[pieces[k - 1].seg];
                let mut speed = self
                    .v_cruise
                    .min(self.cap(inc))
                    .min(self.cap(out))
                    .min(len(k - 1) / self.min_leg_time)
                    .min(len(k) / self.min_leg_time);
                if let Some(asked) = pieces[k - 1].route_end.and_then(|r| route[r].speed) {
                    speed = speed.min(asked);
                }
                if k + 1 == n {
                    // The terminal law starts at v_{n−1}·b1·a/d_{n−1}, and the switch onto it
                    // happens at |a| ≤ |d_{n−1}| + B·ε_{n−1} (proofs/route.md §7).
                    let d = circle::eval(&error_frame(&poses[k], &poses[n])).a.abs();
                    speed =
                        (speed / (1.0 + B1_MAX * eps / d)).min(TERMINAL_SPEED_FRACTION * gamma * d);
                }
                out.direction * speed
            };
            let dwell = if v == 0.0 { self.dwell } else { 0.0 };
            waypoints.push(Waypoint::new(poses[k], v, eps).with_dwell(dwell));
        }
        let mut stations = Vec::with_capacity(n + 1);
        stations.push(0.0);
        stations.extend(pieces.iter().map(|p| p.station));
        let cusps = pieces
            .windows(2)
            .filter(|w| segments[w[0].seg].direction != segments[w[1].seg].direction)
            .count();
        let route = Route {
            cusps,
            waypoints,
            goal: poses[n],
            gains: self.gains,
            segments,
            stations,
            length: station,
        };
        route.path()?;
        Ok(route)
    }

    fn check(&self, route: &[RoutePose]) -> Result<(), RouteError> {
        if route.len() < 2 {
            return Err(RouteError::TooFewPoses { count: route.len() });
        }
        let m = route.len() - 1;
        for (index, r) in route.iter().enumerate() {
            for (field, value) in [("x", r.pose.x), ("y", r.pose.y), ("theta", r.pose.theta)] {
                if !value.is_finite() {
                    return Err(RouteError::NonFinite {
                        index,
                        field,
                        value,
                    });
                }
            }
            if let Some(speed) = r.speed {
                if !(speed.is_finite() && speed >= 0.0) {
                    return Err(RouteError::Speed { index, speed });
                }
                if (index == 0 || index == m) && speed != 0.0 {
                    return Err(RouteError::EndpointSpeed { index, speed });
                }
            }
        }
        Ok(())
    }
}

/// A planned route: the validated waypoints p_1..p_{n−1}, the goal p_n and the gains they were
/// validated for, owned, together with the planned curve they lie on.
#[derive(Debug, Clone, PartialEq)]
pub struct Route {
    waypoints: Vec<Waypoint<f64>>,
    goal: Pose<f64>,
    gains: Gains<f64>,
    segments: Vec<Segment>,
    stations: Vec<f64>,
    length: f64,
    cusps: usize,
}

impl Route {
    /// The path through the route's waypoints, validated for the route's gains (the planner's).
    /// A planned route always validates (proofs/route.md §1); the result is that check.
    pub fn path(&self) -> Result<Path<'_, f64>, PathError> {
        Path::new(&self.waypoints, self.goal, &self.gains)
    }

    /// The path that owns the route's waypoints, for a sequencer that a struct can hold
    /// ([`OwnedSequencer`](crate::sequencer::OwnedSequencer)); validated as [`Route::path`].
    ///
    /// ```
    /// use sordalen::{Gains, OwnedSequencer, Pose, route::Planner, sequencer::Config};
    /// struct Robot {
    ///     seq: OwnedSequencer<f64>, // owns its path: no lifetime, no borrow of the route
    /// }
    /// let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0)?)?;
    /// let route = planner.dubins(&[Pose::new(0.0, 0.0, 0.0), Pose::new(2.0, 1.0, 1.5)])?;
    /// let robot = Robot { seq: OwnedSequencer::new(route.into_path()?, Config::default())? };
    /// assert_eq!(robot.seq.gains().gamma(), 2.0); // the planner's gains, carried by the path
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn into_path(self) -> Result<OwnedPath<f64>, PathError> {
        OwnedPath::new(self.waypoints, self.goal, &self.gains)
    }

    /// The waypoints p_1..p_{n−1}.
    #[must_use]
    pub fn waypoints(&self) -> &[Waypoint<f64>] {
        &self.waypoints
    }

    /// p_n, the last route pose.
    #[must_use]
    pub fn goal(&self) -> Pose<f64> {
        self.goal
    }

    /// The gains the path was validated for; the path carries them to the sequencer.
    #[must_use]
    pub fn gains(&self) -> Gains<f64> {
        self.gains
    }

    /// The planned curve, segment by segment, in driving order (zero-length segments left out).
    #[must_use]
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The arc length along the curve \[m\] at p_1..p_n: 0 at p_1, [`Route::length`] at p_n.
    #[must_use]
    pub fn stations(&self) -> &[f64] {
        &self.stations
    }

    /// The length of the planned curve \[m\]: the sum of its segments' lengths.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The number of cusps: the waypoints where the cart changes between driving forwards and
    /// reversing (each a stop, v = 0).
    #[must_use]
    pub fn cusps(&self) -> usize {
        self.cusps
    }

    /// The pose on the planned curve at arc length `s` \[m\] from its start, clamped to
    /// [0, length].
    #[must_use]
    pub fn pose_at(&self, s: f64) -> Pose<f64> {
        let mut rest = s.max(0.0);
        for seg in &self.segments {
            if rest <= seg.length {
                return seg.pose_at(rest);
            }
            rest -= seg.length;
        }
        self.segments.last().map_or(self.goal, Segment::end)
    }

    /// The waypoints, the goal and the gains, for a caller that keeps them itself.
    #[must_use]
    pub fn into_parts(self) -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
        (self.waypoints, self.goal, self.gains)
    }
}
