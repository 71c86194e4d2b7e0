//! The axes of the figures: the extent of the values and the plotting ranges, the tick spacings
//! and their labels, the text styles and widths, and the map from data to document coordinates.

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::{
    CHAR_WIDTH, DESC_SIZE, FONT, GRID, LIMIT, MAX_LABEL_CHARS, PlotError, SVG_FONT_SCALE,
    TICK_SIZE, Y_LABEL_AREA, fpx, upx,
};
use crate::pose::Pose;

/// Extent of the finite values seen.
#[derive(Debug, Clone, Copy)]
pub(super) struct Extent {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Extent {
    pub(super) const EMPTY: Self = Self {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    /// Adds `v` if finite; a finite value beyond ±[`LIMIT`] is an error.
    pub(super) fn add(&mut self, v: f64, what: &str) -> Result<(), PlotError> {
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

    pub(super) fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    pub(super) fn span(&self) -> f64 {
        self.hi - self.lo
    }

    pub(super) fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    pub(super) fn magnitude(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// A plotting range: the extent widened by `pad` of its span on each side, at least
    /// `min_span` and 10⁻⁹ of its magnitude wide (centred); [−1, 1] if empty.
    pub(super) fn range(&self, pad: f64, min_span: f64) -> (f64, f64) {
        if self.is_empty() {
            return (-1.0, 1.0);
        }
        let span = self.span().max(min_span).max(1e-9 * self.magnitude());
        let half = 0.5 * span * (1.0 + 2.0 * pad);
        (self.mid() - half, self.mid() + half)
    }
}

pub(super) fn finite_point(p: &Pose<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

/// A black text style of displayed size `size`.
pub(super) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, fpx(size)).into_font()).color(&BLACK)
}

/// Estimated displayed width of `text` in a font of `plotters` size `size` [px].
pub(super) fn text_width(text: &str, size: f64) -> i32 {
    (text.chars().count() as f64 * CHAR_WIDTH * size / SVG_FONT_SCALE).ceil() as i32
}

pub(super) fn clip_label(label: &str) -> String {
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
pub(super) fn nice_step(lo: f64, hi: f64, n: usize) -> f64 {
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
pub(super) fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let (first, last) = ((lo / step).ceil(), (hi / step).floor());
    if !(first.is_finite() && last.is_finite()) || last - first > 1e4 {
        return Vec::new();
    }
    let (first, last) = (first as i64, last as i64);
    (first..=last).map(|i| i as f64 * step).collect()
}

/// A linear f64 axis (plotters' own map) whose ticks are the multiples of `step` in its range.
#[derive(Clone)]
pub(super) struct Axis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Axis {
    pub(super) fn new(lo: f64, hi: f64, step: f64) -> Self {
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
pub(super) fn tick_formatter(step: f64) -> impl Fn(&f64) -> String {
    let decimals = (-step.log10() - 1e-6).ceil().clamp(0.0, 12.0) as usize;
    move |v: &f64| {
        let r = (v / step).round() * step;
        let r = if r.abs() < 0.5 * step { 0.0 } else { r };
        format!("{r:.decimals$}")
    }
}

/// Width of the y label area [px] that holds the tick labels of `ticks` and the rotated axis
/// description beside them: at least [`Y_LABEL_AREA`].
pub(super) fn label_area(ticks: &[f64], step: f64) -> i32 {
    let format = tick_formatter(step);
    let widest = ticks
        .iter()
        .map(|v| text_width(&format(v), TICK_SIZE))
        .max()
        .unwrap_or(0);
    Y_LABEL_AREA.max(widest + 45)
}

/// The style of every chart's mesh: tick labels and axis descriptions in their fonts, 5 px tick
/// marks, black axes, and a light grid at the ticks only.
pub(super) fn style_mesh<X: Ranged, Y: Ranged, DB: DrawingBackend>(
    mesh: &mut MeshStyle<'_, '_, X, Y, DB>,
) {
    mesh.label_style(font(TICK_SIZE))
        .axis_desc_style(font(DESC_SIZE))
        .set_all_tick_mark_size(upx(5))
        .axis_style(BLACK.stroke_width(upx(1)))
        .light_line_style(TRANSPARENT)
        .bold_line_style(GRID.stroke_width(upx(1)));
}

/// The affine map from data to document coordinates that plotters uses for a chart whose
/// plotting area spans the pixel ranges `xr`, `yr` (it maps [lo, hi] onto [x0, x1 − 1] and onto
/// [y1 − 1, y0]), kept in floating point: points are rounded only once they are simplified.
#[derive(Debug, Clone, Copy)]
pub(super) struct Frame {
    x_doc: f64,
    x_lo: f64,
    sx: f64,
    y_doc: f64,
    y_lo: f64,
    sy: f64,
}

impl Frame {
    pub(super) fn new(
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
    pub(super) fn map(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let p = (
            self.x_doc + self.sx * (x - self.x_lo),
            self.y_doc - self.sy * (y - self.y_lo),
        );
        (p.0.is_finite() && p.1.is_finite()).then_some(p)
    }
}
