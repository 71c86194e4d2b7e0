//! Closed-loop simulation of the cart under the point law or the sequencer (feature `sim`).
//!
//! Two modes:
//! - [`Mode::Continuous`]: fixed-step classical RK4 on the switched system. Every step is cut at
//!   the clock breakpoints of the current leg (end of a stand-still, τ_f, τ_f + ℑ), and the state
//!   events (|a| − ε_I = 0, arrival) are located inside a step to [`EVENT_TIME_TOL`] by the
//!   Illinois variant of regula falsi on the RK4 step length; the step then restarts in the new
//!   mode (proofs/simulator.md).
//! - [`Mode::Sampled`]: a zero-order hold at period h, with eq. (1) solved exactly between samples
//!   ([`Pose::advance`]) and [`Sequencer::step`] called at every sample, as on a robot.
//!
//! Optional seeded Gaussian noise is added to the pose the controller measures (sampled mode).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::frame::error_frame;
use crate::law::{ArrivalError, PointLaw};
use crate::limits::{Limited, Limits};
use crate::path::{Path, PathBase, Waypoint};
use crate::pose::{Command, Pose, wrap_angle};
use crate::sequencer::{Config, Event, Phase, Sequencer, SequencerBase};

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
    /// The time scale s ∈ \[0, 1\] of the limits at this instant ([`Limited::scale`]): the command
    /// is s times the law's where the curvature is kept. 1 without limits.
    pub scale: f64,
    /// Whether the command is s times the law's ([`Limited::curvature_kept`]; false only where an
    /// acceleration limit and the curvature conflicted, sampled mode).
    pub curvature_kept: bool,
    /// I, the 1-based point of attraction (1 for the point law).
    pub index: usize,
    /// The phase (`Start` … `Arrived`; the point law reports `Start` until it aligns).
    pub phase: Phase,
}

