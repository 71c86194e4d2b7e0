//! The value types: poses read from tuples and numpy rows, `Gains`, `Limits`, `Waypoint`,
//! `Path`, `CircleMap` and `PointLaw`.

use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use sordalen::path::OwnedPath;
use sordalen::{Command, Pose};

use crate::batch;
use crate::errors::{error, field_error};

/// A pose read from any sequence of three numbers: a tuple, a list, a numpy row.
#[derive(Debug, Clone, Copy)]
pub struct PoseArg(pub Pose<f64>);

impl<'a, 'py> FromPyObject<'a, 'py> for PoseArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        let [x, y, theta] = numbers::<3>(&obj, "pose")?;
        Ok(Self(Pose::new(x, y, theta)))
    }
}

/// `N` numbers from a sequence of exactly `N` (a `TypeError` otherwise, naming `what`).
pub fn numbers<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let len = obj.len().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: expected a sequence of {N} numbers, got {}",
            type_name(obj)
        ))
    })?;
    if len != N {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: expected {N} numbers, got {len}"
        )));
    }
    let mut out = [0.0; N];
    for (i, slot) in out.iter_mut().enumerate() {
        *slot = obj.get_item(i)?.extract::<f64>()?;
    }
    Ok(out)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// A pose as the tuple `(x, y, theta)`.
pub fn pose_tuple(p: &Pose<f64>) -> (f64, f64, f64) {
    (p.x, p.y, p.theta)
}

/// The gains γ and k of eqs. (14)–(15), both finite and > 0 [1/s].
#[pyclass(module = "sordalen", frozen, from_py_object, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    pub inner: sordalen::Gains<f64>,
}

#[pymethods]
impl Gains {
    #[new]
    fn new(gamma: f64, k: f64) -> PyResult<Self> {
        sordalen::Gains::new(gamma, k)
            .map(|inner| Self { inner })
            .map_err(error)
    }

    /// γ [1/s]: the rate at which the arc length a decays.
    #[getter]
    fn gamma(&self) -> f64 {
        self.inner.gamma()
    }

    /// k [1/s]: the rate at which the heading error α decays.
    #[getter]
    fn k(&self) -> f64 {
        self.inner.k()
    }

    /// h_max = 1/(2 max(γ(1 + π²/4), k)) [s]: the sampling period up to which sampled
    /// convergence was measured (proofs/convergence.md §5).
    #[getter]
    fn h_max(&self) -> f64 {
        self.inner.h_max()
    }

    fn __repr__(&self) -> String {
        format!("Gains(gamma={:?}, k={:?})", self.gamma(), self.k())
    }
}

/// Actuator limits, each optional, finite and > 0: |v| <= v_max [m/s], |omega| <= omega_max
/// [rad/s], and between samples h apart |dv| <= accel_max*h [m/s^2], |d omega| <= alpha_max*h
/// [rad/s^2]. Velocity limits scale v and omega by one factor, which keeps the curvature.
#[pyclass(module = "sordalen", frozen, from_py_object, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub inner: sordalen::Limits<f64>,
}

#[pymethods]
impl Limits {
    #[new]
    #[pyo3(signature = (*, v_max=None, omega_max=None, accel_max=None, alpha_max=None))]
    fn new(
        v_max: Option<f64>,
        omega_max: Option<f64>,
        accel_max: Option<f64>,
        alpha_max: Option<f64>,
    ) -> PyResult<Self> {
        let mut l = sordalen::Limits::none();
        if let Some(v) = v_max {
            l = l.with_v_max(v).map_err(error)?;
        }
        if let Some(v) = omega_max {
            l = l.with_omega_max(v).map_err(error)?;
        }
        if let Some(v) = accel_max {
            l = l.with_accel_max(v).map_err(error)?;
        }
        if let Some(v) = alpha_max {
            l = l.with_alpha_max(v).map_err(error)?;
        }
        Ok(Self { inner: l })
    }

    #[getter]
    fn v_max(&self) -> Option<f64> {
        self.inner.v_max()
    }
    #[getter]
    fn omega_max(&self) -> Option<f64> {
        self.inner.omega_max()
    }
    #[getter]
    fn accel_max(&self) -> Option<f64> {
        self.inner.accel_max()
    }
    #[getter]
    fn alpha_max(&self) -> Option<f64> {
        self.inner.alpha_max()
    }

