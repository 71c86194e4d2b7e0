//! The printed speed laws of Section III, sample by sample (proofs/sequencer.md §9): under
//! `Config::paper()` every command of a run is the printed law of its phase, transcribed here on
//! its own from the paper's equations, with the circle map about p_I.

mod common;
use common::fixtures::shipped;
use common::user_loop::UserLoop;

use core::f64::consts::PI;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::frame::Frame;
use sordalen::path::Profile;
use sordalen::sequencer::{Config, Phase};
use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, circle};

const EPS: f64 = f64::EPSILON;
/// The rounding of one side of a law against the other: each side is a product or sum of at
/// most six correctly rounded operations on its terms, so the two differ by at most 16ε times
/// the sum of the terms' magnitudes (a count of 12 roundings, rounded up).
const ROUNDINGS: f64 = 16.0 * EPS;
/// |b2_a − b2·a| ≤ 16επ, the bound that `tests/circle_algebra.rs` holds the exact product b2·a of
/// the circle map to (circle-map.md §3). The feedback laws turn with γ f b1·b2_a, f the law's
/// factor, where eq. (17) reads b2·v = −γ f b1·(b2·a): the two differ by up to this times |v/a|.
const B2A_ROUNDING: f64 = 16.0 * EPS * PI;
/// Sample period [s] and the longest run [s] (the late line, with k = 0.05 s⁻¹, takes minutes).
const H: f64 = 1e-3;
const T_MAX: f64 = 600.0;

/// Which phases a run went through, as a bit set of `Phase as u32`.
type Seen = u32;

/// Runs `path` under the printed rules from `start` at 1 kHz and checks every sample
/// against the printed law of its phase: eq. (17) for ω in every moving phase; eq. (22) in the
/// start phase; the cubic eq. (19) in transit; v = v_i in the overrun and v = −γ b1 a after it,
/// eq. (21); v = −γ b1 a (1 − e^{−λτ}) on legs from rest; eq. (24) on the terminal leg. Returns
/// the phases seen.
fn check_run(path: Path<'_, f64>, start: Pose<f64>) -> Result<Seen, TestCaseError> {
    let (gamma, k) = (path.gains().gamma(), path.gains().k());
    let config = Config::paper();
    let lambda_start = config.lambda_start;
    let mut seq = Sequencer::new(path, config).expect("the printed rules are valid");
    let mut user = UserLoop::new(&mut seq, start, H);
    let (mut t_switch, mut seen) = (0.0_f64, 0);
    for _ in 0..=(T_MAX / H) as u32 {
        let s = user.sample();
        let (t, q, step) = (s.t, s.pose, s.step);
        if step.switch.is_some() {
            t_switch = t;
        }
        seen |= 1 << step.phase as u32;
        if matches!(step.phase, Phase::Align | Phase::Arrived) {
            if step.phase == Phase::Arrived {
                return Ok(seen);
            }
            continue;
        }
        let target = path.pose(step.index).expect("p_I");
        let z = circle::eval(&Frame::new(target).error(&q));
        prop_assert_eq!(
            (step.a, step.alpha),
            (z.a, z.alpha),
            "the circle map about p_I"
        );
        let (v, omega) = (step.command.v, step.command.omega);
        // Eq. (17): ω = −b2 v − kα.
        let turn = -z.b2 * v - k * z.alpha;
        let feedback_family = matches!(
            step.phase,
            Phase::Start | Phase::Feedback | Phase::Approach | Phase::Terminal
        );
        let b2_a = if !feedback_family {
            0.0
        } else if z.a == 0.0 {
            // |v/a| = γ|f b1| ≤ γ·B, B = √(1 + π²/4) (circle-map.md §3), f ≤ 1 + δ < 2.
            2.0 * gamma * (1.0 + PI * PI / 4.0).sqrt()
        } else {
            (v / z.a).abs()
        };
        let tol = ROUNDINGS * ((z.b2 * v).abs() + (k * z.alpha).abs()) + B2A_ROUNDING * b2_a;
        prop_assert!(
            (omega - turn).abs() <= tol,
            "eq. (17) at t = {}, {:?}: ω = {}, −b2 v − kα = {}",
            t,
            step.phase,
            omega,
            turn
        );
        let feedback = -gamma * z.b1 * z.a;
        let leg = path.leg(step.index);
        let tau = t - t_switch - leg.map_or(0.0, |l| l.dwell);
        let (expected, scale) = match step.phase {
            // Eq. (22): v = −γ b1 a (1 − e^{−λt}), t from the start.
            Phase::Start => (feedback * (1.0 - (-lambda_start * t).exp()), feedback.abs()),
            Phase::StandStill => (0.0, 0.0),
            Phase::Transit => {
                let leg = leg.expect("a leg");
                let Profile::Cubic { tau_f } = leg.profile else {
                    return Err(TestCaseError::fail("the printed rules plan one cubic"));
                };
                // Eq. (19): v_{i−1} + 3Δv(τ/τ_f)² − 2Δv(τ/τ_f)³.
                let (s, dv) = (tau / tau_f, leg.v_next - leg.v_prev);
                let v19 = leg.v_prev + 3.0 * dv * s * s - 2.0 * dv * s * s * s;
                (v19, leg.v_prev.abs() + 5.0 * dv.abs())
            }
            // Eq. (21): v_i for ℑ, then the feedback law.
            Phase::Overrun => (leg.expect("a leg").v_next, 0.0),
            Phase::Feedback => (feedback, feedback.abs()),
            Phase::Approach => (
                feedback * (1.0 - (-lambda_start * tau).exp()),
                feedback.abs(),
            ),
            Phase::Terminal => match leg.expect("a leg").profile {
                // Eq. (24): v = −γ b1 a (1 − δ e^{−λτ}).
                Profile::Terminal { delta, lambda } => {
                    let e = delta * (-lambda * tau).exp();
                    (feedback * (1.0 - e), feedback.abs() * (1.0 + e))
                }
                Profile::TerminalFromRest => (
                    feedback * (1.0 - (-lambda_start * tau).exp()),
                    feedback.abs(),
                ),
                other => {
                    return Err(TestCaseError::fail(format!("terminal profile {other:?}")));
                }
            },
            Phase::Align | Phase::Arrived => unreachable!("handled above"),
        };
        prop_assert!(
            (v - expected).abs() <= ROUNDINGS * scale,
            "the printed speed law at t = {}, {:?} (leg {}): v = {}, printed {}",
            t,
            step.phase,
            step.index,
            v,
            expected
        );
    }
    Err(TestCaseError::fail("no arrival within T_MAX"))
}

