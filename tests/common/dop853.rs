//! The adaptive DOP853 reference of the continuous-time runs (differential-equations crate): a
//! switched system integrated mode by mode, each mode until its guard crosses zero from above,
//! its next clock breakpoint, the next requested time or the end; an event is bracketed on
//! DOP853's accepted step ends, located by bisection on the re-integrated end state to 1e-14
//! relative, fired, and the integration restarts in the new mode.
//!
//! The system is either a controller's own continuous-time view ([`Controlled`], over
//! [`sordalen::Hybrid`]) or an independent transcription that implements [`Switched`].

use differential_equations::control::ControlFlag;
use differential_equations::interpolate::Interpolation;
use differential_equations::methods::ExplicitRungeKutta;
use differential_equations::ode::{ODE, OrdinaryNumericalMethod, solve_ode};
use differential_equations::solout::{DefaultSolout, Solout};
use differential_equations::solution::Solution;
use sordalen::sequencer::Event;
use sordalen::{Hybrid, Pose};

/// The state (x, y, θ) of the integration.
pub type State = [f64; 3];

/// The pose of a state.
pub fn pose_of(y: &State) -> Pose<f64> {
    Pose::new(y[0], y[1], y[2])
}

/// The state of a pose.
pub fn state_of(q: &Pose<f64>) -> State {
    [q.x, q.y, q.theta]
}

/// DOP853 at rtol = atol = `tol`, up to 10⁷ steps.
pub fn dop853(tol: f64) -> impl OrdinaryNumericalMethod<f64, State> + Interpolation<f64, State> {
    ExplicitRungeKutta::dop853()
        .rtol(tol)
        .atol(tol)
        .max_steps(10_000_000)
}

/// y(t_f) of the mode `rhs` from (t_0, y_0): the end point of a DOP853 solve.
pub fn integrate<R: ODE<f64, State>>(rhs: &R, t0: f64, y0: &State, tf: f64, tol: f64) -> State {
    let sol = solve_ode(&mut dop853(tol), rhs, t0, tf, y0, &mut DefaultSolout::new())
        .expect("DOP853 integrates one mode");
    *sol.y.last().expect("a solve records its end point")
}

/// A switched system: modes between events, each an ODE in (x, y, θ), a mode ending where its
/// guard crosses zero from above.
pub trait Switched {
    /// The current mode's right-hand side, its phase taken at `phase_time` (any time strictly
    /// inside the mode's clock interval).
    fn rhs(&self, phase_time: f64) -> impl ODE<f64, State> + '_;
    /// The guard of the current mode at (t, q); `None` where no event can fire.
    fn guard(&self, t: f64, q: &Pose<f64>) -> Option<f64>;
    /// Fires the current mode's event at (t, q), entering the next mode: the event, as the
    /// crate's [`Event`] names it.
    fn fire(&mut self, t: f64, q: &Pose<f64>) -> Event;
    /// Whether the run is over at (t, q): no event can fire any more.
    fn finished(&self, t: f64, q: &Pose<f64>) -> bool;
    /// The first time after `t` at which the current mode's speed law changes form, if any.
    fn next_breakpoint(&self, t: f64) -> Option<f64>;
}

/// A controller's own continuous-time view ([`Hybrid::command_at`], `guard`, `fire`,
/// `next_breakpoint`) as a [`Switched`] system: the run is over where its guard is `None`.
pub struct Controlled<C>(pub C);

/// One mode of a [`Controlled`] system: the controller between two events, its phase taken at
/// `phase_time`.
struct ModeRhs<'s, C> {
    controller: &'s C,
    phase_time: f64,
}

impl<C: Hybrid<f64>> ODE<f64, State> for ModeRhs<'_, C> {
    fn diff(&self, t: f64, y: &State, dydt: &mut State) {
        let q = pose_of(y);
        let u = self.controller.command_at(self.phase_time, t, &q).command;
        *dydt = state_of(&q.rate(u));
    }
}

impl<C: Hybrid<f64>> Switched for Controlled<C> {
    fn rhs(&self, phase_time: f64) -> impl ODE<f64, State> + '_ {
        ModeRhs {
            controller: &self.0,
            phase_time,
        }
    }
    fn guard(&self, t: f64, q: &Pose<f64>) -> Option<f64> {
        self.0.guard(t, q)
    }
    fn fire(&mut self, t: f64, q: &Pose<f64>) -> Event {
        self.0.fire(t, q)
    }
    fn finished(&self, t: f64, q: &Pose<f64>) -> bool {
        self.0.guard(t, q).is_none()
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        self.0.next_breakpoint(t)
    }
}

