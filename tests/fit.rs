//! The dense-path fit (proofs/fit.md): the Hausdorff bound, G1 and exact tangents, the
//! curvature cap, the end points, cusps as stops, staircases smoothed, duplicates, speeds within
//! every cap, errors and arbitrary input.

mod common;

use std::collections::HashMap;

use common::dense::{self, DenseCase};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::route::fit::{DUPLICATE_PER_TOLERANCE, GOAL_HEADING_ROUNDING};
use sordalen::route::{
    DEFAULT_FIT_HEADING_TOLERANCE, DEFAULT_FIT_TOLERANCE, DensePose, Fit, Fitted, Planner,
    RouteError, Segment, SegmentKind,
};
use sordalen::{Gains, Pose};

/// The sampling step of the Hausdorff check, in tolerances: the curve and the polyline are
/// sampled every σ = this·tol, so a sampled point-set distance exceeds the true distance to the
/// set by at most σ/2 (proofs/fit.md §1).
const SAMPLE_PER_TOLERANCE: f64 = 0.1;

/// The round-off allowed on top of the sampling error in the Hausdorff check \[m\]: the
/// distances of a few metres are formed with a few roundings each (proofs/fit.md §1).
const HAUSDORFF_ROUNDING: f64 = 1e-9;

/// How far a waypoint may lie from the curve's pose at its station, and the curve's end from
/// the last input position \[m, rad\]: the rounding of the stations' sums over a route of at
/// most 60 m (proofs/fit.md §2, §4).
const WAYPOINT_ROUNDING: f64 = 1e-9;

/// A straight staircase of `steps` grid steps is fitted with at most
/// max(1, ⌈steps / `STAIRCASE_STEPS_PER_PIECE`⌉) pieces (proofs/fit.md §6).
const STAIRCASE_STEPS_PER_PIECE: usize = 10;

/// The round-off allowed on a held heading's check \[rad\] (proofs/fit.md §13): the headings of
/// the sampled poses are formed by `Segment::pose_at` with a few roundings each.
const HEADING_ROUNDING: f64 = 1e-9;

/// The relative rounding allowed on a speed cap (proofs/fit.md §7): the caps are formed by the
/// same products and square roots, at most a few ulps apart.
const CAP_ROUNDING: f64 = 1e-12;

/// The rounding of the stations \[m\] (proofs/fit.md §7): a leg's length ℓ is recomputed from
/// the stations, so its cap ℓ/T carries STATION_ROUNDING/T, and an arc counts as covered by a
/// leg where they overlap by more than this.
const STATION_ROUNDING: f64 = 1e-9;

/// The planner the generated paths are fitted with: r_min = `DENSE_R_MIN`, 0.4 m/s, γ = k = 2.
fn planner() -> Planner {
    Planner::new(dense::DENSE_R_MIN, 0.4, Gains::new(2.0, 2.0).unwrap()).unwrap()
}

/// `case` fitted at its tolerance by `planner`.
fn fit(planner: &Planner, case: &DenseCase) -> Result<Fitted, RouteError> {
    planner.fit(
        &case.poses,
        &Fit::new().with_tolerance(case.tolerance).unwrap(),
    )
}

/// The kept polyline: the input positions but the duplicates the report lists.
fn kept(poses: &[DensePose], duplicates: &[usize]) -> Vec<(f64, f64)> {
    poses
        .iter()
        .enumerate()
        .filter(|(i, _)| duplicates.binary_search(i).is_err())
        .map(|(_, p)| (p.x, p.y))
        .collect()
}

/// Points every `step` (or closer) along the polyline, its vertices included.
fn sample_polyline(points: &[(f64, f64)], step: f64) -> Vec<(f64, f64)> {
    let mut out = vec![points[0]];
    for w in points.windows(2) {
        let len = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
        let n = (len / step).ceil().max(1.0) as usize;
        for k in 1..=n {
            let f = k as f64 / n as f64;
            out.push((
                w[0].0 + f * (w[1].0 - w[0].0),
                w[0].1 + f * (w[1].1 - w[0].1),
            ));
        }
    }
    out
}

/// Points every `step` (or closer) along the segments, each driven from its own start with
/// `Segment::pose_at` (the exact solution of eq. (1)), their ends included.
fn sample_curve(segments: &[Segment], step: f64) -> Vec<(f64, f64)> {
    let mut out = vec![(segments[0].start.x, segments[0].start.y)];
    for seg in segments {
        let n = (seg.length / step).ceil().max(1.0) as usize;
        for k in 1..=n {
            let q = seg.pose_at(seg.length * k as f64 / n as f64);
            out.push((q.x, q.y));
        }
    }
    out
}

/// Poses every `step` (or closer) along the segments, as `sample_curve`.
fn sample_curve_poses(segments: &[Segment], step: f64) -> Vec<Pose<f64>> {
    let mut out = vec![segments[0].start];
    for seg in segments {
        let n = (seg.length / step).ceil().max(1.0) as usize;
        for k in 1..=n {
            out.push(seg.pose_at(seg.length * k as f64 / n as f64));
        }
    }
    out
}

/// The held headings of proofs/fit.md §13: for each pose `report.held_headings` lists (given
/// and consistent), some point of the curve within the tolerance (plus the sampling error σ/2)
/// has a tangent within the heading tolerance of its heading, forwards or backwards, plus
/// σ/(2·r_min) (the heading turns at most 1/r_min per metre) and `HEADING_ROUNDING`; where the
/// last pose's heading is held, the goal is the last input pose exactly (§4: the generators'
/// headings are the cart's, so it agrees with the last run's driving direction).
fn check_held_headings(
    planner: &Planner,
    case: &DenseCase,
    fitted: &Fitted,
) -> Result<(), TestCaseError> {
    let report = &fitted.report;
    let tol = case.tolerance;
    let step = SAMPLE_PER_TOLERANCE * tol;
    let samples = sample_curve_poses(fitted.route.segments(), step);
    let reach = tol + 0.5 * step;
    let allowed = DEFAULT_FIT_HEADING_TOLERANCE + 0.5 * step / planner.r_min() + HEADING_ROUNDING;
    for &i in &report.held_headings {
        let p = case.poses[i];
        prop_assert!(!report.duplicates.contains(&i));
        let h = p.theta.expect("a held heading is given");
        let best = samples
            .iter()
            .filter(|q| (q.x - p.x).hypot(q.y - p.y) <= reach)
            .map(|q| {
                let e = sordalen::wrap_angle(q.theta - h).abs();
                e.min(PI_ - e)
            })
            .fold(f64::INFINITY, f64::min);
        prop_assert!(
            best <= allowed,
            "pose {i}: heading off by {best} > {allowed}"
        );
    }
    let n = case.poses.len() - 1;
    if report.held_headings.last() == Some(&n) {
        let last = case.poses[n];
        let goal = fitted.route.goal();
        prop_assert_eq!(
            (goal.x, goal.y, goal.theta),
            (last.x, last.y, last.theta.unwrap())
        );
    }
    Ok(())
}

/// A grid of cells of side `cell` over `points`, for nearest-point queries.
struct Grid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<(f64, f64)>>,
}

impl Grid {
    fn new(points: &[(f64, f64)], cell: f64) -> Self {
        let mut cells: HashMap<(i64, i64), Vec<(f64, f64)>> = HashMap::new();
        for &p in points {
            cells
                .entry(((p.0 / cell).floor() as i64, (p.1 / cell).floor() as i64))
                .or_default()
                .push(p);
        }
        Self { cell, cells }
    }

    /// The distance from `p` to the nearest point, where it is within `cell`; else +∞.
    fn nearest(&self, p: (f64, f64)) -> f64 {
        let (i, j) = (
            (p.0 / self.cell).floor() as i64,
            (p.1 / self.cell).floor() as i64,
        );
        let mut best = f64::INFINITY;
        for di in -1..=1 {
            for dj in -1..=1 {
                if let Some(v) = self.cells.get(&(i + di, j + dj)) {
                    for q in v {
                        best = best.min((q.0 - p.0).hypot(q.1 - p.1));
                    }
                }
            }
        }
        if best <= self.cell {
            best
        } else {
            f64::INFINITY
        }
    }
}

/// The sampled Hausdorff distance between the fitted curve and the kept polyline: the larger of
/// the two directed sampled distances, each sample's distance to the other's samples.
fn sampled_hausdorff(fitted: &Fitted, poses: &[DensePose], tol: f64) -> f64 {
    let step = SAMPLE_PER_TOLERANCE * tol;
    let poly = sample_polyline(&kept(poses, &fitted.report.duplicates), step);
    let curve = sample_curve(fitted.route.segments(), step);
    let (gp, gc) = (Grid::new(&poly, 1.5 * tol), Grid::new(&curve, 1.5 * tol));
    let a = poly.iter().map(|&p| gc.nearest(p)).fold(0.0, f64::max);
    let b = curve.iter().map(|&p| gp.nearest(p)).fold(0.0, f64::max);
    a.max(b)
}

/// The checks of proofs/fit.md §1–§4 and §7 on one fitted case.
fn check_fitted(planner: &Planner, case: &DenseCase, fitted: &Fitted) -> Result<(), TestCaseError> {
    let tol = case.tolerance;
    let (route, report) = (&fitted.route, &fitted.report);
    // §1: the bound verified is within the tolerance, and the sampled distance within it.
    prop_assert!(
        report.max_deviation <= tol,
        "{} > {tol}",
        report.max_deviation
    );
    let sampled = sampled_hausdorff(fitted, &case.poses, tol);
    let allowed = report.max_deviation + 0.5 * SAMPLE_PER_TOLERANCE * tol + HAUSDORFF_ROUNDING;
    prop_assert!(
        sampled <= allowed,
        "sampled Hausdorff {sampled} > {allowed} ({})",
        case.kind
    );
    // §2: G1, bit for bit, and every waypoint on the curve at its station with its tangent.
    let segs = route.segments();
    prop_assert_eq!(report.pieces, segs.len());
    for w in segs.windows(2) {
        prop_assert_eq!(w[1].start, w[0].end());
    }
    for (i, wp) in route.waypoints().iter().enumerate() {
        let q = route.pose_at(route.stations()[i]);
        prop_assert!((wp.pose.x - q.x).hypot(wp.pose.y - q.y) <= WAYPOINT_ROUNDING);
        prop_assert!(sordalen::wrap_angle(wp.pose.theta - q.theta).abs() <= WAYPOINT_ROUNDING);
    }
    // §3: the curvature cap.
    for s in segs {
        if s.kind != SegmentKind::Straight {
            prop_assert!(s.radius >= planner.r_min(), "radius {}", s.radius);
        }
    }
    // §4: the end points.
    let (first, last) = (case.poses[0], case.poses[case.poses.len() - 1]);
    let p1 = route.waypoints()[0].pose;
    prop_assert_eq!((p1.x, p1.y), (first.x, first.y));
    prop_assert_eq!(segs[0].start, p1);
    let goal = route.goal();
    prop_assert_eq!((goal.x, goal.y), (last.x, last.y));
    let end = segs[segs.len() - 1].end();
    prop_assert!((end.x - goal.x).hypot(end.y - goal.y) <= WAYPOINT_ROUNDING);
    prop_assert!(sordalen::wrap_angle(end.theta - goal.theta).abs() <= WAYPOINT_ROUNDING);
    // §12: no route pose merged below the resolution length.
    prop_assert!(route.merges().is_empty(), "{:?}", route.merges());
    // §7 and the validation: every speed within every cap.
    route
        .path()
        .map_err(|e| TestCaseError::fail(format!("{e}")))?;
    check_speeds(planner, fitted)?;
    Ok(())
}

