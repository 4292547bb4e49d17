//! The LPV model frozen at (2 m/s, 1.2 rad/s) departs from the nonlinear model as the manoeuvre
//! leaves the operating point, and only at second order: linearisation error is quadratic in
//! the departure, so a 5x larger step gives a ~25x larger difference (closed-form expectation
//! for a smooth nonlinearity); at zero departure both rest at the same equilibrium. (Against the
//! physics plant the same study has a floor of a few mrad/s from its first-order 1 ms step,
//! which `diffdrive validate` reports.)

use diffdrive::plant::PlantKind;
use diffdrive::scene::load_scene;
use diffdrive::study::validate::departure_study;
use std::path::Path;

#[test]
fn difference_grows_quadratically_with_departure() {
    let scene =
        load_scene(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/validation/validate.ron"))
            .unwrap();
    let dep = departure_study(&scene, PlantKind::Nonlinear, &[0.0, 0.1, 0.5]);
    for robot in ["p1", "p2"] {
        let d: Vec<_> = dep.iter().filter(|d| d.robot == robot).collect();
        assert_eq!(d.len(), 3);
        // At the operating point both models hold the same equilibrium.
        assert!(d[0].max_abs_omega < 1e-9, "{robot}: {:?}", d[0]);
        let ratio = d[2].max_abs_omega / d[1].max_abs_omega;
        assert!(ratio > 10.0 && ratio < 40.0, "{robot}: ratio {ratio}");
    }
}
