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
//! Instead of `[[waypoints]]`, a file may give a route, planned at load by [`Planner`]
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
//! A file with exactly one `[[waypoints]]` entry (a pose only) is point stabilisation to that pose
//! with the law of Section II ([`sim::run_point`]). Sampled runs may add measurement noise:
//! `noise = { seed = 1, position = 0.001, heading = 0.001 }` under `[simulation]`.
//!
//! An optional `[robustness]` table describes a Monte Carlo sweep over plant imperfections for
//! the `robustness` module ([`Sweep`], proofs/robustness.md).
//!
//! Validation is complete at [`Scenario::from_toml`] (which ends with [`Scenario::validate`]):
//! unknown fields, missing fields, wrong types, NaN and infinities, out-of-range values, steps the
//! simulator cannot resolve, derived quantities that overflow, and every [`PathError`] are
//! reported as a [`ScenarioError`] whose message starts with the field at fault; what only the
//! run can show (a trajectory that leaves the bounds of the proofs) [`Scenario::run`] reports: `gains.k`, `start.pose.theta`,
//! `waypoints[3].velocity`, `simulation.step`. Waypoints are counted from 1, as p_i in the paper
//! and in [`PathError`].

use crate::circle;
use crate::frame::error_frame;
use crate::law::{Gains, GainsError, PointLaw};
use crate::limits::Limits;
use crate::path::{Path, PathError, Waypoint};
use crate::pose::{Pose, wrap_angle};
use crate::route::{Planner, Route, RouteError, RoutePose};
use crate::sequencer::{
    Config, ConfigError, Phase, ProfileFrom, Sequencer, SpeedScale, TerminalLaw,
};
use crate::sim::{self, Mode, Noise, Outcome, Settings, SimError};
use crate::sweep::{
    Axis, MAX_CELLS, MAX_LATENCY, MAX_RANGE_STEPS, MAX_RUNS, MAX_RUNS_PER_CELL, StartSpread, Sweep,
};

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

/// Why a scenario was rejected. Every message starts with the field at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not TOML.
    #[error("line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line of the error.
        line: usize,
        /// 1-based column (in characters) of the error.
        column: usize,
        /// The parser's message, on one line.
        message: String,
    },
    /// A required field is absent.
    #[error("{field}: missing (required)")]
    Missing {
        /// The field, e.g. `waypoints[2].accuracy`.
        field: String,
    },
    /// A field the schema does not have.
    #[error("{field}: unknown field (expected one of: {expected})")]
    Unknown {
        /// The field, e.g. `gains.gama`.
        field: String,
        /// The fields allowed where it was found.
        expected: &'static str,
    },
    /// A field of the wrong TOML type.
    #[error("{field}: expected {expected}, found {found}")]
    Type {
        /// The field.
        field: String,
        /// What the schema wants there.
        expected: &'static str,
        /// The TOML type found.
        found: &'static str,
    },
    /// A number is NaN or infinite (TOML allows `nan` and `inf`).
    #[error("{field}: {value:?} is not a finite number")]
    NonFinite {
        /// The field, e.g. `waypoints[3].velocity` or `start.pose.theta`.
        field: String,
        /// The value.
        value: f64,
    },
    /// A number outside its range.
    #[error("{field}: {value:?} is out of range ({range})")]
    OutOfRange {
        /// The field.
        field: String,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A string field with a value the schema does not have.
    #[error("{field}: {value:?} is not one of {expected}")]
    Choice {
        /// The field.
        field: String,
        /// The value.
        value: String,
        /// The allowed values.
        expected: &'static str,
    },
    /// The last waypoint p_n carries a field other than its pose.
    #[error("{field}: the last waypoint (p_{index}, the goal) has a pose only")]
    PoseOnly {
        /// The field, e.g. `waypoints[6].velocity`.
        field: String,
        /// n.
        index: usize,
    },
    /// There is no `[[waypoints]]` entry.
    #[error("waypoints: at least one [[waypoints]] entry is needed")]
    NoWaypoints,
    /// The run would take more than [`MAX_STEPS`] steps.
    #[error("simulation.step: duration / step = {steps:?} steps exceeds the limit of {limit:?}")]
    TooManySteps {
        /// duration / step.
        steps: f64,
        /// [`MAX_STEPS`].
        limit: f64,
    },
    /// Noise needs the sampled mode.
    #[error("simulation.noise: measurement noise needs mode = \"sampled\"")]
    NoiseNeedsSampled,
    /// An acceleration limit needs the sampled mode: in continuous time the command has no
    /// previous sample to be limited against ([`SimError::AccelerationNeedsSampled`]).
    #[error("{field}: an acceleration limit needs mode = \"sampled\"")]
    AccelerationNeedsSampled {
        /// `limits.accel_max` or `limits.alpha_max`.
        field: &'static str,
    },
    /// A gain was rejected by [`Gains::new`].
    #[error("{field}: {error}")]
    Gains {
        /// `gains.gamma` or `gains.k`.
        field: &'static str,
        /// The gains error.
        error: GainsError,
    },
    /// The path was rejected by [`Path::new`].
    #[error("{field}: {error}")]
    Path {
        /// The waypoint, or its field, at fault: `waypoints[i]` for a leg (its end point),
        /// `waypoints[i].accuracy` and so on for a waypoint's own value.
        field: String,
        /// The path error, whose message names the waypoint and the leg.
        error: PathError,
    },
    /// The `[[route]]` could not be planned by [`Planner`], or a `[planner]` setting was rejected.
    #[error("{field}: {error}")]
    Route {
        /// The route pose or planner setting at fault: `route[2].pose`, `route[1].velocity`,
        /// `planner.radius`, or `route` for the route as a whole.
        field: String,
        /// The planner's error, whose message names the route pose (counted from 0, q_0..q_m).
        error: RouteError,
    },
    /// The file gives both `[[waypoints]]` and `[[route]]`, or a `[planner]` without a route, or a
    /// route without a planner.
    #[error("{field}: {message}")]
    RouteOrWaypoints {
        /// `route`, `planner` or `waypoints`.
        field: &'static str,
        /// What is wrong, in words.
        message: &'static str,
    },
    /// The sequencer configuration was rejected by [`Sequencer::new`].
    #[error("gains: {error}")]
    Config {
        /// The configuration error.
        error: ConfigError,
    },
    /// The simulator rejected the settings.
    #[error("simulation: {error}")]
    Sim {
        /// The simulator's error.
        error: SimError,
    },
    /// The text is longer than [`MAX_TEXT_BYTES`].
    #[error("the scenario is {bytes} bytes long, more than the limit of {limit} bytes")]
    TooLong {
        /// The length of the text.
        bytes: usize,
        /// [`MAX_TEXT_BYTES`].
        limit: usize,
    },
    /// More than [`MAX_WAYPOINTS`] `[[waypoints]]` entries.
    #[error("waypoints: {count} entries exceed the limit of {limit}")]
    TooManyWaypoints {
        /// The number of entries.
        count: usize,
        /// [`MAX_WAYPOINTS`].
        limit: usize,
    },
    /// A quantity derived from the file (τ_f, δ, λ, an input bound) is not finite or not in its
    /// range: the numbers of the file are too extreme to be used together.
    #[error("{field}: the derived {quantity} = {value:?} is not {range}")]
    Derived {
        /// The field the quantity comes from, e.g. `waypoints[2]` for leg 2.
        field: String,
        /// The quantity, e.g. `tau_f of leg 2`.
        quantity: String,
        /// Its value.
        value: f64,
        /// What it must be, in words.
        range: &'static str,
    },
    /// The sampled loop provably cannot converge at this period (proofs/convergence.md §5):
    /// γh ≥ 2 or kh ≥ 2.
    #[error(
        "simulation.step: the sampled loop cannot converge at period {period:?} s: {gain} h = {product:?} >= 2 (proofs/convergence.md §5); the period must be < {limit:?} s"
    )]
    SampledDiverges {
        /// The sampling period h \[s\].
        period: f64,
        /// `gamma` or `k`.
        gain: &'static str,
        /// The product of that gain and h.
        product: f64,
        /// 2 / gain \[s\].
        limit: f64,
    },
    /// The continuous run left a bound that the proofs give for the closed loop: the RK4
    /// integration is unstable or inaccurate at this step (proofs/simulator.md §8).
    #[error(
        "simulation.step: the continuous run left the bounds of the proofs at t = {t:?} s ({what}); RK4 at step {step:?} s is not stable or not accurate here; on the linear part of the closed loop it is stable only for step <= {stable_step:?} s"
    )]
    LeftBounds {
        /// The time of the first sample outside the bounds \[s\].
        t: f64,
        /// Which bound, with the values.
        what: String,
        /// The RK4 step \[s\].
        step: f64,
        /// [`RK4_STABILITY`] / max(γ(1 + π²/4), k) \[s\].
        stable_step: f64,
    },
    /// The continuous step cannot follow the fastest turn of the feedback law: RK4 needs
    /// step·(γ√(1 + π²/4)π + kπ) ≤ [`MAX_TURN_PER_STEP`].
    #[error(
        "simulation.step: step {step:?} s is too coarse for the gains: the law turns at up to gamma*sqrt(1+pi^2/4)*pi + k*pi = {omega:?} rad/s, and RK4 needs step <= {limit:?} s ({MAX_TURN_PER_STEP} rad a step) to follow it (or use the sampled mode)"
    )]
    TurnTooFast {
        /// The RK4 step \[s\].
        step: f64,
        /// The bound on |ω| of the feedback phases \[rad/s\].
        omega: f64,
        /// [`MAX_TURN_PER_STEP`] / omega \[s\].
        limit: f64,
    },
    /// The run cannot be drawn.
    #[error("simulation: the run cannot be drawn: {what}")]
    Undrawable {
        /// The figure and the plotter's reason.
        what: String,
    },
}

