//! `sordalen`: the figures of the paper, scenario simulation, path checks and one-shot evaluation
//! of the control law, from the command line.
//!
//! Exit codes: 0 success; 2 invalid input (bad flags; a missing, unreadable, malformed or invalid
//! scenario, or one whose run leaves the bounds of the proofs or cannot be drawn), with one line
//! `error: …` on stderr; 1 any other failure (an output directory that cannot be written, stdout
//! closed or full). `check` and `simulate` share one validation, `prepare` (proofs/cli.md §8).
//! Outputs are built in memory first, staged, the summary printed, and only then moved into place
//! (proofs/cli.md §3).

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt::Write as _;
use std::fs;
use std::io::{self, IsTerminal, Read as _, Write};
use std::path::{Path as FsPath, PathBuf};
use std::process::ExitCode;

use anyhow::anyhow;
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use sordalen::path::Profile;
use sordalen::plot::{self, Run};
use sordalen::robustness::{self as rob, Header, Report, RunRecord, Shard, Study};
use sordalen::scenario::{self, Scenario, ScenarioError};
use sordalen::sequencer::Config;
use sordalen::sim::{self, Mode, Outcome, Settings};
use sordalen::sweep;
use sordalen::{Gains, PointLaw, Pose, circle, error_frame, law, wrap_angle};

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
    /// Plan the `[[route]]` of a scenario file and write the equivalent `[[waypoints]]`
    /// scenario (to stdout, or to FILE with --out).
    Plan {
        /// The scenario file (TOML) with `[[route]]` poses and a `[planner]` table.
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

/// γ and k of Fig. 4 (Section II).
const FIG4_GAMMA: f64 = 1.35;
const FIG4_K: f64 = 4.60;
/// Number of initial poses of Fig. 4, evenly spaced on the unit circle.
const FIG4_RUNS: usize = 16;
/// Fig. 4 runs: continuous RK4 with 1 ms steps, for at most 30 s (all arrive in about 15 s).
const FIG4_SETTINGS: Settings = Settings {
    duration: 30.0,
    mode: Mode::Continuous { step: 1e-3 },
    noise: None,
};
/// At most this many samples of each Fig. 4 run go to fig4.csv ([`plot::downsample`]).
const FIG4_CSV_POINTS: usize = 1_000;
/// At most this many samples of the corridor go to fig5.csv and fig6.csv.
const CORRIDOR_CSV_POINTS: usize = 5_000;
/// The corridor of Fig. 5, the shipped scenario file.
const CORRIDOR: &str = include_str!("../../scenarios/corridor.toml");
/// A heading mismatch above this \[rad\] is reported by `check` (the corridor's are below 1e-15).
const HEADING_MISMATCH_TOL: f64 = 1e-9;

/// A failure and the exit code it maps to.
#[derive(Debug)]
enum Failure {
    /// Invalid input: exit code 2.
    Input(anyhow::Error),
    /// Anything else: exit code 1.
    Other(anyhow::Error),
}

/// A run that cannot be drawn: the figure and the plotter's reason (proofs/cli.md §8). Invalid
/// input, exit code 2, as every failure of [`prepare`].
#[derive(Debug)]
struct Undrawable {
    /// The figure and the plotter's reason.
    what: String,
}

impl std::fmt::Display for Undrawable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "simulation: the run cannot be drawn: {}", self.what)
    }
}

fn input(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Input(e.into())
}

fn other(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Other(e.into())
}

/// Prints `error: <message>` on one line of stderr ([`one_line`]).
fn report(message: &str) {
    let _ = writeln!(io::stderr().lock(), "error: {}", one_line(message));
}

/// `message` on one line for a terminal (proofs/cli.md §2): whitespace runs become one space,
/// every other control character is escaped (`\u{1b}`), and a number printed in full decimal
/// (`1e100` as 101 digits, `5e-324` as 327) is shortened to its shortest round-trip form.
fn one_line(message: &str) -> String {
    let line = message.split_whitespace().collect::<Vec<_>>().join(" ");
    let escaped: String = line
        .chars()
        .flat_map(|c| {
            let e: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            e
        })
        .collect();
    shorten_numbers(&escaped)
}