/// Event detection on DOP853's accepted step ends: stops at the first step whose start has
/// guard > 0 and whose end has guard ≤ 0, and keeps that step as the bracket. Step ends carry the
/// integrator's controlled accuracy; the dense output of differential-equations 0.7.0 does not
/// (proofs/simulator.md §1), so the event is then located by re-integration, not interpolation.
struct GuardBracket<'s, S> {
    system: &'s S,
    end: State,
    bracket: Option<(f64, State, f64)>,
}

impl<S: Switched> Solout<f64, State> for GuardBracket<'_, S> {
    fn solout<I>(
        &mut self,
        t_curr: f64,
        t_prev: f64,
        y_curr: &State,
        y_prev: &State,
        _interpolator: &mut I,
        _solution: &mut Solution<f64, State>,
    ) -> ControlFlag<f64, State>
    where
        I: Interpolation<f64, State> + ?Sized,
    {
        self.end = *y_curr;
        let guard = |t: f64, y: &State| self.system.guard(t, &pose_of(y));
        let crossed = t_curr > t_prev
            && guard(t_prev, y_prev).is_some_and(|g| g > 0.0)
            && guard(t_curr, y_curr).is_some_and(|g| g <= 0.0);
        if crossed {
            self.bracket = Some((t_prev, *y_prev, t_curr));
            return ControlFlag::Terminate;
        }
        ControlFlag::Continue
    }
}

/// What the reference saw: every event with its time and pose, the poses at the requested times,
/// and the number of accepted DOP853 steps.
#[derive(Debug, Default)]
pub struct Reference {
    /// Every event fired, in order, with its time and pose.
    pub events: Vec<(f64, Event, Pose<f64>)>,
    /// The poses at the requested times.
    pub at: Vec<(f64, Pose<f64>)>,
    /// Accepted DOP853 steps.
    pub steps: usize,
}

/// Integrates `system` from `start` at t = 0 with DOP853 at rtol = atol = `tol` to `t_end` (or
/// until it is finished), recording the poses at the times of `at` (increasing): each mode until
/// its guard crosses zero from above, its next clock breakpoint, the next time of `at`, or
/// `t_end`; an event is located by bisection on the re-integrated end state to 1e-14 relative,
/// fired, and the integration restarts in the new mode.
pub fn reference<S: Switched>(
    system: &mut S,
    start: Pose<f64>,
    t_end: f64,
    at: &[f64],
    tol: f64,
) -> Reference {
    let mut out = Reference::default();
    let (mut t, mut y) = (0.0, state_of(&start));
    loop {
        while system.guard(t, &pose_of(&y)).is_some_and(|g| g <= 0.0) {
            let event = system.fire(t, &pose_of(&y));
            out.events.push((t, event, pose_of(&y)));
        }
        if t >= t_end || system.finished(t, &pose_of(&y)) {
            return out;
        }
        let mut t_stop = t_end;
        if let Some(b) = system.next_breakpoint(t) {
            t_stop = t_stop.min(b);
        }
        if let Some(&o) = at.iter().find(|&&o| o > t) {
            t_stop = t_stop.min(o);
        }
        let rhs = system.rhs(0.5 * (t + t_stop));
        let mut detect = GuardBracket {
            system: &*system,
            end: y,
            bracket: None,
        };
        let sol = solve_ode(&mut dop853(tol), &rhs, t, t_stop, &y, &mut detect)
            .expect("DOP853 integrates one mode");
        out.steps += sol.steps.accepted;
        let Some((t_a, y_a, t_b)) = detect.bracket else {
            (t, y) = (t_stop, detect.end);
            if at.contains(&t_stop) {
                out.at.push((t, pose_of(&y)));
            }
            continue;
        };
        let (mut lo, mut hi, mut y_hi) = (t_a, t_b, integrate(&rhs, t_a, &y_a, t_b, tol));
        while hi - lo > 1e-14 * hi.max(1.0) {
            let mid = 0.5 * (lo + hi);
            let y_mid = integrate(&rhs, t_a, &y_a, mid, tol);
            if system.guard(mid, &pose_of(&y_mid)).is_some_and(|g| g > 0.0) {
                lo = mid;
            } else {
                (hi, y_hi) = (mid, y_mid);
            }
        }
        drop(rhs);
        (t, y) = (hi, y_hi);
        let event = system.fire(t, &pose_of(&y));
        out.events.push((t, event, pose_of(&y)));
    }
}
