//! `Sequencer`: the Section III path-following controller on a path it owns, stepped from
//! Python at the samples of a loop, and `StepResult`, what one step decided.

use pyo3::prelude::*;

use sordalen::OwnedSequencer;
use sordalen::limits::SpeedLimit;
use sordalen::sequencer::Config;

use crate::errors::{error, field_error};
use crate::types::{Limits, Path, PoseArg, pose_tuple};

/// What one step of the sequencer decided: the command (v, omega) to hold until the next
/// sample, the 1-based index I of p_I after this step's switch, the phase (its name: "Start",
/// "StandStill", "Transit", "Overrun", "Feedback", "Approach", "Terminal", "Align", "Arrived"),
/// the arc length a and heading error alpha about p_I that the command used, why the index
/// advanced ("Reached", "Crossed", or None), and the limits' time scale s (1 without limits).
#[pyclass(module = "sordalen", frozen, get_all, eq)]
#[derive(Debug, Clone, PartialEq)]
pub struct StepResult {
    pub v: f64,
    pub omega: f64,
    pub index: usize,
    pub phase: &'static str,
    pub a: f64,
    pub alpha: f64,
    pub switch: Option<&'static str>,
    pub scale: f64,
}

#[pymethods]
impl StepResult {
    /// The command as (v, omega).
    #[getter]
    fn command(&self) -> (f64, f64) {
        (self.v, self.omega)
    }

    fn __repr__(&self) -> String {
        format!(
            "StepResult(v={:?}, omega={:?}, index={}, phase={:?}, a={:?}, alpha={:?}, switch={}, scale={:?})",
            self.v,
            self.omega,
            self.index,
            self.phase,
            self.a,
            self.alpha,
            self.switch
                .map_or_else(|| "None".to_owned(), |s| format!("{s:?}")),
            self.scale
        )
    }
}

/// The name of a phase, as the command line's trajectory.csv writes it.
pub fn phase_name(phase: sordalen::Phase) -> &'static str {
    use sordalen::Phase as P;
    match phase {
        P::Start => "Start",
        P::StandStill => "StandStill",
        P::Transit => "Transit",
        P::Overrun => "Overrun",
        P::Feedback => "Feedback",
        P::Approach => "Approach",
        P::Terminal => "Terminal",
        P::Align => "Align",
        P::Arrived => "Arrived",
    }
}

/// The phases in the order of their codes in `simulate`'s `phase` array.
pub const PHASES: [sordalen::Phase; 9] = {
    use sordalen::Phase as P;
    [
        P::Start,
        P::StandStill,
        P::Transit,
        P::Overrun,
        P::Feedback,
        P::Approach,
        P::Terminal,
        P::Align,
        P::Arrived,
    ]
};

/// The code of a phase: its position in [`PHASES`].
pub fn phase_code(phase: sordalen::Phase) -> u8 {
    PHASES.iter().position(|&p| p == phase).unwrap_or(0) as u8
}

/// The Section III sequencer on a path it owns. Call `step(t, pose)` at every sample with the
/// time [s] and the measured pose, and hold the returned command until the next sample.
/// `paper=True` gives the printed rules (`Config::paper()`); `limits` the actuator limits
/// (time scaling that keeps the curvature); `arrival=(distance, heading)` the arrival
/// tolerances [m, rad] (default 1.5e-8).
#[pyclass(module = "sordalen")]
pub struct Sequencer {
    inner: OwnedSequencer<f64>,
}

#[pymethods]
impl Sequencer {
    #[new]
    #[pyo3(signature = (path, *, paper=false, limits=None, arrival=None))]
    fn new(
        path: Path,
        paper: bool,
        limits: Option<Limits>,
        arrival: Option<(f64, f64)>,
    ) -> PyResult<Self> {
        let mut config = if paper {
            Config::paper()
        } else {
            Config::default()
        };
        if let Some((distance, heading)) = arrival {
            config.arrival_distance = distance;
            config.arrival_heading = heading;
        }
        let seq = OwnedSequencer::new(path.inner, config).map_err(|e| field_error("config", e))?;
        let seq = match limits {
            Some(l) => seq.with_limits(l.inner),
            None => seq,
        };
        Ok(Self { inner: seq })
    }