    fn __repr__(&self) -> String {
        let f = |o: Option<f64>| o.map_or_else(|| "None".to_owned(), |v| format!("{v:?}"));
        format!(
            "Limits(v_max={}, omega_max={}, accel_max={}, alpha_max={})",
            f(self.v_max()),
            f(self.omega_max()),
            f(self.accel_max()),
            f(self.alpha_max())
        )
    }
}

/// A waypoint p_i of a path: its pose, the speed v_i to pass it at [m/s] (0 for a stop,
/// negative to reverse), its accuracy eps_i [m] (reached when |a| <= eps_i) and a stand-still
/// dwell [s] (needs v = 0). Checked when a `Path` is built.
#[pyclass(module = "sordalen", frozen, from_py_object, eq)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    pub inner: sordalen::Waypoint<f64>,
}

#[pymethods]
impl Waypoint {
    #[new]
    #[pyo3(signature = (pose, v, eps, dwell=0.0))]
    fn new(pose: PoseArg, v: f64, eps: f64, dwell: f64) -> Self {
        Self {
            inner: sordalen::Waypoint::new(pose.0, v, eps).with_dwell(dwell),
        }
    }

    /// (x, y, theta)
    #[getter]
    fn pose(&self) -> (f64, f64, f64) {
        pose_tuple(&self.inner.pose)
    }
    #[getter]
    fn v(&self) -> f64 {
        self.inner.v
    }
    #[getter]
    fn eps(&self) -> f64 {
        self.inner.eps
    }
    #[getter]
    fn dwell(&self) -> f64 {
        self.inner.dwell
    }

    fn __repr__(&self) -> String {
        let p = self.inner.pose;
        format!(
            "Waypoint(({:?}, {:?}, {:?}), v={:?}, eps={:?}, dwell={:?})",
            p.x, p.y, p.theta, self.inner.v, self.inner.eps, self.inner.dwell
        )
    }
}

/// A validated path: the waypoints p_1..p_{n-1}, the goal p_n and the gains it was validated
/// for (the only gains a sequencer on it drives with). Errors name the leg or waypoint.
#[pyclass(module = "sordalen", frozen, from_py_object)]
#[derive(Debug, Clone)]
pub struct Path {
    pub inner: OwnedPath<f64>,
}

#[pymethods]
impl Path {
    #[new]
    fn new(waypoints: Vec<Waypoint>, goal: PoseArg, gains: Gains) -> PyResult<Self> {
        let legs = waypoints.into_iter().map(|w| w.inner).collect();
        OwnedPath::new(legs, goal.0, gains.inner)
            .map(|inner| Self { inner })
            .map_err(error)
    }

    /// The waypoints p_1..p_{n-1}.
    #[getter]
    fn waypoints(&self) -> Vec<Waypoint> {
        self.inner
            .waypoints()
            .iter()
            .map(|&inner| Waypoint { inner })
            .collect()
    }

    /// The goal p_n as (x, y, theta).
    #[getter]
    fn goal(&self) -> (f64, f64, f64) {
        pose_tuple(&self.inner.goal())
    }

    #[getter]
    fn gains(&self) -> Gains {
        Gains {
            inner: self.inner.gains(),
        }
    }

    /// The poses p_1..p_n, in order.
    fn poses(&self) -> Vec<(f64, f64, f64)> {
        let mut out: Vec<_> = self
            .inner
            .waypoints()
            .iter()
            .map(|w| pose_tuple(&w.pose))
            .collect();
        out.push(pose_tuple(&self.inner.goal()));
        out
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Path({} waypoints, goal={:?})",
            self.inner.waypoints().len(),
            pose_tuple(&self.inner.goal())
        )
    }
}

/// The circle map of a pose about the reference, eqs. (6)–(13).
#[pyclass(module = "sordalen", frozen, get_all)]
#[derive(Debug, Clone, Copy)]
pub struct CircleMap {
    /// Tangent angle theta_d of the circle at the cart, eq. (6) [rad].
    pub theta_d: f64,
    /// Signed arc length a, eq. (7) [m].
    pub a: f64,
    /// Heading error alpha = theta_e - theta_d, eq. (8) [rad].
    pub alpha: f64,
    /// b1, eq. (11): the rate of a per unit of v.
    pub b1: f64,
    /// b2, eqs. (11), (13) [1/m]: the rate of alpha per unit of v.
    pub b2: f64,
    /// b2*a, computed without forming b2.
    pub b2_a: f64,
}