/// Replaces each number of `text` printed in full decimal by `{}` (for example
/// `0.0000001`, or 1e100 as its 101 digits) by its shortest round-trip form `{:?}` when that is
/// shorter (`1e-7`, `1e100`).
fn shorten_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let mut copied = 0;
    while i < b.len() {
        if !b[i].is_ascii_digit() || (i > 0 && word(b[i - 1])) {
            i += 1;
            continue;
        }
        let start = i;
        let digits = |mut j: usize| {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            j
        };
        let mut j = digits(i);
        if j + 1 < b.len() && b[j] == b'.' && b[j + 1].is_ascii_digit() {
            j = digits(j + 1);
        }
        if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
            let k = if j + 1 < b.len() && (b[j + 1] == b'-' || b[j + 1] == b'+') {
                j + 2
            } else {
                j + 1
            };
            if k < b.len() && b[k].is_ascii_digit() {
                j = digits(k);
            }
        }
        i = j;
        if j < b.len() && word(b[j]) && b[j] != b'.' {
            continue;
        }
        let token = &text[start..j];
        let Ok(x) = token.parse::<f64>() else {
            continue;
        };
        // Only a number that `{}` printed (its exact decimal form) is reprinted: an integer
        // count or a seed that no f64 prints that way stays as it is.
        let short = format!("{x:?}");
        if x.is_finite() && short.len() < token.len() && format!("{x}") == token {
            out.push_str(&text[copied..start]);
            out.push_str(&short);
            copied = j;
        }
    }
    out.push_str(&text[copied..]);
    out
}

/// Whether stdout can take the output (proofs/cli.md §2). A closed fd 1 is not an error to
/// Rust's standard library: at start-up it opens /dev/null read-write in its place, and writes
/// then succeed. That descriptor is recognised on Linux by its target and its access mode (a
/// shell's `> /dev/null` opens it write-only).
fn stdout_closed() -> bool {
    let target = fs::read_link("/proc/self/fd/1");
    let flags = fs::read_to_string("/proc/self/fdinfo/1");
    match (target, flags) {
        (Ok(target), Ok(info)) => {
            let mode = info
                .lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok());
            // O_ACCMODE = 3, O_RDWR = 2.
            target == FsPath::new("/dev/null") && mode.is_some_and(|m| m & 3 == 2)
        }
        _ => false,
    }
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

/// Help and version go to stdout with exit code 0; every other clap error becomes one line
/// `error: …` (clap's message without its usage and tips) and exit code 2.
fn clap_failure(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = write!(io::stdout().lock(), "{}", e.render());
        return ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect();
    let message = message.join(" ");
    let message = message.strip_prefix("error:").unwrap_or(&message).trim();
    let message = if matches!(
        e.kind(),
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand
    ) {
        "a command is required: demo, simulate, check, plan, eval or robustness (see --help)"
    } else {
        message
    };
    report(message);
    ExitCode::from(2)
}

fn run(cli: Cli) -> Result<(), Failure> {
    match cli.command {
        Command::Demo { out } => demo(&out),
        Command::Simulate { scenario, out } => simulate(&scenario, &out),
        Command::Check { scenario } => check(&scenario),
        Command::Plan { scenario, out } => plan(&scenario, out.as_deref()),
        Command::Eval {
            pose,
            reference,
            gamma,
            k,
        } => eval(pose, reference, gamma, k),
        Command::Robustness {
            merge: Some(RobustnessCommand::Merge { dirs, out }),
            ..
        } => robustness_merge(&dirs, &out),
        Command::Robustness {
            scenario,
            out,
            runs,
            shard,
            ..
        } => robustness(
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

/// Writes `text` to stdout; a closed or full stdout is an "other" failure.
fn print(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| other(anyhow!("cannot write to stdout: {e}")))
}

fn load(file: &FsPath) -> Result<Scenario, Failure> {
    let unreadable = |e: io::Error| input(anyhow!("cannot read scenario {}: {e}", file.display()));
    let invalid = |e: ScenarioError| input(anyhow!("{}: {e}", file.display()));
    // Read at most one byte past the limit: memory stays linear in the limit, not the file.
    let mut bytes = Vec::new();
    fs::File::open(file)
        .and_then(|f| {
            io::Read::take(f, scenario::MAX_TEXT_BYTES as u64 + 1).read_to_end(&mut bytes)
        })
        .map_err(unreadable)?;
    if bytes.len() > scenario::MAX_TEXT_BYTES {
        return Err(invalid(ScenarioError::TooLong {
            bytes: fs::metadata(file).map_or(bytes.len(), |m| {
                usize::try_from(m.len()).unwrap_or(usize::MAX)
            }),
            limit: scenario::MAX_TEXT_BYTES,
        }));
    }
    let text = String::from_utf8(bytes).map_err(|_| {
        unreadable(io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ))
    })?;
    Scenario::from_toml(&text).map_err(invalid)
}

// ---------------------------------------------------------------------------------------------
// Outputs: all in memory, then temporary files, then renames (proofs/cli.md §3).

/// One output file: its name in the output directory and its bytes.
struct Output {
    name: String,
    bytes: Vec<u8>,
}

fn output(name: &str, text: String) -> Output {
    Output {
        name: name.to_owned(),
        bytes: text.into_bytes(),
    }
}

/// The directories `create_dir_all(dir)` would create, deepest first.
fn missing_dirs(dir: &FsPath) -> Vec<PathBuf> {
    dir.ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && fs::symlink_metadata(d).is_err())
        .map(FsPath::to_path_buf)
        .collect()
}

