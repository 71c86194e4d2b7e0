//! The SVG figures (proofs/plot.md): labels with units, equal aspect, waypoints, downsampling,
//! switch lines, and degenerate input. The figures are parsed as XML (`roxmltree`) and checked
//! through the coordinates of what they draw.
#![cfg(feature = "plot")]

mod common;

use common::fixtures::{CORRIDOR, CORRIDOR_GOAL, CORRIDOR_START, corridor_sequencer};
use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::plot::{self, Run, commands_svg, downsample, path_svg};
use sordalen::sequencer::Config;
use sordalen::sim::{Outcome, Sample, Settings, SwitchRecord, run_path, run_point};
use sordalen::{Command, Gains, Limits, Phase, PointLaw, Pose};

/// Fill of the waypoint markers (black), and the stroke colours of the first run (Tableau blue),
/// of the switch lines and of the arrival line, as `src/tools/plot/mod.rs` defines them.
const WAYPOINT_FILL: &str = "#000000";
const FIRST_RUN: &str = "#1F77B4";
const SWITCH_GREY: &str = "#969696";
const ARRIVAL_RED: &str = "#C81E1E";
/// The stroke of the second run (Tableau orange: the ω curve) and of the limit lines.
const SECOND_RUN: &str = "#FF7F0E";
const LIMIT_GOLD: &str = "#BE8C00";
/// The grid lines, which span the plotting area.
const GRID_GREY: &str = "#E1E1E1";
/// Document units per displayed pixel (`SS` in src/tools/plot/mod.rs).
const UNITS_PER_PX: f64 = 4.0;
/// Least distance of every drawn point from the frame of the path figure [displayed px]
/// (`PLOT_PAD` in src/tools/plot/mod.rs).
const PLOT_PAD: f64 = 44.0;
/// Longest segment of a simplified curve [displayed px] (`SIMPLIFY_MAX_LEN`).
const SIMPLIFY_MAX_LEN: f64 = 6.0;
/// Least distance between two switch labels [displayed px] (`SWITCH_LABEL_GAP`).
const SWITCH_LABEL_GAP: f64 = 26.0;
/// Displayed length of the heading arrows and distance of the waypoint labels from their markers
/// [px] (`ARROW_LEN`, `LABEL_OFFSET` in src/tools/plot/mod.rs).
const ARROW_LEN: f64 = 30.0;
const LABEL_OFFSET: f64 = 17.0;

/// Rounding of one coordinate to the SVG's integer document units: at most half a unit.
const ROUNDING: f64 = 0.5;
/// Greatest distance of a sample of a 40 001-sample corridor run from the drawn curve, in
/// displayed pixels: the simplification tolerance (1/8 px) plus the rounding of the vertices
/// (1/8 px per coordinate with 4 document units per pixel) plus the error of the map recovered from
/// the rounded marker centres (~1/8 px): 0.4 px in all; measured 0.180 px.
const CURVE_DEVIATION_PX: f64 = 0.4;
/// The Fig. 4 setting with 64 runs of 40 001 samples each must stay below this size [bytes]
/// (measured: 51 476 bytes; the commands figure of one such run: 12 176 bytes).
const MANY_RUNS_SVG_LIMIT: usize = 300_000;

// ---------------------------------------------------------------------------------------------
// Reading the SVG.

/// A `<line>` element: (stroke, (x1, y1), (x2, y2)).
type Segment = (String, (f64, f64), (f64, f64));

struct Svg {
    /// Document units per displayed pixel: `viewBox` width / `width`.
    scale: f64,
    texts: Vec<(String, f64, f64)>,
    /// (cx, cy, r, fill, stroke)
    circles: Vec<(f64, f64, f64, String, String)>,
    /// (stroke, points)
    polylines: Vec<(String, Vec<(f64, f64)>)>,
    /// (fill, points)
    polygons: Vec<(String, Vec<(f64, f64)>)>,
    /// `<line>` elements: (stroke, (x1, y1), (x2, y2)), the grid.
    segments: Vec<Segment>,
}

fn points(s: &str) -> Vec<(f64, f64)> {
    s.split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect()
}

/// Parses `svg` as XML and checks it is a complete SVG document whose numbers are all finite.
fn parse(svg: &str) -> Svg {
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite number in the SVG"
    );
    let doc = roxmltree::Document::parse(svg).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let num = |n: roxmltree::Node, a: &str| -> f64 {
        n.attribute(a)
            .unwrap_or_else(|| panic!("attribute {a}"))
            .parse()
            .unwrap_or_else(|_| panic!("numeric {a}"))
    };
    let width = num(root, "width");
    let view: Vec<f64> = root
        .attribute("viewBox")
        .expect("viewBox")
        .split_whitespace()
        .map(|v| v.parse().expect("viewBox number"))
        .collect();
    assert_eq!(view.len(), 4);
    assert!(width > 0.0 && view[2] > 0.0 && view[3] > 0.0);
    let mut out = Svg {
        scale: view[2] / width,
        texts: vec![],
        circles: vec![],
        polylines: vec![],
        polygons: vec![],
        segments: vec![],
    };
    let attr = |n: roxmltree::Node, a: &str| n.attribute(a).unwrap_or("").to_owned();
    for n in root.descendants().filter(roxmltree::Node::is_element) {
        match n.tag_name().name() {
            "text" => out.texts.push((
                n.text().unwrap_or("").trim().to_owned(),
                num(n, "x"),
                num(n, "y"),
            )),
            "circle" => out.circles.push((
                num(n, "cx"),
                num(n, "cy"),
                num(n, "r"),
                attr(n, "fill"),
                attr(n, "stroke"),
            )),
            "polyline" => out
                .polylines
                .push((attr(n, "stroke"), points(&attr(n, "points")))),
            "polygon" => out
                .polygons
                .push((attr(n, "fill"), points(&attr(n, "points")))),
            "line" => out.segments.push((
                attr(n, "stroke"),
                (num(n, "x1"), num(n, "y1")),
                (num(n, "x2"), num(n, "y2")),
            )),
            _ => {}
        }
    }
    out
}

impl Svg {
    fn has_text(&self, t: &str) -> bool {
        self.texts.iter().any(|(s, _, _)| s == t)
    }

