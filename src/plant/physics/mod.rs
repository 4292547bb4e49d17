//! The Rapier plant: the robot as one rigid body in a top-down, zero-gravity `rapier2d-f64`
//! world, held on the floor by velocity-level wheel-contact impulses computed here (Coulomb
//! friction cones, or exact no-slip constraints), driven by the two DC motors, and stopped by
//! track walls through Rapier's contact solver.
//!
//! # The body
//!
//! The chassis is ONE dynamic rigid body whose frame origin is the axle centre (body x forward,
//! axle along body y, right wheel at y = -d_w/2). Its collider is a cuboid of the chassis
//! footprint l x w centred on the axle centre (the paper puts the axle near the middle of the
//! chassis), with density 0 so that it adds no mass: the mass properties are set explicitly with
//! `additional_mass_properties`: total mass m = m_c + 2 m_w, centre of mass at
//! x_g = m_c d / m ahead of the axle centre ([`Robot::com_offset`]; the wheels and motors sit on
//! the axle), yaw inertia about that centre I_cm = I - m x_g^2 (parallel-axis theorem from the
//! robot file's I about the axle). [`PhysicsPlant::body_mass_properties`] reads them back from the
//! built body.
//!
//! # The wheel contacts
//!
//! Besides the body's three velocities the plant keeps the two wheel spin rates omega_w,r/l as
//! states (inertia I_w each). With the body-frame velocity of the centre of mass
//! q = (u_f, u_l, omega, omega_w,r, omega_w,l) and the mass metric M = diag(m, m, I_cm, I_w, I_w),
//! the slip velocities of the wheel contacts are linear in q (J constant in the body frame):
//!
//! - lateral slip of the axle: u_l - x_g omega (the same at every point of the axle line, so at
//!   both wheels);
//! - longitudinal slip, right: u_f + (d_w/2) omega - r omega_w,r;
//! - longitudinal slip, left: u_f - (d_w/2) omega - r omega_w,l.
//!
//! Each Rapier step of length h (`substeps` per call to [`Plant::step`], default 1) is made of
//! `motor_substeps` motor/contact steps of length h_m = h / `motor_substeps` (default 5) at
//! the pose of that Rapier step, then the Rapier step itself:
//!
//! 1. the body-frame velocity is turned by 1/`motor_substeps` of the heading change of the
//!    last Rapier step (after first being turned back into the frame of the last contact
//!    solve), so that the frame follows the body through the step and the contact impulse that
//!    keeps the axle on its path is spread over the motor steps as the force acts; the motors
//!    put the torque impulse (k_t k_g mean(i) - beta k_g^2 omega_w) h_m on their wheel's spin
//!    state only, the mean of the exponential armature current over h_m with the wheel speed
//!    held at its value at the END of the motor step (implicit: a sliding wheel is coupled to
//!    nothing but its motor, whose time constant I_w r_a / (k_t k_b k_g^2), 22 us for Table I,
//!    is far below h_m); the currents then advance exactly with that speed held
//!    ([`crate::robot::Motor::advance_current`]); a caster rolling resistance, when the robot
//!    file sets one, puts its impulse (at most c_rr N_c h_m, never more than stops the caster
//!    point) on the body;
//! 2. the wheel contacts act on q ([`WheelContact`]), with the motors' implicit damping in the
//!    wheel spins' inertia. `NoSlip`: q is projected onto the
//!    constraint manifold J q = 0 in the mass metric, lambda = -(J M^-1 J^T)^-1 J q.
//!    `Coulomb` (the default): the same no-slip impulses are computed and, when they fit in the
//!    friction discs |P_i| <= mu N_i h_m (N_i from [`crate::model::normal_loads`]), applied
//!    unchanged, so that inside the cones the plant is the `NoSlip` plant operation for
//!    operation; otherwise the velocity-level complementarity problem of the two wheels' four
//!    impulses is solved (`friction`): a sliding wheel's impulse lies on its disc, opposite to
//!    its slip velocity after the impulse, and the chassis and the wheel spins separate (a wheel
//!    spinning ahead at launch, an axle sliding sideways in a corner). The wheel spin balance
//!    I_w omega_w' = tau - r F_x holds in both regimes, since the wheel spin changes only by the
//!    motor impulse and the contact's longitudinal impulse times r;
//! 3. after the last motor step the velocity is written back to the Rapier body, and Rapier
//!    steps (`PhysicsWorld::step`): it integrates the pose from the body velocity (free
//!    rigid-body flight of the centre of mass, rotation about it), and resolves the contacts
//!    with the walls.
//!
//! The normal loads of a motor step use the centre-of-mass acceleration of the previous motor
//! step (its contact and caster impulses over m h_m; zero at the start): with the default
//! `cg_height` 0 they are the static loads.
//!
//! The `NoSlip` projection is Gauss's principle of least constraint in discrete form: of all
//! velocities allowed by the constraints, the one closest in the kinetic-energy metric to the
//! unconstrained update (free flight plus the applied impulses) is the constrained motion.
//! Since the constraint set at the new pose differs from the one at the old pose by O(h) (the
//! body turned by omega h under a world-fixed velocity), the projected update equals
//! q' = M^-1 (f + J^T lambda/h), J q' = -J' q to first order in h: it is the constrained
//! dynamics, and eliminating lambda gives exactly eq. (2) with m_hat = m + 2 I_w/r^2 and
//! I_hat = I + d_w^2 I_w/(2 r^2), including the m_c d omega^2 and m_c d omega v terms, which
//! arise from projecting the rotated world velocity. There is no drift to correct: the
//! constraints are non-holonomic, and after every projection they hold to rounding. Rapier adds
//! nothing else: zero gravity, zero damping, no sleeping, CCD off, no velocity caps.
//!
//! The scheme is first order in the step. Two errors dominate: the back-EMF of the held wheel
//! speed leads by half a motor step, and the projection between the constraint sets of two
//! frames an angle omega h_m apart loses a fraction (omega h_m)^2/2 of the kinetic energy per
//! motor step (about 1.4e-4 of v per second at omega = 1.2 rad/s, h_m = 0.2 ms, which the inner
//! loop's integrators remove). The defaults (a 1 ms Rapier step at the inner-loop rate of 1 kHz, five
//! 0.2 ms motor steps) are checked, with `NoSlip` contact, against the nonlinear plant in
//! `tests/it/plant/physics/vs_nonlinear.rs` and against eq. (2) in `tests/it/plant/physics/torque_driven.rs`.
//!
//! # Contact forces and slip telemetry
//!
//! The wheel impulses of the last `step` divided by its duration are the contact forces
//! ([`Plant::contact_forces`]): each wheel's longitudinal and lateral force (inside the cones the
//! lateral impulse is split equally when that split fits, as the `NoSlip` plant reports it; only
//! the sum of the two lateral impulses is determined there) and the normal loads of the last
//! motor step. [`Plant::slip_telemetry`] gives the lateral slip of the axle, the wheel slips,
//! the three normal loads, which wheel slid, which contact would have lifted, and the work of
//! the wheel impulses on the slip velocities they leave (never positive: see `friction`).
//! [`Plant::encoder_motion`] gives what the wheel encoders measure,
//! v = r (omega_w,r + omega_w,l)/2 and omega = r (omega_w,r - omega_w,l)/d_w, while
//! [`Plant::measurement`] keeps the true body motion of the axle centre.
//!
//! # Walls, determinism and divergence
//!
//! Walls and collision events: see `walls`. Rapier is used without its `parallel` feature (not
//! in its defaults), in one thread; the friction solve iterates in a fixed order; the same
//! inputs give the same outputs bit for bit. When the state goes non-finite (or Rapier
//! quarantines the body), the plant stops stepping and reports NaN in its [`Measurement`], which
//! `sim::simulate` turns into `Outcome::Diverged`; nothing panics.

