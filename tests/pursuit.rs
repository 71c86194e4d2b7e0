//! The pure-pursuit follower and the side-by-side comparison (proofs/pursuit.md): the command is
//! 2·y_L/d² times the cruise speed towards the look-ahead point, the look-ahead stops at cusps and
//! the cart reverses after them, arrival is latched within the goal tolerance, the limits hold,
//! bad input is refused with its index, and the README's table is what `pursuit::compare`
//! computes now.
#![cfg(all(feature = "route", feature = "sim"))]

mod common;

use core::f64::consts::PI;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::pursuit::compare::{self, Figures};
use sordalen::pursuit::{
    GOAL_TOLERANCE, LOOKAHEAD, MIN_CARROT_DISTANCE_SQ, PurePursuit, PursuitError,
};
use sordalen::sim::{self, Settings};
use sordalen::{Controller, Limits, Phase, Pose, wrap_angle};

use common::user_loop::UserLoop;

/// Pointwise cases (a step takes microseconds).
const POINT_CASES: u32 = 512;

/// Closed-loop cases (a run takes milliseconds).
const LOOP_CASES: u32 = 32;

/// The curvature of the command against the closed form 2·y_L/L², relative: the carrot is found
/// by solving a quadratic on the polyline's segment, whose rounding is a few ulps of the
/// coordinates (≤ 10 m here) over L.
const CURVATURE_RTOL: f64 = 1e-12;

/// The polyline of `n` + 1 points every `spacing` along the x axis from 0.
fn x_axis(n: usize, spacing: f64) -> Vec<(f64, f64)> {
    (0..=n).map(|i| (spacing * i as f64, 0.0)).collect()
}

/// The carrot of a step, from its distance `a` and bearing `alpha` in the cart's frame.
fn carrot_of(q: &Pose<f64>, a: f64, alpha: f64) -> (f64, f64) {
    let phi = q.theta + alpha;
    (q.x + a * phi.cos(), q.y + a * phi.sin())
}

/// Checks proofs/pursuit.md §1: on a straight polyline the command is v = ±cruise (forwards when
/// the carrot is ahead) and ω = κ·v with κ = 2·y_L/L², the carrot on the line at the distance L
/// from the cart, x_c = x + √(L² − y²), for every pose within L of the line.
#[test]
fn the_command_steers_on_the_circle_through_the_carrot() {
    common::runner(common::cases(POINT_CASES), file!())
        .run(
            &(
                0.0..1.4_f64,
                -0.59..0.59_f64,
                -PI..PI,
                0.005..0.1_f64,
                0.1..2.0_f64,
            ),
            |(x, y, theta, spacing, cruise)| {
                let points = x_axis((10.0 / spacing) as usize, spacing);
                let mut pursuit = PurePursuit::new(&points, cruise).expect("a valid polyline");
                let q = Pose::new(x, y, theta);
                let step = pursuit.step(0.0, &q);
                let xc = x + (LOOKAHEAD * LOOKAHEAD - y * y).sqrt();
                let (s, c) = theta.sin_cos();
                let (x_l, y_l) = (c * (xc - x) + s * (0.0 - y), -s * (xc - x) + c * (0.0 - y));
                let kappa = 2.0 * y_l / (LOOKAHEAD * LOOKAHEAD);
                let v = if x_l >= 0.0 { cruise } else { -cruise };
                prop_assert_eq!(step.command.v, v);
                let err = (step.command.omega - kappa * v).abs();
                prop_assert!(
                    err <= CURVATURE_RTOL * (kappa * v).abs().max(cruise / LOOKAHEAD),
                    "ω = {} against κ·v = {}",
                    step.command.omega,
                    kappa * v
                );
                prop_assert!((step.a - LOOKAHEAD).abs() <= 1e-12);
                Ok(())
            },
        )
        .unwrap();
}

