//! `plan`: the `[[waypoints]]` form of a route scenario or of a dense one (proofs/cli.md §10,
//! §11).

use std::path::Path as FsPath;

use anyhow::anyhow;

use super::check::fit_lines;
use super::load;
use crate::error::{Failure, input};
use crate::output::{output, print, write_outputs};

/// Loads a route scenario or a dense one and writes its `[[waypoints]]` form
/// (`Scenario::to_waypoints_toml`), which `simulate` runs as the route or dense scenario
/// (proofs/cli.md §10, §11): to stdout, or to `out` through a temporary file in its directory
/// and a rename, so a failure leaves no file. A dense scenario's form starts with comment lines
/// saying what the fit did (`fit_lines`).
pub(crate) fn plan(file: &FsPath, out: Option<&FsPath>) -> Result<(), Failure> {
    let scenario = load(file)?;
    if scenario.route().is_none() {
        return Err(input(anyhow!(
            "{}: route: the scenario has no [[route]] to plan and no [dense] path to fit",
            file.display()
        )));
    }
    let fit = scenario.dense().map_or_else(String::new, |dense| {
        fit_lines(&scenario, dense)
            .iter()
            .map(|l| format!("# {l}\n"))
            .collect()
    });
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
        "# Planned by `sordalen plan` from {}.\n{fit}{merges}\n{}",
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
        "{}: {} waypoints, wrote {}\n{fit}{merges}",
        file.display(),
        scenario.waypoints().len() + 1,
        out.display()
    );
    write_outputs(dir, &[output(&name, text)], &summary)
}
