//! The wheel-floor constraints of the physics plant in the body frame: the Jacobians, the exact
//! no-slip projection and the Coulomb solve that reduces to it inside the friction cones.

use super::friction::{solve_cones, DiscBlock};
use crate::robot::Robot;
use nalgebra::{Matrix3, Matrix4, SMatrix, SVector, Vector3, Vector4};
use serde::{Deserialize, Serialize};

/// q = (u_f, u_l, omega, omega_w,r, omega_w,l).
pub type Vector5 = SVector<f64, 5>;

/// How the physics plant's wheels hold the floor.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum WheelContact {
    /// Coulomb friction per wheel, sqrt(F_x^2 + F_y^2) <= mu N: the wheels grip inside the cone
    /// (exactly the `NoSlip` impulses) and slide on it.
    #[default]
    Coulomb,
    /// The exact rolling and no-lateral-slip constraints, whatever force they take (the
    /// plant before friction was modelled; kept for validating the integration).
    NoSlip,
}

/// The wheel impulses of one projection.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelImpulses {
    /// (x_r, y_r, x_l, y_l): longitudinal and lateral impulse on the right and left contact, N s.
    pub p: [f64; 4],
    /// (right, left): the impulse lies on the edge of the wheel's friction disc (it slid).
    pub on_cone: [bool; 2],
    /// Work of the impulses on the slip velocities after them, P^T J q', J: zero to rounding
    /// where a wheel sticks, -kappa |P_i|^2 <= 0 where it slides (see `friction`).
    pub work: f64,
    /// Gauss-Seidel sweeps of the friction solve (0 when the no-slip impulses fitted).
    pub sweeps: usize,
}

/// The constant body-frame constraint pieces.
#[derive(Clone, Debug)]
pub struct WheelConstraints {
    /// No-slip Jacobian (rows: lateral, rolling right, rolling left), 3x5.
    jac3: SMatrix<f64, 3, 5>,
    /// (J M^-1 J^T)^-1 of the no-slip rows.
    kkt_inv: Matrix3<f64>,
    /// M^-1 J^T of the no-slip rows (5x3).
    minv_jt3: SMatrix<f64, 5, 3>,
    /// Per-wheel Jacobian (rows x_r, y_r, x_l, y_l), 4x5.
    jac4: SMatrix<f64, 4, 5>,
    /// J M^-1 J^T of the per-wheel rows (singular: rows y_r and y_l are equal).
    w4: Matrix4<f64>,
    /// M^-1 J^T of the per-wheel rows (5x4).
    minv_jt4: SMatrix<f64, 5, 4>,
    /// The two wheels' diagonal blocks of `w4`.
    blocks: [DiscBlock; 2],
}

impl WheelConstraints {
    /// The pieces for `robot` with the wheel spins' inertia `iw` (kg m^2; I_w, or I_w + D h_m
    /// with the motors' implicit damping): M = diag(m, m, I_cm, iw, iw) and the rows of the
    /// module docs of [`crate::plant::PhysicsPlant`].
    pub fn new(robot: &Robot, iw: f64) -> WheelConstraints {
        let m = robot.total_mass();
        let xg = robot.com_offset();
        let i_cm = robot.yaw_inertia - m * xg * xg;
        let (r, half) = (robot.wheel_radius, 0.5 * robot.wheel_separation);
        #[rustfmt::skip]
        let jac3 = SMatrix::<f64, 3, 5>::from_row_slice(&[
            0.0, 1.0, -xg, 0.0, 0.0,
            1.0, 0.0, half, -r, 0.0,
            1.0, 0.0, -half, 0.0, -r,
        ]);
        #[rustfmt::skip]
        let jac4 = SMatrix::<f64, 4, 5>::from_row_slice(&[
            1.0, 0.0, half, -r, 0.0,
            0.0, 1.0, -xg, 0.0, 0.0,
            1.0, 0.0, -half, 0.0, -r,
            0.0, 1.0, -xg, 0.0, 0.0,
        ]);
        let minv = SMatrix::<f64, 5, 5>::from_diagonal(&Vector5::from_column_slice(&[
            1.0 / m,
            1.0 / m,
            1.0 / i_cm,
            1.0 / iw,
            1.0 / iw,
        ]));
        let minv_jt3 = minv * jac3.transpose();
        let kkt_inv = (jac3 * minv_jt3)
            .try_inverse()
            .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        let minv_jt4 = minv * jac4.transpose();
        let w4 = jac4 * minv_jt4;
        WheelConstraints {
            jac3,
            kkt_inv,
            minv_jt3,
            jac4,
            w4,
            minv_jt4,
            blocks: [DiscBlock::new(&w4, 0), DiscBlock::new(&w4, 2)],
        }
    }

