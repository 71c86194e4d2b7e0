//! The steps of the bench, one call site each, for counting instructions:
//!
//! ```text
//! cargo build --release -p sordalen-bench-c --example count
//! valgrind --tool=callgrind target/release/examples/count
//! callgrind_annotate --inclusive=yes callgrind.out.<pid> | grep count::
//! ```
//!
//! Each kernel runs once over the bench's inputs (4096 poses, 1024 sequencer snapshots) behind
//! `#[inline(never)]`, so that callgrind's inclusive count of the function divided by the inputs
//! is the cost of one step, and its self count less the calls into libm is the crate's own
//! arithmetic.

#[path = "../../common/mod.rs"]
mod common;

use std::hint::black_box;

use common::{N_STATES, corridor, corridor_snapshots, states};
use sordalen::{Command, Gains, PointLaw, Pose, Sequencer, sequencer::Step};

#[inline(never)]
fn floor(q: &Pose<f64>) -> f64 {
    let phi = q.y.atan2(q.x);
    let (s, c) = q.theta.sin_cos();
    phi + s + c
}

#[inline(never)]
fn point_step(law: &PointLaw<f64>, q: &Pose<f64>) -> Command<f64> {
    law.command(q)
}

#[inline(never)]
fn sequencer_step(s: &mut Sequencer<'_, f64>, t: f64, q: &Pose<f64>) -> Step<f64> {
    s.step(t, q)
}

#[cfg(not(no_c_point_step))]
#[inline(never)]
fn c_point_step(f: &sordalen_bench_c::CFrame, q: &Pose<f64>) -> (f64, f64) {
    sordalen_bench_c::c_point_step(f, 1.35, 4.60, q.x, q.y, q.theta)
}

fn main() {
    let poses = states(N_STATES);
    let reference = Pose::new(0.0, 0.0, 0.0);
    let law = PointLaw::new(Gains::new(1.35, 4.60).expect("valid gains"), reference);
    let (legs, goal, gains) = corridor();
    let snaps = corridor_snapshots(&legs, goal, &gains);
    let mut acc = 0.0;
    for q in &poses {
        acc += floor(black_box(q));
        let u = point_step(black_box(&law), black_box(q));
        acc += u.v + u.omega;
    }
    #[cfg(not(no_c_point_step))]
    {
        let frame = sordalen_bench_c::CFrame::new(0.0, 0.0, 0.0);
        for q in &poses {
            let (v, omega) = c_point_step(black_box(&frame), black_box(q));
            acc += v + omega;
        }
    }
    for (s, t, q) in &snaps {
        let mut s = *s;
        let u = sequencer_step(black_box(&mut s), black_box(*t), black_box(q)).command;
        acc += u.v + u.omega;
    }
    println!(
        "{} poses, {} snapshots, checksum {acc}",
        poses.len(),
        snaps.len()
    );
}