mod friction;
mod steps;
mod walls;
mod wheels;

pub use friction::MAX_SWEEPS;
pub use walls::{CONTACT_DISTANCE, WALL_SOLVER_ITERATIONS};
use wheels::WheelConstraints;
pub use wheels::WheelContact;

use super::{ContactForces, Measurement, Plant, PlantEvent};
use crate::model::{normal_loads, NormalLoads, Pose, SlipTelemetry};
use crate::robot::Robot;
use rapier2d_f64::math::{Real, Vector};
use rapier2d_f64::prelude::{
    ColliderBuilder, ColliderHandle, MassProperties, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle,
};
use steps::{turn_frame, FrameTurn};
use wheels::Vector5;

/// What depends only on the motor step length h_m, computed once per length (rebuilt when it
/// changes): the armature decay exp(-h_m r_a / l_a), the mean fraction g of the current's
/// initial gap over a step, the implicit motor damping D, N m s, and the contact pieces with
/// the wheel inertia I_w + D h_m.
#[derive(Clone, Debug)]
struct MotorStep {
    hm: f64,
    decay: f64,
    mean_gap: f64,
    damping: f64,
    wheels: WheelConstraints,
}

/// The Rapier rigid-body plant (see the module docs).
pub struct PhysicsPlant {
    robot: Robot,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    chassis: ColliderHandle,
    /// The contact pieces with the bare wheel inertia I_w ([`PhysicsPlant::step_torques`]).
    wheels_free: WheelConstraints,
    /// The constants of the motor step length in use (see [`MotorStep`]).
    motor_step: Option<MotorStep>,
    /// Heading change of the last Rapier step, rad (spread over the next motor steps).
    last_dtheta: f64,
    /// The body's rotation angle after the last Rapier step, rad (None before the first).
    last_angle: Option<f64>,
    /// How the wheels hold the floor (default [`WheelContact::Coulomb`]).
    pub wheel_contact: WheelContact,
    wheel_spin: [f64; 2],
    current: [f64; 2],
    theta: f64,
    t: f64,
    /// Rapier steps per call to [`Plant::step`] (default 1: a 1 ms Rapier step at 1 kHz).
    pub substeps: usize,
    /// Motor and contact steps per Rapier step (default 5: 0.2 ms at 1 kHz), each an exact
    /// armature step with the wheel speed held, its torque impulse and a contact solve, at the
    /// pose of that Rapier step.
    pub motor_substeps: usize,
    /// Sum of the wheel impulses over the current step (x_r, y_r, x_l, y_l), N s.
    impulse_sum: [f64; 4],
    /// Body-frame centre-of-mass acceleration of the last contact step (a_x, a_y), m/s^2.
    last_accel: (f64, f64),
    /// Normal loads of the last contact step.
    loads: NormalLoads,
    /// Telemetry accumulated over the current step.
    telemetry: SlipTelemetry,
    /// The wheel impulses of the last contact step when it slid (the friction solve's start).
    warm: Option<[f64; 4]>,
    /// Wheel torques at the last internal step, N m.
    last_torque: [f64; 2],
    last_contact: Option<ContactForces>,
    events: Vec<PlantEvent>,
    touching: bool,
    /// The chassis had a contact pair (overlapping, prediction-enlarged boxes) after the last
    /// Rapier step.
    near_wall: bool,
    diverged: bool,
}

