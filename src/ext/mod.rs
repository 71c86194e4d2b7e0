//! What extends the controller for a robot: route planning through a few poses (`route`, feature
//! `route`) and nalgebra's types (`interop`, feature `nalgebra`).
//!
//! These modules import from [`crate::control`] and nothing from [`crate::tools`]
//! (tests/layers.rs).

#[cfg(feature = "nalgebra")]
pub mod interop;
#[cfg(feature = "route")]
pub mod route;
