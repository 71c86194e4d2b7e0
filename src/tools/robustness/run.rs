//! The runs of a sweep: a [`Plan`] prepared in the simulator's local frame ([`Study`]), the lean
//! sampled loop of one run, the nominal arcs its deviation is measured from ([`LegArc`]), and the
//! parallel sweep over the cells ([`run_sweep`], [`Shard`]).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::circle;
use crate::controller::{Controller, Phase, Switch};
use crate::frame::{Frame, error_frame};
use crate::law::{Gains, PointLaw};
use crate::limits::Limits;
use crate::path::{Path, Waypoint};
use crate::pose::{Command, Pose, wrap_angle};
use crate::sequencer::{Config, Sequencer};
use crate::sim::{Measurement, Noise, local_frame};
use crate::sweep::{StartSpread, Sweep};

use super::plant::{Actuators, draw_start, lag_factors};
use super::{Cell, Imperfections, Plan, RunRecord, mix64, run_seed};

/// The nominal arc of leg i, in the frame of p_i (the circle of p_i's family through p_{i−1}).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegArc {
    /// The frame of p_i (its rotation computed once).
    frame: Frame<f64>,
    /// p_{i−1} in the frame of p_i.
    x0: f64,
    y0: f64,
    /// κ = 2y₀/ρ₀², the signed curvature (0 on a straight leg).
    kappa: f64,
}

impl LegArc {
    /// The arc from `prev` (p_{i−1}) to `target` (p_i).
    #[must_use]
    pub fn new(prev: &Pose<f64>, target: &Pose<f64>) -> Self {
        let p = error_frame(prev, target);
        let rho2 = p.x_e * p.x_e + p.y_e * p.y_e;
        Self {
            frame: Frame::new(*target),
            x0: p.x_e,
            y0: p.y_e,
            kappa: 2.0 * p.y_e / rho2,
        }
    }

    /// The distance \[m\] from `q` to the arc (proofs/robustness.md §3). In p_i's frame the circle
    /// is tangent to the x axis at the origin with centre (0, 1/κ); the nearest point of the
    /// circle is on the arc iff q lies in the sector from the centre spanned by the origin and
    /// p_{i−1} (an angle ≤ π: two cross products, scaled by κ so that κ = 0 is the segment), and
    /// then the distance is the radial one |κρ² − 2y|/(|(κx, κy − 1)| + 1), else the nearer end's.
    #[must_use]
    pub fn distance(&self, q: &Pose<f64>) -> f64 {
        let e = self.frame.error(q);
        let (x, y, k) = (e.x_e, e.y_e, self.kappa);
        let (x0, y0) = (self.x0, self.y0);
        let in_sector = x * x0 >= 0.0 && x0 * (x * (k * y0 - 1.0) - x0 * (k * y - 1.0)) >= 0.0;
        // Square roots rather than `hypot`: every term is bounded by the path's and the pose's
        // coordinates (|x|, |y| ≤ 1e12 m after saturation, κ ≤ 2/ρ₀), far from overflow.
        if in_sector {
            let w = ((k * x) * (k * x) + (k * y - 1.0) * (k * y - 1.0)).sqrt();
            (k * (x * x + y * y) - 2.0 * y).abs() / (w + 1.0)
        } else {
            let (dx, dy) = (x - x0, y - y0);
            (dx * dx + dy * dy).min(x * x + y * y).sqrt()
        }
    }
}

/// The fixed inputs of one run besides the controller: in the frame of the run.
struct RunSetup<'a> {
    start: Pose<f64>,
    duration: f64,
    period: f64,
    k: f64,
    imperfections: Imperfections,
    /// The nominal arcs of legs 2..n (index i − 2), empty for the point law.
    legs: &'a [LegArc],
    /// ε_{i−1} of leg i (index i − 2).
    eps_prev: &'a [f64],
    /// The number of poses n (1 for the point law).
    n: usize,
}

/// The largest |x| of `a` and `b` (NaN-propagating, so a non-finite command shows).
fn max_abs(a: f64, b: f64) -> f64 {
    if b.is_nan() || b.abs() > a {
        b.abs()
    } else {
        a
    }
}

