//! The merge of the shards of a sweep into the whole sweep, with its checks: one sweep, each
//! shard once, every run once (proofs/robustness.md §2). `sordalen robustness merge` and the
//! Python package's `merge` both call it.

use core::fmt;

use serde::Deserialize;

use super::{Header, RunRecord, Shard};

/// One shard's outputs as a merge reads them back: the header and shard of its `cells.json`, and
/// the records of its `runs.csv` ([`parse_runs_csv`](super::parse_runs_csv)).
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The sweep it belongs to.
    pub header: Header,
    /// Its shard, None for a whole sweep.
    pub shard: Option<Shard>,
    /// Its runs.
    pub records: Vec<RunRecord>,
}

/// What a merge needs of `cells.json`: the sweep and the shard, not the statistics.
#[derive(Deserialize)]
struct ShardHeader {
    #[serde(flatten)]
    header: Header,
    shard: Option<Shard>,
}

/// The header and the shard of a shard's `cells.json`.
///
/// # Errors
/// The JSON reader's, for text that is not a `cells.json`.
pub fn read_cells_header(cells_json: &str) -> Result<(Header, Option<Shard>), serde_json::Error> {
    let h: ShardHeader = serde_json::from_str(cells_json)?;
    Ok((h.header, h.shard))
}

/// The merged sweep: its header and every run once, in (cell, run) order.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The sweep.
    pub header: Header,
    /// Its records, sorted by (cell, run).
    pub records: Vec<RunRecord>,
}

/// Why parts do not merge into one sweep. Parts are counted from 0 in the order given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MergeError {
    /// No part was given.
    Empty,
    /// Part `index` belongs to another sweep than part 0.
    OtherSweep {
        /// The part.
        index: usize,
    },
    /// Part `index` repeats the shard of an earlier part.
    Repeated {
        /// The part.
        index: usize,
        /// Its shard (None: a whole sweep).
        shard: Option<Shard>,
    },
    /// The parts are not the shards 1/n..n/n of one n (or one whole sweep): a shard is missing.
    Incomplete {
        /// The n of part 0 (1 for a whole sweep).
        n: usize,
    },
    /// The parts' runs are not each run of the sweep once.
    Runs {
        /// The runs the parts hold.
        held: usize,
        /// The runs of the sweep, cells × runs per cell.
        expected: usize,
    },
}

impl MergeError {
    /// The message, with part i named `name(i)` and the parts together called `parts`
    /// (`sordalen robustness merge` names each by its directory, the Python package by
    /// `shards[i]`).
    #[must_use]
    pub fn message(&self, name: impl Fn(usize) -> String, parts: &str) -> String {
        match *self {
            Self::Empty => format!("merge: no {parts} given"),
            Self::OtherSweep { index } => format!(
                "{}: cells.json describes another sweep than {}",
                name(index),
                name(0)
            ),
            Self::Repeated { index, shard } => format!(
                "{}: shard {} given twice",
                name(index),
                shard.map_or_else(|| "(whole)".to_owned(), |s| format!("{}/{}", s.k, s.n))
            ),
            Self::Incomplete { n } => {
                format!("merge: the {parts} are not the shards 1/{n} to {n}/{n} of one sweep")
            }
            Self::Runs { held, expected } => format!(
                "merge: the shards hold {held} runs, not each of the {expected} runs of the sweep once"
            ),
        }
    }
}

impl fmt::Display for MergeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(|i| format!("part {i}"), "parts"))
    }
}

impl std::error::Error for MergeError {}

/// A merge under way: [`add`](Merger::add) each part in turn (each is checked against those
/// before it as it comes), then [`finish`](Merger::finish).
#[derive(Debug, Clone, Default)]
pub struct Merger {
    header: Option<Header>,
    seen: Vec<Option<Shard>>,
    records: Vec<RunRecord>,
}

impl Merger {
    /// A merge of no part yet.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the next part.
    ///
    /// # Errors
    /// [`MergeError::OtherSweep`] for a part of another sweep than the first,
    /// [`MergeError::Repeated`] for a shard given before.
    pub fn add(&mut self, part: Part) -> Result<(), MergeError> {
        let index = self.seen.len();
        if self
            .header
            .as_ref()
            .is_some_and(|first| *first != part.header)
        {
            return Err(MergeError::OtherSweep { index });
        }
        if self.seen.contains(&part.shard) {
            return Err(MergeError::Repeated {
                index,
                shard: part.shard,
            });
        }
        self.header = Some(part.header);
        self.seen.push(part.shard);
        self.records.extend(part.records);
        Ok(())
    }

    /// The merged sweep.
    ///
    /// # Errors
    /// [`MergeError::Empty`] without parts; [`MergeError::Incomplete`] unless the parts are one
    /// whole sweep or the shards 1/n..n/n of one n, each once; [`MergeError::Runs`] unless their
    /// runs are each run of the sweep once.
    pub fn finish(self) -> Result<Merged, MergeError> {
        let Self {
            header,
            seen,
            mut records,
        } = self;
        let Some(header) = header else {
            return Err(MergeError::Empty);
        };
        // Either one whole sweep, or shards 1..N of one N, each once.
        let n = seen.first().copied().flatten().map_or(1, |s| s.n);
        let complete = if n == 1 {
            seen.len() == 1
        } else {
            seen.len() == n && seen.iter().all(|s| s.is_some_and(|s| s.n == n))
        };
        if !complete {
            return Err(MergeError::Incomplete { n });
        }
        records.sort_by_key(|r| (r.cell, r.run));
        let cells = header.axes.cells().len();
        let runs = header.runs_per_cell;
        let whole = records.len() == cells * runs
            && records
                .iter()
                .enumerate()
                .all(|(j, r)| r.cell == j / runs && r.run == j % runs);
        if !whole {
            return Err(MergeError::Runs {
                held: records.len(),
                expected: cells * runs,
            });
        }
        Ok(Merged { header, records })
    }
}

/// Merges `parts`, in order, into the whole sweep ([`Merger`]).
///
/// # Errors
/// The first [`MergeError`] of [`Merger::add`] or [`Merger::finish`].
pub fn merge(parts: impl IntoIterator<Item = Part>) -> Result<Merged, MergeError> {
    let mut merger = Merger::new();
    for part in parts {
        merger.add(part)?;
    }
    merger.finish()
}
