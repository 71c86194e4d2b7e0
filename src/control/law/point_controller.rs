//! The point law stepped as a [`Controller`]: the stateless rule of [`PointLaw::command`]
//! ([`PointLaw::controller`]) or the printed law with a latched stop-and-align
//! ([`PointLaw::paper_controller`]).

use super::{PointLaw, point_command};
use crate::circle::CircleMap;
use crate::controller::{Controller, Event, Hybrid, Phase, Step};
use crate::frame::ErrorPose;
use crate::limits::{Limited, Limiter, Limits};
use crate::pose::{Command, Pose};
use crate::real::Real;

impl<T: Real> PointLaw<T> {
    /// The law as a [`Controller`], stepped at the samples of a loop ([`PointController`]), with
    /// the stateless rule of [`PointLaw::command`] (proofs/point-arrival.md §2).
    #[must_use]
    pub fn controller(self) -> PointController<T> {
        PointController {
            law: self,
            limiter: None,
            phase: Phase::Start,
            rule: Rule::Stateless,
        }
    }

    /// The law as printed, as a [`Controller`] ([`PointController`]): eqs. (14)–(15)
    /// everywhere ([`PointLaw::shaped_raw_command`]: k shaped under an angular acceleration
    /// limit), with a latched stop-and-align arrival at the law's own tolerances. Once within the
    /// arrival distance r it turns in place, v = 0 and ω = −k·θ_e, whatever the position does
    /// after; once |θ_e| ≤ the arrival heading it is [`Phase::Arrived`] and commands exactly zero
    /// from then on. This is the closed loop whose properties proofs/convergence.md,
    /// proofs/closed-loop.md and proofs/limits.md §1 state, kept selectable so that the paper's
    /// runs can be reproduced, as [`Config::paper`](crate::sequencer::Config::paper) keeps the
    /// sequencer's printed rules; [`PointLaw::controller`] is the rule a user's loop should run.
    ///
    /// ```
    /// use sordalen::{Controller, Gains, PointLaw, Pose, Phase};
    /// let law = PointLaw::new(Gains::new(1.35, 4.60)?, Pose::new(0.0, 0.0, 0.0));
    /// let (mut paper, mut stateless) = (law.paper_controller(), law.controller());
    /// let h = 1e-3;
    /// let mut q = Pose::new(0.0, 1.0, core::f64::consts::FRAC_PI_2); // Fig. 4's top start
    /// let mut k = 0;
    /// while !paper.arrived() {
    ///     q = q.advance(paper.step(k as f64 * h, &q).command, h);
    ///     k += 1;
    /// }
    /// assert!(q.x.hypot(q.y) <= law.arrival_distance() && q.theta.abs() <= law.arrival_heading());
    /// // Pushed 1 cm away after arrival: the printed rule has latched and stays at zero; the
    /// // stateless rule drives the cart back.
    /// let pushed = Pose::new(0.01, 0.0, 0.0);
    /// let t = k as f64 * h;
    /// let step = paper.step(t, &pushed);
    /// assert_eq!((step.phase, step.command), (Phase::Arrived, Default::default()));
    /// assert!(stateless.step(t, &pushed).command.v < 0.0);
    /// # Ok::<(), sordalen::GainsError>(())
    /// ```
    /// Proof: [`proofs::convergence`](crate::proofs::convergence),
    /// [`proofs::closed_loop`](crate::proofs::closed_loop) (eqs. (14)–(16)),
    /// [`proofs::limits`](crate::proofs::limits) §1.
    #[must_use]
    pub fn paper_controller(self) -> PointController<T> {
        PointController {
            law: self,
            limiter: None,
            phase: Phase::Start,
            rule: Rule::Printed,
        }
    }
}

/// The rule a [`PointController`] steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Rule {
    /// [`PointLaw::command`]'s stateless rule ([`PointLaw::controller`]).
    Stateless,
    /// The printed law with the latched stop-and-align arrival ([`PointLaw::paper_controller`]).
    Printed,
}

/// The point law stepped as a [`Controller`], with one of two rules: the stateless rule of
/// [`PointLaw::command`] ([`PointLaw::controller`], the default) or the law as printed with a
/// latched arrival ([`PointLaw::paper_controller`]). At each sample the rule's command at the
/// measured pose is applied after all the law's limits, the acceleration limits taken from the
/// command of the last step (the first step starts from rest). Without limits the default rule's
/// command is [`PointLaw::command`]'s, bit for bit.
///
/// The default rule's arrival is the law's own stateless rule (proofs/point-arrival.md §2): a
/// step is [`Phase::Arrived`] where the pose is within both arrival tolerances (the command is
/// exactly zero), [`Phase::Align`] within the arrival distance, [`Phase::Start`] elsewhere, so a
/// cart pushed away after arrival is driven back. In continuous time ([`Hybrid`]) the same rule is
/// taken at its events, ρ = r and then |θ_e| = the arrival heading.
///
/// The printed rule is eqs. (14)–(15) everywhere ([`PointLaw::shaped_raw_command`]) until the
/// first step (or event) within the arrival distance r; from then it is [`Phase::Align`], v = 0
/// and ω = −k·θ_e (k shaped under an angular acceleration limit), and from the first with
/// |θ_e| ≤ the arrival heading [`Phase::Arrived`], with the command exactly zero, whatever the
/// pose does after (proofs/convergence.md, proofs/closed-loop.md). Under limits its clock σ
/// advances by the limits' scale s·Δt (proofs/limits.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointController<T> {
    law: PointLaw<T>,
    /// Under limits, the last command applied, the time of the last step and the clock σ
    /// ([`Limiter`], proofs/limits.md §1), from rest at the first step; `None` before it, and
    /// without limits; both rules step it.
    limiter: Option<Limiter<T>>,
    /// The phase: of the last step in sampled use, of the last event in continuous use; latched
    /// by the printed rule's events.
    phase: Phase,
    /// The rule: stateless, or printed and latched.
    rule: Rule,
}

