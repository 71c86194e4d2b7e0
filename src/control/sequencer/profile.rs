//! The speed laws of the legs: the live profiles fitted at a switch (proofs/profiles.md §1, §5),
//! the phase of a leg and its speed law, their evaluation into the command of the current phase
//! (with the turn cap, the stop gain and the speed scale), the cubic of eq. (19) and the cruise
//! factor.

use super::{Config, ProfileFrom, SequencerBase, SpeedScale, TerminalLaw, stop_gain};
use crate::circle::CircleMap;
#[cfg(doc)]
use crate::controller::Hybrid;
use crate::controller::{Phase, Step};
use crate::law::{Gains, feedback_command};
use crate::path::{Leg, Profile, Waypoint};
use crate::pose::Command;
use crate::real::Real;

/// What the cart measured at a switch: the circle map about the new p_I, and the speed commanded
/// just before the switch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct AtSwitch<T> {
    pub(super) a: T,
    pub(super) b1: T,
    pub(super) v: T,
}

/// The command `c` of a feedback law with the speed v + g·a added, and ω changed by −b2 times
/// that (eq. (17) keeps α̇ = −kα): g·a enters ω as g·(b2·a), the bounded product.
pub(super) fn add<T: Real>(c: Command<T>, v: T, g: T, z: &CircleMap<T>) -> Command<T> {
    if v == T::zero() && g == T::zero() {
        return c;
    }
    let extra = (v + (g * z.a).saturate()).saturate();
    let turn = ((z.b2 * v).saturate() + (g * z.b2_a).saturate()).saturate();
    Command {
        v: (c.v + extra).saturate(),
        omega: (c.omega - turn).saturate(),
    }
}

/// The command for a profile speed `v`: ω = −b2·v − k·α, eq. (17).
fn profile_command<T: Real>(k: T, v: T, z: &CircleMap<T>) -> Command<T> {
    let b2_v = (z.b2 * v).saturate();
    let omega = (-b2_v - (k * z.alpha).saturate()).saturate();
    Command { v, omega }
}

/// The leg `printed` (from the waypoints, [`Path::leg`]) as the sequencer drives it after a switch
/// that measured `at` (proofs/profiles.md §1, §5). Under [`ProfileFrom::Waypoint`] only the
/// terminal law may change (to [`TerminalLaw::Cruise`] from the waypoint values); under
/// [`ProfileFrom::Switch`] the profile starts from the measured speed and covers the measured arc
/// length, and where the measured values leave it undefined the waypoint values are used.
pub(super) fn live_leg<T: Real>(
    printed: Leg<T>,
    config: &Config<T>,
    gamma: T,
    at: &AtSwitch<T>,
) -> Leg<T> {
    let zero = T::zero();
    let terminal = matches!(
        printed.profile,
        Profile::Terminal { .. } | Profile::TerminalFromRest
    );
    let mut leg = printed;
    if config.profile_from == ProfileFrom::Waypoint {
        if let (true, TerminalLaw::Cruise, true) =
            (terminal, config.terminal, printed.v_prev != zero)
        {
            leg.profile = cruise(printed.v_prev, printed.v_prev, printed.d, T::one(), gamma)
                .unwrap_or(printed.profile);
        }
        return leg;
    }
    // After a stand-still the cart starts from rest.
    let v0 = if printed.dwell > zero { zero } else { at.v };
    leg.v_prev = v0;
    if !terminal {
        leg.profile = cubics(
            v0,
            printed.v_prev,
            leg.v_next,
            at.a,
            printed.direction,
            config.lambda_start,
        )
        // A start speed against the leg's direction and at least max(|v_{i−1}|, |v_i|)
        // (possible only off the nominal path): no cubic covers the arc; the feedback law
        // takes the cart to p_i from the speed it has (proofs/profiles.md §1).
        .unwrap_or(Profile::Approach);
        return leg;
    }
    if v0 == zero {
        leg.profile = Profile::TerminalFromRest;
        return leg;
    }
    let fitted = match config.terminal {
        TerminalLaw::Eq24 => eq24(v0, at.a, at.b1, gamma),
        TerminalLaw::Cruise => cruise(v0, printed.v_prev, at.a, at.b1, gamma),
    };
    match fitted {
        Some(profile) => leg.profile = profile,
        None if printed.v_prev == zero => leg.profile = Profile::TerminalFromRest,
        None => {
            leg = printed;
            if config.terminal == TerminalLaw::Cruise {
                leg.profile = cruise(printed.v_prev, printed.v_prev, printed.d, T::one(), gamma)
                    .unwrap_or(printed.profile);
            }
        }
    }
    leg
}

