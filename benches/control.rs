//! Criterion benches of the control step and the simulator, one group per layer.
//!
//! Inputs are drawn once from a fixed-seed generator over the states a cart meets in practice
//! (positions in a 20 m box, any heading; poses along the paper's corridor run) and cycled through,
//! with `black_box` on every input. `floor/atan2_sin_cos` measures the arithmetic the step cannot
//! avoid, in the same binary.

use std::hint::black_box;

use core::f64::consts::FRAC_PI_2;
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rayon::prelude::*;
use sordalen::sequencer::Config;
use sordalen::sim::{self, Mode, Settings};
use sordalen::{ErrorPose, Gains, Path, PointLaw, Pose, Sequencer, Waypoint, circle, literal};

/// Deterministic uniform numbers in [0, 1): a 64-bit LCG (Knuth's MMIX constants).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Poses in the 20 m box with any heading.
fn states(n: usize) -> Vec<Pose<f64>> {
    let mut next = uniform(0x5EED_0000_0000_0001);
    (0..n)
        .map(|_| {
            let x = 20.0 * next() - 10.0;
            let y = 20.0 * next() - 10.0;
            let th = (2.0 * next() - 1.0) * core::f64::consts::PI;
            Pose::new(x, y, th)
        })
        .collect()
}

/// The corridor of the paper's Fig. 5 (Section III), gains γ = k = 2.
fn corridor() -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
    let w = |x, y, th, v, eps| Waypoint::new(Pose::new(x, y, th), v, eps);
    let legs = vec![
        w(1.0, 1.0, FRAC_PI_2, 0.0, 0.001),
        w(1.0, 2.0, FRAC_PI_2, 0.5, 0.01),
        w(2.0, 3.0, 0.0, 0.5, 0.01),
        w(4.0, 3.0, 0.0, 0.5, 0.01),
        w(5.0, 2.0, -FRAC_PI_2, 0.5, 0.01),
    ];
    let gains = Gains::new(2.0, 2.0).expect("valid gains");
    (legs, Pose::new(5.0, 1.0, -FRAC_PI_2), gains)
}

const START: Pose<f64> = Pose {
    x: 0.9,
    y: 0.9,
    theta: 0.5,
};

fn floor(c: &mut Criterion) {
    let inputs = states(1024);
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
    let inputs: Vec<ErrorPose<f64>> = states(1024)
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
    let inputs = states(1024);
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
    let path = Path::new(&legs, goal, &gains).expect("valid corridor");
    let mut seq = Sequencer::new(path, Config::default()).expect("valid config");
    // Snapshots of the sequencer before every 32nd sample of a 1 kHz corridor run (1024 of the
    // 32768 samples, 300 kB, so that they stay in cache as a robot's single sequencer would).
    let (h, mut q) = (1e-3, START);
    let mut snaps = Vec::new();
    for k in 0..(1 << 15) {
        let t = k as f64 * h;
        if k % 32 == 0 {
            snaps.push((seq, t, q));
        }
        q = q.advance(seq.step(t, &q).command, h);
    }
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
    let path = Path::new(&legs, goal, &gains).expect("valid corridor");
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
    let path = Path::new(&legs, goal, &gains).expect("valid corridor");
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
        let study = Study::new(&scenario, &sweep);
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
