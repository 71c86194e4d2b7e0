//! Actuator limits (proofs/limits.md): the time scaling keeps the unlimited loop's curve and
//! switches, at the rate the derived arrival time says; per-axis clipping bends the curve; every
//! sample is within the hard limits, and every limited run arrives and then stays stopped.
//!
//! The continuous runs are compared at equal clocks σ (tests/common/curve.rs), which bounds the
//! distance between the curves. `PROPTEST_CASES` overrides the default case counts.
#![cfg(feature = "sim")]

mod common;
use common::curve::max_gap_at_clock;
use common::strategies::{
    NearStart, corridor, corridor_gains, fig4_law, fig4_starts, valid_moving_path_near_start,
    valid_path_near_start,
};

use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::limits::Limits;
use sordalen::sequencer::Config;
use sordalen::sim::{Mode, Outcome, Sample, Settings, run_path, run_point};
use sordalen::{Command, Gains, Path, Pose, Sequencer, wrap_angle};

/// How far a limited continuous run may lie from its unlimited twin at equal clocks [m]: the
/// requirement of the limits issue. Both are RK4 solutions (1 ms or finer) of one differential
/// equation in two time parametrisations (proofs/limits.md §2), so they differ by the two global
/// errors; measured worst: 9e-11 m over the 16 Fig. 4 runs, 1.7e-10 m on the corridor.
const CURVE_TOL: f64 = 1e-6;

/// ◇ The relative gap between a limited run's arrival time and the integral
/// ∫₀ᵀ max(1, |v|/v_max, |ω|/ω_max) dσ over its unlimited twin (proofs/limits.md §2), the integral
/// taken by the trapezoid rule on the twin's 1 ms samples: the integrand has kinks where the
/// binding limit changes, each costing O(h²) of the rule, and the event is located to 1e-12 s.
/// Measured worst over the 16 Fig. 4 runs: 6.7e-7 (the test prints it); 15× that.
const ARRIVAL_TIME_RTOL: f64 = 1e-5;

/// The rounding allowed on an acceleration limit between two samples [m/s or rad/s]: the applied
/// command is clamped to [p − r, p + r] with r = a_max·h, whose two roundings and that of the
/// difference |u − p| are each at most an ulp of the larger of |p| and r: 4 ulps of it.
fn reach_rounding(previous: f64, reach: f64) -> f64 {
    4.0 * f64::EPSILON * previous.abs().max(reach)
}

/// A runner of `default` cases (`PROPTEST_CASES` overrides) recording failures beside this file.
fn runner(default: u32) -> TestRunner {
    common::runner(default, file!())
}

/// The limits of the Fig. 4 check: |v| ≤ 0.5 m/s, |ω| ≤ 1 rad/s.
fn fig4_limits() -> Limits<f64> {
    Limits::none()
        .with_v_max(0.5)
        .and_then(|l| l.with_omega_max(1.0))
        .expect("valid limits")
}

fn continuous(duration: f64, step: f64) -> Settings {
    Settings {
        duration,
        mode: Mode::Continuous { step },
        noise: None,
    }
}

fn sampled(duration: f64, period: f64) -> Settings {
    Settings {
        duration,
        mode: Mode::Sampled { period },
        noise: None,
    }
}

/// ∫₀ᵀ max(1, |v|/v_max, |ω|/ω_max) dσ over the samples of the unlimited run `free` up to its
/// arrival time T, by the trapezoid rule: the arrival time of its limited twin (proofs/limits.md
/// §2).
fn predicted_arrival(free: &Outcome, limits: &Limits<f64>) -> f64 {
    let t_arrival = free.arrival_time.unwrap_or(f64::INFINITY);
    let rate = |s: &Sample| {
        let v = limits.v_max().map_or(0.0, |m| s.command.v.abs() / m);
        let w = limits
            .omega_max()
            .map_or(0.0, |m| s.command.omega.abs() / m);
        1f64.max(v).max(w)
    };
    free.samples
        .windows(2)
        .filter(|w| w[1].t <= t_arrival)
        .map(|w| 0.5 * (rate(&w[0]) + rate(&w[1])) * (w[1].t - w[0].t))
        .sum()
}

