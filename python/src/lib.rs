//! `sordalen._sordalen`: the Python extension of the `sordalen` crate (PyO3, numpy). The Python
//! package `sordalen` (python/sordalen/) re-exports it with the wrappers that return
//! dataclasses. One job a file: `types` (poses, gains, limits, waypoints, paths, the point law),
//! `sequencer`, `planner`, `scenario` (the scenario argument), `simulate`, `robustness`, `batch`
//! (the N-pose functions) and `errors`.

use pyo3::prelude::*;

mod batch;
mod errors;
mod planner;
mod robustness;
mod scenario;
mod sequencer;
mod simulate;
mod types;

/// The exponential path-following law of Sørdalen and Canudas de Wit (1993) for a unicycle
/// cart, from the Rust crate `sordalen`.
#[pymodule]
fn _sordalen(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SordalenError", m.py().get_type::<errors::SordalenError>())?;
    m.add_class::<types::Gains>()?;
    m.add_class::<types::Limits>()?;
    m.add_class::<types::Waypoint>()?;
    m.add_class::<types::Path>()?;
    m.add_class::<types::CircleMap>()?;
    m.add_class::<types::PointLaw>()?;
    m.add_class::<sequencer::Sequencer>()?;
    m.add_class::<sequencer::StepResult>()?;
    m.add_class::<planner::Planner>()?;
    m.add_class::<planner::Route>()?;
    m.add_class::<planner::FitReport>()?;
    m.add_class::<planner::Fitted>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(robustness::robustness, m)?)?;
    m.add_function(wrap_pyfunction!(robustness::merge, m)?)?;
    m.add_function(wrap_pyfunction!(batch::rust_loop_seconds, m)?)?;
    let phases: Vec<&str> = sequencer::PHASES
        .iter()
        .map(|&p| sequencer::phase_name(p))
        .collect();
    m.add("PHASES", phases)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
