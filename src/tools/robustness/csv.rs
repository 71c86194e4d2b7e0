//! `runs.csv`: one line per run, every number in its shortest round-trip form, read back
//! exactly ([`parse_runs_csv`]).

use std::fmt::Write as _;

use crate::pose::Pose;

use super::{Cell, RunRecord};

/// The header line of `runs.csv`.
pub const RUNS_HEADER: &str = "cell,run,seed,period,sigma_position,sigma_heading,latency,s_v,\
s_omega,tau_a,start_x,start_y,start_theta,arrived,arrival_time,final_distance,\
final_heading_error,max_deviation,eq27_ratio,max_abs_v,max_abs_omega,in_order";

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, |x| format!("{x:?}"))
}

/// `runs.csv` of `records` with the parameters of `cells`: numbers in their shortest
/// round-trip form, an empty field for a value that does not apply.
#[must_use]
pub fn runs_csv(cells: &[Cell], records: &[RunRecord]) -> String {
    let mut s = String::with_capacity(200 * (records.len() + 1));
    s.push_str(RUNS_HEADER);
    s.push('\n');
    for r in records {
        let c = &cells[r.cell];
        let i = &c.imperfections;
        let _ = writeln!(
            s,
            "{},{},{},{:?},{:?},{:?},{},{:?},{:?},{:?},{:?},{:?},{:?},{},{},{:?},{:?},{},{},{:?},{:?},{}",
            r.cell,
            r.run,
            r.seed,
            c.period,
            i.noise_position,
            i.noise_heading,
            i.latency,
            i.s_v,
            i.s_omega,
            i.tau_a,
            r.start.x,
            r.start.y,
            r.start.theta,
            r.arrived(),
            opt(r.arrival_time),
            r.final_distance,
            r.final_heading_error,
            opt(r.max_deviation),
            opt(r.eq27_ratio),
            r.max_abs_v,
            r.max_abs_omega,
            r.in_order,
        );
    }
    s
}

/// Why `runs.csv` could not be read back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The first line is not [`RUNS_HEADER`].
    #[error("line 1: not the header of runs.csv")]
    Header,
    /// A line has a field that does not parse.
    #[error("line {line}: field {field} = {value:?} does not parse")]
    Field {
        /// 1-based line.
        line: usize,
        /// The column's name.
        field: &'static str,
        /// The text.
        value: String,
    },
    /// A line has another number of fields.
    #[error("line {line}: {found} fields, expected 22")]
    Fields {
        /// 1-based line.
        line: usize,
        /// Fields found.
        found: usize,
    },
}

/// Reads `runs.csv` back into records (the inverse of [`runs_csv`], exact: every number was
/// written in its round-trip form).
pub fn parse_runs_csv(text: &str) -> Result<Vec<RunRecord>, CsvError> {
    let mut lines = text.lines();
    if lines.next() != Some(RUNS_HEADER) {
        return Err(CsvError::Header);
    }
    let names: Vec<&'static str> = RUNS_HEADER.split(',').collect();
    lines
        .enumerate()
        .map(|(j, line)| {
            let no = j + 2;
            let f: Vec<&str> = line.split(',').collect();
            if f.len() != names.len() {
                return Err(CsvError::Fields {
                    line: no,
                    found: f.len(),
                });
            }
            let bad = |c: usize| CsvError::Field {
                line: no,
                field: names[c],
                value: f[c].to_owned(),
            };
            let num = |c: usize| f[c].parse::<f64>().map_err(|_| bad(c));
            let int = |c: usize| f[c].parse::<u64>().map_err(|_| bad(c));
            let optn = |c: usize| {
                if f[c].is_empty() {
                    Ok(None)
                } else {
                    num(c).map(Some)
                }
            };
            let boolean = |c: usize| f[c].parse::<bool>().map_err(|_| bad(c));
            let usize_of = |c: usize| int(c).and_then(|x| usize::try_from(x).map_err(|_| bad(c)));
            let arrival_time = optn(14)?;
            if boolean(13)? != arrival_time.is_some() {
                return Err(bad(13));
            }
            Ok(RunRecord {
                cell: usize_of(0)?,
                run: usize_of(1)?,
                seed: int(2)?,
                start: Pose::new(num(10)?, num(11)?, num(12)?),
                arrival_time,
                final_distance: num(15)?,
                final_heading_error: num(16)?,
                max_deviation: optn(17)?,
                eq27_ratio: optn(18)?,
                max_abs_v: num(19)?,
                max_abs_omega: num(20)?,
                in_order: boolean(21)?,
            })
        })
        .collect()
}
