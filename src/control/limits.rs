//! Actuator limits that keep the proofs (proofs/limits.md): |v| ≤ v_max, |ω| ≤ ω_max, and in
//! sampled use |Δv| ≤ a_max·h, |Δω| ≤ α_max·h between samples.
//!
//! A velocity limit is met by **time scaling**: the whole command u = (v, ω) is multiplied by
//! one factor s ∈ (0, 1] ([`Limits::scale`]), so that the curvature ω/v is kept, and the
//! controller's own clock advances by s·Δt instead of Δt. The limited loop then traces the
//! unlimited loop's curve, only slower (proofs/limits.md §1). Per-axis clipping, which the
//! peers use, bends the path instead.
//!
//! An acceleration limit is met by the largest s along the same ray that keeps the command
//! within a_max·h and α_max·h of the previous one; where no point of the ray is within reach
//! (a curvature jump at a line-to-arc switch makes ω jump by v·Δκ) the limits win and the
//! command is the nearest reachable one, per axis ([`Limits::apply`], proofs/limits.md §3).
//! All four limits are hard at every sample.
//!
//! A speed limit that changes while running ([`SpeedLimit`], set on the sequencer with
//! `set_speed_limit`) acts through the same time scaling: its own scale ([`SpeedLimit::scale`])
//! caps the one of the limits ([`Limits::apply_capped`]), and a change of it is blended in over
//! [`SPEED_LIMIT_RAMP`] ([`SpeedRamp`], proofs/limits.md §6–§10).
//!
//! ```
//! use sordalen::{Command, limits::Limits};
//! let limits = Limits::none().with_v_max(0.5)?.with_omega_max(1.0)?;
//! // 2 m/s and 1 rad/s: v binds, both are scaled by 1/4 and the curvature ω/v = 0.5 is kept.
//! let u = limits.apply(Command { v: 2.0, omega: 1.0 }, Command::default(), 0.02);
//! assert_eq!(u.scale, 0.25);
//! assert_eq!(u.command, Command { v: 0.5, omega: 0.25 });
//! # Ok::<(), sordalen::limits::LimitsError>(())
//! ```

use crate::pose::Command;
use crate::real::{self, Real};

/// Why a limit was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum LimitsError {
    /// A limit is NaN, infinite or not > 0.
    #[error("limit {field} must be finite and > 0, got {value}")]
    OutOfRange {
        /// The limit: `v_max`, `omega_max`, `accel_max`, `alpha_max` or `speed_limit`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// A share is NaN, infinite or outside (0, 1].
    #[error("limit {field} must be finite and in (0, 1], got {value}")]
    NotAShare {
        /// The limit: `speed_fraction`.
        field: &'static str,
        /// The rejected value.
        value: f64,
    },
}

/// Actuator limits, each optional: speed v_max \[m/s\], turn rate ω_max \[rad/s\], linear
/// acceleration a_max \[m/s²\] and angular acceleration α_max \[rad/s²\]. [`Limits::none`], the
/// default, limits nothing, and a controller given it behaves bit for bit as one without limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Limits<T> {
    v_max: Option<T>,
    omega_max: Option<T>,
    accel_max: Option<T>,
    alpha_max: Option<T>,
}

/// A command after the limits ([`Limits::apply`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limited<T> {
    /// The command to apply, within every limit.
    pub command: Command<T>,
    /// The time scale s ∈ \[0, 1\]: the command is s times the desired one where the curvature
    /// is kept; the controller's clock advances by s·Δt over the next sample.
    pub scale: T,
    /// Whether the command is s times the desired one (false only where an acceleration limit
    /// and the curvature conflict, and the limits won).
    pub curvature_kept: bool,
}

impl<T> Limited<T> {
    /// Whether any limit changed the command.
    #[must_use]
    pub fn is_active(&self) -> bool
    where
        T: Real,
    {
        self.scale < T::one() || !self.curvature_kept
    }
}

