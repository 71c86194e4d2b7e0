//! The side-by-side comparison of proofs/pursuit.md (features `sim` and `route`): the sequencer
//! on the fitted path and [`PurePursuit`] on the input polyline, in the same simulator
//! ([`sim::run`], sampled at [`PERIOD`]), under the same limits, from the same start (the first
//! input pose, with the heading the fit gave it), measured against the same input polyline.
//!
//! The numbers of the README's table are [`table`] of [`compare`] over the shipped dense
//! scenarios and [`generated`]; `examples/dense_compare.rs` prints them and draws the figure, and
//! tests/pursuit.rs checks that the README's rows are what this computes.

use core::f64::consts::FRAC_PI_2;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Uniform};

use crate::law::Gains;
use crate::limits::Limits;
use crate::path::PathError;
use crate::pose::{Pose, wrap_angle};
use crate::route::{DensePose, Fit, Fitted, Planner, Route, RouteError};
use crate::sequencer::{Config, ConfigError, OwnedSequencer};
use crate::sim::{self, Outcome, Settings, SimError};

use super::{GOAL_TOLERANCE, PurePursuit, PursuitError};

/// The sampling period of both followers \[s\]: 50 Hz, a common rate of a nav2 controller
/// server (`controller_frequency` 20 Hz by default; 50 Hz is within what users run).
pub const PERIOD: f64 = 0.02;

/// Each run lasts this many times the time the fitted path takes at the cruise speed, plus
/// [`TIME_MARGIN`]: long enough for both followers to arrive, and to show that they stay.
pub const TIME_FACTOR: f64 = 3.0;

/// See [`TIME_FACTOR`] \[s\].
pub const TIME_MARGIN: f64 = 30.0;

/// One path to compare on: the dense poses, the route fitted to them for the sequencer, the
/// limits both followers run under and the sampling period of both.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The name in the table.
    pub name: String,
    /// The dense poses.
    pub poses: Vec<DensePose>,
    /// The route fitted to them (planned for the rate 1/`period` and the limits).
    pub route: Route,
    /// The cruise speed of both followers \[m/s\]: the planner's, after the limits.
    pub cruise: f64,
    /// The limits of both followers.
    pub limits: Limits<f64>,
    /// The sampling period of both \[s\].
    pub period: f64,
}

impl Case {
    /// The case of `poses` and the `route` fitted to them, under `limits`: both followers at
    /// the route's top speed (the largest |v_i| of its waypoints: the planner's cruise speed
    /// after the limits, wherever a leg is long enough to reach it), sampled at the rate the
    /// route was planned for.
    #[must_use]
    pub fn from_route(
        name: &str,
        poses: Vec<DensePose>,
        route: Route,
        limits: Limits<f64>,
    ) -> Self {
        let cruise = route
            .waypoints()
            .iter()
            .map(|w| w.v.abs())
            .fold(0.0, f64::max);
        Self {
            name: name.to_owned(),
            poses,
            cruise,
            period: 1.0 / route.rate(),
            route,
            limits,
        }
    }

    /// The case of `poses` fitted by `planner` (at the rate 1/[`PERIOD`], under the velocity
    /// limits of `limits`) with `fit` ([`Case::from_route`]).
    pub fn fitted(
        name: &str,
        poses: Vec<DensePose>,
        planner: Planner,
        fit: &Fit,
        limits: Limits<f64>,
    ) -> Result<Self, RouteError> {
        let planner = planner.with_rate(1.0 / PERIOD)?.with_limits(&limits)?;
        let Fitted { route, .. } = planner.fit(&poses, fit)?;
        Ok(Self::from_route(name, poses, route, limits))
    }

    /// The case of a dense scenario file (`[dense]`): its input poses, its fitted route and its
    /// limits ([`Case::from_route`]), named `name`.
    #[cfg(feature = "scenario")]
    pub fn from_scenario(name: &str, file: &std::path::Path) -> Result<Self, CompareError> {
        let scenario = crate::scenario::Scenario::from_file(file)?;
        let (Some(dense), Some(route)) = (scenario.dense(), scenario.route()) else {
            return Err(CompareError::NotDense);
        };
        Ok(Self::from_route(
            name,
            dense.input.poses.clone(),
            route.clone(),
            scenario.limits(),
        ))
    }
}

