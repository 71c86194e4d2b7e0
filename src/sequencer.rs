//! The Section III state machine: the index I of the point of attraction, the time τ since the
//! last switch, and the speed law of each phase, with ω = −b2 v − kα (eq. (17)) throughout.
//!
//! [`Sequencer::step`] is the sampled-data entry point: call it at every sample with the time and
//! the measured pose, apply the returned command until the next sample. It is O(1), allocates
//! nothing and never panics on finite input.

use crate::circle::{self, CircleMap};
use crate::frame::{ErrorPose, Frame};
use crate::law::{Gains, feedback_command};
use crate::path::{Leg, Path, Profile};
use crate::pose::{Command, Pose};
use crate::real::Real;

/// The constants the paper leaves open, and the arrival tolerances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config<T> {
    /// λ of eq. (22) \[1/s\], > 0; default 1.0.
    pub lambda_start: T,
    /// ℑ of eq. (21) \[s\], the time to hold v_i after τ_f before the feedback law, ≥ 0; default 1.0.
    pub overrun: T,
    /// Arrival distance \[m\] to p_n, > 0; default √ε of the float type (1.5e-8 m in f64).
    pub arrival_distance: T,
    /// Arrival heading error \[rad\] to θ_n, > 0; default √ε (1.5e-8 rad in f64).
    pub arrival_heading: T,
}

impl<T: Real> Default for Config<T> {
    fn default() -> Self {
        let tol = T::epsilon().sqrt();
        Self {
            lambda_start: T::one(),
            overrun: T::one(),
            arrival_distance: tol,
            arrival_heading: tol,
        }
    }
}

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

/// The phase of the sequencer (Section III).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// I = 1: converging to p_1 with v = −γ b1 a (1 − e^{−λt}), eq. (22).
    Start,
    /// Standing still at p_{I−1} for its stand-still time: v = 0.
    StandStill,
    /// On the cubic profile from v_{I−1} to v_I, eqs. (19)–(20).
    Transit,
    /// Holding v_I after τ_f, for the time ℑ of eq. (21).
    Overrun,
    /// After τ_f + ℑ without reaching p_I: v = −γ b1 a, eq. (21).
    Feedback,
    /// A leg from rest to rest after a stand-still: v = −γ b1 a (1 − e^{−λτ}).
    Approach,
    /// I = n: the terminal law, eq. (24).
    Terminal,
    /// Within the arrival distance of p_n: v = 0 and ω = −k θ_e turn the cart onto θ_n
    /// (proofs/sequencer.md §4).
    Align,
    /// At p_n within both arrival tolerances: the command is zero from then on.
    Arrived,
}

/// What a continuous-time event did ([`Sequencer::fire`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Event {
    /// The index advanced to `to`.
    Switched {
        /// The new I.
        to: usize,
    },
    /// The cart came within the arrival distance of p_n and started aligning.
    Aligning,
    /// The heading came within the arrival tolerance: arrived.
    Arrived,
}

/// Why the index advanced.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Switch {
    /// |a| ≤ ε_I at this sample: the paper's rule.
    Reached,
    /// The cart crossed the y axis of p_I, in its direction of motion, between the previous sample
    /// and this one without a sample inside the ε-neighbourhood (proofs/sequencer.md §5).
    Crossed,
}

/// What one step of the sequencer decided.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<T> {
    /// The command u = (v, ω) to hold until the next sample.
    pub command: Command<T>,
    /// I, the 1-based index of the point of attraction p_I after this step's switch, if any.
    pub index: usize,
    /// The phase after this step's switch.
    pub phase: Phase,
    /// The arc length a about p_I that the command used \[m\].
    pub a: T,
    /// The heading error α about p_I that the command used \[rad\].
    pub alpha: T,
    /// Whether, and why, the index advanced at this step.
    pub switch: Option<Switch>,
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
/// let path = Path::new(&legs, Pose::new(2.0, 3.0, 0.0), &gains)?;
/// let mut seq = Sequencer::new(path, gains, Config::default())?;
/// let (mut q, h) = (Pose::new(0.9, 0.9, 0.5), 1e-3);
/// for k in 0..60_000 {
///     let step = seq.step(k as f64 * h, &q);
///     q = q.advance(step.command, h);
/// }
/// assert_eq!(seq.phase(), Phase::Arrived);
/// assert!((q.x - 2.0).hypot(q.y - 3.0) < 1e-6);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sequencer<'a, T> {
    path: Path<'a, T>,
    gains: Gains<T>,
    config: Config<T>,
    /// I, 1-based.
    index: usize,
    /// The frame of p_I.
    frame: Frame<T>,
    /// The time t^I of the last switch \[s\] (0 for I = 1).
    t_switch: T,
    /// The leg I, for I ≥ 2.
    leg: Option<Leg<T>>,
    /// direction·x_e about p_I at the previous sample, for the crossing rule.
    prev_along: Option<T>,
    /// The time of the last step \[s\].
    t_last: T,
    /// Within the arrival distance of p_n (latched).
    aligning: bool,
    /// At p_n (latched).
    arrived: bool,
}

