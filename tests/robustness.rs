//! The robustness sweep (proofs/robustness.md): the plant model against the simulator and an
//! independent transcription, the seeds, the distance to the path, the delay margin, the
//! sampling bound, eq. (27): the library's `robustness` module. The command `sordalen robustness`
//! and its shards are tested in cli/tests/robustness.rs.

mod common;

use common::arc::distance_to_arc;
use common::strategies::*;

use std::fs;
use std::path::Path as FsPath;

use proptest::prelude::*;
use sordalen::robustness::{
    self, Axes, Cell, Imperfections, LegArc, RunRecord, Shard, Study, delay_margin, run_seed,
};
use sordalen::scenario::Scenario;
use sordalen::sim::{self, Mode, Noise, Settings};
use sordalen::{Pose, Sequencer, circle, error_frame, wrap_angle};

/// The repository root: the scenarios and proofs the tests read are there.
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The corridor of Fig. 5 (scenarios/corridor.toml) sampled for 30 s, with `extra` appended
/// (a `[robustness]` table, an `[arrival]` table).
fn corridor(extra: &str) -> Scenario {
    let text = fs::read_to_string(FsPath::new(ROOT).join("scenarios/corridor.toml"))
        .expect("shipped corridor")
        .replace("duration = 40.0", "duration = 30.0")
        .replace("mode = \"continuous\"", "mode = \"sampled\"");
    Scenario::from_toml(&format!("{text}\n{extra}")).expect("valid scenario")
}