/// "Apply the limits and remember the command", the state a controller keeps to step under
/// [`Limits`] at the samples of a loop (proofs/limits.md §1–§3): the last command applied (the
/// reference of the acceleration limits; zero at the start, the cart at rest), the caller's time
/// of the last step, and the clock σ that the velocity scaling slows, σ = t − Σ(1 − s)·Δt with
/// the scale s of each command held until the next step. The sequencer and the point law's
/// controller ([`crate::law::PointController`]) both step through it; without limits they do not
/// use it (their clock is t itself).
///
/// ```
/// use sordalen::{Command, limits::{Limiter, Limits}};
/// let limits = Limits::none().with_v_max(0.5)?;
/// let mut limiter = Limiter::at_rest(0.0);
/// let (dt, sigma) = limiter.advance(0.0);
/// let u = limiter.apply(&limits, Command { v: 1.0, omega: 0.0 }, dt);
/// assert_eq!((u.scale, u.command.v, sigma), (0.5, 0.5, 0.0));
/// // Over the next 0.1 s the cart ran at half the law's speed: its clock moved 0.05 s.
/// assert_eq!(limiter.clock(0.1), 0.05);
/// assert_eq!(limiter.advance(0.1), (0.1, 0.05));
/// # Ok::<(), sordalen::limits::LimitsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limiter<T> {
    /// The last command applied, after the limits (zero before the first: the cart at rest).
    previous: Command<T>,
    /// The caller's time of the last step \[s\] (the start before the first).
    t_last: T,
    /// The time \[s\] by which the clock σ is behind the caller's t at the last step: the sum
    /// of (1 − s)·Δt over the steps so far.
    lag: T,
    /// The time scale of the last command (1 before the first).
    scale_last: T,
}

impl<T: Real> Limiter<T> {
    /// At rest at the caller's time `start` \[s\]: the first step's interval runs from it, and
    /// the clock is t until a command is scaled.
    #[must_use]
    pub fn at_rest(start: T) -> Self {
        Self {
            previous: Command::default(),
            t_last: start,
            lag: T::zero(),
            scale_last: T::one(),
        }
    }

    /// Continuing a run that stepped without a limiter: the last step at the caller's time
    /// `t_last` \[s\] applied `previous`, and the clock was t itself so far (no time lost to
    /// scaling). `Limiter::continuing(start, Command::default())` is [`Limiter::at_rest`]`(start)`.
    #[must_use]
    pub fn continuing(t_last: T, previous: Command<T>) -> Self {
        let finite = previous.v.is_finite() && previous.omega.is_finite();
        Self {
            previous: if finite { previous } else { Command::default() },
            ..Self::at_rest(t_last)
        }
    }

    /// A step at the caller's time `t` \[s\]: the interval Δt since the last step (0 should
    /// the time go backwards or be NaN), and the clock σ at `t`. Over that interval the cart
    /// moved at s times the law's command, so the clock moved s·Δt (proofs/limits.md §2).
    #[inline]
    pub fn advance(&mut self, t: T) -> (T, T) {
        let dt = (t - self.t_last).max(T::zero());
        self.lag = self.lag + (T::one() - self.scale_last) * dt;
        self.t_last = t;
        (dt, t - self.lag)
    }

    /// The `desired` command after `limits` ([`Limits::apply`]), from the last command applied
    /// over the interval `dt` of [`Limiter::advance`]; a finite result is remembered as the last
    /// command, and its scale as the clock's rate until the next step.
    #[inline]
    pub fn apply(&mut self, limits: &Limits<T>, desired: Command<T>, dt: T) -> Limited<T> {
        let limited = limits.apply(desired, self.previous, dt);
        self.remember(limited)
    }

    /// [`Limiter::apply`] under the further scale cap `cap` ([`Limits::apply_capped`]): the
    /// step of a controller under a speed limit.
    #[inline]
    pub fn apply_capped(
        &mut self,
        limits: &Limits<T>,
        desired: Command<T>,
        dt: T,
        cap: T,
    ) -> Limited<T> {
        let limited = limits.apply_capped(desired, self.previous, dt, cap);
        self.remember(limited)
    }

    /// `limited` remembered: a finite command as the last applied, its scale as the clock's rate.
    #[inline]
    fn remember(&mut self, limited: Limited<T>) -> Limited<T> {
        if limited.command.v.is_finite() && limited.command.omega.is_finite() {
            self.previous = limited.command;
        }
        self.scale_last = limited.scale;
        limited
    }

