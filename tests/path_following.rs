//! Path following from starts near p_1 along generated paths of lines and arcs
//! (proofs/path-following.md): every waypoint visited in order, no overshoot, the deviation bound
//! of eq. (27), the speed at every kind of switch, Theorem 1 over its whole region, invariance
//! under a rigid motion, and coarse sampling.
//!
//! The starts are [`valid_path_near_start`]: within 5 cm and 0.3 rad of p_1, in every direction,
//! so the cart enters the path off its nominal arcs (the tests of proofs/sequencer.md start
//! exactly at p_1). Sampled runs close the loop with a zero-order hold (`Sequencer::step` at every
//! sample, `Pose::advance` between); continuous runs are `sim::run_path` (RK4 at the largest step
//! it accepts, at most 1 ms, events located).
//!
//! The trajectory-level properties run [`TRAJECTORY_CASES`] proptest cases rather than the
//! default 256: each case simulates a whole path (10⁴–10⁶ samples, ≈ 10 ms sampled and ≈ 40 ms
//! continuous in the test profile, against microseconds for a pointwise case), so 128 cases (512 for
//! the cheap coarse runs of §7) keep the file near 20 s. `PROPTEST_CASES` overrides.

mod common;

use common::arc::distance_to_arc;
use common::strategies::*;
use common::theorem::{B1_MAX, BOUND_SLACK, check_theorem_1};
use common::user_loop::UserLoop;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use sordalen::path::Profile;
use sordalen::sequencer::{Config, Phase, Switch};
use sordalen::sim::{self, Outcome, Settings};
use sordalen::{
    Command, ErrorPose, Gains, Path, Pose, Sequencer, Step, Waypoint, circle, error_frame,
    wrap_angle,
};

const EPS: f64 = f64::EPSILON;

/// The sample period of the fine sampled runs [s]: 1 kHz, as in the paper's example.
const H_FINE: f64 = 1e-3;

/// Trajectory-level proptest cases (see the module docs); `PROPTEST_CASES` overrides.
const TRAJECTORY_CASES: u32 = 128;

/// The simulated time after which a run that has not arrived fails [s]. Derived as in
/// tests/sequencer.rs for the generated domain: < 85 s per leg for five legs, and the terminal
/// leg converges at the rate ≥ |v_{n−1}|/|d_{n−1}| ≥ 0.1/3 s⁻¹ (< 575 s from 3 m to 1.5e-8 m);
/// the Start phase from ≤ 5 cm adds a few seconds. 1200 s covers the sum with room.
const T_MAX: f64 = 1200.0;

/// Rounding of a coordinate computed in a waypoint's frame, per unit of the coordinate scale C
/// (the largest coordinate magnitude involved, ≥ 1 m). Derived: x_e = cos θ·dx + sin θ·dy rounds
/// the two differences, the two products and the sum: < 4ε·C; a distance from two such
/// coordinates (a hypot or the arc formula of [`distance_to_arc`]) adds a few ε relative; 16ε·C
/// covers both with a factor 2 of room.
const FRAME_ROUNDING: f64 = 16.0 * EPS;

/// The rules a property runs under: the paper's as printed ([`Config::paper`]), which every
/// claim of proofs/path-following.md is stated for, or the crate's default rules
/// ([`Config::default`], proofs/profiles.md), under which the properties named
/// `…_under_the_default_rules` run the same checks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rules {
    Paper,
    Default,
}

thread_local! {
    /// The rules of the property running on this thread ([`Rules::Paper`] unless
    /// [`under_default_rules`] set them).
    static RULES: core::cell::Cell<Rules> = const { core::cell::Cell::new(Rules::Paper) };
}

/// The configuration of the rules in force ([`RULES`]).
fn config() -> Config<f64> {
    match RULES.get() {
        Rules::Paper => Config::paper(),
        Rules::Default => Config::default(),
    }
}

/// Runs `property` under the default rules, then restores the printed ones (also when it
/// panics: the harness may run the next test on the same thread).
fn under_default_rules(property: impl FnOnce()) {
    struct Restore;
    impl Drop for Restore {
        fn drop(&mut self) {
            RULES.set(Rules::Paper);
        }
    }
    let _restore = Restore;
    RULES.set(Rules::Default);
    property();
}

/// A runner of `default` cases (`PROPTEST_CASES` overrides) recording failures beside this file.
fn runner(default: u32) -> TestRunner {
    common::runner(default, file!())
}

/// The circle map of the pose `q` about `target` (the sequencer's own frame computation).
fn map_about(q: &Pose<f64>, target: &Pose<f64>) -> circle::CircleMap<f64> {
    circle::eval(&error_frame(q, target))
}

/// The largest coordinate magnitude of the poses, at least 1 m.
fn scale(poses: &[Pose<f64>]) -> f64 {
    poses
        .iter()
        .fold(1.0_f64, |m, p| m.max(p.x.abs()).max(p.y.abs()))
}

/// p_i of a path.
fn pose(path: &Path<'_, f64>, i: usize) -> Pose<f64> {
    path.pose(i).expect("1 ≤ i ≤ n")
}

// ---------------------------------------------------------------------------------------------
// Runs.

/// One sample of a sampled run: its time, the pose measured, the sequencer before and after its
/// step, and the step.
struct Visit<'s, 'a> {
    t: f64,
    q: Pose<f64>,
    before: &'s Sequencer<'a, f64>,
    after: &'s Sequencer<'a, f64>,
    step: Step<f64>,
}

/// The end of a sampled run: whether it reported `Arrived` by [`T_MAX`], and the last pose.
struct End {
    arrived: bool,
    t: f64,
    q: Pose<f64>,
}

/// Runs the sequencer on `path` from `q0` sampled at period `h` (t_j = j·h) until the first sample
/// that reports `Arrived` or [`T_MAX`], holding each command for h, and calls `visit` at every
/// sample.
fn sampled<'a>(
    path: Path<'a, f64>,
    q0: Pose<f64>,
    h: f64,
    visit: impl FnMut(&Visit<'_, 'a>) -> Result<(), TestCaseError>,
) -> Result<End, TestCaseError> {
    sampled_until(path, q0, h, T_MAX, visit)
}

/// [`sampled`] with `t_max` in place of [`T_MAX`].
fn sampled_until<'a>(
    path: Path<'a, f64>,
    q0: Pose<f64>,
    h: f64,
    t_max: f64,
    mut visit: impl FnMut(&Visit<'_, 'a>) -> Result<(), TestCaseError>,
) -> Result<End, TestCaseError> {
    let mut seq = Sequencer::new(path, config()).expect("the default configuration is valid");
    let mut user = UserLoop::new(&mut seq, q0, h);
    loop {
        let (t, q) = (user.t_next(), user.pose());
        if t > t_max {
            return Ok(End {
                arrived: false,
                t,
                q,
            });
        }
        let before = *user.controller();
        let step = user.sample().step;
        visit(&Visit {
            t,
            q,
            before: &before,
            after: user.controller(),
            step,
        })?;
        if step.phase == Phase::Arrived {
            return Ok(End {
                arrived: true,
                t,
                q,
            });
        }
    }
}

/// The RK4 step of the continuous runs: 1 ms, or the largest step `run_path` accepts for `path`
/// (step·max(|v_{i−1}|, |v_i|) ≤ ε_i/2, the same expression), whichever is smaller.
fn continuous_step(path: &Path<'_, f64>) -> f64 {
    (2..path.len())
        .filter_map(|i| {
            let (leg, eps) = (path.leg(i)?, path.eps(i)?);
            Some(eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs())))
        })
        .fold(H_FINE, f64::min)
}

/// The continuous run of `path` from `q0` for [`T_MAX`] (it stops at arrival).
fn continuous(path: Path<'_, f64>, q0: Pose<f64>) -> Outcome {
    let seq = Sequencer::new(path, config()).expect("the default configuration is valid");
    let settings = Settings::continuous(continuous_step(&path)).for_duration(T_MAX);
    sim::run_path(seq, q0, &settings).expect("the step is within the accepted limit")
}

