//! The Section III sequencer (proofs/sequencer.md): the cubic and terminal profiles, the rest
//! legs, arrival, the sampled switching rule, the bounds of Theorem 1 and the speed at a switch,
//! and the printed forms of eq. (26), Theorem 1 and the deviation bound that fail
//! (proofs/ERRATA.md §E2–§E4).
//!
//! Runs are sampled with a zero-order hold: at each sample `Sequencer::step` sees the exact pose,
//! and `Pose::advance` moves the cart exactly for the held command (proofs/kinematics.md §2).
//! The trajectory-level properties run fewer proptest cases than the default (each case simulates
//! whole paths, 10⁴–10⁶ samples); `PROPTEST_CASES` overrides.

mod common;

use common::fixtures::{corridor, corridor_gains};
use common::strategies::*;
use common::theorem::{BOUND_SLACK, check_theorem_1};
use common::user_loop::UserLoop;
use core::f64::consts::{FRAC_PI_2, PI};
use core::ops::RangeInclusive;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::path::Profile;
use sordalen::sequencer::{Config, Event, Phase, Switch, cubic};
use sordalen::{
    Command, ErrorPose, Gains, Hybrid, Path, Pose, Sequencer, Step, Waypoint, circle, error_frame,
    wrap_angle,
};

const EPS: f64 = f64::EPSILON;

/// The sample period of the "continuous" runs [s]: 1 kHz, as in the paper's example.
const H_FINE: f64 = 1e-3;

/// The coarse sample periods [s] of §5: at 0.05 s and 0.1 s one step of the corridor (0.5 m/s)
/// exceeds 2ε = 0.02 m, and on generated paths (|v| ≤ 1 m/s, ε ≤ 0.01 m) already at 0.02 s.
const H_COARSE: [f64; 3] = [0.02, 0.05, 0.1];

/// Trajectory-level proptest cases. Each case simulates whole generated paths, 10⁴ to 10⁶
/// samples (at 10 kHz for §8), about 25 ms per case and property in the test profile against
/// ~10 µs for a pointwise case; 64 cases keep the whole file near 5 s. `PROPTEST_CASES`
/// overrides (3000 cases of every property passed, in 320 s).
const TRAJECTORY_CASES: u32 = 64;

/// The simulated time after which a run that has not arrived fails [s]. Derived for the generated
/// domain: each leg needs at most dwell + τ_f + ℑ + a feedback tail (τ_f ≤ 2·3/0.1 = 60 s with a
/// stop, T ≤ 2 s, ℑ = 1 s, the tail ~ ln(1/ε)/(γ·b1²) < 20 s): < 85 s per leg, five legs; the
/// terminal leg converges at the rate γ(1 − δe^{−λτ}) ≥ γ(1 − δ) = |v_{n−1}|/|d_{n−1}| ≥ 0.1/3, so
/// from 3 m to 1.5e-8 m in < ln(2e8)·30 s ≈ 575 s. 1200 s covers the sum with room.
const T_MAX: f64 = 1200.0;

/// The paper's rules as printed ([`Config::paper`]): this file checks them; tests/profiles.rs
/// checks the default rules.
fn config() -> Config<f64> {
    Config::paper()
}

/// The start of the paper's corridor run.
const CORRIDOR_START: Pose<f64> = Pose::new(0.9, 0.9, 0.5);

/// The circle map of the pose `q` about `target`.
fn map_about(q: &Pose<f64>, target: &Pose<f64>) -> circle::CircleMap<f64> {
    circle::eval(&error_frame(q, target))
}

/// One sample of a sampled run: the time, the pose measured, the sequencer before and after its
/// step, and the step.
struct Sample<'s, 'a> {
    t: f64,
    q: Pose<f64>,
    before: &'s Sequencer<'a, f64>,
    after: &'s Sequencer<'a, f64>,
    step: Step<f64>,
}

/// The end of a sampled run.
struct RunEnd<'a> {
    seq: Sequencer<'a, f64>,
    q: Pose<f64>,
    t: f64,
}

/// Runs the sequencer on `path` from `q0` with the sample period `h` for samples t_j = j·h up to
/// `t_end` (or, with `until_arrived`, until the first sample that reports `Arrived`), holding each
/// command for h, and calls `visit` at every sample.
fn run<'a>(
    path: Path<'a, f64>,
    q0: Pose<f64>,
    h: f64,
    t_end: f64,
    until_arrived: bool,
    mut visit: impl FnMut(&Sample<'_, 'a>) -> Result<(), TestCaseError>,
) -> Result<RunEnd<'a>, TestCaseError> {
    let mut seq = Sequencer::new(path, config()).expect("the default configuration is valid");
    let mut user = UserLoop::new(&mut seq, q0, h);
    loop {
        let (t, q) = (user.t_next(), user.pose());
        if t > t_end {
            let seq = *user.controller();
            return Ok(RunEnd { seq, q, t });
        }
        let before = *user.controller();
        let step = user.sample().step;
        visit(&Sample {
            t,
            q,
            before: &before,
            after: user.controller(),
            step,
        })?;
        if until_arrived && step.phase == Phase::Arrived {
            let seq = *user.controller();
            return Ok(RunEnd { seq, q, t });
        }
    }
}

/// The pose p_1 of a path, as a start exactly on it.
fn first_pose(path: &Path<'_, f64>) -> Pose<f64> {
    path.pose(1).expect("a path has p_1")
}

// ---------------------------------------------------------------------------------------------
// §1 The cubic.

/// Rounding of `cubic(v_prev, v_next, s)` relative to max(|v_prev|, |v_next|). Derived: the
/// increment fl(fl(fl(fl(Δv)·s)·s)·fl(3 − 2s)) carries five roundings (relative 5u of
/// |Δv|·(3s² − 2s³) ≤ |Δv|), the sum one more (u of |v|); with the same signs |Δv| and |v| are at
/// most the max: 6u = 3ε. 4ε leaves room.
const CUBIC_ROUNDING: f64 = 4.0 * EPS;

/// The step [in s = τ/τ_f] of the one-sided differences at the ends of the cubic: 2^−14, so
/// s = h and 1 − h are exact. Truncation: v(h) − v(0) = Δv·h²(3 − 2h) and v(1) − v(1 − h) =
/// Δv·h²(3 − 2h), so a flat end gives a difference quotient ≤ 3|Δv|h; rounding adds
/// 2·CUBIC_ROUNDING·max/h ≈ 1.5e-11·max.
const END_STEP: f64 = 1.0 / 16384.0;

/// Simpson panels over [0, 1] (a power of two, so the nodes j/(2N) are exact). Simpson's rule is
/// exact for polynomials of degree ≤ 3 (its error term has f⁗ = 0), so the quadrature of the
/// cubic errs by rounding only: each of the 2N + 1 values by ≤ CUBIC_ROUNDING·max, the weighted
/// sum (weights summing to 1) by ≤ (2N + 2)u of the sum of |terms| ≤ max.
const SIMPSON_PANELS: u32 = 16;

/// Speeds of the profile tests [m/s], magnitudes.
const PROFILE_SPEED: RangeInclusive<f64> = 0.01..=2.0;

/// Speeds (v_prev, v_next) of one sign, not both zero, either possibly zero.
fn same_sign_speeds() -> impl Strategy<Value = (f64, f64)> {
    let pair = prop_oneof![
        2 => (PROFILE_SPEED, PROFILE_SPEED),
        1 => (Just(0.0), PROFILE_SPEED),
        1 => (PROFILE_SPEED, Just(0.0)),
    ];
    (pair, sign()).prop_map(|((a, b), s)| (s * a, s * b))
}

/// A three-pose path whose leg 2 is the arc of length `length` and turn `turn` from p_1 = 0,
/// driven in the direction of the speeds (v1, v2), then a straight terminal leg of the same
/// length; γ exceeds the terminal bound |v2|/length, ε = length/100.
fn arc_leg(
    v1: f64,
    v2: f64,
    length: f64,
    turn: f64,
) -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
    let sigma = if v1 + v2 > 0.0 { 1.0 } else { -1.0 };
    let poses = path_poses(
        Pose::new(0.0, 0.0, 0.0),
        &[(sigma, length, turn), (sigma, length, 0.0)],
    );
    let eps = length / 100.0;
    let waypoints = vec![
        Waypoint::new(poses[0], v1, eps),
        Waypoint::new(poses[1], v2, eps),
    ];
    let gains = Gains::new(1.0 + 2.0 * v2.abs() / length, 1.0).expect("valid gains");
    (waypoints, poses[2], gains)
}

