//! The boundary called from Rust, as C calls it: the codes, messages and out-pointers of bad
//! inputs, the caught panic, the per-thread message, the entry points under `catch_unwind`
//! and in the header, and drawn inputs that never reach the internal status (proofs/ffi.md).

// The tests call the `extern "C"` functions as C does: through raw pointers, in `unsafe`.
#![allow(unsafe_code)]

use proptest::prelude::*;
use sordalen_ffi::SordalenStatus;
use sordalen_ffi::error::{Error, guard, sordalen_last_error, sordalen_last_error_copy};
use sordalen_ffi::path::{SordalenPath, sordalen_path_free, sordalen_path_new};
use sordalen_ffi::point::{
    SordalenPointLaw, sordalen_point_law_free, sordalen_point_law_new, sordalen_point_law_step,
};
use sordalen_ffi::pose::sordalen_pose_advance;
use sordalen_ffi::route::{
    SordalenDensePose, SordalenPlanner, SordalenRoutePose, sordalen_path_dubins, sordalen_path_fit,
    sordalen_path_reeds_shepp, sordalen_planner_default,
};
use sordalen_ffi::sequencer::{
    SordalenSequencer, sordalen_sequencer_free, sordalen_sequencer_new,
    sordalen_sequencer_set_speed_limit, sordalen_sequencer_step,
};
use sordalen_ffi::sequencer::{sordalen_config_default, sordalen_sequencer_reengage};
use sordalen_ffi::types::{
    SordalenCommand, SordalenConfig, SordalenLimits, SordalenPose, SordalenStep, SordalenWaypoint,
};
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// The message of the last error on this thread.
fn last_error() -> String {
    // SAFETY: the library returns a valid NUL-terminated string, never null.
    unsafe { CStr::from_ptr(sordalen_last_error()) }
        .to_string_lossy()
        .into_owned()
}

/// The source of the crate's entry points, file by file.
fn sources() -> Vec<(String, String)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("ffi/src is readable")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("a source file");
            (p.file_name().unwrap().to_string_lossy().into_owned(), text)
        })
        .collect();
    out.sort();
    out
}

/// The entry points: (name, body) of each `extern "C" fn`.
fn entry_points() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (_, text) in sources() {
        for (at, _) in text.match_indices("extern \"C\" fn ") {
            let rest = &text[at + "extern \"C\" fn ".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let open = rest.find('{').expect("a body");
            let mut depth = 0usize;
            let mut end = open;
            for (i, c) in rest[open..].char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = open + i;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            out.push((name, rest[open..=end].to_owned()));
        }
    }
    out
}

/// The entry points that return a constant and so need no `catch_unwind` (proofs/ffi.md §2).
const CONSTANT_ENTRY_POINTS: [&str; 2] = ["sordalen_abi_version", "sordalen_version"];

/// Checks proofs/ffi.md §2: every entry point but the two that return a constant runs its body
/// under `catch_unwind` (in `error::guard` or directly), so that no panic unwinds into C.
#[test]
fn every_entry_point_runs_under_catch_unwind() {
    let entries = entry_points();
    assert!(
        entries.len() >= 25,
        "found only {} entry points",
        entries.len()
    );
    for (name, body) in &entries {
        if CONSTANT_ENTRY_POINTS.contains(&name.as_str()) {
            assert!(
                !body.contains("unwrap") && !body.contains('['),
                "{name} is not a constant"
            );
            continue;
        }
        assert!(
            body.contains("guard(\"") || body.contains("catch_unwind("),
            "{name} does not run under catch_unwind"
        );
        if body.contains("guard(\"") {
            assert!(
                body.contains(&format!("guard(\"{name}\"")),
                "{name}: guard names another function"
            );
        }
    }
}

/// Checks proofs/ffi.md §2: a panic inside an entry point's body is caught: the status is
/// `SORDALEN_STATUS_INTERNAL` and the message names the function and the panic.
#[test]
fn a_panic_in_an_entry_point_is_caught_and_reported() {
    let status = guard("sordalen_example", || -> Result<(), Error> {
        panic!("boom")
    });
    assert_eq!(status, SordalenStatus::Internal);
    assert_eq!(last_error(), "sordalen_example: internal error: boom");
}

