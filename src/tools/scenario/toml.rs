//! The TOML reader: [`Scenario::from_toml`], one function per table, each error naming the field
//! at fault (the schema is the module documentation of [`super`]).

use crate::law::{Gains, GainsError};
use crate::limits::Limits;
use crate::path::{Path, Waypoint};
use crate::pose::Pose;
use std::path::Path as FsPath;

use crate::route::{Fit, Fitted, Planner, Route, RouteError, RoutePose};
use crate::sequencer::{Config, ProfileFrom, Sequencer, SpeedScale, TerminalLaw};
use crate::sim::{Mode, Noise, Settings};
use crate::sweep::Sweep;

use super::checks::range;
use super::error::{path_error, route_field};
use super::fields::{Fields, syntax};
use super::names::{LIMITS, MODE, POSE_FORMAT, PROFILE_FROM, TERMINAL};
use super::poses::{PoseFormat, read_pose_file};
use super::{
    Dense, MAX_STEPS, MAX_TEXT_BYTES, MAX_WAYPOINTS, Result, STEP_COUNT_RTOL, Scenario,
    ScenarioError, Target,
};

/// The `kind` of a `[planner]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PlannerKind {
    /// `"dubins"`: [`Planner::dubins`] through the `[[route]]` poses.
    Dubins,
    /// `"reeds_shepp"`: [`Planner::reeds_shepp`] through the `[[route]]` poses.
    ReedsShepp,
    /// `"fit"`: [`Planner::fit`] of the `[dense]` path.
    Fit,
}

/// The `[planner]` table, read before the gains it validates for are known.
#[derive(Debug, Clone, Copy)]
struct PlannerFields {
    kind: PlannerKind,
    radius: f64,
    cruise: f64,
    omega_max: Option<f64>,
    max_angle: Option<f64>,
    accuracy: Option<f64>,
    dwell: Option<f64>,
    min_leg_time: Option<f64>,
    lateral_accel: Option<f64>,
    rate: Option<f64>,
}

/// The `[dense]` table, read before the planner it is fitted with is built.
#[derive(Debug, Clone)]
struct DenseFields {
    file: String,
    format: Option<PoseFormat>,
    tolerance: Option<f64>,
    heading_tolerance: Option<f64>,
}

impl Scenario {
    /// Parses and validates the TOML text of a scenario.
    ///
    /// ```
    /// use sordalen::scenario::Scenario;
    /// let text = r#"
    ///     gains = { gamma = 1.35, k = 4.60 }
    ///     start = { pose = [0.0, 1.0, 1.5707963267948966] }
    ///     waypoints = [{ pose = [0.0, 0.0, 0.0] }]
    ///     simulation = { duration = 30.0, mode = "continuous", step = 0.001 }
    /// "#;
    /// let scenario = Scenario::from_toml(text)?;
    /// assert!(scenario.is_point());
    /// assert!(scenario.run()?.arrival_time.is_some());
    /// let bad = text.replace("k = 4.60", "k = nan");
    /// assert!(Scenario::from_toml(&bad).unwrap_err().to_string().starts_with("gains.k: "));
    /// # Ok::<(), sordalen::scenario::ScenarioError>(())
    /// ```
    pub fn from_toml(text: &str) -> Result<Self> {
        Self::read(text, None)
    }

    /// Parses and validates the TOML text of a scenario read from the directory `dir`: the pose
    /// file of a `[dense]` table is read relative to `dir` (an absolute path as it is). Otherwise
    /// as [`Scenario::from_toml`], which refuses a relative pose file, having no directory.
    pub fn from_toml_in(text: &str, dir: &FsPath) -> Result<Self> {
        Self::read(text, Some(dir))
    }

    /// Reads and validates the scenario file `file` ([`Scenario::from_toml_in`] of its text and
    /// its directory). A file that cannot be read, is not UTF-8 or is longer than
    /// [`MAX_TEXT_BYTES`] is a [`ScenarioError::Unreadable`] or [`ScenarioError::TooLong`].
    pub fn from_file(file: &FsPath) -> Result<Self> {
        use std::io::Read as _;
        let unreadable = |message: String| ScenarioError::Unreadable {
            file: file.display().to_string(),
            message,
        };
        let mut bytes = Vec::new();
        std::fs::File::open(file)
            .and_then(|f| f.take(MAX_TEXT_BYTES as u64 + 1).read_to_end(&mut bytes))
            .map_err(|e| unreadable(e.to_string()))?;
        if bytes.len() > MAX_TEXT_BYTES {
            return Err(ScenarioError::TooLong {
                bytes: std::fs::metadata(file).map_or(bytes.len(), |m| {
                    usize::try_from(m.len()).unwrap_or(usize::MAX)
                }),
                limit: MAX_TEXT_BYTES,
            });
        }
        let text = String::from_utf8(bytes)
            .map_err(|_| unreadable("stream did not contain valid UTF-8".to_owned()))?;
        let dir = file
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(FsPath::new("."));
        Self::read(&text, Some(dir))
    }