/// ∫|v| dσ and ∫|ω| dσ of the run `free` up to its arrival: its length L and total turn Θ, for the
/// bound T + L/v_max + Θ/ω_max of proofs/limits.md §2.
fn length_and_turn(free: &Outcome) -> (f64, f64) {
    let t_arrival = free.arrival_time.unwrap_or(f64::INFINITY);
    free.samples
        .windows(2)
        .filter(|w| w[1].t <= t_arrival)
        .fold((0.0, 0.0), |(l, th), w| {
            let dt = w[1].t - w[0].t;
            (
                l + 0.5 * (w[0].command.v.abs() + w[1].command.v.abs()) * dt,
                th + 0.5 * (w[0].command.omega.abs() + w[1].command.omega.abs()) * dt,
            )
        })
}

/// Checks that no sample of `out` exceeds a velocity limit of `limits`.
fn check_velocity_limits(out: &Outcome, limits: &Limits<f64>) -> Result<(), TestCaseError> {
    for s in &out.samples {
        if let Some(m) = limits.v_max() {
            prop_assert!(
                s.command.v.abs() <= m,
                "|v| = {} at t = {}",
                s.command.v,
                s.t
            );
        }
        if let Some(m) = limits.omega_max() {
            prop_assert!(
                s.command.omega.abs() <= m,
                "|ω| = {} at t = {}",
                s.command.omega,
                s.t
            );
        }
    }
    Ok(())
}

/// Checks that no two consecutive samples of the sampled run `out` differ by more than an
/// acceleration limit of `limits` allows over their interval.
fn check_acceleration_limits(out: &Outcome, limits: &Limits<f64>) -> Result<(), TestCaseError> {
    for w in out.samples.windows(2) {
        let h = w[1].t - w[0].t;
        let (p, u) = (w[0].command, w[1].command);
        if let Some(a) = limits.accel_max() {
            let r = a * h;
            prop_assert!(
                (u.v - p.v).abs() <= r + reach_rounding(p.v, r),
                "Δv = {} over {h} s at t = {}, limit {a} m/s²",
                u.v - p.v,
                w[1].t
            );
        }
        if let Some(a) = limits.alpha_max() {
            let r = a * h;
            prop_assert!(
                (u.omega - p.omega).abs() <= r + reach_rounding(p.omega, r),
                "Δω = {} over {h} s at t = {}, limit {a} rad/s²",
                u.omega - p.omega,
                w[1].t
            );
        }
    }
    Ok(())
}

/// Checks proofs/limits.md §1, §2 on the runs of Fig. 4 with |v| ≤ 0.5 m/s, |ω| ≤ 1 rad/s
/// (continuous, 1 ms): no sample exceeds either limit; each limited run lies within
/// [`CURVE_TOL`] of its unlimited twin at equal clocks, so within it as a curve; α follows
/// α(0)e^{−kσ} in the clock; each arrives, at the time ∫ max(1, |v|/v_max, |ω|/ω_max) dσ of its
/// twin, within T + L/v_max + Θ/ω_max; and the last part of each run is unscaled (s = 1).
#[test]
fn fig4_runs_with_limits_keep_their_curves() {
    let limits = fig4_limits();
    let k = fig4_law().gains().k();
    let mut worst_gap: f64 = 0.0;
    let mut worst_time: f64 = 0.0;
    for start in fig4_starts() {
        let free = run_point(
            fig4_law(),
            Config::default(),
            start,
            &continuous(30.0, 1e-3),
        )
        .expect("valid settings");
        let t_free = free.arrival_time.expect("the unlimited run arrives");
        let (length, turn) = length_and_turn(&free);
        let bound = t_free + length / 0.5 + turn / 1.0;
        let lim = run_point(
            fig4_law().with_limits(limits),
            Config::default(),
            start,
            &continuous(bound + 1.0, 1e-3),
        )
        .expect("valid settings");
        check_velocity_limits(&lim, &limits).expect("within the limits");
        let gap = max_gap_at_clock(&free.samples, &lim.samples);
        assert!(gap <= CURVE_TOL, "from {start:?}: gap {gap:e} m");
        let t_lim = lim.arrival_time.expect("the limited run arrives");
        assert!(
            t_lim <= bound,
            "from {start:?}: arrival {t_lim} s, bound {bound} s"
        );
        let predicted = predicted_arrival(&free, &limits);
        let rel = (t_lim - predicted).abs() / predicted;
        assert!(
            rel <= ARRIVAL_TIME_RTOL,
            "from {start:?}: arrival {t_lim} s, predicted {predicted} s"
        );
        // α(σ) = α(0)e^{−kσ} until the alignment (eq. (16) in the clock).
        let alpha = |q: &Pose<f64>| fig4_law().circle_map(q).alpha;
        let alpha0 = alpha(&start);
        for s in lim
            .samples
            .iter()
            .filter(|s| s.phase == sordalen::Phase::Start)
        {
            let want = alpha0 * (-k * s.clock).exp();
            assert!(
                (alpha(&s.pose) - want).abs() <= 1e-6 * alpha0.abs().max(1e-3),
                "from {start:?}: α = {} at σ = {}, α(0)e^(-kσ) = {want}",
                alpha(&s.pose),
                s.clock
            );
        }
        // Near the goal s = 1: the clock runs with the time over the last second before arrival.
        let tail: Vec<&Sample> = lim
            .samples
            .iter()
            .filter(|s| s.t >= t_lim - 1.0 && s.t <= t_lim)
            .collect();
        for w in tail.windows(2) {
            let (dt, ds) = (w[1].t - w[0].t, w[1].clock - w[0].clock);
            assert!(
                (ds - dt).abs() <= 1e-12,
                "from {start:?}: s = {} at t = {}",
                ds / dt,
                w[0].t
            );
        }
        worst_gap = worst_gap.max(gap);
        worst_time = worst_time.max(rel);
    }
    println!("worst gap {worst_gap:e} m, worst relative arrival-time error {worst_time:e}");
}

