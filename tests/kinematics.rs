//! Angle wrapping, the exact solution of the unicycle eq. (1), and the error
//! frame of eqs. (2)–(4) (proofs/kinematics.md).
//!
//! Rounding bounds are written in units of `EPS` = 2⁻⁵² (one ulp at 1; a
//! correctly rounded operation errs by at most EPS/2 relative, `sin` and `cos`
//! by at most one ulp of a result of magnitude ≤ 1).

mod common;

use common::strategies::*;
use core::f64::consts::PI;
use proptest::prelude::*;
use sordalen::frame::from_error_frame;
use sordalen::{Command, Pose, error_frame, wrap_angle};

/// One ulp at 1.
const EPS: f64 = f64::EPSILON;

/// 2π − fl(2π) [rad]: the error `wrap_angle` makes per turn it removes
/// (proofs/kinematics.md §1). fl(2π) = 2·fl(π) and π − fl(π) =
/// 1.2246467991473532e-16 (= fl(sin(fl(π))) to all digits shown).
const TWO_PI_DEFECT: f64 = 2.449_293_598_294_706_4e-16;

/// Substeps of the RK4 oracle over one call of `advance`: its truncation error,
/// |v|h·(|ω|h/N)⁴/2880, is then below 4.4e-13 m on the test domain.
const RK4_STEPS: u32 = 1000;

/// Step of the central differences in `error_rate_is_g_of_error` [s]. It
/// balances the truncation error h²|v|ω²/6 (≤ 8.4e-10 m/s on the domain)
/// against the rounding error E/h, E ≈ 5e-14 m the error of one error-frame
/// evaluation in the 20 m box: the optimum (3E/(|v|ω²))^⅓ ≈ 1.5e-5 s.
const FD_STEP: f64 = 1e-5;

/// |wrap(a − b)|: the distance of two angles on the circle [rad].
fn angle_gap(a: f64, b: f64) -> f64 {
    wrap_angle(a - b).abs()
}

/// A bound on the rounding error of each position coordinate of
/// `q.advance(u, h)` [m] (proofs/kinematics.md §2, the chord form).
///
/// half = ωh/2 and chord = v·h·sinc(half) err by ≤ 4·EPS relative (five
/// roundings and the ulp of `sin`); cos(θ + half) errs by ≤ EPS·(1 + |θ| + |ωh|)/2
/// absolute (the ulp of `cos` and the rounding of its argument); the product
/// and the sum with x add EPS/2 of each. Bounded here with a factor ≥ 1.6 to spare.
fn advance_rounding(q: &Pose<f64>, u: Command<f64>, h: f64) -> f64 {
    let vh = (u.v * h).abs();
    EPS * (q.x.abs() + q.y.abs() + vh * (8.0 + q.theta.abs() + (u.omega * h).abs()))
}

/// A bound on the rounding error of each coordinate x_e, y_e of
/// `error_frame(q, q_r)` [m]: the differences err by EPS/2 relative, sin θ_r and
/// cos θ_r by one ulp, the two products and their sum by EPS/2 each; that is
/// ≤ 2·EPS·(|Δx| + |Δy|).
fn frame_rounding(q: &Pose<f64>, q_r: &Pose<f64>) -> f64 {
    2.0 * EPS * ((q.x - q_r.x).abs() + (q.y - q_r.y).abs())
}

