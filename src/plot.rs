//! SVG figures of simulated runs (feature `plot`): the path in the plane ([`path_svg`]) and the
//! commands against time ([`commands_svg`]), drawn with `plotters`' SVG backend (text is written as
//! SVG `<text>` elements, so no font files are needed).
//!
//! What the figures guarantee is stated in proofs/plot.md: axes labelled with units, one metre the
//! same length on both axes of the path plot, waypoints marked and numbered, long runs thinned by
//! [`downsample`] (which keeps the end points and every switch), and an error or a valid SVG, never
//! a panic, on degenerate input.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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

/// Coordinates, times and commands beyond ±`LIMIT` are rejected with [`PlotError::Draw`]: the
/// plot's tick arithmetic needs a few digits of headroom in f64.
pub const LIMIT: f64 = 1e12;

/// At most this many samples per figure are drawn by [`path_svg`] (shared between its runs, at
/// least [`MIN_POINTS_PER_RUN`] each), before the switch samples are added back.
pub const MAX_PATH_POINTS: usize = 30_000;

/// Every run of [`path_svg`] keeps at least this many samples.
pub const MIN_POINTS_PER_RUN: usize = 400;

/// [`commands_svg`] splits each signal into this many buckets and keeps the extremes of each.
pub const COMMAND_BUCKETS: usize = 1_500;

/// Fonts are given to `plotters` in its units; the SVG backend writes `font-size = size / 1.24`.
const FONT: &str = "sans-serif";
const TITLE_SIZE: f64 = 24.0;
const TICK_SIZE: f64 = 17.0;
const DESC_SIZE: f64 = 19.0;
const LEGEND_SIZE: f64 = 17.0;
const MARK_SIZE: f64 = 17.0;
/// Approximate advance of one character, as a fraction of the SVG font size (sans-serif).
const CHAR_WIDTH: f64 = 0.6;

const MARGIN: u32 = 15;
const X_LABEL_AREA: u32 = 55;
const Y_LABEL_AREA: u32 = 80;
/// Longest and shortest side of the x–y plotting area [px].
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
const WAYPOINT_RADIUS: u32 = 5;
/// Start marker radius [px] (hollow circle in the run's colour).
const START_RADIUS: u32 = 4;
/// Up to this many runs get their own colour and legend entry.
const MAX_LEGEND_RUNS: usize = 8;
/// Legend labels are cut to this many characters.
const MAX_LABEL_CHARS: usize = 40;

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
const SWITCH_GREY: RGBColor = RGBColor(150, 150, 150);
const ARRIVAL_RED: RGBColor = RGBColor(200, 30, 30);

fn draw_err<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Draw(e.to_string())
}

/// The samples to draw of a run: the first and the last, every k-th with
/// k = ⌈n / `max_points`⌉, and both samples around every change of index or phase (so the pose at
/// every switch, and at the arrival, is kept). Returned as increasing indices into `samples`;
/// at most `max_points` + 1 + 2·(number of changes) of them (proofs/plot.md §4).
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

/// [`downsample`] plus, in each of `buckets` consecutive buckets of samples, the sample of
/// least and of greatest `value`: the envelope of a fast signal survives.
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

/// Extent of the finite values, or an error if one is beyond ±[`LIMIT`].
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

    /// A plotting range: the extent widened by `pad` of its span on each side, at least
    /// `min_span` wide (centred), [−1, 1] if empty.
    fn range(&self, pad: f64, min_span: f64) -> (f64, f64) {
        if self.is_empty() {
            return (-1.0, 1.0);
        }
        let span = self.span().max(min_span).max(1e-9 * self.lo.abs().max(self.hi.abs()));
        let half = 0.5 * span * (1.0 + 2.0 * pad);
        (self.mid() - half, self.mid() + half)
    }
}

fn finite_point(p: &Pose<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font()).color(&BLACK)
}

/// Width in pixels of `text` in a font of `plotters` size `size` (an estimate, as in the SVG the
/// viewer lays the text out).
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

/// A legend symbol.
#[derive(Clone, Copy)]
enum Symbol {
    Line(RGBAColor, u32),
    Hollow(RGBAColor),
    Waypoint,
}