/// Every waypoint speed within v_top and, for each adjacent leg, ℓ/T and, on every arc the leg
/// covers, ω_max·R and √(a_lat·R) (proofs/fit.md §7), R that arc's own radius.
fn check_speeds(planner: &Planner, fitted: &Fitted) -> Result<(), TestCaseError> {
    let route = &fitted.route;
    let (st, segs) = (route.stations(), route.segments());
    let mut starts = vec![0.0];
    for s in segs {
        starts.push(starts[starts.len() - 1] + s.length);
    }
    // The cap of the leg from station a to station b: the least over the arcs it overlaps.
    let leg_cap = |a: f64, b: f64| -> f64 {
        let mut cap = (b - a + STATION_ROUNDING) / planner.leg_time();
        for (k, s) in segs.iter().enumerate() {
            let (s0, s1) = (starts[k], starts[k + 1]);
            let overlap = s1.min(b) - s0.max(a);
            if s.kind != SegmentKind::Straight && overlap > STATION_ROUNDING {
                if let Some(w) = planner.omega_max() {
                    cap = cap.min(w * s.radius);
                }
                if let Some(acc) = planner.lateral_accel() {
                    cap = cap.min((acc * s.radius).sqrt());
                }
            }
        }
        cap
    };
    let n = route.waypoints().len();
    for (i, wp) in route.waypoints().iter().enumerate() {
        let v = wp.v.abs();
        prop_assert!(v <= planner.top_speed() * (1.0 + CAP_ROUNDING));
        if i > 0 {
            let cap = leg_cap(st[i - 1], st[i]);
            prop_assert!(
                v <= cap * (1.0 + CAP_ROUNDING),
                "v_{i} = {v} > {cap} (leg in)"
            );
        }
        let next = if i + 1 < n { st[i + 1] } else { route.length() };
        let cap = leg_cap(st[i], next);
        prop_assert!(
            v <= cap * (1.0 + CAP_ROUNDING),
            "v_{i} = {v} > {cap} (leg out)"
        );
    }
    Ok(())
}

/// The fit of `case`: every smooth curve, staircase and path with cusps must be accepted
/// (proofs/fit.md §12).
fn accepted(r: Result<Fitted, RouteError>, case: &DenseCase) -> Result<Fitted, TestCaseError> {
    r.map_err(|e| TestCaseError::fail(format!("{} refused: {e}", case.kind)))
}

/// The cusps of a case found where they were made, and each a stop (proofs/fit.md §5).
fn check_cusps(case: &DenseCase, fitted: &Fitted) -> Result<(), TestCaseError> {
    prop_assert_eq!(&fitted.report.cusps, &case.cusps);
    let route = &fitted.route;
    prop_assert_eq!(route.cusps(), case.cusps.len());
    // At every change of direction the waypoint is a stop; every speed has its leg's sign.
    let segs = route.segments();
    let mut starts = vec![0.0];
    for s in segs {
        starts.push(starts[starts.len() - 1] + s.length);
    }
    let dir_at = |s: f64| -> f64 {
        let k = starts
            .iter()
            .rposition(|&x| x <= s)
            .unwrap_or(0)
            .min(segs.len() - 1);
        segs[k].direction
    };
    let st = route.stations();
    let n = route.waypoints().len();
    for (i, wp) in route.waypoints().iter().enumerate() {
        let next = if i + 1 < n { st[i + 1] } else { route.length() };
        let d_out = dir_at(0.5 * (st[i] + next));
        prop_assert!(wp.v == 0.0 || wp.v.signum() == d_out);
        if i > 0 {
            let d_in = dir_at(0.5 * (st[i - 1] + st[i]));
            if d_in != d_out {
                prop_assert_eq!(wp.v, 0.0);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(common::seeded(ProptestConfig::with_cases(common::cases(96))))]

    /// Checks proofs/fit.md §1: on smooth curves, staircases and paths with cusps the sampled
    /// Hausdorff distance between the fitted curve and the kept polyline is within the bound
    /// the fit verified (≤ the tolerance) plus the sampling error σ/2 and `HAUSDORFF_ROUNDING`;
    /// with §2–§4, §7 and §13 on the same fits.
    #[test]
    fn fits_stay_within_the_tolerance(case in dense::dense_case()) {
        let planner = planner();
        let fitted = accepted(fit(&planner, &case), &case)?;
        check_fitted(&planner, &case, &fitted)?;
        check_held_headings(&planner, &case, &fitted)?;
    }

    /// Checks proofs/fit.md §5: every cusp of a path with cusps is found at its index, and is
    /// a stop; the reversed legs reverse.
    #[test]
    fn cusps_are_found_and_are_stops(case in dense::cusp_case()) {
        let planner = planner();
        let fitted = accepted(fit(&planner, &case), &case)?;
        check_cusps(&case, &fitted)?;
        check_fitted(&planner, &case, &fitted)?;
        check_held_headings(&planner, &case, &fitted)?;
    }

    /// Checks proofs/fit.md §6: a straight staircase of `steps` grid steps is fitted with at
    /// most max(1, ⌈steps / `STAIRCASE_STEPS_PER_PIECE`⌉) pieces.
    #[test]
    fn straight_staircases_are_smoothed(case in dense::straight_staircase_case()) {
        let planner = planner();
        let fitted = fit(&planner, &case).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let allowed = case.steps.div_ceil(STAIRCASE_STEPS_PER_PIECE).max(1);
        prop_assert!(
            fitted.report.pieces <= allowed,
            "{} pieces for {} steps",
            fitted.report.pieces,
            case.steps
        );
        check_fitted(&planner, &case, &fitted)?;
    }

    /// Checks proofs/fit.md §7: with ω_max and a lateral-acceleration cap every waypoint speed
    /// is within v_top, ℓ/T and ω_max·R and √(a_lat·R) of every arc of an adjacent leg.
    #[test]
    fn speeds_respect_every_cap(
        case in dense::dense_case(),
        omega in prop::option::of(0.3..3.0f64),
        a_lat in prop::option::of(0.05..2.0f64),
    ) {
        let mut planner = planner();
        if let Some(w) = omega {
            planner = planner.with_omega_max(w).unwrap();
        }
        if let Some(a) = a_lat {
            planner = planner.with_lateral_accel(a).unwrap();
        }
        let fitted = accepted(fit(&planner, &case), &case)?;
        check_speeds(&planner, &fitted)?;
        fitted.route.path().map_err(|e| TestCaseError::fail(format!("{e}")))?;
    }

    /// Checks proofs/fit.md §8: duplicates and near-duplicates (within a
    /// `DUPLICATE_PER_TOLERANCE` fraction of the tolerance of the pose before them) inserted
    /// anywhere but after the last pose are dropped and listed, and the route is the one of the
    /// input without them, bit for bit.
    #[test]
    fn duplicates_are_dropped_and_listed(
        case in dense::smooth_case(),
        inserts in prop::collection::vec((0.0..1.0f64, 0.0..0.99f64, -PI_..PI_), 1..6),
    ) {
        let planner = planner();
        let clean = fit(&planner, &case).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        let near = DUPLICATE_PER_TOLERANCE * case.tolerance;
        // Copies after the poses at the drawn places (never after the last).
        let n = case.poses.len();
        let mut after: Vec<(usize, f64, f64)> = inserts
            .iter()
            .map(|&(f, r, a)| (((f * (n - 1) as f64) as usize).min(n - 2), r, a))
            .collect();
        after.sort_by_key(|t| t.0);
        let mut poses = Vec::new();
        let mut expected = Vec::new();
        let mut k = 0;
        for (i, p) in case.poses.iter().enumerate() {
            poses.push(*p);
            while k < after.len() && after[k].0 == i {
                let (_, r, a) = after[k];
                expected.push(poses.len());
                poses.push(DensePose::new(p.x + r * near * a.cos(), p.y + r * near * a.sin()));
                k += 1;
            }
        }
        let dirty = planner
            .fit(&poses, &Fit::new().with_tolerance(case.tolerance).unwrap())
            .map_err(|e| TestCaseError::fail(format!("{e}")))?;
        prop_assert_eq!(&dirty.report.duplicates, &expected);
        prop_assert_eq!(dirty.report.input, poses.len());
        prop_assert_eq!(&dirty.route, &clean.route);
    }

    /// Checks proofs/fit.md §9: on arbitrary input and settings (any f64, NaN, ±∞, subnormals
    /// and huge values included, headings or not; the planner's r_min, cruise speed and gains
    /// and the fit's tolerance and heading tolerance drawn the same way) the fit returns Ok or
    /// Err and never panics; an Ok route validates with max_deviation ≤ tol, and a non-finite
    /// coordinate is refused naming its pose. Settings the setters refuse leave nothing to fit.
    #[test]
    fn arbitrary_input_never_panics(
        poses in prop::collection::vec(
            (any_f64(), any_f64(), prop::option::of(any_f64())),
            0..40,
        ),
        tol in prop_oneof![
            2 => Just(DEFAULT_FIT_TOLERANCE),
            2 => 1e-6..10.0f64,
            3 => any_setting(),
        ],
        heading_tol in prop_oneof![
            2 => Just(DEFAULT_FIT_HEADING_TOLERANCE),
            3 => any_setting(),
        ],
        (r_min, cruise, gamma, k) in prop_oneof![
            2 => Just((dense::DENSE_R_MIN, 0.4, 2.0, 2.0)),
            3 => (any_setting(), any_setting(), any_setting(), any_setting()),
        ],
    ) {
        let poses: Vec<DensePose> = poses
            .into_iter()
            .map(|(x, y, th)| DensePose { x, y, theta: th })
            .collect();
        let Ok(gains) = Gains::new(gamma, k) else { return Ok(()) };
        let Ok(planner) = Planner::new(r_min, cruise, gains) else { return Ok(()) };
        let Ok(settings) = Fit::new().with_tolerance(tol) else { return Ok(()) };
        let Ok(settings) = settings.with_heading_tolerance(heading_tol) else { return Ok(()) };
        let r = planner.fit(&poses, &settings);
        let bad = poses.iter().position(|p| {
            !(p.x.is_finite() && p.y.is_finite() && p.theta.is_none_or(f64::is_finite))
        });
        match (r, bad) {
            (Ok(f), None) => {
                f.route.path().map_err(|e| TestCaseError::fail(format!("{e}")))?;
                prop_assert!(f.report.max_deviation <= tol);
            }
            (Ok(_), Some(i)) => prop_assert!(false, "pose {i} is not finite, yet Ok"),
            (Err(RouteError::NonFinite { index, .. }), Some(i)) => prop_assert_eq!(index, i),
            (Err(e), Some(i)) => prop_assert!(false, "pose {i} is not finite, yet {e}"),
            (Err(_), None) => {}
        }
    }
}

/// π, for the strategies.
const PI_: f64 = core::f64::consts::PI;

/// Any f64: ordinary magnitudes most of the time, and the extremes, NaN and ±∞.
fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -10.0..10.0f64,
        1 => any::<f64>(),
        1 => prop_oneof![
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(f64::NEG_INFINITY),
            Just(f64::MAX),
            Just(-f64::MAX),
            Just(f64::MIN_POSITIVE),
            Just(0.0),
            Just(1e300),
        ],
        1 => subnormal_or_huge(),
    ]
}

