//! `simulate`: a scenario file run, and its six outputs (proofs/cli.md §4, §8).

use std::fmt::Write as _;
use std::path::Path as FsPath;

use anyhow::anyhow;
use sordalen::plot::{self, Run};
use sordalen::scenario::{Scenario, ScenarioError, Summary};
use sordalen::sim::{self, Outcome};

use super::load;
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
    let settings = scenario.settings();
    let summary = Summary::of(&name, &scenario, &outcome);
    let (final_distance, final_heading_error) =
        (summary.final_distance, summary.final_heading_error);
    let limits = scenario.limits();
    let json = summary.to_json().map_err(other)?;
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
