//! A path over any storage is the same path, and its gains are the sequencer's
//! (proofs/storage.md).
#![cfg(feature = "route")]

mod common;
use common::user_loop::UserLoop;

use common::route::{planner, route};
use proptest::prelude::*;
use sordalen::path::PathError;
use sordalen::sequencer::{Config, SequencerBase};
use sordalen::{Gains, OwnedPath, OwnedSequencer, Path, PathBase, Pose, Sequencer, Waypoint};

/// Sample period of the lockstep runs [s].
const H: f64 = 5e-3;
/// Samples per lockstep run: 60 s at 200 Hz, long enough for the short routes to arrive and stay.
const SAMPLES: u32 = 12_000;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(256)))]

    /// Checks proofs/storage.md §1: on a planned route, paths on the borrowed slice, on a `Vec`
    /// (`OwnedPath`, from `Route::into_path`) and on a `Box<[Waypoint]>` have the same legs,
    /// poses and accuracies, and their sequencers give the same `Step` at every sample, bit for
    /// bit, from a start beside p_1, for 60 s at 200 Hz (through arrival and after it).
    #[test]
    fn every_storage_gives_the_same_steps(
        planner in planner(),
        route in route(),
        offset in (-0.2..=0.2f64, -0.2..=0.2f64, -0.5..=0.5f64),
    ) {
        let planned = planner.reeds_shepp(&route).expect("a valid route plans");
        let goal = planned.goal();
        let gains = planned.gains();
        let legs: Vec<Waypoint<f64>> = planned.waypoints().to_vec();
        let borrowed = Path::new(&legs, goal, gains).expect("a planned route validates");
        let boxed = PathBase::new(legs.clone().into_boxed_slice(), goal, gains)
            .expect("the same waypoints validate");
        let owned = planned.clone().into_path().expect("the same waypoints validate");
        prop_assert_eq!(borrowed.len(), owned.len());
        prop_assert_eq!(borrowed.len(), boxed.len());
        // Every index, and one past each end (None alike).
        for i in 0..=borrowed.len() + 2 {
            prop_assert_eq!(borrowed.leg(i), owned.leg(i));
            prop_assert_eq!(borrowed.leg(i), boxed.leg(i));
            prop_assert_eq!(borrowed.pose(i), owned.pose(i));
            prop_assert_eq!(borrowed.pose(i), boxed.pose(i));
            prop_assert_eq!(borrowed.eps(i), owned.eps(i));
            prop_assert_eq!(borrowed.eps(i), boxed.eps(i));
        }
        prop_assert_eq!(owned.view(), borrowed);
        let mut a = Sequencer::new(borrowed, Config::default()).expect("default config");
        let mut b = OwnedSequencer::new(owned, Config::default()).expect("default config");
        let mut c = SequencerBase::new(boxed, Config::default()).expect("default config");
        let p1 = legs[0].pose;
        let q = Pose::new(p1.x + offset.0, p1.y + offset.1, p1.theta + offset.2);
        for s in UserLoop::new(&mut a, q, H).take(SAMPLES as usize) {
            let (t, q, sa) = (s.t, s.pose, s.step);
            let (sb, sc) = (b.step(t, &q), c.step(t, &q));
            prop_assert_eq!(sa, sb, "Vec storage differs at t = {}", t);
            prop_assert_eq!(sa, sc, "Box storage differs at t = {}", t);
        }
    }
}

