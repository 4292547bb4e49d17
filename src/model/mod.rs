//! The paper's equations: unicycle kinematics and its LPV form (eq. 1), the offset-c.g. dynamics
//! (eq. 2), the DC motors, the 4th-order LPV plant (eq. 3) and the full nonlinear model.

pub mod conditioning;
pub mod contact;
pub mod dynamics;
pub mod kinematics;
pub mod lpv_plant;
pub mod motor;
pub mod nonlinear;

pub use conditioning::{check_operating_point, check_plant, Blame};
pub use contact::{
    contact_forces, normal_loads, steady_turn_forces, steady_turn_grips, steady_turn_slide_speed,
    ContactForces, NormalLoads, SlipTelemetry, SteadyTurnForces, GRAVITY,
};
pub use dynamics::{accelerations, mechanical_eigenvalues, LinearDynamics};
pub use kinematics::{unicycle_rhs, KinematicsMethod, LpvKinematics, Pose};
pub use lpv_plant::{input_map, LpvPlant};
pub use motor::{
    aggregate_force_torque, average_difference_from_voltages, voltages_from_average_difference,
    wheel_speeds,
};
pub use nonlinear::{nonlinear_rhs, rk4_step, NonlinearState};
