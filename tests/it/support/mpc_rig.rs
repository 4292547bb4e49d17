//! The closed loop the MPC test files drive: the racing MPC's command at each 15 Hz tick, held
//! over the steps of the D2 PI inner loop at 1 kHz (Tustin) on the LPV model plant that the
//! product's exact clock (`sim::OuterClock`) gives that tick (66 or 67: 1000 / 15 is not an
//! integer).
// Each test file that includes this module uses a part of it.
#![allow(dead_code)]

use diffdrive::control::mpc::{MpcConfig, QpProblem, RacingMpc};
use diffdrive::control::{Command, Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{LpvModelPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::scene::load_track;
use diffdrive::sim::OuterClock;
use std::path::Path;

/// The MPC's rate, Hz (the default `MpcConfig::rate_hz`).
pub const OUTER_HZ: f64 = 15.0;
/// The inner loop's rate, Hz.
pub const INNER_HZ: f64 = 1000.0;

/// The LPV model plant and its PI inner loop.
pub struct Rig {
    /// The plant.
    pub plant: LpvModelPlant,
    /// The inner loop.
    pub inner: PiController,
    /// When each tick fires, in inner samples.
    clock: OuterClock,
    /// Ticks done.
    ticks: u64,
}

impl Rig {
    /// The plant at `pose`, at rest, with the D2 inner loop.
    pub fn new(robot: &Robot, pose: Pose) -> Rig {
        Rig {
            plant: LpvModelPlant::new(robot.clone(), pose, 1.0 / OUTER_HZ),
            inner: PiController::new(robot, PiGains::D2, 1.0 / INNER_HZ, Discretization::Tustin),
            clock: OuterClock::new(OUTER_HZ, INNER_HZ),
            ticks: 0,
        }
    }

    /// One tick: the MPC's command from the plant's measurement, then the inner steps up to
    /// the next tick's sample; returns the command.
    pub fn tick(&mut self, mpc: &mut RacingMpc) -> Command {
        let c = mpc.step(&self.plant.measurement());
        let k = self.ticks;
        self.ticks += 1;
        for _ in self.clock.sample_of_tick(k)..self.clock.sample_of_tick(k + 1) {
            let m = self.plant.measurement();
            let (er, el) = self.inner.voltages(m.v, m.omega, c.v_c, c.omega_c);
            self.plant.step(er, el, 1.0 / INNER_HZ);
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
