//! SVG figures of simulated runs (feature `plot`): the path in the plane ([`path_svg`]) and the
//! commands against time ([`commands_svg`]), drawn with `plotters`' SVG backend. Text is written
//! as SVG `<text>` elements, so no font files are needed.
//!
//! What the figures guarantee is stated in proofs/plot.md: axes labelled with units, one metre the
//! same length on both axes of the path plot, waypoints marked and numbered, long runs thinned by
//! [`downsample`] (which keeps the end points and every switch), and an error or a valid SVG, never
//! a panic, on degenerate input.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::limits::Limits;
use crate::pose::Pose;
use crate::sim::{self, Sample};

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
/// Fonts in `plotters` units (the SVG backend writes `font-size = size / 1.24`), displayed size.
const FONT: &str = "sans-serif";
const TITLE_SIZE: f64 = 24.0;
const TICK_SIZE: f64 = 17.0;
const DESC_SIZE: f64 = 19.0;
const LEGEND_SIZE: f64 = 17.0;
const MARK_SIZE: f64 = 17.0;
/// Approximate advance of one character, as a fraction of the SVG font size (sans-serif).
const CHAR_WIDTH: f64 = 0.6;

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

/// The samples to draw of a run: the first and the last, every k-th with
/// k = ⌈n / `max_points`⌉, and both samples around every change of index or phase (so the pose at
/// every switch and at the arrival is kept). Returned as increasing indices into `samples`, at most
/// `max_points` + 1 + 2·(number of changes) of them (proofs/plot.md §4).
#[must_use]
pub fn downsample(samples: &[Sample], max_points: usize) -> Vec<usize> {
    let n = samples.len();
    if n == 0 {
        return Vec::new();
    }
    let k = n.div_ceil(max_points.max(1));
    let mut keep = Vec::with_capacity(n / k + 8);
    for i in 0..n {
        let change = i > 0
            && (samples[i].index != samples[i - 1].index
                || samples[i].phase != samples[i - 1].phase);
        if change && keep.last() != Some(&(i - 1)) {
            keep.push(i - 1);
        }
        if change || i % k == 0 || i == n - 1 {
            keep.push(i);
        }
    }
    keep
}

/// [`downsample`] plus, in each of `buckets` consecutive runs of samples, the sample of least
/// and of greatest `value`: the envelope of a fast signal survives.
fn envelope(samples: &[Sample], buckets: usize, value: impl Fn(&Sample) -> f64) -> Vec<usize> {
    let mut keep = downsample(samples, buckets);
    let k = samples.len().div_ceil(buckets.max(1)).max(1);
    for (b, chunk) in samples.chunks(k).enumerate() {
        let mut lo: Option<(usize, f64)> = None;
        let mut hi: Option<(usize, f64)> = None;
        for (j, s) in chunk.iter().enumerate() {
            let v = value(s);
            if !v.is_finite() {
                continue;
            }
            if lo.is_none_or(|(_, m)| v < m) {
                lo = Some((j, v));
            }
            if hi.is_none_or(|(_, m)| v > m) {
                hi = Some((j, v));
            }
        }
        keep.extend(lo.into_iter().chain(hi).map(|(j, _)| b * k + j));
    }
    keep.sort_unstable();
    keep.dedup();
    keep
}

/// Extent of the finite values seen.
#[derive(Debug, Clone, Copy)]
struct Extent {
    lo: f64,
    hi: f64,
}

impl Extent {
    const EMPTY: Self = Self {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    /// Adds `v` if finite; a finite value beyond ±[`LIMIT`] is an error.
    fn add(&mut self, v: f64, what: &str) -> Result<(), PlotError> {
        if !v.is_finite() {
            return Ok(());
        }
        if v.abs() > LIMIT {
            return Err(PlotError::Draw(format!(
                "{what} = {v:e} is beyond ±{LIMIT:e} and cannot be drawn"
            )));
        }
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
        Ok(())
    }

    fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    fn span(&self) -> f64 {
        self.hi - self.lo
    }

    fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    fn magnitude(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// A plotting range: the extent widened by `pad` of its span on each side, at least
    /// `min_span` and 10⁻⁹ of its magnitude wide (centred); [−1, 1] if empty.
    fn range(&self, pad: f64, min_span: f64) -> (f64, f64) {
        if self.is_empty() {
            return (-1.0, 1.0);
        }
        let span = self.span().max(min_span).max(1e-9 * self.magnitude());
        let half = 0.5 * span * (1.0 + 2.0 * pad);
        (self.mid() - half, self.mid() + half)
    }
}

fn finite_point(p: &Pose<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// A black text style of displayed size `size`.
fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, fpx(size)).into_font()).color(&BLACK)
}

