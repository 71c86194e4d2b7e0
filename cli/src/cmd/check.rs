//! `check`: the validation of `simulate`, and the report of a scenario's derived quantities and
//! input bounds (proofs/cli.md §6, §8, §9).

use std::fmt::Write as _;
use std::path::Path as FsPath;

use sordalen::Limits;
use sordalen::path::Profile;
use sordalen::scenario::{Bounds, Dense, Scenario};
use sordalen::sim::Mode;

use super::pose_array;
use super::simulate::prepare;
use crate::error::{Failure, warn};
use crate::output::print;

/// A heading mismatch above this \[rad\] is reported by `check` (the corridor's are below 1e-15).
pub(crate) const HEADING_MISMATCH_TOL: f64 = 1e-9;

pub(crate) fn check(file: &FsPath) -> Result<(), Failure> {
    // The same validation, run and drawing as `simulate` (proofs/cli.md §8); nothing is written.
    let scenario = prepare(file, FsPath::new("out"))?.scenario;
    let (text, mut warnings) = check_report(&scenario, &file.display().to_string());
    warnings.extend(scenario.warnings());
    warn(&warnings);
    print(&text)
}

/// The report of `check` and its warnings (proofs/cli.md §6, proofs/sequencer.md §6). Every
/// bound it prints is the library's ([`Scenario::bounds`]), the one that [`Scenario::validate`]
/// checks: the report only prints them.
pub(crate) fn check_report(scenario: &Scenario, name: &str) -> (String, Vec<String>) {
    let gains = scenario.gains();
    let (gamma, k) = (gains.gamma(), gains.k());
    let config = scenario.config();
    let bounds = scenario.bounds();
    let mut s = String::new();
    let mut warnings = Vec::new();
    let poses = scenario.poses();
    let n = poses.len();
    let a0 = bounds.a0;
    let feedback_b2v = bounds.b2v_feedback;
    let limits = scenario.limits();
    let _ = writeln!(s, "{name}: valid");
    let _ = writeln!(
        s,
        "gains: gamma = {gamma:?} 1/s, k = {k:?} 1/s, lambda_start = {:?} 1/s, overrun = {:?} s",
        config.lambda_start, config.overrun
    );
    let Some(path) = scenario.path() else {
        let _ = writeln!(
            s,
            "point stabilisation (Section II law, eqs. (14)-(15)) to p1 = {:?}",
            pose_array(&poses[0])
        );
        let _ = writeln!(s, "a(0) = {a0:?} m");
        let _ = writeln!(
            s,
            "bounds (closed-loop.md §4): |v| <= gamma*sqrt(1+pi^2/4)*|a| = {:?}*|a| <= {:?} m/s, \
             |omega| <= gamma*sqrt(1+pi^2/4)*pi + k*pi = {:?} rad/s",
            bounds.v_per_a, bounds.v_start, bounds.omega_feedback
        );
        limited_bounds(&mut s, &limits, Some(bounds.v_start), bounds.omega_feedback);
        return (s, warnings);
    };
    let d: Vec<String> = bounds
        .legs
        .iter()
        .map(|l| format!("{:?}", l.leg.d))
        .collect();
    if let Some(dense) = scenario.dense() {
        for line in fit_lines(scenario, dense) {
            let _ = writeln!(s, "{line}");
        }
    }
    let _ = writeln!(
        s,
        "path: n = {n} poses; leg 1 from the start to p1, leg i from p(i-1) to p(i)"
    );
    let _ = writeln!(s, "d = [{}]", d.join(", "));
    let _ = writeln!(
        s,
        "leg 1 (start -> p1): law of eq. (22), a(0) = {a0:?} m\n  \
         feedback:  |v| <= {:?}*|a| <= {:?} m/s, |b2 v| <= {feedback_b2v:?} rad/s, \
         |omega| <= {:?} rad/s",
        bounds.v_per_a, bounds.v_start, bounds.omega_feedback
    );
    limited_bounds(&mut s, &limits, Some(bounds.v_start), bounds.omega_feedback);
    for leg_bounds in &bounds.legs {
        let leg = &leg_bounds.leg;
        let i = leg.index;
        let _ = write!(
            s,
            "leg {i} (p{} -> p{i}): d_{} = {:?} m, ",
            i - 1,
            i - 1,
            leg.d
        );
        if leg.dwell > 0.0 {
            let _ = write!(s, "stand-still {:?} s, ", leg.dwell);
        }
        match leg.profile {
            Profile::Cubic { tau_f } => {
                let _ = writeln!(
                    s,
                    "cubic eqs. (19)-(20) from v = {:?} to {:?} m/s, tau_f = {tau_f:?} s",
                    leg.v_prev, leg.v_next
                );
            }
            Profile::Cubics { v_mid, tau_f, .. } => {
                let _ = writeln!(
                    s,
                    "cubics from v = {:?} through {v_mid:?} to {:?} m/s, tau_f = {tau_f:?} s",
                    leg.v_prev, leg.v_next
                );
            }
            Profile::Approach => {
                let _ = writeln!(s, "from rest to rest, law of eq. (22)");
            }
            Profile::Terminal { delta, lambda } => {
                let _ = writeln!(
                    s,
                    "terminal eq. (24) from v = {:?} m/s, delta = {delta:?}, lambda = {lambda:?} 1/s",
                    leg.v_prev
                );
            }
            Profile::TerminalFromRest => {
                let _ = writeln!(s, "terminal from rest, law of eq. (22)");
            }
            Profile::Cruise { v_cruise, .. } => {
                let _ = writeln!(
                    s,
                    "terminal cruise at {v_cruise:?} m/s, then eq. (14) below |a| = {:?} m",
                    leg_bounds.cruise_handover.unwrap_or(f64::NAN)
                );
            }
        }
        if let Some(profile) = leg_bounds.profile {
            let v_max = profile.v_max;
            let _ = writeln!(
                s,
                "  profile:   |v| <= {v_max:?} m/s, |b2 v| < pi*{v_max:?}/{:?} = {:?} rad/s, \
                 |omega| < {:?} rad/s",
                leg.eps, profile.b2v, profile.omega
            );
            limited_bounds(&mut s, &limits, Some(v_max), profile.omega);
        }
        let _ = writeln!(
            s,
            "  feedback:  |v| <= {:?}*|a| ({:?} m/s at |a| = |d_{}|), |b2 v| <= {feedback_b2v:?} \
             rad/s, |omega| <= {:?} rad/s",
            bounds.v_per_a,
            leg_bounds.v_feedback,
            i - 1,
            bounds.omega_feedback
        );
        // |v| <= gamma*sqrt(1+pi^2/4)*|a| on the feedback phases has no fixed bound: |a| at the
        // phase's start depends on the trajectory.
        limited_bounds(&mut s, &limits, None, bounds.omega_feedback);
    }
    limits_line(&mut s, &limits, scenario.settings().mode, &bounds);
    for i in 1..n {
        if let Some(alpha) = path
            .heading_mismatch(i)
            .filter(|a| a.abs() > HEADING_MISMATCH_TOL)
        {
            warnings.push(format!(
                "waypoints[{i}]: heading mismatch alpha = {alpha:?} rad: theta_{i} is not the \
                 tangent of the circle through p{i} to p{}, so the arc is not invariant",
                i + 1
            ));
        }
    }
    (s, warnings)
}