/// The corridor's sequencer under the default rules.
fn corridor_sequencer(path: Path<'_, f64>) -> Sequencer<'_, f64> {
    Sequencer::new(path, Config::default()).expect("valid configuration")
}

/// Checks proofs/limits.md §2 on the corridor (continuous, 1 ms) at |v| ≤ 0.3 m/s,
/// |ω| ≤ 0.5 rad/s: every sample within the limits; the limited run lies within [`CURVE_TOL`] of
/// the unlimited one at equal clocks; it switches to the same waypoints at the same clocks (to
/// the event tolerance, scaled by 1/s), and arrives.
#[test]
fn corridor_with_limits_traces_the_unlimited_curve() {
    let (waypoints, goal) = corridor();
    let path = Path::new(&waypoints, goal, &corridor_gains()).expect("valid path");
    let limits = Limits::none()
        .with_v_max(0.3)
        .and_then(|l| l.with_omega_max(0.5))
        .expect("valid limits");
    let start = Pose::new(0.9, 0.9, 0.5);
    let free = run_path(corridor_sequencer(path), start, &continuous(60.0, 1e-3)).expect("runs");
    let lim = run_path(
        corridor_sequencer(path).with_limits(limits),
        start,
        &continuous(200.0, 1e-3),
    )
    .expect("runs");
    check_velocity_limits(&lim, &limits).expect("within the limits");
    let gap = max_gap_at_clock(&free.samples, &lim.samples);
    assert!(gap <= CURVE_TOL, "gap {gap:e} m");
    assert!(lim.arrival_time.is_some(), "the limited run arrives");
    let order = |o: &Outcome| o.switches.iter().map(|s| s.to_index).collect::<Vec<_>>();
    assert_eq!(order(&free), order(&lim));
    // The clock at each switch of the limited run: the unlimited run's switch time.
    for (f, l) in free.switches.iter().zip(&lim.switches) {
        let clock = lim
            .samples
            .iter()
            .find(|s| s.t >= l.t)
            .map_or(f64::NAN, |s| s.clock);
        assert!(
            (clock - f.t).abs() <= 1e-9,
            "switch to {}: clock {clock}, unlimited {}",
            l.to_index,
            f.t
        );
    }
}

/// A generated path with limits: the path and start, v_max, ω_max, a_max, α_max, and the period.
#[derive(Debug, Clone)]
struct LimitedCase {
    near: NearStart,
    v_max: f64,
    omega_max: f64,
    accel_max: f64,
    alpha_max: f64,
    period: f64,
}

/// A path and start of `paths` with velocity limits below the path's speeds (v_max in [0.05, 1]
/// m/s against |v_i| ≤ 1, ω_max in [0.2, 3] rad/s), acceleration limits a_max in [0.1, 5] m/s²
/// and α_max in [0.5, 20] rad/s², and a period in [1, 20] ms.
fn limited_case(paths: impl Strategy<Value = NearStart>) -> impl Strategy<Value = LimitedCase> {
    (
        paths,
        0.05..=1.0,
        0.2..=3.0,
        0.1..=5.0,
        0.5..=20.0,
        1e-3..=2e-2,
    )
        .prop_map(
            |(near, v_max, omega_max, accel_max, alpha_max, period)| LimitedCase {
                near,
                v_max,
                omega_max,
                accel_max,
                alpha_max,
                period,
            },
        )
}

/// The RK4 step for a continuous run of `path`: 1 ms, or the largest step the simulator accepts.
fn continuous_step(path: &Path<'_, f64>) -> f64 {
    (2..path.len())
        .filter_map(|i| {
            let (leg, eps) = (path.leg(i)?, path.eps(i)?);
            Some(eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs())))
        })
        .fold(1e-3, f64::min)
}

