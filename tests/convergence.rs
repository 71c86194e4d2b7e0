//! Convergence of the Section II point law along whole simulated trajectories
//! (proofs/convergence.md): α(t) = α(0)e^{−kt}, the exponential decay of the arc length once b1 is
//! near 1, an explicit time by which the error is below any tolerance, invariance under a rigid
//! motion, the sampling period up to which the zero-order hold converges, and finite commands for
//! every finite input.
//!
//! The runs are the simulator's of the printed law, eqs. (14)–(15) with a latched stop-and-align
//! (`sim::run` of `PointLaw::paper_controller`: RK4 at [`STEP`], arrival events located),
//! towards the reference q_r = (0, 0, 0), where the error frame is the identity bit for bit; a
//! general q_r is the same closed loop moved rigidly (proofs/kinematics.md §3), which
//! `trajectory_moves_with_a_rigid_motion` checks in floating point.
//!
//! The trajectory-level properties run [`TRAJECTORY_CASES`] proptest cases rather than the default
//! 256: each case integrates a whole run, 10³–2·10⁵ RK4 steps (≈ 5 ms on average in the test
//! profile, a thousand times a pointwise case). `PROPTEST_CASES` overrides.

mod common;

use common::fixtures::{CORRIDOR, CORRIDOR_GOAL, corridor_path};
use common::strategies::*;
use core::f64::consts::{FRAC_PI_2, PI};
use proptest::prelude::*;
use sordalen::sequencer::{Config, Phase};
use sordalen::sim::{EVENT_TIME_TOL, Mode, Outcome, Sample, Settings};
use sordalen::{
    Command, ErrorPose, Gains, PointLaw, Pose, Sequencer, circle, error_frame, wrap_angle,
};

const EPS: f64 = f64::EPSILON;

/// The RK4 step of the continuous runs [s].
const STEP: f64 = 1e-3;

/// Proptest cases of the trajectory-level properties (see the module docs); `PROPTEST_CASES`
/// overrides. With 128 cases of each of the four the file takes ≈ 4 s; 3000 cases of every
/// property passed in 50 s.
const TRAJECTORY_CASES: u32 = 128;

/// 1 + π²/4, the bound on b1² (proofs/circle-map.md §2).
const B1_SQ_MAX: f64 = 1.0 + PI * PI / 4.0;

/// |α(t) − α(0)e^{−kt}| along a run that has not crossed 𝒟 [rad]. Measured (◇): worst 6.2e-9 over
/// 2000 runs from the 20 m box with γ, k log-uniform in [`GAIN`] at h = 1 ms (it falls 16× per
/// halving of h: RK4's global error); set at 10× that.
const ALPHA_SMOOTH_TOL: f64 = 6e-8;

/// The error of α added by one RK4 step across 𝒟, in units of h²·γ(γ + k). Across 𝒟 the law's v
/// jumps (by γπρ cos θ_e) and RK4 loses its order; the jump of the field is tangent to the level
/// sets of α, so α is only hit at second order (proofs/convergence.md §1). Measured (◇): worst
/// 0.147 over the ≈ 360 crossings of the same 2000 runs, constant within 5 % from h = 0.5 ms to
/// 2 ms; set at 10× that.
const ALPHA_CROSS_COEFF: f64 = 1.5;

/// Relative slack on the times of §3. The bound is attained on the x axis with θ_e = 0
/// (α ≡ 0, b1 ≡ 1, ρ = |a| = |a(0)|e^{−γt}), where only the integrator separates the run
/// from it: |a| is rounded by ≲ ε per step, (T*/h)·ε in all, which moves the crossing of the
/// tolerance by ≲ (T*/h)·ε/γ ≤ 2.2e-12·T* at h = 1 ms and γ ≥ 0.1. Measured: 2.8e-12·T* from
/// (1, 0, 0) at γ = k = 0.1 (the shrunk case of the first run); set at 1e-10.
const TIME_REL_TOL: f64 = 1e-10;

/// Relative slack on the decay of |a| over one RK4 step: |a(t + h)| ≤ |a(t)|·e^{−γc(α(t))²h} exactly
/// (proofs/closed-loop.md §3), attained on a circle of 𝒪 with α = 0, where RK4's local error shows:
/// it grows 37× (≈ 2⁵) from h = 1 ms to 2 ms. Measured (◇): worst excess 1.5e-13 over the 2000
/// runs from the box, 3.6e-12 over 1500 runs a third of which start on a circle with α = 0 at the
/// top (on 𝒟) or with |α| ≤ 0.5 (|a| itself never grew between two steps); set at 10× that.
const A_REL_TOL: f64 = 4e-11;