    /// Projects q onto the no-slip constraints in the mass metric,
    /// lambda = -(J M^-1 J^T)^-1 J q, q += M^-1 J^T lambda; the lateral impulse is reported
    /// split equally between the wheels.
    pub fn project_no_slip(&self, q: &mut Vector5) -> WheelImpulses {
        let lambda = -(self.kkt_inv * (self.jac3 * *q));
        *q += self.minv_jt3 * lambda;
        let p = [lambda[1], 0.5 * lambda[0], lambda[2], 0.5 * lambda[0]];
        WheelImpulses {
            p,
            on_cone: [false; 2],
            work: self.work(&p, q),
            sweeps: 0,
        }
    }

    /// The Coulomb solve with disc radii `cones` (mu N_i h, N s). The no-slip impulses are
    /// computed first; when some split of their lateral part puts both wheels inside their
    /// discs they are applied unchanged (then q is updated by exactly the operations of
    /// [`WheelConstraints::project_no_slip`]); otherwise [`solve_cones`] finds the sliding
    /// impulses, started from `warm` (the impulses of the previous contact step, when it slid)
    /// or else from the no-slip ones.
    pub fn project_coulomb(
        &self,
        q: &mut Vector5,
        cones: [f64; 2],
        warm: Option<[f64; 4]>,
    ) -> WheelImpulses {
        let lambda = -(self.kkt_inv * (self.jac3 * *q));
        if let Some(p) = stick_split(&lambda, cones) {
            *q += self.minv_jt3 * lambda;
            return WheelImpulses {
                p,
                on_cone: [false; 2],
                work: self.work(&p, q),
                sweeps: 0,
            };
        }
        let b4 = self.jac4 * *q;
        // The start only decides where the Gauss-Seidel iteration begins (it is projected onto
        // the discs first): starts with the lateral halves replaced by 0.5 + lambda_y or
        // 0.5 / lambda_y ended on the same impulses to the bit in
        // `tests::coulomb_inside_the_discs_is_the_no_slip_projection_and_sliding_dissipates`'s
        // sliding case, one sweep later at most.
        let start = warm.map_or_else(
            || Vector4::new(lambda[1], 0.5 * lambda[0], lambda[2], 0.5 * lambda[0]),
            |w| Vector4::from_column_slice(&w),
        );
        let sol = solve_cones(&self.w4, &self.blocks, &b4, cones, start);
        *q += self.minv_jt4 * sol.p;
        let p = [sol.p[0], sol.p[1], sol.p[2], sol.p[3]];
        WheelImpulses {
            p,
            on_cone: sol.on_cone,
            work: self.work(&p, q),
            sweeps: sol.sweeps,
        }
    }

    /// P^T J q: the work of the impulses `p` on the slip velocities of q.
    fn work(&self, p: &[f64; 4], q: &Vector5) -> f64 {
        Vector4::from_column_slice(p).dot(&(self.jac4 * q))
    }
}

/// The per-wheel impulses (x_r, y_r, x_l, y_l) of the no-slip solution `lambda` (lateral,
/// rolling right, rolling left) when they fit in the discs of radii `cones`: wheel i can take a
/// lateral s_i = sqrt(c_i^2 - x_i^2) at most, so some split fits iff |x_i| <= c_i and
/// |y| <= s_r + s_l. The equal split is used when it fits, else the split in proportion to s_i.
fn stick_split(lambda: &Vector3<f64>, cones: [f64; 2]) -> Option<[f64; 4]> {
    // `>` or `>=` in the two "does not fit" tests (and `<=` or `<` in the equal-split test)
    // differ only for an impulse exactly on a disc's edge, where sticking and sliding give the
    // same impulse.
    let (y, x) = (lambda[0], [lambda[1], lambda[2]]);
    if x[0].abs() > cones[0] || x[1].abs() > cones[1] {
        return None;
    }
    let s = [
        (cones[0] * cones[0] - x[0] * x[0]).sqrt(),
        (cones[1] * cones[1] - x[1] * x[1]).sqrt(),
    ];
    let half = 0.5 * y;
    if half.abs() <= s[0] && half.abs() <= s[1] {
        return Some([x[0], half, x[1], half]);
    }
    let total = s[0] + s[1];
    if y.abs() > total {
        return None;
    }
    Some([x[0], y * s[0] / total, x[1], y * s[1] / total])
}

