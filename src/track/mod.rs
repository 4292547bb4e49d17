//! Race tracks (Section IV-B, after Liniger et al. 2015): a closed centre line C(s) sampled at
//! points T_C,i with arc length s_i, unit tangents f_i, normals n_i = [[0,-1],[1,0]] f_i, borders
//! T_L,i = T_C,i + w_L,i n_i and T_R,i = T_C,i - w_R,i n_i (w_L = w_R = w/2 for a constant width),
//! curvature kappa_i, and a start line at arc length `s_start`.
//!
//! Conventions:
//! - The centre line is closed by the implied segment from the last point back to the first. A
//!   file may repeat the first point at the end; the repeat is dropped. A gap between the last
//!   and the first point longer than [`MAX_CLOSING_GAP_RATIO`] times the median segment length
//!   means the track is open, which is an error.
//! - Tangents are central differences of the neighbouring points, normalised; curvature is the
//!   signed Menger curvature of each point and its two neighbours (exact on a sampled circle),
//!   smoothed by a circular moving average over [`CURVATURE_SMOOTHING`] points on each side
//!   (the ORCA data are piecewise, and the raw three-point curvature is noisy at the joins).
//! - Projection onto the centre line is our own nearest-segment search (not parry's polyline):
//!   a windowed search of +-`window` segments around a hint index (O(window)), with a global
//!   O(N) fallback when there is no hint, when the best segment lies on the window's edge, or
//!   when it is farther than the track's width from the point. It returns the segment, the
//!   interpolated arc length, and the signed lateral offset (positive to the left).
//!
//! Files are RON (`scenes/tracks/*.ron`), loaded by [`crate::scene::load_track`] with errors that name the
//! file, line:column and field.

mod laps;

pub use laps::{analyse_run, Footprint, LapCounter, LapReport, ProgressTracker, ViolationStats};

use nalgebra::Vector2;

/// Largest allowed gap between the last and the first point, as a multiple of the median
/// segment length, for the implied closing segment.
pub const MAX_CLOSING_GAP_RATIO: f64 = 3.0;

/// Points on each side of the circular moving average applied to the raw curvature.
pub const CURVATURE_SMOOTHING: usize = 2;

/// Default half-window (segments on each side of the hint) of the windowed projection.
pub const PROJECTION_WINDOW: usize = 30;

/// How wide the track is.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackWidth {
    /// Constant width w, m: borders at +-w/2 along the normal.
    Constant(f64),
    /// Per-point half-widths to the left and to the right, m.
    PerPoint {
        /// Distance from the centre line to the left border along n_i.
        left: Vec<f64>,
        /// Distance from the centre line to the right border along -n_i.
        right: Vec<f64>,
    },
}

/// A problem with track geometry, located by point index where there is one.
#[derive(Clone, Debug, PartialEq)]
pub enum TrackError {
    /// Fewer than three distinct points.
    TooFewPoints(usize),
    /// A coordinate or width is not finite.
    NonFinite {
        /// Point index.
        index: usize,
    },
    /// Two consecutive points coincide.
    RepeatedPoint {
        /// Index of the second point.
        index: usize,
    },
    /// The last point is too far from the first for an implied closing segment.
    Open {
        /// Gap, m.
        gap: f64,
        /// Median segment length, m.
        median: f64,
    },
    /// Two non-adjacent segments of a curve cross.
    SelfIntersecting {
        /// `centre line`, `left border` or `right border`.
        curve: &'static str,
        /// First segment (starts at this point index).
        a: usize,
        /// Second segment.
        b: usize,
    },
    /// A border segment runs backwards against its centre-line segment (the track is wider
    /// than twice its radius of curvature there).
    BorderFolds {
        /// `left border` or `right border`.
        curve: &'static str,
        /// Segment index.
        index: usize,
    },
    /// A width is not positive.
    BadWidth {
        /// Point index (0 for a constant width).
        index: usize,
        /// The value.
        value: f64,
    },
    /// The per-point width lists do not match the centre line.
    WidthLength {
        /// Points on the centre line.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The start line is outside [0, S).
    BadStart(f64),
    /// A scale factor is not finite and positive.
    BadScale(f64),
}

impl std::fmt::Display for TrackError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrackError::TooFewPoints(n) => {
                write!(f, "a track needs at least 3 distinct points, got {n}")
            }
            TrackError::NonFinite { index } => write!(f, "point {index} is not finite"),
            TrackError::RepeatedPoint { index } => {
                write!(f, "point {index} repeats the point before it")
            }
            TrackError::Open { gap, median } => write!(
                f,
                "the track is open: the last point is {gap:.4} m from the first, more than \
                 {MAX_CLOSING_GAP_RATIO} x the median segment ({median:.4} m); close it or \
                 repeat the first point at the end"
            ),
            TrackError::SelfIntersecting { curve, a, b } => write!(
                f,
                "the {curve} intersects itself: segment {a} crosses segment {b}"
            ),
            TrackError::BorderFolds { curve, index } => write!(
                f,
                "the {curve} folds back at segment {index}: the track is wider than twice its \
                 radius of curvature there"
            ),
            TrackError::BadWidth { index, value } => {
                write!(f, "width at point {index} must be finite and positive, got {value}")
            }
            TrackError::WidthLength { expected, got } => write!(
                f,
                "per-point widths: expected {expected} entries (one per centre-line point), got {got}"
            ),
            TrackError::BadStart(s) => write!(f, "start line s_start = {s} is outside [0, S)"),
            TrackError::BadScale(s) => write!(f, "scale must be finite and positive, got {s}"),
        }
    }
}

