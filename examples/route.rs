//! Following a planned route with actuator limits: a Dubins route through three poses from
//! `route::Planner`, driven by the Section III sequencer in a 100 Hz loop at |v| ≤ 0.3 m/s,
//! |ω| ≤ 0.8 rad/s and 1 m/s², 4 rad/s² (proofs/route.md, proofs/limits.md).
//!
//! Run with `cargo run --example route`.

use sordalen::route::Planner;
use sordalen::sequencer::Config;
use sordalen::{Gains, Limits, Pose, Sequencer, error_frame};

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
    let limits = Limits::none()
        .with_v_max(0.3)?
        .with_omega_max(0.8)?
        .with_accel_max(1.0)?
        .with_alpha_max(4.0)?;
    let mut seq = Sequencer::new(path, Config::default())?.with_limits(limits);
    let h = 0.01; // 100 Hz
    let mut q = path.waypoints()[0].pose;
    let mut k = 0;
    let (mut last, mut limited) = (sordalen::Command::<f64>::default(), 0);
    while !seq.arrived() {
        let step = seq.step(k as f64 * h, &q);
        let u = step.command;
        let within = u.v.abs() <= 0.3
            && u.omega.abs() <= 0.8
            && (u.v - last.v).abs() <= 1.0 * h * (1.0 + 1e-9)
            && (u.omega - last.omega).abs() <= 4.0 * h * (1.0 + 1e-9);
        if !within {
            return Err(format!(
                "a command outside the limits at t = {}: {u:?}",
                k as f64 * h
            )
            .into());
        }
        limited += usize::from(step.scale < 1.0);
        last = u;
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
        "arrived at t = {:.2} s, {:.1e} m and {:.1e} rad from the goal; a limit scaled {limited} of {k} commands",
        k as f64 * h,
        e.x_e.hypot(e.y_e),
        e.theta_e.abs()
    );
    Ok(())
}
