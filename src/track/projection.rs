//! Nearest-point projection onto the centre line, through parry's point queries.
//!
//! - One segment: parry's `Segment` point query (`PointQueryWithLocation`), which gives the
//!   projected point and where on the segment it lies (an end or the interior, with its
//!   barycentric coordinate).
//! - The whole centre line: parry's `Polyline` point query, which searches the polyline's
//!   bounding-volume hierarchy.
//! - Near a hint: the best of the +-`window` segments around the hint index, falling back to the
//!   whole centre line when that best segment lies on the window's edge or is farther than twice
//!   the widest half-width from the point. parry has no windowed search along a polyline, so
//!   this is ours: the whole-line answer is computed first (parry's hierarchy is faster than a
//!   61-segment scan, measured in `benches/track.rs`), and when its segment lies within the
//!   window it is the window's best too and is returned; otherwise the window is scanned
//!   segment by segment, each through parry's segment query.
//!
//! On top of parry's answer we keep the arc-length bookkeeping: the interpolated arc length s
//! and the signed lateral offset (positive to the left of the segment's direction).

use super::geometry::{cross, from_parry, to_parry};
use super::Track;
use nalgebra::Vector2;
use parry2d_f64::query::{PointProjection, PointQueryWithLocation};
use parry2d_f64::shape::{Segment, SegmentPointLocation};

/// Default half-window (segments on each side of the hint) of the windowed projection.
pub const PROJECTION_WINDOW: usize = 30;

/// Where a point projects onto the centre line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Segment from point `segment` to point `segment + 1` (mod N).
    pub segment: usize,
    /// Position along the segment, in [0, 1].
    pub t: f64,
    /// Arc length of the projection, in [0, S).
    pub s: f64,
    /// The projected point.
    pub point: Vector2<f64>,
    /// Signed distance to the centre line, positive to the left (along n), m.
    pub lateral: f64,
    /// Unsigned distance, m.
    pub distance: f64,
}

impl Track {
    /// Arc length, lateral offset and distance of `p` from parry's projection `proj` onto
    /// segment `i` at location `loc`.
    fn projection_from_parry(
        &self,
        p: &Vector2<f64>,
        i: usize,
        proj: &PointProjection,
        loc: SegmentPointLocation,
    ) -> Projection {
        let n = self.len();
        let d = self.points[(i + 1) % n] - self.points[i];
        let t = match loc {
            SegmentPointLocation::OnVertex(0) => 0.0,
            SegmentPointLocation::OnVertex(_) => 1.0,
            SegmentPointLocation::OnEdge([_, u]) => u,
        };
        let point = from_parry(proj.point);
        let r = p - point;
        let distance = r.norm();
        let lateral = if cross(&d, &r) >= 0.0 {
            distance
        } else {
            -distance
        };
        Projection {
            segment: i,
            t,
            s: self.wrap_s(self.s[i] + t * d.norm()),
            point,
            lateral,
            distance,
        }
    }

    /// Projection of `p` onto segment `i` (parry's segment query).
    fn project_segment(&self, p: &Vector2<f64>, i: usize) -> Projection {
        let n = self.len();
        let seg = Segment::new(
            to_parry(&self.points[i]),
            to_parry(&self.points[(i + 1) % n]),
        );
        let (proj, loc) = seg.project_local_point_and_get_location(to_parry(p), false);
        self.projection_from_parry(p, i, &proj, loc)
    }

    /// Projection of `p` onto the whole centre line (parry's polyline query).
    pub fn project_global(&self, p: &Vector2<f64>) -> Projection {
        let (proj, (i, loc)) = self
            .centre
            .0
            .project_local_point_and_get_location(to_parry(p), false);
        self.projection_from_parry(p, i as usize, &proj, loc)
    }

    /// Projects `p` onto the centre line: windowed search of [`PROJECTION_WINDOW`] segments around
    /// `hint` (a previous segment index), global when there is no hint or the windowed answer is
    /// doubtful (see the module documentation).
    pub fn project(&self, p: &Vector2<f64>, hint: Option<usize>) -> Projection {
        self.project_windowed(p, hint, PROJECTION_WINDOW)
    }

    /// [`Track::project`] with an explicit half-window.
    pub fn project_windowed(
        &self,
        p: &Vector2<f64>,
        hint: Option<usize>,
        window: usize,
    ) -> Projection {
        let n = self.len();
        let global = self.project_global(p);
        if let Some(h) = hint {
            // The window's best is the global best whenever that lies in the window; the
            // segment-by-segment search is needed only when it does not.
            let offset = (global.segment + n - h % n) % n;
            if 2 * window + 1 < n && offset.min(n - offset) > window {
                let mut best = self.project_segment(p, h % n);
                let mut best_k = 0isize;
                for k in -(window as isize)..=(window as isize) {
                    let i = (h as isize + k).rem_euclid(n as isize) as usize;
                    let pr = self.project_segment(p, i);
                    if pr.distance < best.distance {
                        best = pr;
                        best_k = k;
                    }
                }
                let on_edge = best_k.unsigned_abs() == window;
                if !on_edge && best.distance <= 2.0 * self.max_half_width() {
                    return best;
                }
            }
        }
        global
    }

    /// Eq. (19): the index of the centre-line point nearest to `p` (windowed around `hint` when
    /// given, with the same fallback rules as [`Track::project`]).
    pub fn nearest_index(&self, p: &Vector2<f64>, hint: Option<usize>) -> usize {
        let pr = self.project(p, hint);
        let n = self.len();
        let (a, b) = (pr.segment, (pr.segment + 1) % n);
        // The nearest vertex is an end of the nearest segment or one of its neighbours.
        let mut best = a;
        let mut bd = (self.points[a] - p).norm_squared();
        for i in [(a + n - 1) % n, b, (b + 1) % n] {
            let d = (self.points[i] - p).norm_squared();
            if d < bd {
                bd = d;
                best = i;
            }
        }
        best
    }

    /// How far `p` lies outside the track (0 when inside), m: the distance to the centre line
    /// beyond the interpolated half-width of the side it is on. For a constant width w this is
    /// the Euclidean distance from `p` to the set of points within w/2 of the centre line.
    pub fn outside_distance(&self, p: &Vector2<f64>, hint: Option<usize>) -> (f64, Projection) {
        let pr = self.project(p, hint);
        (self.depth_beyond_border(&pr), pr)
    }

    /// The depth of a projected point beyond the interpolated half-width of its side (0 inside).
    pub(super) fn depth_beyond_border(&self, pr: &Projection) -> f64 {
        let n = self.len();
        let j = (pr.segment + 1) % n;
        let lerp = |w: &[f64]| w[pr.segment] * (1.0 - pr.t) + w[j] * pr.t;
        let depth = if pr.lateral >= 0.0 {
            pr.lateral - lerp(&self.half_left)
        } else {
            -pr.lateral - lerp(&self.half_right)
        };
        depth.max(0.0)
    }
}
