//! The figure of a sweep, `robustness.svg` (proofs/robustness.md §5), drawn with `plotters`' SVG
//! backend like the figures of [`crate::plot`]: a heat map of the success rate over the two
//! chosen axes, with h_max (convergence.md §5) marked where the period is one of them, and per cell the
//! distributions (median, 90th and 99th percentiles, largest) of the final distance and of the
//! arrival time.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Axes, CellStats, Percentiles, Report, axis_position};
use crate::sweep::Axis;

/// Why the figure could not be drawn.
#[derive(Debug, thiserror::Error)]
#[error("robustness.svg: {0}")]
pub struct FigureError(String);

fn err<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError(e.to_string())
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

const WIDTH: i32 = 1200;
const MAP_TOP: i32 = 70;
const MAP_LEFT: i32 = 190;
const MAP_RIGHT: i32 = 1080;
/// Height of one row of the heat map [px], and its most.
const ROW: i32 = 60;
const PANEL_HEIGHT: i32 = 300;
const PANEL_LEFT: i32 = 110;
const PANEL_RIGHT: i32 = 1160;
const GAP: i32 = 110;
const FONT: &str = "sans-serif";
const GREY: RGBColor = RGBColor(200, 200, 200);
const LINE: RGBColor = RGBColor(31, 119, 180);
const HMAX: RGBColor = RGBColor(20, 20, 20);

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font()).color(&BLACK)
}

fn text(area: &Area<'_>, s: &str, at: (i32, i32), size: f64, pos: Pos) -> Result<(), FigureError> {
    area.draw(&Text::new(s.to_owned(), at, font(size).pos(pos)))
        .map_err(err)
}

/// The colour of a success rate r in [0, 1]: red, through yellow, to green.
fn ramp(r: f64) -> RGBColor {
    let stops = [
        (215.0, 48.0, 39.0),
        (254.0, 224.0, 139.0),
        (26.0, 152.0, 80.0),
    ];
    let r = r.clamp(0.0, 1.0) * 2.0;
    let (a, b, f) = if r <= 1.0 {
        (stops[0], stops[1], r)
    } else {
        (stops[1], stops[2], r - 1.0)
    };
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The key of an axis with its unit, for the figure.
fn axis_title(axis: Axis) -> &'static str {
    match axis {
        Axis::Period => "sampling period h",
        Axis::Noise => "noise σ_p / σ_θ",
        Axis::Latency => "latency d [samples]",
        Axis::SV => "speed factor s_v",
        Axis::SOmega => "turn-rate factor s_ω",
        Axis::TauA => "actuator lag τ_a",
    }
}

/// Dashed vertical line from y0 to y1 at x.
fn dashed(area: &Area<'_>, x: i32, y0: i32, y1: i32, color: RGBColor) -> Result<(), FigureError> {
    let mut y = y0;
    while y < y1 {
        let end = (y + 8).min(y1);
        area.draw(&PathElement::new(
            vec![(x, y), (x, end)],
            color.stroke_width(2),
        ))
        .map_err(err)?;
        y += 14;
    }
    Ok(())
}

/// The x position of h_max among the columns of the sorted periods `hs` (column j centred at
/// `left + (j + 1/2)·w`), interpolated in log h between neighbours, clamped to the map's edges.
fn h_max_position(hs: &[f64], h_max: f64, left: i32, w: f64) -> Option<i32> {
    if hs.len() < 2 || !hs.windows(2).all(|p| p[0] < p[1]) || h_max.is_nan() || h_max <= 0.0 {
        return None;
    }
    let n = hs.len();
    let col = if h_max <= hs[0] {
        -0.5
    } else if h_max >= hs[n - 1] {
        n as f64 - 0.5
    } else {
        let j = hs.iter().rposition(|&h| h <= h_max).unwrap_or(0);
        j as f64 + (h_max / hs[j]).ln() / (hs[j + 1] / hs[j]).ln()
    };
    Some(left + ((col + 0.5) * w).round() as i32)
}

