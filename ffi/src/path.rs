//! A validated path behind a handle (the Rust `OwnedPath`): made from waypoints here, from a
//! route or a dense pose list in `route.rs`; its length and goal; its `_free`.

use crate::error::{SordalenStatus, guard};
use crate::handle;
use crate::types::{SordalenPose, SordalenWaypoint};
use sordalen::{Gains, OwnedPath, Waypoint};

/// A validated path p_1..p_n with the gains it was validated for: an opaque handle made by
/// `sordalen_path_new`, `sordalen_path_dubins`, `sordalen_path_reeds_shepp` or
/// `sordalen_path_fit`, and freed by `sordalen_path_free`. A sequencer made from it copies it.
pub struct SordalenPath {
    /// The path, owning its waypoints.
    pub(crate) path: OwnedPath<f64>,
}

/// Makes the path through the `count` waypoints p_1..p_{n−1} at `waypoints` to `goal` (p_n),
/// validated for the gains γ = `gamma`, k = `k`, and writes its handle to `out`. `count` must
/// be at least 1. An error names the waypoint (1-based; the goal is waypoint n = count + 1) and
/// the field, as the Rust `PathError` does. Allocates: the handle, and a copy of the waypoints
/// (the caller's array is not kept).
///
/// # Safety
/// `waypoints` must be null or point to `count` valid waypoints; `goal` null or valid; `out`
/// null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_new(
    waypoints: *const SordalenWaypoint,
    count: usize,
    goal: *const SordalenPose,
    gamma: f64,
    k: f64,
    out: *mut *mut SordalenPath,
) -> SordalenStatus {
    guard("sordalen_path_new", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `waypoints` and `goal`.
        let given = unsafe { handle::slice(waypoints, count, "waypoints") }?;
        let goal = unsafe { handle::read(goal, "goal") }?;
        let legs: Vec<Waypoint<f64>> = given.iter().map(|&w| w.into()).collect();
        let goal = sordalen::Pose::new(goal.x, goal.y, goal.theta);
        let path = OwnedPath::new(legs, goal, Gains::new(gamma, k)?)?;
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::give(out, SordalenPath { path }, "out") }
    })
}

/// The number n of poses of `path` (its waypoints and the goal), written to `out`. Allocates
/// nothing.
///
/// # Safety
/// `path` must be null or a live handle; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_len(
    path: *const SordalenPath,
    out: *mut usize,
) -> SordalenStatus {
    guard("sordalen_path_len", || {
        // SAFETY: the caller's promise on `path` and `out`.
        let path = unsafe { handle::borrow(path, "path") }?;
        unsafe { handle::write(out, path.path.len(), "out") }
    })
}

/// The waypoint p_`i` of `path` (1-based, 1 ≤ i ≤ n), its pose, speed, accuracy and stand-still
/// time, written to `out`; for the goal p_n the pose, with the other fields 0. Allocates
/// nothing.
///
/// # Safety
/// `path` must be null or a live handle; `out` null or writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_waypoint(
    path: *const SordalenPath,
    i: usize,
    out: *mut SordalenWaypoint,
) -> SordalenStatus {
    guard("sordalen_path_waypoint", || {
        handle::check_out(out, "out")?;
        // SAFETY: the caller's promise on `path`.
        let path = unsafe { handle::borrow(path, "path") }?;
        let n = path.path.len();
        let w = match i.checked_sub(1).and_then(|k| path.path.waypoints().get(k)) {
            Some(w) => SordalenWaypoint {
                x: w.pose.x,
                y: w.pose.y,
                theta: w.pose.theta,
                v: w.v,
                eps: w.eps,
                dwell: w.dwell,
            },
            None if i == n => {
                let g = path.path.goal();
                SordalenWaypoint {
                    x: g.x,
                    y: g.y,
                    theta: g.theta,
                    ..SordalenWaypoint::default()
                }
            }
            None => {
                return Err(crate::types::invalid(
                    "i",
                    format!("{i} is not a pose of the path (1 to {n})"),
                ));
            }
        };
        // SAFETY: `out` is writable by the caller's promise.
        unsafe { handle::write(out, w, "out") }
    })
}

/// Frees `path`; null is accepted and does nothing. Using the handle after this call is the
/// caller's error (undefined behaviour), as is freeing it twice.
///
/// # Safety
/// `path` must be null or a live handle made by this library.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn sordalen_path_free(path: *mut SordalenPath) {
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: the caller's promise on `path`.
        unsafe { handle::free(path) }
    }));
}
