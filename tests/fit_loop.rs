//! The closed loop on fitted dense paths (proofs/pursuit.md §6): a dense path of
//! tests/common/dense.rs fitted by `Planner::fit` for the loop's rate, followed by the sequencer
//! under the default rules with limits in a user's loop (step, hold, advance) sampled at 50 Hz to
//! 1 kHz, from the first input pose, stays within the fit's tolerance plus [`LOOP_DEVIATION`] of
//! the input polyline at every sample, arrives, and stays arrived for [`PAST_ARRIVAL`] seconds.
//!
//! [`FIT_LOOP_CASES`] cases per property by default (`PROPTEST_CASES` sets it).
#![cfg(all(feature = "route", feature = "sim"))]

mod common;

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sordalen::route::{DensePose, Fit, Planner};
use sordalen::sequencer::Config;
use sordalen::{Gains, Limits, OwnedSequencer, Phase, Pose};

use common::dense::{DENSE_R_MIN, DenseCase, dense_case};
use common::user_loop::UserLoop;

/// Closed-loop cases per property (a run takes up to a second at 1 kHz).
const FIT_LOOP_CASES: u32 = 16;

/// ◇ The sequencer's deviation from the fitted curve, beyond the fit's own tolerance \[m\]: the
/// cart stays within tolerance + this of the input polyline (measured over the domain of
/// [`fitted_loop`]; figures in proofs/pursuit.md §6).
const LOOP_DEVIATION: f64 = 0.02;

/// How long the loop runs on after arrival \[s\].
const PAST_ARRIVAL: f64 = 10.0;

/// The loop rates \[Hz\].
const RATES: [f64; 5] = [50.0, 100.0, 200.0, 500.0, 1000.0];

/// The distance from `p` to the polyline `points`, or a number at most `limit` that is at least
/// it: first over the segments within `window` of `hint` (a distance to some segments is at
/// least the distance to all), then, where that exceeds `limit`, over all of them. Returns the
/// distance and the index of the nearest segment found.
fn distance_within(
    p: (f64, f64),
    points: &[(f64, f64)],
    hint: usize,
    window: usize,
    limit: f64,
) -> (f64, usize) {
    let segment = |i: usize| {
        let (a, b) = (points[i], points[i + 1]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let u = if len2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy)
    };
    let n = points.len() - 1;
    let best = |range: core::ops::Range<usize>| {
        range
            .map(|i| (segment(i), i))
            .fold((f64::INFINITY, hint), |a, b| if b.0 < a.0 { b } else { a })
    };
    let local = best(hint.saturating_sub(window)..(hint + window).min(n));
    if local.0 <= limit { local } else { best(0..n) }
}

/// The limits of a case: v_max, ω_max, and an acceleration limit a_max half of the time.
fn limits() -> impl Strategy<Value = Limits<f64>> {
    (0.2..1.0_f64, 0.5..3.0_f64, prop::option::of(0.5..2.0_f64)).prop_map(|(v, w, a)| {
        let l = Limits::none()
            .with_v_max(v)
            .and_then(|l| l.with_omega_max(w));
        match a {
            Some(a) => l.and_then(|l| l.with_accel_max(a)),
            None => l,
        }
        .expect("finite positive limits")
    })
}

/// What one closed-loop run measured.
#[derive(Debug, Clone, Copy)]
struct LoopRun {
    /// The largest distance from the input polyline less the fit's tolerance \[m\].
    excess: f64,
    /// The arrival time \[s\].
    arrival: f64,
}

