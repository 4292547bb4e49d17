//! The racing MPC's counters add up: every QP is built on H step models, each of which either
//! re-uses last tick's inner discretisation or computes a new one, so over a run
//! discretisations + re-uses = H x solves (when no tick stops before its solve, as on a lap of
//! the LPV plant), and both kinds occur (re-linearising along a plan close to the last one
//! re-uses; a new operating point computes). And the lap counter reads no lap after 4 s.

use diffdrive::control::mpc::{MpcConfig, RacingMpc};
use diffdrive::control::PiGains;
use diffdrive::robot::Robot;

use crate::support::mpc_rig as common;

#[test]
fn discretisations_and_reuses_add_up_to_horizon_times_solves() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let (track, pose) = common::orca();
    let h = 10;
    let cfg = MpcConfig {
        horizon: h,
        ..MpcConfig::default()
    };
    let mut mpc = RacingMpc::new(track, robot.clone(), PiGains::D2, cfg);
    common::Rig::new(&robot, pose).run(&mut mpc, 60);
    let s = mpc.stats();
    assert_eq!(s.ticks, 60, "{s:?}");
    assert_eq!(
        s.discretizations + s.discretization_reuses,
        h * s.solves,
        "{s:?}"
    );
    assert!(
        s.discretization_reuses > 0 && s.discretizations > 0,
        "{s:?}"
    );
    // 60 ticks at 15 Hz are 4 s: at v_max = 2 m/s no lap of the ~89 m centre line is done.
    assert_eq!((mpc.laps(), mpc.lap_times().len()), (0, 0));
}
