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

/// The held headings of proofs/fit.md §13 on a smooth curve or a path with cusps whose headings
/// are given: every one is consistent (`derived_headings` is the count of the poses without),
/// so every one is held, and for each kept pose some point of the curve within the tolerance
/// (plus the sampling error σ/2) has a tangent within the heading tolerance of its heading,
/// forwards or backwards, plus σ/(2·r_min) (the heading turns at most 1/r_min per metre) and
/// `HEADING_ROUNDING`; and the goal is the last input pose exactly (§4).
fn check_held_headings(
    planner: &Planner,
    case: &DenseCase,
    fitted: &Fitted,
) -> Result<(), TestCaseError> {
    if case.kind == "staircase" || case.poses.iter().any(|p| p.theta.is_none()) {
        return Ok(());
    }
    let report = &fitted.report;
    prop_assert_eq!(report.derived_headings, 0, "{}", case.kind);
    let tol = case.tolerance;
    let step = SAMPLE_PER_TOLERANCE * tol;
    let samples = sample_curve_poses(fitted.route.segments(), step);
    let reach = tol + 0.5 * step;
    let allowed = DEFAULT_FIT_HEADING_TOLERANCE + 0.5 * step / planner.r_min() + HEADING_ROUNDING;
    for (i, p) in case.poses.iter().enumerate() {
        if report.duplicates.contains(&i) {
            continue;
        }
        let h = p.theta.expect("given");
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
    let last = case.poses[case.poses.len() - 1];
    let goal = fitted.route.goal();
    prop_assert_eq!(
        (goal.x, goal.y, goal.theta),
        (last.x, last.y, last.theta.unwrap())
    );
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
    let segs = fitted.route.segments();
    let end = segs[segs.len() - 1].end();
    assert!(sordalen::wrap_angle(end.theta - FRAC_PI_2).abs() <= GOAL_HEADING_ROUNDING);
    let bare = planner.fit(&path(false), &Fit::new()).unwrap();
    let segs = bare.route.segments();
    assert_eq!(bare.route.goal().theta, segs[segs.len() - 1].end().theta);
    assert!((bare.route.goal().theta - FRAC_PI_2).abs() > DEFAULT_FIT_HEADING_TOLERANCE);
}
