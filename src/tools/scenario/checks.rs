//! The checks of a scenario: [`Scenario::validate`] (from the file alone),
//! [`Scenario::warnings`], [`Scenario::within_bounds`] (of a run's outcome), the tolerances they
//! use, and the range check of the reader ([`range`]).

use crate::circle;
use crate::frame::error_frame;
use crate::path::Profile;
use crate::pose::Pose;
use crate::real;
use crate::sequencer::Phase;
use crate::sim::{self, Mode, Outcome};

use super::bounds::LegBounds;
use super::{Result, Scenario, ScenarioError, Target};

/// The real stability limit of classical RK4: its amplification factor
/// 1 + z + z²/2 + z³/6 + z⁴/24 has modulus ≤ 1 on the negative real axis exactly for
/// z ∈ [−2.7853, 0].
pub const RK4_STABILITY: f64 = 2.785_293_563_405_282;

/// The most the feedback law may turn the cart in one continuous RK4 step \[rad\]: the step must
/// satisfy step·(γ√(1 + π²/4)π + kπ) ≤ this (a named requirement, proofs/simulator.md §8).
/// Measured on the Fig. 4 start (point scenario, h = 1 ms) against h = 0.1 ms: at γ = 20
/// (0.13 rad a step) the arrival time agrees to 0.2 %, at γ = 50 (0.31 rad) it is 49 % late, at
/// γ = 300 (1.8 rad) 9 times late, though every one of those runs stays inside the bounds that
/// [`Scenario::run`] checks. It also keeps RK4 inside its linear stability interval
/// ([`RK4_STABILITY`]): γ(1 + π²/4)h ≤ 0.2·√(1 + π²/4)/π < 0.12, kh ≤ 0.2/π.
pub const MAX_TURN_PER_STEP: f64 = 0.2;

/// |α| may exceed |α(t₀)|e^{−k(t − t₀)} along a continuous run by this much \[rad\], plus γπh for
/// a step h, before the run counts as having left the bounds of proofs/closed-loop.md §2. RK4
/// reproduces the decay to ≤ 1.2e-11 rad on Fig. 4 (proofs/simulator.md §7). A step that
/// straddles 𝒟 moves the cart off the true trajectory by up to h·γπρ/6 (proofs/simulator.md,
/// Assumptions), which turns θ_d = 2ψ by up to about 2·(γπh/6) < γπh; the fixed part covers
/// coarse steps that are still stable, and is far below what an unstable step produces (|α|
/// grows by a factor ≥ 1.01 a step, and reaches π).
pub const ALPHA_BOUND_TOL: f64 = 1e-3;

/// |a| may grow along a feedback phase (where d|a|/dt = −γ f b1²|a| ≤ 0, proofs/closed-loop.md
/// §1) by this fraction of its value at the start of the phase before the run counts as having
/// left the bounds. A step that straddles 𝒟 moves the cart by up to h·|Δv|/6 off the true
/// trajectory, |Δv| ≤ γπρ (proofs/simulator.md, Assumptions), a fraction γπh/6 < 0.42 of ρ ≤ |a|
/// wherever RK4 is stable on the linear part (γ(1 + π²/4)h ≤ 2.79).
pub const A_BOUND_RTOL: f64 = 0.5;

/// The absolute part of the |a| margin \[m\], for phases that start at |a| ≈ 0.
pub const A_BOUND_ATOL: f64 = 1e-6;

/// The part of the |α| margin of [`Scenario::within_bounds`] that the float grid of the recorded
/// pose `q` takes, at the distance `rho` \[m\] from the point of attraction p_I \[rad\]
/// (proofs/simulator.md §8, proofs/coordinates.md §3). The simulator runs in a local frame and
/// translates each pose back, which rounds each coordinate by at most ulp(M)/2 ≤ ε·M/2,
/// M = max(|x|, |y|); the difference to p_I (exact where Sterbenz applies, else rounded by at
/// most ε·ρ/2 per coordinate) is then off by δ ≤ ε(M + ρ)/√2. θ_d = 2φ, φ the polar angle of the
/// offset about p_I, whose gradient is 1/ρ: α moves by at most 2δ/(ρ − δ). +∞ (no bound) for
/// ρ ≤ 2δ. Near the origin it is O(ε) and below the rounding of the rest of α.
#[must_use]
pub fn alpha_grid_tol(q: &Pose<f64>, rho: f64) -> f64 {
    let m = q.x.abs().max(q.y.abs());
    let delta = f64::EPSILON * (m + rho) / core::f64::consts::SQRT_2;
    if rho > 2.0 * delta {
        2.0 * delta / (rho - delta)
    } else {
        f64::INFINITY
    }
}

