//! The scenario loader on arbitrary bytes: `Scenario::from_toml` never panics; an accepted
//! scenario's accessors never panic, and a short accepted run never panics and, when it succeeds,
//! has only finite samples.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sordalen::scenario::Scenario;
use sordalen::sim::Mode;

/// Runs longer than this many steps are not simulated (they are validated only), to keep the
/// fuzzer fast.
const MAX_FUZZ_STEPS: f64 = 2_000.0;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = match Scenario::from_toml(text) {
        Ok(s) => s,
        Err(e) => {
            // The message is built without panicking.
            let _ = e.to_string();
            return;
        }
    };
    let _ = scenario.poses();
    let _ = scenario.path();
    let _ = scenario.warnings();
    assert!(scenario.start_arc_length().is_finite());
    let settings = scenario.settings();
    let h = match settings.mode {
        Mode::Continuous { step } => step,
        Mode::Sampled { period } => period,
    };
    if settings.duration / h > MAX_FUZZ_STEPS {
        return;
    }
    if let Ok(outcome) = scenario.run() {
        for s in &outcome.samples {
            assert!(
                [
                    s.t,
                    s.pose.x,
                    s.pose.y,
                    s.pose.theta,
                    s.command.v,
                    s.command.omega
                ]
                .iter()
                .all(|x| x.is_finite()),
                "non-finite sample {s:?}"
            );
        }
    }
});
