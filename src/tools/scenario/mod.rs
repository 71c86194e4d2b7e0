//! Scenario files: the gains, a start pose, the waypoints p_1..p_n of Section III (or one pose for
//! the point stabilisation of Section II) and the simulation settings, in TOML.
//!
//! ```toml
//! [gains]
//! gamma = 2.0          # γ > 0 \[1/s\]
//! k = 2.0              # k > 0 \[1/s\]
//! lambda_start = 1.0   # λ of eq. (22) \[1/s\], optional, default 1.0
//! overrun = 1.0        # ℑ of eq. (21) \[s\], optional, default 1.0
//! profile_from = "switch"  # or "waypoint": eq. (20) as printed; optional
//! terminal = "cruise"  # or "eq24": the printed terminal law; optional
//! stop_speed = 1e-4    # \[m/s\], a stop before a stand-still or a reversal; optional
//! speed_scale = "path" # or "off", or a speed \[m/s\] > 0: the cap on |v| (profiles.md §10); optional
//! [start]
//! pose = [0.9, 0.9, 0.5]          # x \[m\], y \[m\], θ \[rad\]
//! [[waypoints]]
//! pose = [1.0, 1.0, 1.5707963267948966]
//! velocity = 0.0                  # v_i \[m/s\]
//! accuracy = 0.001                # ε_i \[m\]
//! dwell = 0.0                     # stand-still T_i \[s\], optional
//! [[waypoints]]                   # the last one, p_n, has a pose only
//! pose = [1.0, 2.0, 1.5707963267948966]
//! [arrival]                       # optional: the arrival tolerances at p_n
//! distance = 1.5e-8               # \[m\] > 0, default √ε; raised to the floor at p_n's coordinates
//! heading = 1.5e-8                # \[rad\] > 0, default √ε
//! window = 0.0                    # \[s\] >= 0, default 0: decide on the mean over this time
//! [limits]                       # optional: actuator limits (proofs/limits.md), each optional
//! v_max = 0.3                     # |v| <= v_max \[m/s\] > 0
//! omega_max = 0.5                 # |omega| <= omega_max \[rad/s\] > 0
//! accel_max = 0.5                 # |dv| <= accel_max*h \[m/s^2\] > 0, sampled mode only
//! alpha_max = 2.0                 # |d omega| <= alpha_max*h \[rad/s^2\] > 0, sampled mode only
//! [simulation]
//! duration = 40.0                 # \[s\]
//! mode = "continuous"             # or "sampled"
//! step = 0.001                    # RK4 step or sampling period \[s\]
//! ```
//!
//! Instead of `[[waypoints]]`, a file may give a route, planned at load by [`Planner`](crate::route::Planner)
//! ([`Scenario::route`]); `[start]` is then optional (default q_0), and the planner takes the
//! velocity limits of `[limits]` (cruise at most v_max, ω_max by default):
//!
//! ```toml
//! [planner]
//! kind = "dubins"                  # or "reeds_shepp"
//! radius = 1.0                     # r_min \[m\]
//! cruise = 0.5                     # v_cruise \[m/s\]
//! # omega_max, max_angle, accuracy, dwell, min_leg_time: optional, as `Planner::with_*`
//! # rate: the controller rate [Hz] the legs are resolved for (`Planner::with_rate`); optional,
//! #   default 1/[simulation].step, so that the route runs at the file's own step
//! #   (`route::DEFAULT_RATE` = 1000 for the shipped 1 ms)
//! [[route]]                        # q_0 (route poses are counted from 0)
//! pose = [0.0, 0.0, 0.0]
//! [[route]]                        # q_1
//! pose = [4.0, 2.0, 1.5707963267948966]
//! velocity = 0.3                   # optional: the speed to pass it at \[m/s\] >= 0
//! [[route]]                        # q_2, the goal
//! pose = [1.0, 4.0, 3.141592653589793]
//! ```
//!
//! Or a file may give a dense path, a pose every few centimetres as a global planner gives it, in
//! a pose file, fitted at load with lines and arcs by [`Planner::fit`](crate::route::Planner::fit)
//! ([`Scenario::dense`]); the `[planner]` table is then of kind `"fit"`, with the settings above
//! and `lateral_accel` (`Planner::with_lateral_accel`, optional, also for the other kinds), and
//! `[start]` defaults to the fitted path's first waypoint:
//!
//! ```toml
//! [planner]
//! kind = "fit"
//! radius = 0.3                     # the fitted arcs' radius is at least this [m]
//! cruise = 0.3
//! [dense]
//! file = "dense/room.csv"          # relative to the scenario file's directory
//! format = "csv"                   # or "json"; optional, by default from the extension
//! tolerance = 0.04                 # [m] > 0, optional, default route::DEFAULT_FIT_TOLERANCE
//! heading_tolerance = 0.5          # [rad] in (0, π/2), optional
//! ```
//!
//! The pose file is CSV `x,y[,theta]` or JSON shaped like a `nav_msgs/Path` message (the module
//! `poses.rs`, [`PoseFormat`]). A relative `file` needs the scenario's directory:
//! [`Scenario::from_file`] and [`Scenario::from_toml_in`] know it, [`Scenario::from_toml`] does
//! not and refuses one.
//!
//! A file with exactly one `[[waypoints]]` entry (a pose only) is point stabilisation to that pose
//! with the law of Section II ([`sim::run_point`]). Sampled runs may add measurement noise:
//! `noise = { seed = 1, position = 0.001, heading = 0.001 }` under `[simulation]`.
//!
//! An optional `[robustness]` table describes a Monte Carlo sweep over plant imperfections for
//! the `robustness` module ([`Sweep`], proofs/robustness.md).
//!
//! Validation is complete at [`Scenario::from_toml`] (which ends with [`Scenario::validate`]):
//! unknown fields, missing fields, wrong types, NaN and infinities, out-of-range values, steps the
//! simulator cannot resolve, derived quantities that overflow, and every
//! [`PathError`](crate::path::PathError) are
//! reported as a [`ScenarioError`] whose message starts with the field at fault; what only the
//! run can show (a trajectory that leaves the bounds of the proofs) [`Scenario::run`] reports: `gains.k`, `start.pose.theta`,
//! `waypoints[3].velocity`, `simulation.step`. Waypoints are counted from 1, as p_i in the paper
//! and in [`PathError`](crate::path::PathError).
//!
//! The module's files, one job each: `mod.rs` (the [`Scenario`] type, its accessors and
//! [`Scenario::run`]), `error.rs` ([`ScenarioError`] and the fields it names), `toml.rs` (the
//! reader, [`Scenario::from_toml`]), `fields.rs` (typed access to a TOML table, with the field
//! names of errors), `names.rs` (the names of the enums in the file, read and written from one
//! table each), `sweep.rs` (the `[robustness]` table's reader), `emit.rs`
//! ([`Scenario::to_waypoints_toml`]), `poses.rs` (the pose files of `[dense]`), `summary.rs` ([`Summary`], the run's `summary.json`), `checks.rs` ([`Scenario::validate`],
//! [`Scenario::warnings`], [`Scenario::within_bounds`] and the range checks) and `bounds.rs`
//! ([`Scenario::bounds`], the derived bounds that the checks use and `check` prints).

