//! Per-axis clipping against the time scaling of `sordalen::limits` on the runs of Fig. 4.
//!
//! The point law (γ = 1.35, k = 4.60) from the 16 poses on the unit circle, θ(0) = π/2, to the
//! origin, in a user's loop at 1 kHz with `Pose::advance`, three times: unlimited; with
//! `PointLaw::with_limits` at |v| ≤ 0.5 m/s, |ω| ≤ 1 rad/s (one factor s scales both, which keeps
//! the curvature); and clipped, the unlimited command with v and ω each clamped on its own.
//! Prints, per run, the largest distance of each of the three 1 kHz trajectories from the
//! unlimited continuous curve (the simulator's RK4 at 1 ms), which is what proofs/limits.md §4
//! measures, and writes `docs/limits_vs_clipping.svg` (or the path given as its argument).
//!
//! ```sh
//! cargo run --release --example limits_vs_clipping
//! ```

use std::f64::consts::{FRAC_PI_2, PI};

use plotters::prelude::*;
use sordalen::sim::{Mode, Settings, run_point};
use sordalen::{Command, Gains, Limits, PointLaw, Pose};

const H: f64 = 1e-3;
const DURATION: f64 = 40.0;
const V_MAX: f64 = 0.5;
const OMEGA_MAX: f64 = 1.0;
/// Points of a 1 kHz run closer than this to the last kept one are dropped [m]: the points kept
/// are samples of the run, measured against the unthinned continuous curve, and the drawn
/// polylines' chord error, κl²/8, is below 5e-6 m for κ ≤ 10 1/m.
const SPACING: f64 = 2e-3;

/// The positions of a run of `command` from `start`, every step, thinned to [`SPACING`].
fn run(start: Pose<f64>, command: impl Fn(&Pose<f64>) -> Command<f64>) -> Vec<(f64, f64)> {
    let mut q = start;
    let mut out = vec![(q.x, q.y)];
    for _ in 0..(DURATION / H) as usize {
        q = q.advance(command(&q), H);
        let last = out[out.len() - 1];
        if (q.x - last.0).hypot(q.y - last.1) >= SPACING {
            out.push((q.x, q.y));
        }
    }
    out.push((q.x, q.y));
    out
}

/// The positions of the unlimited continuous run of `law` from `start` (RK4 at [`H`]), every
/// step: the curve the 1 kHz runs are measured against. It is not thinned: at the start, where v
/// is small and the curvature large, chords of [`SPACING`] would be 5e-4 m off the curve.
fn continuous_curve(
    law: PointLaw<f64>,
    start: Pose<f64>,
) -> Result<Vec<(f64, f64)>, Box<dyn std::error::Error>> {
    let settings = Settings {
        duration: DURATION,
        mode: Mode::Continuous { step: H },
        noise: None,
    };
    let out = run_point(law, start, &settings)?;
    Ok(out.samples.iter().map(|s| (s.pose.x, s.pose.y)).collect())
}

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let u = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy)
}

/// The largest distance of a point of `run` from the polyline `reference`.
fn deviation(run: &[(f64, f64)], reference: &[(f64, f64)]) -> f64 {
    run.iter()
        .map(|&p| {
            reference
                .windows(2)
                .map(|w| to_segment(p, w[0], w[1]))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let gains = Gains::new(1.35, 4.60)?;
    let origin = Pose::new(0.0, 0.0, 0.0);
    let limits = Limits::none()
        .with_v_max(V_MAX)?
        .with_omega_max(OMEGA_MAX)?;
    let law = PointLaw::new(gains, origin);
    let scaled_law = law.with_limits(limits);
    let mut runs = Vec::new();
    let (mut worst_unlimited, mut worst_scaled, mut worst_clipped) = (0.0_f64, 0.0_f64, 0.0_f64);
    println!(
        "run  start [deg]  max distance from the unlimited continuous curve [m]: \
         unlimited  scaled   clipped (1 kHz)"
    );
    for j in 0..16 {
        let phi = 2.0 * PI * f64::from(j) / 16.0;
        let start = Pose::new(phi.cos(), phi.sin(), FRAC_PI_2);
        let curve = continuous_curve(law, start)?;
        let unlimited = run(start, |q| law.command(q));
        let scaled = run(start, |q| scaled_law.command(q));
        let clipped = run(start, |q| {
            let u = law.command(q);
            Command {
                v: u.v.clamp(-V_MAX, V_MAX),
                omega: u.omega.clamp(-OMEGA_MAX, OMEGA_MAX),
            }
        });
        let (du, ds, dc) = (
            deviation(&unlimited, &curve),
            deviation(&scaled, &curve),
            deviation(&clipped, &curve),
        );
        worst_unlimited = worst_unlimited.max(du);
        worst_scaled = worst_scaled.max(ds);
        worst_clipped = worst_clipped.max(dc);
        println!(
            "{j:>3}  {:>11.1}  {du:>64.2e}  {ds:>7.2e}  {dc:>7.3}",
            phi.to_degrees()
        );
        runs.push((curve, scaled, clipped));
    }
    println!(
        "worst: unlimited {worst_unlimited:.2e} m, scaled {worst_scaled:.2e} m, clipped \
         {worst_clipped:.3} m"
    );

    // The figure goes to the path given as the first argument, by default the README's.
    let file = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/docs/limits_vs_clipping.svg").to_owned()
    });
    let root = SVGBackend::new(&file, (900, 720)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Fig. 4 at 1 kHz, |v| ≤ {V_MAX} m/s, |ω| ≤ {OMEGA_MAX} rad/s, off the continuous \
                 curve: scaled ≤ {worst_scaled:.1e} m (unlimited ≤ {worst_unlimited:.1e} m), \
                 clipped ≤ {worst_clipped:.2} m"
            ),
            ("sans-serif", 14),
        )
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(-1.6..1.6, -1.3..1.3)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .light_line_style(TRANSPARENT)
        .draw()?;
    let grey = RGBColor(150, 150, 150);
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    for (j, (unlimited, scaled, clipped)) in runs.iter().enumerate() {
        let label = |s: &str| if j == 0 { Some(s.to_owned()) } else { None };
        let series = [
            (clipped, red.stroke_width(2), label("clipped per axis")),
            (
                unlimited,
                grey.stroke_width(5),
                label("unlimited (continuous)"),
            ),
            (
                scaled,
                blue.stroke_width(1),
                label("time-scaled (sordalen::limits)"),
            ),
        ];
        for (points, style, name) in series {
            let drawn = chart.draw_series(LineSeries::new(points.iter().copied(), style))?;
            if let Some(name) = name {
                drawn
                    .label(name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    println!("wrote {file}");
    Ok(())
}
