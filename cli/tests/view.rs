//! The page `view.html` of `simulate` and `demo` (proofs/view.md): self-contained, its data the
//! CSV's samples as `plot::downsample` keeps them, every switch kept, within its size bound. What
//! the page draws is checked in a real browser by cli/view/test/view.test.mjs.

use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use sordalen::plot;
use sordalen::scenario::Scenario;
use sordalen::sim;

const BIN: &str = env!("CARGO_BIN_EXE_sordalen");
/// The repository root: the scenarios and the page's sources are there.
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The shipped scenarios.
const SHIPPED: [&str; 7] = [
    "corridor",
    "point",
    "cusp",
    "stand_still",
    "limited",
    "route_dubins",
    "route_reeds_shepp",
];

/// `simulate`'s `max_points` for the page (`VIEW_POINTS` of cli/src/view.rs).
const VIEW_POINTS: usize = 10_000;
/// Fig. 4's and the corridor's `max_points` in `demo`: those of fig4.csv and fig5.csv.
const FIG4_POINTS: usize = 1_000;
const CORRIDOR_POINTS: usize = 5_000;

/// The size bound of a 10-minute run at 1 kHz (proofs/view.md §3).
const LONG_RUN_MAX_BYTES: usize = 5 * 1024 * 1024;
/// The most bytes one kept sample takes in the page's JSON (proofs/view.md §3): six f64 columns of
/// at most 24 characters and a comma, an index of at most 7 digits and a comma, a phase of at most
/// 10 letters, its quotes and a comma, and under noise three more f64 columns.
const SAMPLE_MAX_BYTES: usize = 6 * 25 + 8 + 13 + 3 * 25;
/// The most bytes one switch or waypoint takes in the JSON (proofs/view.md §3): at most six f64
/// fields with their names.
const ITEM_MAX_BYTES: usize = 6 * 25 + 60;

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

fn shipped_path(name: &str) -> PathBuf {
    Path::new(ROOT)
        .join("scenarios")
        .join(format!("{name}.toml"))
}

