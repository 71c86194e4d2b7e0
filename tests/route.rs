//! Route planning (proofs/route.md): every planned route is a valid path with zero heading
//! mismatch up to round-off, lies on the planner's curve with the planner's length, keeps its end
//! points and route poses exactly, stops at every cusp, respects the speed limits and the terminal
//! condition, and is followed to arrival in closed loop. Reeds–Shepp words are checked against the
//! published `reeds_shepp` crate and by an independent integration.
//!
//! The pointwise properties run [`ROUTE_CASES`] cases (planning a route takes microseconds);
//! the closed-loop property [`SIM_CASES`] per planner. `PROPTEST_CASES` sets the pointwise count
//! (the deep run of proofs/route.md is `PROPTEST_CASES=10000`), `ROUTE_SIM_CASES` the closed-loop
//! count (deep: 200).
#![cfg(all(feature = "route", feature = "sim"))]

mod common;

use common::arc::distance_to_arc;
use common::route::*;
use core::cell::Cell;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::path::Profile;
use sordalen::route::{
    DEFAULT_EPS_PER_RADIUS, DEFAULT_MAX_ANGLE, DEFAULT_MIN_LEG_TIME, DEFAULT_RATE,
    MIN_SEGMENT_PER_RADIUS, Planner, Route, RouteError, RoutePose, SegmentKind,
    TERMINAL_SPEED_FRACTION, reeds_shepp,
};
use sordalen::sequencer::Config;
use sordalen::sim::{self, Mode, Settings};
use sordalen::{Gains, Path, Pose, Sequencer, circle, error_frame, wrap_angle};

const EPS: f64 = f64::EPSILON;

/// Pointwise cases per property (see the module docs).
const ROUTE_CASES: u32 = 2000;

/// Closed-loop runs per planner (see the module docs).
const SIM_CASES: u32 = 12;

/// |v| ≤ v_max up to this relative rounding: the speeds are v_cruise·min(…) ≤ v_max and the
/// cubic stays between its end speeds (sequencer.md §1), evaluated in a few flops: a few ε;
/// measured max |v|/v_max = 1 exactly over 414 runs.
const V_MAX_ROUNDING: f64 = 1e-12;

/// The sample period of the closed-loop runs [s]: 1 kHz.
const H: f64 = 1e-3;

/// Rounding of a position computed along the route, per unit of the coordinate scale C (the
/// largest coordinate magnitude, ≥ 1 m), per segment passed. Derived: one arc step
/// (`Pose::advance`, or the centre form of [`integrate`]) rounds a sine, a product and a sum of
/// magnitude ≤ C + 2r: a few ε·C; 64ε per segment leaves a factor 8 of room.
const ROUTE_ROUNDING: f64 = 64.0 * EPS;

/// Relative agreement of the route length with the `dubins_paths` length: the requirement.
const DUBINS_LENGTH_REL: f64 = 1e-9;

/// A reference-crate path counts as reaching the goal when its integrated end is within this
/// distance (in radii; and this angle) of it: the crate returns some words that do not reach the
/// goal (formulas used outside their domains), which are far off, not by round-off.
const REFERENCE_LANDING: f64 = 1e-6;

fn sim_cases() -> u32 {
    std::env::var("ROUTE_SIM_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(SIM_CASES)
}

fn runner(cases: u32) -> TestRunner {
    TestRunner::new(ProptestConfig {
        source_file: Some(file!()),
        ..ProptestConfig::with_cases(cases)
    })
}

/// Keeps the larger of the cell's value and `v`.
fn max_in(c: &Cell<f64>, v: f64) {
    c.set(c.get().max(v));
}

/// Dubins or Reeds–Shepp.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Dubins,
    ReedsShepp,
}

fn plan(kind: Kind, planner: &Planner, route: &[RoutePose]) -> Result<Route, RouteError> {
    match kind {
        Kind::Dubins => planner.dubins(route),
        Kind::ReedsShepp => planner.reeds_shepp(route),
    }
}

/// A Dubins route whose goal lies within [`LOOP_BACK`] of q_0 but not at it, so that the curve
/// loops round to it: there the planned curve ends only within its own computation of q_m, and
/// the round-off bounds of route.md §1 and §2 are not claimed (route.md N1).
fn dubins_loop_back(kind: Kind, route: &[RoutePose]) -> bool {
    let (q0, qm) = (route[0].pose, route[route.len() - 1].pose);
    let d = (qm.x - q0.x).hypot(qm.y - q0.y);
    kind == Kind::Dubins && d > 0.0 && d <= LOOP_BACK
}

/// See [`dubins_loop_back`] [m]: both drawn cases of route.md N1 end 1.0e-6 and 1.5e-6 m from q_0.
const LOOP_BACK: f64 = 1e-4;

/// The route poses q_{j+1} (j ≥ 0) of a Dubins route that lie within [`LOOP_BACK`] of their
/// predecessor q_j but not at the same point: the pair's curve loops round to a pose just off
/// q_j and ends only within its own computation of q_{j+1}, while the planner ends the pair at
/// q_{j+1} exactly and starts the next pair there. The round-off bounds of route.md §1 on the leg
/// into such a pose and of §2 at it are not claimed (route.md N1); the curve of §2, integrated
/// from q_0, restarts at it ([`curve_at_from`]).
fn loop_back_ends(kind: Kind, route: &[RoutePose]) -> Vec<Pose<f64>> {
    if kind != Kind::Dubins {
        return Vec::new();
    }
    route
        .windows(2)
        .filter(|w| {
            let (a, b) = (w[0].pose, w[1].pose);
            let d = (b.x - a.x).hypot(b.y - a.y);
            d > 0.0 && d <= LOOP_BACK
        })
        .map(|w| w[1].pose)
        .collect()
}

/// The coordinate scale C [m]: the largest coordinate magnitude of the route's curve, ≥ 1.
fn scale(route: &Route) -> f64 {
    let r = route.segments().first().map_or(0.0, |s| s.radius);
    route
        .segments()
        .iter()
        .flat_map(|s| [s.start, s.end()])
        .chain(route.waypoints().iter().map(|w| w.pose))
        .fold(1.0_f64, |c, p| c.max(p.x.abs()).max(p.y.abs()))
        + 2.0 * r
}

/// The pairs q_j → q_{j+1} the planner drives: all but those whose poses agree within the
/// documented threshold (MIN_SEGMENT_PER_RADIUS·r_min in position, MIN_SEGMENT_PER_RADIUS rad).
fn moving_pairs(route: &[RoutePose], r: f64) -> Vec<usize> {
    (0..route.len() - 1)
        .filter(|&j| {
            let (a, b) = (route[j].pose, route[j + 1].pose);
            (b.x - a.x).hypot(b.y - a.y) > MIN_SEGMENT_PER_RADIUS * r
                || wrap_angle(b.theta - a.theta).abs() > MIN_SEGMENT_PER_RADIUS
        })
        .collect()
}

/// Drives a line or an arc of signed curvature `kappa` for `s` ≥ 0 metres in direction `sigma`
/// from `q`, by the centre of the circle (an independent form of `Pose::advance`'s chord).
fn integrate(q: Pose<f64>, kappa: f64, sigma: f64, s: f64) -> Pose<f64> {
    if kappa == 0.0 {
        let (sn, cs) = q.theta.sin_cos();
        return Pose::new(q.x + sigma * s * cs, q.y + sigma * s * sn, q.theta);
    }
    let (sn, cs) = q.theta.sin_cos();
    let (cx, cy) = (q.x - sn / kappa, q.y + cs / kappa);
    let th = q.theta + sigma * kappa * s;
    let (sn1, cs1) = th.sin_cos();
    Pose::new(cx + sn1 / kappa, cy - cs1 / kappa, wrap_angle(th))
}

fn curvature(kind: SegmentKind, r: f64) -> f64 {
    match kind {
        SegmentKind::Left => 1.0 / r,
        SegmentKind::Straight => 0.0,
        SegmentKind::Right => -1.0 / r,
    }
}

/// The pose at arc length `s` along the route's segments, each integrated by [`integrate`] from
/// the end of the previous one (starting at q_0), not from the stored start poses.
fn curve_at(route: &Route, q0: Pose<f64>, s: f64) -> Pose<f64> {
    curve_at_from(route, q0, s, &[])
}

/// [`curve_at`], restarted at each of the route poses `restarts` where a segment starts at it
/// (bit for bit): the end of a Dubins loop back ([`loop_back_ends`]), where the planner starts
/// the next pair from the route pose itself.
fn curve_at_from(route: &Route, q0: Pose<f64>, s: f64, restarts: &[Pose<f64>]) -> Pose<f64> {
    let mut q = q0;
    let mut rest = s;
    for seg in route.segments() {
        if let Some(&p) = restarts.iter().find(|&&p| p == seg.start) {
            q = p;
        }
        let kappa = curvature(seg.kind, seg.radius);
        if rest <= seg.length {
            return integrate(q, kappa, seg.direction, rest);
        }
        q = integrate(q, kappa, seg.direction, seg.length);
        rest -= seg.length;
    }
    q
}

fn position_gap(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn heading_gap(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    wrap_angle(a.theta - b.theta).abs()
}

/// Either planner's setting draw: the defaults with random r_min, speeds, gains and ω_max, or
/// also a random maximum leg angle.
fn any_planner() -> impl Strategy<Value = Planner> {
    prop_oneof![3 => planner(), 1 => planner_any_angle()]
}

/// A merged leg's heading mismatch at its start is at most this many ℓ_res/r_min (◇ measured,
/// proofs/route.md §11: worst 1.93 over 2×4000 routes of [`route`] and [`near_route`] measured
/// here; a curvature jump of at most 2/r_min over the merged piece, shorter than ℓ_res, turns the
/// nominal circle by about its length times the jump).
const MERGED_MISMATCH: f64 = 4.0;

/// The bound on a merged leg's ||d| − ℓ| (|d| the nominal arc's length, ℓ its planned length)
/// that proofs/route.md withdrew (N3), in ℓ_res: measured within 0.79 over 2×4000 routes, it
/// fails on a fresh draw
/// ([`a_merged_leg_of_two_short_pieces_can_be_off_its_length_by_more_than_l_res`]).
const MERGED_LENGTH: f64 = 1.0;

/// A route pose merged into a waypoint is within this many ℓ_res of it, and within this many
/// ℓ_res/r_min in heading (proofs/route.md §11: < ℓ_res for a single merge, < 2ℓ_res for a pose
/// merged into one that was then merged into the goal).
const MERGE_TOLERANCE: f64 = 2.0;

/// The route with the poses the planned curve skips (`Merge::skipped`) left out: the poses it
/// drives to, in order.
fn driven(route: &[RoutePose], planned: &Route) -> Vec<RoutePose> {
    route
        .iter()
        .enumerate()
        .filter(|(j, _)| !planned.merges().iter().any(|g| g.index == *j && g.skipped))
        .map(|(_, r)| *r)
        .collect()
}

/// Σ|d_{i−1}| over the legs, a merged leg counted by its planned length (its stations' difference).
fn leg_sum(planned: &Route, path: &Path<'_, f64>) -> f64 {
    let st = planned.stations();
    (2..=path.len())
        .map(|i| {
            if planned.merged_legs().contains(&i) {
                st[i - 1] - st[i - 2]
            } else {
                path.leg(i).unwrap().d.abs()
            }
        })
        .sum()
}

/// Either route draw: [`route`] or one with near-identical poses and short steps.
fn any_route() -> impl Strategy<Value = Vec<RoutePose>> {
    prop_oneof![route(), near_route()]
}

/// Checks proofs/route.md §1: every planned route, Dubins and Reeds–Shepp, passes `Path::new`,
/// its arc legs turn by at most Δ_max (merged legs by at most (Δ_max + π)/2), the accuracies keep
/// the neighbourhoods at least half-way from the next y axis, and the heading mismatch is zero up
/// to the round-off of the frames, but at the start of a merged leg, where it is at most
/// [`MERGED_MISMATCH`]·ℓ_res/r_min more (◇ §11), except on a Dubins loop back (not claimed, N1).
#[test]
fn every_planned_route_passes_path_new() {
    let worst_mismatch = Cell::new(0.0_f64);
    let worst_merged = Cell::new(0.0_f64);
    let clamps = Cell::new(0usize);
    let legs = Cell::new(0usize);
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(&(any_planner(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route)
                    .map_err(|e| TestCaseError::fail(format!("{kind:?}: {e}")))?;
                let path = planned
                    .path()
                    .map_err(|e| TestCaseError::fail(format!("{kind:?}: {e}")))?;
                let loop_back = dubins_loop_back(kind, &route);
                let ends = loop_back_ends(kind, &route);
                let c = scale(&planned);
                let tiny = MIN_SEGMENT_PER_RADIUS * planner.r_min();
                let stations = planned.stations();
                for i in 1..path.len() {
                    let here = path.pose(i).unwrap();
                    let next = path.pose(i + 1).unwrap();
                    let q_e = error_frame(&here, &next);
                    let eps = path.eps(i).unwrap();
                    prop_assert!(
                        eps <= 0.5 * q_e.x_e.abs(),
                        "ε_{i} = {eps} against |x| = {}",
                        q_e.x_e.abs()
                    );
                    let length = stations[i] - stations[i - 1];
                    legs.set(legs.get() + 1);
                    // The guard |x|/2 is the minimum that the planner took (bit for bit).
                    if eps == 0.5 * q_e.x_e.abs() {
                        clamps.set(clamps.get() + 1);
                    }
                    let turn = heading_gap(&here, &next);
                    // A merged leg turns by at most (Δ_max + π)/2 (route.md §11).
                    let merged = planned.merged_legs().contains(&(i + 1));
                    let max_turn = if merged {
                        0.5 * (planner.max_angle() + PI)
                    } else {
                        planner.max_angle()
                    };
                    prop_assert!(
                        turn <= max_turn * (1.0 + 1e-12) + 1e-12,
                        "leg {} turns by {turn} > {max_turn} (merged: {merged})",
                        i + 1,
                    );
                    let mismatch = path.heading_mismatch(i).unwrap().abs();
                    let mut tol = (ROUTE_ROUNDING * c * 8.0 + 8.0 * tiny) / length + 16.0 * EPS;
                    if merged {
                        let unit = planner.resolution_length() / planner.r_min();
                        max_in(&worst_merged, mismatch / unit);
                        tol += MERGED_MISMATCH * unit;
                    }
                    if loop_back || ends.contains(&next) {
                        continue; // not claimed there (route.md N1)
                    }
                    max_in(&worst_mismatch, mismatch / tol);
                    prop_assert!(
                        mismatch <= tol,
                        "{kind:?}: heading mismatch {mismatch} at p_{i} (tolerance {tol})"
                    );
                }
                Ok(())
            })
            .unwrap();
    }
    println!(
        "worst heading mismatch / tolerance {:.3e}; on merged legs {:.3} ℓ_res/r_min; ε bound by |x|/2 on {} of {} legs",
        worst_mismatch.get(),
        worst_merged.get(),
        clamps.get(),
        legs.get()
    );
}