type Result<T> = core::result::Result<T, ScenarioError>;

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

/// The `[planner]` table, read before the gains it validates for are known.
#[derive(Debug, Clone, Copy)]
struct PlannerFields {
    reeds_shepp: bool,
    radius: f64,
    cruise: f64,
    omega_max: Option<f64>,
    max_angle: Option<f64>,
    accuracy: Option<f64>,
    dwell: Option<f64>,
    min_leg_time: Option<f64>,
    rate: Option<f64>,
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
    /// The planned route of a `[[route]]` scenario, whose waypoints are the path's.
    route: Option<Route>,
    /// The `[robustness]` sweep, if the file has one.
    robustness: Option<Sweep>,
}

impl core::str::FromStr for Scenario {
    type Err = ScenarioError;

    fn from_str(text: &str) -> Result<Self> {
        Self::from_toml(text)
    }
}

impl Scenario {
    /// Parses and validates the TOML text of a scenario.
    ///
    /// ```
    /// use sordalen::scenario::Scenario;
    /// let text = r#"
    ///     gains = { gamma = 1.35, k = 4.60 }
    ///     start = { pose = [0.0, 1.0, 1.5707963267948966] }
    ///     waypoints = [{ pose = [0.0, 0.0, 0.0] }]
    ///     simulation = { duration = 30.0, mode = "continuous", step = 0.001 }
    /// "#;
    /// let scenario = Scenario::from_toml(text)?;
    /// assert!(scenario.is_point());
    /// assert!(scenario.run()?.arrival_time.is_some());
    /// let bad = text.replace("k = 4.60", "k = nan");
    /// assert!(Scenario::from_toml(&bad).unwrap_err().to_string().starts_with("gains.k: "));
    /// # Ok::<(), sordalen::scenario::ScenarioError>(())
    /// ```
    pub fn from_toml(text: &str) -> Result<Self> {
        if text.len() > MAX_TEXT_BYTES {
            return Err(ScenarioError::TooLong {
                bytes: text.len(),
                limit: MAX_TEXT_BYTES,
            });
        }
        let root: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| syntax(text, &e))?;
        let root = Fields {
            name: String::new(),
            table: &root,
        };
        root.deny_unknown(
            &[
                "gains",
                "start",
                "waypoints",
                "simulation",
                "arrival",
                "limits",
                "robustness",
                "route",
                "planner",
            ],
            ROOT_FIELDS,
        )?;

        let g = root.table("gains")?;
        g.deny_unknown(
            &[
                "gamma",
                "k",
                "lambda_start",
                "overrun",
                "profile_from",
                "terminal",
                "stop_speed",
                "speed_scale",
            ],
            GAINS_FIELDS,
        )?;
        let gamma = g.number("gamma")?;
        let k = g.number("k")?;
        let lambda_start = g.optional_number("lambda_start")?.unwrap_or(1.0);
        let overrun = g.optional_number("overrun")?.unwrap_or(1.0);
        let defaults = Config::<f64>::default();
        let profile_from = match g.optional_string("profile_from")? {
            None => defaults.profile_from,
            Some("switch") => ProfileFrom::Switch,
            Some("waypoint") => ProfileFrom::Waypoint,
            Some(other) => {
                return Err(ScenarioError::Choice {
                    field: g.field("profile_from"),
                    value: other.to_owned(),
                    expected: "\"switch\", \"waypoint\"",
                });
            }
        };
        let terminal = match g.optional_string("terminal")? {
            None => defaults.terminal,
            Some("cruise") => TerminalLaw::Cruise,
            Some("eq24") => TerminalLaw::Eq24,
            Some(other) => {
                return Err(ScenarioError::Choice {
                    field: g.field("terminal"),
                    value: other.to_owned(),
                    expected: "\"cruise\", \"eq24\"",
                });
            }
        };
        let stop_speed = g
            .optional_number("stop_speed")?
            .unwrap_or(defaults.stop_speed);
        let speed_scale = g.speed_scale("speed_scale", defaults.speed_scale)?;

        let has_route = root.table.contains_key("route");
        let start = if has_route && !root.table.contains_key("start") {
            None
        } else {
            let s = root.table("start")?;
            s.deny_unknown(&["pose"], START_FIELDS)?;
            Some(s.pose("pose")?)
        };

        let (route_poses, planner_fields) = Self::route_fields(&root)?;
        let entries = if has_route {
            Vec::new()
        } else {
            root.array_of_tables("waypoints")?
        };
        let n = entries.len();
        if n == 0 && !has_route {
            return Err(ScenarioError::NoWaypoints);
        }
        if n > MAX_WAYPOINTS {
            return Err(ScenarioError::TooManyWaypoints {
                count: n,
                limit: MAX_WAYPOINTS,
            });
        }
        let mut waypoints = Vec::with_capacity(n.saturating_sub(1));
        let mut goal = Pose::default();
        for (j, w) in entries.iter().enumerate() {
            let index = j + 1;
            w.deny_unknown(&["pose", "velocity", "accuracy", "dwell"], WAYPOINT_FIELDS)?;
            let pose = w.pose("pose")?;
            if index == n {
                for key in ["velocity", "accuracy", "dwell"] {
                    if w.table.contains_key(key) {
                        return Err(ScenarioError::PoseOnly {
                            field: w.field(key),
                            index,
                        });
                    }
                }
                goal = pose;
            } else {
                let v = w.number("velocity")?;
                let eps = w.number("accuracy")?;
                let dwell = w.optional_number("dwell")?.unwrap_or(0.0);
                waypoints.push(Waypoint::new(pose, v, eps).with_dwell(dwell));
            }
        }

        let sim = root.table("simulation")?;
        sim.deny_unknown(&["duration", "mode", "step", "noise"], SIMULATION_FIELDS)?;
        let duration = sim.number("duration")?;
        let mode = sim.string("mode")?;
        let step = sim.number("step")?;
        let noise = match sim.optional_table("noise")? {
            None => None,
            Some(t) => {
                t.deny_unknown(&["seed", "position", "heading"], NOISE_FIELDS)?;
                Some(Noise {
                    seed: t.seed("seed")?,
                    position: t.number("position")?,
                    heading: t.number("heading")?,
                })
            }
        };

