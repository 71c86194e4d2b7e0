//! A user's own loop, as the README writes it: at t = k·h the controller is stepped on the pose
//! measured then and the cart advances under the held command for h,
//! `q = q.advance(c.step(t, &q).command, h)`, over any [`Controller`] (the sequencer, or the
//! point law's [`sordalen::PointLaw::controller`]).
//!
//! [`UserLoop`] is an iterator over the loop's samples, so that a test keeps its own checks in
//! the body of a `for` and stops where it likes; it runs on after arrival as long as it is asked
//! to. Options: measurement noise ([`UserLoop::with_noise`], the simulator's own
//! [`Measurement`]), a first sample other than k = 0 ([`UserLoop::at_sample`]), a start time
//! ([`UserLoop::starting_at`]: t = t0 + k·h) and a recorder ([`UserLoop::record`]). Every
//! sample's numbers are those of the plain loop: t is `k as f64 * h` (t0 + that) and the pose
//! advances by `q.advance(step.command, h)` after the step, in that order.

use sordalen::sim::{Measurement, Noise};
use sordalen::{Controller, Pose, Step};

/// One sample of a user's loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// The sample's index k.
    pub k: usize,
    /// Its time t = k·h \[s\].
    pub t: f64,
    /// The true pose at t.
    pub pose: Pose<f64>,
    /// The pose the controller was given at t (the true pose without noise).
    pub measured: Pose<f64>,
    /// What the controller's step returned.
    pub step: Step<f64>,
    /// `Controller::arrived` after this step.
    pub arrived: bool,
    /// The true pose at t + h: `pose.advance(step.command, h)`.
    pub next: Pose<f64>,
}

/// A user's loop at the period `h` over the controller `c`, from the pose `start` at k = 0:
/// an unbounded iterator of [`Sample`]s (bound it with `take`, [`UserLoop::until_arrived`] or
/// [`UserLoop::record`]).
pub struct UserLoop<'c, C> {
    controller: &'c mut C,
    h: f64,
    t0: f64,
    k: usize,
    q: Pose<f64>,
    sensor: Option<Measurement>,
}

impl<'c, C: Controller<f64>> UserLoop<'c, C> {
    /// The loop over `controller` at the period `h` \[s\] from the true pose `start`, first
    /// sample k = 0, without noise.
    pub fn new(controller: &'c mut C, start: Pose<f64>, h: f64) -> Self {
        Self {
            controller,
            h,
            t0: 0.0,
            k: 0,
            q: start,
            sensor: None,
        }
    }

    /// The same loop, its controller given the true pose plus [`Measurement`] under `noise` at
    /// each sample (x, y, θ drawn in that order from ChaCha8 seeded with `noise.seed`, as the
    /// simulator's sampled mode draws them).
    pub fn with_noise(self, noise: Noise) -> Self {
        Self {
            sensor: Some(Measurement::new(noise)),
            ..self
        }
    }

    /// The same loop, its first sample at k (t = k·h), to continue a run.
    pub fn at_sample(self, k: usize) -> Self {
        Self { k, ..self }
    }

    /// The same loop, its samples at t = t0 + k·h (the loop of a test that starts its controller
    /// at t0 > 0). At t0 = 0 the times are k·h exactly.
    pub fn starting_at(self, t0: f64) -> Self {
        Self { t0, ..self }
    }

    /// The time of the next sample, t0 + k·h.
    pub fn t_next(&self) -> f64 {
        self.t0 + self.k as f64 * self.h
    }

    /// The true pose now: the start, or the pose after the last sample's advance.
    pub fn pose(&self) -> Pose<f64> {
        self.q
    }

    /// The index k of the next sample.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The period h \[s\].
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The controller, between samples.
    pub fn controller(&self) -> &C {
        self.controller
    }

    /// The next sample: the step at t = k·h, then the advance by h.
    pub fn sample(&mut self) -> Sample {
        let t = self.t_next();
        let pose = self.q;
        let measured = self.sensor.as_mut().map_or(pose, |m| m.measure(&pose));
        let step = self.controller.step(t, &measured);
        let next = pose.advance(step.command, self.h);
        let sample = Sample {
            k: self.k,
            t,
            pose,
            measured,
            step,
            arrived: self.controller.arrived(),
            next,
        };
        self.q = next;
        self.k += 1;
        sample
    }

    /// Steps until the controller reports arrival, at most `max` samples: the arriving sample, or
    /// `None` if it did not arrive within them. The pose is then advanced past it, as in
    /// `while !c.arrived() { q = q.advance(c.step(k as f64 * h, &q).command, h); k += 1 }`.
    pub fn until_arrived(&mut self, max: usize) -> Option<Sample> {
        self.take(max).find(|s| s.arrived)
    }

    /// The next `n` samples, recorded.
    pub fn record(&mut self, n: usize) -> Vec<Sample> {
        self.take(n).collect()
    }

    /// The true pose after `n` more samples.
    pub fn run(&mut self, n: usize) -> Pose<f64> {
        self.take(n).for_each(drop);
        self.q
    }
}

impl<C: Controller<f64>> Iterator for UserLoop<'_, C> {
    type Item = Sample;

    fn next(&mut self) -> Option<Sample> {
        Some(self.sample())
    }
}

/// The README's loop: `controller` from `start` at the period `h` for `samples` samples
/// (k = 0 … samples − 1), returning the final true pose.
pub fn drive<C: Controller<f64>>(
    controller: &mut C,
    start: Pose<f64>,
    h: f64,
    samples: usize,
) -> Pose<f64> {
    UserLoop::new(controller, start, h).run(samples)
}