/// Checks proofs/route.md §2: a Dubins route lies on the `dubins_paths` curve through the route
/// poses it does not skip (every waypoint at its station), has that crate's length to 1e-9
/// relative, and its legs' arc lengths |d_{i−1}| add up to it (a merged leg by its planned length).
#[test]
fn dubins_waypoints_lie_on_the_planner_curve() {
    let worst_length = Cell::new(0.0_f64);
    let worst_gap = Cell::new(0.0_f64);
    runner(common::cases(ROUTE_CASES))
        .run(&(planner(), any_route()), |(planner, route)| {
            let planned = planner.dubins(&route).unwrap();
            if dubins_loop_back(Kind::Dubins, &route) {
                return Ok(()); // not claimed there (route.md N1)
            }
            let r = planner.r_min();
            let mut offsets = Vec::new();
            let mut total = 0.0;
            let route = driven(&route, &planned);
            for j in moving_pairs(&route, r) {
                let (a, b) = (route[j].pose, route[j + 1].pose);
                let d = dubins_paths::f64::DubinsPath::shortest_from(
                    [a.x, a.y, a.theta].into(),
                    [b.x, b.y, b.theta].into(),
                    r,
                )
                .unwrap();
                offsets.push((total, d));
                total += d.length();
            }
            let rel = (planned.length() - total).abs() / total;
            max_in(&worst_length, rel);
            prop_assert!(
                rel <= DUBINS_LENGTH_REL,
                "length {} against {total}",
                planned.length()
            );
            let c = scale(&planned);
            let path = planned.path().unwrap();
            for (i, &s) in planned.stations().iter().enumerate() {
                let q = path.pose(i + 1).unwrap();
                // The pair whose curve holds the station (the later one at a junction).
                let (off, d) = offsets
                    .iter()
                    .rev()
                    .find(|(off, _)| *off <= s)
                    .copied()
                    .unwrap();
                let p = d.sample((s - off).min(d.length()));
                let oracle = Pose::new(p.x(), p.y(), p.rot());
                let gap = position_gap(&q, &oracle);
                let tol = ROUTE_ROUNDING * c * 16.0 + 4.0 * MIN_SEGMENT_PER_RADIUS * r;
                max_in(&worst_gap, gap / tol);
                prop_assert!(gap <= tol, "p_{}: {gap} m from the Dubins curve", i + 1);
                prop_assert!(heading_gap(&q, &oracle) <= tol / r + 1e-12);
            }
            let legs = leg_sum(&planned, &path);
            let tol = 1e-12 * total + 16.0 * MIN_SEGMENT_PER_RADIUS * r;
            prop_assert!((legs - total).abs() <= tol, "Σ|d| = {legs} against {total}");
            Ok(())
        })
        .unwrap();
    println!(
        "worst relative length error {:.3e}; worst waypoint gap / tolerance {:.3e}",
        worst_length.get(),
        worst_gap.get()
    );
}

/// Checks proofs/route.md §2: every route's segments, integrated independently from q_0, pass
/// every waypoint at its station and end at q_m, and the legs' arc lengths |d_{i−1}| add up to the
/// route's length (a merged leg by its planned length; both planners). A merged leg's |d| against
/// its planned length is measured and printed, not asserted (route.md N3).
#[test]
fn waypoints_lie_on_the_integrated_curve() {
    let (worst_two, worst_merged) = (Cell::new(0.0_f64), Cell::new(0.0_f64));
    let (drawn, skipped) = (Cell::new(0usize), Cell::new(0usize));
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(&(planner(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route).unwrap();
                if dubins_loop_back(kind, &route) {
                    return Ok(()); // not claimed there (route.md N1)
                }
                let ends = loop_back_ends(kind, &route);
                let r = planner.r_min();
                let c = scale(&planned);
                let n_seg = planned.segments().len() as f64;
                let tol = ROUTE_ROUNDING * c * (n_seg + 4.0) + 4.0 * MIN_SEGMENT_PER_RADIUS * r;
                let path = planned.path().unwrap();
                for (i, &s) in planned.stations().iter().enumerate() {
                    let q = path.pose(i + 1).unwrap();
                    if ends.contains(&q) {
                        skipped.set(skipped.get() + 1);
                        continue; // the end of a loop back: not claimed (route.md N1)
                    }
                    drawn.set(drawn.get() + 1);
                    let oracle = curve_at_from(&planned, route[0].pose, s, &ends);
                    prop_assert!(
                        position_gap(&q, &oracle) <= tol,
                        "{kind:?} p_{}: {} m off the curve (tolerance {tol})",
                        i + 1,
                        position_gap(&q, &oracle)
                    );
                    prop_assert!(heading_gap(&q, &oracle) <= tol / r + 1e-12);
                }
                let end = curve_at_from(&planned, route[0].pose, planned.length(), &ends);
                let goal = route.last().unwrap().pose;
                if !ends.contains(&goal) {
                    prop_assert!(position_gap(&end, &goal) <= tol);
                }
                let total = planned.length();
                let legs = leg_sum(&planned, &path);
                let tol = 1e-12 * total + 16.0 * MIN_SEGMENT_PER_RADIUS * r;
                prop_assert!((legs - total).abs() <= tol, "Σ|d| = {legs} against {total}");
                // A merged leg's |d| against its planned length: measured only (route.md N3).
                let st = planned.stations();
                for &i in planned.merged_legs() {
                    let gap = (path.leg(i).unwrap().d.abs() - (st[i - 1] - st[i - 2])).abs();
                    let held = segments_held(&planned, st[i - 2], st[i - 1]).len();
                    let worst = if held <= 2 { &worst_two } else { &worst_merged };
                    max_in(worst, gap / planner.resolution_length());
                }
                Ok(())
            })
            .unwrap();
    }
    println!(
        "worst ||d| − ℓ| on merged legs (not claimed, route.md N3): {:.3} ℓ_res on legs of two \
         segments, {:.3} ℓ_res on legs of more",
        worst_two.get(),
        worst_merged.get()
    );
    println!(
        "{} of {} waypoints left out as the end of a Dubins loop back (route.md N1)",
        skipped.get(),
        skipped.get() + drawn.get()
    );
}

/// Checks proofs/route.md §3: a Reeds–Shepp route is never longer than the Dubins route through
/// the same poses.
#[test]
fn reeds_shepp_is_never_longer_than_dubins() {
    let shorter = Cell::new(0usize);
    let all = Cell::new(0usize);
    runner(common::cases(ROUTE_CASES))
        .run(&(planner(), route()), |(planner, route)| {
            let d = planner.dubins(&route).unwrap().length();
            let rs = planner.reeds_shepp(&route).unwrap().length();
            all.set(all.get() + 1);
            if rs < d * (1.0 - 1e-9) {
                shorter.set(shorter.get() + 1);
            }
            prop_assert!(
                rs <= d * (1.0 + 1e-12) + 1e-12,
                "Reeds–Shepp {rs} > Dubins {d}"
            );
            Ok(())
        })
        .unwrap();
    println!(
        "Reeds–Shepp strictly shorter on {} of {} routes",
        shorter.get(),
        all.get()
    );
}

/// Drives the reference crate's path from the origin at unit radius (by [`integrate`]).
fn reference_end(path: &[reeds_shepp_lib::PathElement]) -> (Pose<f64>, f64) {
    let mut q = Pose::new(0.0, 0.0, 0.0);
    let mut length = 0.0;
    for e in path {
        let kappa = match e.steering {
            reeds_shepp_lib::Steering::Left => 1.0,
            reeds_shepp_lib::Steering::Straight => 0.0,
            reeds_shepp_lib::Steering::Right => -1.0,
        };
        let sigma = match e.gear {
            reeds_shepp_lib::Gear::Forward => 1.0,
            reeds_shepp_lib::Gear::Backwards => -1.0,
        };
        q = integrate(q, kappa, sigma, e.param);
        length += e.param;
    }
    (q, length)
}