        // Ranges, in the order of the file.
        let gains = Gains::new(gamma, k).map_err(|error| ScenarioError::Gains {
            field: match error {
                GainsError::Gamma { .. } => "gains.gamma",
                GainsError::K { .. } => "gains.k",
            },
            error,
        })?;
        range(
            g.field("lambda_start"),
            lambda_start,
            lambda_start > 0.0,
            "> 0",
        )?;
        range(g.field("overrun"), overrun, overrun >= 0.0, ">= 0")?;
        range(g.field("stop_speed"), stop_speed, stop_speed >= 0.0, ">= 0")?;
        let (mut arrival_distance, mut arrival_heading, mut arrival_window) = (
            defaults.arrival_distance,
            defaults.arrival_heading,
            defaults.arrival_window,
        );
        if let Some(a) = root.optional_table("arrival")? {
            a.deny_unknown(&["distance", "heading", "window"], ARRIVAL_FIELDS)?;
            if let Some(w) = a.optional_number("window")? {
                range(a.field("window"), w, w.is_finite() && w >= 0.0, ">= 0")?;
                arrival_window = w;
            }
            if let Some(d) = a.optional_number("distance")? {
                range(a.field("distance"), d, d > 0.0, "> 0")?;
                arrival_distance = d;
            }
            if let Some(h) = a.optional_number("heading")? {
                range(a.field("heading"), h, h > 0.0, "> 0")?;
                arrival_heading = h;
            }
        }
        let mut limits = Limits::none();
        if let Some(l) = root.optional_table("limits")? {
            l.deny_unknown(&LIMITS_KEYS, LIMITS_FIELDS)?;
            for key in LIMITS_KEYS {
                let Some(x) = l.optional_number(key)? else {
                    continue;
                };
                range(l.field(key), x, x > 0.0, "> 0")?;
                let set = match key {
                    "v_max" => Limits::with_v_max,
                    "omega_max" => Limits::with_omega_max,
                    "accel_max" => Limits::with_accel_max,
                    _ => Limits::with_alpha_max,
                };
                // Finite and > 0, so `set` cannot fail; its error is mapped all the same.
                limits = set(limits, x).map_err(|_| ScenarioError::OutOfRange {
                    field: l.field(key),
                    value: x,
                    range: "> 0",
                })?;
            }
        }
        let config = Config {
            lambda_start,
            overrun,
            profile_from,
            terminal,
            stop_speed,
            speed_scale,
            arrival_distance,
            arrival_heading,
            arrival_window,
        };
        let route = match planner_fields {
            Some(fields) => Some(Self::plan(&route_poses, fields, gains, &limits, step)?),
            None => None,
        };
        let target = if let Some(route) = &route {
            Target::Path {
                waypoints: route.waypoints().to_vec(),
                goal: route.goal(),
            }
        } else if waypoints.is_empty() {
            // The point law decides arrival on one sample: it has no window (proofs/noise.md §2).
            if arrival_window != 0.0 {
                return Err(ScenarioError::OutOfRange {
                    field: "arrival.window".to_owned(),
                    value: arrival_window,
                    range: "0 for a point target",
                });
            }
            Target::Point(goal)
        } else {
            Path::new(&waypoints, goal, gains).map_err(|e| path_error(e, n))?;
            Target::Path { waypoints, goal }
        };
        // A route scenario starts at the route's first pose unless `[start]` says otherwise.
        let start = start.unwrap_or_else(|| route_poses[0].pose);
        range(sim.field("duration"), duration, duration > 0.0, "> 0")?;
        let mode = match mode {
            "continuous" => Mode::Continuous { step },
            "sampled" => Mode::Sampled { period: step },
            other => {
                return Err(ScenarioError::Choice {
                    field: sim.field("mode"),
                    value: other.to_owned(),
                    expected: "\"continuous\", \"sampled\"",
                });
            }
        };
        range(sim.field("step"), step, step > 0.0, "> 0")?;
        let steps = duration / step;
        if steps > MAX_STEPS * (1.0 + STEP_COUNT_RTOL) {
            return Err(ScenarioError::TooManySteps {
                steps,
                limit: MAX_STEPS,
            });
        }
        if let Some(noise) = noise {
            if matches!(mode, Mode::Continuous { .. }) {
                return Err(ScenarioError::NoiseNeedsSampled);
            }
            let p = noise.position;
            let h = noise.heading;
            range(sim.field("noise.position"), p, p >= 0.0, ">= 0")?;
            range(sim.field("noise.heading"), h, h >= 0.0, ">= 0")?;
        }
        let scenario = Self {
            gains,
            config,
            start,
            target,
            settings: Settings {
                duration,
                mode,
                noise,
            },
            limits,
            route,
            robustness: None,
        };
        if let Some(path) = scenario.path() {
            Sequencer::new(path, config).map_err(|error| ScenarioError::Config { error })?;
        }
        scenario.validate()?;
        let robustness = root
            .optional_table("robustness")?
            .map(|t| Sweep::parse(&t, &scenario))
            .transpose()?;
        Ok(Self {
            robustness,
            ..scenario
        })
    }

    /// Reads the `[[route]]` poses and the `[planner]` table, if the file has them: both or
    /// neither, and never together with `[[waypoints]]`.
    fn route_fields(root: &Fields<'_>) -> Result<(Vec<RoutePose>, Option<PlannerFields>)> {
        let has_route = root.table.contains_key("route");
        let has_planner = root.table.contains_key("planner");
        if !has_route {
            if has_planner {
                return Err(ScenarioError::RouteOrWaypoints {
                    field: "planner",
                    message: "a [planner] table needs [[route]] poses",
                });
            }
            return Ok((Vec::new(), None));
        }
        if root.table.contains_key("waypoints") {
            return Err(ScenarioError::RouteOrWaypoints {
                field: "waypoints",
                message: "give either [[waypoints]] or [[route]] with a [planner], not both",
            });
        }
        // Route poses are counted from 0, as q_0..q_m of proofs/route.md and in `RouteError`.
        let entries = root.array_of_tables_from("route", 0)?;
        if entries.len() > MAX_WAYPOINTS {
            return Err(ScenarioError::TooManyWaypoints {
                count: entries.len(),
                limit: MAX_WAYPOINTS,
            });
        }
        let mut poses = Vec::with_capacity(entries.len());
        for r in &entries {
            r.deny_unknown(&["pose", "velocity"], ROUTE_FIELDS)?;
            let mut q = RoutePose::new(r.pose("pose")?);
            if let Some(v) = r.optional_number("velocity")? {
                q = q.with_speed(v);
            }
            poses.push(q);
        }
        if poses.len() < 2 {
            return Err(ScenarioError::Route {
                field: "route".to_owned(),
                error: RouteError::TooFewPoses { count: poses.len() },
            });
        }
        if !has_planner {
            return Err(ScenarioError::Missing {
                field: "planner".to_owned(),
            });
        }
        let p = root.table("planner")?;
        p.deny_unknown(&PLANNER_KEYS, PLANNER_FIELDS)?;
        let reeds_shepp = match p.string("kind")? {
            "dubins" => false,
            "reeds_shepp" => true,
            other => {
                return Err(ScenarioError::Choice {
                    field: p.field("kind"),
                    value: other.to_owned(),
                    expected: "\"dubins\", \"reeds_shepp\"",
                });
            }
        };
        let fields = PlannerFields {
            reeds_shepp,
            radius: p.number("radius")?,
            cruise: p.number("cruise")?,
            omega_max: p.optional_number("omega_max")?,
            max_angle: p.optional_number("max_angle")?,
            accuracy: p.optional_number("accuracy")?,
            dwell: p.optional_number("dwell")?,
            min_leg_time: p.optional_number("min_leg_time")?,
            rate: p.optional_number("rate")?,
        };
        Ok((poses, Some(fields)))
    }

    /// Plans the route with the planner of `fields` for `gains` and the velocity limits of
    /// `[limits]` (`Planner::with_limits`: the cruise speed lowered to v_max, ω_max from the
    /// limits); the table's `omega_max`, if given, replaces the limits' ω_max for planning. The
    /// legs are resolved for the table's `rate`, by default 1/`step` of `[simulation]` (a step
    /// that is not finite and > 0 is refused later, and plans at `route::DEFAULT_RATE`).
    fn plan(
        route: &[RoutePose],
        fields: PlannerFields,
        gains: Gains<f64>,
        limits: &Limits<f64>,
        step: f64,
    ) -> Result<Route> {
        let err = |error: RouteError| ScenarioError::Route {
            field: route_field(&error),
            error,
        };
        let mut planner = Planner::new(fields.radius, fields.cruise, gains)
            .and_then(|p| p.with_limits(limits))
            .map_err(err)?;
        if let Some(w) = fields.omega_max {
            planner = planner.with_omega_max(w).map_err(err)?;
        }
        if let Some(a) = fields.max_angle {
            planner = planner.with_max_angle(a).map_err(err)?;
        }
        if let Some(e) = fields.accuracy {
            planner = planner.with_eps(e).map_err(err)?;
        }
        if let Some(t) = fields.dwell {
            planner = planner.with_stop_dwell(t).map_err(err)?;
        }
        if let Some(t) = fields.min_leg_time {
            planner = planner.with_min_leg_time(t).map_err(err)?;
        }
        let from_step =
            (step.is_finite() && step > 0.0 && (1.0 / step).is_finite()).then(|| 1.0 / step);
        if let Some(f) = fields.rate.or(from_step) {
            planner = planner.with_rate(f).map_err(err)?;
        }
        if fields.reeds_shepp {
            planner.reeds_shepp(route)
        } else {
            planner.dubins(route)
        }
        .map_err(err)
    }

    /// The scenario as a TOML text with `[[waypoints]]` in place of a route: the planned
    /// waypoints, the goal, and every other table as loaded (numbers in Rust's shortest
    /// round-trip form, so the text reads back bit for bit), without the `[robustness]` table.
    /// `Scenario::from_toml` of the text gives the same gains, configuration, start, waypoints,
    /// goal, settings and limits (proofs/cli.md §10). For a point scenario the one entry is the
    /// target.
    #[must_use]
    pub fn to_waypoints_toml(&self) -> String {
        use core::fmt::Write as _;
        let mut t = String::new();
        let c = &self.config;
        let _ = writeln!(t, "[gains]");
        let _ = writeln!(t, "gamma = {:?}", self.gains.gamma());
        let _ = writeln!(t, "k = {:?}", self.gains.k());
        let _ = writeln!(t, "lambda_start = {:?}", c.lambda_start);
        let _ = writeln!(t, "overrun = {:?}", c.overrun);
        let profile = match c.profile_from {
            ProfileFrom::Switch => "switch",
            ProfileFrom::Waypoint => "waypoint",
        };
        let terminal = match c.terminal {
            TerminalLaw::Cruise => "cruise",
            TerminalLaw::Eq24 => "eq24",
        };
        let _ = writeln!(t, "profile_from = \"{profile}\"");
        let _ = writeln!(t, "terminal = \"{terminal}\"");
        let _ = writeln!(t, "stop_speed = {:?}", c.stop_speed);
        // The default, "path", is left out, as the file without the key reads it.
        match c.speed_scale {
            SpeedScale::Path => {}
            SpeedScale::Off => {
                let _ = writeln!(t, "speed_scale = \"off\"");
            }
            SpeedScale::Fixed(v) => {
                let _ = writeln!(t, "speed_scale = {v:?}");
            }
        }
        let _ = writeln!(t, "\n[arrival]");
        let _ = writeln!(t, "distance = {:?}", c.arrival_distance);
        let _ = writeln!(t, "heading = {:?}", c.arrival_heading);
        if c.arrival_window != 0.0 {
            let _ = writeln!(t, "window = {:?}", c.arrival_window);
        }
        let pose = |p: &Pose<f64>| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.theta);
        let _ = writeln!(t, "\n[start]\npose = {}", pose(&self.start));
        for (i, w) in self.waypoints().iter().enumerate() {
            let _ = writeln!(t, "\n[[waypoints]] # p_{}", i + 1);
            let _ = writeln!(t, "pose = {}", pose(&w.pose));
            let _ = writeln!(t, "velocity = {:?}", w.v);
            let _ = writeln!(t, "accuracy = {:?}", w.eps);
            if w.dwell != 0.0 {
                let _ = writeln!(t, "dwell = {:?}", w.dwell);
            }
        }
        let _ = writeln!(
            t,
            "\n[[waypoints]] # p_{}, the goal\npose = {}",
            self.waypoints().len() + 1,
            pose(&self.goal())
        );
        if !self.limits.is_none() {
            let _ = writeln!(t, "\n[limits]");
            for (key, value) in [
                ("v_max", self.limits.v_max()),
                ("omega_max", self.limits.omega_max()),
                ("accel_max", self.limits.accel_max()),
                ("alpha_max", self.limits.alpha_max()),
            ] {
                if let Some(x) = value {
                    let _ = writeln!(t, "{key} = {x:?}");
                }
            }
        }
        let (mode, step) = match self.settings.mode {
            Mode::Continuous { step } => ("continuous", step),
            Mode::Sampled { period } => ("sampled", period),
        };
        let _ = writeln!(t, "\n[simulation]");
        let _ = writeln!(t, "duration = {:?}", self.settings.duration);
        let _ = writeln!(t, "mode = \"{mode}\"");
        let _ = writeln!(t, "step = {step:?}");
        if let Some(n) = self.settings.noise {
            let _ = writeln!(
                t,
                "noise = {{ seed = {}, position = {:?}, heading = {:?} }}",
                n.seed, n.position, n.heading
            );
        }
        t
    }

    /// The planned route of a `[[route]]` scenario (`None` for `[[waypoints]]`).
    #[must_use]
    pub fn route(&self) -> Option<&Route> {
        self.route.as_ref()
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

/// The real stability limit of classical RK4: its amplification factor
/// 1 + z + z²/2 + z³/6 + z⁴/24 has modulus ≤ 1 on the negative real axis exactly for
/// z ∈ [−2.7853, 0].
pub const RK4_STABILITY: f64 = 2.785_293_563_405_282;

/// The most the feedback law may turn the cart in one continuous RK4 step \[rad\]: the step must
/// satisfy step·(γ√(1 + π²/4)π + kπ) ≤ this (a named requirement, proofs/simulator.md §8).
/// Measured on the Fig. 4 start (point scenario, h = 1 ms) against h = 0.1 ms: at γ = 20
/// (0.13 rad a step) the arrival time agrees to 0.2 %, at γ = 50 (0.31 rad) it is 49 % late, at
/// γ = 300 (1.8 rad) 9 times late, though every one of those runs stays inside the bounds that
/// [`Scenario::run`] checks. It also keeps RK4 inside its linear stability interval
/// ([`RK4_STABILITY`]): γ(1 + π²/4)h ≤ 0.2·√(1 + π²/4)/π < 0.12, kh ≤ 0.2/π.
pub const MAX_TURN_PER_STEP: f64 = 0.2;

/// |α| may exceed |α(t₀)|e^{−k(t − t₀)} along a continuous run by this much \[rad\], plus γπh for
/// a step h, before the run counts as having left the bounds of proofs/closed-loop.md §2. RK4
/// reproduces the decay to ≤ 1.2e-11 rad on Fig. 4 (proofs/simulator.md §7). A step that
/// straddles 𝒟 moves the cart off the true trajectory by up to h·γπρ/6 (proofs/simulator.md,
/// Assumptions), which turns θ_d = 2ψ by up to about 2·(γπh/6) < γπh; the fixed part covers
/// coarse steps that are still stable, and is far below what an unstable step produces (|α|
/// grows by a factor ≥ 1.01 a step, and reaches π).
pub const ALPHA_BOUND_TOL: f64 = 1e-3;

/// |a| may grow along a feedback phase (where d|a|/dt = −γ f b1²|a| ≤ 0, proofs/closed-loop.md
/// §1) by this fraction of its value at the start of the phase before the run counts as having
/// left the bounds. A step that straddles 𝒟 moves the cart by up to h·|Δv|/6 off the true
/// trajectory, |Δv| ≤ γπρ (proofs/simulator.md, Assumptions), a fraction γπh/6 < 0.42 of ρ ≤ |a|
/// wherever RK4 is stable on the linear part (γ(1 + π²/4)h ≤ 2.79).
pub const A_BOUND_RTOL: f64 = 0.5;

/// The absolute part of the |a| margin \[m\], for phases that start at |a| ≈ 0.
pub const A_BOUND_ATOL: f64 = 1e-6;

/// The part of the |α| margin of [`Scenario::within_bounds`] that the float grid of the recorded
/// pose `q` takes, at the distance `rho` \[m\] from the point of attraction p_I \[rad\]
/// (proofs/simulator.md §8, proofs/coordinates.md §3). The simulator runs in a local frame and
/// translates each pose back, which rounds each coordinate by at most ulp(M)/2 ≤ ε·M/2,
/// M = max(|x|, |y|); the difference to p_I (exact where Sterbenz applies, else rounded by at
/// most ε·ρ/2 per coordinate) is then off by δ ≤ ε(M + ρ)/√2. θ_d = 2φ, φ the polar angle of the
/// offset about p_I, whose gradient is 1/ρ: α moves by at most 2δ/(ρ − δ). +∞ (no bound) for
/// ρ ≤ 2δ. Near the origin it is O(ε) and below the rounding of the rest of α.
#[must_use]
pub fn alpha_grid_tol(q: &Pose<f64>, rho: f64) -> f64 {
    let m = q.x.abs().max(q.y.abs());
    let delta = f64::EPSILON * (m + rho) / core::f64::consts::SQRT_2;
    if rho > 2.0 * delta {
        2.0 * delta / (rho - delta)
    } else {
        f64::INFINITY
    }
}

/// The factor s ∈ \[0, 1\] by which the speed scale (proofs/profiles.md §10) slowed the decay of α
/// under the recorded command `u` at the circle map `z`, given the heading gain `k` and the limits'
/// time scale `scale` ([`sim::Sample::scale`]): s = (b2·v + ω)/(−kα·scale), since α̇ = b2·v + ω
/// (circle-map.md §4), the feedback family's ω = −b2·v − kα gives α̇ = −kα, and the speed scale
/// multiplies v and ω by one factor (§10 (b): α̇ = −s·kα). It is 1 up to rounding wherever no
/// speed scale acts; clamped to \[0, 1\], so that the bound of [`Scenario::within_bounds`] is
/// never tighter than e^{−kσ} and never looser than |α| non-increasing; 1 where α·scale = 0 (no
/// decay is asked there). Used in continuous mode only, where the limits keep the curvature.
#[must_use]
pub fn speed_scale_factor(
    z: &circle::CircleMap<f64>,
    u: &crate::pose::Command<f64>,
    k: f64,
    scale: f64,
) -> f64 {
    let nominal = -k * z.alpha * scale;
    if nominal == 0.0 {
        return 1.0;
    }
    let s = (z.b2 * u.v + u.omega) / nominal;
    if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) }
}