/// The shipped dense scenarios, relative to the crate's root, with their names in the table.
pub const SHIPPED: [(&str, &str); 2] = [
    ("room (NavFn-like grid path)", "scenarios/dense_room.toml"),
    (
        "parking (Hybrid-A*-like, 2 cusps)",
        "scenarios/dense_parking.toml",
    ),
];

/// The cases of the README's table: the [`SHIPPED`] scenarios under `root` (the crate's root),
/// then [`generated`].
#[cfg(feature = "scenario")]
pub fn readme_cases(root: &std::path::Path) -> Result<Vec<Case>, CompareError> {
    let mut out = Vec::new();
    for (name, file) in SHIPPED {
        out.push(Case::from_scenario(name, &root.join(file))?);
    }
    out.extend(generated()?);
    Ok(out)
}

/// What one run measured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// The largest distance of the cart from the input polyline \[m\], over the samples up to
    /// arrival (all of them without arrival).
    pub max_deviation: f64,
    /// The root mean square of the same distances \[m\].
    pub rms_deviation: f64,
    /// The follower's arrival time by its own rule \[s\], `None` if it did not arrive.
    pub time_to_goal: Option<f64>,
    /// The time from which the cart stays within [`GOAL_TOLERANCE`] of the last input pose to
    /// the end of the run \[s\] (the first sample of the last stretch of samples within it),
    /// `None` if the last sample is not within it.
    pub time_within_tolerance: Option<f64>,
    /// The distance of the final pose (the end of the run) from the last input pose \[m\].
    pub position_error: f64,
    /// |θ − θ_goal| at the end of the run, wrapped, with θ_goal the heading of the fitted
    /// path's goal (the last pose's, given or derived) \[rad\].
    pub heading_error: f64,
}

/// Both followers on one [`Case`].
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The case's name.
    pub name: String,
    /// The input polyline.
    pub polyline: Vec<(f64, f64)>,
    /// The fitted route the sequencer followed.
    pub route: Route,
    /// The sequencer's run (default rules, on the fitted path).
    pub ours: Outcome,
    /// The pure-pursuit run (on the input polyline).
    pub pursuit: Outcome,
    /// The sequencer's figures.
    pub ours_figures: Figures,
    /// The pure-pursuit figures.
    pub pursuit_figures: Figures,
}

/// Why a comparison could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    /// The scenario file could not be read.
    #[cfg(feature = "scenario")]
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    /// The scenario file has no `[dense]` path.
    #[error("the scenario has no [dense] path")]
    NotDense,
    /// The planner or the fit refused.
    #[error(transparent)]
    Route(#[from] RouteError),
    /// The fitted path did not validate.
    #[error(transparent)]
    Path(#[from] PathError),
    /// The sequencer's configuration was refused.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The simulator refused.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The pursuit follower refused the polyline.
    #[error(transparent)]
    Pursuit(#[from] PursuitError),
}

/// Distance from `p` to the segment `a`–`b` \[m\].
fn to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let u = super::project(a, b, p);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy)
}

