//! Shared test support: input domains and independent oracles. Each test binary uses part of it.
#![allow(dead_code)]

pub mod arc;
pub mod curve;
pub mod oracle;
#[cfg(feature = "route")]
pub mod route;
pub mod strategies;
pub mod theorem;
