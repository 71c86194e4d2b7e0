//! The Section III state machine: the index I of the point of attraction, the time τ since the
//! last switch, and the speed law of each phase, with ω = −b2 v − kα (eq. (17)) throughout.
//!
//! [`Sequencer::step`] is the sampled-data entry point: call it at every sample with the time and
//! the measured pose, apply the returned command until the next sample. It is O(1), allocates
//! nothing and never panics on finite input.

use crate::circle;
#[cfg(doc)]
use crate::controller::Hybrid;
pub use crate::controller::{Event, Phase, Step, Switch};
use crate::frame::{ErrorPose, Frame};
use crate::law::{Gains, arrival_floor};
use crate::limits::{Limiter, Limits, LimitsError, SpeedLimit, SpeedRamp};
use crate::path::{Leg, PathBase, Waypoint};
use crate::pose::{Command, Pose};
use crate::real::Real;

mod config;
mod hybrid;
mod profile;
mod step;
mod window;

pub use config::{
    Config, ConfigError, NOISE_TOLERANCE_SIGMAS, NOISE_WINDOW_SAMPLES, NOISE_WINDOW_TIME,
    ProfileFrom, SpeedScale, TerminalLaw,
};
use profile::leg_phase;
pub use profile::{cruise_factor, cubic};
use window::Window;

/// The path-following controller of Section III.
///
/// ```
/// use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, sequencer::{Config, Phase}};
/// use core::f64::consts::FRAC_PI_2;
/// let gains = Gains::new(2.0, 2.0)?;
/// let legs = [
///     Waypoint::new(Pose::new(1.0, 1.0, FRAC_PI_2), 0.0, 0.001),
///     Waypoint::new(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.01),
/// ];
/// let path = Path::new(&legs, Pose::new(2.0, 3.0, 0.0), gains)?;
/// let mut seq = Sequencer::new(path, Config::default())?;
/// let (mut q, h) = (Pose::new(0.9, 0.9, 0.5), 1e-3);
/// for k in 0..60_000 {
///     let step = seq.step(k as f64 * h, &q);
///     q = q.advance(step.command, h);
/// }
/// assert_eq!(seq.phase(), Phase::Arrived);
/// assert!((q.x - 2.0).hypot(q.y - 3.0) < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
/// Proof: [`proofs::sequencer`](crate::proofs::sequencer) (Section III; the default rules [`proofs::profiles`](crate::proofs::profiles); noise [`proofs::noise`](crate::proofs::noise)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequencerBase<S, T> {
    /// The path, and with it the gains it was validated for: their only source.
    path: PathBase<S, T>,
    config: Config<T>,
    /// The arrival distance in use: `config.arrival_distance`, or the floor of p_n if larger.
    arrival_distance: T,
    /// I, 1-based.
    index: usize,
    /// The frame of p_I.
    frame: Frame<T>,
    /// The time t^I of the last switch \[s\] (0 for I = 1).
    t_switch: T,
    /// The leg I as driven (its profile fitted at the switch), for I ≥ 2.
    leg: Option<Leg<T>>,
    /// Whether p_I is a stop left only at rest (proofs/profiles.md §3).
    wait_for_rest: bool,
    /// Under [`ProfileFrom::Switch`], g = (v(t⁻) − v(t⁺))/a(t⁺) for a leg that enters a
    /// feedback law at its switch: the law is given g·a·e^{−λτ} more (g·b1·a·e^{−λτ} under
    /// `bump_b1`), which makes up the jump and vanishes with a (proofs/profiles.md §2). 0
    /// otherwise.
    bump: T,
    /// Under [`ProfileFrom::Switch`], v(t⁻) − v(t⁺) for a leg that enters a feedback law at its
    /// switch moving away from p_I: added back as bump_v·e^{−μτ} (proofs/profiles.md §2). 0
    /// otherwise.
    bump_v: T,
    /// μ = max(λ, |bump_v|/|a(t⁺)|) \[1/s\], the decay rate of `bump_v`: the bump then moves the
    /// cart at most |bump_v|/μ ≤ |a(t⁺)| further away.
    bump_rate: T,
    /// Whether `bump` multiplies b1·a instead of a: the law's own shape, for a switch facing away
    /// from p_I with a speed towards it (proofs/profiles.md §2 (c)).
    bump_b1: bool,
    /// direction·x_e about p_I at the previous sample, for the crossing rule.
    prev_along: Option<T>,
    /// The time of the last step \[s\].
    t_last: T,
    /// The speed of the last command \[m/s\] (0 before the first).
    v_last: T,
    /// Without a limiter, the turn rate of the last command \[rad/s\] (0 before the first): with
    /// `v_last`, the command a speed limit set later starts its limiter from.
    omega_last: T,
    /// Within the arrival distance of p_n (latched).
    aligning: bool,
    /// At p_n (latched).
    arrived: bool,
    /// The arrival window open (proofs/noise.md §2): the cart held still, the measured poses
    /// summed.
    window: Option<Window<T>>,
    /// The mean measured error about p_n that an arrival window decided arrival on.
    decided: Option<ErrorPose<T>>,
    /// After a failed arrival window, the time before which no window opens: the approach or
    /// the turn runs for at least the window's length between two windows.
    hold: Option<T>,
    /// On the terminal leg, within the final approach of [`NEAR_RADII`] arrival distances of p_n
    /// and on its axis, with hysteresis: decided at every sample in sampled use (proofs/noise.md
    /// §5), entered and left at located events in continuous use (proofs/simulator.md §2).
    near: bool,
    /// The actuator limits (proofs/limits.md); none by default.
    limits: Limits<T>,
    /// Under limits, the last command applied, the caller's time of the last step and the
    /// sequencer's clock σ ([`Limiter`]), from rest at t = 0; untouched without limits (the last
    /// command applied then reads zero).
    limiter: Limiter<T>,
    /// The speed limit and the blend of its last change (proofs/limits.md §6–§10), once one has
    /// been set ([`Sequencer::set_speed_limit`]); `None` before, when the step is the one of
    /// the sequencer without it.
    speed: Option<SpeedRamp<T>>,
    /// Under [`ProfileFrom::Switch`], the turn cap W of the current leg \[rad/s\]: a speed term
    /// that does not vanish with a (a profile, the overrun, a blend from speed) is held to
    /// |b2·v| ≤ W, so that a cart beside p_I does not circle it (proofs/profiles.md §8). +MAX
    /// (no cap) otherwise.
    turn_cap: T,
    /// Under [`ProfileFrom::Switch`], the speed scale V \[m/s\] ([`SpeedScale`]): a command with
    /// |v| > V is scaled by V/|v|, v and ω together (proofs/profiles.md §10). +MAX (none)
    /// otherwise.
    speed_cap: T,
}

