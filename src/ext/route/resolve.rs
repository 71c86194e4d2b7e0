//! From a route to waypoints: the route poses and pieces merged below the resolution length, the
//! cuts into legs, the speed caps and accuracies of each waypoint, the brakes and the resolution
//! at the planner's rate (proofs/route.md §1, §5–§7, §11).

use super::{
    ACCEL_MARGIN, CUBIC_PEAK_ACCEL, MAX_LEGS, MIN_SEGMENT_PER_RADIUS, Merge, Planner, Route,
    RouteError, RoutePose, Segment, SegmentKind, TERMINAL_SPEED_FRACTION,
};
use crate::circle;
use crate::frame::error_frame;
use crate::path::Waypoint;
use crate::pose::{Pose, wrap_angle};

/// An upper bound on B = √(1 + π²/4) = [`circle::b1_bound`], the bound on |∇a| and on |b1|
/// (proofs/circle-map.md §2): it exceeds B by 7.3·10⁻⁷. The terminal speed is divided by
/// 1 + `B1_MAX`·ε_{n−1}/|d_{n−1}| (proofs/route.md §7), so the larger value only lowers it.
const B1_MAX: f64 = 1.862_096_619_670_449_6;

/// A piece of the planned curve that becomes one leg: from `s0` on segment `seg` to `s1` on
/// segment `last` (the same segment unless sub-resolution pieces were merged into it).
#[derive(Debug, Clone)]
struct Piece {
    seg: usize,
    s0: f64,
    last: usize,
    s1: f64,
    /// Its arc length along the planned curve \[m\].
    len: f64,
    /// Its end pose (the route pose itself where the piece ends one).
    end: Pose<f64>,
    /// The route pose its end is, if any.
    route_end: Option<usize>,
    /// The speed asked at its end (the route poses' speeds it stands for, the least), if any.
    asked: Option<f64>,
    /// The route poses whose waypoint its end is (its own and those merged into it).
    stands: Vec<usize>,
    /// Its arc length along the whole route at its end \[m\].
    station: f64,
    /// Its speed cap ω_max·R where it holds an arc, or +∞; the least of the pieces merged into
    /// it, kept by its parts when it is cut.
    cap: f64,
    /// Whether a piece was merged into it, or into the piece it was cut from.
    merged: bool,
}

/// Where [`Planner::split`] cuts a piece.
#[derive(Debug, Clone, Copy)]
enum Cut {
    /// At its middle.
    Middle,
    /// So that the second part is its last `l` metres.
    Last(f64),
}

impl Planner {
    /// Checks the route, plans each pair of poses with `pair` (signed segment lengths, < 0
    /// reversing), merges what the controller cannot resolve at the planner's rate, and cuts the
    /// curve into a validated path.
    pub(super) fn plan<P, F>(&self, route: &[P], pair: F) -> Result<Route, RouteError>
    where
        P: Into<RoutePose> + Copy,
        F: Fn(usize, &Pose<f64>, &Pose<f64>) -> Result<Vec<(SegmentKind, f64)>, RouteError>,
    {
        let route: Vec<RoutePose> = route.iter().map(|&p| p.into()).collect();
        self.check(&route)?;
        let m = route.len() - 1;
        let tiny = MIN_SEGMENT_PER_RADIUS * self.r_min;
        let is_tiny = |q0: &Pose<f64>, q1: &Pose<f64>| {
            (q1.x - q0.x).hypot(q1.y - q0.y) <= tiny
                && wrap_angle(q1.theta - q0.theta).abs() <= MIN_SEGMENT_PER_RADIUS
        };
        let l_res = self.resolution_length();

        // The route poses driven to (proofs/route.md §11): a pose whose curve from the last kept
        // pose is shorter than ℓ_res is merged into that pose; at the goal, which stays exact,
        // the kept poses before it are merged into it instead while their curve to it is shorter
        // than ℓ_res (never q_0).
        let mut kept = vec![0usize];
        let mut absorbed: Vec<Vec<usize>> = vec![Vec::new(); m + 1];
        let length_of = |from: usize, to: usize| -> Result<f64, RouteError> {
            Ok(pair(from, &route[from].pose, &route[to].pose)?
                .iter()
                .map(|s| s.1.abs())
                .sum())
        };
        for j in 1..=m {
            let from = kept[kept.len() - 1];
            if is_tiny(&route[from].pose, &route[j].pose) || length_of(from, j)? >= l_res {
                kept.push(j);
                continue;
            }
            if j < m {
                absorbed[from].push(j);
                continue;
            }
            loop {
                let from = kept[kept.len() - 1];
                if from == 0
                    || is_tiny(&route[from].pose, &route[m].pose)
                    || length_of(from, m)? >= l_res
                {
                    break;
                }
                kept.pop();
                let moved = core::mem::take(&mut absorbed[from]);
                absorbed[m].push(from);
                absorbed[m].extend(moved);
            }
            kept.push(m);
        }
        self.build(&route, &kept, &absorbed, |j, q0, q1| {
            Ok(pair(j, q0, q1)?
                .into_iter()
                .map(|(kind, signed)| (kind, signed, self.r_min))
                .collect())
        })
    }