/// Checks proofs/route.md §4: the Reeds–Shepp word reaches the goal (integrated independently),
/// is at least max(ρ, |φ|) long, and is never longer than the shortest path of the published
/// `reeds_shepp` crate that reaches the goal.
#[test]
fn reeds_shepp_words_agree_with_the_reference_crate() {
    let [equal, shorter, none, all] = [(); 4].map(|()| Cell::new(0usize));
    let worst_excess = Cell::new(f64::NEG_INFINITY);
    let goal = prop_oneof![
        4 => (-8.0..=8.0, -8.0..=8.0, -PI..=PI),
        1 => (-8.0..=8.0, Just(0.0), prop_oneof![Just(0.0), Just(PI)]),
        1 => (Just(0.0), Just(0.0), -PI..=PI),
    ];
    runner(common::cases(ROUTE_CASES))
        .run(&goal, |(x, y, phi)| {
            let word = reeds_shepp::shortest(x, y, phi).unwrap();
            let mut q = Pose::new(0.0, 0.0, 0.0);
            for k in 0..word.len {
                let t = word.lengths[k];
                q = integrate(q, curvature(word.kinds[k], 1.0), t.signum(), t.abs());
            }
            let scale = 1.0 + x.abs() + y.abs();
            prop_assert!(position_gap(&q, &Pose::new(x, y, phi)) <= 1e-12 * scale);
            prop_assert!(wrap_angle(q.theta - phi).abs() <= 1e-12 * scale);
            let lower = x.hypot(y).max(wrap_angle(phi).abs());
            prop_assert!(word.length() >= lower * (1.0 - 1e-12));
            all.set(all.get() + 1);
            let start = reeds_shepp_lib::Pose {
                x: 0.0,
                y: 0.0,
                theta_degree: 0.0,
            };
            let end = reeds_shepp_lib::Pose {
                x,
                y,
                theta_degree: phi.to_degrees(),
            };
            let best = reeds_shepp_lib::get_all_paths(start, end)
                .iter()
                .map(|p| reference_end(p))
                .filter(|(e, _)| {
                    position_gap(e, &Pose::new(x, y, phi)) <= REFERENCE_LANDING * scale
                        && wrap_angle(e.theta - phi).abs() <= REFERENCE_LANDING * scale
                })
                .map(|(_, l)| l)
                .fold(f64::INFINITY, f64::min);
            if best.is_infinite() {
                none.set(none.get() + 1);
                return Ok(());
            }
            let excess = word.length() - best;
            max_in(&worst_excess, excess);
            prop_assert!(
                excess <= 1e-9 * (1.0 + best),
                "ours {} against the crate's {best}",
                word.length()
            );
            if excess.abs() <= 1e-9 * (1.0 + best) {
                equal.set(equal.get() + 1);
            } else {
                shorter.set(shorter.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    println!(
        "of {} goals: equal length {}, shorter than the crate {}, crate reaches none {}; worst excess {:.3e}",
        all.get(),
        equal.get(),
        shorter.get(),
        none.get(),
        worst_excess.get()
    );
}

/// Checks proofs/route.md §5: p_1 is q_0 and p_n is q_m bit for bit, v_1 = 0, and every route
/// pose the cart drives to is a waypoint with its exact pose, in order, but those that
/// `Route::merges` lists (§11).
#[test]
fn endpoints_are_exact_and_route_poses_are_waypoints() {
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(&(planner(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route).unwrap();
                let w = planned.waypoints();
                prop_assert_eq!(w[0].pose, route[0].pose);
                prop_assert_eq!(w[0].v, 0.0);
                prop_assert_eq!(planned.goal(), route.last().unwrap().pose);
                let poses: Vec<Pose<f64>> =
                    w.iter().map(|w| w.pose).chain([planned.goal()]).collect();
                let mut at = 0;
                // Every route pose is a waypoint with its exact pose, in order, but those the
                // planner merged, which `Route::merges` lists (route.md §11).
                let merged = |q: Pose<f64>| {
                    planned
                        .merges()
                        .iter()
                        .any(|g| route[g.index].pose == q && poses[g.waypoint - 1] != q)
                };
                let kept = driven(&route, &planned);
                for j in moving_pairs(&kept, planner.r_min()) {
                    let target = kept[j + 1].pose;
                    if merged(target) {
                        continue;
                    }
                    let found = poses[at..].iter().position(|p| *p == target);
                    prop_assert!(found.is_some(), "{kind:?}: q_{} is not a waypoint", j + 1);
                    at += found.unwrap();
                }
                Ok(())
            })
            .unwrap();
    }
}

/// Checks proofs/route.md §6: at every change of direction the speed is 0, the speeds of a leg
/// have its direction's sign or are 0, and a non-terminal leg never starts and ends at rest.
#[test]
fn cusps_are_stops_and_reversed_legs_reverse() {
    let cusps = Cell::new(0usize);
    runner(common::cases(ROUTE_CASES))
        .run(&(planner(), any_route()), |(planner, route)| {
            let planned = planner.reeds_shepp(&route).unwrap();
            let path = planned.path().unwrap();
            let n = path.len();
            let mut here = 0;
            for i in 2..=n {
                let leg = path.leg(i).unwrap();
                prop_assert!(
                    leg.v_prev * leg.direction >= 0.0 && leg.v_next * leg.direction >= 0.0
                );
                if i < n {
                    prop_assert!(leg.v_prev != 0.0 || leg.v_next != 0.0 || leg.dwell > 0.0);
                    let next = path.leg(i + 1).unwrap();
                    if next.direction != leg.direction {
                        here += 1;
                        cusps.set(cusps.get() + 1);
                        prop_assert_eq!(
                            leg.v_next,
                            0.0,
                            "cusp at p_{} with speed {}",
                            i,
                            leg.v_next
                        );
                    }
                }
            }
            prop_assert_eq!(here, planned.cusps());
            Ok(())
        })
        .unwrap();
    println!("{} cusps, all stops", cusps.get());
}

/// The kind of the segment that holds the middle of leg i (2 ≤ i ≤ n).
fn leg_kind(route: &Route, i: usize) -> SegmentKind {
    let s = route.stations();
    let mid = 0.5 * (s[i - 2] + s[i - 1]);
    let mut rest = mid;
    for seg in route.segments() {
        if rest <= seg.length {
            return seg.kind;
        }
        rest -= seg.length;
    }
    SegmentKind::Straight
}

/// Checks proofs/route.md §7: |v_i| ≤ min(v_cruise, ω_max·R of an adjacent arc leg, the route
/// pose's speed), ε_i ≤ ε, and the terminal leg has |v_{n−1}| ≤ γ|d_{n−1}|/2, so δ ≥ 1/2 and the
/// terminal condition γ > −v_{n−1}/d_{n−1} holds with a factor 2.
#[test]
fn speeds_respect_the_limits_and_the_terminal_condition() {
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(&(planner(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route).unwrap();
                let path = planned.path().unwrap();
                let n = path.len();
                let r = planner.r_min();
                let cap = |i: usize| match (leg_kind(&planned, i), planner.omega_max()) {
                    (SegmentKind::Straight, _) | (_, None) => f64::INFINITY,
                    (_, Some(w)) => w * r,
                };
                for (k, w) in planned.waypoints().iter().enumerate() {
                    let i = k + 1;
                    prop_assert!(w.v.abs() <= planner.v_cruise());
                    prop_assert!(w.eps <= planner.eps());
                    if i >= 2 {
                        prop_assert!(w.v.abs() <= cap(i), "v_{i} = {} above ω_max·R", w.v);
                    }
                    prop_assert!(w.v.abs() <= cap(i + 1), "v_{i} = {} above ω_max·R", w.v);
                    if let Some(rp) = route.iter().find(|rp| rp.pose == w.pose && k > 0)
                        && let Some(speed) = rp.speed
                    {
                        prop_assert!(w.v.abs() <= speed);
                    }
                }
                let leg = path.leg(n).unwrap();
                let gamma = planner.gains().gamma();
                prop_assert!(
                    leg.v_prev.abs()
                        <= TERMINAL_SPEED_FRACTION * gamma * leg.d.abs() * (1.0 + 4.0 * EPS)
                );
                if let Profile::Terminal { delta, .. } = leg.profile {
                    prop_assert!(delta >= 0.5 * (1.0 - 8.0 * EPS), "δ = {delta}");
                }
                Ok(())
            })
            .unwrap();
    }
}

/// Rounding of a leg length taken as a difference of stations, per metre of the route's length:
/// a station is a sum of segment lengths and piece ends along the route, each rounded once
/// (≤ ε per metre of the running sum); the difference of two adds one more; 8ε leaves room.
const STATION_ROUNDING: f64 = 8.0 * EPS;

/// τ_f ≤ this × |d|/own on every cubic leg but one (proofs/route.md §7): a leg not cut in two
/// has a speed cap ≥ own/2 at one of its ends.
const LEG_TIME_FACTOR: f64 = 4.0;

/// τ_f ≤ this × |d|/own on the leg into p_{n−2}, just before the last piece: cutting the terminal
/// leg from that piece can halve the cap ℓ/T_min at their common end (proofs/route.md §7).
const BEFORE_LAST_PIECE_FACTOR: f64 = 8.0;

/// B = √(1 + π²/4), the bound on |∇a| that the terminal speed is divided by (proofs/route.md §7,
/// proofs/circle-map.md §3), formed here independently of the library's constant.
fn terminal_b() -> f64 {
    (1.0 + PI * PI / 4.0).sqrt()
}

/// A planner of [`planner`] with the shortest leg time T_min left at its default, set to 0
/// (none), or drawn log-uniform in [1e-3, 1] s.
fn planner_with_leg_time() -> impl Strategy<Value = Planner> {
    (
        planner(),
        prop_oneof![2 => Just(None), 1 => Just(Some(0.0)), 2 => (-3.0..=0.0f64).prop_map(|u| Some(10f64.powf(u)))],
    )
        .prop_map(|(p, t)| match t {
            Some(t) => p.with_min_leg_time(t).expect("T_min ≥ 0 is valid"),
            None => p,
        })
}

/// Checks proofs/route.md §7: with T_min the planner's shortest leg time (the default
/// `DEFAULT_MIN_LEG_TIME`, none, or drawn) and T = max(T_min, (1 + μ)2h/c) the resolution's
/// (`Planner::leg_time`), every waypoint speed is at most ℓ/T for both adjacent legs of length ℓ
/// (to [`STATION_ROUNDING`]); (the cubic legs' τ_f is not bounded: N2;) the terminal speed
/// satisfies |v_{n−1}|(1 + B·ε_{n−1}/|d_{n−1}|) ≤ its cap, B = √(1 + π²/4); and
/// the terminal leg is the last min(ℓ/2, 2v_c/γ) of the last piece, ℓ the piece's length (a
/// braking leg cut from it included) and v_c its speed cap (the merged piece's where it was cut
/// from one).
#[test]
fn leg_times_and_the_terminal_leg_are_as_planned() {
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(
                &(planner_with_leg_time(), any_route()),
                |(planner, route)| {
                    let planned = plan(kind, &planner, &route).unwrap();
                    let path = planned.path().unwrap();
                    let n = path.len();
                    // T = max(T_min, 2h/c), the shortest leg time with the resolution (route.md §11).
                    let t_min = planner.leg_time();
                    prop_assert!(t_min >= planner.min_leg_time());
                    let stations = planned.stations();
                    let braked = |i: usize| planned.brakes().contains(&i);
                    let slack = STATION_ROUNDING * planned.length();
                    let tiny = MIN_SEGMENT_PER_RADIUS * planner.r_min();
                    // ℓ_i of leg i (from p_{i−1} to p_i), 2 ≤ i ≤ n.
                    let len = |i: usize| stations[i - 1] - stations[i - 2];
                    // ω_max·r_min where a stretch of the curve from station a to b holds an arc (more
                    // than the rounding of it): a leg that a piece was merged into (route.md §11) can
                    // hold an arc away from its middle.
                    let span_cap = |a: f64, b: f64| {
                        let mut at = 0.0;
                        let mut cap = f64::INFINITY;
                        for seg in planned.segments() {
                            let overlap = (at + seg.length).min(b) - at.max(a);
                            if seg.kind != SegmentKind::Straight
                                && overlap > slack + 4.0 * tiny
                                && let Some(w) = planner.omega_max()
                            {
                                cap = w * planner.r_min();
                            }
                            at += seg.length;
                        }
                        cap
                    };
                    let arc_cap = |i: usize| {
                        let mid = match (leg_kind(&planned, i), planner.omega_max()) {
                            (SegmentKind::Straight, _) | (_, None) => f64::INFINITY,
                            (_, Some(w)) => w * planner.r_min(),
                        };
                        mid.min(span_cap(stations[i - 2], stations[i - 1]))
                    };
                    let time_cap = |i: usize| (len(i) + slack) / t_min;
                    let speed = |i: usize| {
                        if i < n {
                            path.waypoints()[i - 1].v.abs()
                        } else {
                            0.0
                        }
                    };
                    for i in 2..n {
                        let v = speed(i);
                        prop_assert!(
                            v <= time_cap(i) && v <= time_cap(i + 1),
                            "v_{i} = {v} above ℓ/T_min: ℓ = {}, {}, T_min = {t_min}",
                            len(i),
                            len(i + 1)
                        );
                    }
                    // The cubic legs' τ_f is not bounded: route.md N2 (its counterexamples are named
                    // tests).
                    // The terminal leg: its entry speed with the factor, and where it starts.
                    let leg = path.leg(n).unwrap();
                    let (v, eps, d) = (leg.v_prev.abs(), path.eps(n - 1).unwrap(), leg.d.abs());
                    let mut cap = planner
                        .top_speed()
                        .min(arc_cap(n - 1))
                        .min(arc_cap(n))
                        .min(time_cap(n - 1))
                        .min(time_cap(n));
                    let here = path.pose(n - 1).unwrap();
                    if let Some(rp) = route.iter().skip(1).find(|rp| rp.pose == here)
                        && let Some(asked) = rp.speed
                    {
                        cap = cap.min(asked);
                    }
                    prop_assert!(
                        v * (1.0 + terminal_b() * eps / d) <= cap * (1.0 + 8.0 * EPS),
                        "v_(n−1) = {v}, ε = {eps}, |d| = {d}: {} above the cap {cap}",
                        v * (1.0 + terminal_b() * eps / d)
                    );
                    // The last piece: the terminal leg and the leg before it (and a braking leg
                    // cut from that one, route.md §11).
                    let last_piece =
                        len(n - 1) + len(n) + if braked(n - 2) { len(n - 2) } else { 0.0 };
                    let v_c = planner.top_speed().min(arc_cap(n));
                    let l_t = (0.5 * last_piece).min(2.0 * v_c / planner.gains().gamma());
                    // A piece cut from a merged one keeps the least cap of the merged piece (route.md
                    // §11), which its own curve need not show: ω_max·r_min or none.
                    let v_all = planner.top_speed().min(
                        planner
                            .omega_max()
                            .map_or(f64::INFINITY, |w| w * planner.r_min()),
                    );
                    let l_all = (0.5 * last_piece).min(2.0 * v_all / planner.gains().gamma());
                    let merged = planned.merged_legs().contains(&n)
                        || planned.merged_legs().contains(&(n - 1));
                    prop_assert!(
                        (len(n) - l_t).abs() <= 2.0 * slack + 4.0 * tiny
                            || merged && (len(n) - l_all).abs() <= 2.0 * slack + 4.0 * tiny,
                        "the terminal leg is {} m long, min(ℓ/2, 2v_c/γ) = {l_t} m",
                        len(n)
                    );
                    Ok(())
                },
            )
            .unwrap();
    }
}

/// Checks proofs/route.md §7 (Not claimed N2): the drawn case (kept in
/// tests/route.proptest-regressions) where the
/// leg before the last piece outlasts 4|d|/own: a Dubins route with T_min = 0.653 s whose 1.134 m
/// line (own = v_cruise = 0.935 m/s) starts at 0.0635 m/s after a 0.041 m arc, and ends at
/// 0.298 m/s = ℓ/T_min of the half of the last piece (0.389 m) that the terminal leg's cut leaves:
/// τ_f = 6.27 s against 4|d|/own = 4.86 s, within 8|d|/own = 9.71 s.
#[test]
fn the_leg_before_the_last_piece_can_take_up_to_8_l_over_own() {
    let planner = Planner::new(
        0.290_148_954_668_192_2,
        0.934_559_848_176_095,
        Gains::new(0.5, 0.5).unwrap(),
    )
    .unwrap()
    .with_min_leg_time(0.652_584_851_906_938_7)
    .unwrap();
    let route = [
        Pose::new(-4.276_070_990_614_21, 0.0, -2.787_067_302_361_14),
        Pose::new(-4.276_070_990_614_21, 0.0, -1.958_625_115_880_263_7),
        Pose::new(
            -4.415_029_940_006_018,
            -1.468_374_366_389_605_8,
            -0.473_793_323_395_764_6,
        ),
    ];
    let planned = planner.dubins(&route).unwrap();
    let path = planned.path().unwrap();
    let n = path.len();
    let leg = path.leg(n - 2).unwrap();
    let Profile::Cubic { tau_f } = leg.profile else {
        panic!("a cubic leg: {leg:?}")
    };
    let own = planner.v_cruise();
    assert_eq!(leg_kind(&planned, n - 2), SegmentKind::Straight);
    assert!(
        leg.d.abs() / planner.min_leg_time() > own,
        "v_cruise binds: {leg:?}"
    );
    assert!(
        tau_f > LEG_TIME_FACTOR * leg.d.abs() / own,
        "{tau_f}: {leg:?}"
    );
    assert!(
        tau_f <= BEFORE_LAST_PIECE_FACTOR * leg.d.abs() / own,
        "{tau_f}: {leg:?}"
    );
}

/// A time by which the run must have arrived [s]: twice the profile times τ_f of the legs, the
/// overrun ℑ = 1 s per leg, and 60/γ + 60 s for the terminal law from |d_{n−1}| ≤ 40 m to the
/// arrival distance 1.5e-8 m (it converges at a rate ≥ γ/2 once δe^{−λt} ≤ 1/2).
fn run_time(path: &Path<'_, f64>, gamma: f64) -> f64 {
    let legs: f64 = (2..path.len())
        .map(|i| match path.leg(i).unwrap().profile {
            Profile::Cubic { tau_f } => 2.0 * tau_f + 1.0,
            _ => 60.0,
        })
        .sum();
    legs + 60.0 / gamma + 60.0
}

/// Checks proofs/route.md §8: from q_0, the closed loop (sampled at 1 kHz, `sim::run_path`)
/// arrives at q_m and commands |v| ≤ v_cruise under the printed and the default rules, and under
/// the printed rules stays within the corrected eq. (27) bound V|α(0)|/k + ε_{i−1} of every leg's
/// nominal arc.
#[test]
fn planned_routes_arrive_in_closed_loop() {
    let worst_ratio = Cell::new(0.0_f64);
    let worst_omega = Cell::new(0.0_f64);
    let arrived = [Cell::new(0usize), Cell::new(0usize)];
    for (which, kind) in [Kind::Dubins, Kind::ReedsShepp].into_iter().enumerate() {
        runner(sim_cases())
            .run(&(planner(), route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route).unwrap();
                let path = planned.path().unwrap();
                let gains = planned.gains();
                for config in [Config::paper(), Config::default()] {
                    let printed = config == Config::paper();
                    let seq = Sequencer::new(path, config).unwrap();
                    let settings =
                        Settings::sampled(H).for_duration(run_time(&path, gains.gamma()));
                    let out = sim::run_path(seq, route[0].pose, &settings).unwrap();
                    prop_assert!(
                        out.arrival_time.is_some(),
                        "{kind:?}: no arrival in {} s",
                        settings.duration
                    );
                    arrived[which].set(arrived[which].get() + 1);
                    let goal = planned.goal();
                    let end = out.final_pose();
                    prop_assert!(
                        position_gap(&end, &goal) < 1e-6 && heading_gap(&end, &goal) < 1e-6
                    );
                    let fastest = out
                        .samples
                        .iter()
                        .max_by(|a, b| a.command.v.abs().total_cmp(&b.command.v.abs()))
                        .unwrap();
                    prop_assert!(
                        fastest.command.v.abs() <= planner.v_cruise() * (1.0 + 1e-9),
                        "|v| = {} at t = {} on leg {} in {:?} (v_cruise {}); legs {:?}",
                        fastest.command.v,
                        fastest.t,
                        fastest.index,
                        fastest.phase,
                        planner.v_cruise(),
                        (2..=path.len())
                            .map(|i| path.leg(i).unwrap())
                            .collect::<Vec<_>>()
                    );
                    if let Some(w) = planner.omega_max() {
                        max_in(&worst_omega, out.max_abs_omega() / w);
                    }
                    // Per leg: α(0) at the switch onto it, sup |v|, and the largest distance.
                    let n = path.len();
                    let k = gains.k();
                    let mut alpha0 = vec![0.0; n + 1];
                    for s in &out.switches {
                        let target = path.pose(s.to_index).unwrap();
                        alpha0[s.to_index] = circle::eval(&error_frame(&s.pose, &target)).alpha;
                    }
                    let mut v_sup = vec![0.0_f64; n + 1];
                    let mut dev = vec![0.0_f64; n + 1];
                    for smp in &out.samples {
                        let i = smp.index;
                        if i < 2 {
                            continue;
                        }
                        let leg = path.leg(i).unwrap();
                        let prev = path.pose(i - 1).unwrap();
                        v_sup[i] = v_sup[i].max(smp.command.v.abs());
                        dev[i] = dev[i].max(distance_to_arc(&smp.pose, &prev, &leg.target, leg.d));
                    }
                    let c = scale(&planned);
                    for i in 2..=n {
                        let bound = v_sup[i] * alpha0[i].abs() / k * (k * H).exp()
                            + path.eps(i - 1).unwrap()
                            + 16.0 * EPS * c
                            + v_sup[i] * H;
                        if printed {
                            max_in(&worst_ratio, dev[i] / bound);
                        }
                        prop_assert!(
                            !printed || dev[i] <= bound,
                            "{kind:?} leg {i}: {} m from the nominal arc, bound {bound}",
                            dev[i]
                        );
                    }
                }
                Ok(())
            })
            .unwrap();
    }
    println!(
        "arrived: Dubins {}, Reeds–Shepp {}; worst deviation / bound {:.3}; worst max|ω|/ω_max {:.3}",
        arrived[0].get(),
        arrived[1].get(),
        worst_ratio.get(),
        worst_omega.get()
    );
}