    /// [`Scenario::from_toml`] with the directory that pose files are read from, if known.
    fn read(text: &str, dir: Option<&FsPath>) -> Result<Self> {
        if text.len() > MAX_TEXT_BYTES {
            return Err(ScenarioError::TooLong {
                bytes: text.len(),
                limit: MAX_TEXT_BYTES,
            });
        }
        let root: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| syntax(text, &e))?;
        let root = Fields {
            name: String::new(),
            table: &root,
        };
        root.deny_unknown(
            &[
                "gains",
                "start",
                "waypoints",
                "simulation",
                "arrival",
                "limits",
                "robustness",
                "route",
                "planner",
                "dense",
            ],
            ROOT_FIELDS,
        )?;
        // First every table is read (types, unknown and missing fields), then the values are
        // checked in their ranges: this order decides which error a file with several reports.
        let g = root.table("gains")?;
        let gains_fields = GainsFields::read(&g)?;
        // A route or a dense path is planned: its first pose is the default start.
        let planned = root.table.contains_key("route") || root.table.contains_key("dense");
        let start = if planned && !root.table.contains_key("start") {
            None
        } else {
            let s = root.table("start")?;
            s.deny_unknown(&["pose"], START_FIELDS)?;
            Some(s.pose("pose")?)
        };
        let (route_poses, planner_fields) = Self::route_fields(&root)?;
        let dense_fields = read_dense(&root)?;
        let (waypoints, goal, n) = read_waypoints(&root, planned)?;
        let sim = root.table("simulation")?;
        let sim_fields = SimulationFields::read(&sim)?;

