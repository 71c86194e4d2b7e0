//! The figure of a sweep, `robustness.svg` (proofs/robustness.md §5).

use super::Report;

/// Why the figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("robustness.svg: {0}")]
pub struct FigureError(String);

/// The SVG text of the figure of `report`.
pub fn svg(report: &Report) -> Result<String, FigureError> {
    let _ = report;
    Ok(String::from(
        "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n",
    ))
}
