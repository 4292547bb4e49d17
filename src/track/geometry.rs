//! The [`Track`] value: centre line, arc lengths, tangents, normals, half-widths, borders and
//! curvature, with the centre line also held as a closed parry polyline for the projection
//! queries of [`super::projection`].

use nalgebra::Vector2;
use parry2d_f64::math::Vector as PVec;
use parry2d_f64::shape::Polyline;

/// Rotation by +90 degrees: n = [[0,-1],[1,0]] f.
pub fn left_normal(f: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-f.y, f.x)
}

/// The z-component of the cross product a x b.
pub(super) fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// A point as parry's vector type.
pub(super) fn to_parry(p: &Vector2<f64>) -> PVec {
    PVec::new(p.x, p.y)
}

/// A parry vector as ours.
pub(super) fn from_parry(p: PVec) -> Vector2<f64> {
    Vector2::new(p.x, p.y)
}

/// A closed parry polyline through `pts`: segment i runs from point i to point i + 1 (mod N),
/// so parry's segment index is our segment index.
pub(super) fn closed_polyline(pts: &[Vector2<f64>]) -> Polyline {
    let n = pts.len() as u32;
    let vertices = pts.iter().map(to_parry).collect();
    let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
    Polyline::new(vertices, Some(indices))
}

/// The centre line as a parry polyline. It is built from [`Track::points`] and nothing else, so
/// two tracks with equal points have equal polylines: equality compares nothing here.
#[derive(Clone, Debug)]
pub(super) struct CentrePolyline(pub(super) Polyline);

impl PartialEq for CentrePolyline {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

/// A closed race track (see the module documentation for the conventions).
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    pub(super) name: String,
    pub(super) points: Vec<Vector2<f64>>,
    pub(super) s: Vec<f64>,
    pub(super) tangent: Vec<Vector2<f64>>,
    pub(super) normal: Vec<Vector2<f64>>,
    pub(super) half_left: Vec<f64>,
    pub(super) half_right: Vec<f64>,
    pub(super) left: Vec<Vector2<f64>>,
    pub(super) right: Vec<Vector2<f64>>,
    pub(super) kappa: Vec<f64>,
    pub(super) length: f64,
    pub(super) s_start: f64,
    pub(super) scale: f64,
    pub(super) intended_scale: f64,
    pub(super) centre: CentrePolyline,
}

impl Track {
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
    /// The closed centre line as a parry polyline (segment i from point i to point i + 1 mod N).
    pub fn centre_polyline(&self) -> &Polyline {
        &self.centre.0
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
    /// This track, recorded as meant to be raced at scale `k` (its file's `intended_scale`).
    #[must_use]
    pub fn with_intended_scale(mut self, k: f64) -> Track {
        self.intended_scale = k;
        self
    }
    /// The factor applied to the file's coordinates (1 for a track built in code).
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The factor a racing scene applies when it names no `scale` (the track file's
    /// `intended_scale`; 1 for a track built in code).
    pub fn intended_scale(&self) -> f64 {
        self.intended_scale
    }
    /// The narrowest width (left + right) anywhere, m.
    pub fn min_width(&self) -> f64 {
        self.half_left
            .iter()
            .zip(&self.half_right)
            .map(|(l, r)| l + r)
            .fold(f64::INFINITY, f64::min)
    }
    /// The narrowest half-width on either side, m.
    pub fn min_half_width(&self) -> f64 {
        self.half_left
            .iter()
            .chain(&self.half_right)
            .copied()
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

    /// The pose on the start line: the centre-line point at [`Track::s_start`], heading along
    /// the centre line's tangent there.
    pub fn start_pose(&self) -> crate::model::Pose {
        let (p0, f0, _) = self.at(self.s_start());
        crate::model::Pose {
            x: p0.x,
            y: p0.y,
            theta: f0.y.atan2(f0.x),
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
}
