//! A speed limit that changes while running (proofs/limits.md §6–§11): set on the sequencer
//! between the steps of a user's own loop (the README's loop: step at t = k·h, hold the command
//! for h, advance the pose), it keeps the switches of the run without it (on the corridor, ◇ its
//! curve too), advances the clock by s·Δt, moves v by no more than the bound of §8 from one sample
//! to the next, and the run arrives. `PROPTEST_CASES` overrides the default case counts.

mod common;
use common::fixtures::{CORRIDOR_START, corridor_path};
use common::strategies::{NearStart, valid_moving_path_near_start, valid_path_near_start};

use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::limits::{Limits, LimitsError, SPEED_LIMIT_RAMP, SpeedLimit};
use sordalen::sequencer::Config;
use sordalen::{Command, Controller, Hybrid, Path, Pose, Sequencer, Step};

/// A runner of `default` cases (`PROPTEST_CASES` overrides) recording failures beside this file.
fn runner(default: u32) -> TestRunner {
    common::runner(default, file!())
}

/// One sample of a run: its time, the pose the step was given, what the step returned, the
/// sequencer's clock at the sample, and the speed limit's scale of the step.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    pose: Pose<f64>,
    step: Step<f64>,
    clock: f64,
    speed_scale: f64,
    /// The speed limit in force or being blended in after the step, and whether its blend was
    /// done.
    limit: SpeedLimit<f64>,
    blended: bool,
}

/// A run of the README's loop.
#[derive(Debug, Clone)]
struct Run {
    samples: Vec<Sample>,
    /// The index of the arriving sample.
    arrived: Option<usize>,
}

impl Run {
    /// The index I after each switch, in order.
    fn switches(&self) -> Vec<usize> {
        self.samples
            .iter()
            .filter(|s| s.step.switch.is_some())
            .map(|s| s.step.index)
            .collect()
    }

    /// The poses of the run.
    fn poses(&self) -> Vec<Pose<f64>> {
        self.samples.iter().map(|s| s.pose).collect()
    }
}

/// A change of the speed limit: set before the step at the first sample with t ≥ `at` \[s\].
type Change = (f64, SpeedLimit<f64>);

/// The README's loop over `seq` from `start` at the period `h`, `changes` applied before the step
/// at their times, until `extra` samples after arrival or `max` samples.
fn run(
    mut seq: Sequencer<'_, f64>,
    start: Pose<f64>,
    h: f64,
    changes: &[Change],
    max: usize,
) -> Run {
    let extra = (2.0 * SPEED_LIMIT_RAMP / h) as usize;
    let (mut q, mut next, mut samples, mut arrived) = (start, 0, Vec::new(), None);
    for k in 0..max {
        let t = k as f64 * h;
        while next < changes.len() && changes[next].0 <= t {
            seq.set_speed_limit(changes[next].1).expect("a valid limit");
            next += 1;
        }
        let clock = seq.clock(t);
        let step = seq.step(t, &q);
        let speed_scale = seq.speed_ramp().map_or(1.0, |r| r.last_scale());
        samples.push(Sample {
            t,
            pose: q,
            step,
            clock,
            speed_scale,
            limit: seq.speed_limit(),
            blended: seq.speed_ramp().is_none_or(|r| !r.ramping()),
        });
        q = q.advance(step.command, h);
        if arrived.is_none() && seq.arrived() {
            arrived = Some(k);
        }
        if arrived.is_some_and(|a| k >= a + extra) && next == changes.len() {
            break;
        }
    }
    Run { samples, arrived }
}

/// The largest distance from the poses `points` to the polygon through `curve` \[m\], by a grid
/// of cells of side `cell` over the segments' midpoints, searched ring by ring.
fn distance_to_polygon(curve: &[Pose<f64>], points: &[Pose<f64>], cell: f64) -> f64 {
    use std::collections::HashMap;
    let key = |x: f64| (x / cell).floor() as i64;
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut half_chord: f64 = 0.0;
    for (i, w) in curve.windows(2).enumerate() {
        let (mx, my) = (0.5 * (w[0].x + w[1].x), 0.5 * (w[0].y + w[1].y));
        grid.entry((key(mx), key(my))).or_default().push(i);
        half_chord = half_chord.max(0.5 * (w[1].x - w[0].x).hypot(w[1].y - w[0].y));
    }
    let segment = |i: usize, p: &Pose<f64>| {
        let (a, b) = (&curve[i], &curve[i + 1]);
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let l2 = dx * dx + dy * dy;
        let u = if l2 > 0.0 {
            (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a.x + u * dx - p.x).hypot(a.y + u * dy - p.y)
    };
    let mut worst: f64 = 0.0;
    for p in points {
        let (cx, cy) = (key(p.x), key(p.y));
        let mut best = f64::INFINITY;
        for r in 0i64..1_000_000 {
            if best <= (r as f64 - 1.0) * cell - half_chord {
                break;
            }
            for gx in cx - r..=cx + r {
                for gy in cy - r..=cy + r {
                    if (gx - cx).abs() != r && (gy - cy).abs() != r {
                        continue;
                    }
                    for &i in grid.get(&(gx, gy)).into_iter().flatten() {
                        best = best.min(segment(i, p));
                    }
                }
            }
        }
        worst = worst.max(best);
    }
    worst
}

/// The law's command of a sample, u/s (curvature kept, s > 0).
fn law_command(s: &Sample) -> Command<f64> {
    let scale = s.step.scale;
    Command {
        v: s.step.command.v / scale,
        omega: s.step.command.omega / scale,
    }
}

/// The rounding allowed on the no-jump bound of proofs/limits.md §8, in ulps of the law's |v| at
/// the two samples: the law's command is recovered as u/s (the applied command s·u, and its clamp
/// to v_max, are each within an ulp of the exact product, and the division adds one), the scale
/// of the blend and of the limits are formed in a few operations each; 16 ulps of the sum covers
/// every rounding of the bound's three terms.
const NO_JUMP_ULPS: f64 = 16.0;

/// The rounding allowed on an acceleration limit between two samples [m/s] (proofs/limits.md §3):
/// 4 ulps of the larger of |p| and a_max·h, as tests/limits.rs allows.
fn reach_rounding(previous: f64, reach: f64) -> f64 {
    4.0 * f64::EPSILON * previous.abs().max(reach)
}

/// The ulps of t by which the clock's step σ_{k+1} − σ_k may differ from s_k·(t_{k+1} − t_k)
/// (proofs/limits.md §7): σ = t − lag is rounded once, and the lag's increment (1 − s)·Δt once
/// more, each within an ulp of t.
const CLOCK_ULPS: f64 = 4.0;

/// Checks the no-jump bound of proofs/limits.md §8 at every pair of consecutive samples of `run`
/// under `limits`: under an acceleration limit |v_{k+1} − v_k| ≤ a_max·Δt (to
/// [`reach_rounding`]); otherwise |v_{k+1} − v_k| ≤ max(|ṽ_{k+1} − ṽ_k|, |v'_{k+1} − v'_k|) +
/// (Δt/`SPEED_LIMIT_RAMP`)·|v'_k|, with v' the law's speed and ṽ = s(u')·v' the speed of the
/// limits alone (to [`NO_JUMP_ULPS`]). Returns the largest share of the bound used.
fn check_no_jump(run: &Run, limits: &Limits<f64>) -> Result<f64, TestCaseError> {
    let mut worst: f64 = 0.0;
    for w in run.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let dt = b.t - a.t;
        let dv = (b.step.command.v - a.step.command.v).abs();
        let bound = if let Some(accel) = limits.accel_max() {
            let reach = accel * dt;
            reach + reach_rounding(a.step.command.v, reach)
        } else {
            let (ua, ub) = (law_command(a), law_command(b));
            let limited = |u: Command<f64>| limits.scale(u) * u.v;
            let own = (limited(ub) - limited(ua)).abs().max((ub.v - ua.v).abs());
            let ramp = dt / SPEED_LIMIT_RAMP * ua.v.abs();
            own + ramp + NO_JUMP_ULPS * f64::EPSILON * (ua.v.abs() + ub.v.abs())
        };
        prop_assert!(
            dv <= bound,
            "t = {}: |Δv| = {dv:e} over the bound {bound:e} ({:?} then {:?})",
            a.t,
            a.step,
            b.step
        );
        if bound > 0.0 {
            worst = worst.max(dv / bound);
        }
    }
    Ok(worst)
}

