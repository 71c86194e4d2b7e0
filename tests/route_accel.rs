//! The speeds planned for an acceleration limit (proofs/route.md §12): Dubins, Reeds–Shepp and
//! fitted routes planned with a_max and α_max in `Planner::with_limits` satisfy the caps of the
//! legs' speed laws, and ◇ the sequencer following a Dubins or Reeds–Shepp route so planned in a
//! user's loop under the same limits arrives without running past the goal.
//!
//! [`ROUTE_ACCEL_CASES`] and [`ROUTE_ACCEL_LOOP_CASES`] cases by default (`PROPTEST_CASES` sets
//! both).
#![cfg(all(feature = "route", feature = "sim"))]

mod common;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::route::{
    ACCEL_MARGIN, CUBIC_PEAK_ACCEL, Fit, MIN_SEGMENT_PER_RADIUS, Planner, Route, RoutePose,
    SegmentKind,
};
use sordalen::sequencer::Config;
use sordalen::{Gains, Limits, OwnedSequencer, Pose, circle, error_frame};

use common::dense::{DENSE_R_MIN, dense_case};
use common::route::{near_route, planner, planner_any_angle, route};
use common::strategies::log_uniform;
use common::user_loop::UserLoop;

/// Planned routes per kind for the caps.
const ROUTE_ACCEL_CASES: u32 = 1000;

/// Closed-loop cases per kind (a run takes up to a second at 1 kHz).
const ROUTE_ACCEL_LOOP_CASES: u32 = 24;

/// The rounding the caps are checked to, relative: of the route's length L in each leg's arc
/// length, of the larger squared speed in |v_{k+1}² − v_k²|, and of the terminal cap.
const ACCEL_ROUNDING: f64 = 1e-12;

/// The acceleration limits a_max of the domain \[m/s²\], log-uniform.
const ACCEL_RANGE: core::ops::RangeInclusive<f64> = 0.05..=5.0;

/// The angular-acceleration limits α_max of the domain \[rad/s²\], log-uniform.
const ALPHA_RANGE: core::ops::RangeInclusive<f64> = 0.1..=20.0;

/// ◇ How far past the goal the cart may run \[m\], along the goal heading the terminal leg is
/// driven in, on the terminal leg and after (proofs/route.md §12).
const GOAL_OVERSHOOT: f64 = 1e-3;

/// The loop rates \[Hz\].
const RATES: [f64; 5] = [50.0, 100.0, 200.0, 500.0, 1000.0];

/// A run must arrive within `BUDGET_FACTOR`·length/top + `BUDGET_MARGIN` seconds, top the
/// route's largest waypoint speed.
const BUDGET_FACTOR: f64 = 20.0;

/// See [`BUDGET_FACTOR`] \[s\].
const BUDGET_MARGIN: f64 = 120.0;

/// Acceleration limits with at least one of a_max and α_max set, the other half of the time,
/// and ω_max half of the time.
fn accel_limits() -> impl Strategy<Value = Limits<f64>> {
    (
        prop::option::of(log_uniform(ACCEL_RANGE)),
        log_uniform(ALPHA_RANGE),
        any::<bool>(),
        prop::option::of(0.5..5.0_f64),
    )
        .prop_map(|(a, alpha, both, omega)| {
            let mut l = Limits::none();
            if let Some(a) = a {
                l = l.with_accel_max(a).expect("finite positive a_max");
            }
            if a.is_none() || both {
                l = l.with_alpha_max(alpha).expect("finite positive alpha_max");
            }
            if let Some(w) = omega {
                l = l.with_omega_max(w).expect("finite positive omega_max");
            }
            l
        })
}

/// The lowest nonzero planned speed seen \[m/s\], relative to the planner's top speed, and the
/// lowest terminal speed \[m/s\], per property.
#[derive(Debug, Clone, Copy)]
struct Slowest {
    ratio: f64,
    speed: f64,
    terminal: f64,
}

impl Slowest {
    const NONE: Self = Self {
        ratio: f64::INFINITY,
        speed: 0.0,
        terminal: f64::INFINITY,
    };
}

