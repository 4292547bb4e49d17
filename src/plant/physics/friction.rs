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
            // By the time the step is this small Newton has reached |y| = c to a few ulps
            // (n > 0 on the edge); the rescale below puts y on the edge exactly.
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
    // The warm start projected onto the discs. The start is only where the sweeps begin: wheel
    // i's block solve reads only the other wheel's impulse, so the right wheel's start enters
    // nothing but the first sweep's change; and every minimiser moves the robot the same (two
    // minimisers of a convex quadratic differ by a null vector of W = J M^-1 J^T, hence of
    // J^T).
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
        // The tolerance is relative to the larger disc: with discs of 0.01-0.3 N s the sweeps
        // stop when no impulse moves by more than 1e-15 to 3e-14 N s.
        if change <= SWEEP_TOLERANCE * scale {
            break;
        }
    }
    ConeSolution { p, on_cone, sweeps }
}

#[cfg(test)]
mod tests {
    //! The disc solve and the Gauss-Seidel solve against references that share no code with
    //! them: each wheel's disc problem by bisection on the multiplier with a plain matrix
    //! inverse, and the coupled problem by its KKT conditions (sufficient for this convex
    //! problem), on W = J M^-1 J^T built here from the Table I robot.
    use super::*;
    use crate::numeric::{bisect, Stop};
    use crate::robot::Robot;
    use nalgebra::SMatrix;

    /// The symmetric matrix with eigenvalues `a0`, `a1` and first eigenvector at `angle`.
    fn spd(a0: f64, a1: f64, angle: f64) -> Matrix2<f64> {
        let (s, c) = angle.sin_cos();
        let q = Matrix2::new(c, -s, s, c);
        q * Matrix2::new(a0, 0.0, 0.0, a1) * q.transpose()
    }

    /// The minimiser of (1/2) p^T A p + b^T p over |p| <= c by the textbook route: the free
    /// minimiser -A^-1 b if it fits, else -(A + kappa I)^-1 b with |p| = c, kappa found by
    /// bisection (|p(kappa)| decreases in kappa and is at most |b| / kappa).
    fn disc_reference(a: &Matrix2<f64>, b: &Vector2<f64>, c: f64) -> (Vector2<f64>, bool) {
        let p_of = |k: f64| -((a + Matrix2::identity() * k).try_inverse().unwrap() * b);
        if p_of(0.0).norm() <= c {
            return (p_of(0.0), false);
        }
        let inside = |k: f64| p_of(k).norm() <= c;
        let kappa = bisect(0.0, b.norm() / c, Stop::Halvings(200), inside).mid();
        (p_of(kappa), true)
    }

    /// A 4x4 matrix with `a` as its first diagonal block (the solve reads only that block).
    fn embed(a: &Matrix2<f64>) -> Matrix4<f64> {
        let mut w = Matrix4::identity();
        w.fixed_view_mut::<2, 2>(0, 0).copy_from(a);
        w
    }

    /// Over conditioning 1 to 1e3, eigenbases at several angles, every direction of b and
    /// discs from well inside to far outside the free minimiser, the disc solve returns the
    /// bisection reference and its edge flag. Both solve the same scalar equation to a few
    /// ulps of kappa; 1e-10 c leaves room for the conditioning (|dp/dkappa| <= |p| / a_min).
    #[test]
    fn disc_solve_matches_the_bisection_reference() {
        let mut edges = [0usize; 2];
        for (a0, a1) in [(1.0, 1.0), (0.5, 40.0), (3.0, 3.0e3), (250.0, 2.0)] {
            for angle in [0.0, 0.3, 1.1, 2.5] {
                let a = spd(a0, a1, angle);
                let block = DiscBlock::new(&embed(&a), 0);
                for k in 0..8 {
                    let phi = 0.7 + k as f64 * std::f64::consts::FRAC_PI_4;
                    for mag in [0.1, 1.0, 10.0] {
                        let b = Vector2::new(phi.cos(), phi.sin()) * mag;
                        for c in [0.002, 0.05, 0.5, 5.0, 50.0] {
                            let (p, edge) = block.solve(&b, c);
                            let (p_ref, edge_ref) = disc_reference(&a, &b, c);
                            assert_eq!(edge, edge_ref, "A {a} b {b} c {c}");
                            assert!(
                                (p - p_ref).norm() <= 1e-10 * c,
                                "A {a} b {b} c {c}: {p} vs {p_ref}"
                            );
                            edges[usize::from(edge)] += 1;
                        }
                    }
                }
            }
        }
        // Both regimes were exercised.
        assert!(edges[0] > 50 && edges[1] > 50, "{edges:?}");
    }

