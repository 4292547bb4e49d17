//! The forces the wheel contacts must carry for a given motion, from the rigid-body equations.
//!
//! Body frame, axle centre: with no lateral slip its lateral acceleration is v omega; the c.g.
//! (at x_g = m_c d / m ahead of the axle) has lateral acceleration v omega + omega' x_g, so the two
//! contacts together carry F_y = m (v omega + omega' x_g), split equally (the two lateral
//! constraints act on the same rigid-body direction: only their sum is determined). Each wheel's
//! spin balance I_w omega_w' = tau_w - r F_x gives its longitudinal force.

use crate::robot::Robot;

/// The forces each wheel contact must carry, in the body frame, and how much of the available
/// friction they use. Normal loads come from a static balance of the c.g. over the two wheels and
/// the caster.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForces {
    /// Longitudinal (forward) force at the right and left contacts, N.
    pub longitudinal: [f64; 2],
    /// Lateral (leftward) force at the right and left contacts, N.
    pub lateral: [f64; 2],
    /// Normal load on the right and left wheels, N.
    pub normal: [f64; 2],
    /// |F| / (mu N) for the right and left wheels: above 1 a real robot would slip.
    pub friction_use: [f64; 2],
}

/// Contact forces for speed `v`, yaw rate `omega`, their rates `dv`, `domega`, and the wheel
/// torques (`tau_r`, `tau_l`, N m) the motors apply.
pub fn contact_forces(
    robot: &Robot,
    (v, omega): (f64, f64),
    (dv, domega): (f64, f64),
    (tau_r, tau_l): (f64, f64),
) -> ContactForces {
    let r = robot.wheel_radius;
    let half = 0.5 * robot.wheel_separation;
    let dwr = (dv + domega * half) / r;
    let dwl = (dv - domega * half) / r;
    let fx = [
        (tau_r - robot.wheel_inertia * dwr) / r,
        (tau_l - robot.wheel_inertia * dwl) / r,
    ];
    let fy_total = robot.total_mass() * (v * omega + domega * robot.com_offset());
    let fy = [0.5 * fy_total, 0.5 * fy_total];
    let (n_wheel, _) = robot.static_normal_loads();
    let mu = robot.contact.friction_coefficient;
    let use_of = |i: usize| fx[i].hypot(fy[i]) / (mu * n_wheel);
    ContactForces {
        longitudinal: fx,
        lateral: fy,
        normal: [n_wheel, n_wheel],
        friction_use: [use_of(0), use_of(1)],
    }
}
