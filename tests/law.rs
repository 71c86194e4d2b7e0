//! The point law of eqs. (14)–(15) and its closed loop, eq. (16) (proofs/closed-loop.md).
//!
//! Every tolerance is derived from a stated bound; the one measured tolerance (the literal
//! transcription of the paper's equations) says over how many cases and what it saw.

mod common;

use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::frame::from_error_frame;
use sordalen::{
    CircleMap, Command, ErrorPose, Gains, GainsError, PointLaw, Pose, circle, error_frame, law,
    wrap_angle,
};

const EPS: f64 = f64::EPSILON;

/// √(1 + π²/4): the bound on |b1| (proofs/circle-map.md §2, proofs/closed-loop.md §4).
const B1_MAX: f64 = 1.862_096_619_670_449_6;

// ---------------------------------------------------------------------------------------------
// §1 Eq. (16).

/// Relative error allowed between b1·v and −γ·b1²·a, both formed from the map's fields.
/// Derived: the code's b1·v (v from γ, b1, a: two roundings; the test's product: one) and the
/// test's −((γ·b1)·b1)·a (three roundings) are each within 3u of the same real number
/// γ·b1²·a, whatever the association of the products in `point_command`: at most 6u = 3ε
/// apart, plus O(ε²). 4ε covers it.
const A_RATE_TOL: f64 = 4.0 * EPS;

/// Error allowed between b2·v + ω and −k·α, relative to the scale
/// S = γ·|b1|·π·M + k·|α|, M = |x̂ sin θ_e| + |ŷ cos θ_e| ≤ √2 ((x̂, ŷ) = (x_e, y_e)/ρ), of the
/// terms that cancel. Derived for the forms of `circle::eval` (b2 = (2cos θ_e/ρ²)·y_e −
/// (2 sin θ_e/ρ²)·x_e, b2_a = 2s·q·(ŷ cos θ_e − x̂ sin θ_e), a = s·ρ·q; u = ε/2): b2 carries ≤ 6u
/// of (2/ρ)·M, the cross term ≤ 4u of M, a ≤ u, b2_a ≤ u, so the product of the fields b2·a
/// and the field b2_a differ by ≤ 12u·2q·M; v = −fl(fl(γ·b1)·a) and the test's fl(b2·v) add
/// 3u, ω = fl(fl(γ·b1)·b2_a − fl(k·α)) and the test's sum 3u: in all at most
/// 17u·γ|b1|·2qM + 3u·k|α| ≤ 8.5ε·S, plus O(ε²). 10ε covers it.
const ALPHA_RATE_TOL: f64 = 10.0 * EPS;

/// The scale S of [`ALPHA_RATE_TOL`] at q_e with the map z and gains γ, k.
fn alpha_rate_scale(q_e: &ErrorPose<f64>, z: &CircleMap<f64>, gamma: f64, k: f64) -> f64 {
    let rho = q_e.x_e.hypot(q_e.y_e);
    let (sin_e, cos_e) = q_e.theta_e.sin_cos();
    let m = (q_e.x_e / rho * sin_e).abs() + (q_e.y_e / rho * cos_e).abs();
    gamma * z.b1.abs() * PI * m + k * z.alpha.abs()
}

/// Absolute error of one rounding into the subnormal range: at most half the smallest
/// subnormal, 2^−1075; this is the smallest subnormal, 2^−1074, one ulp of room.
const UNDERFLOW: f64 = 5e-324;

/// The accuracy of b1 and b2 of `circle::eval`, relative to their scales (proofs/circle-map.md
/// §5: 1e-12 of S_b1 ≤ |cos θ_e|(1 + π/2) + |sin θ_e|(1 + π/2) ≤ √2·(1 + π/2) < 4 and of
/// S_b2 ≤ 2·√2/ρ < 3/ρ).
const MAP_ACCURACY: f64 = 1e-12;

/// The step h of the central difference along the motion, times the largest rate Ω of the
/// motion (h = `MOTION_STEP`/Ω). It balances the first-order truncation bound (∝ hΩ) against
/// the rounding of a and α (∝ ε/(hΩ)); both are then near 1e-7 of the rate scale.
const MOTION_STEP: f64 = 1e-7;

/// Rounding of a(±h) computed at the end of an exact short motion, in units of ε·(|a| + B·ρ):
/// `advance` rounds each coordinate at most three times (|error| ≤ 3u·(|x| + 2|v h|)), which
/// moves a by at most B·√2·3u·ρ; `circle::eval` forms a from hypot, atan2, one quotient and two
/// products (≤ 4ε·|a|). A count of 8 covers both with room. Derived.
const A_ROUNDING: f64 = 8.0;

