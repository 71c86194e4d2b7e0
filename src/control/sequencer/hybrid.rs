//! The continuous-time view of the sequencer ([`Hybrid`](crate::controller::Hybrid)): the command
//! between events, the event functions whose zeros are the switches, the transitions they fire,
//! and the breakpoints in time of the profiles (proofs/simulator.md).

#[cfg(doc)]
use super::Sequencer;
use super::profile::{cubic_times, overrun_of};
use super::{ProfileFrom, SequencerBase};
use crate::circle;
use crate::controller::{Event, Hybrid, Phase, Step};
use crate::frame::ErrorPose;
use crate::law::NEAR_RADII;
use crate::path::Waypoint;
use crate::pose::Pose;
use crate::real::Real;

impl<S: AsRef<[Waypoint<T>]>, T: Real> SequencerBase<S, T> {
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
}

/// The continuous-time view (proofs/simulator.md): an integrator with event location calls these
/// between and at events; a sampled loop calls [`Sequencer::step`] only.
impl<S: AsRef<[Waypoint<T>]>, T: Real> Hybrid<T> for SequencerBase<S, T> {
    /// Continuous-time use: the command at time `t` and pose `q` in the current mode, with the
    /// phase of the leg taken at `phase_time` (so that an integrator step that ends on a
    /// breakpoint keeps the phase it started in). No switching, no latching: the right-hand side
    /// of the switched system between events.
    fn command_at(&self, phase_time: T, t: T, q: &Pose<T>) -> Step<T> {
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

    /// Continuous-time use: the event function of the current mode at time `t` and pose `q`,
    /// whose crossing of zero from above calls for [`Hybrid::fire`]: |a| − ε_I while I < n
    /// (at a stop that is left only at rest, the larger of that and |v| − `stop_speed`); at
    /// I = n the distance to p_n less the arrival distance (under [`ProfileFrom::Switch`] the
    /// smaller of that and the final approach's entry or exit guard, proofs/simulator.md §2),
    /// then, while aligning, |θ_e| less `arrival_heading`. `None` once arrived.
    fn guard(&self, t: T, q: &Pose<T>) -> Option<T> {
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
    fn crossing_guard(&self, q: &Pose<T>) -> Option<T> {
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
    fn fire(&mut self, t: T, q: &Pose<T>) -> Event {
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
    fn next_breakpoint(&self, t: T) -> Option<T> {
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
