//! Validated paths of Section III: poses p_1..p_n with a desired speed v_i, an accuracy ε_i and a
//! stand-still time T_i at each p_i, i < n, and the quantities derived from them: d_i, τ_f of
//! eq. (20), and δ, λ of the terminal law, eq. (24).
//!
//! Indices are 1-based, as in the paper: waypoint i is p_i, and leg i is the motion from p_{i−1}
//! to p_i, the part of the path during which p_i is the point of attraction (I = i).

use crate::circle;
use crate::frame::error_frame;
use crate::law::Gains;
use crate::pose::Pose;
use crate::real::Real;

/// A waypoint p_i, i < n: its pose, the desired speed v_i \[m/s\] there, the accuracy ε_i \[m\] that
/// makes it count as reached (the switch to p_{i+1} happens when |a| ≤ ε_i), and the time T_i \[s\]
/// to stand still there before leaving (0 for none; needs v_i = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint<T> {
    /// The pose p_i.
    pub pose: Pose<T>,
    /// Desired speed v_i \[m/s\]; negative for reversing, 0 for a stop.
    pub v: T,
    /// Accuracy ε_i > 0 \[m\].
    pub eps: T,
    /// Stand-still time T_i ≥ 0 \[s\] at p_i.
    pub dwell: T,
}

impl<T: Real> Waypoint<T> {
    /// The waypoint with pose `pose`, speed `v` and accuracy `eps`, without a stand-still.
    #[must_use]
    pub fn new(pose: Pose<T>, v: T, eps: T) -> Self {
        Self {
            pose,
            v,
            eps,
            dwell: T::zero(),
        }
    }

    /// The same waypoint with a stand-still of `dwell` seconds.
    #[must_use]
    pub fn with_dwell(self, dwell: T) -> Self {
        Self { dwell, ..self }
    }
}

/// Why a path was rejected. `index` is the 1-based number of the waypoint at fault; for a leg it
/// is the number of the leg's end point, so leg `index` runs from p_{index−1} to p_{index}.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PathError {
    /// A path needs p_1 and at least one more pose.
    #[error("a path needs at least two poses, got {count}")]
    TooFewWaypoints {
        /// The number of poses given.
        count: usize,
    },
    /// A number is NaN or infinite.
    #[error("waypoint {index}: {field} is not finite ({value})")]
    NonFinite {
        /// The waypoint.
        index: usize,
        /// The field: `x`, `y`, `theta`, `v`, `eps` or `dwell`.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// ε_i must be > 0.
    #[error("waypoint {index}: accuracy eps must be > 0, got {eps}")]
    Accuracy {
        /// The waypoint.
        index: usize,
        /// The value.
        eps: f64,
    },
    /// T_i must be ≥ 0.
    #[error("waypoint {index}: stand-still time must be >= 0, got {dwell}")]
    NegativeDwell {
        /// The waypoint.
        index: usize,
        /// The value.
        dwell: f64,
    },
    /// A stand-still needs the cart to arrive at rest: v_i = 0.
    #[error("waypoint {index}: a stand-still of {dwell} s needs speed 0 there, got {v}")]
    DwellWhileMoving {
        /// The waypoint.
        index: usize,
        /// Its speed.
        v: f64,
        /// Its stand-still time.
        dwell: f64,
    },
    /// v_{i−1} and v_i have opposite signs: a reversal needs a stop (a zero speed) between.
    #[error("leg {index}: speeds {v_prev} at waypoint {prev} and {v_next} at waypoint {index} have opposite signs; put a stop (speed 0) between them", prev = index - 1)]
    OppositeVelocities {
        /// The leg's end point.
        index: usize,
        /// v_{index−1}.
        v_prev: f64,
        /// v_{index}.
        v_next: f64,
    },
    /// v_{i−1} = v_i = 0 and no stand-still at p_{i−1}: τ_f of eq. (20) is undefined.
    #[error("leg {index}: speed 0 at both waypoint {prev} and waypoint {index} and no stand-still at waypoint {prev}: the cubic profile of eq. (20) is undefined", prev = index - 1)]
    RestToRest {
        /// The leg's end point.
        index: usize,
    },
    /// p_{i−1} and p_i are at the same position.
    #[error("leg {index}: waypoints {prev} and {index} are at the same position", prev = index - 1)]
    Coincident {
        /// The leg's end point.
        index: usize,
    },
    /// The sign of d_{i−1} does not oppose the direction of motion: p_{i−1} is not behind p_i
    /// for forward motion (or ahead of it for reversing).
    #[error("leg {index}: arc length d = {d} from waypoint {prev} to the frame of waypoint {index} must have the sign opposite to the speeds ({v_prev}, {v_next})", prev = index - 1)]
    WrongDirection {
        /// The leg's end point.
        index: usize,
        /// d_{index−1}.
        d: f64,
        /// v_{index−1}.
        v_prev: f64,
        /// v_{index}, or 0 for the last leg.
        v_next: f64,
    },
    /// The ε-neighbourhood of p_{i−1} reaches the y axis of p_i (|x_{i−1}^i| ≤ ε_{i−1}): the
    /// leg would cross that axis, where a is discontinuous.
    #[error("leg {index}: waypoint {prev} is {x} m from the y axis of waypoint {index}, not more than its accuracy {eps}; add a waypoint in between", prev = index - 1)]
    CrossesYAxis {
        /// The leg's end point.
        index: usize,
        /// x_{index−1}^{index}.
        x: f64,
        /// ε_{index−1}.
        eps: f64,
    },
    /// γ ≤ −v_{n−1}/d_{n−1}: δ and λ of the terminal law (after eq. (24)) would not be positive.
    #[error(
        "leg {index} (the terminal leg): gain gamma = {gamma} must exceed -v/d = {bound} (v = {v} at waypoint {prev}, d = {d})",
        prev = index - 1
    )]
    TerminalGain {
        /// n, the end point of the terminal leg.
        index: usize,
        /// γ.
        gamma: f64,
        /// −v_{n−1}/d_{n−1}.
        bound: f64,
        /// v_{n−1}.
        v: f64,
        /// d_{n−1}.
        d: f64,
    },
}

