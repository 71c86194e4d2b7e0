//! `simulate`: a scenario run as `sordalen simulate` runs it, the trajectory and the switches as
//! numpy arrays and `summary.json` as its text, byte for byte the command line's.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::Serialize;

use sordalen::scenario;
use sordalen::sim::Outcome;
use sordalen::{Pose, wrap_angle};

use crate::errors::guard;
use crate::scenario::load;
use crate::sequencer::phase_code;

/// Distance of `q` to the goal \[m\] and its |heading error| \[rad\] (as the command line's).
fn pose_error(q: &Pose<f64>, goal: &Pose<f64>) -> (f64, f64) {
    (
        (q.x - goal.x).hypot(q.y - goal.y),
        wrap_angle(q.theta - goal.theta).abs(),
    )
}

fn pose_array(p: &Pose<f64>) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

/// The contents of summary.json, field for field the command line's.
#[derive(Serialize)]
struct Summary<'a> {
    scenario: String,
    kind: &'a str,
    mode: &'a str,
    step: f64,
    duration: f64,
    goal: [f64; 3],
    final_pose: [f64; 3],
    final_distance: f64,
    final_heading_error: f64,
    arrived: bool,
    arrival_time: Option<f64>,
    arrival_measured_distance: Option<f64>,
    arrival_measured_heading_error: Option<f64>,
    max_abs_v: f64,
    max_abs_omega: f64,
    switch_times: Vec<f64>,
    samples: usize,
    limits: Option<LimitsSummary>,
    limited_fraction: Option<f64>,
    min_scale: Option<f64>,
}

#[derive(Serialize)]
struct LimitsSummary {
    v_max: Option<f64>,
    omega_max: Option<f64>,
    accel_max: Option<f64>,
    alpha_max: Option<f64>,
}

/// The fraction of [0, T] during which a limit changed the law's command and the smallest
/// time scale over [0, T], T the arrival time or the last sample's (as the command line's).
fn limit_activity(outcome: &Outcome) -> (f64, f64) {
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

fn summary_json(
    name: &str,
    sc: &scenario::Scenario,
    outcome: &Outcome,
) -> Result<String, serde_json::Error> {
    let goal = sc.goal();
    let settings = sc.settings();
    let (mode, step) = scenario::mode_key(settings.mode);
    let (final_distance, final_heading_error) = pose_error(&outcome.final_pose(), &goal);
    let limits = sc.limits();
    let activity = (!limits.is_none()).then(|| limit_activity(outcome));
    let summary = Summary {
        scenario: name.to_owned(),
        kind: if sc.is_point() { "point" } else { "path" },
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
        arrival_measured_heading_error: outcome.arrival_measured.map(|q| pose_error(&q, &goal).1),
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
        min_scale: activity.map(|a| a.1 + 0.0),
    };
    Ok(serde_json::to_string_pretty(&summary)? + "\n")
}

/// The columns of a run.
struct Columns {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    theta: Vec<f64>,
    v: Vec<f64>,
    omega: Vec<f64>,
    index: Vec<i64>,
    phase: Vec<u8>,
    sw_t: Vec<f64>,
    sw_to: Vec<i64>,
    sw_before: Vec<f64>,
    sw_after: Vec<f64>,
    sw_x: Vec<f64>,
    sw_y: Vec<f64>,
    sw_theta: Vec<f64>,
}

impl Columns {
    fn of(o: &Outcome) -> Self {
        let s = &o.samples;
        let w = &o.switches;
        Self {
            t: s.iter().map(|s| s.t).collect(),
            x: s.iter().map(|s| s.pose.x).collect(),
            y: s.iter().map(|s| s.pose.y).collect(),
            theta: s.iter().map(|s| s.pose.theta).collect(),
            v: s.iter().map(|s| s.command.v).collect(),
            omega: s.iter().map(|s| s.command.omega).collect(),
            index: s.iter().map(|s| s.index as i64).collect(),
            phase: s.iter().map(|s| phase_code(s.phase)).collect(),
            sw_t: w.iter().map(|s| s.t).collect(),
            sw_to: w.iter().map(|s| s.to_index as i64).collect(),
            sw_before: w.iter().map(|s| s.v_before).collect(),
            sw_after: w.iter().map(|s| s.v_after).collect(),
            sw_x: w.iter().map(|s| s.pose.x).collect(),
            sw_y: w.iter().map(|s| s.pose.y).collect(),
            sw_theta: w.iter().map(|s| s.pose.theta).collect(),
        }
    }
}

/// Runs a scenario (a file path, TOML text or a dict) as `sordalen simulate` does; the raw
/// result, which `sordalen.simulate` wraps in a `Simulation`.
#[pyfunction]
#[pyo3(name = "_simulate", signature = (scenario, name=None, directory=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    name: Option<String>,
    directory: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let loaded = load(py, scenario, name, directory)?;
    let sc = &loaded.scenario;
    let run = py.detach(|| {
        guard("simulate", || {
            sc.run().map(|outcome| {
                let json = summary_json(&loaded.name, sc, &outcome);
                (Columns::of(&outcome), json)
            })
        })
    })?;
    let (c, json) = run.map_err(|e| loaded.error(e))?;
    let json = json.map_err(|e| loaded.error(e))?;
    let out = PyDict::new(py);
    out.set_item("t", c.t.into_pyarray(py))?;
    out.set_item("x", c.x.into_pyarray(py))?;
    out.set_item("y", c.y.into_pyarray(py))?;
    out.set_item("theta", c.theta.into_pyarray(py))?;
    out.set_item("v", c.v.into_pyarray(py))?;
    out.set_item("omega", c.omega.into_pyarray(py))?;
    out.set_item("index", c.index.into_pyarray(py))?;
    out.set_item("phase_code", c.phase.into_pyarray(py))?;
    let sw = PyDict::new(py);
    sw.set_item("t", c.sw_t.into_pyarray(py))?;
    sw.set_item("to_index", c.sw_to.into_pyarray(py))?;
    sw.set_item("v_before", c.sw_before.into_pyarray(py))?;
    sw.set_item("v_after", c.sw_after.into_pyarray(py))?;
    sw.set_item("x", c.sw_x.into_pyarray(py))?;
    sw.set_item("y", c.sw_y.into_pyarray(py))?;
    sw.set_item("theta", c.sw_theta.into_pyarray(py))?;
    out.set_item("switches", sw)?;
    out.set_item("summary_json", json)?;
    out.set_item("warnings", sc.warnings())?;
    out.set_item("name", &loaded.name)?;
    Ok(out)
}
