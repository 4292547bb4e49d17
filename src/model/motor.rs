//! The armature-controlled DC motors and gearboxes that drive the wheels.
//!
//! Per wheel (i = r, l): l_a di/dt = e - r_a i - k_b k_g omega_w (armature and back-EMF);
//! wheel torque tau = k_t k_g i - beta k_g^2 omega_w (torque constant through the gearbox, and the
//! motor-side viscous damping reflected to the wheel); omega_w,r/l = (v +- omega d_w/2) / r.

use crate::robot::{Motor, Robot};

/// The map M from (e_bar, delta_e) to (e_r, e_l): e_r = e_bar + delta_e/2, e_l = e_bar - delta_e/2.
pub fn voltages_from_average_difference(e_bar: f64, delta_e: f64) -> (f64, f64) {
    (e_bar + 0.5 * delta_e, e_bar - 0.5 * delta_e)
}

/// The inverse of M: (e_r, e_l) to (e_bar, delta_e) = ((e_r + e_l)/2, e_r - e_l).
pub fn average_difference_from_voltages(e_r: f64, e_l: f64) -> (f64, f64) {
    (0.5 * (e_r + e_l), e_r - e_l)
}

/// Wheel spin rates (right, left) in rad/s for body speed `v` and yaw rate `omega`.
pub fn wheel_speeds(robot: &Robot, v: f64, omega: f64) -> (f64, f64) {
    let half = 0.5 * robot.wheel_separation;
    (
        (v + omega * half) / robot.wheel_radius,
        (v - omega * half) / robot.wheel_radius,
    )
}

impl Motor {
    /// The armature voltage after the supply clamp (if any).
    pub fn clamp_voltage(&self, e: f64) -> f64 {
        match self.supply_voltage {
            Some(limit) => e.clamp(-limit, limit),
            None => e,
        }
    }

    /// di/dt of one armature, A/s, at voltage `e`, current `i` and wheel speed `omega_w`.
    pub fn current_rate(&self, e: f64, i: f64, omega_w: f64) -> f64 {
        (e - self.resistance * i - self.back_emf_constant * self.gear_ratio * omega_w)
            / self.inductance
    }

    /// Torque the motor puts on its wheel, N m: k_t k_g i - beta k_g^2 omega_w.
    pub fn wheel_torque(&self, i: f64, omega_w: f64) -> f64 {
        self.torque_constant * self.gear_ratio * i
            - self.damping * self.gear_ratio.powi(2) * omega_w
    }

    /// Advances the armature current over `dt` exactly, holding the voltage and wheel speed: the
    /// armature equation is then linear with time constant l_a / r_a.
    pub fn advance_current(&self, e: f64, i: f64, omega_w: f64, dt: f64) -> f64 {
        self.advance_current_by(e, i, omega_w, self.current_decay(dt))
    }

    /// The factor exp(-r_a dt / l_a) by which the armature current's gap to its end value
    /// shrinks over `dt` with the voltage and wheel speed held.
    pub fn current_decay(&self, dt: f64) -> f64 {
        (-self.resistance / self.inductance * dt).exp()
    }

    /// [`Motor::advance_current`] with its decay factor `decay` = [`Motor::current_decay`]`(dt)`
    /// given (a plant stepping at one `dt` computes it once).
    pub fn advance_current_by(&self, e: f64, i: f64, omega_w: f64, decay: f64) -> f64 {
        let i_inf = (e - self.back_emf_constant * self.gear_ratio * omega_w) / self.resistance;
        i_inf + (i - i_inf) * decay
    }

    /// Armature time constant l_a / r_a, s.
    pub fn electrical_time_constant(&self) -> f64 {
        self.inductance / self.resistance
    }
}

/// Aggregate force F = (tau_r + tau_l)/r (N) and yaw torque tau = (d_w/2)(tau_r - tau_l)/r (N m)
/// from the two wheel torques.
pub fn aggregate_force_torque(robot: &Robot, tau_r: f64, tau_l: f64) -> (f64, f64) {
    let r = robot.wheel_radius;
    (
        (tau_r + tau_l) / r,
        0.5 * robot.wheel_separation * (tau_r - tau_l) / r,
    )
}
