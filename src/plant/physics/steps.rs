//! One plant step's pieces: the motor and contact steps, the caster's rolling resistance, and
//! the step's contact forces and telemetry (module docs of [`super`], steps 1 and 2).

use super::wheels::Vector5;
use super::{MotorStep, PhysicsPlant, WheelConstraints, WheelContact};
use crate::model::{normal_loads, SlipTelemetry};
use crate::plant::ContactForces;

impl PhysicsPlant {
    /// Clears the impulse sums and the telemetry at the start of a step.
    pub(super) fn begin_step(&mut self) {
        self.impulse_sum = [0.0; 4];
        self.telemetry = SlipTelemetry::default();
    }

    /// Step 2 of the module docs over a contact step of `h` seconds, after the wheel spins
    /// took their motor (or applied-torque) update: the caster's rolling resistance, then the
    /// wheel contact impulses (with the motors' implicit damping in the wheel inertia when
    /// `motor`), accumulating impulses and telemetry.
    pub(super) fn contact_step(&mut self, q: &mut Vector5, motor: bool, h: f64) {
        if self.diverged {
            return;
        }
        self.loads = normal_loads(&self.robot, self.last_accel.0, self.last_accel.1);
        let caster = self.caster_resistance(q, h);
        let wheels = match (&self.motor_step, motor) {
            (Some(s), true) => &s.wheels,
            _ => &self.wheels_free,
        };
        let imp = match self.wheel_contact {
            WheelContact::NoSlip => wheels.project_no_slip(q),
            WheelContact::Coulomb => {
                let mu_h = self.robot.contact.friction_coefficient * h;
                let cones = [mu_h * self.loads.right, mu_h * self.loads.left];
                wheels.project_coulomb(q, cones, self.warm)
            }
        };
        // A non-finite state or impulse ends the run as diverged. The impulses come from q and
        // q is updated by them, so the two turn non-finite together (an overflow of a finite q
        // plus a finite impulse shows in the next step's impulses).
        if !(q.iter().all(|x| x.is_finite()) && imp.p.iter().all(|x| x.is_finite())) {
            self.diverged = true;
            return;
        }
        // The next friction solve starts from these impulses when this one swept. The warm
        // start only picks where the solve begins, hence which of its minimisers it reaches,
        // all of which move the robot the same; see `friction::solve_cones`.
        self.warm = (imp.sweeps > 0).then_some(imp.p);
        for (s, p) in self.impulse_sum.iter_mut().zip(imp.p) {
            *s += p;
        }
        let m = self.robot.total_mass();
        self.last_accel = (
            (imp.p[0] + imp.p[2] + caster.0) / (m * h),
            (imp.p[1] + imp.p[3] + caster.1) / (m * h),
        );
        let (r, half) = (self.robot.wheel_radius, 0.5 * self.robot.wheel_separation);
        let tel = &mut self.telemetry;
        for k in 0..2 {
            tel.on_cone[k] |= imp.on_cone[k];
        }
        for k in 0..3 {
            tel.lifted[k] |= self.loads.lifted[k];
        }
        tel.friction_work += imp.work;
        tel.solver_sweeps = tel.solver_sweeps.max(imp.sweeps);
        tel.lateral_slip = q[1] - self.robot.com_offset() * q[2];
        tel.wheel_slip = [
            r * q[3] - (q[0] + half * q[2]),
            r * q[4] - (q[0] - half * q[2]),
        ];
    }

    /// Applies the caster's rolling resistance impulse to q (module docs, step 1) and returns
    /// it (body frame, N s). The impulse c_rr N_c h acts against the velocity of the caster
    /// point p = (x_c - x_g, 0) from the centre of mass, capped at the impulse that stops that
    /// point (effective inverse mass 1/m + (p x n)^2 / I_cm along the unit direction n).
    pub(super) fn caster_resistance(&self, q: &mut Vector5, h: f64) -> (f64, f64) {
        let crr = self.robot.contact.caster_rolling_resistance;
        if crr <= 0.0 {
            return (0.0, 0.0);
        }
        let m = self.robot.total_mass();
        let xg = self.robot.com_offset();
        let i_cm = self.robot.yaw_inertia - m * xg * xg;
        let arm = self.robot.caster_x() - xg;
        let (vx, vy) = (q[0], q[1] + q[2] * arm);
        let speed = vx.hypot(vy);
        if speed <= 0.0 {
            return (0.0, 0.0);
        }
        let (nx, ny) = (vx / speed, vy / speed);
        let w_eff = 1.0 / m + (arm * ny).powi(2) / i_cm;
        let p = (crr * self.loads.caster * h).min(speed / w_eff);
        q[0] -= p * nx / m;
        q[1] -= p * ny / m;
        q[2] -= p * arm * ny / i_cm;
        (-p * nx, -p * ny)
    }

    /// Contact forces and telemetry from the impulses summed over the step; the time is set to
    /// the exact sum.
    pub(super) fn finish_step(&mut self, dt: f64) {
        if self.diverged {
            self.last_contact = None;
            return;
        }
        let s = self.impulse_sum;
        let fx = [s[0] / dt, s[2] / dt];
        let fy = [s[1] / dt, s[3] / dt];
        let n = [self.loads.right, self.loads.left];
        let mu = self.robot.contact.friction_coefficient;
        let use_of = |i: usize| fx[i].hypot(fy[i]) / (mu * n[i]);
        self.last_contact = Some(ContactForces {
            longitudinal: fx,
            lateral: fy,
            normal: n,
            friction_use: [use_of(0), use_of(1)],
        });
        self.telemetry.loads = self.loads;
    }