        // Ranges, in the order of the file.
        let (gains, mut config) = gains_fields.check(&g)?;
        read_arrival(&root, &mut config)?;
        let limits = read_limits(&root)?;
        let (route, dense) = match (planner_fields, dense_fields) {
            (Some(fields), Some(dense)) => {
                let (route, dense) =
                    Self::fit(&dense, dir, fields, gains, &limits, sim_fields.step)?;
                (Some(route), Some(dense))
            }
            (Some(fields), None) => (
                Some(Self::plan(
                    &route_poses,
                    fields,
                    gains,
                    &limits,
                    sim_fields.step,
                )?),
                None,
            ),
            // `route_fields` refuses a `[dense]` table without a `[planner]`.
            (None, _) => (None, None),
        };
        let target = if let Some(route) = &route {
            Target::Path {
                waypoints: route.waypoints().to_vec(),
                goal: route.goal(),
            }
        } else if waypoints.is_empty() {
            // The point law decides arrival on one sample: it has no window (proofs/noise.md §2).
            range(
                "arrival.window".to_owned(),
                config.arrival_window,
                config.arrival_window == 0.0,
                "0 for a point target",
            )?;
            Target::Point(goal)
        } else {
            Path::new(&waypoints, goal, gains).map_err(|e| path_error(e, n))?;
            Target::Path { waypoints, goal }
        };
        // A route scenario starts at the route's first pose unless `[start]` says otherwise, a
        // dense one at the fitted path's first waypoint p_1 (the first input pose, with its
        // heading as fitted).
        let start = start.unwrap_or_else(|| match &dense {
            Some(_) => route
                .as_ref()
                .and_then(|r| r.waypoints().first().map(|w| w.pose))
                .unwrap_or(goal),
            None => route_poses[0].pose,
        });
        let settings = sim_fields.check(&sim)?;
        let scenario = Self {
            gains,
            config,
            start,
            target,
            settings,
            limits,
            route,
            dense,
            robustness: None,
        };
        if let Some(path) = scenario.path() {
            Sequencer::new(path, config).map_err(|error| ScenarioError::Config { error })?;
        }
        scenario.validate()?;
        let robustness = root
            .optional_table("robustness")?
            .map(|t| Sweep::parse(&t, &scenario))
            .transpose()?;
        Ok(Self {
            robustness,
            ..scenario
        })
    }

    /// Reads the `[[route]]` poses and the `[planner]` table, if the file has them: both or
    /// neither, and never together with `[[waypoints]]`.
    /// With a `[dense]` table instead of `[[route]]`: its `[planner]` (of kind `"fit"`) and no
    /// poses; neither `[[route]]` nor `[[waypoints]]` beside it.
    fn route_fields(root: &Fields<'_>) -> Result<(Vec<RoutePose>, Option<PlannerFields>)> {
        let has_route = root.table.contains_key("route");
        let has_planner = root.table.contains_key("planner");
        if root.table.contains_key("dense") {
            if has_route {
                return Err(ScenarioError::RouteOrWaypoints {
                    field: "dense",
                    message: "give either [[route]] poses or a [dense] path, not both",
                });
            }
            if root.table.contains_key("waypoints") {
                return Err(ScenarioError::RouteOrWaypoints {
                    field: "waypoints",
                    message: "give either [[waypoints]] or a [dense] path with a [planner], not both",
                });
            }
            if !has_planner {
                return Err(ScenarioError::Missing {
                    field: "planner".to_owned(),
                });
            }
            let fields = Self::planner_fields(root)?;
            if fields.kind != PlannerKind::Fit {
                return Err(ScenarioError::RouteOrWaypoints {
                    field: "planner.kind",
                    message: "a [dense] path is fitted: kind = \"fit\"",
                });
            }
            return Ok((Vec::new(), Some(fields)));
        }
        if !has_route {
            if has_planner {
                let kind = root
                    .table
                    .get("planner")
                    .and_then(|p| p.get("kind"))
                    .and_then(toml::Value::as_str);
                if kind == Some("fit") {
                    return Err(ScenarioError::Missing {
                        field: "dense".to_owned(),
                    });
                }
                return Err(ScenarioError::RouteOrWaypoints {
                    field: "planner",
                    message: "a [planner] table needs [[route]] poses",
                });
            }
            return Ok((Vec::new(), None));
        }
        if root.table.contains_key("waypoints") {
            return Err(ScenarioError::RouteOrWaypoints {
                field: "waypoints",
                message: "give either [[waypoints]] or [[route]] with a [planner], not both",
            });
        }
        // Route poses are counted from 0, as q_0..q_m of proofs/route.md and in `RouteError`.
        let entries = root.array_of_tables_from("route", 0)?;
        if entries.len() > MAX_WAYPOINTS {
            return Err(ScenarioError::TooManyWaypoints {
                count: entries.len(),
                limit: MAX_WAYPOINTS,
            });
        }
        let mut poses = Vec::with_capacity(entries.len());
        for r in &entries {
            r.deny_unknown(&["pose", "velocity"], ROUTE_FIELDS)?;
            let mut q = RoutePose::new(r.pose("pose")?);
            if let Some(v) = r.optional_number("velocity")? {
                q = q.with_speed(v);
            }
            poses.push(q);
        }
        if poses.len() < 2 {
            return Err(ScenarioError::Route {
                field: "route".to_owned(),
                error: RouteError::TooFewPoses { count: poses.len() },
            });
        }
        if !has_planner {
            return Err(ScenarioError::Missing {
                field: "planner".to_owned(),
            });
        }
        let fields = Self::planner_fields(root)?;
        if fields.kind == PlannerKind::Fit {
            return Err(ScenarioError::RouteOrWaypoints {
                field: "planner.kind",
                message: "kind = \"fit\" fits a [dense] path; [[route]] poses are planned by \"dubins\" or \"reeds_shepp\"",
            });
        }
        Ok((poses, Some(fields)))
    }

    /// Reads the `[planner]` table: its kind and settings, each checked for its type only.
    fn planner_fields(root: &Fields<'_>) -> Result<PlannerFields> {
        let p = root.table("planner")?;
        p.deny_unknown(&PLANNER_KEYS, PLANNER_FIELDS)?;
        let kind = match p.string("kind")? {
            "dubins" => PlannerKind::Dubins,
            "reeds_shepp" => PlannerKind::ReedsShepp,
            "fit" => PlannerKind::Fit,
            other => {
                return Err(ScenarioError::Choice {
                    field: p.field("kind"),
                    value: other.to_owned(),
                    expected: "\"dubins\", \"reeds_shepp\", \"fit\"",
                });
            }
        };
        Ok(PlannerFields {
            kind,
            radius: p.number("radius")?,
            cruise: p.number("cruise")?,
            omega_max: p.optional_number("omega_max")?,
            max_angle: p.optional_number("max_angle")?,
            accuracy: p.optional_number("accuracy")?,
            dwell: p.optional_number("dwell")?,
            min_leg_time: p.optional_number("min_leg_time")?,
            lateral_accel: p.optional_number("lateral_accel")?,
            rate: p.optional_number("rate")?,
        })
    }

    /// Plans the route with the planner of `fields` for `gains` and the limits of `[limits]`
    /// (`Planner::with_limits`: the cruise speed lowered to v_max, ω_max from the limits, and the
    /// speeds planned for accel_max and alpha_max, proofs/route.md §12); the table's
    /// `omega_max`, if given, replaces the limits' ω_max for planning. The legs are resolved for
    /// the table's `rate`, by default 1/`step` of `[simulation]` (a step that is not finite
    /// and > 0 is refused later, and plans at `route::DEFAULT_RATE`).
    fn plan(
        route: &[RoutePose],
        fields: PlannerFields,
        gains: Gains<f64>,
        limits: &Limits<f64>,
        step: f64,
    ) -> Result<Route> {
        let planner = Self::planner(fields, gains, limits, step)?;
        if fields.kind == PlannerKind::ReedsShepp {
            planner.reeds_shepp(route)
        } else {
            planner.dubins(route)
        }
        .map_err(|error| ScenarioError::Route {
            field: route_field(&error),
            error,
        })
    }

    /// The planner of `fields` for `gains`, the velocity limits of `[limits]` and the rate of
    /// the table or of `step` (as [`Scenario::plan`] describes), each setting's error naming its
    /// field.
    fn planner(
        fields: PlannerFields,
        gains: Gains<f64>,
        limits: &Limits<f64>,
        step: f64,
    ) -> Result<Planner> {
        let err = |error: RouteError| ScenarioError::Route {
            field: route_field(&error),
            error,
        };
        let mut planner = Planner::new(fields.radius, fields.cruise, gains)
            .and_then(|p| p.with_limits(limits))
            .map_err(err)?;
        if let Some(w) = fields.omega_max {
            planner = planner.with_omega_max(w).map_err(err)?;
        }
        if let Some(a) = fields.max_angle {
            planner = planner.with_max_angle(a).map_err(err)?;
        }
        if let Some(e) = fields.accuracy {
            planner = planner.with_eps(e).map_err(err)?;
        }
        if let Some(t) = fields.dwell {
            planner = planner.with_stop_dwell(t).map_err(err)?;
        }
        if let Some(t) = fields.min_leg_time {
            planner = planner.with_min_leg_time(t).map_err(err)?;
        }
        if let Some(a) = fields.lateral_accel {
            planner = planner.with_lateral_accel(a).map_err(err)?;
        }
        let from_step =
            (step.is_finite() && step > 0.0 && (1.0 / step).is_finite()).then(|| 1.0 / step);
        if let Some(f) = fields.rate.or(from_step) {
            planner = planner.with_rate(f).map_err(err)?;
        }
        Ok(planner)
    }

    /// Fits the dense path of `dense` with the planner of `fields` (built as for a route,
    /// [`Scenario::planner`]) and the fit settings of the table: the pose file is read relative
    /// to `dir` ([`read_pose_file`]), and an error of the fit at an input pose names the pose's
    /// line (CSV) or entry (JSON).
    fn fit(
        dense: &DenseFields,
        dir: Option<&FsPath>,
        fields: PlannerFields,
        gains: Gains<f64>,
        limits: &Limits<f64>,
        step: f64,
    ) -> Result<(Route, Dense)> {
        let planner = Self::planner(fields, gains, limits, step)?;
        let setting = |field: &str, error: RouteError| match error {
            RouteError::Setting { value, range, .. } => ScenarioError::OutOfRange {
                field: format!("dense.{field}"),
                value,
                range,
            },
            error => ScenarioError::Route {
                field: format!("dense.{field}"),
                error,
            },
        };
        let mut fit = Fit::new();
        if let Some(t) = dense.tolerance {
            fit = fit.with_tolerance(t).map_err(|e| setting("tolerance", e))?;
        }
        if let Some(h) = dense.heading_tolerance {
            fit = fit
                .with_heading_tolerance(h)
                .map_err(|e| setting("heading_tolerance", e))?;
        }
        let name = dense.file.as_str();
        let given = FsPath::new(name);
        let file = if given.is_absolute() {
            given.to_path_buf()
        } else if let Some(dir) = dir {
            dir.join(given)
        } else {
            return Err(ScenarioError::PoseFileUnreadable {
                file: name.to_owned(),
                message: "a relative path is read from the scenario file's directory, which a \
                          text alone does not have (load it with Scenario::from_file or \
                          Scenario::from_toml_in)"
                    .to_owned(),
            });
        };
        let format = match dense.format.or_else(|| PoseFormat::of_file(given)) {
            Some(format) => format,
            None => {
                return Err(ScenarioError::Missing {
                    field: "dense.format (the file name ends neither in .csv nor in .json)"
                        .to_owned(),
                });
            }
        };
        let input = read_pose_file(&file, name, format)?;
        let Fitted { route, report } =
            planner
                .fit(&input.poses, &fit)
                .map_err(|error| match fit_index(&error) {
                    Some(index) => ScenarioError::Fit {
                        file: name.to_owned(),
                        at: input.location(index),
                        index,
                        error,
                    },
                    None => ScenarioError::Route {
                        field: match error {
                            // The fit's own settings are the `[dense]` table's.
                            RouteError::Setting {
                                field: key @ ("tolerance" | "heading_tolerance"),
                                ..
                            } => format!("dense.{key}"),
                            RouteError::Setting { .. } => route_field(&error),
                            _ => "dense.file".to_owned(),
                        },
                        error,
                    },
                })?;
        Ok((
            route,
            Dense {
                file: dense.file.clone(),
                input,
                fit,
                report,
            },
        ))
    }
}

