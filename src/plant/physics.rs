//! The Rapier plant: the robot as one rigid body in a top-down, zero-gravity `rapier2d-f64`
//! world, held on its wheels by velocity-level constraint impulses computed here, driven by the
//! two DC motors, and stopped by track walls through Rapier's contact solver.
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
//! # The wheel constraints, and why the projection is exact
//!
//! Besides the body's three velocities the plant keeps the two wheel spin rates omega_w,r/l as
//! states (inertia I_w each). With the body-frame velocity of the centre of mass
//! q = (u_f, u_l, omega, omega_w,r, omega_w,l) and the mass metric M = diag(m, m, I_cm, I_w, I_w),
//! the wheels impose three LINEAR velocity constraints J q = 0 (J constant in the body frame):
//!
//! - no lateral slip of the axle: u_l - x_g omega = 0 (the lateral velocity is the same at every
//!   point of the axle line, so this one row stands for both wheels);
//! - rolling without slip, right: u_f + (d_w/2) omega - r omega_w,r = 0;
//! - rolling without slip, left: u_f - (d_w/2) omega - r omega_w,l = 0.
//!
//! Each Rapier step of length h (`substeps` per call to [`Plant::step`], default 1) is made of
//! `motor_substeps` motor/constraint steps of length h_m = h / `motor_substeps` (default 5) at
//! the pose of that Rapier step, then the Rapier step itself:
//!
//! 1. the motors advance their armature currents exactly with the wheel speed held over h_m
//!    ([`crate::robot::Motor::advance_current`]) and put the torque impulse
//!    (k_t k_g mean(i) - beta k_g^2 omega_w) h_m on their wheel's spin state only (the mean of
//!    the exponential current over h_m, so the impulse is exact for the held wheel speed);
//! 2. the velocity q (Rapier's body velocity, rotated into the body frame, and the wheel spins)
//!    is projected onto the constraint manifold in the mass metric: the KKT system
//!    M dq = J^T lambda, J (q + dq) = 0, i.e. lambda = -(J M^-1 J^T)^-1 J q; after the last
//!    motor step the velocity is written back to the Rapier body;
//! 3. Rapier steps (`PhysicsPipeline::step` through `PhysicsWorld::step`): it integrates the
//!    pose from the body velocity (free rigid-body flight of the centre of mass, rotation about
//!    it), and resolves the contacts with the walls.
//!
//! This is Gauss's principle of least constraint in discrete form: of all velocities allowed by
//! the constraints, the one closest in the kinetic-energy metric to the unconstrained update
//! (free flight plus the applied impulses) is the constrained motion. Since the constraint set
//! at the new pose differs from the one at the old pose by O(h) (the body turned by omega h
//! under a world-fixed velocity), the projected update equals
//! q' = M^-1 (f + J^T lambda/h), J q' = -J' q to first order in h: it is the constrained
//! dynamics, and eliminating lambda gives exactly eq. (2) with m_hat = m + 2 I_w/r^2 and
//! I_hat = I + d_w^2 I_w/(2 r^2) (the kinetic energy on the manifold is
//! m_hat v^2/2 + I_hat omega^2/2), including the m_c d omega^2 and m_c d omega v terms, which
//! arise from projecting the rotated world velocity. There is no drift to correct: the
//! constraints are non-holonomic (velocity-level, with no position-level manifold to fall off),
//! and after every projection they hold to rounding. The motor reaction reaches the chassis only
//! through the rolling impulses (I_w omega_w' = tau - r F_x), which is how the wheel inertia
//! enters exactly. Rapier adds nothing else: zero gravity, zero damping, no sleeping, CCD off,
//! no velocity caps.
//!
//! The scheme is first order in the step. Two errors dominate: the back-EMF of the held wheel
//! speed lags by half a motor step (about 1 % of the currents in a fast transient at h_m = 1 ms,
//! hence the motor sub-steps: a 5x5 projection costs little next to the 3-5 us of a Rapier
//! pipeline step), and the projection between the constraint sets of two poses an angle
//! omega h apart loses a fraction (omega h)^2/2 of the kinetic energy per Rapier step (about
//! 7e-4 of v per second at omega = 1.2 rad/s, h = 1 ms, which the inner loop's integrators
//! remove). The defaults (a 1 ms Rapier step at the inner-loop rate of 1 kHz, five 0.2 ms motor
//! steps) meet the closed-loop comparison with the nonlinear plant (1 % of each signal's range,
//! 1 cm in position over 10 s; measured about 0.2 % and 1.5 mm, `tests/physics_vs_nonlinear.rs`);
//! the torque-driven comparison with eq. (2) (`tests/physics_torque_driven.rs`) uses
//! h = 1e-4 s and measures about 3e-5 of each signal's range.
//!
//! # Contact forces
//!
//! The constraint impulses of the last `step` divided by its duration are the contact forces:
//! each wheel's longitudinal force from its rolling impulse, the lateral force from the single
//! lateral impulse split equally between the wheels (the two lateral constraints act along the
//! same direction of the rigid body, so only their sum is determined). Normal loads are the
//! static ones of [`Robot::static_normal_loads`].
//!
//! # Walls and collision events
//!
//! [`PhysicsPlant::with_walls`] adds static polyline colliders. Rapier's contact solver stops
//! the chassis; the next projection puts the wheels back on the constraint manifold (a wall
//! impulse can leave at most one Rapier step of lateral slip). Collisions are found by scanning
//! the narrow phase's contact pairs of the chassis collider after each Rapier step (no event
//! channel, so nothing depends on channel or hash-map order): a [`PlantEvent::Collision`] is
//! emitted when the chassis starts touching a wall (deepest contact closer than
//! [`CONTACT_DISTANCE`]) after not touching one.
//!
//! Rapier's solver runs [`WALL_SOLVER_ITERATIONS`] iterations (substeps) in a step whose start
//! finds the chassis with a contact pair (bounding boxes, enlarged by the prediction distance,
//! overlapping a wall), and one otherwise: with no constraint to solve, Rapier then only
//! integrates the pose. Contact recycling is off so that contact distances are fresh.
//!
//! # Determinism and divergence
//!
//! Rapier is used without its `parallel` feature (not in its defaults), in one thread; the same inputs give the same
//! outputs bit for bit. When the state goes non-finite (or Rapier quarantines the body), the
//! plant stops stepping and reports NaN in its [`Measurement`], which `sim::simulate` turns into
//! `Outcome::Diverged`; nothing panics.

