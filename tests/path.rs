//! Path validation, `Path::new` (proofs/sequencer.md, Assumptions and §3): every rejected path
//! names its error class and the waypoint at fault, and every path of lines and arcs built to be
//! valid is accepted with zero heading mismatch.

mod common;

use common::fixtures::{corridor, corridor_gains};
use common::strategies::*;
use core::f64::consts::FRAC_PI_2;
use proptest::prelude::*;
use sordalen::{Gains, Path, PathError, Pose, Waypoint, error_frame};

const EPS: f64 = f64::EPSILON;

/// The name of an error's class. The match has no wildcard arm, so a new variant does not compile
/// until it is given a case below.
fn class(e: &PathError) -> &'static str {
    match e {
        PathError::TooFewWaypoints { .. } => "TooFewWaypoints",
        PathError::NonFinite { .. } => "NonFinite",
        PathError::Accuracy { .. } => "Accuracy",
        PathError::NegativeDwell { .. } => "NegativeDwell",
        PathError::DwellWhileMoving { .. } => "DwellWhileMoving",
        PathError::OppositeVelocities { .. } => "OppositeVelocities",
        PathError::RestToRest { .. } => "RestToRest",
        PathError::Coincident { .. } => "Coincident",
        PathError::WrongDirection { .. } => "WrongDirection",
        PathError::CrossesYAxis { .. } => "CrossesYAxis",
        PathError::TerminalGain { .. } => "TerminalGain",
    }
}

/// The error `Path::new` reports for the corridor changed by `change` (and validated with
/// `gains`); panics if the changed path is accepted.
fn reject(
    change: impl FnOnce(&mut Vec<Waypoint<f64>>, &mut Pose<f64>),
    gains: &Gains<f64>,
) -> PathError {
    let (mut waypoints, mut goal) = corridor();
    change(&mut waypoints, &mut goal);
    match Path::new(&waypoints, goal, *gains) {
        Ok(_) => panic!("the changed corridor {waypoints:?} → {goal:?} was accepted"),
        Err(e) => e,
    }
}

/// Asserts that the message of `e` contains every one of `parts`.
fn assert_message(e: &PathError, parts: &[&str]) {
    let text = e.to_string();
    for part in parts {
        assert!(
            text.contains(part),
            "the message {text:?} of {e:?} does not contain {part:?}"
        );
    }
}