/// Checks proofs/sequencer.md §1: the cubic of eq. (19) runs from v_{i−1} at s = 0 to v_i at
/// s = 1 with zero slope at both ends, is monotone (so |v| ≤ max(|v_{i−1}|, |v_i|)), and over the
/// τ_f of `Path::leg` (eq. (20)) covers the distance −d_{i−1}.
#[test]
fn cubic_has_flat_ends_and_covers_the_leg() {
    let domain = (
        same_sign_speeds(),
        log_uniform(0.01..=100.0),
        -LEG_TURN_MAX..=LEG_TURN_MAX,
    );
    proptest!(|(((v1, v2), length, turn) in domain)| {
        let (waypoints, goal, gains) = arc_leg(v1, v2, length, turn);
        let path = Path::new(&waypoints, goal, gains).expect("a valid arc leg");
        let leg = path.leg(2).expect("leg 2");
        let Profile::Cubic { tau_f } = leg.profile else {
            return Err(TestCaseError::fail(format!("leg 2 is not a cubic: {leg:?}")));
        };
        prop_assert_eq!((leg.v_prev, leg.v_next), (v1, v2));
        let max = v1.abs().max(v2.abs());
        let dv = v2 - v1;
        let round = CUBIC_ROUNDING * max;

        // End values: at s = 0 the increment is 0·… = 0 exactly, so v = v_prev exactly.
        prop_assert_eq!(cubic(v1, v2, 0.0), v1);
        prop_assert!((cubic(v1, v2, 1.0) - v2).abs() <= round, "v(τ_f) = {} ≠ {v2}", cubic(v1, v2, 1.0));

        // Flat ends.
        let slope_tol = 3.0 * dv.abs() * END_STEP + 2.0 * round / END_STEP;
        let start_slope = (cubic(v1, v2, END_STEP) - cubic(v1, v2, 0.0)) / END_STEP;
        let end_slope = (cubic(v1, v2, 1.0) - cubic(v1, v2, 1.0 - END_STEP)) / END_STEP;
        prop_assert!(start_slope.abs() <= slope_tol, "dv/ds(0) ≈ {start_slope:e} (tol {slope_tol:e})");
        prop_assert!(end_slope.abs() <= slope_tol, "dv/ds(1) ≈ {end_slope:e} (tol {slope_tol:e})");

        // Monotone and bounded, on a grid of exact nodes.
        let grid = 1024;
        let mut last = cubic(v1, v2, 0.0);
        for j in 1..=grid {
            let v = cubic(v1, v2, f64::from(j) / f64::from(grid));
            prop_assert!((v - last) * dv.signum() >= -2.0 * round, "not monotone at s = {j}/{grid}");
            prop_assert!(v.abs() <= max + round, "|v| = {} > max {max}", v.abs());
            last = v;
        }

        // τ_f of eq. (20), and the area by Simpson's rule.
        let d = leg.d;
        prop_assert!(tau_f > 0.0 && d * (v1 + v2) < 0.0, "τ_f = {tau_f}, d = {d}");
        approx::assert_relative_eq!(tau_f, -2.0 * d / (v1 + v2), max_relative = 4.0 * EPS);
        let nodes = 2 * SIMPSON_PANELS;
        let mut sum = 0.0;
        for j in 0..=nodes {
            let w = if j == 0 || j == nodes { 1.0 } else if j % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * cubic(v1, v2, f64::from(j) / f64::from(nodes));
        }
        let area = tau_f * sum / (3.0 * f64::from(nodes));
        let area_tol =
            tau_f * (round + f64::from(2 * nodes + 4) * EPS * max) + 4.0 * EPS * d.abs();
        prop_assert!(
            (area + d).abs() <= area_tol,
            "∫v dτ = {area:e}, −d = {:e}, off by {:e} > {area_tol:e}", -d, (area + d).abs()
        );
    });
}

// ---------------------------------------------------------------------------------------------
// §2 The terminal law.

/// A two-pose path with the straight terminal leg from p_1 = (−σL, 0, 0) to p_2 = 0 at speed
/// v_1 = v; d_1 = −σL exactly (y_e = 0: a = x_e, and the error frame of a θ = 0 reference only
/// subtracts).
fn straight_terminal(
    v: f64,
    length: f64,
    gamma: f64,
) -> (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>) {
    let sigma = v.signum();
    let waypoints = vec![Waypoint::new(
        Pose::new(-sigma * length, 0.0, 0.0),
        v,
        length / 10.0,
    )];
    let gains = Gains::new(gamma, 1.0).expect("valid gains");
    (waypoints, Pose::new(0.0, 0.0, 0.0), gains)
}

/// The circle map on the x axis of the origin at x_e = a, heading 0: a = x_e, θ_d = 0, α = 0,
/// b1 = 1 exactly (proofs/singular-sets.md §1).
fn on_axis(a: f64) -> circle::CircleMap<f64> {
    circle::eval(&ErrorPose::new(a, 0.0, 0.0))
}

/// A terminal leg (v, L) with v = σ·m, and γ = r·m/L for a ratio r on either side of 1 (not within
/// 1% of it, where the test's γ and the code's bound m/L could round either way).
fn terminal_case() -> impl Strategy<Value = (f64, f64, f64)> {
    let ratio = prop_oneof![log_uniform(0.1..=0.99), log_uniform(1.01..=10.0)];
    (PROFILE_SPEED, sign(), log_uniform(0.01..=100.0), ratio)
        .prop_map(|(m, s, length, r)| (s * m, length, r * m / length))
}

/// Checks proofs/sequencer.md §2: δ = 1 + v_{n−1}/(d_{n−1}γ) and λ = v_{n−1}²/((d_{n−1}γ +
/// v_{n−1})d_{n−1}) give v(0) = v_{n−1} and v̇(0) = 0 on the nominal arc (b1 = 1), and
/// γ > −v_{n−1}/d_{n−1} is equivalent to 0 < δ < 1 and λ > 0 (otherwise `Path::new` rejects).
#[test]
fn terminal_law_starts_at_v_prev_with_zero_slope() {
    proptest!(|((v, length, gamma) in terminal_case())| {
        let (waypoints, goal, gains) = straight_terminal(v, length, gamma);
        let d = -v.signum() * length;
        let bound = -v / d;
        let path = match Path::new(&waypoints, goal, gains) {
            Err(e) => {
                prop_assert!(gamma <= bound, "rejected with γ = {gamma} > −v/d = {bound}: {e}");
                prop_assert!(matches!(e, sordalen::PathError::TerminalGain { .. }), "{e:?}");
                // ... and there the formula's δ is not positive.
                prop_assert!(1.0 + v / (d * gamma) <= 0.0);
                return Ok(());
            }
            Ok(path) => path,
        };
        prop_assert!(gamma > bound, "accepted with γ = {gamma} ≤ −v/d = {bound}");
        let leg = path.leg(2).expect("leg 2");
        prop_assert_eq!(leg.d, d);
        let Profile::Terminal { delta, lambda } = leg.profile else {
            return Err(TestCaseError::fail(format!("not a terminal leg: {leg:?}")));
        };
        prop_assert!(delta > 0.0 && delta < 1.0 && lambda > 0.0, "δ = {delta}, λ = {lambda}");
        approx::assert_relative_eq!(delta, 1.0 + v / (d * gamma), max_relative = 4.0 * EPS);
        // λ is formed as r·(r/(γ + r)) with r = v/d (no overflow where v² would), the oracle as
        // v²/((dγ + v)d): both denominators cancel like dγδ, so each has relative error of a few
        // u/δ, and they agree to 8u(1 + 1/δ).
        approx::assert_relative_eq!(
            lambda,
            v * v / ((d * gamma + v) * d),
            max_relative = 8.0 * EPS * (1.0 + 1.0 / delta)
        );

        // Conditioning of the rounding: δ = 1 + v/(dγ) is formed by cancellation when δ is small
        // (absolute error ≤ 2u, relative 2u/δ), λ's denominator dγ + v = dγδ likewise, and 1 − δ
        // inherits δ's absolute error (relative 2u/(1 − δ)). Each quantity below is a product of
        // a few of these: relative error ≤ (a few u)·cond.
        let cond = 1.0 / delta + 1.0 / (1.0 - delta);

        // v(0) from the sequencer at the start of the leg, on the nominal arc.
        let mut seq = Sequencer::new(path, config()).expect("valid configuration");
        seq.advance_index(0.0, &seq.target());
        let v0 = seq.evaluate(0.0, &on_axis(d)).command.v;
        prop_assert!((v0 - v).abs() <= 4.0 * EPS * cond * v.abs(), "v(0) = {v0} ≠ v_(n−1) = {v}");

        // v̇(0) = −γ[v(0)(1 − δ) + dδλ] = γd[γ(1 − δ)² − δλ] = 0, with the code's δ and λ.
        let scale = gamma * (1.0 - delta).powi(2);
        let residual = (scale - delta * lambda).abs();
        prop_assert!(residual <= 8.0 * EPS * cond * scale, "γ(1−δ)² − δλ = {residual:e} of {scale:e}");

        // The same along the closed loop: a(τ) on the nominal arc is the corrected eq. (26)
        // (ERRATA.md §E2), v(τ) = ȧ(τ). With g(τ) = ln(a/d), |g'| ≤ γ, |g''| ≤ γδλ, |g'''| ≤ γδλ²,
        // so |v̈| = |a⃛| ≤ M = |d|(γ³ + 3γ²δλ + γδλ²) and the forward difference over h is within
        // M·h/2 of v̇(0), plus 2·err(v)/h of rounding; h balances the two.
        let arc = |tau: f64| d * (-gamma * tau + gamma * delta / lambda * (1.0 - (-lambda * tau).exp())).exp();
        let m = d.abs() * (gamma.powi(3) + 3.0 * gamma * gamma * delta * lambda + gamma * delta * lambda * lambda);
        let err_v = 4.0 * EPS * cond * v.abs();
        let h = (4.0 * err_v / m).sqrt();
        let slope = (seq.evaluate(h, &on_axis(arc(h))).command.v - v0) / h;
        let slope_tol = m * h / 2.0 + 2.0 * err_v / h;
        // The slope is small against the terms that cancel in it, γ|v|(1 − δ) each.
        prop_assert!(slope_tol < 1e-3 * gamma * v.abs() * (1.0 - delta), "the test cannot resolve v̇(0)");
        prop_assert!(slope.abs() <= slope_tol, "v̇(0) ≈ {slope:e} (tol {slope_tol:e})");
    });
}

/// The right-hand side of eq. (25) with b1 = 1: ȧ = −γa(1 − δe^{−λt}).
fn eq_25(gamma: f64, delta: f64, lambda: f64, t: f64, a: f64) -> f64 {
    -gamma * a * (1.0 - delta * (-lambda * t).exp())
}

