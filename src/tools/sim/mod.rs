//! Closed-loop simulation of the cart under the point law or the sequencer (feature `sim`).
//!
//! Two modes:
//! - [`Mode::Continuous`]: fixed-step classical RK4 on the switched system. Every step is cut at
//!   the clock breakpoints of the current leg (end of a stand-still, τ_f, τ_f + ℑ), and the state
//!   events (|a| − ε_I = 0, arrival) are located inside a step to [`EVENT_TIME_TOL`] by the
//!   Illinois variant of regula falsi on the RK4 step length; the step then restarts in the new
//!   mode (proofs/simulator.md). It drives the controller's continuous-time view, [`Hybrid`].
//! - [`Mode::Sampled`]: a zero-order hold at period h, with eq. (1) solved exactly between samples
//!   ([`Pose::advance`]) and [`Controller::step`](crate::controller::Controller::step) called at
//!   every sample, as on a robot.
//!
//! Optional seeded Gaussian noise is added to the pose the controller measures (sampled mode).
//!
//! The simulator drives only the controller traits
//! ([`Controller`](crate::controller::Controller), [`Hybrid`]): the sequencer
//! ([`run_path`]) and the point law's [`crate::law::PointController`] ([`run_point`]), the same
//! controllers a user's own loop steps. Its files: `continuous` (RK4 and the event location),
//! `sampled` (the zero-order hold), `frame` (the local frame), `noise` ([`Measurement`]).

mod continuous;
mod frame;
mod noise;
mod sampled;

pub use frame::{LOCAL_GRID, local_frame, local_origin};
pub use noise::{Measurement, measured_poses};

use crate::controller::Hybrid;
use crate::law::{ArrivalError, PointLaw};
use crate::limits::Limits;
use crate::path::{Path, PathBase, Waypoint};
use crate::pose::{Command, Pose};
use crate::real::{self, OutOfRange};
use crate::sequencer::{Phase, Sequencer, SequencerBase};

use frame::{translate, translate_outcome};

/// Events are located to this accuracy in time \[s\].
pub const EVENT_TIME_TOL: f64 = 1e-12;

/// The most steps (continuous) or samples (sampled) one run may take: duration/step above this is
/// rejected ([`SimError::TooManySteps`]), since every step is recorded (64 bytes each).
pub const MAX_STEPS: f64 = 5.0e7;

/// Step counts duration/step are compared with their limits with this relative tolerance, so
/// that a quotient that rounds a few ulps above the limit (0.2/1e-7 = 2000000.0000000002) is the
/// limit.
pub const STEP_COUNT_RTOL: f64 = 1e-9;

/// Samples reserved up front; the buffer grows past this only as the run needs.
const RESERVE: usize = 1 << 20;

/// How the loop is closed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Continuous time: RK4 with fixed step `step` \[s\] and event location.
    Continuous {
        /// The RK4 step \[s\], > 0.
        step: f64,
    },
    /// Sampled data: the command is computed every `period` \[s\] and held.
    Sampled {
        /// The sampling period h \[s\], > 0.
        period: f64,
    },
}

/// Seeded Gaussian noise on the measured pose (sampled mode only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Seed of the generator (ChaCha8: reproducible across platforms).
    pub seed: u64,
    /// Standard deviation of x and y \[m\], ≥ 0.
    pub position: f64,
    /// Standard deviation of θ \[rad\], ≥ 0.
    pub heading: f64,
}

/// What to simulate for how long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Simulated time \[s\], > 0.
    pub duration: f64,
    /// Continuous or sampled.
    pub mode: Mode,
    /// Measurement noise, sampled mode only.
    pub noise: Option<Noise>,
}