/// Position gap between the moved trajectory and the trajectory from the moved start, in units of
/// ε·L·A(t) (L the largest coordinate involved, + 1 m; A(t) ≥ 1 the measured amplification of
/// [`RIGID_TWIN`] perturbations, see [`amplification`]): the rounding of the two error frames, ε·L,
/// grown by the closed loop. Measured (◇): worst 57 over 2000 continuous pairs; set at about 15×.
/// (Without A the worst was 206 over 3000 sampled and 169 over 800 continuous pairs, but 2517 in
/// the deep run of 4096 cases: see proofs/convergence.md §4.)
const RIGID_POSITION: f64 = 1e3;

/// Heading gap between the two trajectories, in units of (ε·L/ρ + ε)·A(t): the law depends on the
/// direction of (x_e, y_e), which the rounding ε·L of the error frame moves by ε·L/ρ. Measured (◇):
/// worst 68 over the same runs; set at about 15×. (Without A: 330, then 3714 in the deep run.)
const RIGID_HEADING: f64 = 1e3;

/// The relative size of the perturbations that measure the amplification A(t): each start
/// coordinate moved by 2⁻²⁶·L (x, y) or 2⁻²⁶ rad (θ), small enough for the linear regime (growth to
/// 10⁴ keeps them below 1.5e-4·L) and far above rounding.
const RIGID_TWIN: f64 = 1.0 / 67_108_864.0;

/// A(t) ≥ 1 at each sample of `out`: the largest of max(|Δx|, |Δy|)/δ_p and |Δθ|/δ_θ over the
/// `twins` (runs from the start moved by δ_p = [`RIGID_TWIN`]·L in x, in y, and by δ_θ =
/// [`RIGID_TWIN`] rad in θ), each at its sample of the same time. A twin steps the same clock
/// until its own events; after its clock has parted from the run's (a located event, within a few
/// samples of the run's own end of the law phase) its last value is kept.
fn amplification(out: &Outcome, twins: &[Outcome], scale: f64) -> Vec<f64> {
    let (dp, dth) = (RIGID_TWIN * scale, RIGID_TWIN);
    let mut last = vec![1.0_f64; twins.len()];
    out.samples
        .iter()
        .enumerate()
        .map(|(i, a)| {
            for (twin, last) in twins.iter().zip(&mut last) {
                if let Some(c) = twin.samples.get(i).filter(|c| c.t == a.t) {
                    let position =
                        (a.pose.x - c.pose.x).abs().max((a.pose.y - c.pose.y).abs()) / dp;
                    let heading = wrap_angle(a.pose.theta - c.pose.theta).abs() / dth;
                    *last = position.max(heading);
                }
            }
            last.iter().fold(1.0_f64, |m, &x| m.max(x))
        })
        .collect()
}

/// The largest normalised gaps of the rigid-motion property so far: positions and headings,
/// continuous then sampled, in the units of [`RIGID_POSITION`] and [`RIGID_HEADING`].
static RIGID_WORST: std::sync::Mutex<[f64; 4]> = std::sync::Mutex::new([0.0; 4]);

/// Records a normalised gap of `trajectory_moves_with_a_rigid_motion` and prints each new
/// largest one (shown with `--nocapture`), for the figures of proofs/convergence.md §4.
fn record_worst(slot: usize, ratio: f64) {
    let mut worst = RIGID_WORST
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if ratio > worst[slot] {
        worst[slot] = ratio;
        eprintln!(
            "rigid motion, worst gap / (ε·L·A): continuous {:.1} (positions), {:.1} (headings); \
             sampled {:.1}, {:.1}",
            worst[0], worst[1], worst[2], worst[3]
        );
    }
}

/// How closely the step bound is attained on a circle with α = 0 (relative): RK4's local error,
/// which makes |a| decay slightly faster there. Measured: 5.3e-11 (the first step) over the 2088
/// steps from the top of the circle of radius 1/2 at γ = 8.85 (γh = 8.9e-3); set at about 20×.
const ATTAINED_TOL: f64 = 1e-9;

/// |a'/a − (1 − γh)| after one sample on a circle of 𝒪 with α = 0. Measured (◇): worst 1.0e-14 over
/// 10⁵ cases; set at 10× that.
const CIRCLE_A_TOL: f64 = 1e-13;

/// |α'| after one sample on a circle of 𝒪 with α = 0, in units of ε·(1 + |a|/|a'|)·(1 + kh): the
/// new position is known to ε·|a| while its direction is read at the distance |a'|, and the start's
/// own rounding of α (≈ ε) is carried on by the α map, whose factor is about 1 − kh. Measured (◇):
/// worst 4.4 over 10⁶ cases; set at about 10× that.
const CIRCLE_ALPHA_TOL: f64 = 50.0;

fn trajectory_config() -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok());
    ProptestConfig::with_cases(cases.unwrap_or(TRAJECTORY_CASES))
}

/// The reference of the continuous runs.
const ORIGIN: Pose<f64> = Pose::new(0.0, 0.0, 0.0);