/// Checks proofs/pursuit.md §1: within √`MIN_CARROT_DISTANCE_SQ` of the carrot the curvature is 0
/// (RPP's rule): at the end of a path whose last point is 2 cm ahead and 1 cm aside, ω = 0 (with
/// a goal tolerance of 1 cm, so that the cart has not arrived).
#[test]
fn a_carrot_closer_than_the_minimum_distance_gives_no_turn() {
    let points = [(0.0, 0.0), (1.0, 0.0), (1.02, 0.01)];
    let mut pursuit = PurePursuit::new(&points, 0.5)
        .and_then(|p| p.with_goal_tolerance(0.01))
        .unwrap();
    let q = Pose::new(1.0, 0.0, 0.0);
    let step = pursuit.step(0.0, &q);
    assert!(step.a * step.a <= MIN_CARROT_DISTANCE_SQ);
    assert_eq!((step.command.v, step.command.omega), (0.5, 0.0));
}

/// A path forwards along x to `cusp`, then back to `end` < `cusp`, offset `lateral` on the way
/// back, a point every `spacing`.
fn back_and_forth(cusp: f64, end: f64, lateral: f64, spacing: f64) -> Vec<(f64, f64)> {
    let out = (cusp / spacing) as usize;
    let back = ((cusp - end) / spacing) as usize;
    let mut points: Vec<(f64, f64)> = (0..=out).map(|i| (spacing * i as f64, 0.0)).collect();
    let last = points[points.len() - 1];
    points.extend((1..=back).map(|i| {
        let s = i as f64 / back as f64;
        (last.0 - (last.0 - end) * s, lateral * s)
    }));
    points
}

/// Checks proofs/pursuit.md §2: the look-ahead never passes the next cusp (every carrot of the
/// first run is a point of the first run: x ≤ the cusp's), the follower goes on to the second run
/// once (a `Reached` switch to index 2), drives backwards there (v < 0 at every step of the second
/// run before arrival, the cart still facing +x), and arrives, at 50 Hz.
#[test]
fn the_look_ahead_stops_at_the_cusp_and_the_cart_reverses_after_it() {
    common::runner(common::cases(LOOP_CASES), file!())
        .run(
            &(
                1.0..4.0_f64,
                0.3..0.9_f64,
                -0.3..0.3_f64,
                0.01..0.1_f64,
                0.2..1.0_f64,
            ),
            |(cusp, back, lateral, spacing, cruise)| {
                let points = back_and_forth(cusp, cusp - back * cusp, lateral, spacing);
                let mut pursuit = PurePursuit::new(&points, cruise).unwrap();
                prop_assert_eq!(pursuit.cusps().len(), 1);
                let cusp_x = pursuit.points()[pursuit.cusps()[0]].0;
                let start = pursuit.start();
                let h = 0.02;
                let mut switches = 0;
                let mut arrived = None;
                for s in UserLoop::new(&mut pursuit, start, h).take(100_000) {
                    if s.step.switch.is_some() {
                        switches += 1;
                        prop_assert_eq!(s.step.index, 2);
                    }
                    if s.step.phase == Phase::Arrived {
                        arrived = Some(s);
                        break;
                    }
                    if s.step.index == 1 {
                        let c = carrot_of(&s.measured, s.step.a, s.step.alpha);
                        prop_assert!(c.0 <= cusp_x + 1e-12, "carrot {c:?} past the cusp {cusp_x}");
                    } else {
                        prop_assert!(
                            s.step.command.v < 0.0,
                            "v = {} on the reversed run",
                            s.step.command.v
                        );
                    }
                }
                prop_assert_eq!(switches, 1);
                let s = arrived.ok_or_else(|| TestCaseError::fail("did not arrive"))?;
                let goal = points[points.len() - 1];
                prop_assert!((s.pose.x - goal.0).hypot(s.pose.y - goal.1) <= GOAL_TOLERANCE);
                Ok(())
            },
        )
        .unwrap();
}

