//! The gains and the point-stabilisation law of Section II, eqs. (14)–(16).

use crate::circle::{self, CircleMap};
use crate::frame::Frame;
use crate::pose::{Command, Pose};
use crate::real::Real;

/// Why a gain was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GainsError {
    /// γ must be finite and > 0.
    #[error("gain gamma must be finite and > 0, got {gamma}")]
    Gamma {
        /// The rejected value.
        gamma: f64,
    },
    /// k must be finite and > 0.
    #[error("gain k must be finite and > 0, got {k}")]
    K {
        /// The rejected value.
        k: f64,
    },
}

/// The gains of eqs. (14)–(15): γ > 0 \[1/s\] sets the rate at which the arc
/// length a decays, k > 0 \[1/s\] the rate at which the heading error α decays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains<T> {
    gamma: T,
    k: T,
}

impl<T: Real> Gains<T> {
    /// Gains γ and k, both finite and > 0.
    ///
    /// ```
    /// use sordalen::{Gains, GainsError};
    /// assert!(Gains::new(1.35, 4.60).is_ok());
    /// assert_eq!(Gains::new(0.0, 1.0), Err(GainsError::Gamma { gamma: 0.0 }));
    /// assert!(matches!(Gains::new(1.0, f64::NAN), Err(GainsError::K { .. })));
    /// ```
    pub fn new(gamma: T, k: T) -> Result<Self, GainsError> {
        let valid = |g: T| g.is_finite() && g > T::zero();
        if !valid(gamma) {
            return Err(GainsError::Gamma {
                gamma: gamma.to_f64().unwrap_or(f64::NAN),
            });
        }
        if !valid(k) {
            return Err(GainsError::K {
                k: k.to_f64().unwrap_or(f64::NAN),
            });
        }
        Ok(Self { gamma, k })
    }

    /// γ \[1/s\].
    #[must_use]
    pub fn gamma(&self) -> T {
        self.gamma
    }

    /// k \[1/s\].
    #[must_use]
    pub fn k(&self) -> T {
        self.k
    }
}

/// The point law v = −γ·b1·a, eq. (14), and ω = −b2·v − k·α = γ·b1·(b2·a) − k·α,
/// eq. (15), at the circle map `z`.
///
/// ω is formed from the bounded product b2·a, so the command is finite
/// wherever z is, the origin and 𝒟 included; on a finite overflow (for
/// example γ near the largest float) it saturates at ±`MAX`.
#[must_use]
pub fn point_command<T: Real>(gains: &Gains<T>, z: &CircleMap<T>) -> Command<T> {
    feedback_command(gains, T::one(), z)
}

/// The feedback family v = −γ·f·b1·a, ω = −b2·v − k·α = γ·f·b1·(b2·a) − k·α, for a factor f in
/// [0, 1] (f = 1 is eq. (14); eqs. (22) and (24) multiply by 1 − e^{−λt} and 1 − δe^{−λτ}).
///
/// Every product is saturated before it meets another, so that huge gains give ±`MAX`, never
/// ∞ − ∞ or ∞·0 (proofs/singular-sets.md §5).
#[must_use]
pub(crate) fn feedback_command<T: Real>(gains: &Gains<T>, f: T, z: &CircleMap<T>) -> Command<T> {
    let g = (gains.gamma * f).saturate();
    let v = -(g * (z.b1 * z.a).saturate()).saturate();
    let turn = (g * (z.b1 * z.b2_a)).saturate();
    let omega = (turn - (gains.k * z.alpha).saturate()).saturate();
    Command { v, omega }
}

/// The Section II law that drives the cart to one reference configuration q_r,
/// giving the closed loop ȧ = −γ·b1²·a, α̇ = −k·α of eq. (16).
///
/// ```
/// use sordalen::{Gains, PointLaw, Pose};
/// let law = PointLaw::new(Gains::new(1.35_f64, 4.60)?, Pose::new(0.0, 0.0, 0.0));
/// // Behind the reference on its axis, facing it: drive forward, no turn.
/// let u = law.command(&Pose::new(-2.0, 0.0, 0.0));
/// assert!((u.v - 2.7).abs() < 1e-12 && u.omega == 0.0);
/// # Ok::<(), sordalen::GainsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointLaw<T> {
    gains: Gains<T>,
    frame: Frame<T>,
}

impl<T: Real> PointLaw<T> {
    /// The law with `gains` towards `reference`.
    #[must_use]
    pub fn new(gains: Gains<T>, reference: Pose<T>) -> Self {
        Self {
            gains,
            frame: Frame::new(reference),
        }
    }

    /// The gains.
    #[must_use]
    pub const fn gains(&self) -> &Gains<T> {
        &self.gains
    }

    /// The reference q_r.
    #[must_use]
    pub const fn reference(&self) -> &Pose<T> {
        self.frame.reference()
    }

    /// The circle map of the pose `q` about the reference, eqs. (2)–(13).
    #[must_use]
    pub fn circle_map(&self, q: &Pose<T>) -> CircleMap<T> {
        circle::eval(&self.frame.error(q))
    }

    /// The command u = (v, ω) of eqs. (14)–(15) at the pose `q`.
    #[must_use]
    pub fn command(&self, q: &Pose<T>) -> Command<T> {
        point_command(&self.gains, &self.circle_map(q))
    }
}
