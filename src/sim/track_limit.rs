//! The track-limit rule, the same on every plant: a chassis footprint corner beyond a border is
//! a violation ([`crate::track::Footprint::violation`], the definition the metrics use). On the
//! physics plant the borders are walls, whose contact ends a race first; on the model plants,
//! which have none, the rule ends it instead ([`TrackLimitMode::Stop`], the default) at the
//! first inner sample with a corner beyond a border, as a wall would have, or only counts
//! ([`TrackLimitMode::Count`]).

use crate::model::Pose;
use crate::track::{Footprint, Track};
use serde::{Deserialize, Serialize};

/// What a violation of the track limits does to a race.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TrackLimitMode {
    /// The race ends as off_track at the first violation (what a wall does on the physics plant).
    #[default]
    Stop,
    /// Violations are counted and the race goes on; the outcome notes the first one.
    Count,
}

impl TrackLimitMode {
    /// `stop` or `count`.
    pub fn name(self) -> &'static str {
        match self {
            TrackLimitMode::Stop => "stop",
            TrackLimitMode::Count => "count",
        }
    }
}

/// Where a violation happened.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Violation {
    /// Time, s.
    pub t: f64,
    /// Arc length of the axle centre's projection on the centre line, m (in [0, track length)).
    pub s: f64,
    /// How far the deepest corner is beyond the border, m.
    pub depth: f64,
}

/// The rule applied along a run: the track, the chassis footprint and the mode, with the
/// projection hint carried from sample to sample.
#[derive(Clone, Debug)]
pub struct TrackLimits {
    track: Track,
    footprint: Footprint,
    /// What a violation does.
    pub mode: TrackLimitMode,
    hint: Option<usize>,
    /// The first violation, once there is one.
    pub first: Option<Violation>,
}

impl TrackLimits {
    /// The rule on `track` for a chassis `footprint`.
    pub fn new(track: Track, footprint: Footprint, mode: TrackLimitMode) -> TrackLimits {
        TrackLimits {
            track,
            footprint,
            mode,
            hint: None,
            first: None,
        }
    }

    /// Checks the pose at time `t`: the violation when a corner is beyond a border (the first
    /// one is also kept in `first`).
    pub fn check(&mut self, t: f64, pose: &Pose) -> Option<Violation> {
        let centre = self
            .track
            .project(&nalgebra::Vector2::new(pose.x, pose.y), self.hint);
        self.hint = Some(centre.segment);
        let depth = self.footprint.violation_at(&self.track, pose, &centre);
        // A NaN depth (a non-finite pose) is not a violation: the runaway check reports it.
        if depth.is_nan() || depth <= 0.0 {
            return None;
        }
        let v = Violation {
            t,
            s: self.track.wrap_s(centre.s),
            depth,
        };
        self.first.get_or_insert(v);
        Some(v)
    }

    /// The track the rule applies to.
    pub fn track(&self) -> &Track {
        &self.track
    }

    /// The arc length of a point's projection on the centre line, m.
    pub fn s_of(&mut self, x: f64, y: f64) -> f64 {
        let p = self.track.project(&nalgebra::Vector2::new(x, y), self.hint);
        self.track.wrap_s(p.s)
    }
}