/// A smooth polyline: `turns` arcs of radius `r` and alternating side, each `angle` long, every
/// `spacing`.
fn s_curve(r: f64, angle: f64, turns: usize, spacing: f64) -> Vec<(f64, f64)> {
    let poses = compare::driven(
        Pose::new(0.0, 0.0, 0.0),
        &(0..turns)
            .map(|i| (1.0, if i % 2 == 0 { 1.0 / r } else { -1.0 / r }, r * angle))
            .collect::<Vec<_>>(),
        spacing,
        0.0,
        0,
    );
    poses.iter().map(|p| (p.x, p.y)).collect()
}

/// Checks proofs/pursuit.md §3: the follower arrives at the first step within `GOAL_TOLERANCE`
/// of the goal on the last run, and from then on every command is exactly zero and it stays
/// arrived, for 20 s past arrival and after the cart is pushed 1 m away.
#[test]
fn arrival_is_latched_within_the_goal_tolerance() {
    common::runner(common::cases(LOOP_CASES), file!())
        .run(
            &(
                1.0..3.0_f64,
                0.3..1.5_f64,
                1usize..4,
                0.01..0.1_f64,
                0.2..1.0_f64,
            ),
            |(r, angle, turns, spacing, cruise)| {
                let points = s_curve(r, angle, turns, spacing);
                let goal = points[points.len() - 1];
                let mut pursuit = PurePursuit::new(&points, cruise).unwrap();
                let start = pursuit.start();
                let h = 0.02;
                let mut lp = UserLoop::new(&mut pursuit, start, h);
                let mut first = None;
                for s in lp.by_ref().take(200_000) {
                    let d = (s.pose.x - goal.0).hypot(s.pose.y - goal.1);
                    if s.arrived {
                        prop_assert!(d <= GOAL_TOLERANCE);
                        first = Some(s);
                        break;
                    }
                    prop_assert!(
                        d > GOAL_TOLERANCE,
                        "within the tolerance ({d}) but not arrived"
                    );
                }
                let s = first.ok_or_else(|| TestCaseError::fail("did not arrive"))?;
                prop_assert_eq!(s.step.command.v, 0.0);
                prop_assert_eq!(s.step.command.omega, 0.0);
                for s in lp.by_ref().take((20.0 / h) as usize) {
                    prop_assert!(s.arrived && s.step.phase == Phase::Arrived);
                    prop_assert_eq!((s.step.command.v, s.step.command.omega), (0.0, 0.0));
                }
                let t = lp.t_next();
                let pushed = Pose::new(goal.0 + 1.0, goal.1, 0.0);
                let step = pursuit.step(t, &pushed);
                prop_assert_eq!((step.command.v, step.command.omega), (0.0, 0.0));
                prop_assert!(pursuit.arrived());
                Ok(())
            },
        )
        .unwrap();
}

/// The limits' rounding: the limits layer's commands are within them to the clamp, exactly for
/// the velocity limits, and the acceleration limits to a few ulps of the products a_max·h
/// (proofs/limits.md §3).
const ACCEL_RTOL: f64 = 1e-12;

