//! Unicycle kinematics of the axle centre and its LPV, Euler-discretised form (eq. 1).

use nalgebra::{Matrix2x3, Matrix3, Matrix3x2, Vector3};
use serde::{Deserialize, Serialize};

/// How one step of the unicycle is discretised in a prediction model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum KinematicsMethod {
    /// Forward Euler, the paper's eq. (1): the heading is held at its start value over the
    /// step, so a turning robot's predicted position drifts v omega dt^2 / 2 a step towards
    /// the outside of the turn.
    #[default]
    Euler,
    /// The heading at the middle of the step: second-order accurate.
    Midpoint,
    /// The arc driven at constant (v, omega): exact for inputs held over the step.
    Exact,
}

/// sigma(omega) = sin(a) / a with a = omega dt / 2, and d sigma / d omega (a Taylor series
/// below |a| = 1e-4, where the quotient loses digits).
fn sinc_half(omega: f64, dt: f64) -> (f64, f64) {
    let a = 0.5 * omega * dt;
    if a.abs() < 1e-4 {
        (1.0 - a * a / 6.0, 0.5 * dt * (-a / 3.0 + a * a * a / 30.0))
    } else {
        let (s, c) = a.sin_cos();
        (s / a, 0.5 * dt * (a * c - s) / (a * a))
    }
}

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

    /// The kinematics linearised about heading `theta_r`, speed `v_r` and yaw rate `omega_r`,
    /// one step `dt` discretised by `method`. [`KinematicsMethod::Euler`] is
    /// [`LpvKinematics::new`] (it does not depend on `omega_r`). For the other two the exact
    /// one-step map is the arc: with phi = theta + omega dt / 2 and sigma = sin(omega dt / 2) /
    /// (omega dt / 2),
    /// x+ = x + v dt sigma cos(phi), y+ = y + v dt sigma sin(phi), theta+ = theta + omega dt;
    /// `Midpoint` drops sigma (its error is v omega^2 dt^3 / 24 a step, against Euler's
    /// v omega dt^2 / 2). The map is linearised about (theta_r, v_r, omega_r): A_K and B_K are
    /// its Jacobians (B_K now has an omega column in the x and y rows) and E_K = f(op) - J op,
    /// so that at the operating point the step is the map itself.
    pub fn with_method(
        theta_r: f64,
        v_r: f64,
        omega_r: f64,
        dt: f64,
        method: KinematicsMethod,
    ) -> LpvKinematics {
        if method == KinematicsMethod::Euler {
            return LpvKinematics::new(theta_r, v_r, dt);
        }
        let phi = theta_r + 0.5 * omega_r * dt;
        let (s, c) = phi.sin_cos();
        let (sigma, dsigma) = match method {
            KinematicsMethod::Exact => sinc_half(omega_r, dt),
            _ => (1.0, 0.0),
        };
        // Increments of x and y and their partial derivatives in (theta, v, omega).
        let fx = v_r * dt * sigma * c;
        let fy = v_r * dt * sigma * s;
        let (dx_th, dy_th) = (-fy, fx);
        let (dx_v, dy_v) = (dt * sigma * c, dt * sigma * s);
        let dx_w = v_r * dt * (dsigma * c - sigma * 0.5 * dt * s);
        let dy_w = v_r * dt * (dsigma * s + sigma * 0.5 * dt * c);
        let a = Matrix3::new(1.0, 0.0, dx_th, 0.0, 1.0, dy_th, 0.0, 0.0, 1.0);
        let b = Matrix3x2::new(dx_v, dx_w, dy_v, dy_w, 0.0, dt);
        let e = Vector3::new(
            fx - (dx_th * theta_r + dx_v * v_r + dx_w * omega_r),
            fy - (dy_th * theta_r + dy_v * v_r + dy_w * omega_r),
            0.0,
        );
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
