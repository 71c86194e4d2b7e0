//! Monte Carlo over what a real robot gets wrong (feature `robustness`): a sweep of sampling
//! periods and plant imperfections, each cell run many times from seeded draws, with the
//! statistics a robot engineer asks for (proofs/robustness.md).
//!
//! The plant of a run ([`Imperfections`], each off by default):
//! - pose-measurement noise, the model of [`crate::sim::Noise`] with the run seed: ChaCha8,
//!   independent Gaussians on x, y and θ at every sample, drawn in that order;
//! - a command latency of d samples: the command computed at sample k is applied from sample
//!   k + d (zero before the first);
//! - a first-order actuator lag τ_a: u̇_a = (u_c − u_a)/τ_a, u_a(0) = 0, solved exactly for the
//!   held u_c; between samples the cart moves on the arc of the mean of u_a over the sample,
//!   which makes θ and the arc length ∫v exact (proofs/robustness.md §1);
//! - a multiplicative actuator mismatch: the cart executes (s_v·v, s_ω·ω) of the lagged command;
//! - an initial-pose distribution about the start ([`StartSpread`]).
//!
//! [`simulate`] is its own lean sampled loop: it records only what the statistics need (a
//! [`RunRecord`]), and stops at arrival once the rest of the run is known in closed form. The run
//! seed is [`run_seed`] of (master seed, cell, run), so a sweep gives the same records on any
//! number of threads and in any shard.

use std::fmt::Write as _;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::circle;
use crate::frame::{Frame, error_frame};
use crate::law::{Gains, PointLaw};
use crate::limits::Limits;
use crate::path::{Path, Waypoint};
use crate::pose::{Command, Pose, wrap_angle};
use crate::scenario::Scenario;
use crate::sequencer::{Config, Phase, Sequencer, SequencerBase};
use crate::sim::local_frame;
use crate::sweep::{Axis, MAX_LATENCY, StartSpread, Sweep};

#[cfg(feature = "plot")]
pub mod figure;

/// The plant imperfections of one cell (proofs/robustness.md §1). [`Default`] is the ideal cart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Imperfections {
    /// Standard deviation of the measured x and y \[m\], ≥ 0.
    pub noise_position: f64,
    /// Standard deviation of the measured θ \[rad\], ≥ 0.
    pub noise_heading: f64,
    /// Command latency d \[samples\], ≤ [`MAX_LATENCY`].
    pub latency: usize,
    /// Speed factor s_v of the actuators, > 0.
    pub s_v: f64,
    /// Turn-rate factor s_ω of the actuators, > 0.
    pub s_omega: f64,
    /// Time constant τ_a of the actuator lag \[s\], ≥ 0 (0: none).
    pub tau_a: f64,
}

impl Default for Imperfections {
    fn default() -> Self {
        Self {
            noise_position: 0.0,
            noise_heading: 0.0,
            latency: 0,
            s_v: 1.0,
            s_omega: 1.0,
            tau_a: 0.0,
        }
    }
}

/// One cell of a sweep: a sampling period and the imperfections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Its index, 0-based, in the order of [`Axis::ALL`] (the last axis varies fastest).
    pub index: usize,
    /// The index of its value on each axis of [`Axis::ALL`].
    pub coords: [usize; 6],
    /// The sampling period h \[s\].
    pub period: f64,
    /// The plant imperfections.
    pub imperfections: Imperfections,
}

/// The values of every axis of a sweep, as `cells.json` stores them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Axes {
    /// Sampling periods h \[s\].
    pub period: Vec<f64>,
    /// Noise pairs [σ_p \[m\], σ_θ \[rad\]].
    pub noise: Vec<[f64; 2]>,
    /// Latencies d \[samples\].
    pub latency: Vec<usize>,
    /// Speed factors s_v.
    pub s_v: Vec<f64>,
    /// Turn-rate factors s_ω.
    pub s_omega: Vec<f64>,
    /// Lag time constants τ_a \[s\].
    pub tau_a: Vec<f64>,
}

impl Axes {
    /// The axes of a sweep.
    #[must_use]
    pub fn of(sweep: &Sweep) -> Self {
        Self {
            period: sweep.period.clone(),
            noise: sweep.noise.clone(),
            latency: sweep.latency.clone(),
            s_v: sweep.s_v.clone(),
            s_omega: sweep.s_omega.clone(),
            tau_a: sweep.tau_a.clone(),
        }
    }