/// Point stabilisation to the origin with the gains γ, k, from `start`, for `duration` at `step`.
fn point(gamma: f64, k: f64, start: [f64; 3], duration: f64, step: f64, extra: &str) -> Scenario {
    let text = format!(
        "gains = {{ gamma = {gamma:?}, k = {k:?} }}\n\
         start = {{ pose = [{:?}, {:?}, {:?}] }}\n\
         waypoints = [{{ pose = [0.0, 0.0, 0.0] }}]\n\
         simulation = {{ duration = {duration:?}, mode = \"sampled\", step = {step:?} }}\n{extra}",
        start[0], start[1], start[2]
    );
    Scenario::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// Every record of the sweep of `scenario`.
fn sweep(scenario: &Scenario) -> (Vec<Cell>, Vec<RunRecord>) {
    let sweep = scenario.robustness().expect("a [robustness] table");
    let study = Study::new(&scenario.sweep_plan(), sweep);
    let cells = Axes::of(sweep).cells();
    let records = robustness::run_sweep(&study, &cells, sweep.runs, sweep.seed, None, &|| {});
    (cells, records)
}

/// Distances to a leg from the two formulas (the sector test by cross products against the
/// oracle's angle about the centre) agree to this \[m\] in the 20 m box: measured 3.6e-15 over
/// 4096 cases; both are the same radial formula inside the arc and the same end-point distances
/// outside, so only rounding at the sector's edges differs, where the two are continuous.
const DISTANCE_TOL: f64 = 1e-12;

/// The deviation and the eq. (27) ratio from the simulator's samples against the loop's own: the
/// two distance formulas differ by at most [`DISTANCE_TOL`], so the ratio by that over the bound
/// (≥ ε = 1 mm): 1e-9 relative.
const RATIO_RTOL: f64 = 1e-9;

/// Checks proofs/robustness.md §1: with the ideal plant (no latency, factors 1, no lag) and the
/// simulator's noise model, a run of the sweep is the simulator's sampled run with the same seed,
/// bit for bit: the arrival time, the final pose, max |v|, max |ω|; its deviation from the path
/// and its eq. (27) ratio are those of the simulator's samples, recomputed with the test's arc
/// oracle. Over 3 noise levels × 4 runs of the corridor at 1 kHz and 20 ms, with starts drawn in a
/// box.
#[test]
fn ideal_plant_is_the_simulators_sampled_run() {
    let scenario = corridor(
        "[arrival]\ndistance = 0.001\nheading = 0.001\n\
         [robustness]\nruns = 4\nseed = 11\nperiod = [0.001, 0.02]\n\
         noise = [[0.0, 0.0], [0.001, 0.001], [0.003, 0.002]]\n\
         start = { distribution = \"box\", spread = [0.02, 0.02, 0.2] }\n",
    );
    let sw = scenario.robustness().expect("sweep");
    let study = Study::new(&scenario.sweep_plan(), sw);
    let path = scenario.path().expect("a path");
    let poses = scenario.poses();
    let k = scenario.gains().k();
    let (cells, records) = sweep(&scenario);
    assert_eq!(records.len(), 6 * 4);
    for r in &records {
        let cell = &cells[r.cell];
        let imp = &cell.imperfections;
        let config = study.config(imp);
        let seq = Sequencer::new(path, config).expect("valid");
        let settings = Settings {
            duration: 30.0,
            mode: Mode::Sampled {
                period: cell.period,
            },
            noise: (imp.noise_position > 0.0).then_some(Noise {
                seed: r.seed,
                position: imp.noise_position,
                heading: imp.noise_heading,
            }),
        };
        let out = sim::run_path(seq, r.start, &settings).expect("runs");
        let goal = scenario.goal();
        let q = out.final_pose();
        assert_eq!(r.arrival_time, out.arrival_time, "{r:?}");
        assert_eq!(r.final_distance, (q.x - goal.x).hypot(q.y - goal.y));
        assert_eq!(
            r.final_heading_error,
            wrap_angle(q.theta - goal.theta).abs()
        );
        assert_eq!(r.max_abs_v, out.max_abs_v());
        assert_eq!(r.max_abs_omega, out.max_abs_omega());
        let end = out.arrival_time.unwrap_or(f64::INFINITY);
        let on_path: Vec<_> = out
            .samples
            .iter()
            .filter(|s| s.index >= 2 && s.t <= end)
            .collect();
        let leg_distance = |q: &Pose<f64>, i: usize| {
            let d = path.leg(i).expect("leg").d;
            distance_to_arc(q, &poses[i - 2], &poses[i - 1], d)
        };
        let deviation = on_path
            .iter()
            .map(|s| {
                (2..=poses.len())
                    .map(|i| leg_distance(&s.pose, i))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max);
        let got = r.max_deviation.expect("the corridor switches");
        assert!(
            (got - deviation).abs() <= DISTANCE_TOL,
            "{got} vs {deviation}"
        );
        let mut ratio = 0.0_f64;
        for i in 2..=poses.len() {
            let leg: Vec<_> = on_path.iter().filter(|s| s.index == i).collect();
            let Some(first) = leg.first() else { continue };
            let dev = leg
                .iter()
                .map(|s| leg_distance(&s.pose, i))
                .fold(0.0, f64::max);
            let v = leg
                .iter()
                .filter(|s| s.t < end)
                .map(|s| s.command.v.abs())
                .fold(0.0, f64::max);
            let alpha0 = circle::eval(&error_frame(&first.pose, &poses[i - 1]))
                .alpha
                .abs();
            let eps = path.eps(i - 1).expect("eps");
            ratio = ratio.max(dev / (v * alpha0 / k + eps));
        }
        let got = r.eq27_ratio.expect("legs driven");
        assert!(
            (got - ratio).abs() <= RATIO_RTOL * ratio,
            "{got} vs {ratio}"
        );
    }
}

/// The offsets \[m\] of the far sweeps of
/// [`the_sweep_runs_in_the_simulators_frame_far_from_the_origin`]: proofs/coordinates.md §3's.
const FAR_OFFSETS: [(f64, f64); 2] = [(512345.6, 4212345.7), (-3.0e6, 1.0e6)];

/// `text` with every `pose = [x, y, θ]` line moved by (dx, dy).
fn moved(text: &str, (dx, dy): (f64, f64)) -> String {
    text.lines()
        .map(|line| match line.strip_prefix("pose = [") {
            Some(rest) => {
                let body = rest.split(']').next().expect("a closing bracket");
                let v: Vec<f64> = body
                    .split(',')
                    .map(|x| x.trim().parse().expect("a number"))
                    .collect();
                format!("pose = [{:?}, {:?}, {:?}]", v[0] + dx, v[1] + dy, v[2])
            }
            None => line.to_owned(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Checks proofs/robustness.md §1: the sweep runs in the simulator's local frame
/// (`sim::local_frame`), so with the ideal plant and the file's start a run of the corridor moved
/// by each of [`FAR_OFFSETS`] is the simulator's sampled run of the moved file, bit for bit in the
/// arrival time, max |v| and max |ω|, at 1 kHz and 20 ms, as at the origin.
#[test]
fn the_sweep_runs_in_the_simulators_frame_far_from_the_origin() {
    let table = "[robustness]\nruns = 1\nseed = 3\nperiod = [0.001, 0.02]\n";
    let base = fs::read_to_string(FsPath::new(ROOT).join("scenarios/corridor.toml"))
        .expect("shipped corridor")
        .replace("mode = \"continuous\"", "mode = \"sampled\"");
    for offset in FAR_OFFSETS {
        let scenario = Scenario::from_toml(&format!("{}\n{table}", moved(&base, offset)))
            .expect("valid scenario");
        assert_ne!(scenario.start().x, 0.9, "moved");
        let sw = scenario.robustness().expect("sweep");
        let study = Study::new(&scenario.sweep_plan(), sw);
        let path = scenario.path().expect("a path");
        let (cells, records) = sweep(&scenario);
        assert_eq!(records.len(), 2);
        for r in &records {
            let cell = &cells[r.cell];
            let seq = Sequencer::new(path, study.config(&cell.imperfections)).expect("valid");
            let settings = Settings {
                duration: scenario.settings().duration,
                mode: Mode::Sampled {
                    period: cell.period,
                },
                noise: None,
            };
            let out = sim::run_path(seq, scenario.start(), &settings).expect("runs");
            assert!(out.arrival_time.is_some(), "{offset:?}: arrives");
            assert_eq!(r.arrival_time, out.arrival_time, "{offset:?} {r:?}");
            assert_eq!(r.max_abs_v, out.max_abs_v(), "{offset:?}");
            assert_eq!(r.max_abs_omega, out.max_abs_omega(), "{offset:?}");
            println!(
                "{offset:?}, h = {}: arrival {:?} s",
                cell.period, r.arrival_time
            );
        }
    }
}

/// Checks proofs/robustness.md §2: the run seed changes with each of (master, cell, run), and the
/// seeds of 200 cells × 500 runs under one master seed are all different.
#[test]
fn run_seed_depends_on_every_argument() {
    let base = run_seed(7, 3, 5);
    assert_ne!(base, run_seed(8, 3, 5));
    assert_ne!(base, run_seed(7, 4, 5));
    assert_ne!(base, run_seed(7, 3, 6));
    assert_ne!(run_seed(0, 1, 0), run_seed(0, 0, 1));
    let mut seeds: Vec<u64> = (0..200)
        .flat_map(|c| (0..500).map(move |r| run_seed(1993, c, r)))
        .collect();
    seeds.sort_unstable();
    seeds.dedup();
    assert_eq!(seeds.len(), 200 * 500);
}

/// Checks proofs/robustness.md §1: the controller of a sweep has the scenario's `[limits]`: on the
/// corridor at |v| ≤ 0.3 m/s, |ω| ≤ 0.5 rad/s, 0.5 m/s², 2 rad/s², over two periods and two noise
/// levels, every run's largest commands are within the velocity limits, and every run arrives.
#[test]
fn the_scenarios_limits_hold_in_every_run() {
    let text = fs::read_to_string(FsPath::new(ROOT).join("scenarios/corridor.toml"))
        .expect("shipped corridor")
        .replace("duration = 40.0", "duration = 90.0")
        .replace("mode = \"continuous\"", "mode = \"sampled\"");
    let scenario = Scenario::from_toml(&format!(
        "{text}\n[arrival]\ndistance = 0.005\nheading = 0.005\n\
         [limits]\nv_max = 0.3\nomega_max = 0.5\naccel_max = 0.5\nalpha_max = 2.0\n\
         [robustness]\nruns = 2\nseed = 3\nperiod = [0.01, 0.02]\n\
         noise = [[0.0, 0.0], [0.001, 0.001]]\n"
    ))
    .expect("valid scenario");
    let (_, records) = sweep(&scenario);
    assert_eq!(records.len(), 8);
    for r in &records {
        assert!(r.max_abs_v <= 0.3 && r.max_abs_omega <= 0.5, "{r:?}");
        assert!(r.arrival_time.is_some(), "no arrival: {r:?}");
    }
}

/// A small noisy sweep with every imperfection and a Gaussian start: 2 × 2 × 2 × 1 × 2 × 2 cells.
fn small_sweep() -> Scenario {
    corridor(
        "[arrival]\ndistance = 0.001\nheading = 0.001\n\
         [robustness]\nruns = 3\nseed = 5\nperiod = [0.01, 0.05]\n\
         noise = [[0.0, 0.0], [0.002, 0.002]]\nlatency = [0, 1]\n\
         s_omega = [0.9, 1.1]\ntau_a = [0.0, 0.03]\n\
         start = { distribution = \"gaussian\", spread = [0.01, 0.01, 0.05] }\n",
    )
}

/// Checks proofs/robustness.md §2: the records of a sweep (every imperfection on, noise and a
/// drawn start) are the same, field for field and as runs.csv, on a rayon pool of one thread and
/// of two, and the shards 1/3, 2/3, 3/3 hold every run once, with the same records.
#[test]
fn records_do_not_depend_on_threads_or_shards() {
    let scenario = small_sweep();
    let sw = scenario.robustness().expect("sweep");
    let study = Study::new(&scenario.sweep_plan(), sw);
    let cells = Axes::of(sw).cells();
    let on = |threads: usize, shard: Option<Shard>| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| robustness::run_sweep(&study, &cells, sw.runs, sw.seed, shard, &|| {}))
    };
    let one = on(1, None);
    let two = on(2, None);
    assert_eq!(one.len(), cells.len() * sw.runs);
    assert_eq!(one, two);
    assert_eq!(
        robustness::runs_csv(&cells, &one),
        robustness::runs_csv(&cells, &two)
    );
    let mut merged: Vec<RunRecord> = (1..=3)
        .flat_map(|k| on(2, Some(Shard { k, n: 3 })))
        .collect();
    merged.sort_by_key(|r| (r.cell, r.run));
    assert_eq!(merged, one);
    // The sweep is not trivial: the imperfections change the outcome.
    let finals: std::collections::BTreeSet<u64> =
        one.iter().map(|r| r.final_distance.to_bits()).collect();
    assert!(finals.len() > one.len() / 2);
}

/// Checks proofs/robustness.md §2: runs.csv reads back into the same records (every number in its
/// round-trip form, empty fields for what does not apply).
#[test]
fn runs_csv_reads_back_exactly() {
    let (cells, records) = sweep(&small_sweep());
    let text = robustness::runs_csv(&cells, &records);
    assert_eq!(robustness::parse_runs_csv(&text).expect("parses"), records);
    assert!(robustness::parse_runs_csv(&text.replacen("cell,", "cel,", 1)).is_err());
}

/// Checks proofs/robustness.md §2: percentiles are nearest-rank: the smallest value with at least
/// p % of the sample at or below it.
#[test]
fn percentiles_are_nearest_rank() {
    let p = robustness::Percentiles::of((1..=200).rev().map(f64::from).collect()).expect("some");
    assert_eq!((p.p50, p.p90, p.p99, p.max), (100.0, 180.0, 198.0, 200.0));
    let p = robustness::Percentiles::of(vec![3.0]).expect("one");
    assert_eq!((p.p50, p.p99, p.max), (3.0, 3.0, 3.0));
    let p = robustness::Percentiles::of(vec![2.0, 1.0, 4.0, 3.0]).expect("four");
    assert_eq!((p.p50, p.p90), (2.0, 4.0));
    assert!(robustness::Percentiles::of(Vec::new()).is_none());
}

proptest! {
    /// Checks proofs/robustness.md §3: the distance from a pose to the nominal arc of a leg, by the
    /// sweep's sector test, is the test oracle's (the angle about the centre), to
    /// [`DISTANCE_TOL`], for legs and poses in the 20 m box, straight legs included.
    #[test]
    fn distance_to_leg_matches_the_arc_oracle(
        prev in pose_in_box(),
        target in pose_in_box(),
        q in pose_in_box(),
        straight in proptest::bool::weighted(0.2),
    ) {
        let prev = if straight {
            // On the x axis of the target's frame: the leg is a segment.
            let e = error_frame(&prev, &target);
            let (s, c) = target.theta.sin_cos();
            Pose::new(target.x + c * e.x_e, target.y + s * e.x_e, prev.theta)
        } else {
            prev
        };
        let d = circle::eval(&error_frame(&prev, &target)).a;
        let want = distance_to_arc(&q, &prev, &target, d);
        let got = LegArc::new(&prev, &target).distance(&q);
        prop_assert!((got - want).abs() <= DISTANCE_TOL, "{} vs {}", got, want);
        // At the end points the distance is zero up to rounding.
        prop_assert!(LegArc::new(&prev, &target).distance(&target) <= DISTANCE_TOL);
        prop_assert!(LegArc::new(&prev, &target).distance(&prev) <= DISTANCE_TOL);
    }
}

/// The first-order loop x_{j+1} = x_j ⊕ h·factor·ū_j of proofs/robustness.md §1 written out: the
/// command u_j = −gain·x_j until |x_j| ≤ `tol` (then 0), delayed by `imp.latency` samples, lagged
/// with τ = `imp.tau_a` (the exact mean ū over a sample and the exact end value), times `factor`;
/// after the last non-zero command the lag's tail τ·factor·u_a(1 − e^{−Δ/τ}). `add` is x ⊕ dx.
/// Returns the sample of arrival and the final x.
#[allow(clippy::too_many_arguments)]
fn modelled_loop(
    x0: f64,
    gain: f64,
    factor: f64,
    h: f64,
    steps: usize,
    imp: &Imperfections,
    tol: f64,
    add: impl Fn(f64, f64) -> f64,
) -> (Option<usize>, f64) {
    let mut x = x0;
    let mut commands: Vec<f64> = Vec::new();
    let mut arrived = None;
    let mut lagged = 0.0_f64;
    let tau = imp.tau_a;
    for j in 0..steps {
        if arrived.is_none() && x.abs() <= tol {
            arrived = Some(j);
        }
        commands.push(if arrived.is_some() { 0.0 } else { -gain * x });
        let target = if j >= imp.latency {
            commands[j - imp.latency]
        } else {
            0.0
        };
        let mean = if tau > 0.0 {
            let e = (-h / tau).exp();
            let m = target + (lagged - target) * tau / h * (1.0 - e);
            lagged = target + (lagged - target) * e;
            m
        } else {
            target
        };
        x = add(x, factor * mean * h);
        if arrived.is_some_and(|a| j >= a + imp.latency) {
            if tau > 0.0 {
                let left = (steps - j - 1) as f64 * h;
                x = add(x, factor * lagged * tau * (1.0 - (-left / tau).exp()));
            }
            break;
        }
    }
    (arrived, x)
}

/// The alignment of the point law at its reference, from θ_e(0) = `theta0`: [`modelled_loop`]
/// on θ with the gain k, the factor s_ω and the angle wrapped. Returns the sample of arrival and
/// the final θ.
fn alignment(
    theta0: f64,
    k: f64,
    h: f64,
    steps: usize,
    imp: &Imperfections,
    tol: f64,
) -> (Option<usize>, f64) {
    modelled_loop(theta0, k, imp.s_omega, h, steps, imp, tol, |a, b| {
        wrap_angle(a + b)
    })
}

/// The heading of an alignment run agrees with [`alignment`] to this \[rad\]: the same arithmetic
/// in another order, over up to 3000 samples; measured ≤ 2e-16 on the cases below.
const ALIGNMENT_TOL: f64 = 1e-12;

/// Checks proofs/robustness.md §1: latency, the turn-rate factor and the lag act on the commands
/// as modelled: a point-law run that starts at its reference with a heading error is the linear
/// alignment loop, and its arrival sample and final heading are those of the recursion written
/// out in the test, for d ∈ {0, 1, 3}, s_ω ∈ {0.8, 1.2} and τ_a ∈ {0, 40 ms} at h = 10 ms.
#[test]
fn alignment_follows_the_plant_model() {
    let (k, h) = (2.0, 0.01);
    let (tol, duration) = (1e-3, 30.0);
    let scenario = point(
        1.0,
        k,
        [0.0, 0.0, 0.4],
        duration,
        h,
        &format!(
            "[arrival]\ndistance = 1e-6\nheading = {tol:?}\n\
             [robustness]\nruns = 1\nlatency = [0, 1, 3]\ns_omega = [0.8, 1.2]\ntau_a = [0.0, 0.04]\n"
        ),
    );
    let (cells, records) = sweep(&scenario);
    let steps = (duration / h).ceil() as usize;
    for r in &records {
        let imp = cells[r.cell].imperfections;
        let (arrived, theta) = alignment(0.4, k, h, steps, &imp, tol);
        let t = arrived.map(|j| (j as f64 * h).min(duration));
        assert_eq!(r.arrival_time, t, "{imp:?}");
        assert!(t.is_some(), "{imp:?}: these cases are stable");
        assert!(
            (r.final_heading_error - theta.abs()).abs() <= ALIGNMENT_TOL,
            "{imp:?}: {} vs {theta}",
            r.final_heading_error
        );
        assert_eq!(r.final_distance, 0.0);
    }
}

/// Checks proofs/robustness.md §6: the delay margin is sharp: with d samples of latency the
/// alignment at its reference converges to the default tolerance √ε for kh = 0.95·c_d and does
/// not for kh = 1.05·c_d, c_d = 2 sin(π/(2(2d + 1))), for d = 1..4 (at d = 0, c_0 = 2 is
/// proofs/convergence.md §5), within 20000 samples. (With a coarse tolerance the unstable loop
/// can "arrive" when a sample of its growing oscillation passes within it: at 1e-3 rad it does
/// for d = 1, §6.)
#[test]
fn delay_margin_of_the_alignment_is_sharp() {
    let k = 1.0;
    for d in 1..=4 {
        let c = delay_margin(k, d);
        let (stable, unstable) = (0.95 * c, 1.05 * c);
        let scenario = point(
            0.1,
            k,
            [0.0, 0.0, 0.3],
            20000.0 * stable,
            stable,
            &format!(
                "[arrival]\ndistance = 1e-6\n\
                 [robustness]\nruns = 1\nperiod = [{stable:?}, {unstable:?}]\nlatency = [{d}]\n"
            ),
        );
        let (_, records) = sweep(&scenario);
        assert!(records[0].arrived(), "d = {d}, kh = {stable}");
        assert!(!records[1].arrived(), "d = {d}, kh = {unstable}");
    }
}

/// Checks proofs/robustness.md §6: at a tolerance of 1e-3 rad the unstable alignment with d = 1,
/// kh = 1.05·c_1, reports arrival (a sample passes within the tolerance; the arrival latches),
/// and ends further from θ_n than it started.
#[test]
fn unstable_alignment_can_latch_arrival_at_a_coarse_tolerance() {
    let k = 1.0;
    let h = 1.05 * delay_margin(k, 1);
    let scenario = point(
        0.1,
        k,
        [0.0, 0.0, 0.3],
        3000.0 * h,
        h,
        "[arrival]\ndistance = 1e-6\nheading = 1e-3\n[robustness]\nruns = 1\nlatency = [1]\n",
    );
    let (_, records) = sweep(&scenario);
    assert!(records[0].arrived());
    assert!(records[0].final_heading_error > 1e-3, "{:?}", records[0]);
}

/// The point law's measured failure boundary (proofs/robustness.md §7), in units of h_max: every
/// run of the sweep arrives at this multiple of h_max ...
const POINT_ALL_ARRIVE: f64 = 3.1;

/// ... and some run does not arrive at this one.
const POINT_SOME_FAIL: f64 = 3.2;

/// Checks proofs/robustness.md §7: the ideal point law (the gains of Fig. 4, 200 starts in a box
/// of ±1 m about (1, 1) with any heading, 60 s) arrives in every run at h_max, 2h_max, 3h_max and
/// [`POINT_ALL_ARRIVE`]·h_max, and not in every run at [`POINT_SOME_FAIL`]·h_max: the measured
/// failure boundary lies in (3.1, 3.2] times h_max.
#[test]
fn point_law_fails_first_between_3_1_and_3_2_h_max() {
    let (gamma, k) = (1.35, 4.60);
    let hm = sordalen::Gains::new(gamma, k).expect("gains").h_max();
    let factors = [1.0, 2.0, 3.0, POINT_ALL_ARRIVE, POINT_SOME_FAIL];
    let periods: Vec<String> = factors.iter().map(|f| format!("{:?}", f * hm)).collect();
    let scenario = point(
        gamma,
        k,
        [1.0, 1.0, 0.0],
        60.0,
        hm,
        &format!(
            "[robustness]\nruns = 200\nseed = 4\nperiod = [{}]\n\
             start = {{ distribution = \"box\", spread = [1.0, 1.0, 3.14159] }}\n",
            periods.join(", ")
        ),
    );
    let (cells, records) = sweep(&scenario);
    assert_eq!(cells.len(), factors.len());
    for (c, f) in cells.iter().zip(factors) {
        let arrived = records
            .iter()
            .filter(|r| r.cell == c.index && r.arrived())
            .count();
        if f <= POINT_ALL_ARRIVE {
            assert_eq!(arrived, 200, "{f} h_max");
        } else {
            assert!(arrived < 200, "{f} h_max: {arrived} of 200 arrive");
        }
    }
}

/// The corridor's measured failure boundary (proofs/robustness.md §7): every run of the sweep
/// arrives at this period [s], 7.49 h_max ...
const CORRIDOR_ALL_ARRIVE: f64 = 0.54;

/// ... and some run does not at this one, 7.63 h_max.
const CORRIDOR_SOME_FAIL: f64 = 0.55;

/// ◇ How many of the 50 runs arrive at 0.65 s (γh = 1.3), as measured (none at an earlier
/// revision, before the default rules left stops from rest and held every command to the
/// path's speed scale).
const CORRIDOR_ARRIVED_AT_0_65: usize = 2;

/// The two periods above in units of h_max = 72.1 ms, to the two decimals that
/// proofs/robustness.md §7 states.
const CORRIDOR_BRACKET: [f64; 2] = [7.49, 7.63];

/// Checks proofs/robustness.md §7: the ideal corridor (the shipped robustness scenario's start
/// box and tolerances, 50 runs) arrives in every run at h = 1, 2, 4, 5, 6.66 h_max and at
/// [`CORRIDOR_ALL_ARRIVE`] = 0.54 s = 7.49 h_max, in some but not all at [`CORRIDOR_SOME_FAIL`] =
/// 0.55 s = 7.63 h_max, and in [`CORRIDOR_ARRIVED_AT_0_65`] = 2 of 50 at 0.65 s: the measured boundary lies in (7.49, 7.63] times
/// h_max = 72.1 ms ([`CORRIDOR_BRACKET`]).
#[test]
fn corridor_fails_first_between_7_49_and_7_63_h_max() {
    let scenario = corridor(
        "[arrival]\ndistance = 0.001\nheading = 0.001\n\
         [robustness]\nruns = 50\nseed = 4\nperiod = [0.0721, 0.144, 0.288, 0.36, 0.48, 0.54, 0.55, 0.65]\n\
         start = { distribution = \"box\", spread = [0.02, 0.02, 0.1] }\n",
    );
    let hm = scenario.gains().h_max();
    assert!((hm - 0.0721).abs() < 1e-4);
    for (h, f) in [CORRIDOR_ALL_ARRIVE, CORRIDOR_SOME_FAIL]
        .iter()
        .zip(CORRIDOR_BRACKET)
    {
        assert!(
            (h / hm - f).abs() < 5e-3,
            "{h} s is {} h_max, not {f}",
            h / hm
        );
    }
    let (cells, records) = sweep(&scenario);
    assert_eq!(cells.len(), 8);
    for c in &cells {
        let arrived = records
            .iter()
            .filter(|r| r.cell == c.index && r.arrived())
            .count();
        if c.period <= CORRIDOR_ALL_ARRIVE {
            assert_eq!(arrived, 50, "h = {}", c.period);
        } else if c.period <= CORRIDOR_SOME_FAIL {
            assert!(arrived < 50, "h = {}: {arrived} of 50 arrive", c.period);
        } else {
            assert_eq!(arrived, CORRIDOR_ARRIVED_AT_0_65, "h = {}", c.period);
        }
    }
}

/// Checks proofs/robustness.md §8: on the ideal plant (no noise, no latency, factors 1) the
/// deviation from every leg of the corridor stays within the corrected eq. (27) bound
/// V|α(0)|/k + ε_{i−1} (proofs/ERRATA.md §E5), with α(0) and V measured on the true trajectory,
/// at h = 1, 10, 50, 100 and 200 ms, 40 drawn starts each; the largest ratio measured is 0.80.
#[test]
fn deviation_is_within_eq_27_on_the_ideal_plant() {
    let scenario = corridor(
        "[arrival]\ndistance = 0.001\nheading = 0.001\n\
         [robustness]\nruns = 40\nseed = 27\nperiod = [0.001, 0.01, 0.05, 0.1, 0.2]\n\
         start = { distribution = \"box\", spread = [0.02, 0.02, 0.1] }\n",
    );
    let (_, records) = sweep(&scenario);
    let worst = records
        .iter()
        .map(|r| r.eq27_ratio.expect("legs"))
        .fold(0.0, f64::max);
    assert!(worst <= 1.0, "deviation / bound = {worst}");
    assert!(worst > 0.3, "the bound is exercised: {worst}");
}

/// Checks proofs/robustness.md §8: the bound is not claimed off the ideal plant: an actuator
/// mismatch (s_v, s_ω ∈ {0.9, 1.1}) breaks α̇ = −kα, on which it rests, and the corridor at 1 kHz
/// then deviates beyond it in some run (measured up to 1.42 times).
#[test]
fn eq_27_bound_fails_under_actuator_mismatch() {
    let scenario = corridor(
        "[arrival]\ndistance = 0.001\nheading = 0.001\n\
         [robustness]\nruns = 40\nseed = 27\nperiod = [0.001]\n\
         s_v = [0.9, 1.1]\ns_omega = [0.9, 1.1]\n\
         start = { distribution = \"box\", spread = [0.02, 0.02, 0.1] }\n",
    );
    let (_, records) = sweep(&scenario);
    let worst = records
        .iter()
        .map(|r| r.eq27_ratio.expect("legs"))
        .fold(0.0, f64::max);
    assert!(worst > 1.0, "deviation / bound = {worst}");
}

/// Checks proofs/robustness.md §2: the `[robustness]` table: lists, ranges (linear, log, the
/// latency's integers), defaults from the scenario, and errors that name the field.
#[test]
fn robustness_table_parses_and_names_bad_fields() {
    let ok = corridor(
        "[robustness]\nruns = 3\nperiod = { from = 0.001, to = 0.1, steps = 3, scale = \"log\" }\n\
         latency = { from = 1, to = 3 }\ns_v = { from = 0.9, to = 1.1, steps = 3 }\n",
    );
    let sw = ok.robustness().expect("sweep");
    assert_eq!(sw.latency, vec![1, 2, 3]);
    assert_eq!(sw.period.len(), 3);
    assert!((sw.period[1] - 0.01).abs() < 1e-15 && sw.period[2] == 0.1);
    assert_eq!(sw.s_v, vec![0.9, 1.0, 1.1]);
    assert_eq!(sw.s_omega, vec![1.0]);
    assert_eq!(sw.noise, vec![[0.0, 0.0]]);
    assert_eq!(sw.cells(), 27);
    assert_eq!(
        sw.heatmap,
        [
            sordalen::sweep::Axis::Period,
            sordalen::sweep::Axis::Latency
        ]
    );
    let text = fs::read_to_string(FsPath::new(ROOT).join("scenarios/robustness_corridor.toml"))
        .expect("shipped");
    for (bad, field) in [
        ("runs = 200", "robustness.runs"),
        (
            "period = [0.001, 0.01, 0.05, 0.1, 0.2]",
            "robustness.period[2]",
        ),
        (
            "noise = [[0.0, 0.0], [0.001, 0.001], [0.01, 0.01]]",
            "robustness.noise[1].heading",
        ),
        ("latency = { from = 0, to = 2 }", "robustness.latency.to"),
        ("s_v = [0.9, 1.0, 1.1]", "robustness.s_v[1]"),
        ("heatmap = [\"period\", \"noise\"]", "robustness.heatmap"),
        ("seed = 1993", "robustness.sede"),
    ] {
        let replacement = match field {
            "robustness.runs" => "runs = 0",
            "robustness.period[2]" => "period = [0.001, 1.0]",
            "robustness.noise[1].heading" => "noise = [[0.0, -1.0]]",
            "robustness.latency.to" => "latency = { from = 0, to = 65 }",
            "robustness.s_v[1]" => "s_v = [0.0]",
            "robustness.heatmap" => "heatmap = [\"period\", \"period\"]",
            _ => "sede = 1993",
        };
        let e = Scenario::from_toml(&text.replace(bad, replacement))
            .expect_err(field)
            .to_string();
        assert!(e.starts_with(&format!("{field}: ")), "{e}");
    }
}

/// Checks proofs/robustness.md §2: a count out of its range names its own limit: `runs` from 1
/// to `MAX_RUNS_PER_CELL`, a range's `steps` from 1 to `MAX_RANGE_STEPS` (the steps had said the
/// runs' limit).
#[test]
fn a_count_out_of_range_names_its_own_limit() {
    let text = fs::read_to_string(FsPath::new(ROOT).join("scenarios/robustness_corridor.toml"))
        .expect("shipped");
    let steps = sordalen::sweep::MAX_RANGE_STEPS + 1;
    for (bad, words) in [
        (
            format!("period = {{ from = 0.001, to = 0.1, steps = {steps} }}"),
            format!("an integer from 1 to {}", sordalen::sweep::MAX_RANGE_STEPS),
        ),
        (
            format!("runs = {}", sordalen::sweep::MAX_RUNS_PER_CELL + 1),
            format!(
                "an integer from 1 to {}",
                sordalen::sweep::MAX_RUNS_PER_CELL
            ),
        ),
    ] {
        let line = if bad.starts_with("runs") {
            "runs = 200"
        } else {
            "period = [0.001, 0.01, 0.05, 0.1, 0.2]"
        };
        assert!(text.contains(line), "the shipped sweep has `{line}`");
        let e = Scenario::from_toml(&text.replace(line, &bad))
            .expect_err(&bad)
            .to_string();
        assert!(e.ends_with(&format!("({words})")), "{e}");
    }
}

/// Checks proofs/robustness.md §5: robustness.svg is one SVG document with the success rate of
/// every pair of the heat map's axes written in its square, the proved h_max marked when the
/// period is an axis, and the two distribution panels.
#[test]
fn figure_labels_every_map_square_and_marks_h_max() {
    let scenario = small_sweep();
    let sw = scenario.robustness().expect("sweep");
    let study = Study::new(&scenario.sweep_plan(), sw);
    let cells = Axes::of(sw).cells();
    let records = robustness::run_sweep(&study, &cells, sw.runs, sw.seed, None, &|| {});
    let header = robustness::Header::new("small.toml", &scenario.sweep_plan(), sw);
    let report = robustness::Report::new(header, None, &records);
    let svg = robustness::figure::svg(&report).expect("drawn");
    let doc = roxmltree::Document::parse(&svg).expect("valid XML");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_owned())
        .collect();
    // period × noise: 2 × 2 squares, each labelled with its rate.
    let rates = texts.iter().filter(|t| t.ends_with(" %")).count();
    assert_eq!(rates, 4, "{texts:?}");
    assert!(
        texts.iter().any(|t| t.starts_with("h_max = 72.1 ms")),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t.starts_with("final distance")));
    assert!(texts.iter().any(|t| t.starts_with("arrival time")));
}

/// One sample of the lagged actuators from u_a(0) = `u0` towards the held `uc` over `h`, by the
/// sweep's step: the arc of the mean of u_a over the sample.
fn mean_arc_step(q: Pose<f64>, u0: (f64, f64), uc: (f64, f64), tau: f64, h: f64) -> Pose<f64> {
    let (_, mean) = robustness::lag_factors(tau, h);
    let u = sordalen::Command {
        v: uc.0 + (u0.0 - uc.0) * mean,
        omega: uc.1 + (u0.1 - uc.1) * mean,
    };
    q.advance(u, h)
}

/// The same sample by 2¹⁶ substeps, each the arc of its own exact mean: the exact solution to
/// O(h²/2¹⁶).
fn fine_step(q: Pose<f64>, u0: (f64, f64), uc: (f64, f64), tau: f64, h: f64) -> Pose<f64> {
    let n = 1 << 16;
    let dt = h / n as f64;
    let mut q = q;
    let mut u = u0;
    let (decay, _) = robustness::lag_factors(tau, dt);
    for _ in 0..n {
        q = mean_arc_step(q, u, uc, tau, dt);
        u = (uc.0 + (u.0 - uc.0) * decay, uc.1 + (u.1 - uc.1) * decay);
    }
    q
}

/// Checks proofs/robustness.md §1: the lag's step between samples is exact in θ (to the rounding
/// of the reference) and its position error against the exact solution is below
/// [`LAG_POSITION_RTOL`]·(V|Δω| + W|Δv|)·h², V and W the largest |v| and |ω| of the sample, over
/// the cases below (τ from h/10 to 10h, |v| ≤ 1 m/s, |ω| ≤ 3 rad/s, h = 1 ms to 0.2 s).
#[test]
fn lag_step_is_exact_in_heading_with_a_second_order_position_error() {
    let mut worst = 0.0_f64;
    for &h in &[1e-3, 1e-2, 0.2] {
        for &tau in &[0.1 * h, h, 10.0 * h] {
            for &(u0, uc) in &[
                ((0.0, 0.0), (0.5, 2.0)),
                ((1.0, -3.0), (-0.5, 3.0)),
                ((0.3, 1.0), (0.3, -1.0)),
                ((-1.0, 0.5), (1.0, 0.5)),
            ] {
                let q = Pose::new(0.3, -0.2, 0.7);
                let a = mean_arc_step(q, u0, uc, tau, h);
                let b = fine_step(q, u0, uc, tau, h);
                assert!(
                    (a.theta - b.theta).abs() <= FINE_THETA_TOL,
                    "θ: {a:?} vs {b:?}"
                );
                let v = f64::max(u0.0.abs(), uc.0.abs());
                let w = f64::max(u0.1.abs(), uc.1.abs());
                let scale = (v * (uc.1 - u0.1).abs() + w * (uc.0 - u0.0).abs()) * h * h;
                let err = (a.x - b.x).hypot(a.y - b.y);
                worst = worst.max(err / scale);
                assert!(
                    err <= LAG_POSITION_RTOL * scale,
                    "h = {h}, τ = {tau}: {err:e}"
                );
            }
        }
    }
    assert!(worst > 0.0);
}

/// The rounding of the reference's heading: 2¹⁶ additions to |θ| < 4, each rounded by ε/2·4.
const FINE_THETA_TOL: f64 = 65536.0 * 2.0 * f64::EPSILON;

/// The position error of the lag's step over (V|Δω| + W|Δv|)h²: measured up to 0.052 over the 36
/// cases of the test; twice that.
const LAG_POSITION_RTOL: f64 = 0.1;

/// Checks proofs/robustness.md §9: the shipped sweeps are valid scenario files whose own runs
/// arrive (`sordalen simulate` on them), with the grids the proofs describe: the corridor's 405
/// cells of 200 runs (5 periods, 3 noise levels, latencies 0–2, s_v and s_ω at 0.9, 1.0 and 1.1),
/// and the point law's 8 periods from h_max/2 to 4h_max.
#[test]
fn shipped_sweeps_are_the_described_grids() {
    let load = |name: &str| {
        let text =
            fs::read_to_string(FsPath::new(ROOT).join("scenarios").join(name)).expect("shipped");
        Scenario::from_toml(&text).expect("valid")
    };
    let corridor = load("robustness_corridor.toml");
    assert!(corridor.run().expect("runs").arrival_time.is_some());
    let sw = corridor.robustness().expect("sweep");
    assert_eq!(sw.period, vec![0.001, 0.01, 0.05, 0.1, 0.2]);
    assert_eq!(sw.noise, vec![[0.0, 0.0], [0.001, 0.001], [0.01, 0.01]]);
    assert_eq!(sw.latency, vec![0, 1, 2]);
    assert_eq!(sw.s_v, vec![0.9, 1.0, 1.1]);
    assert_eq!(sw.s_omega, vec![0.9, 1.0, 1.1]);
    assert_eq!((sw.cells(), sw.runs), (405, 200));
    let point = load("robustness_point.toml");
    assert!(point.is_point() && point.run().expect("runs").arrival_time.is_some());
    let sw = point.robustness().expect("sweep");
    let hm = point.gains().h_max();
    let factors: Vec<f64> = sw.period.iter().map(|h| h / hm).collect();
    assert!(
        (factors[0] - 0.5).abs() < 1e-3 && (factors[7] - 4.0).abs() < 1e-3,
        "{factors:?}"
    );
}

/// The point law's approach along its reference's x axis from x_0 < 0 heading at it (θ_e = 0,
/// y_e = 0: b1 = 1, ω = 0, v = −γx): [`modelled_loop`] on x with the gain γ and the factor s_v.
/// Returns the sample of arrival and the final x.
fn approach(
    x0: f64,
    gamma: f64,
    h: f64,
    steps: usize,
    imp: &Imperfections,
    r: f64,
) -> (Option<usize>, f64) {
    modelled_loop(x0, gamma, imp.s_v, h, steps, imp, r, |a, b| a + b)
}

/// Checks proofs/robustness.md §1: latency, the speed factor and the lag act on v as modelled: a
/// point-law run from 1 m behind its reference on its axis is the linear loop x_{j+1} =
/// x_j + h·s_v·v̄_j, and its arrival sample and final distance are those of the recursion
/// written out in the test, for d ∈ {0, 2}, s_v ∈ {0.8, 1.2} and τ_a ∈ {0, 40 ms} at h = 10 ms,
/// γ = 1.
#[test]
fn approach_follows_the_plant_model() {
    let (gamma, h, r, duration) = (1.0, 0.01, 1e-3, 30.0);
    let scenario = point(
        gamma,
        2.0,
        [-1.0, 0.0, 0.0],
        duration,
        h,
        &format!(
            "[arrival]\ndistance = {r:?}\nheading = 1e-3\n\
             [robustness]\nruns = 1\nlatency = [0, 2]\ns_v = [0.8, 1.2]\ntau_a = [0.0, 0.04]\n"
        ),
    );
    let (cells, records) = sweep(&scenario);
    let steps = (duration / h).ceil() as usize;
    for r_ in &records {
        let imp = cells[r_.cell].imperfections;
        let (arrived, x) = approach(-1.0, gamma, h, steps, &imp, r);
        assert_eq!(r_.arrival_time, arrived.map(|j| j as f64 * h), "{imp:?}");
        assert!(arrived.is_some(), "{imp:?}: these cases are stable");
        assert!(
            (r_.final_distance - x.abs()).abs() <= ALIGNMENT_TOL,
            "{imp:?}: {} vs {x}",
            r_.final_distance
        );
        assert_eq!(r_.final_heading_error, 0.0);
    }
}