/// Reads the optional `[dense]` table: `file` (a string), `format` (`"csv"` or `"json"`,
/// optional), `tolerance` and `heading_tolerance` (numbers, optional; their ranges are the fit's,
/// checked when the planner is built).
fn read_dense(root: &Fields<'_>) -> Result<Option<DenseFields>> {
    let Some(d) = root.optional_table("dense")? else {
        return Ok(None);
    };
    d.deny_unknown(
        &["file", "format", "tolerance", "heading_tolerance"],
        DENSE_FIELDS,
    )?;
    Ok(Some(DenseFields {
        file: d.string("file")?.to_owned(),
        format: d.optional_choice("format", &POSE_FORMAT)?,
        tolerance: d.optional_number("tolerance")?,
        heading_tolerance: d.optional_number("heading_tolerance")?,
    }))
}

/// The input pose (counted from 0) that an error of the fit names, if it names one.
fn fit_index(error: &RouteError) -> Option<usize> {
    match *error {
        // The fit's `NoPath` names the input pose it could not get past within the tolerance.
        RouteError::NonFinite { index, .. } | RouteError::NoPath { index } => Some(index),
        _ => None,
    }
}

/// The `[gains]` table as read, before its ranges are checked.
struct GainsFields {
    gamma: f64,
    k: f64,
    lambda_start: f64,
    overrun: f64,
    profile_from: ProfileFrom,
    terminal: TerminalLaw,
    stop_speed: f64,
    speed_scale: SpeedScale<f64>,
}