    /// Makes [`MotorStep`] hold the constants of motor steps of `hm` seconds; returns its
    /// (decay, mean gap, D).
    pub(super) fn prepare_motor_step(&mut self, hm: f64) -> (f64, f64, f64) {
        if let Some(s) = self.motor_step.as_ref().filter(|s| s.hm == hm) {
            return (s.decay, s.mean_gap, s.damping);
        }
        let mot = &self.robot.motor;
        let mean_gap = mean_gap(hm / mot.electrical_time_constant());
        let kt = mot.torque_constant * mot.gear_ratio;
        let kb = mot.back_emf_constant * mot.gear_ratio;
        let beta = mot.damping * mot.gear_ratio * mot.gear_ratio;
        let damping = kt * kb * (1.0 - mean_gap) / mot.resistance + beta;
        let decay = mot.current_decay(hm);
        let iw = self.robot.wheel_inertia + damping * hm;
        self.motor_step = Some(MotorStep {
            hm,
            decay,
            mean_gap,
            damping,
            wheels: WheelConstraints::new(&self.robot, iw),
        });
        (decay, mean_gap, damping)
    }

    /// Step 1 of the module docs over one motor step of `hm` seconds (`consts` = (decay, g, D)
    /// from [`PhysicsPlant::prepare_motor_step`]), then the contact step:
    /// with the wheel speed held at its END value w' over the step, the mean wheel torque is
    /// affine in it, tau = A - D w' with A = k_t k_g ((e/r_a)(1 - g) + i g) and
    /// D = k_t k_g k_b k_g (1 - g)/r_a + beta k_g^2 (g the mean fraction of the current's initial
    /// gap, `mean_gap`), so the wheel spin takes (I_w + D hm) w_free = I_w w + A hm and the
    /// contact solve uses the inertia I_w + D hm; afterwards each current advances exactly with
    /// w' held.
    pub(super) fn motor_contact_step(
        &mut self,
        e: [f64; 2],
        q: &mut Vector5,
        hm: f64,
        (decay, mean_gap, d): (f64, f64, f64),
    ) {
        let mot = &self.robot.motor;
        let kt = mot.torque_constant * mot.gear_ratio;
        let iw = self.robot.wheel_inertia;
        let mut a = [0.0; 2];
        for k in 0..2 {
            let i = self.current[k];
            a[k] = kt * ((e[k] / mot.resistance) * (1.0 - mean_gap) + i * mean_gap);
            q[3 + k] = (iw * q[3 + k] + a[k] * hm) / (iw + d * hm);
        }
        self.contact_step(q, true, hm);
        let mot = &self.robot.motor;
        for k in 0..2 {
            let w = q[3 + k];
            self.current[k] = mot.advance_current_by(e[k], self.current[k], w, decay);
            self.last_torque[k] = a[k] - d * w;
        }
    }
}

/// Re-expresses the body-frame velocity (u_f, u_l) of q in the body frame turned by `angle`
/// (rad, counter-clockwise): u' = R(-angle) u.
pub(super) fn turn_frame(q: &mut Vector5, angle: f64) {
    FrameTurn::new(angle).apply(q);
}

/// A turn of the body frame by a fixed angle, its sine and cosine computed once (the motor
/// steps of one Rapier step all turn by the same part of its heading change).
#[derive(Clone, Copy, Debug)]
pub(super) struct FrameTurn(Option<(f64, f64)>);

impl FrameTurn {
    /// The turn by `angle` (rad, counter-clockwise); a zero angle leaves q untouched.
    pub(super) fn new(angle: f64) -> FrameTurn {
        FrameTurn((angle != 0.0).then(|| angle.sin_cos()))
    }

    /// Re-expresses q's body-frame velocity in the turned frame, as [`turn_frame`].
    pub(super) fn apply(&self, q: &mut Vector5) {
        if let Some((s, c)) = self.0 {
            let (uf, ul) = (q[0], q[1]);
            q[0] = c * uf + s * ul;
            q[1] = -s * uf + c * ul;
        }
    }
}

/// The mean of the exponential approach e^-s over 0 <= s <= x, (1 - e^-x) / x: the mean
/// fraction of the armature current's initial gap to its equilibrium over a motor step of x
/// electrical time constants. Below x = 1e-8 its series 1 - x/2 (error x^2/6 < 2e-17) replaces
/// the quotient, which is 0/0 at x = 0.
fn mean_gap(x: f64) -> f64 {
    // At x = 1e-8 the quotient and the series agree to rounding (the series is off by
    // x^2/6 = 1.7e-17), so either may take the boundary.
    if x > 1e-8 {
        -(-x).exp_m1() / x
    } else {
        1.0 - 0.5 * x
    }
}

#[cfg(test)]
mod tests {
    use super::mean_gap;

    /// Against Simpson's rule on e^-s (error below 1e-13 with 2000 panels for x <= 3) and, for
    /// small x, the Taylor series 1 - x/2 + x^2/6 - x^3/24.
    #[test]
    fn mean_gap_is_the_mean_of_the_exponential() {
        for x in [0.05, 0.348, 1.0, 3.0] {
            let n = 2000;
            let h = x / n as f64;
            let f = |s: f64| (-s).exp();
            let mut sum = f(0.0) + f(x);
            for k in 1..n {
                sum += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            let want = sum * h / 3.0 / x;
            assert!(
                (mean_gap(x) - want).abs() < 1e-12,
                "x {x}: {} vs {want}",
                mean_gap(x)
            );
        }
        for x in [0.0, 1e-12, 1e-9, 2e-8, 1e-6] {
            let want = 1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0;
            assert!(
                (mean_gap(x) - want).abs() <= 2e-16,
                "x {x}: {} vs {want}",
                mean_gap(x)
            );
        }
    }
}
