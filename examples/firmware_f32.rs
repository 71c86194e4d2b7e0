//! The f32 core as firmware calls it: the controller owns its path in a fixed-size array (no
//! allocator, no borrow, no lifetime), the sequencer is built once, and a fixed-rate control
//! interrupt calls `step` with the measured pose. Nothing here allocates (`Sequencer::step` never does: tests/alloc.rs), and the same code builds for
//! `no_std` with `--no-default-features --features libm`.
//!
//! Run with `cargo run --example firmware_f32`.

use sordalen::path::PathBase;
use sordalen::sequencer::Config;
use sordalen::sequencer::SequencerBase;
use sordalen::{Gains, Pose, Waypoint};

/// The control rate [Hz] of the interrupt.
const RATE: f32 = 200.0;

/// The path, fixed at build time: p_1, p_2 (the goal is separate).
const WAYPOINTS: [Waypoint<f32>; 2] = [
    Waypoint {
        pose: Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        },
        v: 0.0,
        eps: 5e-3,
        dwell: 0.0,
    },
    Waypoint {
        pose: Pose {
            x: 1.0,
            y: 0.0,
            theta: 0.0,
        },
        v: 0.3,
        eps: 1e-2,
        dwell: 0.0,
    },
];

/// The state the firmware keeps between interrupts: the sequencer and, inside it, its path.
struct Controller {
    seq: SequencerBase<[Waypoint<f32>; 2], f32>,
}

/// The control interrupt: one sample in, one command out, in constant time.
fn on_tick(c: &mut Controller, tick: u32, measured: &Pose<f32>) -> (f32, f32) {
    let step = c.seq.step(tick as f32 / RATE, measured);
    (step.command.v, step.command.omega)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gains = Gains::new(2.0_f32, 2.0)?;
    let goal = Pose::new(2.0_f32, 0.5, 0.0);
    let path = PathBase::new(WAYPOINTS, goal, gains)?;
    // f32 resolves about 1e-3 m here; the defaults (√ε of f32) would be below the float grid.
    let config = Config {
        arrival_distance: 1e-3,
        arrival_heading: 1e-3,
        ..Config::default()
    };
    let mut c = Controller {
        seq: SequencerBase::new(path, config)?,
    };
    // The plant, simulated in f32 as the firmware's own odometry would integrate it.
    let mut q = Pose::new(-0.05_f32, 0.02, 0.1);
    let mut tick = 0_u32;
    while !c.seq.arrived() {
        let (v, omega) = on_tick(&mut c, tick, &q);
        q = q.advance(sordalen::Command { v, omega }, 1.0 / RATE);
        tick += 1;
        if tick > 60 * RATE as u32 {
            return Err("no arrival in 60 s".into());
        }
    }
    let e = sordalen::error_frame(&q, &goal);
    println!(
        "arrived after {tick} ticks ({:.2} s) at {:.1e} m, {:.1e} rad from the goal",
        tick as f32 / RATE,
        e.x_e.hypot(e.y_e),
        e.theta_e.abs()
    );
    Ok(())
}