/// c(α₁) = 1 − (1 − cos α₁) − (π/2) sin α₁ (proofs/closed-loop.md §3): b1 ≥ c while |α| ≤ α₁.
fn c_of(alpha_1: f64) -> f64 {
    alpha_1.cos() - FRAC_PI_2 * alpha_1.sin()
}

/// arctan(2/π): c(α₁) > 0 exactly for α₁ below it.
fn alpha_1_max() -> f64 {
    (2.0 / PI).atan()
}

/// T*(α₀, a₀, γ, k, tol) of proofs/convergence.md §3: a time by which ρ ≤ `tol` along the exact
/// closed loop from a start with α(0) = `alpha_0` and a(0) = `a_0`. Every α₁ in (0, arctan(2/π))
/// gives a valid bound ln⁺(|α₀|/α₁)/k + ln⁺(|a₀|/tol)/(γc(α₁)²); this is the least over 1000 of
/// them, α₁ = 1/4 (that of the uniform bound) and α₁ = |α₀| (α₁ → 0 when α₀ = 0, where c → 1).
fn t_star(alpha_0: f64, a_0: f64, gains: &Gains<f64>, tol: f64) -> f64 {
    let (gamma, k) = (gains.gamma(), gains.k());
    let arc = (a_0.abs() / tol).ln().max(0.0) / gamma;
    if alpha_0 == 0.0 {
        return arc;
    }
    let bound =
        |alpha_1: f64| (alpha_0.abs() / alpha_1).ln().max(0.0) / k + arc / c_of(alpha_1).powi(2);
    let grid = (1..1000).map(|j| alpha_1_max() * f64::from(j) / 1000.0);
    let own = (alpha_0.abs() < alpha_1_max()).then_some(alpha_0.abs());
    grid.chain([0.25])
        .chain(own)
        .map(bound)
        .fold(f64::INFINITY, f64::min)
}

/// T* plus the alignment: from |θ_e| ≤ π, θ_e(t) = θ_e e^{−kt} is within `arrival_heading` after
/// ln(π/arrival_heading)/k.
fn t_star_arrival(law: &PointLaw<f64>, start: &Pose<f64>, config: &Config<f64>) -> f64 {
    let z = law.circle_map(start);
    let gains = law.gains();
    t_star(z.alpha, z.a, &gains, config.arrival_distance)
        + (PI / config.arrival_heading).ln().max(0.0) / gains.k()
}

/// h_max = 1/(2·max(γ(1 + π²/4), k)) of proofs/convergence.md §5.
fn h_max(gains: &Gains<f64>) -> f64 {
    0.5 / (gains.gamma() * B1_SQ_MAX).max(gains.k())
}

/// The continuous run of the point law to q_r = (0, 0, 0) from `start`, long enough to arrive
/// (T* of the alignment plus 1 s).
fn continuous_run(gains: Gains<f64>, start: Pose<f64>) -> (PointLaw<f64>, Outcome) {
    let law = PointLaw::new(gains, ORIGIN);
    let duration = t_star_arrival(&law, &start, &Config::default()) + 1.0;
    let out = sordalen::sim::run(
        law.paper_controller(),
        start,
        &Settings::continuous(STEP).for_duration(duration),
    )
    .expect("valid settings");
    (law, out)
}

/// The samples of the point law proper, before the stop-and-align arrival.
fn law_phase(out: &Outcome) -> impl Iterator<Item = &Sample> {
    out.samples.iter().take_while(|s| s.phase == Phase::Start)
}

/// The time the run came within the arrival distance (the first sample after the law phase).
fn align_time(out: &Outcome) -> Option<f64> {
    out.samples
        .iter()
        .find(|s| s.phase != Phase::Start)
        .map(|s| s.t)
}

/// The side of 𝒟 a position lies on, as the circle map reads it: s = sign(x_e) with +1 on ±0
/// (proofs/singular-sets.md §2).
fn left_of_d(x_e: f64) -> bool {
    x_e < 0.0
}

