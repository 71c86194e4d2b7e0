//! The TOML emitter: a scenario written back as a file ([`Scenario::to_waypoints_toml`]), which
//! [`Scenario::from_toml`] reads back bit for bit.

use crate::pose::Pose;
use crate::sequencer::SpeedScale;

use super::Scenario;
use super::names::{LIMITS, PROFILE_FROM, SPEED_SCALE, TERMINAL, mode_key};

impl Scenario {
    /// The scenario as a TOML text with `[[waypoints]]` in place of a route: the planned
    /// waypoints, the goal, and every other table as loaded (numbers in Rust's shortest
    /// round-trip form, so the text reads back bit for bit), without the `[robustness]` table.
    /// `Scenario::from_toml` of the text gives the same gains, configuration, start, waypoints,
    /// goal, settings and limits (proofs/cli.md §10). For a point scenario the one entry is the
    /// target.
    #[must_use]
    pub fn to_waypoints_toml(&self) -> String {
        use core::fmt::Write as _;
        let mut t = String::new();
        let c = &self.config;
        let _ = writeln!(t, "[gains]");
        let _ = writeln!(t, "gamma = {:?}", self.gains.gamma());
        let _ = writeln!(t, "k = {:?}", self.gains.k());
        let _ = writeln!(t, "lambda_start = {:?}", c.lambda_start);
        let _ = writeln!(t, "overrun = {:?}", c.overrun);
        // Each table names every value of its enum.
        let profile = PROFILE_FROM.name(c.profile_from).unwrap_or_default();
        let terminal = TERMINAL.name(c.terminal).unwrap_or_default();
        let _ = writeln!(t, "profile_from = \"{profile}\"");
        let _ = writeln!(t, "terminal = \"{terminal}\"");
        let _ = writeln!(t, "stop_speed = {:?}", c.stop_speed);
        // The default, "path", is left out, as the file without the key reads it.
        match c.speed_scale {
            SpeedScale::Path => {}
            SpeedScale::Fixed(v) => {
                let _ = writeln!(t, "speed_scale = {v:?}");
            }
            named => {
                let name = SPEED_SCALE.name(named).unwrap_or_default();
                let _ = writeln!(t, "speed_scale = \"{name}\"");
            }
        }
        let _ = writeln!(t, "\n[arrival]");
        let _ = writeln!(t, "distance = {:?}", c.arrival_distance);
        let _ = writeln!(t, "heading = {:?}", c.arrival_heading);
        if c.arrival_window != 0.0 {
            let _ = writeln!(t, "window = {:?}", c.arrival_window);
        }
        let pose = |p: &Pose<f64>| format!("[{:?}, {:?}, {:?}]", p.x, p.y, p.theta);
        let _ = writeln!(t, "\n[start]\npose = {}", pose(&self.start));
        for (i, w) in self.waypoints().iter().enumerate() {
            let _ = writeln!(t, "\n[[waypoints]] # p_{}", i + 1);
            let _ = writeln!(t, "pose = {}", pose(&w.pose));
            let _ = writeln!(t, "velocity = {:?}", w.v);
            let _ = writeln!(t, "accuracy = {:?}", w.eps);
            if w.dwell != 0.0 {
                let _ = writeln!(t, "dwell = {:?}", w.dwell);
            }
        }
        let _ = writeln!(
            t,
            "\n[[waypoints]] # p_{}, the goal\npose = {}",
            self.waypoints().len() + 1,
            pose(&self.goal())
        );
        if !self.limits.is_none() {
            let _ = writeln!(t, "\n[limits]");
            for (key, _, get) in LIMITS {
                if let Some(x) = get(&self.limits) {
                    let _ = writeln!(t, "{key} = {x:?}");
                }
            }
        }
        let (mode, step) = mode_key(self.settings.mode);
        let _ = writeln!(t, "\n[simulation]");
        let _ = writeln!(t, "duration = {:?}", self.settings.duration);
        let _ = writeln!(t, "mode = \"{mode}\"");
        let _ = writeln!(t, "step = {step:?}");
        if let Some(n) = self.settings.noise {
            let _ = writeln!(
                t,
                "noise = {{ seed = {}, position = {:?}, heading = {:?} }}",
                n.seed, n.position, n.heading
            );
        }
        t
    }
}
