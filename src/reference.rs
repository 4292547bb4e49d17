//! Reference paths for trajectory tracking: a chain of straight lines and circular arcs,
//! travelled at a constant speed v_r. The leader's pose, curvature and yaw rate follow from the
//! arc length s = v_r t.

use crate::model::Pose;
use serde::{Deserialize, Serialize};

/// One piece of a reference path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
// Rejects unknown fields inside every struct variant.
#[serde(deny_unknown_fields)]
pub enum Segment {
    /// A straight line.
    Line {
        /// Length, m.
        length: f64,
    },
    /// A circular arc; positive curvature turns left.
    Arc {
        /// Curvature kappa, rad/m (1/radius; sign gives the direction).
        curvature: f64,
        /// Turning angle, rad (positive; the direction comes from the curvature's sign).
        angle: f64,
    },
}

impl Segment {
    /// Arc length of the segment, m.
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { length } => length,
            Segment::Arc { curvature, angle } => angle / curvature.abs(),
        }
    }

    /// Signed curvature, rad/m.
    pub fn curvature(&self) -> f64 {
        match *self {
            Segment::Line { .. } => 0.0,
            Segment::Arc { curvature, .. } => curvature,
        }
    }
}

/// What is wrong with a reference: the index of the segment (if any), the field, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct BadReference {
    /// Segment index, or `None` for the reference as a whole.
    pub segment: Option<usize>,
    /// Field name (`length`, `curvature`, `angle`, `speed`, `segments`).
    pub field: &'static str,
    /// Why.
    pub reason: String,
}

/// A path travelled at constant speed from a start pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// v_r, m/s (positive).
    pub speed: f64,
    /// Start pose (x m, y m, heading rad).
    #[serde(default)]
    pub start: (f64, f64, f64),
    /// The pieces, in order.
    pub segments: Vec<Segment>,
}

/// The leader at one arc length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeaderState {
    /// Pose of the virtual robot.
    pub pose: Pose,
    /// Curvature, rad/m.
    pub curvature: f64,
    /// Speed v_r, m/s (0 once the path has ended).
    pub v_r: f64,
    /// Yaw rate omega_r = kappa v_r, rad/s.
    pub omega_r: f64,
}

/// Largest magnitude of a coordinate accepted in any input (a reference's start, a track's
/// points and widths after scaling), m: 1000 km, beyond any path a robot of this testbed drives,
/// and small enough that a coordinate keeps a resolution of 1.2e-10 m (its ulp at 1e6) and
/// squares and products of coordinates stay far from overflow.
pub const MAX_COORDINATE: f64 = 1e6;

/// Largest magnitude of a start heading accepted, rad: 2 pi, so that both the (-pi, pi] and the
/// [0, 2 pi) conventions fit, and nothing larger (a heading of 1e308 rad has no meaningful
/// digits left below 2 pi).
pub const MAX_HEADING: f64 = std::f64::consts::TAU;

/// Largest curvature accepted, rad/m (a 1 mm radius).
pub const MAX_CURVATURE: f64 = 1e3;

impl Reference {
    /// Every problem with the reference.
    pub fn validate(&self) -> Vec<BadReference> {
        let mut bad = Vec::new();
        if !self.speed.is_finite() || self.speed <= 0.0 {
            bad.push(BadReference {
                segment: None,
                field: "speed",
                reason: format!("v_r must be finite and positive, got {}", self.speed),
            });
        }
        if self.segments.is_empty() {
            bad.push(BadReference {
                segment: None,
                field: "segments",
                reason: "a reference needs at least one segment".into(),
            });
        }
        let (x, y, th) = self.start;
        if ![x, y, th].iter().all(|v| v.is_finite()) {
            bad.push(BadReference {
                segment: None,
                field: "start",
                reason: "the start pose must be finite".into(),
            });
        } else if x.abs() > MAX_COORDINATE || y.abs() > MAX_COORDINATE {
            bad.push(BadReference {
                segment: None,
                field: "start",
                reason: format!(
                    "the start position ({x}, {y}) m lies beyond {MAX_COORDINATE:e} m from the \
                     origin in x or y"
                ),
            });
        } else if th.abs() > MAX_HEADING {
            bad.push(BadReference {
                segment: None,
                field: "start",
                reason: format!(
                    "the start heading {th} rad is not an angle in [-2 pi, 2 pi] (|heading| at \
                     most {MAX_HEADING:.4} rad)"
                ),
            });
        }
        for (i, s) in self.segments.iter().enumerate() {
            let mut fail = |field: &'static str, reason: String| {
                bad.push(BadReference {
                    segment: Some(i),
                    field,
                    reason,
                })
            };
            match *s {
                Segment::Line { length } => {
                    if !length.is_finite() || length <= 0.0 {
                        fail(
                            "length",
                            format!("must be finite and positive, got {length}"),
                        );
                    }
                }
                Segment::Arc { curvature, angle } => {
                    if !curvature.is_finite() || curvature == 0.0 || curvature.abs() > MAX_CURVATURE
                    {
                        fail(
                            "curvature",
                            format!(
                                "must be finite, non-zero and at most {MAX_CURVATURE} rad/m in \
                                 magnitude, got {curvature} (use a Line for zero curvature)"
                            ),
                        );
                    }
                    if !angle.is_finite() || angle <= 0.0 {
                        fail("angle", format!("must be finite and positive, got {angle}"));
                    }
                }
            }
        }
        bad
    }

    /// Total length, m.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(Segment::length).sum()
    }

    /// Time to travel the whole path, s.
    pub fn duration(&self) -> f64 {
        self.length() / self.speed
    }

    /// Largest |curvature| of the path, rad/m.
    pub fn max_curvature(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.curvature().abs())
            .fold(0.0, f64::max)
    }

    /// The leader at time `t` (s): s = v_r t; past the end the leader stops at the end pose.
    pub fn leader(&self, t: f64) -> LeaderState {
        self.at_arc_length(self.speed * t.max(0.0))
    }

    /// The leader at arc length `s` (m).
    pub fn at_arc_length(&self, s: f64) -> LeaderState {
        let (mut x, mut y, mut th) = self.start;
        let mut left = s;
        for seg in &self.segments {
            let len = seg.length();
            let run = left.min(len);
            let k = seg.curvature();
            if k == 0.0 {
                x += run * th.cos();
                y += run * th.sin();
            } else {
                let th1 = th + k * run;
                x += (th1.sin() - th.sin()) / k;
                y -= (th1.cos() - th.cos()) / k;
                th = th1;
            }
            if left <= len {
                return LeaderState {
                    pose: Pose { x, y, theta: th },
                    curvature: k,
                    v_r: self.speed,
                    omega_r: k * self.speed,
                };
            }
            left -= len;
        }
        LeaderState {
            pose: Pose { x, y, theta: th },
            curvature: 0.0,
            v_r: 0.0,
            omega_r: 0.0,
        }
    }
}