/// The factor s ∈ \[0, 1\] by which the speed scale (proofs/profiles.md §10) slowed the decay of α
/// under the recorded command `u` at the circle map `z`, given the heading gain `k` and the limits'
/// time scale `scale` ([`sim::Sample::scale`]): s = (b2·v + ω)/(−kα·scale), since α̇ = b2·v + ω
/// (circle-map.md §4), the feedback family's ω = −b2·v − kα gives α̇ = −kα, and the speed scale
/// multiplies v and ω by one factor (§10 (b): α̇ = −s·kα). It is 1 up to rounding wherever no
/// speed scale acts; clamped to \[0, 1\], so that the bound of [`Scenario::within_bounds`] is
/// never tighter than e^{−kσ} and never looser than |α| non-increasing; 1 where α·scale = 0 (no
/// decay is asked there). Used in continuous mode only, where the limits keep the curvature.
#[must_use]
pub fn speed_scale_factor(
    z: &circle::CircleMap<f64>,
    u: &crate::pose::Command<f64>,
    k: f64,
    scale: f64,
) -> f64 {
    let nominal = -k * z.alpha * scale;
    if nominal == 0.0 {
        return 1.0;
    }
    let s = (z.b2 * u.v + u.omega) / nominal;
    if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) }
}

impl Scenario {
    /// Everything that [`Scenario::run`] and the drawing of its outcome could reject, checked
    /// from the file alone (proofs/cli.md §1, §8): the simulator's settings, the continuous
    /// step against every ε-neighbourhood ([`sim::check_step`]) and against the fastest turn of
    /// the law ([`MAX_TURN_PER_STEP`]), the sampled period against the
    /// limits beyond which the loop cannot converge, and every derived quantity (τ_f, δ, λ, d and
    /// the input bounds that `check` prints) finite and in range. [`Scenario::from_toml`] calls it.
    /// The derived quantities are those of [`Scenario::bounds`].
    pub fn validate(&self) -> Result<()> {
        let sim_error = |error| ScenarioError::Sim { error };
        self.settings.validate().map_err(sim_error)?;
        if matches!(self.settings.mode, Mode::Continuous { .. }) {
            let field = if self.limits.accel_max().is_some() {
                Some("limits.accel_max")
            } else if self.limits.alpha_max().is_some() {
                Some("limits.alpha_max")
            } else {
                None
            };
            if let Some(field) = field {
                return Err(ScenarioError::AccelerationNeedsSampled { field });
            }
        }
        if let Some(path) = self.path() {
            sim::check_step(&path, &self.settings).map_err(sim_error)?;
        }
        let b = self.bounds();
        let (gamma, k) = (self.gains.gamma(), self.gains.k());
        if let Mode::Sampled { period } = self.settings.mode {
            for (gain, value, limit) in [("gamma", gamma, b.gamma_period), ("k", k, b.k_period)] {
                let product = value * period;
                if product >= 2.0 {
                    return Err(ScenarioError::SampledDiverges {
                        period,
                        gain,
                        product,
                        limit,
                    });
                }
            }
        }
        derived(
            "start.pose".into(),
            "arc length a(0)".into(),
            b.a0,
            true,
            "finite",
        )?;
        derived(
            "gains.gamma, start.pose".into(),
            "bound gamma*sqrt(1+pi^2/4)*|a(0)| on |v|".into(),
            b.v_start,
            true,
            "finite",
        )?;
        derived(
            "gains".into(),
            "bound gamma*sqrt(1+pi^2/4)*pi + k*pi on |omega|".into(),
            b.omega_feedback,
            true,
            "finite",
        )?;
        if let Mode::Continuous { step } = self.settings.mode
            && step > b.turn_step
        {
            return Err(ScenarioError::TurnTooFast {
                step,
                omega: b.omega_feedback,
                limit: b.turn_step,
            });
        }
        for LegBounds {
            leg,
            v_feedback,
            profile,
            ..
        } in &b.legs
        {
            let i = leg.index;
            let field = format!("waypoints[{i}]");
            derived(
                field.clone(),
                format!("d_{} of leg {i}", i - 1),
                leg.d,
                true,
                "finite",
            )?;
            derived(
                field.clone(),
                format!("feedback bound on |v| of leg {i}"),
                *v_feedback,
                true,
                "finite",
            )?;
            match leg.profile {
                Profile::Cubic { tau_f } => {
                    derived(
                        field.clone(),
                        format!("tau_f of leg {i}"),
                        tau_f,
                        tau_f > 0.0,
                        "finite and > 0",
                    )?;
                    // A cubic leg has its profile's bounds.
                    let omega = profile.map_or(f64::NAN, |p| p.omega);
                    derived(
                        format!("{field}.accuracy"),
                        format!("profile bound pi*max|v|/eps + k*pi on |omega| of leg {i}"),
                        omega,
                        true,
                        "finite",
                    )?;
                }
                Profile::Terminal { delta, lambda } => {
                    derived(
                        field.clone(),
                        format!("delta of leg {i}"),
                        delta,
                        delta > 0.0 && delta < 1.0,
                        "in (0, 1)",
                    )?;
                    derived(
                        field.clone(),
                        format!("lambda of leg {i}"),
                        lambda,
                        lambda > 0.0,
                        "finite and > 0",
                    )?;
                }
                // The live profiles of the sequencer's default rules are fitted at run time;
                // `Path::leg` gives the printed ones only.
                Profile::Approach
                | Profile::TerminalFromRest
                | Profile::Cubics { .. }
                | Profile::Cruise { .. } => {}
            }
        }
        Ok(())
    }

