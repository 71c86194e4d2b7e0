//! The sequencer's configuration: the constants the paper leaves open, the rules chosen where it
//! is loose ([`ProfileFrom`], [`TerminalLaw`], [`SpeedScale`]), the arrival tolerances, and the
//! rule that sets them from the measurement noise ([`Config::for_noise`], proofs/noise.md §2).

#[cfg(doc)]
use super::Sequencer;
use crate::real::{self, OutOfRange, Real};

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

    /// Every field finite and in its range (the check of [`Sequencer::new`]): λ, the arrival
    /// distance and heading and a fixed speed scale > 0; the overrun, the arrival window and the
    /// stop speed ≥ 0.
    pub(super) fn validate(&self) -> Result<(), ConfigError> {
        real::positive("lambda_start", self.lambda_start)?;
        real::non_negative("overrun", self.overrun)?;
        real::positive("arrival_distance", self.arrival_distance)?;
        real::positive("arrival_heading", self.arrival_heading)?;
        real::non_negative("arrival_window", self.arrival_window)?;
        real::non_negative("stop_speed", self.stop_speed)?;
        if let SpeedScale::Fixed(v) = self.speed_scale {
            real::positive("speed_scale", v)?;
        }
        Ok(())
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

impl From<OutOfRange> for ConfigError {
    fn from(e: OutOfRange) -> Self {
        Self::OutOfRange {
            field: e.field,
            value: e.value,
            range: e.range,
        }
    }
}
