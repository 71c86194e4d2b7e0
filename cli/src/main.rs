//! `sordalen`: the figures of the paper, scenario simulation, path checks and one-shot evaluation
//! of the control law, from the command line.
//!
//! Exit codes: 0 success; 2 invalid input (bad flags; a missing, unreadable, malformed or invalid
//! scenario, or one whose run leaves the bounds of the proofs or cannot be drawn), with one line
//! `error: …` on stderr; 1 any other failure (an output directory that cannot be written, stdout
//! closed or full). `check` and `simulate` share one validation, `prepare` (proofs/cli.md §8).
//! Outputs are built in memory first, staged, the summary printed, and only then moved into place
//! (proofs/cli.md §3).
//!
//! By job: this file holds the flags (clap) and the dispatch to the commands; [`error`] the
//! failures, their exit codes and the one-line report; [`output`] stdout and the staged writing of
//! the outputs; [`cmd`] one module per command (`simulate`, `plan`, `check`, `eval`, `demo`,
//! `robustness`) and what they share. [`view`] builds the page view.html.

use std::path::{Path as FsPath, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use sordalen::Pose;
use sordalen::robustness::Shard;

use cmd::demo::{FIG4_GAMMA, FIG4_K};
use error::{Failure, clap_failure, report};
use output::stdout_closed;

mod cmd;
mod error;
mod output;
mod view;

/// The exponential control law of Sørdalen & Canudas de Wit (1993) for a unicycle cart.
#[derive(Debug, Parser)]
#[command(name = "sordalen", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Figures 4, 5 and 6 of the paper as SVG with their CSV data, and a summary table.
    Demo {
        /// Directory for fig4.svg, fig4.csv, fig5.svg, fig5.csv, fig6.svg, fig6.csv, view.html.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
    /// Simulate a scenario file: trajectory.csv, switches.csv, summary.json, path.svg,
    /// velocities.svg, view.html.
    Simulate {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Directory for the outputs.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
    /// Validate a scenario file and print d_i, τ_f, δ, λ and the input bounds of its legs.
    Check {
        /// The scenario file (TOML).
        scenario: PathBuf,
    },
    /// Plan the `[[route]]` (or fit the `[dense]` path) of a scenario file and write the
    /// equivalent `[[waypoints]]` scenario (to stdout, or to FILE with --out).
    Plan {
        /// The scenario file (TOML) with `[[route]]` poses or a `[dense]` table, and a
        /// `[planner]` table.
        scenario: PathBuf,
        /// The scenario file to write; stdout if not given.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Evaluate the circle map and the point law (eqs. (2)–(15)) at one pose, as JSON.
    Eval {
        /// The pose q = x,y,θ [m, m, rad].
        #[arg(long, value_name = "X,Y,THETA", value_parser = parse_pose, allow_hyphen_values = true)]
        pose: Pose<f64>,
        /// The reference q_r = x,y,θ [m, m, rad].
        #[arg(long, value_name = "X,Y,THETA", value_parser = parse_pose, allow_hyphen_values = true,
              default_value = "0,0,0")]
        reference: Pose<f64>,
        /// γ > 0 \[1/s\] (default: Fig. 4 of the paper).
        #[arg(long, value_name = "G", default_value_t = FIG4_GAMMA, allow_hyphen_values = true)]
        gamma: f64,
        /// k > 0 \[1/s\] (default: Fig. 4 of the paper).
        #[arg(long, value_name = "K", default_value_t = FIG4_K, allow_hyphen_values = true)]
        k: f64,
    },
    /// Monte Carlo over the `[robustness]` sweep of a scenario: runs.csv, cells.json,
    /// robustness.svg and a table (proofs/robustness.md); `robustness merge DIR...` combines shards.
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Robustness {
        #[command(subcommand)]
        merge: Option<RobustnessCommand>,
        /// The scenario file (TOML) with a `[robustness]` table.
        #[arg(required = true)]
        scenario: Option<PathBuf>,
        /// Directory for the outputs.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Runs per cell, in place of the file's `robustness.runs`.
        #[arg(long, value_name = "N")]
        runs: Option<usize>,
        /// Run only shard K of N (1 <= K <= N): the runs whose index j = cell*runs + run has
        /// j mod N = K - 1.
        #[arg(long, value_name = "K/N", value_parser = parse_shard)]
        shard: Option<Shard>,
    },
}

#[derive(Debug, Subcommand)]
enum RobustnessCommand {
    /// Combine the output directories of shards into the report of the whole sweep.
    Merge {
        /// The shards' output directories.
        #[arg(required = true, value_name = "DIR")]
        dirs: Vec<PathBuf>,
        /// Directory for the merged outputs.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    if stdout_closed() {
        report("cannot write to stdout: it is closed");
        return ExitCode::from(1);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return clap_failure(&e),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            report(&format!("{e:#}"));
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            report(&format!("{e:#}"));
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Demo { out } => cmd::demo::demo(&out),
        Command::Simulate { scenario, out } => cmd::simulate::simulate(&scenario, &out),
        Command::Check { scenario } => cmd::check::check(&scenario),
        Command::Plan { scenario, out } => cmd::plan::plan(&scenario, out.as_deref()),
        Command::Eval {
            pose,
            reference,
            gamma,
            k,
        } => cmd::eval::eval(pose, reference, gamma, k),
        Command::Robustness {
            merge: Some(RobustnessCommand::Merge { dirs, out }),
            ..
        } => cmd::robustness::merge(&dirs, &out),
        Command::Robustness {
            scenario,
            out,
            runs,
            shard,
            ..
        } => cmd::robustness::robustness(
            scenario.as_deref().unwrap_or(FsPath::new("")),
            &out,
            runs,
            shard,
        ),
    }
}

/// `K/N` with 1 <= K <= N.
fn parse_shard(s: &str) -> Result<Shard, String> {
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| format!("expected K/N, got {s:?}"))?;
    let k: usize = k
        .trim()
        .parse()
        .map_err(|_| format!("K = {k:?} is not a positive integer"))?;
    let n: usize = n
        .trim()
        .parse()
        .map_err(|_| format!("N = {n:?} is not a positive integer"))?;
    if n == 0 || k == 0 || k > n {
        return Err(format!("{k}/{n}: need 1 <= K <= N"));
    }
    Ok(Shard { k, n })
}

/// `X,Y,THETA`: three finite numbers.
fn parse_pose(s: &str) -> Result<Pose<f64>, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [x, y, theta] = parts.as_slice() else {
        return Err(format!(
            "expected three numbers X,Y,THETA separated by commas, got {} field(s)",
            parts.len()
        ));
    };
    let number = |name: &str, text: &str| -> Result<f64, String> {
        let v: f64 = text
            .parse()
            .map_err(|_| format!("{name} = {text:?} is not a number"))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("{name} = {text} is not finite"))
        }
    };
    Ok(Pose::new(
        number("x", x)?,
        number("y", y)?,
        number("theta", theta)?,
    ))
}