    /// Centres of the filled black circles in document order: the waypoint markers (then the
    /// legend's waypoint symbol).
    fn markers(&self) -> Vec<(f64, f64)> {
        self.circles
            .iter()
            .filter(|c| c.3 == WAYPOINT_FILL)
            .map(|c| (c.0, c.1))
            .collect()
    }

    /// The plotting area (x_min, x_max, y_min, y_max) in document units: the extent of the grid
    /// lines, which span it.
    fn frame(&self) -> (f64, f64, f64, f64) {
        let grid = || self.segments.iter().filter(|l| l.0 == GRID_GREY);
        let (mut f, mut h, mut v) = (
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            0,
            0,
        );
        for (_, a, b) in grid() {
            if a.1 == b.1 {
                // Horizontal: spans the plotting area in x.
                (f.0, f.1, h) = (f.0.min(a.0).min(b.0), f.1.max(a.0).max(b.0), h + 1);
            } else if a.0 == b.0 {
                (f.2, f.3, v) = (f.2.min(a.1).min(b.1), f.3.max(a.1).max(b.1), v + 1);
            }
        }
        assert!(h > 0 && v > 0, "no grid lines of both orientations");
        f
    }

    /// The panels' y ranges (y_min, y_max) in document units: the distinct extents of the
    /// vertical grid lines (one per panel).
    fn panels(&self) -> Vec<(f64, f64)> {
        let mut p: Vec<(f64, f64)> = self
            .segments
            .iter()
            .filter(|l| l.0 == GRID_GREY && l.1.0 == l.2.0)
            .map(|l| (l.1.1.min(l.2.1), l.1.1.max(l.2.1)))
            .collect();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        p.dedup();
        p
    }

    fn lines(&self, stroke: &str) -> Vec<&Vec<(f64, f64)>> {
        self.polylines
            .iter()
            .filter(|(s, _)| s == stroke)
            .map(|(_, p)| p)
            .collect()
    }
}

/// The map from metres to document units recovered from the markers of `waypoints`:
/// (s, X₀, Y₀) with X = X₀ + s·x, Y = Y₀ − s·y, by least squares.
fn recover_map(svg: &Svg, waypoints: &[Pose<f64>]) -> (f64, f64, f64) {
    let m = svg.markers();
    let n = waypoints.len() as f64;
    let (mx, my) = (
        waypoints.iter().map(|p| p.x).sum::<f64>() / n,
        waypoints.iter().map(|p| p.y).sum::<f64>() / n,
    );
    let (m_x, m_y) = (
        m[..waypoints.len()].iter().map(|c| c.0).sum::<f64>() / n,
        m[..waypoints.len()].iter().map(|c| c.1).sum::<f64>() / n,
    );
    let (mut num, mut den) = (0.0, 0.0);
    for (p, c) in waypoints.iter().zip(&m) {
        num += (p.x - mx) * (c.0 - m_x) - (p.y - my) * (c.1 - m_y);
        den += (p.x - mx).powi(2) + (p.y - my).powi(2);
    }
    let s = num / den;
    (s, m_x - s * mx, m_y + s * my)
}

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

// ---------------------------------------------------------------------------------------------
// Runs.

fn corridor() -> (Vec<Pose<f64>>, Outcome) {
    let seq = corridor_sequencer(Config::default());
    let settings = Settings::sampled(1e-3).for_duration(40.0);
    let out = run_path(seq, CORRIDOR_START, &settings).expect("run");
    let mut wps: Vec<Pose<f64>> = CORRIDOR.iter().map(|w| w.pose).collect();
    wps.push(CORRIDOR_GOAL);
    (wps, out)
}

/// The point law of Fig. 4 (k = 4.60, γ = 1.35, reference at the origin) from `n` poses on the
/// unit circle with θ₀ = π/2, sampled at `period` for 20 s.
fn fig4(n: usize, period: f64) -> Vec<Outcome> {
    let gains = Gains::new(1.35, 4.60).expect("gains");
    (0..n)
        .map(|i| {
            let phi = 2.0 * PI * i as f64 / n as f64;
            let law = PointLaw::new(gains, Pose::new(0.0, 0.0, 0.0));
            let settings = Settings::sampled(period).for_duration(20.0);
            run_point(law, Pose::new(phi.cos(), phi.sin(), FRAC_PI_2), &settings).expect("run")
        })
        .collect()
}

fn sample(t: f64, x: f64, y: f64, index: usize) -> Sample {
    Sample {
        t,
        clock: t,
        pose: Pose::new(x, y, 0.0),
        command: Command {
            v: t.sin(),
            omega: t.cos(),
        },
        scale: 1.0,
        curvature_kept: true,
        index,
        phase: Phase::Transit,
    }
}

/// A straight run along the x axis from 0 to 1 with `n` samples.
fn straight(n: usize) -> Outcome {
    Outcome {
        samples: (0..n)
            .map(|i| {
                let s = i as f64 / (n.max(2) - 1) as f64;
                sample(s, s, 0.5 * s, 1)
            })
            .collect(),
        switches: vec![],
        arrival_time: None,
        arrival_measured: None,
    }
}

// ---------------------------------------------------------------------------------------------
// §1 Labels.

/// Checks proofs/plot.md §1: both figures label their axes with units, carry the title, and
/// the path legend names each of a few runs and the waypoints, in a column right of every drawn
/// point; the tick labels of both figures have the decimals of their spacing, and no "−0".
#[test]
fn axes_are_labelled_with_units() {
    let (wps, out) = corridor();
    let runs = [
        Run {
            label: "sampled, h = 1 ms",
            outcome: &out,
        },
        Run {
            label: "again",
            outcome: &out,
        },
    ];
    let svg = parse(&path_svg("Fig. 5", &wps, &runs).expect("path figure"));
    // The legend is in its own column right of the plotting area, past every drawn point.
    let (_, frame_right, _, _) = svg.frame();
    let right_of_data = svg
        .lines(FIRST_RUN)
        .into_iter()
        .flatten()
        .chain(svg.markers().iter())
        .map(|p| p.0)
        .fold(frame_right, f64::max);
    for t in ["sampled, h = 1 ms", "again", "start", "waypoints p1..p6"] {
        let x = svg.texts.iter().find(|s| s.0 == t).expect("legend entry").1;
        assert!(
            x > right_of_data,
            "legend entry {t:?} at x = {x}, the data reach {right_of_data}"
        );
    }
    assert_eq!(check_tick_labels(&svg), 2);
    for t in [
        "Fig. 5",
        "x [m]",
        "y [m]",
        "sampled, h = 1 ms",
        "again",
        "start",
        "waypoints p1..p6",
    ] {
        assert!(svg.has_text(t), "path figure lacks the text {t:?}");
    }
    let svg = parse(&commands_svg("Fig. 6", &out).expect("commands figure"));
    for t in [
        "Fig. 6",
        "t [s]",
        "v [m/s]",
        "ω [rad/s]",
        "switch to p_i",
        "arrival",
    ] {
        assert!(svg.has_text(t), "commands figure lacks the text {t:?}");
    }
    // Tick labels: the t axis and the two value axes, with the decimals of their spacing, no
    // negative zero.
    // Two panels: the t axis under each, and the v and ω axes.
    assert_eq!(check_tick_labels(&svg), 4);
}

