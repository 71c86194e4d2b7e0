//! The planner and its settings: the turning radius, the cruise speed, the gains, the limits
//! and the documented defaults, the speed and length caps derived from them, and the two curve
//! families a route is planned with (Dubins and Reeds–Shepp).

use super::fit::{DensePose, Fit, Fitted};
use super::{
    DEFAULT_EPS_PER_RADIUS, DEFAULT_MAX_ANGLE, DEFAULT_MIN_LEG_TIME, DEFAULT_RATE,
    RESOLUTION_MARGIN, Route, RouteError, RoutePose, Segment, SegmentKind, reeds_shepp,
};
use crate::law::Gains;
use crate::limits::Limits;
use crate::pose::{sinc, wrap_angle};

/// Turns routes into validated paths: the minimum turning radius, the cruise speed, the gains
/// the path is validated for, and the documented defaults of the other choices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    pub(super) r_min: f64,
    pub(super) v_cruise: f64,
    pub(super) gains: Gains<f64>,
    pub(super) omega_max: Option<f64>,
    pub(super) max_angle: f64,
    pub(super) eps: f64,
    pub(super) dwell: f64,
    pub(super) min_leg_time: f64,
    pub(super) rate: f64,
    pub(super) a_lat: Option<f64>,
    pub(super) a_max: Option<f64>,
    pub(super) alpha_max: Option<f64>,
}

/// `Ok` if the setting `field` = `value` is finite and `ok` (in `range`), else
/// [`RouteError::Setting`]: the crate's one range check, [`crate::real::check`].
pub(super) fn setting(
    field: &'static str,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<(), RouteError> {
    crate::real::check(field, value, ok, range)
        .map(|_| ())
        .map_err(|e| RouteError::Setting {
            field: e.field,
            value: e.value,
            range: e.range,
        })
}

/// Checks r_min, v_cruise and γ against the ranges a route is planned for
/// ([`Planner::SCALE_MIN`], [`Planner::RADIUS_MAX`], [`Planner::SCALE_MAX`]): r_min in
/// \[1e-2, 1e13\] m, v_cruise ≥ 1e-2 m/s, γ in \[1e-2, 10\] s⁻¹ ([`Planner::GAIN_MAX`];
/// proofs/route.md §9).
fn planned_scales(r_min: f64, v_cruise: f64, gains: Gains<f64>) -> Result<(), RouteError> {
    setting(
        "r_min",
        r_min,
        (Planner::SCALE_MIN..=Planner::RADIUS_MAX).contains(&r_min),
        "in [1e-2, 1e13]",
    )?;
    setting(
        "v_cruise",
        v_cruise,
        v_cruise >= Planner::SCALE_MIN,
        ">= 1e-2",
    )?;
    let gamma = gains.gamma();
    setting(
        "gamma",
        gamma,
        (Planner::SCALE_MIN..=Planner::GAIN_MAX).contains(&gamma),
        "in [1e-2, 10]",
    )
}

/// Checks a rate or acceleration cap `field` = `value` against its range: ≥
/// [`Planner::SCALE_MIN`] (proofs/route.md §9).
fn planned_cap(field: &'static str, value: f64) -> Result<(), RouteError> {
    setting(field, value, value >= Planner::SCALE_MIN, ">= 1e-2")
}

impl Planner {
    /// The least r_min \[m\], v_cruise, v_max \[m/s\], γ \[s⁻¹\], ω_max \[rad/s\], a_lat,
    /// a_max \[m/s²\] and α_max \[rad/s²\] a route is planned for, 1e-2 (a subnormal γ
    /// underflowed the terminal speed γ|d|/2): below it the speeds and the terminal
    /// leg's length (≈ 2v/γ) come near the round-off of the coordinates or underflow, and the
    /// planned waypoints could fail `Path::new` (proofs/route.md §1, §9).
    pub const SCALE_MIN: f64 = 1e-2;

    /// The largest r_min \[m\] for which the planned path is claimed to validate, 1e2
    /// (proofs/route.md §1, §9, N5).
    pub const SCALE_MAX: f64 = 1e2;