/// The lean sampled loop of one run (proofs/robustness.md §1, §4).
fn simulate_with<C: Controller<f64>>(
    mut ctl: C,
    setup: &RunSetup<'_>,
    seed: u64,
    spread: &StartSpread,
) -> (Pose<f64>, Pose<f64>, RunOutcome) {
    let imp = &setup.imperfections;
    let start = draw_start(
        &mut ChaCha8Rng::seed_from_u64(mix64(seed)),
        &setup.start,
        spread,
    );
    // The simulator's measurement with the run seed: the one source of the noise draws.
    let noisy = imp.noise_position > 0.0 || imp.noise_heading > 0.0;
    let mut sensor = noisy.then(|| {
        Measurement::new(Noise {
            seed,
            position: imp.noise_position,
            heading: imp.noise_heading,
        })
    });
    let h = setup.period;
    let steps = (setup.duration / h).ceil() as usize;
    let mut act = Actuators::new(imp, h);
    let mut q = start;
    let mut out = RunOutcome {
        arrival_time: None,
        max_deviation: None,
        eq27_ratio: None,
        max_abs_v: 0.0,
        max_abs_omega: 0.0,
        in_order: setup.n <= 1,
    };
    // Per leg: its largest deviation, sup |v| executed on it, |α(0)| at its start.
    let mut leg_dev = 0.0_f64;
    let mut leg_v = 0.0_f64;
    let mut leg_alpha0 = 0.0_f64;
    let mut index = 1usize;
    let mut all_reached = true;
    let mut ratio: Option<f64> = None;
    let close_leg = |index: usize, dev: f64, v: f64, alpha0: f64, ratio: &mut Option<f64>| {
        if index >= 2 {
            let bound = v * alpha0 / setup.k + setup.eps_prev[index - 2];
            let r = dev / bound;
            *ratio = Some(ratio.map_or(r, |x: f64| if r > x || r.is_nan() { r } else { x }));
        }
    };
    let mut k = 0usize;
    let mut arrived_at: Option<usize> = None;
    while k <= steps {
        let t = (k as f64 * h).min(setup.duration);
        let command = if arrived_at.is_some() {
            Command::default()
        } else {
            let measured = sensor.as_mut().map_or(q, |m| m.measure(&q));
            let step = ctl.step(t, &measured);
            let (u, i) = (step.command, step.index);
            let arrived = step.phase == Phase::Arrived;
            let switched = step.switch.is_some();
            let reached = step.switch == Some(Switch::Reached);
            out.max_abs_v = max_abs(out.max_abs_v, u.v);
            out.max_abs_omega = max_abs(out.max_abs_omega, u.omega);
            if switched {
                close_leg(index, leg_dev, leg_v, leg_alpha0, &mut ratio);
                index = i;
                all_reached &= reached;
                leg_dev = 0.0;
                leg_v = 0.0;
                leg_alpha0 = circle::eval(&setup.legs[i - 2].frame.error(&q)).alpha.abs();
            }
            if index >= 2 {
                let d = setup.legs[index - 2].distance(&q);
                leg_dev = leg_dev.max(d);
                let m = out.max_deviation.unwrap_or(0.0);
                if d > m || out.max_deviation.is_none() {
                    // The distance to the whole path is at most d, so only then can it raise m;
                    // it does not once any leg is within m (the neighbours first).
                    let i = index - 2;
                    let order = [i + 1, i.wrapping_sub(1)]
                        .into_iter()
                        .chain((0..setup.legs.len()).filter(|&j| j + 1 < i || j > i + 1));
                    let mut whole = d;
                    for j in order {
                        if let Some(leg) = setup.legs.get(j) {
                            whole = whole.min(leg.distance(&q));
                            if whole <= m {
                                break;
                            }
                        }
                    }
                    out.max_deviation = Some(m.max(whole));
                }
            }
            if arrived {
                arrived_at = Some(k);
                out.arrival_time = Some(t);
            }
            u
        };
        if k == steps {
            break;
        }
        let dt = ((k + 1) as f64 * h).min(setup.duration) - t;
        let exec = act.apply(command, dt);
        if index >= 2 && arrived_at.is_none() {
            leg_v = leg_v.max(exec.v.abs());
        }
        q = q.advance(exec, dt);
        k += 1;
        if arrived_at.is_some() && act.line_is_zero() {
            // The commands are zero from here on (the arrival latches): without a lag the cart
            // stays where it is; with one, u_a decays as e^{−s/τ} in both channels, so the cart
            // runs out along one arc, of length s_v·v_a·τ(1 − e^{−Δ/τ}) over the Δ left.
            if act.tau > 0.0 {
                let left = setup.duration - (k as f64 * h).min(setup.duration);
                let (decay, _) = lag_factors(act.tau, left);
                let u = Command {
                    v: act.s_v * act.lagged.v,
                    omega: act.s_omega * act.lagged.omega,
                };
                q = q.advance(u, act.tau * (1.0 - decay));
            }
            break;
        }
    }
    if index >= 2 {
        close_leg(index, leg_dev, leg_v, leg_alpha0, &mut ratio);
    }
    out.eq27_ratio = ratio;
    if setup.n > 1 {
        out.in_order = all_reached && index == setup.n;
    }
    (start, q, out)
}