/// Eq. (25) integrated by the classical RK4 with `steps` steps over [0, t_end]: a at every step.
fn rk4_eq_25(gamma: f64, delta: f64, lambda: f64, a0: f64, t_end: f64, steps: u32) -> Vec<f64> {
    let h = t_end / f64::from(steps);
    let f = |t: f64, a: f64| eq_25(gamma, delta, lambda, t, a);
    let mut out = Vec::with_capacity(steps as usize + 1);
    let mut a = a0;
    out.push(a);
    for j in 0..steps {
        let t = f64::from(j) * h;
        let k1 = f(t, a);
        let k2 = f(t + h / 2.0, a + h / 2.0 * k1);
        let k3 = f(t + h / 2.0, a + h / 2.0 * k2);
        let k4 = f(t + h, a + h * k3);
        a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        out.push(a);
    }
    out
}

/// RK4 steps of the coarse solution; the reference uses twice as many.
const RK4_STEPS: u32 = 4096;

/// Checks proofs/ERRATA.md §E2: the solution of eq. (25) with b1 = 1 and the δ, λ of `Path::leg`
/// is a(0)·exp(−γt + (γδ/λ)(1 − e^{−λt})); the printed eq. (26), a(0)·exp(−{γt + (γδ/λ)(1 −
/// e^{−λt})}), is off by far more than the integrator's error.
///
/// The integrator's error is estimated by step doubling: RK4 is fourth order, so the error of
/// the fine solution is ≈ |fine − coarse|/15; the tolerance takes the whole |fine − coarse|, plus
/// the rounding of 2·4096 steps (≤ 10u each, relative).
#[test]
fn terminal_arc_length_has_the_corrected_closed_form() {
    let domain = (
        PROFILE_SPEED,
        sign(),
        log_uniform(0.01..=100.0),
        0.05..=0.95_f64,
    );
    proptest!(|((m, s, length, delta_wanted) in domain)| {
        let v = s * m;
        let gamma = m / length / (1.0 - delta_wanted);
        let (waypoints, goal, gains) = straight_terminal(v, length, gamma);
        let path = Path::new(&waypoints, goal, gains).expect("γ > −v/d by construction");
        let leg = path.leg(2).expect("leg 2");
        let Profile::Terminal { delta, lambda } = leg.profile else {
            return Err(TestCaseError::fail(format!("not a terminal leg: {leg:?}")));
        };
        let a0 = leg.d;
        let t_end = 10.0 / gamma;
        let coarse = rk4_eq_25(gamma, delta, lambda, a0, t_end, RK4_STEPS);
        let fine = rk4_eq_25(gamma, delta, lambda, a0, t_end, 2 * RK4_STEPS);
        let corrected = |t: f64| a0 * (-gamma * t + gamma * delta / lambda * (1.0 - (-lambda * t).exp())).exp();
        let printed = |t: f64| a0 * (-(gamma * t + gamma * delta / lambda * (1.0 - (-lambda * t).exp()))).exp();
        let (mut worst_corrected, mut worst_printed, mut worst_tol) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (j, &a_coarse) in coarse.iter().enumerate() {
            let t = t_end * (j as f64) / f64::from(RK4_STEPS);
            let a = fine[2 * j];
            let tol = (a - a_coarse).abs() + 20.0 * f64::from(2 * RK4_STEPS) * EPS * a.abs();
            let off = (corrected(t) - a).abs();
            prop_assert!(off <= tol, "corrected eq. (26) off by {off:e} > {tol:e} at t = {t}");
            worst_corrected = worst_corrected.max(off / a0.abs());
            worst_printed = worst_printed.max((printed(t) - a).abs() / a0.abs());
            worst_tol = worst_tol.max(tol / a0.abs());
        }
        prop_assert!(
            worst_printed > 1e3 * worst_tol,
            "printed eq. (26) off by only {worst_printed:e} of a(0) (integrator tol {worst_tol:e})"
        );
        prop_assert!(worst_corrected <= worst_tol);
    });
}

// ---------------------------------------------------------------------------------------------
// §3 Choices where the paper is open.

/// Checks proofs/sequencer.md §3: λ of eq. (22) defaults to 1.0 s⁻¹, ℑ of eq. (21) to 1.0 s, and
/// both arrival tolerances to √ε of the float type (1.5e-8 in f64).
#[test]
fn defaults_are_documented_values() {
    // Exact: the defaults are the literals 1 and the square root of the type's epsilon.
    let c = Config::<f64>::default();
    assert_eq!(c.lambda_start, 1.0);
    assert_eq!(c.overrun, 1.0);
    assert_eq!(c.arrival_distance, f64::EPSILON.sqrt());
    assert_eq!(c.arrival_heading, f64::EPSILON.sqrt());
    approx::assert_relative_eq!(c.arrival_distance, 1.5e-8, max_relative = 0.01);
    let c = Config::<f32>::default();
    assert_eq!(c.lambda_start, 1.0);
    assert_eq!(c.overrun, 1.0);
    assert_eq!(c.arrival_distance, f32::EPSILON.sqrt());
    assert_eq!(c.arrival_heading, f32::EPSILON.sqrt());
}

/// Relative rounding allowed between the sequencer's feedback speed and the test's transcription
/// −(γ·b1·f)·a of the same map: the sequencer forms −(γ·f)·(b1·a), three roundings each way
/// (≤ 3u each, so ≤ 6u = 3ε apart), and f = 1 − e^{−λτ} is the same expression in both (e^x to
/// an ulp). 8ε covers it with room.
const LAW_ROUNDING: f64 = 8.0 * EPS;

