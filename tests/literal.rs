//! The real step against the literal transcription of the paper (proofs/performance.md §3).

#[path = "common/oracle.rs"]
mod oracle;

use sordalen::{ErrorPose, Pose, circle, literal};

/// The accuracy bound of the circle map, proofs/circle-map.md §5.
const TOL: f64 = 1e-12;

/// Next to the x_e axis the literal transcription's largest error exceeds this (relative to the
/// scales of proofs/circle-map.md §5): the literal eq. (12) cancels catastrophically as β → 0.
const LITERAL_AXIS_ERROR: f64 = 1e-6;

/// Deterministic uniform numbers in [0, 1): a 64-bit LCG (Knuth's MMIX constants).
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The largest error of (a, α, b1, b2), each relative to its scale, of the real circle map and of
/// the literal one, at the error q_e.
fn errors(q_e: &ErrorPose<f64>) -> (f64, f64) {
    let e = oracle::exact(q_e.x_e, q_e.y_e, q_e.theta_e);
    let z = circle::eval(q_e);
    let (_, a, alpha, b1, b2, _) = literal::point_law(
        1.0,
        1.0,
        &Pose::new(q_e.x_e, q_e.y_e, q_e.theta_e),
        &Pose::new(0.0, 0.0, 0.0),
    );
    let angle = |x: f64, y: f64| {
        let d = (x - y).abs();
        if d > core::f64::consts::PI {
            (d - 2.0 * core::f64::consts::PI).abs()
        } else {
            d
        }
    };
    let worst = |a_: f64, al: f64, b1_: f64, b2_: f64| {
        let errs = [
            (a_ - e.a).abs() / e.a.abs(),
            angle(al, e.alpha) / e.alpha_scale.max(f64::MIN_POSITIVE),
            (b1_ - e.b1).abs() / e.b1_scale,
            (b2_ - e.b2).abs() / e.b2_scale,
        ];
        // NaN (the literal form divides 0/0) counts as an infinite error.
        errs.into_iter()
            .map(|x| if x.is_nan() { f64::INFINITY } else { x })
            .fold(0.0, f64::max)
    };
    (worst(z.a, z.alpha, z.b1, z.b2), worst(a, alpha, b1, b2))
}

/// Checks proofs/performance.md §3: over 2,000 fixed-seed states of the benches' domain (positions
/// in the 20 m box, any heading) the largest error of (a, α, b1, b2) of `circle::eval` against the
/// oracle is at most [`TOL`] and at most the literal transcription's largest error over the same
/// states (worst case against worst case; the commands are not compared); over 500 states next to
/// the x_e axis (|y_e| ≤ 1e-6·|x_e|) the real one is within [`TOL`] and the literal one's largest
/// error exceeds [`LITERAL_AXIS_ERROR`]. Measured: real 8.1e-16 and 6.7e-16, literal 1.2e-13 and
/// 2.3e4 (the literal eq. (12) cancels catastrophically as β → 0).
#[test]
fn real_step_is_at_least_as_accurate_as_the_literal_one() {
    let mut next = uniform(0x5EED_0000_0000_0001);
    let (mut real_worst, mut literal_worst) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        let q_e = ErrorPose::new(
            20.0 * next() - 10.0,
            20.0 * next() - 10.0,
            (2.0 * next() - 1.0) * core::f64::consts::PI,
        );
        let (r, l) = errors(&q_e);
        real_worst = real_worst.max(r);
        literal_worst = literal_worst.max(l);
    }
    assert!(
        real_worst <= literal_worst,
        "box: real {real_worst:e} > literal {literal_worst:e}"
    );
    assert!(real_worst <= TOL, "box: real {real_worst:e}");

    let (mut real_axis, mut literal_axis) = (0.0f64, 0.0f64);
    for _ in 0..500 {
        let x = 20.0 * next() - 10.0;
        let y = x * 1e-6 * (2.0 * next() - 1.0) * (-30.0 * next()).exp();
        let (r, l) = errors(&ErrorPose::new(
            x,
            y,
            (2.0 * next() - 1.0) * core::f64::consts::PI,
        ));
        real_axis = real_axis.max(r);
        literal_axis = literal_axis.max(l);
    }
    assert!(real_axis <= TOL, "axis: real {real_axis:e}");
    assert!(
        literal_axis > LITERAL_AXIS_ERROR,
        "axis: the literal form was accurate ({literal_axis:e})"
    );
}
