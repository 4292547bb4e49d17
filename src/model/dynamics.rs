//! The offset-c.g. rigid-body dynamics of eq. (2): force and yaw torque to (v, omega).
//!
//! m_hat v' - m_c d omega^2 = F,   I_hat omega' + m_c d omega v = tau,
//! with m_hat = m + 2 I_w / r^2 and I_hat = I + d_w^2 I_w / (2 r^2).

use crate::robot::Robot;
use nalgebra::{Complex, Matrix2, Vector2};

/// (v', omega') of eq. (2) for speed `v`, yaw rate `omega`, force `f` (N) and yaw torque `tau` (N m).
pub fn accelerations(robot: &Robot, v: f64, omega: f64, f: f64, tau: f64) -> (f64, f64) {
    let mcd = robot.chassis_mass * robot.cg_offset;
    (
        (f + mcd * omega * omega) / robot.m_hat(),
        (tau - mcd * omega * v) / robot.i_hat(),
    )
}

/// Eq. (2) linearised about (v_eq, omega_eq): x' = A x + B (F, tau) + E with x = (v, omega).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearDynamics {
    /// A (2x2).
    pub a: Matrix2<f64>,
    /// B (2x2) = diag(1/m_hat, 1/I_hat).
    pub b: Matrix2<f64>,
    /// Affine term E = f(x_eq) - A x_eq = (-m_c d omega_eq^2 / m_hat, m_c d v_eq omega_eq / I_hat).
    pub e: Vector2<f64>,
}

impl LinearDynamics {
    /// Linearise eq. (2) of `robot` about (v_eq, omega_eq).
    pub fn new(robot: &Robot, v_eq: f64, omega_eq: f64) -> LinearDynamics {
        let mcd = robot.chassis_mass * robot.cg_offset;
        let (mh, ih) = (robot.m_hat(), robot.i_hat());
        LinearDynamics {
            a: Matrix2::new(
                0.0,
                2.0 * mcd * omega_eq / mh,
                -mcd * omega_eq / ih,
                -mcd * v_eq / ih,
            ),
            b: Matrix2::new(1.0 / mh, 0.0, 0.0, 1.0 / ih),
            e: Vector2::new(-mcd * omega_eq * omega_eq / mh, mcd * v_eq * omega_eq / ih),
        }
    }
}

/// The paper's closed form for the eigenvalues of A in eq. (2):
/// lambda = (-c3/2 +- sqrt(c3^2/4 - c1 c2)) d with c1 = 2 m_c omega/m_hat, c2 = m_c omega/I_hat,
/// c3 = m_c v/I_hat.
pub fn mechanical_eigenvalues(robot: &Robot, v_eq: f64, omega_eq: f64) -> [Complex<f64>; 2] {
    let mc = robot.chassis_mass;
    let c1 = 2.0 * mc * omega_eq / robot.m_hat();
    let c2 = mc * omega_eq / robot.i_hat();
    let c3 = mc * v_eq / robot.i_hat();
    let disc = Complex::new(c3 * c3 / 4.0 - c1 * c2, 0.0).sqrt();
    let d = robot.cg_offset;
    [
        (Complex::new(-c3 / 2.0, 0.0) - disc) * d,
        (Complex::new(-c3 / 2.0, 0.0) + disc) * d,
    ]
}
