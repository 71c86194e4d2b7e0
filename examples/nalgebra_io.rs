//! Reading poses from, and writing commands to, nalgebra types (feature `nalgebra`, on by
//! default; proofs/interop.md): the pose estimate arrives as an `Isometry2`, the command leaves
//! as a `Vector2` [v, ω].
//!
//! Run with `cargo run --example nalgebra_io`.

use nalgebra::{Isometry2, Vector2};
use sordalen::{Command, Gains, PointLaw, Pose};

/// A stand-in for the user's odometry: integrates the last command, and reports an isometry.
struct Odometry {
    pose: Isometry2<f64>,
}

impl Odometry {
    fn apply(&mut self, u: Vector2<f64>, h: f64) {
        let q = Pose::from(self.pose).advance(Command::from(u), h);
        self.pose = q.to_isometry();
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let reference = Isometry2::new(Vector2::new(1.0, -0.5), -0.3);
    let law = PointLaw::new(Gains::new(1.0, 3.0)?, Pose::from(reference));
    let mut odometry = Odometry {
        pose: Isometry2::identity(),
    };
    let h = 0.01;
    for _ in 0..100 * 30 {
        let u: Vector2<f64> = law.command(&Pose::from(odometry.pose)).into();
        odometry.apply(u, h);
    }
    let error = reference.inverse() * odometry.pose;
    println!(
        "after 30 s: translation error {:.1e} m, rotation error {:.1e} rad",
        error.translation.vector.norm(),
        error.rotation.angle().abs()
    );
    if error.translation.vector.norm() > 1e-6 || error.rotation.angle().abs() > 1e-6 {
        return Err("did not arrive".into());
    }
    Ok(())
}
