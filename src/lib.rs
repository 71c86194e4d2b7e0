//! # sordalen
//!
//! The piecewise-smooth feedback law of O. J. Sørdalen and C. Canudas de Wit,
//! "Exponential Control Law for a Mobile Robot: Extension to Path Following",
//! *IEEE Transactions on Robotics and Automation* 9(6), 1993, for a cart with
//! unicycle kinematics q̇ = G(q)u, eq. (1).
//!
//! The pose error q_e is mapped onto the circles through the reference
//! (arc length a, heading error α); the law of eqs. (14)–(15) then gives the
//! closed loop ȧ = −γ·b1²·a, α̇ = −k·α of eq. (16).
//!
//! **The point law**, to a pose:
//!
//! ```
//! use sordalen::{Gains, PointLaw, Pose};
//!
//! let law = PointLaw::new(Gains::new(1.35, 4.60)?, Pose::new(0.0, 0.0, 0.0));
//! let mut q = Pose::new(0.0, 1.0, core::f64::consts::FRAC_PI_2);
//! for _ in 0..20_000 {
//!     q = q.advance(law.command(&q), 1e-3); // 20 s at 1 kHz, zero-order hold
//! }
//! assert!(q.x.hypot(q.y) < 1e-6 && q.theta.abs() < 1e-6);
//! # Ok::<(), sordalen::GainsError>(())
//! ```
//!
//! **Path following** (Section III): waypoints p_1..p_{n−1} with a speed v_i and an accuracy ε_i
//! each, and a goal p_n, followed by the [`Sequencer`], which switches targets, shapes the speed
//! and arrives at rest:
//!
//! ```
//! use sordalen::{Gains, Path, Pose, Sequencer, Waypoint, sequencer::Config};
//! use core::f64::consts::FRAC_PI_2;
//!
//! let legs = [
//!     Waypoint::new(Pose::new(1.0, 1.0, FRAC_PI_2), 0.0, 0.001), // pose, v_i, ε_i
//!     Waypoint::new(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.01),
//! ];
//! let path = Path::new(&legs, Pose::new(2.0, 3.0, 0.0), Gains::new(2.0, 2.0)?)?;
//! let mut seq = Sequencer::new(path, Config::default())?; // the gains are the path's
//! let mut q = Pose::new(0.9, 0.9, 0.5);
//! for k in 0..60_000 {
//!     q = q.advance(seq.step(k as f64 * 1e-3, &q).command, 1e-3);
//! }
//! assert!(seq.arrived() && (q.x - 2.0).hypot(q.y - 3.0) < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **Route planning** (feature `route`, on by default): a few poses and a turning radius become a
//! validated path, here one that a controller struct owns ([`OwnedSequencer`], feature `alloc`):
//!
//! ```
//! # #[cfg(feature = "route")] {
//! use sordalen::{Gains, OwnedSequencer, Pose, route::Planner, sequencer::Config};
//!
//! let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0)?)?; // r_min [m], v_cruise [m/s]
//! let poses = [Pose::new(0.0, 0.0, 0.0), Pose::new(2.0, 1.0, 1.5), Pose::new(0.0, 2.0, 3.1)];
//! let mut seq = OwnedSequencer::new(planner.reeds_shepp(&poses)?.into_path()?, Config::default())?;
//! let mut q = poses[0];
//! for k in 0..100_000 {
//!     q = q.advance(seq.step(k as f64 * 1e-3, &q).command, 1e-3);
//! }
//! assert!(seq.arrived());
//! # }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modules follow the paper: [`pose`] (eq. (1)), [`frame`] (eqs. (2)–(4)),
//! [`circle`] (eqs. (5)–(13)), [`law`] (eqs. (14)–(16)), [`path`] and [`sequencer`]
//! (Section III). The core is `no_std` (build with `--no-default-features --features libm`),
//! generic over `f32` and `f64`, and allocates nothing. Extending it: [`limits`] (actuator limits
//! by time scaling), `route` (route planning, feature `route`) and `interop` (nalgebra's types,
//! feature `nalgebra`). On top: `sim`, `scenario`, `plot` and `robustness` (features of the same
//! names), which the command-line tool `sordalen` (package `sordalen-cli`) uses.

#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![cfg_attr(docsrs, feature(doc_cfg))]

#[cfg(feature = "alloc")]
extern crate alloc;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "sordalen needs the `std` feature or the `libm` feature for its floating-point functions"
);

// The module tree is the file tree, and it shows the layers (checked by tests/layers.rs):
// `control` is the paper's law and sequencer with the rules and limits they run under (no_std,
// allocation-free); `ext` extends it for a robot (route planning, nalgebra's types); `tools` sits
// on top with std (the simulator, scenario files, figures, Monte Carlo sweeps). No module imports
// from a layer above its own. The re-exports below keep the paths a user writes short
// (`sordalen::law`, `sordalen::limits`, `sordalen::sim`).

pub mod control;
pub mod ext;
pub mod tools;

pub use control::{circle, controller, frame, law, limits, literal, path, pose, real, sequencer};
#[cfg(feature = "nalgebra")]
pub use ext::interop;
#[cfg(feature = "route")]
pub use ext::route;
#[cfg(feature = "plot")]
pub use tools::plot;
#[cfg(feature = "sim")]
pub use tools::pursuit;
#[cfg(feature = "robustness")]
pub use tools::robustness;
#[cfg(feature = "scenario")]
pub use tools::scenario;
#[cfg(feature = "sim")]
pub use tools::sim;
#[cfg(feature = "scenario")]
pub use tools::sweep;

// The proofs of `proofs/`, in the API docs.
#[cfg(doc)]
pub mod proofs;

pub use circle::CircleMap;
pub use controller::{Controller, Hybrid};
pub use frame::{ErrorPose, error_frame};
pub use law::{ArrivalError, Gains, GainsError, PointController, PointLaw};
pub use limits::{Limited, Limits, LimitsError, SpeedLimit};
#[cfg(feature = "alloc")]
pub use path::OwnedPath;
pub use path::{Path, PathBase, PathError, Waypoint};
pub use pose::{Command, Pose, wrap_angle};
pub use real::Real;
#[cfg(feature = "alloc")]
pub use sequencer::OwnedSequencer;
pub use sequencer::{Config, ConfigError, Phase, Sequencer, SequencerBase, Step};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
