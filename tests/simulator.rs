//! The closed-loop simulator (proofs/simulator.md): continuous-time RK4 with located events against
//! an adaptive DOP853 reference driven through the sequencer's public continuous-time interface,
//! the sampled zero-order hold, seeded measurement noise, settings validation, and the point law
//! runs of Fig. 4.
#![cfg(feature = "sim")]

mod common;
use common::dop853::{self, Controlled, Reference, State, Switched, dop853, pose_of, state_of};
use common::fixtures::{CORRIDOR, CORRIDOR_GOAL, CORRIDOR_START, corridor_gains};
use common::oracle;
use common::strategies::*;

use core::f64::consts::{FRAC_PI_2, PI};

use differential_equations::ode::{ODE, solve_ode};
use differential_equations::solout::DefaultSolout;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use sordalen::Hybrid;
use sordalen::sequencer::{Config, Event};
use sordalen::sim::{MAX_STEPS, Mode, Noise, Outcome, Settings, SimError, run_path, run_point};
use sordalen::{
    Command, Gains, Path, Phase, PointLaw, Pose, Sequencer, Waypoint, error_frame, wrap_angle,
};

// ---------------------------------------------------------------------------------------------
// The corridor of Fig. 5 and the Fig. 4 set.

/// Long enough for the corridor to arrive (it does at ≈ 34 s at h = 1 ms).
const CORRIDOR_DURATION: f64 = 40.0;
/// The step of the continuous runs and the period of its sampled runs [s].
const H: f64 = 1e-3;

const fn waypoint(x: f64, y: f64, theta: f64, v: f64, eps: f64) -> Waypoint<f64> {
    Waypoint {
        pose: Pose::new(x, y, theta),
        v,
        eps,
        dwell: 0.0,
    }
}

/// A path that visits every clock phase: a stand-still at p_1 (entered at t = 0, since the start
/// lies within ε_1 = 0.3 of p_1: a pending event), the cubic to p_2, the overrun and the feedback
/// law of eq. (21) (the cart is late and ℑ = 0.1 s), a stop at p_3 with a stand-still, and the
/// terminal law from rest to p_4.
static STOP_AND_GO: [Waypoint<f64>; 3] = [
    Waypoint {
        dwell: 0.5,
        ..waypoint(1.0, 1.0, FRAC_PI_2, 0.0, 0.3)
    },
    waypoint(1.0, 2.0, FRAC_PI_2, 0.5, 0.01),
    Waypoint {
        dwell: 0.5,
        ..waypoint(2.0, 3.0, 0.0, 0.0, 0.01)
    },
];
/// p_4, the goal of [`STOP_AND_GO`].
const STOP_AND_GO_GOAL: Pose<f64> = Pose::new(3.0, 3.0, 0.0);
/// ℑ of the stop-and-go run [s]: short, so that the late cart reaches the feedback phase.
const STOP_AND_GO_OVERRUN: f64 = 0.1;

fn stop_and_go() -> Sequencer<'static, f64> {
    let gains = corridor_gains();
    let path = Path::new(&STOP_AND_GO, STOP_AND_GO_GOAL, gains).expect("a valid path");
    // The printed rules, whose overrun and full-gain feedback phases this run visits; the
    // corridor runs with the default rules.
    let config = Config {
        overrun: STOP_AND_GO_OVERRUN,
        ..Config::paper()
    };
    Sequencer::new(path, config).expect("a valid configuration")
}

/// A continuous-time test case: the sequencer, the start, the goal, and the events it takes.
struct Scenario {
    name: &'static str,
    sequencer: fn() -> Sequencer<'static, f64>,
    start: Pose<f64>,
    goal: Pose<f64>,
    /// The number of switches (then the alignment and the arrival follow).
    switches: usize,
}

const SCENARIOS: [Scenario; 2] = [
    Scenario {
        name: "corridor",
        sequencer: corridor,
        start: CORRIDOR_START,
        goal: CORRIDOR_GOAL,
        switches: 5,
    },
    Scenario {
        name: "stop-and-go",
        sequencer: stop_and_go,
        start: CORRIDOR_START,
        goal: STOP_AND_GO_GOAL,
        switches: 3,
    },
];

impl Scenario {
    fn run(&self, settings: &Settings) -> Outcome {
        run_path((self.sequencer)(), self.start, settings).expect("valid settings")
    }

    /// The events the run takes in order: every switch, the alignment, the arrival.
    fn expected_events(&self) -> Vec<Event> {
        (2..=self.switches + 1)
            .map(|to| Event::Switched { to })
            .chain([Event::Aligning, Event::Arrived])
            .collect()
    }
}

fn corridor() -> Sequencer<'static, f64> {
    let gains = corridor_gains();
    let path = Path::new(&CORRIDOR, CORRIDOR_GOAL, gains).expect("the corridor is a valid path");
    Sequencer::new(path, Config::default()).expect("the default configuration is valid")
}

fn run_corridor(settings: &Settings) -> Outcome {
    run_path(corridor(), CORRIDOR_START, settings).expect("valid settings")
}

/// |Δx|, |Δy| of two positions, the larger one [m].
fn position_gap(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    (a.x - b.x).abs().max((a.y - b.y).abs())
}

/// |Δθ| of two headings, wrapped [rad].
fn heading_gap(a: &Pose<f64>, b: &Pose<f64>) -> f64 {
    wrap_angle(a.theta - b.theta).abs()
}

/// Within both arrival tolerances (distance and heading, default √ε) of `goal`, the distance as
/// the sequencer forms it in p_n's error frame to the few ulps by which this formula can differ.
fn at_goal(q: &Pose<f64>, goal: &Pose<f64>) -> bool {
    let tol = f64::EPSILON.sqrt();
    (q.x - goal.x).hypot(q.y - goal.y) <= tol * (1.0 + 4.0 * f64::EPSILON)
        && heading_gap(q, goal) <= tol
}

/// The events of a continuous run in order: every switch, the start of the alignment (the first
/// sample in `Align`, or in `Arrived` where the cart reaches the arrival distance within the
/// heading tolerance and arrives at once), the arrival.
fn events_of(out: &Outcome) -> Vec<(f64, Event)> {
    let mut events: Vec<(f64, Event)> = out
        .switches
        .iter()
        .map(|s| (s.t, Event::Switched { to: s.to_index }))
        .collect();
    if let Some(s) = out
        .samples
        .iter()
        .find(|s| matches!(s.phase, Phase::Align | Phase::Arrived))
    {
        events.push((s.t, Event::Aligning));
    }
    if let Some(t) = out.arrival_time {
        events.push((t, Event::Arrived));
    }
    events
}

/// Whether `event` is one that [`events_of`] lists: the final approach's entry and exit
/// (`Event::Approaching`, `Event::LeftApproach`) change the terminal leg's mode but are not
/// recorded in an `Outcome`.
fn listed(event: &Event) -> bool {
    !matches!(event, Event::Approaching | Event::LeftApproach)
}

/// Every event of the continuous run `out` with its time, the final approach's included: a fresh
/// `seq` fired, as the simulator does, at each recorded sample while its guard is ≤ 0 there (a
/// located event is recorded as a sample with its guard ≤ 0).
fn fired_events(mut seq: Sequencer<'static, f64>, out: &Outcome) -> Vec<(f64, Event)> {
    let mut events = Vec::new();
    for s in &out.samples {
        while seq.guard(s.t, &s.pose).is_some_and(|g| g <= 0.0) {
            events.push((s.t, seq.fire(s.t, &s.pose)));
        }
    }
    events
}

// ---------------------------------------------------------------------------------------------
// The reference: the switched system integrated mode by mode with DOP853 (common::dop853).

/// Integrates the switched system of `seq` from `start` with DOP853 at rtol = atol = `tol`:
/// each mode until its guard crosses zero from above, its next clock breakpoint, the next time of
/// `at`, or `t_end`; an event is located by bisection on the re-integrated end state to 1e-14
/// relative, fired with `Sequencer::fire`, and the integration restarts in the new mode. The
/// events recorded are those [`listed`] names.
fn reference(
    seq: Sequencer<'static, f64>,
    start: Pose<f64>,
    t_end: f64,
    at: &[f64],
    tol: f64,
) -> Reference {
    let mut out = dop853::reference(&mut Controlled(seq), start, t_end, at, tol);
    out.events.retain(|(_, event, _)| listed(event));
    out
}

// ---------------------------------------------------------------------------------------------
// §1 An independent right-hand side: the printed rules transcribed from the paper.
//
// The reference above integrates the crate's own `Sequencer::command_at`, `guard` and `fire`, so
// it checks the integrator, not the law. The transcription below shares no code with the crate's
// law: the error frame is eqs. (2)–(4) written out, (a, α, b1, b2) come from the high-precision
// oracle (tests/common/oracle.rs, ≥ 256 bits, correctly rounded), the phases are those the paper
// prints (proofs/sequencer.md §1–§4, ERRATA.md §E2), and the unicycle is eq. (1) written out.

/// The circle map about `r` at `q`: the error frame of eqs. (2)–(4), then the oracle.
fn literal_map(q: &Pose<f64>, r: &Pose<f64>) -> oracle::Exact {
    let (dx, dy) = (q.x - r.x, q.y - r.y);
    let (s, c) = r.theta.sin_cos();
    oracle::exact(
        c * dx + s * dy,
        -s * dx + c * dy,
        wrap_angle(q.theta - r.theta),
    )
}

/// A mode of the printed scheme (Section III).
#[derive(Debug, Clone, Copy, PartialEq)]
enum LitMode {
    /// I = 1, eq. (22): v = −γ b1 a (1 − e^{−λt}).
    Start,
    /// I = i < n since t_s: the cubic of eqs. (19)–(20) for τ_f = −2d_{i−1}/(v_{i−1} + v_i), v_i
    /// for ℑ, then v = −γ b1 a (eq. (21)).
    Leg { i: usize, t_s: f64, tau_f: f64 },
    /// I = n since t_s, eq. (24) with δ = 1 + v_{n−1}/(d_{n−1}γ) and
    /// λ = v_{n−1}²/((d_{n−1}γ + v_{n−1})d_{n−1}).
    Terminal { t_s: f64, delta: f64, lambda: f64 },
    /// Within the arrival distance of p_n: v = 0, ω = −kθ_e (proofs/sequencer.md §4).
    Align,
    /// |θ_e| within the arrival heading: zero.
    Arrived,
}

/// The printed scheme for one path without stand-stills or legs from rest: p_1..p_n (p_n the
/// goal), v_1..v_{n−1}, ε_1..ε_{n−1}, the gains, and the constants of `Config::paper()`.
struct Literal {
    poses: Vec<Pose<f64>>,
    v: Vec<f64>,
    eps: Vec<f64>,
    gamma: f64,
    k: f64,
    lambda: f64,
    overrun: f64,
    arrival_distance: f64,
    arrival_heading: f64,
}

impl Literal {
    /// The corridor of Fig. 5 with γ = k = 2 and `Config::paper()`.
    fn corridor() -> Self {
        let c = Config::<f64>::paper();
        Self {
            poses: CORRIDOR
                .iter()
                .map(|w| w.pose)
                .chain([CORRIDOR_GOAL])
                .collect(),
            v: CORRIDOR.iter().map(|w| w.v).collect(),
            eps: CORRIDOR.iter().map(|w| w.eps).collect(),
            gamma: 2.0,
            k: 2.0,
            lambda: c.lambda_start,
            overrun: c.overrun,
            arrival_distance: c.arrival_distance,
            arrival_heading: c.arrival_heading,
        }
    }

    /// n.
    fn n(&self) -> usize {
        self.poses.len()
    }

    /// p_i, 1-based.
    fn p(&self, i: usize) -> Pose<f64> {
        self.poses[i - 1]
    }

    /// d_{i−1}: the arc length a of p_{i−1} about p_i (< 0 for a forward leg).
    fn d(&self, i: usize) -> f64 {
        literal_map(&self.p(i - 1), &self.p(i)).a
    }

    /// The point of attraction of a mode.
    fn target(&self, m: LitMode) -> Pose<f64> {
        match m {
            LitMode::Start => self.p(1),
            LitMode::Leg { i, .. } => self.p(i),
            _ => self.p(self.n()),
        }
    }