/// How the speed is chosen on a leg after its stand-still, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Profile<T> {
    /// Cubic from v_{i−1} to v_i over τ_f (eqs. (19)–(20)), then v_i for the overrun time ℑ,
    /// then the feedback law v = −γ b1 a (eq. (21)).
    Cubic {
        /// τ_f = −2 d_{i−1}/(v_{i−1} + v_i) > 0 \[s\], eq. (20).
        tau_f: T,
    },
    /// Under [`crate::sequencer::ProfileFrom::Switch`], the live profile of a leg whose start
    /// speed v(0) differs from v_{i−1}: the cubic of eq. (19) from v(0) to v_{i−1} over `tau_a`,
    /// then the cubic from v_{i−1} to v_i until `tau_f`, together covering the arc length
    /// measured at the switch (proofs/profiles.md §1). The sequencer sets it up at the switch.
    Cubics {
        /// v_{i−1} \[m/s\], the speed between the two cubics.
        v_mid: T,
        /// The end of the first cubic \[s\], in [0, τ_f).
        tau_a: T,
        /// The end of the second \[s\].
        tau_f: T,
    },
    /// A leg from rest to rest after a stand-still: v = −γ b1 a (1 − e^{−λτ}) with the λ of
    /// eq. (22), which starts from v = 0 and converges exponentially (proofs/sequencer.md §3).
    Approach,
    /// The terminal law v = −γ b1 a (1 − δ e^{−λτ}), eq. (24), with δ and λ chosen so that
    /// v(0) = v_{n−1} and v̇(0) = 0 when b1 = 1.
    Terminal {
        /// δ = 1 + v_{n−1}/(d_{n−1} γ), in (0, 1).
        delta: T,
        /// λ = v_{n−1}²/((d_{n−1} γ + v_{n−1}) d_{n−1}) > 0 \[1/s\].
        lambda: T,
    },
    /// The terminal leg entered at rest (v_{n−1} = 0): δ = 1 and λ → 0 in eq. (24) would never
    /// move the cart; the law of eq. (22), v = −γ b1 a (1 − e^{−λτ}), is used instead.
    TerminalFromRest,
    /// The cruise terminal law ([`crate::sequencer::TerminalLaw::Cruise`]): v = −γ f b1 a with
    /// f = ψ_w(x)/x, x = γ|a|/V (proofs/profiles.md §5). The sequencer sets it up at the switch;
    /// [`Path::leg`] gives the printed laws only.
    Cruise {
        /// V(0) > 0 \[m/s\]: the speed at the switch over b1 there (|v_{n−1}| from the waypoints).
        v_start: T,
        /// V > 0 \[m/s\]: the cruise speed |v_{n−1}|, reached from V(0) along the cubic of eq. (19)
        /// over `tau_ramp`.
        v_cruise: T,
        /// The time of the ramp from V(0) to V \[s\], ≥ 0.
        tau_ramp: T,
        /// |v(0)| \[m/s\]: |v| is held at most on the cubic from it to V over `tau_ramp` (at most
        /// max(|v(0)|, V) without a ramp), whatever b1 is.
        v_switch: T,
        /// w in (0, 1/2]: the half-width of the saturation's bend, at most x(0) − 1.
        w: T,
    },
}