/// The simulated time after which an unlimited run of a generated path that has not arrived
/// fails [s] (tests/path_following.rs derives it for this domain).
const T_MAX: f64 = 1200.0;

/// ◇ The share of generated moving paths on which the limited run must agree with its unlimited
/// twin to [`CURVE_TOL`] at equal clocks and reach the arrival distance within the time bound:
/// measured 96 % over 206 cases and 98 % over 2054 (the test prints it). The others are runs that the flow
/// makes sensitive to the last bit (proofs/limits.md §2): a fixed step across 𝒟, a switch that
/// grazes an ε-neighbourhood, the turn cap beside a waypoint.
const AGREEMENT_SHARE: f64 = 0.85;

/// ◇ How far, in every case, a limited run of a generated moving path may lie from its unlimited
/// twin at equal clocks [m]: measured worst 8.8e-5 m over 206 cases and 3.1e-4 m over 2054 (the
/// test prints the cases beyond [`CURVE_TOL`]); about three times the latter.
const MOVING_PATH_GAP: f64 = 1e-3;

/// The continuous runs of a generated case: the unlimited run, its limited twin, and the time
/// bound T + L/v_max + Θ/ω_max. Checks on the way that every sample of the limited run is within
/// the velocity limits, that it arrives (within 3× the bound and 60 s), and that it switches to
/// the same waypoints in the same order.
fn continuous_twins(case: &LimitedCase) -> Result<(Outcome, Outcome, f64), TestCaseError> {
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, gains).expect("valid_path is valid");
    let limits = Limits::none()
        .with_v_max(case.v_max)
        .and_then(|l| l.with_omega_max(case.omega_max))
        .expect("valid limits");
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let step = continuous_step(&path);
    let free = run_path(seq, case.near.start, &continuous(T_MAX, step)).expect("runs");
    let Some(t_free) = free.arrival_time else {
        return Err(TestCaseError::fail("the unlimited run does not arrive"));
    };
    let (length, turn) = length_and_turn(&free);
    let bound = t_free + length / case.v_max + turn / case.omega_max;
    let lim = run_path(
        seq.with_limits(limits),
        case.near.start,
        &continuous(3.0 * bound + 60.0, step),
    )
    .expect("runs");
    check_velocity_limits(&lim, &limits)?;
    if lim.arrival_time.is_none() {
        return Err(TestCaseError::fail("the limited run does not arrive"));
    }
    let order = |o: &Outcome| o.switches.iter().map(|s| s.to_index).collect::<Vec<_>>();
    prop_assert_eq!(order(&free), order(&lim));
    Ok((free, lim, bound))
}

