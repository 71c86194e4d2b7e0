//! The schema of a sweep over plant imperfections (proofs/robustness.md): its axes, the spread of
//! its start poses and its limits. A scenario file's `[robustness]` table is read into a
//! [`Sweep`] by [`crate::scenario`], and [`crate::robustness`] runs it.

/// The most cells a `[robustness]` sweep may have (the product of its axes' lengths).
pub const MAX_CELLS: usize = 100_000;

/// The most runs per cell of a `[robustness]` sweep.
pub const MAX_RUNS_PER_CELL: usize = 10_000_000;

/// The most runs a `[robustness]` sweep may have in all (cells × runs per cell): a million-run
/// study is a thousandth of it; each run's record is about 250 bytes of runs.csv.
pub const MAX_RUNS: usize = 1_000_000_000;

/// The longest command latency of a `[robustness]` sweep \[samples\].
pub const MAX_LATENCY: usize = 64;

/// The most values a range `{ from, to, steps }` of a `[robustness]` axis may give.
pub const MAX_RANGE_STEPS: usize = 1_000;

/// An axis of a `[robustness]` sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The sampling period h \[s\].
    Period,
    /// The measurement noise (σ_p \[m\], σ_θ \[rad\]), one axis of pairs.
    Noise,
    /// The command latency d \[samples\].
    Latency,
    /// The speed factor s_v of the actuators.
    SV,
    /// The turn-rate factor s_ω of the actuators.
    SOmega,
    /// The time constant τ_a of the first-order actuator lag \[s\].
    TauA,
}

impl Axis {
    /// Every axis, in the order of the cell index (the last varies fastest).
    pub const ALL: [Axis; 6] = [
        Axis::Period,
        Axis::Noise,
        Axis::Latency,
        Axis::SV,
        Axis::SOmega,
        Axis::TauA,
    ];

    /// Its key in the `[robustness]` table.
    #[must_use]
    pub fn key(self) -> &'static str {
        match self {
            Axis::Period => "period",
            Axis::Noise => "noise",
            Axis::Latency => "latency",
            Axis::SV => "s_v",
            Axis::SOmega => "s_omega",
            Axis::TauA => "tau_a",
        }
    }

    /// The axis whose `[robustness]` key is `key`.
    #[must_use]
    pub fn from_key(key: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.key() == key)
    }
}

/// The distribution of the initial pose about the file's start (proofs/robustness.md §1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartSpread {
    /// Every run starts at the file's start pose.
    Fixed,
    /// Uniform in the box start ± `half` (x \[m\], y \[m\], θ \[rad\]), each half-width ≥ 0.
    Box {
        /// Half-widths in x, y, θ.
        half: [f64; 3],
    },
    /// Independent Gaussians about the start with standard deviations `sigma` (x, y, θ), ≥ 0.
    Gaussian {
        /// Standard deviations in x, y, θ.
        sigma: [f64; 3],
    },
}

/// A validated `[robustness]` sweep: a list of values per axis, the runs per cell and the master
/// seed (proofs/robustness.md). The cells are the Cartesian product of the axes in the order of
/// [`Axis::ALL`].
///
/// ```toml
/// [robustness]
/// runs = 200                        # per cell, >= 1
/// seed = 1                          # master seed, an integer >= 0
/// period = [0.001, 0.01, 0.1]       # h [s]; or { from = 0.001, to = 0.1, steps = 3, scale = "log" }
/// noise = [[0.0, 0.0], [0.001, 0.001]]  # pairs [sigma_position m, sigma_heading rad]
/// latency = { from = 0, to = 2 }    # d [samples], or a list of integers
/// s_v = [0.9, 1.0, 1.1]             # actuator speed factor, > 0
/// s_omega = [0.9, 1.0, 1.1]         # actuator turn-rate factor, > 0
/// tau_a = [0.0]                     # actuator lag time constant [s], >= 0 (0: none)
/// arrival_sigmas = 5.0              # arrival tolerances at least this many sigma, >= 0
/// heatmap = ["period", "noise"]     # the two axes of the success-rate map
/// start = { distribution = "box", spread = [0.01, 0.01, 0.05] }  # or "gaussian"
/// ```
///
/// Every key but `runs` is optional: an axis defaults to the one value of the scenario (its
/// sampling step, its `[simulation].noise`, no latency, factors 1, no lag), `seed` to 0,
/// `arrival_sigmas` to 5 (proofs/noise.md §2), `heatmap` to the first two axes with more than one
/// value, `start` to the file's start pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// Runs per cell, ≥ 1.
    pub runs: usize,
    /// The master seed.
    pub seed: u64,
    /// Sampling periods h \[s\], each > 0 with γh < 2 and kh < 2.
    pub period: Vec<f64>,
    /// Noise pairs (σ_p \[m\], σ_θ \[rad\]), each ≥ 0.
    pub noise: Vec<[f64; 2]>,
    /// Latencies d \[samples\], each ≤ [`MAX_LATENCY`].
    pub latency: Vec<usize>,
    /// Speed factors s_v, each > 0.
    pub s_v: Vec<f64>,
    /// Turn-rate factors s_ω, each > 0.
    pub s_omega: Vec<f64>,
    /// Actuator time constants τ_a \[s\], each ≥ 0.
    pub tau_a: Vec<f64>,
    /// The arrival tolerances of a cell are at least this many σ of its noise, ≥ 0.
    pub arrival_sigmas: f64,
    /// The distribution of the initial pose.
    pub start: StartSpread,
    /// The two axes of the success-rate map.
    pub heatmap: [Axis; 2],
}

impl Sweep {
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

    /// The number of cells: the product of the axes' lengths.
    #[must_use]
    pub fn cells(&self) -> usize {
        Axis::ALL.iter().map(|&a| self.len(a)).product()
    }
}