proptest! {
    #![proptest_config(trajectory_config())]

    /// Checks proofs/convergence.md §1: from any start in the 20 m box (and exactly on 𝒟, the x
    /// axis, ℰ), for γ, k in [`GAIN`], α(t) = α(0)e^{−kt} along the RK4 run until the arrival
    /// distance, to [`ALPHA_SMOOTH_TOL`] plus [`ALPHA_CROSS_COEFF`]·h²γ(γ + k) per step across 𝒟;
    /// α is compared unwrapped, so a jump by 2π would fail.
    #[test]
    fn alpha_follows_its_exponential_from_any_pose(
        start in convergence_start(),
        gains in gains(),
    ) {
        let (law, out) = continuous_run(gains, start);
        let (gamma, k) = (gains.gamma(), gains.k());
        let alpha_0 = law.circle_map(&start).alpha;
        let per_crossing = ALPHA_CROSS_COEFF * STEP * STEP * gamma * (gamma + k);
        let (mut crossings, mut side) = (0u32, left_of_d(start.x));
        for s in law_phase(&out) {
            if left_of_d(s.pose.x) != side {
                crossings += 1;
                side = !side;
            }
            let alpha = law.circle_map(&s.pose).alpha;
            let expected = alpha_0 * (-k * s.t).exp();
            let tol = ALPHA_SMOOTH_TOL + f64::from(crossings) * per_crossing;
            prop_assert!(
                (alpha - expected).abs() <= tol,
                "t = {}: α = {alpha:e}, α(0)e^(−kt) = {expected:e}, {crossings} crossings of 𝒟",
                s.t
            );
        }
        prop_assert!(align_time(&out).is_some(), "the run reaches the arrival distance");
    }

    /// Checks proofs/convergence.md §2: |a| never grows along a run, and once |α| ≤ α₁ (α₁ in
    /// [0.05, 0.55], c = cos α₁ − (π/2) sin α₁ > 0) from the time t₁, |a(t)| ≤ |a(t₁)|e^{−γc²(t−t₁)}
    /// and step by step |a(t + h)| ≤ |a(t)|e^{−γc(α(t))²h}, to [`A_REL_TOL`]; after t₁ the run
    /// does not cross 𝒟.
    #[test]
    fn arc_length_decays_exponentially_once_b1_is_near_one(
        start in convergence_start(),
        gains in gains(),
        alpha_1 in ALPHA_1,
    ) {
        let (law, out) = continuous_run(gains, start);
        let gamma = gains.gamma();
        let c = c_of(alpha_1);
        // (t₁, |a(t₁)|, the side of 𝒟 at t₁) once |α| ≤ α₁; the previous (t, |a|, α).
        let mut from_t1: Option<(f64, f64, bool)> = None;
        let mut previous: Option<(f64, f64, f64)> = None;
        for s in law_phase(&out) {
            let z = law.circle_map(&s.pose);
            let abs_a = z.a.abs();
            if let Some((t_p, a_p, alpha_p)) = previous {
                prop_assert!(
                    abs_a <= a_p * (1.0 + A_REL_TOL),
                    "|a| grew from {a_p:e} to {abs_a:e} at t = {}",
                    s.t
                );
                if alpha_p.abs() < alpha_1_max() {
                    let c_p = c_of(alpha_p.abs());
                    let bound = a_p * (-gamma * c_p * c_p * (s.t - t_p)).exp();
                    prop_assert!(
                        abs_a <= bound * (1.0 + A_REL_TOL),
                        "t = {}: |a| = {abs_a:e} above the step bound {bound:e} (α = {alpha_p:e})",
                        s.t
                    );
                }
            }
            if from_t1.is_none() && z.alpha.abs() <= alpha_1 {
                from_t1 = Some((s.t, abs_a, left_of_d(s.pose.x)));
            }
            if let Some((t_1, a_1, side)) = from_t1 {
                let bound = a_1 * (-gamma * c * c * (s.t - t_1)).exp();
                prop_assert!(
                    abs_a <= bound * (1.0 + A_REL_TOL),
                    "t = {}: |a| = {abs_a:e} above |a(t₁)|e^(−γc²(t−t₁)) = {bound:e}, t₁ = {t_1}",
                    s.t
                );
                prop_assert_eq!(left_of_d(s.pose.x), side, "crossed 𝒟 after t₁ at t = {}", s.t);
            }
            previous = Some((s.t, abs_a, z.alpha));
        }
    }

    /// Checks proofs/convergence.md §3: the run comes within the arrival distance by
    /// T* = min over α₁ of ln⁺(|α(0)|/α₁)/k + ln⁺(|a(0)|/tol)/(γc(α₁)²), and arrives (stop and
    /// align) by T* + ln(π/tol_θ)/k; T* is below the uniform bound of ρ(0) alone.
    #[test]
    fn error_is_below_tolerance_by_the_predicted_time(
        start in convergence_start(),
        gains in gains(),
    ) {
        let config = Config::default();
        let (law, out) = continuous_run(gains, start);
        let z = law.circle_map(&start);
        let t_star = t_star(z.alpha, z.a, &gains, config.arrival_distance);
        let t_arrival = t_star_arrival(&law, &start, &config);
        let t_align = align_time(&out);
        prop_assert!(
            t_align.is_some_and(|t| t <= t_star * (1.0 + TIME_REL_TOL) + EVENT_TIME_TOL),
            "within {:e} m at {t_align:?}, T* = {t_star}",
            config.arrival_distance
        );
        prop_assert!(
            out.arrival_time.is_some_and(|t| t <= t_arrival * (1.0 + TIME_REL_TOL) + EVENT_TIME_TOL),
            "arrived at {:?}, bound {t_arrival}",
            out.arrival_time
        );
        let q_e = error_frame(&out.final_pose(), &ORIGIN);
        prop_assert!(q_e.x_e.hypot(q_e.y_e) <= config.arrival_distance);
        prop_assert!(q_e.theta_e.abs() <= config.arrival_heading);
        // The uniform bound: |α(0)| ≤ π and |a(0)| ≤ (π/2)ρ(0), at α₁ = 1/4.
        let rho_0 = start.x.hypot(start.y);
        let uniform = (4.0 * PI).ln() / gains.k()
            + (FRAC_PI_2 * rho_0 / config.arrival_distance).ln().max(0.0)
                / (gains.gamma() * c_of(0.25).powi(2));
        prop_assert!(t_star <= uniform, "T* = {t_star} above the uniform bound {uniform}");
    }

    /// Checks proofs/convergence.md §4: moving the start and the reference by one rigid motion
    /// moves the whole trajectory by it, continuous and sampled (h ≤ h_max): positions to
    /// [`RIGID_POSITION`]·ε·L·A(t), headings to [`RIGID_HEADING`]·(ε·L/ρ + ε)·A(t), at every
    /// sample until the arrival distance, A(t) the closed loop's measured amplification of a
    /// perturbation of the start ([`amplification`]).
    #[test]
    fn trajectory_moves_with_a_rigid_motion(
        start in pose_in_box(),
        reference in pose_in_box(),
        motion in rigid_motion(),
        gains in gains(),
        fraction in sampling_fraction(),
    ) {
        let config = Config::default();
        let moved = |q: &Pose<f64>| {
            let p = move_pose(q, motion);
            Pose::new(p.x, p.y, wrap_angle(p.theta))
        };
        let law = PointLaw::new(gains, reference);
        let moved_law = PointLaw::new(gains, moved(&reference));
        let duration = t_star_arrival(&law, &start, &config) + 1.0;
        let scale = [start, reference, moved(&start), moved(&reference)]
            .iter()
            .map(|q| q.x.abs().max(q.y.abs()))
            .fold(1.0, f64::max);
        let (dp, dth) = (RIGID_TWIN * scale, RIGID_TWIN);
        let twin_starts = [
            Pose::new(start.x + dp, start.y, start.theta),
            Pose::new(start.x, start.y + dp, start.theta),
            Pose::new(start.x, start.y, start.theta + dth),
        ];
        for settings in [Settings::continuous(STEP).for_duration(duration), Settings::sampled(fraction * h_max(&gains)).for_duration(duration)] {
            let out = sordalen::sim::run(law.with_arrival(config.arrival_distance, config.arrival_heading).expect("valid arrival tolerances").paper_controller(), start, &settings).expect("valid settings");
            let moved_out =
                sordalen::sim::run(moved_law.with_arrival(config.arrival_distance, config.arrival_heading).expect("valid arrival tolerances").paper_controller(), moved(&start), &settings).expect("valid settings");
            let twins: Vec<Outcome> = twin_starts
                .iter()
                .map(|q| sordalen::sim::run(law.with_arrival(config.arrival_distance, config.arrival_heading).expect("valid arrival tolerances").paper_controller(), *q, &settings).expect("valid settings"))
                .collect();
            let amp = amplification(&out, &twins, scale);
            let slot = usize::from(matches!(settings.mode, Mode::Sampled { .. }));
            let mut compared = 0;
            // Both runs step the same clock (t += h, the same float operations) until an event.
            for ((a, b), amp) in law_phase(&out).zip(law_phase(&moved_out)).zip(amp) {
                if a.t != b.t {
                    break;
                }
                compared += 1;
                let p = moved(&a.pose);
                let gap = (p.x - b.pose.x).abs().max((p.y - b.pose.y).abs());
                record_worst(2 * slot, gap / (EPS * scale * amp));
                prop_assert!(
                    gap <= RIGID_POSITION * EPS * scale * amp,
                    "{:?}, t = {}: positions {gap:e} apart, A = {amp:e}",
                    settings.mode,
                    a.t
                );
                let q_e = error_frame(&a.pose, &reference);
                let rho = q_e.x_e.hypot(q_e.y_e);
                let heading_gap = wrap_angle(p.theta - b.pose.theta).abs();
                record_worst(2 * slot + 1, heading_gap / ((EPS * scale / rho + EPS) * amp));
                prop_assert!(
                    heading_gap <= RIGID_HEADING * (EPS * scale / rho + EPS) * amp,
                    "{:?}, t = {}: headings {heading_gap:e} apart at ρ = {rho:e}, A = {amp:e}",
                    settings.mode,
                    a.t
                );
            }
            let (n, moved_n) = (law_phase(&out).count(), law_phase(&moved_out).count());
            prop_assert!(
                n.abs_diff(moved_n) <= 1 && compared + 1 >= n,
                "{:?}: compared {compared} of {n} and {moved_n} samples",
                settings.mode
            );
        }
    }
}