/// Checks the clock of proofs/limits.md §7 on `run`: σ_{k+1} − σ_k = s_k·(t_{k+1} − t_k) to
/// [`CLOCK_ULPS`] of t, with s_k the step's scale.
fn check_clock(run: &Run) -> Result<(), TestCaseError> {
    for w in run.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let expected = a.step.scale * (b.t - a.t);
        let slack = CLOCK_ULPS * f64::EPSILON * b.t.max(1.0);
        prop_assert!(
            (b.clock - a.clock - expected).abs() <= slack,
            "t = {}: the clock moved {} for s·Δt = {expected}",
            a.t,
            b.clock - a.clock
        );
    }
    Ok(())
}

/// The periods of the user's loops: 50 Hz and 1 kHz.
const PERIODS: [f64; 2] = [0.02, 1e-3];

/// The limits of the corridor's runs: none; |v| ≤ 0.3 m/s with |ω| ≤ 0.5 rad/s; and |v| ≤ 0.3
/// m/s with a_max = 0.5 m/s².
fn corridor_limits() -> [Limits<f64>; 3] {
    let velocity = Limits::none()
        .with_v_max(0.3)
        .and_then(|l| l.with_omega_max(0.5))
        .expect("valid limits");
    let accel = Limits::none()
        .with_v_max(0.3)
        .and_then(|l| l.with_accel_max(0.5))
        .expect("valid limits");
    [Limits::none(), velocity, accel]
}

/// The changes of the corridor's runs at shares of the unchanged run's arrival time `t_arrival`:
/// down to 0.1 m/s at 20 %, up to 0.25 m/s at 40 %, to half of every speed at 60 %, back to none
/// at 80 %.
fn corridor_changes(t_arrival: f64) -> [Change; 4] {
    [
        (0.2 * t_arrival, SpeedLimit::Absolute(0.1)),
        (0.4 * t_arrival, SpeedLimit::Absolute(0.25)),
        (0.6 * t_arrival, SpeedLimit::Fraction(0.5)),
        (0.8 * t_arrival, SpeedLimit::None),
    ]
}

/// The longest run of the corridor's loops [s].
const CORRIDOR_T_MAX: f64 = 400.0;

/// The corridor's twins in a user's loop from [`CORRIDOR_START`], for each period of [`PERIODS`]
/// and limits of [`corridor_limits`]: (limits, period, the run without a speed limit, the run
/// with [`corridor_changes`]).
fn corridor_twins() -> Vec<(Limits<f64>, f64, Run, Run)> {
    let mut out = Vec::new();
    for h in PERIODS {
        for limits in corridor_limits() {
            let seq = Sequencer::new(corridor_path(), Config::default())
                .expect("a valid configuration")
                .with_limits(limits);
            let max = (CORRIDOR_T_MAX / h) as usize;
            let free = run(seq, CORRIDOR_START, h, &[], max);
            let t_arrival = free.arrived.expect("the unchanged run arrives") as f64 * h;
            let changed = run(seq, CORRIDOR_START, h, &corridor_changes(t_arrival), max);
            out.push((limits, h, free, changed));
        }
    }
    out
}

/// A generated path and start with a period, optional limits and a schedule of changes.
#[derive(Debug, Clone)]
struct ChangeCase {
    near: NearStart,
    /// The loop's period [s].
    period: f64,
    /// v_max [m/s], and ω_max [rad/s] or a_max [m/s²], if limited.
    limits: Option<(f64, Option<f64>, Option<f64>)>,
    /// The speed of the limit set first, and of the one set second [m/s].
    down: f64,
    up: f64,
    /// The share of the third.
    fraction: f64,
    /// The times of the four changes, as shares of the unchanged run's arrival time.
    times: [f64; 4],
}

impl ChangeCase {
    fn limits(&self) -> Limits<f64> {
        self.limits.map_or(Limits::none(), |(v, omega, accel)| {
            let mut l = Limits::none().with_v_max(v).expect("valid limits");
            if let Some(w) = omega {
                l = l.with_omega_max(w).expect("valid limits");
            }
            if let Some(a) = accel {
                l = l.with_accel_max(a).expect("valid limits");
            }
            l
        })
    }