/// Checks that `q` is at p_n within the arrival tolerances. Exact by construction: the sequencer
/// latched Align at a pose whose distance (computed by the same `Frame::error`) was within the
/// arrival distance, v = 0 from then on leaves the position unchanged bit for bit (the chord of
/// `Pose::advance` and every RK4 increment are 0), and it reported `Arrived` at this pose.
fn check_arrived(path: &Path<'_, f64>, q: &Pose<f64>) -> Result<(), TestCaseError> {
    let e = error_frame(q, &path.goal());
    let c = config();
    prop_assert!(
        e.x_e.hypot(e.y_e) <= c.arrival_distance,
        "final distance {:e}",
        e.x_e.hypot(e.y_e)
    );
    prop_assert!(
        e.theta_e.abs() <= c.arrival_heading,
        "final heading error {:e}",
        e.theta_e
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// §1 Every waypoint in order.

/// Checks proofs/path-following.md §1: from a start near p_1 along a generated path, sampled at
/// 1 kHz and in continuous time (RK4 with located events), the index takes the values 1, 2, …, n
/// in order by steps of +1, every switch is the paper's (`Switch::Reached`, |a| ≤ ε_I about the
/// p_I it leaves, recomputed here), and the cart arrives at p_n within the arrival tolerances.
#[test]
fn every_waypoint_is_visited_in_order() {
    runner(TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let n = path.len();

            let mut indices = vec![1];
            let end = sampled(path, case.start, H_FINE, |s| {
                let (old, new) = (s.before.index(), s.after.index());
                match s.step.switch {
                    None => {
                        prop_assert_eq!(new, old, "the index moved without a switch at t = {}", s.t)
                    }
                    Some(kind) => {
                        prop_assert_eq!(
                            new,
                            old + 1,
                            "switch from {} to {} at t = {}",
                            old,
                            new,
                            s.t
                        );
                        prop_assert_eq!(kind, Switch::Reached, "at t = {}", s.t);
                        let a = map_about(&s.q, &pose(&path, old)).a;
                        let eps = path.eps(old).expect("ε_I below n");
                        prop_assert!(
                            a.abs() <= eps,
                            "switched at |a| = {:e} > ε = {eps}",
                            a.abs()
                        );
                        indices.push(new);
                    }
                }
                Ok(())
            })?;
            prop_assert!(end.arrived, "sampled run did not arrive by t = {}", end.t);
            prop_assert_eq!(&indices, &(1..=n).collect::<Vec<_>>());
            check_arrived(&path, &end.q)?;

            let out = continuous(path, case.start);
            prop_assert!(out.arrival_time.is_some(), "continuous run did not arrive");
            let to: Vec<usize> = out.switches.iter().map(|r| r.to_index).collect();
            prop_assert_eq!(&to, &(2..=n).collect::<Vec<_>>());
            for r in &out.switches {
                let old = r.to_index - 1;
                // Exact: the event's guard |a| − ε ≤ 0 was evaluated at this very pose.
                let a = map_about(&r.pose, &pose(&path, old)).a;
                prop_assert!(
                    a.abs() <= path.eps(old).expect("ε_I"),
                    "continuous switch at |a| = {:e}",
                    a.abs()
                );
            }
            let steps_ok = out
                .samples
                .windows(2)
                .all(|w| w[1].index == w[0].index || w[1].index == w[0].index + 1);
            prop_assert!(steps_ok, "the recorded index skipped or went back");
            check_arrived(&path, &out.final_pose())?;
            Ok(())
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// §2 No overshoot.

/// arctan(2/π): a leg driven by the feedback law and entered with |α| at most this never crosses
/// its target's set 𝒟 (proofs/convergence.md §1).
const ALPHA_NO_CROSSING: f64 = 0.566_911_504_941_009_4;

/// Checks proofs/path-following.md §2: the cart enters each ε_i-neighbourhood before it passes
/// p_i. On leg i (2 ≤ i < n), at every sample (1 kHz) and every recorded RK4 step before the
/// switch away from p_i, the cart is strictly before p_i's y axis in the leg's direction of motion
/// (σ·x_e < 0); the switch is `Reached`, never `Crossed` (continuously: it is the |a| − ε guard,
/// not the crossing guard, that fires); and on the last leg, entered with |α| ≤ arctan(2/π) about
/// p_n, the cart does not pass p_n before it is within the arrival distance. (The last leg is
/// driven by the feedback law, which crosses p_n's 𝒟 only where |tan α| > 2/π, and |α| only
/// decays: proofs/convergence.md §1. Entered with a larger |α| it may pass p_n once, beside it,
/// which is not claimed: proofs/path-following.md N1.)
#[test]
fn no_overshoot_before_each_switch() {
    runner(TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            // σ·x_e about p_I for a pose on leg I (I ≥ 2).
            let along = |q: &Pose<f64>, i: usize| {
                let leg = path.leg(i).expect("leg I");
                leg.direction * error_frame(q, &leg.target).x_e
            };
            let n = path.len();
            // |α| about p_n when the last leg starts: the premise of the check on that leg.
            let mut last_leg_alpha: Option<f64> = None;
            sampled(path, case.start, H_FINE, |s| {
                let i = s.before.index();
                if s.after.index() == n && last_leg_alpha.is_none() {
                    last_leg_alpha = Some(s.step.alpha.abs());
                }
                // The last leg is claimed only inside the premise |α(0)| ≤ arctan(2/π)
                // (outside it: Not claimed N1); every other leg always.
                let claimed = i < n || last_leg_alpha.is_some_and(|a| a <= ALPHA_NO_CROSSING);
                if !claimed {
                    return Ok(());
                }
                if let Some(kind) = s.step.switch {
                    prop_assert_eq!(
                        kind,
                        Switch::Reached,
                        "switch at t = {} away from p_{}",
                        s.t,
                        i
                    );
                } else if i >= 2 && !matches!(s.step.phase, Phase::Align | Phase::Arrived) {
                    let x = along(&s.q, i);
                    prop_assert!(
                        x < 0.0,
                        "on leg {i} past p_{i}'s y axis (σ·x_e = {x:e}) at t = {} without a switch",
                        s.t
                    );
                }
                Ok(())
            })?;
            let out = continuous(path, case.start);
            for r in &out.switches {
                let old = r.to_index - 1;
                let a = map_about(&r.pose, &pose(&path, old)).a;
                prop_assert!(
                    a.abs() <= path.eps(old).expect("ε_I"),
                    "the crossing guard fired at t = {} (|a| = {:e})",
                    r.t,
                    a.abs()
                );
            }
            // A recorded step is at the state after its events: one still on leg i has not
            // reached p_i's neighbourhood.
            let last_leg_alpha = out
                .samples
                .iter()
                .find(|s| s.index == n)
                .map(|s| map_about(&s.pose, &pose(&path, n)).alpha.abs());
            for s in out.samples.iter().filter(|s| {
                s.index >= 2
                    && !matches!(s.phase, Phase::Align | Phase::Arrived)
                    && !(s.index == n && last_leg_alpha.is_some_and(|a| a > ALPHA_NO_CROSSING))
            }) {
                let x = along(&s.pose, s.index);
                prop_assert!(
                    x < 0.0,
                    "continuous: on leg {} past the axis (σ·x_e = {x:e}) at t = {}",
                    s.index,
                    s.t
                );
            }
            Ok(())
        })
        .unwrap();
}

/// Rounding allowed in the jump of b1·a across 𝒟, per unit of its scale (π/2)|y_e|·B
/// (B = √(1 + π²/4) ≥ |b1|). Derived: a and b1 are each accurate to a few ulps
/// (proofs/circle-map.md §6, measured ≤ 2 ulps), each product b1·a rounds once and the difference
/// once, so the error is < 16ε of the scale; the factor 4 is room. The points evaluated are
/// f64::MIN_POSITIVE off 𝒟, which moves the limits by O(MIN_POSITIVE/|y_e|), far below that.
const D_JUMP_ROUNDING: f64 = 64.0 * EPS;

/// Checks proofs/path-following.md §2 (Not claimed N1): the withdrawn claim "on the last leg
/// the cart never passes p_n" fails on the case kept in the regression file (p_1 = 0 at rest, p_2 beside a tight turn,
/// γ = 3.13, k = 0.5, from 2 cm beside p_1), sampled at 1 kHz under the printed rules: the last
/// leg is entered with |α(0)| > arctan(2/π) (outside the premise of §2), the cart crosses p_2's
/// y axis while farther than the arrival distance from p_2, i.e. across p_2's 𝒟, and it still
/// arrives. At the crossing the sequencer's own law, evaluated at the error poses on the two sides
/// of 𝒟 (x_e = ±MIN_POSITIVE, the cart's y_e and θ_e), gives limits of b1·a that differ by
/// π|y_e||cos θ_e| and speeds that differ by γfπ|y_e||cos θ_e|, f = v/(−γ b1 a) the law's factor:
/// the jump is the point law's (§2 of the proof), not a rule of the sequencer.
#[test]
fn last_leg_can_cross_the_goal_s_set_d_with_a_speed_jump() {
    let waypoints = [Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        0.0,
        0.010_000_000_000_000_004,
    )];
    let goal = Pose::new(
        0.196_779_295_991_181_7,
        -0.359_573_981_646_220_73,
        -2.140_123_362_909_093_4,
    );
    let gains = Gains::new(3.130_073_000_217_335_4, 0.5).expect("valid gains");
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let q0 = Pose::new(-0.006_676_693_331_665_842, -0.019_495_002_082_947_858, 0.0);
    let n = path.len();
    let arrival = config().arrival_distance;
    let (mut alpha0, mut prev_along, mut prev_v, mut crossings) = (None, None::<f64>, 0.0, 0_u32);
    let end = sampled(path, q0, H_FINE, |s| {
        if s.after.index() != n || matches!(s.step.phase, Phase::Align | Phase::Arrived) {
            return Ok(());
        }
        let leg = *s.after.leg().expect("the last leg");
        alpha0.get_or_insert(s.step.alpha.abs());
        let e = error_frame(&s.q, &leg.target);
        let along = leg.direction * e.x_e;
        if prev_along.is_some_and(|p| p < 0.0) && along >= 0.0 && e.x_e.hypot(e.y_e) > arrival {
            crossings += 1;
            let side = |x: f64| circle::eval(&ErrorPose::new(x, e.y_e, e.theta_e));
            let (plus, minus) = (side(f64::MIN_POSITIVE), side(-f64::MIN_POSITIVE));
            let law = |z: &circle::CircleMap<f64>| s.after.evaluate(s.t, z).command.v;
            let (v_plus, v_minus) = (law(&plus), law(&minus));
            let ba_jump = (plus.b1 * plus.a - minus.b1 * minus.a).abs();
            let predicted = PI * e.y_e.abs() * e.theta_e.cos().abs();
            let scale = FRAC_PI_2 * e.y_e.abs() * B1_MAX;
            prop_assert!(
                (ba_jump - predicted).abs() <= D_JUMP_ROUNDING * scale,
                "jump of b1·a {ba_jump:e} against π|y_e||cos θ_e| = {predicted:e}"
            );
            let f = v_plus / (-gains.gamma() * plus.b1 * plus.a);
            let v_predicted = gains.gamma() * f * predicted;
            prop_assert!(
                ((v_plus - v_minus).abs() - v_predicted).abs()
                    <= gains.gamma() * f * 2.0 * D_JUMP_ROUNDING * scale,
                "speed jump {:e} against γfπ|y_e||cos θ_e| = {v_predicted:e}",
                (v_plus - v_minus).abs()
            );
            eprintln!(
                "N1: crossed p_n's 𝒟 at t = {:.3} s, |y_e| = {:.3} m, v {v_plus:.3} | {v_minus:.3} m/s \
                 (jump {:.3}, predicted {v_predicted:.3}), sampled v {:.3} → {:.3}",
                s.t,
                e.y_e.abs(),
                (v_plus - v_minus).abs(),
                prev_v,
                s.step.command.v
            );
        }
        prev_along = Some(along);
        prev_v = s.step.command.v;
        Ok(())
    })
    .unwrap();
    assert!(end.arrived, "did not arrive by t = {}", end.t);
    let alpha0 = alpha0.expect("reached the last leg");
    assert!(
        alpha0 > ALPHA_NO_CROSSING,
        "|α(0)| = {alpha0} is inside the premise of §2"
    );
    assert!(
        crossings >= 1,
        "the cart did not pass p_n beside it: N1 would hold here"
    );
}

// ---------------------------------------------------------------------------------------------
// §3 The deviation bound of eq. (27).

/// What one leg of a run saw, for the deviation bound.
#[derive(Debug, Clone, Copy, Default)]
struct LegDeviation {
    /// i.
    index: usize,
    /// α about p_i at the switch onto the leg [rad].
    alpha0: f64,
    /// The largest distance from the nominal arc [m].
    deviation: f64,
    /// sup |v| on the leg [m/s].
    v_sup: f64,
    /// The largest deviation/(∫₀^t |v sin α| dτ + ε_{i−1}) on the leg (sampled runs only): the
    /// geometric step of eq. (27), measured.
    geometric_ratio: f64,
    /// The left Riemann sum of |v sin α| over the leg's samples, Σ|v_j sin α_j|·h (sampled runs
    /// only): the integral of eq. (27) [m].
    integral: f64,
    /// The time the leg's samples cover, their number times h (sampled runs only) [s].
    duration: f64,
    /// The coordinate scale C [m].
    scale: f64,
    /// Whether the leg was entered by the paper's switch (`Switch::Reached`, |a| ≤ ε_{i−1} about
    /// p_{i−1}), not by the crossing rule (sampled runs; continuous ones are all the paper's
    /// here, checked by §2).
    reached: bool,
}

/// Per-leg deviation statistics of a sampled run at period `h`.
fn sampled_deviations(
    path: Path<'_, f64>,
    q0: Pose<f64>,
    h: f64,
    t_max: f64,
) -> Result<Vec<LegDeviation>, TestCaseError> {
    let mut legs: Vec<LegDeviation> = Vec::new();
    let mut integral = 0.0;
    let end = sampled_until(path, q0, h, t_max, |s| {
        let i = s.after.index();
        if s.step.switch.is_some() {
            legs.push(LegDeviation {
                index: i,
                alpha0: s.step.alpha,
                reached: s.step.switch == Some(Switch::Reached),
                ..LegDeviation::default()
            });
            integral = 0.0;
        }
        if i < 2 || matches!(s.step.phase, Phase::Align | Phase::Arrived) {
            return Ok(());
        }
        let leg = s.after.leg().expect("leg i");
        let prev = pose(&path, i - 1);
        let dev = distance_to_arc(&s.q, &prev, &leg.target, leg.d);
        let eps_prev = path.eps(i - 1).expect("ε_{i−1}");
        let cur = legs.last_mut().expect("a leg starts with a switch");
        cur.deviation = cur.deviation.max(dev);
        cur.v_sup = cur.v_sup.max(s.step.command.v.abs());
        cur.geometric_ratio = cur.geometric_ratio.max(dev / (integral + eps_prev));
        cur.scale = cur.scale.max(scale(&[s.q, prev, leg.target]));
        integral += (s.step.command.v * s.step.alpha.sin()).abs() * h;
        cur.integral = integral;
        cur.duration += h;
        Ok(())
    })?;
    prop_assert!(end.arrived);
    Ok(legs)
}

/// Per-leg deviation statistics of a continuous run (the geometric ratio is not computed).
fn continuous_deviations(path: Path<'_, f64>, q0: Pose<f64>) -> Vec<LegDeviation> {
    let out = continuous(path, q0);
    let mut legs: Vec<LegDeviation> = out
        .switches
        .iter()
        .map(|r| {
            let alpha0 = map_about(&r.pose, &pose(&path, r.to_index)).alpha;
            LegDeviation {
                index: r.to_index,
                alpha0,
                reached: true,
                ..LegDeviation::default()
            }
        })
        .collect();
    for s in out
        .samples
        .iter()
        .filter(|s| s.index >= 2 && !matches!(s.phase, Phase::Align | Phase::Arrived))
    {
        let leg = path.leg(s.index).expect("leg i");
        let prev = pose(&path, s.index - 1);
        let cur = &mut legs[s.index - 2];
        cur.deviation = cur
            .deviation
            .max(distance_to_arc(&s.pose, &prev, &leg.target, leg.d));
        cur.v_sup = cur.v_sup.max(s.command.v.abs());
        cur.scale = cur.scale.max(scale(&[s.pose, prev, leg.target]));
    }
    legs
}

/// The bound of §3 for leg `dev` of `path`: V|α(0)|/k·`growth` + ε_{i−1} with V = sup |v| on the
/// leg, and whether the leg's speeds stayed within v_m = max(|v_{i−1}|, |v_i|), where V ≤ v_m
/// makes it the bound of proofs/sequencer.md §7 as stated.
fn deviation_bound(path: &Path<'_, f64>, k: f64, dev: &LegDeviation, growth: f64) -> (f64, bool) {
    let leg = path.leg(dev.index).expect("leg i");
    let v_m = leg.v_prev.abs().max(leg.v_next.abs());
    let eps_prev = path.eps(dev.index - 1).expect("ε_{i−1}");
    let within = dev.v_sup <= v_m * (1.0 + BOUND_SLACK);
    let bound = dev.v_sup * dev.alpha0.abs() / k * growth + eps_prev * (1.0 + BOUND_SLACK);
    (bound + FRAME_ROUNDING * dev.scale, within)
}

/// The floor of |α| at the samples of a leg, below which the sampled α does not follow
/// α(0)e^{−kjh} [rad]: α is measured from the pose, whose rounding (a few ε·C per sample) moves it
/// by a few ε/ρ, so on a leg entered with α(0) ≈ 0 the samples carry |α| of that size.
/// ◇ Measured: at most 2.3e-14 rad over 13 runs of [`deviation_bound_of_eq_27_holds`] on fresh
/// seeds; set at 1e-12 rad, about 40× that.
const ALPHA_SAMPLED_FLOOR: f64 = 1e-12;

/// Checks proofs/path-following.md §3: along each leg i, from the switch onto it to the switch
/// away (or arrival), the distance of the cart from the nominal arc (the arc of p_i's circle
/// through p_{i−1}, [`distance_to_arc`]) stays ≤ V|α(0)|/k + ε_{i−1}, with α(0) the heading error
/// about p_i at the switch onto the leg and V the largest |v| on the leg, which is the
/// v_m = max(|v_{i−1}|, |v_i|) of proofs/sequencer.md §7 on every leg whose speeds stay on the
/// profile (about half the generated legs; the others are driven by the feedback law, where the
/// stated v_m fails, see the erratum tests below). ◇ measured: continuous runs (RK4) as they are,
/// sampled 1 kHz runs with the factor e^{kh} of the held α. At 1 kHz it also checks the integral
/// of eq. (27) on every leg (proofs/sequencer.md §7): the left Riemann sum Σ|v_j sin α_j|·h ≤
/// V|α(0)|e^{kh}/k (◇ in sampled use). Also checks `distance_to_arc` on the arcs themselves.
#[test]
fn deviation_bound_of_eq_27_holds() {
    let stats = core::cell::Cell::new((0_usize, 0_usize, 0.0_f64, 0.0_f64));
    let worst_floor = core::cell::Cell::new(f64::NEG_INFINITY);
    runner(TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let k = gains.k();
            // The helper on the nominal arcs: 0 at both ends, and a normal offset δ at the middle
            // is at distance δ.
            for i in 2..=path.len() {
                let leg = path.leg(i).expect("leg i");
                let prev = pose(&path, i - 1);
                let c = scale(&[prev, leg.target]);
                prop_assert!(
                    distance_to_arc(&prev, &prev, &leg.target, leg.d) <= FRAME_ROUNDING * c
                );
                prop_assert!(
                    distance_to_arc(&leg.target, &prev, &leg.target, leg.d) <= FRAME_ROUNDING * c
                );
                // The middle of the arc: a = d/2 on the circle.
                let p0 = error_frame(&prev, &leg.target);
                let kappa = 2.0 * p0.y_e / (p0.x_e * p0.x_e + p0.y_e * p0.y_e);
                let s = leg.d / 2.0;
                let (x, y) = if kappa == 0.0 {
                    (s, 0.0)
                } else {
                    ((kappa * s).sin() / kappa, (1.0 - (kappa * s).cos()) / kappa)
                };
                let delta = 0.01;
                let (nx, ny) = (-(kappa * s).sin(), (kappa * s).cos());
                let q_e = ErrorPose::new(x + delta * nx, y + delta * ny, 0.0);
                let off = sordalen::frame::from_error_frame(&q_e, &leg.target);
                let dist = distance_to_arc(&off, &prev, &leg.target, leg.d);
                prop_assert!(
                    (dist - delta).abs() <= 1e-12 * c,
                    "offset {delta} measured {dist}"
                );
            }
            let (mut legs, mut off_profile, mut worst, mut worst_geo) = stats.get();
            let sampled_legs = sampled_deviations(path, case.start, H_FINE, T_MAX)?;
            for dev in &sampled_legs {
                // The integral of eq. (27) (proofs/sequencer.md §7): the left Riemann sum of the
                // held samples is at most V|α(0)|e^{kh}/k when |α_j| ≤ |α(0)|e^{−kjh}, plus V·T
                // times the floor of the measured |α| ([`ALPHA_SAMPLED_FLOOR`]).
                let integral_bound = dev.v_sup
                    * (dev.alpha0.abs() / k * (k * H_FINE).exp()
                        + dev.duration * ALPHA_SAMPLED_FLOOR)
                    * (1.0 + BOUND_SLACK);
                prop_assert!(
                    dev.integral <= integral_bound,
                    "sampled: leg {}: Σ|v sin α|h = {:e} > {integral_bound:e}",
                    dev.index,
                    dev.integral
                );
                let floor = (dev.integral - dev.v_sup * dev.alpha0.abs() / k * (k * H_FINE).exp())
                    / (dev.v_sup * dev.duration);
                if floor.is_finite() {
                    worst_floor.set(worst_floor.get().max(floor));
                }
                let (bound, within) = deviation_bound(&path, k, dev, (k * H_FINE).exp());
                prop_assert!(
                    dev.deviation <= bound,
                    "sampled: leg {} deviates {:e} > bound {bound:e} ({dev:?})",
                    dev.index,
                    dev.deviation
                );
                legs += 1;
                off_profile += usize::from(!within);
                worst = worst.max(dev.deviation / bound);
                worst_geo = worst_geo.max(dev.geometric_ratio);
            }
            for dev in &continuous_deviations(path, case.start) {
                let (bound, _) = deviation_bound(&path, k, dev, 1.0);
                prop_assert!(
                    dev.deviation <= bound,
                    "continuous: leg {} deviates {:e} > bound {bound:e} ({dev:?})",
                    dev.index,
                    dev.deviation
                );
                worst = worst.max(dev.deviation / bound);
            }
            stats.set((legs, off_profile, worst, worst_geo));
            Ok(())
        })
        .unwrap();
    let (legs, off_profile, worst, worst_geo) = stats.get();
    eprintln!(
        "§3: {legs} sampled legs ({off_profile} with sup|v| > v_m), worst deviation/bound {worst:.6}, \
         worst deviation/(∫|v sin α| + ε) {worst_geo:.4}, worst floor of |α| used {:e} rad",
        worst_floor.get()
    );
}

/// Checks proofs/path-following.md §3 (erratum): the bound of proofs/sequencer.md §7 with
/// v_m = max(|v_{i−1}|, |v_i|) (the corrected form of ERRATA.md §E4) fails on a leg that starts
/// at rest, because the feedback law drives it (`Profile::TerminalFromRest`, eq. (22)) and
/// v_m = 0 there: the bound is ε_1 while the cart, which leaves p_1 with a heading error, deviates
/// by centimetres. With V = sup |v| on the leg the bound holds.
///
/// The minimal case: the straight leg from p_1 = (−1, 0, 0), v_1 = 0, ε_1 = 1 mm, to p_2 = 0 at
/// γ = k = 1, the cart at p_1 heading 0.5 rad off (the switch is at t = 0, |a| = 0); the nominal
/// arc is the x axis, so the deviation is |y|.
#[test]
fn deviation_bound_with_the_waypoint_speeds_fails_on_a_leg_from_rest() {
    let waypoints = [Waypoint::new(Pose::new(-1.0, 0.0, 0.0), 0.0, 1e-3)];
    let gains = Gains::new(1.0, 1.0).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(0.0, 0.0, 0.0), gains).expect("a valid path");
    assert_eq!(
        path.leg(2).expect("leg 2").profile,
        Profile::TerminalFromRest
    );
    let q0 = Pose::new(-1.0, 0.0, 0.5);
    for dev in continuous_deviations(path, q0) {
        let leg = path.leg(dev.index).expect("leg 2");
        let v_m = leg.v_prev.abs().max(leg.v_next.abs());
        assert_eq!(v_m, 0.0);
        approx::assert_relative_eq!(dev.alpha0, 0.5, max_relative = 1e-12);
        let stated = v_m * dev.alpha0.abs() / gains.k() + 1e-3;
        assert!(
            dev.deviation > 10.0 * stated,
            "deviation {:e}, stated bound {stated:e}",
            dev.deviation
        );
        let (bound, within) = deviation_bound(&path, gains.k(), &dev, 1.0);
        assert!(
            !within && dev.deviation <= bound,
            "{dev:?}, bound {bound:e}"
        );
        eprintln!(
            "leg from rest: deviation {:e} m, stated bound {stated:e} m, with V: {bound:e} m ({dev:?})",
            dev.deviation
        );
    }
}

