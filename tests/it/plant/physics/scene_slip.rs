//! Guarantee: a user can write `friction_coefficient: 0.3` in a robot file and see the robot
//! slide in a scene run on the physics plant: the `slip` flag is the physics plant actually
//! sliding, the friction-demand flag of the plants that hold their wheels is `grip_exceeded`,
//! and the record carries the encoders' speed and the slip telemetry. The manoeuvre: a hold at
//! v_c = 2 m/s, omega_c = 2 rad/s needs a lateral acceleration v omega = 4 m/s^2, above
//! mu g = 2.94 m/s^2, so no wheel pair can carry it (closed form: the two cones together carry at
//! most mu (N_r + N_l) < mu W).

use diffdrive::plant::PlantKind;
use diffdrive::scene::load_scene;
use diffdrive::study::run::run_case;
use std::path::PathBuf;

/// Writes a robot (Table I, `mu`) and a one-hold scene with `settings` inside `PlantSettings(..)`
/// into a fresh folder; returns the scene path.
fn write_scene(tag: &str, mu: f64, settings: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("diffdrive-slip-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let robot = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/table1.ron"),
    )
    .expect("table1.ron");
    let end = robot.rfind(')').expect("closing parenthesis");
    let robot = format!(
        "{}\n    contact: Contact(friction_coefficient: {mu}),\n{}",
        &robot[..end],
        &robot[end..]
    );
    std::fs::write(dir.join("slippery.ron"), robot).expect("robot");
    let scene = format!(
        r#"Scene(
    name: "slip",
    robots: [RobotCase(name: "s", file: "slippery.ron", gains: D1)],
    plant: PlantSettings({settings}),
    task: Commands(sequence: [Hold(duration: 3.0, v_c: 2.0, omega_c: 2.0)]),
)"#
    );
    let path = dir.join("slip.ron");
    std::fs::write(&path, scene).expect("scene");
    path
}

#[test]
fn a_slippery_robot_slides_on_the_physics_plant_only() {
    let scene = load_scene(&write_scene("coulomb", 0.3, "")).expect("scene");
    let r = run_case(&scene, 0, PlantKind::Physics, |_| {});
    let c = r.metrics.common();
    println!("{} {c:?}", r.label());
    assert!(r.flags.slip.is_some(), "{}", r.label());
    // Its forces never leave the cones, so its friction demand never exceeds the grip.
    assert!(r.flags.grip_exceeded.is_none(), "{}", r.label());
    // The slide is a flag with its time; the label names only the end (the sequence ran out).
    assert_eq!(r.label(), "completed");
    assert!(r.flags.slip.is_some_and(|f| !f.ended_run && f.t < 3.0));
    assert!(
        c.sliding_fraction > 0.1 && c.max_lateral_slip > 0.01,
        "{c:?}"
    );
    // The encoders see the wheels, not the body, while they slide.
    let rec = &r.record;
    let apart = rec
        .v
        .iter()
        .zip(&rec.v_meas)
        .any(|(v, m)| (v - m).abs() > 0.01);
    assert!(apart);
    assert!(rec.normal_load_caster.iter().skip(1).all(|n| *n > 0.0));

    for kind in [PlantKind::Lpv, PlantKind::Nonlinear] {
        let r = run_case(&scene, 0, kind, |_| {});
        println!("{kind:?}: {}", r.label());
        assert!(r.flags.slip.is_none() && r.flags.grip_exceeded.is_some());
        let c = r.metrics.common();
        assert_eq!((c.max_lateral_slip, c.sliding_fraction), (0.0, 0.0));
        assert_eq!(r.record.v, r.record.v_meas, "no slip: encoders = body");
    }
    let no_slip = load_scene(&write_scene("noslip", 0.3, "wheel_contact: NoSlip")).expect("scene");
    let r = run_case(&no_slip, 0, PlantKind::Physics, |_| {});
    println!("NoSlip physics: {}", r.label());
    assert!(r.flags.slip.is_none() && r.flags.grip_exceeded.is_some());

    let body = load_scene(&write_scene("body", 0.3, "feedback: Body")).expect("scene");
    let r = run_case(&body, 0, PlantKind::Physics, |_| {});
    assert!(r.flags.slip.is_some());
    assert_eq!(r.record.v, r.record.v_meas, "body feedback");
}
