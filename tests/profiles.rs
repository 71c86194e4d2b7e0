//! The default rules of the sequencer, [`ProfileFrom::Switch`] with [`TerminalLaw::Cruise`]
//! (proofs/profiles.md), against the printed ones ([`Config::paper`], proofs/ERRATA.md §D1–§D4):
//! speed continuity at every switch and phase change, no stall, arrival, and the time of the
//! terminal approach. Runs are a user's own loop (`Sequencer::step` at every sample,
//! `Pose::advance` between) at 1 kHz, and `sim::run_path` in continuous time.

mod common;

use common::fixtures::shipped;
use common::strategies::*;
use common::user_loop::UserLoop;
use core::f64::consts::PI;
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::path::{Leg, Profile};
use sordalen::scenario::Scenario;
use sordalen::sequencer::{
    Config, ConfigError, Phase, ProfileFrom, SpeedScale, TerminalLaw, cruise_factor, stop_gain,
};
use sordalen::sim::{Mode, Settings, run_path};
use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, circle, error_frame};

/// The sample period of a user's loop [s]: 1 kHz, the target rate.
const H: f64 = 1e-3;

/// The requirement on |Δv| between consecutive 1 ms samples across a switch or a phase change
/// [m/s] (the robot-ready issue's target).
const JUMP_REQUIRED: f64 = 1e-3;

/// The requirement: v = 0 (|v| ≤ [`STALL_SPEED`]) for this long outside a stand-still or the
/// alignment is a stall [s].
const STALL_TIME: f64 = 0.2;

/// A speed this small counts as standing [m/s]: far below the smallest speed the laws command
/// while moving (`stop_speed` = 1e-4 at a stop, γ·|a| ≥ 0.5·1.5e-8 only at the arrival distance,
/// which ends in the alignment).
const STALL_SPEED: f64 = 1e-9;

/// The requirement on the terminal approach: at most this multiple of the reference time.
const TERMINAL_RATIO_REQUIRED: f64 = 1.5;

/// Trajectory-level proptest cases: each case runs a whole path at 1 kHz (≈ 10 ms).
const TRAJECTORY_CASES: u32 = 128;

/// The time after which a run that has not arrived fails [s]: the bound T_MAX of
/// tests/path_following.rs (1200 s) for the same generated domain.
const T_MAX: f64 = 1200.0;

/// After arrival the loop runs on for this long, to see that the command stays zero [s].
const AFTER_ARRIVAL: f64 = 5.0;

/// A runner of `default` cases (`PROPTEST_CASES` overrides) recording failures beside this file.
fn runner(default: u32) -> TestRunner {
    common::runner(default, file!())
}

/// One sample of a user's loop.
#[derive(Debug, Clone, Copy)]
struct Sample {
    t: f64,
    pose: Pose<f64>,
    v: f64,
    omega: f64,
    index: usize,
    phase: Phase,
    /// max(|v(0)|, |v_{i−1}|, |v_i|) of the live leg's profile (proofs/profiles.md §6).
    profile_max: f64,
}

/// A user's loop: `Sequencer::step(t, &q)` at period `h`, the command held for one period
/// (`Pose::advance`), until `AFTER_ARRIVAL` after arrival or `t_max`.
fn user_loop(mut seq: Sequencer<'_, f64>, start: Pose<f64>, h: f64, t_max: f64) -> Vec<Sample> {
    let mut out = Vec::new();
    let mut arrived_at = None;
    let mut run = UserLoop::new(&mut seq, start, h);
    loop {
        let t = run.t_next();
        if t > t_max || arrived_at.is_some_and(|a| t > a + AFTER_ARRIVAL) {
            break;
        }
        let s = run.sample();
        let (q, step) = (s.pose, s.step);
        if step.phase == Phase::Arrived && arrived_at.is_none() {
            arrived_at = Some(t);
        }
        let profile_max = run.controller().leg().map_or(0.0, |leg| {
            let mid = match leg.profile {
                Profile::Cubics { v_mid, .. } => v_mid.abs(),
                _ => 0.0,
            };
            leg.v_prev.abs().max(leg.v_next.abs()).max(mid)
        });
        out.push(Sample {
            t,
            pose: q,
            v: step.command.v,
            omega: step.command.omega,
            index: step.index,
            phase: step.phase,
            profile_max,
        });
    }
    out
}

/// What a run violated of the robot-ready criteria, if anything.
fn robot_ready(samples: &[Sample], goal: &Pose<f64>) -> Result<(), String> {
    let arrival = samples
        .iter()
        .position(|s| s.phase == Phase::Arrived)
        .ok_or_else(|| "no arrival".to_owned())?;
    for s in &samples[arrival..] {
        if s.v != 0.0 || s.omega != 0.0 {
            return Err(format!("a command after arrival at t = {}: {s:?}", s.t));
        }
    }
    let end = samples[arrival].pose;
    let e = error_frame(&end, goal);
    if e.x_e.hypot(e.y_e) > 1e-6 || e.theta_e.abs() > 1e-6 {
        return Err(format!("arrived at {end:?}, not at {goal:?}"));
    }
    for w in samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if (a.phase != b.phase || a.index != b.index) && (b.v - a.v).abs() > JUMP_REQUIRED {
            return Err(format!(
                "v jumps by {:e} at t = {} ({:?} I = {} → {:?} I = {})",
                b.v - a.v,
                b.t,
                a.phase,
                a.index,
                b.phase,
                b.index
            ));
        }
    }
    for s in samples {
        if matches!(s.phase, Phase::Transit | Phase::Overrun)
            && s.v.abs() > s.profile_max * (1.0 + 4.0 * f64::EPSILON)
        {
            return Err(format!(
                "|v| = {} above the profile's {} at t = {}",
                s.v, s.profile_max, s.t
            ));
        }
    }
    let mut still_since: Option<f64> = None;
    for s in samples {
        let exempt = matches!(s.phase, Phase::StandStill | Phase::Align | Phase::Arrived);
        if s.v.abs() <= STALL_SPEED && !exempt {
            let since = *still_since.get_or_insert(s.t);
            if s.t - since >= STALL_TIME {
                return Err(format!(
                    "stalls from t = {since} ({:?}, I = {})",
                    s.phase, s.index
                ));
            }
        } else {
            still_since = None;
        }
    }
    Ok(())
}

/// A generated path with a start within 5 cm and 0.3 rad of p_1 (or exactly at p_1).
fn path_and_start() -> impl Strategy<Value = (PathData, Pose<f64>)> {
    let offset = prop_oneof![
        1 => Just((0.0, 0.0, 0.0)),
        3 => (0.0..=0.05, -PI..=PI, -0.3..=0.3),
    ];
    (valid_path(), offset).prop_map(|(data, (r, dir, dth))| {
        let p1 = data.0[0].pose;
        let start = Pose::new(p1.x + r * dir.cos(), p1.y + r * dir.sin(), p1.theta + dth);
        (data, start)
    })
}

const PATH_SCENARIOS: [&str; 3] = ["corridor.toml", "cusp.toml", "stand_still.toml"];

// ---------------------------------------------------------------------------------------------
// §4 Continuity, no stall, arrival.

/// Checks proofs/profiles.md §4: on every shipped path scenario, in a user's loop at 1 kHz and
/// in continuous time, the default rules arrive, never stall, never jump v by more than
/// [`JUMP_REQUIRED`] = 1e-3 m/s between samples across a switch or a phase change (◇ the
/// requirement), and command exactly zero after arrival; in continuous time
/// |v(t⁺) − v(t⁻)| ≤ [`SWITCH_ROUNDING`]·(|v(t⁻)| + |v(t⁺)|) at every switch, except off a
/// stop left at rest (into its stand-still or onto the reversed leg), where it is at most
/// `stop_speed`.
#[test]
fn shipped_paths_are_robot_ready() {
    for name in PATH_SCENARIOS {
        let scenario = shipped(name);
        let path = scenario.path().expect("a path scenario");
        let goal = path.goal();
        let seq = Sequencer::new(path, scenario.config()).expect("valid");
        let samples = user_loop(seq, scenario.start(), H, T_MAX);
        if let Err(e) = robot_ready(&samples, &goal) {
            panic!("{name}, user's loop at 1 kHz: {e}");
        }
        let settings = Settings::continuous(H).for_duration(120.0);
        let out = run_path(seq, scenario.start(), &settings).expect("valid settings");
        assert!(out.arrival_time.is_some(), "{name}, continuous: no arrival");
        let stop_speed = scenario.config().stop_speed;
        for s in &out.switches {
            let jump = (s.v_after - s.v_before).abs();
            let allowed = if leaves_a_stop_at_rest(&path, s.to_index) {
                stop_speed
            } else {
                SWITCH_ROUNDING * (s.v_before.abs() + s.v_after.abs())
            };
            assert!(
                jump <= allowed,
                "{name}, continuous: {s:?} (allowed {allowed:e})"
            );
        }
    }
}

/// |v(t⁺) − v(t⁻)| at a continuous-time switch, relative to |v(t⁻)| + |v(t⁺)|, except off a
/// stop left at rest (there at most `stop_speed`): the new profile starts at the speed commanded at
/// the switch, `cubic(v_s, ·, 0)` = v_s exactly, and a blend or bump returns v_law(0⁺) + (v_s −
/// v_law(0⁺)) (proofs/profiles.md §1, §2), a few roundings; 8ε covers them.
const SWITCH_ROUNDING: f64 = 8.0 * EPSILON;

const EPSILON: f64 = f64::EPSILON;