/// The live cubics of a leg (proofs/profiles.md §1) from the start speed `v0` to `v_next` = v_i
/// over the measured arc length `a` in the direction `direction`: one cubic from v0 to v_i,
/// unless `v_mid` = v_{i−1} is faster than both ends, when the first cubic, from v0 to v_{i−1},
/// covers the fraction φ = |v_{i−1} − v0|/(2(|v_{i−1}| + |v0|)) ∈ (0, 1/2) of |a| and the second,
/// from v_{i−1} to v_i, the rest. A leg from rest to rest is [`Profile::Approach`]. A start speed
/// against the motion is turned round by a first cubic from v0 to v_m, the faster of v_{i−1} and
/// v_i, over τ_a = min(2/λ, |a|/(|v_m| + |v0|)) (`lambda` = λ), and the second, from v_m to v_i,
/// covers the rest. `None` where no such profile moves the cart towards p_i.
pub(super) fn cubics<T: Real>(
    v0: T,
    v_mid: T,
    v_next: T,
    a: T,
    direction: T,
    lambda: T,
) -> Option<Profile<T>> {
    let zero = T::zero();
    let two = T::lit(2.0);
    let toward = |v: T| v * direction > zero;
    let dist = a.abs();
    if a * direction > zero || dist == zero {
        return None;
    }
    if toward(-v0) {
        // Against the motion: turn round within 2/λ, backing at most |v0|·τ_a/2, then cover the
        // rest from the faster of v_{i−1} and v_i (proofs/profiles.md §1 (d)).
        let v_m = if v_mid.abs() > v_next.abs() {
            v_mid
        } else {
            v_next
        };
        if !toward(v_m) || v_m.abs() <= v0.abs() || !toward(v_m + v_next) {
            return None;
        }
        let tau_a = (two / lambda).min(dist / (v_m.abs() + v0.abs()));
        let first = (v_m.abs() - v0.abs()) * tau_a / two;
        let tau_f = tau_a + two * (dist - first) / (v_m + v_next).abs();
        return (tau_a.is_finite() && tau_f.is_finite() && tau_f > tau_a).then_some(
            Profile::Cubics {
                v_mid: v_m,
                tau_a,
                tau_f,
            },
        );
    }
    // Two cubics only for a hump: v_{i−1} faster than both ends. Otherwise one cubic from v0 to
    // v_i, which covers the arc at a mean speed of at least max(|v0|, |v_i|)/2 ≥ |v_{i−1}|/2.
    if v_mid.abs() <= v0.abs().max(v_next.abs()) {
        if v0 == zero && v_next == zero {
            return Some(Profile::Approach);
        }
        if !toward(v0 + v_next) {
            return None;
        }
        let tau_f = two * dist / (v0 + v_next).abs();
        return tau_f.is_finite().then_some(Profile::Cubics {
            v_mid: v0,
            tau_a: zero,
            tau_f,
        });
    }
    if !toward(v0 + v_mid) || !toward(v_mid + v_next) {
        return None;
    }
    let phi = (v_mid - v0).abs() / (two * (v_mid.abs() + v0.abs()));
    let tau_a = two * phi * dist / (v0 + v_mid).abs();
    let tau_f = tau_a + two * (T::one() - phi) * dist / (v_mid + v_next).abs();
    (tau_a.is_finite() && tau_f.is_finite()).then_some(Profile::Cubics {
        v_mid,
        tau_a,
        tau_f,
    })
}

/// (τ_a, τ_f) of a cubic profile: the joint of the two live cubics (0 for one) and the end.
pub(super) fn cubic_times<T: Real>(profile: &Profile<T>) -> Option<(T, T)> {
    match *profile {
        Profile::Cubic { tau_f } => Some((T::zero(), tau_f)),
        Profile::Cubics { tau_a, tau_f, .. } => Some((tau_a, tau_f)),
        _ => None,
    }
}