/// Checks proofs/sequencer.md §3: `Path::new` rejects each kind of invalid path with its own
/// `PathError` variant, the 1-based number of the waypoint at fault (for a leg, its end point) and
/// the offending values, and the message names that waypoint.
///
/// Each case starts from the valid corridor and breaks one thing.
#[test]
fn every_path_error_is_reported_with_its_waypoint() {
    let gains = corridor_gains();
    {
        let (waypoints, goal) = corridor();
        let path = Path::new(&waypoints, goal, gains).expect("the corridor is valid");
        assert_eq!(path.len(), 6);
    }
    let mut seen = std::collections::BTreeSet::new();
    let mut record = |e: &PathError| {
        seen.insert(class(e));
    };

    // TooFewWaypoints: only p_n.
    let e = Path::new(&[], Pose::new(5.0, 1.0, 0.0), gains).expect_err("no waypoints");
    assert_eq!(e, PathError::TooFewWaypoints { count: 1 });
    assert_message(&e, &["at least two poses", "got 1"]);
    record(&e);

    // NonFinite: every field of a waypoint (waypoint 3), every field of the goal (p_6), with NaN
    // and both infinities.
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        type Set = fn(&mut Waypoint<f64>, f64);
        let fields: [(&str, Set); 6] = [
            ("x", |w, v| w.pose.x = v),
            ("y", |w, v| w.pose.y = v),
            ("theta", |w, v| w.pose.theta = v),
            ("v", |w, v| w.v = v),
            ("eps", |w, v| w.eps = v),
            ("dwell", |w, v| w.dwell = v),
        ];
        for (name, set) in fields {
            let e = reject(|w, _| set(&mut w[2], value), &gains);
            let PathError::NonFinite {
                index,
                field,
                value: got,
            } = e
            else {
                panic!("{name} = {value}: expected NonFinite, got {e:?}");
            };
            assert_eq!((index, field), (3, name), "{e:?}");
            assert!(
                got.to_bits() == value.to_bits() || (got.is_nan() && value.is_nan()),
                "{e:?}"
            );
            assert_message(&e, &["waypoint 3", name]);
            record(&e);
        }
        type SetPose = fn(&mut Pose<f64>, f64);
        let goal_fields: [(&str, SetPose); 3] = [
            ("x", |p, v| p.x = v),
            ("y", |p, v| p.y = v),
            ("theta", |p, v| p.theta = v),
        ];
        for (name, set) in goal_fields {
            let e = reject(|_, g| set(g, value), &gains);
            let PathError::NonFinite { index, field, .. } = e else {
                panic!("goal {name} = {value}: expected NonFinite, got {e:?}");
            };
            assert_eq!((index, field), (6, name), "{e:?}");
            assert_message(&e, &["waypoint 6", name]);
            record(&e);
        }
    }

    // Accuracy: ε = 0, −0 and negative (waypoint 4).
    for eps in [0.0, -0.0, -0.01] {
        let e = reject(|w, _| w[3].eps = eps, &gains);
        let PathError::Accuracy { index, eps: got } = e else {
            panic!("eps = {eps}: expected Accuracy, got {e:?}");
        };
        assert_eq!(index, 4, "{e:?}");
        assert_eq!(
            got.to_bits(),
            eps.to_bits(),
            "the value is passed through: {e:?}"
        );
        assert_message(&e, &["waypoint 4", "eps"]);
        record(&e);
    }

    // NegativeDwell: at the stop p_1.
    let e = reject(|w, _| w[0].dwell = -1.0, &gains);
    assert_eq!(
        e,
        PathError::NegativeDwell {
            index: 1,
            dwell: -1.0
        }
    );
    assert_message(&e, &["waypoint 1", "-1"]);
    record(&e);

    // DwellWhileMoving: a stand-still at p_3, where v_3 = 0.5.
    let e = reject(|w, _| w[2].dwell = 2.0, &gains);
    assert_eq!(
        e,
        PathError::DwellWhileMoving {
            index: 3,
            v: 0.5,
            dwell: 2.0
        }
    );
    assert_message(&e, &["waypoint 3", "0.5", "2"]);
    record(&e);

    // OppositeVelocities: v_3 = −0.5 after v_2 = 0.5, leg 3 (reported first of legs 3 and 4).
    let e = reject(|w, _| w[2].v = -0.5, &gains);
    assert_eq!(
        e,
        PathError::OppositeVelocities {
            index: 3,
            v_prev: 0.5,
            v_next: -0.5
        }
    );
    assert_message(&e, &["leg 3", "waypoint 2", "waypoint 3"]);
    record(&e);

    // RestToRest: v_2 = 0 after v_1 = 0 with no stand-still at p_1, leg 2; a stand-still at p_1
    // makes the same path valid.
    let e = reject(|w, _| w[1].v = 0.0, &gains);
    assert_eq!(e, PathError::RestToRest { index: 2 });
    assert_message(&e, &["leg 2", "waypoint 1", "waypoint 2"]);
    record(&e);
    {
        let (mut waypoints, goal) = corridor();
        waypoints[1].v = 0.0;
        waypoints[0].dwell = 1.0;
        assert!(
            Path::new(&waypoints, goal, gains).is_ok(),
            "a rest-to-rest leg after a stand-still"
        );
    }

    // Coincident: p_3 moved onto p_2 (with another heading), leg 3.
    let e = reject(|w, _| w[2].pose = Pose::new(1.0, 2.0, 0.0), &gains);
    assert_eq!(e, PathError::Coincident { index: 3 });
    assert_message(&e, &["leg 3", "waypoints 2 and 3"]);
    record(&e);

    // WrongDirection: p_2 turned to face −y, so p_1 lies 1 m ahead of it (d_1 = +1) while the cart
    // moves forward; leg 2.
    let e = reject(|w, _| w[1].pose.theta = -FRAC_PI_2, &gains);
    let PathError::WrongDirection {
        index,
        d,
        v_prev,
        v_next,
    } = e
    else {
        panic!("expected WrongDirection, got {e:?}");
    };
    assert_eq!((index, v_prev, v_next), (2, 0.0, 0.5), "{e:?}");
    // p_1 in p_2's frame is (1, ~6e-17) (cos(−π/2) is not 0 in f64), so d = a = 1 to an ulp.
    approx::assert_relative_eq!(d, 1.0, max_relative = 4.0 * EPS);
    assert_message(&e, &["leg 2", "waypoint 1", "waypoint 2"]);
    record(&e);

    // CrossesYAxis: ε_2 = 1.5 m reaches past the y axis of p_3, 1 m ahead of p_2; leg 3.
    let e = reject(|w, _| w[1].eps = 1.5, &gains);
    // x_2^3 = −1 exactly: p_3 has θ = 0, so the error frame only subtracts.
    assert_eq!(
        e,
        PathError::CrossesYAxis {
            index: 3,
            x: -1.0,
            eps: 1.5
        }
    );
    assert_message(&e, &["leg 3", "waypoint 2", "waypoint 3"]);
    record(&e);

    // TerminalGain: the last leg has v_5 = 0.5 and d_5 = −1, so γ must exceed 0.5.
    let weak = Gains::new(0.4, 2.0).expect("valid gains");
    let e = reject(|_, _| {}, &weak);
    let PathError::TerminalGain {
        index,
        gamma,
        bound,
        v,
        d,
    } = e
    else {
        panic!("expected TerminalGain, got {e:?}");
    };
    assert_eq!((index, gamma, v), (6, 0.4, 0.5), "{e:?}");
    approx::assert_relative_eq!(bound, 0.5, max_relative = 4.0 * EPS);
    approx::assert_relative_eq!(d, -1.0, max_relative = 4.0 * EPS);
    // The terminal leg is leg n = 6; its message names it and its start, waypoint 5.
    assert_message(&e, &["leg 6", "terminal leg", "waypoint 5", "0.4", "0.5"]);
    record(&e);

    assert_eq!(
        seen.len(),
        11,
        "every PathError variant was produced: {seen:?}"
    );
}