/// The distance from `p` to the polyline through `points` \[m\] (to its one point if it has
/// one).
#[must_use]
pub fn distance_to_polyline(p: (f64, f64), points: &[(f64, f64)]) -> f64 {
    match points {
        [] => f64::INFINITY,
        [a] => super::dist(*a, p),
        _ => points
            .windows(2)
            .map(|w| to_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// The figures of `run` against the input `polyline` and the goal pose `goal`.
#[must_use]
pub fn figures(run: &Outcome, polyline: &[(f64, f64)], goal: Pose<f64>) -> Figures {
    let until = run.arrival_time.unwrap_or(f64::INFINITY);
    let distances: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.t <= until)
        .map(|s| distance_to_polyline((s.pose.x, s.pose.y), polyline))
        .collect();
    let n = distances.len().max(1) as f64;
    let q = run.final_pose();
    let within = |p: &Pose<f64>| (p.x - goal.x).hypot(p.y - goal.y) <= GOAL_TOLERANCE;
    let outside = run.samples.iter().rposition(|s| !within(&s.pose));
    let time_within_tolerance = match outside {
        None => run.samples.first().map(|s| s.t),
        Some(k) => run.samples.get(k + 1).map(|s| s.t),
    };
    Figures {
        max_deviation: distances.iter().copied().fold(0.0, f64::max),
        rms_deviation: (distances.iter().map(|d| d * d).sum::<f64>() / n).sqrt(),
        time_to_goal: run.arrival_time,
        time_within_tolerance,
        position_error: (q.x - goal.x).hypot(q.y - goal.y),
        heading_error: wrap_angle(q.theta - goal.theta).abs(),
    }
}

/// Both followers on `case`: the sequencer (`Config::default()`, the case's limits) on the
/// fitted route and [`PurePursuit`] (the case's cruise speed and limits) on the input polyline,
/// both from the route's first pose (the first input pose, with the heading the fit gave it),
/// for [`TIME_FACTOR`]·length/cruise + [`TIME_MARGIN`] seconds, sampled at the case's period.
pub fn compare(case: &Case) -> Result<Comparison, CompareError> {
    let polyline: Vec<(f64, f64)> = case.poses.iter().map(|p| (p.x, p.y)).collect();
    let route = &case.route;
    let start = route.waypoints().first().map_or(route.goal(), |w| w.pose);
    let goal = route.goal();
    let settings = Settings::sampled(case.period)
        .for_duration(TIME_FACTOR * route.length() / case.cruise + TIME_MARGIN);
    let ours = OwnedSequencer::new(route.clone().into_path()?, Config::default())?
        .with_limits(case.limits);
    let pursuit = PurePursuit::new(&polyline, case.cruise)?.with_limits(case.limits);
    let ours = sim::run(ours, start, &settings)?;
    let pursuit = sim::run(pursuit, start, &settings)?;
    let ours_figures = figures(&ours, &polyline, goal);
    let pursuit_figures = figures(&pursuit, &polyline, goal);
    Ok(Comparison {
        name: case.name.clone(),
        polyline,
        route: route.clone(),
        ours,
        pursuit,
        ours_figures,
        pursuit_figures,
    })
}

/// The README's table of `comparisons`, as markdown: a header, then two rows per case (the
/// sequencer's, then the pursuit's), each figure rounded as printed.
#[must_use]
pub fn table(comparisons: &[Comparison]) -> String {
    let mut out = String::from(
        "| Path | Follower | Max deviation [m] | RMS deviation [m] | Arrival [s] | \
         Within 0.25 m from [s] | Final position error [m] | Final heading error [rad] |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for c in comparisons {
        for (follower, f) in [
            ("sequencer, fitted path", &c.ours_figures),
            ("pure pursuit, L = 0.6 m", &c.pursuit_figures),
        ] {
            let seconds = |t: Option<f64>| t.map_or_else(|| "—".to_owned(), |t| format!("{t:.2}"));
            let (time, within) = (seconds(f.time_to_goal), seconds(f.time_within_tolerance));
            out.push_str(&format!(
                "| {} | {follower} | {:.4} | {:.4} | {time} | {within} | {:.1e} | {:.1e} |\n",
                c.name, f.max_deviation, f.rms_deviation, f.position_error, f.heading_error
            ));
        }
    }
    out
}

/// The gains of the generated cases: γ = 2, k = 2 s⁻¹, the README's.
fn gains() -> Gains<f64> {
    // Finite and > 0.
    Gains::new(2.0, 2.0).unwrap_or_else(|_| unreachable!("γ = 2, k = 2 are valid gains"))
}

/// The limits of the generated cases: |v| ≤ 0.5 m/s, |ω| ≤ 1.5 rad/s, |dv/dt| ≤ 1 m/s².
#[must_use]
pub fn generated_limits() -> Limits<f64> {
    Limits::none()
        .with_v_max(0.5)
        .and_then(|l| l.with_omega_max(1.5))
        .and_then(|l| l.with_accel_max(1.0))
        .unwrap_or_else(|_| unreachable!("finite positive limits"))
}

/// The poses of a unicycle driven from `start` through `pieces` of (direction ±1, curvature
/// \[1/m\], length \[m\]), every `spacing` \[m\] of arc length, each with the heading the cart
/// faces, the positions moved by noise uniform in ±`noise` \[m\] (ChaCha8 seeded with `seed`).
#[must_use]
pub fn driven(
    start: Pose<f64>,
    pieces: &[(f64, f64, f64)],
    spacing: f64,
    noise: f64,
    seed: u64,
) -> Vec<DensePose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let jitter = Uniform::new_inclusive(-noise, noise).ok();
    let mut draw = || jitter.as_ref().map_or(0.0, |u| u.sample(&mut rng));
    let mut q = start;
    let mut out = vec![DensePose::from(q)];
    for &(dir, kappa, length) in pieces {
        let steps = (length / spacing).round().max(1.0) as usize;
        let ds = length / steps as f64;
        for _ in 0..steps {
            let u = crate::pose::Command {
                v: dir * ds,
                omega: dir * kappa * ds,
            };
            q = q.advance(u, 1.0);
            out.push(DensePose::new(q.x + draw(), q.y + draw()).with_heading(q.theta));
        }
    }
    out
}

/// A grid planner's staircase: unit moves on a grid of `cell` \[m\] from (0, 0), `moves` of
/// (dx, dy) in cells, every cell centre a pose without heading (NavFn-like).
#[must_use]
pub fn staircase(cell: f64, moves: &[(i32, i32)]) -> Vec<DensePose> {
    let (mut i, mut j) = (0_i32, 0_i32);
    let mut out = vec![DensePose::new(0.0, 0.0)];
    for &(di, dj) in moves {
        i += di;
        j += dj;
        out.push(DensePose::new(cell * f64::from(i), cell * f64::from(j)));
    }
    out
}

/// The generated cases of the table: an S-curve sampled every 2 cm with ±2 mm noise, a grid
/// staircase of 5 cm cells (fitted at 6 cm, 1.2 cells, as tests/common/dense.rs fits
/// staircases), and a three-point turn with two cusps, under [`generated_limits`], r_min =
/// 0.5 m, v_cruise = 0.5 m/s, ε = 2.5 cm (so that 0.5 m/s is resolved at 50 Hz), the default
/// fit otherwise.
pub fn generated() -> Result<Vec<Case>, RouteError> {
    // ε = 2.5 cm: at 50 Hz the planner caps every speed at ε/(2h) (proofs/route.md §11), so
    // the default ε = r_min/100 = 5 mm would hold both followers to 0.125 m/s.
    let planner = Planner::new(0.5, 0.5, gains())?.with_eps(0.025)?;
    let s_curve = driven(
        Pose::new(0.0, 0.0, 0.0),
        &[
            (1.0, 0.0, 0.5),
            (1.0, 1.0, FRAC_PI_2),
            (1.0, -1.0, FRAC_PI_2),
            (1.0, 0.0, 0.5),
        ],
        0.02,
        0.002,
        27,
    );
    // Right and up, as a grid search gives a line of slope 1/2, then a gentler bend.
    let moves: Vec<(i32, i32)> = (0..60)
        .map(|i| if i % 3 == 2 { (0, 1) } else { (1, 0) })
        .chain((0..40).map(|i| if i % 2 == 1 { (0, 1) } else { (1, 0) }))
        .collect();
    let stairs = staircase(0.05, &moves);
    let turn = driven(
        Pose::new(0.0, 0.0, 0.0),
        &[
            (1.0, 0.0, 0.8),
            (1.0, 1.25, 0.8),
            (-1.0, -1.25, 0.6),
            (-1.0, 0.0, 0.3),
            (1.0, 0.0, 1.0),
        ],
        0.02,
        0.0,
        0,
    );
    let fit = Fit::new();
    Ok(vec![
        Case::fitted(
            "S-curve, 2 cm, ±2 mm noise",
            s_curve,
            planner,
            &fit,
            generated_limits(),
        )?,
        Case::fitted(
            "grid staircase, 5 cm cells",
            stairs,
            planner,
            &fit.with_tolerance(0.06)?,
            generated_limits(),
        )?,
        Case::fitted(
            "three-point turn, 2 cusps",
            turn,
            planner,
            &fit,
            generated_limits(),
        )?,
    ])
}
