//! The scene's `effects: Effects(..)` section: what the robot's sensing and actuation add to the
//! plant. Every field has a default that adds nothing, and a scene without the section runs
//! exactly as without effects. Validated by the scene loader (`src/scene/effects_check.rs`).

use serde::{Deserialize, Serialize};

/// Sensing and actuation effects of a run, the same on every plant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Effects", default)]
pub struct EffectsSpec {
    /// Seed of every random draw of the run (default 0).
    pub seed: u64,
    /// Encoder ticks per wheel revolution (`None`, the default: the exact wheel speeds).
    pub encoder_ticks_per_rev: Option<u64>,
    /// Standard deviation of the Gaussian error of one encoder reading, ticks (default 0;
    /// needs `encoder_ticks_per_rev`).
    pub encoder_noise_ticks: f64,
    /// A voltage lands this long after the inner loop computed it, s (default 0).
    pub actuation_delay: f64,
    /// An outer-loop command lands this long after the measurement it was computed from, s
    /// (default 0).
    pub compute_delay: f64,
    /// Resolution of the PWM drivers, bits: voltages are quantised to supply / 2^bits
    /// (`None`, the default: exact voltages; needs a supply, the robot's or a battery).
    pub pwm_bits: Option<u32>,
    /// A battery supplying the motors (`None`, the default: the robot file's `supply_voltage`,
    /// if any).
    pub battery: Option<BatterySpec>,
}

/// A battery: `Battery(voltage_full: 25.2, voltage_empty: 21.0, capacity_ah: 2.2,
/// internal_resistance: 0.4)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Battery")]
pub struct BatterySpec {
    /// Open-circuit voltage when full, V.
    pub voltage_full: f64,
    /// Open-circuit voltage when empty, V.
    pub voltage_empty: f64,
    /// Capacity, A h.
    pub capacity_ah: f64,
    /// Internal resistance, ohm.
    pub internal_resistance: f64,
}

/// A delay realised on the inner clock: the whole number of inner steps nearest the requested
/// delay.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepDelay {
    /// The delay asked for, s.
    pub requested: f64,
    /// Inner steps.
    pub steps: usize,
    /// The delay realised, `steps` inner periods, s.
    pub effective: f64,
}

impl StepDelay {
    /// `requested` seconds on an inner clock of `rate_hz`, rounded to the nearest whole step
    /// (half a step up).
    pub fn new(requested: f64, rate_hz: f64) -> StepDelay {
        let steps = (requested * rate_hz).round().max(0.0) as usize;
        StepDelay {
            requested,
            steps,
            effective: steps as f64 / rate_hz,
        }
    }

    /// True when the requested delay is not a whole number of steps (to 1e-9 of a step).
    pub fn is_rounded(&self, rate_hz: f64) -> bool {
        (self.requested * rate_hz - self.steps as f64).abs() > 1e-9
    }
}

impl EffectsSpec {
    /// True when the effects on the plant side (encoders, actuation delay, PWM, battery) change
    /// nothing at the inner rate `rate_hz`, so the plant needs no wrapper.
    pub fn plant_side_off(&self, rate_hz: f64) -> bool {
        self.encoder_ticks_per_rev.is_none()
            && StepDelay::new(self.actuation_delay, rate_hz).steps == 0
            && self.pwm_bits.is_none()
            && self.battery.is_none()
    }

    /// The robot the wrapped plant simulates: with a battery, the battery's terminal voltage is
    /// the supply, so the robot file's `supply_voltage` is dropped from the plant (the inner loop
    /// keeps it as its own anti-windup limit, [`EffectsSpec::inner_loop_robot`]); otherwise the
    /// robot as it is.
    pub fn plant_robot(&self, robot: &crate::robot::Robot) -> crate::robot::Robot {
        let mut r = robot.clone();
        if self.battery.is_some() {
            r.motor.supply_voltage = None;
        }
        r
    }

    /// The robot the inner loop is designed for: its anti-windup limit is the robot file's
    /// `supply_voltage`, or without one the battery's `voltage_full` (the most the drivers can
    /// ever put out: a firmware computing duty cycles saturates at 100 % of the nominal supply;
    /// it does not measure the sag). Without a battery, the robot as it is.
    pub fn inner_loop_robot(&self, robot: &crate::robot::Robot) -> crate::robot::Robot {
        let mut r = robot.clone();
        if let (Some(b), None) = (self.battery, r.motor.supply_voltage) {
            r.motor.supply_voltage = Some(b.voltage_full);
        }
        r
    }

    /// The effective values for a run's JSON (`settings.effects`) at the inner rate `rate_hz`.
    pub fn echo(&self, rate_hz: f64) -> serde_json::Value {
        let act = StepDelay::new(self.actuation_delay, rate_hz);
        let comp = StepDelay::new(self.compute_delay, rate_hz);
        serde_json::json!({
            "seed": self.seed,
            "encoder_ticks_per_rev": self.encoder_ticks_per_rev,
            "encoder_noise_ticks": self.encoder_noise_ticks,
            "actuation_delay_requested_s": act.requested,
            "actuation_delay_s": act.effective,
            "actuation_delay_steps": act.steps,
            "compute_delay_requested_s": comp.requested,
            "compute_delay_s": comp.effective,
            "compute_delay_steps": comp.steps,
            "pwm_bits": self.pwm_bits,
            "battery": self.battery.map(|b| serde_json::json!({
                "voltage_full": b.voltage_full,
                "voltage_empty": b.voltage_empty,
                "capacity_ah": b.capacity_ah,
                "internal_resistance": b.internal_resistance,
            })),
        })
    }

    /// A note for each delay that is not a whole number of inner steps at `rate_hz`.
    pub fn rounding_notes(&self, rate_hz: f64) -> Vec<String> {
        [
            ("actuation_delay", self.actuation_delay),
            ("compute_delay", self.compute_delay),
        ]
        .iter()
        .filter_map(|&(name, d)| {
            let s = StepDelay::new(d, rate_hz);
            s.is_rounded(rate_hz).then(|| {
                format!(
                    "note: effects.{name} = {} s is not a whole number of inner steps of {} s: \
                     the run delays by {} steps = {} s",
                    s.requested,
                    1.0 / rate_hz,
                    s.steps,
                    s.effective
                )
            })
        })
        .collect()
    }
}
