//! The segments of a planned curve: a line or an arc of radius ≥ r_min (r_min on Dubins and
//! Reeds–Shepp routes, its own on a fitted dense path), driven forwards or reversing, with its
//! curvature and the exact pose along it.

use crate::pose::{Command, Pose};

/// The kind of a planned segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentKind {
    /// An arc turning left (counter-clockwise in the heading's sense), curvature +1/radius.
    Left,
    /// A line.
    Straight,
    /// An arc turning right, curvature −1/radius.
    Right,
}

/// One segment of the planned curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// The pose at the start of the segment.
    pub start: Pose<f64>,
    /// Line or arc, and which way it turns.
    pub kind: SegmentKind,
    /// The arc length \[m\], ≥ 0.
    pub length: f64,
    /// +1 when driven forwards, −1 when reversing.
    pub direction: f64,
    /// The turning radius \[m\]: r_min on Dubins and Reeds–Shepp routes, the arc's own (≥ r_min)
    /// on a fitted dense path; also stored for lines, which do not use it.
    pub radius: f64,
}

impl Segment {
    /// The signed curvature κ \[1/m\]: dθ/ds along the heading, +1/r left, −1/r right, 0 on a line.
    #[must_use]
    pub fn curvature(&self) -> f64 {
        match self.kind {
            SegmentKind::Left => 1.0 / self.radius,
            SegmentKind::Straight => 0.0,
            SegmentKind::Right => -1.0 / self.radius,
        }
    }

    /// The angle the heading turns through \[rad\], ≥ 0: length/r on an arc, 0 on a line.
    #[must_use]
    pub fn turn(&self) -> f64 {
        self.length * self.curvature().abs()
    }

    /// The pose after driving `s` metres (0 ≤ s ≤ `length`) along the segment: the exact solution
    /// of eq. (1) for v = ±1, ω = ±κ ([`Pose::advance`]).
    #[must_use]
    pub fn pose_at(&self, s: f64) -> Pose<f64> {
        let u = Command {
            v: self.direction,
            omega: self.direction * self.curvature(),
        };
        self.start.advance(u, s)
    }

    /// The pose at the end of the segment.
    #[must_use]
    pub fn end(&self) -> Pose<f64> {
        self.pose_at(self.length)
    }
}