/// Checks proofs/convergence.md §2: the step bound |a(t + h)| ≤ |a(t)|e^{−γc(α(t))²h} is attained
/// on a circle of 𝒪 with α = 0 (b1 = 1): from its top (0, 1, π), on 𝒟, with γ = 8.85, k = 7.49,
/// e^{−γh}(1 − [`ATTAINED_TOL`]) ≤ |a(t + h)|/|a(t)| ≤ e^{−γh}(1 + [`A_REL_TOL`]) at every step, and
/// α stays 0 to [`ALPHA_SMOOTH_TOL`] (§1; it drifts to 3.3e-10). (The shrunk
/// failure of the first run of `arc_length_decays_exponentially_once_b1_is_near_one`, whose
/// tolerance was then 1.5e-12.)
#[test]
fn step_bound_is_attained_on_a_circle_of_the_family() {
    let gains = Gains::new(8.851_412_970_599_567, 7.490_306_834_190_036).expect("valid gains");
    let (law, out) = continuous_run(gains, Pose::new(0.0, 1.0, PI));
    let samples: Vec<&Sample> = law_phase(&out).collect();
    assert!(samples.len() > 1000, "{} samples", samples.len());
    for pair in samples.windows(2) {
        let (z0, z1) = (law.circle_map(&pair[0].pose), law.circle_map(&pair[1].pose));
        let ratio = z1.a.abs() / z0.a.abs();
        let bound = (-gains.gamma() * (pair[1].t - pair[0].t)).exp();
        assert!(
            ratio <= bound * (1.0 + A_REL_TOL) && ratio >= bound * (1.0 - ATTAINED_TOL),
            "t = {}: |a'|/|a| = {ratio}, e^(−γh) = {bound}",
            pair[1].t
        );
        assert!(
            z1.alpha.abs() <= ALPHA_SMOOTH_TOL,
            "t = {}: α = {:e}",
            pair[1].t,
            z1.alpha
        );
    }
}

