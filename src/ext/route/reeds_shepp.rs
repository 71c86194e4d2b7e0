//! Shortest Reeds–Shepp paths for a cart of unit turning radius that may drive forwards and
//! backwards (J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both forwards and
//! backwards", *Pacific Journal of Mathematics* 145(2), 1990).
//!
//! Every shortest path is one of the paper's 48 words in the families CSC, CCC, CCCC, CCSC and
//! CCSCC (C an arc of radius 1, S a line), each family solved in closed form for the goal
//! (x, y, φ) in the start's frame (formulas 8.1–8.11 of the paper, with the two corrections that
//! later implementations make to 8.3/8.4 and 8.11), and mapped onto its time-flipped (x → −x,
//! φ → −φ), reflected (y → −y, φ → −φ) and backwards (the goal and start exchanged) variants.
//! A segment's signed length is its arc length with the sign of the motion: > 0 forwards.
//! Checked against the published `reeds_shepp` crate and by integration (proofs/route.md §4).

use super::SegmentKind;
use core::f64::consts::{FRAC_PI_2, PI};

/// Solutions whose segments are negative by at most this much are accepted as zero-length: the
/// round-off of the closed forms near the boundary of a family's domain (10 ulp of 1).
const ZERO: f64 = 10.0 * f64::EPSILON;

/// A Reeds–Shepp word: up to five segments with signed lengths in units of the turning radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Word {
    /// The segment kinds, the first `len` of them used.
    pub kinds: [SegmentKind; 5],
    /// The signed lengths: arc angle \[rad\] or line length, > 0 driving forwards.
    pub lengths: [f64; 5],
    /// The number of segments, 1 (a line) or 3 to 5.
    pub len: usize,
}

impl Word {
    /// The total length Σ|lengths| in units of the turning radius.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.lengths[..self.len].iter().map(|t| t.abs()).sum()
    }

    fn new(kinds: &[SegmentKind], lengths: &[f64]) -> Self {
        let mut w = Self {
            kinds: [SegmentKind::Straight; 5],
            lengths: [0.0; 5],
            len: kinds.len(),
        };
        w.kinds[..kinds.len()].copy_from_slice(kinds);
        w.lengths[..lengths.len()].copy_from_slice(lengths);
        w
    }
}

use SegmentKind::{Left as L, Right as R, Straight as S};

/// The word types, in the order of the classical table: index 0–1 CCC, 2–3 CCCC, 4–11 CCSC,
/// 12–15 CSC, 16–17 CCSCC.
const TYPES: [&[SegmentKind]; 18] = [
    &[L, R, L],
    &[R, L, R],
    &[L, R, L, R],
    &[R, L, R, L],
    &[L, R, S, L],
    &[R, L, S, R],
    &[L, S, R, L],
    &[R, S, L, R],
    &[L, R, S, R],
    &[R, L, S, L],
    &[R, S, R, L],
    &[L, S, L, R],
    &[L, S, R],
    &[R, S, L],
    &[L, S, L],
    &[R, S, R],
    &[L, R, S, L, R],
    &[R, L, S, R, L],
];

/// The angle wrapped to [−π, π].
fn mod2pi(x: f64) -> f64 {
    let v = x % (2.0 * PI);
    if v < -PI {
        v + 2.0 * PI
    } else if v > PI {
        v - 2.0 * PI
    } else {
        v
    }
}

fn polar(x: f64, y: f64) -> (f64, f64) {
    (x.hypot(y), y.atan2(x))
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 {
        mod2pi(t1 + PI)
    } else {
        mod2pi(t1)
    };
    (tau, mod2pi(tau - u + v - phi))
}

