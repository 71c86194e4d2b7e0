//! Arrival under measurement noise (proofs/noise.md): the `[arrival]` tolerances of scenario
//! files, the latched arrival and its explicit re-engagement, the truth reported beside the
//! measurement, and the corridor with odometry noise.

use sordalen::scenario::Scenario;
use sordalen::sequencer::{Config, Phase};
use sordalen::sim::{Noise, Settings, run_path};
mod common;
use common::user_loop::UserLoop;

use sordalen::{Path, Pose, Sequencer, Waypoint, error_frame};

fn corridor_text() -> String {
    common::fixtures::shipped_text("corridor")
}

/// Checks proofs/noise.md §1: an `[arrival]` table sets the sequencer's arrival tolerances and
/// window, each optional (the window 0 by default); tolerances that are not > 0, a window that is
/// not ≥ 0 or that a point target sets, and unknown fields, are rejected naming the field.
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
        (s.config().arrival_distance, s.config().arrival_window),
        (Config::<f64>::default().arrival_distance, 0.0)
    );
    assert_eq!(
        with("window = 0.05")
            .expect("valid")
            .config()
            .arrival_window,
        0.05
    );
    let point = common::fixtures::shipped_text("point");
    let e = Scenario::from_toml(&format!("{point}\n[arrival]\nwindow = 0.05\n"))
        .expect_err("a point target has no window")
        .to_string();
    assert!(e.starts_with("arrival.window"), "{e}");
    for (table, field) in [
        ("window = -0.1", "arrival.window"),
        ("window = inf", "arrival.window"),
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
/// 20 of 20 runs; and after the last switch |ω| ≤ 1.5 rad/s (the bound of §6 is 1.27 rad/s here;
/// 0.74 measured).
#[test]
fn corridor_arrives_under_odometry_noise() {
    let text = format!(
        "{}\n[arrival]\ndistance = {TOLERANCE}\nheading = {TOLERANCE}\n",
        corridor_text()
    );
    let scenario = Scenario::from_toml(&text).expect("valid");
    let path = scenario.path().expect("a path");
    let goal = path.goal();
    let config = scenario.config();
    let mut within = 0;
    let mut omega_max = 0.0_f64;
    for seed in 0..20 {
        let seq = Sequencer::new(path, config).expect("valid");
        let settings = Settings::sampled(1e-3)
            .for_duration(60.0)
            .with_noise(Noise {
                seed,
                position: SIGMA_POSITION,
                heading: SIGMA_HEADING,
            });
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
    assert_eq!(within, 20, "{within} of 20 within 1 cm and 10 mrad");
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
    let mut seq = Sequencer::new(path, Config::default()).expect("valid");
    let h = 1e-3;
    let mut run = UserLoop::new(&mut seq, scenario.start(), h);
    assert!(run.until_arrived(99_999).is_some(), "no arrival");
    let (q, mut k) = (run.pose(), run.k());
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
    let mut run = UserLoop::new(&mut seq, pushed, h).at_sample(k);
    assert!(run.until_arrived(199_999).is_some(), "no second arrival");
    let q = run.pose();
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

/// A runner of `default` cases (`PROPTEST_CASES` overrides) recording failures beside this file.
fn runner(default: u32) -> proptest::test_runner::TestRunner {
    common::runner(default, file!())
}

/// One sampled run of `path` from `start` under the noise `case`, with the arrival tolerances at
/// 5σ and the arrival window of the rule (`Config::for_noise`): it must arrive, then command
/// exactly zero, and end with the true pose within twice the tolerances.
fn noisy_run(
    path: Path<'_, f64>,
    start: Pose<f64>,
    duration: f64,
    (seed, sigma_p, sigma_th, h): NoiseCase,
) -> Result<(), proptest::test_runner::TestCaseError> {
    use proptest::prelude::*;
    let config = Config {
        arrival_distance: 5.0 * sigma_p,
        arrival_heading: 5.0 * sigma_th,
        ..Config::default()
    }
    .for_noise(sigma_p, sigma_th, h);
    let seq = Sequencer::new(path, config).expect("valid");
    let settings = Settings::sampled(h)
        .for_duration(duration)
        .with_noise(Noise {
            seed,
            position: sigma_p,
            heading: sigma_th,
        });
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
    prop_assert!(
        e.x_e.hypot(e.y_e) <= 2.0 * config.arrival_distance
            && e.theta_e.abs() <= 2.0 * config.arrival_heading,
        "true final error {e:?} beyond twice the tolerances (σ = {sigma_p}, {sigma_th}, h = {h})"
    );
    Ok(())
}

/// Checks proofs/noise.md §3: over seeds, noise levels σ_p ∈ [0.1, 10] mm and σ_θ ∈ [0.1, 10]
/// mrad, and rates from 100 Hz to 1 kHz, the corridor with tolerances of 5σ and the arrival window
/// of the rule (`Config::for_noise`) arrives every time, then commands exactly zero, and ends with
/// the true pose within twice the tolerances, per case.
#[test]
fn corridor_arrives_over_noise_levels_and_rates() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let path = scenario.path().expect("a path");
    runner(64)
        .run(&noise_case(), |case| {
            noisy_run(path, scenario.start(), 120.0, case)
        })
        .unwrap();
}

/// Checks proofs/noise.md §3: on generated paths (stops, cusps, stand-stills; tests/common), over
/// seeds, noise levels σ_p ∈ [0.1, 10] mm and σ_θ ∈ [0.1, 10] mrad and rates from 100 Hz to 1 kHz,
/// with every accuracy ε_i and the arrival tolerances at least 5σ and the arrival window of the
/// rule (`Config::for_noise`), the sequencer arrives, then commands exactly zero, and ends with
/// the true pose within twice the arrival tolerances, per case.
#[test]
fn generated_paths_arrive_under_noise() {
    runner(64)
        .run(
            &(common::strategies::valid_path(), noise_case()),
            |((waypoints, goal, gains), case)| {
                let sigma_p = case.1;
                let waypoints = accuracies_at_least(waypoints, 5.0 * sigma_p);
                let path = Path::new(&waypoints, goal, gains).expect("still valid");
                noisy_run(path, waypoints[0].pose, 1200.0, case)
            },
        )
        .unwrap();
}

/// `waypoints` with every accuracy ε_i raised to at least `eps` [m] (the tolerance rule at 5σ).
fn accuracies_at_least(waypoints: Vec<Waypoint<f64>>, eps: f64) -> Vec<Waypoint<f64>> {
    waypoints
        .into_iter()
        .map(|w| Waypoint {
            eps: w.eps.max(eps),
            ..w
        })
        .collect()
}

/// The noise bound n̄ = 6σ on each component of one sample's noise: P(|n| > 6σ) = 2·10⁻⁹ for a
/// Gaussian component, so over the ≤ 10⁶ samples of a run it is exceeded with probability ≤ 2·10⁻³.
const NOISE_BOUND_SIGMAS: f64 = 6.0;

/// The noise part of the bound of proofs/noise.md §6 on |ω| after the last switch:
/// (2k + 2γ)·n̄_p/(`NEAR_RADII`·r) + (k + 2γ)·n̄_θ with n̄ = 6σ and r the arrival distance.
fn omega_noise_bound(gains: &sordalen::Gains<f64>, r: f64, sigma_p: f64, sigma_th: f64) -> f64 {
    let (k, g) = (gains.k(), gains.gamma());
    (2.0 * k + 2.0 * g) * NOISE_BOUND_SIGMAS * sigma_p / (sordalen::law::NEAR_RADII * r)
        + (k + 2.0 * g) * NOISE_BOUND_SIGMAS * sigma_th
}

/// What a user's noisy loop saw after the last switch.
struct AfterLastSwitch {
    /// max |ω| of the noisy loop after the last switch [rad/s].
    noisy: f64,
    /// max |ω| of the same sequencer continued without noise from the true pose at that switch.
    nominal: f64,
    arrived: bool,
}

/// A user's own loop at period `h` with the noise `case` and the tolerances of the rule (5σ):
/// at each sample the measured pose is the true one plus Gaussian noise, the command is held
/// for h. At the last switch a copy of the sequencer continues without noise from the true pose.
fn loop_after_last_switch(
    path: Path<'_, f64>,
    start: Pose<f64>,
    duration: f64,
    (seed, sigma_p, sigma_th, h): NoiseCase,
) -> AfterLastSwitch {
    let config = Config {
        arrival_distance: 5.0 * sigma_p,
        arrival_heading: 5.0 * sigma_th,
        ..Config::default()
    };
    let mut seq = Sequencer::new(path, config).expect("valid");
    let noise = Noise {
        seed,
        position: sigma_p,
        heading: sigma_th,
    };
    let steps = (duration / h).ceil() as usize;
    let mut out = AfterLastSwitch {
        noisy: 0.0,
        nominal: 0.0,
        arrived: false,
    };
    let mut run = UserLoop::new(&mut seq, start, h).with_noise(noise);
    for _ in 0..=steps {
        let s = run.sample();
        if run.controller().index() == path.len() {
            if s.step.switch.is_some() {
                let mut nominal = *run.controller();
                let continued = UserLoop::new(&mut nominal, s.next, h).at_sample(s.k + 1);
                for n in continued.take(steps - s.k) {
                    out.nominal = out.nominal.max(n.step.command.omega.abs());
                    if n.arrived {
                        break;
                    }
                }
            } else {
                out.noisy = out.noisy.max(s.step.command.omega.abs());
            }
        }
        if s.arrived {
            out.arrived = true;
            break;
        }
    }
    out
}

/// Checks proofs/noise.md §6: after the last switch, under noise σ_p ∈ [0.1, 10] mm and σ_θ ∈
/// [0.1, 10] mrad at 100 Hz to 1 kHz with the tolerances of the rule (5σ, and every ε_i ≥ 5σ_p),
/// |ω| stays within the nominal continuation's maximum plus (2k + 2γ)·6σ_p/(8r) + (k + 2γ)·6σ_θ,
/// on the corridor and on generated paths, in a user's own loop, per case.
#[test]
fn omega_after_the_last_switch_is_within_the_noise_bound() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let corridor = scenario.path().expect("a path");
    let worst = std::cell::Cell::new(0.0_f64);
    runner(64)
        .run(
            &(
                common::strategies::valid_path(),
                noise_case(),
                proptest::bool::ANY,
            ),
            |((waypoints, goal, gains), case, on_corridor)| {
                use proptest::prelude::*;
                let (waypoints, goal, gains, start, duration) = if on_corridor {
                    let w = corridor.waypoints().to_vec();
                    (
                        w,
                        corridor.goal(),
                        scenario.gains(),
                        scenario.start(),
                        120.0,
                    )
                } else {
                    let start = waypoints[0].pose;
                    (waypoints, goal, gains, start, 1200.0)
                };
                let sigma_p = case.1;
                let waypoints = accuracies_at_least(waypoints, 5.0 * sigma_p);
                let path = Path::new(&waypoints, goal, gains).expect("still valid");
                let run = loop_after_last_switch(path, start, duration, case);
                prop_assert!(run.arrived, "no arrival: {case:?}");
                let noise = omega_noise_bound(&gains, 5.0 * sigma_p, sigma_p, case.2);
                worst.set(worst.get().max((run.noisy - run.nominal) / noise));
                prop_assert!(
                    run.noisy <= run.nominal + noise,
                    "|ω| = {} > {} + {noise} ({case:?})",
                    run.noisy,
                    run.nominal
                );
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "|ω| after the last switch: at most {:.2} of the noise bound above the nominal",
        worst.get()
    );
}

/// Checks proofs/noise.md §6: the case that found the final approach's old exit rule (leave when
/// |y_e| > r): a slow approach (γ = 0.52, k = 3.78) that the noise, σ = 2.1 mm and 0.79 mrad at
/// 3.5 ms, carried out of the approach at a lateral error of 0.4r, where the terminal law then
/// spun at up to 4.7 rad/s, 4.4× the noise bound, in 111 of 200 seeds. Over 50 seeds |ω| after the
/// last switch stays within the bound of §6.
#[test]
fn noise_does_not_end_a_slow_final_approach() {
    let waypoints = [Waypoint::new(
        Pose::new(-2.5135107446617817, -3.175739460546439, 0.7908928335029709),
        0.24149784919121106,
        0.010442406666290632,
    )];
    let goal = Pose::new(
        -1.9818429527001205,
        -2.9755050011862934,
        -0.07051991913262035,
    );
    let gains = sordalen::Gains::new(0.52, 3.78).expect("valid");
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    let (sigma_p, sigma_th, h) = (2.1e-3, 7.9e-4, 3.5e-3);
    let noise = omega_noise_bound(&gains, 5.0 * sigma_p, sigma_p, sigma_th);
    for seed in 0..50 {
        let run = loop_after_last_switch(
            path,
            waypoints[0].pose,
            1200.0,
            (seed, sigma_p, sigma_th, h),
        );
        assert!(run.arrived, "seed {seed}");
        assert!(
            run.noisy <= run.nominal + noise,
            "seed {seed}: |ω| = {} > {} + {noise}",
            run.noisy,
            run.nominal
        );
    }
}

/// A user's own loop with `law` at period `h` from `start`, under Gaussian noise σ_p, σ_θ with
/// `seed` (none if σ_p = 0), for `duration` seconds. Returns max |ω| over the samples whose true
/// distance to the reference is within `radius`, and the true final pose.
fn point_law_loop(
    law: &sordalen::PointLaw<f64>,
    start: Pose<f64>,
    (seed, sigma_p, sigma_th, h): NoiseCase,
    duration: f64,
    radius: f64,
) -> (f64, Pose<f64>) {
    let mut point = law.controller();
    let noise = Noise {
        seed,
        position: sigma_p,
        heading: sigma_th,
    };
    let mut run = UserLoop::new(&mut point, start, h).with_noise(noise);
    let mut omega_max = 0.0_f64;
    for s in run.by_ref().take((duration / h).ceil() as usize) {
        let e = error_frame(&s.pose, law.reference());
        if e.x_e.hypot(e.y_e) <= radius {
            omega_max = omega_max.max(s.step.command.omega.abs());
        }
    }
    (omega_max, run.pose())
}

/// Checks proofs/noise.md §7: `PointLaw::command` in a user's own loop at 50 Hz and 1 kHz under
/// noise σ = 1 mm / 1 mrad, with arrival tolerances of 5σ, over 20 seeds and three starts: within
/// 16r of the reference |ω| stays within the noise-free loop's maximum there plus the noise bound
/// of §6, and the true final pose is within twice the tolerances in 120 of 120 runs.
#[test]
fn point_law_does_not_spin_under_noise() {
    let gains = sordalen::Gains::new(1.35, 4.6).expect("valid");
    let reference = Pose::new(2.0, 1.0, core::f64::consts::FRAC_PI_2);
    let (sigma_p, sigma_th) = (1e-3, 1e-3);
    let r = 5.0 * sigma_p;
    let law = sordalen::PointLaw::new(gains, reference)
        .with_arrival(r, 5.0 * sigma_th)
        .expect("valid");
    let noise = omega_noise_bound(&gains, r, sigma_p, sigma_th);
    let (mut runs, mut within, mut worst) = (0, 0, 0.0_f64);
    for start in [
        Pose::new(0.0, 0.0, 0.0),
        Pose::new(-1.0, 3.0, -2.0),
        Pose::new(3.5, 1.2, 3.0),
    ] {
        for h in [1e-3, 2e-2] {
            let (nominal, _) = point_law_loop(&law, start, (0, 0.0, 0.0, h), 60.0, 16.0 * r);
            for seed in 0..20 {
                let case = (seed, sigma_p, sigma_th, h);
                let (omega, q) = point_law_loop(&law, start, case, 60.0, 16.0 * r);
                worst = worst.max((omega - nominal) / noise);
                assert!(
                    omega <= nominal + noise,
                    "{start:?}, h = {h}, seed {seed}: |ω| = {omega} > {nominal} + {noise}"
                );
                let e = error_frame(&q, &reference);
                runs += 1;
                within +=
                    u32::from(e.x_e.hypot(e.y_e) <= 2.0 * r && e.theta_e.abs() <= 10.0 * sigma_th);
            }
        }
    }
    eprintln!(
        "point law under noise: {within} of {runs} within twice the tolerances; |ω| at most {worst:.2} of the noise bound above the nominal"
    );
    assert_eq!((within, runs), (120, 120));
}

/// Checks proofs/noise.md §6 on the case a fresh draw found: a generated path with backward legs,
/// γ = 0.5, k = 3.41, σ_p = 2.5 mm, σ_θ = 10 mrad at 571 Hz. Before the terminal law was scaled
/// within NEAR_RADII·r (§5) it commanded |ω| = 6.13 rad/s at 1.5r off the axis, where the final
/// approach does not start, against a bound of 2.09 rad/s.
#[test]
fn omega_bound_on_a_drawn_backward_path() {
    let w = |x: f64, y: f64, theta: f64, v: f64| Waypoint {
        pose: Pose::new(x, y, theta),
        v,
        eps: 0.010000000000000004,
        dwell: 0.0,
    };
    let waypoints = vec![
        w(0.0, 0.0, 0.3896008522653188, -0.1),
        w(
            -2.1938445811641385,
            -1.5025458878967148,
            0.8114271832114984,
            -0.1536107993436352,
        ),
        w(
            -3.579924053224629,
            -0.9741922045352096,
            -1.5397925764296039,
            -0.3162528601092045,
        ),
    ];
    let goal = Pose::new(-3.0499650742415723, -0.5409556864075444, 2.9104233024658974);
    let gains = sordalen::Gains::new(0.5, 3.410325457475976).expect("valid gains");
    let case = (
        6010841029583621775,
        0.0025084758514209945,
        0.010000000000000004,
        0.0017497079351775691,
    );
    let waypoints = accuracies_at_least(waypoints, 5.0 * case.1);
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    let run = loop_after_last_switch(path, waypoints[0].pose, 1200.0, case);
    let noise = omega_noise_bound(&gains, 5.0 * case.1, case.1, case.2);
    eprintln!(
        "arrived {}, |ω| {} nominal {} bound {}",
        run.arrived, run.noisy, run.nominal, noise
    );
    assert!(run.arrived);
    assert!(
        run.noisy <= run.nominal + noise,
        "|ω| = {} > {} + {noise}",
        run.noisy,
        run.nominal
    );
}

/// Checks proofs/noise.md §5: on the terminal leg under the default rules, a sample within
/// NEAR_RADII·r of p_n and off the final approach gets the terminal law scaled by ρ/(NEAR_RADII·r),
/// in both v and ω (bit for bit the law's command times the factor); beyond NEAR_RADII·r, the law
/// itself.
#[test]
fn the_terminal_law_is_scaled_within_the_near_radius_off_the_axis() {
    use sordalen::circle;
    let legs = [Waypoint::new(Pose::new(0.0, 0.0, 0.0), 0.3, 0.01)];
    let goal = Pose::new(1.0, 0.0, 0.0);
    let gains = sordalen::Gains::new(2.0, 2.0).expect("valid gains");
    let path = Path::new(&legs, goal, gains).expect("valid path");
    let r = 0.01;
    let config = Config {
        arrival_distance: r,
        ..Config::default()
    };
    let mut seq = Sequencer::new(path, config).expect("valid config");
    seq.step(0.0, &Pose::new(0.0, 0.0, 0.0));
    seq.advance_index(0.0, &Pose::new(0.0, 0.0, 0.0));
    assert_eq!(seq.index(), 2);
    let near = sordalen::law::NEAR_RADII * r;
    // (ρ, bearing from p_n, heading): within 8r off the axis (|y_e| ≥ 0.34ρ > r/2), and beyond 8r.
    for (rho, bearing, heading, scaled) in [
        (0.04, 2.8, 0.2, true),
        (0.075, -2.6, -0.3, true),
        (0.015, 2.2, 0.1, true),
        (0.2, 2.8, 0.2, false),
    ] {
        let q = Pose::new(
            goal.x + rho * f64::cos(bearing),
            goal.y + rho * f64::sin(bearing),
            heading,
        );
        let t = 5.0;
        let z = circle::eval(&error_frame(&q, &goal));
        let law = seq.evaluate(t, &z).command;
        let mut s = seq;
        let u = s.step(t, &q).command;
        let e = error_frame(&q, &goal);
        let factor = if scaled {
            <f64 as sordalen::Real>::norm(e.x_e, e.y_e) / near
        } else {
            1.0
        };
        assert_eq!(
            (u.v, u.omega),
            (law.v * factor, law.omega * factor),
            "at ρ = {rho}"
        );
    }
}

/// The noise of the arrival-window tests: σ = 1 mm per axis and 1 mrad.
const WINDOW_SIGMA: f64 = 1e-3;
/// The rates of the arrival-window tests [Hz].
const WINDOW_RATES: [f64; 3] = [100.0, 1e3, 1e4];
/// Fixed seeds 0..WINDOW_SEEDS per rate.
const WINDOW_SEEDS: u64 = 200;
/// The bound of proofs/noise.md §2 on the probability that a run with the rule's tolerances and
/// window (`Config::for_noise`) ends with the true distance beyond 2r or the true heading error
/// beyond 2θ_tol, at σ = 1 mm / 1 mrad, γ = k = 2 and 100 Hz, 1 kHz and 10 kHz: the closed form
/// of §2 is 3.5e-12 at 100 Hz and below 1e-99 at 1 kHz and 10 kHz, and every run's own sum S is
/// within it. Over the 600 runs of the test the chance that any run ends beyond twice the
/// tolerances is then below 600 × 3.5e-12 = 2.1e-9: asserting every run is honest.
const WINDOW_FAILURE_BOUND: f64 = 1e-11;

/// The corridor's terminal leg, p_5 → p_6 (v_5 = 0.5 m/s, ε_5 = 0.01 m, k = γ = 2), entered from
/// rest 0.2 m before p_5 on its axis: the final approach and the alignment of the full corridor
/// at a tenth of its samples.
fn terminal_leg() -> (
    Vec<Waypoint<f64>>,
    Pose<f64>,
    sordalen::Gains<f64>,
    Pose<f64>,
) {
    let half_pi = core::f64::consts::FRAC_PI_2;
    let waypoints = vec![Waypoint::new(Pose::new(5.0, 2.0, -half_pi), 0.5, 0.01)];
    let gains = sordalen::Gains::new(2.0, 2.0).expect("valid");
    (
        waypoints,
        Pose::new(5.0, 1.0, -half_pi),
        gains,
        Pose::new(5.0, 2.2, -half_pi),
    )
}

/// The samples M of an arrival window of `window` seconds at the period `h`: the rule decides at
/// the first sample at least τ_w after the window opened, so M ≥ ⌈τ_w/h⌉ (less a relative 1e-9
/// for the rounding of the sample times) and M ≥ 1.
fn window_samples(window: f64, h: f64) -> f64 {
    (window / h * (1.0 - 1e-9)).ceil().max(1.0)
}

/// The sum S of proofs/noise.md §2 over the terminal leg's samples up to arrival, for the true
/// poses `poses` about the goal (via `error`), tolerances r and θ_tol, noise σ_p, σ_θ and a window
/// of M samples (0: no window): the distance terms e^{−(1+M)x_j²/(2σ_p²)}/(1 − e^{−M x_j²/(2σ_p²)})
/// (e^{−x_j²/(2σ_p²)} for M = 0) at x_j = ρ_j − r where ρ_j > 2r, and the heading terms
/// ¼e^{−(1+M)y_j²/(2σ_θ²)} (½e^{−y_j²/(2σ_θ²)} for M = 0) at y_j = |θ_j| − θ_tol where |θ_j| > 2θ_tol.
fn failure_sum(
    errors: impl Iterator<Item = sordalen::ErrorPose<f64>>,
    (r, theta_tol): (f64, f64),
    (sigma_p, sigma_th): (f64, f64),
    m: f64,
) -> f64 {
    let mut sum = 0.0;
    for e in errors {
        let rho = e.x_e.hypot(e.y_e);
        if rho > 2.0 * r {
            let a = (rho - r).powi(2) / (2.0 * sigma_p * sigma_p);
            sum += if m == 0.0 {
                (-a).exp()
            } else {
                (-(1.0 + m) * a).exp() / (1.0 - (-m * a).exp())
            };
        }
        let th = e.theta_e.abs();
        if th > 2.0 * theta_tol {
            let a = (th - theta_tol).powi(2) / (2.0 * sigma_th * sigma_th);
            sum += if m == 0.0 {
                0.5 * (-a).exp()
            } else {
                0.25 * (-(1.0 + m) * a).exp()
            };
        }
    }
    sum
}

/// The closed form B of proofs/noise.md §2 at x = r, y = θ_tol (the true error twice the
/// tolerances), for M ≥ 1: the sum of c_M·(1 + (f/γ_a + 1)σ_p²/((r + x)(1 + M)x))·e^{−(1+M)x²/(2σ_p²)}
/// and ¼(1 + (f/k + 1)σ_θ²/((θ_tol + y)(1 + M)y))·e^{−(1+M)y²/(2σ_θ²)}, with
/// c_M = 1/(1 − e^{−Mx²/(2σ_p²)}) and γ_a = 15γ/16.
fn closed_form_bound(
    (r, theta_tol): (f64, f64),
    (sigma_p, sigma_th): (f64, f64),
    (gamma, k): (f64, f64),
    rate: f64,
    m: f64,
) -> f64 {
    let a = r * r / (2.0 * sigma_p * sigma_p);
    let b = theta_tol * theta_tol / (2.0 * sigma_th * sigma_th);
    let gamma_a = 15.0 * gamma / 16.0;
    let distance = (1.0 + (rate / gamma_a + 1.0) * sigma_p * sigma_p / (2.0 * r * (1.0 + m) * r))
        * (-(1.0 + m) * a).exp()
        / (1.0 - (-m * a).exp());
    let heading = 0.25
        * (1.0
            + (rate / k + 1.0) * sigma_th * sigma_th / (2.0 * theta_tol * (1.0 + m) * theta_tol))
        * (-(1.0 + m) * b).exp();
    distance + heading
}

/// One sampled run under the window tests' noise: whether it arrived and commanded exactly zero
/// from then on, the true final error, the sum S of proofs/noise.md §2 and the arrival time.
struct WindowRun {
    arrived_then_zero: bool,
    /// Whether the measurement arrival was decided on (`Outcome::arrival_measured`: with a window,
    /// its mean) is within both tolerances.
    measured_within: bool,
    distance: f64,
    heading: f64,
    sum: f64,
    arrival: f64,
}

fn window_run(
    path: Path<'_, f64>,
    start: Pose<f64>,
    config: Config<f64>,
    (seed, h, duration): (u64, f64, f64),
) -> WindowRun {
    let goal = path.goal();
    let seq = Sequencer::new(path, config).expect("valid");
    let settings = Settings::sampled(h)
        .for_duration(duration)
        .with_noise(Noise {
            seed,
            position: WINDOW_SIGMA,
            heading: WINDOW_SIGMA,
        });
    let out = run_path(seq, start, &settings).expect("runs");
    let arrival = out.arrival_time.unwrap_or(f64::INFINITY);
    let arrived_then_zero = out.arrival_time.is_some()
        && out
            .samples
            .iter()
            .filter(|s| s.t >= arrival)
            .all(|s| (s.command.v, s.command.omega) == (0.0, 0.0));
    let m = if config.arrival_window > 0.0 {
        window_samples(config.arrival_window, h)
    } else {
        0.0
    };
    let sum = failure_sum(
        out.samples
            .iter()
            .filter(|s| s.index == path.len() && s.t <= arrival)
            .map(|s| error_frame(&s.pose, &goal)),
        (config.arrival_distance, config.arrival_heading),
        (WINDOW_SIGMA, WINDOW_SIGMA),
        m,
    );
    let measured_within = out.arrival_measured.is_some_and(|p| {
        let m = error_frame(&p, &goal);
        m.x_e.hypot(m.y_e) <= config.arrival_distance && m.theta_e.abs() <= config.arrival_heading
    });
    let e = error_frame(&out.final_pose(), &goal);
    WindowRun {
        arrived_then_zero,
        measured_within,
        distance: e.x_e.hypot(e.y_e),
        heading: e.theta_e.abs(),
        sum,
        arrival,
    }
}

/// Checks proofs/noise.md §2: with the tolerances and window of the rule (`Config::for_noise`:
/// 3 mm, 3 mrad, τ_w = 50 ms) at σ = 1 mm / 1 mrad, on the corridor's terminal leg at 100 Hz,
/// 1 kHz and 10 kHz, 200 fixed seeds each: every run arrives and then commands exactly zero, the
/// reported measurement (the window's mean) is within both tolerances, and the run ends with the
/// true distance within 2r and the true heading error within 2θ_tol; the closed form B of §2 at
/// each rate and every run's own sum S are within `WINDOW_FAILURE_BOUND`.
#[test]
fn windowed_arrival_is_within_twice_the_tolerances_at_every_rate() {
    let (waypoints, goal, gains, start) = terminal_leg();
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    for rate in WINDOW_RATES {
        let h = 1.0 / rate;
        let config = Config::default().for_noise(WINDOW_SIGMA, WINDOW_SIGMA, h);
        let (r, th) = (config.arrival_distance, config.arrival_heading);
        let m = window_samples(config.arrival_window, h);
        let closed = closed_form_bound(
            (r, th),
            (WINDOW_SIGMA, WINDOW_SIGMA),
            (gains.gamma(), gains.k()),
            rate,
            m,
        );
        assert!(closed <= WINDOW_FAILURE_BOUND, "{rate} Hz: {closed:e}");
        let (mut worst, mut sum_max, mut t_sum) = (0.0_f64, 0.0_f64, 0.0_f64);
        for seed in 0..WINDOW_SEEDS {
            let run = window_run(path, start, config, (seed, h, 30.0));
            assert!(run.arrived_then_zero, "{rate} Hz, seed {seed}");
            assert!(
                run.measured_within,
                "{rate} Hz, seed {seed}: the window's mean"
            );
            assert!(
                run.distance <= 2.0 * r && run.heading <= 2.0 * th,
                "{rate} Hz, seed {seed}: true error {} m, {} rad",
                run.distance,
                run.heading
            );
            assert!(
                run.sum <= WINDOW_FAILURE_BOUND,
                "{rate} Hz, seed {seed}: S = {:e}",
                run.sum
            );
            worst = worst.max((run.distance / r).max(run.heading / th));
            sum_max = sum_max.max(run.sum);
            t_sum += run.arrival;
        }
        eprintln!(
            "{rate} Hz, M = {m}: closed form {closed:.2e}, largest S {sum_max:.2e}, largest true error {worst:.2} tolerances, mean arrival {:.3} s",
            t_sum / WINDOW_SEEDS as f64
        );
    }
}

/// Over `seeds` fixed seeds of `path` from `start` at period `h` under the window tests' noise
/// with `config`: the runs whose true final distance exceeds 2r or heading error exceeds 2θ_tol,
/// the mean of the sums S of proofs/noise.md §2, and the mean arrival time [s]. Every run must
/// arrive and then command exactly zero.
fn exceedances(
    path: Path<'_, f64>,
    start: Pose<f64>,
    config: Config<f64>,
    (seeds, h, duration): (u64, f64, f64),
) -> (u64, f64, f64) {
    let (r, th) = (config.arrival_distance, config.arrival_heading);
    let (mut count, mut sum, mut time) = (0, 0.0, 0.0);
    for seed in 0..seeds {
        let run = window_run(path, start, config, (seed, h, duration));
        assert!(run.arrived_then_zero, "h = {h}, seed {seed}");
        count += u64::from(run.distance > 2.0 * r || run.heading > 2.0 * th);
        sum += run.sum;
        time += run.arrival;
    }
    (count, sum / seeds as f64, time / seeds as f64)
}

/// The first-passage counts of proofs/noise.md N1 on the terminal leg, 200 fixed seeds, at 100 Hz,
/// 1 kHz and 10 kHz: the runs that end beyond twice the tolerances when arrival is decided on the
/// first sample within them.
const FIRST_PASSAGE_EXCEEDANCES: [u64; 3] = [0, 8, 45];

/// Checks proofs/noise.md §2 (Not claimed N1): deciding arrival on the first sample within the tolerances (no
/// window), with tolerances 3 mm / 3 mrad at σ = 1 mm / 1 mrad on the corridor's terminal leg over
/// 200 fixed seeds, the runs that end beyond twice the tolerances grow with the rate
/// (`FIRST_PASSAGE_EXCEEDANCES`), above the 1 − e^{−4.5} − erfc(3/√2) claimed once for every rate.
#[test]
fn first_sample_arrival_errs_more_at_higher_rates() {
    let (waypoints, goal, gains, start) = terminal_leg();
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    let config = Config {
        arrival_window: 0.0,
        ..Config::default().for_noise(WINDOW_SIGMA, WINDOW_SIGMA, 1e-3)
    };
    let counts = WINDOW_RATES.map(|rate| {
        let (count, sum, time) = exceedances(path, start, config, (WINDOW_SEEDS, 1.0 / rate, 30.0));
        eprintln!("{rate} Hz, no window: {count} of {WINDOW_SEEDS} beyond 2× the tolerances, mean S {sum:.3}, mean arrival {time:.3} s");
        count
    });
    assert_eq!(counts, FIRST_PASSAGE_EXCEEDANCES);
}

/// Checks proofs/noise.md §3: ◇ the figures of the window on the full corridor (σ = 1 mm / 1 mrad, the
/// rule's tolerances 3 mm / 3 mrad, 200 fixed seeds at each of 100 Hz, 1 kHz and 10 kHz), with the
/// rule's window and without one: every run arrives and then commands exactly zero; with the window
/// no run ends beyond twice the tolerances and every run's sum S is within
/// `WINDOW_FAILURE_BOUND`. Prints the counts, the mean S and the mean arrival times. Deep: run
/// with `cargo test --release --test noise -- --ignored`.
#[test]
#[ignore = "deep: the full corridor at 200 seeds × 3 rates, with and without the window"]
fn corridor_window_figures() {
    let scenario = Scenario::from_toml(&corridor_text()).expect("valid");
    let path = scenario.path().expect("a path");
    for rate in WINDOW_RATES {
        let h = 1.0 / rate;
        let rule = Config::default().for_noise(WINDOW_SIGMA, WINDOW_SIGMA, h);
        let none = Config {
            arrival_window: 0.0,
            ..rule
        };
        let (c0, s0, t0) = exceedances(path, scenario.start(), none, (WINDOW_SEEDS, h, 60.0));
        let (c1, s1, t1) = exceedances(path, scenario.start(), rule, (WINDOW_SEEDS, h, 60.0));
        eprintln!(
            "corridor {rate} Hz: no window {c0}/{WINDOW_SEEDS} beyond 2× (mean S {s0:.3}, mean arrival {t0:.3} s); window {} s: {c1}/{WINDOW_SEEDS} (mean S {s1:.2e}, mean arrival {t1:.3} s, +{:.3} s)",
            rule.arrival_window,
            t1 - t0
        );
        assert_eq!(c1, 0, "{rate} Hz");
        assert!(s1 <= WINDOW_FAILURE_BOUND, "{rate} Hz: mean S {s1:e}");
    }
}

/// Checks proofs/noise.md §2: under acceleration limits (0.5 m/s², 2 rad/s²) the cart does not
/// stop at the sample that opens the window, and the window counts only samples after an interval
/// with zero applied command: on the corridor's terminal leg at 1 kHz under the window tests'
/// noise with the rule's tolerances and window, over 20 fixed seeds, every run arrives, then
/// commands exactly zero, the cart moves in an open window (the limits act), and the true pose is
/// the same at the ⌈τ_w/h⌉ samples that end at the arrival (the window's samples) as at the end.
#[test]
fn window_waits_for_the_cart_to_stop_under_acceleration_limits() {
    let (waypoints, goal, gains, start) = terminal_leg();
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    let h = 1e-3;
    let config = Config::default().for_noise(WINDOW_SIGMA, WINDOW_SIGMA, h);
    let limits = sordalen::limits::Limits::none()
        .with_accel_max(0.5)
        .and_then(|l| l.with_alpha_max(2.0))
        .expect("valid");
    let m = window_samples(config.arrival_window, h) as usize;
    let noise = |seed| Noise {
        seed,
        position: WINDOW_SIGMA,
        heading: WINDOW_SIGMA,
    };
    for seed in 0..20 {
        let mut seq = Sequencer::new(path, config)
            .expect("valid")
            .with_limits(limits);
        let mut run = UserLoop::new(&mut seq, start, h).with_noise(noise(seed));
        let mut poses = Vec::new();
        let mut moved_in_a_window = false;
        while !run.controller().arrived() {
            assert!(run.k() < 60_000, "seed {seed}: no arrival");
            let s = run.sample();
            let u = s.step.command;
            moved_in_a_window |= run.controller().settling() && (u.v, u.omega) != (0.0, 0.0);
            poses.push(s.pose);
        }
        let (q, i) = (run.pose(), run.k());
        assert!(
            moved_in_a_window,
            "seed {seed}: the limits never acted in a window"
        );
        let window = &poses[poses.len() - m..];
        assert!(
            window.iter().all(|p| *p == q),
            "seed {seed}: the cart moved in the window"
        );
        for j in 0..1000 {
            let u = seq.step((i + j) as f64 * h, &q).command;
            assert_eq!((u.v, u.omega), (0.0, 0.0), "seed {seed}");
        }
    }
}

/// Checks proofs/noise.md §2: the arrival window as a user's own loop calls it, far from the
/// origin and long after arrival. The corridor's terminal leg moved by (512345.6, 4212345.7),
/// `Config::for_noise` at σ = 1 mm / 1 mrad, stepped at 100 Hz and 1 kHz for 40 s (over 30 s
/// after arrival) with the measured pose the true one plus seeded Gaussian noise and the command
/// held for h: over [`USER_LOOP_SEEDS`] seeds per rate every run arrives, then commands exactly
/// zero at every later sample whatever it measures, and ends within twice the tolerances.
#[test]
fn windowed_arrival_holds_in_a_users_loop_far_from_the_origin() {
    let (dx, dy) = (512345.6, 4212345.7);
    let (waypoints, goal, gains, start) = terminal_leg();
    let moved = |p: Pose<f64>| Pose::new(p.x + dx, p.y + dy, p.theta);
    let waypoints: Vec<Waypoint<f64>> = waypoints
        .iter()
        .map(|w| Waypoint {
            pose: moved(w.pose),
            ..*w
        })
        .collect();
    let (goal, start) = (moved(goal), moved(start));
    let path = Path::new(&waypoints, goal, gains).expect("valid");
    let noise = |seed| Noise {
        seed,
        position: WINDOW_SIGMA,
        heading: WINDOW_SIGMA,
    };
    for rate in [100.0, 1e3] {
        let h = 1.0 / rate;
        let config = Config::default().for_noise(WINDOW_SIGMA, WINDOW_SIGMA, h);
        for seed in 0..USER_LOOP_SEEDS {
            let mut seq = Sequencer::new(path, config).expect("valid");
            let mut run = UserLoop::new(&mut seq, start, h).with_noise(noise(seed));
            let mut arrived_at = None;
            for s in run.by_ref().take((40.0 * rate) as usize + 1) {
                let (t, step) = (s.t, s.step);
                if arrived_at.is_some() {
                    assert_eq!(
                        (step.command.v, step.command.omega),
                        (0.0, 0.0),
                        "{rate} Hz, seed {seed}, t = {t}"
                    );
                } else if s.arrived {
                    arrived_at = Some(t);
                }
            }
            let q = run.pose();
            let t_arr = arrived_at.unwrap_or_else(|| panic!("{rate} Hz, seed {seed}: no arrival"));
            assert!(t_arr < 10.0, "{rate} Hz, seed {seed}: arrived at {t_arr} s");
            let e = error_frame(&q, &goal);
            assert!(
                e.x_e.hypot(e.y_e) <= 2.0 * config.arrival_distance
                    && e.theta_e.abs() <= 2.0 * config.arrival_heading,
                "{rate} Hz, seed {seed}: true error {e:?}"
            );
        }
    }
}

/// Seeds per rate of [`windowed_arrival_holds_in_a_users_loop_far_from_the_origin`].
const USER_LOOP_SEEDS: u64 = 40;