/// The stop gain G = (B + 2)·γ \[1/s\] (proofs/profiles.md §8): into a stop left only at rest
/// the speed terms that do not vanish with a are held to |v| ≤ G·|a|, so that
/// |b2·v| ≤ G·|b2·a| ≤ (B + 2)γπ, within the floor of every leg's turn cap.
#[must_use]
pub fn stop_gain<T: Real>(gamma: T) -> T {
    (circle::b1_bound::<T>() + T::lit(2.0)) * gamma
}

/// A sequencer on a path that borrows its waypoints: allocation-free, for any storage the caller
/// keeps alive.
pub type Sequencer<'a, T> = SequencerBase<&'a [Waypoint<T>], T>;

/// A sequencer that owns its path (feature `alloc`), so that a controller struct can hold it.
///
/// ```
/// use sordalen::{Gains, Pose, Waypoint, path::OwnedPath, sequencer::{Config, OwnedSequencer}};
/// struct Controller {
///     seq: OwnedSequencer<f64>, // no lifetime: the struct owns the waypoints
/// }
/// let gains = Gains::new(2.0, 2.0)?;
/// let legs = vec![Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.0, 0.001)];
/// let path = OwnedPath::new(legs, Pose::new(1.0, 0.0, 0.0), gains)?;
/// let mut c = Controller { seq: OwnedSequencer::new(path, Config::default())? };
/// assert_eq!(c.seq.gains().gamma(), 2.0);
/// let _ = c.seq.step(0.0, &Pose::new(0.0, 0.0, 0.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[cfg(feature = "alloc")]
pub type OwnedSequencer<T> = SequencerBase<alloc::vec::Vec<Waypoint<T>>, T>;