/// Rounding of α(±h) at the end of an exact short motion [rad]: θ after `advance` (ωh added and
/// wrapped, ≤ 2u·π), θ_d from atan2 (≤ 2ε·π/2 with the position's rounding, which moves θ_d by at
/// most (2/ρ)·3u·√2ρ < 5u), the difference and its reduction (≤ 2u·π): below 8ε·(π + 2).
/// Derived.
const ALPHA_ROUNDING: f64 = 8.0 * EPS * (PI + 2.0);

/// The rates (b1·v, b2·v + ω) = B(q_e)·u of eq. (11), from the map's fields.
fn b_times_u(z: &CircleMap<f64>, u: &Command<f64>) -> (f64, f64) {
    (z.b1 * u.v, z.b2 * u.v + u.omega)
}

/// The map at the error q_e moved for a time h (either sign) under the constant command u, by
/// the exact solution of eq. (4) (q_e obeys eq. (1), proofs/kinematics.md §2, §3).
fn map_after(q_e: &ErrorPose<f64>, u: Command<f64>, h: f64) -> CircleMap<f64> {
    let q = q_e.as_pose().advance(u, h);
    circle::eval(&ErrorPose::new(q.x, q.y, q.theta))
}

/// Checks eq. (16) along a short exact motion under the law's command u at q_e, by central
/// differences of a and α over [−h, h].
///
/// Bounds (proofs: circle-map.md §2–§4, this file). Along any motion off the origin,
/// b2 = −2 sin(α + ψ)/ρ with ψ the polar angle, ψ̇ = v sin(α + ψ)/ρ, ρ̇ = v cos(α + ψ), whence
/// ḃ2 = −(2 cos(α + ψ)/ρ)·α̇. With u constant, f = α̇ = b2·v + ω therefore obeys
/// ḟ = −c(t)·f, |c| ≤ 2|v|/ρ(t) ≤ 2V, V = |v|/(ρ − |v|h): f(t) = f(0)·e^{−C(t)}, |C(t)| ≤ 2V|t|,
/// and |(α(h) − α(−h))/(2h) − f(0)| ≤ |f(0)|·((e^{2Vh} − 1)/(2Vh) − 1).
/// For a, ȧ = v·b1 with b1 = cos α − m(θ_d) sin α, |∂b1/∂α| ≤ √(1 + m²) ≤ B, |m'| ≤ 1 on
/// [−π, π] (m' rises from 1/3 at 0 to 1 at ±π) and θ̇_d = −b2·v, |b2 v| ≤ 2V, so
/// |ḃ1| ≤ B·|f(0)|e^{2Vh} + 2V, and |(a(h) − a(−h))/(2h) − v·b1(0)| ≤ |v|(B|f(0)|e^{2Vh} + 2V)h/2
/// as long as the motion does not cross 𝒟 (where a jumps): |x_e| > |v|·h.
fn check_motion(q_e: &ErrorPose<f64>, gains: &Gains<f64>) -> Result<(), TestCaseError> {
    let z = circle::eval(q_e);
    let u = law::point_command(gains, &z);
    let (gamma, k) = (gains.gamma(), gains.k());
    let rho = q_e.x_e.hypot(q_e.y_e);
    let speed = u.v.abs();
    let omega_max = speed / rho + u.omega.abs() + gamma + k;
    let h = MOTION_STEP / omega_max;
    prop_assert!(
        q_e.x_e.abs() > speed * h,
        "the motion may cross 𝒟 at {q_e:?}"
    );
    let v_rate = speed / (rho - speed * h);
    let growth = (2.0 * v_rate * h).exp();

    // The exact rate of α at t = 0 is f0 = b2_true·v + ω; |b2_true − b2| ≤ MAP_ACCURACY·3/ρ.
    let (a_dot, alpha_dot) = b_times_u(&z, &u);
    let f0_err = MAP_ACCURACY * 3.0 / rho * speed;
    let f0 = alpha_dot.abs() + f0_err;

    let (zp, zm) = (map_after(q_e, u, h), map_after(q_e, u, -h));
    let da = (zp.a - zm.a) / (2.0 * h);
    let dalpha = wrap_angle(zp.alpha - zm.alpha) / (2.0 * h);

    // a: truncation + rounding + the accuracy of b1 (1e-12·4) + the algebra of §1.
    let want_a = -(gamma * z.b1) * z.b1 * z.a;
    let tol_a = speed * (B1_MAX * f0 * growth + 2.0 * v_rate) * h / 2.0
        + A_ROUNDING * EPS * (z.a.abs() + B1_MAX * rho) / h
        + speed * MAP_ACCURACY * 4.0
        + A_RATE_TOL * want_a.abs();
    prop_assert!(
        (da - want_a).abs() <= tol_a,
        "ȧ = {da:e} by central difference (h = {h:e}), want −γ b1² a = {want_a:e} (b1·v = {a_dot:e}), \
         tol {tol_a:e}, at {q_e:?}; map {z:?}"
    );

    // α: truncation + rounding + the error of f0 and the algebra of §1.
    let want_alpha = -k * z.alpha;
    let x = 2.0 * v_rate * h;
    let tol_alpha = f0 * (if x > 0.0 { x.exp_m1() / x - 1.0 } else { 0.0 })
        + ALPHA_ROUNDING / h
        + f0_err
        + ALPHA_RATE_TOL * alpha_rate_scale(q_e, &z, gamma, k);
    prop_assert!(
        (dalpha - want_alpha).abs() <= tol_alpha,
        "α̇ = {dalpha:e} by central difference (h = {h:e}), want −kα = {want_alpha:e}, tol {tol_alpha:e}, \
         at {q_e:?}; map {z:?}"
    );
    Ok(())
}