fn gains() -> Gains<f64> {
    Gains::new(2.0, 2.0).unwrap()
}

/// Checks proofs/route.md §7: the documented defaults: Δ_max = π/2, ε = r_min/100, c = 1/(4π), no
/// angular-rate limit, no stand-still, T_min = `DEFAULT_MIN_LEG_TIME` = 0.1 s, the rate
/// `DEFAULT_RATE` = 1 kHz.
#[test]
fn defaults_are_the_documented_values() {
    let p = Planner::new(0.5, 0.3, gains()).unwrap();
    assert_eq!(p.max_angle(), DEFAULT_MAX_ANGLE);
    assert_eq!(DEFAULT_MAX_ANGLE, FRAC_PI_2);
    assert_eq!(p.eps(), DEFAULT_EPS_PER_RADIUS * 0.5);
    assert!((p.leg_fraction() - 0.25 / PI).abs() < 1e-15);
    assert_eq!(p.omega_max(), None);
    assert_eq!(p.stop_dwell(), 0.0);
    assert_eq!(TERMINAL_SPEED_FRACTION, 0.5);
    assert_eq!(p.min_leg_time(), DEFAULT_MIN_LEG_TIME);
    assert_eq!(DEFAULT_MIN_LEG_TIME, 0.1);
    assert_eq!(p.rate(), DEFAULT_RATE);
    assert_eq!(DEFAULT_RATE, 1000.0);
    assert_eq!(p.period(), 1e-3);
}

