//! The `sordalen` binary run as a user would run it (proofs/cli.md): scenario files good and bad,
//! the exit codes and the one-line errors, the all-or-nothing outputs, and the four commands.

// What the command line's tests share (cli/tests/common).
mod common;
use common::{BIN, ROOT, Ran, entries, error_line, read, shipped_path, sordalen, tempdir};

// The shared parts of the library's tests (tests/common) that these tests use.
#[path = "../../tests/common/strategies.rs"]
mod strategies;
use strategies::*;

use std::ffi::OsStr;
use std::fs;
use std::path::Path;
use std::process::Command;

use approx::assert_abs_diff_eq;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::scenario::Scenario;
use sordalen::{Gains, Pose, Waypoint, circle, error_frame, law};

/// The shipped scenarios and whether each must arrive within its duration.
const SHIPPED: [&str; 7] = [
    "corridor",
    "point",
    "cusp",
    "stand_still",
    "limited",
    "route_dubins",
    "route_reeds_shepp",
];

/// The outputs of `simulate`, in the order they are written.
const SIMULATE_OUTPUTS: [&str; 6] = [
    "trajectory.csv",
    "switches.csv",
    "summary.json",
    "path.svg",
    "velocities.svg",
    "view.html",
];

/// The outputs of `demo`.
const DEMO_OUTPUTS: [&str; 7] = [
    "fig4.svg",
    "fig4.csv",
    "fig5.svg",
    "fig5.csv",
    "fig6.svg",
    "fig6.csv",
    "view.html",
];

/// Arrival leaves the cart within `arrival_distance` = √ε ≈ 1.49e-8 m of p_n (proofs/sequencer.md
/// §4); the summary's final distance is compared against this, with a factor 2 for rounding.
const ARRIVAL_TOL: f64 = 3.0e-8;

/// |d_i − d_i(paper)| for the corridor: measured 2.3e-16 (one ulp of π/2) over its 5 legs;
/// circle-map.md §5 bounds the error of a by 1e-12 relative.
const D_TOL: f64 = 1e-12;

fn shipped(name: &str) -> String {
    fs::read_to_string(
        Path::new(ROOT)
            .join("scenarios")
            .join(format!("{name}.toml")),
    )
    .expect("shipped scenario")
}

/// `text` with the one occurrence of `from` replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1)
}

/// `text` with `from` replaced by `to` inside the i-th `[[waypoints]]` entry (1-based).
fn edit_waypoint(text: &str, i: usize, from: &str, to: &str) -> String {
    let mut parts: Vec<String> = text.split("[[waypoints]]").map(str::to_owned).collect();
    assert!(i < parts.len(), "no waypoint {i}");
    assert_eq!(
        parts[i].matches(from).count(),
        1,
        "{from:?} must occur once in waypoint {i}"
    );
    parts[i] = parts[i].replacen(from, to, 1);
    parts.join("[[waypoints]]")
}

/// Runs `simulate` and `check` on `text`: both exit 2 with one line `error: …` that contains
/// `field: ` and `phrase`; the output directory stays empty and nothing goes to stdout.
fn assert_rejected(case: &str, text: &str, field: &str, phrase: &str) {
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    fs::write(&file, text).expect("write scenario");
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("output directory");
    for args in [
        vec![
            OsStr::new("simulate"),
            file.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
        vec![OsStr::new("check"), file.as_os_str()],
    ] {
        let r = sordalen(&args);
        assert_eq!(r.code, Some(2), "{case}: exit code; stderr {:?}", r.stderr);
        let line = error_line(&r);
        assert!(
            line.contains(&format!("{field}: ")),
            "{case}: {line:?} does not name {field:?}"
        );
        assert!(
            line.contains(phrase),
            "{case}: {line:?} does not say {phrase:?}"
        );
        assert!(r.stdout.is_empty(), "{case}: stdout {:?}", r.stdout);
        assert!(
            entries(&out).is_empty(),
            "{case}: output written: {:?}",
            entries(&out)
        );
    }
}

fn parse_f64(s: &str) -> f64 {
    s.trim()
        .parse()
        .unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// The numbers after every occurrence of `key` in `text`, each up to the next space or comma.
fn numbers_after(text: &str, key: &str) -> Vec<f64> {
    text.match_indices(key)
        .map(|(at, _)| {
            let rest = &text[at + key.len()..];
            let end = rest.find([' ', ',', '\n']).unwrap_or(rest.len());
            parse_f64(&rest[..end])
        })
        .collect()
}

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("invalid JSON ({e}): {text}"))
}

fn pose_from_json(v: &serde_json::Value) -> Pose<f64> {
    let a: Vec<f64> = v
        .as_array()
        .expect("a pose array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect();
    assert_eq!(a.len(), 3);
    Pose::new(a[0], a[1], a[2])
}

/// proptest's configuration with `cases` cases, or `PROPTEST_CASES` when that is set: each case
/// runs the binary, so the default is smaller than proptest's 256.
fn config(cases: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(cases);
    ProptestConfig {
        // Failures are kept beside this file (cli.proptest-regressions), as `proptest!` does.
        source_file: Some(file!()),
        ..ProptestConfig::with_cases(cases)
    }
}

// -------------------------------------------------------------------------------------------
// §1 Scenario files

/// Checks proofs/cli.md §1: a NaN (TOML `nan`) is rejected naming its field, e.g.
/// `waypoints[3].velocity`.
#[test]
fn nan_is_rejected_naming_the_field() {
    let corridor = shipped("corridor");
    let cases = [
        (
            edit_waypoint(&corridor, 3, "velocity = 0.5", "velocity = nan"),
            "waypoints[3].velocity",
        ),
        (edit(&corridor, "gamma = 2.0", "gamma = nan"), "gains.gamma"),
        (
            edit(
                &corridor,
                "pose = [0.9, 0.9, 0.5]",
                "pose = [0.9, -nan, 0.5]",
            ),
            "start.pose.y",
        ),
        (
            edit(&corridor, "duration = 40.0", "duration = nan"),
            "simulation.duration",
        ),
    ];
    for (text, field) in cases {
        assert_rejected(field, &text, field, "NaN is not a finite number");
    }
}

/// Checks proofs/cli.md §1: an infinity (TOML `inf`, `+inf`, `-inf`) is rejected naming its field.
#[test]
fn infinities_are_rejected_naming_the_field() {
    let corridor = shipped("corridor");
    let cases = [
        (edit(&corridor, "k = 2.0", "k = inf"), "gains.k", "inf"),
        (
            edit(
                &corridor,
                "pose = [0.9, 0.9, 0.5]",
                "pose = [0.9, 0.9, -inf]",
            ),
            "start.pose.theta",
            "-inf",
        ),
        (
            edit_waypoint(&corridor, 2, "accuracy = 0.01", "accuracy = +inf"),
            "waypoints[2].accuracy",
            "inf",
        ),
        (
            edit_waypoint(&corridor, 6, "[5.0, 1.0,", "[5.0, inf,"),
            "waypoints[6].pose.y",
            "inf",
        ),
        (
            edit(&corridor, "step = 0.001", "step = inf"),
            "simulation.step",
            "inf",
        ),
    ];
    for (text, field, value) in cases {
        assert_rejected(
            field,
            &text,
            field,
            &format!("{value} is not a finite number"),
        );
    }
}

/// Checks proofs/cli.md §1: a missing, unreadable (a directory) or non-UTF-8 scenario file exits 2
/// naming the file, and writes nothing.
#[test]
fn missing_or_unreadable_scenario_files_are_rejected() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let missing = dir.path().join("no-such-scenario.toml");
    let binary = dir.path().join("binary.toml");
    fs::write(&binary, [0xff_u8, 0xfe, 0x00, 0x80]).expect("write");
    for file in [&missing, &dir.path().to_path_buf(), &binary] {
        for args in [
            vec![
                OsStr::new("simulate"),
                file.as_os_str(),
                OsStr::new("--out"),
                out.as_os_str(),
            ],
            vec![OsStr::new("check"), file.as_os_str()],
        ] {
            let r = sordalen(&args);
            assert_eq!(r.code, Some(2), "{}: {:?}", file.display(), r.stderr);
            let line = error_line(&r);
            assert!(line.contains("cannot read scenario"), "{line}");
            assert!(line.contains(&file.display().to_string()), "{line}");
            assert!(!out.exists(), "output directory created");
        }
    }
}

/// Checks proofs/cli.md §1: text that is not TOML is rejected with the line and column of the
/// error.
#[test]
fn malformed_toml_is_rejected_with_its_line() {
    let corridor = shipped("corridor");
    let line = corridor
        .lines()
        .position(|l| l == "[start]")
        .expect("a [start] line")
        + 1;
    let cases = [
        (edit(&corridor, "[start]", "[start"), line),
        (
            edit(&corridor, "gamma = 2.0", "gamma = 2.0\ngamma = 3.0"),
            0,
        ),
        (
            edit(&corridor, "mode = \"continuous\"", "mode = continuous"),
            0,
        ),
    ];
    for (text, line) in cases {
        let at = if line > 0 {
            format!("line {line}, column")
        } else {
            "line ".to_owned()
        };
        assert_rejected("malformed", &text, "scenario.toml", &at);
    }
}

/// Checks proofs/cli.md §1: a field the schema does not have is rejected naming it.
#[test]
fn unknown_fields_are_rejected_naming_them() {
    let corridor = shipped("corridor");
    let sampled = edit(&corridor, "mode = \"continuous\"", "mode = \"sampled\"");
    let cases = [
        (edit(&corridor, "gamma = 2.0", "gama = 2.0"), "gains.gama"),
        (
            edit_waypoint(&corridor, 2, "velocity = 0.5", "speed = 0.5"),
            "waypoints[2].speed",
        ),
        (corridor.clone() + "\n[plot]\nwidth = 3\n", "plot"),
        (
            edit(
                &sampled,
                "step = 0.001",
                "step = 0.001\nnoise = { seed = 1, position = 0.0, heading = 0.0, sigma = 1.0 }",
            ),
            "simulation.noise.sigma",
        ),
    ];
    for (text, field) in cases {
        assert_rejected(field, &text, field, "unknown field");
    }
}

/// Checks proofs/cli.md §1: a required field that is absent is rejected naming it; so is a file
/// without waypoints.
#[test]
fn missing_fields_are_rejected_naming_them() {
    let corridor = shipped("corridor");
    let no_waypoints: String = {
        let parts: Vec<&str> = corridor.split("[[waypoints]]").collect();
        let last = parts[parts.len() - 1];
        let simulation = &last[last.find("[simulation]").expect("simulation")..];
        format!("{}{}", parts[0], simulation)
    };
    let cases = [
        (edit(&corridor, "k = 2.0\n", ""), "gains.k"),
        (
            edit(&corridor, "pose = [0.9, 0.9, 0.5]\n", ""),
            "start.pose",
        ),
        (
            edit_waypoint(&corridor, 2, "accuracy = 0.01\n", ""),
            "waypoints[2].accuracy",
        ),
        (
            edit_waypoint(&corridor, 3, "velocity = 0.5\n", ""),
            "waypoints[3].velocity",
        ),
        (edit(&corridor, "step = 0.001\n", ""), "simulation.step"),
        (
            edit(&corridor, "mode = \"continuous\"\n", ""),
            "simulation.mode",
        ),
        (no_waypoints, "waypoints"),
    ];
    for (text, field) in cases {
        assert_rejected(field, &text, field, "missing");
    }
}

/// Checks proofs/cli.md §1: a field of the wrong TOML type is rejected naming it.
#[test]
fn wrong_types_are_rejected_naming_the_field() {
    let corridor = shipped("corridor");
    let sampled = edit(&corridor, "mode = \"continuous\"", "mode = \"sampled\"");
    let cases = [
        (
            edit(&corridor, "duration = 40.0", "duration = \"40\""),
            "simulation.duration",
        ),
        (
            edit(&corridor, "pose = [0.9, 0.9, 0.5]", "pose = [0.9, 0.9]"),
            "start.pose",
        ),
        (
            edit(&corridor, "pose = [0.9, 0.9, 0.5]", "pose = 0.9"),
            "start.pose",
        ),
        (
            edit(&corridor, "mode = \"continuous\"", "mode = 1"),
            "simulation.mode",
        ),
        (edit(&corridor, "k = 2.0", "k = true"), "gains.k"),
        (
            edit(
                &sampled,
                "step = 0.001",
                "step = 0.001\nnoise = { seed = 1.5, position = 0.0, heading = 0.0 }",
            ),
            "simulation.noise.seed",
        ),
        (
            edit(
                &shipped("point"),
                "[[waypoints]] # the reference",
                "[waypoints] # the reference",
            ),
            "waypoints",
        ),
        (
            "waypoints = [1]\n".to_owned()
                + &edit(
                    &shipped("point"),
                    "[[waypoints]] # the reference q_r\npose = [0.0, 0.0, 0.0]",
                    "",
                ),
            "waypoints[1]",
        ),
    ];
    for (text, field) in cases {
        assert_rejected(field, &text, field, "expected");
    }
}

/// Checks proofs/cli.md §1: the last waypoint has a pose only; a velocity, accuracy or dwell there
/// is rejected naming it, also in a point-stabilisation file.
#[test]
fn the_last_waypoint_has_a_pose_only() {
    let corridor = shipped("corridor");
    let goal = "pose = [5.0, 1.0, -1.5707963267948966]";
    for key in ["velocity = 0.0", "accuracy = 0.01", "dwell = 1.0"] {
        let text = edit_waypoint(&corridor, 6, goal, &format!("{goal}\n{key}"));
        let field = format!("waypoints[6].{}", key.split(' ').next().expect("key"));
        assert_rejected(key, &text, &field, "has a pose only");
    }
    let point = shipped("point");
    let text = edit(
        &point,
        "pose = [0.0, 0.0, 0.0]",
        "pose = [0.0, 0.0, 0.0]\naccuracy = 0.01",
    );
    assert_rejected("point", &text, "waypoints[1].accuracy", "has a pose only");
}