/// Why a simulation could not run.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A setting is NaN, infinite or out of range.
    #[error("simulation setting {field} = {value:?} is out of range ({range})")]
    OutOfRange {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// Noise was asked for in continuous mode.
    #[error("measurement noise needs the sampled mode")]
    NoiseNeedsSampled,
    /// An acceleration limit was asked for in continuous mode, where the command has no previous
    /// sample to be limited against.
    #[error("the acceleration limits accel_max and alpha_max need the sampled mode")]
    AccelerationNeedsSampled,
    /// The continuous mode's step is too coarse to resolve the ε-neighbourhood of waypoint
    /// `index`: it needs step·max(|v_{index−1}|, |v_index|) ≤ ε_index/2.
    #[error(
        "step {step:?} s is too coarse for waypoint {index}: RK4 needs step <= {limit:?} s to resolve its accuracy eps (or use the sampled mode)"
    )]
    StepTooCoarse {
        /// The waypoint.
        index: usize,
        /// The step \[s\].
        step: f64,
        /// The largest step that resolves it \[s\].
        limit: f64,
    },
    /// duration/step exceeds [`MAX_STEPS`].
    #[error("duration / step = {steps:e} steps exceeds the limit of {MAX_STEPS:e}")]
    TooManySteps {
        /// duration/step.
        steps: f64,
    },
}

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// The controller's clock σ \[s\]: `t`, except for the sequencer under limits, whose clock
    /// advances by s·Δt (proofs/limits.md §2).
    pub clock: f64,
    /// The true pose.
    pub pose: Pose<f64>,
    /// The command applied from this instant.
    pub command: Command<f64>,
    /// The time scale s ∈ \[0, 1\] of the limits at this instant ([`Limited::scale`](crate::limits::Limited::scale)): the command
    /// is s times the law's where the curvature is kept. 1 without limits.
    pub scale: f64,
    /// Whether the command is s times the law's ([`Limited::curvature_kept`](crate::limits::Limited::curvature_kept); false only where an
    /// acceleration limit and the curvature conflicted, sampled mode).
    pub curvature_kept: bool,
    /// I, the 1-based point of attraction (1 for the point law).
    pub index: usize,
    /// The phase (`Start` … `Arrived`; the point law reports `Start` until it aligns).
    pub phase: Phase,
}

impl Sample {
    /// Whether a limit changed the law's command at this instant: s < 1 or the curvature not
    /// kept ([`Limited::is_active`](crate::limits::Limited::is_active)).
    #[must_use]
    pub fn is_limited(&self) -> bool {
        self.scale < 1.0 || !self.curvature_kept
    }
}

/// One switch of the index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchRecord {
    /// Time \[s\].
    pub t: f64,
    /// The new I.
    pub to_index: usize,
    /// v just before the switch \[m/s\].
    pub v_before: f64,
    /// v just after the switch \[m/s\].
    pub v_after: f64,
    /// The pose at the switch.
    pub pose: Pose<f64>,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Every step (continuous) or sample (sampled), from t = 0 to the end.
    pub samples: Vec<Sample>,
    /// Every switch of the index, in order.
    pub switches: Vec<SwitchRecord>,
    /// The first time the controller reported `Arrived`.
    pub arrival_time: Option<f64>,
    /// The pose the controller measured when it reported `Arrived` (with noise in sampled mode;
    /// the true pose in continuous mode), to compare with the true final pose; with an arrival
    /// window, the mean of the window's measured poses that arrival was decided on.
    pub arrival_measured: Option<Pose<f64>>,
}

impl Outcome {
    /// The last pose.
    #[must_use]
    pub fn final_pose(&self) -> Pose<f64> {
        self.samples.last().map_or_else(Pose::default, |s| s.pose)
    }

    /// max |v| over the run \[m/s\].
    #[must_use]
    pub fn max_abs_v(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.command.v.abs())
            .fold(0.0, f64::max)
    }

    /// max |ω| over the run \[rad/s\].
    #[must_use]
    pub fn max_abs_omega(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.command.omega.abs())
            .fold(0.0, f64::max)
    }
}

/// The crate's one range check ([`real::check`]: finite and `ok`) as a [`SimError`].
fn check(field: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), SimError> {
    real::check(field, value, ok, range)?;
    Ok(())
}

impl From<OutOfRange> for SimError {
    /// A setting out of range, with the same field, value and range.
    fn from(e: OutOfRange) -> Self {
        Self::OutOfRange {
            field: e.field,
            value: e.value,
            range: e.range,
        }
    }
}

impl Settings {
    /// Sampled data at the period `period` \[s\], without noise; set the duration with
    /// [`Settings::for_duration`] (a duration left at 0 fails [`Settings::validate`]).
    ///
    /// ```
    /// use sordalen::sim::{Mode, Settings};
    /// let s = Settings::sampled(0.02).for_duration(30.0);
    /// assert_eq!((s.mode, s.duration), (Mode::Sampled { period: 0.02 }, 30.0));
    /// ```
    #[must_use]
    pub const fn sampled(period: f64) -> Self {
        Self {
            duration: 0.0,
            mode: Mode::Sampled { period },
            noise: None,
        }
    }