/// Checks proofs/profiles.md §4: on generated paths with stops, cusps and stand-stills, from
/// starts at and near p_1, the default rules in a user's loop at 1 kHz arrive within 1e-6 m and
/// rad, never stall, never jump v by more than 1e-3 m/s across a switch or a phase change, keep
/// |v| ≤ max(|v(0)|, |v_{i−1}|, |v_i|) on the profile phases (§6), and command exactly zero after
/// arrival.
#[test]
fn generated_paths_are_robot_ready() {
    runner(TRAJECTORY_CASES)
        .run(&path_and_start(), |((waypoints, goal, gains), start)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let seq = Sequencer::new(path, Config::default()).expect("valid");
            let samples = user_loop(seq, start, H, T_MAX);
            robot_ready(&samples, &goal).map_err(TestCaseError::fail)
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// §1 The cubic from the switch.

/// Checks proofs/profiles.md §1: at every switch onto a moving leg the live profile starts at
/// the speed commanded just before it (at 0 off a stop left at rest, §3) and its cubics cover the
/// arc length measured there, so that the command at the switch sample equals the one before it
/// (to rounding).
#[test]
fn cubic_starts_at_the_switch_speed_and_covers_the_measured_arc() {
    runner(TRAJECTORY_CASES)
        .run(&path_and_start(), |((waypoints, goal, gains), start)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let mut seq = Sequencer::new(path, Config::default()).expect("valid");
            let mut run = UserLoop::new(&mut seq, start, H);
            let mut v_last = 0.0;
            for _ in 0..(T_MAX / H) as usize {
                let s = run.sample();
                let (q, step) = (s.pose, s.step);
                if step.switch.is_some() {
                    let leg = *run.controller().leg().expect("a leg after a switch");
                    if let (
                        Profile::Cubics {
                            v_mid,
                            tau_a,
                            tau_f,
                        },
                        0.0,
                    ) = (leg.profile, leg.dwell)
                    {
                        let a = circle::eval(&error_frame(&q, &leg.target)).a;
                        // Off a stop left at rest the leg starts from rest (§3).
                        let v_s = if leaves_a_stop_at_rest(&path, step.index) {
                            0.0
                        } else {
                            v_last
                        };
                        prop_assert_eq!(leg.v_prev, v_s, "the cubic starts at v(t⁻)");
                        // The distance the two cubics cover: each its duration times its mean.
                        let covered = tau_a * (v_s + v_mid) / 2.0
                            + (tau_f - tau_a) * (v_mid + leg.v_next) / 2.0;
                        prop_assert!(
                            0.0 <= tau_a && tau_a < tau_f,
                            "τ_a = {tau_a}, τ_f = {tau_f}"
                        );
                        prop_assert!(
                            (covered + a).abs() <= 16.0 * f64::EPSILON * a.abs(),
                            "covers {covered}, measured a = {a}"
                        );
                        prop_assert!((step.command.v - v_s).abs() <= 4.0 * f64::EPSILON);
                    }
                }
                if step.phase == Phase::Arrived {
                    break;
                }
                v_last = step.command.v;
            }
            Ok(())
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// §5 The cruise terminal law.

/// Checks proofs/profiles.md §5: the factor f = ψ_w(x)/x of the cruise law is 1 (eq. (14)) for
/// x ≤ 1 − w and 1/x (cruise) for x ≥ 1 + w; ψ_w = x·f is continuous with a continuous slope,
/// concave, and between min(x, 1) − w/4 and min(x, 1).
#[test]
fn cruise_saturation_is_c1_and_between_its_limbs() {
    proptest!(|(w in 1e-3..=0.5_f64, x in 0.0..=4.0_f64)| {
        let psi = |x: f64| x * cruise_factor(x, w);
        let p = psi(x);
        prop_assert!(p <= x.min(1.0) + 1e-15 && p >= x.min(1.0) - w / 4.0 - 1e-15, "ψ({x}) = {p}");
        if x <= 1.0 - w {
            prop_assert_eq!(cruise_factor(x, w), 1.0);
        }
        if x >= 1.0 + w {
            prop_assert!((p - 1.0).abs() <= f64::EPSILON, "ψ({x}) = {p}");
        }
        // The slope by central differences: within [0, 1], and continuous at the joints.
        let d = 1e-7;
        let slope = (psi(x + d) - psi((x - d).max(0.0))) / (x + d - (x - d).max(0.0));
        prop_assert!((-1e-6..=1.0 + 1e-6).contains(&slope), "ψ'({x}) = {slope}");
    });
    for w in [1e-3, 0.1, 0.5] {
        for joint in [1.0 - w, 1.0 + w] {
            let psi = |x: f64| x * cruise_factor(x, w);
            let d = 1e-9;
            let left = (psi(joint) - psi(joint - d)) / d;
            let right = (psi(joint + d) - psi(joint)) / d;
            assert!(
                (left - right).abs() < 1e-5,
                "w = {w}, x = {joint}: {left} vs {right}"
            );
        }
    }
}

/// A last leg from a cubic: p_1 (at rest, where the cart starts) → p_2 (speed `v`, accuracy
/// `eps`) along a line of 1 m, then p_2 → p_3 along a leg of arc length `length` and turn `turn`.
fn last_leg_path(v: f64, eps: f64, length: f64, turn: f64) -> (Vec<Waypoint<f64>>, Pose<f64>) {
    let sigma = v.signum();
    let poses = path_poses(
        Pose::new(0.0, 0.0, 0.0),
        &[(sigma, 1.0, 0.0), (sigma, length, turn)],
    );
    (
        vec![
            Waypoint::new(poses[0], 0.0, 1e-3),
            Waypoint::new(poses[1], v, eps),
        ],
        poses[2],
    )
}

/// The reference time of the terminal approach [s]: the fastest approach from arc length `a`
/// with |v| ≤ `v`, decaying at rate γ: cruise at |v| until |a| = |v|/γ, then the exponential
/// a(t) = (|v|/γ)e^{−γt} down to the arrival distance `r`.
fn terminal_reference(a: f64, v: f64, gamma: f64, r: f64) -> f64 {
    let knee = v / gamma;
    (a.abs() - knee).max(0.0) / v + (a.abs().min(knee) / r).ln() / gamma
}

/// The terminal approach of the last-leg path: time from the last switch to the arrival
/// distance (where the alignment starts) over the reference time from the state at that switch.
fn terminal_ratio(
    config: Config<f64>,
    gains: Gains<f64>,
    v: f64,
    eps: f64,
    len: f64,
    turn: f64,
) -> f64 {
    let (time, reference, _) = terminal_times(config, gains, v, eps, len, turn);
    time / reference
}

/// The terminal approach of the last-leg path: the time from the last switch to the arrival
/// distance, the reference time from the state at that switch, and the largest relative growth
/// of |a| about p_n from one sample of the terminal leg to the next (≤ 0 when |a| never grows).
fn terminal_times(
    config: Config<f64>,
    gains: Gains<f64>,
    v: f64,
    eps: f64,
    len: f64,
    turn: f64,
) -> (f64, f64, f64) {
    let (waypoints, goal) = last_leg_path(v, eps, len, turn);
    let path = Path::new(&waypoints, goal, gains).expect("a valid last leg");
    let seq = Sequencer::new(path, config).expect("valid");
    let samples = user_loop(seq, waypoints[0].pose, H, 2000.0);
    let switch = samples
        .iter()
        .position(|s| s.index == 3)
        .expect("the last switch");
    // The approach ends at the arrival distance, where the alignment starts.
    let arrival = samples
        .iter()
        .position(|s| matches!(s.phase, Phase::Align | Phase::Arrived))
        .expect("arrives");
    let s = samples[switch];
    let a = circle::eval(&error_frame(&s.pose, &goal)).a;
    let time = samples[arrival].t - s.t;
    let growth = samples[switch..=arrival]
        .windows(2)
        .map(|w| {
            let a0 = circle::eval(&error_frame(&w[0].pose, &goal)).a.abs();
            let a1 = circle::eval(&error_frame(&w[1].pose, &goal)).a.abs();
            (a1 - a0) / a0
        })
        .fold(f64::NEG_INFINITY, f64::max);
    let reference = terminal_reference(a, v.abs(), gains.gamma(), config.arrival_distance);
    (time, reference, growth)
}

/// The excess of the cruise law's terminal approach over the fastest one, in units of 1/γ
/// (proofs/profiles.md §5 (f)): c_w = ∫_{1−w}^{1+w} dx/ψ_w − w − ln(1/(1 − w)) increases with w and is
/// 0.0533 at w = 1/2, the largest w the law uses.
const CRUISE_EXCESS: f64 = 0.054;

/// The rounding allowed in |a| between two samples of the terminal leg, relative: |a| is
/// evaluated by the circle map to a few ulps (proofs/circle-map.md §6), 8ε covers two of them.
const A_ROUNDING: f64 = 8.0 * f64::EPSILON;

/// Checks proofs/profiles.md §5: (f) on the nominal arc (b1 ≡ 1: straight last legs along the x
/// axis, the cart started at p_1 on it, so y_e = 0 and α = 0 exactly) the cruise law reaches the
/// arrival distance r at most T_ref + [`CRUISE_EXCESS`]/γ after the last switch, in a user's loop
/// at 1 kHz (plus 2h for the two samples that bracket the switch and the arrival), T_ref the
/// fastest approach with |v| ≤ |v_{n−1}| decaying at rate γ; and (d) |a| about p_n does not grow
/// from one sample to the next on the terminal leg (to [`A_ROUNDING`]). γ ∈ [1, 4],
/// |v_{n−1}| ∈ [0.1, 1], |d_{n−1}| ≤ 2 with γ|d_{n−1}| > |v_{n−1}|, forward and reversing.
#[test]
fn terminal_cruise_on_the_nominal_arc_is_within_0_054_over_gamma_of_the_fastest() {
    let leg = (
        1.0..=4.0_f64,
        0.1..=1.0_f64,
        sign(),
        0.0..=1.0_f64,
        1e-3..=1e-2_f64,
    );
    let worst = std::cell::Cell::new(f64::NEG_INFINITY);
    runner(64)
        .run(&leg, |(gamma, speed, sigma, u, eps)| {
            let low = speed / gamma + 2.0 * eps;
            let length = low + u * (2.0 - low).max(0.0);
            let gains = Gains::new(gamma, 2.0).expect("valid gains");
            let (time, reference, growth) =
                terminal_times(Config::default(), gains, sigma * speed, eps, length, 0.0);
            let excess = (time - reference) * gamma;
            worst.set(worst.get().max(excess));
            prop_assert!(
                time <= reference + CRUISE_EXCESS / gamma + 2.0 * H,
                "time {time} > T_ref {reference} + 0.054/γ at γ = {gamma}, v = {speed}, d = {length}"
            );
            prop_assert!(growth <= A_ROUNDING, "|a| grew by {growth:e} (relative)");
            Ok(())
        })
        .unwrap();
    eprintln!("§5 (f): worst γ·(time − T_ref) {:.4}", worst.get());
}

/// Checks proofs/profiles.md §5: on generated last legs (γ ∈ [1, 4], |v_{n−1}| ∈ [0.1, 1],
/// |d_{n−1}| ≤ 2 with γ|d_{n−1}| > |v_{n−1}|, lines and arcs, forward and reversing) the cruise
/// law takes the cart from the last switch to the arrival distance in at most
/// [`TERMINAL_RATIO_REQUIRED`] = 1.5× the reference time (cruise at |v_{n−1}| to
/// |a| = |v_{n−1}|/γ, then the exponential at rate γ): ◇, a requirement met off the nominal arc
/// where (f) is not proved; and (d) |a| about p_n does not grow from one sample to the next on the
/// terminal leg (to [`A_ROUNDING`]). The median and the worst ratio are printed.
#[test]
fn terminal_cruise_is_within_1_5_of_the_fastest_approach() {
    let ratios = std::cell::RefCell::new(Vec::new());
    let leg = (
        1.0..=4.0_f64,
        0.1..=1.0_f64,
        sign(),
        0.0..=1.0_f64,
        -0.8 * PI..=0.8 * PI,
        1e-3..=1e-2_f64,
    );
    runner(64)
        .run(&leg, |(gamma, speed, sigma, u, turn, eps)| {
            // |d| in (|v|/γ, 2]: above the terminal condition with a margin of 2ε.
            let low = speed / gamma + 2.0 * eps;
            let length = low + u * (2.0 - low).max(0.0);
            let gains = Gains::new(gamma, 2.0).expect("valid gains");
            let (time, reference, growth) =
                terminal_times(Config::default(), gains, sigma * speed, eps, length, turn);
            let r = time / reference;
            ratios.borrow_mut().push(r);
            prop_assert!(growth <= A_ROUNDING, "|a| grew by {growth:e} (relative)");
            prop_assert!(
                r <= TERMINAL_RATIO_REQUIRED,
                "ratio {r} at γ = {gamma}, v = {speed}, d = {length}"
            );
            Ok(())
        })
        .unwrap();
    let mut r = ratios.into_inner();
    r.sort_by(f64::total_cmp);
    eprintln!(
        "terminal cruise / reference over {} legs: median {:.3}, worst {:.3}",
        r.len(),
        r[r.len() / 2],
        r[r.len() - 1]
    );
}

/// Checks proofs/ERRATA.md §D4: the printed terminal law, eq. (24), crawls when λ is small. The
/// issue's leg (d_{n−1} = −1.76 m, v_{n−1} = 0.246 m/s, γ = 2: λ ≈ 0.01 s⁻¹) takes more than
/// 1.5× the reference time (2.67× measured), and the cruise law on the same leg stays within it
/// (1.00×).
#[test]
fn printed_terminal_law_crawls_when_lambda_is_small() {
    let gains = Gains::new(2.0, 2.0).expect("valid gains");
    let printed = terminal_ratio(Config::paper(), gains, 0.246, 0.01, 1.76, 0.0);
    let cruise = terminal_ratio(Config::default(), gains, 0.246, 0.01, 1.76, 0.0);
    assert!(
        printed > TERMINAL_RATIO_REQUIRED,
        "eq. (24): ratio {printed}"
    );
    assert!(cruise <= TERMINAL_RATIO_REQUIRED, "cruise: ratio {cruise}");
    eprintln!("d = −1.76, v = 0.246, γ = 2: eq. (24) {printed:.2}, cruise {cruise:.2}");
}

// ---------------------------------------------------------------------------------------------
// The printed rules' flaws (proofs/ERRATA.md §D1–§D3).

/// Checks proofs/ERRATA.md §D1: under the printed rule the cart stalls short of the stop of
/// scenarios/cusp.toml: the cubic of eq. (20) covers d_2 from a switch up to ε_2 before p_2, so it
/// ends short of p_3's ε-neighbourhood with v = 0, and stands there for the whole overrun
/// ℑ = 1 s. The default rules do not stall there.
#[test]
fn printed_rule_stalls_short_of_a_stop() {
    let scenario = shipped("cusp.toml");
    let path = scenario.path().expect("a path");
    // The scenario's own run: continuous time, RK4 at 1 ms.
    let stall = |config: Config<f64>| {
        let seq = Sequencer::new(path, config).expect("valid");
        let out = run_path(seq, scenario.start(), &scenario.settings()).expect("runs");
        let mut longest = 0.0_f64;
        let mut since = None;
        for s in &out.samples {
            let exempt = matches!(s.phase, Phase::StandStill | Phase::Align | Phase::Arrived);
            if s.command.v == 0.0 && !exempt {
                longest = longest.max(s.t - *since.get_or_insert(s.t));
            } else {
                since = None;
            }
        }
        longest
    };
    let printed = stall(Config::paper());
    assert!(
        printed >= 0.99,
        "the printed rule stands still for {printed} s"
    );
    let default = stall(Config::default());
    assert!(
        default < STALL_TIME,
        "the default rules stand still for {default} s"
    );
}

/// Checks proofs/ERRATA.md §D2: under the printed rule v jumps at the switches of the corridor
/// (into the first cubic from the start law, into the terminal law: first order in ε) and at the
/// overrun's end on the cusp (the feedback law starts at full gain): each jump is above the
/// 1e-3 m/s requirement somewhere on the shipped scenarios; the default rules stay within it.
#[test]
fn printed_rule_jumps_at_switches_and_phase_changes() {
    let worst = |name: &str, config: Config<f64>| {
        let scenario = shipped(name);
        let path = scenario.path().expect("a path");
        let seq = Sequencer::new(path, config).expect("valid");
        let samples = user_loop(seq, scenario.start(), H, T_MAX);
        samples
            .windows(2)
            .filter(|w| w[0].phase != w[1].phase || w[0].index != w[1].index)
            .map(|w| (w[1].v - w[0].v).abs())
            .fold(0.0, f64::max)
    };
    for name in PATH_SCENARIOS {
        let printed = worst(name, Config::paper());
        let default = worst(name, Config::default());
        eprintln!(
            "{name}: largest |Δv| at a switch or phase change: printed {printed:.2e}, default {default:.2e}"
        );
        assert!(printed > JUMP_REQUIRED, "{name}: printed {printed}");
        assert!(default <= JUMP_REQUIRED, "{name}: default {default}");
    }
}

// ---------------------------------------------------------------------------------------------
// §8 The turn cap.

/// The bound Ω_I of proofs/profiles.md §8 on |ω| while p_I is the point of attraction, for the run
/// `out` of `path` with gains `gains`: (B + 2)γπ + kπ at I = 1, and
/// W_I + (B + 2)γπ + kπ after, W_I = max((B + 2)γπ, 2·v̂_I·κ_I) with κ_I = |b2| of p_{I−1} about
/// p_I and v̂_I = max(|v(t⁻)| at the switch to I, |v_{I−1}|, |v_I|).
fn turn_bound(
    path: &Path<'_, f64>,
    gains: &Gains<f64>,
    out: &sordalen::sim::Outcome,
    i: usize,
) -> f64 {
    let b = (1.0 + PI * PI / 4.0).sqrt();
    let floor = (b + 2.0) * gains.gamma() * PI;
    let base = floor + gains.k() * PI;
    if i < 2 {
        return base;
    }
    let (Some(p), Some(target)) = (path.pose(i - 1), path.pose(i).or(Some(path.goal()))) else {
        return base;
    };
    let kappa = circle::eval(&error_frame(&p, &target)).b2.abs();
    let v_s = out
        .switches
        .iter()
        .filter(|s| s.to_index == i)
        .map(|s| s.v_before.abs())
        .fold(0.0, f64::max);
    let v_hat = v_s
        .max(path.waypoints()[i - 2].v.abs())
        .max(path.waypoints().get(i - 1).map_or(0.0, |w| w.v.abs()));
    floor.max(2.0 * v_hat * kappa) + base
}

/// Checks proofs/profiles.md §8: on generated paths with stops, cusps and stand-stills, from
/// starts at and near p_1, in continuous time, sampled at 1–20 ms, and sampled with measurement
/// noise of 0.1–10 mm and mrad, the default rules keep |ω| ≤ Ω_I ([`turn_bound`]) at every sample:
/// no cart circles a waypoint it passes beside, and no noise makes it (the bound holds for every
/// measured pose). (Before the cap, 12 of 201 such continuous runs turned at 7e3 to 4e5 rad/s
/// beside a stop, and noise near intermediate waypoints drew up to 890 rad/s.)
#[test]
fn turn_rate_is_bounded_everywhere() {
    runner(64)
        .run(
            &(
                path_and_start(),
                1e-3..=2e-2,
                log_uniform(1e-4..=1e-2),
                any::<u64>(),
            ),
            |(((waypoints, goal, gains), start), h, sigma, seed)| {
                let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
                let seq = Sequencer::new(path, Config::default()).expect("valid");
                let step = (2..path.len())
                    .filter_map(|i| {
                        let (leg, eps) = (path.leg(i)?, path.eps(i)?);
                        Some(eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs())))
                    })
                    .fold(H, f64::min);
                let noise = sordalen::sim::Noise {
                    seed,
                    position: sigma,
                    heading: sigma,
                };
                let runs = [
                    (Mode::Continuous { step }, None),
                    (Mode::Sampled { period: h }, None),
                    (Mode::Sampled { period: h }, Some(noise)),
                ];
                for (mode, noise) in runs {
                    // A noisy run need not arrive at the default tolerances: a minute of it.
                    let duration = if noise.is_some() { 60.0 } else { T_MAX };
                    let settings = Settings {
                        duration,
                        mode,
                        noise,
                    };
                    let out = run_path(seq, start, &settings).expect("valid settings");
                    for s in &out.samples {
                        let bound = turn_bound(&path, &gains, &out, s.index);
                        prop_assert!(
                            s.command.omega.abs() <= bound * (1.0 + 1e-12),
                            "{:?}: |ω| = {} > {} at t = {} ({:?}, I = {})",
                            mode,
                            s.command.omega.abs(),
                            bound,
                            s.t,
                            s.phase,
                            s.index
                        );
                    }
                }
                Ok(())
            },
        )
        .unwrap();
}

/// Checks proofs/profiles.md §8 on the run that showed the spin: a cart 1.4 cm from p_1 enters
/// the leg into the stop p_2 against its direction and reaches p_2 before its cubic ends; it
/// passed 8 µm beside p_2 at 0.018 m/s and circled it at up to 6.6e4 rad/s (continuous, before the
/// cap). Now |ω| ≤ Ω_2 and it arrives.
#[test]
fn a_cart_beside_a_stop_does_not_circle_it() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), -0.1, 0.010000000000000004),
        Waypoint::new(
            Pose::new(-0.3926806261120429, 0.2614243690222784, -1.174725706816494),
            0.0,
            0.010000000000000004,
        ),
    ];
    let goal = Pose::new(
        -0.1997825527907948,
        -0.19986765704033455,
        -1.174725706816494,
    );
    let gains = Gains::new(0.5, 0.5).expect("valid gains");
    let path = Path::new(&waypoints, goal, gains).expect("valid path");
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    let start = Pose::new(
        -0.01275461493335673,
        0.006766923568557496,
        -0.031080908888908024,
    );
    let settings = Settings::continuous(H).for_duration(T_MAX);
    let out = run_path(seq, start, &settings).expect("valid settings");
    assert!(out.arrival_time.is_some(), "no arrival");
    let worst = out
        .samples
        .iter()
        .map(|s| s.command.omega.abs() / turn_bound(&path, &gains, &out, s.index))
        .fold(0.0, f64::max);
    assert!(worst <= 1.0, "|ω| reached {worst} times its bound");
    println!("max |ω| = {} rad/s", out.max_abs_omega());
}

