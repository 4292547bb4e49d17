//! Robot files: the bundled ones load and equal Table I; every kind of bad input gives a
//! `SceneError` naming the file, line:column and field, never a panic.

use diffdrive::robot::Robot;
use diffdrive::scene::{load_robot, parse_robot};
use std::path::Path;

fn scenes() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots")
}

#[test]
fn bundled_robots_are_table1_with_their_offsets() {
    for (file, d) in [("table1.ron", 0.025), ("p1.ron", 0.04), ("p2.ron", -0.04)] {
        let r = load_robot(&scenes().join(file)).unwrap();
        assert_eq!(r, Robot::table1().with_cg_offset(d), "{file}");
        // Table I: m = 3.40 kg.
        assert!((r.total_mass() - 3.40).abs() < 1e-12);
    }
    let r = load_robot(&scenes().join("p2-no-backemf.ron")).unwrap();
    assert_eq!(r.motor.back_emf_constant, 0.0);
}

fn good_text() -> String {
    std::fs::read_to_string(scenes().join("table1.ron")).unwrap()
}

fn err_of(text: &str) -> diffdrive::scene::SceneError {
    parse_robot(Path::new("bad.ron"), text).expect_err("must be rejected")
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn missing_file_is_an_error_naming_it() {
    let e = load_robot(Path::new("/nonexistent/robot.ron")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent/robot.ron"));
}

#[test]
fn syntax_error_has_a_position() {
    let text = good_text().replace("wheel_radius: 0.042,", "wheel_radius: 0.042 0.1,");
    let e = err_of(&text);
    assert_eq!(e.line, line_of(&text, "wheel_radius"));
    assert!(e.column > 1);
}

#[test]
fn unknown_field_is_named() {
    let text = good_text().replace(
        "wheel_radius: 0.042,",
        "wheel_radius: 0.042, wheel_color: 1.0,",
    );
    let e = err_of(&text);
    assert_eq!(e.field.as_deref(), Some("wheel_color"));
    assert_eq!(e.line, line_of(&text, "wheel_color"));
}

#[test]
fn missing_field_is_named() {
    let text = good_text().replace("inductance: 1.729e-3,", "");
    let e = err_of(&text);
    assert!(e.field.as_deref().unwrap().ends_with("inductance"), "{e}");
    assert!(e.message.contains("missing"));
}

#[test]
fn impossible_values_are_named_with_their_line() {
    for (from, to, field) in [
        (
            "chassis_mass: 2.76,",
            "chassis_mass: -2.76,",
            "chassis_mass",
        ),
        ("wheel_radius: 0.042,", "wheel_radius: 0.0,", "wheel_radius"),
        (
            "inductance: 1.729e-3,",
            "inductance: -1.0,",
            "motor.inductance",
        ),
        ("cg_offset: 0.025,", "cg_offset: 0.2,", "cg_offset"),
        ("yaw_inertia: 0.0521,", "yaw_inertia: 0.001,", "yaw_inertia"),
        (
            "supply_voltage: None,",
            "supply_voltage: Some(-3.0),",
            "motor.supply_voltage",
        ),
    ] {
        let text = good_text().replace(from, to);
        assert_ne!(text, good_text());
        let e = err_of(&text);
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        let key = field.rsplit('.').next().unwrap();
        assert_eq!(e.line, line_of(&text, &format!("{key}:")), "{e}");
    }
}

#[test]
fn non_finite_values_are_rejected() {
    let text = good_text().replace("wheel_mass: 0.32,", "wheel_mass: inf,");
    let e = err_of(&text);
    assert_eq!(e.field.as_deref(), Some("wheel_mass"), "{e}");
    let text = good_text().replace("wheel_mass: 0.32,", "wheel_mass: NaN,");
    let e = err_of(&text);
    assert_eq!(e.field.as_deref(), Some("wheel_mass"), "{e}");
}