/// Estimated displayed width of `text` in a font of `plotters` size `size` [px].
fn text_width(text: &str, size: f64) -> i32 {
    (text.chars().count() as f64 * CHAR_WIDTH * size / 1.24).ceil() as i32
}

fn clip_label(label: &str) -> String {
    if label.chars().count() <= MAX_LABEL_CHARS {
        label.to_owned()
    } else {
        let mut s: String = label.chars().take(MAX_LABEL_CHARS - 1).collect();
        s.push('…');
        s
    }
}

/// A tick spacing of 1, 2 or 5 × 10^e: the finest that puts at most `n` ticks (and at least two,
/// if need be more than `n`) on `lo..hi`. Computed here rather than by plotters, whose tick
/// search drops ticks on narrow ranges far from zero.
fn nice_step(lo: f64, hi: f64, n: usize) -> f64 {
    let span = hi - lo;
    let n = n.max(2);
    if !(span.is_finite() && span > 0.0) {
        return 1.0;
    }
    let mut step = 10f64.powf((span / n as f64).log10().floor() - 1.0);
    let mut finer = step;
    for _ in 0..64 {
        for m in [1.0, 2.0, 5.0] {
            let s = step * m;
            let count = ticks(lo, hi, s).len();
            if count <= n {
                return if count >= 2 { s } else { finer };
            }
            finer = s;
        }
        step *= 10.0;
    }
    span
}

/// The multiples of `step` in `lo..=hi`.
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let (first, last) = ((lo / step).ceil(), (hi / step).floor());
    if !(first.is_finite() && last.is_finite()) || last - first > 1e4 {
        return Vec::new();
    }
    let (first, last) = (first as i64, last as i64);
    (first..=last).map(|i| i as f64 * step).collect()
}

