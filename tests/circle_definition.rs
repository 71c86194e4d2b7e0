//! The rows b1, b2 of B(q_e) checked against their definition (eqs. (10)–(11),
//! proofs/circle-map.md §4), independently of every closed form: the literal
//! eqs. (6)–(8) are written once, generically over a dual-number type, and
//! differentiated by forward-mode automatic differentiation (`num-dual`).
//!
//! The first column of G(q_e) is (cos θ_e, sin θ_e, 0), so evaluating a and θ_d
//! at (x_e + t cos θ_e, y_e + t sin θ_e) with t the dual variable gives
//! b1 = ∂a·(cos θ_e, sin θ_e) and −b2 = ∂θ_d·(cos θ_e, sin θ_e) as the dual
//! parts. The second column is (0, 0, 1): the dual parts of a and α along it are
//! the second column (0, 1) of B.

mod common;

use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use num_dual::{Dual64, DualNum};
use proptest::prelude::*;
use sordalen::{ErrorPose, circle, wrap_angle};

/// One ulp at 1.
const EPS: f64 = f64::EPSILON;

/// 2π − fl(2π) [rad], the error of `wrap_angle` per turn removed
/// (proofs/kinematics.md §1).
const TWO_PI_DEFECT: f64 = 2.449_293_598_294_706_4e-16;

/// Largest error allowed between `circle::eval`'s b1 and the dual-number
/// derivative of the literal eq. (7), relative to |∇a| (≥ 1). The literal
/// form cancels near y_e = 0 (its ∂a/∂y_e is a difference of two terms ±1/β),
/// which bounds its loss by ~1/β² ≤ 1e6 ulps over |y_e|/|x_e| in [1e-3, 1e3];
/// the loss measured is far smaller. Measured: worst
/// 6.2e-13 over four runs of 20,000 cases (PROPTEST_CASES=20000,
/// `moderate_error_pose`; the runs' worsts were 4.1e-13 to 6.2e-13); set at
/// about 10× that.
const TOL_B1: f64 = 6e-12;

/// Largest error allowed between `circle::eval`'s b2 and minus the dual-number
/// derivative of the literal eq. (6), relative to |∇θ_d| = 2/ρ. Measured:
/// worst 7.8e-16 (3.5 ulps) over four runs of 20,000 cases
/// (PROPTEST_CASES=20000, `moderate_error_pose`); set at about 10× that.
const TOL_B2: f64 = 8e-15;

/// The arc length a(x_e, y_e) = (x_e² + y_e²)/y_e · arctan(y_e/x_e), eq. (7),
/// exactly as printed (undefined on y_e = 0 and x_e = 0).
fn arc_length<D: DualNum<Primitive = f64> + Copy>(x: D, y: D) -> D {
    (x * x + y * y) / y * (y / x).atan()
}

/// The tangent angle θ_d(x_e, y_e) = 2 arctan(y_e/x_e), eq. (6), exactly as
/// printed (off the origin and the y_e axis).
fn tangent_angle<D: DualNum<Primitive = f64> + Copy>(x: D, y: D) -> D {
    (y / x).atan() * 2.0
}

/// The orientation error α = e − 2πn(e), e = θ_e − θ_d, eq. (8), with the
/// integer n(e) chosen so that α ∈ (−π, π]; n is locally constant, so its dual
/// part is zero.
fn orientation_error<D: DualNum<Primitive = f64> + Copy>(x: D, y: D, theta_e: D) -> D {
    let e = theta_e - tangent_angle(x, y);
    let n = ((e.re() - PI) / (2.0 * PI)).ceil();
    e - 2.0 * PI * n
}

/// a and θ_d at (x_e + t·c_x, y_e + t·c_y) as dual numbers in t: the values and
/// the derivatives along the direction (c_x, c_y).
fn along(q_e: &ErrorPose<f64>, (c_x, c_y): (f64, f64)) -> (Dual64, Dual64) {
    let (x, y) = (Dual64::new(q_e.x_e, c_x), Dual64::new(q_e.y_e, c_y));
    (arc_length(x, y), tangent_angle(x, y))
}