/// Checks proofs/ffi.md §7: the committed header declares every entry point of the crate and
/// its ABI version constant, and `sordalen_abi_version` returns that constant.
#[test]
fn the_header_declares_every_entry_point() {
    let header = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("include/sordalen.h"),
    )
    .expect("include/sordalen.h");
    for (name, _) in entry_points() {
        let declared = [" ", "*"]
            .iter()
            .any(|before| header.contains(&format!("{before}{name}(")));
        assert!(declared, "the header lacks {name}");
    }
    let define = format!(
        "#define SORDALEN_ABI_VERSION {}",
        sordalen_ffi::SORDALEN_ABI_VERSION
    );
    assert!(header.contains(&define), "the header lacks `{define}`");
    assert_eq!(
        sordalen_ffi::sordalen_abi_version(),
        sordalen_ffi::SORDALEN_ABI_VERSION
    );
}

const HALF_PI: f64 = core::f64::consts::FRAC_PI_2;

fn two_legs() -> [SordalenWaypoint; 2] {
    [
        SordalenWaypoint {
            x: 1.0,
            y: 1.0,
            theta: HALF_PI,
            v: 0.0,
            eps: 0.001,
            dwell: 0.0,
        },
        SordalenWaypoint {
            x: 1.0,
            y: 2.0,
            theta: HALF_PI,
            v: 0.5,
            eps: 0.01,
            dwell: 0.0,
        },
    ]
}

const GOAL: SordalenPose = SordalenPose {
    x: 2.0,
    y: 3.0,
    theta: 0.0,
};

/// Checks proofs/ffi.md §1: null pointers, NaN, infinities and a zero length give their codes,
/// leave the out-pointer as it was, and set a message naming the function and the argument, the
/// field and the waypoint.
#[test]
fn bad_inputs_give_codes_and_messages_and_leave_the_out_pointer() {
    let mut legs = two_legs();
    let sentinel = std::ptr::dangling_mut::<SordalenPath>();
    let mut path = sentinel;
    // SAFETY (all calls below): valid pointers or null, lengths matching the arrays.
    let status = unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, 2.0, 2.0, null_mut()) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::NullPointer,
            "sordalen_path_new: out is a null pointer"
        )
    );
    let status = unsafe { sordalen_path_new(null(), 2, &GOAL, 2.0, 2.0, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::NullPointer,
            "sordalen_path_new: waypoints is a null pointer"
        )
    );
    let status = unsafe { sordalen_path_new(legs.as_ptr(), 0, &GOAL, 2.0, 2.0, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::Path,
            "sordalen_path_new: a path needs at least two poses, got 1"
        )
    );
    legs[1].theta = f64::NAN;
    let status = unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, 2.0, 2.0, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::Path,
            "sordalen_path_new: waypoint 2: theta is not finite (NaN)"
        )
    );
    legs[1].theta = HALF_PI;
    let status =
        unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, f64::INFINITY, 2.0, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::Gains,
            "sordalen_path_new: gain gamma must be finite and > 0, got inf"
        )
    );
    assert_eq!(path, sentinel, "the out-pointer is untouched");

    let status = unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, 2.0, 2.0, &mut path) };
    assert_eq!(status, SordalenStatus::Ok);
    let mut seq: *mut SordalenSequencer = null_mut();
    assert_eq!(
        unsafe { sordalen_sequencer_new(path, null(), null(), &mut seq) },
        SordalenStatus::Ok
    );
    unsafe { sordalen_path_free(path) };
    let mut step = SordalenStep {
        index: 77,
        ..unsafe { std::mem::zeroed() }
    };
    let status =
        unsafe { sordalen_sequencer_step(seq, 0.0, 0.9, f64::NEG_INFINITY, 0.5, &mut step) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::NotFinite,
            "sordalen_sequencer_step: y is not finite (-inf)"
        )
    );
    let status = unsafe { sordalen_sequencer_step(seq, f64::NAN, 0.9, 0.9, 0.5, &mut step) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::NotFinite,
            "sordalen_sequencer_step: t is not finite (NaN)"
        )
    );
    assert_eq!(step.index, 77, "the out-pointer is untouched");
    let status = unsafe { sordalen_sequencer_set_speed_limit(seq, 3, 0.5) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::InvalidArgument,
            "sordalen_sequencer_set_speed_limit: kind: 3 is not 0 (none), 1 (absolute) or 2 (fraction)"
        )
    );
    unsafe { sordalen_sequencer_free(seq) };

    let mut planner: SordalenPlanner = unsafe { std::mem::zeroed() };
    assert_eq!(
        unsafe { sordalen_planner_default(0.5, 0.4, 2.0, 2.0, &mut planner) },
        SordalenStatus::Ok
    );
    let route = [
        SordalenRoutePose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
            speed: 0.0,
            has_speed: false,
        },
        SordalenRoutePose {
            x: 2.0,
            y: 1.0,
            theta: f64::NAN,
            speed: 0.0,
            has_speed: false,
        },
    ];
    path = sentinel;
    let status = unsafe { sordalen_path_reeds_shepp(&planner, route.as_ptr(), 2, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::Route,
            "sordalen_path_reeds_shepp: route pose 1: theta is not finite (NaN)"
        )
    );
    let status = unsafe { sordalen_path_dubins(&planner, route.as_ptr(), 1, &mut path) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::Route,
            "sordalen_path_dubins: a route needs at least two poses, got 1"
        )
    );
    let status = unsafe { sordalen_path_fit(&planner, null(), 3, null(), &mut path, null_mut()) };
    assert_eq!(
        (status, last_error().as_str()),
        (
            SordalenStatus::NullPointer,
            "sordalen_path_fit: poses is a null pointer"
        )
    );
    assert_eq!(path, sentinel, "the out-pointer is untouched");

    // The copy into a buffer: too small, then enough.
    let mut needed = 0usize;
    let mut small = [0 as core::ffi::c_char; 4];
    let status = unsafe { sordalen_last_error_copy(small.as_mut_ptr(), small.len(), &mut needed) };
    assert_eq!(
        (status, needed),
        (SordalenStatus::BufferTooSmall, last_error().len() + 1)
    );
    let mut big = vec![0 as core::ffi::c_char; needed];
    let status = unsafe { sordalen_last_error_copy(big.as_mut_ptr(), big.len(), null_mut()) };
    assert_eq!(status, SordalenStatus::Ok);
    // SAFETY: the copy is NUL-terminated within the buffer.
    assert_eq!(
        unsafe { CStr::from_ptr(big.as_ptr()) }.to_string_lossy(),
        last_error()
    );

    // Every _free accepts null.
    unsafe {
        sordalen_path_free(null_mut());
        sordalen_sequencer_free(null_mut());
        sordalen_point_law_free(null_mut());
    }
}

