//! The gains and the point-stabilisation law of Section II, eqs. (14)–(16).

use crate::circle::{self, CircleMap};
use crate::controller::{Controller, Event, Hybrid, Phase, Step};
use crate::frame::ErrorPose;
use crate::frame::Frame;
use crate::limits::{Limited, Limiter, Limits};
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
    /// [`circle::b1_bound`]).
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
    frame: Frame<T>,
    arrival_distance: T,
    /// The arrival distance asked for (√ε by default, or [`PointLaw::with_arrival`]'s), before
    /// the floor of the reference's coordinates: [`PointLaw::with_reference`] floors it anew.
    arrival_asked: T,
    arrival_heading: T,
    limits: Limits<T>,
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
    fn unlimited(&self, q: &Pose<T>) -> Command<T> {
        if let Some(u) = self.far_command(q) {
            return u;
        }
        self.near_command(q)
    }

    /// [`PointLaw::unlimited`] where the error is in the circle map's generic range and
    /// ρ > NEAR_RADII·r, decided on ρ² against `far_rho2` without the square root: the same
    /// values (proofs/performance.md §4).
    #[inline(always)]
    fn far_command(&self, q: &Pose<T>) -> Option<Command<T>> {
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
        Some(Command {
            v: -(g.gamma * (z.b1 * z.a)),
            omega: g.gamma * (z.b1 * z.b2_a) - g.k * z.alpha,
        })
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
    fn shaped(&self, e: T) -> Gains<T> {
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

impl<T: Real> PointLaw<T> {
    /// The law as a [`Controller`], stepped at the samples of a loop ([`PointController`]), with
    /// the stateless rule of [`PointLaw::command`] (proofs/point-arrival.md §2).
    #[must_use]
    pub fn controller(self) -> PointController<T> {
        PointController {
            law: self,
            limiter: None,
            phase: Phase::Start,
            rule: Rule::Stateless,
        }
    }

    /// The law as printed, as a [`Controller`] ([`PointController`]): eqs. (14)–(15)
    /// everywhere ([`PointLaw::shaped_raw_command`]: k shaped under an angular acceleration
    /// limit), with a latched stop-and-align arrival at the law's own tolerances. Once within the
    /// arrival distance r it turns in place, v = 0 and ω = −k·θ_e, whatever the position does
    /// after; once |θ_e| ≤ the arrival heading it is [`Phase::Arrived`] and commands exactly zero
    /// from then on. This is the closed loop whose properties proofs/convergence.md,
    /// proofs/closed-loop.md and proofs/limits.md §1 state, kept selectable so that the paper's
    /// runs can be reproduced, as [`Config::paper`](crate::sequencer::Config::paper) keeps the
    /// sequencer's printed rules; [`PointLaw::controller`] is the rule a user's loop should run.
    ///
    /// ```
    /// use sordalen::{Controller, Gains, PointLaw, Pose, Phase};
    /// let law = PointLaw::new(Gains::new(1.35, 4.60)?, Pose::new(0.0, 0.0, 0.0));
    /// let (mut paper, mut stateless) = (law.paper_controller(), law.controller());
    /// let h = 1e-3;
    /// let mut q = Pose::new(0.0, 1.0, core::f64::consts::FRAC_PI_2); // Fig. 4's top start
    /// let mut k = 0;
    /// while !paper.arrived() {
    ///     q = q.advance(paper.step(k as f64 * h, &q).command, h);
    ///     k += 1;
    /// }
    /// assert!(q.x.hypot(q.y) <= law.arrival_distance() && q.theta.abs() <= law.arrival_heading());
    /// // Pushed 1 cm away after arrival: the printed rule has latched and stays at zero; the
    /// // stateless rule drives the cart back.
    /// let pushed = Pose::new(0.01, 0.0, 0.0);
    /// let t = k as f64 * h;
    /// let step = paper.step(t, &pushed);
    /// assert_eq!((step.phase, step.command), (Phase::Arrived, Default::default()));
    /// assert!(stateless.step(t, &pushed).command.v < 0.0);
    /// # Ok::<(), sordalen::GainsError>(())
    /// ```
    /// Proof: [`proofs::convergence`](crate::proofs::convergence),
    /// [`proofs::closed_loop`](crate::proofs::closed_loop) (eqs. (14)–(16)),
    /// [`proofs::limits`](crate::proofs::limits) §1.
    #[must_use]
    pub fn paper_controller(self) -> PointController<T> {
        PointController {
            law: self,
            limiter: None,
            phase: Phase::Start,
            rule: Rule::Printed(PrintedClock {
                t_last: T::zero(),
                sigma: T::zero(),
                scale_last: T::one(),
            }),
        }
    }
}

/// The rule a [`PointController`] steps.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Rule<T> {
    /// [`PointLaw::command`]'s stateless rule ([`PointLaw::controller`]).
    Stateless,
    /// The printed law with the latched stop-and-align arrival ([`PointLaw::paper_controller`]),
    /// with its clock under limits.
    Printed(PrintedClock<T>),
}

/// The clock σ of the printed rule under limits (proofs/limits.md §1): σ advances by s·Δt over
/// each interval, s the scale of the command held over it, summed as σ ← σ + s·Δt. (The
/// [`Limiter`]'s own clock, t − Σ(1 − s)·Δt, is the same in real arithmetic but not in floating
/// point: this is the printed loop's arithmetic, kept bit for bit.)
#[derive(Debug, Clone, Copy, PartialEq)]
struct PrintedClock<T> {
    /// The caller's time of the last step \[s\].
    t_last: T,
    /// σ at the last step \[s\].
    sigma: T,
    /// The scale of the last command (1 before the first).
    scale_last: T,
}

/// The point law stepped as a [`Controller`], with one of two rules: the stateless rule of
/// [`PointLaw::command`] ([`PointLaw::controller`], the default) or the law as printed with a
/// latched arrival ([`PointLaw::paper_controller`]). At each sample the rule's command at the
/// measured pose is applied after all the law's limits, the acceleration limits taken from the
/// command of the last step (the first step starts from rest). Without limits the default rule's
/// command is [`PointLaw::command`]'s, bit for bit.
///
/// The default rule's arrival is the law's own stateless rule (proofs/point-arrival.md §2): a
/// step is [`Phase::Arrived`] where the pose is within both arrival tolerances (the command is
/// exactly zero), [`Phase::Align`] within the arrival distance, [`Phase::Start`] elsewhere, so a
/// cart pushed away after arrival is driven back. In continuous time ([`Hybrid`]) the same rule is
/// taken at its events, ρ = r and then |θ_e| = the arrival heading.
///
/// The printed rule is eqs. (14)–(15) everywhere ([`PointLaw::shaped_raw_command`]) until the
/// first step (or event) within the arrival distance r; from then it is [`Phase::Align`], v = 0
/// and ω = −k·θ_e (k shaped under an angular acceleration limit), and from the first with
/// |θ_e| ≤ the arrival heading [`Phase::Arrived`], with the command exactly zero, whatever the
/// pose does after (proofs/convergence.md, proofs/closed-loop.md). Under limits its clock σ
/// advances by the limits' scale s·Δt (proofs/limits.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointController<T> {
    law: PointLaw<T>,
    /// Under limits, the last command applied, the time of the last step and the clock σ
    /// ([`Limiter`], proofs/limits.md §1), from rest at the first step; `None` before it, and
    /// without limits. The printed rule keeps its clock in [`Rule::Printed`].
    limiter: Option<Limiter<T>>,
    /// The phase: of the last step in sampled use, of the last event in continuous use; latched
    /// by the printed rule's events.
    phase: Phase,
    /// The rule: stateless, or printed and latched.
    rule: Rule<T>,
}

