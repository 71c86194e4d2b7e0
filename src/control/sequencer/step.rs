//! The sampled step ([`Sequencer::step`](super::Sequencer::step)): the switching rules (reached,
//! crossed), the switch itself with the fitting of the next leg, the arrival at p_n (the
//! alignment, the final approach) and the limits applied to the command.

#[cfg(doc)]
use super::Sequencer;
use super::profile::{AtSwitch, live_leg};
use super::window::Window;
use super::{ProfileFrom, SequencerBase};
use crate::circle::{self, CircleMap};
use crate::controller::{Phase, Step, Switch};
use crate::frame::{ErrorPose, Frame};
use crate::law::NEAR_RADII;
use crate::path::{Leg, Profile, Waypoint};
use crate::pose::{Command, Pose};
use crate::real::Real;

impl<S: AsRef<[Waypoint<T>]>, T: Real> SequencerBase<S, T> {
    /// One sample: switch if p_I is reached (|a| ≤ ε_I, and at a stop that needs it the
    /// commanded speed at most `stop_speed`) or was crossed since the last sample, check arrival
    /// at p_n, and return the command for the pose `q` at time `t` \[s\].
    ///
    /// `t` is the time since the start, non-decreasing from one call to the next.
    ///
    /// Under [`Sequencer::with_limits`] and [`Sequencer::set_speed_limit`] the command is within
    /// the limits, and the phase, τ and [`Sequencer::switch_time`] are on the sequencer's clock
    /// ([`Sequencer::clock`]).
    pub fn step(&mut self, t: T, q: &Pose<T>) -> Step<T> {
        if !self.limited() {
            let step = self.step_inner(t, q);
            // A non-finite measurement gives a non-finite command, which is not the speed the
            // next profile starts from.
            if step.command.v.is_finite() {
                self.v_last = step.command.v;
            }
            self.omega_last = step.command.omega;
            return step;
        }
        // Over the last interval the cart moved at s times the law's command: the clock moved
        // s·Δt (proofs/limits.md §2).
        let (dt, sigma) = self.limiter.advance(t);
        let mut step = self.step_inner(sigma, q);
        // The law's own speed, in the sequencer's clock, is what the next profile starts from.
        if step.command.v.is_finite() {
            self.v_last = step.command.v;
        }
        // Under a speed limit its scale caps that of the limits (proofs/limits.md §7).
        let limited = match self.speed.as_mut() {
            None => self.limiter.apply(&self.limits, step.command, dt),
            Some(ramp) => {
                let cap = ramp.advance(dt, step.command);
                self.limiter
                    .apply_capped(&self.limits, step.command, dt, cap)
            }
        };
        step.command = limited.command;
        step.scale = limited.scale;
        step.curvature_kept = limited.curvature_kept;
        step
    }

