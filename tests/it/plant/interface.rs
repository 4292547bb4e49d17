//! The plant and outer-loop interfaces as the sim loop and the reports rely on them: the factory
//! builds the plant its kind names (each plant's `name` is its kind's `lpv`, `nonlinear`,
//! `physics`, the labels of the output files and tables); the plants whose wheels cannot slip
//! report no slip telemetry and their encoders read the body motion, and their contact forces
//! are `model::contact_forces` at their own state, rates and wheel torques; a scripted outer
//! loop has no telemetry, never finishes, aborts or diverges.

use diffdrive::control::{Command, OuterLoop, OuterStatus, ScriptedCommands, Telemetry};
use diffdrive::model::{contact_forces, nonlinear_rhs, wheel_speeds, NonlinearState, Pose};
use diffdrive::plant::{
    build_plant, LpvModelPlant, NonlinearPlant, Plant, PlantKind, PlantSettings,
};
use diffdrive::robot::Robot;
use nalgebra::{Vector2, Vector4};

/// The plant of `kind` for `robot` at the origin, with the default settings and no walls.
fn default_plant(kind: PlantKind, robot: &Robot) -> Box<dyn Plant> {
    build_plant(kind, robot, Pose::default(), &PlantSettings::default(), &[])
}

#[test]
fn the_factory_builds_the_plant_its_kind_names() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let names: Vec<&str> = PlantKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, ["lpv", "nonlinear", "physics"]);
    for kind in PlantKind::ALL {
        let mut plant = default_plant(kind, &robot);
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
    let plant = default_plant(PlantKind::Nonlinear, &robot);
    let m = plant.measurement();
    assert_eq!(outer.telemetry(), Telemetry::None);
    assert_eq!(outer.status(&m), OuterStatus::Running);
}

/// The voltages of the contact-force checks, V.
const E: (f64, f64) = (7.0, 4.0);

fn torques(robot: &Robot, v: f64, omega: f64, i_r: f64, i_l: f64) -> (f64, f64) {
    let (wr, wl) = wheel_speeds(robot, v, omega);
    (
        robot.motor.wheel_torque(i_r, wr),
        robot.motor.wheel_torque(i_l, wl),
    )
}

#[test]
fn model_plants_report_the_model_contact_forces_at_their_state() {
    let robot = Robot::table1().with_cg_offset(0.04);
    // Nonlinear: rates from the nonlinear right-hand side at the end of the step.
    let mut nl = NonlinearPlant::new(robot.clone(), Pose::default());
    assert!(nl.contact_forces().is_none(), "no step yet");
    for _ in 0..200 {
        nl.step(E.0, E.1, 1e-3);
    }
    let m = nl.measurement();
    let s: NonlinearState = *nl.state();
    assert_eq!(
        (s.v, s.omega, s.i_r, s.i_l, s.pose),
        (m.v, m.omega, m.i_r, m.i_l, m.pose)
    );
    let rate = nonlinear_rhs(&robot, &s, E.0, E.1);
    let want = contact_forces(
        &robot,
        (s.v, s.omega),
        (rate.v, rate.omega),
        torques(&robot, s.v, s.omega, s.i_r, s.i_l),
    );
    assert_eq!(nl.contact_forces(), Some(want));
    // LPV: rates from the linear model in use, A x + B (e_bar, delta_e) + E.
    let mut lpv = LpvModelPlant::new(robot.clone(), Pose::default(), 1.0 / 15.0);
    for _ in 0..200 {
        lpv.step(E.0, E.1, 1e-3);
    }
    let m = lpv.measurement();
    let model = lpv.model();
    let x = Vector4::new(m.v, m.omega, m.i_r, m.i_l);
    let u = Vector2::new(0.5 * (E.0 + E.1), E.0 - E.1);
    let rate = model.a * x + model.b * u + model.e;
    let want = contact_forces(
        &robot,
        (m.v, m.omega),
        (rate[0], rate[1]),
        torques(&robot, m.v, m.omega, m.i_r, m.i_l),
    );
    let got = lpv.contact_forces().expect("forces after a step");
    for (a, b) in [
        (got.longitudinal, want.longitudinal),
        (got.lateral, want.lateral),
        (got.normal, want.normal),
    ] {
        for i in 0..2 {
            assert!(
                (a[i] - b[i]).abs() <= 1e-12 * b[i].abs().max(1.0),
                "{got:?} vs {want:?}"
            );
        }
    }
    // Neither model plant has walls or other events.
    assert!(nl.drain_events().is_empty() && lpv.drain_events().is_empty());
}

/// The plant settings' documented defaults, the same whether built in code or read from a scene
/// that names none of them: the physics plant, one plant step per inner sample, the LPV model
/// re-linearised at the paper's 15 Hz outer rate, Coulomb wheels, encoder feedback.
#[test]
fn plant_settings_default_to_the_documented_values() {
    use diffdrive::plant::{Feedback, WheelContact};
    let built = PlantSettings::default();
    let read: PlantSettings = ron::from_str("()").unwrap();
    for s in [built, read] {
        assert_eq!(s.default, PlantKind::Physics);
        assert_eq!(s.substeps, 1);
        assert_eq!(s.lpv_relinearize_period, 1.0 / 15.0);
        assert_eq!(s.wheel_contact, WheelContact::Coulomb);
        assert_eq!(s.feedback, Feedback::Encoders);
    }
}

/// `set_motion` (how the validation and the run start a plant at speed) puts every plant at the
/// speed, yaw rate and armature currents given, read back by its measurement before any step.
#[test]
fn set_motion_starts_every_plant_at_the_motion_given() {
    let robot = Robot::table1().with_cg_offset(0.04);
    let (v, omega, i_r, i_l) = (0.7, -0.4, 0.25, 0.1);
    for kind in PlantKind::ALL {
        let mut plant = default_plant(kind, &robot);
        plant.set_motion(v, omega, i_r, i_l);
        let m = plant.measurement();
        for (got, want) in [(m.v, v), (m.omega, omega), (m.i_r, i_r), (m.i_l, i_l)] {
            assert!((got - want).abs() <= 1e-12, "{kind:?}: {m:?}");
        }
    }
}
