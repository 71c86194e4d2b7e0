//! The bounds that the proofs derive from a scenario ([`Scenario::bounds`]): one source for the
//! numbers that [`Scenario::validate`], [`Scenario::warnings`] and [`Scenario::within_bounds`]
//! check and that `sordalen check` prints.

use core::f64::consts::PI;

use crate::circle;
use crate::path::{Leg, Profile};
use crate::sim::Mode;

use super::Scenario;
use super::checks::{MAX_TURN_PER_STEP, RK4_STABILITY};

/// The derived bounds of a scenario, each from its gains γ, k, its start, its path, its limits and
/// its step. B = √(1 + π²/4) throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// B = √(1 + π²/4), the bound on |b1| (proofs/circle-map.md §2,
    /// [`circle::b1_bound`]).
    pub b1: f64,
    /// a(0) \[m\]: the arc length of the start pose about p_1, eq. (7)
    /// ([`Scenario::start_arc_length`]).
    pub a0: f64,
    /// γB \[1/s\]: on the feedback phases |v| ≤ γB·|a| (eq. (14), proofs/closed-loop.md §4).
    pub v_per_a: f64,
    /// γB·|a(0)| \[m/s\]: the bound on |v| from the start (the point law, or leg 1 under the law of
    /// eq. (22)), proofs/closed-loop.md §4.
    pub v_start: f64,
    /// γBπ \[rad/s\]: the bound on |b2·v| on the feedback phases (proofs/closed-loop.md §4).
    pub b2v_feedback: f64,
    /// γBπ + kπ \[rad/s\]: the bound on |ω| on the feedback phases (eq. (15),
    /// proofs/closed-loop.md §4); the fastest turn of the law.
    pub omega_feedback: f64,
    /// The largest continuous RK4 step that follows the fastest turn of the law,
    /// [`MAX_TURN_PER_STEP`] / `omega_feedback` \[s\] (proofs/simulator.md §8;
    /// [`ScenarioError::TurnTooFast`](super::ScenarioError::TurnTooFast)).
    pub turn_step: f64,
    /// [`RK4_STABILITY`] / max(γB·B, k) \[s\]: the largest step at which RK4 is stable on the
    /// linear part of the closed loop (proofs/simulator.md §8;
    /// [`ScenarioError::LeftBounds`](super::ScenarioError::LeftBounds)).
    pub rk4_stable_step: f64,
    /// 2/γ \[s\]: the sampled loop cannot converge at a period h with γh ≥ 2
    /// (proofs/convergence.md §5;
    /// [`ScenarioError::SampledDiverges`](super::ScenarioError::SampledDiverges)).
    pub gamma_period: f64,
    /// 2/k \[s\]: the sampled loop cannot converge at a period h with kh ≥ 2
    /// (proofs/convergence.md §5).
    pub k_period: f64,
    /// h_max = 1/(2 max(γ(1 + π²/4), k)) \[s\] ([`Gains::h_max`](crate::law::Gains::h_max),
    /// proofs/convergence.md §5): below it convergence of the sampled loop is measured, beyond
    /// it [`Scenario::warnings`] warns.
    pub h_max: f64,
    /// accel_max·h \[m/s\]: the most |v| changes between two samples, in the sampled mode with an
    /// acceleration limit (proofs/limits.md); `None` otherwise.
    pub dv_per_sample: Option<f64>,
    /// alpha_max·h \[rad/s\]: the most |ω| changes between two samples, in the sampled mode with
    /// an angular acceleration limit (proofs/limits.md); `None` otherwise.
    pub domega_per_sample: Option<f64>,
    /// The bounds of legs 2..n of a path, in order; empty for point stabilisation.
    pub legs: Vec<LegBounds>,
}

