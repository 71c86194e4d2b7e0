//! Shared test support: input domains and independent oracles. Each test binary uses part of it.
#![allow(dead_code)]

pub mod arc;
pub mod curve;
pub mod oracle;
pub mod route;
pub mod strategies;
pub mod theorem;

/// `default` proptest cases, or `PROPTEST_CASES` when set.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(default)
}

/// A runner of [`cases`]`(default)` cases that records failures in the regression file beside
/// `source` (the caller's `file!()`), as the `proptest!` macro does.
pub fn runner(default: u32, source: &'static str) -> proptest::test_runner::TestRunner {
    proptest::test_runner::TestRunner::new(proptest::test_runner::Config {
        source_file: Some(source),
        ..proptest::test_runner::Config::with_cases(cases(default))
    })
}
