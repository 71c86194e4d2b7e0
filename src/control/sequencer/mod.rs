//! The Section III state machine: the index I of the point of attraction, the time τ since the
//! last switch, and the speed law of each phase, with ω = −b2 v − kα (eq. (17)) throughout.
//!
//! [`Sequencer::step`] is the sampled-data entry point: call it at every sample with the time and
//! the measured pose, apply the returned command until the next sample. It is O(1), allocates
//! nothing and never panics on finite input.

use crate::circle::{self, CircleMap};
pub use crate::controller::{Event, Phase, Step, Switch};
use crate::frame::from_error_frame;
use crate::frame::{ErrorPose, Frame};
use crate::law::{Gains, NEAR_RADII, arrival_floor, feedback_command};
use crate::limits::Limits;
use crate::path::{Leg, PathBase, Profile, Waypoint};
use crate::pose::{Command, Pose, wrap_angle};
use crate::real::Real;

/// Where a leg's speed profile takes its start values from (proofs/profiles.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ProfileFrom {
    /// As printed: the cubic of eq. (20) runs from v_{i−1} over the waypoint-to-waypoint arc
    /// d_{i−1}, eq. (24) takes δ and λ from v_{n−1} and d_{n−1}, the overrun holds v_i and the
    /// feedback law then starts at full gain, and the index advances as soon as |a| ≤ ε_I. The
    /// cart stalls short of a stop and v jumps at switches (proofs/ERRATA.md §D1–§D3).
    Waypoint,
    /// From the switch: each leg's profile starts from the speed commanded just before the
    /// switch and covers the arc length measured there; the terminal law is fitted to the
    /// measured a, b1 and speed; the feedback phase blends in from the overrun speed; a stop that
    /// is followed by a stand-still or a reversal is left only once the commanded speed is at
    /// most [`Config::stop_speed`]. v is continuous at every switch and phase change
    /// (proofs/profiles.md §1–§4).
    #[default]
    Switch,
}

/// The speed law of the terminal leg (proofs/profiles.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TerminalLaw {
    /// Eq. (24): v = −γ b1 a (1 − δ e^{−λτ}). With a small λ it crawls (proofs/ERRATA.md §D4).
    Eq24,
    /// Cruise, then the point law: v = −γ f b1 a with f = ψ_w(x)/x, x = γ|a|/V, where ψ_w is a
    /// C¹ saturation (ψ_w(x) = x for x ≤ 1 − w, 1 for x ≥ 1 + w). It starts at the switch speed
    /// with zero slope, keeps |a| decreasing, and is eq. (14) itself once γ|a| ≤ (1 − w)V.
    #[default]
    Cruise,
}

/// The speed scale of the default rules (proofs/profiles.md §10): under [`ProfileFrom::Switch`]
/// a command whose |v| exceeds it is scaled down, v and ω by one factor, so that its curvature
/// ω/v is kept. Set with [`Config::speed_scale`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SpeedScale<T> {
    /// The largest |v_i| of the path's waypoints (the default); none on a path whose waypoint
    /// speeds are all 0.
    #[default]
    Path,
    /// A speed \[m/s\] the user sets, finite and > 0.
    Fixed(T),
    /// No speed scale: the feedback laws command the speed they give (the rule before
    /// proofs/profiles.md §10).
    Off,
}

/// The constants the paper leaves open, the rules chosen where it is loose, and the arrival
/// tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config<T> {
    /// λ of eq. (22) \[1/s\], > 0; default 1.0. Under [`ProfileFrom::Switch`] also the rate at
    /// which the feedback phase blends in after the overrun.
    pub lambda_start: T,
    /// ℑ of eq. (21) \[s\], the time to hold v_i after τ_f before the feedback law, ≥ 0; default 1.0.
    /// Under [`ProfileFrom::Switch`] a leg into a stop (v_i = 0) has no overrun: holding v = 0
    /// would be a stall.
    pub overrun: T,
    /// Arrival distance \[m\] to p_n, > 0; default √ε of the float type (1.5e-8 m in f64). The
    /// sequencer never uses less than [`crate::law::arrival_floor`] of p_n, the smallest distance
    /// a sampled loop can resolve at p_n's coordinates (proofs/coordinates.md §2).
    pub arrival_distance: T,
    /// Arrival heading error \[rad\] to θ_n, > 0; default √ε (1.5e-8 rad in f64).
    pub arrival_heading: T,
    /// The arrival window τ_w \[s\], ≥ 0; default 0. With τ_w > 0, when the measured pose first
    /// reads within both arrival tolerances the cart is held still (v = 0, ω = 0) for τ_w, and
    /// arrival is decided on the mean of the measured poses of the samples after that one: it
    /// arrives if the mean is within both tolerances, else the approach resumes (the distance
    /// failed) or the alignment turn does (only the heading failed), and no window opens for τ_w
    /// after a failed one. Under acceleration limits the window restarts at every sample after
    /// which the applied command was not yet zero. Its error bound does not
    /// grow with the rate, as the first sample's does (proofs/noise.md §2; the rule for r,
    /// θ_tol and τ_w from the noise: [`Config::for_noise`]). With 0 arrival is decided on the
    /// first sample within both tolerances. Sampled use ([`Sequencer::step`]) only: the
    /// continuous-time entry points, which have no noise, decide at the crossing.
    pub arrival_window: T,
    /// Where the profiles take their start values from; default [`ProfileFrom::Switch`].
    pub profile_from: ProfileFrom,
    /// The terminal leg's speed law; default [`TerminalLaw::Cruise`].
    pub terminal: TerminalLaw,
    /// Under [`ProfileFrom::Switch`], the commanded speed \[m/s\] at or below which a stop
    /// followed by a stand-still or a reversal counts as reached, ≥ 0; default 1e-4 m/s. It bounds
    /// the speed jump entering the stand-still (proofs/profiles.md §3).
    pub stop_speed: T,
    /// Under [`ProfileFrom::Switch`], the speed scale V (proofs/profiles.md §10): a command whose
    /// |v| exceeds V is scaled by V/|v|, v and ω together, so that its curvature is kept. Default
    /// [`SpeedScale::Path`] (the largest |v_i|); a [`SpeedScale::Fixed`] speed must be finite
    /// and > 0. Under [`ProfileFrom::Waypoint`] (the printed rules) there is no scale, whatever this
    /// says; [`Config::paper`] sets [`SpeedScale::Off`].
    ///
    /// ```
    /// use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, sequencer::{Config, SpeedScale}};
    /// let gains = Gains::new(2.0, 2.0)?;
    /// let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.3, 0.01)];
    /// let path = Path::new(&legs, Pose::new(3.0, 0.0, 0.0), gains)?;
    /// let seq = Sequencer::new(path, Config::default())?;
    /// assert_eq!(seq.speed_scale(), Some(0.3)); // the largest |v_i|
    /// let off = Config { speed_scale: SpeedScale::Off, ..Config::default() };
    /// assert_eq!(Sequencer::new(path, off)?.speed_scale(), None);
    /// let fixed = Config { speed_scale: SpeedScale::Fixed(0.2), ..Config::default() };
    /// assert_eq!(Sequencer::new(path, fixed)?.speed_scale(), Some(0.2));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub speed_scale: SpeedScale<T>,
}

impl<T: Real> Default for Config<T> {
    fn default() -> Self {
        let tol = T::epsilon().sqrt();
        Self {
            lambda_start: T::one(),
            overrun: T::one(),
            arrival_distance: tol,
            arrival_heading: tol,
            arrival_window: T::zero(),
            profile_from: ProfileFrom::Switch,
            terminal: TerminalLaw::Cruise,
            stop_speed: T::lit(1e-4),
            speed_scale: SpeedScale::Path,
        }
    }
}

