//! The error coordinates q_e = T(θ_r)(q − q_r) of eqs. (2)–(4).

use crate::pose::{Command, Pose, wrap_angle};
use crate::real::Real;

/// The configuration error q_e = [x_e, y_e, θ_e]ᵀ of eq. (2): the cart's pose
/// expressed in the frame of the reference q_r.
///
/// x_e \[m\] is along the reference heading, y_e \[m\] to its left, θ_e \[rad\] is
/// the heading relative to θ_r, in (−π, π] when built by [`error_frame`].
/// Proof: [`proofs::kinematics`](crate::proofs::kinematics) (the error frame, eq. (4)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorPose<T> {
    /// x_e \[m\].
    pub x_e: T,
    /// y_e \[m\].
    pub y_e: T,
    /// θ_e \[rad\].
    pub theta_e: T,
}

impl<T: Real> ErrorPose<T> {
    /// The error (x_e, y_e, θ_e) given directly.
    #[must_use]
    pub const fn new(x_e: T, y_e: T, theta_e: T) -> Self {
        Self { x_e, y_e, theta_e }
    }

    /// The rate q̇_e = G(q_e)u of eq. (4): the error obeys the same unicycle
    /// kinematics as the cart, because T(θ_r) is a rotation and q_r is fixed.
    #[must_use]
    pub fn rate(&self, u: Command<T>) -> ErrorPose<T> {
        let q = Pose::new(self.x_e, self.y_e, self.theta_e).rate(u);
        ErrorPose::new(q.x, q.y, q.theta)
    }

    /// The error as a [`Pose`] in the reference frame.
    #[must_use]
    pub const fn as_pose(&self) -> Pose<T> {
        Pose {
            x: self.x_e,
            y: self.y_e,
            theta: self.theta_e,
        }
    }
}

/// A reference configuration q_r with T(θ_r) of eq. (3) precomputed: the frame in which errors
/// are measured. Building it costs one `sin_cos`; each [`Frame::error`] then costs none.
/// Proof: [`proofs::coordinates`](crate::proofs::coordinates) (the exact error frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<T> {
    reference: Pose<T>,
    sin: T,
    cos: T,
}

impl<T: Real> Frame<T> {
    /// The frame of `reference`.
    #[must_use]
    pub fn new(reference: Pose<T>) -> Self {
        let (sin, cos) = reference.theta.sin_cos();
        Self {
            reference,
            sin,
            cos,
        }
    }

    /// q_r.
    #[must_use]
    pub const fn reference(&self) -> &Pose<T> {
        &self.reference
    }

    /// (x_e, y_e) of [`Frame::error`] before its saturations: the same values wherever they
    /// are finite. A difference that overflows makes both components infinite or NaN (a zero
    /// coefficient times an infinity is NaN), so finite components mean nothing saturated.
    #[inline(always)]
    pub(crate) fn error_position(&self, q: &Pose<T>) -> (T, T) {
        let dx = q.x - self.reference.x;
        let dy = q.y - self.reference.y;
        (self.cos * dx + self.sin * dy, self.cos * dy - self.sin * dx)
    }

    /// θ_e of [`Frame::error`].
    #[inline(always)]
    pub(crate) fn error_heading(&self, q: &Pose<T>) -> T {
        wrap_angle((q.theta - self.reference.theta).saturate())
    }

    /// q_e = T(θ_r)(q − q_r), eqs. (2)–(3), with θ_e wrapped to (−π, π].
    ///
    /// A difference that overflows (poses near ±`MAX` apart) saturates at ±`MAX`, so that every
    /// finite input gives a finite error (proofs/singular-sets.md §5).
    #[must_use]
    pub fn error(&self, q: &Pose<T>) -> ErrorPose<T> {
        let dx = (q.x - self.reference.x).saturate();
        let dy = (q.y - self.reference.y).saturate();
        ErrorPose {
            x_e: (self.cos * dx + self.sin * dy).saturate(),
            y_e: (self.cos * dy - self.sin * dx).saturate(),
            theta_e: self.error_heading(q),
        }
    }
}

/// q_e = T(θ_r)(q − q_r), eqs. (2)–(3), with θ_e wrapped to (−π, π].
///
/// ```
/// use sordalen::{Pose, error_frame};
/// use core::f64::consts::FRAC_PI_2;
/// // A reference facing +y; the cart 1 m ahead of it and 2 m to its right.
/// let q_r = Pose::new(1.0, 1.0, FRAC_PI_2);
/// let q = Pose::new(3.0, 2.0, FRAC_PI_2);
/// let q_e = error_frame(&q, &q_r);
/// assert!((q_e.x_e - 1.0).abs() < 1e-15 && (q_e.y_e + 2.0).abs() < 1e-15);
/// assert_eq!(q_e.theta_e, 0.0);
/// ```
/// Proof: [`proofs::kinematics`](crate::proofs::kinematics) (eq. (4)).
#[must_use]
pub fn error_frame<T: Real>(q: &Pose<T>, q_r: &Pose<T>) -> ErrorPose<T> {
    Frame::new(*q_r).error(q)
}

/// The inverse of [`error_frame`]: the pose q = q_r + T(θ_r)ᵀ q_e, with θ
/// wrapped to (−π, π].
#[must_use]
pub fn from_error_frame<T: Real>(q_e: &ErrorPose<T>, q_r: &Pose<T>) -> Pose<T> {
    let (sin, cos) = q_r.theta.sin_cos();
    Pose {
        x: q_r.x + cos * q_e.x_e - sin * q_e.y_e,
        y: q_r.y + sin * q_e.x_e + cos * q_e.y_e,
        theta: wrap_angle(q_r.theta + q_e.theta_e),
    }
}
