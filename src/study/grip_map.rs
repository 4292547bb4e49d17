//! The grip map: the speed at which a steady turn starts to slide, over the c.g. offset and the
//! turn radius, from the closed form ([`steady_turn_slide_speed`]: the rigid-body steady-turn
//! forces against the two wheels' friction cones) beside the Coulomb physics plant's measured
//! onset ([`measured_slide_onset`]: a slow speed ramp on the circle under the inner loop).

use super::slide_onset::measured_slide_onset;
use crate::control::PiGains;
use crate::model::steady_turn_slide_speed;
use crate::robot::Robot;
use rayon::prelude::*;

/// Acceleration of the measured onset's speed ramp, m/s^2.
pub const ONSET_RAMP: f64 = 0.2;

/// One point of the grip map.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GripPoint {
    /// c.g. offset d of the base, m.
    pub cg_offset: f64,
    /// Turn radius, m.
    pub radius: f64,
    /// Closed-form slide speed, m/s.
    pub closed_form: f64,
    /// The physics plant's measured onset, m/s (`None`: not measured, or no slide before
    /// 1.5 times the closed form).
    pub measured: Option<f64>,
}

/// The robot at c.g. offset `d`, with its caster at the default place (the chassis end on the
/// c.g.'s side), so that every offset keeps the c.g. inside the support triangle.
pub fn robot_at(robot: &Robot, d: f64) -> Robot {
    let mut r = robot.clone().with_cg_offset(d);
    r.contact.caster_x = None;
    r
}

/// The closed form at every (offset, radius) pair, and the measured onset where `measure`
/// says so (in parallel; each measurement is its own deterministic run).
pub fn grip_map(
    robot: &Robot,
    gains: PiGains,
    offsets: &[f64],
    radii: &[f64],
    measure: impl Fn(f64, f64) -> bool + Sync,
) -> Vec<GripPoint> {
    let pairs: Vec<(f64, f64)> = radii
        .iter()
        .flat_map(|&r| offsets.iter().map(move |&d| (d, r)))
        .collect();
    pairs
        .par_iter()
        .map(|&(d, radius)| {
            let rb = robot_at(robot, d);
            let closed_form = steady_turn_slide_speed(&rb, radius);
            let measured = (measure(d, radius) && closed_form.is_finite())
                .then(|| measured_slide_onset(&rb, radius, gains, ONSET_RAMP, 1.5 * closed_form))
                .flatten();
            GripPoint {
                cg_offset: d,
                radius,
                closed_form,
                measured,
            }
        })
        .collect()
}