#[cfg(test)]
mod tests {
    //! The stick test and the work report, against hand-computed splits and the no-slip
    //! projection (`stick_split` and `work` are private, so their checks live here).
    use super::*;

    fn close(a: &[f64; 4], b: &[f64; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    /// lambda = (lateral y, rolling x_r, rolling x_l). Wheel i takes a lateral impulse of at most
    /// s_i = sqrt(c_i^2 - x_i^2).
    #[test]
    fn stick_split_by_hand() {
        // s = (sqrt(0.91), sqrt(0.99)) = (0.954, 0.995): the equal split 0.1 fits both.
        let equal = stick_split(&Vector3::new(0.2, 0.3, -0.1), [1.0, 1.0]).unwrap();
        assert!(close(&equal, &[0.3, 0.1, -0.1, 0.1]), "{equal:?}");
        // x_r = 0.8 leaves s = (0.6, 1.0): y = 1.4 does not split equally (0.7 > 0.6) but fits
        // in proportion, (0.6, 1.0) * 1.4 / 1.6 = (0.525, 0.875).
        let prop = stick_split(&Vector3::new(1.4, 0.8, 0.0), [1.0, 1.0]).unwrap();
        assert!(close(&prop, &[0.8, 0.525, 0.0, 0.875]), "{prop:?}");
        // Unequal discs and a negative lateral impulse: cones (2, 0.5) with x_l = -0.3 leave
        // s = (2, 0.4); half of y = -1.2 exceeds s_l, so in proportion -1.2 (2, 0.4) / 2.4.
        let mirror = stick_split(&Vector3::new(-1.2, 0.0, -0.3), [2.0, 0.5]).unwrap();
        assert!(close(&mirror, &[0.0, -1.0, -0.3, -0.2]), "{mirror:?}");
        // No split fits: the lateral impulse exceeds s_r + s_l = 1.6, or a rolling impulse its
        // disc.
        assert_eq!(stick_split(&Vector3::new(1.7, 0.8, 0.0), [1.0, 1.0]), None);
        assert_eq!(stick_split(&Vector3::new(0.0, 1.1, 0.0), [1.0, 1.0]), None);
        assert_eq!(stick_split(&Vector3::new(0.0, 0.0, -1.1), [1.0, 1.0]), None);
    }

    /// Inside the discs the Coulomb solve is the no-slip projection (same impulses, same q);
    /// its work on the post slip velocities is zero to rounding. With small discs both wheels
    /// slide and the work is strictly negative (dissipation, `-kappa |P_i|^2`).
    #[test]
    fn coulomb_inside_the_discs_is_the_no_slip_projection_and_sliding_dissipates() {
        let robot = Robot::table1().with_cg_offset(0.04);
        let w = WheelConstraints::new(&robot, robot.wheel_inertia);
        // Body-frame (u_f, u_l, omega) and wheel spins that violate every no-slip row.
        let q0 = Vector5::from_column_slice(&[0.5, 0.05, 0.8, 12.0, 9.0]);
        let mut q_ns = q0;
        let ns = w.project_no_slip(&mut q_ns);
        let scale = ns.p.iter().map(|p| p.abs()).fold(0.0, f64::max) * q0.norm();
        assert!(scale > 0.0);
        let mut q_c = q0;
        let c = w.project_coulomb(&mut q_c, [10.0, 10.0], None);
        assert_eq!(c.on_cone, [false, false]);
        assert_eq!(c.sweeps, 0);
        assert!(close(&c.p, &ns.p), "{:?} vs {:?}", c.p, ns.p);
        assert_eq!(q_c, q_ns);
        assert!(ns.work.abs() < 1e-12 * scale, "{}", ns.work);
        assert!(c.work.abs() < 1e-12 * scale, "{}", c.work);
        // Discs of a tenth of the no-slip impulses' size: both wheels slide.
        let small = 0.1 * ns.p.iter().map(|p| p.abs()).fold(0.0, f64::max);
        let mut q_s = q0;
        let s = w.project_coulomb(&mut q_s, [small, small], None);
        assert_eq!(s.on_cone, [true, true]);
        assert!(s.sweeps > 0);
        assert!(s.work < -1e-9 * scale, "{}", s.work);
        // The work is P^T J q' with J's rows (x_r, y_r, x_l, y_l).
        let jq = w.jac4 * q_s;
        let by_hand: f64 = (0..4).map(|i| s.p[i] * jq[i]).sum();
        assert!(
            (s.work - by_hand).abs() <= 1e-12 * by_hand.abs(),
            "{} vs {by_hand}",
            s.work
        );
    }
}