/// A subnormal, a tiny normal or a huge finite f64, either sign.
fn subnormal_or_huge() -> impl Strategy<Value = f64> {
    let magnitude = prop_oneof![
        (1u64..1 << 52).prop_map(f64::from_bits),
        f64::MIN_POSITIVE..1e-290,
        1e290..f64::MAX,
    ];
    (magnitude, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
}

/// A setting: ordinary magnitudes, subnormals, tiny and huge values (mostly positive, as the
/// settings are), and any f64.
fn any_setting() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => 1e-3..10.0f64,
        2 => subnormal_or_huge().prop_map(f64::abs),
        1 => 0.0..core::f64::consts::FRAC_PI_2,
        1 => any::<f64>(),
        1 => any_f64(),
    ]
}

/// Checks proofs/fit.md §9: errors name the input pose: a NaN x, an infinite heading, too few
/// poses, every pose a duplicate of the first.
#[test]
fn fit_errors_name_the_pose() {
    let planner = planner();
    let fit = Fit::new();
    let line: Vec<DensePose> = (0..10)
        .map(|i| DensePose::new(0.05 * i as f64, 0.0))
        .collect();
    let mut nan = line.clone();
    nan[4].x = f64::NAN;
    assert!(matches!(
        planner.fit(&nan, &fit),
        Err(RouteError::NonFinite {
            index: 4,
            field: "x",
            ..
        })
    ));
    let mut inf = line.clone();
    inf[7] = inf[7].with_heading(f64::INFINITY);
    assert!(matches!(
        planner.fit(&inf, &fit),
        Err(RouteError::NonFinite {
            index: 7,
            field: "theta",
            ..
        })
    ));
    assert_eq!(
        planner.fit(&line[..1], &fit).unwrap_err(),
        RouteError::TooFewPoses { count: 1 }
    );
    assert_eq!(
        planner.fit(&[], &fit).unwrap_err(),
        RouteError::TooFewPoses { count: 0 }
    );
    let same = vec![DensePose::new(1.0, 2.0); 5];
    assert_eq!(planner.fit(&same, &fit).unwrap_err(), RouteError::NoMotion);
    // A right-angle corner that no arc of radius ≥ r_min follows within 1 cm: refused, naming
    // the last pose the fit got past.
    let mut corner: Vec<DensePose> = (0..=20)
        .map(|i| DensePose::new(0.05 * i as f64, 0.0))
        .collect();
    corner.extend((1..=20).map(|i| DensePose::new(1.0, 0.05 * i as f64)));
    match planner.fit(&corner, &fit) {
        Err(RouteError::NoPath { index }) => assert!((15..=21).contains(&index), "{index}"),
        other => panic!("{other:?}"),
    }
}

/// Checks proofs/fit.md §10: the settings' defaults and ranges: tolerance finite and > 0,
/// heading tolerance in (0, π/2), a_lat finite and > 0.
#[test]
fn fit_settings_check_their_ranges() {
    assert_eq!(DEFAULT_FIT_TOLERANCE, 0.01);
    assert_eq!(DEFAULT_FIT_HEADING_TOLERANCE, 0.1);
    assert_eq!(Fit::new(), Fit::default());
    assert_eq!(Fit::new().tolerance(), DEFAULT_FIT_TOLERANCE);
    assert_eq!(
        Fit::new().heading_tolerance(),
        DEFAULT_FIT_HEADING_TOLERANCE
    );
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            Fit::new().with_tolerance(bad),
            Err(RouteError::Setting {
                field: "tolerance",
                ..
            })
        ));
        assert!(matches!(
            planner().with_lateral_accel(bad),
            Err(RouteError::Setting { field: "a_lat", .. })
        ));
    }
    for bad in [0.0, -0.1, core::f64::consts::FRAC_PI_2, 2.0, f64::NAN] {
        assert!(matches!(
            Fit::new().with_heading_tolerance(bad),
            Err(RouteError::Setting {
                field: "heading_tolerance",
                ..
            })
        ));
    }
    assert_eq!(Fit::new().with_tolerance(0.02).unwrap().tolerance(), 0.02);
    assert_eq!(
        Fit::new()
            .with_heading_tolerance(0.3)
            .unwrap()
            .heading_tolerance(),
        0.3
    );
    assert_eq!(planner().lateral_accel(), None);
    assert_eq!(
        planner().with_lateral_accel(0.5).unwrap().lateral_accel(),
        Some(0.5)
    );
    assert_eq!(
        DensePose::from(Pose::new(1.0, 2.0, 3.0)),
        DensePose::new(1.0, 2.0).with_heading(3.0)
    );
    assert_eq!(DensePose::from((1.0, 2.0)).theta, None);
}

/// Checks proofs/fit.md §4: the start heading is the first pose's where it is consistent with
/// the points, and derived where it is absent or inconsistent; the goal heading is the curve's
/// tangent at the last position.
#[test]
fn start_and_goal_headings_are_as_documented() {
    let planner = planner();
    let line = |theta: Option<f64>| -> Vec<DensePose> {
        (0..=40)
            .map(|i| {
                let p = DensePose::new(0.05 * i as f64, 0.0);
                match theta {
                    Some(t) if i == 0 => p.with_heading(t),
                    _ => p,
                }
            })
            .collect()
    };
    let fit = Fit::new();
    let given = planner.fit(&line(Some(0.02)), &fit).unwrap();
    assert_eq!(given.route.waypoints()[0].pose.theta, 0.02);
    assert_eq!(given.report.derived_headings, 40);
    let derived = planner.fit(&line(None), &fit).unwrap();
    assert_eq!(derived.route.waypoints()[0].pose.theta, 0.0);
    assert_eq!(derived.report.pieces, 1);
    assert_eq!(derived.report.derived_headings, 41);
    let inconsistent = planner.fit(&line(Some(0.5)), &fit).unwrap();
    assert_eq!(inconsistent.route.waypoints()[0].pose.theta, 0.0);
    assert_eq!(inconsistent.report.derived_headings, 41);
    // Backwards along the points: a reversing run, the cart facing −x.
    let back = planner.fit(&line(Some(PI_)), &fit).unwrap();
    assert_eq!(back.route.waypoints()[0].pose.theta, PI_);
    assert!(back.route.segments().iter().all(|s| s.direction == -1.0));
    assert!(back.route.waypoints().iter().all(|w| w.v <= 0.0));
    let goal = derived.route.goal();
    assert_eq!((goal.x, goal.y), (2.0, 0.0));
    let end = derived.route.segments()[0].end();
    assert_eq!(goal.theta, end.theta);
}

/// Checks proofs/fit.md §7: on an arc of radius R the lateral-acceleration cap holds every
/// speed to √(a_lat·R), and it binds: the fit of a 3 rad arc of radius 2 m (left arcs of radii
/// near 2 m) at a_lat = 0.02 m/s² cruises at about √(0.04) = 0.2 m/s, below v_cruise = 0.4 m/s.
#[test]
fn the_lateral_acceleration_cap_binds_on_an_arc() {
    let planner = planner().with_lateral_accel(0.02).unwrap();
    let poses: Vec<DensePose> = (0..=300)
        .map(|i| {
            let a = i as f64 * 0.01;
            DensePose::new(2.0 * a.sin(), 2.0 - 2.0 * a.cos())
        })
        .collect();
    let fitted = planner.fit(&poses, &Fit::new()).unwrap();
    let top = fitted
        .route
        .waypoints()
        .iter()
        .map(|w| w.v.abs())
        .fold(0.0, f64::max);
    let radii: Vec<f64> = fitted.route.segments().iter().map(|s| s.radius).collect();
    let (lo, hi) = radii
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    assert!(
        fitted
            .route
            .segments()
            .iter()
            .all(|s| s.kind == SegmentKind::Left)
    );
    assert!(
        top <= (0.02 * hi).sqrt() * (1.0 + CAP_ROUNDING),
        "{top} {radii:?}"
    );
    assert!(top >= 0.99 * (0.02 * lo).sqrt(), "{top} {radii:?}");
    assert!(top < 0.3);
    check_speeds(&planner, &fitted).unwrap();
}

/// Checks proofs/fit.md §11: ◇ 5000 poses (a spline sampled every 2 cm, 100 m) are fitted
/// within the work bound, in well under a second here; the bench gives the figures.
#[test]
fn a_long_path_fits_quickly() {
    let ys: Vec<f64> = (0..60).map(|i| 0.5 * ((i as f64) * 0.7).sin()).collect();
    let samples = dense::spline_samples(&ys, 1.0, 0.02);
    let poses: Vec<DensePose> = samples
        .iter()
        .take(5000)
        .map(|&(x, y, _)| DensePose::new(x, y))
        .collect();
    assert!(poses.len() >= 3000, "{}", poses.len());
    let t = std::time::Instant::now();
    let fitted = planner().fit(&poses, &Fit::new()).unwrap();
    let elapsed = t.elapsed();
    eprintln!(
        "{} poses, {} pieces, {elapsed:?}",
        poses.len(),
        fitted.report.pieces
    );
    assert!(elapsed.as_secs_f64() < 1.0, "{elapsed:?}");
    fitted.route.path().unwrap();
}

