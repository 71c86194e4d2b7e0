//! The names that a scenario file gives the values of an enum, one table per enum: the reader
//! ([`Scenario::from_toml`](super::Scenario::from_toml)) looks a name up in it, the emitter
//! ([`Scenario::to_waypoints_toml`](super::Scenario::to_waypoints_toml)) writes the name it
//! gives, and the error for a name outside it lists the table's names.

use crate::limits::{Limits, LimitsError};
use crate::sequencer::{ProfileFrom, SpeedScale, TerminalLaw};
use crate::sim::Mode;

use super::poses::PoseFormat;

/// The values of an enum with their names in the file, and the names as an error lists them.
pub(super) struct Names<T: 'static> {
    /// Each value with its name.
    pairs: &'static [(T, &'static str)],
    /// The names quoted and separated by commas, e.g. `"switch", "waypoint"`.
    pub(super) expected: &'static str,
}

impl<T: Copy + PartialEq> Names<T> {
    /// The value of the name `name`, `None` if the table has no such name.
    pub(super) fn value(&self, name: &str) -> Option<T> {
        self.pairs.iter().find(|(_, n)| *n == name).map(|(v, _)| *v)
    }

    /// The name of `value`, `None` if the table does not name it.
    pub(super) fn name(&self, value: T) -> Option<&'static str> {
        self.pairs
            .iter()
            .find(|(v, _)| *v == value)
            .map(|(_, n)| *n)
    }
}

/// A [`Names`] table from `value => "name"` pairs; its `expected` list is made from the same
/// names.
macro_rules! names {
    ($v0:expr => $n0:literal $(, $v:expr => $n:literal)* $(,)?) => {
        Names {
            pairs: &[($v0, $n0) $(, ($v, $n))*],
            expected: concat!("\"", $n0, "\"" $(, ", \"", $n, "\"")*),
        }
    };
}

/// `gains.profile_from` ([`ProfileFrom`]).
pub(super) const PROFILE_FROM: Names<ProfileFrom> = names!(
    ProfileFrom::Switch => "switch",
    ProfileFrom::Waypoint => "waypoint",
);

/// `gains.terminal` ([`TerminalLaw`]).
pub(super) const TERMINAL: Names<TerminalLaw> = names!(
    TerminalLaw::Cruise => "cruise",
    TerminalLaw::Eq24 => "eq24",
);

/// The named values of `gains.speed_scale` ([`SpeedScale`]); a number is
/// [`SpeedScale::Fixed`].
pub(super) const SPEED_SCALE: Names<SpeedScale<f64>> = names!(
    SpeedScale::Path => "path",
    SpeedScale::Off => "off",
);

/// `dense.format` ([`PoseFormat`]); without it the file's extension decides.
pub(super) const POSE_FORMAT: Names<PoseFormat> = names!(
    PoseFormat::Csv => "csv",
    PoseFormat::NavPath => "json",
);

/// The kinds of `simulation.mode`; the step of `[simulation]` is the RK4 step of the one and the
/// sampling period of the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum ModeKind {
    /// [`Mode::Continuous`].
    Continuous,
    /// [`Mode::Sampled`].
    Sampled,
}

impl ModeKind {
    /// The mode of this kind at `step` \[s\].
    pub(super) fn with_step(self, step: f64) -> Mode {
        match self {
            ModeKind::Continuous => Mode::Continuous { step },
            ModeKind::Sampled => Mode::Sampled { period: step },
        }
    }

    /// The kind of `mode` and its step \[s\].
    pub(super) fn of(mode: Mode) -> (ModeKind, f64) {
        match mode {
            Mode::Continuous { step } => (ModeKind::Continuous, step),
            Mode::Sampled { period } => (ModeKind::Sampled, period),
        }
    }
}

/// `simulation.mode`.
pub(super) const MODE: Names<ModeKind> = names!(
    ModeKind::Continuous => "continuous",
    ModeKind::Sampled => "sampled",
);

/// The `mode` name and the `step` \[s\] of `[simulation]` for `mode`: `("continuous", step)` or
/// `("sampled", period)`, as a scenario file writes them.
#[must_use]
pub fn mode_key(mode: Mode) -> (&'static str, f64) {
    let (kind, step) = ModeKind::of(mode);
    // The table names both kinds.
    (MODE.name(kind).unwrap_or_default(), step)
}

/// A limit's setter on [`Limits`].
type SetLimit = fn(Limits<f64>, f64) -> Result<Limits<f64>, LimitsError>;

/// A limit's getter on [`Limits`].
type GetLimit = fn(&Limits<f64>) -> Option<f64>;

/// The keys of `[limits]`, each with its setter and getter, in the order of the file.
pub(super) const LIMITS: [(&str, SetLimit, GetLimit); 4] = [
    ("v_max", Limits::with_v_max, Limits::v_max),
    ("omega_max", Limits::with_omega_max, Limits::omega_max),
    ("accel_max", Limits::with_accel_max, Limits::accel_max),
    ("alpha_max", Limits::with_alpha_max, Limits::alpha_max),
];