/// The first column of G(q_e): the heading (cos θ_e, sin θ_e).
fn heading_of(q_e: &ErrorPose<f64>) -> (f64, f64) {
    let (sin, cos) = q_e.theta_e.sin_cos();
    (cos, sin)
}

/// |∇a| from two dual evaluations along the axes.
fn grad_a_norm(q_e: &ErrorPose<f64>) -> f64 {
    let (a_x, _) = along(q_e, (1.0, 0.0));
    let (a_y, _) = along(q_e, (0.0, 1.0));
    a_x.eps.hypot(a_y.eps)
}

/// b1 by the corrected eq. (12) (proofs/ERRATA.md §E1), with β = y_e/x_e and
/// θ_d = 2 arctan β: cos θ_e (θ_d/β − 1) + sin θ_e (θ_d/2·(1 − 1/β²) + 1/β).
fn corrected_eq_12(x: f64, y: f64, theta_e: f64) -> f64 {
    let beta = y / x;
    let theta_d = 2.0 * beta.atan();
    theta_e.cos() * (theta_d / beta - 1.0)
        + theta_e.sin() * (theta_d / 2.0 * (1.0 - 1.0 / (beta * beta)) + 1.0 / beta)
}

/// b1 by eq. (12) as printed, with 1 − 2/β² (proofs/ERRATA.md §E1).
fn printed_eq_12(x: f64, y: f64, theta_e: f64) -> f64 {
    let beta = y / x;
    let theta_d = 2.0 * beta.atan();
    theta_e.cos() * (theta_d / beta - 1.0)
        + theta_e.sin() * (theta_d / 2.0 * (1.0 - 2.0 / (beta * beta)) + 1.0 / beta)
}

/// Checks proofs/ERRATA.md §E1: eq. (12) as printed (1 − 2/β²) is not the
/// derivative of a along the heading: at (1, 1, π/2) and four more points it is
/// off the dual-number derivative of the literal eq. (7) by more than 0.1,
/// while the corrected form (1 − 1/β²) and `circle::eval` agree with it to
/// [`TOL_B1`].
#[test]
fn printed_eq_12_is_not_the_derivative_of_a() {
    let points = [
        (1.0, 1.0, FRAC_PI_2),
        (2.0, 1.0, 0.3),
        (-1.0, 0.5, 2.0),
        (3.0, -1.0, -2.5),
        (1.0, -3.0, -1.0),
    ];
    for (x, y, theta_e) in points {
        let q_e = ErrorPose::new(x, y, theta_e);
        let (a, _) = along(&q_e, heading_of(&q_e));
        let derivative = a.eps;
        let printed = printed_eq_12(x, y, theta_e);
        let corrected = corrected_eq_12(x, y, theta_e);
        let scale = grad_a_norm(&q_e);
        assert!(
            (printed - derivative).abs() > 0.1,
            "printed eq. (12) = {printed} is within 0.1 of ∂a = {derivative} at {q_e:?}"
        );
        assert!(
            (corrected - derivative).abs() <= TOL_B1 * scale,
            "corrected eq. (12) = {corrected} vs ∂a = {derivative} at {q_e:?}"
        );
        let b1 = circle::eval(&q_e).b1;
        assert!(
            (b1 - derivative).abs() <= TOL_B1 * scale,
            "b1 = {b1} vs ∂a = {derivative} at {q_e:?}"
        );
    }
    // The worked value of §E1: at (1, 1, π/2) the derivative is 1 (the cart heads
    // along the tangent), the printed form 1 − π/4.
    let q_e = ErrorPose::new(1.0, 1.0, FRAC_PI_2);
    let (a, _) = along(&q_e, heading_of(&q_e));
    assert!(
        (a.eps - 1.0).abs() <= 4.0 * EPS,
        "∂a = {} at (1, 1, π/2)",
        a.eps
    );
    assert!((printed_eq_12(1.0, 1.0, FRAC_PI_2) - (1.0 - PI / 4.0)).abs() <= 4.0 * EPS);
}