proptest! {
    /// Checks proofs/closed-loop.md §1: with the law's command u at q_e,
    /// B(q_e)u = (b1·v, b2·v + ω) equals (−γ·b1²·a, −k·α) (eq. (16)) within the rounding of the
    /// products ([`A_RATE_TOL`], [`ALPHA_RATE_TOL`]); and the rates of a and α along a short
    /// exact motion under that u (central differences, step and tolerance derived in
    /// `check_motion`) agree with them, away from 𝒟 and the origin.
    #[test]
    fn closed_loop_rates_are_eq_16(
        q_e in error_pose(),
        q_m in off_y_axis_error_pose(),
        gains in gains(),
    ) {
        let z = circle::eval(&q_e);
        let u = law::point_command(&gains, &z);
        let (a_dot, alpha_dot) = b_times_u(&z, &u);
        let (gamma, k) = (gains.gamma(), gains.k());
        let want_a = -(gamma * z.b1) * z.b1 * z.a;
        prop_assert!(
            (a_dot - want_a).abs() <= A_RATE_TOL * want_a.abs(),
            "b1·v = {a_dot:e}, −γ b1² a = {want_a:e} at {q_e:?}"
        );
        let want_alpha = -k * z.alpha;
        let scale = alpha_rate_scale(&q_e, &z, gamma, k);
        // Underflow (subnormal θ_e next to the x_e axis): each rounding adds at most UNDERFLOW
        // absolutely; b2 = (2cos θ_e/ρ²)·y_e − (2 sin θ_e/ρ²)·x_e carries it times |x_e| + |y_e| + 1
        // ≤ 2ρ + 1 and b2·v times |v|; b2_a = 2q·cross carries π of it, times γ·|b1| in ω;
        // k·α, ω and the sum one each.
        let rho = q_e.x_e.hypot(q_e.y_e);
        let underflow = UNDERFLOW * (u.v.abs() * (2.0 * rho + 2.0) + gamma * B1_MAX * PI + 4.0);
        prop_assert!(
            (alpha_dot - want_alpha).abs() <= ALPHA_RATE_TOL * scale + underflow,
            "b2·v + ω = {alpha_dot:e}, −kα = {want_alpha:e} (scale {scale:e}) at {q_e:?}; map {z:?}, u {u:?}"
        );
        check_motion(&q_m, &gains)?;
    }
}

// ---------------------------------------------------------------------------------------------
// §2 α(t) = α(0)e^{−kt} under a zero-order hold.

