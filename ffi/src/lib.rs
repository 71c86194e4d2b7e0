//! The C ABI of `sordalen` (proofs/ffi.md): the point law and the path-following sequencer of
//! Sørdalen and Canudas de Wit (1993) for C and C++, built as `libsordalen.a` and
//! `libsordalen.so`, with the header `include/sordalen.h` generated from this crate by cbindgen.
//!
//! The rules of the boundary:
//! - f64 throughout; handles are opaque (`SordalenPointLaw`, `SordalenPath`,
//!   `SordalenSequencer`), each made by a `_new` (or a path constructor) and freed by its
//!   `_free`, which accepts null.
//! - Every function returns a `SordalenStatus` and writes its results through out-pointers,
//!   which it leaves untouched on an error; the message of the last error on the calling thread
//!   is `sordalen_last_error()`, naming the argument, field, waypoint or route pose at fault.
//! - A null pointer, a NaN or an infinity, a zero or impossible length, an enumeration value
//!   outside its constants give an error code, never undefined behaviour. A handle used after
//!   its `_free`, or a pointer to fewer elements than the length given, is the caller's error.
//! - No panic crosses the boundary: every entry point runs in `catch_unwind`
//!   ([`error::guard`]), and a panic caught there is `SORDALEN_STATUS_INTERNAL`.
//! - What allocates: the constructors of handles (and of a path, its copy of the waypoints);
//!   stepping, commands, arrival, `_free`, the settings' defaults and the error message do
//!   not allocate (a failed call formats its message). The library links Rust's `std`, and so
//!   the platform's allocator; the crate's `no_std` core is not reachable through this ABI.
//!
//! This crate allows `unsafe`, which the `sordalen` crate forbids: the boundary dereferences the
//! caller's raw pointers. Every dereference is in [`handle`] (and the copy of the message in
//! [`error`]), each block small with its SAFETY comment; the other modules call those
//! functions.

#![allow(unsafe_code)]

pub mod error;
pub mod handle;
pub mod path;
pub mod point;
pub mod pose;
pub mod route;
pub mod sequencer;
pub mod types;

pub use error::SordalenStatus;

/// The version of this ABI: raised at every change of a signature, a struct or the meaning of
/// a status. Compare it with `sordalen_abi_version()` at start-up.
pub const SORDALEN_ABI_VERSION: u32 = 1;

/// The ABI version of the library linked, `SORDALEN_ABI_VERSION` of the header it was built
/// from. Allocates nothing.
#[unsafe(no_mangle)]
pub extern "C" fn sordalen_abi_version() -> u32 {
    // A constant: nothing here can panic.
    SORDALEN_ABI_VERSION
}

/// The version of the `sordalen` crate behind the library, a NUL-terminated string such as
/// "0.1.0" (static: never freed). Allocates nothing.
#[unsafe(no_mangle)]
pub extern "C" fn sordalen_version() -> *const core::ffi::c_char {
    // A constant: nothing here can panic.
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}