    /// The second half of every route (proofs/route.md §1, §5–§7, §11; proofs/fit.md §6): from
    /// the route poses driven to (`kept`, each with the route poses `absorbed` into it) and the
    /// curve of each pair of them (`pair`: kind, signed length, < 0 reversing, and radius of each
    /// segment, driven from the first pose of the pair) to the pieces, the legs, their speeds and
    /// accuracies, the brakes, the resolution at the planner's rate, and the validated route.
    pub(super) fn build<F>(
        &self,
        route: &[RoutePose],
        kept: &[usize],
        absorbed: &[Vec<usize>],
        pair: F,
    ) -> Result<Route, RouteError>
    where
        F: Fn(usize, &Pose<f64>, &Pose<f64>) -> Result<Vec<(SegmentKind, f64, f64)>, RouteError>,
    {
        let m = route.len() - 1;
        let tiny = MIN_SEGMENT_PER_RADIUS * self.r_min;
        let is_tiny = |q0: &Pose<f64>, q1: &Pose<f64>| {
            (q1.x - q0.x).hypot(q1.y - q0.y) <= tiny
                && wrap_angle(q1.theta - q0.theta).abs() <= MIN_SEGMENT_PER_RADIUS
        };
        let v_top = self.top_speed();
        let t_leg = self.leg_time();
        let l_res = self.resolution_length();
        let asked_at = |t: usize| -> Option<f64> {
            core::iter::once(t)
                .chain(absorbed[t].iter().copied())
                .filter_map(|r| route[r].speed)
                .reduce(f64::min)
        };
        let stands_at = |t: usize| -> Vec<usize> {
            core::iter::once(t)
                .chain(absorbed[t].iter().copied())
                .collect()
        };

        let mut segments: Vec<Segment> = Vec::new();
        let mut pieces: Vec<Piece> = Vec::new();
        let mut station = 0.0;
        let mut start_stands = stands_at(0);
        for w in kept.windows(2) {
            let (j, next) = (w[0], w[1]);
            let (q0, q1) = (route[j].pose, route[next].pose);
            if is_tiny(&q0, &q1) {
                // q_next adds nothing (§5); the route poses merged into it stand where it is.
                match pieces.last_mut() {
                    Some(last) => {
                        last.stands.extend(absorbed[next].iter().copied());
                        last.asked = absorbed[next]
                            .iter()
                            .filter_map(|&r| route[r].speed)
                            .chain(last.asked)
                            .reduce(f64::min);
                    }
                    None => start_stands.extend(absorbed[next].iter().copied()),
                }
                continue;
            }
            let first_piece = pieces.len();
            let mut pose = q0;
            for (kind, signed, radius) in pair(j, &q0, &q1)? {
                if signed == 0.0 {
                    continue;
                }
                let seg = Segment {
                    start: pose,
                    kind,
                    length: signed.abs(),
                    direction: if signed < 0.0 { -1.0 } else { 1.0 },
                    radius,
                };
                pose = seg.end();
                let index = segments.len();
                segments.push(seg);
                if seg.length >= tiny {
                    let count = if kind == SegmentKind::Straight {
                        1.0
                    } else {
                        // At least one piece; the ratio is ≥ 0 and never NaN (max_angle > 0 is
                        // finite), +∞ where it overflows.
                        (seg.turn() / self.max_angle).ceil().max(1.0)
                    };
                    if count + pieces.len() as f64 > MAX_LEGS as f64 {
                        return Err(RouteError::TooManyLegs {
                            index: j,
                            limit: MAX_LEGS,
                            max_angle: self.max_angle,
                        });
                    }
                    let count = count as usize; // exact: an integer ≤ MAX_LEGS
                    for p in 0..count {
                        let s0 = seg.length * p as f64 / count as f64;
                        let s1 = if p + 1 == count {
                            seg.length
                        } else {
                            seg.length * (p + 1) as f64 / count as f64
                        };
                        pieces.push(Piece {
                            seg: index,
                            s0,
                            last: index,
                            s1,
                            len: s1 - s0,
                            end: seg.pose_at(s1),
                            route_end: None,
                            asked: None,
                            stands: Vec::new(),
                            station: station + s1,
                            cap: self.cap(&seg),
                            merged: false,
                        });
                    }
                }
                station += seg.length;
            }
            if let Some(last) = pieces[first_piece..].last_mut() {
                last.end = q1;
                last.route_end = Some(next);
                last.asked = asked_at(next);
                last.stands = stands_at(next);
                last.station = station;
            }
        }
        let Some(last) = pieces.last_mut() else {
            return Err(RouteError::NoMotion);
        };
        // The goal is q_m exactly, even when the last moves were below the segment threshold.
        last.end = route[m].pose;
        if last.route_end != Some(m) {
            last.stands.extend(stands_at(m));
        }
        last.route_end = Some(m);
        last.asked = asked_at(m);
        last.station = station;

        // Merge every piece shorter than ℓ_res into a neighbour driven the same way
        // (proofs/route.md §11): the waypoint between them goes, and with it the route poses it
        // stood for, which the end of the merged piece stands for instead. A merge is made only
        // where every heading along the merged piece is within π/2 of its end heading (or the
        // piece stays within one segment), so that its start lies behind its end.
        let dir = |p: &Piece| segments[p.seg].direction;
        let mut k = 0;
        while pieces.len() > 1 && k < pieces.len() {
            if pieces[k].len >= l_res {
                k += 1;
                continue;
            }
            let start = |i: usize| {
                if i == 0 {
                    route[0].pose
                } else {
                    pieces[i - 1].end
                }
            };
            // A waypoint may go only if every route pose it stands for is at it (none has moved
            // yet): so each route pose moves once, by less than ℓ_res.
            let removable = |p: &Piece| p.stands.iter().all(|&r| route[r].pose == p.end);
            let into_prev = k > 0
                && dir(&pieces[k - 1]) == dir(&pieces[k])
                && removable(&pieces[k - 1])
                && self.mergeable(&segments, &start(k - 1), &pieces[k - 1], &pieces[k]);
            let into_next = k + 1 < pieces.len()
                && dir(&pieces[k + 1]) == dir(&pieces[k])
                && removable(&pieces[k])
                && self.mergeable(&segments, &start(k), &pieces[k], &pieces[k + 1]);
            // Keep route poses where a choice is left: merging into the previous piece removes
            // the waypoint at this piece's start, merging into the next the one at its end.
            let prev = match (into_prev, into_next) {
                (false, false) => {
                    k += 1;
                    continue;
                }
                (true, false) => true,
                (false, true) => false,
                (true, true) => pieces[k - 1].stands.is_empty() || !pieces[k].stands.is_empty(),
            };
            // The removed waypoint's route poses go to the other end of this short piece.
            let (a, b) = if prev { (k - 1, k) } else { (k, k + 1) };
            let least = |x: Option<f64>, y: Option<f64>| match (x, y) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            };
            let moved = core::mem::take(&mut pieces[a].stands);
            let moved_asked = pieces[a].asked;
            if prev {
                pieces[k].stands.splice(0..0, moved);
                pieces[k].asked = least(moved_asked, pieces[k].asked);
            } else if k == 0 {
                start_stands.extend(moved); // p_1 is at rest whatever was asked
            } else {
                pieces[k - 1].stands.extend(moved);
                pieces[k - 1].asked = least(moved_asked, pieces[k - 1].asked);
            }
            let second = pieces.remove(b);
            let first = &mut pieces[a];
            *first = Piece {
                seg: first.seg,
                s0: first.s0,
                len: first.len + (second.station - second.len - first.station) + second.len,
                cap: first.cap.min(second.cap),
                merged: true,
                ..second
            };
            k = a;
        }

