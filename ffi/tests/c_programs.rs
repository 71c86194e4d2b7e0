//! The C and C++ programs of ffi/ compiled with the system compilers against the library this
//! package builds, run, and compared with the Rust API bit for bit (proofs/ffi.md §1, §5, §6):
//! the C firmware loop on the paper's corridor, a Reeds–Shepp route and a dense path, the same
//! loop on the shared library, the nav2 adapter at 20 Hz with a speed limit set mid-run, and
//! the C test of bad inputs. `CC` and `CXX` name the compilers (default `cc` and `c++`).

use core::f64::consts::{FRAC_PI_2, PI};
use sordalen::limits::SpeedLimit;
use sordalen::route::{DensePose, Fit, Planner, RoutePose};
use sordalen::sequencer::Config;
use sordalen::{Gains, OwnedPath, OwnedSequencer, Pose, Waypoint};
use sordalen_ffi::types::SordalenPhase;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The package's directory (ffi/).
fn ffi() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The directory cargo built this test's libraries in, where it left `libsordalen_ffi.a` and
/// `libsordalen_ffi.so` (the lib target's other crate types, built with its rlib).
fn built() -> PathBuf {
    let exe = std::env::current_exe().expect("the test's path");
    exe.parent().expect("its directory").to_path_buf()
}

/// A scratch directory of this test process.
fn scratch() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("ffi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// Compiles `source` (relative to ffi/) into the program `name`, C11 or C++17, against the
/// static library, or against the shared one named libsordalen.so.
fn compile(source: &str, name: &str, cxx: bool, shared: bool) -> PathBuf {
    let out = scratch().join(name);
    let (compiler, standard) = if cxx {
        (
            std::env::var("CXX").unwrap_or_else(|_| "c++".into()),
            "-std=c++17",
        )
    } else {
        (
            std::env::var("CC").unwrap_or_else(|_| "cc".into()),
            "-std=c11",
        )
    };
    let mut cmd = Command::new(&compiler);
    cmd.args([
        "-O2",
        standard,
        "-Wall",
        "-Wextra",
        "-ffp-contract=off",
        "-I",
    ])
    .arg(ffi().join("include"))
    .arg(ffi().join(source))
    .arg("-o")
    .arg(&out);
    if shared {
        let lib = scratch().join("libsordalen.so");
        std::fs::copy(built().join("libsordalen_ffi.so"), &lib).expect("libsordalen_ffi.so built");
        cmd.arg("-L").arg(scratch()).arg("-lsordalen").arg("-lm");
    } else {
        let lib = built().join("libsordalen_ffi.a");
        assert!(lib.exists(), "{} not built", lib.display());
        cmd.arg(lib).args(["-lm", "-lpthread", "-ldl"]);
    }
    let status = cmd
        .status()
        .unwrap_or_else(|e| panic!("{compiler} does not run ({e}): a C compiler is needed"));
    assert!(status.success(), "{compiler} failed on {source}");
    out
}

/// Runs `program` with `args`; its stdout, which must be a success.
fn run(program: &Path, args: &[&str]) -> String {
    let output = Command::new(program)
        .args(args)
        .env("LD_LIBRARY_PATH", scratch())
        .output()
        .expect("the program runs");
    assert!(
        output.status.success(),
        "{} {args:?} failed: {}",
        program.display(),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).expect("UTF-8")
}

/// The C firmware loop, compiled once.
fn firmware_loop() -> &'static Path {
    static PROGRAM: OnceLock<PathBuf> = OnceLock::new();
    PROGRAM.get_or_init(|| compile("examples/firmware_loop.c", "firmware_loop", false, false))
}

/// One printed tick: k, t, the pose measured, the command, the index and the phase.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Tick {
    k: u64,
    numbers: [f64; 6],
    index: usize,
    phase: i32,
}

impl Tick {
    /// The tick of a program's line `k t x y theta v omega index phase`.
    fn parse(line: &str) -> Self {
        let f: Vec<&str> = line.split(' ').collect();
        assert_eq!(f.len(), 9, "a line of nine fields: {line}");
        let number = |s: &str| s.parse::<f64>().unwrap_or_else(|e| panic!("{s}: {e}"));
        Self {
            k: f[0].parse().expect("k"),
            numbers: [1, 2, 3, 4, 5, 6].map(|i| number(f[i])),
            index: f[7].parse().expect("index"),
            phase: f[8].parse().expect("phase"),
        }
    }

    /// The bits of every field, for an exact comparison.
    fn bits(&self) -> (u64, [u64; 6], usize, i32) {
        (
            self.k,
            self.numbers.map(f64::to_bits),
            self.index,
            self.phase,
        )
    }
}

/// Every tick of a program's output.
fn ticks(text: &str) -> Vec<Tick> {
    text.lines().map(Tick::parse).collect()
}