/// The line p_1 = (0, 0, 0) (ε_1 = 1 m) → p_2 = (2, 0, 0) (ε_2 = 5 cm) → p_3 = (4, 0, 0) at
/// 1 m/s with k = 0.05: from a start heading well off the line, α decays too slowly for the cart
/// to reach p_2 within τ_f, so the leg goes through the overrun and the feedback phase.
const LATE: [Waypoint<f64>; 2] = [
    Waypoint {
        pose: Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        },
        v: 1.0,
        eps: 1.0,
        dwell: 0.0,
    },
    Waypoint {
        pose: Pose {
            x: 2.0,
            y: 0.0,
            theta: 0.0,
        },
        v: 1.0,
        eps: 0.05,
        dwell: 0.0,
    },
];

/// The phases of the printed rules that a moving run goes through.
fn bit(p: Phase) -> Seen {
    1 << p as u32
}

/// Checks proofs/sequencer.md §9: on the corridor, the stand-still and the cusp scenarios under
/// the printed rules, and on a line that a late cart follows through the overrun and the feedback
/// phase, from starts up to 0.3 m and π/2 off p_1, every sample's command is the
/// printed law of its phase — eq. (17) for ω, and eqs. (19), (21), (22), (24) for v — within
/// [`ROUNDINGS`]; and the runs go through every phase of the printed rules.
#[test]
fn every_command_is_the_printed_law_of_its_phase() {
    let scenarios = [shipped("corridor"), shipped("stand_still"), shipped("cusp")];
    let late_gains = Gains::new(1.0, 0.05).expect("valid gains");
    let late = Path::new(&LATE, Pose::new(4.0, 0.0, 0.0), late_gains).expect("a valid line");
    let mut paths: Vec<Path<'_, f64>> = scenarios
        .iter()
        .map(|s| s.path().expect("a path"))
        .collect();
    paths.push(late);
    let seen = std::cell::Cell::new(0 as Seen);
    let mut runner = common::runner(48, file!());
    runner
        .run(
            &(
                0..paths.len(),
                -0.3..=0.3f64,
                -0.3..=0.3f64,
                -PI / 2.0..=PI / 2.0,
            ),
            |(which, dx, dy, dth)| {
                let s = paths[which];
                let p1 = s.pose(1).expect("p_1");
                let start = Pose::new(p1.x + dx, p1.y + dy, p1.theta + dth);
                seen.set(seen.get() | check_run(s, start)?);
                Ok(())
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    // The corridor's nominal start goes through start, transit, terminal and align; the
    // stand-still scenario through a stand-still and a leg from rest.
    let mut seen = seen.get();
    for s in &paths {
        let p1 = s.pose(1).expect("p_1");
        seen |= check_run(*s, p1).unwrap_or_else(|e| panic!("{e}"));
    }
    // The late start of proofs/simulator.md §2, 0.5 m ahead of p_1 heading −2 rad, passes p_2 in
    // the overrun; from p_1 heading ±2 rad the cart is still short of p_2 after τ_f + ℑ and
    // enters the feedback phase.
    for start in [
        Pose::new(0.5, 0.0, -2.0),
        Pose::new(0.0, 0.0, 2.0),
        Pose::new(0.0, 0.0, -2.0),
    ] {
        seen |= check_run(late, start).unwrap_or_else(|e| panic!("{e}"));
    }
    for phase in [
        Phase::Start,
        Phase::Transit,
        Phase::Terminal,
        Phase::StandStill,
        Phase::Overrun,
        Phase::Feedback,
        Phase::Align,
    ] {
        assert!(seen & bit(phase) != 0, "no run went through {phase:?}");
    }
}

/// The error allowed in α along a continuous run against α(0)e^{−kτ}, as a lateral position [m]:
/// the test holds |α − α(0)e^{−kτ}|·min(ρ, [`ALPHA_DECAY_NEAR`]) ≤ this (ρ the distance to p_I).
/// In exact arithmetic the difference is 0 (α̇ = −kα in every phase); what remains is the
/// integrator's: RK4 at 1 ms moves the pose by some δ off the exact solution, and α, a function
/// of the pose with |∇α| ~ 2/ρ near p_I (θ_d = 2 arctan(y_e/x_e)), by ≈ 2δ/ρ there. ◇ Measured
/// (three probing runs, then ten runs of
/// [`alpha_decays_as_alpha0_exp_minus_kt_in_every_phase_along_runs`] on fresh seeds): where
/// ρ > 1 cm at most 7.1e-8 rad (7.1e-10 m in this unit), nearer ρ·|Δα| ≤ 9.0e-10 m; set at 11×
/// that.
const ALPHA_DECAY_POSITION: f64 = 1e-8;

/// The distance to p_I [m] beyond which the error in α is compared as an angle (as
/// [`ALPHA_DECAY_POSITION`]/1 cm = 1e-6 rad).
const ALPHA_DECAY_NEAR: f64 = 1e-2;

/// Runs `path` under the printed rules from `start` in continuous time (`sim::run_path`, RK4 at
/// the largest step it accepts, at most 1 ms, events located) and checks at every recorded step
/// before the alignment that α about p_I is α(0)e^{−kτ} within
/// [`ALPHA_DECAY_POSITION`]/min(ρ, [`ALPHA_DECAY_NEAR`]), with
/// τ the time since the switch onto leg I (since t = 0 on I = 1) and α(0) the value at that
/// switch's located pose. Returns the phases seen and the largest |Δα|·min(ρ, 1 cm).
fn check_alpha_decay(path: Path<'_, f64>, start: Pose<f64>) -> Result<(Seen, f64), TestCaseError> {
    use sordalen::sim::{Settings, run_path};
    let k = path.gains().k();
    let step = (2..path.len())
        .filter_map(|i| {
            let (leg, eps) = (path.leg(i)?, path.eps(i)?);
            Some(eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs())))
        })
        .fold(H, f64::min);
    let seq = Sequencer::new(path, Config::paper()).expect("the printed rules are valid");
    let settings = Settings::continuous(step).for_duration(T_MAX);
    let out = run_path(seq, start, &settings).expect("the step is accepted");
    prop_assert!(out.arrival_time.is_some(), "no arrival within T_MAX");
    let alpha_at = |i: usize, q: &Pose<f64>| {
        let target = path.pose(i).expect("p_I");
        circle::eval(&Frame::new(target).error(q)).alpha
    };
    // (I, the time the leg began, α(0) about p_I).
    let mut legs = vec![(1, 0.0, alpha_at(1, &start))];
    legs.extend(
        out.switches
            .iter()
            .map(|r| (r.to_index, r.t, alpha_at(r.to_index, &r.pose))),
    );
    let (mut seen, mut worst) = (0, 0.0_f64);
    for s in &out.samples {
        seen |= bit(s.phase);
        if matches!(s.phase, Phase::Align | Phase::Arrived) {
            continue;
        }
        let &(_, t0, alpha0) = legs
            .iter()
            .rev()
            .find(|l| l.0 == s.index)
            .expect("every leg starts at t = 0 or at a switch");
        let target = path.pose(s.index).expect("p_I");
        let e = Frame::new(target).error(&s.pose);
        let alpha = circle::eval(&e).alpha;
        let predicted = alpha0 * (-k * (s.t - t0)).exp();
        let rho = e.x_e.hypot(e.y_e);
        let off = sordalen::wrap_angle(alpha - predicted).abs() * rho.min(ALPHA_DECAY_NEAR);
        prop_assert!(
            off <= ALPHA_DECAY_POSITION,
            "t = {}, {:?}, leg {}: α = {}, α(0)e^(−kτ) = {} (|Δα|·min(ρ, 1 cm) = {:e})",
            s.t,
            s.phase,
            s.index,
            alpha,
            predicted,
            off
        );
        worst = worst.max(off);
    }
    Ok((seen, worst))
}

