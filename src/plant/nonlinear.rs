//! The full nonlinear model as a plant: eq. (2) dynamics, both DC motors and the unicycle,
//! integrated by classical RK4 with the voltages held. The armature time constant of Table I is
//! l_a/r_a = 0.57 ms and RK4 is stable up to about 2.8 / (r_a/l_a) = 1.6 ms, so each call to
//! `step` is cut into sub-steps of at most `max_substep` (default 0.1 ms, 5.7 per time constant).

use super::{ContactForces, Measurement, Plant, PlantEvent};
use crate::model::{contact_forces, nonlinear_rhs, rk4_step, wheel_speeds, NonlinearState, Pose};
use crate::robot::Robot;

/// The nonlinear plant.
#[derive(Clone, Debug)]
pub struct NonlinearPlant {
    robot: Robot,
    state: NonlinearState,
    t: f64,
    /// Longest RK4 sub-step, s.
    pub max_substep: f64,
    last_contact: Option<ContactForces>,
}

impl NonlinearPlant {
    /// A plant at rest at `pose`.
    pub fn new(robot: Robot, pose: Pose) -> NonlinearPlant {
        NonlinearPlant::with_state(
            robot,
            NonlinearState {
                pose,
                ..Default::default()
            },
        )
    }

    /// A plant starting from a full state.
    pub fn with_state(robot: Robot, state: NonlinearState) -> NonlinearPlant {
        NonlinearPlant {
            robot,
            state,
            t: 0.0,
            max_substep: 1e-4,
            last_contact: None,
        }
    }

    /// The full state.
    pub fn state(&self) -> &NonlinearState {
        &self.state
    }
}

impl Plant for NonlinearPlant {
    fn name(&self) -> &'static str {
        "nonlinear"
    }

    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        let m = &self.robot.motor;
        let (e_r, e_l) = (m.clamp_voltage(e_r), m.clamp_voltage(e_l));
        let n = (dt / self.max_substep).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        for _ in 0..n {
            self.state = rk4_step(&self.robot, &self.state, e_r, e_l, h);
        }
        self.t += dt;
        let s = &self.state;
        let rate = nonlinear_rhs(&self.robot, s, e_r, e_l);
        let (wr, wl) = wheel_speeds(&self.robot, s.v, s.omega);
        let torques = (m.wheel_torque(s.i_r, wr), m.wheel_torque(s.i_l, wl));
        self.last_contact = Some(contact_forces(
            &self.robot,
            (s.v, s.omega),
            (rate.v, rate.omega),
            torques,
        ));
    }

    fn measurement(&self) -> Measurement {
        let s = &self.state;
        Measurement::from_motion(&self.robot, self.t, s.pose, (s.v, s.omega), (s.i_r, s.i_l))
    }

    fn contact_forces(&self) -> Option<ContactForces> {
        self.last_contact
    }

    fn drain_events(&mut self) -> Vec<PlantEvent> {
        // No walls, no events.
        Vec::new()
    }

    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.state.v = v;
        self.state.omega = omega;
        self.state.i_r = i_r;
        self.state.i_l = i_l;
    }
}