impl std::error::Error for TrackError {}

/// A closed race track (see the module documentation for the conventions).
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    name: String,
    points: Vec<Vector2<f64>>,
    s: Vec<f64>,
    tangent: Vec<Vector2<f64>>,
    normal: Vec<Vector2<f64>>,
    half_left: Vec<f64>,
    half_right: Vec<f64>,
    left: Vec<Vector2<f64>>,
    right: Vec<Vector2<f64>>,
    kappa: Vec<f64>,
    length: f64,
    s_start: f64,
    scale: f64,
}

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

/// Rotation by +90 degrees: n = [[0,-1],[1,0]] f.
pub fn left_normal(f: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-f.y, f.x)
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// True when the closed segments p1-p2 and q1-q2 intersect (touching counts).
pub fn segments_intersect(
    p1: &Vector2<f64>,
    p2: &Vector2<f64>,
    q1: &Vector2<f64>,
    q2: &Vector2<f64>,
) -> bool {
    let d1 = cross(&(p2 - p1), &(q1 - p1));
    let d2 = cross(&(p2 - p1), &(q2 - p1));
    let d3 = cross(&(q2 - q1), &(p1 - q1));
    let d4 = cross(&(q2 - q1), &(p2 - q1));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>, d: f64| {
        d == 0.0
            && c.x >= a.x.min(b.x)
            && c.x <= a.x.max(b.x)
            && c.y >= a.y.min(b.y)
            && c.y <= a.y.max(b.y)
    };
    on(p1, p2, q1, d1) || on(p1, p2, q2, d2) || on(q1, q2, p1, d3) || on(q1, q2, p2, d4)
}

/// The first pair of crossing non-adjacent segments of a closed polyline, by a sweep over
/// x-sorted segment bounding boxes (O(N log N + crossings of boxes)).
pub fn first_self_intersection(pts: &[Vector2<f64>]) -> Option<(usize, usize)> {
    let n = pts.len();
    if n < 4 {
        return None;
    }
    let seg = |i: usize| (pts[i], pts[(i + 1) % n]);
    let mut order: Vec<usize> = (0..n).collect();
    let xmin = |i: usize| {
        let (a, b) = seg(i);
        a.x.min(b.x)
    };
    order.sort_by(|&a, &b| xmin(a).total_cmp(&xmin(b)));
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        let (a1, a2) = seg(i);
        let xmax = a1.x.max(a2.x);
        let (ymin, ymax) = (a1.y.min(a2.y), a1.y.max(a2.y));
        for &j in &order[k + 1..] {
            if xmin(j) > xmax {
                break;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                continue;
            }
            let (b1, b2) = seg(j);
            if b1.y.max(b2.y) < ymin || b1.y.min(b2.y) > ymax {
                continue;
            }
            if segments_intersect(&a1, &a2, &b1, &b2) {
                let pair = (i.min(j), i.max(j));
                if found.is_none_or(|f| pair < f) {
                    found = Some(pair);
                }
            }
        }
    }
    found
}

