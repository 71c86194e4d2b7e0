//! Independent high-precision oracle for the path-following law.
//!
//! Every quantity is computed from the *literal* formulas of the paper (with the
//! corrected eq. (12) for `b1`) in multiple-precision binary floating point
//! ([`astro_float`]), taking the `f64` inputs as exact binary numbers, and only the
//! final value is rounded (to nearest, ties to even) back to `f64`. Nothing here
//! shares code or algebraic rearrangements with `src/`: the literal `β = y/x` forms
//! cancel catastrophically for small `|β|`, and that is deliberately left in place
//! and paid for with working precision instead.
//!
//! Definitions (inputs `(x, y, th) = (x_e, y_e, θ_e)`, `β = y/x`):
//!
//! * `θ_d = 2·atan(y/x)` for `x ≠ 0`; `π` for `x = 0, y ≠ 0`; `0` at the origin.
//! * `a = (x²+y²)/y · atan(y/x)`; `a = x` for `y = 0`; `a = (π/2)|y|` for `x = 0`
//!   (the `x → 0+` limit); `0` at the origin.
//! * `α = wrap(th − θ_d)` into `(−π, π]` (`wrap(th)` at the origin).
//! * `b1 = cos th·(θ_d/β − 1) + sin th·(θ_d/2·(1 − 1/β²) + 1/β)` (corrected eq. (12));
//!   `cos th` for `y = 0` (and, by convention, at the origin);
//!   `−cos th + (π/2)·sign(y)·sin th` for `x = 0, y ≠ 0` (the `x → 0+` limit).
//! * `b2 = cos th·2β/((1+β²)x) − sin th·2/((1+β²)x)` (eq. (13));
//!   `−2 sin th/x` for `y = 0`; `2 cos th/y` for `x = 0`; `0` at the origin.
//!
//! Both cuts are followed literally: `θ_d = 2·atan(y/x)` jumps across `x = 0`
//! (for `y > 0`, `θ_d → −π` as `x → 0−`, reported as `−fl(π)`, but `θ_d = π` at
//! `x = 0`), and `α` takes the side of its `±π` cut that the exact value is on, even
//! when that value is within `1e-300` of the cut (see `Ctx::wrap_diff`).
//! Subnormal results are rounded correctly too (so their relative error is up to
//! `2^-1074/|value|`, not `2^-53`).
//!
//! Signed zeros: every exactly-zero result is reported as `+0.0`.
#![allow(dead_code)]

use astro_float::{BigFloat, Consts, RoundingMode, Sign};
use std::cell::RefCell;

/// Rounding used for every intermediate operation: to nearest, ties to even.
const RM: RoundingMode = RoundingMode::ToEven;

/// Base working precision in bits, before the cancellation guard is added.
///
/// Every result keeps at least `BASE_PREC - 8` correct bits after the worst
/// cancellation inside a formula (the guard below pays for the `β` cancellation).
/// 256 bits is far more than the 53 needed for a correctly rounded `f64` and also
/// absorbs: the loss of `log2|th| ≤ 24` bits in `th − θ_d` before wrapping (for
/// `|th| ≤ 1e7`), and arbitrary cancellation between the `cos th` and `sin th`
/// terms of `b1`/`b2` down to `2^-200` of their scale.
const BASE_PREC: usize = 256;

/// Safety margin in bits on top of `BASE_PREC + guard`. It covers: the constant
/// factor in the error bound of the literal forms (≤ 2^3, see [`precision_for`]),
/// the libraries' final rounding being within a few ulps rather than ½ ulp,
/// the ±1 slack in estimating the exponent of `β` from those of `x` and `y`, and
/// the `m = (θ_d − sin θ_d)/(1 − cos θ_d)` cancellation (≤ 2^1·β^-2 relative).
const MARGIN: usize = 64;

thread_local! {
    /// Constants cache (π etc.); `Consts` is neither `Sync` nor cheap to refill,
    /// so each test thread keeps its own.
    static CONSTS: RefCell<Consts> =
        RefCell::new(Consts::new().expect("oracle: astro-float failed to create its constants cache"));
}

/// Exact (correctly rounded) values of the law's quantities at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact {
    /// `θ_d`, in `(−π, π]`.
    pub theta_d: f64,
    /// `a`, the signed arc length to the origin; it has the sign of `x`.
    pub a: f64,
    /// `α = wrap(th − θ_d)`, in `(−π, π]`.
    pub alpha: f64,
    /// `b1` (corrected eq. (12)).
    pub b1: f64,
    /// `b2` (eq. (13)).
    pub b2: f64,
    /// scale of b1's terms:
    /// `|cos th|·(|cos θ_d| + |m sin θ_d|) + |sin th|·(|sin θ_d| + |m cos θ_d|)`,
    /// `m = (θ_d − sin θ_d)/(1 − cos θ_d)` (`m = 0` at `θ_d = 0`, `π/2` at `θ_d = π`).
    pub b1_scale: f64,
    /// scale of b2's terms: `(2/ρ²)·(|y cos th| + |x sin th|)`, `0` at the origin.
    pub b2_scale: f64,
    /// scale of alpha's terms: `|wrap(th)| + |θ_d|`.
    pub alpha_scale: f64,
    /// `ρ = sqrt(x² + y²)`.
    pub rho: f64,
}

/// The oracle: every field of [`Exact`] at `(x, y, th)`, each computed in high
/// precision and rounded to nearest `f64`.
///
/// # Panics
/// If an input is not finite, or (never observed) if the multiple-precision
/// library reports an error.
pub fn exact(x: f64, y: f64, th: f64) -> Exact {
    let h = with_ctx(precision_for(x, y), |c| c.eval(x, y, th));
    Exact {
        theta_d: to_f64(&h.theta_d),
        a: to_f64(&h.a),
        alpha: to_f64(&h.alpha),
        b1: to_f64(&h.b1),
        b2: to_f64(&h.b2),
        b1_scale: to_f64(&h.b1_scale),
        b2_scale: to_f64(&h.b2_scale),
        alpha_scale: to_f64(&h.alpha_scale),
        rho: to_f64(&h.rho),
    }
}

/// `th` wrapped into `(−π, π]`, reducing by the true `2π` (not `fl(2π)`) in high
/// precision, then rounded to nearest `f64`.
///
/// # Panics
/// If `th` is not finite.
pub fn wrap_exact(th: f64) -> f64 {
    with_ctx(BASE_PREC + MARGIN, |c| {
        let t = big(th);
        to_f64(&c.wrap_diff(&t, |c| c.zero()))
    })
}