/// A path with cusps at 43 and 59 (drawn by `cusp_case`, noise ≤ 3 mm, no headings) that the
/// search without the cusp trials refused at pose 44 (proofs/fit.md §12).
const ONCE_REFUSED: &[(f64, f64)] = &[
    (-0.32557617343090606, -3.010277219724044),
    (-0.2855985710538244, -2.9888220399670913),
    (-0.2407635763898328, -2.9704693044890176),
    (-0.2026864886673739, -2.9525886415972957),
    (-0.16073052514686803, -2.9303377277653366),
    (-0.12162724722143992, -2.9093196586296695),
    (-0.08107450349429672, -2.8842132485351297),
    (-0.040940790930395925, -2.859006138394852),
    (-0.004084815287675198, -2.834538427474482),
    (0.03169354274748736, -2.8064091651376293),
    (0.06978463169082434, -2.7779683857738062),
    (0.103494398775954, -2.7485470848278717),
    (0.13905489413025343, -2.720171713068052),
    (0.17311548927912612, -2.6874789692656744),
    (0.20390581837817423, -2.6554527105990684),
    (0.23749097519454332, -2.6229607561535695),
    (0.26898089398700753, -2.588590918063561),
    (0.2968515248554695, -2.554716744914169),
    (0.32789583485275303, -2.519223048044274),
    (0.35549446550973945, -2.479456258400024),
    (0.38105650334153934, -2.4452033352777276),
    (0.4054691095649602, -2.403101199185667),
    (0.4307000673956049, -2.3677134436539027),
    (0.4529779902459383, -2.3255924506891303),
    (0.4755151831000135, -2.28798070193141),
    (0.49574621548929654, -2.2439197878383483),
    (0.5158615582632787, -2.2049072496460647),
    (0.5358683496562694, -2.1629508623351272),
    (0.554577349339117, -2.1214859243859263),
    (0.5704662255740864, -2.0748367794943214),
    (0.5852999853291455, -2.0355766991253237),
    (0.59625045938536, -1.9885251449452706),
    (0.6103168466104789, -1.9462655630281689),
    (0.6200776713090032, -1.8999318938442709),
    (0.631295081316124, -1.85548422753381),
    (0.6399345413516836, -1.8101242810981026),
    (0.6463709627586812, -1.7668967109731974),
    (0.6529401620795692, -1.7191016639658405),
    (0.6572411646084372, -1.6740082520892183),
    (0.658698477518103, -1.6290424023260477),
    (0.6599523699720715, -1.5806400211566596),
    (0.6601630295288167, -1.5360859942343144),
    (0.6609454028072369, -1.4911220698915602),
    (0.6591962273939904, -1.4469764411374422),
    (0.6613564562278956, -1.4910778655553112),
    (0.6704508949124668, -1.5356575814352187),
    (0.6763050667220297, -1.5799068711821265),
    (0.6862976336762127, -1.6248591699757011),
    (0.696554038249432, -1.672521570135579),
    (0.7062885204569834, -1.7138928061780094),
    (0.7243839291967771, -1.7585105806779275),
    (0.7402637306830498, -1.8044118005131535),
    (0.7551718866148404, -1.843492738293414),
    (0.7757102428335327, -1.8847208795684227),
    (0.7955892111855231, -1.9291822761314927),
    (0.8181357750876553, -1.968111715045974),
    (0.8404010716434588, -2.004606480598558),
    (0.8666756071534691, -2.0457835016598303),
    (0.8948429122376612, -2.081156194190114),
    (0.9210023515986271, -2.1201317763130727),
    (0.893418883233204, -2.0843538013199128),
    (0.8653182890665486, -2.0490054158517164),
    (0.8347800365515713, -2.010970312737274),
    (0.8078034570826707, -1.976306696619773),
    (0.7796976366882975, -1.9426314076431765),
    (0.7485194040771719, -1.9056616837734783),
    (0.7228055043064963, -1.872687442976612),
    (0.6929915132819066, -1.8379418255424298),
    (0.6652068833046932, -1.798669787726492),
    (0.6363095276271998, -1.7645371591044785),
    (0.6087990504750835, -1.7306389106102011),
    (0.5791426970624327, -1.694118858937731),
    (0.5503837610977915, -1.6600150785973162),
    (0.5199270243867584, -1.6253531459033213),
    (0.4899464407803791, -1.590792257796188),
    (0.4621081084890973, -1.555382664496905),
    (0.43519117399086416, -1.5194259015606395),
    (0.40487011372866333, -1.4817494431302995),
    (0.37599719558774686, -1.4485438940851778),
    (0.3491723915251439, -1.4128725430793765),
    (0.3199922986359915, -1.378602265273632),
    (0.2924327866698167, -1.3403528603792032),
    (0.26343528109152387, -1.3072252919848155),
    (0.233217706635535, -1.271247307849408),
    (0.20534836991747968, -1.236614862294266),
];

/// Checks proofs/fit.md §12: the path with cusps that an earlier search refused at the first
/// pose after its first cusp is fitted, its cusps found, within the tolerance.
#[test]
fn a_cusp_path_once_refused_is_fitted() {
    let poses: Vec<DensePose> = ONCE_REFUSED
        .iter()
        .map(|&(x, y)| DensePose::new(x, y))
        .collect();
    let case = DenseCase {
        poses,
        tolerance: dense::DENSE_TOLERANCE,
        cusps: vec![43, 59],
        steps: 0,
        kind: "cusps",
    };
    let planner = planner();
    let fitted = fit(&planner, &case).unwrap();
    check_cusps(&case, &fitted).unwrap();
    check_fitted(&planner, &case, &fitted).unwrap();
}

/// A path with cusps at 19 and 40 (drawn by `cusp_case`, spacing about 9 cm, noise ≤ 3 mm, no
/// headings; shrunk by proptest) that the fit's first search refuses at its second cusp
/// (proofs/fit.md §12).
const REFUSED_AT_A_CUSP: &[(f64, f64)] = &[
    (-0.0007561520144000116, -0.0024858407233004903),
    (-0.0033971170107481427, -0.09257306188176564),
    (-0.006233449475038468, -0.18102809526036182),
    (-0.0057717804143338075, -0.27320627314537416),
    (-0.00032071281212173847, -0.36464729366586035),
    (0.010454712732404291, -0.45746348602259096),
    (0.022955198726878543, -0.5459374370404008),
    (0.0411559767113825, -0.6352155908782127),
    (0.05963497055978745, -0.7254786164407881),
    (0.08562760793739518, -0.8137129483444261),
    (0.11340119772456506, -0.899157414308734),
    (0.13999482697020132, -0.9892249864882042),
    (0.17506956401477142, -1.069912581757427),
    (0.21338631132954608, -1.1536732833198033),
    (0.25609468855945866, -1.234525169791697),
    (0.2967040845031041, -1.315193111152994),
    (0.3448895396045197, -1.3935039479962248),
    (0.39256787465942294, -1.4696800069469513),
    (0.445885941963547, -1.5464782906682926),
    (0.5050446134635876, -1.6186893285037625),
    (0.4495490780627827, -1.5452443090995154),
    (0.39979868758824033, -1.4721004397672095),
    (0.35216974571741816, -1.3931016509052365),
    (0.30862303864404844, -1.3111589630440479),
    (0.2743279150026968, -1.2289999813688353),
    (0.24385991119691178, -1.1445272031597278),
    (0.21498987406528264, -1.0565237991807606),
    (0.1958421400370077, -0.9673915679694897),
    (0.177193933486064, -0.8815952203257439),
    (0.16883799826430265, -0.7914721541060687),
    (0.16247404401931712, -0.6999900956797136),
    (0.16258368600493434, -0.6075790298829638),
    (0.16761283333517235, -0.5185632487118667),
    (0.17693511676926219, -0.42445976894463194),
    (0.19001409074014464, -0.33832786647772567),
    (0.2108524378380514, -0.24917664800097353),
    (0.23862312909027528, -0.16072514949815864),
    (0.2692341891267762, -0.07747664116038096),
    (0.30588352700050014, 0.007160913615730994),
    (0.3494842502602534, 0.08978752346160046),
    (0.3919076786419481, 0.1659841961399826),
    (0.3466717120047502, 0.09540149559151594),
    (0.3033305493999782, 0.023447358564960566),
    (0.2586560657874583, -0.048729862740606436),
    (0.2147913313814594, -0.11956368681784858),
    (0.17533447922051257, -0.1871255786080403),
    (0.12810207586493083, -0.2565619170830277),
];

/// Checks proofs/fit.md §12: the path with cusps that the fit's first search refuses (`NoPath`
/// at its second cusp, pose 40, with 100 times the work bounds too) is fitted by the search with
/// the lookahead across cusps, its cusps found at 19 and 40 and each a stop, within the
/// tolerance (§1–§4 and §7 checked as the properties check them).
#[test]
fn a_cusp_path_once_refused_at_its_second_cusp_is_fitted() {
    let poses: Vec<DensePose> = REFUSED_AT_A_CUSP
        .iter()
        .map(|&(x, y)| DensePose::new(x, y))
        .collect();
    assert_eq!(poses.len(), 47);
    let case = DenseCase {
        poses,
        tolerance: dense::DENSE_TOLERANCE,
        cusps: vec![19, 40],
        steps: 0,
        kind: "cusps",
    };
    let planner = planner();
    let fitted = fit(&planner, &case).unwrap();
    check_cusps(&case, &fitted).unwrap();
    check_fitted(&planner, &case, &fitted).unwrap();
}

/// A path with cusps at 6 and 18 (38 poses; drawn by `cusp_case`'s generator at its hardest
/// corner: noise 3 mm, spacing 7–10 cm, no headings) that the fit's first search refuses at
/// its second cusp (proofs/fit.md §12).
const REFUSED_AT_A_NOISY_CUSP: &[(f64, f64)] = &[
    (4.446050607774546, 0.5652074592225407),
    (4.371334252576331, 0.6038840275541935),
    (4.293657600656404, 0.634092386145712),
    (4.211518858491387, 0.6741306359604086),
    (4.137893564829215, 0.7056018755338297),
    (4.054654705880709, 0.7391069664188818),
    (3.978235750693258, 0.7728630780947273),
    (4.061690622016058, 0.736146180800918),
    (4.1446674171227675, 0.6891991483572941),
    (4.215968841656868, 0.6355872260911718),
    (4.291089711054397, 0.5808112734623158),
    (4.3552289725220446, 0.5149411794435245),
    (4.414611684120994, 0.44281094913884606),
    (4.467700770690356, 0.3698517018647883),
    (4.5179525176351065, 0.2896141263235328),
    (4.560804986104886, 0.20545700750202503),
    (4.58957628284914, 0.1225081077105987),
    (4.616010520336315, 0.03221722459993182),
    (4.637278693039023, -0.05636424535060933),
    (4.626188529002737, 0.03587465823958054),
    (4.616842094246128, 0.13422907219447575),
    (4.607032160518743, 0.23191058793148217),
    (4.606138920311303, 0.32944715344286146),
    (4.610815972426826, 0.42471912346993335),
    (4.611437404336988, 0.5212740957808611),
    (4.621823159357484, 0.6169785435714215),
    (4.636665182312103, 0.7131907441330798),
    (4.654906979880813, 0.8081795939279547),
    (4.676305664772917, 0.8984280902850066),
    (4.697592506300865, 0.9928431768799667),
    (4.727199109039546, 1.0828753068831507),
    (4.758998658467773, 1.1732149551622384),
    (4.7962057187522715, 1.2629838820838144),
    (4.831644551555644, 1.3565424081157198),
    (4.877570685787696, 1.4400246570691375),
    (4.924467529386955, 1.5245869588966883),
    (4.973334410777317, 1.6100357499624733),
    (5.025721321587799, 1.6854600632624226),
];

