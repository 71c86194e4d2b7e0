//! The controller abstraction: a step from the time and the measured pose to a command, with
//! arrival ([`Controller`]), which the point law ([`crate::law::PointController`]) and the
//! sequencer ([`crate::Sequencer`]) implement, and its continuous-time view for an integrator
//! with event location ([`Hybrid`]). The simulator, the robustness sweep and the command line
//! drive controllers through these traits only, so that they run the controller a user's loop runs.
//!
//! ```
//! use sordalen::{Controller, Gains, PointLaw, Pose};
//!
//! /// A user's loop at 50 Hz over any controller: the same loop drives the point law and the
//! /// sequencer.
//! fn drive(c: &mut impl Controller<f64>, mut q: Pose<f64>, seconds: f64) -> Pose<f64> {
//!     let h = 0.02;
//!     for k in 0..(seconds / h) as usize {
//!         q = q.advance(c.step(k as f64 * h, &q).command, h);
//!     }
//!     q
//! }
//! let mut point = PointLaw::new(Gains::new(1.35, 4.60)?, Pose::new(0.0, 0.0, 0.0)).controller();
//! let q = drive(&mut point, Pose::new(-1.0, 0.5, 0.3), 30.0);
//! assert!(point.arrived() && q.x.hypot(q.y) < 1e-6);
//! # Ok::<(), sordalen::GainsError>(())
//! ```

use crate::limits::Limits;
use crate::pose::Pose;
use crate::real::Real;

use crate::pose::Command;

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
    /// (proofs/sequencer.md §4); with an arrival window ([`Config::arrival_window`](crate::sequencer::Config::arrival_window)), also the
    /// window itself, in which the cart is held still (v = 0, ω = 0).
    Align,
    /// At p_n within both arrival tolerances: the command is zero from then on.
    Arrived,
}

/// What a continuous-time event did ([`Hybrid::fire`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Event {
    /// The index advanced to `to`.
    Switched {
        /// The new I.
        to: usize,
    },
    /// The cart came within the arrival distance of p_n and started aligning.
    Aligning,
    /// Under [`ProfileFrom::Switch`](crate::sequencer::ProfileFrom::Switch), the cart entered the final approach to p_n (within
    /// [`NEAR_RADII`](crate::law::NEAR_RADII) arrival distances, |y_e| ≤ r/2: proofs/simulator.md §2, proofs/noise.md §5).
    Approaching,
    /// It left the final approach: |y_e| > 2r, or |y_e| > r at p_n's y axis (|x_e| ≤ r).
    LeftApproach,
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
    /// The time scale s ∈ \[0, 1\] of the limits ([`Sequencer::with_limits`](crate::Sequencer::with_limits)): the command is
    /// s times the law's, and the sequencer's clock advances by s times the time to the next
    /// step. 1 without limits.
    pub scale: T,
    /// Whether the command is s times the law's ([`crate::limits::Limited::curvature_kept`]):
    /// false only where an acceleration limit and the curvature conflicted. True without limits.
    pub curvature_kept: bool,
}

/// A feedback controller stepped at the samples of a loop: from the time t \[s\] and the pose q
/// measured then, the command to hold until the next sample.
///
/// The point law ([`crate::law::PointController`]) and the sequencer ([`crate::Sequencer`],
/// [`crate::OwnedSequencer`]) implement it. Times must not decrease from one call to the next;
/// the first call is taken as the start, from rest.
pub trait Controller<T: Real> {
    /// The command for the pose `q` measured at time `t` \[s\], after the controller's limits,
    /// with what the step decided.
    fn step(&mut self, t: T, q: &Pose<T>) -> Step<T>;

    /// Whether the controller is at its goal within its arrival tolerances, as of the last step.
    fn arrived(&self) -> bool;

    /// The actuator limits every command keeps.
    fn limits(&self) -> &Limits<T>;

    /// The controller's clock σ \[s\] at the caller's time `t`: `t` itself without limits; under
    /// limits `t` less the time lost to scaling (proofs/limits.md §2).
    fn clock(&self, t: T) -> T {
        t
    }

    /// The measured pose that arrival was decided on, where it is not the arriving sample's (the
    /// mean of an arrival window, proofs/noise.md §2); `None` otherwise.
    fn arrival_pose(&self) -> Option<Pose<T>> {
        None
    }
}

/// The continuous-time view of a controller, for an integrator that locates events
/// (proofs/simulator.md): the command as a function of the state between events, the event
/// functions whose zeros are the switches, and the transitions they fire.
///
/// A sampled loop needs none of this; it calls [`Controller::step`].
pub trait Hybrid<T: Real>: Controller<T> {
    /// The command at the controller's clock `t` and pose `q`, `phase_time` the clock at which
    /// the current phase's time is measured, before the limits and without changing the state.
    fn command_at(&self, phase_time: T, t: T, q: &Pose<T>) -> Step<T>;

    /// The event function of the current phase at clock `t` and pose `q`: its zero fires
    /// [`Hybrid::fire`]; `None` where no event can fire.
    fn guard(&self, t: T, q: &Pose<T>) -> Option<T>;

    /// A second event function whose zero also fires the event (the sequencer's crossing rule,
    /// proofs/sequencer.md §5); `None` by default.
    fn crossing_guard(&self, q: &Pose<T>) -> Option<T> {
        let _ = q;
        None
    }

    /// Fires the event at clock `t` and pose `q`: the transition its guard announced.
    fn fire(&mut self, t: T, q: &Pose<T>) -> Event;

    /// The next clock time after `t` where the command has a kink or a jump in time (a profile's
    /// end), for the integrator to step onto; `None` by default.
    fn next_breakpoint(&self, t: T) -> Option<T> {
        let _ = t;
        None
    }
}