impl Track {
    /// Builds a track from its closed centre line (metres, already scaled), its width and the
    /// start-line arc length. A last point equal to the first is dropped.
    pub fn new(
        name: &str,
        points: &[Vector2<f64>],
        width: TrackWidth,
        s_start: f64,
    ) -> Result<Track, TrackError> {
        let mut pts: Vec<Vector2<f64>> = points.to_vec();
        for (i, p) in pts.iter().enumerate() {
            if !p.x.is_finite() || !p.y.is_finite() {
                return Err(TrackError::NonFinite { index: i });
            }
        }
        let (mut wl, mut wr) = match &width {
            TrackWidth::Constant(w) => {
                if !w.is_finite() || *w <= 0.0 {
                    return Err(TrackError::BadWidth {
                        index: 0,
                        value: *w,
                    });
                }
                (vec![0.5 * w; pts.len()], vec![0.5 * w; pts.len()])
            }
            TrackWidth::PerPoint { left, right } => {
                for l in [left, right] {
                    if l.len() != pts.len() {
                        return Err(TrackError::WidthLength {
                            expected: pts.len(),
                            got: l.len(),
                        });
                    }
                    if let Some((i, v)) = l
                        .iter()
                        .enumerate()
                        .find(|(_, v)| !v.is_finite() || **v <= 0.0)
                    {
                        return Err(TrackError::BadWidth {
                            index: i,
                            value: *v,
                        });
                    }
                }
                (left.clone(), right.clone())
            }
        };
        if pts.len() >= 2 && pts[0] == pts[pts.len() - 1] {
            pts.pop();
            wl.pop();
            wr.pop();
        }
        let n = pts.len();
        if n < 3 {
            return Err(TrackError::TooFewPoints(n));
        }
        let mut seg_len = Vec::with_capacity(n);
        for i in 0..n {
            let l = (pts[(i + 1) % n] - pts[i]).norm();
            if l == 0.0 {
                return Err(TrackError::RepeatedPoint { index: (i + 1) % n });
            }
            seg_len.push(l);
        }
        let mut sorted = seg_len[..n - 1].to_vec();
        sorted.sort_by(f64::total_cmp);
        let median = sorted[sorted.len() / 2];
        let gap = seg_len[n - 1];
        if gap > MAX_CLOSING_GAP_RATIO * median {
            return Err(TrackError::Open { gap, median });
        }
        if let Some((a, b)) = first_self_intersection(&pts) {
            return Err(TrackError::SelfIntersecting {
                curve: "centre line",
                a,
                b,
            });
        }
        let mut s = Vec::with_capacity(n);
        let mut acc = 0.0;
        for l in &seg_len {
            s.push(acc);
            acc += l;
        }
        let length = acc;
        if !(s_start.is_finite() && (0.0..length).contains(&s_start)) {
            return Err(TrackError::BadStart(s_start));
        }
        let tangent: Vec<Vector2<f64>> = (0..n)
            .map(|i| (pts[(i + 1) % n] - pts[(i + n - 1) % n]).normalize())
            .collect();
        let normal: Vec<Vector2<f64>> = tangent.iter().map(left_normal).collect();
        let raw: Vec<f64> = (0..n)
            .map(|i| {
                let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
                2.0 * cross(&(b - a), &(c - b)) / ((b - a).norm() * (c - b).norm() * (c - a).norm())
            })
            .collect();
        let h = CURVATURE_SMOOTHING.min((n - 1) / 2);
        let kappa: Vec<f64> = (0..n)
            .map(|i| {
                let sum: f64 = (0..=2 * h).map(|k| raw[(i + n + k - h) % n]).sum();
                sum / (2 * h + 1) as f64
            })
            .collect();
        let left: Vec<Vector2<f64>> = (0..n).map(|i| pts[i] + normal[i] * wl[i]).collect();
        let right: Vec<Vector2<f64>> = (0..n).map(|i| pts[i] - normal[i] * wr[i]).collect();
        for (curve, border) in [("left border", &left), ("right border", &right)] {
            for i in 0..n {
                let j = (i + 1) % n;
                if (border[j] - border[i]).dot(&(pts[j] - pts[i])) <= 0.0 {
                    return Err(TrackError::BorderFolds { curve, index: i });
                }
            }
            if let Some((a, b)) = first_self_intersection(border) {
                return Err(TrackError::SelfIntersecting { curve, a, b });
            }
        }
        Ok(Track {
            name: name.to_string(),
            points: pts,
            s,
            tangent,
            normal,
            half_left: wl,
            half_right: wr,
            left,
            right,
            kappa,
            length,
            s_start,
            scale: 1.0,
        })
    }