/// Rounding allowed in the heading mismatch of a generated path [rad], per unit of
/// 1 + C/ρ (C the largest coordinate magnitude of the two poses, ρ their distance). Derived: the
/// advance that placed p_{i+1} and the error frame of p_i about p_{i+1} each round every coordinate
/// a few times (≤ 4u·C each: 8u·C = 4ε·C in the relative position), which turns the chord, and
/// θ_d = 2φ with it, by at most 2·4ε·C/ρ; θ_{i+1} = wrap(θ_i + ψ), θ_e and α = wrap(θ_e − θ_d)
/// add ≤ 4 roundings of angles below 2π (≤ 8ε·π/2 < 13ε), and atan2 two more ulps. 32ε per unit
/// covers the sum with room.
const MISMATCH_ROUNDING: f64 = 32.0 * EPS;

/// Checks proofs/sequencer.md §3: the heading mismatch of p_i is α of p_i about p_{i+1}: for
/// p_1 = (0, 0, δ) before p_2 = (2, 0, 0) the circle through p_1 is the x axis (θ_d = 0), so the
/// mismatch is δ exactly, for δ on both sides and next to ±π; it is None at p_n and outside.
#[test]
fn heading_mismatch_is_alpha_about_the_next_pose() {
    let gains = Gains::new(1.0, 1.0).expect("valid gains");
    for delta in [0.3, -2.0, 3.1, -3.1, 1e-300] {
        let waypoints = [Waypoint {
            pose: Pose::new(0.0, 0.0, delta),
            v: 1.0,
            eps: 0.1,
            dwell: 0.0,
        }];
        let path = Path::new(&waypoints, Pose::new(2.0, 0.0, 0.0), gains).expect("valid");
        assert_eq!(path.heading_mismatch(1), Some(delta), "δ = {delta}");
        assert_eq!(path.heading_mismatch(2), None);
        assert_eq!(path.heading_mismatch(0), None);
    }
}