/// A linear f64 axis (plotters' own map) whose ticks are the multiples of `step` in its range.
#[derive(Clone)]
struct Axis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Axis {
    fn new(lo: f64, hi: f64, step: f64) -> Self {
        Self {
            inner: (lo..hi).into(),
            ticks: ticks(lo, hi, step),
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Tick labels at spacing `step`, with the decimals the spacing needs and no "−0".
fn tick_formatter(step: f64) -> impl Fn(&f64) -> String {
    let decimals = (-step.log10() - 1e-6).ceil().clamp(0.0, 12.0) as usize;
    move |v: &f64| {
        let r = (v / step).round() * step;
        let r = if r.abs() < 0.5 * step { 0.0 } else { r };
        format!("{r:.decimals$}")
    }
}

/// Width of the y label area [px] that holds the tick labels of `ticks` and the rotated axis
/// description beside them: at least [`Y_LABEL_AREA`].
fn label_area(ticks: &[f64], step: f64) -> i32 {
    let format = tick_formatter(step);
    let widest = ticks
        .iter()
        .map(|v| text_width(&format(v), TICK_SIZE))
        .max()
        .unwrap_or(0);
    Y_LABEL_AREA.max(widest + 45)
}

/// A legend symbol.
#[derive(Clone, Copy)]
enum Symbol {
    Line(RGBAColor, i32),
    Hollow(RGBAColor),
    Waypoint,
}

type Root<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Displayed size of a legend with `entries`.
fn legend_size(entries: &[(Symbol, String)]) -> (i32, i32) {
    let text_w = entries
        .iter()
        .map(|(_, t)| text_width(t, LEGEND_SIZE))
        .max()
        .unwrap_or(0);
    let line_h = (LEGEND_SIZE / 1.24 * 1.6).round() as i32;
    (text_w + 60, line_h * entries.len() as i32 + 12)
}

/// Draws a legend with its upper left corner at `(x, y)` (document units).
fn draw_legend(
    root: &Root<'_>,
    (x, y): (i32, i32),
    entries: &[(Symbol, String)],
) -> Result<(), PlotError> {
    let (w, h) = legend_size(entries);
    let line_h = (LEGEND_SIZE / 1.24 * 1.6).round() as i32;
    let corners = [(x, y), (x + px(w), y + px(h))];
    root.draw(&Rectangle::new(corners, WHITE.filled()))
        .map_err(draw_err)?;
    root.draw(&Rectangle::new(corners, FRAME.stroke_width(upx(1))))
        .map_err(draw_err)?;
    let style = font(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (symbol, text)) in entries.iter().enumerate() {
        let cy = y + px(6 + line_h * k as i32 + line_h / 2);
        let (x0, x1) = (x + px(8), x + px(44));
        match *symbol {
            Symbol::Line(c, width) => root
                .draw(&PathElement::new(
                    vec![(x0, cy), (x1, cy)],
                    c.stroke_width(upx(width)),
                ))
                .map_err(draw_err)?,
            Symbol::Hollow(c) => root
                .draw(&Circle::new(
                    ((x0 + x1) / 2, cy),
                    upx(START_RADIUS),
                    c.stroke_width(upx(2)),
                ))
                .map_err(draw_err)?,
            Symbol::Waypoint => {
                let c = (f64::from(x0 + px(WAYPOINT_RADIUS)), f64::from(cy));
                draw_waypoint(root, c, 0.0, fpx(24.0))?;
            }
        }
        root.draw(&Text::new(text.clone(), (x + px(52), cy), style.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// A filled marker at `c` (document units) with an arrow of length `len` along the heading
/// `theta` (in the plane, y up; the document's y axis points down).
fn draw_waypoint(root: &Root<'_>, c: (f64, f64), theta: f64, len: f64) -> Result<(), PlotError> {
    if theta.is_finite() {
        let (s, co) = theta.sin_cos();
        let dir = (co, -s);
        let head = fpx(ARROW_HEAD);
        let tip = (c.0 + len * dir.0, c.1 + len * dir.1);
        let base = (tip.0 - head * dir.0, tip.1 - head * dir.1);
        let side = (-dir.1 * head * 0.45, dir.0 * head * 0.45);
        root.draw(&PathElement::new(
            vec![round(c), round(base)],
            BLACK.stroke_width(upx(2)),
        ))
        .map_err(draw_err)?;
        root.draw(&Polygon::new(
            vec![
                round(tip),
                round((base.0 + side.0, base.1 + side.1)),
                round((base.0 - side.0, base.1 - side.1)),
            ],
            BLACK.filled(),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&Circle::new(round(c), upx(WAYPOINT_RADIUS), BLACK.filled()))
        .map_err(draw_err)
}

/// The affine map from data to document coordinates that plotters uses for a chart whose
/// plotting area spans the pixel ranges `xr`, `yr` (it maps [lo, hi] onto [x0, x1 − 1] and onto
/// [y1 − 1, y0]), kept in floating point: points are rounded only once they are simplified.
#[derive(Debug, Clone, Copy)]
struct Frame {
    x_doc: f64,
    x_lo: f64,
    sx: f64,
    y_doc: f64,
    y_lo: f64,
    sy: f64,
}

impl Frame {
    fn new(
        (xr, yr): (std::ops::Range<i32>, std::ops::Range<i32>),
        (x_lo, x_hi): (f64, f64),
        (y_lo, y_hi): (f64, f64),
    ) -> Self {
        Self {
            x_doc: f64::from(xr.start),
            x_lo,
            sx: f64::from(xr.end - 1 - xr.start) / (x_hi - x_lo),
            y_doc: f64::from(yr.end - 1),
            y_lo,
            sy: f64::from(yr.end - 1 - yr.start) / (y_hi - y_lo),
        }
    }

    /// Document coordinates of (x, y), or `None` if either is not finite.
    fn map(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let p = (
            self.x_doc + self.sx * (x - self.x_lo),
            self.y_doc - self.sy * (y - self.y_lo),
        );
        (p.0.is_finite() && p.1.is_finite()).then_some(p)
    }
}

fn round(p: (f64, f64)) -> (i32, i32) {
    (p.0.round() as i32, p.1.round() as i32)
}

/// Distance from `p` to the segment `a`–`b`.
fn segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

/// Greatest distance [displayed px] of a dropped point from the simplified polyline.
const SIMPLIFY_TOL: f64 = 0.125;
/// Longest simplified segment [displayed px]: short segments keep the kinks between them small
/// (a curve of radius R is drawn with turns of at most `SIMPLIFY_MAX_LEN / R` rad).
const SIMPLIFY_MAX_LEN: f64 = 6.0;
/// Longest run of points one simplified segment may replace.
const SIMPLIFY_WINDOW: usize = 128;

/// Lang's polyline simplification: from each kept point, extend the segment as far as every point
/// it skips stays within `tol` of it (at most [`SIMPLIFY_WINDOW`] points and
/// [`SIMPLIFY_MAX_LEN`] long, and never past a point marked `keep`). Without it a dense curve, rounded to integer coordinates, would be drawn as a
/// staircase.
fn simplify(points: &[((f64, f64), bool)], tol: f64) -> Vec<(f64, f64)> {
    let n = points.len();
    if n <= 2 {
        return points.iter().map(|p| p.0).collect();
    }
    let mut out = vec![points[0].0];
    let mut a = 0;
    while a < n - 1 {
        let mut b = a + 1;
        let mut j = a + 2;
        while j < n && j - a <= SIMPLIFY_WINDOW && !points[b].1 {
            let (pa, pj) = (points[a].0, points[j].0);
            if (pj.0 - pa.0).hypot(pj.1 - pa.1) <= fpx(SIMPLIFY_MAX_LEN)
                && points[a + 1..j]
                    .iter()
                    .all(|m| segment_distance(m.0, pa, pj) <= tol)
            {
                b = j;
                j += 1;
            } else {
                break;
            }
        }
        out.push(points[b].0);
        a = b;
    }
    out
}

/// Draws a curve through `points` (document units; `true` marks a point that must stay a
/// vertex), simplified to [`SIMPLIFY_TOL`] and broken at `None` (a non-finite sample). A lone point
/// becomes a dot.
fn draw_curve(
    root: &Root<'_>,
    points: impl Iterator<Item = Option<((f64, f64), bool)>>,
    style: ShapeStyle,
) -> Result<(), PlotError> {
    let flush = |segment: &mut Vec<((f64, f64), bool)>| -> Result<(), PlotError> {
        let mut line: Vec<(i32, i32)> = simplify(segment, fpx(SIMPLIFY_TOL))
            .into_iter()
            .map(round)
            .collect();
        line.dedup();
        segment.clear();
        match line.len() {
            0 => Ok(()),
            1 => root
                .draw(&Circle::new(line[0], style.stroke_width, style.filled()))
                .map_err(draw_err),
            _ => root.draw(&PathElement::new(line, style)).map_err(draw_err),
        }
    };
    let mut segment = Vec::new();
    for p in points {
        match p {
            Some(p) => segment.push(p),
            None => flush(&mut segment)?,
        }
    }
    flush(&mut segment)
}

/// Marks the samples at which index or phase changes, and their predecessors.
fn changes(samples: &[Sample]) -> Vec<bool> {
    let mut keep = vec![false; samples.len()];
    for i in 1..samples.len() {
        if samples[i].index != samples[i - 1].index || samples[i].phase != samples[i - 1].phase {
            keep[i - 1] = true;
            keep[i] = true;
        }
    }
    keep
}

/// Completes the document: displayed size `width` × `height`, `viewBox` `SS` times larger.
fn finish(buf: String, width: i32, height: i32) -> Result<String, PlotError> {
    let drawn = format!("<svg width=\"{}\" height=\"{}\"", px(width), px(height));
    if !(buf.starts_with(&drawn) && buf.ends_with("</svg>\n")) {
        return Err(PlotError::Draw("the SVG document was not completed".into()));
    }
    Ok(format!(
        "<svg width=\"{width}\" height=\"{height}\"{}",
        &buf[drawn.len()..]
    ))
}

/// The drawing root, filled white, and the area below the title.
fn canvas<'a>(
    buf: &'a mut String,
    (w, h): (i32, i32),
    title: &str,
) -> Result<(Root<'a>, Root<'a>), PlotError> {
    let root = SVGBackend::with_string(buf, (upx(w), upx(h))).into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;
    let area = if title.is_empty() {
        root.clone()
    } else {
        root.margin(px(8), 0, 0, 0)
            .titled(title, font(TITLE_SIZE))
            .map_err(draw_err)?
    };
    Ok((root, area))
}

/// x–y plot: trajectories, the waypoint poses (marked, with short heading arrows, numbered p1..pn),
/// equal aspect ratio, axes `x \[m\]` / `y \[m\]`, legend. Returns the SVG text (the caller writes files).
///
/// Up to 8 runs get a colour and a legend entry each (the first drawn widest, so overlapping
/// runs stay visible); more are drawn in one colour under one entry "trajectories (n)". Each run's
/// start is a hollow circle. The legend sits right of the plot, never over the data. Non-finite
/// samples are skipped (the line breaks there); an error is returned when nothing is finite or a
/// coordinate is beyond ±[`LIMIT`].
pub fn path_svg(
    title: &str,
    waypoints: &[Pose<f64>],
    runs: &[Run<'_>],
) -> Result<String, PlotError> {
    path_svg_with_curve(title, waypoints, &[], runs)
}

/// [`path_svg`] with a planned curve (a route's segments, sampled densely, in order) drawn in
/// grey under the trajectories, with the legend entry "planned curve". With an empty `curve` the
/// document is [`path_svg`]'s, byte for byte. The curve's points count for the axes' ranges.
pub fn path_svg_with_curve(
    title: &str,
    waypoints: &[Pose<f64>],
    curve: &[Pose<f64>],
    runs: &[Run<'_>],
) -> Result<String, PlotError> {
    let (mut ex, mut ey) = (Extent::EMPTY, Extent::EMPTY);
    for p in waypoints.iter().filter(|p| finite_point(p)) {
        ex.add(p.x, "waypoint x")?;
        ey.add(p.y, "waypoint y")?;
    }
    for p in curve.iter().filter(|p| finite_point(p)) {
        ex.add(p.x, "curve x")?;
        ey.add(p.y, "curve y")?;
    }
    for run in runs {
        for s in run.outcome.samples.iter().filter(|s| finite_point(&s.pose)) {
            ex.add(s.pose.x, "x")?;
            ey.add(s.pose.y, "y")?;
        }
    }
    if ex.is_empty() || ey.is_empty() {
        return Err(PlotError::Draw(
            "nothing to draw: no finite waypoint or sample".into(),
        ));
    }
    // Spans [m]; if all points (nearly) coincide, a 1 m window.
    let floor = 1e-6 * ex.magnitude().max(ey.magnitude()).max(1.0);
    let (mut span_x, mut span_y) = (ex.span(), ey.span());
    if span_x.max(span_y) < floor {
        (span_x, span_y) = (1.0, 1.0);
    }
    let (span_x, span_y) = (span_x.max(floor), span_y.max(floor));

    // Data area shaped like the data, sides within [PLOT_MIN_SIDE, PLOT_MAX_SIDE].
    let r = span_y / span_x;
    let (dw, dh) = if r <= 1.0 {
        (
            PLOT_MAX_SIDE,
            (PLOT_MAX_SIDE * r).clamp(PLOT_MIN_SIDE, PLOT_MAX_SIDE),
        )
    } else {
        (
            (PLOT_MAX_SIDE / r).clamp(PLOT_MIN_SIDE, PLOT_MAX_SIDE),
            PLOT_MAX_SIDE,
        )
    };
    let (pw, ph) = ((dw + 2.0 * PLOT_PAD) as i32, (dh + 2.0 * PLOT_PAD) as i32);

    let many = runs.len() > MAX_LEGEND_RUNS;
    let colour = |i: usize| -> RGBAColor {
        if many {
            PALETTE[0].mix(0.75)
        } else {
            PALETTE[i % PALETTE.len()].mix(1.0)
        }
    };
    // Line widths [px]: with a few runs the first is widest, so a later run on top of it
    // leaves it visible.
    let line_width = |i: usize| -> i32 {
        match runs.len() {
            _ if many => 1,
            0 | 1 => 2,
            n => 2 + (2 * (n - 1 - i) / (n - 1)) as i32,
        }
    };
    let mut entries: Vec<(Symbol, String)> = Vec::new();
    if many {
        entries.push((
            Symbol::Line(colour(0), 2),
            format!("trajectories ({})", runs.len()),
        ));
        entries.push((Symbol::Hollow(colour(0)), "start".into()));
    } else {
        for (i, run) in runs.iter().enumerate() {
            entries.push((Symbol::Line(colour(i), 2), clip_label(run.label)));
        }
        if !runs.is_empty() {
            entries.push((
                Symbol::Hollow(RGBColor(90, 90, 90).mix(1.0)),
                "start".into(),
            ));
        }
    }
    if !curve.is_empty() {
        entries.push((Symbol::Line(CURVE_GREY.mix(1.0), 2), "planned curve".into()));
    }
    match waypoints.len() {
        0 => {}
        1 => entries.push((Symbol::Waypoint, "target p1".into())),
        n => entries.push((Symbol::Waypoint, format!("waypoints p1..p{n}"))),
    }
    let legend_col = if entries.is_empty() {
        0
    } else {
        legend_size(&entries).0 + 2 * MARGIN
    };

    let title_h = if title.is_empty() { 0 } else { TITLE_AREA };
    let width = MARGIN + Y_LABEL_AREA + pw + legend_col + MARGIN;
    let height = title_h + MARGIN + ph + X_LABEL_AREA + MARGIN;

    let mut buf = String::new();
    {
        let (root, area) = canvas(&mut buf, (width, height), title)?;
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(upx(MARGIN))
            .margin_right(upx(MARGIN + legend_col))
            .x_label_area_size(upx(X_LABEL_AREA))
            .y_label_area_size(upx(Y_LABEL_AREA));

        // Equal aspect. A build with a dummy range gives the pixel area; plotters maps
        // [lo, hi] onto [x0, x1 − 1] and onto [y1 − 1, y0]. Choose the ranges so that both axes
        // have the same document units per metre `s`, with the data centred and at least
        // PLOT_PAD from the frame. If the y tick labels need a wider label area, widen it and
        // choose again.
        let mut y_area = Y_LABEL_AREA;
        let (xr, yr, x0, x1, y0, y1, step) = loop {
            let (xr, yr) = builder
                .y_label_area_size(upx(y_area))
                .build_cartesian_2d(0.0..1.0, 0.0..1.0)
                .map_err(draw_err)?
                .plotting_area()
                .get_pixel_range();
            let wpx = f64::from(xr.end - xr.start - 1);
            let hpx = f64::from(yr.end - yr.start - 1);
            let pad = 2.0 * fpx(PLOT_PAD);
            let s = ((wpx - pad) / span_x).min((hpx - pad) / span_y);
            if !(s.is_finite() && s > 0.0) {
                return Err(PlotError::Draw("the plotting area is too small".into()));
            }
            let (cx, cy) = (ex.mid(), ey.mid());
            let (x0, x1) = (cx - 0.5 * wpx / s, cx + 0.5 * wpx / s);
            let (y0, y1) = (cy - 0.5 * hpx / s, cy + 0.5 * hpx / s);
            // The same tick spacing on both axes, chosen on the shorter one so that its ticks
            // are at least TICK_SPACING apart.
            let step = if wpx <= hpx {
                nice_step(x0, x1, (wpx / fpx(f64::from(TICK_SPACING))) as usize)
            } else {
                nice_step(y0, y1, (hpx / fpx(f64::from(TICK_SPACING))) as usize)
            };
            let need = label_area(&ticks(y0, y1, step), step);
            if need <= y_area || y_area > Y_LABEL_AREA {
                break (xr, yr, x0, x1, y0, y1, step);
            }
            y_area = need;
        };
        let mut chart = builder
            .build_cartesian_2d(Axis::new(x0, x1, step), Axis::new(y0, y1, step))
            .map_err(draw_err)?;
        let (fx, fy) = (tick_formatter(step), tick_formatter(step));
        chart
            .configure_mesh()
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style(font(TICK_SIZE))
            .axis_desc_style(font(DESC_SIZE))
            .set_all_tick_mark_size(upx(5))
            .axis_style(BLACK.stroke_width(upx(1)))
            .light_line_style(TRANSPARENT)
            .bold_line_style(GRID.stroke_width(upx(1)))
            .draw()
            .map_err(draw_err)?;

        let frame = Frame::new(chart.plotting_area().get_pixel_range(), (x0, x1), (y0, y1));
        let to_doc = |p: &Pose<f64>| frame.map(p.x, p.y);
        if !curve.is_empty() {
            draw_curve(
                &root,
                curve.iter().map(|p| to_doc(p).map(|q| (q, false))),
                CURVE_GREY.stroke_width(upx(2)),
            )?;
        }
        let per_run = (MAX_PATH_POINTS / runs.len().max(1)).max(MIN_POINTS_PER_RUN);
        for (i, run) in runs.iter().enumerate() {
            let samples = &run.outcome.samples;
            let keep = changes(samples);
            let last = samples.len().saturating_sub(1);
            draw_curve(
                &root,
                downsample(samples, per_run)
                    .into_iter()
                    .map(|j| to_doc(&samples[j].pose).map(|p| (p, keep[j] || j == last))),
                colour(i).stroke_width(upx(line_width(i))),
            )?;
        }
        for (i, run) in runs.iter().enumerate() {
            if let Some(p) = run.outcome.samples.iter().find_map(|s| to_doc(&s.pose)) {
                root.draw(&Circle::new(
                    round(p),
                    upx(START_RADIUS),
                    colour(i).stroke_width(upx(2)),
                ))
                .map_err(draw_err)?;
            }
        }
        // Waypoints: marker, heading arrow, and label on the side of the heading's normal that
        // points away from the centroid of the waypoints.
        let finite: Vec<&Pose<f64>> = waypoints.iter().filter(|p| finite_point(p)).collect();
        let count = finite.len().max(1) as f64;
        let centroid = (
            finite.iter().map(|p| p.x).sum::<f64>() / count,
            finite.iter().map(|p| p.y).sum::<f64>() / count,
        );
        for (i, p) in waypoints.iter().enumerate() {
            let Some(c) = to_doc(p) else { continue };
            draw_waypoint(&root, c, p.theta, fpx(ARROW_LEN))?;
            let theta = if p.theta.is_finite() { p.theta } else { 0.0 };
            let normal = (-theta.sin(), -theta.cos());
            let away = (p.x - centroid.0, centroid.1 - p.y);
            let side = if normal.0 * away.0 + normal.1 * away.1 >= 0.0 {
                1.0
            } else {
                -1.0
            };
            let offset = side * fpx(LABEL_OFFSET);
            let at = (
                (c.0 + offset * normal.0).round() as i32,
                (c.1 + offset * normal.1).round() as i32,
            );
            root.draw(&Text::new(
                format!("p{}", i + 1),
                at,
                font(MARK_SIZE).pos(Pos::new(HPos::Center, VPos::Center)),
            ))
            .map_err(draw_err)?;
        }
        if !entries.is_empty() {
            draw_legend(&root, (xr.end + px(2 * MARGIN), yr.start), &entries)?;
        }
        root.present().map_err(draw_err)?;
    }
    finish(buf, width, height)
}

/// Commands against time: two stacked panels, v(t) \[m/s\] and ω(t) \[rad/s\], with the switch times of
/// `outcome.switches` marked as thin vertical lines (and the arrival time if any), axes labelled with units.
///
/// Each switch line is labelled above the upper panel with the index it switches to (a label
/// closer than 26 px to the previous one is left out). Each signal keeps, besides [`downsample`]'s
/// samples, the extremes of each of [`COMMAND_BUCKETS`] buckets. Non-finite samples are skipped; an
/// error is returned when no sample has a finite time or a value is beyond ±[`LIMIT`].
pub fn commands_svg(title: &str, outcome: &sim::Outcome) -> Result<String, PlotError> {
    commands_svg_with_limits(title, outcome, &Limits::none())
}

/// [`commands_svg`] with the velocity limits of `limits` drawn as horizontal lines across the
/// panels, at ±v_max in the v panel and ±ω_max in the ω panel (each only when set), with the
/// legend entry `limits ±v_max, ±ω_max`; both values are inside the value ranges. Without
/// velocity limits the figure is [`commands_svg`]'s.
pub fn commands_svg_with_limits(
    title: &str,
    outcome: &sim::Outcome,
    limits: &Limits<f64>,
) -> Result<String, PlotError> {
    let samples = &outcome.samples;
    let (mut et, mut ev, mut ew) = (Extent::EMPTY, Extent::EMPTY, Extent::EMPTY);
    for s in samples {
        et.add(s.t, "t")?;
        if s.t.is_finite() {
            ev.add(s.command.v, "v")?;
            ew.add(s.command.omega, "omega")?;
        }
    }
    if et.is_empty() {
        return Err(PlotError::Draw(
            "nothing to draw: no sample with a finite time".into(),
        ));
    }
    let t0 = et.lo;
    let t1 = if et.span() > 0.0 { et.hi } else { et.lo + 1.0 };
    let t1 = t1.max(t0 + 1e-9 * t0.abs().max(1.0));
    ev.add(0.0, "v")?;
    ew.add(0.0, "omega")?;
    let bounds = [limits.v_max(), limits.omega_max()];
    for (extent, bound, what) in [
        (&mut ev, bounds[0], "v_max"),
        (&mut ew, bounds[1], "omega_max"),
    ] {
        if let Some(b) = bound {
            extent.add(b, what)?;
            extent.add(-b, what)?;
        }
    }
    let v_range = ev.range(0.08, 1e-3);
    let w_range = ew.range(0.08, 1e-3);
    let in_time = |t: &f64| t.is_finite() && (t0..=t1).contains(t);
    let arrival = outcome.arrival_time.filter(in_time);

    let mut legend: Vec<(Symbol, String)> = Vec::new();
    if outcome.switches.iter().any(|s| in_time(&s.t)) {
        legend.push((
            Symbol::Line(SWITCH_GREY.mix(1.0), 1),
            "switch to p_i".into(),
        ));
    }
    if arrival.is_some() {
        legend.push((Symbol::Line(ARRIVAL_RED.mix(1.0), 2), "arrival".into()));
    }
    if bounds.iter().any(Option::is_some) {
        legend.push((
            Symbol::Line(LIMIT_GOLD.mix(1.0), 1),
            "limits ±v_max, ±ω_max".into(),
        ));
    }
    let legend_col = if legend.is_empty() {
        0
    } else {
        legend_size(&legend).0 + 2 * MARGIN
    };

    let width = MARGIN + Y_LABEL_AREA + COMMANDS_PLOT_WIDTH + legend_col + MARGIN;
    let height = COMMANDS_HEIGHT;
    let mut buf = String::new();
    {
        let (root, area) = canvas(&mut buf, (width, height), title)?;
        // Equal data heights: the upper panel has room for the switch labels and its tick
        // labels, the lower one for its tick labels and "t [s]".
        let (_, h) = area.dim_in_pixel();
        let (top_extra, top_x_area) = (px(MARGIN + 20), px(30));
        let each = (h as i32 - top_extra - top_x_area - px(X_LABEL_AREA)) / 2;
        let (upper, lower) = area.split_vertically(top_extra + each + top_x_area);

        // The value ticks depend only on the panels' (equal) data height `each`; the widest
        // of their labels sets one y label area for both, so the time axes line up.
        let steps = [v_range, w_range].map(|(lo, hi)| nice_step(lo, hi, (each / px(40)) as usize));
        let y_area = label_area(&ticks(v_range.0, v_range.1, steps[0]), steps[0])
            .max(label_area(&ticks(w_range.0, w_range.1, steps[1]), steps[1]));
        let mut legend_at = (0, 0);
        for (panel, (lo, hi), desc, which) in [
            (&upper, v_range, "v [m/s]", 0),
            (&lower, w_range, "ω [rad/s]", 1),
        ] {
            let mut builder = ChartBuilder::on(panel);
            builder
                .margin_left(upx(MARGIN))
                .margin_right(upx(MARGIN + legend_col))
                .margin_top(if which == 0 {
                    top_extra.unsigned_abs()
                } else {
                    0
                })
                .x_label_area_size(if which == 0 {
                    top_x_area.unsigned_abs()
                } else {
                    upx(X_LABEL_AREA)
                })
                .y_label_area_size(upx(y_area));
            // A first build gives the pixel area, and with it how many time ticks fit.
            let (xr, yr) = builder
                .build_cartesian_2d(t0..t1, lo..hi)
                .map_err(draw_err)?
                .plotting_area()
                .get_pixel_range();
            let step_t = nice_step(t0, t1, ((xr.end - xr.start) / px(TICK_SPACING)) as usize);
            let step_u = steps[which];
            let mut chart = builder
                .build_cartesian_2d(Axis::new(t0, t1, step_t), Axis::new(lo, hi, step_u))
                .map_err(draw_err)?;
            let (fx, fy) = (tick_formatter(step_t), tick_formatter(step_u));
            let mut mesh = chart.configure_mesh();
            mesh.x_label_formatter(&fx)
                .y_label_formatter(&fy)
                .y_desc(desc)
                .label_style(font(TICK_SIZE))
                .axis_desc_style(font(DESC_SIZE))
                .set_all_tick_mark_size(upx(5))
                .axis_style(BLACK.stroke_width(upx(1)))
                .light_line_style(TRANSPARENT)
                .bold_line_style(GRID.stroke_width(upx(1)));
            if which == 1 {
                mesh.x_desc("t [s]");
            }
            mesh.draw().map_err(draw_err)?;

            let vline = |t: f64, style: ShapeStyle| PathElement::new(vec![(t, lo), (t, hi)], style);
            chart
                .draw_series(
                    outcome
                        .switches
                        .iter()
                        .filter(|s| in_time(&s.t))
                        .map(|s| vline(s.t, SWITCH_GREY.stroke_width(upx(1)))),
                )
                .map_err(draw_err)?;
            chart
                .draw_series(arrival.map(|t| vline(t, ARRIVAL_RED.stroke_width(upx(2)))))
                .map_err(draw_err)?;
            chart
                .draw_series(bounds[which].into_iter().flat_map(|b| {
                    [b, -b].map(|u| {
                        PathElement::new(vec![(t0, u), (t1, u)], LIMIT_GOLD.stroke_width(upx(1)))
                    })
                }))
                .map_err(draw_err)?;
            let value = |s: &Sample| {
                if which == 0 {
                    s.command.v
                } else {
                    s.command.omega
                }
            };
            let frame = Frame::new((xr.clone(), yr.clone()), (t0, t1), (lo, hi));
            let keep = changes(samples);
            draw_curve(
                &root,
                envelope(samples, COMMAND_BUCKETS, value)
                    .into_iter()
                    .map(|j| {
                        frame
                            .map(samples[j].t, value(&samples[j]))
                            .map(|p| (p, keep[j]))
                    }),
                PALETTE[which].stroke_width(upx(2)),
            )?;
            if which == 0 {
                legend_at = (xr.end + px(2 * MARGIN), yr.start);
                let mut last: Option<i32> = None;
                for sw in outcome.switches.iter().filter(|s| in_time(&s.t)) {
                    let (x, _) = chart.backend_coord(&(sw.t, hi));
                    if last.is_some_and(|l| x - l < px(SWITCH_LABEL_GAP)) {
                        continue;
                    }
                    last = Some(x);
                    root.draw(&Text::new(
                        format!("p{}", sw.to_index),
                        (x, yr.start - px(3)),
                        font(TICK_SIZE).pos(Pos::new(HPos::Center, VPos::Bottom)),
                    ))
                    .map_err(draw_err)?;
                }
            }
        }
        if !legend.is_empty() {
            draw_legend(&root, legend_at, &legend)?;
        }
        root.present().map_err(draw_err)?;
    }
    finish(buf, width, height)
}
