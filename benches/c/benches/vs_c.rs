//! The control step against its yardsticks, in one binary over the same inputs: the crate's
//! point step (`law/point_step`) and sequencer step (`sequencer/step`: a copy of a corridor
//! snapshot, then its step; `sequencer/loop`: one sequencer stepped through the same poses in
//! order, as a robot's loop steps it; `sequencer/copy`: the copy alone), the minimal C
//! transcription of the point law (`c/point_step`, `point_step.c` at -O2), and the floor of one
//! `atan2` and one `sin_cos` (`floor/atan2_sin_cos`).
//!
//! Criterion measures each in turn. Under `cargo bench` a second pass then measures them
//! interleaved, round by round (each round times a sweep of every kernel over its inputs, in an
//! order that rotates); it prints each kernel's median time and the medians of its per-round
//! ratios to C and to the floor, so that a change of the machine's speed between rounds does not
//! enter the ratios. Without a C compiler the C kernel is skipped with a note, and the ratios are
//! to the floor only.

#[path = "../../common/mod.rs"]
mod common;

use std::hint::black_box;
use std::time::Instant;

use common::{N_STATES, corridor, corridor_snapshots, states};
use criterion::Criterion;
use sordalen::{Gains, PointLaw, Pose};

/// γ and k of the point benches (the paper's Fig. 4).
const GAMMA: f64 = 1.35;
const K: f64 = 4.60;

/// Rounds of the interleaved pass; its medians are over these.
const ROUNDS: usize = 1001;

/// One kernel: its criterion id and one evaluation at input `i` (cycled modulo its inputs).
struct Kernel<'a> {
    id: &'static str,
    inputs: usize,
    run: Box<dyn FnMut(usize) -> f64 + 'a>,
}

fn main() {
    let poses = states(N_STATES);
    let reference = Pose::new(0.0, 0.0, 0.0);
    let law = PointLaw::new(Gains::new(GAMMA, K).expect("valid gains"), reference);
    let (legs, goal, gains) = corridor();
    let snaps = corridor_snapshots(&legs, goal, &gains);

    let mut kernels: Vec<Kernel<'_>> = vec![
        Kernel {
            id: "floor/atan2_sin_cos",
            inputs: poses.len(),
            run: Box::new(|i| {
                let q = black_box(&poses[i]);
                let phi = q.y.atan2(q.x);
                let (s, c) = q.theta.sin_cos();
                phi + s + c
            }),
        },
        Kernel {
            id: "law/point_step",
            inputs: poses.len(),
            run: Box::new(|i| {
                let u = black_box(&law).command(black_box(&poses[i]));
                u.v + u.omega
            }),
        },
        Kernel {
            id: "sequencer/step",
            inputs: snaps.len(),
            run: Box::new(|i| {
                let (mut s, t, q) = snaps[i];
                let u = black_box(&mut s).step(black_box(t), black_box(&q)).command;
                u.v + u.omega
            }),
        },
        // The sequencer as a robot's loop steps it: in order through the snapshots' poses, from
        // the first snapshot's state, which each sweep starts again from (one copy per sweep).
        Kernel {
            id: "sequencer/loop",
            inputs: snaps.len(),
            run: Box::new({
                let snaps = &snaps;
                let mut s = snaps[0].0;
                move |i| {
                    if i == 0 {
                        s = snaps[0].0;
                    }
                    let (_, t, q) = snaps[i];
                    let u = black_box(&mut s).step(black_box(t), black_box(&q)).command;
                    u.v + u.omega
                }
            }),
        },
        // What `sequencer/step` spends before each step: the copy of its snapshot.
        Kernel {
            id: "sequencer/copy",
            inputs: snaps.len(),
            run: Box::new(|i| {
                let (s, t, _) = snaps[i];
                let s = black_box(s);
                t + s.clock(t)
            }),
        },
    ];
    #[cfg(not(no_c_point_step))]
    {
        let frame = sordalen_bench_c::CFrame::new(reference.x, reference.y, reference.theta);
        let poses = &poses;
        kernels.push(Kernel {
            id: "c/point_step",
            inputs: poses.len(),
            run: Box::new(move |i| {
                let q = black_box(&poses[i]);
                let (v, omega) =
                    sordalen_bench_c::c_point_step(black_box(&frame), GAMMA, K, q.x, q.y, q.theta);
                v + omega
            }),
        });
    }
    #[cfg(no_c_point_step)]
    println!("c/point_step: skipped, point_step.c was not compiled when this bench was built");

    let mut c = Criterion::default().configure_from_args();
    for kernel in &mut kernels {
        let (group, name) = kernel.id.split_once('/').expect("group/name");
        let mut g = c.benchmark_group(group);
        let (mask, run) = (kernel.inputs - 1, &mut kernel.run);
        assert!(kernel.inputs.is_power_of_two(), "inputs cycled by a mask");
        let mut i = 0;
        g.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) & mask;
                run(i)
            })
        });
        g.finish();
    }
    c.final_summary();

    // `cargo bench` passes --bench; `cargo test --benches` runs the criterion part once, quickly.
    if std::env::args().any(|a| a == "--bench") {
        interleaved(&mut kernels);
        // What the sequencer bench measures: the phases of its snapshots.
        let mut phases: Vec<(String, usize)> = Vec::new();
        for (s, t, q) in &snaps {
            let name = format!("{:?}", s.clone().step(*t, q).phase);
            match phases.iter_mut().find(|(p, _)| *p == name) {
                Some((_, n)) => *n += 1,
                None => phases.push((name, 1)),
            }
        }
        let list: Vec<String> = phases.iter().map(|(p, n)| format!("{p} {n}")).collect();
        println!("sequencer/step snapshots by phase: {}", list.join(", "));
    }
}

