//! The plain C structs and enumerations of the boundary, their checks (every number finite,
//! every enumeration value one of its constants) and their conversions to and from the crate's
//! types. Nothing here allocates.

use crate::error::{Error, SordalenStatus};
use sordalen::limits::Limits;
use sordalen::sequencer::{Config, Phase, ProfileFrom, SpeedScale, Switch, TerminalLaw};
use sordalen::{Command, Pose, Waypoint};

/// The error for the argument `name` = `value` that is not finite.
pub fn not_finite(name: &str, value: f64) -> Error {
    Error::new(
        SordalenStatus::NotFinite,
        format!("{name} is not finite ({value})"),
    )
}

/// `value` if it is finite, else the error naming `name`.
pub fn finite(name: &str, value: f64) -> Result<f64, Error> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(not_finite(name, value))
    }
}

/// The error for an out-of-range argument `name`.
pub fn invalid(name: &str, what: impl core::fmt::Display) -> Error {
    Error::new(SordalenStatus::InvalidArgument, format!("{name}: {what}"))
}

/// A pose (x, y, θ) (m, m, rad).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenPose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// θ (rad).
    pub theta: f64,
}

impl SordalenPose {
    /// The crate's pose, every coordinate finite; `name` names the argument.
    pub fn checked(&self, name: &str) -> Result<Pose<f64>, Error> {
        Ok(Pose::new(
            finite(&format!("{name}.x"), self.x)?,
            finite(&format!("{name}.y"), self.y)?,
            finite(&format!("{name}.theta"), self.theta)?,
        ))
    }
}

impl From<Pose<f64>> for SordalenPose {
    fn from(p: Pose<f64>) -> Self {
        Self {
            x: p.x,
            y: p.y,
            theta: p.theta,
        }
    }
}

/// A command (v, ω) (m/s, rad/s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenCommand {
    /// The speed v (m/s).
    pub v: f64,
    /// The turn rate ω (rad/s).
    pub omega: f64,
}

impl From<Command<f64>> for SordalenCommand {
    fn from(u: Command<f64>) -> Self {
        Self {
            v: u.v,
            omega: u.omega,
        }
    }
}

/// A waypoint p_i of a path: its pose, the speed v_i (m/s) there (negative reversing, 0 a
/// stop), the accuracy ε_i (m) > 0 and the stand-still time T_i (s) ≥ 0 (0 for none).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenWaypoint {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// θ (rad).
    pub theta: f64,
    /// v_i (m/s).
    pub v: f64,
    /// ε_i (m).
    pub eps: f64,
    /// T_i (s).
    pub dwell: f64,
}

impl From<SordalenWaypoint> for Waypoint<f64> {
    /// The crate's waypoint, unchecked: `Path::new` checks it and names the waypoint.
    fn from(w: SordalenWaypoint) -> Self {
        Waypoint::new(Pose::new(w.x, w.y, w.theta), w.v, w.eps).with_dwell(w.dwell)
    }
}

/// Actuator limits (proofs/limits.md): each finite and > 0, or exactly 0 for "not limited".
/// `{0, 0, 0, 0}` is no limits.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SordalenLimits {
    /// |v| ≤ v_max (m/s).
    pub v_max: f64,
    /// |ω| ≤ omega_max (rad/s).
    pub omega_max: f64,
    /// |Δv| ≤ accel_max·h between samples h apart (m/s²).
    pub accel_max: f64,
    /// |Δω| ≤ alpha_max·h between samples h apart (rad/s²).
    pub alpha_max: f64,
}

impl SordalenLimits {
    /// The crate's limits; a field that is 0 is not limited, any other value goes through the
    /// crate's check (finite and > 0), whose error names the field.
    pub fn checked(&self) -> Result<Limits<f64>, Error> {
        let mut limits = Limits::none();
        if self.v_max != 0.0 {
            limits = limits.with_v_max(self.v_max).map_err(Error::from)?;
        }
        if self.omega_max != 0.0 {
            limits = limits.with_omega_max(self.omega_max).map_err(Error::from)?;
        }
        if self.accel_max != 0.0 {
            limits = limits.with_accel_max(self.accel_max).map_err(Error::from)?;
        }
        if self.alpha_max != 0.0 {
            limits = limits.with_alpha_max(self.alpha_max).map_err(Error::from)?;
        }
        Ok(limits)
    }
}