// ---------------------------------------------------------------------------------------------
// §6 The printed rule stays selectable.

/// Checks proofs/profiles.md §7: `profile_from = "waypoint"` with `terminal = "eq24"` and
/// `speed_scale = "off"` in a scenario file gives `Config::paper()`, whose corridor run switches on
/// the printed schedule: each leg lasts τ_f of eq. (20) less the ε-lag, at most
/// (ε_{i−1} + ε_i)/|v_i|; without `speed_scale` (the default `"path"`) the printed rules have no
/// speed scale either and the run is the same, bit for bit; the default rules switch at other
/// times.
#[test]
fn printed_rule_is_selectable_and_keeps_the_papers_switch_times() {
    let base = common::fixtures::shipped_text("corridor");
    let printed_text = base.replace(
        "[gains]\n",
        "[gains]\nprofile_from = \"waypoint\"\nterminal = \"eq24\"\n",
    );
    let printed =
        Scenario::from_toml(&printed_text.replace("[gains]\n", "[gains]\nspeed_scale = \"off\"\n"))
            .expect("valid");
    assert_eq!(printed.config(), Config::paper());
    let unscaled = Scenario::from_toml(&printed_text).expect("valid");
    assert_eq!(
        unscaled.config(),
        Config {
            speed_scale: SpeedScale::Path,
            ..Config::paper()
        }
    );
    let sequencer = |s: &Scenario| {
        Sequencer::new(s.path().expect("a path"), s.config())
            .expect("valid")
            .speed_scale()
    };
    assert_eq!((sequencer(&printed), sequencer(&unscaled)), (None, None));
    let (a, b) = (printed.run().expect("runs"), unscaled.run().expect("runs"));
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!(
            (x.t.to_bits(), x.pose, x.command),
            (y.t.to_bits(), y.pose, y.command)
        );
    }
    let corridor = Scenario::from_toml(&base).expect("valid");
    assert_eq!(corridor.config().profile_from, ProfileFrom::Switch);
    assert_eq!(corridor.config().terminal, TerminalLaw::Cruise);
    let run = |s: &Scenario| {
        s.run()
            .expect("runs")
            .switches
            .iter()
            .map(|r| r.t)
            .collect::<Vec<_>>()
    };
    let (t_printed, t_default) = (run(&printed), run(&corridor));
    // The printed schedule: each leg's cubic lasts τ_f = −2d/(v_{i−1} + v_i) from its switch, and
    // the cart reaches |a| = ε before the cubic's end, ε/|v_i| early on these constant-speed legs.
    let path = printed.path().expect("a path");
    for (k, w) in t_printed.windows(2).enumerate() {
        let i = k + 2;
        let leg = path.leg(i).expect("a leg");
        let Profile::Cubic { tau_f } = leg.profile else {
            panic!("cubic")
        };
        let lag = path.eps(i).expect("ε") / leg.v_next.abs();
        // The leg starts up to ε_{i−1} ahead of p_{i−1} and ends ε_i before p_i.
        let head = path.eps(i - 1).expect("ε") / leg.v_next.abs();
        let dt = w[1] - w[0];
        assert!(
            (dt - tau_f).abs() <= lag + head,
            "leg {i}: {dt} s, τ_f = {tau_f} s, lags {lag} + {head} s"
        );
    }
    assert_eq!(t_printed.len(), t_default.len());
    for (p, d) in t_printed.iter().zip(&t_default).skip(1) {
        assert!(d != p, "the default rules switch at other times");
    }
}