impl<T: Real> PointController<T> {
    /// The law it steps.
    #[must_use]
    pub const fn law(&self) -> &PointLaw<T> {
        &self.law
    }

    /// Whether it steps the printed rule ([`PointLaw::paper_controller`]) rather than the
    /// stateless one ([`PointLaw::controller`]).
    #[must_use]
    pub const fn is_paper(&self) -> bool {
        matches!(self.rule, Rule::Printed)
    }

    /// The printed rule's command at `q`, whose circle map is `z`, before the limits: zero once
    /// arrived, the alignment turn once aligning, eqs. (14)–(15) before.
    fn printed_command(&self, z: &CircleMap<T>, q: &Pose<T>) -> Command<T> {
        match self.phase {
            Phase::Arrived => Command::default(),
            Phase::Align => {
                let theta_e = self.law.frame.error(q).theta_e;
                Command {
                    v: T::zero(),
                    omega: -(self.law.heading_gain(theta_e) * theta_e).saturate(),
                }
            }
            // `PointLaw::shaped_raw_command` on the map already made.
            _ => point_command(&self.law.shaped(z.alpha), z),
        }
    }

    /// A sampled step of the printed rule: the events whose guards hold at `q` fire first (the
    /// latch), then its command after the limits, the clock advanced by the last scale.
    fn printed_step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        while self.guard(t, q).is_some_and(|g| g <= T::zero()) {
            self.fire(t, q);
        }
        let z = self.law.circle_map(q);
        let u = self.printed_command(&z, q);
        let limited = self.limited(t, u);
        self.step_of(limited.command, self.phase, &z, limited)
    }

    /// The command `u` at time `t` after the law's limits, stepped through the [`Limiter`] (the
    /// first step starts from rest, over no time); `u` itself without limits.
    fn limited(&mut self, t: T, u: Command<T>) -> Limited<T> {
        if self.law.limits.is_none() {
            return Limited {
                command: u,
                scale: T::one(),
                curvature_kept: true,
            };
        }
        let limiter = self.limiter.get_or_insert(Limiter::at_rest(t));
        let (h, _) = limiter.advance(t);
        limiter.apply(&self.law.limits, u, h)
    }

    /// The phase of the stateless rule at `q_e`.
    fn phase_at(&self, q_e: &ErrorPose<T>) -> Phase {
        if T::norm(q_e.x_e, q_e.y_e) > self.law.arrival_distance {
            Phase::Start
        } else if q_e.theta_e.abs() > self.law.arrival_heading {
            Phase::Align
        } else {
            Phase::Arrived
        }
    }

    fn step_of(
        &self,
        command: Command<T>,
        phase: Phase,
        z: &CircleMap<T>,
        limited: Limited<T>,
    ) -> Step<T> {
        Step {
            command,
            index: 1,
            phase,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: limited.scale,
            curvature_kept: limited.curvature_kept,
        }
    }
}

impl<T: Real> Controller<T> for PointController<T> {
    fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        if self.is_paper() {
            return self.printed_step(t, q);
        }
        let (u, z) = self.law.unlimited_with_map(q);
        let limited = self.limited(t, u);
        self.phase = self.phase_at(&self.law.frame.error(q));
        self.step_of(limited.command, self.phase, &z, limited)
    }

    fn arrived(&self) -> bool {
        self.phase == Phase::Arrived
    }

    fn limits(&self) -> &Limits<T> {
        &self.law.limits
    }

    fn clock(&self, t: T) -> T {
        self.limiter.map_or(t, |limiter| limiter.clock(t))
    }
}

impl<T: Real> Hybrid<T> for PointController<T> {
    fn command_at(&self, _phase_time: T, _t: T, q: &Pose<T>) -> Step<T> {
        let q_e = self.law.frame.error(q);
        let (u, z) = match self.phase {
            _ if self.is_paper() => {
                let z = self.law.circle_map(q);
                (self.printed_command(&z, q), z)
            }
            Phase::Arrived => (Command::default(), self.law.circle_map(q)),
            Phase::Align => (
                Command {
                    v: T::zero(),
                    omega: -(self.law.shaped(q_e.theta_e).k * q_e.theta_e).saturate(),
                },
                self.law.circle_map(q),
            ),
            _ => self.law.unlimited_with_map(q),
        };
        let none = Limited {
            command: u,
            scale: T::one(),
            curvature_kept: true,
        };
        self.step_of(u, self.phase, &z, none)
    }

    fn guard(&self, _t: T, q: &Pose<T>) -> Option<T> {
        let q_e = self.law.frame.error(q);
        match self.phase {
            Phase::Arrived => None,
            Phase::Align => Some(q_e.theta_e.abs() - self.law.arrival_heading),
            // The printed rule's ρ is `hypot`'s, on which its runs' located events depend to the
            // last bit.
            _ if self.is_paper() => Some(q_e.x_e.hypot(q_e.y_e) - self.law.arrival_distance),
            _ => Some(T::norm(q_e.x_e, q_e.y_e) - self.law.arrival_distance),
        }
    }

    fn fire(&mut self, _t: T, _q: &Pose<T>) -> Event {
        if self.phase == Phase::Align {
            self.phase = Phase::Arrived;
            Event::Arrived
        } else {
            self.phase = Phase::Align;
            Event::Aligning
        }
    }
}