impl<'a, T: Real> Sequencer<'a, T> {
    /// The sequencer at I = 1, t = 0.
    pub fn new(path: Path<'a, T>, gains: Gains<T>, config: Config<T>) -> Result<Self, ConfigError> {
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
        Ok(Self {
            path,
            gains,
            config,
            index: 1,
            frame: Frame::new(path.pose(1).unwrap_or(path.goal())),
            t_switch: zero,
            leg: None,
            prev_along: None,
            t_last: zero,
            aligning: false,
            arrived: false,
        })
    }

    /// The path.
    #[must_use]
    pub fn path(&self) -> &Path<'a, T> {
        &self.path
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

    /// The current leg (I ≥ 2), `None` while converging to p_1.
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
            Some(leg) => leg_phase(leg, self.tau(t), self.tau(t), &self.config).0,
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

    /// One sample: switch if p_I is reached (|a| ≤ ε_I) or was crossed since the last sample,
    /// check arrival at p_n, and return the command for the pose `q` at time `t` \[s\].
    ///
    /// `t` is the time since the start, non-decreasing from one call to the next.
    pub fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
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
            let crossed =
                matches!((self.prev_along, along), (Some(p), Some(c)) if p < zero && c >= zero);
            let reached = z.a.abs() <= eps;
            if reached || crossed {
                switch = Some(if reached {
                    Switch::Reached
                } else {
                    Switch::Crossed
                });
                self.advance_index(t);
                q_e = self.frame.error(q);
                z = circle::eval(&q_e);
            }
        }
        self.prev_along = self.leg.as_ref().map(|leg| leg.direction * q_e.x_e);
        if self.index == self.path.len() && (self.aligning || self.within_distance(&q_e)) {
            self.aligning = true;
            let mut step = self.align(&q_e, &z);
            self.arrived = step.phase == Phase::Arrived;
            step.switch = switch;
            return step;
        }
        let mut step = self.evaluate(t, &z);
        step.switch = switch;
        step
    }

    /// Advances I by one at time `t`: τ restarts from 0 (no-op at I = n).
    pub fn advance_index(&mut self, t: T) {
        if self.index < self.path.len() {
            self.index += 1;
            self.t_switch = t;
            self.leg = self.path.leg(self.index);
            self.frame = Frame::new(self.target());
            self.prev_along = None;
        }
    }

    fn within_distance(&self, q_e: &ErrorPose<T>) -> bool {
        T::norm(q_e.x_e, q_e.y_e) <= self.config.arrival_distance
    }

    /// Arrival at p_n: stop, turn onto θ_n with ω = −k θ_e, and report `Arrived` once
    /// |θ_e| ≤ the arrival heading (proofs/sequencer.md §4).
    fn align(&self, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Step<T> {
        let done = q_e.theta_e.abs() <= self.config.arrival_heading;
        let omega = if done {
            T::zero()
        } else {
            -self.gains.k() * q_e.theta_e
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
            None => {
                let f = T::one() - (-self.config.lambda_start * self.tau(t)).exp();
                (Phase::Start, Speed::Feedback(f))
            }
            Some(leg) => leg_phase(leg, self.tau(phase_time), self.tau(t), &self.config),
        };
        // The feedback family uses the bounded product b2·a (circle-map.md §3).
        let command = match law {
            Speed::Profile(v) => {
                let b2_v = (z.b2 * v).saturate();
                let omega = (-b2_v - (self.gains.k() * z.alpha).saturate()).saturate();
                Command { v, omega }
            }
            Speed::Feedback(f) => feedback_command(&self.gains, f, z),
        };
        Step {
            command,
            index: self.index,
            phase,
            a: z.a,
            alpha: z.alpha,
            switch: None,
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
        if self.aligning {
            let mut step = self.align(&q_e, &z);
            step.phase = Phase::Align;
            step.command.omega = -self.gains.k() * q_e.theta_e;
            return step;
        }
        self.evaluate_in(phase_time, t, &z)
    }

    /// Continuous-time use: the event function of the current mode, whose crossing of zero from
    /// above calls for [`Sequencer::fire`]: |a| − ε_I while I < n; at I = n the distance to p_n
    /// less `arrival_distance`, then, while aligning, |θ_e| less `arrival_heading`. `None` once
    /// arrived.
    #[must_use]
    pub fn guard(&self, q: &Pose<T>) -> Option<T> {
        if self.arrived {
            return None;
        }
        let q_e = self.frame.error(q);
        Some(match self.path.eps(self.index) {
            Some(eps) => circle::eval(&q_e).a.abs() - eps,
            None if self.aligning => q_e.theta_e.abs() - self.config.arrival_heading,
            None => T::norm(q_e.x_e, q_e.y_e) - self.config.arrival_distance,
        })
    }

    /// Continuous-time use: the crossing guard of the current leg, −direction·x_e about p_I for
    /// 1 < I < n: it reaches zero when the cart crosses the y axis of p_I in its direction of
    /// motion. A coarse integrator step can carry the cart across the whole ε-neighbourhood; the
    /// crossing then counts as reaching p_I, as in sampled use (proofs/sequencer.md §5). `None`
    /// where the rule does not apply.
    #[must_use]
    pub fn crossing_guard(&self, q: &Pose<T>) -> Option<T> {
        if self.arrived || self.aligning || self.index >= self.path.len() {
            return None;
        }
        let leg = self.leg.as_ref()?;
        Some(-(leg.direction * self.frame.error(q).x_e))
    }

    /// Continuous-time use: takes the event of the current mode at time `t` (the guard reached
    /// zero): switches to p_{I+1}, or starts aligning at p_n, or arrives.
    pub fn fire(&mut self, t: T) -> Event {
        self.t_last = t;
        if self.index < self.path.len() {
            self.advance_index(t);
            Event::Switched { to: self.index }
        } else if !self.aligning {
            self.aligning = true;
            Event::Aligning
        } else {
            self.arrived = true;
            Event::Arrived
        }
    }

    /// Continuous-time use: the first time after `t` at which the phase of the current leg
    /// changes by the clock alone (end of the stand-still, τ_f, τ_f + ℑ), if any.
    #[must_use]
    pub fn next_breakpoint(&self, t: T) -> Option<T> {
        let leg = self
            .leg
            .as_ref()
            .filter(|_| !self.aligning && !self.arrived)?;
        let start = self.t_switch + leg.dwell;
        let mut times = [Some(start), None, None];
        if let Profile::Cubic { tau_f } = leg.profile {
            times[1] = Some(start + tau_f);
            times[2] = Some(start + tau_f + self.config.overrun);
        }
        times
            .into_iter()
            .flatten()
            .filter(|&b| b > t)
            .fold(None, |m: Option<T>, b| Some(m.map_or(b, |m| m.min(b))))
    }
}

/// The speed law of a phase: a profile value, or the feedback v = −γ b1 a·f with factor f.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Speed<T> {
    Profile(T),
    Feedback(T),
}