    /// A circle of radius `radius` sampled at `n` points, counter-clockwise, centred at the
    /// origin, starting at (radius, 0) (for tests and demonstrations).
    pub fn circle(radius: f64, n: usize, width: f64) -> Result<Track, TrackError> {
        let pts: Vec<Vector2<f64>> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Vector2::new(radius * a.cos(), radius * a.sin())
            })
            .collect();
        Track::new("circle", &pts, TrackWidth::Constant(width), 0.0)
    }

    /// The same track scaled by `factor` about the origin (lengths and widths multiply by it,
    /// curvature divides).
    pub fn scaled(&self, factor: f64) -> Result<Track, TrackError> {
        if !factor.is_finite() || factor <= 0.0 {
            return Err(TrackError::BadScale(factor));
        }
        let sc = |v: &[Vector2<f64>]| v.iter().map(|p| p * factor).collect::<Vec<_>>();
        let sf = |v: &[f64]| v.iter().map(|x| x * factor).collect::<Vec<_>>();
        Ok(Track {
            name: self.name.clone(),
            points: sc(&self.points),
            s: sf(&self.s),
            tangent: self.tangent.clone(),
            normal: self.normal.clone(),
            half_left: sf(&self.half_left),
            half_right: sf(&self.half_right),
            left: sc(&self.left),
            right: sc(&self.right),
            kappa: self.kappa.iter().map(|k| k / factor).collect(),
            length: self.length * factor,
            s_start: self.s_start * factor,
            scale: self.scale * factor,
        })
    }

    /// Name (from the file).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Number of centre-line points N.
    pub fn len(&self) -> usize {
        self.points.len()
    }
    /// Never true for a valid track (kept for the `len` convention).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Centre-line points T_C,i.
    pub fn points(&self) -> &[Vector2<f64>] {
        &self.points
    }
    /// Arc lengths s_i (s_0 = 0).
    pub fn arc_lengths(&self) -> &[f64] {
        &self.s
    }
    /// Unit tangents f_i.
    pub fn tangents(&self) -> &[Vector2<f64>] {
        &self.tangent
    }
    /// Unit left normals n_i.
    pub fn normals(&self) -> &[Vector2<f64>] {
        &self.normal
    }
    /// Left border points T_L,i.
    pub fn left_border(&self) -> &[Vector2<f64>] {
        &self.left
    }
    /// Right border points T_R,i.
    pub fn right_border(&self) -> &[Vector2<f64>] {
        &self.right
    }
    /// Half-widths to the left border.
    pub fn half_widths_left(&self) -> &[f64] {
        &self.half_left
    }
    /// Half-widths to the right border.
    pub fn half_widths_right(&self) -> &[f64] {
        &self.half_right
    }
    /// Smoothed signed curvature kappa_i, 1/m (positive turning left).
    pub fn curvature(&self) -> &[f64] {
        &self.kappa
    }
    /// kappa_min.
    pub fn kappa_min(&self) -> f64 {
        self.kappa.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// kappa_max.
    pub fn kappa_max(&self) -> f64 {
        self.kappa.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }
    /// Total length S, m.
    pub fn length(&self) -> f64 {
        self.length
    }
    /// Arc length of the start line, m.
    pub fn s_start(&self) -> f64 {
        self.s_start
    }
    /// This track, recorded as scaled by `k` from its file (the coordinates given to
    /// [`Track::new`] already were).
    #[must_use]
    pub fn with_scale(mut self, k: f64) -> Track {
        self.scale = k;
        self
    }

    /// The factor applied to the file's coordinates.
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The narrowest width (left + right) anywhere, m.
    pub fn min_width(&self) -> f64 {
        self.half_left
            .iter()
            .zip(&self.half_right)
            .map(|(l, r)| l + r)
            .fold(f64::INFINITY, f64::min)
    }
    /// The widest half-width, m.
    pub fn max_half_width(&self) -> f64 {
        self.half_left
            .iter()
            .chain(&self.half_right)
            .copied()
            .fold(0.0, f64::max)
    }

    /// Checks that a robot `width_m` wide fits: the narrowest track width must exceed it.
    pub fn validate_for_robot(&self, width_m: f64) -> Result<(), String> {
        let w = self.min_width();
        if !(width_m.is_finite() && width_m > 0.0) {
            return Err(format!("robot width must be positive, got {width_m}"));
        }
        if w <= width_m {
            return Err(format!(
                "track `{}` is {w:.3} m wide at its narrowest, not wider than the robot ({width_m:.3} m); scale it up",
                self.name
            ));
        }
        Ok(())
    }

    /// Wraps an arc length into [0, S).
    pub fn wrap_s(&self, s: f64) -> f64 {
        let r = s.rem_euclid(self.length);
        if r >= self.length {
            0.0
        } else {
            r
        }
    }

    /// Signed arc-length difference a - b wrapped into [-S/2, S/2).
    pub fn ds(&self, a: f64, b: f64) -> f64 {
        let d = (a - b).rem_euclid(self.length);
        if d >= 0.5 * self.length {
            d - self.length
        } else {
            d
        }
    }

    /// Index of the point at or just before arc length `s`.
    pub fn index_at(&self, s: f64) -> usize {
        let s = self.wrap_s(s);
        match self.s.binary_search_by(|x| x.total_cmp(&s)) {
            Ok(i) => i,
            Err(i) => i.saturating_sub(1),
        }
    }

    /// Centre-line point, tangent and curvature at arc length `s` (linear interpolation).
    pub fn at(&self, s: f64) -> (Vector2<f64>, Vector2<f64>, f64) {
        let s = self.wrap_s(s);
        let i = self.index_at(s);
        let n = self.len();
        let j = (i + 1) % n;
        let seg = self.points[j] - self.points[i];
        let t = ((s - self.s[i]) / seg.norm()).clamp(0.0, 1.0);
        let f = (self.tangent[i] * (1.0 - t) + self.tangent[j] * t).normalize();
        let k = self.kappa[i] * (1.0 - t) + self.kappa[j] * t;
        (self.points[i] + seg * t, f, k)
    }

    fn project_segment(&self, p: &Vector2<f64>, i: usize) -> Projection {
        let n = self.len();
        let a = self.points[i];
        let b = self.points[(i + 1) % n];
        let d = b - a;
        let len2 = d.norm_squared();
        let t = ((p - a).dot(&d) / len2).clamp(0.0, 1.0);
        let point = a + d * t;
        let r = p - point;
        let distance = r.norm();
        let side = cross(&d, &r);
        let lateral = if side >= 0.0 { distance } else { -distance };
        let seg_len = len2.sqrt();
        Projection {
            segment: i,
            t,
            s: self.wrap_s(self.s[i] + t * seg_len),
            point,
            lateral,
            distance,
        }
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
        if let Some(h) = hint {
            if 2 * window + 1 < n {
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
        let mut best = self.project_segment(p, 0);
        for i in 1..n {
            let pr = self.project_segment(p, i);
            if pr.distance < best.distance {
                best = pr;
            }
        }
        best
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

    /// How far `p` lies outside the track (0 when inside), m: the signed lateral offset beyond
    /// the interpolated half-width of the side it is on.
    pub fn outside_distance(&self, p: &Vector2<f64>, hint: Option<usize>) -> (f64, Projection) {
        let pr = self.project(p, hint);
        let n = self.len();
        let j = (pr.segment + 1) % n;
        let lerp = |w: &[f64]| w[pr.segment] * (1.0 - pr.t) + w[j] * pr.t;
        let depth = if pr.lateral >= 0.0 {
            pr.lateral - lerp(&self.half_left)
        } else {
            -pr.lateral - lerp(&self.half_right)
        };
        (depth.max(0.0), pr)
    }
}
