//! The C ABI's entry points (`sordalen-ffi`) on arbitrary bytes: waypoints, a goal, gains,
//! planner settings, dense and route poses, lengths (0 included), speed limits and steps from
//! f64 bit patterns (NaN, infinities, subnormals), with null pointers where a flag byte says
//! so. No entry point may return `SORDALEN_STATUS_INTERNAL` (a caught panic), and every handle
//! made is freed (proofs/ffi.md §4).
#![no_main]
#![allow(unsafe_code)] // the target calls the C ABI as C does

use libfuzzer_sys::fuzz_target;
use sordalen_ffi::SordalenStatus;
use sordalen_ffi::path::{sordalen_path_free, sordalen_path_new};
use sordalen_ffi::point::{
    sordalen_point_law_free, sordalen_point_law_new, sordalen_point_law_step,
};
use sordalen_ffi::pose::sordalen_pose_advance;
use sordalen_ffi::route::{
    SordalenDensePose, SordalenFit, SordalenPlanner, SordalenRoutePose, sordalen_path_fit,
    sordalen_path_reeds_shepp, sordalen_planner_default,
};
use sordalen_ffi::sequencer::{
    sordalen_sequencer_free, sordalen_sequencer_new, sordalen_sequencer_set_speed_limit,
    sordalen_sequencer_step,
};
use sordalen_ffi::types::{SordalenCommand, SordalenPose, SordalenStep, SordalenWaypoint};
use std::ptr::{null, null_mut};

/// The bytes read as f64 bit patterns, little-endian, zero past the end.
struct Numbers<'a> {
    data: &'a [u8],
    at: usize,
}

impl Numbers<'_> {
    fn next(&mut self) -> f64 {
        let mut bytes = [0u8; 8];
        for b in &mut bytes {
            *b = self.data.get(self.at).copied().unwrap_or(0);
            self.at += 1;
        }
        f64::from_bits(u64::from_le_bytes(bytes))
    }
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
}

fn ok(status: SordalenStatus) {
    assert_ne!(
        status,
        SordalenStatus::Internal,
        "a panic was caught at the boundary"
    );
}

fuzz_target!(|data: &[u8]| {
    let mut n = Numbers { data, at: 0 };
    let flags = n.byte();
    let count = usize::from(n.byte() % 8);
    let legs: Vec<SordalenWaypoint> = (0..count)
        .map(|_| SordalenWaypoint {
            x: n.next(),
            y: n.next(),
            theta: n.next(),
            v: n.next(),
            eps: n.next(),
            dwell: n.next(),
        })
        .collect();
    let goal = SordalenPose {
        x: n.next(),
        y: n.next(),
        theta: n.next(),
    };
    let (gamma, k) = (n.next(), n.next());
    let goal_ptr: *const SordalenPose = if flags & 1 == 0 { &goal } else { null() };
    let mut path = null_mut();
    // SAFETY (all calls): pointers are valid or null, lengths those of the vectors.
    ok(unsafe { sordalen_path_new(legs.as_ptr(), legs.len(), goal_ptr, gamma, k, &mut path) });

    let mut planner: SordalenPlanner = unsafe { std::mem::zeroed() };
    ok(unsafe { sordalen_planner_default(n.next().abs(), n.next().abs(), gamma, k, &mut planner) });
    if flags & 2 != 0 {
        planner.omega_max = n.next();
        planner.lateral_accel = n.next();
    }
    let route: Vec<SordalenRoutePose> = legs
        .iter()
        .map(|w| SordalenRoutePose {
            x: w.x,
            y: w.y,
            theta: w.theta,
            speed: w.v,
            has_speed: w.dwell > 0.0,
        })
        .collect();
    let dense: Vec<SordalenDensePose> = legs
        .iter()
        .map(|w| SordalenDensePose {
            x: w.x,
            y: w.y,
            theta: w.theta,
            has_theta: w.eps > 0.0,
        })
        .collect();
    if flags & 4 != 0 {
        let mut other = null_mut();
        ok(unsafe { sordalen_path_reeds_shepp(&planner, route.as_ptr(), route.len(), &mut other) });
        unsafe { sordalen_path_free(other) };
    }
    if flags & 8 != 0 {
        let fit = SordalenFit {
            tolerance: n.next(),
            heading_tolerance: n.next(),
        };
        let fit_ptr: *const SordalenFit = if flags & 16 == 0 { &fit } else { null() };
        let mut other = null_mut();
        ok(unsafe {
            sordalen_path_fit(
                &planner,
                dense.as_ptr(),
                dense.len(),
                fit_ptr,
                &mut other,
                null_mut(),
            )
        });
        unsafe { sordalen_path_free(other) };
    }

    let mut out: SordalenStep = unsafe { std::mem::zeroed() };
    if !path.is_null() {
        let mut seq = null_mut();
        ok(unsafe { sordalen_sequencer_new(path, null(), null(), &mut seq) });
        ok(unsafe { sordalen_sequencer_set_speed_limit(seq, u32::from(n.byte() % 4), n.next()) });
        for i in 0..usize::from(n.byte() % 16) {
            let out_ptr: *mut SordalenStep = if flags & 32 != 0 && i == 0 {
                null_mut()
            } else {
                &mut out
            };
            ok(unsafe {
                sordalen_sequencer_step(seq, n.next(), n.next(), n.next(), n.next(), out_ptr)
            });
        }
        unsafe { sordalen_sequencer_free(seq) };
        unsafe { sordalen_path_free(path) };
    }

    let mut law = null_mut();
    ok(unsafe { sordalen_point_law_new(gamma, k, goal_ptr, null(), &mut law) });
    let mut q = SordalenPose {
        x: n.next(),
        y: n.next(),
        theta: n.next(),
    };
    ok(unsafe { sordalen_point_law_step(law, n.next(), q.x, q.y, q.theta, &mut out) });
    let u = SordalenCommand {
        v: out.v,
        omega: out.omega,
    };
    ok(unsafe { sordalen_pose_advance(&q, &u, n.next(), &mut q) });
    unsafe { sordalen_point_law_free(law) };
});