/// Eq. (24)'s δ and λ for v(0) = `v`, v̇(0) = 0 at arc length `a` with b1 = `b1` (b1 held
/// constant): δ = 1 + v/(γ b1 a), λ = v²/(γ a² δ); `None` unless 0 < δ < 1 and λ > 0 is finite.
fn eq24<T: Real>(v: T, a: T, b1: T, gamma: T) -> Option<Profile<T>> {
    let delta = T::one() + v / (gamma * b1 * a);
    let lambda = v * v / (gamma * a * a * delta);
    (delta > T::zero() && delta < T::one() && lambda > T::zero() && lambda.is_finite())
        .then_some(Profile::Terminal { delta, lambda })
}

/// The cruise law for v(0) = `v` at arc length `a` with b1 = `b1`, cruising at |`v_n`|:
/// V(0) = |v|/b1, x(0) = γ|a|/V(0), w = min(1/2, x(0) − 1), and V(τ) on the cubic of eq. (19)
/// from V(0) to |v_n| over |a|/(V(0) + |v_n|) (the time that cubic takes over half the arc);
/// `None` unless b1 > 0, v moves towards p_n and x(0) > 1 (the measured form of the terminal
/// condition γ > −v_{n−1}/d_{n−1}).
fn cruise<T: Real>(v: T, v_n: T, a: T, b1: T, gamma: T) -> Option<Profile<T>> {
    let zero = T::zero();
    let v_start = v.abs() / b1;
    let v_cruise = v_n.abs();
    let x0 = gamma * a.abs() / v_start;
    let tau_ramp = if v_start == v_cruise {
        zero
    } else {
        a.abs() / (v_start + v_cruise)
    };
    let ok = b1 > zero
        && v * a < zero
        && x0 > T::one()
        && x0.is_finite()
        && v_start.is_finite()
        && v_cruise > zero
        && tau_ramp.is_finite();
    ok.then(|| Profile::Cruise {
        v_start,
        v_cruise,
        tau_ramp,
        v_switch: v.abs(),
        w: T::lit(0.5).min(x0 - T::one()),
    })
}

/// The factor f = ψ_w(x)/x of the cruise law (proofs/profiles.md §5): 1 for x ≤ 1 − w (eq. (14)
/// itself), 1/x for x ≥ 1 + w (cruise at V), and between them the quadratic bend
/// ψ_w(x) = x − (x − 1 + w)²/(4w), which joins the two with a continuous slope.
///
/// Hidden from the documentation: a part of the sequencer's terminal law, public only for
/// tests/profiles.rs, which checks its shape (proofs/profiles.md §5).
#[doc(hidden)]
#[must_use]
pub fn cruise_factor<T: Real>(x: T, w: T) -> T {
    let one = T::one();
    if x <= one - w {
        one
    } else if x >= one + w {
        one / x
    } else {
        let u = x - one + w;
        (x - u * u / (T::lit(4.0) * w)) / x
    }
}

/// The factor of the feedback law started from rest at τ = 0: 1 − e^{−λτ} of eq. (22) under
/// [`ProfileFrom::Waypoint`]; under [`ProfileFrom::Switch`] the ramp 1 − (1 + λτ)e^{−λτ}, which
/// also starts with zero slope, so that v̇(0⁺) = 0 (proofs/profiles.md §2).
fn from_rest<T: Real>(tau: T, config: &Config<T>) -> T {
    let l = config.lambda_start * tau;
    from_rest_at(l, (-l).exp(), config)
}

/// [`from_rest`] at λτ = `l`, given e = e^{−l}.
fn from_rest_at<T: Real>(l: T, e: T, config: &Config<T>) -> T {
    match config.profile_from {
        ProfileFrom::Waypoint => T::one() - e,
        ProfileFrom::Switch => T::one() - (T::one() + l) * e,
    }
}

/// The overrun time of `leg`: ℑ, or 0 for a leg into a stop under [`ProfileFrom::Switch`].
pub(super) fn overrun_of<T: Real>(leg: &Leg<T>, config: &Config<T>) -> T {
    if config.profile_from == ProfileFrom::Switch && leg.v_next == T::zero() {
        T::zero()
    } else {
        config.overrun
    }
}

/// The speed law of a phase: a profile value, the feedback v = −γ b1 a·f with factor f, the
/// feedback blended with a decaying profile speed, or the cruise law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Speed<T> {
    Profile(T),
    Feedback(T),
    /// v = −γ f b1 a + `v` + `g`·a.
    Blend {
        f: T,
        v: T,
        g: T,
    },
    /// The cruise law at V = `v`, its speed held at most `u`, plus `vb` + `g`·a.
    Cruise {
        v: T,
        w: T,
        g: T,
        u: T,
        vb: T,
    },
}

