//! The curve of the fit (proofs/fit.md §1, §5): the kept polyline densified, then covered
//! greedily, from its first point and tangent, by the longest line or arc of curvature at most
//! 1/r_min that the tangent-circle intervals admit, each piece checked against the Hausdorff
//! bound before it is kept, with backtracking where no piece fits.

use core::f64::consts::PI;

use crate::pose::{Pose, wrap_angle};

use super::super::{RouteError, Segment, SegmentKind};
use super::prepare::Prepared;

/// The half-width of the band, in tolerances, in which the search of a piece keeps every
/// densified point (the interval of §5): d_fit = this·tol.
pub const BAND_PER_TOLERANCE: f64 = 0.8;

/// The spacing of the densified polyline, in tolerances: δ_j ≤ this·tol.
pub const DENSIFY_PER_TOLERANCE: f64 = 0.25;

/// The most a fitted arc turns \[rad\]: π, so that the nearest point of every arc is found by
/// its angle (proofs/fit.md §1).
pub const MAX_PIECE_TURN: f64 = PI;

/// The most densified points the fit makes: a tolerance so small against the path's length
/// that it would make more is refused (`RouteError::Setting`, `tolerance`).
pub const MAX_DENSE_POINTS: usize = 4_000_000;

/// The work of the search, in point visits per densified point, after which the fit gives up
/// (`RouteError::NoPath` at the farthest point reached): the fit is linear in the input.
pub const WORK_PER_POINT: usize = 2000;

/// The work of the search, in point visits, spent without getting past the farthest point
/// reached, after which the fit gives up there (`RouteError::NoPath`): an input no curve
/// follows is refused soon after the fit reaches the place where none can.
pub const LOCAL_WORK: usize = 8_000_000;

/// The densified polyline.
#[derive(Debug, Clone)]
pub(super) struct Dense {
    /// The points: the kept positions and the points inserted between them.
    pub q: Vec<(f64, f64)>,
    /// |q_{j+1} − q_j|.
    pub delta: Vec<f64>,
    /// The kept index of the segment each point lies on (its start).
    pub src: Vec<usize>,
    /// The direction of travel at each point \[rad\].
    pub psi: Vec<f64>,
    /// The indices of the ends of the runs: the cusps, then the last point.
    pub ends: Vec<usize>,
    /// The held heading at each point: the given consistent heading of a kept pose, `None` at
    /// the points inserted and where the heading is derived.
    pub held: Vec<Option<f64>>,
    /// The heading tolerance the held headings are held to \[rad\].
    pub heading_tol: f64,
    /// The cart heading the curve ends with where it is held (proofs/fit.md §4).
    pub goal_heading: Option<f64>,
}

/// `prep`'s polyline with points inserted so that consecutive points are at most
/// [`DENSIFY_PER_TOLERANCE`]·`tol` apart; the polyline is unchanged.
pub(super) fn densify(prep: &Prepared, tol: f64, heading_tol: f64) -> Result<Dense, RouteError> {
    let spacing = DENSIFY_PER_TOLERANCE * tol;
    let p = &prep.points;
    let counts: Vec<f64> = p
        .windows(2)
        .map(|w| {
            ((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) / spacing)
                .ceil()
                .max(1.0)
        })
        .collect();
    let total: f64 = counts.iter().sum();
    if total.is_nan() || total >= MAX_DENSE_POINTS as f64 {
        return Err(RouteError::Setting {
            field: "tolerance",
            value: tol,
            range: "large enough that the path densified at tolerance/2 has fewer than 4e6 points",
        });
    }
    let total = total as usize + 1; // exact: an integer below MAX_DENSE_POINTS
    let (mut q, mut src, mut psi, mut held) = (
        Vec::with_capacity(total),
        Vec::with_capacity(total),
        Vec::with_capacity(total),
        Vec::with_capacity(total),
    );
    let mut ends = Vec::with_capacity(prep.cusps.len() + 1);
    let mut cusp = prep.cusps.iter().peekable();
    for (k, w) in p.windows(2).enumerate() {
        if cusp.peek() == Some(&&k) {
            ends.push(q.len());
            cusp.next();
        }
        let count = counts[k] as usize;
        let after_cusp = prep.cusps.binary_search(&k).is_ok();
        for t in 0..count {
            let f = t as f64 / count as f64;
            q.push(if t == 0 {
                w[0]
            } else {
                (
                    w[0].0 + f * (w[1].0 - w[0].0),
                    w[0].1 + f * (w[1].1 - w[0].1),
                )
            });
            src.push(k);
            held.push(if t == 0 { prep.held[k] } else { None });
            psi.push(if t == 0 && after_cusp {
                // The cusp ends its run: the direction it is reached in.
                prep.travel[k]
            } else if f < 0.5 && !after_cusp {
                prep.travel[k]
            } else {
                prep.travel[k + 1]
            });
        }
    }
    let n = p.len() - 1;
    q.push(p[n]);
    src.push(n);
    held.push(prep.held[n]);
    psi.push(prep.travel[n]);
    ends.push(q.len() - 1);
    let delta = q
        .windows(2)
        .map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1))
        .collect();
    Ok(Dense {
        q,
        delta,
        src,
        psi,
        ends,
        held,
        heading_tol,
        goal_heading: prep.goal_heading,
    })
}

