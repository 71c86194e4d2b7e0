//! Dense paths for tests/fit.rs (proofs/fit.md) and the closed-loop tests of fitted paths: a pose
//! every few centimetres, as a grid or lattice planner gives them.
//!
//! - smooth curves: natural cubic splines through random control points, clothoids and circles,
//!   every radius of curvature at least [`DENSE_MIN_RADIUS`], sampled every
//!   [`DENSE_SPACING`] along their arc length with uniform noise of up to [`DENSE_NOISE`] on each
//!   coordinate;
//! - staircases: 8-connected grid walks with cells of [`DENSE_CELL`] along a random polyline
//!   whose corners turn by at most [`DENSE_CORNER`];
//! - paths with cusps: lines and arcs driven forwards, then reversing, then forwards…, each leg
//!   [`DENSE_LEG`] long, sampled densely with the cart's heading (continuous across the cusps,
//!   as a Reeds–Shepp or Hybrid-A* path has it), noise as for the smooth curves.
//!
//! Each comes as a [`DenseCase`]: the poses (headings given or not), the tolerance at which a
//! fit with r_min = [`DENSE_R_MIN`] is meant to follow it, and the indices of its cusps.
#![allow(dead_code)]

use core::f64::consts::PI;
use core::ops::RangeInclusive;

use proptest::prelude::*;
use sordalen::Pose;
use sordalen::route::{DensePose, Segment, SegmentKind};

/// Every generated curve's radius of curvature is at least this \[m\] (before the noise; a
/// staircase's polyline has corners instead, [`DENSE_CORNER`]).
pub const DENSE_MIN_RADIUS: f64 = 1.0;
/// The planner's r_min \[m\] the generated paths are meant to be fitted with: half of
/// [`DENSE_MIN_RADIUS`], so the fit has room to follow the noise-free curve.
pub const DENSE_R_MIN: f64 = 0.5;
/// The arc-length spacing of the samples of smooth curves and paths with cusps \[m\].
pub const DENSE_SPACING: RangeInclusive<f64> = 0.01..=0.10;
/// The largest noise on each coordinate \[m\]: uniform in ±noise, noise drawn in [0, this].
pub const DENSE_NOISE: f64 = 0.003;
/// The tolerance meant for smooth curves and paths with cusps \[m\].
pub const DENSE_TOLERANCE: f64 = 0.01;
/// The grid cell (the side of a step) of a staircase \[m\].
pub const DENSE_CELL: RangeInclusive<f64> = 0.025..=0.10;
/// A staircase's tolerance per metre of cell: its points zigzag within half a cell of the
/// polyline, and the corners of the polyline are cut by arcs of radius ≥ r_min.
pub const STAIRCASE_TOLERANCE_PER_CELL: f64 = 1.2;
/// The largest turn at a corner of a staircase's polyline \[rad\].
pub const DENSE_CORNER: f64 = 0.35;
/// The length of a leg of a path with cusps \[m\].
pub const DENSE_LEG: RangeInclusive<f64> = 0.5..=2.0;

/// A dense path and what it is meant for.
#[derive(Debug, Clone)]
pub struct DenseCase {
    /// The poses.
    pub poses: Vec<DensePose>,
    /// The tolerance \[m\] a fit with r_min = [`DENSE_R_MIN`] is meant to follow it at.
    pub tolerance: f64,
    /// The indices of the poses where the direction of travel reverses.
    pub cusps: Vec<usize>,
    /// For a staircase, its number of grid steps (poses − 1); else 0.
    pub steps: usize,
    /// What it is: "spline", "clothoid", "circle", "staircase" or "cusps".
    pub kind: &'static str,
}

/// A small deterministic generator of the noise (splitmix64), so that a case is a function of
/// its drawn parameters.
#[derive(Debug, Clone)]
pub struct Noise {
    state: u64,
    amplitude: f64,
}