/// Checks proofs/cli.md §1: numbers outside their ranges are rejected naming the field: gains,
/// λ, ℑ, duration, step, the step count, the mode, noise, coordinates beyond 1e12 m, an arrival
/// window below 0 or set for a point target.
#[test]
fn out_of_range_values_are_rejected_naming_the_field() {
    let corridor = shipped("corridor");
    let sampled = edit(&corridor, "mode = \"continuous\"", "mode = \"sampled\"");
    let noise = |n: &str| {
        edit(
            &sampled,
            "step = 0.001",
            &format!("step = 0.001\nnoise = {n}"),
        )
    };
    let cases = [
        (
            edit(&corridor, "gamma = 2.0", "gamma = 0.0"),
            "gains.gamma",
            "must be finite and > 0",
        ),
        (
            edit(&corridor, "k = 2.0", "k = -1"),
            "gains.k",
            "must be finite and > 0",
        ),
        (
            edit(&corridor, "k = 2.0", "k = 2.0\nlambda_start = 0.0"),
            "gains.lambda_start",
            "out of range",
        ),
        (
            edit(&corridor, "k = 2.0", "k = 2.0\noverrun = -1.0"),
            "gains.overrun",
            "out of range",
        ),
        (
            edit(&corridor, "duration = 40.0", "duration = 0.0"),
            "simulation.duration",
            "out of range",
        ),
        (
            edit(&corridor, "step = 0.001", "step = -0.001"),
            "simulation.step",
            "out of range",
        ),
        (
            edit(&corridor, "step = 0.001", "step = 1e-9"),
            "simulation.step",
            "exceeds the limit",
        ),
        (
            edit(&corridor, "step = 0.001", "step = 5e-324"),
            "simulation.step",
            "exceeds the limit",
        ),
        (
            edit(&corridor, "mode = \"continuous\"", "mode = \"fast\""),
            "simulation.mode",
            "is not one of",
        ),
        (
            edit(
                &corridor,
                "step = 0.001",
                "step = 0.001\nnoise = { seed = 1, position = 0.001, heading = 0.001 }",
            ),
            "simulation.noise",
            "needs mode = \"sampled\"",
        ),
        (
            noise("{ seed = 1, position = -0.001, heading = 0.001 }"),
            "simulation.noise.position",
            "out of range",
        ),
        (
            noise("{ seed = 1, position = 0.001, heading = -1.0 }"),
            "simulation.noise.heading",
            "out of range",
        ),
        (
            noise("{ seed = -1, position = 0.001, heading = 0.001 }"),
            "simulation.noise.seed",
            "out of range",
        ),
        (
            edit(
                &corridor,
                "pose = [0.9, 0.9, 0.5]",
                "pose = [1e13, 0.9, 0.5]",
            ),
            "start.pose.x",
            "out of range",
        ),
        (
            edit_waypoint(&corridor, 4, "[4.0, 3.0,", "[4.0, -1e300,"),
            "waypoints[4].pose.y",
            "out of range",
        ),
        (
            format!("{corridor}\n[arrival]\nwindow = -0.05\n"),
            "arrival.window",
            "out of range",
        ),
        (
            format!("{}\n[arrival]\nwindow = 0.05\n", shipped("point")),
            "arrival.window",
            "out of range (0 for a point target)",
        ),
    ];
    for (text, field, phrase) in cases {
        assert_rejected(field, &text, field, phrase);
    }
}

/// Checks proofs/cli.md §1: every `PathError` variant that a scenario can reach is reported with
/// the scenario field (the waypoint, or its value) first and the path error's own message, which
/// names the waypoint and the leg. (`NonFinite` and `TooFewWaypoints` are caught earlier, naming
/// the TOML field: see the NaN, infinity and missing-field tests.)
#[test]
fn every_reachable_path_error_is_reported_with_its_waypoint() {
    let c = shipped("corridor");
    let cases = [
        (
            "Accuracy",
            edit_waypoint(&c, 2, "accuracy = 0.01", "accuracy = 0.0"),
            "waypoints[2].accuracy",
            "waypoint 2: accuracy eps must be > 0",
        ),
        (
            "NegativeDwell",
            edit_waypoint(&c, 1, "accuracy = 0.001", "accuracy = 0.001\ndwell = -1.0"),
            "waypoints[1].dwell",
            "waypoint 1: stand-still time must be >= 0",
        ),
        (
            "DwellWhileMoving",
            edit_waypoint(&c, 2, "accuracy = 0.01", "accuracy = 0.01\ndwell = 1.0"),
            "waypoints[2].dwell",
            "waypoint 2: a stand-still of 1 s needs speed 0",
        ),
        (
            "OppositeVelocities",
            edit_waypoint(&c, 3, "velocity = 0.5", "velocity = -0.5"),
            "waypoints[3]",
            "leg 3: speeds 0.5 at waypoint 2 and -0.5 at waypoint 3 have opposite signs",
        ),
        (
            "RestToRest",
            edit_waypoint(&c, 2, "velocity = 0.5", "velocity = 0.0"),
            "waypoints[2]",
            "leg 2: speed 0 at both waypoint 1 and waypoint 2",
        ),
        (
            "Coincident",
            edit_waypoint(&c, 2, "[1.0, 2.0,", "[1.0, 1.0,"),
            "waypoints[2]",
            "leg 2: waypoints 1 and 2 are at the same position",
        ),
        (
            "WrongDirection",
            edit_waypoint(&c, 2, "[1.0, 2.0,", "[1.0, 0.0,"),
            "waypoints[2]",
            "from waypoint 1 to the frame of waypoint 2 must have the sign opposite",
        ),
        (
            "CrossesYAxis",
            edit_waypoint(&c, 1, "accuracy = 0.001", "accuracy = 2.0"),
            "waypoints[2]",
            "leg 2: waypoint 1 is -1 m from the y axis of waypoint 2, not more than its accuracy 2",
        ),
        (
            "TerminalGain",
            edit(&c, "gamma = 2.0", "gamma = 0.3"),
            "gains.gamma, waypoints[6]",
            "leg 6 (the terminal leg): gain gamma = 0.3 must exceed -v/d",
        ),
    ];
    for (variant, text, field, phrase) in cases {
        assert_rejected(variant, &text, field, phrase);
    }
}

/// Checks proofs/cli.md §1: any valid path of lines, arcs, stops, reversals and stand-stills,
/// written as a scenario, is accepted by `check` with exit code 0, and the file gives back the
/// same waypoints, goal and gains (floats written with `{:?}` round-trip exactly) and prints the
/// same d_i.
#[test]
fn every_valid_path_written_as_a_scenario_is_accepted() {
    let mut runner = proptest::test_runner::TestRunner::new(config(48));
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    runner
        .run(&valid_path(), |(waypoints, goal, gains)| {
            let text = scenario_toml(&waypoints, &goal, &gains, &waypoints[0].pose);
            let scenario = Scenario::from_toml(&text)
                .map_err(|e| TestCaseError::fail(format!("rejected: {e}\n{text}")))?;
            prop_assert_eq!(scenario.waypoints(), waypoints.as_slice());
            prop_assert_eq!(scenario.goal(), goal);
            prop_assert_eq!(scenario.gains(), gains);
            fs::write(&file, &text).expect("write");
            let r = sordalen([OsStr::new("check"), file.as_os_str()]);
            prop_assert_eq!(r.code, Some(0), "stderr {}", r.stderr);
            let path = scenario.path().expect("a path");
            let d: Vec<f64> = (2..=path.len())
                .map(|i| path.leg(i).expect("leg").d)
                .collect();
            prop_assert_eq!(printed_d(&r.stdout), d);
            Ok(())
        })
        .expect("property");
}

fn scenario_toml(
    waypoints: &[Waypoint<f64>],
    goal: &Pose<f64>,
    gains: &Gains<f64>,
    start: &Pose<f64>,
) -> String {
    let pose = |p: &Pose<f64>| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.theta);
    let mut s = format!(
        "[gains]\ngamma = {:?}\nk = {:?}\n[start]\npose = {}\n",
        gains.gamma(),
        gains.k(),
        pose(start)
    );
    for w in waypoints {
        s += &format!(
            "[[waypoints]]\npose = {}\nvelocity = {:?}\naccuracy = {:?}\ndwell = {:?}\n",
            pose(&w.pose),
            w.v,
            w.eps,
            w.dwell
        );
    }
    s += &format!(
        "[[waypoints]]\npose = {}\n[simulation]\nduration = 10.0\nmode = \"sampled\"\nstep = 0.01\n",
        pose(goal)
    );
    s
}

/// The list of `d = [...]` in the output of `check`.
fn printed_d(stdout: &str) -> Vec<f64> {
    let line = stdout
        .lines()
        .find_map(|l| l.strip_prefix("d = ["))
        .unwrap_or_else(|| panic!("no d line in {stdout}"));
    line.trim_end_matches(']')
        .split(", ")
        .map(parse_f64)
        .collect()
}

/// Whether two messages have the same words, numbers compared by value: the binary prints the
/// library's numbers in their shortest form (`1e100` for its 101 digits).
fn same_up_to_numbers(a: &str, b: &str) -> bool {
    let words = |s: &str| -> Vec<String> {
        s.split(|c: char| c.is_whitespace() || c == ',' || c == ';' || c == '(' || c == ')')
            .filter(|w| !w.is_empty())
            .map(|w| match w.parse::<f64>() {
                Ok(x) => format!("{x:?}"),
                Err(_) => w.to_owned(),
            })
            .collect()
    };
    words(a) == words(b)
}

/// Checks proofs/cli.md §1: whatever a field is replaced by, a line removed or duplicated, or an
/// unknown key inserted, `check` exits 0 (and says valid) or 2 with one line `error: …`, never
/// panics; and it agrees with `Scenario::from_toml` (numbers compared by value), except that a
/// text the loader accepts is rejected by `check` when its run leaves the bounds of the proofs
/// or cannot be drawn (§8), which only a command that runs and draws it can see.
#[test]
fn mutated_scenarios_are_accepted_or_rejected_without_panic() {
    let mut runner = proptest::test_runner::TestRunner::new(config(96));
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    let bases: Vec<String> = SHIPPED.iter().map(|n| shipped(n)).collect();
    let strategy = (
        0..bases.len(),
        any::<proptest::sample::Index>(),
        0..4_u8,
        toml_value(),
    );
    runner
        .run(&strategy, |(base, line, kind, value)| {
            let lines: Vec<&str> = bases[base].lines().collect();
            let at = line.index(lines.len());
            let mut out: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
            match kind {
                0 => {
                    if let Some((key, _)) = lines[at].split_once(" = ") {
                        out[at] = format!("{key} = {value}");
                    }
                }
                1 => {
                    out.remove(at);
                }
                2 => out.insert(at, lines[at].to_owned()),
                _ => out.insert(at + 1, format!("bogus = {value}")),
            }
            let text = out.join("\n");
            fs::write(&file, &text).expect("write");
            let r = sordalen([OsStr::new("check"), file.as_os_str()]);
            let library = Scenario::from_toml(&text);
            match r.code {
                Some(0) => {
                    prop_assert!(library.is_ok(), "the library rejects what check accepts");
                    prop_assert!(r.stdout.contains(": valid"), "{}", r.stdout);
                }
                Some(2) => {
                    let lines: Vec<&str> = r.stderr.lines().collect();
                    prop_assert_eq!(lines.len(), 1, "{}", r.stderr);
                    prop_assert!(lines[0].starts_with("error: "), "{}", lines[0]);
                    match &library {
                        Err(e) => prop_assert!(
                            same_up_to_numbers(
                                lines[0],
                                &format!("error: {}: {e}", file.display())
                            ),
                            "{} vs {}",
                            lines[0],
                            e
                        ),
                        Ok(_) => prop_assert!(
                            RUN_REJECTIONS.iter().any(|p| lines[0].contains(p)),
                            "check rejects what the library loads: {}",
                            lines[0]
                        ),
                    }
                }
                other => prop_assert!(false, "exit code {other:?}: {}\n{text}", r.stderr),
            }
            Ok(())
        })
        .expect("property");
}

/// What `check` says of a scenario that loads but whose run it rejects (proofs/cli.md §8).
const RUN_REJECTIONS: [&str; 2] = ["left the bounds of the proofs", "cannot be drawn"];

/// Checks proofs/cli.md §1: a fresh draw of `mutated_scenarios_are_accepted_or_rejected_without_panic`
/// set the Dubins route's `radius` to 1e13 m. The loader accepts it (the route is planned and
/// resolved), but its planned waypoints lie beyond the plot's ±1e12 m, so `check` rejects the
/// run as one that cannot be drawn, with exit 2 and one line (§8).
#[test]
fn a_route_planned_beyond_the_plot_limit_loads_but_cannot_be_drawn() {
    let text = edit(&shipped("route_dubins"), "radius = 1.0", "radius = 1e13");
    Scenario::from_toml(&text).expect("the loader accepts it");
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    fs::write(&file, &text).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let line = error_line(&r);
    assert!(line.contains("cannot be drawn"), "{line}");
}

// -------------------------------------------------------------------------------------------
// §2 Exit codes

/// Checks proofs/cli.md §2: bad flags, a missing or unknown command, and bad values exit 2 with
/// one line `error: …` naming the flag or argument.
#[test]
fn bad_flags_exit_2_with_one_error_line() {
    let cases: [(&[&str], &str); 14] = [
        (&[], "command"),
        (&["frobnicate"], "frobnicate"),
        (&["demo", "--bogus"], "--bogus"),
        (&["demo", "--out"], "--out"),
        (&["simulate"], "SCENARIO"),
        (&["check", "a.toml", "extra"], "extra"),
        (&["eval"], "--pose"),
        (&["eval", "--pose", "1,2"], "--pose"),
        (&["eval", "--pose", "nan,0,0"], "--pose"),
        (&["eval", "--pose", "1,x,0"], "--pose"),
        (
            &["eval", "--pose", "0,0,0", "--reference", "1,1"],
            "--reference",
        ),
        (&["eval", "--pose", "0,0,0", "--gamma", "-1"], "--gamma"),
        (&["eval", "--pose", "0,0,0", "--k", "0"], "--k"),
        (&["eval", "--pose", "0,0,0", "--k", "inf"], "--k"),
    ];
    for (args, name) in cases {
        let r = sordalen(args);
        assert_eq!(r.code, Some(2), "{args:?}: {:?}", r.stderr);
        let line = error_line(&r);
        assert!(
            line.contains(name),
            "{args:?}: {line:?} does not name {name:?}"
        );
        assert!(r.stdout.is_empty(), "{args:?}: {:?}", r.stdout);
    }
}

