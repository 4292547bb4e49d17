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