impl<S: AsRef<[Waypoint<T>]>, T: Real> SequencerBase<S, T> {
    /// The sequencer at I = 1, t = 0, driving `path` with the gains it was validated for.
    pub fn new(path: PathBase<S, T>, config: Config<T>) -> Result<Self, ConfigError> {
        config.validate()?;
        let zero = T::zero();
        let arrival_distance = config.arrival_distance.max(arrival_floor(&path.goal()));
        let frame = Frame::new(path.pose(1).unwrap_or(path.goal()));
        let mut seq = Self {
            path,
            config,
            arrival_distance,
            index: 1,
            frame,
            t_switch: zero,
            leg: None,
            wait_for_rest: false,
            bump: zero,
            bump_v: zero,
            bump_rate: config.lambda_start,
            bump_b1: false,
            prev_along: None,
            t_last: zero,
            v_last: zero,
            omega_last: zero,
            aligning: false,
            arrived: false,
            window: None,
            decided: None,
            hold: None,
            near: false,
            limits: Limits::none(),
            limiter: Limiter::at_rest(zero),
            speed: None,
            turn_cap: T::max_value(),
            speed_cap: T::max_value(),
        };
        seq.wait_for_rest = seq.stop_needs_rest();
        seq.speed_cap = seq.resolve_speed_cap();
        Ok(seq)
    }

    /// The speed scale V in use \[m/s\] (proofs/profiles.md §10), if any.
    #[must_use]
    pub fn speed_scale(&self) -> Option<T> {
        (self.speed_cap < T::max_value()).then_some(self.speed_cap)
    }

    /// The same sequencer with actuator `limits` (proofs/limits.md). A command that exceeds a
    /// velocity limit is scaled by one factor s ∈ (0, 1], which keeps its curvature, and the
    /// sequencer's own clock σ (the τ of every profile, the λ-terms, the overrun) advances by
    /// s·Δt instead of Δt, so that the limited loop traces the curve of the unlimited one, only
    /// slower. Acceleration limits keep the command within a_max·h and α_max·h of the last one
    /// ([`Limits::apply`]); the first step starts from rest. With [`Limits::none`] the
    /// sequencer is bit for bit the unlimited one.
    ///
    /// [`Sequencer::step`] takes the caller's time t and keeps σ itself. The continuous-time
    /// entry points ([`Hybrid::command_at`], [`Hybrid::guard`], [`Hybrid::fire`],
    /// [`Hybrid::next_breakpoint`]) take σ, and return the unlimited command: the integrator
    /// scales it by [`Limits::scale`] and advances σ at the rate s (proofs/limits.md §2).
    ///
    /// ```
    /// use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, limits::Limits, sequencer::Config};
    /// let gains = Gains::new(2.0, 2.0)?;
    /// let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.0, 0.001)];
    /// let path = Path::new(&legs, Pose::new(3.0, 0.0, 0.0), gains)?;
    /// let limits = Limits::none().with_v_max(0.3)?.with_omega_max(0.5)?.with_accel_max(0.5)?;
    /// let mut seq = Sequencer::new(path, Config::default())?.with_limits(limits);
    /// let (mut q, h, mut last) = (Pose::new(0.0, -0.2, 0.0), 0.02, 0.0);
    /// for k in 0..3_000 {
    ///     let u = seq.step(k as f64 * h, &q).command;
    ///     assert!(u.v.abs() <= 0.3 && u.omega.abs() <= 0.5);
    ///     assert!((u.v - last).abs() <= 0.5 * h * (1.0 + 1e-12));
    ///     last = u.v;
    ///     q = q.advance(u, h);
    /// }
    /// assert!(seq.arrived() && (q.x - 3.0).hypot(q.y) < 1e-6);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[must_use]
    pub fn with_limits(self, limits: Limits<T>) -> Self {
        Self { limits, ..self }
    }

    /// The actuator limits.
    #[must_use]
    pub fn limits(&self) -> &Limits<T> {
        &self.limits
    }

    /// The sequencer's clock σ \[s\] at the caller's time `t` (the time of a step to come, or
    /// of the last one): t itself without limits; under limits t less the time lost to scaling,
    /// Σ(1 − s)·Δt, with the last command's scale held from the last step to `t`.
    #[must_use]
    pub fn clock(&self, t: T) -> T {
        if !self.limited() {
            return t;
        }
        self.limiter.clock(t)
    }