mod bounds;
mod checks;
mod emit;
mod error;
mod fields;
mod names;
mod poses;
mod summary;
mod sweep;
mod toml;

pub use bounds::{Bounds, LegBounds, ProfileBounds};
pub use checks::{
    A_BOUND_ATOL, A_BOUND_RTOL, ALPHA_BOUND_TOL, MAX_TURN_PER_STEP, RK4_STABILITY, alpha_grid_tol,
    speed_scale_factor,
};
pub use error::ScenarioError;
pub use names::mode_key;
pub use poses::{PoseFile, PoseFormat, QUATERNION_NORM_TOL, yaw};
pub use summary::{LimitsSummary, Summary, limit_activity, pose_error};

use crate::circle;
use crate::frame::error_frame;
use crate::law::{Gains, PointLaw};
use crate::limits::Limits;
use crate::path::{Path, Waypoint};
use crate::pose::Pose;
use crate::route::{Fit, FitReport, Route};
use crate::sequencer::{Config, Sequencer};
use crate::sim::{self, Outcome, Settings};
use crate::sweep::Sweep;
use error::path_error;

type Result<T> = core::result::Result<T, ScenarioError>;

/// The most integration steps or samples a scenario may ask for (duration / step); each is
/// recorded, so this bounds the memory of a run (about 64 bytes a sample) and of its outputs.
pub const MAX_STEPS: f64 = 2.0e6;