    /// The mode entered at time `t` when the guard of `m` crosses zero.
    fn next(&self, m: LitMode, t: f64) -> LitMode {
        let leg = |i: usize| {
            if i < self.n() {
                let tau_f = -2.0 * self.d(i) / (self.v[i - 2] + self.v[i - 1]);
                LitMode::Leg { i, t_s: t, tau_f }
            } else {
                let (v, d, g) = (self.v[self.n() - 2], self.d(self.n()), self.gamma);
                LitMode::Terminal {
                    t_s: t,
                    delta: 1.0 + v / (d * g),
                    lambda: v * v / ((d * g + v) * d),
                }
            }
        };
        match m {
            LitMode::Start => leg(2),
            LitMode::Leg { i, .. } => leg(i + 1),
            LitMode::Terminal { .. } => LitMode::Align,
            LitMode::Align | LitMode::Arrived => LitMode::Arrived,
        }
    }

    /// The guard of `m` at `q`, whose crossing of zero from above ends the mode: |a| − ε_I while
    /// I < n, the distance to p_n less the arrival distance on the terminal leg, |θ_e| less the
    /// arrival heading while aligning.
    fn guard(&self, m: LitMode, q: &Pose<f64>) -> Option<f64> {
        let r = self.target(m);
        match m {
            LitMode::Start => Some(literal_map(q, &r).a.abs() - self.eps[0]),
            LitMode::Leg { i, .. } => Some(literal_map(q, &r).a.abs() - self.eps[i - 1]),
            LitMode::Terminal { .. } => Some((q.x - r.x).hypot(q.y - r.y) - self.arrival_distance),
            LitMode::Align => Some(wrap_angle(q.theta - r.theta).abs() - self.arrival_heading),
            LitMode::Arrived => None,
        }
    }

    /// The times at which the speed law of `m` changes form: τ_f and τ_f + ℑ of a leg.
    fn breakpoints(&self, m: LitMode) -> [f64; 2] {
        match m {
            LitMode::Leg { t_s, tau_f, .. } => [t_s + tau_f, t_s + tau_f + self.overrun],
            _ => [f64::INFINITY; 2],
        }
    }

    /// (v, ω) of mode `m` at (t, q), the leg's phase taken at `phase_time`; ω = −b2 v − kα
    /// (eq. (17)) in every phase but the alignment.
    fn command(&self, m: LitMode, phase_time: f64, t: f64, q: &Pose<f64>) -> (f64, f64) {
        let r = self.target(m);
        let z = literal_map(q, &r);
        let feedback = -self.gamma * z.b1 * z.a;
        let v = match m {
            LitMode::Start => feedback * (1.0 - (-self.lambda * t).exp()),
            LitMode::Leg { i, t_s, tau_f } => {
                let (v_prev, v_i) = (self.v[i - 2], self.v[i - 1]);
                let tau = t - t_s;
                if phase_time - t_s < tau_f {
                    let s = tau / tau_f;
                    v_prev + (v_i - v_prev) * (3.0 * s * s - 2.0 * s * s * s)
                } else if phase_time - t_s < tau_f + self.overrun {
                    v_i
                } else {
                    feedback
                }
            }
            LitMode::Terminal { t_s, delta, lambda } => {
                feedback * (1.0 - delta * (-lambda * (t - t_s)).exp())
            }
            LitMode::Align => return (0.0, -self.k * wrap_angle(q.theta - r.theta)),
            LitMode::Arrived => return (0.0, 0.0),
        };
        (v, -z.b2 * v - self.k * z.alpha)
    }
}

/// One mode of the transcription as an ODE: eq. (1), q̇ = (v cos θ, v sin θ, ω).
struct LiteralRhs<'l> {
    lit: &'l Literal,
    mode: LitMode,
    phase_time: f64,
}

impl ODE<f64, State> for LiteralRhs<'_> {
    fn diff(&self, t: f64, y: &State, dydt: &mut State) {
        let q = pose_of(y);
        let (v, omega) = self.lit.command(self.mode, self.phase_time, t, &q);
        *dydt = [v * y[2].cos(), v * y[2].sin(), omega];
    }
}

/// The transcription as a switched system: its current mode, entered by [`Literal::next`].
struct LiteralSystem<'l> {
    lit: &'l Literal,
    mode: LitMode,
}

impl Switched for LiteralSystem<'_> {
    fn rhs(&self, phase_time: f64) -> impl ODE<f64, State> + '_ {
        LiteralRhs {
            lit: self.lit,
            mode: self.mode,
            phase_time,
        }
    }
    fn guard(&self, _t: f64, q: &Pose<f64>) -> Option<f64> {
        self.lit.guard(self.mode, q)
    }
    /// The next mode, its event labelled with the crate's [`Event`] names.
    fn fire(&mut self, t: f64, _q: &Pose<f64>) -> Event {
        let next = self.lit.next(self.mode, t);
        let event = match next {
            LitMode::Leg { i, .. } => Event::Switched { to: i },
            LitMode::Terminal { .. } => Event::Switched { to: self.lit.n() },
            LitMode::Align => Event::Aligning,
            LitMode::Start | LitMode::Arrived => Event::Arrived,
        };
        self.mode = next;
        event
    }
    fn finished(&self, _t: f64, _q: &Pose<f64>) -> bool {
        self.mode == LitMode::Arrived
    }
    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let later = self
            .lit
            .breakpoints(self.mode)
            .into_iter()
            .filter(|&b| b > t);
        Some(later.fold(f64::INFINITY, f64::min))
    }
}

/// The transcription integrated with DOP853 at rtol = atol = `tol` from `start` to `t_end`, event
/// by event as [`reference`] does (bisection on the re-integrated state to 1e-14 relative); the
/// events are labelled with the crate's [`Event`] names for the comparison.
fn literal_reference(
    lit: &Literal,
    start: Pose<f64>,
    t_end: f64,
    at: &[f64],
    tol: f64,
) -> Reference {
    let mut system = LiteralSystem {
        lit,
        mode: LitMode::Start,
    };
    dop853::reference(&mut system, start, t_end, at, tol)
}

/// The corridor under the printed rules, as [`Literal::corridor`] transcribes them.
fn corridor_paper() -> Sequencer<'static, f64> {
    let gains = corridor_gains();
    let path = Path::new(&CORRIDOR, CORRIDOR_GOAL, gains).expect("the corridor is valid");
    Sequencer::new(path, Config::paper()).expect("a valid configuration")
}

/// The duration of the printed-rules corridor runs [s]: they arrive at ≈ 34 s.
const PAPER_CORRIDOR_DURATION: f64 = 60.0;

/// The end of the transcription's runs [s]: after the five switches (the last at ≈ 17.7 s) and
/// the last of [`FIXED_TIMES`], in the terminal approach. Its last metres to the arrival distance,
/// where b2 ~ 2/ρ grows without bound, take DOP853 on the ≥ 256-bit oracle about 70 s; the
/// alignment is compared with the crate-driven reference instead (it is ill-conditioned anyway,
/// see [`ALIGN_TIME_TOL`]).
const TRANSCRIPTION_END: f64 = 26.0;

/// Checks proofs/simulator.md §1: the crate's continuous mode (RK4 at h = 1 ms, events located)
/// on the corridor under the printed rules agrees with an independent right-hand side, DOP853
/// (rtol = atol = 1e-13) on a transcription of the paper's scheme that shares no code with the
/// crate's law (the error frame written out, the circle map from the ≥ 256-bit oracle, the phases
/// of eqs. (19)–(24) transcribed, eq. (1) written out): the same five switches in order, their
/// times and poses, and the poses at the fixed times (one in each leg and two on the terminal
/// leg), within the tolerances of the crate-driven reference above; the RK4 run goes on to align
/// and arrive. The transcription is checked against itself at 10× its tolerance.
#[test]
fn continuous_matches_an_independent_transcription_of_the_printed_rules() {
    let lit = Literal::corridor();
    let exact = literal_reference(
        &lit,
        CORRIDOR_START,
        TRANSCRIPTION_END,
        &FIXED_TIMES,
        REF_TOL,
    );
    let coarse = literal_reference(&lit, CORRIDOR_START, TRANSCRIPTION_END, &[], 10.0 * REF_TOL);
    let n = lit.n() - 1;
    let switches: Vec<Event> = (2..=lit.n()).map(|to| Event::Switched { to }).collect();
    let kinds: Vec<Event> = exact.events.iter().map(|e| e.1).collect();
    assert_eq!(kinds, switches, "transcription events");
    for (e, c) in exact.events.iter().zip(&coarse.events) {
        assert!(
            (e.0 - c.0).abs() < SWITCH_TIME_TOL / 10.0,
            "transcription switch at {} vs {} (tol ×10)",
            e.0,
            c.0
        );
    }

    let run = |duration: f64| {
        run_path(
            corridor_paper(),
            CORRIDOR_START,
            &Settings::continuous(H).for_duration(duration),
        )
        .expect("valid settings")
    };
    let out = run(PAPER_CORRIDOR_DURATION);
    let rk4 = events_of(&out);
    let kinds: Vec<Event> = rk4.iter().map(|e| e.1).collect();
    let expected: Vec<Event> = switches
        .iter()
        .copied()
        .chain([Event::Aligning, Event::Arrived])
        .collect();
    assert_eq!(kinds, expected, "RK4 events");
    assert!(
        at_goal(&out.final_pose(), &CORRIDOR_GOAL),
        "{:?}",
        out.final_pose()
    );
    assert_eq!(out.switches.len(), n);
    let (mut dt, mut dq, mut dth) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (s, r) in out.switches.iter().zip(&exact.events) {
        let what = format!("switch to {} at {} vs {}", s.to_index, s.t, r.0);
        dt = dt.max((s.t - r.0).abs());
        dq = dq.max(position_gap(&s.pose, &r.2));
        dth = dth.max(heading_gap(&s.pose, &r.2));
        assert!((s.t - r.0).abs() <= SWITCH_TIME_TOL, "{what}");
        assert!(
            position_gap(&s.pose, &r.2) <= POSITION_TOL,
            "{what}: {:?} vs {:?}",
            s.pose,
            r.2
        );
        assert!(
            heading_gap(&s.pose, &r.2) <= HEADING_TOL,
            "{what}: {:?} vs {:?}",
            s.pose,
            r.2
        );
    }
    assert_eq!(exact.at.len(), FIXED_TIMES.len());
    for &(t, q_ref) in &exact.at {
        let q = run(t).final_pose();
        dq = dq.max(position_gap(&q, &q_ref));
        dth = dth.max(heading_gap(&q, &q_ref));
        assert!(
            position_gap(&q, &q_ref) <= POSITION_TOL,
            "t = {t}: {q:?} vs {q_ref:?}"
        );
        assert!(
            heading_gap(&q, &q_ref) <= HEADING_TOL,
            "t = {t}: {q:?} vs {q_ref:?}"
        );
    }
    eprintln!(
        "transcription vs RK4: switch times {dt:e} s, positions {dq:e} m, headings {dth:e} rad; \
         {} DOP853 steps",
        exact.steps
    );
}

/// The times at which the point runs are compared [s]: before any of the Fig. 4 runs comes
/// within the arrival distance (the first does at ≈ 13 s).
const POINT_TIMES: [f64; 3] = [0.5, 1.0, 2.0];

/// How close to π a start's |α(0)| counts as on the set ℰ [rad]: far above the rounding of α
/// (a few ulps of π) and far below the distance of any other Fig. 4 start from ℰ.
const ON_E: f64 = 1e-9;

