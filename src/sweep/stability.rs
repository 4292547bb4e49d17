//! The model's stability facts of one case: eq. (3) linearised at the case's operating point
//! (the task's speed, the sweep's yaw rate), its largest real pole, and the speed at which it
//! first turns unstable.

use crate::numeric::{bisect, Stop};
use crate::robot::Robot;
use crate::scene::schema::CommandPiece;
use crate::scene::{Scene, SceneTask};
use crate::study::maps::max_real_pole;
use serde::{Deserialize, Serialize};

/// Highest speed searched for the stability boundary, m/s (twice the paper's 5 m/s map).
pub const BOUNDARY_SEARCH_MAX: f64 = 10.0;
/// Step of the boundary scan before bisection, m/s.
const SCAN_STEP: f64 = 0.05;

/// The stability facts of one case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stability {
    /// c.g. offset d of the case's robot 0, m.
    pub cg_offset: f64,
    /// Operating speed v_eq, m/s: the racing MPC's `v_max`, the tracking reference's speed, or
    /// the largest |v_c| of a command sequence.
    pub v_eq: f64,
    /// Operating yaw rate omega_eq, rad/s (the sweep's `stability_omega`).
    pub omega_eq: f64,
    /// Largest real part of the poles of eq. (3) at (v_eq, omega_eq), 1/s.
    pub max_real_pole: f64,
    /// `max_real_pole < 0`.
    pub stable: bool,
    /// `-max_real_pole`, 1/s: how far the slowest pole is left of the imaginary axis (negative
    /// when unstable).
    pub stability_margin: f64,
    /// Lowest speed in (0, [`BOUNDARY_SEARCH_MAX`]] at which the largest real pole reaches
    /// zero at omega_eq, m/s (to 1e-9 m/s); `None` when it stays negative up to that speed
    /// on the 0.05 m/s scan.
    pub boundary_speed: Option<f64>,
}

/// The operating speed of a scene's task, m/s.
pub fn operating_speed(scene: &Scene) -> f64 {
    match &scene.task {
        SceneTask::Racing { mpc, .. } => mpc.v_max,
        SceneTask::Tracking { reference, .. } => reference.speed,
        SceneTask::Commands { sequence } => sequence
            .iter()
            .map(|p| match p {
                CommandPiece::Hold { v_c, .. } | CommandPiece::Sweep { v_c, .. } => v_c.abs(),
            })
            .fold(0.0, f64::max),
    }
}

/// The stability facts of robot 0 of `scene` at yaw rate `omega`.
pub fn stability_facts(scene: &Scene, omega: f64) -> Stability {
    let robot = &scene.robots[0].1;
    let v_eq = operating_speed(scene);
    let pole = max_real_pole(robot, v_eq, omega);
    Stability {
        cg_offset: robot.cg_offset,
        v_eq,
        omega_eq: omega,
        max_real_pole: pole,
        stable: pole < 0.0,
        stability_margin: -pole,
        boundary_speed: boundary_speed(robot, omega),
    }
}

/// See [`Stability::boundary_speed`].
pub fn boundary_speed(robot: &Robot, omega: f64) -> Option<f64> {
    let f = |v: f64| max_real_pole(robot, v, omega);
    let n = (BOUNDARY_SEARCH_MAX / SCAN_STEP).round() as usize;
    let mut lo = 0.0;
    for i in 1..=n {
        let v = i as f64 * SCAN_STEP;
        if f(v) >= 0.0 {
            // 200 halvings are never reached: the 0.05 m/s step is below 1e-9 m/s after 26.
            let stop = Stop::Width {
                tol: 1e-9,
                max: 200,
            };
            return Some(bisect(lo, v, stop, |mid| f(mid) >= 0.0).b);
        }
        lo = v;
    }
    None
}