/// Checks proofs/path-following.md §3 (erratum): the geometric step of eq. (27),
/// |ρ(t)| ≤ |I_ρ| ≤ ∫₀^t |v sin α| dτ + ε_i (the deviation from the nominal arc is at most the
/// distance travelled across the circles), is false: on a strongly curved leg a heading error
/// towards the outside of the turn carries the cart away from p_i, where the circles of the family
/// spread apart, and the deviation exceeds that integral by 10 % and more. The final bound
/// V|α(0)|/k + ε_i still holds there, by the slack of |sin α| ≤ |α| and of t → ∞.
///
/// The minimal case: the terminal leg of turn ψ = 2.5 rad and length 1 m into p_2 = 0, v_1 = 0.3,
/// ε_1 = 1 mm, γ = k = 1, the cart at p_1 with α(0) = −1.04 rad; continuous run, the integral by
/// the trapezoidal rule over the RK4 steps (its error is far below the 10 % margin).
#[test]
fn geometric_step_of_eq_27_fails_on_a_strong_turn() {
    let goal = Pose::new(0.0, 0.0, 0.0);
    let p1 = goal.advance(
        Command {
            v: -1.0,
            omega: -2.5,
        },
        1.0,
    );
    let waypoints = [Waypoint::new(p1, 0.3, 1e-3)];
    let gains = Gains::new(1.0, 1.0).expect("valid gains");
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    let leg = path.leg(2).expect("leg 2");
    approx::assert_abs_diff_eq!(path.heading_mismatch(1).expect("p_1"), 0.0, epsilon = 1e-12);
    let q0 = Pose::new(p1.x, p1.y, p1.theta - 1.04);
    let out = continuous(path, q0);
    assert!(out.arrival_time.is_some());
    let on_leg: Vec<_> = out
        .samples
        .iter()
        .filter(|s| s.index == 2 && s.phase == Phase::Terminal)
        .collect();
    let (mut integral, mut worst, mut v_sup, mut deviation) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    let rate = |s: &sim::Sample| (s.command.v * map_about(&s.pose, &goal).alpha.sin()).abs();
    for w in on_leg.windows(2) {
        let dev = distance_to_arc(&w[1].pose, &p1, &goal, leg.d);
        integral += 0.5 * (rate(w[0]) + rate(w[1])) * (w[1].t - w[0].t);
        worst = worst.max(dev / (integral + 1e-3));
        deviation = deviation.max(dev);
        v_sup = v_sup.max(w[1].command.v.abs());
    }
    assert!(
        worst > 1.1,
        "deviation/(∫|v sin α| + ε) reached only {worst}"
    );
    let alpha0 = map_about(&q0, &goal).alpha;
    approx::assert_relative_eq!(alpha0, -1.04, max_relative = 1e-9);
    assert!(
        deviation <= v_sup * alpha0.abs() / gains.k() + 1e-3,
        "deviation {deviation}"
    );
    eprintln!(
        "strong turn: deviation/(∫|v sin α| + ε) = {worst:.4}, deviation {deviation:e} m, V|α(0)|/k + ε = {:e} m",
        v_sup * alpha0.abs() / gains.k() + 1e-3
    );
}

// ---------------------------------------------------------------------------------------------
// §4 Speed at the switches.

/// The remaining nominal arc of the cubic at x = 1 − s, per τ_f [m/s]: τ_f∫_{1−x}^1 |v| du with
/// |v(u)| = |v_i| − D(1 − u)²(1 + 2u), D = |v_i| − |v_{i−1}| (same signs):
/// |v_i|x − D(x³ − x⁴/2). Increasing in x (its integrand |v| ≥ 0).
fn cubic_remaining(v_prev: f64, v_next: f64, x: f64) -> f64 {
    let dm = v_next.abs() - v_prev.abs();
    v_next.abs() * x - dm * (x.powi(3) - x.powi(4) / 2.0)
}

/// The bound of the speed jump at a switch reached on the cubic with remaining nominal arc
/// ≤ `remaining` [m]: |Δv|·x̄²(3 − 2x̄), where x̄ ∈ [0, 1] is the largest 1 − s whose remaining arc
/// τ_f·[`cubic_remaining`] is ≤ `remaining` (bisection; 1 when the whole leg qualifies). Since
/// |v_i − v(s)| = |Δv|(1 − s)²(1 + 2s) grows with 1 − s, this is the exact form of
/// proofs/sequencer.md §8; its closed forms 3|Δv|(ε/(|v_i|τ_f))² and 3|v_{i−1}|(3ε/(|v_{i−1}|τ_f))^{2/3}
/// bound it from above while x̄ ≤ 1/3.
fn cubic_jump_bound(v_prev: f64, v_next: f64, tau_f: f64, remaining: f64) -> f64 {
    let dv = (v_next - v_prev).abs();
    let target = remaining / tau_f;
    let x = if cubic_remaining(v_prev, v_next, 1.0) <= target {
        1.0
    } else {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if cubic_remaining(v_prev, v_next, mid) <= target {
                lo = mid
            } else {
                hi = mid
            }
        }
        hi
    };
    dv * x * x * (3.0 - 2.0 * x)
}

/// Numerical allowance on the arc bookkeeping of the continuous runs [m]: the events are located
/// to 1e-12 s and RK4's position error on these runs is ≤ 1.9e-11 m (proofs/simulator.md §1);
/// 1e-9 m is 50× that.
const ARC_NUMERICAL: f64 = 1e-9;

/// Rounding of the speeds compared at a switch, relative to the speeds involved: the cubic's
/// five roundings and the products of the feedback law, a few ε each; 64ε leaves room.
const SPEED_ROUNDING: f64 = 64.0 * EPS;

/// What the speed-continuity check saw over all runs.
#[derive(Debug, Default, Clone, Copy)]
struct JumpStats {
    /// Switches by the phase they left: Start, Transit, Overrun, Feedback, Approach.
    from: [usize; 5],
    /// Switches onto the terminal law.
    terminal: usize,
    /// Worst jump/bound on the cubic, and at the terminal entry.
    worst_cubic: f64,
    worst_terminal: f64,
}