/// Checks proofs/convergence.md §3: T* is attained on the x axis with θ_e = 0 (α ≡ 0, b1 ≡ 1,
/// ρ = |a| = e^{−γt}): from (1, 0, 0) with γ = k = 0.1 the run comes within the arrival
/// distance at T* = ln(1/tol)/γ to [`TIME_REL_TOL`]·T*. (The shrunk failure of the first run of
/// `error_is_below_tolerance_by_the_predicted_time`, which then had no slack for rounding.)
#[test]
fn predicted_time_is_attained_on_the_reference_axis() {
    let gains = Gains::new(0.1, 0.1).expect("valid gains");
    let start = Pose::new(1.0, 0.0, 0.0);
    let (law, out) = continuous_run(gains, start);
    let z = law.circle_map(&start);
    let tol = Config::<f64>::default().arrival_distance;
    let t_star = t_star(z.alpha, z.a, &gains, tol);
    assert!((t_star - (1.0 / tol).ln() / 0.1).abs() <= 1e-12 * t_star);
    let t_align = align_time(&out).expect("reaches the arrival distance");
    assert!(
        (t_align - t_star).abs() <= TIME_REL_TOL * t_star,
        "within the arrival distance at {t_align}, T* = {t_star}"
    );
}

/// ◇ The sampled point law arrives by this multiple of T*_arrival (T* and the alignment's
/// ln(π/tol_θ)/k, both of the exact loop) at every h ≤ h_max: measured worst 0.984
/// (proofs/convergence.md §5).
const SAMPLED_ARRIVAL_RATIO: f64 = 1.0;

