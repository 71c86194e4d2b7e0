//! `circle::eval` on arbitrary f64 bit patterns: no panic, and every output finite for finite
//! input (proofs/singular-sets.md §5), with α and θ_d in (−π, π].
#![no_main]

use libfuzzer_sys::fuzz_target;
use sordalen::{ErrorPose, circle};

fuzz_target!(|data: &[u8]| {
    // Three f64 bit patterns, little-endian; missing bytes are zero.
    let mut bytes = [0u8; 24];
    let n = data.len().min(24);
    bytes[..n].copy_from_slice(&data[..n]);
    let bits: [u64; 3] = core::array::from_fn(|i| {
        u64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap_or_default())
    });
    let [x_e, y_e, theta_e] = bits.map(f64::from_bits);
    let z = circle::eval(&ErrorPose::new(x_e, y_e, theta_e));
    if !(x_e.is_finite() && y_e.is_finite() && theta_e.is_finite()) {
        return;
    }
    let fields = [z.theta_d, z.a, z.alpha, z.b1, z.b2, z.b2_a];
    assert!(
        fields.iter().all(|v| v.is_finite()),
        "non-finite output {z:?} at ({x_e:e}, {y_e:e}, {theta_e:e})"
    );
    let pi = core::f64::consts::PI;
    assert!(
        z.alpha > -pi && z.alpha <= pi,
        "alpha {} at {bits:?}",
        z.alpha
    );
    assert!(
        z.theta_d > -pi && z.theta_d <= pi,
        "theta_d {} at {bits:?}",
        z.theta_d
    );
});