/// Checks proofs/route.md §9: every route and setting error is reported, naming the route pose.
#[test]
fn route_errors_name_the_route_pose() {
    let p = Planner::new(1.0, 0.5, gains()).unwrap();
    let q = |x: f64| Pose::new(x, 0.0, 0.0);
    assert_eq!(
        p.dubins(&[q(0.0)]).unwrap_err(),
        RouteError::TooFewPoses { count: 1 }
    );
    let e = p
        .dubins(&[q(0.0), Pose::new(1.0, f64::NAN, 0.0)])
        .unwrap_err();
    assert!(
        matches!(
            e,
            RouteError::NonFinite {
                index: 1,
                field: "y",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("route pose 1"));
    let e = p
        .reeds_shepp(&[
            q(0.0).into(),
            RoutePose::new(q(1.0)).with_speed(-0.1),
            q(2.0).into(),
        ])
        .unwrap_err();
    assert_eq!(
        e,
        RouteError::Speed {
            index: 1,
            speed: -0.1
        }
    );
    let e = p
        .dubins(&[
            RoutePose::new(q(0.0)),
            RoutePose::new(q(2.0)).with_speed(0.2),
        ])
        .unwrap_err();
    assert_eq!(
        e,
        RouteError::EndpointSpeed {
            index: 1,
            speed: 0.2
        }
    );
    assert_eq!(
        p.dubins(&[q(1.0), q(1.0), q(1.0)]).unwrap_err(),
        RouteError::NoMotion
    );
    for (field, e) in [
        ("r_min", Planner::new(0.0, 0.5, gains()).unwrap_err()),
        (
            "v_cruise",
            Planner::new(1.0, f64::INFINITY, gains()).unwrap_err(),
        ),
        ("omega_max", p.with_omega_max(-1.0).unwrap_err()),
        ("max_angle", p.with_max_angle(PI).unwrap_err()),
        ("eps", p.with_eps(0.0).unwrap_err()),
        ("dwell", p.with_stop_dwell(-1.0).unwrap_err()),
        ("rate", p.with_rate(0.0).unwrap_err()),
        ("rate", p.with_rate(f64::NAN).unwrap_err()),
    ] {
        assert!(
            matches!(e, RouteError::Setting { field: f, .. } if f == field),
            "{e}"
        );
    }
    // A max_angle far below the turns of the route would cut it into ~10³⁰⁰ legs: refused,
    // naming the pair and the setting, before any piece is formed.
    let tiny = p.with_max_angle(1e-300).expect("in range");
    let turn = [q(0.0), Pose::new(1.0, 1.0, FRAC_PI_2)];
    let e = tiny.dubins(&turn).unwrap_err();
    assert!(
        matches!(
            e,
            RouteError::TooManyLegs {
                index: 0,
                limit: sordalen::route::MAX_LEGS,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("max_angle"), "{e}");
    assert!(matches!(
        tiny.reeds_shepp(&turn),
        Err(RouteError::TooManyLegs { .. })
    ));
}

/// Checks proofs/route.md §5: the same pose twice adds nothing; on one line a route is a single
/// line leg each way (Reeds–Shepp reverses behind, at a negative speed); a pure turn in place is
/// planned with r_min > 0 and arrives.
#[test]
fn degenerate_routes_plan_as_documented() {
    let p = Planner::new(1.0, 0.5, gains()).unwrap();
    let a = Pose::new(1.0, 2.0, 0.3);
    let b = Pose::new(1.0 + 3.0 * 0.3f64.cos(), 2.0 + 3.0 * 0.3f64.sin(), 0.3);
    let twice = p.dubins(&[a, a, b, b]).unwrap();
    assert_eq!(twice, p.dubins(&[a, b]).unwrap());
    // One line, cut in two so that the terminal leg is entered moving.
    let ahead = p.dubins(&[a, b]).unwrap();
    let long = |r: &Route| r.segments().iter().filter(|s| s.length > 1e-9).count();
    assert_eq!(long(&ahead), 1);
    assert!(ahead.waypoints().len() >= 2);
    assert!((ahead.length() - 3.0).abs() < 1e-12);
    assert!(ahead.waypoints()[1..].iter().all(|w| w.v > 0.0));
    let behind = p.reeds_shepp(&[b, a]).unwrap();
    assert_eq!(long(&behind), 1);
    assert!((behind.length() - 3.0).abs() < 1e-12);
    assert!(behind.segments().iter().all(|s| s.direction == -1.0));
    assert!(behind.waypoints()[1..].iter().all(|w| w.v < 0.0));
    assert_eq!(behind.path().unwrap().leg(3).unwrap().direction, -1.0);
    let turn = Pose::new(a.x, a.y, a.theta + 2.0);
    for planned in [
        p.dubins(&[a, turn]).unwrap(),
        p.reeds_shepp(&[a, turn]).unwrap(),
    ] {
        assert!(planned.length() > 0.0);
        let path = planned.path().unwrap();
        let seq = Sequencer::new(path, Config::default()).unwrap();
        let settings = Settings::sampled(H).for_duration(run_time(&path, 2.0));
        let out = sim::run_path(seq, a, &settings).unwrap();
        assert!(out.arrival_time.is_some());
    }
    let rs = p.reeds_shepp(&[a, turn]).unwrap();
    assert!(rs.cusps() >= 1, "a turn in place by Reeds–Shepp reverses");
}

/// Checks proofs/route.md §3: the shrunk case of `reeds_shepp_is_never_longer_than_dubins` that
/// found the line missing from the Reeds–Shepp words: q_1 ahead of q_0 by 2.8e-6 m on its line up
/// to the round-off of the coordinates (Reeds–Shepp 6.7e-6 m against Dubins 2.8e-6 m before the
/// line was added as a candidate).
#[test]
fn reeds_shepp_takes_the_line_to_a_pose_just_ahead() {
    let p = Planner::new(0.672_612_097_892_798_6, 0.2, Gains::new(0.5, 0.5).unwrap()).unwrap();
    let route = [
        Pose::new(0.0, 4.265_659_796_588_543, -2.651_067_252_728_646),
        Pose::new(
            -2.434_916_883_041_291_7e-6,
            4.265_658_496_189_005,
            -2.651_067_252_728_646,
        ),
    ];
    let d = p.dubins(&route).unwrap().length();
    let rs = p.reeds_shepp(&route).unwrap().length();
    // Equal up to the round-off of the coordinates (5.6e-17 m here): the slack of the property.
    assert!(
        rs <= d * (1.0 + 1e-12) + 1e-12,
        "Reeds–Shepp {rs} > Dubins {d}"
    );
    assert!((rs - d).abs() <= 16.0 * EPS * 4.3);
}

/// Checks proofs/route.md §8: the shrunk case of the deep run of
/// `planned_routes_arrive_in_closed_loop` that did not arrive in 181 s: a 7.4e-6 m line before
/// the last one held the terminal law's entry speed at 7.4e-5 m/s (the shortest leg time), where
/// λ ≈ 4e-8 s⁻¹ lets it creep; the terminal leg is now cut from the end of the last piece.
#[test]
fn a_terminal_leg_after_a_tiny_leg_arrives() {
    let p = Planner::new(1.0, 0.2, Gains::new(0.5, 0.5).unwrap()).unwrap();
    let route = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(7.437_086_073_719_557e-6, 0.0, 0.0),
        Pose::new(0.273_460_283_696_540_74, 0.0, 0.0),
    ];
    let planned = p.dubins(&route).unwrap();
    let path = planned.path().unwrap();
    let leg = path.leg(path.len()).unwrap();
    assert!(leg.v_prev.abs() >= 0.4 * 0.5 * leg.d.abs(), "{leg:?}");
    let seq = Sequencer::new(path, Config::default()).unwrap();
    let settings = Settings::sampled(H).for_duration(run_time(&path, 0.5));
    let out = sim::run_path(seq, route[0], &settings).unwrap();
    assert!(out.arrival_time.is_some());
}

/// Checks proofs/route.md §10: a route planned for velocity limits (`Planner::with_limits`) and
/// run nominally (sampled at 1 kHz, from q_0) arrives without limits and with
/// `Sequencer::with_limits` given the same limits, and without limits commands |v| ≤ v_max at
/// every sample, so the v_max limit never binds. The ω_max limit is measured only (printed):
/// route.md §10 says why it binds near stops and on tiny legs.
#[test]
fn a_nominal_run_of_a_limited_plan_never_needs_v_max() {
    let worst_scale = Cell::new(1.0_f64);
    let worst_v = Cell::new(0.0_f64);
    let worst_omega = Cell::new(0.0_f64);
    let limited_runs = Cell::new(0usize);
    let runs = Cell::new(0usize);
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(sim_cases())
            .run(
                &(limited_planner(), route()),
                |((planner, limits), route)| {
                    let planned = plan(kind, &planner, &route).unwrap();
                    let path = planned.path().unwrap();
                    let gains = planned.gains();
                    let (omega_max, v_max) = (limits.omega_max().unwrap(), limits.v_max());
                    let settings =
                        Settings::sampled(H).for_duration(run_time(&path, gains.gamma()));
                    let free = Sequencer::new(path, Config::default()).unwrap();
                    let out = sim::run_path(free, route[0].pose, &settings).unwrap();
                    prop_assert!(out.arrival_time.is_some(), "{kind:?}: no arrival");
                    if let Some(v_max) = v_max {
                        max_in(&worst_v, out.max_abs_v() / v_max);
                        prop_assert!(
                            out.max_abs_v() <= v_max * (1.0 + V_MAX_ROUNDING),
                            "{kind:?}: |v| = {} above v_max = {v_max}",
                            out.max_abs_v()
                        );
                    }
                    max_in(&worst_omega, out.max_abs_omega() / omega_max);
                    let seq = free.with_limits(limits);
                    let out = sim::run_path(seq, route[0].pose, &settings).unwrap();
                    prop_assert!(
                        out.arrival_time.is_some(),
                        "{kind:?}: no arrival with limits"
                    );
                    runs.set(runs.get() + 1);
                    let s_min = out.samples.iter().map(|s| s.scale).fold(1.0, f64::min);
                    if s_min < 1.0 {
                        limited_runs.set(limited_runs.get() + 1);
                    }
                    worst_scale.set(worst_scale.get().min(s_min));
                    Ok(())
                },
            )
            .unwrap();
    }
    eprintln!(
        "a_nominal_run_of_a_limited_plan_never_needs_v_max: {} runs, {} slowed by a limit, \
         smallest scale {}, max |v|/v_max {}, max |omega|/omega_max {} (unlimited)",
        runs.get(),
        limited_runs.get(),
        worst_scale.get(),
        worst_v.get(),
        worst_omega.get()
    );
}

/// Rates [Hz] the resolution property draws, log-uniform, besides the default 1 kHz.
const RATE: core::ops::RangeInclusive<f64> = 100.0..=1e4;

/// A planner of [`any_planner`] resolving for the default rate (half of the time) or a rate
/// drawn log-uniform in [`RATE`].
fn planner_with_rate() -> impl Strategy<Value = Planner> {
    (
        any_planner(),
        prop_oneof![
            Just(None),
            common::strategies::log_uniform(RATE).prop_map(Some)
        ],
    )
        .prop_map(|(p, rate)| match rate {
            Some(f) => p.with_rate(f).expect("RATE is a valid rate"),
            None => p,
        })
}

/// The checks of proofs/route.md §11 on one planned route, for the property and the named cases:
/// every waypoint p_i after p_1 has h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2 at h = 1/rate, and
/// `sim::check_step` accepts the continuous step h; every merge lists a route pose q_j
/// (0 < j < m) at the distance and heading it states from its waypoint, within
/// [`MERGE_TOLERANCE`]·ℓ_res and [`MERGE_TOLERANCE`]·ℓ_res/r_min (ℓ_res and ℓ_res/r_min where
/// the curve passes through q_j; headings to 1e-9 relative), its waypoint's speed is at most the
/// speed asked at q_j (0 at an asked stop), and every other route pose that moves is a waypoint
/// with its exact pose.
fn check_resolution(
    planner: &Planner,
    route: &[RoutePose],
    planned: &Route,
) -> Result<(), TestCaseError> {
    let path = planned
        .path()
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let h = planner.period();
    for i in 2..path.len() {
        let leg = path.leg(i).unwrap();
        let eps = path.eps(i).unwrap();
        let v = leg.v_prev.abs().max(leg.v_next.abs());
        prop_assert!(
            h * v <= 0.5 * eps,
            "p_{i}: h·|v| = {} above ε/2 = {}",
            h * v,
            0.5 * eps
        );
    }
    let settings = Settings::continuous(h).for_duration(1.0);
    prop_assert!(
        sim::check_step(&path, &settings).is_ok(),
        "refused at step {h}"
    );
    let m = route.len() - 1;
    let (l_res, r) = (planner.resolution_length(), planner.r_min());
    let w = planned.waypoints();
    prop_assert_eq!(w[0].pose, route[0].pose);
    prop_assert_eq!(planned.goal(), route[m].pose);
    for g in planned.merges() {
        prop_assert!(0 < g.index && g.index < m, "{g:?}");
        let at = path.pose(g.waypoint).unwrap();
        let q = route[g.index].pose;
        prop_assert_eq!(g.distance, position_gap(&q, &at));
        prop_assert_eq!(g.heading, heading_gap(&q, &at));
        let (dist, head) = if g.skipped {
            (MERGE_TOLERANCE * l_res, MERGE_TOLERANCE * l_res / r)
        } else {
            (l_res, l_res / r)
        };
        prop_assert!(
            g.distance <= dist && g.heading <= head * (1.0 + 1e-9),
            "{g:?}: beyond {dist} m, {head} rad"
        );
        // Its asked speed goes with it: a stop stays a stop.
        if let (Some(asked), Some(wp)) = (route[g.index].speed, w.get(g.waypoint - 1)) {
            prop_assert!(
                wp.v.abs() <= asked,
                "{g:?}: v = {} above the asked {asked}",
                wp.v
            );
        }
    }
    let poses: Vec<Pose<f64>> = w.iter().map(|w| w.pose).chain([planned.goal()]).collect();
    for j in moving_pairs(route, r).into_iter().map(|j| j + 1) {
        let listed = planned.merges().iter().any(|g| g.index == j);
        prop_assert!(
            listed || poses.contains(&route[j].pose),
            "q_{j} is neither a waypoint nor listed as merged"
        );
    }
    Ok(())
}

/// Checks proofs/route.md §11: over routes with near-identical poses (1e-6 to 1e-3 m apart) and
/// short collinear steps, and the routes of the other properties, both planners, at the default
/// rate or one drawn in [`RATE`]: every waypoint after p_1 is resolved, h·max(|v_{i−1}|, |v_i|) ≤
/// ε_i/2, so `sim::check_step` accepts the continuous step h = 1/rate; merged route poses are
/// listed within [`MERGE_TOLERANCE`]·ℓ_res (ℓ_res where the curve passes through them), and
/// the others are waypoints with their exact pose.
#[test]
fn planned_routes_are_resolved_at_the_planner_rate() {
    let merged = Cell::new(0usize);
    let slowed = Cell::new(0usize);
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(common::cases(ROUTE_CASES))
            .run(&(planner_with_rate(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route)
                    .map_err(|e| TestCaseError::fail(format!("{kind:?}: {e}")))?;
                if !planned.merges().is_empty() || !planned.merged_legs().is_empty() {
                    merged.set(merged.get() + 1);
                }
                if !planned.slowed().is_empty() {
                    slowed.set(slowed.get() + 1);
                }
                check_resolution(&planner, &route, &planned)
            })
            .unwrap();
    }
    println!(
        "routes with merges: {}; with a speed lowered by the resolution cap: {}",
        merged.get(),
        slowed.get()
    );
}

/// A scenario file for `route` planned by `planner` (`kind`), simulated in `mode` at 1 kHz for
/// `duration` seconds.
fn route_scenario(
    kind: Kind,
    planner: &Planner,
    route: &[RoutePose],
    continuous: bool,
    duration: f64,
) -> String {
    use core::fmt::Write;
    let g = planner.gains();
    let mut t = format!(
        "[gains]\ngamma = {:?}\nk = {:?}\n\n[planner]\nkind = \"{}\"\nradius = {:?}\ncruise = {:?}\n\
         max_angle = {:?}\naccuracy = {:?}\nmin_leg_time = {:?}\nrate = {:?}\n",
        g.gamma(),
        g.k(),
        if kind == Kind::Dubins {
            "dubins"
        } else {
            "reeds_shepp"
        },
        planner.r_min(),
        planner.v_cruise(),
        planner.max_angle(),
        planner.eps(),
        planner.min_leg_time(),
        planner.rate(),
    );
    if let Some(w) = planner.omega_max() {
        let _ = writeln!(t, "omega_max = {w:?}");
    }
    for q in route {
        let p = q.pose;
        let _ = write!(
            t,
            "\n[[route]]\npose = [{:?}, {:?}, {:?}]\n",
            p.x, p.y, p.theta
        );
        if let Some(v) = q.speed {
            let _ = writeln!(t, "velocity = {v:?}");
        }
    }
    let mode = if continuous { "continuous" } else { "sampled" };
    let _ = write!(
        t,
        "\n[simulation]\nduration = {duration:?}\nmode = \"{mode}\"\nstep = 0.001\n"
    );
    t
}

/// Checks proofs/route.md §11: ◇ routes with near-identical poses and short collinear steps
/// (and the routes of the other properties), both planners at the default rate: the scenario file
/// of each passes `Scenario::validate` (at load) with the continuous step 1 ms and with the
/// sampled period 1 ms, plans the same route, and arrives in both modes.
#[test]
fn planned_routes_validate_and_arrive_in_both_modes_at_1_khz() {
    use sordalen::scenario::Scenario;
    let arrived = Cell::new(0usize);
    let outside = Cell::new(0usize);
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        runner(sim_cases())
            .run(&(planner(), any_route()), |(planner, route)| {
                let planned = plan(kind, &planner, &route).unwrap();
                let path = planned.path().unwrap();
                let duration = run_time(&path, planner.gains().gamma());
                for continuous in [true, false] {
                    let text = route_scenario(kind, &planner, &route, continuous, duration);
                    let scenario = Scenario::from_toml(&text)
                        .map_err(|e| TestCaseError::fail(format!("{kind:?}: {e}\n{text}")))?;
                    prop_assert_eq!(scenario.route(), Some(&planned));
                    let out = scenario
                        .run()
                        .map_err(|e| TestCaseError::fail(format!("{kind:?}: {e}\n{text}")))?;
                    prop_assert!(
                        out.arrival_time.is_some(),
                        "{kind:?} ({}): no arrival in {duration} s",
                        if continuous { "continuous" } else { "sampled" }
                    );
                    arrived.set(arrived.get() + 1);
                    if scenario.within_bounds(&out).is_err() {
                        outside.set(outside.get() + 1);
                    }
                }
                Ok(())
            })
            .unwrap();
    }
    println!(
        "arrived: {} runs; outside the simulator's bounds of the proofs (measured, not asserted): {}",
        arrived.get(),
        outside.get()
    );
}

