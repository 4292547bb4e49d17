//! Building and validating a [`Track`] from its centre line and width: closure, arc lengths,
//! tangents, normals, smoothed curvature, borders, and the checks that reject open,
//! self-intersecting or folding tracks.

use super::geometry::{closed_polyline, cross, left_normal, to_parry, CentrePolyline};
use super::{Track, TrackError};
use nalgebra::Vector2;
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::Polyline;

/// Largest allowed gap between the last and the first point, as a multiple of the median
/// segment length, for the implied closing segment.
pub const MAX_CLOSING_GAP_RATIO: f64 = 3.0;

/// Largest spread of a centre line's points about one straight line, relative to the line's
/// extent, at which they count as lying on that line (and the track is refused): the points'
/// largest distance from the line through the first point and the point farthest from it,
/// divided by that distance. Points computed on a line are on it up to rounding (about 1e-16);
/// any real track is far above 1e-12.
pub const MAX_COLLINEAR_SPREAD: f64 = 1e-12;

/// Points on each side of the circular moving average applied to the raw curvature.
pub const CURVATURE_SMOOTHING: usize = 2;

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
/// x-sorted segment bounding boxes (O(N log N + crossings of boxes)). parry has no
/// self-intersection query for polylines, so this one is ours.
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

/// Per-point half-widths from explicit borders: each centre-line point's distance to the left
/// and to the right border, each a closed polyline (parry's polyline point query).
pub fn widths_from_borders(
    pts: &[Vector2<f64>],
    left: &[Vector2<f64>],
    right: &[Vector2<f64>],
) -> TrackWidth {
    let dist = |poly: &Polyline, p: &Vector2<f64>| {
        let q = to_parry(p);
        (poly.project_local_point(q, false).point - q).length()
    };
    let (left, right) = (closed_polyline(left), closed_polyline(right));
    TrackWidth::PerPoint {
        left: pts.iter().map(|p| dist(&left, p)).collect(),
        right: pts.iter().map(|p| dist(&right, p)).collect(),
    }
}

/// The first centre-line point whose nearest point on `border` (closed) is not on the side the
/// border belongs to: strictly left of the local direction of travel p_(i+1) - p_(i-1) for the
/// left border (`left` true), strictly right for the right one. `None` when every point sees
/// its border on its own side.
pub fn border_on_wrong_side(
    pts: &[Vector2<f64>],
    border: &[Vector2<f64>],
    left: bool,
) -> Option<usize> {
    let n = pts.len();
    let poly = closed_polyline(border);
    (0..n).find(|&i| {
        let p = pts[i];
        let t = pts[(i + 1) % n] - pts[(i + n - 1) % n];
        let q = poly.project_local_point(to_parry(&p), false).point;
        let side = cross(&t, &(Vector2::new(q.x, q.y) - p));
        if left {
            side <= 0.0
        } else {
            side >= 0.0
        }
    })
}

/// The extent of the points (the largest distance from the first) and their largest distance
/// from the line through the first point and the point farthest from it, m.
fn spread_about_a_line(pts: &[Vector2<f64>]) -> (f64, f64) {
    let p0 = pts[0];
    let far = pts
        .iter()
        .max_by(|a, b| (*a - p0).norm().total_cmp(&(*b - p0).norm()))
        .copied()
        .unwrap_or(p0);
    let d = far - p0;
    let extent = d.norm();
    if extent == 0.0 {
        return (0.0, 0.0);
    }
    let off = pts
        .iter()
        .map(|p| cross(&d, &(p - p0)).abs() / extent)
        .fold(0.0, f64::max);
    (extent, off)
}