/// Checks proofs/simulator.md §1: `sim::run_point` (continuous, RK4 at 1 ms) on the Fig. 4 set
/// (γ = 1.35, k = 4.60, every other start on the unit circle but those on ℰ, where the solution
/// is not unique) agrees with DOP853 (rtol = atol = 1e-13) on
/// eqs. (14)–(15) transcribed (the error frame written out, the circle map from the oracle),
/// at the times of [`POINT_TIMES`], within the position and heading tolerances of the path runs.
#[test]
fn run_point_matches_an_independent_transcription_of_the_point_law() {
    let law = fig4_law();
    let (gamma, k) = (law.gains().gamma(), law.gains().k());
    let goal = *law.reference();
    struct PointRhs {
        gamma: f64,
        k: f64,
        goal: Pose<f64>,
    }
    impl ODE<f64, State> for PointRhs {
        fn diff(&self, _t: f64, y: &State, dydt: &mut State) {
            let z = literal_map(&pose_of(y), &self.goal);
            let v = -self.gamma * z.b1 * z.a;
            *dydt = [v * y[2].cos(), v * y[2].sin(), -z.b2 * v - self.k * z.alpha];
        }
    }
    let rhs = PointRhs { gamma, k, goal };
    let (mut dq, mut dth, mut compared) = (0.0_f64, 0.0_f64, 0);
    for start in fig4_starts().step_by(2) {
        // A start on ℰ (α = ±π, here exactly in real arithmetic) has no unique solution: the law
        // turns one way for α = π and the other for α = −π, and the rounding of the inputs picks
        // one (singular-sets.md); the oracle and the crate may round to different sides.
        if PI - literal_map(&start, &goal).alpha.abs() < ON_E {
            continue;
        }
        compared += 1;
        let (mut t, mut y) = (0.0, state_of(&start));
        for &t_at in &POINT_TIMES {
            let sol = solve_ode(
                &mut dop853(REF_TOL),
                &rhs,
                t,
                t_at,
                &y,
                &mut DefaultSolout::new(),
            )
            .expect("DOP853 integrates the point law");
            (t, y) = (t_at, *sol.y.last().expect("an end point"));
            let q_ref = pose_of(&y);
            let out = run_point(law, start, &Settings::continuous(H).for_duration(t_at))
                .expect("valid settings");
            assert!(
                out.arrival_time.is_none(),
                "{start:?} arrived before t = {t_at}"
            );
            let q = out.final_pose();
            dq = dq.max(position_gap(&q, &q_ref));
            dth = dth.max(heading_gap(&q, &q_ref));
            assert!(
                position_gap(&q, &q_ref) <= POSITION_TOL,
                "{start:?}, t = {t_at}: {q:?} vs {q_ref:?}"
            );
            assert!(
                heading_gap(&q, &q_ref) <= HEADING_TOL,
                "{start:?}, t = {t_at}: {q:?} vs {q_ref:?}"
            );
        }
    }
    assert!(compared >= 6, "only {compared} of the 8 starts are off ℰ");
    eprintln!(
        "run_point vs transcription, {compared} starts: positions {dq:e} m, headings {dth:e} rad"
    );
}

// ---------------------------------------------------------------------------------------------
// An independent classical RK4 step, to replay the simulator's continuous trajectory.

/// One classical RK4 step of q̇ = G(q)u(t, q) of length `h` from (t, q) in the current mode of
/// `seq`, its phase taken at `phase_time`; θ wrapped as the simulator records it.
fn rk4_step(
    seq: &Sequencer<'static, f64>,
    phase_time: f64,
    t: f64,
    q: &Pose<f64>,
    h: f64,
) -> Pose<f64> {
    let f = |t: f64, p: &Pose<f64>| p.rate(seq.command_at(phase_time, t, p).command);
    let at = |k: &Pose<f64>, c: f64| Pose::new(q.x + c * k.x, q.y + c * k.y, q.theta + c * k.theta);
    let k1 = f(t, q);
    let k2 = f(t + h / 2.0, &at(&k1, h / 2.0));
    let k3 = f(t + h / 2.0, &at(&k2, h / 2.0));
    let k4 = f(t + h, &at(&k3, h));
    let sum = |a: f64, b: f64, c: f64, d: f64| h / 6.0 * (a + 2.0 * b + 2.0 * c + d);
    Pose::new(
        q.x + sum(k1.x, k2.x, k3.x, k4.x),
        q.y + sum(k1.y, k2.y, k3.y, k4.y),
        wrap_angle(q.theta + sum(k1.theta, k2.theta, k3.theta, k4.theta)),
    )
}

/// The step the simulator takes from `t`: `h`, cut at the end of the run and at the next clock
/// breakpoint (src/tools/sim.rs, `continuous`).
fn planned_step(seq: &Sequencer<'static, f64>, t: f64, h: f64, duration: f64) -> f64 {
    let step = h.min(duration - t);
    let t_next = if step < h { duration } else { t + step };
    match seq.next_breakpoint(t).filter(|&b| b < t_next) {
        Some(b) => b - t,
        None => step,
    }
}

// ---------------------------------------------------------------------------------------------
// §1 Continuous mode against the reference.

/// Reference tolerance rtol = atol of DOP853. Its own error, bounded by comparing with a run at
/// 10× the tolerance in the test, is ≤ 1.2e-12 s on the switch times (measured).
const REF_TOL: f64 = 1e-13;
/// The fixed times at which the poses are compared [s]: one in each leg and one in the terminal
/// approach (the run arrives at ≈ 34 s).
const FIXED_TIMES: [f64; 5] = [5.0, 10.0, 15.0, 20.0, 25.0];
/// |Δt| of the switches, RK4 at h = 1 ms vs the reference. Measured: 6.9e-12 s on the corridor,
/// 1.8e-11 s on the stop-and-go run, where the stop at p_3 is reached at v ≈ 8 mm/s and a
/// position error δs becomes δs/v in time. The RK4 global error O(h⁴) (the convergence test gives
/// its constant); 10× margin.
const SWITCH_TIME_TOL: f64 = 2e-10;
/// Position at the switches and at the fixed times, RK4 vs reference. Measured ≤ 7.0e-12 m at the
/// switches and ≤ 1.9e-11 m at the fixed times (corridor, t = 20 s, in the terminal approach); 10×.
const POSITION_TOL: f64 = 2e-10;
/// Heading at the switches and at the fixed times. Measured ≤ 1.4e-9 rad, at the switches where
/// b2 ~ 1/ρ is large near p_I (ρ ≈ ε_I) and so are the RK4 error constants (it falls 16× at
/// h = 0.5 ms: truncation, not a defect); ≤ 2.0e-10 rad at the fixed times; 10× margin.
const HEADING_TOL: f64 = 1.5e-8;
/// The start of the alignment (distance to p_n = 1.5e-8 m). Its time is set by positions known to
/// ~1e-14 m absolute while the distance falls at γρ ≈ 3e-8 m/s: δt ≈ 1e-14/3e-8 ≈ 3e-7 s. Measured:
/// RK4 vs reference ≤ 1.8e-7 s, the reference at 1e-12 vs 1e-13 ≤ 8.7e-8 s; 1e-5 s bounds it.
const ALIGN_TIME_TOL: f64 = 1e-5;

/// Compares the continuous run of `scenario` at h = 1 ms with the reference: the events in order,
/// the switch times and poses, the start of the alignment, the poses at `fixed_times`, and the
/// arrival at the goal; and checks the reference against itself at 10× its tolerance.
fn check_against_reference(scenario: &Scenario, fixed_times: &[f64]) {
    let name = scenario.name;
    let reference_at = |tol| {
        reference(
            (scenario.sequencer)(),
            scenario.start,
            CORRIDOR_DURATION,
            fixed_times,
            tol,
        )
    };
    let (exact, coarse) = (reference_at(REF_TOL), reference_at(10.0 * REF_TOL));
    let expected = scenario.expected_events();
    let n = scenario.switches;

    // The reference itself: the expected events, self-consistent across a tenfold change of
    // tolerance, ending at the goal.
    let kinds: Vec<Event> = exact.events.iter().map(|e| e.1).collect();
    assert_eq!(kinds, expected, "{name}: reference events");
    assert_eq!(exact.at.len(), fixed_times.len());
    for (e, c) in exact.events.iter().zip(&coarse.events).take(n) {
        assert!(
            (e.0 - c.0).abs() < SWITCH_TIME_TOL / 10.0,
            "{name}: reference switch at {} vs {} (tol ×10)",
            e.0,
            c.0
        );
    }
    assert!(at_goal(&exact.events[n + 1].2, &scenario.goal));

    let out = scenario.run(&Settings::continuous(H).for_duration(CORRIDOR_DURATION));
    let rk4 = events_of(&out);
    let kinds: Vec<Event> = rk4.iter().map(|e| e.1).collect();
    assert_eq!(kinds, expected, "{name}: RK4 events");
    assert!(
        at_goal(&out.final_pose(), &scenario.goal),
        "{name}: RK4 ends at p_n: {:?}",
        out.final_pose()
    );
    for (s, r) in out.switches.iter().zip(&exact.events) {
        let what = format!("{name}: switch to {} at {} vs {}", s.to_index, s.t, r.0);
        assert!((s.t - r.0).abs() <= SWITCH_TIME_TOL, "{what}");
        assert!(
            position_gap(&s.pose, &r.2) <= POSITION_TOL,
            "{what}: {:?} vs {:?}",
            s.pose,
            r.2
        );
        assert!(
            heading_gap(&s.pose, &r.2) <= HEADING_TOL,
            "{what}: {:?} vs {:?}",
            s.pose,
            r.2
        );
    }
    let (t_align, t_align_ref) = (rk4[n].0, exact.events[n].0);
    assert!(
        (t_align - t_align_ref).abs() <= ALIGN_TIME_TOL,
        "{name}: alignment {t_align} vs {t_align_ref}"
    );
    for &(t, q_ref) in &exact.at {
        let q = scenario
            .run(&Settings::continuous(H).for_duration(t))
            .final_pose();
        assert!(
            position_gap(&q, &q_ref) <= POSITION_TOL,
            "{name}, t = {t}: {q:?} vs {q_ref:?}"
        );
        assert!(
            heading_gap(&q, &q_ref) <= HEADING_TOL,
            "{name}, t = {t}: {q:?} vs {q_ref:?}"
        );
    }
}

/// Checks proofs/simulator.md §1: on the corridor, RK4 at h = 1 ms with located events agrees
/// with DOP853 (rtol = atol = 1e-13) on the switched system: switch times, poses at the switches
/// and at fixed times, the start of the alignment, and both arrive.
#[test]
fn continuous_matches_adaptive_reference_on_the_corridor() {
    check_against_reference(&SCENARIOS[0], &FIXED_TIMES);
}

/// One time in each clock phase of the stop-and-go run [s]: stand-still, cubic, overrun,
/// feedback, cubic to the stop, stand-still at the stop, terminal law.
const STOP_AND_GO_TIMES: [f64; 7] = [0.25, 2.0, 4.55, 5.0, 8.0, 11.5, 15.0];

/// Checks proofs/simulator.md §1: across every clock breakpoint (end of a stand-still, τ_f,
/// τ_f + ℑ) and a pending event at t = 0, RK4 at h = 1 ms agrees with the DOP853 reference as on
/// the corridor; the run visits every phase but `Align` (it reaches the arrival distance within
/// the heading tolerance).
#[test]
fn continuous_matches_adaptive_reference_across_clock_phases() {
    let scenario = &SCENARIOS[1];
    let out = scenario.run(&Settings::continuous(H).for_duration(CORRIDOR_DURATION));
    let visited = |p: Phase| out.samples.iter().any(|s| s.phase == p);
    // Not `Align`: the cart reaches the arrival distance within the heading tolerance (the final
    // approach of §2, the compensated summation of §1), and it arrives at once.
    for phase in [
        Phase::StandStill,
        Phase::Transit,
        Phase::Overrun,
        Phase::Feedback,
        Phase::Terminal,
        Phase::Arrived,
    ] {
        assert!(visited(phase), "the stop-and-go run visits {phase:?}");
    }
    assert_eq!(
        out.switches[0].t, 0.0,
        "the start lies within ε_1: switched at t = 0 (exact)"
    );
    check_against_reference(scenario, &STOP_AND_GO_TIMES);
}

/// The smooth stretch of the convergence test: the Start phase before the first switch (≈ 3.45 s).
const SMOOTH_END: f64 = 2.0;
/// The steps of the convergence test [s]: coarse enough that the RK4 error (≈ 9e-13 at the
/// finest, 1.4e-11 at 2.5 ms) stays above the reference's (≤ 1e-13).
const HALVINGS: [f64; 4] = [0.01, 0.005, 0.0025, 0.00125];
/// Error ratio per halving for order 4 is 16; measured 16.25, 16.09, 16.06 at t = 2 s for
/// h = 10 → 5 → 2.5 → 1.25 ms (10 ms is the coarsest step the corridor accepts). The band allows
/// order 3.8–4.2.
const RATIO_BAND: (f64, f64) = (13.9, 18.4);
/// Over two halvings (h = 10 ms → 2.5 ms) each switch-time error falls by 256 at order 4;
/// measured 178–270 (the third switch's error has a cancelling component); at least 2^3.5.
const TWO_HALVINGS_MIN: f64 = 90.0;