    /// The changes: down to `down`, up to `up`, to `fraction`, back to none.
    fn changes(&self, t_arrival: f64) -> [Change; 4] {
        let at = |i: usize| self.times[i] * t_arrival;
        [
            (at(0), SpeedLimit::Absolute(self.down)),
            (at(1), SpeedLimit::Absolute(self.up)),
            (at(2), SpeedLimit::Fraction(self.fraction)),
            (at(3), SpeedLimit::None),
        ]
    }
}

/// Speeds of the limits of the generated cases [m/s]: the first below most path speeds.
const DOWN_SPEED: std::ops::RangeInclusive<f64> = 0.05..=0.5;
/// Shares of the generated `Fraction` limits.
const SHARE: std::ops::RangeInclusive<f64> = 0.25..=1.0;

/// Generated cases on `paths`: a period of 50 Hz or 1 kHz; a third without limits, a third with
/// v_max in [0.2, 1] m/s and ω_max in [0.2, 3] rad/s, a third with v_max in [0.2, 1] m/s and
/// a_max in [0.2, 2] m/s²; a limit down to [`DOWN_SPEED`], up to between that and 1 m/s,
/// to a share in [`SHARE`], and back to none, at increasing times within the unchanged run.
fn change_case(paths: impl Strategy<Value = NearStart>) -> impl Strategy<Value = ChangeCase> {
    (
        paths,
        prop_oneof![Just(PERIODS[0]), Just(PERIODS[1])],
        prop_oneof![
            Just(None),
            (0.2..=1.0, 0.2..=3.0).prop_map(|(v, w)| Some((v, Some(w), None))),
            (0.2..=1.0, 0.2..=2.0).prop_map(|(v, a)| Some((v, None, Some(a)))),
        ],
        DOWN_SPEED,
        0.0..=1.0,
        SHARE,
        [0.0..=1.0, 0.0..=1.0, 0.0..=1.0, 0.0..=1.0],
    )
        .prop_map(|(near, period, limits, down, up, fraction, mut times)| {
            times.sort_by(f64::total_cmp);
            ChangeCase {
                near,
                period,
                limits,
                down,
                up: down + up * (1.0 - down),
                fraction,
                times,
            }
        })
}

/// The twins of a generated case: the run without a speed limit and the run with its changes,
/// or `None` if the unchanged run does not arrive within [`GENERATED_T_MAX`].
fn generated_twins(case: &ChangeCase) -> Option<(Run, Run)> {
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("a valid path");
    let seq = Sequencer::new(path, Config::default())
        .expect("a valid configuration")
        .with_limits(case.limits());
    let free = run(
        seq,
        case.near.start,
        case.period,
        &[],
        (GENERATED_T_MAX / case.period) as usize,
    );
    let t_arrival = free.arrived? as f64 * case.period;
    // The changed run is slower by at most the factor of its slowest limit, and by the ramps.
    let slowest = case.down.min(case.fraction).min(1.0);
    let t_max = t_arrival / slowest + 4.0 * SPEED_LIMIT_RAMP + GENERATED_T_MAX;
    let changed = run(
        seq,
        case.near.start,
        case.period,
        &case.changes(t_arrival),
        (t_max / case.period) as usize,
    );
    Some((free, changed))
}

/// The longest unchanged run of a generated case [s].
const GENERATED_T_MAX: f64 = 300.0;

/// Checks proofs/limits.md §6: a speed limit is `None`, `Absolute(c)` with c finite and > 0, or
/// `Fraction(p)` with p finite and in (0, 1]; any other value is an error that names the field,
/// never a panic, and leaves the sequencer as it was; the scales are 1, min(1, c/|v|) and p.
#[test]
fn bad_speed_limits_are_errors_and_change_nothing() {
    for c in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, -1.0] {
        let err = SpeedLimit::Absolute(c).validate().expect_err("rejected");
        assert!(
            matches!(err, LimitsError::OutOfRange { field: "speed_limit", value } if value.to_bits() == c.to_bits()),
            "Absolute({c}): {err:?}"
        );
    }
    let above_one = 1.0 + f64::EPSILON;
    for p in [f64::NAN, f64::INFINITY, 0.0, -0.0, -0.5, above_one, 1.5] {
        let err = SpeedLimit::Fraction(p).validate().expect_err("rejected");
        assert!(
            matches!(err, LimitsError::NotAShare { field: "speed_fraction", value } if value.to_bits() == p.to_bits()),
            "Fraction({p}): {err:?}"
        );
        assert!(err.to_string().contains("speed_fraction"), "{err}");
    }
    for ok in [
        SpeedLimit::None,
        SpeedLimit::Absolute(f64::MIN_POSITIVE),
        SpeedLimit::Absolute(1e300),
        SpeedLimit::Fraction(f64::MIN_POSITIVE),
        SpeedLimit::Fraction(1.0),
    ] {
        assert_eq!(ok.validate(), Ok(ok));
    }
    let u = Command {
        v: -0.8,
        omega: 0.3,
    };
    assert_eq!(SpeedLimit::None.scale(u), 1.0);
    assert_eq!(SpeedLimit::Absolute(0.2).scale(u), 0.2 / 0.8);
    assert_eq!(SpeedLimit::Absolute(0.9).scale(u), 1.0);
    assert_eq!(SpeedLimit::Fraction(0.3).scale(u), 0.3);
    let at_rest = Command { v: 0.0, omega: 0.3 };
    assert_eq!(SpeedLimit::Absolute(0.2).scale(at_rest), 1.0);

    // On a sequencer mid-run: a bad value changes nothing, bit for bit.
    let h = 0.02;
    let mut seq = Sequencer::new(corridor_path(), Config::default()).expect("valid");
    let mut q = CORRIDOR_START;
    for k in 0..200 {
        if k == 50 {
            seq.set_speed_limit(SpeedLimit::Absolute(0.2))
                .expect("valid");
        }
        q = q.advance(seq.step(k as f64 * h, &q).command, h);
    }
    let mut rejected = seq;
    for bad in [
        SpeedLimit::Absolute(f64::NAN),
        SpeedLimit::Absolute(-1.0),
        SpeedLimit::Fraction(2.0),
        SpeedLimit::Fraction(0.0),
    ] {
        assert!(rejected.set_speed_limit(bad).is_err());
    }
    assert_eq!(rejected, seq);
    assert_eq!(rejected.speed_limit(), SpeedLimit::Absolute(0.2));
    let (mut qa, mut qb) = (q, q);
    for k in 200..400 {
        let t = k as f64 * h;
        let (a, b) = (seq.step(t, &qa), rejected.step(t, &qb));
        assert_eq!(a, b);
        qa = qa.advance(a.command, h);
        qb = qb.advance(b.command, h);
    }
}