// ---------------------------------------------------------------------------------------------
// §3 The stop rule.

/// Checks proofs/profiles.md §3: at a stop followed by a stand-still or a reversal the default
/// rules switch only once the commanded speed is at most `stop_speed`, so the stand-still is
/// entered with |v| ≤ `stop_speed`; on the shipped cusp and stand-still scenarios and on
/// generated paths, in a user's loop.
#[test]
fn stops_are_left_at_rest() {
    runner(TRAJECTORY_CASES)
        .run(&path_and_start(), |((waypoints, goal, gains), start)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let config = Config::default();
            let seq = Sequencer::new(path, config).expect("valid");
            let samples = user_loop(seq, start, H, T_MAX);
            for w in samples.windows(2) {
                if w[1].index != w[0].index && w[1].phase == Phase::StandStill {
                    prop_assert!(w[0].v.abs() <= config.stop_speed, "{:?}", w);
                }
            }
            Ok(())
        })
        .unwrap();
}

/// Checks proofs/profiles.md §1: a non-finite measurement (a NaN x at one sample, the case the
/// `sequencer_step` fuzz target found) does not poison the speed the next profile starts from:
/// the commands of the finite samples after it stay finite.
#[test]
fn a_nan_sample_does_not_poison_the_next_profile() {
    let waypoints = [
        Waypoint::new(Pose::new(1.0, 1.0, 1.615_727_110_710_23), 0.0, 0.001),
        Waypoint::new(Pose::new(1.0, 2.0, core::f64::consts::FRAC_PI_2), 0.5, 0.01),
    ];
    let gains = Gains::new(2.0, 2.000_000_007_450_467).expect("valid");
    let path = Path::new(&waypoints, Pose::new(2.0, 3.0, 0.0), gains).expect("valid");
    let mut seq = Sequencer::new(path, Config::default()).expect("valid");
    let _ = seq.step(0.001, &Pose::new(f64::NAN, 0.949_999_816_715_717_1, 1.0));
    let s = seq.step(0.002, &Pose::new(1.0, 1.0, core::f64::consts::FRAC_PI_2));
    assert!(
        s.command.v.is_finite() && s.command.omega.is_finite(),
        "{s:?}"
    );
    let s = seq.step(
        0.002,
        &Pose::new(1.000_000_000_000_056, 1.84e-91, -1.92e-106),
    );
    assert!(
        s.command.v.is_finite() && s.command.omega.is_finite(),
        "{s:?}"
    );
}

/// Checks proofs/profiles.md §2 (c): a switch onto a feedback law with a speed away from the new
/// target adds bump_v·e^{−μτ} with μ = max(λ, |bump_v|/|a_s|), so v(0⁺) = v_s and the cart moves at
/// most |a_s| further away before the law brings it back. The cart drives back to a stop p_1 at
/// about 1 m/s and is switched onto the terminal leg 1 cm behind p_2 (the terminal law from rest,
/// λ = 1 s⁻¹, μ = 100 s⁻¹); a 10 kHz loop then never takes it more than 2 cm behind p_2 (1 cm plus
/// the bump's 1 cm, and the bump's sum over the samples, 1 + μh), where a decay at λ takes it 0.40 m
/// behind.
#[test]
fn an_away_speed_at_a_switch_moves_the_cart_at_most_its_arc_further_away() {
    let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.0, 0.01)];
    let goal = Pose::new(1.0, 0.0, 0.0);
    let gains = Gains::new(2.0, 2.0).expect("valid gains");
    let path = Path::new(&legs, goal, gains).expect("valid path");
    let mut seq = Sequencer::new(path, Config::default()).expect("default config");
    // Half a metre ahead of p_1, long after the start: the law drives back at about γ·a = 1 m/s.
    let t0 = 10.0;
    let v_s = seq.step(t0, &Pose::new(0.5, 0.0, 0.0)).command.v;
    assert!(v_s < -0.99, "driving back to p_1 at {v_s} m/s");
    let a_s: f64 = 0.01;
    let q = Pose::new(goal.x - a_s, 0.0, 0.0);
    seq.advance_index(t0, &q);
    assert_eq!(seq.index(), 2);
    let h = 1e-4;
    let mu = (v_s / a_s).abs();
    let mut behind: f64 = 0.0;
    for s in UserLoop::new(&mut seq, q, h).starting_at(t0).take(200_000) {
        let (k, step) = (s.k, s.step);
        if k == 0 {
            assert_eq!(step.command.v, v_s, "v(0⁺) = v_s");
        }
        behind = behind.max(goal.x - s.next.x);
    }
    assert!(
        behind <= 2.0 * a_s * (1.0 + mu * h),
        "{behind} m behind p_2, at most {} m",
        2.0 * a_s * (1.0 + mu * h)
    );
    assert!(seq.arrived(), "and it arrives");
}

// ---------------------------------------------------------------------------------------------
// §1 (d) A switch speed against the motion.

/// ε of the generated lines of §1 (d) [m]: below the smallest distance ahead of p_1 that the
/// cases start from (0.1·0.95·0.1/4 = 2.4e-3 m), so that the step before the switch does not
/// switch itself.
const LINE_EPS: f64 = 1e-3;

/// A line path p_1 = 0 → p_2 = (`l2`, 0) → p_3 = (`l2` + `l3`, 0), every heading 0, at the
/// speeds `v1`, `v2`, ε = [`LINE_EPS`].
fn line_of_three(l2: f64, l3: f64, v1: f64, v2: f64, gains: Gains<f64>) -> PathData {
    let waypoints = vec![
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), v1, LINE_EPS),
        Waypoint::new(Pose::new(l2, 0.0, 0.0), v2, LINE_EPS),
    ];
    (waypoints, Pose::new(l2 + l3, 0.0, 0.0), gains)
}

/// What the leg after a switch against the motion did in a user's loop ([`against_the_motion`]).
#[derive(Debug)]
struct TurnRound {
    v_s: f64,
    a_s: f64,
    v_m: f64,
    v_i: f64,
    tau_a: f64,
    tau_f: f64,
    /// The distance driven against the leg's direction on the leg [m].
    backed: f64,
    /// The time from the switch to the next switch [s], if any.
    leg_time: Option<f64>,
    arrived: bool,
}

