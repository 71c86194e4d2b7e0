//! Accuracy of the circle map in f64 against an arbitrary-precision evaluation of the paper's
//! literal formulas (proofs/circle-map.md §5).

mod common;

use common::oracle::{Exact, exact};
use common::strategies::*;
use proptest::prelude::*;
use sordalen::{ErrorPose, circle};

/// The required accuracy of every output, relative to its scale (proofs/circle-map.md §5).
///
/// Measured: over 40,000 cases (20,000 each of `error_pose()` and `axis_error_pose()`, proptest's
/// deterministic runner) the worst scaled errors were θ_d 1.5e-16, a 4.3e-16, α 1.9e-16,
/// b1 4.7e-16, b2 4.4e-16: about 2 ulps, so the bound holds with a margin of 2000.
const TOL: f64 = 1e-12;

/// ◇ The tight guard on the same errors: 16ε of the scale (3.6e-15), 7.6 times the worst measured
/// (b1, 4.7e-16 = 2.1ε), so that a tenfold loss of accuracy fails even though [`TOL`], the
/// requirement, would still hold.
const GUARD: f64 = 16.0 * f64::EPSILON;

/// The absolute floor of the metric: four units of the least subnormal. A subnormal result
/// has an absolute, not a relative, precision of 2⁻¹⁰⁷⁴ (proofs/circle-map.md §5).
const FLOOR: f64 = 4.0 * f64::from_bits(1);

/// The distance between two angles [rad], in [0, π]: fl(π) and −fl(π) are the same angle.
fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    if d > core::f64::consts::PI {
        (d - 2.0 * core::f64::consts::PI).abs()
    } else {
        d
    }
}

/// The errors of `circle::eval` at `q_e`, each divided by its scale (less the floor).
fn scaled_errors(q_e: &ErrorPose<f64>, e: &Exact) -> [(&'static str, f64); 5] {
    let z = circle::eval(q_e);
    let rel = |err: f64, scale: f64| {
        if err <= FLOOR {
            0.0
        } else {
            (err - FLOOR) / scale
        }
    };
    [
        (
            "theta_d",
            rel(angle_distance(z.theta_d, e.theta_d), e.theta_d.abs()),
        ),
        ("a", rel((z.a - e.a).abs(), e.a.abs())),
        (
            "alpha",
            rel(angle_distance(z.alpha, e.alpha), e.alpha_scale),
        ),
        ("b1", rel((z.b1 - e.b1).abs(), e.b1_scale)),
        ("b2", rel((z.b2 - e.b2).abs(), e.b2_scale)),
    ]
}

fn check(q_e: &ErrorPose<f64>) -> Result<(), TestCaseError> {
    let e = exact(q_e.x_e, q_e.y_e, q_e.theta_e);
    for (name, err) in scaled_errors(q_e, &e) {
        prop_assert!(
            err <= TOL,
            "{name}: scaled error {err:e} at {q_e:?}; exact {e:?}; got {:?}",
            circle::eval(q_e)
        );
        prop_assert!(
            err <= GUARD,
            "{name}: scaled error {err:e} above the tight guard {GUARD:e} at {q_e:?}",
        );
    }
    Ok(())
}

proptest! {
    /// Checks proofs/circle-map.md §5: θ_d, a, α, b1, b2 are within 1e-12 of the exact values,
    /// relative to their scales, over the whole accuracy domain, and within the tight guard of
    /// 16ε.
    #[test]
    fn circle_map_matches_high_precision_oracle(q_e in error_pose()) {
        check(&q_e)?;
    }

    /// Checks proofs/circle-map.md §5: the same accuracy next to the singular sets: the axes
    /// exactly and within a few ulps, tiny and huge distances.
    #[test]
    fn circle_map_is_accurate_at_the_edges(q_e in axis_error_pose()) {
        check(&q_e)?;
    }
}

/// The accuracy the series for m attains, relative to S_b1 (proofs/circle-map.md §5): 12ε. Measured
/// (◇): worst 5.7e-16 (2.6ε) over 40,000 evaluations of the domain of
/// [`series_for_m_is_accurate_to_a_few_ulps`]; set at about 5× that. Dropping or flipping its last
/// term, u¹⁴/17! ≈ 2.8e-15·u¹⁴, moves b1 by up to 9e-15·S_b1 there, which this detects for
/// |θ_d| > 0.92; the requirement [`TOL`] would not.
const SERIES_TOL: f64 = 12.0 * f64::EPSILON;

proptest! {
    /// Checks proofs/circle-map.md §5: where m comes from the truncated series (|θ_d| in [0.5, 1),
    /// next to the switch to the direct quotient, where the omitted terms are largest), b1 is
    /// within [`SERIES_TOL`]·S_b1 of the oracle: at a random heading, and at θ_e = θ_d + π/2,
    /// where b1 = −m.
    #[test]
    fn series_for_m_is_accurate_to_a_few_ulps(
        f in 0.0..=1.0f64,
        sign_phi in sign(),
        sign_x in sign(),
        rho in log_uniform(1e-3..=1e3),
        theta_e in heading(),
    ) {
        // θ_d = 2φ with |φ| in [0.25, 0.5).
        let phi = sign_phi * (0.25 + 0.25 * f).min(0.499_999_9);
        let (x, y) = (sign_x * rho * phi.cos(), sign_x * rho * phi.sin());
        for th in [theta_e, 2.0 * phi + core::f64::consts::FRAC_PI_2] {
            let q_e = ErrorPose::new(x, y, th);
            let (z, e) = (circle::eval(&q_e), exact(x, y, th));
            let err = (z.b1 - e.b1).abs() / e.b1_scale;
            prop_assert!(err <= SERIES_TOL, "b1 error {err:e} of S_b1 at {q_e:?}: {} vs {}", z.b1, e.b1);
        }
    }
}

/// Checks proofs/circle-map.md §1: θ_d just above −π (x_e slightly negative, y_e > 0) rounds to
/// −fl(π) and is reported as fl(π), the same angle. Shrunk failure of
/// `circle_map_matches_high_precision_oracle` (regression file), when angles were compared as
/// numbers.
#[test]
fn theta_d_next_to_minus_pi_is_the_same_angle() {
    let q_e = ErrorPose::new(-1.422_299_259_446_399_1e-176, 1.0, 0.0);
    let z = circle::eval(&q_e);
    assert_eq!(z.theta_d, core::f64::consts::PI);
    assert_eq!(
        angle_distance(z.theta_d, exact(q_e.x_e, q_e.y_e, q_e.theta_e).theta_d),
        0.0
    );
    check(&q_e).expect("accurate");
}

/// Checks proofs/circle-map.md §5: a subnormal θ_d is accurate to a unit of the least subnormal,
/// the floor of the metric. Shrunk failure of `circle_map_is_accurate_at_the_edges`, when the
/// metric had no floor.
#[test]
fn subnormal_theta_d_is_within_the_floor() {
    check(&ErrorPose::new(7.063_236_831_239_666e-5, 1e-323, 0.0)).expect("accurate");
}

/// Checks proofs/circle-map.md §5: b2 with a subnormal y_e is rounded once at its own magnitude.
/// Shrunk failure of `circle_map_is_accurate_at_the_edges`, when b2 was formed from the rounded
/// unit vector ŷ = y_e/ρ (scaled error 4.4e-6).
#[test]
fn b2_with_subnormal_y_e_is_rounded_once() {
    check(&ErrorPose::new(0.001_481_494_109_708_180_3, 5e-324, 0.0)).expect("accurate");
}