/// The run of `case` at `rate` with `cruise`, `gains` and `limits`: the fit, the user's loop until
/// arrival and [`PAST_ARRIVAL`] after, every sample checked against the bound.
fn fitted_run(
    case: &DenseCase,
    rate: f64,
    cruise: f64,
    gains: Gains<f64>,
    limits: Limits<f64>,
) -> Result<LoopRun, TestCaseError> {
    let fail = |what: String| TestCaseError::fail(format!("{} case: {what}", case.kind));
    let planner = Planner::new(DENSE_R_MIN, cruise, gains)
        .and_then(|p| p.with_rate(rate))
        .and_then(|p| p.with_limits(&limits))
        .map_err(|e| fail(format!("planner: {e}")))?;
    let fit = Fit::new()
        .with_tolerance(case.tolerance)
        .map_err(|e| fail(format!("fit settings: {e}")))?;
    let fitted = planner
        .fit(&case.poses, &fit)
        .map_err(|e| fail(format!("fit: {e}")))?;
    let route = fitted.route;
    let start: Pose<f64> = route.waypoints().first().map_or(route.goal(), |w| w.pose);
    let slowest = planner
        .v_cruise()
        .min(limits.v_max().unwrap_or(f64::INFINITY));
    let budget = 5.0 * route.length() / slowest + 60.0;
    let points: Vec<(f64, f64)> = case.poses.iter().map(|p: &DensePose| (p.x, p.y)).collect();
    let path = route.into_path().map_err(|e| fail(format!("path: {e}")))?;
    let mut seq = OwnedSequencer::new(path, Config::default())
        .map_err(|e| fail(format!("config: {e}")))?
        .with_limits(limits);
    let h = 1.0 / rate;
    let limit = case.tolerance + LOOP_DEVIATION;
    let mut hint = 0;
    let mut worst = 0.0_f64;
    let mut arrival = None;
    for s in UserLoop::new(&mut seq, start, h).take((budget / h) as usize) {
        let (d, i) = distance_within((s.pose.x, s.pose.y), &points, hint, 200, limit);
        hint = i;
        worst = worst.max(d);
        prop_assert!(
            d <= limit,
            "{} case at t = {:.3} s ({:?}): {d} m from the input polyline, bound {limit} m",
            case.kind,
            s.t,
            s.step.phase
        );
        match arrival {
            None if s.arrived => arrival = Some(s.t),
            Some(t0) => {
                prop_assert!(
                    s.arrived && s.step.phase == Phase::Arrived,
                    "left arrival at t = {} s",
                    s.t
                );
                if s.t > t0 + PAST_ARRIVAL {
                    break;
                }
            }
            None => {}
        }
    }
    let arrival = arrival.ok_or_else(|| fail(format!("did not arrive within {budget:.0} s")))?;
    Ok(LoopRun {
        excess: worst - case.tolerance,
        arrival,
    })
}

/// Checks proofs/pursuit.md §6: ◇ over the dense paths of tests/common/dense.rs (smooth curves,
/// staircases, paths with cusps), rates of 50 Hz to 1 kHz, cruise speeds 0.2–1 m/s, gains in
/// [1, 3] and limits (v_max, ω_max, a_max half of the time), the fitted path followed in a
/// user's loop stays within the fit's tolerance plus `LOOP_DEVIATION` of the input polyline at
/// every sample, arrives, and stays arrived for `PAST_ARRIVAL` seconds after.
#[test]
fn fitted_loop() {
    let worst = core::cell::Cell::new(0.0_f64);
    let latest = core::cell::Cell::new(0.0_f64);
    common::runner(common::cases(FIT_LOOP_CASES), file!())
        .run(
            &(
                dense_case(),
                prop::sample::select(RATES.to_vec()),
                0.2..1.0_f64,
                1.0..3.0_f64,
                1.0..3.0_f64,
                limits(),
            ),
            |(case, rate, cruise, gamma, k, limits)| {
                let gains = Gains::new(gamma, k).expect("positive gains");
                let run = fitted_run(&case, rate, cruise, gains, limits)?;
                worst.set(worst.get().max(run.excess));
                latest.set(latest.get().max(run.arrival));
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "fitted_loop: worst excess over the tolerance {:.3e} m (bound {LOOP_DEVIATION} m), latest arrival {:.1} s",
        worst.get(),
        latest.get()
    );
}
