//! The sequencer on fitted dense paths against a plain pure-pursuit follower on the same paths
//! (proofs/pursuit.md §7): both in the same simulator, sampled at the rate the path was fitted
//! for (50 Hz), under the same limits, from the same start, measured against the input polyline.
//!
//! Runs `sordalen::pursuit::compare` over the two shipped dense scenarios
//! (`scenarios/dense_room.toml`, `scenarios/dense_parking.toml`) and the generated cases, prints
//! the README's table as markdown, and draws the trajectories to `docs/dense_compare.svg` (or the
//! path given as its argument).
//!
//! ```sh
//! cargo run --release --example dense_compare
//! ```

use std::path::Path;

use plotters::prelude::*;
use sordalen::pursuit::compare::{self, Comparison};

/// Panels per row of the figure.
const COLUMNS: usize = 3;
/// The side of a panel [px].
const PANEL: u32 = 420;

/// The bounding box of every point of `c` (the polyline and both runs), with a margin, widened
/// to a square so that both axes have the same scale.
fn square_box(c: &Comparison) -> ((f64, f64), (f64, f64)) {
    let runs = [&c.ours, &c.pursuit];
    let points = c.polyline.iter().copied().chain(
        runs.into_iter()
            .flat_map(|r| r.samples.iter().map(|s| (s.pose.x, s.pose.y))),
    );
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for (x, y) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let side = (x1 - x0).max(y1 - y0) * 1.08 + 0.1;
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (
        (cx - side / 2.0, cx + side / 2.0),
        (cy - side / 2.0, cy + side / 2.0),
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let cases = compare::readme_cases(root)?;
    let comparisons = cases
        .iter()
        .map(compare::compare)
        .collect::<Result<Vec<_>, _>>()?;
    print!("{}", compare::table(&comparisons));

    let file = std::env::args()
        .nth(1)
        .unwrap_or_else(|| root.join("docs/dense_compare.svg").display().to_string());
    let rows = comparisons.len().div_ceil(COLUMNS);
    let area =
        SVGBackend::new(&file, (PANEL * COLUMNS as u32, PANEL * rows as u32)).into_drawing_area();
    area.fill(&WHITE)?;
    let grey = RGBColor(150, 150, 150);
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    for (panel, c) in area.split_evenly((rows, COLUMNS)).iter().zip(&comparisons) {
        let (xs, ys) = square_box(c);
        let mut chart = ChartBuilder::on(panel)
            .caption(&c.name, ("sans-serif", 14))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(xs.0..xs.1, ys.0..ys.1)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .light_line_style(TRANSPARENT)
            .draw()?;
        let positions = |r: &sordalen::sim::Outcome| {
            r.samples
                .iter()
                .map(|s| (s.pose.x, s.pose.y))
                .collect::<Vec<_>>()
        };
        let series = [
            (c.polyline.clone(), grey.stroke_width(3), "input poses"),
            (
                positions(&c.pursuit),
                red.stroke_width(1),
                "pure pursuit, L = 0.6 m",
            ),
            (
                positions(&c.ours),
                blue.stroke_width(2),
                "sequencer, fitted path",
            ),
        ];
        for (points, style, name) in series {
            chart
                .draw_series(LineSeries::new(points, style))?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .label_font(("sans-serif", 11))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .draw()?;
    }
    area.present()?;
    eprintln!("wrote {file}");
    Ok(())
}
