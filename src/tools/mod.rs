//! The tools on top, with `std`: the simulator (`sim`), scenario files (`scenario`), figures
//! (`plot`), Monte Carlo sweeps (`robustness`) and their schema (`sweep`), each behind the feature of its name, which the
//! command-line tool `sordalen` (package `sordalen-cli`) uses; and a plain pure-pursuit follower
//! (`pursuit`, feature `sim`), the baseline the sequencer is compared with on dense paths.
//!
//! They import from [`crate::control`] and [`crate::ext`]; nothing below imports from them
//! (tests/layers.rs).

#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "sim")]
pub mod pursuit;
#[cfg(feature = "robustness")]
pub mod robustness;
#[cfg(feature = "scenario")]
pub mod scenario;
#[cfg(feature = "sim")]
pub mod sim;
#[cfg(feature = "scenario")]
pub mod sweep;
