//! Shared test support: input domains and independent oracles. Each test binary uses part of it.
#![allow(dead_code)]

pub mod oracle;
pub mod strategies;
pub mod theorem;