/// Writes every output to a temporary file `.NAME.PID.tmp` in `dir` (created if need be), then
/// writes `summary` to stdout, and only when all of that succeeded renames each file onto
/// `NAME`. On a failure before the renames every temporary file is removed, the directories it
/// created are removed again, and no file named `NAME` is touched (proofs/cli.md §3).
fn write_outputs(dir: &FsPath, outputs: &[Output], summary: &str) -> Result<(), Failure> {
    let fail = |what: String, e: io::Error| other(anyhow!("{what}: {e}"));
    let created = missing_dirs(dir);
    let remove_created = || {
        for d in &created {
            let _ = fs::remove_dir(d);
        }
    };
    fs::create_dir_all(dir).map_err(|e| {
        remove_created();
        fail(
            format!("cannot create output directory {}", dir.display()),
            e,
        )
    })?;
    let pid = std::process::id();
    let mut written: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(outputs.len());
    let cleanup = |written: &[(PathBuf, PathBuf)]| {
        for (tmp, _) in written {
            let _ = fs::remove_file(tmp);
        }
        remove_created();
    };
    for o in outputs {
        let tmp = dir.join(format!(".{}.{pid}.tmp", o.name));
        let dest = dir.join(&o.name);
        written.push((tmp.clone(), dest.clone()));
        let result = (|| -> io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&o.bytes)?;
            f.sync_all()
        })();
        if let Err(e) = result {
            cleanup(&written);
            return Err(fail(format!("cannot write {}", tmp.display()), e));
        }
    }
    // stdout is part of the output: the summary is written before any file is replaced.
    if let Err(e) = print(summary) {
        cleanup(&written);
        return Err(e);
    }
    // A directory in the way would make its rename fail after others succeeded: check first.
    if let Some((_, dest)) = written.iter().find(|(_, dest)| dest.is_dir()) {
        cleanup(&written);
        return Err(other(anyhow!(
            "cannot write {}: a directory is in the way",
            dest.display()
        )));
    }
    for (k, (tmp, dest)) in written.iter().enumerate() {
        if let Err(e) = fs::rename(tmp, dest) {
            for (tmp, _) in &written[k..] {
                let _ = fs::remove_file(tmp);
            }
            let done: Vec<&str> = outputs[..k].iter().map(|o| o.name.as_str()).collect();
            return Err(fail(
                format!(
                    "cannot move {} onto {} (already replaced: [{}])",
                    tmp.display(),
                    dest.display(),
                    done.join(", ")
                ),
                e,
            ));
        }
    }
    // Make the renames durable where the platform can sync a directory (best effort).
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

fn pose_array(p: &Pose<f64>) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

