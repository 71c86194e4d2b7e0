//! Arrival under measurement noise (proofs/noise.md): the `[arrival]` tolerances of scenario
//! files, the latched arrival and its explicit re-engagement, the truth reported beside the
//! measurement, and the corridor with odometry noise.

use sordalen::scenario::Scenario;
use sordalen::sequencer::{Config, Phase};
use sordalen::sim::{Mode, Noise, Settings, run_path};
mod common;

use sordalen::{Path, Pose, Sequencer, Waypoint, error_frame};

fn corridor_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/corridor.toml"
    ))
    .expect("the corridor")
}

/// Checks proofs/noise.md §1: an `[arrival]` table sets the sequencer's arrival tolerances, each
/// optional; values that are not > 0, and unknown fields, are rejected naming the field.
#[test]
fn arrival_table_sets_the_tolerances() {
    let base = corridor_text();
    let with = |table: &str| Scenario::from_toml(&format!("{base}\n[arrival]\n{table}\n"));
    let s = with("distance = 0.005\nheading = 0.004").expect("valid");
    assert_eq!(
        (s.config().arrival_distance, s.config().arrival_heading),
        (0.005, 0.004)
    );
    let s = with("heading = 0.004").expect("valid");
    assert_eq!(
        s.config().arrival_distance,
        Config::<f64>::default().arrival_distance
    );
    for (table, field) in [
        ("distance = 0.0", "arrival.distance"),
        ("heading = -1.0", "arrival.heading"),
        ("distance = nan", "arrival.distance"),
        ("distanc = 0.1", "arrival.distanc"),
    ] {
        let e = with(table).expect_err(table).to_string();
        assert!(e.starts_with(field), "{table}: {e}");
    }
}

/// The noise of the corridor run: σ = 1 mm per axis and 1 mrad, at 1 kHz.
const SIGMA_POSITION: f64 = 1e-3;
const SIGMA_HEADING: f64 = 1e-3;
/// The tolerances of the run, 5σ (the rule of proofs/noise.md §2).
const TOLERANCE: f64 = 5e-3;
/// The requirement on |ω| after the last switch under that noise [rad/s].
const OMEGA_REQUIRED: f64 = 1.5;

/// Checks proofs/noise.md §3: the corridor at 1 kHz with σ = 1 mm and 1 mrad and arrival
/// tolerances of 5 mm and 5 mrad, over 20 seeds: every run arrives and then commands exactly
/// zero; after the last switch |v| ≤ 0.5 m/s; the true final pose is within 1 cm and 10 mrad in
/// at least 19 of 20 runs (20 measured); and after the last switch |ω| ≤ 1.5 rad/s (0.74 measured,
/// with the final approach of §5).
#[test]
fn corridor_arrives_under_odometry_noise() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let path = scenario.path().expect("a path");
    let goal = path.goal();
    let config = Config {
        arrival_distance: TOLERANCE,
        arrival_heading: TOLERANCE,
        ..Config::default()
    };
    let mut within = 0;
    let mut omega_max = 0.0_f64;
    for seed in 0..20 {
        let seq = Sequencer::new(path, scenario.gains(), config).expect("valid");
        let settings = Settings {
            duration: 60.0,
            mode: Mode::Sampled { period: 1e-3 },
            noise: Some(Noise {
                seed,
                position: SIGMA_POSITION,
                heading: SIGMA_HEADING,
            }),
        };
        let out = run_path(seq, scenario.start(), &settings).expect("runs");
        let arrival = out.arrival_time.expect("every run arrives");
        let last_switch = out.switches.last().expect("switches").t;
        for s in out.samples.iter().filter(|s| s.t > last_switch) {
            assert!(s.command.v.abs() <= 0.5 + 1e-12, "seed {seed}: {s:?}");
            omega_max = omega_max.max(s.command.omega.abs());
            if s.t >= arrival {
                assert_eq!((s.command.v, s.command.omega), (0.0, 0.0), "seed {seed}");
            }
        }
        let e = error_frame(&out.final_pose(), &goal);
        if e.x_e.hypot(e.y_e) <= 2.0 * TOLERANCE && e.theta_e.abs() <= 2.0 * TOLERANCE {
            within += 1;
        }
        // Arrival is decided on the measured heading (the distance was decided when the
        // alignment began, on an earlier sample); the truth differs from it by the noise.
        let m = error_frame(&out.arrival_measured.expect("measured"), &goal);
        assert!(m.theta_e.abs() <= TOLERANCE, "seed {seed}: measured {m:?}");
    }
    eprintln!(
        "corridor, σ = 1 mm / 1 mrad, 20 seeds: {within}/20 within 2× the tolerances, max |ω| after the last switch {omega_max:.2} rad/s"
    );
    assert!(within >= 19, "{within} of 20 within 1 cm and 10 mrad");
    assert!(omega_max <= OMEGA_REQUIRED, "|ω| reached {omega_max} rad/s");
}

