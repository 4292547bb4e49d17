//! Clipping of points and polylines to a rectangular window (plotters does not clip).

/// An axis-aligned window `[x0, x1] x [y0, y1]` in axis space.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Window {
    pub(crate) x0: f64,
    pub(crate) x1: f64,
    pub(crate) y0: f64,
    pub(crate) y1: f64,
}

impl Window {
    /// Whether the point lies in the window (boundary included, with a tiny tolerance).
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        let ex = 1e-12 * (self.x1 - self.x0).abs();
        let ey = 1e-12 * (self.y1 - self.y0).abs();
        x >= self.x0 - ex && x <= self.x1 + ex && y >= self.y0 - ey && y <= self.y1 + ey
    }

    /// Liang-Barsky clipping of the segment `p`-`q`; `None` when it misses the window.
    pub(crate) fn clip_segment(
        &self,
        p: (f64, f64),
        q: (f64, f64),
    ) -> Option<((f64, f64), (f64, f64))> {
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let mut t0 = 0.0f64;
        let mut t1 = 1.0f64;
        for (pk, qk) in [
            (-dx, p.0 - self.x0),
            (dx, self.x1 - p.0),
            (-dy, p.1 - self.y0),
            (dy, self.y1 - p.1),
        ] {
            if pk == 0.0 {
                if qk < 0.0 {
                    return None;
                }
            } else {
                let r = qk / pk;
                if pk < 0.0 {
                    t0 = t0.max(r);
                } else {
                    t1 = t1.min(r);
                }
            }
        }
        if t0 > t1 {
            return None;
        }
        let at = |t: f64| {
            if t == 0.0 {
                p
            } else if t == 1.0 {
                q
            } else {
                (p.0 + t * dx, p.1 + t * dy)
            }
        };
        Some((at(t0), at(t1)))
    }

    /// Clip a polyline of finite points into the visible pieces.
    pub(crate) fn clip_polyline(&self, points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
        let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
        let mut current: Vec<(f64, f64)> = Vec::new();
        for pair in points.windows(2) {
            match self.clip_segment(pair[0], pair[1]) {
                Some((a, b)) => {
                    if current.last() != Some(&a) {
                        if current.len() >= 2 {
                            pieces.push(std::mem::take(&mut current));
                        }
                        current.clear();
                        current.push(a);
                    }
                    current.push(b);
                }
                None => {
                    if current.len() >= 2 {
                        pieces.push(std::mem::take(&mut current));
                    }
                    current.clear();
                }
            }
        }
        if current.len() >= 2 {
            pieces.push(current);
        }
        pieces
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const UNIT: Window = Window {
        x0: 0.0,
        x1: 1.0,
        y0: 0.0,
        y1: 1.0,
    };

    #[test]
    fn segment_crossing_is_cut_at_the_border() {
        let (a, b) = UNIT.clip_segment((-1.0, 0.5), (2.0, 0.5)).unwrap();
        assert_eq!(a, (0.0, 0.5));
        assert_eq!(b, (1.0, 0.5));
        assert!(UNIT.clip_segment((-1.0, 2.0), (2.0, 2.0)).is_none());
    }

    #[test]
    fn polyline_leaving_and_returning_splits() {
        let pts = [(0.2, 0.5), (0.5, 2.0), (0.8, 0.5)];
        assert_eq!(UNIT.clip_polyline(&pts).len(), 2);
    }
}
