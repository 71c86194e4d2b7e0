//! The point law to one pose (Section II, eqs. (14)–(16)) behind a handle: its constructor from
//! the gains, the reference and the limits, its arrival tolerances, its stateless command and
//! its step as a controller (the Rust `PointLaw` and `PointController`).

use crate::error::{SordalenStatus, guard};
use crate::handle;
use crate::types::{SordalenCommand, SordalenLimits, SordalenPose, SordalenStep, finite};
use sordalen::{Controller, Gains, PointController, PointLaw, Pose};

/// A point law towards one reference pose, stepped as a controller: an opaque handle made by
/// `sordalen_point_law_new` and freed by `sordalen_point_law_free`.
pub struct SordalenPointLaw {
    /// The law and its controller state (the last command under acceleration limits).
    controller: PointController<f64>,
}

/// Makes the point law with the gains γ = `gamma`, k = `k` (finite and > 0) towards
/// `reference`, under `limits` (null for none), with the default arrival tolerances (1.5e-8 m
/// and rad), and writes its handle to `out`. Allocates the handle.
///
/// # Safety
/// `reference` and `limits` must be null or valid; `out` must be null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_new(
    gamma: f64,
    k: f64,
    reference: *const SordalenPose,
    limits: *const SordalenLimits,
    out: *mut *mut SordalenPointLaw,
) -> SordalenStatus {
    guard("sordalen_point_law_new", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `reference` and `limits`.
        let reference = unsafe { handle::read(reference, "reference") }?.checked("reference")?;
        let limits = unsafe { handle::read_or(limits, SordalenLimits::default()) }.checked()?;
        let law = PointLaw::new(Gains::new(gamma, k)?, reference).with_limits(limits);
        // SAFETY: `out` checked writable above by the caller's promise.
        unsafe {
            handle::give(
                out,
                SordalenPointLaw {
                    controller: law.controller(),
                },
                "out",
            )
        }
    })
}

/// Sets the arrival tolerances of `law`: the distance (m) and the heading (rad), both finite
/// and > 0 (the distance raised to the floor of the reference's coordinates where that is
/// larger). The controller starts again from rest. Allocates nothing.
///
/// # Safety
/// `law` must be null or a live handle, not used by another thread during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_set_arrival(
    law: *mut SordalenPointLaw,
    distance: f64,
    heading: f64,
) -> SordalenStatus {
    guard("sordalen_point_law_set_arrival", || {
        // SAFETY: the caller's promise on `law`.
        let law = unsafe { handle::borrow_mut(law, "law") }?;
        let new = law.controller.law().with_arrival(distance, heading)?;
        law.controller = new.controller();
        Ok(())
    })
}

/// The stateless command of `law` at the pose `pose` (eqs. (14)–(15) with the law's arrival
/// rule, scaled to the velocity limits), written to `out`. Allocates nothing.
///
/// # Safety
/// `law` must be null or a live handle; `pose` null or valid; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_command(
    law: *const SordalenPointLaw,
    pose: *const SordalenPose,
    out: *mut SordalenCommand,
) -> SordalenStatus {
    guard("sordalen_point_law_command", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `law` and `pose`.
        let law = unsafe { handle::borrow(law, "law") }?;
        let q = unsafe { handle::read(pose, "pose") }?.checked("pose")?;
        let u = law.controller.law().command(&q);
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::write(out, u.into(), "out") }
    })
}

/// One step of `law` as a controller at time `t` (s) and the measured pose (`x`, `y`,
/// `theta`): the command after all the limits (the acceleration limits from the last step's
/// command; the first step starts from rest), the phase (`START`, `ALIGN` or `ARRIVED`) and the
/// circle coordinates, written to `out`. Times must not decrease from one call to the next.
/// Allocates nothing.
///
/// # Safety
/// `law` must be null or a live handle, not used by another thread during the call; `out` null
/// or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_step(
    law: *mut SordalenPointLaw,
    t: f64,
    x: f64,
    y: f64,
    theta: f64,
    out: *mut SordalenStep,
) -> SordalenStatus {
    guard("sordalen_point_law_step", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `law`.
        let law = unsafe { handle::borrow_mut(law, "law") }?;
        let q = Pose::new(finite("x", x)?, finite("y", y)?, finite("theta", theta)?);
        let step = law.controller.step(finite("t", t)?, &q);
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::write(out, step.into(), "out") }
    })
}

/// Whether `law` was within both arrival tolerances at its last step, written to `out`.
/// Allocates nothing.
///
/// # Safety
/// `law` must be null or a live handle; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_arrived(
    law: *const SordalenPointLaw,
    out: *mut bool,
) -> SordalenStatus {
    guard("sordalen_point_law_arrived", || {
        // SAFETY: the caller's promise on `law` and `out`.
        let law = unsafe { handle::borrow(law, "law") }?;
        unsafe { handle::write(out, law.controller.arrived(), "out") }
    })
}

/// Frees `law`; null is accepted and does nothing. Using the handle after this call is the
/// caller's error (undefined behaviour), as is freeing it twice.
///
/// # Safety
/// `law` must be null or a live handle made by `sordalen_point_law_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_point_law_free(law: *mut SordalenPointLaw) {
    // A drop does not panic here (the handle owns plain numbers), but no unwind may cross.
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: the caller's promise on `law`.
        unsafe { handle::free(law) }
    }));
}