/// Working precision (bits, a multiple of 64) for the point `(x, y)`.
///
/// Cancellation: for small `|β|` the literal `θ_d/2·(1 − 1/β²) + 1/β` adds two terms
/// of size `1/|β|` to get `≈ 4β/3`. Each operation at precision `p` has relative error
/// `≤ u = 2^-p`; the two big terms carry at most about `7u/|β|` absolute error between
/// them (atan, square, reciprocal, subtraction, product and the `1/β` term), so the
/// relative error of the result is `≲ 7u/(|β|·4|β|/3) < 2^3·u/β²`. The same bound
/// (`≈ 1.5u/β²`) holds for `θ_d − sin θ_d ≈ θ_d³/6` and `1 − cos θ_d ≈ θ_d²/2` in
/// `m`. With `|y| ∈ [2^(ey−1), 2^ey)` and `|x| ∈ [2^(ex−1), 2^ex)`,
/// `1/β² < 2^(2k)` where `k = max(0, ex − ey + 1)`. Hence
/// `p = BASE_PREC + MARGIN + 2k` (rounded up to a multiple of 64) leaves at least
/// `BASE_PREC + MARGIN − 3` correct bits. Large `|β|` needs no guard: there every
/// term of every formula is of the size of its result (`θ_d/β − 1 ≈ −1`,
/// `θ_d/2 ≈ ±π/2`, `1 − cos θ_d ≈ 2`). For `|β| ~ 1e-315` this gives `p ≈ 2500`.
fn precision_for(x: f64, y: f64) -> usize {
    assert!(
        x.is_finite() && y.is_finite(),
        "oracle: inputs must be finite, got x = {x:e}, y = {y:e}"
    );
    let guard = if x == 0.0 || y == 0.0 {
        0
    } else {
        let k = (exp2_of(x) - exp2_of(y) + 1).max(0) as usize;
        2 * k
    };
    (BASE_PREC + MARGIN + guard).div_ceil(64) * 64
}

/// The `e` with `|f| ∈ [2^(e−1), 2^e)`, for finite non-zero `f` (subnormals included).
fn exp2_of(f: f64) -> i64 {
    debug_assert!(f != 0.0 && f.is_finite());
    let bits = f.abs().to_bits();
    let biased = (bits >> 52) as i64;
    if biased == 0 {
        // Subnormal: f = frac·2^-1074 with frac < 2^52.
        let frac = bits & ((1u64 << 52) - 1);
        (64 - frac.leading_zeros() as i64) - 1074
    } else {
        biased - 1022
    }
}

/// The exact value of a finite `f64` as a `BigFloat` (64-bit mantissa).
///
/// Built by hand from the bit pattern: `f = M·2^E` with integer `M < 2^53`.
/// Not `BigFloat::from_f64`: in astro-float-num 0.3.7 it returns half the value for
/// subnormal `f64`s (e.g. `1e-309` comes out as `5e-310`); for normal numbers the two
/// agree (checked in `f64_conversion_is_exact_and_correctly_rounded`).
fn big(f: f64) -> BigFloat {
    assert!(f.is_finite(), "oracle: inputs must be finite, got {f:e}");
    if f == 0.0 {
        return BigFloat::from_u8(0, 64);
    }
    let bits = f.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let frac = bits & ((1u64 << 52) - 1);
    let (mant, e2) = if biased == 0 {
        (frac, -1074)
    } else {
        (frac | (1u64 << 52), biased - 1075)
    };
    let mut b = BigFloat::from_u64(mant, 64);
    let e = b
        .exponent()
        .expect("oracle: from_u64 gave a non-finite value");
    b.set_exponent(e + e2);
    if f < 0.0 {
        b.inv_sign();
    }
    b
}

/// Round a finite `BigFloat` to the nearest `f64` (ties to even), with correct
/// overflow to ±∞ and gradual underflow into subnormals. Zero maps to `+0.0`.
fn to_f64(b: &BigFloat) -> f64 {
    assert!(
        !b.is_nan() && !b.is_inf(),
        "oracle: non-finite intermediate result ({:?})",
        b.err()
    );
    if b.is_zero() {
        return 0.0;
    }
    let (words, _n, sign, e, _inexact) = b
        .as_raw_parts()
        .expect("oracle: as_raw_parts on a finite value");
    // Value = 0.[words, most significant last] · 2^e, i.e. |b| ∈ [2^(e−1), 2^e).
    let top = *words.last().expect("oracle: empty mantissa");
    assert!(
        top >> 63 == 1,
        "oracle: unexpected astro-float subnormal (exponent {e})"
    );
    let sticky = words[..words.len() - 1].iter().any(|&w| w != 0);
    let e = e as i64;
    let neg = sign == Sign::Neg;
    let signed = |v: f64| if neg { -v } else { v };
    if e > 1024 {
        return signed(f64::INFINITY);
    }
    if e < -1074 {
        // |b| < 2^-1075: below half the smallest subnormal.
        return 0.0;
    }
    // ulp exponent of the target: 53 significant bits, but not below 2^-1074.
    let u = (e - 53).max(-1074);
    // |b| = top·2^(e−64) + (lower words); keep the bits of top above 2^u.
    let s = (u - e + 64) as u32; // 11 for normal results, up to 64 for subnormal ones
    debug_assert!((11..=64).contains(&s));
    let top = top as u128;
    let mut q = top >> s;
    let rem = top & ((1u128 << s) - 1);
    let half = 1u128 << (s - 1);
    if rem > half || (rem == half && (sticky || q & 1 == 1)) {
        q += 1;
    }
    // q ≤ 2^53, so `q as f64` is exact; scale by 2^u in two exact steps.
    let pow2 = |k: i64| f64::from_bits(((k + 1023) as u64) << 52);
    let mut r = q as f64;
    let mut u = u;
    if u < -1000 {
        r *= pow2(-1000);
        u += 1000;
    }
    signed(r * pow2(u))
}

/// Panic with a clear message if a multiple-precision result is NaN or infinite.
fn ok(v: BigFloat, what: &str) -> BigFloat {
    assert!(
        !v.is_nan() && !v.is_inf(),
        "oracle: astro-float failed computing {what}: {:?}",
        v.err()
    );
    v
}