/// Commands, previous commands, periods, limits with an acceleration limit, and caps for
/// [`a_cap_keeps_the_curvature_where_the_limits_do`].
fn capped_case() -> impl Strategy<Value = (Command<f64>, Command<f64>, f64, Limits<f64>, f64)> {
    let command = (-2.0..=2.0, -5.0..=5.0).prop_map(|(v, omega)| Command { v, omega });
    let limits = (
        prop::option::of(0.05..=2.0),
        prop::option::of(0.1..=5.0),
        0.1..=5.0,
        prop::option::of(0.5..=20.0),
    )
        .prop_map(|(v_max, omega_max, accel, alpha)| {
            let mut l = Limits::none().with_accel_max(accel).expect("valid");
            if let Some(v) = v_max {
                l = l.with_v_max(v).expect("valid");
            }
            if let Some(w) = omega_max {
                l = l.with_omega_max(w).expect("valid");
            }
            if let Some(a) = alpha {
                l = l.with_alpha_max(a).expect("valid");
            }
            l
        });
    (
        command.clone(),
        command,
        1e-3..=2e-2,
        limits,
        prop_oneof![Just(1.0), 1e-3..=1.0],
    )
}

/// The share of a scale by which [`a_cap_keeps_the_curvature_where_the_limits_do`] lowers a scale
/// held above the cap to find it out of reach: far above the rounding of the reach's ends (a few
/// ulps), far below the scales themselves.
const BELOW_REACH: f64 = 1e-9;

/// Checks proofs/limits.md §7: under acceleration limits the capped command
/// (`Limits::apply_capped`) keeps the curvature at exactly the commands at which
/// `Limits::apply` keeps it; where kept its scale is min(cap, the uncapped scale), or, where that
/// is out of reach, a scale above the cap below which (by `BELOW_REACH`) nothing on the ray is
/// within reach; a cap of 1 is `Limits::apply` bit for bit; without acceleration limits the
/// scale is min(s(u), cap).
#[test]
fn a_cap_keeps_the_curvature_where_the_limits_do() {
    runner(2048)
        .run(&capped_case(), |(desired, previous, h, limits, cap)| {
            // The previous command within the velocity limits, as every applied one is.
            let previous = limits.limit_velocity(previous).command;
            let plain = limits.apply(desired, previous, h);
            let capped = limits.apply_capped(desired, previous, h, cap);
            prop_assert_eq!(limits.apply_capped(desired, previous, h, 1.0), plain);
            prop_assert_eq!(capped.curvature_kept, plain.curvature_kept);
            let reach_v = limits.accel_max().map(|a| a * h);
            let reach_w = limits.alpha_max().map(|a| a * h);
            let within = |s: f64| {
                let ok = |d: f64, p: f64, r: Option<f64>| {
                    r.is_none_or(|r| (s * d - p).abs() <= r + reach_rounding(p, r))
                };
                ok(desired.v, previous.v, reach_v) && ok(desired.omega, previous.omega, reach_w)
            };
            if capped.curvature_kept {
                let nearest = cap.min(plain.scale);
                if capped.scale != nearest {
                    prop_assert!(capped.scale > cap, "{capped:?} against cap {cap}");
                    prop_assert!(within(capped.scale), "{capped:?} out of reach");
                    prop_assert!(
                        !within(capped.scale * (1.0 - BELOW_REACH)),
                        "{capped:?}: a slower command is within reach"
                    );
                }
            }
            let free = Limits::none()
                .with_v_max(2.0)
                .and_then(|l| l.with_omega_max(1.0))
                .expect("valid");
            prop_assert_eq!(
                free.apply_capped(desired, previous, h, cap).scale,
                free.scale(desired).min(cap)
            );
            Ok(())
        })
        .unwrap();
}

/// Checks proofs/limits.md §7: on the corridor in a user's loop at 50 Hz and 1 kHz, without limits,
/// with |v| ≤ 0.3 m/s and |ω| ≤ 0.5 rad/s, and with |v| ≤ 0.3 m/s and a_max = 0.5 m/s², a speed limit that goes down, up, to a share and
/// back to none mid-run ([`corridor_changes`]) leaves the switches those of the run without it,
/// to the same waypoints in the same order, and the clock advances by s·Δt at every sample; both
/// runs arrive (§9).
#[test]
fn corridor_changes_keep_the_switches_and_the_clock() {
    for (limits, h, free, changed) in corridor_twins() {
        assert_eq!(free.switches(), vec![2, 3, 4, 5, 6]);
        assert_eq!(changed.switches(), free.switches(), "h = {h}, {limits:?}");
        check_clock(&changed).expect("the clock");
        check_clock(&free).expect("the clock");
        assert!(changed.arrived.is_some(), "h = {h}, {limits:?}: no arrival");
        println!(
            "h = {h}, a_max {:?}: arrives at {:.2} s, unchanged {:.2} s",
            limits.accel_max(),
            changed.arrived.unwrap_or(0) as f64 * h,
            free.arrived.unwrap_or(0) as f64 * h
        );
    }
}

/// The rounding allowed on |v| ≤ c once an `Absolute(c)` limit is blended in, in ulps of c: the
/// scale c/|v'| and the product by v' are each rounded once.
const CAP_ULPS: f64 = 2.0;

/// Checks the cap of proofs/limits.md §8 on `run` without acceleration limits: at every sample
/// whose step had `Absolute(c)` in force with its blend done, |v| ≤ c (to [`CAP_ULPS`]).
fn check_cap(run: &Run) -> Result<(), TestCaseError> {
    for s in &run.samples {
        if let (SpeedLimit::Absolute(c), true) = (s.limit, s.blended) {
            prop_assert!(
                s.step.command.v.abs() <= c * (1.0 + CAP_ULPS * f64::EPSILON),
                "t = {}: |v| = {} above {c}",
                s.t,
                s.step.command.v.abs()
            );
        }
    }
    Ok(())
}

