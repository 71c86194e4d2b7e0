//! nalgebra interop (proofs/interop.md): Pose ↔ Isometry2 and Point2 + angle, Command ↔ Vector2,
//! and B(q_e) of eq. (11) as a Matrix2.
#![cfg(feature = "nalgebra")]

mod common;

use approx::assert_relative_eq;
use common::strategies::*;
use nalgebra::{Isometry2, Matrix2, Point2, Vector2};
use proptest::prelude::*;
use sordalen::{Command, ErrorPose, Pose, circle, error_frame, wrap_angle};

const EPS: f64 = f64::EPSILON;

/// Rounding of a rotation by nalgebra's unit complex number and back: cos θ and sin θ are each
/// within an ulp, and atan2 of them within a few ulps of θ (|θ| ≤ π): 8ε rad covers it, and
/// positions of the 20 m box moved through such a rotation round to 8ε·C, C ≤ 20 m.
const ROTATION_ROUNDING: f64 = 8.0 * EPS;

proptest! {
    /// Checks proofs/interop.md §1: Pose → Isometry2 → Pose keeps x and y bit for bit and θ
    /// wrapped to (−π, π] within [`ROTATION_ROUNDING`] plus [`ROTATION_ROUNDING`] per whole turn
    /// of θ beyond its representative (up to three), and `(Point2, θ)` ↔ `Pose` is exact.
    #[test]
    fn pose_isometry_round_trip_wraps_the_heading(q in pose_in_box(), turns in -3i32..=3) {
        let q = Pose::new(q.x, q.y, q.theta + f64::from(turns) * 2.0 * core::f64::consts::PI);
        let iso: Isometry2<f64> = q.into();
        let back: Pose<f64> = iso.into();
        prop_assert_eq!(back.x, q.x);
        prop_assert_eq!(back.y, q.y);
        prop_assert!(back.theta > -core::f64::consts::PI && back.theta <= core::f64::consts::PI);
        // 8ε, plus 8ε per whole turn added to the representative (the argument reduction).
        let tol = ROTATION_ROUNDING * (1.0 + f64::from(turns.unsigned_abs()));
        prop_assert!(wrap_angle(back.theta - q.theta).abs() <= tol,
            "θ off by {:e} > {tol:e} with {turns} turns", wrap_angle(back.theta - q.theta).abs());
        let (p, theta): (Point2<f64>, f64) = q.into();
        prop_assert_eq!(Pose::from((p, theta)), q);
        prop_assert_eq!(q.point(), Point2::new(q.x, q.y));
    }

    /// Checks proofs/interop.md §2: the isometry of a reference pose maps the error frame of
    /// eqs. (2)–(4) back to the world: q = iso_r · q_e, and q_e = iso_r⁻¹ · q, each coordinate
    /// within [`ROTATION_ROUNDING`]·C (C = 20 m) and the angle within 2·[`ROTATION_ROUNDING`].
    #[test]
    fn isometry_is_the_error_frame(q in pose_in_box(), q_r in pose_in_box()) {
        let iso_r = q_r.to_isometry();
        let q_e = error_frame(&q, &q_r);
        let local = iso_r.inverse() * Point2::new(q.x, q.y);
        // C = 20 m, the side of the box.
        let c = 2.0 * BOX_HALF_SIDE;
        prop_assert!((local.x - q_e.x_e).abs() <= ROTATION_ROUNDING * c);
        prop_assert!((local.y - q_e.y_e).abs() <= ROTATION_ROUNDING * c);
        let rel = iso_r.inverse() * q.to_isometry();
        prop_assert!(wrap_angle(rel.rotation.angle() - q_e.theta_e).abs() <= 2.0 * ROTATION_ROUNDING);
        let world = iso_r * Point2::new(q_e.x_e, q_e.y_e);
        prop_assert!((world.x - q.x).abs() <= ROTATION_ROUNDING * c);
        prop_assert!((world.y - q.y).abs() <= ROTATION_ROUNDING * c);
    }

    /// Checks proofs/interop.md §3: Command ↔ Vector2 is [v, ω]ᵀ, bit for bit both ways.
    #[test]
    fn command_vector_round_trip_is_exact(u in command()) {
        let w: Vector2<f64> = u.into();
        prop_assert_eq!(w, Vector2::new(u.v, u.omega));
        prop_assert_eq!(Command::from(w), u);
    }

    /// Checks proofs/interop.md §4: B(q_e)·u is (b1 v, b2 v + ω), the rate ż of eq. (11), and
    /// the matrix is [[b1, 0], [b2, 1]] exactly.
    #[test]
    fn b_matrix_gives_the_rate_of_z(q_e in moderate_error_pose(), u in command()) {
        let z = circle::eval(&q_e);
        let b = z.b_matrix();
        prop_assert_eq!(b, Matrix2::new(z.b1, 0.0, z.b2, 1.0));
        let rate = b * Vector2::from(u);
        prop_assert_eq!(rate.x, z.b1 * u.v);
        prop_assert_eq!(rate.y, z.b2 * u.v + u.omega);
    }
}