    /// The clock σ \[s\] at the caller's time `t` (the time of a step to come, or of the last
    /// one): t less the time lost to scaling, Σ(1 − s)·Δt, with the last command's scale held
    /// from the last step to `t`.
    #[must_use]
    pub fn clock(&self, t: T) -> T {
        let dt = (t - self.t_last).max(T::zero());
        t - (self.lag + (T::one() - self.scale_last) * dt)
    }

    /// The last command applied, after the limits (zero before the first).
    #[must_use]
    pub fn previous(&self) -> Command<T> {
        self.previous
    }
}

impl<T: Real> Limits<T> {
    /// No limits.
    #[must_use]
    pub const fn none() -> Self {
        Self {
            v_max: None,
            omega_max: None,
            accel_max: None,
            alpha_max: None,
        }
    }

    fn checked(field: &'static str, value: T) -> Result<Option<T>, LimitsError> {
        real::positive(field, value)
            .map(Some)
            .map_err(|e| LimitsError::OutOfRange {
                field: e.field,
                value: e.value,
            })
    }

    /// These limits with |v| ≤ `v_max` \[m/s\], finite and > 0.
    pub fn with_v_max(self, v_max: T) -> Result<Self, LimitsError> {
        Ok(Self {
            v_max: Self::checked("v_max", v_max)?,
            ..self
        })
    }

    /// These limits with |ω| ≤ `omega_max` \[rad/s\], finite and > 0.
    pub fn with_omega_max(self, omega_max: T) -> Result<Self, LimitsError> {
        Ok(Self {
            omega_max: Self::checked("omega_max", omega_max)?,
            ..self
        })
    }

    /// These limits with |Δv| ≤ `accel_max`·h between samples h apart \[m/s²\], finite and > 0.
    pub fn with_accel_max(self, accel_max: T) -> Result<Self, LimitsError> {
        Ok(Self {
            accel_max: Self::checked("accel_max", accel_max)?,
            ..self
        })
    }

    /// These limits with |Δω| ≤ `alpha_max`·h between samples h apart \[rad/s²\], finite and > 0.
    pub fn with_alpha_max(self, alpha_max: T) -> Result<Self, LimitsError> {
        Ok(Self {
            alpha_max: Self::checked("alpha_max", alpha_max)?,
            ..self
        })
    }

    /// v_max \[m/s\], if limited.
    #[must_use]
    pub const fn v_max(&self) -> Option<T> {
        self.v_max
    }

    /// ω_max \[rad/s\], if limited.
    #[must_use]
    pub const fn omega_max(&self) -> Option<T> {
        self.omega_max
    }

    /// a_max \[m/s²\], if limited.
    #[must_use]
    pub const fn accel_max(&self) -> Option<T> {
        self.accel_max
    }

    /// α_max \[rad/s²\], if limited.
    #[must_use]
    pub const fn alpha_max(&self) -> Option<T> {
        self.alpha_max
    }

    /// Whether nothing is limited.
    #[must_use]
    pub fn is_none(&self) -> bool {
        self.v_max.is_none()
            && self.omega_max.is_none()
            && self.accel_max.is_none()
            && self.alpha_max.is_none()
    }

    /// Whether an acceleration limit is set (these need the previous command: sampled use).
    #[must_use]
    pub fn limits_acceleration(&self) -> bool {
        self.accel_max.is_some() || self.alpha_max.is_some()
    }

    /// The heading gain to use for a heading error `e` \[rad\] with the gain `k` \[1/s\]: k, or
    /// under an angular acceleration limit min(k, √(α_max/|e|)), so that the turn k_eff·|e| it asks
    /// for is at most √(α_max|e|), the rate from which α_max/2 brakes it to rest exactly at
    /// e = 0 (proofs/limits.md §3). Without the limit a slow slew lags a fast heading loop into a
    /// limit cycle: with k = 3.65 s⁻¹ and α_max = 0.5 rad/s² a cart at its goal swung by ±2.2 rad
    /// for ever. k itself without α_max, for e = 0, and for a non-finite e.
    #[must_use]
    pub fn heading_gain(&self, k: T, e: T) -> T {
        match self.alpha_max {
            Some(a) if e != T::zero() && e.is_finite() && k * k * e.abs() > a => {
                (a / e.abs()).sqrt().min(k)
            }
            _ => k,
        }
    }

