//! Arrival of the point law in a user's own loop (proofs/point-arrival.md), and runs far from the
//! origin (proofs/coordinates.md): the point law and the sequencer at UTM-like coordinates, in a
//! user's loop and in the simulator.

mod common;
use common::fixtures::shipped_text;
use common::user_loop::UserLoop;

use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use sordalen::law::arrival_floor;
use sordalen::scenario::Scenario;
use sordalen::sequencer::{Config, Phase};
use sordalen::sim::{local_origin, run_path, run_point};
use sordalen::{Command, Gains, Path, PointLaw, Pose, Sequencer, Waypoint, error_frame};

/// The goals of the point-law runs: the origin, two near it, and two UTM-like positions.
const GOALS: [(f64, f64, f64); 5] = [
    (0.0, 0.0, 0.0),
    (2.0, 1.0, FRAC_PI_2),
    (100.0, 50.0, 0.0),
    (512_345.6, 4_212_345.7, 1.0),
    (-3.0e6, 1.0e6, -2.5),
];

/// The requirement on the final error of the point law in a user's loop [m and rad].
const FINAL_ERROR_REQUIRED: f64 = 1e-6;
/// The requirement on the commands over the last 10 s of a 90 s run.
const LAST_COMMAND_REQUIRED: f64 = 1e-6;
/// The length of a run [s].
const RUN: f64 = 90.0;

/// The point law's command in a user's Euler loop at period `h` from `start` for `RUN` seconds:
/// the final pose and the largest |v| and |ω| over the last 10 s.
fn euler_loop(
    command: impl Fn(&Pose<f64>) -> Command<f64>,
    start: Pose<f64>,
    h: f64,
) -> (Pose<f64>, f64) {
    let mut q = start;
    let n = (RUN / h).round() as usize;
    let tail = n - (10.0 / h).round() as usize;
    let mut last = 0.0_f64;
    for k in 0..n {
        let u = command(&q);
        if k >= tail {
            last = last.max(u.v.abs()).max(u.omega.abs());
        }
        q = Pose::new(
            q.x + h * u.v * q.theta.cos(),
            q.y + h * u.v * q.theta.sin(),
            q.theta + h * u.omega,
        );
    }
    (q, last)
}

/// A start up to 2 m and 3 rad off `goal`.
fn start_near(goal: &Pose<f64>, r: f64, dir: f64, dth: f64) -> Pose<f64> {
    Pose::new(
        goal.x + r * dir.cos(),
        goal.y + r * dir.sin(),
        goal.theta + dth,
    )
}

/// Checks proofs/point-arrival.md §3: `PointLaw::command` in a user's own Euler loop at 1 kHz
/// and at 50 Hz, from starts up to 2 m and 3 rad off, ends within 1e-6 m and 1e-6 rad of goals
/// at the origin, at (2, 1), at (100, 50) and at two UTM-like positions, and commands below
/// 1e-6 over the last 10 s of a 90 s run (exactly zero, measured).
#[test]
fn point_law_arrives_and_stays_in_a_users_loop() {
    let gains = Gains::new(1.35, 4.6).expect("the gains of Fig. 4");
    let mut runner = TestRunner::new(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(24),
        source_file: Some(file!()),
        ..ProptestConfig::default()
    });
    let state = (
        0_usize..GOALS.len(),
        1e-3..=2.0_f64,
        -PI..=PI,
        -3.0..=3.0_f64,
    );
    runner
        .run(&state, |(g, r, dir, dth)| {
            let (x, y, th) = GOALS[g];
            let goal = Pose::new(x, y, th);
            let law = PointLaw::new(gains, goal);
            for h in [1e-3, 0.02] {
                let start = start_near(&goal, r, dir, dth);
                let (end, last) = euler_loop(|q| law.command(q), start, h);
                let e = error_frame(&end, &goal);
                prop_assert!(
                    e.x_e.hypot(e.y_e) <= FINAL_ERROR_REQUIRED
                        && e.theta_e.abs() <= FINAL_ERROR_REQUIRED,
                    "h = {h}: ends {e:?} off {goal:?}"
                );
                prop_assert!(last <= LAST_COMMAND_REQUIRED, "h = {h}: commands {last:e}");
                prop_assert!(last == 0.0, "h = {h}: not exactly zero");
            }
            Ok(())
        })
        .unwrap();
}