/// The SVG text of the figure of `report`.
pub fn svg(report: &Report) -> Result<String, FigureError> {
    let h = &report.header;
    let axes = &h.axes;
    let [a, b] = h.heatmap_axes();
    let (na, nb) = (axes.len(a), axes.len(b));
    let cells = axes.cells();
    if cells.is_empty() || na == 0 || nb == 0 {
        return Err(FigureError("the sweep has no cells".into()));
    }
    let map_height = ROW * nb as i32;
    let panel1_top = MAP_TOP + map_height + GAP;
    let panel2_top = panel1_top + PANEL_HEIGHT + GAP;
    let height = panel2_top + PANEL_HEIGHT + 80;
    let mut buf = String::new();
    {
        let root =
            SVGBackend::with_string(&mut buf, (WIDTH as u32, height as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        text(
            &root,
            &format!(
                "{}: success rate over {} × {} ({} runs per cell, {} cells)",
                h.scenario,
                a.key(),
                b.key(),
                h.runs_per_cell,
                cells.len()
            ),
            (WIDTH / 2, 25),
            22.0,
            Pos::new(HPos::Center, VPos::Center),
        )?;
        heat_map(&root, report, [a, b])?;
        let stats = &report.cells;
        distributions(
            &root,
            axes,
            stats,
            panel1_top,
            "final distance |p − p_n| [m] per cell (log scale): median ●, p90 and p99 −, max ▲",
            |c| c.final_distance,
            true,
            h.duration,
        )?;
        distributions(
            &root,
            axes,
            stats,
            panel2_top,
            "arrival time [s] per cell, over the runs that arrived: median ●, p90 and p99 −, max ▲",
            |c| c.arrival_time,
            false,
            h.duration,
        )?;
        root.present().map_err(err)?;
    }
    Ok(buf)
}

fn heat_map(root: &Area<'_>, report: &Report, [a, b]: [Axis; 2]) -> Result<(), FigureError> {
    let h = &report.header;
    let axes = &h.axes;
    let (na, nb) = (axes.len(a), axes.len(b));
    let (pa, pb) = (axis_position(a), axis_position(b));
    let mut runs = vec![0usize; na * nb];
    let mut arrived = vec![0usize; na * nb];
    for (cell, s) in axes.cells().iter().zip(&report.cells) {
        let g = cell.coords[pa] * nb + cell.coords[pb];
        runs[g] += s.runs;
        arrived[g] += s.arrived;
    }
    let w = f64::from(MAP_RIGHT - MAP_LEFT) / na as f64;
    for i in 0..na {
        for j in 0..nb {
            let x0 = MAP_LEFT + (i as f64 * w).round() as i32;
            let x1 = MAP_LEFT + ((i + 1) as f64 * w).round() as i32;
            let y0 = MAP_TOP + ROW * j as i32;
            let g = i * nb + j;
            let (color, label) = if runs[g] == 0 {
                (GREY, "-".to_owned())
            } else {
                let r = arrived[g] as f64 / runs[g] as f64;
                (ramp(r), format!("{:.1} %", 100.0 * r))
            };
            root.draw(&Rectangle::new([(x0, y0), (x1, y0 + ROW)], color.filled()))
                .map_err(err)?;
            root.draw(&Rectangle::new(
                [(x0, y0), (x1, y0 + ROW)],
                WHITE.stroke_width(2),
            ))
            .map_err(err)?;
            text(
                root,
                &label,
                ((x0 + x1) / 2, y0 + ROW / 2),
                17.0,
                Pos::new(HPos::Center, VPos::Center),
            )?;
        }
    }
    let bottom = MAP_TOP + ROW * nb as i32;
    for i in 0..na {
        let x = MAP_LEFT + ((i as f64 + 0.5) * w).round() as i32;
        text(
            root,
            &axes.label(a, i),
            (x, bottom + 16),
            15.0,
            Pos::new(HPos::Center, VPos::Center),
        )?;
    }
    text(
        root,
        &format!(
            "{} (columns); cells: runs that arrived within {} s",
            axis_title(a),
            h.duration
        ),
        ((MAP_LEFT + MAP_RIGHT) / 2, bottom + 40),
        16.0,
        Pos::new(HPos::Center, VPos::Center),
    )?;
    for j in 0..nb {
        text(
            root,
            &axes.label(b, j),
            (MAP_LEFT - 10, MAP_TOP + ROW * j as i32 + ROW / 2),
            15.0,
            Pos::new(HPos::Right, VPos::Center),
        )?;
    }
    text(
        root,
        &format!("rows: {}", axis_title(b)),
        (MAP_LEFT - 10, MAP_TOP - 14),
        15.0,
        Pos::new(HPos::Right, VPos::Center),
    )?;
    let marked = (a == Axis::Period)
        .then(|| h_max_position(&axes.period, h.h_max, MAP_LEFT, w))
        .flatten();
    if let Some(x) = marked {
        dashed(root, x, MAP_TOP - 8, bottom + 4, HMAX)?;
        text(
            root,
            &format!("h_max = {:.1} ms (convergence.md §5)", h.h_max * 1e3),
            (x + 6, MAP_TOP - 14),
            15.0,
            Pos::new(HPos::Left, VPos::Center),
        )?;
    }
    Ok(())
}

/// One panel of per-cell distributions of the statistic `pick`.
#[allow(clippy::too_many_arguments)]
fn distributions(
    root: &Area<'_>,
    axes: &Axes,
    stats: &[CellStats],
    top: i32,
    title: &str,
    pick: fn(&CellStats) -> Option<Percentiles>,
    log: bool,
    duration: f64,
) -> Result<(), FigureError> {
    let n = stats.len().max(1);
    let bottom = top + PANEL_HEIGHT;
    let w = f64::from(PANEL_RIGHT - PANEL_LEFT) / n as f64;
    // The y range: decades spanning the positive values on a log scale (at most 16), else
    // [0, duration].
    let values: Vec<f64> = stats
        .iter()
        .filter_map(pick)
        .flat_map(|p| [p.p50, p.p90, p.p99, p.max])
        .filter(|v| v.is_finite())
        .collect();
    let (lo, hi) = if log {
        let pos = values.iter().copied().filter(|&v| v > 0.0);
        let min = pos.clone().fold(f64::INFINITY, f64::min);
        let max = pos.fold(0.0, f64::max);
        if min.is_finite() && max > 0.0 {
            let hi = max.log10().ceil().max(min.log10().floor() + 1.0);
            (min.log10().floor().max(hi - 16.0), hi)
        } else {
            (-3.0, 0.0)
        }
    } else {
        (0.0, duration)
    };
    let y_of = |v: f64| -> i32 {
        let u = if log {
            (v.max(10f64.powf(lo)).log10() - lo) / (hi - lo)
        } else {
            (v - lo) / (hi - lo)
        };
        bottom - (u.clamp(0.0, 1.0) * f64::from(PANEL_HEIGHT)).round() as i32
    };
    root.draw(&Rectangle::new(
        [(PANEL_LEFT, top), (PANEL_RIGHT, bottom)],
        GREY.stroke_width(1),
    ))
    .map_err(err)?;
    text(
        root,
        title,
        ((PANEL_LEFT + PANEL_RIGHT) / 2, top - 16),
        16.0,
        Pos::new(HPos::Center, VPos::Center),
    )?;
    // y ticks.
    let ticks: Vec<f64> = if log {
        let mut t = Vec::new();
        let step = ((hi - lo) / 8.0).ceil().max(1.0);
        let mut e = lo;
        while e <= hi {
            t.push(e);
            e += step;
        }
        t
    } else {
        (0..=6).map(|j| duration * j as f64 / 6.0).collect()
    };
    for t in ticks {
        let (y, label) = if log {
            (y_of(10f64.powf(t)), format!("1e{t}"))
        } else {
            (y_of(t), format!("{t:.0}"))
        };
        root.draw(&PathElement::new(
            vec![(PANEL_LEFT - 5, y), (PANEL_RIGHT, y)],
            RGBColor(235, 235, 235).stroke_width(1),
        ))
        .map_err(err)?;
        text(
            root,
            &label,
            (PANEL_LEFT - 8, y),
            14.0,
            Pos::new(HPos::Right, VPos::Center),
        )?;
    }
    // Groups of the first axis with more than one value, separated and labelled.
    let group_axis = Axis::ALL.into_iter().find(|&ax| axes.len(ax) > 1);
    if let Some(ax) = group_axis {
        let size: usize = Axis::ALL[axis_position(ax) + 1..]
            .iter()
            .map(|&x| axes.len(x))
            .product();
        for g in 0..axes.len(ax) {
            let x0 = PANEL_LEFT + ((g * size) as f64 * w).round() as i32;
            let x1 = PANEL_LEFT + (((g + 1) * size) as f64 * w).round() as i32;
            if g > 0 {
                root.draw(&PathElement::new(
                    vec![(x0, top), (x0, bottom)],
                    GREY.stroke_width(1),
                ))
                .map_err(err)?;
            }
            text(
                root,
                &axes.label(ax, g),
                ((x0 + x1) / 2, bottom + 16),
                14.0,
                Pos::new(HPos::Center, VPos::Center),
            )?;
        }
        text(
            root,
            &format!(
                "cells in index order, grouped by {} (within a group: the other axes)",
                axis_title(ax)
            ),
            ((PANEL_LEFT + PANEL_RIGHT) / 2, bottom + 40),
            15.0,
            Pos::new(HPos::Center, VPos::Center),
        )?;
    }
    for (c, s) in stats.iter().enumerate() {
        let Some(p) = pick(s) else {
            continue;
        };
        let x = PANEL_LEFT + ((c as f64 + 0.5) * w).round() as i32;
        root.draw(&PathElement::new(
            vec![(x, y_of(p.p50)), (x, y_of(p.max))],
            LINE.stroke_width(1),
        ))
        .map_err(err)?;
        for q in [p.p90, p.p99] {
            let y = y_of(q);
            root.draw(&PathElement::new(
                vec![(x - 2, y), (x + 2, y)],
                LINE.stroke_width(1),
            ))
            .map_err(err)?;
        }
        root.draw(&Circle::new((x, y_of(p.p50)), 2, LINE.filled()))
            .map_err(err)?;
        let y = y_of(p.max);
        root.draw(&Polygon::new(
            vec![(x - 2, y + 2), (x + 2, y + 2), (x, y - 2)],
            RGBColor(214, 39, 40).filled(),
        ))
        .map_err(err)?;
    }
    Ok(())
}