    /// The length of an axis.
    #[must_use]
    pub fn len(&self, axis: Axis) -> usize {
        match axis {
            Axis::Period => self.period.len(),
            Axis::Noise => self.noise.len(),
            Axis::Latency => self.latency.len(),
            Axis::SV => self.s_v.len(),
            Axis::SOmega => self.s_omega.len(),
            Axis::TauA => self.tau_a.len(),
        }
    }

    /// The value `j` of an axis, as a label for tables and figures.
    #[must_use]
    pub fn label(&self, axis: Axis, j: usize) -> String {
        match axis {
            Axis::Period => format!("{} ms", trim(self.period[j] * 1e3)),
            Axis::Noise => {
                let [p, h] = self.noise[j];
                format!("{} mm/{} mrad", trim(p * 1e3), trim(h * 1e3))
            }
            Axis::Latency => format!("{}", self.latency[j]),
            Axis::SV => trim(self.s_v[j]),
            Axis::SOmega => trim(self.s_omega[j]),
            Axis::TauA => format!("{} ms", trim(self.tau_a[j] * 1e3)),
        }
    }

    /// Every cell, in index order: the Cartesian product of the axes in the order of
    /// [`Axis::ALL`], the last varying fastest.
    #[must_use]
    pub fn cells(&self) -> Vec<Cell> {
        let lens: Vec<usize> = Axis::ALL.iter().map(|&a| self.len(a)).collect();
        let total: usize = lens.iter().product();
        (0..total)
            .map(|index| {
                let mut coords = [0; 6];
                let mut rest = index;
                for a in (0..6).rev() {
                    coords[a] = rest % lens[a];
                    rest /= lens[a];
                }
                let [p, n, d, sv, so, ta] = coords;
                Cell {
                    index,
                    coords,
                    period: self.period[p],
                    imperfections: Imperfections {
                        noise_position: self.noise[n][0],
                        noise_heading: self.noise[n][1],
                        latency: self.latency[d],
                        s_v: self.s_v[sv],
                        s_omega: self.s_omega[so],
                        tau_a: self.tau_a[ta],
                    },
                }
            })
            .collect()
    }
}

