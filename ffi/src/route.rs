//! Paths planned by the crate's route planner (feature `route`): the planner's settings as a
//! plain struct, and the constructors of a path from a Dubins or a Reeds–Shepp route through
//! a few poses, and from a dense pose list (the fit).

use crate::error::{Error, SordalenStatus, guard};
use crate::handle;
use crate::path::SordalenPath;
use sordalen::route::{
    DEFAULT_EPS_PER_RADIUS, DEFAULT_FIT_HEADING_TOLERANCE, DEFAULT_FIT_TOLERANCE,
    DEFAULT_MAX_ANGLE, DEFAULT_MIN_LEG_TIME, DEFAULT_RATE, DensePose, Fit, FitReport, Planner,
    Route, RoutePose,
};
use sordalen::{Gains, Pose};

/// The route planner's settings, field for field those of the Rust `route::Planner`. Fill one
/// with `sordalen_planner_default` and change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SordalenPlanner {
    /// The minimum turning radius r_min (m), > 0.
    pub r_min: f64,
    /// The cruise speed (m/s), > 0.
    pub v_cruise: f64,
    /// The gain γ the planned paths are validated for, > 0.
    pub gamma: f64,
    /// The gain k, > 0.
    pub k: f64,
    /// The angular-rate limit ω_max (rad/s), > 0: a leg on an arc of radius R is driven at
    /// |v| ≤ ω_max·R; 0 for none (the default).
    pub omega_max: f64,
    /// The longest arc of a leg Δ_max (rad), in (0, π); default π/2.
    pub max_angle: f64,
    /// The accuracy bound ε (m), > 0; default r_min/100.
    pub eps: f64,
    /// The stand-still at every stop but the goal (s), ≥ 0; default 0.
    pub stop_dwell: f64,
    /// The shortest leg time (s), ≥ 0; default 0.1.
    pub min_leg_time: f64,
    /// The controller rate the legs are resolved for (Hz), > 0; default 1000.
    pub rate: f64,
    /// The lateral-acceleration cap a_lat (m/s²), > 0: a leg on an arc of radius R is driven at
    /// |v| ≤ √(a_lat·R); 0 for none (the default).
    pub lateral_accel: f64,
}

impl SordalenPlanner {
    /// The crate's planner, each setting through its own check (the error names the setting).
    pub fn checked(&self) -> Result<Planner, Error> {
        let mut planner = Planner::new(self.r_min, self.v_cruise, Gains::new(self.gamma, self.k)?)?
            .with_max_angle(self.max_angle)?
            .with_eps(self.eps)?
            .with_stop_dwell(self.stop_dwell)?
            .with_min_leg_time(self.min_leg_time)?
            .with_rate(self.rate)?;
        if self.omega_max != 0.0 {
            planner = planner.with_omega_max(self.omega_max)?;
        }
        if self.lateral_accel != 0.0 {
            planner = planner.with_lateral_accel(self.lateral_accel)?;
        }
        Ok(planner)
    }
}

/// A pose a route passes through, with the speed magnitude (m/s) to pass it at when
/// `has_speed` (finite and ≥ 0; 0 at the first and the last pose), else the planner's choice.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenRoutePose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// θ (rad).
    pub theta: f64,
    /// The speed magnitude (m/s), read when `has_speed`.
    pub speed: f64,
    /// Whether `speed` is set.
    pub has_speed: bool,
}

impl From<SordalenRoutePose> for RoutePose {
    /// The crate's route pose, unchecked: the planner checks it and names the pose.
    fn from(p: SordalenRoutePose) -> Self {
        let pose = RoutePose::new(Pose::new(p.x, p.y, p.theta));
        if p.has_speed {
            pose.with_speed(p.speed)
        } else {
            pose
        }
    }
}