/// A fitted piece: its segment, the densified points a..=b it covers (its end is the nearest
/// point of q_b on it), and the Hausdorff bound verified over its pairs.
#[derive(Debug, Clone, Copy)]
pub(super) struct Piece {
    pub seg: Segment,
    pub a: usize,
    pub b: usize,
    pub bound: f64,
}

/// The coordinates of `q` in the travel frame at `start`: along the direction of travel
/// (`direction`·heading) and to its left.
fn local(start: &Pose<f64>, direction: f64, q: (f64, f64)) -> (f64, f64) {
    let (s, c) = start.theta.sin_cos();
    let (ux, uy) = (direction * c, direction * s);
    let (dx, dy) = (q.0 - start.x, q.1 - start.y);
    (ux * dx + uy * dy, ux * dy - uy * dx)
}

/// The nearest point of the piece from the origin along +x with travel curvature `k` (0: a
/// line) and length `len` to the point (x, y): its arc length and its distance.
fn nearest(k: f64, len: f64, (x, y): (f64, f64)) -> (f64, f64) {
    if k == 0.0 {
        let s = x.clamp(0.0, len);
        return (s, (x - s).hypot(y));
    }
    let ak = k.abs();
    let t = (ak * x).atan2(1.0 - k * y);
    let turn = ak * len;
    if (0.0..=turn).contains(&t) {
        let radial = (k * (x * x + y * y) - 2.0 * y).abs() / (1.0 + (k * x).hypot(1.0 - k * y));
        return (t / ak, radial);
    }
    let (ex, ey) = (turn.sin() / ak, k.signum() * (1.0 - turn.cos()) / ak);
    let (d0, d1) = (x.hypot(y), (x - ex).hypot(y - ey));
    if d0 <= d1 { (0.0, d0) } else { (len, d1) }
}

/// The fit's settings the curve needs.
#[derive(Debug, Clone, Copy)]
pub(super) struct Settings {
    pub r_min: f64,
    pub tol: f64,
    pub heading_tol: f64,
}

/// The segment from `start` driven `direction` with travel curvature `k` (clamped to radius ≥
/// r_min; a line where the radius would exceed 1e12·r_min) reaching q's nearest point, with
/// its travel curvature as built.
fn segment(set: &Settings, start: Pose<f64>, direction: f64, k: f64, len: f64) -> (Segment, f64) {
    let radius = (1.0 / k.abs()).max(set.r_min);
    let line = k == 0.0 || radius.is_nan() || radius > 1e12 * set.r_min;
    let cart = direction * k; // the cart's curvature dθ/ds along its heading
    let seg = Segment {
        start,
        kind: if line {
            SegmentKind::Straight
        } else if cart > 0.0 {
            SegmentKind::Left
        } else {
            SegmentKind::Right
        },
        length: len,
        direction,
        radius: if line { set.r_min } else { radius },
    };
    let k_built = if line { 0.0 } else { k.signum() / radius };
    (seg, k_built)
}