/// Checks proofs/path-following.md §4 at every switch of a continuous run; accumulates `stats`.
fn check_switch_speeds(
    path: &Path<'_, f64>,
    gains: &Gains<f64>,
    out: &Outcome,
    stats: &mut JumpStats,
) -> Result<(), TestCaseError> {
    let (gamma, k) = (gains.gamma(), gains.k());
    let lambda_start = config().lambda_start;
    let mut replay = Sequencer::new(*path, config()).expect("valid configuration");
    // |a| and α about p_i at the switch onto leg i.
    let mut entry: Option<(f64, f64)> = None;
    for r in &out.switches {
        let i = r.to_index - 1; // the waypoint switched away from
        let (v_minus, v_plus) = (r.v_before, r.v_after);
        let v_i = path.waypoints()[i - 1].v;
        let eps_i = path.eps(i).expect("ε_i");
        let old_phase = replay.phase_at(r.t);
        let round = SPEED_ROUNDING * (v_minus.abs() + v_plus.abs() + v_i.abs());
        // |v_i − v⁻| by the phase left.
        let before = match old_phase {
            Phase::Start => {
                stats.from[0] += 1;
                gamma * B1_MAX * eps_i * (1.0 - (-lambda_start * r.t).exp())
            }
            Phase::Transit => {
                stats.from[1] += 1;
                let leg = replay.leg().expect("leg i");
                let Profile::Cubic { tau_f } = leg.profile else {
                    panic!("Transit is on a cubic")
                };
                let (a0, alpha0) = entry.expect("leg i was entered at a switch");
                let v_m = leg.v_prev.abs().max(leg.v_next.abs());
                // The schedule lead ℓ: the leg began (|d| − |a(0)|)⁺ ahead, and a advanced at
                // b1|v| ≤ |v| + |b1 − 1||v|, |b1 − 1| ≤ α²/2 + (π/2)|α|, α = α(0)e^{−kτ}.
                let lead = (leg.d.abs() - a0).max(0.0)
                    + v_m * (alpha0 * alpha0 / (4.0 * k) + FRAC_PI_2 * alpha0.abs() / k);
                let bound =
                    cubic_jump_bound(leg.v_prev, leg.v_next, tau_f, eps_i + lead + ARC_NUMERICAL);
                let jump = (v_i - v_minus).abs();
                stats.worst_cubic = stats.worst_cubic.max(jump / bound.max(f64::MIN_POSITIVE));
                bound
            }
            Phase::Overrun => {
                stats.from[2] += 1;
                // v⁻ = v_i exactly: the overrun holds the cubic's end value.
                prop_assert_eq!(v_minus, v_i, "overrun speed at t = {}", r.t);
                0.0
            }
            Phase::Feedback | Phase::Approach => {
                stats.from[if old_phase == Phase::Feedback { 3 } else { 4 }] += 1;
                // v⁻ = −γ b1 a·f with |a| ≤ ε_i, f ∈ [0, 1]: |v⁻| ≤ γBε_i, so the jump is
                // ≈ |v_i| (0 after an Approach leg, whose v_i = 0).
                v_i.abs() + gamma * B1_MAX * eps_i
            }
            other => {
                return Err(TestCaseError::fail(format!(
                    "a switch from the phase {other:?} at t = {}",
                    r.t
                )));
            }
        };
        if old_phase == Phase::Start {
            prop_assert!(
                v_minus.abs() <= before * (1.0 + BOUND_SLACK) + round,
                "Start: |v⁻| = {:e} > γBε₁ {before:e}",
                v_minus.abs()
            );
        } else if old_phase != Phase::Overrun {
            prop_assert!(
                (v_i - v_minus).abs() <= before * (1.0 + BOUND_SLACK) + round,
                "{old_phase:?}: |v_i − v⁻| = {:e} > {before:e} at t = {} (leg {:?})",
                (v_i - v_minus).abs(),
                r.t,
                replay.leg()
            );
        }
        replay.advance_index(r.t, &r.pose);
        let new_leg = *replay.leg().expect("leg i + 1");
        let z = map_about(&r.pose, &new_leg.target);
        entry = Some((z.a.abs(), z.alpha));
        // |v⁺ − v_i| by the law entered.
        let after = match new_leg.profile {
            Profile::Terminal { .. } => {
                // v⁺ = −γ b1 a (1 − δ) = v_{n−1}·b1·a/d, |a − d| ≤ Bε_{n−1} (|∇a| ≤ B near
                // p_{n−1}), |b1 − 1| ≤ α²/2 + (π/2)|α|.
                stats.terminal += 1;
                let r_a = B1_MAX * eps_i / new_leg.d.abs();
                let b1_dev = z.alpha * z.alpha / 2.0 + FRAC_PI_2 * z.alpha.abs();
                let bound = v_i.abs() * (b1_dev * (1.0 + r_a) + r_a);
                stats.worst_terminal = stats
                    .worst_terminal
                    .max((v_plus - v_i).abs() / bound.max(f64::MIN_POSITIVE));
                bound
            }
            // The cubic starts at v_prev exactly (s = 0), a stand-still or a leg from rest at
            // 0 = v_i exactly (the factor 1 − e^0 = 0).
            _ => {
                prop_assert_eq!(
                    v_plus,
                    v_i,
                    "the law entered at t = {} does not start at v_i ({:?})",
                    r.t,
                    new_leg.profile
                );
                0.0
            }
        };
        prop_assert!(
            (v_plus - v_i).abs() <= after * (1.0 + BOUND_SLACK) + round,
            "|v⁺ − v_i| = {:e} > {after:e}",
            (v_plus - v_i).abs()
        );
        // v̇(t⁺) = 0 on the next cubic: a later sample of its law at the same pose moves by
        // ≤ 3|Δv|(δ/τ_f)².
        if let (Profile::Cubic { tau_f }, 0.0) = (new_leg.profile, new_leg.dwell) {
            let delta = 1e-4 * tau_f;
            let later = replay.evaluate(r.t + delta, &z).command.v;
            let flat = 3.0 * (new_leg.v_next - new_leg.v_prev).abs() * 1e-8 + round;
            prop_assert!(
                (later - v_plus).abs() <= flat,
                "the next cubic does not start flat: {v_plus} → {later}"
            );
        }
    }
    // After a stand-still v starts at 0: the first recorded step past each dwell is at the
    // breakpoint itself (steps are cut there), where the cubic (s = 0) or the factor 1 − e^0
    // gives 0.
    let mut last_switch = (1_usize, 0.0_f64);
    for s in &out.samples {
        if s.index != last_switch.0 {
            last_switch = (s.index, s.t);
        }
        let Some(leg) = path.leg(s.index) else {
            continue;
        };
        if leg.dwell > 0.0
            && s.t >= last_switch.1 + leg.dwell
            && s.t <= last_switch.1 + leg.dwell + 1e-9
        {
            prop_assert!(
                s.command.v.abs() <= 1e-12,
                "v = {} at the end of the stand-still",
                s.command.v
            );
        }
    }
    Ok(())
}

/// Checks proofs/path-following.md §4: at every switch of a continuous run from a start near
/// p_1, |v(t⁺) − v(t⁻)| ≤ |v⁺ − v_i| + |v_i − v⁻| with each part bounded by the kind of switch:
/// from the Start phase |v⁻| ≤ γ√(1 + π²/4)ε_1(1 − e^{−λt}) (so the speed jumps by ≈ |v_1|); from
/// the cubic the exact form of proofs/sequencer.md §8 with ε_i widened by the schedule lead
/// (|d| − |a(0)|)⁺ + v_m(α(0)²/(4k) + π|α(0)|/(2k)) of an off-nominal leg; from the overrun 0;
/// from the feedback phases |v_i| + γ√(1 + π²/4)ε_i; the next law starts at v_i exactly, except
/// the terminal law, v(0⁺) = v_{n−1}·b1·a/d, within |v_{n−1}|((α²/2 + π|α|/2)(1 + r) + r),
/// r = √(1 + π²/4)ε_{n−1}/|d_{n−1}|; the next cubic starts flat; after a stand-still v starts at 0.
#[test]
fn speed_is_continuous_at_switches_within_the_derived_bound() {
    let stats = core::cell::Cell::new(JumpStats::default());
    runner(TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let out = continuous(path, case.start);
            let mut s = stats.get();
            check_switch_speeds(&path, gains, &out, &mut s)?;
            stats.set(s);
            Ok(())
        })
        .unwrap();
    let s = stats.get();
    eprintln!("§4: {s:?}");
    assert!(
        s.from[0] > 0 && s.from[1] > 0 && s.terminal > 0,
        "switch kinds not exercised: {s:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// §5 Theorem 1 over its region.

/// The phases a state of the region can be in, by the leg's profile.
fn phases_of(leg: Option<&sordalen::path::Leg<f64>>) -> Vec<Phase> {
    let Some(leg) = leg else {
        return vec![Phase::Start];
    };
    let mut out = Vec::new();
    if leg.dwell > 0.0 {
        out.push(Phase::StandStill);
    }
    match leg.profile {
        Profile::Cubic { .. } | Profile::Cubics { .. } => {
            out.extend([Phase::Transit, Phase::Overrun, Phase::Feedback])
        }
        Profile::Approach => out.push(Phase::Approach),
        Profile::Terminal { .. } | Profile::TerminalFromRest | Profile::Cruise { .. } => {
            out.push(Phase::Terminal)
        }
    }
    out
}

/// A time τ since the switch onto `leg` in `phase`, at the fraction `u` ∈ [0, 1] of the phase
/// (the feedback phases: up to 30 s in).
fn tau_in(leg: Option<&sordalen::path::Leg<f64>>, phase: Phase, u: f64, overrun: f64) -> f64 {
    let Some(leg) = leg else { return 30.0 * u };
    let tau_f = match leg.profile {
        Profile::Cubic { tau_f } => tau_f,
        _ => 0.0,
    };
    let t0 = leg.dwell;
    match phase {
        Phase::StandStill => 0.999 * u * leg.dwell,
        Phase::Transit => t0 + u * tau_f,
        Phase::Overrun => t0 + tau_f + overrun * u.max(1e-6),
        Phase::Feedback => t0 + tau_f + overrun * (1.0 + 1e-6) + 30.0 * u,
        _ => t0 + 30.0 * u,
    }
}

/// Checks proofs/path-following.md §5: the bounds of Theorem 1 (proofs/sequencer.md §6) hold over
/// the whole claimed region, not only along runs: at random poses around every p_I of generated
/// paths with |a| > ε_I (from just above ε_I to 100 m, any heading), in every phase of the
/// sequencer (τ drawn inside each phase of the leg), through `Sequencer::step`, which must not
/// switch there; and along sampled (1 kHz) and continuous runs from starts near p_1. Every phase
/// of the region is hit.
#[test]
fn theorem_1_bounds_hold_over_the_claimed_region() {
    let seen = core::cell::RefCell::new(std::collections::BTreeSet::new());
    // Directly over the region: one evaluation per case, so the default number of cases.
    // The direction β of the pose from p_I: any, or exactly beside p_I (β = ±π/2, the set 𝒟,
    // where |b2| = 2/ρ and |a| = (π/2)ρ make the bounds of b2·v tight or nearly).
    let beta = prop_oneof![3 => -PI..=PI, 1 => Just(FRAC_PI_2), 1 => Just(-FRAC_PI_2)];
    let state = (
        valid_path(),
        0_usize..6,
        0_usize..4,
        0.0..=1.0,
        log_uniform(1e-6..=1e10),
        beta,
        heading(),
    );
    TestRunner::new(ProptestConfig {
        source_file: Some(file!()),
        ..ProptestConfig::default()
    })
    .run(
        &state,
        |((waypoints, goal, gains), pick, which, u, r, beta, theta_e)| {
            let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
            let n = path.len();
            let index = 1 + pick % n;
            let mut seq = Sequencer::new(path, config()).expect("valid configuration");
            for _ in 1..index {
                seq.advance_index(0.0, &seq.target());
            }
            let leg = path.leg(index);
            let phases = phases_of(leg.as_ref());
            let phase = phases[which % phases.len()];
            let tau = tau_in(leg.as_ref(), phase, u, config().overrun);
            let eps = path.eps(index).unwrap_or(0.0);
            // ρ > ε_I, so |a| ≥ ρ > ε_I (proofs/circle-map.md §1); at I = n ρ stays above twice
            // the arrival distance, so `step` does not align.
            let base = if eps > 0.0 {
                eps
            } else {
                2.0 * config().arrival_distance
            };
            let rho = (base * (1.0 + r)).min(100.0);
            let target = pose(&path, index);
            let q = sordalen::frame::from_error_frame(
                &ErrorPose::new(rho * beta.cos(), rho * beta.sin(), theta_e),
                &target,
            );
            let z = map_about(&q, &target);
            prop_assert!(z.a.abs() > eps);
            let step = seq.step(tau, &q);
            prop_assert!(
                step.switch.is_none(),
                "switched inside the region: {step:?}"
            );
            prop_assert_eq!(step.index, index);
            prop_assert!(
                check_theorem_1(leg.as_ref(), &gains, &step, &z, eps)?,
                "outside the region: {:?}",
                step
            );
            seen.borrow_mut().insert(format!("{:?}", step.phase));
            Ok(())
        },
    )
    .unwrap();
    let seen = seen.into_inner();
    for phase in [
        "Start",
        "StandStill",
        "Transit",
        "Overrun",
        "Feedback",
        "Approach",
        "Terminal",
    ] {
        assert!(seen.contains(phase), "phase {phase} not sampled: {seen:?}");
    }

    // Along runs.
    runner(TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            sampled(path, case.start, H_FINE, |s| {
                let i = s.after.index();
                let z = map_about(&s.q, &pose(&path, i));
                check_theorem_1(
                    s.after.leg(),
                    gains,
                    &s.step,
                    &z,
                    path.eps(i).unwrap_or(0.0),
                )?;
                Ok(())
            })?;
            let out = continuous(path, case.start);
            for s in &out.samples {
                let z = map_about(&s.pose, &pose(&path, s.index));
                let step = Step {
                    command: s.command,
                    index: s.index,
                    phase: s.phase,
                    a: z.a,
                    alpha: z.alpha,
                    switch: None,
                    scale: 1.0,
                    curvature_kept: true,
                };
                check_theorem_1(
                    path.leg(s.index).as_ref(),
                    gains,
                    &step,
                    &z,
                    path.eps(s.index).unwrap_or(0.0),
                )?;
            }
            Ok(())
        })
        .unwrap();
}

// ---------------------------------------------------------------------------------------------
// §6 Rigid motion.

