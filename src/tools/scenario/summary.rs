//! The run summary of a scenario: the contents of `summary.json`, which `sordalen simulate`
//! writes and the Python package returns, byte for byte the same from both (proofs/cli.md §4,
//! proofs/python.md §1).

use serde::Serialize;

use super::{Scenario, mode_key};
use crate::pose::{Pose, wrap_angle};
use crate::sim::Outcome;

/// Distance of `q` to the goal \[m\] and its |heading error| \[rad\].
#[must_use]
pub fn pose_error(q: &Pose<f64>, goal: &Pose<f64>) -> (f64, f64) {
    (
        (q.x - goal.x).hypot(q.y - goal.y),
        wrap_angle(q.theta - goal.theta).abs(),
    )
}

/// The fraction of [0, T] during which a limit changed the law's command, and the smallest time
/// scale s over the samples in [0, T], with T the arrival time or the last sample's time
/// (proofs/cli.md §4). Each sample's command is taken to hold until the next sample: exact for
/// the sampled mode, the left-point rule over each RK4 step in the continuous one.
#[must_use]
pub fn limit_activity(outcome: &Outcome) -> (f64, f64) {
    let samples = &outcome.samples;
    let end = outcome
        .arrival_time
        .or_else(|| samples.last().map(|s| s.t))
        .unwrap_or(0.0);
    let mut active = 0.0;
    let mut min_scale = 1.0_f64;
    for (k, s) in samples.iter().enumerate() {
        if s.t > end {
            break;
        }
        min_scale = min_scale.min(s.scale);
        let next = samples.get(k + 1).map_or(end, |n| n.t.min(end));
        if s.is_limited() {
            active += next - s.t;
        }
    }
    let fraction = if end > 0.0 { active / end } else { 0.0 };
    (fraction, min_scale)
}

fn pose_array(p: &Pose<f64>) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

/// The contents of `summary.json`, in its key order; [`Summary::to_json`] gives its bytes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The scenario's name (the file name on the command line).
    pub scenario: String,
    /// `"point"` or `"path"`.
    pub kind: &'static str,
    /// The `[simulation]` mode's name ([`mode_key`]).
    pub mode: &'static str,
    /// The RK4 step or sampling period \[s\].
    pub step: f64,
    /// The simulated time \[s\].
    pub duration: f64,
    /// p_n as [x, y, θ].
    pub goal: [f64; 3],
    /// The last pose as [x, y, θ].
    pub final_pose: [f64; 3],
    /// The last pose's distance to the goal \[m\].
    pub final_distance: f64,
    /// The last pose's |heading error| \[rad\].
    pub final_heading_error: f64,
    /// Whether the run arrived.
    pub arrived: bool,
    /// The arrival time \[s\].
    pub arrival_time: Option<f64>,
    /// The distance to the goal of the pose measured at arrival \[m\].
    pub arrival_measured_distance: Option<f64>,
    /// The |heading error| of the pose measured at arrival \[rad\].
    pub arrival_measured_heading_error: Option<f64>,
    /// max |v| over the run \[m/s\].
    pub max_abs_v: f64,
    /// max |ω| over the run \[rad/s\].
    pub max_abs_omega: f64,
    /// The times of the switches \[s\].
    pub switch_times: Vec<f64>,
    /// The number of samples.
    pub samples: usize,
    /// The `[limits]` table, or null without one.
    pub limits: Option<LimitsSummary>,
    /// The fraction of the time up to arrival (or the end) during which a limit changed the
    /// law's command ([`limit_activity`]); null without limits.
    pub limited_fraction: Option<f64>,
    /// The smallest time scale s over the samples up to arrival (or the end); null without
    /// limits.
    pub min_scale: Option<f64>,
}

/// The `[limits]` of `summary.json`: each limit, null where not set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitsSummary {
    /// v_max \[m/s\].
    pub v_max: Option<f64>,
    /// ω_max \[rad/s\].
    pub omega_max: Option<f64>,
    /// a_max \[m/s²\].
    pub accel_max: Option<f64>,
    /// α_max \[rad/s²\].
    pub alpha_max: Option<f64>,
}

impl Summary {
    /// The summary of the run `outcome` of `scenario`, named `name`.
    #[must_use]
    pub fn of(name: &str, scenario: &Scenario, outcome: &Outcome) -> Self {
        let goal = scenario.goal();
        let settings = scenario.settings();
        // The `[simulation]` names of the mode, from the table the parser and the emitter use.
        let (mode, step) = mode_key(settings.mode);
        let (final_distance, final_heading_error) = pose_error(&outcome.final_pose(), &goal);
        let limits = scenario.limits();
        let activity = (!limits.is_none()).then(|| limit_activity(outcome));
        Self {
            scenario: name.to_owned(),
            kind: if scenario.is_point() { "point" } else { "path" },
            mode,
            step,
            duration: settings.duration,
            goal: pose_array(&goal),
            final_pose: pose_array(&outcome.final_pose()),
            final_distance,
            final_heading_error,
            arrived: outcome.arrival_time.is_some(),
            arrival_time: outcome.arrival_time,
            arrival_measured_distance: outcome.arrival_measured.map(|q| pose_error(&q, &goal).0),
            arrival_measured_heading_error: outcome
                .arrival_measured
                .map(|q| pose_error(&q, &goal).1),
            max_abs_v: outcome.max_abs_v(),
            max_abs_omega: outcome.max_abs_omega(),
            switch_times: outcome.switches.iter().map(|s| s.t).collect(),
            samples: outcome.samples.len(),
            limits: (!limits.is_none()).then(|| LimitsSummary {
                v_max: limits.v_max(),
                omega_max: limits.omega_max(),
                accel_max: limits.accel_max(),
                alpha_max: limits.alpha_max(),
            }),
            limited_fraction: activity.map(|a| a.0),
            // `+ 0.0` prints a scale of −0.0 (0 from rest under an acceleration limit) as 0.0.
            min_scale: activity.map(|a| a.1 + 0.0),
        }
    }

    /// The bytes of `summary.json`: pretty-printed JSON and a final newline.
    ///
    /// # Errors
    /// The serialiser's error (none for the fields of a summary).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        Ok(serde_json::to_string_pretty(self)? + "\n")
    }
}
