//! The measured slide onset of a steady turn on the physics plant: the experiment the grip map
//! sets beside the closed form [`crate::model::steady_turn_slide_speed`].

use crate::control::{Discretization, PiController, PiGains};
use crate::model::Pose;
use crate::plant::{PhysicsPlant, Plant};
use crate::robot::Robot;

/// Inner-loop sample time of the experiment, s (the paper's 1 kHz).
const DT: f64 = 1e-3;

/// The speed (m/s, axle centre) at which the Coulomb physics plant starts to slide on a left
/// turn of radius `radius` (m): from rest, the inner loop (`gains`, Tustin, 1 kHz, fed the true
/// body motion) follows the ramp v_c = `ramp` t (m/s^2) with omega_c = v_c / radius, and the
/// onset is the axle speed at the first tick with a wheel on its friction cone. `None` when no
/// wheel slid before v_c reached `v_max` or the run diverged. A slow ramp adds a longitudinal
/// force m `ramp` to the steady-turn forces, so the onset it measures lies slightly below the
/// steady turn's.
pub fn measured_slide_onset(
    robot: &Robot,
    radius: f64,
    gains: PiGains,
    ramp: f64,
    v_max: f64,
) -> Option<f64> {
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(robot, gains, DT, Discretization::Tustin);
    let n = (v_max / ramp / DT).ceil() as usize;
    for k in 0..n {
        let v_c = ramp * k as f64 * DT;
        let m = plant.measurement();
        let (er, el) = pi.voltages(m.v, m.omega, v_c, v_c / radius);
        plant.step(er, el, DT);
        let tel = plant.slip_telemetry()?;
        if tel.on_cone[0] || tel.on_cone[1] {
            return Some(plant.measurement().v);
        }
    }
    None
}
