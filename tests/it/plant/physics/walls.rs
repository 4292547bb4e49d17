//! Guarantee: a polyline wall added with `PhysicsPlant::with_walls` stops the chassis: driving
//! straight into a wall at 0.8 m/s produces a `PlantEvent::Collision`, the chassis footprint
//! (l = 0.28 m, centred on the axle) never passes the wall by more than Rapier's allowed contact
//! penetration (5 mm, its default `normalized_allowed_linear_error` at 1 m length unit; we accept
//! 1 cm). With `NoSlip` wheels the constraints still hold against the wall (no lateral slip, the
//! heading unchanged). With Coulomb wheels (mu = 0.8) the pushing wheels spin on the floor: the
//! stall force of the pushing motors exceeds mu N per wheel, so at the end each wheel's
//! longitudinal force is mu N_wheel, N_wheel = (W - W x_g / x_c)/2 (static moment balance with the
//! default caster x_c = l/2); the friction circle then leaves no lateral grip, so the heading is
//! only printed. The reference numbers are the wall position (x = 1.5 m) and Table I geometry.
//! The robots have a 12 V supply: without a clamp the PI integrator winds up against the wall
//! and pushes with kilonewtons, which no bumper (and no soft contact) withstands.

use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::model::GRAVITY;
use diffdrive::plant::{PhysicsPlant, Plant, PlantEvent, WheelContact};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, Outcome, SimConfig};

const WALL_X: f64 = 1.5;

fn with_supply(mut robot: Robot) -> Robot {
    robot.motor.supply_voltage = Some(12.0);
    robot
}

#[test]
fn driving_into_a_wall_stops_at_it_and_reports_a_collision() {
    drive_into_wall(WheelContact::NoSlip);
    drive_into_wall(WheelContact::Coulomb);
}

fn drive_into_wall(contact: WheelContact) {
    let robot = with_supply(Robot::table1().with_cg_offset(0.04));
    let half_l = 0.5 * robot.chassis_length;
    let walls = vec![vec![(WALL_X, -3.0), (WALL_X, 3.0)]];
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default())
        .with_walls(&walls)
        .with_wheel_contact(contact);
    let mut pi = PiController::new(&robot, PiGains::D1, 1e-3, Discretization::Tustin);
    let mut outer = ScriptedCommands(|_| Command {
        v_c: 0.8,
        omega_c: 0.0,
    });
    let cfg = SimConfig {
        t_final: 4.0,
        ..Default::default()
    };
    let rec = simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ());
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    println!("events: {:?}", rec.events);
    let Some(PlantEvent::Collision { t, x, y }) = rec.events.first().cloned() else {
        panic!("no collision event");
    };
    assert!(t > 0.5 && t < 2.5, "collision at t = {t}");
    // The motors keep pushing the chassis against the wall from its first touch to the end of
    // the run (asserted below: at rest, currents > 0.1 A), so the touching never ends and
    // starts again: one event, not one per step of contact.
    assert_eq!(
        rec.events.len(),
        1,
        "{:?}",
        &rec.events[..3.min(rec.events.len())]
    );
    assert!(
        (x + half_l - WALL_X).abs() < 0.01 && y.abs() < 1e-6,
        "at ({x}, {y})"
    );
    let front = rec.x.iter().fold(f64::MIN, |a, x| a.max(x + half_l));
    println!("furthest chassis front {front:.5} m (wall at {WALL_X} m)");
    assert!(
        front < WALL_X + 0.01,
        "the chassis passed the wall: {front}"
    );
    assert!(
        front > WALL_X - 0.01,
        "the chassis never reached the wall: {front}"
    );
    let n = rec.len() - 1;
    let max_theta = rec.theta.iter().fold(0.0_f64, |a, th| a.max(th.abs()));
    println!(
        "{contact:?} at the end: x {:.5}, v {:.2e}, theta {:.2e} (max {max_theta:.2e}), y {:.2e}, lateral slip {:.2e}, currents ({:.3}, {:.3})",
        rec.x[n], rec.v[n], rec.theta[n], rec.y[n], plant.lateral_slip(), rec.i_r[n], rec.i_l[n]
    );
    // Held at the wall: at rest and pushing.
    assert!(rec.v[n].abs() < 1e-3);
    assert!(
        rec.i_r[n] > 0.1 && rec.i_l[n] > 0.1,
        "the motors should be pushing"
    );
    match contact {
        WheelContact::NoSlip => {
            // Still on its wheels.
            assert!(rec.theta.iter().all(|th| th.abs() < 1e-6));
            assert!(rec.y.iter().all(|y| y.abs() < 1e-6));
            assert!(plant.lateral_slip().abs() < 1e-9);
        }
        WheelContact::Coulomb => {
            let weight = robot.total_mass() * GRAVITY;
            let n_wheel =
                0.5 * (weight - weight * robot.com_offset() / (0.5 * robot.chassis_length));
            let grip = robot.contact.friction_coefficient * n_wheel;
            let f = plant.contact_forces().expect("forces");
            let tel = plant.slip_telemetry().expect("telemetry");
            println!("longitudinal forces {:?}, mu N = {grip}", f.longitudinal);
            assert!(tel.on_cone[0] && tel.on_cone[1], "{tel:?}");
            for fx in f.longitudinal {
                assert!((fx / grip - 1.0).abs() < 1e-9, "{fx} vs {grip}");
            }
            assert!(
                tel.wheel_slip[0] > 0.1 && tel.wheel_slip[1] > 0.1,
                "{tel:?}"
            );
        }
    }
}

