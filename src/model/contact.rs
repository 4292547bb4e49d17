//! The floor contacts: the forces the wheel contacts must carry for a given motion, the normal
//! loads of the two wheels and the caster (moment balance plus quasi-static load transfer), the
//! closed-form steady-turn slide onset, and the slip telemetry the physics plant reports.
//!
//! # Contact forces for a no-slip motion
//!
//! Body frame, axle centre: with no lateral slip its lateral acceleration is v omega; the c.g.
//! (at x_g = m_c d / m ahead of the axle) has lateral acceleration v omega + omega' x_g, so the two
//! contacts together carry F_y = m (v omega + omega' x_g), split equally (the two lateral
//! constraints act on the same rigid-body direction: only their sum is determined). Each wheel's
//! spin balance I_w omega_w' = tau_w - r F_x gives its longitudinal force.
//!
//! # Normal loads
//!
//! The wheels touch the floor at (0, -d_w/2) (right) and (0, +d_w/2) (left), the caster at
//! (x_c, 0); the centre of mass is at (x_g, 0) at height h, with body-frame acceleration
//! (a_x, a_y). All horizontal contact forces act at floor level, so they have no moment about
//! floor-level axes; with no pitch or roll motion (quasi-static), the moments about the
//! lateral axis through the wheel contacts and about the longitudinal axis through the axle
//! centre give
//!
//! - N_c x_c = W x_g - m a_x h (pitch; W = m g, g = [`GRAVITY`]),
//! - (N_r - N_l) d_w / 2 = m a_y h (roll: a left turn loads the right, outer, wheel),
//! - N_r + N_l + N_c = W (vertical balance).
//!
//! The rotational inertia of the chassis about its roll and pitch axes and the wheels'
//! gyroscopic moments are neglected. A contact that would carry a negative load carries zero,
//! the others take the whole weight, and the contact is flagged as lifted.

use crate::numeric::{bisect, Stop};
use crate::robot::Robot;

/// The forces each wheel contact carries, in the body frame, and how much of the available
/// friction they use. [`contact_forces`] uses the static normal loads; the physics plant reports
/// its own (moment balance with load transfer, [`normal_loads`]).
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

/// Gravitational acceleration, m/s^2 (the value [`Robot::static_normal_loads`] uses).
pub const GRAVITY: f64 = 9.81;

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

/// The normal loads of the three floor contacts, N, and which of them would have lifted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalLoads {
    /// Right wheel, N.
    pub right: f64,
    /// Left wheel, N.
    pub left: f64,
    /// Caster, N.
    pub caster: f64,
    /// (right, left, caster): the balance asked for a negative load, clamped to zero.
    pub lifted: [bool; 3],
}

/// The normal loads (module docs) for a body-frame acceleration (`a_x`, `a_y`) of the centre of
/// mass, m/s^2. With `cg_height` 0 they are the static loads of [`Robot::static_normal_loads`].
pub fn normal_loads(robot: &Robot, a_x: f64, a_y: f64) -> NormalLoads {
    let m = robot.total_mass();
    let weight = m * GRAVITY;
    let h = robot.contact.cg_height;
    let mut lifted = [false; 3];
    let mut caster = (weight * robot.com_offset() - m * a_x * h) / robot.caster_x();
    // A load of exactly zero is carried, not lifted (the c.g. on the axle gives caster = 0).
    if caster < 0.0 {
        caster = 0.0;
        lifted[2] = true;
    } else if caster > weight {
        caster = weight;
        lifted[0] = true;
        lifted[1] = true;
    }
    let wheels = weight - caster;
    let shift = m * a_y * h / robot.wheel_separation;
    let (mut right, mut left) = (0.5 * wheels + shift, 0.5 * wheels - shift);
    if right < 0.0 {
        (right, left) = (0.0, wheels);
        lifted[0] = true;
    } else if left < 0.0 {
        (right, left) = (wheels, 0.0);
        lifted[1] = true;
    }
    NormalLoads {
        right,
        left,
        caster,
        lifted,
    }
}

/// The ground forces a steady turn at speed `v` (m/s, axle centre) on a circle of radius
/// `radius` (m, > 0, turning left) needs, from the rigid-body balance (no slip anywhere).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyTurnForces {
    /// Longitudinal force of the right and left wheel contacts, N.
    pub longitudinal: [f64; 2],
    /// Lateral force of the two wheel contacts together, N (only the sum is determined).
    pub lateral_total: f64,
    /// The normal loads at the turn's accelerations.
    pub loads: NormalLoads,
}

