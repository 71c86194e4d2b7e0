//! The Section III sequencer behind a handle (the Rust `OwnedSequencer`): its constructor from
//! a path, the settings and the limits; its step, arrival, re-engagement and speed limit.

use crate::error::{SordalenStatus, guard};
use crate::handle;
use crate::path::SordalenPath;
use crate::types::invalid;
use crate::types::{SordalenConfig, SordalenLimits, SordalenPose, SordalenStep, finite};
use sordalen::limits::SpeedLimit;
use sordalen::sequencer::Config;
use sordalen::{OwnedSequencer, Pose};

/// The kind of a speed limit (`sordalen_sequencer_set_speed_limit`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SordalenSpeedLimit {
    /// No speed limit (the value is not read).
    None = 0,
    /// |v| ≤ the value (m/s), finite and > 0.
    Absolute = 1,
    /// Every speed of the run times the value, finite and in (0, 1].
    Fraction = 2,
}

/// A sequencer that owns a copy of its path: an opaque handle made by `sordalen_sequencer_new`
/// and freed by `sordalen_sequencer_free`.
pub struct SordalenSequencer {
    /// The sequencer.
    seq: OwnedSequencer<f64>,
}

/// Fills `out` with the default sequencer settings (those of the Rust `Config::default`).
/// Allocates nothing.
///
/// # Safety
/// `out` must be null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_config_default(out: *mut SordalenConfig) -> SordalenStatus {
    guard("sordalen_config_default", || {
        // SAFETY: the caller's promise on `out`.
        unsafe { handle::write(out, Config::<f64>::default().into(), "out") }
    })
}

/// Fills `out` with the paper's rules as printed (the Rust `Config::paper`). Allocates nothing.
///
/// # Safety
/// `out` must be null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_config_paper(out: *mut SordalenConfig) -> SordalenStatus {
    guard("sordalen_config_paper", || {
        // SAFETY: the caller's promise on `out`.
        unsafe { handle::write(out, Config::<f64>::paper().into(), "out") }
    })
}

/// Makes the sequencer at I = 1, t = 0 on a copy of `path` (the gains are the path's) with the
/// settings `config` (null for the defaults) and the actuator limits `limits` (null for none),
/// and writes its handle to `out`. `path` may be freed at once after. An error names the
/// setting. Allocates: the handle and the copy of the path.
///
/// # Safety
/// `path` must be null or a live handle; `config` and `limits` null or valid; `out` null or
/// writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_new(
    path: *const SordalenPath,
    config: *const SordalenConfig,
    limits: *const SordalenLimits,
    out: *mut *mut SordalenSequencer,
) -> SordalenStatus {
    guard("sordalen_sequencer_new", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `path`, `config` and `limits`.
        let path = unsafe { handle::borrow(path, "path") }?.path.clone();
        let config = match unsafe { config.as_ref() } {
            Some(c) => c.checked()?,
            None => Config::default(),
        };
        let limits = unsafe { handle::read_or(limits, SordalenLimits::default()) }.checked()?;
        let seq = OwnedSequencer::new(path, config)?.with_limits(limits);
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::give(out, SordalenSequencer { seq }, "out") }
    })
}

/// One step of `seq` at time `t` (s) and the measured pose (`x`, `y`, `theta`): the command to
/// hold until the next sample, the index I and phase after the step's switch, written to
/// `out`. Call it at every sample; times must not decrease from one call to the next. Once
/// arrived the command is exactly zero until `sordalen_sequencer_reengage`. Allocates nothing.
///
/// # Safety
/// `seq` must be null or a live handle, not used by another thread during the call; `out` null
/// or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_step(
    seq: *mut SordalenSequencer,
    t: f64,
    x: f64,
    y: f64,
    theta: f64,
    out: *mut SordalenStep,
) -> SordalenStatus {
    guard("sordalen_sequencer_step", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `seq`.
        let seq = unsafe { handle::borrow_mut(seq, "seq") }?;
        let q = Pose::new(finite("x", x)?, finite("y", y)?, finite("theta", theta)?);
        let step = seq.seq.step(finite("t", t)?, &q);
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::write(out, step.into(), "out") }
    })
}

/// Whether `seq` has arrived at p_n (latched: true from the step that arrived until
/// `sordalen_sequencer_reengage`), written to `out`. Allocates nothing.
///
/// # Safety
/// `seq` must be null or a live handle; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_arrived(
    seq: *const SordalenSequencer,
    out: *mut bool,
) -> SordalenStatus {
    guard("sordalen_sequencer_arrived", || {
        // SAFETY: the caller's promise on `seq` and `out`.
        let seq = unsafe { handle::borrow(seq, "seq") }?;
        unsafe { handle::write(out, seq.seq.arrived(), "out") }
    })
}

/// The goal p_n of `seq`'s path, written to `out`. Allocates nothing.
///
/// # Safety
/// `seq` must be null or a live handle; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_goal(
    seq: *const SordalenSequencer,
    out: *mut SordalenPose,
) -> SordalenStatus {
    guard("sordalen_sequencer_goal", || {
        // SAFETY: the caller's promise on `seq` and `out`.
        let seq = unsafe { handle::borrow(seq, "seq") }?;
        unsafe { handle::write(out, seq.seq.path().goal().into(), "out") }
    })
}

/// Drives the cart to p_n again from time `t` (s), after an arrival or during the alignment:
/// the terminal leg restarts from rest and arrival is decided afresh at the next step. A no-op
/// before the terminal leg. Allocates nothing.
///
/// # Safety
/// `seq` must be null or a live handle, not used by another thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_reengage(
    seq: *mut SordalenSequencer,
    t: f64,
) -> SordalenStatus {
    guard("sordalen_sequencer_reengage", || {
        // SAFETY: the caller's promise on `seq`.
        let seq = unsafe { handle::borrow_mut(seq, "seq") }?;
        seq.seq.reengage(finite("t", t)?);
        Ok(())
    })
}

/// Sets the speed limit of `seq` at any time between two steps: `kind` is one of the
/// `SordalenSpeedLimit` constants, `value` its speed (m/s) or fraction (not read for
/// `SORDALEN_SPEED_LIMIT_NONE`). It acts through the curvature-keeping time scaling of the
/// limits and is blended in over the Rust crate's `SPEED_LIMIT_RAMP` seconds, so that v does not
/// jump (the Rust `Sequencer::set_speed_limit`). An invalid value is an error and changes
/// nothing. Allocates nothing.
///
/// # Safety
/// `seq` must be null or a live handle, not used by another thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_set_speed_limit(
    seq: *mut SordalenSequencer,
    kind: u32,
    value: f64,
) -> SordalenStatus {
    guard("sordalen_sequencer_set_speed_limit", || {
        // SAFETY: the caller's promise on `seq`.
        let seq = unsafe { handle::borrow_mut(seq, "seq") }?;
        let limit = match kind {
            0 => SpeedLimit::None,
            1 => SpeedLimit::Absolute(value),
            2 => SpeedLimit::Fraction(value),
            other => {
                return Err(invalid(
                    "kind",
                    format!("{other} is not 0 (none), 1 (absolute) or 2 (fraction)"),
                ));
            }
        };
        seq.seq.set_speed_limit(limit)?;
        Ok(())
    })
}

/// Frees `seq`; null is accepted and does nothing. Using the handle after this call is the
/// caller's error (undefined behaviour), as is freeing it twice.
///
/// # Safety
/// `seq` must be null or a live handle made by `sordalen_sequencer_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_sequencer_free(seq: *mut SordalenSequencer) {
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: the caller's promise on `seq`.
        unsafe { handle::free(seq) }
    }));
}
