//! `view.html`: one self-contained page that plays a run back (proofs/view.md).
//!
//! The page is the template `cli/view/view.html` with its styles (`view.css`), its script
//! (`view.js`) and the run's data inlined, so it opens from `file://` with no network and no
//! other file. The data are the samples that [`plot::downsample`] keeps (the thinning of the CSV
//! figures, which keeps every switch and the arrival), as JSON columns whose numbers read back to
//! the same f64 as trajectory.csv's.

use serde::Serialize;

use sordalen::plot;
use sordalen::scenario::Scenario;
use sordalen::sim::{self, Outcome};
use sordalen::{Limits, Pose};

/// The page's template: `{{TITLE}}`, `{{CSS}}`, `{{JS}}` and `{{DATA}}` are filled in.
const TEMPLATE: &str = include_str!("../view/view.html");
/// The page's styles.
const CSS: &str = include_str!("../view/view.css");
/// The page's script: plain JavaScript, no framework.
const JS: &str = include_str!("../view/view.js");

/// `simulate` keeps at most this many samples of its run in view.html ([`plot::downsample`], plus
/// the two samples around every change of index or phase): the size bound of proofs/view.md §3.
pub const VIEW_POINTS: usize = 10_000;

/// The data of the page: one or more scenes, each a set of runs on one path, played on one clock.
#[derive(Serialize)]
pub struct Data {
    /// The page's title.
    pub title: String,
    /// The scenes (one for `simulate`; Fig. 4 and the corridor for `demo`).
    pub scenes: Vec<Scene>,
}

/// One path and the runs on it.
#[derive(Serialize)]
pub struct Scene {
    /// The scene's name.
    pub title: String,
    /// Point stabilisation (Section II) rather than a path.
    pub point: bool,
    /// p_1..p_{n−1} with their speed v_i \[m/s\], accuracy ε_i \[m\] and stand-still \[s\].
    pub waypoints: Vec<WaypointData>,
    /// p_n = (x, y, θ) \[m, m, rad\].
    pub goal: [f64; 3],
    /// d_{i−1} \[m\] of each leg i = 2..n: negative on a leg driven forward, positive in reverse.
    pub legs: Vec<f64>,
    /// The planned curve of a `[[route]]` scenario as (x, y) \[m\], empty otherwise.
    pub curve: Vec<[f64; 2]>,
    /// The velocity limits of `[limits]`, or null.
    pub limits: Option<LimitsData>,
    /// The runs, played together.
    pub runs: Vec<RunData>,
}

/// A waypoint of the page.
#[derive(Serialize)]
pub struct WaypointData {
    /// x \[m\].
    pub x: f64,
    /// y \[m\].
    pub y: f64,
    /// θ \[rad\].
    pub theta: f64,
    /// v_i \[m/s\] (0 at a stop).
    pub v: f64,
    /// ε_i \[m\].
    pub eps: f64,
    /// Stand-still time \[s\].
    pub dwell: f64,
}

/// The velocity limits drawn on the v(t) and ω(t) panels.
#[derive(Serialize)]
pub struct LimitsData {
    /// v_max \[m/s\], or null.
    pub v_max: Option<f64>,
    /// ω_max \[rad/s\], or null.
    pub omega_max: Option<f64>,
}

/// The kept samples of one run, as columns (trajectory.csv's columns and values).
#[derive(Serialize)]
pub struct RunData {
    /// The run's label.
    pub label: String,
    /// The `max_points` of [`plot::downsample`] that kept these samples.
    pub max_points: usize,
    /// t \[s\].
    pub t: Vec<f64>,
    /// x \[m\].
    pub x: Vec<f64>,
    /// y \[m\].
    pub y: Vec<f64>,
    /// θ \[rad\].
    pub theta: Vec<f64>,
    /// v \[m/s\].
    pub v: Vec<f64>,
    /// ω \[rad/s\].
    pub omega: Vec<f64>,
    /// I, the 1-based point of attraction.
    pub index: Vec<usize>,
    /// The phase, as trajectory.csv prints it.
    pub phase: Vec<String>,
    /// Under noise, the measured pose at the same samples; null without noise.
    pub measured: Option<Measured>,
    /// The switch times \[s\] and the index switched to.
    pub switches: Vec<(f64, usize)>,
    /// The arrival time \[s\], or null.
    pub arrival_time: Option<f64>,
}

/// The measured poses of a run under noise, at the kept samples.
#[derive(Serialize)]
pub struct Measured {
    /// x \[m\].
    pub x: Vec<f64>,
    /// y \[m\].
    pub y: Vec<f64>,
    /// θ \[rad\].
    pub theta: Vec<f64>,
}

