//! Shared test support: input domains and independent oracles. Each test binary uses part of it.
#![allow(dead_code)]

pub mod arc;
pub mod curve;
pub mod dense;
pub mod dop853;
pub mod fixtures;
pub mod oracle;
pub mod route;
pub mod strategies;
pub mod theorem;
pub mod user_loop;

/// `default` proptest cases, or `PROPTEST_CASES` when set.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(default)
}

/// The seed of this test binary's proptest runs: `PROPTEST_RNG_SEED` when set, else a fresh one
/// per process, so that every run draws new cases and a failing one can be replayed.
pub fn rng_seed() -> u64 {
    static SEED: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *SEED.get_or_init(|| {
        std::env::var("PROPTEST_RNG_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| {
                use std::hash::BuildHasher;
                std::collections::hash_map::RandomState::new()
                    .hash_one(std::time::SystemTime::now())
            })
    })
}

/// `config` with the seed of [`rng_seed`], which it prints: the test harness shows the line
/// with a failing test's output, and `PROPTEST_RNG_SEED=<seed>` with the same `PROPTEST_CASES`
/// replays the run (the shrunk case also goes to the regression file).
pub fn seeded(config: proptest::test_runner::Config) -> proptest::test_runner::Config {
    let seed = rng_seed();
    eprintln!("proptest run seed: PROPTEST_RNG_SEED={seed}");
    proptest::test_runner::Config {
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed),
        ..config
    }
}

/// A runner of [`cases`]`(default)` cases that records failures in the regression file beside
/// `source` (the caller's `file!()`), as the `proptest!` macro does, seeded by [`seeded`].
pub fn runner(default: u32, source: &'static str) -> proptest::test_runner::TestRunner {
    proptest::test_runner::TestRunner::new(seeded(proptest::test_runner::Config {
        source_file: Some(source),
        ..proptest::test_runner::Config::with_cases(cases(default))
    }))
}
