//! Conversions between the crate's types and nalgebra's (feature `nalgebra`; no_std with `libm`).
//!
//! - [`Pose`] ↔ [`Isometry2`]: the rigid motion that takes the world frame to the cart's frame,
//!   translation (x, y) and rotation θ; and ↔ a [`Point2`] with a heading.
//! - [`Command`] ↔ [`Vector2`]: u = [v, ω]ᵀ of eq. (1).
//! - [`CircleMap::b_matrix`]: B(q_e) = [[b1, 0], [b2, 1]] of eq. (11), so that ż = B(q_e)u.
//!
//! nalgebra stores a rotation as the unit complex number (cos θ, sin θ), so a heading read back
//! from an [`Isometry2`] is the representative of θ in (−π, π] (proofs/interop.md §1).
//!
//! ```
//! use nalgebra::{Isometry2, Point2, Vector2};
//! use sordalen::{Command, Pose};
//! let q = Pose::new(1.0, 2.0, 0.5);
//! let iso: Isometry2<f64> = q.into();
//! // The cart's frame: a point 1 m ahead of the cart, in world coordinates.
//! let ahead = iso * Point2::new(1.0, 0.0);
//! assert!((ahead.x - (1.0 + 0.5f64.cos())).abs() < 1e-15);
//! let u: Vector2<f64> = Command { v: 0.3, omega: -0.1 }.into();
//! assert_eq!(u, Vector2::new(0.3, -0.1));
//! ```

use nalgebra::{Isometry2, Matrix2, Point2, RealField, Vector2};

use crate::circle::CircleMap;
use crate::pose::{Command, Pose, wrap_angle};
use crate::real::Real;

impl<T: Real + RealField> From<Pose<T>> for Isometry2<T> {
    /// The isometry with translation (x, y) and rotation θ.
    fn from(q: Pose<T>) -> Self {
        Isometry2::new(Vector2::new(q.x, q.y), q.theta)
    }
}

impl<T: Real + RealField> From<Isometry2<T>> for Pose<T> {
    /// The pose at the isometry's translation, heading its rotation angle in (−π, π].
    fn from(iso: Isometry2<T>) -> Self {
        let angle = iso.rotation.angle();
        // atan2 gives [−π, π]; −π is reported as π, as wrap_angle does.
        Pose::new(iso.translation.x, iso.translation.y, wrap_angle(angle))
    }
}

impl<T: Real + RealField> Pose<T> {
    /// The position (x, y) as a point.
    #[must_use]
    pub fn point(&self) -> Point2<T> {
        Point2::new(self.x, self.y)
    }

    /// The pose at `point` with heading `theta` \[rad\].
    #[must_use]
    pub fn from_point(point: Point2<T>, theta: T) -> Self {
        Pose::new(point.x, point.y, theta)
    }

    /// The isometry with translation (x, y) and rotation θ.
    #[must_use]
    pub fn to_isometry(&self) -> Isometry2<T> {
        (*self).into()
    }
}

impl<T: Real + RealField> From<(Point2<T>, T)> for Pose<T> {
    /// The pose at the point with the heading.
    fn from((point, theta): (Point2<T>, T)) -> Self {
        Pose::from_point(point, theta)
    }
}

impl<T: Real + RealField> From<Pose<T>> for (Point2<T>, T) {
    /// The position as a point, and the heading unchanged.
    fn from(q: Pose<T>) -> Self {
        (q.point(), q.theta)
    }
}

impl<T: Real + RealField> From<Command<T>> for Vector2<T> {
    /// u = [v, ω]ᵀ.
    fn from(u: Command<T>) -> Self {
        Vector2::new(u.v, u.omega)
    }
}

impl<T: Real + RealField> From<Vector2<T>> for Command<T> {
    /// v = u\[0\], ω = u\[1\].
    fn from(u: Vector2<T>) -> Self {
        Command { v: u.x, omega: u.y }
    }
}

impl<T: Real + RealField> CircleMap<T> {
    /// B(q_e) = [[b1, 0], [b2, 1]], eq. (11): ż = (ȧ, α̇)ᵀ = B(q_e)·[v, ω]ᵀ.
    ///
    /// ```
    /// use nalgebra::Vector2;
    /// use sordalen::{ErrorPose, circle};
    /// let z = circle::eval(&ErrorPose::new(-1.0_f64, 0.2, 0.1));
    /// let rate = z.b_matrix() * Vector2::new(0.5, 0.2);
    /// assert!((rate.x - z.b1 * 0.5).abs() < 1e-15);
    /// assert!((rate.y - (z.b2 * 0.5 + 0.2)).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn b_matrix(&self) -> Matrix2<T> {
        Matrix2::new(self.b1, T::zero(), self.b2, T::one())
    }
}
