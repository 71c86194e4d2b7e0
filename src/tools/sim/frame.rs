//! The simulator's local frame (proofs/coordinates.md §3): the origin a run is translated by,
//! and the translation of its inputs and its outcome.

use crate::pose::Pose;

use super::Outcome;

/// The grid \[m\] to which the simulator rounds the origin of its local frame: 2¹⁶ m.
pub const LOCAL_GRID: f64 = 65536.0;

/// The origin of the local frame for a run near `p`: its position rounded to a multiple of
/// [`LOCAL_GRID`] per axis, (0, 0) within half of it of the origin. Translating a coordinate
/// within half a grid of it is exact (proofs/coordinates.md §3).
#[must_use]
pub fn local_origin(p: &Pose<f64>) -> (f64, f64) {
    let round = |x: f64| (x / LOCAL_GRID).round() * LOCAL_GRID;
    (round(p.x), round(p.y))
}

/// The origin of the simulator's local frame for a run anchored at `anchor` whose inputs (the
/// waypoints, the goal, the start) are `poses` (proofs/coordinates.md §3). Per axis: 0 where the
/// anchor's coordinate c is below [`LOCAL_GRID`]/2 in magnitude (runs there are unchanged);
/// otherwise c itself, if every input's coordinate is translated exactly by it (Sterbenz's lemma
/// gives that for every coordinate within a factor 2 of c, so within |c|/2 ≥ 2¹⁴ m of it), so
/// that the local coordinates are of the size of the path and their float grid is the one a path
/// near the origin has; otherwise [`local_origin`]'s multiple of [`LOCAL_GRID`].
#[must_use]
pub fn local_frame(
    anchor: &Pose<f64>,
    poses: impl Iterator<Item = Pose<f64>> + Clone,
) -> (f64, f64) {
    let grid = local_origin(anchor);
    let axis = |c: f64, g: f64, coordinate: fn(&Pose<f64>) -> f64| {
        if g == 0.0 {
            return 0.0;
        }
        if poses.clone().all(|p| exact_difference(coordinate(&p), c)) {
            c
        } else {
            g
        }
    };
    (
        axis(anchor.x, grid.0, |p| p.x),
        axis(anchor.y, grid.1, |p| p.y),
    )
}

/// Whether a − b is a float (its rounding error, by Knuth's TwoSum on a + (−b), is zero).
fn exact_difference(a: f64, b: f64) -> bool {
    let s = a - b;
    let bb = s - a;
    s.is_finite() && (a - (s - bb)) + (-b - bb) == 0.0
}

/// `p` translated by `sign`·`origin`.
pub(super) fn translate(p: &Pose<f64>, origin: (f64, f64), sign: f64) -> Pose<f64> {
    Pose::new(p.x + sign * origin.0, p.y + sign * origin.1, p.theta)
}

/// The outcome of a run in the local frame at `origin`, in the given frame.
pub(super) fn translate_outcome(mut out: Outcome, origin: (f64, f64)) -> Outcome {
    if origin != (0.0, 0.0) {
        for s in &mut out.samples {
            s.pose = translate(&s.pose, origin, 1.0);
        }
        for s in &mut out.switches {
            s.pose = translate(&s.pose, origin, 1.0);
        }
        out.arrival_measured = out.arrival_measured.map(|p| translate(&p, origin, 1.0));
    }
    out
}
