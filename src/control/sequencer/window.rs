//! The arrival window (proofs/noise.md §2): the cart held still at p_n while arrival is decided on
//! the mean of the measured poses of the samples in the window.

use super::SequencerBase;
use crate::circle::CircleMap;
use crate::controller::{Phase, Step};
use crate::frame::ErrorPose;
use crate::frame::from_error_frame;
use crate::path::Waypoint;
use crate::pose::{Pose, wrap_angle};
use crate::real::Real;

/// The arrival window (proofs/noise.md §2): opened at time `start` by a sample within both
/// tolerances, it sums the measured errors about p_n of the samples after it, at which the cart
/// has been still since the sample before; a sample after motion (under acceleration limits the
/// cart stops over several samples) restarts it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Window<T> {
    start: T,
    samples: T,
    x: T,
    y: T,
    /// The sum of θ_e − `theta_ref` wrapped, so that the mean does not straddle ±π.
    theta: T,
    theta_ref: T,
}

impl<T: Real> Window<T> {
    pub(super) fn open(start: T, theta_ref: T) -> Self {
        let zero = T::zero();
        Self {
            start,
            samples: zero,
            x: zero,
            y: zero,
            theta: zero,
            theta_ref,
        }
    }

    fn add(&mut self, q_e: &ErrorPose<T>) {
        self.samples = self.samples + T::one();
        self.x = self.x + q_e.x_e;
        self.y = self.y + q_e.y_e;
        self.theta = self.theta + wrap_angle(q_e.theta_e - self.theta_ref);
    }

    fn mean(&self) -> ErrorPose<T> {
        ErrorPose {
            x_e: self.x / self.samples,
            y_e: self.y / self.samples,
            theta_e: wrap_angle(self.theta_ref + self.theta / self.samples),
        }
    }
}

impl<S: AsRef<[Waypoint<T>]>, T: Real> SequencerBase<S, T> {
    /// A sample of the open arrival window at time `t`, measuring `q_e` about p_n (proofs/noise.md
    /// §2): counted if the cart has been still since the last sample (else the window restarts
    /// here); once the window has run for `arrival_window`, arrival is decided on the mean of its
    /// samples. `None` when the mean's distance fails: the window is closed, the alignment left,
    /// and the caller commands the approach at this sample. Otherwise the zero command, in
    /// `Align` or `Arrived`, or, when only the mean's heading fails, the alignment turn. After a
    /// failure no window opens for `arrival_window`.
    pub(super) fn settle(&mut self, t: T, q_e: &ErrorPose<T>, z: &CircleMap<T>) -> Option<Step<T>> {
        let zero = T::zero();
        let mut w = self.window?;
        let applied = self.limiter.previous();
        if applied.v == zero && applied.omega == zero {
            w.add(q_e);
        } else {
            // Under acceleration limits the cart is still stopping: the window starts afresh.
            w = Window::open(t, w.theta_ref);
        }
        if w.samples == zero || t - w.start < self.config.arrival_window {
            self.window = Some(w);
            let mut step = self.idle(z);
            step.phase = Phase::Align;
            return Some(step);
        }
        self.window = None;
        let mean = w.mean();
        let heading = mean.theta_e.abs() <= self.config.arrival_heading;
        let distance = T::norm(mean.x_e, mean.y_e) <= self.arrival_distance;
        if distance && heading {
            self.arrived = true;
            self.decided = Some(mean);
            return Some(self.idle(z));
        }
        self.hold = Some(t + self.config.arrival_window);
        if !distance {
            self.aligning = false;
            return None;
        }
        Some(self.align_turn(q_e, z))
    }

    /// Whether the arrival window is open: the cart held still while arrival is decided on the
    /// mean of the measured poses (proofs/noise.md §2).
    #[must_use]
    pub fn settling(&self) -> bool {
        self.window.is_some()
    }

    /// The mean measured pose that an arrival window decided arrival on (proofs/noise.md §2):
    /// `None` before arrival, and when arrival was decided without a window.
    #[must_use]
    pub fn arrival_mean(&self) -> Option<Pose<T>> {
        self.decided
            .filter(|_| self.arrived)
            .map(|e| from_error_frame(&e, &self.path.goal()))
    }
}
