//! The measurement noise of the sampled mode: the one source of the Gaussian pose draws
//! ([`Measurement`]), which the robustness sweep uses too.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

use crate::pose::{Pose, wrap_angle};

use super::{Noise, Outcome};

/// The pose the controller measures under [`Noise`], sample after sample: the true pose plus one
/// Gaussian draw each for x, y and θ (θ wrapped to (−π, π]), in that order, from ChaCha8 seeded
/// with `noise.seed`. The sampled mode measures every sample this way; [`measured_poses`] replays
/// it for a recorded run.
#[derive(Debug, Clone)]
pub struct Measurement {
    rng: ChaCha8Rng,
    noise: Noise,
}

impl Measurement {
    /// The measurement of a run with `noise`, before its first sample.
    #[must_use]
    pub fn new(noise: Noise) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(noise.seed),
            noise,
        }
    }

    /// The measured pose of the next sample, whose true pose is `q`.
    pub fn measure(&mut self, q: &Pose<f64>) -> Pose<f64> {
        let (rng, n) = (&mut self.rng, self.noise);
        let mut draw = |sigma: f64| Normal::new(0.0, sigma).map_or(0.0, |d| d.sample(rng));
        Pose::new(
            q.x + draw(n.position),
            q.y + draw(n.position),
            wrap_angle(q.theta + draw(n.heading)),
        )
    }
}

/// The pose the controller measured at each sample of a sampled run with `noise`
/// ([`Measurement`] replayed over `outcome.samples`): the recorded true pose plus the same draws.
/// For a run in a translated local frame ([`run_path`](super::run_path)) it equals the measurement up to the
/// rounding of the translation.
#[must_use]
pub fn measured_poses(outcome: &Outcome, noise: Noise) -> Vec<Pose<f64>> {
    let mut sensor = Measurement::new(noise);
    outcome
        .samples
        .iter()
        .map(|s| sensor.measure(&s.pose))
        .collect()
}