/// The largest difference of the moved run from the moved original, in position per unit of the
/// coordinate scale C and per sample [1]. Derived: each sample rounds the error frame (< 4ε·C) and
/// the update of the pose (< 2ε·C) differently in the two runs; the closed loop contracts the
/// cross-track and heading parts of a difference (α̇ = −kα, ȧ ∝ −a on the feedback phases), and
/// the along-track part, driven open-loop by the profile, adds up at most linearly: ≤ 8ε·C per
/// sample. The printed rules' only: under the default rules a profile that starts from the
/// switch speed carries a rounding difference of that speed along the track
/// (proofs/path-following.md N5).
const RIGID_POSITION_PER_SAMPLE: f64 = 8.0 * EPS;

/// The largest heading difference of the moved run [rad] while the cart is farther than
/// [`RIGID_NEAR`] (in |a|) from its target, beyond the difference it carried out of the last
/// such neighbourhood it was in ([`Carried`]). Measured (◇): worst 4.6e-10 rad over 1024 cases
/// at 1 kHz; set at 20× that. Under the default rules the same bound (proofs/path-following.md
/// §8). (Nearer the target θ_d = 2 arctan(y_e/x_e) is ill-conditioned, |∇θ_d| = 2/ρ, and the
/// headings of the two runs may differ more; the arrival at the moved goal is checked instead.)
const RIGID_HEADING_FAR: f64 = 1e-8;

/// The distance from the target (in |a|) within which the headings of a moved run are not
/// compared [m] (proofs/path-following.md §6).
const RIGID_NEAR: f64 = 1e-3;

/// The heading difference of a moved run carried out of the [`RIGID_NEAR`]-neighbourhood of a
/// target (proofs/path-following.md §6): the difference at the first compared sample after
/// uncompared ones (at a switch out of a stop, or where the cart leaves the neighbourhood). There
/// θ_d is ill-conditioned (|∇θ_d| = 2/ρ), and a stop left at rest brings the cart within a few µm
/// of the stop; the difference picked up is carried over the switch onto the next leg, where the
/// closed loop does not let it grow: α̇ = −s·kα with s ∈ (0, 1] in every phase
/// (proofs/profiles.md §8, §10), so |δα| is non-increasing (the sampled factor 1 − s·k·h ∈
/// (0, 1) for kh < 1).
#[derive(Debug, Default, Clone, Copy)]
struct Carried {
    /// The difference carried out of the last neighbourhood left [rad].
    now: f64,
    /// The largest difference carried out of a neighbourhood in the run [rad].
    largest: f64,
    /// Whether the last sample was within [`RIGID_NEAR`] of its target (its heading not compared).
    near: bool,
}

impl Carried {
    /// At a sample with the heading difference `dth`, `near` its target or not: the difference
    /// carried into this sample's comparison (0 before the cart was first near a target).
    fn at(&mut self, near: bool, dth: f64) -> f64 {
        if self.near && !near {
            self.now = dth;
            self.largest = self.largest.max(dth);
        }
        self.near = near;
        self.now
    }
}

/// Checks proofs/path-following.md §6: moving the path and the start by one rigid motion moves the
/// sampled (1 kHz) trajectory by it: the moved run has the same indices and switches at every
/// sample until the alignment at p_n and the same phases there but at single samples (never two
/// consecutive ones: where a phase ends, its end time is rounded differently in the two runs,
/// [`rotated_run_s_phases_can_differ_at_a_single_sample_where_a_cubic_ends`]), its poses are the
/// moved poses within
/// [`RIGID_POSITION_PER_SAMPLE`]·C per sample elapsed (headings within [`RIGID_HEADING_FAR`] of the
/// difference carried out of the last [`RIGID_NEAR`]-neighbourhood of a target, [`Carried`], while
/// the cart is farther than [`RIGID_NEAR`] from its target), and both arrive at the moved goal.
#[test]
fn path_following_moves_with_a_rigid_motion() {
    let worst = core::cell::Cell::new((0.0_f64, 0.0_f64));
    let carried_worst = core::cell::Cell::new(0.0_f64);
    runner(TRAJECTORY_CASES)
        .run(
            &(valid_path_near_start(), rigid_motion()),
            |(case, motion)| {
                let (waypoints, goal, gains) = &case.path;
                let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
                let moved_waypoints: Vec<Waypoint<f64>> = waypoints
                    .iter()
                    .map(|w| Waypoint {
                        pose: move_pose(&w.pose, motion),
                        ..*w
                    })
                    .collect();
                let moved_goal = move_pose(goal, motion);
                let moved_path = Path::new(&moved_waypoints, moved_goal, *gains)
                    .expect("a rigid motion keeps a path valid");
                let mut a = Sequencer::new(path, config()).expect("valid configuration");
                let mut b = Sequencer::new(moved_path, config()).expect("valid configuration");
                let mut ua = UserLoop::new(&mut a, case.start, H_FINE);
                let mut ub = UserLoop::new(&mut b, move_pose(&case.start, motion), H_FINE);
                let (mut pos_worst, mut head_worst) = worst.get();
                let mut carried = Carried::default();
                let mut j: u32 = 0;
                let (mut done_a, mut done_b) = (false, false);
                let mut phase_differed = false;
                while !(done_a && done_b) {
                    let t = ua.t_next();
                    prop_assert!(t <= T_MAX, "did not arrive");
                    let (xa, xb) = (ua.sample(), ub.sample());
                    let (qa, qb, sa, sb) = (xa.pose, xb.pose, xa.step, xb.step);
                    let aligning = |s: &Step<f64>| matches!(s.phase, Phase::Align | Phase::Arrived);
                    if !aligning(&sa) && !aligning(&sb) {
                        prop_assert_eq!(
                            (sa.index, sa.switch),
                            (sb.index, sb.switch),
                            "at t = {}",
                            t
                        );
                        // The phases may differ at a single sample where a phase ends: its end
                        // time (τ_f of a cubic) is rounded differently in the two runs.
                        let differs = sa.phase != sb.phase;
                        prop_assert!(
                            !(differs && phase_differed),
                            "phases {:?} and {:?} differ at two consecutive samples, t = {t}",
                            sa.phase,
                            sb.phase
                        );
                        phase_differed = differs;
                        let expect = move_pose(&qa, motion);
                        let c = scale(&[qa, qb, expect]);
                        let dist = (expect.x - qb.x).hypot(expect.y - qb.y);
                        let allowed = RIGID_POSITION_PER_SAMPLE * c * f64::from(j + 1);
                        // The position bound is the printed rules' only: under the default rules
                        // it fails (proofs/path-following.md N5), and is reported.
                        prop_assert!(
                            RULES.get() == Rules::Default || dist <= allowed,
                            "position differs by {dist:e} > {allowed:e} at t = {t}"
                        );
                        pos_worst = pos_worst.max(dist / (c * EPS * f64::from(j + 1)));
                        let dth = wrap_angle(expect.theta - qb.theta).abs();
                        let near = map_about(&qa, &pose(&path, sa.index)).a.abs() <= RIGID_NEAR;
                        let brought = carried.at(near, dth);
                        if !near {
                            prop_assert!(
                                dth <= RIGID_HEADING_FAR + brought,
                                "heading differs by {dth:e} at t = {t}, {brought:e} carried"
                            );
                            head_worst = head_worst.max(dth - brought);
                        }
                    }
                    done_a |= sa.phase == Phase::Arrived;
                    done_b |= sb.phase == Phase::Arrived;
                    j += 1;
                }
                let e = error_frame(&ub.pose(), &moved_goal);
                prop_assert!(
                    e.x_e.hypot(e.y_e) <= config().arrival_distance
                        && e.theta_e.abs() <= config().arrival_heading
                );
                worst.set((pos_worst, head_worst));
                carried_worst.set(carried_worst.get().max(carried.largest));
                Ok(())
            },
        )
        .unwrap();
    let (pos, head) = worst.get();
    eprintln!(
        "§6: worst position difference {pos:.3} ε·C per sample, worst far heading difference {head:e} rad beyond the carried one (largest carried {:e} rad)",
        carried_worst.get()
    );
}

// ---------------------------------------------------------------------------------------------
// §7 Coarse sampling.

/// The sample periods of §7 [s]: from where one step at the top speed (1 m/s) just exceeds the
/// smallest 2ε (2 mm) to 0.2 s, below 1/max(γ, k) = 0.25 s of the generated gains (the derived
/// limit of the feedback phases). ◇ The cart converges at all of them; at 0.3 s 1 of 300 cases
/// and at 0.5 s 68 of 300 did not.
const H_COARSE: [f64; 5] = [0.002, 0.02, 0.05, 0.1, 0.2];

/// What the coarse runs saw.
#[derive(Debug, Default, Clone, Copy)]
struct CoarseStats {
    crossed: usize,
    reached: usize,
}

/// Checks §7 on one run of `path` from `q0` at period `h`.
fn check_coarse_run(
    path: Path<'_, f64>,
    q0: Pose<f64>,
    h: f64,
    stats: &mut CoarseStats,
) -> Result<(), TestCaseError> {
    let n = path.len();
    let mut indices = vec![1];
    let mut prev_along: Option<f64> = None;
    let end = sampled(path, q0, h, |s| {
        let (old, new) = (s.before.index(), s.after.index());
        match s.step.switch {
            None => prop_assert_eq!(new, old),
            Some(kind) => {
                prop_assert_eq!(
                    new,
                    old + 1,
                    "switch from {} to {} at t = {}",
                    old,
                    new,
                    s.t
                );
                indices.push(new);
                let p_old = pose(&path, old);
                match kind {
                    Switch::Reached => {
                        stats.reached += 1;
                        let a = map_about(&s.q, &p_old).a;
                        prop_assert!(a.abs() <= path.eps(old).expect("ε_I"));
                    }
                    Switch::Crossed => {
                        stats.crossed += 1;
                        let leg = s.before.leg().expect("crossing needs a leg");
                        let along = leg.direction * error_frame(&s.q, &p_old).x_e;
                        prop_assert!(
                            along >= 0.0 && prev_along.is_some_and(|p| p < 0.0),
                            "Crossed without crossing at t = {}",
                            s.t
                        );
                    }
                }
            }
        }
        if new >= 2 {
            let leg = s.after.leg().expect("leg I");
            prev_along = Some(leg.direction * error_frame(&s.q, &leg.target).x_e);
        } else {
            prev_along = None;
        }
        Ok(())
    })?;
    prop_assert!(end.arrived, "did not arrive by t = {} at h = {h}", end.t);
    prop_assert_eq!(&indices, &(1..=n).collect::<Vec<_>>());
    check_arrived(&path, &end.q)?;
    Ok(())
}

/// Checks proofs/path-following.md §7: at sample periods from 2 ms (one step at 1 m/s crosses
/// 2ε_min) to 0.2 s, from starts near p_1 on generated paths, the index takes every value 1..n by
/// steps of +1, every `Crossed` switch has the cart past the waypoint's y axis where it was before
/// it at the previous sample, every `Reached` one |a| ≤ ε_I, and the cart arrives within the
/// arrival tolerances (◇ for h above the derived limits); all of it per case and per period.
/// (That the cart never moves back towards a passed waypoint is withdrawn, proofs/path-following.md
/// N2.) The one aggregate check, that some `Crossed` switch happened, is a coverage guard: it
/// fails if the crossing branch above was never exercised.
#[test]
fn no_waypoint_is_skipped_at_coarse_rates() {
    let stats = core::cell::Cell::new(CoarseStats::default());
    runner(4 * TRAJECTORY_CASES)
        .run(&valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let mut s = stats.get();
            for h in H_COARSE {
                check_coarse_run(path, case.start, h, &mut s)?;
            }
            stats.set(s);
            Ok(())
        })
        .unwrap();
    let s = stats.get();
    eprintln!("§7: {s:?}");
    assert!(
        s.crossed > 0,
        "the crossing rule was never exercised: {s:?}"
    );
}

/// Checks proofs/path-following.md §7 (finding): the switch of the Start phase asks only
/// |a| ≤ ε_1, not a heading, so a start 0.1 mm behind and 2.5 mm beside p_1 = 0 on p_1's heading
/// (|a| = 3.8 mm > ε_1 = 3 mm, θ_d ≈ π: the cart must turn round) switches to leg 2 with the
/// heading error α(0) ≈ −2.04 rad about p_2, and the cubic, which starts at v_1 = 0.5 m/s, then
/// drives the cart back along −θ_1, away from p_2, by about 8 mm before it has turned (γ = 1.5,
/// k = 3): §5 of proofs/sequencer.md ("never driven back towards a point it has passed") holds
/// for the point of attraction, not for the cart's motion. The index still advances by +1 and
/// the cart arrives.
#[test]
fn start_switch_accepts_any_heading() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.5, 3e-3),
        Waypoint::new(Pose::new(1.0, 0.0, 0.0), 0.5, 3e-3),
    ];
    let gains = Gains::new(1.5, 3.0).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(2.0, 0.0, 0.0), gains).expect("a valid path");
    let q0 = Pose::new(-1e-4, 2.5e-3, 0.0);
    let (mut alpha_at_switch, mut back, mut start_x) = (None, 0.0_f64, None);
    let end = sampled(path, q0, H_FINE, |s| {
        if s.step.switch.is_some() && s.after.index() == 2 {
            alpha_at_switch = Some(s.step.alpha);
            start_x = Some(s.q.x);
        }
        if let (2, Some(x0)) = (s.after.index(), start_x) {
            back = back.max(x0 - s.q.x);
        }
        Ok(())
    })
    .unwrap();
    assert!(end.arrived);
    let alpha = alpha_at_switch.expect("switched to leg 2");
    assert!(alpha.abs() > FRAC_PI_2, "α(0) on leg 2 = {alpha}");
    assert!(back > 1e-3, "moved back by only {back:e} m");
    eprintln!("start beside p_1: α(0) on leg 2 = {alpha:.4} rad, moved back {back:e} m");
}

