//! A battery as Gazebo's LinearBatteryPlugin models it: an open-circuit voltage linear in the
//! state of charge, from `voltage_full` when full to `voltage_empty` when empty, behind an
//! internal resistance: terminal voltage = ocv(charge) - R i. The charge drawn is the integral of
//! the current, A h.
//!
//! When the charge is spent the open-circuit voltage stays at `voltage_empty` (no cut-off: the
//! run goes on, and `charge_used_ah` above `capacity_ah` tells it drove past empty). A current
//! that flows back (a braking motor) recharges it, up to full. The terminal voltage never goes
//! below 0 V (a short circuit, not a negative supply).

use super::spec::BatterySpec;

/// The battery's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Battery {
    spec: BatterySpec,
    /// Charge drawn since full, A h (>= 0).
    charge_used_ah: f64,
    /// The current of the last draw, A.
    current: f64,
}

impl Battery {
    /// A full battery.
    pub fn new(spec: BatterySpec) -> Battery {
        Battery {
            spec,
            charge_used_ah: 0.0,
            current: 0.0,
        }
    }

    /// The state of charge, 1 full to 0 empty.
    pub fn state_of_charge(&self) -> f64 {
        (1.0 - self.charge_used_ah / self.spec.capacity_ah).clamp(0.0, 1.0)
    }

    /// The open-circuit voltage, V.
    pub fn open_circuit_voltage(&self) -> f64 {
        let s = &self.spec;
        s.voltage_empty + (s.voltage_full - s.voltage_empty) * self.state_of_charge()
    }

    /// The terminal voltage while delivering `current` (A), V: ocv - R i, at least 0.
    pub fn terminal_voltage(&self, current: f64) -> f64 {
        (self.open_circuit_voltage() - self.spec.internal_resistance * current).max(0.0)
    }

    /// The terminal voltage at the current of the last draw, V.
    pub fn voltage(&self) -> f64 {
        self.terminal_voltage(self.current)
    }

    /// Delivers `current` (A) for `dt` seconds.
    pub fn draw(&mut self, current: f64, dt: f64) {
        self.charge_used_ah = (self.charge_used_ah + current * dt / 3600.0).max(0.0);
        self.current = current;
    }

    /// Charge drawn since full, A h.
    pub fn charge_used_ah(&self) -> f64 {
        self.charge_used_ah
    }

    /// The battery's parameters.
    pub fn spec(&self) -> &BatterySpec {
        &self.spec
    }
}