proptest! {
    /// Checks proofs/convergence.md §5: sampled with a zero-order hold at any period h ≤ h_max =
    /// 1/(2·max(γ(1 + π²/4), k)), the point law from the 20 m box (also exactly on 𝒟, the x axis,
    /// ℰ about the origin) towards the origin or a reference in the box arrives within the default
    /// arrival tolerances (1.5e-8 m and rad, far above the rounding floor ε·20 m), ◇ by
    /// [`SAMPLED_ARRIVAL_RATIO`]·T*_arrival + h (the run is given twice that).
    #[test]
    fn sampled_point_law_converges_up_to_h_max(
        start in convergence_start(),
        reference in prop_oneof![Just(ORIGIN), pose_in_box()],
        gains in gains(),
        fraction in sampling_fraction(),
    ) {
        let config = Config::default();
        let law = PointLaw::new(gains, reference);
        let h = fraction * h_max(&gains);
        let duration = 2.0 * t_star_arrival(&law, &start, &config) + 2.0 * h;
        let out = sordalen::sim::run(law.with_arrival(config.arrival_distance, config.arrival_heading).expect("valid arrival tolerances").paper_controller(), start, &Settings::sampled(h).for_duration(duration)).expect("valid settings");
        let bound = SAMPLED_ARRIVAL_RATIO * t_star_arrival(&law, &start, &config) + h;
        prop_assert!(
            out.arrival_time.is_some_and(|t| t <= bound),
            "h = {h} ({fraction} h_max) arrived at {:?}, bound {bound} s: {:?}",
            out.arrival_time,
            out.final_pose()
        );
        let q_e = error_frame(&out.final_pose(), &reference);
        prop_assert!(q_e.x_e.hypot(q_e.y_e) <= config.arrival_distance);
        prop_assert!(q_e.theta_e.abs() <= config.arrival_heading);
    }

    /// Checks proofs/convergence.md §5: on a circle of 𝒪 heading along it (α = 0) one sample of
    /// the zero-order hold moves the cart along that circle: a' = (1 − γh)a to [`CIRCLE_A_TOL`] and
    /// α' = 0 to [`CIRCLE_ALPHA_TOL`]·ε·(1 + |a|/|a'|)·(1 + kh), for every γh in (0, 2).
    #[test]
    fn sampled_step_on_a_circle_scales_a_by_one_minus_gamma_h(
        q in on_circle_pose(),
        gains in gains(),
        gamma_h in 0.0..2.0f64,
    ) {
        let law = PointLaw::new(gains, ORIGIN);
        let h = gamma_h / gains.gamma();
        let z = law.circle_map(&q);
        prop_assert!(z.alpha.abs() <= 1e-14, "the start is on its circle: α = {:e}", z.alpha);
        let next = law.circle_map(&q.advance(law.command(&q), h));
        let factor = 1.0 - gains.gamma() * h;
        prop_assert!(
            (next.a / z.a - factor).abs() <= CIRCLE_A_TOL,
            "a' / a = {}, 1 − γh = {factor}",
            next.a / z.a
        );
        prop_assert!(
            next.alpha.abs()
                <= CIRCLE_ALPHA_TOL * EPS * (1.0 + (z.a / next.a).abs()) * (1.0 + gains.k() * h),
            "α' = {:e}",
            next.alpha
        );
    }
}

/// Checks proofs/convergence.md §5: well above h_max the sampled loop fails in the three ways the
/// proof derives, where h_max itself converges: (i) γh = 3 on the x axis with θ_e = 0 (α = 0),
/// a ↦ (1 − γh)a = −2a each sample; (ii) kh = 3 from (1, 2, 0.5) with γ = 1, k = 2: the run comes
/// to rest away from the reference at a pose whose held arc is a full turn, ωh = 2π; (iii) kh = 3
/// in the alignment, θ_e ↦ (1 − kh)θ_e = −2θ_e.
#[test]
fn sampled_point_law_diverges_well_above_h_max() {
    let config = Config::default();
    let arrives = |law: PointLaw<f64>, start: Pose<f64>, h: f64| {
        sordalen::sim::run(
            law.with_arrival(config.arrival_distance, config.arrival_heading)
                .expect("valid arrival tolerances")
                .paper_controller(),
            start,
            &Settings::sampled(h).for_duration(200.0),
        )
        .expect("valid settings")
        .arrival_time
        .is_some()
    };

    // (i) γh = 3: x_n = (−2)^n x_0 exactly as far as rounding goes.
    let gains = Gains::new(1.0, 1.0).expect("valid gains");
    let law = PointLaw::new(gains, ORIGIN);
    let start = Pose::new(0.5, 0.0, 0.0);
    let out = sordalen::sim::run(
        law.with_arrival(config.arrival_distance, config.arrival_heading)
            .expect("valid arrival tolerances")
            .paper_controller(),
        start,
        &Settings::sampled(3.0).for_duration(60.0),
    )
    .expect("valid settings");
    for (n, s) in out.samples.iter().take(20).enumerate() {
        let expected = 0.5 * (-2.0f64).powi(i32::try_from(n).expect("n < 20"));
        assert!(
            (s.pose.x - expected).abs() <= 1e-15 * expected.abs() && s.pose.y == 0.0,
            "sample {n}: {:?}, expected x = {expected}",
            s.pose
        );
    }
    assert!(out.arrival_time.is_none());
    assert!(arrives(law, start, h_max(&gains)));

    // (ii) kh = 3: the loop comes to rest at a fixed point of the sampled map, ωh = 2π.
    let gains = Gains::new(1.0, 2.0).expect("valid gains");
    let law = PointLaw::new(gains, ORIGIN);
    let start = Pose::new(1.0, 2.0, 0.5);
    let h = 1.5;
    // A whole number of periods, so that the last sample is not after a shortened period.
    let out = sordalen::sim::run(
        law.with_arrival(config.arrival_distance, config.arrival_heading)
            .expect("valid arrival tolerances")
            .paper_controller(),
        start,
        &Settings::sampled(h).for_duration(600.0 * h),
    )
    .expect("valid settings");
    assert!(out.arrival_time.is_none());
    let last = out.samples.last().expect("samples");
    let turns = last.command.omega * h / (2.0 * PI);
    assert!(
        (turns.abs() - 1.0).abs() <= 1e-9,
        "ωh/2π = {turns} at {:?}",
        last.pose
    );
    assert!(last.pose.x.hypot(last.pose.y) > 1.0, "{:?}", last.pose);
    for pair in out.samples[out.samples.len() - 100..].windows(2) {
        let (p, q) = (pair[0].pose, pair[1].pose);
        assert!(
            (p.x - q.x).abs().max((p.y - q.y).abs()) <= 1e-9,
            "{p:?} → {q:?}"
        );
    }
    assert!(arrives(law, start, h_max(&gains)));

    // (iii) kh = 3 in the alignment: at the reference's position θ_e ↦ −2θ_e.
    let start = Pose::new(0.0, 0.0, 0.1);
    let out = sordalen::sim::run(
        law.with_arrival(config.arrival_distance, config.arrival_heading)
            .expect("valid arrival tolerances")
            .paper_controller(),
        start,
        &Settings::sampled(h).for_duration(100.0),
    )
    .expect("valid settings");
    for (n, s) in out.samples.iter().take(4).enumerate() {
        let expected = 0.1 * (-2.0f64).powi(i32::try_from(n).expect("n < 4"));
        assert!(s.phase == Phase::Align);
        assert!(
            (s.pose.theta - expected).abs() <= 1e-15,
            "sample {n}: θ = {}, expected {expected}",
            s.pose.theta
        );
    }
    assert!(out.arrival_time.is_none());
    assert!(arrives(law, start, h_max(&gains)));
}

