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
//! - an initial-pose distribution about the start ([`StartSpread`](crate::sweep::StartSpread)).
//!
//! [`simulate`] is its own lean sampled loop: it records only what the statistics need (a
//! [`RunRecord`]), and stops at arrival once the rest of the run is known in closed form. The run
//! seed is [`run_seed`] of (master seed, cell, run), so a sweep gives the same records on any
//! number of threads and in any shard.
//!
//! The runs drive the controllers through the library's controller trait only
//! ([`Controller`](crate::controller::Controller)): the sequencer, or the point law's
//! [`PointController`](crate::law::PointController), what a user's loop steps. Files: `run` (the
//! study and its lean loop), `plant` (the imperfect actuators and the drawn start), `stats` (the
//! percentiles, the report and the table), `csv` (`runs.csv`), `figure` (its figure), `merge` (the merge of shards).

use serde::{Deserialize, Serialize};

use crate::law::Gains;
use crate::limits::Limits;
use crate::path::Waypoint;
use crate::pose::Pose;
use crate::sequencer::Config;
use crate::sweep::{Axis, Sweep};

mod csv;
#[cfg(feature = "plot")]
pub mod figure;
#[cfg(feature = "plot")]
mod files;
mod merge;
mod plant;
mod run;
mod stats;

pub use csv::{CsvError, RUNS_HEADER, parse_runs_csv, runs_csv};
#[cfg(feature = "plot")]
pub use files::{Files, FilesError, files};
pub use merge::{MergeError, Merged, Merger, Part, merge, read_cells_header};
pub use plant::{delay_margin, lag_factors};
pub use run::{LegArc, Shard, Study, run_sweep, shard_len, simulate};
pub use stats::{CellStats, Header, Percentiles, Report, table};

/// What a sweep runs, as plain inputs (`sordalen robustness` fills it from a scenario file; the
/// module does not read files): the waypoints p_1..p_{n−1} (empty for the point law) and the goal
/// p_n (the point law's reference), the start about which the runs' starts are drawn, the gains,
/// the sequencer's configuration (for the point law, its arrival tolerances), the actuator limits
/// and the simulated time of each run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan<'a> {
    /// p_1..p_{n−1} with their speeds and accuracies; empty for point stabilisation.
    pub waypoints: &'a [Waypoint<f64>],
    /// p_n, the goal (the reference q_r of the point law).
    pub goal: Pose<f64>,
    /// The nominal start.
    pub start: Pose<f64>,
    /// γ and k.
    pub gains: Gains<f64>,
    /// The configuration; each cell raises its arrival tolerances to its noise
    /// ([`Study::config`]).
    pub config: Config<f64>,
    /// The actuator limits (proofs/limits.md), [`Limits::none`] for none.
    pub limits: Limits<f64>,
    /// The simulated time of each run \[s\].
    pub duration: f64,
}

impl Plan<'_> {
    /// Whether it is point stabilisation (no waypoint before the goal).
    #[must_use]
    pub fn is_point(&self) -> bool {
        self.waypoints.is_empty()
    }
}

/// The plant imperfections of one cell (proofs/robustness.md §1). [`Default`] is the ideal cart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Imperfections {
    /// Standard deviation of the measured x and y \[m\], ≥ 0.
    pub noise_position: f64,
    /// Standard deviation of the measured θ \[rad\], ≥ 0.
    pub noise_heading: f64,
    /// Command latency d \[samples\], ≤ [`MAX_LATENCY`](crate::sweep::MAX_LATENCY).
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