/// Run `f` with a working context at precision `p` and this thread's constants.
fn with_ctx<R>(p: usize, f: impl FnOnce(&mut Ctx<'_>) -> R) -> R {
    CONSTS.with(|cc| {
        let mut cc = cc.borrow_mut();
        let mut c = Ctx { p, cc: &mut cc };
        f(&mut c)
    })
}

/// All quantities in high precision (before the final rounding).
struct Hp {
    p: usize,
    theta_d: BigFloat,
    a: BigFloat,
    alpha: BigFloat,
    /// `b1` from the literal β form (corrected eq. (12)).
    b1: BigFloat,
    /// `b1` from the identity form `cos th·(cos θ_d + m sin θ_d) + sin th·(sin θ_d − m cos θ_d)`.
    b1_id: BigFloat,
    /// The two bracketed factors of the literal β form: `θ_d/β − 1`, `θ_d/2·(1 − 1/β²) + 1/β`.
    t1: BigFloat,
    t2: BigFloat,
    /// The same factors from the identity form: `cos θ_d + m sin θ_d`, `sin θ_d − m cos θ_d`.
    t1_id: BigFloat,
    t2_id: BigFloat,
    b2: BigFloat,
    b1_scale: BigFloat,
    b2_scale: BigFloat,
    alpha_scale: BigFloat,
    rho: BigFloat,
}

/// Arithmetic at a fixed working precision, with error checks.
struct Ctx<'a> {
    p: usize,
    cc: &'a mut Consts,
}