/// The phase of leg `leg` at `tau_phase` since its switch, and its speed law evaluated at `tau`.
///
/// The two times differ only inside a step of the continuous-time integrator, which is cut at
/// every breakpoint and evaluates the whole step in the phase of its midpoint; elsewhere both
/// are τ. The boundaries belong to the earlier phase (τ ≤ τ_f is on the cubic).
/// `bumps` = (g, bump_v, μ) is the jump at the switch taken back by the feedback laws, with the
/// decay rate μ of bump_v
/// (proofs/profiles.md §2), (0, 0) under [`ProfileFrom::Waypoint`].
#[inline]
pub(super) fn leg_phase<T: Real>(
    leg: &Leg<T>,
    tau_phase: T,
    tau: T,
    config: &Config<T>,
    bumps: (T, T, T),
) -> (Phase, Speed<T>) {
    let (bump, bump_v, bump_rate) = bumps;
    if tau_phase < leg.dwell {
        return (Phase::StandStill, Speed::Profile(T::zero()));
    }
    let tau_phase = tau_phase - leg.dwell;
    let tau = (tau - leg.dwell).max(T::zero());
    // x·e^{−μτ}; a term that is zero (no jump at the switch, the usual case) is x itself, to the
    // sign of zero, because τ ≥ 0 is never NaN and e^{−μτ} ∈ [0, 1].
    let fade = |x: T, mu: T, tau: T| {
        if x == T::zero() {
            x
        } else {
            x * (-mu * tau).exp()
        }
    };
    // The feedback law blended in (proofs/profiles.md §2): from the speed v0 ≠ 0 it takes over,
    // v = −γ b1 a (1 − e^{−λτ}) + v0 e^{−λτ}; from rest, v = −γ b1 a f(τ) with the ramp f of
    // [`from_rest`]; either with the bump g·a·e^{−λτ} of the switch.
    // The speed v0 decays at the rate μ (λ for the overrun speed v_I).
    // One exponential e^{−λτ} serves the ramp, the bump and, at the rate λ, the speed.
    // `rest`: a leg from rest (a rest-to-rest leg, the terminal leg from rest), on which v0 is
    // the bump of the switch and the law's factor is the ramp from rest whatever v0 is, so that
    // v̇(0⁺) is the bump's alone (proofs/profiles.md §2 (b)).
    let blend_in = |tau: T, v0: T, g: T, mu: T, rest: bool| {
        let l = config.lambda_start * tau;
        let e = (-l).exp();
        let f = if rest || v0 == T::zero() {
            from_rest_at(l, e, config)
        } else {
            T::one() - e
        };
        if v0 == T::zero() && g == T::zero() {
            Speed::Feedback(f)
        } else {
            Speed::Blend {
                f,
                v: if mu == config.lambda_start {
                    v0 * e
                } else {
                    fade(v0, mu, tau)
                },
                g: g * e,
            }
        }
    };
    match leg.profile {
        Profile::Cubic { .. } | Profile::Cubics { .. } => {
            let (tau_a, tau_f) = cubic_times(&leg.profile).unwrap_or((T::zero(), T::zero()));
            let hold = overrun_of(leg, config);
            if tau_phase <= tau_f {
                let v = match leg.profile {
                    Profile::Cubics { v_mid, .. } if tau < tau_a => {
                        cubic(leg.v_prev, v_mid, tau / tau_a)
                    }
                    Profile::Cubics { v_mid, .. } => {
                        cubic(v_mid, leg.v_next, (tau - tau_a) / (tau_f - tau_a))
                    }
                    _ => cubic(leg.v_prev, leg.v_next, tau / tau_f),
                };
                (Phase::Transit, Speed::Profile(v))
            } else if tau_phase <= tau_f + hold {
                (Phase::Overrun, Speed::Profile(leg.v_next))
            } else if config.profile_from == ProfileFrom::Switch {
                (
                    Phase::Feedback,
                    blend_in(
                        (tau - tau_f - hold).max(T::zero()),
                        leg.v_next,
                        T::zero(),
                        config.lambda_start,
                        false,
                    ),
                )
            } else {
                (Phase::Feedback, Speed::Feedback(T::one()))
            }
        }
        Profile::Approach => (
            Phase::Approach,
            blend_in(tau, bump_v, bump, bump_rate, true),
        ),
        Profile::Terminal { delta, lambda } => {
            let f = T::one() - delta * (-lambda * tau).exp();
            let speed = if bump == T::zero() && bump_v == T::zero() {
                Speed::Feedback(f)
            } else {
                Speed::Blend {
                    f,
                    v: fade(bump_v, bump_rate, tau),
                    g: fade(bump, config.lambda_start, tau),
                }
            };
            (Phase::Terminal, speed)
        }
        Profile::TerminalFromRest => (
            Phase::Terminal,
            blend_in(tau, bump_v, bump, bump_rate, true),
        ),
        Profile::Cruise {
            v_start,
            v_cruise,
            tau_ramp,
            v_switch,
            w,
        } => {
            let (v, u) = if tau < tau_ramp {
                let s = tau / tau_ramp;
                (cubic(v_start, v_cruise, s), cubic(v_switch, v_cruise, s))
            } else if tau_ramp > T::zero() {
                (v_cruise, v_cruise)
            } else {
                (v_cruise, v_cruise.max(v_switch))
            };
            (
                Phase::Terminal,
                Speed::Cruise {
                    v,
                    w,
                    g: fade(bump, config.lambda_start, tau),
                    u,
                    vb: fade(bump_v, bump_rate, tau),
                },
            )
        }
    }
}