impl std::fmt::Debug for PhysicsPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PhysicsPlant")
            .field("t", &self.t)
            .field("measurement", &self.measurement())
            .field("wheel_contact", &self.wheel_contact)
            .field("substeps", &self.substeps)
            .field("diverged", &self.diverged)
            .finish_non_exhaustive()
    }
}

fn glam(x: f64, y: f64) -> Vector {
    Vector::new(x, y)
}

impl PhysicsPlant {
    /// A plant at rest at `pose` (axle centre and heading), with no walls and Coulomb contact.
    pub fn new(robot: Robot, pose: Pose) -> PhysicsPlant {
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        let ip = &mut world.integration_parameters;
        ip.max_ccd_substeps = 0;
        ip.normalized_max_linear_velocity = Real::MAX;
        // Fresh contact distances every step (recycled pairs keep stale user-facing `dist`,
        // which the collision scan reads).
        ip.contact_recycling = false;
        let m = robot.total_mass();
        let xg = robot.com_offset();
        let i_cm = robot.yaw_inertia - m * xg * xg;
        let body = world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(glam(pose.x, pose.y))
                .rotation(pose.theta)
                .additional_mass_properties(MassProperties::new(glam(xg, 0.0), m, i_cm))
                .linear_damping(0.0)
                .angular_damping(0.0)
                .gravity_scale(0.0)
                .can_sleep(false)
                .ccd_enabled(false)
                .allow_fast_rotation(true),
        );
        let chassis = world.insert_collider(
            ColliderBuilder::cuboid(0.5 * robot.chassis_length, 0.5 * robot.chassis_width)
                .density(0.0)
                .friction(0.3)
                .restitution(0.0),
            Some(body),
        );
        let loads = normal_loads(&robot, 0.0, 0.0);
        let mut plant = PhysicsPlant {
            wheels_free: WheelConstraints::new(&robot, robot.wheel_inertia),
            last_dtheta: 0.0,
            last_angle: None,
            motor_step: None,
            robot,
            world,
            body,
            chassis,
            wheel_contact: WheelContact::Coulomb,
            wheel_spin: [0.0; 2],
            current: [0.0; 2],
            theta: pose.theta,
            t: 0.0,
            substeps: 1,
            motor_substeps: 5,
            impulse_sum: [0.0; 4],
            last_accel: (0.0, 0.0),
            loads,
            telemetry: SlipTelemetry::default(),
            warm: None,
            last_torque: [0.0; 2],
            last_contact: None,
            events: Vec::new(),
            touching: false,
            near_wall: false,
            diverged: false,
        };
        // Build the broad/narrow phase once (a zero-length step only applies the changes).
        plant.world.integration_parameters.dt = 0.0;
        plant.world.step();
        plant
    }

    /// The same plant with the wheel contact model `contact`.
    #[must_use]
    pub fn with_wheel_contact(mut self, contact: WheelContact) -> PhysicsPlant {
        self.wheel_contact = contact;
        self
    }

    /// Starts from speed `v` (m/s, of the axle centre), yaw rate `omega` (rad/s) and armature
    /// currents (A), on the no-slip manifold (wheel spins from [`crate::model::wheel_speeds`]),
    /// in steady motion: the load transfer starts from the centre of mass's acceleration on
    /// that steady turn, omega^2 (-x_g, v / omega) = (-omega^2 x_g, v omega) in the body frame.
    pub fn set_state(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        let (wr, wl) = crate::model::wheel_speeds(&self.robot, v, omega);
        self.wheel_spin = [wr, wl];
        self.current = [i_r, i_l];
        let xg = self.robot.com_offset();
        self.last_dtheta = 0.0;
        self.last_accel = (-omega * omega * xg, v * omega);
        let rb = &mut self.world.bodies[self.body];
        let rot = *rb.rotation();
        // The centre of mass moves with v forward and x_g omega sideways.
        rb.set_linvel(rot.transform_vector(glam(v, xg * omega)), true);
        rb.set_angvel(omega, true);
    }

    /// The mass properties of the built Rapier body: (mass kg, local centre of mass (x, y) m,
    /// yaw inertia about the centre of mass kg m^2).
    pub fn body_mass_properties(&self) -> (f64, (f64, f64), f64) {
        let mp = &self.world.bodies[self.body].mass_properties().local_mprops;
        (
            mp.mass(),
            (mp.local_com.x, mp.local_com.y),
            mp.principal_inertia(),
        )
    }

    /// The robot simulated.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The wheel spin states (right, left), rad/s.
    pub fn wheel_spins(&self) -> (f64, f64) {
        (self.wheel_spin[0], self.wheel_spin[1])
    }

    /// The lateral slip speed of the axle centre after the last contact solve, m/s (body frame,
    /// leftward positive): zero to rounding while the wheels grip.
    pub fn lateral_slip(&self) -> f64 {
        self.telemetry.lateral_slip
    }

    /// The kinetic energy of the chassis and the wheel spins, J.
    pub fn kinetic_energy(&self) -> f64 {
        let q = self.load_q();
        let m = self.robot.total_mass();
        let xg = self.robot.com_offset();
        let i_cm = self.robot.yaw_inertia - m * xg * xg;
        let iw = self.robot.wheel_inertia;
        0.5 * (m * (q[0] * q[0] + q[1] * q[1])
            + i_cm * q[2] * q[2]
            + iw * (q[3] * q[3] + q[4] * q[4]))
    }

    /// True once the state went non-finite; the plant then no longer steps.
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    /// Advances by `dt` with the wheel torques (`tau_r`, `tau_l`, N m) applied directly, the
    /// motors bypassed (their currents are left as they are), in `substeps` Rapier steps, each
    /// preceded by one contact solve (with constant torques and the pose frozen between Rapier
    /// steps, motor sub-steps would change nothing in `NoSlip`).
    pub fn step_torques(&mut self, tau_r: f64, tau_l: f64, dt: f64) {
        let n = self.substeps.max(1);
        let h = dt / n as f64;
        let t0 = self.t;
        self.begin_step();
        self.last_torque = [tau_r, tau_l];
        let iw = self.robot.wheel_inertia;
        for _ in 0..n {
            let mut q = self.load_q();
            q[3] += tau_r * h / iw;
            q[4] += tau_l * h / iw;
            self.contact_step(&mut q, false, h);
            self.store_q(&q);
            self.rapier_step(h);
        }
        self.t = t0 + dt;
        self.finish_step(dt);
    }

    /// Wheel torques (right, left) of the last internal step, N m.
    pub fn last_wheel_torques(&self) -> (f64, f64) {
        (self.last_torque[0], self.last_torque[1])
    }

    /// The centre-of-mass velocity in the body frame (forward, left) and the yaw rate.
    fn body_frame_velocity(&self) -> [f64; 3] {
        let rb = &self.world.bodies[self.body];
        let vb = rb.rotation().inverse_transform_vector(rb.linvel());
        [vb.x, vb.y, rb.angvel()]
    }

    /// q = (u_f, u_l, omega, omega_w,r, omega_w,l) from the Rapier body and the wheel states.
    fn load_q(&self) -> Vector5 {
        let [uf, ul, w] = self.body_frame_velocity();
        Vector5::from_column_slice(&[uf, ul, w, self.wheel_spin[0], self.wheel_spin[1]])
    }

    /// Writes q back to the Rapier body (in the world frame) and the wheel states.
    fn store_q(&mut self, q: &Vector5) {
        if self.diverged {
            return;
        }
        self.wheel_spin = [q[3], q[4]];
        let rb = &mut self.world.bodies[self.body];
        let rot = *rb.rotation();
        rb.set_linvel(rot.transform_vector(glam(q[0], q[1])), true);
        rb.set_angvel(q[2], true);
    }
}

