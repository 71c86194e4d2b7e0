//! The statistics of a sweep: nearest-rank percentiles, per cell ([`CellStats`]), the report of
//! `cells.json` ([`Header`], [`Report`]) and the table the command prints ([`table`]).

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

use crate::sweep::{Axis, Sweep};

use super::{Axes, Cell, Plan, RunRecord, Shard, axis_position};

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
    /// The header of a sweep of `plan` from the scenario file named `name`.
    #[must_use]
    pub fn new(name: &str, plan: &Plan<'_>, sweep: &Sweep) -> Self {
        Self {
            scenario: name.to_owned(),
            kind: if plan.is_point() { "point" } else { "path" }.to_owned(),
            gamma: plan.gains.gamma(),
            k: plan.gains.k(),
            duration: plan.duration,
            h_max: plan.gains.h_max(),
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