/// Where a leg's speed profile takes its start values from (`SordalenConfig::profile_from`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenProfileFrom {
    /// The default: from the speed commanded at the switch (proofs/profiles.md).
    Switch = 0,
    /// As printed in the paper: from the waypoint speeds.
    Waypoint = 1,
}

/// The terminal leg's speed law (`SordalenConfig::terminal`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenTerminalLaw {
    /// The default: cruise, then the point law (proofs/profiles.md §5).
    Cruise = 0,
    /// Eq. (24) as printed.
    Eq24 = 1,
}

/// The speed scale of the default rules (`SordalenConfig::speed_scale`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenSpeedScale {
    /// The default: the largest |v_i| of the path.
    Path = 0,
    /// `SordalenConfig::speed_scale_value` (m/s), finite and > 0.
    Fixed = 1,
    /// None.
    Off = 2,
}

/// The sequencer's settings, field for field those of the Rust `sequencer::Config`. Fill one
/// with `sordalen_config_default` or `sordalen_config_paper` and change what you need. The
/// enumeration fields are `uint32_t` holding one of the constants of their enumeration
/// (`SordalenProfileFrom`, `SordalenTerminalLaw`, `SordalenSpeedScale`); another value is
/// `SORDALEN_STATUS_INVALID_ARGUMENT`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SordalenConfig {
    /// λ of eq. (22) (1/s), > 0; default 1.
    pub lambda_start: f64,
    /// ℑ of eq. (21) (s), ≥ 0; default 1.
    pub overrun: f64,
    /// The arrival distance to p_n (m), > 0; default 1.5e-8.
    pub arrival_distance: f64,
    /// The arrival heading error (rad), > 0; default 1.5e-8.
    pub arrival_heading: f64,
    /// The arrival window (s), ≥ 0; default 0.
    pub arrival_window: f64,
    /// A `SordalenProfileFrom`; default `SORDALEN_PROFILE_FROM_SWITCH`.
    pub profile_from: u32,
    /// A `SordalenTerminalLaw`; default `SORDALEN_TERMINAL_LAW_CRUISE`.
    pub terminal: u32,
    /// The stop speed (m/s), ≥ 0; default 1e-4.
    pub stop_speed: f64,
    /// A `SordalenSpeedScale`; default `SORDALEN_SPEED_SCALE_PATH`.
    pub speed_scale: u32,
    /// The speed of `SORDALEN_SPEED_SCALE_FIXED` (m/s); read only with it.
    pub speed_scale_value: f64,
}

impl From<Config<f64>> for SordalenConfig {
    fn from(c: Config<f64>) -> Self {
        let (speed_scale, speed_scale_value) = match c.speed_scale {
            SpeedScale::Path => (SordalenSpeedScale::Path, 0.0),
            SpeedScale::Fixed(v) => (SordalenSpeedScale::Fixed, v),
            SpeedScale::Off => (SordalenSpeedScale::Off, 0.0),
        };
        Self {
            lambda_start: c.lambda_start,
            overrun: c.overrun,
            arrival_distance: c.arrival_distance,
            arrival_heading: c.arrival_heading,
            arrival_window: c.arrival_window,
            profile_from: match c.profile_from {
                ProfileFrom::Switch => SordalenProfileFrom::Switch,
                ProfileFrom::Waypoint => SordalenProfileFrom::Waypoint,
            } as u32,
            terminal: match c.terminal {
                TerminalLaw::Cruise => SordalenTerminalLaw::Cruise,
                TerminalLaw::Eq24 => SordalenTerminalLaw::Eq24,
            } as u32,
            stop_speed: c.stop_speed,
            speed_scale: speed_scale as u32,
            speed_scale_value,
        }
    }
}