/// Leg i of a path: the motion from p_{i−1} to p_i, while p_i is the point of attraction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg<T> {
    /// i, the 1-based number of the end point p_i (2 ≤ i ≤ n).
    pub index: usize,
    /// p_i.
    pub target: Pose<T>,
    /// d_{i−1} = a(x_{i−1}^i, y_{i−1}^i) \[m\]: the arc length of p_{i−1} in the frame of p_i.
    pub d: T,
    /// v_{i−1} \[m/s\]: the speed the profile starts from. In the sequencer's live leg under
    /// [`crate::sequencer::ProfileFrom::Switch`] it is the speed commanded just before the switch.
    pub v_prev: T,
    /// v_i \[m/s\]; 0 on the last leg (the cart arrives at rest).
    pub v_next: T,
    /// ε_i \[m\], the accuracy of p_i; 0 on the last leg, which ends by arrival instead.
    pub eps: T,
    /// The stand-still time T_{i−1} \[s\] at p_{i−1} before the leg starts moving.
    pub dwell: T,
    /// The direction of motion: +1 forward, −1 reversing (−sign d_{i−1}).
    pub direction: T,
    /// The speed law after the stand-still.
    pub profile: Profile<T>,
}

/// A validated path p_1..p_n (Section III), validated for the gains it carries, over any storage
/// `S` of its waypoints p_1..p_{n−1}: a borrowed slice ([`Path`], allocation-free), an owned
/// `Vec` ([`OwnedPath`], feature `alloc`), or a fixed-size array `[Waypoint<T>; N]` for firmware
/// without an allocator. Its gains are the only source of γ and k for a
/// [`Sequencer`](crate::sequencer::SequencerBase) on it, so that the gains a path was checked
/// with (the terminal condition γ > −v_{n−1}/d_{n−1}) are the gains it is driven with.
///
/// ```
/// use sordalen::{Gains, Pose, Waypoint, path::PathBase};
/// use core::f64::consts::FRAC_PI_2;
/// // A path that owns its waypoints in an array: no borrow, no allocation.
/// let legs = [
///     Waypoint::new(Pose::new(1.0, 1.0, FRAC_PI_2), 0.0, 0.001),
///     Waypoint::new(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.01),
/// ];
/// let path = PathBase::new(legs, Pose::new(2.0, 3.0, 0.0), Gains::new(2.0, 2.0)?)?;
/// assert_eq!((path.len(), path.gains().gamma()), (3, 2.0));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
/// Proof: [`proofs::sequencer`](crate::proofs::sequencer) (path validation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathBase<S, T> {
    waypoints: S,
    goal: Pose<T>,
    pub(crate) gains: Gains<T>,
}

/// A path that borrows its waypoints and allocates nothing.
pub type Path<'a, T> = PathBase<&'a [Waypoint<T>], T>;

/// A path that owns its waypoints (feature `alloc`): a struct can hold it, or a
/// [`OwnedSequencer`](crate::sequencer::OwnedSequencer) on it, without a lifetime.
#[cfg(feature = "alloc")]
pub type OwnedPath<T> = PathBase<alloc::vec::Vec<Waypoint<T>>, T>;

fn to_f64<T: Real>(x: T) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