/// Checks proofs/route.md §11: a drawn route that the planner, before it resolved its legs for
/// a rate, planned with a 1.6e-4 m leg after a 1.15 m one (q_3 is 1.6e-4 m behind q_2, and the
/// Dubins loop to it holds that piece), which `sim::check_step` refused at 1 ms (it needed a step
/// of 1.04e-5 s at p_14). Resolved for 10 MHz (ℓ_res of 1.6e-6 m, no route pose merged) the route
/// is planned as before and refused the same way; at the default 1 kHz the short piece is merged
/// into a neighbour, every route pose stays exact, and the route runs in both modes; a scenario
/// file of the route without `rate` and with the continuous step 2 ms plans it for 500 Hz and
/// loads (`Scenario::validate` accepts the step).
#[test]
fn a_route_with_near_identical_poses_runs_at_1_khz() {
    let planner = Planner::new(1.098_297_851_813_386_8, 0.626_532_654_110_288_5, gains()).unwrap();
    let route: Vec<RoutePose> = [
        (
            -4.284_268_388_797_77,
            -4.469_826_357_613_93,
            -0.015_383_549_640_259_108,
            None,
        ),
        (
            -4.284_268_388_797_77,
            -4.469_826_357_613_93,
            2.831_539_649_142_330_4,
            Some(0.470_566_766_219_649_3),
        ),
        (
            -0.104_448_271_032_177_81,
            1.362_122_143_589_145_3,
            -0.293_638_398_747_485,
            None,
        ),
        (
            -0.104_605_207_989_639_97,
            1.362_169_598_109_408,
            -0.293_638_398_747_485,
            Some(0.0),
        ),
        (
            4.099_152_442_802_141,
            1.961_854_957_044_947_7,
            -2.861_041_817_089_353_7,
            None,
        ),
        (
            4.099_152_442_802_141,
            1.961_854_957_044_947_7,
            -2.861_041_817_089_353_7,
            None,
        ),
    ]
    .into_iter()
    .map(|(x, y, th, v)| {
        let q = RoutePose::new(Pose::new(x, y, th));
        match v {
            Some(v) => q.with_speed(v),
            None => q,
        }
    })
    .collect();
    let step = Settings::continuous(1e-3).for_duration(1.0);
    let fine = planner.with_rate(1e7).unwrap().dubins(&route).unwrap();
    assert!(fine.merges().is_empty());
    let refused = sim::check_step(&fine.path().unwrap(), &step);
    assert!(
        matches!(refused, Err(sim::SimError::StepTooCoarse { index: 14, limit, .. }) if limit < 1.1e-5),
        "{refused:?}"
    );
    let planned = planner.dubins(&route).unwrap();
    check_resolution(&planner, &route, &planned).unwrap();
    // q_3 is behind q_2: the Dubins loop to it held the 1.6e-4 m piece, now merged into a
    // neighbour; every route pose keeps its exact pose.
    assert!(planned.merges().is_empty(), "{:?}", planned.merges());
    assert!(!planned.merged_legs().is_empty());
    // In a scenario file without `rate` the planner resolves for the file's step: 2 ms here.
    let text = route_scenario(Kind::Dubins, &planner, &route, true, 60.0)
        .replace("rate = 1000.0\n", "")
        .replace("step = 0.001", "step = 0.002");
    let at_2_ms = sordalen::scenario::Scenario::from_toml(&text).unwrap();
    assert_eq!(at_2_ms.route().unwrap().rate(), 500.0);
    let path = planned.path().unwrap();
    for mode in [Mode::Continuous { step: H }, Mode::Sampled { period: H }] {
        let seq = Sequencer::new(path, Config::default()).unwrap();
        let settings = Settings {
            duration: run_time(&path, 2.0),
            mode,
            noise: None,
        };
        let out = sim::run_path(seq, route[0].pose, &settings).unwrap();
        assert!(out.arrival_time.is_some(), "{mode:?}");
    }
}

/// Checks proofs/route.md §11: a route that stays within the resolution length of its start is
/// refused as one that does not move (`RouteError::NoMotion`), by both planners. The case, a
/// fresh draw of the near-identical routes ([`near_route`]) in CI before [`leaves_its_start`] kept
/// such routes out of the generators: q_1 a stop 2.2e-6 m behind q_0 on its line, q_2 back at q_0 to
/// 1e-10 m, r_min = 0.322 m and v_cruise = 0.554 m/s, so that ℓ_res ≈ 2.5e-2 m: q_1 merges into
/// the goal, whose curve from q_0 is shorter than MIN_SEGMENT·r_min.
#[test]
fn a_route_within_the_resolution_of_its_start_does_not_move() {
    let gains = Gains::new(1.3012482153395701, 1.8634004566945181).unwrap();
    let planner = Planner::new(0.32224850208129, 0.5543185239156637, gains).unwrap();
    let theta = -1.2429099491919509;
    let route = [
        RoutePose {
            pose: Pose::new(-4.122960104069992, -3.1571172311925615, theta),
            speed: None,
        },
        RoutePose {
            pose: Pose::new(-4.122960796991768, -3.15711519417573, theta),
            speed: Some(0.0),
        },
        RoutePose {
            pose: Pose::new(-4.122960103967906, -3.1571172314926685, theta),
            speed: None,
        },
    ];
    let far = route
        .iter()
        .map(|r| (r.pose.x - route[0].pose.x).hypot(r.pose.y - route[0].pose.y))
        .fold(0.0, f64::max);
    assert!(far < 1e-3 * planner.resolution_length(), "{far}");
    assert_eq!(planner.dubins(&route).unwrap_err(), RouteError::NoMotion);
    assert_eq!(
        planner.reeds_shepp(&route).unwrap_err(),
        RouteError::NoMotion
    );
}

/// Checks proofs/route.md §1 (Not claimed N1): the measured round-off bound of the heading mismatch
/// fails on the leg into the goal of a Dubins loop back. A fresh draw: the Dubins route from q_0 = (0, 0, 2.0896518257910905)
/// to q_1 1.5e-6 m away, turned by 1.5e-6 rad, loops round; p_n is q_1 exactly while the planned
/// curve ends about 1.5e-8 m from it, so at p_6, whose outgoing 0.78 m leg ends at p_n, the
/// mismatch is 1.94e-8 rad against the bound's 1.02e-8 rad (every other waypoint: at most 1.2e-15).
#[test]
fn the_leg_into_the_goal_can_exceed_the_mismatch_round_off_bound() {
    let gains = Gains::new(0.5, 0.5).unwrap();
    let planner = Planner::new(1.0, 0.2, gains).unwrap();
    let route = [
        Pose::new(0.0, 0.0, 2.0896518257910905),
        Pose::new(
            7.555910955802798e-7,
            -1.306986422871095e-6,
            2.0896503161118485,
        ),
    ];
    let planned = planner.dubins(&route).unwrap();
    let path = planned.path().unwrap();
    let stations = planned.stations();
    let n = path.len();
    let length = stations[n - 1] - stations[n - 2];
    let tiny = MIN_SEGMENT_PER_RADIUS * planner.r_min();
    let tol = (ROUTE_ROUNDING * scale(&planned) * 8.0 + 8.0 * tiny) / length + 16.0 * EPS;
    let mismatch = path.heading_mismatch(n - 1).unwrap().abs();
    assert!(mismatch > tol, "{mismatch} within {tol}");
}