/// The phase of leg `leg` at `tau_phase` since its switch, and its speed law evaluated at `tau`.
///
/// The two times differ only inside a step of the continuous-time integrator, which is cut at
/// every breakpoint and evaluates the whole step in the phase of its midpoint; elsewhere both
/// are τ. The boundaries belong to the earlier phase (τ ≤ τ_f is on the cubic).
fn leg_phase<T: Real>(leg: &Leg<T>, tau_phase: T, tau: T, config: &Config<T>) -> (Phase, Speed<T>) {
    if tau_phase < leg.dwell {
        return (Phase::StandStill, Speed::Profile(T::zero()));
    }
    let tau_phase = tau_phase - leg.dwell;
    let tau = (tau - leg.dwell).max(T::zero());
    let from_rest = || T::one() - (-config.lambda_start * tau).exp();
    match leg.profile {
        Profile::Cubic { tau_f } => {
            if tau_phase <= tau_f {
                (
                    Phase::Transit,
                    Speed::Profile(cubic(leg.v_prev, leg.v_next, tau / tau_f)),
                )
            } else if tau_phase <= tau_f + config.overrun {
                (Phase::Overrun, Speed::Profile(leg.v_next))
            } else {
                (Phase::Feedback, Speed::Feedback(T::one()))
            }
        }
        Profile::Approach => (Phase::Approach, Speed::Feedback(from_rest())),
        Profile::Terminal { delta, lambda } => (
            Phase::Terminal,
            Speed::Feedback(T::one() - delta * (-lambda * tau).exp()),
        ),
        Profile::TerminalFromRest => (Phase::Terminal, Speed::Feedback(from_rest())),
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