    /// The time scale of the velocity limits for the command `u`:
    /// s = min(1, v_max/|v|, ω_max/|ω|) ∈ (0, 1] (proofs/limits.md §1). 1 for a non-finite
    /// command, which no scale makes finite.
    #[must_use]
    pub fn scale(&self, u: Command<T>) -> T {
        let one = T::one();
        let axis = |x: T, max: Option<T>| match max {
            Some(m) if x.abs() > m => m / x.abs(),
            _ => one,
        };
        let s = axis(u.v, self.v_max).min(axis(u.omega, self.omega_max));
        if s.is_finite() && s > T::zero() {
            s
        } else {
            one
        }
    }

    /// The velocity limits alone, for continuous-time use: s·`desired` with s =
    /// [`Limits::scale`]`(desired)`. A non-finite command (from a non-finite pose) passes
    /// unchanged, here and in [`Limits::apply`].
    #[must_use]
    pub fn limit_velocity(&self, desired: Command<T>) -> Limited<T> {
        self.limit_velocity_capped(desired, T::one())
    }

    /// [`Limits::limit_velocity`] with the scale at most `cap` ∈ (0, 1] as well (a speed limit's
    /// scale, [`SpeedRamp::advance`]): s = min([`Limits::scale`]`(desired)`, `cap`). A `cap` that
    /// is NaN or outside (0, 1] caps nothing.
    #[must_use]
    pub fn limit_velocity_capped(&self, desired: Command<T>, cap: T) -> Limited<T> {
        let s = self.scale(desired).min(valid_cap(cap));
        let command = if s == T::one() {
            desired
        } else {
            self.clamp_velocity(Command {
                v: desired.v * s,
                omega: desired.omega * s,
            })
        };
        Limited {
            command,
            scale: s,
            curvature_kept: true,
        }
    }

    /// `u` held within the velocity limits, per axis: the last guard that makes them hard
    /// whatever rounding did before.
    fn clamp_velocity(&self, u: Command<T>) -> Command<T> {
        let clamp = |x: T, max: Option<T>| match max {
            Some(m) => x.max(-m).min(m),
            None => x,
        };
        Command {
            v: clamp(u.v, self.v_max),
            omega: clamp(u.omega, self.omega_max),
        }
    }

    /// The command to apply for the `desired` one when `previous` was applied over the last `h`
    /// seconds (proofs/limits.md §1, §3).
    ///
    /// The scale is the largest s ≤ [`Limits::scale`]`(desired)` that keeps s·desired within
    /// a_max·h and α_max·h of `previous`. Where no s ∈ \[0, 1\] does, the command is s·desired
    /// with the velocity scale, moved per axis to the nearest value within reach of `previous`,
    /// and `curvature_kept` is false; its `scale` is then the ratio of the applied to the
    /// desired speed (of the turn rate for a turn on the spot), in \[0, 1\]. Without acceleration
    /// limits `previous` and `h` are not used; an `h` that is NaN or ≤ 0 allows no change. The
    /// result is within v_max and ω_max always, and within reach of a `previous` that was itself
    /// within them.
    #[must_use]
    pub fn apply(&self, desired: Command<T>, previous: Command<T>, h: T) -> Limited<T> {
        self.apply_capped(desired, previous, h, T::one())
    }