/// Checks proofs/limits.md §2 over generated paths that never stop before p_n
/// ([`valid_moving_path_near_start`]), starts near p_1 and velocity limits (continuous): in every
/// case every sample is within the limits, the limited run switches to the same waypoints in the
/// same order, lies within [`MOVING_PATH_GAP`] of the unlimited run at equal clocks, reaches the
/// arrival distance within T + L/v_max + Θ/ω_max and arrives; in at least [`AGREEMENT_SHARE`] of
/// the cases it lies within [`CURVE_TOL`] of it.
#[test]
fn limited_paths_keep_the_unlimited_curve() {
    let agree = std::cell::Cell::new(0u32);
    let total = std::cell::Cell::new(0u32);
    let worst = std::cell::RefCell::new(Vec::new());
    // The share counts the cases persisted in the regression file too, two of which never agree
    // (they were kept because they are sensitive to the last bit), and about 2 % of fresh cases
    // disagree (10 of 500 in a run of 500). At 24 fresh cases three such draws, which happen in
    // about one run in 85, failed the share; at 96 failing it takes fourteen, which the 2 % rate
    // makes about one run in 10⁸. The run takes a few seconds.
    runner(96)
        .run(&limited_case(valid_moving_path_near_start()), |case| {
            let (free, lim, bound) = continuous_twins(&case)?;
            total.set(total.get() + 1);
            let gap = max_gap_at_clock(&free.samples, &lim.samples);
            // The time bound is on reaching the arrival distance: the alignment after it starts
            // from the heading there, which at the default √ε distance is the round-off of the
            // error's direction (ERRATA §D3).
            let reached = lim
                .samples
                .iter()
                .find(|s| matches!(s.phase, sordalen::Phase::Align | sordalen::Phase::Arrived))
                .map_or(f64::INFINITY, |s| s.t);
            prop_assert!(gap <= MOVING_PATH_GAP, "gap {:e} m", gap);
            prop_assert!(
                reached <= bound,
                "arrival distance at {} s, bound {} s",
                reached,
                bound
            );
            if gap <= CURVE_TOL {
                agree.set(agree.get() + 1);
            } else {
                worst.borrow_mut().push((gap, reached - bound));
            }
            Ok(())
        })
        .expect("property holds");
    let share = f64::from(agree.get()) / f64::from(total.get().max(1));
    println!(
        "{} of {} cases agree to {CURVE_TOL:e} m; the others (gap, time to the bound): {:?}",
        agree.get(),
        total.get(),
        worst.borrow()
    );
    assert!(
        share >= AGREEMENT_SHARE,
        "{} of {} agree",
        agree.get(),
        total.get()
    );
}

/// Checks proofs/limits.md §2 over generated paths with stops, cusps and stand-stills, starts near
/// p_1 and velocity limits (continuous): every sample is within the limits, and the limited run
/// switches to the same waypoints in the same order and arrives. No curve tolerance is claimed on
/// these paths: a stop is left only once |v| ≤ `stop_speed` with |a| ≤ ε, a condition that a cart
/// coming to rest at the edge of the ε-neighbourhood meets or misses by a hair, so runs that
/// differ by rounding may leave it at different times (proofs/limits.md §2).
#[test]
fn limited_paths_with_stops_arrive_within_the_limits() {
    runner(24)
        .run(&limited_case(valid_path_near_start()), |case| {
            continuous_twins(&case).map(|_| ())
        })
        .expect("property holds");
}