    /// Continuous time, RK4 with the step `step` \[s\]; set the duration with
    /// [`Settings::for_duration`].
    #[must_use]
    pub const fn continuous(step: f64) -> Self {
        Self {
            duration: 0.0,
            mode: Mode::Continuous { step },
            noise: None,
        }
    }

    /// The same settings, simulating `duration` \[s\].
    #[must_use]
    pub const fn for_duration(self, duration: f64) -> Self {
        Self { duration, ..self }
    }

    /// The same settings with measurement noise (sampled mode only).
    #[must_use]
    pub const fn with_noise(self, noise: Noise) -> Self {
        Self {
            noise: Some(noise),
            ..self
        }
    }
}

impl Settings {
    /// Checks the settings (proofs/simulator.md §5) and returns the step or period \[s\].
    pub fn validate(&self) -> Result<f64, SimError> {
        check("duration", self.duration, self.duration > 0.0, "> 0")?;
        let h = match self.mode {
            Mode::Continuous { step } => {
                check("step", step, step > 0.0, "> 0")?;
                if self.noise.is_some() {
                    return Err(SimError::NoiseNeedsSampled);
                }
                step
            }
            Mode::Sampled { period } => {
                check("period", period, period > 0.0, "> 0")?;
                period
            }
        };
        // Finite and > 0 both, so the quotient is > 0 and never NaN (+∞ on overflow).
        let steps = self.duration / h;
        if steps > MAX_STEPS * (1.0 + STEP_COUNT_RTOL) {
            return Err(SimError::TooManySteps { steps });
        }
        if let Some(n) = self.noise {
            check("noise.position", n.position, n.position >= 0.0, ">= 0")?;
            check("noise.heading", n.heading, n.heading >= 0.0, ">= 0")?;
        }
        Ok(h)
    }
}

impl From<ArrivalError> for SimError {
    /// An arrival tolerance that [`PointLaw::with_arrival`] refused, as the setting out of range.
    fn from(e: ArrivalError) -> Self {
        match e {
            ArrivalError::Distance { distance } => Self::OutOfRange {
                field: "arrival_distance",
                value: distance,
                range: "> 0",
            },
            ArrivalError::Heading { heading } => Self::OutOfRange {
                field: "arrival_heading",
                value: heading,
                range: "> 0",
            },
        }
    }
}

/// Runs the sequencer's path from `start`, with the sequencer's gains and configuration, from
/// I = 1.
///
/// The run takes place in a frame local to the path (proofs/coordinates.md §3): every pose is
/// translated by the origin of [`local_frame`] at p_1 (p_1's own coordinate on an axis where it
/// is at least half of [`LOCAL_GRID`] from 0, where every input is translated exactly; not at all
/// for a path that starts within half of it of the origin), and the recorded poses are
/// translated back. A path far from the origin then gives the run of the same path near it, at
/// the float grid of the path's own extent.
///
/// In continuous mode the step must resolve every ε-neighbourhood: near p_i the vector field turns
/// at the rate |b2 v| ≤ π|v|/|a| (proofs/sequencer.md §6), so fixed-step RK4 is only meaningful with
/// step·max(|v_{i−1}|, |v_i|) ≤ ε_i/2; a coarser step is rejected ([`SimError::StepTooCoarse`]).
pub fn run_path<S: AsRef<[Waypoint<f64>]>>(
    seq: SequencerBase<S, f64>,
    start: Pose<f64>,
    settings: &Settings,
) -> Result<Outcome, SimError> {
    settings.validate()?;
    check_step(seq.path(), settings)?;
    check_limits(seq.limits(), settings)?;
    let path = seq.path();
    let inputs = path
        .waypoints()
        .iter()
        .map(|w| w.pose)
        .chain([path.goal(), start]);
    let origin = local_frame(&path.pose(1).unwrap_or(path.goal()), inputs);
    let local: Vec<Waypoint<f64>> = path
        .waypoints()
        .iter()
        .map(|w| Waypoint {
            pose: translate(&w.pose, origin, -1.0),
            ..*w
        })
        .collect();
    // The translation is exact, so the local path passes the same checks as the given one.
    let local_seq = Path::new(&local, translate(&path.goal(), origin, -1.0), seq.gains())
        .ok()
        .and_then(|p| Sequencer::new(p, *seq.config()).ok())
        .map(|s| s.with_limits(*seq.limits()));
    let Some(local_seq) = local_seq else {
        return run_checked(seq, start, settings);
    };
    let out = run_checked(local_seq, translate(&start, origin, -1.0), settings)?;
    Ok(translate_outcome(out, origin))
}