/// How far σ·x_e about a passed waypoint may fall below its value at the switch from rounding
/// alone, per unit of the coordinate scale C: a difference of two frame coordinates, each < 4ε·C
/// (as in tests/sequencer.rs), < 8ε·C; 32ε·C leaves a factor 4.
const MOVE_BACK_ROUNDING: f64 = 32.0 * EPS;

/// The largest fall of σ·x_e about p_{i−1} below its value at the switch onto leg i, over the legs
/// inside the premise of the withdrawn claim N2 (entered with |α(0)| ≤ π/2, the speed never
/// opposing σ before the alignment), of a sampled run at period `h`, less the rounding allowance:
/// > 0 means the cart moved back towards the waypoint it had passed.
fn largest_move_back(path: Path<'_, f64>, q0: Pose<f64>, h: f64) -> f64 {
    // σ·x_e about p_{I−1} at the switch, whether the premise holds so far, the largest fall.
    let mut leg: Option<(f64, bool, f64)> = None;
    let mut worst = f64::NEG_INFINITY;
    let end = sampled(path, q0, h, |s| {
        if s.step.switch.is_some()
            && let Some((_, true, fall)) = leg.take()
        {
            worst = worst.max(fall);
        }
        let i = s.after.index();
        if i < 2 || matches!(s.step.phase, Phase::Align | Phase::Arrived) {
            return Ok(());
        }
        let l = s.after.leg().expect("leg I");
        let passed = pose(&path, i - 1);
        let progress = l.direction * error_frame(&s.q, &passed).x_e;
        let state =
            leg.get_or_insert((progress, s.step.alpha.abs() <= FRAC_PI_2, f64::NEG_INFINITY));
        state.1 &= s.step.command.v * l.direction >= 0.0;
        state.2 = state
            .2
            .max(state.0 - progress - MOVE_BACK_ROUNDING * scale(&[s.q, passed]));
        Ok(())
    })
    .expect("the visitor does not fail");
    assert!(end.arrived, "did not arrive at h = {h}");
    if let Some((_, true, fall)) = leg {
        worst = worst.max(fall);
    }
    worst
}

/// Checks proofs/path-following.md §7 (Not claimed N2): the withdrawn claim "on a leg entered
/// with |α(0)| ≤ π/2 whose speed never opposes its direction the cart never moves back towards
/// the waypoint it has passed" fails on the two cases kept in the regression file (found by the mutation-testing
/// runs): at one of the coarse periods of §7 some leg inside that premise moves back by more
/// than rounding, and both runs still arrive with the index advancing by +1 (§7).
#[test]
fn cart_can_move_back_towards_a_passed_waypoint_inside_the_old_premise() {
    let w = |x: f64, y: f64, theta: f64, v: f64, eps: f64, dwell: f64| {
        Waypoint::new(Pose::new(x, y, theta), v, eps).with_dwell(dwell)
    };
    let eps = 0.010_000_000_000_000_004;
    let stop_and_reverse = [
        w(0.0, 0.0, 0.0, 0.1, eps, 0.0),
        w(0.5, 0.0, 0.0, 0.0, eps, 1.667_764_062_184_375_7),
        w(
            -1.793_788_527_311_676_7,
            0.0,
            0.0,
            -0.982_521_861_080_746_5,
            eps,
            0.0,
        ),
        w(
            -1.922_668_351_846_326_1,
            -0.388_273_725_628_501_2,
            2.500_618_019_079_922_8,
            0.0,
            0.004_743_308_953_630_975,
            0.0,
        ),
    ];
    let through_p_1 = [
        w(0.0, 0.0, 0.0, -0.1, 0.009_439_504_819_773_83, 0.0),
        w(-0.5, 0.0, 0.0, 0.0, eps, 0.0),
        w(0.0, 0.0, 0.0, 0.1, eps, 0.0),
        w(0.5, 0.0, 0.0, 0.1, eps, 0.0),
    ];
    let cases = [
        (
            &stop_and_reverse[..],
            Pose::new(
                -2.323_425_016_711_235_4,
                -0.089_285_271_727_092_33,
                2.500_618_019_079_922_8,
            ),
            Gains::new(0.5, 0.5).expect("valid gains"),
            Pose::new(0.0, 0.0, 0.0),
        ),
        (
            &through_p_1[..],
            Pose::new(1.0, 0.0, 0.0),
            Gains::new(1.682_253_810_268_167_4, 2.258_781_069_705_635).expect("valid gains"),
            Pose::new(0.000_510_066_173_975_073_8, -0.024_811_121_572_420_335, 0.0),
        ),
    ];
    for (j, (waypoints, goal, gains, q0)) in cases.into_iter().enumerate() {
        let path = Path::new(waypoints, goal, gains).expect("a valid path");
        let falls: Vec<f64> = H_COARSE
            .iter()
            .map(|&h| largest_move_back(path, q0, h))
            .collect();
        eprintln!("N2 case {j}: largest move back inside the old premise per period {falls:?} m");
        assert!(
            falls.iter().any(|&f| f > 0.0),
            "case {j} no longer moves back inside the old premise: {falls:?}"
        );
        for h in H_COARSE {
            let mut stats = CoarseStats::default();
            check_coarse_run(path, q0, h, &mut stats).expect("§7 holds on the case");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The wide domain.

/// Proptest cases of the wide-domain property: each case is a path of up to 12 legs run at two
/// periods, up to [`T_MAX_WIDE`] of simulated time (≈ 0.1–1 s per case in the test profile).
const WIDE_CASES: u32 = 64;

/// The sample periods of the wide-domain property [s]: the paper's 1 kHz (where one step at
/// 1 m/s already crosses a neighbourhood of ε < 0.5 mm), and 0.05 s (one step of 5 cm at 1 m/s
/// crosses every neighbourhood of ε < 2.5 cm).
const H_WIDE: [f64; 2] = [H_FINE, 0.05];

/// The simulated time after which a wide-domain run that has not arrived fails [s]. Derived as
/// [`T_MAX`] for the wide domain. The Start phase, from |a| ≤ (π/2)·1 m to ε_1 ≥ 1e-4 m at the
/// rate γ ≥ 0.1 after 1/λ = 1 s: < 100 s. Each of at most 11 intermediate legs: a dwell of 2 s,
/// τ_f ≤ 60 s, ℑ = 1 s and a feedback tail ln(4.7/1e-4)/0.1 < 110 s, so < 175 s. The terminal leg,
/// at the rate |v_{n−1}|/|d_{n−1}| ≥ 0.04/3 s⁻¹ (|v_{n−1}| ≥ min(0.1, 0.8·γ·L) ≥ 0.04), from 3 m
/// to 1.5e-8 m: < 1440 s. 4000 s covers the sum (3465 s).
const T_MAX_WIDE: f64 = 4000.0;

/// Checks proofs/path-following.md §1: on the wide domain ([`wide_path_near_start`]: up to 12
/// legs, ε_i from 0.1 mm to 5 cm, γ and k from 0.1 to 10, starts up to 1 m and any heading off
/// p_1), sampled at 1 kHz and at 0.05 s, per case and period: the index changes only at a switch
/// and then by +1, never at I = n; a `Reached` switch has |a| ≤ ε_I about the p_I it leaves, a
/// `Crossed` one has the cart past p_I's y axis where it was before it at the previous sample
/// (proved, proofs/sequencer.md §5); the bounds of Theorem 1 (proofs/sequencer.md §6) hold at every
/// sample in its region (proved); and ◇ the cart arrives within the arrival tolerances by
/// [`T_MAX_WIDE`].
#[test]
fn index_theorem_1_and_arrival_hold_on_the_wide_domain() {
    let stats = core::cell::Cell::new((0_usize, 0_usize, 0.0_f64));
    runner(WIDE_CASES)
        .run(&wide_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("wide_valid_path is valid");
            let n = path.len();
            let (mut reached, mut crossed, mut t_last) = stats.get();
            for h in H_WIDE {
                let mut indices = vec![1];
                let mut prev_along: Option<f64> = None;
                let mut seq = Sequencer::new(path, config()).expect("the configuration is valid");
                let mut user = UserLoop::new(&mut seq, case.start, h);
                let end = loop {
                    let (t, q) = (user.t_next(), user.pose());
                    prop_assert!(t <= T_MAX_WIDE, "h = {h}: did not arrive by t = {t}");
                    let before = *user.controller();
                    let step = user.sample().step;
                    let seq = user.controller();
                    let (old, new) = (before.index(), seq.index());
                    match step.switch {
                        None => prop_assert_eq!(new, old, "h = {}: moved at t = {}", h, t),
                        Some(kind) => {
                            prop_assert!(old < n && new == old + 1, "h = {h}: {old} → {new}");
                            indices.push(new);
                            let p_old = pose(&path, old);
                            match kind {
                                Switch::Reached => {
                                    reached += 1;
                                    let a = map_about(&q, &p_old).a.abs();
                                    let eps = path.eps(old).expect("ε_I");
                                    prop_assert!(a <= eps, "h = {h}: Reached at |a| = {a:e}");
                                }
                                Switch::Crossed => {
                                    crossed += 1;
                                    let leg = before.leg().expect("crossing needs a leg");
                                    let along = leg.direction * error_frame(&q, &p_old).x_e;
                                    prop_assert!(
                                        along >= 0.0 && prev_along.is_some_and(|p| p < 0.0),
                                        "h = {h}: Crossed without crossing at t = {t}"
                                    );
                                }
                            }
                        }
                    }
                    prev_along = seq
                        .leg()
                        .map(|leg| leg.direction * error_frame(&q, &leg.target).x_e);
                    // The bounds of proofs/sequencer.md §6 are the printed rules' (the default
                    // rules' are proofs/profiles.md §6).
                    if RULES.get() == Rules::Paper {
                        let z = map_about(&q, &pose(&path, new));
                        let eps = path.eps(new).unwrap_or(0.0);
                        check_theorem_1(seq.leg(), gains, &step, &z, eps)?;
                    }
                    if step.phase == Phase::Arrived {
                        break (t, q);
                    }
                };
                prop_assert_eq!(&indices, &(1..=n).collect::<Vec<_>>(), "h = {}", h);
                check_arrived(&path, &end.1)?;
                t_last = t_last.max(end.0);
            }
            stats.set((reached, crossed, t_last));
            Ok(())
        })
        .unwrap();
    let (reached, crossed, t_last) = stats.get();
    eprintln!(
        "wide domain: {reached} Reached and {crossed} Crossed switches, latest arrival {t_last:.1} s"
    );
}

/// Checks proofs/path-following.md §3: ◇ on the wide domain ([`wide_path_near_start`]), sampled
/// at 1 kHz, the distance from its nominal arc of every leg entered by the paper's switch
/// (`Switch::Reached`) stays ≤ V|α(0)|/k·e^{kh} + ε_{i−1} (V = sup |v| on the leg), per case, as on
/// the default domain; the run arrives by [`T_MAX_WIDE`]. A leg entered by the crossing rule
/// starts wherever the cart crossed p_{i−1}'s y axis, not within ε_{i−1} of p_{i−1}, which the
/// bound assumes: such legs are counted, not checked (the first deep run failed on one, entered
/// 0.77 m beside p_2 after an approach at 6 m/s, kept in the regression file). (The
/// continuous runs of the default property are not repeated here: at ε_i = 0.1 mm the step that
/// `run_path` accepts makes a 4000 s run exceed its step limit.) The geometric step of eq. (27)
/// is reported, not asserted: it fails by far more here (proofs/ERRATA.md §E6).
#[test]
fn deviation_bound_of_eq_27_holds_on_the_wide_domain() {
    let worst = core::cell::Cell::new((0_usize, 0_usize, 0.0_f64, 0.0_f64));
    runner(WIDE_CASES)
        .run(&wide_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("wide_valid_path is valid");
            let k = gains.k();
            let (mut legs, mut crossed_legs, mut ratio, mut geo) = worst.get();
            for dev in &sampled_deviations(path, case.start, H_FINE, T_MAX_WIDE)? {
                if !dev.reached {
                    crossed_legs += 1;
                    continue;
                }
                let (bound, _) = deviation_bound(&path, k, dev, (k * H_FINE).exp());
                prop_assert!(
                    dev.deviation <= bound,
                    "leg {} deviates {:e} > bound {bound:e} ({dev:?})",
                    dev.index,
                    dev.deviation
                );
                legs += 1;
                ratio = ratio.max(dev.deviation / bound);
                geo = geo.max(dev.geometric_ratio);
            }
            worst.set((legs, crossed_legs, ratio, geo));
            Ok(())
        })
        .unwrap();
    let (legs, crossed_legs, ratio, geo) = worst.get();
    eprintln!(
        "§3 wide domain: {legs} legs entered by Reached ({crossed_legs} by Crossed, not checked), worst deviation/bound {ratio:.6}, worst deviation/(∫|v sin α| + ε) {geo:.1}"
    );
}

// ---------------------------------------------------------------------------------------------
// The same properties under the default rules.

/// Checks proofs/path-following.md §8: under the default rules ([`Config::default`]) the checks
/// of [`every_waypoint_is_visited_in_order`]: from a start near p_1, sampled at 1 kHz and in
/// continuous time, the index takes the values 1, …, n by steps of +1, every switch is
/// `Reached` with |a| ≤ ε_I, and the cart arrives within the arrival tolerances.
#[test]
fn every_waypoint_is_visited_in_order_under_the_default_rules() {
    under_default_rules(every_waypoint_is_visited_in_order);
}

/// Checks proofs/path-following.md §8: under the default rules the checks of
/// [`no_waypoint_is_skipped_at_coarse_rates`], at every period of [`H_COARSE`].
#[test]
fn no_waypoint_is_skipped_at_coarse_rates_under_the_default_rules() {
    under_default_rules(no_waypoint_is_skipped_at_coarse_rates);
}

/// Checks proofs/path-following.md §8: under the default rules the checks of
/// [`index_theorem_1_and_arrival_hold_on_the_wide_domain`] but Theorem 1, whose bounds under
/// these rules are proofs/profiles.md §6: on the wide domain at 1 kHz and 0.05 s, the index by
/// +1 at switches only, proper `Reached` and `Crossed` switches, and arrival by
/// [`T_MAX_WIDE`].
#[test]
fn index_and_arrival_hold_on_the_wide_domain_under_the_default_rules() {
    under_default_rules(index_theorem_1_and_arrival_hold_on_the_wide_domain);
}

/// Checks proofs/path-following.md §8: under the default rules the checks of
/// [`no_overshoot_before_each_switch`]: σ·x_e < 0 on leg i (2 ≤ i < n) before each switch at
/// 1 kHz and at every recorded RK4 step, every switch `Reached` (never the crossing guard), and
/// no pass of p_n on a last leg entered with |α(0)| ≤ arctan(2/π).
#[test]
fn no_overshoot_before_each_switch_under_the_default_rules() {
    under_default_rules(no_overshoot_before_each_switch);
}

/// Checks proofs/path-following.md §8: under the default rules the checks of
/// [`path_following_moves_with_a_rigid_motion`] but the position bound (which fails under these
/// rules, Not claimed N5): the same indices and switches at every sample until the alignment at
/// p_n, the same phases but at single samples, headings within [`RIGID_HEADING_FAR`] of the
/// difference carried out of the last [`RIGID_NEAR`]-neighbourhood of a target ([`Carried`])
/// while |a| > [`RIGID_NEAR`], and arrival at the moved goal.
#[test]
fn path_following_moves_with_a_rigid_motion_under_the_default_rules() {
    under_default_rules(path_following_moves_with_a_rigid_motion);
}

/// Checks proofs/path-following.md §8: ◇ no overshoot under the default rules, on the case that
/// once broke it (formerly Not claimed N3, a fresh draw of [`no_overshoot_before_each_switch`]
/// under the default rules, as shrunk): the line from p_1 = 0 (v_1 = 0.1 m/s, ε = 1 cm) into the
/// stop p_2 = (2.018, 0, 0), then reversing to the goal 0.5 m back, γ = k = 0.5, from 1.2 cm
/// beside p_1, at 1 kHz. At a stop left at rest the switch needs |v| ≤ `stop_speed` and the
/// crossing rule is off (proofs/profiles.md §3); the earlier rules passed p_2's y axis by 3.5 mm
/// before the switch. Now the cart stays strictly before it (σ·x_e < 0 at every sample of leg 2
/// before the switch), the switch is `Reached`, and the cart arrives.
#[test]
fn default_rules_stay_before_a_stop_s_y_axis_until_the_switch() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.1, 0.010000000000000004),
        Waypoint::new(
            Pose::new(2.0183624084663996, 0.0, 0.0),
            0.0,
            0.010000000000000004,
        ),
    ];
    let gains = Gains::new(0.5, 0.5).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(1.5183624084663996, 0.0, 0.0), gains)
        .expect("a valid path");
    let q0 = Pose::new(0.003614513684286449, 0.012155877192397637, 0.0);
    let (mut past, mut switch) = (f64::NEG_INFINITY, None);
    let mut run = || {
        sampled(path, q0, H_FINE, |s| {
            if s.before.index() == 2 && s.step.switch.is_none() && switch.is_none() {
                let leg = path.leg(2).expect("leg 2");
                past = past.max(leg.direction * error_frame(&s.q, &leg.target).x_e);
            }
            if s.before.index() == 2 && s.step.switch.is_some() {
                switch = s.step.switch;
            }
            Ok(())
        })
        .expect("the run completes")
    };
    let end = {
        let mut end = None;
        under_default_rules(|| end = Some(run()));
        end.expect("ran")
    };
    assert!(
        past < 0.0,
        "the cart passed p_2's y axis before the switch: σ·x_e = {past:e}"
    );
    assert_eq!(switch, Some(Switch::Reached));
    assert!(end.arrived, "no arrival by t = {}", end.t);
    eprintln!("§8: largest σ·x_e before the switch at the stop {past:e} m");
}

