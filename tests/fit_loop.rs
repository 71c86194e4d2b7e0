//! The closed loop on fitted dense paths (proofs/pursuit.md §6): a dense path of
//! tests/common/dense.rs fitted by `Planner::fit` for the loop's rate, followed by the sequencer
//! under the default rules with velocity limits in a user's loop (step, hold, advance) sampled at
//! 50 Hz to 1 kHz, from the first input pose, stays within [`LOOP_DEVIATION`] of the fitted curve
//! and within the fit's tolerance plus it of the input polyline at every sample, runs at most
//! [`GOAL_OVERSHOOT`] past the goal, arrives, and stays arrived for [`PAST_ARRIVAL`] seconds, also
//! under an acceleration limit a_max, which the planner plans the speeds for (proofs/route.md
//! §12); under an angular-acceleration limit it can leave the fitted curve by more (N3).
//!
//! [`FIT_LOOP_CASES`] cases per property by default (`PROPTEST_CASES` sets it).
#![cfg(all(feature = "route", feature = "sim"))]

mod common;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::route::{DensePose, Fit, MIN_SEGMENT_PER_RADIUS, Planner};
use sordalen::sequencer::Config;
use sordalen::{Gains, Limits, OwnedSequencer, Phase, Pose};

use common::dense::{DENSE_R_MIN, DenseCase, dense_case};
use common::user_loop::UserLoop;

/// Closed-loop cases per property (a run takes up to a second at 1 kHz).
const FIT_LOOP_CASES: u32 = 32;

/// ◇ The sequencer's deviation from the fitted curve \[m\]: the cart stays within this of the
/// fitted curve, and so within the fit's tolerance plus this of the input polyline (measured over
/// the domain of [`fitted_loop`]; figures in proofs/pursuit.md §6).
const LOOP_DEVIATION: f64 = 2e-3;

/// The fitted curve is taken as the polyline of its poses this far apart along it \[m\]; a
/// chord of length δ of an arc of radius R ≥ r_min is within δ²/(8R) of it.
const CURVE_SPACING: f64 = 1e-3;

/// A run must arrive within `BUDGET_FACTOR`·length/top + `BUDGET_MARGIN` seconds, with top the
/// fitted route's largest waypoint speed.
const BUDGET_FACTOR: f64 = 20.0;

/// See [`BUDGET_FACTOR`] \[s\].
const BUDGET_MARGIN: f64 = 120.0;

/// How long the loop runs on after arrival \[s\].
const PAST_ARRIVAL: f64 = 10.0;

/// The loop rates \[Hz\].
const RATES: [f64; 5] = [50.0, 100.0, 200.0, 500.0, 1000.0];

/// The distance from a point to a polyline, exactly (to the rounding of one point-to-segment
/// distance), by a grid of square cells of side [`GRID_CELL`] holding the segments whose bounding
/// box meets them: rings of cells around the point are searched outwards until the nearest
/// segment found is nearer than any unsearched cell can hold.
struct Polyline {
    points: Vec<(f64, f64)>,
    cells: std::collections::HashMap<(i64, i64), Vec<usize>>,
    /// The largest ring that can hold a segment.
    rings: i64,
}

/// The side of a cell of [`Polyline`]'s grid \[m\].
const GRID_CELL: f64 = 0.05;

impl Polyline {
    fn new(points: Vec<(f64, f64)>) -> Self {
        let cell = |v: f64| (v / GRID_CELL).floor() as i64;
        let mut cells: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
        let (mut lo, mut hi) = ((i64::MAX, i64::MAX), (i64::MIN, i64::MIN));
        for i in 0..points.len().saturating_sub(1) {
            let (a, b) = (points[i], points[i + 1]);
            let (x0, x1) = (cell(a.0.min(b.0)), cell(a.0.max(b.0)));
            let (y0, y1) = (cell(a.1.min(b.1)), cell(a.1.max(b.1)));
            lo = (lo.0.min(x0), lo.1.min(y0));
            hi = (hi.0.max(x1), hi.1.max(y1));
            for cx in x0..=x1 {
                for cy in y0..=y1 {
                    cells.entry((cx, cy)).or_default().push(i);
                }
            }
        }
        let rings = (hi.0 - lo.0).max(hi.1 - lo.1) + 2;
        Self {
            points,
            cells,
            rings,
        }
    }

