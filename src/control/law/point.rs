//! The point law towards one reference configuration q_r, with its stateless arrival rule
//! (proofs/point-arrival.md) and its final approach (proofs/noise.md §7).

use super::{Gains, NEAR_RADII, arrival_floor, point_command};
use crate::circle::{self, CircleMap};
use crate::frame::Frame;
use crate::limits::{Limited, Limits};
use crate::pose::{Command, Pose};
use crate::real::{self, Real};

/// The smallest s with fl(√s) > NEAR_RADII·`r`: for ρ² = s in the plain range of
/// [`Real::norm`], ρ > NEAR_RADII·r exactly when ρ² ≥ s, because the rounded square root is
/// monotone. +∞, which turns the far-field form off, where the gains are above
/// [`Real::NORM_BIG`] (the products of the command could then overflow) or the threshold is not
/// a normal number.
fn far_rho2<T: Real>(gains: &Gains<T>, r: T) -> T {
    let off = T::infinity();
    let near = T::lit(NEAR_RADII) * r;
    if gains.gamma >= T::NORM_BIG || gains.k >= T::NORM_BIG {
        return off;
    }
    let square = near * near;
    if !(square.is_normal() && square < T::max_value()) {
        return off;
    }
    // In binary floating point fl(√fl(c²)) = c (Boldo 2015), so the threshold lies above
    // fl(c²): within about two ulps, where (c + ulp(c)/2)² falls.
    let mut s = square;
    for _ in 0..16 {
        s = s.next_up();
        if s.sqrt() > near {
            return s;
        }
    }
    off
}

/// Why an arrival tolerance was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ArrivalError {
    /// The distance must be finite and > 0.
    #[error("arrival distance must be finite and > 0, got {distance}")]
    Distance {
        /// The rejected value \[m\].
        distance: f64,
    },
    /// The heading must be finite and > 0.
    #[error("arrival heading must be finite and > 0, got {heading}")]
    Heading {
        /// The rejected value \[rad\].
        heading: f64,
    },
}

/// The Section II law that drives the cart to one reference configuration q_r,
/// giving the closed loop ȧ = −γ·b1²·a, α̇ = −k·α of eq. (16), with a stateless arrival rule at
/// q_r (proofs/point-arrival.md).
///
/// [`PointLaw::command`] is eqs. (14)–(15) until the cart is close to q_r: near q_r's axis within
/// [`NEAR_RADII`] arrival distances it drives along the axis (v = −γ·x_e,
/// ω = −k·θ_e, proofs/noise.md §7); within the arrival distance it stops translating (v = 0) and
/// turns onto θ_r with ω = −k·θ_e, and once the heading is within the arrival heading it commands
/// exactly zero. [`PointLaw::raw_command`] is
/// eqs. (14)–(15) everywhere.
///
/// ```
/// use sordalen::{Gains, PointLaw, Pose};
/// let law = PointLaw::new(Gains::new(1.35_f64, 4.60)?, Pose::new(0.0, 0.0, 0.0));
/// // Behind the reference on its axis, facing it: drive forward, no turn.
/// let u = law.command(&Pose::new(-2.0, 0.0, 0.0));
/// assert!((u.v - 2.7).abs() < 1e-12 && u.omega == 0.0);
/// // At the reference, turned by 0.1 rad: turn back in place.
/// let u = law.command(&Pose::new(0.0, 0.0, 0.1));
/// assert!(u.v == 0.0 && (u.omega + 0.46).abs() < 1e-12);
/// // Arrived: exactly zero.
/// assert_eq!(law.command(&Pose::new(0.0, 0.0, 0.0)), Default::default());
/// # Ok::<(), sordalen::GainsError>(())
/// ```
/// Proof: [`proofs::point_arrival`](crate::proofs::point_arrival) (arrival; under noise [`proofs::noise`](crate::proofs::noise) §7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLaw<T> {
    gains: Gains<T>,
    pub(super) frame: Frame<T>,
    pub(super) arrival_distance: T,
    /// The arrival distance asked for (√ε by default, or [`PointLaw::with_arrival`]'s), before
    /// the floor of the reference's coordinates: [`PointLaw::with_reference`] floors it anew.
    arrival_asked: T,
    pub(super) arrival_heading: T,
    pub(super) limits: Limits<T>,
    /// The smallest ρ² whose rounded square root exceeds NEAR_RADII·r, where the far-field
    /// form of [`PointLaw::far_command`] is exact; +∞ where it is not used.
    far_rho2: T,
}