/// Checks proofs/fit.md §12: a path with cusps at 6 and 18 that the fit's first search refuses
/// (`NoPath` at its second cusp, pose 18) is fitted by the search with the lookahead across
/// cusps, its cusps found and each a stop, within the tolerance (§1–§4 and §7 checked as the
/// properties check them).
#[test]
fn a_noisy_cusp_path_refused_by_the_first_search_is_fitted() {
    let poses: Vec<DensePose> = REFUSED_AT_A_NOISY_CUSP
        .iter()
        .map(|&(x, y)| DensePose::new(x, y))
        .collect();
    assert_eq!(poses.len(), 38);
    let case = DenseCase {
        poses,
        tolerance: dense::DENSE_TOLERANCE,
        cusps: vec![6, 18],
        steps: 0,
        kind: "cusps",
    };
    let planner = planner();
    let fitted = fit(&planner, &case).unwrap();
    check_cusps(&case, &fitted).unwrap();
    check_fitted(&planner, &case, &fitted).unwrap();
}

/// Checks proofs/fit.md §9: the fit of subnormal settings and coordinates that once panicked
/// (`f64::clamp` with NaN bounds: the interval of curvatures was ±∞ wide, r_min being
/// subnormal) returns; its admissible intervals are infeasible, and no piece is fitted.
#[test]
fn a_fit_of_subnormal_settings_returns_without_a_panic() {
    let planner = Planner::new(
        1.265e-321,
        1.4417760397e-314,
        Gains::new(1.68877e-319, 3.06953737e-315).unwrap(),
    )
    .unwrap();
    let fit = Fit::new()
        .with_tolerance(1.776582408901844e-307)
        .unwrap()
        .with_heading_tolerance(3.033155889202398e-144)
        .unwrap();
    let r = planner.fit(
        &[
            DensePose::new(2.64424604e-314, 2.715491650646e-312).with_heading(3.4732834359435e-310),
            DensePose::new(4.859561154262343e-305, 3.67105271837e-312).with_heading(1.0),
        ],
        &fit,
    );
    assert_eq!(r.map(|f| f.report), Err(RouteError::NoPath { index: 0 }));
}

/// Checks proofs/fit.md §13: a line and a quarter circle of radius 1 m with exact headings
/// (goal heading as §4 says), at r_min = 0.5 m, ε = 0.02 and 50 Hz, ends at the last input pose exactly (heading
/// π/2, where the fit without held headings ended at 1.4625 rad), with 4 pieces (a line, an arc
/// into the quarter circle, and the biarc to the goal pose) and every heading held; without the
/// headings the goal heading is the curve's tangent.
#[test]
fn a_line_and_a_quarter_circle_end_with_the_goal_heading() {
    use core::f64::consts::FRAC_PI_2;
    let path = |headings: bool| -> Vec<DensePose> {
        let h = |p: DensePose, t: f64| if headings { p.with_heading(t) } else { p };
        let mut poses: Vec<DensePose> = (0..40)
            .map(|i| h(DensePose::new(0.05 * i as f64, 0.0), 0.0))
            .collect();
        poses.extend((0..=31).map(|i| {
            let phi = i as f64 / 31.0 * FRAC_PI_2;
            h(DensePose::new(2.0 + phi.sin(), 1.0 - phi.cos()), phi)
        }));
        poses
    };
    let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0).unwrap())
        .unwrap()
        .with_rate(50.0)
        .unwrap()
        .with_eps(0.02)
        .unwrap();
    let given = path(true);
    let fitted = planner.fit(&given, &Fit::new()).unwrap();
    let last = given[given.len() - 1];
    let goal = fitted.route.goal();
    assert_eq!((goal.x, goal.y, goal.theta), (last.x, last.y, FRAC_PI_2));
    assert_eq!(fitted.report.pieces, 4);
    assert_eq!(fitted.report.derived_headings, 0);
    assert_eq!(
        fitted.report.held_headings,
        (0..given.len()).collect::<Vec<_>>()
    );
    let segs = fitted.route.segments();
    let end = segs[segs.len() - 1].end();
    assert!(sordalen::wrap_angle(end.theta - FRAC_PI_2).abs() <= GOAL_HEADING_ROUNDING);
    let bare = planner.fit(&path(false), &Fit::new()).unwrap();
    let segs = bare.route.segments();
    assert_eq!(bare.route.goal().theta, segs[segs.len() - 1].end().theta);
    assert!((bare.route.goal().theta - FRAC_PI_2).abs() > DEFAULT_FIT_HEADING_TOLERANCE);
}
/// A case a property of this file drew (proofs/fit.md §13): a staircase with step headings; (x, y, heading).
#[allow(clippy::approx_constant)] // the drawn values, written out
const STAIRCASE_HELD_A: &[(f64, f64, f64)] = &[
    (0.0, 0.0, -2.356194490192345),
    (
        -0.07484472125684241,
        -0.07484472125684241,
        -2.356194490192345,
    ),
    (
        -0.14968944251368482,
        -0.14968944251368482,
        -2.356194490192345,
    ),
    (
        -0.22453416377052723,
        -0.22453416377052723,
        -2.356194490192345,
    ),
    (
        -0.29937888502736965,
        -0.29937888502736965,
        -1.5707963267948966,
    ),
    (
        -0.29937888502736965,
        -0.37422360628421203,
        -2.356194490192345,
    ),
    (
        -0.37422360628421203,
        -0.44906832754105447,
        -2.356194490192345,
    ),
    (
        -0.44906832754105447,
        -0.5239130487978969,
        -2.356194490192345,
    ),
    (-0.5239130487978969, -0.5987577700547393, -2.356194490192345),
    (-0.5987577700547393, -0.6736024913115817, -2.356194490192345),
    (-0.6736024913115817, -0.7484472125684241, -2.356194490192345),
    (-0.7484472125684241, -0.8232919338252666, -2.356194490192345),
    (
        -0.8232919338252666,
        -0.8981366550821089,
        -1.5707963267948966,
    ),
    (-0.8232919338252666, -0.9729813763389513, -2.356194490192345),
    (-0.8981366550821089, -1.0478260975957938, -2.356194490192345),
    (-0.9729813763389513, -1.1226708188526362, -2.356194490192345),
    (-1.0478260975957938, -1.1975155401094786, -2.356194490192345),
    (-1.1226708188526362, -1.272360261366321, -2.356194490192345),
    (-1.1975155401094786, -1.3472049826231633, -2.356194490192345),
    (-1.272360261366321, -1.4220497038800057, -2.356194490192345),
    (
        -1.3472049826231633,
        -1.4968944251368481,
        -1.5707963267948966,
    ),
    (-1.3472049826231633, -1.5717391463936907, -2.356194490192345),
    (-1.4220497038800057, -1.646583867650533, -2.356194490192345),
    (-1.4968944251368481, -1.7214285889073755, -2.356194490192345),
    (-1.5717391463936907, -1.7962733101642179, -2.356194490192345),
    (-1.646583867650533, -1.8711180314210603, -2.356194490192345),
];

/// `STAIRCASE_HELD_A` as a case: tolerance 0.08981366550821089 m, cusps [].
fn staircase_held_a_case() -> DenseCase {
    DenseCase {
        poses: STAIRCASE_HELD_A
            .iter()
            .map(|&(x, y, t)| DensePose::new(x, y).with_heading(t))
            .collect(),
        tolerance: 0.08981366550821089,
        cusps: vec![],
        steps: 25,
        kind: "staircase",
    }
}

/// A case a property of this file drew (proofs/fit.md §13): a straight staircase with step headings (π/2 and 3π/4), which the first held headings (consistent at their own pose only) refused; (x, y, heading).
#[allow(clippy::approx_constant)] // the drawn values, written out
const STAIRCASE_HELD_B: &[(f64, f64, f64)] = &[
    (0.0, 0.0, 1.5707963267948966),
    (0.0, 0.025, 1.5707963267948966),
    (0.0, 0.05, 1.5707963267948966),
    (0.0, 0.07500000000000001, 2.356194490192345),
    (-0.025, 0.1, 1.5707963267948966),
    (-0.025, 0.125, 1.5707963267948966),
    (-0.025, 0.15000000000000002, 1.5707963267948966),
    (-0.025, 0.17500000000000002, 1.5707963267948966),
    (-0.025, 0.2, 1.5707963267948966),
    (-0.025, 0.225, 1.5707963267948966),
    (-0.025, 0.25, 1.5707963267948966),
    (-0.025, 0.275, 2.356194490192345),
    (-0.05, 0.30000000000000004, 1.5707963267948966),
    (-0.05, 0.325, 1.5707963267948966),
    (-0.05, 0.35000000000000003, 1.5707963267948966),
    (-0.05, 0.375, 1.5707963267948966),
    (-0.05, 0.4, 1.5707963267948966),
    (-0.05, 0.42500000000000004, 1.5707963267948966),
    (-0.05, 0.45, 1.5707963267948966),
    (-0.05, 0.47500000000000003, 2.356194490192345),
    (-0.07500000000000001, 0.5, 1.5707963267948966),
    (-0.07500000000000001, 0.525, 1.5707963267948966),
    (-0.07500000000000001, 0.55, 1.5707963267948966),
    (-0.07500000000000001, 0.5750000000000001, 1.5707963267948966),
    (-0.07500000000000001, 0.6000000000000001, 1.5707963267948966),
    (-0.07500000000000001, 0.625, 1.5707963267948966),
    (-0.07500000000000001, 0.65, 1.5707963267948966),
    (-0.07500000000000001, 0.675, 2.356194490192345),
    (-0.1, 0.7000000000000001, 1.5707963267948966),
    (-0.1, 0.7250000000000001, 1.5707963267948966),
    (-0.1, 0.75, 1.5707963267948966),
    (-0.1, 0.775, 1.5707963267948966),
    (-0.1, 0.8, 1.5707963267948966),
    (-0.1, 0.8250000000000001, 1.5707963267948966),
    (-0.1, 0.8500000000000001, 1.5707963267948966),
    (-0.1, 0.875, 2.356194490192345),
    (-0.125, 0.9, 1.5707963267948966),
    (-0.125, 0.925, 1.5707963267948966),
    (-0.125, 0.9500000000000001, 1.5707963267948966),
    (-0.125, 0.9750000000000001, 1.5707963267948966),
    (-0.125, 1.0, 1.5707963267948966),
];

/// `STAIRCASE_HELD_B` as a case: tolerance 0.03 m, cusps [].
fn staircase_held_b_case() -> DenseCase {
    DenseCase {
        poses: STAIRCASE_HELD_B
            .iter()
            .map(|&(x, y, t)| DensePose::new(x, y).with_heading(t))
            .collect(),
        tolerance: 0.03,
        cusps: vec![],
        steps: 40,
        kind: "staircase",
    }
}