/// Checks proofs/interop.md §4: along a short motion of eq. (4) the change of z = (a, α) is
/// B(q_e)·u·h to first order (central difference, h = 1e-6 s).
#[test]
fn b_matrix_matches_a_central_difference() {
    let q_e = ErrorPose::new(-1.2, 0.4, 0.3);
    let u = Command {
        v: 0.7,
        omega: -0.4,
    };
    let h = 1e-6;
    let step = |s: f64| {
        let q = q_e.as_pose().advance(u, s);
        circle::eval(&ErrorPose::new(q.x, q.y, q.theta))
    };
    let (ahead, behind) = (step(h), step(-h));
    let rate = circle::eval(&q_e).b_matrix() * Vector2::from(u);
    assert_relative_eq!((ahead.a - behind.a) / (2.0 * h), rate.x, epsilon = 1e-8);
    assert_relative_eq!(
        (ahead.alpha - behind.alpha) / (2.0 * h),
        rate.y,
        epsilon = 1e-8
    );
}

/// Rounding of a rotation in f32, as [`ROTATION_ROUNDING`] in f64: 8 f32 ulps of 1.
const ROTATION_ROUNDING_F32: f32 = 8.0 * f32::EPSILON;

proptest! {
    /// Checks proofs/interop.md §1: in f32 too, Pose → Isometry2 → Pose keeps x and y bit for
    /// bit and θ wrapped to (−π, π] within [`ROTATION_ROUNDING_F32`] plus as much per whole turn
    /// (up to three), and `(Point2, θ)` ↔ `Pose` is exact.
    #[test]
    fn pose_isometry_round_trip_wraps_the_heading_in_f32(q in pose_in_box(), turns in -3i32..=3) {
        #[allow(clippy::cast_possible_truncation)]
        let q = Pose::new(
            q.x as f32,
            q.y as f32,
            q.theta as f32 + turns as f32 * 2.0 * core::f32::consts::PI,
        );
        let iso: Isometry2<f32> = q.into();
        let back: Pose<f32> = iso.into();
        prop_assert_eq!(back.x, q.x);
        prop_assert_eq!(back.y, q.y);
        prop_assert!(back.theta > -core::f32::consts::PI && back.theta <= core::f32::consts::PI);
        let tol = ROTATION_ROUNDING_F32 * (1.0 + turns.unsigned_abs() as f32);
        let err = wrap_angle(back.theta - q.theta).abs();
        prop_assert!(err <= tol, "θ off by {err:e} > {tol:e} with {turns} turns");
        let (p, theta): (Point2<f32>, f32) = q.into();
        prop_assert_eq!(Pose::from((p, theta)), q);
        prop_assert_eq!(q.point(), Point2::new(q.x, q.y));
    }

    /// Checks proofs/interop.md §2: in f32 too, q_e = iso_r⁻¹ · q and q = iso_r · q_e, each
    /// coordinate within [`ROTATION_ROUNDING_F32`]·C (C = 20 m) and the angle within
    /// 2·[`ROTATION_ROUNDING_F32`].
    #[test]
    fn isometry_is_the_error_frame_in_f32(q in pose_in_box(), q_r in pose_in_box()) {
        #[allow(clippy::cast_possible_truncation)]
        let f = |p: Pose<f64>| Pose::new(p.x as f32, p.y as f32, p.theta as f32);
        let (q, q_r) = (f(q), f(q_r));
        let iso_r = q_r.to_isometry();
        let q_e = error_frame(&q, &q_r);
        let local = iso_r.inverse() * Point2::new(q.x, q.y);
        #[allow(clippy::cast_possible_truncation)]
        let c = (2.0 * BOX_HALF_SIDE) as f32;
        prop_assert!((local.x - q_e.x_e).abs() <= ROTATION_ROUNDING_F32 * c);
        prop_assert!((local.y - q_e.y_e).abs() <= ROTATION_ROUNDING_F32 * c);
        let rel = iso_r.inverse() * q.to_isometry();
        prop_assert!(wrap_angle(rel.rotation.angle() - q_e.theta_e).abs() <= 2.0 * ROTATION_ROUNDING_F32);
        let world = iso_r * Point2::new(q_e.x_e, q_e.y_e);
        prop_assert!((world.x - q.x).abs() <= ROTATION_ROUNDING_F32 * c);
        prop_assert!((world.y - q.y).abs() <= ROTATION_ROUNDING_F32 * c);
    }

    /// Checks proofs/interop.md §3 and §4: in f32 too, Command ↔ Vector2 is [v, ω]ᵀ bit for bit,
    /// and `b_matrix` is [[b1, 0], [b2, 1]] with B(q_e)·u = (b1 v, b2 v + ω) exactly.
    #[test]
    fn command_vector_and_b_matrix_are_exact_in_f32(q_e in moderate_error_pose(), u in command()) {
        #[allow(clippy::cast_possible_truncation)]
        let (q_e, u) = (
            ErrorPose::new(q_e.x_e as f32, q_e.y_e as f32, q_e.theta_e as f32),
            Command { v: u.v as f32, omega: u.omega as f32 },
        );
        let w: Vector2<f32> = u.into();
        prop_assert_eq!(w, Vector2::new(u.v, u.omega));
        prop_assert_eq!(Command::from(w), u);
        let z = circle::eval(&q_e);
        let b = z.b_matrix();
        prop_assert_eq!(b, Matrix2::new(z.b1, 0.0, z.b2, 1.0));
        let rate = b * w;
        prop_assert_eq!(rate.x, z.b1 * u.v);
        prop_assert_eq!(rate.y, z.b2 * u.v + u.omega);
    }
}