impl Plant for PhysicsPlant {
    fn name(&self) -> &'static str {
        "physics"
    }

    fn step(&mut self, e_r: f64, e_l: f64, dt: f64) {
        let n = self.substeps.max(1);
        let nm = self.motor_substeps.max(1);
        let h = dt / n as f64;
        let hm = h / nm as f64;
        let t0 = self.t;
        self.begin_step();
        let mot = &self.robot.motor;
        let e = [mot.clamp_voltage(e_r), mot.clamp_voltage(e_l)];
        let consts = self.prepare_motor_step(hm);
        for _ in 0..n {
            // Back into the frame of the last contact solve, then turned by 1/nm of the last
            // Rapier step's heading change before each motor step (module docs, step 2).
            let mut q = self.load_q();
            let turn = self.last_dtheta;
            turn_frame(&mut q, -turn);
            let part = FrameTurn::new(turn / nm as f64);
            for _ in 0..nm {
                part.apply(&mut q);
                self.motor_contact_step(e, &mut q, hm, consts);
            }
            self.store_q(&q);
            self.rapier_step(h);
        }
        // Keep the clock the sum of the step lengths given (no drift from the substeps).
        self.t = t0 + dt;
        self.finish_step(dt);
    }

    fn measurement(&self) -> Measurement {
        if self.diverged || !self.current.iter().all(|x| x.is_finite()) {
            let nan = f64::NAN;
            return Measurement {
                t: self.t,
                pose: Pose {
                    x: nan,
                    y: nan,
                    theta: nan,
                },
                v: nan,
                omega: nan,
                i_r: nan,
                i_l: nan,
                wheel_speed_r: nan,
                wheel_speed_l: nan,
            };
        }
        let [uf, _, w] = self.body_frame_velocity();
        let p = self.world.bodies[self.body].translation();
        Measurement {
            t: self.t,
            pose: Pose {
                x: p.x,
                y: p.y,
                theta: self.theta,
            },
            // The forward speed is the same at every point of the axle line.
            v: uf,
            omega: w,
            i_r: self.current[0],
            i_l: self.current[1],
            wheel_speed_r: self.wheel_spin[0],
            wheel_speed_l: self.wheel_spin[1],
        }
    }

    fn contact_forces(&self) -> Option<ContactForces> {
        self.last_contact
    }

    fn encoder_motion(&self) -> (f64, f64) {
        if self.diverged {
            return (f64::NAN, f64::NAN);
        }
        let r = self.robot.wheel_radius;
        let [wr, wl] = self.wheel_spin;
        (
            r * (wr + wl) * 0.5,
            r * (wr - wl) / self.robot.wheel_separation,
        )
    }

    fn slip_telemetry(&self) -> Option<SlipTelemetry> {
        (!self.diverged && self.last_contact.is_some()).then_some(self.telemetry)
    }

    fn drain_events(&mut self) -> Vec<PlantEvent> {
        std::mem::take(&mut self.events)
    }

    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.set_state(v, omega, i_r, i_l);
    }
}