/// Checks proofs/sequencer.md §3: at a stop with a stand-still T the sequencer holds v = 0 (the
/// cart does not move) for T, to within one sample, and then leaves; a rest-to-rest leg after a
/// stand-still is driven by v = −γ b1 a (1 − e^{−λτ}) (`Phase::Approach`) and arrives, and so
/// is the last leg entered at rest (`Profile::TerminalFromRest`).
///
/// The corridor with a 1 s stand-still at p_1 before the cubic to p_2, a stop with a 2 s
/// stand-still at p_3 and another with 1.5 s at p_4 (so legs 4 and 5 are rest to rest), and a
/// stop at p_5 before the terminal leg.
#[test]
fn stand_still_holds_then_leaves() {
    let (mut waypoints, goal) = corridor();
    // (waypoint, stand-still T, the phase after it)
    let dwells = [
        (1, 1.0, Phase::Transit),
        (3, 2.0, Phase::Approach),
        (4, 1.5, Phase::Approach),
    ];
    for (i, dwell, _) in dwells {
        waypoints[i - 1].v = 0.0;
        waypoints[i - 1].dwell = dwell;
    }
    waypoints[4].v = 0.0;
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("a valid path");
    assert!(
        matches!(path.leg(2).unwrap().profile, Profile::Cubic { .. }),
        "{:?}",
        path.leg(2)
    );
    assert!(
        matches!(path.leg(4).unwrap().profile, Profile::Approach),
        "{:?}",
        path.leg(4)
    );
    assert!(
        matches!(path.leg(5).unwrap().profile, Profile::Approach),
        "{:?}",
        path.leg(5)
    );
    assert!(
        matches!(path.leg(6).unwrap().profile, Profile::TerminalFromRest),
        "{:?}",
        path.leg(6)
    );
    let (gamma, lambda) = (gains.gamma(), config().lambda_start);
    let h = H_FINE;

    // Per leg with a stand-still: (first, last) StandStill sample times, the pose there, and the
    // phase of the sample after the last.
    let mut stand: std::collections::BTreeMap<usize, (f64, f64, Pose<f64>, Option<Phase>)> =
        std::collections::BTreeMap::new();
    let mut approach_samples = 0;
    let mut terminal_samples = 0;
    let mut last_phase = Phase::Start;
    let end = run(path, CORRIDOR_START, h, T_MAX, true, |s| {
        let index = s.step.index;
        if last_phase == Phase::StandStill
            && s.step.phase != Phase::StandStill
            && let Some(entry) = stand.get_mut(&s.before.index())
        {
            entry.3.get_or_insert(s.step.phase);
        }
        last_phase = s.step.phase;
        match s.step.phase {
            Phase::StandStill => {
                // v = 0 exactly: the profile value 0 is passed through unchanged.
                prop_assert_eq!(
                    s.step.command.v,
                    0.0,
                    "moving at t = {} in a stand-still",
                    s.t
                );
                let entry = stand.entry(index).or_insert((s.t, s.t, s.q, None));
                prop_assert!(entry.3.is_none(), "a second stand-still on leg {index}");
                // The cart does not move: advance with v = 0 adds 0·… = 0 to x and y.
                prop_assert!(
                    s.q.x == entry.2.x && s.q.y == entry.2.y,
                    "moved during the stand-still"
                );
                prop_assert_eq!(
                    entry.0,
                    s.after.switch_time(),
                    "the stand-still starts at the switch"
                );
                entry.1 = s.t;
            }
            Phase::Approach | Phase::Terminal => {
                let leg = s.after.leg().expect("a leg");
                let tau = s.t - s.after.switch_time() - leg.dwell;
                let z = map_about(&s.q, &leg.target);
                let want = -(gamma * z.b1 * (1.0 - (-lambda * tau).exp())) * z.a;
                let v = s.step.command.v;
                prop_assert!(
                    (v - want).abs() <= LAW_ROUNDING * want.abs() + 1e-300,
                    "{:?} at t = {}: v = {v:e}, want −γ b1 a (1 − e^(−λτ)) = {want:e}",
                    s.step.phase,
                    s.t
                );
                if s.step.phase == Phase::Approach {
                    prop_assert!(index == 4 || index == 5, "Approach on leg {index}");
                    approach_samples += 1;
                } else {
                    terminal_samples += 1;
                }
            }
            _ => {}
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(
        end.seq.phase(),
        Phase::Arrived,
        "did not arrive by t = {}",
        end.t
    );
    assert!(approach_samples > 0 && terminal_samples > 0);
    assert_eq!(
        stand.len(),
        dwells.len(),
        "stand-stills on legs {:?}",
        stand.keys()
    );
    for (index, dwell, want) in dwells {
        let leg_index = index + 1;
        let &(first, last, _, next) = stand
            .get(&leg_index)
            .unwrap_or_else(|| panic!("no stand-still on leg {leg_index}"));
        let held = last - first + h;
        assert!(
            (held - dwell).abs() <= h,
            "held v = 0 for {held} s, want {dwell} s ± {h}"
        );
        assert_eq!(next, Some(want), "after the stand-still on leg {leg_index}");
    }
}

// ---------------------------------------------------------------------------------------------
// §4 Arrival.

/// The corridor's settling time [s]: the run arrives at about 34 s at 1 kHz.
const CORRIDOR_SETTLING: f64 = 34.0;

/// The error allowed at the end of the corridor run [m, rad] (the brief's acceptance level; the
/// arrival tolerances themselves are 1.5e-8 and are checked too).
const FINAL_ERROR: f64 = 1e-6;

/// Checks proofs/sequencer.md §4: on the corridor at 1 kHz for ten times its settling time the
/// sequencer arrives (Terminal, then Align, then Arrived, all latched), within the arrival
/// tolerances; during Align v = 0 and |θ_e| decreases, so the heading turns through no more than
/// its error at the start of Align; after arrival the command is exactly zero and the heading
/// never changes.
#[test]
fn corridor_arrives_and_stays_without_spin() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    let cfg = config();
    let mut phases: Vec<Phase> = Vec::new();
    let mut align_entry: Option<f64> = None;
    let mut align_turn = 0.0;
    let mut align_samples = 0u32;
    let mut last_theta_e: Option<f64> = None;
    let mut arrived_pose: Option<Pose<f64>> = None;
    let mut after_arrival_turn = 0.0;
    let mut prev_theta: Option<f64> = None;
    let end = run(
        path,
        CORRIDOR_START,
        H_FINE,
        10.0 * CORRIDOR_SETTLING,
        false,
        |s| {
            let phase = s.step.phase;
            if phases.last() != Some(&phase) {
                phases.push(phase);
            }
            let theta_e = wrap_angle(s.q.theta - goal.theta);
            if let Some(p) = prev_theta {
                let turn = wrap_angle(s.q.theta - p).abs();
                match (align_entry.is_some(), arrived_pose.is_some()) {
                    (_, true) => after_arrival_turn += turn,
                    (true, false) => align_turn += turn,
                    _ => {}
                }
            }
            prev_theta = Some(s.q.theta);
            match phase {
                Phase::Align => {
                    prop_assert_eq!(s.step.command.v, 0.0);
                    align_entry.get_or_insert(theta_e.abs());
                    if let Some(last) = last_theta_e {
                        prop_assert!(
                            theta_e.abs() <= last.abs() + 4.0 * EPS * PI,
                            "|θ_e| grew in Align"
                        );
                    }
                    last_theta_e = Some(theta_e);
                    align_samples += 1;
                }
                Phase::Arrived => {
                    // Exactly zero: the arrived sequencer returns `Command::default()`.
                    prop_assert_eq!(s.step.command, Command { v: 0.0, omega: 0.0 });
                    let at = *arrived_pose.get_or_insert(s.q);
                    // Exactly still: advance with v = ω = 0 adds 0 to x, y and θ.
                    prop_assert!(s.q == at, "moved after arrival: {:?} → {:?}", at, s.q);
                }
                _ => prop_assert!(
                    arrived_pose.is_none() && align_entry.is_none(),
                    "left Align/Arrived"
                ),
            }
            Ok(())
        },
    )
    .unwrap();
    assert_eq!(phases.last(), Some(&Phase::Arrived), "phases {phases:?}");
    let n = phases.len();
    assert_eq!(
        &phases[n - 3..],
        &[Phase::Terminal, Phase::Align, Phase::Arrived],
        "phases {phases:?}"
    );
    let e = error_frame(&end.q, &goal);
    let distance = e.x_e.hypot(e.y_e);
    assert!(
        distance <= cfg.arrival_distance,
        "arrived {distance:e} m from p_n"
    );
    assert!(
        e.theta_e.abs() <= cfg.arrival_heading,
        "arrived with θ_e = {:e}",
        e.theta_e
    );
    assert!(distance < FINAL_ERROR && e.theta_e.abs() < FINAL_ERROR);
    assert_eq!(after_arrival_turn, 0.0, "the heading changed after arrival");
    // During Align each sample turns by −kθ_e·h towards θ_n and |θ_e| shrinks by the factor
    // 1 − kh, so the turns add up to at most |θ_e| at entry; each θ update rounds by ≤ 2 ulps of π.
    let entry = align_entry.expect("an Align phase");
    let bound = entry + f64::from(align_samples) * 4.0 * EPS * PI;
    assert!(
        align_turn <= bound,
        "turned {align_turn:e} rad in Align, entry error {entry:e}"
    );
}

// ---------------------------------------------------------------------------------------------
// §5 Sampled use.

/// How far σ·x_e about a passed waypoint may fall below its value at the switch [m], per unit of
/// the coordinate scale C (the largest coordinate magnitude of the cart and the waypoint, ≥ 1 m).
/// Derived: x_e = cos θ_i·dx + sin θ_i·dy rounds dx, dy, the two products and the sum (≤ 3u·C
/// per difference and ≤ 2u·2C for the rest, < 4ε·C), so a difference of two values errs by
/// < 8ε·C. On the nominal arc the motion never brings σ·x_e back below its switch value (see
/// `check_sampled_run`): the tolerance is rounding only, with a factor 4 of room.
const NEVER_BACK_ROUNDING: f64 = 32.0 * EPS;

/// What one sampled run saw.
#[derive(Debug, Default)]
struct SwitchLog {
    reached: usize,
    crossed: usize,
    indices: Vec<usize>,
}

/// Runs `path` from `q0` with sample period `h` and checks §5 at every sample: the index
/// advances by one at a switch and only there; a `Reached` switch has |a| ≤ ε_I about the old
/// p_I, a `Crossed` one has the cart on or past the old p_I's y axis (σ·x_e ≥ 0) where it was
/// before it at the previous sample; after the switch away from p_i the cart never moves back
/// towards p_i: σ·x_e about p_i (σ the direction of the new leg) never falls below its value at
/// the switch; and the run arrives.
///
/// Why this measure: the new leg leaves p_i on θ_i, in the direction σ, along an arc of turn
/// |ψ| < π, on which σ·x_e about p_i is R·sin(s/R) ≥ 0 (plus the offset of at most ε_i or one
/// step at which the switch came): it rises, and after a quarter turn falls again, but not below
/// its value at the switch. A cart that turned back towards p_i would cross below it. (σ·a about
/// p_i is not monotone there: beside p_i with a lateral offset y, |a| grows towards (π/2)|y| as
/// |x_e| shrinks below |y|/π, so a falls while the cart moves forward.)
fn check_sampled_run(
    path: Path<'_, f64>,
    q0: Pose<f64>,
    h: f64,
) -> Result<SwitchLog, TestCaseError> {
    let n = path.len();
    let mut log = SwitchLog {
        indices: vec![1],
        ..SwitchLog::default()
    };
    // direction·x_e about the current p_I at the previous sample.
    let mut prev_along: Option<f64> = None;
    // σ·x_e about p_{I−1} at the switch away from it.
    let mut at_switch: Option<f64> = None;
    let end = run(path, q0, h, T_MAX, true, |s| {
        let (old, new) = (s.before.index(), s.after.index());
        match s.step.switch {
            None => prop_assert_eq!(new, old, "the index moved without a switch at t = {}", s.t),
            Some(kind) => {
                prop_assert_eq!(
                    new,
                    old + 1,
                    "a switch from {} to {} at t = {}",
                    old,
                    new,
                    s.t
                );
                prop_assert!(old < n, "a switch at I = n");
                log.indices.push(new);
                let p_old = path.pose(old).expect("p_I");
                match kind {
                    Switch::Reached => {
                        log.reached += 1;
                        let a = map_about(&s.q, &p_old).a;
                        let eps = path.eps(old).expect("ε_I");
                        prop_assert!(
                            a.abs() <= eps,
                            "Reached with |a| = {a:e} > ε = {eps} at t = {}",
                            s.t
                        );
                    }
                    Switch::Crossed => {
                        log.crossed += 1;
                        let leg = s.before.leg().expect("crossing needs a leg");
                        let along = leg.direction * error_frame(&s.q, &p_old).x_e;
                        prop_assert!(
                            along >= 0.0,
                            "Crossed before the axis (σ·x_e = {along:e}) at t = {}",
                            s.t
                        );
                        prop_assert!(
                            prev_along.is_some_and(|p| p < 0.0),
                            "Crossed at t = {} without being before the axis at the previous sample ({prev_along:?})",
                            s.t
                        );
                    }
                }
                at_switch = None;
            }
        }
        if new >= 2 {
            let leg = s.after.leg().expect("a leg for I ≥ 2");
            let target = path.pose(new).expect("p_I");
            prev_along = Some(leg.direction * error_frame(&s.q, &target).x_e);
            let passed = path.pose(new - 1).expect("p_(I−1)");
            let scale = [s.q.x, s.q.y, passed.x, passed.y]
                .iter()
                .fold(1.0_f64, |m, c| m.max(c.abs()));
            let progress = leg.direction * error_frame(&s.q, &passed).x_e;
            let start = *at_switch.get_or_insert(progress);
            prop_assert!(
                progress >= start - NEVER_BACK_ROUNDING * scale,
                "moved back towards p_{} at t = {}: σ·x_e {start:e} at the switch, now {progress:e} (h = {h})",
                new - 1,
                s.t
            );
        } else {
            prev_along = None;
        }
        Ok(())
    })?;
    prop_assert_eq!(
        end.seq.phase(),
        Phase::Arrived,
        "did not arrive by t = {} (h = {})",
        end.t,
        h
    );
    prop_assert_eq!(&log.indices, &(1..=n).collect::<Vec<_>>());
    Ok(log)
}

/// Checks proofs/sequencer.md §5: at sample periods up to 0.1 s, where a single step crosses the
/// whole ε-neighbourhood of a waypoint, the index still takes every value 1, 2, …, n in order
/// with steps of +1, every `Switch::Crossed` has the cart past the waypoint's y axis in its
/// direction of motion, the cart never moves back towards a waypoint it has passed, and it
/// arrives: on the corridor and on generated paths started at p_1.
#[test]
fn no_waypoint_is_skipped_at_coarse_rates() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    let mut crossed = 0;
    for h in H_COARSE {
        let log = check_sampled_run(path, CORRIDOR_START, h).unwrap();
        crossed += log.crossed;
    }
    assert!(
        crossed > 0,
        "no Crossed switch on the corridor: the crossing rule was not exercised"
    );

    let crossed = core::cell::Cell::new(0);
    proptest!(trajectory_config(), |((waypoints, goal, gains) in valid_path())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
        for h in H_COARSE {
            crossed.set(crossed.get() + check_sampled_run(path, first_pose(&path), h)?.crossed);
        }
    });
    assert!(crossed.get() > 0, "no Crossed switch on generated paths");
}