/// Checks the piece from `start` with travel curvature `k` over the points a..=b: its end is
/// q_b's nearest point; every pair (j−1, j) has a non-decreasing arc length of the nearest
/// points and (d_{j−1} + d_j + max(δ, gap))/2 ≤ tol. `Err(j)`: the first pair that fails.
fn verify(
    set: &Settings,
    dense: &Dense,
    start: Pose<f64>,
    direction: f64,
    k: f64,
    (a, b): (usize, usize),
) -> Result<Piece, usize> {
    let lb = local(&start, direction, dense.q[b]);
    let (_, k) = segment(set, start, direction, k, 1.0);
    let len = if k == 0.0 {
        lb.0
    } else {
        let t = (k.abs() * lb.0).atan2(1.0 - k * lb.1);
        if t.is_nan() || t > MAX_PIECE_TURN {
            return Err(b);
        }
        t / k.abs()
    };
    if len.is_nan() || len <= 1e-3 * set.tol {
        return Err(b);
    }
    let (seg, _) = segment(set, start, direction, k, len);
    let qa = dense.q[a];
    let (mut s_prev, mut d_prev) = (0.0, (qa.0 - start.x).hypot(qa.1 - start.y));
    let mut bound = d_prev;
    for j in a + 1..=b {
        let (s, d) = nearest(k, len, local(&start, direction, dense.q[j]));
        let gap = s - s_prev;
        let pair = 0.5 * (d_prev + d + dense.delta[j - 1].max(gap));
        if !(gap >= 0.0 && pair <= set.tol && holds(set, dense.held[j], start.theta + k * s)) {
            return Err(j);
        }
        bound = bound.max(pair);
        (s_prev, d_prev) = (s, d);
    }
    Ok(Piece { seg, a, b, bound })
}

/// Whether the curve's heading `theta` at a point's parameter holds its held heading `held`
/// within the heading tolerance, forwards or backwards (proofs/fit.md §13); `true` where none is
/// held.
fn holds(set: &Settings, held: Option<f64>, theta: f64) -> bool {
    held.is_none_or(|h| {
        let e = wrap_angle(theta - h).abs();
        e.min(PI - e) <= set.heading_tol
    })
}

/// The most the goal heading of the curve's last segment, as built, may differ from the held
/// goal heading \[rad\]: the rounding of the biarc's construction (proofs/fit.md §4).
pub const GOAL_HEADING_ROUNDING: f64 = 1e-9;

/// The fraction of the heading tolerance that the search's intervals of curvature hold a held
/// heading to (the check holds it to the whole tolerance): as `BAND_PER_TOLERANCE` for the
/// position (proofs/fit.md §13).
pub const HEADING_BAND_PER_TOLERANCE: f64 = 0.8;