    /// The largest γ \[s⁻¹\] a route is planned for, 10: the terminal leg is about 2v/γ long
    /// and v can be as low as a_max/γ, so that a larger γ makes it shorter than the planner's
    /// tolerance of 1e-9·r_min on the curve (proofs/route.md §9).
    pub const GAIN_MAX: f64 = 10.0;

    /// The largest r_min \[m\] a route is planned for, 1e13 (proofs/route.md §9). That the
    /// planned path validates is claimed for r_min ≤ [`Planner::SCALE_MAX`] only: above it a
    /// route can fail `Path::new` (`RouteError::Invalid`, proofs/route.md N5).
    pub const RADIUS_MAX: f64 = 1e13;

    /// The least accuracy ε \[m\] a route is planned for, 1e-4 (the default r_min/100 is at least
    /// 1e-4 m; proofs/route.md §9).
    pub const EPS_MIN: f64 = 1e-4;

    /// The largest maximum arc leg angle Δ_max \[rad\], 0.95π: on an arc leg of angle near π the
    /// frame coordinate x = R sin Δ that gives the leg its direction is below the round-off of
    /// the positions, and the leg could fail `Path::new` (proofs/route.md §1, §9).
    pub const MAX_ANGLE_MAX: f64 = 0.95 * core::f64::consts::PI;

    /// The least controller rate \[Hz\] a route is planned for, 10 Hz (proofs/route.md §9).
    pub const RATE_MIN: f64 = 10.0;

    /// A planner for the turning radius `r_min` \[m\] > 0 and the cruise speed `v_cruise` \[m/s\] > 0,
    /// validating for `gains`; no angular-rate limit, Δ_max = π/2, ε = r_min/100, a shortest leg
    /// time of 0.1 s, no stand-still at stops, legs resolved for a 1 kHz controller
    /// ([`DEFAULT_RATE`]). [`Planner::dubins`] and [`Planner::reeds_shepp`] refuse r_min outside
    /// \[1e-2, 1e13\] m, v_cruise below 1e-2 m/s and γ outside \[1e-2, 10\] s⁻¹
    /// ([`Planner::SCALE_MIN`], [`Planner::RADIUS_MAX`], [`Planner::GAIN_MAX`];
    /// `RouteError::Setting`): at such scales
    /// the planned waypoints failed `Path::new` (proofs/route.md §9); for r_min above
    /// [`Planner::SCALE_MAX`] = 1e2 m they still can (N5). A fit ([`Planner::fit`]) does not
    /// check them.
    pub fn new(r_min: f64, v_cruise: f64, gains: Gains<f64>) -> Result<Self, RouteError> {
        setting("r_min", r_min, r_min > 0.0, "> 0")?;
        setting("v_cruise", v_cruise, v_cruise > 0.0, "> 0")?;
        Ok(Self {
            r_min,
            v_cruise,
            gains,
            omega_max: None,
            max_angle: DEFAULT_MAX_ANGLE,
            eps: DEFAULT_EPS_PER_RADIUS * r_min,
            dwell: 0.0,
            min_leg_time: DEFAULT_MIN_LEG_TIME,
            rate: DEFAULT_RATE,
            a_lat: None,
            a_max: None,
            alpha_max: None,
        })
    }

    /// The same planner with the angular-rate limit `omega_max` \[rad/s\] ≥ 1e-2
    /// ([`Planner::SCALE_MIN`]): a leg on an arc of radius R is driven at |v| ≤ ω_max·R.
    pub fn with_omega_max(self, omega_max: f64) -> Result<Self, RouteError> {
        setting("omega_max", omega_max, omega_max > 0.0, "> 0")?;
        planned_cap("omega_max", omega_max)?;
        Ok(Self {
            omega_max: Some(omega_max),
            ..self
        })
    }

