//! Two pieces of the physics plant that the bundled robots leave idle or only summarise:
//! - The caster's rolling resistance: coasting straight (no wheel torque, wheels rolling), the
//!   only horizontal force along the motion is c_rr N_c at the caster, so by the power balance
//!   (m + 2 I_w / r^2) v dv/dt = -c_rr N_c v the speed falls linearly at
//!   c_rr N_c / (m + 2 I_w / r^2), and by symmetry the robot keeps its line (no turn, no drift)
//!   and loads its two wheels equally.
//! - The slip telemetry: on the no-slip manifold each wheel's r omega_w equals its contact
//!   point's forward speed v +- omega d_w / 2 and the axle centre has no lateral velocity, so
//!   every slip reads zero; a wheel spun up on a slippery floor spins faster than it rolls.
//! - The caster impulse and the load transfer, worked by hand: the impulse on a body the wheels
//!   cannot hold (mu = 0), capped near rest; the caster load at the coast's own deceleration;
//!   the loads of the first step after `set_state` (its steady turn) and of the step after a
//!   caster impulse alone. And the plant's `Debug`.

use diffdrive::model::{normal_loads, NormalLoads, Pose, GRAVITY};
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
        // One Rapier step per call, and four (the deceleration is constant, so the closed form
        // holds at any step length); the clock is the sum of the step lengths given.
        for substeps in [1, 4] {
            let mut plant = PhysicsPlant::new(robot.clone(), Pose::default())
                .with_wheel_contact(WheelContact::NoSlip);
            plant.substeps = substeps;
            let v0 = 1.5;
            plant.set_state(v0, 0.0, 0.0, 0.0);
            let (h, n) = (1e-3, 500);
            let mut clock = 0.0;
            for _ in 0..n {
                plant.step_torques(0.0, 0.0, h);
                clock += h;
            }
            let m = plant.measurement();
            assert_eq!(m.t, clock);
            let want = v0 - rate * n as f64 * h;
            assert!(
                rate > 0.05,
                "d {d}: a deceleration worth testing, got {rate} m/s^2"
            );
            assert!(
                (m.v - want).abs() < 1e-9,
                "d {d}, {substeps} substeps: v {} m/s after {} s, closed form {want} m/s",
                m.v,
                n as f64 * h
            );
            assert!(
                m.omega.abs() < 1e-12 && m.pose.theta.abs() < 1e-12 && m.pose.y.abs() < 1e-12,
                "d {d}: the straight coast turned: {m:?}"
            );
        }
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

/// The caster impulse on a body the wheels cannot hold (mu = 0: zero friction discs), one
/// 1 ms step from a turn, against the rigid-body impulse response worked by hand: the caster
/// point sits p = (x_c - x_g, 0) from the centre of mass and moves at (v, omega x_c) (the
/// centre of mass at (v, x_g omega) on the no-slip start), the impulse P = c_rr N_c h acts
/// against that velocity (unit n), so omega' = omega - P (x_c - x_g) n_y / I_cm with
/// I_cm = I - m x_g^2 and u' = u - P n / m. Rapier then turns the body by about omega' h in
/// free flight, so the forward speed read in the new frame is cos(theta) u_f' + sin(theta) u_l'.
/// Near rest the impulse is capped at the one that stops the caster point:
/// P = |v_c| / (1/m + (x_c - x_g)^2 n_y^2 / I_cm). With the c.g. raised, the first step's loads
/// are those of the steady turn `set_state` starts on, (-omega^2 x_g, v omega), and the second
/// step's those of the acceleration the caster impulse alone gave, -P n / (m h).
#[test]
fn caster_impulse_on_a_free_body_is_the_hand_worked_rigid_body_response() {
    let h = 1e-3;
    for d in [0.04, -0.04] {
        let mut robot = Robot::table1().with_cg_offset(d);
        robot.contact.friction_coefficient = 0.0;
        robot.contact.caster_rolling_resistance = 0.05;
        robot.contact.cg_height = 0.05;
        let m = robot.total_mass();
        let xg = robot.com_offset();
        let i_cm = robot.yaw_inertia - m * xg * xg;
        let x_c = robot.caster_x();
        let arm = x_c - xg;
        // (v, omega): a turn (P = c_rr N_c h), and two starts slow enough for the cap.
        for (v, omega, capped) in [(0.8, 1.5, false), (1e-6, 0.0, true), (0.0, 1e-5, true)] {
            let first_loads = normal_loads(&robot, -omega * omega * xg, v * omega);
            let n_c = first_loads.caster;
            assert!(n_c > 0.0);
            let (vx, vy) = (v, omega * x_c);
            let speed = vx.hypot(vy);
            let (nx, ny) = (vx / speed, vy / speed);
            let w_eff = 1.0 / m + (arm * ny).powi(2) / i_cm;
            let p = if capped {
                speed / w_eff
            } else {
                robot.contact.caster_rolling_resistance * n_c * h
            };
            assert_eq!(
                capped,
                speed / w_eff < robot.contact.caster_rolling_resistance * n_c * h
            );
            let omega1 = omega - p * arm * ny / i_cm;
            let (uf, ul) = (v - p * nx / m, xg * omega - p * ny / m);
            let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
            plant.set_state(v, omega, 0.0, 0.0);
            plant.step_torques(0.0, 0.0, h);
            let meas = plant.measurement();
            let what = format!("d {d}, v {v}, omega {omega}: {meas:?}");
            // The frame turned by the heading change Rapier made (its rotation update turns by
            // atan(omega h), not omega h: 1e-9 rad less here, read from the pose).
            let turn = omega1 * h;
            assert!(
                (meas.pose.theta - turn).abs() <= turn.abs().powi(3) + 1e-15,
                "{what}: turn {turn}"
            );
            let (s, c) = meas.pose.theta.sin_cos();
            let v1 = c * uf + s * ul;
            assert!(
                (meas.omega - omega1).abs() <= 1e-12 * omega.abs().max(1e-3),
                "{what}"
            );
            assert!((meas.v - v1).abs() <= 1e-12 * v.abs().max(1e-3), "{what}");
            // The impulse moved the yaw rate by a visible amount (not a vacuous comparison).
            if omega != 0.0 {
                assert!((omega1 - omega).abs() > 1e-4 * omega.abs(), "{what}");
            }
            let close = |a: NormalLoads, b: NormalLoads| {
                [(a.right, b.right), (a.left, b.left), (a.caster, b.caster)]
                    .iter()
                    .all(|(x, y)| (x - y).abs() <= 1e-12 * m * GRAVITY)
            };
            let loads = plant.slip_telemetry().expect("telemetry").loads;
            assert!(
                close(loads, first_loads),
                "{what}: {loads:?} vs {first_loads:?}"
            );
            plant.step_torques(0.0, 0.0, h);
            let second = normal_loads(&robot, -p * nx / (m * h), -p * ny / (m * h));
            let loads = plant.slip_telemetry().expect("telemetry").loads;
            assert!(close(loads, second), "{what}: {loads:?} vs {second:?}");
            if v > 0.1 {
                // The caster's lateral push moved load between the wheels.
                assert!(
                    (second.right - second.left).abs() > 1e-6 * m * GRAVITY,
                    "{second:?}"
                );
            }
        }
    }
}