/// The biarc from `start` driven `direction` to q_b with the cart heading `goal` there (the two
/// arcs of equal tangent lengths, proofs/fit.md §4), checked over the points a..=b as `verify`
/// checks a piece (each point on the first arc until its nearest point on the second is nearer
/// or it lies past the first's end, then on the second; q_b on the second); each arc of radius
/// ≥ r_min turning at most π, and the second's end heading within `GOAL_HEADING_ROUNDING` of
/// `goal`. `Err(j)`: the first point that fails.
fn verify_biarc(
    set: &Settings,
    dense: &Dense,
    start: Pose<f64>,
    direction: f64,
    goal: f64,
    (a, b): (usize, usize),
) -> Result<[Piece; 2], usize> {
    let k_max = 1.0 / set.r_min;
    let (vx, vy) = local(&start, direction, dense.q[b]);
    let phi = wrap_angle(goal - start.theta);
    let (sp, cp) = phi.sin_cos();
    let (tx, ty) = (1.0 + cp, sp);
    let vt = vx * tx + vy * ty;
    let vv = vx * vx + vy * vy;
    // d solves 2(cos φ − 1)d² − 2(v·t)d + v·v = 0, the root written without cancellation.
    let disc = vt * vt - 2.0 * (cp - 1.0) * vv;
    let d = vv / (vt + disc.sqrt());
    if !(d > 0.0 && d.is_finite()) {
        return Err(b);
    }
    let (jx, jy) = (0.5 * (d + vx - d * cp), 0.5 * (vy - d * sp));
    let arc = |k: f64, (x, y): (f64, f64)| -> Option<f64> {
        // NaN is refused too.
        if k.abs().partial_cmp(&k_max).is_none_or(|o| o.is_gt()) {
            return None;
        }
        let len = if k == 0.0 {
            x
        } else {
            let t = (k.abs() * x).atan2(1.0 - k * y);
            if t.is_nan() || t > MAX_PIECE_TURN {
                return None;
            }
            t / k.abs()
        };
        (len > 1e-3 * set.tol).then_some(len)
    };
    let k1 = 2.0 * jy / (jx * jx + jy * jy);
    let len1 = arc(k1, (jx, jy)).ok_or(b)?;
    let (seg1, k1) = segment(set, start, direction, k1, len1);
    let mid = seg1.end();
    let (x2, y2) = local(&mid, direction, dense.q[b]);
    let k2 = 2.0 * y2 / (x2 * x2 + y2 * y2);
    let len2 = arc(k2, (x2, y2)).ok_or(b)?;
    let (seg2, k2) = segment(set, mid, direction, k2, len2);
    let off = wrap_angle(seg2.end().theta - goal).abs();
    if off
        .partial_cmp(&GOAL_HEADING_ROUNDING)
        .is_none_or(|o| o.is_gt())
    {
        return Err(b);
    }
    let qa = dense.q[a];
    let (mut s_prev, mut d_prev) = (0.0, (qa.0 - start.x).hypot(qa.1 - start.y));
    let mut bounds = [d_prev, 0.0];
    let mut on_second = false;
    let mut m = a;
    for j in a + 1..=b {
        let (s2, d2) = nearest(k2, len2, local(&mid, direction, dense.q[j]));
        if !on_second {
            let (s1, d1) = nearest(k1, len1, local(&start, direction, dense.q[j]));
            if j < b && s1 < len1 && d1 <= d2 {
                let gap = s1 - s_prev;
                let pair = 0.5 * (d_prev + d1 + dense.delta[j - 1].max(gap));
                if !(gap >= 0.0
                    && pair <= set.tol
                    && holds(set, dense.held[j], start.theta + k1 * s1))
                {
                    return Err(j);
                }
                bounds[0] = bounds[0].max(pair);
                (s_prev, d_prev, m) = (s1, d1, j);
                continue;
            }
            on_second = true;
        }
        let s = len1 + s2;
        let gap = s - s_prev;
        let pair = 0.5 * (d_prev + d2 + dense.delta[j - 1].max(gap));
        if !(gap >= 0.0 && pair <= set.tol && holds(set, dense.held[j], mid.theta + k2 * s2)) {
            return Err(j);
        }
        bounds[1] = bounds[1].max(pair);
        (s_prev, d_prev) = (s, d2);
    }
    Ok([
        Piece {
            seg: seg1,
            a,
            b: m,
            bound: bounds[0],
        },
        Piece {
            seg: seg2,
            a: m,
            b,
            bound: bounds[1],
        },
    ])
}

/// The curvatures tried for a piece that ends at a cusp: the interval cut into this many
/// parts, besides the usual candidates.
const CUSP_TRIALS: usize = 8;

/// Where the fit stopped: the densified point no piece could get past.
#[derive(Debug, Clone, Copy)]
pub(super) struct Stuck(pub usize);

/// The fraction of the admissible interval of curvatures kept clear at each side when a
/// piece's curvature is chosen: the circle then stays inside the band at the piece's far end,
/// and the next piece has room to turn.
const CENTRE_MARGIN: f64 = 0.25;

