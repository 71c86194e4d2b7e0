//! Why a scenario was rejected ([`ScenarioError`]), and the field of the file that each error of
//! the path and the route planner names.

use crate::law::GainsError;
use crate::path::PathError;
use crate::route::RouteError;
use crate::sequencer::ConfigError;
use crate::sim::SimError;

use super::checks::MAX_TURN_PER_STEP;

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
    /// The run would take more than [`MAX_STEPS`](super::MAX_STEPS) steps.
    #[error("simulation.step: duration / step = {steps:?} steps exceeds the limit of {limit:?}")]
    TooManySteps {
        /// duration / step.
        steps: f64,
        /// [`MAX_STEPS`](super::MAX_STEPS).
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
    /// A gain was rejected by [`Gains::new`](crate::law::Gains::new).
    #[error("{field}: {error}")]
    Gains {
        /// `gains.gamma` or `gains.k`.
        field: &'static str,
        /// The gains error.
        error: GainsError,
    },
    /// The path was rejected by [`Path::new`](crate::path::Path::new).
    #[error("{field}: {error}")]
    Path {
        /// The waypoint, or its field, at fault: `waypoints[i]` for a leg (its end point),
        /// `waypoints[i].accuracy` and so on for a waypoint's own value.
        field: String,
        /// The path error, whose message names the waypoint and the leg.
        error: PathError,
    },
    /// The `[[route]]` could not be planned by [`Planner`](crate::route::Planner), or a `[planner]` setting was rejected.
    #[error("{field}: {error}")]
    Route {
        /// The route pose or planner setting at fault: `route[2].pose`, `route[1].velocity`,
        /// `planner.radius`, or `route` for the route as a whole.
        field: String,
        /// The planner's error, whose message names the route pose (counted from 0, q_0..q_m).
        error: RouteError,
    },
    /// A pose file of `[dense]` has a bad entry: the file as the scenario names it, where
    /// (`line 7, y` for CSV, `poses[3].pose.orientation` for JSON), and what is wrong.
    #[error("dense.file: {file}, {at}: {message}")]
    PoseFile {
        /// The file as `dense.file` gives it.
        file: String,
        /// The line and field (CSV), or the entry and field (JSON).
        at: String,
        /// What is wrong, in words.
        message: String,
    },
    /// A pose file of `[dense]` cannot be read as a whole: missing, unreadable, not UTF-8, too
    /// long, without poses, or with too many.
    #[error("dense.file: {file}: {message}")]
    PoseFileUnreadable {
        /// The file as `dense.file` gives it.
        file: String,
        /// What is wrong, in words.
        message: String,
    },
    /// The fit of the dense path failed at an input pose ([`Planner::fit`](crate::route::Planner::fit)).
    #[error("dense.file: {file}, {at} (input pose {index}): {error}")]
    Fit {
        /// The file as `dense.file` gives it.
        file: String,
        /// Where the pose was read: `line L` (CSV) or `poses[i]` (JSON).
        at: String,
        /// The input pose, counted from 0.
        index: usize,
        /// The fit's error, which names the pose too.
        error: RouteError,
    },
    /// The scenario file itself cannot be read ([`Scenario::from_file`](super::Scenario::from_file)).
    #[error("cannot read scenario {file}: {message}")]
    Unreadable {
        /// The scenario file.
        file: String,
        /// Why, in words.
        message: String,
    },
    /// The file gives both `[[waypoints]]` and `[[route]]`, or a `[planner]` without a route, or a
    /// route without a planner.
    #[error("{field}: {message}")]
    RouteOrWaypoints {
        /// `route`, `planner`, `waypoints`, `dense` or `planner.kind`.
        field: &'static str,
        /// What is wrong, in words.
        message: &'static str,
    },
    /// The sequencer configuration was rejected by [`Sequencer::new`](crate::sequencer::Sequencer::new).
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
    /// The text is longer than [`MAX_TEXT_BYTES`](super::MAX_TEXT_BYTES).
    #[error("the scenario is {bytes} bytes long, more than the limit of {limit} bytes")]
    TooLong {
        /// The length of the text.
        bytes: usize,
        /// [`MAX_TEXT_BYTES`](super::MAX_TEXT_BYTES).
        limit: usize,
    },
    /// More than [`MAX_WAYPOINTS`](super::MAX_WAYPOINTS) `[[waypoints]]` entries.
    #[error("waypoints: {count} entries exceed the limit of {limit}")]
    TooManyWaypoints {
        /// The number of entries.
        count: usize,
        /// [`MAX_WAYPOINTS`](super::MAX_WAYPOINTS).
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
        /// [`RK4_STABILITY`](super::RK4_STABILITY) / max(γ(1 + π²/4), k) \[s\].
        stable_step: f64,
    },
    /// The continuous step cannot follow the fastest turn of the feedback law: RK4 needs
    /// step·(γ√(1 + π²/4)π + kπ) ≤ [`MAX_TURN_PER_STEP`](super::MAX_TURN_PER_STEP).
    #[error(
        "simulation.step: step {step:?} s is too coarse for the gains: the law turns at up to gamma*sqrt(1+pi^2/4)*pi + k*pi = {omega:?} rad/s, and RK4 needs step <= {limit:?} s ({MAX_TURN_PER_STEP} rad a step) to follow it (or use the sampled mode)"
    )]
    TurnTooFast {
        /// The RK4 step \[s\].
        step: f64,
        /// The bound on |ω| of the feedback phases \[rad/s\].
        omega: f64,
        /// [`MAX_TURN_PER_STEP`](super::MAX_TURN_PER_STEP) / omega \[s\].
        limit: f64,
    },
}

/// The field of a [`RouteError`]: the route pose (counted from 0, q_0..q_m) or its field, the
/// `[planner]` setting, or `route` for the route as a whole.
pub(super) fn route_field(error: &RouteError) -> String {
    match *error {
        RouteError::Setting { field, .. } => format!(
            "planner.{}",
            match field {
                "r_min" => "radius",
                "v_cruise" => "cruise",
                "eps" => "accuracy",
                "a_lat" => "lateral_accel",
                "v_max" => return "limits.v_max".to_owned(),
                "accel_max" => return "limits.accel_max".to_owned(),
                "alpha_max" => return "limits.alpha_max".to_owned(),
                "gamma" => return "gains.gamma".to_owned(),
                other => other,
            }
        ),
        RouteError::NonFinite { index, field, .. } => format!("route[{index}].pose.{field}"),
        RouteError::Speed { index, .. } | RouteError::EndpointSpeed { index, .. } => {
            format!("route[{index}].velocity")
        }
        RouteError::NoPath { index } => format!("route[{}].pose", index + 1),
        RouteError::TooManyLegs { .. } => "planner.max_angle".to_owned(),
        // The route as a whole: too few poses, no motion, an invalid planned path (and any
        // error of the dense fit, whose scenario errors name the pose file instead).
        _ => "route".to_owned(),
    }
}

/// The field context of a [`PathError`]: the waypoint's own field for a waypoint's value, the
/// waypoint `waypoints[i]` for leg i, `gains.gamma` for the terminal gain (leg n).
pub(super) fn path_error(error: PathError, n: usize) -> ScenarioError {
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