/// A case a property of this file drew (proofs/fit.md §13): a path with cusps with one heading inconsistent near its cusp; (x, y, heading).
#[allow(clippy::approx_constant)] // the drawn values, written out
const CUSPS_ONE_DERIVED_A: &[(f64, f64, f64)] = &[
    (0.0, 0.0, 0.0),
    (
        0.00999477138278826,
        1.0096598049946243e-5,
        0.002020375300004835,
    ),
    (
        0.019989501967769652,
        4.038635098633031e-5,
        0.00404075060000967,
    ),
    (
        0.029984150957303828,
        9.08691351689564e-5,
        0.006061125900014504,
    ),
    (
        0.03997867755408351,
        0.00016154474453139233,
        0.00808150120001934,
    ),
    (
        0.04997304096130105,
        0.0002524128905818107,
        0.010101876500024174,
    ),
    (
        0.059967200382814854,
        0.00036347320240416614,
        0.012122251800029007,
    ),
    (
        0.06996111502331605,
        0.0004947252266597102,
        0.014142627100033844,
    ),
    (
        0.0799547440884949,
        0.0006461684275888406,
        0.01616300240003868,
    ),
    (
        0.08994804678520742,
        0.0008178021870132896,
        0.018183377700043513,
    ),
    (
        0.09994098232164172,
        0.0010096258043386461,
        0.020203753000048348,
    ),
    (
        0.10993350990748474,
        0.0012216384965572156,
        0.022224128300053183,
    ),
    (
        0.11992558875408856,
        0.0014538393982512176,
        0.024244503600058014,
    ),
    (
        0.12991717807463704,
        0.0017062275615963166,
        0.02626487890006285,
    ),
    (
        0.13990823708431224,
        0.001978801956365492,
        0.028285254200067687,
    ),
    (
        0.1498987250004608,
        0.002271561469933242,
        0.03030562950007252,
    ),
    (
        0.1598886010427607,
        0.002584504907280129,
        0.03232600480007736,
    ),
    (
        0.16987782443338736,
        0.0029176309909976525,
        0.034346380100082195,
    ),
    (
        0.17986635439718032,
        0.003270938361293464,
        0.03636675540008703,
    ),
    (
        0.18985415016180973,
        0.0036444255759969253,
        0.038387130700091865,
    ),
    (
        0.1998411709579425,
        0.004038091110564982,
        0.040407506000096696,
    ),
    (0.20982737601940904, 0.0044519333580884, 0.04242788130010153),
    (
        0.21981272458336948,
        0.004885950629298317,
        0.044448256600106366,
    ),
    (
        0.22979717589048007,
        0.005340141152573135,
        0.0464686319001112,
    ),
    (
        0.23978068918505963,
        0.005814503073945765,
        0.04848900720011603,
    ),
    (
        0.24976322371525586,
        0.006309034457111181,
        0.050509382500120874,
    ),
    (0.2597447387332116, 0.006823733283434322, 0.0525297578001257),
    (
        0.26972519349523144,
        0.0073585974519583585,
        0.05455013310013053,
    ),
    (
        0.2797045472619477,
        0.007913624779413233,
        0.056570508400135375,
    ),
    (
        0.2896827592984869,
        0.008488813000224587,
        0.058590883700140206,
    ),
    (
        0.29965978887463596,
        0.009084159766523018,
        0.06061125900014504,
    ),
    (
        0.3096355952650086,
        0.009699662648153655,
        0.06263163430014988,
    ),
    (
        0.31961013774921143,
        0.01033531913268607,
        0.06465200960015471,
    ),
    (
        0.32958337561201023,
        0.01099112662542455,
        0.06667238490015955,
    ),
    (
        0.3395552681434962,
        0.011667082449418675,
        0.06869276020016439,
    ),
    (
        0.3495257746392518,
        0.012363183845474248,
        0.07071313550016922,
    ),
    (
        0.35949485440051737,
        0.013079427972164565,
        0.07273351080017405,
    ),
    (0.3694624667343573, 0.013815811905842017, 0.0747538861001789),
    (
        0.3794285709538255,
        0.014572332640649999,
        0.07677426140018373,
    ),
    (
        0.38939312637813195,
        0.015348987088535193,
        0.07879463670018856,
    ),
    (
        0.3993560923328089,
        0.016145772079260202,
        0.08081501200019339,
    ),
    (0.4093174281498763, 0.01696268436041644, 0.08283538730019822),
    (
        0.41927709316800865,
        0.017799720597437438,
        0.08485576260020306,
    ),
    (
        0.42923504673270013,
        0.018656877373612466,
        0.0868761379002079,
    ),
    (0.4391912481964312, 0.01953415119010045, 0.08889651320021273),
    (
        0.44914565691883396,
        0.02043153846594426,
        0.09091688850021756,
    ),
    (0.4590982322668587, 0.02134903553808536, 0.0929372638002224),
    (0.4690489336149388, 0.02228663866137871, 0.09495763910022723),
    (0.478997720345158, 0.023244344008608094, 0.09697801440023206),
    (
        0.4889445518474144,
        0.024222147670501723,
        0.09899838970023689,
    ),
    (
        0.4988893875195881,
        0.025220045655748216,
        0.10101876500024175,
    ),
    (
        0.5088321867677053,
        0.026238033891012823,
        0.10303914030024658,
    ),
    (0.5187729090061048, 0.027276108220954148, 0.1050595156002514),
    (0.528711513657604, 0.028334264408241053, 0.10707989090025624),
    (0.5386479601536637, 0.02941249813356995, 0.10910026620026106),
    (0.5485822079345545, 0.030510804995682476, 0.1111206415002659),
    (
        0.5585142164495215,
        0.031629180511383415,
        0.11314101680027075,
    ),
    (0.5684439451569505, 0.032767620115559004, 0.1151613921002756),
    (
        0.5783713535245334,
        0.033926119161195575,
        0.11718176740028041,
    ),
    (0.5882964010294334, 0.03510467291939856, 0.11920214270028526),
    (0.5982190471584504, 0.03630327657941172, 0.12122251800029007),
    (0.608139251408187, 0.03752192524863686, 0.12324289330029492),
    (0.6180569732852129, 0.03876061395265373, 0.12526326860029977),
    (0.6279721723062305, 0.04001933763524036, 0.1272836439003046),
    (0.637884807998241, 0.04129809115839374, 0.12930401920030943),
    (0.647794839898708, 0.04259686930235069, 0.13132439450031427),
    (0.6577022275557242, 0.0439156667656093, 0.1333447698003191),
    (0.667606930528176, 0.0452544781649505, 0.13536514510032396),
    (0.6775089083859073, 0.04661329803545991, 0.13738552040032878),
    (0.6874081207098871, 0.04799212083055045, 0.1394058957003336),
    (
        0.6973045270923722,
        0.049390940921984684,
        0.14142627100033844,
    ),
    (0.7071980871370738, 0.05080975259989796, 0.14344664630034326),
    (0.7170887604593204, 0.05224855007282165, 0.1454670216003481),
    (0.726976506686225, 0.05370732746770684, 0.14748739690035295),
    (0.7368612854568486, 0.05518607882994825, 0.1495077722003578),
    (0.7467430564223639, 0.05668479812340851, 0.15152814750036261),
    (
        0.7566217792462229,
        0.058203479230442966,
        0.15354852280036746,
    ),
    (0.7664974136043187, 0.05974211595192446, 0.15556889810037228),
    (0.776369919185152, 0.06130070200726876, 0.15758927340037712),
    (0.7862392556899941, 0.0628792310344601, 0.15960964870038197),
    (0.7961053828330529, 0.0644776965900772, 0.16163002400038678),
    (0.8059682603416363, 0.06609609214931964, 0.16365039930039163),
    (0.815827847956317, 0.06773441110603431, 0.16567077460039645),
    (0.8256841054310966, 0.06939264677274262, 0.1676911499004013),
    (0.8355369925335706, 0.0710707923806675, 0.1697115252004061),
    (0.8453864690450915, 0.07276884107976136, 0.17173190050041096),
    (0.8552324947609338, 0.07448678593873376, 0.1737522758004158),
    (0.8650750294904576, 0.07622461994507988, 0.17577265110042062),
    (0.8749140330572731, 0.07798233600510907, 0.17779302640042546),
    (0.8847494652994047, 0.07975992694397387, 0.17981340170043028),
    (0.8945812860694541, 0.0815573855056992, 0.18183377700043513),
    (0.9044094552347651, 0.08337470435321209, 0.18385415230043997),
    (0.9142339326775869, 0.08521187606837152, 0.1858745276004448),
    (0.924054678295238, 0.08706889315199877, 0.1878949029004496),
    (0.9338716520002696, 0.08894574802390802, 0.18991527820045445),
    (0.9436848137206306, 0.09084243302293735, 0.19193565350045932),
    (0.9534941233998284, 0.09275894040697974, 0.19395602880046411),
    (0.9632995409970957, 0.09469526235301513, 0.195976404100469),
    (0.9731010264875511, 0.09665139095714192, 0.19799677940047378),
    (0.9828985398623651, 0.09862731823460959, 0.20001715470047865),
    (0.9926920411289205, 0.10062303611985092, 0.2020375300004835),
    (1.0024814903109782, 0.10263853646651523, 0.2040579053004883),
    (1.0122668474488392, 0.10467381104750154, 0.20607828060049316),
    (1.0220480725995074, 0.10672885155499198, 0.20809865590049795),
    (1.0318251258368543, 0.10880364960048612, 0.2101190312005028),
    (1.0415979672517792, 0.11089819671483468, 0.2121394065005077),
    (1.0513665569523745, 0.11301248434827434, 0.21415978180051248),
    (1.0611308550640879, 0.11514650387046294, 0.21618015710051733),
    (1.0708908217298851, 0.11730024657051412, 0.21820053240052212),
    (1.080646417110412, 0.1194737036570335, 0.22022090770052702),
    (1.0903976013841572, 0.12166686625815386, 0.2222412830005318),
    (1.1001443347476167, 0.12387972542157213, 0.22426165830053665),
    (1.1098865774154532, 0.1261122721145853, 0.2262820336005415),
    (1.1196242896206603, 0.12836449722412763, 0.22830240890054634),
    (1.1293574316147252, 0.13063639155680773, 0.2303227842005512),
    (1.13908596366779, 0.13292794583894613, 0.23234315950055598),
    (1.148809846068814, 0.13523915071661313, 0.23436353480056082),
    (1.1585290391257363, 0.137569996755667, 0.23638391010056573),
    (1.1682435031656369, 0.13992047444179226, 0.23840428540057051),
    (1.1779531985348999, 0.142290574180539, 0.24042466070057536),
    (1.1876580855993744, 0.1446802862973616, 0.24244503600058015),
    (1.1973581247445366, 0.1470896010376584, 0.244465411300585),
    (1.2070532763756523, 0.14951850856681156, 0.24648578660058984),
    (1.216743500917936, 0.151966998970227, 0.24850616190059469),
    (1.2264287588167155, 0.15443506225337517, 0.25052653720059953),
    (1.2361090105375916, 0.15692268834183154, 0.25254691250060435),
    (1.2457842165666002, 0.15942986708131812, 0.2545672878006092),
    (1.2554543374103728, 0.16195658823774428, 0.256587663100614),
    (1.2651193335962982, 0.1645028414972493, 0.25860803840061886),
    (1.2747791656726843, 0.16706861646624377, 0.2606284137006237),
    (1.284433794208918, 0.16965390267145258, 0.26264878900062855),
    (1.294083179795626, 0.17225868955995716, 0.26466916430063336),
    (1.3037272830448372, 0.1748829664992389, 0.2666895396006382),
    (1.3133660645901424, 0.17752672277722262, 0.268709914900643),
    (1.322999485086855, 0.18018994760232002, 0.2707302902006479),
    (1.3326275052121714, 0.18287263010347368, 0.2727506655006527),
    (1.3422500856653325, 0.1855747593302019, 0.27477104080065756),
    (1.3518671871677828, 0.1882963242526428, 0.2767914161006623),
    (1.3614787704633322, 0.19103731376160002, 0.2788117914006672),
    (1.3710847963183146, 0.19379771666858722, 0.280832166700672),
    (1.3806852255217494, 0.1965775217058747, 0.2828525420006769),
    (1.3710825933893915, 0.1937865619909008, 0.2828525420006769),
    (1.3614799612570336, 0.19099560227592688, 0.2828525420006769),
    (1.3518773291246757, 0.18820464256095298, 0.2828525420006769),
    (1.3422746969923178, 0.1854136828459791, 0.2828525420006769),
    (1.33267206485996, 0.18262272313100517, 0.2828525420006769),
    (1.323069432727602, 0.17983176341603127, 0.2828525420006769),
    (1.313466800595244, 0.17704080370105735, 0.2828525420006769),
    (1.303864168462886, 0.17424984398608345, 0.2828525420006769),
    (1.294261536330528, 0.17145888427110956, 0.2828525420006769),
    (1.2846589041981702, 0.16866792455613563, 0.2828525420006769),
    (1.2750562720658123, 0.16587696484116174, 0.2828525420006769),
    (1.2654536399334544, 0.16308600512618782, 0.2828525420006769),
    (1.2558510078010965, 0.16029504541121392, 0.2828525420006769),
    (1.2462483756687386, 0.15750408569624003, 0.2828525420006769),
    (1.2366457435363807, 0.1547131259812661, 0.2828525420006769),
    (1.2270431114040228, 0.1519221662662922, 0.2828525420006769),
    (1.2174404792716649, 0.14913120655131828, 0.2828525420006769),
    (1.207837847139307, 0.1463402468363444, 0.2828525420006769),
    (1.198235215006949, 0.1435492871213705, 0.2828525420006769),
    (1.188632582874591, 0.14075832740639657, 0.2828525420006769),
    (1.1790299507422333, 0.13796736769142268, 0.2828525420006769),
    (1.1694273186098751, 0.13517640797644878, 0.2828525420006769),
    (1.1598246864775172, 0.13238544826147486, 0.2828525420006769),
    (1.1502220543451593, 0.12959448854650096, 0.2828525420006769),
    (1.1406194222128014, 0.12680352883152707, 0.2828525420006769),
    (1.1310167900804435, 0.12401256911655315, 0.2828525420006769),
    (1.1214141579480856, 0.12122160940157924, 0.2828525420006769),
    (1.1118115258157277, 0.11843064968660533, 0.2828525420006769),
    (1.1022088936833698, 0.11563968997163143, 0.2828525420006769),
    (1.092606261551012, 0.11284873025665752, 0.2828525420006769),
    (1.083003629418654, 0.11005777054168361, 0.2828525420006769),
    (1.0734009972862961, 0.10726681082670972, 0.2828525420006769),
    (1.063798365153938, 0.10447585111173581, 0.2828525420006769),
    (1.0541957330215803, 0.1016848913967619, 0.2828525420006769),
    (1.0445931008892224, 0.098893931681788, 0.2828525420006769),
    (1.0349904687568645, 0.0961029719668141, 0.2828525420006769),
    (1.0253878366245064, 0.09331201225184019, 0.2828525420006769),
    (1.0157852044921485, 0.09052105253686628, 0.2828525420006769),
    (1.0061825723597906, 0.08773009282189237, 0.2828525420006769),
    (0.9965799402274327, 0.08493913310691846, 0.2828525420006769),
    (0.9869773080950748, 0.08214817339194457, 0.2828525420006769),
    (0.9773746759627169, 0.07935721367697066, 0.2828525420006769),
    (0.967772043830359, 0.07656625396199675, 0.2828525420006769),
    (0.9581694116980011, 0.07377529424702285, 0.2828525420006769),
    (0.9485667795656432, 0.07098433453204894, 0.2828525420006769),
    (0.9389641474332853, 0.06819337481707502, 0.2828525420006769),
    (0.9293615153009274, 0.06540241510210112, 0.2828525420006769),
    (0.9197588831685695, 0.06261145538712723, 0.2828525420006769),
    (0.9101562510362114, 0.05982049567215331, 0.2828525420006769),
    (0.9005536189038535, 0.05702953595717941, 0.2828525420006769),
];