type Root<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Draws a legend with its upper left corner at `(x, y)` in root pixels.
fn draw_legend(root: &Root<'_>, (x, y): (i32, i32), entries: &[(Symbol, String)]) -> Result<(), PlotError> {
    let line_h = (LEGEND_SIZE / 1.24 * 1.6).round() as i32;
    let text_w = entries
        .iter()
        .map(|(_, t)| text_width(t, LEGEND_SIZE))
        .max()
        .unwrap_or(0);
    let (w, h) = (text_w + 56, line_h * entries.len() as i32 + 12);
    root.draw(&Rectangle::new([(x, y), (x + w, y + h)], WHITE.filled()))
        .map_err(draw_err)?;
    root.draw(&Rectangle::new([(x, y), (x + w, y + h)], RGBColor(180, 180, 180).stroke_width(1)))
        .map_err(draw_err)?;
    let style = font(LEGEND_SIZE).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, (symbol, text)) in entries.iter().enumerate() {
        let cy = y + 6 + line_h * k as i32 + line_h / 2;
        let (x0, x1) = (x + 8, x + 40);
        match *symbol {
            Symbol::Line(c, width) => root
                .draw(&PathElement::new(vec![(x0, cy), (x1, cy)], c.stroke_width(width)))
                .map_err(draw_err)?,
            Symbol::Hollow(c) => root
                .draw(&Circle::new(((x0 + x1) / 2, cy), START_RADIUS, c.stroke_width(2)))
                .map_err(draw_err)?,
            Symbol::Waypoint => {
                let c = ((x0 + x1) / 2 - 8, cy);
                draw_waypoint(root, (f64::from(c.0), f64::from(c.1)), 0.0)?;
            }
        }
        root.draw(&Text::new(text.clone(), (x + 48, cy), style.clone()))
            .map_err(draw_err)?;
    }
    Ok(())
}

/// A filled marker at pixel `c` with an arrow of [`ARROW_LEN`] along the heading `theta`
/// (measured in the plane, y up; the screen's y axis points down).
fn draw_waypoint(root: &Root<'_>, c: (f64, f64), theta: f64) -> Result<(), PlotError> {
    let px = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    if theta.is_finite() {
        let (s, co) = theta.sin_cos();
        let dir = (co, -s);
        let tip = (c.0 + ARROW_LEN * dir.0, c.1 + ARROW_LEN * dir.1);
        let base = (tip.0 - ARROW_HEAD * dir.0, tip.1 - ARROW_HEAD * dir.1);
        let side = (-dir.1 * ARROW_HEAD * 0.45, dir.0 * ARROW_HEAD * 0.45);
        root.draw(&PathElement::new(vec![px(c), px(base)], BLACK.stroke_width(2)))
            .map_err(draw_err)?;
        root.draw(&Polygon::new(
            vec![
                px(tip),
                px((base.0 + side.0, base.1 + side.1)),
                px((base.0 - side.0, base.1 - side.1)),
            ],
            BLACK.filled(),
        ))
        .map_err(draw_err)?;
    }
    root.draw(&Circle::new(px(c), WAYPOINT_RADIUS, BLACK.filled()))
        .map_err(draw_err)
}

/// Draws a polyline through `points` (root pixels), dropping repeats of the previous pixel and
/// breaking the line at `None` (a non-finite sample).
fn draw_polyline(
    root: &Root<'_>,
    points: impl Iterator<Item = Option<(i32, i32)>>,
    style: ShapeStyle,
) -> Result<(), PlotError> {
    let mut segment: Vec<(i32, i32)> = Vec::new();
    let flush = |segment: &mut Vec<(i32, i32)>| -> Result<(), PlotError> {
        match segment.len() {
            0 => {}
            1 => root
                .draw(&Circle::new(segment[0], 1, style.filled()))
                .map_err(draw_err)?,
            _ => root
                .draw(&PathElement::new(std::mem::take(segment), style))
                .map_err(draw_err)?,
        }
        segment.clear();
        Ok(())
    };
    for p in points {
        match p {
            Some(p) if segment.last() != Some(&p) => segment.push(p),
            Some(_) => {}
            None => flush(&mut segment)?,
        }
    }
    flush(&mut segment)
}

fn finish(buf: String) -> Result<String, PlotError> {
    if buf.ends_with("</svg>\n") {
        Ok(buf)
    } else {
        Err(PlotError::Draw("the SVG document was not completed".into()))
    }
}

