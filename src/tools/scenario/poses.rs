//! The pose files of a `[dense]` scenario: a dense path read from CSV `x,y[,theta]` or from JSON
//! shaped like a ROS `nav_msgs/Path` message ([`read_pose_file`]), each error naming the file,
//! the line (CSV) or the entry `poses[i]` (JSON), and the field.
//!
//! CSV: one pose a line, `x,y` or `x,y,theta` (metres, metres, radians), every line with the same
//! number of fields; an optional header line `x,y`, `x,y,theta` or `x,y,yaw` first (any case; a
//! byte-order mark before it is dropped); blank lines and everything after a `#` are ignored. JSON: an object with an array `poses`, each entry
//! `{"pose": {"position": {"x": .., "y": ..}, "orientation": {"x": .., "y": .., "z": .., "w": ..}}}`;
//! `header`, `stamp`, `position.z` and any other key are ignored, and an entry without
//! `orientation` has no heading. The heading of a quaternion q = (x, y, z, w) is its yaw,
//! atan2(2(wz + xy), w² + x² − y² − z²): for a unit quaternion that is
//! atan2(2(wz + xy), 1 − 2(y² + z²)), and it is unchanged by scaling q, so a quaternion whose norm
//! is within [`QUATERNION_NORM_TOL`] of 1 (a serialiser's rounding) gives the yaw of its
//! normalised form. A quaternion of norm 0 or farther from 1 is rejected, naming
//! `poses[i].pose.orientation`. An identity quaternion is the heading 0 like any other: a planner
//! that publishes identity orientations (nav2's NavFn does, for every pose but the last) gives
//! headings that the fit finds inconsistent with the positions and derives anew
//! ([`Planner::fit`](crate::route::Planner::fit)).
//!
//! Every coordinate is finite with |x|, |y| ≤ [`MAX_COORDINATE`]; every heading finite, taken
//! modulo 2π in (−π, π]; a file has at most [`MAX_TEXT_BYTES`] bytes and
//! [`MAX_WAYPOINTS`] poses.

use std::path::Path as FsPath;

use crate::pose::wrap_angle;
use crate::route::DensePose;

use super::{MAX_COORDINATE, MAX_TEXT_BYTES, MAX_WAYPOINTS, Result, ScenarioError};

/// A quaternion's norm may differ from 1 by this much and still give a heading (the yaw of the
/// normalised quaternion); farther from 1 it is rejected. 1 % is far above the rounding of any
/// serialiser (six significant digits give 1e-6) and far below a quaternion that is not a
/// rotation.
pub const QUATERNION_NORM_TOL: f64 = 0.01;

/// The format of a pose file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PoseFormat {
    /// CSV `x,y[,theta]`.
    Csv,
    /// JSON shaped like `nav_msgs/Path`.
    NavPath,
}

impl PoseFormat {
    /// The format of a file by its extension: `.csv` or `.json` (any case); `None` otherwise.
    #[must_use]
    pub fn of_file(file: &FsPath) -> Option<Self> {
        let ext = file.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "csv" => Some(Self::Csv),
            "json" => Some(Self::NavPath),
            _ => None,
        }
    }
}

/// The poses of a pose file, and where each was read, for the errors that name an input pose.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFile {
    /// The poses, in the order of the file, counted from 0.
    pub poses: Vec<DensePose>,
    /// For a CSV file the 1-based line of each pose; empty for JSON, whose pose i is `poses[i]`.
    lines: Vec<usize>,
}

impl PoseFile {
    /// Where input pose `index` (0-based) was read: `line L` (CSV) or `poses[index]` (JSON).
    #[must_use]
    pub fn location(&self, index: usize) -> String {
        match self.lines.get(index) {
            Some(line) => format!("line {line}"),
            None => format!("poses[{index}]"),
        }
    }
}

