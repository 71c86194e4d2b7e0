//! The gains and the point-stabilisation law of Section II, eqs. (14)–(16): the gains and the
//! law's command from the circle map (this file), the point law towards one reference with its
//! arrival ([`PointLaw`], `point.rs`), and the law stepped as a [`crate::Controller`]
//! ([`PointController`], `point_controller.rs`: the stateless rule a user's loop runs, or the
//! printed one).

mod point;
mod point_controller;

pub use point::{ArrivalError, PointLaw};
pub use point_controller::PointController;

use crate::circle::CircleMap;
use crate::pose::{Command, Pose};
use crate::real::{self, Real};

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
    pub(crate) gamma: T,
    pub(crate) k: T,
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
        let gamma =
            real::positive("gamma", gamma).map_err(|e| GainsError::Gamma { gamma: e.value })?;
        let k = real::positive("k", k).map_err(|e| GainsError::K { k: e.value })?;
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

    /// The sampling bound h_max = 1/(2·max(γ(1 + π²/4), k)) \[s\] of proofs/convergence.md §5:
    /// the point law under a zero-order hold of period h ≤ h_max is the measured domain of that
    /// section (γh and kh < 2 are necessary; 1 + π²/4 is the square of
    /// [`circle::b1_bound`](crate::circle::b1_bound)).
    ///
    /// ```
    /// use sordalen::Gains;
    /// let gains = Gains::new(0.1, 2.0)?; // k = 2 > γ(1 + π²/4) ≈ 0.347
    /// assert_eq!(gains.h_max(), 0.25);
    /// # Ok::<(), sordalen::GainsError>(())
    /// ```
    #[must_use]
    pub fn h_max(&self) -> T {
        let c2 = T::one() + T::PI() * T::PI() / T::lit(4.0);
        T::one() / (T::lit(2.0) * (self.gamma * c2).max(self.k))
    }
}

/// The point law v = −γ·b1·a, eq. (14), and ω = −b2·v − k·α = γ·b1·(b2·a) − k·α,
/// eq. (15), at the circle map `z`.
///
/// ω is formed from the bounded product b2·a, so the command is finite
/// wherever z is, the origin and 𝒟 included; on a finite overflow (for
/// example γ near the largest float) it saturates at ±`MAX`.
/// Proof: [`proofs::closed_loop`](crate::proofs::closed_loop) (eqs. (14)–(16)).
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

/// The smallest arrival distance \[m\] that a sampled loop resolves at the coordinates of
/// `reference`: 2¹⁰·ε·max(|x_r|, |y_r|), with ε the machine epsilon of `T` (proofs/coordinates.md
/// §2). 0 at the origin; 9.6e-7 m at UTM-like coordinates (4.2e6 m) in f64.
///
/// Near q_r a cart driven by eq. (14) moves γ|a|h per sample of period h; once that falls below
/// half a unit in the last place of its coordinates, the position held in floating point stops
/// changing. Above this floor it still moves for every loop with γh ≥ 2⁻¹⁰/√2 ≈ 6.9e-4 (for
/// example γ ≥ 0.69 s⁻¹ at 1 kHz), so an arrival distance at least this large is reached.
#[must_use]
pub fn arrival_floor<T: Real>(reference: &Pose<T>) -> T {
    T::lit(1024.0) * T::epsilon() * reference.x.abs().max(reference.y.abs())
}

/// The near field of an arrival, in arrival distances r of the reference: within NEAR_RADII·r the
/// point law's final approach (proofs/noise.md §7) and the sequencer's (proofs/noise.md §5) take
/// over from eqs. (14)–(15). The sequencer's approach starts within it with |y_e| ≤ r/2 and ends
/// if |y_e| exceeds 2r, or r at p_n's y axis (|x_e| ≤ r); elsewhere within it both laws scale
/// eqs. (14)–(15) by ρ/(NEAR_RADII·r).
pub const NEAR_RADII: f64 = 8.0;
