//! The point law in a user's own 50 Hz loop: drive to a reference pose, arrive, and keep running
//! after arrival to show that the command stays exactly zero (proofs/point-arrival.md).
//!
//! Run with `cargo run --example point_law_50hz`.

use sordalen::{Gains, PointLaw, Pose, error_frame};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gains = Gains::new(1.35, 4.60)?;
    let reference = Pose::new(2.0, 1.0, core::f64::consts::FRAC_PI_2);
    let law = PointLaw::new(gains, reference).with_arrival(1e-3, 1e-3)?;
    let h = 1.0 / 50.0; // 50 Hz
    let mut q = Pose::new(0.0, 0.0, 0.0);
    let mut arrived_at = None;
    for k in 0..50 * 60 {
        let u = law.command(&q);
        if u == Default::default() && arrived_at.is_none() {
            arrived_at = Some(k as f64 * h);
        }
        if arrived_at.is_some() {
            // After arrival the command is exactly zero at every sample.
            assert_eq!(
                (u.v, u.omega),
                (0.0, 0.0),
                "moved again at t = {}",
                k as f64 * h
            );
        }
        q = q.advance(u, h);
    }
    let t = arrived_at.ok_or("no arrival in 60 s")?;
    let e = error_frame(&q, &reference);
    println!(
        "arrived at t = {t:.2} s; after 60 s: distance {:.2e} m, heading error {:.2e} rad, command zero since arrival",
        e.x_e.hypot(e.y_e),
        e.theta_e.abs()
    );
    Ok(())
}
