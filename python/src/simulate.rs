//! `simulate`: a scenario run as `sordalen simulate` runs it, the trajectory and the switches as
//! numpy arrays and `summary.json` as its text, byte for byte the command line's: both are
//! [`Summary::of`] (proofs/python.md §1).

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sordalen::scenario::Summary;
use sordalen::sim::Outcome;

use crate::errors::guard;
use crate::scenario::load;
use crate::sequencer::phase_code;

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
                let json = Summary::of(&loaded.name, sc, &outcome).to_json();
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
