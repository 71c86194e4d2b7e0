//! The control step allocates nothing (proofs/performance.md §2).
//!
//! A counting global allocator records every allocation of the current thread; the test harness's
//! own threads do not disturb the count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;
use common::fixtures::{CORRIDOR_GOAL, corridor_gains, corridor_path};

use sordalen::sequencer::Config;
use sordalen::{ErrorPose, PointLaw, Pose, Sequencer, circle};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// The library forbids `unsafe`; implementing `GlobalAlloc` needs it, so this test crate allows it
// for the allocator alone, which only counts and delegates to `System`.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Checks proofs/performance.md §2: circle::eval, PointLaw::command and Sequencer::step perform no
/// heap allocation, over a whole corridor run at 1 kHz (every phase, every switch, arrival).
#[test]
fn control_step_allocates_nothing() {
    let mut seq = Sequencer::new(corridor_path(), Config::default()).expect("valid config");
    let law = PointLaw::new(corridor_gains(), CORRIDOR_GOAL);
    let (h, mut q) = (1e-3, Pose::new(0.9, 0.9, 0.5));

    let before = allocations();
    let mut phases_seen = 0u32;
    for k in 0..40_000 {
        let step = seq.step(k as f64 * h, &q);
        phases_seen |= 1 << (step.phase as u32);
        let z = circle::eval(&ErrorPose::new(q.x, q.y, q.theta));
        let u = law.command(&q);
        std::hint::black_box((z, u));
        q = q.advance(step.command, h);
    }
    let after = allocations();

    assert_eq!(after - before, 0, "the control step allocated");
    // The run went through the start, transit, terminal, align and arrived phases.
    assert!(
        phases_seen.count_ones() >= 5,
        "phases seen: {phases_seen:#b}"
    );
    // The counter does count: a Vec allocates.
    let v: Vec<u8> = Vec::with_capacity(16);
    std::hint::black_box(&v);
    assert!(
        allocations() > after,
        "the counting allocator saw no allocation"
    );
}
