//! The input of the fit made ready (proofs/fit.md §2–§4): finite coordinates, duplicates
//! dropped, the direction of travel at every pose from the points, the cusps, the driving
//! direction of each run between cusps, and the headings checked against the points.

use crate::pose::wrap_angle;

use super::super::RouteError;
use super::{DensePose, Fit};

/// A pose closer than this many tolerances to the pose kept before it is a near-duplicate and is
/// dropped (proofs/fit.md §2).
pub const DUPLICATE_PER_TOLERANCE: f64 = 0.01;

/// The half-window of the chords that give the direction of travel, in tolerances: the chord at
/// a pose runs from the first pose at least this far behind it (in arc length along the
/// polyline) to the first at least this far ahead (proofs/fit.md §3).
pub const WINDOW_PER_TOLERANCE: f64 = 8.0;

/// The input made ready.
#[derive(Debug, Clone)]
pub(super) struct Prepared {
    /// The positions kept, in order.
    pub points: Vec<(f64, f64)>,
    /// The input index of each kept position.
    pub index: Vec<usize>,
    /// The input indices dropped as duplicates.
    pub duplicates: Vec<usize>,
    /// The kept indices (into `points`) of the cusps, in order.
    pub cusps: Vec<usize>,
    /// The direction of travel at each kept position \[rad\]: the chord within its run.
    pub travel: Vec<f64>,
    /// +1 if the first run is driven forwards, −1 reversing; the runs alternate.
    pub first_direction: f64,
    /// The cart's heading at the first pose \[rad\]: the given one where consistent, else the
    /// direction of travel (turned by π on a reversing run).
    pub start_heading: f64,
    /// The kept poses whose heading was absent or inconsistent.
    pub derived: usize,
    /// The given heading of each kept pose where it is consistent (held by the fit within the
    /// heading tolerance, proofs/fit.md §13), `None` where it is derived.
    pub held: Vec<Option<f64>>,
    /// The goal heading the curve ends with: the last pose's given heading where it is
    /// consistent with the last run's driving direction (proofs/fit.md §4), else `None` (the
    /// curve's tangent there).
    pub goal_heading: Option<f64>,
}

