//! `Planner` and `Route`: route planning (Dubins, Reeds–Shepp) from a few poses and a turning
//! radius into a validated path.

use pyo3::prelude::*;
use pyo3::types::PyDict;

use sordalen::Pose;
use sordalen::route::{self, DensePose, Fit, RoutePose};

use crate::errors::{error, guard};
use crate::types::{Gains, Limits, Path, Waypoint, numbers, pose_tuple};

/// A route pose: (x, y, theta), or (x, y, theta, speed) with the speed magnitude [m/s] to pass
/// it at.
struct RoutePoseArg(RoutePose);

impl<'a, 'py> FromPyObject<'a, 'py> for RoutePoseArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        if obj.len().ok() == Some(4) {
            let [x, y, theta, speed] = numbers::<4>(&obj, "route pose")?;
            return Ok(Self(
                RoutePose::new(Pose::new(x, y, theta)).with_speed(speed),
            ));
        }
        let [x, y, theta] = numbers::<3>(&obj, "route pose")?;
        Ok(Self(RoutePose::new(Pose::new(x, y, theta))))
    }
}

/// A pose of a dense path: (x, y) without a heading, (x, y, theta), or (x, y, None).
struct DensePoseArg(DensePose);

impl<'a, 'py> FromPyObject<'a, 'py> for DensePoseArg {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> Result<Self, Self::Error> {
        if obj.len().ok() == Some(3) {
            let x: f64 = obj.get_item(0)?.extract()?;
            let y: f64 = obj.get_item(1)?.extract()?;
            let theta = obj.get_item(2)?;
            let pose = DensePose::new(x, y);
            return Ok(Self(if theta.is_none() {
                pose
            } else {
                pose.with_heading(theta.extract()?)
            }));
        }
        let [x, y] = numbers::<2>(&obj, "dense pose")?;
        Ok(Self(DensePose::new(x, y)))
    }
}

/// Turns routes into validated paths: the minimum turning radius r_min [m], the cruise speed
/// v_cruise [m/s] and the gains the path is validated for; optional: omega_max [rad/s] (|v| <=
/// omega_max*R on arcs), limits (drive at most v_max), max_angle [rad] (the longest arc leg),
/// eps [m] (an upper bound on every accuracy), dwell [s] (stand-still at stops), min_leg_time
/// [s], rate [Hz] (the controller rate legs are resolved for, default 1000) and lateral_accel
/// [m/s^2] (|v| <= sqrt(a_lat*R) on arcs). Errors name the setting or the 0-based route pose.
#[pyclass(module = "sordalen", frozen, from_py_object)]
#[derive(Debug, Clone, Copy)]
pub struct Planner {
    inner: route::Planner,
}

#[pymethods]
impl Planner {
    #[new]
    #[pyo3(signature = (r_min, v_cruise, gains, *, omega_max=None, limits=None, max_angle=None, eps=None, dwell=None, min_leg_time=None, rate=None, lateral_accel=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        r_min: f64,
        v_cruise: f64,
        gains: Gains,
        omega_max: Option<f64>,
        limits: Option<Limits>,
        max_angle: Option<f64>,
        eps: Option<f64>,
        dwell: Option<f64>,
        min_leg_time: Option<f64>,
        rate: Option<f64>,
        lateral_accel: Option<f64>,
    ) -> PyResult<Self> {
        let mut p = route::Planner::new(r_min, v_cruise, gains.inner).map_err(error)?;
        if let Some(v) = omega_max {
            p = p.with_omega_max(v).map_err(error)?;
        }
        if let Some(l) = limits {
            p = p.with_limits(&l.inner).map_err(error)?;
        }
        if let Some(v) = max_angle {
            p = p.with_max_angle(v).map_err(error)?;
        }
        if let Some(v) = eps {
            p = p.with_eps(v).map_err(error)?;
        }
        if let Some(v) = dwell {
            p = p.with_stop_dwell(v).map_err(error)?;
        }
        if let Some(v) = min_leg_time {
            p = p.with_min_leg_time(v).map_err(error)?;
        }
        if let Some(v) = rate {
            p = p.with_rate(v).map_err(error)?;
        }
        if let Some(v) = lateral_accel {
            p = p.with_lateral_accel(v).map_err(error)?;
        }
        Ok(Self { inner: p })
    }

    /// A forward-only route through the poses (Dubins curves).
    fn dubins(&self, py: Python<'_>, poses: Vec<RoutePoseArg>) -> PyResult<Route> {
        let poses: Vec<RoutePose> = poses.into_iter().map(|p| p.0).collect();
        let planner = self.inner;
        py.detach(|| guard("Planner.dubins", || planner.dubins(&poses)))?
            .map(|inner| Route { inner })
            .map_err(error)
    }

    /// A route through the poses driving forwards and reversing (Reeds–Shepp curves); cusps
    /// become stops.
    fn reeds_shepp(&self, py: Python<'_>, poses: Vec<RoutePoseArg>) -> PyResult<Route> {
        let poses: Vec<RoutePose> = poses.into_iter().map(|p| p.0).collect();
        let planner = self.inner;
        py.detach(|| guard("Planner.reeds_shepp", || planner.reeds_shepp(&poses)))?
            .map(|inner| Route { inner })
            .map_err(error)
    }

    /// A dense path (poses every few centimetres, from a grid planner or a recorded drive)
    /// fitted with lines and arcs of radius >= r_min within `tolerance` [m] (default 0.01) of
    /// the polyline, then cut into legs as every route is. Each pose is (x, y), (x, y, theta)
    /// or (x, y, None); a heading farther than `heading_tolerance` [rad] (default pi/6) from the
    /// direction of travel is derived instead. An (N, 2) or (N, 3) array works too. Errors name
    /// the 0-based input pose.
    #[pyo3(signature = (poses, *, tolerance=None, heading_tolerance=None))]
    fn fit(
        &self,
        py: Python<'_>,
        poses: Vec<DensePoseArg>,
        tolerance: Option<f64>,
        heading_tolerance: Option<f64>,
    ) -> PyResult<Fitted> {
        let mut fit = Fit::new();
        if let Some(t) = tolerance {
            fit = fit.with_tolerance(t).map_err(error)?;
        }
        if let Some(t) = heading_tolerance {
            fit = fit.with_heading_tolerance(t).map_err(error)?;
        }
        let poses: Vec<DensePose> = poses.into_iter().map(|p| p.0).collect();
        let planner = self.inner;
        let fitted = py
            .detach(|| guard("Planner.fit", || planner.fit(&poses, &fit)))?
            .map_err(error)?;
        let r = fitted.report;
        Ok(Fitted {
            route: Route {
                inner: fitted.route,
            },
            report: FitReport {
                input: r.input,
                pieces: r.pieces,
                max_deviation: r.max_deviation,
                cusps: r.cusps,
                duplicates: r.duplicates,
                derived_headings: r.derived_headings,
            },
        })
    }

    /// The lateral-acceleration cap [m/s^2], if set.
    #[getter]
    fn lateral_accel(&self) -> Option<f64> {
        self.inner.lateral_accel()
    }

    #[getter]
    fn r_min(&self) -> f64 {
        self.inner.r_min()
    }
    #[getter]
    fn v_cruise(&self) -> f64 {
        self.inner.v_cruise()
    }
    #[getter]
    fn rate(&self) -> f64 {
        self.inner.rate()
    }
    /// The resolution length [m]: pieces shorter than this are merged into a neighbour.
    #[getter]
    fn resolution_length(&self) -> f64 {
        self.inner.resolution_length()
    }

    fn __repr__(&self) -> String {
        format!(
            "Planner(r_min={:?}, v_cruise={:?})",
            self.inner.r_min(),
            self.inner.v_cruise()
        )
    }
}