impl Ctx<'_> {
    fn add(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        ok(a.add(b, self.p, RM), "add")
    }
    fn sub(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        ok(a.sub(b, self.p, RM), "sub")
    }
    fn mul(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        ok(a.mul(b, self.p, RM), "mul")
    }
    fn div(&self, a: &BigFloat, b: &BigFloat) -> BigFloat {
        assert!(!b.is_zero(), "oracle: division by zero");
        ok(a.div(b, self.p, RM), "div")
    }
    fn sqrt(&self, a: &BigFloat) -> BigFloat {
        ok(a.sqrt(self.p, RM), "sqrt")
    }
    fn atan(&mut self, a: &BigFloat) -> BigFloat {
        ok(a.atan(self.p, RM, self.cc), "atan")
    }
    fn sin(&mut self, a: &BigFloat) -> BigFloat {
        ok(a.sin(self.p, RM, self.cc), "sin")
    }
    fn cos(&mut self, a: &BigFloat) -> BigFloat {
        ok(a.cos(self.p, RM, self.cc), "cos")
    }
    fn abs(&self, a: &BigFloat) -> BigFloat {
        ok(a.abs(), "abs")
    }
    fn int(&self, n: u8) -> BigFloat {
        BigFloat::from_u8(n, 64)
    }
    /// π at precision `p`.
    fn pi(&mut self, p: usize) -> BigFloat {
        ok(self.cc.pi(p, RM), "pi")
    }
    fn zero(&self) -> BigFloat {
        self.int(0)
    }

    /// `v` wrapped into `(−π, π]`, by the true `2π`: the reduction runs at a
    /// precision that grows with `|v|` so that `v − 2πk` keeps `self.p` bits.
    /// Returns the result and the value of π it was wrapped against.
    fn wrap(&mut self, v: &BigFloat) -> (BigFloat, BigFloat) {
        let ev = v.exponent().expect("oracle: wrap of a non-finite value") as i64;
        let pr = (self.p as i64 + ev.max(0) + 64) as usize;
        let pi = self.pi(pr);
        let two_pi = ok(pi.mul(&self.int(2), pr, RM), "2π");
        // k = ceil((v − π)/(2π)) gives v − 2πk ∈ (−π, π]; the quotient only has to be
        // approximately right, the fix-ups below settle the boundaries exactly.
        let q = ok(
            ok(v.sub(&pi, pr, RM), "wrap").div(&two_pi, self.p.max(64), RM),
            "wrap quotient",
        );
        let k = ok(q.ceil(), "ceil");
        let pk = pr + k.exponent().unwrap_or(0).max(0) as usize + 64;
        let mut r = ok(v.sub(&ok(k.mul(&two_pi, pk, RM), "2πk"), pr, RM), "wrap");
        let neg_pi = pi.neg();
        while r.cmp(&pi).expect("oracle: NaN in wrap") > 0 {
            r = ok(r.sub(&two_pi, pr, RM), "wrap");
        }
        while r.cmp(&neg_pi).expect("oracle: NaN in wrap") <= 0 {
            r = ok(r.add(&two_pi, pr, RM), "wrap");
        }
        (r, pi)
    }

    /// `wrap(th − θ)` with the side of the `±π` cut decided correctly, where
    /// `theta_at(c)` computes `θ` at the precision `c.p`.
    ///
    /// At precision `q`, `th − θ` is known to about `2^(e − q + 4)` (`e` = exponent of
    /// `max(|th|, 4)`). When the result lies closer than that to `±π`, the side is
    /// unknown and `q` is doubled (Ziv's strategy). This matters e.g. for `x = 0` and
    /// `th = 1e-300` (`α = −π + 1e-300`, which rounds to `−fl(π)`, whereas
    /// `th = −1e-300` gives `fl(π)`), or for `|β| ~ 1e315` with `th ≈ 0`. The loop ends
    /// for every input but `th − θ ≡ π` exactly, which for `f64` inputs happens only at
    /// `x = 0, y ≠ 0, th = 0` (`β` rational and `tan` of a non-zero rational irrational,
    /// Lambert); the caller handles that case.
    fn wrap_diff(
        &mut self,
        th: &BigFloat,
        theta_at: impl Fn(&mut Ctx<'_>) -> BigFloat,
    ) -> BigFloat {
        self.wrap_diff_from(th, None, theta_at)
    }

    /// [`Ctx::wrap_diff`], with `θ` at precision `self.p` already known (saves
    /// recomputing it in the common case where the first attempt decides).
    fn wrap_diff_from(
        &mut self,
        th: &BigFloat,
        theta_p: Option<&BigFloat>,
        theta_at: impl Fn(&mut Ctx<'_>) -> BigFloat,
    ) -> BigFloat {
        let e = if th.is_zero() {
            2
        } else {
            (th.exponent().expect("oracle: non-finite th") as i64).max(2)
        };
        let self_p = self.p;
        let mut q = self_p;
        loop {
            let mut c = Ctx {
                p: q,
                cc: &mut *self.cc,
            };
            let theta = match theta_p {
                Some(t) if q == self_p => t.clone(),
                _ => theta_at(&mut c),
            };
            let v = ok(th.sub(&theta, q + e as usize + 64, RM), "th − θ");
            let (r, pi) = c.wrap(&v);
            let d = ok(pi.sub(&r.abs(), q + 64, RM), "distance to the cut");
            let certain = !d.is_zero()
                && d.exponent().expect("oracle: non-finite distance") as i64 > e - q as i64 + 8;
            if certain {
                return r;
            }
            q *= 2;
            assert!(
                q <= 1 << 17,
                "oracle: cannot decide the side of the ±π cut for wrap(th − θ), th = {}",
                to_f64(th)
            );
        }
    }

    /// Identity form of `b1` and its scale, given `θ_d` and its sine/cosine:
    /// returns `(t1_id, t2_id, m)`.
    fn identity_terms(
        &mut self,
        theta: &BigFloat,
        sd: &BigFloat,
        cd: &BigFloat,
    ) -> (BigFloat, BigFloat, BigFloat) {
        let m = if theta.is_zero() {
            self.zero()
        } else {
            let num = self.sub(theta, sd);
            let den = self.sub(&self.int(1), cd);
            self.div(&num, &den)
        };
        let t1 = self.add(cd, &self.mul(&m, sd));
        let t2 = self.sub(sd, &self.mul(&m, cd));
        (t1, t2, m)
    }

    fn eval(&mut self, x: f64, y: f64, th: f64) -> Hp {
        let (xb, yb, tb) = (big(x), big(y), big(th));
        let cth = self.cos(&tb);
        let sth = self.sin(&tb);
        let wrap_th = self.wrap_diff(&tb, |c| c.zero());
        let one = self.int(1);
        let two = self.int(2);

        // θ_d; the angle used in the identity form (the x → 0+ limit, ±π, at x = 0);
        // a; b1 and its two literal factors; b2; sin/cos of that angle.
        let (theta_d, theta_lim, a, t1, t2, b2, sd, cd);
        if x == 0.0 && y == 0.0 {
            theta_d = self.zero();
            theta_lim = self.zero();
            a = self.zero();
            t1 = one.clone();
            t2 = self.zero();
            b2 = self.zero();
            sd = self.zero();
            cd = one.clone();
        } else if y == 0.0 {
            theta_d = self.zero();
            theta_lim = self.zero();
            a = xb.clone();
            t1 = one.clone();
            t2 = self.zero();
            // −2 sin th / x
            b2 = self.div(&self.mul(&two, &sth), &xb).neg();
            sd = self.zero();
            cd = one.clone();
        } else if x == 0.0 {
            let pi = self.pi(self.p);
            let half_pi = self.div(&pi, &two);
            theta_d = pi.clone();
            theta_lim = if y > 0.0 { pi.clone() } else { pi.neg() };
            // (π/2)|y|
            a = self.mul(&half_pi, &self.abs(&yb));
            // b1 = −cos th + (π/2)·sign(y)·sin th
            t1 = one.neg();
            t2 = if y > 0.0 { half_pi } else { half_pi.neg() };
            // 2 cos th / y
            b2 = self.div(&self.mul(&two, &cth), &yb);
            sd = self.zero();
            cd = one.neg();
        } else {
            // The literal β forms, evaluated as written.
            let beta = self.div(&yb, &xb);
            let atan_b = self.atan(&beta);
            theta_d = self.mul(&two, &atan_b);
            theta_lim = theta_d.clone();
            let rho2 = self.add(&self.mul(&xb, &xb), &self.mul(&yb, &yb));
            a = self.mul(&self.div(&rho2, &yb), &atan_b);
            // θ_d/β − 1
            t1 = self.sub(&self.div(&theta_d, &beta), &one);
            // θ_d/2·(1 − 1/β²) + 1/β
            let beta2 = self.mul(&beta, &beta);
            let f = self.sub(&one, &self.div(&one, &beta2));
            t2 = self.add(
                &self.mul(&self.div(&theta_d, &two), &f),
                &self.div(&one, &beta),
            );
            // cos th · 2β/((1+β²)x) − sin th · 2/((1+β²)x)
            let den = self.mul(&self.add(&one, &beta2), &xb);
            let c_coef = self.div(&self.mul(&two, &beta), &den);
            let s_coef = self.div(&two, &den);
            b2 = self.sub(&self.mul(&cth, &c_coef), &self.mul(&sth, &s_coef));
            sd = self.sin(&theta_d);
            cd = self.cos(&theta_d);
        }
        let b1 = self.add(&self.mul(&cth, &t1), &self.mul(&sth, &t2));

        let (t1_id, t2_id, m) = self.identity_terms(&theta_lim, &sd, &cd);
        let b1_id = self.add(&self.mul(&cth, &t1_id), &self.mul(&sth, &t2_id));
        let b1_scale = self.add(
            &self.mul(
                &self.abs(&cth),
                &self.add(&self.abs(&cd), &self.abs(&self.mul(&m, &sd))),
            ),
            &self.mul(
                &self.abs(&sth),
                &self.add(&self.abs(&sd), &self.abs(&self.mul(&m, &cd))),
            ),
        );

        let rho2 = self.add(&self.mul(&xb, &xb), &self.mul(&yb, &yb));
        let rho = self.sqrt(&rho2);
        let b2_scale = if rho2.is_zero() {
            self.zero()
        } else {
            let s = self.add(
                &self.abs(&self.mul(&yb, &cth)),
                &self.abs(&self.mul(&xb, &sth)),
            );
            self.mul(&self.div(&two, &rho2), &s)
        };

        let alpha = if y == 0.0 {
            wrap_th.clone()
        } else if x == 0.0 {
            if th == 0.0 {
                // wrap(0 − π) = π exactly: the one input on the cut (see `wrap_diff`).
                self.pi(self.p)
            } else {
                self.wrap_diff(&tb, |c| c.pi(c.p))
            }
        } else {
            self.wrap_diff_from(&tb, Some(&theta_d), |c| {
                let beta = c.div(&yb, &xb);
                let t = c.atan(&beta);
                c.mul(&c.int(2), &t)
            })
        };
        let alpha_scale = self.add(&self.abs(&wrap_th), &self.abs(&theta_d));

        Hp {
            p: self.p,
            theta_d,
            a,
            alpha,
            b1,
            b1_id,
            t1,
            t2,
            t1_id,
            t2_id,
            b2,
            b1_scale,
            b2_scale,
            alpha_scale,
            rho,
        }
    }
}

/// High-precision evaluation (for the self-tests in this file).
fn exact_hp(x: f64, y: f64, th: f64) -> Hp {
    with_ctx(precision_for(x, y), |c| c.eval(x, y, th))
}

/// `|a − b| / s` in high precision, as an `f64` (for the self-tests).
fn rel_diff(a: &BigFloat, b: &BigFloat, s: &BigFloat, p: usize) -> f64 {
    let d = ok(a.sub(b, p, RM), "diff").abs();
    if d.is_zero() {
        return 0.0;
    }
    assert!(
        !s.is_zero(),
        "oracle self-test: zero scale with non-zero difference"
    );
    to_f64(&ok(d.div(&s.abs(), p, RM), "rel"))
}

/// Deterministic pseudo-random numbers (SplitMix64) for the self-tests.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn sign(&mut self) -> f64 {
        if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 }
    }
}