/// Checks `poses` and makes them ready for the curve fit.
pub(super) fn prepare(poses: &[DensePose], fit: &Fit) -> Result<Prepared, RouteError> {
    for (index, p) in poses.iter().enumerate() {
        for (field, value) in [("x", p.x), ("y", p.y), ("theta", p.theta.unwrap_or(0.0))] {
            if !value.is_finite() {
                return Err(RouteError::NonFinite {
                    index,
                    field,
                    value,
                });
            }
        }
    }
    if poses.len() < 2 {
        return Err(RouteError::TooFewPoses { count: poses.len() });
    }
    let tol = fit.tolerance();
    let near = DUPLICATE_PER_TOLERANCE * tol;
    let dist = |a: (f64, f64), b: (f64, f64)| (b.0 - a.0).hypot(b.1 - a.1);
    let mut points: Vec<(f64, f64)> = vec![(poses[0].x, poses[0].y)];
    let mut index = vec![0usize];
    let mut duplicates = Vec::new();
    for (i, p) in poses.iter().enumerate().skip(1) {
        let q = (p.x, p.y);
        // A distance that overflows to +∞ is not a duplicate; none is NaN (finite
        // coordinates), but a NaN would count as one rather than as a pose.
        let d = dist(points[points.len() - 1], q);
        if d.is_nan() || d < near {
            duplicates.push(i);
        } else {
            points.push(q);
            index.push(i);
        }
    }
    // The last pose stays, exactly: where it was dropped as a duplicate of the pose kept
    // before it, that pose goes instead (never the first).
    let last = poses.len() - 1;
    if index[index.len() - 1] != last {
        if index.len() == 1 {
            return Err(RouteError::NoMotion);
        }
        let gone = index.pop().expect("two kept");
        points.pop();
        duplicates.retain(|&d| d != last);
        duplicates.push(gone);
        duplicates.sort_unstable();
        points.push((poses[last].x, poses[last].y));
        index.push(last);
        if index.len() == 1 {
            return Err(RouteError::NoMotion);
        }
    }
    if points.len() < 2 {
        return Err(RouteError::NoMotion);
    }

    let n = points.len();
    // Arc length along the kept polyline.
    let mut station = Vec::with_capacity(n);
    station.push(0.0);
    for k in 1..n {
        station.push(station[k - 1] + dist(points[k - 1], points[k]));
    }
    let w = WINDOW_PER_TOLERANCE * tol;
    // For every k: the last index at least w behind (None if none), the first at least w ahead,
    // both found with a moving pointer (linear in n).
    let mut behind: Vec<Option<usize>> = Vec::with_capacity(n);
    let mut j = 0usize;
    let mut found: Option<usize> = None;
    for k in 0..n {
        while j < k && station[k] - station[j] >= w {
            found = Some(j);
            j += 1;
        }
        behind.push(found);
    }
    let mut ahead: Vec<Option<usize>> = vec![None; n];
    let mut j = 0usize;
    for (k, slot) in ahead.iter_mut().enumerate() {
        j = j.max(k + 1);
        while j < n && station[j] - station[k] < w {
            j += 1;
        }
        *slot = (j < n).then_some(j);
    }
    let angle = |a: (f64, f64), b: (f64, f64)| (b.1 - a.1).atan2(b.0 - a.0);
    let unit = |a: (f64, f64), b: (f64, f64)| {
        let d = dist(a, b);
        ((b.0 - a.0) / d, (b.1 - a.1) / d)
    };

    // Cusps (proofs/fit.md §3): a pose whose chord behind and chord ahead point more than a
    // right angle apart is a candidate; candidates closer than w in arc length form one
    // cluster, whose cusp is the pose farthest along the chord behind its first candidate.
    let candidate: Vec<bool> = (0..n)
        .map(|k| match (behind[k], ahead[k]) {
            (Some(b), Some(a)) => {
                let (u, v) = (unit(points[b], points[k]), unit(points[k], points[a]));
                u.0 * v.0 + u.1 * v.1 < 0.0
            }
            _ => false,
        })
        .collect();
    let mut cusps = Vec::new();
    let mut k = 0;
    while k < n {
        if !candidate[k] {
            k += 1;
            continue;
        }
        let first = k;
        let mut end = k;
        let mut probe = k + 1;
        while probe < n && station[probe] - station[end] < w {
            if candidate[probe] {
                end = probe;
            }
            probe += 1;
        }
        let b = behind[first].expect("a candidate has a chord behind");
        let u = unit(points[b], points[first]);
        let along =
            |i: usize| (points[i].0 - points[b].0) * u.0 + (points[i].1 - points[b].1) * u.1;
        let mut best = first;
        for i in first..=end {
            if along(i) > along(best) {
                best = i;
            }
        }
        if best > 0 && best + 1 < n && cusps.last().is_none_or(|&c| best > c) {
            cusps.push(best);
        }
        k = end + 1;
    }

    // The direction of travel at each pose: the chord from w behind to w ahead within its run
    // (cut at the run's ends, and at least the neighbouring segment).
    let mut travel = vec![0.0; n];
    let mut window = vec![(0usize, 0usize); n];
    let mut bounds = vec![0usize];
    bounds.extend(cusps.iter().copied());
    bounds.push(n - 1);
    for r in bounds.windows(2) {
        let (lo, hi) = (r[0], r[1]);
        for (k, t) in travel.iter_mut().enumerate().take(hi + 1).skip(lo) {
            let from = behind[k].map_or(lo, |b| b.max(lo));
            let to = ahead[k].map_or(hi, |a| a.min(hi));
            let (from, to) = if from == to {
                (from.saturating_sub(1).max(lo), (to + 1).min(hi))
            } else {
                (from, to)
            };
            *t = angle(points[from], points[to]);
            window[k] = (from, to);
        }
    }
    // At a cusp the pose ends one run and starts the next: its direction of travel is that of
    // the run it ends (the next run starts along the opposite direction).
    for &c in &cusps {
        let from = behind[c].map_or(0, |b| b.max(bounds[0]));
        travel[c] = angle(points[from], points[c]);
    }

    // The driving direction of the first run: by the given headings of its poses (forwards where
    // most point along the travel), forwards where none is given.
    let heading_of = |k: usize| poses[index[k]].theta;
    let first_end = cusps.first().copied().unwrap_or(n - 1);
    let mut vote = 0i64;
    for (k, &t) in travel.iter().enumerate().take(first_end + 1) {
        if let Some(th) = heading_of(k) {
            vote += if wrap_angle(th - t).abs() < core::f64::consts::FRAC_PI_2 {
                1
            } else {
                -1
            };
        }
    }
    let first_direction = if vote < 0 { -1.0 } else { 1.0 };

    // Headings: consistent where within the heading tolerance of the travel, forwards or
    // backwards.
    let tol_h = fit.heading_tolerance();
    let consistent = |th: f64, k: usize| {
        let e = wrap_angle(th - travel[k]).abs();
        e <= tol_h || core::f64::consts::PI - e <= tol_h
    };
    let derived = (0..n)
        .filter(|&k| heading_of(k).is_none_or(|th| !consistent(th, k)))
        .count();
    // Held (proofs/fit.md §13): a consistent heading whose chord's window holds no given heading
    // that is inconsistent at its own pose (a grid walk's step headings, a multiple of π/4,
    // are then not held where the walk's steps turn within the window). `odd[i]`: such poses
    // before i.
    let mut odd = vec![0usize; n + 1];
    for k in 0..n {
        let bad = heading_of(k).is_some_and(|th| !consistent(th, k));
        odd[k + 1] = odd[k] + usize::from(bad);
    }
    let held: Vec<Option<f64>> = (0..n)
        .map(|k| {
            let (from, to) = window[k];
            heading_of(k).filter(|&th| consistent(th, k) && odd[to + 1] == odd[from])
        })
        .collect();
    let last_direction = if cusps.len() % 2 == 0 {
        first_direction
    } else {
        -first_direction
    };
    let end_expected = if last_direction > 0.0 {
        travel[n - 1]
    } else {
        wrap_angle(travel[n - 1] + core::f64::consts::PI)
    };
    let goal_heading = held[n - 1].filter(|&th| wrap_angle(th - end_expected).abs() <= tol_h);
    let expected = if first_direction > 0.0 {
        travel[0]
    } else {
        wrap_angle(travel[0] + core::f64::consts::PI)
    };
    let start_heading = match heading_of(0) {
        Some(th) if wrap_angle(th - expected).abs() <= tol_h => th,
        _ => expected,
    };
    Ok(Prepared {
        points,
        index,
        duplicates,
        cusps,
        travel,
        first_direction,
        start_heading,
        derived,
        held,
        goal_heading,
    })
}
