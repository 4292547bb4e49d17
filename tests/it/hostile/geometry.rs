//! Degenerate geometry is refused at load with the file, line:column and
//! field: a centre line whose points lie on one line, coordinates beyond the
//! 1e6 m limit (`reference::MAX_COORDINATE`) in the file or after its `scale` or the scene's
//! factor, borders both on one side of the centre line, and a reference start heading that is
//! not an angle in [-2 pi, 2 pi] or a start position beyond the limit. The same files with sane
//! values load, so each refusal is the value's doing.

use diffdrive::scene::{load_scene, parse_track, SceneError};
use std::path::{Path, PathBuf};

fn track(body: &str) -> String {
    format!("Track(\n    name: \"t\",\n{body}\n)\n")
}

fn parse(body: &str, scale: f64) -> Result<(), SceneError> {
    parse_track(Path::new("t.ron"), &track(body), scale).map(|_| ())
}

/// A 10 m x 10 m square: a valid track for a width of 2 m.
const SQUARE: &str = "(0, 0), (10, 0), (10, 10), (0, 10)";

fn assert_refused(r: Result<(), SceneError>, field: &str, line: usize, needle: &str) {
    let e = r.expect_err("should be refused");
    assert_eq!(e.field.as_deref(), Some(field), "{e}");
    assert_eq!(e.line, line, "{e}");
    assert!(e.message.contains(needle), "`{needle}` not in: {e}");
}

#[test]
fn a_square_track_loads() {
    parse(
        &format!("    width: Some(2.0),\n    centre: [{SQUARE}],"),
        1.0,
    )
    .unwrap();
    let b = "    borders: Borders(left: [(1, 1), (9, 1), (9, 9), (1, 9)], right: [(-1, -1), \
             (11, -1), (11, 11), (-1, 11)]),";
    parse(&format!("{b}\n    centre: [{SQUARE}],"), 1.0).unwrap();
}

#[test]
fn collinear_centre_lines_are_refused_as_collinear() {
    // Four points on the x axis: the implied closing segment runs back over the others.
    let body = "    width: Some(0.5),\n    centre: [(0, 0), (1, 0), (2, 0), (3, 0)],";
    assert_refused(parse(body, 1.0), "centre", 4, "lie on one line");
    // Out and back along a diagonal.
    let body = "    width: Some(0.5),\n    centre: [(0, 0), (1, 1), (2, 2), (3, 3), (2.5, 2.5), (1.5, 1.5)],";
    assert_refused(parse(body, 1.0), "centre", 4, "lie on one line");
    // A bow tie encloses zero signed area but is not collinear: it is refused as crossing itself.
    let body = "    width: Some(0.1),\n    centre: [(0, 0), (10, 10), (10, 0), (0, 10)],";
    assert_refused(parse(body, 1.0), "centre[0]", 4, "intersects itself");
}

#[test]
fn coordinates_beyond_the_limit_are_blamed_on_the_point() {
    let body =
        "    width: Some(2.0),\n    centre: [(0, 0), (1e300, 0), (1e300, 1e300), (0, 1e300)],";
    let e = parse(body, 1.0).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("centre[1]"), "{e}");
    // Line 4, at the second point's `(`.
    assert_eq!((e.line, e.column), (4, 22), "{e}");
    assert!(e.message.contains("1e6 m"), "{e}");
    let body = format!("    width: Some(1e7),\n    centre: [{SQUARE}],");
    assert_refused(parse(&body, 1.0), "width", 3, "beyond");
}

#[test]
fn a_scale_that_pushes_coordinates_beyond_the_limit_is_blamed_on_scale() {
    for s in ["1e300", "1e160", "2e5"] {
        let body = format!("    width: Some(2.0),\n    scale: {s},\n    centre: [{SQUARE}],");
        assert_refused(parse(&body, 1.0), "scale", 4, "beyond");
    }
    // 1e5 puts the far corner at exactly 1e6 m: allowed (the limit is inclusive).
    let body = format!("    width: Some(2.0),\n    scale: 1e5,\n    centre: [{SQUARE}],");
    parse(&body, 1.0).unwrap();
    // The scene's factor on top of the file's: an error with field `scale` and no position in
    // the track file (the scene loader points it at the scene's own `scale`).
    let body = format!("    width: Some(2.0),\n    centre: [{SQUARE}],");
    let e = parse(&body, 1e300).unwrap_err();
    assert_eq!((e.field.as_deref(), e.line), (Some("scale"), 0), "{e}");
}