/// Checks proofs/limits.md §8: on the corridor runs of
/// [`corridor_changes_keep_the_switches_and_the_clock`] v never jumps: at every sample
/// |v_{k+1} − v_k| is within the bound of §8 ([`check_no_jump`]: the law's own change through
/// the limits plus (h/`SPEED_LIMIT_RAMP`)·|v'_k|, or a_max·h under the acceleration limit), and
/// without acceleration limits |v| ≤ c wherever `Absolute(c)` is in force with its blend done.
#[test]
fn corridor_changes_do_not_jump() {
    for (limits, h, free, changed) in corridor_twins() {
        let share = check_no_jump(&changed, &limits).expect("no jump");
        check_no_jump(&free, &limits).expect("no jump");
        if limits.accel_max().is_none() {
            check_cap(&changed).expect("within the cap");
        }
        let largest = changed
            .samples
            .windows(2)
            .map(|w| (w[1].step.command.v - w[0].step.command.v).abs())
            .fold(0.0, f64::max);
        println!("h = {h}: largest |Δv| {largest:.2e} m/s, {share:.3} of the bound");
    }
}

/// ◇ How far a corridor run whose speed limit changes may lie from the curve of the run without
/// it, per second of the period [m/s]: at most `CURVE_GAP_RATE`·h (proofs/limits.md §11). Both are
/// sampled loops of the same law, one at the periods s_k·h ≤ h, each within the sampled loop's own
/// O(h) error of the continuous curve. Measured worst on the corridor's six runs: 0.125 of it
/// (6.3e-5 m at 1 kHz without limits). Not claimed on generated paths (N3, N4), whose tests
/// print the gap as a share of it.
const CURVE_GAP_RATE: f64 = 0.5;

/// Checks proofs/limits.md §11 (◇ measured on the corridor at 50 Hz and 1 kHz, without limits, with
/// |v| ≤ 0.3 m/s and |ω| ≤ 0.5 rad/s, and with |v| ≤ 0.3 m/s and a_max = 0.5 m/s²): the run with [`corridor_changes`] lies within
/// [`CURVE_GAP_RATE`]·h of the polygon through the run without them.
#[test]
fn corridor_changes_stay_near_the_unchanged_curve() {
    for (limits, h, free, changed) in corridor_twins() {
        let gap = distance_to_polygon(&free.poses(), &changed.poses(), 0.01);
        println!(
            "h = {h}, a_max {:?}: {gap:.2e} m from the unchanged curve ({:.3} of the bound)",
            limits.accel_max(),
            gap / (CURVE_GAP_RATE * h)
        );
        assert!(gap <= CURVE_GAP_RATE * h, "h = {h}: {gap:e} m");
    }
}

/// A path with a stop: p_1 = (0, 0, 0) at 0.3 m/s, p_2 = (1, 0, 0) a stop with a stand-still of
/// `STOP_DWELL`, the goal (2, 0, 0).
fn stop_path() -> Path<'static, f64> {
    use sordalen::{Gains, Waypoint};
    static LEGS: std::sync::OnceLock<Vec<Waypoint<f64>>> = std::sync::OnceLock::new();
    let legs = LEGS.get_or_init(|| {
        vec![
            Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.3, 0.005),
            Waypoint::new(Pose::new(1.0, 0.0, 0.0), 0.0, 0.005).with_dwell(STOP_DWELL),
        ]
    });
    Path::new(
        legs,
        Pose::new(2.0, 0.0, 0.0),
        Gains::new(2.0, 2.0).expect("valid"),
    )
    .expect("a valid path")
}

/// The stand-still of [`stop_path`] [s].
const STOP_DWELL: f64 = 2.0;

/// Checks proofs/limits.md §9: at a stop a `Fraction(p)` scales the whole command, the stand-still
/// lasts T/p of the caller's time (to a period) and its turn is p times the law's (scale p), while
/// an `Absolute(c)` scales nothing at rest (scale 1, the stand-still lasts T); both arrive.
#[test]
fn a_fraction_slows_a_stop_an_absolute_does_not() {
    let h = 1e-3;
    let seq = Sequencer::new(stop_path(), Config::default()).expect("valid");
    for (limit, rate) in [
        (SpeedLimit::Fraction(0.5), 0.5),
        (SpeedLimit::Absolute(0.1), 1.0),
        (SpeedLimit::None, 1.0),
    ] {
        let out = run(seq, Pose::new(0.0, 0.0, 0.0), h, &[(0.0, limit)], 200_000);
        assert!(out.arrived.is_some(), "{limit:?}: no arrival");
        let still: Vec<&Sample> = out
            .samples
            .iter()
            .filter(|s| s.step.phase == sordalen::Phase::StandStill)
            .collect();
        let lasted = still.len() as f64 * h;
        let expected = STOP_DWELL / rate;
        println!("{limit:?}: the stand-still lasted {lasted:.3} s");
        assert!(
            (lasted - expected).abs() <= 1.5 * h,
            "{limit:?}: the stand-still lasted {lasted} s, not {expected} s"
        );
        for s in still {
            assert_eq!(s.step.command.v, 0.0);
            assert!(s.blended, "the blend is done before the stop");
            assert_eq!(s.step.scale, rate, "{limit:?} at t = {}", s.t);
        }
    }
}

/// Checks proofs/limits.md §10: a speed limit that never binds (`Fraction(1)`, then an `Absolute`
/// above every speed, then `None`), set mid-run on the corridor at 50 Hz, without limits and
/// with them, leaves the run bit for bit the run without it: every step, pose and clock; and so
/// does setting only `None`.
#[test]
fn a_limit_that_never_binds_changes_nothing() {
    let h = 0.02;
    for limits in corridor_limits() {
        let seq = Sequencer::new(corridor_path(), Config::default())
            .expect("valid")
            .with_limits(limits);
        let max = (CORRIDOR_T_MAX / h) as usize;
        let free = run(seq, CORRIDOR_START, h, &[], max);
        let changes = [
            (5.0, SpeedLimit::Fraction(1.0)),
            (10.0, SpeedLimit::Absolute(1e6)),
            (10.5, SpeedLimit::Fraction(1.0)),
            (15.0, SpeedLimit::None),
        ];
        let changed = run(seq, CORRIDOR_START, h, &changes, max);
        // Only `None`, set twice: no speed limit is ever held.
        let none = run(
            seq,
            CORRIDOR_START,
            h,
            &[(3.0, SpeedLimit::None), (7.0, SpeedLimit::None)],
            max,
        );
        for other in [&changed, &none] {
            assert_eq!(free.samples.len(), other.samples.len());
            for (a, b) in free.samples.iter().zip(&other.samples) {
                assert_eq!(
                    (a.pose, a.step, a.clock),
                    (b.pose, b.step, b.clock),
                    "t = {}",
                    a.t
                );
            }
        }
        assert!(none.samples.iter().all(|s| s.limit == SpeedLimit::None));
    }
}