/// √(1 + π²/4): the bound on |b1| (proofs/circle-map.md §2).
fn b1_bound() -> f64 {
    (1.0 + core::f64::consts::PI * core::f64::consts::PI / 4.0).sqrt()
}

impl Scenario {
    /// Everything that [`Scenario::run`] and the drawing of its outcome could reject, checked
    /// from the file alone (proofs/cli.md §1, §8): the simulator's settings, the continuous
    /// step against every ε-neighbourhood ([`sim::check_step`]) and against the fastest turn of
    /// the law ([`MAX_TURN_PER_STEP`]), the sampled period against the
    /// limits beyond which the loop cannot converge, and every derived quantity (τ_f, δ, λ, d and
    /// the input bounds that `check` prints) finite and in range. [`Scenario::from_toml`] calls it.
    pub fn validate(&self) -> Result<()> {
        let sim_error = |error| ScenarioError::Sim { error };
        self.settings.validate().map_err(sim_error)?;
        if matches!(self.settings.mode, Mode::Continuous { .. }) {
            let field = if self.limits.accel_max().is_some() {
                Some("limits.accel_max")
            } else if self.limits.alpha_max().is_some() {
                Some("limits.alpha_max")
            } else {
                None
            };
            if let Some(field) = field {
                return Err(ScenarioError::AccelerationNeedsSampled { field });
            }
        }
        if let Some(path) = self.path() {
            sim::check_step(&path, &self.settings).map_err(sim_error)?;
        }
        let (gamma, k) = (self.gains.gamma(), self.gains.k());
        if let Mode::Sampled { period } = self.settings.mode {
            for (gain, value) in [("gamma", gamma), ("k", k)] {
                let product = value * period;
                if product >= 2.0 {
                    return Err(ScenarioError::SampledDiverges {
                        period,
                        gain,
                        product,
                        limit: 2.0 / value,
                    });
                }
            }
        }
        let derived = |field: String, quantity: String, value: f64, ok: bool, range| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(ScenarioError::Derived {
                    field,
                    quantity,
                    value,
                    range,
                })
            }
        };
        let pi = core::f64::consts::PI;
        let c = b1_bound();
        let a0 = self.start_arc_length();
        derived(
            "start.pose".into(),
            "arc length a(0)".into(),
            a0,
            true,
            "finite",
        )?;
        derived(
            "gains.gamma, start.pose".into(),
            "bound gamma*sqrt(1+pi^2/4)*|a(0)| on |v|".into(),
            gamma * c * a0.abs(),
            true,
            "finite",
        )?;
        let omega_feedback = gamma * c * pi + k * pi;
        derived(
            "gains".into(),
            "bound gamma*sqrt(1+pi^2/4)*pi + k*pi on |omega|".into(),
            omega_feedback,
            true,
            "finite",
        )?;
        if let Mode::Continuous { step } = self.settings.mode {
            let limit = MAX_TURN_PER_STEP / omega_feedback;
            if step > limit {
                return Err(ScenarioError::TurnTooFast {
                    step,
                    omega: omega_feedback,
                    limit,
                });
            }
        }
        let Some(path) = self.path() else {
            return Ok(());
        };
        for i in 2..=path.len() {
            let Some(leg) = path.leg(i) else {
                continue;
            };
            let field = format!("waypoints[{i}]");
            derived(
                field.clone(),
                format!("d_{} of leg {i}", i - 1),
                leg.d,
                true,
                "finite",
            )?;
            derived(
                field.clone(),
                format!("feedback bound on |v| of leg {i}"),
                gamma * c * leg.d.abs(),
                true,
                "finite",
            )?;
            match leg.profile {
                crate::path::Profile::Cubic { tau_f } => {
                    derived(
                        field.clone(),
                        format!("tau_f of leg {i}"),
                        tau_f,
                        tau_f > 0.0,
                        "finite and > 0",
                    )?;
                    let v_max = leg.v_prev.abs().max(leg.v_next.abs());
                    let omega = pi * v_max / leg.eps + k * pi;
                    derived(
                        format!("{field}.accuracy"),
                        format!("profile bound pi*max|v|/eps + k*pi on |omega| of leg {i}"),
                        omega,
                        true,
                        "finite",
                    )?;
                }
                crate::path::Profile::Terminal { delta, lambda } => {
                    derived(
                        field.clone(),
                        format!("delta of leg {i}"),
                        delta,
                        delta > 0.0 && delta < 1.0,
                        "in (0, 1)",
                    )?;
                    derived(
                        field.clone(),
                        format!("lambda of leg {i}"),
                        lambda,
                        lambda > 0.0,
                        "finite and > 0",
                    )?;
                }
                // The live profiles of the sequencer's default rules are fitted at run time;
                // `Path::leg` gives the printed ones only.
                crate::path::Profile::Approach
                | crate::path::Profile::TerminalFromRest
                | crate::path::Profile::Cubics { .. }
                | crate::path::Profile::Cruise { .. } => {}
            }
        }
        Ok(())
    }

    /// The warnings of a valid scenario (proofs/simulator.md §8): a sampling period beyond the
    /// chosen h_max = 1/(2 max(γ(1 + π²/4), k)) of proofs/convergence.md §5 (measured, not
    /// proved, to suffice below it), where convergence is not claimed (but often seen: the
    /// corridor arrives at h = 0.2 s).
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Mode::Sampled { period } = self.settings.mode {
            let (gamma, k) = (self.gains.gamma(), self.gains.k());
            let c2 = b1_bound() * b1_bound();
            let h_max = 1.0 / (2.0 * (gamma * c2).max(k));
            if period > h_max {
                out.push(format!(
                    "simulation.step: the sampling period {period:?} s exceeds \
                     h_max = 1/(2 max(gamma*(1+pi^2/4), k)) = {h_max:?} s, below which \
                     convergence is measured, not proved (proofs/convergence.md §5)"
                ));
            }
        }
        out
    }

    /// The pose p_I of index I (the reference for point stabilisation).
    fn attraction(&self, index: usize) -> Pose<f64> {
        match &self.target {
            Target::Point(goal) => *goal,
            Target::Path { waypoints, goal } => waypoints
                .get(index.wrapping_sub(1))
                .map_or(*goal, |w| w.pose),
        }
    }

    /// Whether a run stayed inside the bounds that the proofs give for it (proofs/simulator.md
    /// §8). Every sample must be finite. In continuous mode, while the point of attraction p_I
    /// stays the same and the cart is not aligning, |α| ≤ |α(σ₀)|e^{−k∫s dσ} + tol (with the
    /// float grid of the recorded poses, [`alpha_grid_tol`], at both samples) in the
    /// controller's clock σ ([`sim::Sample::clock`], t without limits; closed-loop.md §2: α̇ = −kα
    /// in every phase, and under limits dα/dσ = −kα, proofs/limits.md), where s ∈ \[0, 1\] is the
    /// factor of the speed scale (proofs/profiles.md §10 (b): v and ω scaled by s, α̇ = −s·kα),
    /// read off each recorded command as [`speed_scale_factor`] and taken at the smaller of its
    /// values at the two ends of each step; and on each phase of the feedback family
    /// (eqs. (14), (21), (22), (24); and a stand-still, v = 0) |a| does not grow beyond its
    /// value at the start of the phase by more than the margin (closed-loop.md §1:
    /// d|a|/dt = −γ f b1²|a| ≤ 0). The sampled mode is the exact zero-order hold, whose runs are
    /// what a robot would do; only finiteness is asked there.
    ///
    /// [`Scenario::run`] calls it on its outcome; it is public so that an outcome of the simulator
    /// run by other means can be checked against this scenario's bounds.
    pub fn within_bounds(&self, outcome: &Outcome) -> Result<()> {
        let step = match self.settings.mode {
            Mode::Continuous { step } => Some(step),
            Mode::Sampled { .. } => None,
        };
        let k = self.gains.k();
        let alpha_tol =
            ALPHA_BOUND_TOL + self.gains.gamma() * core::f64::consts::PI * step.unwrap_or(0.0);
        let stable_step = RK4_STABILITY / (self.gains.gamma() * b1_bound() * b1_bound()).max(k);
        let left = |t: f64, what: String| ScenarioError::LeftBounds {
            t,
            what,
            step: step.unwrap_or(0.0),
            stable_step,
        };
        // (index, σ0, |α(σ0)|) and (index, phase, |a(t0)|) of the current stretch.
        let mut alpha0: Option<(usize, f64, f64)> = None;
        let mut grid0 = 0.0;
        // k∫s dσ over the stretch so far, and s and σ at its last sample (proofs/profiles.md
        // §10 (b)).
        let (mut decay, mut s_last, mut clock_last) = (0.0, 1.0, 0.0);
        let mut a0: Option<(usize, Phase, f64)> = None;
        for s in &outcome.samples {
            let q = &s.pose;
            let u = &s.command;
            if ![s.t, q.x, q.y, q.theta, u.v, u.omega]
                .iter()
                .all(|x| x.is_finite())
            {
                return Err(ScenarioError::LeftBounds {
                    t: s.t,
                    what: "a sample is not finite".into(),
                    step: step.unwrap_or(0.0),
                    stable_step,
                });
            }
            // From here on every value is finite: circle::eval of a finite pose is finite.
            if step.is_none() {
                continue;
            }
            if matches!(s.phase, Phase::Align | Phase::Arrived) {
                alpha0 = None;
                a0 = None;
                continue;
            }
            let q_e = error_frame(q, &self.attraction(s.index));
            let z = circle::eval(&q_e);
            let (a, alpha) = (z.a.abs(), z.alpha.abs());
            // The float grid of the recorded pose, at this sample and at the stretch's first.
            let grid = alpha_grid_tol(q, q_e.x_e.hypot(q_e.y_e));
            let s_now = speed_scale_factor(&z, u, k, s.scale);
            match alpha0 {
                Some((i, t0, al0)) if i == s.index => {
                    decay += k * (s.clock - clock_last) * s_now.min(s_last);
                    let bound = (al0 + grid0) * (-decay).exp() + alpha_tol + grid;
                    if alpha > bound {
                        return Err(left(
                            s.t,
                            format!(
                                "|alpha| about p_{i} is {alpha:?} rad, above \
                                 |alpha(clock {t0:?} s)|*exp(-k*int s dclock) + tol = \
                                 {bound:?} rad, k*int s dclock = {decay:?} (s the speed \
                                 scale's factor)"
                            ),
                        ));
                    }
                }
                _ => {
                    alpha0 = Some((s.index, s.clock, alpha));
                    grid0 = grid;
                    decay = 0.0;
                }
            }
            (s_last, clock_last) = (s_now, s.clock);
            if matches!(s.phase, Phase::Transit | Phase::Overrun) {
                a0 = None;
                continue;
            }
            match a0 {
                Some((i, phase, a_start)) if i == s.index && phase == s.phase => {
                    let bound = a_start * (1.0 + A_BOUND_RTOL) + A_BOUND_ATOL;
                    if a > bound {
                        return Err(left(
                            s.t,
                            format!(
                                "|a| about p_{i} grew to {a:?} m from {a_start:?} m on a \
                                 {phase:?} phase, where it cannot grow"
                            ),
                        ));
                    }
                }
                _ => a0 = Some((s.index, s.phase, a)),
            }
        }
        Ok(())
    }
}

