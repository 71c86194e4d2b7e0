//! Criterion benches of the control step, one group per layer.
//!
//! Inputs are drawn once from a fixed-seed generator over the states a cart
//! meets in practice (positions in a 20 m box, any heading) and cycled through,
//! with `black_box` on every input.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sordalen::{ErrorPose, Gains, PointLaw, Pose, circle};

/// Deterministic inputs: a 64-bit LCG (Knuth's MMIX constants), no dependency.
fn states(n: usize) -> Vec<Pose<f64>> {
    let mut s: u64 = 0x5EED_0000_0000_0001;
    let mut next = move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let x = 20.0 * next() - 10.0;
            let y = 20.0 * next() - 10.0;
            let th = (2.0 * next() - 1.0) * core::f64::consts::PI;
            Pose::new(x, y, th)
        })
        .collect()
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
            i = (i + 1) % inputs.len();
            circle::eval(black_box(&inputs[i]))
        })
    });
    g.finish();
}

fn law_point_step(c: &mut Criterion) {
    let inputs = states(1024);
    let law = PointLaw::new(
        Gains::new(1.35, 4.60).expect("valid gains"),
        Pose::new(0.0, 0.0, 0.0),
    );
    let mut g = c.benchmark_group("law");
    let mut i = 0;
    g.bench_function("point_step", |b| {
        b.iter(|| {
            i = (i + 1) % inputs.len();
            black_box(&law).command(black_box(&inputs[i]))
        })
    });
    g.finish();
}

criterion_group!(benches, circle_eval, law_point_step);
criterion_main!(benches);