/// The steady-turn forces. With omega = v / R, the centre of mass circles the turn centre
/// (0, R) (body frame, axle centre at the origin), so its acceleration is
/// a = omega^2 (-x_g, R) = (-omega^2 x_g, v omega). The caster (an ideal swivel) moves with
/// (v, omega x_c) and carries only its rolling resistance F_c = -c_rr N_c (v, omega x_c)/|.|.
/// Force balance: F_x,r + F_x,l + F_c,x = m a_x and F_y + F_c,y = m a_y. Zero yaw moment about
/// the centre of mass (wheels at (-x_g, -+d_w/2), caster at (x_c - x_g, 0) from it):
/// -x_g F_y + (d_w/2)(F_x,r - F_x,l) + (x_c - x_g) F_c,y = 0.
pub fn steady_turn_forces(robot: &Robot, v: f64, radius: f64) -> SteadyTurnForces {
    let m = robot.total_mass();
    let xg = robot.com_offset();
    let xc = robot.caster_x();
    let omega = v / radius;
    let (ax, ay) = (-omega * omega * xg, v * omega);
    let loads = normal_loads(robot, ax, ay);
    let (cx, cy) = (v, omega * xc);
    let speed = cx.hypot(cy);
    let crr = robot.contact.caster_rolling_resistance * loads.caster;
    let (fcx, fcy) = if speed > 0.0 {
        (-crr * cx / speed, -crr * cy / speed)
    } else {
        (0.0, 0.0)
    };
    let fy = m * ay - fcy;
    let sum = m * ax - fcx;
    let diff = (xg * fy - (xc - xg) * fcy) / (0.5 * robot.wheel_separation);
    SteadyTurnForces {
        longitudinal: [0.5 * (sum + diff), 0.5 * (sum - diff)],
        lateral_total: fy,
        loads,
    }
}

/// True when the steady-turn forces fit in the two wheel friction cones
/// sqrt(F_x^2 + F_y^2) <= mu N for SOME split of the lateral force: wheel i can take at most
/// s_i = sqrt((mu N_i)^2 - F_x,i^2) sideways, so the turn grips iff |F_x,i| <= mu N_i for both
/// wheels and |F_y| <= s_r + s_l.
pub fn steady_turn_grips(robot: &Robot, v: f64, radius: f64) -> bool {
    let f = steady_turn_forces(robot, v, radius);
    let mu = robot.contact.friction_coefficient;
    let cones = [mu * f.loads.right, mu * f.loads.left];
    let mut side = 0.0;
    for (fx, c) in f.longitudinal.iter().zip(cones) {
        // Past its cone a wheel has no grip to spare sideways (c^2 - fx^2 < 0); a tie
        // |F_x| = mu N just meets the cone and still grips.
        if fx.abs() > c {
            return false;
        }
        side += (c * c - fx * fx).sqrt();
    }
    f.lateral_total.abs() <= side
}

/// The lowest speed (m/s) at which a steady turn of `radius` (m) stops gripping
/// ([`steady_turn_grips`]): the first failing speed of a scan in steps of 0.01 m/s up to
/// 100 m/s, refined by bisection to 1e-12 m/s. Infinity when it grips up to 100 m/s, 0 when
/// it does not grip at any speed of the scan (e.g. a caster drag beyond the wheels' grip).
pub fn steady_turn_slide_speed(robot: &Robot, radius: f64) -> f64 {
    let step = 0.01;
    let mut lo = 0.0;
    for k in 1..=10_000 {
        // The fine scan is for a robot that loses grip and regains it as the speed rises; when
        // grip is lost only once, as on every robot tested, a coarser scan would bisect to the
        // same onset.
        let v = step * f64::from(k);
        if !steady_turn_grips(robot, v, radius) {
            if k == 1 && !steady_turn_grips(robot, 1e-9, radius) {
                return 0.0;
            }
            // 200 halvings are never reached: 0.01 m/s / 2^34 is already below 1e-12 m/s.
            let stop = Stop::Width {
                tol: 1e-12,
                max: 200,
            };
            return bisect(lo, v, stop, |mid| !steady_turn_grips(robot, mid, radius)).mid();
        }
        lo = v;
    }
    f64::INFINITY
}

/// What the physics plant's wheel contacts did over one `Plant::step` (see `crate::plant`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlipTelemetry {
    /// Lateral velocity of the axle centre in the body frame at the end of the step, m/s.
    pub lateral_slip: f64,
    /// r omega_w minus the contact point's forward speed, right and left, at the end of the
    /// step, m/s (positive: the wheel spins ahead of the ground).
    pub wheel_slip: [f64; 2],
    /// Normal loads at the last internal step.
    pub loads: NormalLoads,
    /// (right, left): the wheel's force lay on its friction cone (the contact slid) in at least
    /// one internal step.
    pub on_cone: [bool; 2],
    /// (right, left, caster): the contact would have lifted in at least one internal step.
    pub lifted: [bool; 3],
    /// Work of the wheel contact impulses on the slip velocities they leave, summed over the
    /// internal steps (P^T s' per contact solve), J: zero to rounding while the wheels grip,
    /// negative while they slide, never positive.
    pub friction_work: f64,
    /// Most Gauss-Seidel sweeps of the friction solve in one internal step (0 when the wheels
    /// gripped throughout).
    pub solver_sweeps: usize,
}