    /// The same planner for the limits of `limits`: the cruise speed lowered to v_max, and ω_max
    /// (a leg on an arc of radius R at |v| ≤ ω_max·R) taken from the limits where they set it
    /// (proofs/route.md §10); the acceleration limits a_max and α_max, where they set them, cap
    /// the speeds so that the legs' speed laws need at most (1 − [`ACCEL_MARGIN`])·a on the
    /// nominal path, a = min(a_max, α_max·R) on a leg whose arcs have radii ≥ R
    /// (proofs/route.md §12). Without acceleration limits the route is the one planned without
    /// them, bit for bit. Give the same limits to `Sequencer::with_limits`. Limits below
    /// [`Planner::SCALE_MIN`] (v_max, ω_max, a_max, α_max < 1e-2) are refused
    /// (`RouteError::Setting` naming the limit; proofs/route.md §9).
    ///
    /// [`ACCEL_MARGIN`]: super::ACCEL_MARGIN
    pub fn with_limits(self, limits: &Limits<f64>) -> Result<Self, RouteError> {
        for (field, value) in [
            ("v_max", limits.v_max()),
            ("accel_max", limits.accel_max()),
            ("alpha_max", limits.alpha_max()),
        ] {
            if let Some(value) = value {
                planned_cap(field, value)?;
            }
        }
        let mut planner = self;
        if let Some(v_max) = limits.v_max() {
            // Finite and > 0: `Limits` holds no other value (`Limits::with_v_max`).
            planner.v_cruise = planner.v_cruise.min(v_max);
        }
        // Finite and > 0 where set (`Limits::with_accel_max`, `Limits::with_alpha_max`).
        if limits.accel_max().is_some() {
            planner.a_max = limits.accel_max();
        }
        if limits.alpha_max().is_some() {
            planner.alpha_max = limits.alpha_max();
        }
        match limits.omega_max() {
            Some(w) => planner.with_omega_max(w),
            None => Ok(planner),
        }
    }

    /// The same planner with the maximum arc leg angle `max_angle` \[rad\] in (0, 0.95π]
    /// ([`Planner::MAX_ANGLE_MAX`]).
    pub fn with_max_angle(self, max_angle: f64) -> Result<Self, RouteError> {
        setting(
            "max_angle",
            max_angle,
            max_angle > 0.0 && max_angle < core::f64::consts::PI,
            "in (0, pi)",
        )?;
        setting(
            "max_angle",
            max_angle,
            max_angle <= Self::MAX_ANGLE_MAX,
            "in (0, 0.95*pi]",
        )?;
        Ok(Self { max_angle, ..self })
    }

    /// The same planner with the accuracy `eps` \[m\] ≥ 1e-4 ([`Planner::EPS_MIN`]; an upper
    /// bound: short legs get less).
    pub fn with_eps(self, eps: f64) -> Result<Self, RouteError> {
        setting("eps", eps, eps > 0.0, "> 0")?;
        setting("eps", eps, eps >= Self::EPS_MIN, ">= 1e-4")?;
        Ok(Self { eps, ..self })
    }

    /// The same planner with a stand-still of `dwell` \[s\] ≥ 0 at every stop (p_1, cusps, route
    /// poses of speed 0) except the goal.
    pub fn with_stop_dwell(self, dwell: f64) -> Result<Self, RouteError> {
        setting("dwell", dwell, dwell >= 0.0, ">= 0")?;
        Ok(Self { dwell, ..self })
    }

    /// The same planner with the shortest leg time `min_leg_time` \[s\] ≥ 0 (0: none): the speeds
    /// at both ends of a leg of arc length ℓ are at most ℓ/`min_leg_time`, so that its cubic profile
    /// lasts τ_f ≥ `min_leg_time`.
    pub fn with_min_leg_time(self, min_leg_time: f64) -> Result<Self, RouteError> {
        setting("min_leg_time", min_leg_time, min_leg_time >= 0.0, ">= 0")?;
        Ok(Self {
            min_leg_time,
            ..self
        })
    }

    /// The shortest leg time \[s\].
    #[must_use]
    pub fn min_leg_time(&self) -> f64 {
        self.min_leg_time
    }

