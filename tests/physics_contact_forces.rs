//! Guarantee: on a steady turn at (2 m/s, 1.2 rad/s) under the inner loop, the wheel contact
//! forces the physics plant derives from its constraint impulses (lambda / dt) agree within 1 %
//! with `model::contact_forces` (the rigid-body balance: lateral m (v omega + omega' x_g) split
//! equally, longitudinal (tau - I_w omega_w')/r), for P1 (d = +0.04 m, D-I) and P2 (d = -0.04 m,
//! D-II). The reference numbers are `model::contact_forces` evaluated at the physics plant's own
//! measured state and wheel torques; the rates come from `model::nonlinear_rhs` (about zero).

use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::{contact_forces, nonlinear_rhs, NonlinearState, Pose};
use diffdrive::plant::{PhysicsPlant, Plant};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, Outcome, SimConfig};

fn check(d: f64, gains: PiGains) {
    let robot = Robot::table1().with_cg_offset(d);
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
    let mut pi = PiController::new(&robot, gains, 1e-3, Discretization::Tustin);
    let mut outer = ScriptedCommands(|_| Command {
        v_c: 2.0,
        omega_c: 1.2,
    });
    let cfg = SimConfig {
        t_final: 6.0,
        ..Default::default()
    };
    let rec = simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ());
    assert_eq!(rec.outcome, Some(Outcome::Completed));
    let n = rec.len() - 1;
    let m = plant.measurement();
    assert!(
        (m.v - 2.0).abs() < 1e-3 && (m.omega - 1.2).abs() < 1e-3,
        "{m:?}"
    );
    let phys = plant.contact_forces().expect("forces");
    let s = NonlinearState {
        v: m.v,
        omega: m.omega,
        i_r: m.i_r,
        i_l: m.i_l,
        pose: m.pose,
    };
    let rate = nonlinear_rhs(&robot, &s, rec.e_r[n], rec.e_l[n]);
    let mot = &robot.motor;
    let torques = (
        mot.wheel_torque(m.i_r, m.wheel_speed_r),
        mot.wheel_torque(m.i_l, m.wheel_speed_l),
    );
    let model = contact_forces(&robot, (m.v, m.omega), (rate.v, rate.omega), torques);
    println!("d = {d:+}: physics {phys:?}");
    println!("d = {d:+}: model   {model:?}");
    let pairs = [
        (
            "longitudinal r",
            phys.longitudinal[0],
            model.longitudinal[0],
        ),
        (
            "longitudinal l",
            phys.longitudinal[1],
            model.longitudinal[1],
        ),
        ("lateral r", phys.lateral[0], model.lateral[0]),
        ("lateral l", phys.lateral[1], model.lateral[1]),
        ("normal r", phys.normal[0], model.normal[0]),
        (
            "friction use r",
            phys.friction_use[0],
            model.friction_use[0],
        ),
        (
            "friction use l",
            phys.friction_use[1],
            model.friction_use[1],
        ),
    ];
    for (name, a, b) in pairs {
        let rel = (a - b).abs() / b.abs();
        println!("d = {d:+}: {name}: {a:.5} vs {b:.5} ({rel:.2e})");
        assert!(rel < 0.01, "{name}: {a} vs {b}");
    }
    // The lateral force is the centripetal one, m v omega, to the same accuracy.
    let centripetal = robot.total_mass() * m.v * m.omega;
    let lat = phys.lateral[0] + phys.lateral[1];
    assert!(
        (lat / centripetal - 1.0).abs() < 0.01,
        "{lat} vs {centripetal}"
    );
}

#[test]
fn p1_steady_turn_forces() {
    check(0.04, PiGains::D1);
}

#[test]
fn p2_steady_turn_forces() {
    check(-0.04, PiGains::D2);
}