/// What the fit of a dense scenario did (proofs/cli.md §11), a line each: the input, the pieces
/// of the fitted curve, the legs, the largest deviation against the tolerance, the cusps, the
/// duplicates dropped and the headings derived, each input pose named by its index and where the
/// file has it (`line L` of a CSV file, `poses[i]` of JSON). `check` prints them, `plan` writes
/// them as comments.
pub(crate) fn fit_lines(scenario: &Scenario, dense: &Dense) -> Vec<String> {
    let report = &dense.report;
    let poses = |indices: &[usize]| -> String {
        if indices.is_empty() {
            return "none".to_owned();
        }
        let named: Vec<String> = indices
            .iter()
            .map(|&i| format!("{i} ({})", dense.input.location(i)))
            .collect();
        format!("{} at input poses {}", indices.len(), named.join(", "))
    };
    let legs = scenario.waypoints().len();
    vec![
        format!(
            "fit of {}: {} input poses, {} pieces (lines and arcs), n = {} waypoints ({legs} legs \
             from p1 to p{})",
            dense.file,
            report.input,
            report.pieces,
            legs + 1,
            legs + 1
        ),
        format!(
            "fit: max deviation {:?} m from the input polyline (tolerance {:?} m), heading \
             tolerance {:?} rad",
            report.max_deviation,
            dense.fit.tolerance(),
            dense.fit.heading_tolerance()
        ),
        format!("fit: cusps: {}", poses(&report.cusps)),
        format!("fit: duplicates dropped: {}", poses(&report.duplicates)),
        format!(
            "fit: derived headings: {} of {} poses",
            report.derived_headings, report.input
        ),
    ]
}

