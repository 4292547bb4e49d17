//! Track geometry: the bundled tracks' sizes, projection, curvature, validation errors.

use diffdrive::scene::{load_track, parse_track};
use diffdrive::track::{analyse_run, check_fits, Footprint, LapCounter, Track};
use nalgebra::Vector2;
use std::path::{Path, PathBuf};

fn tracks_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/tracks")
}

#[test]
fn orca_x5_is_1_85_m_wide_and_about_89_m_long() {
    let t = load_track(&tracks_dir().join("orca.ron"), 5.0).unwrap();
    assert_eq!(t.len(), 489);
    assert!(
        (t.min_width() - 1.85).abs() < 1e-9,
        "width {}",
        t.min_width()
    );
    // README: 17.84 m at 1:1, so 89.2 m at x5.
    assert!(
        (t.length() - 5.0 * 17.84).abs() < 0.05,
        "length {}",
        t.length()
    );
    assert!((t.scale() - 5.0).abs() < 1e-12);
    // The curvature from the track data, computed here: the signed Menger curvature
    // 2 (b - a) x (c - b) / (|b - a| |c - b| |c - a|) of each centre-line point and its two
    // neighbours (the curvature of the circle through them), averaged over the 5 points
    // centred on it (circularly; the documented smoothing). The same operations: rounding.
    let pts = t.points();
    let n = pts.len();
    let raw: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            let (u, w) = (b - a, c - b);
            2.0 * (u.x * w.y - u.y * w.x) / (u.norm() * w.norm() * (c - a).norm())
        })
        .collect();
    let smooth: Vec<f64> = (0..n)
        .map(|i| (0..5).map(|k| raw[(i + n + k - 2) % n]).sum::<f64>() / 5.0)
        .collect();
    let want_max = smooth.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let want_min = smooth.iter().cloned().fold(f64::INFINITY, f64::min);
    println!("kappa in [{want_min:.6}, {want_max:.6}] 1/m");
    for (i, (got, want)) in t.curvature().iter().zip(&smooth).enumerate() {
        assert!(
            (got - want).abs() < 1e-12 * want_max,
            "kappa[{i}] {got} vs {want}"
        );
    }
    assert!((t.kappa_max() - want_max).abs() < 1e-12 * want_max.abs());
    assert!((t.kappa_min() - want_min).abs() < 1e-12 * want_min.abs());
    // With no border inset, check_fits asks only for a width above the robot's: 1.85 m > 0.25 m;
    // at 1:1 the 0.37 m track is not wider than 0.37 m, and is wider than 0.25 m.
    assert!(check_fits(&t, 0.25, 0.0).is_ok());
    let native = load_track(&tracks_dir().join("orca.ron"), 1.0).unwrap();
    assert!(check_fits(&native, 0.37, 0.0).is_err());
    assert!(check_fits(&native, 0.25, 0.0).is_ok());
}

#[test]
fn rcp_loads() {
    let t = load_track(&tracks_dir().join("rcp.ron"), 1.0).unwrap();
    assert_eq!(t.len(), 377);
    assert!((t.min_width() - 0.46).abs() < 1e-9);
    assert!((t.length() - 12.85).abs() < 0.01, "length {}", t.length());
}

#[test]
fn circle_curvature_is_one_over_r() {
    let t = Track::circle(4.0, 200, 1.0).unwrap();
    for k in t.curvature() {
        assert!((k - 0.25).abs() < 1e-9, "kappa {k}");
    }
    assert!((t.kappa_min() - 0.25).abs() < 1e-9);
    // Normals point to the left of travel: inwards on a counter-clockwise circle.
    let n0 = t.normals()[0];
    assert!((n0 - Vector2::new(-1.0, 0.0)).norm() < 1e-9);
    assert!((t.left_border()[0] - Vector2::new(3.5, 0.0)).norm() < 1e-9);
    assert!((t.right_border()[0] - Vector2::new(4.5, 0.0)).norm() < 1e-9);
}

#[test]
fn projection_of_known_points() {
    let sq = [
        Vector2::new(0.0, 0.0),
        Vector2::new(10.0, 0.0),
        Vector2::new(10.0, 10.0),
        Vector2::new(0.0, 10.0),
    ];
    let t = Track::new(
        "square",
        &sq,
        diffdrive::track::TrackWidth::Constant(2.0),
        0.0,
    )
    .unwrap();
    assert!((t.length() - 40.0).abs() < 1e-12);
    let p = t.project(&Vector2::new(3.0, 0.5), None);
    assert_eq!(p.segment, 0);
    assert!((p.s - 3.0).abs() < 1e-12);
    assert!(
        (p.lateral - 0.5).abs() < 1e-12,
        "inside is left on a CCW loop"
    );
    let p = t.project(&Vector2::new(10.4, 7.0), Some(1));
    assert_eq!(p.segment, 1);
    assert!((p.s - 17.0).abs() < 1e-12);
    assert!((p.lateral + 0.4).abs() < 1e-12);
    // Windowed and global answers agree on the ORCA track for points all around it.
    let orca = load_track(&tracks_dir().join("orca.ron"), 5.0).unwrap();
    let mut hint = None;
    for i in (0..orca.len()).step_by(7) {
        let q = orca.points()[i] + orca.normals()[i] * 0.6;
        let w = orca.project(&q, hint);
        let g = orca.project(&q, None);
        assert!((w.distance - g.distance).abs() < 1e-12);
        assert!((w.lateral - 0.6).abs() < 0.05, "lateral {}", w.lateral);
        hint = Some(w.segment);
        assert_eq!(orca.nearest_index(&orca.points()[i], hint), i);
    }
}

