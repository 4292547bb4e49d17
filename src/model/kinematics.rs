//! Unicycle kinematics of the axle centre and its LPV, Euler-discretised form (eq. 1).

use nalgebra::{Matrix2x3, Matrix3, Matrix3x2, Vector3};

/// Pose of the axle centre in the inertial frame: position in m, heading in rad.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading theta, rad (not wrapped: it accumulates over turns).
    pub theta: f64,
}

/// Time derivative of the pose for speed `v` (m/s) and yaw rate `omega` (rad/s):
/// x' = v cos(theta), y' = v sin(theta), theta' = omega.
pub fn unicycle_rhs(pose: &Pose, v: f64, omega: f64) -> Pose {
    Pose {
        x: v * pose.theta.cos(),
        y: v * pose.theta.sin(),
        theta: omega,
    }
}

/// The LPV kinematic model of eq. (1), x_K(k+1) = A_K x_K(k) + B_K u_K(k) + E_K, obtained by
/// linearising the unicycle about (theta_r, v_r) and discretising with Euler's method at `dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LpvKinematics {
    /// A_K (3x3).
    pub a: Matrix3<f64>,
    /// B_K (3x2), inputs (v, omega).
    pub b: Matrix3x2<f64>,
    /// Affine term E_K.
    pub e: Vector3<f64>,
}

impl LpvKinematics {
    /// Linearise about heading `theta_r` and speed `v_r`, Euler step `dt` (s).
    pub fn new(theta_r: f64, v_r: f64, dt: f64) -> LpvKinematics {
        let (s, c) = theta_r.sin_cos();
        let a = Matrix3::new(
            1.0,
            0.0,
            -v_r * s * dt,
            0.0,
            1.0,
            v_r * c * dt,
            0.0,
            0.0,
            1.0,
        );
        let b = Matrix3x2::new(c * dt, 0.0, s * dt, 0.0, 0.0, dt);
        let e = Vector3::new(v_r * theta_r * s * dt, -v_r * theta_r * c * dt, 0.0);
        LpvKinematics { a, b, e }
    }

    /// One step of the model from pose `x` with input (v, omega).
    pub fn step(&self, x: &Vector3<f64>, v: f64, omega: f64) -> Vector3<f64> {
        self.a * x + self.b * nalgebra::Vector2::new(v, omega) + self.e
    }

    /// Jacobian of the Euler-discretised unicycle with respect to (v, omega): the same as B_K,
    /// exposed transposed for convenience in least-squares checks.
    pub fn input_jacobian_t(&self) -> Matrix2x3<f64> {
        self.b.transpose()
    }
}