/// Checks proofs/simulator.md §1: the continuous mode converges at order 4: halving the step cuts
/// the pose error against the reference ≈ 16× on a smooth stretch, and the switch times converge
/// at the same order.
#[test]
fn halving_the_step_cuts_the_error_sixteenfold() {
    let exact = reference(
        corridor(),
        CORRIDOR_START,
        CORRIDOR_DURATION - 20.0,
        &[SMOOTH_END],
        REF_TOL,
    );
    let q_ref = exact.at[0].1;
    let errors: Vec<f64> = HALVINGS
        .iter()
        .map(|&h| {
            let q = run_corridor(&Settings::continuous(h).for_duration(SMOOTH_END)).final_pose();
            position_gap(&q, &q_ref).max(heading_gap(&q, &q_ref))
        })
        .collect();
    for (pair, h) in errors.windows(2).zip(HALVINGS) {
        let ratio = pair[0] / pair[1];
        assert!(
            (RATIO_BAND.0..=RATIO_BAND.1).contains(&ratio),
            "h = {h} → {}: error {:.3e} → {:.3e}, ratio {ratio:.2}",
            h / 2.0,
            pair[0],
            pair[1]
        );
    }

    let switch_errors = |h: f64| -> Vec<f64> {
        let out = run_corridor(&Settings::continuous(h).for_duration(CORRIDOR_DURATION - 20.0));
        assert_eq!(
            out.switches.len(),
            5,
            "h = {h}: all five switches before 20 s"
        );
        out.switches
            .iter()
            .zip(&exact.events)
            .map(|(s, r)| (s.t - r.0).abs())
            .collect()
    };
    let (e10, e5, e2) = (
        switch_errors(0.01),
        switch_errors(0.005),
        switch_errors(0.0025),
    );
    let first = (e10[0] / e5[0], e5[0] / e2[0]);
    assert!(
        (RATIO_BAND.0..=RATIO_BAND.1).contains(&first.0),
        "first switch: ratio {:.2}",
        first.0
    );
    assert!(
        (RATIO_BAND.0..=RATIO_BAND.1).contains(&first.1),
        "first switch: ratio {:.2}",
        first.1
    );
    for (k, (a, b)) in e10.iter().zip(&e2).enumerate() {
        assert!(
            a / b >= TWO_HALVINGS_MIN,
            "switch {}: error {a:.3e} at 10 ms, {b:.3e} at 2.5 ms",
            k + 2
        );
    }
}

/// Replays each recorded step of the outcome `out` of `scenario` with [`rk4_step`], firing a
/// fresh sequencer at each recorded event ([`fired_events`]); returns the worst position and
/// heading gap.
fn replay_rk4(scenario: &Scenario, out: &Outcome) -> (f64, f64) {
    let mut seq = (scenario.sequencer)();
    let mut events = fired_events((scenario.sequencer)(), out)
        .into_iter()
        .peekable();
    let (mut worst_x, mut worst_th) = (0.0_f64, 0.0_f64);
    for pair in out.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        while let Some((_, expected)) = events.next_if(|e| e.0 <= a.t) {
            assert_eq!(seq.fire(a.t, &a.pose), expected);
        }
        if a.phase == Phase::Arrived {
            break;
        }
        let q = rk4_step(&seq, 0.5 * (a.t + b.t), a.t, &a.pose, b.t - a.t);
        worst_x = worst_x.max(position_gap(&q, &b.pose));
        worst_th = worst_th.max(heading_gap(&q, &b.pose));
    }
    (worst_x, worst_th)
}

/// A step replayed from its recorded end points: the recorded step length t_{k+1} − t_k differs
/// from the one integrated by the rounding of t (≤ 4 ulp of 40 s ≈ 3e-14 s), times |q̇| ≤ 4 m/s or
/// rad/s; measured ≤ 1.6e-15 over the four runs (≈ 80 000 steps).
const REPLAY_TOL: f64 = 1e-13;

