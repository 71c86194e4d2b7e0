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
//! - resolution (proofs/route.md §11): the legs are resolved for a controller rate 1/h (default
//!   [`DEFAULT_RATE`], 1 kHz, [`Planner::with_rate`]): every waypoint after p_1 gets
//!   h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2, the continuous run's step check (`sim::check_step`), so a
//!   planned route runs at that rate in both modes. Speeds are at most ε/(2h), the leg time is at
//!   least 2h/c; a route pose whose curve from the pose before it is shorter than the resolution
//!   length ℓ_res ([`Planner::resolution_length`]) is merged into that pose (into the goal at the
//!   end), and a piece shorter than ℓ_res into a neighbour driven the same way; [`Route::merges`]
//!   lists the route poses that moved, within ℓ_res (2ℓ_res where merged into the goal), and q_0,
//!   q_m stay exact. A short piece that no neighbour may take (between two cusps) stays: the
//!   speeds next to it are lowered ([`Route::slowed`]), after a braking waypoint
//!   ([`Route::brakes`]).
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

/// The default rate 1/h \[Hz\] the planner resolves its legs for: 1 kHz. At this rate every planned
/// route passes the continuous run's step check (`sim::check_step` at h = 1 ms) and runs sampled
/// (proofs/route.md §11).
pub const DEFAULT_RATE: f64 = 1000.0;

/// The relative margin of the resolution caps (proofs/route.md §11): speeds at most
/// (1 − margin)·ε_i/(2h), so that the step check, which divides, passes after its rounding.
pub const RESOLUTION_MARGIN: f64 = 1e-9;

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
    rate: f64,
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

/// A piece of the planned curve that becomes one leg: from `s0` on segment `seg` to `s1` on
/// segment `last` (the same segment unless sub-resolution pieces were merged into it).
#[derive(Debug, Clone)]
struct Piece {
    seg: usize,
    s0: f64,
    last: usize,
    s1: f64,
    /// Its arc length along the planned curve \[m\].
    len: f64,
    /// Its end pose (the route pose itself where the piece ends one).
    end: Pose<f64>,
    /// The route pose its end is, if any.
    route_end: Option<usize>,
    /// The speed asked at its end (the route poses' speeds it stands for, the least), if any.
    asked: Option<f64>,
    /// The route poses whose waypoint its end is (its own and those merged into it).
    stands: Vec<usize>,
    /// Its arc length along the whole route at its end \[m\].
    station: f64,
    /// Its speed cap ω_max·R where it holds an arc, or +∞; the least of the pieces merged into
    /// it, kept by its parts when it is cut.
    cap: f64,
    /// Whether a piece was merged into it, or into the piece it was cut from.
    merged: bool,
}

/// Where [`Planner::split`] cuts a piece.
#[derive(Debug, Clone, Copy)]
enum Cut {
    /// At its middle.
    Middle,
    /// So that the second part is its last `l` metres.
    Last(f64),
}

/// A route pose that is not a waypoint of its own: its curve was shorter than the resolution
/// length ℓ_res ([`Planner::resolution_length`]), and another waypoint stands for it
/// (proofs/route.md §11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Merge {
    /// The route pose q_index, counted from 0; never q_0 or q_m.
    pub index: usize,
    /// The waypoint p_waypoint that stands for it, counted from 1 as [`Path::pose`] counts
    /// (the goal p_n where it was merged into the goal).
    pub waypoint: usize,
    /// The distance from q_index to that waypoint \[m\].
    pub distance: f64,
    /// The heading difference |θ − θ_waypoint|, wrapped, in \[0, π\] \[rad\].
    pub heading: f64,
    /// Whether the planned curve skips q_index: its curve from the route pose before it (or, at
    /// the goal, to the goal) was shorter than ℓ_res, and the route was planned without it.
    /// Otherwise the curve passes through q_index, and a piece shorter than ℓ_res next to it was
    /// merged into a neighbour.
    pub skipped: bool,
}

impl Planner {
    /// A planner for the turning radius `r_min` \[m\] > 0 and the cruise speed `v_cruise` \[m/s\] > 0,
    /// validating for `gains`; no angular-rate limit, Δ_max = π/2, ε = r_min/100, a shortest leg
    /// time of 0.1 s, no stand-still at stops, legs resolved for a 1 kHz controller
    /// ([`DEFAULT_RATE`]).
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
            rate: DEFAULT_RATE,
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