/// Checks proofs/pursuit.md §4: under `Limits` (v_max, ω_max, a_max, α_max) every command of a
/// 50 Hz run is within v_max and ω_max, and within a_max·h and α_max·h of the previous one (of
/// rest at the first), through the cusp of a back-and-forth path and arrival.
#[test]
fn every_command_keeps_the_limits() {
    common::runner(common::cases(LOOP_CASES), file!())
        .run(
            &(
                1.0..3.0_f64,
                -0.3..0.3_f64,
                0.2..1.0_f64,
                0.1..1.0_f64,
                0.3..3.0_f64,
                0.2..2.0_f64,
                1.0..10.0_f64,
            ),
            |(cusp, lateral, cruise, v_max, omega_max, a_max, alpha_max)| {
                let points = back_and_forth(cusp, 0.4 * cusp, lateral, 0.05);
                let limits = Limits::none()
                    .with_v_max(v_max)
                    .and_then(|l| l.with_omega_max(omega_max))
                    .and_then(|l| l.with_accel_max(a_max))
                    .and_then(|l| l.with_alpha_max(alpha_max))
                    .unwrap();
                let mut pursuit = PurePursuit::new(&points, cruise)
                    .unwrap()
                    .with_limits(limits);
                let start = pursuit.start();
                let h = 0.02;
                let mut prev = (0.0, 0.0);
                let mut arrived = false;
                for s in UserLoop::new(&mut pursuit, start, h).take(60_000) {
                    let u = s.step.command;
                    prop_assert!(u.v.abs() <= v_max && u.omega.abs() <= omega_max);
                    prop_assert!((u.v - prev.0).abs() <= a_max * h * (1.0 + ACCEL_RTOL));
                    prop_assert!((u.omega - prev.1).abs() <= alpha_max * h * (1.0 + ACCEL_RTOL));
                    prev = (u.v, u.omega);
                    if s.arrived && u.v == 0.0 && u.omega == 0.0 {
                        arrived = true;
                        break;
                    }
                }
                prop_assert!(arrived, "did not arrive and stop");
                Ok(())
            },
        )
        .unwrap();
}