/// Checks proofs/plot.md §1: up to 8 runs get a legend entry each; more share one entry
/// "trajectories (n)" and their own labels are not written.
#[test]
fn many_runs_share_one_legend_entry() {
    let line = straight(50);
    let labels: Vec<String> = (0..20).map(|i| format!("run {i}")).collect();
    let runs: Vec<Run> = labels
        .iter()
        .map(|l| Run {
            label: l,
            outcome: &line,
        })
        .collect();
    let target = [Pose::new(0.0, 0.0, 0.0)];
    let few = parse(&path_svg("", &target, &runs[..8]).expect("8 runs"));
    assert!((0..8).all(|i| few.has_text(&format!("run {i}"))));
    assert!(few.has_text("target p1"));
    let many = parse(&path_svg("", &target, &runs).expect("20 runs"));
    assert!(many.has_text("trajectories (20)"));
    assert!(!many.texts.iter().any(|t| t.0.starts_with("run ")));
}

// ---------------------------------------------------------------------------------------------
// §2 Equal aspect.

prop_compose! {
    /// 2 to 6 waypoints: the first two at opposite corners of a box of width `w` and height
    /// `w·r` (log-uniform w in [0.01, 100] m, r in [1/20, 20]) centred within ±100 m, the others
    /// inside it, with any heading.
    fn waypoint_box()(
        cx in -100.0..100.0f64, cy in -100.0..100.0f64,
        w in log_uniform(0.01..=100.0), r in log_uniform(0.05..=20.0),
        inner in proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64, heading()), 0..5),
        t0 in heading(), t1 in heading(),
    ) -> Vec<Pose<f64>> {
        let h = w * r;
        let (x0, y0) = (cx - w / 2.0, cy - h / 2.0);
        let mut p = vec![Pose::new(x0, y0, t0), Pose::new(x0 + w, y0 + h, t1)];
        p.extend(inner.into_iter().map(|(a, b, t)| Pose::new(x0 + a * w, y0 + b * h, t)));
        p
    }
}

proptest! {
    /// Checks proofs/plot.md §2: one metre is as long on the x axis as on the y axis, measured
    /// from the SVG coordinates of the markers of two opposite waypoints, for any box shape.
    #[test]
    fn one_metre_is_as_long_on_both_axes(wps in waypoint_box()) {
        let svg = parse(&path_svg("aspect", &wps, &[]).expect("figure"));
        let m = svg.markers();
        prop_assert!(m.len() > wps.len(), "a marker per waypoint and the legend's");
        let (w, h) = (wps[1].x - wps[0].x, wps[1].y - wps[0].y);
        let sx = (m[1].0 - m[0].0) / w;
        let sy = -(m[1].1 - m[0].1) / h;
        // Each marker centre is rounded by ≤ ROUNDING per coordinate, so each difference errs by
        // ≤ 2·ROUNDING, and the scale by ≤ 2·ROUNDING / span.
        let tol = 2.0 * ROUNDING / w + 2.0 * ROUNDING / h;
        prop_assert!((sx - sy).abs() <= tol, "sx = {sx}, sy = {sy}, tol = {tol}");
        // The data lie inside the frame: a scale that fits the plot, not a degenerate one.
        prop_assert!(sx > 0.0);
    }
}