    fn segment(&self, i: usize, p: (f64, f64)) -> f64 {
        let (a, b) = (self.points[i], self.points[i + 1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let u = if len2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy)
    }

    /// The distance from `p` to the polyline \[m\].
    fn distance(&self, p: (f64, f64)) -> f64 {
        let (cx, cy) = (
            (p.0 / GRID_CELL).floor() as i64,
            (p.1 / GRID_CELL).floor() as i64,
        );
        let mut best = f64::INFINITY;
        // Ring r holds the cells at Chebyshev distance r from p's cell; every point of a cell
        // outside rings 0..=r is farther than r·GRID_CELL from p.
        for r in 0..=self.rings + (cx.abs().max(cy.abs())) {
            for dx in -r..=r {
                for dy in -r..=r {
                    if dx.abs() != r && dy.abs() != r {
                        continue;
                    }
                    if let Some(segs) = self.cells.get(&(cx + dx, cy + dy)) {
                        for &i in segs {
                            best = best.min(self.segment(i, p));
                        }
                    }
                }
            }
            if best <= r as f64 * GRID_CELL {
                break;
            }
        }
        best
    }
}

/// The limits of a case: v_max and ω_max, and half of the time an acceleration limit a_max,
/// which the planner plans the speeds for (`Planner::with_limits`, proofs/route.md §12). No
/// α_max: under one the cart can leave the fitted curve by more than [`LOOP_DEVIATION`]
/// (proofs/pursuit.md N3).
fn limits() -> impl Strategy<Value = Limits<f64>> {
    (0.2..1.0_f64, 0.5..3.0_f64, prop::option::of(ACCEL_RANGE)).prop_map(|(v, w, a)| {
        let l = Limits::none()
            .with_v_max(v)
            .and_then(|l| l.with_omega_max(w))
            .expect("finite positive limits");
        match a {
            Some(a) => l.with_accel_max(a).expect("finite positive a_max"),
            None => l,
        }
    })
}

/// The acceleration limits a_max of the domain \[m/s²\].
const ACCEL_RANGE: core::ops::Range<f64> = 0.2..2.0;

/// What one closed-loop run measured.
#[derive(Debug, Clone, Copy)]
struct LoopRun {
    /// The largest distance from the fitted curve (an upper bound) \[m\].
    from_curve: f64,
    /// The largest distance from the input polyline less the fit's tolerance \[m\].
    excess: f64,
    /// The arrival time \[s\].
    arrival: f64,
    /// The farthest past the goal \[m\] (< 0: never at it before arrival).
    past: f64,
}

/// The run of `case` at `rate` with `cruise`, `gains` and `limits`: the fit, the user's loop until
/// arrival and [`PAST_ARRIVAL`] after, every sample checked against the bound.
fn fitted_run(
    case: &DenseCase,
    rate: f64,
    cruise: f64,
    gains: Gains<f64>,
    limits: Limits<f64>,
    config: Config<f64>,
) -> Result<LoopRun, TestCaseError> {
    let fail = |what: String| TestCaseError::fail(format!("{} case: {what}", case.kind));
    let planner = Planner::new(DENSE_R_MIN, cruise, gains)
        .and_then(|p| p.with_rate(rate))
        .and_then(|p| p.with_limits(&limits))
        .map_err(|e| fail(format!("planner: {e}")))?;
    let fit = Fit::new()
        .with_tolerance(case.tolerance)
        .map_err(|e| fail(format!("fit settings: {e}")))?;
    let fitted = planner
        .fit(&case.poses, &fit)
        .map_err(|e| fail(format!("fit: {e}")))?;
    let route = fitted.route;
    let start: Pose<f64> = route.waypoints().first().map_or(route.goal(), |w| w.pose);
    // The route's top speed (its legs' speeds are capped by ω_max·r_min on arcs and slowed
    // next to short pieces, proofs/route.md §7, §11): the run takes at most a few times
    // length/top, with stops, plus the approach to rest.
    let top = route
        .waypoints()
        .iter()
        .map(|w| w.v.abs())
        .fold(0.0, f64::max);
    let budget = BUDGET_FACTOR * route.length() / top + BUDGET_MARGIN;
    let input = Polyline::new(case.poses.iter().map(|p: &DensePose| (p.x, p.y)).collect());
    let pieces = (route.length() / CURVE_SPACING).ceil().max(1.0) as usize;
    let curve: Vec<(f64, f64)> = (0..=pieces)
        .map(|j| {
            let q = route.pose_at(route.length() * j as f64 / pieces as f64);
            (q.x, q.y)
        })
        .collect();
    let curve = Polyline::new(curve);
    let delta = route.length() / pieces as f64;
    let chord = delta * delta / (8.0 * DENSE_R_MIN);
    let route_goal = route.goal();
    let terminal = route.waypoints().len() + 1;
    // The way the terminal leg is driven: its last segment longer than MIN_SEGMENT·r_min's.
    let tiny = MIN_SEGMENT_PER_RADIUS * DENSE_R_MIN;
    let direction = route
        .segments()
        .iter()
        .rev()
        .find(|g| g.length > tiny)
        .map_or(1.0, |g| g.direction);
    let path = route.into_path().map_err(|e| fail(format!("path: {e}")))?;
    let mut seq = OwnedSequencer::new(path, config)
        .map_err(|e| fail(format!("config: {e}")))?
        .with_limits(limits);
    let h = 1.0 / rate;
    let limit = case.tolerance + LOOP_DEVIATION;
    let (mut worst, mut worst_curve) = (0.0_f64, 0.0_f64);
    let mut arrival = None;
    let goal = route_goal;
    let (sin, cos) = goal.theta.sin_cos();
    let mut past = f64::NEG_INFINITY;
    for s in UserLoop::new(&mut seq, start, h).take((budget / h) as usize) {
        let p = (s.pose.x, s.pose.y);
        // How far past the goal along the way the terminal leg is driven, on the terminal leg
        // (I = n) and after.
        let along = if s.step.index == terminal {
            direction * (cos * (s.pose.x - goal.x) + sin * (s.pose.y - goal.y))
        } else {
            f64::NEG_INFINITY
        };
        past = past.max(along);
        prop_assert!(
            along <= GOAL_OVERSHOOT,
            "{} case at t = {:.3} s ({:?}): {along} m past the goal, bound {GOAL_OVERSHOOT} m",
            case.kind,
            s.t,
            s.step.phase
        );
        let dc = curve.distance(p);
        worst_curve = worst_curve.max(dc + chord);
        prop_assert!(
            dc + chord <= LOOP_DEVIATION,
            "{} case at t = {:.3} s ({:?}): {} m from the fitted curve, bound {LOOP_DEVIATION} m",
            case.kind,
            s.t,
            s.step.phase,
            dc + chord
        );
        let d = input.distance(p);
        worst = worst.max(d);
        prop_assert!(
            d <= limit,
            "{} case at t = {:.3} s ({:?}): {d} m from the input polyline, bound {limit} m",
            case.kind,
            s.t,
            s.step.phase
        );
        match arrival {
            None if s.arrived => arrival = Some(s.t),
            Some(t0) => {
                prop_assert!(
                    s.arrived && s.step.phase == Phase::Arrived,
                    "left arrival at t = {} s",
                    s.t
                );
                if s.t > t0 + PAST_ARRIVAL {
                    break;
                }
            }
            None => {}
        }
    }
    let arrival = arrival.ok_or_else(|| fail(format!("did not arrive within {budget:.0} s")))?;
    Ok(LoopRun {
        from_curve: worst_curve,
        excess: worst - case.tolerance,
        arrival,
        past,
    })
}

/// Checks proofs/pursuit.md §6: ◇ over the dense paths of tests/common/dense.rs (smooth curves,
/// staircases, paths with cusps), rates of 50 Hz to 1 kHz, cruise speeds 0.2–1 m/s, gains in
/// [1, 3], velocity limits (v_max 0.2–1 m/s, ω_max 0.5–3 rad/s) and, half of the time, a_max in
/// `ACCEL_RANGE`, planned for, the fitted path followed in a
/// user's loop stays within `LOOP_DEVIATION` of the fitted curve and within the fit's tolerance
/// plus `LOOP_DEVIATION` of the input polyline at every sample, runs at most `GOAL_OVERSHOOT` past
/// the goal on the terminal leg, arrives, and stays arrived for `PAST_ARRIVAL` seconds after.
#[test]
fn fitted_loop() {
    fitted_loop_under(Config::default(), "default");
}

fn fitted_loop_under(config: Config<f64>, rules: &str) {
    let worst = core::cell::Cell::new(f64::NEG_INFINITY);
    let worst_curve = core::cell::Cell::new(0.0_f64);
    let latest = core::cell::Cell::new(0.0_f64);
    let past = core::cell::Cell::new(f64::NEG_INFINITY);
    common::runner(common::cases(FIT_LOOP_CASES), file!())
        .run(
            &(
                dense_case(),
                prop::sample::select(RATES.to_vec()),
                0.2..1.0_f64,
                1.0..3.0_f64,
                1.0..3.0_f64,
                limits(),
            ),
            |(case, rate, cruise, gamma, k, limits)| {
                let gains = Gains::new(gamma, k).expect("positive gains");
                let run = fitted_run(&case, rate, cruise, gains, limits, config)?;
                worst.set(worst.get().max(run.excess));
                worst_curve.set(worst_curve.get().max(run.from_curve));
                latest.set(latest.get().max(run.arrival));
                past.set(past.get().max(run.past));
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "fitted_loop ({rules} rules): worst distance from the fitted curve {:.3e} m (bound {LOOP_DEVIATION} m), worst excess over the tolerance {:.3e} m, latest arrival {:.1} s, farthest past the goal {:.3e} m (bound {GOAL_OVERSHOOT} m)",
        worst_curve.get(),
        worst.get(),
        latest.get(),
        past.get()
    );
}

/// Checks proofs/pursuit.md §6: ◇ the same as [`fitted_loop`] under the printed rules
/// (`Config::paper()`): within `LOOP_DEVIATION` of the fitted curve and the fit's tolerance plus
/// it of the input polyline at every sample, at most `GOAL_OVERSHOOT` past the goal, arrival, and
/// arrived for `PAST_ARRIVAL` seconds.
#[test]
fn fitted_loop_printed_rules() {
    fitted_loop_under(Config::paper(), "printed");
}

/// ◇ How far past the goal the cart may run \[m\], measured along the goal heading (driven
/// forwards; against it reversing): under limits with an acceleration limit the planner plans for
/// (`Planner::with_limits`, proofs/route.md §12) no sample of [`fitted_loop`] is further past the
/// goal than this (proofs/pursuit.md §6).
const GOAL_OVERSHOOT: f64 = 1e-3;

/// Checks proofs/pursuit.md §6: ◇ an acceleration limit planned for is followed without running
/// past the goal: a straight 2 m line, a pose every 1.02 cm, fitted for 500 Hz with r_min =
/// 0.5 m, v_cruise = 0.763 m/s, γ = 2.94, k = 1, under v_max = 0.866 m/s, ω_max = 0.5 rad/s and
/// a_max = 0.5 m/s² (a fresh draw of [`fitted_loop`] when its domain first had a_max, before the
/// planner planned for it, when the cart ran 0.194 m past the goal): the cart runs at most
/// `GOAL_OVERSHOOT` past the goal and arrives.
#[test]
fn an_acceleration_limit_planned_for_does_not_overshoot_the_goal() {
    let poses: Vec<DensePose> = (0..=196)
        .map(|i| DensePose::new(0.0102 * f64::from(i), 0.0))
        .chain([DensePose::new(2.0, 0.0)])
        .collect();
    let limits = Limits::none()
        .with_v_max(0.8658921210983046)
        .and_then(|l| l.with_omega_max(0.5))
        .and_then(|l| l.with_accel_max(0.5))
        .unwrap();
    let gains = Gains::new(2.9363298515243232, 1.0).unwrap();
    let planner = Planner::new(DENSE_R_MIN, 0.7626868973113968, gains)
        .and_then(|p| p.with_rate(500.0))
        .and_then(|p| p.with_limits(&limits))
        .unwrap();
    let route = planner.fit(&poses, &Fit::new()).unwrap().route;
    let start = route.waypoints()[0].pose;
    let goal = route.goal();
    let mut seq = OwnedSequencer::new(route.into_path().unwrap(), Config::default())
        .unwrap()
        .with_limits(limits);
    let mut farthest = f64::NEG_INFINITY;
    let mut arrived = None;
    for s in UserLoop::new(&mut seq, start, 1.0 / 500.0).take(60_000) {
        farthest = farthest.max(s.pose.x - goal.x);
        if s.arrived {
            arrived = Some(s.t);
            break;
        }
    }
    assert!(arrived.is_some(), "did not arrive");
    assert!(farthest <= GOAL_OVERSHOOT, "{farthest} m past the goal");
}

/// Checks proofs/pursuit.md §6 (Not claimed N3): under an angular-acceleration limit the cart
/// can leave the fitted curve by more than `LOOP_DEVIATION`: a fresh draw of [`fitted_loop`] when
/// its domain had α_max in [1, 10] rad/s² (tests/data/fit_loop_alpha_spline.txt: a spline of 181
/// poses with headings, tolerance 1 cm, fitted for 200 Hz, v_cruise = 0.797 m/s, γ = 1.22,
/// k = 2.26, v_max = 0.710 m/s, ω_max = 1.02 rad/s): under α_max = 2.22 rad/s² (with or without
/// a_max = 1.51 m/s²) the cart is 2.004e-3 m from the fitted curve at t = 7.04 s in a transit,
/// while under a_max alone it stays within 2.5e-4 m.
#[test]
fn an_angular_acceleration_limit_can_take_the_cart_off_the_fitted_curve() {
    let poses: Vec<DensePose> = include_str!("data/fit_loop_alpha_spline.txt")
        .lines()
        .map(|line| {
            let f: Vec<&str> = line.split(' ').collect();
            let p = DensePose::new(f[0].parse().unwrap(), f[1].parse().unwrap());
            match f[2] {
                "-" => p,
                theta => p.with_heading(theta.parse().unwrap()),
            }
        })
        .collect();
    let case = DenseCase {
        poses,
        tolerance: 0.01,
        cusps: vec![],
        steps: 0,
        kind: "spline",
    };
    let gains = Gains::new(1.220658891156443, 2.2582814095039385).unwrap();
    let run = |a: Option<f64>, alpha: Option<f64>| {
        let mut l = Limits::none()
            .with_v_max(0.7095450020745137)
            .and_then(|l| l.with_omega_max(1.0228801029699106))
            .unwrap();
        if let Some(a) = a {
            l = l.with_accel_max(a).unwrap();
        }
        if let Some(alpha) = alpha {
            l = l.with_alpha_max(alpha).unwrap();
        }
        fitted_run(
            &case,
            200.0,
            0.7973488553095681,
            gains,
            l,
            Config::default(),
        )
    };
    let (a, alpha) = (Some(1.513674556842492), Some(2.2200882954444956));
    for off in [run(a, alpha), run(None, alpha)] {
        let text = off.expect_err("within the bound").to_string();
        assert!(text.contains("m from the fitted curve, bound"), "{text}");
    }
    let on = run(a, None).expect("within every bound");
    assert!(on.from_curve <= LOOP_DEVIATION);
}