/// Checks proofs/pursuit.md §5: a non-finite coordinate is refused with its index, fewer than two
/// distinct points and bad settings are refused, and consecutive duplicates count once.
#[test]
fn bad_input_is_refused_with_its_index() {
    let points = [(0.0, 0.0), (1.0, 0.0), (f64::NAN, 1.0)];
    assert_eq!(
        PurePursuit::new(&points, 0.5),
        Err(PursuitError::NotFinite { index: 2 })
    );
    assert_eq!(
        PurePursuit::new(&[(1.0, 2.0), (1.0, 2.0)], 0.5),
        Err(PursuitError::TooFewPoints)
    );
    assert_eq!(PurePursuit::new(&[], 0.5), Err(PursuitError::TooFewPoints));
    assert!(matches!(
        PurePursuit::new(&[(0.0, 0.0), (1.0, 0.0)], 0.0),
        Err(PursuitError::OutOfRange(e)) if e.field == "cruise"
    ));
    let ok = PurePursuit::new(&[(0.0, 0.0), (1.0, 0.0)], 0.5).unwrap();
    let field = |r: Result<PurePursuit, PursuitError>| match r {
        Err(PursuitError::OutOfRange(e)) => e.field,
        other => panic!("not refused: {other:?}"),
    };
    assert_eq!(field(ok.clone().with_lookahead(f64::INFINITY)), "lookahead");
    assert_eq!(
        field(ok.clone().with_goal_tolerance(-1.0)),
        "goal_tolerance"
    );
    assert_eq!(
        field(ok.clone().with_search_distance(f64::NAN)),
        "search_distance"
    );
    assert_eq!(
        field(PurePursuit::new(&[(0.0, 0.0), (1.0, 0.0)], f64::NAN)),
        "cruise"
    );
    let dup = PurePursuit::new(&[(0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (1.0, 0.0)], 0.5).unwrap();
    assert_eq!(dup.points(), &[(0.0, 0.0), (1.0, 0.0)]);
    assert!(dup.cusps().is_empty());
}

/// Checks proofs/pursuit.md §7: the figures are what they say: on a hand-made run along y = 0.1
/// beside the x axis, then arriving at (2, 0) with heading 0.3, the max and RMS deviation are
/// 0.1, the time to the goal the arrival time, the final errors the final pose's.
#[test]
fn the_figures_measure_the_run_against_the_input_polyline() {
    let polyline = x_axis(20, 0.1);
    let pursuit = PurePursuit::new(&polyline, 0.5).unwrap();
    let mut run = sim::run(
        pursuit,
        Pose::new(0.0, 0.1, 0.0),
        &Settings::sampled(0.02).for_duration(1.0),
    )
    .unwrap();
    for s in &mut run.samples {
        s.pose = Pose::new(2.0 * s.t, 0.1, 0.0);
    }
    let last = run.samples.len() - 1;
    run.samples[last].pose = Pose::new(2.0, 0.0, 0.3);
    run.arrival_time = Some(1.0);
    let f: Figures = compare::figures(&run, &polyline, Pose::new(2.0, 0.0, 0.0));
    let n = run.samples.len() as f64;
    assert!((f.max_deviation - 0.1).abs() < 1e-15);
    assert!((f.rms_deviation - (0.01 * (n - 1.0) / n).sqrt()).abs() < 1e-15);
    assert_eq!(f.time_to_goal, Some(1.0));
    assert_eq!(f.position_error, 0.0);
    assert!((f.heading_error - wrap_angle(0.3_f64).abs()).abs() < 1e-15);
}

/// Plain pursuit's corner cut on the first run of the three-point turn, at least \[m\]
/// (measured here: 4.74e-2 m).
const CORNER_CUT: f64 = 0.045;

/// Its overshoot at a cusp under a_max = 1 m/s², at least \[m\] (measured here: 0.129 m; v²/(2a_max)
/// = 0.125 m at 0.5 m/s).
const CUSP_OVERSHOOT: f64 = 0.12;

/// Checks proofs/pursuit.md §6 (Not claimed N1): plain pursuit has no deviation bound of the kind §6 states for
/// the sequencer: on the generated three-point turn of the comparison (an arc of radius 0.8 m,
/// two cusps, a pose every 2 cm), at 0.5 m/s and 50 Hz, it cuts the arc of its first run by more
/// than `CORNER_CUT` without limits, and under the comparison's limits overshoots a cusp by more
/// than `CUSP_OVERSHOOT`: both many times the 1 cm + 2 mm that §6 measures for the sequencer on
/// a fitted path.
#[test]
fn plain_pursuit_leaves_the_path_by_more_than_the_loop_bound() {
    let poses = compare::driven(
        Pose::new(0.0, 0.0, 0.0),
        &[
            (1.0, 0.0, 0.8),
            (1.0, 1.25, 0.8),
            (-1.0, -1.25, 0.6),
            (-1.0, 0.0, 0.3),
            (1.0, 0.0, 1.0),
        ],
        0.02,
        0.0,
        0,
    );
    let polyline: Vec<(f64, f64)> = poses.iter().map(|p| (p.x, p.y)).collect();
    let goal = poses[poses.len() - 1];
    let goal = Pose::new(goal.x, goal.y, 0.0);
    for (limits, first_run_only, least) in [
        (Limits::none(), true, CORNER_CUT),
        (compare::generated_limits(), false, CUSP_OVERSHOOT),
    ] {
        let pursuit = PurePursuit::new(&polyline, 0.5)
            .unwrap()
            .with_limits(limits);
        let start = pursuit.start();
        let mut run =
            sim::run(pursuit, start, &Settings::sampled(0.02).for_duration(60.0)).unwrap();
        assert!(run.arrival_time.is_some());
        if first_run_only {
            run.samples.retain(|s| s.index == 1);
        }
        let f = compare::figures(&run, &polyline, goal);
        eprintln!("{limits:?}: max deviation {:.4} m", f.max_deviation);
        assert!(f.max_deviation > least);
    }
}

/// The continuous run's arrival time against the sampled 1 kHz run's, at most \[s\]: two
/// periods (◇ measured here: at most 8.2e-4 s over 10 × 32 cases).
const CONTINUOUS_ARRIVAL_GAP: f64 = 2e-3;

/// The distance between their final positions beyond what the cart drives at the cruise speed
/// in `CONTINUOUS_ARRIVAL_GAP`, at most \[m\].
const CONTINUOUS_FINAL_GAP: f64 = 1e-4;

/// Checks proofs/pursuit.md §8: ◇ the continuous-time view integrated by the simulator's RK4
/// (1 ms steps, events located) follows the sampled loop at 1 kHz: over S-curves of 1 to 3 arcs
/// of radius 1–3 m, a point every 1–10 cm, cruise v 0.2–1 m/s, both arrive, within
/// `CONTINUOUS_ARRIVAL_GAP` of each other, and end within v·`CONTINUOUS_ARRIVAL_GAP` +
/// `CONTINUOUS_FINAL_GAP` of each other.
#[test]
fn the_continuous_view_follows_the_sampled_loop() {
    let worst = core::cell::Cell::new((0.0_f64, f64::NEG_INFINITY));
    common::runner(common::cases(LOOP_CASES), file!())
        .run(
            &(
                1.0..3.0_f64,
                0.3..1.5_f64,
                1usize..4,
                0.01..0.1_f64,
                0.2..1.0_f64,
            ),
            |(r, angle, turns, spacing, cruise)| {
                let points = s_curve(r, angle, turns, spacing);
                let pursuit = PurePursuit::new(&points, cruise).unwrap();
                let start = pursuit.start();
                let duration = 60.0 + 3.0 * r * angle * turns as f64 / cruise;
                let c = sim::run(
                    pursuit.clone(),
                    start,
                    &Settings::continuous(1e-3).for_duration(duration),
                )
                .unwrap();
                let s = sim::run(
                    pursuit,
                    start,
                    &Settings::sampled(1e-3).for_duration(duration),
                )
                .unwrap();
                let (Some(tc), Some(ts)) = (c.arrival_time, s.arrival_time) else {
                    return Err(TestCaseError::fail("did not arrive"));
                };
                let (qc, qs) = (c.final_pose(), s.final_pose());
                let gap = (qc.x - qs.x).hypot(qc.y - qs.y);
                let w = worst.get();
                let beyond = gap - cruise * CONTINUOUS_ARRIVAL_GAP;
                worst.set((w.0.max((tc - ts).abs()), w.1.max(beyond)));
                prop_assert!(
                    (tc - ts).abs() <= CONTINUOUS_ARRIVAL_GAP,
                    "arrival {tc} against {ts}"
                );
                prop_assert!(
                    beyond <= CONTINUOUS_FINAL_GAP,
                    "final positions {gap} m apart"
                );
                Ok(())
            },
        )
        .unwrap();
    let w = worst.get();
    eprintln!(
        "continuous against sampled: arrival {:.2e} s, final beyond v·gap {:.2e} m",
        w.0, w.1
    );
}

/// The header line of the README's comparison table, as `compare::table` prints it.
fn table_header() -> String {
    compare::table(&[])
        .lines()
        .next()
        .unwrap_or_default()
        .to_owned()
}

/// Checks proofs/pursuit.md §7: the README's table of the comparison is, line by line, what
/// `compare::table` prints for `compare::readme_cases` now (the shipped dense scenarios and the
/// generated cases).
#[test]
fn the_readme_table_is_what_the_comparison_computes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let cases = compare::readme_cases(root).expect("the README's cases");
    let comparisons: Vec<_> = cases
        .iter()
        .map(|c| compare::compare(c).expect("a comparison"))
        .collect();
    let computed = compare::table(&comparisons);
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let header = table_header();
    let start = readme.find(&header).unwrap_or_else(|| {
        panic!("README.md has no comparison table (header {header:?}); the table now:\n{computed}")
    });
    let shown: Vec<&str> = readme[start..]
        .lines()
        .take_while(|l| l.starts_with('|'))
        .collect();
    let computed_lines: Vec<&str> = computed.lines().collect();
    assert_eq!(shown, computed_lines, "the table now:\n{computed}");
}
