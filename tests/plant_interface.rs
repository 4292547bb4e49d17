//! The plant and outer-loop interfaces as the sim loop and the reports rely on them: the factory
//! builds the plant its kind names (each plant's `name` is its kind's `lpv`, `nonlinear`,
//! `physics`, the labels of the output files and tables); the plants whose wheels cannot slip
//! report no slip telemetry and their encoders read the body motion; a scripted outer loop has
//! no telemetry, never finishes, aborts or diverges.

use diffdrive::control::{Command, OuterLoop, ScriptedCommands};
use diffdrive::model::Pose;
use diffdrive::plant::{build_plant, PlantKind, PlantSettings};
use diffdrive::robot::Robot;

#[test]
fn the_factory_builds_the_plant_its_kind_names() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let names: Vec<&str> = PlantKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, ["lpv", "nonlinear", "physics"]);
    for kind in PlantKind::ALL {
        let mut plant = build_plant(
            kind,
            &robot,
            Pose::default(),
            &PlantSettings::default(),
            &[],
        );
        assert_eq!(plant.name(), kind.name());
        // Drive it into a turn so that body motion and slip are not trivially zero.
        for _ in 0..300 {
            plant.step(8.0, 5.0, 1e-3);
        }
        let m = plant.measurement();
        assert!(m.v > 0.05 && m.omega > 0.05, "{kind:?}: {m:?}");
        match kind {
            PlantKind::Lpv | PlantKind::Nonlinear => {
                assert!(plant.slip_telemetry().is_none(), "{kind:?}");
                assert_eq!(plant.encoder_motion(), (m.v, m.omega), "{kind:?}");
            }
            PlantKind::Physics => assert!(plant.slip_telemetry().is_some()),
        }
    }
}

#[test]
fn a_scripted_outer_loop_only_commands() {
    let outer = ScriptedCommands(|t| Command {
        v_c: t,
        omega_c: 0.0,
    });
    let robot = Robot::table1();
    let plant = build_plant(
        PlantKind::Nonlinear,
        &robot,
        Pose::default(),
        &PlantSettings::default(),
        &[],
    );
    let m = plant.measurement();
    assert!(outer.telemetry().is_empty());
    assert!(!outer.finished(&m));
    assert_eq!(outer.abort(), None);
    assert_eq!(outer.diverged(), None);
}