    fn step_inner(&mut self, t: T, q: &Pose<T>) -> Step<T> {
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
            let inside = z.a.abs() <= eps;
            // At a stop left only at rest the crossing rule is off: the cart slows down to rest
            // on its profile and the feedback law brings it into the ε-neighbourhood, rather
            // than the next leg starting from speed beside the stop (proofs/profiles.md §3).
            let crossed = matches!((self.prev_along, along), (Some(p), Some(c)) if p < zero && c >= zero)
                && !self.wait_for_rest;
            // The speed held until this sample is what the stand-still would cut to zero.
            let reached =
                inside && (!self.wait_for_rest || self.v_last.abs() <= self.config.stop_speed);
            if reached || crossed {
                switch = Some(if reached {
                    Switch::Reached
                } else {
                    Switch::Crossed
                });
                self.switch(t, q, self.v_last);
                q_e = self.frame.error(q);
                z = circle::eval(&q_e);
            }
        }
        self.prev_along = self.leg.as_ref().map(|leg| leg.direction * q_e.x_e);
        let terminal = self.index == self.path.len();
        // A failed arrival window resumes the approach or the turn at its last sample, and no
        // window opens for the window's length after it.
        let settled = if terminal && self.window.is_some() {
            self.settle(t, &q_e, &z)
        } else {
            None
        };
        if let Some(mut step) = settled {
            step.switch = switch;
            return step;
        }
        let may_open = !matches!(self.hold, Some(h) if t < h);
        // The distance to p_n, formed once for the arrival, the final approach and the scaled law.
        let rho = if terminal && !self.aligning {
            T::norm(q_e.x_e, q_e.y_e)
        } else {
            T::zero()
        };
        if terminal && (self.aligning || (rho <= self.arrival_distance && may_open)) {
            self.aligning = true;
            let mut step = self.align(&q_e, &z);
            if step.phase == Phase::Arrived {
                if self.config.arrival_window <= zero {
                    self.arrived = true;
                } else if may_open {
                    // Within both tolerances at this sample: hold still, decide on the window.
                    self.window = Some(Window::open(t, q_e.theta_e));
                    step.phase = Phase::Align;
                } else {
                    step = self.align_turn(&q_e, &z);
                }
            }
            step.switch = switch;
            return step;
        }
        let mut step = self.evaluate(t, &z);
        if terminal && self.config.profile_from == ProfileFrom::Switch {
            let near = T::lit(NEAR_RADII) * self.arrival_distance;
            if self.final_approach(&q_e, rho) {
                // Along p_n's axis, towards its y axis, heading onto θ_n: no use of the direction
                // of the measured error, which is noise this close (proofs/noise.md §5).
                step.command = self.approach_command(&q_e);
            } else if rho < near {
                // Off the axis within NEAR_RADII·r: the terminal law scaled by ρ/(NEAR_RADII·r),
                // so that the noise of the measured direction, of order 1/ρ, enters ω no more than
                // at NEAR_RADII·r (proofs/noise.md §6), as in the point law (§7).
                let scale = rho / near;
                step.command = Command {
                    v: step.command.v * scale,
                    omega: step.command.omega * scale,
                };
            }
        }
        step.switch = switch;
        step
    }

    /// Whether the sample `q_e` about p_n, at the distance `rho` from it, is on the final approach
    /// (proofs/noise.md §5); asked under [`ProfileFrom::Switch`] on the terminal leg only. Entered
    /// within [`NEAR_RADII`]·r of p_n with |y_e| ≤ r/2, and left when |y_e| > 2r, or when |y_e| > r
    /// with |x_e| ≤ r (the approach, which holds y_e, cannot reach the arrival distance from
    /// there); r the arrival distance.
    fn final_approach(&mut self, q_e: &ErrorPose<T>, rho: T) -> bool {
        let r = self.arrival_distance;
        let lateral = q_e.y_e.abs();
        if self.near {
            // A single sample's noise must not end the approach: at the tolerances of the rule
            // (r ≥ 3σ_p) leaving from |y_e| ≤ r/2 takes a lateral error of more than 1.5r ≥ 4.5σ_p,
            // except at the y axis of p_n, where the approach has done its part.
            let stalled = lateral > r && q_e.x_e.abs() <= r;
            self.near = lateral <= T::lit(2.0) * r && !stalled;
        } else {
            self.near = lateral <= r * T::lit(0.5) && rho <= T::lit(NEAR_RADII) * r;
        }
        self.near
    }

    /// Advances I by one at time `t`, with the cart at `q` (no-op at I = n). τ restarts from 0;
    /// under [`ProfileFrom::Switch`] the new leg's profile is fitted to `q` and to the speed of
    /// the last command.
    ///
    /// Hidden from the documentation: not a user's call (the step switches by itself); it stays
    /// public for the tests that set up a leg at a chosen pose and time (tests/sequencer.rs,
    /// tests/profiles.rs, tests/path_following.rs, tests/noise.rs).
    #[doc(hidden)]
    pub fn advance_index(&mut self, t: T, q: &Pose<T>) {
        self.switch(t, q, self.v_last);
    }

    /// The switch to p_{I+1} at time `t` with the cart at `q`, moving at `v` just before.
    pub(super) fn switch(&mut self, t: T, q: &Pose<T>, v: T) {
        if self.index >= self.path.len() {
            return;
        }
        // A stop left only at rest is left from rest: the switch came at |v| ≤ `stop_speed`, and
        // the next leg starts from v = 0, with v̇(0⁺) = 0 (proofs/profiles.md §3).
        let v = if self.wait_for_rest { T::zero() } else { v };
        self.index += 1;
        self.t_switch = t;
        self.frame = Frame::new(self.target());
        let z = circle::eval(&self.frame.error(q));
        let at = AtSwitch {
            a: z.a,
            b1: z.b1,
            v,
        };
        self.leg = self
            .path
            .leg(self.index)
            .map(|leg| live_leg(leg, &self.config, self.path.gains.gamma(), &at));
        self.prev_along = None;
        self.wait_for_rest = self.stop_needs_rest();
        self.turn_cap = self.leg_turn_cap();
        self.bump = T::zero();
        self.bump_v = T::zero();
        self.bump_rate = self.config.lambda_start;
        self.bump_b1 = false;
        let feedback_first = self.leg.as_ref().is_some_and(|leg| {
            leg.dwell == T::zero()
                && !matches!(leg.profile, Profile::Cubic { .. } | Profile::Cubics { .. })
        });
        if self.config.profile_from == ProfileFrom::Switch && feedback_first {
            // Towards p_I (v·a ≤ 0) the jump is taken back as g·a·e^{−λτ}, which vanishes with a
            // and cannot carry the cart past p_I; away from it as a speed bump_v·e^{−μτ} with
            // μ = max(λ, |bump_v|/|a|), which moves it at most |a| further away
            // (proofs/profiles.md §2). The gain of the bump is held to |g| ≤ 2γ, so that the
            // law's rate γ f b1 − g e^{−λτ} stays within 3γB: a sampled loop that follows γ
            // follows it (a faster cart over a shorter arc jumps to the capped speed instead).
            // A cart that switches facing away from p_I (b1 < 0) takes it back as
            // g·b1·a·e^{−λτ}, g = jump/(b1 a) held to |g| ≤ 2γ/B: the speed is then
            // −(γ f − g e^{−λτ})·b1·a, the law's own shape, which cannot be held on p_I's y axis 𝒟
            // once its gain is positive (at once with a speed towards p_I). A speed bump would be
            // "away" only while b1 keeps its sign, and carried a cart switching at rest onto the
            // terminal leg facing back past p_n at 0.13 m/s (proofs/limits.md §2); the term g·a,
            // which changes sign with a across 𝒟 where the law's b1 does too, held a fast such
            // cart on 𝒟 and reversed v there at every other sample (proofs/profiles.md §2 (c)).
            let dv = v - self.evaluate(t, &z).command.v;
            if z.b1 < T::zero() {
                let g = dv / (z.b1 * z.a);
                let cap = T::lit(2.0) * self.path.gains.gamma() / circle::b1_bound::<T>();
                if g.is_finite() {
                    self.bump = g.max(-cap).min(cap);
                    self.bump_b1 = true;
                }
            } else if v * z.a <= T::zero() || z.b1 <= T::zero() {
                let g = dv / z.a;
                let cap = T::lit(2.0) * self.path.gains.gamma();
                self.bump = if g.is_finite() {
                    g.max(-cap).min(cap)
                } else {
                    T::zero()
                };
            } else {
                let rate = (dv / z.a).abs();
                if rate.is_finite() && dv.is_finite() {
                    self.bump_v = dv;
                    self.bump_rate = self.config.lambda_start.max(rate);
                }
            }
        }
    }

    /// The turn cap W of the current leg (proofs/profiles.md §8): under [`ProfileFrom::Switch`],
    /// W = max((B + 2)·γ·π, 2·v̂·κ), with B = √(1 + π²/4), v̂ the largest |speed| of the live leg
    /// (its start speed, v_{I−1} and v_I) and κ = |b2| of p_{I−1} about p_I, the curvature of the
    /// nominal arc. On the nominal arc |b2·v| = κ|v| ≤ W/2, so the cap is idle there; the
    /// feedback laws' own turn term is within (B + 2)γπ. +MAX (no cap) under
    /// [`ProfileFrom::Waypoint`] and before the first switch.
    fn leg_turn_cap(&self) -> T {
        let Some(leg) = self.leg.as_ref() else {
            return T::max_value();
        };
        if self.config.profile_from != ProfileFrom::Switch {
            return T::max_value();
        }
        let kappa = self
            .path
            .pose(self.index - 1)
            .map_or(T::zero(), |p| circle::eval(&self.frame.error(&p)).b2.abs());
        let v_hat = leg.v_prev.abs().max(leg.v_next.abs()).max(
            self.path
                .waypoints()
                .get(self.index - 2)
                .map_or(T::zero(), |w| w.v.abs()),
        );
        let floor = (circle::b1_bound::<T>() + T::lit(2.0)) * self.path.gains.gamma() * T::PI();
        let cap = floor.max(T::lit(2.0) * v_hat * kappa);
        if cap.is_finite() { cap } else { T::max_value() }
    }

    /// Drives the cart to p_n again from time `t`, after an arrival or during the alignment:
    /// the terminal leg restarts from rest (the law of eq. (22), with the smooth start of
    /// profiles.md §2 under the default rules), and arrival is decided afresh at the next step.
    /// A no-op before the terminal leg.
    pub fn reengage(&mut self, t: T) {
        if self.index < self.path.len() {
            return;
        }
        let t = self.clock(t);
        self.arrived = false;
        self.aligning = false;
        self.window = None;
        self.decided = None;
        self.hold = None;
        self.near = false;
        self.t_switch = t;
        self.t_last = t;
        self.v_last = T::zero();
        self.leg = self.path.leg(self.index).map(|leg| Leg {
            v_prev: T::zero(),
            dwell: T::zero(),
            profile: Profile::TerminalFromRest,
            ..leg
        });
        self.bump = T::zero();
        self.bump_v = T::zero();
        self.bump_rate = self.config.lambda_start;
    }

    /// The alignment turn at p_n whatever the heading: [`Self::align`]'s step in `Align` with
    /// ω = −k θ_e, where arrival is not decided at this sample (a failed window's heading, the
    /// hold after it, continuous use).
    pub(super) fn align_turn(&self, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Step<T> {
        let mut step = self.align(q_e, z);
        step.phase = Phase::Align;
        step.command.omega = -self.heading_gain(q_e.theta_e) * q_e.theta_e;
        step
    }

    /// The final approach's command (proofs/noise.md §5, proofs/simulator.md §2): along p_n's
    /// axis towards its y axis, v = −γ x_e, heading onto θ_n, ω = −k θ_e, held to the speed scale.
    pub(super) fn approach_command(&self, q_e: &ErrorPose<T>) -> Command<T> {
        self.speed_capped(
            Command {
                v: -(self.path.gains.gamma() * q_e.x_e).saturate(),
                omega: -(self.heading_gain(q_e.theta_e) * q_e.theta_e).saturate(),
            },
            self.speed_cap,
        )
    }

    /// Arrival at p_n: stop, turn onto θ_n with ω = −k θ_e, and report `Arrived` once
    /// |θ_e| ≤ the arrival heading (proofs/sequencer.md §4).
    fn align(&self, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Step<T> {
        let done = q_e.theta_e.abs() <= self.config.arrival_heading;
        let omega = if done {
            T::zero()
        } else {
            -self.heading_gain(q_e.theta_e) * q_e.theta_e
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
            scale: T::one(),
            curvature_kept: true,
        }
    }

    /// The zero command of the arrived sequencer, reporting the circle map `z` about p_n.
    pub(super) fn idle(&self, z: &CircleMap<T>) -> Step<T> {
        Step {
            command: Command::default(),
            index: self.index,
            phase: Phase::Arrived,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: T::one(),
            curvature_kept: true,
        }
    }
}
