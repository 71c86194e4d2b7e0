//! `PointLaw::command` on arbitrary f64 bit patterns for the pose, the reference and the gains:
//! no panic, and a finite command for finite input and gains that `Gains::new` accepts.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sordalen::{Gains, PointLaw, Pose};

fuzz_target!(|data: &[u8]| {
    // Eight f64 bit patterns, little-endian (x, y, θ, x_r, y_r, θ_r, γ, k); missing bytes are
    // zero.
    let mut bytes = [0u8; 64];
    let n = data.len().min(64);
    bytes[..n].copy_from_slice(&data[..n]);
    let v: [f64; 8] = core::array::from_fn(|i| {
        f64::from_bits(u64::from_le_bytes(
            bytes[8 * i..8 * i + 8].try_into().unwrap_or_default(),
        ))
    });
    let Ok(gains) = Gains::new(v[6], v[7]) else {
        return;
    };
    let q = Pose::new(v[0], v[1], v[2]);
    let q_r = Pose::new(v[3], v[4], v[5]);
    let u = PointLaw::new(gains, q_r).command(&q);
    if v[..6].iter().all(|x| x.is_finite()) {
        assert!(
            u.v.is_finite() && u.omega.is_finite(),
            "non-finite command {u:?} at q = {q:?}, q_r = {q_r:?}, gains = {gains:?}"
        );
    }
});