/// Checks proofs/ERRATA.md §D3: the raw law of eqs. (14)–(15) in the same loop
/// does not settle at the goal: at (2, 1) its heading drifts off by more than 0.1 rad (1.06 rad
/// measured) once the position error is rounding, and at a UTM-like goal the cart stops short
/// of 1e-7 m with its heading off; `PointLaw::command` ends within 1e-6 of both.
#[test]
fn raw_point_law_drifts_at_the_goal() {
    let gains = Gains::new(1.35, 4.6).expect("the gains of Fig. 4");
    for (goal, start) in [
        (Pose::new(2.0, 1.0, FRAC_PI_2), Pose::new(0.0, 0.0, 0.0)),
        (
            Pose::new(512_345.6, 4_212_345.7, 0.0),
            Pose::new(512_345.6 - 2.0, 4_212_345.7 - 1.0, 0.0),
        ),
    ] {
        let law = PointLaw::new(gains, goal);
        let (raw, _) = euler_loop(|q| law.raw_command(q), start, 1e-3);
        let e = error_frame(&raw, &goal);
        eprintln!("raw law at {goal:?}: ends {e:?}");
        assert!(
            e.theta_e.abs() > 0.1 || e.x_e.hypot(e.y_e) > 1e-7,
            "the raw law settled: {e:?}"
        );
        let (end, _) = euler_loop(|q| law.command(q), start, 1e-3);
        let e = error_frame(&end, &goal);
        assert!(e.x_e.hypot(e.y_e) <= 1e-6 && e.theta_e.abs() <= 1e-6);
    }
}

/// The scaled raw law of noise.md §7 against the raw law times ρ/(NEAR_RADII·r) in f64: three
/// roundings (the norm, the quotient, the product) and a hypot of up to 1 ulp, 4 ulps.
const SCALED_RAW_ULPS: f64 = 4.0;

/// Checks proofs/point-arrival.md §2: inside the arrival distance the command is v = 0 and
/// ω = −k·θ_e, exactly zero once |θ_e| ≤ the arrival heading; beyond NEAR_RADII arrival distances
/// it is the raw law, and between them the final approach of noise.md §7 (v = −γ·x_e, ω = −k·θ_e
/// near the axis, the raw law scaled by ρ/(NEAR_RADII·r) off it); and the arrival distance is √ε,
/// or the floor 2¹⁰·ε·max(|x_r|, |y_r|) where that is larger.
#[test]
fn point_law_stops_and_aligns_inside_its_tolerances() {
    proptest!(|(q_r in pose_in_box(), scale in 0.0..=7.0_f64, r in 0.0..=10.0_f64, dir in -PI..=PI, th in heading(), gains in gains())| {
        let q_r = Pose::new(q_r.x * 10f64.powf(scale), q_r.y * 10f64.powf(scale), q_r.theta);
        let law = PointLaw::new(gains, q_r);
        let d = law.arrival_distance();
        prop_assert_eq!(d, f64::EPSILON.sqrt().max(arrival_floor(&q_r)));
        let q = Pose::new(q_r.x + r * d * dir.cos(), q_r.y + r * d * dir.sin(), th);
        let e = error_frame(&q, &q_r);
        let u = law.command(&q);
        if e.x_e.hypot(e.y_e) <= d {
            prop_assert_eq!(u.v, 0.0);
            if e.theta_e.abs() <= law.arrival_heading() {
                prop_assert_eq!(u.omega, 0.0);
            } else {
                prop_assert_eq!(u.omega, -gains.k() * e.theta_e);
            }
        } else if e.x_e.hypot(e.y_e) > sordalen::law::NEAR_RADII * d {
            prop_assert_eq!(u, law.raw_command(&q));
        } else if e.y_e.abs() <= d || (e.y_e.abs() <= 2.0 * d && e.x_e.abs() > d) {
            prop_assert_eq!(u.v, -(gains.gamma() * e.x_e));
            prop_assert_eq!(u.omega, -(gains.k() * e.theta_e));
        } else {
            let s = e.x_e.hypot(e.y_e) / (sordalen::law::NEAR_RADII * d);
            let raw = law.raw_command(&q);
            // The scale's norm and quotient and the product are each rounded once.
            let close = |a: f64, b: f64| (a - b).abs() <= SCALED_RAW_ULPS * f64::EPSILON * b.abs();
            prop_assert!(close(u.v, raw.v * s) && close(u.omega, raw.omega * s), "{:?} vs {:?}·{}", u, raw, s);
        }
    });
}