    /// The same planner resolving its legs for the controller rate `rate` = 1/h \[Hz\] > 0 (default
    /// [`DEFAULT_RATE`], 1 kHz; proofs/route.md §11): every waypoint p_i after p_1 gets
    /// h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2, the continuous run's step check at step h; pieces shorter
    /// than [`Planner::resolution_length`] are merged into a neighbour driven the same way, and a
    /// route pose whose curve is shorter is merged into its neighbour ([`Route::merges`]).
    pub fn with_rate(self, rate: f64) -> Result<Self, RouteError> {
        setting("rate", rate, rate > 0.0, "> 0")?;
        Ok(Self { rate, ..self })
    }

    /// The rate 1/h \[Hz\] the legs are resolved for.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The period h = 1/rate \[s\].
    #[must_use]
    pub fn period(&self) -> f64 {
        1.0 / self.rate
    }

    /// The highest speed of a planned route \[m/s\]: min(v_cruise, (1 − margin)·ε/(2h)), so that
    /// h·|v| ≤ ε/2 ([`RESOLUTION_MARGIN`]).
    #[must_use]
    pub fn top_speed(&self) -> f64 {
        self.v_cruise
            .min(self.eps / (2.0 * self.period()) * (1.0 - RESOLUTION_MARGIN))
    }

    /// The shortest leg time the speeds are capped by \[s\]: max(T_min, (1 + margin)·2h/c), so
    /// that on a leg of length ℓ the end speeds are at most ℓ/T ≤ c·ℓ/(2h) ([`Planner::leg_fraction`]).
    #[must_use]
    pub fn leg_time(&self) -> f64 {
        self.min_leg_time
            .max(2.0 * self.period() / self.leg_fraction() * (1.0 + RESOLUTION_MARGIN))
    }