    /// One sample: the time t [s] and the measured pose (x, y, theta) in, the step out. Never
    /// raises on finite input.
    fn step(&mut self, t: f64, pose: PoseArg) -> StepResult {
        let s = self.inner.step(t, &pose.0);
        StepResult {
            v: s.command.v,
            omega: s.command.omega,
            index: s.index,
            phase: phase_name(s.phase),
            a: s.a,
            alpha: s.alpha,
            switch: s.switch.map(|w| match w {
                sordalen::controller::Switch::Reached => "Reached",
                sordalen::controller::Switch::Crossed => "Crossed",
            }),
            scale: s.scale,
        }
    }

    /// Whether it has arrived at p_n (latched: the command is zero from then on, until
    /// `reengage`).
    #[getter]
    fn arrived(&self) -> bool {
        self.inner.arrived()
    }

    /// Drive again from time t [s] after arrival: a cart pushed away is brought back.
    fn reengage(&mut self, t: f64) {
        self.inner.reengage(t);
    }

    /// A speed limit that can change while running, blended in without a jump:
    /// `absolute=c` (|v| <= c [m/s], omega scaled with v, so the curvature is kept),
    /// `fraction=p` (every speed and turn rate times p in (0, 1]), or neither (no speed limit).
    /// It acts in `step` (sampled use). Raises `SordalenError` on a value out of range or on both
    /// given.
    #[pyo3(signature = (*, absolute=None, fraction=None))]
    fn set_speed_limit(&mut self, absolute: Option<f64>, fraction: Option<f64>) -> PyResult<()> {
        let limit = match (absolute, fraction) {
            (None, None) => SpeedLimit::None,
            (Some(c), None) => SpeedLimit::Absolute(c),
            (None, Some(p)) => SpeedLimit::Fraction(p),
            (Some(_), Some(_)) => {
                return Err(field_error(
                    "speed limit",
                    "give absolute or fraction, not both",
                ));
            }
        };
        self.inner.set_speed_limit(limit).map_err(error)
    }

    /// The speed limit in force or being blended in: ("none", None), ("absolute", c) or
    /// ("fraction", p).
    #[getter]
    fn speed_limit(&self) -> (&'static str, Option<f64>) {
        match self.inner.speed_limit() {
            SpeedLimit::None => ("none", None),
            SpeedLimit::Absolute(c) => ("absolute", Some(c)),
            SpeedLimit::Fraction(p) => ("fraction", Some(p)),
        }
    }

    /// I, the 1-based index of the current point of attraction p_I.
    #[getter]
    fn index(&self) -> usize {
        self.inner.index()
    }

    /// The phase as of the last step, by name.
    #[getter]
    fn phase(&self) -> &'static str {
        phase_name(self.inner.phase())
    }

    /// The current point of attraction p_I as (x, y, theta).
    #[getter]
    fn target(&self) -> (f64, f64, f64) {
        pose_tuple(&self.inner.target())
    }

    /// The path it follows.
    #[getter]
    fn path(&self) -> Path {
        Path {
            inner: self.inner.path().clone(),
        }
    }

    /// The arrival distance in use [m] (never below the float grid's floor at p_n).
    #[getter]
    fn arrival_distance(&self) -> f64 {
        self.inner.arrival_distance()
    }

    /// The speed scale V in use [m/s], if any (proofs/profiles.md §10).
    #[getter]
    fn speed_scale(&self) -> Option<f64> {
        self.inner.speed_scale()
    }

    fn __repr__(&self) -> String {
        format!(
            "Sequencer(index={}, phase={:?}, arrived={})",
            self.inner.index(),
            phase_name(self.inner.phase()),
            if self.inner.arrived() {
                "True"
            } else {
                "False"
            }
        )
    }
}
