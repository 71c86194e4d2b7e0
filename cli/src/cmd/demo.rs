//! `demo`: Figs. 4, 5 and 6 of the paper, their data and a table (proofs/cli.md §5).

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt::Write as _;
use std::path::Path as FsPath;

use anyhow::anyhow;
use rayon::prelude::*;

use sordalen::plot::{self, Run};
use sordalen::scenario::Scenario;
use sordalen::sim::{self, Mode, Outcome, Settings};
use sordalen::{Gains, PointLaw, Pose};

use super::{final_error, progress};
use crate::error::{Failure, other};
use crate::output::{output, write_outputs};
use crate::view;

/// γ and k of Fig. 4 (Section II).
pub(crate) const FIG4_GAMMA: f64 = 1.35;
pub(crate) const FIG4_K: f64 = 4.60;

/// Number of initial poses of Fig. 4, evenly spaced on the unit circle.
pub(crate) const FIG4_RUNS: usize = 16;

/// Fig. 4 runs: continuous RK4 with 1 ms steps, for at most 30 s (all arrive in about 15 s).
pub(crate) const FIG4_SETTINGS: Settings = Settings {
    duration: 30.0,
    mode: Mode::Continuous { step: 1e-3 },
    noise: None,
};

/// At most this many samples of each Fig. 4 run go to fig4.csv ([`plot::downsample`]).
pub(crate) const FIG4_CSV_POINTS: usize = 1_000;

/// At most this many samples of the corridor go to fig5.csv and fig6.csv.
pub(crate) const CORRIDOR_CSV_POINTS: usize = 5_000;

/// The corridor of Fig. 5, the shipped scenario file.
pub(crate) const CORRIDOR: &str = include_str!("../../../scenarios/corridor.toml");

pub(crate) fn plot_error(what: &str) -> impl Fn(plot::PlotError) -> Failure + '_ {
    move |e| other(anyhow!("{what}: {e}"))
}

/// One row of the demo table.
pub(crate) struct Row {
    label: String,
    outcome: Outcome,
    goal: Pose<f64>,
}