/// A planned route: the validated waypoints, the goal and the gains, with the planned curve.
#[pyclass(module = "sordalen", frozen)]
#[derive(Debug, Clone)]
pub struct Route {
    pub inner: route::Route,
}

#[pymethods]
impl Route {
    /// The validated path through the route's waypoints, for a `Sequencer`.
    fn path(&self) -> PyResult<Path> {
        self.inner
            .clone()
            .into_path()
            .map(|inner| Path { inner })
            .map_err(error)
    }

    #[getter]
    fn waypoints(&self) -> Vec<Waypoint> {
        self.inner
            .waypoints()
            .iter()
            .map(|&inner| Waypoint { inner })
            .collect()
    }

    /// p_n as (x, y, theta).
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

    /// The length of the planned curve [m].
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// The number of cusps (reversals).
    #[getter]
    fn cusps(&self) -> usize {
        self.inner.cusps()
    }

    /// The route poses that are not waypoints of their own: dicts with index (0-based route
    /// pose), waypoint (1-based), distance [m], heading [rad] and skipped.
    fn merges<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .merges()
            .iter()
            .map(|m| {
                let d = PyDict::new(py);
                d.set_item("index", m.index)?;
                d.set_item("waypoint", m.waypoint)?;
                d.set_item("distance", m.distance)?;
                d.set_item("heading", m.heading)?;
                d.set_item("skipped", m.skipped)?;
                Ok(d)
            })
            .collect()
    }

    /// The pose on the planned curve at arc length s [m] from q_0.
    fn pose_at(&self, s: f64) -> (f64, f64, f64) {
        pose_tuple(&self.inner.pose_at(s))
    }

    fn __repr__(&self) -> String {
        format!(
            "Route({} waypoints, length={:?}, cusps={})",
            self.inner.waypoints().len(),
            self.inner.length(),
            self.inner.cusps()
        )
    }
}

/// What the fit of a dense path did: the poses given (input), the lines and arcs of the fitted
/// curve (pieces), the Hausdorff distance bound it checked [m] (max_deviation, at most the
/// tolerance), the input indices where the direction of travel reverses (cusps), those dropped
/// as duplicates, and how many headings were derived.
#[pyclass(module = "sordalen", frozen, get_all, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    pub input: usize,
    pub pieces: usize,
    pub max_deviation: f64,
    pub cusps: Vec<usize>,
    pub duplicates: Vec<usize>,
    pub derived_headings: usize,
}

#[pymethods]
impl FitReport {
    fn __repr__(&self) -> String {
        format!(
            "FitReport(input={}, pieces={}, max_deviation={:?}, cusps={:?}, duplicates={:?}, derived_headings={})",
            self.input,
            self.pieces,
            self.max_deviation,
            self.cusps,
            self.duplicates,
            self.derived_headings
        )
    }
}

/// A fitted dense path: the planned `route` and the fit's `report`.
#[pyclass(module = "sordalen", frozen, get_all)]
#[derive(Debug, Clone)]
pub struct Fitted {
    pub route: Route,
    pub report: FitReport,
}

#[pymethods]
impl Fitted {
    fn __repr__(&self) -> String {
        format!(
            "Fitted({}, {})",
            self.route.__repr__(),
            self.report.__repr__()
        )
    }
}