/// Checks proofs/ffi.md §3: the last error is the calling thread's: a failure on one thread
/// leaves another thread's message as it was.
#[test]
fn the_last_error_is_the_calling_threads() {
    let legs = two_legs();
    let mut path = null_mut();
    // SAFETY: valid pointers; the gains are bad.
    let status = unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, -1.0, 2.0, &mut path) };
    assert_eq!(status, SordalenStatus::Gains);
    let mine = last_error();
    assert_eq!(
        mine,
        "sordalen_path_new: gain gamma must be finite and > 0, got -1"
    );
    let other = std::thread::spawn(|| {
        let before = last_error();
        let mut q = SordalenPose::default();
        let u = SordalenCommand::default();
        // SAFETY: valid pointers; h is NaN.
        let status = unsafe { sordalen_pose_advance(&q, &u, f64::NAN, &mut q) };
        (before, status, last_error())
    })
    .join()
    .expect("the thread ran");
    assert_eq!(other.0, "", "a new thread has no message");
    assert_eq!(other.1, SordalenStatus::NotFinite);
    assert_eq!(other.2, "sordalen_pose_advance: h is not finite (NaN)");
    assert_eq!(last_error(), mine, "this thread's message is unchanged");
}

/// A number from everywhere a C caller could pass: NaN, ±∞, 0, ±huge, tiny, and ordinary.
fn any_number() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(f64::MAX),
        1 => Just(f64::MIN_POSITIVE),
        1 => Just(5e-324),
        1 => -1e300..1e300f64,
        40 => -10.0..10.0f64,
    ]
}

fn any_waypoint() -> impl Strategy<Value = SordalenWaypoint> {
    (
        any_number(),
        any_number(),
        any_number(),
        any_number(),
        any_number(),
        any_number(),
    )
        .prop_map(|(x, y, theta, v, eps, dwell)| SordalenWaypoint {
            x,
            y,
            theta,
            v,
            eps,
            dwell,
        })
}

