//! Two pieces of the physics plant that the bundled robots leave idle or only summarise:
//! - The caster's rolling resistance: coasting straight (no wheel torque, wheels rolling), the
//!   only horizontal force along the motion is c_rr N_c at the caster, so by the power balance
//!   (m + 2 I_w / r^2) v dv/dt = -c_rr N_c v the speed falls linearly at
//!   c_rr N_c / (m + 2 I_w / r^2), and by symmetry the robot keeps its line (no turn, no drift)
//!   and loads its two wheels equally.
//! - The slip telemetry: on the no-slip manifold each wheel's r omega_w equals its contact
//!   point's forward speed v +- omega d_w / 2 and the axle centre has no lateral velocity, so
//!   every slip reads zero; a wheel spun up on a slippery floor spins faster than it rolls.

use diffdrive::model::{normal_loads, Pose};
use diffdrive::plant::{PhysicsPlant, Plant, WheelContact};
use diffdrive::robot::Robot;

#[test]
fn caster_rolling_resistance_decelerates_a_straight_coast_at_the_closed_form_rate() {
    for d in [0.04, -0.04] {
        let mut robot = Robot::table1().with_cg_offset(d);
        robot.contact.caster_rolling_resistance = 0.05;
        let n_c = normal_loads(&robot, 0.0, 0.0).caster;
        let r = robot.wheel_radius;
        let m_eff = robot.total_mass() + 2.0 * robot.wheel_inertia / (r * r);
        let rate = robot.contact.caster_rolling_resistance * n_c / m_eff;
        let mut plant = PhysicsPlant::new(robot.clone(), Pose::default())
            .with_wheel_contact(WheelContact::NoSlip);
        let v0 = 1.5;
        plant.set_state(v0, 0.0, 0.0, 0.0);
        let (h, n) = (1e-3, 500);
        for _ in 0..n {
            plant.step_torques(0.0, 0.0, h);
        }
        let m = plant.measurement();
        let want = v0 - rate * n as f64 * h;
        assert!(
            rate > 0.05,
            "d {d}: a deceleration worth testing, got {rate} m/s^2"
        );
        assert!(
            (m.v - want).abs() < 1e-9,
            "d {d}: v {} m/s after {} s, closed form {want} m/s",
            m.v,
            n as f64 * h
        );
        assert!(
            m.omega.abs() < 1e-12 && m.pose.theta.abs() < 1e-12 && m.pose.y.abs() < 1e-12,
            "d {d}: the straight coast turned: {m:?}"
        );
    }
}

/// The caster's impulse on a straight coast points straight back, so with the c.g. above the
/// floor it shifts load between axle and caster but none between the wheels: by the mirror
/// symmetry of the robot and its motion, the right and left wheels carry equal loads.
#[test]
fn straight_coast_loads_both_wheels_equally() {
    for d in [0.04, -0.04] {
        let mut robot = Robot::table1().with_cg_offset(d);
        robot.contact.caster_rolling_resistance = 0.05;
        robot.contact.cg_height = 0.05;
        let mut plant = PhysicsPlant::new(robot, Pose::default());
        plant.set_state(1.5, 0.0, 0.0, 0.0);
        for _ in 0..20 {
            plant.step_torques(0.0, 0.0, 1e-3);
        }
        let n = plant.contact_forces().expect("contact forces").normal;
        assert!(
            (n[0] - n[1]).abs() <= 1e-12 * n[0],
            "d {d}: right {} N, left {} N",
            n[0],
            n[1]
        );
    }
}

#[test]
fn slip_telemetry_reads_zero_on_the_no_slip_manifold() {
    for d in [0.04, -0.04] {
        let robot = Robot::table1().with_cg_offset(d);
        let mut plant =
            PhysicsPlant::new(robot, Pose::default()).with_wheel_contact(WheelContact::NoSlip);
        plant.set_state(1.2, 0.9, 0.0, 0.0);
        plant.step(6.0, 4.0, 1e-3);
        let tel = plant
            .slip_telemetry()
            .expect("the physics plant reports slip");
        for s in [tel.lateral_slip, tel.wheel_slip[0], tel.wheel_slip[1]] {
            assert!(s.abs() < 1e-12, "d {d}: {tel:?}");
        }
    }
}

#[test]
fn a_wheel_spun_up_on_a_slippery_floor_spins_faster_than_it_rolls() {
    let mut robot = Robot::table1().with_cg_offset(-0.04);
    robot.contact.friction_coefficient = 0.1;
    let mut plant = PhysicsPlant::new(robot, Pose::default());
    for _ in 0..50 {
        plant.step(12.0, 12.0, 1e-3);
    }
    let tel = plant
        .slip_telemetry()
        .expect("the physics plant reports slip");
    assert!(
        tel.wheel_slip[0] > 0.01 && tel.wheel_slip[1] > 0.01,
        "driving forward at full voltage on mu = 0.1: {tel:?}"
    );
}