impl<S: AsRef<[Waypoint<T>]>, T: Real> PathBase<S, T> {
    /// The path through `waypoints` (p_1..p_{n−1}, each with v_i, ε_i, T_i) to `goal` (p_n),
    /// validated for the gains `gains` (the terminal law needs γ > −v_{n−1}/d_{n−1}).
    ///
    /// ```
    /// use sordalen::{Gains, Path, Pose, Waypoint};
    /// use core::f64::consts::FRAC_PI_2;
    /// let legs = [
    ///     Waypoint::new(Pose::new(1.0, 1.0, FRAC_PI_2), 0.0, 0.001),
    ///     Waypoint::new(Pose::new(1.0, 2.0, FRAC_PI_2), 0.5, 0.01),
    /// ];
    /// let path = Path::new(&legs, Pose::new(2.0, 3.0, 0.0), Gains::new(2.0, 2.0)?)?;
    /// assert_eq!(path.len(), 3);
    /// assert!((path.leg(2).unwrap().d + 1.0).abs() < 1e-15); // d_1 = −1
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(waypoints: S, goal: Pose<T>, gains: Gains<T>) -> Result<Self, PathError> {
        if waypoints.as_ref().is_empty() {
            return Err(PathError::TooFewWaypoints { count: 1 });
        }
        let path = Self {
            waypoints,
            goal,
            gains,
        };
        let n = path.len();
        for (k, w) in path.waypoints().iter().enumerate() {
            Self::check_waypoint(k + 1, w)?;
        }
        Self::check_pose(n, &goal)?;
        for i in 2..=n {
            path.check_leg(i)?;
        }
        Ok(path)
    }

    fn check_pose(index: usize, p: &Pose<T>) -> Result<(), PathError> {
        for (field, value) in [("x", p.x), ("y", p.y), ("theta", p.theta)] {
            if !value.is_finite() {
                return Err(PathError::NonFinite {
                    index,
                    field,
                    value: to_f64(value),
                });
            }
        }
        Ok(())
    }

    fn check_waypoint(index: usize, w: &Waypoint<T>) -> Result<(), PathError> {
        Self::check_pose(index, &w.pose)?;
        for (field, value) in [("v", w.v), ("eps", w.eps), ("dwell", w.dwell)] {
            if !value.is_finite() {
                return Err(PathError::NonFinite {
                    index,
                    field,
                    value: to_f64(value),
                });
            }
        }
        if w.eps <= T::zero() {
            return Err(PathError::Accuracy {
                index,
                eps: to_f64(w.eps),
            });
        }
        if w.dwell < T::zero() {
            return Err(PathError::NegativeDwell {
                index,
                dwell: to_f64(w.dwell),
            });
        }
        if w.dwell > T::zero() && w.v != T::zero() {
            return Err(PathError::DwellWhileMoving {
                index,
                v: to_f64(w.v),
                dwell: to_f64(w.dwell),
            });
        }
        Ok(())
    }

    fn check_leg(&self, i: usize) -> Result<(), PathError> {
        let prev = &self.waypoints()[i - 2];
        let target = self.pose(i).unwrap_or(self.goal);
        let last = i == self.len();
        let v_prev = prev.v;
        let v_next = if last {
            T::zero()
        } else {
            self.waypoints()[i - 1].v
        };
        let zero = T::zero();
        if v_prev * v_next < zero {
            return Err(PathError::OppositeVelocities {
                index: i,
                v_prev: to_f64(v_prev),
                v_next: to_f64(v_next),
            });
        }
        if !last && v_prev == zero && v_next == zero && prev.dwell == zero {
            return Err(PathError::RestToRest { index: i });
        }
        let q_e = error_frame(&prev.pose, &target);
        if q_e.x_e == zero && q_e.y_e == zero {
            return Err(PathError::Coincident { index: i });
        }
        let d = circle::eval(&q_e).a;
        let motion = v_prev + v_next;
        // The signs are compared, not the product d·(v_{i−1} + v_i), which underflows to ±0 on
        // short legs driven slowly. d ≠ 0: p_{i−1} and p_i are not coincident.
        if motion != zero && (d > zero) == (motion > zero) {
            return Err(PathError::WrongDirection {
                index: i,
                d: to_f64(d),
                v_prev: to_f64(v_prev),
                v_next: to_f64(v_next),
            });
        }
        if q_e.x_e.abs() <= prev.eps {
            return Err(PathError::CrossesYAxis {
                index: i,
                x: to_f64(q_e.x_e),
                eps: to_f64(prev.eps),
            });
        }
        if last && v_prev != zero {
            let bound = -v_prev / d;
            if self.gains.gamma <= bound {
                return Err(PathError::TerminalGain {
                    index: i,
                    gamma: to_f64(self.gains.gamma),
                    bound: to_f64(bound),
                    v: to_f64(v_prev),
                    d: to_f64(d),
                });
            }
        }
        Ok(())
    }