impl GainsFields {
    /// Reads the `[gains]` table `g`: γ and k, and the sequencer's settings, each defaulting to
    /// [`Config::default`]'s (λ and ℑ to 1).
    fn read(g: &Fields<'_>) -> Result<Self> {
        g.deny_unknown(
            &[
                "gamma",
                "k",
                "lambda_start",
                "overrun",
                "profile_from",
                "terminal",
                "stop_speed",
                "speed_scale",
            ],
            GAINS_FIELDS,
        )?;
        let gamma = g.number("gamma")?;
        let k = g.number("k")?;
        let lambda_start = g.optional_number("lambda_start")?.unwrap_or(1.0);
        let overrun = g.optional_number("overrun")?.unwrap_or(1.0);
        let defaults = Config::<f64>::default();
        let profile_from = g
            .optional_choice("profile_from", &PROFILE_FROM)?
            .unwrap_or(defaults.profile_from);
        let terminal = g
            .optional_choice("terminal", &TERMINAL)?
            .unwrap_or(defaults.terminal);
        let stop_speed = g
            .optional_number("stop_speed")?
            .unwrap_or(defaults.stop_speed);
        let speed_scale = g.speed_scale("speed_scale", defaults.speed_scale)?;
        Ok(Self {
            gamma,
            k,
            lambda_start,
            overrun,
            profile_from,
            terminal,
            stop_speed,
            speed_scale,
        })
    }

