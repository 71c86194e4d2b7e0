//! The batch functions: the point law's command and the circle map for N poses of an (N, 3)
//! array at once, in one Rust loop with the GIL released; and the yardstick of the benchmark
//! (python/bench/batch.py), the plain Rust loop over the same poses.

use std::borrow::Cow;
use std::hint::black_box;
use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use sordalen::{Command, PointLaw, Pose};

/// The rows of an (N, 3) array as one slice of 3N numbers (copied only if not C-contiguous).
fn rows<'a>(poses: &'a PyReadonlyArray2<'_, f64>) -> PyResult<Cow<'a, [f64]>> {
    let shape = poses.shape();
    if shape[1] != 3 {
        return Err(PyTypeError::new_err(format!(
            "poses: expected an (N, 3) array of (x, y, theta), got shape ({}, {})",
            shape[0], shape[1]
        )));
    }
    Ok(match poses.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(poses.as_array().iter().copied().collect()),
    })
}

/// The command of `law` at every pose of `flat` (x, y, theta, x, y, theta, ...), as
/// (v, omega, v, omega, ...).
fn command_loop(law: &PointLaw<f64>, flat: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(flat.len() / 3 * 2);
    for q in flat.chunks_exact(3) {
        let u = law.command(&Pose::new(q[0], q[1], q[2]));
        out.push(u.v);
        out.push(u.omega);
    }
    out
}

/// `PointLaw.commands`: an (N, 2) array of (v, omega).
pub fn commands<'py>(
    py: Python<'py>,
    law: &PointLaw<f64>,
    poses: &PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let flat = rows(poses)?;
    let n = flat.len() / 3;
    let law = *law;
    let out = py.detach(|| command_loop(&law, &flat));
    let array =
        Array2::from_shape_vec((n, 2), out).map_err(|e| PyTypeError::new_err(e.to_string()))?;
    Ok(array.into_pyarray(py).into_any())
}

/// `PointLaw.circle_maps`: six (N,) arrays.
pub fn circle_maps<'py>(
    py: Python<'py>,
    law: &PointLaw<f64>,
    poses: &PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let flat = rows(poses)?;
    let n = flat.len() / 3;
    let law = *law;
    let columns = py.detach(|| {
        let mut c: [Vec<f64>; 6] = core::array::from_fn(|_| Vec::with_capacity(n));
        for q in flat.chunks_exact(3) {
            let z = law.circle_map(&Pose::new(q[0], q[1], q[2]));
            for (col, value) in c
                .iter_mut()
                .zip([z.theta_d, z.a, z.alpha, z.b1, z.b2, z.b2_a])
            {
                col.push(value);
            }
        }
        c
    });
    let dict = PyDict::new(py);
    for (name, col) in ["theta_d", "a", "alpha", "b1", "b2", "b2_a"]
        .into_iter()
        .zip(columns)
    {
        dict.set_item(name, col.into_pyarray(py))?;
    }
    Ok(dict)
}

/// The benchmark's yardstick: the fastest of `repeats` runs of a plain Rust loop of
/// `PointLaw::command` over the same poses (already `Pose`s, their commands pushed into a `Vec`
/// allocated once per run, as `commands` does), in seconds per run.
#[pyfunction]
#[pyo3(name = "_rust_loop_seconds")]
pub fn rust_loop_seconds(
    py: Python<'_>,
    law: crate::types::PointLaw,
    poses: PyReadonlyArray2<'_, f64>,
    repeats: usize,
) -> PyResult<f64> {
    let flat = rows(&poses)?;
    let law = law.inner;
    let poses: Vec<Pose<f64>> = flat
        .chunks_exact(3)
        .map(|q| Pose::new(q[0], q[1], q[2]))
        .collect();
    Ok(py.detach(|| {
        let mut best = f64::INFINITY;
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let mut out: Vec<Command<f64>> = Vec::with_capacity(poses.len());
            for q in black_box(&poses) {
                out.push(law.command(q));
            }
            black_box(&out);
            best = best.min(start.elapsed().as_secs_f64());
        }
        best
    }))
}
