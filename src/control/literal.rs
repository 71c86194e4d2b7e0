//! The paper's Section II equations transcribed line by line, as a baseline.
//!
//! Eqs. (2)–(15) exactly as printed, in the paper's variable β = y_e/x_e, with the one
//! correction of proofs/ERRATA.md §E1 in eq. (12) (1 − 1/β² for the printed 1 − 2/β²). This is
//! what an implementation copied from the paper computes: it loses all precision near y_e = 0,
//! divides by zero on the y_e axis and at the origin (returning NaN or ±∞ there), and is kept only
//! to measure the real step against it (`benches/control.rs`, `tests/literal.rs`). Use
//! [`crate::PointLaw`] to control a cart. Hidden from the API documentation; it stays public only
//! because those tests and benches, outside the crate, call it.

use crate::pose::{Command, Pose};
use crate::real::Real;

/// The point law of eqs. (2)–(15), transcribed literally; (θ_d, a, α, b1, b2) and the command.
#[must_use]
pub fn point_law<T: Real>(
    gamma: T,
    k: T,
    q: &Pose<T>,
    q_r: &Pose<T>,
) -> (T, T, T, T, T, Command<T>) {
    let two = T::lit(2.0);
    let pi = T::PI();
    // Eqs. (2)–(3).
    let x_e = q_r.theta.cos() * (q.x - q_r.x) + q_r.theta.sin() * (q.y - q_r.y);
    let y_e = -q_r.theta.sin() * (q.x - q_r.x) + q_r.theta.cos() * (q.y - q_r.y);
    let theta_e = q.theta - q_r.theta;
    // Eq. (6), in (−π, π].
    let mut theta_d = two * (y_e / x_e).atan();
    if theta_d <= -pi {
        theta_d = theta_d + two * pi;
    }
    // Eq. (7), with a(x_e, 0) = x_e.
    let a = if y_e == T::zero() {
        x_e
    } else {
        (x_e * x_e + y_e * y_e) / y_e * (y_e / x_e).atan()
    };
    // Eq. (8): α = e − 2πn(e) in (−π, π].
    let e = theta_e - theta_d;
    let n = ((e + pi) / (two * pi)).ceil() - T::one();
    let alpha = e - two * pi * n;
    // Eqs. (12) (corrected) and (13).
    let beta = y_e / x_e;
    let b1 = theta_e.cos() * (theta_d / beta - T::one())
        + theta_e.sin() * (theta_d / two * (T::one() - T::one() / (beta * beta)) + T::one() / beta);
    let b2 = theta_e.cos() * two * beta / ((T::one() + beta * beta) * x_e)
        - theta_e.sin() * two / ((T::one() + beta * beta) * x_e);
    // Eqs. (14)–(15).
    let v = -gamma * b1 * a;
    let omega = -b2 * v - k * alpha;
    (theta_d, a, alpha, b1, b2, Command { v, omega })
}
