//! The proofs of `proofs/`, in the API docs: one module per file, the text included as written
//! (documentation only, no code). Each file states its claims, the items they are about and the
//! tests that check them; a step marked ◇ is measured, not proved.

#[doc = include_str!("../proofs/ERRATA.md")]
pub mod errata {}

#[doc = include_str!("../proofs/README.md")]
pub mod index {}

#[doc = include_str!("../proofs/circle-map.md")]
pub mod circle_map {}

#[doc = include_str!("../proofs/cli.md")]
pub mod cli {}

#[doc = include_str!("../proofs/closed-loop.md")]
pub mod closed_loop {}

#[doc = include_str!("../proofs/convergence.md")]
pub mod convergence {}

#[doc = include_str!("../proofs/coordinates.md")]
pub mod coordinates {}

#[doc = include_str!("../proofs/interop.md")]
pub mod interop {}

#[doc = include_str!("../proofs/kinematics.md")]
pub mod kinematics {}

#[doc = include_str!("../proofs/limits.md")]
pub mod limits {}

#[doc = include_str!("../proofs/mutation.md")]
pub mod mutation {}

#[doc = include_str!("../proofs/noise.md")]
pub mod noise {}

#[doc = include_str!("../proofs/path-following.md")]
pub mod path_following {}

#[doc = include_str!("../proofs/performance.md")]
pub mod performance {}

#[doc = include_str!("../proofs/plot.md")]
pub mod plot {}

#[doc = include_str!("../proofs/point-arrival.md")]
pub mod point_arrival {}

#[doc = include_str!("../proofs/profiles.md")]
pub mod profiles {}

#[doc = include_str!("../proofs/robustness.md")]
pub mod robustness {}

#[doc = include_str!("../proofs/route.md")]
pub mod route {}

#[doc = include_str!("../proofs/sequencer.md")]
pub mod sequencer {}

#[doc = include_str!("../proofs/simulator.md")]
pub mod simulator {}

#[doc = include_str!("../proofs/singular-sets.md")]
pub mod singular_sets {}
