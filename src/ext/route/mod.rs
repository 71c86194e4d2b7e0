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
//! - speeds: |v_i| = min(v_cruise, ω_max·R and, where set ([`Planner::with_lateral_accel`]),
//!   √(a_lat·R) on an adjacent arc of radius R (r_min on Dubins and Reeds–Shepp routes, each
//!   fitted arc's own on a dense path), ℓ/T_min for either adjacent leg
//!   of arc length ℓ, the route pose's speed), T_min the shortest leg time (default 0.1 s,
//!   [`DEFAULT_MIN_LEG_TIME`]: a leg's profile lasts τ_f ≥ T_min, so a sampled controller sees it
//!   at many samples however short the planner made it), and on
//!   the terminal leg also ≤ [`TERMINAL_SPEED_FRACTION`]·γ·|d_{n−1}|, which makes the terminal
//!   condition γ > −v_{n−1}/d_{n−1} hold by construction, and divided by 1 + B·ε_{n−1}/|d_{n−1}|
//!   (B = √(1 + π²/4)), the most the terminal law's first speed can exceed v_{n−1} by when the
//!   switch onto it comes ε_{n−1} early;
//! - acceleration limits (proofs/route.md §12): where the limits given to
//!   [`Planner::with_limits`] set a_max or α_max, with a = (1 − [`ACCEL_MARGIN`])·min(a_max,
//!   α_max·R) for a leg whose arcs have radii ≥ R, the terminal speed is at most a/γ (and the
//!   terminal leg cut for it) and every other leg of arc length ℓ has
//!   |v_{k+1}² − v_k²| ≤ a·ℓ/[`CUBIC_PEAK_ACCEL`], so that its cubic profile, whose peak
//!   acceleration is (3/4)|v_{k+1}² − v_k²|/ℓ, and the terminal law, which decelerates at most
//!   γ|v_{n−1}|, stay within a on the nominal path; the speeds are only lowered;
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
//! Dense paths (a pose every few centimetres, from a grid or lattice planner) are fitted with
//! lines and arcs of radius ≥ r_min within a tolerance ([`Planner::fit`], [`fit`],
//! proofs/fit.md), and the fitted curve goes through the same cutting into legs.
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

pub mod fit;
mod planner;
pub mod reeds_shepp;
mod resolve;
mod segment;

use core::f64::consts::FRAC_PI_2;

use crate::law::Gains;
use crate::path::{OwnedPath, Path, PathError, Waypoint};
use crate::pose::Pose;

pub use fit::{
    DEFAULT_FIT_HEADING_TOLERANCE, DEFAULT_FIT_TOLERANCE, DensePose, Fit, FitReport, Fitted,
};
pub use planner::Planner;
pub use segment::{Segment, SegmentKind};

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

/// The relative margin of the acceleration caps (proofs/route.md §12): under an acceleration
/// limit a_max (and α_max), the speeds are planned for (1 − margin)·a, so that a leg's cubic
/// profile and the terminal law on the nominal path need at most 80 % of the limit.
pub const ACCEL_MARGIN: f64 = 0.2;

/// The peak acceleration of the cubic of eq. (19) per unit of |v_i² − v_{i−1}²|/ℓ: the profile
/// v(τ) = v_{i−1} + (v_i − v_{i−1})(3s² − 2s³), s = τ/τ_f, τ_f = 2ℓ/|v_{i−1} + v_i|, has
/// |v̇| ≤ 3|v_i − v_{i−1}|/(2τ_f) = (3/4)·|v_i² − v_{i−1}²|/ℓ, at s = 1/2 (proofs/route.md §12).
pub const CUBIC_PEAK_ACCEL: f64 = 0.75;

/// Segments shorter than this many r_min get no waypoint of their own; so are pose-to-pose moves
/// whose poses agree to this many r_min in position and this many radians in heading.
pub const MIN_SEGMENT_PER_RADIUS: f64 = 1e-9;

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
    /// The planned path failed `Path::new`. For the settings the planner accepts (the ranges of
    /// proofs/route.md §9, [`Planner::SCALE_MIN`] and its neighbours) proofs/route.md §1 shows
    /// this does not happen in exact arithmetic, and its round-off at the ranges' extremes is
    /// measured (◇ §1); outside them (a subnormal cruise speed or accuracy) it did, and such
    /// settings are refused with [`RouteError::Setting`].
    #[error("the planned path failed validation: {0}")]
    Invalid(#[from] PathError),
}

/// The most legs a route is cut into: a route that needs more (a `max_angle` far below its
/// turns) is refused before its pieces are formed, so that no setting can exhaust memory.
pub const MAX_LEGS: usize = 1_000_000;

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
    /// A route planned for accepted settings validates (proofs/route.md §1, §9); the result is
    /// that check.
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
