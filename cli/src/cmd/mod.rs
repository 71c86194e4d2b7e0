//! The commands, one a module, and what several of them share: loading a scenario file, the
//! progress bar, the final error of a run.

pub(crate) mod check;
pub(crate) mod demo;
pub(crate) mod eval;
pub(crate) mod plan;
pub(crate) mod robustness;
pub(crate) mod simulate;

use std::fs;
use std::io::{self, IsTerminal, Read as _};
use std::path::Path as FsPath;

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use sordalen::Pose;
use sordalen::scenario::{self, Scenario, ScenarioError};
use sordalen::sim::Outcome;

use crate::error::{Failure, input};

pub(crate) fn load(file: &FsPath) -> Result<Scenario, Failure> {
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
    // Pose files of a `[dense]` table are read relative to the scenario file's directory.
    let dir = file
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(FsPath::new("."));
    Scenario::from_toml_in(&text, dir).map_err(invalid)
}

pub(crate) fn pose_array(p: &Pose<f64>) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

/// Distance to the goal \[m\] and |heading error| \[rad\] of the last pose.
pub(crate) fn final_error(outcome: &Outcome, goal: &Pose<f64>) -> (f64, f64) {
    scenario::pose_error(&outcome.final_pose(), goal)
}

pub(crate) fn progress(len: usize) -> ProgressBar {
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