/// x–y plot: trajectories, the waypoint poses (marked, with short heading arrows, numbered p1..pn),
/// equal aspect ratio, axes "x [m]" / "y [m]", legend. Returns the SVG text (the caller writes files).
///
/// Up to 8 runs get a colour and a legend entry each; more are drawn in one colour under one
/// entry. Each run's start is a hollow circle. Non-finite samples are skipped (the line breaks
/// there); an error is returned when nothing is finite or a coordinate is beyond ±[`LIMIT`].
pub fn path_svg(title: &str, waypoints: &[Pose<f64>], runs: &[Run<'_>]) -> Result<String, PlotError> {
    // Extent of everything drawn.
    let (mut ex, mut ey) = (Extent::EMPTY, Extent::EMPTY);
    for p in waypoints.iter().filter(|p| finite_point(p)) {
        ex.add(p.x, "waypoint x")?;
        ey.add(p.y, "waypoint y")?;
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
    // Spans in metres; all points equal gives a 1 m window.
    let floor = 1e-6 * ex.lo.abs().max(ex.hi.abs()).max(ey.lo.abs()).max(ey.hi.abs()).max(1.0);
    let (mut span_x, mut span_y) = (ex.span(), ey.span());
    if span_x.max(span_y) < floor {
        (span_x, span_y) = (1.0, 1.0);
    }
    span_x = span_x.max(floor);
    span_y = span_y.max(floor);

    // Plot area shaped like the data, within [PLOT_MIN_SIDE, PLOT_MAX_SIDE].
    let r = span_y / span_x;
    let (pw, ph) = if r <= 1.0 {
        (PLOT_MAX_SIDE, (PLOT_MAX_SIDE * r).clamp(PLOT_MIN_SIDE, PLOT_MAX_SIDE))
    } else {
        ((PLOT_MAX_SIDE / r).clamp(PLOT_MIN_SIDE, PLOT_MAX_SIDE), PLOT_MAX_SIDE)
    };
    let (pw, ph) = (pw + 2.0 * PLOT_PAD, ph + 2.0 * PLOT_PAD);

    // Legend entries.
    let many = runs.len() > MAX_LEGEND_RUNS;
    let colour = |i: usize| -> RGBAColor {
        if many {
            PALETTE[0].mix(0.75)
        } else {
            PALETTE[i % PALETTE.len()].mix(1.0)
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
            entries.push((Symbol::Hollow(RGBColor(90, 90, 90).mix(1.0)), "start".into()));
        }
    }
    if !waypoints.is_empty() {
        let text = if waypoints.len() == 1 {
            "target p1".to_owned()
        } else {
            format!("waypoints p1..p{}", waypoints.len())
        };
        entries.push((Symbol::Waypoint, text));
    }
    let legend_w = entries
        .iter()
        .map(|(_, t)| text_width(t, LEGEND_SIZE))
        .max()
        .unwrap_or(0)
        + 56;
    let legend_col = (legend_w + 2 * MARGIN as i32) as u32;

    let title_h = if title.is_empty() { 0 } else { 40 };
    let width = MARGIN + Y_LABEL_AREA + pw as u32 + legend_col + MARGIN;
    let height = title_h + MARGIN + ph as u32 + X_LABEL_AREA + MARGIN;

    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let area = if title.is_empty() {
            root.clone()
        } else {
            root.titled(title, font(TITLE_SIZE)).map_err(draw_err)?
        };
        let mut builder = ChartBuilder::on(&area);
        builder
            .margin(MARGIN)
            .margin_right(MARGIN + legend_col)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA);

        // Equal aspect: a dummy build gives the pixel area (plotters maps [lo, hi] onto
        // [x0, x1 − 1] and [y1 − 1, y0]); choose the ranges so that both axes have the same
        // pixels per metre `s`.
        let (xr, yr) = builder
            .build_cartesian_2d(0.0..1.0, 0.0..1.0)
            .map_err(draw_err)?
            .plotting_area()
            .get_pixel_range();
        let (wpx, hpx) = (f64::from(xr.end - xr.start - 1), f64::from(yr.end - yr.start - 1));
        let s = ((wpx - 2.0 * PLOT_PAD) / span_x).min((hpx - 2.0 * PLOT_PAD) / span_y);
        if !(s.is_finite() && s > 0.0) {
            return Err(PlotError::Draw("the plotting area is too small".into()));
        }
        let (cx, cy) = (ex.mid(), ey.mid());
        let x_range = (cx - 0.5 * wpx / s)..(cx + 0.5 * wpx / s);
        let y_range = (cy - 0.5 * hpx / s)..(cy + 0.5 * hpx / s);
        let mut chart = builder
            .build_cartesian_2d(x_range, y_range)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style(font(TICK_SIZE))
            .axis_desc_style(font(DESC_SIZE))
            .light_line_style(WHITE)
            .bold_line_style(GRID)
            .draw()
            .map_err(draw_err)?;

        let to_px = |p: &Pose<f64>| finite_point(p).then(|| chart.backend_coord(&(p.x, p.y)));
        let per_run = (MAX_PATH_POINTS / runs.len().max(1)).max(MIN_POINTS_PER_RUN);
        let width_line = if many { 1 } else { 2 };
        for (i, run) in runs.iter().enumerate() {
            let samples = &run.outcome.samples;
            let keep = downsample(samples, per_run);
            draw_polyline(
                &root,
                keep.iter().map(|&j| to_px(&samples[j].pose)),
                colour(i).stroke_width(width_line),
            )?;
        }
        // Start markers above every line.
        for (i, run) in runs.iter().enumerate() {
            let start = run.outcome.samples.iter().find_map(|s| to_px(&s.pose));
            if let Some(p) = start {
                let c = if many { colour(i) } else { colour(i).mix(1.0) };
                root.draw(&Circle::new(p, START_RADIUS, c.stroke_width(2)))
                    .map_err(draw_err)?;
            }
        }
        // Waypoints: marker, arrow, label on the side away from the others' centroid.
        let finite: Vec<&Pose<f64>> = waypoints.iter().filter(|p| finite_point(p)).collect();
        let n = finite.len().max(1) as f64;
        let centroid = (
            finite.iter().map(|p| p.x).sum::<f64>() / n,
            finite.iter().map(|p| p.y).sum::<f64>() / n,
        );
        for (i, p) in waypoints.iter().enumerate() {
            let Some(c) = to_px(p) else { continue };
            let c = (f64::from(c.0), f64::from(c.1));
            draw_waypoint(&root, c, p.theta)?;
            let theta = if p.theta.is_finite() { p.theta } else { 0.0 };
            // Screen direction of the left normal of the heading, and its opposite.
            let normal = (-theta.sin(), -theta.cos());
            let away = (p.x - centroid.0, -(p.y - centroid.1));
            let sign = if normal.0 * away.0 + normal.1 * away.1 >= 0.0 { 1.0 } else { -1.0 };
            let at = (
                (c.0 + sign * LABEL_OFFSET * normal.0).round() as i32,
                (c.1 + sign * LABEL_OFFSET * normal.1).round() as i32,
            );
            root.draw(&Text::new(
                format!("p{}", i + 1),
                at,
                font(MARK_SIZE).pos(Pos::new(HPos::Center, VPos::Center)),
            ))
            .map_err(draw_err)?;
        }
        // Legend in its own column right of the plot.
        if !entries.is_empty() {
            draw_legend(&root, (xr.end + 2 * MARGIN as i32, yr.start), &entries)?;
        }
        root.present().map_err(draw_err)?;
    }
    finish(buf)
}