    /// [`Limits::apply`] under a further cap `cap` ∈ (0, 1] on the scale (a speed limit's scale,
    /// [`SpeedRamp::advance`]; proofs/limits.md §7). The scales within reach of `previous` are
    /// those of [`Limits::apply`], an interval \[lo, hi\] that does not depend on `cap`; the
    /// scale is the one of them nearest `cap`, max(lo, min(`cap`, hi)): `cap` itself where it is
    /// within reach, hi where hi < `cap`, and lo, the slowest reachable command on the ray, where
    /// the acceleration limits cannot slow the cart down to `cap` at this sample. So the
    /// curvature is kept at exactly the samples at which [`Limits::apply`] keeps it; where it
    /// is not, the command is min(`cap`, s(u))·u moved per axis into reach. Without acceleration
    /// limits the scale is min(s(u), `cap`) ([`Limits::limit_velocity_capped`]). With `cap` = 1
    /// this is [`Limits::apply`], bit for bit; a `cap` that is NaN or outside (0, 1] caps
    /// nothing.
    #[must_use]
    pub fn apply_capped(
        &self,
        desired: Command<T>,
        previous: Command<T>,
        h: T,
        cap: T,
    ) -> Limited<T> {
        let zero = T::zero();
        let cap = valid_cap(cap);
        let s_vel = self.scale(desired);
        let scaled = |s: T| Command {
            v: desired.v * s,
            omega: desired.omega * s,
        };
        if !(self.limits_acceleration() && desired.v.is_finite() && desired.omega.is_finite()) {
            return self.limit_velocity_capped(desired, cap);
        }
        // No time (or a NaN or negative period): no change.
        let h = if h > zero { h } else { zero };
        let reach = |max: Option<T>| max.map(|m| m * h);
        let (dv, dw) = (reach(self.accel_max), reach(self.alpha_max));
        // The scales s with |s·d − p| ≤ r on one axis: an interval, or none.
        let interval = |d: T, p: T, r: Option<T>| -> Option<(T, T)> {
            let Some(r) = r else {
                return Some((T::neg_infinity(), T::infinity()));
            };
            if d == zero {
                return (p.abs() <= r).then_some((T::neg_infinity(), T::infinity()));
            }
            let (a, b) = ((p - r) / d, (p + r) / d);
            Some((a.min(b), a.max(b)))
        };
        let feasible = interval(desired.v, previous.v, dv)
            .zip(interval(desired.omega, previous.omega, dw))
            .map(|((a0, b0), (a1, b1))| (a0.max(a1).max(zero), b0.min(b1).min(s_vel)))
            .filter(|(lo, hi)| lo <= hi);
        if let Some((lo, hi)) = feasible {
            // The reachable scale nearest the cap (hi itself for a cap of 1).
            let s = hi.min(cap).max(lo);
            // (p + r)/d can be −0.0: the scale is reported as +0.
            let s = if s == zero { zero } else { s };
            let command = self.clamp_velocity(self.clamp_reach(scaled(s), previous, dv, dw));
            return Limited {
                command,
                scale: s,
                curvature_kept: true,
            };
        }
        let command =
            self.clamp_velocity(self.clamp_reach(scaled(s_vel.min(cap)), previous, dv, dw));
        let ratio = |applied: T, wanted: T| (applied / wanted).max(zero).min(T::one());
        let scale = if desired.v != zero {
            ratio(command.v, desired.v)
        } else if desired.omega != zero {
            ratio(command.omega, desired.omega)
        } else {
            T::one()
        };
        Limited {
            command,
            scale: if scale.is_finite() { scale } else { T::one() },
            curvature_kept: false,
        }
    }

    /// `u` moved per axis to within `dv` and `dw` of `previous` (the rounding of s·d can leave it
    /// an ulp outside).
    fn clamp_reach(
        &self,
        u: Command<T>,
        previous: Command<T>,
        dv: Option<T>,
        dw: Option<T>,
    ) -> Command<T> {
        let clamp = |x: T, p: T, r: Option<T>| match r {
            Some(r) => x.max(p - r).min(p + r),
            None => x,
        };
        Command {
            v: clamp(u.v, previous.v, dv),
            omega: clamp(u.omega, previous.omega, dw),
        }
    }
}

/// A scale cap in (0, 1] as given, or 1 (no cap) for one that is NaN or outside it.
#[inline]
fn valid_cap<T: Real>(cap: T) -> T {
    if cap > T::zero() && cap <= T::one() {
        cap
    } else {
        T::one()
    }
}

