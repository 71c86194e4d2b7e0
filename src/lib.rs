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
//! Modules follow the paper: [`pose`] (eq. (1)), [`frame`] (eqs. (2)–(4)),
//! [`circle`] (eqs. (5)–(13)), [`law`] (eqs. (14)–(16)). The core is `no_std`
//! (build with `--no-default-features --features libm`), generic over `f32`
//! and `f64`, and allocates nothing. On top of it: route planning from a few poses (module
//! `route`, feature `route`: Dubins and Reeds–Shepp routes into validated, owned paths) and
//! conversions to nalgebra's types (module `interop`, feature `nalgebra`).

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

pub mod circle;
pub mod frame;
#[cfg(feature = "nalgebra")]
pub mod interop;
pub mod law;
pub mod limits;
pub mod literal;
pub mod path;
#[cfg(feature = "plot")]
pub mod plot;
pub mod pose;
#[cfg(doc)]
pub mod proofs;
pub mod real;
#[cfg(feature = "robustness")]
pub mod robustness;
#[cfg(feature = "route")]
pub mod route;
#[cfg(feature = "scenario")]
pub mod scenario;
pub mod sequencer;
#[cfg(feature = "sim")]
pub mod sim;

pub use circle::CircleMap;
pub use frame::{ErrorPose, error_frame};
pub use law::{ArrivalError, Gains, GainsError, PointLaw};
pub use limits::Limits;
#[cfg(feature = "alloc")]
pub use path::OwnedPath;
pub use path::{Path, PathBase, PathError, Waypoint};
pub use pose::{Command, Pose, wrap_angle};
pub use real::Real;
#[cfg(feature = "alloc")]
pub use sequencer::OwnedSequencer;
pub use sequencer::{Phase, Sequencer, SequencerBase, Step};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