/// Points covering the input domain: tiny, moderate and huge `|β|`, subnormal `y`,
/// large `|th|`, and the singular sets.
fn sample_points(n: usize, seed: u64) -> Vec<(f64, f64, f64)> {
    let mut rng = Rng(seed);
    let mut pts = vec![
        (1.0, 1.0, 0.3),
        (-1.0, 1.0, -2.0),
        (1e-9, 1e-309, 1.0),
        (-1e-9, 1e-309, -1.0),
        (1e6, 5e-324, 2.5),
        (1e6, -1e-300, 3.0),
        (1e-309, 1e6, 0.7),
        (-1e-309, -1e6, -0.7),
        (3.0, 1e-150, 1e7),
        (1.0, 2f64.powi(-30), -1e7),
    ];
    while pts.len() < n {
        let x = rng.sign() * 10f64.powf(rng.range(-9.0, 6.0));
        let kind = rng.next_u64() % 4;
        let y = match kind {
            // tiny β, down to subnormal y
            0 => rng.sign() * x.abs() * 10f64.powf(rng.range(-300.0, -1.0)),
            // moderate β
            1 => rng.sign() * x.abs() * 10f64.powf(rng.range(-1.0, 1.0)),
            // large β
            2 => rng.sign() * 10f64.powf(rng.range(-9.0, 6.0)),
            // tiny x as well as y
            _ => rng.sign() * 10f64.powf(rng.range(-309.0, -200.0)),
        };
        let th = match rng.next_u64() % 3 {
            0 => rng.range(-4.0, 4.0),
            1 => rng.range(-1e7, 1e7),
            _ => rng.sign() * 10f64.powf(rng.range(-20.0, 0.0)),
        };
        if y.is_finite() {
            pts.push((x, y, th));
        }
    }
    pts
}

/// Self-test of the oracle, run by `tests/oracle_selftest.rs`.
pub fn oracle_forms_agree() {
    // The literal β form of b1 and the identity form (through m) must agree in high
    // precision: this guards the precision choice, whose failure would show as a
    // loss of the β-form's small terms.
    let tol = 1e-30;
    let mut max_b1 = 0.0f64;
    let mut max_t2 = 0.0f64;
    for (x, y, th) in sample_points(300, 0x5eed_0bad_cafe_f00d) {
        let h = exact_hp(x, y, th);
        let d_b1 = rel_diff(&h.b1, &h.b1_id, &h.b1_scale, h.p);
        let d_t1 = rel_diff(&h.t1, &h.t1_id, &h.t1_id, h.p);
        let d_t2 = if h.t2_id.is_zero() {
            rel_diff(&h.t2, &h.t2_id, &BigFloat::from_u8(1, 64), h.p)
        } else {
            rel_diff(&h.t2, &h.t2_id, &h.t2_id, h.p)
        };
        assert!(
            d_b1 <= tol && d_t1 <= tol && d_t2 <= tol,
            "forms disagree at (x, y, th) = ({x:e}, {y:e}, {th:e}), p = {}: \
             b1 {d_b1:e} (of scale), t1 {d_t1:e}, t2 {d_t2:e} (relative)",
            h.p
        );
        max_b1 = max_b1.max(d_b1);
        max_t2 = max_t2.max(d_t2);
        // The literal forms stand on their own, too: t2 = θ_d/2·(1−1/β²) + 1/β has
        // the sign of β, and a has the sign of x.
        let e = exact(x, y, th);
        if x != 0.0 && y != 0.0 {
            assert_eq!(to_f64(&h.t2).signum(), y.signum() * x.signum());
        }
        assert!(e.a == 0.0 || e.a.signum() == x.signum() || x == 0.0);
    }
    // Far inside the tolerance: the working precision leaves ≥ 250 bits.
    assert!(max_b1 < 1e-70 && max_t2 < 1e-70, "{max_b1:e} {max_t2:e}");
}