/// The time \[s\] of the caller's clock over which a change of [`SpeedLimit`] is blended in
/// ([`SpeedRamp`], proofs/limits.md §8): the blend's weight r rises by Δt/`SPEED_LIMIT_RAMP` at a
/// step Δt after the last, so that the change moves v by at most (Δt/`SPEED_LIMIT_RAMP`)·|v| of
/// the law's command at one sample, on top of what the law's own change does through the limits.
pub const SPEED_LIMIT_RAMP: f64 = 1.0;

/// A speed limit that may change while running, as a navigation stack sets one (nav2's
/// `setSpeedLimit(limit, percentage)`), given to the sequencer with `set_speed_limit`
/// (proofs/limits.md §6–§10). It acts as the velocity limits do, by one scale g ∈ (0, 1] on the
/// whole command u = (v, ω) of the law ([`SpeedLimit::scale`]), which keeps the curvature and
/// slows the sequencer's clock to g; combined with the [`Limits`] by the smaller of the two
/// scales ([`Limits::apply_capped`]).
///
/// ```
/// use sordalen::{Command, limits::SpeedLimit};
/// let u = Command { v: 0.8, omega: 0.4 };
/// assert_eq!(SpeedLimit::Absolute(0.2).scale(u), 0.25); // |v| ≤ 0.2: (0.2, 0.1)
/// assert_eq!(SpeedLimit::Fraction(0.5).scale(u), 0.5); // every speed halved: (0.4, 0.2)
/// assert_eq!(SpeedLimit::<f64>::None.scale(u), 1.0);
/// assert!(SpeedLimit::Fraction(1.5).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SpeedLimit<T> {
    /// No speed limit: the scale is 1.
    #[default]
    None,
    /// |v| ≤ this \[m/s\], finite and > 0, like a v_max that can change: the scale
    /// min(1, c/|v|), with ω scaled by it too. At rest (v = 0, a stand-still, a turn on the spot)
    /// it scales nothing.
    Absolute(T),
    /// Every speed of the run times p, finite and in (0, 1]: the law's whole command, the path's
    /// speeds and its turn rates, the turns on the spot included, is multiplied by p before the
    /// [`Limits`], which then bind where they ask for less (min(p, s(u))·u). The clock then runs
    /// at most at the rate p: a stand-still of T seconds lasts T/p.
    Fraction(T),
}

impl<T: Real> SpeedLimit<T> {
    /// This limit if its value is valid: `Absolute(c)` with c finite and > 0
    /// ([`LimitsError::OutOfRange`], field `speed_limit`), `Fraction(p)` with p finite and in
    /// (0, 1] ([`LimitsError::NotAShare`], field `speed_fraction`).
    pub fn validate(self) -> Result<Self, LimitsError> {
        match self {
            Self::None => Ok(self),
            Self::Absolute(c) => real::positive("speed_limit", c)
                .map(Self::Absolute)
                .map_err(|e| LimitsError::OutOfRange {
                    field: e.field,
                    value: e.value,
                }),
            Self::Fraction(p) => real::check(
                "speed_fraction",
                p,
                p > T::zero() && p <= T::one(),
                "(0, 1]",
            )
            .map(Self::Fraction)
            .map_err(|e| LimitsError::NotAShare {
                field: e.field,
                value: e.value,
            }),
        }
    }

    /// The scale g ∈ (0, 1] of this limit for the law's command `u`: 1 for `None`,
    /// min(1, c/|v|) for `Absolute(c)`, p for `Fraction(p)` (proofs/limits.md §6). 1 for a
    /// non-finite speed, and for a value that [`SpeedLimit::validate`] rejects.
    #[must_use]
    pub fn scale(&self, u: Command<T>) -> T {
        let one = T::one();
        let s = match *self {
            Self::None => one,
            Self::Absolute(c) if u.v.abs() > c => c / u.v.abs(),
            Self::Absolute(_) => one,
            Self::Fraction(p) => p,
        };
        valid_cap(s)
    }
}