/// The number of proptest cases of the drawn-input property (`PROPTEST_CASES` overrides it).
const DRAWN_INPUT_CASES: u32 = 256;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(DRAWN_INPUT_CASES)
    ))]

    /// Checks proofs/ffi.md §4: drawn inputs (numbers from NaN, ±∞, 0, ±huge and ordinary
    /// values; lengths 0 to 5) through the path, route, fit, sequencer, point law and motion
    /// entry points never reach `SORDALEN_STATUS_INTERNAL` (no panic is caught).
    #[test]
    fn no_drawn_input_reaches_the_internal_status(
        legs in prop::collection::vec(any_waypoint(), 0..5),
        goal in (any_number(), any_number(), any_number()),
        gains in (any_number(), any_number()),
        planner in prop::collection::vec(any_number(), 4),
        steps in prop::collection::vec((any_number(), any_number(), any_number(), any_number()), 1..8),
        limit in (0u32..4, any_number()),
    ) {
        let goal = SordalenPose { x: goal.0, y: goal.1, theta: goal.2 };
        let mut statuses = Vec::new();
        let mut path = null_mut();
        // SAFETY (all calls): the pointers are valid and the lengths those of the vectors.
        statuses.push(unsafe { sordalen_path_new(legs.as_ptr(), legs.len(), &goal, gains.0, gains.1, &mut path) });
        let mut settings: SordalenPlanner = unsafe { std::mem::zeroed() };
        statuses.push(unsafe { sordalen_planner_default(planner[0], planner[1], planner[2], planner[3], &mut settings) });
        if statuses[1] == SordalenStatus::Ok {
            let route: Vec<SordalenRoutePose> = legs.iter().map(|w| SordalenRoutePose { x: w.x, y: w.y, theta: w.theta, speed: w.v, has_speed: w.dwell > 0.0 }).collect();
            let dense: Vec<SordalenDensePose> = legs.iter().map(|w| SordalenDensePose { x: w.x, y: w.y, theta: w.theta, has_theta: w.v > 0.0 }).collect();
            let mut other = null_mut();
            statuses.push(unsafe { sordalen_path_reeds_shepp(&settings, route.as_ptr(), route.len(), &mut other) });
            unsafe { sordalen_path_free(other) };
            other = null_mut();
            statuses.push(unsafe { sordalen_path_dubins(&settings, route.as_ptr(), route.len(), &mut other) });
            unsafe { sordalen_path_free(other) };
            other = null_mut();
            statuses.push(unsafe { sordalen_path_fit(&settings, dense.as_ptr(), dense.len(), null(), &mut other, null_mut()) });
            unsafe { sordalen_path_free(other) };
        }
        if !path.is_null() {
            let mut seq = null_mut();
            statuses.push(unsafe { sordalen_sequencer_new(path, null(), null(), &mut seq) });
            statuses.push(unsafe { sordalen_sequencer_set_speed_limit(seq, limit.0, limit.1) });
            let mut out: SordalenStep = unsafe { std::mem::zeroed() };
            for (t, x, y, theta) in &steps {
                statuses.push(unsafe { sordalen_sequencer_step(seq, *t, *x, *y, *theta, &mut out) });
            }
            unsafe { sordalen_sequencer_free(seq) };
            unsafe { sordalen_path_free(path) };
        }
        let mut law: *mut SordalenPointLaw = null_mut();
        statuses.push(unsafe { sordalen_point_law_new(gains.0, gains.1, &goal, null(), &mut law) });
        let mut out: SordalenStep = unsafe { std::mem::zeroed() };
        for (t, x, y, theta) in &steps {
            statuses.push(unsafe { sordalen_point_law_step(law, *t, *x, *y, *theta, &mut out) });
            let mut q = SordalenPose { x: *x, y: *y, theta: *theta };
            let u = SordalenCommand { v: *t, omega: *x };
            statuses.push(unsafe { sordalen_pose_advance(&q, &u, *y, &mut q) });
        }
        unsafe { sordalen_point_law_free(law) };
        for s in statuses {
            prop_assert!(s != SordalenStatus::Internal, "{}", last_error());
        }
    }

    /// Checks proofs/ffi.md §4: on a valid path, the default settings or (3 cases in 10) drawn
    /// ones (each number drawn as above, the enumeration fields 0 to 3), drawn limits (each 0
    /// or drawn), drawn steps (times rising by
    /// drawn amounts, poses drawn), a drawn speed limit and a re-engagement midway never reach
    /// `SORDALEN_STATUS_INTERNAL`.
    #[test]
    fn no_drawn_step_reaches_the_internal_status(
        config in prop::option::weighted(0.3, (prop::collection::vec(any_number(), 7), (0u32..4, 0u32..4, 0u32..4))),
        limits in prop::collection::vec(prop_oneof![3 => Just(0.0), 1 => any_number()], 4),
        steps in prop::collection::vec((0.0..0.5f64, any_number(), any_number(), any_number()), 1..40),
        limit in (0u32..4, any_number()),
    ) {
        let legs = two_legs();
        let mut statuses = Vec::new();
        let mut path = null_mut();
        // SAFETY (all calls): the pointers are valid and the lengths those of the arrays.
        statuses.push(unsafe { sordalen_path_new(legs.as_ptr(), 2, &GOAL, 2.0, 2.0, &mut path) });
        let mut settings: SordalenConfig = unsafe { std::mem::zeroed() };
        statuses.push(unsafe { sordalen_config_default(&mut settings) });
        if let Some((numbers, kinds)) = config {
            settings.lambda_start = numbers[0];
            settings.overrun = numbers[1];
            settings.arrival_distance = numbers[2].abs();
            settings.arrival_heading = numbers[3].abs();
            settings.arrival_window = numbers[4].abs();
            settings.stop_speed = numbers[5].abs();
            settings.speed_scale_value = numbers[6];
            (settings.profile_from, settings.terminal, settings.speed_scale) = kinds;
        }
        let limits = SordalenLimits { v_max: limits[0], omega_max: limits[1], accel_max: limits[2], alpha_max: limits[3] };
        let mut seq = null_mut();
        statuses.push(unsafe { sordalen_sequencer_new(path, &settings, &limits, &mut seq) });
        unsafe { sordalen_path_free(path) };
        if !seq.is_null() {
            let mut out: SordalenStep = unsafe { std::mem::zeroed() };
            let mut t = 0.0;
            for (i, (dt, x, y, theta)) in steps.iter().enumerate() {
                t += dt;
                if i == steps.len() / 2 {
                    statuses.push(unsafe { sordalen_sequencer_set_speed_limit(seq, limit.0, limit.1) });
                    statuses.push(unsafe { sordalen_sequencer_reengage(seq, t) });
                }
                statuses.push(unsafe { sordalen_sequencer_step(seq, t, *x, *y, *theta, &mut out) });
            }
        }
        unsafe { sordalen_sequencer_free(seq) };
        let mut law: *mut SordalenPointLaw = null_mut();
        statuses.push(unsafe { sordalen_point_law_new(2.0, 2.0, &GOAL, &limits, &mut law) });
        let mut out: SordalenStep = unsafe { std::mem::zeroed() };
        for (dt, x, y, theta) in &steps {
            statuses.push(unsafe { sordalen_point_law_step(law, *dt, *x, *y, *theta, &mut out) });
        }
        unsafe { sordalen_point_law_free(law) };
        for s in statuses {
            prop_assert!(s != SordalenStatus::Internal, "{}", last_error());
        }
    }
}