impl SordalenConfig {
    /// The crate's configuration, its enumeration fields checked here (the numbers are checked
    /// by `Sequencer::new`, whose error names the field).
    pub fn checked(&self) -> Result<Config<f64>, Error> {
        let profile_from = match self.profile_from {
            0 => ProfileFrom::Switch,
            1 => ProfileFrom::Waypoint,
            other => {
                return Err(invalid(
                    "config.profile_from",
                    format!("{other} is not 0 (switch) or 1 (waypoint)"),
                ));
            }
        };
        let terminal = match self.terminal {
            0 => TerminalLaw::Cruise,
            1 => TerminalLaw::Eq24,
            other => {
                return Err(invalid(
                    "config.terminal",
                    format!("{other} is not 0 (cruise) or 1 (eq24)"),
                ));
            }
        };
        let speed_scale = match self.speed_scale {
            0 => SpeedScale::Path,
            1 => SpeedScale::Fixed(self.speed_scale_value),
            2 => SpeedScale::Off,
            other => {
                return Err(invalid(
                    "config.speed_scale",
                    format!("{other} is not 0 (path), 1 (fixed) or 2 (off)"),
                ));
            }
        };
        Ok(Config {
            lambda_start: self.lambda_start,
            overrun: self.overrun,
            arrival_distance: self.arrival_distance,
            arrival_heading: self.arrival_heading,
            arrival_window: self.arrival_window,
            profile_from,
            terminal,
            stop_speed: self.stop_speed,
            speed_scale,
        })
    }
}

/// The phase of a controller (Section III).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenPhase {
    /// Converging to p_1 (the point law: away from its goal).
    Start = 0,
    /// Standing still at a stop.
    StandStill = 1,
    /// On the cubic speed profile.
    Transit = 2,
    /// Holding the waypoint speed after the profile.
    Overrun = 3,
    /// The feedback law after the overrun.
    Feedback = 4,
    /// A leg from rest to rest after a stand-still.
    Approach = 5,
    /// The terminal leg.
    Terminal = 6,
    /// Within the arrival distance of the goal, turning onto its heading.
    Align = 7,
    /// Arrived: the command is zero from then on (latched for the sequencer).
    Arrived = 8,
}

impl From<Phase> for SordalenPhase {
    fn from(p: Phase) -> Self {
        match p {
            Phase::Start => Self::Start,
            Phase::StandStill => Self::StandStill,
            Phase::Transit => Self::Transit,
            Phase::Overrun => Self::Overrun,
            Phase::Feedback => Self::Feedback,
            Phase::Approach => Self::Approach,
            Phase::Terminal => Self::Terminal,
            Phase::Align => Self::Align,
            Phase::Arrived => Self::Arrived,
        }
    }
}

/// Whether, and why, the index advanced at a step.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenSwitch {
    /// It did not.
    None = 0,
    /// |a| ≤ ε_I at this sample.
    Reached = 1,
    /// The cart crossed the y axis of p_I between two samples.
    Crossed = 2,
}

impl From<Option<Switch>> for SordalenSwitch {
    fn from(s: Option<Switch>) -> Self {
        match s {
            None => Self::None,
            Some(Switch::Reached) => Self::Reached,
            Some(Switch::Crossed) => Self::Crossed,
        }
    }
}

/// What one step decided: the command to hold until the next sample, and the state after it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SordalenStep {
    /// The speed v (m/s).
    pub v: f64,
    /// The turn rate ω (rad/s).
    pub omega: f64,
    /// I, the 1-based index of the point of attraction after this step's switch (1 for the
    /// point law).
    pub index: usize,
    /// The phase after this step.
    pub phase: SordalenPhase,
    /// Whether, and why, the index advanced at this step.
    pub switched: SordalenSwitch,
    /// The arc length a about the point of attraction that the command used (m).
    pub a: f64,
    /// The heading error α about it (rad).
    pub alpha: f64,
    /// The time scale s of the limits, 0 ≤ s ≤ 1 (1 without limits).
    pub scale: f64,
}

impl From<sordalen::Step<f64>> for SordalenStep {
    fn from(s: sordalen::Step<f64>) -> Self {
        Self {
            v: s.command.v,
            omega: s.command.omega,
            index: s.index,
            phase: s.phase.into(),
            switched: s.switch.into(),
            a: s.a,
            alpha: s.alpha,
            scale: s.scale,
        }
    }
}

/// The crate's errors at the boundary: their status, and their own message (which names the
/// field, the waypoint or the route pose).
macro_rules! from_error {
    ($($ty:ty => $status:ident),* $(,)?) => {$(
        impl From<$ty> for Error {
            fn from(e: $ty) -> Self {
                Error::new(SordalenStatus::$status, e.to_string())
            }
        }
    )*};
}

from_error! {
    sordalen::GainsError => Gains,
    sordalen::LimitsError => Limits,
    sordalen::ArrivalError => Arrival,
    sordalen::ConfigError => Config,
    sordalen::PathError => Path,
    sordalen::route::RouteError => Route,
}
