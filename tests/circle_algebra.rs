//! Algebraic properties of the circle map z = F(q_e) = (a, α) and of the rows
//! b1, b2 of B(q_e) (proofs/circle-map.md), checked against bounds derived
//! here rather than against another implementation.
//!
//! Rounding bounds are written in units of `EPS` = 2⁻⁵² (one ulp at 1).
//! `circle::eval` is taken to err by at most `EVAL_ULPS` ulps relative to the
//! scale of each output (proofs/circle-map.md §5: "each within a few ulps").

mod common;

use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::frame::from_error_frame;
use sordalen::{Command, ErrorPose, Pose, circle, error_frame, wrap_angle};

/// One ulp at 1.
const EPS: f64 = f64::EPSILON;

/// The smallest positive subnormal: the absolute rounding unit below 2⁻¹⁰²².
const MIN_SUBNORMAL: f64 = 5e-324;

/// 2π − fl(2π) [rad], the error of `wrap_angle` per turn removed
/// (proofs/kinematics.md §1).
const TWO_PI_DEFECT: f64 = 2.449_293_598_294_706_4e-16;

/// The error allowed to one evaluation of `circle::eval`, in ulps of the scale
/// of each output: §5 bounds each intermediate by a few ulps; 8 leaves room.
const EVAL_ULPS: f64 = 8.0;

/// Relative error allowed to |a| against ρ and (π/2)ρ in
/// `arc_length_lies_between_chord_and_half_circle`: ρ = hypot (≤ 1 ulp), x̂ and
/// ŷ (1 division each after ρ), φ = atan2 (≤ 2 ulps), q = φ/sin φ (1 division),
/// a = sρq (2 products): ≤ 7 roundings of ≤ 1 ulp, so 8·EPS.
const ARC_BOUND_RELATIVE: f64 = 8.0 * EPS;

/// √(1 + π²/4), the largest |∇a| = √(1 + m²) (proofs/circle-map.md §2).
const GRAD_A_MAX: f64 = 1.862_095_889_118_586_6;

/// Suprema over the unit circle of ρ^{k−1}·|D^k a[e, …, e]| for k = 2, 3 (unit
/// directions e): π and 7.0205, computed from the literal eq. (7) in 60-digit
/// arithmetic (sympy/mpmath) on 401 positions × 180 directions over the half
/// plane x_e ≥ 0 (a is odd in x_e, so the other half is the same); rounded up
/// with 1 % to spare. a is homogeneous of degree 1, so on a circle of radius ρ
/// they scale as ρ^{1−k}.
const D2_A_MAX: f64 = 3.18;
/// See [`D2_A_MAX`].
const D3_A_MAX: f64 = 7.10;

/// The time step of the central differences in
/// `z_rate_is_b_times_u_along_short_motions`, as a fraction η of the time
/// scale T = 1/(|v|/ρ + |ω|). The truncation error is then η²·C·|v|/6 with
/// C ≤ 3·D2_A_MAX for a, and the rounding error ≈ 20·EPS·(|v| + ρ|ω|)/η; the
/// two balance near η = (120·EPS/C)^⅓ ≈ 1.3e-5.
const FD_FRACTION: f64 = 1e-5;

/// m(θ_d) = (θ_d − sin θ_d)/(1 − cos θ_d), literally (proofs/circle-map.md §2),
/// with a bound on its own rounding error: the numerator errs by
/// EPS(|sin θ_d| + |N|/2), the denominator by EPS(|cos θ_d| + D/2), the quotient
/// by EPS/2 relative.
fn literal_m(theta_d: f64) -> (f64, f64) {
    let (sin, cos) = theta_d.sin_cos();
    let (n, d) = (theta_d - sin, 1.0 - cos);
    let m = n / d;
    let e_n = EPS * (sin.abs() + n.abs() / 2.0);
    let e_d = EPS * (cos.abs() + d / 2.0);
    (m, (e_n + m.abs() * e_d) / d + EPS * m.abs())
}

