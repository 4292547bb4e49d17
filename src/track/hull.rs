//! The convex hull's perimeter of a point set, and the shortest length a lap can have.

use super::Track;
use nalgebra::Vector2;

/// Perimeter of the convex hull of `points`, m (Andrew's monotone chain).
pub fn hull_perimeter(points: &[Vector2<f64>]) -> f64 {
    let mut p: Vec<(f64, f64)> = points.iter().map(|v| (v.x, v.y)).collect();
    p.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    p.dedup();
    if p.len() < 2 {
        return 0.0;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            (b.0 - a.0).hypot(b.1 - a.1)
        })
        .sum()
}

impl Track {
    /// The shortest closed lap, m: a closed curve that winds once around the track's inner
    /// border is no shorter than the perimeter of that border's convex hull, and the inner
    /// border is the one with the smaller hull. (A lap timed from the start line back to it
    /// need not close: it is shorter by at most the gap between its two crossing points.)
    pub fn min_lap_length(&self) -> f64 {
        hull_perimeter(self.left_border()).min(hull_perimeter(self.right_border()))
    }
}
