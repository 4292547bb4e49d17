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