/// Asserts that `c` and `rust` are the same ticks, bit for bit, naming the first difference.
fn assert_bit_identical(what: &str, c: &[Tick], rust: &[Tick]) {
    for (a, b) in c.iter().zip(rust) {
        assert_eq!(
            a.bits(),
            b.bits(),
            "{what}: the first difference, C {a:?} against Rust {b:?}"
        );
    }
    assert_eq!(
        c.len(),
        rust.len(),
        "{what}: the C and Rust runs have different lengths"
    );
    assert!(!c.is_empty() && c.last().expect("a tick").phase == SordalenPhase::Arrived as i32);
}

/// The firmware loop's run in Rust: `seq` stepped at `rate` from `start`, the cart moved by
/// `Pose::advance`, to arrival or 300 s.
fn rust_loop(path: OwnedPath<f64>, start: Pose<f64>, rate: f64) -> Vec<Tick> {
    let mut seq = OwnedSequencer::new(path, Config::default()).expect("default settings");
    let h = 1.0 / rate;
    let mut q = start;
    let mut out = Vec::new();
    for k in 0..(300.0 * rate) as u64 {
        let t = k as f64 * h;
        let s = seq.step(t, &q);
        out.push(Tick {
            k,
            numbers: [t, q.x, q.y, q.theta, s.command.v, s.command.omega],
            index: s.index,
            phase: SordalenPhase::from(s.phase) as i32,
        });
        q = q.advance(s.command, h);
        if seq.arrived() {
            break;
        }
    }
    out
}

/// The corridor of Fig. 5 (tests/common/fixtures.rs's `CORRIDOR`, copied): p_1..p_5 with
/// V = [0, 0.5, 0.5, 0.5, 0.5], ε = [0.001, 0.01, 0.01, 0.01, 0.01], the goal (5, 1, −π/2).
fn corridor() -> OwnedPath<f64> {
    let w = |x, y, theta, v, eps| Waypoint::new(Pose::new(x, y, theta), v, eps);
    let legs = vec![
        w(1.0, 1.0, FRAC_PI_2, 0.0, 0.001),
        w(1.0, 2.0, FRAC_PI_2, 0.5, 0.01),
        w(2.0, 3.0, 0.0, 0.5, 0.01),
        w(4.0, 3.0, 0.0, 0.5, 0.01),
        w(5.0, 2.0, -FRAC_PI_2, 0.5, 0.01),
    ];
    let gains = Gains::new(2.0, 2.0).expect("γ = k = 2");
    OwnedPath::new(legs, Pose::new(5.0, 1.0, -FRAC_PI_2), gains).expect("the corridor")
}

/// The planner of the C loop's route and dense path: r_min 0.5 m, 0.4 m/s, γ = k = 2.
fn planner() -> Planner {
    Planner::new(0.5, 0.4, Gains::new(2.0, 2.0).expect("gains")).expect("a planner")
}

/// Checks proofs/ffi.md §5: the C firmware loop on the corridor at 1 kHz prints, at every tick
/// to arrival, the pose, command, index and phase of the Rust sequencer's run, bit for bit.
#[test]
fn the_c_loop_steps_the_corridor_bit_for_bit() {
    let c = ticks(&run(firmware_loop(), &["corridor"]));
    let rust = rust_loop(corridor(), Pose::new(0.9, 0.9, 0.5), 1000.0);
    assert_bit_identical("corridor", &c, &rust);
}

/// Checks proofs/ffi.md §5: the C firmware loop on a Reeds–Shepp route through three poses
/// (reversing into the last) at 1 kHz is the Rust run, bit for bit, at every tick.
#[test]
fn the_c_loop_steps_a_reeds_shepp_route_bit_for_bit() {
    let c = ticks(&run(firmware_loop(), &["reeds_shepp"]));
    let poses = [
        RoutePose::new(Pose::new(0.0, 0.0, 0.0)),
        RoutePose::new(Pose::new(2.0, 1.0, 1.5)),
        RoutePose::new(Pose::new(0.0, 1.0, 0.0)),
    ];
    let path = planner()
        .reeds_shepp(&poses)
        .expect("a route")
        .into_path()
        .expect("a path");
    let rust = rust_loop(path, Pose::new(0.0, 0.0, 0.0), 1000.0);
    assert_bit_identical("reeds_shepp", &c, &rust);
}

/// The dense poses of the C loop: a quarter circle of radius 1 m every 0.02 rad (79 poses),
/// then 1 m straight up every 2 cm (51 poses), headings absent but the last (π/2).
fn dense_poses() -> Vec<DensePose> {
    let mut poses: Vec<DensePose> = (0..79)
        .map(|i| {
            let phi = 0.02 * f64::from(i);
            DensePose::new(phi.sin(), 1.0 - phi.cos())
        })
        .collect();
    poses.extend((0..=50).map(|i| DensePose::new(1.0, 1.0 + 0.02 * f64::from(i))));
    let last = poses.pop().expect("a pose");
    poses.push(last.with_heading(FRAC_PI_2));
    poses
}