impl<T: Real> PointLaw<T> {
    /// The law with `gains` towards `reference`, with the default arrival tolerances: √ε of `T`
    /// in distance (raised to [`arrival_floor`] of the reference where that is larger) and in
    /// heading (1.5e-8 m and rad in f64).
    #[must_use]
    pub fn new(gains: Gains<T>, reference: Pose<T>) -> Self {
        let tol = T::epsilon().sqrt();
        let arrival_distance = tol.max(arrival_floor(&reference));
        Self {
            gains,
            frame: Frame::new(reference),
            arrival_distance,
            arrival_asked: tol,
            arrival_heading: tol,
            limits: Limits::none(),
            far_rho2: far_rho2(&gains, arrival_distance),
        }
    }

    /// The same law with actuator `limits` (proofs/limits.md §1, §3). [`PointLaw::command`] then
    /// scales its command by s = [`Limits::scale`] ∈ (0, 1], which keeps the curvature: the law
    /// is autonomous, so the cart traces the same curve, only slower, with |a| and |α| still
    /// decaying monotonically. Acceleration limits need the previous command:
    /// [`PointLaw::limited_command`]. With [`Limits::none`] the law is bit for bit the
    /// unlimited one.
    ///
    /// ```
    /// use sordalen::{Gains, Limits, PointLaw, Pose};
    /// let limits = Limits::none().with_v_max(0.5)?.with_omega_max(1.0)?;
    /// let law = PointLaw::new(Gains::new(1.35, 4.60)?, Pose::new(0.0, 0.0, 0.0)).with_limits(limits);
    /// let u = law.command(&Pose::new(-2.0, 0.0, 0.0)); // 2.7 m/s unlimited
    /// assert_eq!((u.v, u.omega), (0.5, 0.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_limits(self, limits: Limits<T>) -> Self {
        Self { limits, ..self }
    }

    /// The actuator limits.
    #[must_use]
    pub const fn limits(&self) -> &Limits<T> {
        &self.limits
    }

    /// The command at `q` after all the limits, when `previous` was applied over the last `h`
    /// seconds: [`Limits::apply`] of the unlimited [`PointLaw::command`]. Call it at every sample
    /// with the command it returned last (zero at the first, from rest).
    #[must_use]
    pub fn limited_command(&self, q: &Pose<T>, previous: Command<T>, h: T) -> Limited<T> {
        self.limits.apply(self.unlimited(q), previous, h)
    }

    /// The same law with arrival tolerances `distance` \[m\] (raised to [`arrival_floor`] of the
    /// reference where that is larger) and `heading` \[rad\], both finite and > 0.
    pub fn with_arrival(self, distance: T, heading: T) -> Result<Self, ArrivalError> {
        let distance = real::positive("distance", distance)
            .map_err(|e| ArrivalError::Distance { distance: e.value })?;
        let heading = real::positive("heading", heading)
            .map_err(|e| ArrivalError::Heading { heading: e.value })?;
        let arrival_distance = distance.max(arrival_floor(self.frame.reference()));
        Ok(Self {
            arrival_distance,
            arrival_asked: distance,
            arrival_heading: heading,
            far_rho2: far_rho2(&self.gains, arrival_distance),
            ..self
        })
    }

    /// The same law, with its gains, limits and arrival tolerances, towards `reference` (the
    /// arrival distance asked for, by [`PointLaw::new`] or [`PointLaw::with_arrival`], raised to
    /// [`arrival_floor`] of `reference` where that is larger: the floor is the new reference's,
    /// proofs/coordinates.md §3): the law of a translated frame, as the simulator's local frame
    /// uses it.
    #[must_use]
    pub fn with_reference(self, reference: Pose<T>) -> Self {
        let arrival_distance = self.arrival_asked.max(arrival_floor(&reference));
        Self {
            frame: Frame::new(reference),
            arrival_distance,
            far_rho2: far_rho2(&self.gains, arrival_distance),
            ..self
        }
    }

    /// The gains.
    #[must_use]
    pub const fn gains(&self) -> Gains<T> {
        self.gains
    }

    /// The reference q_r.
    #[must_use]
    pub const fn reference(&self) -> &Pose<T> {
        self.frame.reference()
    }

    /// The arrival distance in use \[m\].
    #[must_use]
    pub const fn arrival_distance(&self) -> T {
        self.arrival_distance
    }

    /// The arrival heading \[rad\].
    #[must_use]
    pub const fn arrival_heading(&self) -> T {
        self.arrival_heading
    }

    /// The circle map of the pose `q` about the reference, eqs. (2)–(13).
    #[must_use]
    pub fn circle_map(&self, q: &Pose<T>) -> CircleMap<T> {
        circle::eval(&self.frame.error(q))
    }

    /// The command at the pose `q`: eqs. (14)–(15) beyond [`NEAR_RADII`]
    /// arrival distances r of q_r; within that, near q_r's axis (|y_e| ≤ r, or ≤ 2r while
    /// |x_e| > r) the final approach v = −γ·x_e, ω = −k·θ_e, which does not use the direction of
    /// the position error, and off it eqs. (14)–(15) scaled by ρ/(NEAR_RADII·r)
    /// (proofs/noise.md §7); inside r, v = 0 and ω = −k·θ_e, and exactly zero once |θ_e| ≤ the
    /// arrival heading (proofs/point-arrival.md §2).
    ///
    /// Under [`PointLaw::with_limits`] the command is scaled to the velocity limits.
    #[must_use]
    pub fn command(&self, q: &Pose<T>) -> Command<T> {
        let u = self.unlimited(q);
        if self.limits.is_none() {
            u
        } else {
            self.limits.limit_velocity(u).command
        }
    }

    /// [`PointLaw::command`] without the limits.
    #[inline(always)]
    pub(super) fn unlimited(&self, q: &Pose<T>) -> Command<T> {
        if let Some((u, _)) = self.far_command(q) {
            return u;
        }
        self.near_command(q)
    }

    /// [`PointLaw::unlimited`] with the circle map of `q`: the one the far-field command used
    /// (the generic form [`circle::eval`] takes there, so the same values), else evaluated
    /// apart, for a controller that reports a and α without mapping the pose twice.
    #[inline(always)]
    pub(super) fn unlimited_with_map(&self, q: &Pose<T>) -> (Command<T>, CircleMap<T>) {
        if let Some(far) = self.far_command(q) {
            return far;
        }
        (self.near_command(q), self.circle_map(q))
    }

    /// [`PointLaw::unlimited`] where the error is in the circle map's generic range and
    /// ρ > NEAR_RADII·r, decided on ρ² against `far_rho2` without the square root: the same
    /// values (proofs/performance.md §4).
    #[inline(always)]
    fn far_command(&self, q: &Pose<T>) -> Option<(Command<T>, CircleMap<T>)> {
        let (x, y) = self.frame.error_position(q);
        let (ax, ay) = (x.abs(), y.abs());
        let in_range =
            ax > T::NORM_SMALL && ay > T::NORM_SMALL && ax < T::NORM_BIG && ay < T::NORM_BIG;
        if !(in_range && x * x + y * y >= self.far_rho2) {
            return None;
        }
        let z = circle::generic(x, y, self.frame.error_heading(q));
        // eq. (14) as `feedback_command` forms it with f = 1, whose saturations cannot bind
        // here: |a| < 2^502, |b1| < 2, |b2·a| ≤ π and γ, k < NORM_BIG (see `far_rho2`).
        let g = self.shaped(z.alpha);
        let u = Command {
            v: -(g.gamma * (z.b1 * z.a)),
            omega: g.gamma * (z.b1 * z.b2_a) - g.k * z.alpha,
        };
        Some((u, z))
    }

    /// [`PointLaw::unlimited`] everywhere: within NEAR_RADII·r, and off the generic range.
    #[inline(never)]
    fn near_command(&self, q: &Pose<T>) -> Command<T> {
        let q_e = self.frame.error(q);
        let r = self.arrival_distance;
        let rho = T::norm(q_e.x_e, q_e.y_e);
        if rho > r {
            let near = T::lit(NEAR_RADII) * r;
            if rho > near {
                let z = circle::eval(&q_e);
                return point_command(&self.shaped(z.alpha), &z);
            }
            if self.on_final_approach(&q_e) {
                return Command {
                    v: -(self.gains.gamma * q_e.x_e).saturate(),
                    omega: -(self.shaped(q_e.theta_e).k * q_e.theta_e).saturate(),
                };
            }
            // Off the axis within NEAR_RADII·r: eqs. (14)–(15) with both gains scaled by
            // ρ/(NEAR_RADII·r), so that the noise of the measured direction, of order 1/ρ, enters
            // ω no more than at NEAR_RADII·r (proofs/noise.md §7).
            let scale = rho / near;
            let z = circle::eval(&q_e);
            let u = point_command(&self.shaped(z.alpha), &z);
            return Command {
                v: u.v * scale,
                omega: u.omega * scale,
            };
        }
        let omega = if q_e.theta_e.abs() <= self.arrival_heading {
            T::zero()
        } else {
            -(self.shaped(q_e.theta_e).k * q_e.theta_e).saturate()
        };
        Command {
            v: T::zero(),
            omega,
        }
    }

    /// The gains with k shaped for the heading error `e` under an angular acceleration limit
    /// ([`Limits::heading_gain`]); the gains themselves without one.
    pub(super) fn shaped(&self, e: T) -> Gains<T> {
        Gains {
            gamma: self.gains.gamma,
            k: self.limits.heading_gain(self.gains.k, e),
        }
    }

    /// Whether `q_e`, within [`NEAR_RADII`]·r of q_r, is on the stateless final
    /// approach (proofs/noise.md §7): |y_e| ≤ r, or |y_e| ≤ 2r while |x_e| > r. Without hysteresis
    /// it takes the sequencer's exit rule as its region: off the axis by more than r at q_r's y
    /// axis the approach, which holds y_e, cannot reach r.
    fn on_final_approach(&self, q_e: &crate::frame::ErrorPose<T>) -> bool {
        let r = self.arrival_distance;
        let lateral = q_e.y_e.abs();
        lateral <= r || (lateral <= T::lit(2.0) * r && q_e.x_e.abs() > r)
    }

    /// The command u = (v, ω) of eqs. (14)–(15) at the pose `q`, without the arrival rule: at
    /// round-off distance from q_r its heading follows the direction of a position error that
    /// is only rounding (proofs/point-arrival.md §Statement 1).
    #[must_use]
    pub fn raw_command(&self, q: &Pose<T>) -> Command<T> {
        point_command(&self.gains, &self.circle_map(q))
    }

    /// [`PointLaw::raw_command`] with the heading term shaped under an angular acceleration
    /// limit ([`Limits::heading_gain`]); `raw_command` itself without one.
    #[must_use]
    pub fn shaped_raw_command(&self, q: &Pose<T>) -> Command<T> {
        let z = self.circle_map(q);
        point_command(&self.shaped(z.alpha), &z)
    }

    /// The heading gain for the heading error `e` \[rad\]: k, shaped under an angular
    /// acceleration limit ([`Limits::heading_gain`]).
    #[must_use]
    pub fn heading_gain(&self, e: T) -> T {
        self.limits.heading_gain(self.gains.k, e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use NEAR_RADII;

    /// The short form is an optimisation whose results are the full rule's (tests/point_step.rs);
    /// these check that it is taken where proofs/performance.md §4 says, which no result shows.
    #[test]
    fn the_short_form_is_taken_beyond_the_threshold_and_only_there() {
        let gains = Gains::new(1.35, 4.60).expect("valid gains");
        let law = PointLaw::new(gains, Pose::new(2.0, -1.0, 0.3));
        let r = law.arrival_distance();
        for d in [9.0 * r, 1e-3, 1.0, 1e3, 1e9] {
            let q = Pose::new(2.0 + 0.6 * d, -1.0 + 0.8 * d, 1.0);
            assert!(law.far_command(&q).is_some(), "short form at {d} m");
        }
        for d in [0.0, 0.5 * r, 4.0 * r, 7.9 * r] {
            let q = Pose::new(2.0 + 0.6 * d, -1.0 + 0.8 * d, 1.0);
            assert!(law.far_command(&q).is_none(), "full rule at {d} m");
        }
        // On the x_e axis (y_e = 0) the circle map's exact forms: the full rule.
        let axis = PointLaw::new(gains, Pose::new(2.0, -1.0, 0.0));
        assert!(axis.far_command(&Pose::new(5.0, -1.0, 0.0)).is_none());
        assert!(axis.far_command(&Pose::new(5.0, -0.5, 0.0)).is_some());
    }

    /// far_rho2 is the least s with fl(√s) > NEAR_RADII·r for ordinary gains and arrival
    /// distances, in f64 and f32, and +∞ (off) for gains of 2^500 and up or a threshold that is
    /// not normal.
    #[test]
    fn the_threshold_is_the_least_square_above_the_near_radius() {
        let gains = Gains::new(1.0, 1.0).expect("valid gains");
        let mut r = 1e-150;
        while r < 1e150 {
            let s = far_rho2(&gains, r);
            let c = NEAR_RADII * r;
            let least = s.is_finite() && s.sqrt() > c && s.next_down().sqrt() <= c;
            assert!(least, "r = {r:e}: s* = {s:e}");
            r *= 1.37;
        }
        let gains32 = Gains::new(1.0f32, 1.0).expect("valid gains");
        let mut r = 1e-15f32;
        while r < 1e15 {
            let s = far_rho2(&gains32, r);
            let c = 8.0 * r;
            let least = s.is_finite() && s.sqrt() > c && s.next_down().sqrt() <= c;
            assert!(least, "r = {r:e}: s* = {s:e}");
            r *= 1.37;
        }
        let big = f64::NORM_BIG;
        for (g, k, r) in [
            (big, 1.0, 1.0),
            (1.0, big, 1.0),
            (1.0, 1.0, 1e-160),
            (1.0, 1.0, 1e300),
        ] {
            let gains = Gains::new(g, k).expect("valid gains");
            assert_eq!(
                far_rho2(&gains, r),
                f64::INFINITY,
                "γ = {g:e}, k = {k:e}, r = {r:e}"
            );
        }
        let below = Gains::new(big.next_down(), big.next_down()).expect("valid gains");
        assert!(far_rho2(&below, 1.0).is_finite());
    }
}