/// The sampling step of the simulated closed loop [s].
const STEP: f64 = 1e-4;
/// The simulated time [s].
const DURATION: f64 = 3.0;
/// Below ρ = `RHO_STOP`·(|x_r| + |y_r|), the rounding of positions of size |q_r| moves α by up
/// to 16ε·|q_r|₁/ρ ≥ 3.5e-8 per step ([`STEP_ROUNDING`]) and the run is stopped: α is then set
/// by rounding more than by the law. (No stop for the reference at the origin, where positions
/// are relative to it and the rounding of α stays near 16ε·√2.)
const RHO_STOP: f64 = 1e-7;
/// Rounding of α computed at one step, and of the pose after one `advance`, in units of
/// ε·(π + 2(|q|₁ + |q_r|₁)/ρ) [rad]. Derived (u = ε/2): error_frame rounds each of x_e, y_e at
/// most four times (the difference, the products with cos θ_r, sin θ_r and their own error,
/// the sum), |δx_e|, |δy_e| ≤ 4u(|q|₁ + |q_r|₁), which moves θ_d (|∇θ_d| = 2/ρ) by at most
/// 2·√2·4u(|q|₁ + |q_r|₁)/ρ < 6ε(|q|₁ + |q_r|₁)/ρ; θ_e, θ_d and their difference and reduction
/// add at most 4u·π; `advance` rounds each coordinate ≤ 3 times on terms ≤ |q|₁ + |v|h. 8 (that
/// is 8ε·π + 16ε(|q|₁ + |q_r|₁)/ρ) covers each of the two.
const STEP_ROUNDING: f64 = 8.0;
/// Error of the true rate α̇ = b2·v + ω at the start of a step (true b2, computed command)
/// relative to −k·α̂, in units of ε·(γ·B·π + k·π). Derived: ω is formed from the field b2_a,
/// which is within 16u·2qM ≤ 16u·π·√2 of the true b2·a at the computed a (q to 4u, the cross
/// term to 6u·M, a and b2_a 1u each; notation of [`ALPHA_RATE_TOL`]), ≤ 11.4ε·γ·B·π after the
/// factor γ·b1; the rounding of eq. (15) adds ≤ 10ε·S ([`ALPHA_RATE_TOL`]): ≤ 22ε·(γBπ + kπ).
/// 32 covers it.
const RATE_ROUNDING: f64 = 32.0;

/// One step of the closed loop: the time, the map, and the prediction α̂_0·e^{−kt} of §2 with
/// the derived bound on |α̂ − α̂_0·e^{−kt}|.
struct Step {
    t: f64,
    z: CircleMap<f64>,
    alpha_want: f64,
    alpha_bound: f64,
}

/// The running bound on |α̂_n − α̂_0·e^{−k t_n}| under the zero-order hold (derivation in
/// `alpha_decays_at_rate_k`). `log_err` bounds |ln(α_n/α_0) + k t_n| for the exact motion from
/// each computed sample; `additive` the accumulated rounding, contracted at each step.
struct ZohBound {
    alpha0: f64,
    e0: f64,
    log_err: f64,
    additive: f64,
}

impl ZohBound {
    /// (α̂_0·e^{−kt}, the bound on the error of α̂ at t), with e_n the rounding of α̂ at t.
    fn at(&self, k: f64, t: f64, e_n: f64) -> (f64, f64) {
        let decay = (-k * t).exp();
        let bound = decay * (self.log_err.exp_m1() * (self.alpha0.abs() + self.e0) + self.e0)
            + self.additive
            + e_n;
        (self.alpha0 * decay, bound)
    }

    /// Accounts for one step of length `STEP` from a sample with distance ρ, speed |v| and
    /// rounding e_n, under gains γ, k.
    fn step(&mut self, gamma: f64, k: f64, rho: f64, speed: f64, e_n: f64) {
        // V bounds |v|/ρ(t) over the step (ρ(t) ≥ ρ − |v|t); 1.01 absorbs the rounding of ρ.
        let v_rate = 1.01 * speed / (rho - speed * STEP);
        let x = 2.0 * v_rate * STEP;
        let (h_min, h_max) = if x > 0.0 {
            (STEP * (-(-x).exp_m1() / x), STEP * (x.exp_m1() / x))
        } else {
            (STEP, STEP)
        };
        let kh = k * STEP;
        // ln(1 − k h_eff) + k h is monotone in h_eff: its extremes are at the ends.
        self.log_err += ((-k * h_min).ln_1p() + kh)
            .abs()
            .max(((-k * h_max).ln_1p() + kh).abs());
        let rate_err = RATE_ROUNDING * EPS * (gamma * B1_MAX * PI + k * PI);
        self.additive = (1.0 - k * h_min) * self.additive + (rate_err + k * e_n) * h_max + e_n;
    }
}