/// Checks proofs/route.md §7 (Not claimed N2): a fresh draw where a cubic leg outlasts 4|d|/own
/// away from the last piece: a Reeds–Shepp route of two poses whose leg 4 of 8 leaves a cusp at
/// rest and ends at 0.317 m/s, below own/2 = 0.386 m/s, so that τ_f = 4.42 s against
/// 4|d|/own = 3.63 s (the proof's premise, that after the cuts every piece has a cap of at least
/// own/2 at one end, fails here).
#[test]
fn a_leg_from_a_cusp_can_outlast_4_l_over_own() {
    let gains = Gains::new(0.5, 0.5).unwrap();
    let planner = Planner::new(0.4462500681815691, 0.7726532840947404, gains).unwrap();
    let route = [
        Pose::new(1.2377149464188721, -3.2154098444488133, 1.2289632316336756),
        Pose::new(0.6273946044512795, -3.1044932597510684, -0.7286095410568667),
    ];
    let planned = planner.reeds_shepp(&route).unwrap();
    let path = planned.path().unwrap();
    assert_eq!(path.len(), 8);
    let leg = path.leg(4).unwrap();
    let Profile::Cubic { tau_f } = leg.profile else {
        panic!("a cubic leg: {leg:?}")
    };
    assert_eq!(path.waypoints()[2].v, 0.0, "leg 4 leaves a cusp at rest");
    let own = planner.top_speed();
    assert!(
        tau_f > LEG_TIME_FACTOR * leg.d.abs() / own,
        "{tau_f} within {}: {leg:?}",
        LEG_TIME_FACTOR * leg.d.abs() / own
    );
}

/// Checks proofs/route.md §2 (Not claimed N1): on a Dubins loop back to a pose 1.05e-6 m from
/// q_0 (a fresh draw), the route's segments integrated from q_0 end 7.8e-9 m from q_m = p_n,
/// beyond the round-off tolerance of §2 (4.0e-9 m).
#[test]
fn a_dubins_loop_back_ends_beyond_the_round_off_of_its_goal() {
    let gains = Gains::new(0.5, 0.5).unwrap();
    let planner = Planner::new(1.0, 0.2, gains).unwrap();
    let route = [
        RoutePose {
            pose: Pose::new(0.0, 0.0, -2.0308189018266645),
            speed: None,
        },
        RoutePose {
            pose: Pose::new(
                4.754656233984108e-7,
                9.419945440942166e-7,
                -2.030817846638871,
            ),
            speed: None,
        },
    ];
    assert!(dubins_loop_back(Kind::Dubins, &route));
    let planned = planner.dubins(&route).unwrap();
    let c = scale(&planned);
    let n_seg = planned.segments().len() as f64;
    let tol = ROUTE_ROUNDING * c * (n_seg + 4.0) + 4.0 * MIN_SEGMENT_PER_RADIUS * planner.r_min();
    let end = curve_at(&planned, route[0].pose, planned.length());
    let gap = position_gap(&end, &route[1].pose);
    assert!(gap > tol, "{gap} within {tol}");
}

/// Checks proofs/route.md §11 (Not claimed N3): a fresh draw where a merged leg's |d| differs
/// from its planned length by more than [`MERGED_LENGTH`]·ℓ_res. On the Reeds–Shepp route, leg 7
/// (p_6 to p_7 = q_2, reversing) is a quarter circle of 0.460 m with two pieces shorter than
/// ℓ_res = 2.14e-2 m merged into it, a 2.06e-2 m line and a 2.09e-2 m arc of the other sense that
/// ends at q_2: |d| = 0.4779 m against 0.5016 m planned, off by 2.37e-2 m = 1.107 ℓ_res, and the
/// planned curve lies up to 2.48e-2 m from the leg's nominal arc. The leg's start mismatch,
/// 0.201 rad, is within the bound that stays claimed ([`MERGED_MISMATCH`]·ℓ_res/r_min = 0.292).
/// The planner before the module's split into files plans this route bit for bit the same.
#[test]
fn a_merged_leg_of_two_short_pieces_can_be_off_its_length_by_more_than_l_res() {
    let gains = Gains::new(0.5, 0.5).unwrap();
    let planner = Planner::new(0.2928873686972046, 0.8520716207881409, gains).unwrap();
    let route = [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(
            -2.4134572249582353,
            1.3376459803927754,
            -0.06425296924708328,
        ),
        Pose::new(-1.9884092037507364, 1.5770358387769146, -2.632807885527728),
        Pose::new(1.764552657855923, 4.7486347354707785, 3.1144138291893),
    ];
    let planned = planner.reeds_shepp(&route).unwrap();
    let path = planned.path().unwrap();
    let l_res = planner.resolution_length();
    assert_eq!(planned.merged_legs(), &[7]);
    assert!(
        planned.merges().is_empty(),
        "every route pose is a waypoint"
    );
    assert_eq!(path.pose(7).unwrap(), route[2]);
    let st = planned.stations();
    let (s0, s1) = (st[5], st[6]);
    // The leg's segments: one at least ℓ_res long and two shorter ones merged into it.
    let held = segments_held(&planned, s0, s1);
    assert_eq!(held.len(), 3, "{held:?}");
    assert!(
        held[0] >= l_res && held[1] < l_res && held[2] < l_res,
        "{held:?}"
    );
    let gap = (path.leg(7).unwrap().d.abs() - (s1 - s0)).abs();
    assert!(
        gap > MERGED_LENGTH * l_res,
        "{gap} within {}",
        MERGED_LENGTH * l_res
    );
    let mismatch = path.heading_mismatch(6).unwrap().abs();
    assert!(mismatch <= MERGED_MISMATCH * l_res / planner.r_min());
}

/// The lengths of the route's segments that the stretch of curve from station `s0` to `s1`
/// holds (each clipped to the stretch, and counted if longer than the stations' rounding
/// [`STATION_ROUNDING`]·L), in order.
fn segments_held(route: &Route, s0: f64, s1: f64) -> Vec<f64> {
    let tiny = STATION_ROUNDING * route.length();
    let mut at = 0.0;
    let mut held = Vec::new();
    for seg in route.segments() {
        let (a, b) = (at, at + seg.length);
        let clipped = b.min(s1) - a.max(s0);
        if clipped > tiny {
            held.push(clipped);
        }
        at = b;
    }
    held
}

/// Checks proofs/route.md §2 (Not claimed N1): a loop back at a route pose other than the goal. On
/// a Dubins route whose q_1 lies 1.41e-6 m behind q_0 (a fresh draw), the pair's loop integrated
/// from q_0 ends 6.75e-9 m from q_1 = p_6, beyond §2's round-off tolerance (3.98e-9 m), and so
/// does the curve integrated from q_0 at every later waypoint; restarted at q_1, where the
/// planner starts the next pair, it passes them within the tolerance and ends at q_2.
#[test]
fn a_dubins_loop_back_to_an_inner_route_pose_ends_beyond_its_round_off() {
    let gains = Gains::new(0.5, 0.5).unwrap();
    let planner = Planner::new(0.9952982385872138, 0.2, gains).unwrap();
    let route = [
        RoutePose::new(Pose::new(0.0, 0.0, 0.9481363037992958)),
        RoutePose::new(Pose::new(
            -8.226199780631804e-7,
            -1.1435506923839147e-6,
            0.9481348951077702,
        )),
        RoutePose::new(Pose::new(
            -3.643177050684382,
            -2.0280449291435954,
            -0.5666650816364674,
        )),
    ];
    assert!(!dubins_loop_back(Kind::Dubins, &route));
    let ends = loop_back_ends(Kind::Dubins, &route);
    assert_eq!(ends, [route[1].pose]);
    let planned = planner.dubins(&route).unwrap();
    let path = planned.path().unwrap();
    let c = scale(&planned);
    let n_seg = planned.segments().len() as f64;
    let tol = ROUTE_ROUNDING * c * (n_seg + 4.0) + 4.0 * MIN_SEGMENT_PER_RADIUS * planner.r_min();
    let st = planned.stations();
    assert_eq!(path.pose(6).unwrap(), route[1].pose);
    let gap = position_gap(
        &path.pose(6).unwrap(),
        &curve_at(&planned, route[0].pose, st[5]),
    );
    assert!(gap > tol, "{gap} within {tol}");
    for (i, &s) in st.iter().enumerate().skip(6) {
        let q = path.pose(i + 1).unwrap();
        assert!(position_gap(&q, &curve_at(&planned, route[0].pose, s)) > tol);
        let restarted = curve_at_from(&planned, route[0].pose, s, &ends);
        assert!(position_gap(&q, &restarted) <= tol, "p_{}", i + 1);
    }
    let end = curve_at_from(&planned, route[0].pose, planned.length(), &ends);
    assert!(position_gap(&end, &route[2].pose) <= tol);
}

/// A setting drawn over `lo..=hi` with its extremes: `lo` or `hi` exactly (1/4 each), else
/// log-uniform between them.
fn extreme(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    let (a, b) = (lo.ln(), hi.ln());
    prop_oneof![
        1 => Just(lo),
        1 => Just(hi),
        2 => (a..=b).prop_map(move |l| l.exp().clamp(lo, hi)),
    ]
}

/// A positive setting anywhere: one of the accepted extremes of `lo..=f64::MAX` (15/16, see
/// [`extreme`]) or a value the planner refuses, below `lo` down to the subnormals (1/16).
fn any_positive(lo: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        15 => extreme(lo, f64::MAX),
        1 => prop_oneof![Just(5e-324), Just(1e-310), Just(1e-300), extreme(1e-300, lo)]
            .prop_map(move |v: f64| if v >= lo { v * 0.5 } else { v }),
    ]
}

/// Raw planner settings: r_min, v_cruise, γ, k, ω_max, ε, Δ_max, the stand-still, T_min, the
/// rate, a_lat, and the limits' v_max, a_max, α_max (`None`: the default or unset).
type RawSettings = (
    (f64, f64, f64, f64),
    (Option<f64>, Option<f64>, Option<f64>, Option<f64>),
    (Option<f64>, Option<f64>, Option<f64>),
    (Option<f64>, Option<f64>, Option<f64>),
);

fn any_settings() -> impl Strategy<Value = RawSettings> {
    let big = f64::MAX;
    (
        (
            prop_oneof![
                8 => extreme(Planner::SCALE_MIN, Planner::SCALE_MAX),
                1 => extreme(Planner::SCALE_MAX, Planner::RADIUS_MAX),
                1 => any_positive(Planner::SCALE_MIN),
            ],
            any_positive(Planner::SCALE_MIN),
            prop_oneof![
                8 => extreme(Planner::SCALE_MIN, Planner::GAIN_MAX),
                1 => extreme(Planner::GAIN_MAX, big),
                1 => extreme(5e-324, Planner::SCALE_MIN),
            ],
            extreme(5e-324, big),
        ),
        (
            prop::option::of(any_positive(Planner::SCALE_MIN)),
            prop::option::of(any_positive(Planner::EPS_MIN)),
            prop::option::of(prop_oneof![
                Just(1e-300),
                Just(Planner::MAX_ANGLE_MAX),
                Just(PI * (1.0 - EPS)),
                1e-3..PI
            ]),
            prop::option::of(prop_oneof![Just(0.0), extreme(5e-324, big)]),
        ),
        (
            prop::option::of(prop_oneof![Just(0.0), extreme(5e-324, big)]),
            prop::option::of(any_positive(Planner::RATE_MIN)),
            prop::option::of(any_positive(Planner::SCALE_MIN)),
        ),
        (
            prop::option::of(any_positive(Planner::SCALE_MIN)),
            prop::option::of(any_positive(Planner::SCALE_MIN)),
            prop::option::of(any_positive(Planner::SCALE_MIN)),
        ),
    )
}