    /// The same planner resolving its legs for the controller rate `rate` = 1/h \[Hz\] > 0 (default
    /// [`DEFAULT_RATE`], 1 kHz; proofs/route.md §11): every waypoint p_i after p_1 gets
    /// h·max(|v_{i−1}|, |v_i|) ≤ ε_i/2, the continuous run's step check at step h; pieces shorter
    /// than [`Planner::resolution_length`] are merged into a neighbour driven the same way, and a
    /// route pose whose curve is shorter is merged into its neighbour ([`Route::merges`]).
    ///
    /// The rate must be at least [`Planner::RATE_MIN`] = 10 Hz (`RouteError::Setting`; below it
    /// the resolved speed (1 − μ)ε/(2h) comes near underflow, proofs/route.md §9).
    pub fn with_rate(self, rate: f64) -> Result<Self, RouteError> {
        setting("rate", rate, rate > 0.0, "> 0")?;
        setting("rate", rate, rate >= Self::RATE_MIN, ">= 10")?;
        Ok(Self { rate, ..self })
    }

    /// The rate 1/h \[Hz\] the legs are resolved for.
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The period h = 1/rate \[s\].
    #[must_use]
    pub fn period(&self) -> f64 {
        1.0 / self.rate
    }

    /// The highest speed of a planned route \[m/s\]: min(v_cruise, (1 − margin)·ε/(2h)), so that
    /// h·|v| ≤ ε/2 ([`RESOLUTION_MARGIN`]).
    #[must_use]
    pub fn top_speed(&self) -> f64 {
        self.v_cruise.min(self.resolved_speed(self.eps))
    }

    /// The highest speed (1 − margin)·ε/(2h) \[m/s\] at which a waypoint of accuracy `eps` \[m\] is
    /// resolved at the planner's rate, h·|v| ≤ ε/2 ([`RESOLUTION_MARGIN`], proofs/route.md §11):
    /// the cap of [`Planner::top_speed`], of the brakes and of the slowed waypoints.
    pub(super) fn resolved_speed(&self, eps: f64) -> f64 {
        eps / (2.0 * self.period()) * (1.0 - RESOLUTION_MARGIN)
    }

    /// The shortest leg time the speeds are capped by \[s\]: max(T_min, (1 + margin)·2h/c), so
    /// that on a leg of length ℓ the end speeds are at most ℓ/T ≤ c·ℓ/(2h) ([`Planner::leg_fraction`]).
    #[must_use]
    pub fn leg_time(&self) -> f64 {
        self.min_leg_time
            .max(2.0 * self.period() / self.leg_fraction() * (1.0 + RESOLUTION_MARGIN))
    }

    /// The resolution length ℓ_res = (1 + margin)·2h·v_top/c \[m\] (v_top = [`Planner::top_speed`],
    /// c = [`Planner::leg_fraction`]): a leg at least this long has ε ≥ 2h·v_top at both its ends
    /// as far as its own length goes, so a neighbour at any speed is resolved; shorter pieces are
    /// merged (proofs/route.md §11).
    #[must_use]
    pub fn resolution_length(&self) -> f64 {
        2.0 * self.period() * self.top_speed() / self.leg_fraction() * (1.0 + RESOLUTION_MARGIN)
    }

    /// r_min \[m\].
    #[must_use]
    pub fn r_min(&self) -> f64 {
        self.r_min
    }

    /// v_cruise \[m/s\].
    #[must_use]
    pub fn v_cruise(&self) -> f64 {
        self.v_cruise
    }

    /// The gains the planned paths are validated for.
    #[must_use]
    pub fn gains(&self) -> Gains<f64> {
        self.gains
    }

    /// ω_max \[rad/s\], if set.
    #[must_use]
    pub fn omega_max(&self) -> Option<f64> {
        self.omega_max
    }

    /// Δ_max \[rad\].
    #[must_use]
    pub fn max_angle(&self) -> f64 {
        self.max_angle
    }

    /// The accuracy bound ε \[m\].
    #[must_use]
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// The stand-still time at stops \[s\].
    #[must_use]
    pub fn stop_dwell(&self) -> f64 {
        self.dwell
    }