/// Checks proofs/ffi.md §1: a fit of subnormal settings and coordinates (a case the fuzz target
/// found, where `Planner::fit` once panicked in `f64::clamp` with NaN bounds) is refused with
/// a route error, `SORDALEN_STATUS_ROUTE`, the message naming the function (and the route
/// error's text, not an internal error), and the out-pointer is left as it was.
#[test]
fn a_fit_of_subnormal_settings_is_a_route_error() {
    let mut planner: SordalenPlanner = unsafe { std::mem::zeroed() };
    // SAFETY (all calls): valid pointers, the length of the array.
    let status = unsafe {
        sordalen_planner_default(
            1.265e-321,
            1.4417760397e-314,
            1.68877e-319,
            3.06953737e-315,
            &mut planner,
        )
    };
    assert_eq!(status, SordalenStatus::Ok);
    let poses = [
        SordalenDensePose {
            x: 2.64424604e-314,
            y: 2.715491650646e-312,
            theta: 3.4732834359435e-310,
            has_theta: true,
        },
        SordalenDensePose {
            x: 4.859561154262343e-305,
            y: 3.67105271837e-312,
            theta: 1.0,
            has_theta: true,
        },
    ];
    let fit = sordalen_ffi::route::SordalenFit {
        tolerance: 1.776582408901844e-307,
        heading_tolerance: 3.033155889202398e-144,
    };
    let sentinel = std::ptr::dangling_mut::<SordalenPath>();
    let mut path = sentinel;
    let status =
        unsafe { sordalen_path_fit(&planner, poses.as_ptr(), 2, &fit, &mut path, null_mut()) };
    assert_eq!(status, SordalenStatus::Route, "{}", last_error());
    assert!(
        last_error().starts_with("sordalen_path_fit: ") && !last_error().contains("internal error"),
        "{}",
        last_error()
    );
    assert_eq!(path, sentinel);
}