impl Sample {
    /// Whether a limit changed the law's command at this instant: s < 1 or the curvature not
    /// kept ([`Limited::is_active`]).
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

fn check(field: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), SimError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(SimError::OutOfRange {
            field,
            value,
            range,
        })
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

/// A controller the simulator can close the loop with.
trait Plant {
    /// The law's command at the controller's clock `t` (no limits applied).
    fn command(&self, phase_time: f64, t: f64, q: &Pose<f64>) -> (Command<f64>, usize, Phase);
    /// The velocity limits applied to a command of the law, in continuous time.
    fn applied(&self, u: Command<f64>) -> Limited<f64> {
        Limits::none().limit_velocity(u)
    }
    /// Whether the controller has a clock that the limits slow down (the sequencer under
    /// limits): then the continuous mode integrates the clock with the pose (proofs/limits.md §2).
    fn clocked(&self) -> bool {
        false
    }
    /// The controller's clock at the time `t` of the last sample.
    fn clock(&self, t: f64) -> f64 {
        t
    }
    fn guard(&self, t: f64, q: &Pose<f64>) -> Option<f64>;
    /// A second event function whose zero also fires the event (the crossing rule).
    fn crossing_guard(&self, _q: &Pose<f64>) -> Option<f64> {
        None
    }
    fn fire(&mut self, t: f64, q: &Pose<f64>) -> Event;
    fn next_breakpoint(&self, t: f64) -> Option<f64>;
    /// The command after the limits, I, the phase, and whether the index switched.
    fn sample(&mut self, t: f64, measured: &Pose<f64>) -> (Limited<f64>, usize, Phase, bool);
    /// The measured pose arrival was decided on when it is not the arriving sample's (the mean
    /// of an arrival window, proofs/noise.md §2).
    fn decided(&self) -> Option<Pose<f64>> {
        None
    }
}

impl<S: AsRef<[Waypoint<f64>]>> Plant for SequencerBase<S, f64> {
    fn decided(&self) -> Option<Pose<f64>> {
        self.arrival_mean()
    }
    fn command(&self, phase_time: f64, t: f64, q: &Pose<f64>) -> (Command<f64>, usize, Phase) {
        let s = self.command_at(phase_time, t, q);
        (s.command, s.index, s.phase)
    }
    fn applied(&self, u: Command<f64>) -> Limited<f64> {
        self.limits().limit_velocity(u)
    }
    fn clocked(&self) -> bool {
        !self.limits().is_none()
    }
    fn clock(&self, t: f64) -> f64 {
        SequencerBase::clock(self, t)
    }
    fn guard(&self, t: f64, q: &Pose<f64>) -> Option<f64> {
        SequencerBase::guard(self, t, q)
    }
    fn crossing_guard(&self, q: &Pose<f64>) -> Option<f64> {
        SequencerBase::crossing_guard(self, q)
    }
    fn fire(&mut self, t: f64, q: &Pose<f64>) -> Event {
        SequencerBase::fire(self, t, q)
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        SequencerBase::next_breakpoint(self, t)
    }
    fn sample(&mut self, t: f64, measured: &Pose<f64>) -> (Limited<f64>, usize, Phase, bool) {
        let s = self.step(t, measured);
        let limited = Limited {
            command: s.command,
            scale: s.scale,
            curvature_kept: s.curvature_kept,
        };
        (limited, s.index, s.phase, s.switch.is_some())
    }
}

/// The point law of Section II with its stop-and-align arrival at its reference, latched.
struct PointPlant {
    law: PointLaw<f64>,
    aligning: bool,
    arrived: bool,
    /// The last command applied, after the limits, and the time of its sample.
    applied: Command<f64>,
    t_last: f64,
    /// Under limits, the clock σ at the last sample and the scale applied from it: the law has
    /// no clock of its own, but σ measures how far along its curve the cart is (proofs/limits.md
    /// §1).
    sigma: f64,
    scale_last: f64,
}

impl Plant for PointPlant {
    // The point law is autonomous: scaling its command keeps the curve with no clock to slow.
    fn applied(&self, u: Command<f64>) -> Limited<f64> {
        self.law.limits().limit_velocity(u)
    }
    fn clocked(&self) -> bool {
        !self.law.limits().is_none()
    }
    fn clock(&self, _t: f64) -> f64 {
        self.sigma
    }
    fn command(&self, _phase_time: f64, _t: f64, q: &Pose<f64>) -> (Command<f64>, usize, Phase) {
        if self.arrived {
            return (Command::default(), 1, Phase::Arrived);
        }
        if self.aligning {
            let theta_e = error_frame(q, self.law.reference()).theta_e;
            return (
                Command {
                    v: 0.0,
                    omega: -self.law.heading_gain(theta_e) * theta_e,
                },
                1,
                Phase::Align,
            );
        }
        (self.law.shaped_raw_command(q), 1, Phase::Start)
    }
    fn guard(&self, _t: f64, q: &Pose<f64>) -> Option<f64> {
        if self.arrived {
            return None;
        }
        let q_e = error_frame(q, self.law.reference());
        Some(if self.aligning {
            q_e.theta_e.abs() - self.law.arrival_heading()
        } else {
            q_e.x_e.hypot(q_e.y_e) - self.law.arrival_distance()
        })
    }
    fn fire(&mut self, _t: f64, _q: &Pose<f64>) -> Event {
        if self.aligning {
            self.arrived = true;
            Event::Arrived
        } else {
            self.aligning = true;
            Event::Aligning
        }
    }
    fn next_breakpoint(&self, _t: f64) -> Option<f64> {
        None
    }
    fn sample(&mut self, t: f64, measured: &Pose<f64>) -> (Limited<f64>, usize, Phase, bool) {
        while self.guard(t, measured).is_some_and(|g| g <= 0.0) {
            self.fire(t, measured);
        }
        let (u, i, p) = self.command(t, t, measured);
        let limited = self.law.limits().apply(u, self.applied, t - self.t_last);
        if !self.law.limits().is_none() {
            self.sigma += self.scale_last * (t - self.t_last);
            self.scale_last = limited.scale;
        } else {
            self.sigma = t;
        }
        self.t_last = t;
        if limited.command.v.is_finite() && limited.command.omega.is_finite() {
            self.applied = limited.command;
        }
        (limited, i, p, false)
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
        return run(seq, start, settings);
    };
    let out = run(local_seq, translate(&start, origin, -1.0), settings)?;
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

/// Runs the point law of Section II from `start`, with its stop-and-align arrival at the
/// tolerances of `config` (latched: once `Arrived`, the command is zero), in a frame local to the
/// reference as [`run_path`] does, and with the law's limits ([`PointLaw::with_limits`]).
pub fn run_point(
    law: PointLaw<f64>,
    config: Config<f64>,
    start: Pose<f64>,
    settings: &Settings,
) -> Result<Outcome, SimError> {
    check_limits(law.limits(), settings)?;
    let origin = local_frame(law.reference(), [*law.reference(), start].into_iter());
    let local = PointLaw::new(law.gains(), translate(law.reference(), origin, -1.0))
        .with_limits(*law.limits())
        .with_arrival(config.arrival_distance, config.arrival_heading)
        .map_err(|e| match e {
            ArrivalError::Distance { distance } => SimError::OutOfRange {
                field: "arrival_distance",
                value: distance,
                range: "> 0",
            },
            ArrivalError::Heading { heading } => SimError::OutOfRange {
                field: "arrival_heading",
                value: heading,
                range: "> 0",
            },
        })?;
    let out = run(
        PointPlant {
            law: local,
            aligning: false,
            arrived: false,
            applied: Command::default(),
            t_last: 0.0,
            sigma: 0.0,
            scale_last: 1.0,
        },
        translate(&start, origin, -1.0),
        settings,
    )?;
    Ok(translate_outcome(out, origin))
}

/// The grid \[m\] to which the simulator rounds the origin of its local frame: 2¹⁶ m.
pub const LOCAL_GRID: f64 = 65536.0;

/// The origin of the local frame for a run near `p`: its position rounded to a multiple of
/// [`LOCAL_GRID`] per axis, (0, 0) within half of it of the origin. Translating a coordinate
/// within half a grid of it is exact (proofs/coordinates.md §3).
#[must_use]
pub fn local_origin(p: &Pose<f64>) -> (f64, f64) {
    let round = |x: f64| (x / LOCAL_GRID).round() * LOCAL_GRID;
    (round(p.x), round(p.y))
}

/// The origin of the simulator's local frame for a run anchored at `anchor` whose inputs (the
/// waypoints, the goal, the start) are `poses` (proofs/coordinates.md §3). Per axis: 0 where the
/// anchor's coordinate c is below [`LOCAL_GRID`]/2 in magnitude (runs there are unchanged);
/// otherwise c itself, if every input's coordinate is translated exactly by it (Sterbenz's lemma
/// gives that for every coordinate within a factor 2 of c, so within |c|/2 ≥ 2¹⁴ m of it), so
/// that the local coordinates are of the size of the path and their float grid is the one a path
/// near the origin has; otherwise [`local_origin`]'s multiple of [`LOCAL_GRID`].
#[must_use]
pub fn local_frame(
    anchor: &Pose<f64>,
    poses: impl Iterator<Item = Pose<f64>> + Clone,
) -> (f64, f64) {
    let grid = local_origin(anchor);
    let axis = |c: f64, g: f64, coordinate: fn(&Pose<f64>) -> f64| {
        if g == 0.0 {
            return 0.0;
        }
        if poses.clone().all(|p| exact_difference(coordinate(&p), c)) {
            c
        } else {
            g
        }
    };
    (
        axis(anchor.x, grid.0, |p| p.x),
        axis(anchor.y, grid.1, |p| p.y),
    )
}

/// Whether a − b is a float (its rounding error, by Knuth's TwoSum on a + (−b), is zero).
fn exact_difference(a: f64, b: f64) -> bool {
    let s = a - b;
    let bb = s - a;
    s.is_finite() && (a - (s - bb)) + (-b - bb) == 0.0
}

/// `p` translated by `sign`·`origin`.
fn translate(p: &Pose<f64>, origin: (f64, f64), sign: f64) -> Pose<f64> {
    Pose::new(p.x + sign * origin.0, p.y + sign * origin.1, p.theta)
}

/// The outcome of a run in the local frame at `origin`, in the given frame.
fn translate_outcome(mut out: Outcome, origin: (f64, f64)) -> Outcome {
    if origin != (0.0, 0.0) {
        for s in &mut out.samples {
            s.pose = translate(&s.pose, origin, 1.0);
        }
        for s in &mut out.switches {
            s.pose = translate(&s.pose, origin, 1.0);
        }
        out.arrival_measured = out.arrival_measured.map(|p| translate(&p, origin, 1.0));
    }
    out
}

fn run<P: Plant>(mut plant: P, start: Pose<f64>, settings: &Settings) -> Result<Outcome, SimError> {
    let h = settings.validate()?;
    match settings.mode {
        Mode::Continuous { .. } if plant.clocked() => {
            Ok(continuous_clocked(&mut plant, start, settings.duration, h))
        }
        Mode::Continuous { .. } => Ok(continuous(&mut plant, start, settings.duration, h)),
        Mode::Sampled { .. } => Ok(sampled(
            &mut plant,
            start,
            settings.duration,
            h,
            settings.noise,
        )),
    }
}

/// The parts of x and y \[m\] that rounding the pose's updates has dropped so far: the continuous
/// mode adds each step's increment by compensated summation (proofs/simulator.md §1), so that
/// increments below the float grid of the position (near p_n a step moves the cart by less than
/// an ulp across its axis) are not lost step after step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Carry {
    x: f64,
    y: f64,
}

/// `a + b` rounded, and the exact remainder a + b − fl(a + b) (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// The pose after the increment (dx, dy, dθ) from `q` with the dropped parts `carry`: x and y
/// by compensated summation, θ wrapped.
fn advanced(q: &Pose<f64>, carry: &Carry, d: (f64, f64, f64)) -> (Pose<f64>, Carry) {
    let (x, cx) = two_sum(q.x, d.0 + carry.x);
    let (y, cy) = two_sum(q.y, d.1 + carry.y);
    (
        Pose::new(x, y, wrap_angle(q.theta + d.2)),
        Carry { x: cx, y: cy },
    )
}

/// One classical RK4 step of q̇ = G(q)u(t, q) of length `h` from (t, q), in the phase of
/// `phase_time`, added to q with the dropped parts `carry` ([`advanced`]).
fn rk4<P: Plant>(
    plant: &P,
    phase_time: f64,
    t: f64,
    (q, carry): (&Pose<f64>, &Carry),
    h: f64,
) -> (Pose<f64>, Carry) {
    let f =
        |t: f64, q: &Pose<f64>| q.rate(plant.applied(plant.command(phase_time, t, q).0).command);
    let at = |q: &Pose<f64>, k: &Pose<f64>, c: f64| {
        Pose::new(q.x + c * k.x, q.y + c * k.y, q.theta + c * k.theta)
    };
    let k1 = f(t, q);
    let k2 = f(t + h / 2.0, &at(q, &k1, h / 2.0));
    let k3 = f(t + h / 2.0, &at(q, &k2, h / 2.0));
    let k4 = f(t + h, &at(q, &k3, h));
    advanced(
        q,
        carry,
        (
            h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
            h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
            h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
        ),
    )
}

/// The step length in (0, h] at which `g` (a guard along the RK4 step from the step's start)
/// reaches zero, given g(0) > 0 ≥ g(h): Illinois regula falsi, to [`EVENT_TIME_TOL`], with a
/// bisection whenever the last three steps have not halved the bracket, so that it never needs
/// more than about three times the evaluations of bisection (at a multiple root, or a root that
/// regula falsi hits with g = 0 exactly, one end of the bracket stays in place).
fn locate(g: impl Fn(f64) -> f64, h: f64, g0: f64, g1: f64) -> f64 {
    let (mut lo, mut hi, mut g_lo, mut g_hi) = (0.0, h, g0, g1);
    let mut side = 0i8;
    // The bracket's width before each of the last three steps (2h: none yet).
    let mut widths = [2.0 * h; 3];
    for _ in 0..200 {
        if hi - lo <= EVENT_TIME_TOL {
            break;
        }
        let mut s = if hi - lo > 0.5 * widths[2] {
            0.5 * (lo + hi)
        } else {
            (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        };
        if !(s > lo && s < hi) {
            s = 0.5 * (lo + hi);
        }
        widths = [hi - lo, widths[0], widths[1]];
        let gs = g(s);
        if gs > 0.0 {
            lo = s;
            g_lo = gs;
            if side == 1 {
                g_hi *= 0.5;
            }
            side = 1;
        } else {
            hi = s;
            g_hi = gs;
            if side == -1 {
                g_lo *= 0.5;
            }
            side = -1;
        }
    }
    hi
}

/// An event function of the plant at a time and a pose.
type Guard<'a> = &'a dyn Fn(f64, &Pose<f64>) -> Option<f64>;

/// The earliest zero, within the RK4 step of length `step` from (t, q), of the plant's guards
/// that cross from > 0 to ≤ 0 over the step; `None` if neither does.
fn first_event<P: Plant>(
    plant: &P,
    mid: f64,
    t: f64,
    (q, carry): (&Pose<f64>, &Carry),
    q1: &Pose<f64>,
    step: f64,
) -> Option<f64> {
    let guards: [Guard<'_>; 2] = [&|s, p| plant.guard(s, p), &|_, p| plant.crossing_guard(p)];
    guards
        .iter()
        .filter_map(|guard| match (guard(t, q), guard(t + step, q1)) {
            (Some(g0), Some(g1)) if g0 > 0.0 && g1 <= 0.0 => {
                let g = |s: f64| guard(t + s, &rk4(plant, mid, t, (q, carry), s).0).unwrap_or(0.0);
                Some(locate(g, step, g0, g1))
            }
            _ => None,
        })
        .reduce(f64::min)
}

fn continuous<P: Plant>(plant: &mut P, start: Pose<f64>, duration: f64, h: f64) -> Outcome {
    let mut out = Outcome {
        samples: Vec::with_capacity(((duration / h) as usize).min(RESERVE) + 16),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let (mut t, mut q, mut carry) = (0.0, start, Carry::default());
    fire_pending(plant, (t, t), &q, &mut out);
    record(plant, (t, t), &q, &mut out);
    while t < duration && out.arrival_time.is_none() {
        let mut step = h.min(duration - t);
        let mut t_next = if step < h { duration } else { t + step };
        if let Some(b) = plant.next_breakpoint(t).filter(|&b| b < t_next) {
            step = b - t;
            t_next = b;
        }
        let mid = t + step / 2.0;
        let (q1, carry1) = rk4(plant, mid, t, (&q, &carry), step);
        match first_event(plant, mid, t, (&q, &carry), &q1, step) {
            Some(s) => {
                (q, carry) = rk4(plant, mid, t, (&q, &carry), s);
                t += s;
                let v_before = plant.applied(plant.command(t, t, &q).0).command.v;
                let event = plant.fire(t, &q);
                note_event(event, (t, t), v_before, plant, &q, &mut out);
                fire_pending(plant, (t, t), &q, &mut out);
            }
            None => {
                (q, carry) = (q1, carry1);
                t = t_next;
            }
        }
        record(plant, (t, t), &q, &mut out);
    }
    if out.arrival_time.is_some() && t < duration {
        let mut last = *out.samples.last().expect("at least the initial sample");
        last.t = duration;
        out.samples.push(last);
    }
    out
}

/// One classical RK4 step of length `h` from (σ, q) of the limited system in the caller's time:
/// q̇ = s·G(q)u(σ, q), σ̇ = s, with s = [`Limits::scale`] of the law's command u at the clock σ,
/// in the phase of `phase_time` (proofs/limits.md §2). Returns (σ, q) at the end.
fn rk4_clocked<P: Plant>(
    plant: &P,
    phase_time: f64,
    sigma: f64,
    (q, carry): (&Pose<f64>, &Carry),
    h: f64,
) -> (f64, Pose<f64>, Carry) {
    let f = |sigma: f64, q: &Pose<f64>| {
        let limited = plant.applied(plant.command(phase_time, sigma, q).0);
        (limited.scale, q.rate(limited.command))
    };
    let at = |q: &Pose<f64>, k: &Pose<f64>, c: f64| {
        Pose::new(q.x + c * k.x, q.y + c * k.y, q.theta + c * k.theta)
    };
    let (s1, k1) = f(sigma, q);
    let (s2, k2) = f(sigma + h / 2.0 * s1, &at(q, &k1, h / 2.0));
    let (s3, k3) = f(sigma + h / 2.0 * s2, &at(q, &k2, h / 2.0));
    let (s4, k4) = f(sigma + h * s3, &at(q, &k3, h));
    let (q1, carry1) = advanced(
        q,
        carry,
        (
            h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
            h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
            h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
        ),
    );
    (
        sigma + h / 6.0 * (s1 + 2.0 * s2 + 2.0 * s3 + s4),
        q1,
        carry1,
    )
}

/// The continuous mode for the sequencer under limits (proofs/limits.md §2): the state is the
/// pose and the sequencer's clock σ, integrated together in the caller's time t with
/// [`rk4_clocked`]. The clock's breakpoints are events on σ, located like the state events.
fn continuous_clocked<P: Plant>(plant: &mut P, start: Pose<f64>, duration: f64, h: f64) -> Outcome {
    let mut out = Outcome {
        samples: Vec::with_capacity(((duration / h) as usize).min(RESERVE) + 16),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let (mut t, mut sigma, mut q, mut carry) = (0.0, 0.0, start, Carry::default());
    fire_pending(plant, (t, sigma), &q, &mut out);
    record(plant, (t, sigma), &q, &mut out);
    while t < duration && out.arrival_time.is_none() {
        let step = h.min(duration - t);
        let t_next = if step < h { duration } else { t + step };
        let breakpoint = plant.next_breakpoint(sigma);
        // The phase of the step: at the clock half a step ahead, and before the next breakpoint,
        // at which the step is cut.
        let s0 = plant.applied(plant.command(sigma, sigma, &q).0).scale;
        let mut mid = sigma + 0.5 * s0 * step;
        if let Some(b) = breakpoint {
            mid = mid.min(0.5 * (sigma + b));
        }
        let (sigma1, q1, carry1) = rk4_clocked(plant, mid, sigma, (&q, &carry), step);
        let along = |s: f64| rk4_clocked(plant, mid, sigma, (&q, &carry), s);
        let crossing =
            |g: &dyn Fn(f64, &Pose<f64>) -> Option<f64>| match (g(sigma, &q), g(sigma1, &q1)) {
                (Some(g0), Some(g1)) if g0 > 0.0 && g1 <= 0.0 => {
                    let g_at = |s: f64| {
                        let (sg, p, _) = along(s);
                        g(sg, &p).unwrap_or(0.0)
                    };
                    Some(locate(g_at, step, g0, g1))
                }
                _ => None,
            };
        let event = [
            crossing(&|sg, p| plant.guard(sg, p)),
            crossing(&|_, p| plant.crossing_guard(p)),
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min);
        let clock = breakpoint.and_then(|b| crossing(&|sg, _| Some(b - sg)));
        match (event, clock) {
            (Some(s), c) if c.is_none_or(|c| s <= c) => {
                (sigma, q, carry) = along(s);
                t += s;
                let v_before = plant.applied(plant.command(sigma, sigma, &q).0).command.v;
                let event = plant.fire(sigma, &q);
                note_event(event, (t, sigma), v_before, plant, &q, &mut out);
                fire_pending(plant, (t, sigma), &q, &mut out);
            }
            (_, Some(c)) => {
                (sigma, q, carry) = along(c);
                t += c;
            }
            _ => {
                (sigma, q, carry) = (sigma1, q1, carry1);
                t = t_next;
            }
        }
        record(plant, (t, sigma), &q, &mut out);
    }
    if out.arrival_time.is_some() && t < duration {
        let mut last = *out.samples.last().expect("at least the initial sample");
        last.t = duration;
        out.samples.push(last);
    }
    out
}

/// Takes every event whose guard is already ≤ 0 at `q` and the controller's clock (bounded: each
/// advances the mode). `at` = (t, σ): the time and the controller's clock, equal but for the
/// sequencer under limits.
fn fire_pending<P: Plant>(plant: &mut P, at: (f64, f64), q: &Pose<f64>, out: &mut Outcome) {
    let sigma = at.1;
    while plant.guard(sigma, q).is_some_and(|g| g <= 0.0) {
        let v_before = plant.applied(plant.command(sigma, sigma, q).0).command.v;
        let event = plant.fire(sigma, q);
        note_event(event, at, v_before, plant, q, out);
    }
}

fn note_event<P: Plant>(
    event: Event,
    (t, sigma): (f64, f64),
    v_before: f64,
    plant: &P,
    q: &Pose<f64>,
    out: &mut Outcome,
) {
    match event {
        Event::Switched { to } => {
            let v_after = plant.applied(plant.command(sigma, sigma, q).0).command.v;
            out.switches.push(SwitchRecord {
                t,
                to_index: to,
                v_before,
                v_after,
                pose: *q,
            });
        }
        Event::Aligning | Event::Approaching | Event::LeftApproach => {}
        Event::Arrived => {
            out.arrival_time = Some(t);
            out.arrival_measured = Some(*q);
        }
    }
}

fn record<P: Plant>(plant: &P, (t, sigma): (f64, f64), q: &Pose<f64>, out: &mut Outcome) {
    let (command, index, phase) = plant.command(sigma, sigma, q);
    let limited = plant.applied(command);
    out.samples.push(Sample {
        t,
        clock: sigma,
        pose: *q,
        command: limited.command,
        scale: limited.scale,
        curvature_kept: limited.curvature_kept,
        index,
        phase,
    });
}

/// The pose the controller measures under [`Noise`], sample after sample: the true pose plus one
/// Gaussian draw each for x, y and θ (θ wrapped to (−π, π]), in that order, from ChaCha8 seeded
/// with `noise.seed`. The sampled mode measures every sample this way; [`measured_poses`] replays
/// it for a recorded run.
#[derive(Debug, Clone)]
pub struct Measurement {
    rng: ChaCha8Rng,
    noise: Noise,
}

impl Measurement {
    /// The measurement of a run with `noise`, before its first sample.
    #[must_use]
    pub fn new(noise: Noise) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(noise.seed),
            noise,
        }
    }

    /// The measured pose of the next sample, whose true pose is `q`.
    pub fn measure(&mut self, q: &Pose<f64>) -> Pose<f64> {
        let (rng, n) = (&mut self.rng, self.noise);
        let mut draw = |sigma: f64| Normal::new(0.0, sigma).map_or(0.0, |d| d.sample(rng));
        Pose::new(
            q.x + draw(n.position),
            q.y + draw(n.position),
            wrap_angle(q.theta + draw(n.heading)),
        )
    }
}

/// The pose the controller measured at each sample of a sampled run with `noise`
/// ([`Measurement`] replayed over `outcome.samples`): the recorded true pose plus the same draws.
/// For a run in a translated local frame ([`run_path`]) it equals the measurement up to the
/// rounding of the translation.
#[must_use]
pub fn measured_poses(outcome: &Outcome, noise: Noise) -> Vec<Pose<f64>> {
    let mut sensor = Measurement::new(noise);
    outcome
        .samples
        .iter()
        .map(|s| sensor.measure(&s.pose))
        .collect()
}

fn sampled<P: Plant>(
    plant: &mut P,
    start: Pose<f64>,
    duration: f64,
    h: f64,
    noise: Option<Noise>,
) -> Outcome {
    let steps = (duration / h).ceil() as usize;
    let mut out = Outcome {
        samples: Vec::with_capacity(steps.min(RESERVE) + 1),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let mut sensor = noise.map(Measurement::new);
    let mut q = start;
    let mut v_prev = 0.0;
    for k in 0..=steps {
        let t = (k as f64 * h).min(duration);
        let measured = sensor.as_mut().map_or(q, |m| m.measure(&q));
        let (limited, index, phase, switched) = plant.sample(t, &measured);
        let command = limited.command;
        if switched {
            out.switches.push(SwitchRecord {
                t,
                to_index: index,
                v_before: v_prev,
                v_after: command.v,
                pose: q,
            });
        }
        if phase == Phase::Arrived && out.arrival_time.is_none() {
            out.arrival_time = Some(t);
            out.arrival_measured = Some(plant.decided().unwrap_or(measured));
        }
        out.samples.push(Sample {
            t,
            clock: plant.clock(t),
            pose: q,
            command,
            scale: limited.scale,
            curvature_kept: limited.curvature_kept,
            index,
            phase,
        });
        v_prev = command.v;
        if k < steps {
            let dt = ((k + 1) as f64 * h).min(duration) - t;
            q = q.advance(command, dt);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::cell::Cell;

    /// A guard along a step: step length [s] ↦ g.
    type Scalar = fn(f64) -> f64;

    /// Guards with g(0) > 0 ≥ g(h), each with its zero: about linear (|a| − ε along a short
    /// step), a decay and an oscillation (simple zeros), and a triple zero.
    fn guards() -> [(Scalar, f64, f64); 4] {
        [
            (|s| 7e-4 - s, 1e-3, 7e-4),
            (
                |s| (-1000.0 * s).exp() - 0.5,
                1e-3,
                core::f64::consts::LN_2 / 1000.0,
            ),
            (|s| (2000.0 * s).cos(), 1e-3, core::f64::consts::PI / 4000.0),
            (|s| (3e-4 - s).powi(3) * 1e9, 1e-3, 3e-4),
        ]
    }

    /// Checks proofs/simulator.md §2: `locate` returns a step length with g ≤ 0 within
    /// [`EVENT_TIME_TOL`] after the zero; at the simple zeros of the decay and the oscillation,
    /// as Illinois regula falsi, in at most [`SIMPLE_ZERO_EVALUATIONS`] evaluations of the guard
    /// (bisection from a 1 ms bracket to 1e-12 s needs 30), and at any zero in at most
    /// 3⌈log₂(h/tol)⌉ + 3 (the bracket halves at least every three steps). The linear guard is in
    /// the second class: regula falsi lands on its zero with g = 0 exactly, which keeps the other
    /// end in place, and the boundary between g > 0 and g ≤ 0 is then found by bisection.
    #[test]
    fn locate_finds_the_zero_in_few_evaluations() {
        for (i, (f, h, zero)) in guards().into_iter().enumerate() {
            let calls = Cell::new(0);
            let g = |s: f64| {
                calls.set(calls.get() + 1);
                f(s)
            };
            let s = locate(g, h, f(0.0), f(h));
            assert!(f(s) <= 0.0, "g({s:e}) = {:e} > 0", f(s));
            assert!(
                s >= zero - 4.0 * f64::EPSILON * h && s - zero <= EVENT_TIME_TOL,
                "located {s:e}, zero at {zero:e}"
            );
            let halvings = (h / EVENT_TIME_TOL).log2().ceil() as usize;
            let bound = if i == 1 || i == 2 {
                SIMPLE_ZERO_EVALUATIONS
            } else {
                3 * halvings + 3
            };
            assert!(
                calls.get() <= bound,
                "{} evaluations for the zero at {zero:e}, bound {bound}",
                calls.get()
            );
        }
    }

    /// The most guard evaluations at the decay and the oscillation of [`guards`]: measured 8 and
    /// 5 (the linear guard takes 21, the triple zero 88, within 3⌈log₂(h/tol)⌉ + 3 = 93).
    const SIMPLE_ZERO_EVALUATIONS: usize = 10;
}