/// Checks proofs/cli.md §2: `--help` and `--version` print to stdout and exit 0.
#[test]
fn help_and_version_exit_0() {
    for args in [
        &["--help"][..],
        &["--version"],
        &["eval", "--help"],
        &["help", "simulate"],
    ] {
        let r = sordalen(args);
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        assert!(!r.stdout.is_empty() && r.stderr.is_empty(), "{args:?}");
    }
}

/// Checks proofs/cli.md §2: an output directory that cannot be created exits 1 with one error
/// line, for `simulate` and `demo`, and creates nothing.
#[test]
fn unwritable_output_directory_exits_1_and_writes_nothing() {
    let dir = tempdir();
    let blocker = dir.path().join("a-file");
    fs::write(&blocker, "not a directory\n").expect("write");
    let out = blocker.join("out");
    let corridor = shipped_path("corridor");
    for args in [
        vec![
            OsStr::new("simulate"),
            corridor.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
        vec![OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()],
    ] {
        let r = sordalen(&args);
        assert_eq!(r.code, Some(1), "{:?}", r.stderr);
        let line = error_line(&r);
        assert!(line.contains("cannot create output directory"), "{line}");
        assert_eq!(read(&blocker), "not a directory\n");
        assert_eq!(entries(dir.path()), ["a-file"]);
    }
}

// -------------------------------------------------------------------------------------------
// §3 Outputs

/// Checks proofs/cli.md §3: when one output cannot be put in place (a directory is in the way of
/// velocities.svg, the fifth of six), the command exits 1 before any file is replaced: earlier outputs
/// keep their old contents, new ones are not created, no temporary file is left.
#[test]
fn a_blocked_output_fails_before_any_file_is_replaced() {
    let dir = tempdir();
    let out = dir.path().join("out");
    fs::create_dir_all(out.join("velocities.svg")).expect("directory in the way");
    fs::write(out.join("velocities.svg").join("keep"), "x").expect("write");
    fs::write(out.join("trajectory.csv"), "old\n").expect("write");
    fs::write(out.join("summary.json"), "old\n").expect("write");
    let r = sordalen([
        OsStr::new("simulate"),
        shipped_path("corridor").as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(1), "{:?}", r.stderr);
    assert!(error_line(&r).contains("velocities.svg"));
    assert_eq!(
        entries(&out),
        ["summary.json", "trajectory.csv", "velocities.svg"]
    );
    assert_eq!(read(&out.join("trajectory.csv")), "old\n");
    assert_eq!(read(&out.join("summary.json")), "old\n");
    assert_eq!(entries(&out.join("velocities.svg")), ["keep"]);
}

/// Checks proofs/cli.md §3: a second run replaces every output of the first with identical
/// contents (the runs are deterministic) and leaves exactly the outputs, no temporary files.
#[test]
fn outputs_replace_earlier_ones_and_leave_no_temporary_files() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let cusp = shipped_path("cusp");
    let args = [
        OsStr::new("simulate"),
        cusp.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ];
    assert_eq!(sordalen(args).code, Some(0));
    let first: Vec<String> = SIMULATE_OUTPUTS
        .iter()
        .map(|n| read(&out.join(n)))
        .collect();
    fs::write(out.join("summary.json"), "stale\n").expect("write");
    assert_eq!(sordalen(args).code, Some(0));
    let second: Vec<String> = SIMULATE_OUTPUTS
        .iter()
        .map(|n| read(&out.join(n)))
        .collect();
    assert!(first == second, "outputs differ between two runs");
    let mut expected: Vec<String> = SIMULATE_OUTPUTS.iter().map(|s| (*s).to_owned()).collect();
    expected.sort();
    assert_eq!(entries(&out), expected);
}

// -------------------------------------------------------------------------------------------
// §4 simulate

/// Checks proofs/cli.md §4: `simulate` writes the five outputs for each shipped scenario, with the
/// exact CSV headers, one trajectory row per sample, one switch row per switch, a summary.json that
/// parses and says arrived = true with the final pose at the goal, and two SVG documents.
#[test]
fn simulate_writes_every_output_for_each_shipped_scenario() {
    for name in SHIPPED {
        let dir = tempdir();
        let out = dir.path().join("out");
        let r = sordalen([
            OsStr::new("simulate"),
            shipped_path(name).as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        assert!(r.stderr.is_empty(), "{name}: {}", r.stderr);
        let mut expected: Vec<String> = SIMULATE_OUTPUTS.iter().map(|s| (*s).to_owned()).collect();
        expected.sort();
        assert_eq!(entries(&out), expected, "{name}");

        let trajectory = read(&out.join("trajectory.csv"));
        let rows: Vec<&str> = trajectory.lines().collect();
        assert_eq!(rows[0], "t,x,y,theta,v,omega,index,phase", "{name}");
        assert!(
            rows[1..].iter().all(|r| r.split(',').count() == 8),
            "{name}"
        );
        let switches = read(&out.join("switches.csv"));
        let switch_rows: Vec<&str> = switches.lines().collect();
        assert_eq!(
            switch_rows[0], "t,to_index,v_before,v_after,x,y,theta",
            "{name}"
        );

        let summary = json(&read(&out.join("summary.json")));
        // Every key of §4, always present (the three of §9 null without [limits]).
        for key in SUMMARY_KEYS {
            assert!(summary.get(key).is_some(), "{name}: summary has no {key}");
        }
        assert_eq!(
            summary.as_object().expect("an object").len(),
            SUMMARY_KEYS.len(),
            "{name}: keys beyond §4's"
        );
        assert_eq!(summary["arrived"], serde_json::Value::Bool(true), "{name}");
        assert!(summary["arrival_time"].as_f64().is_some(), "{name}");
        assert_eq!(
            summary["samples"].as_u64(),
            Some(rows.len() as u64 - 1),
            "{name}"
        );
        let times = summary["switch_times"].as_array().expect("switch_times");
        assert_eq!(times.len(), switch_rows.len() - 1, "{name}");
        let scenario = Scenario::from_toml(&shipped(name)).expect("valid");
        assert_eq!(
            times.len(),
            scenario.poses().len() - 1,
            "{name}: one switch per waypoint"
        );
        let q = pose_from_json(&summary["final_pose"]);
        let goal = scenario.goal();
        assert!(
            (q.x - goal.x).hypot(q.y - goal.y) < ARRIVAL_TOL,
            "{name}: {q:?}"
        );
        assert_abs_diff_eq!(
            sordalen::wrap_angle(q.theta - goal.theta),
            0.0,
            epsilon = ARRIVAL_TOL
        );

        for svg in ["path.svg", "velocities.svg"] {
            let text = read(&out.join(svg));
            assert!(
                text.contains("<svg") && text.trim_end().ends_with("</svg>"),
                "{name}: {svg}"
            );
        }
        assert!(r.stdout.contains("arrived at t ="), "{name}: {}", r.stdout);
    }
}

/// `check` warns about a heading mismatch above this [rad] (proofs/cli.md §6).
const HEADING_MISMATCH_TOL: f64 = 1e-9;

/// The keys of summary.json (proofs/cli.md §4).
const SUMMARY_KEYS: [&str; 20] = [
    "scenario",
    "kind",
    "mode",
    "step",
    "duration",
    "goal",
    "final_pose",
    "final_distance",
    "final_heading_error",
    "arrived",
    "arrival_time",
    "arrival_measured_distance",
    "arrival_measured_heading_error",
    "max_abs_v",
    "max_abs_omega",
    "switch_times",
    "samples",
    "limits",
    "limited_fraction",
    "min_scale",
];

/// Every shipped scenario with the arrival time `simulate` reports, to the decimals that
/// proofs/cli.md §4, §9, §10 and §11 quote (◇ measured for the f64 build on x86-64): name, time [s],
/// decimals.
const MEASURED_ARRIVALS: [(&str, f64, i32); 11] = [
    ("corridor", 28.544, 3),
    ("dense_parking", 42.92, 2),
    ("dense_room", 46.74, 2),
    ("point", 13.427, 3),
    ("cusp", 28.508, 3),
    ("stand_still", 30.510, 3),
    ("limited", 38.70, 2),
    ("route_dubins", 35.73, 2),
    ("route_reeds_shepp", 20.53, 2),
    ("robustness_corridor", 22.984, 3),
    ("robustness_point", 13.50, 2),
];

/// The route scenarios of proofs/cli.md §10 (◇): name, route poses, waypoints n (with the goal),
/// cusps, max |v| [m/s] and max |ω| [rad/s] to 3 decimals.
const MEASURED_ROUTES: [(&str, usize, usize, usize, f64, f64); 2] = [
    ("route_dubins", 4, 11, 0, 0.500, 0.518),
    ("route_reeds_shepp", 2, 8, 2, 0.400, 0.400),
];

/// limited.toml's final distance [m] and heading error [rad] (proofs/cli.md §4, §9, ◇), to the
/// two digits quoted.
const LIMITED_FINAL: (f64, f64) = (1.46e-8, 4.7e-9);

/// limited.toml's `limited_fraction` (proofs/cli.md §9, ◇), to the 3 decimals quoted.
const LIMITED_FRACTION: f64 = 0.663;

/// Whether `x` prints as `quoted` to `decimals` decimals.
fn rounds_to(x: f64, quoted: f64, decimals: i32) -> bool {
    (x - quoted).abs() <= 0.5 * 10f64.powi(-decimals)
}

/// Checks proofs/cli.md §4 ◇: each of the 11 shipped scenarios (every file of scenarios/) arrives
/// under `simulate`, within its arrival tolerances, at the time `MEASURED_ARRIVALS` quotes; the
/// route scenarios of §10 have the poses, waypoints, cusps and peak commands of
/// `MEASURED_ROUTES`, and limited.toml (§9) ends `LIMITED_FINAL` from its goal, with
/// `min_scale` = 0 and `limited_fraction` = `LIMITED_FRACTION`.
#[test]
fn every_shipped_scenario_arrives_at_its_measured_time() {
    let mut files: Vec<String> = fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenarios"))
        .expect("scenarios/")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|f| f.ends_with(".toml"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = MEASURED_ARRIVALS
        .iter()
        .map(|m| format!("{}.toml", m.0))
        .collect();
    listed.sort();
    assert_eq!(files, listed, "the shipped scenarios");
    for (name, time, decimals) in MEASURED_ARRIVALS {
        let dir = tempdir();
        let r = sordalen([
            OsStr::new("simulate"),
            shipped_path(name).as_os_str(),
            OsStr::new("--out"),
            dir.path().as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let summary = json(&read(&dir.path().join("summary.json")));
        assert_eq!(summary["arrived"], true, "{name}");
        let t = summary["arrival_time"].as_f64().expect("a time");
        assert!(
            rounds_to(t, time, decimals),
            "{name}: arrives at {t} s, quoted {time}"
        );
        // From the file: a dense scenario reads its pose file from the file's directory.
        let config = Scenario::from_file(&shipped_path(name))
            .expect("valid")
            .config();
        let (d, h) = (
            summary["final_distance"].as_f64().expect("a number"),
            summary["final_heading_error"]
                .as_f64()
                .expect("a number")
                .abs(),
        );
        assert!(
            d <= config.arrival_distance && h <= config.arrival_heading,
            "{name}: {d:e}, {h:e}"
        );
        if name == "limited" {
            assert!((d - LIMITED_FINAL.0).abs() <= 0.005e-8, "limited: {d:e}");
            assert!((h - LIMITED_FINAL.1).abs() <= 0.05e-9, "limited: {h:e}");
            // §9: from rest under an acceleration limit the first command is zero, so s = 0.
            assert_eq!(summary["min_scale"].as_f64(), Some(0.0));
            let fraction = summary["limited_fraction"].as_f64().expect("a number");
            assert!(
                rounds_to(fraction, LIMITED_FRACTION, 3),
                "limited: {fraction}"
            );
        }
        if let Some(&(_, poses, n, cusps, v, omega)) = MEASURED_ROUTES.iter().find(|m| m.0 == name)
        {
            let scenario = Scenario::from_toml(&shipped(name)).expect("valid");
            let route = scenario.route().expect("a route scenario");
            assert_eq!(
                (
                    shipped(name).matches("[[route]]").count(),
                    scenario.waypoints().len() + 1,
                    route.cusps()
                ),
                (poses, n, cusps),
                "{name}"
            );
            let peak = |key: &str| summary[key].as_f64().expect("a number");
            assert!(
                rounds_to(peak("max_abs_v"), v, 3),
                "{name}: max |v| {}",
                peak("max_abs_v")
            );
            assert!(
                rounds_to(peak("max_abs_omega"), omega, 3),
                "{name}: max |ω| {}",
                peak("max_abs_omega")
            );
        }
    }
}

/// The corridor sampled at `period` [s] (and its gains replaced by `gains` when given).
fn sampled_corridor(period: &str, gains: Option<&str>) -> String {
    let text = edit(
        &edit(
            &shipped("corridor"),
            "mode = \"continuous\"",
            "mode = \"sampled\"",
        ),
        "step = 0.001",
        &format!("step = {period}"),
    );
    match gains {
        Some(g) => edit(&text, "gamma = 2.0\nk = 2.0", g),
        None => text,
    }
}

/// Checks proofs/cli.md §8: a sampled period beyond h_max = 1/(2 max(γ(1 + π²/4), k)) (72.1 ms
/// for the corridor's γ = k = 2) is a warning, one `warning: simulation.step: …` line on stderr
/// from both `check` and `simulate`, with exit code 0 (and the corridor, ◇ measured, arrives at
/// h = 0.2 s); a period below it gives no warning; γh ≥ 2 or kh ≥ 2 is rejected by both.
#[test]
fn a_period_beyond_h_max_is_a_warning_and_gamma_h_of_2_an_error() {
    let (check, simulate, dir) = check_and_simulate(&sampled_corridor("0.2", None));
    for (name, r) in [("check", &check), ("simulate", &simulate)] {
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let lines: Vec<&str> = r.stderr.lines().collect();
        assert_eq!(lines.len(), 1, "{name}: {:?}", r.stderr);
        assert!(
            lines[0]
                .starts_with("warning: simulation.step: the sampling period 0.2 s exceeds h_max"),
            "{name}: {}",
            lines[0]
        );
    }
    let summary = json(&read(&dir.path().join("out").join("summary.json")));
    assert_eq!(summary["arrived"], true, "the corridor at h = 0.2 s");
    let (check, simulate, _dir) = check_and_simulate(&sampled_corridor("0.072", None));
    for (name, r) in [("check", &check), ("simulate", &simulate)] {
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        assert!(r.stderr.is_empty(), "{name} at h = 0.072 s: {}", r.stderr);
    }
    for (case, text) in [
        ("γh = 2", sampled_corridor("1.0", None)),
        (
            "kh = 2",
            sampled_corridor("0.5", Some("gamma = 2.0\nk = 4.0")),
        ),
    ] {
        assert_both_reject(
            case,
            &text,
            &["simulation.step: the sampled loop cannot converge"],
        );
    }
}

/// Checks proofs/cli.md §4: the files agree with the library's run of the same scenario: every
/// trajectory row and switch row, and the summary's numbers, equal `Scenario::run` exactly (the
/// simulation is deterministic, and `{:?}` and serde_json print floats that read back exactly).
#[test]
fn simulate_outputs_agree_with_the_library() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let r = sordalen([
        OsStr::new("simulate"),
        shipped_path("corridor").as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let outcome = Scenario::from_toml(&shipped("corridor"))
        .expect("valid")
        .run()
        .expect("runs");
    let trajectory = read(&out.join("trajectory.csv"));
    let rows: Vec<Vec<&str>> = trajectory
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), outcome.samples.len());
    for (row, s) in rows.iter().zip(&outcome.samples) {
        let numbers: Vec<f64> = row[..6].iter().map(|x| parse_f64(x)).collect();
        let expected = [
            s.t,
            s.pose.x,
            s.pose.y,
            s.pose.theta,
            s.command.v,
            s.command.omega,
        ];
        assert!(numbers == expected, "{row:?} vs {expected:?}");
        assert_eq!(row[6], s.index.to_string());
        assert_eq!(row[7], format!("{:?}", s.phase));
    }
    let switches = read(&out.join("switches.csv"));
    let rows: Vec<Vec<f64>> = switches
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(parse_f64).collect())
        .collect();
    assert_eq!(rows.len(), outcome.switches.len());
    for (row, s) in rows.iter().zip(&outcome.switches) {
        let expected = [
            s.t,
            s.to_index as f64,
            s.v_before,
            s.v_after,
            s.pose.x,
            s.pose.y,
            s.pose.theta,
        ];
        assert!(row.as_slice() == expected, "{row:?} vs {expected:?}");
    }
    let summary = json(&read(&out.join("summary.json")));
    assert!(pose_from_json(&summary["final_pose"]) == outcome.final_pose());
    assert_eq!(summary["arrival_time"].as_f64(), outcome.arrival_time);
    assert_eq!(summary["max_abs_v"].as_f64(), Some(outcome.max_abs_v()));
    assert_eq!(
        summary["max_abs_omega"].as_f64(),
        Some(outcome.max_abs_omega())
    );
    let times: Vec<f64> = summary["switch_times"]
        .as_array()
        .expect("array")
        .iter()
        .map(|t| t.as_f64().expect("number"))
        .collect();
    let expected: Vec<f64> = outcome.switches.iter().map(|s| s.t).collect();
    assert!(times == expected);
}

/// Checks proofs/cli.md §4: a sampled run with noise is reproducible from its seed (two runs give
/// identical files) and depends on it (another seed gives another trajectory).
#[test]
fn sampled_noise_is_reproducible() {
    let dir = tempdir();
    let sampled = edit(
        &shipped("corridor"),
        "mode = \"continuous\"",
        "mode = \"sampled\"",
    );
    let with_seed = |seed: u64| {
        edit(
            &sampled,
            "step = 0.001",
            &format!(
                "step = 0.001\nnoise = {{ seed = {seed}, position = 0.001, heading = 0.001 }}"
            ),
        )
    };
    let run = |seed: u64, tag: &str| {
        let file = dir.path().join(format!("{tag}.toml"));
        fs::write(&file, with_seed(seed)).expect("write");
        let out = dir.path().join(tag);
        let r = sordalen([
            OsStr::new("simulate"),
            file.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{}", r.stderr);
        read(&out.join("trajectory.csv"))
    };
    let a = run(7, "a");
    let b = run(7, "b");
    let c = run(8, "c");
    assert!(a == b, "same seed, different trajectories");
    assert!(a != c, "different seeds, same trajectory");
}

/// Checks proofs/cli.md §4: scenarios/corridor.toml holds the paper's numbers (Section III):
/// p_1..p_6, V, ε, q_0 and k = γ = 2.
#[test]
fn corridor_scenario_has_the_papers_numbers() {
    let s = Scenario::from_toml(&shipped("corridor")).expect("valid");
    let poses = [
        Pose::new(1.0, 1.0, FRAC_PI_2),
        Pose::new(1.0, 2.0, FRAC_PI_2),
        Pose::new(2.0, 3.0, 0.0),
        Pose::new(4.0, 3.0, 0.0),
        Pose::new(5.0, 2.0, -FRAC_PI_2),
        Pose::new(5.0, 1.0, -FRAC_PI_2),
    ];
    // Exact: the file writes each number as the f64 nearest to the paper's value.
    assert_eq!(s.poses(), poses);
    let v: Vec<f64> = s.waypoints().iter().map(|w| w.v).collect();
    let eps: Vec<f64> = s.waypoints().iter().map(|w| w.eps).collect();
    assert_eq!(v, [0.0, 0.5, 0.5, 0.5, 0.5]);
    assert_eq!(eps, [0.001, 0.01, 0.01, 0.01, 0.01]);
    assert_eq!(s.start(), Pose::new(0.9, 0.9, 0.5));
    assert_eq!(s.gains(), Gains::new(2.0, 2.0).expect("valid"));
    assert!(
        !s.is_point()
            && Scenario::from_toml(&shipped("point"))
                .expect("valid")
                .is_point()
    );
}

// -------------------------------------------------------------------------------------------
// §5 demo

/// Checks proofs/cli.md §5: `demo` writes fig4–fig6 as SVG and CSV: fig4.csv has a run column with
/// 16 runs, each starting on the unit circle with θ(0) = π/2, and is, row for row, the library's
/// point-law runs from φ_j = 2πj/16 (continuous RK4, 1 ms, 30 s) thinned by `plot::downsample` to
/// 1000; fig5.csv and fig6.csv are the shipped corridor's run thinned to 5000; the printed table
/// has a row per run, every run arrived, and the corridor row lists its five switch times. No
/// progress bar is drawn when stderr is not a terminal.
#[test]
fn demo_writes_figures_4_to_6_and_their_data() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let r = sordalen([OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    let mut expected: Vec<String> = DEMO_OUTPUTS.iter().map(|s| (*s).to_owned()).collect();
    expected.sort();
    assert_eq!(entries(&out), expected);
    for svg in ["fig4.svg", "fig5.svg", "fig6.svg"] {
        let text = read(&out.join(svg));
        assert!(
            text.contains("<svg") && text.trim_end().ends_with("</svg>"),
            "{svg}"
        );
    }

    let fig4 = read(&out.join("fig4.csv"));
    let mut lines = fig4.lines();
    assert_eq!(lines.next(), Some("run,t,x,y,theta,v,omega"));
    let mut starts: Vec<(usize, Vec<f64>)> = Vec::new();
    for line in lines {
        let (run, rest) = line.split_once(',').expect("a run column");
        let run: usize = run.parse().expect("run number");
        if starts.last().is_none_or(|(r, _)| *r != run) {
            starts.push((run, rest.split(',').map(parse_f64).collect()));
        }
    }
    assert_eq!(
        starts.iter().map(|(r, _)| *r).collect::<Vec<_>>(),
        (0..16).collect::<Vec<_>>()
    );
    for (run, row) in &starts {
        let (t, x, y, theta) = (row[0], row[1], row[2], row[3]);
        assert_eq!(t, 0.0, "run {run}");
        // cos² + sin² of one angle: within a few ulps of 1.
        assert_abs_diff_eq!(x.hypot(y), 1.0, epsilon = 1e-15);
        assert_eq!(theta, FRAC_PI_2, "run {run}: θ(0) = π/2 exactly");
    }
    assert_eq!(
        read(&out.join("fig5.csv")).lines().next(),
        Some("t,x,y,theta,index,phase")
    );
    assert_eq!(
        read(&out.join("fig6.csv")).lines().next(),
        Some("t,v,omega,index,phase")
    );

    let rows: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.starts_with("fig4") || l.starts_with("corridor"))
        .collect();
    assert_eq!(rows.len(), 17, "{}", r.stdout);
    for row in &rows {
        // The label ends in "deg" (fig. 4) or "5-6)" (the corridor); the arrival time follows.
        let (_, rest) = row
            .split_once("deg ")
            .or_else(|| row.split_once("5-6) "))
            .unwrap_or_else(|| panic!("unexpected label in {row:?}"));
        let arrival = rest
            .split_whitespace()
            .next()
            .and_then(|w| w.parse::<f64>().ok());
        assert!(
            arrival.is_some_and(|t| t > 0.0),
            "no arrival time in {row:?}"
        );
    }
    let corridor = rows.last().expect("corridor row");
    assert_eq!(
        corridor.matches(", ").count(),
        4,
        "five switch times: {corridor}"
    );

    // The data, row for row: the library's runs of §5 (the printed point law of Fig. 4,
    // `PointLaw::paper_controller`, from φ_j = 2πj/16, θ(0) = π/2, continuous RK4 with 1 ms
    // steps for 30 s; the shipped corridor), thinned by `plot::downsample` to 1000 and 5000
    // samples.
    use sordalen::sim::{Mode, Settings, run};
    let gains = Gains::new(1.35, 4.60).expect("the gains of Fig. 4");
    let settings = Settings {
        duration: 30.0,
        mode: Mode::Continuous { step: 1e-3 },
        noise: None,
    };
    let mut expected = String::from("run,t,x,y,theta,v,omega\n");
    for j in 0..16 {
        let phi = 2.0 * PI * j as f64 / 16.0;
        let law = sordalen::PointLaw::new(gains, Pose::new(0.0, 0.0, 0.0));
        let start = Pose::new(phi.cos(), phi.sin(), FRAC_PI_2);
        let run = run(law.paper_controller(), start, &settings).expect("runs");
        let keep = sordalen::plot::downsample(&run.samples, 1_000);
        for i in keep {
            let s = &run.samples[i];
            expected.push_str(&format!(
                "{j},{:?},{:?},{:?},{:?},{:?},{:?}\n",
                s.t, s.pose.x, s.pose.y, s.pose.theta, s.command.v, s.command.omega
            ));
        }
    }
    assert!(
        fig4 == expected,
        "fig4.csv is not the library's 16 runs, thinned"
    );
    let run = Scenario::from_toml(&shipped("corridor"))
        .expect("valid")
        .run()
        .expect("runs");
    let (mut fig5, mut fig6) = (
        String::from("t,x,y,theta,index,phase\n"),
        String::from("t,v,omega,index,phase\n"),
    );
    for i in sordalen::plot::downsample(&run.samples, 5_000) {
        let s = &run.samples[i];
        fig5.push_str(&format!(
            "{:?},{:?},{:?},{:?},{},{:?}\n",
            s.t, s.pose.x, s.pose.y, s.pose.theta, s.index, s.phase
        ));
        fig6.push_str(&format!(
            "{:?},{:?},{:?},{},{:?}\n",
            s.t, s.command.v, s.command.omega, s.index, s.phase
        ));
    }
    assert!(
        read(&out.join("fig5.csv")) == fig5,
        "fig5.csv is not the corridor's run, thinned"
    );
    assert!(
        read(&out.join("fig6.csv")) == fig6,
        "fig6.csv is not the corridor's run, thinned"
    );
}

// -------------------------------------------------------------------------------------------
// §6 check

/// Checks proofs/cli.md §6: `check` on the corridor prints d = [−1, −π/2, −2, −π/2, −1], the τ_f of
/// its cubic legs (−2d/(v_{i−1} + v_i) = 4, π, 4, π s), δ = 0.75 and λ = 1/6 of the terminal leg,
/// and the bounds of proofs/sequencer.md §6, with no warnings.
#[test]
fn check_prints_the_corridor_quantities() {
    let r = sordalen([OsStr::new("check"), shipped_path("corridor").as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(
        r.stderr.is_empty(),
        "warnings for the corridor: {}",
        r.stderr
    );
    let d = printed_d(&r.stdout);
    let paper = [-1.0, -FRAC_PI_2, -2.0, -FRAC_PI_2, -1.0];
    assert_eq!(d.len(), paper.len());
    for (d, p) in d.iter().zip(paper) {
        assert_abs_diff_eq!(*d, p, epsilon = D_TOL);
    }
    let tau_f = numbers_after(&r.stdout, "tau_f = ");
    assert_eq!(tau_f.len(), 4);
    for (t, e) in tau_f.iter().zip([4.0, PI, 4.0, PI]) {
        assert_abs_diff_eq!(*t, e, epsilon = D_TOL);
    }
    assert_abs_diff_eq!(
        numbers_after(&r.stdout, "delta = ")[0],
        0.75,
        epsilon = D_TOL
    );
    assert_abs_diff_eq!(
        numbers_after(&r.stdout, "lambda = ")[0],
        1.0 / 6.0,
        epsilon = D_TOL
    );
    // Profile phases: |b2 v| < π·max(|v|)/ε_I = π·0.5/0.01; feedback: γ√(1+π²/4)π; k = γ = 2.
    let c = (1.0 + PI * PI / 4.0).sqrt();
    let profile = numbers_after(&r.stdout, "pi*0.5/0.01 = ");
    assert_eq!(profile.len(), 4);
    assert!(profile.iter().all(|b| (b - PI * 0.5 / 0.01).abs() < 1e-12));
    let feedback = numbers_after(&r.stdout, "|b2 v| <= ");
    assert_eq!(feedback.len(), 6, "leg 1 and the five legs");
    assert!(feedback.iter().all(|b| (b - 2.0 * c * PI).abs() < 1e-12));
    let omega = numbers_after(&r.stdout, "|omega| <= ");
    assert!(
        omega
            .iter()
            .all(|b| (b - (2.0 * c * PI + 2.0 * PI)).abs() < 1e-12)
    );
    let omega_profile = numbers_after(&r.stdout, "|omega| < ");
    assert!(
        omega_profile
            .iter()
            .all(|b| (b - (PI * 0.5 / 0.01 + 2.0 * PI)).abs() < 1e-12)
    );
    // The configuration's λ and ℑ; |v| ≤ max(|v_{I−1}|, |v_I|) = 0.5 on the profile phases and
    // |v| ≤ γ√(1 + π²/4)|a| on the feedback phases.
    assert_eq!(numbers_after(&r.stdout, "lambda_start = "), [1.0]);
    assert_eq!(numbers_after(&r.stdout, "overrun = "), [1.0]);
    assert_eq!(numbers_after(&r.stdout, "profile:   |v| <= "), [0.5; 4]);
    let coefficients: Vec<f64> = r
        .stdout
        .match_indices("feedback:  |v| <= ")
        .map(|(at, key)| {
            let rest = &r.stdout[at + key.len()..];
            parse_f64(&rest[..rest.find('*').expect("c*|a|")])
        })
        .collect();
    assert_eq!(coefficients.len(), 6);
    assert!(coefficients.iter().all(|b| (b - 2.0 * c).abs() < 1e-12));
}

/// Checks proofs/cli.md §6: a heading that is not the tangent of the circle to the next waypoint
/// (`Path::heading_mismatch`) is a warning on stderr naming the waypoints, not an error.
#[test]
fn check_warns_about_heading_mismatches() {
    let dir = tempdir();
    let file = dir.path().join("mismatch.toml");
    let text = edit_waypoint(
        &shipped("corridor"),
        2,
        "[1.0, 2.0, 1.5707963267948966]",
        "[1.0, 2.0, 1.0]",
    );
    fs::write(&file, text).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // At the threshold: p_2's heading turned by 4e-9 and by 2.5e-10 rad; a waypoint i < n is
    // warned about exactly when |Path::heading_mismatch(i)| > HEADING_MISMATCH_TOL.
    for turned in ["1.5707963307948966", "1.5707963270448966"] {
        let text = edit_waypoint(
            &shipped("corridor"),
            2,
            "[1.0, 2.0, 1.5707963267948966]",
            &format!("[1.0, 2.0, {turned}]"),
        );
        let scenario = Scenario::from_toml(&text).expect("valid");
        let path = scenario.path().expect("a path");
        let expected: Vec<String> = (1..path.len())
            .filter(|&i| {
                path.heading_mismatch(i)
                    .is_some_and(|m| m.abs() > HEADING_MISMATCH_TOL)
            })
            .map(|i| format!("warning: waypoints[{i}]: heading mismatch"))
            .collect();
        fs::write(&file, &text).expect("write");
        let near = sordalen([OsStr::new("check"), file.as_os_str()]);
        assert_eq!(near.code, Some(0), "{}", near.stderr);
        let lines: Vec<&str> = near.stderr.lines().collect();
        assert_eq!(
            lines.len(),
            expected.len(),
            "θ_2 = {turned}: {}",
            near.stderr
        );
        for (line, want) in lines.iter().zip(&expected) {
            assert!(line.starts_with(want.as_str()), "{line}");
        }
        if turned.starts_with("1.57079633") {
            assert!(!expected.is_empty(), "4e-9 rad is above the threshold");
        } else {
            assert!(expected.is_empty(), "2.5e-10 rad is below the threshold");
        }
    }
    let warnings: Vec<&str> = r.stderr.lines().collect();
    assert_eq!(warnings.len(), 2, "{}", r.stderr);
    assert!(
        warnings[0].starts_with("warning: waypoints[1]: heading mismatch"),
        "{}",
        warnings[0]
    );
    assert!(
        warnings[1].starts_with("warning: waypoints[2]: heading mismatch"),
        "{}",
        warnings[1]
    );
    assert!(r.stdout.contains(": valid"));
}

/// Checks proofs/cli.md §6: `check` on a point-stabilisation file reports the Section II law with
/// a(0) and the bounds of proofs/closed-loop.md §4.
#[test]
fn check_reports_point_stabilisation() {
    let r = sordalen([OsStr::new("check"), shipped_path("point").as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.stdout.contains("point stabilisation"), "{}", r.stdout);
    let s = Scenario::from_toml(&shipped("point")).expect("valid");
    let a0 = numbers_after(&r.stdout, "a(0) = ")[0];
    assert!(
        a0 == s.start_arc_length(),
        "printed {a0:?} with round-trip precision"
    );
    let c = (1.0 + PI * PI / 4.0).sqrt();
    let omega = numbers_after(&r.stdout, "k*pi = ")[0];
    assert_abs_diff_eq!(omega, 1.35 * c * PI + 4.60 * PI, epsilon = 1e-12);
}

// -------------------------------------------------------------------------------------------
// §7 eval

fn eval_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["eval"];
    all.extend_from_slice(args);
    let r = sordalen(&all);
    assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1, "one JSON line");
    json(&r.stdout)
}

/// The library's values for `eval`, in its field order.
fn library_eval(q: &Pose<f64>, q_r: &Pose<f64>, gamma: f64, k: f64) -> [(&'static str, f64); 10] {
    let q_e = error_frame(q, q_r);
    let z = circle::eval(&q_e);
    let u = law::point_command(&Gains::new(gamma, k).expect("valid gains"), &z);
    [
        ("xe", q_e.x_e),
        ("ye", q_e.y_e),
        ("theta_e", q_e.theta_e),
        ("theta_d", z.theta_d),
        ("a", z.a),
        ("alpha", z.alpha),
        ("b1", z.b1),
        ("b2", z.b2),
        ("v", u.v),
        ("omega", u.omega),
    ]
}

fn assert_eval_matches(out: &serde_json::Value, expected: &[(&str, f64); 10]) {
    let object = out.as_object().expect("a JSON object");
    let keys: Vec<&str> = object.keys().map(String::as_str).collect();
    let mut want: Vec<&str> = expected.iter().map(|(k, _)| *k).collect();
    want.sort_unstable();
    let mut got = keys.clone();
    got.sort_unstable();
    assert_eq!(got, want, "fields");
    for (key, value) in expected {
        let printed = object[*key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} is not a number: {out}"));
        // Exact: serde_json prints the shortest decimal that reads back to the same f64.
        assert!(
            printed == *value || (printed == 0.0 && *value == 0.0),
            "{key}: printed {printed:?}, library {value:?}"
        );
    }
}

/// Checks proofs/cli.md §7: `eval` prints one JSON object whose ten fields equal the library's
/// error frame, circle map and point-law command, at ordinary poses and on the singular sets
/// (y_e = 0, the set 𝒟, the origin), with negative numbers and non-default gains.
#[test]
fn eval_agrees_with_the_library() {
    let cases: [(&str, Option<&str>, f64, f64); 6] = [
        ("0.3,-0.7,2.5", None, 1.35, 4.60),
        ("0,1,1.5707963267948966", None, 1.35, 4.60),
        ("-2,0,0.3", None, 2.0, 3.0),
        ("0,0,1", None, 0.5, 0.25),
        ("-1,0.5,3", Some("1,1,1"), 2.0, 3.0),
        ("1e-300,-1e-300,-3.14159", Some("-0.0,0,0"), 10.0, 0.1),
    ];
    for (pose, reference, gamma, k) in cases {
        let mut args = vec!["--pose", pose];
        if let Some(r) = reference {
            args.extend(["--reference", r]);
        }
        let (g, kk) = (format!("{gamma:?}"), format!("{k:?}"));
        args.extend(["--gamma", &g, "--k", &kk]);
        let out = eval_json(&args);
        let parse = |s: &str| {
            let v: Vec<f64> = s.split(',').map(parse_f64).collect();
            Pose::new(v[0], v[1], v[2])
        };
        let q_r = reference.map_or(Pose::new(0.0, 0.0, 0.0), parse);
        assert_eval_matches(&out, &library_eval(&parse(pose), &q_r, gamma, k));
    }
}

/// Checks proofs/cli.md §7: without `--reference`, `--gamma`, `--k`, `eval` uses q_r = (0, 0, 0),
/// γ = 1.35 and k = 4.60, the gains of Fig. 4.
#[test]
fn eval_defaults_are_the_fig4_gains_and_the_origin() {
    let default = eval_json(&["--pose", "0.4,-0.9,-2"]);
    let explicit = eval_json(&[
        "--pose",
        "0.4,-0.9,-2",
        "--reference",
        "0,0,0",
        "--gamma",
        "1.35",
        "--k",
        "4.60",
    ]);
    assert_eq!(default, explicit);
    assert_eval_matches(
        &default,
        &library_eval(
            &Pose::new(0.4, -0.9, -2.0),
            &Pose::new(0.0, 0.0, 0.0),
            1.35,
            4.60,
        ),
    );
}

/// Checks proofs/cli.md §7: for any finite pose and reference, extremes included, `eval` exits 0
/// with ten finite numbers (no `null`).
#[test]
fn eval_prints_finite_numbers_for_any_finite_pose() {
    let mut runner = proptest::test_runner::TestRunner::new(config(64));
    let strategy = (
        (any_finite(), any_finite(), any_finite()),
        (any_finite(), any_finite(), any_finite()),
    );
    runner
        .run(&strategy, |((x, y, th), (xr, yr, thr))| {
            let pose = format!("--pose={x:?},{y:?},{th:?}");
            let reference = format!("--reference={xr:?},{yr:?},{thr:?}");
            let r = sordalen(["eval", &pose, &reference]);
            prop_assert_eq!(r.code, Some(0), "{}", r.stderr);
            let out = json(&r.stdout);
            let object = out.as_object().expect("object");
            prop_assert_eq!(object.len(), 10);
            for (key, v) in object {
                prop_assert!(
                    v.as_f64().is_some_and(f64::is_finite),
                    "{} = {} for {} {}",
                    key,
                    v,
                    pose,
                    reference
                );
            }
            Ok(())
        })
        .expect("property");
}

// -------------------------------------------------------------------------------------------
// §8 One validation for check and simulate (issue 17)

/// Runs `check` and `simulate` (into a fresh DIR) on `text`.
fn check_and_simulate(text: &str) -> (Ran, Ran, tempfile::TempDir) {
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    fs::write(&file, text).expect("write scenario");
    let out = dir.path().join("out");
    let check = sordalen([OsStr::new("check"), file.as_os_str()]);
    let simulate = sordalen([
        OsStr::new("simulate"),
        file.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    (check, simulate, dir)
}

/// Both `check` and `simulate` exit 2 on `text` with the same one line `error: …` containing
/// every phrase of `phrases`, and nothing is written.
fn assert_both_reject(case: &str, text: &str, phrases: &[&str]) {
    let (check, simulate, dir) = check_and_simulate(text);
    for (name, r) in [("check", &check), ("simulate", &simulate)] {
        assert_eq!(
            r.code,
            Some(2),
            "{case}: {name} exit code; stderr {:?}",
            r.stderr
        );
        let line = error_line(r);
        for phrase in phrases {
            assert!(
                line.contains(phrase),
                "{case}: {name}: {line:?} does not say {phrase:?}"
            );
        }
        assert!(r.stdout.is_empty(), "{case}: {name} stdout {:?}", r.stdout);
    }
    assert_eq!(
        check.stderr, simulate.stderr,
        "{case}: the two messages differ"
    );
    assert!(
        !dir.path().join("out").exists(),
        "{case}: the output directory was created"
    );
}

/// Checks proofs/cli.md §8: F1 of issue 17, the corridor with step = 0.02, is rejected by `check`
/// as by `simulate`, with the message of the simulator's step limit.
#[test]
fn a_step_too_coarse_for_an_accuracy_is_rejected_by_check() {
    let text = edit(&shipped("corridor"), "step = 0.001", "step = 0.02");
    assert_both_reject(
        "F1",
        &text,
        &[
            "simulation: ",
            "step 0.02 s is too coarse for waypoint 2",
            "step <= 0.01 s",
        ],
    );
}

/// Checks proofs/cli.md §8: F2 of issue 17, a run that cannot be drawn (a start at 1e12 m, noise
/// of σ = 1e12 m, a duration of 1e308 s), exits 2 in `check` and `simulate` with the same message,
/// and no output directory is created.
#[test]
fn an_undrawable_run_is_rejected_by_check_and_simulate() {
    let point = shipped("point");
    let far = edit(
        &point,
        "pose = [0.7071067811865476, 0.7071067811865476, 1.5707963267948966]",
        "pose = [1e12, 0.0, 0.0]",
    );
    assert_both_reject(
        "start 1e12",
        &far,
        &["the run cannot be drawn", "velocities.svg"],
    );
    let noisy = edit(
        &point,
        "mode = \"continuous\"",
        "mode = \"sampled\"\nnoise = { seed = 1, position = 1e12, heading = 0.1 }",
    );
    assert_both_reject("noise 1e12", &noisy, &["the run cannot be drawn"]);
    let long = edit(
        &edit(&point, "duration = 30.0", "duration = 1e308"),
        "step = 0.001",
        "step = 1e302",
    );
    assert_both_reject("duration 1e308", &long, &["simulation.step: "]);
}

/// Checks proofs/simulator.md §8: F3 of issue 17, the point scenario at γ = 3000 (and at
/// k = 2 000 001, γ = 1e4) with 1 ms RK4 steps, where RK4 blows up, is rejected with exit 2 by
/// `check` and `simulate`, never reported as arrived, and the message gives the largest step.
#[test]
fn a_numerical_blow_up_is_rejected_not_reported_as_arrived() {
    let point = shipped("point");
    for (case, text) in [
        ("gamma 3000", edit(&point, "gamma = 1.35", "gamma = 3000")),
        ("k 2000001", edit(&point, "\nk = 4.60\n", "\nk = 2000001\n")),
        ("gamma 1e4", edit(&point, "gamma = 1.35", "gamma = 1e4")),
    ] {
        assert_both_reject(
            case,
            &text,
            &[
                "simulation.step: step 0.001 s is too coarse for the gains",
                "RK4 needs step <= ",
            ],
        );
    }
}

/// Checks proofs/cli.md §8: F5 of issue 17, derived infinities (τ_f = ∞ from a speed of 5e-324,
/// a profile bound π|v|/ε = ∞ from an accuracy of 5e-324, kπ = ∞ from k = 1.797e308) are rejected
/// by `check` and `simulate`, naming the field and the quantity.
#[test]
fn derived_infinities_are_rejected() {
    let corridor = shipped("corridor");
    let slow = edit_waypoint(&corridor, 2, "velocity = 0.5", "velocity = 5e-324");
    assert_both_reject(
        "velocity 5e-324",
        &slow,
        &["waypoints[2]: ", "tau_f of leg 2", "inf"],
    );
    let sampled = edit(&corridor, "mode = \"continuous\"", "mode = \"sampled\"");
    let sharp = edit_waypoint(&sampled, 2, "accuracy = 0.01", "accuracy = 5e-324");
    assert_both_reject(
        "accuracy 5e-324",
        &sharp,
        &["waypoints[2].accuracy: ", "inf"],
    );
    let stiff = edit(&corridor, "k = 2.0", "k = 1.797e308");
    assert_both_reject("k 1.797e308", &stiff, &["gains: ", "on |omega| = inf"]);
}

/// Checks proofs/cli.md §8: for numerically mutated shipped scenarios (one number replaced by an
/// extreme, a limit-straddling step or gain, or scaled by 10^±6), whenever `check` exits 0,
/// `simulate` exits 0, and whenever one exits 2 the other does with the same message.
#[test]
fn check_accepts_exactly_what_simulate_runs() {
    let mut runner = proptest::test_runner::TestRunner::new(config(24));
    let bases: Vec<String> = SHIPPED.iter().map(|n| shipped(n)).collect();
    let strategy = (
        0..bases.len(),
        any::<proptest::sample::Index>(),
        numeric_edit(),
    );
    let accepted = std::cell::Cell::new(0_u32);
    let rejected = std::cell::Cell::new(0_u32);
    runner
        .run(&strategy, |(base, at, change)| {
            let spans = number_spans(&bases[base]);
            let text = edit_number(&bases[base], spans[at.index(spans.len())].clone(), &change);
            let (check, simulate, _dir) = check_and_simulate(&text);
            prop_assert_eq!(
                check.code,
                simulate.code,
                "check {:?} vs simulate {:?}\n{}",
                check.stderr,
                simulate.stderr,
                text
            );
            match check.code {
                Some(0) => accepted.set(accepted.get() + 1),
                Some(2) => {
                    prop_assert_eq!(&check.stderr, &simulate.stderr);
                    rejected.set(rejected.get() + 1);
                }
                other => prop_assert!(false, "exit {other:?}: {}\n{text}", check.stderr),
            }
            Ok(())
        })
        .expect("property");
    eprintln!(
        "check_accepts_exactly_what_simulate_runs: {} accepted, {} rejected by both",
        accepted.get(),
        rejected.get()
    );
}

/// Checks proofs/cli.md §8: a route whose pose sits at the plot's limit (q_1 at y = 1e12, a
/// draw of the mutation property) plans waypoints just beyond it; the run succeeds and stays near
/// the start, and the figure is refused with an error naming the waypoint, not drawn and not a
/// panic. `check` and `simulate` then exit 2 alike (F2).
#[test]
fn a_route_planned_beyond_the_plot_limit_is_refused_by_the_figure() {
    let text = shipped("route_dubins").replace(
        "pose = [4.0, 2.0, 1.5707963267948966]",
        "pose = [4.0, 1e12, 1.5707963267948966]",
    );
    let scenario = Scenario::from_toml(&text).expect("the route plans");
    let limit = sordalen::plot::LIMIT;
    assert!(scenario.poses().iter().any(|p| p.y.abs() > limit));
    let outcome = scenario.run().expect("the run is valid");
    assert!(outcome.samples.iter().all(|s| s.pose.y.abs() < limit));
    let runs = [sordalen::plot::Run {
        label: "route",
        outcome: &outcome,
    }];
    let err = sordalen::plot::path_svg("route", &scenario.poses(), &runs)
        .expect_err("a waypoint beyond the limit cannot be drawn");
    assert!(err.to_string().contains("waypoint y = "), "{err}");
    let dir = tempdir();
    let file = dir.path().join("beyond.toml");
    fs::write(&file, &text).expect("write the scenario");
    let out_dir = dir.path().join("out");
    for args in [vec!["check"], vec!["simulate", "--out"]] {
        let mut cmd = Command::new(BIN);
        cmd.arg(args[0]).arg(&file);
        if args.len() > 1 {
            cmd.arg(args[1]).arg(&out_dir);
        }
        let out = cmd.output().expect("run the binary");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {out:?}");
    }
    assert!(
        !out_dir.exists(),
        "simulate wrote output for an undrawable run"
    );
}

/// Checks proofs/cli.md §8: the library half, over more mutants. Whenever `Scenario::from_toml`
/// accepts a numerically mutated shipped scenario, `Scenario::run` either succeeds or reports
/// that the run left the bounds of the proofs (no setting the simulator rejects gets through
/// validation); a successful run is finite and draws unless a sample or waypoint is beyond the
/// plot's ±1e12;
/// and a point run that arrives stayed inside |v| ≤ γ√(1 + π²/4)|a(0)| (proofs/closed-loop.md §4).
#[test]
fn every_accepted_scenario_runs_or_leaves_the_bounds() {
    use sordalen::scenario::ScenarioError;
    let mut runner = proptest::test_runner::TestRunner::new(config(160));
    let bases: Vec<String> = SHIPPED.iter().map(|n| shipped(n)).collect();
    let strategy = (
        0..bases.len(),
        any::<proptest::sample::Index>(),
        numeric_edit(),
    );
    // Rejected by validation, left the bounds, ran and did not arrive, arrived.
    let counts = std::cell::Cell::new([0_u32; 4]);
    let count = |i: usize| {
        let mut c = counts.get();
        c[i] += 1;
        counts.set(c);
    };
    runner
        .run(&strategy, |(base, at, change)| {
            let spans = number_spans(&bases[base]);
            let text = edit_number(&bases[base], spans[at.index(spans.len())].clone(), &change);
            let Ok(scenario) = Scenario::from_toml(&text) else {
                count(0);
                return Ok(());
            };
            let outcome = match scenario.run() {
                Ok(outcome) => outcome,
                Err(ScenarioError::LeftBounds { .. }) => {
                    count(1);
                    return Ok(());
                }
                Err(e) => {
                    prop_assert!(false, "{e}\n{text}");
                    unreachable!()
                }
            };
            let limit = sordalen::plot::LIMIT;
            // The figures draw the samples and the waypoints (a route's planned waypoints can
            // pass a route pose at the limit by the curve's turns).
            let beyond = outcome.samples.iter().any(|s| {
                [s.t, s.pose.x, s.pose.y, s.command.v, s.command.omega]
                    .iter()
                    .any(|x| !x.is_finite() || x.abs() > limit)
            }) || scenario
                .poses()
                .iter()
                .any(|p| p.x.abs() > limit || p.y.abs() > limit);
            let runs = [sordalen::plot::Run {
                label: "mutant",
                outcome: &outcome,
            }];
            let path = sordalen::plot::path_svg("mutant", &scenario.poses(), &runs);
            let commands = sordalen::plot::commands_svg("mutant", &outcome);
            prop_assert!(
                beyond || (path.is_ok() && commands.is_ok()),
                "{:?} {:?}\n{text}",
                path.err(),
                commands.err()
            );
            if scenario.is_point() && outcome.arrival_time.is_some() {
                let c = (1.0 + PI * PI / 4.0).sqrt();
                let bound = scenario.gains().gamma() * c * scenario.start_arc_length().abs();
                prop_assert!(
                    outcome.max_abs_v() <= bound * (1.0 + 1e-9),
                    "max |v| = {:e} above {bound:e}\n{text}",
                    outcome.max_abs_v()
                );
            }
            count(if outcome.arrival_time.is_some() { 3 } else { 2 });
            Ok(())
        })
        .expect("property");
    let [invalid, left, ran, arrived] = counts.get();
    eprintln!(
        "every_accepted_scenario_runs_or_leaves_the_bounds: {invalid} rejected, {left} left the \
         bounds, {ran} ran without arriving, {arrived} arrived"
    );
}

/// Checks proofs/cli.md §2: with stdout closed, `check`, `eval` and `simulate` exit 1 with one
/// line `error: …`, and `simulate` writes nothing (F6 of issue 17).
#[test]
fn a_closed_stdout_exits_1() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let point = shipped_path("point");
    let closed = |args: &[&OsStr]| {
        let o = Command::new("sh")
            .arg("-c")
            .arg("exec \"$0\" \"$@\" >&-")
            .arg(BIN)
            .args(args)
            .output()
            .expect("sh runs");
        Ran {
            code: o.status.code(),
            stdout: String::new(),
            stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        }
    };
    for args in [
        vec![OsStr::new("check"), point.as_os_str()],
        vec![
            OsStr::new("eval"),
            OsStr::new("--pose"),
            OsStr::new("1,0,0"),
        ],
        vec![
            OsStr::new("simulate"),
            point.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ] {
        let r = closed(&args);
        assert_eq!(r.code, Some(1), "{args:?}: stderr {:?}", r.stderr);
        assert!(error_line(&r).contains("stdout"), "{:?}", r.stderr);
    }
    assert!(!out.exists(), "simulate created its output directory");
    // A shell's `> /dev/null` is not a closed stdout.
    let o = Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" \"$@\" > /dev/null")
        .arg(BIN)
        .args([OsStr::new("check"), point.as_os_str()])
        .output()
        .expect("sh runs");
    assert_eq!(o.status.code(), Some(0));
}

/// Checks proofs/cli.md §3: with stdout on /dev/full, `simulate` exits 1, every earlier output
/// keeps its old contents, no temporary file is left, and a nested output directory it had to
/// create is removed again (F7 and F9 of issue 17).
#[test]
fn a_full_stdout_replaces_no_output() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let first = sordalen([
        OsStr::new("simulate"),
        shipped_path("point").as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(first.code, Some(0), "{}", first.stderr);
    let before: Vec<String> = SIMULATE_OUTPUTS
        .iter()
        .map(|n| read(&out.join(n)))
        .collect();
    let full = |out: &Path| {
        let file = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        Command::new(BIN)
            .args([
                OsStr::new("simulate"),
                shipped_path("corridor").as_os_str(),
                OsStr::new("--out"),
                out.as_os_str(),
            ])
            .stdout(file)
            .output()
            .expect("the binary runs")
    };
    let o = full(&out);
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.starts_with("error: cannot write to stdout"),
        "{stderr}"
    );
    let after: Vec<String> = SIMULATE_OUTPUTS
        .iter()
        .map(|n| read(&out.join(n)))
        .collect();
    assert_eq!(before, after, "an output was replaced");
    assert_eq!(
        entries(&out).len(),
        SIMULATE_OUTPUTS.len(),
        "{:?}",
        entries(&out)
    );
    let nested = dir.path().join("new").join("a").join("b");
    let o = full(&nested);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        !dir.path().join("new").exists(),
        "the new directories were left behind"
    );
}

/// Checks proofs/cli.md §1: more than `MAX_WAYPOINTS` = 10⁵ waypoints, or a text longer than
/// `MAX_TEXT_BYTES`, is rejected with exit 2 and a message that gives the limit (F8 of issue 17).
#[test]
fn the_waypoint_count_and_the_file_size_are_limited() {
    use sordalen::scenario::{MAX_TEXT_BYTES, MAX_WAYPOINTS};
    use std::fmt::Write as _;
    let mut text = String::from(
        "[gains]\ngamma = 2.0\nk = 2.0\n[start]\npose = [0.0, 0.0, 0.0]\n\
         [simulation]\nduration = 1.0\nmode = \"sampled\"\nstep = 0.1\n",
    );
    for i in 1..=MAX_WAYPOINTS + 1 {
        let _ = writeln!(
            text,
            "[[waypoints]]\npose = [{i}.0, 0.0, 0.0]\nvelocity = 0.5\naccuracy = 0.01"
        );
    }
    // The last entry has a pose only.
    let text = text
        .trim_end()
        .trim_end_matches("\nvelocity = 0.5\naccuracy = 0.01")
        .to_owned();
    assert!(text.len() < MAX_TEXT_BYTES);
    let dir = tempdir();
    let file = dir.path().join("many.toml");
    fs::write(&file, &text).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        error_line(&r).ends_with("waypoints: 100001 entries exceed the limit of 100000"),
        "{}",
        r.stderr
    );
    let long = format!("{}\n{}", shipped("point"), "#".repeat(MAX_TEXT_BYTES));
    fs::write(&file, long).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(
        error_line(&r).contains("more than the limit of 16777216 bytes"),
        "{}",
        r.stderr
    );
}

/// Checks proofs/cli.md §2: error lines give numbers in their shortest round-trip form (`1e100`,
/// not 101 digits), escape control characters, and count steps with a relative tolerance
/// (duration 0.2 s at step 1e-7 s is 2·10⁶ steps, the limit), F9 of issue 17.
#[test]
fn error_text_is_short_and_escaped() {
    let corridor = shipped("corridor");
    let fast = edit_waypoint(&corridor, 3, "velocity = 0.5", "velocity = -1e100");
    let (check, _, _dir) = check_and_simulate(&fast);
    let line = error_line(&check);
    assert!(line.contains("-1e100"), "{line}");
    assert!(!line.contains("00000000"), "{line}");
    let coarse = edit(&corridor, "step = 0.001", "step = 1e-300");
    let (check, _, _dir) = check_and_simulate(&coarse);
    assert!(!error_line(&check).contains("00000000"), "{}", check.stderr);
    // The step count 40 s / 1e-300 s in its shortest round-trip form.
    let count = format!("{:?} steps", 40.0_f64 / 1e-300);
    assert!(error_line(&check).contains(&count), "{}", check.stderr);
    let control = edit(
        &shipped("point"),
        "gamma = 1.35",
        "gamma = 1.35\n\"a\\u001bb\\u0000\" = 1",
    );
    let (check, _, _dir) = check_and_simulate(&control);
    let line = error_line(&check);
    assert!(!line.contains('\u{1b}') && !line.contains('\0'), "{line:?}");
    assert!(
        line.contains("gains.a\\u{1b}b\\u{0}: unknown field"),
        "{line:?}"
    );
    let point = shipped("point");
    let limit = edit(
        &edit(&point, "duration = 30.0", "duration = 0.2"),
        "step = 0.001",
        "step = 1e-7",
    );
    // Validation only: the run itself would record 2·10⁶ samples.
    assert!(Scenario::from_toml(&limit).is_ok());
    let over = edit(&limit, "step = 1e-7", "step = 0.99e-7");
    let e = Scenario::from_toml(&over).expect_err("above the limit");
    assert!(
        e.to_string()
            .starts_with("simulation.step: duration / step = "),
        "{e}"
    );
    // The relative tolerance STEP_COUNT_RTOL = 1e-9: 2·10⁶·(1 + 5e-10) steps pass, 2·10⁶·(1 + 2e-9)
    // do not.
    assert_eq!(sordalen::scenario::STEP_COUNT_RTOL, 1e-9);
    assert!(Scenario::from_toml(&edit(&limit, "step = 1e-7", "step = 9.9999999995e-8")).is_ok());
    assert!(Scenario::from_toml(&edit(&limit, "step = 1e-7", "step = 9.99999998e-8")).is_err());
}

// -------------------------------------------------------------------------------------------
// §9 Limits

/// The limits of scenarios/limited.toml: v_max [m/s], ω_max [rad/s], a_max [m/s²], α_max [rad/s²].
const LIMITED: [f64; 4] = [0.3, 0.5, 0.5, 2.0];

/// Checks proofs/cli.md §9: every value of a `[limits]` entry that is not a finite number > 0 is
/// rejected with exit 2 naming the entry (zero, negative, NaN, infinite, a string), an unknown
/// key is rejected naming it, and an acceleration limit in continuous mode is rejected naming
/// the limit.
#[test]
fn bad_limits_are_rejected_naming_the_field() {
    let limited = shipped("limited");
    for key in ["v_max", "omega_max", "accel_max", "alpha_max"] {
        let line = limited
            .lines()
            .find(|l| l.starts_with(&format!("{key} = ")))
            .expect("the key in limited.toml");
        let field = format!("limits.{key}");
        for (value, phrase) in [
            ("0.0", "out of range"),
            ("-0.3", "out of range"),
            ("nan", "not a finite number"),
            ("inf", "not a finite number"),
            ("\"fast\"", "expected a number"),
        ] {
            let text = edit(&limited, line, &format!("{key} = {value}"));
            assert_rejected(&format!("{field} = {value}"), &text, &field, phrase);
        }
    }
    assert_rejected(
        "limits.v_mx",
        &edit(&limited, "v_max = 0.3", "v_mx = 0.3"),
        "limits.v_mx",
        "unknown field",
    );
    assert_rejected(
        "limits = 1",
        &(String::from("limits = 1\n") + &shipped("corridor")),
        "limits",
        "expected a table",
    );
    let continuous = edit(
        &edit(&limited, "mode = \"sampled\"", "mode = \"continuous\""),
        "step = 0.02",
        "step = 0.001",
    );
    assert_rejected(
        "accel_max in continuous mode",
        &continuous,
        "limits.accel_max",
        "needs mode = \"sampled\"",
    );
    let alpha_only = edit(&continuous, "accel_max = 0.5  # m/s²\n", "");
    assert_rejected(
        "alpha_max in continuous mode",
        &alpha_only,
        "limits.alpha_max",
        "needs mode = \"sampled\"",
    );
    // Without the acceleration limits the continuous run is accepted.
    let velocity_only = edit(&alpha_only, "alpha_max = 2.0  # rad/s²\n", "");
    let dir = tempdir();
    let file = dir.path().join("velocity_only.toml");
    fs::write(&file, velocity_only).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
}

/// Checks proofs/cli.md §9: scenarios/limited.toml arrives, and every sample of trajectory.csv is
/// within its four limits: |v| ≤ v_max, |ω| ≤ ω_max, and each command within a_max·Δt and
/// α_max·Δt of the one before (evaluated in f64, as the limits clamp it); the summary reports the
/// limits, and the fraction of time a limit was active and the smallest s as the library's
/// samples give them.
#[test]
fn the_limited_scenario_arrives_within_its_four_limits() {
    let dir = tempdir();
    let out = dir.path().join("out");
    let r = sordalen([
        OsStr::new("simulate"),
        shipped_path("limited").as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    let [v_max, omega_max, a_max, alpha_max] = LIMITED;
    let trajectory = read(&out.join("trajectory.csv"));
    let rows: Vec<[f64; 3]> = trajectory
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            [parse_f64(f[0]), parse_f64(f[4]), parse_f64(f[5])]
        })
        .collect();
    assert!(rows.len() > 1000);
    // From rest: the command before the first sample is zero.
    let mut previous = [0.0, 0.0, 0.0];
    for &[t, v, omega] in &rows {
        assert!(
            v.abs() <= v_max && omega.abs() <= omega_max,
            "t = {t}: {v}, {omega}"
        );
        let dt = t - previous[0];
        let (rv, rw) = (a_max * dt, alpha_max * dt);
        assert!(
            v >= previous[1] - rv && v <= previous[1] + rv,
            "t = {t}: v = {v} from {}",
            previous[1]
        );
        assert!(
            omega >= previous[2] - rw && omega <= previous[2] + rw,
            "t = {t}: omega = {omega} from {}",
            previous[2]
        );
        previous = [t, v, omega];
    }
    // The limits bind: the speed reaches v_max on the legs and ω reaches ω_max.
    assert!(rows.iter().any(|r| r[1] == v_max));
    assert!(rows.iter().any(|r| r[2].abs() == omega_max));

    let summary = json(&read(&out.join("summary.json")));
    assert_eq!(summary["arrived"], serde_json::Value::Bool(true));
    assert!(summary["final_distance"].as_f64().expect("number") < ARRIVAL_TOL);
    assert!(summary["final_heading_error"].as_f64().expect("number") < ARRIVAL_TOL);
    let limits = &summary["limits"];
    for (key, value) in ["v_max", "omega_max", "accel_max", "alpha_max"]
        .iter()
        .zip(LIMITED)
    {
        assert_eq!(limits[key].as_f64(), Some(value), "{key}");
    }
    let outcome = Scenario::from_toml(&shipped("limited"))
        .expect("valid")
        .run()
        .expect("runs");
    let end = outcome.arrival_time.expect("arrives");
    let mut active = 0.0;
    for w in outcome.samples.windows(2) {
        if w[0].t < end && (w[0].scale < 1.0 || !w[0].curvature_kept) {
            active += w[1].t.min(end) - w[0].t;
        }
    }
    let fraction = summary["limited_fraction"].as_f64().expect("a number");
    assert_abs_diff_eq!(fraction, active / end, epsilon = 1e-12);
    assert!(fraction > 0.5 && fraction <= 1.0, "{fraction}");
    let min_scale = outcome
        .samples
        .iter()
        .filter(|s| s.t <= end)
        .map(|s| s.scale)
        .fold(1.0, f64::min);
    assert_eq!(summary["min_scale"].as_f64(), Some(min_scale));
    // The corridor has no [limits]: the three keys are null.
    let plain = tempdir();
    let r = sordalen([
        OsStr::new("simulate"),
        shipped_path("corridor").as_os_str(),
        OsStr::new("--out"),
        plain.path().as_os_str(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let summary = json(&read(&plain.path().join("summary.json")));
    for key in ["limits", "limited_fraction", "min_scale"] {
        assert!(summary[key].is_null(), "{key}: {}", summary[key]);
    }
}

/// Checks proofs/cli.md §9: `check` prints the bounds that hold with the limits: the hard limits
/// of limited.toml (the acceleration limits as a_max·h and α_max·h), and under each phase's bounds
/// the smaller of the law's bound and the limit, saying which one binds (velocity limits only:
/// v_max = 0.3 binds on leg 1 against 1.586 m/s, ω_max = 100 binds on the profile phases against
/// 163.4 rad/s, and the feedback bound 17.98 rad/s binds against it); nothing of it without limits.
#[test]
fn check_prints_the_bounds_with_the_limits() {
    let r = sordalen([OsStr::new("check"), shipped_path("limited").as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    for phrase in [
        "at every sample |v| <= v_max = 0.3 m/s, |omega| <= omega_max = 0.5 rad/s, \
         |dv| <= accel_max*h = 0.5*0.02 = 0.01 m/s, |d omega| <= alpha_max*h = 2.0*0.02 = 0.04 rad/s",
        "  limited:   |v| <= 0.3 m/s (v_max), |omega| <= 0.5 rad/s (omega_max); the law's bounds \
         hold where the curvature is kept",
    ] {
        assert!(r.stdout.contains(phrase), "{phrase:?} not in {}", r.stdout);
    }
    // Leg 1, four cubic legs with a profile and a feedback line, the terminal leg.
    assert_eq!(
        r.stdout.matches("  limited:   ").count(),
        10,
        "{}",
        r.stdout
    );

    let corridor = shipped("corridor");
    let text = corridor.clone() + "\n[limits]\nv_max = 0.3\nomega_max = 100.0\n";
    let dir = tempdir();
    let file = dir.path().join("velocity_limits.toml");
    fs::write(&file, text).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let c = (1.0 + PI * PI / 4.0).sqrt();
    let s = Scenario::from_toml(&corridor).expect("valid");
    let leg1 = 2.0 * c * s.start_arc_length().abs();
    let lines: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.starts_with("  limited:   "))
        .collect();
    assert_eq!(lines.len(), 10);
    let feedback = 2.0 * c * PI + 2.0 * PI;
    let profile = PI * 0.5 / 0.01 + 2.0 * PI;
    assert_eq!(
        lines[0],
        format!(
            "  limited:   |v| <= 0.3 m/s (v_max binds; the law's bound is {leg1:?} m/s), \
             |omega| <= {feedback:?} rad/s (the law's bound binds; omega_max = 100.0 rad/s)"
        )
    );
    assert_eq!(
        lines[1],
        format!(
            "  limited:   |v| <= 0.3 m/s (v_max binds; the law's bound is 0.5 m/s), \
             |omega| <= 100.0 rad/s (omega_max binds; the law's bound is {:?} rad/s)",
            numbers_after(&r.stdout, "|omega| < ")[0]
        )
    );
    assert_abs_diff_eq!(
        numbers_after(&r.stdout, "|omega| < ")[0],
        profile,
        epsilon = 1e-12
    );
    assert_eq!(
        lines[2],
        format!(
            "  limited:   |v| <= 0.3 m/s (v_max binds), |omega| <= {feedback:?} rad/s (the law's \
             bound binds; omega_max = 100.0 rad/s)"
        )
    );
    assert!(
        r.stdout
            .contains("limits (proofs/limits.md): at every sample |v| <= v_max = 0.3 m/s")
    );

    let r = sordalen([OsStr::new("check"), shipped_path("corridor").as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(!r.stdout.contains("limited:") && !r.stdout.contains("limits ("));
}

// -------------------------------------------------------------------------------------------
// §10 Routes

/// Checks proofs/cli.md §10: each shipped route scenario is planned at load into exactly the
/// waypoints of `route::Planner` called with the file's poses and settings, starts at q_0 when it
/// has no `[start]`, and `simulate` arrives at q_m; the Reeds–Shepp one has a cusp; path.svg
/// draws the planned curve (the route's segments), and for a waypoint scenario it is
/// `plot::path_svg`'s figure byte for byte.
#[test]
fn route_scenarios_are_planned_at_load_and_arrive() {
    use sordalen::route::{Planner, RoutePose};
    let gains = Gains::new(2.0, 2.0).expect("gains");
    for (name, planned) in [
        (
            "route_dubins",
            Planner::new(1.0, 0.5, gains).expect("planner").dubins(&[
                RoutePose::new(Pose::new(0.0, 0.0, 0.0)),
                RoutePose::new(Pose::new(4.0, 2.0, FRAC_PI_2)).with_speed(0.3),
                RoutePose::new(Pose::new(1.0, 4.0, PI)),
                RoutePose::new(Pose::new(-2.0, 1.0, -FRAC_PI_2)),
            ]),
        ),
        (
            "route_reeds_shepp",
            Planner::new(1.0, 0.4, gains)
                .expect("planner")
                .reeds_shepp(&[Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 1.0, 0.0)]),
        ),
    ] {
        let planned = planned.expect("the route plans");
        let scenario = Scenario::from_toml(&shipped(name)).expect("valid");
        let route = scenario.route().expect("a route scenario");
        assert_eq!(route, &planned, "{name}");
        assert_eq!(scenario.waypoints(), planned.waypoints(), "{name}");
        assert_eq!(scenario.goal(), planned.goal(), "{name}");
        assert_eq!(scenario.start(), planned.waypoints()[0].pose, "{name}");
        if name == "route_reeds_shepp" {
            assert!(route.cusps() >= 1, "{name}: no cusp");
        }
        let curve = scenario.planned_curve();
        let end = route.segments().last().expect("segments").end();
        let last = curve.last().expect("a curve");
        assert!(
            (last.x - end.x).abs() < 1e-12 && (last.y - end.y).abs() < 1e-12,
            "{name}: the curve ends at {last:?}, not at the last segment's end {end:?}"
        );

        let dir = tempdir();
        let out = dir.path().join("out");
        let r = sordalen([
            OsStr::new("simulate"),
            shipped_path(name).as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let summary = json(&read(&out.join("summary.json")));
        assert_eq!(summary["arrived"], true, "{name}");
        assert!(
            summary["final_distance"].as_f64().expect("a number") <= ARRIVAL_TOL,
            "{name}"
        );
        let outcome = scenario.run().expect("runs");
        let runs = [sordalen::plot::Run {
            label: &format!("{name}.toml"),
            outcome: &outcome,
        }];
        let title = format!("{name}.toml: path");
        let with_curve =
            sordalen::plot::path_svg_with_curve(&title, &scenario.poses(), &curve, &runs)
                .expect("draws");
        assert_eq!(read(&out.join("path.svg")), with_curve, "{name}");
        assert!(with_curve.contains("planned curve"), "{name}");
        let without = sordalen::plot::path_svg(&title, &scenario.poses(), &runs).expect("draws");
        assert_ne!(with_curve, without, "{name}: the curve is not drawn");
    }
    let corridor = Scenario::from_toml(&shipped("corridor")).expect("valid");
    assert!(corridor.route().is_none() && corridor.planned_curve().is_empty());
    let outcome = corridor.run().expect("runs");
    let runs = [sordalen::plot::Run {
        label: "corridor.toml",
        outcome: &outcome,
    }];
    assert_eq!(
        sordalen::plot::path_svg_with_curve("t", &corridor.poses(), &[], &runs).expect("draws"),
        sordalen::plot::path_svg("t", &corridor.poses(), &runs).expect("draws")
    );
}

/// Checks proofs/cli.md §10: bad route input (a pose, a speed, a planner setting, a missing or
/// unknown field, waypoints and a route together, a route that does not move) is rejected by
/// `simulate` and `check` with exit 2 and one line naming the route pose (counted from 0) or the
/// planner field, and nothing is written.
#[test]
fn bad_route_input_is_rejected_naming_the_pose_or_setting() {
    let dubins = shipped("route_dubins");
    let rs = shipped("route_reeds_shepp");
    let q2 = "pose = [1.0, 4.0, 3.141592653589793]";
    let cases: Vec<(&str, String, &str, &str)> = vec![
        (
            "a max_angle that would cut the route into too many legs",
            edit(&dubins, "[planner]", "[planner]\nmax_angle = 1e-300"),
            "planner.max_angle",
            "more than 1000000 legs",
        ),
        (
            "a NaN coordinate",
            edit(&dubins, q2, "pose = [nan, 4.0, 3.141592653589793]"),
            "route[2].pose.x",
            "not a finite number",
        ),
        (
            "a pose of two numbers",
            edit(&dubins, q2, "pose = [1.0, 4.0]"),
            "route[2].pose",
            "expected an array of three numbers",
        ),
        (
            "a negative speed",
            edit(&dubins, "velocity = 0.3", "velocity = -0.3"),
            "route[1].velocity",
            "speed must be finite and >= 0",
        ),
        (
            "a speed at the start",
            edit(
                &dubins,
                "pose = [0.0, 0.0, 0.0]",
                "pose = [0.0, 0.0, 0.0]\nvelocity = 0.2",
            ),
            "route[0].velocity",
            "at rest at the first and the last pose",
        ),
        (
            "a speed at the goal",
            edit(
                &dubins,
                "pose = [-2.0, 1.0, -1.5707963267948966]",
                "pose = [-2.0, 1.0, -1.5707963267948966]\nvelocity = 0.2",
            ),
            "route[3].velocity",
            "at rest at the first and the last pose",
        ),
        (
            "an unknown route field",
            edit(&dubins, "velocity = 0.3", "speed = 0.3"),
            "route[1].speed",
            "unknown field",
        ),
        (
            "a zero radius",
            edit(&dubins, "radius = 1.0", "radius = 0.0"),
            "planner.radius",
            "out of range",
        ),
        (
            "a negative cruise speed",
            edit(&rs, "cruise = 0.4", "cruise = -0.4"),
            "planner.cruise",
            "out of range",
        ),
        (
            "a leg angle of π or more",
            edit(&rs, "cruise = 0.4", "cruise = 0.4\nmax_angle = 3.2"),
            "planner.max_angle",
            "in (0, pi)",
        ),
        (
            "a zero accuracy",
            edit(&rs, "cruise = 0.4", "cruise = 0.4\naccuracy = 0.0"),
            "planner.accuracy",
            "out of range",
        ),
        (
            "an unknown kind",
            edit(&dubins, "kind = \"dubins\"", "kind = \"rrt\""),
            "planner.kind",
            "is not one of \"dubins\", \"reeds_shepp\"",
        ),
        (
            "no radius",
            edit(&dubins, "radius = 1.0\n", ""),
            "planner.radius",
            "missing",
        ),
        (
            "an unknown planner field",
            edit(&dubins, "radius = 1.0", "rmin = 1.0"),
            "planner.rmin",
            "unknown field",
        ),
        (
            "no planner",
            edit(
                &dubins,
                "[planner]\nkind = \"dubins\"\nradius = 1.0\ncruise = 0.5\n",
                "",
            ),
            "planner",
            "missing",
        ),
        (
            "waypoints and a route",
            dubins.clone() + "\n[[waypoints]]\npose = [0.0, 0.0, 0.0]\n",
            "waypoints",
            "not both",
        ),
        (
            "a planner without a route",
            shipped("corridor") + "\n[planner]\nkind = \"dubins\"\nradius = 1.0\ncruise = 0.5\n",
            "planner",
            "needs [[route]] poses",
        ),
        (
            "one route pose",
            edit(
                &rs,
                "[[route]] # q_1, the goal\npose = [0.0, 1.0, 0.0]\n",
                "",
            ),
            "route",
            "at least two poses",
        ),
        (
            "a route that does not move",
            edit(&rs, "pose = [0.0, 1.0, 0.0]", "pose = [0.0, 0.0, 0.0]"),
            "route",
            "does not move",
        ),
    ];
    for (case, text, field, phrase) in cases {
        assert_rejected(case, &text, field, phrase);
    }
}

/// Checks proofs/cli.md §10: `plan` writes, for each shipped route scenario (and one with
/// `[limits]`), a `[[waypoints]]` scenario that loads with the same waypoints, goal, start,
/// gains, configuration, settings and limits, bit for bit, and that `simulate` runs to the same
/// trajectory.csv byte for byte; without `--out` it prints the same text; on a scenario without a
/// route it exits 2 naming `route` and writes nothing.
#[test]
fn plan_writes_a_waypoints_scenario_that_runs_as_the_route() {
    let limited = shipped("route_reeds_shepp") + "\n[limits]\nv_max = 0.3\nomega_max = 1.0\n";
    for (name, text) in [
        ("route_dubins", shipped("route_dubins")),
        ("route_reeds_shepp", shipped("route_reeds_shepp")),
        ("limited route", limited),
    ] {
        let dir = tempdir();
        let route_file = dir.path().join("route.toml");
        fs::write(&route_file, &text).expect("write scenario");
        let planned_file = dir.path().join("planned.toml");
        let r = sordalen([
            OsStr::new("plan"),
            route_file.as_os_str(),
            OsStr::new("--out"),
            planned_file.as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let planned_text = read(&planned_file);
        let stdout = sordalen([OsStr::new("plan"), route_file.as_os_str()]);
        assert_eq!(stdout.code, Some(0), "{name}: {}", stdout.stderr);
        assert_eq!(stdout.stdout, planned_text, "{name}");
        assert!(!planned_text.contains("[[route]]") && !planned_text.contains("[planner]"));

        let route = Scenario::from_toml(&text).expect("valid");
        let planned = Scenario::from_toml(&planned_text).expect("the planned scenario loads");
        assert!(planned.route().is_none(), "{name}");
        assert_eq!(planned.waypoints(), route.waypoints(), "{name}");
        assert_eq!(planned.goal(), route.goal(), "{name}");
        assert_eq!(planned.start(), route.start(), "{name}");
        assert_eq!(planned.gains(), route.gains(), "{name}");
        assert_eq!(planned.config(), route.config(), "{name}");
        assert_eq!(planned.settings(), route.settings(), "{name}");
        assert_eq!(planned.limits(), route.limits(), "{name}");

        if name != "limited route" {
            let mut trajectories = Vec::new();
            for file in [&route_file, &planned_file] {
                let out = dir.path().join("out");
                let r = sordalen([
                    OsStr::new("simulate"),
                    file.as_os_str(),
                    OsStr::new("--out"),
                    out.as_os_str(),
                ]);
                assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
                trajectories.push(read(&out.join("trajectory.csv")));
            }
            assert!(
                trajectories[0] == trajectories[1],
                "{name}: the runs differ"
            );
        }
    }
    let dir = tempdir();
    let out = dir.path().join("planned.toml");
    let r = sordalen([
        OsStr::new("plan"),
        shipped_path("corridor").as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(error_line(&r).contains("route: "), "{}", r.stderr);
    assert!(
        entries(dir.path()).is_empty(),
        "plan wrote {:?}",
        entries(dir.path())
    );
}

/// Checks proofs/route.md §11: `plan` says which route poses the planner merged: a Dubins route
/// whose q_2 is 3e-4 m ahead of q_1 on its line (below the resolution length at 1 kHz) prints
/// one comment line naming `route[2]`, the waypoint that stands for it and its distance, the
/// same line in the `--out` summary, and the planned and the route scenario pass `check` at the
/// continuous 1 ms step; the shipped route scenarios print no such line; `rate = 0` is refused
/// naming `planner.rate`.
#[test]
fn plan_lists_the_route_poses_it_merged() {
    let text = edit(
        &shipped("route_dubins"),
        "[[route]] # q_2\npose = [1.0, 4.0, 3.141592653589793]",
        "[[route]]\npose = [4.0, 2.0003, 1.5707963267948966]\n\n[[route]] # q_2\npose = [1.0, 4.0, 3.141592653589793]",
    );
    let dir = tempdir();
    let file = dir.path().join("near.toml");
    fs::write(&file, &text).expect("write scenario");
    let r = sordalen([OsStr::new("plan"), file.as_os_str()]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lines: Vec<&str> = r
        .stdout
        .lines()
        .filter(|l| l.contains("is merged into"))
        .collect();
    assert_eq!(lines.len(), 1, "{}", r.stdout);
    let route = Scenario::from_toml(&text)
        .expect("valid")
        .route()
        .cloned()
        .expect("a route");
    let g = route.merges()[0];
    assert_eq!((g.index, g.skipped), (2, true));
    assert!(
        lines[0].starts_with(&format!("# route[2] is merged into p_{}: ", g.waypoint)),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains(&format!("{:.3e} m", g.distance)),
        "{}",
        lines[0]
    );
    assert!((g.distance - 3e-4).abs() < 1e-12, "{g:?}");
    let planned = dir.path().join("planned.toml");
    let out = sordalen([
        OsStr::new("plan"),
        file.as_os_str(),
        OsStr::new("--out"),
        planned.as_os_str(),
    ]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    assert!(out.stdout.contains(lines[0]), "{}", out.stdout);
    for f in [&file, &planned] {
        let c = sordalen([OsStr::new("check"), f.as_os_str()]);
        assert_eq!(c.code, Some(0), "{}: {}", f.display(), c.stderr);
    }
    for name in ["route_dubins", "route_reeds_shepp"] {
        let r = sordalen([OsStr::new("plan"), shipped_path(name).as_os_str()]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        assert!(!r.stdout.contains("is merged into"), "{name}");
    }
    // The rate is a planner setting, named as one.
    let bad = dir.path().join("bad.toml");
    fs::write(&bad, edit(&text, "[planner]\n", "[planner]\nrate = 0.0\n")).expect("write");
    let r = sordalen([OsStr::new("plan"), bad.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    assert!(error_line(&r).contains("planner.rate"), "{}", r.stderr);
}

/// Checks proofs/cli.md §1: `gains.speed_scale` is `"path"`, `"off"` or a speed > 0
/// (`SpeedScale::Path`, `Off`, `Fixed`; absent: `"path"`); any other value is rejected naming
/// `gains.speed_scale` (0, a negative speed, NaN, an infinity, another string, a boolean), by
/// `check` and `simulate` alike; and `plan` writes the key unless it is the default (§10's
/// round trip), so that its scenario loads with the same configuration, bit for bit, for each
/// of the three forms.
#[test]
fn the_speed_scale_key_is_checked_and_planned() {
    use sordalen::sequencer::SpeedScale;
    let corridor = shipped("corridor");
    let with = |value: &str| {
        edit(
            &corridor,
            "k = 2.0",
            &format!("k = 2.0\nspeed_scale = {value}"),
        )
    };
    for (value, phrase) in [
        ("0.0", "out of range"),
        ("-0.5", "out of range"),
        ("nan", "not a finite number"),
        ("inf", "not a finite number"),
        ("\"fast\"", "is not one of"),
        ("true", "expected"),
    ] {
        assert_rejected(value, &with(value), "gains.speed_scale", phrase);
    }
    let config = |text: &str| Scenario::from_toml(text).expect("valid").config();
    assert_eq!(config(&corridor).speed_scale, SpeedScale::Path);
    for (value, scale) in [
        ("\"path\"", SpeedScale::Path),
        ("\"off\"", SpeedScale::Off),
        ("0.25", SpeedScale::Fixed(0.25)),
        ("1", SpeedScale::Fixed(1.0)),
    ] {
        assert_eq!(config(&with(value)).speed_scale, scale, "{value}");
    }
    let route = shipped("route_dubins");
    for value in [None, Some("\"off\""), Some("0.25")] {
        let text = match value {
            None => route.clone(),
            Some(v) => edit(
                &route,
                "[gains]\n",
                &format!("[gains]\nspeed_scale = {v}\n"),
            ),
        };
        let dir = tempdir();
        let file = dir.path().join("route.toml");
        fs::write(&file, &text).expect("write scenario");
        let r = sordalen([OsStr::new("plan"), file.as_os_str()]);
        assert_eq!(r.code, Some(0), "{value:?}: {}", r.stderr);
        // The default is left out, so that a file without the key plans as before.
        let lines = r.stdout.matches("speed_scale = ").count();
        assert_eq!(
            lines,
            usize::from(value.is_some()),
            "{value:?}: {}",
            r.stdout
        );
        if let Some(v) = value {
            let line = format!("speed_scale = {v}\n");
            assert_eq!(
                r.stdout.matches(&line).count(),
                1,
                "{value:?}: {}",
                r.stdout
            );
        }
        let planned = Scenario::from_toml(&r.stdout).expect("the planned scenario loads");
        assert_eq!(planned.config(), config(&text), "{value:?}");
    }
}

/// Checks proofs/cli.md §1: a route setting outside the planner's ranges (proofs/route.md §9) is
/// rejected naming the table it is written in: γ under `gains`, the acceleration limits under
/// `limits`, the planner's own settings under `planner`.
#[test]
fn route_settings_out_of_the_planners_ranges_name_their_table() {
    let dubins = fs::read_to_string(Path::new(ROOT).join("scenarios/route_dubins.toml"))
        .expect("shipped scenario");
    let sampled = edit(&dubins, "mode = \"continuous\"", "mode = \"sampled\"");
    let cases = [
        (edit(&dubins, "gamma = 2.0", "gamma = 20.0"), "gains.gamma"),
        (
            edit(&dubins, "cruise = 0.5", "cruise = 0.001"),
            "planner.cruise",
        ),
        (
            edit(
                &sampled,
                "[simulation]",
                "[limits]\naccel_max = 0.001\n\n[simulation]",
            ),
            "limits.accel_max",
        ),
        (
            edit(
                &sampled,
                "[simulation]",
                "[limits]\nalpha_max = 0.001\n\n[simulation]",
            ),
            "limits.alpha_max",
        ),
    ];
    for (text, field) in cases {
        assert_rejected(field, &text, field, "out of range");
    }
}