/// Switches the sequencer of `path` onto leg 2 at time `t0` with the cart at `q`, after one step
/// at `q_before` that commands the speed the leg starts from, then runs a user's loop at [`H`]
/// until arrival or `t0` + [`T_MAX`].
fn against_the_motion(
    path: Path<'_, f64>,
    config: Config<f64>,
    t0: f64,
    q_before: Pose<f64>,
    q: Pose<f64>,
) -> TurnRound {
    let mut seq = Sequencer::new(path, config).expect("valid");
    let v_s = seq.step(t0, &q_before).command.v;
    seq.advance_index(t0, &q);
    let leg = *seq.leg().expect("leg 2");
    let Profile::Cubics {
        v_mid: v_m,
        tau_a,
        tau_f,
    } = leg.profile
    else {
        panic!("two cubics from the switch: {:?}", leg.profile)
    };
    let a_s = circle::eval(&error_frame(&q, &path.pose(2).expect("p_2"))).a;
    let (mut backed, mut leg_time) = (0.0, None);
    let mut run = UserLoop::new(&mut seq, q, H).starting_at(t0);
    loop {
        let t = run.t_next();
        if run.controller().arrived() || t > t0 + T_MAX {
            break;
        }
        let step = run.sample().step;
        if step.index == 2 {
            backed += (-leg.direction * step.command.v).max(0.0) * H;
        } else if leg_time.is_none() {
            leg_time = Some(t - t0);
        }
    }
    TurnRound {
        v_s,
        a_s,
        v_m,
        v_i: leg.v_next,
        tau_a,
        tau_f,
        backed,
        leg_time,
        arrived: seq.arrived(),
    }
}

/// Relative rounding of the times and distances of §1 (d), which are formed from a few sums and
/// quotients.
const TURN_ROUND_ROUNDING: f64 = 1e-12;

/// What a run violated of §1 (d), if anything: τ_a ≤ 2/λ, the distance driven against the motion
/// at most |v_s|·(τ_a/2 + h) (the integral |v_s|·τ_a/2 of the proof plus one sample of the sampled
/// sum), τ_f ≤ 2/λ + 2|a_s|/(|v_m| + |v_i|), the second piece's mean (|v_m| + |v_i|)/2 at least
/// max(|v_s|, |v_{i−1}|, |v_i|)/2, and on the nominal line the next switch by τ_f + h.
fn turn_round_holds(r: &TurnRound, lambda: f64, v_prev: f64, on_line: bool) -> Result<(), String> {
    let tol = 1.0 + TURN_ROUND_ROUNDING;
    let back_bound = r.v_s.abs() * (r.tau_a / 2.0 + H);
    let tau_f_bound = 2.0 / lambda + 2.0 * r.a_s.abs() / (r.v_m.abs() + r.v_i.abs());
    let top = r.v_s.abs().max(v_prev.abs()).max(r.v_i.abs());
    let checks = [
        (r.tau_a <= 2.0 * tol / lambda, "τ_a ≤ 2/λ"),
        (
            r.backed <= back_bound * tol,
            "backs at most |v_s|(τ_a/2 + h)",
        ),
        (
            r.tau_f <= tau_f_bound * tol,
            "τ_f ≤ 2/λ + 2|a_s|/(|v_m| + |v_i|)",
        ),
        (
            r.v_m.abs() + r.v_i.abs() >= top,
            "second piece's mean ≥ max/2",
        ),
        (
            !on_line || r.leg_time.is_some_and(|t| t <= r.tau_f + H),
            "the next switch by τ_f + h",
        ),
        (r.arrived, "arrives"),
    ];
    match checks.iter().find(|(ok, _)| !ok) {
        Some((_, what)) => Err(format!("{what}: {r:?} (λ = {lambda})")),
        None => Ok(()),
    }
}

/// Checks proofs/profiles.md §1 (d): a switch with a speed against the leg's motion, slower than
/// the faster v_m of v_{i−1} and v_i, gets the first cubic from v_s to v_m over
/// τ_a = min(2/λ, |a_s|/(|v_m| + |v_s|)) ≤ 2/λ and the second from v_m to v_i: the cart backs at
/// most |v_s|·τ_a/2, τ_f ≤ 2/λ + 2|a_s|/(|v_m| + |v_i|), and the second piece's mean speed is at
/// least max(|v_s|, |v_{i−1}|, |v_i|)/2. The case (formerly N1; the former counterexample of
/// proofs/path-following.md N4, now its regression test
/// `default_rules_keep_the_deviation_bound_after_a_switch_moving_away_from_p_2`): the line from p_1 = 0 to p_2 = (2.697, 0, 0) at 0.1 m/s, ε = 5 cm, γ = 1, k = 0.78, from
/// (0.027, 0.287) heading −1.92 rad, at 1 kHz. The Start phase switches 5 cm ahead of p_1 backing
/// at v_s = −0.048 m/s; the single cubic of the earlier rule ran over 101 s and backed the cart
/// more than 1 m behind p_1; now τ_f is within 2/λ of the printed rule's 27 s.
#[test]
fn a_switch_speed_against_the_motion_turns_round_within_two_over_lambda() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.1, 0.05000000000000001),
        Waypoint::new(
            Pose::new(2.696976247188892, 0.0, 0.0),
            0.1,
            0.05000000000000001,
        ),
    ];
    let gains = Gains::new(1.0, 0.7834760317427395).expect("valid gains");
    let goal = Pose::new(3.196976247188892, 0.0, 0.0);
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let q0 = Pose::new(
        0.027427307987953717,
        0.2868475322430303,
        -1.9191293215521232,
    );
    let config = Config::default();
    let samples = user_loop(Sequencer::new(path, config).expect("valid"), q0, H, T_MAX);
    let switch = samples
        .iter()
        .position(|s| s.index == 2)
        .expect("the switch onto leg 2");
    let (before, at) = (samples[switch - 1], samples[switch]);
    let r = against_the_motion(path, config, before.t, before.pose, at.pose);
    assert!(r.v_s < 0.0 && r.v_s == before.v, "v_s = {}", r.v_s);
    println!("{r:?}");
    turn_round_holds(&r, config.lambda_start, 0.1, false).unwrap();
    let printed = 2.696976247188892 / 0.1;
    assert!(r.tau_f <= printed + 2.0 / config.lambda_start, "{r:?}");
    assert!(r.backed < 0.05, "backed {} m", r.backed);
}