/// Checks proofs/limits.md §3 over generated paths, starts near p_1, all four limits and periods
/// of 1–20 ms (sampled, the sequencer's own step): no sample exceeds v_max or ω_max, no two
/// consecutive samples differ by more than a_max·h or α_max·h (to the rounding of
/// [`reach_rounding`]); every run arrives, within [`SAMPLED_ARRIVAL_FACTOR`] of the time bound of
/// its unlimited twin plus the ramp times; and from its arrival on (run on for 10 s more) the
/// command is zero within the samples the acceleration limits need to bring it there.
#[test]
fn sampled_limits_are_hard_and_runs_arrive() {
    runner(48)
        .run(&limited_case(valid_path_near_start()), |case| {
            let (waypoints, goal, gains) = &case.near.path;
            let path = Path::new(waypoints, *goal, gains).expect("valid_path is valid");
            let limits = Limits::none()
                .with_v_max(case.v_max)
                .and_then(|l| l.with_omega_max(case.omega_max))
                .and_then(|l| l.with_accel_max(case.accel_max))
                .and_then(|l| l.with_alpha_max(case.alpha_max))
                .expect("valid limits");
            let seq = Sequencer::new(path, Config::default()).expect("valid");
            let free = run_path(seq, case.near.start, &sampled(T_MAX, case.period)).expect("runs");
            let Some(t_free) = free.arrival_time else {
                return Err(TestCaseError::fail("the unlimited run does not arrive"));
            };
            let (length, turn) = length_and_turn(&free);
            let legs = path.len() as f64;
            let ramps =
                legs * (2.0 * case.v_max / case.accel_max + 2.0 * case.omega_max / case.alpha_max);
            let bound = SAMPLED_ARRIVAL_FACTOR
                * (t_free + length / case.v_max + turn / case.omega_max + ramps);
            let lim = run_path(
                seq.with_limits(limits),
                case.near.start,
                &sampled(bound + 10.0, case.period),
            )
            .expect("runs");
            check_velocity_limits(&lim, &limits)?;
            check_acceleration_limits(&lim, &limits)?;
            let Some(t_arrival) = lim.arrival_time else {
                return Err(TestCaseError::fail(format!(
                    "no arrival within {} s (unlimited {t_free} s)",
                    bound + 10.0
                )));
            };
            prop_assert!(
                t_arrival <= bound,
                "arrival {} s, bound {} s",
                t_arrival,
                bound
            );
            let settle = |u: &Command<f64>| {
                (u.v.abs() / (case.accel_max * case.period))
                    .max(u.omega.abs() / (case.alpha_max * case.period))
                    .ceil()
            };
            let at = lim
                .samples
                .iter()
                .position(|s| s.t >= t_arrival)
                .expect("the arrival is a sample");
            let samples_to_rest = settle(&lim.samples[at.saturating_sub(1)].command) + 1.0;
            for s in &lim.samples[at..] {
                if (s.t - t_arrival) / case.period > samples_to_rest {
                    prop_assert_eq!(s.command, Command::default(), "at t = {}", s.t);
                }
            }
            Ok(())
        })
        .expect("property holds");
}

/// ◇ The factor on the time bound of [`sampled_limits_are_hard_and_runs_arrive`]: in sampled use
/// the acceleration limits may cut the curvature, and the clock then runs at a ratio of speeds
/// rather than exactly with the cart (proofs/limits.md §3), so the continuous time bound is not
/// proved there. Measured: see the test.
const SAMPLED_ARRIVAL_FACTOR: f64 = 2.0;

/// A user's 1 kHz loop with the Fig. 4 law from `start` for `duration`, the command passed
/// through `limit` (given the law's command and the last applied one), returning the poses and
/// the heading errors α about the reference.
fn user_loop(
    start: Pose<f64>,
    duration: f64,
    limit: impl Fn(Command<f64>, Command<f64>) -> Command<f64>,
) -> (Vec<Pose<f64>>, Vec<f64>) {
    let law = fig4_law();
    let h = 1e-3;
    let (mut q, mut last) = (start, Command::default());
    let (mut poses, mut alphas) = (vec![start], vec![law.circle_map(&start).alpha]);
    for _ in 0..(duration / h) as usize {
        let u = limit(law.raw_command(&q), last);
        last = u;
        q = q.advance(u, h);
        poses.push(q);
        alphas.push(law.circle_map(&q).alpha);
    }
    (poses, alphas)
}