use super::{ContactForces, Measurement, Plant, PlantEvent};
use crate::model::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use rapier2d_f64::math::{Real, Vector};
use rapier2d_f64::prelude::{
    ColliderBuilder, ColliderHandle, MassProperties, PhysicsWorld, RigidBodyBuilder,
    RigidBodyHandle,
};

/// A chassis-wall contact counts as touching when its signed distance is below this, m.
pub const CONTACT_DISTANCE: f64 = 1e-3;

/// Rapier solver iterations (its TGS substeps) while the chassis has a contact pair with a wall
/// (Rapier's default); away from walls there is nothing to solve and one iteration, which only
/// integrates the pose, is used (it saves about a third of the step's cost).
pub const WALL_SOLVER_ITERATIONS: usize = 4;

type Vector5 = SVector<f64, 5>;

/// The Rapier rigid-body plant (see the module docs).
pub struct PhysicsPlant {
    robot: Robot,
    world: PhysicsWorld,
    body: RigidBodyHandle,
    chassis: ColliderHandle,
    /// Body-frame constraint Jacobian (3x5).
    jac: SMatrix<f64, 3, 5>,
    /// (J M^-1 J^T)^-1.
    kkt_inv: Matrix3<f64>,
    /// M^-1 J^T (5x3).
    minv_jt: SMatrix<f64, 5, 3>,
    wheel_spin: [f64; 2],
    current: [f64; 2],
    theta: f64,
    t: f64,
    /// Rapier steps per call to [`Plant::step`] (default 1: a 1 ms Rapier step at 1 kHz).
    pub substeps: usize,
    /// Motor and constraint steps per Rapier step (default 5: 0.2 ms at 1 kHz), each an exact
    /// armature step with the wheel speed held, its torque impulse and a projection, at the
    /// pose of that Rapier step.
    pub motor_substeps: usize,
    /// Sum of the constraint impulses over the current step (lateral, rolling right, left), N s.
    impulse_sum: Vector3<f64>,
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
            .field("substeps", &self.substeps)
            .field("diverged", &self.diverged)
            .finish_non_exhaustive()
    }
}

fn glam(x: f64, y: f64) -> Vector {
    Vector::new(x, y)
}

