//! The three files of a sweep from its sorted records: `runs.csv`, `cells.json` and
//! `robustness.svg`, the bytes `sordalen robustness` (and `robustness merge`) writes and the
//! Python package returns (proofs/robustness.md §2, §5).

use super::figure::{self, FigureError};
use super::{Header, Report, RunRecord, Shard, runs_csv};

/// The three files of a sweep, as text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Files {
    /// `runs.csv`: one line per run ([`runs_csv`]).
    pub runs_csv: String,
    /// `cells.json`: the header and the statistics of each cell ([`Report`]), pretty-printed, with
    /// a final newline.
    pub cells_json: String,
    /// `robustness.svg`: the heat maps ([`figure::svg`]).
    pub svg: String,
}

/// Why the files of a sweep could not be formed.
#[derive(Debug, thiserror::Error)]
pub enum FilesError {
    /// The report did not serialise.
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    /// The figure could not be drawn.
    #[error("{0}")]
    Figure(#[from] FigureError),
}

/// The files of the sweep `header` over its sorted `records` (of `shard`, or of the whole sweep).
pub fn files(
    header: &Header,
    shard: Option<Shard>,
    records: &[RunRecord],
) -> Result<Files, FilesError> {
    let report = Report::new(header.clone(), shard, records);
    let cells_json = serde_json::to_string_pretty(&report)? + "\n";
    let svg = figure::svg(&report)?;
    Ok(Files {
        runs_csv: runs_csv(&header.axes.cells(), records),
        cells_json,
        svg,
    })
}