/// Runs the binary; panics unless it exits 0.
fn sordalen<I: IntoIterator<Item = S>, S: AsRef<OsStr>>(args: I) {
    let out = Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn simulate(scenario: &Path, out: &Path) {
    sordalen([
        OsStr::new("simulate"),
        scenario.as_os_str(),
        OsStr::new("--out"),
        out.as_os_str(),
    ]);
}

/// The JSON of the page's `<script id="sordalen-data">`.
fn page_data(html: &str) -> Value {
    let open = r#"<script type="application/json" id="sordalen-data">"#;
    let start = html.find(open).expect("the data element") + open.len();
    let end = start + html[start..].find("</script>").expect("its end");
    serde_json::from_str(&html[start..end]).expect("the data parse as JSON")
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// A CSV file as its header and rows of fields.
fn csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let head = lines
        .next()
        .expect("a header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (head, rows)
}

fn parse(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s:?}"))
}

/// Asserts that the page's run `run` holds exactly the rows `keep` of the CSV `rows` (header
/// `head`) in the columns the CSV has: the same f64, bit for bit, and the same index and phase.
fn assert_run_is_rows(
    run: &Value,
    head: &[String],
    rows: &[Vec<String>],
    keep: &[usize],
    what: &str,
) {
    let t = f64s(&run["t"]);
    assert_eq!(t.len(), keep.len(), "{what}: the number of kept samples");
    for (col, name) in head.iter().enumerate() {
        if name == "run" {
            continue;
        }
        let page = &run[name.as_str()];
        for (k, &i) in keep.iter().enumerate() {
            let csv = &rows[i][col];
            match name.as_str() {
                "index" => assert_eq!(
                    page[k].as_u64().map(|n| n.to_string()).as_deref(),
                    Some(csv.as_str()),
                    "{what}: {name} of row {i}"
                ),
                "phase" => assert_eq!(
                    page[k].as_str(),
                    Some(csv.as_str()),
                    "{what}: {name} of row {i}"
                ),
                _ => assert_eq!(
                    page[k].as_f64().map(f64::to_bits),
                    Some(parse(csv).to_bits()),
                    "{what}: {name} of row {i}"
                ),
            }
        }
    }
}

/// Checks proofs/view.md §1: after `simulate` of every shipped scenario and after `demo`,
/// view.html exists and is self-contained: no URL, no `src=` or `href=`, no `url(`, `@import`,
/// `fetch(`, `XMLHttpRequest`, `import(`, `<link`, `<img` or `<iframe`, one inline style and the
/// script and styles of cli/view/ inlined as they are in the repository.
#[test]
fn every_page_is_self_contained() {
    let js = read(&Path::new(ROOT).join("cli/view/view.js"));
    let css = read(&Path::new(ROOT).join("cli/view/view.css"));
    let dir = tempdir();
    let mut pages = Vec::new();
    for name in SHIPPED {
        let out = dir.path().join(name);
        simulate(&shipped_path(name), &out);
        pages.push((name.to_owned(), out.join("view.html")));
    }
    let demo = dir.path().join("demo");
    sordalen([OsStr::new("demo"), OsStr::new("--out"), demo.as_os_str()]);
    pages.push(("demo".to_owned(), demo.join("view.html")));
    for (name, page) in pages {
        let html = read(&page);
        let lower = html.to_lowercase();
        for banned in [
            "http:",
            "https:",
            "src=",
            "href=",
            "url(",
            "@import",
            "fetch(",
            "xmlhttprequest",
            "import(",
            "<link",
            "<img",
            "<iframe",
            "//cdn",
            "websocket",
        ] {
            assert!(
                !lower.contains(banned),
                "{name}: view.html contains {banned:?}"
            );
        }
        assert!(html.contains(&js), "{name}: view.js is inlined");
        assert!(html.contains(&css), "{name}: view.css is inlined");
        // Two scripts (the data and view.js), each closed once; no placeholder left.
        assert_eq!(lower.matches("<script").count(), 2, "{name}");
        assert_eq!(lower.matches("</script").count(), 2, "{name}");
        assert!(!html.contains("{{"), "{name}: a placeholder is left");
        assert!(html.starts_with("<!DOCTYPE html>"), "{name}");
    }
}

/// Checks proofs/view.md §2: the page of `simulate` holds exactly the rows of trajectory.csv that
/// `plot::downsample(samples, 10 000)` keeps, the same f64 bit for bit with the same index and
/// phase, the first and the last row, a sample at every time of switches.csv with the index
/// switched to, and the switch times and arrival of summary.json; for every shipped scenario.
#[test]
fn page_data_are_the_thinned_csv_samples_with_every_switch() {
    let dir = tempdir();
    for name in SHIPPED {
        let out = dir.path().join(name);
        simulate(&shipped_path(name), &out);
        let data = page_data(&read(&out.join("view.html")));
        let run = &data["scenes"][0]["runs"][0];
        assert_eq!(run["max_points"].as_u64(), Some(VIEW_POINTS as u64));
        let scenario = Scenario::from_toml(&read(&shipped_path(name))).expect("valid");
        let outcome = scenario.run().expect("runs");
        let keep = plot::downsample(&outcome.samples, VIEW_POINTS);
        let (head, rows) = csv(&read(&out.join("trajectory.csv")));
        assert_eq!(rows.len(), outcome.samples.len(), "{name}");
        assert_eq!(keep.first(), Some(&0), "{name}");
        assert_eq!(keep.last(), Some(&(rows.len() - 1)), "{name}");
        assert_run_is_rows(run, &head, &rows, &keep, name);

        let t = f64s(&run["t"]);
        let index: Vec<u64> = run["index"]
            .as_array()
            .expect("index")
            .iter()
            .map(|i| i.as_u64().expect("an integer"))
            .collect();
        let (_, switches) = csv(&read(&out.join("switches.csv")));
        let page_switches = run["switches"].as_array().expect("switches");
        assert_eq!(page_switches.len(), switches.len(), "{name}");
        for (s, p) in switches.iter().zip(page_switches) {
            let ts = parse(&s[0]);
            assert_eq!(
                p[0].as_f64().map(f64::to_bits),
                Some(ts.to_bits()),
                "{name}"
            );
            assert_eq!(
                p[1].as_u64().map(|i| i.to_string()).as_deref(),
                Some(s[1].as_str())
            );
            let k = t
                .iter()
                .rposition(|&x| x.to_bits() == ts.to_bits())
                .unwrap_or_else(|| panic!("{name}: no kept sample at the switch t = {ts}"));
            assert_eq!(
                index[k].to_string(),
                s[1],
                "{name}: the index after the switch at {ts}"
            );
        }
        assert_eq!(
            run["arrival_time"].as_f64().map(f64::to_bits),
            outcome.arrival_time.map(f64::to_bits),
            "{name}"
        );
    }
}

/// Checks proofs/view.md §2: the page of `demo` holds, for each of Fig. 4's 16 runs, exactly its
/// rows of fig4.csv, and for the corridor exactly the rows of fig5.csv and fig6.csv: the page is
/// thinned as the CSV figures are.
#[test]
fn demo_page_holds_the_rows_of_its_csv_figures() {
    let dir = tempdir();
    let out = dir.path().join("demo");
    sordalen([OsStr::new("demo"), OsStr::new("--out"), out.as_os_str()]);
    let data = page_data(&read(&out.join("view.html")));
    let scenes = data["scenes"].as_array().expect("scenes");
    assert_eq!(scenes.len(), 2);
    let fig4 = scenes[0]["runs"].as_array().expect("runs");
    assert_eq!(fig4.len(), 16);
    let (head, rows) = csv(&read(&out.join("fig4.csv")));
    for (j, run) in fig4.iter().enumerate() {
        assert_eq!(run["max_points"].as_u64(), Some(FIG4_POINTS as u64));
        let mine: Vec<Vec<String>> = rows
            .iter()
            .filter(|r| r[0] == j.to_string())
            .cloned()
            .collect();
        let keep: Vec<usize> = (0..mine.len()).collect();
        assert_run_is_rows(run, &head, &mine, &keep, &format!("fig4 run {j}"));
    }
    let corridor = &scenes[1]["runs"][0];
    assert_eq!(
        corridor["max_points"].as_u64(),
        Some(CORRIDOR_POINTS as u64)
    );
    for fig in ["fig5.csv", "fig6.csv"] {
        let (head, rows) = csv(&read(&out.join(fig)));
        let keep: Vec<usize> = (0..rows.len()).collect();
        assert_run_is_rows(corridor, &head, &rows, &keep, fig);
    }
}

/// Checks proofs/view.md §3: a 10-minute run at 1 kHz (600 001 samples) gives a page of at most
/// 5 MiB, with at most m + 1 + 2c kept samples for its c changes of index or phase, and within the
/// derived bound F + (m + 1 + 2c)·B + (waypoints + switches)·B′ bytes.
#[test]
fn a_ten_minute_run_at_1_khz_gives_a_page_within_the_size_bound() {
    let dir = tempdir();
    let point = read(&shipped_path("point"));
    let at = point.find("[simulation]").expect("a [simulation] table");
    let text = format!(
        "{}[simulation]\nduration = 600.0\nmode = \"sampled\"\nstep = 0.001\n",
        &point[..at]
    );
    let file = dir.path().join("long.toml");
    fs::write(&file, &text).expect("write");
    let out = dir.path().join("out");
    simulate(&file, &out);
    let html = read(&out.join("view.html"));
    let data = page_data(&html);
    let run = &data["scenes"][0]["runs"][0];
    let scenario = Scenario::from_toml(&text).expect("valid");
    let outcome = scenario.run().expect("runs");
    assert_eq!(outcome.samples.len(), 600_001);
    let changes = outcome
        .samples
        .windows(2)
        .filter(|w| w[0].index != w[1].index || w[0].phase != w[1].phase)
        .count();
    let kept = f64s(&run["t"]).len();
    assert!(kept <= VIEW_POINTS + 1 + 2 * changes, "{kept} samples kept");
    let fixed: usize = ["view.html", "view.css", "view.js"]
        .iter()
        .map(|f| read(&Path::new(ROOT).join("cli/view").join(f)).len())
        .sum();
    let items = scenario.waypoints().len() + 1 + outcome.switches.len();
    let bound = fixed + 1024 + kept * SAMPLE_MAX_BYTES + items * ITEM_MAX_BYTES;
    assert!(
        html.len() <= bound,
        "{} bytes > the derived {bound}",
        html.len()
    );
    assert!(
        html.len() <= LONG_RUN_MAX_BYTES,
        "view.html of a 10-minute run is {} bytes",
        html.len()
    );
}

/// Checks proofs/view.md §4: under noise the page's measured pose at each kept sample is the pose
/// the controller measured: `sim::measured_poses` at those samples, and at the arrival the run's
/// own `arrival_measured`, bit for bit; without noise there is none.
#[test]
fn the_measured_pose_is_the_controller_s() {
    let dir = tempdir();
    let corridor = read(&shipped_path("corridor"));
    let at = corridor.find("[simulation]").expect("a [simulation] table");
    let text = format!(
        "{}[simulation]\nduration = 40.0\nmode = \"sampled\"\nstep = 0.01\n\
         noise = {{ seed = 7, position = 0.002, heading = 0.002 }}\n\n\
         [arrival]\ndistance = 0.02\nheading = 0.02\n",
        &corridor[..at]
    );
    let file = dir.path().join("noise.toml");
    fs::write(&file, &text).expect("write");
    let out = dir.path().join("out");
    simulate(&file, &out);
    let data = page_data(&read(&out.join("view.html")));
    let run = &data["scenes"][0]["runs"][0];
    let scenario = Scenario::from_toml(&text).expect("valid");
    let outcome = scenario.run().expect("runs");
    let noise = scenario.settings().noise.expect("noise");
    let measured = sim::measured_poses(&outcome, noise);
    let keep = plot::downsample(&outcome.samples, VIEW_POINTS);
    let m = &run["measured"];
    let (mx, my, mt) = (f64s(&m["x"]), f64s(&m["y"]), f64s(&m["theta"]));
    assert_eq!(mx.len(), keep.len());
    for (k, &i) in keep.iter().enumerate() {
        assert_eq!(mx[k].to_bits(), measured[i].x.to_bits());
        assert_eq!(my[k].to_bits(), measured[i].y.to_bits());
        assert_eq!(mt[k].to_bits(), measured[i].theta.to_bits());
    }
    let arrival = outcome.arrival_time.expect("the noisy corridor arrives");
    let i = outcome
        .samples
        .iter()
        .position(|s| s.t == arrival)
        .expect("a sample at the arrival");
    assert_eq!(Some(measured[i]), outcome.arrival_measured);
    assert!(
        measured
            .iter()
            .zip(&outcome.samples)
            .any(|(q, s)| q.x != s.pose.x)
    );

    let plain = dir.path().join("plain");
    simulate(&shipped_path("corridor"), &plain);
    let data = page_data(&read(&plain.join("view.html")));
    assert!(data["scenes"][0]["runs"][0]["measured"].is_null());
}