impl<T: Real> PointController<T> {
    /// The law it steps.
    #[must_use]
    pub const fn law(&self) -> &PointLaw<T> {
        &self.law
    }

    /// Whether it steps the printed rule ([`PointLaw::paper_controller`]) rather than the
    /// stateless one ([`PointLaw::controller`]).
    #[must_use]
    pub const fn is_paper(&self) -> bool {
        matches!(self.rule, Rule::Printed(_))
    }

    /// The printed rule's command at `q`, before the limits: zero once arrived, the alignment
    /// turn once aligning, eqs. (14)–(15) before.
    fn printed_command(&self, q: &Pose<T>) -> Command<T> {
        match self.phase {
            Phase::Arrived => Command::default(),
            Phase::Align => {
                let theta_e = self.law.frame.error(q).theta_e;
                Command {
                    v: T::zero(),
                    omega: -(self.law.heading_gain(theta_e) * theta_e).saturate(),
                }
            }
            _ => self.law.shaped_raw_command(q),
        }
    }

    /// A sampled step of the printed rule: the events whose guards hold at `q` fire first (the
    /// latch), then its command after the limits, the clock advanced by the last scale.
    fn printed_step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        while self.guard(t, q).is_some_and(|g| g <= T::zero()) {
            self.fire(t, q);
        }
        let u = self.printed_command(q);
        let limited = match (&mut self.rule, self.law.limits.is_none()) {
            (Rule::Printed(clock), false) => {
                let first = self.limiter.is_none();
                // The first step starts from rest, over no time, its clock at t.
                let limiter = self.limiter.get_or_insert(Limiter::at_rest(t));
                let (h, _) = limiter.advance(t);
                if first {
                    clock.sigma = t;
                    clock.t_last = t;
                }
                clock.sigma = clock.sigma + clock.scale_last * (t - clock.t_last);
                clock.t_last = t;
                let limited = limiter.apply(&self.law.limits, u, h);
                clock.scale_last = limited.scale;
                limited
            }
            _ => Limited {
                command: u,
                scale: T::one(),
                curvature_kept: true,
            },
        };
        self.step_of(limited.command, self.phase, q, limited)
    }

    /// The phase of the stateless rule at `q_e`.
    fn phase_at(&self, q_e: &ErrorPose<T>) -> Phase {
        if T::norm(q_e.x_e, q_e.y_e) > self.law.arrival_distance {
            Phase::Start
        } else if q_e.theta_e.abs() > self.law.arrival_heading {
            Phase::Align
        } else {
            Phase::Arrived
        }
    }

    fn step_of(
        &self,
        command: Command<T>,
        phase: Phase,
        q: &Pose<T>,
        limited: Limited<T>,
    ) -> Step<T> {
        let z = self.law.circle_map(q);
        Step {
            command,
            index: 1,
            phase,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: limited.scale,
            curvature_kept: limited.curvature_kept,
        }
    }
}

