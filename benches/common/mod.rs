//! The inputs of the benches, shared by `benches/control.rs` and `benches/c/benches/vs_c.rs`:
//! a fixed-seed generator over the states a cart meets in practice (positions in a 20 m box, any
//! heading) and the paper's corridor.

#![allow(dead_code)] // each bench uses a part

use core::f64::consts::FRAC_PI_2;
use sordalen::sequencer::Config;
use sordalen::{Gains, Path, Pose, Sequencer, Waypoint};

/// Deterministic uniform numbers in [0, 1): a 64-bit LCG (Knuth's MMIX constants).
pub fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` poses in the 20 m box with any heading, the same sequence for every `n`.
pub fn states(n: usize) -> Vec<Pose<f64>> {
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
pub fn corridor() -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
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

/// The start of the corridor runs.
pub const START: Pose<f64> = Pose {
    x: 0.9,
    y: 0.9,
    theta: 0.5,
};

/// The number of poses the point benches cycle through ([`states`]): 4096 poses of
/// 24 bytes, 96 kB, which stay in the L2 cache.
pub const N_STATES: usize = 4096;

/// Snapshots `(sequencer, t, q)` of a corridor sequencer before every 32nd sample of a 1 kHz run
/// from [`START`] (1024 of its 32768 samples, 300 kB, so that they stay in cache as a robot's
/// single sequencer would).
pub fn corridor_snapshots<'a>(
    legs: &'a [Waypoint<f64>],
    goal: Pose<f64>,
    gains: &Gains<f64>,
) -> Vec<(Sequencer<'a, f64>, f64, Pose<f64>)> {
    let path = Path::new(legs, goal, *gains).expect("valid corridor");
    let mut seq = Sequencer::new(path, Config::default()).expect("valid config");
    let (h, mut q) = (1e-3, START);
    let mut snaps = Vec::new();
    for k in 0..(1 << 15) {
        let t = k as f64 * h;
        if k % 32 == 0 {
            snaps.push((seq, t, q));
        }
        q = q.advance(seq.step(t, &q).command, h);
    }
    snaps
}
