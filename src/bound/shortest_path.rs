//! The shortest closed polygon through the corridor's cross-sections, as an SOCP:
//!
//!   minimise sum_i t_i  subject to  ||p_(i+1) - p_i|| <= t_i,  p_i = c_i + alpha_i n_i,
//!   lo_i <= alpha_i <= hi_i  (i + 1 taken mod N).
//!
//! Variables alpha_0..alpha_(N-1), then t_0..t_(N-1). The length reported is the smaller of
//! the dual objective (by weak duality no feasible polygon is shorter, up to Clarabel's dual
//! residual) and the exact length of the primal polygon with its offsets clipped to the
//! sections (a feasible polygon, so no shorter than the optimum): whichever the solver's
//! rounding favours, the reported length does not exceed the optimum by more than the
//! solver's tolerance.

use super::corridor::Corridor;
use super::socp::{Affine, Socp};
use super::BoundError;

/// The shortest polygon: its offsets on the sections and its length.
#[derive(Clone, Debug, PartialEq)]
pub struct ShortestPath {
    /// Offsets alpha_i along the kept sections' normals, m.
    pub alpha: Vec<f64>,
    /// Length of the shortest closed polygon, m (see the module documentation).
    pub length: f64,
}

/// Length of the closed polygon through `pts`, m.
pub fn closed_length(pts: &[nalgebra::Vector2<f64>]) -> f64 {
    let n = pts.len();
    (0..n).map(|i| (pts[(i + 1) % n] - pts[i]).norm()).sum()
}

/// Solves the SOCP of the module documentation on `corridor`.
pub fn shortest_path(corridor: &Corridor) -> Result<ShortestPath, BoundError> {
    let s = &corridor.sections;
    let n = s.len();
    let alpha = |i: usize| i;
    let t = |i: usize| n + i;
    let mut prog = Socp::new(2 * n);
    let mut bounds = Vec::with_capacity(2 * n);
    for (i, sec) in s.iter().enumerate() {
        prog.linear_cost(t(i), 1.0);
        bounds.push(Affine::var(alpha(i), 1.0).plus_constant(-sec.lo));
        bounds.push(Affine::var(alpha(i), -1.0).plus_constant(sec.hi));
    }
    prog.nonnegative(&bounds);
    for i in 0..n {
        let j = (i + 1) % n;
        let d = s[j].centre - s[i].centre;
        // p_j - p_i = (c_j - c_i) + alpha_j n_j - alpha_i n_i, one row per coordinate.
        let coord = |k: usize| {
            Affine::constant(d[k])
                .plus(alpha(j), s[j].normal[k])
                .plus(alpha(i), -s[i].normal[k])
        };
        prog.second_order(&[Affine::var(t(i), 1.0), coord(0), coord(1)]);
    }
    let sol = prog.solve("shortest path")?;
    let alpha: Vec<f64> = s
        .iter()
        .enumerate()
        .map(|(i, sec)| sol.x[i].clamp(sec.lo, sec.hi))
        .collect();
    let primal = closed_length(&corridor.points(&alpha));
    Ok(ShortestPath {
        alpha,
        length: primal.min(sol.dual),
    })
}