#[test]
fn turning_along_a_wall_keeps_the_chassis_inside() {
    // A closed square box; driving in a wide circle that would leave it.
    let robot = with_supply(Robot::table1().with_cg_offset(-0.04));
    let half_l = 0.5 * robot.chassis_length;
    let b = 1.2;
    let walls = vec![vec![(-b, -b), (b, -b), (b, b), (-b, b), (-b, -b)]];
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default()).with_walls(&walls);
    let mut pi = PiController::new(&robot, PiGains::D2, 1e-3, Discretization::Tustin);
    let mut outer = ScriptedCommands(|_| Command {
        v_c: 0.8,
        omega_c: 0.5,
    });
    let cfg = SimConfig {
        t_final: 8.0,
        ..Default::default()
    };
    let rec = simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ());
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    println!("events: {:?}", rec.events);
    assert!(!rec.events.is_empty());
    // The footprint's corners stay inside the box (up to the allowed penetration).
    let half_w = 0.5 * robot.chassis_width;
    let mut worst = f64::MIN;
    for k in 0..rec.len() {
        let (s, c) = rec.theta[k].sin_cos();
        for (px, py) in [
            (half_l, half_w),
            (half_l, -half_w),
            (-half_l, half_w),
            (-half_l, -half_w),
        ] {
            let (x, y) = (rec.x[k] + c * px - s * py, rec.y[k] + s * px + c * py);
            worst = worst.max(x.abs().max(y.abs()) - b);
        }
    }
    println!("deepest corner penetration {worst:.5} m");
    assert!(worst < 0.01);
}

/// With several Rapier steps per plant step, a collision is stamped with the time of the
/// Rapier step that found it: inside the plant step that reported it, (t, t + dt]. Three
/// starts a fraction of a step apart put the first contact in different sub-steps. With one
/// Rapier step per plant step the stamp is the end of that plant step, t + dt.
#[test]
fn collision_time_lies_in_the_step_that_reports_it() {
    let robot = with_supply(Robot::table1().with_cg_offset(0.04));
    let walls = vec![vec![(WALL_X, -3.0), (WALL_X, 3.0)]];
    let dt = 1e-3;
    for (x0, substeps) in [(0.0, 8), (0.0004, 8), (0.0009, 8), (0.0, 1), (0.0004, 1)] {
        let mut plant = PhysicsPlant::new(
            robot.clone(),
            Pose {
                x: x0,
                y: 0.0,
                theta: 0.0,
            },
        )
        .with_walls(&walls);
        plant.substeps = substeps;
        let mut found = None;
        for k in 0..4000 {
            plant.step(6.0, 6.0, dt);
            let events = plant.drain_events();
            if let Some(PlantEvent::Collision { t, .. }) = events.first() {
                found = Some((k as f64 * dt, *t));
                break;
            }
        }
        let (t0, t) = found.expect("the robot reaches the wall");
        assert!(
            t > t0 && t <= t0 + dt + 1e-12,
            "x0 {x0}: collision stamped {t} s, reported by the step [{t0}, {}] s",
            t0 + dt
        );
        if substeps == 1 {
            // The plant's clock sums dt per step: the stamp is t0 + dt up to that rounding.
            assert!((t - (t0 + dt)).abs() < 1e-9, "x0 {x0}: {t} vs {}", t0 + dt);
        }
    }
}