/// Checks proofs/sequencer.md §7: along continuous runs under the printed rules, in every phase
/// before the alignment (start, transit, stand-still, overrun, feedback, terminal), α about p_I
/// is α(0)e^{−kτ} (τ from the switch onto the leg) within
/// [`ALPHA_DECAY_POSITION`]/min(ρ, [`ALPHA_DECAY_NEAR`]) (◇ a measured allowance for the RK4
/// integration): on the runs of [`every_command_is_the_printed_law_of_its_phase`] (the
/// corridor, the stand-still and the cusp scenarios, the late line) from p_1, from 0.2 m ahead
/// and 1 rad off it, and from the late starts, which go through every phase (asserted), and on drawn starts up to 0.3 m and π/2 off p_1 of those
/// paths and of generated paths near p_1 (`valid_path_near_start`).
#[test]
fn alpha_decays_as_alpha0_exp_minus_kt_in_every_phase_along_runs() {
    let scenarios = [shipped("corridor"), shipped("stand_still"), shipped("cusp")];
    let late_gains = Gains::new(1.0, 0.05).expect("valid gains");
    let late = Path::new(&LATE, Pose::new(4.0, 0.0, 0.0), late_gains).expect("a valid line");
    let mut paths: Vec<Path<'_, f64>> = scenarios
        .iter()
        .map(|s| s.path().expect("a path"))
        .collect();
    paths.push(late);
    let (mut seen, mut worst) = (0 as Seen, 0.0_f64);
    // From p_1, and from 0.2 m ahead, 0.1 m beside and 1 rad off it (which goes through the
    // start phase).
    let mut starts: Vec<(Path<'_, f64>, Pose<f64>)> = Vec::new();
    for p in &paths {
        let p1 = p.pose(1).expect("p_1");
        starts.push((*p, p1));
        starts.push((*p, Pose::new(p1.x + 0.2, p1.y - 0.1, p1.theta + 1.0)));
    }
    for start in [
        Pose::new(0.5, 0.0, -2.0),
        Pose::new(0.0, 0.0, 2.0),
        Pose::new(0.0, 0.0, -2.0),
    ] {
        starts.push((late, start));
    }
    for (path, start) in starts {
        let (s, w) = check_alpha_decay(path, start).unwrap_or_else(|e| panic!("{e}"));
        seen |= s;
        worst = worst.max(w);
    }
    for phase in [
        Phase::Start,
        Phase::Transit,
        Phase::Terminal,
        Phase::StandStill,
        Phase::Overrun,
        Phase::Feedback,
    ] {
        assert!(seen & bit(phase) != 0, "no run went through {phase:?}");
    }
    let drawn = std::cell::Cell::new(worst);
    common::runner(16, file!())
        .run(
            &(
                0..paths.len(),
                -0.3..=0.3f64,
                -0.3..=0.3f64,
                -PI / 2.0..=PI / 2.0,
            ),
            |(which, dx, dy, dth)| {
                let p = paths[which];
                let p1 = p.pose(1).expect("p_1");
                let start = Pose::new(p1.x + dx, p1.y + dy, p1.theta + dth);
                let (_, w) = check_alpha_decay(p, start)?;
                drawn.set(drawn.get().max(w));
                Ok(())
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    common::runner(16, file!())
        .run(&common::strategies::valid_path_near_start(), |case| {
            let (waypoints, goal, gains) = &case.path;
            let path = Path::new(waypoints, *goal, *gains).expect("valid_path is valid");
            let (_, w) = check_alpha_decay(path, case.start)?;
            drawn.set(drawn.get().max(w));
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "§7: worst |α − α(0)e^(−kτ)|·min(ρ, 1 cm) {:e} m",
        drawn.get()
    );
}
