//! The `[robustness]` table, read into a [`Sweep`] (proofs/robustness.md): the Monte Carlo sweep
//! over plant imperfections that the `robustness` module runs.

use crate::sweep::{
    Axis, MAX_CELLS, MAX_LATENCY, MAX_RANGE_STEPS, MAX_RUNS, MAX_RUNS_PER_CELL, StartSpread, Sweep,
};

use super::checks::range;
use super::fields::{Fields, kind};
use super::names::mode_key;
use super::{MAX_STEPS, Result, STEP_COUNT_RTOL, Scenario, ScenarioError};

/// The range of `runs` in words; the numbers are [`MAX_RUNS_PER_CELL`]'s.
const RUNS_RANGE: &str = "an integer from 1 to 10000000";

/// The range of a range's `steps` in words; the numbers are [`MAX_RANGE_STEPS`]'s.
const STEPS_RANGE: &str = "an integer from 1 to 1000";

// The words above name the limits they check.
const _: () = assert!(MAX_RUNS_PER_CELL == 10_000_000 && MAX_RANGE_STEPS == 1_000);

const ROBUSTNESS_FIELDS: &str = "runs, seed, period, noise, latency, s_v, s_omega, tau_a, \
                                 arrival_sigmas, heatmap, start";
const RANGE_FIELDS: &str = "from, to, steps, scale";
const INT_RANGE_FIELDS: &str = "from, to";
const SPREAD_FIELDS: &str = "distribution, spread";

impl Sweep {
    /// Reads the `[robustness]` table `t` of `scenario`'s file: each axis checked against the
    /// scenario's gains and settings, the cells and runs counted against the sweep's limits.
    pub(super) fn parse(t: &Fields<'_>, scenario: &Scenario) -> Result<Sweep> {
        t.deny_unknown(
            &[
                "runs",
                "seed",
                "period",
                "noise",
                "latency",
                "s_v",
                "s_omega",
                "tau_a",
                "arrival_sigmas",
                "heatmap",
                "start",
            ],
            ROBUSTNESS_FIELDS,
        )?;
        let runs = t.count("runs", 1, MAX_RUNS_PER_CELL, RUNS_RANGE)?;
        let seed = if t.table.contains_key("seed") {
            t.seed("seed")?
        } else {
            0
        };
        let settings = scenario.settings();
        let (_, file_step) = mode_key(settings.mode);
        let (gamma, k) = (scenario.gains.gamma(), scenario.gains.k());
        let period = t.axis("period", file_step, |field, h| {
            range(field.clone(), h, h > 0.0, "> 0")?;
            // h and the gains are finite, so the products are not NaN.
            range(
                field.clone(),
                h,
                gamma * h < 2.0,
                "gamma*h < 2: the sampled loop cannot converge beyond (proofs/convergence.md §5)",
            )?;
            range(
                field.clone(),
                h,
                k * h < 2.0,
                "k*h < 2: the sampled loop cannot converge beyond (proofs/convergence.md §5)",
            )?;
            let steps = settings.duration / h;
            range(
                field,
                h,
                steps <= MAX_STEPS * (1.0 + STEP_COUNT_RTOL),
                "duration / h <= 2e6 samples",
            )
        })?;
        let file_noise = settings
            .noise
            .map_or([0.0, 0.0], |n| [n.position, n.heading]);
        let noise = t.noise_axis("noise", file_noise)?;
        let latency = t.latency_axis("latency")?;
        let s_v = t.axis("s_v", 1.0, |f, s| range(f, s, s > 0.0, "> 0"))?;
        let s_omega = t.axis("s_omega", 1.0, |f, s| range(f, s, s > 0.0, "> 0"))?;
        let tau_a = t.axis("tau_a", 0.0, |f, s| range(f, s, s >= 0.0, ">= 0"))?;
        let arrival_sigmas = t.optional_number("arrival_sigmas")?.unwrap_or(5.0);
        range(
            t.field("arrival_sigmas"),
            arrival_sigmas,
            arrival_sigmas >= 0.0,
            ">= 0",
        )?;
        let start = match t.optional_table("start")? {
            None => StartSpread::Fixed,
            Some(s) => {
                s.deny_unknown(&["distribution", "spread"], SPREAD_FIELDS)?;
                let kind = s.string("distribution")?;
                let v = s.required("spread")?;
                let expected = "an array of three numbers [x, y, theta]";
                let toml::Value::Array(items) = v else {
                    return Err(s.type_error("spread", expected, v));
                };
                if items.len() != 3 {
                    return Err(ScenarioError::Type {
                        field: s.field("spread"),
                        expected,
                        found: "an array of another length",
                    });
                }
                let mut w = [0.0; 3];
                for (j, (item, c)) in items.iter().zip(["x", "y", "theta"]).enumerate() {
                    let field = format!("{}.{c}", s.field("spread"));
                    let x = Fields::finite(field.clone(), item)?;
                    range(field, x, x >= 0.0, ">= 0")?;
                    w[j] = x;
                }
                match kind {
                    "box" => StartSpread::Box { half: w },
                    "gaussian" => StartSpread::Gaussian { sigma: w },
                    other => {
                        return Err(ScenarioError::Choice {
                            field: s.field("distribution"),
                            value: other.to_owned(),
                            expected: "\"box\", \"gaussian\"",
                        });
                    }
                }
            }
        };
        let mut sweep = Sweep {
            runs,
            seed,
            period,
            noise,
            latency,
            s_v,
            s_omega,
            tau_a,
            arrival_sigmas,
            start,
            heatmap: [Axis::Period, Axis::Noise],
        };
        let cells = Axis::ALL
            .iter()
            .try_fold(1usize, |acc, &a| acc.checked_mul(sweep.len(a)))
            .filter(|&c| c <= MAX_CELLS);
        range(
            t.name.clone(),
            Axis::ALL.iter().map(|&a| sweep.len(a) as f64).product(),
            cells.is_some(),
            "at most 100000 cells (the product of the axes' lengths)",
        )?;
        range(
            t.field("runs"),
            runs as f64,
            runs.saturating_mul(sweep.cells()) <= MAX_RUNS,
            "at most 1e9 runs in all (runs times the number of cells)",
        )?;
        sweep.heatmap = match t.table.get("heatmap") {
            None => {
                let mut many = Axis::ALL.into_iter().filter(|&a| sweep.len(a) > 1);
                let first = many.next().unwrap_or(Axis::Period);
                let second = many.next().unwrap_or(if first == Axis::Period {
                    Axis::Noise
                } else {
                    Axis::Period
                });
                [first, second]
            }
            Some(v) => {
                let expected = "an array of two axis names";
                let toml::Value::Array(items) = v else {
                    return Err(t.type_error("heatmap", expected, v));
                };
                let names: Vec<&str> = items.iter().filter_map(toml::Value::as_str).collect();
                let axes: Vec<Axis> = names.iter().filter_map(|n| Axis::from_key(n)).collect();
                match axes.as_slice() {
                    [a, b] if items.len() == 2 && a != b => [*a, *b],
                    _ => {
                        return Err(ScenarioError::Choice {
                            field: t.field("heatmap"),
                            value: format!("{v}"),
                            expected: "two different names of \"period\", \"noise\", \"latency\", \"s_v\", \"s_omega\", \"tau_a\"",
                        });
                    }
                }
            }
        };
        Ok(sweep)
    }
}