/// The cubic of eq. (19) at s = τ/τ_f ∈ [0, 1]: v_{i−1} + Δv (3s² − 2s³).
///
/// Hidden from the documentation: a part of the sequencer's profiles, public only for
/// tests/sequencer.rs, which checks it against eqs. (19)–(20).
#[doc(hidden)]
#[must_use]
pub fn cubic<T: Real>(v_prev: T, v_next: T, s: T) -> T {
    let s = s.max(T::zero()).min(T::one());
    let v = v_prev + (v_next - v_prev) * s * s * (T::lit(3.0) - T::lit(2.0) * s);
    // Rounding can put v an ulp outside [v_prev, v_next] (and give a stop the wrong sign).
    v.max(v_prev.min(v_next)).min(v_prev.max(v_next))
}

impl<S: AsRef<[Waypoint<T>]>, T: Real> SequencerBase<S, T> {
    /// The time since the cart started moving at `t` \[s\] on a feedback law from rest: the
    /// start, and a leg from rest (a rest-to-rest leg, the terminal leg from rest) that has no
    /// bump from its switch, after its stand-still; `None` on every other law
    /// (proofs/profiles.md §10).
    fn rest_time(&self, t: T) -> Option<T> {
        let zero = T::zero();
        match &self.leg {
            None => Some(self.tau(t)),
            Some(leg) => {
                let from_rest =
                    matches!(leg.profile, Profile::Approach | Profile::TerminalFromRest)
                        && leg.v_prev == zero
                        && self.bump == zero
                        && self.bump_v == zero;
                from_rest.then(|| (self.tau(t) - leg.dwell).max(zero))
            }
        }
    }

    /// V of [`Config::speed_scale`] for this path and configuration: +MAX (none) under
    /// [`ProfileFrom::Waypoint`], for [`SpeedScale::Off`], and for [`SpeedScale::Path`] on a path
    /// whose speeds are all 0.
    pub(super) fn resolve_speed_cap(&self) -> T {
        if self.config.profile_from != ProfileFrom::Switch {
            return T::max_value();
        }
        let v = match self.config.speed_scale {
            SpeedScale::Path => self
                .path
                .waypoints()
                .iter()
                .fold(T::zero(), |m, w| m.max(w.v.abs())),
            SpeedScale::Fixed(v) => v,
            SpeedScale::Off => T::zero(),
        };
        if v > T::zero() && v.is_finite() {
            v
        } else {
            T::max_value()
        }
    }

    /// `command` held to the speed `cap` (the speed scale V, or its ramp from rest): scaled by
    /// cap/|v|, v and ω together, where |v| > cap (proofs/profiles.md §10).
    pub(super) fn speed_capped(&self, command: Command<T>, cap: T) -> Command<T> {
        if command.v.abs() > cap && cap < T::max_value() {
            let s = cap / command.v.abs();
            Command {
                v: if command.v > T::zero() { cap } else { -cap },
                omega: command.omega * s,
            }
        } else {
            command
        }
    }