/// Eq. (1) integrated by the classical Runge–Kutta method with `n` substeps,
/// written out here as an oracle independent of `Pose::advance`.
///
/// The state is (Δx, Δy, θ), the displacement accumulated from zero and added
/// to (x, y) at the end; each component is summed with Kahan compensation, so
/// the accumulated rounding does not grow with `n`. Because the right-hand side
/// G(q)u depends on the state only through θ, and θ̇ = ω is integrated exactly,
/// RK4 is Simpson's rule on each substep: its error is |v|h(|ω|h/n)⁴/2880.
fn rk4(q: &Pose<f64>, u: Command<f64>, h: f64, n: u32) -> Pose<f64> {
    let f = |s: [f64; 3]| [u.v * s[2].cos(), u.v * s[2].sin(), u.omega];
    let dt = h / f64::from(n);
    let mut s = [0.0, 0.0, q.theta];
    let mut carry = [0.0; 3];
    let axpy =
        |s: [f64; 3], k: [f64; 3], c: f64| [s[0] + c * k[0], s[1] + c * k[1], s[2] + c * k[2]];
    for _ in 0..n {
        let k1 = f(s);
        let k2 = f(axpy(s, k1, dt / 2.0));
        let k3 = f(axpy(s, k2, dt / 2.0));
        let k4 = f(axpy(s, k3, dt));
        for i in 0..3 {
            let incr = dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) - carry[i];
            let next = s[i] + incr;
            carry[i] = (next - s[i]) - incr;
            s[i] = next;
        }
    }
    Pose::new(q.x + s[0], q.y + s[1], s[2])
}