impl<T: Real> Config<T> {
    /// The paper's rules as printed: [`ProfileFrom::Waypoint`], [`TerminalLaw::Eq24`] and no
    /// speed scale ([`SpeedScale::Off`]), with the other fields at their defaults. It reproduces
    /// the paper's switch times.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            profile_from: ProfileFrom::Waypoint,
            terminal: TerminalLaw::Eq24,
            speed_scale: SpeedScale::Off,
            ..Self::default()
        }
    }

    /// The same configuration with the arrival tolerances and window of the rule of
    /// proofs/noise.md §2 for Gaussian measurement noise of `sigma_position` \[m\] per axis and
    /// `sigma_heading` \[rad\], sampled every `period` \[s\]: r = [`NOISE_TOLERANCE_SIGMAS`]·σ_p,
    /// θ_tol = [`NOISE_TOLERANCE_SIGMAS`]·σ_θ, and τ_w = max([`NOISE_WINDOW_TIME`],
    /// [`NOISE_WINDOW_SAMPLES`]·h), so that the window holds at least [`NOISE_WINDOW_SAMPLES`]
    /// samples at any rate. A tolerance is kept where it is already larger.
    ///
    /// ```
    /// use sordalen::sequencer::Config;
    /// let c = Config::default().for_noise(1e-3, 1e-3, 1e-3);
    /// assert_eq!((c.arrival_distance, c.arrival_heading, c.arrival_window), (3e-3, 3e-3, 0.05));
    /// ```
    #[must_use]
    pub fn for_noise(self, sigma_position: T, sigma_heading: T, period: T) -> Self {
        let n = T::lit(NOISE_TOLERANCE_SIGMAS);
        Self {
            arrival_distance: self.arrival_distance.max(n * sigma_position),
            arrival_heading: self.arrival_heading.max(n * sigma_heading),
            arrival_window: T::lit(NOISE_WINDOW_TIME).max(T::lit(NOISE_WINDOW_SAMPLES) * period),
            ..self
        }
    }
}

/// The tolerances of the noise rule, in σ (proofs/noise.md §2; [`Config::for_noise`]).
pub const NOISE_TOLERANCE_SIGMAS: f64 = 3.0;

/// The shortest arrival window of the noise rule \[s\] (proofs/noise.md §2; [`Config::for_noise`]).
pub const NOISE_WINDOW_TIME: f64 = 0.05;

/// The fewest samples in the arrival window of the noise rule (proofs/noise.md §2;
/// [`Config::for_noise`]).
pub const NOISE_WINDOW_SAMPLES: f64 = 4.0;

/// Why a sequencer configuration was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A field is NaN, infinite, or out of its range.
    #[error("sequencer setting {field} = {value} is out of range ({range})")]
    OutOfRange {
        /// The field.
        field: &'static str,
        /// The value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
}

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
    /// Under limits, the time \[s\] by which the sequencer's clock σ is behind the caller's t
    /// at the last step: the sum of (1 − s)·Δt over the steps so far (exactly 0 without limits).
    lag: T,
    /// The caller's time of the last step \[s\].
    wall_last: T,
    /// The time scale of the last command (1 before the first).
    scale_last: T,
    /// The last command applied, after the limits (zero before the first: the cart at rest).
    applied: Command<T>,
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

/// The arrival window (proofs/noise.md §2): opened at time `start` by a sample within both
/// tolerances, it sums the measured errors about p_n of the samples after it, at which the cart
/// has been still since the sample before; a sample after motion (under acceleration limits the
/// cart stops over several samples) restarts it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Window<T> {
    start: T,
    samples: T,
    x: T,
    y: T,
    /// The sum of θ_e − `theta_ref` wrapped, so that the mean does not straddle ±π.
    theta: T,
    theta_ref: T,
}

impl<T: Real> Window<T> {
    fn open(start: T, theta_ref: T) -> Self {
        let zero = T::zero();
        Self {
            start,
            samples: zero,
            x: zero,
            y: zero,
            theta: zero,
            theta_ref,
        }
    }

    fn add(&mut self, q_e: &ErrorPose<T>) {
        self.samples = self.samples + T::one();
        self.x = self.x + q_e.x_e;
        self.y = self.y + q_e.y_e;
        self.theta = self.theta + wrap_angle(q_e.theta_e - self.theta_ref);
    }

    fn mean(&self) -> ErrorPose<T> {
        ErrorPose {
            x_e: self.x / self.samples,
            y_e: self.y / self.samples,
            theta_e: wrap_angle(self.theta_ref + self.theta / self.samples),
        }
    }
}