/// Checks proofs/ffi.md §5: the C firmware loop on the dense path fitted by the library
/// (`sordalen_path_fit`) at 1 kHz is the Rust run on `Planner::fit`'s path, bit for bit.
#[test]
fn the_c_loop_steps_a_dense_path_bit_for_bit() {
    let c = ticks(&run(firmware_loop(), &["dense"]));
    let fitted = planner().fit(&dense_poses(), &Fit::new()).expect("the fit");
    let rust = rust_loop(
        fitted.route.into_path().expect("a path"),
        Pose::new(0.0, 0.0, 0.0),
        1000.0,
    );
    assert_bit_identical("dense", &c, &rust);
}

/// Checks proofs/ffi.md §5: the same C loop linked against the shared library
/// (libsordalen.so) prints the static library's ticks on the corridor, byte for byte.
#[test]
fn the_shared_library_steps_as_the_static_one() {
    let shared = compile(
        "examples/firmware_loop.c",
        "firmware_loop_shared",
        false,
        true,
    );
    assert_eq!(
        run(&shared, &["corridor"]),
        run(firmware_loop(), &["corridor"])
    );
}

/// The yaw of a quaternion as the adapter forms it (sordalen_nav2.hpp's `yaw`).
fn yaw(x: f64, y: f64, z: f64, w: f64) -> f64 {
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

/// The adapter example's run in Rust: the plan fitted as `setPlan` fits it, the sequencer
/// stepped at 20 Hz at the stamps' seconds on the yaw of the pose's quaternion, the speed limit
/// set at the example's cycles, the robot moved by `Pose::advance`, to arrival.
fn rust_nav2() -> Vec<Tick> {
    let planner = planner()
        .with_eps(0.05)
        .expect("eps")
        .with_rate(20.0)
        .expect("rate");
    let mut plan: Vec<DensePose> = (0..=80)
        .map(|i| {
            let x = 0.05 * f64::from(i);
            DensePose::new(x, 0.5 * (1.0 - (PI * x / 4.0).cos()))
        })
        .collect();
    let last = plan.pop().expect("a pose");
    let goal = (0.0_f64 / 2.0).sin();
    plan.push(last.with_heading(yaw(0.0, 0.0, goal, (0.0_f64 / 2.0).cos())));
    let fitted = planner.fit(&plan, &Fit::new()).expect("the fit");
    let path = fitted.route.into_path().expect("a path");
    let mut seq = OwnedSequencer::new(path, Config::default()).expect("default settings");
    let h = 1.0 / 20.0;
    let mut q: Pose<f64> = Pose::new(0.0, 0.0, 0.0);
    let mut out = Vec::new();
    for k in 0..600 * 20_u64 {
        let limit = match k {
            100 => Some(SpeedLimit::Fraction(50.0 / 100.0)),
            200 => Some(SpeedLimit::Absolute(0.15)),
            300 => Some(SpeedLimit::None),
            _ => None,
        };
        if let Some(limit) = limit {
            seq.set_speed_limit(limit).expect("a valid limit");
        }
        let ns = k * 50_000_000;
        let seconds = (ns / 1_000_000_000) as f64 + (ns % 1_000_000_000) as f64 * 1e-9;
        let t = seconds - 0.0;
        let theta = yaw(0.0, 0.0, (q.theta / 2.0).sin(), (q.theta / 2.0).cos());
        let s = seq.step(t, &Pose::new(q.x, q.y, theta));
        out.push(Tick {
            k,
            numbers: [seconds, q.x, q.y, theta, s.command.v, s.command.omega],
            index: s.index,
            phase: SordalenPhase::from(s.phase) as i32,
        });
        q = q.advance(s.command, h);
        if seq.arrived() {
            break;
        }
    }
    out
}

/// Checks proofs/ffi.md §6: the nav2 adapter driven at 20 Hz (setPlan with a dense path,
/// computeVelocityCommands on stamped poses with quaternions, setSpeedLimit at 50 %, then
/// 0.15 m/s, then lifted) commands, at every cycle, what the Rust sequencer commands on the
/// same fitted path with the same speed limits, bit for bit, and its goal checker reports
/// arrival at the cycle the Rust sequencer arrives.
#[test]
fn the_nav2_adapter_commands_what_the_rust_sequencer_commands() {
    let program = compile("examples/nav2_adapter.cpp", "nav2_adapter", true, false);
    let cpp = ticks(&run(&program, &[]));
    assert_bit_identical("nav2 adapter", &cpp, &rust_nav2());
}

/// Checks proofs/ffi.md §1: the C test of bad inputs (ffi/tests/bad_inputs.c) passes: each bad
/// call returns its code, leaves its out-pointer, and names the argument, field, waypoint or
/// route pose in its message.
#[test]
fn the_c_test_of_bad_inputs_passes() {
    let program = compile("tests/bad_inputs.c", "bad_inputs", false, false);
    let out = run(&program, &[]);
    assert!(out.contains("bad inputs: all checks passed"), "{out}");
}
