//! The whole `validate` study of one scene in one call: the three plants under the same inner
//! loop and commands ([`validate`]), the LPV model frozen at (2, 1.2) against physics for
//! growing manoeuvres ([`departure_study`]), the Coulomb physics plant at two friction
//! coefficients against the nonlinear model, and the grip map of the scene's first robot.

use super::grip_map::{grip_map, GripPoint};
use super::validate::{
    departure_study, difference, range, signal, validate, Comparison, Departure, SIGNALS,
};
use super::validate_summary::CoulombRow;
use super::{run_case, RunResult};
use crate::plant::{PlantKind, WheelContact};
use crate::scene::Scene;

/// Manoeuvre sizes of the departure study: omega_c steps in rad/s away from (2, 1.2).
pub const AMPLITUDES: [f64; 7] = [0.0, 0.01, 0.02, 0.1, 0.25, 0.5, 1.0];

/// Friction coefficients at which the Coulomb physics plant runs: the default rubber-on-floor
/// value and a slippery floor.
pub const COULOMB_MU: [f64; 2] = [0.8, 0.3];

/// Turn radii of the grip map, m.
pub const GRIP_RADII: [f64; 3] = [0.5, 1.0, 2.0];

/// The offsets at which the physics plant's slide onset is measured, in hundredths of a metre.
const MEASURED_CM: [i32; 5] = [-8, -4, 0, 4, 8];

/// c.g. offsets of the grip map's closed form, m (every 0.01 m from -0.10 to 0.10).
fn grip_offsets() -> Vec<f64> {
    (-10..=10).map(|k| f64::from(k) * 0.01).collect()
}

/// Everything `validate` measures on one scene.
#[derive(Clone, Debug)]
pub struct ValidateStudy {
    /// Every robot on every plant (ideal contact as the scene says), in scene order.
    pub runs: Vec<RunResult>,
    /// Each pair of plants compared per signal.
    pub comparisons: Vec<Comparison>,
    /// The frozen LPV model against physics at each of [`AMPLITUDES`].
    pub departure: Vec<Departure>,
    /// The Coulomb physics plant at each of [`COULOMB_MU`] against the nonlinear runs.
    pub coulomb: Vec<CoulombRow>,
    /// The grip map of the scene's first robot over [`GRIP_RADII`].
    pub grip: Vec<GripPoint>,
}

/// Runs the whole study on `scene` (a `Commands` scene).
pub fn validate_study(scene: &Scene) -> ValidateStudy {
    let (runs, comparisons) = validate(scene);
    let departure = departure_study(scene, PlantKind::Physics, &AMPLITUDES);
    let grip = first_robot_grip_map(scene);
    let coulomb = coulomb_against_nonlinear(scene, &runs);
    ValidateStudy {
        runs,
        comparisons,
        departure,
        coulomb,
        grip,
    }
}

/// The grip map of the scene's first robot (its friction coefficient, c.g. height and gains),
/// the physics onset measured at the offsets of `MEASURED_CM`.
fn first_robot_grip_map(scene: &Scene) -> Vec<GripPoint> {
    let (case, robot) = &scene.robots[0];
    let measure = |d: f64, _r: f64| {
        MEASURED_CM
            .iter()
            .any(|&c| (f64::from(c) * 0.01 - d).abs() < 1e-9)
    };
    grip_map(
        robot,
        case.gains.gains(),
        &grip_offsets(),
        &GRIP_RADII,
        measure,
    )
}

/// Every robot of the scene on the physics plant with Coulomb wheels at each of
/// [`COULOMB_MU`], compared per signal with its nonlinear run in `runs`.
fn coulomb_against_nonlinear(scene: &Scene, runs: &[RunResult]) -> Vec<CoulombRow> {
    let mut out = Vec::new();
    for (i, (case, _)) in scene.robots.iter().enumerate() {
        let Some(nl) = runs
            .iter()
            .find(|r| r.robot == case.name && r.plant == PlantKind::Nonlinear)
        else {
            continue;
        };
        for mu in COULOMB_MU {
            let mut s = scene.clone();
            s.plant.wheel_contact = WheelContact::Coulomb;
            s.robots[i].1.contact.friction_coefficient = mu;
            let r = run_case(&s, i, PlantKind::Physics, |_| {});
            for c in &SIGNALS {
                let (a, b) = (signal(&r.record, c), signal(&nl.record, c));
                let (max_abs, rms) = difference(&a, &b);
                out.push(CoulombRow {
                    robot: case.name.clone(),
                    mu,
                    signal: c.name,
                    outcome: r.label(),
                    max_abs,
                    rms,
                    range: range(&b),
                });
            }
        }
    }
    out
}