/// The spacing of the numeric tick labels on one axis: labels of the x axis share their y
/// coordinate, labels of the y axis their x coordinate (the most common one in each case).
fn tick_spacing(svg: &Svg, x_axis: bool) -> f64 {
    let numeric: Vec<(f64, f64)> = svg
        .texts
        .iter()
        .filter_map(|(t, x, y)| {
            t.parse::<f64>()
                .ok()
                .map(|v| (v, if x_axis { *y } else { *x }))
        })
        .collect();
    let key = numeric
        .iter()
        .map(|p| p.1)
        .max_by_key(|k| numeric.iter().filter(|p| p.1 == *k).count())
        .expect("tick labels");
    let mut values: Vec<f64> = numeric.iter().filter(|p| p.1 == key).map(|p| p.0).collect();
    values.sort_by(f64::total_cmp);
    assert!(values.len() >= 2, "fewer than two ticks on an axis");
    values
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

/// The decimals of a printed number.
fn decimals(t: &str) -> usize {
    t.split_once('.').map_or(0, |(_, d)| d.len())
}

/// Checks the tick labels of every axis of `svg` (proofs/plot.md §1): the labels of one axis (the
/// x axis: one y coordinate; a value axis: one x coordinate within one panel) are printed with
/// exactly the decimals their spacing needs, max(0, −e) for a spacing m·10^e, m ∈ {1, 2, 5}, and
/// none is a negative zero. Returns the number of axes checked.
fn check_tick_labels(svg: &Svg) -> usize {
    let numeric: Vec<(&str, f64, f64, f64)> = svg
        .texts
        .iter()
        .filter_map(|(t, x, y)| t.parse::<f64>().ok().map(|v| (t.as_str(), v, *x, *y)))
        .collect();
    for (t, v, _, _) in &numeric {
        assert!(!(*v == 0.0 && t.starts_with('-')), "tick label {t:?}");
    }
    let mut groups: Vec<Vec<(&str, f64)>> = Vec::new();
    // The x axes: labels sharing their y coordinate.
    let mut ys: Vec<f64> = numeric.iter().map(|n| n.3).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    let mut on_x_axis = vec![false; numeric.len()];
    for y in ys {
        let g: Vec<usize> = (0..numeric.len()).filter(|&i| numeric[i].3 == y).collect();
        if g.len() >= 2 {
            g.iter().for_each(|&i| on_x_axis[i] = true);
            groups.push(g.iter().map(|&i| (numeric[i].0, numeric[i].1)).collect());
        }
    }
    // The value axes: the other labels, by panel.
    for (lo, hi) in svg.panels() {
        let g: Vec<(&str, f64)> = (0..numeric.len())
            .filter(|&i| !on_x_axis[i] && numeric[i].3 >= lo - 1.0 && numeric[i].3 <= hi + 1.0)
            .map(|i| (numeric[i].0, numeric[i].1))
            .collect();
        if !g.is_empty() {
            groups.push(g);
        }
    }
    for g in &groups {
        assert!(g.len() >= 2, "an axis with fewer than two ticks: {g:?}");
        let mut values: Vec<f64> = g.iter().map(|p| p.1).collect();
        values.sort_by(f64::total_cmp);
        let spacing = values
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        // The spacing is printed to its own last digit, so its exponent is exact.
        #[allow(clippy::cast_possible_truncation)]
        let e = (spacing.log10() + 1e-6).floor() as i64;
        let want = usize::try_from(-e).unwrap_or(0);
        for (t, _) in g {
            assert_eq!(
                decimals(t),
                want,
                "tick {t:?} on an axis ticked every {spacing}"
            );
        }
    }
    groups.len()
}

proptest! {
    /// Checks proofs/plot.md §1: the tick labels of the path figure are printed with the decimals
    /// their spacing needs and never as a negative zero, for any box shape.
    #[test]
    fn tick_labels_have_the_decimals_of_their_spacing(wps in waypoint_box()) {
        let svg = parse(&path_svg("", &wps, &[]).expect("figure"));
        prop_assert_eq!(check_tick_labels(&svg), 2);
    }

    /// Checks proofs/plot.md §2: every point drawn — the waypoint markers and the vertices of a
    /// run through them — lies at least `PLOT_PAD` displayed pixels inside the frame, to the
    /// rounding of one document unit, and the figure is drawn at `UNITS_PER_PX` document units per
    /// displayed pixel.
    #[test]
    fn every_point_lies_the_padding_inside_the_frame(wps in waypoint_box()) {
        let run = Outcome {
            samples: wps.iter().enumerate().map(|(i, p)| sample(i as f64, p.x, p.y, 1)).collect(),
            ..straight(0)
        };
        let svg = parse(&path_svg("", &wps, &[Run { label: "r", outcome: &run }]).expect("figure"));
        prop_assert_eq!(svg.scale, UNITS_PER_PX);
        let (x0, x1, y0, y1) = svg.frame();
        let pad = PLOT_PAD * svg.scale - 2.0 * ROUNDING;
        // The run's curve is the first line of its colour (the legend's comes after).
        let drawn = svg.markers().into_iter().take(wps.len())
            .chain(svg.lines(FIRST_RUN)[0].iter().copied());
        for (x, y) in drawn {
            prop_assert!(x - x0 >= pad && x1 - x >= pad && y - y0 >= pad && y1 - y >= pad,
                "({x}, {y}) within {pad} units of the frame {:?}", (x0, x1, y0, y1));
        }
    }
}

proptest! {
    /// Checks proofs/plot.md §2: both axes of the path figure have the same tick spacing, so the
    /// grid is made of squares.
    #[test]
    fn both_axes_share_the_tick_spacing(wps in waypoint_box()) {
        let svg = parse(&path_svg("", &wps, &[]).expect("figure"));
        let (dx, dy) = (tick_spacing(&svg, true), tick_spacing(&svg, false));
        // The labels are printed with the decimals of the spacing, so parsing them back is exact
        // up to the last printed digit.
        prop_assert!((dx - dy).abs() <= 1e-9 * dx.max(dy), "x ticks every {dx}, y ticks every {dy}");
    }
}

// ---------------------------------------------------------------------------------------------
// §3 Waypoints.

proptest! {
    /// Checks proofs/plot.md §3: every waypoint is marked at its position (on one common map),
    /// numbered p_i `LABEL_OFFSET` from its marker along the normal to θ_i on the side away from
    /// the centroid, and shows its heading with an arrow of fixed length.
    #[test]
    fn waypoints_are_marked_numbered_and_show_their_heading(wps in waypoint_box()) {
        let svg = parse(&path_svg("", &wps, &[]).expect("figure"));
        let (s, x0, y0) = recover_map(&svg, &wps);
        let m = svg.markers();
        let arrows: Vec<&Vec<(f64, f64)>> = svg
            .polygons
            .iter()
            .filter(|p| p.0 == WAYPOINT_FILL)
            .map(|p| &p.1)
            .collect();
        let unit = svg.scale;
        let n = wps.len() as f64;
        let centroid = (
            wps.iter().map(|p| p.x).sum::<f64>() / n,
            wps.iter().map(|p| p.y).sum::<f64>() / n,
        );
        for (i, p) in wps.iter().enumerate() {
            // Position: the recovered map errs by about one rounding; allow 2 units.
            let (px, py) = (x0 + s * p.x, y0 - s * p.y);
            prop_assert!((m[i].0 - px).abs() <= 4.0 * ROUNDING && (m[i].1 - py).abs() <= 4.0 * ROUNDING,
                "p{} drawn at {:?}, expected ({px}, {py})", i + 1, m[i]);
            // Number: the text p_i at LABEL_OFFSET from the marker along the normal to θ_i
            // (−sin θ, −cos θ) in document coordinates, on the side away from the centroid
            // (the same f64 arithmetic as src/tools/plot/figures.rs, so ties fall alike). Marker and
            // label are each rounded once: ≤ 2·ROUNDING per coordinate.
            let normal = (-p.theta.sin(), -p.theta.cos());
            let away = (p.x - centroid.0, centroid.1 - p.y);
            let side = if normal.0 * away.0 + normal.1 * away.1 >= 0.0 { 1.0 } else { -1.0 };
            let want = (
                m[i].0 + side * LABEL_OFFSET * unit * normal.0,
                m[i].1 + side * LABEL_OFFSET * unit * normal.1,
            );
            let label = format!("p{}", i + 1);
            let near = svg.texts.iter().any(|(t, x, y)| {
                *t == label && (x - want.0).abs() <= 2.0 * ROUNDING && (y - want.1).abs() <= 2.0 * ROUNDING
            });
            prop_assert!(near, "no label {label} at {want:?}, on the normal away from the centroid");
            // Heading: the arrow's tip is ARROW_LEN from the centre in the direction θ
            // (y down in the document). Rounding of tip and centre: ≤ 2·ROUNDING·√2 units.
            let tip = arrows[i][0];
            let (dx, dy) = (tip.0 - m[i].0, m[i].1 - tip.1);
            prop_assert!((dx.hypot(dy) - ARROW_LEN * unit).abs() <= 2.0);
            let err = sordalen::wrap_angle(dy.atan2(dx) - p.theta).abs();
            prop_assert!(err <= 2.0 / (ARROW_LEN * unit), "heading of p{} off by {err}", i + 1);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// §4 Downsampling.

prop_compose! {
    /// A run of 1 to 50 000 samples whose index changes at up to 20 random places and whose
    /// phase changes (Transit ↔ Terminal) at up to 20 others, and a budget.
    fn long_run()(n in 1usize..50_000, cuts in proptest::collection::vec(any::<proptest::sample::Index>(), 0..20),
                  phase_cuts in proptest::collection::vec(any::<proptest::sample::Index>(), 0..20),
                  max_points in 1usize..5_000) -> (Vec<Sample>, usize) {
        let sorted = |c: &[proptest::sample::Index]| {
            let mut c: Vec<usize> = c.iter().map(|c| c.index(n)).filter(|&c| c > 0).collect();
            c.sort_unstable();
            c
        };
        let (cut, phase_cut) = (sorted(&cuts), sorted(&phase_cuts));
        let samples = (0..n)
            .map(|i| {
                let mut s = sample(i as f64, i as f64, 0.0, 1 + cut.partition_point(|&c| c <= i));
                if phase_cut.partition_point(|&c| c <= i) % 2 == 1 {
                    s.phase = Phase::Terminal;
                }
                s
            })
            .collect();
        (samples, max_points)
    }
}

proptest! {
    /// Checks proofs/plot.md §4: `downsample` keeps the first and last sample, every k-th with
    /// k = ⌈n/m⌉, and both samples around every change of index or phase, in increasing order,
    /// and at most m + 1 + 2·(changes) of them.
    #[test]
    fn downsampling_keeps_ends_and_switches((samples, max_points) in long_run()) {
        let keep = downsample(&samples, max_points);
        let n = samples.len();
        prop_assert_eq!(keep.first(), Some(&0));
        prop_assert_eq!(keep.last(), Some(&(n - 1)));
        prop_assert!(keep.windows(2).all(|w| w[0] < w[1]));
        let k = n.div_ceil(max_points);
        for i in (0..n).step_by(k) {
            prop_assert!(keep.binary_search(&i).is_ok(), "sample {} (k = {}) not kept", i, k);
        }
        let changes: Vec<usize> = (1..n)
            .filter(|&i| samples[i].index != samples[i - 1].index || samples[i].phase != samples[i - 1].phase)
            .collect();
        for &i in &changes {
            prop_assert!(keep.binary_search(&(i - 1)).is_ok() && keep.binary_search(&i).is_ok(),
                "change at {} not kept", i);
        }
        prop_assert!(keep.len() <= max_points + 1 + 2 * changes.len(),
            "{} kept for a budget of {} with {} changes", keep.len(), max_points, changes.len());
    }
}

/// Checks proofs/plot.md §4 ◇: a 40 001-sample corridor run is drawn within 0.4 displayed
/// pixel of every sample, through every switch pose, in a small file.
#[test]
fn long_runs_are_thinned_but_drawn_faithfully() {
    let (wps, out) = corridor();
    assert!(out.samples.len() >= 40_000);
    let text = path_svg(
        "",
        &wps,
        &[Run {
            label: "sampled",
            outcome: &out,
        }],
    )
    .expect("figure");
    let svg = parse(&text);
    let (s, x0, y0) = recover_map(&svg, &wps);
    let lines = svg.lines(FIRST_RUN);
    let segments: Vec<((f64, f64), (f64, f64))> =
        lines[0].windows(2).map(|w| (w[0], w[1])).collect();
    // The run's curve is the first line of its colour (the legend's comes after).
    let vertices = lines[0].len();
    let distance = |x: f64, y: f64| {
        let p = (x0 + s * x, y0 - s * y);
        segments
            .iter()
            .map(|&(a, b)| segment_distance(p, a, b))
            .fold(f64::INFINITY, f64::min)
            / svg.scale
    };
    let worst = out
        .samples
        .iter()
        .map(|q| distance(q.pose.x, q.pose.y))
        .fold(0.0, f64::max);
    println!(
        "{} samples drawn with {vertices} vertices, worst deviation {worst:.3} px, {} bytes",
        out.samples.len(),
        text.len()
    );
    assert!(worst <= CURVE_DEVIATION_PX, "worst deviation {worst} px");
    // The switch poses are vertices of the curve (up to rounding and the recovered map).
    for sw in &out.switches {
        let p = (x0 + s * sw.pose.x, y0 - s * sw.pose.y);
        let d = lines[0]
            .iter()
            .map(|v| (v.0 - p.0).hypot(v.1 - p.1))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= 4.0 * ROUNDING,
            "switch at t = {} is {d} units from a vertex",
            sw.t
        );
    }
    assert!(vertices < out.samples.len() / 10);
    // Drawn at UNITS_PER_PX units per pixel, with segments at most SIMPLIFY_MAX_LEN long (each
    // end rounded by ≤ ROUNDING per coordinate).
    assert_eq!(svg.scale, UNITS_PER_PX);
    // The run's curve is the first line of its colour (the legend's comes after).
    let longest = lines[0]
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .fold(0.0, f64::max);
    assert!(
        longest <= SIMPLIFY_MAX_LEN * svg.scale + 2.0 * ROUNDING * 2f64.sqrt(),
        "a segment of {longest} units"
    );
}

/// Checks proofs/plot.md §4: `path_svg` keeps `MAX_PATH_POINTS` / (number of runs), at least
/// `MIN_POINTS_PER_RUN`, samples of each run (`downsample`'s): on runs whose kept samples zigzag,
/// so that the simplification can drop none of them, each run's curve has exactly
/// `downsample(samples, per_run)` vertices, for 1 run of 100 001 samples and 100 runs of 1 801.
#[test]
fn path_figure_keeps_the_downsampled_samples_of_each_run() {
    // n − 1 a multiple of k, so that the last sample is a kept one (not a second vertex that
    // rounds onto the one before it).
    for (runs, n) in [(1usize, 100_001usize), (100, 1_801)] {
        let per_run = (plot::MAX_PATH_POINTS / runs).max(plot::MIN_POINTS_PER_RUN);
        let k = n.div_ceil(per_run);
        // Across 1 m in x, up and down by 2 cm from one kept sample to the next.
        let zigzag = Outcome {
            samples: (0..n)
                .map(|i| {
                    let x = i as f64 / (n - 1) as f64;
                    sample(i as f64, x, 0.02 * ((i / k) % 2) as f64, 1)
                })
                .collect(),
            ..straight(0)
        };
        let kept = downsample(&zigzag.samples, per_run).len();
        let all: Vec<Run> = (0..runs)
            .map(|_| Run {
                label: "z",
                outcome: &zigzag,
            })
            .collect();
        let svg = parse(&path_svg("", &[], &all).expect("figure"));
        // With more than 8 runs all share the first colour.
        let curves = svg.lines(FIRST_RUN);
        let curves: Vec<_> = curves.iter().filter(|l| l.len() > 2).collect();
        assert_eq!(curves.len(), runs, "one curve per run");
        for c in curves {
            assert_eq!(
                c.len(),
                kept,
                "{runs} runs of {n}: {} vertices, {kept} kept",
                c.len()
            );
        }
    }
}

/// Checks proofs/plot.md §4 ◇: the Fig. 4 setting with 64 runs of 40 001 samples each gives a
/// figure below `MANY_RUNS_SVG_LIMIT`.
#[test]
fn many_long_runs_give_a_small_file() {
    let outs = fig4(64, 0.5e-3);
    assert!(outs.iter().all(|o| o.samples.len() >= 40_000));
    let runs: Vec<Run> = outs
        .iter()
        .map(|o| Run {
            label: "run",
            outcome: o,
        })
        .collect();
    let text = path_svg("Fig. 4", &[Pose::new(0.0, 0.0, 0.0)], &runs).expect("figure");
    println!("64 runs: {} bytes", text.len());
    let svg = parse(&text);
    assert!(text.len() <= MANY_RUNS_SVG_LIMIT, "{} bytes", text.len());
    assert!(svg.has_text("trajectories (64)"));
    let commands = commands_svg("", &outs[0]).expect("commands");
    println!("commands of one run: {} bytes", commands.len());
    assert!(commands.len() <= MANY_RUNS_SVG_LIMIT);
}

// ---------------------------------------------------------------------------------------------
// §5 Degenerate input.

proptest! {
    /// Checks proofs/plot.md §5: on any input — NaN, infinities, huge and tiny values, empty or
    /// single-sample runs, no waypoints — both figures never panic, return an error exactly in
    /// the cases §5 lists (nothing finite to draw, or a drawn value beyond `plot::LIMIT`), and
    /// otherwise a complete SVG with finite numbers.
    #[test]
    fn degenerate_inputs_give_an_error_or_a_valid_svg(
        outcomes in proptest::collection::vec(plot_outcome(), 0..4),
        wps in plot_waypoints(),
    ) {
        let runs: Vec<Run> = outcomes.iter().map(|o| Run { label: "r", outcome: o }).collect();
        let beyond = |v: f64| v.is_finite() && v.abs() > plot::LIMIT;
        // The path figure: the points with finite x and y, of the waypoints and the samples.
        let points: Vec<(f64, f64)> = wps.iter().map(|p| (p.x, p.y))
            .chain(outcomes.iter().flat_map(|o| o.samples.iter().map(|s| (s.pose.x, s.pose.y))))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let refused = points.is_empty() || points.iter().any(|p| beyond(p.0) || beyond(p.1));
        match path_svg("t", &wps, &runs) {
            Ok(svg) => { parse(&svg); prop_assert!(!refused, "drawn, though §5 says refused"); }
            Err(e) => prop_assert!(refused, "refused: {}", e),
        }
        // The commands figure: the samples with a finite time.
        for o in &outcomes {
            let timed: Vec<&Sample> = o.samples.iter().filter(|s| s.t.is_finite()).collect();
            let refused = timed.is_empty()
                || timed.iter().any(|s| beyond(s.t) || beyond(s.command.v) || beyond(s.command.omega));
            match commands_svg("t", o) {
                Ok(svg) => { parse(&svg); prop_assert!(!refused, "drawn, though §5 says refused"); }
                Err(e) => prop_assert!(refused, "refused: {}", e),
            }
        }
    }
}

/// Checks proofs/plot.md §5: nothing finite to draw is an error; a single sample is a dot,
/// coinciding points get a 1 m window, one waypoint alone is drawn (with no arrow for a
/// non-finite heading), and a value past `plot::LIMIT` in x, y, t, v or ω is an error.
#[test]
fn degenerate_cases_are_errors_or_figures() {
    let empty = Outcome {
        samples: vec![],
        switches: vec![],
        arrival_time: None,
        arrival_measured: None,
    };
    assert!(path_svg("", &[], &[]).is_err());
    assert!(
        path_svg(
            "",
            &[],
            &[Run {
                label: "e",
                outcome: &empty
            }]
        )
        .is_err()
    );
    assert!(commands_svg("", &empty).is_err());
    let nan = Outcome {
        samples: vec![sample(f64::NAN, f64::NAN, 0.0, 1)],
        switches: vec![],
        arrival_time: Some(f64::NAN),
        arrival_measured: None,
    };
    assert!(
        path_svg(
            "",
            &[],
            &[Run {
                label: "n",
                outcome: &nan
            }]
        )
        .is_err()
    );
    assert!(commands_svg("", &nan).is_err());

    let one = straight(1);
    let same = Outcome {
        samples: vec![sample(0.0, 2.0, 3.0, 1); 5],
        ..straight(0)
    };
    for o in [&one, &same] {
        let svg = parse(
            &path_svg(
                "",
                &[],
                &[Run {
                    label: "o",
                    outcome: o,
                }],
            )
            .expect("figure"),
        );
        assert!(svg.has_text("x [m]"));
        parse(&commands_svg("", o).expect("commands"));
    }
    // A single sample is a dot of the run's colour.
    let svg = parse(
        &path_svg(
            "",
            &[],
            &[Run {
                label: "o",
                outcome: &one,
            }],
        )
        .expect("figure"),
    );
    assert!(
        svg.circles.iter().any(|c| c.3 == FIRST_RUN),
        "no dot for the single sample"
    );
    // Coinciding points get a 1 m window: the axes (tick labels and their places) of samples all
    // at (2, 3) are those of two samples 1 m apart in x and y centred there.
    let diagonal = Outcome {
        samples: vec![sample(0.0, 1.5, 2.5, 1), sample(1.0, 2.5, 3.5, 1)],
        ..straight(0)
    };
    let ticks = |o: &Outcome| {
        let svg = parse(
            &path_svg(
                "",
                &[],
                &[Run {
                    label: "o",
                    outcome: o,
                }],
            )
            .expect("figure"),
        );
        svg.texts
            .into_iter()
            .filter(|t| t.0.parse::<f64>().is_ok())
            .collect::<Vec<_>>()
    };
    assert_eq!(ticks(&same), ticks(&diagonal));
    // Zero runs: the waypoints alone; a waypoint with a non-finite heading has no arrow (the one
    // black polygon left is the legend's).
    let svg = parse(&path_svg("", &[Pose::new(1.0, 1.0, f64::NAN)], &[]).expect("waypoint only"));
    assert!(svg.has_text("p1") && !svg.markers().is_empty());
    let arrows = |svg: &Svg| svg.polygons.iter().filter(|p| p.0 == WAYPOINT_FILL).count();
    assert_eq!(arrows(&svg), 1);
    let with_heading = parse(&path_svg("", &[Pose::new(1.0, 1.0, 0.3)], &[]).expect("waypoint"));
    assert_eq!(arrows(&with_heading), 2);

    // Beyond plot::LIMIT: x or y of a sample or a waypoint; t, v or ω of a command.
    let far = 2.0 * plot::LIMIT;
    for (x, y) in [(far, 0.0), (0.0, -far)] {
        let out = Outcome {
            samples: vec![sample(0.0, 0.0, 0.0, 1), sample(1.0, x, y, 1)],
            ..straight(0)
        };
        let run = [Run {
            label: "f",
            outcome: &out,
        }];
        assert!(path_svg("", &[], &run).is_err());
        assert!(path_svg("", &[Pose::new(x, y, 0.0)], &[]).is_err());
    }
    let mut s = sample(1.0, 0.0, 0.0, 1);
    for change in [
        &mut |s: &mut Sample| s.t = far,
        &mut |s: &mut Sample| s.command.v = -far,
        &mut |s: &mut Sample| s.command.omega = far,
    ] as [&mut dyn FnMut(&mut Sample); 3]
    {
        let mut bad = s;
        change(&mut bad);
        let out = Outcome {
            samples: vec![sample(0.0, 0.0, 0.0, 1), bad],
            ..straight(0)
        };
        assert!(commands_svg("", &out).is_err(), "{bad:?}");
    }
    s.t = 2.0;
    assert!(
        commands_svg(
            "",
            &Outcome {
                samples: vec![sample(0.0, 0.0, 0.0, 1), s],
                ..straight(0)
            }
        )
        .is_ok()
    );
}

// ---------------------------------------------------------------------------------------------
// §6 Switch lines.

/// Checks proofs/plot.md §6: each switch and the arrival are vertical lines in both panels, at
/// positions proportional to their times, labelled with the index switched to above the upper
/// panel at the line's x.
#[test]
fn switch_lines_sit_at_the_switch_times() {
    let mut out = straight(0);
    let times = [1.3, 4.7, 8.2];
    out.samples = (0..=1000)
        .map(|i| {
            let t = i as f64 * 0.01;
            sample(t, t, 0.0, 1 + times.iter().filter(|&&s| s <= t).count())
        })
        .collect();
    out.switches = times
        .iter()
        .enumerate()
        .map(|(i, &t)| SwitchRecord {
            t,
            to_index: i + 2,
            v_before: 0.0,
            v_after: 0.0,
            pose: Pose::default(),
        })
        .collect();
    out.arrival_time = Some(9.1);
    let svg = parse(&commands_svg("", &out).expect("figure"));
    // The legend draws one horizontal line of each colour; the rest must be the vertical lines.
    let vertical = |l: &&Vec<(f64, f64)>| l.len() == 2 && l[0].0 == l[1].0;
    let (grey, legend_grey): (Vec<_>, Vec<_>) =
        svg.lines(SWITCH_GREY).into_iter().partition(vertical);
    let (red, legend_red): (Vec<_>, Vec<_>) =
        svg.lines(ARRIVAL_RED).into_iter().partition(vertical);
    assert_eq!((grey.len(), red.len()), (2 * times.len(), 2));
    assert_eq!((legend_grey.len(), legend_red.len()), (1, 1));
    let x = |l: &Vec<(f64, f64)>| l[0].0;
    let mut lines: Vec<(f64, f64)> = grey
        .iter()
        .zip(times.iter().chain(&times))
        .map(|(l, &t)| (t, x(l)))
        .collect();
    lines.extend(red.iter().map(|l| (9.1, x(l))));
    // Linear in t: plotters floors each position, so the slope between any two lines errs by at
    // most 1 unit over their time difference.
    let (ta, xa) = lines[0];
    let slope = (lines[2].1 - xa) / (lines[2].0 - ta);
    for &(t, xt) in &lines {
        assert!(
            (xt - (xa + slope * (t - ta))).abs() <= 2.0,
            "line at t = {t} drawn at {xt}"
        );
    }
    // Labels: p_i above the upper panel, at its line's x (both rounded once).
    let top = svg.panels()[0].0;
    for (i, l) in grey.iter().take(times.len()).enumerate() {
        let label = format!("p{}", i + 2);
        let (_, lx, ly) = svg
            .texts
            .iter()
            .find(|t| t.0 == label)
            .expect("a label per switch");
        assert!(*ly < top, "{label} at y = {ly}, the panel starts at {top}");
        assert!((lx - x(l)).abs() <= 2.0 * ROUNDING, "{label} at x = {lx}");
    }
}

/// Checks proofs/plot.md §6: a switch within `SWITCH_LABEL_GAP` displayed pixels of the
/// previous label gets its line but no label; and each signal keeps the extreme values of each
/// of `COMMAND_BUCKETS` buckets: a one-sample spike at any place of a 100 000-sample run is drawn
/// at its height.
#[test]
fn close_switches_share_a_label_and_peaks_survive() {
    let mut out = straight(0);
    // 10 s over the panel's width: 0.1 s is a few pixels, 2 s far more than the gap.
    let times = [1.0, 1.1, 3.0, 3.0 + 5e-3, 6.0];
    out.samples = (0..=1000)
        .map(|i| {
            let t = i as f64 * 0.01;
            sample(t, t, 0.0, 1 + times.iter().filter(|&&s| s <= t).count())
        })
        .collect();
    out.switches = times
        .iter()
        .enumerate()
        .map(|(i, &t)| SwitchRecord {
            t,
            to_index: i + 2,
            v_before: 0.0,
            v_after: 0.0,
            pose: Pose::default(),
        })
        .collect();
    let svg = parse(&commands_svg("", &out).expect("figure"));
    let vertical = |l: &&Vec<(f64, f64)>| l.len() == 2 && l[0].0 == l[1].0;
    let grey: Vec<_> = svg
        .lines(SWITCH_GREY)
        .into_iter()
        .filter(vertical)
        .collect();
    assert_eq!(grey.len(), 2 * times.len(), "every switch has its lines");
    // Rule: a label is drawn unless within the gap of the previous label drawn.
    let mut last: Option<f64> = None;
    for (i, l) in grey.iter().take(times.len()).enumerate() {
        let label = format!("p{}", i + 2);
        let x = l[0].0;
        let expected = last.is_none_or(|p| x - p >= SWITCH_LABEL_GAP * svg.scale);
        assert_eq!(svg.has_text(&label), expected, "{label} at x = {x}");
        if expected {
            last = Some(x);
        }
    }
    assert!(svg.has_text("p2") && !svg.has_text("p3") && !svg.has_text("p5"));

    // Peaks: v = 0 but one sample at 1 (and ω = 0 but one at −1), anywhere in the run.
    let n = 100_000;
    let height = |j: usize| {
        let mut run = straight(0);
        run.samples = (0..n)
            .map(|i| {
                let mut s = sample(i as f64 * 1e-3, 0.0, 0.0, 1);
                s.command = Command {
                    v: if i == j { 1.0 } else { 0.0 },
                    omega: if i == j { -1.0 } else { 0.0 },
                };
                s
            })
            .collect();
        let svg = parse(&commands_svg("", &run).expect("figure"));
        let extreme = |stroke: &str, top: bool| {
            let ys = svg.lines(stroke)[0].iter().map(|p| p.1);
            if top {
                ys.fold(f64::INFINITY, f64::min)
            } else {
                ys.fold(f64::NEG_INFINITY, f64::max)
            }
        };
        let (v_base, w_base) = (extreme(FIRST_RUN, false), extreme(SECOND_RUN, true));
        (
            v_base - extreme(FIRST_RUN, true),
            extreme(SECOND_RUN, false) - w_base,
        )
    };
    // The spike on a sample that `downsample` keeps (0) against spikes it does not keep.
    let kept = height(0);
    assert!(kept.0 > 100.0 && kept.1 > 100.0, "{kept:?}");
    let k = n.div_ceil(plot::COMMAND_BUCKETS);
    for j in [1, 12_345, 54_321, 99_998, 3 * k + 1] {
        assert_eq!(height(j), kept, "the spike at sample {j}");
    }
}

/// Checks proofs/plot.md §7: the velocity limits are horizontal lines at ±v_max in the v panel
/// and ±ω_max in the ω panel: a command held at v = v_max and ω = −ω_max is drawn on the upper
/// line of the v panel and on the lower line of the ω panel, with one legend entry; without
/// limits the figure is `commands_svg`'s, with no such line.
#[test]
fn velocity_limits_are_drawn_as_horizontal_lines() {
    let (v_max, omega_max) = (0.5, 1.0);
    let mut out = straight(0);
    out.samples = (0..=500)
        .map(|i| {
            let t = i as f64 * 0.02;
            let mut s = sample(t, t, 0.0, 1);
            s.command = Command {
                v: v_max,
                omega: -omega_max,
            };
            s
        })
        .collect();
    let limits = Limits::none()
        .with_v_max(v_max)
        .and_then(|l| l.with_omega_max(omega_max))
        .expect("limits");
    let svg = parse(&plot::commands_svg_with_limits("", &out, &limits).expect("figure"));
    let gold = svg.lines(LIMIT_GOLD);
    let horizontal = |l: &&&Vec<(f64, f64)>| l.len() == 2 && l[0].1 == l[1].1;
    assert!(gold.iter().all(|l| horizontal(&l)), "{gold:?}");
    // Two lines per panel across the plotting area, then the legend's short one.
    assert_eq!(gold.len(), 5, "{gold:?}");
    let y = |l: &Vec<(f64, f64)>| l[0].1;
    let (v_top, v_bottom, w_top, w_bottom) = (y(gold[0]), y(gold[1]), y(gold[2]), y(gold[3]));
    assert!(v_top < v_bottom && v_bottom < w_top && w_top < w_bottom);
    let curve_y = |stroke: &str| {
        let lines = svg.lines(stroke);
        assert_eq!(lines.len(), 1, "one curve of {stroke}");
        lines[0].iter().map(|p| p.1).collect::<Vec<f64>>()
    };
    // The curve and the line go through the same affine map, each rounded once.
    for (stroke, line) in [(FIRST_RUN, v_top), (SECOND_RUN, w_bottom)] {
        for cy in curve_y(stroke) {
            assert!(
                (cy - line).abs() <= 2.0 * ROUNDING,
                "{stroke}: {cy} vs {line}"
            );
        }
    }
    assert!(svg.has_text("limits ±v_max, ±ω_max"));
    let plain = commands_svg("", &out).expect("figure");
    assert_eq!(
        plot::commands_svg_with_limits("", &out, &Limits::none()).expect("figure"),
        plain
    );
    let plain = parse(&plain);
    assert!(plain.lines(LIMIT_GOLD).is_empty());
    assert!(!plain.has_text("limits ±v_max, ±ω_max"));
}