/// L⁺S⁺L⁺, formula 8.1.
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t >= -ZERO {
        let v = mod2pi(phi - t);
        if v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺S⁺R⁺, formula 8.2.
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 >= 4.0 {
        let u = (u1 - 4.0).sqrt();
        let theta = 2.0_f64.atan2(u);
        let t = mod2pi(t1 + theta);
        let v = mod2pi(t - phi);
        if t >= -ZERO && v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺R⁻L, formulas 8.3/8.4 (corrected).
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 <= 4.0 {
        let u = -2.0 * (0.25 * u1).asin();
        let t = mod2pi(theta + 0.5 * u + PI);
        let v = mod2pi(phi - t + u);
        if t >= -ZERO && u <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺R⁺L⁻R⁻, formula 8.7.
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let rho = 0.25 * (2.0 + xi.hypot(eta));
    if rho <= 1.0 {
        let u = rho.acos();
        let (t, v) = tau_omega(u, -u, xi, eta, phi);
        if t >= -ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺R⁻L⁻R⁺, formula 8.8.
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (0.0..=1.0).contains(&rho) {
        let u = -rho.acos();
        if u >= -FRAC_PI_2 {
            let (t, v) = tau_omega(u, u, xi, eta, phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

/// L⁺R⁻(π/2)S⁻L⁻, formula 8.9.
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho >= 2.0 {
        let r = (rho * rho - 4.0).sqrt();
        let u = 2.0 - r;
        let t = mod2pi(theta + r.atan2(-2.0));
        let v = mod2pi(phi - FRAC_PI_2 - t);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺R⁻(π/2)S⁻R⁻, formula 8.10.
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let (rho, theta) = polar(-eta, xi);
    if rho >= 2.0 {
        let t = theta;
        let u = 2.0 - rho;
        let v = mod2pi(t + FRAC_PI_2 - phi);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

/// L⁺R⁻(π/2)S⁻L⁻(π/2)R⁺, formula 8.11 (corrected).
fn lp_rm_s_lm_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let (rho, _) = polar(xi, eta);
    if rho >= 2.0 {
        let u = 4.0 - (rho * rho - 4.0).sqrt();
        if u <= ZERO {
            let t = mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
            let v = mod2pi(t - phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

/// A candidate word is accepted only when driving it ends within this distance of the goal, per
/// unit of 1 + |x| + |y| (and within this angle of φ): the closed forms are exact, so a miss is
/// a solution outside its family's domain, not round-off (≈ 1e-15 here).
const LANDING: f64 = 1e-9;

/// A goal counts as on the start's line when |y| ≤ this·(1 + |x|) and |φ| ≤ this: the round-off of
/// the transformation into the start's frame (a few ulps of the coordinates, per unit of the
/// radius).
const STRAIGHT: f64 = 64.0 * f64::EPSILON;

/// The end pose (x, y, θ) of the word's segments driven from the origin at heading 0.
#[must_use]
pub fn endpoint(word: &Word) -> (f64, f64, f64) {
    let (mut x, mut y, mut th) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (kind, &t) in word.kinds[..word.len].iter().zip(&word.lengths) {
        match kind {
            L => {
                x += (th + t).sin() - th.sin();
                y += th.cos() - (th + t).cos();
                th += t;
            }
            R => {
                x += th.sin() - (th - t).sin();
                y += (th - t).cos() - th.cos();
                th -= t;
            }
            S => {
                x += t * th.cos();
                y += t * th.sin();
            }
        }
    }
    (x, y, th)
}

/// The shortest word found so far that reaches the goal.
struct Best {
    goal: (f64, f64, f64),
    word: Option<Word>,
}

impl Best {
    fn offer(&mut self, ty: usize, lengths: &[f64]) {
        self.offer_word(Word::new(TYPES[ty], lengths));
    }

    fn offer_word(&mut self, w: Word) {
        if self.word.is_some_and(|b| w.length() >= b.length()) {
            return;
        }
        let (x, y, th) = endpoint(&w);
        let (gx, gy, gphi) = self.goal;
        let scale = 1.0 + gx.abs() + gy.abs();
        if (x - gx).hypot(y - gy) <= LANDING * scale && mod2pi(th - gphi).abs() <= LANDING * scale {
            self.word = Some(w);
        }
    }
}

type Formula = fn(f64, f64, f64) -> Option<(f64, f64, f64)>;

/// The base goal and its time-flipped, reflected and time-flipped reflected images, with the type
/// offset (0: the base type, 1: its reflection) and the sign of the lengths.
fn variants(x: f64, y: f64, phi: f64) -> [(f64, f64, f64, usize, f64); 4] {
    [
        (x, y, phi, 0, 1.0),
        (-x, y, -phi, 0, -1.0),
        (x, -y, -phi, 1, 1.0),
        (-x, -y, phi, 1, -1.0),
    ]
}

fn csc(x: f64, y: f64, phi: f64, best: &mut Best) {
    for (f, ty) in [(lp_sp_lp as Formula, 14), (lp_sp_rp, 12)] {
        for (x, y, phi, r, s) in variants(x, y, phi) {
            if let Some((t, u, v)) = f(x, y, phi) {
                best.offer(ty + r, &[s * t, s * u, s * v]);
            }
        }
    }
}

fn ccc(x: f64, y: f64, phi: f64, best: &mut Best) {
    for (x, y, phi, r, s) in variants(x, y, phi) {
        if let Some((t, u, v)) = lp_rm_l(x, y, phi) {
            best.offer(r, &[s * t, s * u, s * v]);
        }
    }
    // Backwards: the same words driven from the goal to the start.
    let (xb, yb) = (x * phi.cos() + y * phi.sin(), x * phi.sin() - y * phi.cos());
    for (x, y, phi, r, s) in variants(xb, yb, phi) {
        if let Some((t, u, v)) = lp_rm_l(x, y, phi) {
            best.offer(r, &[s * v, s * u, s * t]);
        }
    }
}

fn cccc(x: f64, y: f64, phi: f64, best: &mut Best) {
    for (x, y, phi, r, s) in variants(x, y, phi) {
        if let Some((t, u, v)) = lp_rup_lum_rm(x, y, phi) {
            best.offer(2 + r, &[s * t, s * u, -s * u, s * v]);
        }
    }
    for (x, y, phi, r, s) in variants(x, y, phi) {
        if let Some((t, u, v)) = lp_rum_lum_rp(x, y, phi) {
            best.offer(2 + r, &[s * t, s * u, s * u, s * v]);
        }
    }
}

fn ccsc(x: f64, y: f64, phi: f64, best: &mut Best) {
    let h = FRAC_PI_2;
    for (f, ty) in [(lp_rm_sm_lm as Formula, 4), (lp_rm_sm_rm, 8)] {
        for (x, y, phi, r, s) in variants(x, y, phi) {
            if let Some((t, u, v)) = f(x, y, phi) {
                best.offer(ty + r, &[s * t, -s * h, s * u, s * v]);
            }
        }
    }
    let (xb, yb) = (x * phi.cos() + y * phi.sin(), x * phi.sin() - y * phi.cos());
    for (f, ty) in [(lp_rm_sm_lm as Formula, 6), (lp_rm_sm_rm, 10)] {
        for (x, y, phi, r, s) in variants(xb, yb, phi) {
            if let Some((t, u, v)) = f(x, y, phi) {
                best.offer(ty + r, &[s * v, s * u, -s * h, s * t]);
            }
        }
    }
}

fn ccscc(x: f64, y: f64, phi: f64, best: &mut Best) {
    let h = FRAC_PI_2;
    for (x, y, phi, r, s) in variants(x, y, phi) {
        if let Some((t, u, v)) = lp_rm_s_lm_rp(x, y, phi) {
            best.offer(16 + r, &[s * t, -s * h, s * u, -s * h, s * v]);
        }
    }
}

/// The shortest Reeds–Shepp word from the origin, heading 0, to the pose (x, y, φ), in units of
/// the turning radius; `None` only for non-finite input.
///
/// ```
/// use sordalen::route::reeds_shepp;
/// // Straight back by 2: a single reversed line (the other segments have zero length).
/// let w = reeds_shepp::shortest(-2.0, 0.0, 0.0).unwrap();
/// assert!((w.length() - 2.0).abs() < 1e-12);
/// ```
#[must_use]
pub fn shortest(x: f64, y: f64, phi: f64) -> Option<Word> {
    if !(x.is_finite() && y.is_finite() && phi.is_finite()) {
        return None;
    }
    let mut best = Best {
        goal: (x, y, phi),
        word: None,
    };
    csc(x, y, phi, &mut best);
    ccc(x, y, phi, &mut best);
    cccc(x, y, phi, &mut best);
    ccsc(x, y, phi, &mut best);
    ccscc(x, y, phi, &mut best);
    // The line itself, for a goal on the start's line up to round-off: the families above find
    // it only when the round-off of y leaves their first arc's length ≥ −ZERO, which it need not
    // for a goal ahead by a millionth of the radius.
    if y.abs() <= STRAIGHT * (1.0 + x.abs()) && mod2pi(phi).abs() <= STRAIGHT {
        best.offer_word(Word {
            kinds: [S; 5],
            lengths: [x, 0.0, 0.0, 0.0, 0.0],
            len: 1,
        });
    }
    best.word
}