/// Relative rounding of the entry speed bound of proofs/point-arrival.md §2: the scaled law's
/// |v| is a product of a few rounded factors (the scale, b1, a, γ), each within an ulp.
const ENTRY_ROUNDING: f64 = 8.0 * f64::EPSILON;

/// √(1 + π²/4), the bound on |b1| (proofs/circle-map.md §3).
fn b1_max() -> f64 {
    (1.0 + PI * PI / 4.0).sqrt()
}

/// Checks proofs/point-arrival.md §2: in a loop that holds each command for h with kh in
/// [0.01, 0.99] (`Pose::advance`), from a pose inside the arrival distance r of a reference up to
/// 1e8 m away, the position stays the same float, θ_e keeps its sign and never grows (no spin),
/// and once |θ_e| ≤ the arrival heading the command is exactly (0, 0) for ever after (checked for
/// 50 more samples); and entering the ball from just outside it (ρ ∈ (r, 1.001r]) v is the final
/// approach's −γx_e (|v| ≤ γρ) or the scaled law's, |v| ≤ γB(π/2)ρ²/(8r) to [`ENTRY_ROUNDING`].
#[test]
fn stop_and_align_holds_the_position_and_never_spins() {
    proptest!(|(q_r in pose_in_box(), scale in 0.0..=7.0_f64, u in 0.0..=1.0_f64, dir in -PI..=PI, th in heading(), gains in gains(), kh in 0.01..=0.99_f64, over in 1e-9..=1e-3_f64, dir2 in -PI..=PI, th2 in heading())| {
        let q_r = Pose::new(q_r.x * 10f64.powf(scale), q_r.y * 10f64.powf(scale), q_r.theta);
        let law = PointLaw::new(gains, q_r);
        let (r, tol) = (law.arrival_distance(), law.arrival_heading());
        let h = kh / gains.k();
        let start = Pose::new(q_r.x + u * r * dir.cos(), q_r.y + u * r * dir.sin(), th);
        if error_frame(&start, &q_r).x_e.hypot(error_frame(&start, &q_r).y_e) <= r {
            let mut previous = error_frame(&start, &q_r).theta_e;
            let mut aligned_for = 0;
            let steps = (40.0 / kh) as usize + 50;
            let mut point = law.controller();
            for s in UserLoop::new(&mut point, start, h).take(steps) {
                let (q, command, next) = (s.pose, s.step.command, s.next);
                prop_assert_eq!((next.x.to_bits(), next.y.to_bits()), (q.x.to_bits(), q.y.to_bits()));
                let theta_e = error_frame(&next, &q_r).theta_e;
                prop_assert!(theta_e.abs() <= previous.abs(), "|θ_e| grew from {previous:e} to {theta_e:e}");
                prop_assert!(theta_e == 0.0 || theta_e.signum() == previous.signum() || previous == 0.0,
                    "θ_e turned through zero: {previous:e} to {theta_e:e}");
                if previous.abs() <= tol {
                    prop_assert_eq!((command.v, command.omega), (0.0, 0.0));
                    prop_assert_eq!(next, q);
                    aligned_for += 1;
                }
                previous = theta_e;
            }
            prop_assert!(aligned_for >= 50, "aligned for only {aligned_for} samples");
        }
        // Entering the ball.
        let rho = r * (1.0 + over);
        let outside = Pose::new(q_r.x + rho * dir2.cos(), q_r.y + rho * dir2.sin(), th2);
        let e = error_frame(&outside, &q_r);
        let rho_e = e.x_e.hypot(e.y_e);
        if rho_e > r && rho_e <= sordalen::law::NEAR_RADII * r {
            let v = law.command(&outside).v;
            if e.y_e.abs() <= r || (e.y_e.abs() <= 2.0 * r && e.x_e.abs() > r) {
                prop_assert_eq!(v, -(gains.gamma() * e.x_e));
                prop_assert!(v.abs() <= gains.gamma() * rho_e);
            } else {
                let bound = gains.gamma() * b1_max() * FRAC_PI_2 * rho_e * rho_e
                    / (sordalen::law::NEAR_RADII * r);
                prop_assert!(v.abs() <= bound * (1.0 + ENTRY_ROUNDING), "|v| = {v:e} above {bound:e}");
            }
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Far from the origin.

/// The UTM-like offsets of the issue.
const OFFSETS: [(f64, f64); 2] = [(512_345.6, 4_212_345.7), (-3.0e6, 1.0e6)];

/// The requirement on the switch times of a translated run against the original [s].
const SWITCH_TIME_REQUIRED: f64 = 1e-5;

/// `p` moved by (dx, dy).
fn shift(p: &Pose<f64>, (dx, dy): (f64, f64)) -> Pose<f64> {
    Pose::new(p.x + dx, p.y + dy, p.theta)
}

/// The grid of the recorded poses at the offsets [m]: the simulator's local pose translated back
/// is rounded to ulp/2 ≤ ε·|coordinate| of the largest coordinate of [`OFFSETS`].
const OFFSET_GRID: f64 = 4_212_345.7 * f64::EPSILON;

/// `end` is within the arrival tolerances of `config` at `goal`, up to [`OFFSET_GRID`].
fn assert_arrived_within(
    end: &Pose<f64>,
    goal: &Pose<f64>,
    config: &Config<f64>,
    offset: (f64, f64),
) {
    let e = error_frame(end, goal);
    assert!(
        e.x_e.hypot(e.y_e) <= config.arrival_distance + OFFSET_GRID,
        "{offset:?}: {e:?}"
    );
    assert!(
        e.theta_e.abs() <= config.arrival_heading,
        "{offset:?}: {e:?}"
    );
}

/// The waypoints and the goal of `path` moved by `offset`.
fn moved(path: &Path<'_, f64>, offset: (f64, f64)) -> (Vec<Waypoint<f64>>, Pose<f64>) {
    let waypoints = path
        .waypoints()
        .iter()
        .map(|w| Waypoint {
            pose: shift(&w.pose, offset),
            ..*w
        })
        .collect();
    (waypoints, shift(&path.goal(), offset))
}

/// Checks proofs/coordinates.md §3: the corridor and the point scenario moved to UTM-like
/// coordinates run in the simulator as the originals do: the corridor's switches within 1e-5 s
/// of the original's, and both arrive with the final error within the original's arrival
/// tolerances (plus the grid of the recorded global pose).
#[test]
fn simulator_runs_far_from_the_origin_as_near_it() {
    let corridor = Scenario::from_toml(&shipped_text("corridor.toml")).expect("valid");
    let path = corridor.path().expect("a path");
    let seq = Sequencer::new(path, corridor.config()).expect("valid");
    let original = run_path(seq, corridor.start(), &corridor.settings()).expect("runs");
    let config = corridor.config();
    for offset in OFFSETS {
        let (moved, goal) = moved(&path, offset);
        let moved_path = Path::new(&moved, goal, corridor.gains()).expect("valid");
        assert_ne!(local_origin(&moved[0].pose), (0.0, 0.0));
        let seq = Sequencer::new(moved_path, config).expect("valid");
        let run =
            run_path(seq, shift(&corridor.start(), offset), &corridor.settings()).expect("runs");
        assert!(run.arrival_time.is_some(), "{offset:?}: no arrival");
        assert_eq!(run.switches.len(), original.switches.len());
        for (a, b) in run.switches.iter().zip(&original.switches) {
            assert!(
                (a.t - b.t).abs() <= SWITCH_TIME_REQUIRED,
                "{offset:?}: switch at {} vs {}",
                a.t,
                b.t
            );
        }
        assert_arrived_within(&run.final_pose(), &goal, &config, offset);
    }
    // The point scenario: arrival at the original's tolerances. (Its arrival time is not
    // compared: rounding the moved goal and start to the grid at the offset, ~1e-9 m, turns the
    // direction of the last 1.5e-8 m of approach, and with it the heading left to align.)
    let point = Scenario::from_toml(&shipped_text("point.toml")).expect("valid");
    for offset in OFFSETS {
        let goal = shift(&point.goal(), offset);
        let law = PointLaw::new(point.gains(), goal);
        let run = run_point(
            law.with_arrival(
                point.config().arrival_distance,
                point.config().arrival_heading,
            )
            .expect("valid arrival tolerances"),
            shift(&point.start(), offset),
            &point.settings(),
        )
        .expect("runs");
        assert!(run.arrival_time.is_some(), "{offset:?}: no arrival");
        assert_arrived_within(&run.final_pose(), &goal, &point.config(), offset);
    }
}

/// Checks proofs/coordinates.md §2: the corridor moved to UTM-like coordinates, in a user's own
/// loop at 1 kHz (the pose held in global coordinates), switches within 1e-5 s of the original
/// loop, arrives within the sequencer's arrival distance (at least the floor at the goal's
/// coordinates, and below 1e-6 m) and 1e-6 rad, and then commands exactly zero.
#[test]
fn sequencer_arrives_far_from_the_origin_in_a_users_loop() {
    let corridor = Scenario::from_toml(&shipped_text("corridor.toml")).expect("valid");
    let path = corridor.path().expect("a path");
    let run = |offset: (f64, f64)| {
        let (moved, goal) = moved(&path, offset);
        let p = Path::new(&moved, goal, corridor.gains()).expect("valid");
        let mut seq = Sequencer::new(p, Config::default()).expect("valid");
        let mut user = UserLoop::new(&mut seq, shift(&corridor.start(), offset), 1e-3);
        let (mut switches, mut arrived, mut after) = (Vec::new(), None, 0.0_f64);
        for s in user.by_ref().take(60_000) {
            let (t, step) = (s.t, s.step);
            if step.switch.is_some() {
                switches.push(t);
            }
            if step.phase == Phase::Arrived {
                arrived.get_or_insert(t);
                after = after
                    .max(step.command.v.abs())
                    .max(step.command.omega.abs());
            }
        }
        let e = error_frame(&user.pose(), &goal);
        (switches, arrived, after, e, seq.arrival_distance())
    };
    let (original, ..) = run((0.0, 0.0));
    for offset in OFFSETS {
        let (switches, arrived, after, e, distance) = run(offset);
        assert!(arrived.is_some(), "{offset:?}: no arrival");
        assert_eq!(after, 0.0);
        assert!(distance < 1e-6, "{offset:?}: arrival distance {distance}");
        let (_, goal) = moved(&path, offset);
        assert!(
            distance >= arrival_floor(&goal),
            "{offset:?}: arrival distance {distance} below the floor {}",
            arrival_floor(&goal)
        );
        assert!(
            e.x_e.hypot(e.y_e) <= distance && e.theta_e.abs() <= 1e-6,
            "{offset:?}: {e:?}"
        );
        assert_eq!(switches.len(), original.len());
        for (a, b) in switches.iter().zip(&original) {
            assert!(
                (a - b).abs() <= SWITCH_TIME_REQUIRED,
                "{offset:?}: {a} vs {b}"
            );
        }
    }
}

/// Checks proofs/coordinates.md §3: the simulator's local origin is p's position rounded to a
/// multiple of 2¹⁶ m, (0, 0) within 2¹⁵ m of the origin, and translating by it is exact for
/// coordinates within 2¹⁵ m of it.
#[test]
fn local_origin_translates_exactly() {
    proptest!(|(x in -1e7..=1e7_f64, y in -1e7..=1e7_f64, u in -32767.0..=32767.0_f64)| {
        let (ox, oy) = local_origin(&Pose::new(x, y, 0.0));
        prop_assert_eq!(ox % 65536.0, 0.0);
        prop_assert!((x - ox).abs() <= 32768.0 && (y - oy).abs() <= 32768.0);
        if x.abs() < 32768.0 {
            prop_assert_eq!(ox, 0.0);
        }
        // For a coordinate p within 2¹⁵ m of o, p − o is exact: the rounding error of the
        // difference (Knuth's two-sum) is zero.
        let p = ox + u;
        let s = p - ox;
        let b = s - p;
        prop_assert_eq!((p - (s - b)) + (-ox - b), 0.0);
    });
}

/// (s, e) with s = fl(a − b) and s + e = a − b exactly (Knuth's TwoSum on a + (−b)): the
/// difference is exact iff e = 0.
fn two_diff(a: f64, b: f64) -> (f64, f64) {
    let s = a - b;
    let bb = s - a;
    (s, (a - (s - bb)) + (-b - bb))
}

/// The condition of proofs/coordinates.md §1 for one coordinate, `c` of the pose and `r` of the
/// reference: one of them is 0, or they have the same sign and |r|/2 ≤ |c| ≤ 2|r| (Sterbenz).
fn sterbenz(c: f64, r: f64) -> bool {
    c == 0.0
        || r == 0.0
        || (c.signum() == r.signum() && 0.5 * r.abs() <= c.abs() && c.abs() <= 2.0 * r.abs())
}

/// A reference coordinate: 0, or ± 2^u with u uniform in [−30, 23.3] (up to 1.03e7 m).
fn reference_coordinate() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        9 => (any::<bool>(), -30.0..=23.3f64).prop_map(|(neg, u)| if neg { -u.exp2() } else { u.exp2() }),
    ]
}

/// A pose coordinate for the reference coordinate `r` that meets [`sterbenz`]: r times a factor
/// in [1/2, 2], the edges 1/2 and 2 exactly and next to them included (r/2 and 2r are floats,
/// and rounding r·f keeps it between them); within |r|/2 of r; in the same 2¹⁶ m cell as r (when
/// r is beyond the cells next to 0); or anything when r = 0.
fn pose_coordinate(r: f64) -> BoxedStrategy<f64> {
    if r == 0.0 {
        return (-1e7..=1e7f64).boxed();
    }
    let cell = (r / 65536.0).floor();
    let mut options: Vec<BoxedStrategy<f64>> = vec![
        (0.5..=2.0f64).prop_map(move |f| r * f).boxed(),
        prop_oneof![
            Just(0.5),
            Just(2.0),
            Just(0.5 + f64::EPSILON / 2.0),
            Just(2.0 - f64::EPSILON)
        ]
        .prop_map(move |f| r * f)
        .boxed(),
        (-0.5..=0.5f64).prop_map(move |f| r + f * r.abs()).boxed(),
    ];
    if cell >= 1.0 || cell <= -2.0 {
        options.push(
            (0.0..1.0f64)
                .prop_map(move |u| (cell + u) * 65536.0)
                .boxed(),
        );
    }
    proptest::strategy::Union::new(options).boxed()
}

/// A reference and a pose whose coordinates meet [`sterbenz`] pairwise, with any headings.
fn sterbenz_pair() -> impl Strategy<Value = (Pose<f64>, Pose<f64>)> {
    (
        reference_coordinate(),
        reference_coordinate(),
        heading(),
        heading(),
    )
        .prop_flat_map(|(x_r, y_r, th_r, th)| {
            (pose_coordinate(x_r), pose_coordinate(y_r))
                .prop_map(move |(x, y)| (Pose::new(x_r, y_r, th_r), Pose::new(x, y, th)))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(4096)))]
    /// Checks proofs/coordinates.md §1: for a pose and a reference whose coordinates meet the
    /// condition (one of them 0, or the same sign and |x_r|/2 ≤ |x| ≤ 2|x_r|, likewise for y),
    /// drawn up to 1e7 m from the origin and up to its edges (factors 1/2 and 2 exactly, within
    /// |x_r|/2, the same 2¹⁶ m cell), the differences q.x − x_r and q.y − y_r are exact (TwoSum
    /// leaves no error) and `error_frame(q, q_r)` is bit for bit the error frame of the exact
    /// offset about (0, 0, θ_r).
    #[test]
    fn error_frame_is_exact_where_sterbenz_applies((q_r, q) in sterbenz_pair()) {
        prop_assert!(sterbenz(q.x, q_r.x) && sterbenz(q.y, q_r.y), "the drawn pair meets the condition");
        let (dx, ex) = two_diff(q.x, q_r.x);
        let (dy, ey) = two_diff(q.y, q_r.y);
        prop_assert!(ex == 0.0 && ey == 0.0, "q.x − x_r rounded by {ex:e}, q.y − y_r by {ey:e}");
        let far = error_frame(&q, &q_r);
        let offset = error_frame(&Pose::new(dx, dy, q.theta), &Pose::new(0.0, 0.0, q_r.theta));
        prop_assert_eq!(far.x_e.to_bits(), offset.x_e.to_bits());
        prop_assert_eq!(far.y_e.to_bits(), offset.y_e.to_bits());
        prop_assert_eq!(far.theta_e.to_bits(), offset.theta_e.to_bits());
    }
}

/// Checks proofs/coordinates.md §1 (Not claimed N1): the withdrawn condition "every pose within
/// min(|x_r|, |y_r|) of q_r" does not make the differences exact: q_r = (4212345.7, 4212345.7, 0)
/// and q = (0.123, 4212345.7, 0) are 4212345.577 m apart, within min(|x_r|, |y_r|), but q.x is not
/// within a factor 2 of x_r, and q.x − x_r rounds (by 3.3e-10 m, below ulp(x_r)/2 = 4.7e-10 m).
#[test]
fn difference_far_from_the_reference_coordinate_rounds() {
    let q_r: Pose<f64> = Pose::new(4_212_345.7, 4_212_345.7, 0.0);
    let q: Pose<f64> = Pose::new(0.123, 4_212_345.7, 0.0);
    assert!((q.x - q_r.x).hypot(q.y - q_r.y) <= q_r.x.abs().min(q_r.y.abs()));
    assert!(!sterbenz(q.x, q_r.x) && sterbenz(q.y, q_r.y));
    let (dx, ex) = two_diff(q.x, q_r.x);
    assert_ne!(ex, 0.0, "q.x − x_r = {dx} is exact");
    assert!(
        ex.abs() > 3e-10 && ex.abs() <= 0.5 * 2f64.powi(-30),
        "rounded by {ex:e}"
    );
    let q_e = error_frame(&q, &q_r);
    assert_eq!(q_e.x_e, dx, "θ_r = 0: x_e is the rounded difference");
}

/// Checks proofs/point-arrival.md §2: the tolerances given to `PointLaw::with_arrival` must be
/// finite and > 0; zero, a negative value, an infinity or NaN is refused, naming the tolerance.
#[test]
fn arrival_tolerances_are_validated() {
    use sordalen::ArrivalError;
    let law = PointLaw::new(
        Gains::new(1.0, 1.0).expect("valid gains"),
        Pose::new(0.0, 0.0, 0.0),
    );
    for bad in [0.0, -1e-3, f64::INFINITY, f64::NAN] {
        assert!(
            matches!(
                law.with_arrival(bad, 1e-3),
                Err(ArrivalError::Distance { .. })
            ),
            "distance {bad}"
        );
        assert!(
            matches!(
                law.with_arrival(1e-3, bad),
                Err(ArrivalError::Heading { .. })
            ),
            "heading {bad}"
        );
    }
    let ok = law.with_arrival(1e-3, 2e-3).expect("valid tolerances");
    assert_eq!((ok.arrival_distance(), ok.arrival_heading()), (1e-3, 2e-3));
}

/// The arrival of a run moved far from the origin may differ from the original's by this
/// fraction of the original's arrival time (the requirement).
const ARRIVAL_RTOL_REQUIRED: f64 = 0.02;

/// `text`, a scenario file, with every `pose = [x, y, θ]` moved by `offset`.
fn moved_toml(text: &str, (dx, dy): (f64, f64)) -> String {
    text.lines()
        .map(|line| match line.trim_start().strip_prefix("pose = [") {
            Some(rest) => {
                let inner = &rest[..rest.find(']').expect("a closed pose")];
                let v: Vec<f64> = inner
                    .split(',')
                    .map(|c| c.trim().parse().expect("a number"))
                    .collect();
                format!("pose = [{:?}, {:?}, {:?}]", v[0] + dx, v[1] + dy, v[2])
            }
            None => line.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The shipped scenario `name` moved by `offset` in `mode` ("continuous" or "sampled", at the
/// file's step): `Scenario::run`, with its run-time bounds.
fn run_moved(name: &str, offset: (f64, f64), mode: &str) -> sordalen::sim::Outcome {
    let text = moved_toml(&shipped_text(name), offset)
        .replace("mode = \"continuous\"", &format!("mode = \"{mode}\""));
    Scenario::from_toml(&text)
        .expect("valid")
        .run()
        .unwrap_or_else(|e| panic!("{name} at {offset:?}, {mode}: {e}"))
}

/// The checks of [`shipped_scenarios_run_far_away_as_at_the_origin`] at `offset`: the corridor
/// and the point scenario moved by it, in both modes, pass `Scenario::run` (its bounds included),
/// switch at the original's waypoints within [`SWITCH_TIME_REQUIRED`] of the original's times and
/// arrive within [`ARRIVAL_RTOL_REQUIRED`] of the original's arrival time.
fn check_moved(offset: (f64, f64)) {
    for name in ["corridor.toml", "point.toml"] {
        for mode in ["continuous", "sampled"] {
            let original = run_moved(name, (0.0, 0.0), mode);
            let run = run_moved(name, offset, mode);
            assert_eq!(run.switches.len(), original.switches.len(), "{name} {mode}");
            for (a, b) in run.switches.iter().zip(&original.switches) {
                assert_eq!(a.to_index, b.to_index);
                assert!(
                    (a.t - b.t).abs() <= SWITCH_TIME_REQUIRED,
                    "{name} at {offset:?}, {mode}: switch at {} against {}",
                    a.t,
                    b.t
                );
            }
            let (t, t0) = (
                run.arrival_time.expect("arrives"),
                original.arrival_time.expect("arrives"),
            );
            let gap = run
                .switches
                .iter()
                .zip(&original.switches)
                .map(|(a, b)| (a.t - b.t).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{name} at {offset:?}, {mode}: arrival {t} against {t0}, switches within {gap:e} s"
            );
            assert!(
                (t - t0).abs() <= ARRIVAL_RTOL_REQUIRED * t0,
                "{name} at {offset:?}, {mode}: arrival at {t} against {t0}"
            );
        }
    }
}

/// Checks proofs/coordinates.md §3: the shipped corridor and point scenarios moved by
/// (512345.6, 4212345.7) and (−3e6, 1e6), in continuous time (which left the bounds at 28.3 s
/// and 11.45 s) and sampled (which arrived 13 % and 24 % late), run as at the origin: the same
/// switches within [`SWITCH_TIME_REQUIRED`], arrival within [`ARRIVAL_RTOL_REQUIRED`].
#[test]
fn shipped_scenarios_run_far_away_as_at_the_origin() {
    for offset in OFFSETS {
        check_moved(offset);
    }
}

/// A coordinate of magnitude in [1e6, 1e7] m, of either sign.
fn far_coordinate() -> impl Strategy<Value = f64> {
    (1e6..=1e7_f64, any::<bool>()).prop_map(|(x, negative)| if negative { -x } else { x })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(8)))]

    /// Checks proofs/coordinates.md §3: the checks of [`check_moved`] at offsets drawn with
    /// both coordinates of magnitude 1e6 to 1e7 m.
    #[test]
    fn scenarios_moved_far_run_as_at_the_origin(dx in far_coordinate(), dy in far_coordinate()) {
        check_moved((dx, dy));
    }

    /// Checks proofs/simulator.md §8: [`sordalen::scenario::alpha_grid_tol`] bounds what the
    /// rounding of a pose to the float grid at coordinates up to 1e7 m does to α about a
    /// point of attraction there: α of the rounded pose (x_r + dx, y_r + dy) against α of the
    /// exact offset (dx, dy) about (0, 0, θ_r), at distances 1e-8 to 1e-2 m.
    #[test]
    fn alpha_grid_tol_bounds_the_rounding_of_far_poses(
        xr in far_coordinate(),
        yr in far_coordinate(),
        theta_r in -PI..PI,
        log_rho in -8.0..-2.0_f64,
        dir in -PI..PI,
        theta in -PI..PI,
    ) {
        let rho = 10f64.powf(log_rho);
        let (dx, dy) = (rho * dir.cos(), rho * dir.sin());
        let exact = sordalen::circle::eval(&error_frame(
            &Pose::new(dx, dy, theta),
            &Pose::new(0.0, 0.0, theta_r),
        ));
        let q_r = Pose::new(xr, yr, theta_r);
        let q = Pose::new(xr + dx, yr + dy, theta);
        let e = error_frame(&q, &q_r);
        let rounded = sordalen::circle::eval(&e);
        let tol = sordalen::scenario::alpha_grid_tol(&q, e.x_e.hypot(e.y_e));
        let gap = sordalen::wrap_angle(rounded.alpha - exact.alpha).abs();
        prop_assert!(gap <= tol + 1e-12, "gap {gap:e} against {tol:e} at ρ = {rho:e}");
    }

    /// Checks proofs/coordinates.md §3: `sim::local_frame` anchored at a pose with a coordinate
    /// c of magnitude ≥ 2¹⁵ m, with inputs within |c|/2 of it, is c itself, and translating every
    /// input by it is exact; within 2¹⁵ m of the origin it is 0.
    #[test]
    fn local_frame_is_path_local_and_exact(
        x in -1e7..=1e7_f64,
        y in -1e7..=1e7_f64,
        offsets in proptest::collection::vec((-1.0..=1.0_f64, -1.0..=1.0_f64), 1..6),
    ) {
        let anchor = Pose::new(x, y, 0.0);
        let inputs: Vec<Pose<f64>> = offsets
            .iter()
            .map(|(u, w)| Pose::new(x + 0.5 * x.abs() * u, y + 0.5 * y.abs() * w, 0.0))
            .collect();
        let (ox, oy) = sordalen::sim::local_frame(&anchor, inputs.iter().copied());
        for (c, o) in [(x, ox), (y, oy)] {
            if c.abs() < 32768.0 {
                prop_assert_eq!(o, 0.0);
            } else {
                prop_assert_eq!(o, c);
            }
        }
        for p in &inputs {
            prop_assert_eq!(two_diff(p.x, ox).1, 0.0);
            prop_assert_eq!(two_diff(p.y, oy).1, 0.0);
        }
    }
}
