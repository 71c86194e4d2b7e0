//! The controller: the paper's law and path-following sequencer (eqs. (1)–(27)), with the rules
//! the sequencer adds to the printed ones and the actuator limits the law and the sequencer run
//! under. `no_std`, generic over `f32` and `f64`, and allocation-free in every step.
//!
//! Nothing here imports from [`crate::ext`] or [`crate::tools`] (tests/layers.rs). The modules
//! follow the paper: [`pose`] (eq. (1)), [`frame`] (eqs. (2)–(4)), [`circle`] (eqs. (5)–(13)),
//! [`law`] (eqs. (14)–(16)), [`path`] and [`sequencer`] (Section III); [`limits`] scales their
//! commands in time (proofs/limits.md), `literal` (hidden: a test and bench baseline) keeps the printed equations, and [`real`] is the
//! scalar they are generic over.

pub mod circle;
pub mod controller;
pub mod frame;
pub mod law;
pub mod limits;
// Hidden from the documentation: a transcription of the printed equations that tests/literal.rs
// and benches/control.rs measure the real forms against, not an API.
#[doc(hidden)]
pub mod literal;
pub mod path;
pub mod pose;
pub mod real;
pub mod sequencer;
