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
//! [start]
//! pose = [0.9, 0.9, 0.5]          # x \[m\], y \[m\], θ \[rad\]
//! [[waypoints]]
//! pose = [1.0, 1.0, 1.5707963267948966]
//! velocity = 0.0                  # v_i \[m/s\]
//! accuracy = 0.001                # ε_i \[m\]
//! dwell = 0.0                     # stand-still T_i \[s\], optional
//! [[waypoints]]                   # the last one, p_n, has a pose only
//! pose = [1.0, 2.0, 1.5707963267948966]
//! [simulation]
//! duration = 40.0                 # \[s\]
//! mode = "continuous"             # or "sampled"
//! step = 0.001                    # RK4 step or sampling period \[s\]
//! ```
//!
//! A file with exactly one `[[waypoints]]` entry (a pose only) is point stabilisation to that pose
//! with the law of Section II ([`sim::run_point`]). Sampled runs may add measurement noise:
//! `noise = { seed = 1, position = 0.001, heading = 0.001 }` under `[simulation]`.
//!
//! Validation is complete at [`Scenario::from_toml`]: unknown fields, missing fields, wrong types,
//! NaN and infinities, out-of-range values and every [`PathError`] are reported as a
//! [`ScenarioError`] whose message starts with the field at fault: `gains.k`, `start.pose.theta`,
//! `waypoints[3].velocity`, `simulation.step`. Waypoints are counted from 1, as p_i in the paper
//! and in [`PathError`].

use crate::circle;
use crate::frame::error_frame;
use crate::law::{Gains, GainsError, PointLaw};
use crate::path::{Path, PathError, Waypoint};
use crate::pose::Pose;
use crate::sequencer::{Config, ConfigError, ProfileFrom, Sequencer, TerminalLaw};
use crate::sim::{self, Mode, Noise, Outcome, Settings, SimError};

/// The most integration steps or samples a scenario may ask for (duration / step); each is
/// recorded, so this bounds the memory of a run (about 64 bytes a sample) and of its outputs.
pub const MAX_STEPS: f64 = 2.0e6;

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

/// A validated scenario: building its path, its sequencer and running it cannot fail.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    gains: Gains<f64>,
    config: Config<f64>,
    start: Pose<f64>,
    target: Target,
    settings: Settings,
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
        let root: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| syntax(text, &e))?;
        let root = Fields {
            name: String::new(),
            table: &root,
        };
        root.deny_unknown(&["gains", "start", "waypoints", "simulation"], ROOT_FIELDS)?;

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

        let s = root.table("start")?;
        s.deny_unknown(&["pose"], START_FIELDS)?;
        let start = s.pose("pose")?;

        let entries = root.array_of_tables("waypoints")?;
        let n = entries.len();
        if n == 0 {
            return Err(ScenarioError::NoWaypoints);
        }
        let mut waypoints = Vec::with_capacity(n - 1);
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
        let config = Config {
            lambda_start,
            overrun,
            profile_from,
            terminal,
            stop_speed,
            ..defaults
        };
        let target = if waypoints.is_empty() {
            Target::Point(goal)
        } else {
            Path::new(&waypoints, goal, &gains).map_err(|e| path_error(e, n))?;
            Target::Path { waypoints, goal }
        };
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
        if steps > MAX_STEPS {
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
        };
        if let Some(path) = scenario.path() {
            Sequencer::new(path, gains, config).map_err(|error| ScenarioError::Config { error })?;
        }
        Ok(scenario)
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
            Target::Path { waypoints, goal } => Path::new(waypoints, *goal, &self.gains).ok(),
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
            Target::Point(goal) => sim::run_point(
                PointLaw::new(self.gains, *goal),
                self.config,
                self.start,
                &self.settings,
            )
            .map_err(sim_error),
            Target::Path { waypoints, goal } => {
                let path = Path::new(waypoints, *goal, &self.gains)
                    .map_err(|e| path_error(e, waypoints.len() + 1))?;
                let seq = Sequencer::new(path, self.gains, self.config)
                    .map_err(|error| ScenarioError::Config { error })?;
                sim::run_path(seq, self.start, &self.settings).map_err(sim_error)
            }
        }
    }
}

const ROOT_FIELDS: &str = "gains, start, waypoints, simulation";
const GAINS_FIELDS: &str = "gamma, k, lambda_start, overrun, profile_from, terminal, stop_speed";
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
        let v = self.required(key)?;
        let toml::Value::Array(items) = v else {
            return Err(self.type_error(key, "an array of tables ([[waypoints]])", v));
        };
        items
            .iter()
            .enumerate()
            .map(|(k, item)| match item {
                toml::Value::Table(table) => Ok(Fields {
                    name: format!("{}[{}]", self.field(key), k + 1),
                    table,
                }),
                other => Err(ScenarioError::Type {
                    field: format!("{}[{}]", self.field(key), k + 1),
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
    /// `.theta` in errors.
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
        Ok(Pose::new(
            coordinate("x", x)?,
            coordinate("y", y)?,
            Self::finite(at("theta"), theta)?,
        ))
    }
}