impl PhysicsPlant {
    /// A plant at rest at `pose` (axle centre and heading), with no walls.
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
        // Body-frame Jacobian and the constant KKT pieces.
        let (r, half, iw) = (
            robot.wheel_radius,
            0.5 * robot.wheel_separation,
            robot.wheel_inertia,
        );
        #[rustfmt::skip]
        let jac = SMatrix::<f64, 3, 5>::from_row_slice(&[
            0.0, 1.0, -xg, 0.0, 0.0,
            1.0, 0.0, half, -r, 0.0,
            1.0, 0.0, -half, 0.0, -r,
        ]);
        let minv = SMatrix::<f64, 5, 5>::from_diagonal(&Vector5::from_column_slice(&[
            1.0 / m,
            1.0 / m,
            1.0 / i_cm,
            1.0 / iw,
            1.0 / iw,
        ]));
        let minv_jt = minv * jac.transpose();
        let kkt_inv = (jac * minv_jt)
            .try_inverse()
            .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        let mut plant = PhysicsPlant {
            robot,
            world,
            body,
            chassis,
            jac,
            kkt_inv,
            minv_jt,
            wheel_spin: [0.0; 2],
            current: [0.0; 2],
            theta: pose.theta,
            t: 0.0,
            substeps: 1,
            motor_substeps: 5,
            impulse_sum: Vector3::zeros(),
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

    /// Adds static polyline walls (track borders), each a list of (x, y) vertices in m; a
    /// closed border repeats its first vertex at the end.
    #[must_use]
    pub fn with_walls(mut self, polylines: &[Vec<(f64, f64)>]) -> PhysicsPlant {
        for line in polylines.iter().filter(|l| l.len() >= 2) {
            let vertices = line.iter().map(|&(x, y)| glam(x, y)).collect();
            self.world.insert_collider(
                ColliderBuilder::polyline(vertices, None)
                    .friction(0.3)
                    .restitution(0.0),
                None,
            );
        }
        self.world.integration_parameters.dt = 0.0;
        self.world.step();
        self
    }

    /// Starts from speed `v` (m/s, of the axle centre), yaw rate `omega` (rad/s) and armature
    /// currents (A), on the wheel constraints (wheel spins from [`crate::model::wheel_speeds`]).
    pub fn set_state(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        let (wr, wl) = crate::model::wheel_speeds(&self.robot, v, omega);
        self.wheel_spin = [wr, wl];
        self.current = [i_r, i_l];
        let xg = self.robot.com_offset();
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

    /// The lateral slip speed of the axle centre, m/s: zero to rounding after every projection
    /// (only a wall impulse in the last internal step can leave some).
    pub fn lateral_slip(&self) -> f64 {
        self.body_frame_velocity()[1] - self.robot.com_offset() * self.body_frame_velocity()[2]
    }

    /// True once the state went non-finite; the plant then no longer steps.
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    /// Advances by `dt` with the wheel torques (`tau_r`, `tau_l`, N m) applied directly, the
    /// motors bypassed (their currents are left as they are), in `substeps` Rapier steps, each
    /// preceded by one projection (with constant torques, the projection is linear and the pose
    /// frozen between Rapier steps, so motor sub-steps would change nothing).
    pub fn step_torques(&mut self, tau_r: f64, tau_l: f64, dt: f64) {
        let n = self.substeps.max(1);
        let h = dt / n as f64;
        let t0 = self.t;
        self.impulse_sum = Vector3::zeros();
        self.last_torque = [tau_r, tau_l];
        for _ in 0..n {
            let mut q = self.load_q();
            self.project(&mut q, [tau_r * h, tau_l * h]);
            self.store_q(&q);
            self.rapier_step(h);
        }
        self.t = t0 + dt;
        self.finish_step(dt);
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

    /// Step 2 of the module docs: adds the wheel torque impulses (N m s) to the wheel spins and
    /// projects q onto the constraints in the mass metric, accumulating the constraint impulses.
    fn project(&mut self, q: &mut Vector5, wheel_impulse: [f64; 2]) {
        if self.diverged {
            return;
        }
        let iw = self.robot.wheel_inertia;
        q[3] += wheel_impulse[0] / iw;
        q[4] += wheel_impulse[1] / iw;
        let lambda = -(self.kkt_inv * (self.jac * *q));
        *q += self.minv_jt * lambda;
        if !(q.iter().all(|x| x.is_finite()) && lambda.iter().all(|x| x.is_finite())) {
            self.diverged = true;
            return;
        }
        self.impulse_sum += lambda;
    }

    /// Step 3 of the module docs: one Rapier step of `h` seconds (pose integration, wall
    /// contacts), then the heading bookkeeping and the collision scan.
    fn rapier_step(&mut self, h: f64) {
        if self.diverged {
            return;
        }
        let before = self.world.bodies[self.body].rotation().angle();
        self.world.integration_parameters.dt = h;
        self.world.integration_parameters.num_solver_iterations = if self.near_wall {
            WALL_SOLVER_ITERATIONS
        } else {
            1
        };
        self.world.step();
        if !self.world.quarantine().bodies().is_empty() {
            self.diverged = true;
            return;
        }
        let after = self.world.bodies[self.body].rotation().angle();
        let mut dtheta = after - before;
        if dtheta > std::f64::consts::PI {
            dtheta -= std::f64::consts::TAU;
        } else if dtheta < -std::f64::consts::PI {
            dtheta += std::f64::consts::TAU;
        }
        self.theta += dtheta;

        let touching = self
            .world
            .narrow_phase
            .contact_pairs_with(self.chassis)
            .any(|p| {
                p.find_deepest_contact()
                    .is_some_and(|(_, c)| c.dist < CONTACT_DISTANCE)
            });
        if touching && !self.touching {
            let p = self.world.bodies[self.body].translation();
            self.events.push(PlantEvent::Collision {
                t: self.t + h,
                x: p.x,
                y: p.y,
            });
        }
        self.touching = touching;
        self.near_wall = self
            .world
            .narrow_phase
            .contact_pairs_with(self.chassis)
            .next()
            .is_some();
        self.t += h;
    }

    /// Contact forces from the impulses summed over the step; the time is set to the exact sum.
    fn finish_step(&mut self, dt: f64) {
        if self.diverged {
            self.last_contact = None;
            return;
        }
        let f = self.impulse_sum / dt;
        let fx = [f[1], f[2]];
        let fy = [0.5 * f[0], 0.5 * f[0]];
        let (n_wheel, _) = self.robot.static_normal_loads();
        let mu = self.robot.contact.friction_coefficient;
        let use_of = |i: usize| fx[i].hypot(fy[i]) / (mu * n_wheel);
        self.last_contact = Some(ContactForces {
            longitudinal: fx,
            lateral: fy,
            normal: [n_wheel, n_wheel],
            friction_use: [use_of(0), use_of(1)],
        });
    }

    /// Wheel torques (right, left) of the last internal step, N m.
    pub fn last_wheel_torques(&self) -> (f64, f64) {
        (self.last_torque[0], self.last_torque[1])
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
        self.impulse_sum = Vector3::zeros();
        let mot = self.robot.motor.clone();
        let e = [mot.clamp_voltage(e_r), mot.clamp_voltage(e_l)];
        let tau_e = mot.electrical_time_constant();
        // Mean of the exponential approach over a motor step, as a fraction of the initial gap.
        let x = hm / tau_e;
        let mean_gap = if x > 1e-8 {
            -(-x).exp_m1() / x
        } else {
            1.0 - 0.5 * x
        };
        let kt = mot.torque_constant * mot.gear_ratio;
        let kb = mot.back_emf_constant * mot.gear_ratio;
        let beta = mot.damping * mot.gear_ratio * mot.gear_ratio;
        for _ in 0..n {
            let mut q = self.load_q();
            for _ in 0..nm {
                let mut imp = [0.0; 2];
                for k in 0..2 {
                    let (i, w) = (self.current[k], q[3 + k]);
                    let i_inf = (e[k] - kb * w) / mot.resistance;
                    let i_mean = i_inf + (i - i_inf) * mean_gap;
                    self.current[k] = mot.advance_current(e[k], i, w, hm);
                    let tau = kt * i_mean - beta * w;
                    self.last_torque[k] = tau;
                    imp[k] = tau * hm;
                }
                self.project(&mut q, imp);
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

    fn drain_events(&mut self) -> Vec<PlantEvent> {
        std::mem::take(&mut self.events)
    }

    fn set_motion(&mut self, v: f64, omega: f64, i_r: f64, i_l: f64) {
        self.set_state(v, omega, i_r, i_l);
    }
}
