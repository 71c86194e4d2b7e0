//! Following a planned route: a Dubins route through three poses from `route::Planner`, driven by
//! the Section III sequencer in a 100 Hz loop (proofs/route.md).
//!
//! Run with `cargo run --example route`.

use sordalen::route::Planner;
use sordalen::sequencer::Config;
use sordalen::{Gains, Pose, Sequencer, error_frame};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0)?)?;
    let route = planner.dubins(&[
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(2.0, 1.0, core::f64::consts::FRAC_PI_2),
        Pose::new(0.0, 2.0, core::f64::consts::PI),
    ])?;
    let path = route.path()?;
    println!(
        "route: {:.2} m in {} segments, {} waypoints",
        route.length(),
        route.segments().len(),
        path.len()
    );
    let mut seq = Sequencer::new(path, route.gains(), Config::default())?;
    let h = 0.01; // 100 Hz
    let mut q = path.waypoints()[0].pose;
    let mut k = 0;
    while !seq.arrived() {
        let step = seq.step(k as f64 * h, &q);
        if let Some(why) = step.switch {
            println!(
                "t = {:6.2} s: towards p_{} ({why:?})",
                k as f64 * h,
                step.index
            );
        }
        q = q.advance(step.command, h);
        k += 1;
        if k > 100 * 120 {
            return Err("no arrival in 120 s".into());
        }
    }
    let e = error_frame(&q, &route.goal());
    println!(
        "arrived at t = {:.2} s, {:.1e} m and {:.1e} rad from the goal",
        k as f64 * h,
        e.x_e.hypot(e.y_e),
        e.theta_e.abs()
    );
    Ok(())
}
