//! The point step's far-field form is the point law, bit for bit (proofs/performance.md §4).
//!
//! `PointLaw::command` decides ρ > NEAR_RADII·r on ρ² against a precomputed threshold and forms
//! eq. (14) without its saturations where the error is in the circle map's generic range. The
//! reference below is the rule as `PointLaw::command` documents it, transcribed from the public
//! pieces (the error frame, `Real::norm`, `shaped_raw_command`): every command must equal it in
//! every bit, on both sides of the threshold, far from the origin, at huge gains and arrival
//! distances that turn the far-field form off, and in f32.

mod common;

use proptest::prelude::*;
use sordalen::law::NEAR_RADII;
use sordalen::{Command, Gains, Limits, PointLaw, Pose, Real, error_frame};

/// The command of `law` at `q` by the documented rule: eqs. (14)–(15) beyond NEAR_RADII·r, the
/// final approach or the scaled law within it, the turn on the spot within r, and the velocity
/// limits after.
fn reference<T: Real>(law: &PointLaw<T>, q: &Pose<T>) -> Command<T> {
    let q_e = error_frame(q, law.reference());
    let r = law.arrival_distance();
    let rho = T::norm(q_e.x_e, q_e.y_e);
    let near = T::lit(NEAR_RADII) * r;
    let turn = |e: T| -(law.heading_gain(e) * e).saturate();
    let u = if rho > r {
        let lateral = q_e.y_e.abs();
        if rho > near {
            law.shaped_raw_command(q)
        } else if lateral <= r || (lateral <= T::lit(2.0) * r && q_e.x_e.abs() > r) {
            Command {
                v: -(law.gains().gamma() * q_e.x_e).saturate(),
                omega: turn(q_e.theta_e),
            }
        } else {
            let scale = rho / near;
            let u = law.shaped_raw_command(q);
            Command {
                v: u.v * scale,
                omega: u.omega * scale,
            }
        }
    } else {
        Command {
            v: T::zero(),
            omega: if q_e.theta_e.abs() <= law.arrival_heading() {
                T::zero()
            } else {
                turn(q_e.theta_e)
            },
        }
    };
    if law.limits().is_none() {
        u
    } else {
        law.limits().limit_velocity(u).command
    }
}

/// Whether `a` and `b` are the same command bit for bit (NaN with NaN).
fn same<T: Real>(a: Command<T>, b: Command<T>) -> bool {
    let eq = |x: T, y: T| {
        (x.is_nan() && y.is_nan()) || (x == y && x.is_sign_negative() == y.is_sign_negative())
    };
    eq(a.v, b.v) && eq(a.omega, b.omega)
}

/// A law with gains γ, k, reference q_r, and (where `distance` is given) that arrival distance, with
/// an angular acceleration limit where `alpha_max` is given (it shapes the heading gain).
fn law<T: Real>(
    gamma: T,
    k: T,
    q_r: Pose<T>,
    distance: Option<T>,
    alpha_max: Option<T>,
) -> PointLaw<T> {
    let mut law = PointLaw::new(Gains::new(gamma, k).expect("valid gains"), q_r);
    if let Some(d) = distance {
        law = law.with_arrival(d, T::lit(1e-3)).expect("valid arrival");
    }
    if let Some(a) = alpha_max {
        law = law.with_limits(Limits::none().with_alpha_max(a).expect("valid limit"));
    }
    law
}

/// Poses at error distances from NEAR_RADII·r·(1 − `ulps`·ε) up through `2·ulps` consecutive
/// floating-point values (about `ulps` units in the last place on either side), off the axis (|y_e| > 2r, so the rule within NEAR_RADII·r is the scaled law), about a reference
/// at the origin facing +x, where the error frame is exact; with how many lie on each side.
fn boundary<T: Real>(law: &PointLaw<T>, ulps: i32, psi: T, theta: T) -> (usize, usize) {
    let near = T::lit(NEAR_RADII) * law.arrival_distance();
    let (s, c) = psi.sin_cos();
    let (mut inside, mut outside) = (0, 0);
    let mut rho = near - near * T::epsilon() * T::lit(f64::from(ulps));
    for _ in 0..2 * ulps {
        let q = Pose::new(rho * c, rho * s, theta);
        assert!(
            same(law.command(&q), reference(law, &q)),
            "at ρ = {rho:?} (NEAR_RADII·r = {near:?}), ψ = {psi:?}, θ = {theta:?}: {:?} ≠ {:?}",
            law.command(&q),
            reference(law, &q)
        );
        let q_e = error_frame(&q, law.reference());
        if T::norm(q_e.x_e, q_e.y_e) > near {
            outside += 1;
        } else {
            inside += 1;
        }
        rho = rho.next_up();
    }
    (inside, outside)
}