/// The closed loop from q0 under the zero-order hold: u = law(q_n) held for `STEP`, the pose
/// advanced by the exact solution of eq. (1). Calls `each` at every step until `DURATION` or
/// until ρ ≤ `RHO_STOP`·|q_r|₁; returns the number of steps.
fn simulate(
    law: &PointLaw<f64>,
    q0: Pose<f64>,
    mut each: impl FnMut(&Step) -> Result<(), TestCaseError>,
) -> Result<usize, TestCaseError> {
    let q_r = *law.reference();
    let (gamma, k) = (law.gains().gamma(), law.gains().k());
    let ref_size = q_r.x.abs() + q_r.y.abs();
    let rho_stop = RHO_STOP * ref_size;
    let steps = (DURATION / STEP).round() as usize;
    let mut bound: Option<ZohBound> = None;
    let mut q = q0;
    for n in 0..=steps {
        let e = error_frame(&q, &q_r);
        let rho = e.x_e.hypot(e.y_e);
        if rho <= rho_stop || rho == 0.0 {
            return Ok(n);
        }
        let z = circle::eval(&e);
        let u = law::point_command(&law.gains(), &z);
        let e_n = STEP_ROUNDING * EPS * (PI + 2.0 * (q.x.abs() + q.y.abs() + ref_size) / rho);
        let b = bound.get_or_insert(ZohBound {
            alpha0: z.alpha,
            e0: e_n,
            log_err: 0.0,
            additive: 0.0,
        });
        let t = n as f64 * STEP;
        let (alpha_want, alpha_bound) = b.at(k, t, e_n);
        each(&Step {
            t,
            z,
            alpha_want,
            alpha_bound,
        })?;
        prop_assert!(
            rho > 2.0 * u.v.abs() * STEP,
            "step too long for the bound at {q:?}"
        );
        b.step(gamma, k, rho, u.v.abs(), e_n);
        q = q.advance(u, STEP);
    }
    Ok(steps + 1)
}

/// A reference: the origin, or a pose in the 20 m box.
fn reference() -> impl Strategy<Value = Pose<f64>> {
    prop_oneof![Just(Pose::new(0.0, 0.0, 0.0)), pose_in_box()]
}

/// The bound (1 − cos α) + (π/2)|sin α| on |b1 − 1| of proofs/closed-loop.md §3.
fn b1_bound(alpha: f64) -> f64 {
    (1.0 - alpha.cos()) + FRAC_PI_2 * alpha.sin().abs()
}

/// The largest value of [`b1_bound`] over |α| ≤ r: the bound increases up to
/// α* = π − arctan(π/2) (where sin α + (π/2) cos α = 0) and decreases after it.
fn b1_bound_within(r: f64) -> f64 {
    b1_bound(r.min(PI - FRAC_PI_2.atan()))
}

/// Rounding allowed in |b1 − 1| against [`b1_bound`] at the computed α. Derived: b1 is accurate
/// to 1e-12·S_b1 with S_b1 < 4 (proofs/circle-map.md §5), α to 1e-12·(|θ_e| + |θ_d|) ≤ 2π·1e-12,
/// and the bound is Lipschitz in α with constant 1 + π/2 < 3: 4e-12 + 3·2π·1e-12 < 2.3e-11.
const B1_TOL: f64 = 2.3e-11;

/// Errors at subnormal distances, (i, j)·5e-324 with θ_e, checked in every case of
/// `b1_tends_to_one_as_alpha_vanishes` and `commands_are_bounded` (the generated edges stay at
/// normal distances, where these failures would be drawn only now and then). b1 and α are
/// scale-invariant, so they must equal the values at (i, j). They do not: ρ = hypot(x_e, y_e)
/// is rounded to a subnormal with few significant bits (hypot(5e-324, 5e-324) = 5e-324), so
/// (x_e, y_e)/ρ is not a unit vector; |b1| reaches 2.04 > √(1 + π²/4) and a is off by up to 36%.
const SUBNORMAL_POINTS: [(f64, f64, f64); 3] = [
    // Grid search: b1 = 1.41 off its scale-invariant value, |b1 − 1| above the §3 bound.
    (-1.0, -1.0, 2.312_698_412_698_413),
    // Shrunk failure of `b1_tends_to_one_as_alpha_vanishes`: b1 = 1.056, bound 0.055.
    (4.0, -1.0, -0.524_468_702_414_287),
    // Shrunk failure of `commands_are_bounded`: |v| = 7.4e-323 > γ·B·|a| = 6.4e-323.
    (-1.0, -1.0, -1.203_662_099_236_316_3),
];

/// The error of [`SUBNORMAL_POINTS`] entry `p`.
fn subnormal_point(&(i, j, th): &(f64, f64, f64)) -> ErrorPose<f64> {
    ErrorPose::new(i * 5e-324, j * 5e-324, th)
}

