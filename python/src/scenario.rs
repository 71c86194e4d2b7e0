//! The scenario argument of `simulate` and `robustness`: a file path (`str` without a newline,
//! or any `os.PathLike`), TOML text (a `str` with a newline), or a dict in the layout of the
//! file (written as TOML text here, in Rust, and read by the library's own reader, so that a
//! dict is validated exactly as a file is and errors name the same fields).

use std::fs;
use std::io::Read as _;

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use sordalen::scenario::{self, Scenario, ScenarioError};

use crate::errors::{SordalenError, guard};

/// A loaded scenario, its name (the file name, as `summary.json` and `cells.json` carry it) and
/// the prefix of its error messages (the path as given, as the command line's errors start).
pub struct Loaded {
    pub scenario: Scenario,
    pub name: String,
    pub label: Option<String>,
}

impl Loaded {
    /// The error `e` of this scenario, prefixed with the file as the command line prints it.
    pub fn error(&self, e: impl core::fmt::Display) -> PyErr {
        invalid(self.label.as_deref(), e)
    }
}

fn invalid(label: Option<&str>, e: impl core::fmt::Display) -> PyErr {
    SordalenError::new_err(match label {
        Some(l) => format!("{l}: {e}"),
        None => e.to_string(),
    })
}

/// What the argument is.
enum Source {
    File(std::path::PathBuf),
    Text(String),
}

/// Reads the scenario argument; `name` overrides the scenario's name, and `directory` is where
/// the pose file of a `[dense]` table is read from for TOML text or a dict (for a file: the
/// file's own directory, as the command line reads it).
pub fn load(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    name: Option<String>,
    directory: Option<std::path::PathBuf>,
) -> PyResult<Loaded> {
    let source = if let Ok(dict) = obj.cast::<PyDict>() {
        Source::Text(dict_to_toml(dict)?)
    } else if let Ok(s) = obj.cast::<PyString>() {
        let s: String = s.extract()?;
        if s.contains('\n') {
            Source::Text(s)
        } else {
            Source::File(s.into())
        }
    } else if obj.hasattr("__fspath__")? {
        Source::File(obj.call_method0("__fspath__")?.extract::<String>()?.into())
    } else {
        return Err(PyTypeError::new_err(format!(
            "scenario: expected a file path, TOML text or a dict, got {}",
            obj.get_type().name()?
        )));
    };
    match source {
        Source::Text(text) => {
            let scenario = py
                .detach(|| {
                    guard("scenario", || match &directory {
                        Some(dir) => Scenario::from_toml_in(&text, dir),
                        None => Scenario::from_toml(&text),
                    })
                })?
                .map_err(|e| invalid(None, e))?;
            Ok(Loaded {
                scenario,
                name: name.unwrap_or_else(|| "scenario".to_owned()),
                label: None,
            })
        }
        Source::File(path) => {
            let label = path.display().to_string();
            let text = read(&path)?;
            // Pose files of a `[dense]` table are read relative to the scenario file's directory.
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."))
                .to_owned();
            let scenario = py
                .detach(|| guard("scenario", || Scenario::from_toml_in(&text, &dir)))?
                .map_err(|e| invalid(Some(&label), e))?;
            let file_name = path
                .file_name()
                .map_or_else(|| label.clone(), |n| n.to_string_lossy().into_owned());
            Ok(Loaded {
                scenario,
                name: name.unwrap_or(file_name),
                label: Some(label),
            })
        }
    }
}

/// The text of a scenario file, as the command line reads it: at most
/// `scenario::MAX_TEXT_BYTES`, UTF-8.
fn read(path: &std::path::Path) -> PyResult<String> {
    let unreadable = |e: std::io::Error| {
        SordalenError::new_err(format!("cannot read scenario {}: {e}", path.display()))
    };
    let mut bytes = Vec::new();
    fs::File::open(path)
        .and_then(|f| {
            f.take(scenario::MAX_TEXT_BYTES as u64 + 1)
                .read_to_end(&mut bytes)
        })
        .map_err(unreadable)?;
    if bytes.len() > scenario::MAX_TEXT_BYTES {
        return Err(invalid(
            Some(&path.display().to_string()),
            ScenarioError::TooLong {
                bytes: fs::metadata(path).map_or(bytes.len(), |m| {
                    usize::try_from(m.len()).unwrap_or(usize::MAX)
                }),
                limit: scenario::MAX_TEXT_BYTES,
            },
        ));
    }
    String::from_utf8(bytes).map_err(|_| {
        unreadable(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ))
    })
}

/// A dict in the layout of a scenario file, as TOML text.
pub fn dict_to_toml(dict: &Bound<'_, PyDict>) -> PyResult<String> {
    let table = table(dict, "")?;
    toml::to_string(&table).map_err(|e| PyTypeError::new_err(format!("scenario: {e}")))
}

fn table(dict: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "scenario{}: keys must be strings",
                if at.is_empty() {
                    String::new()
                } else {
                    format!(" {at}")
                }
            ))
        })?;
        let field = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        t.insert(key, value(&v, &field)?);
    }
    Ok(t)
}

/// One value: bool, int, float, str, dict, list or tuple, a numpy scalar or array.
fn value(v: &Bound<'_, PyAny>, field: &str) -> PyResult<toml::Value> {
    use toml::Value as V;
    if v.is_instance_of::<PyBool>() {
        return Ok(V::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(V::Integer)
            .map_err(|_| PyTypeError::new_err(format!("{field}: integer out of range")));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(V::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(V::String(s.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(V::Table(table(d, field)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            out.push(value(&item?, &format!("{field}[{i}]"))?);
        }
        return Ok(V::Array(out));
    }
    // numpy: an array becomes its list, an integer scalar an integer, any other number a float.
    if v.hasattr("tolist")? && v.hasattr("shape")? {
        let list = v.call_method0("tolist")?;
        if !list.is(v) {
            return value(&list, field);
        }
    }
    if v.hasattr("__index__")?
        && let Ok(i) = v.call_method0("__index__").and_then(|i| i.extract::<i64>())
    {
        return Ok(V::Integer(i));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(V::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{field}: cannot be written to a scenario file (a {})",
        v.get_type().name()?
    )))
}