/// Reads the pose file `file` in `format`; `name` is the file as the scenario names it, for the
/// errors ([`ScenarioError::PoseFile`], [`ScenarioError::PoseFileUnreadable`]).
pub(super) fn read_pose_file(file: &FsPath, name: &str, format: PoseFormat) -> Result<PoseFile> {
    use std::io::Read as _;
    let unreadable = |message: String| ScenarioError::PoseFileUnreadable {
        file: name.to_owned(),
        message,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(file)
        .and_then(|f| f.take(MAX_TEXT_BYTES as u64 + 1).read_to_end(&mut bytes))
        .map_err(|e| unreadable(format!("cannot read {}: {e}", file.display())))?;
    if bytes.len() > MAX_TEXT_BYTES {
        return Err(unreadable(format!(
            "more than the limit of {MAX_TEXT_BYTES} bytes"
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        unreadable(format!(
            "not UTF-8 (at byte {})",
            e.utf8_error().valid_up_to()
        ))
    })?;
    match format {
        PoseFormat::Csv => read_csv(&text, name),
        PoseFormat::NavPath => read_nav_path(&text, name),
    }
}

/// The error at `at` (`line 7, y` or `poses[3].pose.position.x`) of the file `name`.
fn bad(name: &str, at: String, message: String) -> ScenarioError {
    ScenarioError::PoseFile {
        file: name.to_owned(),
        at,
        message,
    }
}

/// A coordinate: finite and |value| ≤ [`MAX_COORDINATE`].
fn coordinate(name: &str, at: impl Fn() -> String, x: f64) -> Result<f64> {
    if !x.is_finite() {
        return Err(bad(name, at(), format!("{x:?} is not a finite number")));
    }
    if x.abs() > MAX_COORDINATE {
        return Err(bad(
            name,
            at(),
            format!("{x:?} is out of range (|value| <= 1e12 m)"),
        ));
    }
    Ok(x)
}

/// A file with no pose, or with too many.
fn count(name: &str, n: usize) -> Result<()> {
    if n == 0 {
        return Err(ScenarioError::PoseFileUnreadable {
            file: name.to_owned(),
            message: "no poses".to_owned(),
        });
    }
    if n > MAX_WAYPOINTS {
        return Err(ScenarioError::PoseFileUnreadable {
            file: name.to_owned(),
            message: format!("{n} poses exceed the limit of {MAX_WAYPOINTS}"),
        });
    }
    Ok(())
}

/// The CSV reader (module documentation): `text` of the file `name`.
pub(super) fn read_csv(text: &str, name: &str) -> Result<PoseFile> {
    const FIELDS: [&str; 3] = ["x", "y", "theta"];
    let mut poses = Vec::new();
    let mut lines = Vec::new();
    // The number of fields of every line, fixed by the header or the first pose.
    let mut width: Option<usize> = None;
    // A byte-order mark, as spreadsheet programs write one, is not part of the first field.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let cells: Vec<&str> = content.split(',').map(str::trim).collect();
        if width.is_none() && poses.is_empty() {
            let lower: Vec<String> = cells.iter().map(|c| c.to_ascii_lowercase()).collect();
            if lower == ["x", "y"] || lower == ["x", "y", "theta"] || lower == ["x", "y", "yaw"] {
                width = Some(cells.len());
                continue;
            }
        }
        let expected = *width.get_or_insert(cells.len());
        if cells.len() != expected || !(2..=3).contains(&cells.len()) {
            let wanted = if (2..=3).contains(&expected) {
                format!("{expected} fields ({})", FIELDS[..expected].join(","))
            } else {
                "2 or 3 fields (x,y or x,y,theta)".to_owned()
            };
            return Err(bad(
                name,
                format!("line {line}"),
                format!("expected {wanted}, found {}", cells.len()),
            ));
        }
        let mut values = [0.0; 3];
        for (j, cell) in cells.iter().enumerate() {
            let at = || format!("line {line}, {}", FIELDS[j]);
            let x: f64 = cell
                .parse()
                .map_err(|_| bad(name, at(), format!("{cell:?} is not a number")))?;
            values[j] = if j < 2 {
                coordinate(name, at, x)?
            } else if x.is_finite() {
                wrap_angle(x)
            } else {
                return Err(bad(name, at(), format!("{x:?} is not a finite number")));
            };
        }
        let pose = DensePose::new(values[0], values[1]);
        poses.push(if cells.len() == 3 {
            pose.with_heading(values[2])
        } else {
            pose
        });
        lines.push(line);
        if poses.len() > MAX_WAYPOINTS {
            break;
        }
    }
    count(name, poses.len())?;
    Ok(PoseFile { poses, lines })
}

/// The JSON type of a value, in words.
fn json_kind(v: &serde_json::Value) -> &'static str {
    match v {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

/// The object `v` at `at` of the file `name`, else an error naming it.
fn object<'v>(
    name: &str,
    v: &'v serde_json::Value,
    at: &str,
) -> Result<&'v serde_json::Map<String, serde_json::Value>> {
    match v {
        serde_json::Value::Object(m) => Ok(m),
        other => Err(bad(
            name,
            at.to_owned(),
            format!("expected an object, found {}", json_kind(other)),
        )),
    }
}

/// The `nav_msgs/Path` reader (module documentation): `text` of the file `name`.
pub(super) fn read_nav_path(text: &str, name: &str) -> Result<PoseFile> {
    use serde_json::Value;
    let root: Value = serde_json::from_str(text).map_err(|e| {
        bad(
            name,
            format!("line {}, column {}", e.line(), e.column()),
            format!("not JSON: {e}")
                .split(" at line ")
                .next()
                .unwrap_or("not JSON")
                .to_owned(),
        )
    })?;
    let Value::Object(root) = &root else {
        return Err(bad(
            name,
            "the top level".to_owned(),
            format!(
                "expected an object with an array \"poses\" (nav_msgs/Path), found {}",
                json_kind(&root)
            ),
        ));
    };
    let entries = match root.get("poses") {
        None => {
            return Err(bad(
                name,
                "poses".to_owned(),
                "missing (required)".to_owned(),
            ));
        }
        Some(Value::Array(a)) => a,
        Some(other) => {
            return Err(bad(
                name,
                "poses".to_owned(),
                format!("expected an array, found {}", json_kind(other)),
            ));
        }
    };
    count(name, entries.len())?;
    let number = |m: &serde_json::Map<String, Value>, at: &str, key: &str| -> Result<f64> {
        let at = format!("{at}.{key}");
        match m.get(key) {
            None => Err(bad(name, at, "missing (required)".to_owned())),
            Some(Value::Number(n)) => n
                .as_f64()
                .ok_or_else(|| bad(name, at, format!("{n} is not an f64"))),
            Some(other) => Err(bad(
                name,
                at,
                format!("expected a number, found {}", json_kind(other)),
            )),
        }
    };
    let mut poses = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let at = format!("poses[{i}]");
        let stamped = object(name, entry, &at)?;
        let at = format!("{at}.pose");
        let pose = object(
            name,
            stamped
                .get("pose")
                .ok_or_else(|| bad(name, at.clone(), "missing (required)".to_owned()))?,
            &at,
        )?;
        let at_p = format!("{at}.position");
        let position = object(
            name,
            pose.get("position")
                .ok_or_else(|| bad(name, at_p.clone(), "missing (required)".to_owned()))?,
            &at_p,
        )?;
        let x = number(position, &at_p, "x")?;
        let x = coordinate(name, || format!("{at_p}.x"), x)?;
        let y = number(position, &at_p, "y")?;
        let y = coordinate(name, || format!("{at_p}.y"), y)?;
        let mut dense = DensePose::new(x, y);
        if let Some(o) = pose.get("orientation") {
            let at_o = format!("{at}.orientation");
            let o = object(name, o, &at_o)?;
            let q = [
                number(o, &at_o, "x")?,
                number(o, &at_o, "y")?,
                number(o, &at_o, "z")?,
                number(o, &at_o, "w")?,
            ];
            dense = dense.with_heading(yaw(q).map_err(|message| bad(name, at_o, message))?);
        }
        poses.push(dense);
    }
    Ok(PoseFile {
        poses,
        lines: Vec::new(),
    })
}

/// The yaw \[rad\] in (−π, π] of the quaternion `[x, y, z, w]`:
/// atan2(2(wz + xy), w² + x² − y² − z²), which is atan2(2(wz + xy), 1 − 2(y² + z²)) for a unit
/// quaternion and does not change when q is scaled. An error, in words, for a quaternion whose
/// norm is not within [`QUATERNION_NORM_TOL`] of 1 (zero included) or that is not finite.
pub fn yaw([x, y, z, w]: [f64; 4]) -> core::result::Result<f64, String> {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    if !norm.is_finite() {
        return Err(format!(
            "the quaternion ({x:?}, {y:?}, {z:?}, {w:?}) is not finite"
        ));
    }
    if (norm - 1.0).abs() > QUATERNION_NORM_TOL {
        return Err(format!(
            "the quaternion (x, y, z, w) = ({x:?}, {y:?}, {z:?}, {w:?}) has norm {norm:?}, not 1 \
             (within {QUATERNION_NORM_TOL}): it is not a rotation"
        ));
    }
    Ok(wrap_angle(
        (2.0 * (w * z + x * y)).atan2(w * w + x * x - y * y - z * z),
    ))
}