proptest! {
    /// Checks proofs/closed-loop.md §2: along the sampled closed loop (step h = 1e-4 s, exact
    /// motion between samples, 3 s, towards the origin or a reference in the box),
    /// |α_n − α_0·e^{−k t_n}| stays within a bound derived for the zero-order hold and
    /// accumulated along the run (`ZohBound`); no tolerance is fitted. Within one step u is
    /// constant, so by the identity of `check_motion` α̇ = f obeys ḟ = −c f with |c| ≤ 2V_n,
    /// V_n = |v_n|/(ρ_n − |v_n|h): α_{n+1} = α_n·(1 − k·h_eff) exactly, with
    /// h_eff ∈ [h(1 − e^{−2V_n h})/(2V_n h), h(e^{2V_n h} − 1)/(2V_n h)]. So
    /// α_n = α_0 e^{−k t_n}·e^{Σ s_j}, |s_j| ≤ max over h_eff of |ln(1 − k h_eff) + k h|;
    /// rounding adds per step [`STEP_ROUNDING`] (the pose, α̂) and [`RATE_ROUNDING`] (α̇ at the
    /// sample), each contracted by (1 − k·h_eff) at every later step.
    #[test]
    fn alpha_decays_at_rate_k(q0 in pose_in_box(), q_r in reference(), gains in gains()) {
        let law = PointLaw::new(gains, q_r);
        let steps = simulate(&law, q0, |s| {
            let err = wrap_angle(s.z.alpha - s.alpha_want).abs();
            prop_assert!(
                err <= s.alpha_bound,
                "t = {}: α = {:e}, α0·e^(−kt) = {:e}, |error| {err:e} > bound {:e} \
                 (γ = {}, k = {}, q_r = {q_r:?}, q0 = {q0:?})",
                s.t, s.z.alpha, s.alpha_want, s.alpha_bound, gains.gamma(), gains.k()
            );
            Ok(())
        })?;
        prop_assert!(steps > 1000, "the run stopped after {steps} steps");
    }

    /// Checks proofs/closed-loop.md §3: |b1 − 1| ≤ (1 − cos α) + (π/2)|sin α| (the proved bound,
    /// from b1 = cos α − m sin α, |m| ≤ π/2) within [`B1_TOL`], at every q_e of the accuracy
    /// domain and its edges at normal distances and at the [`SUBNORMAL_POINTS`]; and along sampled closed-loop runs (3 s, h = 1e-4 s), where by §2
    /// |α_n| ≤ |α_0|e^{−k t_n} + (the `ZohBound` bound) → 0, |b1_n − 1| stays below the bound
    /// at that envelope of α: b1 → 1 at the rate of α.
    #[test]
    fn b1_tends_to_one_as_alpha_vanishes(
        q_e in prop_oneof![error_pose(), normal_edge_error_pose()],
        q0 in pose_in_box(),
        q_r in reference(),
        gains in gains(),
    ) {
        for q_e in core::iter::once(q_e).chain(SUBNORMAL_POINTS.iter().map(subnormal_point)) {
            let z = circle::eval(&q_e);
            prop_assert!(
                (z.b1 - 1.0).abs() <= b1_bound(z.alpha) + B1_TOL,
                "b1 = {} at α = {} ({q_e:?})", z.b1, z.alpha
            );
        }
        let law = PointLaw::new(gains, q_r);
        simulate(&law, q0, |s| {
            let gap = (s.z.b1 - 1.0).abs();
            prop_assert!(gap <= b1_bound(s.z.alpha) + B1_TOL, "t = {}: b1 = {} at α = {}", s.t, s.z.b1, s.z.alpha);
            let envelope = s.alpha_want.abs() + s.alpha_bound;
            prop_assert!(
                gap <= b1_bound_within(envelope) + B1_TOL,
                "t = {}: |b1 − 1| = {gap:e} above the bound {:e} at the envelope |α| ≤ {envelope:e}",
                s.t, b1_bound_within(envelope)
            );
            Ok(())
        })?;
    }
}

// ---------------------------------------------------------------------------------------------
// §4 Command bounds.

/// Relative slack on the bounds of §4 for the rounding of the computed b1, b2·a and the
/// products. Derived: b1 is within 1e-12·S_b1 < 4e-12 of its value (proofs/circle-map.md §5),
/// so |b1| ≤ B + 4e-12; b2_a = 2s·q·cross with q ≤ (π/2)(1 + 3u) and |cross| ≤ 1 + 6u (the
/// cross product of a rounded unit vector and a rounded unit vector), so |b2_a| ≤ π(1 + 6ε);
/// the products add ≤ 3u. Then |v| ≤ γB|a|(1 + 3e-12) and |ω| ≤ (γBπ + kπ)(1 + 3e-12):
/// 1e-11 covers both.
const BOUND_SLACK: f64 = 1e-11;

