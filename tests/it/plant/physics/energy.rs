//! The physics plant's kinetic energy on the no-slip manifold is the closed form of a rigid
//! body turning about its axle plus two spinning wheels: with the axle centre at speed v and
//! the yaw rate omega, the c.g. (x_g ahead of the axle) moves at (v, omega x_g), so
//! (1/2) m (v^2 + omega^2 x_g^2) + (1/2) I_cm omega^2 = (1/2) m v^2 + (1/2) I_axle omega^2 with
//! I_axle = I_cm + m x_g^2 (Table I's yaw inertia, about the axle), and each wheel adds
//! (1/2) I_w omega_w^2 with omega_w = (v +- omega d_w / 2) / r.

use diffdrive::model::Pose;
use diffdrive::plant::PhysicsPlant;
use diffdrive::robot::Robot;

#[test]
fn kinetic_energy_is_the_rigid_body_closed_form() {
    for d in [0.04, -0.04, 0.0] {
        let robot = Robot::table1().with_cg_offset(d);
        for (v, omega) in [(1.5, 0.0), (0.0, 2.0), (1.2, -0.8)] {
            let mut plant = PhysicsPlant::new(robot.clone(), Pose::default());
            plant.set_state(v, omega, 0.0, 0.0);
            let r = robot.wheel_radius;
            let half = 0.5 * robot.wheel_separation;
            let (wr, wl) = ((v + omega * half) / r, (v - omega * half) / r);
            let want = 0.5 * robot.total_mass() * v * v
                + 0.5 * robot.yaw_inertia * omega * omega
                + 0.5 * robot.wheel_inertia * (wr * wr + wl * wl);
            let got = plant.kinetic_energy();
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "d {d}, v {v}, omega {omega}: {got} J against {want} J"
            );
        }
    }
}