/// Checks proofs/limits.md §10: after `None` is set and its blend is done (`SPEED_LIMIT_RAMP`
/// later) the speed limit's scale is 1 at every sample; without limits every step's scale is 1
/// and the clock advances by exactly the caller's time, as without a speed limit.
#[test]
fn none_restores_the_old_behaviour_after_the_ramp() {
    let h = 0.02;
    for limits in corridor_limits() {
        let seq = Sequencer::new(corridor_path(), Config::default())
            .expect("valid")
            .with_limits(limits);
        let changes = [
            (5.0, SpeedLimit::Absolute(0.1)),
            (10.0, SpeedLimit::Fraction(0.3)),
            (10.5, SpeedLimit::None),
        ];
        let out = run(
            seq,
            CORRIDOR_START,
            h,
            &changes,
            (CORRIDOR_T_MAX / h) as usize,
        );
        assert!(out.arrived.is_some());
        let after: Vec<&Sample> = out
            .samples
            .iter()
            .filter(|s| s.t >= 10.5 + SPEED_LIMIT_RAMP + h)
            .collect();
        assert!(after.len() > 100);
        let lag = after[0].t - after[0].clock;
        assert!(lag > 1.0, "the limit slowed the clock by {lag} s");
        for s in &after {
            assert!(s.blended && s.limit == SpeedLimit::None);
            assert_eq!(s.speed_scale, 1.0, "t = {}", s.t);
            if limits.is_none() {
                assert_eq!(s.step.scale, 1.0, "t = {}", s.t);
                // σ = t − lag with the lag fixed: within an ulp of t of t − lag.
                let ulp = f64::EPSILON * s.t;
                assert!(((s.t - s.clock) - lag).abs() <= 2.0 * ulp, "t = {}", s.t);
            }
        }
    }
}

/// Checks proofs/limits.md §10: a speed limit set mid-run on a sequencer without limits starts
/// its limiter from the last step: the clock is continuous (t itself before and after the call)
/// and the last command is remembered (an acceleration limit given after it starts from that
/// command, not from rest).
#[test]
fn a_limit_set_mid_run_keeps_the_clock_and_the_last_command() {
    let h = 0.02;
    let mut seq = Sequencer::new(corridor_path(), Config::default()).expect("valid");
    let mut q = CORRIDOR_START;
    let mut last = Command::default();
    for k in 0..300 {
        last = seq.step(k as f64 * h, &q).command;
        q = q.advance(last, h);
    }
    assert!(last.v.abs() > 0.1, "moving: {last:?}");
    let t = 300.0 * h;
    assert_eq!(seq.clock(t), t);
    seq.set_speed_limit(SpeedLimit::Fraction(1.0))
        .expect("valid");
    assert_eq!(seq.clock(t), t);
    assert_eq!(seq.clock(t - h), t - h);
    let accel = 0.05;
    let mut seq = seq.with_limits(Limits::none().with_accel_max(accel).expect("valid"));
    let next = seq.step(t, &q).command;
    assert!(
        (next.v - last.v).abs() <= accel * h * (1.0 + 1e-12),
        "from {last:?} to {next:?}"
    );
    assert!(next.v.abs() > 0.1, "started from rest: {next:?}");
}

/// Checks proofs/limits.md §10: the continuous-time entry points do not see the speed limit: on
/// the same state, `Hybrid::command_at`, `guard` and `next_breakpoint` give the same with and
/// without one.
#[test]
fn the_continuous_entry_points_do_not_see_the_speed_limit() {
    let h = 0.02;
    let mut seq = Sequencer::new(corridor_path(), Config::default()).expect("valid");
    let mut q = CORRIDOR_START;
    for k in 0..300 {
        q = q.advance(seq.step(k as f64 * h, &q).command, h);
    }
    let mut limited = seq;
    limited
        .set_speed_limit(SpeedLimit::Absolute(0.05))
        .expect("valid");
    for dt in [0.0, 0.01, 0.5] {
        let t = 300.0 * h + dt;
        assert_eq!(limited.command_at(t, t, &q), seq.command_at(t, t, &q));
        assert_eq!(Hybrid::guard(&limited, t, &q), Hybrid::guard(&seq, t, &q));
        assert_eq!(limited.next_breakpoint(t), seq.next_breakpoint(t));
    }
    assert_eq!(Controller::limits(&limited), Controller::limits(&seq));
}

/// What [`check_generated`] found on a case: the gap to the unchanged curve \[m\] and its bound,
/// and whether either run lost the curvature at some sample (an acceleration limit won, §3).
#[derive(Debug, Clone, Copy)]
struct Generated {
    gap: f64,
    bound: f64,
    curvature_lost: bool,
}

/// Checks the claims of proofs/limits.md §7–§9 on `case`: the changed run switches as the
/// unchanged one does, its clock advances by s·Δt, v does not jump beyond the bound of §8 (and
/// stays within an `Absolute` cap once blended, without acceleration limits), and it arrives;
/// and measures its gap to the unchanged curve, which §11 does not claim on generated paths (N3,
/// N4). `None` if the unchanged run did not arrive (no claim).
fn check_generated(case: &ChangeCase) -> Result<Option<Generated>, TestCaseError> {
    let Some((free, changed)) = generated_twins(case) else {
        return Ok(None);
    };
    prop_assert_eq!(free.switches(), changed.switches());
    check_clock(&changed)?;
    check_no_jump(&changed, &case.limits())?;
    if case.limits().accel_max().is_none() {
        check_cap(&changed)?;
    }
    prop_assert!(changed.arrived.is_some(), "no arrival");
    let lost = |r: &Run| r.samples.iter().any(|s| !s.step.curvature_kept);
    Ok(Some(Generated {
        gap: distance_to_polygon(&free.poses(), &changed.poses(), 0.01),
        bound: CURVE_GAP_RATE * case.period,
        curvature_lost: lost(&free) || lost(&changed),
    }))
}