/// The statistics of a run before the final errors.
struct RunOutcome {
    arrival_time: Option<f64>,
    max_deviation: Option<f64>,
    eq27_ratio: Option<f64>,
    max_abs_v: f64,
    max_abs_omega: f64,
    in_order: bool,
}

/// A [`Plan`] prepared for a sweep: its path moved to the local frame of the simulator
/// ([`crate::sim::local_frame`], proofs/coordinates.md §3), the nominal arcs, the gains and configuration.
#[derive(Debug, Clone)]
pub struct Study {
    origin: (f64, f64),
    gains: Gains<f64>,
    config: Config<f64>,
    start: Pose<f64>,
    /// p_1..p_{n−1} in the local frame (empty for the point law).
    waypoints: Vec<Waypoint<f64>>,
    goal: Pose<f64>,
    duration: f64,
    legs: Vec<LegArc>,
    eps_prev: Vec<f64>,
    spread: StartSpread,
    arrival_sigmas: f64,
    /// The scenario's actuator limits (proofs/limits.md), none without `[limits]`.
    limits: Limits<f64>,
}

impl Study {
    /// The study of `plan` with the initial-pose distribution and the arrival rule of `sweep`.
    #[must_use]
    pub fn new(plan: &Plan<'_>, sweep: &Sweep) -> Self {
        // The simulator's own frame (`sim::local_frame`, anchored at p_1, or at the target of a
        // point scenario), so that a sweep far from the origin runs as `simulate` does.
        let first = plan.waypoints.first().map_or(plan.goal, |w| w.pose);
        let inputs = plan
            .waypoints
            .iter()
            .map(|w| w.pose)
            .chain([plan.goal, plan.start]);
        let origin = local_frame(&first, inputs);
        let local = |p: &Pose<f64>| Pose::new(p.x - origin.0, p.y - origin.1, p.theta);
        let waypoints: Vec<Waypoint<f64>> = plan
            .waypoints
            .iter()
            .map(|w| Waypoint {
                pose: local(&w.pose),
                ..*w
            })
            .collect();
        let goal = local(&plan.goal);
        let mut poses: Vec<Pose<f64>> = waypoints.iter().map(|w| w.pose).collect();
        poses.push(goal);
        let legs: Vec<LegArc> = if waypoints.is_empty() {
            Vec::new()
        } else {
            poses
                .windows(2)
                .map(|w| LegArc::new(&w[0], &w[1]))
                .collect()
        };
        let eps_prev = waypoints.iter().map(|w| w.eps).collect();
        Self {
            origin,
            gains: plan.gains,
            config: plan.config,
            start: local(&plan.start),
            waypoints,
            goal,
            duration: plan.duration,
            legs,
            eps_prev,
            spread: sweep.start,
            arrival_sigmas: sweep.arrival_sigmas,
            limits: plan.limits,
        }
    }

    /// The configuration of a cell: the file's, with the arrival tolerances raised to
    /// `arrival_sigmas` times the cell's noise (proofs/noise.md §2).
    #[must_use]
    pub fn config(&self, imp: &Imperfections) -> Config<f64> {
        Config {
            arrival_distance: self
                .config
                .arrival_distance
                .max(self.arrival_sigmas * imp.noise_position),
            arrival_heading: self
                .config
                .arrival_heading
                .max(self.arrival_sigmas * imp.noise_heading),
            ..self.config
        }
    }

