//! The stability facts a sweep records, checked against an independent computation: the
//! boundary speed found by bisection in v must be the speed at which the paper's marginal
//! offset (study::maps, bisection in d) equals the robot's offset.

use diffdrive::scene::load_robot;
use diffdrive::study::maps::{marginal_offsets, max_real_pole, Grid};
use diffdrive::sweep::stability::boundary_speed;
use std::path::PathBuf;

fn robot(name: &str) -> diffdrive::robot::Robot {
    load_robot(
        &PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("scenes/robots")
            .join(name),
    )
    .expect("bundled robot")
}

#[test]
fn the_boundary_speed_is_where_the_marginal_offset_is_the_robots() {
    // P2 without back-EMF is unstable at 2 m/s (eq. 3 has a pole at +1.39 1/s there), so its
    // boundary lies below 2 m/s.
    let r = robot("p2-no-backemf.ron");
    let omega = 1.2;
    let vb = boundary_speed(&r, omega).expect("P2 without back-EMF turns unstable");
    assert!(vb > 0.0 && vb < 2.0, "boundary {vb}");
    assert!(max_real_pole(&r, vb * 0.999, omega) < 0.0);
    assert!(max_real_pole(&r, vb * 1.001, omega) > 0.0);
    let grid = Grid {
        d: vec![-0.06, 0.0],
        v: vec![vb],
        omega,
    };
    let d = marginal_offsets(&r, &grid)[0];
    assert!(
        (d - r.cg_offset).abs() < 1e-6,
        "marginal offset {d} at {vb} m/s"
    );
}

#[test]
fn a_robot_with_its_cg_ahead_of_the_axle_has_no_boundary() {
    // P1 (d = +4 cm, no back-EMF) is stable at every speed the paper's map shows (Figure 2).
    let r = robot("p1-no-backemf.ron");
    assert_eq!(boundary_speed(&r, 1.2), None);
}