proptest! {
    /// Checks proofs/circle-map.md §2: b1 is the derivative of the literal eq. (7)
    /// along the first column (cos θ_e, sin θ_e, 0) of G(q_e), computed by dual
    /// numbers, within [`TOL_B1`]·|∇a|.
    #[test]
    fn b1_is_the_directional_derivative_of_a(q_e in moderate_error_pose()) {
        let z = circle::eval(&q_e);
        let (a, _) = along(&q_e, heading_of(&q_e));
        let scale = grad_a_norm(&q_e);
        let err = (z.b1 - a.eps).abs() / scale;
        prop_assert!(err <= TOL_B1, "b1 = {} vs ∂a = {} (error {err:e}·|∇a|) at {q_e:?}", z.b1, a.eps);
    }

    /// Checks proofs/circle-map.md §3: b2 is minus the derivative of the literal
    /// eq. (6) along the first column (cos θ_e, sin θ_e, 0) of G(q_e), computed by
    /// dual numbers, within [`TOL_B2`]·|∇θ_d| = [`TOL_B2`]·2/ρ.
    #[test]
    fn b2_is_minus_the_directional_derivative_of_theta_d(q_e in moderate_error_pose()) {
        let z = circle::eval(&q_e);
        let (_, theta_d) = along(&q_e, heading_of(&q_e));
        let scale = 2.0 / q_e.x_e.hypot(q_e.y_e);
        let err = (z.b2 + theta_d.eps).abs() / scale;
        prop_assert!(err <= TOL_B2, "b2 = {} vs −∂θ_d = {} (error {err:e}·2/ρ) at {q_e:?}", z.b2, -theta_d.eps);
    }

    /// Checks proofs/circle-map.md §4: along the second column (0, 0, 1) of
    /// G(q_e) the dual-number derivatives of the literal eqs. (7)–(8) are
    /// ∂a/∂θ_e = 0 and ∂α/∂θ_e = 1 exactly, so ż₂ gains exactly ω; and
    /// `circle::eval` agrees: turning θ_e by δ leaves a and θ_d unchanged (bit for
    /// bit, as they do not read θ_e) and moves α by δ mod 2π, up to rounding.
    #[test]
    fn alpha_moves_one_to_one_with_theta_e(q_e in moderate_error_pose(), delta in -1.0f64..=1.0) {
        let (x, y) = (Dual64::from_re(q_e.x_e), Dual64::from_re(q_e.y_e));
        let theta_e = Dual64::new(q_e.theta_e, 1.0);
        // Exact by construction of dual arithmetic: the dual part of θ_e − θ_d − 2πn
        // is 1 − 0 − 0, and a does not involve θ_e.
        prop_assert_eq!(orientation_error(x, y, theta_e).eps, 1.0);
        prop_assert_eq!(arc_length(x, y).eps, 0.0);
        // The literal α agrees with the code's α (both in (−π, π]).
        let z = circle::eval(&q_e);
        let literal = orientation_error(x, y, theta_e).re;
        prop_assert!(angle_gap(literal, z.alpha) <= 4.0 * EPS * (q_e.theta_e.abs() + PI) + 2.0 * TWO_PI_DEFECT,
            "literal α = {literal} vs α = {} at {q_e:?}", z.alpha);

        let turned = circle::eval(&ErrorPose::new(q_e.x_e, q_e.y_e, q_e.theta_e + delta));
        prop_assert_eq!(turned.a.to_bits(), z.a.to_bits());
        prop_assert_eq!(turned.theta_d.to_bits(), z.theta_d.to_bits());
        // θ_e + δ, and each α's subtraction, round by EPS/2 relative; each wrap
        // removes at most one turn.
        let tol = EPS * (2.0 * (q_e.theta_e.abs() + delta.abs()) + 2.0 * PI) + 3.0 * TWO_PI_DEFECT;
        let moved = wrap_angle(turned.alpha - z.alpha);
        prop_assert!((moved - delta).abs() <= tol, "α moved by {moved} for δ = {delta} at {q_e:?}");
    }
}

/// |wrap(a − b)|: the distance of two angles on the circle [rad].
fn angle_gap(a: f64, b: f64) -> f64 {
    wrap_angle(a - b).abs()
}