/// The check of [`run_path`] on the continuous step: step·max(|v_{i−1}|, |v_i|) ≤ ε_i/2 for every
/// intermediate waypoint i ([`SimError::StepTooCoarse`]); always `Ok` in sampled mode.
pub fn check_step<S: AsRef<[Waypoint<f64>]>>(
    path: &PathBase<S, f64>,
    settings: &Settings,
) -> Result<(), SimError> {
    if let Mode::Continuous { step } = settings.mode {
        for i in 2..path.len() {
            let (Some(leg), Some(eps)) = (path.leg(i), path.eps(i)) else {
                continue;
            };
            let limit = eps / (2.0 * leg.v_prev.abs().max(leg.v_next.abs()));
            if step > limit {
                return Err(SimError::StepTooCoarse {
                    index: i,
                    step,
                    limit,
                });
            }
        }
    }
    Ok(())
}

/// The check of [`run_path`] and [`run_point`] on the limits: acceleration limits need the
/// sampled mode ([`SimError::AccelerationNeedsSampled`]).
pub fn check_limits(limits: &Limits<f64>, settings: &Settings) -> Result<(), SimError> {
    if matches!(settings.mode, Mode::Continuous { .. }) && limits.limits_acceleration() {
        return Err(SimError::AccelerationNeedsSampled);
    }
    Ok(())
}

/// Runs the point law of Section II from `start` as a user's loop steps it: its
/// [`PointController`](crate::law::PointController) ([`PointLaw::controller`]), with the law's own
/// arrival tolerances ([`PointLaw::with_arrival`]) and limits ([`PointLaw::with_limits`]), in a
/// frame local to the reference as [`run_path`] does ([`PointLaw::with_reference`]).
pub fn run_point(
    law: PointLaw<f64>,
    start: Pose<f64>,
    settings: &Settings,
) -> Result<Outcome, SimError> {
    check_limits(law.limits(), settings)?;
    let origin = local_frame(law.reference(), [*law.reference(), start].into_iter());
    let local = law.with_reference(translate(law.reference(), origin, -1.0));
    let out = run_checked(
        local.controller(),
        translate(&start, origin, -1.0),
        settings,
    )?;
    Ok(translate_outcome(out, origin))
}

/// Closes the loop with any `controller` from `start` under `settings`, in the caller's frame:
/// the continuous mode through its [`Hybrid`] view (with its clock integrated under limits), the
/// sampled mode through [`Controller::step`](crate::controller::Controller::step). [`run_path`]
/// and [`run_point`] are this in the local frame; acceleration limits need the sampled mode
/// ([`check_limits`]).
pub fn run<C: Hybrid<f64>>(
    controller: C,
    start: Pose<f64>,
    settings: &Settings,
) -> Result<Outcome, SimError> {
    check_limits(controller.limits(), settings)?;
    run_checked(controller, start, settings)
}

/// [`run`] after the limits' check.
fn run_checked<C: Hybrid<f64>>(
    mut controller: C,
    start: Pose<f64>,
    settings: &Settings,
) -> Result<Outcome, SimError> {
    let h = settings.validate()?;
    match settings.mode {
        Mode::Continuous { .. } if !controller.limits().is_none() => Ok(
            continuous::continuous_clocked(&mut controller, start, settings.duration, h),
        ),
        Mode::Continuous { .. } => Ok(continuous::continuous(
            &mut controller,
            start,
            settings.duration,
            h,
        )),
        Mode::Sampled { .. } => Ok(sampled::sampled(
            &mut controller,
            start,
            settings.duration,
            h,
            settings.noise,
        )),
    }
}