/// Checks proofs/path-following.md §8: ◇ the deviation bound of §3 under the default rules, on the
/// case that once broke it (formerly Not claimed N4, a fresh draw of
/// [`deviation_bound_of_eq_27_holds_on_the_wide_domain`] under the default rules, kept in the
/// regression file): the line from p_1 = 0 to p_2 = (2.697, 0, 0), both at 0.1 m/s with ε = 5 cm,
/// γ = 1, k = 0.78, from (0.027, 0.287) heading −1.92 rad, at 1 kHz. The Start phase switches
/// ahead of p_1 with the cart backing (v_s < 0, away from p_2); the earlier single cubic from v_s
/// backed the cart more than 1 m behind p_1 (D = 1.11 m against 7.8 cm). Now the profile turns
/// round within 2/λ (proofs/profiles.md §1 (d)) and leg 2 keeps D ≤ V|α(0)|/k·e^{kh} + ε_1, as it
/// does under the printed rules.
#[test]
fn default_rules_keep_the_deviation_bound_after_a_switch_moving_away_from_p_2() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.1, 0.05000000000000001),
        Waypoint::new(
            Pose::new(2.696976247188892, 0.0, 0.0),
            0.1,
            0.05000000000000001,
        ),
    ];
    let gains = Gains::new(1.0, 0.7834760317427395).expect("valid gains");
    let path =
        Path::new(&waypoints, Pose::new(3.196976247188892, 0.0, 0.0), gains).expect("a valid path");
    let q0 = Pose::new(
        0.027427307987953717,
        0.2868475322430303,
        -1.9191293215521232,
    );
    let k = gains.k();
    let leg_2 = |rules: Rules| {
        let mut legs = Vec::new();
        let mut check = || {
            legs = sampled_deviations(path, q0, H_FINE, T_MAX).expect("the run arrives");
        };
        match rules {
            Rules::Paper => check(),
            Rules::Default => under_default_rules(check),
        }
        RULES.set(rules);
        let mut seq = Sequencer::new(path, config()).expect("valid configuration");
        RULES.set(Rules::Paper);
        let mut v_s = None;
        for s in UserLoop::new(&mut seq, q0, H_FINE).take(u32::MAX as usize) {
            if s.step.switch.is_some() {
                v_s = Some(s.step.command.v);
                break;
            }
        }
        let dev = *legs.iter().find(|d| d.index == 2).expect("leg 2");
        let (bound, _) = deviation_bound(&path, k, &dev, (k * H_FINE).exp());
        (dev, bound, v_s.expect("a switch onto leg 2"))
    };
    let (dev, bound, v_s) = leg_2(Rules::Default);
    assert!(
        v_s < 0.0,
        "the cart moves away from p_2 at the switch: v_s = {v_s}"
    );
    assert!(
        dev.deviation <= bound,
        "default rules: deviation {} > bound {bound}",
        dev.deviation
    );
    eprintln!(
        "§8: leg 2 deviates {:e} m against {bound:e} m (v_s = {v_s})",
        dev.deviation
    );
    let (dev, bound, _) = leg_2(Rules::Paper);
    assert!(
        dev.deviation <= bound,
        "printed rules: {} > {bound}",
        dev.deviation
    );
}

/// Checks proofs/path-following.md §8 (Not claimed N4): under the default rules the deviation
/// bound of §3, D ≤ V|α(0)|/k·e^{kh} + ε_{i−1} with V the largest |v| commanded on the leg, fails
/// on a leg from rest whose speed the speed scale holds. The case (a fresh draw of
/// [`deviation_bound_of_eq_27_holds`] run under the default rules, as shrunk, kept in the
/// regression file): p_1 = 0 at rest (ε_1 = 1.24 mm, a dwell of 0.1 s), the stop
/// p_2 = (2.740, 0, 0) (a dwell of 0.1 s), then back to p_3 0.5 m behind it and forward again to
/// the goal, all on the x axis, γ = k = 0.5, from p_1 heading −0.0544 rad, at 1 kHz. Leg 2 is a
/// leg from rest to rest (`Profile::Approach`, v = −γ b1 a (1 − e^{−λτ}), up to 0.64 m/s without
/// the scale): the speed scale holds it to V = 0.1 m/s and ω by the same factor s
/// (proofs/profiles.md §10), so α̇ = −s·kα decays more slowly than α(0)e^{−kt}:
/// Σ|v sin α|h = 5.5e-2 m against V|α(0)|e^{kh}/k = 1.1e-2 m, and D = 2.04 cm against the bound
/// 1.21 cm. Under the printed rules the same start keeps the bound; under the default rules the
/// run still arrives.
#[test]
fn default_rules_speed_scale_carries_the_heading_error_beyond_the_deviation_bound() {
    let w = |x: f64, v: f64, eps: f64, dwell: f64| Waypoint {
        dwell,
        ..Waypoint::new(Pose::new(x, 0.0, 0.0), v, eps)
    };
    let waypoints = [
        w(0.0, 0.0, 0.0012367296374056456, 0.1),
        w(2.740279285046112, 0.0, 0.010000000000000004, 0.1),
        w(2.240279285046112, 0.0, 0.010000000000000004, 0.0),
        w(2.740279285046112, 0.1, 0.010000000000000004, 0.0),
    ];
    let gains = Gains::new(0.5, 0.5).expect("valid gains");
    let path =
        Path::new(&waypoints, Pose::new(3.240279285046112, 0.0, 0.0), gains).expect("a valid path");
    let q0 = Pose::new(0.0, 0.0, -0.05444731963210601);
    let k = gains.k();
    let mut legs = Vec::new();
    under_default_rules(|| {
        legs = sampled_deviations(path, q0, H_FINE, T_MAX).expect("the run arrives");
    });
    let dev = *legs.iter().find(|d| d.index == 2).expect("leg 2");
    let (bound, _) = deviation_bound(&path, k, &dev, (k * H_FINE).exp());
    let integral_bound = dev.v_sup * dev.alpha0.abs() / k * (k * H_FINE).exp();
    assert!(
        dev.deviation > bound,
        "leg 2 deviates {:e} ≤ bound {bound:e}",
        dev.deviation
    );
    assert!(
        dev.integral > integral_bound,
        "leg 2: Σ|v sin α|h = {:e} ≤ V|α(0)|e^(kh)/k = {integral_bound:e}",
        dev.integral
    );
    let printed = sampled_deviations(path, q0, H_FINE, T_MAX).expect("the printed run arrives");
    for dev in &printed {
        let (bound, _) = deviation_bound(&path, k, dev, (k * H_FINE).exp());
        assert!(
            dev.deviation <= bound,
            "printed rules: leg {} deviates {:e} > {bound:e}",
            dev.index,
            dev.deviation
        );
    }
    eprintln!(
        "N4: leg 2 deviates {:e} m against {bound:e} m (V = {}, α(0) = {}), Σ|v sin α|h = {:e} m against {integral_bound:e} m",
        dev.deviation, dev.v_sup, dev.alpha0, dev.integral
    );
}

/// What [`rigid_pair`] measured.
struct Rigid {
    /// The largest position difference per sample elapsed, dist/(C·(j + 1)) [m per m].
    position: f64,
    /// The time of that sample [s].
    position_t: f64,
    /// The largest heading difference while |a| > [`RIGID_NEAR`] [rad].
    heading: f64,
    /// The largest heading difference beyond the one carried ([`Carried`]) while
    /// |a| > [`RIGID_NEAR`] [rad].
    beyond: f64,
    /// The largest heading difference carried out of a [`RIGID_NEAR`]-neighbourhood [rad], and
    /// the time it was carried out [s].
    carried: (f64, f64),
    /// The samples at which the phases differed.
    phases_differ: u32,
}

