//! Actuator limits (proofs/limits.md): the time scaling keeps the unlimited loop's curve and
//! switches, at the rate the derived arrival time says; per-axis clipping bends the curve; every
//! sample is within the hard limits, and every limited run arrives and then stays stopped.
//!
//! The continuous runs are compared at equal clocks σ (tests/common/curve.rs), which bounds the
//! distance between the curves. `PROPTEST_CASES` overrides the default case counts.
#![cfg(feature = "sim")]

mod common;
use common::curve::max_gap_at_clock;
use common::fixtures::{corridor, corridor_gains};
use common::strategies::{
    NearStart, fig4_law, fig4_starts, valid_moving_path_near_start, valid_path_near_start,
};

use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::limits::Limits;
use sordalen::sequencer::Config;
use sordalen::sim::{Outcome, Sample, Settings, run_path, run_point};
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

/// What the RK4 steps and rounding may add to |a| [m] or |α| [rad] from one recorded step to the
/// next, and to |α| over the bound |α(0)|e^{−k s_min t} (proofs/limits.md §1, proved in continuous
/// time): measured on the 16 limited Fig. 4 runs, |a| never rises, |α| rises by at most 1.6e-15
/// rad, and |α| exceeds the bound by at most 5.0e-13 rad; twenty times the latter.
const RK4_SLACK: f64 = 1e-11;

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
/// α(0)e^{−kσ} in the clock; |a| and |α| never rise and |α(t)| ≤ |α(0)|e^{−k s_min t} (to
/// [`RK4_SLACK`]); each arrives, at the time ∫ max(1, |v|/v_max, |ω|/ω_max) dσ of its twin, within
/// max(T, L/v_max, Θ/ω_max) ≤ t_arr ≤ T + L/v_max + Θ/ω_max (the lower bound to
/// [`ARRIVAL_TIME_RTOL`]); and the last part of each run is unscaled (s = 1).
#[test]
fn fig4_runs_with_limits_keep_their_curves() {
    let limits = fig4_limits();
    let k = fig4_law().gains().k();
    let mut worst_gap: f64 = 0.0;
    let mut worst_time: f64 = 0.0;
    for start in fig4_starts() {
        let free = sordalen::sim::run(
            fig4_law().paper_controller(),
            start,
            &Settings::continuous(1e-3).for_duration(30.0),
        )
        .expect("valid settings");
        let t_free = free.arrival_time.expect("the unlimited run arrives");
        let (length, turn) = length_and_turn(&free);
        let bound = t_free + length / 0.5 + turn / 1.0;
        let lim = sordalen::sim::run(
            fig4_law().with_limits(limits).paper_controller(),
            start,
            &Settings::continuous(1e-3).for_duration(bound + 1.0),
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
        // §1: |a| and |α| non-increasing, and |α(t)| ≤ |α(0)|e^{−k s_min t} with s_min the
        // smallest scale of the run (to the integrator's error, RK4_SLACK).
        let before: Vec<&Sample> = lim
            .samples
            .iter()
            .filter(|s| s.phase == sordalen::Phase::Start)
            .collect();
        let s_min = before.iter().map(|s| s.scale).fold(1.0, f64::min);
        for w in before.windows(2) {
            let (z0, z1) = (
                fig4_law().circle_map(&w[0].pose),
                fig4_law().circle_map(&w[1].pose),
            );
            assert!(
                z1.a.abs() <= z0.a.abs() + RK4_SLACK
                    && z1.alpha.abs() <= z0.alpha.abs() + RK4_SLACK,
                "from {start:?}: |a| {} → {}, |α| {} → {} at t = {}",
                z0.a.abs(),
                z1.a.abs(),
                z0.alpha.abs(),
                z1.alpha.abs(),
                w[1].t
            );
        }
        for s in &before {
            let bound = alpha0.abs() * (-k * s_min * s.t).exp();
            assert!(
                alpha(&s.pose).abs() <= bound + RK4_SLACK,
                "from {start:?}: |α| = {} at t = {}, |α(0)|e^(-k s_min t) = {bound}",
                alpha(&s.pose).abs(),
                s.t
            );
        }
        // §2's lower bound on the arrival time.
        let lower = t_free.max(length / 0.5).max(turn / 1.0);
        assert!(
            t_lim >= lower * (1.0 - ARRIVAL_TIME_RTOL),
            "from {start:?}: arrival {t_lim} s, lower bound {lower} s"
        );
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
/// the event tolerance, scaled by 1/s); its clock satisfies s_min·t ≤ σ(t) ≤ t; and it arrives,
/// within max(T, L/v_max, Θ/ω_max) ≤ t_arr ≤ T + L/v_max + Θ/ω_max (the lower bound to
/// [`ARRIVAL_TIME_RTOL`]).
#[test]
fn corridor_with_limits_traces_the_unlimited_curve() {
    let (waypoints, goal) = corridor();
    let path = Path::new(&waypoints, goal, corridor_gains()).expect("valid path");
    let limits = Limits::none()
        .with_v_max(0.3)
        .and_then(|l| l.with_omega_max(0.5))
        .expect("valid limits");
    let start = Pose::new(0.9, 0.9, 0.5);
    let free = run_path(
        corridor_sequencer(path),
        start,
        &Settings::continuous(1e-3).for_duration(60.0),
    )
    .expect("runs");
    let lim = run_path(
        corridor_sequencer(path).with_limits(limits),
        start,
        &Settings::continuous(1e-3).for_duration(200.0),
    )
    .expect("runs");
    check_velocity_limits(&lim, &limits).expect("within the limits");
    let gap = max_gap_at_clock(&free.samples, &lim.samples);
    assert!(gap <= CURVE_TOL, "gap {gap:e} m");
    let t_lim = lim.arrival_time.expect("the limited run arrives");
    let t_free = free.arrival_time.expect("the unlimited run arrives");
    let (length, turn) = length_and_turn(&free);
    let lower = t_free.max(length / 0.3).max(turn / 0.5);
    let upper = t_free + length / 0.3 + turn / 0.5;
    assert!(
        t_lim >= lower * (1.0 - ARRIVAL_TIME_RTOL) && t_lim <= upper,
        "arrival {t_lim} s, bounds [{lower}, {upper}] s"
    );
    // The clock: s_min·t ≤ σ(t) ≤ t up to the arrival, s_min the smallest scale of the run.
    let s_min = lim.samples.iter().map(|s| s.scale).fold(1.0, f64::min);
    for s in lim.samples.iter().filter(|s| s.t <= t_lim) {
        assert!(
            s_min * s.t <= s.clock && s.clock <= s.t,
            "clock {} at t = {}, s_min = {s_min}",
            s.clock,
            s.t
        );
    }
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

/// The share of the simulator's largest continuous step, ε_i/(2·max(|v_{i−1}|, |v_i|)), that the
/// generated continuous runs take (proofs/limits.md §2, N2). At the largest step the cart moves
/// ε_i/2 per step as it reaches p_i's neighbourhood, where the field turns at a rate of order
/// |v|/|a|, and RK4's error, fourth order in the step, has a large constant: step halving on the
/// drawn case of [`the_largest_step_leaves_the_unlimited_twin_beyond_the_bound`] puts the
/// unlimited run's error at 2.1e-5 m at 1 ms, 1.3e-6 m at 0.5 ms and 9.8e-8 m at 0.25 ms. A
/// quarter of the step divides it by 4⁴ = 256.
const STEP_SHARE: f64 = 0.25;

/// The RK4 step for a continuous run of `path`: 1 ms, or [`STEP_SHARE`] of the largest step the
/// simulator accepts ([`sordalen::sim::check_step`]), whichever is smaller.
fn continuous_step(path: &Path<'_, f64>) -> f64 {
    (2..path.len())
        .filter_map(|i| {
            let (leg, eps) = (path.leg(i)?, path.eps(i)?);
            Some(STEP_SHARE * eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs())))
        })
        .fold(1e-3, f64::min)
}

/// The simulated time after which an unlimited run of a generated path that has not arrived
/// fails [s] (tests/path_following.rs derives it for this domain).
const T_MAX: f64 = 1200.0;

/// ◇ How far, in every case in which neither run crosses 𝒟 ([`crosses_d`]), a limited run of a
/// generated moving path may lie from its unlimited twin at equal clocks [m]: measured worst
/// 2.4e-6 m over 1506 cases (three beyond [`CURVE_TOL`], where step halving puts the unlimited
/// run's own RK4 error at 2.7e-6 m); four times that. The test prints its worst.
const MOVING_PATH_GAP: f64 = 1e-5;

/// Whether the recorded continuous run `out` of `path` crosses the set 𝒟 = {x_e = 0, y_e ≠ 0} of
/// its point of attraction (proofs/limits.md §2): a recorded step whose two ends have the same
/// index I, neither in the alignment, and lie on opposite sides of the y axis of p_I (x_e < 0 at
/// one end and x_e ≥ 0 at the other, about p_I). a jumps there and the field with it, so a fixed
/// RK4 step across it is first order.
fn crosses_d(out: &Outcome, path: &Path<'_, f64>) -> bool {
    out.samples.windows(2).any(|w| {
        let aligning =
            |s: &Sample| matches!(s.phase, sordalen::Phase::Align | sordalen::Phase::Arrived);
        if w[0].index != w[1].index || aligning(&w[0]) || aligning(&w[1]) {
            return false;
        }
        let frame = sordalen::frame::Frame::new(path.pose(w[0].index).unwrap_or(path.goal()));
        (frame.error(&w[0].pose).x_e < 0.0) != (frame.error(&w[1].pose).x_e < 0.0)
    })
}

/// The continuous runs of a generated case: the unlimited run, its limited twin, and the time
/// bound T + L/v_max + Θ/ω_max. Checks on the way that every sample of the limited run is within
/// the velocity limits, that it arrives (within 3× the bound and 60 s), and that it switches to
/// the same waypoints in the same order.
fn continuous_twins(case: &LimitedCase) -> Result<(Outcome, Outcome, f64), TestCaseError> {
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
    continuous_twins_at(case, continuous_step(&path))
}

/// [`continuous_twins`] at the RK4 step `step`.
fn continuous_twins_at(
    case: &LimitedCase,
    step: f64,
) -> Result<(Outcome, Outcome, f64), TestCaseError> {
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
    let limits = Limits::none()
        .with_v_max(case.v_max)
        .and_then(|l| l.with_omega_max(case.omega_max))
        .expect("valid limits");
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let free = run_path(
        seq,
        case.near.start,
        &Settings::continuous(step).for_duration(T_MAX),
    )
    .expect("runs");
    let Some(t_free) = free.arrival_time else {
        return Err(TestCaseError::fail("the unlimited run does not arrive"));
    };
    let (length, turn) = length_and_turn(&free);
    let bound = t_free + length / case.v_max + turn / case.omega_max;
    let lim = run_path(
        seq.with_limits(limits),
        case.near.start,
        &Settings::continuous(step).for_duration(3.0 * bound + 60.0),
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

/// The worst gap at equal clocks among the cases that [`check_moving_case`] holds to
/// [`MOVING_PATH_GAP`], and the number of cases and of those it excludes.
#[derive(Debug, Default)]
struct MovingStats {
    cases: u32,
    crossing: u32,
    worst_gap: f64,
}

/// The checks of proofs/limits.md §2 on one generated moving path `case` (continuous): every
/// sample of the limited run within the limits, the same switches in the same order, the arrival
/// distance reached within T + L/v_max + Θ/ω_max, arrival; and, unless either run crosses 𝒟
/// ([`crosses_d`]), a gap at equal clocks of at most [`MOVING_PATH_GAP`].
fn check_moving_case(case: &LimitedCase, stats: &mut MovingStats) -> Result<(), TestCaseError> {
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
    check_moving_case_at(case, continuous_step(&path), stats)
}

/// [`check_moving_case`] at the RK4 step `step`.
fn check_moving_case_at(
    case: &LimitedCase,
    step: f64,
    stats: &mut MovingStats,
) -> Result<(), TestCaseError> {
    let (free, lim, bound) = continuous_twins_at(case, step)?;
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
    stats.cases += 1;
    // The time bound is on reaching the arrival distance: the alignment after it starts from the
    // heading there, which at the default √ε distance is the round-off of the error's direction
    // (ERRATA §D3).
    let reached = lim
        .samples
        .iter()
        .find(|s| matches!(s.phase, sordalen::Phase::Align | sordalen::Phase::Arrived))
        .map_or(f64::INFINITY, |s| s.t);
    prop_assert!(
        reached <= bound,
        "arrival distance at {} s, bound {} s",
        reached,
        bound
    );
    if crosses_d(&free, &path) || crosses_d(&lim, &path) {
        stats.crossing += 1;
        return Ok(());
    }
    let gap = max_gap_at_clock(&free.samples, &lim.samples);
    prop_assert!(gap <= MOVING_PATH_GAP, "gap {:e} m", gap);
    stats.worst_gap = stats.worst_gap.max(gap);
    Ok(())
}

/// Checks proofs/limits.md §2 over generated paths that never stop before p_n
/// ([`valid_moving_path_near_start`]), starts near p_1 and velocity limits (continuous): in every
/// case every sample is within the limits, the limited run switches to the same waypoints in the
/// same order, reaches the arrival distance within T + L/v_max + Θ/ω_max and arrives; in every
/// case in which neither run crosses 𝒟 of its point of attraction ([`crosses_d`]) it lies within
/// [`MOVING_PATH_GAP`] of the unlimited run at equal clocks.
#[test]
fn limited_paths_keep_the_unlimited_curve() {
    let stats = std::cell::RefCell::new(MovingStats::default());
    runner(96)
        .run(&limited_case(valid_moving_path_near_start()), |case| {
            check_moving_case(&case, &mut stats.borrow_mut())
        })
        .expect("property holds");
    let stats = stats.borrow();
    println!(
        "{} cases, {} crossing 𝒟; worst gap of the others {:e} m",
        stats.cases, stats.crossing, stats.worst_gap
    );
}

/// A generated moving case of the failing draws of [`limited_paths_keep_the_unlimited_curve`]:
/// one waypoint at the origin with speed `v` and neighbourhood `eps`, the goal (0.5, 0, 0), gains
/// γ, k, the start (x, y, 0), |v| ≤ 0.05 m/s, |ω| ≤ 0.2 rad/s (continuous, 1 ms).
fn switch_facing_back_case(v: f64, eps: f64, gamma: f64, k: f64, x: f64, y: f64) -> LimitedCase {
    use sordalen::Waypoint;
    let waypoints = vec![Waypoint::new(Pose::new(0.0, 0.0, 0.0), v, eps)];
    let gains = Gains::new(gamma, k).expect("valid gains");
    LimitedCase {
        near: NearStart {
            path: (waypoints, Pose::new(0.5, 0.0, 0.0), gains),
            start: Pose::new(x, y, 0.0),
        },
        v_max: 0.05,
        omega_max: 0.2,
        accel_max: 0.1,
        alpha_max: 0.5,
        period: 1e-3,
    }
}

/// Checks proofs/limits.md §2 on the first failing draw of
/// [`limited_paths_keep_the_unlimited_curve`]: a start 3.6 mm beside p_1, near its y axis, which
/// the start law turns round and brings into the ε-neighbourhood at rest facing back from p_n
/// (b1 = −0.79 about p_n). The jump of the switch was taken back as a speed bump, which the
/// cart's turn round pointed at p_n: the unlimited cart passed p_n at 0.13 m/s and ran 4.5 mm
/// past it, the limited one 3.8 cm, and their gap was 3.8e-2 m. Now neither run crosses 𝒟, both
/// keep every check of [`check_moving_case`], and the gap is within [`MOVING_PATH_GAP`].
#[test]
fn a_switch_at_rest_facing_back_keeps_the_unlimited_curve() {
    let case = switch_facing_back_case(
        0.590247616574459,
        0.004541973526338113,
        1.4756190414361474,
        3.9460752770900416,
        0.000556829396235108,
        0.003590844033649504,
    );
    let mut stats = MovingStats::default();
    check_moving_case(&case, &mut stats).expect("the checks of §2 hold");
    assert_eq!(stats.crossing, 0, "a run crosses 𝒟");
    println!("gap {:e} m", stats.worst_gap);
}

/// Checks proofs/limits.md §2 on the second failing draw of
/// [`limited_paths_keep_the_unlimited_curve`]: a start 6.8 mm beside p_1 (ε = 10 mm), which
/// switched at rest facing back from p_n (gap 1.4e-2 m before the jump of such a switch was taken
/// back as g·a). Neither run crosses 𝒟, both keep every check of [`check_moving_case`], and the
/// gap is within [`MOVING_PATH_GAP`].
#[test]
fn a_second_switch_at_rest_facing_back_keeps_the_unlimited_curve() {
    let case = switch_facing_back_case(
        0.6740877392837111,
        0.010000000000000004,
        3.1085794868797683,
        3.336678007267494,
        0.0003784313443012845,
        0.006779133583685106,
    );
    let mut stats = MovingStats::default();
    check_moving_case(&case, &mut stats).expect("the checks of §2 hold");
    assert_eq!(stats.crossing, 0, "a run crosses 𝒟");
    println!("gap {:e} m", stats.worst_gap);
}

/// Checks proofs/limits.md §2 (Not claimed N1): a run that crosses 𝒟 is not held to
/// [`MOVING_PATH_GAP`]. A generated start 2.5 cm beside p_1 (ε = 4.2 mm) that the start law
/// brings across p_1's y axis 6.7 mm beside it, where a jumps from +1.05e-2 m to −1.05e-2 m and
/// v from 0.013 to 0.020 m/s: both runs cross 𝒟 ([`crosses_d`]), each in its own fixed step, and
/// their gap at equal clocks is 2.6e-5 m, beyond the bound; every other check of
/// [`check_moving_case`] holds.
#[test]
fn a_run_across_d_leaves_the_unlimited_curve_beyond_the_bound() {
    use sordalen::Waypoint;
    let waypoints = vec![Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        0.8486566053194838,
        0.00421669441196382,
    )];
    let goal = Pose::new(0.26656876845659466, 0.34236085591918575, 1.8184580828697319);
    let gains = Gains::new(2.3242347359417983, 0.5651319301420454).expect("valid gains");
    let case = LimitedCase {
        near: NearStart {
            path: (waypoints, goal, gains),
            start: Pose::new(
                0.00018472790876542425,
                0.024636079924845414,
                -0.14043308083574857,
            ),
        },
        v_max: 0.932471017060752,
        omega_max: 0.2,
        accel_max: 0.1,
        alpha_max: 0.5,
        period: 1e-3,
    };
    let mut stats = MovingStats::default();
    check_moving_case(&case, &mut stats).expect("the other checks of §2 hold");
    assert_eq!(stats.crossing, 1, "the runs cross 𝒟");
    let (free, lim, _) = continuous_twins(&case).expect("runs");
    let gap = max_gap_at_clock(&free.samples, &lim.samples);
    println!("gap {gap:e} m");
    assert!(gap > MOVING_PATH_GAP, "gap {gap:e} m");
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
/// [`reach_rounding`]), and the first sample's command is zero; every run arrives, within
/// [`SAMPLED_ARRIVAL_FACTOR`] of the time bound of its unlimited twin plus the ramp times; ◇ the
/// heading error never crosses 0 during the alignment ([`alignment_overshoots`]); and from its
/// arrival on (run on for 10 s more) the command is zero within the samples the acceleration
/// limits need to bring it there.
#[test]
fn sampled_limits_are_hard_and_runs_arrive() {
    runner(48)
        .run(&limited_case(valid_path_near_start()), |case| {
            let (waypoints, goal, gains) = &case.near.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let limits = Limits::none()
                .with_v_max(case.v_max)
                .and_then(|l| l.with_omega_max(case.omega_max))
                .and_then(|l| l.with_accel_max(case.accel_max))
                .and_then(|l| l.with_alpha_max(case.alpha_max))
                .expect("valid limits");
            let seq = Sequencer::new(path, Config::default()).expect("valid");
            let free = run_path(
                seq,
                case.near.start,
                &Settings::sampled(case.period).for_duration(T_MAX),
            )
            .expect("runs");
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
                &Settings::sampled(case.period).for_duration(bound + 10.0),
            )
            .expect("runs");
            check_velocity_limits(&lim, &limits)?;
            check_acceleration_limits(&lim, &limits)?;
            prop_assert_eq!(
                lim.samples[0].command,
                Command::default(),
                "the first command"
            );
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
            prop_assert!(
                !alignment_overshoots(&lim, goal),
                "the heading error crosses 0 in the alignment"
            );
            Ok(())
        })
        .expect("property holds");
}

/// A desired command, a previous one within the velocity limits, a period and all four limits
/// (v in ±3 m/s, ω in ±6 rad/s, the limits and periods of [`limited_case`]), the previous command
/// drawn within two reaches of s₀ times the desired one, s₀ ∈ [0, 1], so that both cases of
/// proofs/limits.md §3 are frequent.
/// Five drawn numbers.
type Five = (f64, f64, f64, f64, f64);

fn apply_case() -> impl Strategy<Value = (Command<f64>, Command<f64>, f64, Limits<f64>)> {
    (
        (
            -3.0..=3.0f64,
            -6.0..=6.0f64,
            0.0..=1.0f64,
            -2.0..=2.0f64,
            -2.0..=2.0f64,
        ),
        (0.05..=1.0, 0.2..=3.0, 0.1..=5.0, 0.5..=20.0, 1e-3..=2e-2),
    )
        .prop_map(
            |((v, omega, s0, nv, nw), (v_max, omega_max, a_max, alpha_max, h)): (Five, Five)| {
                let limits = Limits::none()
                    .with_v_max(v_max)
                    .and_then(|l| l.with_omega_max(omega_max))
                    .and_then(|l| l.with_accel_max(a_max))
                    .and_then(|l| l.with_alpha_max(alpha_max))
                    .expect("valid limits");
                let previous = Command {
                    v: (s0 * v + nv * a_max * h).clamp(-v_max, v_max),
                    omega: (s0 * omega + nw * alpha_max * h).clamp(-omega_max, omega_max),
                };
                (Command { v, omega }, previous, h, limits)
            },
        )
}

/// The grid of [`limits_keep_the_curvature_where_a_scale_is_within_reach`] on [0, s(u)].
const SCALE_GRID: u32 = 1000;

/// Checks proofs/limits.md §3: `Limits::apply` keeps the curvature where it can. Over desired
/// commands u, previous commands p within the velocity limits, periods h and all four limits
/// ([`apply_case`]): where some scale s of a grid of [`SCALE_GRID`] steps on [0, s(u)] has
/// |s v − p_v| and |s ω − p_ω| within a_max·h and α_max·h (by a margin of 1e-9 of the reach), the
/// result keeps the curvature, with a scale at least the largest such s and at most s(u), and its
/// command is the scale times u; wherever it keeps the curvature the command is the scale times
/// u and within reach of p (to the rounding of [`reach_rounding`]).
#[test]
fn limits_keep_the_curvature_where_a_scale_is_within_reach() {
    runner(256)
        .run(&apply_case(), |(u, p, h, limits)| {
            let out = limits.apply(u, p, h);
            let s_u = limits.scale(u);
            let (rv, rw) = (
                limits.accel_max().expect("set") * h,
                limits.alpha_max().expect("set") * h,
            );
            let within = |s: f64| {
                (s * u.v - p.v).abs() <= rv * (1.0 - 1e-9)
                    && (s * u.omega - p.omega).abs() <= rw * (1.0 - 1e-9)
            };
            let best = (0..=SCALE_GRID)
                .map(|j| s_u * f64::from(j) / f64::from(SCALE_GRID))
                .filter(|&s| within(s))
                .fold(None, |b: Option<f64>, s| Some(b.map_or(s, |b| b.max(s))));
            if let Some(best) = best {
                prop_assert!(out.curvature_kept, "s = {best} is within reach");
                prop_assert!(
                    out.scale >= best * (1.0 - 4.0 * f64::EPSILON) && out.scale <= s_u,
                    "scale {} against the grid's {best} and s(u) = {s_u}",
                    out.scale
                );
            }
            if out.curvature_kept {
                let c = out.command;
                let off = |x: f64, d: f64, q: f64, r: f64| {
                    (x - out.scale * d).abs() <= reach_rounding(q, r.max((out.scale * d).abs()))
                };
                prop_assert!(
                    off(c.v, u.v, p.v, rv) && off(c.omega, u.omega, p.omega, rw),
                    "{c:?} is not {} × {u:?}",
                    out.scale
                );
                prop_assert!(
                    (c.v - p.v).abs() <= rv + reach_rounding(p.v, rv)
                        && (c.omega - p.omega).abs() <= rw + reach_rounding(p.omega, rw),
                    "{c:?} out of reach of {p:?}"
                );
            }
            Ok(())
        })
        .expect("property holds");
}

/// Whether the heading error θ_e about `goal` of the sampled run `out` crosses 0 during the
/// alignment (proofs/limits.md §3): two consecutive samples in the alignment with θ_e of opposite
/// signs less than π apart (a crossing of 0, not the wrap at ±π).
fn alignment_overshoots(out: &Outcome, goal: &Pose<f64>) -> bool {
    let frame = sordalen::frame::Frame::new(*goal);
    let headings: Vec<f64> = out
        .samples
        .iter()
        .filter(|s| s.phase == sordalen::Phase::Align)
        .map(|s| frame.error(&s.pose).theta_e)
        .collect();
    headings
        .windows(2)
        .any(|w| w[0] * w[1] < 0.0 && (w[0] - w[1]).abs() < std::f64::consts::PI)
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
            start,
            &Settings::continuous(1e-3).for_duration(20.0),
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
    let path = Path::new(&waypoints, goal, corridor_gains()).expect("valid path");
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
    let curve: Vec<Pose<f64>> = run_path(
        seq.with_limits(velocity),
        start,
        &Settings::continuous(1e-3).for_duration(200.0),
    )
    .expect("runs")
    .samples
    .iter()
    .map(|s| s.pose)
    .collect();
    let poses = |o: &Outcome| o.samples.iter().map(|s| s.pose).collect::<Vec<_>>();
    let limited = run_path(
        seq.with_limits(all),
        start,
        &Settings::sampled(0.02).for_duration(200.0),
    )
    .expect("runs");
    check_velocity_limits(&limited, &all).expect("within the velocity limits");
    check_acceleration_limits(&limited, &all).expect("within the acceleration limits");
    assert!(limited.arrival_time.is_some(), "no arrival");
    let bend = max_distance_to_polygon(&curve, &poses(&limited));
    let free = run_path(seq, start, &Settings::sampled(0.02).for_duration(200.0)).expect("runs");
    let scaled = run_path(
        seq.with_limits(velocity),
        start,
        &Settings::sampled(0.02).for_duration(200.0),
    )
    .expect("runs");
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
/// min(k, √(α_max/|α|)) it arrives, every sample is within the four limits, the first command is
/// zero, and ◇ the heading error does not cross 0 in the alignment ([`alignment_overshoots`]).
#[test]
fn a_slow_angular_limit_does_not_swing_at_the_goal() {
    use sordalen::Waypoint;
    let waypoints = [Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        0.1,
        0.010000000000000004,
    )];
    let gains = Gains::new(2.9152593853328606, 3.6509292262797524).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(0.5, 0.0, 0.0), gains).expect("valid path");
    let limits = Limits::none()
        .with_v_max(0.9021984433252753)
        .and_then(|l| l.with_omega_max(1.7626138500923514))
        .and_then(|l| l.with_accel_max(1.3025005518869965))
        .and_then(|l| l.with_alpha_max(0.5))
        .expect("valid limits");
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let start = Pose::new(0.0, 0.0, -0.2927330021377556);
    let out = run_path(
        seq.with_limits(limits),
        start,
        &Settings::sampled(1e-3).for_duration(60.0),
    )
    .expect("runs");
    check_velocity_limits(&out, &limits).expect("within the velocity limits");
    check_acceleration_limits(&out, &limits).expect("within the acceleration limits");
    assert_eq!(
        out.samples[0].command,
        Command::default(),
        "the first command"
    );
    assert!(
        !alignment_overshoots(&out, &Pose::new(0.5, 0.0, 0.0)),
        "the heading error crosses 0 in the alignment"
    );
    let t = out.arrival_time.expect("arrives");
    println!("arrives at {t} s");
}

/// The drawn case of [`a_fast_pass_by_a_small_neighbourhood_keeps_the_unlimited_curve`] and
/// [`the_largest_step_leaves_the_unlimited_twin_beyond_the_bound`]: p_1 at the origin, p_2 with
/// ε = 1.46 mm passed at 0.726 m/s and then a turn of 2.4 rad onto the 3.8 m line through p_3 … p_n,
/// γ = 0.5, k = 1.2, the start at p_1, |v| ≤ 0.05 m/s, |ω| ≤ 0.2 rad/s.
fn fast_pass_case() -> LimitedCase {
    use sordalen::Waypoint;
    let point = |x, y, theta, v, eps| Waypoint::new(Pose::new(x, y, theta), v, eps);
    let line = -0.8191745760046723;
    let waypoints = vec![
        point(0.0, 0.0, 0.0, 0.1, 0.010000000000000004),
        point(
            0.31967535082836235,
            0.31752634940654345,
            1.5640512309378618,
            0.7255693732779172,
            0.0014600426408876755,
        ),
        point(
            0.6827462159239561,
            0.45936759530180793,
            line,
            0.1,
            0.010000000000000004,
        ),
        point(
            2.5935505653619906,
            -1.585081865495247,
            line,
            0.1,
            0.010000000000000004,
        ),
        point(
            2.934962805423957,
            -1.9503730949764246,
            line,
            0.1,
            0.010000000000000004,
        ),
    ];
    let goal = Pose::new(3.2763750454859233, -2.315664324457602, line);
    let gains = Gains::new(0.5, 1.2001311526128702).expect("valid gains");
    LimitedCase {
        near: NearStart {
            path: (waypoints, goal, gains),
            start: Pose::new(0.0, 0.0, 0.0),
        },
        v_max: 0.05,
        omega_max: 0.2,
        accel_max: 0.1,
        alpha_max: 0.5,
        period: 1e-3,
    }
}

/// Checks proofs/limits.md §2 on a failing draw of [`limited_paths_keep_the_unlimited_curve`]
/// (gap 2.1e-5 m at 1 ms, N2): p_2 (ε = 1.46 mm) passed at 0.726 m/s, where the simulator's
/// largest step is 1.006 ms. At [`STEP_SHARE`] of it (0.25 ms) neither run crosses 𝒟, both keep
/// every check of [`check_moving_case`], and the gap is 1.0e-7 m, within [`MOVING_PATH_GAP`].
#[test]
fn a_fast_pass_by_a_small_neighbourhood_keeps_the_unlimited_curve() {
    let case = fast_pass_case();
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid path");
    assert!((continuous_step(&path) - 2.515e-4).abs() < 1e-7, "the step");
    let mut stats = MovingStats::default();
    check_moving_case(&case, &mut stats).expect("the checks of §2 hold");
    assert_eq!(stats.crossing, 0, "a run crosses 𝒟");
    println!("gap {:e} m", stats.worst_gap);
}

/// Checks proofs/limits.md §2 (Not claimed N2): the twins at the simulator's largest step are not
/// held to [`MOVING_PATH_GAP`]. The case of
/// [`a_fast_pass_by_a_small_neighbourhood_keeps_the_unlimited_curve`] at 1 ms (the largest step
/// 1.006 ms): the unlimited run reaches p_2's neighbourhood 4.5e-6 rad off in heading, which the
/// 3.8 m line after the turn carries to a gap of 2.1e-5 m, beyond the bound. The unlimited run at
/// an eighth of the step lies as far (2.1e-5 m) from the unlimited one at 1 ms, and within 5.6e-9
/// m of the limited one (within [`CURVE_TOL`]): the gap is the unlimited run's own RK4 error.
/// Neither run crosses 𝒟 and every other check of [`check_moving_case`] holds.
#[test]
fn the_largest_step_leaves_the_unlimited_twin_beyond_the_bound() {
    let case = fast_pass_case();
    let (waypoints, goal, gains) = &case.near.path;
    let path = Path::new(waypoints, *goal, *gains).expect("valid path");
    let step = 1e-3;
    let mut stats = MovingStats::default();
    let checked = check_moving_case_at(&case, step, &mut stats);
    assert!(
        matches!(&checked, Err(TestCaseError::Fail(r)) if r.message().starts_with("gap")),
        "only the gap fails: {checked:?}"
    );
    let (free, lim, _) = continuous_twins_at(&case, step).expect("runs");
    assert!(
        !crosses_d(&free, &path) && !crosses_d(&lim, &path),
        "crosses 𝒟"
    );
    let gap = max_gap_at_clock(&free.samples, &lim.samples);
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let fine = run_path(
        seq,
        case.near.start,
        &Settings::continuous(step / 8.0).for_duration(T_MAX),
    )
    .expect("runs");
    let own = max_gap_at_clock(&fine.samples, &free.samples);
    let limited = max_gap_at_clock(&fine.samples, &lim.samples);
    println!("gap {gap:e} m; the unlimited run's own {own:e} m, the limited run's {limited:e} m");
    assert!(gap > MOVING_PATH_GAP, "gap {gap:e} m");
    assert!(own > MOVING_PATH_GAP, "the unlimited run {own:e} m off");
    assert!(limited <= CURVE_TOL, "the limited run {limited:e} m off");
}