/// The interleaved pass: per kernel, the median over [`ROUNDS`] of the mean time per evaluation
/// of a sweep over its inputs, and the medians of its per-round ratios to the C step (or, without
/// it, to the floor) and to the floor.
fn interleaved(kernels: &mut [Kernel<'_>]) {
    let mut times = vec![Vec::with_capacity(ROUNDS); kernels.len()];
    for round in 0..ROUNDS + 1 {
        for j in 0..kernels.len() {
            let j = (j + round) % kernels.len();
            let kernel = &mut kernels[j];
            let start = Instant::now();
            let mut acc = 0.0;
            for i in 0..kernel.inputs {
                acc += (kernel.run)(i);
            }
            black_box(acc);
            // The first round warms the caches and the branch predictors.
            if round > 0 {
                times[j].push(start.elapsed().as_secs_f64() * 1e9 / kernel.inputs as f64);
            }
        }
    }
    let medians: Vec<f64> = times
        .iter_mut()
        .map(|t| {
            t.sort_by(f64::total_cmp);
            t[t.len() / 2]
        })
        .collect();
    let position = |id: &str| kernels.iter().position(|k| k.id == id);
    let floor = position("floor/atan2_sin_cos").expect("the floor kernel");
    let base = position("c/point_step").unwrap_or(floor);
    // The ratio of each kernel to a yardstick within each round, and the median of those: the
    // two were timed within a millisecond of each other, so a change of machine load between
    // rounds cancels out of the ratio.
    let paired = |j: usize, to: usize| {
        let mut r: Vec<f64> = times[j]
            .iter()
            .zip(&times[to])
            .map(|(a, b)| a / b)
            .collect();
        r.sort_by(f64::total_cmp);
        r[r.len() / 2]
    };
    println!();
    println!(
        "interleaved, {ROUNDS} rounds: median time (ns per evaluation) and median of the \
         per-round ratios to {}:",
        kernels[base].id
    );
    println!(
        "{:<22} {:>9} {:>10} {:>10}",
        "kernel", "median", "/ base", "/ floor"
    );
    for (j, (kernel, m)) in kernels.iter().zip(&medians).enumerate() {
        println!(
            "{:<22} {:>9.1} {:>9.3}× {:>9.3}×",
            kernel.id,
            m,
            paired(j, base),
            paired(j, floor)
        );
    }
}