/// θ_d = 2 arctan(y_e/x_e), literally (eq. (6)), on the branch of the cart's
/// half plane: for x_e = ±0 (the set 𝒟) with x_e = +0, the limit from x_e > 0
/// (proofs/singular-sets.md §2), ±π with the sign of y_e.
///
/// m must be evaluated on this branch: m(±π) = ±π/2 differ, and where the
/// exact θ_d lies in (−π, −fl(π)) (x_e < 0, |x_e| ≲ 6e-17·|y_e|) it rounds to
/// −fl(π), which `circle::eval` reports as +fl(π) by the (−π, π] convention
/// while a and b1 stay on the x_e < 0 branch.
fn branch_theta_d(q_e: &ErrorPose<f64>) -> f64 {
    let x = if q_e.x_e == 0.0 { 0.0 } else { q_e.x_e };
    2.0 * (q_e.y_e / x).atan()
}

/// A bound on the rounding error of each position coordinate of
/// `q.advance(u, h)` [m] (derived in tests/kinematics.rs).
fn advance_rounding(q: &Pose<f64>, u: Command<f64>, h: f64) -> f64 {
    let vh = (u.v * h).abs();
    EPS * (q.x.abs() + q.y.abs() + vh * (8.0 + q.theta.abs() + (u.omega * h).abs()))
}

/// The circle map at the pose `p` read as an error (x_e, y_e, θ_e).
fn eval_at(p: &Pose<f64>) -> sordalen::CircleMap<f64> {
    circle::eval(&ErrorPose::new(p.x, p.y, p.theta))
}

/// Checks proofs/singular-sets.md §2: on 𝒟 (x_e = ±0, y_e ≠ 0) the arc length
/// is the limit from x_e > 0, a = (π/2)|y_e| ≥ 0, for either sign of zero and
/// of y_e, from subnormal to the largest |y_e| (where it saturates at `MAX`).
#[test]
fn arc_length_is_nonnegative_on_the_y_axis() {
    let sizes = [
        MIN_SUBNORMAL,
        1e-310,
        f64::MIN_POSITIVE,
        1e-300,
        1e-9,
        1.0,
        7.5,
        1e6,
        1e300,
        f64::MAX,
    ];
    for x in [0.0, -0.0] {
        for d in sizes {
            for y in [d, -d] {
                for theta_e in [0.0, 1.0, -PI / 2.0, PI] {
                    let a = circle::eval(&ErrorPose::new(x, y, theta_e)).a;
                    let want = FRAC_PI_2 * d;
                    assert!(a >= 0.0, "a = {a:e} < 0 at ({x:e}, {y:e}, {theta_e})");
                    if want.is_finite() {
                        // a = ρ·q(π/2) with q = (π/2)/1: two roundings, and one more
                        // for subnormal ρ (absolute MIN_SUBNORMAL).
                        assert!(
                            (a - want).abs() <= 2.0 * EPS * want + MIN_SUBNORMAL,
                            "a = {a:e}, want {want:e}"
                        );
                    } else {
                        assert_eq!(a, f64::MAX, "saturated a at y_e = {y:e}");
                    }
                }
            }
        }
    }
}

/// Checks proofs/circle-map.md §2: next to 𝒟 on the x_e < 0 side, where the
/// exact θ_d ∈ (−π, −fl(π)) rounds to −fl(π) and is reported as +fl(π), b1 is
/// still cos α − m sin α with m on the cart's branch, m(−π) = −π/2 (a < 0
/// there). From the shrunk failure of `b1_equals_cos_alpha_minus_m_sin_alpha`
/// when it evaluated m at the reported θ_d (a fault of the test, not the code).
#[test]
fn b1_takes_m_on_the_branch_of_x_e_next_to_d() {
    let q_e = ErrorPose::new(-1.910_226_127_738_517_5e-96, 1.0, -1.369_742_525_313_179);
    let z = circle::eval(&q_e);
    assert_eq!(z.theta_d, PI, "θ_d is reported in (−π, π]");
    assert!(z.a < 0.0, "a has the sign of x_e");
    let (sin, cos) = z.alpha.sin_cos();
    let want = cos + FRAC_PI_2 * sin;
    assert!(
        (z.b1 - want).abs() <= 16.0 * EPS,
        "b1 = {} vs cos α + (π/2) sin α = {want}",
        z.b1
    );
    let wrong_branch = cos - FRAC_PI_2 * sin;
    assert!(
        (z.b1 - wrong_branch).abs() > 1.0,
        "b1 = {} is on the x_e > 0 branch",
        z.b1
    );
}