        let stops = |pieces: &[Piece]| -> Vec<bool> {
            let mut stop = vec![true];
            for k in 1..pieces.len() {
                let cusp = dir(&pieces[k - 1]) != dir(&pieces[k]);
                let asked = pieces[k - 1].asked == Some(0.0);
                stop.push(cusp || asked);
            }
            stop.push(true); // the goal
            stop
        };
        // Cut every slow leg in two (proofs/route.md §1, §7): a leg whose speed caps at both ends
        // are below half its own cap `own` gets a waypoint at its middle, at its own cap. This
        // covers every leg between two stops: no leg starts and ends at rest, so none needs a
        // stand-still (`PathError::RestToRest`) or the law of eq. (22), whose speed γ·b1·a the
        // planner does not bound, and the cubic of a long leg between two slow waypoints (after a
        // short leg, or at a route pose with a low speed) does not crawl the whole leg.
        let own = |p: &Piece| v_top.min(p.cap).min(p.len / t_leg);
        // The speed cap at the waypoint between the legs `a` and `b` where it is no stop: the caps
        // `own` of both legs and the speed asked there (proofs/route.md §7).
        let between =
            |a: &Piece, b: &Piece| own(a).min(own(b)).min(a.asked.unwrap_or(f64::INFINITY));
        let stop = stops(&pieces);
        let node = |k: usize| {
            if stop[k] {
                return 0.0;
            }
            between(&pieces[k - 1], &pieces[k])
        };
        let mut cut = Vec::with_capacity(pieces.len() + 4);
        for (k, p) in pieces.iter().enumerate() {
            if node(k).max(node(k + 1)) < 0.5 * own(p) {
                let (a, b) = self.split(&segments, p, Cut::Middle);
                cut.push(a);
                cut.push(b);
            } else {
                cut.push(p.clone());
            }
        }
        let mut pieces = cut;
        // The terminal leg: the last ℓ_T = min(ℓ/2, 2·v_c/γ) of the last piece, v_c its speed cap,
        // so that the terminal law is entered at |v_{n−1}| ≈ γ|d_{n−1}|/2, δ ≈ 1/2 and λ ≈ γ/2: it
        // then converges at a rate of order γ. Entered much slower than γ|d_{n−1}| it would creep,
        // λ = γc²/δ with c = |v_{n−1}|/(γ|d_{n−1}|) (proofs/route.md §7).
        // Under an acceleration limit v_c is also at most (1 − margin)·a/γ, the terminal cap of
        // proofs/route.md §12, so that the terminal leg is entered near γ|d_{n−1}|/2 still.
        let accel = self.a_max.is_some() || self.alpha_max.is_some();
        if let Some(last) = pieces.pop() {
            let mut v_c = v_top.min(last.cap);
            if accel {
                let a =
                    (1.0 - ACCEL_MARGIN) * self.accel_cap(segments[last.seg..=last.last].iter());
                v_c = v_c.min(a / self.gains.gamma());
            }
            let l_t = (0.5 * last.len).min(2.0 * v_c / self.gains.gamma());
            let (a, b) = self.split(&segments, &last, Cut::Last(l_t));
            pieces.push(a);
            pieces.push(b);
        }
        // Waypoints w_0 = q_0, w_{k+1} = the end of piece k; w_N is the goal.
        let gamma = self.gains.gamma();
        let fraction = self.leg_fraction();
        let assign = |pieces: &[Piece]| -> (Vec<Pose<f64>>, Vec<Waypoint<f64>>) {
            let stop = stops(pieces);
            let n = pieces.len();
            let mut poses = Vec::with_capacity(n + 1);
            poses.push(route[0].pose);
            poses.extend(pieces.iter().map(|p| p.end));
            let len = |k: usize| pieces[k].len;
            let mut waypoints = Vec::with_capacity(n);
            for k in 0..n {
                let x = error_frame(&poses[k], &poses[k + 1]).x_e;
                let mut eps = self.eps.min(fraction * len(k)).min(0.5 * x.abs());
                if k > 0 {
                    eps = eps.min(fraction * len(k - 1));
                }
                let v = if stop[k] {
                    0.0
                } else {
                    let mut speed = between(&pieces[k - 1], &pieces[k]);
                    if k + 1 == n {
                        // The terminal law starts at v_{n−1}·b1·a/d_{n−1}, and the switch onto it
                        // happens at |a| ≤ |d_{n−1}| + B·ε_{n−1} (proofs/route.md §7).
                        let d = circle::eval(&error_frame(&poses[k], &poses[n])).a.abs();
                        speed = (speed / (1.0 + B1_MAX * eps / d))
                            .min(TERMINAL_SPEED_FRACTION * gamma * d);
                    }
                    dir(&pieces[k]) * speed
                };
                let dwell = if v == 0.0 { self.dwell } else { 0.0 };
                waypoints.push(Waypoint::new(poses[k], v, eps).with_dwell(dwell));
            }
            (poses, waypoints)
        };
        let (_, waypoints) = assign(&pieces);
        // Brake before a waypoint that the leg into it cannot resolve from its start speed
        // (proofs/route.md §11): h·|v_{i−1}| > ε_i/2, ε_i set by a short leg out of p_i that no
        // neighbour could take. A leg at least 2ℓ_res long gets a waypoint ℓ_res before its end,
        // on the same piece of the curve, so that only the last ℓ_res is driven at the slow speed.
        let brake: Vec<bool> = (0..pieces.len())
            .map(|k| {
                k + 1 < pieces.len()
                    && waypoints[k].v.abs() > self.resolved_speed(waypoints[k + 1].eps)
                    && pieces[k].len >= 2.0 * l_res
            })
            .collect();
        let mut brakes = Vec::new();
        if brake.contains(&true) {
            let mut braked = Vec::with_capacity(pieces.len() + 4);
            for (k, p) in pieces.iter().enumerate() {
                if brake[k] {
                    let (a, b) = self.split(&segments, p, Cut::Last(l_res));
                    braked.push(a);
                    brakes.push(braked.len() + 1); // p_i, counted from 1, at the end of `a`
                    braked.push(b);
                } else {
                    braked.push(p.clone());
                }
            }
            pieces = braked;
        }
        let (poses, mut waypoints) = assign(&pieces);
        let n = pieces.len();
        // The resolution (proofs/route.md §11): every waypoint p_i after p_1 has
        // h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2 at the planner's rate 1/h, the check of a continuous
        // run (`sim::check_step`). The caps above give it wherever no piece shorter than ℓ_res
        // is left (one that no neighbour driven the same way could take); there the speeds are
        // lowered to it.
        let mut slowed = Vec::new();
        for k in 1..n {
            let cap = self.resolved_speed(waypoints[k].eps);
            for i in [k - 1, k] {
                if waypoints[i].v.abs() > cap {
                    waypoints[i].v = waypoints[i].v.signum() * cap;
                    slowed.push(i + 1);
                }
            }
        }
        // The acceleration caps (proofs/route.md §12): with a_k = (1 − margin)·min(a_max,
        // α_max·R) for leg k (R the least radius of its arcs) and ℓ_k the arc length its profile
        // covers (its planned length, or |d_k| where shorter), the terminal speed is at most
        // a_{n−1}/γ and every cubic leg has |v_{k+1}² − v_k²| ≤ a_k·ℓ_k/CUBIC_PEAK_ACCEL: a pass
        // forwards lowers each speed to what the leg before it can reach, a pass backwards to
        // what the leg after it can brake from. Speeds are only lowered, so every cap above holds.
        if accel {
            let keep = 1.0 - ACCEL_MARGIN;
            let a: Vec<f64> = pieces
                .iter()
                .map(|p| keep * self.accel_cap(segments[p.seg..=p.last].iter()))
                .collect();
            let reach: Vec<f64> = (0..n)
                .map(|k| {
                    let d = circle::eval(&error_frame(&poses[k], &poses[k + 1])).a.abs();
                    a[k] * pieces[k].len.min(d) / CUBIC_PEAK_ACCEL
                })
                .collect();
            let lower = |w: &mut Waypoint<f64>, cap: f64| {
                if w.v.abs() > cap {
                    w.v = w.v.signum() * cap;
                }
            };
            lower(&mut waypoints[n - 1], a[n - 1] / gamma);
            for k in 0..n - 1 {
                let cap = (waypoints[k].v * waypoints[k].v + reach[k]).sqrt();
                lower(&mut waypoints[k + 1], cap);
            }
            for k in (0..n - 1).rev() {
                let cap = (waypoints[k + 1].v * waypoints[k + 1].v + reach[k]).sqrt();
                lower(&mut waypoints[k], cap);
            }
        }
        slowed.sort_unstable();
        slowed.dedup();
        let skipped: Vec<usize> = absorbed.iter().flatten().copied().collect();
        let mut merges = Vec::new();
        let mut record = |stands: &[usize], waypoint: usize, at: &Pose<f64>| {
            for &r in stands {
                let q = route[r].pose;
                if !is_tiny(&q, at) {
                    merges.push(Merge {
                        index: r,
                        waypoint,
                        distance: (q.x - at.x).hypot(q.y - at.y),
                        heading: wrap_angle(q.theta - at.theta).abs(),
                        skipped: skipped.contains(&r),
                    });
                }
            }
        };
        record(&start_stands, 1, &route[0].pose);
        for (k, p) in pieces.iter().enumerate() {
            record(&p.stands, k + 2, &p.end);
        }
        merges.sort_by_key(|g| g.index);
        let merged_legs = pieces
            .iter()
            .enumerate()
            .filter(|(_, p)| p.merged)
            .map(|(k, _)| k + 2)
            .collect();
        let mut stations = Vec::with_capacity(n + 1);
        stations.push(0.0);
        stations.extend(pieces.iter().map(|p| p.station));
        let cusps = pieces
            .windows(2)
            .filter(|w| dir(&w[0]) != dir(&w[1]))
            .count();
        let route = Route {
            cusps,
            waypoints,
            goal: poses[n],
            gains: self.gains,
            segments,
            stations,
            length: station,
            merges,
            merged_legs,
            slowed,
            brakes,
            rate: self.rate,
            resolution: l_res,
        };
        route.path()?;
        Ok(route)
    }

    /// Whether `a` and the following `b`, driven the same way, may become one leg from `from` (the
    /// waypoint at `a`'s start) to `b`'s end: the merged piece turns by at most (Δ_max + π)/2 in
    /// all, and `from` lies behind that end (x < 0 in its frame when driven forwards, > 0
    /// reversing), as `Path::new` requires.
    fn mergeable(&self, segments: &[Segment], from: &Pose<f64>, a: &Piece, b: &Piece) -> bool {
        let turn: f64 = (a.seg..=b.last)
            .map(|i| {
                let seg = &segments[i];
                let s0 = if i == a.seg { a.s0 } else { 0.0 };
                let s1 = if i == b.last { b.s1 } else { seg.length };
                (s1 - s0).max(0.0) * seg.curvature().abs()
            })
            .sum();
        let x = error_frame(from, &b.end).x_e;
        turn <= 0.5 * (self.max_angle + core::f64::consts::PI)
            && x * segments[b.last].direction < 0.0
    }

    /// Splits `p` in two: at its middle, or `Cut::Last(l)` with the second part the last `l` of it.
    fn split(&self, segments: &[Segment], p: &Piece, cut: Cut) -> (Piece, Piece) {
        let (seg, s, first_len, station) = if p.seg == p.last {
            // One segment: the cut in the segment's own arc length (as before merges existed).
            let s = match cut {
                Cut::Middle => 0.5 * (p.s0 + p.s1),
                Cut::Last(l) => p.s1 - l,
            };
            let station = match cut {
                Cut::Middle => p.station - (p.s1 - s),
                Cut::Last(l) => p.station - l,
            };
            (p.seg, s, s - p.s0, station)
        } else {
            let at = match cut {
                Cut::Middle => 0.5 * p.len,
                Cut::Last(l) => p.len - l,
            };
            let (mut seg, mut s) = (p.seg, p.s0 + at);
            while seg < p.last && s > segments[seg].length {
                s -= segments[seg].length;
                seg += 1;
            }
            if seg == p.last {
                s = s.min(p.s1);
            }
            (seg, s, at, p.station - (p.len - at))
        };
        let first = Piece {
            last: seg,
            s1: s,
            len: first_len,
            end: segments[seg].pose_at(s),
            route_end: None,
            asked: None,
            stands: Vec::new(),
            station,
            ..p.clone()
        };
        let second = Piece {
            seg,
            s0: s,
            len: if p.seg == p.last {
                p.s1 - s
            } else {
                p.len - first_len
            },
            ..p.clone()
        };
        (first, second)
    }
}