    /// c = sinc(Δ_max)/8: ε_i ≤ c times the arc length of either leg at p_i (1/(4π) for
    /// Δ_max = π/2).
    #[must_use]
    pub fn leg_fraction(&self) -> f64 {
        0.125 * sinc(self.max_angle)
    }

    /// The cap on |v| for a leg on `seg`: on an arc of radius R, ω_max·R where ω_max is set and
    /// √(a_lat·R) where the lateral-acceleration cap is set (proofs/fit.md §7); +∞ on a line or
    /// where neither is set.
    pub(super) fn cap(&self, seg: &Segment) -> f64 {
        if seg.kind == SegmentKind::Straight {
            return f64::INFINITY;
        }
        let turn = match self.omega_max {
            None => f64::INFINITY,
            Some(w) => w * seg.radius,
        };
        match self.a_lat {
            None => turn,
            Some(a) => turn.min((a * seg.radius).sqrt()),
        }
    }

    /// The same planner with the lateral-acceleration cap `a_lat` \[m/s²\] ≥ 1e-2
    /// ([`Planner::SCALE_MIN`]): a leg on an arc of radius R is driven at |v| ≤ √(a_lat·R), so
    /// that v²/R ≤ a_lat (proofs/fit.md §7).
    pub fn with_lateral_accel(self, a_lat: f64) -> Result<Self, RouteError> {
        setting("a_lat", a_lat, a_lat > 0.0, "> 0")?;
        planned_cap("a_lat", a_lat)?;
        Ok(Self {
            a_lat: Some(a_lat),
            ..self
        })
    }

    /// The acceleration limit a_max \[m/s²\] the speeds are planned for, if set
    /// ([`Planner::with_limits`], proofs/route.md §12).
    #[must_use]
    pub fn accel_max(&self) -> Option<f64> {
        self.a_max
    }

    /// The angular-acceleration limit α_max \[rad/s²\] the speeds are planned for, if set
    /// ([`Planner::with_limits`], proofs/route.md §12).
    #[must_use]
    pub fn alpha_max(&self) -> Option<f64> {
        self.alpha_max
    }