/// Self-test of the oracle, run by `tests/oracle_selftest.rs`.
pub fn oracle_matches_known_values() {
    use std::f64::consts::{FRAC_PI_2, PI};
    // Hand-checkable values (only ones whose f64 rounding is obvious).
    let e = exact(1.0, 1.0, 0.0);
    assert_eq!(e.theta_d, FRAC_PI_2); // 2·atan(1) = π/2
    assert_eq!(e.a, FRAC_PI_2); // (2/1)·atan(1)
    assert_eq!(e.alpha, -FRAC_PI_2); // wrap(0 − π/2)
    assert_eq!(e.rho, 2f64.sqrt()); // sqrt is correctly rounded
    assert_eq!(e.b2, 1.0); // 2β/((1+β²)x) = 1
    assert_eq!(e.b2_scale, 1.0); // (2/2)·(1 + 0)
    assert_eq!(e.alpha_scale, FRAC_PI_2);

    let e = exact(-1.0, 1.0, 0.0);
    assert_eq!(e.a, -FRAC_PI_2); // a has the sign of x: (2/1)·atan(−1)
    assert_eq!(e.theta_d, -FRAC_PI_2);
    assert_eq!(e.alpha, FRAC_PI_2);

    // Singular sets.
    let e = exact(0.0, 2.0, 0.0);
    assert_eq!((e.theta_d, e.a, e.alpha), (PI, PI, PI)); // α = wrap(−π) = π
    assert_eq!((e.b1, e.b2, e.rho), (-1.0, 1.0, 2.0));
    assert_eq!((e.b1_scale, e.b2_scale), (1.0, 1.0));
    let e = exact(0.0, -2.0, 0.0);
    assert_eq!((e.theta_d, e.a, e.alpha), (PI, PI, PI));
    assert_eq!((e.b1, e.b2), (-1.0, -1.0));
    let e = exact(0.0, -2.0, FRAC_PI_2);
    // b1 = −cos th − (π/2)·sin th with th = fl(π/2), cos th ≈ 6.1e-17
    assert!((e.b1 + FRAC_PI_2).abs() < 1e-15);
    let e = exact(-3.0, 0.0, 1.0);
    assert_eq!((e.theta_d, e.a, e.alpha), (0.0, -3.0, 1.0));
    let e = exact(0.0, 0.0, 4.0);
    assert_eq!(
        (e.theta_d, e.a, e.b2, e.rho, e.b2_scale),
        (0.0, 0.0, 0.0, 0.0, 0.0)
    );
    let e = exact(0.0, 0.0, -2.0);
    assert_eq!((e.alpha, e.alpha_scale), (-2.0, 2.0));

    assert_eq!(wrap_exact(PI), PI); // fl(π) < π stays
    assert_eq!(wrap_exact(-PI), -PI); // −fl(π) > −π stays
    assert_eq!(wrap_exact(0.0), 0.0);
    assert_eq!(wrap_exact(3.0), 3.0);
    // Reduction by the true 2π (values from mpmath): 7 − 2π rounds to a different
    // f64 than the f64 expression 7 − fl(2π) = 0.7168146928204138.
    assert_eq!(
        wrap_exact(7.0),
        "0.7168146928204135230747132334409942316"
            .parse::<f64>()
            .unwrap()
    );
    assert_ne!(wrap_exact(7.0), 7.0 - 2.0 * PI);
    assert_eq!(
        wrap_exact(-1e7),
        "-2.707543636322236036771969780928317758479"
            .parse::<f64>()
            .unwrap()
    );

    // Values from mpmath at 1000 digits (python3 + mpmath 1.3), rounded to 40
    // significant digits; Rust's correctly rounded parse then gives the f64.
    // Columns: x, y, th, θ_d, a, α, b1, b2, b1_scale, b2_scale, alpha_scale, ρ.
    #[rustfmt::skip]
    let table: &[(f64, f64, f64, [&str; 9])] = &[
        (1.0, 1.0, 0.0, ["1.570796326794896619231321691639751442099", "1.570796326794896619231321691639751442099", "-1.570796326794896619231321691639751442099", "0.5707963267948966192313216916397514420986", "1.0", "0.5707963267948966192313216916397514420986", "1.0", "1.570796326794896619231321691639751442099", "1.41421356237309504880168872420969807857"]),
        (-1.0, 1.0, 0.3, ["-1.570796326794896619231321691639751442099", "-1.570796326794896619231321691639751442099", "1.870796326794896608129091445388186037862", "0.2497823521846890513433686952919556701485", "1.250856695786945587422198685109031910271", "0.8408227655073681803412788568258446722362", "1.250856695786945587422198685109031910271", "1.870796326794896608129091445388186037862", "1.41421356237309504880168872420969807857"]),
        (2.0, -0.5, 10.0, ["-0.4899573262537283083441649624225516218283", "2.08231863657834531046270109029584439277", "-2.07641328810544464550640857069545991496", "-0.6283844659308127033088756562284712766554", "0.7094484641491604013830246106422526967658", "1.140404335003160762983932279147414600593", "0.7094484641491604013830246106422526967658", "3.056327940612901262194738495540563158617", "2.061552812808830274910704927987038512574"]),
        (-3.5, -0.001, -2.75, ["0.0005714285558794954284874942077781196778259", "-3.500000190476187366375238205526391614571", "-2.750571428555879495428487494207778119678", "-0.9244477229891871450668527491591672848738", "-0.2179410711565702699052224891412522996471", "0.9245931176267144362881445450911751400757", "0.2182428841535267480519059268877580910378", "2.750571428555879495428487494207778119678", "3.500000142857139941691087044778928946729"]),
        (0.25, 7.0, 10000000.0, ["3.070194428231145299689276637130160640683", "10.75938672393504044757179535779989331668", "-0.3626507919089092629173068562018428822041", "1.467566232544132154434438064036880393846", "-0.2631757310194088173638365718781947994808", "1.661907233340214517075574569882899885633", "0.2631757310194088173638365718781947994808", "5.777738064553381336461246418058478399162", "7.004462863060949943464371902145074580064"]),
        (-1000000.0, 1e-09, -9999999.5, ["-2.000000000000000124563182915559046171127e-15", "-1000000.000000000000000000000000666666667", "-2.207543636322234036771969780928193195296", "-0.5945833175733378705345296040526543751525", "-0.000001608068006601067760093912313880794453941", "0.5945833175733410866705428061859965357761", "0.000001608068006601067760093912313880794453941", "2.207543636322238036771969780928442321662", "1000000.0000000000000000000000005"]),
        (1e-09, 1e-309, 1.0, ["2.000000000000003646615234488909337448697e-300", "0.000000001000000000000000062281591457779856418897", "1.0", "0.5403023058681397174009366074429766037323", "-1682941969.615792908488700444498423719998", "0.5403023058681397174009366074429766037323", "1682941969.615792908488700444498423719998", "1.0", "0.000000001000000000000000062281591457779856418897"]),
        (-1e-09, 1e-309, -1.0, ["-2.000000000000003646615234488909337448697e-300", "-0.000000001000000000000000062281591457779856418897", "-1.0", "0.5403023058681397174009366074429766037323", "-1682941969.615792908488700444498423719998", "0.5403023058681397174009366074429766037323", "1682941969.615792908488700444498423719998", "1.0", "0.000000001000000000000000062281591457779856418897"]),
        (1000000.0, 5e-324, 2.5, ["9.881312916824930883531375857364427447301e-330", "1000000.0", "2.5", "-0.8011436155469337148335027904673516644286", "-0.000001196944288207912988103709404372324543407", "0.8011436155469337148335027904673516644286", "0.000001196944288207912988103709404372324543407", "2.5", "1000000.0"]),
        (1000000.0, -1e-300, 3.0, ["-2.000000000000000050118183670417519371392e-306", "1000000.0", "3.0", "-0.9899924966004454572715727947312613023937", "-0.0000002822400161197344442014896056162205596939", "0.9899924966004454572715727947312613023937", "0.0000002822400161197344442014896056162205596939", "3.0", "1000000.0"]),
        (1e-309, 1000000.0, 0.7, ["3.141592653589793238462643383279502884197", "1570796.326794896619231321691639751442099", "-2.441592653589793282871564368285764501142", "0.2470925894847801492480212436932906624601", "0.000001529684374568976909729744719747925831702", "1.776776964053757058977765963441216494162", "0.000001529684374568976909729744719747925831702", "3.841592653589793194053722398273241267252", "1000000.0"]),
        (-1e-309, -1000000.0, -0.7, ["3.141592653589793238462643383279502884197", "-1570796.326794896619231321691639751442099", "2.441592653589793282871564368285764501142", "-1.776776964053757058977765963441216494162", "-0.000001529684374568976909729744719747925831702", "1.776776964053757058977765963441216494162", "0.000001529684374568976909729744719747925831702", "3.841592653589793194053722398273241267252", "1000000.0"]),
        (3.0, 1e-150, 10000000.0, ["6.666666666666666708635721547819759981406e-151", "3.0", "2.707543636322236036771969780928317758479", "-0.9072703861817395611617127509216756822816", "-0.2803651954605216608656710598272970634448", "0.9072703861817395611617127509216756822816", "0.2803651954605216608656710598272970634448", "2.707543636322236036771969780928317758479", "3.0"]),
        (1.0, 9.313225746154785e-10, -10000000.0, ["0.000000001862645149230957030711470955369122607786", "1.000000000000000000578241158658935698037", "-2.707543638184881186002926811639788713848", "-0.907270386703960431974821477248078193492", "0.8410955846916421980051647504165472925993", "0.9072703872261813033125512820818319074088", "0.8410955880714877657297933493106558709299", "2.707543638184881186002926811639788713848", "1.000000000000000000433680868994201773509"]),
        (0.0, 2.0, 0.0, ["3.141592653589793238462643383279502884197", "3.141592653589793238462643383279502884197", "3.141592653589793238462643383279502884197", "-1.0", "1.0", "1.0", "1.0", "3.141592653589793238462643383279502884197", "2.0"]),
        (0.0, -2.0, FRAC_PI_2, ["3.141592653589793238462643383279502884197", "3.141592653589793238462643383279502884197", "-1.570796326794896680463661649007410303402", "-1.57079632679489668046366164900740735863", "-6.12323399573676588613032966137500146464e-17", "1.57079632679489668046366164900740735863", "6.12323399573676588613032966137500146464e-17", "4.712388980384689796461625117551595464992", "2.0"]),
        (0.0, -1e-305, 3.0, ["3.141592653589793238462643383279502884197", "1.57079632679489661339138212949637930423e-305", "-0.1415926535897932384626433832795028841972", "0.7683217063027398194352115331912592269562", "1.979984993200890921904375366360181281166e+305", "1.211663286898151095107934056271263377831", "1.979984993200890921904375366360181281166e+305", "6.141592653589793238462643383279502884197", "9.999999999999999962821790053078537705466e-306"]),
        (-3.0, 0.0, 1.0, ["0.0", "-3.0", "1.0", "0.5403023058681397174009366074429766037323", "0.5609806565385976711016682144201993330817", "0.5403023058681397174009366074429766037323", "0.5609806565385976711016682144201993330817", "1.0", "3.0"]),
        (5e-324, 0.0, -2.0, ["0.0", "4.940656458412465441765687928682213723651e-324", "-2.0", "-0.416146836547142386997568229500762189766", "3.680876962321147358262945598325433667256e+323", "0.416146836547142386997568229500762189766", "3.680876962321147358262945598325433667256e+323", "2.0", "4.940656458412465441765687928682213723651e-324"]),
        (0.0, 0.0, 4.0, ["0.0", "0.0", "-2.283185307179586476925286766559005768394", "-0.6536436208636119146391681830977503814241", "0.0", "0.6536436208636119146391681830977503814241", "0.0", "2.283185307179586476925286766559005768394", "0.0"]),
        (0.0, 0.0, -10000000.0, ["0.0", "0.0", "-2.707543636322236036771969780928317758479", "-0.9072703861817395611617127509216756822816", "0.0", "0.9072703861817395611617127509216756822816", "0.0", "2.707543636322236036771969780928317758479", "0.0"]),
        (1.5, 1.5, PI, ["1.570796326794896619231321691639751442099", "2.356194490192344928846982537459627163148", "1.570796326794896496766641776904433719492", "-0.5707963267948964967666417769044294392051", "-0.6666666666666667483097866098235401492051", "0.5707963267948967416960016063750648844183", "0.6666666666666667483097866098235401492051", "4.712388980384689735229285160183936603689", "2.121320343559642573202533086314547117855"]),
        (1e-05, -1e-05, -PI, ["-1.570796326794896619231321691639751442099", "0.00001570796326794896747727258300405023324769", "-1.570796326794896496766641776904433719492", "-0.5707963267948964967666417769044294392051", "100000.00000000000406616260007039973517", "0.5707963267948967416960016063750648844183", "100000.00000000000406616260007039973517", "4.712388980384689735229285160183936603689", "0.00001414213562373095164488677012970272523131"]),
        (-0.1, 0.3, 7.0, ["-2.49809154479650879614868292330435168423", "-0.4163485907994181249874506242881986145606", "-3.068279069562664157701890609813659852559", "-1.074553356992010542710926230981593102086", "5.837386723497406239221477175930743388549", "2.028537020040046331113855210001354870331", "5.837386723497406239221477175930743388549", "3.214906237616922319223396156745345915836", "0.3162277660168379244228056830015194425767"]),
        (123.456, -654.321, 1e-20, ["-2.768621189203923789253759756109977115994", "938.0288419617527529510132043663705724086", "2.768621189203923789263759756109977115446", "-0.4776219966432995272402265400841180675302", "-0.002951530982153757404301814562534577314992", "1.384875410904358025558598990983851989083", "0.002951530982153757404301814562534577314992", "2.768621189203923789263759756109977115446", "665.8658686079352087350182235408284724459"]),
        (0.0, 1.0, 1e-300, ["3.141592653589793238462643383279502884197", "1.570796326794896619231321691639751442099", "-3.141592653589793238462643383279502884197", "-1.0", "2.0", "1.0", "2.0", "3.141592653589793238462643383279502884197", "1.0"]),
        (0.0, 1.0, -1e-300, ["3.141592653589793238462643383279502884197", "1.570796326794896619231321691639751442099", "3.141592653589793238462643383279502884197", "-1.0", "2.0", "1.0", "2.0", "3.141592653589793238462643383279502884197", "1.0"]),
        (0.0, -1.0, 5e-324, ["3.141592653589793238462643383279502884197", "1.570796326794896619231321691639751442099", "-3.141592653589793238462643383279502884197", "-1.0", "-2.0", "1.0", "2.0", "3.141592653589793238462643383279502884197", "1.0"]),
        (1e-309, 1000000.0, 0.0, ["3.141592653589793238462643383279502884197", "1570796.326794896619231321691639751442099", "-3.141592653589793238462643383279502884197", "-1.0", "0.000002", "1.0", "0.000002", "3.141592653589793238462643383279502884197", "1000000.0"]),
        (-1e-309, 1000000.0, 0.0, ["-3.141592653589793238462643383279502884197", "-1570796.326794896619231321691639751442099", "3.141592653589793238462643383279502884197", "-1.0", "0.000002", "1.0", "0.000002", "3.141592653589793238462643383279502884197", "1000000.0"]),
        (1e-309, -1000000.0, -0.0, ["-3.141592653589793238462643383279502884197", "1570796.326794896619231321691639751442099", "3.141592653589793238462643383279502884197", "-1.0", "-0.000002", "1.0", "0.000002", "3.141592653589793238462643383279502884197", "1000000.0"]),
        (1e-309, 1000000.0, 2e-315, ["3.141592653589793238462643383279502884197", "1570796.326794896619231321691639751442099", "-3.141592653589793238462643383279502884197", "-1.0", "0.000002", "1.0", "0.000002", "3.141592653589793238462643383279502884197", "1000000.0"]),
        (-5e-324, 1000000.0, -1e-320, ["-3.141592653589793238462643383279502884197", "-1570796.326794896619231321691639751442099", "3.141592653589793238462643383279502884197", "-1.0", "0.000002", "1.0", "0.000002", "3.141592653589793238462643383279502884197", "1000000.0"]),
    ];
    assert_eq!(table.len(), 33);
    for &(x, y, th, ref want) in table {
        let e = exact(x, y, th);
        let got = [
            e.theta_d,
            e.a,
            e.alpha,
            e.b1,
            e.b2,
            e.b1_scale,
            e.b2_scale,
            e.alpha_scale,
            e.rho,
        ];
        for (i, (g, w)) in got.iter().zip(want.iter()).enumerate() {
            let w: f64 = w.parse().expect("table entry");
            assert_eq!(
                g.to_bits(),
                w.to_bits(),
                "field {i} at ({x:e}, {y:e}, {th:e}): oracle {g:e}, mpmath {w:e}"
            );
        }
    }
}

