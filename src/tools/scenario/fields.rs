//! Typed access to the tables of a scenario's TOML text ([`Fields`]), each error naming the field
//! at fault as the file writes it (`gains.k`, `waypoints[3].velocity`, `start.pose.theta`).

use crate::pose::{Pose, wrap_angle};
use crate::sequencer::SpeedScale;

use super::checks::range;
use super::names::{Names, SPEED_SCALE};
use super::{MAX_COORDINATE, Result, ScenarioError};

/// The line and column of a TOML syntax error, and its message on one line.
pub(super) fn syntax(text: &str, e: &toml::de::Error) -> ScenarioError {
    let at = e.span().map_or(0, |s| s.start).min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
    ScenarioError::Syntax {
        line,
        column,
        message,
    }
}

/// The TOML type of a value, in words.
pub(super) fn kind(v: &toml::Value) -> &'static str {
    match v {
        toml::Value::String(_) => "a string",
        toml::Value::Integer(_) => "an integer",
        toml::Value::Float(_) => "a float",
        toml::Value::Boolean(_) => "a boolean",
        toml::Value::Datetime(_) => "a datetime",
        toml::Value::Array(_) => "an array",
        toml::Value::Table(_) => "a table",
    }
}

/// A TOML table with its name in the file (`gains`, `waypoints[2]`; empty for the root).
pub(super) struct Fields<'a> {
    /// The table's name, the prefix of its fields' names.
    pub(super) name: String,
    /// The table.
    pub(super) table: &'a toml::Table,
}