const ROOT_FIELDS: &str =
    "gains, start, waypoints, route, planner, simulation, arrival, limits, robustness";
const ROUTE_FIELDS: &str = "pose, velocity";
const PLANNER_KEYS: [&str; 9] = [
    "kind",
    "radius",
    "cruise",
    "omega_max",
    "max_angle",
    "accuracy",
    "dwell",
    "min_leg_time",
    "rate",
];
const PLANNER_FIELDS: &str =
    "kind, radius, cruise, omega_max, max_angle, accuracy, dwell, min_leg_time, rate";

/// The largest turn between two samples of [`Scenario::planned_curve`] on an arc \[rad\] (1°).
pub const CURVE_SAMPLE_TURN: f64 = core::f64::consts::PI / 180.0;

/// The field of a [`RouteError`]: the route pose (counted from 0, q_0..q_m) or its field, the
/// `[planner]` setting, or `route` for the route as a whole.
fn route_field(error: &RouteError) -> String {
    match *error {
        RouteError::Setting { field, .. } => format!(
            "planner.{}",
            match field {
                "r_min" => "radius",
                "v_cruise" => "cruise",
                "eps" => "accuracy",
                "v_max" => return "limits.v_max".to_owned(),
                other => other,
            }
        ),
        RouteError::NonFinite { index, field, .. } => format!("route[{index}].pose.{field}"),
        RouteError::Speed { index, .. } | RouteError::EndpointSpeed { index, .. } => {
            format!("route[{index}].velocity")
        }
        RouteError::NoPath { index } => format!("route[{}].pose", index + 1),
        RouteError::TooManyLegs { .. } => "planner.max_angle".to_owned(),
        RouteError::TooFewPoses { .. } | RouteError::NoMotion | RouteError::Invalid(_) => {
            "route".to_owned()
        }
    }
}
const ARRIVAL_FIELDS: &str = "distance, heading, window";
const LIMITS_KEYS: [&str; 4] = ["v_max", "omega_max", "accel_max", "alpha_max"];
const LIMITS_FIELDS: &str = "v_max, omega_max, accel_max, alpha_max";
const GAINS_FIELDS: &str =
    "gamma, k, lambda_start, overrun, profile_from, terminal, stop_speed, speed_scale";