/// What the cart measured at a switch: the circle map about the new p_I, and the speed commanded
/// just before the switch.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AtSwitch<T> {
    a: T,
    b1: T,
    v: T,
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
        let check = |field: &'static str, value: T, ok: bool, range: &'static str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(ConfigError::OutOfRange {
                    field,
                    value: value.to_f64().unwrap_or(f64::NAN),
                    range,
                })
            }
        };
        let zero = T::zero();
        check(
            "lambda_start",
            config.lambda_start,
            config.lambda_start > zero,
            "> 0",
        )?;
        check("overrun", config.overrun, config.overrun >= zero, ">= 0")?;
        check(
            "arrival_distance",
            config.arrival_distance,
            config.arrival_distance > zero,
            "> 0",
        )?;
        check(
            "arrival_heading",
            config.arrival_heading,
            config.arrival_heading > zero,
            "> 0",
        )?;
        check(
            "arrival_window",
            config.arrival_window,
            config.arrival_window >= zero,
            ">= 0",
        )?;
        check(
            "stop_speed",
            config.stop_speed,
            config.stop_speed >= zero,
            ">= 0",
        )?;
        if let SpeedScale::Fixed(v) = config.speed_scale {
            check("speed_scale", v, v > zero, "> 0")?;
        }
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
            aligning: false,
            arrived: false,
            window: None,
            decided: None,
            hold: None,
            near: false,
            limits: Limits::none(),
            lag: zero,
            wall_last: zero,
            scale_last: T::one(),
            applied: Command::default(),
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

    /// The time since the cart started moving at `t` \[s\] on a feedback law from rest: the
    /// start, and a leg from rest (a rest-to-rest leg, the terminal leg from rest) that has no
    /// bump from its switch, after its stand-still; `None` on every other law
    /// (proofs/profiles.md §10).
    fn rest_time(&self, t: T) -> Option<T> {
        let zero = T::zero();
        match &self.leg {
            None => Some(self.tau(t)),
            Some(leg) => {
                let from_rest =
                    matches!(leg.profile, Profile::Approach | Profile::TerminalFromRest)
                        && leg.v_prev == zero
                        && self.bump == zero
                        && self.bump_v == zero;
                from_rest.then(|| (self.tau(t) - leg.dwell).max(zero))
            }
        }
    }

    /// V of [`Config::speed_scale`] for this path and configuration: +MAX (none) under
    /// [`ProfileFrom::Waypoint`], for [`SpeedScale::Off`], and for [`SpeedScale::Path`] on a path
    /// whose speeds are all 0.
    fn resolve_speed_cap(&self) -> T {
        if self.config.profile_from != ProfileFrom::Switch {
            return T::max_value();
        }
        let v = match self.config.speed_scale {
            SpeedScale::Path => self
                .path
                .waypoints()
                .iter()
                .fold(T::zero(), |m, w| m.max(w.v.abs())),
            SpeedScale::Fixed(v) => v,
            SpeedScale::Off => T::zero(),
        };
        if v > T::zero() && v.is_finite() {
            v
        } else {
            T::max_value()
        }
    }

    /// `command` held to the speed `cap` (the speed scale V, or its ramp from rest): scaled by
    /// cap/|v|, v and ω together, where |v| > cap (proofs/profiles.md §10).
    fn speed_capped(&self, command: Command<T>, cap: T) -> Command<T> {
        if command.v.abs() > cap && cap < T::max_value() {
            let s = cap / command.v.abs();
            Command {
                v: if command.v > T::zero() { cap } else { -cap },
                omega: command.omega * s,
            }
        } else {
            command
        }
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
    /// entry points ([`Sequencer::command_at`], [`Sequencer::guard`], [`Sequencer::fire`],
    /// [`Sequencer::next_breakpoint`]) take σ, and return the unlimited command: the integrator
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
        if self.limits.is_none() {
            return t;
        }
        let dt = (t - self.wall_last).max(T::zero());
        t - (self.lag + (T::one() - self.scale_last) * dt)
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
    fn tau(&self, t: T) -> T {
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
    fn stop_needs_rest(&self) -> bool {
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

    /// One sample: switch if p_I is reached (|a| ≤ ε_I, and at a stop that needs it the
    /// commanded speed at most `stop_speed`) or was crossed since the last sample, check arrival
    /// at p_n, and return the command for the pose `q` at time `t` \[s\].
    ///
    /// `t` is the time since the start, non-decreasing from one call to the next.
    ///
    /// Under [`Sequencer::with_limits`] the command is within the limits, and the phase, τ and
    /// [`Sequencer::switch_time`] are on the sequencer's clock ([`Sequencer::clock`]).
    pub fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        if self.limits.is_none() {
            let step = self.step_inner(t, q);
            // A non-finite measurement gives a non-finite command, which is not the speed the
            // next profile starts from.
            if step.command.v.is_finite() {
                self.v_last = step.command.v;
            }
            return step;
        }
        // Over the last interval the cart moved at s times the law's command: the clock moved
        // s·Δt (proofs/limits.md §2).
        let dt = (t - self.wall_last).max(T::zero());
        self.lag = self.lag + (T::one() - self.scale_last) * dt;
        self.wall_last = t;
        let sigma = t - self.lag;
        let mut step = self.step_inner(sigma, q);
        // The law's own speed, in the sequencer's clock, is what the next profile starts from.
        if step.command.v.is_finite() {
            self.v_last = step.command.v;
        }
        let limited = self.limits.apply(step.command, self.applied, dt);
        if limited.command.v.is_finite() && limited.command.omega.is_finite() {
            self.applied = limited.command;
        }
        self.scale_last = limited.scale;
        step.command = limited.command;
        step.scale = limited.scale;
        step.curvature_kept = limited.curvature_kept;
        step
    }

    fn step_inner(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        let zero = T::zero();
        self.t_last = t;
        if self.arrived {
            return self.idle(&circle::eval(&self.frame.error(q)));
        }
        let mut q_e = self.frame.error(q);
        let mut z = circle::eval(&q_e);
        let mut switch = None;
        if let Some(eps) = self.path.eps(self.index) {
            let along = self.leg.as_ref().map(|leg| leg.direction * q_e.x_e);
            let inside = z.a.abs() <= eps;
            // At a stop left only at rest the crossing rule is off: the cart slows down to rest
            // on its profile and the feedback law brings it into the ε-neighbourhood, rather
            // than the next leg starting from speed beside the stop (proofs/profiles.md §3).
            let crossed = matches!((self.prev_along, along), (Some(p), Some(c)) if p < zero && c >= zero)
                && !self.wait_for_rest;
            // The speed held until this sample is what the stand-still would cut to zero.
            let reached =
                inside && (!self.wait_for_rest || self.v_last.abs() <= self.config.stop_speed);
            if reached || crossed {
                switch = Some(if reached {
                    Switch::Reached
                } else {
                    Switch::Crossed
                });
                self.switch(t, q, self.v_last);
                q_e = self.frame.error(q);
                z = circle::eval(&q_e);
            }
        }
        self.prev_along = self.leg.as_ref().map(|leg| leg.direction * q_e.x_e);
        let terminal = self.index == self.path.len();
        // A failed arrival window resumes the approach or the turn at its last sample, and no
        // window opens for the window's length after it.
        let settled = if terminal && self.window.is_some() {
            self.settle(t, &q_e, &z)
        } else {
            None
        };
        if let Some(mut step) = settled {
            step.switch = switch;
            return step;
        }
        let may_open = !matches!(self.hold, Some(h) if t < h);
        // The distance to p_n, formed once for the arrival, the final approach and the scaled law.
        let rho = if terminal && !self.aligning {
            T::norm(q_e.x_e, q_e.y_e)
        } else {
            T::zero()
        };
        if terminal && (self.aligning || (rho <= self.arrival_distance && may_open)) {
            self.aligning = true;
            let mut step = self.align(&q_e, &z);
            if step.phase == Phase::Arrived {
                if self.config.arrival_window <= zero {
                    self.arrived = true;
                } else if may_open {
                    // Within both tolerances at this sample: hold still, decide on the window.
                    self.window = Some(Window::open(t, q_e.theta_e));
                    step.phase = Phase::Align;
                } else {
                    step = self.align_turn(&q_e, &z);
                }
            }
            step.switch = switch;
            return step;
        }
        let mut step = self.evaluate(t, &z);
        if terminal && self.config.profile_from == ProfileFrom::Switch {
            let near = T::lit(NEAR_RADII) * self.arrival_distance;
            if self.final_approach(&q_e, rho) {
                // Along p_n's axis, towards its y axis, heading onto θ_n: no use of the direction
                // of the measured error, which is noise this close (proofs/noise.md §5).
                step.command = self.approach_command(&q_e);
            } else if rho < near {
                // Off the axis within NEAR_RADII·r: the terminal law scaled by ρ/(NEAR_RADII·r),
                // so that the noise of the measured direction, of order 1/ρ, enters ω no more than
                // at NEAR_RADII·r (proofs/noise.md §6), as in the point law (§7).
                let scale = rho / near;
                step.command = Command {
                    v: step.command.v * scale,
                    omega: step.command.omega * scale,
                };
            }
        }
        step.switch = switch;
        step
    }

    /// Whether the sample `q_e` about p_n, at the distance `rho` from it, is on the final approach
    /// (proofs/noise.md §5); asked under [`ProfileFrom::Switch`] on the terminal leg only. Entered
    /// within [`NEAR_RADII`]·r of p_n with |y_e| ≤ r/2, and left when |y_e| > 2r, or when |y_e| > r
    /// with |x_e| ≤ r (the approach, which holds y_e, cannot reach the arrival distance from
    /// there); r the arrival distance.
    fn final_approach(&mut self, q_e: &ErrorPose<T>, rho: T) -> bool {
        let r = self.arrival_distance;
        let lateral = q_e.y_e.abs();
        if self.near {
            // A single sample's noise must not end the approach: at the tolerances of the rule
            // (r ≥ 3σ_p) leaving from |y_e| ≤ r/2 takes a lateral error of more than 1.5r ≥ 4.5σ_p,
            // except at the y axis of p_n, where the approach has done its part.
            let stalled = lateral > r && q_e.x_e.abs() <= r;
            self.near = lateral <= T::lit(2.0) * r && !stalled;
        } else {
            self.near = lateral <= r * T::lit(0.5) && rho <= T::lit(NEAR_RADII) * r;
        }
        self.near
    }

    /// Advances I by one at time `t`, with the cart at `q` (no-op at I = n). τ restarts from 0;
    /// under [`ProfileFrom::Switch`] the new leg's profile is fitted to `q` and to the speed of
    /// the last command.
    pub fn advance_index(&mut self, t: T, q: &Pose<T>) {
        self.switch(t, q, self.v_last);
    }

    /// The switch to p_{I+1} at time `t` with the cart at `q`, moving at `v` just before.
    fn switch(&mut self, t: T, q: &Pose<T>, v: T) {
        if self.index >= self.path.len() {
            return;
        }
        // A stop left only at rest is left from rest: the switch came at |v| ≤ `stop_speed`, and
        // the next leg starts from v = 0, with v̇(0⁺) = 0 (proofs/profiles.md §3).
        let v = if self.wait_for_rest { T::zero() } else { v };
        self.index += 1;
        self.t_switch = t;
        self.frame = Frame::new(self.target());
        let z = circle::eval(&self.frame.error(q));
        let at = AtSwitch {
            a: z.a,
            b1: z.b1,
            v,
        };
        self.leg = self
            .path
            .leg(self.index)
            .map(|leg| live_leg(leg, &self.config, self.path.gains.gamma(), &at));
        self.prev_along = None;
        self.wait_for_rest = self.stop_needs_rest();
        self.turn_cap = self.leg_turn_cap();
        self.bump = T::zero();
        self.bump_v = T::zero();
        self.bump_rate = self.config.lambda_start;
        self.bump_b1 = false;
        let feedback_first = self.leg.as_ref().is_some_and(|leg| {
            leg.dwell == T::zero()
                && !matches!(leg.profile, Profile::Cubic { .. } | Profile::Cubics { .. })
        });
        if self.config.profile_from == ProfileFrom::Switch && feedback_first {
            // Towards p_I (v·a ≤ 0) the jump is taken back as g·a·e^{−λτ}, which vanishes with a
            // and cannot carry the cart past p_I; away from it as a speed bump_v·e^{−μτ} with
            // μ = max(λ, |bump_v|/|a|), which moves it at most |a| further away
            // (proofs/profiles.md §2). The gain of the bump is held to |g| ≤ 2γ, so that the
            // law's rate γ f b1 − g e^{−λτ} stays within 3γB: a sampled loop that follows γ
            // follows it (a faster cart over a shorter arc jumps to the capped speed instead).
            // A cart that switches facing away from p_I (b1 < 0) takes it back as
            // g·b1·a·e^{−λτ}, g = jump/(b1 a) held to |g| ≤ 2γ/B: the speed is then
            // −(γ f − g e^{−λτ})·b1·a, the law's own shape, which cannot be held on p_I's y axis 𝒟
            // once its gain is positive (at once with a speed towards p_I). A speed bump would be
            // "away" only while b1 keeps its sign, and carried a cart switching at rest onto the
            // terminal leg facing back past p_n at 0.13 m/s (proofs/limits.md §2); the term g·a,
            // which changes sign with a across 𝒟 where the law's b1 does too, held a fast such
            // cart on 𝒟 and reversed v there at every other sample (proofs/profiles.md §2 (c)).
            let dv = v - self.evaluate(t, &z).command.v;
            if z.b1 < T::zero() {
                let g = dv / (z.b1 * z.a);
                let cap = T::lit(2.0) * self.path.gains.gamma() / circle::b1_bound::<T>();
                if g.is_finite() {
                    self.bump = g.max(-cap).min(cap);
                    self.bump_b1 = true;
                }
            } else if v * z.a <= T::zero() || z.b1 <= T::zero() {
                let g = dv / z.a;
                let cap = T::lit(2.0) * self.path.gains.gamma();
                self.bump = if g.is_finite() {
                    g.max(-cap).min(cap)
                } else {
                    T::zero()
                };
            } else {
                let rate = (dv / z.a).abs();
                if rate.is_finite() && dv.is_finite() {
                    self.bump_v = dv;
                    self.bump_rate = self.config.lambda_start.max(rate);
                }
            }
        }
    }

    /// The turn cap W of the current leg (proofs/profiles.md §8): under [`ProfileFrom::Switch`],
    /// W = max((B + 2)·γ·π, 2·v̂·κ), with B = √(1 + π²/4), v̂ the largest |speed| of the live leg
    /// (its start speed, v_{I−1} and v_I) and κ = |b2| of p_{I−1} about p_I, the curvature of the
    /// nominal arc. On the nominal arc |b2·v| = κ|v| ≤ W/2, so the cap is idle there; the
    /// feedback laws' own turn term is within (B + 2)γπ. +MAX (no cap) under
    /// [`ProfileFrom::Waypoint`] and before the first switch.
    fn leg_turn_cap(&self) -> T {
        let Some(leg) = self.leg.as_ref() else {
            return T::max_value();
        };
        if self.config.profile_from != ProfileFrom::Switch {
            return T::max_value();
        }
        let kappa = self
            .path
            .pose(self.index - 1)
            .map_or(T::zero(), |p| circle::eval(&self.frame.error(&p)).b2.abs());
        let v_hat = leg.v_prev.abs().max(leg.v_next.abs()).max(
            self.path
                .waypoints()
                .get(self.index - 2)
                .map_or(T::zero(), |w| w.v.abs()),
        );
        let floor = (circle::b1_bound::<T>() + T::lit(2.0)) * self.path.gains.gamma() * T::PI();
        let cap = floor.max(T::lit(2.0) * v_hat * kappa);
        if cap.is_finite() { cap } else { T::max_value() }
    }

    /// The heading gain for the heading error `e`: k, shaped under an angular acceleration limit
    /// ([`Limits::heading_gain`]).
    fn heading_gain(&self, e: T) -> T {
        self.limits.heading_gain(self.path.gains.k(), e)
    }

    /// Whether the sequencer has arrived at p_n. Arrival is latched: from then on `step`
    /// commands exactly zero, whatever pose it is given, until [`Sequencer::reengage`] (a cart
    /// pushed away after arrival is not driven back unless the caller asks for it).
    #[must_use]
    pub fn arrived(&self) -> bool {
        self.arrived
    }

    /// Drives the cart to p_n again from time `t`, after an arrival or during the alignment:
    /// the terminal leg restarts from rest (the law of eq. (22), with the smooth start of
    /// profiles.md §2 under the default rules), and arrival is decided afresh at the next step.
    /// A no-op before the terminal leg.
    pub fn reengage(&mut self, t: T) {
        if self.index < self.path.len() {
            return;
        }
        let t = self.clock(t);
        self.arrived = false;
        self.aligning = false;
        self.window = None;
        self.decided = None;
        self.hold = None;
        self.near = false;
        self.t_switch = t;
        self.t_last = t;
        self.v_last = T::zero();
        self.leg = self.path.leg(self.index).map(|leg| Leg {
            v_prev: T::zero(),
            dwell: T::zero(),
            profile: Profile::TerminalFromRest,
            ..leg
        });
        self.bump = T::zero();
        self.bump_v = T::zero();
        self.bump_rate = self.config.lambda_start;
    }

    /// A sample of the open arrival window at time `t`, measuring `q_e` about p_n (proofs/noise.md
    /// §2): counted if the cart has been still since the last sample (else the window restarts
    /// here); once the window has run for `arrival_window`, arrival is decided on the mean of its
    /// samples. `None` when the mean's distance fails: the window is closed, the alignment left,
    /// and the caller commands the approach at this sample. Otherwise the zero command, in
    /// `Align` or `Arrived`, or, when only the mean's heading fails, the alignment turn. After a
    /// failure no window opens for `arrival_window`.
    fn settle(&mut self, t: T, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Option<Step<T>> {
        let zero = T::zero();
        let mut w = self.window?;
        if self.applied.v == zero && self.applied.omega == zero {
            w.add(q_e);
        } else {
            // Under acceleration limits the cart is still stopping: the window starts afresh.
            w = Window::open(t, w.theta_ref);
        }
        if w.samples == zero || t - w.start < self.config.arrival_window {
            self.window = Some(w);
            let mut step = self.idle(z);
            step.phase = Phase::Align;
            return Some(step);
        }
        self.window = None;
        let mean = w.mean();
        let heading = mean.theta_e.abs() <= self.config.arrival_heading;
        let distance = T::norm(mean.x_e, mean.y_e) <= self.arrival_distance;
        if distance && heading {
            self.arrived = true;
            self.decided = Some(mean);
            return Some(self.idle(z));
        }
        self.hold = Some(t + self.config.arrival_window);
        if !distance {
            self.aligning = false;
            return None;
        }
        Some(self.align_turn(q_e, z))
    }

    /// Whether the arrival window is open: the cart held still while arrival is decided on the
    /// mean of the measured poses (proofs/noise.md §2).
    #[must_use]
    pub fn settling(&self) -> bool {
        self.window.is_some()
    }

    /// The mean measured pose that an arrival window decided arrival on (proofs/noise.md §2):
    /// `None` before arrival, and when arrival was decided without a window.
    #[must_use]
    pub fn arrival_mean(&self) -> Option<Pose<T>> {
        self.decided
            .filter(|_| self.arrived)
            .map(|e| from_error_frame(&e, &self.path.goal()))
    }

    /// The alignment turn at p_n whatever the heading: [`Self::align`]'s step in `Align` with
    /// ω = −k θ_e, where arrival is not decided at this sample (a failed window's heading, the
    /// hold after it, continuous use).
    fn align_turn(&self, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Step<T> {
        let mut step = self.align(q_e, z);
        step.phase = Phase::Align;
        step.command.omega = -self.heading_gain(q_e.theta_e) * q_e.theta_e;
        step
    }

    /// The final approach's command (proofs/noise.md §5, proofs/simulator.md §2): along p_n's
    /// axis towards its y axis, v = −γ x_e, heading onto θ_n, ω = −k θ_e, held to the speed scale.
    fn approach_command(&self, q_e: &ErrorPose<T>) -> Command<T> {
        self.speed_capped(
            Command {
                v: -(self.path.gains.gamma() * q_e.x_e).saturate(),
                omega: -(self.heading_gain(q_e.theta_e) * q_e.theta_e).saturate(),
            },
            self.speed_cap,
        )
    }

    /// Arrival at p_n: stop, turn onto θ_n with ω = −k θ_e, and report `Arrived` once
    /// |θ_e| ≤ the arrival heading (proofs/sequencer.md §4).
    fn align(&self, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Step<T> {
        let done = q_e.theta_e.abs() <= self.config.arrival_heading;
        let omega = if done {
            T::zero()
        } else {
            -self.heading_gain(q_e.theta_e) * q_e.theta_e
        };
        Step {
            command: Command {
                v: T::zero(),
                omega,
            },
            index: self.index,
            phase: if done { Phase::Arrived } else { Phase::Align },
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: T::one(),
            curvature_kept: true,
        }
    }

    /// The zero command of the arrived sequencer, reporting the circle map `z` about p_n.
    fn idle(&self, z: &CircleMap<T>) -> Step<T> {
        Step {
            command: Command::default(),
            index: self.index,
            phase: Phase::Arrived,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: T::one(),
            curvature_kept: true,
        }
    }

    /// The command of the current phase at time `t` for the circle map `z` about p_I, without
    /// switching or arrival checks: the right-hand side the continuous-time simulator integrates.
    #[must_use]
    pub fn evaluate(&self, t: T, z: &CircleMap<T>) -> Step<T> {
        self.evaluate_in(t, t, z)
    }

    /// [`Sequencer::evaluate`] with the phase taken at `phase_time` and the speed law evaluated
    /// at `t` (see [`Sequencer::command_at`]).
    fn evaluate_in(&self, phase_time: T, t: T, z: &CircleMap<T>) -> Step<T> {
        let (phase, law) = match &self.leg {
            None => (
                Phase::Start,
                Speed::Feedback(from_rest(self.tau(t), &self.config)),
            ),
            Some(leg) => leg_phase(
                leg,
                self.tau(phase_time),
                self.tau(t),
                &self.config,
                (self.bump, self.bump_v, self.bump_rate),
            ),
        };
        let k = self.heading_gain(z.alpha);
        // Under an angular acceleration limit the heading term is shaped (Limits::heading_gain).
        let gains = Gains {
            gamma: self.path.gains.gamma(),
            k,
        };
        let gains = &gains;
        // A speed term that does not vanish with a turns at b2·v, unbounded beside p_I: held to
        // the leg's turn cap (proofs/profiles.md §8).
        // Into a stop left only at rest the term is also held to |v| ≤ (B + 2)γ|a|, which
        // vanishes with a: the cart comes to rest at p_I instead of passing it at speed, where
        // crossing p_I's y axis at a lateral offset ρ turns θ_d by up to 2π within a distance of
        // order ρ (proofs/profiles.md §8, proofs/simulator.md §2).
        let cap = |v: T| {
            if self.turn_cap == T::max_value() {
                return v;
            }
            let turn = (z.b2 * v).abs();
            let v = if turn > self.turn_cap {
                v * (self.turn_cap / turn)
            } else {
                v
            };
            let rest = stop_gain(self.path.gains.gamma()) * z.a.abs();
            if self.wait_for_rest && v.abs() > rest {
                v * (rest / v.abs())
            } else {
                v
            }
        };
        // The bump of a switch facing away with a speed towards p_I multiplies b1·a (`bump_b1`).
        let shape = |g: T| if self.bump_b1 { g * z.b1 } else { g };
        // The feedback family uses the bounded product b2·a (circle-map.md §3).
        let command = match law {
            Speed::Profile(v) => profile_command(k, cap(v), z),
            Speed::Feedback(f) => feedback_command(gains, f, z),
            Speed::Blend { f, v, g } => add(feedback_command(gains, f, z), cap(v), shape(g), z),
            Speed::Cruise { v, w, g, u, vb } => {
                let x = (self.path.gains.gamma() * z.a.abs() / v).saturate();
                let mut f = cruise_factor(x, w);
                // |v| = V·ψ_w(x)·|b1|, held at most u (proofs/profiles.md §5).
                let speed = v * x * f * z.b1.abs();
                if speed > u {
                    f = f * (u / speed);
                }
                add(feedback_command(gains, f, z), cap(vb), shape(g), z)
            }
        };
        // The speed scale (proofs/profiles.md §10): v and ω by one factor, the curvature kept;
        // on a feedback law from rest it ramps up as V·h(λτ) over 1/λ, h the cubic 3s² − 2s³.
        let command = match self.rest_time(t) {
            Some(tau) if self.speed_cap < T::max_value() => self.speed_capped(
                command,
                cubic(T::zero(), self.speed_cap, self.config.lambda_start * tau),
            ),
            _ => self.speed_capped(command, self.speed_cap),
        };
        Step {
            command,
            index: self.index,
            phase,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: T::one(),
            curvature_kept: true,
        }
    }

    /// Continuous-time use: the command at time `t` and pose `q` in the current mode, with the
    /// phase of the leg taken at `phase_time` (so that an integrator step that ends on a
    /// breakpoint keeps the phase it started in). No switching, no latching: the right-hand side
    /// of the switched system between events.
    #[must_use]
    pub fn command_at(&self, phase_time: T, t: T, q: &Pose<T>) -> Step<T> {
        let q_e = self.frame.error(q);
        let z = circle::eval(&q_e);
        if self.arrived {
            return self.idle(&z);
        }
        if self.window.is_some() {
            let mut step = self.idle(&z);
            step.phase = Phase::Align;
            return step;
        }
        if self.aligning {
            return self.align_turn(&q_e, &z);
        }
        let mut step = self.evaluate_in(phase_time, t, &z);
        if self.near && self.approach_guard(&q_e).is_some() {
            // The final approach, entered at a located event (proofs/simulator.md §2): along
            // p_n's axis towards its y axis, heading onto θ_n, as in sampled use (noise.md §5).
            step.command = self.approach_command(&q_e);
        }
        step
    }

    /// Continuous-time use: the event function of the final approach about p_n for the error
    /// `q_e` (proofs/simulator.md §2): on the terminal leg under [`ProfileFrom::Switch`], before
    /// the alignment, max(ρ − [`NEAR_RADII`]·r, |y_e| − r/2) outside the approach (≤ 0 in its
    /// entry region) and min(2r − |y_e|, max(r − |y_e|, |x_e| − r)) inside it (≤ 0 in its exit
    /// region), the region and hysteresis of the sampled rule; `None` elsewhere.
    fn approach_guard(&self, q_e: &ErrorPose<T>) -> Option<T> {
        let applies = self.index == self.path.len()
            && self.config.profile_from == ProfileFrom::Switch
            && !self.aligning
            && !self.arrived;
        if !applies {
            return None;
        }
        let r = self.arrival_distance;
        let lateral = q_e.y_e.abs();
        Some(if self.near {
            (T::lit(2.0) * r - lateral).min((r - lateral).max(q_e.x_e.abs() - r))
        } else {
            (T::norm(q_e.x_e, q_e.y_e) - T::lit(NEAR_RADII) * r).max(lateral - r * T::lit(0.5))
        })
    }

    /// Continuous-time use: the event function of the current mode at time `t` and pose `q`,
    /// whose crossing of zero from above calls for [`Sequencer::fire`]: |a| − ε_I while I < n
    /// (at a stop that is left only at rest, the larger of that and |v| − `stop_speed`); at
    /// I = n the distance to p_n less the arrival distance (under [`ProfileFrom::Switch`] the
    /// smaller of that and the final approach's entry or exit guard, proofs/simulator.md §2),
    /// then, while aligning, |θ_e| less `arrival_heading`. `None` once arrived.
    #[must_use]
    pub fn guard(&self, t: T, q: &Pose<T>) -> Option<T> {
        if self.arrived {
            return None;
        }
        let q_e = self.frame.error(q);
        Some(match self.path.eps(self.index) {
            Some(eps) => {
                let z = circle::eval(&q_e);
                let g = z.a.abs() - eps;
                if self.wait_for_rest {
                    let v = self.evaluate(t, &z).command.v;
                    g.max(v.abs() - self.config.stop_speed)
                } else {
                    g
                }
            }
            None if self.aligning => q_e.theta_e.abs() - self.config.arrival_heading,
            None => {
                let g = T::norm(q_e.x_e, q_e.y_e) - self.arrival_distance;
                self.approach_guard(&q_e).map_or(g, |a| g.min(a))
            }
        })
    }

    /// Continuous-time use: the crossing guard of the current leg, −direction·x_e about p_I for
    /// 1 < I < n: it reaches zero when the cart crosses the y axis of p_I in its direction of
    /// motion. A coarse integrator step can carry the cart across the whole ε-neighbourhood; the
    /// crossing then counts as reaching p_I, as in sampled use (proofs/sequencer.md §5). `None`
    /// where the rule does not apply, and at a stop left only at rest (proofs/profiles.md §3).
    #[must_use]
    pub fn crossing_guard(&self, q: &Pose<T>) -> Option<T> {
        if self.arrived || self.aligning || self.index >= self.path.len() {
            return None;
        }
        if self.wait_for_rest {
            return None;
        }
        let leg = self.leg.as_ref()?;
        Some(-(leg.direction * self.frame.error(q).x_e))
    }

    /// Continuous-time use: takes the event of the current mode at time `t` with the cart at `q`
    /// (the guard reached zero): switches to p_{I+1}, fitting its profile to `q` and to the speed
    /// v(t⁻), or starts aligning at p_n (within the arrival distance), or enters or leaves the
    /// final approach (its guard ≤ 0 outside the arrival distance), or arrives.
    pub fn fire(&mut self, t: T, q: &Pose<T>) -> Event {
        let v = self.command_at(t, t, q).command.v;
        self.t_last = t;
        self.v_last = v;
        if self.index < self.path.len() {
            self.switch(t, q, v);
            Event::Switched { to: self.index }
        } else if !self.aligning {
            let q_e = self.frame.error(q);
            let outside = T::norm(q_e.x_e, q_e.y_e) > self.arrival_distance;
            match self.approach_guard(&q_e) {
                Some(g) if outside && g <= T::zero() => {
                    self.near = !self.near;
                    if self.near {
                        Event::Approaching
                    } else {
                        Event::LeftApproach
                    }
                }
                _ => {
                    self.aligning = true;
                    Event::Aligning
                }
            }
        } else {
            self.arrived = true;
            Event::Arrived
        }
    }

    /// Continuous-time use: the first time after `t` at which the phase of the current leg
    /// changes by the clock alone (end of the stand-still, τ_f, τ_f + ℑ), or the profile joins
    /// its two cubics (τ_a), if any.
    #[must_use]
    pub fn next_breakpoint(&self, t: T) -> Option<T> {
        let leg = self
            .leg
            .as_ref()
            .filter(|_| !self.aligning && !self.arrived)?;
        let start = self.t_switch + leg.dwell;
        let mut times = [Some(start), None, None, None];
        if let Some((tau_a, tau_f)) = cubic_times(&leg.profile) {
            times[1] = Some(start + tau_f);
            times[2] = Some(start + tau_f + overrun_of(leg, &self.config));
            times[3] = (tau_a > T::zero()).then_some(start + tau_a);
        }
        times
            .into_iter()
            .flatten()
            .filter(|&b| b > t)
            .fold(None, |m: Option<T>, b| Some(m.map_or(b, |m| m.min(b))))
    }
}

/// The command `c` of a feedback law with the speed v + g·a added, and ω changed by −b2 times
/// that (eq. (17) keeps α̇ = −kα): g·a enters ω as g·(b2·a), the bounded product.
fn add<T: Real>(c: Command<T>, v: T, g: T, z: &CircleMap<T>) -> Command<T> {
    if v == T::zero() && g == T::zero() {
        return c;
    }
    let extra = (v + (g * z.a).saturate()).saturate();
    let turn = ((z.b2 * v).saturate() + (g * z.b2_a).saturate()).saturate();
    Command {
        v: (c.v + extra).saturate(),
        omega: (c.omega - turn).saturate(),
    }
}

/// The command for a profile speed `v`: ω = −b2·v − k·α, eq. (17).
fn profile_command<T: Real>(k: T, v: T, z: &CircleMap<T>) -> Command<T> {
    let b2_v = (z.b2 * v).saturate();
    let omega = (-b2_v - (k * z.alpha).saturate()).saturate();
    Command { v, omega }
}

/// The leg `printed` (from the waypoints, [`Path::leg`]) as the sequencer drives it after a switch
/// that measured `at` (proofs/profiles.md §1, §5). Under [`ProfileFrom::Waypoint`] only the
/// terminal law may change (to [`TerminalLaw::Cruise`] from the waypoint values); under
/// [`ProfileFrom::Switch`] the profile starts from the measured speed and covers the measured arc
/// length, and where the measured values leave it undefined the waypoint values are used.
fn live_leg<T: Real>(printed: Leg<T>, config: &Config<T>, gamma: T, at: &AtSwitch<T>) -> Leg<T> {
    let zero = T::zero();
    let terminal = matches!(
        printed.profile,
        Profile::Terminal { .. } | Profile::TerminalFromRest
    );
    let mut leg = printed;
    if config.profile_from == ProfileFrom::Waypoint {
        if let (true, TerminalLaw::Cruise, true) =
            (terminal, config.terminal, printed.v_prev != zero)
        {
            leg.profile = cruise(printed.v_prev, printed.v_prev, printed.d, T::one(), gamma)
                .unwrap_or(printed.profile);
        }
        return leg;
    }
    // After a stand-still the cart starts from rest.
    let v0 = if printed.dwell > zero { zero } else { at.v };
    leg.v_prev = v0;
    if !terminal {
        leg.profile = cubics(
            v0,
            printed.v_prev,
            leg.v_next,
            at.a,
            printed.direction,
            config.lambda_start,
        )
        // A start speed against the leg's direction and at least max(|v_{i−1}|, |v_i|)
        // (possible only off the nominal path): no cubic covers the arc; the feedback law
        // takes the cart to p_i from the speed it has (proofs/profiles.md §1).
        .unwrap_or(Profile::Approach);
        return leg;
    }
    if v0 == zero {
        leg.profile = Profile::TerminalFromRest;
        return leg;
    }
    let fitted = match config.terminal {
        TerminalLaw::Eq24 => eq24(v0, at.a, at.b1, gamma),
        TerminalLaw::Cruise => cruise(v0, printed.v_prev, at.a, at.b1, gamma),
    };
    match fitted {
        Some(profile) => leg.profile = profile,
        None if printed.v_prev == zero => leg.profile = Profile::TerminalFromRest,
        None => {
            leg = printed;
            if config.terminal == TerminalLaw::Cruise {
                leg.profile = cruise(printed.v_prev, printed.v_prev, printed.d, T::one(), gamma)
                    .unwrap_or(printed.profile);
            }
        }
    }
    leg
}

/// The live cubics of a leg (proofs/profiles.md §1) from the start speed `v0` to `v_next` = v_i
/// over the measured arc length `a` in the direction `direction`: one cubic from v0 to v_i,
/// unless `v_mid` = v_{i−1} is faster than both ends, when the first cubic, from v0 to v_{i−1},
/// covers the fraction φ = |v_{i−1} − v0|/(2(|v_{i−1}| + |v0|)) ∈ (0, 1/2) of |a| and the second,
/// from v_{i−1} to v_i, the rest. A leg from rest to rest is [`Profile::Approach`]. A start speed
/// against the motion is turned round by a first cubic from v0 to v_m, the faster of v_{i−1} and
/// v_i, over τ_a = min(2/λ, |a|/(|v_m| + |v0|)) (`lambda` = λ), and the second, from v_m to v_i,
/// covers the rest. `None` where no such profile moves the cart towards p_i.
fn cubics<T: Real>(
    v0: T,
    v_mid: T,
    v_next: T,
    a: T,
    direction: T,
    lambda: T,
) -> Option<Profile<T>> {
    let zero = T::zero();
    let two = T::lit(2.0);
    let toward = |v: T| v * direction > zero;
    let dist = a.abs();
    if a * direction > zero || dist == zero {
        return None;
    }
    if toward(-v0) {
        // Against the motion: turn round within 2/λ, backing at most |v0|·τ_a/2, then cover the
        // rest from the faster of v_{i−1} and v_i (proofs/profiles.md §1 (d)).
        let v_m = if v_mid.abs() > v_next.abs() {
            v_mid
        } else {
            v_next
        };
        if !toward(v_m) || v_m.abs() <= v0.abs() || !toward(v_m + v_next) {
            return None;
        }
        let tau_a = (two / lambda).min(dist / (v_m.abs() + v0.abs()));
        let first = (v_m.abs() - v0.abs()) * tau_a / two;
        let tau_f = tau_a + two * (dist - first) / (v_m + v_next).abs();
        return (tau_a.is_finite() && tau_f.is_finite() && tau_f > tau_a).then_some(
            Profile::Cubics {
                v_mid: v_m,
                tau_a,
                tau_f,
            },
        );
    }
    // Two cubics only for a hump: v_{i−1} faster than both ends. Otherwise one cubic from v0 to
    // v_i, which covers the arc at a mean speed of at least max(|v0|, |v_i|)/2 ≥ |v_{i−1}|/2.
    if v_mid.abs() <= v0.abs().max(v_next.abs()) {
        if v0 == zero && v_next == zero {
            return Some(Profile::Approach);
        }
        if !toward(v0 + v_next) {
            return None;
        }
        let tau_f = two * dist / (v0 + v_next).abs();
        return tau_f.is_finite().then_some(Profile::Cubics {
            v_mid: v0,
            tau_a: zero,
            tau_f,
        });
    }
    if !toward(v0 + v_mid) || !toward(v_mid + v_next) {
        return None;
    }
    let phi = (v_mid - v0).abs() / (two * (v_mid.abs() + v0.abs()));
    let tau_a = two * phi * dist / (v0 + v_mid).abs();
    let tau_f = tau_a + two * (T::one() - phi) * dist / (v_mid + v_next).abs();
    (tau_a.is_finite() && tau_f.is_finite()).then_some(Profile::Cubics {
        v_mid,
        tau_a,
        tau_f,
    })
}

/// (τ_a, τ_f) of a cubic profile: the joint of the two live cubics (0 for one) and the end.
fn cubic_times<T: Real>(profile: &Profile<T>) -> Option<(T, T)> {
    match *profile {
        Profile::Cubic { tau_f } => Some((T::zero(), tau_f)),
        Profile::Cubics { tau_a, tau_f, .. } => Some((tau_a, tau_f)),
        _ => None,
    }
}

/// Eq. (24)'s δ and λ for v(0) = `v`, v̇(0) = 0 at arc length `a` with b1 = `b1` (b1 held
/// constant): δ = 1 + v/(γ b1 a), λ = v²/(γ a² δ); `None` unless 0 < δ < 1 and λ > 0 is finite.
fn eq24<T: Real>(v: T, a: T, b1: T, gamma: T) -> Option<Profile<T>> {
    let delta = T::one() + v / (gamma * b1 * a);
    let lambda = v * v / (gamma * a * a * delta);
    (delta > T::zero() && delta < T::one() && lambda > T::zero() && lambda.is_finite())
        .then_some(Profile::Terminal { delta, lambda })
}

/// The cruise law for v(0) = `v` at arc length `a` with b1 = `b1`, cruising at |`v_n`|:
/// V(0) = |v|/b1, x(0) = γ|a|/V(0), w = min(1/2, x(0) − 1), and V(τ) on the cubic of eq. (19)
/// from V(0) to |v_n| over |a|/(V(0) + |v_n|) (the time that cubic takes over half the arc);
/// `None` unless b1 > 0, v moves towards p_n and x(0) > 1 (the measured form of the terminal
/// condition γ > −v_{n−1}/d_{n−1}).
fn cruise<T: Real>(v: T, v_n: T, a: T, b1: T, gamma: T) -> Option<Profile<T>> {
    let zero = T::zero();
    let v_start = v.abs() / b1;
    let v_cruise = v_n.abs();
    let x0 = gamma * a.abs() / v_start;
    let tau_ramp = if v_start == v_cruise {
        zero
    } else {
        a.abs() / (v_start + v_cruise)
    };
    let ok = b1 > zero
        && v * a < zero
        && x0 > T::one()
        && x0.is_finite()
        && v_start.is_finite()
        && v_cruise > zero
        && tau_ramp.is_finite();
    ok.then(|| Profile::Cruise {
        v_start,
        v_cruise,
        tau_ramp,
        v_switch: v.abs(),
        w: T::lit(0.5).min(x0 - T::one()),
    })
}

/// The factor f = ψ_w(x)/x of the cruise law (proofs/profiles.md §5): 1 for x ≤ 1 − w (eq. (14)
/// itself), 1/x for x ≥ 1 + w (cruise at V), and between them the quadratic bend
/// ψ_w(x) = x − (x − 1 + w)²/(4w), which joins the two with a continuous slope.
#[must_use]
pub fn cruise_factor<T: Real>(x: T, w: T) -> T {
    let one = T::one();
    if x <= one - w {
        one
    } else if x >= one + w {
        one / x
    } else {
        let u = x - one + w;
        (x - u * u / (T::lit(4.0) * w)) / x
    }
}

/// The factor of the feedback law started from rest at τ = 0: 1 − e^{−λτ} of eq. (22) under
/// [`ProfileFrom::Waypoint`]; under [`ProfileFrom::Switch`] the ramp 1 − (1 + λτ)e^{−λτ}, which
/// also starts with zero slope, so that v̇(0⁺) = 0 (proofs/profiles.md §2).
fn from_rest<T: Real>(tau: T, config: &Config<T>) -> T {
    let l = config.lambda_start * tau;
    from_rest_at(l, (-l).exp(), config)
}

/// [`from_rest`] at λτ = `l`, given e = e^{−l}.
fn from_rest_at<T: Real>(l: T, e: T, config: &Config<T>) -> T {
    match config.profile_from {
        ProfileFrom::Waypoint => T::one() - e,
        ProfileFrom::Switch => T::one() - (T::one() + l) * e,
    }
}

/// The overrun time of `leg`: ℑ, or 0 for a leg into a stop under [`ProfileFrom::Switch`].
fn overrun_of<T: Real>(leg: &Leg<T>, config: &Config<T>) -> T {
    if config.profile_from == ProfileFrom::Switch && leg.v_next == T::zero() {
        T::zero()
    } else {
        config.overrun
    }
}

/// The speed law of a phase: a profile value, the feedback v = −γ b1 a·f with factor f, the
/// feedback blended with a decaying profile speed, or the cruise law.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Speed<T> {
    Profile(T),
    Feedback(T),
    /// v = −γ f b1 a + `v` + `g`·a.
    Blend {
        f: T,
        v: T,
        g: T,
    },
    /// The cruise law at V = `v`, its speed held at most `u`, plus `vb` + `g`·a.
    Cruise {
        v: T,
        w: T,
        g: T,
        u: T,
        vb: T,
    },
}

/// The phase of leg `leg` at `tau_phase` since its switch, and its speed law evaluated at `tau`.
///
/// The two times differ only inside a step of the continuous-time integrator, which is cut at
/// every breakpoint and evaluates the whole step in the phase of its midpoint; elsewhere both
/// are τ. The boundaries belong to the earlier phase (τ ≤ τ_f is on the cubic).
/// `bumps` = (g, bump_v, μ) is the jump at the switch taken back by the feedback laws, with the
/// decay rate μ of bump_v
/// (proofs/profiles.md §2), (0, 0) under [`ProfileFrom::Waypoint`].
fn leg_phase<T: Real>(
    leg: &Leg<T>,
    tau_phase: T,
    tau: T,
    config: &Config<T>,
    bumps: (T, T, T),
) -> (Phase, Speed<T>) {
    let (bump, bump_v, bump_rate) = bumps;
    if tau_phase < leg.dwell {
        return (Phase::StandStill, Speed::Profile(T::zero()));
    }
    let tau_phase = tau_phase - leg.dwell;
    let tau = (tau - leg.dwell).max(T::zero());
    // x·e^{−μτ}; a term that is zero (no jump at the switch, the usual case) is x itself, to the
    // sign of zero, because τ ≥ 0 is never NaN and e^{−μτ} ∈ [0, 1].
    let fade = |x: T, mu: T, tau: T| {
        if x == T::zero() {
            x
        } else {
            x * (-mu * tau).exp()
        }
    };
    // The feedback law blended in (proofs/profiles.md §2): from the speed v0 ≠ 0 it takes over,
    // v = −γ b1 a (1 − e^{−λτ}) + v0 e^{−λτ}; from rest, v = −γ b1 a f(τ) with the ramp f of
    // [`from_rest`]; either with the bump g·a·e^{−λτ} of the switch.
    // The speed v0 decays at the rate μ (λ for the overrun speed v_I).
    // One exponential e^{−λτ} serves the ramp, the bump and, at the rate λ, the speed.
    // `rest`: a leg from rest (a rest-to-rest leg, the terminal leg from rest), on which v0 is
    // the bump of the switch and the law's factor is the ramp from rest whatever v0 is, so that
    // v̇(0⁺) is the bump's alone (proofs/profiles.md §2 (b)).
    let blend_in = |tau: T, v0: T, g: T, mu: T, rest: bool| {
        let l = config.lambda_start * tau;
        let e = (-l).exp();
        let f = if rest || v0 == T::zero() {
            from_rest_at(l, e, config)
        } else {
            T::one() - e
        };
        if v0 == T::zero() && g == T::zero() {
            Speed::Feedback(f)
        } else {
            Speed::Blend {
                f,
                v: if mu == config.lambda_start {
                    v0 * e
                } else {
                    fade(v0, mu, tau)
                },
                g: g * e,
            }
        }
    };
    match leg.profile {
        Profile::Cubic { .. } | Profile::Cubics { .. } => {
            let (tau_a, tau_f) = cubic_times(&leg.profile).unwrap_or((T::zero(), T::zero()));
            let hold = overrun_of(leg, config);
            if tau_phase <= tau_f {
                let v = match leg.profile {
                    Profile::Cubics { v_mid, .. } if tau < tau_a => {
                        cubic(leg.v_prev, v_mid, tau / tau_a)
                    }
                    Profile::Cubics { v_mid, .. } => {
                        cubic(v_mid, leg.v_next, (tau - tau_a) / (tau_f - tau_a))
                    }
                    _ => cubic(leg.v_prev, leg.v_next, tau / tau_f),
                };
                (Phase::Transit, Speed::Profile(v))
            } else if tau_phase <= tau_f + hold {
                (Phase::Overrun, Speed::Profile(leg.v_next))
            } else if config.profile_from == ProfileFrom::Switch {
                (
                    Phase::Feedback,
                    blend_in(
                        (tau - tau_f - hold).max(T::zero()),
                        leg.v_next,
                        T::zero(),
                        config.lambda_start,
                        false,
                    ),
                )
            } else {
                (Phase::Feedback, Speed::Feedback(T::one()))
            }
        }
        Profile::Approach => (
            Phase::Approach,
            blend_in(tau, bump_v, bump, bump_rate, true),
        ),
        Profile::Terminal { delta, lambda } => {
            let f = T::one() - delta * (-lambda * tau).exp();
            let speed = if bump == T::zero() && bump_v == T::zero() {
                Speed::Feedback(f)
            } else {
                Speed::Blend {
                    f,
                    v: fade(bump_v, bump_rate, tau),
                    g: fade(bump, config.lambda_start, tau),
                }
            };
            (Phase::Terminal, speed)
        }
        Profile::TerminalFromRest => (
            Phase::Terminal,
            blend_in(tau, bump_v, bump, bump_rate, true),
        ),
        Profile::Cruise {
            v_start,
            v_cruise,
            tau_ramp,
            v_switch,
            w,
        } => {
            let (v, u) = if tau < tau_ramp {
                let s = tau / tau_ramp;
                (cubic(v_start, v_cruise, s), cubic(v_switch, v_cruise, s))
            } else if tau_ramp > T::zero() {
                (v_cruise, v_cruise)
            } else {
                (v_cruise, v_cruise.max(v_switch))
            };
            (
                Phase::Terminal,
                Speed::Cruise {
                    v,
                    w,
                    g: fade(bump, config.lambda_start, tau),
                    u,
                    vb: fade(bump_v, bump_rate, tau),
                },
            )
        }
    }
}

/// The cubic of eq. (19) at s = τ/τ_f ∈ [0, 1]: v_{i−1} + Δv (3s² − 2s³).
#[must_use]
pub fn cubic<T: Real>(v_prev: T, v_next: T, s: T) -> T {
    let s = s.max(T::zero()).min(T::one());
    let v = v_prev + (v_next - v_prev) * s * s * (T::lit(3.0) - T::lit(2.0) * s);
    // Rounding can put v an ulp outside [v_prev, v_next] (and give a stop the wrong sign).
    v.max(v_prev.min(v_next)).min(v_prev.max(v_next))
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

impl<S: AsRef<[Waypoint<T>]>, T: Real> crate::controller::Hybrid<T> for SequencerBase<S, T> {
    fn command_at(&self, phase_time: T, t: T, q: &Pose<T>) -> Step<T> {
        SequencerBase::command_at(self, phase_time, t, q)
    }
    fn guard(&self, t: T, q: &Pose<T>) -> Option<T> {
        SequencerBase::guard(self, t, q)
    }
    fn crossing_guard(&self, q: &Pose<T>) -> Option<T> {
        SequencerBase::crossing_guard(self, q)
    }
    fn fire(&mut self, t: T, q: &Pose<T>) -> Event {
        SequencerBase::fire(self, t, q)
    }
    fn next_breakpoint(&self, t: T) -> Option<T> {
        SequencerBase::next_breakpoint(self, t)
    }
}
