//! The point law of Section II as printed, eqs. (14)–(15) everywhere, with a latched
//! stop-and-align arrival ([`PrintedPoint`]): the controller the simulator's point runs stepped
//! before `sim::run_point` ran the library's [`sordalen::PointController`] (whose near field, within
//! `law::NEAR_RADII` arrival distances, is the final approach and the scaled law of
//! proofs/noise.md §7). The closed-loop properties of the printed law (proofs/convergence.md,
//! closed-loop.md, simulator.md §7, limits.md §1) are checked on it through [`run`], the
//! simulator's generic entry (`sim::run`).
//!
//! Within the arrival distance r it turns in place (v = 0, ω = −k θ_e, k shaped under an angular
//! acceleration limit), and once |θ_e| ≤ the arrival heading it is `Arrived` and commands zero
//! from then on. Under limits its clock σ advances by the limits' scale (proofs/limits.md §1).

use sordalen::controller::{Event, Hybrid, Phase, Step};
use sordalen::sim::{self, Outcome, Settings, SimError};
use sordalen::{Command, Controller, Limited, Limits, PointLaw, Pose, error_frame};

/// The printed point law with a latched stop-and-align arrival at its own tolerances.
#[derive(Debug, Clone, Copy)]
pub struct PrintedPoint {
    law: PointLaw<f64>,
    aligning: bool,
    arrived: bool,
    /// The last command applied, after the limits, and the time of its sample.
    applied: Command<f64>,
    t_last: f64,
    /// Under limits, the clock σ at the last sample and the scale applied from it.
    sigma: f64,
    scale_last: f64,
}

impl PrintedPoint {
    /// The printed law of `law` (its gains, reference, limits and arrival tolerances), from rest.
    pub fn new(law: PointLaw<f64>) -> Self {
        Self {
            law,
            aligning: false,
            arrived: false,
            applied: Command::default(),
            t_last: 0.0,
            sigma: 0.0,
            scale_last: 1.0,
        }
    }

    fn phase(&self) -> Phase {
        if self.arrived {
            Phase::Arrived
        } else if self.aligning {
            Phase::Align
        } else {
            Phase::Start
        }
    }

    /// The command before the limits: zero once arrived, the alignment turn, or eqs. (14)–(15).
    fn command(&self, q: &Pose<f64>) -> Command<f64> {
        if self.arrived {
            return Command::default();
        }
        if self.aligning {
            let theta_e = error_frame(q, self.law.reference()).theta_e;
            return Command {
                v: 0.0,
                omega: -self.law.heading_gain(theta_e) * theta_e,
            };
        }
        self.law.shaped_raw_command(q)
    }

    fn step_of(&self, q: &Pose<f64>, limited: Limited<f64>) -> Step<f64> {
        let z = self.law.circle_map(q);
        Step {
            command: limited.command,
            index: 1,
            phase: self.phase(),
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: limited.scale,
            curvature_kept: limited.curvature_kept,
        }
    }
}

impl Controller<f64> for PrintedPoint {
    fn step(&mut self, t: f64, q: &Pose<f64>) -> Step<f64> {
        while self.guard(t, q).is_some_and(|g| g <= 0.0) {
            self.fire(t, q);
        }
        let u = self.command(q);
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
        self.step_of(q, limited)
    }

    fn arrived(&self) -> bool {
        self.arrived
    }

    fn limits(&self) -> &Limits<f64> {
        self.law.limits()
    }

    fn clock(&self, _t: f64) -> f64 {
        self.sigma
    }
}

impl Hybrid<f64> for PrintedPoint {
    fn command_at(&self, _phase_time: f64, _t: f64, q: &Pose<f64>) -> Step<f64> {
        let none = Limited {
            command: self.command(q),
            scale: 1.0,
            curvature_kept: true,
        };
        self.step_of(q, none)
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
}

/// The simulator's run of the printed law of `law` from `start` (`sim::run`, in the caller's
/// frame): what `sim::run_point` ran for a reference within `sim::LOCAL_GRID`/2 of the origin
/// before it ran the library's point controller.
pub fn run(law: PointLaw<f64>, start: Pose<f64>, settings: &Settings) -> Result<Outcome, SimError> {
    sim::run(PrintedPoint::new(law), start, settings)
}