/// Step counts are compared with [`MAX_STEPS`] with this relative tolerance, so that
/// `duration = 0.2`, `step = 1e-7` (whose quotient rounds to 2000000.0000000002) is 2·10⁶ steps.
pub const STEP_COUNT_RTOL: f64 = sim::STEP_COUNT_RTOL;

/// The most `[[waypoints]]` entries a scenario may have (the path p_1..p_n, n ≤ 10⁵).
pub const MAX_WAYPOINTS: usize = 100_000;

/// The longest scenario text accepted, in bytes (16 MiB): parsing takes memory linear in the
/// text, about 40 bytes per byte of a waypoint list, so this bounds it by about 700 MB.
pub const MAX_TEXT_BYTES: usize = 16 << 20;

/// The largest |x| and |y| of a pose in a scenario, in metres. Beyond it differences of
/// coordinates may saturate, and the path cannot be drawn (`plot` draws up to ±1e12).
pub const MAX_COORDINATE: f64 = 1.0e12;

/// What a scenario drives the cart to.
#[derive(Debug, Clone, PartialEq)]
enum Target {
    /// Point stabilisation to one pose (Section II).
    Point(Pose<f64>),
    /// A path p_1..p_n (Section III): p_1..p_{n−1} with their speeds and accuracies, and p_n.
    Path {
        waypoints: Vec<Waypoint<f64>>,
        goal: Pose<f64>,
    },
}

/// A validated scenario: building its path, its sequencer and running it cannot fail.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    gains: Gains<f64>,
    config: Config<f64>,
    start: Pose<f64>,
    target: Target,
    settings: Settings,
    limits: Limits<f64>,
    /// The planned route of a `[[route]]` scenario, or the fitted route of a `[dense]` one,
    /// whose waypoints are the path's.
    route: Option<Route>,
    /// The dense path of a `[dense]` scenario: its input poses and what the fit did.
    dense: Option<Dense>,
    /// The `[robustness]` sweep, if the file has one.
    robustness: Option<Sweep>,
}

/// The dense path of a `[dense]` scenario: the pose file, its poses, the fit's settings and what
/// the fit did ([`Planner::fit`](crate::route::Planner::fit)).
#[derive(Debug, Clone, PartialEq)]
pub struct Dense {
    /// The pose file as `dense.file` names it (relative to the scenario file's directory).
    pub file: String,
    /// The input poses, and where each was read.
    pub input: PoseFile,
    /// The fit's tolerances.
    pub fit: Fit,
    /// What the fit did: pieces, max deviation, cusps, duplicates, derived headings.
    pub report: FitReport,
}

impl core::str::FromStr for Scenario {
    type Err = ScenarioError;

    fn from_str(text: &str) -> Result<Self> {
        Self::from_toml(text)
    }
}

impl Scenario {
    /// The planned route of a `[[route]]` scenario, or the fitted route of a `[dense]` one
    /// (`None` for `[[waypoints]]`).
    #[must_use]
    pub fn route(&self) -> Option<&Route> {
        self.route.as_ref()
    }

    /// The dense path of a `[dense]` scenario, its input poses and its fit (`None` otherwise).
    #[must_use]
    pub fn dense(&self) -> Option<&Dense> {
        self.dense.as_ref()
    }

    /// The planned curve of a `[[route]]` scenario sampled for drawing: each arc every
    /// [`CURVE_SAMPLE_TURN`] rad of turn or less, each line at its ends; empty without a route.
    #[must_use]
    pub fn planned_curve(&self) -> Vec<Pose<f64>> {
        let Some(route) = &self.route else {
            return Vec::new();
        };
        let mut curve = Vec::new();
        for seg in route.segments() {
            if curve.is_empty() {
                curve.push(seg.start);
            }
            // At least one step; the ratio is finite and >= 0.
            let steps = (seg.turn() / CURVE_SAMPLE_TURN).ceil().max(1.0) as usize;
            for i in 1..=steps {
                curve.push(seg.pose_at(seg.length * i as f64 / steps as f64));
            }
        }
        curve
    }

    /// The `[robustness]` sweep of the file (proofs/robustness.md), `None` if it has none.
    #[must_use]
    pub fn robustness(&self) -> Option<&Sweep> {
        self.robustness.as_ref()
    }