/// The configuration of the trajectory-level properties: [`TRAJECTORY_CASES`] cases, or
/// `PROPTEST_CASES` when set (`ProptestConfig::with_cases` alone would ignore it), seeded and
/// printing its seed (`common::seeded`).
fn trajectory_config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok());
    common::seeded(ProptestConfig::with_cases(
        cases.unwrap_or(TRAJECTORY_CASES),
    ))
}

/// Checks proofs/sequencer.md §5: at 1 kHz every switch is the paper's, `Switch::Reached` with
/// |a| ≤ ε_I about the old p_I, each waypoint is switched away from exactly once (n − 1 switches),
/// on the corridor and on generated paths; `advance_index` stops at I = n.
#[test]
fn each_switch_happens_once_when_a_is_within_eps() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    let log = check_sampled_run(path, CORRIDOR_START, H_FINE).unwrap();
    assert_eq!((log.reached, log.crossed), (5, 0), "{log:?}");
    // `advance_index` moves I by one up to n and is a no-op there: n − 1 calls from I = 1 reach n.
    let mut seq = Sequencer::new(path, config()).expect("valid configuration");
    for i in 1..path.len() {
        assert_eq!(seq.index(), i);
        seq.advance_index(f64::from(u32::try_from(i).expect("small")), &seq.target());
    }
    let at_n = (seq.index(), seq.leg().copied());
    seq.advance_index(100.0, &seq.target());
    assert_eq!(
        (seq.index(), seq.leg().copied()),
        at_n,
        "advance_index at I = n"
    );

    proptest!(trajectory_config(), |((waypoints, goal, gains) in valid_path())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
        let log = check_sampled_run(path, first_pose(&path), H_FINE)?;
        prop_assert_eq!((log.reached, log.crossed), (path.len() - 1, 0), "{:?}", log);
    });
}

/// The largest |x_e| about p_I at a located crossing event [m]: the event is located to 1e-12 s
/// (src/sim.rs) at |v| ≤ 1 m/s, plus rounding of x_e (< 8ε·C at coordinates ≤ 8 m); 1e-9 m
/// leaves a factor of several hundred, as in tests/simulator.rs.
const CROSSING_X_TOL: f64 = 1e-9;

/// A line p_1 = (0, 0, 0) (ε_1 = 1 m, so a start within it switches at t = 0) → p_2 = (L, 0, 0)
/// → p_3 = (2L, 0, 0), L in [1.5, 3] m (`Path::new` needs L > ε_1), at speed v ≤ 0.8γL (its
/// terminal gain condition), with the gains and ε_2 drawn, and a start up to 0.5 m off the
/// line with any heading: with a small k the heading error decays slowly, and the cart reaches
/// p_2's y axis either inside its neighbourhood or beside it, so both rules fire over the cases.
fn line_with_offset_start()
-> impl Strategy<Value = (Vec<Waypoint<f64>>, Pose<f64>, Gains<f64>, Pose<f64>)> {
    (
        1.5..=3.0_f64,
        0.2..=1.0_f64,
        log_uniform(1e-3..=5e-2),
        log_uniform(0.1..=10.0),
        prop_oneof![log_uniform(0.01..=0.1), log_uniform(0.1..=2.0)],
        (0.0..=0.5_f64, -0.5..=0.5_f64, -PI..=PI),
    )
        .prop_map(|(l, v, eps_2, gamma, k, (x0, y0, th0))| {
            // The terminal gain of `Path::new`: |v_2| below γ·L (here 0.8 of it).
            let v = v.min(0.8 * gamma * l);
            let waypoints = vec![
                Waypoint::new(Pose::new(0.0, 0.0, 0.0), v, 1.0),
                Waypoint::new(Pose::new(l, 0.0, 0.0), v, eps_2),
            ];
            let gains = Gains::new(gamma, k).expect("positive gains");
            (
                waypoints,
                Pose::new(2.0 * l, 0.0, 0.0),
                gains,
                Pose::new(x0, y0, th0),
            )
        })
}

/// The phase of the RK4 step that ended at the located switch `r`: `replay` is the sequencer
/// replayed through the run's earlier switches (on leg I), asked at the switch's instant and pose.
/// The simulator cuts its steps at the phase ends (`Hybrid::next_breakpoint`) and a phase's end
/// belongs to the phase that ends there, so this is the phase the whole step ran in. The last
/// recorded sample can say otherwise: a sample at the overrun's end reports `Overrun`, and the
/// step after it runs in the feedback phase.
fn step_phase(replay: &Sequencer<'_, f64>, r: &sordalen::sim::SwitchRecord) -> Phase {
    replay.command_at(r.t, r.t, &r.pose).phase
}

/// Whether `phase` is one whose speed law depends on the pose (not a profile phase).
fn is_feedback(phase: Phase) -> bool {
    !matches!(phase, Phase::Transit | Phase::Overrun | Phase::StandStill)
}

/// Checks proofs/sequencer.md §5: in continuous time (`sim::run_path`, RK4 with located events)
/// the crossing rule never fires before the paper's rule would have. At every switch away from
/// p_I (1 < I < n) of a run from an off-line start: if |a| ≤ ε_I at the switch pose it is the
/// paper's rule, and at every recorded step of the leg before it the cart was before p_I's y axis
/// (σ·x_e < 0: the crossing guard had not fired); otherwise it is the crossing rule, the cart is
/// on p_I's y axis (|x_e| ≤ [`CROSSING_X_TOL`], plus h·γπ|y_e| when a feedback law's jump across
/// the axis falls inside the RK4 step) beside p_I with (π/2)|y_e| ≈ |a| > ε_I, and at
/// every recorded step of the leg before it |a| > ε_I (the paper's rule had not fired, and the
/// cart crossed the axis outside the neighbourhood, where that rule never fires). The phase of
/// the located step is the one [`step_phase`] replays, not the phase of the last recorded sample.
/// Per case; over the cases both rules must have fired (a coverage guard).
#[test]
fn crossing_rule_never_fires_before_the_paper_s_rule_in_continuous_time() {
    let kinds = core::cell::Cell::new((0_usize, 0_usize));
    proptest!(trajectory_config(), |((waypoints, goal, gains, q0) in line_with_offset_start())| {
        let path = Path::new(&waypoints, goal, gains).expect("a valid line");
        let seq = Sequencer::new(path, config()).expect("valid configuration");
        let h = (path.eps(2).expect("ε_2") / (2.0 * waypoints[1].v)).min(H_FINE);
        let settings = sordalen::sim::Settings::continuous(h).for_duration(120.0);
        let out = sordalen::sim::run_path(seq, q0, &settings).expect("the step is accepted");
        let (mut reached, mut crossed) = kinds.get();
        let mut leg_start = 0.0;
        let mut replay = seq;
        for r in &out.switches {
            let old = r.to_index - 1;
            let (p_old, eps) = (path.pose(old).expect("p_I"), path.eps(old).expect("ε_I"));
            if old >= 2 {
                let leg = path.leg(old).expect("leg I");
                let before: Vec<_> = out
                    .samples
                    .iter()
                    .filter(|s| s.index == old && s.t >= leg_start && s.t < r.t)
                    .collect();
                let e = error_frame(&r.pose, &p_old);
                let a = circle::eval(&e).a;
                if a.abs() <= eps {
                    reached += 1;
                    for s in &before {
                        let along = leg.direction * error_frame(&s.pose, &p_old).x_e;
                        prop_assert!(
                            along < 0.0,
                            "past p_{old}'s axis at t = {} before the paper's switch at t = {}",
                            s.t,
                            r.t
                        );
                    }
                } else {
                    crossed += 1;
                    // In a feedback phase v = −γ b1 a·f (f ≤ 1) jumps by up to γπ|y_e| across
                    // the axis, p_I's set 𝒟 (proofs/path-following.md §2): an RK4 step whose
                    // stages straddle it is discontinuous in its length, and the located end
                    // lies up to h·γπ|y_e| past the axis (simulator.md, Assumptions). On the
                    // profile phases v does not depend on the pose and the field is continuous.
                    let feedback = is_feedback(step_phase(&replay, r));
                    let jump = if feedback {
                        h * gains.gamma() * PI * e.y_e.abs()
                    } else {
                        0.0
                    };
                    prop_assert!(
                        e.x_e.abs() <= CROSSING_X_TOL + jump,
                        "a switch at |a| = {a:e} > ε = {eps} off the axis (x_e = {:e}, feedback {feedback})",
                        e.x_e
                    );
                    prop_assert!(FRAC_PI_2 * e.y_e.abs() > eps, "|y_e| = {:e}", e.y_e);
                    for s in &before {
                        let a_s = map_about(&s.pose, &p_old).a.abs();
                        prop_assert!(
                            a_s > eps,
                            "|a| = {a_s:e} ≤ ε at t = {} but the switch came at t = {} by crossing",
                            s.t,
                            r.t
                        );
                    }
                }
            }
            prop_assert_eq!(replay.fire(r.t, &r.pose), Event::Switched { to: r.to_index });
            leg_start = r.t;
        }
        kinds.set((reached, crossed));
    });
    let (reached, crossed) = kinds.get();
    eprintln!("§5 continuous: {reached} switches by the paper's rule, {crossed} by crossing");
    assert!(
        reached > 0 && crossed > 0,
        "not both rules exercised: {reached}, {crossed}"
    );
}