proptest! {
    /// Checks proofs/kinematics.md §1: every finite angle, including ±1e300, ±π
    /// exactly and within a few ulps of ±π and of kπ, lands in (−π, π].
    #[test]
    fn wrap_angle_lands_in_half_open_interval(angle in any_angle()) {
        let w = wrap_angle(angle);
        prop_assert!(w > -PI && w <= PI, "wrap_angle({angle:e}) = {w:e}");
    }

    /// Checks proofs/kinematics.md §1: an angle already in (−π, π] is returned
    /// bit for bit (exact by construction: the code returns its input; ±0 keep
    /// their sign).
    #[test]
    fn wrap_angle_fixes_its_interval(angle in interval_angle()) {
        let w = wrap_angle(angle);
        prop_assert_eq!(w.to_bits(), angle.to_bits(), "wrap_angle({:e}) = {:e}", angle, w);
    }

    /// Checks proofs/kinematics.md §1: for |angle| ≤ 1e6 the output has the sine
    /// and cosine of the input, up to |k|·(2π − fl(2π)) for k turns removed plus
    /// the ulp of each of the four `sin`/`cos` evaluations.
    #[test]
    fn wrap_angle_preserves_angle_mod_two_pi(
        angle in prop_oneof![
            3 => -1e6f64..=1e6,
            1 => log_uniform(1e-3..=1e6).prop_flat_map(|m| sign().prop_map(move |s| s * m)),
            1 => (-159_155i32..=159_155, -4i64..=4)
                .prop_map(|(k, n)| ulps_from(f64::from(k) * PI, n)),
        ],
    ) {
        let w = wrap_angle(angle);
        // The turns removed: angle − w is k·fl(2π) exactly (proofs/kinematics.md §1).
        let turns = ((angle - w) / (2.0 * PI)).round().abs();
        let tol = turns * TWO_PI_DEFECT + 2.0 * EPS;
        prop_assert!((angle.sin() - w.sin()).abs() <= tol,
            "sin: {angle:e} -> {w:e}, diff {:e} > {tol:e}", (angle.sin() - w.sin()).abs());
        prop_assert!((angle.cos() - w.cos()).abs() <= tol,
            "cos: {angle:e} -> {w:e}, diff {:e} > {tol:e}", (angle.cos() - w.cos()).abs());
    }

    /// Checks proofs/kinematics.md §2: `Pose::advance` is the solution of eq. (1)
    /// for constant u: it agrees with an RK4 integration of eq. (1) (1000 substeps)
    /// and, for |ωh| ≥ 1e-3, with the textbook arc x + (v/ω)(sin(θ+ωh) − sin θ),
    /// y − (v/ω)(cos(θ+ωh) − cos θ), each within its derived error bound.
    #[test]
    fn advance_solves_eq1_exactly(q in pose_in_box(), u in command(), h in DURATION) {
        let got = q.advance(u, h);
        let (vh, wh) = ((u.v * h).abs(), (u.omega * h).abs());

        // RK4: truncation |v|h(|ω|h/N)⁴/2880; rounding of the oracle ≤
        // EPS·(|x| + |vh|(6 + 2(|θ| + |ωh|))) (argument of cos, ulp of cos, five
        // roundings per increment, Kahan sum, final add); plus that of advance.
        let rk = rk4(&q, u, h, RK4_STEPS);
        let truncation = vh * (wh / f64::from(RK4_STEPS)).powi(4) / 2880.0;
        let oracle_rounding = EPS * (q.x.abs() + q.y.abs() + vh * (8.0 + 2.0 * (q.theta.abs() + wh)));
        let tol = truncation + oracle_rounding + advance_rounding(&q, u, h);
        prop_assert!((got.x - rk.x).abs() <= tol, "x: {} vs RK4 {} (tol {tol:e})", got.x, rk.x);
        prop_assert!((got.y - rk.y).abs() <= tol, "y: {} vs RK4 {} (tol {tol:e})", got.y, rk.y);
        // θ: both round θ + ωh (RK4 by a compensated sum); the wrap removes ≤ 1 turn.
        let tol_theta = 4.0 * EPS * (q.theta.abs() + wh) + 2.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(got.theta, rk.theta) <= tol_theta,
            "θ: {} vs RK4 {}", got.theta, rk.theta);

        if wh >= 1e-3 {
            // Closed form: each sin/cos errs by EPS(1 + |θ| + |ωh|)/2 (ulp and
            // argument), so the bracket by EPS(1 + |θ| + |ωh|); times |v/ω|, plus
            // the rounding of v/ω, of the product and of the sum with x.
            let r = u.v / u.omega;
            let (s0, c0) = q.theta.sin_cos();
            let (s1, c1) = (q.theta + u.omega * h).sin_cos();
            let (x, y) = (q.x + r * (s1 - s0), q.y - r * (c1 - c0));
            let closed = EPS * (r.abs() * (3.0 + q.theta.abs() + wh) + q.x.abs() + q.y.abs() + vh);
            let tol = closed + advance_rounding(&q, u, h);
            prop_assert!((got.x - x).abs() <= tol, "x: {} vs arc {x} (tol {tol:e})", got.x);
            prop_assert!((got.y - y).abs() <= tol, "y: {} vs arc {y} (tol {tol:e})", got.y);
        }
    }

    /// Checks proofs/kinematics.md §2: ω = 0 gives the straight line exactly, and
    /// as ω → 0 (1e-10 down to subnormals) the arc converges to it, within
    /// |vh|·|ωh|/2 + |vh|(ωh)²/24 plus rounding.
    #[test]
    fn advance_is_continuous_as_omega_vanishes(
        q in pose_in_box(),
        v in SPEED,
        h in DURATION,
        omega in (
            prop_oneof![
                3 => log_uniform(1e-300..=1e-10),
                1 => log_uniform(5e-324..=2.2e-308),
                1 => Just(5e-324),
            ],
            sign(),
        ).prop_map(|(m, s)| s * m),
        zero in prop_oneof![Just(0.0), Just(-0.0)],
    ) {
        // ω = ±0: exact by construction. sinc(±0) = 1 exactly and θ ± 0 = θ, so the
        // chord form is the very expression x + (v·h)·cos θ, y + (v·h)·sin θ.
        let line = q.advance(Command { v, omega: zero }, h);
        let (s, c) = q.theta.sin_cos();
        prop_assert_eq!(line.x.to_bits(), (q.x + (v * h) * c).to_bits());
        prop_assert_eq!(line.y.to_bits(), (q.y + (v * h) * s).to_bits());
        prop_assert_eq!(line.theta.to_bits(), wrap_angle(q.theta).to_bits());

        // ω → 0: with φ = ωh/2, |vh·sinc φ·e^{i(θ+φ)} − vh·e^{iθ}| ≤ |vh|(|φ| + φ²/6);
        // rounding: that of advance and EPS·(|x| + |vh|) for the straight line.
        let u = Command { v, omega };
        let arc = q.advance(u, h);
        let (vh, wh) = ((v * h).abs(), (omega * h).abs());
        let tol = vh * wh / 2.0 + vh * wh * wh / 24.0
            + advance_rounding(&q, u, h) + EPS * (q.x.abs() + q.y.abs() + vh);
        let gap = (arc.x - line.x).hypot(arc.y - line.y);
        prop_assert!(gap <= tol, "ω = {omega:e}: {arc:?} vs {line:?}, gap {gap:e} > {tol:e}");
        let tol_theta = wh * (1.0 + EPS) + EPS * q.theta.abs() + TWO_PI_DEFECT;
        prop_assert!(angle_gap(arc.theta, line.theta) <= tol_theta, "θ: {} vs {}", arc.theta, line.theta);
    }

    /// Checks proofs/kinematics.md §2: advancing by h1 and then by h2 equals
    /// advancing by h1 + h2 with the same u (the exact solution is a flow),
    /// within the rounding of the three calls and of the intermediate heading.
    #[test]
    fn advance_composes(q in pose_in_box(), u in command(), h1 in DURATION, h2 in DURATION) {
        let mid = q.advance(u, h1);
        let two = mid.advance(u, h2);
        let one = q.advance(u, h1 + h2);
        // The intermediate heading errs by EPS(|θ| + |ωh1|)/2 plus ≤ 1 turn of wrap
        // defect, and moves the second chord by |v h2| times that; h1 + h2 is
        // rounded by EPS/2, which moves the one-step end by |v|·EPS(h1 + h2)/2.
        let heading_error = EPS * (q.theta.abs() + (u.omega * h1).abs()) + TWO_PI_DEFECT;
        let tol = advance_rounding(&q, u, h1)
            + advance_rounding(&mid, u, h2)
            + advance_rounding(&q, u, h1 + h2)
            + (u.v * h2).abs() * heading_error
            + EPS * (u.v.abs() * (h1 + h2));
        prop_assert!((two.x - one.x).abs() <= tol, "x: {} vs {} (tol {tol:e})", two.x, one.x);
        prop_assert!((two.y - one.y).abs() <= tol, "y: {} vs {} (tol {tol:e})", two.y, one.y);
        let tol_theta = 2.0 * EPS * (q.theta.abs() + (u.omega * (h1 + h2)).abs() + PI) + 3.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(two.theta, one.theta) <= tol_theta, "θ: {} vs {}", two.theta, one.theta);
    }

    /// Checks proofs/kinematics.md §3: q̇_e = G(q_e)u (eq. (4)). Moving the cart by
    /// `advance` and then taking the error equals advancing the error itself
    /// (an exact identity, up to rounding), and the central difference of
    /// q_e(t) = error_frame(q.advance(u, t), q_r) is G(q_e)u within its
    /// truncation h²|v|ω²/6 and rounding bounds.
    #[test]
    fn error_rate_is_g_of_error(q in pose_in_box(), q_r in pose_in_box(), u in command(), h in DURATION) {
        let q_e = error_frame(&q, &q_r);

        // The identity error_frame(q.advance(u, h), q_r) = q_e.advance(u, h).
        let moved = q.advance(u, h);
        let lhs = error_frame(&moved, &q_r);
        let rhs = q_e.as_pose().advance(u, h);
        let vh = (u.v * h).abs();
        // The rotated cart position carries advance's rounding (√2 · per coordinate);
        // the two error frames theirs; the heading θ_e used by the right side errs by
        // EPS(|θ| + |θ_r|)/2 plus ≤ 1 turn of wrap defect, moving its chord by |vh| times that.
        let tol = 2.0f64.sqrt() * advance_rounding(&q, u, h)
            + advance_rounding(&q_e.as_pose(), u, h)
            + frame_rounding(&moved, &q_r)
            + frame_rounding(&q, &q_r)
            + vh * (EPS * (q.theta.abs() + q_r.theta.abs() + (u.omega * h).abs()) + TWO_PI_DEFECT);
        prop_assert!((lhs.x_e - rhs.x).abs() <= tol, "x_e: {} vs {} (tol {tol:e})", lhs.x_e, rhs.x);
        prop_assert!((lhs.y_e - rhs.y).abs() <= tol, "y_e: {} vs {} (tol {tol:e})", lhs.y_e, rhs.y);
        let tol_theta = 2.0 * EPS * (q.theta.abs() + q_r.theta.abs() + (u.omega * h).abs() + PI)
            + 4.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(lhs.theta_e, rhs.theta) <= tol_theta, "θ_e: {} vs {}", lhs.theta_e, rhs.theta);

        // The central difference at t = 0.
        let at = |t: f64| error_frame(&q.advance(u, t), &q_r);
        let (ahead, behind) = (at(FD_STEP), at(-FD_STEP));
        let want = q_e.rate(u);
        // One evaluation of x_e(±h) errs by E = √2·advance_rounding + frame_rounding.
        let e = 2.0f64.sqrt() * advance_rounding(&q, u, FD_STEP) + frame_rounding(&q, &q_r)
            + 4.0 * EPS * (u.v * FD_STEP).abs();
        let tol = FD_STEP * FD_STEP * u.v.abs() * u.omega * u.omega / 6.0
            + e / FD_STEP
            + 2.0 * EPS * u.v.abs();
        let dx = (ahead.x_e - behind.x_e) / (2.0 * FD_STEP);
        let dy = (ahead.y_e - behind.y_e) / (2.0 * FD_STEP);
        prop_assert!((dx - want.x_e).abs() <= tol, "ẋ_e: {dx} vs {} (tol {tol:e})", want.x_e);
        prop_assert!((dy - want.y_e).abs() <= tol, "ẏ_e: {dy} vs {} (tol {tol:e})", want.y_e);
        // θ_e(t) is linear: no truncation. Each value errs by 2·EPS(|θ| + |θ_r| + π)
        // and ≤ 2 turns of wrap defect.
        let dth = wrap_angle(ahead.theta_e - behind.theta_e) / (2.0 * FD_STEP);
        let tol_theta = (2.0 * EPS * (q.theta.abs() + q_r.theta.abs() + PI) + 2.0 * TWO_PI_DEFECT) / FD_STEP;
        prop_assert!((dth - want.theta_e).abs() <= tol_theta, "θ̇_e: {dth} vs {}", want.theta_e);
    }

    /// Checks proofs/kinematics.md §3: moving q and q_r by one rigid motion leaves
    /// q_e = error_frame(q, q_r) unchanged, within the rounding of the motion and
    /// of the two error frames.
    #[test]
    fn error_frame_is_invariant_under_rigid_motion(
        q in pose_in_box(),
        q_r in pose_in_box(),
        m in rigid_motion(),
    ) {
        let (mq, mq_r) = (move_pose(&q, m), move_pose(&q_r, m));
        let still = error_frame(&q, &q_r);
        let moved = error_frame(&mq, &mq_r);
        // Each moved coordinate errs by ≤ 2·EPS·(|x| + |y| + |d|) (two products
        // with one-ulp sin/cos, two sums); their difference adds EPS/2 relative; the
        // rotation by θ_r + dθ (argument rounded by EPS·|θ_r + dθ|/2, sin/cos one
        // ulp) multiplies the difference Δ by an error ≤ EPS(2 + |θ_r + dθ|).
        let (dx, dy, dth) = m;
        let s = q.x.abs() + q.y.abs() + q_r.x.abs() + q_r.y.abs() + 2.0 * (dx.abs() + dy.abs());
        let delta = (mq.x - mq_r.x).abs() + (mq.y - mq_r.y).abs();
        let tol = 4.0 * EPS * s
            + EPS * delta * (2.0 + (q_r.theta + dth).abs())
            + frame_rounding(&mq, &mq_r)
            + frame_rounding(&q, &q_r);
        prop_assert!((moved.x_e - still.x_e).abs() <= tol, "x_e: {} vs {} (tol {tol:e})", moved.x_e, still.x_e);
        prop_assert!((moved.y_e - still.y_e).abs() <= tol, "y_e: {} vs {} (tol {tol:e})", moved.y_e, still.y_e);
        // θ + dθ, θ_r + dθ and both differences round by EPS/2 relative each; each
        // wrap removes ≤ 1 turn.
        let tol_theta = EPS * (2.0 * (q.theta.abs() + q_r.theta.abs() + dth.abs()) + PI) + 2.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(moved.theta_e, still.theta_e) <= tol_theta,
            "θ_e: {} vs {}", moved.theta_e, still.theta_e);
    }

    /// Checks proofs/kinematics.md §3: `from_error_frame` inverts `error_frame`,
    /// both ways round (q ↦ q_e ↦ q and q_e ↦ q ↦ q_e), θ up to the wrap, within
    /// the rounding of the two rotations.
    #[test]
    fn from_error_frame_inverts_error_frame(q in pose_in_box(), q_r in pose_in_box(), q_e in error_pose()) {
        // q ↦ q_e ↦ q: error_frame errs by frame_rounding, which the orthogonal
        // T(θ_r)ᵀ passes on (≤ √2× per coordinate); from_error_frame adds one ulp of
        // sin/cos times |x_e| + |y_e|, two products and two sums.
        let back = from_error_frame(&error_frame(&q, &q_r), &q_r);
        let size = (q.x - q_r.x).abs() + (q.y - q_r.y).abs();
        let tol = 2.0f64.sqrt() * frame_rounding(&q, &q_r)
            + EPS * (2.0 * size + q_r.x.abs().max(q_r.y.abs()) + q.x.abs().max(q.y.abs()));
        prop_assert!((back.x - q.x).abs() <= tol, "x: {} vs {} (tol {tol:e})", back.x, q.x);
        prop_assert!((back.y - q.y).abs() <= tol, "y: {} vs {} (tol {tol:e})", back.y, q.y);
        let tol_theta = 2.0 * EPS * (q.theta.abs() + q_r.theta.abs() + PI) + 2.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(back.theta, q.theta) <= tol_theta, "θ: {} vs {}", back.theta, q.theta);

        // q_e ↦ q ↦ q_e, over the whole accuracy domain of q_e.
        let p = from_error_frame(&q_e, &q_r);
        let again = error_frame(&p, &q_r);
        let size = q_e.x_e.abs() + q_e.y_e.abs();
        let tol = EPS * (2.0 * size + q_r.x.abs() + q_r.y.abs())
            + 2.0f64.sqrt() * frame_rounding(&p, &q_r);
        prop_assert!((again.x_e - q_e.x_e).abs() <= tol, "x_e: {} vs {} (tol {tol:e})", again.x_e, q_e.x_e);
        prop_assert!((again.y_e - q_e.y_e).abs() <= tol, "y_e: {} vs {} (tol {tol:e})", again.y_e, q_e.y_e);
        let tol_theta = 2.0 * EPS * (q_e.theta_e.abs() + q_r.theta.abs() + PI) + 3.0 * TWO_PI_DEFECT;
        prop_assert!(angle_gap(again.theta_e, q_e.theta_e) <= tol_theta,
            "θ_e: {} vs {}", again.theta_e, q_e.theta_e);
    }
}
