//! The plant of a run besides its controller (proofs/robustness.md §1): the drawn start, the
//! command latency and the first-order actuator lag with the actuator mismatch.

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};

use crate::pose::{Command, Pose, wrap_angle};
use crate::sweep::{MAX_LATENCY, StartSpread};

use super::Imperfections;

/// The start of a run, drawn from its own ChaCha8 stream, seeded with mix64 of the run seed; the
/// noise of every sample (x, y, θ) comes from the stream seeded with the run seed itself, which is
/// the simulator's `Noise` with that seed.
pub(super) fn draw_start(
    rng: &mut ChaCha8Rng,
    start: &Pose<f64>,
    spread: &StartSpread,
) -> Pose<f64> {
    let mut offset = [0.0; 3];
    match spread {
        StartSpread::Fixed => return *start,
        StartSpread::Box { half } => {
            for (o, &w) in offset.iter_mut().zip(half) {
                *o = Uniform::new_inclusive(-w, w).map_or(0.0, |d| d.sample(rng));
            }
        }
        StartSpread::Gaussian { sigma } => {
            for (o, &s) in offset.iter_mut().zip(sigma) {
                *o = Normal::new(0.0, s).map_or(0.0, |d| d.sample(rng));
            }
        }
    }
    Pose::new(
        start.x + offset[0],
        start.y + offset[1],
        wrap_angle(start.theta + offset[2]),
    )
}

/// The state of the actuators: the delay line and the lag.
pub(super) struct Actuators {
    line: [Command<f64>; MAX_LATENCY + 1],
    /// The slot the next command goes to.
    head: usize,
    latency: usize,
    /// The lag state u_a (before the factors s_v, s_ω).
    pub(super) lagged: Command<f64>,
    pub(super) tau: f64,
    pub(super) s_v: f64,
    pub(super) s_omega: f64,
    /// e^{−h/τ} and the mean factor (τ/h)(1 − e^{−h/τ}) for the full period h.
    decay: f64,
    mean: f64,
    period: f64,
}

impl Actuators {
    pub(super) fn new(imp: &Imperfections, period: f64) -> Self {
        let (decay, mean) = lag_factors(imp.tau_a, period);
        Self {
            line: [Command::default(); MAX_LATENCY + 1],
            head: 0,
            latency: imp.latency.min(MAX_LATENCY),
            lagged: Command::default(),
            tau: imp.tau_a,
            s_v: imp.s_v,
            s_omega: imp.s_omega,
            decay,
            mean,
            period,
        }
    }

    /// Takes the command of sample `k` and returns the command the cart executes until the next
    /// sample, over `dt` \[s\]: the mean over the sample of the lag's output, times the factors.
    pub(super) fn apply(&mut self, u: Command<f64>, dt: f64) -> Command<f64> {
        // Slot j mod (d + 1) takes u_j; the next slot, (j − d) mod (d + 1), holds u_{j−d}.
        self.line[self.head] = u;
        self.head = if self.head == self.latency {
            0
        } else {
            self.head + 1
        };
        let delayed = self.line[self.head];
        let held = if self.tau > 0.0 {
            let (decay, mean) = if dt == self.period {
                (self.decay, self.mean)
            } else {
                lag_factors(self.tau, dt)
            };
            let avg = Command {
                v: delayed.v + (self.lagged.v - delayed.v) * mean,
                omega: delayed.omega + (self.lagged.omega - delayed.omega) * mean,
            };
            self.lagged = Command {
                v: delayed.v + (self.lagged.v - delayed.v) * decay,
                omega: delayed.omega + (self.lagged.omega - delayed.omega) * decay,
            };
            avg
        } else {
            delayed
        };
        Command {
            v: self.s_v * held.v,
            omega: self.s_omega * held.omega,
        }
    }

    /// Whether the delay line holds only zeros.
    pub(super) fn line_is_zero(&self) -> bool {
        self.line[..=self.latency]
            .iter()
            .all(|u| u.v == 0.0 && u.omega == 0.0)
    }
}

/// e^{−h/τ} and (τ/h)(1 − e^{−h/τ}) (the mean of e^{−s/τ} over [0, h]); (0, 0) for τ = 0.
#[must_use]
pub fn lag_factors(tau: f64, h: f64) -> (f64, f64) {
    if tau > 0.0 {
        let x = h / tau;
        // 1 − e^{−x} without cancellation for small x.
        let one_minus = -(-x).exp_m1();
        (1.0 - one_minus, one_minus / x)
    } else {
        (0.0, 0.0)
    }
}

/// The largest period at which the linear loops of the alignment and the final approach,
/// x_{j+1} = x_j − g·h·x_{j−d}, are stable with a latency of d samples: gh < 2 sin(π/(2(2d + 1)))
/// (proofs/robustness.md §6), for the larger of the gains `g` (γ and k times their factors).
#[must_use]
pub fn delay_margin(g: f64, d: usize) -> f64 {
    2.0 * (core::f64::consts::PI / (2.0 * (2 * d + 1) as f64)).sin() / g
}
