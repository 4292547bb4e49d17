//! The closed loop the MPC test files drive: the racing MPC's command at each tick, held for 67
//! steps of the D2 PI inner loop at 1 kHz (Tustin) on the LPV model plant.
// Each test file that includes this module uses a part of it.
#![allow(dead_code)]

use diffdrive::control::mpc::{MpcConfig, QpProblem, RacingMpc};
use diffdrive::control::{Command, Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::scene::load_track;
use std::path::Path;

/// Inner-loop steps of 1 ms per MPC tick.
pub const INNER_STEPS: usize = 67;

/// The LPV model plant and its PI inner loop.
pub struct Rig {
    /// The plant.
    pub plant: LpvModelPlant,
    /// The inner loop.
    pub inner: PiController,
}

impl Rig {
    /// The plant at `pose`, at rest, with the D2 inner loop.
    pub fn new(robot: &Robot, pose: Pose) -> Rig {
        Rig {
            plant: LpvModelPlant::new(robot.clone(), pose, 1.0 / 15.0),
            inner: PiController::new(robot, PiGains::D2, 1e-3, Discretization::Tustin),
        }
    }

    /// One tick: the MPC's command from the plant's measurement, then the inner steps; returns
    /// the command.
    pub fn tick(&mut self, mpc: &mut RacingMpc) -> Command {
        let c = mpc.step(&self.plant.measurement());
        for _ in 0..INNER_STEPS {
            let m = self.plant.measurement();
            let (er, el) = self.inner.voltages(m.v, m.omega, c.v_c, c.omega_c);
            self.plant.step(er, el, 1e-3);
        }
        c
    }

    /// `ticks` ticks.
    pub fn run(&mut self, mpc: &mut RacingMpc, ticks: usize) {
        for _ in 0..ticks {
            self.tick(mpc);
        }
    }
}

/// The ORCA track at scale 5 and its start pose.
pub fn orca() -> (diffdrive::track::Track, Pose) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let track = load_track(&root.join("scenes/tracks/orca.ron"), 5.0).unwrap();
    let pose = track.start_pose();
    (track, pose)
}

/// The QPs an MPC run with `cfg` on ORCA x5 (Table I robot, c.g. -0.04 m) builds at the ticks
/// `pick` selects out of the first `ticks`, and the controller after the run.
pub fn orca_problems(
    cfg: MpcConfig,
    ticks: usize,
    pick: impl Fn(usize) -> bool,
) -> (Vec<QpProblem>, RacingMpc) {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let (track, pose) = orca();
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    let mut rig = Rig::new(&robot, pose);
    let mut out = Vec::new();
    for tick in 0..ticks {
        rig.tick(&mut mpc);
        if pick(tick) {
            out.push(mpc.last_problem().clone());
        }
    }
    (out, mpc)
}