/// The planner of `raw`, or the `RouteError::Setting` of its first refused setting (a `Gains`
/// or `Limits` refusal is one too: neither holds a subnormal it would refuse).
fn build(raw: RawSettings) -> Result<Planner, RouteError> {
    let ((r_min, cruise, gamma, k), (omega, eps, angle, dwell), (t_min, rate, a_lat), lim) = raw;
    let gains = Gains::new(gamma, k).expect("γ, k finite and > 0");
    let mut p = Planner::new(r_min, cruise, gains)?;
    if let Some(w) = omega {
        p = p.with_omega_max(w)?;
    }
    if let Some(e) = eps {
        p = p.with_eps(e)?;
    }
    if let Some(a) = angle {
        p = p.with_max_angle(a)?;
    }
    if let Some(d) = dwell {
        p = p.with_stop_dwell(d)?;
    }
    if let Some(t) = t_min {
        p = p.with_min_leg_time(t)?;
    }
    if let Some(r) = rate {
        p = p.with_rate(r)?;
    }
    if let Some(a) = a_lat {
        p = p.with_lateral_accel(a)?;
    }
    let (v_max, a_max, alpha_max) = lim;
    let mut limits = sordalen::Limits::none();
    if let Some(v) = v_max {
        limits = limits.with_v_max(v).expect("finite and > 0");
    }
    if let Some(a) = a_max {
        limits = limits.with_accel_max(a).expect("finite and > 0");
    }
    if let Some(a) = alpha_max {
        limits = limits.with_alpha_max(a).expect("finite and > 0");
    }
    p.with_limits(&limits)
}

/// Plans `route` both ways for the settings `raw`: a refused setting is a `RouteError::Setting`,
/// and every route planned for accepted settings with r_min ≤ `Planner::SCALE_MAX` validates (no
/// `RouteError::Invalid`); above it (up to `Planner::RADIUS_MAX`) only that planning returns
/// (route.md N5).
/// Returns the number of routes planned (`Ok`).
fn check_settings(raw: RawSettings, route: &[RoutePose]) -> Result<usize, TestCaseError> {
    let mut planned_routes = 0;
    let planner = match build(raw) {
        Ok(p) => p,
        Err(RouteError::Setting { .. }) => return Ok(0),
        Err(e) => return Err(TestCaseError::fail(format!("refused with {e}"))),
    };
    let claimed = planner.r_min() <= Planner::SCALE_MAX;
    for kind in [Kind::Dubins, Kind::ReedsShepp] {
        match plan(kind, &planner, route) {
            Ok(planned) => {
                if planned.path().is_ok() {
                    planned_routes += 1;
                } else if claimed {
                    let e = planned.path().unwrap_err();
                    return Err(TestCaseError::fail(format!("{kind:?}: Ok but {e}")));
                }
            }
            Err(e @ RouteError::Invalid(_)) if claimed => {
                return Err(TestCaseError::fail(format!("{kind:?}: {e}")));
            }
            Err(_) => {}
        }
    }
    Ok(planned_routes)
}

/// Checks proofs/route.md §1: for settings drawn anywhere (each at the ends of its
/// accepted range, inside it, or refused below it down to the subnormals, `Planner::SCALE_MIN`,
/// `Planner::SCALE_MAX`, `Planner::RADIUS_MAX`, `Planner::GAIN_MAX`, `Planner::EPS_MIN`, `Planner::RATE_MIN`,
/// `Planner::MAX_ANGLE_MAX`), every setting is refused with `RouteError::Setting` or accepted,
/// and every route planned for accepted settings with r_min ≤ `Planner::SCALE_MAX` validates
/// (above it not claimed, N5); no setting panics.
#[test]
fn every_accepted_setting_plans_valid_routes() {
    let planned = Cell::new(0usize);
    runner(common::cases(ROUTE_CASES))
        .run(&(any_settings(), any_route()), |(raw, route)| {
            planned.set(planned.get() + check_settings(raw, &route)?);
            Ok(())
        })
        .unwrap();
    println!("{} routes planned and validated", planned.get());
}

/// The raw settings of `r_min`, `cruise` and the gains, every other setting the default.
fn scales(r_min: f64, cruise: f64, gamma: f64, k: f64) -> RawSettings {
    (
        (r_min, cruise, gamma, k),
        (None, None, None, None),
        (None, None, None),
        (None, None, None),
    )
}

/// Checks proofs/route.md §9: a subnormal cruise speed or accuracy, for which the planned path
/// once failed `Path::new` ("accuracy eps must be > 0, got 0": the speeds underflowed), is
/// refused, naming the setting (v_cruise is checked when a route is planned, ε by `with_eps`).
#[test]
fn a_subnormal_cruise_or_accuracy_is_refused() {
    let p = Planner::new(1.0, 0.5, gains()).unwrap();
    let route = [Pose::new(0.0, 0.0, 0.0), Pose::new(3.0, 1.0, 1.0)];
    let tiny = Planner::new(1.0, 5e-324, gains()).expect("> 0: checked when planned");
    for e in [
        tiny.dubins(&route).unwrap_err(),
        tiny.reeds_shepp(&route).unwrap_err(),
    ] {
        assert!(
            matches!(
                e,
                RouteError::Setting {
                    field: "v_cruise",
                    ..
                }
            ),
            "{e}"
        );
    }
    let e = p.with_eps(5e-324).unwrap_err();
    assert!(matches!(e, RouteError::Setting { field: "eps", .. }), "{e}");
    check_settings(
        scales(1.0, 5e-324, 2.0, 2.0),
        &[route[0].into(), route[1].into()],
    )
    .unwrap();
}

/// Checks proofs/route.md §9: the drawn case of r_min = 1e3 m, v_cruise = 1e-3 m/s and γ = 1e3
/// s⁻¹ (then accepted), whose Dubins loop back to a pose 6.1e-6 m behind the start ended beyond
/// its terminal leg of 2v/γ = 2e-6 m (`Path::new`: a leg of the wrong direction), is refused:
/// γ above `Planner::GAIN_MAX`, v_cruise below `Planner::SCALE_MIN` (r_min = 1e3 m is accepted,
/// `Planner::RADIUS_MAX`, but not claimed, N5).
#[test]
fn a_planner_of_huge_radius_and_gain_and_tiny_cruise_is_refused() {
    let route = [
        RoutePose::from(Pose::new(0.0, 0.0, 0.0)),
        RoutePose::from(Pose::new(-6.14093532842492e-6, 0.0, 0.0)),
    ];
    let p = Planner::new(1000.0, 0.001, Gains::new(1000.0, 5e-324).unwrap()).unwrap();
    let e = p.dubins(&route).unwrap_err();
    assert!(
        matches!(
            e,
            RouteError::Setting {
                field: "v_cruise",
                ..
            }
        ),
        "{e}"
    );
    let p = Planner::new(1.0, 0.5, Gains::new(1000.0, 1.0).unwrap()).unwrap();
    let e = p.dubins(&route).unwrap_err();
    assert!(
        matches!(e, RouteError::Setting { field: "gamma", .. }),
        "{e}"
    );
    let p = Planner::new(1.0, 0.001, gains()).unwrap();
    let e = p.reeds_shepp(&route).unwrap_err();
    assert!(
        matches!(
            e,
            RouteError::Setting {
                field: "v_cruise",
                ..
            }
        ),
        "{e}"
    );
    let ok = Planner::new(Planner::SCALE_MAX, 0.5, gains()).unwrap();
    ok.dubins(&route).unwrap().path().unwrap();
    check_settings(scales(1000.0, 0.001, 1000.0, 5e-324), &route).unwrap();
}

/// Checks proofs/route.md §9: the drawn case of Δ_max = π(1 − ε) (then accepted), whose half-circle
/// leg had its frame coordinate x = R sin Δ below the round-off (`Path::new`: a leg of the wrong
/// direction), is refused: Δ_max above `Planner::MAX_ANGLE_MAX` = 0.95π.
#[test]
fn a_leg_angle_near_pi_is_refused() {
    let raw = (
        (0.01, 0.01, 5e-324, 5e-324),
        (None, None, Some(3.1415926535897922), None),
        (None, Some(f64::MAX), None),
        (None, None, None),
    );
    let e = build(raw).unwrap_err();
    assert!(
        matches!(
            e,
            RouteError::Setting {
                field: "max_angle",
                ..
            }
        ),
        "{e}"
    );
    let route = [
        RoutePose::from(Pose::new(
            -3.504206405608837,
            -1.348122312593111,
            1.6612761378691567,
        )),
        RoutePose::from(Pose::new(
            -3.5032847674812038,
            -1.3582806199173016,
            1.6612761378691567,
        )),
    ];
    check_settings(raw, &route).unwrap();
    let mut at_max = raw;
    at_max.1.2 = Some(Planner::MAX_ANGLE_MAX);
    check_settings(at_max, &route).unwrap();
}

/// Checks proofs/route.md §1 (Not claimed N5): for r_min above `Planner::SCALE_MAX` (accepted
/// up to `Planner::RADIUS_MAX`) a planned route can fail `Path::new`: a drawn Dubins route to a pose
/// 1e-3 m ahead and turned by 1e-3 rad with r_min = 1e13 m, v_cruise = 1e-2 m/s and
/// γ = `Planner::GAIN_MAX` = 10 s⁻¹ (its loop ends beyond its terminal leg: a leg of the wrong
/// direction), while the same route with r_min = `Planner::SCALE_MAX` validates.
#[test]
fn a_route_of_radius_1e13_can_fail_validation() {
    let route = [
        RoutePose::from(Pose::new(0.0, 0.0, 0.0)),
        RoutePose::from(Pose::new(0.0010000000000000002, 0.0, 0.0010000000000000002)),
    ];
    let g = Gains::new(Planner::GAIN_MAX, 5e-324).unwrap();
    let p = Planner::new(Planner::RADIUS_MAX, 0.01, g).unwrap();
    let e = p.dubins(&route).unwrap_err();
    assert!(matches!(e, RouteError::Invalid(_)), "{e}");
    let ok = Planner::new(Planner::SCALE_MAX, 0.01, g).unwrap();
    ok.dubins(&route).unwrap().path().unwrap();
    ok.reeds_shepp(&route).unwrap().path().unwrap();
}

/// Checks proofs/route.md §9: the drawn case of r_min = 1e2 m, v_cruise = 1e-2 m/s, γ = 1e2 s⁻¹
/// and a_max = 1e-2 m/s² (then accepted), whose Dubins loop back to a pose 1.7e-6 m behind the
/// start ended beyond its terminal leg of 1.2e-7 m (`Path::new`: a leg of the wrong direction),
/// is refused: γ above `Planner::GAIN_MAX`; with γ = `Planner::GAIN_MAX` it validates.
#[test]
fn a_loop_back_with_a_large_gain_and_a_low_acceleration_limit_is_refused() {
    let raw = (
        (100.0, 0.01, 100.0, 5e-324),
        (None, None, None, None),
        (None, None, None),
        (None, Some(0.01), None),
    );
    let route = [
        RoutePose::from(Pose::new(0.0, 0.0, 0.0)),
        RoutePose::from(Pose::new(-1.7198536126623697e-6, 0.0, 0.0)),
    ];
    let p = build(raw).unwrap();
    let e = p.dubins(&route).unwrap_err();
    assert!(
        matches!(e, RouteError::Setting { field: "gamma", .. }),
        "{e}"
    );
    check_settings(raw, &route).unwrap();
    let mut at_max = raw;
    at_max.0.2 = Planner::GAIN_MAX;
    assert_eq!(check_settings(at_max, &route).unwrap(), 2);
}

/// Checks proofs/route.md §9: the drawn case of a subnormal γ = 8e-323 s⁻¹ (then accepted), whose
/// Reeds–Shepp route failed `Path::new` at its terminal leg (the speed γ|d|/2 underflowed, so that
/// γ did not exceed −v/d), is refused: γ below `Planner::SCALE_MIN`.
#[test]
fn a_subnormal_gain_is_refused() {
    let raw = (
        (1.7825047933367766, 1.0, 8e-323, 5e-324),
        (None, None, None, None),
        (None, None, None),
        (None, None, None),
    );
    let route = [
        RoutePose::from(Pose::new(0.0, 0.0, 0.0)),
        RoutePose::from(Pose::new(
            2.8395635928677847,
            -2.9294954115333005,
            2.7446091752557136,
        )),
        RoutePose::from(Pose::new(
            0.952282457488617,
            -4.122855882766789,
            2.9360521903442174,
        )),
    ];
    let e = build(raw).unwrap().reeds_shepp(&route).unwrap_err();
    assert!(
        matches!(e, RouteError::Setting { field: "gamma", .. }),
        "{e}"
    );
    check_settings(raw, &route).unwrap();
}