    /// The acceleration a \[m/s²\] a leg over the segments `segs` is planned for:
    /// min(a_max, α_max·R) with R the least radius of its arcs (on an arc ω = κv, so |ω̇| = |v̇|/R),
    /// +∞ for a limit that is not set (proofs/route.md §12).
    pub(super) fn accel_cap<'s>(&self, segs: impl Iterator<Item = &'s Segment>) -> f64 {
        let a = self.a_max.unwrap_or(f64::INFINITY);
        match self.alpha_max {
            None => a,
            Some(alpha) => segs
                .filter(|s| s.kind != SegmentKind::Straight)
                .fold(a, |a, s| a.min(alpha * s.radius)),
        }
    }

    /// The lateral-acceleration cap a_lat \[m/s²\], if set.
    #[must_use]
    pub fn lateral_accel(&self) -> Option<f64> {
        self.a_lat
    }

    /// The dense poses fitted with lines and arcs of radius ≥ r_min (the planner's r_min is the
    /// curvature cap 1/r_min), then cut into legs with speeds exactly as every route is
    /// (proofs/fit.md). The curve starts at the first pose exactly and ends at the last pose's
    /// position exactly, with the curve's tangent as the goal heading; the Hausdorff distance
    /// between it and the input polyline (duplicates dropped) is at most `fit.tolerance()`.
    ///
    /// ```
    /// use sordalen::route::{DensePose, Fit, Planner};
    /// use sordalen::Gains;
    /// let planner = Planner::new(0.5, 0.4, Gains::new(2.0, 2.0)?)?;
    /// // A quarter circle of radius 2 m, a pose every 2 cm, no headings.
    /// let poses: Vec<DensePose> = (0..=157)
    ///     .map(|i| {
    ///         let a = i as f64 * 0.01;
    ///         DensePose::new(2.0 * a.sin(), 2.0 - 2.0 * a.cos())
    ///     })
    ///     .collect();
    /// let fitted = planner.fit(&poses, &Fit::new())?;
    /// assert!(fitted.report.max_deviation <= 0.01);
    /// assert!(fitted.report.pieces <= 2);
    /// fitted.route.path()?;
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn fit(&self, poses: &[DensePose], fit: &Fit) -> Result<Fitted, RouteError> {
        super::fit::run(self, poses, fit)
    }

    /// The shortest forward-only (Dubins) route through `route`; settings outside the planned
    /// ranges ([`Planner::new`]) are refused (`RouteError::Setting`).
    ///
    /// ```
    /// use sordalen::route::Planner;
    /// use sordalen::{Gains, Pose};
    /// let planner = Planner::new(1.0, 0.5, Gains::new(2.0, 2.0)?)?;
    /// let route = planner.dubins(&[Pose::new(0.0, 0.0, 0.0), Pose::new(0.0, 2.0, 3.14159)])?;
    /// assert!((route.length() - core::f64::consts::PI).abs() < 1e-4); // a half circle
    /// assert!(route.path()?.len() >= 3); // cut into legs of at most π/2
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn dubins<P: Into<RoutePose> + Copy>(&self, route: &[P]) -> Result<Route, RouteError> {
        planned_scales(self.r_min, self.v_cruise, self.gains)?;
        self.plan(route, |index, q0, q1| {
            let from = dubins_paths::f64::PosRot::from_floats(q0.x, q0.y, q0.theta);
            let to = dubins_paths::f64::PosRot::from_floats(q1.x, q1.y, q1.theta);
            let path = dubins_paths::f64::DubinsPath::shortest_from(from, to, self.r_min)
                .map_err(|_| RouteError::NoPath { index })?;
            let kinds = path.path_type.to_segment_types().map(|k| match k {
                dubins_paths::SegmentType::L => SegmentKind::Left,
                dubins_paths::SegmentType::S => SegmentKind::Straight,
                dubins_paths::SegmentType::R => SegmentKind::Right,
            });
            Ok((0..3).map(|i| (kinds[i], path.segment_length(i))).collect())
        })
    }

    /// The shortest forwards-and-reversing (Reeds–Shepp) route through `route`; settings outside
    /// the planned ranges ([`Planner::new`]) are refused (`RouteError::Setting`).
    pub fn reeds_shepp<P: Into<RoutePose> + Copy>(&self, route: &[P]) -> Result<Route, RouteError> {
        planned_scales(self.r_min, self.v_cruise, self.gains)?;
        self.plan(route, |index, q0, q1| {
            let (sin, cos) = q0.theta.sin_cos();
            let (dx, dy) = (q1.x - q0.x, q1.y - q0.y);
            let x = (cos * dx + sin * dy) / self.r_min;
            let y = (cos * dy - sin * dx) / self.r_min;
            let phi = wrap_angle(q1.theta - q0.theta);
            let word = reeds_shepp::shortest(x, y, phi).ok_or(RouteError::NoPath { index })?;
            Ok((0..word.len)
                .map(|i| (word.kinds[i], word.lengths[i] * self.r_min))
                .collect())
        })
    }

    /// Checks the route poses before planning: at least two, finite coordinates, speeds finite and
    /// ≥ 0, and 0 or unset at q_0 and q_m ([`RouteError`] names the first that fails).
    pub(super) fn check(&self, route: &[RoutePose]) -> Result<(), RouteError> {
        if route.len() < 2 {
            return Err(RouteError::TooFewPoses { count: route.len() });
        }
        let m = route.len() - 1;
        for (index, r) in route.iter().enumerate() {
            for (field, value) in [("x", r.pose.x), ("y", r.pose.y), ("theta", r.pose.theta)] {
                if !value.is_finite() {
                    return Err(RouteError::NonFinite {
                        index,
                        field,
                        value,
                    });
                }
            }
            if let Some(speed) = r.speed {
                if !(speed.is_finite() && speed >= 0.0) {
                    return Err(RouteError::Speed { index, speed });
                }
                if (index == 0 || index == m) && speed != 0.0 {
                    return Err(RouteError::EndpointSpeed { index, speed });
                }
            }
        }
        Ok(())
    }
}
