//! `sordalen robustness` (proofs/robustness.md §2): the whole sweep and its shards merged byte
//! for byte, and bad input. The library's robustness module is tested in tests/robustness.rs.

use std::fs;
use std::path::Path as FsPath;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sordalen");
/// The repository root: the scenarios and proofs the tests read are there.
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The result of one run of the binary: exit code, stdout, stderr.
fn sordalen(args: &[&std::ffi::OsStr]) -> (Option<i32>, String, String) {
    let out = Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A small sweep of the corridor as a file: 2 periods × 2 noise levels × 2 latencies, 4 runs.
const SMALL: &str = "[arrival]\ndistance = 0.001\nheading = 0.001\n\
    [robustness]\nruns = 4\nseed = 9\nperiod = [0.02, 0.1]\n\
    noise = [[0.0, 0.0], [0.002, 0.002]]\nlatency = [0, 1]\n\
    start = { distribution = \"box\", spread = [0.02, 0.02, 0.1] }\n";

fn small_file(dir: &FsPath) -> std::path::PathBuf {
    let text = fs::read_to_string(FsPath::new(ROOT).join("scenarios/corridor.toml"))
        .expect("shipped corridor")
        .replace("duration = 40.0", "duration = 30.0")
        .replace("mode = \"continuous\"", "mode = \"sampled\"");
    let file = dir.join("small.toml");
    fs::write(&file, format!("{text}\n{SMALL}")).expect("written");
    file
}

/// The outputs of `sordalen robustness`.
const OUTPUTS: [&str; 3] = ["runs.csv", "cells.json", "robustness.svg"];

/// Checks proofs/robustness.md §2: `sordalen robustness` writes runs.csv (one line per run),
/// cells.json and robustness.svg and prints the table; the shards 1/3, 2/3 and 3/3, merged in any
/// order, give the three files byte for byte, and the same table.
#[test]
fn merged_shards_equal_the_whole_sweep_byte_for_byte() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = small_file(tmp.path());
    let dir = |name: &str| tmp.path().join(name);
    let run = |args: &[&str]| {
        let mut all: Vec<&std::ffi::OsStr> = vec!["robustness".as_ref()];
        all.extend(args.iter().map(|a| std::ffi::OsStr::new(*a)));
        let (code, stdout, stderr) = sordalen(&all);
        assert_eq!(code, Some(0), "{stderr}");
        stdout
    };
    let f = file.to_str().expect("utf-8");
    let whole = dir("whole");
    let table = run(&[f, "--out", whole.to_str().expect("utf-8")]);
    for k in 1..=3 {
        let d = dir(&format!("s{k}"));
        run(&[
            f,
            "--out",
            d.to_str().expect("utf-8"),
            "--shard",
            &format!("{k}/3"),
        ]);
    }
    let merged = dir("merged");
    let (s1, s2, s3) = (dir("s1"), dir("s2"), dir("s3"));
    let merged_table = run(&[
        "merge",
        s3.to_str().expect("utf-8"),
        s1.to_str().expect("utf-8"),
        s2.to_str().expect("utf-8"),
        "--out",
        merged.to_str().expect("utf-8"),
    ]);
    for name in OUTPUTS {
        let a = fs::read(whole.join(name)).expect("whole output");
        let b = fs::read(merged.join(name)).expect("merged output");
        assert!(a == b, "{name} differs after the merge");
    }
    assert_eq!(
        table.replace(whole.to_str().expect("utf-8"), "DIR"),
        merged_table.replace(merged.to_str().expect("utf-8"), "DIR")
    );
    let csv = fs::read_to_string(whole.join("runs.csv")).expect("runs.csv");
    assert_eq!(csv.lines().count(), 1 + 8 * 4);
    let shard_lines: usize = (1..=3)
        .map(|k| {
            fs::read_to_string(dir(&format!("s{k}")).join("runs.csv"))
                .expect("shard csv")
                .lines()
                .count()
                - 1
        })
        .sum();
    assert_eq!(shard_lines, 8 * 4);
    let report: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(whole.join("cells.json")).expect("json"))
            .expect("valid json");
    assert_eq!(report["cells"].as_array().expect("cells").len(), 8);
    assert!(report["shard"].is_null());
    assert!(table.contains("success") && table.contains("32 runs in 8 cells"));
}

/// Checks proofs/robustness.md §2: bad input exits with code 2 and one line naming the field, and
/// writes nothing: no `[robustness]` table, `--runs 0`, `--shard 4/3`, a bad value in the table;
/// a merge of an incomplete set of shards, of shards of another sweep, or of a directory without
/// cells.json.
#[test]
fn bad_robustness_input_exits_2_naming_the_field_and_writes_nothing() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = small_file(tmp.path());
    let f = file.to_str().expect("utf-8");
    let plain = FsPath::new(ROOT).join("scenarios/corridor.toml");
    let bad_table = tmp.path().join("bad.toml");
    fs::write(
        &bad_table,
        fs::read_to_string(&file)
            .expect("small")
            .replace("latency = [0, 1]", "latency = [0, -1]"),
    )
    .expect("written");
    let out = tmp.path().join("never");
    let o = out.to_str().expect("utf-8");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![plain.to_str().expect("utf-8"), "--out", o],
            "robustness: missing",
        ),
        (vec![f, "--runs", "0", "--out", o], "--runs"),
        (vec![f, "--shard", "4/3", "--out", o], "--shard"),
        (
            vec![bad_table.to_str().expect("utf-8"), "--out", o],
            "robustness.latency[2]: ",
        ),
    ];
    for (args, needle) in cases {
        let mut all: Vec<&std::ffi::OsStr> = vec!["robustness".as_ref()];
        all.extend(args.iter().map(|a| std::ffi::OsStr::new(*a)));
        let (code, _, stderr) = sordalen(&all);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle) && stderr.lines().count() == 1,
            "{stderr}"
        );
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    // Shards: 1/3 and 2/3 of the sweep, and 3/3 of a sweep with another seed.
    let shard = |k: usize, file: &str, name: &str| {
        let d = tmp.path().join(name);
        let args = [
            "robustness",
            file,
            "--out",
            d.to_str().expect("utf-8"),
            "--shard",
            &format!("{k}/3"),
        ];
        let (code, _, stderr) = sordalen(&args.map(std::ffi::OsStr::new));
        assert_eq!(code, Some(0), "{stderr}");
        d
    };
    let other = tmp.path().join("other.toml");
    fs::write(
        &other,
        fs::read_to_string(&file)
            .expect("small")
            .replace("seed = 9", "seed = 10"),
    )
    .expect("written");
    let s1 = shard(1, f, "s1");
    let s2 = shard(2, f, "s2");
    let foreign = shard(3, other.to_str().expect("utf-8"), "s3");
    let empty = tmp.path().join("empty");
    fs::create_dir(&empty).expect("dir");
    for (dirs, needle) in [
        (vec![&s1, &s2], "not the shards"),
        (vec![&s1, &s2, &foreign], "another sweep"),
        (vec![&s1, &s1, &s2], "given twice"),
        (vec![&s1, &empty], "cells.json"),
    ] {
        let mut all: Vec<&std::ffi::OsStr> = vec!["robustness".as_ref(), "merge".as_ref()];
        all.extend(dirs.iter().map(|d| d.as_os_str()));
        all.extend(["--out".as_ref(), out.as_os_str()]);
        let (code, _, stderr) = sordalen(&all);
        assert_eq!(code, Some(2), "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert!(!out.exists());
    }
}
