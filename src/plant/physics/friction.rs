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

/// One wheel's 2x2 block A = W_ii (symmetric positive definite), kept in its eigenbasis
/// A = Q diag(a) Q^T for the disc problem.
#[derive(Clone, Copy, Debug)]
pub struct DiscBlock {
    /// Eigenvectors (columns).
    q: Matrix2<f64>,
    /// Eigenvalues.
    a: [f64; 2],
}

impl DiscBlock {
    /// The block of `w` at rows and columns `at`, `at + 1`.
    pub fn new(w: &Matrix4<f64>, at: usize) -> DiscBlock {
        let eig = w.fixed_view::<2, 2>(at, at).into_owned().symmetric_eigen();
        DiscBlock {
            q: eig.eigenvectors,
            a: [eig.eigenvalues[0], eig.eigenvalues[1]],
        }
    }

    /// The minimiser of (1/2) p^T A p + b^T p over the disc |p| <= c, and whether it lies on
    /// the disc's edge (the contact slides). With beta = Q^T b, the unconstrained minimiser is
    /// p = -Q (beta_j / a_j); on the edge it is p = -Q (beta_j / (a_j + kappa)) with |p| = c,
    /// kappa > 0 found by Newton's method on psi = 1/c - 1/|p(kappa)| (convex and decreasing in
    /// kappa, so Newton from kappa = 0 approaches the root from below, monotonically: the
    /// trust-region secular equation of More and Sorensen).
    pub fn solve(&self, b: &Vector2<f64>, c: f64) -> (Vector2<f64>, bool) {
        if c <= 0.0 {
            return (Vector2::zeros(), b.norm() > 0.0);
        }
        let beta = self.q.transpose() * b;
        let at = |kappa: f64| -> Vector2<f64> {
            Vector2::new(beta[0] / (self.a[0] + kappa), beta[1] / (self.a[1] + kappa))
        };
        let free = at(0.0);
        if free.norm() <= c {
            return (-(self.q * free), false);
        }
        let mut kappa = 0.0;
        let mut y = free;
        for _ in 0..100 {
            let n = y.norm();
            // dn/dkappa = -sum beta_j^2 / (a_j + kappa)^3 / n.
            let dn = -(y[0] * y[0] / (self.a[0] + kappa) + y[1] * y[1] / (self.a[1] + kappa)) / n;
            let step = -(1.0 / c - 1.0 / n) / (dn / (n * n));
            if !step.is_finite() {
                break;
            }
            kappa += step;
            y = at(kappa);
            if step.abs() <= 1e-15 * kappa {
                break;
            }
        }
        let n = y.norm();
        let y = if n > 0.0 { y * (c / n) } else { y };
        (-(self.q * y), true)
    }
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
    blocks: &[DiscBlock; 2],
    b: &Vector4<f64>,
    cones: [f64; 2],
    start: Vector4<f64>,
) -> ConeSolution {
    // The warm start projected onto the discs. (cargo-mutants: scaling the wrong components here
    // survives the tests. The start is only where the sweeps begin: every minimiser moves the
    // robot the same (two minimisers of a convex quadratic differ by a null vector of
    // W = J M^-1 J^T, hence of J^T), but which one the sweeps reach, i.e. how the lateral
    // impulse is split between the wheels (W's singularity leaves it free), can depend on it.)
    let mut p = start;
    for (i, &c) in cones.iter().enumerate() {
        let n = p[2 * i].hypot(p[2 * i + 1]);
        if n > c {
            let s = if n > 0.0 { c / n } else { 0.0 };
            p[2 * i] *= s;
            p[2 * i + 1] *= s;
        }
    }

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
            let (new, edge) = blocks[i].solve(&r, cones[i]);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A wheel with no normal load (lifted: disc radius 0) carries no impulse; it counts as
    /// sliding exactly when something asks it for one (b != 0), as a wheel on a friction cone
    /// of zero width does.
    #[test]
    fn unloaded_wheel_slides_when_asked_for_an_impulse() {
        let w = Matrix4::from_diagonal(&Vector4::new(2.0, 3.0, 2.0, 3.0));
        let block = DiscBlock::new(&w, 0);
        assert_eq!(
            block.solve(&Vector2::new(0.5, -0.2), 0.0),
            (Vector2::zeros(), true)
        );
        assert_eq!(
            block.solve(&Vector2::zeros(), 0.0),
            (Vector2::zeros(), false)
        );
    }
}