/// The half-widths to the left and to the right at each of `n` points, checked.
fn half_widths(width: &TrackWidth, n: usize) -> Result<(Vec<f64>, Vec<f64>), TrackError> {
    match width {
        TrackWidth::Constant(w) => {
            if !w.is_finite() || *w <= 0.0 {
                return Err(TrackError::BadWidth {
                    index: 0,
                    value: *w,
                });
            }
            Ok((vec![0.5 * w; n], vec![0.5 * w; n]))
        }
        TrackWidth::PerPoint { left, right } => {
            for l in [left, right] {
                if l.len() != n {
                    return Err(TrackError::WidthLength {
                        expected: n,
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
            Ok((left.clone(), right.clone()))
        }
    }
}

/// Segment lengths of the closed centre line, after checking it has no repeated point, is
/// closed, and does not cross itself.
fn closed_segment_lengths(pts: &[Vector2<f64>]) -> Result<Vec<f64>, TrackError> {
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
    let (extent, spread) = spread_about_a_line(pts);
    // Refused unless above the bound (a NaN from overflowing coordinates is refused too).
    if spread.partial_cmp(&(MAX_COLLINEAR_SPREAD * extent)) != Some(std::cmp::Ordering::Greater) {
        return Err(TrackError::Collinear { extent, spread });
    }
    if let Some((a, b)) = first_self_intersection(pts) {
        return Err(TrackError::SelfIntersecting {
            curve: "centre line",
            a,
            b,
        });
    }
    Ok(seg_len)
}

/// Signed Menger curvature of each point and its two neighbours, smoothed by a circular moving
/// average over [`CURVATURE_SMOOTHING`] points on each side.
fn smoothed_curvature(pts: &[Vector2<f64>]) -> Vec<f64> {
    let n = pts.len();
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            2.0 * cross(&(b - a), &(c - b)) / ((b - a).norm() * (c - b).norm() * (c - a).norm())
        })
        .collect();
    let h = CURVATURE_SMOOTHING.min((n - 1) / 2);
    (0..n)
        .map(|i| {
            let sum: f64 = (0..=2 * h).map(|k| raw[(i + n + k - h) % n]).sum();
            sum / (2 * h + 1) as f64
        })
        .collect()
}

/// Rejects a border that runs backwards against the centre line or crosses itself.
fn check_border(
    curve: &'static str,
    border: &[Vector2<f64>],
    pts: &[Vector2<f64>],
) -> Result<(), TrackError> {
    let n = pts.len();
    for i in 0..n {
        let j = (i + 1) % n;
        if (border[j] - border[i]).dot(&(pts[j] - pts[i])) <= 0.0 {
            return Err(TrackError::BorderFolds { curve, index: i });
        }
    }
    if let Some((a, b)) = first_self_intersection(border) {
        return Err(TrackError::SelfIntersecting { curve, a, b });
    }
    Ok(())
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
        if let Some(i) = pts
            .iter()
            .position(|p| !p.x.is_finite() || !p.y.is_finite())
        {
            return Err(TrackError::NonFinite { index: i });
        }
        let (mut wl, mut wr) = half_widths(&width, pts.len())?;
        if pts.len() >= 2 && pts[0] == pts[pts.len() - 1] {
            pts.pop();
            wl.pop();
            wr.pop();
        }
        let seg_len = closed_segment_lengths(&pts)?;
        let n = pts.len();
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
        let kappa = smoothed_curvature(&pts);
        let left: Vec<Vector2<f64>> = (0..n).map(|i| pts[i] + normal[i] * wl[i]).collect();
        let right: Vec<Vector2<f64>> = (0..n).map(|i| pts[i] - normal[i] * wr[i]).collect();
        check_border("left border", &left, &pts)?;
        check_border("right border", &right, &pts)?;
        let centre = CentrePolyline(closed_polyline(&pts));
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
            intended_scale: 1.0,
            centre,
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
    /// curvature divides; the intended scale is kept).
    pub fn scaled(&self, factor: f64) -> Result<Track, TrackError> {
        if !factor.is_finite() || factor <= 0.0 {
            return Err(TrackError::BadScale(factor));
        }
        let sc = |v: &[Vector2<f64>]| v.iter().map(|p| p * factor).collect::<Vec<_>>();
        let sf = |v: &[f64]| v.iter().map(|x| x * factor).collect::<Vec<_>>();
        let points = sc(&self.points);
        let centre = CentrePolyline(closed_polyline(&points));
        Ok(Track {
            name: self.name.clone(),
            points,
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
            intended_scale: self.intended_scale,
            centre,
        })
    }
}