const START_FIELDS: &str = "pose";
const WAYPOINT_FIELDS: &str = "pose, velocity, accuracy, dwell";
const SIMULATION_FIELDS: &str = "duration, mode, step, noise";
const NOISE_FIELDS: &str = "seed, position, heading";

/// The field context of a [`PathError`]: the waypoint's own field for a waypoint's value, the
/// waypoint `waypoints[i]` for leg i, `gains.gamma` for the terminal gain (leg n).
fn path_error(error: PathError, n: usize) -> ScenarioError {
    let at = |i: usize| format!("waypoints[{i}]");
    let field = match error {
        PathError::TooFewWaypoints { .. } => "waypoints".to_owned(),
        PathError::NonFinite { index, field, .. } => {
            let key = match field {
                "x" | "y" | "theta" => format!("pose.{field}"),
                "v" => "velocity".to_owned(),
                "eps" => "accuracy".to_owned(),
                other => other.to_owned(),
            };
            format!("{}.{key}", at(index))
        }
        PathError::Accuracy { index, .. } => format!("{}.accuracy", at(index)),
        PathError::NegativeDwell { index, .. } | PathError::DwellWhileMoving { index, .. } => {
            format!("{}.dwell", at(index))
        }
        PathError::OppositeVelocities { index, .. }
        | PathError::RestToRest { index }
        | PathError::Coincident { index }
        | PathError::WrongDirection { index, .. }
        | PathError::CrossesYAxis { index, .. } => at(index),
        PathError::TerminalGain { .. } => format!("gains.gamma, {}", at(n)),
    };
    ScenarioError::Path { field, error }
}

/// A range check: `ok` says whether `value` of `field` is in `range`.
fn range(field: String, value: f64, ok: bool, range: &'static str) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(ScenarioError::OutOfRange {
            field,
            value,
            range,
        })
    }
}

/// The line and column of a TOML syntax error, and its message on one line.
fn syntax(text: &str, e: &toml::de::Error) -> ScenarioError {
    let at = e.span().map_or(0, |s| s.start).min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    ScenarioError::Syntax {
        line,
        column,
        message,
    }
}

/// The TOML type of a value, in words.
fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a datetime",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// A TOML table with its name in the file (`gains`, `waypoints[2]`; empty for the root).
struct Fields<'a> {
    name: String,
    table: &'a toml::Table,
}

