//! Criterion bench of the dense-path fit (proofs/fit.md §11): fitting 1000 and 5000 poses, a
//! smooth curve sampled every 2 cm with ±2 mm of noise, at the default tolerance (1 cm), r_min =
//! 0.5 m, no headings; the whole of `Planner::fit` (the curve and the legs).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use sordalen::Gains;
use sordalen::route::{DensePose, Fit, Planner};

/// `n` poses every 2 cm along x ↦ 0.5 sin(0.35 x) (radius of curvature ≥ 16 m), with
/// deterministic noise of up to ±2 mm on each coordinate.
fn path(n: usize) -> Vec<DensePose> {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        0.002 * (2.0 * (state >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
    };
    let mut out = Vec::with_capacity(n);
    let (mut x, mut s) = (0.0f64, 0.0f64);
    out.push(DensePose::new(0.0, 0.0));
    while out.len() < n {
        let dx = 1e-4;
        let d = 0.175 * (0.35 * x).cos();
        s += dx * (1.0 + d * d).sqrt();
        x += dx;
        if s >= 0.02 {
            s = 0.0;
            out.push(DensePose::new(
                x + noise(),
                0.5 * (0.35 * x).sin() + noise(),
            ));
        }
    }
    out
}

fn fit(c: &mut Criterion) {
    let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0).unwrap()).unwrap();
    let settings = Fit::new();
    let mut g = c.benchmark_group("fit");
    for n in [1000, 5000] {
        let poses = path(n);
        let fitted = planner.fit(&poses, &settings).unwrap();
        eprintln!(
            "fit/{n}: {} pieces, {} waypoints, max deviation {:.4} m",
            fitted.report.pieces,
            fitted.route.waypoints().len(),
            fitted.report.max_deviation
        );
        g.bench_function(format!("{n}_poses"), |b| {
            b.iter(|| {
                planner
                    .fit(black_box(&poses), black_box(&settings))
                    .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, fit);
criterion_main!(benches);