pub(crate) fn demo(out: &FsPath) -> Result<(), Failure> {
    let corridor = Scenario::from_toml(CORRIDOR)
        .map_err(|e| other(anyhow!("the built-in corridor scenario: {e}")))?;
    let gains = Gains::new(FIG4_GAMMA, FIG4_K).map_err(other)?;
    let origin = Pose::new(0.0, 0.0, 0.0);
    let bar = progress(FIG4_RUNS + 1);
    let (fig4, corridor_run) = rayon::join(
        || {
            (0..FIG4_RUNS)
                .into_par_iter()
                .map(|j| {
                    let phi = 2.0 * PI * j as f64 / FIG4_RUNS as f64;
                    let start = Pose::new(phi.cos(), phi.sin(), FRAC_PI_2);
                    // The paper's Fig. 4 is the printed law, eqs. (14)–(15) up to the arrival
                    // distance (with a latched stop-and-align there); the reference is the
                    // origin, so the caller's frame is the local one.
                    let law = PointLaw::new(gains, origin).paper_controller();
                    let run = sim::run(law, start, &FIG4_SETTINGS);
                    bar.inc(1);
                    run.map(|outcome| Row {
                        label: format!("fig4 start at {:.1} deg", phi.to_degrees()),
                        outcome,
                        goal: origin,
                    })
                })
                .collect::<Result<Vec<Row>, _>>()
        },
        || {
            let run = corridor.run();
            bar.inc(1);
            run
        },
    );
    bar.finish_and_clear();
    let fig4 = fig4.map_err(|e| other(anyhow!("fig. 4: {e}")))?;
    let corridor_run = corridor_run.map_err(|e| other(anyhow!("fig. 5: {e}")))?;

    let fig4_runs: Vec<Run<'_>> = fig4
        .iter()
        .map(|r| Run {
            label: &r.label,
            outcome: &r.outcome,
        })
        .collect();
    let mut fig4_csv = String::from("run,t,x,y,theta,v,omega\n");
    for (j, r) in fig4.iter().enumerate() {
        for i in plot::downsample(&r.outcome.samples, FIG4_CSV_POINTS) {
            let s = &r.outcome.samples[i];
            let _ = writeln!(
                fig4_csv,
                "{j},{:?},{:?},{:?},{:?},{:?},{:?}",
                s.t, s.pose.x, s.pose.y, s.pose.theta, s.command.v, s.command.omega
            );
        }
    }
    let keep = plot::downsample(&corridor_run.samples, CORRIDOR_CSV_POINTS);
    let mut fig5_csv = String::from("t,x,y,theta,index,phase\n");
    let mut fig6_csv = String::from("t,v,omega,index,phase\n");
    for &i in &keep {
        let s = &corridor_run.samples[i];
        let _ = writeln!(
            fig5_csv,
            "{:?},{:?},{:?},{:?},{},{:?}",
            s.t, s.pose.x, s.pose.y, s.pose.theta, s.index, s.phase
        );
        let _ = writeln!(
            fig6_csv,
            "{:?},{:?},{:?},{},{:?}",
            s.t, s.command.v, s.command.omega, s.index, s.phase
        );
    }
    let corridor_label = "corridor (figs. 5-6)";
    let outputs = [
        output(
            "fig4.svg",
            plot::path_svg(
                "Fig. 4: from the unit circle, θ(0) = π/2, k = 4.60, γ = 1.35",
                &[origin],
                &fig4_runs,
            )
            .map_err(plot_error("fig4.svg"))?,
        ),
        output("fig4.csv", fig4_csv),
        output(
            "fig5.svg",
            plot::path_svg(
                "Fig. 5: the corridor, k = γ = 2",
                &corridor.poses(),
                &[Run {
                    label: corridor_label,
                    outcome: &corridor_run,
                }],
            )
            .map_err(plot_error("fig5.svg"))?,
        ),
        output("fig5.csv", fig5_csv),
        output(
            "fig6.svg",
            plot::commands_svg("Fig. 6: v(t) and ω(t) in the corridor", &corridor_run)
                .map_err(plot_error("fig6.svg"))?,
        ),
        output("fig6.csv", fig6_csv),
        output(
            "view.html",
            view::page(&view::Data {
                title: "Figs. 4-6 of the paper".to_owned(),
                scenes: vec![
                    view::Scene::point(
                        "Fig. 4: from the unit circle, k = 4.60, γ = 1.35",
                        origin,
                        fig4.iter()
                            .map(|r| {
                                view::RunData::new(&r.label, &r.outcome, FIG4_CSV_POINTS, None)
                            })
                            .collect(),
                    ),
                    view::Scene::of_scenario(
                        "Figs. 5-6: the corridor, k = γ = 2",
                        &corridor,
                        vec![view::RunData::new(
                            corridor_label,
                            &corridor_run,
                            CORRIDOR_CSV_POINTS,
                            corridor.settings().noise,
                        )],
                    ),
                ],
            })
            .map_err(other)?,
        ),
    ];
    let mut rows = fig4;
    rows.push(Row {
        label: corridor_label.to_owned(),
        outcome: corridor_run,
        goal: corridor.goal(),
    });
    let mut table = format!(
        "{:<26} {:>11} {:>12} {:>12} {:>10} {:>12}  switch times [s]\n",
        "run", "arrival [s]", "|p - p_n| m", "|θ_e| rad", "max |v|", "max |ω|"
    );
    for r in &rows {
        let (dist, heading) = final_error(&r.outcome, &r.goal);
        let arrival = r
            .outcome
            .arrival_time
            .map_or_else(|| "-".to_owned(), |t| format!("{t:.3}"));
        let switches: Vec<String> = r
            .outcome
            .switches
            .iter()
            .map(|s| format!("{:.3}", s.t))
            .collect();
        let _ = writeln!(
            table,
            "{:<26} {arrival:>11} {dist:>12.3e} {heading:>12.3e} {:>10.4} {:>12.4}  {}",
            r.label,
            r.outcome.max_abs_v(),
            r.outcome.max_abs_omega(),
            if switches.is_empty() {
                "-".to_owned()
            } else {
                switches.join(", ")
            }
        );
    }
    let _ = writeln!(
        table,
        "wrote {} to {}",
        outputs
            .iter()
            .map(|o| o.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        out.display()
    );
    write_outputs(out, &outputs, &table)
}
