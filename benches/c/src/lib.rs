//! The minimal C transcription of the point law (`point_step.c`), for the benches of `sordalen`
//! only: [`c_point_step`] calls it; without a C compiler (cfg `no_c_point_step`) the crate is
//! empty and the bench skips the C side.

#[cfg(not(no_c_point_step))]
mod ffi {
    /// `struct sordalen_c_frame` of `point_step.c`.
    #[repr(C)]
    pub struct Frame {
        pub x_r: f64,
        pub y_r: f64,
        pub theta_r: f64,
        pub cos_r: f64,
        pub sin_r: f64,
    }

    /// `struct sordalen_c_command` of `point_step.c`.
    #[repr(C)]
    pub struct Command {
        pub v: f64,
        pub omega: f64,
    }

    unsafe extern "C" {
        pub fn sordalen_c_point_step(
            f: *const Frame,
            gamma: f64,
            k: f64,
            x: f64,
            y: f64,
            theta: f64,
        ) -> Command;
    }
}

/// The reference pose q_r = (x_r, y_r, θ_r) of the C point law with cos θ_r and sin θ_r computed
/// once, as `sordalen::PointLaw` holds them.
#[cfg(not(no_c_point_step))]
pub struct CFrame(ffi::Frame);

#[cfg(not(no_c_point_step))]
impl CFrame {
    /// The frame of the reference (x_r, y_r, θ_r).
    #[must_use]
    pub fn new(x_r: f64, y_r: f64, theta_r: f64) -> Self {
        let (sin_r, cos_r) = theta_r.sin_cos();
        Self(ffi::Frame {
            x_r,
            y_r,
            theta_r,
            cos_r,
            sin_r,
        })
    }
}

/// (v, ω) of eqs. (14)–(15) from the C transcription, at the pose (x, y, θ) with θ in (−π, π].
#[cfg(not(no_c_point_step))]
#[must_use]
#[inline]
pub fn c_point_step(frame: &CFrame, gamma: f64, k: f64, x: f64, y: f64, theta: f64) -> (f64, f64) {
    // SAFETY: the function reads the frame through a pointer valid for the call and only
    // computes on its scalar arguments.
    let u = unsafe { ffi::sordalen_c_point_step(&frame.0, gamma, k, x, y, theta) };
    (u.v, u.omega)
}

#[cfg(all(test, not(no_c_point_step)))]
mod tests {
    use super::*;
    use sordalen::{Pose, literal};

    /// The C step and `literal::point_law` evaluate the same formulas in a different order (the C
    /// compiler may fuse a multiply and an add): on poses in general position they agree to well
    /// within this relative distance, set far above a few ulps times the literal form's
    /// condition (about 1/β² on these poses, all with |β| ≥ 0.1 and |β| ≤ 10).
    const AGREE: f64 = 1e-10;

    #[test]
    fn c_step_is_the_literal_point_law() {
        let reference = Pose::new(0.5, -1.0, 0.3);
        let frame = CFrame::new(reference.x, reference.y, reference.theta);
        let mut checked = 0;
        for (i, x) in [-7.0, -2.5, -0.6, 0.4, 1.9, 6.0].into_iter().enumerate() {
            for (j, y) in [-5.0, -1.2, 0.3, 2.2, 8.0].into_iter().enumerate() {
                let theta = -3.0 + 0.37 * (i * 5 + j) as f64 % 6.0;
                let q = Pose::new(x, y, theta);
                let q_e = sordalen::error_frame(&q, &reference);
                let beta = q_e.y_e / q_e.x_e;
                if !(0.1..=10.0).contains(&beta.abs()) {
                    continue;
                }
                let u = literal::point_law(1.35, 4.6, &q, &reference).5;
                let (v, omega) = c_point_step(&frame, 1.35, 4.6, x, y, theta);
                let close = |c: f64, r: f64| (c - r).abs() <= AGREE * r.abs().max(1.0);
                assert!(close(v, u.v), "v at {q:?}: C {v} vs literal {}", u.v);
                assert!(
                    close(omega, u.omega),
                    "ω at {q:?}: C {omega} vs literal {}",
                    u.omega
                );
                checked += 1;
            }
        }
        assert!(checked >= 15, "only {checked} poses in general position");
    }
}