/// Commands against time: two stacked panels, v(t) [m/s] and ω(t) [rad/s], with the switch times of
/// `outcome.switches` marked as thin vertical lines (and the arrival time if any), axes labelled with units.
///
/// Each switch line is labelled with the index it switches to (labels closer than a few pixels
/// to the previous one are left out). Non-finite samples are skipped; an error is returned when
/// there is no sample with a finite time or a value is beyond ±[`LIMIT`].
pub fn commands_svg(title: &str, outcome: &sim::Outcome) -> Result<String, PlotError> {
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
        return Err(PlotError::Draw("nothing to draw: no sample with a finite time".into()));
    }
    let (t0, t1) = if et.span() > 0.0 {
        (et.lo, et.hi)
    } else {
        (et.lo, et.lo + 1.0)
    };
    let t1 = t1.max(t0 + 1e-9 * t0.abs().max(1.0));
    // Both panels include 0.
    ev.add(0.0, "v")?;
    ew.add(0.0, "omega")?;
    let v_range = ev.range(0.08, 1e-3);
    let w_range = ew.range(0.08, 1e-3);

    let legend: Vec<(Symbol, String)> = {
        let mut e = Vec::new();
        if !outcome.switches.is_empty() {
            e.push((Symbol::Line(SWITCH_GREY.mix(1.0), 1), "switch to p_i".to_owned()));
        }
        if outcome.arrival_time.is_some_and(f64::is_finite) {
            e.push((Symbol::Line(ARRIVAL_RED.mix(1.0), 2), "arrival".to_owned()));
        }
        e
    };
    let legend_w = legend
        .iter()
        .map(|(_, t)| text_width(t, LEGEND_SIZE))
        .max()
        .map_or(0, |w| w + 56 + 2 * MARGIN as i32) as u32;

    let (width, height) = (MARGIN + Y_LABEL_AREA + 760 + legend_w + MARGIN, 640);
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let area = if title.is_empty() {
            root.clone()
        } else {
            root.titled(title, font(TITLE_SIZE)).map_err(draw_err)?
        };
        // Equal plot heights: the lower panel carries the time axis description.
        let (_, h) = area.dim_in_pixel();
        let top_h = (h.saturating_sub(X_LABEL_AREA + 30)) / 2 + 30;
        let (upper, lower) = area.split_vertically(top_h);

        let switch_style = SWITCH_GREY.stroke_width(1);
        let arrival_style = ARRIVAL_RED.stroke_width(2);
        let arrival = outcome.arrival_time.filter(|t| t.is_finite() && (t0..=t1).contains(t));
        let mut upper_px = (0, 0);
        for (panel, (lo, hi), desc, x_area, which) in [
            (&upper, v_range, "v [m/s]", 30, 0),
            (&lower, w_range, "ω [rad/s]", X_LABEL_AREA, 1),
        ] {
            let mut chart = ChartBuilder::on(panel)
                .margin_left(MARGIN)
                .margin_right(MARGIN + legend_w)
                .margin_top(if which == 0 { MARGIN + 10 } else { 0 })
                .x_label_area_size(x_area)
                .y_label_area_size(Y_LABEL_AREA)
                .build_cartesian_2d(t0..t1, lo..hi)
                .map_err(draw_err)?;
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(desc)
                .label_style(font(TICK_SIZE))
                .axis_desc_style(font(DESC_SIZE))
                .light_line_style(WHITE)
                .bold_line_style(GRID);
            if which == 1 {
                mesh.x_desc("t [s]");
            }
            mesh.draw().map_err(draw_err)?;

            let vline = |t: f64| [(t, lo), (t, hi)];
            for sw in outcome.switches.iter().filter(|s| (t0..=t1).contains(&s.t)) {
                chart
                    .draw_series(std::iter::once(PathElement::new(vline(sw.t), switch_style)))
                    .map_err(draw_err)?;
            }
            if let Some(t) = arrival {
                chart
                    .draw_series(std::iter::once(PathElement::new(vline(t), arrival_style)))
                    .map_err(draw_err)?;
            }
            let value = |s: &Sample| if which == 0 { s.command.v } else { s.command.omega };
            let keep = envelope(samples, COMMAND_BUCKETS, value);
            let to_px = |s: &Sample| {
                let y = value(s);
                (s.t.is_finite() && y.is_finite()).then(|| chart.backend_coord(&(s.t, y)))
            };
            draw_polyline(
                &root,
                keep.iter().map(|&j| to_px(&samples[j])),
                PALETTE[which].stroke_width(2),
            )?;
            if which == 0 {
                let (xr, yr) = chart.plotting_area().get_pixel_range();
                upper_px = (xr.end, yr.start);
                // Switch labels along the top edge of the upper panel.
                let mut last_x = i32::MIN;
                for sw in outcome.switches.iter().filter(|s| (t0..=t1).contains(&s.t)) {
                    let (x, _) = chart.backend_coord(&(sw.t, hi));
                    if x - last_x < 26 {
                        continue;
                    }
                    last_x = x;
                    root.draw(&Text::new(
                        format!("p{}", sw.to_index),
                        (x, yr.start - 3),
                        font(TICK_SIZE).pos(Pos::new(HPos::Center, VPos::Bottom)),
                    ))
                    .map_err(draw_err)?;
                }
            }
        }
        if !legend.is_empty() {
            draw_legend(&root, (upper_px.0 + 2 * MARGIN as i32, upper_px.1), &legend)?;
        }
        root.present().map_err(draw_err)?;
    }
    finish(buf)
}
