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
/// deterministic runner) the worst scaled errors were θ_d 1.5e-16, a 3.8e-16, α 1.9e-16,
/// b1 4.7e-16, b2 4.4e-16: about 2 ulps, so the bound holds with a margin of 2000.
const TOL: f64 = 1e-12;

/// The absolute floor of the metric: four units of the least subnormal. A subnormal result
/// has an absolute, not a relative, precision of 2⁻¹⁰⁷⁴ (proofs/circle-map.md §5).
const FLOOR: f64 = 4.0 * 4.940_656_458_412_465e-324;

/// The distance between two angles [rad], in [0, π]: fl(π) and −fl(π) are the same angle.
fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    if d > core::f64::consts::PI { (d - 2.0 * core::f64::consts::PI).abs() } else { d }
}

/// The errors of `circle::eval` at `q_e`, each divided by its scale (less the floor).
fn scaled_errors(q_e: &ErrorPose<f64>, e: &Exact) -> [(&'static str, f64); 5] {
    let z = circle::eval(q_e);
    let rel = |err: f64, scale: f64| if err <= FLOOR { 0.0 } else { (err - FLOOR) / scale };
    [
        ("theta_d", rel(angle_distance(z.theta_d, e.theta_d), e.theta_d.abs())),
        ("a", rel((z.a - e.a).abs(), e.a.abs())),
        ("alpha", rel(angle_distance(z.alpha, e.alpha), e.alpha_scale)),
        ("b1", rel((z.b1 - e.b1).abs(), e.b1_scale)),
        ("b2", rel((z.b2 - e.b2).abs(), e.b2_scale)),
    ]
}

fn check(q_e: &ErrorPose<f64>) -> Result<(), TestCaseError> {
    let e = exact(q_e.x_e, q_e.y_e, q_e.theta_e);
    for (name, err) in scaled_errors(q_e, &e) {
        prop_assert!(err <= TOL, "{name}: scaled error {err:e} at {q_e:?}; exact {e:?}; got {:?}", circle::eval(q_e));
    }
    Ok(())
}

proptest! {
    /// Checks proofs/circle-map.md §5: θ_d, a, α, b1, b2 are within 1e-12 of the exact values,
    /// relative to their scales, over the whole accuracy domain.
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
