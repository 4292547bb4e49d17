//! The full nonlinear right-hand side: offset-c.g. dynamics (eq. 2), both DC motors, and the
//! unicycle kinematics, state (v, omega, i_r, i_l, x, y, theta), inputs the armature voltages.

use super::dynamics::accelerations;
use super::kinematics::{unicycle_rhs, Pose};
use super::motor::{aggregate_force_torque, wheel_speeds};
use crate::robot::Robot;

/// The state of the full nonlinear model.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NonlinearState {
    /// Forward speed of the axle centre, m/s.
    pub v: f64,
    /// Yaw rate, rad/s.
    pub omega: f64,
    /// Right armature current, A.
    pub i_r: f64,
    /// Left armature current, A.
    pub i_l: f64,
    /// Pose of the axle centre.
    pub pose: Pose,
}

impl NonlinearState {
    /// As an array (v, omega, i_r, i_l, x, y, theta).
    pub fn to_array(&self) -> [f64; 7] {
        [
            self.v,
            self.omega,
            self.i_r,
            self.i_l,
            self.pose.x,
            self.pose.y,
            self.pose.theta,
        ]
    }

    /// From an array (v, omega, i_r, i_l, x, y, theta).
    pub fn from_array(s: [f64; 7]) -> NonlinearState {
        NonlinearState {
            v: s[0],
            omega: s[1],
            i_r: s[2],
            i_l: s[3],
            pose: Pose {
                x: s[4],
                y: s[5],
                theta: s[6],
            },
        }
    }

    /// `self + k * rate`, the Runge–Kutta stage combination.
    pub fn add_scaled(&self, rate: &NonlinearState, k: f64) -> NonlinearState {
        let (a, b) = (self.to_array(), rate.to_array());
        NonlinearState::from_array(std::array::from_fn(|i| a[i] + k * b[i]))
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|x| x.is_finite())
    }
}

/// Time derivative of the full state for armature voltages (e_r, e_l) in volts (already clamped).
pub fn nonlinear_rhs(robot: &Robot, s: &NonlinearState, e_r: f64, e_l: f64) -> NonlinearState {
    let m = &robot.motor;
    let (wr, wl) = wheel_speeds(robot, s.v, s.omega);
    let (f, tau) =
        aggregate_force_torque(robot, m.wheel_torque(s.i_r, wr), m.wheel_torque(s.i_l, wl));
    let (dv, domega) = accelerations(robot, s.v, s.omega, f, tau);
    NonlinearState {
        v: dv,
        omega: domega,
        i_r: m.current_rate(e_r, s.i_r, wr),
        i_l: m.current_rate(e_l, s.i_l, wl),
        pose: unicycle_rhs(&s.pose, s.v, s.omega),
    }
}

/// One classical fourth-order Runge–Kutta step of [`nonlinear_rhs`] with voltages held.
pub fn rk4_step(robot: &Robot, s: &NonlinearState, e_r: f64, e_l: f64, h: f64) -> NonlinearState {
    let k1 = nonlinear_rhs(robot, s, e_r, e_l);
    let k2 = nonlinear_rhs(robot, &s.add_scaled(&k1, 0.5 * h), e_r, e_l);
    let k3 = nonlinear_rhs(robot, &s.add_scaled(&k2, 0.5 * h), e_r, e_l);
    let k4 = nonlinear_rhs(robot, &s.add_scaled(&k3, h), e_r, e_l);
    let a = s.to_array();
    let (b1, b2, b3, b4) = (k1.to_array(), k2.to_array(), k3.to_array(), k4.to_array());
    NonlinearState::from_array(std::array::from_fn(|i| {
        a[i] + h / 6.0 * (b1[i] + 2.0 * b2[i] + 2.0 * b3[i] + b4[i])
    }))
}