impl From<sordalen::CircleMap<f64>> for CircleMap {
    fn from(z: sordalen::CircleMap<f64>) -> Self {
        Self {
            theta_d: z.theta_d,
            a: z.a,
            alpha: z.alpha,
            b1: z.b1,
            b2: z.b2,
            b2_a: z.b2_a,
        }
    }
}

#[pymethods]
impl CircleMap {
    fn __repr__(&self) -> String {
        format!(
            "CircleMap(theta_d={:?}, a={:?}, alpha={:?}, b1={:?}, b2={:?}, b2_a={:?})",
            self.theta_d, self.a, self.alpha, self.b1, self.b2, self.b2_a
        )
    }
}

fn command_tuple(u: Command<f64>) -> (f64, f64) {
    (u.v, u.omega)
}

/// The Section II point law towards one reference pose, with its stateless arrival rule: it
/// stops translating within the arrival distance, turns onto the reference heading, then
/// commands exactly zero. `arrival=(distance, heading)` sets the tolerances (default 1.5e-8).
#[pyclass(module = "sordalen", frozen, from_py_object)]
#[derive(Debug, Clone, Copy)]
pub struct PointLaw {
    pub inner: sordalen::PointLaw<f64>,
}

#[pymethods]
impl PointLaw {
    #[new]
    #[pyo3(signature = (gains, reference=PoseArg(Pose::new(0.0, 0.0, 0.0)), *, limits=None, arrival=None))]
    fn new(
        gains: Gains,
        reference: PoseArg,
        limits: Option<Limits>,
        arrival: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let mut law = sordalen::PointLaw::new(gains.inner, reference.0);
        if let Some((d, h)) = arrival {
            law = law
                .with_arrival(d, h)
                .map_err(|e| field_error("arrival", e))?;
        }
        if let Some(l) = limits {
            law = law.with_limits(l.inner);
        }
        Ok(Self { inner: law })
    }

    #[getter]
    fn gains(&self) -> Gains {
        Gains {
            inner: self.inner.gains(),
        }
    }

    /// The reference pose q_r as (x, y, theta).
    #[getter]
    fn reference(&self) -> (f64, f64, f64) {
        pose_tuple(self.inner.reference())
    }

    #[getter]
    fn arrival_distance(&self) -> f64 {
        self.inner.arrival_distance()
    }

    #[getter]
    fn arrival_heading(&self) -> f64 {
        self.inner.arrival_heading()
    }

    /// The command (v, omega) at the pose, with the arrival rule and the velocity limits.
    fn command(&self, pose: PoseArg) -> (f64, f64) {
        command_tuple(self.inner.command(&pose.0))
    }

    /// Eqs. (14)–(15) alone at the pose, (v, omega): no arrival rule, no limits.
    fn raw_command(&self, pose: PoseArg) -> (f64, f64) {
        command_tuple(self.inner.raw_command(&pose.0))
    }

    /// The circle map of the pose about the reference.
    fn circle_map(&self, pose: PoseArg) -> CircleMap {
        self.inner.circle_map(&pose.0).into()
    }

    /// `command` for each row (x, y, theta) of an (N, 3) float64 array: an (N, 2) array of
    /// (v, omega), computed without a Python loop and without the GIL.
    fn commands<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        batch::commands(py, &self.inner, &poses)
    }

    /// `circle_map` for each row of an (N, 3) float64 array: a dict of six (N,) arrays
    /// (theta_d, a, alpha, b1, b2, b2_a), without a Python loop and without the GIL.
    fn circle_maps<'py>(
        &self,
        py: Python<'py>,
        poses: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        batch::circle_maps(py, &self.inner, &poses)
    }

    fn __repr__(&self) -> String {
        format!(
            "PointLaw(gains={:?}, reference={:?})",
            (self.inner.gains().gamma(), self.inner.gains().k()),
            pose_tuple(self.inner.reference())
        )
    }
}