impl RunData {
    /// The samples of `outcome` that [`plot::downsample`] keeps with `max_points`, and under
    /// `noise` the measured pose at each ([`sim::measured_poses`]).
    pub fn new(
        label: &str,
        outcome: &Outcome,
        max_points: usize,
        noise: Option<sim::Noise>,
    ) -> Self {
        let keep = plot::downsample(&outcome.samples, max_points);
        let column = |f: &dyn Fn(&sim::Sample) -> f64| -> Vec<f64> {
            keep.iter().map(|&i| f(&outcome.samples[i])).collect()
        };
        let measured = noise.map(|n| {
            let all = sim::measured_poses(outcome, n);
            let pick = |f: &dyn Fn(&Pose<f64>) -> f64| -> Vec<f64> {
                keep.iter().map(|&i| f(&all[i])).collect()
            };
            Measured {
                x: pick(&|q| q.x),
                y: pick(&|q| q.y),
                theta: pick(&|q| q.theta),
            }
        });
        Self {
            label: label.to_owned(),
            max_points,
            t: column(&|s| s.t),
            x: column(&|s| s.pose.x),
            y: column(&|s| s.pose.y),
            theta: column(&|s| s.pose.theta),
            v: column(&|s| s.command.v),
            omega: column(&|s| s.command.omega),
            index: keep.iter().map(|&i| outcome.samples[i].index).collect(),
            phase: keep
                .iter()
                .map(|&i| format!("{:?}", outcome.samples[i].phase))
                .collect(),
            measured,
            switches: outcome.switches.iter().map(|s| (s.t, s.to_index)).collect(),
            arrival_time: outcome.arrival_time,
        }
    }
}

impl Scene {
    /// The scene of `scenario` with the given runs.
    pub fn of_scenario(title: &str, scenario: &Scenario, runs: Vec<RunData>) -> Self {
        let legs = scenario.path().map_or_else(Vec::new, |path| {
            (2..=path.len())
                .filter_map(|i| path.leg(i))
                .map(|l| l.d)
                .collect()
        });
        Self {
            title: title.to_owned(),
            point: scenario.is_point(),
            waypoints: scenario
                .waypoints()
                .iter()
                .map(|w| WaypointData {
                    x: w.pose.x,
                    y: w.pose.y,
                    theta: w.pose.theta,
                    v: w.v,
                    eps: w.eps,
                    dwell: w.dwell,
                })
                .collect(),
            goal: pose_array(&scenario.goal()),
            legs,
            curve: scenario
                .planned_curve()
                .iter()
                .map(|p| [p.x, p.y])
                .collect(),
            limits: limits_data(&scenario.limits()),
            runs,
        }
    }

    /// Point stabilisation to `goal` with the given runs (Fig. 4).
    pub fn point(title: &str, goal: Pose<f64>, runs: Vec<RunData>) -> Self {
        Self {
            title: title.to_owned(),
            point: true,
            waypoints: Vec::new(),
            goal: pose_array(&goal),
            legs: Vec::new(),
            curve: Vec::new(),
            limits: None,
            runs,
        }
    }
}

fn pose_array(p: &Pose<f64>) -> [f64; 3] {
    [p.x, p.y, p.theta]
}

fn limits_data(limits: &Limits<f64>) -> Option<LimitsData> {
    (limits.v_max().is_some() || limits.omega_max().is_some()).then(|| LimitsData {
        v_max: limits.v_max(),
        omega_max: limits.omega_max(),
    })
}

/// `text` with `&`, `<`, `>` and `"` escaped for HTML text and attributes.
fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The page of `data`: the template with its styles, its script and the data inlined. In the JSON
/// every `<` is written `\u003c` (it occurs only inside strings), so no label can close the
/// `<script>` element that holds it.
pub fn page(data: &Data) -> Result<String, serde_json::Error> {
    let json = serde_json::to_string(data)?.replace('<', "\\u003c");
    // Filled in one pass, so that a placeholder inside the data or the script is never replaced.
    let mut out = String::with_capacity(TEMPLATE.len() + CSS.len() + JS.len() + json.len());
    let mut rest = TEMPLATE;
    while let Some(at) = rest.find("{{") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 2..];
        let Some(end) = after.find("}}") else {
            out.push_str(&rest[at..]);
            rest = "";
            break;
        };
        match &after[..end] {
            "TITLE" => out.push_str(&escape_html(&data.title)),
            "CSS" => out.push_str(CSS),
            "JS" => out.push_str(JS),
            "DATA" => out.push_str(&json),
            other => {
                out.push_str("{{");
                out.push_str(other);
                out.push_str("}}");
            }
        }
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    Ok(out)
}
