//! `simulate`: a scenario file run, and its six outputs (proofs/cli.md §4, §8).

use std::fmt::Write as _;
use std::path::Path as FsPath;

use anyhow::anyhow;
use serde::Serialize;

use sordalen::plot::{self, Run};
use sordalen::scenario::{self, Scenario, ScenarioError};
use sordalen::sim::{self, Outcome};

use super::{final_error, load, pose_array, pose_error};
use crate::error::{Failure, Undrawable, input, other, warn};
use crate::output::{Output, output, write_outputs};
use crate::view;

/// The trajectory as CSV `t,x,y,theta,v,omega,index,phase`, for the samples `keep` (all if None).
pub(crate) fn trajectory_csv(outcome: &Outcome, keep: Option<&[usize]>) -> String {
    let mut csv = String::from("t,x,y,theta,v,omega,index,phase\n");
    let mut row = |s: &sim::Sample| {
        let _ = writeln!(
            csv,
            "{:?},{:?},{:?},{:?},{:?},{:?},{},{:?}",
            s.t, s.pose.x, s.pose.y, s.pose.theta, s.command.v, s.command.omega, s.index, s.phase
        );
    };
    match keep {
        None => outcome.samples.iter().for_each(&mut row),
        Some(keep) => keep.iter().for_each(|&i| row(&outcome.samples[i])),
    }
    csv
}

pub(crate) fn switches_csv(outcome: &Outcome) -> String {
    let mut csv = String::from("t,to_index,v_before,v_after,x,y,theta\n");
    for s in &outcome.switches {
        let _ = writeln!(
            csv,
            "{:?},{},{:?},{:?},{:?},{:?},{:?}",
            s.t, s.to_index, s.v_before, s.v_after, s.pose.x, s.pose.y, s.pose.theta
        );
    }
    csv
}

/// The contents of summary.json.
#[derive(Serialize)]
pub(crate) struct Summary<'a> {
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
    /// The `[limits]` table, or null without one.
    limits: Option<LimitsSummary>,
    /// The fraction of the time up to arrival (or the end) during which a limit changed the
    /// law's command; null without limits.
    limited_fraction: Option<f64>,
    /// The smallest time scale s over the samples up to arrival (or the end); null without
    /// limits.
    min_scale: Option<f64>,
}

/// The `[limits]` of summary.json: each limit, null where not set.
#[derive(Serialize)]
pub(crate) struct LimitsSummary {
    v_max: Option<f64>,
    omega_max: Option<f64>,
    accel_max: Option<f64>,
    alpha_max: Option<f64>,
}

/// The fraction of [0, T] during which a limit changed the law's command, and the smallest time
/// scale s over the samples in [0, T], with T the arrival time or the last sample's time
/// (proofs/cli.md §4). Each sample's command is taken to hold until the next sample: exact for
/// the sampled mode, the left-point rule over each RK4 step in the continuous one.
pub(crate) fn limit_activity(outcome: &Outcome) -> (f64, f64) {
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

/// A scenario that passed every check `simulate` makes, run, with its outputs in memory.
pub(crate) struct Prepared {
    pub(crate) scenario: Scenario,
    pub(crate) outputs: Vec<Output>,
    /// The line `simulate` prints.
    pub(crate) summary: String,
}

/// Everything `simulate` does short of writing: load and validate the file
/// ([`Scenario::from_toml`], which calls [`Scenario::validate`]), run it ([`Scenario::run`], which
/// rejects a run that left the bounds of the proofs), and build the six outputs, drawing
/// included. `check` calls it too, so what `simulate` rejects as input `check` rejects with the
/// same message (proofs/cli.md §8). Every failure here is invalid input: exit 2.
pub(crate) fn prepare(file: &FsPath, out: &FsPath) -> Result<Prepared, Failure> {
    let scenario = load(file)?;
    let invalid = |e: ScenarioError| input(anyhow!("{}: {e}", file.display()));
    let outcome = scenario.run().map_err(invalid)?;
    let undrawable = |what: &'static str| {
        move |e: plot::PlotError| {
            input(anyhow!(
                "{}: {}",
                file.display(),
                Undrawable {
                    what: format!("{what}: {e}"),
                }
            ))
        }
    };
    let name = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let goal = scenario.goal();
    let settings = scenario.settings();
    // The `[simulation]` names of the mode, from the table the parser and the emitter use.
    let (mode, step) = scenario::mode_key(settings.mode);
    let (final_distance, final_heading_error) = final_error(&outcome, &goal);
    let limits = scenario.limits();
    let activity = (!limits.is_none()).then(|| limit_activity(&outcome));
    let summary = Summary {
        scenario: name.clone(),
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
        // `+ 0.0` prints a scale of −0.0 (0 from rest under an acceleration limit) as 0.0.
        min_scale: activity.map(|a| a.1 + 0.0),
    };
    let json = serde_json::to_string_pretty(&summary).map_err(other)? + "\n";
    let path_title = format!("{name}: path");
    let velocity_title = format!("{name}: v(t) and ω(t)");
    let runs = [Run {
        label: &name,
        outcome: &outcome,
    }];
    let outputs = vec![
        output("trajectory.csv", trajectory_csv(&outcome, None)),
        output("switches.csv", switches_csv(&outcome)),
        output("summary.json", json),
        output(
            "path.svg",
            plot::path_svg_with_curve(
                &path_title,
                &scenario.poses(),
                &scenario.planned_curve(),
                &runs,
            )
            .map_err(undrawable("path.svg"))?,
        ),
        output(
            "velocities.svg",
            plot::commands_svg_with_limits(&velocity_title, &outcome, &limits)
                .map_err(undrawable("velocities.svg"))?,
        ),
        output(
            "view.html",
            view::page(&view::Data {
                title: name.clone(),
                scenes: vec![view::Scene::of_scenario(
                    &name,
                    &scenario,
                    vec![view::RunData::new(
                        &name,
                        &outcome,
                        view::VIEW_POINTS,
                        settings.noise,
                    )],
                )],
            })
            .map_err(other)?,
        ),
    ];
    let arrival = outcome.arrival_time.map_or_else(
        || "not arrived".to_owned(),
        |t| format!("arrived at t = {t:.3} s"),
    );
    let summary = format!(
        "{name}: {arrival}, final error {final_distance:.3e} m, {final_heading_error:.3e} rad; \
         {} switches; wrote {} files to {}\n",
        outcome.switches.len(),
        outputs.len(),
        out.display()
    );
    Ok(Prepared {
        scenario,
        outputs,
        summary,
    })
}

pub(crate) fn simulate(file: &FsPath, out: &FsPath) -> Result<(), Failure> {
    let prepared = prepare(file, out)?;
    warn(&prepared.scenario.warnings());
    write_outputs(out, &prepared.outputs, &prepared.summary)
}