/// Checks the caps of proofs/route.md §12 on `route` planned by `planner` under `limits`.
fn check_caps(
    route: &Route,
    planner: &Planner,
    limits: &Limits<f64>,
    slowest: &core::cell::Cell<Slowest>,
) -> Result<(), TestCaseError> {
    let w = route.waypoints();
    let n = w.len();
    let pose = |k: usize| if k < n { w[k].pose } else { route.goal() };
    let st = route.stations();
    let total = route.length();
    // The stations of the segments' starts.
    let mut seg_start = Vec::with_capacity(route.segments().len());
    let mut s = 0.0;
    for g in route.segments() {
        seg_start.push(s);
        s += g.length;
    }
    let keep = 1.0 - ACCEL_MARGIN;
    let gamma = planner.gains().gamma();
    for k in 0..n {
        let (s0, s1) = (st[k], st[k + 1]);
        let slack = ACCEL_ROUNDING * total;
        // min(a_max, α_max·R) over the arcs the leg runs on: those overlapping it by more than
        // MIN_SEGMENT·r_min (a shorter segment adds nothing, proofs/route.md §5: a fresh draw had
        // Reeds–Shepp arcs of 7.6e-15 m at both ends of a 4.4e-3 m line, which no leg holds).
        let mut a = limits.accel_max().unwrap_or(f64::INFINITY);
        if let Some(alpha) = limits.alpha_max() {
            for (g, &g0) in route.segments().iter().zip(&seg_start) {
                let overlap = (g0 + g.length).min(s1) - g0.max(s0);
                if g.kind != SegmentKind::Straight
                    && overlap > MIN_SEGMENT_PER_RADIUS * planner.r_min()
                {
                    a = a.min(alpha * g.radius);
                }
            }
        }
        let a = keep * a;
        let v = w[k].v;
        if k + 1 == n {
            prop_assert!(
                v.abs() <= a / gamma * (1.0 + ACCEL_ROUNDING),
                "terminal speed {} above a/gamma = {}",
                v.abs(),
                a / gamma
            );
        } else {
            let next = w[k + 1].v;
            let d = circle::eval(&error_frame(&pose(k), &pose(k + 1))).a.abs();
            let ell = (s1 - s0).min(d);
            let lhs = (next * next - v * v).abs();
            let rhs =
                a * (ell + slack) / CUBIC_PEAK_ACCEL + ACCEL_ROUNDING * (next * next).max(v * v);
            prop_assert!(
                lhs <= rhs,
                "leg {} of {n}: |v_(k+1)^2 - v_k^2| = {lhs} above a*l/c = {rhs} (v {v} -> {next}, l = {ell})",
                k + 1
            );
        }
        if v != 0.0 {
            let mut low = slowest.get();
            let ratio = v.abs() / planner.top_speed();
            if ratio < low.ratio {
                low.ratio = ratio;
                low.speed = v.abs();
            }
            if k + 1 == n {
                low.terminal = low.terminal.min(v.abs());
            }
            slowest.set(low);
        }
    }
    Ok(())
}

/// Prints the lowest speeds seen by the property `what`.
fn report(what: &str, slowest: Slowest) {
    eprintln!(
        "{what}: lowest nonzero planned speed {:.3e} m/s, {:.3e} of the top speed; lowest terminal speed {:.3e} m/s",
        slowest.speed, slowest.ratio, slowest.terminal
    );
}

/// Checks proofs/route.md §12: every Dubins and Reeds–Shepp route (the draws of
/// tests/common/route.rs, near-identical poses included) planned under a_max in `ACCEL_RANGE`
/// and α_max in `ALPHA_RANGE` (at least one of them) has a terminal speed at most
/// (1 − `ACCEL_MARGIN`)·a/γ and on every other leg |v_{k+1}² − v_k²| ≤ (1 − `ACCEL_MARGIN`)·a·ℓ/
/// `CUBIC_PEAK_ACCEL`, a = min(a_max, α_max·R over the leg's arcs), ℓ the lesser of its planned
/// length and |d|, to `ACCEL_ROUNDING`.
#[test]
fn planned_speeds_respect_the_acceleration_caps() {
    let slowest = core::cell::Cell::new(Slowest::NONE);
    common::runner(common::cases(ROUTE_ACCEL_CASES), file!())
        .run(
            &(
                prop_oneof![3 => planner(), 1 => planner_any_angle()],
                accel_limits(),
                prop_oneof![route(), near_route()],
                any::<bool>(),
            ),
            |(planner, limits, poses, dubins)| {
                let planner = planner.with_limits(&limits).expect("valid limits");
                let planned = if dubins {
                    planner.dubins(&poses)
                } else {
                    planner.reeds_shepp(&poses)
                };
                // Routes the planner refuses are refused without the limits too (tests/route.rs).
                let Ok(planned) = planned else {
                    return Ok(());
                };
                check_caps(&planned, &planner, &limits, &slowest)
            },
        )
        .unwrap();
    report(
        "planned_speeds_respect_the_acceleration_caps",
        slowest.get(),
    );
}