/// A speed limit and the blend of its last change (proofs/limits.md §8): the state a controller
/// keeps to step under a [`SpeedLimit`] that changes while running.
///
/// It holds the rule in force `to`, the rule `from` it is blended from, the weight r ∈ \[0, 1\]
/// of the blend and the scale of the last step. At each step r rises by Δt/[`SPEED_LIMIT_RAMP`]
/// (to at most 1) and the scale for the law's command u is
/// g = g_from(u) + r·(g_to(u) − g_from(u)) (held between the two), and g_to(u) once r = 1. A
/// change made at r = 1 blends from the rule in force; a change made during a blend blends from
/// `Fraction(g)` with g the scale of the last step, where the blend stood. Setting the rule that
/// is in force or being blended to changes nothing.
///
/// ```
/// use sordalen::{Command, limits::{SPEED_LIMIT_RAMP, SpeedLimit, SpeedRamp}};
/// let u = Command { v: 1.0, omega: 0.0 };
/// let mut ramp = SpeedRamp::new();
/// ramp.set(SpeedLimit::Fraction(0.5))?;
/// // A quarter of the ramp later the scale is a quarter of the way from 1 to 0.5.
/// assert_eq!(ramp.advance(SPEED_LIMIT_RAMP / 4.0, u), 0.875);
/// assert_eq!(ramp.advance(SPEED_LIMIT_RAMP, u), 0.5);
/// assert!(!ramp.ramping());
/// # Ok::<(), sordalen::limits::LimitsError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedRamp<T> {
    /// The rule blended from.
    from: SpeedLimit<T>,
    /// The rule in force once the blend is done.
    to: SpeedLimit<T>,
    /// The weight r ∈ \[0, 1\] of `to` in the blend.
    weight: T,
    /// The scale of the last step (1 before the first).
    last: T,
}

impl<T: Real> Default for SpeedRamp<T> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real> SpeedRamp<T> {
    /// No speed limit, no blend.
    #[must_use]
    pub fn new() -> Self {
        Self {
            from: SpeedLimit::None,
            to: SpeedLimit::None,
            weight: T::one(),
            last: T::one(),
        }
    }

    /// The rule in force, or being blended to.
    #[must_use]
    pub fn limit(&self) -> SpeedLimit<T> {
        self.to
    }

    /// Whether a change is being blended in (r < 1).
    #[must_use]
    pub fn ramping(&self) -> bool {
        self.weight < T::one()
    }

    /// The weight r ∈ \[0, 1\] of the rule set in the blend.
    #[must_use]
    pub fn weight(&self) -> T {
        self.weight
    }

    /// The scale of the last step ([`SpeedRamp::advance`]; 1 before the first).
    #[must_use]
    pub fn last_scale(&self) -> T {
        self.last
    }

    /// Sets the rule `limit` ([`SpeedLimit::validate`]; an invalid one changes nothing): the
    /// blend restarts at r = 0 from the rule in force, or, during a blend, from `Fraction` of the
    /// last step's scale. A no-op for the rule already set.
    pub fn set(&mut self, limit: SpeedLimit<T>) -> Result<(), LimitsError> {
        let limit = limit.validate()?;
        if limit == self.to {
            return Ok(());
        }
        self.from = if self.ramping() {
            SpeedLimit::Fraction(self.last)
        } else {
            self.to
        };
        self.to = limit;
        self.weight = T::zero();
        Ok(())
    }

    /// The scale at the weight `r` for the law's command `u`: the blend of §8, held between
    /// g_from(u) and g_to(u) against rounding; g_to(u) at r ≥ 1.
    #[must_use]
    pub fn scale_at(&self, r: T, u: Command<T>) -> T {
        let to = self.to.scale(u);
        if r >= T::one() {
            return to;
        }
        let from = self.from.scale(u);
        (from + r * (to - from)).max(from.min(to)).min(from.max(to))
    }

    /// A step Δt = `dt` \[s\] after the last (the caller's clock): r rises by
    /// Δt/[`SPEED_LIMIT_RAMP`] to at most 1, and the scale for the law's command `u` is returned
    /// and remembered. A `dt` that is NaN or negative counts as 0.
    #[inline]
    pub fn advance(&mut self, dt: T, u: Command<T>) -> T {
        if self.ramping() {
            let dt = dt.max(T::zero());
            self.weight = (self.weight + dt / T::lit(SPEED_LIMIT_RAMP)).min(T::one());
        }
        self.last = self.scale_at(self.weight, u);
        self.last
    }
}