    /// The gains ([`Gains::new`]) and the sequencer configuration with the default arrival
    /// tolerances, each value checked in its range.
    fn check(self, g: &Fields<'_>) -> Result<(Gains<f64>, Config<f64>)> {
        let gains = Gains::new(self.gamma, self.k).map_err(|error| ScenarioError::Gains {
            field: match error {
                GainsError::Gamma { .. } => "gains.gamma",
                GainsError::K { .. } => "gains.k",
            },
            error,
        })?;
        let (lambda_start, overrun, stop_speed) =
            (self.lambda_start, self.overrun, self.stop_speed);
        range(
            g.field("lambda_start"),
            lambda_start,
            lambda_start > 0.0,
            "> 0",
        )?;
        range(g.field("overrun"), overrun, overrun >= 0.0, ">= 0")?;
        range(g.field("stop_speed"), stop_speed, stop_speed >= 0.0, ">= 0")?;
        let defaults = Config::<f64>::default();
        let config = Config {
            lambda_start,
            overrun,
            profile_from: self.profile_from,
            terminal: self.terminal,
            stop_speed,
            speed_scale: self.speed_scale,
            arrival_distance: defaults.arrival_distance,
            arrival_heading: defaults.arrival_heading,
            arrival_window: defaults.arrival_window,
        };
        Ok((gains, config))
    }
}

/// Reads the `[[waypoints]]` entries (none for a route or a dense path, `planned`):
/// p_1..p_{n−1} with their speeds, accuracies and dwells, the goal p_n (a pose only), and n.
fn read_waypoints(
    root: &Fields<'_>,
    planned: bool,
) -> Result<(Vec<Waypoint<f64>>, Pose<f64>, usize)> {
    let entries = if planned {
        Vec::new()
    } else {
        root.array_of_tables("waypoints")?
    };
    let n = entries.len();
    if n == 0 && !planned {
        return Err(ScenarioError::NoWaypoints);
    }
    if n > MAX_WAYPOINTS {
        return Err(ScenarioError::TooManyWaypoints {
            count: n,
            limit: MAX_WAYPOINTS,
        });
    }
    let mut waypoints = Vec::with_capacity(n.saturating_sub(1));
    let mut goal = Pose::default();
    for (j, w) in entries.iter().enumerate() {
        let index = j + 1;
        w.deny_unknown(&["pose", "velocity", "accuracy", "dwell"], WAYPOINT_FIELDS)?;
        let pose = w.pose("pose")?;
        if index == n {
            for key in ["velocity", "accuracy", "dwell"] {
                if w.table.contains_key(key) {
                    return Err(ScenarioError::PoseOnly {
                        field: w.field(key),
                        index,
                    });
                }
            }
            goal = pose;
        } else {
            let v = w.number("velocity")?;
            let eps = w.number("accuracy")?;
            let dwell = w.optional_number("dwell")?.unwrap_or(0.0);
            waypoints.push(Waypoint::new(pose, v, eps).with_dwell(dwell));
        }
    }
    Ok((waypoints, goal, n))
}

/// The `[simulation]` table as read, before its ranges are checked.
struct SimulationFields<'a> {
    duration: f64,
    mode: &'a str,
    step: f64,
    noise: Option<Noise>,
}

impl<'a> SimulationFields<'a> {
    /// Reads the `[simulation]` table `sim`, with its optional `noise`.
    fn read(sim: &Fields<'a>) -> Result<Self> {
        sim.deny_unknown(&["duration", "mode", "step", "noise"], SIMULATION_FIELDS)?;
        let duration = sim.number("duration")?;
        let mode = sim.string("mode")?;
        let step = sim.number("step")?;
        let noise = match sim.optional_table("noise")? {
            None => None,
            Some(t) => {
                t.deny_unknown(&["seed", "position", "heading"], NOISE_FIELDS)?;
                Some(Noise {
                    seed: t.seed("seed")?,
                    position: t.number("position")?,
                    heading: t.number("heading")?,
                })
            }
        };
        Ok(Self {
            duration,
            mode,
            step,
            noise,
        })
    }