/// Self-test of the oracle, run by `tests/oracle_selftest.rs`.
pub fn f64_conversion_is_exact_and_correctly_rounded() {
    let mut rng = Rng(42);
    let mut samples = vec![
        0.0,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        f64::MIN_POSITIVE * (1.0 - f64::EPSILON),
        f64::MAX,
        1.0,
        -1.5,
        1e-309,
        2.2250738585072014e-308,
    ];
    for _ in 0..2000 {
        let bits = rng.next_u64();
        let f = f64::from_bits(bits);
        if f.is_finite() {
            samples.push(f);
        }
        // Subnormals and small normals.
        samples.push(f64::from_bits(bits % (1u64 << 54)));
    }
    for &f in &samples {
        let b = big(f);
        // Round trip.
        assert_eq!(to_f64(&b).to_bits(), if f == 0.0 { 0 } else { f.to_bits() });
        // Agreement with astro-float's own conversion for normal numbers.
        if f.is_normal() {
            let c = BigFloat::from_f64(f, 64);
            assert_eq!(b.cmp(&c), Some(0), "from_f64 disagrees at {f:e}");
        }
        if f == 0.0 || f.abs() == f64::MAX {
            continue;
        }
        // Midpoints to the next value away from zero: ties go to even, and a
        // hair beyond goes away.
        let next = f64::from_bits(f.to_bits() + 1);
        let mid = ok(
            big(f)
                .add(&big(next), 256, RM)
                .div(&BigFloat::from_u8(2, 64), 256, RM),
            "mid",
        );
        let even = if f.to_bits() & 1 == 0 { f } else { next };
        assert_eq!(to_f64(&mid).to_bits(), even.to_bits(), "tie at {f:e}");
        let tiny = ok(
            mid.abs().mul(&BigFloat::from_f64(1e-60, 64), 256, RM),
            "tiny",
        );
        let above = if f > 0.0 {
            mid.add(&tiny, 512, RM)
        } else {
            mid.sub(&tiny, 512, RM)
        };
        let below = if f > 0.0 {
            mid.sub(&tiny, 512, RM)
        } else {
            mid.add(&tiny, 512, RM)
        };
        assert_eq!(
            to_f64(&above).to_bits(),
            next.to_bits(),
            "above tie at {f:e}"
        );
        assert_eq!(to_f64(&below).to_bits(), f.to_bits(), "below tie at {f:e}");
    }
    // Underflow boundaries: 2^-1075 ties to 0, anything above rounds to 2^-1074.
    let half_min = ok(big(5e-324).div(&BigFloat::from_u8(2, 64), 64, RM), "half");
    assert_eq!(to_f64(&half_min), 0.0);
    let just_above = half_min.add(
        &ok(half_min.mul(&BigFloat::from_f64(1e-30, 64), 128, RM), "e"),
        192,
        RM,
    );
    assert_eq!(to_f64(&just_above), 5e-324);
    // Overflow: the midpoint between MAX and 2^1024 rounds to infinity.
    let two = BigFloat::from_u8(2, 64);
    let mut big_pow = BigFloat::from_u8(1, 64);
    big_pow.set_exponent(1025); // 2^1024
    let mid = ok(
        big(f64::MAX).add(&big_pow, 128, RM).div(&two, 128, RM),
        "mid",
    );
    assert_eq!(to_f64(&mid), f64::INFINITY);
}