#[test]
fn borders_on_one_side_of_the_centre_line_are_refused() {
    // Both borders inside the counter-clockwise square, i.e. both on its left.
    let b = "    borders: Borders(left: [(1, 1), (9, 1), (9, 9), (1, 9)], right: [(2, 2), (8, 2), \
             (8, 8), (2, 8)]),";
    assert_refused(
        parse(&format!("{b}\n    centre: [{SQUARE}],"), 1.0),
        "borders.right",
        3,
        "not on the right",
    );
    // Both outside: both on its right.
    let b =
        "    borders: Borders(left: [(-2, -2), (12, -2), (12, 12), (-2, 12)], right: [(-1, -1), \
             (11, -1), (11, 11), (-1, 11)]),";
    assert_refused(
        parse(&format!("{b}\n    centre: [{SQUARE}],"), 1.0),
        "borders.left",
        3,
        "not on the left",
    );
}

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Loads a scene written into a temporary folder beside copies of the bundled robots and of
/// the track text `track` (as `t.ron`); returns the error.
fn scene_error(tag: &str, scene: &str, track: &str) -> Option<SceneError> {
    let dir = std::env::temp_dir().join(format!("diffdrive-geometry-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("t.ron"), track).unwrap();
    let robot = repo("scenes/robots/p1.ron");
    let text = scene.replace("ROBOT", robot.to_str().unwrap());
    std::fs::write(dir.join("s.ron"), text).unwrap();
    let r = load_scene(&dir.join("s.ron")).err();
    std::fs::remove_dir_all(&dir).ok();
    r
}

const RACE: &str =
    "Scene(\n    name: \"race\",\n    robots: [RobotCase(name: \"p1\", file: \"ROBOT\", \
                    gains: D1)],\n    task: Racing(track: \"t.ron\", SCALE laps: 1, max_time: 1.0, \
                    mpc: Mpc(horizon: 5)),\n)\n";

#[test]
fn a_scene_scale_beyond_the_limit_is_blamed_on_the_scene_scale() {
    let t = track(&format!("    width: Some(2.0),\n    centre: [{SQUARE}],"));
    assert!(scene_error("ok", &RACE.replace("SCALE", "scale: 1.0,"), &t).is_none());
    let e = scene_error("big", &RACE.replace("SCALE", "scale: 1e300,"), &t).unwrap();
    assert!(e.file.ends_with("s.ron"), "{e}");
    assert_eq!((e.field.as_deref(), e.line), (Some("scale"), 4), "{e}");
    assert!(e.message.contains("beyond"), "{e}");
    // No scale in the scene: the track file's intended_scale is the factor, and is blamed.
    let t = track(&format!(
        "    width: Some(2.0),\n    intended_scale: 1e300,\n    centre: [{SQUARE}],"
    ));
    let e = scene_error("intended", &RACE.replace("SCALE", ""), &t).unwrap();
    assert!(e.file.ends_with("t.ron"), "{e}");
    assert_eq!(e.field.as_deref(), Some("intended_scale"), "{e}");
}

const TRACKING: &str = "Scene(\n    name: \"trk\",\n    robots: [RobotCase(name: \"p1\", file: \
                        \"ROBOT\", gains: D1)],\n    task: Tracking(rate_hz: 15.0, gains: \
                        Gains(k_x: 1.8, k_y: 2.6, k_theta: 2.69),\n        reference: \
                        Reference(speed: 2.0,\n            start: START,\n            \
                        segments: [Line(length: 4.0)])),\n)\n";

#[test]
fn absurd_start_poses_are_refused_at_the_start() {
    assert!(scene_error(
        "pose-ok",
        &TRACKING.replace("START", "(1.0, 2.0, -3.0)"),
        ""
    )
    .is_none());
    for (tag, start, needle) in [
        ("heading", "(0.0, 0.0, 1e308)", "not an angle"),
        ("heading-7", "(0.0, 0.0, 7.0)", "not an angle"),
        ("heading-nan", "(0.0, 0.0, NaN)", "finite"),
        ("x", "(1e300, 0.0, 0.0)", "beyond"),
    ] {
        let e = scene_error(tag, &TRACKING.replace("START", start), "").unwrap();
        assert_eq!(e.field.as_deref(), Some("reference.start"), "{tag}: {e}");
        assert_eq!(e.line, 6, "{tag}: {e}");
        assert!(e.message.contains(needle), "{tag}: {e}");
    }
}