    /// The plain inputs of a sweep of the file, as [`crate::robustness`] takes them (its
    /// waypoints, goal, start, gains, configuration, limits and simulated time).
    #[cfg(feature = "robustness")]
    #[must_use]
    pub fn sweep_plan(&self) -> crate::robustness::Plan<'_> {
        crate::robustness::Plan {
            waypoints: self.waypoints(),
            goal: self.goal(),
            start: self.start(),
            gains: self.gains(),
            config: self.config(),
            limits: self.limits(),
            duration: self.settings().duration,
        }
    }

    /// The gains γ, k.
    #[must_use]
    pub fn gains(&self) -> Gains<f64> {
        self.gains
    }

    /// The sequencer configuration: λ of eq. (22), ℑ of eq. (21), default arrival tolerances.
    #[must_use]
    pub fn config(&self) -> Config<f64> {
        self.config
    }

    /// The start pose q(0).
    #[must_use]
    pub fn start(&self) -> Pose<f64> {
        self.start
    }

    /// The simulation settings.
    #[must_use]
    pub fn settings(&self) -> Settings {
        self.settings
    }

    /// The actuator limits of the `[limits]` table ([`Limits::none`] without it).
    #[must_use]
    pub fn limits(&self) -> Limits<f64> {
        self.limits
    }

    /// Whether this is point stabilisation (one `[[waypoints]]` entry, Section II).
    #[must_use]
    pub fn is_point(&self) -> bool {
        matches!(self.target, Target::Point(_))
    }

    /// The last pose p_n: the goal of the path, or the reference of point stabilisation.
    #[must_use]
    pub fn goal(&self) -> Pose<f64> {
        match &self.target {
            Target::Point(goal) | Target::Path { goal, .. } => *goal,
        }
    }

    /// The waypoints p_1..p_{n−1} with their speeds and accuracies (empty for a point).
    #[must_use]
    pub fn waypoints(&self) -> &[Waypoint<f64>] {
        match &self.target {
            Target::Point(_) => &[],
            Target::Path { waypoints, .. } => waypoints,
        }
    }

    /// The poses p_1..p_n of the file, in order.
    #[must_use]
    pub fn poses(&self) -> Vec<Pose<f64>> {
        let mut poses: Vec<Pose<f64>> = self.waypoints().iter().map(|w| w.pose).collect();
        poses.push(self.goal());
        poses
    }

    /// The validated path, `None` for point stabilisation.
    #[must_use]
    pub fn path(&self) -> Option<Path<'_, f64>> {
        match &self.target {
            Target::Point(_) => None,
            // Validated in `from_toml`: `ok()` drops nothing.
            Target::Path { waypoints, goal } => Path::new(waypoints, *goal, self.gains).ok(),
        }
    }

    /// The arc length a of the start pose about p_1 (the first point of attraction), eq. (7).
    #[must_use]
    pub fn start_arc_length(&self) -> f64 {
        let first = self.poses()[0];
        circle::eval(&error_frame(&self.start, &first)).a
    }

    /// Runs the scenario: the sequencer along the path ([`sim::run_path`]), or the point law
    /// ([`sim::run_point`]).
    pub fn run(&self) -> Result<Outcome> {
        let sim_error = |error| ScenarioError::Sim { error };
        match &self.target {
            Target::Point(goal) => PointLaw::new(self.gains, *goal)
                .with_limits(self.limits)
                .with_arrival(self.config.arrival_distance, self.config.arrival_heading)
                .map_err(|e| sim_error(e.into()))
                .and_then(|law| sim::run_point(law, self.start, &self.settings).map_err(sim_error)),
            Target::Path { waypoints, goal } => {
                let path = Path::new(waypoints, *goal, self.gains)
                    .map_err(|e| path_error(e, waypoints.len() + 1))?;
                let seq = Sequencer::new(path, self.config)
                    .map_err(|error| ScenarioError::Config { error })?
                    .with_limits(self.limits);
                sim::run_path(seq, self.start, &self.settings).map_err(sim_error)
            }
        }
        .and_then(|outcome| self.within_bounds(&outcome).map(|()| outcome))
    }
}

/// The largest turn between two samples of [`Scenario::planned_curve`] on an arc \[rad\] (1°).
pub const CURVE_SAMPLE_TURN: f64 = core::f64::consts::PI / 180.0;