/// Checks proofs/sequencer.md §3: validation does not depend on units. Scaling every length of a
/// valid path (positions, ε) by λ = 2^−j and every speed by μ = λ·2^−l (0 ≤ j ≤ 540, 0 ≤ l ≤ 40:
/// down to 2^−580 m/s) keeps it valid: the circle map and the error frame scale exactly, and the
/// direction test compares signs, so a product d·v that underflows to 0 (here as small as 2^−1120)
/// does not reject a leg. (Mutation testing found the sign test written as d·v ≥ 0, which the
/// underflow breaks.) Only the terminal gain bound −v/d scales, by μ/λ ≤ 1, so it still holds.
#[test]
fn validation_is_invariant_under_power_of_two_units() {
    proptest!(|((waypoints, goal, gains) in valid_path(), j in 0..=540_i32, l in 0..=40_i32)| {
        let lambda = 2.0_f64.powi(-j);
        let mu = lambda * 2.0_f64.powi(-l);
        let scale = |p: &Pose<f64>| Pose::new(p.x * lambda, p.y * lambda, p.theta);
        let scaled: Vec<Waypoint<f64>> = waypoints
            .iter()
            .map(|w| Waypoint { pose: scale(&w.pose), v: w.v * mu, eps: w.eps * lambda, dwell: w.dwell })
            .collect();
        let path = Path::new(&scaled, scale(&goal), gains);
        prop_assert!(
            path.is_ok(),
            "rejected at λ = 2^-{j}, μ = λ·2^-{l}: {:?} for {scaled:?} → {:?}",
            path.err(),
            scale(&goal)
        );
    });
}

/// Checks proofs/sequencer.md §3: a path of lines and arcs built as `valid_path` builds it (each
/// leg an arc of p_i's circle family with p_{i−1}'s heading its tangent, speeds of the legs'
/// signs with a stop at each reversal, stand-stills only at stops, ε small against the legs) is
/// accepted by `Path::new`, its heading mismatch is zero at every waypoint, and its accessors
/// return the poses p_1..p_n, the ε_i of i < n and the legs 2..n, and None outside.
#[test]
fn valid_generated_paths_are_accepted() {
    proptest!(|((waypoints, goal, gains) in valid_path())| {
        let path = Path::new(&waypoints, goal, gains);
        prop_assert!(path.is_ok(), "rejected: {:?} for {waypoints:?} → {goal:?}", path.err());
        let path = path.unwrap();
        prop_assert_eq!(path.len(), waypoints.len() + 1);
        prop_assert!(!path.is_empty());
        prop_assert_eq!(path.waypoints(), &waypoints[..]);
        prop_assert_eq!(path.goal(), goal);
        // The accessors are 1-based, p_1..p_n and legs 2..n, and None outside.
        let n = path.len();
        for (i, w) in waypoints.iter().enumerate() {
            prop_assert_eq!(path.pose(i + 1), Some(w.pose));
            prop_assert_eq!(path.eps(i + 1), Some(w.eps));
        }
        prop_assert_eq!(path.pose(n), Some(goal));
        for outside in [0, n + 1, usize::MAX] {
            prop_assert_eq!(path.pose(outside), None);
            prop_assert!(path.leg(outside).is_none());
        }
        prop_assert!(path.leg(1).is_none());
        prop_assert_eq!(path.eps(0), None);
        prop_assert_eq!(path.eps(n), None);
        prop_assert!((2..=n).all(|i| path.leg(i).is_some()));
        for i in 1..path.len() {
            let (here, next) = (path.pose(i).unwrap(), path.pose(i + 1).unwrap());
            let mismatch = path.heading_mismatch(i).unwrap();
            let e = error_frame(&here, &next);
            let rho = e.x_e.hypot(e.y_e);
            let scale = [here.x, here.y, next.x, next.y].iter().fold(1.0_f64, |m, c| m.max(c.abs()));
            let tol = MISMATCH_ROUNDING * (1.0 + scale / rho);
            prop_assert!(
                mismatch.abs() <= tol,
                "heading mismatch {mismatch:e} > {tol:e} at waypoint {i} of {waypoints:?} → {goal:?}"
            );
        }
    });
}