/// `k` clamped to the interval (lo, hi) with `CENTRE_MARGIN` of its width kept clear at each
/// side; `None` where the margin-clear interval is empty or not a pair of numbers (an interval
/// whose width overflows, or with an infinite end, as extreme settings and coordinates make
/// them: the candidate is infeasible, proofs/fit.md §9).
fn centred(k: f64, (lo, hi): (f64, f64)) -> Option<f64> {
    let margin = CENTRE_MARGIN * (hi - lo);
    let (lo, hi) = (lo + margin, hi - margin);
    (lo <= hi).then(|| k.clamp(lo, hi))
}

/// The intervals of travel curvature (§5) for the points a+1..=cap from `pose` driven
/// `direction`: the running intersection, clipped to ±k_max, while it is not empty and the
/// points do not lie clearly behind the start (x < 0 and ρ > 2d), which an arc of at most π
/// cannot reach; at most `reach` metres from the start when given.
#[allow(clippy::too_many_arguments)]
fn scan(
    dense: &Dense,
    pose: &Pose<f64>,
    direction: f64,
    (a, cap): (usize, usize),
    d: f64,
    k_max: f64,
    reach: Option<f64>,
    out: &mut Vec<(f64, f64)>,
) {
    out.clear();
    let h_band = HEADING_BAND_PER_TOLERANCE * dense.heading_tol;
    let (mut lo, mut hi) = (-k_max, k_max);
    for j in a + 1..=cap {
        let (x, y) = local(pose, direction, dense.q[j]);
        let rho2 = x * x + y * y;
        if reach.is_some_and(|r| rho2 > r * r) {
            break;
        }
        if x < 0.0 && rho2 > 4.0 * d * d {
            break;
        }
        // q within d of the circle of travel curvature k through the start, tangent to the
        // travel, iff k(ρ² − d²) ∈ [2(y − d), 2(y + d)].
        let den = rho2 - d * d;
        if den > 0.0 {
            lo = lo.max(2.0 * (y - d) / den);
            hi = hi.min(2.0 * (y + d) / den);
            // A held heading: the tangent at q's radial projection turns by
            // α(κ) = atan2(κx, 1 − κy) from the start's, increasing in κ where x > 0, so
            // |α − e| ≤ h_band is κ ∈ [κ(e − h_band), κ(e + h_band)], κ(α) = sin α/(x cos α +
            // y sin α) where that denominator is > 0 (else no bound on that side).
            if let (Some(h), true) = (dense.held[j], x > 0.0) {
                let mut e = wrap_angle(h - pose.theta);
                if e > 0.5 * PI {
                    e -= PI;
                } else if e < -0.5 * PI {
                    e += PI;
                }
                let k_of = |alpha: f64| {
                    let alpha = alpha.clamp(-0.5 * PI, 0.5 * PI);
                    let (sa, ca) = alpha.sin_cos();
                    let den = x * ca + y * sa;
                    (den > 0.0).then(|| sa / den)
                };
                if let Some(k) = k_of(e - h_band) {
                    lo = lo.max(k);
                }
                if let Some(k) = k_of(e + h_band) {
                    hi = hi.min(k);
                }
            }
        }
        if lo.is_nan() || hi.is_nan() || lo > hi {
            break;
        }
        out.push((lo, hi));
    }
}