/// The trajectory as CSV `t,x,y,theta,v,omega,index,phase`, for the samples `keep` (all if None).
fn trajectory_csv(outcome: &Outcome, keep: Option<&[usize]>) -> String {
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

fn switches_csv(outcome: &Outcome) -> String {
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

/// Distance to the goal \[m\] and |heading error| \[rad\] of the last pose.
fn final_error(outcome: &Outcome, goal: &Pose<f64>) -> (f64, f64) {
    let q = outcome.final_pose();
    (
        (q.x - goal.x).hypot(q.y - goal.y),
        wrap_angle(q.theta - goal.theta).abs(),
    )
}

fn plot_error(what: &str) -> impl Fn(plot::PlotError) -> Failure + '_ {
    move |e| other(anyhow!("{what}: {e}"))
}

// ---------------------------------------------------------------------------------------------
// simulate

/// The contents of summary.json.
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
struct LimitsSummary {
    v_max: Option<f64>,
    omega_max: Option<f64>,
    accel_max: Option<f64>,
    alpha_max: Option<f64>,
}

/// The fraction of [0, T] during which a limit changed the law's command, and the smallest time
/// scale s over the samples in [0, T], with T the arrival time or the last sample's time
/// (proofs/cli.md §4). Each sample's command is taken to hold until the next sample: exact for
/// the sampled mode, the left-point rule over each RK4 step in the continuous one.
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

/// A scenario that passed every check `simulate` makes, run, with its outputs in memory.
struct Prepared {
    scenario: Scenario,
    outputs: Vec<Output>,
    /// The line `simulate` prints.
    summary: String,
}

/// Everything `simulate` does short of writing: load and validate the file
/// ([`Scenario::from_toml`], which calls [`Scenario::validate`]), run it ([`Scenario::run`], which
/// rejects a run that left the bounds of the proofs), and build the six outputs, drawing
/// included. `check` calls it too, so what `simulate` rejects as input `check` rejects with the
/// same message (proofs/cli.md §8). Every failure here is invalid input: exit 2.
fn prepare(file: &FsPath, out: &FsPath) -> Result<Prepared, Failure> {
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
    let (mode, step) = match settings.mode {
        Mode::Continuous { step } => ("continuous", step),
        Mode::Sampled { period } => ("sampled", period),
    };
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
        arrival_measured_distance: outcome
            .arrival_measured
            .map(|q| (q.x - goal.x).hypot(q.y - goal.y)),
        arrival_measured_heading_error: outcome
            .arrival_measured
            .map(|q| wrap_angle(q.theta - goal.theta).abs()),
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

/// Prints each warning as one line `warning: …` on stderr.
fn warn(warnings: &[String]) {
    let mut err = io::stderr().lock();
    for w in warnings {
        let _ = writeln!(err, "warning: {}", one_line(w));
    }
}

fn simulate(file: &FsPath, out: &FsPath) -> Result<(), Failure> {
    let prepared = prepare(file, out)?;
    warn(&prepared.scenario.warnings());
    write_outputs(out, &prepared.outputs, &prepared.summary)
}

// ---------------------------------------------------------------------------------------------
// plan

/// Loads a route scenario and writes its `[[waypoints]]` form (`Scenario::to_waypoints_toml`),
/// which `simulate` runs as the route scenario (proofs/cli.md §10): to stdout, or to `out`
/// through a temporary file in its directory and a rename, so a failure leaves no file.
fn plan(file: &FsPath, out: Option<&FsPath>) -> Result<(), Failure> {
    let scenario = load(file)?;
    if scenario.route().is_none() {
        return Err(input(anyhow!(
            "{}: route: the scenario has no [[route]] to plan",
            file.display()
        )));
    }
    // The route poses the planner merged (proofs/route.md §11): each with the waypoint that
    // stands for it and how far it is, as comment lines and in the summary.
    let merges = scenario.route().map_or_else(String::new, |route| {
        route
            .merges()
            .iter()
            .map(|g| {
                format!(
                    "# route[{}] is merged into p_{}: {:.3e} m and {:.3e} rad away ({}; resolution length {:.3e} m at {} Hz)\n",
                    g.index,
                    g.waypoint,
                    g.distance,
                    g.heading,
                    if g.skipped {
                        "the curve skips it"
                    } else {
                        "the curve passes through it"
                    },
                    route.resolution_length(),
                    route.rate()
                )
            })
            .collect()
    });
    let text = format!(
        "# Planned by `sordalen plan` from {}.\n{merges}\n{}",
        file.file_name().map_or_else(
            || file.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        ),
        scenario.to_waypoints_toml()
    );
    let Some(out) = out else {
        return print(&text);
    };
    let Some(name) = out.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return Err(input(anyhow!("--out {}: not a file name", out.display())));
    };
    let dir = out
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(FsPath::new("."));
    let summary = format!(
        "{}: {} waypoints, wrote {}\n{merges}",
        file.display(),
        scenario.waypoints().len() + 1,
        out.display()
    );
    write_outputs(dir, &[output(&name, text)], &summary)
}

// ---------------------------------------------------------------------------------------------
// check

/// √(1 + π²/4): the bound on |b1| (circle-map.md §2).
fn b1_bound() -> f64 {
    (1.0 + PI * PI / 4.0).sqrt()
}

fn check(file: &FsPath) -> Result<(), Failure> {
    // The same validation, run and drawing as `simulate` (proofs/cli.md §8); nothing is written.
    let scenario = prepare(file, FsPath::new("out"))?.scenario;
    let (text, mut warnings) = check_report(&scenario, &file.display().to_string());
    warnings.extend(scenario.warnings());
    warn(&warnings);
    print(&text)
}

/// The report of `check` and its warnings (proofs/cli.md §6, proofs/sequencer.md §6).
fn check_report(scenario: &Scenario, name: &str) -> (String, Vec<String>) {
    let gains = scenario.gains();
    let (gamma, k) = (gains.gamma(), gains.k());
    let config = scenario.config();
    let c = b1_bound();
    let mut s = String::new();
    let mut warnings = Vec::new();
    let poses = scenario.poses();
    let n = poses.len();
    let a0 = scenario.start_arc_length();
    let feedback_b2v = gamma * c * PI;
    let limits = scenario.limits();
    let _ = writeln!(s, "{name}: valid");
    let _ = writeln!(
        s,
        "gains: gamma = {gamma:?} 1/s, k = {k:?} 1/s, lambda_start = {:?} 1/s, overrun = {:?} s",
        config.lambda_start, config.overrun
    );
    let Some(path) = scenario.path() else {
        let _ = writeln!(
            s,
            "point stabilisation (Section II law, eqs. (14)-(15)) to p1 = {:?}",
            pose_array(&poses[0])
        );
        let _ = writeln!(s, "a(0) = {a0:?} m");
        let _ = writeln!(
            s,
            "bounds (closed-loop.md §4): |v| <= gamma*sqrt(1+pi^2/4)*|a| = {:?}*|a| <= {:?} m/s, \
             |omega| <= gamma*sqrt(1+pi^2/4)*pi + k*pi = {:?} rad/s",
            gamma * c,
            gamma * c * a0.abs(),
            feedback_b2v + k * PI
        );
        limited_bounds(
            &mut s,
            &limits,
            Some(gamma * c * a0.abs()),
            feedback_b2v + k * PI,
        );
        return (s, warnings);
    };
    let legs: Vec<_> = (2..=n).filter_map(|i| path.leg(i)).collect();
    let d: Vec<String> = legs.iter().map(|l| format!("{:?}", l.d)).collect();
    let _ = writeln!(
        s,
        "path: n = {n} poses; leg 1 from the start to p1, leg i from p(i-1) to p(i)"
    );
    let _ = writeln!(s, "d = [{}]", d.join(", "));
    let _ = writeln!(
        s,
        "leg 1 (start -> p1): law of eq. (22), a(0) = {a0:?} m\n  \
         feedback:  |v| <= {:?}*|a| <= {:?} m/s, |b2 v| <= {feedback_b2v:?} rad/s, \
         |omega| <= {:?} rad/s",
        gamma * c,
        gamma * c * a0.abs(),
        feedback_b2v + k * PI
    );
    limited_bounds(
        &mut s,
        &limits,
        Some(gamma * c * a0.abs()),
        feedback_b2v + k * PI,
    );
    for leg in &legs {
        let i = leg.index;
        let _ = write!(
            s,
            "leg {i} (p{} -> p{i}): d_{} = {:?} m, ",
            i - 1,
            i - 1,
            leg.d
        );
        if leg.dwell > 0.0 {
            let _ = write!(s, "stand-still {:?} s, ", leg.dwell);
        }
        let mut profile = false;
        match leg.profile {
            Profile::Cubic { tau_f } => {
                profile = true;
                let _ = writeln!(
                    s,
                    "cubic eqs. (19)-(20) from v = {:?} to {:?} m/s, tau_f = {tau_f:?} s",
                    leg.v_prev, leg.v_next
                );
            }
            Profile::Cubics { v_mid, tau_f, .. } => {
                profile = true;
                let _ = writeln!(
                    s,
                    "cubics from v = {:?} through {v_mid:?} to {:?} m/s, tau_f = {tau_f:?} s",
                    leg.v_prev, leg.v_next
                );
            }
            Profile::Approach => {
                let _ = writeln!(s, "from rest to rest, law of eq. (22)");
            }
            Profile::Terminal { delta, lambda } => {
                let _ = writeln!(
                    s,
                    "terminal eq. (24) from v = {:?} m/s, delta = {delta:?}, lambda = {lambda:?} 1/s",
                    leg.v_prev
                );
            }
            Profile::TerminalFromRest => {
                let _ = writeln!(s, "terminal from rest, law of eq. (22)");
            }
            Profile::Cruise { v_cruise, w, .. } => {
                let _ = writeln!(
                    s,
                    "terminal cruise at {v_cruise:?} m/s, then eq. (14) below |a| = {:?} m",
                    (1.0 - w) * v_cruise / gamma
                );
            }
        }
        if profile {
            let v_max = leg.v_prev.abs().max(leg.v_next.abs());
            let b2v = PI * v_max / leg.eps;
            let _ = writeln!(
                s,
                "  profile:   |v| <= {v_max:?} m/s, |b2 v| < pi*{v_max:?}/{:?} = {b2v:?} rad/s, \
                 |omega| < {:?} rad/s",
                leg.eps,
                b2v + k * PI
            );
            limited_bounds(&mut s, &limits, Some(v_max), b2v + k * PI);
        }
        let _ = writeln!(
            s,
            "  feedback:  |v| <= {:?}*|a| ({:?} m/s at |a| = |d_{}|), |b2 v| <= {feedback_b2v:?} \
             rad/s, |omega| <= {:?} rad/s",
            gamma * c,
            gamma * c * leg.d.abs(),
            i - 1,
            feedback_b2v + k * PI
        );
        // |v| <= gamma*sqrt(1+pi^2/4)*|a| on the feedback phases has no fixed bound: |a| at the
        // phase's start depends on the trajectory.
        limited_bounds(&mut s, &limits, None, feedback_b2v + k * PI);
    }
    limits_line(&mut s, &limits, scenario.settings().mode);
    for i in 1..n {
        if let Some(alpha) = path
            .heading_mismatch(i)
            .filter(|a| a.abs() > HEADING_MISMATCH_TOL)
        {
            warnings.push(format!(
                "waypoints[{i}]: heading mismatch alpha = {alpha:?} rad: theta_{i} is not the \
                 tangent of the circle through p{i} to p{}, so the arc is not invariant",
                i + 1
            ));
        }
    }
    (s, warnings)
}

/// The line `  limited: …` under a phase's bounds (proofs/cli.md §6): with velocity limits, |v|
/// and |ω| are bounded by the smaller of the law's bound (`v_law`, `None` where it has no fixed
/// value) and the limit, and the line says which one binds. Under an acceleration limit the
/// command may lag the law's (where the limits win over the curvature), so there only the limits
/// are claimed. Nothing without velocity limits.
fn limited_bounds(s: &mut String, limits: &sordalen::Limits<f64>, v_law: Option<f64>, w_law: f64) {
    let lagging = limits.limits_acceleration();
    let one = |name: &str, max: Option<f64>, law: Option<f64>, unit: &str| {
        let max = max?;
        Some(match law {
            _ if lagging => format!("|{name}| <= {max:?} {unit} ({name}_max)"),
            Some(law) if law <= max => format!(
                "|{name}| <= {law:?} {unit} (the law's bound binds; {name}_max = {max:?} {unit})"
            ),
            Some(law) => format!(
                "|{name}| <= {max:?} {unit} ({name}_max binds; the law's bound is {law:?} {unit})"
            ),
            None => format!("|{name}| <= {max:?} {unit} ({name}_max binds)"),
        })
    };
    let parts: Vec<String> = [
        one("v", limits.v_max(), v_law, "m/s"),
        one("omega", limits.omega_max(), Some(w_law), "rad/s"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !parts.is_empty() {
        let note = if lagging {
            "; the law's bounds hold where the curvature is kept"
        } else {
            ""
        };
        let _ = writeln!(s, "  limited:   {}{note}", parts.join(", "));
    }
}

/// The line `limits: …` of `check` (proofs/cli.md §6): the limits of the `[limits]` table and the
/// bounds they make hard at every sample; nothing without limits.
fn limits_line(s: &mut String, limits: &sordalen::Limits<f64>, mode: Mode) {
    if limits.is_none() {
        return;
    }
    let mut hard = Vec::new();
    if let Some(v) = limits.v_max() {
        hard.push(format!("|v| <= v_max = {v:?} m/s"));
    }
    if let Some(w) = limits.omega_max() {
        hard.push(format!("|omega| <= omega_max = {w:?} rad/s"));
    }
    if let Mode::Sampled { period } = mode {
        if let Some(a) = limits.accel_max() {
            hard.push(format!(
                "|dv| <= accel_max*h = {a:?}*{period:?} = {:?} m/s",
                a * period
            ));
        }
        if let Some(al) = limits.alpha_max() {
            hard.push(format!(
                "|d omega| <= alpha_max*h = {al:?}*{period:?} = {:?} rad/s",
                al * period
            ));
        }
    }
    let _ = writeln!(
        s,
        "limits (proofs/limits.md): at every sample {}; where a limit binds the command is the \
         law's scaled by one factor s, which keeps its curvature (where an acceleration limit \
         and the curvature conflict, the limits win), and the controller's clock advances by \
         s*dt",
        hard.join(", ")
    );
}

// ---------------------------------------------------------------------------------------------
// eval

/// The output of `eval`: the error frame (eqs. (2)–(3)), the circle map (eqs. (6)–(13)) and the
/// command of the point law (eqs. (14)–(15)).
#[derive(Serialize)]
struct Evaluation {
    xe: f64,
    ye: f64,
    theta_e: f64,
    theta_d: f64,
    a: f64,
    alpha: f64,
    b1: f64,
    b2: f64,
    v: f64,
    omega: f64,
}

fn eval(pose: Pose<f64>, reference: Pose<f64>, gamma: f64, k: f64) -> Result<(), Failure> {
    let gains = Gains::new(gamma, k).map_err(|e| {
        let flag = match e {
            sordalen::GainsError::Gamma { .. } => "--gamma",
            sordalen::GainsError::K { .. } => "--k",
        };
        input(anyhow!("{flag}: {e}"))
    })?;
    let q_e = error_frame(&pose, &reference);
    if !(q_e.x_e.is_finite() && q_e.y_e.is_finite() && q_e.theta_e.is_finite()) {
        return Err(input(anyhow!(
            "--pose, --reference: the error q_e = T(theta_r)(q - q_r) overflows \
             (x_e = {:?}, y_e = {:?}, theta_e = {:?}); the poses are too far apart",
            q_e.x_e,
            q_e.y_e,
            q_e.theta_e
        )));
    }
    let z = circle::eval(&q_e);
    let u = law::point_command(&gains, &z);
    let e = Evaluation {
        xe: q_e.x_e,
        ye: q_e.y_e,
        theta_e: q_e.theta_e,
        theta_d: z.theta_d,
        a: z.a,
        alpha: z.alpha,
        b1: z.b1,
        b2: z.b2,
        v: u.v,
        omega: u.omega,
    };
    print(&(serde_json::to_string(&e).map_err(other)? + "\n"))
}

// ---------------------------------------------------------------------------------------------
// demo

fn progress(len: usize) -> ProgressBar {
    let target = if io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(len as u64), target);
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} runs") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message("simulating");
    bar
}

/// One row of the demo table.
struct Row {
    label: String,
    outcome: Outcome,
    goal: Pose<f64>,
}

fn demo(out: &FsPath) -> Result<(), Failure> {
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
                    let law = PointLaw::new(gains, origin);
                    let run = sim::run_point(law, Config::default(), start, &FIG4_SETTINGS);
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

// ---------------------------------------------------------------------------------------------
// robustness

/// The outputs of `robustness` and `robustness merge` from the sorted records of a sweep.
fn robustness_outputs(
    header: &Header,
    shard: Option<Shard>,
    records: &[RunRecord],
    out: &FsPath,
) -> Result<(Vec<Output>, String), Failure> {
    let cells = header.axes.cells();
    let report = Report::new(header.clone(), shard, records);
    let json = serde_json::to_string_pretty(&report).map_err(other)? + "\n";
    let svg = rob::figure::svg(&report).map_err(|e| {
        input(anyhow!(
            "{}: the sweep cannot be drawn: {e}",
            header.scenario
        ))
    })?;
    let outputs = vec![
        output("runs.csv", rob::runs_csv(&cells, records)),
        output("cells.json", json),
        output("robustness.svg", svg),
    ];
    let mut table = rob::table(header, records);
    let shard_note = shard.map_or_else(String::new, |s| format!(" (shard {}/{})", s.k, s.n));
    let _ = writeln!(
        table,
        "{}: {} runs in {} cells{shard_note}; h_max = {:?} s; wrote runs.csv, cells.json, robustness.svg to {}",
        header.scenario,
        records.len(),
        cells.len(),
        header.h_max,
        out.display()
    );
    Ok((outputs, table))
}

fn robustness(
    file: &FsPath,
    out: &FsPath,
    runs: Option<usize>,
    shard: Option<Shard>,
) -> Result<(), Failure> {
    let scenario = load(file)?;
    let Some(sweep) = scenario.robustness() else {
        return Err(input(anyhow!(
            "{}: robustness: missing (a [robustness] table is required)",
            file.display()
        )));
    };
    let mut sweep = sweep.clone();
    if let Some(n) = runs {
        let cells = sweep.cells();
        if n == 0 || n > sweep::MAX_RUNS_PER_CELL || n.saturating_mul(cells) > sweep::MAX_RUNS {
            return Err(input(anyhow!(
                "--runs: {n} is out of range (an integer from 1 to {}, and at most {:e} runs \
                 in all: the sweep has {cells} cells)",
                sweep::MAX_RUNS_PER_CELL,
                sweep::MAX_RUNS as f64
            )));
        }
        sweep.runs = n;
    }
    let name = file.file_name().map_or_else(
        || file.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    let header = Header::new(&name, &scenario, &sweep);
    let study = Study::new(&scenario, &sweep);
    let cells = header.axes.cells();
    let total = rob::shard_len(cells.len() * sweep.runs, shard);
    let bar = progress(total);
    let records = rob::run_sweep(&study, &cells, sweep.runs, sweep.seed, shard, &|| {
        bar.inc(1)
    });
    bar.finish_and_clear();
    let (outputs, table) = robustness_outputs(&header, shard, &records, out)?;
    write_outputs(out, &outputs, &table)
}

/// Reads one shard's directory: its report's header and shard, and its records.
fn read_shard(dir: &FsPath) -> Result<(Header, Option<Shard>, Vec<RunRecord>), Failure> {
    let read = |name: &str| {
        let p = dir.join(name);
        fs::read_to_string(&p).map_err(|e| input(anyhow!("cannot read {}: {e}", p.display())))
    };
    /// What a merge needs of cells.json: the sweep and the shard, not the statistics.
    #[derive(serde::Deserialize)]
    struct ShardHeader {
        #[serde(flatten)]
        header: Header,
        shard: Option<Shard>,
    }
    let cells_json = read("cells.json")?;
    let report: ShardHeader = serde_json::from_str(&cells_json)
        .map_err(|e| input(anyhow!("{}: {e}", dir.join("cells.json").display())))?;
    let records = rob::parse_runs_csv(&read("runs.csv")?)
        .map_err(|e| input(anyhow!("{}: {e}", dir.join("runs.csv").display())))?;
    Ok((report.header, report.shard, records))
}

fn robustness_merge(dirs: &[PathBuf], out: &FsPath) -> Result<(), Failure> {
    let mut header: Option<Header> = None;
    let mut seen: Vec<Option<Shard>> = Vec::new();
    let mut records = Vec::new();
    for dir in dirs {
        let (h, shard, rs) = read_shard(dir)?;
        if header.as_ref().is_some_and(|first| *first != h) {
            return Err(input(anyhow!(
                "{}: cells.json describes another sweep than {}",
                dir.display(),
                dirs[0].display()
            )));
        }
        if seen.contains(&shard) {
            return Err(input(anyhow!(
                "{}: shard {} given twice",
                dir.display(),
                shard.map_or_else(|| "(whole)".to_owned(), |s| format!("{}/{}", s.k, s.n))
            )));
        }
        header = Some(h);
        seen.push(shard);
        records.extend(rs);
    }
    let Some(header) = header else {
        return Err(input(anyhow!("merge: no directories given")));
    };
    // Either one whole sweep, or shards 1..N of one N, each once.
    let n = seen.first().copied().flatten().map_or(1, |s| s.n);
    let complete = if n == 1 {
        seen.len() == 1
    } else {
        seen.len() == n && seen.iter().all(|s| s.is_some_and(|s| s.n == n))
    };
    if !complete {
        return Err(input(anyhow!(
            "merge: the directories are not the shards 1/{n} to {n}/{n} of one sweep"
        )));
    }
    records.sort_by_key(|r| (r.cell, r.run));
    let cells = header.axes.cells().len();
    let runs = header.runs_per_cell;
    let whole = records.len() == cells * runs
        && records
            .iter()
            .enumerate()
            .all(|(j, r)| r.cell == j / runs && r.run == j % runs);
    if !whole {
        return Err(input(anyhow!(
            "merge: the shards hold {} runs, not each of the {} runs of the sweep once",
            records.len(),
            cells * runs
        )));
    }
    let (outputs, table) = robustness_outputs(&header, None, &records, out)?;
    write_outputs(out, &outputs, &table)
}