/// Checks proofs/sequencer.md §5 (the case kept in the regression file): on the line of
/// [`line_with_offset_start`] with L = 1.5 m, v = 0.586 m/s, ε_2 = 5 cm, γ = 1, k = 0.106, from
/// (0, 0.307, 2.638), the cart reaches p_2's y axis beside it in a feedback phase, and the
/// crossing rule fires there with |a| > ε_2; the located pose lies past the axis by more than the
/// event tolerance [`CROSSING_X_TOL`] (the first draw of the continuous-time property asked for
/// that and failed here) but within the derived h·γπ|y_e| of an RK4 step across the law's jump.
#[test]
fn crossing_in_a_feedback_phase_is_located_within_one_step_of_the_jump() {
    let v = 0.585_775_613_206_616_6;
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), v, 1.0),
        Waypoint::new(Pose::new(1.5, 0.0, 0.0), v, 0.050_000_000_000_000_01),
    ];
    let gains = Gains::new(1.0, 0.105_950_122_771_529_74).expect("valid gains");
    let path = Path::new(&waypoints, Pose::new(3.0, 0.0, 0.0), gains).expect("a valid line");
    let q0 = Pose::new(0.0, 0.306_937_994_110_521_3, 2.638_336_013_025_231_4);
    let h = H_FINE;
    let settings = sordalen::sim::Settings::continuous(h).for_duration(120.0);
    let seq = Sequencer::new(path, config()).expect("valid configuration");
    let out = sordalen::sim::run_path(seq, q0, &settings).expect("the step is accepted");
    let to_3 = out
        .switches
        .iter()
        .find(|r| r.to_index == 3)
        .expect("a switch away from p_2");
    let p_2 = path.pose(2).expect("p_2");
    let e = error_frame(&to_3.pose, &p_2);
    let a = circle::eval(&e).a;
    let phase = out
        .samples
        .iter()
        .rev()
        .find(|s| s.t < to_3.t)
        .expect("a step before the switch")
        .phase;
    assert!(
        !matches!(phase, Phase::Transit | Phase::Overrun),
        "crossed in {phase:?}"
    );
    assert!(a.abs() > 0.05, "|a| = {a}: reached, not crossed");
    let jump = h * gains.gamma() * PI * e.y_e.abs();
    assert!(
        e.x_e.abs() > CROSSING_X_TOL && e.x_e.abs() <= CROSSING_X_TOL + jump,
        "x_e = {:e} at the switch, h·γπ|y_e| = {jump:e}",
        e.x_e
    );
    eprintln!(
        "crossing in {phase:?}: x_e = {:e} m past the axis, |y_e| = {:.3} m, h·γπ|y_e| = {jump:e} m",
        e.x_e,
        e.y_e.abs()
    );
}

/// Checks proofs/sequencer.md §5 (the second case kept in the regression file): on the line of
/// [`line_with_offset_start`] with L = 2.385 m, v = 0.996 m/s, ε_2 = 5 cm, γ = 8.40, k = 0.0139,
/// from (0.418, 0.115, 2.003), the heading decays so slowly that the overrun ends with the cart
/// still 1.03 m beside p_2's y axis, 3.9 mm before it; the feedback phase begins at that instant,
/// and the crossing rule fires in the next RK4 step, 1.016 m beside p_2 (|a| = 1.595 > ε_2, and
/// |a| > ε_2 at every recorded step of the leg). The last recorded sample, at the overrun's end,
/// reports `Overrun`; the located step ran in `Feedback` ([`step_phase`]), and its end lies past
/// the axis by more than [`CROSSING_X_TOL`] (the property failed here when it took the sample's
/// phase for the step's) but within the derived h·γπ|y_e| of an RK4 step across the law's jump.
#[test]
fn a_crossing_in_the_step_after_the_overrun_ends_is_a_feedback_crossing() {
    let v: f64 = 0.996_108_899_183_261_8;
    let waypoints = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), v, 1.0),
        Waypoint::new(
            Pose::new(2.384_881_820_943_788, 0.0, 0.0),
            v,
            0.050_000_000_000_000_01,
        ),
    ];
    let gains = Gains::new(8.396_625_617_953_184, 0.013_925_115_018_201_015).expect("valid gains");
    let path = Path::new(
        &waypoints,
        Pose::new(4.769_763_641_887_576, 0.0, 0.0),
        gains,
    )
    .expect("a line");
    let q0 = Pose::new(
        0.418_231_974_208_079_2,
        0.115_199_229_536_563_88,
        2.003_276_745_015_85,
    );
    let (p_2, eps) = (path.pose(2).expect("p_2"), path.eps(2).expect("ε_2"));
    let h = (eps / (2.0 * v)).min(H_FINE);
    let settings = sordalen::sim::Settings::continuous(h).for_duration(120.0);
    let seq = Sequencer::new(path, config()).expect("valid configuration");
    let out = sordalen::sim::run_path(seq, q0, &settings).expect("the step is accepted");
    let [onto_2, onto_3] = out.switches[..2] else {
        panic!("two switches: {:?}", out.switches);
    };
    assert_eq!((onto_2.to_index, onto_2.t, onto_3.to_index), (2, 0.0, 3));
    let mut replay = seq;
    assert_eq!(
        replay.fire(onto_2.t, &onto_2.pose),
        Event::Switched { to: 2 }
    );
    let e = error_frame(&onto_3.pose, &p_2);
    let a = circle::eval(&e).a;
    assert!(a.abs() > eps, "|a| = {a}: reached, not crossed");
    let before: Vec<_> = out
        .samples
        .iter()
        .filter(|s| s.index == 2 && s.t < onto_3.t)
        .collect();
    for s in &before {
        let a_s = map_about(&s.pose, &p_2).a.abs();
        assert!(a_s > eps, "|a| = {a_s:e} ≤ ε at t = {}", s.t);
    }
    let last = before.last().expect("a recorded step on leg 2");
    assert_eq!(
        last.phase,
        Phase::Overrun,
        "the sample at the overrun's end"
    );
    assert_eq!(
        step_phase(&replay, &onto_3),
        Phase::Feedback,
        "the step's phase"
    );
    let jump = h * gains.gamma() * PI * e.y_e.abs();
    assert!(
        e.x_e > CROSSING_X_TOL && e.x_e <= CROSSING_X_TOL + jump,
        "x_e = {:e} at the switch, h·γπ|y_e| = {jump:e}",
        e.x_e
    );
    eprintln!(
        "crossing after the overrun's end: x_e = {:e} m past the axis, |y_e| = {:.3} m, h·γπ|y_e| = {jump:e} m",
        e.x_e,
        e.y_e.abs()
    );
}

// ---------------------------------------------------------------------------------------------
// §6 Theorem 1.

/// The bounds of §6 at every sample of a run of `path` from `q0` at period `h`.
fn check_theorem_1_along(
    path: Path<'_, f64>,
    gains: Gains<f64>,
    q0: Pose<f64>,
    h: f64,
) -> Result<usize, TestCaseError> {
    let mut checked = 0;
    run(path, q0, h, T_MAX, true, |s| {
        let index = s.after.index();
        let target = path.pose(index).expect("p_I");
        let z = map_about(&s.q, &target);
        let eps = path.eps(index).unwrap_or(0.0);
        if check_theorem_1(s.after.leg(), &gains, &s.step, &z, eps)? {
            checked += 1;
        }
        Ok(())
    })?;
    Ok(checked)
}

/// A state of the sequencer on a generated path and a pose in the region |a| > ε_I of
/// Theorem 1: (path data, I, τ, q_e about p_I).
fn theorem_1_state() -> impl Strategy<Value = (PathData, usize, f64, ErrorPose<f64>)> {
    valid_path()
        .prop_flat_map(|data| {
            let n = data.0.len() + 1;
            // τ over the stand-still, the cubic, the overrun and into the feedback tail of any leg.
            let tau = prop_oneof![0.0..=70.0, Just(0.0), log_uniform(1e-6..=1.0)];
            // |a| = ε_I·(1 + c): from just above ε_I to far away.
            let scale = log_uniform(1e-6..=1e6);
            (Just(data), 1..=n, tau, error_pose(), scale)
        })
        .prop_map(|(data, index, tau, q_e, c)| {
            let eps = if index < data.0.len() + 1 {
                data.0[index - 1].eps
            } else {
                1e-3
            };
            // Scale q_e to |a| = ε(1 + c), with q(φ) of its direction (proofs/circle-map.md §1).
            let rho = q_e.x_e.hypot(q_e.y_e);
            let phi = if q_e.x_e == 0.0 {
                FRAC_PI_2
            } else {
                (q_e.y_e / q_e.x_e).atan()
            };
            let q = if phi == 0.0 { 1.0 } else { phi / phi.sin() };
            let r = eps * (1.0 + c) / (q * rho);
            (
                data,
                index,
                tau,
                ErrorPose::new(q_e.x_e * r, q_e.y_e * r, q_e.theta_e),
            )
        })
}

