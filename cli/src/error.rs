//! Failures and their exit codes: invalid input is exit code 2, any other failure 1, each
//! reported as one line `error: …` on stderr (proofs/cli.md §2).

use std::io::{self, Write};
use std::process::ExitCode;

/// A failure and the exit code it maps to.
#[derive(Debug)]
pub(crate) enum Failure {
    /// Invalid input: exit code 2.
    Input(anyhow::Error),
    /// Anything else: exit code 1.
    Other(anyhow::Error),
}

/// A run that cannot be drawn: the figure and the plotter's reason (proofs/cli.md §8). Invalid
/// input, exit code 2, as every failure of [`prepare`](crate::cmd::simulate::prepare).
#[derive(Debug)]
pub(crate) struct Undrawable {
    /// The figure and the plotter's reason.
    pub(crate) what: String,
}

impl std::fmt::Display for Undrawable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "simulation: the run cannot be drawn: {}", self.what)
    }
}

pub(crate) fn input(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Input(e.into())
}

pub(crate) fn other(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Other(e.into())
}

/// Prints `error: <message>` on one line of stderr ([`one_line`]).
pub(crate) fn report(message: &str) {
    let _ = writeln!(io::stderr().lock(), "error: {}", one_line(message));
}

/// `message` on one line for a terminal (proofs/cli.md §2): whitespace runs become one space,
/// every other control character is escaped (`\u{1b}`), and a number printed in full decimal
/// (`1e100` as 101 digits, `5e-324` as 327) is shortened to its shortest round-trip form.
pub(crate) fn one_line(message: &str) -> String {
    let line = message.split_whitespace().collect::<Vec<_>>().join(" ");
    let escaped: String = line
        .chars()
        .flat_map(|c| {
            let e: Vec<char> = if c.is_control() {
                c.escape_default().collect()
            } else {
                vec![c]
            };
            e
        })
        .collect();
    shorten_numbers(&escaped)
}

/// Replaces each number of `text` printed in full decimal by `{}` (for example
/// `0.0000001`, or 1e100 as its 101 digits) by its shortest round-trip form `{:?}` when that is
/// shorter (`1e-7`, `1e100`).
pub(crate) fn shorten_numbers(text: &str) -> String {
    let b = text.as_bytes();
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_' || c == b'.';
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let mut copied = 0;
    while i < b.len() {
        if !b[i].is_ascii_digit() || (i > 0 && word(b[i - 1])) {
            i += 1;
            continue;
        }
        let start = i;
        let digits = |mut j: usize| {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            j
        };
        let mut j = digits(i);
        if j + 1 < b.len() && b[j] == b'.' && b[j + 1].is_ascii_digit() {
            j = digits(j + 1);
        }
        if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
            let k = if j + 1 < b.len() && (b[j + 1] == b'-' || b[j + 1] == b'+') {
                j + 2
            } else {
                j + 1
            };
            if k < b.len() && b[k].is_ascii_digit() {
                j = digits(k);
            }
        }
        i = j;
        if j < b.len() && word(b[j]) && b[j] != b'.' {
            continue;
        }
        let token = &text[start..j];
        let Ok(x) = token.parse::<f64>() else {
            continue;
        };
        // Only a number that `{}` printed (its exact decimal form) is reprinted: an integer
        // count or a seed that no f64 prints that way stays as it is.
        let short = format!("{x:?}");
        if x.is_finite() && short.len() < token.len() && format!("{x}") == token {
            out.push_str(&text[copied..start]);
            out.push_str(&short);
            copied = j;
        }
    }
    out.push_str(&text[copied..]);
    out
}

/// Help and version go to stdout with exit code 0; every other clap error becomes one line
/// `error: …` (clap's message without its usage and tips) and exit code 2.
pub(crate) fn clap_failure(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = write!(io::stdout().lock(), "{}", e.render());
        return ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect();
    let message = message.join(" ");
    let message = message.strip_prefix("error:").unwrap_or(&message).trim();
    let message = if matches!(
        e.kind(),
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand
    ) {
        "a command is required: demo, simulate, check, plan, eval or robustness (see --help)"
    } else {
        message
    };
    report(message);
    ExitCode::from(2)
}

/// Prints each warning as one line `warning: …` on stderr.
pub(crate) fn warn(warnings: &[String]) {
    let mut err = io::stderr().lock();
    for w in warnings {
        let _ = writeln!(err, "warning: {}", one_line(w));
    }
}
