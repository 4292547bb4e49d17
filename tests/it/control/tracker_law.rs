//! The Lyapunov tracker of Section IV-A against eqs. (6), (8) and (9) written out by hand in this
//! file, open loop (errors and command at a few poses) and through the `OuterLoop` interface,
//! and in closed loop on a bundled tracking scene with error bounds derived below.
//!
//! Eq. (6): x_e = cos(theta)(x_r - x) + sin(theta)(y_r - y), y_e = -sin(theta)(x_r - x) +
//! cos(theta)(y_r - y), theta_e = theta_r - theta (wrapped).
//! Eqs. (8-9): v_c = v_r cos(theta_e) + k_x x_e, omega_c = omega_r + k_y v_r y_e + k_theta v_r sin(theta_e).

use diffdrive::control::tracking::{tracking_command, tracking_errors};
use diffdrive::control::{
    OuterLoop, OuterStatus, Telemetry, TrackingController, TrackingGains, TrackingTelemetry,
};
use diffdrive::model::Pose;
use diffdrive::plant::{Measurement, PlantKind};
use diffdrive::reference::{Reference, Segment};
use diffdrive::robot::Robot;
use diffdrive::scene::load_scene;

/// Deliberately distinct gains so that a swapped gain shows.
const G: TrackingGains = TrackingGains {
    k_x: 1.8,
    k_y: 2.6,
    k_theta: 2.7,
};

fn pose(x: f64, y: f64, theta: f64) -> Pose {
    Pose { x, y, theta }
}

/// Eq. (6) written out.
fn errors_by_hand(l: &Pose, r: &Pose) -> (f64, f64, f64) {
    let (dx, dy) = (l.x - r.x, l.y - r.y);
    let xe = r.theta.cos() * dx + r.theta.sin() * dy;
    let ye = -r.theta.sin() * dx + r.theta.cos() * dy;
    let mut te = l.theta - r.theta;
    while te > std::f64::consts::PI {
        te -= 2.0 * std::f64::consts::PI;
    }
    while te <= -std::f64::consts::PI {
        te += 2.0 * std::f64::consts::PI;
    }
    (xe, ye, te)
}

/// Eqs. (8-9) written out.
fn command_by_hand(e: (f64, f64, f64), v_r: f64, w_r: f64) -> (f64, f64) {
    (
        v_r * e.2.cos() + G.k_x * e.0,
        w_r + G.k_y * v_r * e.1 + G.k_theta * v_r * e.2.sin(),
    )
}

#[test]
fn a_pose_computed_on_paper() {
    // Robot at the origin heading along x, leader at (1, 2) heading 0.5 rad:
    // x_e = 1, y_e = 2, theta_e = 0.5; with v_r = 2, omega_r = 0.3:
    // v_c = 2 cos 0.5 + 1.8 * 1 = 1.755165 + 1.8 = 3.555165,
    // omega_c = 0.3 + 2.6*2*2 + 2.7*2*sin 0.5 = 0.3 + 10.4 + 5.4*0.4794255 = 13.2888977.
    let e = tracking_errors(&pose(1.0, 2.0, 0.5), &pose(0.0, 0.0, 0.0));
    assert!((e.0 - 1.0).abs() < 1e-15 && (e.1 - 2.0).abs() < 1e-15 && (e.2 - 0.5).abs() < 1e-15);
    let c = tracking_command(&G, e, 2.0, 0.3);
    assert!((c.v_c - 3.555_165).abs() < 1e-6, "v_c = {}", c.v_c);
    assert!(
        (c.omega_c - 13.288_897_7).abs() < 1e-6,
        "omega_c = {}",
        c.omega_c
    );
    // Robot heading +90 degrees at (1, 1), leader at (1, 3): the leader is 2 m ahead, x_e = 2, y_e = 0.
    let e = tracking_errors(
        &pose(1.0, 3.0, std::f64::consts::FRAC_PI_2),
        &pose(1.0, 1.0, std::f64::consts::FRAC_PI_2),
    );
    assert!((e.0 - 2.0).abs() < 1e-12 && e.1.abs() < 1e-12 && e.2.abs() < 1e-15);
    // Leader to the robot's left (robot heading +x, leader at (0, -1) behind-right): y_e = -1,
    // and the lateral term must steer right: omega_c = 0 + 2.6*2*(-1) = -5.2.
    let e = tracking_errors(&pose(0.0, -1.0, 0.0), &pose(0.0, 0.0, 0.0));
    let c = tracking_command(&G, e, 2.0, 0.0);
    assert!((c.omega_c + 5.2).abs() < 1e-12, "omega_c = {}", c.omega_c);
}

#[test]
fn errors_and_commands_match_eqs_6_8_9_over_many_poses() {
    let mut n = 0;
    for i in 0..7 {
        for j in 0..7 {
            let robot = pose(
                0.3 * i as f64 - 1.0,
                -0.2 * j as f64 + 0.5,
                0.9 * i as f64 - 2.0,
            );
            // Heading errors across the wrap: theta_r - theta from about -3.5 to +3.8 rad.
            let leader = pose(
                0.5 * j as f64 - 1.2,
                0.1 * i as f64,
                robot.theta + 1.2 * j as f64 - 3.5,
            );
            let (v_r, w_r) = (0.5 + 0.25 * i as f64, 0.4 * j as f64 - 1.0);
            let e = tracking_errors(&leader, &robot);
            let h = errors_by_hand(&leader, &robot);
            for (a, b) in [(e.0, h.0), (e.1, h.1), (e.2, h.2)] {
                assert!((a - b).abs() < 1e-12, "errors {e:?} vs {h:?}");
            }
            let c = tracking_command(&G, e, v_r, w_r);
            let (v, w) = command_by_hand(h, v_r, w_r);
            assert!((c.v_c - v).abs() < 1e-12 && (c.omega_c - w).abs() < 1e-12);
            n += 1;
        }
    }
    assert_eq!(n, 49);
}

