//! The bounds of Theorem 1 (proofs/sequencer.md §6), checked at one step of the sequencer. Shared
//! by the sequencer suite (along runs and over the region) and the path-following suite (over the
//! region, per phase, and along sampled and continuous runs).

use core::f64::consts::PI;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::path::Leg;
use sordalen::sequencer::Phase;
use sordalen::{Command, Gains, Step, circle};

/// √(1 + π²/4): the bound on |b1| (proofs/circle-map.md §2, proofs/closed-loop.md §4) and on
/// |∇a| = √(1 + m²).
pub const B1_MAX: f64 = 1.862_096_619_670_449_6;

/// Relative slack of the Theorem 1 bounds for rounding. Derived: `circle::eval` is accurate to
/// 1e-12 of the scales S_b1 < 4 and S_b2 < 3/ρ (proofs/circle-map.md §5), so the computed
/// |b1| ≤ B + 4e-12 = B(1 + 2.2e-12) and |b2| ≤ (2 + 3e-12)/ρ = (2/ρ)(1 + 1.5e-12); a and the
/// products of the law add a few ε. 4e-12 covers each.
pub const BOUND_SLACK: f64 = 4e-12;

/// Checks the Theorem 1 bounds for the step `step` of a sequencer at index I on `leg` (None for
/// I = 1) with the circle map `z` about p_I and ε_I = `eps` (0 at I = n). Returns whether the step
/// was in the region |a| > ε_I of the theorem (Align and Arrived are not).
///
/// On the profile phases v has the sign of the leg's direction or is 0 (the clamped cubic ends
/// exactly on v_I), |v| ≤ max(|v_{I−1}|, |v_I|) and |b2 v| ≤ π|v|/|a| < π·max/ε_I; on the feedback
/// phases |v| ≤ γB|a| and |b2 v| ≤ γBπ with B = [`B1_MAX`].
pub fn check_theorem_1(
    leg: Option<&Leg<f64>>,
    gains: &Gains<f64>,
    step: &Step<f64>,
    z: &circle::CircleMap<f64>,
    eps: f64,
) -> Result<bool, TestCaseError> {
    let a = z.a;
    if a.abs() <= eps || a == 0.0 {
        return Ok(false);
    }
    let (gamma, k) = (gains.gamma(), gains.k());
    let Command { v, omega } = step.command;
    // The code's b2·v, recovered from ω = −b2·v − kα (one rounding each way).
    let b2_v = -omega - k * step.alpha;
    let recover = 2.0 * f64::EPSILON * (omega.abs() + (k * step.alpha).abs());
    match step.phase {
        Phase::StandStill | Phase::Transit | Phase::Overrun => {
            let leg = leg.expect("profile phases are on a leg");
            let max = leg.v_prev.abs().max(leg.v_next.abs());
            prop_assert!(
                v * leg.direction >= 0.0,
                "v = {v} against the direction {}",
                leg.direction
            );
            prop_assert!(
                v.abs() <= max * (1.0 + BOUND_SLACK),
                "|v| = {} > max {max}",
                v.abs()
            );
            let bound = PI * v.abs() / a.abs();
            prop_assert!(
                b2_v.abs() <= bound * (1.0 + BOUND_SLACK) + recover,
                "|b2 v| = {:e} > π|v|/|a| = {bound:e} at {z:?}",
                b2_v.abs()
            );
            // ε_I > 0 below n; at I = n the stand-still of a terminal leg (v = 0) has no ε_I.
            if eps > 0.0 {
                prop_assert!(
                    bound <= PI * max / eps * (1.0 + BOUND_SLACK),
                    "π|v|/|a| > π max/ε_I"
                );
            }
        }
        Phase::Start | Phase::Feedback | Phase::Approach | Phase::Terminal => {
            let v_max = gamma * B1_MAX * a.abs();
            prop_assert!(
                v.abs() <= v_max * (1.0 + BOUND_SLACK),
                "|v| = {:e} > γB|a| = {v_max:e}",
                v.abs()
            );
            let bound = gamma * B1_MAX * PI;
            prop_assert!(
                b2_v.abs() <= bound * (1.0 + BOUND_SLACK) + recover,
                "|b2 v| = {:e} > γBπ = {bound:e} at {z:?}",
                b2_v.abs()
            );
        }
        Phase::Align | Phase::Arrived => return Ok(false),
    }
    Ok(true)
}
