//! Scene files: the bundled ones load; bad references, gains and rates give errors with the
//! scene's line:column and the field; a missing robot file points at the scene line naming it.

use diffdrive::scene::load_scene;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

#[test]
fn bundled_scenes_load() {
    for dir in ["scenes/tracking", "scenes/validation"] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().is_some_and(|e| e == "ron") {
                load_scene(&p).unwrap_or_else(|e| panic!("{e}"));
            }
        }
    }
}

/// Writes `text` next to the bundled tracking scenes (so relative robot paths resolve) and loads.
fn load_variant(name: &str, text: &str) -> diffdrive::scene::SceneError {
    let dir = std::env::temp_dir().join(format!(
        "diffdrive-scene-test-{}-{}",
        std::process::id(),
        name.trim_end_matches(".ron")
    ));
    std::fs::create_dir_all(dir.join("tracking")).unwrap();
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::copy(
        root().join("scenes/robots/p1.ron"),
        dir.join("robots/p1.ron"),
    )
    .unwrap();
    let p = dir.join("tracking").join(name);
    std::fs::write(&p, text).unwrap();
    load_scene(&p).expect_err("must be rejected")
}

fn base() -> String {
    std::fs::read_to_string(root().join("scenes/tracking/p1-d1-pi5.ron")).unwrap()
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).unwrap() + 1
}

#[test]
fn zero_length_segment_is_located() {
    let text = base().replace("Line(length: 4.0)", "Line(length: 0.0)");
    let e = load_variant("zero.ron", &text);
    assert_eq!(e.field.as_deref(), Some("segments[2].length"), "{e}");
    assert_eq!(e.line, line_of(&text, "Line(length: 0.0)"), "{e}");
}

#[test]
fn infinite_curvature_and_bad_speed_are_located() {
    let text = base().replacen("Arc(curvature: 0.6283185307179586", "Arc(curvature: inf", 1);
    let e = load_variant("inf.ron", &text);
    assert_eq!(e.field.as_deref(), Some("segments[1].curvature"), "{e}");
    assert_eq!(e.line, line_of(&text, "curvature: inf"));
    let text = base().replace("speed: 2.0", "speed: -1.0");
    let e = load_variant("speed.ron", &text);
    assert_eq!(e.field.as_deref(), Some("reference.speed"), "{e}");
    assert_eq!(e.line, line_of(&text, "speed: -1.0"));
}

#[test]
fn bad_gains_and_rates_are_located() {
    let text = base().replace("omega_n2: 3.8", "omega_n2: 1.0");
    let e = load_variant("gains.ron", &text);
    assert!(e.field.as_deref().unwrap().contains("omega_r"), "{e}");
    let text = base().replace("rate_hz: 15.0", "rate_hz: 0.0");
    let e = load_variant("rate.ron", &text);
    assert!(e.field.as_deref().unwrap().contains("rate_hz"), "{e}");
    assert_eq!(e.line, line_of(&text, "rate_hz: 0.0"));
    let text = base().replace(
        "gains: D1",
        "gains: Gains(g1: -1.0, z1: 1.0, g2: 1.0, z2: 1.0)",
    );
    let e = load_variant("pi.ron", &text);
    assert_eq!(e.field.as_deref(), Some("robots[0].gains"), "{e}");
}

#[test]
fn unknown_field_and_missing_robot_file() {
    let text = base().replace("speed: 2.0,", "speed: 2.0, sped: 1.0,");
    let e = load_variant("unknown.ron", &text);
    assert_eq!(e.field.as_deref(), Some("sped"), "{e}");
    assert_eq!(e.line, line_of(&text, "sped"));
    let text = base().replace("../robots/p1.ron", "../robots/nope.ron");
    let e = load_variant("missing.ron", &text);
    assert_eq!(e.line, line_of(&text, "nope.ron"), "{e}");
    assert!(e.to_string().contains("nope.ron"));
}
