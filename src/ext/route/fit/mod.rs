//! Dense paths (a pose every few centimetres, as a grid or lattice planner gives them) fitted
//! with lines and arcs of radius ≥ r_min, then cut into legs exactly as every route is
//! (proofs/fit.md).
//!
//! The fit drops duplicate poses, derives the headings that are absent or inconsistent with
//! the points, finds the cusps (where the direction of travel reverses), and covers the points
//! between cusps greedily with the longest line or arc that stays within the tolerance (on a
//! path with cusps that this refuses, again with a lookahead across each cusp). The
//! curve is G1 (each piece starts at the previous end with its tangent, across cusps too), starts
//! at the first pose exactly and ends at the last pose's position exactly, and the Hausdorff
//! distance between it and the input polyline is at most the tolerance (proofs/fit.md §1).

mod curve;
mod prepare;

use crate::pose::{Pose, wrap_angle};

use super::{MIN_SEGMENT_PER_RADIUS, Planner, Route, RouteError, RoutePose, SegmentKind};

pub use curve::{
    BAND_PER_TOLERANCE, DENSIFY_PER_TOLERANCE, GOAL_HEADING_ROUNDING, HEADING_BAND_PER_TOLERANCE,
    LOCAL_WORK, MAX_DENSE_POINTS, MAX_PIECE_TURN, WORK_PER_POINT,
};
pub use prepare::{DUPLICATE_PER_TOLERANCE, WINDOW_PER_TOLERANCE};

/// The fit of `poses` for `planner` (`Planner::fit`, proofs/fit.md).
pub(super) fn run(planner: &Planner, poses: &[DensePose], fit: &Fit) -> Result<Fitted, RouteError> {
    let prep = prepare::prepare(poses, fit)?;
    let dense = curve::densify(&prep, fit.tolerance(), fit.heading_tolerance())?;
    let settings = curve::Settings {
        r_min: planner.r_min(),
        tol: fit.tolerance(),
        heading_tol: fit.heading_tolerance(),
    };
    let (x0, y0) = prep.points[0];
    let start = Pose::new(x0, y0, prep.start_heading);
    // The search, then, on a path with cusps that it refuses, the search with the lookahead
    // across cusps (proofs/fit.md §1, §12): a path the first accepts is fitted as it was.
    let (pieces, bound) = curve::fit_curve(&settings, &dense, start, prep.first_direction, false)
        .or_else(|first| {
            if prep.cusps.is_empty() {
                return Err(first);
            }
            curve::fit_curve(&settings, &dense, start, prep.first_direction, true)
                .map_err(|second| curve::Stuck(first.0.max(second.0)))
        })
        .map_err(|stuck| RouteError::NoPath {
            index: prep.index[dense.src[stuck.0]],
        })?;

    // The route poses: the start, every cusp, the goal; and, where a run between them would
    // end where it starts (a closed loop, which a route pair cannot be), the start of its middle
    // piece. Each is the fitted curve's pose there, bit for bit as `Planner::build` drives the
    // segments from it, but the goal, which is the last input position exactly with the
    // curve's tangent.
    let tiny = MIN_SEGMENT_PER_RADIUS * planner.r_min();
    let is_tiny = |q0: &Pose<f64>, q1: &Pose<f64>| {
        (q1.x - q0.x).hypot(q1.y - q0.y) <= tiny
            && wrap_angle(q1.theta - q0.theta).abs() <= MIN_SEGMENT_PER_RADIUS
    };
    let mut cuts = vec![0usize];
    for k in 1..pieces.len() {
        if pieces[k].seg.direction != pieces[k - 1].seg.direction {
            cuts.push(k);
        }
    }
    cuts.push(pieces.len());
    let mut bounds = vec![0usize];
    for w in cuts.windows(2) {
        let (from, to) = (w[0], w[1]);
        if to - from >= 2 && is_tiny(&pieces[from].seg.start, &pieces[to - 1].seg.end()) {
            bounds.push(from + (to - from) / 2);
        }
        bounds.push(to);
    }
    let mut route: Vec<RoutePose> = bounds[..bounds.len() - 1]
        .iter()
        .map(|&k| RoutePose::new(pieces[k].seg.start))
        .collect();
    let (xn, yn) = prep.points[prep.points.len() - 1];
    let end = pieces[pieces.len() - 1].seg.end();
    // The goal heading: the held one where the last pose's heading is consistent (the curve
    // ends with it to `GOAL_HEADING_ROUNDING`, §4), else the curve's tangent.
    let goal_theta = prep.goal_heading.unwrap_or(end.theta);
    route.push(RoutePose::new(Pose::new(xn, yn, goal_theta)));
    let groups: Vec<Vec<(SegmentKind, f64, f64)>> = bounds
        .windows(2)
        .map(|w| {
            pieces[w[0]..w[1]]
                .iter()
                .map(|p| (p.seg.kind, p.seg.direction * p.seg.length, p.seg.radius))
                .collect()
        })
        .collect();
    let m = route.len() - 1;
    let kept: Vec<usize> = (0..=m).collect();
    let absorbed = vec![Vec::new(); m + 1];
    let route = planner.build(&route, &kept, &absorbed, |j, _, _| Ok(groups[j].clone()))?;
    Ok(Fitted {
        route,
        report: FitReport {
            input: poses.len(),
            pieces: pieces.len(),
            max_deviation: bound,
            cusps: prep.cusps.iter().map(|&c| prep.index[c]).collect(),
            duplicates: prep.duplicates,
            derived_headings: prep.derived,
            held_headings: (0..prep.points.len())
                .filter(|&k| prep.held[k].is_some())
                .map(|k| prep.index[k])
                .collect(),
        },
    })
}

/// The default lateral tolerance of the fit \[m\]: the Hausdorff distance between the fitted
/// curve and the input polyline is at most this.
pub const DEFAULT_FIT_TOLERANCE: f64 = 0.01;

/// The default heading tolerance \[rad\]: 0.1. A given heading farther than this from the
/// direction of travel of the points (forwards or backwards; the chord over
/// ±[`WINDOW_PER_TOLERANCE`] tolerances) is replaced by that direction. The chord of a path
/// sampled with ±3 mm of noise at the default tolerance is within 0.075 rad of its tangent.
pub const DEFAULT_FIT_HEADING_TOLERANCE: f64 = 0.1;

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
    /// The input indices of the poses whose heading the fit held: the curve's tangent at each is
    /// within the heading tolerance of it, forwards or backwards (proofs/fit.md §13).
    pub held_headings: Vec<usize>,
}

/// A fitted dense path: the route and what the fit did.
#[derive(Debug, Clone, PartialEq)]
pub struct Fitted {
    /// The route, cut into legs with speeds as every route is.
    pub route: Route,
    /// What the fit did.
    pub report: FitReport,
}