impl Noise {
    /// Uniform noise in ±`amplitude` from `seed`.
    pub fn new(seed: u64, amplitude: f64) -> Self {
        Self {
            state: seed,
            amplitude,
        }
    }

    fn unit(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// One draw in ±amplitude.
    pub fn draw(&mut self) -> f64 {
        self.amplitude * (2.0 * self.unit() - 1.0)
    }
}

/// `(x, y, heading)` samples moved by the rigid motion (rotation `rot`, then `(tx, ty)`), with
/// noise on the positions and the headings kept where `headings`.
fn finish(
    samples: &[(f64, f64, f64)],
    rot: f64,
    (tx, ty): (f64, f64),
    noise: &mut Noise,
    headings: bool,
) -> Vec<DensePose> {
    let (s, c) = rot.sin_cos();
    samples
        .iter()
        .map(|&(x, y, th)| {
            let p = DensePose::new(
                tx + c * x - s * y + noise.draw(),
                ty + s * x + c * y + noise.draw(),
            );
            if headings {
                p.with_heading(th + rot)
            } else {
                p
            }
        })
        .collect()
}

/// The natural cubic spline y = f(x) through (i·`dx`, `ys[i]`), scaled up so that its radius of
/// curvature is at least [`DENSE_MIN_RADIUS`], sampled every `spacing` of arc length: the
/// noise-free samples (x, y, tangent heading).
pub fn spline_samples(ys: &[f64], dx: f64, spacing: f64) -> Vec<(f64, f64, f64)> {
    let n = ys.len() - 1;
    // Second derivatives M_i, M_0 = M_n = 0: the tridiagonal system of the natural spline.
    let mut m = vec![0.0; n + 1];
    if n >= 2 {
        let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
        for i in 1..n {
            let rhs = 6.0 * (ys[i + 1] - 2.0 * ys[i] + ys[i - 1]) / (dx * dx);
            let denom = 4.0 - c[i - 1];
            c[i] = 1.0 / denom;
            d[i] = (rhs - d[i - 1]) / denom;
        }
        for i in (1..n).rev() {
            m[i] = d[i] - c[i] * m[i + 1];
        }
    }
    // κ = |f''|/(1 + f'²)^{3/2} ≤ |f''| ≤ max |M_i| (f'' is linear between knots); scaling the
    // curve by s divides it by s.
    let max_m = m.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
    let scale = (max_m * DENSE_MIN_RADIUS).max(1.0);
    let f = |x: f64| -> (f64, f64) {
        let i = ((x / dx).floor() as usize).min(n - 1);
        let (a, b) = ((i + 1) as f64 * dx - x, x - i as f64 * dx);
        let y = m[i] * a * a * a / (6.0 * dx)
            + m[i + 1] * b * b * b / (6.0 * dx)
            + (ys[i] / dx - m[i] * dx / 6.0) * a
            + (ys[i + 1] / dx - m[i + 1] * dx / 6.0) * b;
        let dy = -m[i] * a * a / (2.0 * dx) + m[i + 1] * b * b / (2.0 * dx) - ys[i] / dx
            + m[i] * dx / 6.0
            + ys[i + 1] / dx
            - m[i + 1] * dx / 6.0;
        (y, dy)
    };
    let end = n as f64 * dx;
    let sub = spacing / scale / 50.0;
    let mut out = Vec::new();
    let (mut x, mut since) = (0.0f64, 0.0f64);
    let (y0, d0) = f(0.0);
    out.push((0.0, scale * y0, d0.atan()));
    loop {
        let (_, d) = f(x);
        let step = sub / (1.0 + d * d).sqrt();
        let xn = (x + step).min(end);
        let (_, dn) = f(xn);
        since += scale * (xn - x) * (1.0 + 0.25 * (d + dn) * (d + dn)).sqrt();
        x = xn;
        if x >= end {
            let (y, d) = f(end);
            if since > 0.3 * spacing {
                out.push((scale * end, scale * y, d.atan()));
            } else {
                *out.last_mut().expect("one sample") = (scale * end, scale * y, d.atan());
            }
            break;
        }
        if since >= spacing {
            let (y, d) = f(x);
            out.push((scale * x, scale * y, d.atan()));
            since = 0.0;
        }
    }
    out
}

/// A clothoid of `length` whose curvature goes linearly from `k0` to `k1` (both within
/// ±1/[`DENSE_MIN_RADIUS`]), from the origin along +x, sampled every `spacing`.
pub fn clothoid_samples(k0: f64, k1: f64, length: f64, spacing: f64) -> Vec<(f64, f64, f64)> {
    let heading = |s: f64| k0 * s + (k1 - k0) * s * s / (2.0 * length);
    let count = (length / spacing).ceil().max(1.0) as usize;
    let sub = 64;
    let mut out = vec![(0.0, 0.0, 0.0)];
    let (mut x, mut y) = (0.0, 0.0);
    for k in 0..count {
        let (a, b) = (
            length * k as f64 / count as f64,
            length * (k + 1) as f64 / count as f64,
        );
        for j in 0..sub {
            let (s0, s1) = (
                a + (b - a) * j as f64 / sub as f64,
                a + (b - a) * (j + 1) as f64 / sub as f64,
            );
            let th = heading(0.5 * (s0 + s1));
            x += (s1 - s0) * th.cos();
            y += (s1 - s0) * th.sin();
        }
        out.push((x, y, heading(b)));
    }
    out
}

/// A circular arc of `radius` turning left by `angle` from the origin along +x, sampled every
/// `spacing`.
pub fn circle_samples(radius: f64, angle: f64, spacing: f64) -> Vec<(f64, f64, f64)> {
    let count = (radius * angle / spacing).ceil().max(1.0) as usize;
    (0..=count)
        .map(|k| {
            let a = angle * k as f64 / count as f64;
            (radius * a.sin(), radius * (1.0 - a.cos()), a)
        })
        .collect()
}

/// The 8-connected grid walk of cell `cell` through the cells of the polyline `corners`
/// (Bresenham between consecutive corners' cells): the cell centres, and as headings (where
/// `headings`) each step's direction, a multiple of π/4, as a grid planner gives it.
pub fn staircase(corners: &[(f64, f64)], cell: f64, headings: bool) -> Vec<DensePose> {
    let cell_of = |(x, y): (f64, f64)| ((x / cell).round() as i64, (y / cell).round() as i64);
    let mut cells = vec![cell_of(corners[0])];
    for w in corners.windows(2) {
        let (x1, y1) = cell_of(w[1]);
        let (mut x, mut y) = *cells.last().expect("a cell");
        let (dx, dy) = ((x1 - x).abs(), -(y1 - y).abs());
        let (sx, sy) = ((x1 - x).signum(), (y1 - y).signum());
        let mut err = dx + dy;
        while (x, y) != (x1, y1) {
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
            cells.push((x, y));
        }
    }
    let mut out: Vec<DensePose> = Vec::with_capacity(cells.len());
    for (k, &(i, j)) in cells.iter().enumerate() {
        let p = DensePose::new(i as f64 * cell, j as f64 * cell);
        let step = if k + 1 < cells.len() {
            Some((cells[k + 1].0 - i, cells[k + 1].1 - j))
        } else if k > 0 {
            Some((i - cells[k - 1].0, j - cells[k - 1].1))
        } else {
            None
        };
        out.push(match (headings, step) {
            (true, Some((a, b))) => p.with_heading((b as f64).atan2(a as f64)),
            _ => p,
        });
    }
    out
}

/// A path with cusps: legs (signed curvature, length), the first driven forwards, the next
/// reversing, and so on, from `start`, each sampled every `spacing`; the cart's heading is
/// continuous. Returns the noise-free samples (x, y, heading) and the indices of the cusps.
pub fn cusp_samples(
    start: Pose<f64>,
    legs: &[(f64, f64)],
    spacing: f64,
) -> (Vec<(f64, f64, f64)>, Vec<usize>) {
    let mut out = vec![(start.x, start.y, start.theta)];
    let mut cusps = Vec::new();
    let mut pose = start;
    for (k, &(kappa, length)) in legs.iter().enumerate() {
        let direction = if k % 2 == 0 { 1.0 } else { -1.0 };
        // The cart's curvature dθ/ds along its heading: travelling backwards along a path of
        // curvature κ (in the travel direction) turns the heading by −κ per metre.
        let along = direction * kappa;
        let seg = Segment {
            start: pose,
            kind: if along > 0.0 {
                SegmentKind::Left
            } else if along < 0.0 {
                SegmentKind::Right
            } else {
                SegmentKind::Straight
            },
            length,
            direction,
            radius: if kappa == 0.0 { 1.0 } else { 1.0 / kappa.abs() },
        };
        if k > 0 {
            cusps.push(out.len() - 1);
        }
        let count = (length / spacing).ceil().max(1.0) as usize;
        for j in 1..=count {
            let q = seg.pose_at(length * j as f64 / count as f64);
            out.push((q.x, q.y, q.theta));
        }
        pose = seg.end();
    }
    (out, cusps)
}

/// A noise amplitude in [0, [`DENSE_NOISE`]], 0 a quarter of the time.
fn noise_amplitude() -> impl Strategy<Value = f64> {
    prop_oneof![1 => Just(0.0), 3 => 0.0..=DENSE_NOISE]
}

/// A rigid motion: rotation and translation within a 10 m box.
fn placement() -> impl Strategy<Value = (f64, (f64, f64))> {
    (-PI..PI, (-5.0..5.0f64, -5.0..5.0f64))
}

/// Natural cubic splines through 3 to 8 control points 1 m apart in x with y in ±0.6 m, scaled
/// to a radius of curvature ≥ [`DENSE_MIN_RADIUS`].
pub fn spline_case() -> impl Strategy<Value = DenseCase> {
    (
        prop::collection::vec(-0.6..0.6f64, 3..=8),
        DENSE_SPACING,
        noise_amplitude(),
        any::<u64>(),
        any::<bool>(),
        placement(),
    )
        .prop_map(|(ys, spacing, noise, seed, headings, (rot, t))| {
            let samples = spline_samples(&ys, 1.0, spacing);
            DenseCase {
                poses: finish(&samples, rot, t, &mut Noise::new(seed, noise), headings),
                tolerance: DENSE_TOLERANCE,
                cusps: Vec::new(),
                steps: 0,
                kind: "spline",
            }
        })
}

/// Clothoids 1 to 6 m long, curvature from k0 to k1 within ±1/[`DENSE_MIN_RADIUS`].
pub fn clothoid_case() -> impl Strategy<Value = DenseCase> {
    let k = 1.0 / DENSE_MIN_RADIUS;
    (
        -k..=k,
        -k..=k,
        1.0..6.0f64,
        DENSE_SPACING,
        noise_amplitude(),
        any::<u64>(),
        any::<bool>(),
        placement(),
    )
        .prop_map(
            |(k0, k1, length, spacing, noise, seed, headings, (rot, t))| {
                let samples = clothoid_samples(k0, k1, length, spacing);
                DenseCase {
                    poses: finish(&samples, rot, t, &mut Noise::new(seed, noise), headings),
                    tolerance: DENSE_TOLERANCE,
                    cusps: Vec::new(),
                    steps: 0,
                    kind: "clothoid",
                }
            },
        )
}

/// Circular arcs of radius [`DENSE_MIN_RADIUS`] to 5 m turning by 0.3 rad to 1.8π, either way.
pub fn circle_case() -> impl Strategy<Value = DenseCase> {
    (
        DENSE_MIN_RADIUS..5.0,
        0.3..1.8 * PI,
        any::<bool>(),
        DENSE_SPACING,
        noise_amplitude(),
        any::<u64>(),
        any::<bool>(),
        placement(),
    )
        .prop_map(
            |(radius, angle, right, spacing, noise, seed, headings, (rot, t))| {
                let mut samples = circle_samples(radius, angle, spacing);
                if right {
                    for s in &mut samples {
                        s.1 = -s.1;
                        s.2 = -s.2;
                    }
                }
                DenseCase {
                    poses: finish(&samples, rot, t, &mut Noise::new(seed, noise), headings),
                    tolerance: DENSE_TOLERANCE,
                    cusps: Vec::new(),
                    steps: 0,
                    kind: "circle",
                }
            },
        )
}

/// Any smooth curve: a spline, a clothoid or a circle.
pub fn smooth_case() -> impl Strategy<Value = DenseCase> {
    prop_oneof![spline_case(), clothoid_case(), circle_case()]
}

/// Staircases: 8-connected grid walks with cells of [`DENSE_CELL`] along a polyline of 1 to 4
/// sides 1 to 3 m long whose corners turn by at most [`DENSE_CORNER`]; tolerance
/// [`STAIRCASE_TOLERANCE_PER_CELL`] cells.
pub fn staircase_case() -> impl Strategy<Value = DenseCase> {
    (
        DENSE_CELL,
        -PI..PI,
        prop::collection::vec((1.0..3.0f64, -DENSE_CORNER..=DENSE_CORNER), 1..=4),
        any::<bool>(),
    )
        .prop_map(|(cell, heading, sides, headings)| {
            let mut corners = vec![(0.0, 0.0)];
            let mut th = heading;
            for (k, &(len, turn)) in sides.iter().enumerate() {
                if k > 0 {
                    th += turn;
                }
                let (x, y) = *corners.last().expect("a corner");
                corners.push((x + len * th.cos(), y + len * th.sin()));
            }
            let poses = staircase(&corners, cell, headings);
            DenseCase {
                steps: poses.len() - 1,
                poses,
                tolerance: STAIRCASE_TOLERANCE_PER_CELL * cell,
                cusps: Vec::new(),
                kind: "staircase",
            }
        })
}

/// A straight staircase: one side of 1 to 4 m in any direction.
pub fn straight_staircase_case() -> impl Strategy<Value = DenseCase> {
    (DENSE_CELL, -PI..PI, 1.0..4.0f64, any::<bool>()).prop_map(|(cell, th, len, headings)| {
        let poses = staircase(
            &[(0.0, 0.0), (len * th.cos(), len * th.sin())],
            cell,
            headings,
        );
        DenseCase {
            steps: poses.len() - 1,
            poses,
            tolerance: STAIRCASE_TOLERANCE_PER_CELL * cell,
            cusps: Vec::new(),
            kind: "staircase",
        }
    })
}

/// Paths with 1 to 3 cusps: 2 to 4 legs of [`DENSE_LEG`], each a line or an arc of radius ≥
/// [`DENSE_MIN_RADIUS`], alternately forwards and reversing, headings continuous.
pub fn cusp_case() -> impl Strategy<Value = DenseCase> {
    let k = 1.0 / DENSE_MIN_RADIUS;
    (
        prop::collection::vec((prop_oneof![1 => Just(0.0), 3 => -k..=k], DENSE_LEG), 2..=4),
        DENSE_SPACING,
        noise_amplitude(),
        any::<u64>(),
        any::<bool>(),
        placement(),
    )
        .prop_map(|(legs, spacing, noise, seed, headings, (rot, t))| {
            let (samples, cusps) = cusp_samples(Pose::new(0.0, 0.0, 0.0), &legs, spacing);
            DenseCase {
                poses: finish(&samples, rot, t, &mut Noise::new(seed, noise), headings),
                tolerance: DENSE_TOLERANCE,
                cusps,
                steps: 0,
                kind: "cusps",
            }
        })
}

/// Any dense path of this module.
pub fn dense_case() -> impl Strategy<Value = DenseCase> {
    prop_oneof![smooth_case(), staircase_case(), cusp_case()]
}