impl<'a> Fields<'a> {
    fn field(&self, key: &str) -> String {
        if self.name.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.name)
        }
    }

    fn deny_unknown(&self, allowed: &[&str], expected: &'static str) -> Result<()> {
        match self.table.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(key) => Err(ScenarioError::Unknown {
                field: self.field(key),
                expected,
            }),
            None => Ok(()),
        }
    }

    fn required(&self, key: &str) -> Result<&'a toml::Value> {
        self.table.get(key).ok_or_else(|| ScenarioError::Missing {
            field: self.field(key),
        })
    }

    fn type_error(&self, key: &str, expected: &'static str, v: &toml::Value) -> ScenarioError {
        ScenarioError::Type {
            field: self.field(key),
            expected,
            found: kind(v),
        }
    }

    fn sub(&self, key: &str, v: &'a toml::Value) -> Result<Fields<'a>> {
        match v {
            toml::Value::Table(table) => Ok(Fields {
                name: self.field(key),
                table,
            }),
            other => Err(self.type_error(key, "a table", other)),
        }
    }

    fn table(&self, key: &str) -> Result<Fields<'a>> {
        self.sub(key, self.required(key)?)
    }

    fn optional_table(&self, key: &str) -> Result<Option<Fields<'a>>> {
        self.table.get(key).map(|v| self.sub(key, v)).transpose()
    }

    fn array_of_tables(&self, key: &str) -> Result<Vec<Fields<'a>>> {
        self.array_of_tables_from(key, 1)
    }

    /// An array of tables whose entries are named `key[first]`, `key[first + 1]`, …
    fn array_of_tables_from(&self, key: &str, first: usize) -> Result<Vec<Fields<'a>>> {
        let v = self.required(key)?;
        let toml::Value::Array(items) = v else {
            return Err(self.type_error(key, "an array of tables ([[waypoints]])", v));
        };
        items
            .iter()
            .enumerate()
            .map(|(k, item)| match item {
                toml::Value::Table(table) => Ok(Fields {
                    name: format!("{}[{}]", self.field(key), k + first),
                    table,
                }),
                other => Err(ScenarioError::Type {
                    field: format!("{}[{}]", self.field(key), k + first),
                    expected: "a table",
                    found: kind(other),
                }),
            })
            .collect()
    }

    /// A finite number at `field`: a TOML float or integer.
    fn finite(field: String, v: &toml::Value) -> Result<f64> {
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(ScenarioError::Type {
                    field,
                    expected: "a number",
                    found: kind(other),
                });
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(ScenarioError::NonFinite { field, value: x })
        }
    }

    fn number(&self, key: &str) -> Result<f64> {
        Self::finite(self.field(key), self.required(key)?)
    }

    fn optional_number(&self, key: &str) -> Result<Option<f64>> {
        self.table
            .get(key)
            .map(|v| Self::finite(self.field(key), v))
            .transpose()
    }

    fn optional_string(&self, key: &str) -> Result<Option<&'a str>> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(self.type_error(key, "a string", other)),
        }
    }

    /// The speed scale at `key`, `default` if absent: `"path"`, `"off"`, or a finite number > 0
    /// (a speed \[m/s\], [`SpeedScale::Fixed`]).
    fn speed_scale(&self, key: &str, default: SpeedScale<f64>) -> Result<SpeedScale<f64>> {
        let Some(v) = self.table.get(key) else {
            return Ok(default);
        };
        match v {
            toml::Value::String(s) => match s.as_str() {
                "path" => Ok(SpeedScale::Path),
                "off" => Ok(SpeedScale::Off),
                other => Err(ScenarioError::Choice {
                    field: self.field(key),
                    value: other.to_owned(),
                    expected: "\"path\", \"off\", or a speed > 0",
                }),
            },
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                let x = Self::finite(self.field(key), v)?;
                if x > 0.0 {
                    Ok(SpeedScale::Fixed(x))
                } else {
                    Err(ScenarioError::OutOfRange {
                        field: self.field(key),
                        value: x,
                        range: "> 0",
                    })
                }
            }
            other => Err(self.type_error(key, "\"path\", \"off\" or a number", other)),
        }
    }

    fn string(&self, key: &str) -> Result<&'a str> {
        match self.required(key)? {
            toml::Value::String(s) => Ok(s),
            other => Err(self.type_error(key, "a string", other)),
        }
    }

    fn seed(&self, key: &str) -> Result<u64> {
        match self.required(key)? {
            toml::Value::Integer(i) => u64::try_from(*i).map_err(|_| ScenarioError::OutOfRange {
                field: self.field(key),
                value: *i as f64,
                range: ">= 0",
            }),
            other => Err(self.type_error(key, "a non-negative integer", other)),
        }
    }

    /// A pose `[x, y, θ]`: three finite numbers, |x|, |y| ≤ [`MAX_COORDINATE`], named `.x`, `.y`,
    /// `.theta` in errors; θ wrapped to (−π, π].
    fn pose(&self, key: &str) -> Result<Pose<f64>> {
        let v = self.required(key)?;
        let expected = "an array of three numbers [x, y, theta]";
        let toml::Value::Array(items) = v else {
            return Err(self.type_error(key, expected, v));
        };
        let [x, y, theta] = items.as_slice() else {
            return Err(ScenarioError::Type {
                field: self.field(key),
                expected,
                found: match items.len() {
                    0 => "an empty array",
                    1 => "an array of one element",
                    2 => "an array of two elements",
                    _ => "an array of more than three elements",
                },
            });
        };
        let at = |c: &str| format!("{}.{c}", self.field(key));
        let coordinate = |c: &str, v: &toml::Value| -> Result<f64> {
            let x = Self::finite(at(c), v)?;
            range(at(c), x, x.abs() <= MAX_COORDINATE, "|value| <= 1e12 m")?;
            Ok(x)
        };
        // θ is taken modulo 2π, in (−π, π]: the error frame subtracts headings, and a heading
        // of 1e100 rad would swallow the cart's own θ in that difference.
        Ok(Pose::new(
            coordinate("x", x)?,
            coordinate("y", y)?,
            wrap_angle(Self::finite(at("theta"), theta)?),
        ))
    }
}

// ---------------------------------------------------------------------------------------------
// The `[robustness]` table, read into a [`Sweep`] (proofs/robustness.md).

const ROBUSTNESS_FIELDS: &str = "runs, seed, period, noise, latency, s_v, s_omega, tau_a, \
                                 arrival_sigmas, heatmap, start";
const RANGE_FIELDS: &str = "from, to, steps, scale";
const INT_RANGE_FIELDS: &str = "from, to";
const SPREAD_FIELDS: &str = "distribution, spread";

impl Sweep {
    fn parse(t: &Fields<'_>, scenario: &Scenario) -> Result<Sweep> {
        t.deny_unknown(
            &[
                "runs",
                "seed",
                "period",
                "noise",
                "latency",
                "s_v",
                "s_omega",
                "tau_a",
                "arrival_sigmas",
                "heatmap",
                "start",
            ],
            ROBUSTNESS_FIELDS,
        )?;
        let runs = t.count("runs", 1, MAX_RUNS_PER_CELL)?;
        let seed = if t.table.contains_key("seed") {
            t.seed("seed")?
        } else {
            0
        };
        let settings = scenario.settings();
        let file_step = match settings.mode {
            Mode::Continuous { step } => step,
            Mode::Sampled { period } => period,
        };
        let (gamma, k) = (scenario.gains.gamma(), scenario.gains.k());
        let period = t.axis("period", file_step, |field, h| {
            range(field.clone(), h, h > 0.0, "> 0")?;
            for (gain, value) in [("gamma", gamma), ("k", k)] {
                if value * h >= 2.0 {
                    return Err(ScenarioError::OutOfRange {
                        field,
                        value: h,
                        range: if gain == "gamma" {
                            "gamma*h < 2: the sampled loop cannot converge beyond (proofs/convergence.md §5)"
                        } else {
                            "k*h < 2: the sampled loop cannot converge beyond (proofs/convergence.md §5)"
                        },
                    });
                }
            }
            let steps = settings.duration / h;
            if steps > MAX_STEPS * (1.0 + STEP_COUNT_RTOL) {
                return Err(ScenarioError::OutOfRange {
                    field,
                    value: h,
                    range: "duration / h <= 2e6 samples",
                });
            }
            Ok(())
        })?;
        let file_noise = settings
            .noise
            .map_or([0.0, 0.0], |n| [n.position, n.heading]);
        let noise = t.noise_axis("noise", file_noise)?;
        let latency = t.latency_axis("latency")?;
        let s_v = t.axis("s_v", 1.0, |f, s| range(f, s, s > 0.0, "> 0"))?;
        let s_omega = t.axis("s_omega", 1.0, |f, s| range(f, s, s > 0.0, "> 0"))?;
        let tau_a = t.axis("tau_a", 0.0, |f, s| range(f, s, s >= 0.0, ">= 0"))?;
        let arrival_sigmas = t.optional_number("arrival_sigmas")?.unwrap_or(5.0);
        range(
            t.field("arrival_sigmas"),
            arrival_sigmas,
            arrival_sigmas >= 0.0,
            ">= 0",
        )?;
        let start = match t.optional_table("start")? {
            None => StartSpread::Fixed,
            Some(s) => {
                s.deny_unknown(&["distribution", "spread"], SPREAD_FIELDS)?;
                let kind = s.string("distribution")?;
                let v = s.required("spread")?;
                let expected = "an array of three numbers [x, y, theta]";
                let toml::Value::Array(items) = v else {
                    return Err(s.type_error("spread", expected, v));
                };
                if items.len() != 3 {
                    return Err(ScenarioError::Type {
                        field: s.field("spread"),
                        expected,
                        found: "an array of another length",
                    });
                }
                let mut w = [0.0; 3];
                for (j, (item, c)) in items.iter().zip(["x", "y", "theta"]).enumerate() {
                    let field = format!("{}.{c}", s.field("spread"));
                    let x = Fields::finite(field.clone(), item)?;
                    range(field, x, x >= 0.0, ">= 0")?;
                    w[j] = x;
                }
                match kind {
                    "box" => StartSpread::Box { half: w },
                    "gaussian" => StartSpread::Gaussian { sigma: w },
                    other => {
                        return Err(ScenarioError::Choice {
                            field: s.field("distribution"),
                            value: other.to_owned(),
                            expected: "\"box\", \"gaussian\"",
                        });
                    }
                }
            }
        };
        let mut sweep = Sweep {
            runs,
            seed,
            period,
            noise,
            latency,
            s_v,
            s_omega,
            tau_a,
            arrival_sigmas,
            start,
            heatmap: [Axis::Period, Axis::Noise],
        };
        let cells = Axis::ALL
            .iter()
            .try_fold(1usize, |acc, &a| acc.checked_mul(sweep.len(a)))
            .filter(|&c| c <= MAX_CELLS);
        if cells.is_none() {
            return Err(ScenarioError::OutOfRange {
                field: t.name.clone(),
                value: Axis::ALL.iter().map(|&a| sweep.len(a) as f64).product(),
                range: "at most 100000 cells (the product of the axes' lengths)",
            });
        }
        if runs.saturating_mul(sweep.cells()) > MAX_RUNS {
            return Err(ScenarioError::OutOfRange {
                field: t.field("runs"),
                value: runs as f64,
                range: "at most 1e9 runs in all (runs times the number of cells)",
            });
        }
        sweep.heatmap = match t.table.get("heatmap") {
            None => {
                let mut many = Axis::ALL.into_iter().filter(|&a| sweep.len(a) > 1);
                let first = many.next().unwrap_or(Axis::Period);
                let second = many.next().unwrap_or(if first == Axis::Period {
                    Axis::Noise
                } else {
                    Axis::Period
                });
                [first, second]
            }
            Some(v) => {
                let expected = "an array of two axis names";
                let toml::Value::Array(items) = v else {
                    return Err(t.type_error("heatmap", expected, v));
                };
                let names: Vec<&str> = items.iter().filter_map(toml::Value::as_str).collect();
                let axes: Vec<Axis> = names.iter().filter_map(|n| Axis::from_key(n)).collect();
                match axes.as_slice() {
                    [a, b] if items.len() == 2 && a != b => [*a, *b],
                    _ => {
                        return Err(ScenarioError::Choice {
                            field: t.field("heatmap"),
                            value: format!("{v}"),
                            expected: "two different names of \"period\", \"noise\", \"latency\", \"s_v\", \"s_omega\", \"tau_a\"",
                        });
                    }
                }
            }
        };
        Ok(sweep)
    }
}

