//! The figures: the path in the plane ([`path_svg`], [`path_svg_with_curve`]) and the commands
//! against time ([`commands_svg`], [`commands_svg_with_limits`]).

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::{
    Axis, Extent, Frame, clip_label, finite_point, font, label_area, nice_step, style_mesh,
    tick_formatter, ticks,
};
use super::draw::{
    Symbol, canvas, changes, downsample, draw_curve, draw_legend, draw_waypoint, envelope, finish,
    legend_column, round,
};
use super::{
    ARRIVAL_RED, ARROW_LEN, COMMAND_BUCKETS, COMMANDS_HEIGHT, COMMANDS_PLOT_WIDTH, CURVE_GREY,
    LABEL_OFFSET, LIMIT_GOLD, MARGIN, MARK_SIZE, MAX_LEGEND_RUNS, MAX_PATH_POINTS,
    MIN_POINTS_PER_RUN, PALETTE, PLOT_MAX_SIDE, PLOT_MIN_SIDE, PLOT_PAD, PlotError, Run,
    START_RADIUS, SWITCH_GREY, SWITCH_LABEL_GAP, TICK_SIZE, TICK_SPACING, TITLE_AREA, X_LABEL_AREA,
    Y_LABEL_AREA, draw_err, fpx, px, upx,
};
use crate::limits::Limits;
use crate::pose::Pose;
use crate::sim::{self, Sample};

/// x–y plot: trajectories, the waypoint poses (marked, with short heading arrows, numbered p1..pn),
/// equal aspect ratio, axes `x \[m\]` / `y \[m\]`, legend. Returns the SVG text (the caller writes files).
///
/// Up to 8 runs get a colour and a legend entry each (the first drawn widest, so overlapping
/// runs stay visible); more are drawn in one colour under one entry "trajectories (n)". Each run's
/// start is a hollow circle. The legend sits right of the plot, never over the data. Non-finite
/// samples are skipped (the line breaks there); an error is returned when nothing is finite or a
/// coordinate is beyond ±[`LIMIT`](super::LIMIT).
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
    let legend_col = legend_column(&entries);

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
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc("x [m]")
            .y_desc("y [m]");
        style_mesh(&mut mesh);
        mesh.draw().map_err(draw_err)?;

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
/// error is returned when no sample has a finite time or a value is beyond ±[`LIMIT`](super::LIMIT).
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
    let legend_col = legend_column(&legend);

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
                .y_desc(desc);
            style_mesh(&mut mesh);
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