/// Checks proofs/simulator.md §1: every recorded continuous step is one classical RK4 step of the
/// switched system in its current mode (an independent RK4, the modes replayed through
/// `Sequencer::fire`).
#[test]
fn every_continuous_step_is_one_classical_rk4_step() {
    for scenario in &SCENARIOS {
        for h in [H, 0.01] {
            let (x, th) = replay_rk4(
                scenario,
                &scenario.run(&Settings::continuous(h).for_duration(CORRIDOR_DURATION)),
            );
            let name = scenario.name;
            assert!(
                x <= REPLAY_TOL && th <= REPLAY_TOL,
                "{name}, h = {h}: replay gap {x:.1e} m, {th:.1e} rad"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// §2 Event location.

/// The requirement on a located event time [s]. Measured: ≤ 7.4e-13 s (22 events, both
/// scenarios at h = 1 ms and 10 ms), the locator's own `EVENT_TIME_TOL` = 1e-12 s.
/// Where the guard moves slowly (the arrival distance, at |ġ| ≈ γρ ≈ 3e-8 m/s) the test allows
/// the time in which it moves by an ulp of the position as well (the compensated summation's
/// carry, which the independent replay does not have): measured 2.3e-9 s at h = 10 ms.
const EVENT_TIME_REQUIRED: f64 = 1e-9;
/// The guard at a located event: in [−|ġ|·EVENT_TIME_TOL, 0] (the locator keeps the side where
/// g ≤ 0), with |ġ| = |b1 v| ≤ 1.9|v|, |v| or |ω|, below 1 on these runs, plus the rounding of |a|
/// (~1e-16). Measured ≥ −1.7e-13 (22 events).
const GUARD_TOL: f64 = 1e-11;

/// Checks proofs/simulator.md §1: a continuous run's record ends at the duration exactly: one
/// that has not arrived takes a last, shorter step to t = duration (1.0005 s at h = 1 ms, where
/// t + (duration − t) need not round to the duration); one that arrives earlier gets one closing
/// sample at t = duration with the arrival's pose and command (the Fig. 4 run from (1, 0, π/2)
/// arrives near 13 s of 30).
#[test]
fn continuous_record_ends_at_the_duration() {
    let out = run_corridor(&Settings::continuous(H).for_duration(1.0005));
    assert!(out.arrival_time.is_none());
    let last = out.samples.last().expect("samples");
    assert_eq!(last.t, 1.0005);
    let before = &out.samples[out.samples.len() - 2];
    assert!(
        before.t < 1.0005 && 1.0005 - before.t <= H,
        "the last step is from {}",
        before.t
    );

    let law = fig4_law();
    let out = run_point(
        law,
        Pose::new(1.0, 0.0, FRAC_PI_2),
        &Settings::continuous(H).for_duration(30.0),
    )
    .expect("valid settings");
    let arrival = out.arrival_time.expect("arrives");
    assert!(arrival < 30.0);
    let n = out.samples.len();
    let (closing, arrived) = (&out.samples[n - 1], &out.samples[n - 2]);
    assert_eq!(arrived.t, arrival);
    assert_eq!(closing.t, 30.0);
    assert_eq!(
        (closing.pose, closing.command, closing.phase),
        (arrived.pose, arrived.command, arrived.phase)
    );
}

/// Checks proofs/simulator.md §2: at every located event (switches, alignment, arrival) the
/// guard is ≤ 0 and ~0 at the recorded pose, and the located time is within 1 ns of the crossing
/// found by an independent bisection on the length of the same RK4 step.
#[test]
fn events_are_located_to_a_nanosecond() {
    for (scenario, h) in SCENARIOS.iter().flat_map(|s| [(s, H), (s, 0.01)]) {
        let out = scenario.run(&Settings::continuous(h).for_duration(CORRIDOR_DURATION));
        let events = fired_events((scenario.sequencer)(), &out);
        let kinds: Vec<Event> = events.iter().map(|e| e.1).filter(listed).collect();
        assert_eq!(
            kinds,
            scenario.expected_events(),
            "{}, h = {h}",
            scenario.name
        );
        let listed_times: Vec<f64> = events
            .iter()
            .filter(|e| listed(&e.1))
            .map(|e| e.0)
            .collect();
        let recorded: Vec<f64> = events_of(&out).iter().map(|e| e.0).collect();
        assert_eq!(listed_times, recorded, "{}, h = {h}", scenario.name);
        let mut seq = (scenario.sequencer)();
        let name = scenario.name;
        let mut previous = None;
        for &(t_event, expected) in &events {
            if t_event == 0.0 || previous == Some(t_event) {
                // Pending at the start (exact: recorded at t = 0), or after the event before it
                // at the same sample (the arrival when the heading is already within its
                // tolerance at the arrival distance): taken at once.
                let at = out
                    .samples
                    .iter()
                    .find(|s| s.t == t_event)
                    .expect("a sample");
                assert!(
                    seq.guard(t_event, &at.pose).is_some_and(|g| g <= 0.0),
                    "{name}: pending at t = {t_event}"
                );
                assert_eq!(seq.fire(t_event, &at.pose), expected);
                continue;
            }
            previous = Some(t_event);
            // The step that contains the event starts at the last sample before it.
            let k = out
                .samples
                .iter()
                .rposition(|s| s.t < t_event)
                .expect("a sample before the event");
            let start = out.samples[k];
            let at_event = out.samples[k + 1];
            assert_eq!(
                at_event.t, t_event,
                "the event is recorded as a sample (exact: same value)"
            );
            let g = seq
                .guard(t_event, &at_event.pose)
                .expect("a guard before arrival");
            assert!(
                (-GUARD_TOL..=0.0).contains(&g),
                "{name}, h = {h}, {expected:?} at {t_event}: guard {g:e}"
            );

            let step = planned_step(&seq, start.t, h, CORRIDOR_DURATION);
            let phase_time = start.t + step / 2.0;
            let guard_after = |s: f64| {
                seq.guard(
                    start.t + s,
                    &rk4_step(&seq, phase_time, start.t, &start.pose, s),
                )
                .expect("a guard")
            };
            assert!(
                guard_after(0.0) > 0.0 && guard_after(step) <= 0.0,
                "{name}: the step brackets the event"
            );
            let (mut lo, mut hi) = (0.0, step);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if guard_after(mid) > 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            // The run adds its steps by compensated summation (proofs/simulator.md §1): its pose
            // differs from `rk4_step`'s by the carried remainder, at most an ulp of the position,
            // and a guard moving at |ġ| then crosses up to ulp/|ġ| apart.
            let d = 1e-3 * hi.min(step - hi);
            let slope = ((guard_after(hi - d) - guard_after(hi + d)) / (2.0 * d)).abs();
            let ulp = f64::EPSILON * start.pose.x.abs().max(start.pose.y.abs());
            let gap = (start.t + hi - t_event).abs();
            assert!(
                gap <= EVENT_TIME_REQUIRED + ulp / slope,
                "{name}, h = {h}, {expected:?}: located {t_event}, bisection {}",
                start.t + hi
            );
            assert_eq!(seq.fire(t_event, &at_event.pose), expected);
        }
    }
}

/// Checks proofs/simulator.md §2: up to the coarsest step the continuous mode accepts
/// (step·|v| ≤ ε/2: 0.01 s on the corridor) every switch happens within one step of the fine run's
/// time, and a coarser step is rejected naming the waypoint it cannot resolve. At h = 0.04 s RK4
/// stages land inside the 1 cm neighbourhood of p_4, where the field turns at up to π|v|/ε =
/// 157 rad/s, and the cart left p_4 heading 2.8 rad off: that run was meaningless, not only late.
/// The reported limit is ε_i/(2·max(|v_{i−1}|, |v_i|)), checked where that factor is not 1.
#[test]
fn no_switch_is_missed_at_coarse_steps() {
    let fine = run_corridor(&Settings::continuous(0.001).for_duration(CORRIDOR_DURATION));
    for h in [0.005, 0.01] {
        let out = run_corridor(&Settings::continuous(h).for_duration(CORRIDOR_DURATION));
        assert_eq!(out.switches.len(), fine.switches.len());
        for (c, f) in out.switches.iter().zip(&fine.switches) {
            assert!(
                (c.t - f.t).abs() <= h,
                "h = {h}: switch to {} at {} instead of {}",
                c.to_index,
                c.t,
                f.t
            );
        }
    }
    for h in [0.0101, 0.04, 0.1] {
        let err = run_path(
            corridor(),
            CORRIDOR_START,
            &Settings::continuous(h).for_duration(CORRIDOR_DURATION),
        );
        assert!(
            matches!(err, Err(SimError::StepTooCoarse { index: 2, .. })),
            "h = {h}: {err:?}"
        );
    }
    // The limit is ε_i/(2·max(|v_{i−1}|, |v_i|)): 0.05/(2·1) on the line of `line_beside`.
    let path = line_beside();
    let run_line = |h: f64| {
        let seq = Sequencer::new(path, Config::default()).expect("valid configuration");
        run_path(
            seq,
            Pose::new(0.5, 0.0, -2.0),
            &Settings::continuous(h).for_duration(1.0),
        )
    };
    assert!(run_line(0.025).is_ok());
    assert_eq!(
        run_line(0.03).err(),
        Some(SimError::StepTooCoarse {
            index: 2,
            step: 0.03,
            limit: 0.025
        })
    );
}

/// The line p_1 = (0, 0, 0) (ε_1 = 1 m) → p_2 = (2, 0, 0) (ε_2 = 5 cm) → p_3 = (4, 0, 0) at 1 m/s,
/// with γ = 1, k = 0.05.
fn line_beside() -> Path<'static, f64> {
    const LINE: [Waypoint<f64>; 2] = [
        waypoint(0.0, 0.0, 0.0, 1.0, 1.0),
        waypoint(2.0, 0.0, 0.0, 1.0, 0.05),
    ];
    let gains = Gains::new(1.0, 0.05).expect("valid gains");
    Path::new(&LINE, Pose::new(4.0, 0.0, 0.0), gains).expect("a valid line")
}

/// Checks proofs/simulator.md §2: the crossing rule is an event of the continuous mode too. On a
/// line p_1 = (0, 0, 0) (ε_1 = 1 m, so the cart starting 0.5 m ahead switches at once) → p_2 =
/// (2, 0, 0) (ε_2 = 5 cm) → p_3 = (4, 0, 0) at 1 m/s, with k = 0.05 and the cart heading −2 rad,
/// α decays too slowly to bring the cart into p_2's neighbourhood: it passes p_2's y axis 0.37 m
/// beside it during the overrun (the printed rules, `Config::paper`: the default rules reach the
/// axis later, in the feedback phase), where v is the held v_2 and the field is continuous across the
/// axis. The switch to p_3 is located there: x_e about p_2 within 1e-9 m of 0 (the event tolerance
/// 1e-12 s at 1 m/s, with rounding), |a| > ε_2, on the fine run and at a 4× coarser step; the
/// cart then arrives at p_3. On a terminal leg the rule does not apply: a cart that passes the
/// goal's y axis beside it goes on and arrives.
#[test]
fn crossing_rule_fires_in_continuous_mode() {
    let path = line_beside();
    let p_2 = path.pose(2).expect("p_2");
    for h in [1e-3, 4e-3] {
        let seq = Sequencer::new(path, Config::paper()).expect("valid configuration");
        let out = run_path(
            seq,
            Pose::new(0.5, 0.0, -2.0),
            &Settings::continuous(h).for_duration(600.0),
        )
        .expect("valid");
        let goal = path.goal();
        assert!(out.arrival_time.is_some(), "h = {h}: no arrival");
        assert!(
            at_goal(&out.final_pose(), &goal),
            "h = {h}: arrived at {:?}",
            out.final_pose()
        );
        let to_2 = out
            .switches
            .iter()
            .find(|s| s.to_index == 2)
            .expect("switch to p_2");
        assert_eq!(to_2.t, 0.0, "the start is inside ε_1");
        let to_3 = out
            .switches
            .iter()
            .find(|s| s.to_index == 3)
            .expect("switch to p_3");
        let e = sordalen::error_frame(&to_3.pose, &p_2);
        let a = sordalen::circle::eval(&e).a;
        assert!(
            e.x_e.abs() <= 1e-9,
            "h = {h}: x_e = {:e} at the switch",
            e.x_e
        );
        assert!(
            a.abs() > 0.3,
            "h = {h}: a = {a} at the switch: reached, not crossed"
        );
        let before = out
            .samples
            .iter()
            .rev()
            .find(|s| s.t < to_3.t)
            .expect("a sample before the switch");
        assert_eq!(
            before.phase,
            Phase::Overrun,
            "h = {h}: switch at t = {}",
            to_3.t
        );
    }

    // On the terminal leg the rule does not apply: with p_2 = (2, 0, 0) the goal and k = 0.1 the
    // cart crosses p_2's y axis 0.27 m beside it at t ≈ 4.6 s under the printed terminal law,
    // goes on, and arrives at p_2.
    let waypoints = [waypoint(0.0, 0.0, 0.0, 1.0, 1.0)];
    let gains = Gains::new(1.0, 0.1).expect("valid gains");
    let goal = Pose::new(2.0, 0.0, 0.0);
    let path = Path::new(&waypoints, goal, gains).expect("a valid line");
    let seq = Sequencer::new(path, Config::paper()).expect("valid configuration");
    let out = run_path(
        seq,
        Pose::new(0.5, 0.0, -2.0),
        &Settings::continuous(H).for_duration(300.0),
    )
    .expect("valid");
    let beside = out.samples.windows(2).any(|w| {
        let (e0, e1) = (
            error_frame(&w[0].pose, &goal),
            error_frame(&w[1].pose, &goal),
        );
        (e0.x_e < 0.0) != (e1.x_e < 0.0) && e1.y_e.abs() > 0.1
    });
    assert!(beside, "the cart no longer passes p_2 beside it");
    assert!(out.arrival_time.is_some(), "no arrival");
    assert!(
        at_goal(&out.final_pose(), &goal),
        "arrived at {:?}",
        out.final_pose()
    );
}

// ---------------------------------------------------------------------------------------------
// §3 Sampled mode.

/// Verifies the sampled outcome `out` of `corridor()`: each pose is the previous one advanced
/// exactly under the held command, and a fresh sequencer stepped over the recorded (t, q) returns
/// the recorded commands, indices, phases and switches.
fn check_sampled_replay(out: &Outcome) -> Result<(), TestCaseError> {
    for pair in out.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        // Exact by construction: the simulator makes this very call with these very arguments.
        prop_assert_eq!(
            b.pose,
            a.pose.advance(a.command, b.t - a.t),
            "at t = {}",
            a.t
        );
    }
    let mut seq = corridor();
    let mut switches = out.switches.iter();
    for s in &out.samples {
        let step = seq.step(s.t, &s.pose);
        prop_assert_eq!(step.command, s.command, "at t = {}", s.t);
        prop_assert_eq!(
            (step.index, step.phase),
            (s.index, s.phase),
            "at t = {}",
            s.t
        );
        if step.switch.is_some() {
            let record = switches.next().expect("every switch is recorded");
            prop_assert_eq!(
                (record.t, record.to_index, record.pose),
                (s.t, s.index, s.pose)
            );
        }
    }
    prop_assert!(
        switches.next().is_none(),
        "no switch recorded that the replay did not take"
    );
    Ok(())
}

/// Sampling periods of the property [s]: from 1 kHz to 10 Hz.
const PERIOD: core::ops::RangeInclusive<f64> = 1e-3..=0.1;

/// Checks proofs/simulator.md §3: without noise, each sample's pose is the previous one advanced
/// exactly (bit for bit) under the held command, and each command is `Sequencer::step` of a fresh
/// sequencer replayed over the same samples; on the corridor and from random starts and periods.
#[test]
fn sampled_mode_is_exact_between_samples() {
    let out = run_corridor(&Settings::sampled(H).for_duration(CORRIDOR_DURATION));
    assert!(out.arrival_time.is_some(), "the sampled corridor arrives");
    check_sampled_replay(&out).expect("corridor replay");
    proptest!(|(start in pose_in_box(), period in PERIOD)| {
        let out = run_path(corridor(), start, &Settings::sampled(period).for_duration(5.0)).expect("valid settings");
        check_sampled_replay(&out)?;
        let law = fig4_law();
        let out = run_point(law, start, &Settings::sampled(period).for_duration(5.0)).expect("valid settings");
        for pair in out.samples.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            prop_assert_eq!(b.pose, a.pose.advance(a.command, b.t - a.t));
            if a.phase == Phase::Start {
                prop_assert_eq!(a.command, law.command(&a.pose));
            }
        }
    });
}

// ---------------------------------------------------------------------------------------------
// §4 Noise.

fn noisy(seed: u64, position: f64, heading: f64) -> Settings {
    Settings::sampled(H).for_duration(20.0).with_noise(Noise {
        seed,
        position,
        heading,
    })
}

/// Checks proofs/simulator.md §4: the same seed gives the same outcome, different seeds give
/// different outcomes, zero deviations give the outcome without noise, and the noise enters only
/// the measurement (the true pose still advances exactly under the held command).
#[test]
fn noise_is_seeded_and_reproducible() {
    // Equality of whole outcomes is exact by construction: the same computation, repeated.
    let a = run_corridor(&noisy(7, 1e-3, 1e-3));
    assert_eq!(
        a,
        run_corridor(&noisy(7, 1e-3, 1e-3)),
        "same seed, same outcome"
    );
    let b = run_corridor(&noisy(8, 1e-3, 1e-3));
    assert_ne!(a.samples, b.samples, "another seed, another outcome");
    let quiet = run_corridor(&Settings::sampled(H).for_duration(20.0));
    for seed in [0, 7, u64::MAX] {
        assert_eq!(
            run_corridor(&noisy(seed, 0.0, 0.0)),
            quiet,
            "σ = 0 is no noise (seed {seed})"
        );
    }
    assert_ne!(a.samples, quiet.samples);
    for pair in a.samples.windows(2) {
        assert_eq!(
            pair[1].pose,
            pair[0].pose.advance(pair[0].command, pair[1].t - pair[0].t)
        );
    }
}

/// Standard deviations of the statistics test: 1 mm and 1 mrad.
const SIGMA: (f64, f64) = (1e-3, 1e-3);
/// The statistical tolerance in standard errors: 5 (a two-sided miss has probability 6e-7 per
/// statistic for a correct generator; the seed is fixed, so the test is deterministic).
const STANDARD_ERRORS: f64 = 5.0;

/// Checks proofs/simulator.md §4: the noise the controller measured — recovered by regenerating
/// the documented stream (ChaCha8 from the seed, N(0, σ) for x, y, θ at each sample) and confirmed
/// draw for draw by replaying the commands — has mean 0, the set deviations and uncorrelated
/// components, within 5 standard errors over 20 001 samples.
#[test]
fn noise_has_zero_mean_and_the_set_deviation() {
    let seed = 2024;
    let out = run_corridor(&noisy(seed, SIGMA.0, SIGMA.1));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (position, heading) = (
        Normal::new(0.0, SIGMA.0).expect("σ > 0"),
        Normal::new(0.0, SIGMA.1).expect("σ > 0"),
    );
    let mut seq = corridor();
    let mut draws: Vec<[f64; 3]> = Vec::with_capacity(out.samples.len());
    for s in &out.samples {
        let d = [
            position.sample(&mut rng),
            position.sample(&mut rng),
            heading.sample(&mut rng),
        ];
        let measured = Pose::new(
            s.pose.x + d[0],
            s.pose.y + d[1],
            wrap_angle(s.pose.theta + d[2]),
        );
        // Exact: the same sequencer computation on the same measured pose.
        assert_eq!(
            seq.step(s.t, &measured).command,
            s.command,
            "the regenerated draw at t = {}",
            s.t
        );
        draws.push(d);
    }
    let n = draws.len() as f64;
    let mean = |c: usize| draws.iter().map(|d| d[c]).sum::<f64>() / n;
    let cov = |c: usize, e: usize| {
        let (mc, me) = (mean(c), mean(e));
        draws.iter().map(|d| (d[c] - mc) * (d[e] - me)).sum::<f64>() / (n - 1.0)
    };
    for (c, sigma) in [(0, SIGMA.0), (1, SIGMA.0), (2, SIGMA.1)] {
        // mean: standard error σ/√N; sample deviation: relative standard error 1/√(2N).
        assert!(
            mean(c).abs() <= STANDARD_ERRORS * sigma / n.sqrt(),
            "component {c}: mean {:e}",
            mean(c)
        );
        let ratio = cov(c, c).sqrt() / sigma;
        assert!(
            (ratio - 1.0).abs() <= STANDARD_ERRORS / (2.0 * n).sqrt(),
            "component {c}: s/σ = {ratio}"
        );
    }
    for (c, e) in [(0, 1), (0, 2), (1, 2)] {
        let r = cov(c, e) / (cov(c, c) * cov(e, e)).sqrt();
        assert!(
            r.abs() <= STANDARD_ERRORS / n.sqrt(),
            "components {c}, {e}: correlation {r}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// §5 Settings.

/// Checks proofs/simulator.md §5: every out-of-range setting is rejected with its `SimError`:
/// non-finite or non-positive duration, step or period, negative or non-finite noise deviations,
/// and noise in continuous mode.
#[test]
fn settings_are_validated() {
    let run = |s: Settings| run_path(corridor(), CORRIDOR_START, &s);
    let bad = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        -1.0,
        -f64::MIN_POSITIVE,
    ];
    let out_of_range = |e: Result<Outcome, SimError>, fields: &[&str], value: f64| match e {
        Err(SimError::OutOfRange {
            field, value: v, ..
        }) => {
            assert!(
                fields.contains(&field),
                "field {field}, expected one of {fields:?}"
            );
            assert!(
                v == value || (v.is_nan() && value.is_nan()),
                "value {v} for {value}"
            );
        }
        other => panic!("{fields:?} = {value}: {other:?}"),
    };
    for &v in &bad {
        out_of_range(
            run(Settings::continuous(H).for_duration(v)),
            &["duration"],
            v,
        );
        out_of_range(run(Settings::sampled(H).for_duration(v)), &["duration"], v);
        out_of_range(run(Settings::continuous(v).for_duration(1.0)), &["step"], v);
        out_of_range(run(Settings::sampled(v).for_duration(1.0)), &["period"], v);
    }
    for v in [f64::NAN, f64::INFINITY, -1e-300, -1.0] {
        let position = Noise {
            seed: 1,
            position: v,
            heading: 0.0,
        };
        out_of_range(
            run(Settings::sampled(H).for_duration(1.0).with_noise(position)),
            &["noise.position"],
            v,
        );
        let heading = Noise {
            seed: 1,
            position: 0.0,
            heading: v,
        };
        out_of_range(
            run(Settings::sampled(H).for_duration(1.0).with_noise(heading)),
            &["noise.heading"],
            v,
        );
    }
    let noise = Noise {
        seed: 1,
        position: 0.0,
        heading: 0.0,
    };
    let settings = Settings::continuous(H).for_duration(1.0).with_noise(noise);
    assert_eq!(run(settings), Err(SimError::NoiseNeedsSampled));
    let law = fig4_law();
    assert_eq!(
        run_point(law, CORRIDOR_START, &settings),
        Err(SimError::NoiseNeedsSampled)
    );
    // The boundary values are accepted: σ = 0, and the smallest positive duration and step.
    assert!(run(Settings::sampled(H).for_duration(1.0).with_noise(noise)).is_ok());
    assert!(run(Settings::continuous(f64::MIN_POSITIVE).for_duration(f64::MIN_POSITIVE)).is_ok());

    // duration/step above MAX_STEPS is rejected before anything runs, with the quotient (exact
    // here: h = 2⁻¹⁰), and +∞ when the quotient overflows; exactly MAX_STEPS is accepted (a
    // continuous run that starts on the reference arrives at t = 0 and stops, so none of the steps
    // is taken; a sampled run would record all 5e7 samples).
    let h = 2.0_f64.powi(-10);
    let too_many = (MAX_STEPS + 1.0) * h;
    assert_eq!(
        run(Settings::continuous(h).for_duration(too_many)),
        Err(SimError::TooManySteps {
            steps: MAX_STEPS + 1.0
        })
    );
    assert_eq!(
        run(Settings::sampled(h).for_duration(too_many)),
        Err(SimError::TooManySteps {
            steps: MAX_STEPS + 1.0
        })
    );
    assert_eq!(
        run(Settings::continuous(1e-300).for_duration(1e300)),
        Err(SimError::TooManySteps {
            steps: f64::INFINITY
        })
    );
    let at_reference = Pose::new(0.0, 0.0, 0.0);
    let out = run_point(
        law,
        at_reference,
        &Settings::continuous(h).for_duration(MAX_STEPS * h),
    );
    assert_eq!(out.map(|o| o.arrival_time), Ok(Some(0.0)));
}

// ---------------------------------------------------------------------------------------------
// §6 Continuous and sampled agree at fine rates.

/// Switch times of the two modes at h = 1 ms: the sampled switch is taken at the first sample past
/// the crossing (≤ h late), on a trajectory that the zero-order hold moves by O(h); measured
/// 0.85 h at most. Three h.
const SWITCH_GAP_STEPS: f64 = 3.0;
/// Final poses: both within the arrival tolerances (1.5e-8 m and rad) of p_n, so within 3e-8 of
/// each other; the issue asks for 1e-6.
const FINAL_POSE_TOL: f64 = 1e-6;

/// Checks proofs/simulator.md §6: at h = 1 ms the continuous and the sampled corridor both arrive,
/// switch at the same waypoints within a few h of each other, and end within 1e-6 of each other.
#[test]
fn continuous_and_sampled_agree_at_fine_rates() {
    let c = run_corridor(&Settings::continuous(H).for_duration(CORRIDOR_DURATION));
    let s = run_corridor(&Settings::sampled(H).for_duration(CORRIDOR_DURATION));
    assert!(
        c.arrival_time.is_some() && s.arrival_time.is_some(),
        "both arrive"
    );
    let to = |o: &Outcome| o.switches.iter().map(|r| r.to_index).collect::<Vec<_>>();
    assert_eq!(to(&c), vec![2, 3, 4, 5, 6]);
    assert_eq!(to(&s), to(&c));
    for (a, b) in c.switches.iter().zip(&s.switches) {
        assert!(
            (a.t - b.t).abs() <= SWITCH_GAP_STEPS * H,
            "switch to {}: {} vs {}",
            a.to_index,
            a.t,
            b.t
        );
    }
    let (qc, qs) = (c.final_pose(), s.final_pose());
    assert!(
        position_gap(&qc, &qs) <= FINAL_POSE_TOL && heading_gap(&qc, &qs) <= FINAL_POSE_TOL,
        "{qc:?} vs {qs:?}"
    );
    assert!(at_goal(&qc, &CORRIDOR_GOAL) && at_goal(&qs, &CORRIDOR_GOAL));
}

// ---------------------------------------------------------------------------------------------
// §7 The point law of Fig. 4.

/// |α(t) − α(0)e^{−kt}| along the continuous runs of Fig. 4 at h = 1 ms until the alignment.
/// Measured: 1.2e-11 rad at most (16 runs, ≈ 13 500 samples each, worst at the starts beside 𝒟 at
/// t ≈ 0.05 s); it falls 16× at h = 0.5 ms, so it is the RK4 error, not a model error; 8× margin.
const ALPHA_TOL: f64 = 1e-10;

/// Checks proofs/simulator.md §7: every continuous point run of the Fig. 4 set (16 starts on the
/// unit circle, θ_0 = π/2, γ = 1.35, k = 4.60) arrives, and along it α(t) = α(0)e^{−kt} until the
/// alignment; the outcome's `max_abs_v` and `max_abs_omega` are the largest |v| and |ω| of its
/// samples.
#[test]
fn point_runs_of_fig4_arrive_with_alpha_decaying_at_rate_k() {
    let law = fig4_law();
    let k = law.gains().k();
    for start in fig4_starts() {
        let out = sordalen::sim::run(
            law.paper_controller(),
            start,
            &Settings::continuous(H).for_duration(30.0),
        )
        .expect("valid settings");
        assert!(out.arrival_time.is_some(), "{start:?} arrives");
        let largest = |f: &dyn Fn(&Command<f64>) -> f64| {
            out.samples
                .iter()
                .map(|s| f(&s.command))
                .fold(0.0, f64::max)
        };
        assert_eq!(out.max_abs_v(), largest(&|u| u.v.abs()), "{start:?}");
        assert_eq!(
            out.max_abs_omega(),
            largest(&|u| u.omega.abs()),
            "{start:?}"
        );
        assert!(
            at_goal(&out.final_pose(), &Pose::new(0.0, 0.0, 0.0)),
            "{start:?}: {:?}",
            out.final_pose()
        );
        let alpha0 = law.circle_map(&start).alpha;
        let mut decaying = 0;
        for s in out.samples.iter().take_while(|s| s.phase == Phase::Start) {
            let alpha = law.circle_map(&s.pose).alpha;
            let expected = alpha0 * (-k * s.t).exp();
            assert!(
                (alpha - expected).abs() <= ALPHA_TOL,
                "{start:?}, t = {}: α = {alpha:e}, α(0)e^(−kt) = {expected:e}",
                s.t
            );
            decaying += 1;
        }
        assert!(
            decaying > 10_000,
            "{start:?}: the law ran for {decaying} steps before aligning"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// §8 Stability of the continuous mode and limits of the sampled mode (issue 17).

/// The shipped scenario `name` with `from` replaced by `to` (once).
#[cfg(feature = "scenario")]
fn shipped_with(name: &str, edits: &[(&str, &str)]) -> String {
    let mut text = common::fixtures::shipped_text(name);
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
        text = text.replacen(from, to, 1);
    }
    text
}

/// Checks proofs/simulator.md §8: a continuous step beyond the fastest turn of the law
/// (F3 of issue 17: the point scenario at γ = 3000, or k = 2 000 001, at 1 ms) is rejected by
/// `Scenario::from_toml` with the largest admissible step; and the run-time check
/// `Scenario::within_bounds` rejects the blown-up RK4 trajectories themselves (γ = 3000 at 1 ms,
/// k h = 3.2), which the earlier code reported as arrived, while every shipped scenario and the
/// Fig. 4 start at the largest admissible step stay inside the bounds and arrive.
#[cfg(feature = "scenario")]
#[test]
fn a_blow_up_is_rejected() {
    use sordalen::scenario::{MAX_TURN_PER_STEP, Scenario, ScenarioError};
    let c = (1.0 + PI * PI / 4.0).sqrt();
    for edits in [
        [("gamma = 1.35", "gamma = 3000")],
        [("\nk = 4.60\n", "\nk = 2000001\n")],
    ] {
        match Scenario::from_toml(&shipped_with("point", &edits)) {
            Err(ScenarioError::TurnTooFast { step, omega, limit }) => {
                assert_eq!(step, 1e-3);
                assert!(step * omega > MAX_TURN_PER_STEP);
                assert_eq!(limit, MAX_TURN_PER_STEP / omega);
            }
            other => panic!("{edits:?}: {other:?}"),
        }
    }
    // The trajectories themselves, run by the simulator directly.
    let point = Scenario::from_toml(&shipped_with("point", &[])).expect("valid file");
    let start = point.start();
    let fig4 = Gains::new(1.35, 4.60).expect("gains");
    for (gains, h) in [
        (Gains::new(3000.0, 4.60).expect("gains"), 1e-3),
        (fig4, 0.7),
    ] {
        let law = PointLaw::new(gains, point.goal());
        let outcome =
            run_point(law, start, &Settings::continuous(h).for_duration(30.0)).expect("runs");
        match point.within_bounds(&outcome) {
            Err(ScenarioError::LeftBounds { t, .. }) => assert!(t <= 10.0 * h, "at {t} s"),
            other => panic!("γ = {}, h = {h}: {other:?}", gains.gamma()),
        }
    }
    for name in ["corridor", "point", "cusp", "stand_still"] {
        let scenario = Scenario::from_toml(&shipped_with(name, &[])).expect("valid file");
        let outcome = scenario.run().expect("inside the bounds");
        assert!(outcome.arrival_time.is_some(), "{name}");
    }
    let limit = MAX_TURN_PER_STEP / (1.35 * c * PI + 4.60 * PI);
    let coarsest = shipped_with("point", &[("step = 0.001", &format!("step = {limit:?}"))]);
    let outcome = Scenario::from_toml(&coarsest)
        .expect("the largest admissible step")
        .run()
        .expect("inside the bounds");
    assert!(outcome.arrival_time.is_some());
}

/// Checks proofs/simulator.md §8: the α bound of `Scenario::within_bounds` decays as
/// e^{−k∫s dσ} with s the speed scale's factor (proofs/profiles.md §10 (b): v and ω scaled by s,
/// α̇ = −s·kα), read off the recorded commands by `scenario::speed_scale_factor`. Two drawn
/// mutants of the shipped files that the former bound e^{−kσ} refused (exit 2, "left the bounds
/// of the proofs"): the corridor started at x = −0.9, where the speed scale's ramp from rest
/// scales ω with v at the start, and the stand-still file with its p_4 at θ = 0.001, on the
/// terminal leg, where the scale holds v at V = 0.5 m/s. Both run inside the bounds and arrive;
/// on each, some sample has s < 1 and |α| above the former bound, and |α| never exceeds its
/// value at the start of its stretch by more than the margin.
#[cfg(feature = "scenario")]
#[test]
fn the_alpha_bound_allows_for_the_speed_scale() {
    use sordalen::scenario::{ALPHA_BOUND_TOL, Scenario, alpha_grid_tol, speed_scale_factor};
    let cases = [
        (
            "corridor",
            "pose = [0.9, 0.9, 0.5]",
            "pose = [-0.9, 0.9, 0.5]",
        ),
        (
            "stand_still",
            "pose = [3.0, 1.0, 1.5707963267948966]",
            "pose = [3.0, 1.0, 0.001]",
        ),
    ];
    for (name, from, to) in cases {
        let scenario =
            Scenario::from_toml(&shipped_with(name, &[(from, to)])).expect("a valid mutant");
        let outcome = scenario.run().expect("inside the bounds of the proofs");
        assert!(outcome.arrival_time.is_some(), "{name}: arrives");
        let Mode::Continuous { step } = scenario.settings().mode else {
            panic!("{name}: continuous")
        };
        let k = scenario.gains().k();
        let tol = ALPHA_BOUND_TOL + scenario.gains().gamma() * PI * step;
        let target = |i: usize| match scenario.waypoints().get(i.wrapping_sub(1)) {
            Some(w) => w.pose,
            None => scenario.goal(),
        };
        // (index, σ₀, |α(σ₀)| + g₀) of the stretch; whether the former bound was broken.
        let mut stretch: Option<(usize, f64, f64)> = None;
        let mut former_broken = false;
        for s in &outcome.samples {
            if matches!(s.phase, Phase::Align | Phase::Arrived) {
                stretch = None;
                continue;
            }
            let q_e = error_frame(&s.pose, &target(s.index));
            let z = sordalen::circle::eval(&q_e);
            let grid = alpha_grid_tol(&s.pose, q_e.x_e.hypot(q_e.y_e));
            match stretch {
                Some((i, t0, al0)) if i == s.index => {
                    assert!(
                        z.alpha.abs() <= al0 + tol + grid,
                        "{name}: |α| grew at {} s",
                        s.t
                    );
                    let former = al0 * (-k * (s.clock - t0)).exp() + tol + grid;
                    let factor = speed_scale_factor(&z, &s.command, k, s.scale);
                    former_broken |= z.alpha.abs() > former && factor < 1.0;
                }
                _ => stretch = Some((s.index, s.clock, z.alpha.abs() + grid)),
            }
        }
        assert!(
            former_broken,
            "{name}: the former bound e^(-k sigma) is not broken"
        );
    }
}

/// Checks proofs/simulator.md §8: the sampled mode is rejected where the loop provably cannot
/// converge (γh ≥ 2 or kh ≥ 2, proofs/convergence.md §5), with the largest period in the
/// message; between the proved sufficient h_max and those limits it runs with a warning (the
/// corridor at h = 0.2 s arrives), and below h_max it has no warning.
#[cfg(feature = "scenario")]
#[test]
fn sampled_periods_are_limited_by_the_necessary_conditions() {
    use sordalen::scenario::{Scenario, ScenarioError};
    let sampled = |step: &str| {
        shipped_with(
            "corridor",
            &[
                ("mode = \"continuous\"", "mode = \"sampled\""),
                ("step = 0.001", step),
            ],
        )
    };
    // γ = k = 2: both limits are h < 1 s.
    for step in ["step = 1.0", "step = 1.5"] {
        match Scenario::from_toml(&sampled(step)) {
            Err(e @ ScenarioError::SampledDiverges { .. }) => {
                let text = e.to_string();
                assert!(text.starts_with("simulation.step: "), "{text}");
                assert!(text.contains("the period must be < 1.0 s"), "{text}");
            }
            other => panic!("{step}: {other:?}"),
        }
    }
    let k_limit = shipped_with(
        "point",
        &[
            ("mode = \"continuous\"", "mode = \"sampled\""),
            ("step = 0.001", "step = 0.5"),
        ],
    );
    match Scenario::from_toml(&k_limit) {
        Err(ScenarioError::SampledDiverges { gain, .. }) => assert_eq!(gain, "k"),
        other => panic!("k h = 2.3: {other:?}"),
    }
    let coarse = Scenario::from_toml(&sampled("step = 0.2")).expect("h = 0.2 s is accepted");
    let warnings = coarse.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("exceeds h_max"), "{}", warnings[0]);
    assert!(coarse.run().expect("runs").arrival_time.is_some());
    let fine = Scenario::from_toml(&sampled("step = 0.05")).expect("accepted");
    assert!(fine.warnings().is_empty(), "{:?}", fine.warnings());
}

// ---------------------------------------------------------------------------------------------
// Stops approached slowly in continuous time (§2, and proofs/profiles.md §8).

/// The most the cart may turn [rad] between entering the ε_i-neighbourhood of a stop that is
/// left only at rest and the switch at it (the sum of |Δθ| over the recorded samples): a cart
/// that passed the stop at speed beside it turned 2.2 rad there before the stop cap.
const STOP_TURN_REQUIRED: f64 = 0.05;

/// The steps at which a route with a cusp is run in continuous time [s].
const CUSP_STEPS: [f64; 4] = [2e-3, 1e-3, 5e-4, 2.5e-4];

/// At every step of [`CUSP_STEPS`] the cart's position at each switch lies within this distance
/// [m] of the finest step's. (Switch times are not compared: a stop is often reached at a crawl,
/// v ~ 1e-6 m/s, where a position error δ moves the time by δ/|v|.)
const CUSP_SWITCH_POSITION_TOL: f64 = 1e-6;

/// At every step of [`CUSP_STEPS`] the start of the alignment (the cart at the arrival distance
/// of p_n) lies within this time [s] of the finest step's: ◇ the crawl at the stops shifts the
/// rest of the run by up to 2.0e-2 s on the drawn routes (the route: 1.1e-7 s).
const CUSP_ALIGN_START_TOL: f64 = 0.05;

/// At every step of [`CUSP_STEPS`] the heading error at the start of the alignment, floored at
/// the arrival heading tol, lies within this much of the finest step's in ln: ◇ the final approach
/// hands the alignment θ_e(t_A)e^{−k(t_r − t_A)}, the heading at its entry (8r from p_n) decayed
/// at the rate k, and the compensated summation of the positions keeps the entry heading free of
/// rounding drift (measured ≤ 4.3e-3 over 420 runs of generated routes; before the final approach
/// the heading at r was rounding noise up to 80·tol, ln 80 = 4.4, and without the compensated
/// summation it drifted as 1/h, ln up to 0.79 at these steps).
const CUSP_ALIGN_HEADING_LOG_TOL: f64 = 0.02;

/// The least k [1/s] of the routes [`check_cusp_route`] is given (the generator's lower end).
const CUSP_K_MIN: f64 = 1.5;

/// At every step of [`CUSP_STEPS`] the arrival time lies within this time [s] of the finest
/// step's. Derived (proofs/simulator.md §2): the arrival is t_r + ln(max(tol, |θ_r|)/tol)/k to
/// [`ALIGN_TIME_TOL`] at each step, with t_r the start of the alignment (within
/// [`CUSP_ALIGN_START_TOL`] of the finest step's) and ln max(tol, |θ_r|) within
/// [`CUSP_ALIGN_HEADING_LOG_TOL`] of it, k ≥ [`CUSP_K_MIN`].
const CUSP_ARRIVAL_TOL: f64 =
    CUSP_ALIGN_START_TOL + CUSP_ALIGN_HEADING_LOG_TOL / CUSP_K_MIN + 2.0 * ALIGN_TIME_TOL;

/// Along the final approach θ_e decays at exactly the rate k (ω = −kθ_e, v = −γx_e): from its
/// entry at t_A to the start of the alignment at t_r, |θ_e(t_r) − θ_e(t_A)e^{−k(t_r − t_A)}| is at
/// most this [rad]: RK4 follows the exponential to a relative (kh)⁴/120 per step, and each step
/// rounds θ by at most an ulp of π (4.4e-16 rad), 3.2e3 steps at 0.25 ms over the ln 8/γ ≤ 0.8 s
/// of the approach: 1.4e-12 rad.
const APPROACH_HEADING_TOL: f64 = 1e-11;

/// A Reeds–Shepp route from `from` to `to` (radius, cruise, γ, k), simulated in `mode` at `step`.
fn cusp_route(
    (radius, cruise, gamma, k): (f64, f64, f64, f64),
    from: [f64; 3],
    to: [f64; 3],
    mode: &str,
    step: f64,
) -> String {
    format!(
        "[gains]\ngamma = {gamma:?}\nk = {k:?}\n\n[planner]\nkind = \"reeds_shepp\"\n\
         radius = {radius:?}\ncruise = {cruise:?}\n\n[[route]]\npose = {from:?}\n\n[[route]]\n\
         pose = {to:?}\n\n[simulation]\nduration = 60.0\nmode = \"{mode}\"\nstep = {step:?}\n"
    )
}

/// What a run does at its stops that are left only at rest (v_i = 0, the next leg reversing or
/// starting with a stand-still), and at the goal.
#[derive(Debug)]
struct StopReport {
    /// max |ω| over the samples inside ε_i of such a stop with p_i the point of attraction.
    omega: f64,
    /// The largest turn, Σ|Δθ|, inside ε_i of one such stop before the switch at it.
    turn: f64,
    /// The positions at the switches.
    switches: Vec<(f64, f64)>,
    /// The first sample of the alignment at p_n (or of the arrival, where the heading is already
    /// within its tolerance at the arrival distance): its time and |θ_e|.
    align: Option<(f64, f64)>,
    /// The first sample of the terminal leg in the final approach's entry region (within
    /// `NEAR_RADII`·r of p_n with |y_e| ≤ r/2, the located event allowed 1e-9 relative), and the
    /// first of the alignment: their times and signed θ_e.
    approach: Option<((f64, f64), (f64, f64))>,
    /// The arrival time.
    arrival: Option<f64>,
}

fn stop_report(scenario: &sordalen::scenario::Scenario, run: &Outcome) -> StopReport {
    let w = scenario.waypoints();
    let goal = scenario.goal();
    let rests: Vec<usize> = (2..w.len())
        .filter(|&i| {
            w[i - 1].v == 0.0 && (w[i].dwell > 0.0 || w[i].v.signum() != w[i - 2].v.signum())
        })
        .collect();
    let (mut omega, mut turn) = (0.0_f64, 0.0_f64);
    for &i in &rests {
        let (p, eps) = (w[i - 1].pose, w[i - 1].eps);
        let inside: Vec<&sordalen::sim::Sample> = run
            .samples
            .iter()
            .filter(|s| {
                s.index == i && sordalen::circle::eval(&error_frame(&s.pose, &p)).a.abs() <= eps
            })
            .collect();
        omega = inside
            .iter()
            .map(|s| s.command.omega.abs())
            .fold(omega, f64::max);
        let here: f64 = inside
            .windows(2)
            .map(|s| wrap_angle(s[1].pose.theta - s[0].pose.theta).abs())
            .sum();
        turn = turn.max(here);
    }
    let align = run
        .samples
        .iter()
        .find(|s| matches!(s.phase, Phase::Align | Phase::Arrived))
        .map(|s| (s.t, error_frame(&s.pose, &goal).theta_e.abs()));
    let r = scenario.config().arrival_distance;
    let near = sordalen::law::NEAR_RADII * r * (1.0 + 1e-9);
    let entry = run.samples.iter().find(|s| {
        let e = error_frame(&s.pose, &goal);
        s.index == w.len() + 1 && e.x_e.hypot(e.y_e) <= near && e.y_e.abs() <= 0.5 * r
    });
    let start = run
        .samples
        .iter()
        .find(|s| matches!(s.phase, Phase::Align | Phase::Arrived));
    let approach = entry.zip(start).map(|(a, b)| {
        (
            (a.t, error_frame(&a.pose, &goal).theta_e),
            (b.t, error_frame(&b.pose, &goal).theta_e),
        )
    });
    StopReport {
        approach,
        omega,
        turn,
        switches: run.switches.iter().map(|s| (s.pose.x, s.pose.y)).collect(),
        align,
        arrival: run.arrival_time,
    }
}

/// The checks of [`a_slow_cusp_does_not_spin`] and [`stops_approached_slowly_do_not_spin`] on
/// one route: at every step of [`CUSP_STEPS`] the run stays inside the bounds of §8 and arrives;
/// inside ε_i of each stop left at rest |ω| ≤ 2Gπ + kπ with G = `sequencer::stop_gain(γ)` and
/// the cart turns at most [`STOP_TURN_REQUIRED`]; the positions at the switches lie within
/// [`CUSP_SWITCH_POSITION_TOL`] and the start of the alignment within [`CUSP_ALIGN_START_TOL`]
/// of the finest step's; the arrival comes after the alignment
/// that ω = −kθ_e takes from the heading error at its start, ln(max(1, |θ_e|/tol))/k, to
/// [`ALIGN_TIME_TOL`]; the run enters the final approach and θ_e decays along it at the rate k to
/// [`APPROACH_HEADING_TOL`]; ln max(tol, |θ_e|) at the start of the alignment lies within
/// [`CUSP_ALIGN_HEADING_LOG_TOL`] of the finest step's; and the arrival time within
/// [`CUSP_ARRIVAL_TOL`] of the finest step's.
fn check_cusp_route(params: (f64, f64, f64, f64), from: [f64; 3], to: [f64; 3]) -> Vec<StopReport> {
    let (_, _, gamma, k) = params;
    assert!(k >= CUSP_K_MIN, "k = {k} below CUSP_K_MIN");
    let mut tol = 0.0;
    let bound = 2.0 * sordalen::sequencer::stop_gain(gamma) * PI + k * PI;
    let reports: Vec<StopReport> = CUSP_STEPS
        .iter()
        .map(|&h| {
            let scenario = sordalen::scenario::Scenario::from_toml(&cusp_route(
                params,
                from,
                to,
                "continuous",
                h,
            ))
            .expect("a valid route");
            let run = scenario.run().unwrap_or_else(|e| panic!("h = {h}: {e}"));
            let report = stop_report(&scenario, &run);
            assert!(
                report.omega <= bound,
                "h = {h}: |ω| {} > {bound}",
                report.omega
            );
            assert!(
                report.turn <= STOP_TURN_REQUIRED,
                "h = {h}: turned {} rad at a stop",
                report.turn
            );
            let (t_align, theta_e) = report.align.expect("aligns");
            tol = scenario.config().arrival_heading;
            let ((t_a, theta_a), (t_r, theta_r)) = report.approach.expect("a final approach");
            let decayed = theta_a * (-k * (t_r - t_a)).exp();
            assert!(
                (theta_r - decayed).abs() <= APPROACH_HEADING_TOL,
                "h = {h}: θ_e {theta_r} at the alignment against {decayed} from the approach"
            );
            let arrival = report.arrival.expect("arrives");
            let expected = t_align + (theta_e / tol).max(1.0).ln() / k;
            assert!(
                (arrival - expected).abs() <= ALIGN_TIME_TOL,
                "h = {h}: arrival {arrival} against {expected}"
            );
            report
        })
        .collect();
    let finest = reports.last().expect("runs");
    for (h, r) in CUSP_STEPS.iter().zip(&reports) {
        eprintln!(
            "h = {h}: max |ω| at stops {:.4} rad/s, turn {:.2e} rad, alignment at {:?}, arrival {:?}, switches at {:?}",
            r.omega, r.turn, r.align, r.arrival, r.switches
        );
        assert_eq!(r.switches.len(), finest.switches.len(), "h = {h}");
        for (a, b) in r.switches.iter().zip(&finest.switches) {
            let gap = (a.0 - b.0).hypot(a.1 - b.1);
            assert!(
                gap <= CUSP_SWITCH_POSITION_TOL,
                "h = {h}: switch at {a:?} against {b:?}"
            );
        }
        let (a, b) = (r.align.expect("aligns").0, finest.align.expect("aligns").0);
        assert!(
            (a - b).abs() <= CUSP_ALIGN_START_TOL,
            "h = {h}: alignment at {a} against {b}"
        );
        let floored = |r: &StopReport| r.align.expect("aligns").1.max(tol).ln();
        assert!(
            (floored(r) - floored(finest)).abs() <= CUSP_ALIGN_HEADING_LOG_TOL,
            "h = {h}: ln max(tol, |θ_e|) at the alignment {} against {}",
            floored(r),
            floored(finest)
        );
        let (a, b) = (
            r.arrival.expect("arrives"),
            finest.arrival.expect("arrives"),
        );
        assert!(
            (a - b).abs() <= CUSP_ARRIVAL_TOL,
            "h = {h}: arrival at {a} against {b}"
        );
    }
    reports
}

/// Checks proofs/simulator.md §2: a stop approached slowly does not make the cart spin. The
/// Reeds–Shepp route of radius 0.642 m at 0.327 m/s (γ = 2.71, k = 2.51) from (1.407, 1.7, 2.6509)
/// to (0.98303, 2.11988, −2.75798), whose cusp p_3 the cart used to pass at 6 mm/s a few nm beside
/// it and then turn 2.2 rad in place (h = 0.5 ms) or leave the bounds (h = 1 ms): at every step
/// of [`CUSP_STEPS`], inside the bounds, |ω| ≤ 2Gπ + kπ and a turn of at most
/// [`STOP_TURN_REQUIRED`] inside ε_3, the switch positions and the start of the alignment at the
/// finest step's (to [`CUSP_SWITCH_POSITION_TOL`], [`CUSP_ALIGN_START_TOL`]), the final approach
/// and the arrival time at the finest step's (to [`CUSP_ARRIVAL_TOL`]: the arrival used to take
/// 12.007, 12.553, 12.339, 11.622 s at 2, 1, 0.5, 0.25 ms), and the same turn bound in the sampled
/// mode at 1 kHz.
#[test]
fn a_slow_cusp_does_not_spin() {
    let params = (0.642, 0.327, 2.71, 2.51);
    let (from, to) = ([1.407, 1.7, 2.6509], [0.98303, 2.11988, -2.75798]);
    check_cusp_route(params, from, to);
    let scenario =
        sordalen::scenario::Scenario::from_toml(&cusp_route(params, from, to, "sampled", 1e-3))
            .expect("a valid route");
    let run = scenario.run().expect("runs");
    let report = stop_report(&scenario, &run);
    assert!(
        report.turn <= STOP_TURN_REQUIRED,
        "sampled: turned {} rad",
        report.turn
    );
    assert!(report.arrival.is_some());
}

/// Checks proofs/simulator.md §2: the checks of [`check_cusp_route`] on a drawn route whose cart
/// is within the heading tolerance when it reaches the arrival distance (no alignment phase is
/// recorded: the arrival is taken at once).
#[test]
fn a_cusp_route_that_arrives_aligned_does_not_spin() {
    let (radius, bearing, heading): (f64, f64, f64) =
        (0.8864269519081993, 2.4337842222514565, -2.5801636773615995);
    let to = [
        0.2 * radius * bearing.cos(),
        0.2 * radius * bearing.sin(),
        heading,
    ];
    check_cusp_route((radius, 0.2, 1.5, 1.5), [0.0, 0.0, 0.0], to);
}

/// Checks proofs/simulator.md §2: the checks of [`check_cusp_route`] on a drawn route whose
/// heading error at the arrival distance is 1.2e-6 rad at h = 2 ms (the alignment then takes
/// 2.8 s there and less at the finer steps; the arrival follows the alignment's start by exactly
/// that).
#[test]
fn a_cusp_route_with_a_long_alignment_does_not_spin() {
    let (radius, dist, bearing): (f64, f64, f64) = (0.4, 0.5152085681112588, -0.4832887775942915);
    let from = [1.752418483691138, -1.9342790353140051, -1.4626971028313596];
    let to = [
        from[0] + dist * radius * bearing.cos(),
        from[1] + dist * radius * bearing.sin(),
        -0.4593548723659427,
    ];
    check_cusp_route(
        (radius, 0.2, 2.5279174762466945, 1.5317432756022094),
        from,
        to,
    );
}

/// Checks proofs/simulator.md §2: the checks of [`check_cusp_route`] on a drawn route whose stop
/// p_3 is reached at a crawl (v ≈ 1e-6 m/s at the switch): the switch time moves by 2.0e-2 s
/// between steps while the position at it agrees to 1e-9 m, and the rest of the run moves with it.
#[test]
fn a_cusp_reached_at_a_crawl_does_not_spin() {
    let (radius, dist, bearing): (f64, f64, f64) =
        (0.6990559606173108, 1.0561143215997373, -3.037416515421754);
    let to = [
        dist * radius * bearing.cos(),
        dist * radius * bearing.sin(),
        -0.22922988949149103,
    ];
    check_cusp_route(
        (radius, 0.38128814171779474, 2.422182085180323, 1.5),
        [0.0, 0.0, 1.0182394955773508],
        to,
    );
}

/// Checks proofs/simulator.md §2: the checks of [`check_cusp_route`] on a drawn route whose
/// heading error at the start of the alignment doubled with every halving of the step (2.2e-8 rad
/// at 1 ms, 5.6e-8 rad at 0.25 ms, the arrival 0.48 s later) while the positions' updates were
/// rounded step by step: near p_n the cart's motion across p_n's axis per step is below the float
/// grid of y. With the compensated summation, within [`CUSP_ALIGN_HEADING_LOG_TOL`] and the
/// arrival times within [`CUSP_ARRIVAL_TOL`].
#[test]
fn a_cusp_route_with_a_noisy_entry_heading_converges() {
    let (radius, dist, bearing): (f64, f64, f64) =
        (1.1671217031617427, 1.3774486844836324, -0.5622623343310652);
    let to = [
        dist * radius * bearing.cos(),
        dist * radius * bearing.sin(),
        0.0,
    ];
    check_cusp_route(
        (
            radius,
            0.20113284570732137,
            2.625482221474295,
            1.9239203106088616,
        ),
        [0.0, 0.0, 2.242646604607723],
        to,
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(common::cases(6)))]

    /// Checks proofs/simulator.md §2: on generated Reeds–Shepp routes between two poses closer
    /// than 2r, which plan cusps, every stop left at rest is approached without a spin at every
    /// step of [`CUSP_STEPS`] (the checks of [`check_cusp_route`]), and the arrival time converges
    /// to [`CUSP_ARRIVAL_TOL`]. Routes the simulator refuses at the coarsest of them (a leg below
    /// its resolution, proofs/route.md), routes planned differently at different steps, and routes
    /// without such a stop are not drawn.
    #[test]
    fn stops_approached_slowly_do_not_spin(
        radius in 0.4..1.2_f64,
        cruise in 0.2..0.6_f64,
        gamma in 1.5..3.0_f64,
        k in 1.5..3.0_f64,
        from in (-2.0..2.0_f64, -2.0..2.0_f64, -PI..PI),
        (dist, bearing, heading) in (0.2..1.8_f64, -PI..PI, -PI..PI),
    ) {
        let from = [from.0, from.1, from.2];
        let to = [
            from[0] + dist * radius * bearing.cos(),
            from[1] + dist * radius * bearing.sin(),
            heading,
        ];
        let params = (radius, cruise, gamma, k);
        let scenario = sordalen::scenario::Scenario::from_toml(&cusp_route(params, from, to, "continuous", CUSP_STEPS[0]));
        prop_assume!(scenario.as_ref().is_ok_and(|s| s.validate().is_ok()));
        let scenario = scenario.expect("valid");
        let w = scenario.waypoints();
        prop_assume!((2..w.len()).any(|i| w[i - 1].v == 0.0 && w[i].v.signum() != w[i - 2].v.signum()));
        // The planner merges pieces below the controller's resolution at the scenario's rate
        // (proofs/route.md): the runs compare one route only where every step plans the same.
        let same_plan = CUSP_STEPS.iter().all(|&h| {
            sordalen::scenario::Scenario::from_toml(&cusp_route(params, from, to, "continuous", h))
                .is_ok_and(|s| s.waypoints() == w)
        });
        prop_assume!(same_plan);
        check_cusp_route(params, from, to);
    }
}