/// The largest distance from every 25th of `points` (every 25 ms) to the polygon through `curve`
/// [m]. The polygon's own error, κℓ²/8 for chords ℓ ≤ 3.4 mm, is below 1e-6 m where the curve is
/// smooth. The segments are binned in square cells of [`CELL`] by their midpoints; a point's
/// search widens ring by ring until the best distance found is below the distance the next ring
/// can hold (ring r holds no midpoint nearer than (r − 1)·CELL, and a segment is within ℓ/2 of
/// its midpoint).
fn max_distance_to_polygon(curve: &[Pose<f64>], points: &[Pose<f64>]) -> f64 {
    use std::collections::HashMap;
    let cell = |x: f64| (x / CELL).floor() as i64;
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut half_chord: f64 = 0.0;
    for (i, w) in curve.windows(2).enumerate() {
        let (mx, my) = (0.5 * (w[0].x + w[1].x), 0.5 * (w[0].y + w[1].y));
        grid.entry((cell(mx), cell(my))).or_default().push(i);
        half_chord = half_chord.max(0.5 * (w[1].x - w[0].x).hypot(w[1].y - w[0].y));
    }
    let seg = |i: usize, p: &Pose<f64>| {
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
    for p in points.iter().step_by(25) {
        let (cx, cy) = (cell(p.x), cell(p.y));
        let mut best = f64::INFINITY;
        for r in 0i64..100_000 {
            if best <= (r as f64 - 1.0) * CELL - half_chord {
                break;
            }
            for gx in cx - r..=cx + r {
                for gy in cy - r..=cy + r {
                    if (gx - cx).abs() != r && (gy - cy).abs() != r {
                        continue;
                    }
                    for &i in grid.get(&(gx, gy)).into_iter().flatten() {
                        best = best.min(seg(i, p));
                    }
                }
            }
        }
        worst = worst.max(best);
    }
    worst
}

/// The cell of [`max_distance_to_polygon`]'s grid [m].
const CELL: f64 = 0.01;

/// ◇ The distance from the continuous curve below which a 1 kHz run counts as on it [m]: the
/// polygon's error.
const SAMPLING_FLOOR: f64 = 1e-6;

/// ◇ The deviation of the clipped runs that [`clipping_bends_the_path_scaling_does_not`] requires
/// in at least half of the Fig. 4 runs [m]: a clear bend, 1000 times the scaled runs' bound.
const CLIPPED_BEND: f64 = 1e-2;

/// Checks proofs/limits.md §4 (◇ measured, on the 16 runs of Fig. 4 in a user's 1 kHz loop at
/// |v| ≤ 0.5 m/s, |ω| ≤ 1 rad/s): with the time scaling ([`PointLaw::with_limits`]) every run is
/// as close to the unlimited continuous curve as the unlimited 1 kHz run is (its periods are
/// s·h ≤ h), or within [`SAMPLING_FLOOR`], and |α| never grows; clipping v and ω each on its own
/// moves at least half of the runs more than [`CLIPPED_BEND`] off the curve, and makes |α| grow
/// in some.
#[test]
fn clipping_bends_the_path_scaling_does_not() {
    let limits = fig4_limits();
    let law = fig4_law().with_limits(limits);
    let clip = |u: Command<f64>, _| Command {
        v: u.v.clamp(-0.5, 0.5),
        omega: u.omega.clamp(-1.0, 1.0),
    };
    let (mut bent, mut alpha_grew) = (0, 0);
    for start in fig4_starts() {
        let free = run_point(
            fig4_law(),
            Config::default(),
            start,
            &continuous(20.0, 1e-3),
        )
        .expect("runs");
        let curve: Vec<Pose<f64>> = free.samples.iter().map(|s| s.pose).collect();
        let scale = |u: Command<f64>, _| {
            let s = law.limits().scale(u);
            Command {
                v: u.v * s,
                omega: u.omega * s,
            }
        };
        let (scaled, scaled_alpha) = user_loop(start, 25.0, scale);
        let (clipped, clipped_alpha) = user_loop(start, 25.0, clip);
        let (unlimited, _) = user_loop(start, 25.0, |u, _| u);
        let d_unlimited = max_distance_to_polygon(&curve, &unlimited);
        let d_scaled = max_distance_to_polygon(&curve, &scaled);
        let d_clipped = max_distance_to_polygon(&curve, &clipped);

        let grows = |alphas: &[f64]| {
            alphas
                .windows(2)
                .any(|w| wrap_angle(w[1]).abs() > wrap_angle(w[0]).abs() + 1e-9)
        };
        assert!(
            !grows(&scaled_alpha),
            "from {start:?}: |α| grew when scaled"
        );
        println!(
            "from ({:+.3}, {:+.3}): unlimited {d_unlimited:.1e} m, scaled {d_scaled:.1e} m, \
             clipped {d_clipped:.1e} m off the continuous curve",
            start.x, start.y
        );
        assert!(
            d_scaled <= d_unlimited.max(SAMPLING_FLOOR),
            "from {start:?}: scaled run {d_scaled:e} m off, unlimited {d_unlimited:e} m"
        );
        bent += usize::from(d_clipped > CLIPPED_BEND);
        alpha_grew += usize::from(grows(&clipped_alpha));
    }
    assert!(bent >= 8, "clipping bent only {bent} of 16 runs");
    assert!(alpha_grew >= 1, "clipping never made |α| grow");
}

/// ◇ How far the corridor's acceleration-limited run may lie from the curve of the unlimited loop
/// [m]: measured 3.8 mm (the test prints it) at 50 Hz with |v| ≤ 0.3 m/s, |ω| ≤ 0.5 rad/s,
/// 0.5 m/s² and 2 rad/s² from (0.7, 0.8, 0), where ω must jump by v·Δκ at the line-to-arc
/// switches and the angular limit wins; twice that. The 50 Hz loop itself lies 0.36 mm (unlimited)
/// and 0.54 mm (velocity limits only) from the continuous curve.
const ACCELERATION_BEND: f64 = 7.6e-3;

/// Checks proofs/limits.md §3 (◇ measured on the corridor at 50 Hz from (0.7, 0.8, 0)): with all
/// four limits of `scenarios/limited.toml` every sample is within them, the run arrives, and it
/// stays within [`ACCELERATION_BEND`] of the curve of the velocity-limited continuous run (the
/// unlimited curve, §2).
#[test]
fn acceleration_limits_bend_the_corridor_a_little() {
    let (waypoints, goal) = corridor();
    let path = Path::new(&waypoints, goal, &corridor_gains()).expect("valid path");
    let velocity = Limits::none()
        .with_v_max(0.3)
        .and_then(|l| l.with_omega_max(0.5))
        .expect("valid limits");
    let all = velocity
        .with_accel_max(0.5)
        .and_then(|l| l.with_alpha_max(2.0))
        .expect("valid limits");
    let start = Pose::new(0.7, 0.8, 0.0);
    let seq = corridor_sequencer(path);
    let curve: Vec<Pose<f64>> =
        run_path(seq.with_limits(velocity), start, &continuous(200.0, 1e-3))
            .expect("runs")
            .samples
            .iter()
            .map(|s| s.pose)
            .collect();
    let poses = |o: &Outcome| o.samples.iter().map(|s| s.pose).collect::<Vec<_>>();
    let limited = run_path(seq.with_limits(all), start, &sampled(200.0, 0.02)).expect("runs");
    check_velocity_limits(&limited, &all).expect("within the velocity limits");
    check_acceleration_limits(&limited, &all).expect("within the acceleration limits");
    assert!(limited.arrival_time.is_some(), "no arrival");
    let bend = max_distance_to_polygon(&curve, &poses(&limited));
    let free = run_path(seq, start, &sampled(200.0, 0.02)).expect("runs");
    let scaled = run_path(seq.with_limits(velocity), start, &sampled(200.0, 0.02)).expect("runs");
    let d_free = max_distance_to_polygon(&curve, &poses(&free));
    let d_scaled = max_distance_to_polygon(&curve, &poses(&scaled));
    println!(
        "all four limits {bend:.2e} m, velocity limits {d_scaled:.2e} m, unlimited {d_free:.2e} m \
         off the curve"
    );
    assert!(bend <= ACCELERATION_BEND, "{bend:e} m");
}

/// Checks proofs/limits.md §3 on the case a fresh property run found: a cart at p_1 turned by
/// 0.29 rad, γ = 2.9, k = 3.65, α_max = 0.5 rad/s² (1 kHz). The slew-limited heading loop lagged
/// into a limit cycle of ±2.2 rad at the goal, for ever; with the heading gain shaped to
/// min(k, √(α_max/|α|)) it arrives, and every sample is within the four limits.
#[test]
fn a_slow_angular_limit_does_not_swing_at_the_goal() {
    use sordalen::Waypoint;
    let waypoints = [Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        0.1,
        0.010000000000000004,
    )];
    let gains = Gains::new(2.9152593853328606, 3.6509292262797524).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(0.5, 0.0, 0.0), &gains).expect("valid path");
    let limits = Limits::none()
        .with_v_max(0.9021984433252753)
        .and_then(|l| l.with_omega_max(1.7626138500923514))
        .and_then(|l| l.with_accel_max(1.3025005518869965))
        .and_then(|l| l.with_alpha_max(0.5))
        .expect("valid limits");
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let start = Pose::new(0.0, 0.0, -0.2927330021377556);
    let out = run_path(seq.with_limits(limits), start, &sampled(60.0, 1e-3)).expect("runs");
    check_velocity_limits(&out, &limits).expect("within the velocity limits");
    check_acceleration_limits(&out, &limits).expect("within the acceleration limits");
    let t = out.arrival_time.expect("arrives");
    println!("arrives at {t} s");
}
