//! Tracks carry their intended scale, and a track too narrow for the robot is refused with a
//! message that names `scale`, the track's width and the scale that would fit.

use diffdrive::scene::{load_track, load_track_scaled, parse_track_scaled};
use diffdrive::track::check_fits;
use std::path::{Path, PathBuf};

fn track_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/tracks/{name}.ron"))
}

/// The paper's robot: 25 cm wide, 28 cm long; one inset the MPC offers is half the diagonal.
const CHASSIS: f64 = 0.25;
fn half_diagonal() -> f64 {
    0.5 * 0.28f64.hypot(0.25)
}

#[test]
fn bundled_tracks_load_at_their_intended_scale_of_5() {
    // Widths from the files (0.37 m and 0.46 m at 1:1) times 5.
    for (name, width) in [("orca", 0.37), ("rcp", 0.46)] {
        let t = load_track_scaled(&track_file(name), None).unwrap();
        assert_eq!(t.scale(), 5.0);
        assert_eq!(t.intended_scale(), 5.0);
        assert!((t.min_width() - 5.0 * width).abs() < 1e-12, "{name}");
        // A scene's scale is used instead of the intended one.
        let native = load_track(&track_file(name), 1.0).unwrap();
        assert_eq!(native.scale(), 1.0);
        assert_eq!(native.intended_scale(), 5.0);
        assert!((native.min_width() - width).abs() < 1e-12, "{name}");
        assert!((t.length() - 5.0 * native.length()).abs() < 1e-9);
    }
    // A file without `intended_scale` is at 1.
    let t = parse_track_scaled(
        Path::new("t.ron"),
        "Track(name: \"t\", width: Some(1.0), centre: [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)])",
        None,
    )
    .unwrap();
    assert_eq!(
        (t.scale(), t.intended_scale(), t.min_width()),
        (1.0, 1.0, 1.0)
    );
}

#[test]
fn too_narrow_tracks_are_refused_naming_scale_and_width() {
    let inset = half_diagonal();
    // Required: 0.25 + 2 x 0.18769 = 0.62538 m.
    let required = CHASSIS + 2.0 * inset;
    for (name, width) in [("orca", 0.37), ("rcp", 0.46)] {
        let native = load_track(&track_file(name), 1.0).unwrap();
        let e = check_fits(&native, CHASSIS, inset).unwrap_err();
        assert!((e.required_width() - required).abs() < 1e-15);
        assert!((e.min_scale() - required / width).abs() < 1e-12, "{name}");
        let msg = e.to_string();
        assert!(msg.contains("`scale`"), "{msg}");
        assert!(msg.contains(&format!("{width:.3} m wide")), "{msg}");
        assert!(
            msg.contains(&format!("above {:.3}", required / width)),
            "{msg}"
        );
        assert!(msg.contains("intended scale is 5"), "{msg}");
        // At the intended scale they fit, and just above the minimum scale too.
        let t = load_track_scaled(&track_file(name), None).unwrap();
        assert!(check_fits(&t, CHASSIS, inset).is_ok());
        let k = 1.001 * required / width;
        let t = load_track(&track_file(name), k).unwrap();
        assert!(check_fits(&t, CHASSIS, inset).is_ok(), "{name} at {k}");
        let t = load_track(&track_file(name), 0.999 * required / width).unwrap();
        assert!(check_fits(&t, CHASSIS, inset).is_err(), "{name}");
    }
    // The plainer inset (half the chassis width) needs 0.5 m: neither fits at 1:1. An inset of
    // 0.1 m needs 0.45 m: RCP (0.46 m) fits, ORCA (0.37 m) does not.
    let rcp = load_track(&track_file("rcp"), 1.0).unwrap();
    let orca = load_track(&track_file("orca"), 1.0).unwrap();
    assert!(check_fits(&rcp, CHASSIS, 0.125).is_err());
    assert!(check_fits(&orca, CHASSIS, 0.125).is_err());
    assert!(check_fits(&rcp, CHASSIS, 0.1).is_ok());
    assert!(check_fits(&orca, CHASSIS, 0.1).is_err());
    // Nonsense robot numbers are refused, not waved through.
    assert!(check_fits(&rcp, f64::NAN, 0.125).is_err());
    assert!(check_fits(&rcp, CHASSIS, -0.1).is_err());
}
