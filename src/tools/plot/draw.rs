//! What the figures are drawn with: the samples kept of a run ([`downsample`], with the extremes
//! of a fast signal), curves simplified before they are rounded to the document's grid, waypoint
//! markers with heading arrows, legends, and the document itself.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{font, text_width};
use super::{
    ARROW_HEAD, FRAME, LEGEND_SIZE, MARGIN, PlotError, START_RADIUS, SVG_FONT_SCALE, TITLE_SIZE,
    WAYPOINT_RADIUS, draw_err, fpx, px, upx,
};
use crate::sim::Sample;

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
        let change = i > 0 && changes_at(samples, i);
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
pub(super) fn envelope(
    samples: &[Sample],
    buckets: usize,
    value: impl Fn(&Sample) -> f64,
) -> Vec<usize> {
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

/// Whether the index or the phase changes from sample `i − 1` to sample `i` (a switch, or the
/// arrival), for `i` ≥ 1.
fn changes_at(samples: &[Sample], i: usize) -> bool {
    samples[i].index != samples[i - 1].index || samples[i].phase != samples[i - 1].phase
}

/// Marks the samples at which index or phase changes, and their predecessors.
pub(super) fn changes(samples: &[Sample]) -> Vec<bool> {
    let mut keep = vec![false; samples.len()];
    for i in 1..samples.len() {
        if changes_at(samples, i) {
            keep[i - 1] = true;
            keep[i] = true;
        }
    }
    keep
}

/// A legend symbol.
#[derive(Clone, Copy)]
pub(super) enum Symbol {
    Line(RGBAColor, i32),
    Hollow(RGBAColor),
    Waypoint,
}

pub(super) type Root<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Displayed size of a legend with `entries`.
pub(super) fn legend_size(entries: &[(Symbol, String)]) -> (i32, i32) {
    let text_w = entries
        .iter()
        .map(|(_, t)| text_width(t, LEGEND_SIZE))
        .max()
        .unwrap_or(0);
    (
        text_w + 60,
        legend_line_height() * entries.len() as i32 + 12,
    )
}

/// Height of one legend entry [px]: 1.6 times its font size.
fn legend_line_height() -> i32 {
    (LEGEND_SIZE / SVG_FONT_SCALE * 1.6).round() as i32
}

/// Width of the column right of the plot that a legend with `entries` takes, its margins
/// included [px]; 0 without entries.
pub(super) fn legend_column(entries: &[(Symbol, String)]) -> i32 {
    if entries.is_empty() {
        0
    } else {
        legend_size(entries).0 + 2 * MARGIN
    }
}

/// Draws a legend with its upper left corner at `(x, y)` (document units).
pub(super) fn draw_legend(
    root: &Root<'_>,
    (x, y): (i32, i32),
    entries: &[(Symbol, String)],
) -> Result<(), PlotError> {
    let (w, h) = legend_size(entries);
    let line_h = legend_line_height();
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
pub(super) fn draw_waypoint(
    root: &Root<'_>,
    c: (f64, f64),
    theta: f64,
    len: f64,
) -> Result<(), PlotError> {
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

pub(super) fn round(p: (f64, f64)) -> (i32, i32) {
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
pub(super) fn draw_curve(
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

/// Completes the document: displayed size `width` × `height`, `viewBox` `SS` times larger.
pub(super) fn finish(buf: String, width: i32, height: i32) -> Result<String, PlotError> {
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
pub(super) fn canvas<'a>(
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