impl<'a> Fields<'a> {
    pub(super) fn field(&self, key: &str) -> String {
        if self.name.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.name)
        }
    }

    pub(super) fn deny_unknown(&self, allowed: &[&str], expected: &'static str) -> Result<()> {
        match self.table.keys().find(|k| !allowed.contains(&k.as_str())) {
            Some(key) => Err(ScenarioError::Unknown {
                field: self.field(key),
                expected,
            }),
            None => Ok(()),
        }
    }

    pub(super) fn required(&self, key: &str) -> Result<&'a toml::Value> {
        self.table.get(key).ok_or_else(|| ScenarioError::Missing {
            field: self.field(key),
        })
    }

    pub(super) fn type_error(
        &self,
        key: &str,
        expected: &'static str,
        v: &toml::Value,
    ) -> ScenarioError {
        ScenarioError::Type {
            field: self.field(key),
            expected,
            found: kind(v),
        }
    }

    pub(super) fn sub(&self, key: &str, v: &'a toml::Value) -> Result<Fields<'a>> {
        match v {
            toml::Value::Table(table) => Ok(Fields {
                name: self.field(key),
                table,
            }),
            other => Err(self.type_error(key, "a table", other)),
        }
    }

    pub(super) fn table(&self, key: &str) -> Result<Fields<'a>> {
        self.sub(key, self.required(key)?)
    }

    pub(super) fn optional_table(&self, key: &str) -> Result<Option<Fields<'a>>> {
        self.table.get(key).map(|v| self.sub(key, v)).transpose()
    }

    pub(super) fn array_of_tables(&self, key: &str) -> Result<Vec<Fields<'a>>> {
        self.array_of_tables_from(key, 1)
    }

    /// An array of tables whose entries are named `key[first]`, `key[first + 1]`, …
    pub(super) fn array_of_tables_from(&self, key: &str, first: usize) -> Result<Vec<Fields<'a>>> {
        let v = self.required(key)?;
        let toml::Value::Array(items) = v else {
            return Err(self.type_error(key, "an array of tables ([[waypoints]])", v));
        };
        items
            .iter()
            .enumerate()
            .map(|(k, item)| match item {
                toml::Value::Table(table) => Ok(Fields {
                    name: format!("{}[{}]", self.field(key), k + first),
                    table,
                }),
                other => Err(ScenarioError::Type {
                    field: format!("{}[{}]", self.field(key), k + first),
                    expected: "a table",
                    found: kind(other),
                }),
            })
            .collect()
    }

    /// A finite number at `field`: a TOML float or integer.
    pub(super) fn finite(field: String, v: &toml::Value) -> Result<f64> {
        let x = match v {
            toml::Value::Float(x) => *x,
            toml::Value::Integer(i) => *i as f64,
            other => {
                return Err(ScenarioError::Type {
                    field,
                    expected: "a number",
                    found: kind(other),
                });
            }
        };
        if x.is_finite() {
            Ok(x)
        } else {
            Err(ScenarioError::NonFinite { field, value: x })
        }
    }

    pub(super) fn number(&self, key: &str) -> Result<f64> {
        Self::finite(self.field(key), self.required(key)?)
    }

    pub(super) fn optional_number(&self, key: &str) -> Result<Option<f64>> {
        self.table
            .get(key)
            .map(|v| Self::finite(self.field(key), v))
            .transpose()
    }

    pub(super) fn optional_string(&self, key: &str) -> Result<Option<&'a str>> {
        match self.table.get(key) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(self.type_error(key, "a string", other)),
        }
    }

    /// The value named at `key` in `names`, `None` if absent; a name outside the table is a
    /// [`ScenarioError::Choice`] listing the table's names.
    pub(super) fn optional_choice<T: Copy + PartialEq>(
        &self,
        key: &str,
        names: &Names<T>,
    ) -> Result<Option<T>> {
        self.optional_string(key)?
            .map(|name| {
                names.value(name).ok_or_else(|| ScenarioError::Choice {
                    field: self.field(key),
                    value: name.to_owned(),
                    expected: names.expected,
                })
            })
            .transpose()
    }

    /// The speed scale at `key`, `default` if absent: `"path"`, `"off"`, or a finite number > 0
    /// (a speed \[m/s\], [`SpeedScale::Fixed`]).
    pub(super) fn speed_scale(
        &self,
        key: &str,
        default: SpeedScale<f64>,
    ) -> Result<SpeedScale<f64>> {
        let Some(v) = self.table.get(key) else {
            return Ok(default);
        };
        match v {
            toml::Value::String(s) => SPEED_SCALE.value(s).ok_or_else(|| ScenarioError::Choice {
                field: self.field(key),
                value: s.clone(),
                expected: "\"path\", \"off\", or a speed > 0",
            }),
            toml::Value::Float(_) | toml::Value::Integer(_) => {
                let x = Self::finite(self.field(key), v)?;
                range(self.field(key), x, x > 0.0, "> 0")?;
                Ok(SpeedScale::Fixed(x))
            }
            other => Err(self.type_error(key, "\"path\", \"off\" or a number", other)),
        }
    }

    pub(super) fn string(&self, key: &str) -> Result<&'a str> {
        match self.required(key)? {
            toml::Value::String(s) => Ok(s),
            other => Err(self.type_error(key, "a string", other)),
        }
    }

    pub(super) fn seed(&self, key: &str) -> Result<u64> {
        match self.required(key)? {
            toml::Value::Integer(i) => u64::try_from(*i).map_err(|_| ScenarioError::OutOfRange {
                field: self.field(key),
                value: *i as f64,
                range: ">= 0",
            }),
            other => Err(self.type_error(key, "a non-negative integer", other)),
        }
    }

    /// A pose `[x, y, θ]`: three finite numbers, |x|, |y| ≤ [`MAX_COORDINATE`], named `.x`, `.y`,
    /// `.theta` in errors; θ wrapped to (−π, π].
    pub(super) fn pose(&self, key: &str) -> Result<Pose<f64>> {
        let v = self.required(key)?;
        let expected = "an array of three numbers [x, y, theta]";
        let toml::Value::Array(items) = v else {
            return Err(self.type_error(key, expected, v));
        };
        let [x, y, theta] = items.as_slice() else {
            return Err(ScenarioError::Type {
                field: self.field(key),
                expected,
                found: match items.len() {
                    0 => "an empty array",
                    1 => "an array of one element",
                    2 => "an array of two elements",
                    _ => "an array of more than three elements",
                },
            });
        };
        let at = |c: &str| format!("{}.{c}", self.field(key));
        let coordinate = |c: &str, v: &toml::Value| -> Result<f64> {
            let x = Self::finite(at(c), v)?;
            range(at(c), x, x.abs() <= MAX_COORDINATE, "|value| <= 1e12 m")?;
            Ok(x)
        };
        // θ is taken modulo 2π, in (−π, π]: the error frame subtracts headings, and a heading
        // of 1e100 rad would swallow the cart's own θ in that difference.
        Ok(Pose::new(
            coordinate("x", x)?,
            coordinate("y", y)?,
            wrap_angle(Self::finite(at("theta"), theta)?),
        ))
    }
}
