//! Dense paths in scenario files (proofs/cli.md §11): pose files in CSV and nav_msgs/Path JSON,
//! their errors, the `[dense]` and `[planner] kind = "fit"` tables, `plan`, `check`, `simulate`
//! and `robustness` on dense scenarios, and the two shipped ones.

// What the command line's tests share (cli/tests/common).
mod common;
use common::{ROOT, entries, error_line, read, shipped_path, sordalen, tempdir};

// The shared parts of the library's tests (tests/common) that these tests use.
#[path = "../../tests/common/strategies.rs"]
mod strategies;

// The generator of the shipped pose files, compiled here to compare its output with them.
#[allow(dead_code)]
#[path = "../../examples/dense_paths.rs"]
mod dense_paths;

use std::ffi::OsStr;
use std::fs;
use std::path::Path;

use core::f64::consts::PI;
use proptest::prelude::*;
use sordalen::scenario::{QUATERNION_NORM_TOL, Scenario, yaw};
use sordalen::wrap_angle;
use strategies::{any_finite, log_uniform};

/// The largest |yaw(s·q(θ)) − θ| \[rad\] for the quaternion q(θ) = (0, 0, sin θ/2, cos θ/2) of a
/// heading θ scaled by s within [`QUATERNION_NORM_TOL`] of 1: atan2 of (s²·sin θ, s²·cos θ), each
/// rounded a few times, is θ to a few ulps of π.
const YAW_TOL: f64 = 4.0 * f64::EPSILON * PI;

/// A dense scenario's text without its `[dense]` table: a fit planner, sampled at 50 Hz.
const BASE: &str = "[gains]\ngamma = 2.0\nk = 2.0\n\n\
                    [planner]\nkind = \"fit\"\nradius = 0.3\ncruise = 0.3\naccuracy = 0.02\n\n\
                    [simulation]\nduration = 60.0\nmode = \"sampled\"\nstep = 0.02\n";

/// `BASE` with the `[dense]` table of the pose file `file`.
fn dense_scenario(file: &str) -> String {
    format!("{BASE}\n[dense]\nfile = \"{file}\"\n")
}

/// A straight line of poses every 5 cm along x, as CSV `x,y`.
fn line_csv(n: usize) -> String {
    let mut csv = String::from("x,y\n");
    for i in 0..n {
        csv.push_str(&format!("{:?},0.0\n", 0.05 * i as f64));
    }
    csv
}