/// Checks proofs/route.md §12: the caps of [`planned_speeds_respect_the_acceleration_caps`] on
/// fitted dense paths (tests/common/dense.rs: smooth curves, staircases, paths with cusps),
/// fitted for 50 Hz to 1 kHz, cruise 0.2–1 m/s, gains in [1, 3].
#[test]
fn fitted_speeds_respect_the_acceleration_caps() {
    let slowest = core::cell::Cell::new(Slowest::NONE);
    common::runner(common::cases(ROUTE_ACCEL_CASES / 10), file!())
        .run(
            &(
                dense_case(),
                prop::sample::select(RATES.to_vec()),
                0.2..1.0_f64,
                1.0..3.0_f64,
                1.0..3.0_f64,
                accel_limits(),
            ),
            |(case, rate, cruise, gamma, k, limits)| {
                let gains = Gains::new(gamma, k).expect("positive gains");
                let planner = Planner::new(DENSE_R_MIN, cruise, gains)
                    .and_then(|p| p.with_rate(rate))
                    .and_then(|p| p.with_limits(&limits))
                    .expect("valid settings");
                let fit = Fit::new()
                    .with_tolerance(case.tolerance)
                    .expect("a valid tolerance");
                let fitted = planner
                    .fit(&case.poses, &fit)
                    .map_err(|e| TestCaseError::fail(format!("fit: {e}")))?;
                check_caps(&fitted.route, &planner, &limits, &slowest)
            },
        )
        .unwrap();
    report("fitted_speeds_respect_the_acceleration_caps", slowest.get());
}