/// A number in its shortest form without a trailing `.0`.
fn trim(x: f64) -> String {
    let s = format!("{:.6}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_owned()
}

/// The position of an axis in [`Axis::ALL`].
#[must_use]
pub fn axis_position(axis: Axis) -> usize {
    Axis::ALL.iter().position(|&a| a == axis).unwrap_or(0)
}

/// SplitMix64's output function applied to `z` + the golden-ratio increment: a bijection of u64
/// whose outputs pass BigCrush for consecutive inputs.
#[must_use]
pub const fn mix64(z: u64) -> u64 {
    let mut z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of run `run` of cell `cell` under the master seed `master`: a pure function,
/// mix64(mix64(mix64(master) ⊕ cell) ⊕ run) (proofs/robustness.md §2).
#[must_use]
pub const fn run_seed(master: u64, cell: usize, run: usize) -> u64 {
    mix64(mix64(mix64(master) ^ cell as u64) ^ run as u64)
}

/// What one run records (one line of `runs.csv`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunRecord {
    /// The cell index.
    pub cell: usize,
    /// The run index within the cell, 0-based.
    pub run: usize,
    /// The run seed, [`run_seed`].
    pub seed: u64,
    /// The drawn start pose.
    pub start: Pose<f64>,
    /// The first sample at which the controller reported `Arrived` \[s\].
    pub arrival_time: Option<f64>,
    /// |p − p_n| of the true pose at the end of the run \[m\].
    pub final_distance: f64,
    /// |θ − θ_n| of the true pose at the end of the run, wrapped \[rad\].
    pub final_heading_error: f64,
    /// The largest distance of the true pose at a sample from the nominal path (the arcs of legs
    /// 2..n, from the first switch until arrival) \[m\]; `None` for the point law or a run that
    /// never switched.
    pub max_deviation: Option<f64>,
    /// The largest, over the legs driven, of the leg's deviation over the corrected bound of
    /// eq. (27), V|α(0)|/k + ε_{i−1} (proofs/ERRATA.md §E5); `None` where there is no leg.
    pub eq27_ratio: Option<f64>,
    /// max |v| commanded \[m/s\].
    pub max_abs_v: f64,
    /// max |ω| commanded \[rad/s\].
    pub max_abs_omega: f64,
    /// Every intermediate waypoint reached in order with |a| ≤ ε_i (no switch by crossing), and
    /// the last leg begun; `true` for the point law.
    pub in_order: bool,
}

impl RunRecord {
    /// Whether the run arrived.
    #[must_use]
    pub fn arrived(&self) -> bool {
        self.arrival_time.is_some()
    }
}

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

/// The controller of a run: the sequencer, or the point law with its stop-and-align arrival
/// (the rule of `sim::run_point`).
trait Controller {
    /// The command for the measured pose at `t`: (command, I, arrived, switched, reached).
    fn sample(&mut self, t: f64, measured: &Pose<f64>) -> (Command<f64>, usize, bool, bool, bool);
}

impl<S: AsRef<[Waypoint<f64>]>> Controller for SequencerBase<S, f64> {
    fn sample(&mut self, t: f64, measured: &Pose<f64>) -> (Command<f64>, usize, bool, bool, bool) {
        let s = self.step(t, measured);
        (
            s.command,
            s.index,
            s.phase == Phase::Arrived,
            s.switch.is_some(),
            s.switch == Some(crate::sequencer::Switch::Reached),
        )
    }
}

/// The point law with stop-and-align: within the arrival distance it aligns (v = 0,
/// ω = −kθ_e), within the arrival heading it arrives and commands zero, both latched.
struct PointController {
    law: PointLaw<f64>,
    aligning: bool,
    arrived: bool,
    /// The last command applied after the law's limits, and the time of its sample.
    applied: Command<f64>,
    t_last: f64,
}

impl Controller for PointController {
    fn sample(&mut self, t: f64, q: &Pose<f64>) -> (Command<f64>, usize, bool, bool, bool) {
        let (u, i, arrived, switched, reached) = self.unlimited(q);
        if self.law.limits().is_none() {
            return (u, i, arrived, switched, reached);
        }
        let limited = self.law.limits().apply(u, self.applied, t - self.t_last);
        self.t_last = t;
        if limited.command.v.is_finite() && limited.command.omega.is_finite() {
            self.applied = limited.command;
        }
        (limited.command, i, arrived, switched, reached)
    }
}

impl PointController {
    /// The command of the law before its limits.
    fn unlimited(&mut self, q: &Pose<f64>) -> (Command<f64>, usize, bool, bool, bool) {
        if !self.arrived {
            let q_e = error_frame(q, self.law.reference());
            if !self.aligning && q_e.x_e.hypot(q_e.y_e) <= self.law.arrival_distance() {
                self.aligning = true;
            }
            if self.aligning && q_e.theta_e.abs() <= self.law.arrival_heading() {
                self.arrived = true;
            }
            if !self.arrived {
                let u = if self.aligning {
                    Command {
                        v: 0.0,
                        omega: -self.law.heading_gain(q_e.theta_e) * q_e.theta_e,
                    }
                } else {
                    self.law.shaped_raw_command(q)
                };
                return (u, 1, false, false, false);
            }
        }
        (Command::default(), 1, true, false, false)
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

/// The start of a run, drawn from its own ChaCha8 stream, seeded with mix64 of the run seed; the
/// noise of every sample (x, y, θ) comes from the stream seeded with the run seed itself, which is
/// the simulator's `Noise` with that seed.
fn draw_start(rng: &mut ChaCha8Rng, start: &Pose<f64>, spread: &StartSpread) -> Pose<f64> {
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
struct Actuators {
    line: [Command<f64>; MAX_LATENCY + 1],
    /// The slot the next command goes to.
    head: usize,
    latency: usize,
    /// The lag state u_a (before the factors s_v, s_ω).
    lagged: Command<f64>,
    tau: f64,
    s_v: f64,
    s_omega: f64,
    /// e^{−h/τ} and the mean factor (τ/h)(1 − e^{−h/τ}) for the full period h.
    decay: f64,
    mean: f64,
    period: f64,
}

impl Actuators {
    fn new(imp: &Imperfections, period: f64) -> Self {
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
    fn apply(&mut self, u: Command<f64>, dt: f64) -> Command<f64> {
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
    fn line_is_zero(&self) -> bool {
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

/// The largest |x| of `a` and `b` (NaN-propagating, so a non-finite command shows).
fn max_abs(a: f64, b: f64) -> f64 {
    if b.is_nan() || b.abs() > a {
        b.abs()
    } else {
        a
    }
}

/// The lean sampled loop of one run (proofs/robustness.md §1, §4).
fn simulate_with<C: Controller>(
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
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noisy = imp.noise_position > 0.0 || imp.noise_heading > 0.0;
    let noise_p = Normal::new(0.0, imp.noise_position).ok();
    let noise_h = Normal::new(0.0, imp.noise_heading).ok();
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
            let measured = match (noisy, &noise_p, &noise_h) {
                (true, Some(np), Some(nh)) => Pose::new(
                    q.x + np.sample(&mut rng),
                    q.y + np.sample(&mut rng),
                    wrap_angle(q.theta + nh.sample(&mut rng)),
                ),
                _ => q,
            };
            let (u, i, arrived, switched, reached) = ctl.sample(t, &measured);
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

/// A scenario prepared for a sweep: its path moved to the local frame of the simulator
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
    /// The study of `scenario` with the initial-pose distribution and the arrival rule of
    /// `sweep`.
    #[must_use]
    pub fn new(scenario: &Scenario, sweep: &Sweep) -> Self {
        // The simulator's own frame (`sim::local_frame`, anchored at p_1, or at the target of a
        // point scenario), so that a sweep far from the origin runs as `simulate` does.
        let first = scenario.poses()[0];
        let inputs = scenario
            .waypoints()
            .iter()
            .map(|w| w.pose)
            .chain([scenario.goal(), scenario.start()]);
        let origin = local_frame(&first, inputs);
        let local = |p: &Pose<f64>| Pose::new(p.x - origin.0, p.y - origin.1, p.theta);
        let waypoints: Vec<Waypoint<f64>> = scenario
            .waypoints()
            .iter()
            .map(|w| Waypoint {
                pose: local(&w.pose),
                ..*w
            })
            .collect();
        let goal = local(&scenario.goal());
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
            gains: scenario.gains(),
            config: scenario.config(),
            start: local(&scenario.start()),
            waypoints,
            goal,
            duration: scenario.settings().duration,
            legs,
            eps_prev,
            spread: sweep.start,
            arrival_sigmas: sweep.arrival_sigmas,
            limits: scenario.limits(),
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
            let law = PointLaw::new(self.gains, self.goal)
                .with_arrival(config.arrival_distance, config.arrival_heading)
                .unwrap_or_else(|_| PointLaw::new(self.gains, self.goal))
                .with_limits(self.limits);
            let ctl = PointController {
                law,
                aligning: false,
                arrived: false,
                applied: Command::default(),
                t_last: 0.0,
            };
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

// ---------------------------------------------------------------------------------------------
// Statistics.

/// Nearest-rank percentiles of a sample: the smallest value with at least p % of the sample at or
/// below it (no interpolation, so a merged report reproduces them exactly).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// The median.
    pub p50: f64,
    /// The 90th percentile.
    pub p90: f64,
    /// The 99th percentile.
    pub p99: f64,
    /// The largest value.
    pub max: f64,
}

impl Percentiles {
    /// The percentiles of `values` (NaN sorts last), `None` if empty.
    #[must_use]
    pub fn of(mut values: Vec<f64>) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        values.sort_by(f64::total_cmp);
        let n = values.len();
        let rank = |p: usize| values[(p * n).div_ceil(100).max(1) - 1];
        Some(Self {
            p50: rank(50),
            p90: rank(90),
            p99: rank(99),
            max: values[n - 1],
        })
    }
}

/// The statistics of one cell (one entry of `cells.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellStats {
    /// The cell index.
    pub index: usize,
    /// h \[s\].
    pub period: f64,
    /// σ_p \[m\].
    pub sigma_position: f64,
    /// σ_θ \[rad\].
    pub sigma_heading: f64,
    /// d \[samples\].
    pub latency: usize,
    /// s_v.
    pub s_v: f64,
    /// s_ω.
    pub s_omega: f64,
    /// τ_a \[s\].
    pub tau_a: f64,
    /// Runs recorded.
    pub runs: usize,
    /// Runs that arrived.
    pub arrived: usize,
    /// arrived / runs (0 for no runs).
    pub success_rate: f64,
    /// Runs with every waypoint reached in order.
    pub in_order: usize,
    /// Of the final distance \[m\].
    pub final_distance: Option<Percentiles>,
    /// Of the final heading error \[rad\].
    pub final_heading_error: Option<Percentiles>,
    /// Of the arrival time, over the runs that arrived \[s\].
    pub arrival_time: Option<Percentiles>,
    /// Of the largest deviation from the nominal path \[m\].
    pub max_deviation: Option<Percentiles>,
    /// Of the deviation over the corrected eq. (27) bound.
    pub eq27_ratio: Option<Percentiles>,
    /// Of max |v| \[m/s\].
    pub max_abs_v: Option<Percentiles>,
    /// Of max |ω| \[rad/s\].
    pub max_abs_omega: Option<Percentiles>,
}

impl CellStats {
    /// The statistics of `cell` over `records` (those of this cell).
    #[must_use]
    pub fn of(cell: &Cell, records: &[&RunRecord]) -> Self {
        let field = |f: &dyn Fn(&RunRecord) -> Option<f64>| {
            Percentiles::of(records.iter().filter_map(|r| f(r)).collect())
        };
        let runs = records.len();
        let arrived = records.iter().filter(|r| r.arrived()).count();
        let imp = &cell.imperfections;
        Self {
            index: cell.index,
            period: cell.period,
            sigma_position: imp.noise_position,
            sigma_heading: imp.noise_heading,
            latency: imp.latency,
            s_v: imp.s_v,
            s_omega: imp.s_omega,
            tau_a: imp.tau_a,
            runs,
            arrived,
            success_rate: if runs == 0 {
                0.0
            } else {
                arrived as f64 / runs as f64
            },
            in_order: records.iter().filter(|r| r.in_order).count(),
            final_distance: field(&|r| Some(r.final_distance)),
            final_heading_error: field(&|r| Some(r.final_heading_error)),
            arrival_time: field(&|r| r.arrival_time),
            max_deviation: field(&|r| r.max_deviation),
            eq27_ratio: field(&|r| r.eq27_ratio),
            max_abs_v: field(&|r| Some(r.max_abs_v)),
            max_abs_omega: field(&|r| Some(r.max_abs_omega)),
        }
    }
}

/// The sampling bound h_max = 1/(2 max(γ(1 + π²/4), k)) of proofs/convergence.md §5 \[s\].
#[must_use]
pub fn h_max(gains: &Gains<f64>) -> f64 {
    let c2 = 1.0 + core::f64::consts::PI * core::f64::consts::PI / 4.0;
    1.0 / (2.0 * (gains.gamma() * c2).max(gains.k()))
}

/// The largest period at which the linear loops of the alignment and the final approach,
/// x_{j+1} = x_j − g·h·x_{j−d}, are stable with a latency of d samples: gh < 2 sin(π/(2(2d + 1)))
/// (proofs/robustness.md §6), for the larger of the gains `g` (γ and k times their factors).
#[must_use]
pub fn delay_margin(g: f64, d: usize) -> f64 {
    2.0 * (core::f64::consts::PI / (2.0 * (2 * d + 1) as f64)).sin() / g
}

/// What `cells.json` says about the sweep besides its cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// The scenario's file name.
    pub scenario: String,
    /// `point` or `path`.
    pub kind: String,
    /// γ \[1/s\].
    pub gamma: f64,
    /// k \[1/s\].
    pub k: f64,
    /// The simulated time of each run \[s\].
    pub duration: f64,
    /// h_max of proofs/convergence.md §5 \[s\].
    pub h_max: f64,
    /// The master seed.
    pub seed: u64,
    /// Runs per cell.
    pub runs_per_cell: usize,
    /// The two axes of the success-rate map, by key.
    pub heatmap: [String; 2],
    /// Every axis's values.
    pub axes: Axes,
}

impl Header {
    /// The header of a sweep of `scenario` named `name`.
    #[must_use]
    pub fn new(name: &str, scenario: &Scenario, sweep: &Sweep) -> Self {
        Self {
            scenario: name.to_owned(),
            kind: if scenario.is_point() { "point" } else { "path" }.to_owned(),
            gamma: scenario.gains().gamma(),
            k: scenario.gains().k(),
            duration: scenario.settings().duration,
            h_max: h_max(&scenario.gains()),
            seed: sweep.seed,
            runs_per_cell: sweep.runs,
            heatmap: sweep.heatmap.map(|a| a.key().to_owned()),
            axes: Axes::of(sweep),
        }
    }

    /// The two heat-map axes.
    #[must_use]
    pub fn heatmap_axes(&self) -> [Axis; 2] {
        self.heatmap.clone().map(|k| {
            Axis::ALL
                .into_iter()
                .find(|a| a.key() == k)
                .unwrap_or(Axis::Period)
        })
    }
}

/// The contents of `cells.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// The sweep.
    #[serde(flatten)]
    pub header: Header,
    /// The shard these cells' statistics cover, `None` for the whole sweep.
    pub shard: Option<Shard>,
    /// Per cell.
    pub cells: Vec<CellStats>,
}

impl Report {
    /// The report of `records` (sorted by cell and run).
    #[must_use]
    pub fn new(header: Header, shard: Option<Shard>, records: &[RunRecord]) -> Self {
        let cells = header.axes.cells();
        let mut by_cell: Vec<Vec<&RunRecord>> = vec![Vec::new(); cells.len()];
        for r in records {
            if let Some(v) = by_cell.get_mut(r.cell) {
                v.push(r);
            }
        }
        let stats = cells
            .iter()
            .zip(&by_cell)
            .map(|(c, rs)| CellStats::of(c, rs))
            .collect();
        Self {
            header,
            shard,
            cells: stats,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// runs.csv

/// The header line of `runs.csv`.
pub const RUNS_HEADER: &str = "cell,run,seed,period,sigma_position,sigma_heading,latency,s_v,\
s_omega,tau_a,start_x,start_y,start_theta,arrived,arrival_time,final_distance,\
final_heading_error,max_deviation,eq27_ratio,max_abs_v,max_abs_omega,in_order";

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, |x| format!("{x:?}"))
}

/// `runs.csv` of `records` with the parameters of `cells`: numbers in their shortest
/// round-trip form, an empty field for a value that does not apply.
#[must_use]
pub fn runs_csv(cells: &[Cell], records: &[RunRecord]) -> String {
    let mut s = String::with_capacity(200 * (records.len() + 1));
    s.push_str(RUNS_HEADER);
    s.push('\n');
    for r in records {
        let c = &cells[r.cell];
        let i = &c.imperfections;
        let _ = writeln!(
            s,
            "{},{},{},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?},{},{},{:?},{:?},{},{},{:?},{:?},{}",
            r.cell,
            r.run,
            r.seed,
            c.period,
            i.noise_position,
            i.noise_heading,
            i.latency,
            i.s_v,
            i.s_omega,
            i.tau_a,
            r.start.x,
            r.start.y,
            r.start.theta,
            r.arrived(),
            opt(r.arrival_time),
            r.final_distance,
            r.final_heading_error,
            opt(r.max_deviation),
            opt(r.eq27_ratio),
            r.max_abs_v,
            r.max_abs_omega,
            r.in_order,
        );
    }
    s
}

/// Why `runs.csv` could not be read back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The first line is not [`RUNS_HEADER`].
    #[error("line 1: not the header of runs.csv")]
    Header,
    /// A line has a field that does not parse.
    #[error("line {line}: field {field} = {value:?} does not parse")]
    Field {
        /// 1-based line.
        line: usize,
        /// The column's name.
        field: &'static str,
        /// The text.
        value: String,
    },
    /// A line has another number of fields.
    #[error("line {line}: {found} fields, expected 22")]
    Fields {
        /// 1-based line.
        line: usize,
        /// Fields found.
        found: usize,
    },
}

/// Reads `runs.csv` back into records (the inverse of [`runs_csv`], exact: every number was
/// written in its round-trip form).
pub fn parse_runs_csv(text: &str) -> Result<Vec<RunRecord>, CsvError> {
    let mut lines = text.lines();
    if lines.next() != Some(RUNS_HEADER) {
        return Err(CsvError::Header);
    }
    let names: Vec<&'static str> = RUNS_HEADER.split(',').collect();
    lines
        .enumerate()
        .map(|(j, line)| {
            let no = j + 2;
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != names.len() {
                return Err(CsvError::Fields {
                    line: no,
                    found: f.len(),
                });
            }
            let bad = |c: usize| CsvError::Field {
                line: no,
                field: names[c],
                value: f[c].to_owned(),
            };
            let num = |c: usize| f[c].parse::<f64>().map_err(|_| bad(c));
            let int = |c: usize| f[c].parse::<u64>().map_err(|_| bad(c));
            let optn = |c: usize| {
                if f[c].is_empty() {
                    Ok(None)
                } else {
                    num(c).map(Some)
                }
            };
            let boolean = |c: usize| f[c].parse::<bool>().map_err(|_| bad(c));
            let usize_of = |c: usize| int(c).and_then(|x| usize::try_from(x).map_err(|_| bad(c)));
            let arrival_time = optn(14)?;
            if boolean(13)? != arrival_time.is_some() {
                return Err(bad(13));
            }
            Ok(RunRecord {
                cell: usize_of(0)?,
                run: usize_of(1)?,
                seed: int(2)?,
                start: Pose::new(num(10)?, num(11)?, num(12)?),
                arrival_time,
                final_distance: num(15)?,
                final_heading_error: num(16)?,
                max_deviation: optn(17)?,
                eq27_ratio: optn(18)?,
                max_abs_v: num(19)?,
                max_abs_omega: num(20)?,
                in_order: boolean(21)?,
            })
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// The table.

/// The table the command prints: per pair of values of the two heat-map axes, the runs, the
/// success rate, and the median and 99th percentile of the final distance and the arrival time.
#[must_use]
pub fn table(header: &Header, records: &[RunRecord]) -> String {
    let [a, b] = header.heatmap_axes();
    let cells = header.axes.cells();
    let (pa, pb) = (axis_position(a), axis_position(b));
    let (na, nb) = (header.axes.len(a), header.axes.len(b));
    let mut groups: Vec<Vec<&RunRecord>> = vec![Vec::new(); na * nb];
    for r in records {
        if let Some(c) = cells.get(r.cell) {
            groups[c.coords[pa] * nb + c.coords[pb]].push(r);
        }
    }
    let mut s = format!(
        "{:<16} {:<22} {:>7} {:>8} {:>11} {:>11} {:>9} {:>9} {:>11}\n",
        a.key(),
        b.key(),
        "runs",
        "success",
        "final p50 m",
        "final p99 m",
        "T* p50 s",
        "T* p99 s",
        "dev p99 m"
    );
    let show = |p: Option<Percentiles>, f: fn(&Percentiles) -> f64, sci: bool| match p {
        None => "-".to_owned(),
        Some(p) if sci => format!("{:.2e}", f(&p)),
        Some(p) => format!("{:.2}", f(&p)),
    };
    for i in 0..na {
        for j in 0..nb {
            let g = &groups[i * nb + j];
            let arrived = g.iter().filter(|r| r.arrived()).count();
            let fin = Percentiles::of(g.iter().map(|r| r.final_distance).collect());
            let t = Percentiles::of(g.iter().filter_map(|r| r.arrival_time).collect());
            let dev = Percentiles::of(g.iter().filter_map(|r| r.max_deviation).collect());
            let rate = if g.is_empty() {
                "-".to_owned()
            } else {
                format!("{:.1}%", 100.0 * arrived as f64 / g.len() as f64)
            };
            let _ = writeln!(
                s,
                "{:<16} {:<22} {:>7} {:>8} {:>11} {:>11} {:>9} {:>9} {:>11}",
                header.axes.label(a, i),
                header.axes.label(b, j),
                g.len(),
                rate,
                show(fin, |p| p.p50, true),
                show(fin, |p| p.p99, true),
                show(t, |p| p.p50, false),
                show(t, |p| p.p99, false),
                show(dev, |p| p.p99, true),
            );
        }
    }
    s
}
