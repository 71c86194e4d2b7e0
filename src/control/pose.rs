//! The cart's configuration q = (x, y, θ), angle wrapping, and the unicycle
//! kinematics of eq. (1) with their exact solution for constant inputs.

use crate::real::Real;

/// A configuration q = [x, y, θ]ᵀ of the cart, eq. (1): the position of the
/// centre of the axle (x, y) in metres and the heading θ in radians, measured
/// from the x axis.
///
/// θ may be any finite real; functions that need a representative in
/// (−π, π] wrap it with [`wrap_angle`].
/// Proof: [`proofs::kinematics`](crate::proofs::kinematics) (angle wrap, eq. (1)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose<T> {
    /// x \[m\].
    pub x: T,
    /// y \[m\].
    pub y: T,
    /// θ \[rad\].
    pub theta: T,
}

impl<T: Real> Pose<T> {
    /// The pose (x, y, θ).
    #[must_use]
    pub const fn new(x: T, y: T, theta: T) -> Self {
        Self { x, y, theta }
    }

    /// The rate q̇ = G(q)u of eq. (1) for the input u = [v, ω]ᵀ.
    ///
    /// ```
    /// use sordalen::{Command, Pose};
    /// let q = Pose::new(0.0, 0.0, core::f64::consts::FRAC_PI_2);
    /// let q_dot = q.rate(Command { v: 2.0, omega: 0.5 });
    /// assert!(q_dot.x.abs() < 1e-15 && (q_dot.y - 2.0).abs() < 1e-15);
    /// assert_eq!(q_dot.theta, 0.5);
    /// ```
    #[must_use]
    pub fn rate(&self, u: Command<T>) -> Pose<T> {
        let (sin, cos) = self.theta.sin_cos();
        Pose::new(u.v * cos, u.v * sin, u.omega)
    }

    /// The exact solution of eq. (1) after a time `h` \[s\] with the input `u`
    /// held constant: a straight segment when ω = 0, a circular arc otherwise.
    ///
    /// With φ = ωh/2 the displacement is v·h·sinc(φ)·(cos(θ + φ), sin(θ + φ)),
    /// which is the arc chord and reduces continuously to the straight line as
    /// ω → 0 (proofs/kinematics.md). θ is advanced by ωh and wrapped to
    /// (−π, π].
    ///
    /// ```
    /// use sordalen::{Command, Pose};
    /// use core::f64::consts::PI;
    /// // Half a turn on a circle of radius 1 ends diametrically opposite.
    /// let q = Pose::new(0.0, 0.0, 0.0).advance(Command { v: 1.0, omega: 1.0 }, PI);
    /// assert!(q.x.abs() < 1e-15 && (q.y - 2.0).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn advance(&self, u: Command<T>, h: T) -> Pose<T> {
        let half = u.omega * h * T::lit(0.5);
        let chord = u.v * h * sinc(half);
        let (sin, cos) = (self.theta + half).sin_cos();
        Pose::new(
            self.x + chord * cos,
            self.y + chord * sin,
            wrap_angle(self.theta + u.omega * h),
        )
    }
}

/// The input u = [v, ω]ᵀ of eq. (1): tangential velocity v \[m/s\] and angular
/// velocity ω \[rad/s\].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command<T> {
    /// Tangential velocity v \[m/s\].
    pub v: T,
    /// Angular velocity ω \[rad/s\].
    pub omega: T,
}

/// sin(x)/x, with its limit 1 at x = 0.
///
/// Accurate to a few ulp everywhere: sin is accurate to an ulp and, for
/// |x| below the square root of the machine epsilon, returns x itself.
#[must_use]
#[inline]
pub(crate) fn sinc<T: Real>(x: T) -> T {
    if x == T::zero() {
        T::one()
    } else {
        x.sin() / x
    }
}

/// The representative of `angle` in (−π, π] \[rad\].
///
/// The reduction uses the exact floating-point remainder by fl(2π), so the
/// only error is that of fl(2π) itself, |k|·(2π − fl(2π)) for an angle of
/// |k| turns: below 2.5e-16·|k| rad in f64. Non-finite input gives NaN.
///
/// ```
/// use sordalen::wrap_angle;
/// use core::f64::consts::PI;
/// assert_eq!(wrap_angle(PI), PI);
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
/// ```
/// Proof: [`proofs::kinematics`](crate::proofs::kinematics) (§1).
#[must_use]
#[inline]
pub fn wrap_angle<T: Real>(angle: T) -> T {
    let pi = T::PI();
    if angle > -pi && angle <= pi {
        return angle;
    }
    let two_pi = pi + pi;
    // Within a turn, as the difference of two angles in (−π, π] is, the remainder below is the
    // angle itself: the same result without the division.
    if angle > pi && angle < two_pi {
        return angle - two_pi;
    }
    if angle <= -pi && angle > -two_pi {
        return angle + two_pi;
    }
    let r = angle % two_pi; // exact; in (−2π, 2π) with the sign of `angle`
    if r > pi {
        r - two_pi
    } else if r <= -pi {
        r + two_pi
    } else {
        r
    }
}
