//! The paper's LPV model as a plant: eq. (3) linearised at an operating point that is refreshed
//! every `relinearize_period` (default 1/15 s, the paper's outer-loop rate) from the current
//! (v, omega), and the kinematics of eq. (1) linearised about the heading and speed of that
//! same operating point, Euler-discretised at the plant step.
//!
//! Between refreshes the model is linear: this is what the paper's analysis assumes, and the
//! difference to the nonlinear and physics plants grows with how far the motion strays from the
//! operating point within one period. The linear part is integrated by RK4 sub-steps of at most
//! 0.1 ms (the armature time constant is 0.57 ms).

use super::{ContactForces, Measurement, Plant, PlantEvent};
use crate::model::{contact_forces, wheel_speeds, LpvKinematics, LpvPlant, Pose};
use crate::robot::Robot;
use nalgebra::{Vector2, Vector3, Vector4};

/// The LPV plant.
#[derive(Clone, Debug)]
pub struct LpvModelPlant {
    robot: Robot,
    /// (v, omega, i_r, i_l).
    x: Vector4<f64>,
    pose: Pose,
    t: f64,
    model: LpvPlant,
    /// Heading and speed the kinematics are linearised about.
    kin_point: (f64, f64),
    /// Re-linearisations done so far (the next is due at `relinearizations * period`).
    relinearizations: u64,
    /// Time between re-linearisations, s.
    pub relinearize_period: f64,
    /// Longest RK4 sub-step, s.
    pub max_substep: f64,
    last_contact: Option<ContactForces>,
}

impl LpvModelPlant {
    /// A plant at rest at `pose`, re-linearised every `relinearize_period` seconds.
    pub fn new(robot: Robot, pose: Pose, relinearize_period: f64) -> LpvModelPlant {
        let model = LpvPlant::new(&robot, 0.0, 0.0);
        LpvModelPlant {
            robot,
            x: Vector4::zeros(),
            pose,
            t: 0.0,
            model,
            kin_point: (pose.theta, 0.0),
            relinearizations: 0,
            relinearize_period,
            max_substep: 1e-4,
            last_contact: None,
        }
    }

    /// Starts from speed `v`, yaw rate `omega` and currents `(i_r, i_l)`.
    pub fn set_state(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.x = Vector4::new(v, omega, i_r, i_l);
        self.relinearize();
    }

    fn relinearize(&mut self) {
        self.model = LpvPlant::new(&self.robot, self.x[0], self.x[1]);
        self.kin_point = (self.pose.theta, self.x[0]);
    }

    /// The linear model in use.
    pub fn model(&self) -> &LpvPlant {
        &self.model
    }
}

impl Plant for LpvModelPlant {
    fn name(&self) -> &'static str {
        "lpv"
    }

    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        // Re-linearise on the simulated clock: number k at the first step starting at or after
        // k * period (a 1e-9 s tolerance absorbs the rounding of the summed steps), so the
        // long-run rate is exactly 1 / period whatever the step.
        let due = match self.relinearizations {
            0 => f64::NEG_INFINITY,
            k => k as f64 * self.relinearize_period - 1e-9,
        };
        if self.t >= due {
            self.relinearize();
            self.relinearizations = (self.t / self.relinearize_period + 1e-9).floor() as u64 + 1;
        }
        let mot = &self.robot.motor;
        let (e_r, e_l) = (mot.clamp_voltage(e_r), mot.clamp_voltage(e_l));
        let u = Vector2::new(0.5 * (e_r + e_l), e_r - e_l);
        let (a, b, e) = (self.model.a, self.model.b, self.model.e);
        let bu = b * u + e;
        let f = |x: &Vector4<f64>| a * x + bu;
        let n = (dt / self.max_substep).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let kin = LpvKinematics::new(self.kin_point.0, self.kin_point.1, h);
        for _ in 0..n {
            let k1 = f(&self.x);
            let k2 = f(&(self.x + k1 * (0.5 * h)));
            let k3 = f(&(self.x + k2 * (0.5 * h)));
            let k4 = f(&(self.x + k3 * h));
            let p = Vector3::new(self.pose.x, self.pose.y, self.pose.theta);
            let p = kin.step(&p, self.x[0], self.x[1]);
            self.pose = Pose {
                x: p[0],
                y: p[1],
                theta: p[2],
            };
            self.x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        self.t += dt;
        let rate = f(&self.x);
        let (wr, wl) = wheel_speeds(&self.robot, self.x[0], self.x[1]);
        let torques = (
            mot.wheel_torque(self.x[2], wr),
            mot.wheel_torque(self.x[3], wl),
        );
        self.last_contact = Some(contact_forces(
            &self.robot,
            (self.x[0], self.x[1]),
            (rate[0], rate[1]),
            torques,
        ));
    }

    fn measurement(&self) -> Measurement {
        let x = &self.x;
        Measurement::from_motion(&self.robot, self.t, self.pose, (x[0], x[1]), (x[2], x[3]))
    }

    fn contact_forces(&self) -> Option<ContactForces> {
        self.last_contact
    }

    fn drain_events(&mut self) -> Vec<PlantEvent> {
        // No walls, no events.
        Vec::new()
    }

    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.set_state(v, omega, i_r, i_l);
    }
}