/// How far the run after the cusp `cusp` reaches (the densified index of the farthest point
/// its first piece's intervals admit) from the best piece from `from` (driven `direction` from
/// point b) that ends at the cusp, its curvature chosen as the search chooses it there (the
/// tangent-matching one, the interval's middle, a line where one fits, and the interval
/// through); `intervals` are those of b+1..=cusp from `from`. `None` where no such piece
/// verifies. This is the lookahead across a cusp: the heading a run ends with at its cusp is
/// the one the next run starts with, and a piece before the cusp that leaves the last piece
/// no heading the next run can follow is scored below one that does (proofs/fit.md §5).
#[allow(clippy::too_many_arguments)]
fn cusp_reach(
    set: &Settings,
    dense: &Dense,
    from: &Pose<f64>,
    direction: f64,
    (b, cusp): (usize, usize),
    intervals: &[(f64, f64)],
    work: &mut usize,
    buf: &mut Vec<(f64, f64)>,
) -> Option<usize> {
    let last = dense.q.len() - 1;
    let after = dense
        .ends
        .iter()
        .copied()
        .find(|&e| e > cusp)
        .unwrap_or(last);
    let (lo, hi) = intervals[cusp - b - 1];
    let (x, y) = local(from, direction, dense.q[cusp]);
    let (s, c) = from.theta.sin_cos();
    let tangent = (direction * s).atan2(direction * c);
    let turn = wrap_angle(dense.psi[cusp] - tangent);
    let mut ks: Vec<f64> = centred(turn / x.hypot(y), (lo, hi)).into_iter().collect();
    ks.push(0.5 * (lo + hi));
    if lo <= 0.0 && 0.0 <= hi {
        ks.push(0.0);
    }
    ks.extend((1..CUSP_TRIALS).map(|i| lo + (hi - lo) * i as f64 / CUSP_TRIALS as f64));
    let mut best: Option<usize> = None;
    for k in ks {
        *work += cusp - b;
        let Ok(p) = verify(set, dense, *from, direction, k, (b, cusp)) else {
            continue;
        };
        scan(
            dense,
            &p.seg.end(),
            -direction,
            (cusp, after),
            BAND_PER_TOLERANCE * set.tol,
            1.0 / set.r_min,
            None,
            buf,
        );
        *work += buf.len() + 1;
        best = best.max(Some(cusp + buf.len()));
    }
    best
}