    /// n, the number of poses p_1..p_n.
    #[must_use]
    pub fn len(&self) -> usize {
        self.waypoints().len() + 1
    }

    /// Always false: a path has at least two poses.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The waypoints p_1..p_{n−1}.
    #[must_use]
    pub fn waypoints(&self) -> &[Waypoint<T>] {
        self.waypoints.as_ref()
    }

    /// The gains the path was validated for, and that a sequencer on it drives it with.
    #[must_use]
    pub fn gains(&self) -> Gains<T> {
        self.gains
    }

    /// The same path, borrowing its waypoints.
    #[must_use]
    pub fn view(&self) -> Path<'_, T> {
        PathBase {
            waypoints: self.waypoints.as_ref(),
            goal: self.goal,
            gains: self.gains,
        }
    }

    /// The storage of the waypoints, given back.
    #[must_use]
    pub fn into_waypoints(self) -> S {
        self.waypoints
    }

    /// p_n.
    #[must_use]
    pub fn goal(&self) -> Pose<T> {
        self.goal
    }

    /// The pose p_i, 1 ≤ i ≤ n; `None` outside.
    #[must_use]
    pub fn pose(&self, i: usize) -> Option<Pose<T>> {
        match i {
            0 => None,
            i if i < self.len() => Some(self.waypoints()[i - 1].pose),
            i if i == self.len() => Some(self.goal),
            _ => None,
        }
    }

    /// The accuracy ε_i of p_i, 1 ≤ i < n; `None` otherwise.
    #[must_use]
    pub fn eps(&self, i: usize) -> Option<T> {
        i.checked_sub(1)
            .and_then(|k| self.waypoints().get(k))
            .map(|w| w.eps)
    }

    /// Leg i (2 ≤ i ≤ n), from p_{i−1} to p_i, with its derived quantities; `None` outside.
    #[must_use]
    pub fn leg(&self, i: usize) -> Option<Leg<T>> {
        if i < 2 || i > self.len() {
            return None;
        }
        let prev = self.waypoints()[i - 2];
        let target = self.pose(i)?;
        let last = i == self.len();
        let (v_next, eps) = if last {
            (T::zero(), T::zero())
        } else {
            (self.waypoints()[i - 1].v, self.waypoints()[i - 1].eps)
        };
        let d = circle::eval(&error_frame(&prev.pose, &target)).a;
        let v_prev = prev.v;
        let two = T::lit(2.0);
        let zero = T::zero();
        let profile = if !last {
            if v_prev + v_next == zero {
                Profile::Approach
            } else {
                Profile::Cubic {
                    tau_f: -two * d / (v_prev + v_next),
                }
            }
        } else if v_prev == zero {
            Profile::TerminalFromRest
        } else {
            // With r = v_{n−1}/d_{n−1} (finite, −γ < r < 0, by the terminal-gain check):
            // δ = 1 + r/γ and λ = v²/((dγ + v)d) = r·r/(γ + r), which does not overflow where
            // v² or d² would.
            let r = v_prev / d;
            Profile::Terminal {
                delta: T::one() + r / self.gains.gamma,
                lambda: r * (r / (self.gains.gamma + r)),
            }
        };
        let direction = if d > zero { -T::one() } else { T::one() };
        Some(Leg {
            index: i,
            target,
            d,
            v_prev,
            v_next,
            eps,
            dwell: prev.dwell,
            direction,
            profile,
        })
    }

    /// The heading mismatch of waypoint i < n: α of p_i about p_{i+1}, the angle between θ_i and
    /// the tangent θ_d(x_i^{i+1}, y_i^{i+1}) of the circle through p_i. When it is not 0 the arc
    /// from p_i to p_{i+1} is not invariant: the cart leaves p_i turning onto the circle. Such
    /// paths are accepted; callers may report the mismatch.
    #[must_use]
    pub fn heading_mismatch(&self, i: usize) -> Option<T> {
        let here = self.pose(i)?;
        let next = self.pose(i + 1)?;
        Some(circle::eval(&error_frame(&here, &next)).alpha)
    }
}