proptest! {
    /// Checks proofs/closed-loop.md §4: |v| ≤ γ·√(1 + π²/4)·|a| and
    /// |ω| ≤ γ·√(1 + π²/4)·π + k·π over the accuracy domain and its edges at normal distances
    /// and at the [`SUBNORMAL_POINTS`], with the rounding slack [`BOUND_SLACK`].
    #[test]
    fn commands_are_bounded(q_e in prop_oneof![error_pose(), normal_edge_error_pose()], gains in gains()) {
        for q_e in core::iter::once(q_e).chain(SUBNORMAL_POINTS.iter().map(subnormal_point)) {
            check_command_bounds(&q_e, &gains)?;
        }
    }
}

/// The bounds of §4 at q_e (see `commands_are_bounded`).
fn check_command_bounds(q_e: &ErrorPose<f64>, gains: &Gains<f64>) -> Result<(), TestCaseError> {
    let z = circle::eval(q_e);
    let u = law::point_command(gains, &z);
    let (gamma, k) = (gains.gamma(), gains.k());
    let v_max = gamma * B1_MAX * z.a.abs();
    let omega_max = gamma * B1_MAX * PI + k * PI;
    // A subnormal v (subnormal a) is rounded absolutely, by ≤ UNDERFLOW/2 in v and in v_max.
    prop_assert!(
        u.v.abs() <= v_max * (1.0 + BOUND_SLACK) + UNDERFLOW,
        "|v| = {:e} > {v_max:e} at {q_e:?}; map {z:?}",
        u.v.abs()
    );
    prop_assert!(
        u.omega.abs() <= omega_max * (1.0 + BOUND_SLACK),
        "|ω| = {:e} > {omega_max:e} at {q_e:?}",
        u.omega.abs()
    );
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// §1 Gains.

/// Checks proofs/closed-loop.md §1 (assumption γ, k > 0): `Gains::new` rejects zero (either
/// sign), negative, NaN and infinite values of each gain, reporting γ first and the rejected
/// value itself, in f64 and f32; it accepts every positive finite value, subnormal to MAX.
#[test]
fn gains_reject_non_positive_and_non_finite() {
    let bad = [
        0.0,
        -0.0,
        -1.0,
        -f64::MAX,
        -5e-324,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    // Exact: the error carries the rejected value; NaN is compared by is_nan, zero by its sign.
    let same = |got: f64, want: f64| {
        (got.is_nan() && want.is_nan())
            || (got == want && got.is_sign_negative() == want.is_sign_negative())
    };
    for &g in &bad {
        match Gains::new(g, 1.0) {
            Err(GainsError::Gamma { gamma }) => {
                assert!(same(gamma, g), "γ = {g}: reported {gamma}")
            }
            other => panic!("γ = {g}: {other:?}"),
        }
        match Gains::new(1.0, g) {
            Err(GainsError::K { k }) => assert!(same(k, g), "k = {g}: reported {k}"),
            other => panic!("k = {g}: {other:?}"),
        }
        // Both bad: γ is reported.
        assert!(matches!(Gains::new(g, g), Err(GainsError::Gamma { .. })));
        let g32 = g as f32;
        match Gains::new(g32, 1.0f32) {
            Err(GainsError::Gamma { gamma }) => {
                assert!(same(gamma, f64::from(g32)), "γ = {g32}: reported {gamma}")
            }
            other => panic!("γ = {g32} (f32): {other:?}"),
        }
        match Gains::new(1.0f32, g32) {
            Err(GainsError::K { k }) => assert!(same(k, f64::from(g32)), "k = {g32}: reported {k}"),
            other => panic!("k = {g32} (f32): {other:?}"),
        }
    }
    // -5e-324 as f32 is −0, still rejected; f32 values beyond its range are ±∞, also rejected.
    assert!(matches!(
        Gains::new(-1e-45f32, 1.0),
        Err(GainsError::Gamma { .. })
    ));
    for &g in &[5e-324, f64::MIN_POSITIVE, 1e-300, 1.0, 1e300, f64::MAX] {
        let gains = Gains::new(g, g).unwrap_or_else(|e| panic!("{g} rejected: {e}"));
        assert_eq!((gains.gamma(), gains.k()), (g, g));
    }
    for &g in &[f32::from_bits(1), f32::MIN_POSITIVE, 1.0, f32::MAX] {
        assert!(Gains::new(g, g).is_ok(), "{g} (f32) rejected");
    }
    assert_eq!(
        Gains::new(0.0, f64::NAN).unwrap_err().to_string(),
        "gain gamma must be finite and > 0, got 0"
    );
}

// ---------------------------------------------------------------------------------------------
// §1 Differential: a literal transcription of eqs. (2)–(15).

/// The command of eqs. (2)–(15) transcribed literally, unoptimised, in the paper's β form:
/// eq. (2)–(3) error frame, (6) θ_d = 2 arctan(y_e/x_e), (7) a = (x_e² + y_e²)/y_e·arctan(β),
/// (8) α = e − 2πn(e) into (−π, π], corrected eq. (12) for b1 (proofs/ERRATA.md E1), (13) for b2,
/// (14) v = −γ b1 a, (15) ω = −b2 v − kα. Valid only off both axes.
fn literal_command(q: &Pose<f64>, q_r: &Pose<f64>, gamma: f64, k: f64) -> (f64, f64, f64) {
    let (c_r, s_r) = (q_r.theta.cos(), q_r.theta.sin());
    let x_e = c_r * (q.x - q_r.x) + s_r * (q.y - q_r.y);
    let y_e = -s_r * (q.x - q_r.x) + c_r * (q.y - q_r.y);
    let theta_e = q.theta - q_r.theta;
    let beta = y_e / x_e;
    let theta_d = 2.0 * (y_e / x_e).atan();
    let a = (x_e * x_e + y_e * y_e) / y_e * (y_e / x_e).atan();
    let e = theta_e - theta_d;
    let n = ((e - PI) / (2.0 * PI)).ceil();
    let alpha = e - 2.0 * PI * n;
    let b1 = theta_e.cos() * (theta_d / beta - 1.0)
        + theta_e.sin() * (theta_d / 2.0 * (1.0 - 1.0 / (beta * beta)) + 1.0 / beta);
    let b2 = theta_e.cos() * 2.0 * beta / ((1.0 + beta * beta) * x_e)
        - theta_e.sin() * 2.0 / ((1.0 + beta * beta) * x_e);
    let v = -gamma * b1 * a;
    let omega = -b2 * v - k * alpha;
    (v, omega, a)
}

/// Agreement of `PointLaw::command` with [`literal_command`] in v, for |β| in [1e-2, 1e2]: |Δv|
/// relative to γ·B·|a| (the scale of §4). Measured (LAW_MEASURE=1 prints every case): worst
/// 1.38e-14 over three runs of PROPTEST_CASES=20000; set to 10× that.
const LITERAL_TOL_V: f64 = 1.4e-13;

/// As [`LITERAL_TOL_V`] for ω, relative to γ·B·π + k·π (the scale of §4). Measured: worst
/// 8.6e-15 over the same three runs of 20 000 cases; set to about 10× that.
const LITERAL_TOL_OMEGA: f64 = 9e-14;

proptest! {
    /// Checks proofs/closed-loop.md §1: `PointLaw::raw_command` agrees with a literal transcription
    /// of eqs. (2)–(15) (corrected eq. (12), the β forms of eqs. (7), (13)) within
    /// [`LITERAL_TOL_V`], [`LITERAL_TOL_OMEGA`] of the §4 scales, for |β| = |y_e/x_e| in [1e-2, 1e2], where the literal
    /// forms are accurate, ρ in the accuracy domain and the reference anywhere in the box.
    #[test]
    fn point_law_matches_literal_equations(
        q_e in error_pose_with_ratio(1e-2..=1e2),
        q_r in pose_in_box(),
        gains in gains(),
    ) {
        let q = from_error_frame(&q_e, &q_r);
        let law = PointLaw::new(gains, q_r);
        let u = law.raw_command(&q);
        let (gamma, k) = (gains.gamma(), gains.k());
        let (v, omega, a) = literal_command(&q, &q_r, gamma, k);
        let ev = (u.v - v).abs() / (gamma * B1_MAX * a.abs());
        let ew = (u.omega - omega).abs() / (gamma * B1_MAX * PI + k * PI);
        if std::env::var_os("LAW_MEASURE").is_some() {
            eprintln!("measure {ev:e} {ew:e}");
        }
        prop_assert!(ev <= LITERAL_TOL_V, "v = {:e}, literal {v:e}: {ev:e} at {q:?} towards {q_r:?}", u.v);
        prop_assert!(ew <= LITERAL_TOL_OMEGA, "ω = {:e}, literal {omega:e}: {ew:e} at {q:?} towards {q_r:?}", u.omega);
    }
}
