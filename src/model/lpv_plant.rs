//! The 4th-order two-input two-output LPV plant of eq. (3), P(e_bar, delta_e) -> (v, omega):
//! eq. (2) linearised about (v_eq, omega_eq) with both DC motors wrapped around it.
//!
//! x_p = (v, omega, i_r, i_l), u_p = (e_bar, delta_e), y_p = (v, omega):
//! x_p' = A_p x_p + B_p u_p + E_p, y_p = C_p x_p. Entries are derived from the physics (see
//! `docs/paper-notes.md` for the printed defects this corrects: the (2,2) damping term has r^2, the
//! affine term is f(x_eq) - A x_eq).

use super::dynamics::LinearDynamics;
use crate::robot::Robot;
use nalgebra::{Matrix2, Matrix2x4, Matrix4, Matrix4x2, Vector2, Vector4};

/// The matrices of eq. (3) at one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LpvPlant {
    /// A_p (4x4).
    pub a: Matrix4<f64>,
    /// B_p (4x2) = [0; M / l_a].
    pub b: Matrix4x2<f64>,
    /// C_p (2x4) = [I 0].
    pub c: Matrix2x4<f64>,
    /// Affine term E_p (only the mechanical rows are non-zero).
    pub e: Vector4<f64>,
    /// The operating point (v_eq, omega_eq) it was linearised at.
    pub operating_point: (f64, f64),
}

/// The input map M: (e_r, e_l) = M (e_bar, delta_e).
pub fn input_map() -> Matrix2<f64> {
    Matrix2::new(1.0, 0.5, 1.0, -0.5)
}

impl LpvPlant {
    /// Linearise `robot` (its own `cg_offset`) about (v_eq, omega_eq).
    pub fn new(robot: &Robot, v_eq: f64, omega_eq: f64) -> LpvPlant {
        let mech = LinearDynamics::new(robot, v_eq, omega_eq);
        let m = &robot.motor;
        let (r, dw) = (robot.wheel_radius, robot.wheel_separation);
        let (mh, ih) = (robot.m_hat(), robot.i_hat());
        let kg = m.gear_ratio;
        let beta_w = m.damping * kg * kg; // wheel-side damping, N m s
        let kt = m.torque_constant * kg; // wheel-side torque per amp
        let kb = m.back_emf_constant * kg; // back-EMF per wheel rad/s
        let la = m.inductance;
        let mut a = Matrix4::zeros();
        a[(0, 0)] = mech.a[(0, 0)] - 2.0 * beta_w / (mh * r * r);
        a[(0, 1)] = mech.a[(0, 1)];
        a[(0, 2)] = kt / (mh * r);
        a[(0, 3)] = kt / (mh * r);
        a[(1, 0)] = mech.a[(1, 0)];
        a[(1, 1)] = mech.a[(1, 1)] - dw * dw * beta_w / (2.0 * ih * r * r);
        a[(1, 2)] = kt * dw / (2.0 * ih * r);
        a[(1, 3)] = -kt * dw / (2.0 * ih * r);
        a[(2, 0)] = -kb / (la * r);
        a[(2, 1)] = -kb * dw / (2.0 * la * r);
        a[(2, 2)] = -m.resistance / la;
        a[(3, 0)] = -kb / (la * r);
        a[(3, 1)] = kb * dw / (2.0 * la * r);
        a[(3, 3)] = -m.resistance / la;
        let mm = input_map() / la;
        let mut b = Matrix4x2::zeros();
        b.fixed_view_mut::<2, 2>(2, 0).copy_from(&mm);
        let c = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        let e = Vector4::new(mech.e[0], mech.e[1], 0.0, 0.0);
        LpvPlant {
            a,
            b,
            c,
            e,
            operating_point: (v_eq, omega_eq),
        }
    }

    /// The equilibrium of the linearised plant at its operating point: the state
    /// (v_eq, omega_eq, i_r, i_l) and the input (e_bar, delta_e) that hold it, from
    /// A x + B u + E = 0 with (v, omega) fixed. `None` if the motor rows are singular.
    pub fn equilibrium(&self) -> Option<(Vector4<f64>, Vector2<f64>)> {
        let (v, w) = self.operating_point;
        // Mechanical rows: A[0..2, 2..4] i = -(A[0..2, 0..2] (v, w) + E[0..2]).
        let a_mi: Matrix2<f64> = self.a.fixed_view::<2, 2>(0, 2).into();
        let a_mm: Matrix2<f64> = self.a.fixed_view::<2, 2>(0, 0).into();
        let vw = Vector2::new(v, w);
        let i = a_mi.try_inverse()? * -(a_mm * vw + self.e.fixed_rows::<2>(0));
        // Electrical rows: B_e u = -(A[2..4, 0..2] (v, w) + A[2..4, 2..4] i).
        let a_em: Matrix2<f64> = self.a.fixed_view::<2, 2>(2, 0).into();
        let a_ei: Matrix2<f64> = self.a.fixed_view::<2, 2>(2, 2).into();
        let b_e: Matrix2<f64> = self.b.fixed_view::<2, 2>(2, 0).into();
        let u = b_e.try_inverse()? * -(a_em * vw + a_ei * i);
        Some((Vector4::new(v, w, i[0], i[1]), u))
    }
}

impl LpvPlant {
    /// The plant P(e_bar, delta_e) -> (v, omega) as a continuous state-space system (the affine
    /// term E_p is not part of it: it shifts the equilibrium, not the dynamics).
    pub fn to_state_space(&self) -> crate::linear::StateSpace {
        use nalgebra::DMatrix;
        crate::linear::StateSpace {
            a: DMatrix::from_column_slice(4, 4, self.a.as_slice()),
            b: DMatrix::from_column_slice(4, 2, self.b.as_slice()),
            c: DMatrix::from_column_slice(2, 4, self.c.as_slice()),
            d: DMatrix::zeros(2, 2),
            dt: None,
        }
    }
}
