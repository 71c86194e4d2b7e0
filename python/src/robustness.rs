//! `robustness` and `merge`: the Monte Carlo sweep of a scenario's `[robustness]` table, whole or
//! as one shard (k, n), and the merge of shards, each with the three outputs of
//! `sordalen robustness` (runs.csv, cells.json, robustness.svg) byte for byte, and the runs as
//! columns.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use sordalen::robustness::{
    self as rob, Header, MergeError, Merger, Part, RunRecord, Shard, Study,
};
use sordalen::sweep;

use crate::errors::{SordalenError, field_error, guard};
use crate::scenario::load;

/// The outputs of a sweep from its sorted records: the three files of `robustness::files`, which
/// the command line writes, and the runs as columns.
fn outputs<'py>(
    py: Python<'py>,
    header: &Header,
    shard: Option<Shard>,
    records: &[RunRecord],
) -> PyResult<Bound<'py, PyDict>> {
    let cells = header.axes.cells();
    let files = py
        .detach(|| rob::files(header, shard, records))
        .map_err(|e| match e {
            rob::FilesError::Json(e) => SordalenError::new_err(e.to_string()),
            rob::FilesError::Figure(e) => SordalenError::new_err(format!(
                "{}: the sweep cannot be drawn: {e}",
                header.scenario
            )),
        })?;
    let out = PyDict::new(py);
    out.set_item("runs_csv", files.runs_csv)?;
    out.set_item("cells_json", files.cells_json)?;
    out.set_item("svg", files.svg)?;
    out.set_item("table", rob::table(header, records))?;
    out.set_item("shard", shard.map(|s| (s.k, s.n)))?;
    let cols = PyDict::new(py);
    let f = |g: &dyn Fn(&RunRecord) -> f64| records.iter().map(g).collect::<Vec<f64>>();
    let nan = f64::NAN;
    let cell = |r: &RunRecord| &cells[r.cell];
    cols.set_item(
        "cell",
        records
            .iter()
            .map(|r| r.cell as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    cols.set_item(
        "run",
        records
            .iter()
            .map(|r| r.run as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    cols.set_item(
        "seed",
        records
            .iter()
            .map(|r| r.seed)
            .collect::<Vec<u64>>()
            .into_pyarray(py),
    )?;
    cols.set_item("period", f(&|r| cell(r).period).into_pyarray(py))?;
    cols.set_item(
        "sigma_position",
        f(&|r| cell(r).imperfections.noise_position).into_pyarray(py),
    )?;
    cols.set_item(
        "sigma_heading",
        f(&|r| cell(r).imperfections.noise_heading).into_pyarray(py),
    )?;
    cols.set_item(
        "latency",
        records
            .iter()
            .map(|r| cell(r).imperfections.latency as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    cols.set_item("s_v", f(&|r| cell(r).imperfections.s_v).into_pyarray(py))?;
    cols.set_item(
        "s_omega",
        f(&|r| cell(r).imperfections.s_omega).into_pyarray(py),
    )?;
    cols.set_item(
        "tau_a",
        f(&|r| cell(r).imperfections.tau_a).into_pyarray(py),
    )?;
    cols.set_item("start_x", f(&|r| r.start.x).into_pyarray(py))?;
    cols.set_item("start_y", f(&|r| r.start.y).into_pyarray(py))?;
    cols.set_item("start_theta", f(&|r| r.start.theta).into_pyarray(py))?;
    cols.set_item(
        "arrived",
        records
            .iter()
            .map(RunRecord::arrived)
            .collect::<Vec<bool>>()
            .into_pyarray(py),
    )?;
    cols.set_item(
        "arrival_time",
        f(&|r| r.arrival_time.unwrap_or(nan)).into_pyarray(py),
    )?;
    cols.set_item("final_distance", f(&|r| r.final_distance).into_pyarray(py))?;
    cols.set_item(
        "final_heading_error",
        f(&|r| r.final_heading_error).into_pyarray(py),
    )?;
    cols.set_item(
        "max_deviation",
        f(&|r| r.max_deviation.unwrap_or(nan)).into_pyarray(py),
    )?;
    cols.set_item(
        "eq27_ratio",
        f(&|r| r.eq27_ratio.unwrap_or(nan)).into_pyarray(py),
    )?;
    cols.set_item("max_abs_v", f(&|r| r.max_abs_v).into_pyarray(py))?;
    cols.set_item("max_abs_omega", f(&|r| r.max_abs_omega).into_pyarray(py))?;
    cols.set_item(
        "in_order",
        records
            .iter()
            .map(|r| r.in_order)
            .collect::<Vec<bool>>()
            .into_pyarray(py),
    )?;
    out.set_item("runs", cols)?;
    Ok(out)
}

/// Runs a scenario's `[robustness]` sweep, or its shard (k, n): the runs whose global index
/// j = cell*runs + run has j mod n = k - 1. The raw result, which `sordalen.robustness` wraps.
#[pyfunction]
#[pyo3(name = "_robustness", signature = (scenario, runs=None, shard=None, name=None, directory=None))]
pub fn robustness<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    runs: Option<usize>,
    shard: Option<(usize, usize)>,
    name: Option<String>,
    directory: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let shard = shard
        .map(|(k, n)| {
            if n == 0 || k == 0 || k > n {
                Err(field_error(
                    "shard",
                    format!("({k}, {n}): need 1 <= k <= n"),
                ))
            } else {
                Ok(Shard { k, n })
            }
        })
        .transpose()?;
    let loaded = load(py, scenario, name, directory)?;
    let Some(sweep) = loaded.scenario.robustness() else {
        return Err(loaded.error("robustness: missing (a [robustness] table is required)"));
    };
    let mut sweep = sweep.clone();
    if let Some(n) = runs {
        let cells = sweep.cells();
        if n == 0 || n > sweep::MAX_RUNS_PER_CELL || n.saturating_mul(cells) > sweep::MAX_RUNS {
            return Err(field_error(
                "runs",
                format!(
                    "{n} is out of range (an integer from 1 to {}, and at most {:e} runs in all: \
                     the sweep has {cells} cells)",
                    sweep::MAX_RUNS_PER_CELL,
                    sweep::MAX_RUNS as f64
                ),
            ));
        }
        sweep.runs = n;
    }
    let plan = loaded.scenario.sweep_plan();
    let header = Header::new(&loaded.name, &plan, &sweep);
    let study = Study::new(&plan, &sweep);
    let cells = header.axes.cells();
    let records = py.detach(|| {
        guard("robustness", || {
            rob::run_sweep(&study, &cells, sweep.runs, sweep.seed, shard, &|| {})
        })
    })?;
    outputs(py, &header, shard, &records)
}

/// Merges the outputs of the shards 1/n .. n/n of one sweep, given as (cells_json, runs_csv)
/// texts, into the outputs of the whole sweep, byte for byte the unsharded ones, with the checks
/// of `sordalen robustness merge` ([`rob::Merger`], the same): one sweep, each shard once, every
/// run once (proofs/python.md §2).
#[pyfunction]
#[pyo3(name = "_merge")]
pub fn merge<'py>(py: Python<'py>, parts: Vec<(String, String)>) -> PyResult<Bound<'py, PyDict>> {
    let bad = |m: String| SordalenError::new_err(m);
    let failed = |e: MergeError| bad(e.message(|i| format!("shards[{i}]"), "shards"));
    let mut merger = Merger::new();
    for (i, (cells_json, runs_csv)) in parts.iter().enumerate() {
        let (header, shard) = rob::read_cells_header(cells_json)
            .map_err(|e| bad(format!("shards[{i}]: cells.json: {e}")))?;
        let records = rob::parse_runs_csv(runs_csv)
            .map_err(|e| bad(format!("shards[{i}]: runs.csv: {e}")))?;
        merger
            .add(Part {
                header,
                shard,
                records,
            })
            .map_err(failed)?;
    }
    let merged = merger.finish().map_err(failed)?;
    outputs(py, &merged.header, None, &merged.records)
}
