//! `eval`: the error frame, the circle map and the point law at one pose (proofs/cli.md §7).

use anyhow::anyhow;
use serde::Serialize;

use sordalen::{Gains, Pose, circle, error_frame, law};

use crate::error::{Failure, input, other};
use crate::output::print;

/// The output of `eval`: the error frame (eqs. (2)–(3)), the circle map (eqs. (6)–(13)) and the
/// command of the point law (eqs. (14)–(15)).
#[derive(Serialize)]
pub(crate) struct Evaluation {
    xe: f64,
    ye: f64,
    theta_e: f64,
    theta_d: f64,
    a: f64,
    alpha: f64,
    b1: f64,
    b2: f64,
    v: f64,
    omega: f64,
}

pub(crate) fn eval(
    pose: Pose<f64>,
    reference: Pose<f64>,
    gamma: f64,
    k: f64,
) -> Result<(), Failure> {
    let gains = Gains::new(gamma, k).map_err(|e| {
        let flag = match e {
            sordalen::GainsError::Gamma { .. } => "--gamma",
            sordalen::GainsError::K { .. } => "--k",
        };
        input(anyhow!("{flag}: {e}"))
    })?;
    let q_e = error_frame(&pose, &reference);
    if !(q_e.x_e.is_finite() && q_e.y_e.is_finite() && q_e.theta_e.is_finite()) {
        return Err(input(anyhow!(
            "--pose, --reference: the error q_e = T(theta_r)(q - q_r) overflows \
             (x_e = {:?}, y_e = {:?}, theta_e = {:?}); the poses are too far apart",
            q_e.x_e,
            q_e.y_e,
            q_e.theta_e
        )));
    }
    let z = circle::eval(&q_e);
    let u = law::point_command(&gains, &z);
    let e = Evaluation {
        xe: q_e.x_e,
        ye: q_e.y_e,
        theta_e: q_e.theta_e,
        theta_d: z.theta_d,
        a: z.a,
        alpha: z.alpha,
        b1: z.b1,
        b2: z.b2,
        v: u.v,
        omega: u.omega,
    };
    print(&(serde_json::to_string(&e).map_err(other)? + "\n"))
}