impl Fields<'_> {
    /// An integer in [lo, hi] at `key`.
    fn count(&self, key: &str, lo: usize, hi: usize) -> Result<usize> {
        match self.required(key)? {
            toml::Value::Integer(i) => usize::try_from(*i)
                .ok()
                .filter(|n| (lo..=hi).contains(n))
                .ok_or_else(|| ScenarioError::OutOfRange {
                    field: self.field(key),
                    value: *i as f64,
                    range: "an integer from 1 to 10000000",
                }),
            other => Err(self.type_error(key, "an integer", other)),
        }
    }

    /// A scalar axis at `key`: absent (`[default]`), a non-empty array of numbers, or a range
    /// `{ from, to, steps, scale }` (`scale` "linear", the default, or "log"); each value is
    /// checked by `check` with its field name `key[i]` (1-based).
    fn axis(
        &self,
        key: &str,
        default: f64,
        check: impl Fn(String, f64) -> Result<()>,
    ) -> Result<Vec<f64>> {
        let values = match self.table.get(key) {
            None => vec![default],
            Some(toml::Value::Array(items)) => {
                if items.is_empty() {
                    return Err(ScenarioError::Type {
                        field: self.field(key),
                        expected: "a non-empty array of numbers or a range { from, to, steps }",
                        found: "an empty array",
                    });
                }
                items
                    .iter()
                    .enumerate()
                    .map(|(j, v)| Self::finite(format!("{}[{}]", self.field(key), j + 1), v))
                    .collect::<Result<Vec<f64>>>()?
            }
            Some(v @ toml::Value::Table(_)) => {
                let r = self.sub(key, v)?;
                r.deny_unknown(&["from", "to", "steps", "scale"], RANGE_FIELDS)?;
                let from = r.number("from")?;
                let to = r.number("to")?;
                let steps = r.count("steps", 1, MAX_RANGE_STEPS)?;
                let log = match r.optional_string("scale")? {
                    None | Some("linear") => false,
                    Some("log") => true,
                    Some(other) => {
                        return Err(ScenarioError::Choice {
                            field: r.field("scale"),
                            value: other.to_owned(),
                            expected: "\"linear\", \"log\"",
                        });
                    }
                };
                if log {
                    range(r.field("from"), from, from > 0.0, "> 0 on a log scale")?;
                    range(r.field("to"), to, to > 0.0, "> 0 on a log scale")?;
                }
                (0..steps)
                    .map(|j| {
                        let s = if steps == 1 {
                            0.0
                        } else {
                            j as f64 / (steps - 1) as f64
                        };
                        if j + 1 == steps {
                            to
                        } else if log {
                            from * (to / from).powf(s)
                        } else {
                            from + (to - from) * s
                        }
                    })
                    .collect()
            }
            Some(other) => {
                return Err(self.type_error(
                    key,
                    "an array of numbers or a range { from, to, steps }",
                    other,
                ));
            }
        };
        for (j, &x) in values.iter().enumerate() {
            check(format!("{}[{}]", self.field(key), j + 1), x)?;
        }
        Ok(values)
    }

    /// The noise axis: absent (`[default]`) or a non-empty array of pairs [σ_p, σ_θ], each ≥ 0.
    fn noise_axis(&self, key: &str, default: [f64; 2]) -> Result<Vec<[f64; 2]>> {
        let expected = "a non-empty array of pairs [sigma_position, sigma_heading]";
        let items = match self.table.get(key) {
            None => return Ok(vec![default]),
            Some(toml::Value::Array(items)) if !items.is_empty() => items,
            Some(other) => return Err(self.type_error(key, expected, other)),
        };
        items
            .iter()
            .enumerate()
            .map(|(j, item)| {
                let field = format!("{}[{}]", self.field(key), j + 1);
                let pair = match item {
                    toml::Value::Array(p) if p.len() == 2 => p,
                    other => {
                        return Err(ScenarioError::Type {
                            field,
                            expected: "a pair [sigma_position, sigma_heading]",
                            found: kind(other),
                        });
                    }
                };
                let mut out = [0.0; 2];
                for (c, (v, name)) in pair.iter().zip(["position", "heading"]).enumerate() {
                    let f = format!("{field}.{name}");
                    let x = Self::finite(f.clone(), v)?;
                    range(f, x, x >= 0.0, ">= 0")?;
                    out[c] = x;
                }
                Ok(out)
            })
            .collect()
    }

    /// The latency axis: absent (`[0]`), a non-empty array of integers, or `{ from, to }`
    /// (inclusive); each in 0..=[`MAX_LATENCY`].
    fn latency_axis(&self, key: &str) -> Result<Vec<usize>> {
        let int = |field: String, v: &toml::Value| -> Result<usize> {
            match v {
                toml::Value::Integer(i) => usize::try_from(*i)
                    .ok()
                    .filter(|&d| d <= MAX_LATENCY)
                    .ok_or(ScenarioError::OutOfRange {
                        field,
                        value: *i as f64,
                        range: "an integer from 0 to 64 samples",
                    }),
                other => Err(ScenarioError::Type {
                    field,
                    expected: "an integer",
                    found: kind(other),
                }),
            }
        };
        match self.table.get(key) {
            None => Ok(vec![0]),
            Some(toml::Value::Array(items)) if !items.is_empty() => items
                .iter()
                .enumerate()
                .map(|(j, v)| int(format!("{}[{}]", self.field(key), j + 1), v))
                .collect(),
            Some(v @ toml::Value::Table(_)) => {
                let r = self.sub(key, v)?;
                r.deny_unknown(&["from", "to"], INT_RANGE_FIELDS)?;
                let from = int(r.field("from"), r.required("from")?)?;
                let to = int(r.field("to"), r.required("to")?)?;
                if to < from {
                    return Err(ScenarioError::OutOfRange {
                        field: r.field("to"),
                        value: to as f64,
                        range: ">= from",
                    });
                }
                Ok((from..=to).collect())
            }
            Some(other) => Err(self.type_error(
                key,
                "a non-empty array of integers or a range { from, to }",
                other,
            )),
        }
    }
}