/// Checks proofs/profiles.md §1 (d) on generated cases: lines p_1 → p_2 → p_3 with v_1, v_2 in
/// [0.1, 1] m/s, γ in [0.5, 4], λ in [0.25, 4]; the cart ahead of p_1 by d, where the Start law
/// backs at v_s = −γ d f (|v_s| from 0.095 to 0.9 max(v_1, v_2)), switched onto leg 2 within
/// 0.5 mm of p_1 on the line (ε = [`LINE_EPS`]), in a user's loop at 1 kHz: every quantity of [`turn_round_holds`], with the next
/// switch by τ_f + h (the cart is on the line, b1 ≡ 1).
#[test]
fn switch_speeds_against_the_motion_turn_round_within_two_over_lambda() {
    let case = (
        0.5..=3.0f64,
        0.5..=3.0f64,
        0.1..=1.0f64,
        0.1..=1.0f64,
        0.5..=4.0f64,
        0.25..=4.0f64,
        0.1..=0.95f64,
        -0.0005..=0.0005f64,
    );
    runner(TRAJECTORY_CASES)
        .run(&case, |(l2, l3, v1, v2, gamma, lambda, u, x0)| {
            let gains = Gains::new(gamma, 2.0).expect("valid gains");
            let l3 = l3.max(v2 / (TERMINAL_SPEED_RATIO * gamma));
            let (waypoints, goal, gains) = line_of_three(l2, l3, v1, v2, gains);
            let path = Path::new(&waypoints, goal, gains).expect("a valid line");
            let config = Config {
                lambda_start: lambda,
                ..Config::default()
            };
            let d = u * 0.95 * v1.max(v2) / gamma;
            let t0 = 40.0 / lambda;
            let q_before = Pose::new(d, 0.0, 0.0);
            let r = against_the_motion(path, config, t0, q_before, Pose::new(x0, 0.0, 0.0));
            prop_assert!(r.v_s < 0.0, "{r:?}");
            turn_round_holds(&r, lambda, v1, true).map_err(TestCaseError::fail)
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// §3 Leaving a stop from rest; §10 the speed scale.

/// The requirement on |Δv| between consecutive 1 ms samples in the first 0.1 s of motion after a
/// stop left at rest [m/s] (◇: the target, measured).
const DEPARTURE_STEP_REQUIRED: f64 = 1e-3;

/// The time after leaving a stop over which [`DEPARTURE_STEP_REQUIRED`] is asserted [s].
const DEPARTURE_TIME: f64 = 0.1;

/// Relative rounding of the speed scale: |v| = V exactly where it binds, and the final approach's
/// and the feedback laws' products are each within a few ulps.
const SCALE_ROUNDING: f64 = 4.0 * EPSILON;

/// The absolute rounding of the ramp from rest f = 1 − (1 + λτ)e^{−λτ}, formed as a difference
/// from 1: a few ε, against f ≤ (λτ)²/2 far below ε at the first sample of motion when τ' is
/// itself a rounding (the speed at that sample is within `RAMP_ROUNDING`·γ·B·|a| of 0).
const RAMP_ROUNDING: f64 = 4.0 * EPSILON;

/// One sample of a user's loop with what the departure rule needs.
#[derive(Debug, Clone, Copy)]
struct LegSample {
    t: f64,
    v: f64,
    a: f64,
    index: usize,
    leg: Option<Leg<f64>>,
}

/// A user's loop as [`user_loop`], recording the live leg and a at every sample.
fn leg_loop(mut seq: Sequencer<'_, f64>, start: Pose<f64>, t_max: f64) -> (Vec<LegSample>, bool) {
    let mut out = Vec::new();
    let mut run = UserLoop::new(&mut seq, start, H);
    loop {
        let t = run.t_next();
        if t > t_max || run.controller().arrived() {
            break;
        }
        let step = run.sample().step;
        out.push(LegSample {
            t,
            v: step.command.v,
            a: step.a,
            index: step.index,
            leg: run.controller().leg().copied(),
        });
    }
    (out, seq.arrived())
}

/// Whether the switch onto leg `to` leaves a stop left at rest (proofs/profiles.md §3): v_{to−1}
/// = 0 and leg `to` starts with a stand-still or reverses.
fn leaves_a_stop_at_rest(path: &Path<'_, f64>, to: usize) -> bool {
    let (Some(w), Some(next)) = (path.waypoints().get(to - 2), path.leg(to)) else {
        return false;
    };
    let reverses = to >= 3
        && path
            .leg(to - 1)
            .is_some_and(|l| l.direction != next.direction);
    w.v == 0.0 && (next.dwell > 0.0 || reverses)
}

/// What a run violated of §3's departure from rest, if anything, and the largest |Δv| between
/// samples in the first [`DEPARTURE_TIME`] of motion after such a stop: at the switch sample the
/// command is exactly 0 and the jump into it at most `stop_speed`; at the first sample of motion,
/// τ' ∈ [0, h) after the leg starts moving, |v| ≤ K·τ'² (v̇(0⁺) = 0; plus [`RAMP_ROUNDING`]·γ·B·|a|
/// on a law from rest), with K = min(γ·B·|a|·λ²/2,
/// 3·V·λ²) for a feedback law from rest (f ≤ (λτ)²/2, and §10's ramp V·h(λτ) ≤ 3V(λτ)²; the
/// first alone where the path has no speed scale) and K = 3|v_m|/τ_1² for a cubic from rest to
/// v_m over τ_1;
/// ◇ |Δv| ≤ [`DEPARTURE_STEP_REQUIRED`] in the first [`DEPARTURE_TIME`].
fn departs_from_rest(
    path: &Path<'_, f64>,
    config: &Config<f64>,
    samples: &[LegSample],
) -> Result<f64, String> {
    let b = (1.0 + PI * PI / 4.0).sqrt();
    let (gamma, lambda) = (path.gains().gamma(), config.lambda_start);
    let scale = path
        .waypoints()
        .iter()
        .map(|w| w.v.abs())
        .fold(0.0, f64::max);
    let has_scale = scale > 0.0;
    let mut worst: f64 = 0.0;
    for (j, w) in samples.windows(2).enumerate() {
        let (before, at) = (w[0], w[1]);
        if at.index == before.index || !leaves_a_stop_at_rest(path, at.index) {
            continue;
        }
        let fail = |what: &str| Err(format!("{what} at t = {}: {before:?} → {at:?}", at.t));
        if at.v != 0.0 || before.v.abs() > config.stop_speed {
            return fail("not left from rest");
        }
        let leg = at.leg.expect("a leg after a switch");
        let Some(first) = samples[j + 1..]
            .iter()
            .find(|s| s.t - at.t >= leg.dwell && s.index == at.index)
        else {
            continue;
        };
        let tau = first.t - at.t - leg.dwell;
        let k = match leg.profile {
            Profile::Cubics { v_mid, tau_a, .. } if tau_a > 0.0 => {
                3.0 * v_mid.abs() / tau_a.powi(2)
            }
            Profile::Cubics { tau_f, .. } => 3.0 * leg.v_next.abs() / tau_f.powi(2),
            _ => {
                let law = gamma * b * first.a.abs() * lambda * lambda / 2.0;
                if has_scale {
                    law.min(3.0 * scale * lambda * lambda)
                } else {
                    law
                }
            }
        };
        let rounding = match leg.profile {
            Profile::Cubics { .. } => 0.0,
            _ => RAMP_ROUNDING * gamma * b * first.a.abs(),
        };
        if first.v.abs() > k * tau * tau * (1.0 + SCALE_ROUNDING) + rounding {
            return fail(&format!(
                "|v({tau})| = {} above K τ'² = {}",
                first.v,
                k * tau * tau
            ));
        }
        let moving = samples[j + 1..]
            .iter()
            .filter(|s| s.index == at.index && s.t - at.t >= leg.dwell)
            .take_while(|s| s.t - first.t <= DEPARTURE_TIME)
            .collect::<Vec<_>>();
        for m in moving.windows(2) {
            if has_scale {
                worst = worst.max((m[1].v - m[0].v).abs());
            }
        }
        if has_scale && worst > DEPARTURE_STEP_REQUIRED {
            return fail(&format!("|Δv| = {worst} in the first {DEPARTURE_TIME} s"));
        }
    }
    Ok(worst)
}

/// The example of the leg after a stop: γ = k = 2, the leg into the stop p_5 =
/// (2.2325, −3.0596, −0.7606) at 0.631 m/s (from 1 m before it on its heading), the cusp, and the
/// terminal leg back to p_6 = (0.8233, −3.3529, 1.1709).
fn stop_then_terminal() -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
    let p5: Pose<f64> = Pose::new(2.2325296456653696, -3.0596456410820547, -0.7605798016728422);
    let p4 = Pose::new(p5.x - p5.theta.cos(), p5.y - p5.theta.sin(), p5.theta);
    let goal = Pose::new(0.8233084694510893, -3.3528526859973367, 1.1708527284939318);
    let waypoints = vec![
        Waypoint::new(p4, 0.631, 0.005),
        Waypoint::new(p5, 0.0, 0.005),
    ];
    (waypoints, goal, Gains::new(2.0, 2.0).expect("valid gains"))
}

/// Checks proofs/profiles.md §3 and §10 on the example of the leg after a stop (the stop p_5, the
/// cusp, the terminal leg to p_6, γ = k = 2, the fastest waypoint speed 0.631 m/s), in a user's
/// loop at 1 kHz: the terminal leg leaves the stop from rest (the command 0 at the switch, a jump
/// of at most `stop_speed`, |v| ≤ K·τ'² at the first sample), ◇ |Δv| ≤ [`DEPARTURE_STEP_REQUIRED`]
/// per sample in its first [`DEPARTURE_TIME`] (it was 3.3e-3 m/s from the first sample), and no
/// sample commands |v| above the speed scale V = 0.631 m/s (it reached 1.02 m/s), yet it arrives.
/// With [`SpeedScale::Off`] the terminal law again exceeds V.
#[test]
fn the_leg_after_a_stop_starts_from_rest_within_the_speed_scale() {
    let (waypoints, goal, gains) = stop_then_terminal();
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let config = Config::default();
    let seq = Sequencer::new(path, config).expect("valid");
    assert_eq!(seq.speed_scale(), Some(0.631));
    let (samples, arrived) = leg_loop(seq, waypoints[0].pose, T_MAX);
    assert!(arrived, "arrives");
    assert!(
        samples.iter().any(|s| s.index == 3),
        "reaches the terminal leg"
    );
    let worst = departs_from_rest(&path, &config, &samples).unwrap();
    let top = samples.iter().map(|s| s.v.abs()).fold(0.0, f64::max);
    assert!(top <= 0.631 * (1.0 + SCALE_ROUNDING), "max |v| = {top}");
    println!("max |Δv| leaving the stop {worst:e} m/s, max |v| {top} m/s");
    let off_config = Config {
        speed_scale: SpeedScale::Off,
        ..config
    };
    let off = Sequencer::new(path, off_config).expect("valid");
    let (samples, _) = leg_loop(off, waypoints[0].pose, T_MAX);
    let top_off = samples.iter().map(|s| s.v.abs()).fold(0.0, f64::max);
    assert!(top_off > 0.631, "without the scale max |v| = {top_off}");
}

/// Generated paths whose last waypoint before the goal is a stop (a cusp or a stand-still, then
/// the terminal leg), from starts at and within 5 cm and 0.3 rad of p_1.
fn stop_before_goal() -> impl Strategy<Value = (PathData, Pose<f64>)> {
    path_and_start().prop_filter("a stop before the goal", |((w, ..), _)| {
        w.last().is_some_and(|w| w.v == 0.0)
    })
}

/// Checks proofs/profiles.md §3: on generated paths with stops, cusps and stand-stills (half of
/// them with a stop just before the goal), from starts at and near p_1, in a user's loop at
/// 1 kHz, every stop left at rest is left from rest ([`departs_from_rest`]: the command 0 at the
/// switch, a jump of at most `stop_speed`, |v| ≤ K·τ'² at the first sample of motion, ◇ |Δv| ≤
/// [`DEPARTURE_STEP_REQUIRED`] per sample over the first [`DEPARTURE_TIME`]). Prints the largest
/// |Δv| measured.
#[test]
fn stops_are_left_from_rest() {
    let worst = std::cell::Cell::new(0.0_f64);
    let cases = prop_oneof![path_and_start(), stop_before_goal()];
    runner(TRAJECTORY_CASES)
        .run(&cases, |((waypoints, goal, gains), start)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let config = Config::default();
            let seq = Sequencer::new(path, config).expect("valid");
            let (samples, arrived) = leg_loop(seq, start, T_MAX);
            prop_assert!(arrived, "no arrival");
            let w = departs_from_rest(&path, &config, &samples).map_err(TestCaseError::fail)?;
            worst.set(worst.get().max(w));
            Ok(())
        })
        .unwrap();
    let worst = worst.get();
    println!("largest |Δv| in the first {DEPARTURE_TIME} s after a stop: {worst:e} m/s");
}

/// A start anywhere within 1 m of p_1 with any heading: off the path.
fn off_path_start() -> impl Strategy<Value = (PathData, Pose<f64>)> {
    (valid_path(), 0.0..=1.0f64, -PI..=PI, -PI..=PI).prop_map(|(data, r, dir, th)| {
        let p1 = data.0[0].pose;
        let start = Pose::new(p1.x + r * dir.cos(), p1.y + r * dir.sin(), th);
        (data, start)
    })
}

/// Checks proofs/profiles.md §10: under the default rules no sample of a user's loop at 1 kHz
/// commands |v| above the speed scale V = max |v_i| (to [`SCALE_ROUNDING`]), on generated paths
/// with stops, cusps and stand-stills, from starts at and near p_1, off the path (within 1 m, any
/// heading) and with a stop just before the goal; and every run arrives.
#[test]
fn no_leg_commands_more_than_the_speed_scale() {
    let cases = prop_oneof![path_and_start(), off_path_start(), stop_before_goal()];
    runner(TRAJECTORY_CASES)
        .run(&cases, |((waypoints, goal, gains), start)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let seq = Sequencer::new(path, Config::default()).expect("valid");
            let scale = waypoints.iter().map(|w| w.v.abs()).fold(0.0, f64::max);
            prop_assert_eq!(seq.speed_scale(), (scale > 0.0).then_some(scale));
            let (samples, arrived) = leg_loop(seq, start, T_MAX);
            prop_assert!(arrived, "no arrival");
            if scale > 0.0 {
                for s in &samples {
                    prop_assert!(
                        s.v.abs() <= scale * (1.0 + SCALE_ROUNDING),
                        "|v| = {} above V = {scale} at {s:?}",
                        s.v
                    );
                }
            }
            Ok(())
        })
        .unwrap();
}

