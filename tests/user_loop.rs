//! `sordalen simulate` runs what a user's loop runs: every shipped scenario, its controller stepped
//! in a user's own loop as the README writes it (`q = q.advance(c.step(t, &q).command, h)`,
//! tests/common/user_loop.rs) and through the simulator in sampled mode (`sim::run_path`,
//! `sim::run_point`, the runs of `Scenario::run`), compared sample by sample (proofs/simulator.md
//! §9).

mod common;

use common::fixtures::all_shipped;
use common::user_loop::UserLoop;
use sordalen::scenario::Scenario;
use sordalen::sim::{self, Mode, Outcome, Settings, local_frame};
use sordalen::{Controller, PointLaw, Pose, Sequencer};

/// How far the simulator's local frame may move a sampled run from a user's loop at a sample,
/// in position \[m\] and heading \[rad\]: 0 (proofs/simulator.md §9). Every shipped scenario lies
/// within `LOCAL_GRID`/2 of the origin, so its local frame is the identity (asserted) and the
/// simulator steps the controller on the loop's own poses and times.
const USER_LOOP_TOL: f64 = 0.0;

/// The ulps of the run's end time T by which the simulator's hold t_{k+1} − t_k may differ from
/// the loop's h (proofs/simulator.md §9): t_k = fl(kh) and fl((k+1)h) are each within half an
/// ulp of T of the exact products, and their difference is exact (Sterbenz), so the hold is
/// within one ulp of T of h. Over N samples the positions then part by at most
/// N·max|v|·HOLD_ULPS·ulp(T) and the headings by N·max|ω|·HOLD_ULPS·ulp(T) before feedback.
const HOLD_ULPS: f64 = 1.0;
/// The scenario's settings in sampled mode: its own if it is sampled, else its RK4 step as the
/// period, for the same duration.
fn sampled(scenario: &Scenario) -> Settings {
    let s = scenario.settings();
    match s.mode {
        Mode::Sampled { .. } => s,
        Mode::Continuous { step } => Settings::sampled(step).for_duration(s.duration),
    }
}

/// The largest gap between the simulator's samples and the user's loop over `controller` from
/// the scenario's start at the period of `settings`, as (position, heading); and whether every
/// command, index and phase agreed exactly. Only the samples at t = k·h are compared (a last
/// sample after a shortened period has no counterpart in the loop).
fn compare<C: Controller<f64>>(
    name: &str,
    out: &Outcome,
    mut controller: C,
    start: Pose<f64>,
    settings: &Settings,
) -> (f64, f64) {
    let Mode::Sampled { period: h } = settings.mode else {
        unreachable!("sampled settings")
    };
    let mut user = UserLoop::new(&mut controller, start, h);
    if let Some(noise) = settings.noise {
        user = user.with_noise(noise);
    }
    let (mut dq, mut dth) = (0.0_f64, 0.0_f64);
    let mut compared = 0;
    for (s, u) in out.samples.iter().zip(user) {
        if s.t != u.t {
            break;
        }
        dq = dq.max((s.pose.x - u.pose.x).hypot(s.pose.y - u.pose.y));
        dth = dth.max(sordalen::wrap_angle(s.pose.theta - u.pose.theta).abs());
        if dq == 0.0 && dth == 0.0 {
            assert_eq!(
                (s.command, s.index, s.phase),
                (u.step.command, u.step.index, u.step.phase),
                "{name}: the same pose at t = {} gave another step",
                s.t
            );
        }
        compared += 1;
    }
    assert!(
        compared + 1 >= out.samples.len(),
        "{name}: compared {compared} of {} samples",
        out.samples.len()
    );
    (dq, dth)
}

/// Checks proofs/simulator.md §9: for every shipped scenario, sampled (a continuous file at its
/// RK4 step as the period), the sequencer or the point law's controller stepped in a user's own
/// loop gives the simulator's samples, the same commands, indices and phases wherever the poses
/// agree, and poses within [`USER_LOOP_TOL`] (the local frame, the identity here) plus the
/// rounding of the hold, N·max|u|·[`HOLD_ULPS`]·ulp(T) (◇ with the feedback: measured).
#[test]
fn a_users_loop_runs_what_simulate_runs() {
    let mut point_seen = false;
    let mut corridor_seen = false;
    for (name, scenario) in all_shipped() {
        let settings = sampled(&scenario);
        let start = scenario.start();
        let inputs = scenario
            .waypoints()
            .iter()
            .map(|w| w.pose)
            .chain([scenario.goal(), start]);
        assert_eq!(
            local_frame(&scenario.poses()[0], inputs),
            (0.0, 0.0),
            "{name}: the local frame is the identity"
        );
        let (out, (dq, dth)) = if scenario.is_point() {
            point_seen = true;
            let config = scenario.config();
            let law = PointLaw::new(scenario.gains(), scenario.goal())
                .with_limits(scenario.limits())
                .with_arrival(config.arrival_distance, config.arrival_heading)
                .expect("validated tolerances");
            let out = sim::run_point(law, start, &settings).expect("runs");
            let gap = compare(&name, &out, law.controller(), start, &settings);
            (out, gap)
        } else {
            corridor_seen |= name == "corridor.toml";
            let path = scenario.path().expect("a path");
            let seq = || {
                Sequencer::new(path, scenario.config())
                    .expect("validated")
                    .with_limits(scenario.limits())
            };
            let out = sim::run_path(seq(), start, &settings).expect("runs");
            let gap = compare(&name, &out, seq(), start, &settings);
            (out, gap)
        };
        if matches!(scenario.settings().mode, Mode::Sampled { .. }) {
            // The file is sampled: what the loop above was compared with is what `simulate`
            // runs, `Scenario::run`.
            let run = scenario.run().expect("the shipped scenario runs");
            assert!(
                run.samples == out.samples,
                "{name}: Scenario::run is not the run compared"
            );
        }
        let duration = settings.duration;
        let ulp = duration.next_up() - duration;
        let n = out.samples.len() as f64;
        let bound_q = USER_LOOP_TOL + n * out.max_abs_v() * HOLD_ULPS * ulp;
        let bound_th = USER_LOOP_TOL + n * out.max_abs_omega() * HOLD_ULPS * ulp;
        eprintln!(
            "{name}: positions within {dq:e} m (bound {bound_q:e}), headings within {dth:e} rad \
             (bound {bound_th:e})"
        );
        assert!(
            dq <= bound_q && dth <= bound_th,
            "{name}: {dq:e} m, {dth:e} rad against {bound_q:e} m, {bound_th:e} rad"
        );
    }
    assert!(
        point_seen && corridor_seen,
        "the point scenario and the corridor are shipped"
    );
}