    /// The warnings of a valid scenario (proofs/simulator.md §8): a sampling period beyond the
    /// chosen h_max = 1/(2 max(γ(1 + π²/4), k)) of proofs/convergence.md §5 (measured, not
    /// proved, to suffice below it), where convergence is not claimed (but often seen: the
    /// corridor arrives at h = 0.2 s).
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Mode::Sampled { period } = self.settings.mode {
            let h_max = self.bounds().h_max;
            if period > h_max {
                out.push(format!(
                    "simulation.step: the sampling period {period:?} s exceeds \
                     h_max = 1/(2 max(gamma*(1+pi^2/4), k)) = {h_max:?} s, below which \
                     convergence is measured, not proved (proofs/convergence.md §5)"
                ));
            }
        }
        out
    }

    /// The pose p_I of index I (the reference for point stabilisation).
    fn attraction(&self, index: usize) -> Pose<f64> {
        match &self.target {
            Target::Point(goal) => *goal,
            Target::Path { waypoints, goal } => waypoints
                .get(index.wrapping_sub(1))
                .map_or(*goal, |w| w.pose),
        }
    }

    /// Whether a run stayed inside the bounds that the proofs give for it (proofs/simulator.md
    /// §8). Every sample must be finite. In continuous mode, while the point of attraction p_I
    /// stays the same and the cart is not aligning, |α| ≤ |α(σ₀)|e^{−k∫s dσ} + tol (with the
    /// float grid of the recorded poses, [`alpha_grid_tol`], at both samples) in the
    /// controller's clock σ ([`sim::Sample::clock`], t without limits; closed-loop.md §2: α̇ = −kα
    /// in every phase, and under limits dα/dσ = −kα, proofs/limits.md), where s ∈ \[0, 1\] is the
    /// factor of the speed scale (proofs/profiles.md §10 (b): v and ω scaled by s, α̇ = −s·kα),
    /// read off each recorded command as [`speed_scale_factor`] and taken at the smaller of its
    /// values at the two ends of each step; and on each phase of the feedback family
    /// (eqs. (14), (21), (22), (24); and a stand-still, v = 0) |a| does not grow beyond its
    /// value at the start of the phase by more than the margin (closed-loop.md §1:
    /// d|a|/dt = −γ f b1²|a| ≤ 0). The sampled mode is the exact zero-order hold, whose runs are
    /// what a robot would do; only finiteness is asked there.
    ///
    /// [`Scenario::run`] calls it on its outcome; it is public so that an outcome of the simulator
    /// run by other means can be checked against this scenario's bounds.
    pub fn within_bounds(&self, outcome: &Outcome) -> Result<()> {
        let step = match self.settings.mode {
            Mode::Continuous { step } => Some(step),
            Mode::Sampled { .. } => None,
        };
        let k = self.gains.k();
        let alpha_tol =
            ALPHA_BOUND_TOL + self.gains.gamma() * core::f64::consts::PI * step.unwrap_or(0.0);
        let stable_step = self.bounds().rk4_stable_step;
        let left = |t: f64, what: String| ScenarioError::LeftBounds {
            t,
            what,
            step: step.unwrap_or(0.0),
            stable_step,
        };
        // (index, σ0, |α(σ0)|) and (index, phase, |a(t0)|) of the current stretch.
        let mut alpha0: Option<(usize, f64, f64)> = None;
        let mut grid0 = 0.0;
        // k∫s dσ over the stretch so far, and s and σ at its last sample (proofs/profiles.md
        // §10 (b)).
        let (mut decay, mut s_last, mut clock_last) = (0.0, 1.0, 0.0);
        let mut a0: Option<(usize, Phase, f64)> = None;
        for s in &outcome.samples {
            let q = &s.pose;
            let u = &s.command;
            if ![s.t, q.x, q.y, q.theta, u.v, u.omega]
                .iter()
                .all(|x| x.is_finite())
            {
                return Err(ScenarioError::LeftBounds {
                    t: s.t,
                    what: "a sample is not finite".into(),
                    step: step.unwrap_or(0.0),
                    stable_step,
                });
            }
            // From here on every value is finite: circle::eval of a finite pose is finite.
            if step.is_none() {
                continue;
            }
            if matches!(s.phase, Phase::Align | Phase::Arrived) {
                alpha0 = None;
                a0 = None;
                continue;
            }
            let q_e = error_frame(q, &self.attraction(s.index));
            let z = circle::eval(&q_e);
            let (a, alpha) = (z.a.abs(), z.alpha.abs());
            // The float grid of the recorded pose, at this sample and at the stretch's first.
            let grid = alpha_grid_tol(q, q_e.x_e.hypot(q_e.y_e));
            let s_now = speed_scale_factor(&z, u, k, s.scale);
            match alpha0 {
                Some((i, t0, al0)) if i == s.index => {
                    decay += k * (s.clock - clock_last) * s_now.min(s_last);
                    let bound = (al0 + grid0) * (-decay).exp() + alpha_tol + grid;
                    if alpha > bound {
                        return Err(left(
                            s.t,
                            format!(
                                "|alpha| about p_{i} is {alpha:?} rad, above \
                                 |alpha(clock {t0:?} s)|*exp(-k*int s dclock) + tol = \
                                 {bound:?} rad, k*int s dclock = {decay:?} (s the speed \
                                 scale's factor)"
                            ),
                        ));
                    }
                }
                _ => {
                    alpha0 = Some((s.index, s.clock, alpha));
                    grid0 = grid;
                    decay = 0.0;
                }
            }
            (s_last, clock_last) = (s_now, s.clock);
            if matches!(s.phase, Phase::Transit | Phase::Overrun) {
                a0 = None;
                continue;
            }
            match a0 {
                Some((i, phase, a_start)) if i == s.index && phase == s.phase => {
                    let bound = a_start * (1.0 + A_BOUND_RTOL) + A_BOUND_ATOL;
                    if a > bound {
                        return Err(left(
                            s.t,
                            format!(
                                "|a| about p_{i} grew to {a:?} m from {a_start:?} m on a \
                                 {phase:?} phase, where it cannot grow"
                            ),
                        ));
                    }
                }
                _ => a0 = Some((s.index, s.phase, a)),
            }
        }
        Ok(())
    }
}

/// The range check of the scenario layer: `value` of `field` must be finite and `ok` (the range
/// condition, `range` in words), decided by the crate's one check [`real::check`]; the error is
/// [`ScenarioError::OutOfRange`] with the field as the file names it (`waypoints[3].velocity`,
/// not a static name, so the check's own field is left empty). Every value it is given was read
/// finite ([`Fields`](super::fields::Fields)), so the range alone decides.
pub(super) fn range(field: String, value: f64, ok: bool, range: &'static str) -> Result<()> {
    real::check("", value, ok, range)
        .map(drop)
        .map_err(|_| ScenarioError::OutOfRange {
            field,
            value,
            range,
        })
}

/// A derived quantity's check: `value` of `quantity`, derived from `field`, must be finite and
/// `ok` ([`real::check`]); the error is [`ScenarioError::Derived`], whose `range` says what it
/// must be.
fn derived(
    field: String,
    quantity: String,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<()> {
    real::check("", value, ok, range)
        .map(drop)
        .map_err(|_| ScenarioError::Derived {
            field,
            quantity,
            value,
            range,
        })
}