/// Writes the scenario `text` and the pose files `files` (name, contents) into a new directory,
/// runs `check` and `simulate` on it, and asserts that both exit 2 with one line `error: …` that
/// contains `expected`, print nothing on stdout and write no output.
fn assert_rejected(case: &str, text: &str, files: &[(&str, &str)], expected: &str) {
    let dir = tempdir();
    let scenario = dir.path().join("scenario.toml");
    fs::write(&scenario, text).expect("write scenario");
    for (name, contents) in files {
        fs::write(dir.path().join(name), contents).expect("write pose file");
    }
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("output directory");
    for args in [
        vec![OsStr::new("check"), scenario.as_os_str()],
        vec![
            OsStr::new("simulate"),
            scenario.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ] {
        let r = sordalen(&args);
        assert_eq!(r.code, Some(2), "{case}: {args:?}: {}", r.stderr);
        let line = error_line(&r);
        assert!(
            line.contains(expected),
            "{case}: {line:?} does not contain {expected:?}"
        );
        assert!(r.stdout.is_empty(), "{case}: stdout {:?}", r.stdout);
        assert!(
            entries(&out).is_empty(),
            "{case}: wrote {:?}",
            entries(&out)
        );
    }
}

/// One nav_msgs/PoseStamped entry in JSON with the position (x, y) and the quaternion `q`.
fn stamped(x: &str, y: &str, q: &str) -> String {
    format!(
        "{{\"header\": {{\"frame_id\": \"map\"}}, \"pose\": {{\"position\": {{\"x\": {x}, \"y\": {y}, \"z\": 0.0}}, \"orientation\": {q}}}}}"
    )
}

/// The identity quaternion in JSON.
const IDENTITY: &str = "{\"x\": 0.0, \"y\": 0.0, \"z\": 0.0, \"w\": 1.0}";

/// Checks proofs/cli.md §11: a bad pose file is rejected by `check` and `simulate` with exit 2 and
/// one line naming `dense.file`, the file, and the line and field (CSV) or the entry
/// `poses[i]` and field (JSON); nothing is written.
#[test]
fn bad_pose_files_are_rejected_naming_the_line_or_entry_and_the_field() {
    let csv = dense_scenario("poses.csv");
    let csv_cases: [(&str, &str, &str); 9] = [
        (
            "not a number",
            "x,y\n0,0\n1,abc\n",
            "dense.file: poses.csv, line 3, y: \"abc\" is not a number",
        ),
        (
            "too many fields",
            "0,0\n1,2,3,4\n",
            "dense.file: poses.csv, line 2: expected 2 fields (x,y), found 4",
        ),
        (
            "fewer fields than the header",
            "# a comment\nx,y,theta\n0,0,0\n1,0\n",
            "dense.file: poses.csv, line 4: expected 3 fields (x,y,theta), found 2",
        ),
        (
            "one field",
            "0\n",
            "dense.file: poses.csv, line 1: expected 2 or 3 fields (x,y or x,y,theta), found 1",
        ),
        (
            "NaN",
            "0,0,0\n1,nan,0\n",
            "dense.file: poses.csv, line 2, y: NaN is not a finite number",
        ),
        (
            "an infinite heading",
            "0,0,0 # the start\n1,0,inf\n",
            "dense.file: poses.csv, line 2, theta: inf is not a finite number",
        ),
        (
            "a coordinate beyond 1e12 m",
            "0,0\n\n2e12,0\n",
            "dense.file: poses.csv, line 3, x: 2000000000000.0 is out of range (|value| <= 1e12 m)",
        ),
        (
            "no poses",
            "\u{feff}# nothing\n\nX,Y,Yaw\n",
            "dense.file: poses.csv: no poses",
        ),
        (
            "a header after a pose",
            "0,0\nx,y\n",
            "line 2, x: \"x\" is not a number",
        ),
    ];
    for (case, contents, expected) in csv_cases {
        assert_rejected(case, &csv, &[("poses.csv", contents)], expected);
    }
    assert_rejected(
        "a missing file",
        &dense_scenario("missing.csv"),
        &[],
        "dense.file: missing.csv: cannot read ",
    );
    // A right-angle corner with r_min = 1 m cannot be fitted within 1 cm: the error names the
    // input pose and its line (the header is line 1, so pose i is on line i + 2).
    let mut corner = line_csv(41);
    for i in 1..=40 {
        corner.push_str(&format!("2.0,{:?}\n", 0.05 * f64::from(i)));
    }
    let sharp = dense_scenario("poses.csv").replace("radius = 0.3", "radius = 1.0");
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    fs::write(&file, &sharp).expect("write");
    fs::write(dir.path().join("poses.csv"), &corner).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    let line = error_line(&r);
    let at = line
        .split_once("dense.file: poses.csv, line ")
        .map(|(_, rest)| rest)
        .unwrap_or_else(|| panic!("{line}"));
    let (file_line, rest) = at.split_once(" (input pose ").expect("the input pose");
    let index = rest.split_once(')').expect("closed").0;
    let (file_line, index): (usize, usize) = (
        file_line.parse().expect("a line"),
        index.parse().expect("an index"),
    );
    assert_eq!(file_line, index + 2, "{line}");
    assert!((1..81).contains(&index), "{line}");
    let json = dense_scenario("poses.json");
    let zero = "{\"x\": 0.0, \"y\": 0.0, \"z\": 0.0, \"w\": 0.0}";
    let long = "{\"x\": 0.0, \"y\": 0.0, \"z\": 0.0, \"w\": 1.5}";
    let no_w = "{\"x\": 0.0, \"y\": 0.0, \"z\": 0.0}";
    let path = |entries: &[String]| format!("{{\"poses\": [{}]}}", entries.join(", "));
    let good = stamped("0.0", "0.0", IDENTITY);
    let json_cases: [(&str, String, &str); 10] = [
        (
            "not JSON",
            "{\"poses\": [".to_owned(),
            "dense.file: poses.json, line 1, column 11: not JSON",
        ),
        (
            "not an object",
            "[1, 2]".to_owned(),
            "dense.file: poses.json, the top level: expected an object with an array \"poses\"",
        ),
        (
            "no poses key",
            "{\"header\": {}}".to_owned(),
            "dense.file: poses.json, poses: missing (required)",
        ),
        (
            "poses not an array",
            "{\"poses\": 3}".to_owned(),
            "dense.file: poses.json, poses: expected an array, found a number",
        ),
        (
            "no poses",
            "{\"poses\": []}".to_owned(),
            "dense.file: poses.json: no poses",
        ),
        (
            "no position",
            path(&[good.clone(), "{\"pose\": {\"orientation\": {}}}".to_owned()]),
            "dense.file: poses.json, poses[1].pose.position: missing (required)",
        ),
        (
            "a string coordinate",
            path(&[stamped("\"0\"", "0.0", IDENTITY)]),
            "dense.file: poses.json, poses[0].pose.position.x: expected a number, found a string",
        ),
        (
            "a zero quaternion",
            path(&[good.clone(), stamped("0.05", "0.0", zero)]),
            "dense.file: poses.json, poses[1].pose.orientation: the quaternion (x, y, z, w) = (0.0, 0.0, 0.0, 0.0) has norm 0.0, not 1",
        ),
        (
            "a quaternion of norm 1.5",
            path(&[good.clone(), stamped("0.05", "0.0", long)]),
            "poses[1].pose.orientation: the quaternion (x, y, z, w) = (0.0, 0.0, 0.0, 1.5) has norm 1.5, not 1",
        ),
        (
            "a quaternion without w",
            path(&[stamped("0.0", "0.0", no_w)]),
            "dense.file: poses.json, poses[0].pose.orientation.w: missing (required)",
        ),
    ];
    for (case, contents, expected) in &json_cases {
        assert_rejected(case, &json, &[("poses.json", contents)], expected);
    }
}

/// Checks proofs/cli.md §11: the `[dense]` table and the fit planner's settings are checked as
/// every table is, each rejection (exit 2, nothing written) naming its field: the tolerances'
/// ranges, the format, `planner.lateral_accel`, unknown and mistyped keys, and the combinations
/// (`[dense]` with `[[waypoints]]` or `[[route]]`, without `[planner]`, with a planner of another
/// kind, and `kind = "fit"` without `[dense]`); `lateral_accel` of a Dubins planner too.
#[test]
fn bad_dense_settings_are_rejected_naming_the_field() {
    let line = line_csv(41);
    let files = [("poses.csv", line.as_str())];
    let with = |extra: &str| format!("{}{extra}", dense_scenario("poses.csv"));
    let cases: [(&str, String, &str); 14] = [
        (
            "tolerance 0",
            with("tolerance = 0.0\n"),
            "dense.tolerance: 0.0 is out of range (> 0)",
        ),
        (
            "tolerance NaN",
            with("tolerance = nan\n"),
            "dense.tolerance: NaN is not a finite number",
        ),
        (
            "heading tolerance pi/2",
            with("heading_tolerance = 1.5707963267948966\n"),
            "dense.heading_tolerance: 1.5707963267948966 is out of range (in (0, pi/2))",
        ),
        (
            "an unknown format",
            with("format = \"xml\"\n"),
            "dense.format: \"xml\" is not one of \"csv\", \"json\"",
        ),
        (
            "an unknown key",
            with("spacing = 0.05\n"),
            "dense.spacing: unknown field (expected one of: file, format, tolerance, heading_tolerance)",
        ),
        (
            "a file that is not a string",
            format!("{BASE}\n[dense]\nfile = 3\n"),
            "dense.file: expected a string, found an integer",
        ),
        (
            "no file",
            format!("{BASE}\n[dense]\ntolerance = 0.01\n"),
            "dense.file: missing (required)",
        ),
        (
            "an extension that is neither csv nor json",
            dense_scenario("poses.txt"),
            "dense.format (the file name ends neither in .csv nor in .json): missing (required)",
        ),
        (
            "a negative lateral acceleration",
            dense_scenario("poses.csv").replace("accuracy = 0.02", "lateral_accel = -1.0"),
            "planner.lateral_accel: planner setting a_lat = -1 is out of range (> 0)",
        ),
        (
            "a Dubins planner",
            dense_scenario("poses.csv").replace("\"fit\"", "\"dubins\""),
            "planner.kind: a [dense] path is fitted: kind = \"fit\"",
        ),
        (
            "waypoints too",
            with("\n[[waypoints]]\npose = [0.0, 0.0, 0.0]\n"),
            "waypoints: give either [[waypoints]] or a [dense] path with a [planner], not both",
        ),
        (
            "a route too",
            with("\n[[route]]\npose = [0.0, 0.0, 0.0]\n"),
            "dense: give either [[route]] poses or a [dense] path, not both",
        ),
        (
            "no planner",
            "[gains]\ngamma = 2.0\nk = 2.0\n\n[dense]\nfile = \"poses.csv\"\n\n\
             [simulation]\nduration = 60.0\nmode = \"sampled\"\nstep = 0.02\n"
                .to_owned(),
            "planner: missing (required)",
        ),
        (
            "a fit planner without [dense]",
            format!("{BASE}\n[start]\npose = [0.0, 0.0, 0.0]\n"),
            "dense: missing (required)",
        ),
    ];
    for (case, text, expected) in &cases {
        assert_rejected(case, text, &files, expected);
    }
    // `lateral_accel` is a planner setting of every kind.
    let dubins = read(&shipped_path("route_dubins"))
        .replace("[planner]\n", "[planner]\nlateral_accel = 0.0\n");
    assert_rejected(
        "a Dubins planner with a zero lateral acceleration",
        &dubins,
        &[],
        "planner.lateral_accel: planner setting a_lat = 0 is out of range (> 0)",
    );
}

/// Checks proofs/cli.md §11: a scenario read as text alone (`Scenario::from_toml`) has no
/// directory, so a relative pose file is refused naming `dense.file`; `Scenario::from_toml_in`
/// and `Scenario::from_file` read it relative to the directory given or the file's own.
#[test]
fn pose_files_are_read_relative_to_the_scenario_file() {
    let dir = tempdir();
    let sub = dir.path().join("sub");
    fs::create_dir(&sub).expect("a directory");
    fs::write(sub.join("poses.csv"), "0,0\n1,0,nan\n").expect("write");
    let text = dense_scenario("poses.csv");
    let file = sub.join("scenario.toml");
    fs::write(&file, &text).expect("write");
    let e = Scenario::from_toml(&text)
        .expect_err("no directory")
        .to_string();
    assert!(
        e.starts_with(
            "dense.file: poses.csv: a relative path is read from the scenario file's directory"
        ),
        "{e}"
    );
    // The file is found (and its line 2 read) from the directory, and from the file's own.
    for e in [
        Scenario::from_toml_in(&text, &sub).expect_err("a bad line"),
        Scenario::from_file(&file).expect_err("a bad line"),
    ] {
        assert!(
            e.to_string()
                .starts_with("dense.file: poses.csv, line 2: expected 2 fields"),
            "{e}"
        );
    }
    let e = Scenario::from_file(&dir.path().join("none.toml")).expect_err("absent");
    assert!(e.to_string().starts_with("cannot read scenario "), "{e}");
}

proptest! {
    /// Checks proofs/cli.md §11: the yaw of the quaternion (0, 0, sin θ/2, cos θ/2) of a heading
    /// θ, scaled by any s within 0.99·`QUATERNION_NORM_TOL` of 1, is θ within `YAW_TOL`; scaled
    /// 1.01·`QUATERNION_NORM_TOL` or more from 1 (or zero) it is refused.
    #[test]
    fn the_yaw_of_a_heading_quaternion_is_the_heading(
        theta in -PI..=PI,
        s in (1.0 - 0.99 * QUATERNION_NORM_TOL)..=(1.0 + 0.99 * QUATERNION_NORM_TOL),
        far in (QUATERNION_NORM_TOL * 1.01)..1.0,
    ) {
        let (sin, cos) = (0.5 * theta).sin_cos();
        let got = yaw([0.0, 0.0, s * sin, s * cos]).expect("near unit");
        prop_assert!(wrap_angle(got - theta).abs() <= YAW_TOL, "yaw {got} of {theta}");
        for scale in [0.0, 1.0 - far, 1.0 + far] {
            prop_assert!(yaw([0.0, 0.0, scale * sin, scale * cos]).is_err(), "scale {scale}");
        }
    }
}

/// The two shipped dense scenarios, with their pose files and the cusps of their fits.
const SHIPPED_DENSE: [(&str, &str, usize); 2] = [
    ("dense_room", "dense/room.csv", 0),
    ("dense_parking", "dense/parking.json", 2),
];

/// The sampling period of the shipped dense scenarios \[s\]: 50 Hz, a robot's control rate.
const SHIPPED_PERIOD: f64 = 0.02;

/// Checks proofs/cli.md §11: `plan` writes the `[[waypoints]]` form of each shipped dense
/// scenario, with the fit's report as comment lines; it loads with the same waypoints, goal,
/// start, gains, configuration, settings and limits bit for bit, and `simulate` writes the same
/// trajectory.csv for it as for the dense scenario, byte for byte.
#[test]
fn plan_writes_a_dense_scenario_that_runs_as_the_fit() {
    for (name, file, _) in SHIPPED_DENSE {
        let dense = Scenario::from_file(&shipped_path(name)).expect("valid");
        let r = sordalen([OsStr::new("plan"), shipped_path(name).as_os_str()]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let text = r.stdout;
        assert!(
            text.contains(&format!("# fit of {file}: ")) && !text.contains("[dense]"),
            "{name}: {text}"
        );
        let planned = Scenario::from_toml(&text).expect("the planned scenario loads");
        assert!(
            planned.route().is_none() && planned.dense().is_none(),
            "{name}"
        );
        assert_eq!(planned.waypoints(), dense.waypoints(), "{name}");
        assert_eq!(planned.goal(), dense.goal(), "{name}");
        assert_eq!(planned.start(), dense.start(), "{name}");
        assert_eq!(planned.gains(), dense.gains(), "{name}");
        assert_eq!(planned.config(), dense.config(), "{name}");
        assert_eq!(planned.settings(), dense.settings(), "{name}");
        assert_eq!(planned.limits(), dense.limits(), "{name}");
        let dir = tempdir();
        let planned_file = dir.path().join("planned.toml");
        fs::write(&planned_file, &text).expect("write");
        let mut trajectories = Vec::new();
        for (k, scenario) in [shipped_path(name), planned_file].iter().enumerate() {
            let out = dir.path().join(format!("out{k}"));
            let r = sordalen([
                OsStr::new("simulate"),
                scenario.as_os_str(),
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

/// Checks proofs/cli.md §11: `check` on each shipped dense scenario exits 0 and prints the fit's
/// report as the library has it (`Scenario::dense`): the input poses, the pieces, the waypoints,
/// the max deviation and the tolerance, the cusps and the duplicates with the line or entry of
/// each, the derived headings; a heading-mismatch warning only where a fitted piece shorter than
/// the resolution length was merged into the leg out of that waypoint (`Route::merged_legs`,
/// proofs/route.md §11), and none in the room.
#[test]
fn check_reports_the_fit() {
    for (name, file, _) in SHIPPED_DENSE {
        let scenario = Scenario::from_file(&shipped_path(name)).expect("valid");
        let dense = scenario.dense().expect("a dense scenario");
        let report = &dense.report;
        let r = sordalen([OsStr::new("check"), shipped_path(name).as_os_str()]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let merged = scenario.route().expect("a fitted route").merged_legs();
        for line in r.stderr.lines().filter(|l| l.contains("heading mismatch")) {
            // `warning: waypoints[j]: heading mismatch …`: the start of leg j + 1.
            let j: usize = line
                .split("waypoints[")
                .nth(1)
                .and_then(|rest| rest.split(']').next())
                .and_then(|j| j.parse().ok())
                .unwrap_or_else(|| panic!("{name}: unreadable warning {line:?}"));
            assert!(
                merged.contains(&(j + 1)),
                "{name}: a mismatch at waypoint {j}, whose leg out was not merged ({merged:?}): {line}"
            );
        }
        if name == "dense_room" {
            assert!(
                !r.stderr.contains("heading mismatch"),
                "{name}: {}",
                r.stderr
            );
        }
        let named = |indices: &[usize]| {
            if indices.is_empty() {
                return "none".to_owned();
            }
            let each: Vec<String> = indices
                .iter()
                .map(|&i| format!("{i} ({})", dense.input.location(i)))
                .collect();
            format!("{} at input poses {}", indices.len(), each.join(", "))
        };
        let n = scenario.waypoints().len() + 1;
        for line in [
            format!(
                "fit of {file}: {} input poses, {} pieces (lines and arcs), n = {n} waypoints",
                report.input, report.pieces
            ),
            format!(
                "fit: max deviation {:?} m from the input polyline (tolerance {:?} m), heading tolerance {:?} rad",
                report.max_deviation,
                dense.fit.tolerance(),
                dense.fit.heading_tolerance()
            ),
            format!("fit: cusps: {}", named(&report.cusps)),
            format!("fit: duplicates dropped: {}", named(&report.duplicates)),
            format!(
                "fit: derived headings: {} of {} poses",
                report.derived_headings, report.input
            ),
        ] {
            assert!(
                r.stdout.contains(&line),
                "{name}: no line {line:?} in\n{}",
                r.stdout
            );
        }
    }
}

/// Checks proofs/cli.md §11 ◇: each shipped dense scenario is sampled at 50 Hz
/// (`SHIPPED_PERIOD`) and starts at p_1, the first input position; its fit lies within its tolerance of the input polyline with the cusps of
/// `SHIPPED_DENSE` (none in the room, two in the parking manoeuvre, each a stop), the room's CSV
/// has no headings (all derived), the parking file's nav_msgs/Path all of them, and `simulate`
/// arrives within the arrival tolerances (the times are in cli.rs's `MEASURED_ARRIVALS`).
#[test]
fn the_shipped_dense_scenarios_arrive() {
    for (name, _, cusps) in SHIPPED_DENSE {
        let scenario = Scenario::from_file(&shipped_path(name)).expect("valid");
        assert_eq!(
            scenario.settings().mode,
            sordalen::sim::Mode::Sampled {
                period: SHIPPED_PERIOD
            },
            "{name}"
        );
        let dense = scenario.dense().expect("a dense scenario");
        let report = &dense.report;
        assert!(
            report.max_deviation <= dense.fit.tolerance(),
            "{name}: {report:?}"
        );
        assert_eq!(report.cusps.len(), cusps, "{name}: {report:?}");
        let route = scenario.route().expect("the fitted route");
        assert_eq!(route.cusps(), cusps, "{name}");
        // Without `[start]` the run starts at p_1, the first input position.
        let p1 = scenario.waypoints()[0].pose;
        assert_eq!(scenario.start(), p1, "{name}");
        let q0 = dense.input.poses[0];
        assert_eq!((p1.x, p1.y), (q0.x, q0.y), "{name}");
        let with_heading = dense
            .input
            .poses
            .iter()
            .filter(|p| p.theta.is_some())
            .count();
        assert_eq!(
            with_heading,
            if name == "dense_room" {
                0
            } else {
                report.input
            },
            "{name}"
        );
        let dir = tempdir();
        let r = sordalen([
            OsStr::new("simulate"),
            shipped_path(name).as_os_str(),
            OsStr::new("--out"),
            dir.path().as_os_str(),
        ]);
        assert_eq!(r.code, Some(0), "{name}: {}", r.stderr);
        let summary: serde_json::Value =
            serde_json::from_str(&read(&dir.path().join("summary.json"))).expect("json");
        assert_eq!(summary["arrived"], true, "{name}");
        let config = scenario.config();
        let d = summary["final_distance"].as_f64().expect("a number");
        let h = summary["final_heading_error"].as_f64().expect("a number");
        assert!(
            d <= config.arrival_distance && h <= config.arrival_heading,
            "{name}: {d:e} m, {h:e} rad"
        );
    }
}

/// Checks proofs/cli.md §11: `robustness` runs the sweep of a dense scenario (the parking
/// manoeuvre with a small `[robustness]` table, its pose file named by an absolute path): exit 0,
/// one row of runs.csv per run.
#[test]
fn robustness_runs_a_dense_scenario() {
    let pose_file = Path::new(ROOT).join("scenarios/dense/parking.json");
    let text = read(&shipped_path("dense_parking")).replace(
        "file = \"dense/parking.json\"",
        &format!("file = {:?}", pose_file.to_str().expect("utf-8")),
    ) + "\n[robustness]\nruns = 3\nseed = 5\nperiod = [0.02]\n\
         start = { distribution = \"box\", spread = [0.01, 0.01, 0.02] }\n";
    let dir = tempdir();
    let file = dir.path().join("parking_sweep.toml");
    fs::write(&file, text).expect("write");
    let out = dir.path().join("out");
    let r = sordalen([
        OsStr::new("robustness"),
        file.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let runs = read(&out.join("runs.csv"));
    assert_eq!(runs.lines().count(), 1 + 3, "{runs}");
}

/// Checks proofs/cli.md §11: the shipped pose files scenarios/dense/room.csv and
/// scenarios/dense/parking.json are exactly what examples/dense_paths.rs generates.
#[test]
fn the_shipped_pose_files_are_the_generators_output() {
    let dir = Path::new(ROOT).join("scenarios/dense");
    assert!(
        read(&dir.join("room.csv")) == dense_paths::room_csv(),
        "room.csv"
    );
    assert!(
        read(&dir.join("parking.json")) == dense_paths::parking_json(),
        "parking.json"
    );
}

/// Checks proofs/cli.md §11: a nav_msgs/Path with identity orientations for every pose but the
/// last (as nav2's NavFn publishes it; here the room's grid path) is read with the heading 0 at
/// those poses, which the fit finds inconsistent with the path where it runs more than the
/// heading tolerance off the x axis and derives; the scenario loads, fits within its tolerance
/// and arrives.
#[test]
fn navfn_identity_orientations_are_headings_the_fit_derives() {
    let csv = read(&Path::new(ROOT).join("scenarios/dense/room.csv"));
    let points: Vec<(String, String)> = csv
        .lines()
        .filter(|l| !l.starts_with('#') && *l != "x,y")
        .map(|l| {
            let (x, y) = l.split_once(',').expect("x,y");
            (x.to_owned(), y.to_owned())
        })
        .collect();
    let last = "{\"x\": 0.0, \"y\": 0.0, \"z\": 0.5, \"w\": 0.8660254037844386}";
    let entries: Vec<String> = points
        .iter()
        .enumerate()
        .map(|(i, (x, y))| stamped(x, y, if i + 1 < points.len() { IDENTITY } else { last }))
        .collect();
    let dir = tempdir();
    fs::write(
        dir.path().join("navfn.json"),
        format!("{{\"poses\": [{}]}}", entries.join(",\n")),
    )
    .expect("write");
    let text = read(&shipped_path("dense_room")).replace("dense/room.csv", "navfn.json");
    let file = dir.path().join("navfn.toml");
    fs::write(&file, text).expect("write");
    let scenario = Scenario::from_file(&file).expect("valid");
    let dense = scenario.dense().expect("dense");
    assert!(dense.input.poses.iter().all(|p| p.theta.is_some()));
    assert_eq!(dense.input.poses[0].theta, Some(0.0));
    let report = &dense.report;
    assert!(report.max_deviation <= dense.fit.tolerance(), "{report:?}");
    // The room's path runs at 11° and more off the x axis for most of its length.
    assert!(report.derived_headings > 0, "{report:?}");
    let out = dir.path().join("out");
    let r = sordalen([
        OsStr::new("simulate"),
        file.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join("summary.json"))).expect("json");
    assert_eq!(summary["arrived"], true);
}

/// Checks proofs/cli.md §2: the binary does not panic on a dense scenario whose fit meets
/// subnormal settings and coordinates (the C ABI's fuzz case, where `Planner::fit` once
/// panicked in `f64::clamp` with NaN bounds): `check` and `simulate` exit 2 with one line
/// `error: …` naming `dense.file` or a field of the file, and write nothing.
#[test]
fn a_fit_that_meets_subnormal_settings_is_refused_not_a_panic() {
    let text = "[gains]\ngamma = 1.68877e-319\nk = 3.06953737e-315\n\n\
                [planner]\nkind = \"fit\"\nradius = 1.265e-321\ncruise = 1.4417760397e-314\n\n\
                [dense]\nfile = \"poses.csv\"\ntolerance = 1.776582408901844e-307\n\
                heading_tolerance = 3.033155889202398e-144\n\n\
                [simulation]\nduration = 10.0\nmode = \"sampled\"\nstep = 0.02\n";
    let csv = "2.64424604e-314,2.715491650646e-312,3.4732834359435e-310\n\
               4.859561154262343e-305,3.67105271837e-312,1.0\n";
    let dir = tempdir();
    let file = dir.path().join("scenario.toml");
    fs::write(&file, text).expect("write");
    fs::write(dir.path().join("poses.csv"), csv).expect("write");
    let out = dir.path().join("out");
    for args in [
        vec![OsStr::new("check"), file.as_os_str()],
        vec![
            OsStr::new("simulate"),
            file.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ],
    ] {
        let r = sordalen(&args);
        assert_eq!(r.code, Some(2), "{args:?}: {}", r.stderr);
        error_line(&r);
        assert!(!out.exists(), "wrote {:?}", entries(&out));
    }
}

/// The cases of [`mutated_dense_scenarios_are_accepted_or_rejected_without_panic`] per run
/// (`PROPTEST_CASES` overrides it).
const DENSE_MUTANTS: u32 = 48;

/// Checks proofs/cli.md §2 ◇: on drawn mutations of the two shipped dense scenarios — a number of
/// the scenario replaced by a drawn f64 (extremes and subnormals included), a number of the pose
/// file replaced, a line of the pose file removed or duplicated, or every coordinate of the room's
/// CSV scaled by a drawn factor from 1e-300 to 1e300 — `check` exits 0 (and says valid) or 2 with
/// one line `error: …`, never panics.
#[test]
fn mutated_dense_scenarios_are_accepted_or_rejected_without_panic() {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DENSE_MUTANTS);
    let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig {
        source_file: Some(file!()),
        ..ProptestConfig::with_cases(cases)
    });
    let bases: Vec<(String, String, &str)> = SHIPPED_DENSE
        .iter()
        .map(|(name, file, _)| {
            (
                read(&shipped_path(name)),
                read(&Path::new(ROOT).join("scenarios").join(file)),
                *file,
            )
        })
        .collect();
    let strategy = (
        0..bases.len(),
        any::<proptest::sample::Index>(),
        any::<proptest::sample::Index>(),
        0..5_u8,
        any_finite(),
        log_uniform(1e-300..=1e300),
    );
    runner
        .run(&strategy, |(base, line, field, kind, value, scale)| {
            let (text, poses, file) = &bases[base];
            let dir = tempdir();
            fs::create_dir(dir.path().join("dense")).expect("a directory");
            let mut text = text.clone();
            let mut poses: Vec<String> = poses.lines().map(str::to_owned).collect();
            let at = line.index(poses.len());
            match kind {
                0 => {
                    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
                    let numbered: Vec<usize> = (0..lines.len())
                        .filter(|&i| {
                            lines[i]
                                .split_once(" = ")
                                .is_some_and(|(_, v)| v.parse::<f64>().is_ok())
                        })
                        .collect();
                    let i = numbered[field.index(numbered.len())];
                    let key = lines[i].split_once(" = ").expect("a key").0.to_owned();
                    lines[i] = format!("{key} = {value:e}");
                    text = lines.join("\n");
                }
                1 => {
                    // One number of the line: a CSV field or a JSON value.
                    let pieces: Vec<&str> = poses[at].split_inclusive([',', ' ', '}']).collect();
                    let numeric: Vec<usize> = (0..pieces.len())
                        .filter(|&j| {
                            pieces[j]
                                .trim_end_matches([',', ' ', '}'])
                                .parse::<f64>()
                                .is_ok()
                        })
                        .collect();
                    if !numeric.is_empty() {
                        let j = numeric[field.index(numeric.len())];
                        let tail: String = pieces[j]
                            .chars()
                            .skip_while(|c| !matches!(c, ',' | ' ' | '}'))
                            .collect();
                        let mut out: Vec<String> = pieces.iter().map(|p| (*p).to_owned()).collect();
                        out[j] = format!("{value:?}{tail}");
                        poses[at] = out.concat();
                    }
                }
                2 => {
                    poses.remove(at);
                }
                3 => poses.insert(at, poses[at].clone()),
                _ => {
                    for l in &mut poses {
                        if let Some((x, y)) = l.split_once(',')
                            && let (Ok(x), Ok(y)) = (x.parse::<f64>(), y.parse::<f64>())
                        {
                            *l = format!("{:?},{:?}", x * scale, y * scale);
                        }
                    }
                }
            }
            let scenario = dir.path().join("scenario.toml");
            fs::write(&scenario, &text).expect("write");
            fs::write(dir.path().join(file), poses.join("\n") + "\n").expect("write");
            let r = sordalen([OsStr::new("check"), scenario.as_os_str()]);
            match r.code {
                Some(0) => prop_assert!(r.stdout.contains(": valid"), "{}", r.stdout),
                Some(2) => {
                    let lines: Vec<&str> = r.stderr.lines().collect();
                    prop_assert_eq!(lines.len(), 1, "{}", r.stderr);
                    prop_assert!(lines[0].starts_with("error: "), "{}", lines[0]);
                }
                other => prop_assert!(false, "exit {other:?}: {}", r.stderr),
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
}

/// Checks proofs/cli.md §2: the binary does not panic on dense_parking.toml with
/// `radius = 5e-324` (the case `mutated_dense_scenarios_are_accepted_or_rejected_without_panic`
/// drew: base 1, kind 0, the value 5e-324 for `planner.radius`, where `Planner::fit` panicked in
/// `f64::clamp` with NaN bounds): `check` exits 2 with one line `error: …`.
#[test]
fn a_dense_scenario_with_a_subnormal_radius_is_refused_not_a_panic() {
    let dir = tempdir();
    fs::create_dir(dir.path().join("dense")).expect("a directory");
    fs::copy(
        Path::new(ROOT).join("scenarios/dense/parking.json"),
        dir.path().join("dense/parking.json"),
    )
    .expect("copy");
    let text = read(&shipped_path("dense_parking")).replace("radius = 0.5", "radius = 5e-324");
    let file = dir.path().join("scenario.toml");
    fs::write(&file, text).expect("write");
    let r = sordalen([OsStr::new("check"), file.as_os_str()]);
    assert_eq!(r.code, Some(2), "{}", r.stderr);
    error_line(&r);
}