/// Fills `out` with the planner settings of the turning radius `r_min` (m), the cruise speed
/// `v_cruise` (m/s) and the gains γ = `gamma`, k = `k`, and the documented defaults of the
/// others (those of the Rust `Planner::new`), after checking these four. Allocates nothing.
///
/// # Safety
/// `out` must be null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_planner_default(
    r_min: f64,
    v_cruise: f64,
    gamma: f64,
    k: f64,
    out: *mut SordalenPlanner,
) -> SordalenStatus {
    guard("sordalen_planner_default", || {
        handle::check_out(out, "out")?;
        Planner::new(r_min, v_cruise, Gains::new(gamma, k)?)?;
        let settings = SordalenPlanner {
            r_min,
            v_cruise,
            gamma,
            k,
            omega_max: 0.0,
            max_angle: DEFAULT_MAX_ANGLE,
            eps: DEFAULT_EPS_PER_RADIUS * r_min,
            stop_dwell: 0.0,
            min_leg_time: DEFAULT_MIN_LEG_TIME,
            rate: DEFAULT_RATE,
            lateral_accel: 0.0,
        };
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::write(out, settings, "out") }
    })
}

/// The route through `count` poses at `poses` planned by `plan`, as a path written to `out`.
///
/// # Safety
/// As the entry points that call it.
unsafe fn planned(
    planner: *const SordalenPlanner,
    poses: *const SordalenRoutePose,
    count: usize,
    out: *mut *mut SordalenPath,
    plan: impl FnOnce(&Planner, &[RoutePose]) -> Result<Route, sordalen::route::RouteError>,
) -> Result<(), Error> {
    handle::check_out(out, "out")?;
    // SAFETY: the caller's promise on `planner` and `poses`.
    let planner = unsafe { handle::read(planner, "planner") }?.checked()?;
    let given = unsafe { handle::slice(poses, count, "poses") }?;
    let route: Vec<RoutePose> = given.iter().map(|&p| p.into()).collect();
    let path = plan(&planner, &route)?.into_path()?;
    // SAFETY: `out` is writable by the caller's promise.
    unsafe { handle::give(out, SordalenPath { path }, "out") }
}

/// Plans the shortest forward-only (Dubins) route through the `count` ≥ 2 poses at `poses` with
/// the settings `planner`, and writes the validated path (its gains the planner's) to `out`. An
/// error names the route pose (0-based) or the setting, as the Rust `RouteError` does.
/// Allocates: the handle, the route and the path.
///
/// # Safety
/// `planner` must be null or valid; `poses` null or `count` valid poses; `out` null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_dubins(
    planner: *const SordalenPlanner,
    poses: *const SordalenRoutePose,
    count: usize,
    out: *mut *mut SordalenPath,
) -> SordalenStatus {
    guard("sordalen_path_dubins", || {
        // SAFETY: the caller's promises, passed on.
        unsafe { planned(planner, poses, count, out, |p, r| p.dubins(r)) }
    })
}

/// Plans the shortest forwards-and-reversing (Reeds–Shepp) route through the `count` ≥ 2 poses
/// at `poses` with the settings `planner`, and writes the validated path to `out`, as
/// `sordalen_path_dubins` does. Allocates: the handle, the route and the path.
///
/// # Safety
/// As `sordalen_path_dubins`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_reeds_shepp(
    planner: *const SordalenPlanner,
    poses: *const SordalenRoutePose,
    count: usize,
    out: *mut *mut SordalenPath,
) -> SordalenStatus {
    guard("sordalen_path_reeds_shepp", || {
        // SAFETY: the caller's promises, passed on.
        unsafe { planned(planner, poses, count, out, |p, r| p.reeds_shepp(r)) }
    })
}

/// A pose of a dense path (a planner's output, say every few centimetres): the position, and
/// the heading θ when `has_theta` (else derived from the neighbours).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenDensePose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// θ (rad), read when `has_theta`.
    pub theta: f64,
    /// Whether `theta` is set.
    pub has_theta: bool,
}

impl From<SordalenDensePose> for DensePose {
    /// The crate's dense pose, unchecked: the fit checks it and names the pose.
    fn from(p: SordalenDensePose) -> Self {
        let pose = DensePose::new(p.x, p.y);
        if p.has_theta {
            pose.with_heading(p.theta)
        } else {
            pose
        }
    }
}