/// Checks proofs/noise.md §4: arrival is latched: a cart pushed away after arrival gets a zero
/// command at every step, until `Sequencer::reengage`, after which the sequencer drives it back
/// and arrives again.
#[test]
fn arrival_is_latched_until_reengaged() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let path = scenario.path().expect("a path");
    let goal = path.goal();
    let mut seq = Sequencer::new(path, scenario.gains(), Config::default()).expect("valid");
    let h = 1e-3;
    let mut q = scenario.start();
    let mut k = 0;
    while !seq.arrived() {
        let step = seq.step(k as f64 * h, &q);
        q = q.advance(step.command, h);
        k += 1;
        assert!(k < 100_000, "no arrival");
    }
    // Pushed 0.2 m sideways and turned.
    let pushed = Pose::new(q.x, q.y + 0.2, q.theta + 0.5);
    for j in 0..1000 {
        let step = seq.step((k + j) as f64 * h, &pushed);
        assert_eq!(step.phase, Phase::Arrived);
        assert_eq!((step.command.v, step.command.omega), (0.0, 0.0));
    }
    k += 1000;
    seq.reengage(k as f64 * h);
    assert!(!seq.arrived());
    let mut q = pushed;
    let start = k;
    while !seq.arrived() {
        let step = seq.step(k as f64 * h, &q);
        q = q.advance(step.command, h);
        k += 1;
        assert!(k - start < 200_000, "no second arrival");
    }
    let e = error_frame(&q, &goal);
    assert!(
        e.x_e.hypot(e.y_e) <= 1e-6 && e.theta_e.abs() <= 1e-6,
        "{e:?}"
    );
}

/// The noise of one run: seed, σ_p [m], σ_θ [rad], period h [s].
type NoiseCase = (u64, f64, f64, f64);

/// The noise domain of the properties: any seed, σ_p ∈ [0.1, 10] mm and σ_θ ∈ [0.1, 10] mrad
/// log-uniform, and rates from 100 Hz to 1 kHz.
fn noise_case() -> impl proptest::strategy::Strategy<Value = NoiseCase> {
    use proptest::prelude::*;
    let log = |lo: f64, hi: f64| (lo.ln()..=hi.ln()).prop_map(f64::exp);
    (
        any::<u64>(),
        log(1e-4, 1e-2),
        log(1e-4, 1e-2),
        log(1e-3, 1e-2),
    )
}

/// `default` cases, or `PROPTEST_CASES` when set.
fn runner(default: u32) -> proptest::test_runner::TestRunner {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default);
    proptest::test_runner::TestRunner::new(proptest::test_runner::Config {
        cases,
        source_file: Some(file!()),
        ..proptest::test_runner::Config::default()
    })
}

