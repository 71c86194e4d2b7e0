//! SVG figures of simulated runs (feature `plot`): the path in the plane ([`path_svg`]) and the
//! commands against time ([`commands_svg`]), drawn with `plotters`' SVG backend. Text is written
//! as SVG `<text>` elements, so no font files are needed.
//!
//! What the figures guarantee is stated in proofs/plot.md: axes labelled with units, one metre the
//! same length on both axes of the path plot, waypoints marked and numbered, long runs thinned by
//! [`downsample`] (which keeps the end points and every switch), and an error or a valid SVG, never
//! a panic, on degenerate input.

mod axes;
mod draw;
mod figures;

use plotters::prelude::RGBColor;

use crate::sim;

pub use draw::downsample;
pub use figures::{commands_svg, commands_svg_with_limits, path_svg, path_svg_with_curve};

/// Why a plot could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Nothing plottable, a value too large to draw, or a failure of the drawing backend.
    #[error("plot: {0}")]
    Draw(String),
}

/// One trajectory to draw in the plane.
pub struct Run<'a> {
    /// Its legend entry.
    pub label: &'a str,
    /// The simulated run.
    pub outcome: &'a sim::Outcome,
}

/// Finite coordinates, times and commands beyond ±`LIMIT` are rejected with
/// [`PlotError::Draw`]: the tick arithmetic of the plot needs headroom in f64.
pub const LIMIT: f64 = 1e12;

/// [`path_svg`] draws at most this many samples per figure, shared between its runs (at least
/// [`MIN_POINTS_PER_RUN`] each), plus the samples around switches that [`downsample`] adds.
pub const MAX_PATH_POINTS: usize = 30_000;

/// Every run of [`path_svg`] keeps at least this many samples.
pub const MIN_POINTS_PER_RUN: usize = 400;

/// [`commands_svg`] splits each signal into this many buckets and keeps the extremes of each.
pub const COMMAND_BUCKETS: usize = 1_500;

/// The document is drawn at `SS` times its displayed size (the `viewBox` is `SS` times `width`
/// and `height`), so that the integer coordinates of the SVG backend resolve a quarter of a
/// displayed pixel. The sizes below are in displayed pixels; [`px`] scales them.
const SS: i32 = 4;
/// Fonts in `plotters` units (the SVG backend writes `font-size = size /`
/// [`SVG_FONT_SCALE`]), displayed size.
const FONT: &str = "sans-serif";
const TITLE_SIZE: f64 = 24.0;
const TICK_SIZE: f64 = 17.0;
const DESC_SIZE: f64 = 19.0;
const LEGEND_SIZE: f64 = 17.0;
const MARK_SIZE: f64 = 17.0;
/// Approximate advance of one character, as a fraction of the SVG font size (sans-serif).
const CHAR_WIDTH: f64 = 0.6;
/// The SVG backend of `plotters` writes a font of size `size` as `font-size = size / 1.24`.
const SVG_FONT_SCALE: f64 = 1.24;

const MARGIN: i32 = 15;
const TITLE_AREA: i32 = 40;
const X_LABEL_AREA: i32 = 55;
const Y_LABEL_AREA: i32 = 80;
/// Pixels per tick label, to choose how many ticks an axis gets.
const TICK_SPACING: i32 = 70;
/// Longest and shortest side of the data in the x–y plotting area [px].
const PLOT_MAX_SIDE: f64 = 720.0;
const PLOT_MIN_SIDE: f64 = 320.0;
/// Free space kept between the data and the frame of the x–y plot [px]: room for the heading
/// arrows and the waypoint labels.
const PLOT_PAD: f64 = 44.0;
/// Heading arrows of waypoints [px].
const ARROW_LEN: f64 = 30.0;
const ARROW_HEAD: f64 = 9.0;
/// Distance of a waypoint's label from its marker [px].
const LABEL_OFFSET: f64 = 17.0;
/// Waypoint marker radius [px] (filled black circle).
const WAYPOINT_RADIUS: i32 = 5;
/// Start marker radius [px] (hollow circle in the run's colour).
const START_RADIUS: i32 = 4;
/// Up to this many runs get their own colour and legend entry.
const MAX_LEGEND_RUNS: usize = 8;
/// Legend labels are cut to this many characters.
const MAX_LABEL_CHARS: usize = 40;
/// Height of the commands figure and width of its data area [px].
const COMMANDS_HEIGHT: i32 = 640;
const COMMANDS_PLOT_WIDTH: i32 = 760;
/// Switch labels closer than this to the previous one are left out [px].
const SWITCH_LABEL_GAP: i32 = 26;

/// Tableau-10 colours for the runs.
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];
const GRID: RGBColor = RGBColor(225, 225, 225);
const FRAME: RGBColor = RGBColor(180, 180, 180);
const SWITCH_GREY: RGBColor = RGBColor(150, 150, 150);
const ARRIVAL_RED: RGBColor = RGBColor(200, 30, 30);
/// The horizontal lines at ±v_max and ±ω_max ([`commands_svg_with_limits`]).
const LIMIT_GOLD: RGBColor = RGBColor(190, 140, 0);
/// The planned curve of a route, drawn under the trajectories.
const CURVE_GREY: RGBColor = RGBColor(170, 170, 170);

/// A displayed length in document units.
const fn px(v: i32) -> i32 {
    v * SS
}

/// [`px`] for sizes that `plotters` takes unsigned.
const fn upx(v: i32) -> u32 {
    px(v).unsigned_abs()
}

/// [`px`] in floating point.
fn fpx(v: f64) -> f64 {
    v * f64::from(SS)
}

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}
