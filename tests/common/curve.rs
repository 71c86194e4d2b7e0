//! Runs compared at the same clock σ (proofs/limits.md §2): the limited run's sample at clock σ
//! against the unlimited run's position at its time σ, interpolated by the cubic Hermite
//! polynomial in time with the recorded velocities as derivatives. Its error is O(h⁴): about
//! 1e-12 m for the 1 ms steps of the runs here, so it resolves the 1e-6 m of the limits' curve
//! claims, which linear interpolation (error ~|q̈|h²/8, 1e-6 m at 10 m/s²) would not. The gap at
//! equal clocks bounds the distance between the two curves as sets of points.

/// The position of the recorded run `free` at its clock `sigma`: the cubic Hermite interpolant in
/// time between the samples around it, with the velocities (v cos θ, v sin θ) of the recorded
/// commands as derivatives (error O(h⁴) for a step h). `None` outside the recorded clocks.
pub fn position_at_clock(free: &[sordalen::sim::Sample], sigma: f64) -> Option<(f64, f64)> {
    let j = free.partition_point(|s| s.clock <= sigma);
    if j == 0 {
        return None;
    }
    if j == free.len() {
        let last = free.last()?;
        return (last.clock == sigma).then_some((last.pose.x, last.pose.y));
    }
    let (a, b) = (&free[j - 1], &free[j]);
    let h = b.clock - a.clock;
    if h <= 0.0 {
        return Some((a.pose.x, a.pose.y));
    }
    let u = (sigma - a.clock) / h;
    let rate = |s: &sordalen::sim::Sample| {
        let (sin, cos) = s.pose.theta.sin_cos();
        (s.command.v * cos, s.command.v * sin)
    };
    let (ra, rb) = (rate(a), rate(b));
    let (u2, u3) = (u * u, u * u * u);
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = u3 - 2.0 * u2 + u;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = u3 - u2;
    Some((
        h00 * a.pose.x + h10 * h * ra.0 + h01 * b.pose.x + h11 * h * rb.0,
        h00 * a.pose.y + h10 * h * ra.1 + h01 * b.pose.y + h11 * h * rb.1,
    ))
}

/// The largest distance between the samples of `limited` and the run `free` at the same clock
/// ([`position_at_clock`]), over the samples whose clock `free` recorded.
pub fn max_gap_at_clock(free: &[sordalen::sim::Sample], limited: &[sordalen::sim::Sample]) -> f64 {
    limited
        .iter()
        .filter_map(|s| {
            position_at_clock(free, s.clock).map(|(x, y)| (s.pose.x - x).hypot(s.pose.y - y))
        })
        .fold(0.0, f64::max)
}

/// The running maximum over σ' ≤ σ of the gap between `run` and `other` at equal clocks, one
/// value per sample of `run` (0 before the first comparable sample). With `other` the same run at
/// half the step it is the step-halving estimate of `run`'s integration error (proofs/limits.md
/// §2): RK4's error at h/2 is 1/16 of that at h, so |q_h − q_{h/2}| is 15/16 of q_h's error.
pub fn running_gap(run: &[sordalen::sim::Sample], other: &[sordalen::sim::Sample]) -> Vec<f64> {
    let mut running = 0.0_f64;
    run.iter()
        .map(|s| {
            if let Some((x, y)) = position_at_clock(other, s.clock) {
                running = running.max((s.pose.x - x).hypot(s.pose.y - y));
            }
            running
        })
        .collect()
}

/// The value of the per-sample series `values` of `run` at the clock `sigma`: that of the last
/// sample at or before it (0 before the first).
pub fn at_clock(run: &[sordalen::sim::Sample], values: &[f64], sigma: f64) -> f64 {
    let j = run.partition_point(|s| s.clock <= sigma);
    j.checked_sub(1)
        .and_then(|j| values.get(j))
        .copied()
        .unwrap_or(0.0)
}
