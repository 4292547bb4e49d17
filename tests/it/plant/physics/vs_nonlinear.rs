//! Guarantee: under the paper's inner loop (discrete PI at 1 kHz, D-I on P1 with d = +0.04 m,
//! D-II on P2 with d = -0.04 m, Table I robots), the physics plant with `NoSlip` wheel contact
//! (the exact constraints eq. 2 assumes; its Coulomb default slides in these launches, where the
//! friction demand exceeds mu = 0.8) at its default step (one 1 ms internal step per inner
//! sample) and the
//! nonlinear plant (RK4 of eq. 2 + motors + unicycle, 0.1 ms) agree within 1 % of each signal's
//! range (v, omega, i_r, i_l, theta) and within 1 cm in position over 10 s of a command sequence
//! of steps in v_c and omega_c, a chirp in omega_c and a steady turn at (2 m/s, 1.2 rad/s).
//! The reference numbers are the nonlinear plant's own record.

use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{NonlinearPlant, PhysicsPlant, Plant, WheelContact};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, Outcome, Record, SimConfig};

/// Steps (0-3 s), a chirp in omega_c from 0.2 to 2 Hz (3-6 s), a steady turn (6-10 s).
fn command(t: f64) -> Command {
    if t < 3.0 {
        Command {
            v_c: if t < 0.2 {
                0.0
            } else if t < 1.5 {
                1.0
            } else {
                1.5
            },
            omega_c: if t < 0.8 {
                0.0
            } else if t < 2.2 {
                0.8
            } else {
                -0.6
            },
        }
    } else if t < 6.0 {
        let s = t - 3.0;
        // Instantaneous frequency 0.2 + 0.3 s Hz.
        let phase = std::f64::consts::TAU * (0.2 * s + 0.15 * s * s);
        Command {
            v_c: 1.5,
            omega_c: 1.0 * phase.sin(),
        }
    } else {
        Command {
            v_c: 2.0,
            omega_c: 1.2,
        }
    }
}

fn run(plant: &mut dyn Plant, robot: &Robot, gains: PiGains) -> Record {
    let mut pi = PiController::new(robot, gains, 1e-3, Discretization::Tustin);
    let cfg = SimConfig {
        t_final: 10.0,
        ..Default::default()
    };
    let rec = simulate(
        plant,
        &mut pi,
        &mut ScriptedCommands(command),
        &cfg,
        &mut (),
    );
    assert_eq!(rec.outcome, Some(Outcome::Completed), "{}", plant.name());
    rec
}

fn compare(d: f64, gains: PiGains) {
    let robot = Robot::table1().with_cg_offset(d);
    let phys = run(
        &mut PhysicsPlant::new(robot.clone(), Pose::default())
            .with_wheel_contact(WheelContact::NoSlip),
        &robot,
        gains,
    );
    let nl = run(
        &mut NonlinearPlant::new(robot.clone(), Pose::default()),
        &robot,
        gains,
    );
    assert_eq!(phys.len(), nl.len());
    let signals: [(&str, &[f64], &[f64]); 5] = [
        ("v", &phys.v, &nl.v),
        ("omega", &phys.omega, &nl.omega),
        ("i_r", &phys.i_r, &nl.i_r),
        ("i_l", &phys.i_l, &nl.i_l),
        ("theta", &phys.theta, &nl.theta),
    ];
    for (name, a, b) in signals {
        let (lo, hi) = b
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
        let err = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        println!(
            "d = {d:+}: {name}: range [{lo:.3}, {hi:.3}], max error {err:.3e} = {:.3e} of range",
            err / (hi - lo)
        );
        assert!(err < 0.01 * (hi - lo), "{name} differs by {err}");
    }
    let pos_err = (0..phys.len())
        .map(|k| (phys.x[k] - nl.x[k]).hypot(phys.y[k] - nl.y[k]))
        .fold(0.0, f64::max);
    println!("d = {d:+}: max position error {pos_err:.3e} m");
    assert!(pos_err < 0.01, "positions differ by {pos_err} m");
    let n = phys.len() - 1;
    println!(
        "d = {d:+}: final v {:.4} / {:.4}, omega {:.4} / {:.4}",
        phys.v[n], nl.v[n], phys.omega[n], nl.omega[n]
    );
}

#[test]
fn p1_with_d1_agrees_with_nonlinear() {
    compare(0.04, PiGains::D1);
}

#[test]
fn p2_with_d2_agrees_with_nonlinear() {
    compare(-0.04, PiGains::D2);
}