/// Checks proofs/sequencer.md §6: while p_I is the point of attraction and |a| > ε_I, on the
/// profile phases v has the sign of the leg's direction (or is 0), |v| ≤ max(|v_{I−1}|, |v_I|)
/// and |b2 v| ≤ π|v|/|a| < π·max/ε_I; on the feedback phases |v| ≤ γ√(1 + π²/4)|a| and
/// |b2 v| ≤ γ√(1 + π²/4)π. Along runs (the corridor at 1 kHz and 0.1 s, generated paths at 1 kHz)
/// and directly at random poses of the region, singular sets included.
#[test]
fn speeds_follow_the_path_signs_and_bounds() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    for h in [H_FINE, 0.1] {
        let checked = check_theorem_1_along(path, gains, CORRIDOR_START, h).unwrap();
        assert!(checked > 0);
    }

    proptest!(trajectory_config(), |((waypoints, goal, gains) in valid_path())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
        check_theorem_1_along(path, gains, first_pose(&path), H_FINE)?;
    });

    // Directly over the region: one evaluation per case, so the default number of cases.
    proptest!(|(((waypoints, goal, gains), index, tau, q_e) in theorem_1_state())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
        let mut seq = Sequencer::new(path, config()).expect("valid configuration");
        for _ in 1..index {
            seq.advance_index(0.0, &seq.target());
        }
        prop_assert_eq!(seq.index(), index);
        let z = circle::eval(&q_e);
        let eps = path.eps(index).unwrap_or(1e-3);
        prop_assert!(z.a.abs() > eps, "the strategy missed the region: a = {:e}, ε = {eps}", z.a);
        let step = seq.evaluate(tau, &z);
        prop_assert!(check_theorem_1(seq.leg(), &gains, &step, &z, eps)?, "{step:?}");
    });
}

// ---------------------------------------------------------------------------------------------
// §8 Speed at a switch.

/// Absolute rounding allowed in a speed jump, per unit of the larger speed: the cubic's
/// CUBIC_ROUNDING on each side.
const JUMP_ROUNDING: f64 = 2.0 * CUBIC_ROUNDING;

/// The sample period of the §8 runs [s], 10 kHz. §8 is a statement in continuous time; under the
/// zero-order hold the cart's progress along the cubic is the left Riemann sum of the monotone
/// speed, which leads the integral by at most |Δv|·h, so the switch (remaining arc ≤ ε_i) can come
/// when the nominal remaining arc is up to ε_i + |Δv|·h. The runs use that ε_i + |Δv|·h in the
/// bounds, and h = 1e-4 keeps the allowance ≤ 2e-4 m, a fifth of the smallest ε_i.
const H_SWITCH: f64 = 1e-4;

/// The premise of §8 on an accelerating leg (|v_i| > |v_{i−1}|): ε_i/(|v_i|τ_f) below this, with
/// ε_i the effective ε_i + ℓ + |Δv|h. Derived (proofs/path-following.md §4): the remaining arc
/// at x = 1 − s = 1/3 is ≥ 0.296|v_i|τ_f, so below 0.29 the switch has x ≤ 1/3, where
/// x²(3 − 2x) ≤ 3x²(1 − x²)².
const ACCELERATING_PREMISE: f64 = 0.29;

/// Checks the §8 bounds at every intermediate switch of a run from p_1 at 10 kHz; returns how
/// many switches were checked, and how many were not: late into a stop, or on an accelerating
/// leg outside [`ACCELERATING_PREMISE`].
///
/// "On time" made quantitative: eq. (20) schedules the cubic for the arc length |d_{i−1}| from
/// p_{i−1} to p_i. A leg that starts with |a| about p_i shorter than |d_{i−1}| by ℓ is ℓ ahead of
/// that schedule, which moves the switch as an ε_i larger by ℓ; a leg that starts with a longer
/// arc (the usual case: the switch came at |a| ≤ ε_{i−1} before p_{i−1}) only reaches the switch
/// later on the cubic, nearer its flat end. At a reversal that same early switch puts the cart up
/// to ε_{i−1} ahead on the reversed leg, so ℓ = max(0, |d_{i−1}| − |a|) at the start of the leg
/// enters the bound.
///
/// With `only_first`, only the switch at p_2 is checked: on a path whose curvature jumps at p_i,
/// a switch at |a| ≤ ε_i before p_i leaves the cart off the next leg's circle, with a heading
/// error α(0) ≈ Δκ·ε_i about it, and then a advances at b1·v with b1 = cos α − m sin α ≠ 1, which
/// shifts the schedule by up to ~m·v_m|α(0)|/k: the premise "on the nominal arc" of §8 no longer
/// holds. Leg 2 from exactly p_1 (heading mismatch 0) is nominal on every generated path; on
/// straight paths every leg is.
fn check_switch_speeds(
    path: Path<'_, f64>,
    only_first: bool,
) -> Result<(usize, usize), TestCaseError> {
    let n = path.len();
    let (mut checked, mut late_stops, mut outside) = (0, 0, 0);
    // ℓ of the current leg.
    let mut start_lead = 0.0_f64;
    run(path, first_pose(&path), H_SWITCH, T_MAX, true, |s| {
        let Some(_) = s.step.switch else {
            return Ok(());
        };
        let lead = start_lead;
        if let Some(leg) = s.after.leg() {
            start_lead = (leg.d.abs() - map_about(&s.q, &leg.target).a.abs()).max(0.0);
        }
        let old = s.before.index();
        // Intermediate: away from p_i, 2 ≤ i ≤ n − 1 (with `only_first`, i = 2).
        if old < 2 || (only_first && old > 2) {
            return Ok(());
        }
        let leg = *s.before.leg().expect("leg i");
        let new_leg = *s.after.leg().expect("leg i + 1");
        // Outside §8 by its statement, and predictable from the path alone (see
        // [`switch_speed_cases`]): a leg that is not a cubic (a rest-to-rest `Approach`), and a
        // switch into the terminal law, which starts at −γ b1 a (1 − δ), v_{n−1} only at
        // a = d_{n−1}.
        let Profile::Cubic { tau_f } = leg.profile else {
            return Ok(());
        };
        if matches!(new_leg.profile, Profile::Terminal { .. }) {
            return Ok(());
        }
        // Reached on the cubic or the overrun (where v⁻ = v_i, the cubic's end value). The only
        // other way is into a stop: the printed cubic can end at rest short of it (ERRATA.md
        // §D1), the feedback law then brings the cart in, outside §8's premise "on time". Any
        // other late switch fails here.
        let phase = s.before.phase_at(s.t);
        if !matches!(phase, Phase::Transit | Phase::Overrun) {
            prop_assert!(
                leg.v_next == 0.0,
                "the switch from the moving p_{old} came in phase {phase:?} at t = {}",
                s.t
            );
            late_stops += 1;
            return Ok(());
        }
        let v_minus = s
            .before
            .evaluate(s.t, &map_about(&s.q, &leg.target))
            .command
            .v;
        let v_plus = s.step.command.v;
        let (v_prev, v_i) = (leg.v_prev, leg.v_next);
        let eps = path.eps(old).expect("ε_i") + lead + (v_i - v_prev).abs() * H_SWITCH;
        // The premise of §8 on an accelerating leg: ε/(|v_i|τ_f) < ACCELERATING_PREMISE.
        if v_i.abs() > v_prev.abs() && eps / (v_i.abs() * tau_f) >= ACCELERATING_PREMISE {
            outside += 1;
            return Ok(());
        }
        let bound = if v_i != 0.0 {
            3.0 * (v_i - v_prev).abs() * (eps / (v_i.abs() * tau_f)).powi(2)
        } else {
            3.0 * v_prev.abs() * (3.0 * eps / (v_prev.abs() * tau_f)).powf(2.0 / 3.0)
        };
        let jump = (v_plus - v_minus).abs();
        let round = JUMP_ROUNDING * v_prev.abs().max(v_i.abs());
        prop_assert!(
            jump <= bound + round,
            "speed jump {jump:e} > {bound:e} at the switch from p_{old} (t = {}, v {v_minus} → {v_plus}, \
             leg {leg:?})",
            s.t
        );
        // v̇(t⁺) = 0 on the next cubic: one sample later it has moved by ≤ 3|Δv|(h/τ_f)².
        if let (Profile::Cubic { tau_f: next_tau_f }, 0.0) = (new_leg.profile, new_leg.dwell) {
            let z = map_about(&s.q, &new_leg.target);
            let later = s.after.evaluate(s.t + H_SWITCH, &z).command.v;
            let dv = new_leg.v_next - new_leg.v_prev;
            let flat = 3.0 * dv.abs() * (H_SWITCH / next_tau_f).powi(2)
                + JUMP_ROUNDING * new_leg.v_prev.abs().max(new_leg.v_next.abs());
            prop_assert!(
                (later - v_plus).abs() <= flat,
                "the next cubic does not start flat: {v_plus} → {later}"
            );
        }
        prop_assert!(n > 2);
        checked += 1;
        Ok(())
    })?;
    Ok((checked, late_stops + outside))
}

/// The intermediate switches of `path` (with `only_first`, the one at p_2) that §8 covers by its
/// statement: away from p_i at the end of a cubic leg i (not a rest-to-rest `Approach`) into a
/// leg that is not the terminal law. Each is either checked by [`check_switch_speeds`] or, into a
/// stop, reached late (ERRATA.md §D1); a run from p_1 reaches p_2 on time.
fn switch_speed_cases(path: &Path<'_, f64>, only_first: bool) -> usize {
    let last = if only_first {
        2.min(path.len() - 1)
    } else {
        path.len() - 1
    };
    (2..=last)
        .filter(|&i| {
            let (leg, next) = (path.leg(i), path.leg(i + 1));
            matches!(leg.map(|l| l.profile), Some(Profile::Cubic { .. }))
                && !matches!(next.map(|l| l.profile), Some(Profile::Terminal { .. }))
        })
        .count()
}