/// Runs [`check_generated`] on `default` cases of `paths` (`label` names them) and prints the
/// largest gap to the unchanged curve as a share of `CURVE_GAP_RATE`·h, over the cases that keep
/// the curvature and over those that lose it.
fn check_generated_cases(default: u32, paths: impl Strategy<Value = NearStart>, label: &str) {
    let worst = std::cell::Cell::new((0.0_f64, 0.0_f64, 0_u32, 0_u32));
    runner(default)
        .run(&change_case(paths), |case| {
            if let Some(g) = check_generated(&case)? {
                let (kept, lost, n_kept, n_lost) = worst.get();
                let share = g.gap / g.bound;
                worst.set(if g.curvature_lost {
                    (kept, lost.max(share), n_kept, n_lost + 1)
                } else {
                    (kept.max(share), lost, n_kept + 1, n_lost)
                });
            }
            Ok(())
        })
        .unwrap();
    let (kept, lost, n_kept, n_lost) = worst.get();
    println!(
        "{label}: worst gap {kept:.3} of the bound over {n_kept} cases that keep the curvature; \
         {lost:.3} over {n_lost} that lose it"
    );
}

/// Checks proofs/limits.md §8: on generated paths (`valid_path_near_start`, with stops and
/// reversals) in a user's loop at 50 Hz or 1 kHz, without limits, with v_max and ω_max, or with
/// v_max and a_max, a speed limit that goes down, up, to a share and back to none at random
/// times keeps the switches of the run without it, moves the clock by s·Δt (§7), never jumps
/// beyond the bound of §8, and arrives whenever the run without it does (§9); the gap to the
/// unchanged curve is measured and printed, not claimed (§11, N3, N4).
#[test]
fn changing_limits_on_generated_paths() {
    check_generated_cases(10, valid_path_near_start(), "paths with stops");
}

/// Checks proofs/limits.md §8: the claims of [`changing_limits_on_generated_paths`] on paths
/// that never stop before p_n (`valid_moving_path_near_start`).
#[test]
fn changing_limits_on_generated_moving_paths() {
    check_generated_cases(10, valid_moving_path_near_start(), "moving paths");
}

/// The drawn case of [`a_lost_curvature_leaves_the_unchanged_curve_beyond_the_bound`]: one
/// waypoint at the origin with v = 0 and ε = 9.4 mm, the goal (−2.719, −1.019, 0.717), γ = 2.24,
/// k = 2.98, a start 4.6 cm from p_1, 1 kHz, |v| ≤ 0.798 m/s, a_max = 0.275 m/s²; the limit set
/// at the start down to 0.263 m/s, again to it, to a quarter, back to none at 53 % of the
/// unchanged run.
fn lost_curvature_case() -> ChangeCase {
    use sordalen::{Gains, Waypoint};
    ChangeCase {
        near: NearStart {
            path: (
                vec![Waypoint::new(
                    Pose::new(0.0, 0.0, 0.0),
                    0.0,
                    0.009378107958097738,
                )],
                Pose::new(-2.7190643534924566, -1.019216265258034, 0.7172621857203114),
                Gains::new(2.238144108924554, 2.9758185430607753).expect("valid gains"),
            ),
            start: Pose::new(
                -0.032923880569923354,
                0.03187735549828402,
                0.24779080468091463,
            ),
        },
        period: 0.001,
        limits: Some((0.797631839488906, None, Some(0.27512115871350423))),
        down: 0.2634677162842815,
        up: 0.2634677162842815,
        fraction: 0.25,
        times: [0.0, 0.0, 0.0, 0.5256708376995133],
    }
}

/// The drawn case of [`a_slower_twin_that_keeps_the_curvature_leaves_the_bound`]: one waypoint at
/// the origin with v = 0.536 m/s and ε = 1 cm, the goal (0.997, −0.379, −0.726), γ = 2.75,
/// k = 2.27, a start 2 cm ahead of p_1, 1 kHz, |v| ≤ 0.790 m/s, a_max = 0.2 m/s²; the limit set
/// at the start down to 0.05 m/s, again to it, to a quarter, back to none at 83 % of the
/// unchanged run.
fn slower_twin_case() -> ChangeCase {
    use sordalen::{Gains, Waypoint};
    ChangeCase {
        near: NearStart {
            path: (
                vec![Waypoint::new(
                    Pose::new(0.0, 0.0, 0.0),
                    0.5358631862273131,
                    0.010000000000000004,
                )],
                Pose::new(0.9969568736126176, -0.3787576852181955, -0.7261433881109686),
                Gains::new(2.7503078328311243, 2.269793777342364).expect("valid gains"),
            ),
            start: Pose::new(0.02015574610922189, 0.0, 0.0),
        },
        period: 0.001,
        limits: Some((0.7897790607493583, None, Some(0.2))),
        down: 0.05,
        up: 0.05,
        fraction: 0.25,
        times: [0.0, 0.0, 0.0, 0.8270091684178522],
    }
}

/// Checks proofs/limits.md §11 (Not claimed N3) on a drawn case ([`lost_curvature_case`]): where
/// the acceleration limit wins over the curvature in both runs (some 5000 samples each), they
/// bend apart by 9.0e-3 m, beyond `CURVE_GAP_RATE`·h = 5e-4 m, while every other check of
/// §7–§9 holds.
#[test]
fn a_lost_curvature_leaves_the_unchanged_curve_beyond_the_bound() {
    let found = check_generated(&lost_curvature_case())
        .expect("the checks of §7–§9")
        .expect("the unchanged run arrives");
    println!("{found:?}");
    assert!(found.curvature_lost);
    assert!(found.gap > found.bound, "{found:?}");
}