    /// Whether the step runs through the [`Limiter`]: under [`Limits`], or once a speed limit has
    /// been set.
    pub(super) fn limited(&self) -> bool {
        !self.limits.is_none() || self.speed.is_some()
    }

    /// Sets the speed limit to `limit` at any time between two steps (proofs/limits.md §6–§10);
    /// an invalid value is an error ([`SpeedLimit::validate`]) and changes nothing.
    ///
    /// The limit acts as the velocity limits do, through the time scaling: its scale g
    /// ([`SpeedLimit::scale`]) caps the scale of the [`Limits`], one factor s on (v, ω), so each
    /// command keeps the law's curvature, the run is the one without the speed limit sampled at
    /// the periods s·h and makes its switches in its order, and the sequencer's clock σ advances
    /// by s·Δt ([`Sequencer::clock`]). A change is blended in over
    /// [`SPEED_LIMIT_RAMP`](crate::limits::SPEED_LIMIT_RAMP) seconds of the caller's time
    /// ([`SpeedRamp`]), so that v does not jump: at one sample the change moves it by at most
    /// Δt/`SPEED_LIMIT_RAMP` times the law's |v|, and under an acceleration limit the command
    /// stays within it, on the ray of the law's command wherever it would without the speed
    /// limit ([`Limits::apply_capped`]). Setting the limit in force again changes nothing.
    ///
    /// Set on a sequencer without [`Limits`], the first limit starts the [`Limiter`] from the
    /// last step: its time, its command, and the clock t itself so far. A sequencer on which no
    /// speed limit was ever set (or only `SpeedLimit::None`) is bit for bit the one without.
    /// After `SpeedLimit::None` is set and its blend is done the scale of the speed limit is 1 and
    /// the sequencer is the one of [`Sequencer::with_limits`], on the clock it has reached.
    ///
    /// The continuous-time entry points ([`Hybrid`]) do not see the speed limit: they take σ and
    /// return the law's command, as under [`Limits`]; the simulator's continuous mode scales that
    /// by the [`Limits`] alone, so a speed limit acts in sampled use ([`Sequencer::step`]).
    ///
    /// ```
    /// use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, limits::SpeedLimit, sequencer::Config};
    /// let gains = Gains::new(2.0, 2.0)?;
    /// let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.5, 0.001)];
    /// let path = Path::new(&legs, Pose::new(3.0, 0.0, 0.0), gains)?;
    /// let mut seq = Sequencer::new(path, Config::default())?;
    /// let (mut q, h, mut last) = (Pose::new(0.0, 0.0, 0.0), 0.02, 0.0);
    /// for k in 0..2_000 {
    ///     if k == 100 {
    ///         seq.set_speed_limit(SpeedLimit::Absolute(0.2))?;
    ///     }
    ///     let u = seq.step(k as f64 * h, &q).command;
    ///     assert!((u.v - last).abs() < 0.05); // no jump
    ///     if k >= 200 {
    ///         assert!(u.v <= 0.2 * (1.0 + 1e-15)); // the blend is done
    ///     }
    ///     last = u.v;
    ///     q = q.advance(u, h);
    /// }
    /// assert_eq!(seq.speed_limit(), SpeedLimit::Absolute(0.2));
    /// assert!(seq.arrived() && (q.x - 3.0).hypot(q.y) < 1e-6);
    /// assert!(seq.set_speed_limit(SpeedLimit::Fraction(0.0)).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn set_speed_limit(&mut self, limit: SpeedLimit<T>) -> Result<(), LimitsError> {
        let limit = limit.validate()?;
        if let Some(ramp) = self.speed.as_mut() {
            return ramp.set(limit);
        }
        if limit == SpeedLimit::None {
            return Ok(());
        }
        if self.limits.is_none() {
            // Without limits the clock was t itself and the limiter untouched: it starts at the
            // last step, with its command.
            let last = Command {
                v: self.v_last,
                omega: self.omega_last,
            };
            self.limiter = Limiter::continuing(self.t_last, last);
        }
        let mut ramp = SpeedRamp::new();
        ramp.set(limit)?;
        self.speed = Some(ramp);
        Ok(())
    }

    /// The speed limit in force, or being blended in (`SpeedLimit::None` if none was set).
    #[must_use]
    pub fn speed_limit(&self) -> SpeedLimit<T> {
        self.speed.map_or(SpeedLimit::None, |ramp| ramp.limit())
    }

    /// The speed limit with the state of its blend ([`SpeedRamp`]: the weight, the scale of the
    /// last step), once one has been set.
    #[must_use]
    pub fn speed_ramp(&self) -> Option<&SpeedRamp<T>> {
        self.speed.as_ref()
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &PathBase<S, T> {
        &self.path
    }

    /// The gains.
    #[must_use]
    pub fn gains(&self) -> Gains<T> {
        self.path.gains
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &Config<T> {
        &self.config
    }

    /// The arrival distance in use \[m\]: `Config::arrival_distance`, raised to
    /// [`arrival_floor`] of p_n where that is larger (proofs/coordinates.md §2).
    #[must_use]
    pub fn arrival_distance(&self) -> T {
        self.arrival_distance
    }

    /// I, the 1-based index of the current point of attraction.
    #[must_use]
    pub fn index(&self) -> usize {
        self.index
    }

    /// The time t^I of the last switch \[s\].
    #[must_use]
    pub fn switch_time(&self) -> T {
        self.t_switch
    }

    /// The current leg as driven (I ≥ 2): under [`ProfileFrom::Switch`] its start speed and
    /// profile are those fitted at the switch. `None` while converging to p_1.
    #[must_use]
    pub fn leg(&self) -> Option<&Leg<T>> {
        self.leg.as_ref()
    }

    /// The current phase at time `t` (without evaluating the pose).
    #[must_use]
    pub fn phase_at(&self, t: T) -> Phase {
        if self.arrived {
            return Phase::Arrived;
        }
        if self.aligning {
            return Phase::Align;
        }
        match &self.leg {
            None => Phase::Start,
            Some(leg) => {
                leg_phase(
                    leg,
                    self.tau(t),
                    self.tau(t),
                    &self.config,
                    (self.bump, self.bump_v, self.bump_rate),
                )
                .0
            }
        }
    }

    /// The phase as of the last step.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase_at(self.t_last)
    }

    /// τ = t − t^I, clamped at 0 should the clock go backwards.
    pub(super) fn tau(&self, t: T) -> T {
        (t - self.t_switch).max(T::zero())
    }

    /// The current point of attraction p_I.
    #[must_use]
    pub fn target(&self) -> Pose<T> {
        self.path.pose(self.index).unwrap_or(self.path.goal())
    }

    /// Whether p_I (I < n) is a stop that the rule of [`ProfileFrom::Switch`] leaves only once
    /// the commanded speed is at most `stop_speed`: v_I = 0 and the next leg starts with a
    /// stand-still or reverses.
    pub(super) fn stop_needs_rest(&self) -> bool {
        let i = self.index;
        let Some(w) = i.checked_sub(1).and_then(|k| self.path.waypoints().get(k)) else {
            return false;
        };
        if self.config.profile_from != ProfileFrom::Switch || w.v != T::zero() {
            return false;
        }
        let reverses = match (self.leg.as_ref(), self.path.leg(i + 1)) {
            (Some(this), Some(next)) => this.direction != next.direction,
            _ => false,
        };
        w.dwell > T::zero() || reverses
    }

    /// The heading gain for the heading error `e`: k, shaped under an angular acceleration limit
    /// ([`Limits::heading_gain`]).
    pub(super) fn heading_gain(&self, e: T) -> T {
        self.limits.heading_gain(self.path.gains.k(), e)
    }

    /// Whether the sequencer has arrived at p_n. Arrival is latched: from then on `step`
    /// commands exactly zero, whatever pose it is given, until [`Sequencer::reengage`] (a cart
    /// pushed away after arrival is not driven back unless the caller asks for it).
    #[must_use]
    pub fn arrived(&self) -> bool {
        self.arrived
    }
}

impl<S: AsRef<[Waypoint<T>]>, T: Real> crate::controller::Controller<T> for SequencerBase<S, T> {
    fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        SequencerBase::step(self, t, q)
    }
    fn arrived(&self) -> bool {
        SequencerBase::arrived(self)
    }
    fn limits(&self) -> &Limits<T> {
        SequencerBase::limits(self)
    }
    fn clock(&self, t: T) -> T {
        SequencerBase::clock(self, t)
    }
    fn arrival_pose(&self) -> Option<Pose<T>> {
        self.arrival_mean()
    }
}