/// The curve: pieces from `start` (the first point, exactly, with the start heading) driven
/// `first_direction`, over every densified point, ending at the last point; G1 across pieces
/// and cusps (each piece starts at the previous one's end pose). Returns the pieces and the
/// verified Hausdorff bound. With `across_cusps`, a candidate whose lookahead reaches a cusp is
/// scored by the reach of the run after the cusp (`cusp_reach`).
pub(super) fn fit_curve(
    set: &Settings,
    dense: &Dense,
    start: Pose<f64>,
    first_direction: f64,
    across_cusps: bool,
) -> Result<(Vec<Piece>, f64), Stuck> {
    let last = dense.q.len() - 1;
    let d_band = BAND_PER_TOLERANCE * set.tol;
    let k_max = 1.0 / set.r_min;
    let budget = WORK_PER_POINT
        .saturating_mul(dense.q.len())
        .saturating_add(1000);
    let mut work = 0usize;
    let mut farthest = 0usize;
    let mut pieces: Vec<Piece> = Vec::new();
    let (mut pose, mut direction, mut a) = (start, first_direction, 0usize);
    let mut limit: Option<usize> = None;
    let mut snap = true;
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    let mut ahead: Vec<(f64, f64)> = Vec::new();
    let mut behind: Vec<(f64, f64)> = Vec::new();
    let run_end_after = |a: usize| dense.ends.iter().copied().find(|&e| e > a).unwrap_or(last);
    let mut local_start = 0usize;
    while a < last {
        if a > farthest {
            farthest = a;
            local_start = work;
        }
        let run_end = run_end_after(a);
        let cap = limit.map_or(run_end, |l| run_end.min(a + l));
        scan(
            dense,
            &pose,
            direction,
            (a, cap),
            d_band,
            k_max,
            None,
            &mut intervals,
        );
        work += intervals.len() + 1;
        let b_max = a + intervals.len();
        let (ux, uy) = {
            let (s, c) = pose.theta.sin_cos();
            (direction * c, direction * s)
        };
        let tangent = uy.atan2(ux);
        // The piece a..=b with its curvature chosen in the interval of b: a line where one fits
        // and the data's direction at q_b is within half the heading tolerance of the tangent,
        // else the curvature that turns the tangent to that direction, kept CENTRE_MARGIN
        // clear of the interval's ends.
        let attempt = |b: usize, work: &mut usize| -> Result<Piece, usize> {
            let (lo, hi) = intervals[b - a - 1];
            let (x, y) = local(&pose, direction, dense.q[b]);
            let turn = wrap_angle(dense.psi[b] - tangent);
            let k = if snap && lo <= 0.0 && 0.0 <= hi && turn.abs() <= 0.5 * set.heading_tol {
                0.0
            } else {
                centred(turn / x.hypot(y), (lo, hi)).ok_or(b)?
            };
            *work += b - a;
            verify(set, dense, pose, direction, k, (a, b))
        };
        // The circle from `from` (driven `dir`) from point b through the run's end point, if
        // its curvature is admissible and it verifies.
        let final_circle = |from: &Pose<f64>,
                            dir: f64,
                            b: usize,
                            work: &mut usize,
                            buf: &mut Vec<(f64, f64)>|
         -> Option<Piece> {
            scan(dense, from, dir, (b, run_end), d_band, k_max, None, buf);
            *work += buf.len() + 1;
            if b + buf.len() != run_end {
                return None;
            }
            let (x, y) = local(from, dir, dense.q[run_end]);
            let k_end = 2.0 * y / (x * x + y * y);
            let (lo, hi) = buf[buf.len() - 1];
            if !(lo <= k_end && k_end <= hi) {
                return None;
            }
            *work += run_end - b;
            verify(set, dense, *from, dir, k_end, (b, run_end)).ok()
        };
        // The piece from `from` (driven `dir`) from point b that ends at the run's end point
        // exactly: the circle through it, if its curvature is admissible and it verifies; at the
        // last point with a held goal heading, that circle where it ends with the goal heading
        // (to `GOAL_HEADING_ROUNDING`), else the biarc to the goal pose (proofs/fit.md §4).
        let final_from = |from: &Pose<f64>,
                          dir: f64,
                          b: usize,
                          work: &mut usize,
                          buf: &mut Vec<(f64, f64)>|
         -> Option<(Piece, Option<Piece>)> {
            let goal = dense.goal_heading.filter(|_| run_end == last);
            let one = final_circle(from, dir, b, work, buf);
            match (goal, one) {
                (None, one) => one.map(|p| (p, None)),
                (Some(h), Some(p))
                    if wrap_angle(p.seg.end().theta - h).abs() <= GOAL_HEADING_ROUNDING =>
                {
                    Some((p, None))
                }
                (Some(h), _) => {
                    *work += 2 * (run_end - b);
                    verify_biarc(set, dense, *from, dir, h, (b, run_end))
                        .ok()
                        .map(|[p, q]| (p, Some(q)))
                }
            }
        };
        // A run ends at its end point exactly: the last point, and each cusp, so that the
        // reversed run starts on the data.
        let mut found: Option<Piece> = None;
        let mut second: Option<Piece> = None;
        if b_max == run_end && run_end == last {
            (found, second) = final_from(&pose, direction, a, &mut work, &mut ahead)
                .map_or((None, None), |(p, q)| (Some(p), q));
            // Else end this piece where the piece from its end reaches the run's end point:
            // the farthest of run_end − 1, run_end − 2, run_end − 4, … that does.
            let mut m = 1usize;
            while found.is_none() && m < run_end - a {
                if let Ok(p) = attempt(run_end - m, &mut work) {
                    let end = p.seg.end();
                    if final_from(&end, direction, p.b, &mut work, &mut ahead).is_some() {
                        found = Some(p);
                    }
                }
                m *= 2;
            }
        }
        if found.is_none() && b_max < last {
            // Candidates: ends b at b_max, 3/4 and 1/2 of the way, and the farthest whose
            // tangent-matching curvature lies inside its interval; curvatures: that one
            // (clamped CENTRE_MARGIN clear of the ends), the interval's middle, and 0 where a
            // line fits. Each verified candidate is scored by how far the next piece's
            // intervals reach from its end (a lookahead of one piece); the best is taken, a
            // line where it ties, then the longer.
            let mut ends = vec![b_max, a + (b_max - a) * 3 / 4, a + (b_max - a) / 2];
            let mut bt = b_max;
            while bt > a + 1 {
                let (lo, hi) = intervals[bt - a - 1];
                let (x, y) = local(&pose, direction, dense.q[bt]);
                let k = wrap_angle(dense.psi[bt] - tangent) / x.hypot(y);
                let margin = CENTRE_MARGIN * (hi - lo);
                if lo + margin <= k && k <= hi - margin {
                    break;
                }
                bt -= 1;
            }
            work += b_max - bt;
            ends.push(bt);
            ends.retain(|&b| b > a);
            ends.sort_unstable();
            ends.dedup();
            let mut best: Option<(usize, bool, Piece)> = None;
            for &b in ends.iter().rev() {
                let (lo, hi) = intervals[b - a - 1];
                let (x, y) = local(&pose, direction, dense.q[b]);
                let turn = wrap_angle(dense.psi[b] - tangent);
                let mut ks: Vec<f64> = centred(turn / x.hypot(y), (lo, hi)).into_iter().collect();
                ks.push(0.5 * (lo + hi));
                if snap && lo <= 0.0 && 0.0 <= hi {
                    ks.push(0.0);
                }
                // At a cusp the next run starts along the reversed tangent: try the interval
                // through, so that some end tangent lets it start.
                if b == run_end && b < last {
                    ks.extend(
                        (1..CUSP_TRIALS).map(|i| lo + (hi - lo) * i as f64 / CUSP_TRIALS as f64),
                    );
                }
                for k in ks {
                    work += b - a;
                    let Ok(p) = verify(set, dense, pose, direction, k, (a, b)) else {
                        continue;
                    };
                    let next_dir = if dense.ends.contains(&b) && b < last {
                        -direction
                    } else {
                        direction
                    };
                    let end = p.seg.end();
                    let next_end = run_end_after(b);
                    scan(
                        dense,
                        &end,
                        next_dir,
                        (b, next_end),
                        d_band,
                        k_max,
                        None,
                        &mut ahead,
                    );
                    work += ahead.len() + 1;
                    let mut score = b + ahead.len();
                    if across_cusps && score == next_end && next_end < last {
                        // The next piece reaches a cusp: score by how far the run after it
                        // reaches from the best piece that ends there.
                        if let Some(s) = cusp_reach(
                            set,
                            dense,
                            &end,
                            next_dir,
                            (b, next_end),
                            &ahead,
                            &mut work,
                            &mut behind,
                        ) {
                            score = s;
                        }
                    }
                    let line = k == 0.0;
                    let better = match &best {
                        None => true,
                        Some((s, l, q)) => {
                            score > *s || (score == *s && ((line && !l) || (line == *l && b > q.b)))
                        }
                    };
                    if better {
                        best = Some((score, line, p));
                    }
                }
            }
            found = best.map(|(_, _, p)| p);
        }
        if work > budget || work - local_start > LOCAL_WORK {
            return Err(Stuck(farthest));
        }
        match found {
            Some(p) => {
                pieces.push(p);
                let p = match second {
                    Some(q) => {
                        pieces.push(q);
                        q
                    }
                    None => p,
                };
                pose = p.seg.end();
                a = p.b;
                if dense.ends.contains(&a) && a < last {
                    direction = -direction;
                }
                limit = None;
                snap = true;
            }
            None => {
                // Backtrack: the last piece that spans two or more points is tried again with
                // at most half its span, without preferring a line; shorter ones are dropped.
                loop {
                    let Some(p) = pieces.pop() else {
                        return Err(Stuck(farthest));
                    };
                    if p.b - p.a >= 2 {
                        pose = p.seg.start;
                        direction = p.seg.direction;
                        a = p.a;
                        limit = Some((p.b - p.a) / 2);
                        snap = false;
                        break;
                    }
                }
            }
        }
    }
    let bound = pieces.iter().fold(0.0f64, |m, p| m.max(p.bound));
    Ok((pieces, bound))
}