    /// Runs run `run` of `cell` with the seed `seed`.
    #[must_use]
    pub fn run(&self, cell: &Cell, run: usize, seed: u64) -> RunRecord {
        let config = self.config(&cell.imperfections);
        let setup = RunSetup {
            start: self.start,
            duration: self.duration,
            period: cell.period,
            k: self.gains.k(),
            imperfections: cell.imperfections,
            legs: &self.legs,
            eps_prev: &self.eps_prev,
            n: self.waypoints.len() + 1,
        };
        let (start, q, out) = if self.waypoints.is_empty() {
            // The point law a user's loop steps, with the cell's arrival tolerances.
            let ctl = PointLaw::new(self.gains, self.goal)
                .with_arrival(config.arrival_distance, config.arrival_heading)
                .unwrap_or_else(|_| PointLaw::new(self.gains, self.goal))
                .with_limits(self.limits)
                .controller();
            simulate_with(ctl, &setup, seed, &self.spread)
        } else {
            // Validated by the scenario: the translation is exact, so both succeed.
            let seq = Path::new(&self.waypoints, self.goal, self.gains)
                .ok()
                .and_then(|p| Sequencer::new(p, config).ok())
                .map(|s| s.with_limits(self.limits));
            match seq {
                Some(seq) => simulate_with(seq, &setup, seed, &self.spread),
                None => unreachable_run(&setup),
            }
        };
        RunRecord {
            cell: cell.index,
            run,
            seed,
            start: Pose::new(
                start.x + self.origin.0,
                start.y + self.origin.1,
                start.theta,
            ),
            arrival_time: out.arrival_time,
            final_distance: (q.x - self.goal.x).hypot(q.y - self.goal.y),
            final_heading_error: wrap_angle(q.theta - self.goal.theta).abs(),
            max_deviation: out.max_deviation,
            eq27_ratio: out.eq27_ratio,
            max_abs_v: out.max_abs_v,
            max_abs_omega: out.max_abs_omega,
            in_order: out.in_order,
        }
    }
}

/// A run that could not be set up (not reached for a validated scenario): never arrives.
fn unreachable_run(setup: &RunSetup<'_>) -> (Pose<f64>, Pose<f64>, RunOutcome) {
    (
        setup.start,
        setup.start,
        RunOutcome {
            arrival_time: None,
            max_deviation: None,
            eq27_ratio: None,
            max_abs_v: 0.0,
            max_abs_omega: 0.0,
            in_order: false,
        },
    )
}

/// Runs one cell's run as [`Study::run`] does, with the seed of (master, cell, run). A
/// convenience for tests and benches.
#[must_use]
pub fn simulate(study: &Study, cell: &Cell, master: u64, run: usize) -> RunRecord {
    study.run(cell, run, run_seed(master, cell.index, run))
}

/// A shard K/N of a sweep: the runs whose global index j = cell·runs + run has j mod N = K − 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K, 1-based.
    pub k: usize,
    /// N ≥ 1.
    pub n: usize,
}

impl Shard {
    /// Whether the global run index `j` belongs to this shard.
    #[must_use]
    pub fn contains(&self, j: usize) -> bool {
        j % self.n == self.k - 1
    }
}

/// The first global run index of `shard` (all runs if `None`) and the stride between its runs.
fn first_and_stride(shard: Option<Shard>) -> (usize, usize) {
    shard.map_or((0, 1), |s| (s.k - 1, s.n))
}

/// How many of `total` runs `shard` (all if `None`) holds.
#[must_use]
pub fn shard_len(total: usize, shard: Option<Shard>) -> usize {
    let (first, stride) = first_and_stride(shard);
    total.saturating_sub(first).div_ceil(stride)
}

/// Runs every run of `cells` (of this shard, if any), in parallel on the current rayon pool, and
/// returns the records in the order (cell, run), whatever the number of threads. `tick` is called
/// once per finished run (for a progress bar).
#[must_use]
pub fn run_sweep(
    study: &Study,
    cells: &[Cell],
    runs: usize,
    master: u64,
    shard: Option<Shard>,
    tick: &(dyn Fn() + Sync),
) -> Vec<RunRecord> {
    let total = cells.len() * runs;
    let (first, stride) = first_and_stride(shard);
    (0..shard_len(total, shard))
        .into_par_iter()
        .map(|m| {
            let j = first + m * stride;
            let rec = simulate(study, &cells[j / runs], master, j % runs);
            tick();
            rec
        })
        .collect()
}