/// The line `  limited: …` under a phase's bounds (proofs/cli.md §6): with velocity limits, |v|
/// and |ω| are bounded by the smaller of the law's bound (`v_law`, `None` where it has no fixed
/// value) and the limit, and the line says which one binds. Under an acceleration limit the
/// command may lag the law's (where the limits win over the curvature), so there only the limits
/// are claimed. Nothing without velocity limits.
pub(crate) fn limited_bounds(s: &mut String, limits: &Limits<f64>, v_law: Option<f64>, w_law: f64) {
    let lagging = limits.limits_acceleration();
    let one = |name: &str, max: Option<f64>, law: Option<f64>, unit: &str| {
        let max = max?;
        Some(match law {
            _ if lagging => format!("|{name}| <= {max:?} {unit} ({name}_max)"),
            Some(law) if law <= max => format!(
                "|{name}| <= {law:?} {unit} (the law's bound binds; {name}_max = {max:?} {unit})"
            ),
            Some(law) => format!(
                "|{name}| <= {max:?} {unit} ({name}_max binds; the law's bound is {law:?} {unit})"
            ),
            None => format!("|{name}| <= {max:?} {unit} ({name}_max binds)"),
        })
    };
    let parts: Vec<String> = [
        one("v", limits.v_max(), v_law, "m/s"),
        one("omega", limits.omega_max(), Some(w_law), "rad/s"),
    ]
    .into_iter()
    .flatten()
    .collect();
    if !parts.is_empty() {
        let note = if lagging {
            "; the law's bounds hold where the curvature is kept"
        } else {
            ""
        };
        let _ = writeln!(s, "  limited:   {}{note}", parts.join(", "));
    }
}

/// The line `limits: …` of `check` (proofs/cli.md §6): the limits of the `[limits]` table and the
/// bounds they make hard at every sample ([`Bounds::dv_per_sample`],
/// [`Bounds::domega_per_sample`]); nothing without limits.
pub(crate) fn limits_line(s: &mut String, limits: &Limits<f64>, mode: Mode, bounds: &Bounds) {
    if limits.is_none() {
        return;
    }
    let mut hard = Vec::new();
    if let Some(v) = limits.v_max() {
        hard.push(format!("|v| <= v_max = {v:?} m/s"));
    }
    if let Some(w) = limits.omega_max() {
        hard.push(format!("|omega| <= omega_max = {w:?} rad/s"));
    }
    if let Mode::Sampled { period } = mode {
        if let (Some(a), Some(dv)) = (limits.accel_max(), bounds.dv_per_sample) {
            hard.push(format!(
                "|dv| <= accel_max*h = {a:?}*{period:?} = {dv:?} m/s"
            ));
        }
        if let (Some(al), Some(dw)) = (limits.alpha_max(), bounds.domega_per_sample) {
            hard.push(format!(
                "|d omega| <= alpha_max*h = {al:?}*{period:?} = {dw:?} rad/s"
            ));
        }
    }
    let _ = writeln!(
        s,
        "limits (proofs/limits.md): at every sample {}; where a limit binds the command is the \
         law's scaled by one factor s, which keeps its curvature (where an acceleration limit \
         and the curvature conflict, the limits win), and the controller's clock advances by \
         s*dt",
        hard.join(", ")
    );
}
