//! The cart's kinematics at the boundary: the exact zero-order-hold motion of the Rust
//! `Pose::advance`, so that a C loop simulates its cart with the same arithmetic as a Rust one.

use crate::error::{SordalenStatus, guard};
use crate::handle;
use crate::types::{SordalenCommand, SordalenPose, finite};
use sordalen::Command;

/// The pose reached from `pose` by holding `command` for `h` (s) (the exact solution of the
/// unicycle, eq. (1); the Rust `Pose::advance`), written to `out` (which may be `pose` itself).
/// Allocates nothing.
///
/// # Safety
/// `pose` and `command` must be null or valid; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_pose_advance(
    pose: *const SordalenPose,
    command: *const SordalenCommand,
    h: f64,
    out: *mut SordalenPose,
) -> SordalenStatus {
    guard("sordalen_pose_advance", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `pose` and `command`.
        let q = unsafe { handle::read(pose, "pose") }?.checked("pose")?;
        let u = unsafe { handle::read(command, "command") }?;
        let u = Command {
            v: finite("command.v", u.v)?,
            omega: finite("command.omega", u.omega)?,
        };
        let next = q.advance(u, finite("h", h)?);
        // SAFETY: `out` is writable by the caller's promise (read above, so aliasing is fine).
        unsafe { handle::write(out, next.into(), "out") }
    })
}
