//! Convex-hull perimeters (`track::hull`) against closed forms, and the shortest lap of a
//! circular track.

use diffdrive::scene::parse_track;
use diffdrive::track::hull_perimeter;
use nalgebra::Vector2;
use std::f64::consts::PI;
use std::path::Path;

#[test]
fn a_square_with_points_inside_and_on_its_edges_has_perimeter_4a() {
    let a = 3.0;
    let mut pts = vec![
        Vector2::new(0.0, 0.0),
        Vector2::new(a, 0.0),
        Vector2::new(a, a),
        Vector2::new(0.0, a),
    ];
    // Interior points, points on the edges (collinear with two corners) and a repeated corner
    // change nothing.
    pts.extend([
        Vector2::new(1.0, 1.0),
        Vector2::new(2.0, 0.5),
        Vector2::new(1.5, 0.0),
        Vector2::new(a, 2.0),
        Vector2::new(0.0, 0.0),
    ]);
    assert!((hull_perimeter(&pts) - 4.0 * a).abs() < 1e-12);
}

#[test]
fn a_regular_polygon_has_perimeter_2_n_r_sin_pi_over_n() {
    for n in [3usize, 7, 40] {
        let r = 2.5;
        let pts: Vec<Vector2<f64>> = (0..n)
            .map(|i| {
                let t = 2.0 * PI * i as f64 / n as f64;
                Vector2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        let closed = 2.0 * n as f64 * r * (PI / n as f64).sin();
        assert!((hull_perimeter(&pts) - closed).abs() < 1e-12, "n = {n}");
    }
    // Fewer than two distinct points have no perimeter; two have the segment twice.
    assert_eq!(hull_perimeter(&[Vector2::new(1.0, 1.0)]), 0.0);
    let two = [Vector2::new(0.0, 0.0), Vector2::new(3.0, 4.0)];
    assert!((hull_perimeter(&two) - 10.0).abs() < 1e-12);
}

#[test]
fn the_shortest_lap_of_a_ring_is_its_inner_border_polygon() {
    // A 32-gon centre line of radius 10 m, 2 m wide: the borders are 32-gons of radius 10 +- 1
    // (the normals point to the centre), so the inner border's hull is 2 n 9 sin(pi/n).
    let n = 32;
    let pts: Vec<String> = (0..n)
        .map(|i| {
            let a = 2.0 * PI * i as f64 / n as f64;
            format!("({}, {})", 10.0 * a.cos(), 10.0 * a.sin())
        })
        .collect();
    let text = format!(
        "Track(name: \"ring\", width: Some(2.0), scale: 1.0, intended_scale: 1.0, \
         s_start: 0.0, centre: [{}])",
        pts.join(", ")
    );
    let t = parse_track(Path::new("ring.ron"), &text, 1.0).unwrap();
    let inner = 2.0 * n as f64 * 9.0 * (PI / n as f64).sin();
    assert!(
        (t.min_lap_length() - inner).abs() < 1e-9,
        "{} against {inner}",
        t.min_lap_length()
    );
}
