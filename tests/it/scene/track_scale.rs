//! Racing scenes and track scale: a scene that omits `scale` races at the track's intended scale
//! (5 for the bundled tracks), and one whose track is too narrow for the robot is refused when it
//! loads, naming `scale` and the track's width, with exit status 2 from the command line.

use diffdrive::scene::load_scene;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A one-robot racing scene on `track` with the given `scale` line (or none).
fn scene(dir: &Path, name: &str, track: &str, scale: Option<f64>) -> PathBuf {
    let robot = root().join("scenes/robots/p1.ron");
    let track = root().join(format!("scenes/tracks/{track}.ron"));
    let scale = scale.map_or(String::new(), |s| format!("        scale: {s:?},\n"));
    let text = format!(
        "Scene(\n    name: \"{name}\",\n    robots: [RobotCase(name: \"p1\", file: {robot:?}, gains: D1)],\n    \
         inner: Inner(rate_hz: 1000.0, discretization: Tustin),\n    \
         plant: PlantSettings(default: Lpv, substeps: 1, lpv_relinearize_period: 0.06666666666666667),\n    \
         task: Racing(\n        track: {track:?},\n{scale}        laps: 1,\n        max_time: 120.0,\n    ),\n)\n"
    );
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, text).unwrap();
    path
}

fn tmp(tag: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("track-scale-{tag}"));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_scene_without_scale_races_at_the_tracks_intended_scale() {
    let dir = tmp("omit");
    for (track, width) in [("orca", 0.37), ("rcp", 0.46)] {
        let s = load_scene(&scene(&dir, track, track, None)).unwrap();
        let t = s.track().unwrap();
        assert_eq!(t.scale(), 5.0, "{track}");
        assert!((t.min_width() - 5.0 * width).abs() < 1e-12);
        // A scene's own scale replaces it.
        let s = load_scene(&scene(&dir, &format!("{track}-x4"), track, Some(4.0))).unwrap();
        assert_eq!(s.track().unwrap().scale(), 4.0);
    }
}

#[test]
fn a_track_too_narrow_for_the_robot_is_refused_naming_scale_and_width() {
    let dir = tmp("narrow");
    // P1 is 0.25 m wide; with the MPC's default inset (half the chassis width, 0.125 m) it needs
    // 0.25 + 2 x 0.125 = 0.5 m; ORCA at scale 1 is 0.37 m wide.
    let path = scene(&dir, "orca-x1", "orca", Some(1.0));
    let e = load_scene(&path).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("scale"), "{e}");
    // The `scale:` line of the scene (line 8, after `track:`), column 9.
    assert_eq!((e.line, e.column), (8, 9), "{e}");
    assert!(e.message.contains("0.370 m wide"), "{e}");
    assert!(e.message.contains("0.500 m"), "{e}");
    assert!(e.message.contains("above 1.351"), "{e}");
    let out = Command::new(env!("CARGO_BIN_EXE_diffdrive"))
        .arg("validate")
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("`scale`") && stderr.contains("0.370 m wide"),
        "{stderr}"
    );
}