    /// W = J M^-1 J^T of the per-wheel rows (x_r, y_r, x_l, y_l) for the Table I robot with
    /// the c.g. `d` ahead of the axle, written out from the slip velocities of the physics
    /// plant's module docs.
    fn robot_w(d: f64) -> (Matrix4<f64>, SMatrix<f64, 4, 5>) {
        let robot = Robot::table1().with_cg_offset(d);
        let m = robot.total_mass();
        let xg = robot.com_offset();
        let i_cm = robot.yaw_inertia - m * xg * xg;
        let (r, half, iw) = (
            robot.wheel_radius,
            0.5 * robot.wheel_separation,
            robot.wheel_inertia,
        );
        #[rustfmt::skip]
        let j = SMatrix::<f64, 4, 5>::from_row_slice(&[
            1.0, 0.0, half, -r, 0.0,
            0.0, 1.0, -xg, 0.0, 0.0,
            1.0, 0.0, -half, 0.0, -r,
            0.0, 1.0, -xg, 0.0, 0.0,
        ]);
        let minv =
            SMatrix::<f64, 5, 5>::from_diagonal(&SMatrix::<f64, 5, 1>::from_column_slice(&[
                1.0 / m,
                1.0 / m,
                1.0 / i_cm,
                1.0 / iw,
                1.0 / iw,
            ]));
        (j * minv * j.transpose(), j)
    }

    /// The coupled solve meets the KKT conditions of min (1/2) P^T W P + b^T P over the two
    /// discs, wheel by wheel with g_i = (W P + b)_i: a wheel inside its disc has g_i = 0; a
    /// wheel on its edge has g_i = -kappa_i P_i, kappa_i >= 0 (g_i anti-parallel to P_i). The
    /// iteration stops when a sweep moves no impulse by more than 1e-13 of the largest disc, so
    /// g is zero to about |W| 1e-13 c / (1 - rate); 1e-8 |W| c_max allows a contraction rate
    /// up to 1 - 1e-5 per sweep.
    #[test]
    fn gauss_seidel_meets_the_kkt_conditions() {
        let mut slid = [0usize; 2];
        for d in [-0.05, 0.0, 0.04] {
            let (w, j) = robot_w(d);
            let blocks = [DiscBlock::new(&w, 0), DiscBlock::new(&w, 2)];
            let w_norm = w.norm();
            // (u_f, u_l, omega, omega_w,r, omega_w,l): a launch with the wheels spinning
            // ahead, a sideways slide, a spin on the spot, one wheel locked.
            let states = [
                [0.0, 0.0, 0.0, 40.0, 38.0],
                [1.0, 0.6, 0.3, 20.0, 22.0],
                [0.0, 0.0, 2.0, 3.0, -3.0],
                [1.2, -0.2, -0.5, 0.0, 25.0],
            ];
            for s in states {
                let b = j * SMatrix::<f64, 5, 1>::from_column_slice(&s);
                for cones in [[0.01, 0.01], [0.2, 0.03], [0.0, 0.05], [1e-4, 0.3]] {
                    let sol = solve_cones(&w, &blocks, &b, cones, Vector4::zeros());
                    let g = w * sol.p + b;
                    let tol = 1e-8 * w_norm * cones[0].max(cones[1]);
                    // Both wheels sticking (g = 0) leaves the lateral split free (W is
                    // singular): a segment of minimisers along which the iterate may creep by
                    // more than the stopping rule's step without changing the motion. The
                    // plant never hands this case to the solve (`stick_split` takes it); only
                    // there may the sweep limit end the iteration.
                    let sticking = (0..2).all(|i| g[2 * i].hypot(g[2 * i + 1]) <= tol);
                    assert!(sol.sweeps <= MAX_SWEEPS);
                    assert!(
                        sticking || sol.sweeps < MAX_SWEEPS,
                        "d {d} q {s:?} cones {cones:?}: {} sweeps",
                        sol.sweeps
                    );
                    for i in 0..2 {
                        let pi = Vector2::new(sol.p[2 * i], sol.p[2 * i + 1]);
                        let gi = Vector2::new(g[2 * i], g[2 * i + 1]);
                        let c = cones[i];
                        assert!(pi.norm() <= c * (1.0 + 1e-12), "{pi} outside {c}");
                        let what =
                            format!("d {d} q {s:?} cones {cones:?} wheel {i}: P {pi} g {gi}");
                        if sol.on_cone[i] {
                            slid[i] += 1;
                            assert!((pi.norm() - c).abs() <= 1e-12 * c, "{what}");
                            // Anti-parallel: no tangential part, non-positive along P.
                            let cross = gi[0] * pi[1] - gi[1] * pi[0];
                            assert!(cross.abs() <= tol * c, "{what}");
                            assert!(gi.dot(&pi) <= tol * c, "{what}");
                        } else {
                            assert!(gi.norm() <= tol, "{what}");
                        }
                    }
                }
            }
        }
        assert!(slid[0] > 10 && slid[1] > 10, "{slid:?}");
    }