    /// The resolution length ℓ_res = (1 + margin)·2h·v_top/c \[m\] (v_top = [`Planner::top_speed`],
    /// c = [`Planner::leg_fraction`]): a leg at least this long has ε ≥ 2h·v_top at both its ends
    /// as far as its own length goes, so a neighbour at any speed is resolved; shorter pieces are
    /// merged (proofs/route.md §11).
    #[must_use]
    pub fn resolution_length(&self) -> f64 {
        2.0 * self.period() * self.top_speed() / self.leg_fraction() * (1.0 + RESOLUTION_MARGIN)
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
    /// reversing), merges what the controller cannot resolve at the planner's rate, and cuts the
    /// curve into a validated path.
    fn plan<P, F>(&self, route: &[P], pair: F) -> Result<Route, RouteError>
    where
        P: Into<RoutePose> + Copy,
        F: Fn(usize, &Pose<f64>, &Pose<f64>) -> Result<Vec<(SegmentKind, f64)>, RouteError>,
    {
        let route: Vec<RoutePose> = route.iter().map(|&p| p.into()).collect();
        self.check(&route)?;
        let m = route.len() - 1;
        let tiny = MIN_SEGMENT_PER_RADIUS * self.r_min;
        let is_tiny = |q0: &Pose<f64>, q1: &Pose<f64>| {
            (q1.x - q0.x).hypot(q1.y - q0.y) <= tiny
                && wrap_angle(q1.theta - q0.theta).abs() <= MIN_SEGMENT_PER_RADIUS
        };
        let v_top = self.top_speed();
        let t_leg = self.leg_time();
        let l_res = self.resolution_length();

        // The route poses driven to (proofs/route.md §11): a pose whose curve from the last kept
        // pose is shorter than ℓ_res is merged into that pose; at the goal, which stays exact,
        // the kept poses before it are merged into it instead while their curve to it is shorter
        // than ℓ_res (never q_0).
        let mut kept = vec![0usize];
        let mut absorbed: Vec<Vec<usize>> = vec![Vec::new(); m + 1];
        let length_of = |from: usize, to: usize| -> Result<f64, RouteError> {
            Ok(pair(from, &route[from].pose, &route[to].pose)?
                .iter()
                .map(|s| s.1.abs())
                .sum())
        };
        for j in 1..=m {
            let from = kept[kept.len() - 1];
            if is_tiny(&route[from].pose, &route[j].pose) || length_of(from, j)? >= l_res {
                kept.push(j);
                continue;
            }
            if j < m {
                absorbed[from].push(j);
                continue;
            }
            loop {
                let from = kept[kept.len() - 1];
                if from == 0
                    || is_tiny(&route[from].pose, &route[m].pose)
                    || length_of(from, m)? >= l_res
                {
                    break;
                }
                kept.pop();
                let moved = core::mem::take(&mut absorbed[from]);
                absorbed[m].push(from);
                absorbed[m].extend(moved);
            }
            kept.push(m);
        }
        let asked_at = |t: usize| -> Option<f64> {
            core::iter::once(t)
                .chain(absorbed[t].iter().copied())
                .filter_map(|r| route[r].speed)
                .reduce(f64::min)
        };
        let stands_at = |t: usize| -> Vec<usize> {
            core::iter::once(t)
                .chain(absorbed[t].iter().copied())
                .collect()
        };

        let mut segments: Vec<Segment> = Vec::new();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut station = 0.0;
        let mut start_stands = stands_at(0);
        for w in kept.windows(2) {
            let (j, next) = (w[0], w[1]);
            let (q0, q1) = (route[j].pose, route[next].pose);
            if is_tiny(&q0, &q1) {
                // q_next adds nothing (§5); the route poses merged into it stand where it is.
                match pieces.last_mut() {
                    Some(last) => {
                        last.stands.extend(absorbed[next].iter().copied());
                        last.asked = absorbed[next]
                            .iter()
                            .filter_map(|&r| route[r].speed)
                            .chain(last.asked)
                            .reduce(f64::min);
                    }
                    None => start_stands.extend(absorbed[next].iter().copied()),
                }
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
                            last: index,
                            s1,
                            len: s1 - s0,
                            end: seg.pose_at(s1),
                            route_end: None,
                            asked: None,
                            stands: Vec::new(),
                            station: station + s1,
                            cap: self.cap(&seg),
                            merged: false,
                        });
                    }
                }
                station += seg.length;
            }
            if let Some(last) = pieces[first_piece..].last_mut() {
                last.end = q1;
                last.route_end = Some(next);
                last.asked = asked_at(next);
                last.stands = stands_at(next);
                last.station = station;
            }
        }
        let Some(last) = pieces.last_mut() else {
            return Err(RouteError::NoMotion);
        };
        // The goal is q_m exactly, even when the last moves were below the segment threshold.
        last.end = route[m].pose;
        if last.route_end != Some(m) {
            last.stands.extend(stands_at(m));
        }
        last.route_end = Some(m);
        last.asked = asked_at(m);
        last.station = station;

        // Merge every piece shorter than ℓ_res into a neighbour driven the same way
        // (proofs/route.md §11): the waypoint between them goes, and with it the route poses it
        // stood for, which the end of the merged piece stands for instead. A merge is made only
        // where every heading along the merged piece is within π/2 of its end heading (or the
        // piece stays within one segment), so that its start lies behind its end.
        let dir = |p: &Piece| segments[p.seg].direction;
        let mut k = 0;
        while pieces.len() > 1 && k < pieces.len() {
            if pieces[k].len >= l_res {
                k += 1;
                continue;
            }
            let start = |i: usize| {
                if i == 0 {
                    route[0].pose
                } else {
                    pieces[i - 1].end
                }
            };
            // A waypoint may go only if every route pose it stands for is at it (none has moved
            // yet): so each route pose moves once, by less than ℓ_res.
            let removable = |p: &Piece| p.stands.iter().all(|&r| route[r].pose == p.end);
            let into_prev = k > 0
                && dir(&pieces[k - 1]) == dir(&pieces[k])
                && removable(&pieces[k - 1])
                && self.mergeable(&segments, &start(k - 1), &pieces[k - 1], &pieces[k]);
            let into_next = k + 1 < pieces.len()
                && dir(&pieces[k + 1]) == dir(&pieces[k])
                && removable(&pieces[k])
                && self.mergeable(&segments, &start(k), &pieces[k], &pieces[k + 1]);
            // Keep route poses where a choice is left: merging into the previous piece removes
            // the waypoint at this piece's start, merging into the next the one at its end.
            let prev = match (into_prev, into_next) {
                (false, false) => {
                    k += 1;
                    continue;
                }
                (true, false) => true,
                (false, true) => false,
                (true, true) => pieces[k - 1].stands.is_empty() || !pieces[k].stands.is_empty(),
            };
            // The removed waypoint's route poses go to the other end of this short piece.
            let (a, b) = if prev { (k - 1, k) } else { (k, k + 1) };
            let least = |x: Option<f64>, y: Option<f64>| match (x, y) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            };
            let moved = core::mem::take(&mut pieces[a].stands);
            let moved_asked = pieces[a].asked;
            if prev {
                pieces[k].stands.splice(0..0, moved);
                pieces[k].asked = least(moved_asked, pieces[k].asked);
            } else if k == 0 {
                start_stands.extend(moved); // p_1 is at rest whatever was asked
            } else {
                pieces[k - 1].stands.extend(moved);
                pieces[k - 1].asked = least(moved_asked, pieces[k - 1].asked);
            }
            let second = pieces.remove(b);
            let first = &mut pieces[a];
            *first = Piece {
                seg: first.seg,
                s0: first.s0,
                len: first.len + (second.station - second.len - first.station) + second.len,
                cap: first.cap.min(second.cap),
                merged: true,
                ..second
            };
            k = a;
        }

        let stops = |pieces: &[Piece]| -> Vec<bool> {
            let mut stop = vec![true];
            for k in 1..pieces.len() {
                let cusp = dir(&pieces[k - 1]) != dir(&pieces[k]);
                let asked = pieces[k - 1].asked == Some(0.0);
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
        let own = |p: &Piece| v_top.min(p.cap).min(p.len / t_leg);
        let stop = stops(&pieces);
        let node = |k: usize| {
            if stop[k] {
                return 0.0;
            }
            let asked = pieces[k - 1].asked.unwrap_or(f64::INFINITY);
            own(&pieces[k - 1]).min(own(&pieces[k])).min(asked)
        };
        let mut cut = Vec::with_capacity(pieces.len() + 4);
        for (k, p) in pieces.iter().enumerate() {
            if node(k).max(node(k + 1)) < 0.5 * own(p) {
                let (a, b) = self.split(&segments, p, Cut::Middle);
                cut.push(a);
                cut.push(b);
            } else {
                cut.push(p.clone());
            }
        }
        let mut pieces = cut;
        // The terminal leg: the last ℓ_T = min(ℓ/2, 2·v_c/γ) of the last piece, v_c its speed cap,
        // so that the terminal law is entered at |v_{n−1}| ≈ γ|d_{n−1}|/2, δ ≈ 1/2 and λ ≈ γ/2: it
        // then converges at a rate of order γ. Entered much slower than γ|d_{n−1}| it would creep,
        // λ = γc²/δ with c = |v_{n−1}|/(γ|d_{n−1}|) (proofs/route.md §7).
        if let Some(last) = pieces.pop() {
            let v_c = v_top.min(last.cap);
            let l_t = (0.5 * last.len).min(2.0 * v_c / self.gains.gamma());
            let (a, b) = self.split(&segments, &last, Cut::Last(l_t));
            pieces.push(a);
            pieces.push(b);
        }
        // Waypoints w_0 = q_0, w_{k+1} = the end of piece k; w_N is the goal.
        let gamma = self.gains.gamma();
        let fraction = self.leg_fraction();
        let assign = |pieces: &[Piece]| -> (Vec<Pose<f64>>, Vec<Waypoint<f64>>) {
            let stop = stops(pieces);
            let n = pieces.len();
            let mut poses = Vec::with_capacity(n + 1);
            poses.push(route[0].pose);
            poses.extend(pieces.iter().map(|p| p.end));
            let len = |k: usize| pieces[k].len;
            let mut waypoints = Vec::with_capacity(n);
            for k in 0..n {
                let x = error_frame(&poses[k], &poses[k + 1]).x_e;
                let mut eps = self.eps.min(fraction * len(k)).min(0.5 * x.abs());
                if k > 0 {
                    eps = eps.min(fraction * len(k - 1));
                }
                let v = if stop[k] {
                    0.0
                } else {
                    let mut speed = v_top
                        .min(pieces[k - 1].cap)
                        .min(pieces[k].cap)
                        .min(len(k - 1) / t_leg)
                        .min(len(k) / t_leg);
                    if let Some(asked) = pieces[k - 1].asked {
                        speed = speed.min(asked);
                    }
                    if k + 1 == n {
                        // The terminal law starts at v_{n−1}·b1·a/d_{n−1}, and the switch onto it
                        // happens at |a| ≤ |d_{n−1}| + B·ε_{n−1} (proofs/route.md §7).
                        let d = circle::eval(&error_frame(&poses[k], &poses[n])).a.abs();
                        speed = (speed / (1.0 + B1_MAX * eps / d))
                            .min(TERMINAL_SPEED_FRACTION * gamma * d);
                    }
                    dir(&pieces[k]) * speed
                };
                let dwell = if v == 0.0 { self.dwell } else { 0.0 };
                waypoints.push(Waypoint::new(poses[k], v, eps).with_dwell(dwell));
            }
            (poses, waypoints)
        };
        let (_, waypoints) = assign(&pieces);
        // Brake before a waypoint that the leg into it cannot resolve from its start speed
        // (proofs/route.md §11): h·|v_{i−1}| > ε_i/2, ε_i set by a short leg out of p_i that no
        // neighbour could take. A leg at least 2ℓ_res long gets a waypoint ℓ_res before its end,
        // on the same piece of the curve, so that only the last ℓ_res is driven at the slow speed.
        let h = self.period();
        let brake: Vec<bool> = (0..pieces.len())
            .map(|k| {
                k + 1 < pieces.len()
                    && waypoints[k].v.abs()
                        > waypoints[k + 1].eps / (2.0 * h) * (1.0 - RESOLUTION_MARGIN)
                    && pieces[k].len >= 2.0 * l_res
            })
            .collect();
        let mut brakes = Vec::new();
        if brake.contains(&true) {
            let mut braked = Vec::with_capacity(pieces.len() + 4);
            for (k, p) in pieces.iter().enumerate() {
                if brake[k] {
                    let (a, b) = self.split(&segments, p, Cut::Last(l_res));
                    braked.push(a);
                    brakes.push(braked.len() + 1); // p_i, counted from 1, at the end of `a`
                    braked.push(b);
                } else {
                    braked.push(p.clone());
                }
            }
            pieces = braked;
        }
        let (poses, mut waypoints) = assign(&pieces);
        let n = pieces.len();
        // The resolution (proofs/route.md §11): every waypoint p_i after p_1 has
        // h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2 at the planner's rate 1/h, the check of a continuous
        // run (`sim::check_step`). The caps above give it wherever no piece shorter than ℓ_res
        // is left (one that no neighbour driven the same way could take); there the speeds are
        // lowered to it.
        let mut slowed = Vec::new();
        for k in 1..n {
            let cap = waypoints[k].eps / (2.0 * self.period()) * (1.0 - RESOLUTION_MARGIN);
            for i in [k - 1, k] {
                if waypoints[i].v.abs() > cap {
                    waypoints[i].v = waypoints[i].v.signum() * cap;
                    slowed.push(i + 1);
                }
            }
        }
        slowed.sort_unstable();
        slowed.dedup();
        let skipped: Vec<usize> = absorbed.iter().flatten().copied().collect();
        let mut merges = Vec::new();
        let mut record = |stands: &[usize], waypoint: usize, at: &Pose<f64>| {
            for &r in stands {
                let q = route[r].pose;
                if !is_tiny(&q, at) {
                    merges.push(Merge {
                        index: r,
                        waypoint,
                        distance: (q.x - at.x).hypot(q.y - at.y),
                        heading: wrap_angle(q.theta - at.theta).abs(),
                        skipped: skipped.contains(&r),
                    });
                }
            }
        };
        record(&start_stands, 1, &route[0].pose);
        for (k, p) in pieces.iter().enumerate() {
            record(&p.stands, k + 2, &p.end);
        }
        merges.sort_by_key(|g| g.index);
        let merged_legs = pieces
            .iter()
            .enumerate()
            .filter(|(_, p)| p.merged)
            .map(|(k, _)| k + 2)
            .collect();
        let mut stations = Vec::with_capacity(n + 1);
        stations.push(0.0);
        stations.extend(pieces.iter().map(|p| p.station));
        let cusps = pieces
            .windows(2)
            .filter(|w| dir(&w[0]) != dir(&w[1]))
            .count();
        let route = Route {
            cusps,
            waypoints,
            goal: poses[n],
            gains: self.gains,
            segments,
            stations,
            length: station,
            merges,
            merged_legs,
            slowed,
            brakes,
            rate: self.rate,
            resolution: l_res,
        };
        route.path()?;
        Ok(route)
    }

    /// Whether `a` and the following `b`, driven the same way, may become one leg from `from` (the
    /// waypoint at `a`'s start) to `b`'s end: the merged piece turns by at most (Δ_max + π)/2 in
    /// all, and `from` lies behind that end (x < 0 in its frame when driven forwards, > 0
    /// reversing), as `Path::new` requires.
    fn mergeable(&self, segments: &[Segment], from: &Pose<f64>, a: &Piece, b: &Piece) -> bool {
        let turn: f64 = (a.seg..=b.last)
            .map(|i| {
                let seg = &segments[i];
                let s0 = if i == a.seg { a.s0 } else { 0.0 };
                let s1 = if i == b.last { b.s1 } else { seg.length };
                (s1 - s0).max(0.0) * seg.curvature().abs()
            })
            .sum();
        let x = error_frame(from, &b.end).x_e;
        turn <= 0.5 * (self.max_angle + core::f64::consts::PI)
            && x * segments[b.last].direction < 0.0
    }

    /// Splits `p` in two: at its middle, or `Cut::Last(l)` with the second part the last `l` of it.
    fn split(&self, segments: &[Segment], p: &Piece, cut: Cut) -> (Piece, Piece) {
        let (seg, s, first_len, station) = if p.seg == p.last {
            // One segment: the cut in the segment's own arc length (as before merges existed).
            let s = match cut {
                Cut::Middle => 0.5 * (p.s0 + p.s1),
                Cut::Last(l) => p.s1 - l,
            };
            let station = match cut {
                Cut::Middle => p.station - (p.s1 - s),
                Cut::Last(l) => p.station - l,
            };
            (p.seg, s, s - p.s0, station)
        } else {
            let at = match cut {
                Cut::Middle => 0.5 * p.len,
                Cut::Last(l) => p.len - l,
            };
            let (mut seg, mut s) = (p.seg, p.s0 + at);
            while seg < p.last && s > segments[seg].length {
                s -= segments[seg].length;
                seg += 1;
            }
            if seg == p.last {
                s = s.min(p.s1);
            }
            (seg, s, at, p.station - (p.len - at))
        };
        let first = Piece {
            last: seg,
            s1: s,
            len: first_len,
            end: segments[seg].pose_at(s),
            route_end: None,
            asked: None,
            stands: Vec::new(),
            station,
            ..p.clone()
        };
        let second = Piece {
            seg,
            s0: s,
            len: if p.seg == p.last {
                p.s1 - s
            } else {
                p.len - first_len
            },
            ..p.clone()
        };
        (first, second)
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
    merges: Vec<Merge>,
    merged_legs: Vec<usize>,
    slowed: Vec<usize>,
    brakes: Vec<usize>,
    rate: f64,
    resolution: f64,
}

impl Route {
    /// The path through the route's waypoints, validated for the route's gains (the planner's).
    /// A planned route always validates (proofs/route.md §1); the result is that check.
    pub fn path(&self) -> Result<Path<'_, f64>, PathError> {
        Path::new(&self.waypoints, self.goal, self.gains)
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
        OwnedPath::new(self.waypoints, self.goal, self.gains)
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

    /// The route poses that are not waypoints of their own, in order of their index, with the
    /// waypoint that stands for each and how far it is (proofs/route.md §11). Empty where no piece
    /// and no route pose was below the resolution length: then every route pose the cart drives
    /// to is a waypoint with its exact pose. Route poses within [`MIN_SEGMENT_PER_RADIUS`] of
    /// their predecessor (which add nothing, §5) are not listed.
    #[must_use]
    pub fn merges(&self) -> &[Merge] {
        &self.merges
    }

    /// The legs i (into p_i, counted as [`Path::leg`] counts) that a piece shorter than the
    /// resolution length was merged into, or that were cut from such a leg: their start can have
    /// a heading mismatch, and they keep the least speed cap of the merged piece
    /// (proofs/route.md §11).
    #[must_use]
    pub fn merged_legs(&self) -> &[usize] {
        &self.merged_legs
    }

    /// The waypoints p_i (counted from 1) whose speed the resolution cap h·|v| ≤ ε/2 of a
    /// neighbour lowered below the caps of proofs/route.md §7: only next to a piece shorter than
    /// the resolution length that no neighbour could take (proofs/route.md §11).
    #[must_use]
    pub fn slowed(&self) -> &[usize] {
        &self.slowed
    }

    /// The rate 1/h \[Hz\] the route's legs were resolved for ([`Planner::with_rate`]).
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The resolution length ℓ_res \[m\] of the planner ([`Planner::resolution_length`]).
    #[must_use]
    pub fn resolution_length(&self) -> f64 {
        self.resolution
    }

    /// The braking waypoints p_i (counted from 1): each ℓ_res before the end of a leg that could
    /// not resolve that end from its start speed, on the same piece of the curve, at a speed the
    /// resolution cap lowered (proofs/route.md §11).
    #[must_use]
    pub fn brakes(&self) -> &[usize] {
        &self.brakes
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
