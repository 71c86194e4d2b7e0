//! `robustness` and `robustness merge`: the Monte Carlo sweep of a scenario's `[robustness]`
//! table, whole or in shards, and the merge of shards (proofs/robustness.md).

use std::fmt::Write as _;
use std::fs;
use std::path::{Path as FsPath, PathBuf};

use anyhow::anyhow;

use sordalen::robustness::{
    self as rob, Header, MergeError, Merger, Part, RunRecord, Shard, Study,
};
use sordalen::sweep;

use super::{load, progress};
use crate::error::{Failure, input, other};
use crate::output::{Output, output, write_outputs};

/// The outputs of `robustness` and `robustness merge` from the sorted records of a sweep.
pub(crate) fn robustness_outputs(
    header: &Header,
    shard: Option<Shard>,
    records: &[RunRecord],
    out: &FsPath,
) -> Result<(Vec<Output>, String), Failure> {
    let files = rob::files(header, shard, records).map_err(|e| match e {
        rob::FilesError::Json(e) => other(e),
        rob::FilesError::Figure(e) => input(anyhow!(
            "{}: the sweep cannot be drawn: {e}",
            header.scenario
        )),
    })?;
    let outputs = vec![
        output("runs.csv", files.runs_csv),
        output("cells.json", files.cells_json),
        output("robustness.svg", files.svg),
    ];
    let mut table = rob::table(header, records);
    let shard_note = shard.map_or_else(String::new, |s| format!(" (shard {}/{})", s.k, s.n));
    let _ = writeln!(
        table,
        "{}: {} runs in {} cells{shard_note}; h_max = {:?} s; wrote runs.csv, cells.json, robustness.svg to {}",
        header.scenario,
        records.len(),
        header.axes.cells().len(),
        header.h_max,
        out.display()
    );
    Ok((outputs, table))
}

pub(crate) fn robustness(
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
    let plan = scenario.sweep_plan();
    let header = Header::new(&name, &plan, &sweep);
    let study = Study::new(&plan, &sweep);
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
pub(crate) fn read_shard(dir: &FsPath) -> Result<Part, Failure> {
    let read = |name: &str| {
        let p = dir.join(name);
        fs::read_to_string(&p).map_err(|e| input(anyhow!("cannot read {}: {e}", p.display())))
    };
    let cells_json = read("cells.json")?;
    let (header, shard) = rob::read_cells_header(&cells_json)
        .map_err(|e| input(anyhow!("{}: {e}", dir.join("cells.json").display())))?;
    let records = rob::parse_runs_csv(&read("runs.csv")?)
        .map_err(|e| input(anyhow!("{}: {e}", dir.join("runs.csv").display())))?;
    Ok(Part {
        header,
        shard,
        records,
    })
}

/// `robustness merge`: the checks and the merge are [`rob::Merger`]'s, each directory read and
/// checked in turn; a failure names the directory.
pub(crate) fn merge(dirs: &[PathBuf], out: &FsPath) -> Result<(), Failure> {
    let failed = |e: MergeError| {
        input(anyhow!(
            e.message(|i| dirs[i].display().to_string(), "directories")
        ))
    };
    let mut merger = Merger::new();
    for dir in dirs {
        merger.add(read_shard(dir)?).map_err(failed)?;
    }
    let merged = merger.finish().map_err(failed)?;
    let (outputs, table) = robustness_outputs(&merged.header, None, &merged.records, out)?;
    write_outputs(out, &outputs, &table)
}
