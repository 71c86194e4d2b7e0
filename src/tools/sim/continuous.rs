//! The continuous mode: fixed-step classical RK4 on the switched system of a [`Hybrid`]
//! controller, every step cut at its clock breakpoints, its state events located on the RK4 step
//! length (proofs/simulator.md §1, §2); under limits the controller's clock is integrated with the
//! pose (proofs/limits.md §2).

use crate::controller::Hybrid;
use crate::limits::Limited;
use crate::pose::{Pose, wrap_angle};
use crate::sequencer::Event;

use super::{EVENT_TIME_TOL, Outcome, RESERVE, Sample, SwitchRecord};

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

/// The command of `ctl` at the clock `t` and the pose `q`, in the phase of `phase_time`, after
/// its velocity limits: the right-hand side's command, in continuous time.
fn applied<C: Hybrid<f64>>(ctl: &C, phase_time: f64, t: f64, q: &Pose<f64>) -> Limited<f64> {
    ctl.limits()
        .limit_velocity(ctl.command_at(phase_time, t, q).command)
}

/// One classical RK4 step of q̇ = G(q)u(t, q) of length `h` from (t, q), in the phase of
/// `phase_time`, added to q with the dropped parts `carry` ([`advanced`]).
fn rk4<C: Hybrid<f64>>(
    ctl: &C,
    phase_time: f64,
    t: f64,
    (q, carry): (&Pose<f64>, &Carry),
    h: f64,
) -> (Pose<f64>, Carry) {
    let f = |t: f64, q: &Pose<f64>| q.rate(applied(ctl, phase_time, t, q).command);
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

/// An event function of the controller at a time and a pose.
type Guard<'a> = &'a dyn Fn(f64, &Pose<f64>) -> Option<f64>;

/// The earliest zero, within the RK4 step of length `step` from (t, q), of the controller's guards
/// that cross from > 0 to ≤ 0 over the step; `None` if neither does.
fn first_event<C: Hybrid<f64>>(
    ctl: &C,
    mid: f64,
    t: f64,
    (q, carry): (&Pose<f64>, &Carry),
    q1: &Pose<f64>,
    step: f64,
) -> Option<f64> {
    let guards: [Guard<'_>; 2] = [&|s, p| ctl.guard(s, p), &|_, p| ctl.crossing_guard(p)];
    guards
        .iter()
        .filter_map(|guard| match (guard(t, q), guard(t + step, q1)) {
            (Some(g0), Some(g1)) if g0 > 0.0 && g1 <= 0.0 => {
                let g = |s: f64| guard(t + s, &rk4(ctl, mid, t, (q, carry), s).0).unwrap_or(0.0);
                Some(locate(g, step, g0, g1))
            }
            _ => None,
        })
        .reduce(f64::min)
}

pub(super) fn continuous<C: Hybrid<f64>>(
    ctl: &mut C,
    start: Pose<f64>,
    duration: f64,
    h: f64,
) -> Outcome {
    let mut out = Outcome {
        samples: Vec::with_capacity(((duration / h) as usize).min(RESERVE) + 16),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let (mut t, mut q, mut carry) = (0.0, start, Carry::default());
    fire_pending(ctl, (t, t), &q, &mut out);
    record(ctl, (t, t), &q, &mut out);
    while t < duration && out.arrival_time.is_none() {
        let mut step = h.min(duration - t);
        let mut t_next = if step < h { duration } else { t + step };
        if let Some(b) = ctl.next_breakpoint(t).filter(|&b| b < t_next) {
            step = b - t;
            t_next = b;
        }
        let mid = t + step / 2.0;
        let (q1, carry1) = rk4(ctl, mid, t, (&q, &carry), step);
        match first_event(ctl, mid, t, (&q, &carry), &q1, step) {
            Some(s) => {
                (q, carry) = rk4(ctl, mid, t, (&q, &carry), s);
                t += s;
                let v_before = applied(ctl, t, t, &q).command.v;
                let event = ctl.fire(t, &q);
                note_event(event, (t, t), v_before, ctl, &q, &mut out);
                fire_pending(ctl, (t, t), &q, &mut out);
            }
            None => {
                (q, carry) = (q1, carry1);
                t = t_next;
            }
        }
        record(ctl, (t, t), &q, &mut out);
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
fn rk4_clocked<C: Hybrid<f64>>(
    ctl: &C,
    phase_time: f64,
    sigma: f64,
    (q, carry): (&Pose<f64>, &Carry),
    h: f64,
) -> (f64, Pose<f64>, Carry) {
    let f = |sigma: f64, q: &Pose<f64>| {
        let limited = applied(ctl, phase_time, sigma, q);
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
pub(super) fn continuous_clocked<C: Hybrid<f64>>(
    ctl: &mut C,
    start: Pose<f64>,
    duration: f64,
    h: f64,
) -> Outcome {
    let mut out = Outcome {
        samples: Vec::with_capacity(((duration / h) as usize).min(RESERVE) + 16),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let (mut t, mut sigma, mut q, mut carry) = (0.0, 0.0, start, Carry::default());
    fire_pending(ctl, (t, sigma), &q, &mut out);
    record(ctl, (t, sigma), &q, &mut out);
    while t < duration && out.arrival_time.is_none() {
        let step = h.min(duration - t);
        let t_next = if step < h { duration } else { t + step };
        let breakpoint = ctl.next_breakpoint(sigma);
        // The phase of the step: at the clock half a step ahead, and before the next breakpoint,
        // at which the step is cut.
        let s0 = applied(ctl, sigma, sigma, &q).scale;
        let mut mid = sigma + 0.5 * s0 * step;
        if let Some(b) = breakpoint {
            mid = mid.min(0.5 * (sigma + b));
        }
        let (sigma1, q1, carry1) = rk4_clocked(ctl, mid, sigma, (&q, &carry), step);
        let along = |s: f64| rk4_clocked(ctl, mid, sigma, (&q, &carry), s);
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
            crossing(&|sg, p| ctl.guard(sg, p)),
            crossing(&|_, p| ctl.crossing_guard(p)),
        ]
        .into_iter()
        .flatten()
        .reduce(f64::min);
        let clock = breakpoint.and_then(|b| crossing(&|sg, _| Some(b - sg)));
        match (event, clock) {
            (Some(s), c) if c.is_none_or(|c| s <= c) => {
                (sigma, q, carry) = along(s);
                t += s;
                let v_before = applied(ctl, sigma, sigma, &q).command.v;
                let event = ctl.fire(sigma, &q);
                note_event(event, (t, sigma), v_before, ctl, &q, &mut out);
                fire_pending(ctl, (t, sigma), &q, &mut out);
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
        record(ctl, (t, sigma), &q, &mut out);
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
fn fire_pending<C: Hybrid<f64>>(ctl: &mut C, at: (f64, f64), q: &Pose<f64>, out: &mut Outcome) {
    let sigma = at.1;
    while ctl.guard(sigma, q).is_some_and(|g| g <= 0.0) {
        let v_before = applied(ctl, sigma, sigma, q).command.v;
        let event = ctl.fire(sigma, q);
        note_event(event, at, v_before, ctl, q, out);
    }
}

fn note_event<C: Hybrid<f64>>(
    event: Event,
    (t, sigma): (f64, f64),
    v_before: f64,
    ctl: &C,
    q: &Pose<f64>,
    out: &mut Outcome,
) {
    match event {
        Event::Switched { to } => {
            let v_after = applied(ctl, sigma, sigma, q).command.v;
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

fn record<C: Hybrid<f64>>(ctl: &C, (t, sigma): (f64, f64), q: &Pose<f64>, out: &mut Outcome) {
    let step = ctl.command_at(sigma, sigma, q);
    let (index, phase) = (step.index, step.phase);
    let limited = ctl.limits().limit_velocity(step.command);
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
