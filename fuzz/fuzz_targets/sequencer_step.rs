//! `Sequencer::step` on arbitrary f64 bit patterns: a path of two or three poses (with speeds,
//! accuracies and a stand-still) and gains from the input, kept when `Path::new` and
//! `Sequencer::new` accept them, then a sequence of samples (t, x, y, θ) with t non-decreasing.
//! No panic, and a finite command whenever the sample is finite.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sordalen::sequencer::Config;
use sordalen::{Gains, Path, Pose, Sequencer, Waypoint};

/// Reads the next f64 (8 bytes, little-endian bit pattern) of `data`.
fn next(data: &mut &[u8]) -> Option<f64> {
    let (head, rest) = data.split_first_chunk::<8>()?;
    *data = rest;
    Some(f64::from_bits(u64::from_le_bytes(*head)))
}

fuzz_target!(|data: &[u8]| {
    let mut data = data;
    let Some(selector) = data.split_first() else {
        return;
    };
    data = selector.1;
    let legs = usize::from(selector.0 % 2) + 1;
    let mut read = || next(&mut data);
    let (Some(gamma), Some(k)) = (read(), read()) else {
        return;
    };
    let Ok(gains) = Gains::new(gamma, k) else {
        return;
    };
    let mut waypoints = Vec::new();
    for _ in 0..legs {
        let (Some(x), Some(y), Some(th), Some(v), Some(eps), Some(dwell)) =
            (read(), read(), read(), read(), read(), read())
        else {
            return;
        };
        waypoints.push(Waypoint::new(Pose::new(x, y, th), v, eps).with_dwell(dwell));
    }
    let (Some(x), Some(y), Some(th)) = (read(), read(), read()) else {
        return;
    };
    let Ok(path) = Path::new(&waypoints, Pose::new(x, y, th), gains) else {
        return;
    };
    let Ok(mut seq) = Sequencer::new(path, Config::default()) else {
        return;
    };
    let mut t = 0.0_f64;
    while let (Some(dt), Some(x), Some(y), Some(th)) = (read(), read(), read(), read()) {
        // t non-decreasing, as `step` requires; a NaN or negative increment keeps t.
        if dt > 0.0 && (t + dt).is_finite() {
            t += dt;
        }
        let q = Pose::new(x, y, th);
        let s = seq.step(t, &q);
        if x.is_finite() && y.is_finite() && th.is_finite() {
            assert!(
                s.command.v.is_finite() && s.command.omega.is_finite(),
                "non-finite command {:?} at t = {t:e}, q = {q:?}",
                s.command
            );
        }
    }
});