/// Checks proofs/profiles.md §3: the fresh draw that a departure at the law's own rate failed
/// (1.04e-3 m/s per sample at 0.1 s before the ramp of §10): the line p_1 = 0 at 0.1 m/s into the
/// stop p_2 = (0.5, 0, 0), the cusp, and the terminal leg 2.97 m back, γ = 3.89, k = 0.5, from
/// p_1, at 1 kHz: the terminal leg is left from rest ([`departs_from_rest`], with
/// [`DEPARTURE_STEP_REQUIRED`] over [`DEPARTURE_TIME`]) and the run arrives.
#[test]
fn a_long_terminal_leg_after_a_stop_at_a_high_gain_is_left_from_rest() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.1, 0.010000000000000004),
        Waypoint::new(Pose::new(0.5, 0.0, 0.0), 0.0, 0.010000000000000004),
    ];
    let gains = Gains::new(3.89451225404052, 0.5).expect("valid gains");
    let goal = Pose::new(-2.4665033406607733, 0.0, 0.0);
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let config = Config::default();
    let seq = Sequencer::new(path, config).expect("valid");
    let (samples, arrived) = leg_loop(seq, Pose::new(0.0, 0.0, 0.0), T_MAX);
    assert!(arrived, "arrives");
    let worst = departs_from_rest(&path, &config, &samples).unwrap();
    assert!(worst > 0.0, "the terminal leg was left from the stop");
}

/// Checks proofs/profiles.md §3: the exception to its ◇ departure requirement, a path whose
/// every speed is 0 (no speed scale): rest-to-rest legs along a line, p_1 = 0, p_2 = (0.5, 0, 0)
/// and p_3 = (3.466, 0, 0) with stand-stills of 0.1 s, γ = k = 0.5 (a fresh draw of
/// [`stops_are_left_from_rest`] before the exception was stated), and the same path at γ = 3.8:
/// the departure is left from rest (command 0, |v| ≤ K·τ'² at the first sample), and at γ = 3.8
/// the law from rest changes v by more than [`DEPARTURE_STEP_REQUIRED`] per sample within
/// [`DEPARTURE_TIME`] on the 2.97 m leg.
#[test]
fn without_a_speed_scale_a_long_leg_from_rest_departs_at_the_law_s_rate() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.0, 0.010000000000000004).with_dwell(0.1),
        Waypoint::new(Pose::new(0.5, 0.0, 0.0), 0.0, 0.010000000000000004).with_dwell(0.1),
        Waypoint::new(
            Pose::new(3.4658532335247, 0.0, 0.0),
            0.0,
            0.010000000000000004,
        ),
    ];
    let goal = Pose::new(3.9658532335247, 0.0, 0.0);
    let config = Config::default();
    let mut fastest: f64 = 0.0;
    for gamma in [0.5, 3.8] {
        let gains = Gains::new(gamma, 0.5).expect("valid gains");
        let path = Path::new(&waypoints, goal, gains).expect("a valid path");
        let seq = Sequencer::new(path, config).expect("valid");
        assert_eq!(seq.speed_scale(), None, "no speed scale");
        let (samples, arrived) = leg_loop(seq, Pose::new(0.0, 0.0, 0.0), T_MAX);
        assert!(arrived, "arrives at γ = {gamma}");
        departs_from_rest(&path, &config, &samples).unwrap();
        let Some(start) = samples.iter().position(|s| s.index == 3) else {
            panic!("reaches leg 3 at γ = {gamma}")
        };
        let moving = samples[start..]
            .iter()
            .filter(|s| s.t - samples[start].t >= 0.1)
            .take_while(|s| s.t - samples[start].t <= 0.1 + DEPARTURE_TIME)
            .collect::<Vec<_>>();
        for m in moving.windows(2) {
            fastest = fastest.max((m[1].v - m[0].v).abs());
        }
    }
    assert!(
        fastest > DEPARTURE_STEP_REQUIRED,
        "largest |Δv| {fastest:e}"
    );
}

/// Checks proofs/profiles.md §9: a fresh draw of [`generated_paths_are_robot_ready`] that the
/// turn-round of §1 (d) over τ_a = min(1/λ, ·), an earlier form of the rule, failed (|Δv| =
/// 1.25e-3 m/s at the feedback phase after the overrun, the cart 0.57 m short of p_2 after a
/// fast hump off the nominal arc; 9.7e-4 m/s under the single cubic before it): four legs from
/// p_1 at 0.978 m/s, γ = 2.97, k = 0.79, from 3 cm beside p_1, at 1 kHz: the run is robot-ready
/// (every criterion of [`robot_ready`], |Δv| ≤ [`JUMP_REQUIRED`] across every switch and phase
/// change ◇).
#[test]
fn a_fast_hump_after_a_backing_switch_stays_within_the_jump_requirement() {
    let waypoints = [
        Waypoint::new(
            Pose::new(0.0, 0.0, 2.506000712708742),
            0.9781506409822529,
            0.010000000000000004,
        ),
        Waypoint::new(
            Pose::new(-1.079948674337858, -0.6768000343531301, -1.386364058701755),
            0.1689863197251237,
            0.010000000000000004,
        ),
        Waypoint::new(
            Pose::new(-0.9882544445171826, -1.168320296618678, -1.386364058701755),
            0.1,
            0.010000000000000004,
        ),
        Waypoint::new(
            Pose::new(-0.8965602146965073, -1.6598405588842262, -1.386364058701755),
            0.1,
            0.010000000000000004,
        ),
    ];
    let goal = Pose::new(-0.8048659848758319, -2.1513608211497743, -1.386364058701755);
    let gains = Gains::new(2.9660889140788567, 0.7901527844659835).expect("valid gains");
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let start = Pose::new(
        0.011881957114860177,
        0.028190154037980773,
        2.506000712708742,
    );
    let seq = Sequencer::new(path, Config::default()).expect("valid");
    robot_ready(&user_loop(seq, start, H, T_MAX), &goal).unwrap();
}

/// Checks proofs/profiles.md §10: the speed scale is [`Config::speed_scale`]: `Config::default()`
/// has [`SpeedScale::Path`] (V = max |v_i|), `Config::paper()` [`SpeedScale::Off`];
/// `Sequencer::new` takes V from the field (`Fixed(v)` gives v, `Off` none, none under
/// `ProfileFrom::Waypoint` whatever the field) and rejects a `Fixed` speed that is not finite
/// and > 0 with a [`ConfigError`] naming `speed_scale`. On the example of the leg after a stop a
/// fixed V = [`FIXED_SCALE`] below the path's 0.631 m/s reaches the commands: no sample of the
/// 1 kHz loop exceeds it (to [`SCALE_ROUNDING`]), and the run arrives; with `Off` a sample exceeds
/// 0.631 m/s.
#[test]
fn the_speed_scale_is_a_configuration_field() {
    assert_eq!(Config::<f64>::default().speed_scale, SpeedScale::Path);
    assert_eq!(Config::<f64>::paper().speed_scale, SpeedScale::Off);
    let (waypoints, goal, gains) = stop_then_terminal();
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let with = |speed_scale| Config {
        speed_scale,
        ..Config::default()
    };
    let scale = |config| Sequencer::new(path, config).map(|s| s.speed_scale());
    assert_eq!(scale(with(SpeedScale::Path)), Ok(Some(0.631)));
    assert_eq!(
        scale(with(SpeedScale::Fixed(FIXED_SCALE))),
        Ok(Some(FIXED_SCALE))
    );
    assert_eq!(scale(with(SpeedScale::Off)), Ok(None));
    let printed = Config {
        speed_scale: SpeedScale::Fixed(FIXED_SCALE),
        ..Config::paper()
    };
    assert_eq!(scale(printed), Ok(None), "no scale under the printed rules");
    for bad in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        match scale(with(SpeedScale::Fixed(bad))) {
            Err(ConfigError::OutOfRange { field, range, .. }) => {
                assert_eq!((field, range), ("speed_scale", "> 0"), "Fixed({bad})");
            }
            other => panic!("Fixed({bad}) gave {other:?}"),
        }
    }
    let seq = Sequencer::new(path, with(SpeedScale::Fixed(FIXED_SCALE))).expect("valid");
    let (samples, arrived) = leg_loop(seq, waypoints[0].pose, T_MAX);
    assert!(arrived, "arrives under V = {FIXED_SCALE}");
    let top = samples.iter().map(|s| s.v.abs()).fold(0.0, f64::max);
    assert!(
        top <= FIXED_SCALE * (1.0 + SCALE_ROUNDING),
        "max |v| = {top}"
    );
    let seq = Sequencer::new(path, with(SpeedScale::Off)).expect("valid");
    let (samples, _) = leg_loop(seq, waypoints[0].pose, T_MAX);
    let top_off = samples.iter().map(|s| s.v.abs()).fold(0.0, f64::max);
    assert!(top_off > 0.631, "without the scale max |v| = {top_off}");
}

/// The fixed speed scale of [`the_speed_scale_is_a_configuration_field`] \[m/s\]: below the
/// example's largest waypoint speed, 0.631 m/s.
const FIXED_SCALE: f64 = 0.4;