/// Checks proofs/route.md §12: without acceleration limits `Planner::with_limits` plans every
/// route bit for bit as the planner without them (Dubins and Reeds–Shepp, with ω_max in the
/// limits as in the planner's own setting).
#[test]
fn without_acceleration_limits_the_route_is_unchanged() {
    common::runner(common::cases(ROUTE_ACCEL_CASES / 4), file!())
        .run(
            &(planner(), route(), any::<bool>()),
            |(planner, poses, dubins)| {
                let mut limits = Limits::none();
                if let Some(w) = planner.omega_max() {
                    limits = limits.with_omega_max(w).expect("valid omega_max");
                }
                let limited = planner.with_limits(&limits).expect("valid limits");
                let plan = |p: &Planner| {
                    if dubins {
                        p.dubins(&poses)
                    } else {
                        p.reeds_shepp(&poses)
                    }
                };
                match (plan(&planner), plan(&limited)) {
                    (Ok(a), Ok(b)) => {
                        prop_assert_eq!(a.waypoints(), b.waypoints());
                        prop_assert_eq!(a.goal(), b.goal());
                    }
                    (Err(a), Err(b)) => prop_assert_eq!(a, b),
                    (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
                }
                Ok(())
            },
        )
        .unwrap();
}

/// The closed loop of `poses` planned by `planner` at `rate` under `limits`: the farthest past
/// the goal on the terminal leg and after, or a failure.
fn route_loop(
    poses: &[RoutePose],
    planner: Planner,
    dubins: bool,
    rate: f64,
    limits: Limits<f64>,
    config: Config<f64>,
) -> Result<Option<f64>, TestCaseError> {
    let planner = planner
        .with_rate(rate)
        .and_then(|p| p.with_limits(&limits))
        .expect("valid settings");
    let planned = if dubins {
        planner.dubins(poses)
    } else {
        planner.reeds_shepp(poses)
    };
    let Ok(planned) = planned else {
        return Ok(None);
    };
    let top = planned
        .waypoints()
        .iter()
        .map(|w| w.v.abs())
        .fold(0.0, f64::max);
    let budget = BUDGET_FACTOR * planned.length() / top + BUDGET_MARGIN;
    let goal = planned.goal();
    let (sin, cos) = goal.theta.sin_cos();
    // The way the terminal leg is driven: its last segment longer than MIN_SEGMENT·r_min's (a
    // fresh draw ended a Reeds–Shepp line with a reversing arc of 6e-17 m, which no leg holds).
    let tiny = MIN_SEGMENT_PER_RADIUS * planner.r_min();
    let direction = planned
        .segments()
        .iter()
        .rev()
        .find(|g| g.length > tiny)
        .map_or(1.0, |g| g.direction);
    let terminal = planned.waypoints().len() + 1;
    let start: Pose<f64> = planned.waypoints()[0].pose;
    let path = planned
        .into_path()
        .map_err(|e| TestCaseError::fail(format!("path: {e}")))?;
    let mut seq = OwnedSequencer::new(path, config)
        .map_err(|e| TestCaseError::fail(format!("config: {e}")))?
        .with_limits(limits);
    let h = 1.0 / rate;
    let mut past = f64::NEG_INFINITY;
    for s in UserLoop::new(&mut seq, start, h).take((budget / h) as usize) {
        if s.step.index == terminal {
            let along = direction * (cos * (s.pose.x - goal.x) + sin * (s.pose.y - goal.y));
            past = past.max(along);
            prop_assert!(
                along <= GOAL_OVERSHOOT,
                "at t = {:.3} s ({:?}): {along} m past the goal, bound {GOAL_OVERSHOOT} m",
                s.t,
                s.step.phase
            );
        }
        if s.arrived {
            return Ok(Some(past));
        }
    }
    Err(TestCaseError::fail(format!(
        "did not arrive within {budget:.0} s"
    )))
}

/// The limits of a closed-loop case: a_max in `ACCEL_RANGE`, and ω_max half of the time; no
/// α_max, under which the cart can run past the goal (proofs/route.md N4).
fn loop_limits() -> impl Strategy<Value = Limits<f64>> {
    (log_uniform(ACCEL_RANGE), prop::option::of(0.5..5.0_f64)).prop_map(|(a, omega)| {
        let mut l = Limits::none()
            .with_accel_max(a)
            .expect("finite positive a_max");
        if let Some(w) = omega {
            l = l.with_omega_max(w).expect("finite positive omega_max");
        }
        l
    })
}

fn route_loop_under(config: Config<f64>, rules: &str) {
    let worst = core::cell::Cell::new(f64::NEG_INFINITY);
    common::runner(common::cases(ROUTE_ACCEL_LOOP_CASES), file!())
        .run(
            &(
                planner(),
                loop_limits(),
                route(),
                any::<bool>(),
                prop::sample::select(RATES.to_vec()),
            ),
            |(planner, limits, poses, dubins, rate)| {
                if let Some(past) = route_loop(&poses, planner, dubins, rate, limits, config)? {
                    worst.set(worst.get().max(past));
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "route_loop ({rules} rules): farthest past the goal {:.3e} m (bound {GOAL_OVERSHOOT} m)",
        worst.get()
    );
}

/// Checks proofs/route.md §12: ◇ over the Dubins and Reeds–Shepp routes of
/// tests/common/route.rs, planned for 50 Hz to 1 kHz under a_max in `ACCEL_RANGE` (ω_max in
/// [0.5, 5] rad/s half of the time), the sequencer (default rules) in a user's loop under the same
/// limits runs at most `GOAL_OVERSHOOT` past the goal on the terminal leg and arrives.
#[test]
fn routes_planned_for_an_acceleration_limit_arrive_without_overshoot() {
    route_loop_under(Config::default(), "default");
}

/// Checks proofs/route.md §12: ◇ the same as
/// [`routes_planned_for_an_acceleration_limit_arrive_without_overshoot`] under the printed rules
/// (`Config::paper()`): at most `GOAL_OVERSHOOT` past the goal, and arrival.
#[test]
fn routes_planned_for_an_acceleration_limit_arrive_under_the_printed_rules() {
    route_loop_under(Config::paper(), "printed");
}

/// The farthest past the goal of the run of `poses` (Dubins, r_min = 0.318 m,
/// v_cruise = 0.2 m/s, γ = 2.67, k = 0.572) at `rate` under `limits` and `config`, and whether
/// it ran past it (the failure's figure where the loop stopped there).
fn low_alpha_run(poses: &[RoutePose], rate: f64, limits: Limits<f64>, config: Config<f64>) -> f64 {
    let planner = Planner::new(
        0.31848643065131693,
        0.2,
        Gains::new(2.6689317365653102, 0.5724346636966647).unwrap(),
    )
    .unwrap();
    route_loop(poses, planner, true, rate, limits, config)
        .map(|past| past.expect("planned"))
        .unwrap_or_else(|e| {
            let text = e.to_string();
            let past: f64 = text
                .split(" m past the goal")
                .next()
                .and_then(|t| t.rsplit(' ').next())
                .and_then(|t| t.parse().ok())
                .unwrap_or_else(|| panic!("{text}"));
            past
        })
}

/// Checks proofs/route.md §12 (Not claimed N4): under an angular-acceleration limit the cart can
/// run past the goal by more than `GOAL_OVERSHOOT`: two fresh draws of
/// [`routes_planned_for_an_acceleration_limit_arrive_without_overshoot`] when its domain had
/// α_max in [0.1, 20] rad/s², both with α_max = 0.174 rad/s² (α_max·r_min = 0.055 m/s²): a
/// Dubins route through turns in place at 100 Hz under a_max = 0.050 m/s² (the
/// default rules, 1.01 mm past the goal), and one through a turn in place at 100 Hz under a_max = 1 m/s² (the printed
/// rules, 5.4 mm). The ω steps of κv where the curvature changes, which the Limiter slews at
/// α_max, are not planned for.
#[test]
fn a_low_angular_acceleration_limit_can_run_past_the_goal() {
    let p = |x: f64, y: f64, theta: f64, speed: Option<f64>| {
        let r = RoutePose::new(Pose::new(x, y, theta));
        match speed {
            Some(v) => r.with_speed(v),
            None => r,
        }
    };
    let limits = |a: f64| {
        Limits::none()
            .with_accel_max(a)
            .and_then(|l| l.with_alpha_max(0.1738202275442881))
            .unwrap()
    };
    let default_case = [
        p(0.0, 0.0, 0.0, None),
        p(
            4.159066229314921,
            -0.4282429401113905,
            -1.5308961319661243,
            Some(0.0),
        ),
        p(
            4.159066229314921,
            -0.4282429401113905,
            0.447965183626601,
            Some(0.0),
        ),
        p(
            4.159066229314921,
            -0.4282429401113905,
            0.447965183626601,
            None,
        ),
        p(
            -1.80912576397718,
            -4.02889193826399,
            0.43566522476710356,
            Some(0.43526231480370325),
        ),
        p(
            2.8060602239204053,
            -1.5116993460480737,
            1.20670220204929,
            None,
        ),
    ];
    let past = low_alpha_run(
        &default_case,
        100.0,
        limits(0.05034864365729246),
        Config::default(),
    );
    assert!(
        past > GOAL_OVERSHOOT,
        "default rules: {past} m past the goal"
    );
    let printed_case = [
        p(0.0, 0.0, 0.0, None),
        p(0.0, 0.0, 0.0, None),
        p(0.0, 0.0, 1.9788613155927253, Some(0.0)),
        p(0.0, 0.0, 1.9788613155927253, Some(0.09112998584583287)),
        p(
            -1.80912576397718,
            -4.02889193826399,
            0.43566522476710356,
            None,
        ),
        p(
            2.8060602239204053,
            -1.5116993460480737,
            1.20670220204929,
            None,
        ),
    ];
    let past = low_alpha_run(&printed_case, 100.0, limits(1.0), Config::paper());
    assert!(
        past > GOAL_OVERSHOOT,
        "printed rules: {past} m past the goal"
    );
}
