//! One interface for every plant: armature voltages in, measured state out.
//!
//! Three plants implement [`Plant`]: the paper's LPV model, the full nonlinear model, and the
//! Rapier rigid-body simulation. Controllers see only a [`Measurement`], so the same inner and
//! outer loops drive all three.

use crate::model::{Pose, SlipTelemetry};

pub use crate::model::ContactForces;

pub mod effects;
mod factory;
mod lpv;
mod nonlinear;
mod physics;
mod settings;

pub use factory::build_plant;
pub use lpv::LpvModelPlant;
pub use nonlinear::NonlinearPlant;
pub use physics::{
    PhysicsPlant, WheelContact, CONTACT_DISTANCE, MAX_SWEEPS, WALL_SOLVER_ITERATIONS,
};
pub use settings::{Feedback, PlantKind, PlantSettings};

/// What a plant exposes to the controllers and to the record.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// Time since the start of the run, s.
    pub t: f64,
    /// Pose of the axle centre.
    pub pose: Pose,
    /// Forward speed of the axle centre, m/s.
    pub v: f64,
    /// Yaw rate, rad/s.
    pub omega: f64,
    /// Right armature current, A.
    pub i_r: f64,
    /// Left armature current, A.
    pub i_l: f64,
    /// Right wheel spin rate, rad/s.
    pub wheel_speed_r: f64,
    /// Left wheel spin rate, rad/s.
    pub wheel_speed_l: f64,
}

impl Measurement {
    /// The measurement of a plant in state (v, omega, i_r, i_l) at `pose`, time `t`; the wheel
    /// speeds follow from the rolling constraint.
    pub fn from_motion(
        robot: &crate::robot::Robot,
        t: f64,
        pose: Pose,
        (v, omega): (f64, f64),
        (i_r, i_l): (f64, f64),
    ) -> Measurement {
        let (wheel_speed_r, wheel_speed_l) = crate::model::wheel_speeds(robot, v, omega);
        Measurement {
            t,
            pose,
            v,
            omega,
            i_r,
            i_l,
            wheel_speed_r,
            wheel_speed_l,
        }
    }

    /// The armature voltages (right, left) that hold these currents at these wheel speeds:
    /// e = r_a i + k_b k_g omega_w (the inductance's l_a di/dt taken as zero), V.
    pub fn steady_voltages(&self, robot: &crate::robot::Robot) -> (f64, f64) {
        let mot = &robot.motor;
        let e = |i: f64, w: f64| mot.resistance * i + mot.back_emf_constant * mot.gear_ratio * w;
        (
            e(self.i_r, self.wheel_speed_r),
            e(self.i_l, self.wheel_speed_l),
        )
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.t,
            self.pose.x,
            self.pose.y,
            self.pose.theta,
            self.v,
            self.omega,
            self.i_r,
            self.i_l,
            self.wheel_speed_r,
            self.wheel_speed_l,
        ]
        .iter()
        .all(|x| x.is_finite())
    }
}

/// Something that happened inside a plant during a step.
#[derive(Clone, Debug, PartialEq)]
pub enum PlantEvent {
    /// The chassis touched a track wall (physics plant).
    Collision {
        /// Time, s.
        t: f64,
        /// Position of the axle centre at contact, m.
        x: f64,
        /// Position of the axle centre at contact, m.
        y: f64,
    },
}

/// A plant driven by the two armature voltages.
pub trait Plant: Send {
    /// Short name (`lpv`, `nonlinear`, `physics`).
    fn name(&self) -> &'static str;
    /// Advances by `dt` seconds with the armature voltages (e_r, e_l) held (the plant applies the
    /// robot's supply clamp itself).
    fn step(&mut self, e_r: f64, e_l: f64, dt: f64);
    /// The current measured state.
    fn measurement(&self) -> Measurement;
    /// The wheel contact forces over the last step, when the plant can tell.
    fn contact_forces(&self) -> Option<ContactForces>;
    /// What the wheel encoders measure, (v, omega) = (r (w_r + w_l)/2, r (w_r - w_l)/d_w). The
    /// default, for plants whose wheels cannot slip, is the body motion of
    /// [`Plant::measurement`] itself (the two are the same there).
    fn encoder_motion(&self) -> (f64, f64) {
        let m = self.measurement();
        (m.v, m.omega)
    }
    /// What the wheel contacts did over the last step; `None` (the default) for plants whose
    /// wheels cannot slip.
    fn slip_telemetry(&self) -> Option<SlipTelemetry> {
        None
    }
    /// The battery supplying the motors, when the plant has one (the default: none).
    fn supply(&self) -> Option<effects::SupplyState> {
        None
    }
    /// Takes the events since the last call.
    fn drain_events(&mut self) -> Vec<PlantEvent>;
    /// Puts the plant in motion at speed `v`, yaw rate `omega` and armature currents
    /// (`i_r`, `i_l`), keeping its pose (used to start a run at an equilibrium).
    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64);
}