/// Runs [`check_switch_speeds`] and asserts, per case, that every switch §8 covers
/// ([`switch_speed_cases`]) was checked, except a late one into a stop after the first or one
/// outside the premise [`ACCELERATING_PREMISE`]; returns how many were checked.
fn check_every_switch_speed(path: Path<'_, f64>, only_first: bool) -> Result<usize, TestCaseError> {
    let (checked, late_stops) = check_switch_speeds(path, only_first)?;
    let covered = switch_speed_cases(&path, only_first);
    prop_assert_eq!(
        checked + late_stops,
        covered,
        "{} switches checked and {} late into a stop or outside the premise, of {} covered by §8",
        checked,
        late_stops,
        covered
    );
    if only_first {
        prop_assert_eq!(late_stops, 0, "the switch at p_2 from p_1 came late");
    }
    Ok(checked)
}

/// Checks proofs/sequencer.md §8: at an intermediate switch reached on the cubic, on the nominal
/// arc and on time, the speed jumps by less than 3|Δv|(ε_i/(|v_i|τ_f))² when v_i ≠ 0 (on an
/// accelerating leg while ε_i/(|v_i|τ_f) < [`ACCELERATING_PREMISE`], switches outside it are
/// skipped and counted) and
/// 3|v_{i−1}|(3ε_i/(|v_{i−1}|τ_f))^{2/3} at a stop, and the next cubic starts with zero slope.
///
/// Nominal runs at 10 kHz started exactly at p_1: the corridor (the switches at p_2, p_3, p_4; the
/// one at p_5 enters the terminal law), the switch at p_2 of generated paths of lines and arcs,
/// and every intermediate switch of generated straight paths (see `check_switch_speeds` for why
/// not every switch of a curved path, and for the sampled-data and reversal allowances). Per
/// case: every switch the statement covers ([`switch_speed_cases`], from the path alone) is
/// checked, except one into a stop that the printed cubic reaches late (ERRATA.md §D1).
#[test]
fn speed_is_continuous_at_intermediate_switches() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    assert_eq!(check_every_switch_speed(path, false).unwrap(), 3);

    // Lines and arcs: the switch at p_2; every case checks the one §8 covers, if its path has one.
    let checked = core::cell::Cell::new(0);
    proptest!(trajectory_config(), |((waypoints, goal, gains) in valid_path())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_path is valid");
        checked.set(checked.get() + check_every_switch_speed(path, true)?);
    });
    // A coverage guard over the cases (most paths have such a switch).
    assert!(
        checked.get() > 0,
        "no switch at p_2 on the cubic was checked"
    );
    // Straight paths: every intermediate switch §8 covers, per case.
    checked.set(0);
    proptest!(trajectory_config(), |((waypoints, goal, gains) in valid_line_path())| {
        let path = Path::new(&waypoints, goal, gains).expect("valid_line_path is valid");
        checked.set(checked.get() + check_every_switch_speed(path, false)?);
    });
    assert!(
        checked.get() > 0,
        "no intermediate switch on the cubic of a straight path was checked"
    );
}

// ---------------------------------------------------------------------------------------------
// Errata §E3 and §E4.

/// Checks proofs/ERRATA.md §E3: beside the target, next to and on the set 𝒟 (x_e → 0) with the
/// cart heading along ±x_e, the sequencer's |b2 v| on the cubic equals π|v|/|a| (the corrected
/// bound, tight there) and exceeds the printed bound 4|v|/(π|a|) by the factor π²/4.
#[test]
fn printed_theorem_1_bound_fails_beside_the_target() {
    let (waypoints, goal) = corridor();
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
    let mut seq = Sequencer::new(path, config()).expect("valid configuration");
    seq.advance_index(0.0, &seq.target()); // I = 2: the cubic from 0 to 0.5 m/s towards p_2.
    let Profile::Cubic { tau_f } = seq.leg().unwrap().profile else {
        panic!("leg 2 is a cubic")
    };
    let k = gains.k();
    let eps = path.eps(2).unwrap();
    let mut cases = 0;
    for x_e in [-1e-9, -0.0, 0.0, 1e-9] {
        for y_e in [0.05, -0.05, 0.3] {
            for theta_e in [0.0, PI] {
                let z = circle::eval(&ErrorPose::new(x_e, y_e, theta_e));
                assert!(z.a.abs() > eps);
                let step = seq.evaluate(tau_f / 2.0, &z);
                assert_eq!(step.phase, Phase::Transit);
                let v = step.command.v;
                let b2_v = -step.command.omega - k * step.alpha;
                let corrected = PI * v.abs() / z.a.abs();
                let printed = 4.0 * v.abs() / (PI * z.a.abs());
                // Tight: |b2| = 2/ρ·|cos θ_e|, |a| = (π/2)ρ on 𝒟, within x_e/ρ = 2e-8 beside it.
                approx::assert_relative_eq!(b2_v.abs(), corrected, max_relative = 1e-7);
                assert!(
                    b2_v.abs()
                        <= corrected * (1.0 + BOUND_SLACK)
                            + 2.0 * EPS * (step.command.omega.abs() + k * step.alpha.abs())
                );
                assert!(
                    b2_v.abs() > 2.4 * printed,
                    "|b2 v| = {b2_v:e}, printed bound {printed:e}"
                );
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 24);
}

/// Checks proofs/ERRATA.md §E4: on a reversing leg (v_i, v_{i+1} < 0) the printed bound
/// (2v_mi/k)|α(0)| + ε_i with v_mi = max{v_i, v_{i+1}} is negative, so the deviation of any run
/// violates it; the corrected (v_m/k)|α(0)| + ε_i with v_m = max{|v_i|, |v_{i+1}|} holds on a
/// simulated run (◇ one case), as does the integral bound ∫|v sin α| ≤ v_m|α(0)|/k of §7.
///
/// The leg: reversing 2 m along the x axis from p_1 = 0 to p_2 = (−2, 0, 0) with v_1 = −0.5,
/// v_2 = −0.3, k = 2, the cart starting at p_1 with α(0) = 0.2 rad; the nominal path is y = 0, so
/// the deviation is |y|.
#[test]
fn printed_deviation_bound_is_negative_when_reversing() {
    let waypoints = vec![
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), -0.5, 0.01),
        Waypoint::new(Pose::new(-2.0, 0.0, 0.0), -0.3, 0.01),
    ];
    let goal = Pose::new(-4.0, 0.0, 0.0);
    let gains = corridor_gains();
    let path = Path::new(&waypoints, goal, gains).expect("a valid reversing path");
    let leg = path.leg(2).unwrap();
    assert_eq!(leg.direction, -1.0);
    let (v_i, v_next, k) = (leg.v_prev, leg.v_next, gains.k());
    let alpha0: f64 = 0.2;
    let eps_i = path.eps(1).unwrap();
    let printed = 2.0 * v_i.max(v_next) / k * alpha0.abs() + eps_i;
    let v_m = v_i.abs().max(v_next.abs());
    let corrected = v_m / k * alpha0.abs() + eps_i;
    assert!(printed < 0.0, "printed bound {printed}");

    let q0 = Pose::new(0.0, 0.0, alpha0);
    let (mut deviation, mut integral) = (0.0_f64, 0.0);
    let mut alpha_start = None;
    let h = H_FINE;
    run(path, q0, h, T_MAX, true, |s| {
        if s.after.index() == 2 {
            alpha_start.get_or_insert(s.step.alpha);
            deviation = deviation.max(s.q.y.abs());
            integral += (s.step.command.v * s.step.alpha.sin()).abs() * h;
        }
        Ok(())
    })
    .unwrap();
    approx::assert_relative_eq!(alpha_start.unwrap(), alpha0, max_relative = 1e-12);
    assert!(deviation > 0.0 && deviation > printed);
    assert!(
        deviation <= corrected,
        "deviation {deviation} > corrected bound {corrected}"
    );
    // The sampled α is held over a step while the true α decays by e^{−kh}: the left Riemann
    // sum over-estimates ∫|v sin α| by at most a factor e^{kh} ≈ 1.002.
    assert!(
        integral <= v_m * alpha0 / k * (k * h).exp(),
        "∫|v sin α| = {integral}"
    );
}

/// Checks proofs/sequencer.md §2: the terminal law's δ and λ stay finite where v_{n−1}² and
/// d_{n−1}² overflow. Found by the `sequencer_step` fuzz target (fuzz/): a terminal leg with
/// v_{n−1} ≈ 3.4e165 m/s and |d_{n−1}| of the same order gave λ = ∞, and `Sequencer::step` at the switch
/// onto it returned a NaN command.
#[test]
fn terminal_law_is_finite_where_v_squared_overflows() {
    let gains = Gains::new(1.0_f64, 3.0).expect("gains");
    let waypoints = [Waypoint::new(
        Pose::new(0.0, 0.0, 0.0),
        3.434_895_488_219_055_3e165,
        8.008e-320,
    )];
    let goal = Pose::new(
        5.471_525_982_358_700_6e-145,
        3.434_895_488_225_756_3e165,
        -7.057_130_318_036_328e174,
    );
    let path = Path::new(&waypoints, goal, gains).expect("an accepted path");
    let leg = path.leg(2).expect("leg 2");
    let Profile::Terminal { delta, lambda } = leg.profile else {
        panic!("not a terminal leg: {leg:?}");
    };
    assert!(delta > 0.0 && delta < 1.0, "δ = {delta}");
    assert!(lambda.is_finite() && lambda > 0.0, "λ = {lambda}");
    let mut seq = Sequencer::new(path, Config::default()).expect("sequencer");
    let s = seq.step(1.5964e-319, &Pose::new(0.0, 0.0, 7.980_144_215_886_996e66));
    assert!(
        s.command.v.is_finite() && s.command.omega.is_finite(),
        "{:?}",
        s.command
    );
}