    /// The command of the current phase at time `t` for the circle map `z` about p_I, without
    /// switching or arrival checks: the right-hand side the continuous-time simulator integrates.
    ///
    /// Hidden from the documentation: the integrator's view is [`Hybrid::command_at`]; this
    /// stays public for the tests that evaluate a leg's speed law at a chosen circle map
    /// (tests/sequencer.rs, tests/profiles.rs, tests/path_following.rs, tests/noise.rs).
    #[doc(hidden)]
    #[must_use]
    pub fn evaluate(&self, t: T, z: &CircleMap<T>) -> Step<T> {
        self.evaluate_in(t, t, z)
    }

    /// [`Sequencer::evaluate`] with the phase taken at `phase_time` and the speed law evaluated
    /// at `t` (see [`Hybrid::command_at`]).
    pub(super) fn evaluate_in(&self, phase_time: T, t: T, z: &CircleMap<T>) -> Step<T> {
        let (phase, law) = match &self.leg {
            None => (
                Phase::Start,
                Speed::Feedback(from_rest(self.tau(t), &self.config)),
            ),
            Some(leg) => leg_phase(
                leg,
                self.tau(phase_time),
                self.tau(t),
                &self.config,
                (self.bump, self.bump_v, self.bump_rate),
            ),
        };
        let k = self.heading_gain(z.alpha);
        // Under an angular acceleration limit the heading term is shaped (Limits::heading_gain).
        let gains = Gains {
            gamma: self.path.gains.gamma(),
            k,
        };
        let gains = &gains;
        // A speed term that does not vanish with a turns at b2·v, unbounded beside p_I: held to
        // the leg's turn cap (proofs/profiles.md §8).
        // Into a stop left only at rest the term is also held to |v| ≤ (B + 2)γ|a|, which
        // vanishes with a: the cart comes to rest at p_I instead of passing it at speed, where
        // crossing p_I's y axis at a lateral offset ρ turns θ_d by up to 2π within a distance of
        // order ρ (proofs/profiles.md §8, proofs/simulator.md §2).
        let cap = |v: T| {
            if self.turn_cap == T::max_value() {
                return v;
            }
            let turn = (z.b2 * v).abs();
            let v = if turn > self.turn_cap {
                v * (self.turn_cap / turn)
            } else {
                v
            };
            let rest = stop_gain(self.path.gains.gamma()) * z.a.abs();
            if self.wait_for_rest && v.abs() > rest {
                v * (rest / v.abs())
            } else {
                v
            }
        };
        // The bump of a switch facing away with a speed towards p_I multiplies b1·a (`bump_b1`).
        let shape = |g: T| if self.bump_b1 { g * z.b1 } else { g };
        // The feedback family uses the bounded product b2·a (circle-map.md §3).
        let command = match law {
            Speed::Profile(v) => profile_command(k, cap(v), z),
            Speed::Feedback(f) => feedback_command(gains, f, z),
            Speed::Blend { f, v, g } => add(feedback_command(gains, f, z), cap(v), shape(g), z),
            Speed::Cruise { v, w, g, u, vb } => {
                let x = (self.path.gains.gamma() * z.a.abs() / v).saturate();
                let mut f = cruise_factor(x, w);
                // |v| = V·ψ_w(x)·|b1|, held at most u (proofs/profiles.md §5).
                let speed = v * x * f * z.b1.abs();
                if speed > u {
                    f = f * (u / speed);
                }
                add(feedback_command(gains, f, z), cap(vb), shape(g), z)
            }
        };
        // The speed scale (proofs/profiles.md §10): v and ω by one factor, the curvature kept;
        // on a feedback law from rest it ramps up as V·h(λτ) over 1/λ, h the cubic 3s² − 2s³.
        let command = match self.rest_time(t) {
            Some(tau) if self.speed_cap < T::max_value() => self.speed_capped(
                command,
                cubic(T::zero(), self.speed_cap, self.config.lambda_start * tau),
            ),
            _ => self.speed_capped(command, self.speed_cap),
        };
        Step {
            command,
            index: self.index,
            phase,
            a: z.a,
            alpha: z.alpha,
            switch: None,
            scale: T::one(),
            curvature_kept: true,
        }
    }
}