/// Checks proofs/profiles.md §2 (c) for a switch with b1_s ≤ 0: a cart that switches facing away
/// from p_I with v_s·a_s > 0 takes the jump back as g·b1·a, not as a speed bump. The case of
/// limits.md §2's first drawn switch facing back, unlimited, in a 1 kHz loop: p_1 = 0 at 0.59 m/s,
/// the goal (0.5, 0, 0), γ = 1.48, k = 3.95, from (0.56 mm, 3.6 mm, 0); the start law brings the
/// cart into ε of p_1 turned round, and it switches onto the terminal leg with b1_s = −0.79,
/// a_s = −0.50 m and v_s = −1.4e-3 m/s. From the switch to the arrival a keeps its sign (the cart
/// does not pass p_n) and every sample's speed is within G·|a| (G = `stop_gain(γ)` = (B + 2)γ:
/// the law's γB|a| plus the term g·b1·a with |g| ≤ 2γ/B), so the speed term shrinks with a; the
/// run arrives. (With a speed bump there, the rule before, a sample exceeded G·|a|.)
#[test]
fn a_switch_facing_away_from_the_point_takes_the_jump_back_as_g_a() {
    let waypoints = [Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        0.590247616574459,
        0.004541973526338113,
    )];
    let goal = Pose::new(0.5, 0.0, 0.0);
    let gains = Gains::new(1.4756190414361474, 3.9460752770900416).expect("valid gains");
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let mut seq = Sequencer::new(path, Config::default()).expect("valid");
    let q = Pose::new(0.000556829396235108, 0.003590844033649504, 0.0);
    let mut samples = Vec::new();
    let mut run = UserLoop::new(&mut seq, q, H);
    for _ in 0..(T_MAX / H) as u32 {
        if run.controller().arrived() {
            break;
        }
        let s = run.sample();
        samples.push((s.pose, s.step));
    }
    assert!(seq.arrived(), "arrives");
    let s = samples
        .iter()
        .position(|(_, st)| st.index == 2)
        .expect("switches onto the terminal leg");
    let (q_s, at) = samples[s];
    let v_s = samples[s - 1].1.command.v;
    let b1_s = circle::eval(&error_frame(&q_s, &goal)).b1;
    assert!(b1_s <= 0.0, "b1_s = {b1_s}: facing away from p_n");
    assert!(
        v_s * at.a > 0.0,
        "v_s·a_s = {}: the rule's b1 case",
        v_s * at.a
    );
    let g = stop_gain(gains.gamma());
    for (q, st) in &samples[s..] {
        assert!(st.a * at.a > 0.0, "a = {} at {q:?}: passed p_n", st.a);
        assert!(
            st.command.v.abs() <= g * st.a.abs(),
            "|v| = {} above G·|a| = {} at {q:?}",
            st.command.v.abs(),
            g * st.a.abs()
        );
    }
    println!(
        "switch at b1_s = {b1_s}, a_s = {}, v_s = {v_s}; max |v|/|a| after it {}",
        at.a,
        samples[s..]
            .iter()
            .map(|(_, st)| st.command.v.abs() / st.a.abs())
            .fold(0.0, f64::max)
    );
}

/// A switch facing away from p_2: the stop p_1 = 0 (speed `v1`, ε = 1 cm), the goal (`d`, 0, 0),
/// γ = `gamma`, k = `k`; the cart drives to p_1 from `before` long after the start (the speed
/// commanded there is the switch speed v_s) and is switched onto the terminal leg at `at`, in a
/// loop at period `h`.
#[derive(Debug, Clone, Copy)]
struct FacingAway {
    d: f64,
    v1: f64,
    gamma: f64,
    k: f64,
    before: Pose<f64>,
    at: Pose<f64>,
    h: f64,
}

/// The run of a [`FacingAway`] switch.
#[derive(Debug)]
struct FacingAwayRun {
    /// b1, a about p_2 at the switch, and the speed commanded just before it.
    b1_s: f64,
    a_s: f64,
    v_s: f64,
    /// The largest |v|/(G·|a|) over the samples from the switch on (G = `stop_gain(γ)`).
    speed_ratio: f64,
    /// The error pose about p_2 at the first sample whose a has not the sign of a_s.
    crossing: Option<(f64, f64)>,
    /// The samples whose v has the sign opposite to the last nonzero v before.
    sign_changes: usize,
    arrived: bool,
}

fn facing_away(c: &FacingAway) -> FacingAwayRun {
    let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), c.v1, 0.01)];
    let goal = Pose::new(c.d, 0.0, 0.0);
    let gains = Gains::new(c.gamma, c.k).expect("valid gains");
    let path = Path::new(&legs, goal, gains).expect("valid path");
    let mut seq = Sequencer::new(path, Config::default()).expect("default config");
    let t0 = 10.0;
    let v_s = seq.step(t0, &c.before).command.v;
    let q = c.at;
    let e = circle::eval(&error_frame(&q, &goal));
    seq.advance_index(t0, &q);
    assert_eq!(seq.index(), 2);
    let g = stop_gain(gains.gamma());
    let mut out = FacingAwayRun {
        b1_s: e.b1,
        a_s: e.a,
        v_s,
        speed_ratio: 0.0,
        crossing: None,
        sign_changes: 0,
        arrived: false,
    };
    let mut last_v = v_s;
    let mut run = UserLoop::new(&mut seq, q, c.h).starting_at(t0);
    for _ in 0..(T_MAX / c.h) as u32 {
        if run.controller().arrived() {
            break;
        }
        let s = run.sample();
        let (q, step) = (s.pose, s.step);
        out.speed_ratio = out
            .speed_ratio
            .max(step.command.v.abs() / (g * step.a.abs()));
        if step.a * e.a < 0.0 && out.crossing.is_none() {
            let q_e = error_frame(&q, &goal);
            out.crossing = Some((q_e.x_e, q_e.y_e));
        }
        out.sign_changes += usize::from(step.command.v * last_v < 0.0);
        if step.command.v != 0.0 {
            last_v = step.command.v;
        }
    }
    out.arrived = seq.arrived();
    out
}

/// The fast switch facing away of proofs/profiles.md §2 (c): the cart drives back to the stop
/// p_1 = 0 at about 1 m/s (γ = k = 2, half a metre ahead of it) and is switched onto the terminal
/// leg to (1, 0, 0) at (0.95, 0, 1.9), facing away from p_2, in a loop at period `h`.
fn fast_facing_away(h: f64) -> FacingAwayRun {
    facing_away(&FacingAway {
        d: 1.0,
        v1: 0.0,
        gamma: 2.0,
        k: 2.0,
        before: Pose::new(0.5, 0.0, 0.0),
        at: Pose::new(0.95, 0.0, 1.9),
        h,
    })
}

/// The samples at which a run from a switch facing away may reverse v, at most: proofs/profiles.md
/// §11 (◇ measured: 1 on [`fast_facing_away`], the turn round, and 2 on switches whose v_s points
/// the other way, in [`generated_fast_switches_facing_away_turn_round_without_chattering`]).
const FACING_AWAY_SIGN_CHANGES: usize = 2;

/// Checks proofs/profiles.md §11 for a fast switch with b1_s ≤ 0 ([`fast_facing_away`]:
/// b1_s = −0.32, a_s = −0.05 m, v_s = −1.0 m/s): the jump is taken back as g·b1·a (capped);
/// in a 10 kHz and a 1 kHz loop v reverses at no more than [`FACING_AWAY_SIGN_CHANGES`] samples
/// (the g·a term reversed it at 6922 samples on p_2's y axis), every sample's speed from the
/// switch on is within G·|a| (G = `stop_gain(γ)`; the speed bump reached 2.4 G|a|), and the run
/// arrives.
#[test]
fn a_fast_switch_facing_away_from_the_point_turns_round_without_chattering() {
    for h in [1e-4, 1e-3] {
        let r = fast_facing_away(h);
        assert!(r.b1_s <= 0.0, "b1_s = {}: facing away from p_2", r.b1_s);
        assert!(r.v_s * r.a_s > 0.0, "v_s·a_s = {}", r.v_s * r.a_s);
        assert!(r.sign_changes <= FACING_AWAY_SIGN_CHANGES, "h = {h}: {r:?}");
        assert!(r.speed_ratio <= 1.0, "h = {h}: {r:?}");
        assert!(r.arrived, "h = {h}: {r:?}");
        println!("h = {h}: {r:?}");
    }
}

/// Checks proofs/profiles.md §11 on generated fast switches facing away: the goal at d in
/// [0.3, 2] m, v_1 = 0 or in [0.1, 1] m/s (at most 0.99·`TERMINAL_SPEED_RATIO`·γd), γ and k in [0.5, 4]; the cart commanded by the start
/// law from (x, 0, 0), x in [−d, d] (|v_s| up to the path's speed scale), then switched within
/// 5 cm of p_1 with a heading away from p_2 (θ within 1.4 rad of π, b1_s ≤ 0), in a 1 kHz loop:
/// v reverses at no more than [`FACING_AWAY_SIGN_CHANGES`] samples, every sample's speed is
/// within G·|a|, and the run arrives.
#[test]
fn generated_fast_switches_facing_away_turn_round_without_chattering() {
    let case = (
        0.3..=2.0f64,
        prop_oneof![Just(0.0), 0.1..=1.0f64],
        0.5..=4.0f64,
        0.5..=4.0f64,
        -1.0..=1.0f64,
        (-0.05..=0.05f64, -0.05..=0.05f64, -1.4..=1.4f64),
    );
    runner(TRAJECTORY_CASES)
        .run(&case, |(d, v1, gamma, k, u, (x, y, th))| {
            let c = FacingAway {
                d,
                v1: v1.min(0.99 * TERMINAL_SPEED_RATIO * gamma * d),
                gamma,
                k,
                before: Pose::new(u * d, 0.0, 0.0),
                at: Pose::new(x, y, PI + th),
                h: H,
            };
            let r = facing_away(&c);
            prop_assume!(r.b1_s <= 0.0);
            prop_assert!(r.sign_changes <= FACING_AWAY_SIGN_CHANGES, "{c:?}: {r:?}");
            prop_assert!(r.speed_ratio <= 1.0, "{c:?}: {r:?}");
            prop_assert!(r.arrived, "{c:?}: {r:?}");
            Ok(())
        })
        .unwrap();
}

/// Checks proofs/profiles.md §11 on the generated case that the rule g·a held on 𝒟: the goal at
/// (0.3, 0, 0), γ = 3.75, k = 0.5, v_1 = 0, the cart commanded at v_s = +1.01 m/s (a speed away
/// from p_2, v_s·a_s < 0) and switched at (19 mm, 0, 3.36), b1_s = −0.98, a_s = −0.28 m: under g·a
/// it crossed p_2's y axis 35 cm beside p_2 and reversed v at 24 samples at 1 kHz (222 at 10 kHz);
/// under g·b1·a, at 1 kHz and 10 kHz, v reverses at no more than [`FACING_AWAY_SIGN_CHANGES`]
/// samples, every sample's speed is within G·|a|, and the run arrives.
#[test]
fn a_generated_switch_facing_away_with_a_speed_away_does_not_chatter() {
    let c = FacingAway {
        d: 0.3,
        v1: 0.0,
        gamma: 3.7519775908925057,
        k: 0.5,
        before: Pose::new(-0.2704098142326804, 0.0, 0.0),
        at: Pose::new(0.019322867133663435, 0.0, 3.358700009256561),
        h: H,
    };
    for h in [H, 1e-4] {
        let r = facing_away(&FacingAway { h, ..c });
        assert!(r.b1_s < 0.0 && r.v_s * r.a_s < 0.0, "h = {h}: {r:?}");
        assert!(r.sign_changes <= FACING_AWAY_SIGN_CHANGES, "h = {h}: {r:?}");
        assert!(r.speed_ratio <= 1.0, "h = {h}: {r:?}");
        assert!(r.arrived, "h = {h}: {r:?}");
    }
}