/// Checks proofs/storage.md §1: the corridor to its first corner on a fixed-size array (the
/// firmware's form, no allocator) has the slice's legs, poses and accuracies and steps bit for
/// bit as on the borrowed slice, through arrival.
#[test]
fn array_storage_steps_as_the_slice() {
    use core::f64::consts::FRAC_PI_2;
    let gains = Gains::new(2.0, 2.0).expect("valid gains");
    let legs = [
        Waypoint::new(Pose::new(1.0, 1.0, FRAC_PI_2), 0.0, 0.001),
        Waypoint::new(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.01),
    ];
    let goal = Pose::new(2.0, 3.0, 0.0);
    let slice = Path::new(&legs, goal, gains).expect("valid path");
    let array = PathBase::new(legs, goal, gains).expect("valid path");
    assert_eq!(slice.len(), array.len());
    for i in 0..=slice.len() + 2 {
        assert_eq!(slice.leg(i), array.leg(i), "leg {i}");
        assert_eq!(slice.pose(i), array.pose(i), "pose {i}");
        assert_eq!(slice.eps(i), array.eps(i), "accuracy {i}");
    }
    let mut a = Sequencer::new(slice, Config::default()).expect("default config");
    let mut b = SequencerBase::new(array, Config::default()).expect("default config");
    let (h, q) = (1e-3, Pose::new(0.9, 0.9, 0.5));
    for s in UserLoop::new(&mut a, q, h).take(60_000) {
        let (t, sa) = (s.t, s.step);
        let sb = b.step(t, &s.pose);
        assert_eq!(sa, sb, "t = {t}");
    }
    assert!(a.arrived() && b.arrived());
}

/// Checks proofs/storage.md §2: the sequencer drives with the gains its path was validated for,
/// the only gains it has; and a terminal leg that needs γ > −v_{n−1}/d_{n−1} = 0.5/1 is refused for
/// γ = 0.1, so no sequencer can drive it with that γ (the case of a path checked with γ = 2 and
/// driven with γ = 0.1, which did not arrive in 200 s).
#[test]
fn a_sequencer_has_only_its_paths_gains() {
    let legs = [
        Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.0, 0.001),
        Waypoint::new(Pose::new(1.0, 0.0, 0.0), 0.5, 0.01),
    ];
    let goal = Pose::new(2.0, 0.0, 0.0);
    for (gamma, k) in [(2.0, 2.0), (0.6, 4.6), (9.0, 0.3)] {
        let gains = Gains::new(gamma, k).expect("valid gains");
        let path = Path::new(&legs, goal, gains).expect("γ > 0.5 validates");
        let seq = Sequencer::new(path, Config::default()).expect("default config");
        assert_eq!(seq.gains(), gains);
        assert_eq!(seq.path().gains(), gains);
        let owned = OwnedPath::new(legs.to_vec(), goal, gains).expect("γ > 0.5 validates");
        assert_eq!(
            OwnedSequencer::new(owned, Config::default())
                .expect("config")
                .gains(),
            gains
        );
    }
    let slow = Gains::new(0.1, 2.0).expect("valid gains");
    assert!(matches!(
        Path::new(&legs, goal, slow),
        Err(PathError::TerminalGain { index: 3, .. })
    ));
    assert!(matches!(
        OwnedPath::new(legs.to_vec(), goal, slow),
        Err(PathError::TerminalGain { index: 3, .. })
    ));
}

/// Checks proofs/storage.md §1: the simulator (`sim::run_path`, sampled and continuous) runs a
/// sequencer over an owned `Vec` to the same outcome, sample for sample, as over the borrowed
/// slice: the corridor scenario.
#[test]
fn the_simulator_runs_every_storage_alike() {
    use sordalen::sim::{Mode, Settings, run_path};
    let scenario = common::fixtures::shipped("corridor");
    let path = scenario.path().expect("a path scenario");
    let owned = OwnedPath::new(path.waypoints().to_vec(), path.goal(), path.gains())
        .expect("the same waypoints validate");
    for mode in [
        Mode::Sampled { period: 1e-3 },
        Mode::Continuous { step: 1e-3 },
    ] {
        let settings = Settings {
            mode,
            ..scenario.settings()
        };
        let a = run_path(
            Sequencer::new(path, Config::default()).expect("config"),
            scenario.start(),
            &settings,
        )
        .expect("a valid run");
        let b = run_path(
            OwnedSequencer::new(owned.clone(), Config::default()).expect("config"),
            scenario.start(),
            &settings,
        )
        .expect("a valid run");
        assert!(a.arrival_time.is_some(), "{mode:?}: no arrival");
        assert_eq!(a, b, "{mode:?}");
    }
}

/// A value of a waypoint field for [`every_storage_accepts_and_refuses_alike`]: ordinary, zero,
/// negative, tiny, or not finite.
fn field() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -2.0..=2.0f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(5e-324),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

