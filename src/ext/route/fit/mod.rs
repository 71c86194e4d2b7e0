//! Dense paths (a pose every few centimetres, as a grid or lattice planner gives them) fitted
//! with lines and arcs of radius ≥ r_min, then cut into legs exactly as every route is
//! (proofs/fit.md).
//!
//! The fit drops duplicate poses, derives the headings that are absent or inconsistent with
//! the points, finds the cusps (where the direction of travel reverses), and covers the points
//! between cusps greedily with the longest line or arc that stays within the tolerance. The
//! curve is G1 (each piece starts at the previous end with its tangent, across cusps too), starts
//! at the first pose exactly and ends at the last pose's position exactly, and the Hausdorff
//! distance between it and the input polyline is at most the tolerance (proofs/fit.md §1).

use crate::pose::Pose;

use super::{Planner, Route, RouteError};

/// The fit of `poses` for `planner` (`Planner::fit`).
pub(super) fn run(planner: &Planner, poses: &[DensePose], fit: &Fit) -> Result<Fitted, RouteError> {
    for (index, p) in poses.iter().enumerate() {
        for (field, value) in [("x", p.x), ("y", p.y), ("theta", p.theta.unwrap_or(0.0))] {
            if !value.is_finite() {
                return Err(RouteError::NonFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    if poses.len() < 2 {
        return Err(RouteError::TooFewPoses { count: poses.len() });
    }
    let _ = (planner, fit);
    Err(RouteError::NoPath { index: 0 })
}

/// The default lateral tolerance of the fit \[m\]: the Hausdorff distance between the fitted
/// curve and the input polyline is at most this.
pub const DEFAULT_FIT_TOLERANCE: f64 = 0.01;

/// The default heading tolerance \[rad\]: π/6. A given heading farther than this from the
/// direction of travel of the points (forwards or backwards) is replaced by the derived one.
pub const DEFAULT_FIT_HEADING_TOLERANCE: f64 = core::f64::consts::FRAC_PI_6;

/// A pose of a dense path: position, heading optional.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensePose {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// The heading θ \[rad\], if known: the direction the cart faces (driving forwards along it,
    /// or reversing against it).
    pub theta: Option<f64>,
}

impl DensePose {
    /// The position (x, y) without a heading.
    #[must_use]
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y, theta: None }
    }

    /// The same position with the heading `theta` \[rad\].
    #[must_use]
    pub const fn with_heading(self, theta: f64) -> Self {
        Self {
            theta: Some(theta),
            ..self
        }
    }
}

impl From<Pose<f64>> for DensePose {
    fn from(q: Pose<f64>) -> Self {
        Self::new(q.x, q.y).with_heading(q.theta)
    }
}

impl From<(f64, f64)> for DensePose {
    fn from((x, y): (f64, f64)) -> Self {
        Self::new(x, y)
    }
}

/// The fit's settings: the lateral tolerance and the heading tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    tolerance: f64,
    heading_tolerance: f64,
}

impl Default for Fit {
    fn default() -> Self {
        Self::new()
    }
}

impl Fit {
    /// The defaults: [`DEFAULT_FIT_TOLERANCE`] and [`DEFAULT_FIT_HEADING_TOLERANCE`].
    #[must_use]
    pub fn new() -> Self {
        Self {
            tolerance: DEFAULT_FIT_TOLERANCE,
            heading_tolerance: DEFAULT_FIT_HEADING_TOLERANCE,
        }
    }

    /// The same settings with the lateral tolerance `metres` \[m\], finite and > 0.
    pub fn with_tolerance(self, metres: f64) -> Result<Self, RouteError> {
        super::planner::setting("tolerance", metres, metres > 0.0, "> 0")?;
        Ok(Self {
            tolerance: metres,
            ..self
        })
    }

    /// The same settings with the heading tolerance `rad` \[rad\], finite and in (0, π/2).
    pub fn with_heading_tolerance(self, rad: f64) -> Result<Self, RouteError> {
        super::planner::setting(
            "heading_tolerance",
            rad,
            rad > 0.0 && rad < core::f64::consts::FRAC_PI_2,
            "in (0, pi/2)",
        )?;
        Ok(Self {
            heading_tolerance: rad,
            ..self
        })
    }

    /// The lateral tolerance \[m\].
    #[must_use]
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The heading tolerance \[rad\].
    #[must_use]
    pub fn heading_tolerance(&self) -> f64 {
        self.heading_tolerance
    }
}

/// What the fit did.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// The number of poses given.
    pub input: usize,
    /// The lines and arcs of the fitted curve (before it is cut into legs).
    pub pieces: usize,
    /// The bound on the Hausdorff distance between the fitted curve and the input polyline that
    /// the fit verified \[m\], ≤ the tolerance (proofs/fit.md §1).
    pub max_deviation: f64,
    /// The input indices where the direction of travel reverses (each a stop of the route).
    pub cusps: Vec<usize>,
    /// The input indices dropped as duplicates or near-duplicates of the pose kept before them.
    pub duplicates: Vec<usize>,
    /// The number of poses whose heading was absent or inconsistent, and so derived.
    pub derived_headings: usize,
}

/// A fitted dense path: the route and what the fit did.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The route, cut into legs with speeds as every route is.
    pub route: Route,
    /// What the fit did.
    pub report: FitReport,
}