/// Poses about the corridor's waypoints and goal ([`pose_about`] one of them).
fn corridor_pose() -> impl Strategy<Value = Pose<f64>> {
    let mut poses: Vec<Pose<f64>> = CORRIDOR.iter().map(|w| w.pose).collect();
    poses.push(CORRIDOR_GOAL);
    proptest::sample::select(poses).prop_flat_map(pose_about)
}

/// Any finite error q_e: any finite triple, the accuracy domain, the edges (origin, axes, tiny and
/// huge distances, θ_e at ±π, ±π/2, 0), exactly on the x_e axis and on 𝒟.
fn finite_error_pose() -> impl Strategy<Value = ErrorPose<f64>> {
    prop_oneof![
        2 => (any_finite(), any_finite(), any_finite()).prop_map(|(x, y, th)| ErrorPose::new(x, y, th)),
        1 => error_pose(),
        2 => edge_error_pose(),
        1 => x_axis_error_pose(),
        1 => y_axis_error_pose(),
    ]
}

fn command_is_finite(u: &Command<f64>) -> bool {
    u.v.is_finite() && u.omega.is_finite()
}

proptest! {
    /// Checks proofs/convergence.md §6: every finite input gives finite outputs: `circle::eval` at
    /// any finite q_e (all six fields); `PointLaw::command` at the same q_e about (0, 0, 0), where
    /// it is exact (the origin, 𝒟, y_e = 0, α = π), and at any finite pose about any finite
    /// reference (and at and next to that reference), for gains in [`GAIN`] or anywhere in (0, MAX];
    /// `Sequencer::step` on the corridor over any finite poses at and about its waypoints, at
    /// non-decreasing times from 0 over the whole finite range.
    #[test]
    fn no_nan_for_any_finite_input(
        q_e in finite_error_pose(),
        (q_r, q) in any_finite_pose().prop_flat_map(|q_r| (Just(q_r), pose_about(q_r))),
        gains in prop_oneof![gains(), wide_gains()],
        probes in proptest::collection::vec((time_increment(), corridor_pose()), 1..8),
    ) {
        let z = circle::eval(&q_e);
        let fields = [z.theta_d, z.a, z.alpha, z.b1, z.b2, z.b2_a];
        prop_assert!(fields.iter().all(|f| f.is_finite()), "{z:?} at {q_e:?}");
        let at_origin = PointLaw::new(gains, ORIGIN);
        let u = at_origin.command(&q_e.as_pose());
        prop_assert!(command_is_finite(&u), "{u:?} at {q_e:?}");
        let law = PointLaw::new(gains, q_r);
        for pose in [q, q_r] {
            let u = law.command(&pose);
            prop_assert!(command_is_finite(&u), "{u:?} at {pose:?} towards {q_r:?}");
        }
        let path = corridor_path();
        let mut seq = Sequencer::new(path, Config::default()).expect("valid config");
        let mut t = 0.0f64;
        for (dt, pose) in probes {
            t = (t + dt).min(f64::MAX);
            let step = seq.step(t, &pose);
            prop_assert!(
                command_is_finite(&step.command) && step.a.is_finite() && step.alpha.is_finite(),
                "{step:?} at t = {t:e}, {pose:?}"
            );
        }
    }
}