/// `CUSPS_ONE_DERIVED_A` as a case: tolerance 0.01 m, cusps [140].
fn cusps_one_derived_a_case() -> DenseCase {
    DenseCase {
        poses: CUSPS_ONE_DERIVED_A
            .iter()
            .map(|&(x, y, t)| DensePose::new(x, y).with_heading(t))
            .collect(),
        tolerance: 0.01,
        cusps: vec![140],
        steps: 0,
        kind: "cusps",
    }
}

/// A case a property of this file drew (proofs/fit.md §13): a path with cusps with one heading inconsistent near its cusp; (x, y, heading).
#[allow(clippy::approx_constant)] // the drawn values, written out
const CUSPS_ONE_DERIVED_B: &[(f64, f64, f64)] = &[
    (
        0.000220877515436239,
        -0.002203851506474599,
        1.1260666155585517,
    ),
    (
        0.005631453847659312,
        0.01609308526916856,
        1.1122209501308788,
    ),
    (
        0.017514136972401534,
        0.03356839990714775,
        1.0983752847032062,
    ),
    (
        0.025528357706488185,
        0.049335186045837594,
        1.0845296192755334,
    ),
    (0.031653834768877606, 0.0643175614506359, 1.0706839538478607),
    (0.042197580806770024, 0.08520987058038533, 1.056838288420188),
    (0.05168454345243902, 0.10202268591586205, 1.0429926229925153),
    (
        0.061519064881941365,
        0.11532551480933047,
        1.0291469575648424,
    ),
    (0.07084488452915694, 0.12890246574884026, 1.0153012921371698),
    (0.07995421407783497, 0.14731540464030238, 1.001455626709497),
    (0.0934242049693521, 0.16113711744466178, 0.9876099612818243),
    (0.10182766313132642, 0.18124193680198675, 0.9737642958541516),
    (0.11356935116492954, 0.1956320464720435, 0.9599186304264788),
    (0.12341528030456407, 0.21151927194212702, 0.946072964998806),
    (0.13697252324762976, 0.22311333032485284, 0.9322272995711334),
    (0.14788369212096866, 0.23880524047581758, 0.9183816341434605),
    (0.15906688197012558, 0.25316499502855, 0.9045359687157879),
    (0.17203462996129337, 0.2705952457542043, 0.890690303288115),
    (0.1808926618747989, 0.28265815376929576, 0.8768446378604423),
    (0.192988048214884, 0.299359519588877, 0.8629989724327696),
    (0.20533655574944817, 0.310652564245034, 0.8491533070050968),
    (0.2198383769049867, 0.3252291716053521, 0.8353076415774241),
    (0.23343061955830136, 0.3419041192818216, 0.8214619761497515),
    (0.2437995094391913, 0.3505606518971542, 0.8076163107220786),
    (0.2589108880586713, 0.36929429762237204, 0.7937706452944059),
    (0.2709354383188719, 0.379528119412292, 0.7799249798667331),
    (0.28510955101007557, 0.3910167421598645, 0.7660793144390604),
    (0.2988352162708347, 0.407134552021963, 0.7522336490113877),
    (0.31056774295998857, 0.4179570476363102, 0.7383879835837149),
    (0.3221963834720679, 0.4283171458272007, 0.7245423181560422),
    (0.3382830947636228, 0.4417308434511752, 0.7106966527283695),
    (0.3531196631210155, 0.4580788933522004, 0.6968509873006967),
    (0.3649151162983056, 0.46905391250734424, 0.683005321873024),
    (0.38356856048322124, 0.4815867980816489, 0.6691596564453512),
    (0.39505788422681376, 0.4914946483738044, 0.6553139910176784),
    (0.4103116000439884, 0.5017519818077057, 0.6414683255900058),
    (0.4271384485038517, 0.515487302247705, 0.6276226601623329),
    (0.44414562547202185, 0.5260306648906269, 0.6137769947346603),
    (0.4567392465204028, 0.537237186692653, 0.5999313293069876),
    (0.47187308492901076, 0.5448105630771307, 0.5860856638793148),
    (0.49139902262266394, 0.5539229578980944, 0.572239998451642),
    (0.5027022078590627, 0.5663659732005853, 0.5583943330239692),
    (0.52286576524363, 0.5728698210189385, 0.5445486675962965),
    (0.5353400186926679, 0.5851911783922663, 0.5307030021686238),
    (0.5524535684931594, 0.591527042270239, 0.5168573367409511),
    (0.5710459788593477, 0.6012097602104409, 0.5030116713132784),
    (0.5855844732345632, 0.6128074358144834, 0.48916600588560566),
    (0.6031716405877937, 0.6198153335906997, 0.4753203404579328),
    (0.6179812381861172, 0.6276040505084575, 0.4614746750302601),
    (0.6358238482444084, 0.636284259411359, 0.44762900960258734),
    (0.6544659651253905, 0.6438795243307115, 0.4337833441749146),
    (0.6682206991456389, 0.651842677007618, 0.41993767874724186),
    (0.6843669035963305, 0.6601465406185183, 0.4060920133195691),
    (0.7052695234287393, 0.6672765144329662, 0.3922463478918964),
    (0.7232834281359707, 0.6731216761876457, 0.37840068246422354),
    (0.7372721725361165, 0.6802201429821556, 0.3645550170365508),
    (0.7552761125561945, 0.6869661268016629, 0.3507093516088782),
    (0.7763806821058366, 0.6971228003327646, 0.33686368618120544),
    (0.7931904979775719, 0.7014724072285003, 0.3230180207535327),
    (0.8119426041273995, 0.7080435443077057, 0.30917235532585996),
    (0.8279485962066574, 0.712400001201173, 0.2953266898981872),
    (0.8429639209069937, 0.7198834552123287, 0.2814810244705144),
    (0.8633297720995504, 0.7226889896144275, 0.26763535904284175),
    (0.8822526526581894, 0.7269033205070872, 0.253789693615169),
    (0.8973219046170885, 0.7304660261080514, 0.23994402818749627),
    (0.9176969994821482, 0.7377539770562599, 0.22609836275982353),
    (0.9367051280592577, 0.7430586744645232, 0.2122526973321508),
    (0.9548189525329365, 0.7430781376569319, 0.19840703190447806),
    (0.9703439744568972, 0.7497575646971911, 0.1845613664768052),
    (0.9897142875517015, 0.7484897931627653, 0.17071570104913247),
    (1.0077634334859504, 0.7536083356953158, 0.15687003562145974),
    (1.0259902640950969, 0.7586581500128811, 0.143024370193787),
    (1.049207275126719, 0.7580550064814808, 0.12917870476611426),
    (1.0657614198455263, 0.7623804246349317, 0.11533303933844152),
    (1.0828685761175243, 0.7632221921938308, 0.1014873739107689),
    (1.101524992557258, 0.7664055671648777, 0.08764170848309605),
    (1.1230716737240891, 0.7671187255075976, 0.07379604305542342),
    (1.139821531049795, 0.7700843601133268, 0.059950377627750795),
    (1.1585658924391184, 0.7716742283772877, 0.046104712200077946),
    (1.179859596099503, 0.7718801612169672, 0.03225904677240532),
    (1.196401897422674, 0.7712627414344014, 0.01841338134473225),
    (1.2152331939591996, 0.769480760665506, 0.004567715917059623),
    (
        1.2322143401170602,
        0.7722235452906279,
        -0.009277949510613226,
    ),
    (
        1.2548269118953541,
        0.7683106324027121,
        -0.023123614938285852,
    ),
    (1.2697891051032724, 0.7684316179904872, -0.0369692803659587),
    (1.2886952843993535, 0.7683495539502816, -0.05081494579363133),
    (1.3065401098592435, 0.7684069415313431, -0.06466061122130418),
    (1.3265873751322035, 0.7673759418522863, -0.07850627664897702),
    (1.3468867627120233, 0.7654865881919973, -0.09235194207664943),
    (1.3631451357718405, 0.764717173623186, -0.10619760750432228),
    (1.3837457557976884, 0.763317817071089, -0.1200432729319949),
    (1.4009629786886464, 0.7605499147022149, -0.13388893835966775),
    (1.4222425379557495, 0.7564063451101399, -0.14773460378734038),
    (1.4404612059945423, 0.7520143369392285, -0.16158026921501323),
    (1.4567459263747027, 0.7488984051079046, -0.17542593464268608),
    (1.4769193813696895, 0.7453536571571838, -0.1892716000703587),
    (1.4945977378740445, 0.7420171143778581, -0.20311726549803155),
    (1.5122264648536072, 0.741428756371013, -0.2169629309257044),
    (1.5307759813106263, 0.7373494958478826, -0.23080859635337703),
    (1.551556419749561, 0.7319163842764487, -0.24465426178104965),
    (1.564692560484379, 0.7267656481483158, -0.2584999272087225),
    (1.5828310142593367, 0.7216324825110914, -0.27234559263639513),
    (1.6029797332766436, 0.7135760957337335, -0.286191258064068),
    (1.6217332381755791, 0.7087574534237379, -0.3000369234917406),
    (1.6370767348773916, 0.7053286934349916, -0.31388258891941345),
    (1.6592687819517002, 0.7008648723185137, -0.3277282543470861),
    (1.639672736284411, 0.7052975078908437, -0.3105703919536953),
    (1.6241559729938613, 0.7117798450414116, -0.2934125295603043),
    (1.6043898229886395, 0.7131425633040748, -0.2762546671669135),
    (1.5869071785454387, 0.7204940959348308, -0.2590968047735225),
    (1.56777782838284, 0.7242009916904867, -0.2419389423801317),
    (1.550402882191767, 0.7274800132131731, -0.2247810799867409),
    (1.5290850633569297, 0.735029770813754, -0.2076232175933499),
    (1.5153092520890357, 0.7369282913904962, -0.1904653551999591),
    (1.4974205288833884, 0.73916622253553, -0.1733074928065681),
    (1.4767163489815873, 0.7459118850373683, -0.1561496304131773),
    (1.4573126700774288, 0.7437278697352545, -0.13899176801978652),
    (1.4382320625712706, 0.7482805537756118, -0.12183390562639551),
    (1.4202968128585398, 0.7526527121592074, -0.10467604323300472),
    (1.4016500270467198, 0.7545337074170587, -0.08751818083961393),
    (1.3871970378071923, 0.7549201490987099, -0.07036031844622292),
    (1.3673487494124894, 0.7532188922983494, -0.05320245605283214),
    (
        1.3474574202851959,
        0.7574133613454043,
        -0.036044593659441126,
    ),
    (1.3278260675410758, 0.7539551306188629, -0.01888673126605034),
    (
        1.3101271866754025,
        0.7564211766613917,
        -0.0017288688726593282,
    ),
    (1.2908209079449102, 0.7587011302350657, 0.01542899352073146),
    (1.2744652915592163, 0.7579292936754584, 0.03258685591412225),
    (1.2567402265928451, 0.7552778844315028, 0.04974471830751326),
    (1.237858829716739, 0.7519562135795709, 0.06690258070090405),
    (1.2158839970714712, 0.752143976667403, 0.08406044309429483),
    (1.199224803141522, 0.7528036181851254, 0.10121830548768584),
    (1.1833542569915987, 0.7502714410083281, 0.11837616788107663),
    (1.1631758082181016, 0.748757360596314, 0.13553403027446753),
    (1.1430643767564146, 0.742719916097056, 0.15269189266785843),
    (1.1254756722361123, 0.7434537301068014, 0.16984975506124933),
    (1.1091230398309684, 0.7392880284491862, 0.18700761745464012),
    (1.0886635827556759, 0.7362540703140212, 0.20416547984803113),
    (1.0693814462396902, 0.7281728077052794, 0.22132334224142192),
    (1.0558468210710048, 0.7238136245729645, 0.2384812046348127),
    (1.0376743831292092, 0.7203711631805485, 0.2556390670282037),
    (1.0204068553379129, 0.7153892040267456, 0.2727969294215945),
    (1.0025593181426733, 0.7115957884893291, 0.2899547918149854),
    (0.9810670764470772, 0.7074764718373991, 0.3071126542083763),
    (0.9652195986410864, 0.7010879372987819, 0.3242705166017672),
    (0.9483563803080257, 0.6963755388763415, 0.341428378995158),
    (0.9307996650380848, 0.6862713614895641, 0.358586241388549),
    (0.9146656910731619, 0.6801462898784829, 0.3757441037819398),
    (0.8976259610618642, 0.671390052340169, 0.3929019661753306),
    (0.8774639185771189, 0.666696313536696, 0.4100598285687216),
    (0.858560563807138, 0.6588049805363418, 0.4272176909621124),
    (0.844807502638495, 0.6524427740418748, 0.44437555335550327),
    (0.8288564829670172, 0.6453406207741295, 0.46153341574889417),
    (0.8104557473380422, 0.6343112875941216, 0.47869127814228496),
    (0.7958779311756647, 0.6235453079836457, 0.49584914053567575),
    (0.7797458497416988, 0.6159311772477251, 0.5130070029290668),
    (0.7646860942695699, 0.6074920999072266, 0.5301648653224577),
    (0.7491224170596824, 0.5985184916019054, 0.5473227277158484),
    (0.7294541936902369, 0.5865849001077978, 0.5644805901092393),
    (0.7153447035935241, 0.5793250009391849, 0.5816384525026301),
    (0.6989090273501393, 0.567564046119261, 0.5987963148960211),
    (0.6867801569091995, 0.5573753874987517, 0.615954177289412),
    (0.6703024168812388, 0.5446008767297924, 0.6331120396828028),
    (0.6569733607303639, 0.5365259487322385, 0.6502699020761936),
    (0.6373967458870501, 0.5265174414392555, 0.6674277644695847),
    (0.6229630701662191, 0.5130040800855776, 0.6845856268629755),
    (0.6108809393862018, 0.5037278259398849, 0.7017434892563663),
    (0.5964133332363873, 0.4912581902075678, 0.7189013516497571),
    (0.5812797305049305, 0.47539506938417747, 0.7360592140431483),
    (0.5711315102463533, 0.4656026452569017, 0.7532170764365391),
    (0.5545630845271834, 0.4522804962558388, 0.7703749388299299),
    (0.5410613058257742, 0.4404507662006709, 0.7875328012233207),
    (0.5277369324345721, 0.423832021638209, 0.8046906636167115),
    (0.5173831341064051, 0.4094097177792799, 0.8218485260101025),
    (0.5032103323580598, 0.3971005623528529, 0.8390063884034935),
    (0.49317672235832527, 0.38516558766507963, 0.8561642507968843),
    (0.4794028968493181, 0.370492617226065, 0.8733221131902751),
    (0.46896917831809176, 0.35407848358156435, 0.8904799755836661),
    (0.45964417400451224, 0.34359637135563936, 0.9076378379770569),
    (0.4463528789592568, 0.3257005810858835, 0.9247957003704477),
    (0.43514325840370666, 0.31211727376712745, 0.9419535627638387),
    (0.4255941288881079, 0.2944407015003383, 0.9591114251572297),
    (0.41257017488155534, 0.2791266516791234, 0.9762692875506205),
    (0.4056477554386255, 0.26425506699814133, 0.9934271499440113),
    (0.3958677118899556, 0.24798603820828755, 1.010585012337402),
    (0.3848329313270426, 0.2346262094519772, 1.027742874730793),
    (0.37219854762614524, 0.21850375668206984, 1.044900737124184),
    (0.36615954779040055, 0.201439475416095, 1.0620585995175749),
    (0.35423918215700745, 0.18528813134648495, 1.0792164619109657),
    (0.3457906745720264, 0.17181057788586063, 1.0963743243043564),
];