impl<T: Real> Controller<T> for PointController<T> {
    fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        if self.is_paper() {
            return self.printed_step(t, q);
        }
        let u = self.law.unlimited(q);
        let limited = if self.law.limits.is_none() {
            Limited {
                command: u,
                scale: T::one(),
                curvature_kept: true,
            }
        } else {
            // The first step starts from rest, over no time.
            let limiter = self.limiter.get_or_insert(Limiter::at_rest(t));
            let (h, _) = limiter.advance(t);
            limiter.apply(&self.law.limits, u, h)
        };
        self.phase = self.phase_at(&self.law.frame.error(q));
        self.step_of(limited.command, self.phase, q, limited)
    }

    fn arrived(&self) -> bool {
        self.phase == Phase::Arrived
    }

    fn limits(&self) -> &Limits<T> {
        &self.law.limits
    }

    fn clock(&self, t: T) -> T {
        match (self.rule, self.limiter) {
            (Rule::Printed(clock), Some(_)) => {
                clock.sigma + clock.scale_last * (t - clock.t_last).max(T::zero())
            }
            (_, limiter) => limiter.map_or(t, |limiter| limiter.clock(t)),
        }
    }
}

impl<T: Real> Hybrid<T> for PointController<T> {
    fn command_at(&self, _phase_time: T, _t: T, q: &Pose<T>) -> Step<T> {
        let q_e = self.law.frame.error(q);
        let u = match self.phase {
            _ if self.is_paper() => self.printed_command(q),
            Phase::Arrived => Command::default(),
            Phase::Align => Command {
                v: T::zero(),
                omega: -(self.law.shaped(q_e.theta_e).k * q_e.theta_e).saturate(),
            },
            _ => self.law.unlimited(q),
        };
        let none = Limited {
            command: u,
            scale: T::one(),
            curvature_kept: true,
        };
        self.step_of(u, self.phase, q, none)
    }

    fn guard(&self, _t: T, q: &Pose<T>) -> Option<T> {
        let q_e = self.law.frame.error(q);
        match self.phase {
            Phase::Arrived => None,
            Phase::Align => Some(q_e.theta_e.abs() - self.law.arrival_heading),
            // The printed rule's ρ is `hypot`'s, on which its runs' located events depend to the
            // last bit.
            _ if self.is_paper() => Some(q_e.x_e.hypot(q_e.y_e) - self.law.arrival_distance),
            _ => Some(T::norm(q_e.x_e, q_e.y_e) - self.law.arrival_distance),
        }
    }

    fn fire(&mut self, _t: T, _q: &Pose<T>) -> Event {
        if self.phase == Phase::Align {
            self.phase = Phase::Arrived;
            Event::Arrived
        } else {
            self.phase = Phase::Align;
            Event::Aligning
        }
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
