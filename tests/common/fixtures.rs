//! The shipped scenarios, loaded by name, and the paper's corridor, defined once.

use core::f64::consts::FRAC_PI_2;
use sordalen::scenario::Scenario;
use sordalen::sequencer::Config;
use sordalen::{Gains, Path, Pose, Sequencer, Waypoint};

/// The workspace's root: the nearest directory at or above the compiling package's that holds
/// `scenarios/` (the package itself for the library's tests).
pub fn root() -> std::path::PathBuf {
    let here = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    here.ancestors()
        .find(|d| d.join("scenarios").is_dir())
        .unwrap_or(here)
        .to_path_buf()
}

/// The directory of the shipped scenario files.
pub fn scenarios() -> std::path::PathBuf {
    root().join("scenarios")
}

/// The file name of the shipped scenario `name`: `name` itself if it ends in `.toml`, else
/// `name.toml`.
fn file_name(name: &str) -> String {
    if name.ends_with(".toml") {
        name.to_owned()
    } else {
        format!("{name}.toml")
    }
}

/// The path of the shipped scenario `name` (`"corridor"` or `"corridor.toml"`).
pub fn shipped_file(name: &str) -> std::path::PathBuf {
    scenarios().join(file_name(name))
}

/// The text of the shipped scenario `name` (`"corridor"` or `"corridor.toml"`).
pub fn shipped_text(name: &str) -> String {
    let file = shipped_file(name);
    std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()))
}

/// The shipped scenario `name` (`"corridor"` or `"corridor.toml"`), parsed.
pub fn shipped(name: &str) -> Scenario {
    // Through the file, so that a dense scenario reads its pose file from its own directory.
    Scenario::from_file(&shipped_file(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every shipped scenario as (file name, scenario), in file name order.
pub fn all_shipped() -> Vec<(String, Scenario)> {
    let mut names: Vec<String> = std::fs::read_dir(scenarios())
        .expect("scenarios/ is readable")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let scenario = shipped(&n);
            (n, scenario)
        })
        .collect()
}

const fn waypoint(x: f64, y: f64, theta: f64, v: f64, eps: f64) -> Waypoint<f64> {
    Waypoint {
        pose: Pose::new(x, y, theta),
        v,
        eps,
        dwell: 0.0,
    }
}

/// p_1..p_5 of the paper's corridor (Fig. 5, Section III; scenarios/corridor.toml) with
/// V = [0, 0.5, 0.5, 0.5, 0.5] and ε = [0.001, 0.01, 0.01, 0.01, 0.01], no stand-stills.
pub static CORRIDOR: [Waypoint<f64>; 5] = [
    waypoint(1.0, 1.0, FRAC_PI_2, 0.0, 0.001),
    waypoint(1.0, 2.0, FRAC_PI_2, 0.5, 0.01),
    waypoint(2.0, 3.0, 0.0, 0.5, 0.01),
    waypoint(4.0, 3.0, 0.0, 0.5, 0.01),
    waypoint(5.0, 2.0, -FRAC_PI_2, 0.5, 0.01),
];

/// p_6, the goal of the corridor.
pub const CORRIDOR_GOAL: Pose<f64> = Pose::new(5.0, 1.0, -FRAC_PI_2);

/// The start q_0 = (0.9, 0.9, 0.5) of the corridor runs.
pub const CORRIDOR_START: Pose<f64> = Pose::new(0.9, 0.9, 0.5);

/// The corridor's waypoints (p_1..p_5, [`CORRIDOR`]) and goal p_6.
pub fn corridor() -> (Vec<Waypoint<f64>>, Pose<f64>) {
    (CORRIDOR.to_vec(), CORRIDOR_GOAL)
}

/// The corridor's gains, γ = k = 2.
pub fn corridor_gains() -> Gains<f64> {
    Gains::new(2.0, 2.0).expect("γ = k = 2 are valid gains")
}

/// The corridor as a path, with its gains.
pub fn corridor_path() -> Path<'static, f64> {
    Path::new(&CORRIDOR, CORRIDOR_GOAL, corridor_gains()).expect("the corridor is a valid path")
}

/// The corridor's sequencer under `config`.
pub fn corridor_sequencer(config: Config<f64>) -> Sequencer<'static, f64> {
    Sequencer::new(corridor_path(), config).expect("a valid configuration")
}
