//! The bundled robot scenes (`scenes/robots/*.ron`) as the inner-loop and tuner tests load them,
//! and the LPV plant at the operating point those tests use: v = 2 m/s, omega = 1.2 rad/s, where
//! the paper linearises its two robots P1 and P2.
// Each test file that includes this module uses a part of it.
#![allow(dead_code)]

use diffdrive::linear::StateSpace;
use diffdrive::model::LpvPlant;
use diffdrive::robot::Robot;
use diffdrive::scene::load_robot;
use std::path::Path;

/// Speed of the operating point, m/s.
pub const V_EQ: f64 = 2.0;
/// Yaw rate of the operating point, rad/s.
pub const OMEGA_EQ: f64 = 1.2;

/// The bundled robot `scenes/robots/{name}.ron`.
pub fn robot(name: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/robots/{name}.ron"));
    load_robot(&path).unwrap()
}

/// The LPV plant of the bundled robot `name` at (V_EQ, OMEGA_EQ).
pub fn lpv(name: &str) -> LpvPlant {
    LpvPlant::new(&robot(name), V_EQ, OMEGA_EQ)
}

/// `lpv(name)` as a state-space system.
pub fn plant(name: &str) -> StateSpace {
    lpv(name).to_state_space()
}
