//! Track violations: the one definition that `run`, `study` and the reports use.
//!
//! **Definition.** The chassis footprint is an l x w rectangle centred on the axle centre and
//! aligned with the heading ([`Footprint`]). The track is the set of points whose distance to
//! the centre line is at most the half-width on their side, interpolated along the segment they
//! project onto (for a constant width w: every point within w/2 of the centre line). A pose
//! *violates* the track when a corner of the footprint lies outside that set; its *depth*, in
//! metres, is the largest distance of a corner beyond the half-width ([`Track::outside_distance`]
//! of each corner). [`track_violations`] applies this to every sample of a recorded run (the
//! record holds one sample per inner-loop tick, so violations are sampled at the inner rate) and
//! counts the violating samples and the deepest one.
//!
//! Only the corners are tested: on a straight or on the outside of a bend the farthest point of
//! the rectangle from the centre line is a corner; on the inside of a bend sharper than the
//! footprint an edge's interior can reach farther than its corners, and that is not counted.
//!
//! **Shortcut (exact).** A corner is at most half the footprint's diagonal from the axle centre,
//! so when the axle centre's distance to the centre line plus that half-diagonal is below the
//! narrowest half-width anywhere, no corner can be outside and the four corner projections are
//! skipped.

use super::{Projection, Track};
use crate::model::Pose;
use nalgebra::Vector2;

/// The robot's footprint: an l x w rectangle centred on the axle centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Footprint {
    /// Length along the heading, m.
    pub length: f64,
    /// Width across, m.
    pub width: f64,
}

impl Footprint {
    /// The chassis footprint of `robot` (its `chassis_length` by `chassis_width`).
    pub fn of(robot: &crate::robot::Robot) -> Footprint {
        Footprint {
            length: robot.chassis_length,
            width: robot.chassis_width,
        }
    }

    /// The four corners at `pose`.
    pub fn corners(&self, pose: &Pose) -> [Vector2<f64>; 4] {
        let (s, c) = pose.theta.sin_cos();
        let (hl, hw) = (0.5 * self.length, 0.5 * self.width);
        let p = Vector2::new(pose.x, pose.y);
        let f = Vector2::new(c, s);
        let n = Vector2::new(-s, c);
        [
            p + f * hl + n * hw,
            p + f * hl - n * hw,
            p - f * hl + n * hw,
            p - f * hl - n * hw,
        ]
    }

    /// Half the diagonal, m: the farthest any corner is from the axle centre.
    pub fn half_diagonal(&self) -> f64 {
        0.5 * self.length.hypot(self.width)
    }

    /// How far the footprint reaches outside the track at `pose` (0 when inside), m (see the
    /// module documentation). `hint` is the segment the corners' projections search around.
    pub fn violation(&self, track: &Track, pose: &Pose, hint: Option<usize>) -> f64 {
        let centre = track.project(&Vector2::new(pose.x, pose.y), hint);
        self.violation_from(track, pose, &centre, hint)
    }

    /// [`Footprint::violation`] given the axle centre's projection `centre` (already computed
    /// by the caller), with the corners searched around `centre`'s segment.
    pub fn violation_at(&self, track: &Track, pose: &Pose, centre: &Projection) -> f64 {
        self.violation_from(track, pose, centre, Some(centre.segment))
    }

    fn violation_from(
        &self,
        track: &Track,
        pose: &Pose,
        centre: &Projection,
        hint: Option<usize>,
    ) -> f64 {
        if centre.distance + self.half_diagonal() < track.min_half_width() {
            return 0.0;
        }
        self.corners(pose)
            .iter()
            .map(|c| track.outside_distance(c, hint).0)
            .fold(0.0, f64::max)
    }
}

/// Counts of footprint violations over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViolationStats {
    /// Samples examined.
    pub samples: usize,
    /// Samples with some corner outside the track.
    pub violating: usize,
    /// Deepest violation, m.
    pub max_depth: f64,
}

impl ViolationStats {
    /// Adds one sample of depth `depth`.
    pub fn add(&mut self, depth: f64) {
        self.samples += 1;
        if depth > 0.0 {
            self.violating += 1;
            self.max_depth = self.max_depth.max(depth);
        }
    }
}

/// The violations of a recorded trajectory (poses x, y, theta, one per inner tick; see the
/// module documentation). Each axle centre is projected around the previous sample's segment
/// and the corners around the axle centre's segment.
pub fn track_violations(
    track: &Track,
    footprint: &Footprint,
    x: &[f64],
    y: &[f64],
    theta: &[f64],
) -> ViolationStats {
    let mut stats = ViolationStats::default();
    let mut hint = None;
    for ((&x, &y), &theta) in x.iter().zip(y).zip(theta) {
        let centre = track.project(&Vector2::new(x, y), hint);
        hint = Some(centre.segment);
        stats.add(footprint.violation_at(track, &Pose { x, y, theta }, &centre));
    }
    stats
}
