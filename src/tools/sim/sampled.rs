//! The sampled mode: a zero-order hold at the period h, the controller stepped at every sample
//! ([`Controller::step`]) and eq. (1) solved exactly between samples ([`Pose::advance`]).

use crate::controller::Controller;
use crate::pose::Pose;
use crate::sequencer::Phase;

use super::{Measurement, Noise, Outcome, RESERVE, Sample, SwitchRecord};

/// The sampled run of `ctl` from `start` (proofs/simulator.md §3): at t_k = min(kh, duration) the
/// controller steps on the pose measured then (under `noise`, [`Measurement`]) and its command is
/// held until t_{k+1}.
pub(super) fn sampled<C: Controller<f64>>(
    ctl: &mut C,
    start: Pose<f64>,
    duration: f64,
    h: f64,
    noise: Option<Noise>,
) -> Outcome {
    let steps = (duration / h).ceil() as usize;
    let mut out = Outcome {
        samples: Vec::with_capacity(steps.min(RESERVE) + 1),
        switches: Vec::new(),
        arrival_time: None,
        arrival_measured: None,
    };
    let mut sensor = noise.map(Measurement::new);
    let mut q = start;
    let mut v_prev = 0.0;
    for k in 0..=steps {
        let t = (k as f64 * h).min(duration);
        let measured = sensor.as_mut().map_or(q, |m| m.measure(&q));
        let step = ctl.step(t, &measured);
        let (command, index, phase) = (step.command, step.index, step.phase);
        if step.switch.is_some() {
            out.switches.push(SwitchRecord {
                t,
                to_index: index,
                v_before: v_prev,
                v_after: command.v,
                pose: q,
            });
        }
        if phase == Phase::Arrived && out.arrival_time.is_none() {
            out.arrival_time = Some(t);
            out.arrival_measured = Some(ctl.arrival_pose().unwrap_or(measured));
        }
        out.samples.push(Sample {
            t,
            clock: ctl.clock(t),
            pose: q,
            command,
            scale: step.scale,
            curvature_kept: step.curvature_kept,
            index,
            phase,
        });
        v_prev = command.v;
        if k < steps {
            let dt = ((k + 1) as f64 * h).min(duration) - t;
            q = q.advance(command, dt);
        }
    }
    out
}