/// With the c.g. a height h above the floor, the coast's own deceleration moves load onto the
/// caster. The whole robot decelerates at a = c_rr N_c / (m + 2 I_w / r^2) (the closed form of
/// the first test), and the moment balance of `normal_loads` gives
/// N_c = (m g x_g + m a h) / x_c, so at the steady deceleration
/// N_c = m g x_g / (x_c - m h c_rr / (m + 2 I_w / r^2)). The plant takes its loads from the
/// centre of mass's acceleration of the previous contact step (wheel and caster impulses over
/// m h_m), which on a straight coast is this deceleration after the first few steps.
#[test]
fn straight_coast_loads_the_caster_at_its_own_deceleration() {
    for d in [0.04, -0.04] {
        let mut robot = Robot::table1().with_cg_offset(d);
        robot.contact.caster_rolling_resistance = 0.05;
        robot.contact.cg_height = 0.05;
        let m = robot.total_mass();
        let r = robot.wheel_radius;
        let m_eff = m + 2.0 * robot.wheel_inertia / (r * r);
        let weight_moment = m * GRAVITY * robot.com_offset();
        let n_c = weight_moment / (robot.caster_x() - m * robot.contact.cg_height * 0.05 / m_eff);
        let static_n_c = normal_loads(&robot, 0.0, 0.0).caster;
        // The transfer is worth testing: it moves the caster load by more than 1 %.
        assert!(
            (n_c - static_n_c).abs() > 0.01 * static_n_c,
            "{n_c} vs {static_n_c}"
        );
        let mut plant = PhysicsPlant::new(robot.clone(), Pose::default())
            .with_wheel_contact(WheelContact::NoSlip);
        plant.set_state(1.5, 0.0, 0.0, 0.0);
        for _ in 0..50 {
            plant.step_torques(0.0, 0.0, 1e-3);
        }
        let loads = plant.slip_telemetry().expect("telemetry").loads;
        assert!(
            (loads.caster - n_c).abs() <= 1e-9 * n_c,
            "d {d}: caster {} N, closed form {n_c} N",
            loads.caster
        );
    }
}

/// `set_state` starts the robot in steady motion, so the first contact step takes its loads at
/// the centre of mass's acceleration on that steady turn, omega^2 (-x_g, v / omega) =
/// (-omega^2 x_g, v omega) in the body frame: with the c.g. raised, the first step's loads are
/// `normal_loads` there (load moved to the outer wheel and, for x_g > 0, off the caster), not
/// the static loads.
#[test]
fn a_start_on_a_turn_loads_the_wheels_as_the_steady_turn_does() {
    for d in [0.04, -0.04] {
        let mut robot = Robot::table1().with_cg_offset(d);
        robot.contact.cg_height = 0.05;
        let (v, omega) = (1.2, 1.5);
        let xg = robot.com_offset();
        let want = normal_loads(&robot, -omega * omega * xg, v * omega);
        let rest = normal_loads(&robot, 0.0, 0.0);
        assert!((want.left - rest.left).abs() > 0.05 * rest.left, "{want:?}");
        let mut plant = PhysicsPlant::new(robot, Pose::default());
        plant.set_state(v, omega, 0.0, 0.0);
        plant.step_torques(0.0, 0.0, 1e-3);
        let got = plant.slip_telemetry().expect("telemetry").loads;
        for (g, w) in [
            (got.right, want.right),
            (got.left, want.left),
            (got.caster, want.caster),
        ] {
            assert!(
                (g - w).abs() <= 1e-12 * rest.left,
                "d {d}: {got:?} vs {want:?}"
            );
        }
    }
}

/// The plant's `Debug` names it and shows its contact model and clock.
#[test]
fn the_plant_debug_shows_its_state() {
    let plant = PhysicsPlant::new(Robot::table1(), Pose::default());
    let text = format!("{plant:?}");
    for part in [
        "PhysicsPlant",
        "wheel_contact: Coulomb",
        "t: 0.0",
        "diverged: false",
    ] {
        assert!(text.contains(part), "{text}");
    }
}