/// One sampled run of `path` from `start` under the noise `case`, with the arrival tolerances at
/// 5σ (the rule): it must arrive and then command exactly zero. Returns whether the true final
/// pose is within twice the tolerances.
fn noisy_run(
    path: Path<'_, f64>,
    gains: sordalen::Gains<f64>,
    start: Pose<f64>,
    duration: f64,
    (seed, sigma_p, sigma_th, h): NoiseCase,
) -> Result<bool, proptest::test_runner::TestCaseError> {
    use proptest::prelude::*;
    let config = Config {
        arrival_distance: 5.0 * sigma_p,
        arrival_heading: 5.0 * sigma_th,
        ..Config::default()
    };
    let seq = Sequencer::new(path, gains, config).expect("valid");
    let settings = Settings {
        duration,
        mode: Mode::Sampled { period: h },
        noise: Some(Noise {
            seed,
            position: sigma_p,
            heading: sigma_th,
        }),
    };
    let out = run_path(seq, start, &settings).expect("runs");
    let arrival = out.arrival_time;
    prop_assert!(
        arrival.is_some(),
        "no arrival (σ = {sigma_p}, {sigma_th}, h = {h}); reached I = {}",
        out.samples.last().map_or(0, |s| s.index)
    );
    for s in out.samples.iter().filter(|s| Some(s.t) >= arrival) {
        prop_assert_eq!((s.command.v, s.command.omega), (0.0, 0.0));
    }
    let e = error_frame(&out.final_pose(), &path.goal());
    Ok(e.x_e.hypot(e.y_e) <= 10.0 * sigma_p && e.theta_e.abs() <= 10.0 * sigma_th)
}

/// Counts the runs of a property and those within twice the tolerances, and checks ≥ 95 %.
#[derive(Default)]
struct Tally {
    runs: std::cell::Cell<u32>,
    within: std::cell::Cell<u32>,
}

impl Tally {
    fn add(&self, within: bool) {
        self.runs.set(self.runs.get() + 1);
        self.within.set(self.within.get() + u32::from(within));
    }

    fn check(&self, what: &str) {
        let (runs, within) = (self.runs.get(), self.within.get());
        eprintln!("{what}: {within} of {runs} runs within twice the tolerances");
        assert!(within * 100 >= runs * 95, "{within} of {runs}");
    }
}

/// Checks proofs/noise.md §3: over seeds, noise levels σ_p ∈ [0.1, 10] mm and σ_θ ∈ [0.1, 10]
/// mrad, and rates from 100 Hz to 1 kHz, the corridor with the tolerances of the rule (5σ) arrives
/// every time and then commands exactly zero, and its true final pose is within twice the
/// tolerances in at least 95 % of the runs (the rule's bound is 1 − 2·10⁻⁵ at 5σ).
#[test]
fn corridor_arrives_over_noise_levels_and_rates() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let path = scenario.path().expect("a path");
    let tally = Tally::default();
    runner(64)
        .run(&noise_case(), |case| {
            tally.add(noisy_run(
                path,
                scenario.gains(),
                scenario.start(),
                120.0,
                case,
            )?);
            Ok(())
        })
        .unwrap();
    tally.check("corridor");
}

/// Checks proofs/noise.md §3: on generated paths (stops, cusps, stand-stills; tests/common), over
/// seeds, noise levels σ_p ∈ [0.1, 10] mm and σ_θ ∈ [0.1, 10] mrad and rates from 100 Hz to 1 kHz,
/// with every accuracy ε_i and the arrival tolerances at least 5σ (the rule), the sequencer
/// arrives and then commands exactly zero, and the true final pose is within twice the arrival
/// tolerances in at least 95 % of the runs.
#[test]
fn generated_paths_arrive_under_noise() {
    let tally = Tally::default();
    runner(64)
        .run(
            &(common::strategies::valid_path(), noise_case()),
            |((waypoints, goal, gains), case)| {
                let sigma_p = case.1;
                let waypoints: Vec<_> = waypoints
                    .into_iter()
                    .map(|w| Waypoint {
                        eps: w.eps.max(5.0 * sigma_p),
                        ..w
                    })
                    .collect();
                let path = Path::new(&waypoints, goal, &gains).expect("still valid");
                tally.add(noisy_run(path, gains, waypoints[0].pose, 1200.0, case)?);
                Ok(())
            },
        )
        .unwrap();
    tally.check("generated paths");
}