    /// A start outside the discs is first scaled radially onto them: the solve from it is the
    /// solve from its projection worked here, bit for bit (the sweeps are deterministic), and
    /// ends on the same motion J^T P as a solve from zero (minimisers differ only by null
    /// vectors of W). Two problems: both wheels sliding (one minimiser), and both sticking
    /// with the lateral split free (a segment of minimisers).
    #[test]
    fn the_start_is_projected_onto_the_discs() {
        let problems = [
            (0.04, [1.0, 0.6, 0.3, 20.0, 22.0], [0.02, 0.05]),
            (-0.05, [0.0, 0.0, 2.0, 3.0, -3.0], [1e-4, 0.3]),
        ];
        for (d, state, cones) in problems {
            let (w, j) = robot_w(d);
            let blocks = [DiscBlock::new(&w, 0), DiscBlock::new(&w, 2)];
            let b = j * SMatrix::<f64, 5, 1>::from_column_slice(&state);
            // Outside both discs, then outside one disc each.
            for far in [
                Vector4::<f64>::new(3.0, -7.0, 0.5, 9.0),
                Vector4::new(0.01, 0.005, -0.2, 0.4),
                Vector4::new(0.1, 0.1, 0.01, -0.02),
            ] {
                let mut projected = far;
                for (i, c) in cones.into_iter().enumerate() {
                    let n = far[2 * i].hypot(far[2 * i + 1]);
                    if n > c {
                        projected[2 * i] = far[2 * i] * (c / n);
                        projected[2 * i + 1] = far[2 * i + 1] * (c / n);
                    }
                }
                assert_ne!(projected, far);
                let from_far = solve_cones(&w, &blocks, &b, cones, far);
                let from_projection = solve_cones(&w, &blocks, &b, cones, projected);
                assert_eq!(from_far.p, from_projection.p, "d {d}, start {far}");
                assert_eq!(from_far.sweeps, from_projection.sweeps);
                let zero = solve_cones(&w, &blocks, &b, cones, Vector4::zeros());
                let motion = |p: &Vector4<f64>| j.transpose() * p;
                assert!((motion(&zero.p) - motion(&from_far.p)).norm() <= 1e-9 * cones[1]);
                assert_eq!(zero.on_cone, from_far.on_cone);
            }
        }
    }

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