prop_compose! {
    /// Two waypoints and a goal, each field drawn by [`field`] (accuracies in [−0.01, 0.5] or
    /// from `field`), and gains: valid and invalid paths of every kind.
    fn any_two_waypoints()(
        p in proptest::array::uniform2((field(), field(), field(), field(),
            prop_oneof![3 => -0.01..=0.5f64, 1 => field()])),
        goal in (field(), field(), field()),
        gamma in prop_oneof![3 => 0.05..=5.0f64, 1 => Just(0.1)],
    ) -> ([Waypoint<f64>; 2], Pose<f64>, Gains<f64>) {
        let w = p.map(|(x, y, th, v, eps)| Waypoint::new(Pose::new(x, y, th), v, eps));
        (w, Pose::new(goal.0, goal.1, goal.2), Gains::new(gamma, 2.0).expect("γ, k > 0"))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(256)))]

    /// Checks proofs/storage.md §1: the same waypoints, goal and gains on a slice, a `Vec`, a
    /// `Box<[Waypoint]>` and a fixed-size array are all accepted or all refused with the same
    /// error, and when accepted have the same legs, poses and accuracies.
    #[test]
    fn every_storage_accepts_and_refuses_alike((legs, goal, gains) in any_two_waypoints()) {
        let slice = Path::new(&legs, goal, gains);
        let vec = OwnedPath::new(legs.to_vec(), goal, gains);
        let boxed = PathBase::new(legs.to_vec().into_boxed_slice(), goal, gains);
        let array = PathBase::new(legs, goal, gains);
        // The same error: compared by its `Debug` form, since a `NonFinite` error carries the NaN
        // it found, which `PartialEq` never calls equal.
        let err = |e: Option<&PathError>| e.map(|e| format!("{e:?}"));
        prop_assert_eq!(err(slice.as_ref().err()), err(vec.as_ref().err()));
        prop_assert_eq!(err(slice.as_ref().err()), err(boxed.as_ref().err()));
        prop_assert_eq!(err(slice.as_ref().err()), err(array.as_ref().err()));
        if let (Ok(s), Ok(v), Ok(b), Ok(a)) = (slice, vec, boxed, array) {
            for i in 0..=s.len() + 2 {
                prop_assert_eq!(s.leg(i), v.leg(i));
                prop_assert_eq!(s.leg(i), b.leg(i));
                prop_assert_eq!(s.leg(i), a.leg(i));
                prop_assert_eq!(s.pose(i), v.pose(i));
                prop_assert_eq!(s.pose(i), b.pose(i));
                prop_assert_eq!(s.pose(i), a.pose(i));
                prop_assert_eq!(s.eps(i), v.eps(i));
                prop_assert_eq!(s.eps(i), b.eps(i));
                prop_assert_eq!(s.eps(i), a.eps(i));
            }
        }
    }
}

/// Checks proofs/storage.md §1: the drawn case whose `NonFinite` error carries a NaN (so that
/// `PartialEq` never calls two such errors equal): a NaN speed at p_2 is refused with the same
/// error, compared by its `Debug` form, on a slice, a `Vec`, a `Box` and an array.
#[test]
fn a_nan_speed_is_refused_alike_on_every_storage() {
    let o = Pose::new(0.0, 0.0, 0.0);
    let legs = [
        Waypoint::new(o, 0.0, 0.130_396_412_551_410_74),
        Waypoint::new(o, f64::NAN, 0.0),
    ];
    let gains = Gains::new(0.05, 2.0).expect("valid gains");
    let errors = [
        Path::new(&legs, o, gains).err(),
        OwnedPath::new(legs.to_vec(), o, gains).err(),
        PathBase::new(legs.to_vec().into_boxed_slice(), o, gains).err(),
        PathBase::new(legs, o, gains).err(),
    ]
    .map(|e| format!("{e:?}"));
    assert!(errors[0].contains("NonFinite"), "{}", errors[0]);
    assert!(errors.iter().all(|e| *e == errors[0]), "{errors:?}");
}