/// The bounds of leg i of a path, from p_{i−1} to p_i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegBounds {
    /// The leg, as [`Path::leg`](crate::path::PathBase::leg) gives it: d_{i−1}, the speeds, the
    /// accuracy and the profile.
    pub leg: Leg<f64>,
    /// γB·|d_{i−1}| \[m/s\]: the feedback bound on |v| at |a| = |d_{i−1}| (proofs/closed-loop.md
    /// §4).
    pub v_feedback: f64,
    /// The bounds of a cubic profile (eqs. (19)–(20)): `Some` for [`Profile::Cubic`] and
    /// [`Profile::Cubics`].
    pub profile: Option<ProfileBounds>,
    /// (1 − w)·v_cruise/γ \[m\]: the |a| below which the terminal cruise hands over to eq. (14)
    /// (proofs/profiles.md); `Some` for [`Profile::Cruise`].
    pub cruise_handover: Option<f64>,
}

/// The bounds of a leg's cubic velocity profile (eqs. (19)–(20), proofs/closed-loop.md §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileBounds {
    /// max(|v_{i−1}|, |v_i|) \[m/s\]: the bound on |v| along the profile.
    pub v_max: f64,
    /// π·v_max/ε_i \[rad/s\]: the bound on |b2·v| along the profile, outside the ε-neighbourhood.
    pub b2v: f64,
    /// π·v_max/ε_i + kπ \[rad/s\]: the bound on |ω| along the profile.
    pub omega: f64,
}

impl Scenario {
    /// The derived bounds of this scenario ([`Bounds`]): what [`Scenario::validate`] requires
    /// finite and in range, the steps it compares the simulation step with, h_max of
    /// [`Scenario::warnings`], and the per-phase input bounds that `sordalen check` prints
    /// (proofs/cli.md §6).
    ///
    /// ```
    /// use sordalen::scenario::Scenario;
    /// let scenario: Scenario = r#"
    ///     gains = { gamma = 1.0, k = 2.0 }
    ///     start = { pose = [0.0, 1.0, 0.0] }
    ///     waypoints = [{ pose = [0.0, 0.0, 0.0] }]
    ///     simulation = { duration = 30.0, mode = "sampled", step = 0.01 }
    /// "#
    /// .parse()?;
    /// let b = scenario.bounds();
    /// assert_eq!(b.omega_feedback, b.b2v_feedback + 2.0 * core::f64::consts::PI);
    /// assert_eq!(b.h_max, scenario.gains().h_max());
    /// assert!(b.legs.is_empty());
    /// # Ok::<(), sordalen::scenario::ScenarioError>(())
    /// ```
    #[must_use]
    pub fn bounds(&self) -> Bounds {
        let (gamma, k) = (self.gains.gamma(), self.gains.k());
        let c = circle::b1_bound::<f64>();
        let a0 = self.start_arc_length();
        let b2v_feedback = gamma * c * PI;
        let omega_feedback = b2v_feedback + k * PI;
        let per_sample = |limit: Option<f64>| match self.settings.mode {
            Mode::Sampled { period } => limit.map(|x| x * period),
            Mode::Continuous { .. } => None,
        };
        let legs = self.path().map_or_else(Vec::new, |path| {
            (2..=path.len())
                .filter_map(|i| path.leg(i))
                .map(|leg| LegBounds {
                    leg,
                    v_feedback: gamma * c * leg.d.abs(),
                    profile: match leg.profile {
                        Profile::Cubic { .. } | Profile::Cubics { .. } => {
                            let v_max = leg.v_prev.abs().max(leg.v_next.abs());
                            let b2v = PI * v_max / leg.eps;
                            Some(ProfileBounds {
                                v_max,
                                b2v,
                                omega: b2v + k * PI,
                            })
                        }
                        _ => None,
                    },
                    cruise_handover: match leg.profile {
                        Profile::Cruise { v_cruise, w, .. } => Some((1.0 - w) * v_cruise / gamma),
                        _ => None,
                    },
                })
                .collect()
        });
        Bounds {
            b1: c,
            a0,
            v_per_a: gamma * c,
            v_start: gamma * c * a0.abs(),
            b2v_feedback,
            omega_feedback,
            turn_step: MAX_TURN_PER_STEP / omega_feedback,
            rk4_stable_step: RK4_STABILITY / (gamma * c * c).max(k),
            gamma_period: 2.0 / gamma,
            k_period: 2.0 / k,
            h_max: self.gains.h_max(),
            dv_per_sample: per_sample(self.limits.accel_max()),
            domega_per_sample: per_sample(self.limits.alpha_max()),
            legs,
        }
    }
}