#[test]
fn laps_and_violations_on_a_circle() {
    let r = 5.0;
    let t = Track::circle(r, 400, 1.0).unwrap();
    let v = 2.0;
    let period = std::f64::consts::TAU * r / v;
    let dt = 0.01;
    let n = (2.5 * period / dt) as usize;
    let (mut ts, mut xs, mut ys, mut th) = (vec![], vec![], vec![], vec![]);
    for k in 0..n {
        let tt = k as f64 * dt;
        let a = v * tt / r;
        // Drift outwards by up to 0.5 m on the second lap.
        let rr = if tt > period { r + 0.5 } else { r };
        ts.push(tt);
        xs.push(rr * a.cos());
        ys.push(rr * a.sin());
        th.push(a + std::f64::consts::FRAC_PI_2);
    }
    let fp = Footprint {
        length: 0.28,
        width: 0.25,
    };
    let rep = analyse_run(&t, &fp, &ts, &xs, &ys, &th);
    assert_eq!(rep.lap_times.len(), 2);
    // The sampled circle is slightly shorter than 2 pi r.
    assert!(
        (rep.lap_times[0] - period).abs() < 0.05,
        "{:?}",
        rep.lap_times
    );
    assert!(rep.violations.violating > 0);
    // Outer corner at r + 0.5 + w/2 (plus the half-length's lever) vs the border at r + 0.5.
    assert!(rep.violations.max_depth > 0.12 && rep.violations.max_depth < 0.2);
    let mut c = LapCounter::new();
    c.update(&t, 0.0, &Vector2::new(r, 0.0));
    assert_eq!(c.laps(), 0);
}

fn err_of(src: &str) -> diffdrive::scene::SceneError {
    parse_track(Path::new("bad.ron"), src, 1.0).unwrap_err()
}

#[test]
fn bad_tracks_are_rejected_with_line_and_column() {
    // Fewer than 3 points.
    let e =
        err_of("Track(\n name: \"t\",\n width: Some(1.0),\n centre: [(0.0, 0.0), (1.0, 0.0)],\n)");
    assert_eq!(e.line, 4);
    assert_eq!(e.field.as_deref(), Some("centre"));
    assert!(e.message.contains("at least 3"), "{e}");
    // Non-finite coordinate: points at the tuple.
    let e = err_of(
        "Track(\n name: \"t\",\n width: Some(1.0),\n centre: [\n  (0.0, 0.0),\n  (10.0, NaN),\n  (10.0, 10.0),\n ],\n)",
    );
    assert_eq!((e.line, e.column), (6, 3), "{e}");
    assert!(e.message.contains("not finite"));
    // Self-intersecting centre line (a bow tie).
    let e = err_of(
        "Track(\n name: \"t\",\n width: Some(0.1),\n centre: [(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)],\n)",
    );
    assert_eq!(e.line, 4, "{e}");
    assert!(e.message.contains("intersects itself"), "{e}");
    // Too wide for its curvature: the inner border folds.
    let e = err_of(
        "Track(\n name: \"t\",\n width: Some(30.0),\n centre: [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)],\n)",
    );
    assert!(
        e.message.contains("folds") || e.message.contains("border intersects"),
        "{e}"
    );
    assert_eq!(e.field.as_deref(), Some("width"));
    // Open: the last point is far from the first.
    let pts: Vec<String> = (0..20).map(|i| format!("({}.0, 0.0)", i)).collect();
    let e = err_of(&format!(
        "Track(\n name: \"t\",\n width: Some(1.0),\n centre: [{}],\n)",
        pts.join(", ")
    ));
    assert!(
        e.message.contains("open") || e.message.contains("intersects"),
        "{e}"
    );
    // Non-positive width and scale, unknown field.
    let sq = "centre: [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]";
    let e = err_of(&format!(
        "Track(\n name: \"t\",\n width: Some(-1.0),\n {sq},\n)"
    ));
    assert_eq!((e.line, e.field.as_deref()), (3, Some("width")), "{e}");
    let e = err_of(&format!(
        "Track(\n name: \"t\",\n width: Some(1.0),\n scale: 0.0,\n {sq},\n)"
    ));
    assert_eq!((e.line, e.field.as_deref()), (4, Some("scale")), "{e}");
    let e = err_of(&format!(
        "Track(\n name: \"t\",\n wdth: Some(1.0),\n {sq},\n)"
    ));
    assert_eq!(e.line, 3, "{e}");
    let e = parse_track(
        Path::new("bad.ron"),
        &format!("Track(\n name: \"t\",\n width: Some(1.0),\n {sq},\n)"),
        -5.0,
    )
    .unwrap_err();
    assert_eq!(e.field.as_deref(), Some("scale"));
    // A repeated first point closes the loop explicitly and is accepted.
    let ok = parse_track(
        Path::new("ok.ron"),
        "Track(name: \"t\", width: Some(1.0), centre: [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0), (0.0, 0.0)])",
        1.0,
    )
    .unwrap();
    assert_eq!(ok.len(), 4);
}
