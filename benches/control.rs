//! Criterion benches of the control step and the simulator, one group per layer.
//!
//! Inputs are drawn once from a fixed-seed generator over the states a cart meets in practice
//! (positions in a 20 m box, any heading; poses along the paper's corridor run) and cycled through,
//! with `black_box` on every input. `floor/atan2_sin_cos` measures the arithmetic the step cannot
//! avoid, in the same binary.

mod common;

use std::hint::black_box;

use common::{N_STATES, START, corridor, corridor_snapshots, states, uniform};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use sordalen::sequencer::Config;
use sordalen::sim::{self, Mode, Settings};
use sordalen::{ErrorPose, Gains, Path, PointLaw, Pose, Sequencer, circle, literal};

fn floor(c: &mut Criterion) {
    let inputs = states(N_STATES);
    let mut g = c.benchmark_group("floor");
    let mut i = 0;
    g.bench_function("atan2_sin_cos", |b| {
        b.iter(|| {
            i = (i + 1) & (inputs.len() - 1);
            let q = black_box(&inputs[i]);
            let phi = q.y.atan2(q.x);
            let (s, c) = q.theta.sin_cos();
            phi + s + c
        })
    });
    g.finish();
}

fn circle_eval(c: &mut Criterion) {
    let inputs: Vec<ErrorPose<f64>> = states(N_STATES)
        .iter()
        .map(|q| ErrorPose::new(q.x, q.y, q.theta))
        .collect();
    let mut g = c.benchmark_group("circle");
    let mut i = 0;
    g.bench_function("eval", |b| {
        b.iter(|| {
            i = (i + 1) & (inputs.len() - 1);
            circle::eval(black_box(&inputs[i]))
        })
    });
    g.finish();
}

fn law(c: &mut Criterion) {
    let inputs = states(N_STATES);
    let gains = Gains::new(1.35, 4.60).expect("valid gains");
    let reference = Pose::new(0.0, 0.0, 0.0);
    let law = PointLaw::new(gains, reference);
    let mut g = c.benchmark_group("law");
    let mut i = 0;
    g.bench_function("point_step", |b| {
        b.iter(|| {
            i = (i + 1) & (inputs.len() - 1);
            black_box(&law).command(black_box(&inputs[i]))
        })
    });
    g.bench_function("literal_point_step", |b| {
        b.iter(|| {
            i = (i + 1) & (inputs.len() - 1);
            literal::point_law(1.35, 4.60, black_box(&inputs[i]), black_box(&reference)).5
        })
    });
    g.finish();
}

fn sequencer_step(c: &mut Criterion) {
    let (legs, goal, gains) = corridor();
    let snaps = corridor_snapshots(&legs, goal, &gains);
    let mut g = c.benchmark_group("sequencer");
    let mut i = 0;
    g.bench_function("step", |b| {
        b.iter(|| {
            i = (i + 1) & (snaps.len() - 1);
            let (mut s, t, q) = snaps[i];
            black_box(&mut s).step(black_box(t), black_box(&q))
        })
    });
    g.finish();
}

fn simulation(c: &mut Criterion) {
    let (legs, goal, gains) = corridor();
    let path = Path::new(&legs, goal, gains).expect("valid corridor");
    let seq = Sequencer::new(path, Config::default()).expect("valid config");
    let mut g = c.benchmark_group("sim");
    g.sample_size(30);
    for (name, mode) in [
        ("corridor_sampled_1khz", Mode::Sampled { period: 1e-3 }),
        ("corridor_continuous", Mode::Continuous { step: 1e-3 }),
    ] {
        let settings = Settings {
            duration: 30.0,
            mode,
            noise: None,
        };
        g.bench_function(name, |b| {
            b.iter(|| sim::run_path(black_box(seq), black_box(START), &settings))
        });
    }
    g.finish();
}

fn monte_carlo(c: &mut Criterion) {
    const RUNS: usize = 64;
    let (legs, goal, gains) = corridor();
    let path = Path::new(&legs, goal, gains).expect("valid corridor");
    let seq = Sequencer::new(path, Config::default()).expect("valid config");
    let mut next = uniform(0xC0FF_EE00_0000_0001);
    let starts: Vec<Pose<f64>> = (0..RUNS)
        .map(|_| Pose::new(0.8 + 0.2 * next(), 0.8 + 0.2 * next(), 3.0 * next() - 1.5))
        .collect();
    let settings = Settings {
        duration: 30.0,
        mode: Mode::Sampled { period: 1e-3 },
        noise: None,
    };
    let mut g = c.benchmark_group("monte_carlo");
    g.sample_size(10);
    g.bench_function("corridor_64_runs_sampled_1khz", |b| {
        b.iter_batched(
            || starts.clone(),
            |starts| {
                starts
                    .par_iter()
                    .map(|s| sim::run_path(seq, *s, &settings).map(|o| o.final_pose()))
                    .collect::<Vec<_>>()
            },
            BatchSize::SmallInput,
        )
    });
    #[cfg(feature = "robustness")]
    g.bench_function("robustness_corridor_64_runs_sampled_1khz", |b| {
        use sordalen::robustness::{self, Axes, Study};
        use sordalen::scenario::Scenario;
        // The corridor of the paper at 1 kHz for 30 s, the ideal plant, the default arrival
        // tolerances and starts drawn in the box of the group's other bench (x, y in [0.8, 1.0],
        // θ in [−1.5, 1.5]): the robustness loop, which records only the statistics of a run.
        let text = include_str!("../scenarios/corridor.toml")
            .replace("pose = [0.9, 0.9, 0.5]", "pose = [0.9, 0.9, 0.0]")
            .replace("duration = 40.0", "duration = 30.0")
            .replace("mode = \"continuous\"", "mode = \"sampled\"")
            + "[robustness]\nruns = 64\nstart = { distribution = \"box\", spread = [0.1, 0.1, 1.5] }\n";
        let scenario = Scenario::from_toml(&text).expect("valid scenario");
        let sweep = scenario.robustness().expect("a sweep").clone();
        let plan = scenario.sweep_plan();
        let study = Study::new(&plan, &sweep);
        let cells = Axes::of(&sweep).cells();
        b.iter(|| {
            robustness::run_sweep(
                &study,
                black_box(&cells),
                RUNS,
                black_box(7),
                None,
                &|| {},
            )
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    floor,
    circle_eval,
    law,
    sequencer_step,
    simulation,
    monte_carlo
);
criterion_main!(benches);