/// Checks proofs/performance.md §4 at the threshold: the commands at error distances within about
/// 64 ulps of NEAR_RADII·r, on both sides, equal the documented rule bit for bit, for arrival
/// distances from 1e-12 m to 1e3 m and the default, in f64 and f32; and both sides are reached.
#[test]
fn the_threshold_on_rho_squared_is_the_threshold_on_rho() {
    let origin = Pose::new(0.0, 0.0, 0.0);
    let mut r = 1e-12;
    let mut sides = (0, 0);
    while r < 1e3 {
        for (j, psi) in [0.3, 0.7, 1.1, 2.0, 2.9, -0.5, -1.4, -2.6]
            .into_iter()
            .enumerate()
        {
            let theta = -3.0 + 0.75 * j as f64;
            let (i, o) = boundary(&law(1.35, 4.6, origin, Some(r), None), 64, psi, theta);
            sides = (sides.0 + i, sides.1 + o);
            let (i, o) = boundary(
                &law(1.35f32, 4.6, Pose::new(0.0, 0.0, 0.0), Some(r as f32), None),
                64,
                psi as f32,
                theta as f32,
            );
            sides = (sides.0 + i, sides.1 + o);
        }
        r *= 3.7;
    }
    for (psi, theta) in [(0.4, 1.0), (-2.2, -0.3)] {
        let (i, o) = boundary(&law(2.0, 2.0, origin, None, None), 64, psi, theta);
        sides = (sides.0 + i, sides.1 + o);
    }
    assert!(
        sides.0 > 1000 && sides.1 > 1000,
        "both sides of the threshold are reached: {sides:?}"
    );
}

/// Checks proofs/performance.md §4 where the far-field form is off: gains at and above
/// `NORM_BIG` (2⁵⁰⁰), arrival distances whose NEAR_RADII·r squares to a subnormal or an
/// infinity, poses whose differences overflow, and errors with a component on either edge of the
/// generic range or beyond it: every command is the documented rule's.
#[test]
fn where_the_far_field_form_is_off_the_command_is_unchanged() {
    let big = f64::NORM_BIG;
    let origin = Pose::new(0.0, 0.0, 0.0);
    let laws = [
        law(big, 1.0, origin, None, None),
        law(1.0, big, origin, None, None),
        law(1e300, 1e300, origin, None, None),
        law(1.0, 1.0, origin, Some(1e-160), None),
        law(1.0, 1.0, origin, Some(1e300), None),
        law(1.0, 1.0, Pose::new(1e308, -1e308, 1.0), None, None),
    ];
    let poses = [
        Pose::new(3.0, -4.0, 0.5),
        Pose::new(-1e-150, 2e-150, -2.0),
        Pose::new(1e307, 1e307, 3.0),
        Pose::new(-1.7e308, 1.7e308, -3.1),
        Pose::new(1e301, 0.0, 0.0),
        Pose::new(1e-300, 1e-300, 1e300),
        Pose::new(f64::NAN, 1.0, 0.0),
        // One component beyond the generic range, the other in it: the exact forms.
        Pose::new(1e300, 1.0, 0.4),
        Pose::new(-2.0, 3e200, -1.0),
        Pose::new(1.0, 1e-200, 2.0),
        Pose::new(1e-170, -3.0, -2.5),
        Pose::new(5.0, f64::NORM_SMALL, 1.0),
        Pose::new(f64::NORM_BIG, 5.0, 1.0),
        Pose::new(-f64::NORM_SMALL, 5.0, 1.0),
        Pose::new(5.0, -f64::NORM_BIG, 1.0),
    ];
    for law in &laws {
        for q in &poses {
            assert!(
                same(law.command(q), reference(law, q)),
                "{law:?} at {q:?}: {:?} ≠ {:?}",
                law.command(q),
                reference(law, q)
            );
        }
    }
}

/// Positions at distances of 10⁻⁹ to 10⁹ m from a reference anywhere within 10⁷ m of the origin
/// (UTM-like coordinates), with any headings.
fn placed() -> impl Strategy<Value = (Pose<f64>, Pose<f64>)> {
    (
        (-1e7..=1e7f64, -1e7..=1e7f64, -4.0..=4.0f64),
        (
            -9.0..=9.0f64,
            -core::f64::consts::PI..=core::f64::consts::PI,
            -10.0..=10.0f64,
        ),
    )
        .prop_map(|((xr, yr, thr), (lg, dir, th))| {
            let d = 10f64.powf(lg);
            (
                Pose::new(xr, yr, thr),
                Pose::new(xr + d * dir.cos(), yr + d * dir.sin(), th),
            )
        })
}

proptest! {
    #![proptest_config(common::seeded(ProptestConfig::with_cases(common::cases(4096))))]

    /// Checks proofs/performance.md §4 over the plane: at poses from 1 nm to 10⁶ km from a
    /// reference anywhere in a UTM-sized square, with gains 0.01–100, arrival distances 1e-9–10 m
    /// and, in half the cases, an angular acceleration limit, the command equals the documented
    /// rule bit for bit.
    #[test]
    fn the_point_step_is_the_documented_rule_everywhere(
        (q_r, q) in placed(),
        gamma in -2.0..=2.0f64,
        k in -2.0..=2.0f64,
        distance in prop::option::of(-9.0..=1.0f64),
        alpha_max in prop::option::of(0.01..=10.0f64),
    ) {
        let law = law(10f64.powf(gamma), 10f64.powf(k), q_r, distance.map(|d| 10f64.powf(d)), alpha_max);
        prop_assert!(same(law.command(&q), reference(&law, &q)), "{:?} ≠ {:?}", law.command(&q), reference(&law, &q));
    }
}
