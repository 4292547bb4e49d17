//! Every plant keeps its own clock: after n steps of dt its measurement's time is n dt (the
//! sum of the steps, to rounding), whatever sub-steps it takes inside. The sim loop stamps
//! samples with its own sample clock; a plant driven directly must still tell the time.

use diffdrive::model::Pose;
use diffdrive::plant::{LpvModelPlant, NonlinearPlant, PhysicsPlant, Plant};
use diffdrive::robot::Robot;

fn check(plant: &mut dyn Plant, dt: f64, n: usize) {
    for _ in 0..n {
        plant.step(3.0, 2.0, dt);
    }
    let t = plant.measurement().t;
    let want = n as f64 * dt;
    assert!(
        (t - want).abs() <= 1e-12 * want,
        "{}: t = {t} s after {n} steps of {dt} s",
        plant.name()
    );
}

#[test]
fn each_plant_measures_the_sum_of_its_steps() {
    let robot = Robot::table1().with_cg_offset(0.04);
    check(
        &mut NonlinearPlant::new(robot.clone(), Pose::default()),
        1e-3,
        700,
    );
    check(
        &mut LpvModelPlant::new(robot.clone(), Pose::default(), 1.0 / 15.0),
        1e-3,
        700,
    );
    check(&mut PhysicsPlant::new(robot, Pose::default()), 1e-3, 700);
}

/// The LPV plant re-linearises on its own clock: re-linearisation k (k = 0, 1, ...) happens in
/// the first step that starts at or after k * period. Steps of dt start at i dt, so it is step
/// i_k = ceil(k period / dt); the test finds the steps at which `model()` changes (the plant
/// accelerates from rest into a turn, so each new operating point gives a new A) and compares
/// them with i_k computed in integers: period / dt = 1000/15 (never a whole number of steps, and
/// every third k lands exactly on a step start) and 0.01 / 0.004 = 5/2.
#[test]
fn the_lpv_plant_relinearises_in_the_first_step_at_or_after_each_period() {
    let robot = Robot::table1().with_cg_offset(-0.04);
    for (dt, period, num, den) in [(1e-3_f64, 1.0 / 15.0, 1000u64, 15u64), (0.004, 0.01, 5, 2)] {
        let mut plant = LpvModelPlant::new(robot.clone(), Pose::default(), period);
        // One second: the robot is still accelerating, so every operating point is new.
        let steps = (1.0_f64 / dt).round() as usize;
        let mut prev = plant.model().a;
        let mut changed = Vec::new();
        for i in 0..steps {
            plant.step(6.0, 4.0, dt);
            let a = plant.model().a;
            if a != prev || i == 0 {
                changed.push(i as u64);
            }
            prev = a;
        }
        // i_k = ceil(k num / den), for every k whose step is inside the run.
        let want: Vec<u64> = (0..)
            .map(|k: u64| (k * num).div_ceil(den))
            .take_while(|&i| i < steps as u64)
            .collect();
        assert_eq!(changed, want, "dt {dt}, period {period}");
    }
}
