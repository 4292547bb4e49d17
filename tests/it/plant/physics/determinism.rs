//! Guarantee: the physics plant is deterministic (the same run twice gives records identical
//! bit for bit, walls and collision events included), and a divergence ends a run with a
//! reported `Outcome::Diverged` that names the time, never a panic. The reference numbers are the
//! first run's own record; the divergences are provoked by an infinite and an absurd (1e6 m/s)
//! speed command. The plant's output depends on its state and inputs only: a plant that
//! stepped at another step length before gives what a fresh one gives from the same state.

use diffdrive::control::{Command, ScriptedCommands};
use diffdrive::control::{Discretization, PiController, PiGains};
use diffdrive::model::Pose;
use diffdrive::plant::{PhysicsPlant, Plant, WheelContact};
use diffdrive::robot::Robot;
use diffdrive::sim::{simulate, Outcome, Record, SimConfig};

fn run(v_c: f64, t_final: f64) -> Record {
    let robot = Robot::table1().with_cg_offset(-0.04);
    let walls = vec![vec![(3.0, -5.0), (3.0, 5.0)], vec![(-1.0, 2.0), (5.0, 2.0)]];
    let mut plant = PhysicsPlant::new(robot.clone(), Pose::default()).with_walls(&walls);
    let mut pi = PiController::new(&robot, PiGains::D2, 1e-3, Discretization::Tustin);
    let mut outer = ScriptedCommands(move |t: f64| Command {
        v_c,
        omega_c: if t < 1.0 { 0.0 } else { 1.2 * (3.0 * t).sin() },
    });
    let cfg = SimConfig {
        t_final,
        ..Default::default()
    };
    simulate(&mut plant, &mut pi, &mut outer, &cfg, &mut ())
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

#[test]
fn same_run_twice_is_identical_bit_for_bit() {
    let (a, b) = (run(1.5, 4.0), run(1.5, 4.0));
    assert_eq!(a.outcome, Some(Outcome::Completed));
    assert!(!a.events.is_empty(), "the run should hit a wall");
    println!(
        "{} samples, {} events: {:?}",
        a.len(),
        a.events.len(),
        a.events
    );
    let cols = |r: &Record| {
        [
            &r.t,
            &r.x,
            &r.y,
            &r.theta,
            &r.v,
            &r.omega,
            &r.v_c,
            &r.omega_c,
            &r.e_r,
            &r.e_l,
            &r.i_r,
            &r.i_l,
            &r.friction_use,
        ]
        .map(|c| bits(c))
    };
    assert_eq!(cols(&a), cols(&b));
    assert_eq!(a.saturated, b.saturated);
    assert_eq!(a.events, b.events);
    assert_eq!(a.outcome, b.outcome);
}

#[test]
fn non_finite_state_is_reported_not_a_panic() {
    // Directly: an infinite voltage makes the state non-finite; the plant keeps answering.
    let mut plant = PhysicsPlant::new(Robot::table1(), Pose::default());
    plant.step(f64::INFINITY, 0.0, 1e-3);
    plant.step(1.0, 1.0, 1e-3);
    let m = plant.measurement();
    assert!(plant.diverged() && !m.is_finite());
    assert!(plant.contact_forces().is_none());
    // In a run: an infinite command diverges at the first step.
    let rec = run(f64::INFINITY, 2.0);
    println!("{:?}", rec.outcome);
    match rec.outcome {
        Some(Outcome::Diverged { t, why: reason }) => {
            assert!((t - 1e-3).abs() < 1e-12, "t = {t}");
            assert!(reason.contains("non-finite"), "{reason}");
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
}

#[test]
fn runaway_is_reported_with_its_time() {
    let rec = run(1e6, 2.0);
    println!("{:?}", rec.outcome);
    match rec.outcome {
        Some(Outcome::Diverged { t, why: reason }) => {
            assert!(t > 0.0 && t < 0.1, "t = {t}");
            assert!(reason.contains("exceeds"), "{reason}");
        }
        other => panic!("expected a divergence, got {other:?}"),
    }
}

/// The motor-step constants (armature decay, mean current gap, implicit damping) depend on
/// the step length: after 1 ms steps, a plant reset by `set_state` and stepped at 2.5 ms moves
/// as a fresh plant stepped at 2.5 ms from the same state (the pose differs, which the
/// body-frame dynamics ignore to rounding). With the 1 ms constants kept, the armature decay
/// over a 0.5 ms motor step would be exp(-0.2 ms / tau_e) instead of exp(-0.5 ms / tau_e).
#[test]
fn a_new_step_length_rebuilds_the_motor_constants() {
    let robot = Robot::table1().with_cg_offset(0.04);
    let start = |p: &mut PhysicsPlant| p.set_state(0.6, 0.4, 0.3, -0.2);
    let mut reused =
        PhysicsPlant::new(robot.clone(), Pose::default()).with_wheel_contact(WheelContact::NoSlip);
    for _ in 0..3 {
        reused.step(5.0, 3.0, 1e-3);
    }
    start(&mut reused);
    let mut fresh =
        PhysicsPlant::new(robot, Pose::default()).with_wheel_contact(WheelContact::NoSlip);
    start(&mut fresh);
    for _ in 0..4 {
        reused.step(8.0, -2.0, 2.5e-3);
        fresh.step(8.0, -2.0, 2.5e-3);
    }
    let (a, b) = (reused.measurement(), fresh.measurement());
    for (x, y) in [
        (a.v, b.v),
        (a.omega, b.omega),
        (a.i_r, b.i_r),
        (a.i_l, b.i_l),
    ] {
        assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{a:?} vs {b:?}");
    }
}

/// `diverged()` reads false on a fresh plant and true once a torque is not finite; the plant
/// then measures NaN and has no slip telemetry (nor before its first step).
#[test]
fn diverged_reads_the_non_finite_state() {
    let mut plant = PhysicsPlant::new(Robot::table1(), Pose::default());
    assert!(plant.slip_telemetry().is_none());
    plant.step_torques(0.01, 0.01, 1e-3);
    assert!(!plant.diverged());
    assert!(plant.slip_telemetry().is_some());
    plant.step_torques(f64::NAN, 0.0, 1e-3);
    assert!(plant.diverged());
    assert!(plant.measurement().v.is_nan());
    assert!(plant.slip_telemetry().is_none());
}