/// Checks proofs/limits.md §11 (Not claimed N3) on a drawn case ([`slower_twin_case`]): the run
/// without the change loses the curvature at some 4800 samples (a_max = 0.2 m/s² against its
/// start), the slower changed run at none, and the two lie 9.8e-4 m apart, beyond
/// `CURVE_GAP_RATE`·h = 5e-4 m, while every other check of §7–§9 holds.
#[test]
fn a_slower_twin_that_keeps_the_curvature_leaves_the_bound() {
    let found = check_generated(&slower_twin_case())
        .expect("the checks of §7–§9")
        .expect("the unchanged run arrives");
    println!("{found:?}");
    assert!(found.curvature_lost);
    assert!(found.gap > found.bound, "{found:?}");
}

/// The drawn case of [`a_switch_at_another_speed_leaves_the_unchanged_curve_beyond_the_rate`]: a
/// moving path from the origin (0.966 m/s, ε = 2.8 mm) by p_2 (0.19 m/s, 1 cm) and p_3 = (1.376,
/// −0.832, 0.277) (0.94 m/s, ε = 1.4 mm) onto the line through p_4, p_5 (0.1 m/s) and the goal,
/// γ = 3.87, k = 0.5, a start 2.6 cm from p_1, 1 kHz, no limits; the limit down to 0.19 m/s at
/// 4.5 %, up to 0.96 m/s at 69 %, to 65 % at 88 % and back to none at 89 % of the unchanged run.
fn switch_speed_case() -> ChangeCase {
    use sordalen::{Gains, Waypoint};
    let w = |x: f64, y: f64, theta: f64, v: f64, eps: f64| {
        Waypoint::new(Pose::new(x, y, theta), v, eps)
    };
    ChangeCase {
        near: NearStart {
            path: (
                vec![
                    w(0.0, 0.0, 0.0, 0.9655426929276555, 0.0027798292961873773),
                    w(
                        0.8281721183410269,
                        -0.5621774664555237,
                        -1.192734791603234,
                        0.19111313777666336,
                        0.010000000000000004,
                    ),
                    w(
                        1.3761459399235183,
                        -0.8323539228539314,
                        0.2765964366370066,
                        0.9407355317539923,
                        0.0013839752710471996,
                    ),
                    w(
                        4.206592166461448,
                        -0.028866890232388753,
                        0.2765964366370066,
                        0.1,
                        0.010000000000000004,
                    ),
                    w(
                        4.68758739841675,
                        0.10767463032551727,
                        0.2765964366370066,
                        0.1,
                        0.010000000000000004,
                    ),
                ],
                Pose::new(5.168582630372052, 0.2442161508834233, 0.2765964366370066),
                Gains::new(3.873339541698476, 0.5).expect("valid gains"),
            ),
            start: Pose::new(
                -0.011680490625100395,
                0.02311456233446929,
                -0.06295560962290944,
            ),
        },
        period: 0.001,
        limits: None,
        down: 0.19150821572889729,
        up: 0.9620237382513925,
        fraction: 0.6505420764041789,
        times: [
            0.04500154482262172,
            0.6871765527414364,
            0.8814424082551466,
            0.8903579817226548,
        ],
    }
}

/// Checks proofs/limits.md §11 (Not claimed N4) on a drawn case ([`switch_speed_case`]): both
/// runs keep the curvature, but the unchanged run enters p_3's 1.4 mm neighbourhood at 0.94 m/s
/// and the changed one at 0.19 m/s, so they switch 0.4 mm apart with headings 2.2 mrad apart, and
/// the next leg carries them 1.03e-3 m apart, beyond `CURVE_GAP_RATE`·h = 5e-4 m, while every
/// other check of §7–§9 holds.
#[test]
fn a_switch_at_another_speed_leaves_the_unchanged_curve_beyond_the_rate() {
    let found = check_generated(&switch_speed_case())
        .expect("the checks of §7–§9")
        .expect("the unchanged run arrives");
    println!("{found:?}");
    assert!(!found.curvature_lost);
    assert!(found.gap > found.bound, "{found:?}");
}

/// Checks proofs/limits.md §8: the blend itself (`SpeedRamp`): its weight rises by
/// Δt/`SPEED_LIMIT_RAMP` per step to 1, its scale is g_from + r·(g_to − g_from) and then g_to; a
/// change during a blend blends from `Fraction` of the last step's scale, so the scale does not
/// jump; setting the rule in force changes nothing; an invalid rule is an error and changes
/// nothing.
#[test]
fn the_blend_moves_at_the_ramp_rate() {
    use sordalen::limits::SpeedRamp;
    let u = Command { v: 0.8, omega: 0.2 };
    let dt = SPEED_LIMIT_RAMP / 10.0;
    let mut ramp = SpeedRamp::new();
    assert_eq!(ramp.advance(dt, u), 1.0);
    ramp.set(SpeedLimit::Absolute(0.2)).expect("valid");
    let (from, to) = (1.0, 0.2 / 0.8);
    let mut last = 1.0;
    for k in 1..=4 {
        let s = ramp.advance(dt, u);
        let r = (k as f64 * dt / SPEED_LIMIT_RAMP).min(1.0);
        assert!(
            (s - (from + r * (to - from))).abs() <= 4.0 * f64::EPSILON,
            "k = {k}: {s}"
        );
        assert!((last - s).abs() <= dt / SPEED_LIMIT_RAMP * (from - to) + 4.0 * f64::EPSILON);
        last = s;
    }
    // A change during the blend: from Fraction(last), to Fraction(0.9).
    let before = ramp;
    assert!(ramp.set(SpeedLimit::Fraction(1.5)).is_err());
    assert_eq!(ramp, before);
    ramp.set(SpeedLimit::Fraction(0.9)).expect("valid");
    assert!(ramp.ramping() && ramp.weight() == 0.0);
    let s = ramp.advance(dt, u);
    let r = dt / SPEED_LIMIT_RAMP;
    assert!(
        (s - (last + r * (0.9 - last))).abs() <= 4.0 * f64::EPSILON,
        "{s}"
    );
    for _ in 0..20 {
        last = ramp.advance(dt, u);
    }
    assert!(!ramp.ramping());
    assert_eq!(last, 0.9);
    let steady = ramp;
    ramp.set(SpeedLimit::Fraction(0.9)).expect("valid");
    assert_eq!(ramp, steady);
    // A step of no time does not move the blend.
    ramp.set(SpeedLimit::None).expect("valid");
    assert_eq!(ramp.advance(0.0, u), 0.9);
    assert_eq!(ramp.advance(f64::NAN, u), 0.9);
}
