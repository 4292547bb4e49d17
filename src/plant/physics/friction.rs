//! The Coulomb wheel-contact solve: a velocity-level complementarity problem over the two wheels'
//! (longitudinal, lateral) contact impulses, each in its friction disc, by block projected
//! Gauss-Seidel with an exact solve of each wheel's 2x2 block.
//!
//! With W = J M^-1 J^T (4x4, rows x_r, y_r, x_l, y_l) and b = J q the slip velocities before the
//! impulses, the impulses P minimise (1/2) P^T W P + b^T P over the product of the discs
//! |P_i| <= c_i = mu N_i h. This is the discrete maximal-dissipation principle: at the minimum
//! each wheel either sticks (post slip velocity zero, |P_i| <= c_i) or slides with its impulse on
//! the disc, opposite to its post slip velocity (KKT: W_ii P_i + r_i = -kappa_i P_i,
//! kappa_i >= 0). The two lateral rows are the same row of J (the lateral velocity is the same at
//! every point of the axle), so W is singular and only the sum of the lateral impulses enters
//! the motion; each 2x2 block W_ii is positive definite.

use nalgebra::{Matrix2, Matrix4, Vector2, Vector4};

/// Gauss-Seidel sweeps at most.
pub const MAX_SWEEPS: usize = 200;

/// A sweep that moves no impulse by more than this fraction of the largest disc radius ends the
/// iteration.
pub const SWEEP_TOLERANCE: f64 = 1e-13;

/// The minimiser of (1/2) p^T A p + b^T p over the disc |p| <= c (A symmetric positive definite),
/// and whether it lies on the disc's edge (the contact slides). On the edge the minimiser is
/// p = -(A + kappa I)^-1 b with |p| = c, kappa > 0 found by Newton's method on
/// 1/c - 1/|p(kappa)| (convex and decreasing in kappa, so Newton from kappa = 0 approaches the
/// root from below, monotonically; the trust-region secular equation of More and Sorensen).
pub fn disc_qp(a: &Matrix2<f64>, b: &Vector2<f64>, c: f64) -> (Vector2<f64>, bool) {
    if c <= 0.0 {
        return (Vector2::zeros(), b.norm() > 0.0);
    }
    let solve = |kappa: f64| -> Vector2<f64> {
        let (p, q, s) = (a[(0, 0)] + kappa, a[(0, 1)], a[(1, 1)] + kappa);
        let det = p * s - q * q;
        -Vector2::new(s * b[0] - q * b[1], p * b[1] - q * b[0]) / det
    };
    let free = solve(0.0);
    if free.norm() <= c {
        return (free, false);
    }
    let mut kappa = 0.0;
    let mut p = free;
    for _ in 0..100 {
        let n = p.norm();
        // d|p|/dkappa = -p^T (A + kappa I)^-1 p / |p|.
        let m = Matrix2::new(
            a[(0, 0)] + kappa,
            a[(0, 1)],
            a[(1, 0)],
            a[(1, 1)] + kappa,
        );
        let inv_p = m.try_inverse().map_or(Vector2::zeros(), |mi| mi * p);
        let dn = -p.dot(&inv_p) / n;
        let psi = 1.0 / c - 1.0 / n;
        let dpsi = dn / (n * n);
        let step = -psi / dpsi;
        if !step.is_finite() {
            break;
        }
        kappa += step;
        p = solve(kappa);
        if step.abs() <= 1e-15 * kappa {
            break;
        }
    }
    let n = p.norm();
    (if n > 0.0 { p * (c / n) } else { p }, true)
}

/// The result of [`solve_cones`].
#[derive(Clone, Copy, Debug)]
pub struct ConeSolution {
    /// Impulses (x_r, y_r, x_l, y_l), N s.
    pub p: Vector4<f64>,
    /// (right, left): the impulse ends on its disc's edge.
    pub on_cone: [bool; 2],
    /// Gauss-Seidel sweeps done.
    pub sweeps: usize,
}

/// The block projected Gauss-Seidel solve of the module docs, starting from `start` projected
/// onto the discs.
pub fn solve_cones(
    w: &Matrix4<f64>,
    b: &Vector4<f64>,
    cones: [f64; 2],
    start: Vector4<f64>,
) -> ConeSolution {
    let mut p = start;
    for (i, &c) in cones.iter().enumerate() {
        let n = p[2 * i].hypot(p[2 * i + 1]);
        if n > c {
            let s = if n > 0.0 { c / n } else { 0.0 };
            p[2 * i] *= s;
            p[2 * i + 1] *= s;
        }
    }
    let blocks = [
        w.fixed_view::<2, 2>(0, 0).into_owned(),
        w.fixed_view::<2, 2>(2, 2).into_owned(),
    ];
    let scale = cones[0].max(cones[1]);
    let mut on_cone = [false; 2];
    let mut sweeps = 0;
    while sweeps < MAX_SWEEPS {
        sweeps += 1;
        let mut change: f64 = 0.0;
        for i in 0..2 {
            let (own, other) = (2 * i, 2 - 2 * i);
            let others = Vector2::new(p[other], p[other + 1]);
            let r = Vector2::new(b[own], b[own + 1])
                + w.fixed_view::<2, 2>(own, other).into_owned() * others;
            let (new, edge) = disc_qp(&blocks[i], &r, cones[i]);
            change = change
                .max((new[0] - p[own]).abs())
                .max((new[1] - p[own + 1]).abs());
            p[own] = new[0];
            p[own + 1] = new[1];
            on_cone[i] = edge;
        }
        if change <= SWEEP_TOLERANCE * scale {
            break;
        }
    }
    ConeSolution { p, on_cone, sweeps }
}