/// The fit's settings (the Rust `route::Fit`): the lateral tolerance (m), finite and > 0
/// (default 0.01), and the heading tolerance (rad), in (0, π/2) (default π/6): a given heading
/// farther than it from the direction of travel is replaced by the derived one.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SordalenFit {
    /// The lateral tolerance (m).
    pub tolerance: f64,
    /// The heading tolerance (rad).
    pub heading_tolerance: f64,
}

impl Default for SordalenFit {
    fn default() -> Self {
        Self {
            tolerance: DEFAULT_FIT_TOLERANCE,
            heading_tolerance: DEFAULT_FIT_HEADING_TOLERANCE,
        }
    }
}

/// What the fit did (the Rust `route::FitReport`; the lists of cusps and duplicates as counts).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenFitReport {
    /// The number of poses given.
    pub input: usize,
    /// The lines and arcs of the fitted curve (before it is cut into legs).
    pub pieces: usize,
    /// The bound on the Hausdorff distance between the fitted curve and the input polyline that
    /// the fit verified (m), at most the tolerance.
    pub max_deviation: f64,
    /// The number of input poses where the direction of travel reverses (each a stop).
    pub cusps: usize,
    /// The number of input poses dropped as duplicates or near-duplicates.
    pub duplicates: usize,
    /// The number of poses whose heading was absent or inconsistent, and so derived.
    pub derived_headings: usize,
}

impl From<&FitReport> for SordalenFitReport {
    fn from(r: &FitReport) -> Self {
        Self {
            input: r.input,
            pieces: r.pieces,
            max_deviation: r.max_deviation,
            cusps: r.cusps.len(),
            duplicates: r.duplicates.len(),
            derived_headings: r.derived_headings,
        }
    }
}

/// Fills `out` with the default fit settings. Allocates nothing.
///
/// # Safety
/// `out` must be null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_fit_default(out: *mut SordalenFit) -> SordalenStatus {
    guard("sordalen_fit_default", || {
        // SAFETY: the caller's promise on `out`.
        unsafe { handle::write(out, SordalenFit::default(), "out") }
    })
}

/// Fits the `count` dense poses at `poses` with lines and arcs of radius at least the planner's
/// r_min within the settings `fit` (null for the defaults), cuts the curve into legs with speeds
/// as every route is (the Rust `Planner::fit`), and writes the validated path to `out` and,
/// when `report` is not null, what the fit did to `report`. An error names the input pose
/// (0-based) or the setting. Allocates: the handle, the fit's work and the path.
///
/// # Safety
/// `planner` must be null or valid; `poses` null or `count` valid poses; `fit` null or valid;
/// `out` null or writable; `report` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_fit(
    planner: *const SordalenPlanner,
    poses: *const SordalenDensePose,
    count: usize,
    fit: *const SordalenFit,
    out: *mut *mut SordalenPath,
    report: *mut SordalenFitReport,
) -> SordalenStatus {
    guard("sordalen_path_fit", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `planner`, `poses` and `fit`.
        let planner = unsafe { handle::read(planner, "planner") }?.checked()?;
        let given = unsafe { handle::slice(poses, count, "poses") }?;
        let settings = unsafe { handle::read_or(fit, SordalenFit::default()) };
        let settings = Fit::new()
            .with_tolerance(settings.tolerance)?
            .with_heading_tolerance(settings.heading_tolerance)?;
        let dense: Vec<DensePose> = given.iter().map(|&p| p.into()).collect();
        let fitted = planner.fit(&dense, &settings)?;
        let summary = SordalenFitReport::from(&fitted.report);
        let path = fitted.route.into_path()?;
        if !report.is_null() {
            // SAFETY: non-null, and writable by the caller's promise.
            unsafe { handle::write(report, summary, "report") }?;
        }
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::give(out, SordalenPath { path }, "out") }
    })
}