/// `CUSPS_ONE_DERIVED_B` as a case: tolerance 0.01 m, cusps [105].
fn cusps_one_derived_b_case() -> DenseCase {
    DenseCase {
        poses: CUSPS_ONE_DERIVED_B
            .iter()
            .map(|&(x, y, t)| DensePose::new(x, y).with_heading(t))
            .collect(),
        tolerance: 0.01,
        cusps: vec![105],
        steps: 0,
        kind: "cusps",
    }
}

/// The checks of the properties on a kept case: accepted, §1–§4, §7, §13 (and §5 with cusps).
fn check_kept(case: &DenseCase) -> Fitted {
    let planner = planner();
    let fitted = fit(&planner, case).unwrap();
    check_fitted(&planner, case, &fitted).unwrap();
    check_held_headings(&planner, case, &fitted).unwrap();
    if !case.cusps.is_empty() {
        check_cusps(case, &fitted).unwrap();
    }
    fitted
}

/// Checks proofs/fit.md §13: two staircases whose step headings are consistent at some poses
/// (π/2 on a walk at π/2 + 0.12 rad), which the fit refused while it held every consistent
/// heading, are fitted within both tolerances, 3 and 27 headings derived.
#[test]
fn staircases_with_step_headings_are_fitted() {
    for (case, derived) in [(staircase_held_a_case(), 3), (staircase_held_b_case(), 27)] {
        assert_eq!(check_kept(&case).report.derived_headings, derived);
    }
}

/// Checks proofs/fit.md §13: two paths with cusps that a property drew (the second with one
/// heading inconsistent with its chord, so derived) hold every other heading within the heading
/// tolerance and end at the last input pose.
#[test]
fn cusp_paths_with_a_derived_heading_hold_the_others() {
    for (case, derived) in [
        (cusps_one_derived_a_case(), 0),
        (cusps_one_derived_b_case(), 1),
    ] {
        assert_eq!(check_kept(&case).report.derived_headings, derived);
    }
}