    /// The simulator's settings: the duration, the mode and its step, the step count within
    /// [`MAX_STEPS`], and the noise (sampled mode only), each checked in its range.
    fn check(self, sim: &Fields<'_>) -> Result<Settings> {
        let Self {
            duration,
            mode,
            step,
            noise,
        } = self;
        range(sim.field("duration"), duration, duration > 0.0, "> 0")?;
        let mode = MODE
            .value(mode)
            .ok_or_else(|| ScenarioError::Choice {
                field: sim.field("mode"),
                value: mode.to_owned(),
                expected: MODE.expected,
            })?
            .with_step(step);
        range(sim.field("step"), step, step > 0.0, "> 0")?;
        let steps = duration / step;
        if steps > MAX_STEPS * (1.0 + STEP_COUNT_RTOL) {
            return Err(ScenarioError::TooManySteps {
                steps,
                limit: MAX_STEPS,
            });
        }
        if let Some(noise) = noise {
            if matches!(mode, Mode::Continuous { .. }) {
                return Err(ScenarioError::NoiseNeedsSampled);
            }
            let p = noise.position;
            let h = noise.heading;
            range(sim.field("noise.position"), p, p >= 0.0, ">= 0")?;
            range(sim.field("noise.heading"), h, h >= 0.0, ">= 0")?;
        }
        Ok(Settings {
            duration,
            mode,
            noise,
        })
    }
}

/// Reads the optional `[arrival]` table into `config`'s arrival tolerances, each checked in its
/// range (the defaults stay where the table gives none).
fn read_arrival(root: &Fields<'_>, config: &mut Config<f64>) -> Result<()> {
    if let Some(a) = root.optional_table("arrival")? {
        a.deny_unknown(&["distance", "heading", "window"], ARRIVAL_FIELDS)?;
        if let Some(w) = a.optional_number("window")? {
            range(a.field("window"), w, w >= 0.0, ">= 0")?;
            config.arrival_window = w;
        }
        if let Some(d) = a.optional_number("distance")? {
            range(a.field("distance"), d, d > 0.0, "> 0")?;
            config.arrival_distance = d;
        }
        if let Some(h) = a.optional_number("heading")? {
            range(a.field("heading"), h, h > 0.0, "> 0")?;
            config.arrival_heading = h;
        }
    }
    Ok(())
}

/// Reads the optional `[limits]` table: each limit finite and > 0 ([`Limits::none`] without it).
fn read_limits(root: &Fields<'_>) -> Result<Limits<f64>> {
    let mut limits = Limits::none();
    if let Some(l) = root.optional_table("limits")? {
        l.deny_unknown(&LIMITS.map(|(key, _, _)| key), LIMITS_FIELDS)?;
        for (key, set, _) in LIMITS {
            let Some(x) = l.optional_number(key)? else {
                continue;
            };
            // The setter's check (finite and > 0, `real::positive`) is the range check here.
            limits = set(limits, x).map_err(|_| ScenarioError::OutOfRange {
                field: l.field(key),
                value: x,
                range: "> 0",
            })?;
        }
    }
    Ok(limits)
}

const ROOT_FIELDS: &str =
    "gains, start, waypoints, route, planner, dense, simulation, arrival, limits, robustness";
const ROUTE_FIELDS: &str = "pose, velocity";
const PLANNER_KEYS: [&str; 10] = [
    "kind",
    "radius",
    "cruise",
    "omega_max",
    "max_angle",
    "accuracy",
    "dwell",
    "min_leg_time",
    "lateral_accel",
    "rate",
];
const PLANNER_FIELDS: &str = "kind, radius, cruise, omega_max, max_angle, accuracy, dwell, min_leg_time, lateral_accel, rate";
const DENSE_FIELDS: &str = "file, format, tolerance, heading_tolerance";

const ARRIVAL_FIELDS: &str = "distance, heading, window";
const LIMITS_FIELDS: &str = "v_max, omega_max, accel_max, alpha_max";
const GAINS_FIELDS: &str =
    "gamma, k, lambda_start, overrun, profile_from, terminal, stop_speed, speed_scale";
const START_FIELDS: &str = "pose";
const WAYPOINT_FIELDS: &str = "pose, velocity, accuracy, dwell";
const SIMULATION_FIELDS: &str = "duration, mode, step, noise";
const NOISE_FIELDS: &str = "seed, position, heading";