/// The command and the telemetry (leader pose, errors) at each measurement time, and the end
/// of the run at the reference's end.
#[test]
fn controller_uses_the_leader_at_the_measurement_time() {
    // A straight reference along x at 2 m/s from the origin: the leader is at (2 t, 0, 0),
    // v_r = 2, omega_r = 0.
    let reference = Reference {
        speed: 2.0,
        start: (0.0, 0.0, 0.0),
        segments: vec![Segment::Line { length: 10.0 }],
    };
    let robot = Robot::table1();
    let mut c = TrackingController::new(reference, G);
    for &(t, x, y, th) in &[
        (0.5, 0.7, 0.2, 0.1),
        (1.0, 2.3, -0.4, -0.3),
        (2.0, 3.0, 0.1, 0.6),
    ] {
        let m = Measurement::from_motion(&robot, t, pose(x, y, th), (1.0, 0.0), (0.0, 0.0));
        let cmd = c.command(&m);
        let h = errors_by_hand(&pose(2.0 * t, 0.0, 0.0), &pose(x, y, th));
        let (v, w) = command_by_hand(h, 2.0, 0.0);
        assert!(
            (cmd.v_c - v).abs() < 1e-12,
            "t = {t}: v_c {} vs {v}",
            cmd.v_c
        );
        assert!(
            (cmd.omega_c - w).abs() < 1e-12,
            "t = {t}: omega_c {} vs {w}",
            cmd.omega_c
        );
        // The telemetry the run records: the leader's pose and the errors of this command.
        let want = TrackingTelemetry {
            x_ref: 2.0 * t,
            y_ref: 0.0,
            theta_ref: 0.0,
            x_e: h.0,
            y_e: h.1,
            theta_e: h.2,
        };
        let Telemetry::Tracking(got) = c.telemetry() else {
            panic!("the tracker reports tracking telemetry");
        };
        let pairs = [
            ("x_ref", got.x_ref, want.x_ref),
            ("y_ref", got.y_ref, want.y_ref),
            ("theta_ref", got.theta_ref, want.theta_ref),
            ("x_e", got.x_e, want.x_e),
            ("y_e", got.y_e, want.y_e),
            ("theta_e", got.theta_e, want.theta_e),
        ];
        for (name, got, want) in pairs {
            assert!(
                (got - want).abs() < 1e-12,
                "t = {t}: {name} {got} vs {want}"
            );
        }
    }
    // It finishes at the reference's end: 10 m at 2 m/s is 5 s.
    for (t, done) in [(0.0, false), (4.999, false), (5.0, true), (7.0, true)] {
        let m = Measurement::from_motion(&robot, t, pose(0.0, 0.0, 0.0), (1.0, 0.0), (0.0, 0.0));
        let finished = c.status(&m) == OuterStatus::Finished;
        assert_eq!(finished, done, "t = {t}");
    }
}

/// Closed loop on scenes/tracking/p1-d1-pi3.ron (P1, D-I, v_r = 2 m/s, two 90-degree corners of
/// curvature pi/3, outer loop at 15 Hz).
///
/// The bound: the tracker feeds omega_r forward, so a corner only disturbs it through the lag
/// between the commanded and the achieved yaw rate. At a corner the reference yaw rate steps by
/// dw = kappa v_r = 2.094 rad/s; the inner loop lags it by about 1/B_omega (B_omega = 18.26 rad/s,
/// D-I in Table II) and the 15 Hz zero-order hold by half a period T/2 = 1/30 s, so the heading
/// falls behind by about dth = dw (1/B_omega + T/2) = 0.185 rad. That heading deficit starts the
/// lateral loop (closed-loop natural frequency omega_n2 = 3.8 rad/s, zeta = 0.707) with
/// y_e' = v_r dth; the peak of such a damped second-order response is below v_r dth / omega_n2 =
/// 0.097 m. Heading error: at most the deficit dth. We assert those two estimates (with no margin).
/// A sign error in the k_y term makes the lateral loop unstable (the constant term of the
/// characteristic polynomial of eq. (13) turns negative): max|y_e| = 1.44 m with it.
#[test]
fn closed_loop_errors_stay_within_the_lag_bound() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = load_scene(&root.join("scenes/tracking/p1-d1-pi3.ron")).unwrap();
    let (v_r, kappa, b_omega, t_outer, wn2) =
        (2.0, std::f64::consts::PI / 3.0, 18.26, 1.0 / 15.0, 3.8);
    let dth = kappa * v_r * (1.0 / b_omega + t_outer / 2.0);
    let y_bound = v_r * dth / wn2;
    for plant in [PlantKind::Nonlinear, PlantKind::Physics] {
        let r = diffdrive::study::run_case(&scene, 0, plant, |_| {});
        assert_eq!(r.outcome.name(), "completed", "{plant:?}: {}", r.label());
        let m = r.metrics.tracking().expect("tracking metrics");
        eprintln!(
            "{plant:?}: max|y_e| {} (bound {y_bound}), max|theta_e| {} (bound {dth}), max|x_e| {}",
            m.max_abs_y_error, m.max_abs_heading_error, m.max_abs_x_error
        );
        assert!(
            m.max_abs_y_error < y_bound,
            "{plant:?}: max|y_e| = {}",
            m.max_abs_y_error
        );
        assert!(
            m.max_abs_heading_error < dth,
            "{plant:?}: max|theta_e| = {}",
            m.max_abs_heading_error
        );
    }
}