impl Fields<'_> {
    /// An integer in [lo, hi] at `key`.
    fn count(&self, key: &str, lo: usize, hi: usize, range: &'static str) -> Result<usize> {
        match self.required(key)? {
            toml::Value::Integer(i) => usize::try_from(*i)
                .ok()
                .filter(|n| (lo..=hi).contains(n))
                .ok_or_else(|| ScenarioError::OutOfRange {
                    field: self.field(key),
                    value: *i as f64,
                    range,
                }),
            other => Err(self.type_error(key, "an integer", other)),
        }
    }

    /// A scalar axis at `key`: absent (`[default]`), a non-empty array of numbers, or a range
    /// `{ from, to, steps, scale }` (`scale` "linear", the default, or "log"); each value is
    /// checked by `check` with its field name `key[i]` (1-based).
    fn axis(
        &self,
        key: &str,
        default: f64,
        check: impl Fn(String, f64) -> Result<()>,
    ) -> Result<Vec<f64>> {
        let values = match self.table.get(key) {
            None => vec![default],
            Some(toml::Value::Array(items)) => {
                if items.is_empty() {
                    return Err(ScenarioError::Type {
                        field: self.field(key),
                        expected: "a non-empty array of numbers or a range { from, to, steps }",
                        found: "an empty array",
                    });
                }
                items
                    .iter()
                    .enumerate()
                    .map(|(j, v)| Self::finite(format!("{}[{}]", self.field(key), j + 1), v))
                    .collect::<Result<Vec<f64>>>()?
            }
            Some(v @ toml::Value::Table(_)) => {
                let r = self.sub(key, v)?;
                r.deny_unknown(&["from", "to", "steps", "scale"], RANGE_FIELDS)?;
                let from = r.number("from")?;
                let to = r.number("to")?;
                let steps = r.count("steps", 1, MAX_RANGE_STEPS, STEPS_RANGE)?;
                let log = match r.optional_string("scale")? {
                    None | Some("linear") => false,
                    Some("log") => true,
                    Some(other) => {
                        return Err(ScenarioError::Choice {
                            field: r.field("scale"),
                            value: other.to_owned(),
                            expected: "\"linear\", \"log\"",
                        });
                    }
                };
                if log {
                    range(r.field("from"), from, from > 0.0, "> 0 on a log scale")?;
                    range(r.field("to"), to, to > 0.0, "> 0 on a log scale")?;
                }
                (0..steps)
                    .map(|j| {
                        let s = if steps == 1 {
                            0.0
                        } else {
                            j as f64 / (steps - 1) as f64
                        };
                        if j + 1 == steps {
                            to
                        } else if log {
                            from * (to / from).powf(s)
                        } else {
                            from + (to - from) * s
                        }
                    })
                    .collect()
            }
            Some(other) => {
                return Err(self.type_error(
                    key,
                    "an array of numbers or a range { from, to, steps }",
                    other,
                ));
            }
        };
        for (j, &x) in values.iter().enumerate() {
            check(format!("{}[{}]", self.field(key), j + 1), x)?;
        }
        Ok(values)
    }

    /// The noise axis: absent (`[default]`) or a non-empty array of pairs [σ_p, σ_θ], each ≥ 0.
    fn noise_axis(&self, key: &str, default: [f64; 2]) -> Result<Vec<[f64; 2]>> {
        let expected = "a non-empty array of pairs [sigma_position, sigma_heading]";
        let items = match self.table.get(key) {
            None => return Ok(vec![default]),
            Some(toml::Value::Array(items)) if !items.is_empty() => items,
            Some(other) => return Err(self.type_error(key, expected, other)),
        };
        items
            .iter()
            .enumerate()
            .map(|(j, item)| {
                let field = format!("{}[{}]", self.field(key), j + 1);
                let pair = match item {
                    toml::Value::Array(p) if p.len() == 2 => p,
                    other => {
                        return Err(ScenarioError::Type {
                            field,
                            expected: "a pair [sigma_position, sigma_heading]",
                            found: kind(other),
                        });
                    }
                };
                let mut out = [0.0; 2];
                for (c, (v, name)) in pair.iter().zip(["position", "heading"]).enumerate() {
                    let f = format!("{field}.{name}");
                    let x = Self::finite(f.clone(), v)?;
                    range(f, x, x >= 0.0, ">= 0")?;
                    out[c] = x;
                }
                Ok(out)
            })
            .collect()
    }

    /// The latency axis: absent (`[0]`), a non-empty array of integers, or `{ from, to }`
    /// (inclusive); each in 0..=[`MAX_LATENCY`].
    fn latency_axis(&self, key: &str) -> Result<Vec<usize>> {
        let int = |field: String, v: &toml::Value| -> Result<usize> {
            match v {
                toml::Value::Integer(i) => usize::try_from(*i)
                    .ok()
                    .filter(|&d| d <= MAX_LATENCY)
                    .ok_or(ScenarioError::OutOfRange {
                        field,
                        value: *i as f64,
                        range: "an integer from 0 to 64 samples",
                    }),
                other => Err(ScenarioError::Type {
                    field,
                    expected: "an integer",
                    found: kind(other),
                }),
            }
        };
        match self.table.get(key) {
            None => Ok(vec![0]),
            Some(toml::Value::Array(items)) if !items.is_empty() => items
                .iter()
                .enumerate()
                .map(|(j, v)| int(format!("{}[{}]", self.field(key), j + 1), v))
                .collect(),
            Some(v @ toml::Value::Table(_)) => {
                let r = self.sub(key, v)?;
                r.deny_unknown(&["from", "to"], INT_RANGE_FIELDS)?;
                let from = int(r.field("from"), r.required("from")?)?;
                let to = int(r.field("to"), r.required("to")?)?;
                range(r.field("to"), to as f64, to >= from, ">= from")?;
                Ok((from..=to).collect())
            }
            Some(other) => Err(self.type_error(
                key,
                "a non-empty array of integers or a range { from, to }",
                other,
            )),
        }
    }
}
