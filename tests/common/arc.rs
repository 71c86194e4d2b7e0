//! The nominal arc of a leg (tests/path_following.rs, tests/route.rs).

use sordalen::{Pose, error_frame};

/// The distance [m] from the cart `q` to the nominal arc of leg i: the arc, from p_{i−1} (`prev`)
/// to p_i (`target`), of the circle of p_i's family (eq. (5)) through p_{i−1}; `d` = d_{i−1}.
///
/// In p_i's frame the circle is tangent to the x axis at the origin with curvature
/// κ = 2y₀/ρ₀² ((x₀, y₀) = p_{i−1}; κ = 0 for the straight leg y₀ = 0); its points are
/// (sin κs/κ, (1 − cos κs)/κ) at the arc length s, which is the a of the circle map, so the arc is
/// s between d and 0. The nearest point of the whole circle to q = (x, y) has
/// s* = atan2(κx, 1 − κy)/κ (the angle about the centre (0, 1/κ)); if s* lies on the arc the
/// distance is the radial one, ||q − c| − 1/|κ|| = |κρ² − 2y|/(|(κx, κy − 1)| + 1) (no
/// cancellation as κ → 0, where it is |y|), otherwise the nearer end point's.
pub fn distance_to_arc(q: &Pose<f64>, prev: &Pose<f64>, target: &Pose<f64>, d: f64) -> f64 {
    let p0 = error_frame(prev, target);
    let (x0, y0) = (p0.x_e, p0.y_e);
    let kappa = 2.0 * y0 / (x0 * x0 + y0 * y0);
    let e = error_frame(q, target);
    let (x, y) = (e.x_e, e.y_e);
    let s = if kappa == 0.0 {
        x
    } else {
        (kappa * x).atan2(1.0 - kappa * y) / kappa
    };
    if s >= d.min(0.0) && s <= d.max(0.0) {
        let w = (kappa * x).hypot(kappa * y - 1.0);
        (kappa * (x * x + y * y) - 2.0 * y).abs() / (w + 1.0)
    } else {
        (x - x0).hypot(y - y0).min(x.hypot(y))
    }
}