proptest! {
    /// Checks proofs/circle-map.md §3: |b2·a| ≤ π, |b2| ≤ 2/ρ and |b1| ≤ √(1 + π²/4) at every
    /// pose of the plane and next to the singular sets, to the rounding of each (4 ulps of the
    /// bound), and the product the law uses, `b2_a`, is b2·a to 16ε·π (each is accurate to a few
    /// ulps of its scale, and the scale of b2·a is at most π) where b2 does not saturate and a is
    /// normal.
    #[test]
    fn b2_a_and_b2_and_b1_are_bounded(
        q_e in prop_oneof![error_pose(), axis_error_pose(), edge_error_pose()],
    ) {
        let z = circle::eval(&q_e);
        let round = 1.0 + 4.0 * f64::EPSILON;
        prop_assert!(z.b2_a.abs() <= PI * round, "|b2·a| = {} at {q_e:?}", z.b2_a.abs());
        let rho = q_e.x_e.hypot(q_e.y_e);
        if rho > 0.0 && (2.0 / rho).is_finite() {
            prop_assert!(z.b2.abs() <= 2.0 / rho * round, "|b2| = {:e}, 2/ρ = {:e}", z.b2.abs(), 2.0 / rho);
        }
        let b1_max = (1.0 + PI * PI / 4.0).sqrt();
        prop_assert!(z.b1.abs() <= b1_max * round, "|b1| = {} at {q_e:?}", z.b1.abs());
        // Where b2 saturates (2/ρ beyond the float range) or a is subnormal, b2·a in floating point
        // is not the product the law needs; b2_a is formed without either (singular-sets.md §5).
        let product = z.b2 * z.a;
        let normal = z.b2.abs() < f64::MAX && z.a.abs() >= f64::MIN_POSITIVE;
        if normal && product.is_finite() && product.abs() > 1e-300 {
            prop_assert!(
                (z.b2_a - product).abs() <= 16.0 * f64::EPSILON * PI,
                "b2_a = {:e}, b2·a = {product:e} at {q_e:?}",
                z.b2_a
            );
        }
    }

    /// Checks proofs/circle-map.md §1: for x_e ≠ 0 the arc length a is nonzero and
    /// has the sign of x_e (an exact statement about signs: no tolerance), down
    /// to subnormal x_e next to 𝒟.
    #[test]
    fn arc_length_has_the_sign_of_x_e(q_e in off_d_error_pose()) {
        let a = circle::eval(&q_e).a;
        prop_assert!(a != 0.0, "a = 0 at {q_e:?}");
        prop_assert_eq!(a.is_sign_positive(), q_e.x_e.is_sign_positive(), "a = {:e} at {:?}", a, q_e);
    }

    /// Checks proofs/circle-map.md §1: ρ ≤ |a| ≤ (π/2)ρ, the arc is at least the
    /// chord and at most a half circle, within [`ARC_BOUND_RELATIVE`] and one
    /// subnormal unit per rounding at subnormal distances.
    #[test]
    fn arc_length_lies_between_chord_and_half_circle(q_e in prop_oneof![error_pose(), edge_error_pose()]) {
        let a = circle::eval(&q_e).a.abs();
        let rho = q_e.x_e.hypot(q_e.y_e);
        let slack = 8.0 * MIN_SUBNORMAL;
        prop_assert!(a >= rho * (1.0 - ARC_BOUND_RELATIVE) - slack, "|a| = {a:e} < ρ = {rho:e} at {q_e:?}");
        prop_assert!(a <= FRAC_PI_2 * rho * (1.0 + ARC_BOUND_RELATIVE) + slack,
            "|a| = {a:e} > (π/2)ρ = {:e} at {q_e:?}", FRAC_PI_2 * rho);
    }

    /// Checks proofs/circle-map.md §1: θ_d and α are in (−π, π] over the accuracy
    /// domain and on and next to every singular set.
    #[test]
    fn theta_d_and_alpha_lie_in_half_open_interval(q_e in prop_oneof![error_pose(), edge_error_pose()]) {
        let z = circle::eval(&q_e);
        prop_assert!(z.theta_d > -PI && z.theta_d <= PI, "θ_d = {:e} at {:?}", z.theta_d, q_e);
        prop_assert!(z.alpha > -PI && z.alpha <= PI, "α = {:e} at {:?}", z.alpha, q_e);
    }

    /// Checks proofs/circle-map.md §1: α ≡ θ_e − θ_d (mod 2π): the residual
    /// (θ_e − θ_d) − α is a whole number of turns k·fl(2π), up to the rounding of
    /// the two subtractions and |k| wrap defects.
    #[test]
    fn alpha_is_theta_e_minus_theta_d_mod_two_pi(q_e in prop_oneof![error_pose(), edge_error_pose()]) {
        let z = circle::eval(&q_e);
        let residual = (q_e.theta_e - z.theta_d) - z.alpha;
        let k = (residual / (2.0 * PI)).round();
        let off = (residual - k * (2.0 * PI)).abs();
        let tol = EPS * (q_e.theta_e.abs() + z.theta_d.abs() + z.alpha.abs()) + k.abs() * TWO_PI_DEFECT;
        prop_assert!(off <= tol, "α = {:e}, θ_e − θ_d = {:e}: off by {off:e} from {k} turns", z.alpha, q_e.theta_e - z.theta_d);
    }

    /// Checks proofs/circle-map.md §2: b1 = cos α − m(θ_d)·sin α with the literal
    /// m(θ_d) = (θ_d − sin θ_d)/(1 − cos θ_d), for |y_e|/|x_e| ≥ 1e-4 (where the
    /// literal m keeps precision) and on 𝒟 (m(π) = π/2).
    #[test]
    fn b1_equals_cos_alpha_minus_m_sin_alpha(
        q_e in prop_oneof![4 => error_pose_at_ratio(1e-4..=1e300), 1 => y_axis_error_pose()],
    ) {
        let z = circle::eval(&q_e);
        let theta_d = branch_theta_d(&q_e);
        let (m, m_error) = literal_m(theta_d);
        let (sin, cos) = z.alpha.sin_cos();
        let want = cos - m * sin;
        // The literal m's error, and |m′| ≤ 1 times the rounding of the literal
        // θ_d (2·EPS·π), both times |sin α|; the rounding of α itself (reported
        // wrapped: EPS(|θ_e| + |θ_d|)/2 plus one defect), which moves the closed
        // form by (1 + |m|) times that; cos, sin, product, sum and the code's b1,
        // EVAL_ULPS each on the scale 1 + |m|.
        let alpha_error = EPS * (q_e.theta_e.abs() + z.theta_d.abs()) + TWO_PI_DEFECT;
        let tol = sin.abs() * (m_error + 2.0 * EPS * PI)
            + (1.0 + m.abs()) * (alpha_error + (4.0 + EVAL_ULPS) * EPS);
        prop_assert!((z.b1 - want).abs() <= tol,
            "b1 = {} vs cos α − m sin α = {want} (m = {m}, tol {tol:e}) at {q_e:?}", z.b1);
    }

    /// Checks proofs/circle-map.md §6: moving q and q_r by one rigid motion leaves
    /// (θ_d, a, α, b1, b2) unchanged, within the rounding of the motion and of the
    /// two error frames propagated through the gradients of each output, plus
    /// the rounding of the two evaluations. q_e is built a margin from the
    /// discontinuities (|x_e| ≥ 2e-6·ρ, |α| ≤ π − 2e-6), where perturbations of
    /// ~1e-13 cannot flip a branch.
    #[test]
    fn circle_map_is_invariant_under_rigid_motion(
        q_e in smooth_error_pose(1e-6, 1e-6),
        q_r in pose_in_box(),
        motion in rigid_motion(),
    ) {
        let q = from_error_frame(&q_e, &q_r);
        let (mq, mq_r) = (move_pose(&q, motion), move_pose(&q_r, motion));
        let (e0, e1) = (error_frame(&q, &q_r), error_frame(&mq, &mq_r));
        let (z0, z1) = (circle::eval(&e0), circle::eval(&e1));

        // |e1 − e0| per coordinate, as derived in tests/kinematics.rs
        // (error_frame_is_invariant_under_rigid_motion); √2 for the Euclidean norm.
        let (dx, dy, dth) = motion;
        let s = q.x.abs() + q.y.abs() + q_r.x.abs() + q_r.y.abs() + 2.0 * (dx.abs() + dy.abs());
        let diff = |p: &Pose<f64>, r: &Pose<f64>| (p.x - r.x).abs() + (p.y - r.y).abs();
        let per_coordinate = 4.0 * EPS * s
            + EPS * diff(&mq, &mq_r) * (2.0 + (q_r.theta + dth).abs())
            + 2.0 * EPS * (diff(&mq, &mq_r) + diff(&q, &q_r));
        let d_pos = 2.0f64.sqrt() * per_coordinate;
        let d_theta = EPS * (2.0 * (q.theta.abs() + q_r.theta.abs() + dth.abs()) + PI) + 2.0 * TWO_PI_DEFECT;

        let rho = e0.x_e.hypot(e0.y_e) - d_pos;
        let (m, _) = literal_m(z0.theta_d);
        let eval = EVAL_ULPS * EPS;
        // a: |∇a| ≤ √(1 + π²/4).
        let tol_a = GRAD_A_MAX * d_pos + 2.0 * eval * z0.a.abs();
        // θ_d: |∇θ_d| = 2/ρ.
        let tol_theta_d = 2.0 * d_pos / rho + 2.0 * eval * PI;
        // α = θ_e − θ_d.
        let tol_alpha = tol_theta_d + d_theta + 2.0 * eval * 2.0 * PI;
        // b1 = cos α − m(θ_d) sin α: |∂/∂α| ≤ √(1 + m²) ≤ √(1 + π²/4), |m′| ≤ 1 on [−π, π].
        let tol_b1 = GRAD_A_MAX * tol_alpha + tol_theta_d + 2.0 * eval * (1.0 + m.abs());
        // b2 = 2(y_e cos θ_e − x_e sin θ_e)/ρ²: |∇_(x,y) b2| ≤ 6/ρ², |∂b2/∂θ_e| ≤ 2/ρ.
        let tol_b2 = 6.0 * d_pos / (rho * rho) + 2.0 * d_theta / rho + 2.0 * eval * 2.0 / rho;

        prop_assert!((z1.a - z0.a).abs() <= tol_a, "a: {} vs {} (tol {tol_a:e})", z1.a, z0.a);
        prop_assert!((z1.theta_d - z0.theta_d).abs() <= tol_theta_d,
            "θ_d: {} vs {} (tol {tol_theta_d:e})", z1.theta_d, z0.theta_d);
        prop_assert!((z1.alpha - z0.alpha).abs() <= tol_alpha, "α: {} vs {} (tol {tol_alpha:e})", z1.alpha, z0.alpha);
        prop_assert!((z1.b1 - z0.b1).abs() <= tol_b1, "b1: {} vs {} (tol {tol_b1:e})", z1.b1, z0.b1);
        prop_assert!((z1.b2 - z0.b2).abs() <= tol_b2, "b2: {} vs {} (tol {tol_b2:e})", z1.b2, z0.b2);
    }

    /// Checks proofs/circle-map.md §4: ż = B(q_e)u. Along the exact motion
    /// q_e(t) = q_e.advance(u, t) with u constant, the central differences of
    /// a(t) and α(t) are b1·v and b2·v + ω, within the truncation error h²/6·|z‴|
    /// (|z‴| bounded from the derivatives of a and θ_d, see [`D2_A_MAX`]) and the
    /// rounding error E/h of the two evaluations. q_e is a margin from 𝒟, the
    /// origin and ℰ (|x_e| ≥ 2e-3·ρ, |α| ≤ π − 2e-3), which the motion, of length
    /// ≤ 1e-5·ρ, cannot cross.
    #[test]
    fn z_rate_is_b_times_u_along_short_motions(q_e in smooth_error_pose(1e-3, 1e-3), u in command()) {
        let start = q_e.as_pose();
        let z = circle::eval(&q_e);
        let rho = q_e.x_e.hypot(q_e.y_e);
        let (v, w) = (u.v.abs(), u.omega.abs());
        let rate = v / rho + w;
        let h = if rate > 0.0 { FD_FRACTION / rate } else { 1.0 };
        let (ahead, behind) = (eval_at(&start.advance(u, h)), eval_at(&start.advance(u, -h)));

        // Truncation: (f(h) − f(−h))/2h − f′(0) ≤ h²/6·max|f‴|. Along the motion,
        // a‴ = v³D³a[e,e,e] + 3v²ω D²a[e,e⊥] − vω²∇a·e and, with θ_d = 2·(polar
        // angle), whose k-th derivative has norm 2(k−1)!/ρ^k, α‴ = −θ_d‴ is bounded
        // by 2(2v³/ρ³ + 3v²ω/ρ² + vω²/ρ). ρ stays above ρ(1 − η) on the motion.
        let r = rho * (1.0 - FD_FRACTION);
        let a3 = D3_A_MAX * v.powi(3) / (r * r) + 3.0 * D2_A_MAX * v * v * w / r + GRAD_A_MAX * v * w * w;
        let alpha3 = 2.0 * (2.0 * v.powi(3) / r.powi(3) + 3.0 * v * v * w / (r * r) + v * w * w / r);
        // Rounding: each end point of advance errs by `advance_rounding` per
        // coordinate (√2 in norm), moving a by |∇a| and θ_d by 2/ρ times that; its
        // heading by EPS(|θ_e| + |ωh|)/2 plus a defect; eval adds EVAL_ULPS on the
        // scale of each output. The difference of two such values over 2h errs by E/h.
        let pos = 2.0f64.sqrt() * advance_rounding(&start, u, h);
        let e_a = GRAD_A_MAX * pos + EVAL_ULPS * EPS * FRAC_PI_2 * rho * (1.0 + FD_FRACTION);
        let e_alpha = 2.0 * pos / r + EPS * (q_e.theta_e.abs() + w * h) + TWO_PI_DEFECT + EVAL_ULPS * EPS * 2.0 * PI;
        let (m, _) = literal_m(z.theta_d);
        let tol_a = h * h / 6.0 * a3 + e_a / h + EVAL_ULPS * EPS * (1.0 + m.abs()) * v;
        let tol_alpha = h * h / 6.0 * alpha3 + e_alpha / h + EVAL_ULPS * EPS * (2.0 / rho) * v + EPS * w;

        let a_rate = (ahead.a - behind.a) / (2.0 * h);
        let alpha_rate = wrap_angle(ahead.alpha - behind.alpha) / (2.0 * h);
        prop_assert!((a_rate - z.b1 * u.v).abs() <= tol_a,
            "ȧ = {a_rate} vs b1 v = {} (tol {tol_a:e}, h {h:e}) at {q_e:?}, {u:?}", z.b1 * u.v);
        prop_assert!((alpha_rate - (z.b2 * u.v + u.omega)).abs() <= tol_alpha,
            "α̇ = {alpha_rate} vs b2 v + ω = {} (tol {tol_alpha:e}, h {h:e}) at {q_e:?}, {u:?}", z.b2 * u.v + u.omega);
    }
}