/// The 1 kHz runs of `waypoints`/`goal` and of their image under `motion` from `q0` and its image,
/// under `config`, until both arrive: asserts the same indices and switches at every sample
/// until the alignment at p_n, the same phases there but at single samples (never two
/// consecutive ones), and arrival at both goals.
fn rigid_pair(
    waypoints: &[Waypoint<f64>],
    goal: Pose<f64>,
    gains: &Gains<f64>,
    q0: Pose<f64>,
    motion: (f64, f64, f64),
    config: Config<f64>,
) -> Rigid {
    let path = Path::new(waypoints, goal, *gains).expect("a valid path");
    let moved: Vec<Waypoint<f64>> = waypoints
        .iter()
        .map(|w| Waypoint {
            pose: move_pose(&w.pose, motion),
            ..*w
        })
        .collect();
    let moved_goal = move_pose(&goal, motion);
    let moved_path = Path::new(&moved, moved_goal, *gains).expect("a rigid motion keeps it valid");
    let mut a = Sequencer::new(path, config).expect("valid configuration");
    let mut b = Sequencer::new(moved_path, config).expect("valid configuration");
    let mut ua = UserLoop::new(&mut a, q0, H_FINE);
    let mut ub = UserLoop::new(&mut b, move_pose(&q0, motion), H_FINE);
    let (mut position, mut position_t, mut heading) = (0.0_f64, 0.0, 0.0_f64);
    let (mut beyond, mut carry, mut carried) = (0.0_f64, Carried::default(), (0.0_f64, 0.0));
    let (mut phase_differed, mut phases_differ) = (false, 0_u32);
    let (mut done_a, mut done_b) = (false, false);
    let mut j: u32 = 0;
    while !(done_a && done_b) {
        let t = ua.t_next();
        assert!(t <= T_MAX, "did not arrive");
        let (xa, xb) = (ua.sample(), ub.sample());
        let (qa, qb, sa, sb) = (xa.pose, xb.pose, xa.step, xb.step);
        let aligning = |s: &Step<f64>| matches!(s.phase, Phase::Align | Phase::Arrived);
        if !aligning(&sa) && !aligning(&sb) {
            assert_eq!((sa.index, sa.switch), (sb.index, sb.switch), "at t = {t}");
            let differs = sa.phase != sb.phase;
            assert!(
                !(differs && phase_differed),
                "phases {:?} and {:?} differ at two consecutive samples, t = {t}",
                sa.phase,
                sb.phase
            );
            phase_differed = differs;
            phases_differ += u32::from(differs);
            let expect = move_pose(&qa, motion);
            let c = scale(&[qa, qb, expect]);
            let r = (expect.x - qb.x).hypot(expect.y - qb.y) / (c * f64::from(j + 1));
            if r > position {
                (position, position_t) = (r, t);
            }
            let dth = wrap_angle(expect.theta - qb.theta).abs();
            let near = map_about(&qa, &pose(&path, sa.index)).a.abs() <= RIGID_NEAR;
            let brought = carry.at(near, dth);
            if carry.largest > carried.0 {
                carried = (carry.largest, t);
            }
            if !near {
                heading = heading.max(dth);
                beyond = beyond.max(dth - brought);
            }
        }
        done_a |= sa.phase == Phase::Arrived;
        done_b |= sb.phase == Phase::Arrived;
        j += 1;
    }
    let e = error_frame(&ub.pose(), &moved_goal);
    assert!(
        e.x_e.hypot(e.y_e) <= config.arrival_distance && e.theta_e.abs() <= config.arrival_heading,
        "the moved run did not arrive at the moved goal"
    );
    Rigid {
        position,
        position_t,
        heading,
        beyond,
        carried,
        phases_differ,
    }
}

/// Checks proofs/path-following.md §8: ◇ the headings of a moved run within
/// [`RIGID_HEADING_FAR`] under the default rules, on the case that once broke it (formerly Not
/// claimed N5, a fresh draw of [`path_following_moves_with_a_rigid_motion`] under the default
/// rules, as shrunk): p_1 = 0 backing at 0.1 m/s into the stop p_2 = (−1.971, −1.399, 1.234), then
/// forward to the goal, γ = k = 0.5, from 3.2 cm ahead of p_1, rotated by 1.519 rad, at 1 kHz. The
/// earlier rules' headings differed by 2.0e-6 rad at t = 54.4 s; now the indices, phases and
/// switches agree at every sample, the headings within [`RIGID_HEADING_FAR`] while |a| > 1 mm,
/// and both runs arrive.
#[test]
fn default_rules_rotated_run_keeps_headings_within_1e_8() {
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), -0.1, 0.010000000000000004),
        Waypoint::new(
            Pose::new(-1.9710882292911764, -1.398966235223012, 1.2344701188267857),
            0.0,
            0.010000000000000004,
        ),
    ];
    let goal = Pose::new(-1.8060775468609491, -0.9269795037528247, 1.2344701188267857);
    let gains = Gains::new(0.5, 0.5).expect("valid gains");
    let motion = (0.0, 0.0, 1.518760296118474);
    let q0 = Pose::new(0.0320631271564997, 0.0, 0.0);
    let heading = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::default()).heading;
    assert!(
        heading <= RIGID_HEADING_FAR,
        "worst heading difference {heading:e} rad"
    );
    eprintln!("§8: worst heading difference {heading:e} rad");
}

/// Checks proofs/path-following.md §8: ◇ under the default rules a moved run carries the heading
/// difference it picked up within [`RIGID_NEAR`] of a stop left at rest over the switch onto the
/// next leg, and within [`RIGID_HEADING_FAR`] of that difference afterwards ([`Carried`]). The case
/// (a fresh draw of [`path_following_moves_with_a_rigid_motion_under_the_default_rules`], kept in
/// the regression file): four waypoints, the first backing at 0.503 m/s, the stop p_2 with a
/// dwell of 0.81 s, p_3 at 0.163 m/s, and the stop p_4 (left at rest, the goal 0.5 m behind
/// it), γ = 3.64, k = 3.88, from 4.8 cm beside p_1, moved by (−74.9 m, −82.0 m, −2.952 rad), at
/// 1 kHz. The cart comes to rest a few µm from p_4 (the switch needs |v| ≤ `stop_speed`), where
/// |∇θ_d| = 2/ρ amplifies the rounding of the positions, and at the switch (t = 54.049 s) the
/// headings differ by 1.07e-8 rad, above [`RIGID_HEADING_FAR`], with the cart 0.5 m from the
/// goal; by t = 55 s they differ by 2.6e-10 rad. Indices, switches and phases agree at every
/// sample, both runs arrive, and the printed rules keep the headings within
/// [`RIGID_HEADING_FAR`] on the same case.
#[test]
fn default_rules_rotated_run_carries_a_heading_difference_out_of_a_stop() {
    let w = |x: f64, y: f64, theta: f64, v: f64, eps: f64, dwell: f64| Waypoint {
        dwell,
        ..Waypoint::new(Pose::new(x, y, theta), v, eps)
    };
    let waypoints = [
        w(
            0.0,
            0.0,
            -1.119762453479895,
            -0.5027211032433001,
            0.0015685887501677809,
            0.0,
        ),
        w(
            1.1101314422037867,
            1.2109872021033121,
            2.7774068691201057,
            0.0,
            0.010000000000000004,
            0.8065767874671704,
        ),
        w(
            -0.824792027379337,
            0.2940017829364814,
            -1.8922847044739637,
            0.16292380867724623,
            0.005111142596280394,
            0.0,
        ),
        w(
            -1.1420074480653861,
            -0.7366893780201877,
            -1.8464470497998848,
            0.0,
            0.010000000000000004,
            0.0,
        ),
    ];
    let goal = Pose::new(
        -1.0059208722470772,
        -0.25556523200167036,
        -1.8464470497998848,
    );
    let gains = Gains::new(3.6397246116180013, 3.8823889456898093).expect("valid gains");
    let motion = (-74.86929273487613, -81.99051294611698, -2.9515232815393895);
    let q0 = Pose::new(
        0.04476365563790605,
        0.01622654001140397,
        -1.0870826268116625,
    );
    // The distance from the stop p_4 at the switch onto the last leg.
    let mut rho = f64::NAN;
    under_default_rules(|| {
        let path = Path::new(&waypoints, goal, gains).expect("a valid path");
        let p4 = pose(&path, 4);
        sampled(path, q0, H_FINE, |v| {
            if v.step.switch.is_some() && v.step.index == 5 {
                rho = (v.q.x - p4.x).hypot(v.q.y - p4.y);
            }
            Ok(())
        })
        .expect("the run completes");
    });
    assert!(rho < RIGID_NEAR, "ρ at the switch {rho:e} m");
    let r = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::default());
    let (carried, t) = r.carried;
    assert!(
        carried > RIGID_HEADING_FAR && r.heading > RIGID_HEADING_FAR,
        "carried {carried:e} rad, worst {:e} rad",
        r.heading
    );
    assert!(
        r.beyond <= RIGID_HEADING_FAR,
        "{:e} rad beyond the carried difference",
        r.beyond
    );
    let printed = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::paper());
    assert!(
        printed.heading <= RIGID_HEADING_FAR,
        "printed rules: {:e} rad",
        printed.heading
    );
    eprintln!(
        "§8: {carried:e} rad carried out of p_4 at t = {t} (ρ = {rho:e} m), {:e} rad beyond it; printed rules {:e} rad",
        r.beyond, printed.heading
    );
}

/// Checks proofs/path-following.md §8 (Not claimed N5): under the default rules the positions of
/// a run moved by a rigid motion can differ from the moved positions by more than
/// [`RIGID_POSITION_PER_SAMPLE`]·C per sample elapsed, the bound of §6. The case (a fresh draw of
/// [`path_following_moves_with_a_rigid_motion_under_the_default_rules`], as shrunk, kept in the
/// regression file): five waypoints with two stops and a stand-still on a line out and back near
/// (−0.7, 2.6), γ = 3.26, k = 0.74, from 4.7 cm beside p_1 facing away, moved by
/// (81.9 m, 0, −1.283 rad), at 1 kHz. The switch onto leg 3 comes with the cart still moving
/// (v_s = 0.0327 m/s), and the two runs' v_s differ by 2.8e-9 m/s; the default rules' profile
/// starts from v_s (proofs/profiles.md §1), so τ_f differs by 1.5e-7 s and the along-track
/// difference grows to 1.5e-8 m: 19 ε·C per sample at t ≈ 40 s, against 8 (the printed rules:
/// 0.26). Indices, phases and switches still agree at every sample, the headings within
/// [`RIGID_HEADING_FAR`], and both runs arrive.
#[test]
fn default_rules_rotated_run_can_differ_in_position_by_more_than_8_eps_c_per_sample() {
    let (waypoints, goal, gains, q0, motion) = out_and_back_case();
    let Rigid {
        position,
        position_t: t,
        heading,
        ..
    } = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::default());
    assert!(
        position > RIGID_POSITION_PER_SAMPLE,
        "worst position difference {:.3} ε·C per sample",
        position / EPS
    );
    assert!(
        heading <= RIGID_HEADING_FAR,
        "heading difference {heading:e}"
    );
    let printed = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::paper());
    let paper = printed.position;
    assert!(
        paper <= RIGID_POSITION_PER_SAMPLE,
        "printed rules: {:.3} ε·C per sample",
        paper / EPS
    );
    eprintln!(
        "N5: worst position difference {:.3} ε·C per sample at t = {t} (printed rules {:.3}), headings {heading:e} rad",
        position / EPS,
        paper / EPS
    );
}

/// The case of [`default_rules_rotated_run_can_differ_in_position_by_more_than_8_eps_c_per_sample`]
/// and [`rotated_run_s_phases_can_differ_at_a_single_sample_where_a_cubic_ends`] (a fresh draw of
/// [`path_following_moves_with_a_rigid_motion_under_the_default_rules`], as shrunk): waypoints,
/// goal, gains, start and rigid motion.
#[allow(clippy::type_complexity)]
fn out_and_back_case() -> (
    [Waypoint<f64>; 5],
    Pose<f64>,
    Gains<f64>,
    Pose<f64>,
    (f64, f64, f64),
) {
    let w = |x: f64, y: f64, theta: f64, v: f64, dwell: f64| Waypoint {
        dwell,
        ..Waypoint::new(Pose::new(x, y, theta), v, 0.010000000000000004)
    };
    let waypoints = [
        w(0.0, 0.0, 2.9983334573280795, 0.0, 0.1),
        w(
            -0.9621905790192001,
            2.149036921640425,
            0.9851901414103903,
            0.0,
            0.0,
        ),
        w(
            -0.6858382465567807,
            2.5657255204076344,
            0.9851901414103903,
            0.1,
            0.0,
        ),
        w(
            -0.4094859140943613,
            2.9824141191748437,
            0.9851901414103903,
            0.0,
            0.1,
        ),
        w(
            -0.6858382465567807,
            2.5657255204076344,
            0.9851901414103903,
            0.0,
            0.0,
        ),
    ];
    let goal = Pose::new(-0.4094859140943613, 2.9824141191748437, 0.9851901414103903);
    let gains = Gains::new(3.2648816854549376, 0.7389456724137878).expect("valid gains");
    let motion = (81.87547590746706, 0.0, -1.2829126995726443);
    let q0 = Pose::new(
        -0.04655817774699581,
        -0.007416190347284727,
        -3.125413064348489,
    );
    (waypoints, goal, gains, q0, motion)
}

/// Checks proofs/path-following.md §6: the phases of a moved run can differ from the original's
/// at a single sample where a phase ends, because its end time is rounded differently: on
/// [`out_and_back_case`] under the printed rules the cubic of leg 3 has τ_f = 10.0 s in one run
/// and 10.0 − 7e-15 s in the other, and at t = 13.988 s one run is still in `Transit` while the
/// other is in `Overrun`; at the next sample they agree again. The indices and switches agree at
/// every sample, the positions within [`RIGID_POSITION_PER_SAMPLE`]·C per sample, the headings
/// within [`RIGID_HEADING_FAR`], and both runs arrive.
#[test]
fn rotated_run_s_phases_can_differ_at_a_single_sample_where_a_cubic_ends() {
    let (waypoints, goal, gains, q0, motion) = out_and_back_case();
    let r = rigid_pair(&waypoints, goal, &gains, q0, motion, Config::paper());
    assert!(r.phases_differ >= 1, "the phases agreed at every sample");
    assert!(
        r.position <= RIGID_POSITION_PER_SAMPLE,
        "{:.3} ε·C per sample",
        r.position / EPS
    );
    assert!(r.heading <= RIGID_HEADING_FAR, "heading {:e}", r.heading);
    eprintln!(
        "§6: phases differ at {} sample(s), positions {:.3} ε·C per sample, headings {:e} rad",
        r.phases_differ,
        r.position / EPS,
        r.heading
    );
}
